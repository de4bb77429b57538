//! The two FMUs' models: each a small struct over the core types, with one variable table that
//! is the single source of truth for value references, get/set and `modelDescription.xml`.

pub mod controller;
pub mod plant;
mod units;

pub use controller::ControllerFmu;
pub use plant::PlantFmu;

use fmi2_export::DefaultExperiment;

/// SPEC §5: 0–20 s at a 1 ms communication step.
pub const DEFAULT_EXPERIMENT: DefaultExperiment =
    DefaultExperiment { start_time: 0.0, stop_time: 20.0, step_size: 1e-3, tolerance: None };

/// `generationDateAndTime` of the model descriptions: the date of the variable tables' current
/// revision (fixed, so regeneration is byte-for-byte reproducible).
pub const GENERATION_DATE: &str = "2026-12-14T00:00:00Z";

/// `generationTool` of both model descriptions.
pub const GENERATION_TOOL: &str = concat!("wingrock-fmu fmi2-export ", env!("CARGO_PKG_VERSION"));
