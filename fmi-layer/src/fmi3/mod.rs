//! FMI 3.0 beside FMI 2.0, over the same [`crate::Model`], the same variable table and the same
//! [`crate::Instance`]: the table seen as FMI 3.0 variables ([`view`]; arrays from
//! [`crate::Element`]s).

pub mod abi;
mod export;
pub mod ffi;
pub mod values;
pub mod view;
pub mod xml;
