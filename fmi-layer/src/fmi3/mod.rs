//! FMI 3.0 over the core, a peer of [`crate::fmi2`] (it imports nothing of it): the table seen
//! as FMI 3.0 variables ([`view`]; arrays from [`crate::Element`]s), value access by FMI 3.0
//! value reference ([`values`]), its C functions ([`abi`], emitted by [`crate::export_fmi3!`])
//! and its model description ([`xml`]).

pub mod abi;
mod export;
pub mod instance;
pub mod values;
pub mod view;
pub mod xml;

crate::__fmi_functions!([crate::__fmi_signatures] fmi3);
