//! The exported C symbols exist with the standard signatures and drive a short simulation.
mod common;
use common::*;
use fmi2_export::fmi_sys::fmi2::*;
use std::ffi::{CStr, CString};

fmi2_export::export_fmi2!(common::Lag);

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
        assert_eq!(
            CStr::from_ptr(fmi2GetTypesPlatform()).to_str().unwrap(),
            "default"
        );
        let log = Box::new(Log::default());
        let cb = callbacks(&log);
        let name = CString::new("x").unwrap();
        let guid = CString::new(<Lag as fmi2_export::Model>::GUID).unwrap();
        let c = fmi2Instantiate(
            name.as_ptr(),
            fmi2Type_fmi2CoSimulation,
            guid.as_ptr(),
            std::ptr::null(),
            &cb,
            0,
            1,
        );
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
