//! A master that misbehaves with FMU states, the clock and logger callbacks (issue 9): each
//! mistake is answered with fmi2Error and a message, never with memory corruption or fmi2OK.
use crate::common;

use std::ptr::null_mut;

use common::*;
use fmi_layer::ffi::*;
use fmi_layer::{abi, state, MachineState};
use fmi_layer_testing::Reentry;

/// Defect 1: fmi2DeSerializeFMUstate into an existing state reuses it, as fmi2GetFMUstate does.
#[test]
fn deserialize_reuses_the_state_in_the_slot() {
    let f = Fmu::initialized();
    assert_eq!(f.step(0.0, 0.1), OK);
    let mut st: fmi2FMUstate = null_mut();
    assert_eq!(f.get_state(&mut st), OK);
    let bytes = f.serialize(st);
    let first = st;
    for _ in 0..3 {
        assert_eq!(f.deserialize(&bytes, &mut st), OK, "{}", f.log.dump());
        assert_eq!(st, first, "the state in the slot was not reused");
    }
    assert_eq!(f.instance().fmu_states(), 1);
    assert_eq!(f.free_state(&mut st), OK);
    assert_eq!(f.instance().fmu_states(), 0);
}

/// Defect 3: a freed state (through a copy of its pointer), a state of another instance and an
/// unrelated heap block are refused with a message, without being dereferenced.
#[test]
fn freed_and_foreign_states_are_refused() {
    let f = Fmu::initialized();
    let g = Fmu::initialized();
    let mut st: fmi2FMUstate = null_mut();
    assert_eq!(f.get_state(&mut st), OK);
    let mut copy = st;
    assert_eq!(f.free_state(&mut st), OK);
    f.log.take();
    assert_eq!(f.free_state(&mut copy), ERROR, "double free accepted");
    assert!(!copy.is_null(), "a refused free must leave the slot alone");
    assert_eq!(f.set_state(copy), ERROR);
    assert!(f.log.contains("not an FMU state of this instance"), "{}", f.log.dump());
    let mut reused = copy;
    assert_eq!(f.get_state(&mut reused), ERROR, "a freed state was written to");
    assert_eq!(f.deserialize(&serialize_current(&f), &mut reused), ERROR);

    let mut theirs: fmi2FMUstate = null_mut();
    assert_eq!(g.get_state(&mut theirs), OK);
    assert_eq!(f.set_state(theirs), ERROR);
    let small = Box::into_raw(Box::new(0u64)); // smaller than any state: reading it would overrun
    assert_eq!(f.set_state(small as fmi2FMUstate), ERROR);
    let mut n = 0usize;
    assert_eq!(unsafe { abi::serialized_fmu_state_size::<Lag>(f.c, small as fmi2FMUstate, &mut n) }, ERROR);
    drop(unsafe { Box::from_raw(small) });
    // the instance is still usable
    assert_eq!(f.step(0.0, 0.1), OK);
    assert_eq!(g.free_state(&mut theirs), OK);
}

fn serialize_current(f: &Fmu) -> Vec<u8> {
    let mut st: fmi2FMUstate = null_mut();
    assert_eq!(f.get_state(&mut st), OK);
    let b = f.serialize(st);
    assert_eq!(f.free_state(&mut st), OK);
    b
}

/// Defect 4 (layer): restored contents are checked like the ones a simulation produces, the
/// instance keeps its previous state when they are refused, and outputs are recomputed.
#[test]
fn restored_states_are_validated_and_outputs_recomputed() {
    let f = Fmu::initialized();
    assert_eq!(f.set_real(VR_U, 1.0), OK);
    assert_eq!(f.step(0.0, 0.5), OK);
    let good = f.instance().snapshot();
    let forged = |change: fn(&mut fmi_layer::Snapshot<Lag>)| {
        let mut s = good.clone();
        change(&mut s);
        state::seal::<Lag>(&state::serialize_payload(&s).unwrap())
    };
    for (what, bytes) in [
        ("NaN input", forged(|s| s.model.u = f64::NAN)),
        ("infinite parameter", forged(|s| s.model.k = f64::INFINITY)),
        ("enumeration value outside the items", forged(|s| s.model.method = 7)),
        ("time past the stop time", forged(|s| s.time = 11.0)),
        ("time before the start time", forged(|s| s.time = -1.0)),
        ("Fatal machine state", forged(|s| s.state = MachineState::Fatal)),
        ("NaN tolerance", forged(|s| s.tolerance = Some(f64::NAN))),
    ] {
        let mut st: fmi2FMUstate = null_mut();
        assert_eq!(f.deserialize(&bytes, &mut st), ERROR, "{what} accepted");
        assert!(st.is_null());
    }
    assert!(f.log.contains("serialized FMU state is inconsistent"), "{}", f.log.dump());
    // Stored outputs are not trusted: z is recomputed from u and y after the restore.
    let lying = forged(|s| {
        s.model.z = 12345.0;
        s.stale = false;
    });
    let mut st: fmi2FMUstate = null_mut();
    assert_eq!(f.deserialize(&lying, &mut st), OK);
    assert_eq!(f.set_real(VR_U, 3.0), OK);
    assert_eq!(f.set_state(st), OK);
    let (u, y, z) = (f.real(VR_U), f.real(VR_Y), f.real(VR_Z));
    assert_eq!(z, 2.0 * u + y, "stored output returned after a restore");
    assert_eq!(f.free_state(&mut st), OK);
}

/// Defect 6: a step is accepted only if t + h is finite and later than t.
#[test]
fn the_clock_never_stops_or_overflows() {
    let f = Fmu::new(false);
    assert_eq!(f.setup(1e16, None), OK);
    assert_eq!(f.enter(), OK);
    assert_eq!(f.exit(), OK);
    assert_eq!(f.step(1e16, 1e-3), ERROR, "1e16 + 1e-3 == 1e16 accepted");
    assert!(f.log.contains("cannot advance"), "{}", f.log.dump());
    assert_eq!(f.step(1e16, 4.0), OK);
    assert_eq!(last_time(&f), 1e16 + 4.0);
    // Found by the fuzzer: a communication point a tolerance before the instance time with a
    // shorter step would move the clock back (or leave it where it is).
    let b = Fmu::new(false);
    assert_eq!(b.setup(1.0, None), OK);
    assert_eq!(b.enter(), OK);
    assert_eq!(b.exit(), OK);
    let before = 1.0 - f64::EPSILON / 2.0; // 1 ulp before
    assert_eq!(b.step(before, f64::EPSILON / 8.0), ERROR, "the clock moved back");
    assert_eq!(last_time(&b), 1.0);
    assert_eq!(b.step(before, 1e-9), OK);
    assert!(last_time(&b) > 1.0);

    let g = Fmu::new(false);
    assert_eq!(g.setup(1.7e308, None), OK);
    assert_eq!(g.enter(), OK);
    assert_eq!(g.exit(), OK);
    assert_eq!(g.step(1.7e308, 1.7e308), ERROR, "clock overflow accepted");
    assert_eq!(last_time(&g), 1.7e308);
    assert_eq!(g.step(5.0, 1.0), ERROR, "communication point check bypassed");
    assert_eq!(g.instance().state(), MachineState::StepComplete);
}

fn last_time(f: &Fmu) -> f64 {
    let mut t = f64::NAN;
    let s = unsafe { abi::get_real_status::<Lag>(f.c, fmi2StatusKind_fmi2LastSuccessfulTime, &mut t) };
    assert_eq!(s, OK);
    t
}

/// An initialized instance (logging off: errors are still logged) for the logger to call back into.
fn reentrant() -> Fmu {
    let f = Fmu::new(false);
    assert_eq!(f.setup(0.0, None), OK);
    assert_eq!(f.enter(), OK);
    assert_eq!(f.exit(), OK);
    f
}

/// A call the logger makes on the instance.
fn call(f: fn(fmi2Component) -> u32) -> Reentry {
    Reentry::Call(Box::new(f))
}

/// Defect 7: a logger calling back into the instance during fmi2DoStep may read it; other calls
/// are refused with a message; freeing it is deferred until fmi2DoStep has returned.
#[test]
fn reentrant_calls_from_the_logger() {
    let r = reentrant();
    let c = r.c;
    // A refused step logs an error; the logger tries to step the instance again.
    r.log.arm(call(|c| unsafe { abi::do_step::<Lag>(c, 0.0, 0.1, 1) }));
    assert_eq!(unsafe { abi::do_step::<Lag>(c, 0.0, -1.0, 1) }, ERROR);
    assert_eq!(r.log.reentry_status(), Some(ERROR), "re-entrant fmi2DoStep not refused");
    assert!(r.log.contains("called from the logger during fmi2DoStep"));
    assert_eq!(last_time_of(c), 0.0, "the nested step moved the clock");
    r.log.arm(call(|c| unsafe { abi::set_real::<Lag>(c, &VR_U, 1, &1.0) }));
    assert_eq!(unsafe { abi::do_step::<Lag>(c, 0.0, f64::NAN, 1) }, ERROR);
    assert_eq!(r.log.reentry_status(), Some(ERROR));
    // Reads are what a logger may do.
    r.log.arm(call(|c| {
        let mut y = f64::NAN;
        unsafe { abi::get_real::<Lag>(c, &VR_Y, 1, &mut y) }
    }));
    assert_eq!(unsafe { abi::do_step::<Lag>(c, 0.0, -1.0, 1) }, ERROR);
    assert_eq!(r.log.reentry_status(), Some(OK));
    // The instance is still usable, with outstanding states.
    assert_eq!(unsafe { abi::do_step::<Lag>(c, 0.0, 0.1, 1) }, OK);
    let mut st: fmi2FMUstate = null_mut();
    assert_eq!(unsafe { abi::get_fmu_state::<Lag>(c, &mut st) }, OK);
    // Freed from the logger in the middle of a step: carried out after the step returned (a
    // use-after-free here is what valgrind and the fuzzer's sanitizer would report).
    r.log.arm(Reentry::Free);
    assert_eq!(unsafe { abi::do_step::<Lag>(c, 5.0, 0.1, 1) }, ERROR);
    assert_eq!(r.log.reentry_status(), Some(OK));
    assert!(r.freed());
}

fn last_time_of(c: fmi2Component) -> f64 {
    let mut t = f64::NAN;
    assert_eq!(unsafe { abi::get_real_status::<Lag>(c, fmi2StatusKind_fmi2LastSuccessfulTime, &mut t) }, OK);
    t
}
