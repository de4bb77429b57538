//! The call sequences of `call_sequence` on two threads at once, each with its own instances,
//! and one instance both threads call concurrently (a second caller is refused).
#![no_main]

use wingrock_fmus_testing::fuzz as fuzz_harness;

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    fuzz_harness::two_threads(data);
});
