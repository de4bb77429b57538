//! The exported C symbols exist with the standard signatures and drive a short simulation.
use crate::common;
use common::*;
use fmi2_export::ffi::*;
use std::ffi::{CStr, CString};

fmi2_export::export_fmi2!(common::Lag, check_signatures: fmi_sys::fmi2);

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
        let guid = CString::new(fmi2_export::guid::<Lag>()).unwrap();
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
    type Ours = fmi2_export::ffi::fmi2EventInfo;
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
    type Ours = fmi2_export::ffi::fmi2CallbackFunctions;
    type Header = fmi_sys::fmi2::fmi2CallbackFunctions;
    assert_eq!((size_of::<Ours>(), align_of::<Ours>()), (size_of::<Header>(), align_of::<Header>()));
    assert_eq!(offset_of!(Ours, logger), offset_of!(Header, logger));
    assert_eq!(offset_of!(Ours, allocateMemory), offset_of!(Header, allocateMemory));
    assert_eq!(offset_of!(Ours, freeMemory), offset_of!(Header, freeMemory));
    assert_eq!(offset_of!(Ours, stepFinished), offset_of!(Header, stepFinished));
    assert_eq!(offset_of!(Ours, componentEnvironment), offset_of!(Header, componentEnvironment));
    use fmi2_export::ffi as o;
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
