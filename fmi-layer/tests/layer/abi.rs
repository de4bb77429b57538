//! The generic `abi` functions driven like a C importer would.
use crate::common;

use std::ffi::{c_char, CString};
use std::ptr::{null, null_mut};

use common::*;
use fmi_layer::ffi::*;
use fmi_layer::{abi, MachineState};

fn instantiate(ty: fmi2Type, guid: &str, name: Option<&str>, cb: Option<&fmi2CallbackFunctions>) -> fmi2Component {
    let name = name.map(|n| CString::new(n).unwrap());
    let guid = CString::new(guid).unwrap();
    unsafe {
        abi::instantiate::<Lag>(
            name.as_ref().map_or(null(), |n| n.as_ptr()),
            ty,
            guid.as_ptr(),
            c"file:/tmp".as_ptr(),
            cb.map_or(null(), |c| c as *const _),
            0,
            0,
        )
    }
}

#[test]
fn instantiate_checks_type_guid_and_name() {
    let log = Log::default();
    let cb = callbacks(&log);
    assert!(instantiate(fmi2Type_fmi2CoSimulation, "{wrong}", Some("a"), Some(&cb)).is_null());
    assert!(log.contains("GUID '{wrong}' does not match"), "{}", log.dump());
    assert!(instantiate(fmi2Type_fmi2ModelExchange, fmi_layer::guid::<Lag>(), Some("a"), Some(&cb)).is_null());
    assert!(log.contains("fmuType fmi2ModelExchange: this FMU implements Co-Simulation only"), "{}", log.dump());
    assert!(instantiate(7, fmi_layer::guid::<Lag>(), Some("a"), Some(&cb)).is_null());
    assert!(log.contains("fmuType 7 is neither"), "{}", log.dump());
    assert!(instantiate(fmi2Type_fmi2CoSimulation, fmi_layer::guid::<Lag>(), None, Some(&cb)).is_null());
    assert!(log.contains("instanceName is NULL"), "{}", log.dump());
    for (status, _, _) in log.take() {
        assert_eq!(status, ERROR);
    }
    // NULL guid
    let c = unsafe { abi::instantiate::<Lag>(c"a".as_ptr(), fmi2Type_fmi2CoSimulation, null(), null(), &cb, 0, 0) };
    assert!(c.is_null());
    assert!(log.contains("fmuGUID is NULL"));
}

#[test]
fn missing_callbacks_or_logger_are_tolerated() {
    // NULL functions struct
    let c = instantiate(fmi2Type_fmi2CoSimulation, fmi_layer::guid::<Lag>(), Some("a"), None);
    assert!(!c.is_null());
    unsafe {
        assert_eq!(abi::do_step::<Lag>(c, 0.0, 1.0, 0), ERROR); // wrong state, nothing to log to
        assert_eq!(abi::enter_initialization_mode::<Lag>(c), OK);
        abi::free_instance::<Lag>(c);
    }
    // struct with NULL logger
    let cb = fmi2CallbackFunctions {
        logger: None,
        allocateMemory: None,
        freeMemory: None,
        stepFinished: None,
        componentEnvironment: null_mut(),
    };
    let c = instantiate(fmi2Type_fmi2CoSimulation, fmi_layer::guid::<Lag>(), Some("a"), Some(&cb));
    assert!(!c.is_null());
    unsafe {
        assert_eq!(abi::set_debug_logging::<Lag>(c, 1, 0, null()), OK);
        assert_eq!(abi::get_real::<Lag>(c, &VR_Y, 1, &mut 0.0), ERROR);
        abi::free_instance::<Lag>(c);
    }
    // failing instantiate without logger
    assert!(instantiate(fmi2Type_fmi2CoSimulation, "x", Some("a"), None).is_null());
}

#[test]
fn resource_location_is_parsed() {
    let f = Fmu::new(true);
    assert_eq!(f.instance().resource_dir().unwrap(), std::path::Path::new("/tmp/lag resources"));
    assert_eq!(f.instance().instance_name().to_str().unwrap(), "inst");
    let log = Log::default();
    let cb = callbacks(&log);
    let c = unsafe {
        abi::instantiate::<Lag>(
            c"b".as_ptr(),
            fmi2Type_fmi2CoSimulation,
            c"{5d0c2b6e-lag-test}".as_ptr(),
            c"http://example.com/x".as_ptr(),
            &cb,
            0,
            1,
        )
    };
    assert!(!c.is_null());
    let inst = unsafe { &*fmi_layer::boundary::instance_of::<Lag>(c) };
    assert!(inst.resource_dir().is_none());
    let msgs = log.take();
    assert!(msgs.iter().any(|(s, cat, m)| *s == WARNING && cat == "logStatusWarning" && m.contains("resources")));
    unsafe { abi::free_instance::<Lag>(c) };
}

#[test]
fn wrong_state_calls_are_refused_and_named() {
    let f = Fmu::new(false);
    assert_eq!(f.step(0.0, 0.1), ERROR);
    assert!(f.log.contains("fmi2DoStep: not allowed in state Instantiated"), "{}", f.log.dump());
    assert_eq!(f.exit(), ERROR);
    assert!(f.log.contains("fmi2ExitInitializationMode: not allowed in state Instantiated"));
    assert_eq!(f.get_real(VR_Y).0, ERROR);
    assert_eq!(unsafe { abi::terminate::<Lag>(f.c) }, ERROR);
    assert_eq!(unsafe { abi::get_real_status::<Lag>(f.c, fmi2StatusKind_fmi2LastSuccessfulTime, &mut 0.0) }, ERROR);
    assert_eq!(f.instance().state(), MachineState::Instantiated);

    assert_eq!(f.setup(0.0, None), OK);
    assert_eq!(f.enter(), OK);
    assert_eq!(f.setup(0.0, None), ERROR);
    assert!(f.log.contains("fmi2SetupExperiment: not allowed in state InitializationMode"));
    assert_eq!(f.enter(), ERROR);
    assert_eq!(f.step(0.0, 0.1), ERROR);
    assert_eq!(f.instance().state(), MachineState::InitializationMode);
    assert_eq!(f.exit(), OK);
    assert_eq!(f.exit(), ERROR);
    assert_eq!(f.enter(), ERROR);
    assert_eq!(f.instance().state(), MachineState::StepComplete);

    assert_eq!(unsafe { abi::terminate::<Lag>(f.c) }, OK);
    assert_eq!(f.step(0.0, 0.1), ERROR);
    assert!(f.log.contains("fmi2DoStep: not allowed in state Terminated"));
    assert_eq!(f.set_real(VR_U, 1.0), ERROR);
    assert_eq!(f.get_real(VR_Y).0, OK);
    assert_eq!(unsafe { abi::terminate::<Lag>(f.c) }, ERROR);
    assert_eq!(unsafe { abi::reset::<Lag>(f.c) }, OK);
    assert_eq!(f.instance().state(), MachineState::Instantiated);
}

#[test]
fn setup_experiment_validates_and_stop_time_is_enforced() {
    let f = Fmu::new(false);
    assert_eq!(f.setup(f64::NAN, None), ERROR);
    assert_eq!(f.setup(1.0, Some(0.5)), ERROR);
    assert_eq!(unsafe { abi::setup_experiment::<Lag>(f.c, 1, -1.0, 0.0, 0, 0.0) }, ERROR);
    assert_eq!(f.setup(1.0, Some(1.3)), OK);
    assert_eq!(f.instance().start_time(), 1.0);
    assert_eq!(f.enter(), OK);
    assert_eq!(f.exit(), OK);
    assert_eq!(f.instance().time(), 1.0);
    assert_eq!(f.step(1.0, 0.2), OK);
    assert_eq!(f.step(1.2, 0.2), ERROR);
    assert!(f.log.contains("would pass stopTime 1.3"), "{}", f.log.dump());
    assert_eq!(f.step(1.2, 0.1), OK); // exactly to the stop time (within rounding)
}

#[test]
fn null_component_is_an_error_everywhere() {
    let c = null_mut();
    let mut st: fmi2FMUstate = null_mut();
    let mut r = 0.0;
    let mut i = 0;
    let mut s: fmi2Status = 0;
    let mut p: fmi2String = null();
    type L = Lag;
    unsafe {
        let results = [
            abi::set_debug_logging::<L>(c, 1, 0, null()),
            abi::setup_experiment::<L>(c, 0, 0.0, 0.0, 0, 0.0),
            abi::enter_initialization_mode::<L>(c),
            abi::exit_initialization_mode::<L>(c),
            abi::terminate::<L>(c),
            abi::reset::<L>(c),
            abi::get_real::<L>(c, &0, 1, &mut r),
            abi::get_integer::<L>(c, &0, 1, &mut i),
            abi::get_boolean::<L>(c, &0, 1, &mut i),
            abi::get_string::<L>(c, &0, 1, &mut p),
            abi::set_real::<L>(c, &0, 1, &r),
            abi::set_integer::<L>(c, &0, 1, &i),
            abi::set_boolean::<L>(c, &0, 1, &i),
            abi::set_string::<L>(c, &0, 1, &p),
            abi::get_fmu_state::<L>(c, &mut st),
            abi::set_fmu_state::<L>(c, st),
            abi::free_fmu_state::<L>(c, &mut st),
            abi::serialized_fmu_state_size::<L>(c, st, &mut 0),
            abi::serialize_fmu_state::<L>(c, st, null_mut(), 0),
            abi::de_serialize_fmu_state::<L>(c, null(), 0, &mut st),
            abi::get_directional_derivative::<L>(c, null(), 0, null(), 0, null(), null_mut()),
            abi::set_real_input_derivatives::<L>(c, null(), 0, null(), null()),
            abi::get_real_output_derivatives::<L>(c, null(), 0, null(), null_mut()),
            abi::do_step::<L>(c, 0.0, 1.0, 0),
            abi::cancel_step::<L>(c),
            abi::get_status::<L>(c, 0, &mut s),
            abi::get_real_status::<L>(c, 2, &mut r),
            abi::get_integer_status::<L>(c, 0, &mut i),
            abi::get_boolean_status::<L>(c, 3, &mut i),
            abi::get_string_status::<L>(c, 1, &mut p),
        ];
        assert!(results.iter().all(|&x| x == ERROR), "{results:?}");
        abi::free_instance::<L>(c);
    }
}

#[test]
fn null_arrays_and_empty_calls() {
    let f = Fmu::initialized();
    unsafe {
        assert_eq!(abi::get_real::<Lag>(f.c, null(), 0, null_mut()), OK);
        assert_eq!(abi::set_real::<Lag>(f.c, null(), 0, null()), OK);
        assert_eq!(abi::get_boolean::<Lag>(f.c, null(), 0, null_mut()), OK);
        assert_eq!(abi::get_real::<Lag>(f.c, null(), 1, &mut 0.0), ERROR);
        assert!(f.log.contains("fmi2GetReal: argument 'vr' is NULL"));
        assert_eq!(abi::get_real::<Lag>(f.c, &VR_Y, 1, null_mut()), ERROR);
        assert!(f.log.contains("argument 'value' is NULL"));
        assert_eq!(abi::set_integer::<Lag>(f.c, &VR_METHOD, 1, null()), ERROR);
        assert_eq!(abi::get_fmu_state::<Lag>(f.c, null_mut()), ERROR);
        assert_eq!(abi::set_fmu_state::<Lag>(f.c, null_mut()), ERROR);
        assert_eq!(abi::free_fmu_state::<Lag>(f.c, null_mut()), OK);
        let mut st: fmi2FMUstate = null_mut();
        assert_eq!(abi::free_fmu_state::<Lag>(f.c, &mut st), OK);
        assert_eq!(abi::serialized_fmu_state_size::<Lag>(f.c, null_mut(), &mut 0), ERROR);
        assert_eq!(abi::de_serialize_fmu_state::<Lag>(f.c, null(), 5, &mut st), ERROR);
        assert_eq!(abi::get_real_status::<Lag>(f.c, fmi2StatusKind_fmi2LastSuccessfulTime, null_mut()), ERROR);
        assert_eq!(abi::set_debug_logging::<Lag>(f.c, 1, 2, null()), ERROR);
        assert!(f.log.contains("argument 'categories' is NULL"));
    }
}

#[test]
fn unknown_vr_and_type_mismatch() {
    let f = Fmu::initialized();
    let (s, v) = f.get_real(42);
    assert_eq!((s, v.is_nan()), (ERROR, true));
    assert!(f.log.contains("unknown Real value reference 42"));
    assert_eq!(f.get_int(VR_Y).0, ERROR); // vr 3 exists only as a Real
    assert!(f.log.contains("vr 3 ('y') has type Real, not Integer"), "{}", f.log.dump());
    assert_eq!(f.get_bool(VR_STEPS).0, ERROR);
    assert!(f.log.contains("vr 8 ('steps') has type Integer, not Boolean"), "{}", f.log.dump());
    assert_eq!(f.get_bool(VR_K).0, ERROR);
    assert!(f.log.contains("vr 1 ('K') has type Real, not Boolean"), "{}", f.log.dump());
    assert_eq!(f.set_bool(VR_U, 1), ERROR);
    // valid vrs are fine, one bad vr in an array fails the whole call without writing
    let vrs = [VR_T, VR_Y, 42];
    let mut out = [-1.0; 3];
    assert_eq!(unsafe { abi::get_real::<Lag>(f.c, vrs.as_ptr(), 3, out.as_mut_ptr()) }, ERROR);
    assert_eq!(out, [-1.0; 3]);
}

#[test]
fn typed_get_set_and_enumeration_and_boolean() {
    let f = Fmu::new(false);
    assert_eq!(f.set_int(VR_METHOD, 1), OK);
    assert_eq!(f.set_int(VR_METHOD, 3), ERROR);
    assert!(f.log.contains("3 is not an item of enumeration 'Lag.Method'"), "{}", f.log.dump());
    assert_eq!(f.set_bool(VR_ENABLED, 42), OK); // nonzero = true
    assert_eq!(f.setup(0.0, None), OK);
    assert_eq!(f.enter(), OK);
    assert_eq!(f.get_int(VR_METHOD), (OK, 1));
    assert_eq!(f.get_bool(VR_ENABLED), (OK, 1));
    assert_eq!(f.set_bool(VR_ENABLED, 0), OK);
    assert_eq!(f.get_bool(VR_ENABLED), (OK, 0));
    assert_eq!(f.exit(), OK);
    assert_eq!(f.get_int(VR_STEPS), (OK, 0));
    assert_eq!(f.step(0.0, 0.5), OK);
    assert_eq!(f.get_int(VR_STEPS), (OK, 1));
    assert_eq!(f.set_int(VR_STEPS, 5), ERROR); // output
    assert_eq!(f.set_int(VR_METHOD, 2), ERROR); // fixed parameter after init
                                                // strings
    let mut p: fmi2String = null();
    unsafe {
        assert_eq!(abi::get_string::<Lag>(f.c, null(), 0, null_mut()), OK);
        assert_eq!(abi::get_string::<Lag>(f.c, &0, 1, &mut p), ERROR);
        assert_eq!(abi::set_string::<Lag>(f.c, &0, 1, &p), ERROR);
    }
    assert!(f.log.contains("no String variables"));
}

#[test]
fn set_rules_by_causality_and_state() {
    let f = Fmu::new(false);
    assert_eq!(f.set_real(VR_T, 2.0), OK);
    assert_eq!(f.set_real(VR_U, 0.5), OK);
    assert_eq!(f.set_real(VR_Y, 1.0), ERROR);
    assert!(
        f.log.contains(
            "variable 'y' (vr 3, causality output, variability continuous) cannot be set in state Instantiated"
        ),
        "{}",
        f.log.dump()
    );
    assert_eq!(f.set_real(VR_RATE, 1.0), ERROR); // calculated parameter
    assert_eq!(f.setup(0.0, None), OK);
    assert_eq!(f.enter(), OK);
    assert_eq!(f.set_real(VR_T, 4.0), OK);
    assert_eq!(f.set_real(VR_Z, 1.0), ERROR);
    assert_eq!(f.exit(), OK);
    assert_eq!(f.real(VR_RATE), 0.25);
    assert_eq!(f.set_real(VR_T, 3.0), ERROR);
    assert!(f
        .log
        .contains("variable 'T' (vr 0, causality parameter, variability fixed) cannot be set in state StepComplete"));
    assert_eq!(f.real(VR_T), 4.0);
    assert_eq!(f.set_real(VR_K, 3.0), OK); // tunable
    assert_eq!(f.set_real(VR_U, 1.0), OK);
    assert_eq!(f.real(VR_Z), 3.0); // recomputed with the new K and u
}

#[test]
fn non_finite_reals_are_refused_all_or_nothing() {
    let f = Fmu::initialized();
    assert_eq!(f.set_real(VR_U, 0.25), OK);
    for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        assert_eq!(f.set_reals(&[VR_U, VR_K], &[1.0, bad]), ERROR);
        assert_eq!(f.real(VR_U), 0.25, "first element must not be applied");
    }
    assert!(f.log.contains("variable 'K' (vr 1): value NaN is not finite"), "{}", f.log.dump());
    assert!(f.log.contains("value inf is not finite"));
    assert_eq!(f.set_reals(&[VR_U, VR_Y], &[1.0, 1.0]), ERROR);
    assert_eq!(f.real(VR_U), 0.25);
}

#[test]
fn initialization_failure_keeps_initialization_mode() {
    let f = Fmu::new(false);
    assert_eq!(f.set_real(VR_T, -1.0), OK);
    assert_eq!(f.enter(), OK);
    assert_eq!(f.exit(), ERROR);
    assert!(
        f.log.contains("fmi2ExitInitializationMode: initialization failed: parameter T must be > 0, got -1"),
        "{}",
        f.log.dump()
    );
    assert_eq!(f.instance().state(), MachineState::InitializationMode);
    assert_eq!(f.real(VR_RATE), 0.0, "a refused initialization leaves the model unchanged");
    assert_eq!(f.step(0.0, 0.1), ERROR);
    assert_eq!(f.set_real(VR_T, 0.5), OK);
    assert_eq!(f.exit(), OK);
    assert_eq!(f.real(VR_RATE), 2.0);
}

#[test]
fn stale_outputs_are_recomputed_before_reading() {
    let f = Fmu::initialized();
    assert_eq!(f.real(VR_Z), 0.0);
    assert_eq!(f.set_real(VR_U, 1.5), OK);
    assert_eq!(f.real(VR_Z), 3.0, "z = K*u + y must follow u without a step");
    assert_eq!(f.real(VR_Y), 0.0, "y has no direct feedthrough");
    // during initialization mode, too
    let g = Fmu::new(false);
    assert_eq!(g.setup(0.0, None), OK);
    assert_eq!(g.enter(), OK);
    assert_eq!(g.set_real(VR_U, 2.0), OK);
    assert_eq!(g.real(VR_Z), 4.0);
}

#[test]
fn do_step_argument_checks() {
    let f = Fmu::initialized();
    for (t, h) in [(0.0, 0.0), (0.0, -0.1), (0.0, f64::NAN), (0.0, f64::INFINITY), (f64::NAN, 0.1), (0.1, 0.1)] {
        assert_eq!(f.step(t, h), ERROR, "t={t} h={h}");
    }
    assert!(f.log.contains("currentCommunicationPoint 0.1 does not match the instance time 0"), "{}", f.log.dump());
    assert!(f.log.contains("got t=0, h=-0.1"));
    assert_eq!(f.instance().state(), MachineState::StepComplete);
    assert_eq!(f.instance().time(), 0.0);
    let mut t = 0.0;
    for _ in 0..10 {
        assert_eq!(f.step(t, 0.1), OK);
        t += 0.1; // accumulates rounding differently from the instance: must be tolerated
    }
    // A few ulps off is rounding; 1e-12 s (4500 ulps at t = 1) is another instant.
    assert_eq!(f.step(t + 1e-12, 0.1), ERROR);
    assert_eq!(f.step(t + 4.0 * f64::EPSILON, 0.1), OK);
    assert!((f.instance().time() - 1.1).abs() < 1e-9);
    let mut last = 0.0;
    assert_eq!(unsafe { abi::get_real_status::<Lag>(f.c, fmi2StatusKind_fmi2LastSuccessfulTime, &mut last) }, OK);
    assert_eq!(last, f.instance().time());
}

#[test]
fn model_error_enters_step_failed() {
    let f = Fmu::initialized();
    assert_eq!(f.set_real(VR_U, 10.0), OK);
    assert_eq!(f.step(0.0, 0.1), OK);
    // make the model refuse: fail_above is fixed, so use a fresh instance
    let g = Fmu::new(false);
    assert_eq!(g.set_real(VR_FAIL, 0.5), OK);
    assert_eq!(g.setup(0.0, None), OK);
    assert_eq!(g.enter(), OK);
    assert_eq!(g.exit(), OK);
    assert_eq!(g.set_real(VR_U, 1.0), OK);
    let mut t = 0.0;
    let mut status = OK;
    for _ in 0..20 {
        status = g.step(t, 0.1);
        if status != OK {
            break;
        }
        t += 0.1;
    }
    assert_eq!(status, ERROR);
    assert!(g.log.contains("fmi2DoStep: step from t=0.6"), "{}", g.log.dump());
    assert!(g.log.contains("exceeds fail_above"));
    assert_eq!(g.instance().state(), MachineState::StepFailed);
    assert_eq!(g.step(t, 0.1), ERROR);
    assert!(g.log.contains("not allowed in state StepFailed"));
    assert_eq!(g.set_real(VR_U, 0.0), ERROR);
    assert!(g.get_real(VR_Y).1 > 0.5, "values after the failure are readable");
    let mut last = 0.0;
    assert_eq!(unsafe { abi::get_real_status::<Lag>(g.c, fmi2StatusKind_fmi2LastSuccessfulTime, &mut last) }, OK);
    assert!((last - t).abs() < 1e-12);
    assert_eq!(unsafe { abi::reset::<Lag>(g.c) }, OK);
    assert_eq!(g.instance().state(), MachineState::Instantiated);
    assert_eq!(g.instance().model().fail_above, 1e6);
    assert_eq!(g.instance().time(), 0.0);
}

#[test]
fn panics_are_contained_and_fatal() {
    let f = Fmu::initialized();
    assert_eq!(f.set_real(VR_U, PANIC_INPUT), OK);
    assert_eq!(f.step(0.0, 0.1), FATAL);
    assert_eq!(f.instance().state(), MachineState::Fatal);
    let msgs = f.log.take();
    assert!(
        msgs.iter().any(|(s, c, m)| *s == FATAL && c == "logStatusFatal" && m.contains("test panic inside do_step")),
        "{msgs:?}"
    );
    assert_eq!(f.get_real(VR_Y).0, ERROR);
    assert_eq!(unsafe { abi::reset::<Lag>(f.c) }, ERROR);
    // Drop frees it
}

/// Record `n` steps of y, z and steps as raw bits.
fn run(f: &Fmu, n: usize, h: f64) -> Vec<u64> {
    let mut out = Vec::new();
    for k in 0..n {
        let t = f.instance().time();
        assert_eq!(f.set_real(VR_U, (k as f64 * 0.37).sin()), OK);
        assert_eq!(f.step(t, h), OK);
        out.push(f.real(VR_Y).to_bits());
        out.push(f.real(VR_Z).to_bits());
        out.push(f.get_int(VR_STEPS).1 as u64);
    }
    out
}

#[test]
fn fmu_state_round_trip_is_bit_exact() {
    let f = Fmu::initialized();
    run(&f, 7, 0.013);
    let t_saved = f.instance().time();
    let mut st: fmi2FMUstate = null_mut();
    assert_eq!(f.get_state(&mut st), OK);
    assert!(!st.is_null());
    let first = run(&f, 25, 0.013);
    assert_eq!(f.set_state(st), OK);
    assert_eq!(f.instance().time().to_bits(), t_saved.to_bits());
    let again = run(&f, 25, 0.013);
    assert_eq!(first, again);
    // overwrite the same state in place, then restore it
    let before = st;
    assert_eq!(f.get_state(&mut st), OK);
    assert_eq!(st, before);
    let later = run(&f, 5, 0.013);
    assert_eq!(f.set_state(st), OK);
    assert_eq!(run(&f, 5, 0.013), later);
    assert_eq!(f.free_state(&mut st), OK);
    assert!(st.is_null());
    // state taken in Instantiated can be restored after initialization
    let g = Fmu::new(false);
    let mut s0: fmi2FMUstate = null_mut();
    assert_eq!(g.get_state(&mut s0), OK);
    assert_eq!(g.setup(0.0, None), OK);
    assert_eq!(g.enter(), OK);
    assert_eq!(g.exit(), OK);
    assert_eq!(g.set_state(s0), OK);
    assert_eq!(g.instance().state(), MachineState::Instantiated);
    assert_eq!(g.free_state(&mut s0), OK);
}

#[test]
fn serialization_round_trip_across_instances() {
    let f = Fmu::initialized();
    run(&f, 9, 0.05);
    let mut st: fmi2FMUstate = null_mut();
    assert_eq!(f.get_state(&mut st), OK);
    let bytes = f.serialize(st);
    assert_eq!(&bytes[..8], b"FMI2EXP\0");
    let expected = run(&f, 12, 0.05);
    assert_eq!(f.free_state(&mut st), OK);

    let g = Fmu::new(false); // a fresh instance, still Instantiated
    let mut st2: fmi2FMUstate = null_mut();
    assert_eq!(g.deserialize(&bytes, &mut st2), OK, "{}", g.log.dump());
    assert_eq!(g.set_state(st2), OK);
    assert_eq!(g.instance().state(), MachineState::StepComplete);
    assert_eq!(run(&g, 12, 0.05), expected);
    // re-serializing the deserialized state gives identical bytes
    assert_eq!(g.serialize(st2), bytes);
    // too-small buffer
    let mut small = vec![0u8; bytes.len() - 1];
    let s = unsafe { abi::serialize_fmu_state::<Lag>(g.c, st2, small.as_mut_ptr() as *mut c_char, small.len()) };
    assert_eq!(s, ERROR);
    assert!(g.log.contains("too small"));
    assert_eq!(g.free_state(&mut st2), OK);
}

#[test]
fn bad_serialized_states_are_refused() {
    let f = Fmu::initialized();
    run(&f, 3, 0.1);
    let mut st: fmi2FMUstate = null_mut();
    assert_eq!(f.get_state(&mut st), OK);
    let bytes = f.serialize(st);
    assert_eq!(f.free_state(&mut st), OK);
    let mut out: fmi2FMUstate = null_mut();
    let refuse = |b: &[u8], needle: &str| {
        let mut o: fmi2FMUstate = null_mut();
        assert_eq!(f.deserialize(b, &mut o), ERROR, "{needle}");
        assert!(o.is_null());
        assert!(f.log.contains(needle), "expected '{needle}' in {}", f.log.dump());
    };
    for n in [0, 5, 8, 20, bytes.len() / 2, bytes.len() - 1] {
        refuse(&bytes[..n], "truncated");
    }
    let mut long = bytes.clone();
    long.push(0);
    refuse(&long, "trailing");
    let mut bad = bytes.clone();
    let k = bytes.len() - 10;
    bad[k] ^= 0x40;
    refuse(&bad, "CRC mismatch");
    let mut bad = bytes.clone();
    bad[0] = b'X';
    refuse(&bad, "bad magic");
    let mut bad = bytes.clone();
    bad[8] = 9;
    refuse(&bad, "format version 9");
    let mut bad = bytes.clone();
    bad[16 + 2] = b'X'; // inside the GUID
    refuse(&bad, "another model");
    // the untouched blob still works
    assert_eq!(f.deserialize(&bytes, &mut out), OK);
    assert_eq!(f.free_state(&mut out), OK);
    // a foreign state pointer is refused
    let mut junk = [0u64; 16];
    assert_eq!(f.set_state(junk.as_mut_ptr() as fmi2FMUstate), ERROR);
    assert!(f.log.contains("not an FMU state of this instance"));
}

#[test]
fn debug_logging_categories() {
    let f = Fmu::new(false);
    assert_eq!(f.setup(0.0, None), OK);
    assert!(f.log.take().is_empty(), "logging off: no trace messages");
    let cats = [c"logEvents".as_ptr()];
    assert_eq!(unsafe { abi::set_debug_logging::<Lag>(f.c, 1, 1, cats.as_ptr()) }, OK);
    assert_eq!(f.enter(), OK);
    assert_eq!(f.exit(), OK);
    assert_eq!(f.step(0.0, 0.1), OK); // traced in logAll only
    let msgs = f.log.take();
    assert!(msgs.iter().all(|(s, c, _)| *s == OK && c == "logEvents"), "{msgs:?}");
    assert!(msgs.iter().any(|(_, _, m)| m.contains("initialized at t=0")), "{msgs:?}");
    // unknown category: error, nothing changes
    let evil = CString::new("logNope%s%n").unwrap();
    let cats = [c"logAll".as_ptr(), evil.as_ptr()];
    assert_eq!(unsafe { abi::set_debug_logging::<Lag>(f.c, 1, 2, cats.as_ptr()) }, ERROR);
    assert!(f.log.contains("unknown log category 'logNope%s%n'"));
    let null_cat = [null::<c_char>()];
    assert_eq!(unsafe { abi::set_debug_logging::<Lag>(f.c, 1, 1, null_cat.as_ptr()) }, ERROR);
    f.log.take();
    assert_eq!(f.step(0.1, 0.1), OK);
    assert!(f.log.take().is_empty(), "logAll must still be off");
    // all categories on
    assert_eq!(unsafe { abi::set_debug_logging::<Lag>(f.c, 1, 0, null()) }, OK);
    assert_eq!(f.step(0.2, 0.1), OK);
    assert!(f.log.take().iter().any(|(_, c, m)| c == "logAll" && m.contains("fmi2DoStep: t=0.2")));
    // all off: errors are still logged
    assert_eq!(unsafe { abi::set_debug_logging::<Lag>(f.c, 0, 0, null()) }, OK);
    assert_eq!(f.step(0.3, 0.1), OK);
    assert!(f.log.take().is_empty());
    assert_eq!(f.step(5.0, 0.1), ERROR);
    let msgs = f.log.take();
    assert_eq!(msgs.len(), 1);
    assert_eq!((msgs[0].0, msgs[0].1.as_str()), (ERROR, "logStatusError"));
}

// fmi-sys' genuinely variadic C logger (vsnprintf-based, from its logger.c), forwarding to the
// `log` crate; naming it from Rust is what links that C object into this test.
use fmi_sys::fmi2::logger::callback_logger_handler;

#[test]
fn real_variadic_logger_gets_percent_s() {
    let cb = fmi2CallbackFunctions {
        logger: Some(callback_logger_handler),
        allocateMemory: None,
        freeMemory: None,
        stepFinished: None,
        componentEnvironment: null_mut(),
    };
    let c = instantiate(fmi2Type_fmi2CoSimulation, fmi_layer::guid::<Lag>(), Some("%n%n%s"), Some(&cb));
    assert!(!c.is_null());
    let evil = CString::new("%n%s%s%n").unwrap();
    let cats = [evil.as_ptr()];
    unsafe {
        // a message full of conversion specifiers goes through vsnprintf harmlessly
        assert_eq!(abi::set_debug_logging::<Lag>(c, 1, 1, cats.as_ptr()), ERROR);
        assert_eq!(abi::set_debug_logging::<Lag>(c, 1, 0, null()), OK);
        assert_eq!(abi::setup_experiment::<Lag>(c, 0, 0.0, 0.0, 0, 0.0), OK);
        abi::free_instance::<Lag>(c);
    }
}

#[test]
fn status_queries_and_unsupported_functions() {
    let f = Fmu::initialized();
    let mut s: fmi2Status = 99;
    let mut b = 7;
    let mut i = 0;
    let mut p: fmi2String = null();
    unsafe {
        assert_eq!(abi::set_debug_logging::<Lag>(f.c, 1, 0, null()), OK);
        assert_eq!(abi::get_status::<Lag>(f.c, fmi2StatusKind_fmi2DoStepStatus, &mut s), DISCARD);
        assert!(f.log.contains("no asynchronous step"));
        assert_eq!(abi::get_string_status::<Lag>(f.c, fmi2StatusKind_fmi2PendingStatus, &mut p), DISCARD);
        assert_eq!(abi::get_boolean_status::<Lag>(f.c, fmi2StatusKind_fmi2Terminated, &mut b), OK);
        assert_eq!(b, 0);
        assert_eq!(abi::get_boolean_status::<Lag>(f.c, fmi2StatusKind_fmi2LastSuccessfulTime, &mut b), DISCARD);
        assert_eq!(abi::get_real_status::<Lag>(f.c, fmi2StatusKind_fmi2Terminated, &mut 0.0), DISCARD);
        assert_eq!(abi::get_integer_status::<Lag>(f.c, fmi2StatusKind_fmi2LastSuccessfulTime, &mut i), DISCARD);
        assert_eq!(abi::get_real_status::<Lag>(f.c, 77, &mut 0.0), ERROR);
        assert_eq!(abi::cancel_step::<Lag>(f.c), ERROR);
        assert_eq!(abi::get_directional_derivative::<Lag>(f.c, &VR_Y, 1, &VR_U, 1, &1.0, &mut 0.0), ERROR);
        assert!(f.log.contains("fmi2GetDirectionalDerivative: not supported"));
        assert_eq!(abi::set_real_input_derivatives::<Lag>(f.c, &VR_U, 1, &1, &1.0), ERROR);
        assert_eq!(abi::get_real_output_derivatives::<Lag>(f.c, &VR_Y, 1, &1, &mut 0.0), ERROR);
        assert!(f.log.contains("fmi2GetRealOutputDerivatives: not supported"));
    }
    assert_eq!(f.instance().state(), MachineState::StepComplete);
}

#[test]
fn reset_restores_defaults_and_keeps_logging() {
    let f = Fmu::initialized();
    assert_eq!(unsafe { abi::set_debug_logging::<Lag>(f.c, 1, 0, null()) }, OK);
    assert_eq!(f.set_real(VR_U, 1.0), OK);
    assert_eq!(f.step(0.0, 1.0), OK);
    assert_eq!(unsafe { abi::reset::<Lag>(f.c) }, OK);
    assert_eq!(f.instance().state(), MachineState::Instantiated);
    assert_eq!(f.instance().model().y, 0.0);
    assert_eq!(f.instance().model().history.len(), 0);
    assert_eq!(f.instance().stop_time(), None);
    assert!(f.instance().logger().logging_on());
    assert_eq!(f.setup(0.0, None), OK);
    assert_eq!(f.enter(), OK);
    assert_eq!(f.exit(), OK);
    assert_eq!(f.real(VR_U), 0.0);
}

#[test]
fn many_instances_on_many_threads() {
    let reference = {
        let f = Fmu::initialized();
        run(&f, 200, 0.01)
    };
    let handles: Vec<_> = (0..8)
        .map(|k| {
            std::thread::spawn(move || {
                let f = Fmu::initialized();
                if k % 2 == 1 {
                    // odd threads get a different input history first, then are reset
                    assert_eq!(f.set_real(VR_U, 5.0), OK);
                    assert_eq!(f.step(0.0, 0.5), OK);
                    assert_eq!(unsafe { abi::reset::<Lag>(f.c) }, OK);
                    assert_eq!(f.setup(0.0, Some(10.0)), OK);
                    assert_eq!(f.enter(), OK);
                    assert_eq!(f.exit(), OK);
                }
                run(&f, 200, 0.01)
            })
        })
        .collect();
    for h in handles {
        assert_eq!(h.join().unwrap(), reference);
    }
    // an instance created on one thread and stepped on another
    let f = Fmu::initialized();
    let f = std::thread::spawn(move || {
        run(&f, 10, 0.01);
        f
    })
    .join()
    .unwrap();
    assert_eq!(f.get_int(VR_STEPS), (OK, 10));
}

#[test]
fn outputs_the_model_cannot_compute_are_refused_not_returned() {
    let f = Fmu::initialized();
    // K·u overflows: the model's update_outputs reports it and the get fails with a message.
    assert_eq!(f.set_reals(&[VR_K, VR_U], &[1e300, 1e300]), OK);
    let mut z = [0.0];
    assert_eq!(unsafe { abi::get_real::<Lag>(f.c, &VR_Z, 1, z.as_mut_ptr()) }, ERROR);
    assert!(f.log.contains("cannot be computed"));
    assert_eq!(z, [0.0], "nothing written on a refused get");
    // Back to sane inputs, the same instance answers again.
    assert_eq!(f.set_reals(&[VR_U], &[1.0]), OK);
    assert_eq!(unsafe { abi::get_real::<Lag>(f.c, &VR_Z, 1, z.as_mut_ptr()) }, OK);
    assert!(z[0].is_finite());
}
