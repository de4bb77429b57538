//! Both models through the generic layer's safe `Instance` API: one test binary, a module per
//! subject.

#[path = "../common/mod.rs"]
mod common;

mod bounds;
mod closed_loop_through_layer;
mod dependencies;
mod hardening;
mod input_derivatives;
mod jacobian;
mod lifecycle;
mod model_description;
mod random_parameters;
mod start_time;
mod tunables;
mod value_references;

/// Counts per thread, so `closed_loop_through_layer` sees only its own allocations.
#[global_allocator]
static GLOBAL: fmi_layer_testing::Counting = fmi_layer_testing::Counting;
