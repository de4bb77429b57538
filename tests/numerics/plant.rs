//! Open-loop plant behaviour (docs/model.md §1.5, §1.6) and integrator accuracy.

use std::f64::consts::TAU;

use wingrock::{
    plant::{RollCoefficients, Unresolvable},
    sim::{open_loop, Grid, SimError},
    Aero, Input, Plant, PlantFailure, PlantParams,
};

use wingrock_fmus_testing::start::equivalent_start;

fn undisturbed(alpha: f64, phi0: f64, p0: f64) -> PlantParams {
    PlantParams { aero: Aero { alpha, ..Aero::default() }, ad: 0.0, phi0, p0, ..PlantParams::default() }
}

/// Amplitude max|φ| and mean period (upward zero crossings) over the last `window` seconds.
fn cycle(params: &PlantParams, stop: f64, window: f64) -> (f64, f64) {
    let run = open_loop(params, Grid { step: 0.02, stop }).expect("open loop runs");
    let tail: Vec<_> = run.iter().filter(|s| s.t >= stop - window).collect();
    let amplitude = tail.iter().fold(0.0_f64, |m, s| m.max(s.phi.abs()));
    let ups: Vec<f64> = tail
        .windows(2)
        .filter(|w| w[0].phi < 0.0 && w[1].phi >= 0.0)
        .map(|w| w[0].t - w[0].phi * (w[1].t - w[0].t) / (w[1].phi - w[0].phi))
        .collect();
    let period = (ups[ups.len() - 1] - ups[0]) / (ups.len() - 1) as f64;
    (amplitude, period)
}

#[test]
fn alpha_25_settles_on_the_wing_rock_limit_cycle() {
    for start in [(0.2, 0.05), (0.05, 0.0)] {
        let (a, period) = cycle(&undisturbed(25.0, start.0, start.1), 3000.0, 300.0);
        assert!((a - 0.588).abs() < 0.02 * 0.588, "amplitude {a} from {start:?}");
        assert!((period - 45.0).abs() < 0.05 * 45.0, "period {period}");
    }
}

#[test]
fn alpha_21_5_settles_on_its_limit_cycle() {
    let (a, period) = cycle(&undisturbed(21.5, 0.2, 0.05), 4000.0, 300.0);
    assert!((a - 0.507).abs() < 0.02 * 0.507, "amplitude {a}");
    assert!((period - 52.0).abs() < 0.05 * 52.0, "period {period}");
}

#[test]
fn alpha_15_origin_is_stable_inside_the_unstable_cycle() {
    let run = open_loop(&undisturbed(15.0, 0.2, 0.0), Grid { step: 0.05, stop: 1500.0 }).unwrap();
    let late = run.iter().filter(|s| s.t > 1300.0).fold(0.0_f64, |m, s| m.max(s.phi.abs()));
    assert!(late < 2e-3, "phi should decay, still {late}");
    // The unstable cycle sits at ≈ 0.31 rad: just inside decays, just outside escapes.
    assert!(open_loop(&undisturbed(15.0, 0.29, 0.0), Grid { step: 0.05, stop: 1500.0 }).is_ok());
    assert!(matches!(
        open_loop(&undisturbed(15.0, 0.33, 0.0), Grid { step: 0.05, stop: 1500.0 }),
        Err(SimError::Plant { .. })
    ));
}

#[test]
fn large_case_open_loop_is_refused_not_nan() {
    let params = PlantParams { phi0: 1.8, p0: 1.0, ..PlantParams::default() };
    match open_loop(&params, Grid { step: 1e-3, stop: 20.0 }) {
        Err(SimError::Plant { error, completed }) => {
            assert!(error.time > 0.0 && error.time < 20.0, "{error}");
            assert!(error.phi.is_finite() && error.p.is_finite());
            assert!(completed > 0);
            let text = error.to_string();
            assert!(text.contains("t = ") && text.contains("phi = "), "{text}");
        }
        other => panic!("expected a refused step, got {:?}", other.map(|r| r.len())),
    }
}

/// Classical RK4 with fine fixed substeps, the reference for the accuracy test.
#[allow(clippy::too_many_arguments)]
fn rk4_reference(k: RollCoefficients, ad: f64, wd: f64, y: &mut [f64; 2], t0: f64, h: f64, u: Input, n: usize) {
    let rhs = |t: f64, y: [f64; 2]| [y[1], k.f(y[0], y[1]) + u.value + u.rate * (t - t0) + ad * (wd * t).cos()];
    let dt = h / n as f64;
    for i in 0..n {
        let t = t0 + i as f64 * dt;
        let k1 = rhs(t, *y);
        let k2 = rhs(t + dt / 2.0, [y[0] + dt / 2.0 * k1[0], y[1] + dt / 2.0 * k1[1]]);
        let k3 = rhs(t + dt / 2.0, [y[0] + dt / 2.0 * k2[0], y[1] + dt / 2.0 * k2[1]]);
        let k4 = rhs(t + dt, [y[0] + dt * k3[0], y[1] + dt * k3[1]]);
        for j in 0..2 {
            y[j] += dt / 6.0 * (k1[j] + 2.0 * k2[j] + 2.0 * k3[j] + k4[j]);
        }
    }
}

#[test]
fn integrator_matches_a_fine_rk4_reference_to_1e_8_over_20_s() {
    // A rich held input: u changes every communication step, the disturbance runs at 10 rad/s.
    for (phi0, p0, h) in [(0.2, 0.05, 1e-3_f64), (1.0, -2.0, 1e-2)] {
        let params = PlantParams { phi0, p0, ..PlantParams::default() };
        let mut plant = Plant::new(&params).unwrap();
        let mut reference = [phi0, p0];
        let n = (20.0 / h).round() as usize;
        let mut worst = 0.0_f64;
        for i in 0..n {
            let t = i as f64 * h;
            let u = -3.0 * plant.phi - 2.0 * plant.p + (3.0 * t).sin();
            plant.step(t, h, Input::held(u), Input::held(0.0)).unwrap();
            rk4_reference(
                plant.coefficients,
                params.ad,
                params.omega_d,
                &mut reference,
                t,
                h,
                Input::held(u),
                (h / 1e-5) as usize,
            );
            worst = worst.max((plant.phi - reference[0]).abs()).max((plant.p - reference[1]).abs());
        }
        assert!(worst < 1e-8, "max deviation {worst} at h = {h}");
    }
}

#[test]
fn paper_cases_in_closed_loop_match_a_fine_rk4_reference_to_1e_8_rad() {
    // The plant as the FMU integrates it (Dormand–Prince, one substep per 1 ms step here) against
    // RK4 with 100 substeps per step, each driven by its own MF-SMC: the plant's error inside the
    // loop it runs in, over the paper's 20 s (measured 2e-12 rad at the default tolerances).
    use wingrock::{cases::paper_cases, Controller, ControllerParams, Reference};
    let h = 1e-3;
    for case in paper_cases() {
        let mut plant = Plant::new(&case.plant).unwrap();
        let mut reference = [case.plant.phi0, case.plant.p0];
        let (mut ctrl, mut ctrl_ref) = (
            Controller::new(ControllerParams::default()).unwrap(),
            Controller::new(ControllerParams::default()).unwrap(),
        );
        let mut worst = 0.0_f64;
        for k in 0..20_000 {
            let t = k as f64 * h;
            let u = ctrl.checked_sample(t, plant.phi, plant.p, Reference::default()).unwrap().u;
            ctrl.advance(t, h).unwrap();
            let u_ref = ctrl_ref.checked_sample(t, reference[0], reference[1], Reference::default()).unwrap().u;
            ctrl_ref.advance(t, h).unwrap();
            plant.step(t, h, Input::held(u), Input::held(0.0)).unwrap();
            let (ad, wd) = (case.plant.ad, case.plant.omega_d);
            rk4_reference(plant.coefficients, ad, wd, &mut reference, t, h, Input::held(u_ref), 100);
            worst = worst.max((plant.phi - reference[0]).abs());
        }
        assert!(worst <= 1e-8, "{}: max |phi - reference| = {worst:e} rad", case.name);
    }
}

#[test]
fn one_long_communication_step_matches_many_short_ones() {
    // A cold start over 500 s in one step must not be mistaken for a runaway.
    let params = undisturbed(25.0, 0.2, 0.05);
    let mut long = Plant::new(&params).unwrap();
    long.step(0.0, 500.0, Input::held(0.0), Input::held(0.0)).unwrap();
    let mut short = Plant::new(&params).unwrap();
    for k in 0..500 {
        short.step(k as f64, 1.0, Input::held(0.0), Input::held(0.0)).unwrap();
    }
    assert!((long.phi - short.phi).abs() < 1e-7 && (long.p - short.p).abs() < 1e-7, "{long:?} vs {short:?}");
}

#[test]
fn input_rates_extrapolate_linearly_over_the_step() {
    // A master's first input derivative: u(τ) = u + rate·(τ − t) over one 0.1 s step.
    let params = PlantParams::default();
    let u = Input { value: 2.0, rate: -30.0 };
    let mut ramped = Plant::new(&params).unwrap();
    ramped.step(1.0, 0.1, u, Input::held(0.5)).unwrap();
    let mut reference = [params.phi0, params.p0];
    let k = ramped.coefficients;
    let d = Input { value: u.value + 0.5, rate: u.rate };
    rk4_reference(k, params.ad, params.omega_d, &mut reference, 1.0, 0.1, d, 10_000);
    assert!((ramped.phi - reference[0]).abs() < 1e-10 && (ramped.p - reference[1]).abs() < 1e-10);
    let mut held = Plant::new(&params).unwrap();
    held.step(1.0, 0.1, Input::held(2.0), Input::held(0.5)).unwrap();
    assert!((held.p - ramped.p).abs() > 0.1, "the rate must matter: {} vs {}", held.p, ramped.p);
}

#[test]
fn plant_parameters_are_validated_by_name() {
    let bad = |f: fn(&mut PlantParams)| {
        let mut p = PlantParams::default();
        f(&mut p);
        Plant::new(&p).expect_err("should be rejected").name
    };
    assert_eq!(bad(|p| p.aero.alpha = 14.0), "alpha");
    assert_eq!(bad(|p| p.aero.alpha = f64::NAN), "alpha");
    assert_eq!(bad(|p| p.aero.c = f64::INFINITY), "C");
    assert_eq!(bad(|p| p.aero.d = f64::NAN), "D");
    assert_eq!(bad(|p| p.ad = f64::NAN), "Ad");
    assert_eq!(bad(|p| p.omega_d = f64::INFINITY), "omega_d");
    assert_eq!(bad(|p| p.phi0 = f64::NAN), "phi0");
    assert_eq!(bad(|p| p.p0 = 1e9), "p0");
    assert_eq!(
        bad(|p| {
            p.aero.custom_coefficients = true;
            p.aero.a[0] = f64::NAN
        }),
        "a1"
    );
}

/// (φ, p) after each of `n` steps of `h` from `start`, under the feedback u = −3φ − 2p.
fn feedback_run(params: &PlantParams, start: f64, h: f64, n: usize) -> Vec<[f64; 2]> {
    let mut plant = Plant::new(params).unwrap();
    (0..n)
        .map(|k| {
            let u = -3.0 * plant.phi - 2.0 * plant.p;
            let t = start + k as f64 * h;
            plant.step(t, h, Input::held(u), Input::held(0.0)).unwrap_or_else(|e| panic!("from t0 = {start}: {e}"));
            [plant.phi, plant.p]
        })
        .collect()
}

#[test]
fn a_run_is_the_same_at_any_start_of_the_time_axis() {
    // The same 20 s run from t0 and from the start in [0, 2π/ωd) with t0's disturbance phase,
    // in steps of 2^-10 s: t0 + k·h and start + k·h are exact doubles, so the inputs force no
    // phase error at all, and the precision of t0 (ulp(1.7e9 s) = 2.4e-7 s, 2.4e-6 rad of phase
    // at 10 rad/s) may not show. The two runs see the same disturbance to ωd·2^-49 rad (the grid
    // of the equivalent start) plus an ulp of each step's phase; a phase shift δ moves the state
    // by at most δ times the disturbance's own amplitude in it (Ad/ωd = 0.1 rad/s in p here:
    // Ad = 1e3 at ωd = 1e4 moves p as much as Ad = 1 at 10 rad/s), so by Ad·2^-49 ≤ 1.8e-12, and
    // the integrator adds its own error (~1e-12 against RK4): bound 1e-10 (measured: 0, 2e-15,
    // 2e-16 and 2.9e-12).
    let h = 2f64.powi(-10);
    let n = (20.0 / h) as usize;
    for (omega_d, ad, t0) in [(10.0, 1.0, 0.0), (10.0, 1.0, 1e6), (10.0, 1.0, 1.7e9), (1e4, 1e3, 1e8)] {
        let params = PlantParams { ad, omega_d, ..PlantParams::default() };
        let start = equivalent_start(omega_d, t0);
        let (late, early) = (feedback_run(&params, t0, h, n), feedback_run(&params, start, h, n));
        let worst =
            late.iter().zip(&early).fold(0.0_f64, |m, (a, b)| m.max((a[0] - b[0]).abs()).max((a[1] - b[1]).abs()));
        assert!(worst <= 1e-10, "omega_d {omega_d}, t0 {t0} vs {start}: max |x - x_early| = {worst:e}");
        // The disturbance matters: a start a quarter period off gives another trajectory.
        let off = feedback_run(&params, start + TAU / omega_d / 4.0, h, n);
        let moved = off.iter().zip(&early).fold(0.0_f64, |m, (a, b)| m.max((a[1] - b[1]).abs()));
        assert!(moved > 1e-3, "omega_d {omega_d}: the phase moved p by only {moved:e}");
    }
}

#[test]
fn a_step_too_stiff_to_resolve_says_so() {
    // μ1 = C·a2 − D = −3.5e19 1/s: p decays in 3e-20 s, the state stays bounded, but an explicit
    // integrator needs steps below 1e-19 s. Not an escape: the step cannot be resolved.
    let mut aero = Aero { custom_coefficients: true, ..Aero::default() };
    aero.a[1] = -1e20;
    let mut plant = Plant::new(&PlantParams { aero, ..PlantParams::default() }).unwrap();
    let e = plant.step(5.0, 1e-3, Input::held(0.0), Input::held(0.0)).unwrap_err();
    assert!(matches!(e.cause, PlantFailure::Unresolvable(Unresolvable::StepSizeCollapse { .. })), "{e:?}");
    let text = e.to_string();
    assert!(text.starts_with("the step cannot be resolved at t = 5"), "{text}");
    assert!(text.contains("step size fell below 1e-14 s") && !text.contains("ran away"), "{text}");
    assert_eq!((plant.phi, plant.p, e.step_start), (0.2, 0.05, 5.0), "the state stays");
    // A communication step far too long for a 1e4 rad/s disturbance: the budget runs out.
    let mut fast = Plant::new(&PlantParams { omega_d: 1e4, ..PlantParams::default() }).unwrap();
    let e = fast.step(0.0, 100.0, Input::held(0.0), Input::held(0.0)).unwrap_err();
    assert_eq!(e.cause, PlantFailure::Unresolvable(Unresolvable::TooManySubsteps), "{e:?}");
    assert!(e.to_string().starts_with("the step cannot be resolved at t = "), "{e}");
    // A phase beyond the range of doubles.
    let mut far = Plant::new(&PlantParams { omega_d: 1e4, ..PlantParams::default() }).unwrap();
    let e = far.step(1e305, 1e300, Input::held(0.0), Input::held(0.0)).unwrap_err();
    assert_eq!(e.cause, PlantFailure::Unresolvable(Unresolvable::PhaseOverflow), "{e:?}");
}
