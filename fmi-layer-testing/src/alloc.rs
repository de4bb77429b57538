//! A counting global allocator. Counts are per thread, so tests running in parallel in one
//! binary do not see each other's allocations.

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

thread_local! {
    static ALLOCATIONS: Cell<usize> = const { Cell::new(0) };
    static LIVE: Cell<isize> = const { Cell::new(0) };
}

/// The system allocator, counting; install with
/// `#[global_allocator] static GLOBAL: fmi_layer_testing::Counting = fmi_layer_testing::Counting;`.
pub struct Counting;

fn count(allocations: usize, bytes: isize) {
    // `try_with`: no count (rather than a panic) while the thread's locals are torn down.
    let _ = ALLOCATIONS.try_with(|c| c.set(c.get() + allocations));
    let _ = LIVE.try_with(|c| c.set(c.get() + bytes));
}

// SAFETY: forwards to `System`; the counting touches const-initialised thread-locals only.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        count(1, layout.size() as isize);
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        count(0, -(layout.size() as isize));
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        count(1, new_size as isize - layout.size() as isize);
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

/// Allocations (reallocations included) made by this thread so far.
pub fn allocations() -> usize {
    ALLOCATIONS.with(Cell::get)
}

/// Bytes allocated minus bytes freed by this thread so far.
pub fn live_bytes() -> isize {
    LIVE.with(Cell::get)
}
