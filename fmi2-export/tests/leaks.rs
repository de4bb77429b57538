//! FMU states are freed: deserializing into an occupied slot reuses it (issue 9, defect 1), and
//! fmi2FreeInstance frees the states the master still holds (defect 2). Measured with a global
//! allocator that counts live bytes; one test in this binary, so no other thread allocates.
mod common;

use std::alloc::{GlobalAlloc, Layout, System};
use std::ptr::null_mut;
use std::sync::atomic::{AtomicIsize, Ordering};

use common::*;
use fmi2_export::ffi::fmi2FMUstate;

struct Counting;

static LIVE: AtomicIsize = AtomicIsize::new(0);

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        LIVE.fetch_add(layout.size() as isize, Ordering::SeqCst);
        System.alloc(layout)
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        LIVE.fetch_sub(layout.size() as isize, Ordering::SeqCst);
        System.dealloc(ptr, layout)
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

fn live() -> isize {
    LIVE.load(Ordering::SeqCst)
}

#[test]
fn fmu_states_do_not_leak() {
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
