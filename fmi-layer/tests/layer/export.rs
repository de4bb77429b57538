//! The exported C symbols exist with the standard signatures and drive a short simulation.
use crate::common;
use common::*;
use fmi_layer::ffi::*;
use std::ffi::{CStr, CString};

fmi_layer::export_fmi2!(common::Lag, check_signatures: fmi_sys::fmi2);

// The macro's functions are not nameable; link to them by symbol, as an importer would.
extern "C" {
    fn fmi2GetVersion() -> *const std::ffi::c_char;
    fn fmi2GetTypesPlatform() -> *const std::ffi::c_char;
    fn fmi2Instantiate(
        name: fmi2String,
        ty: fmi2Type,
        guid: fmi2String,
        res: fmi2String,
        f: *const fmi2CallbackFunctions,
        visible: fmi2Boolean,
        logging_on: fmi2Boolean,
    ) -> fmi2Component;
    fn fmi2SetupExperiment(
        c: fmi2Component,
        td: fmi2Boolean,
        tol: f64,
        t0: f64,
        sd: fmi2Boolean,
        t1: f64,
    ) -> fmi2Status;
    fn fmi2EnterInitializationMode(c: fmi2Component) -> fmi2Status;
    fn fmi2ExitInitializationMode(c: fmi2Component) -> fmi2Status;
    fn fmi2SetReal(c: fmi2Component, vr: *const u32, n: usize, v: *const f64) -> fmi2Status;
    fn fmi2GetReal(c: fmi2Component, vr: *const u32, n: usize, v: *mut f64) -> fmi2Status;
    fn fmi2DoStep(c: fmi2Component, t: f64, h: f64, no_set: fmi2Boolean) -> fmi2Status;
    fn fmi2Terminate(c: fmi2Component) -> fmi2Status;
    fn fmi2FreeInstance(c: fmi2Component);
}

#[test]
fn exported_entry_points_run_a_simulation() {
    unsafe {
        assert_eq!(CStr::from_ptr(fmi2GetVersion()).to_str().unwrap(), "2.0");
        assert_eq!(CStr::from_ptr(fmi2GetTypesPlatform()).to_str().unwrap(), "default");
        let log = Box::new(Log::default());
        let cb = callbacks(&log);
        let name = CString::new("x").unwrap();
        let guid = CString::new(fmi_layer::guid::<Lag>()).unwrap();
        let c = fmi2Instantiate(name.as_ptr(), fmi2Type_fmi2CoSimulation, guid.as_ptr(), std::ptr::null(), &cb, 0, 1);
        assert!(!c.is_null());
        assert!(log.contains("resources unavailable"), "{}", log.dump());
        assert_eq!(fmi2SetupExperiment(c, 0, 0.0, 0.0, 0, 0.0), OK);
        assert_eq!(fmi2EnterInitializationMode(c), OK);
        assert_eq!(fmi2ExitInitializationMode(c), OK);
        let vr = VR_U;
        assert_eq!(fmi2SetReal(c, &vr, 1, &1.0), OK);
        let mut t = 0.0;
        for _ in 0..10 {
            assert_eq!(fmi2DoStep(c, t, 0.1, 1), OK);
            t += 0.1;
        }
        let mut y = 0.0;
        assert_eq!(fmi2GetReal(c, &VR_Y, 1, &mut y), OK);
        assert!((y - (1.0 - (-1.0f64).exp())).abs() < 1e-12, "{y}");
        assert_eq!(fmi2DoStep(std::ptr::null_mut(), 0.0, 0.1, 1), ERROR);
        assert_eq!(fmi2Terminate(c), OK);
        fmi2FreeInstance(c);
        fmi2FreeInstance(std::ptr::null_mut());
    }
}

/// `ffi::fmi2EventInfo` (fmi2NewDiscreteStates, left out of the compile-time checks like the
/// callbacks) has the layout of the official header's struct.
#[test]
fn event_info_has_the_header_layout() {
    use std::mem::{align_of, offset_of, size_of};
    type Ours = fmi_layer::ffi::fmi2EventInfo;
    type Header = fmi_sys::fmi2::fmi2EventInfo;
    assert_eq!((size_of::<Ours>(), align_of::<Ours>()), (size_of::<Header>(), align_of::<Header>()));
    assert_eq!(offset_of!(Ours, newDiscreteStatesNeeded), offset_of!(Header, newDiscreteStatesNeeded));
    assert_eq!(offset_of!(Ours, terminateSimulation), offset_of!(Header, terminateSimulation));
    assert_eq!(
        offset_of!(Ours, nominalsOfContinuousStatesChanged),
        offset_of!(Header, nominalsOfContinuousStatesChanged)
    );
    assert_eq!(offset_of!(Ours, valuesOfContinuousStatesChanged), offset_of!(Header, valuesOfContinuousStatesChanged));
    assert_eq!(offset_of!(Ours, nextEventTimeDefined), offset_of!(Header, nextEventTimeDefined));
    assert_eq!(offset_of!(Ours, nextEventTime), offset_of!(Header, nextEventTime));
    // Same field types, or this does not compile.
    let h = Header::default();
    let _ = Ours {
        newDiscreteStatesNeeded: h.newDiscreteStatesNeeded,
        terminateSimulation: h.terminateSimulation,
        nominalsOfContinuousStatesChanged: h.nominalsOfContinuousStatesChanged,
        valuesOfContinuousStatesChanged: h.valuesOfContinuousStatesChanged,
        nextEventTimeDefined: h.nextEventTimeDefined,
        nextEventTime: h.nextEventTime,
    };
}

/// `ffi::fmi2CallbackFunctions` has the layout of the official header's struct (bindgen's, in
/// `fmi-sys`); the other exported signatures are checked at compile time by the macro above.
#[test]
fn callback_struct_has_the_header_layout() {
    use std::mem::{align_of, offset_of, size_of};
    type Ours = fmi_layer::ffi::fmi2CallbackFunctions;
    type Header = fmi_sys::fmi2::fmi2CallbackFunctions;
    assert_eq!((size_of::<Ours>(), align_of::<Ours>()), (size_of::<Header>(), align_of::<Header>()));
    assert_eq!(offset_of!(Ours, logger), offset_of!(Header, logger));
    assert_eq!(offset_of!(Ours, allocateMemory), offset_of!(Header, allocateMemory));
    assert_eq!(offset_of!(Ours, freeMemory), offset_of!(Header, freeMemory));
    assert_eq!(offset_of!(Ours, stepFinished), offset_of!(Header, stepFinished));
    assert_eq!(offset_of!(Ours, componentEnvironment), offset_of!(Header, componentEnvironment));
    use fmi_layer::ffi as o;
    use fmi_sys::fmi2 as h;
    // Same types, or this does not compile.
    let logger: o::fmi2CallbackLogger = None;
    let _: h::fmi2CallbackLogger = logger;
    let _: (h::fmi2Component, h::fmi2FMUstate, h::fmi2String, h::fmi2Real, h::fmi2Integer, h::fmi2Byte) = (
        std::ptr::null_mut() as o::fmi2Component,
        std::ptr::null_mut() as o::fmi2FMUstate,
        std::ptr::null() as o::fmi2String,
        0.0 as o::fmi2Real,
        0 as o::fmi2Integer,
        0 as o::fmi2Byte,
    );
    let ours = [o::fmi2Status_fmi2OK, o::fmi2Status_fmi2Warning, o::fmi2Status_fmi2Discard, o::fmi2Status_fmi2Error];
    let header = [h::fmi2Status_fmi2OK, h::fmi2Status_fmi2Warning, h::fmi2Status_fmi2Discard, h::fmi2Status_fmi2Error];
    assert_eq!(ours, header);
    assert_eq!(
        (o::fmi2Status_fmi2Fatal, o::fmi2Status_fmi2Pending),
        (h::fmi2Status_fmi2Fatal, h::fmi2Status_fmi2Pending)
    );
    assert_eq!(
        (o::fmi2Type_fmi2ModelExchange, o::fmi2Type_fmi2CoSimulation),
        (h::fmi2Type_fmi2ModelExchange, h::fmi2Type_fmi2CoSimulation)
    );
    let kinds = [
        o::fmi2StatusKind_fmi2DoStepStatus,
        o::fmi2StatusKind_fmi2PendingStatus,
        o::fmi2StatusKind_fmi2LastSuccessfulTime,
        o::fmi2StatusKind_fmi2Terminated,
    ];
    let header_kinds = [
        h::fmi2StatusKind_fmi2DoStepStatus,
        h::fmi2StatusKind_fmi2PendingStatus,
        h::fmi2StatusKind_fmi2LastSuccessfulTime,
        h::fmi2StatusKind_fmi2Terminated,
    ];
    assert_eq!(kinds, header_kinds);
    assert_eq!((o::fmi2True as i64, o::fmi2False as i64), (h::fmi2True as i64, h::fmi2False as i64));
}

/// The FMI 3.0 entry points of the same model, checked against the official FMI 3.0 headers.
mod fmi3 {
    use super::common::{Lag, Log, ERROR, OK, VR_METHOD, VR_STEPS, VR_U, VR_Y, WARNING};
    use fmi_layer::ffi::*;
    use std::ffi::{c_void, CStr, CString};
    use std::ptr::{null, null_mut};

    fmi_layer::export_fmi3!(Lag, check_signatures: fmi_sys::fmi3);

    type Values = unsafe extern "C" fn(fmi3Instance, *const u32, usize, *mut c_void, usize) -> fmi3Status;
    type Binaries = unsafe extern "C" fn(fmi3Instance, *const u32, usize, *mut usize, *mut c_void, usize) -> fmi3Status;
    type Clocks = unsafe extern "C" fn(fmi3Instance, *const u32, usize, *mut c_void) -> fmi3Status;

    // By symbol, as an importer links them (the macro's functions are not nameable).
    extern "C" {
        fn fmi3GetVersion() -> *const std::ffi::c_char;
        fn fmi3InstantiateCoSimulation(
            name: fmi3String,
            token: fmi3String,
            resources: fmi3String,
            visible: fmi3Boolean,
            logging_on: fmi3Boolean,
            event_mode_used: fmi3Boolean,
            early_return_allowed: fmi3Boolean,
            required: *const fmi3ValueReference,
            n_required: usize,
            env: fmi3InstanceEnvironment,
            log: fmi3LogMessageCallback,
            intermediate: fmi3IntermediateUpdateCallback,
        ) -> fmi3Instance;
        fn fmi3InstantiateModelExchange(
            name: fmi3String,
            token: fmi3String,
            resources: fmi3String,
            visible: fmi3Boolean,
            logging_on: fmi3Boolean,
            env: fmi3InstanceEnvironment,
            log: fmi3LogMessageCallback,
        ) -> fmi3Instance;
        fn fmi3EnterInitializationMode(c: fmi3Instance, td: bool, tol: f64, t0: f64, sd: bool, t1: f64) -> fmi3Status;
        fn fmi3ExitInitializationMode(c: fmi3Instance) -> fmi3Status;
        fn fmi3SetFloat64(c: fmi3Instance, vr: *const u32, nvr: usize, v: *const f64, nv: usize) -> fmi3Status;
        fn fmi3GetFloat64(c: fmi3Instance, vr: *const u32, nvr: usize, v: *mut f64, nv: usize) -> fmi3Status;
        fn fmi3GetInt32(c: fmi3Instance, vr: *const u32, nvr: usize, v: *mut i32, nv: usize) -> fmi3Status;
        fn fmi3GetInt64(c: fmi3Instance, vr: *const u32, nvr: usize, v: *mut i64, nv: usize) -> fmi3Status;
        fn fmi3DoStep(
            c: fmi3Instance,
            t: f64,
            h: f64,
            no_set_prior: bool,
            event_handling_needed: *mut bool,
            terminate_simulation: *mut bool,
            early_return: *mut bool,
            last_successful_time: *mut f64,
        ) -> fmi3Status;
        fn fmi3Terminate(c: fmi3Instance) -> fmi3Status;
        fn fmi3FreeInstance(c: fmi3Instance);
    }

    /// The functions of the types the model has no variables of, by symbol name.
    macro_rules! by_name {
        ($ty:ty; $($name:ident),*) => {{
            extern "C" { $(fn $name() -> fmi3Status;)* }
            // SAFETY: only the address is taken; it is called with the declared signature `$ty`.
            [$((stringify!($name), unsafe { std::mem::transmute::<unsafe extern "C" fn() -> fmi3Status, $ty>($name) })),*]
        }};
    }

    /// Instantiated through the symbol, logging to `log` through the FMI 3.0 callback.
    fn instantiate(log: &Log, resources: Option<&CStr>) -> fmi3Instance {
        let token = CString::new(fmi_layer::guid::<Lag>()).unwrap();
        let env = log as *const Log as *mut c_void;
        // The test logger has the header's callback type (no instance name, status and category).
        let cb: fmi_sys::fmi3::fmi3LogMessageCallback = Some(fmi_layer_testing::log_message);
        let resources = resources.map_or(null(), CStr::as_ptr);
        unsafe {
            fmi3InstantiateCoSimulation(
                c"x".as_ptr(),
                token.as_ptr(),
                resources,
                false,
                true,
                false,
                false,
                null(),
                0,
                env,
                cb,
                None,
            )
        }
    }

    #[test]
    fn exported_fmi3_entry_points_run_a_simulation() {
        unsafe {
            assert_eq!(CStr::from_ptr(fmi3GetVersion()).to_str().unwrap(), "3.0");
            let log = Box::new(Log::default());
            let c = instantiate(&log, None);
            assert!(!c.is_null(), "{}", log.dump());
            // Messages arrive through the FMI 3.0 signature: status and category, no instance name.
            let msgs = log.take();
            assert!(
                msgs.iter().any(|(s, cat, m)| *s == WARNING
                    && cat == "logStatusWarning"
                    && m.starts_with("fmi3InstantiateCoSimulation: resources unavailable")),
                "{msgs:?}"
            );
            assert_eq!(fmi3EnterInitializationMode(c, false, 0.0, 0.0, true, 10.0), OK);
            assert_eq!(fmi3ExitInitializationMode(c), OK);
            assert_eq!(fmi3SetFloat64(c, &VR_U, 1, &1.0, 1), OK);
            let (mut events, mut terminate, mut early, mut last) = (true, true, true, f64::NAN);
            let mut t = 0.0;
            for _ in 0..10 {
                assert_eq!(fmi3DoStep(c, t, 0.1, true, &mut events, &mut terminate, &mut early, &mut last), OK);
                assert!(!events && !terminate && !early, "{}", log.dump());
                t += 0.1;
                assert!((last - t).abs() < 1e-12, "lastSuccessfulTime {last}, expected {t}");
            }
            let mut y = 0.0;
            assert_eq!(fmi3GetFloat64(c, &VR_Y, 1, &mut y, 1), OK);
            assert!((y - (1.0 - (-1.0f64).exp())).abs() < 1e-12, "{y}");
            let (mut steps, mut method) = (0, 0);
            assert_eq!(fmi3GetInt32(c, &VR_STEPS, 1, &mut steps, 1), OK);
            assert_eq!(fmi3GetInt64(c, &VR_METHOD, 1, &mut method, 1), OK);
            assert_eq!((steps, method), (10, 2));
            // A refused step: fmi3Error, and the reason through the logger as an error.
            assert_eq!(fmi3DoStep(c, 5.0, 0.1, true, &mut events, &mut terminate, &mut early, &mut last), ERROR);
            let msgs = log.take();
            assert!(
                msgs.iter().any(|(s, cat, m)| *s == ERROR && cat == "logStatusError" && m.starts_with("fmi3DoStep: ")),
                "{msgs:?}"
            );
            assert_eq!(
                fmi3DoStep(null_mut(), 0.0, 0.1, true, &mut events, &mut terminate, &mut early, &mut last),
                ERROR
            );
            assert_eq!(fmi3Terminate(c), OK);
            fmi3FreeInstance(c);
            fmi3FreeInstance(null_mut());
            // Lag is Co-Simulation only: Model Exchange is refused with the reason.
            let token = CString::new(fmi_layer::guid::<Lag>()).unwrap();
            let env = &*log as *const Log as *mut c_void;
            let me = fmi3InstantiateModelExchange(
                c"x".as_ptr(),
                token.as_ptr(),
                null(),
                false,
                false,
                env,
                Some(fmi_layer_testing::log_message),
            );
            assert!(me.is_null());
            assert!(
                log.contains("fmi3InstantiateModelExchange: this FMU implements Co-Simulation only"),
                "{}",
                log.dump()
            );
        }
    }

    /// Each exported get/set of a type the model lacks answers as itself: fmi3Error naming its
    /// own function and the variable's real type (a macro row wired to another function's state
    /// rule or type name would show here).
    #[test]
    fn exported_functions_of_absent_types_name_themselves() {
        let log = Box::new(Log::default());
        let c = instantiate(&log, Some(c"/tmp/"));
        assert!(!c.is_null());
        log.take();
        let values: [(&str, Values); 16] = by_name!(Values; fmi3GetInt8, fmi3SetInt8, fmi3GetUInt8, fmi3SetUInt8,
            fmi3GetInt16, fmi3SetInt16, fmi3GetUInt16, fmi3SetUInt16, fmi3GetUInt32, fmi3SetUInt32, fmi3GetUInt64,
            fmi3SetUInt64, fmi3GetString, fmi3SetString, fmi3SetFloat32, fmi3GetFloat32);
        let binaries: [(&str, Binaries); 2] = by_name!(Binaries; fmi3GetBinary, fmi3SetBinary);
        let clocks: [(&str, Clocks); 2] = by_name!(Clocks; fmi3GetClock, fmi3SetClock);
        let mut buf = [0u64; 4];
        let mut sizes = [0usize; 1];
        let out = buf.as_mut_ptr() as *mut c_void;
        let calls = values
            .iter()
            .map(|(name, f)| (*name, unsafe { f(c, &VR_Y, 1, out, 1) }))
            .chain(binaries.iter().map(|(name, f)| (*name, unsafe { f(c, &VR_Y, 1, sizes.as_mut_ptr(), out, 1) })))
            .chain(clocks.iter().map(|(name, f)| (*name, unsafe { f(c, &VR_Y, 1, out) })));
        // One at a time: each call's messages are checked before the next call.
        for (name, status) in calls {
            assert_eq!(status, ERROR, "{name}");
            let ty = name.trim_start_matches("fmi3Get").trim_start_matches("fmi3Set");
            let expected = format!("{name}: vr {VR_Y} ('y') has type Float64, not {ty}");
            let msgs = log.take();
            assert!(msgs.iter().any(|(s, _, m)| *s == ERROR && m.starts_with(&expected)), "{name}: {msgs:?}");
        }
        // No value references: nothing to refuse, the call succeeds.
        let (_, get_float32) = values[15];
        assert_eq!(unsafe { get_float32(c, null(), 0, null_mut(), 0) }, OK);
        unsafe { fmi3FreeInstance(c) };
    }
}
