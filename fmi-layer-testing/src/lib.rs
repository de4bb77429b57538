//! Test support shared by every test, bench and fuzz harness of the workspace:
//!
//! - [`Fmu`]: one instance of a model driven through its C ABI (`fmi_layer::abi::*::<M>`, the
//!   functions `export_fmi2!` forwards to), with a capturing logger; freed on drop;
//! - [`Log`]: the messages a logger received, and an optional one-shot [`Reentry`] into the
//!   instance from inside the logger;
//! - [`Counting`]: a global allocator counting this thread's allocations and live bytes;
//! - [`state_index`] and friends: a model's state vectors addressed by state name.
//!
//! A dev crate rather than a feature of `fmi-layer`: nothing of it can reach the shipped
//! libraries, and the FMI layer's sources stay free of test code.
//!
//! The driver hands the layer whatever pointers a test gives it (foreign FMU states, freed
//! instances): checking them is the layer's job, and what the tests are about.
#![allow(clippy::not_unsafe_ptr_arg_deref)]

mod alloc;
mod fmu;
mod fmu3;
mod log;
mod states;

pub use alloc::{allocations, live_bytes, Counting};
pub use fmu::{vr, Fmu};
pub use fmu3::{vr3, Fmu3};
pub use log::{callbacks, callbacks_with, log_message, FixedLogger, Log, Message, Reentry};
pub use states::{pick, state_index, state_vector, with_states};

use fmi_layer::ffi::*;

pub const OK: u32 = fmi2Status_fmi2OK;
pub const WARNING: u32 = fmi2Status_fmi2Warning;
pub const DISCARD: u32 = fmi2Status_fmi2Discard;
pub const ERROR: u32 = fmi2Status_fmi2Error;
pub const FATAL: u32 = fmi2Status_fmi2Fatal;
pub const CS: fmi2Type = fmi2Type_fmi2CoSimulation;
pub const ME: fmi2Type = fmi2Type_fmi2ModelExchange;

/// A lock for the tests of one binary that read process-wide figures (the instance registry):
/// they hold it for their whole run.
pub fn serial() -> std::sync::MutexGuard<'static, ()> {
    static LOCK: std::sync::Mutex<()> = std::sync::Mutex::new(());
    LOCK.lock().unwrap_or_else(std::sync::PoisonError::into_inner)
}
