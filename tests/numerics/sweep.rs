//! The sweep module: grid expansion, seeded random draws, parallel = serial, failures reported.

use std::sync::atomic::{self, AtomicUsize};

use wingrock::{
    metrics::RunMetrics,
    plant::TABLE,
    sim::{simulate, simulate_ordered, Grid, Ordering},
    sweep::{self, Axis, Case, Distribution, RandomAxis, Status, Sweep, Value},
    Algorithm, ControllerParams, PlantParams,
};

fn reals(axis: &Axis) -> Vec<f64> {
    axis.values
        .iter()
        .map(|v| match v {
            Value::Real(x) => *x,
            other => panic!("unexpected {other}"),
        })
        .collect()
}

fn axes(specs: &[&str]) -> Vec<Axis> {
    specs.iter().map(|s| Axis::parse(s).unwrap()).collect()
}

#[test]
fn axes_parse_lists_and_ranges() {
    assert_eq!(reals(&Axis::parse("phi0=-1:1:5").unwrap()), [-1.0, -0.5, 0.0, 0.5, 1.0]);
    assert_eq!(reals(&Axis::parse("alpha=15,21.5,25").unwrap()), [15.0, 21.5, 25.0]);
    assert_eq!(reals(&Axis::parse("k2=7:7:1").unwrap()), [7.0]);
    let log = reals(&Axis::parse("gamma_f=0.1:1000:5:log").unwrap());
    assert_eq!((log[0], log[4]), (0.1, 1000.0), "ends are exact");
    for (got, want) in log.iter().zip([0.1, 1.0, 10.0, 100.0, 1000.0]) {
        assert!((got / want - 1.0).abs() < 1e-12, "{log:?}");
    }
    let algorithms = Axis::parse("algorithm=smc,mfsmc").unwrap();
    assert_eq!(algorithms.values, [Value::Algorithm(Algorithm::Smc), Value::Algorithm(Algorithm::Mfsmc)]);
    for (bad, name) in [
        ("nonsense=1,2", "nonsense"),
        ("k2=1:2:0", "k2"),
        ("k2=a,b", "k2"),
        ("gamma_f=0:1:3:log", "gamma_f"),
        ("algorithm=pid", "algorithm"),
        ("phi0", "phi0"),
    ] {
        assert_eq!(Axis::parse(bad).unwrap_err().name, name, "{bad}");
    }
}

#[test]
fn grid_is_the_cartesian_product_first_axis_slowest() {
    let sweep = Sweep {
        fixed: vec![sweep::parse_setting("p0=0.5").unwrap()],
        grid: axes(&["alpha=15,25", "phi0=0:1:3"]),
        ..Sweep::default()
    };
    assert_eq!(sweep.columns(), ["p0", "alpha", "phi0"]);
    let cases = sweep.cases().unwrap();
    let table: Vec<(usize, f64, f64, f64)> = cases
        .iter()
        .map(|c| match c.values.as_slice() {
            [(_, Value::Real(p0)), (_, Value::Real(a)), (_, Value::Real(phi))] => (c.index, *p0, *a, *phi),
            other => panic!("{other:?}"),
        })
        .collect();
    let expected: Vec<(usize, f64, f64, f64)> = [15.0, 25.0]
        .iter()
        .flat_map(|&a| [0.0, 0.5, 1.0].map(move |phi| (a, phi)))
        .enumerate()
        .map(|(i, (a, phi))| (i, 0.5, a, phi))
        .collect();
    assert_eq!(table, expected);

    let twice = Sweep { grid: axes(&["k2=1,2", "k2=3"]), ..Sweep::default() };
    assert_eq!(twice.cases().unwrap_err().name, "k2");
}

#[test]
fn case_parameters_reach_the_models() {
    let case = Case {
        index: 0,
        values: vec![
            ("alpha".into(), Value::Real(15.0)),
            ("model_error".into(), Value::Real(1.5)),
            ("algorithm".into(), Value::Algorithm(Algorithm::Smc)),
            ("K".into(), Value::Real(3.0)),
            ("gamma_pi".into(), Value::Real(0.1)),
            ("Ad".into(), Value::Real(0.25)),
        ],
    };
    let (plant, ctrl) = case.params().unwrap();
    assert!(plant.aero.custom_coefficients);
    assert_eq!(plant.aero.a, TABLE[0].1.map(|a| 1.5 * a));
    assert_eq!(plant.ad, 0.25);
    // The controller's model stays the nominal table row at the plant's alpha.
    assert!(!ctrl.model.custom_coefficients);
    assert_eq!(ctrl.model.alpha, 15.0);
    assert_eq!((ctrl.algorithm, ctrl.k_gain, ctrl.gamma_pi), (Algorithm::Smc, 3.0, 0.1));

    let nominal = Case { index: 0, values: vec![("alpha".into(), Value::Real(21.5))] };
    let (plant, ctrl) = nominal.params().unwrap();
    assert!(!plant.aero.custom_coefficients);
    assert_eq!(ctrl.model, plant.aero, "without model error smc cancels the true model");

    let sets = Case { index: 0, values: vec![("sets".into(), Value::Real(3.0))] };
    let (_, ctrl) = sets.params().unwrap();
    assert_eq!((ctrl.sets, ctrl.c0.len()), (3, 6));
    ctrl.validate().unwrap();
}

#[test]
fn random_draws_are_reproducible_from_the_seed() {
    let sweep = |seed| Sweep {
        grid: axes(&["alpha=15,25"]),
        random: vec![
            RandomAxis::parse("k2=20:100").unwrap(),
            RandomAxis::parse("gamma_f=0.1:100:log").unwrap(),
            RandomAxis::parse("algorithm=smc,afsmc").unwrap(),
        ],
        samples: 50,
        seed,
        ..Sweep::default()
    };
    let a = sweep(7).cases().unwrap();
    assert_eq!(a, sweep(7).cases().unwrap());
    assert_eq!(a.len(), 100);
    assert_ne!(a, sweep(8).cases().unwrap());
    let mut algorithms = Vec::new();
    for case in &a {
        let [_, (_, Value::Real(k2)), (_, Value::Real(g)), (_, Value::Algorithm(alg))] = case.values.as_slice() else {
            panic!("{case:?}")
        };
        assert!((20.0..100.0).contains(k2) && (0.1..100.0).contains(g), "{case:?}");
        if !algorithms.contains(alg) {
            algorithms.push(*alg);
        }
    }
    assert_eq!(algorithms.len(), 2, "both choices drawn");
    // Draws do not repeat across grid points.
    assert_ne!(a[0].values[1], a[50].values[1]);
    assert!(matches!(&RandomAxis::parse("k2=1:2").unwrap().distribution, Distribution::Uniform { log: false, .. }));
    let unsampled = Sweep { random: vec![RandomAxis::parse("k2=1:2").unwrap()], ..Sweep::default() };
    assert_eq!(unsampled.cases().unwrap_err().name, "samples");
}

#[test]
fn parallel_outcomes_equal_serial_ones_in_case_order() {
    let sweep = Sweep {
        grid: axes(&["algorithm=mfsmc,smc", "phi0=-1:1.8:3"]),
        random: vec![RandomAxis::parse("k2=30:90").unwrap()],
        samples: 2,
        seed: 1,
        ..Sweep::default()
    };
    let cases = sweep.cases().unwrap();
    let grid = Grid { step: 1e-3, stop: 20.0 };
    let finished = AtomicUsize::new(0);
    let serial = sweep::run(&cases, grid, 1, || {
        finished.fetch_add(1, atomic::Ordering::Relaxed);
    })
    .unwrap();
    assert_eq!(finished.load(atomic::Ordering::Relaxed), cases.len());
    let parallel = sweep::run(&cases, grid, 2, || {}).unwrap();
    assert_eq!(serial, parallel);
    assert!(serial.iter().enumerate().all(|(i, o)| o.case.index == i && o.result.is_ok()));
    // Each outcome is the metrics of the plain closed loop with those parameters.
    let (plant, ctrl) = cases[7].params().unwrap();
    let direct = RunMetrics::of(&simulate(&plant, &ctrl, grid).unwrap());
    assert_eq!(serial[7].result, Ok(direct));
    assert!(serial[7].csv_row().starts_with("7,smc,-1,"), "{}", serial[7].csv_row());
}

#[test]
fn a_runaway_reports_its_reason_and_time() {
    // A tiny actuator limit leaves the plant practically open loop: the large start escapes.
    let sweep = Sweep {
        fixed: ["u_max=1e-6", "phi0=1.8", "p0=1"].map(|s| sweep::parse_setting(s).unwrap()).into(),
        grid: axes(&["alpha=25,40"]),
        ..Sweep::default()
    };
    let outcomes = sweep::run(&sweep.cases().unwrap(), Grid { step: 1e-3, stop: 20.0 }, 2, || {}).unwrap();
    let failure = outcomes[0].result.as_ref().unwrap_err();
    assert_eq!(failure.status, Status::Runaway);
    let t = failure.time.unwrap();
    assert!(t > 0.1 && t < 5.0, "{failure:?}");
    assert_eq!(t.to_string().len(), 5, "the refused point's nominal time k·h, plainly: {t}");
    assert!(failure.reason.contains("ran away"), "{}", failure.reason);
    // The same run through simulate stops at that step.
    let plant = PlantParams { phi0: 1.8, p0: 1.0, ..PlantParams::default() };
    let err = simulate(
        &plant,
        &ControllerParams { u_max: 1e-6, ..ControllerParams::default() },
        Grid { step: 1e-3, stop: 20.0 },
    )
    .unwrap_err();
    assert_eq!(failure.reason, err.to_string());
    let row = outcomes[0].csv_row();
    assert!(row.contains(",runaway,") && row.ends_with(&format!("{t},\"{}\"", failure.reason)), "{row}");

    // alpha = 40 is outside the table: refused before the run, no time.
    let invalid = outcomes[1].result.as_ref().unwrap_err();
    assert_eq!((invalid.status, invalid.time), (Status::Invalid, None));
    assert!(invalid.reason.contains("alpha"), "{}", invalid.reason);
    assert_eq!(
        sweep::csv_header(&sweep.columns()).split(',').count(),
        row.split(",\"").next().unwrap().split(',').count() + 1
    );
}

#[test]
fn names_take_dash_or_underscore_and_become_the_declared_name() {
    for (spec, name) in [("omega-d=1,2", "omega_d"), ("M-f=1", "M_f"), ("Phi=1", "Phi"), ("K=1", "K")] {
        assert_eq!(Axis::parse(spec).unwrap().name, name, "{spec}");
    }
    // Case matters: `phi` is not the boundary layer `Phi`, `m_f` not `M_f`.
    for spec in ["phi=1", "m_f=1", "k=1"] {
        assert!(Axis::parse(spec).is_err(), "{spec}");
    }
    assert_eq!(sweep::parse_setting("gamma-f=3").unwrap().0, "gamma_f");
    assert_eq!(RandomAxis::parse("model-C=1:2").unwrap().name, "model_C");
    assert_eq!(Axis::parse("omega.d=1").unwrap_err().name, "omega.d");
}

#[test]
fn step_and_ordering_are_axes_of_the_master() {
    let sweep = Sweep { grid: axes(&["step=1e-3:8e-3:8", "ordering=gauss-seidel,jacobi"]), ..Sweep::default() };
    let cases = sweep.cases().unwrap();
    assert_eq!(cases.len(), 16);
    assert_eq!(reals(&Axis::parse("step=1e-3:8e-3:8").unwrap())[2], 3e-3);
    assert_eq!(
        Axis::parse("ordering=jacobi,gauss_seidel").unwrap().values,
        [Value::Ordering(Ordering::Jacobi), Value::Ordering(Ordering::GaussSeidel)]
    );
    for bad in ["ordering=1:2:3", "ordering=sideways", "step=fast"] {
        assert!(Axis::parse(bad).is_err(), "{bad}");
    }
    let default = Grid { step: 1e-3, stop: 20.0 };
    assert_eq!(cases[5].master(default).unwrap(), (Grid { step: 3e-3, stop: 20.0 }, Ordering::Jacobi));
    assert_eq!(Case { index: 0, values: vec![] }.master(default).unwrap(), (default, Ordering::GaussSeidel));
    // A case's outcome is the loop run with its step and ordering; the CSV names them as columns.
    let large = Sweep {
        fixed: ["phi0=1.8", "p0=1", "alpha=25"].map(|s| sweep::parse_setting(s).unwrap()).into(),
        grid: axes(&["step=2e-3,4e-3", "ordering=gauss-seidel,jacobi"]),
        ..Sweep::default()
    };
    let outcomes = sweep::run(&large.cases().unwrap(), default, 2, || {}).unwrap();
    let plant = PlantParams { phi0: 1.8, p0: 1.0, ..PlantParams::default() };
    for (o, (h, ordering)) in outcomes.iter().zip([2e-3, 4e-3].iter().flat_map(|h| Ordering::ALL.map(|o| (*h, o)))) {
        let direct = simulate_ordered(&plant, &ControllerParams::default(), Grid { step: h, stop: 20.0 }, ordering);
        match (&o.result, direct) {
            (Ok(m), Ok(samples)) => assert_eq!(*m, RunMetrics::of(&samples), "{h} {ordering}"),
            (Err(f), Err(e)) => assert_eq!(f.reason, e.to_string(), "{h} {ordering}"),
            (got, want) => panic!("{h} {ordering}: {got:?} vs {want:?}"),
        }
    }
    assert_eq!(outcomes[3].result.as_ref().unwrap_err().status, Status::Runaway, "jacobi at 4 ms");
    assert!(sweep::csv_header(&large.columns()).starts_with("case,phi0,p0,alpha,step,ordering,status,"));
    assert!(outcomes[1].csv_row().starts_with("1,1.8,1,25,0.002,jacobi,ok,"), "{}", outcomes[1].csv_row());
    let bad = Case { index: 0, values: vec![("step".into(), Value::Real(-1e-3))] };
    let failure = sweep::run_case(&bad, default).result.unwrap_err();
    assert_eq!(failure.status, Status::Invalid);
    assert!(failure.reason.contains("step"), "{}", failure.reason);
}

#[test]
fn a_sweep_stopping_before_the_rms_window_is_refused() {
    let cases = Sweep::default().cases().unwrap();
    let err = sweep::run(&cases, Grid { step: 1e-3, stop: 10.0 }, 1, || {}).unwrap_err();
    assert!(err.contains("RMS e1 window"), "{err}");
    let inside = sweep::run(&cases, Grid { step: 1e-3, stop: 10.5 }, 1, || {}).unwrap();
    assert!(inside[0].result.as_ref().unwrap().rms_e1.is_finite());
}

#[test]
fn every_declared_parameter_is_a_sweep_name_booleans_and_group_elements_too() {
    let names = sweep::parameter_names();
    for name in ["custom_coefficients", "a1", "model_custom_coefficients", "external_reference", "c0[2,1]"] {
        assert!(names.contains(&name), "{name}: {names:?}");
    }
    let case =
        |specs: &[&str]| Case { index: 0, values: specs.iter().map(|s| sweep::parse_setting(s).unwrap()).collect() };
    let (plant, ctrl) = case(&["custom_coefficients=true", "a1=-0.06", "c0[2,1]=-0.5", "alpha=15"]).params().unwrap();
    assert!(plant.aero.custom_coefficients);
    assert_eq!((plant.aero.a[0], ctrl.c0[2], ctrl.model.alpha), (-0.06, -0.5, 15.0));
    // With 3 sets, c0[2,1] is still set 1 of p (index 3), after `sets` reset the centres.
    let (_, ctrl) = case(&["c0[2,1]=-0.5", "sets=3"]).params().unwrap();
    assert_eq!((ctrl.c0.len(), ctrl.c0[3]), (6, -0.5));
    assert_eq!(
        Axis::parse("custom_coefficients=true,false").unwrap().values,
        [Value::Boolean(true), Value::Boolean(false)]
    );
    assert!(Axis::parse("custom_coefficients=0:1:2").is_err());
    // An unknown name is refused with the list of the names there are.
    let e = Axis::parse("a6=1").unwrap_err();
    assert!(e.message.contains("the sweep parameters: alpha, custom_coefficients, a1,"), "{e}");
}
