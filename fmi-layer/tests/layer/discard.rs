//! Issue 16, in the generic layer: a model's `Verdict::Terminate` in fmi2DoStep ends the
//! co-simulation the FMI 2.0 way (§4.2.3, §4.2.4): fmi2Discard, always logged; fmi2Terminated true
//! and fmi2LastSuccessfulTime the start of the step, whose state stays readable; no further step,
//! the StepFailed functions; both flags travel with the FMU state; fmi2Reset clears them. A
//! `Verdict::Error` stays fmi2Error with fmi2Terminated false.
use crate::common;

use std::ptr::null_mut;

use common::*;
use fmi_layer::abi;
use fmi_layer::ffi::*;

const OK: u32 = fmi2Status_fmi2OK;
const DISCARD: u32 = fmi2Status_fmi2Discard;
const ERROR: u32 = fmi2Status_fmi2Error;

fn terminated(f: &Fmu) -> (u32, i32) {
    let mut b = 7;
    // SAFETY: live instance and out-argument.
    let s = unsafe { abi::get_boolean_status::<Lag>(f.c, fmi2StatusKind_fmi2Terminated, &mut b) };
    (s, b)
}

fn last_successful_time(f: &Fmu) -> (u32, f64) {
    let mut t = f64::NAN;
    // SAFETY: live instance and out-argument.
    let s = unsafe { abi::get_real_status::<Lag>(f.c, fmi2StatusKind_fmi2LastSuccessfulTime, &mut t) };
    (s, t)
}

#[test]
fn a_terminating_step_returns_discard_and_ends_the_run() {
    let f = Fmu::instantiate(fmi2Type_fmi2CoSimulation, false); // logging off
    assert_eq!((f.setup(0.0, Some(10.0)), f.enter(), f.exit()), (OK, OK, OK));
    assert_eq!(f.set_real(VR_U, 1.0), OK);
    assert_eq!((f.step(0.0, 0.5), f.step(0.5, 0.5)), (OK, OK));
    let y = f.real(VR_Y);
    let mut before = null_mut();
    assert_eq!(f.get_state(&mut before), OK);
    assert_eq!(f.set_real(VR_U, END_INPUT), OK);
    f.log.take();
    assert_eq!(f.step(1.0, 0.5), DISCARD);
    let log = f.log.take();
    assert_eq!(log.len(), 1, "{log:?}");
    assert_eq!(log[0].0, DISCARD);
    assert_eq!(log[0].1, "logStatusDiscard");
    assert_eq!(
        log[0].2,
        "fmi2DoStep: step from t=1 with h=0.5 ended the simulation: u = 777 ends the simulation at t = 1; \
         fmi2Terminated = fmi2True, results valid up to fmi2LastSuccessfulTime = 1; no further step from this \
         state: restore an FMU state taken before it (fmi2SetFMUstate) and step again (e.g. with shorter steps), or \
         call fmi2Terminate"
    );
    assert_eq!(terminated(&f), (OK, fmi2True));
    assert_eq!(last_successful_time(&f), (OK, 1.0));
    assert_eq!(f.get_real(VR_Y), (OK, y));
    // StepFailed: no step, no set; the refusal names the end.
    assert_eq!(f.step(1.0, 0.5), ERROR);
    assert!(
        f.log.contains(
            "fmi2DoStep: not allowed in state StepFailed (allowed in StepComplete): the simulation \
                            has terminated at t = 1 (fmi2DoStep returned fmi2Discard)"
        ),
        "{}",
        f.log.dump()
    );
    assert_eq!(f.set_real(VR_U, 0.0), ERROR);
    // The end travels with the FMU state, directly and serialized.
    let mut ended = null_mut();
    assert_eq!(f.get_state(&mut ended), OK);
    let bytes = f.serialize(ended);
    let mut copy = null_mut();
    assert_eq!(f.deserialize(&bytes, &mut copy), OK);
    assert_eq!(f.set_state(before), OK);
    assert_eq!(terminated(&f), (OK, fmi2False));
    assert_eq!(f.set_state(copy), OK);
    assert_eq!(terminated(&f), (OK, fmi2True));
    assert_eq!(last_successful_time(&f), (OK, 1.0));
    // fmi2Terminate keeps it; fmi2Reset clears it.
    // SAFETY: live instance.
    assert_eq!(unsafe { abi::terminate::<Lag>(f.c) }, OK);
    assert_eq!(terminated(&f), (OK, fmi2True));
    assert_eq!(f.get_real(VR_Y), (OK, y));
    // SAFETY: live instance.
    assert_eq!(unsafe { abi::reset::<Lag>(f.c) }, OK);
    assert_eq!((f.setup(0.0, None), f.enter(), f.exit()), (OK, OK, OK));
    assert_eq!(terminated(&f), (OK, fmi2False));
    assert_eq!(f.step(0.0, 0.5), OK);
}

#[test]
fn a_failing_step_stays_an_error() {
    let f = Fmu::initialized();
    assert_eq!(f.set_real(VR_U, PANIC_INPUT - 1.0), OK);
    assert_eq!(f.set_real(VR_FAIL, 0.0), ERROR); // fixed parameter: misuse, not an end
    assert_eq!(terminated(&f), (OK, fmi2False));
    let g = Fmu::new(false);
    assert_eq!(g.set_real(VR_FAIL, 0.5), OK);
    assert_eq!((g.setup(0.0, None), g.enter(), g.exit()), (OK, OK, OK));
    assert_eq!(g.set_real(VR_U, 1.0), OK);
    let mut t = 0.0;
    while g.step(t, 0.1) == OK {
        t += 0.1;
    }
    assert!(g.log.contains("exceeds fail_above"));
    assert_eq!(terminated(&g), (OK, fmi2False));
    assert_eq!(g.step(t, 0.1), ERROR);
    assert!(!g.log.contains("has terminated"));
}
