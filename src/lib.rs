//! Wing-rock roll dynamics and moving-fuzzy sliding-mode control, in plain Rust (no FMI).
//!
//! - [`plant`]: the Nayfeh–Elzebda roll model, its aerodynamic table and a Dormand–Prince integrator.
//! - [`actuator`]: the roll-control actuator between controller and plant (lag, rate and position limits).
//! - [`fuzzy`]: the Gaussian grid fuzzy approximator with exact gradients.
//! - [`controller`]: MF-SMC and the baselines (adaptive fuzzy SMC, classical SMC).
//! - [`sim`]: the sampled-data closed loop the FMUs reproduce (with or without the actuator), and the
//!   open-loop run.
//! - [`metrics`]: settling time, RMS, peak and chattering figures of docs/model.md §4.
//! - [`sweep`]: parameter and co-simulation-setting sweeps; [`number`]: how numbers print.

// Index loops read closest to the equations in this numeric code.
#![allow(clippy::needless_range_loop)]

pub mod actuator;
pub mod cases;
pub mod controller;
pub mod fuzzy;
pub mod integrate;
pub mod metrics;
pub mod number;
pub mod params;
pub mod plant;
pub mod sim;
pub mod sweep;

pub use actuator::{Actuator, ActuatorParams};
pub use controller::{Algorithm, Controller, ControllerError, ControllerOutput, ControllerParams, Reference};
pub use params::ParamError;
pub use plant::{Aero, Input, Plant, PlantError, PlantFailure, PlantParams, Unresolvable};
