//! The Co-Simulation plant at a UNIX-time start (issue 16, defect 4): from startTime = 1.7e9 s it
//! steps as it does near t = 0, and a step it cannot resolve says so.

use crate::common;

use std::ffi::CString;

use common::{initialized_at, vr};
use fmi_layer::{status_of, Instance, Status};
use wingrock_fmus::PlantFmu;
use wingrock_fmus_testing::start::equivalent_start;

/// (φ, p) after each of `n` steps of `h` of the default plant from `t0`, the communication points
/// t0 + k·h as a master computes them.
fn cs_run(t0: f64, h: f64, n: usize) -> Vec<[f64; 2]> {
    let mut fmu = initialized_at::<PlantFmu>(t0, &[]);
    let state = [vr::<PlantFmu>("phi"), vr::<PlantFmu>("p")];
    (0..n)
        .map(|k| {
            let t = t0 + k as f64 * h;
            let r = fmu.do_step(t, h);
            assert_eq!(status_of(&r), Status::Ok, "step {k} from t = {t}: {r:?}");
            let mut x = [0.0; 2];
            assert_eq!(status_of(&fmu.get_real(&state, &mut x)), Status::Ok);
            x
        })
        .collect()
}

fn max_difference(a: &[[f64; 2]], b: &[[f64; 2]]) -> f64 {
    a.iter().zip(b).fold(0.0_f64, |m, (a, b)| m.max((a[0] - b[0]).abs()).max((a[1] - b[1]).abs()))
}

#[test]
fn the_cs_plant_steps_from_a_unix_time_start_as_from_near_zero() {
    let (t0, omega_d, ad) = (1.7e9, 10.0, 1.0); // the defaults' disturbance
    let early = equivalent_start(omega_d, t0);
    // Steps of 2^-10 s: every communication point is exact, so the runs agree to the bound of
    // tests/numerics/plant.rs (1e-10: the integrator's error, not the precision of t0).
    let h = 2f64.powi(-10);
    let d = max_difference(&cs_run(t0, h, 1100), &cs_run(early, h, 1100));
    assert!(d <= 1e-10, "steps of 2^-10 s: max |x - x_early| = {d:e}");
    // Steps of 1 ms: t0 + k·h rounds to ulp(t0) = 2^-22 s, so each step starts up to 2^-23 s off
    // its exact time (the run from `early` is off by 1e-16 s at most). That shifts the disturbance
    // by at most E = Ad·ωd·2^-23 = 1.2e-6 rad/s², which over T = 1.1 s moves p by ≤ E·T and φ by
    // ≤ E·T²/2 (the plant's own dynamics add < 10 % over 1 s): bound 2·E·T.
    let (h, n) = (1e-3, 1100);
    let bound = 2.0 * ad * omega_d * 2f64.powi(-23) * (n as f64 * h);
    let d = max_difference(&cs_run(t0, h, n), &cs_run(early, h, n));
    assert!(d <= bound, "steps of 1 ms: max |x - x_early| = {d:e} > {bound:e}");
}

#[test]
fn a_cs_step_that_cannot_be_resolved_says_so() {
    // Custom coefficients with μ1 = C·a2 − D = −3.5e19 1/s: the state is bounded and decays, but
    // is too stiff for the integrator. Not an escape: the message must say what it is.
    let t0 = 1.7e9;
    let mut fmu = Instance::<PlantFmu>::new(CString::new("plant").unwrap(), None, std::ptr::null_mut(), false, None);
    assert_eq!(status_of(&fmu.setup_experiment(None, t0, None)), Status::Ok);
    assert_eq!(status_of(&fmu.set_boolean(&[vr::<PlantFmu>("custom_coefficients")], &[1])), Status::Ok);
    assert_eq!(status_of(&fmu.set_real(&[vr::<PlantFmu>("a2")], &[-1e20])), Status::Ok);
    assert_eq!(status_of(&fmu.enter_initialization_mode()), Status::Ok);
    assert_eq!(status_of(&fmu.exit_initialization_mode()), Status::Ok);
    let r = fmu.do_step(t0, 1e-3).unwrap_err();
    // Every plant step failure ends the run (fmi2Discard + fmi2Terminated); the message says which.
    assert_eq!(r.status, Status::Discard, "{r:?}");
    assert!(r.message.contains("the step cannot be resolved at t = 1700000000"), "{}", r.message);
    assert!(!r.message.contains("ran away"), "{}", r.message);
}
