//! Random FMI 2.0 call sequences on both models, with a logger that calls back into the instance.
#![no_main]

use wingrock_fmus_testing::fuzz as fuzz_harness;

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    fuzz_harness::call_sequence(data);
});
