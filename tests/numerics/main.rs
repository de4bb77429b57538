//! The numerics crate: the plant, the controllers, the closed loop and the sweep; one test
//! binary, a module per subject.

mod actuator;
mod closed_loop;
mod controller;
mod plant;
mod sweep;
