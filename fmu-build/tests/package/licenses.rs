//! Each archive's `documentation/licenses/` covers every third-party crate linked into each of
//! its binaries: the crates come from `cargo tree` here (normal dependencies of the cdylib for
//! the platform's targets, proc-macros excluded), independently of cargo-about, which fmu-build
//! runs. Each crate's licence expression must be satisfied by the allow-list `about.toml`, and the
//! archive must list it and carry the text of each licence it is used under.

use crate::common;

use std::collections::BTreeSet;
use std::process::Command;

/// The cargo package of each FMU's cdylib.
const PACKAGES: [(&str, &str); 3] = [
    ("WingRockPlant", "wingrock-plant-fmu"),
    ("WingRockController", "wingrock-controller-fmu"),
    ("WingRockActuator", "wingrock-actuator-fmu"),
];

/// The Rust targets of each platform folder's binary.
const PLATFORM_TARGETS: [(&str, &[&str]); 3] = [
    ("linux64", &["x86_64-unknown-linux-gnu"]),
    ("win64", &["x86_64-pc-windows-gnu"]),
    ("darwin64", &["x86_64-apple-darwin", "aarch64-apple-darwin"]),
];

/// `accepted = [...]` of `about.toml`.
fn allow_list() -> BTreeSet<String> {
    let text = std::fs::read_to_string(common::workspace_root().join("about.toml")).unwrap();
    let line = text.lines().find(|l| l.trim_start().starts_with("accepted")).expect("about.toml has accepted = [...]");
    line.split('"').skip(1).step_by(2).map(String::from).collect()
}

/// Whether an SPDX licence expression (`OR`, `AND`, parentheses, `WITH` exceptions refused,
/// the legacy `/` as `OR`) is satisfied by using only licences of `accepted`.
fn satisfied(expression: &str, accepted: &BTreeSet<String>) -> bool {
    let spaced = expression.replace('(', " ( ").replace(')', " ) ").replace('/', " OR ");
    let tokens: Vec<&str> = spaced.split_whitespace().collect();
    // expr := term (OR term)*; term := factor (AND factor)*; factor := id | ( expr )
    fn expr(t: &[&str], i: &mut usize, ok: &BTreeSet<String>) -> Option<bool> {
        let mut v = term(t, i, ok)?;
        while t.get(*i) == Some(&"OR") {
            *i += 1;
            v |= term(t, i, ok)?;
        }
        Some(v)
    }
    fn term(t: &[&str], i: &mut usize, ok: &BTreeSet<String>) -> Option<bool> {
        let mut v = factor(t, i, ok)?;
        while t.get(*i) == Some(&"AND") {
            *i += 1;
            v &= factor(t, i, ok)?;
        }
        Some(v)
    }
    fn factor(t: &[&str], i: &mut usize, ok: &BTreeSet<String>) -> Option<bool> {
        let token = *t.get(*i)?;
        *i += 1;
        if token == "(" {
            let v = expr(t, i, ok)?;
            (t.get(*i) == Some(&")")).then(|| *i += 1)?;
            return Some(v);
        }
        if ["OR", "AND", ")", "WITH"].contains(&token) {
            return None;
        }
        Some(ok.contains(token))
    }
    let mut i = 0;
    expr(&tokens, &mut i, accepted).filter(|_| i == tokens.len()).unwrap_or(false)
}

#[test]
fn licence_expressions_are_evaluated() {
    let ok: BTreeSet<String> = ["MIT", "Apache-2.0"].map(String::from).into();
    assert!(satisfied("MIT OR Apache-2.0", &ok));
    assert!(satisfied("MIT/Apache-2.0", &ok));
    assert!(satisfied("Zlib OR Apache-2.0 OR MIT", &ok));
    assert!(!satisfied("GPL-3.0-only", &ok));
    assert!(!satisfied("(MIT OR Apache-2.0) AND Unicode-3.0", &ok));
    assert!(satisfied("(MIT OR Apache-2.0) AND (Unicode-3.0 OR MIT)", &ok));
    assert!(!satisfied("MIT AND", &ok));
    assert!(!satisfied("", &ok));
}

/// Third-party crates (name, version, licence expression) linked into `package` for `target`.
fn linked_crates(package: &str, target: &str) -> BTreeSet<(String, String, String)> {
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| env!("CARGO").into());
    let out = Command::new(cargo)
        .current_dir(common::workspace_root())
        .args(["tree", "--locked", "-q", "-p", package, "-e", "normal,no-proc-macro", "--target", target])
        .args(["--prefix", "none", "--format", "{p}|{l}"])
        .output()
        .unwrap();
    assert!(out.status.success(), "cargo tree: {}", String::from_utf8_lossy(&out.stderr));
    let mut crates = BTreeSet::new();
    for line in String::from_utf8(out.stdout).unwrap().lines() {
        let (id, licence) = line.split_once('|').unwrap();
        let mut words = id.split_whitespace();
        let (name, version) = (words.next().unwrap(), words.next().unwrap().trim_start_matches('v'));
        if words.next().is_some_and(|source| source.starts_with("(/")) {
            continue; // a crate of this workspace
        }
        crates.insert((name.to_string(), version.to_string(), licence.trim_end_matches(" (*)").trim().to_string()));
    }
    crates
}

#[test]
fn every_linked_crate_is_allowed_and_its_licence_text_is_in_the_archive() {
    let accepted = allow_list();
    for (id, package) in PACKAGES {
        let fmu = common::unpack(id, "licenses");
        let folder = fmu.dir.join("documentation/licenses");
        let list = std::fs::read_to_string(folder.join("THIRD-PARTY.txt")).expect("THIRD-PARTY.txt in the archive");
        for file in ["LICENSE-MIT", "LICENSE-APACHE"] {
            let root_text = std::fs::read(common::workspace_root().join(file)).unwrap();
            assert_eq!(std::fs::read(folder.join(file)).ok(), Some(root_text), "{id}: documentation/licenses/{file}");
        }
        let mut checked = 0;
        for (platform, targets) in PLATFORM_TARGETS {
            for target in targets {
                for (name, version, expression) in linked_crates(package, target) {
                    assert!(
                        satisfied(&expression, &accepted),
                        "{name} {version}: {expression:?} is not allowed by {accepted:?}"
                    );
                    // cargo-about writes the legacy `MIT/Apache-2.0` as `MIT OR Apache-2.0`.
                    let head = format!("{name} {version}: {}; used under ", expression.replace('/', " OR "));
                    let line = list.lines().find(|l| l.starts_with(&head)).unwrap_or_else(|| {
                        panic!("{id} ({platform}): no licence listed for {name} {version}:\n{list}")
                    });
                    if let Some((_, on)) = line.split_once(" [") {
                        assert!(on.contains(platform), "{id}: {name} listed without {platform}: {line}");
                    }
                    let used = &line[head.len()..];
                    let files: Vec<&str> = used.split('(').skip(1).filter_map(|s| s.split(')').next()).collect();
                    assert!(!files.is_empty(), "{id}: {line}");
                    for file in files {
                        let text = std::fs::read_to_string(folder.join(file)).unwrap_or_default();
                        assert!(text.trim().len() > 100, "{id}: {name}'s licence text {file} is missing or empty");
                    }
                    let ids: Vec<&str> = used.split(", ").filter_map(|u| u.split(" (").next()).collect();
                    assert!(ids.iter().all(|u| accepted.contains(*u)), "{id}: {name} used under {ids:?}");
                    checked += 1;
                }
            }
        }
        assert!(checked > 20, "{id}: only {checked} linked crates found");
        println!("{id}: {checked} (crate, target) pairs covered by documentation/licenses/");
    }
}
