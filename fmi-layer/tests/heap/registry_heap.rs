//! The registry of live instances holds no heap once its last instance is freed, so a master
//! may `dlclose` the library then without a leak (issue 16, defect 1). Measured with a global
//! allocator that counts this thread's live bytes; the tests of this binary run one at a time
//! (the instance registry is shared).
use crate::common;

use common::*;
use fmi_layer::registry;
use fmi_layer_testing::live_bytes;

#[test]
fn no_heap_is_left_once_the_last_instance_is_freed() {
    let _serial = fmi_layer_testing::serial();
    drop(Fmu::initialized()); // lazily created runtime data, and one instance in the registry
    let before = live_bytes();
    assert_eq!(registry::live_instances(), 0);
    let many: Vec<Fmu> = (0..100).map(|_| Fmu::new(false)).collect();
    assert_eq!(registry::live_instances(), 100);
    drop(many);
    assert_eq!(registry::live_instances(), 0);
    assert_eq!(live_bytes(), before, "bytes held without instances");
}
