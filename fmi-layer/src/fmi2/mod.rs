//! FMI 2.0 over the core: its C functions ([`abi`], emitted by [`crate::export_fmi2!`]) and its
//! model description ([`xml`]). It imports nothing of [`crate::fmi3`].

pub mod abi;
mod export;
pub mod xml;

crate::__fmi_functions!([crate::__fmi_signatures] fmi2);
