//! FMU states are freed: deserializing into an occupied slot reuses it (issue 9, defect 1), and
//! fmi2FreeInstance frees the states the master still holds (defect 2). Measured with a global
//! allocator that counts this thread's live bytes; the tests of this binary run one at a time
//! (the instance registry is shared).
use crate::common;

use std::ptr::null_mut;

use common::*;
use fmi_layer::ffi::fmi2FMUstate;
use fmi_layer_testing::live_bytes as live;

#[test]
fn fmu_states_do_not_leak() {
    let _serial = fmi_layer_testing::serial();
    // Warm up lazily allocated runtime data (thread-locals, stdout) outside the measurement.
    drop(Fmu::initialized());
    let before = live();
    {
        let f = Fmu::initialized();
        assert_eq!(f.step(0.0, 0.1), OK);
        let mut st: fmi2FMUstate = null_mut();
        assert_eq!(f.get_state(&mut st), OK);
        let bytes = f.serialize(st);
        let after_first = live();
        for _ in 0..100 {
            assert_eq!(f.deserialize(&bytes, &mut st), OK);
        }
        assert_eq!(live(), after_first, "fmi2DeSerializeFMUstate into an occupied slot leaked");
        // States outstanding at fmi2FreeInstance: a fresh one, one in use, a deserialized one.
        let (mut a, mut b): (fmi2FMUstate, fmi2FMUstate) = (null_mut(), null_mut());
        assert_eq!(f.get_state(&mut a), OK);
        assert_eq!(f.deserialize(&bytes, &mut b), OK);
        drop(bytes);
    } // Fmu::drop calls fmi2FreeInstance
    assert_eq!(live(), before, "fmi2FreeInstance left FMU states allocated");
}
