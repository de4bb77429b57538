//! A master that misuses the FMI 3.0 entry points (as `abi` and `hardening` do for FMI 2.0):
//! dead or foreign instance pointers, NULL arrays and out-arguments, mismatched sizes,
//! non-finite values, unknown value references, a logger calling back into the instance, a
//! panic. Each is answered with fmi3Error (fmi3Fatal for the panic) and a log line where there
//! is an instance to log for, never with a crash or a silent fmi3OK.

use std::ffi::c_void;
use std::ptr::{null, null_mut};

use crate::common::*;
use crate::state_rules::fmi3::call3;

use fmi_layer::fmi3::abi as abi3;
use fmi_layer::{Api, Function, Interface, MachineState, Model, Variable, STATE_TABLE};
use fmi_layer_testing::{Fmu3, Reentry};

const CS3: Interface = Interface::CoSimulation;
const ME3: Interface = Interface::ModelExchange;

/// An FMI 3.0 co-simulation `Lag` in Step Mode at t = 0 (stop time 10), logging off.
fn stepping() -> Fmu3<Lag> {
    let f = Fmu3::<Lag>::instantiate(CS3, false);
    f.ok(f.enter(0.0, Some(10.0)));
    f.ok(f.exit());
    f
}

/// An FMI 3.0 Model Exchange `Decay` in Continuous-Time Mode at t = 0, logging off.
fn continuous() -> Fmu3<Decay> {
    let f = Fmu3::<Decay>::instantiate(ME3, false);
    f.ok(f.enter(0.0, Some(10.0)));
    f.ok(f.exit());
    f.ok(unsafe { abi3::enter_continuous_time_mode::<Decay>(f.c) });
    f
}

fn state_of<M: Model>(f: &Fmu3<M>) -> MachineState {
    // SAFETY: `f.c` is a live instance of `M`.
    unsafe { &*fmi_layer::boundary::instance_of::<M>(f.c) }.state()
}

fn time_of<M: Model>(f: &Fmu3<M>) -> f64 {
    // SAFETY: as `state_of`.
    unsafe { &*fmi_layer::boundary::instance_of::<M>(f.c) }.time()
}

/// `status` is fmi3Error and the log has an error line containing `needle`, taken.
#[track_caller]
fn refused<M: Model>(f: &Fmu3<M>, status: u32, needle: &str) {
    assert_eq!(status, ERROR, "{needle}: {}", f.log.dump());
    let msgs = f.log.take();
    assert!(
        msgs.iter().any(|(s, c, m)| *s == ERROR && c == "logStatusError" && m.contains(needle)),
        "{needle}: {msgs:?}"
    );
}

/// Every FMI 3.0 function on a pointer that is not a live `M` instance: fmi3Error (the free is
/// ignored), nothing touched and so nothing logged (there is no logger to tell).
fn every_function_refuses<M: Model>(c: *mut c_void, log: &Log) {
    for rule in STATE_TABLE.iter().filter(|r| r.function.api() == Api::Fmi3) {
        let mut slot = c;
        let status = call3::<M>(&mut slot, log, rule.function, 0.0);
        if rule.function != Function::Fmi3FreeInstance {
            assert_eq!(status, ERROR, "{} accepted a dead or foreign instance", rule.name);
        }
        assert!(log.take().is_empty(), "{} logged for a dead or foreign instance", rule.name);
    }
}

#[test]
fn null_freed_garbage_and_foreign_instances_are_refused_everywhere() {
    let log = Log::default();
    every_function_refuses::<Lag>(null_mut(), &log);
    // Garbage: a heap block smaller than an instance (reading it as one would overrun).
    let junk = Box::into_raw(Box::new(0u64));
    every_function_refuses::<Lag>(junk as *mut c_void, &log);
    drop(unsafe { Box::from_raw(junk) });
    // An instance of another model, and an instance the master has freed (its pointer kept).
    let decay = Fmu3::<Decay>::instantiate(ME3, true);
    decay.log.take();
    every_function_refuses::<Lag>(decay.c, &decay.log);
    assert_eq!(state_of(&decay), MachineState::Instantiated, "a Lag call touched a Decay instance");
    let mut f = Fmu3::<Lag>::instantiate(CS3, true);
    let dead = f.c;
    unsafe { abi3::free_instance::<Lag>(dead) };
    f.c = null_mut(); // freed: not again on drop
    every_function_refuses::<Lag>(dead, &f.log);
    unsafe { abi3::free_instance::<Lag>(dead) }; // a second free is ignored
}

#[test]
fn instantiation_refuses_bad_arguments_with_a_reason() {
    let token = fmi_layer::guid::<Lag>();
    let log = Log::default();
    let env = &log as *const Log as *mut c_void;
    let cb = Some(fmi_layer_testing::log_message as unsafe extern "C" fn(_, _, _, _));
    let inst = |name: *const i8, token: *const i8, interface: Interface| unsafe {
        abi3::instantiate::<Lag>(interface, name, token, null(), false, false, 0, env, cb)
    };
    let good = std::ffi::CString::new(token).unwrap();
    for (name, tok, interface, needle) in [
        (null(), good.as_ptr(), CS3, "instanceName is NULL"),
        (c" \t".as_ptr(), good.as_ptr(), CS3, "instanceName is empty"),
        (c"".as_ptr(), good.as_ptr(), CS3, "instanceName is empty"),
        (c"a".as_ptr(), null(), CS3, "instantiationToken is NULL"),
        (c"a".as_ptr(), c"{x}".as_ptr(), CS3, "instantiationToken '{x}' does not match"),
        (c"a".as_ptr(), good.as_ptr(), ME3, "this FMU implements Co-Simulation only"),
    ] {
        assert!(inst(name, tok, interface).is_null(), "{needle}");
        let msgs = log.take();
        assert!(msgs.iter().any(|(s, _, m)| *s == ERROR && m.contains(needle)), "{needle}: {msgs:?}");
    }
    // No logger: refused all the same, silently.
    let c =
        unsafe { abi3::instantiate::<Lag>(CS3, c"a".as_ptr(), c"{x}".as_ptr(), null(), false, false, 0, env, None) };
    assert!(c.is_null());
    // Scheduled Execution is not implemented: NULL with the reason.
    assert!(unsafe { abi3::instantiate_scheduled_execution(c"a".as_ptr(), env, cb) }.is_null());
    assert!(log.contains("does not implement Scheduled Execution"), "{}", log.dump());
    // Intermediate variables the FMU cannot serve: a warning (logging on), the instance works.
    let c = unsafe { abi3::instantiate::<Lag>(CS3, c"a".as_ptr(), good.as_ptr(), null(), true, false, 2, env, cb) };
    assert!(!c.is_null());
    assert!(log.take().iter().any(|(s, _, m)| *s == WARNING && m.contains("2 required intermediate variables")));
    unsafe { abi3::free_instance::<Lag>(c) };
}

#[test]
fn null_arrays_with_elements_are_refused_and_empty_calls_succeed() {
    let f = stepping();
    let c = f.c;
    let mut v = [0.0];
    unsafe {
        refused(&f, abi3::get_float64::<Lag>(c, null(), 1, v.as_mut_ptr(), 1), "argument 'valueReferences' is NULL");
        refused(&f, abi3::get_float64::<Lag>(c, &VR_Y, 1, null_mut(), 1), "argument 'values' is NULL");
        refused(&f, abi3::set_float64::<Lag>(c, &VR_U, 1, null(), 1), "argument 'values' is NULL");
        refused(&f, abi3::get_int32::<Lag>(c, &VR_STEPS, 1, null_mut(), 1), "argument 'values' is NULL");
        refused(&f, abi3::set_int64::<Lag>(c, null(), 1, &1, 1), "argument 'valueReferences' is NULL");
        refused(&f, abi3::get_boolean::<Lag>(c, &VR_ENABLED, 1, null_mut(), 1), "argument 'values' is NULL");
        refused(&f, abi3::set_debug_logging::<Lag>(c, true, 2, null()), "argument 'categories' is NULL");
        let nothing = abi3::no_variables_of::<Lag>(c, Function::Fmi3GetInt8, "Int8", null(), 3);
        refused(&f, nothing, "argument 'valueReferences' is NULL");
        refused(&f, abi3::get_fmu_state::<Lag>(c, null_mut()), "argument 'FMUstate' is NULL");
        refused(&f, abi3::deserialize_fmu_state::<Lag>(c, null(), 8, &mut null_mut()), "is NULL");
        refused(&f, abi3::serialized_fmu_state_size::<Lag>(c, null_mut(), null_mut()), "NULL");
        // Nothing to get or set: fine with NULL arrays.
        f.ok(abi3::get_float64::<Lag>(c, null(), 0, null_mut(), 0));
        f.ok(abi3::set_boolean::<Lag>(c, null(), 0, null(), 0));
        f.ok(abi3::set_debug_logging::<Lag>(c, true, 0, null()));
    }
    let g = continuous();
    let c = g.c;
    let vr = [DVR_DER_X];
    unsafe {
        refused(&g, abi3::set_continuous_states::<Decay>(c, null(), 1), "argument 'continuousStates' is NULL");
        refused(&g, abi3::get_continuous_states::<Decay>(c, null_mut(), 1), "argument 'continuousStates' is NULL");
        refused(
            &g,
            abi3::get_continuous_state_derivatives::<Decay>(c, null_mut(), 1),
            "argument 'derivatives' is NULL",
        );
        refused(&g, abi3::get_event_indicators::<Decay>(c, null_mut(), 1), "argument 'eventIndicators' is NULL");
        refused(&g, abi3::get_nominals_of_continuous_states::<Decay>(c, null_mut(), 1), "argument 'nominals' is NULL");
        let mut s = [0.0];
        for (args, needle) in [
            ((null(), vr.as_ptr(), [1.0].as_ptr(), s.as_mut_ptr()), "'unknowns'"),
            ((vr.as_ptr(), null(), [1.0].as_ptr(), s.as_mut_ptr()), "'knowns'"),
            ((vr.as_ptr(), vr.as_ptr(), null(), s.as_mut_ptr()), "'seed'"),
            ((vr.as_ptr(), vr.as_ptr(), [1.0].as_ptr(), null_mut()), "'sensitivity'"),
        ] {
            let (u, k, seed, out) = args;
            refused(&g, abi3::get_directional_derivative::<Decay>(c, u, 1, k, 1, seed, 1, out, 1), needle);
            refused(&g, abi3::get_adjoint_derivative::<Decay>(c, u, 1, k, 1, seed, 1, out, 1), needle);
        }
        refused(&g, abi3::get_number_of_continuous_states::<Decay>(c, null_mut()), "argument 'n' is NULL");
        refused(&g, abi3::get_number_of_event_indicators::<Decay>(c, null_mut()), "argument 'n' is NULL");
    }
    assert_eq!(state_of(&g), MachineState::ContinuousTimeMode);
}

#[test]
fn null_out_arguments_refuse_the_call_before_it_acts() {
    let f = stepping();
    f.ok(f.set_f64(&[VR_U], &[1.0]));
    let (mut a, mut b, mut e, mut t) = (false, false, false, 0.0);
    let (pa, pb, pe, pt): (*mut bool, *mut bool, *mut bool, *mut f64) = (&mut a, &mut b, &mut e, &mut t);
    for (args, needle) in [
        ((null_mut(), pb, pe, pt), "eventHandlingNeeded"),
        ((pa, null_mut(), pe, pt), "terminateSimulation"),
        ((pa, pb, null_mut(), pt), "earlyReturn"),
        ((pa, pb, pe, null_mut()), "lastSuccessfulTime"),
    ] {
        let (a, b, e, t) = args;
        refused(&f, unsafe { abi3::do_step::<Lag>(f.c, 0.0, 0.1, false, a, b, e, t) }, &format!("'{needle}' is NULL"));
        assert_eq!(time_of(&f), 0.0, "a step refused for {needle} advanced the clock");
        assert_eq!(state_of(&f), MachineState::StepComplete);
    }
    assert_eq!(f.step(0.0, 0.1).0, OK, "the instance still steps");

    let g = continuous();
    let (mut enter, mut terminate) = (false, false);
    let c = g.c;
    unsafe {
        refused(&g, abi3::completed_integrator_step::<Decay>(c, true, null_mut(), &mut terminate), "'enterEventMode'");
        refused(&g, abi3::completed_integrator_step::<Decay>(c, true, &mut enter, null_mut()), "'terminateSimulation'");
        g.ok(abi3::enter_event_mode::<Decay>(c));
        let events = |f: &Fmu3<Decay>| (*fmi_layer::boundary::instance_of::<Decay>(f.c)).model().events;
        let mut flags = [false; 5];
        let mut next = 0.0;
        for k in 0..6 {
            let mut p: [*mut bool; 5] = flags.each_mut().map(|b| b as *mut bool);
            let mut pn: *mut f64 = &mut next;
            if k < 5 {
                p[k] = null_mut();
            } else {
                pn = null_mut();
            }
            let s = abi3::update_discrete_states::<Decay>(c, p[0], p[1], p[2], p[3], p[4], pn);
            refused(&g, s, "is NULL");
            assert_eq!(events(&g), 0, "a refused event update ran the model's");
        }
        g.ok(abi3::update_discrete_states::<Decay>(c, &mut a, &mut b, &mut e, &mut enter, &mut terminate, &mut next));
        assert_eq!(events(&g), 1);
    }
}

#[test]
fn n_values_mismatches_are_refused_without_writing() {
    let f = stepping();
    let c = f.c;
    f.ok(f.set_f64(&[VR_U], &[0.25]));
    let mut out = [-1.0; 3];
    unsafe {
        let s = abi3::get_float64::<Lag>(c, [VR_U, VR_Y].as_ptr(), 2, out.as_mut_ptr(), 3);
        refused(&f, s, "nValues = 3, but value references [2, 3] hold 2 values");
        assert_eq!(out, [-1.0; 3], "a refused get wrote values");
        refused(&f, abi3::set_float64::<Lag>(c, &VR_U, 1, [1.0, 2.0].as_ptr(), 2), "nValues = 2");
        refused(&f, abi3::set_float64::<Lag>(c, &VR_U, 1, [1.0].as_ptr(), 0), "nValues = 0");
        refused(&f, abi3::get_boolean::<Lag>(c, &VR_ENABLED, 1, [false; 2].as_mut_ptr(), 2), "nValues = 2");
    }
    assert_eq!(f.f64s(&[VR_U], 1), [0.25], "a refused set changed the input");
    let g = continuous();
    let mut x = [0.0; 2];
    unsafe {
        refused(&g, abi3::get_continuous_states::<Decay>(g.c, x.as_mut_ptr(), 2), "= 2, but the model has 1");
        refused(&g, abi3::set_continuous_states::<Decay>(g.c, x.as_ptr(), 0), "= 0, but the model has 1");
        refused(&g, abi3::get_event_indicators::<Decay>(g.c, x.as_mut_ptr(), 2), "= 2, but the model has 1");
    }
}

#[test]
fn non_finite_values_are_refused_all_or_nothing() {
    let f = stepping();
    f.ok(f.set_f64(&[VR_U], &[0.25]));
    for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        refused(&f, f.set_f64(&[VR_U, VR_K], &[1.0, bad]), "is not finite");
        assert_eq!(f.f64s(&[VR_U], 1), [0.25], "first element applied");
        refused(&f, f.step(0.0, bad).0, "fmi3DoStep");
        refused(&f, f.step(bad, 0.1).0, "fmi3DoStep");
    }
    assert_eq!(time_of(&f), 0.0);
    let g = Fmu3::<Lag>::instantiate(CS3, false);
    refused(&g, g.enter(f64::NAN, None), "fmi3EnterInitializationMode");
    refused(&g, g.enter(1.0, Some(0.5)), "fmi3EnterInitializationMode");
    let s = unsafe { abi3::enter_initialization_mode::<Lag>(g.c, true, -1.0, 0.0, false, 0.0) };
    refused(&g, s, "fmi3EnterInitializationMode");
    assert_eq!(state_of(&g), MachineState::Instantiated);
    let h = continuous();
    unsafe {
        refused(&h, abi3::set_time::<Decay>(h.c, f64::NAN), "fmi3SetTime");
        refused(&h, abi3::set_continuous_states::<Decay>(h.c, [f64::INFINITY].as_ptr(), 1), "states unchanged");
    }
    assert_eq!(h.f64s(&[DVR_X], 1), [1.0]);
}

#[test]
fn unknown_value_references_and_wrong_types_are_refused() {
    let f = stepping();
    let mut out = [-1.0; 3];
    let s = unsafe { abi3::get_float64::<Lag>(f.c, [VR_T, VR_Y, 42].as_ptr(), 3, out.as_mut_ptr(), 3) };
    refused(&f, s, "unknown Float64 value reference 42");
    assert_eq!(out, [-1.0; 3], "one bad value reference fails the whole call without writing");
    let mut i = [0i32];
    refused(&f, unsafe { abi3::get_int32::<Lag>(f.c, &VR_Y, 1, i.as_mut_ptr(), 1) }, "has type Float64, not Int32");
    refused(&f, f.get_i64(&[VR_STEPS]).0, "has type Int32, not Enumeration (use fmi3Get/SetInt32)");
    refused(&f, f.get_bool(&[VR_U]).0, "has type Float64, not Boolean");
    refused(&f, f.set_bool(&[42], &[true]), "unknown Boolean value reference 42");
    let g = Fmu3::<Lag>::instantiate(CS3, false);
    refused(&g, g.set_i64(&[VR_METHOD], &[3]), "3 is not an item of enumeration 'Lag.Method'");
    refused(&g, g.set_i64(&[VR_METHOD], &[1 << 40]), "fmi3SetInt64");
    g.ok(g.set_i64(&[VR_METHOD], &[1]));
}

/// FMI 3.0 has one value reference per variable: a table that shares one across types works in
/// FMI 2.0 and is refused at FMI 3.0 instantiation (else a value reference would name whichever
/// variable the lookup found first).
#[test]
fn shared_value_references_are_refused_in_fmi3() {
    bad_model!(
        Shared,
        &[
            Variable::real("x", 0, "a Real", |m: &Shared| m.a).set_real(|m, v| m.a = v).parameter(),
            Variable::integer("n", 0, "an Integer", |m: &Shared| m.i).set_integer(|m, v| m.i = v).parameter(),
        ]
    );
    let two = Fmu::<Shared>::instantiate(fmi_layer_testing::CS, false);
    two.ok(two.set_real(0, 1.5));
    two.ok(two.set_int(0, 3));
    let (f, c) = Fmu3::<Shared>::try_instantiate(CS3, fmi_layer::guid::<Shared>(), false, false);
    assert!(c.is_null());
    assert!(f.log.contains("value reference 0 is shared by 'n' and 'x'"), "{}", f.log.dump());
}

#[test]
fn the_logger_may_read_but_not_drive_the_instance() {
    let f = stepping();
    let c = f.c;
    let (mut a, mut b, mut e, mut t) = (false, false, false, 0.0);
    let step = |c: *mut c_void, h: f64, a: &mut bool, b: &mut bool, e: &mut bool, t: &mut f64| unsafe {
        abi3::do_step::<Lag>(c, 0.0, h, false, a, b, e, t)
    };
    // A refused step logs an error; from the logger, a step and a set are refused ...
    f.log.arm(Reentry::Call(Box::new(|c| {
        let (mut a, mut b, mut e, mut t) = (false, false, false, 0.0);
        unsafe { abi3::do_step::<Lag>(c, 0.0, 0.1, false, &mut a, &mut b, &mut e, &mut t) }
    })));
    assert_eq!(step(c, -1.0, &mut a, &mut b, &mut e, &mut t), ERROR);
    assert_eq!(f.log.reentry_status(), Some(ERROR), "re-entrant fmi3DoStep not refused");
    assert!(f.log.contains("called from the logger during fmi3DoStep"), "{}", f.log.dump());
    assert_eq!(time_of(&f), 0.0, "the nested step moved the clock");
    f.log.arm(Reentry::Call(Box::new(|c| unsafe { abi3::set_float64::<Lag>(c, &VR_U, 1, &1.0, 1) })));
    assert_eq!(step(c, f64::NAN, &mut a, &mut b, &mut e, &mut t), ERROR);
    assert_eq!(f.log.reentry_status(), Some(ERROR));
    // ... a get is served.
    f.log.arm(Reentry::Call(Box::new(|c| unsafe { abi3::get_float64::<Lag>(c, &VR_Y, 1, &mut 0.0, 1) })));
    assert_eq!(step(c, -1.0, &mut a, &mut b, &mut e, &mut t), ERROR);
    assert_eq!(f.log.reentry_status(), Some(OK));
    assert_eq!(step(c, 0.1, &mut a, &mut b, &mut e, &mut t), OK, "the instance still steps");
    // Freed from the logger in the middle of a call: carried out once the call has returned.
    let mut st = null_mut();
    f.ok(unsafe { abi3::get_fmu_state::<Lag>(c, &mut st) });
    f.log.arm(Reentry::Free);
    assert_eq!(step(c, -1.0, &mut a, &mut b, &mut e, &mut t), ERROR);
    assert_eq!(f.log.reentry_status(), Some(OK));
}

#[test]
fn panics_are_contained_and_fatal() {
    let f = stepping();
    f.ok(f.set_f64(&[VR_U], &[PANIC_INPUT]));
    assert_eq!(f.step(0.0, 0.1).0, FATAL);
    let msgs = f.log.take();
    let fatal = |msgs: &[fmi_layer_testing::Message], needle: &str| {
        msgs.iter().any(|(s, c, m)| *s == FATAL && c == "logStatusFatal" && m.contains(needle))
    };
    assert!(fatal(&msgs, "test panic inside do_step"), "{msgs:?}");
    assert_eq!(state_of(&f), MachineState::Fatal);
    refused(&f, f.get_f64(&[VR_Y], 1).0, "not allowed in state Fatal");
    refused(&f, unsafe { abi3::reset::<Lag>(f.c) }, "not allowed in state Fatal");
    let g = continuous();
    g.ok(g.set_f64(&[DVR_U], &[PANIC_INPUT]));
    let mut dx = [0.0];
    assert_eq!(unsafe { abi3::get_continuous_state_derivatives::<Decay>(g.c, dx.as_mut_ptr(), 1) }, FATAL);
    assert!(fatal(&g.log.take(), "test panic inside get_derivatives"));
    // Drop frees both: fmi3FreeInstance is allowed in Fatal.
}
