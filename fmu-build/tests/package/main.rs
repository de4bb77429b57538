//! The packaged FMUs and the shipped files: binaries, code signatures, documentation, licences,
//! the C header; one test binary, a module per subject.

#[path = "../common/mod.rs"]
mod common;

mod binaries;
mod c_header;
mod codesign;
mod documentation;
mod licenses;
