//! Serialized FMU states of both models: mutated payloads, sealed with a valid checksum.
#![no_main]

#[path = "../../fmus/models/tests/fuzz_harness/mod.rs"]
mod fuzz_harness;

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    let _ = fuzz_harness::state_blob(data);
});
