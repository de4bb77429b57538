//! The plant as a Model Exchange FMU, driven through the C ABI exactly as a master drives the
//! cdylib (`fmi_layer::abi::*::<PlantFmu>`, which `export_fmi2!` forwards to): the ME
//! lifecycle, derivatives equal to the numerics, a master's own integrator agreeing with the
//! co-simulation step, the event indicators and the end of the simulation at the runaway
//! crossing, misuse, and the exact directional derivative (finite differences, the analytic
//! linearisation at the origin). The actuator's right-hand side, integrated by a master, agrees
//! with its exact co-simulation step.

use fmi_layer::ffi::*;
use fmi_layer::{abi, Model};
use fmi_layer_testing::{pick, state_index, state_vector, with_states};
use wingrock::plant::RUNAWAY_LIMIT;
use wingrock::{Aero, Plant, PlantParams};
use wingrock_fmus::{ActuatorFmu, ControllerFmu, PlantFmu};

type P = PlantFmu;

const OK: u32 = fmi2Status_fmi2OK;
const WARNING: u32 = fmi2Status_fmi2Warning;
const ERROR: u32 = fmi2Status_fmi2Error;

fn vr(name: &str) -> u32 {
    P::VARIABLES.iter().find(|v| v.name == name).unwrap_or_else(|| panic!("no variable {name}")).value_reference
}

/// A plant instance through the C ABI with a capturing logger.
type Fmu = fmi_layer_testing::Fmu<P>;

/// Instantiated with `reals` set, initialized at t = 0 (ME: in event mode after the first
/// event update, then in continuous-time mode).
fn initialized(fmu_type: fmi2Type, reals: &[(&str, f64)]) -> Fmu {
    let f = Fmu::started(fmu_type, true, 0.0, reals);
    if fmu_type == fmi2Type_fmi2ModelExchange {
        let (s, info) = f.new_discrete_states();
        assert_eq!((s, info.terminateSimulation, info.newDiscreteStatesNeeded), (OK, 0, 0), "{}", f.log.dump());
        assert_eq!(f.enter_continuous_time_mode(), OK);
    }
    f
}

/// The roll states (phi, p), addressed by name in the state vectors (which may hold more states).
const PHI_P: [&str; 2] = ["phi", "p"];

/// The plant's number of continuous states.
fn nx() -> usize {
    fmi_layer::number_of_states::<P>()
}
/// Every state derivative, asserting fmi2OK.
fn all_derivatives(f: &Fmu) -> Vec<f64> {
    f.value(f.derivatives(nx()))
}
/// (der(phi), der(p)), asserting fmi2OK.
fn derivatives(f: &Fmu) -> [f64; 2] {
    pick::<P, 2>(&all_derivatives(f), PHI_P)
}
/// The two event indicators, asserting fmi2OK.
fn indicators(f: &Fmu) -> [f64; 2] {
    f.value(f.indicators(2)).try_into().unwrap()
}
/// Every state, asserting fmi2OK.
fn all_states(f: &Fmu) -> Vec<f64> {
    f.value(f.states(nx()))
}
/// (phi, p), asserting fmi2OK.
fn states(f: &Fmu) -> [f64; 2] {
    pick::<P, 2>(&all_states(f), PHI_P)
}
/// fmi2SetContinuousStates with (phi, p) = `x` and the other states as they are.
fn set_phi_p(f: &Fmu, x: [f64; 2]) -> u32 {
    f.set_states(&with_states::<P, 2>(&all_states(f), PHI_P, x))
}

const ME: fmi2Type = fmi2Type_fmi2ModelExchange;
const CS: fmi2Type = fmi2Type_fmi2CoSimulation;

fn plant(alpha: f64) -> Plant {
    Plant::new(&PlantParams { aero: Aero { alpha, ..Aero::default() }, ..PlantParams::default() }).unwrap()
}

#[test]
fn lifecycle_derivatives_are_the_numerics() {
    let f = initialized(ME, &[("alpha", 21.5), ("phi0", 0.3), ("p0", -0.2), ("u", 0.5), ("d_ext", 0.1)]);
    assert_eq!(f.state(), fmi_layer::MachineState::ContinuousTimeMode);
    assert_eq!(states(&f), [0.3, -0.2]);
    let pl = plant(21.5);
    for (t, x) in [(0.0, [0.3, -0.2]), (0.7, [0.4, -0.3]), (3.25, [-1.1, 2.0])] {
        assert_eq!(f.set_time(t), OK);
        assert_eq!(set_phi_p(&f, x), OK);
        assert_eq!(states(&f), x);
        let want = pl.derivatives(t, x[0], x[1], 0.5, 0.1);
        assert_eq!(derivatives(&f), [want[0], want[1]], "t = {t}");
        assert_eq!([f.real(vr("der(phi)")), f.real(vr("der(p)"))], [want[0], want[1]]);
        assert_eq!([f.real(vr("phi")), f.real(vr("p"))], x);
        assert_eq!(indicators(&f), [RUNAWAY_LIMIT - x[0].abs(), RUNAWAY_LIMIT - x[1].abs()]);
        assert_eq!(f.completed_integrator_step(), (OK, 0, 0));
    }
    // d_ext and u are continuous inputs: settable between events.
    assert_eq!(f.set_real(vr("d_ext"), -0.4), OK);
    let want = pl.derivatives(3.25, -1.1, 2.0, 0.5, -0.4);
    assert_eq!(derivatives(&f)[1], want[1]);
    let nominals = f.value(f.nominals(nx()));
    assert_eq!(pick::<P, 2>(&nominals, PHI_P), [1.0, 1.0]);
    // An event without a crossing changes nothing and does not end the simulation.
    // SAFETY: live instance.
    unsafe {
        assert_eq!(abi::enter_event_mode::<P>(f.c), OK);
        assert_eq!(abi::new_discrete_states::<P>(f.c, std::ptr::null_mut()), ERROR);
        assert!(f.log.contains("fmi2NewDiscreteStates: argument 'fmi2eventInfo' is NULL"), "{}", f.log.dump());
        let (s, info) = f.new_discrete_states();
        assert_eq!((s, info.terminateSimulation, info.valuesOfContinuousStatesChanged), (OK, 0, 0));
        assert_eq!(abi::enter_continuous_time_mode::<P>(f.c), OK);
        assert_eq!(abi::terminate::<P>(f.c), OK);
    }
    assert_eq!(f.real(vr("phi")), -1.1); // final values readable after fmi2Terminate
}

#[test]
fn a_masters_integrator_agrees_with_the_co_simulation_step() {
    // Disturbance Ad*cos(omega_d*t) and d_ext act in ME as in CS.
    let start = [("alpha", 25.0), ("phi0", 0.2), ("p0", 0.05), ("d_ext", 0.3), ("u", -0.2)];
    let me = initialized(ME, &start);
    let cs = initialized(CS, &start);
    let (mut t, mut x, h) = (0.0, all_states(&me), 1e-3);
    assert_eq!(pick::<P, 2>(&x, PHI_P), [0.2, 0.05]);
    for _ in 0..2000 {
        x = me.rk4(t, &x, h);
        t += h;
        assert_eq!(me.set_time(t), OK);
        assert_eq!(me.set_states(&x), OK);
        assert_eq!(me.completed_integrator_step(), (OK, 0, 0));
    }
    // SAFETY: live instance.
    assert_eq!(unsafe { abi::do_step::<P>(cs.c, 0.0, 2.0, 1) }, OK, "{}", cs.log.dump());
    // Every state, each read from the CS instance by its value reference.
    let y: Vec<f64> =
        fmi_layer::continuous_states::<P>().map(|(_, s)| cs.real(P::VARIABLES[s].value_reference)).collect();
    assert_eq!(pick::<P, 2>(&y, PHI_P), [cs.real(vr("phi")), cs.real(vr("p"))]);
    for i in 0..nx() {
        assert!((x[i] - y[i]).abs() < 1e-8, "ME {x:?} vs CS {y:?}");
    }
}

#[test]
fn the_simulation_ends_at_the_runaway_crossing() {
    // The paper's large start, open loop: the cubic terms escape in finite time.
    let f = initialized(ME, &[("alpha", 25.0), ("phi0", 1.8), ("p0", 1.0)]);
    let (mut t, mut x, mut h) = (0.0, all_states(&f), 1e-3);
    assert_eq!(pick::<P, 2>(&x, PHI_P), [1.8, 1.0]);
    let inside = |x: &[f64]| pick::<P, 2>(x, PHI_P).iter().all(|v| v.is_finite() && RUNAWAY_LIMIT - v.abs() > 0.0);
    let mut steps = 0;
    // Step until the indicators change sign; then halve the step until the crossing is located.
    loop {
        let y = f.rk4(t, &x, h);
        if inside(&y) {
            if h < 1e-13 {
                x = y;
                t += h;
                break; // located: y lies within a tiny step of the boundary
            }
            x = y;
            t += h;
            assert_eq!(f.set_time(t), OK);
            assert_eq!(f.set_states(&x), OK);
            assert_eq!(f.completed_integrator_step(), (OK, 0, 0), "t = {t}");
            assert!(indicators(&f).iter().all(|z| *z > 0.0));
        } else {
            h /= 2.0;
        }
        steps += 1;
        assert!(steps < 100_000 && t < 10.0, "no escape found: t = {t}, x = {x:?}");
    }
    let [phi, p] = pick::<P, 2>(&x, PHI_P);
    // A master that located the crossing enters event mode there: the event update ends the run.
    // SAFETY: live instance.
    assert_eq!(unsafe { abi::enter_event_mode::<P>(f.c) }, OK);
    f.log.take();
    let (s, info) = f.new_discrete_states();
    assert_eq!((s, info.terminateSimulation), (WARNING, 1), "{}", f.log.dump());
    let log = f.log.take();
    assert_eq!(log.len(), 1, "{log:?}");
    let (status, _, message) = &log[0];
    assert_eq!(*status, WARNING);
    for needle in [
        "fmi2NewDiscreteStates: terminateSimulation",
        &format!("t = {t} s"),
        &format!("phi = {phi} rad"),
        &format!("p = {p} rad/s"),
    ] {
        assert!(message.contains(needle), "'{needle}' missing in: {message}");
    }
    // A master that ignores it and steps past the boundary: each completed step answers with
    // terminateSimulation again, without a further log line (issue 16: said once per instance).
    // SAFETY: live instance.
    assert_eq!(unsafe { abi::enter_continuous_time_mode::<P>(f.c) }, OK);
    for k in 1..=100 {
        let beyond = with_states::<P, 1>(&x, ["p"], [p * (1.0 + 0.01 * k as f64)]);
        assert_eq!(f.set_states(&beyond), OK);
        assert!(indicators(&f).iter().any(|z| *z < 0.0));
        assert_eq!(f.completed_integrator_step(), (WARNING, 0, 1), "{}", f.log.dump());
    }
    let log = f.log.take();
    assert!(log.iter().all(|(st, _, m)| *st != WARNING && !m.contains("terminateSimulation")), "{log:?}");
    assert!(t > 0.5 && t < 10.0, "escape at t = {t}");
    // SAFETY: live instance.
    assert_eq!(unsafe { abi::terminate::<P>(f.c) }, OK);
}

#[test]
fn misuse_is_refused_with_a_log() {
    let f = initialized(ME, &[]);
    let (nx, before) = (nx(), all_states(&f));
    let mut buf = vec![0.0; nx + 1];
    // Every state finite but p.
    let nan_p = state_vector::<P>(&[("phi", 0.1), ("p", f64::NAN)], 0.1);
    let cases: Vec<(&str, u32, String)> = unsafe {
        // SAFETY: every pointer is valid for the stated length or NULL where the case says so.
        vec![
            (
                "wrong nx",
                abi::get_derivatives::<P>(f.c, buf.as_mut_ptr(), nx + 1),
                format!("fmi2GetDerivatives: nx = {}, but the model has {nx}", nx + 1),
            ),
            (
                "wrong nx",
                abi::set_continuous_states::<P>(f.c, buf.as_ptr(), nx - 1),
                format!("fmi2SetContinuousStates: nx = {}, but the model has {nx}", nx - 1),
            ),
            (
                "wrong ni",
                abi::get_event_indicators::<P>(f.c, buf.as_mut_ptr(), 1),
                "fmi2GetEventIndicators: ni = 1, but the model has 2".into(),
            ),
            ("null x", abi::set_continuous_states::<P>(f.c, std::ptr::null(), nx), "argument 'x' is NULL".into()),
            (
                "null derivatives",
                abi::get_derivatives::<P>(f.c, std::ptr::null_mut(), nx),
                "argument 'derivatives' is NULL".into(),
            ),
            (
                "event update between events",
                abi::new_discrete_states::<P>(f.c, &mut fmi2EventInfo::default()),
                "fmi2NewDiscreteStates: not allowed in state ContinuousTimeMode".into(),
            ),
            (
                "null flags",
                abi::completed_integrator_step::<P>(f.c, 1, std::ptr::null_mut(), &mut 0),
                "argument 'enterEventMode' is NULL".into(),
            ),
            (
                "NaN state",
                abi::set_continuous_states::<P>(f.c, nan_p.as_ptr(), nx),
                format!("state x[{}] ('p') = NaN is not finite", state_index::<P>("p")),
            ),
            ("infinite time", abi::set_time::<P>(f.c, f64::INFINITY), "fmi2SetTime: time inf is not finite".into()),
            ("time before start", abi::set_time::<P>(f.c, -1.0), "before the start time".into()),
            (
                "CS in ME",
                abi::do_step::<P>(f.c, 0.0, 0.1, 1),
                "fmi2DoStep: refused: not a function of the Model Exchange interface".into(),
            ),
            (
                "CS in ME",
                abi::set_real_input_derivatives::<P>(f.c, &10, 1, &1, &1.0),
                "fmi2SetRealInputDerivatives: refused".into(),
            ),
            (
                "wrong state",
                abi::enter_continuous_time_mode::<P>(f.c),
                "fmi2EnterContinuousTimeMode: not allowed in state ContinuousTimeMode".into(),
            ),
        ]
    };
    for (what, status, needle) in cases {
        assert_eq!(status, ERROR, "{what}");
        assert!(f.log.contains(&needle), "{what}: no '{needle}' in {}", f.log.dump());
    }
    // A time so large that omega_d*t overflows: der(p) is refused, never NaN with fmi2OK.
    assert_eq!(f.set_time(1.7e308), OK);
    let (der_p, mut v) = (vr("der(p)"), 0.0);
    // SAFETY: one element each.
    assert_eq!(unsafe { abi::get_real::<P>(f.c, &der_p, 1, &mut v) }, ERROR);
    assert!(f.log.contains("cannot be computed: 'der(p)' (vr 4) = NaN is not finite"), "{}", f.log.dump());
    let mut dx = vec![0.0; nx];
    // SAFETY: nx elements.
    assert_eq!(unsafe { abi::get_derivatives::<P>(f.c, dx.as_mut_ptr(), nx) }, ERROR);
    assert_eq!(f.set_time(0.0), OK);
    assert_eq!(states(&f), [0.2, 0.05], "refused calls changed the state");
    assert_eq!(all_states(&f), before, "refused calls changed the state");
    assert_eq!(f.state(), fmi_layer::MachineState::ContinuousTimeMode);
    // Parameters are fixed: not settable between events.
    assert_eq!(f.set_real(vr("alpha"), 21.5), ERROR);
    // ME calls on a co-simulation instance; the controller is a sampled ME unit too
    // (controller_model_exchange.rs).
    let cs = initialized(CS, &[]);
    // SAFETY: live instance; nx elements.
    assert_eq!(unsafe { abi::get_derivatives::<P>(cs.c, buf.as_mut_ptr(), nx) }, ERROR);
    assert!(cs.log.contains("fmi2GetDerivatives: refused: not a function of the Co-Simulation interface"));
    drop(fmi_layer_testing::Fmu::<ControllerFmu>::instantiate(ME, true));
    // ME functions of the controller refuse a NULL component like every other call.
    // SAFETY: NULL is checked before use.
    assert_eq!(unsafe { abi::set_time::<ControllerFmu>(std::ptr::null_mut(), 0.0) }, ERROR);
}

/// Central differences of the FMU's derivatives in (phi, p, u, d_ext) at (t, x, u, d).
fn fd_jacobian(f: &Fmu, t: f64, x: [f64; 2], inputs: [f64; 2]) -> [[f64; 4]; 2] {
    let mut j = [[0.0; 4]; 2];
    let eval = |z: [f64; 4]| {
        assert_eq!(f.set_time(t), OK);
        assert_eq!(set_phi_p(f, [z[0], z[1]]), OK);
        assert_eq!(f.set_real(vr("u"), z[2]), OK);
        assert_eq!(f.set_real(vr("d_ext"), z[3]), OK);
        derivatives(f)
    };
    let z = [x[0], x[1], inputs[0], inputs[1]];
    for k in 0..4 {
        let h = 1e-6 * z[k].abs().max(1.0);
        let (mut hi, mut lo) = (z, z);
        hi[k] += h;
        lo[k] -= h;
        let (a, b) = (eval(hi), eval(lo));
        for i in 0..2 {
            j[i][k] = (a[i] - b[i]) / (2.0 * h);
        }
    }
    eval(z);
    j
}

#[test]
fn directional_derivative_is_the_exact_jacobian() {
    let (unknowns, knowns) = ([vr("der(phi)"), vr("der(p)")], [vr("phi"), vr("p"), vr("u"), vr("d_ext")]);
    for alpha in [15.0, 21.5, 25.0] {
        let f = initialized(ME, &[("alpha", alpha)]);
        for (t, x, inputs) in
            [(0.0, [0.0, 0.0], [0.0, 0.0]), (1.3, [0.3, -0.4], [1.0, 0.2]), (4.0, [1.8, 1.0], [-3.0, 0.5])]
        {
            let fd = fd_jacobian(&f, t, x, inputs);
            for (k, &known) in knowns.iter().enumerate() {
                let (s, column) = f.directional(&unknowns, &[known], &[1.0]);
                assert_eq!(s, OK, "{}", f.log.dump());
                for i in 0..2 {
                    let scale = fd[i][k].abs().max(1.0);
                    assert!(
                        (column[i] - fd[i][k]).abs() <= 1e-7 * scale,
                        "alpha {alpha}, x {x:?}: J[{i}][{k}] = {} vs {}",
                        column[i],
                        fd[i][k]
                    );
                }
            }
            // A combined seed is J times the seed.
            let seed = [0.5, -2.0, 1.5, 3.0];
            let (s, v) = f.directional(&unknowns, &knowns, &seed);
            assert_eq!(s, OK);
            for i in 0..2 {
                let want: f64 = (0..4).map(|k| fd[i][k] * seed[k]).sum();
                assert!((v[i] - want).abs() <= 1e-6 * want.abs().max(1.0), "{v:?} vs {want}");
            }
        }
        // The outputs too: d f / d(phi, p), and the states themselves.
        let (s, v) = f.directional(&[vr("phi"), vr("p"), vr("f")], &[vr("p")], &[1.0]);
        assert_eq!(s, OK);
        let k = plant(alpha).coefficients;
        assert_eq!(v, vec![0.0, 1.0, k.df_dp(1.8, 1.0)]);
    }
}

#[test]
fn linearisation_at_the_origin_has_the_analytic_eigenvalues() {
    for alpha in [15.0, 21.5, 25.0] {
        for fmu_type in [ME, CS] {
            let f = initialized(fmu_type, &[("alpha", alpha), ("phi0", 0.0), ("p0", 0.0)]);
            let (unknowns, states) = ([vr("der(phi)"), vr("der(p)")], [vr("phi"), vr("p")]);
            let (s0, c0) = f.directional(&unknowns, &states[..1], &[1.0]);
            let (s1, c1) = f.directional(&unknowns, &states[1..], &[1.0]);
            assert_eq!((s0, s1), (OK, OK), "{}", f.log.dump());
            // A = [[a, b], [c, d]]: eigenvalues (tr ± sqrt(tr² − 4 det))/2.
            let (a, b, c, d) = (c0[0], c1[0], c0[1], c1[1]);
            let a1 = wingrock::plant::table_coefficients(alpha).unwrap()[0];
            let a2 = wingrock::plant::table_coefficients(alpha).unwrap()[1];
            let (omega2, mu1) = (-0.354 * a1, 0.354 * a2 - 0.001);
            assert_eq!((a, b), (0.0, 1.0));
            assert!((c + omega2).abs() < 1e-15 && (d - mu1).abs() < 1e-15, "alpha {alpha}: {c0:?} {c1:?}");
            let (tr, det) = (a + d, a * d - b * c);
            let (re, im) = (tr / 2.0, (4.0 * det - tr * tr).sqrt() / 2.0);
            let want = (mu1 / 2.0, (4.0 * omega2 - mu1 * mu1).sqrt() / 2.0);
            assert!(
                (re - want.0).abs() < 1e-15 && (im - want.1).abs() < 1e-12,
                "alpha {alpha}: {re} ± {im}i vs {want:?}"
            );
            assert_eq!(plant(alpha).coefficients.eigenvalues_at_origin()[0].0, want.0);
        }
    }
}

#[test]
fn directional_derivative_arguments_are_validated() {
    for fmu_type in [ME, CS] {
        let f = initialized(fmu_type, &[]);
        let (der_p, phi, u, fo) = (vr("der(p)"), vr("phi"), vr("u"), vr("f"));
        let cases = [
            (
                vec![u],
                vec![phi],
                vec![1.0],
                "vUnknown_ref: 'u' (vr 10, causality input) is neither an output nor a state derivative",
            ),
            (vec![vr("alpha")], vec![phi], vec![1.0], "vUnknown_ref: 'alpha'"),
            (
                vec![der_p],
                vec![fo],
                vec![1.0],
                "vKnown_ref: 'f' (vr 2, causality output) is neither an input nor a continuous state",
            ),
            (vec![der_p], vec![vr("phi0")], vec![1.0], "vKnown_ref: 'phi0'"),
            (vec![999], vec![phi], vec![1.0], "vUnknown_ref: unknown Real value reference 999"),
            (vec![der_p], vec![phi], vec![f64::NAN], "dvKnown for 'phi' (vr 0) is NaN, not finite"),
        ];
        for (unknowns, knowns, seed, needle) in cases {
            let (s, out) = f.directional(&unknowns, &knowns, &seed);
            assert_eq!(s, ERROR, "{needle}");
            assert!(out.iter().all(|v| v.is_nan()), "a refused call wrote {out:?}");
            assert!(
                f.log.contains(&format!("fmi2GetDirectionalDerivative: {needle}")),
                "no '{needle}' in {}",
                f.log.dump()
            );
        }
        // NULL arrays with a nonzero length; empty calls are fine.
        // SAFETY: NULL where stated, else valid one-element arrays.
        unsafe {
            let mut out = 0.0;
            let s = abi::get_directional_derivative::<P>(f.c, std::ptr::null(), 1, &phi, 1, &1.0, &mut out);
            assert_eq!(s, ERROR);
            assert!(f.log.contains("argument 'vUnknown_ref' is NULL"));
            let s = abi::get_directional_derivative::<P>(f.c, &der_p, 1, &phi, 1, std::ptr::null(), &mut out);
            assert_eq!(s, ERROR);
            assert!(f.log.contains("argument 'dvKnown' is NULL"));
            let s = abi::get_directional_derivative::<P>(f.c, &der_p, 1, &phi, 1, &1.0, std::ptr::null_mut());
            assert_eq!(s, ERROR);
            assert!(f.log.contains("argument 'dvUnknown' is NULL"));
            let s = abi::get_directional_derivative::<P>(
                f.c,
                std::ptr::null(),
                0,
                std::ptr::null(),
                0,
                std::ptr::null(),
                std::ptr::null_mut(),
            );
            assert_eq!(s, OK);
        }
    }
}

#[test]
fn fmu_state_of_one_interface_is_not_restored_into_the_other() {
    let me = initialized(ME, &[]);
    let cs = initialized(CS, &[]);
    let mut state: fmi2FMUstate = std::ptr::null_mut();
    // SAFETY: live instances; `state` is the ME instance's, serialized and read by the CS one.
    unsafe {
        assert_eq!(abi::get_fmu_state::<P>(me.c, &mut state), OK);
        let mut n = 0;
        assert_eq!(abi::serialized_fmu_state_size::<P>(me.c, state, &mut n), OK);
        let mut bytes = vec![0 as fmi2Byte; n];
        assert_eq!(abi::serialize_fmu_state::<P>(me.c, state, bytes.as_mut_ptr(), n), OK);
        let mut into_cs: fmi2FMUstate = std::ptr::null_mut();
        // Issue 27: refused when deserialized already, so no state is handed out that
        // fmi2SetFMUstate would refuse.
        assert_eq!(abi::de_serialize_fmu_state::<P>(cs.c, bytes.as_ptr(), n, &mut into_cs), ERROR);
        assert!(into_cs.is_null());
        assert!(
            cs.log.contains("ContinuousTimeMode, which a CoSimulation instance never reaches"),
            "{}",
            cs.log.dump()
        );
        // Into an ME instance it restores, states and all.
        let saved = all_states(&me);
        assert_eq!(me.set_states(&state_vector::<P>(&[("phi", 0.7), ("p", 0.8)], 0.9)), OK);
        assert_eq!(abi::set_fmu_state::<P>(me.c, state), OK, "{}", me.log.dump());
        assert_eq!(states(&me), [0.2, 0.05]);
        assert_eq!(all_states(&me), saved);
    }
}

/// The actuator through a master's RK4 (steps of 0.1 ms) from rest under a command beyond its
/// position limit: across the slew at the rate limit, the kink at 0.23 s and the lag towards
/// u_max, the ME state stays within 1e-6 rad/s2 of the exact co-simulation step (docs/model.md
/// §9.4); a command reversal then crosses the rate limit's kink the other way.
#[test]
fn the_actuator_integrated_by_a_master_agrees_with_its_exact_co_simulation_step() {
    type A = ActuatorFmu;
    let u_cmd = fmi_layer_testing::vr::<A>("u_cmd");
    let me = fmi_layer_testing::Fmu::<A>::started(ME, false, 0.0, &[]);
    let cs = fmi_layer_testing::Fmu::<A>::started(CS, false, 0.0, &[]);
    me.ok(me.new_discrete_states().0);
    me.ok(me.enter_continuous_time_mode());
    let (mut t, h) = (0.0, 1e-4);
    let mut x = me.value(me.states(1));
    assert_eq!(x, [0.0]);
    for (command, steps) in [(30.0, 5000), (-5.0, 5000)] {
        me.ok(me.set_real(u_cmd, command));
        cs.ok(cs.set_real(u_cmd, command));
        for _ in 0..steps {
            x = me.rk4(t, &x, h);
            cs.ok(cs.step(t, h));
            t += h;
            me.ok(me.set_time(t));
            me.ok(me.set_states(&x));
            assert_eq!(me.completed_integrator_step(), (OK, 0, 0));
            let y = cs.real(fmi_layer_testing::vr::<A>("u"));
            assert!((x[0] - y).abs() < 1e-6, "t = {t}: ME {} vs CS {y}", x[0]);
        }
    }
    assert!((x[0] + 5.0).abs() < 1e-3, "settled on the command: {x:?}");
}
