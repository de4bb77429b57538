//! What the layer leaves on the heap: FMU states and the instance registry, measured with a
//! counting allocator; the tests take `fmi2_testing::serial()` (the registry is process-wide).

#[path = "../common/mod.rs"]
mod common;

mod leaks;
mod registry_heap;

#[global_allocator]
static GLOBAL: fmi2_testing::Counting = fmi2_testing::Counting;
