//! Replays the committed fuzz corpus (`fuzz/corpus/<target>/`: seeds and every input that found a
//! bug) through the harnesses of the cargo-fuzz targets, as ordinary tests.
//!
//! Fuzzing itself (nightly): `cargo +nightly fuzz run state_blob -- -max_total_time=900` from
//! the repository root (and `call_sequence`); see `fuzz/README.md`.

use crate::fuzz_harness;

use std::path::PathBuf;

fn corpus(target: &str) -> Vec<(PathBuf, Vec<u8>)> {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../fuzz/corpus").join(target);
    let mut files: Vec<_> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .map(|e| e.unwrap().path())
        .collect();
    files.sort();
    files.into_iter().map(|p| (p.clone(), std::fs::read(&p).unwrap())).collect()
}

/// Run every corpus input of `target` through `harness` (which panics on a finding) and hand its
/// answer with the input's file name to `check`.
fn replay<T>(target: &str, harness: fn(&[u8]) -> T, at_least: usize, check: impl Fn(&str, T)) {
    let inputs = corpus(target);
    assert!(inputs.len() >= at_least, "{target}: {} inputs, expected at least {at_least}", inputs.len());
    for (path, data) in inputs {
        eprintln!("{}", path.display());
        let name = path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
        check(&name, harness(&data));
    }
}

/// A seed is a state the FMU wrote, so it is restored; a forged state is refused; any other
/// input (one a fuzzer found) only has to be answered without a crash.
#[test]
fn state_blob_corpus() {
    replay("state_blob", fuzz_harness::state_blob, 8, |name, accepted| {
        if name.starts_with("seed-") {
            assert!(accepted, "{name} was refused");
        } else if name.starts_with("forged-") {
            assert!(!accepted, "{name} was accepted");
        }
    });
}

#[test]
fn call_sequence_corpus() {
    replay("call_sequence", fuzz_harness::call_sequence, 8, |_, ()| {});
}

#[test]
fn two_threads_corpus() {
    replay("two_threads", fuzz_harness::two_threads, 8, |_, ()| {});
}

/// Issue 9, defect 4: a serialized state with a valid checksum but impossible contents (NaN or
/// runaway states, NaN bounds, sigma_min > sigma_max, sets that disagree with the vectors) is
/// refused by fmi2DeSerializeFMUstate.
#[test]
fn forged_states_are_refused() {
    for (name, data) in fuzz_harness::forged_blobs() {
        assert!(!fuzz_harness::state_blob(&data), "{name} was accepted");
    }
}

/// The committed corpus contains the generated inputs (rewritten by [`crate::common::REGENERATE`]
/// after a change of the harness, of the state layout or of the parameters, which are part of the
/// FMU state).
#[test]
fn corpus_holds_the_generated_inputs() {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../fuzz/corpus");
    let blobs = fuzz_harness::blob_seeds().into_iter().enumerate().map(|(k, d)| (format!("seed-state-{k}"), d));
    let forged = fuzz_harness::forged_blobs().into_iter().map(|(n, d)| (n.to_string(), d));
    let calls = fuzz_harness::call_inputs().into_iter().map(|(n, d)| (n.to_string(), d));
    let sets = [("state_blob", blobs.chain(forged).collect::<Vec<_>>()), ("call_sequence", calls.collect())];
    let write = std::env::var_os("WINGROCK_BLESS").is_some();
    for (target, inputs) in sets {
        for (name, data) in inputs {
            let path = dir.join(target).join(&name);
            if write {
                std::fs::write(&path, &data).unwrap();
            }
            let hint = format!("regenerate with `{}`", crate::common::REGENERATE);
            let committed = std::fs::read(&path).unwrap_or_else(|e| panic!("{}: {e}; {hint}", path.display()));
            assert!(committed == data, "{} differs from the generated input: {hint}", path.display());
        }
    }
}

#[test]
fn state_blob_seeds_are_accepted() {
    for seed in fuzz_harness::blob_seeds() {
        assert!(fuzz_harness::state_blob(&seed), "seed of model {} refused", seed[0]);
    }
}
