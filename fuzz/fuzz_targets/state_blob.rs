//! Serialized FMU states of both models: mutated payloads, sealed with a valid checksum.
#![no_main]

use wingrock_fmus_testing::fuzz as fuzz_harness;

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    let _ = fuzz_harness::state_blob(data);
});
