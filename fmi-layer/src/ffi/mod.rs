//! The C types of both FMI versions' headers, at the bottom of the crate (they import nothing of
//! it), and the one [`Status`] enum both versions' statuses are numbered by.

mod fmi2;
mod fmi3;

pub use fmi2::*;
pub use fmi3::*;

/// The return status of both versions: `status as u32` is the C value of `fmi2Status` and, but
/// for Pending (FMI 2.0 only), of `fmi3Status`.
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
