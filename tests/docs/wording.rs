//! The repository's texts say the same things the same way: every regeneration hint names the
//! one command ([`REGENERATE`]), and an FMU is a co-simulation unit, not a "slave" (FMI 3.0
//! dropped the word; identifiers of other tools such as FMPy's `FMU2Slave` stay as spelled).

use std::path::{Path, PathBuf};

use crate::{text_files, REGENERATE, ROOT};

/// `path:line` of each line of `files` for which `bad` is true.
fn lines_where(files: &[(PathBuf, String)], bad: impl Fn(&Path, &str) -> bool) -> Vec<String> {
    let mut out = Vec::new();
    for (path, text) in files {
        for (n, line) in text.lines().enumerate() {
            if bad(path, line) {
                out.push(format!("{}:{}: {}", path.display(), n + 1, line.trim()));
            }
        }
    }
    out
}

/// Whether `line` sets the bless variable with anything but [`REGENERATE`] after it.
fn other_regeneration_command(line: &str) -> bool {
    line.match_indices(concat!("WINGROCK_BLESS", "=")).any(|(i, _)| !line[i..].starts_with(REGENERATE))
}

/// Whether `line` has the lowercase word "slave" or "slaves" (identifiers such as `FMU2Slave`,
/// `Slave` or `slave_vrs` are not words of the prose).
fn says_slave(line: &str) -> bool {
    let word = |c: char| c.is_alphanumeric() || c == '_';
    line.match_indices("slave").any(|(i, m)| {
        let rest = &line[i + m.len()..];
        let rest = rest.strip_prefix('s').unwrap_or(rest);
        !line[..i].ends_with(word) && !rest.starts_with(word)
    })
}

fn files() -> Vec<(PathBuf, String)> {
    let mut files = Vec::new();
    text_files(Path::new(ROOT), &mut files);
    assert!(files.iter().any(|(p, _)| p.ends_with("ARCHITECTURE.md")), "is the scan reading the tree?");
    files
}

#[test]
fn every_regeneration_hint_names_the_one_command() {
    let hits = lines_where(&files(), |_, line| other_regeneration_command(line));
    assert!(hits.is_empty(), "regenerate with `{REGENERATE}`, the one command:\n{}", hits.join("\n"));
}

/// Python is left out: its locals are named after the `wingrock_fmu.Slave` class.
#[test]
fn no_text_calls_an_fmu_a_slave() {
    let hits = lines_where(&files(), |path, line| {
        path.extension().is_none_or(|e| e != "py") && !path.ends_with(file!()) && says_slave(line)
    });
    assert!(hits.is_empty(), "say co-simulation unit or FMU:\n{}", hits.join("\n"));
}

#[test]
fn wording_checks() {
    assert!(other_regeneration_command(concat!("`WINGROCK_BLESS", "=1 cargo test --test docs`")));
    assert!(!other_regeneration_command(&format!("run `{REGENERATE}` after a change")));
    assert!(!other_regeneration_command("WINGROCK_BLESS_HEADER=1 cargo test -p fmu-build"));
    assert!(says_slave("a co-simulation slave") && says_slave("Co-Simulation slaves."));
    assert!(!says_slave("FMPy's `FMU2Slave`, `Slave.load`, slave_vrs, enslaved"));
}
