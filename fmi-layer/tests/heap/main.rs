//! What the layer leaves on the heap: FMU states and the instance registry, measured with a
//! counting allocator; the tests take `fmi_layer_testing::serial()` (the registry is process-wide).

#[path = "../common/mod.rs"]
mod common;

mod leaks;
mod registry_heap;

#[global_allocator]
static GLOBAL: fmi_layer_testing::Counting = fmi_layer_testing::Counting;
