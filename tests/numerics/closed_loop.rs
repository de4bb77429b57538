//! The paper's cases through the monolithic loop (docs/model.md §3, §4), projections, limits, chattering
//! (the CLI's tests are in cli/tests/).

use wingrock::{
    cases::paper_cases,
    metrics::RunMetrics,
    sim::{run_closed_loop, simulate, simulate_ordered, Grid, Ordering},
    Algorithm, Controller, ControllerParams, Plant, PlantParams, Reference,
};

const GRID: Grid = Grid { step: 1e-3, stop: 20.0 };

#[test]
fn mfsmc_meets_the_acceptance_figures_in_all_six_cases() {
    for case in paper_cases() {
        let samples = simulate(&case.plant, &ControllerParams::default(), GRID).unwrap();
        assert_eq!(samples.len(), 20_001);
        let m = RunMetrics::of(&samples);
        assert!(m.finite, "{}: NaN", case.name);
        assert!(m.settling_position.is_some_and(|t| t <= 2.0), "{}: {m:?}", case.name);
        assert!(m.settling_velocity.is_some_and(|t| t <= 1.0), "{}: {m:?}", case.name);
        assert!(m.rms_e1 <= 3e-3, "{}: {m:?}", case.name);
    }
}

#[test]
fn mfsmc_is_free_of_the_chattering_of_sign_smc() {
    for case in paper_cases() {
        let chattering = |c: ControllerParams| RunMetrics::of(&simulate(&case.plant, &c, GRID).unwrap()).chattering;
        let mfsmc = chattering(ControllerParams::default());
        let sign_smc = chattering(ControllerParams {
            algorithm: Algorithm::Smc,
            phi_boundary: 0.0,
            model: case.plant.aero.clone(),
            ..ControllerParams::default()
        });
        assert!(sign_smc > 5.0 * mfsmc, "{}: sign-SMC {sign_smc} vs MF-SMC {mfsmc}", case.name);
    }
}

#[test]
fn baselines_track_with_the_true_model_and_fixed_sets() {
    let case = &paper_cases()[5]; // alpha 25, large
    for algorithm in [Algorithm::Afsmc, Algorithm::Smc] {
        let c = ControllerParams { algorithm, model: case.plant.aero.clone(), ..ControllerParams::default() };
        let m = RunMetrics::of(&simulate(&case.plant, &c, GRID).unwrap());
        assert!(m.settling_position.is_some_and(|t| t <= 2.0) && m.rms_e1 < 3e-3, "{algorithm}: {m:?}");
    }
}

#[test]
fn projections_hold_when_the_adaptation_pushes_against_them() {
    let plant = PlantParams { phi0: 1.8, p0: 1.0, ..PlantParams::default() };
    let params = ControllerParams {
        gamma_f: 1e4,
        gamma_c: 50.0,
        gamma_sigma: 50.0,
        m_f: 1.0,
        m_c: 1.2,
        sigma_min: 0.8,
        sigma_max: 1.5,
        ..ControllerParams::default()
    };
    let (mut peak_theta, mut c_hit, mut sigma_lo_hit, mut sigma_hi_hit) = (0.0_f64, false, false, false);
    let mut p = Plant::new(&plant).unwrap();
    let mut c = Controller::new(params.clone()).unwrap();
    run_closed_loop(&mut p, &mut c, Grid { step: 1e-3, stop: 5.0 }.points(), Reference::default(), |_, _, ctrl| {
        let fz = ctrl.fuzzy();
        let norm = fz.theta.iter().map(|t| t * t).sum::<f64>().sqrt();
        assert!(norm <= params.m_f * (1.0 + 1e-12), "|theta| = {norm}");
        peak_theta = peak_theta.max(norm);
        for &ci in fz.c {
            assert!(ci.abs() <= params.m_c, "c = {ci}");
            c_hit |= ci.abs() == params.m_c;
        }
        for &s in fz.sigma {
            assert!((params.sigma_min..=params.sigma_max).contains(&s), "sigma = {s}");
            sigma_lo_hit |= s == params.sigma_min;
            sigma_hi_hit |= s == params.sigma_max;
        }
    })
    .unwrap();
    // The test only means something if every bound was reached.
    assert!(
        peak_theta > 0.999 * params.m_f && c_hit && (sigma_lo_hit || sigma_hi_hit),
        "{peak_theta} {c_hit} {sigma_lo_hit} {sigma_hi_hit}"
    );
}

#[test]
fn actuator_limit_is_respected() {
    let case = &paper_cases()[4]; // alpha 25, small
    for algorithm in Algorithm::ALL {
        let c =
            ControllerParams { algorithm, u_max: 30.0, model: case.plant.aero.clone(), ..ControllerParams::default() };
        let samples = simulate(&case.plant, &c, Grid { step: 1e-3, stop: 5.0 }).unwrap();
        let peak = samples.iter().fold(0.0_f64, |m, s| m.max(s.u.abs()));
        assert_eq!(peak, 30.0, "{algorithm}: the limit should bind and hold");
    }
    // In the large case 50 rad/s² cannot hold the cubic roll moment: the run is refused, not NaN.
    let large = &paper_cases()[5];
    let c = ControllerParams { u_max: 50.0, ..ControllerParams::default() };
    assert!(matches!(simulate(&large.plant, &c, GRID), Err(wingrock::sim::SimError::Plant { .. })));
}

/// The step limits of docs/using.md (the map `results/step_map_*.csv` of `scripts/study.sh`): the largest
/// 1 ms-multiple step at which the large start at α = 25 runs to 20 s, per ordering.
const STEP_LIMITS_MS: [(Ordering, u32); 2] = [(Ordering::GaussSeidel, 7), (Ordering::Jacobi, 3)];

#[test]
fn large_start_step_limits_hold_at_the_boundary_and_the_docs_state_them() {
    let large = &paper_cases()[5];
    assert_eq!(large.name, "alpha25_large");
    for (ordering, ms) in STEP_LIMITS_MS {
        let run = |ms: u32| {
            let grid = Grid { step: ms as f64 * 1e-3, stop: 20.0 };
            simulate_ordered(&large.plant, &ControllerParams::default(), grid, ordering)
        };
        let last = run(ms).unwrap_or_else(|e| panic!("{ordering} at {ms} ms: {e}"));
        assert!(RunMetrics::of(&last).finite, "{ordering} at {ms} ms");
        assert!(
            matches!(run(ms + 1), Err(wingrock::sim::SimError::Plant { .. })),
            "{ordering} at {} ms should run away",
            ms + 1
        );
    }
    let page = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/docs/using.md")).unwrap();
    let [(_, gs), (_, jacobi)] = STEP_LIMITS_MS;
    let claim = format!("h ≤ {jacobi} ms in Jacobi order and ≤ {gs} ms in Gauss–Seidel order");
    assert!(page.contains(&claim), "docs/using.md should say \"{claim}\"");
}

#[test]
fn jacobi_feeds_back_the_previous_points_measurement() {
    // With Jacobi ordering u_k is the controller's answer at t_k to (phi, p) of t_{k-1}: the
    // Gauss-Seidel controller fed the delayed measurement reproduces it bit for bit.
    let case = &paper_cases()[5];
    let grid = Grid { step: 2e-3, stop: 1.0 };
    let jacobi = simulate_ordered(&case.plant, &ControllerParams::default(), grid, Ordering::Jacobi).unwrap();
    let gs = simulate(&case.plant, &ControllerParams::default(), grid).unwrap();
    assert_eq!(jacobi.len(), gs.len());
    assert_eq!((jacobi[0].e1, jacobi[0].phi), (0.0, case.plant.phi0), "u_0 from the controller's start inputs 0");
    let mut ctrl = Controller::new(ControllerParams::default()).unwrap();
    for (k, (t, h)) in grid.points().enumerate() {
        let (phi, p) = if k == 0 { (0.0, 0.0) } else { (jacobi[k - 1].phi, jacobi[k - 1].p) };
        let out = ctrl.checked_sample(t, phi, p, Reference::default()).unwrap();
        assert_eq!((out.u, out.e1), (jacobi[k].u, jacobi[k].e1), "point {k}");
        if let Some(h) = h {
            ctrl.checked_sample(t, jacobi[k].phi, jacobi[k].p, Reference::default()).unwrap();
            ctrl.advance(t, h).unwrap();
        }
    }
    let gap = jacobi.iter().zip(&gs).map(|(a, b)| (a.phi - b.phi).abs()).fold(0.0, f64::max);
    assert!(gap > 1e-4, "the orderings should differ (max |phi diff| {gap:e})");
}

#[test]
fn samples_carry_the_nominal_times_k_times_h() {
    let grid = Grid { step: 1e-3, stop: 20.0 };
    let samples = simulate(&PlantParams::default(), &ControllerParams::default(), Grid { stop: 1.0, ..grid }).unwrap();
    for (k, s) in samples.iter().enumerate() {
        assert_eq!(s.t, k as f64 / 1000.0, "point {k}");
    }
    // The master's clock (t += h) drifts by rounding; the nominal times do not.
    let (clock, _) = grid.points().last().unwrap();
    assert_ne!(clock, 20.0);
    assert_eq!((grid.time(9), grid.time(19_999), grid.time(20_000)), (0.009, 19.999, 20.0));
    let odd = Grid { step: 3e-3, stop: 20.0 };
    assert_eq!((odd.steps(), odd.time(3), odd.time(6666), odd.time(6667)), (6667, 0.009, 19.998, 20.0));
    let third = Grid { step: 1.0 / 3.0, stop: 1.0 };
    assert_eq!((third.time(1), third.time(3)), (1.0 / 3.0, 1.0));
    assert_eq!(Grid { step: 2.5, stop: 10.0 }.time(3), 7.5);
}
