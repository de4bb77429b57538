//! Test support for the wing-rock FMUs, shared across crates: the fuzz harnesses over the three
//! models ([`fuzz`]; the cargo-fuzz targets in `fuzz/` and the corpus replay of
//! `fmus/models/tests/c_abi/fuzz_corpus.rs`), and a start time with the disturbance phase of
//! another ([`start`]; the numerics' and the plant FMU's start-time tests).

pub mod fuzz;
pub mod start;
