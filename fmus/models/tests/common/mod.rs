//! Helpers shared by the model tests: instances driven through the layer's safe `Instance` API.
#![allow(dead_code)] // each test crate uses its own subset

use std::ffi::CString;

use fmi_layer::{status_of, Instance, Model, Status};

pub use fmi_layer_testing::vr;

/// The one command that regenerates the committed outputs (model descriptions, docs
/// tables, fuzz corpus), named by every drift test's message.
pub const REGENERATE: &str = "WINGROCK_BLESS=1 cargo test --release -p wingrock -p wingrock-fmus";

/// An instance with the Real start values `reals`, initialized at t = 0.
pub fn initialized<M: Model>(reals: &[(&str, f64)]) -> Instance<M> {
    initialized_at(0.0, reals)
}

/// An instance with the Real start values `reals`, initialized at t = `t0`.
pub fn initialized_at<M: Model>(t0: f64, reals: &[(&str, f64)]) -> Instance<M> {
    let mut i = Instance::<M>::new(CString::new(M::MODEL_IDENTIFIER).unwrap(), None, std::ptr::null_mut(), false, None);
    assert_eq!(status_of(&i.setup_experiment(None, t0, None)), Status::Ok);
    for (name, v) in reals {
        assert_eq!(status_of(&i.set_real(&[vr::<M>(name)], &[*v])), Status::Ok, "{name}");
    }
    assert_eq!(status_of(&i.enter_initialization_mode()), Status::Ok);
    assert_eq!(status_of(&i.exit_initialization_mode()), Status::Ok);
    i
}
