//! `documentation/licenses/` of an archive: the FMU's own licence texts (`LICENSE-MIT`,
//! `LICENSE-APACHE` of the root) and those of every third-party crate compiled into its binaries,
//! per platform (the dependency graph is filtered by target). The crates and their texts come from
//! cargo-about (`cargo about generate --format json --locked`, with the allow-list `about.toml`:
//! it fails on a crate none of whose licences is accepted, or whose licence it cannot resolve).
//! `--locked`, not `--frozen`: `cargo metadata` needs every package `Cargo.lock` names, also those
//! no build compiles, and a new `CARGO_HOME` has only what the build downloaded.

use std::{
    collections::{BTreeMap, BTreeSet},
    path::Path,
    process::Command,
    sync::Mutex,
};

use serde_json::Value;

use crate::package::Entry;

/// Folder of the licence files inside an archive.
pub const FOLDER: &str = "documentation/licenses";
/// The list of third-party crates inside [`FOLDER`].
pub const LIST: &str = "THIRD-PARTY.txt";

/// One third-party crate and the licences it is used under (SPDX id, text).
#[derive(Clone, Default)]
struct Krate {
    expression: String,
    used_under: BTreeSet<(String, String)>,
    platforms: Vec<String>,
}

/// A crate of the registry: (name, version).
type Key = (String, String);

/// cargo-about's crates → licence expression and the (id, text) pairs they are used under, for the
/// cargo package at `manifest` built for `targets`.
fn gather(cargo: &str, root: &Path, manifest: &Path, targets: &[String]) -> Result<BTreeMap<Key, Krate>, String> {
    let mut cmd = Command::new(cargo);
    cmd.current_dir(root).args(["about", "generate", "--format", "json", "--locked", "--fail", "-c"]);
    cmd.arg(root.join("about.toml")).arg("-m").arg(manifest);
    for t in targets {
        cmd.args(["--target", t]);
    }
    let out = cmd.output().map_err(|e| format!("cannot run {cmd:?}: {e} (run scripts/setup.sh)"))?;
    if !out.status.success() {
        return Err(format!(
            "{cmd:?} failed ({}): {} (cargo-about is installed by scripts/setup.sh)",
            out.status,
            String::from_utf8_lossy(&out.stderr).trim()
        ));
    }
    let json: Value = serde_json::from_slice(&out.stdout).map_err(|e| format!("cargo about output: {e}"))?;
    let str_of = |v: &Value, key: &str| v[key].as_str().unwrap_or_default().to_string();
    let mut crates = BTreeMap::new();
    for k in json["crates"].as_array().into_iter().flatten() {
        let p = &k["package"];
        if p["source"].is_null() {
            continue; // a crate of this workspace: the FMU's own licence
        }
        let krate: &mut Krate = crates.entry((str_of(p, "name"), str_of(p, "version"))).or_default();
        krate.expression = str_of(p, "license");
    }
    for license in json["licenses"].as_array().into_iter().flatten() {
        let (id, text) = (str_of(license, "id"), str_of(license, "text"));
        for used in license["used_by"].as_array().into_iter().flatten() {
            let p = &used["crate"];
            if let Some(krate) = crates.get_mut(&(str_of(p, "name"), str_of(p, "version"))) {
                krate.used_under.insert((id.clone(), text.clone()));
            }
        }
    }
    if let Some(((name, version), _)) = crates.iter().find(|(_, k)| k.used_under.is_empty()) {
        return Err(format!("cargo about gave no licence text for {name} {version}"));
    }
    Ok(crates)
}

/// The registry crates that the package at `manifest` depends on for `target` through normal
/// dependencies, proc-macros included (what cargo-about lists with build and dev dependencies
/// ignored, `about.toml`), from `cargo tree`, which resolves features as a build of the package
/// alone does.
fn linked_crates(cargo: &str, root: &Path, manifest: &Path, target: &str) -> Result<BTreeSet<Key>, String> {
    let mut cmd = Command::new(cargo);
    cmd.current_dir(root).args(["tree", "--locked", "-q", "-e", "normal", "--prefix", "none", "-f", "{p}"]);
    cmd.arg("--target").arg(target).arg("--manifest-path").arg(manifest);
    let out = cmd.output().map_err(|e| format!("cannot run {cmd:?}: {e}"))?;
    if !out.status.success() {
        return Err(format!("{cmd:?} failed ({}): {}", out.status, String::from_utf8_lossy(&out.stderr).trim()));
    }
    let mut linked = BTreeSet::new();
    for line in String::from_utf8_lossy(&out.stdout).lines() {
        // `name vX.Y.Z`, then ` (/path)` for a crate of this workspace, ` (proc-macro)`, ` (*)`.
        let mut words = line.split_whitespace();
        let (Some(name), Some(version)) = (words.next(), words.next()) else { continue };
        if words.any(|w| w.starts_with("(/")) {
            continue;
        }
        linked.insert((name.to_string(), version.trim_start_matches('v').to_string()));
    }
    Ok(linked)
}

/// The version line of the cargo-about in use (`cargo-about 0.9.3`).
fn about_version(cargo: &str) -> Result<String, String> {
    let out = Command::new(cargo).args(["about", "--version"]).output().map_err(|e| e.to_string())?;
    if !out.status.success() {
        return Err("cargo-about is missing: run scripts/setup.sh".into());
    }
    Ok(String::from_utf8_lossy(&out.stdout).trim().to_string())
}

/// The archive entries of [`FOLDER`] for the package at `manifest`, for each platform folder with
/// the Rust targets of its binary.
pub fn entries(
    cargo: &str,
    root: &Path,
    manifest: &Path,
    platforms: &[(&str, Vec<String>)],
) -> Result<Vec<Entry>, String> {
    // One cargo-about run costs about 20 s of CPU whatever its targets, and a crate's licence does
    // not depend on who links it: the texts are kept for the process, and cargo-about runs only
    // when a platform links a crate that no earlier run listed.
    static KNOWN: Mutex<BTreeMap<Key, Krate>> = Mutex::new(BTreeMap::new());
    let mut known = KNOWN.lock().map_err(|_| "licence cache poisoned".to_string())?;
    let mut linked_by = Vec::new();
    for (folder, targets) in platforms {
        let mut linked = BTreeSet::new();
        for target in targets {
            linked.extend(linked_crates(cargo, root, manifest, target)?);
        }
        linked_by.push((folder, linked));
    }
    if linked_by.iter().any(|(_, linked)| linked.iter().any(|key| !known.contains_key(key))) {
        let every_target: BTreeSet<&String> = platforms.iter().flat_map(|(_, targets)| targets).collect();
        let every_target: Vec<String> = every_target.into_iter().cloned().collect();
        known.extend(gather(cargo, root, manifest, &every_target)?);
    }
    let mut crates: BTreeMap<Key, Krate> = BTreeMap::new();
    for (folder, linked) in linked_by {
        for key in linked {
            let Some(k) = known.get(&key) else {
                return Err(format!("cargo about lists no licence for {} {}, linked on {folder}", key.0, key.1));
            };
            let krate = crates.entry(key).or_insert_with(|| Krate { platforms: Vec::new(), ..k.clone() });
            krate.platforms.push(folder.to_string());
        }
    }
    // One file per distinct text, numbered per licence id in text order.
    let texts: BTreeSet<&(String, String)> = crates.values().flat_map(|k| &k.used_under).collect();
    let mut files = BTreeMap::new();
    let mut per_id: BTreeMap<&str, usize> = BTreeMap::new();
    for pair in &texts {
        let n = per_id.entry(pair.0.as_str()).or_default();
        *n += 1;
        files.insert(*pair, format!("third-party/{}-{n}.txt", pair.0));
    }
    let mut list = format!(
        "Third-party crates compiled into this FMU's binaries, the licence each is used under (the\n\
         first of the allow-list that its licence expression permits) and the file of its text.\n\
         The FMU itself: MIT OR Apache-2.0, texts LICENSE-MIT and LICENSE-APACHE.\n\
         Generated by {} from Cargo.lock.\n\n",
        about_version(cargo)?
    );
    let all: Vec<&str> = platforms.iter().map(|p| p.0).collect();
    for ((name, version), k) in &crates {
        let used: Vec<String> = k.used_under.iter().map(|pair| format!("{} ({})", pair.0, files[pair])).collect();
        let on = if k.platforms == all { String::new() } else { format!(" [{}]", k.platforms.join(", ")) };
        list.push_str(&format!("{name} {version}: {}; used under {}{on}\n", k.expression, used.join(", ")));
    }
    let mut entries = Vec::new();
    for file in ["LICENSE-MIT", "LICENSE-APACHE"] {
        let path = root.join(file);
        let text = std::fs::read(&path).map_err(|e| format!("{}: {e}", path.display()))?;
        entries.push(Entry::new(format!("{FOLDER}/{file}"), text));
    }
    entries.push(Entry::new(format!("{FOLDER}/{LIST}"), list));
    entries.extend(files.iter().map(|((_, text), file)| Entry::new(format!("{FOLDER}/{file}"), text.as_str())));
    Ok(entries)
}
