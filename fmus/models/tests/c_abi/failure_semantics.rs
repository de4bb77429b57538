//! Issue 16: how a simulation ends and which states come back.
//!
//! - A runaway in Co-Simulation ends the run the FMI 2.0 way: fmi2DoStep answers fmi2Discard,
//!   fmi2Terminated is true, fmi2LastSuccessfulTime is the start of the step and the state stays
//!   readable there; a further step is refused; misuse keeps fmi2Error.
//! - Model Exchange says the end once per instance (a master that ignores terminateSimulation
//!   gets the status without a log line each time).
//! - Every FMU state handed out after a successful call is accepted back (defect 2).
//! - The co-simulation controller does not check the Model Exchange `sample_period` (defect 3).

use crate::common;

use std::ptr::null_mut;

use common::{initialized, initialized_at, vr};
use fmi_layer::ffi::*;
use fmi_layer::{abi, status_of, EventInfo, Instance, Interface, MachineState, Model, Status};
use fmi_layer_testing::{state_vector, Fmu};
use wingrock_fmus::{ControllerFmu, PlantFmu};

const OK: u32 = fmi2Status_fmi2OK;
const WARNING: u32 = fmi2Status_fmi2Warning;
const DISCARD: u32 = fmi2Status_fmi2Discard;
const ERROR: u32 = fmi2Status_fmi2Error;
const CS: fmi2Type = fmi2Type_fmi2CoSimulation;
const ME: fmi2Type = fmi2Type_fmi2ModelExchange;

type P = PlantFmu;
type C = ControllerFmu;

/// The escaping case of the issue: open loop, alpha = 15 from (1.8, 1.0).
const ESCAPING: [(&str, f64); 3] = [("alpha", 15.0), ("phi0", 1.8), ("p0", 1.0)];

/// A new FMU state of `f`, asserting fmi2OK.
fn get_state(f: &Fmu<P>) -> fmi2FMUstate {
    let mut st = null_mut();
    assert_eq!(f.get_state(&mut st), OK, "{}", f.log.dump());
    st
}

/// `st` serialized and deserialized into a new state.
fn copy_serialized(f: &Fmu<P>, st: fmi2FMUstate) -> (u32, fmi2FMUstate) {
    let mut back = null_mut();
    let s = f.deserialize(&f.serialize(st), &mut back);
    (s, back)
}

/// Steps the escaping plant by `h` until a step is not OK: (its status, its start, the state
/// after the last OK step, the FMU state taken before the last step).
fn step_until_escape(f: &Fmu<P>, h: f64) -> (u32, f64, Vec<f64>, fmi2FMUstate) {
    let (phi, p) = (vr::<P>("phi"), vr::<P>("p"));
    let mut t = 0.0;
    let mut before = get_state(f);
    for _ in 0..100_000 {
        let (s, x) = f.reals(&[phi, p]);
        assert_eq!(s, OK);
        assert_eq!(f.terminated(), (OK, false), "t = {t}");
        // SAFETY: `before` is a state of this instance (reused in place).
        assert_eq!(unsafe { abi::get_fmu_state::<P>(f.c, &mut before) }, OK);
        let s = f.step(t, h);
        if s != OK {
            return (s, t, x, before);
        }
        t += h;
    }
    panic!("no escape up to t = {t}");
}

/// The runaway ends the co-simulation with fmi2Discard: fmi2Terminated, fmi2LastSuccessfulTime
/// and the state at the start of the step; the message says when, where and why, also with
/// logging off; a further step is refused; the state functions, fmi2Terminate and fmi2Reset
/// behave as in StepFailed after a Discard (FMI 2.0 §4.2.4).
#[test]
fn a_runaway_in_co_simulation_ends_the_run_with_discard() {
    let f = Fmu::<P>::started(CS, false, 0.0, &ESCAPING);
    let h = 1e-2;
    let (s, t, x, before) = step_until_escape(&f, h);
    assert_eq!(s, DISCARD, "{}", f.log.dump());
    assert!(t > 1.0 && t < 20.0, "escape at t = {t}");
    let log = f.log.take();
    assert_eq!(log.len(), 1, "{log:?}");
    let (status, _, message) = &log[0];
    assert_eq!(*status, DISCARD);
    for needle in [
        &format!("fmi2DoStep: step from t={t} with h={h} ended the simulation: "),
        &format!("the state stays at its value at t = {t} s: phi = {} rad, p = {} rad/s", x[0], x[1]),
        &format!("fmi2Terminated = fmi2True, results valid up to fmi2LastSuccessfulTime = {t}"),
    ] {
        assert!(message.contains(needle), "'{needle}' missing in: {message}");
    }
    assert_eq!(f.terminated(), (OK, true));
    assert_eq!(f.last_successful_time(), (OK, t));
    assert_eq!(f.reals(&[vr::<P>("phi"), vr::<P>("p")]), (OK, x.clone()), "the state at the last successful time");
    assert_eq!(f.reals(&[vr::<P>("f")]).0, OK);
    // No further step, and the refusal says why.
    assert_eq!(f.step(t, h), ERROR);
    assert!(f.log.contains("fmi2DoStep: not allowed in state StepFailed"), "{}", f.log.dump());
    assert!(f.log.contains(&format!("the simulation has terminated at t = {t}")), "{}", f.log.dump());
    assert_eq!(f.set_real(vr::<P>("u"), 1.0), ERROR);
    // FMU states of the ended run come back as they were.
    let ended = get_state(&f);
    let (s, copy) = copy_serialized(&f, ended);
    assert_eq!(s, OK, "{}", f.log.dump());
    for st in [ended, copy] {
        assert_eq!(f.set_state(st), OK, "{}", f.log.dump());
        assert_eq!(f.terminated(), (OK, true));
        assert_eq!(f.last_successful_time(), (OK, t));
    }
    // The state before the step: the master may retry (here the same step ends the run again).
    assert_eq!(f.set_state(before), OK);
    assert_eq!(f.terminated(), (OK, false));
    assert_eq!(f.step(t, h), DISCARD);
    // fmi2Terminate: the final values stay readable, fmi2Terminated stays true.
    // SAFETY: live instance.
    assert_eq!(unsafe { abi::terminate::<P>(f.c) }, OK);
    assert_eq!(f.reals(&[vr::<P>("phi"), vr::<P>("p")]), (OK, x));
    assert_eq!(f.terminated(), (OK, true));
    // fmi2Reset starts afresh.
    // SAFETY: live instance.
    assert_eq!(unsafe { abi::reset::<P>(f.c) }, OK);
    // SAFETY: live instance.
    unsafe {
        assert_eq!(abi::setup_experiment::<P>(f.c, 0, 0.0, 0.0, 0, 0.0), OK);
        assert_eq!(abi::enter_initialization_mode::<P>(f.c), OK);
        assert_eq!(abi::exit_initialization_mode::<P>(f.c), OK);
    }
    assert_eq!(f.terminated(), (OK, false));
    assert_eq!(f.step(0.0, h), OK);
}

/// Misuse stays fmi2Error with fmi2Terminated false, and so do the controller's failures (none
/// of them ends a simulation). A step too long for the plant's integrator ends the run like an
/// escape (its message says which it may be).
#[test]
fn misuse_and_the_controller_keep_fmi2_error() {
    let f = Fmu::<P>::started(CS, false, 0.0, &[]);
    assert_eq!(f.step(1.0, 1e-3), ERROR); // not the instance time
    assert_eq!(f.step(0.0, f64::NAN), ERROR);
    assert_eq!(f.terminated(), (OK, false));
    assert_eq!(f.step(0.0, 1e-3), OK, "a refused clock leaves the instance usable");
    assert_eq!(f.step(1e-3, 1e4), DISCARD, "{}", f.log.dump());
    assert!(f.log.contains(
        "internal steps were not enough (the state is escaping to infinity, or the communication step is too long"
    ));
    assert_eq!(f.terminated(), (OK, true));
    // The controller: absurd gains overflow the adaptation (see hardening.rs).
    let mut c = Instance::<C>::new(c"c".into(), None, null_mut(), false, None);
    for (name, v) in [("gamma_f", 1e308), ("M_f", 1e308), ("phi", 1.0), ("p", 1.0)] {
        assert_eq!(status_of(&c.set_real(&[vr::<C>(name)], &[v])), Status::Ok);
    }
    assert_eq!(status_of(&c.setup_experiment(None, 0.0, None)), Status::Ok);
    assert_eq!(status_of(&c.enter_initialization_mode()), Status::Ok);
    assert_eq!(status_of(&c.exit_initialization_mode()), Status::Ok);
    let r = c.do_step(0.0, 0.02).and_then(|()| c.do_step(0.02, 0.02));
    assert_eq!(status_of(&r), Status::Error);
    assert_eq!(c.get_boolean_status(fmi2StatusKind_fmi2Terminated), Ok(false));
}

/// A master that ignores terminateSimulation (FMI++'s integrator) keeps calling: the plant logs
/// its reason once per instance, then answers with the status alone; fmi2Reset starts afresh.
#[test]
fn model_exchange_says_the_end_once_per_instance() {
    let f = Fmu::<P>::started(ME, true, 0.0, &[]);
    let mut info = fmi2EventInfo::default();
    let (mut enter, mut terminate) = (0, 0);
    // SAFETY: live instance and out-arguments.
    unsafe {
        assert_eq!(abi::new_discrete_states::<P>(f.c, &mut info), OK);
        assert_eq!(abi::enter_continuous_time_mode::<P>(f.c), OK);
        for k in 0..10_000 {
            let x = state_vector::<P>(&[("phi", 2e4 + k as f64), ("p", 1.0)], 0.0);
            assert_eq!(abi::set_time::<P>(f.c, 1e-3 * k as f64), OK);
            assert_eq!(abi::set_continuous_states::<P>(f.c, x.as_ptr(), x.len()), OK);
            assert_eq!(abi::completed_integrator_step::<P>(f.c, 1, &mut enter, &mut terminate), WARNING);
            assert_eq!(terminate, fmi2True);
        }
    }
    let log = f.log.take();
    let warnings: Vec<_> = log.iter().filter(|(s, _, _)| *s == WARNING).collect();
    assert_eq!(warnings.len(), 1, "{warnings:?}");
    assert!(warnings[0].2.starts_with("fmi2CompletedIntegratorStep: terminateSimulation: the plant state left"));
    assert!(log.len() < 10, "{} log lines for 10 000 calls", log.len());
    // SAFETY: live instance and out-arguments.
    unsafe {
        assert_eq!(abi::reset::<P>(f.c), OK);
        assert_eq!(abi::setup_experiment::<P>(f.c, 0, 0.0, 0.0, 0, 0.0), OK);
        assert_eq!(abi::enter_initialization_mode::<P>(f.c), OK);
        assert_eq!(abi::exit_initialization_mode::<P>(f.c), OK);
        assert_eq!(abi::new_discrete_states::<P>(f.c, &mut info), OK);
        assert_eq!(abi::enter_continuous_time_mode::<P>(f.c), OK);
        let x = state_vector::<P>(&[("phi", 2e4), ("p", 1.0)], 0.0);
        assert_eq!(abi::set_continuous_states::<P>(f.c, x.as_ptr(), x.len()), OK);
        assert_eq!(abi::completed_integrator_step::<P>(f.c, 1, &mut enter, &mut terminate), WARNING);
    }
    assert_eq!(f.log.take().iter().filter(|(s, _, _)| *s == WARNING).count(), 1, "said again after fmi2Reset");
}

// ---- Defect 2: every state handed out is accepted back --------------------------------------

/// An FMU state of `i` now, restored directly and through its serialized form.
fn round_trip<M: Model>(i: &mut Instance<M>) {
    let mut st = null_mut();
    assert_eq!(status_of(&i.get_fmu_state(&mut st)), Status::Ok);
    let r = i.set_fmu_state(st);
    assert!(r.is_ok(), "fmi2SetFMUstate: {r:?}");
    let n = i.serialized_fmu_state_size(st).unwrap();
    let mut buf = vec![0u8; n];
    assert_eq!(status_of(&i.serialize_fmu_state(st, Some(&mut buf))), Status::Ok);
    let mut back = null_mut();
    let r = i.de_serialize_fmu_state(&buf, &mut back);
    assert!(r.is_ok(), "fmi2DeSerializeFMUstate: {r:?}");
    assert!(i.set_fmu_state(back).is_ok());
    assert!(i.free_fmu_state(&mut st).is_ok() && i.free_fmu_state(&mut back).is_ok());
}

/// A Model Exchange instance of `M` with the Real start values `reals`, initialized at `t0`
/// (in event mode, before the first fmi2NewDiscreteStates).
fn model_exchange<M: Model>(t0: f64, reals: &[(&str, f64)]) -> Instance<M> {
    let mut i = Instance::<M>::new_for(Interface::ModelExchange, c"me".into(), None, null_mut(), false, None);
    for (name, v) in reals {
        assert_eq!(status_of(&i.set_real(&[vr::<M>(name)], &[*v])), Status::Ok, "{name}");
    }
    assert_eq!(status_of(&i.setup_experiment(None, t0, None)), Status::Ok);
    assert_eq!(status_of(&i.enter_initialization_mode()), Status::Ok);
    assert_eq!(status_of(&i.exit_initialization_mode()), Status::Ok);
    i
}

fn event<M: Model>(i: &mut Instance<M>) -> EventInfo {
    let mut info = EventInfo::default();
    let r = i.new_discrete_states(&mut info);
    assert!(r.is_ok(), "fmi2NewDiscreteStates at t = {}: {r:?}", i.time());
    info
}

/// (a) The ME plant accepts states beyond the runaway limit (an integrator steps across it):
/// a state taken there comes back.
#[test]
fn defect2a_a_model_exchange_state_beyond_the_runaway_limit_comes_back() {
    let mut i = model_exchange::<P>(0.0, &[]);
    event(&mut i);
    assert_eq!(status_of(&i.enter_continuous_time_mode()), Status::Ok);
    for [phi, p] in [[10001.0, 0.0], [0.0, -1e300]] {
        let x = state_vector::<P>(&[("phi", phi), ("p", p)], 0.0);
        assert_eq!(status_of(&i.set_continuous_states(&x)), Status::Ok);
        round_trip(&mut i);
        let mut back = vec![f64::NAN; x.len()];
        assert_eq!(status_of(&i.get_continuous_states(&mut back)), Status::Ok);
        assert_eq!(back, x);
    }
}

/// (b), (d) fmi2SetTime accepts a time within the tolerance before the start: a state taken
/// there comes back (plant and controller; the controller's first event samples there).
#[test]
fn defect2bd_a_time_within_the_tolerance_before_the_start_comes_back() {
    for t0 in [0.0, 10.0, 1.7e9] {
        let t = t0 - 2.0 * f64::EPSILON * t0; // the rounding of t0 (fmi_layer::time_tolerance)
        let mut p = model_exchange::<P>(t0, &[]);
        assert_eq!(status_of(&p.set_time(t)), Status::Ok);
        round_trip(&mut p);
        let mut c = model_exchange::<C>(t0, &[]);
        assert_eq!(status_of(&c.set_time(t)), Status::Ok);
        round_trip(&mut c);
        let info = event(&mut c);
        round_trip(&mut c);
        assert_eq!(info.next_event_time, Some(t0 + 1e-3));
    }
}

/// (c) The ME controller's first event off the sample grid: the state comes back, the next
/// event is the next sample time and adapts over the time elapsed (as a co-simulation started
/// there, bit for bit); a first event later than one period does not leave the instance stuck.
#[test]
fn defect2c_a_first_event_off_the_sample_grid() {
    let inputs = [("phi", 0.3), ("p", -0.2)];
    let outs = ["u", "s", "theta[1]", "c[2,1]", "sigma[1,2]", "kp"].map(vr::<C>);
    let mut me = model_exchange::<C>(0.0, &[]);
    assert_eq!(status_of(&me.set_time(5e-4)), Status::Ok);
    for (name, v) in inputs {
        assert_eq!(status_of(&me.set_real(&[vr::<C>(name)], &[v])), Status::Ok);
    }
    assert_eq!(event(&mut me).next_event_time, Some(1e-3));
    round_trip(&mut me);
    assert_eq!(status_of(&me.enter_continuous_time_mode()), Status::Ok);
    assert_eq!(status_of(&me.set_time(1e-3)), Status::Ok);
    assert_eq!(status_of(&me.enter_event_mode()), Status::Ok);
    assert_eq!(event(&mut me).next_event_time, Some(2e-3));
    round_trip(&mut me);
    let mut got = [0.0; 6];
    assert_eq!(status_of(&me.get_real(&outs, &mut got)), Status::Ok);
    // Co-simulation from 0.5 ms with the same inputs, one step of 0.5 ms.
    let mut cs = initialized_at::<C>(5e-4, &inputs);
    assert_eq!(status_of(&cs.do_step(5e-4, 5e-4)), Status::Ok);
    let mut want = [0.0; 6];
    assert_eq!(status_of(&cs.get_real(&outs, &mut want)), Status::Ok);
    assert_eq!(got, want, "the event at 1 ms adapted over another time than the 0.5 ms elapsed");
    // The first event after more than one period: the next sample time follows it.
    let mut late = model_exchange::<C>(0.0, &[]);
    assert_eq!(status_of(&late.set_time(2.5e-3)), Status::Ok);
    assert_eq!(event(&mut late).next_event_time, Some(3e-3));
    round_trip(&mut late);
    assert_eq!(status_of(&late.set_time(3e-3)), Status::Ok);
    assert_eq!(event(&mut late).next_event_time, Some(4e-3));
}

// ---- Defect 3: the co-simulation controller at late start times -----------------------------

/// The controller initializes and steps at late start times, in co-simulation and (its 1 ms
/// sample grid resolved by the clock's tolerance, a few ulps of t rather than 1e-9·t, which
/// was 1.7 s at a Unix start time) in Model Exchange, where the time events follow the grid.
#[test]
fn defect3_the_controller_starts_at_late_times() {
    for t0 in [2.5e5, 1e7, 1.7e9] {
        let mut c = initialized_at::<C>(t0, &[("phi", 0.1)]);
        let mut t = t0;
        for _ in 0..10 {
            assert_eq!(status_of(&c.do_step(t, 1e-3)), Status::Ok, "t0 = {t0}");
            t += 1e-3;
        }
        round_trip(&mut c);
        let mut u = [f64::NAN];
        assert_eq!(status_of(&c.get_real(&[vr::<C>("u")], &mut u)), Status::Ok);
        assert!(u[0].is_finite());
        let mut me = Instance::<C>::new_for(Interface::ModelExchange, c"me".into(), None, null_mut(), false, None);
        assert_eq!(status_of(&me.setup_experiment(None, t0, None)), Status::Ok);
        assert_eq!(status_of(&me.enter_initialization_mode()), Status::Ok);
        assert_eq!(status_of(&me.exit_initialization_mode()), Status::Ok, "ME at t0 = {t0}");
        for k in 1..=10 {
            let te = event(&mut me).next_event_time;
            assert_eq!(te, Some(t0 + f64::from(k) * 1e-3), "ME at t0 = {t0}, sample {k}");
            // Another unit's event half a period later samples nothing.
            assert_eq!(status_of(&me.set_time(te.unwrap() - 5e-4)), Status::Ok);
            assert_eq!(event(&mut me).next_event_time, te, "ME at t0 = {t0}, between samples {k}");
            assert_eq!(status_of(&me.set_time(te.unwrap())), Status::Ok);
        }
    }
    // The default start time still initializes both.
    let _ = initialized::<C>(&[]);
    assert_eq!(model_exchange::<C>(0.0, &[]).state(), MachineState::EventMode);
}
