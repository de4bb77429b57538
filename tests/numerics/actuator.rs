//! The three-block loop controller → actuator → plant (docs/model.md §9.7): what MF-SMC with the
//! paper's gains does through the actuator at τ = 10, 20 and 50 ms, stated as found.

use wingrock::{
    cases::{paper_cases, Case},
    metrics::{RunMetrics, POSITION_TOL},
    sim::{run_grid_with, simulate, simulate_actuated, Grid, LoopError, Ordering, Sample},
    Actuator, ActuatorParams, Controller, ControllerParams, PlantFailure,
};

const GRID: Grid = Grid { step: 1e-3, stop: 20.0 };
const TAUS: [f64; 3] = [0.01, 0.02, 0.05];

/// A run of the three-block loop: the samples up to the end or the refused step, and the time
/// of the plant's runaway if it ran away.
struct Run {
    samples: Vec<Sample>,
    runaway: Option<f64>,
}

fn run(case: &Case, actuator: &ActuatorParams) -> Run {
    run_with(case, actuator, ControllerParams::default())
}

fn run_with(case: &Case, actuator: &ActuatorParams, controller: ControllerParams) -> Run {
    let mut plant = wingrock::Plant::new(&case.plant).unwrap();
    let mut act = Actuator::new(actuator).unwrap();
    let mut ctrl = Controller::new(controller).unwrap();
    let (samples, result) =
        run_grid_with(&mut plant, Some(&mut act), &mut ctrl, GRID, Default::default(), Ordering::GaussSeidel);
    let runaway = match result {
        Ok(()) => None,
        Err(LoopError::Plant(e)) if e.cause == PlantFailure::Runaway => Some(e.time),
        Err(e) => panic!("{}: {e}", case.name),
    };
    Run { samples, runaway }
}

/// docs/model.md §4's acceptance figures for `mfsmc`: position settling ≤ 2 s, RMS e1 ≤ 3e-3 rad.
fn meets_the_figures(r: &Run) -> bool {
    let m = RunMetrics::of(&r.samples);
    r.runaway.is_none() && m.finite && m.settling_position.is_some_and(|t| t <= 2.0) && m.rms_e1 <= 3e-3
}

fn peak(r: &Run, f: fn(&Sample) -> f64) -> f64 {
    r.samples.iter().fold(0.0, |m, s| m.max(f(s).abs()))
}

/// The finding: with the default actuator (±20 rad/s², 80 rad/s³) MF-SMC with the paper's gains
/// suppresses wing rock in none of the six cases, at any of the three time constants. The
/// controller does not know the limits: its command winds up far beyond u_max while the applied u
/// stays within it; where the origin is unstable (21.5°, 25°, the wing-rock angles) the roll runs
/// away within 2 s, at 15° the loop stays bounded but φ does not follow the reference.
#[test]
fn mf_smc_does_not_suppress_wing_rock_through_the_default_actuator_at_10_20_or_50_ms() {
    for tau in TAUS {
        let actuator = ActuatorParams { tau, ..ActuatorParams::default() };
        for case in paper_cases() {
            let what = format!("{} at tau = {} ms", case.name, tau * 1e3);
            let r = run(&case, &actuator);
            assert!(
                !meets_the_figures(&r),
                "{what}: MF-SMC now tracks through the actuator: update docs/model.md §9.7"
            );
            assert!(peak(&r, |s| s.u_applied) <= actuator.u_max, "{what}: the applied u left the position limit");
            assert!(peak(&r, |s| s.u) > 1e3 * actuator.u_max, "{what}: the command no longer winds up");
            if case.alpha == 15.0 {
                let rms = RunMetrics::of(&r.samples).rms_e1;
                assert!(r.runaway.is_none() && rms > 1.0, "{what}: bounded, off the reference: {rms}");
            } else {
                let limit = if case.initial == "small" { 2.0 } else { 1.0 };
                assert!(r.runaway.is_some_and(|t| t < limit), "{what}: runaway before {limit} s: {:?}", r.runaway);
            }
        }
    }
}

/// Wing rock itself, without the tracking task: the wings held level (φd = 0) from the open-loop
/// limit cycle's amplitude (docs/model.md §1.5) at the rolls' turning point. Through the default
/// actuator the roll runs away within 1 s at every τ of the study; without it MF-SMC levels the
/// wings.
#[test]
fn mf_smc_does_not_level_the_wings_from_the_limit_cycle_through_the_default_actuator() {
    let level = ControllerParams { ref_amplitude: 0.0, ..ControllerParams::default() };
    for (alpha, amplitude) in [(21.5, 0.507), (25.0, 0.588)] {
        let mut case = paper_cases().into_iter().find(|c| c.alpha == alpha).unwrap();
        (case.plant.phi0, case.plant.p0) = (amplitude, 0.0);
        let free = simulate(&case.plant, &level, GRID).unwrap();
        assert!(free.iter().filter(|s| s.t >= 10.0).all(|s| s.phi.abs() < POSITION_TOL), "alpha {alpha}, no actuator");
        for tau in TAUS {
            let r = run_with(&case, &ActuatorParams { tau, ..ActuatorParams::default() }, level.clone());
            assert!(r.runaway.is_some_and(|t| t < 1.0), "alpha {alpha}, tau {tau}: {:?}", r.runaway);
        }
    }
}

/// What breaks the loop is the rate limit, not the lag: the lag alone (at every τ of the study)
/// and the lag with the position limit keep the three small cases within §4's figures, and a rate
/// limit of 200 rad/s³ does too at 50 ms; the default limits with a lag of 0.1 ms fail as with
/// the study's lags. The large cases at 21.5° and 25° run away even through the lag alone:
/// their start command of about 2,200 rad/s² (docs/model.md §2.6) cannot pass any of these lags.
#[test]
fn the_rate_limit_breaks_the_loop_the_lag_alone_does_not_in_the_small_cases() {
    let lifted = ActuatorParams { rate_max: 1e12, u_max: 1e9, ..ActuatorParams::default() };
    for case in paper_cases() {
        for tau in TAUS {
            let what = format!("{} at tau = {} ms", case.name, tau * 1e3);
            let lag = run(&case, &ActuatorParams { tau, ..lifted.clone() });
            let clipped = run(&case, &ActuatorParams { tau, u_max: 20.0, ..lifted.clone() });
            if case.initial == "small" {
                assert!(meets_the_figures(&lag), "{what}, lag alone");
                assert!(meets_the_figures(&clipped), "{what}, lag and position limit");
            } else if case.alpha != 15.0 {
                assert!(lag.runaway.is_some_and(|t| t < 0.1), "{what}, lag alone: {:?}", lag.runaway);
            }
        }
        if case.initial == "small" {
            let faster = ActuatorParams { tau: 0.05, rate_max: 200.0, ..ActuatorParams::default() };
            assert!(meets_the_figures(&run(&case, &faster)), "{}: rate_max 200 rad/s3 at 50 ms", case.name);
        }
        let limits = run(&case, &ActuatorParams { tau: 1e-4, ..ActuatorParams::default() });
        assert!(!meets_the_figures(&limits), "{}: the default limits with a lag of 0.1 ms", case.name);
        assert_eq!(limits.runaway.is_some(), case.alpha != 15.0, "{}: {:?}", case.name, limits.runaway);
    }
}

/// The loop without the stage is the two-block loop, bit for bit; with it, the plant's u is the
/// actuator's output at each point, and an actuator that passes the command through (a lag far
/// shorter than the step, no limit within reach) gives the two-block result one step late.
#[test]
fn the_actuator_stage_is_optional_and_sits_between_controller_and_plant() {
    let case = &paper_cases()[4]; // alpha 25, small
    let grid = Grid { step: 1e-3, stop: 2.0 };
    let two = simulate(&case.plant, &ControllerParams::default(), grid).unwrap();
    assert!(two.iter().all(|s| s.u_applied == s.u), "without the stage the plant gets u");
    let mut plant = wingrock::Plant::new(&case.plant).unwrap();
    let mut ctrl = Controller::new(ControllerParams::default()).unwrap();
    let (again, result) = run_grid_with(&mut plant, None, &mut ctrl, grid, Default::default(), Ordering::GaussSeidel);
    result.unwrap();
    assert_eq!(again, two);

    let through = ActuatorParams { tau: 1e-9, rate_max: 1e15, u_max: 1e9, ..ActuatorParams::default() };
    let three =
        simulate_actuated(&case.plant, &through, &ControllerParams::default(), grid, Ordering::GaussSeidel).unwrap();
    assert_eq!(three[0].u_applied, 0.0, "u0");
    for k in 1..three.len() {
        assert!((three[k].u_applied - three[k - 1].u).abs() <= 1e-9 * three[k - 1].u.abs().max(1.0), "point {k}");
    }
    // One step of delay at 1 ms changes the small case little.
    let m = RunMetrics::of(&three);
    assert!(m.settling_position.is_some_and(|t| t <= 2.0) && three.last().unwrap().e1.abs() < POSITION_TOL, "{m:?}");
}
