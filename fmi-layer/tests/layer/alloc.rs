//! The per-step path (SetReal/Integer/Boolean, DoStep, GetReal/Integer/Boolean) does not allocate.
use crate::common;

use common::*;
use fmi_layer::abi;
use fmi_layer_testing::allocations; // this thread's, counted by the binary's allocator

#[test]
fn step_get_set_do_not_allocate() {
    let f = Fmu::initialized();
    // warm up: the toy model fills its bounded history during the first steps
    for k in 0..5 {
        assert_eq!(f.step(k as f64 * 0.01, 0.01), OK);
    }
    let before = allocations();
    let vrs = [VR_Y, VR_Z, VR_T, VR_RATE];
    let mut out = [0.0; 4];
    let mut ints = [0; 1];
    let mut bools = [0; 1];
    for k in 5..500 {
        let t = f.instance().time();
        assert_eq!(f.set_reals(&[VR_U, VR_K], &[(k as f64).sin(), 2.0]), OK);
        assert_eq!(unsafe { abi::get_real::<Lag>(f.c, vrs.as_ptr(), 4, out.as_mut_ptr()) }, OK); // stale refresh
        assert_eq!(f.step(t, 0.01), OK);
        assert_eq!(unsafe { abi::get_real::<Lag>(f.c, vrs.as_ptr(), 4, out.as_mut_ptr()) }, OK);
        assert_eq!(unsafe { abi::get_integer::<Lag>(f.c, &VR_STEPS, 1, ints.as_mut_ptr()) }, OK);
        assert_eq!(unsafe { abi::get_boolean::<Lag>(f.c, &VR_ENABLED, 1, bools.as_mut_ptr()) }, OK);
    }
    assert_eq!(allocations() - before, 0, "allocations on the per-step path");
    // sanity: the counter does count (an error message is formatted for the logger)
    assert_eq!(f.step(-1.0, 0.01), ERROR);
    assert!(allocations() > before);
}
