//! Generic FMI 2.0 Co-Simulation slave layer.
//!
//! A model implements [`Model`] (plain data + a static [`Variable`] table); a thin cdylib
//! crate calls [`export_fmi2!`] once to emit every FMI 2.0 common and co-simulation C entry
//! point, and a build tool writes [`model_description`] into the FMU. The C-facing logic lives
//! in [`abi`] (pointer checks, panic catching) over the safe [`Instance`] (state machine,
//! value dispatch), generic over the model.

pub mod abi;
mod export;
pub mod instance;
pub mod logging;
pub mod model;
pub mod state;
pub mod uri;
pub mod variables;
pub mod xml;

pub use fmi_sys;

pub use instance::{Instance, MachineState};
pub use logging::{Category, LOG_CATEGORIES};
pub use model::{validate_table, DefaultExperiment, Model};
pub use state::Snapshot;
pub use variables::{
    Access, BaseType, Causality, EnumerationItem, EnumerationType, Initial, Unit, Variability, Variable,
};
pub use xml::{model_description, try_model_description};

/// FMI 2.0 return status (`fmi2Status`); `status as u32` is the C value.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[repr(u32)]
pub enum Status {
    Ok = 0,
    Warning = 1,
    Discard = 2,
    Error = 3,
    Fatal = 4,
    Pending = 5,
}
