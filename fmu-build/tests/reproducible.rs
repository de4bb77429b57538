//! The same tree gives the same archives bit for bit in another checkout folder with another
//! cargo home: fmu-build runs here (the checkout, its target folder, the caller's cargo home) and
//! in a copy of the checkout under a scratch folder, with its own target folder and an empty cargo
//! home that downloads every crate as a new machine does (online, nothing shared with the
//! caller's registry; only the caller's installed tools, cargo-about, are on PATH), then every
//! file of both `dist/` folders is compared (the FMI 3.0 archives too). So a build step that works
//! only with a warm registry (`--frozen`, `--offline`) fails here. The copy's binaries must name
//! none of its folders (nor `/root`, `/work`, `/home`, `.cargo/registry`). Both builds take one
//! target per binary format and linker (`fmu-build --one-per-format`: ELF with zig, PE with
//! MinGW-w64, Mach-O with rust-lld); the copy's is a build from scratch, a few minutes.

mod common;

use std::{
    collections::BTreeMap,
    io::Read,
    path::{Path, PathBuf},
    process::Command,
};

/// Every file under `dir` (the archives, `SHA256SUMS`, the cross-check tree), as paths relative
/// to `root`, sorted.
fn files_under(root: &Path, dir: &Path) -> Vec<String> {
    let mut v = Vec::new();
    for e in std::fs::read_dir(dir).unwrap() {
        let path = e.unwrap().path();
        if path.is_dir() {
            v.extend(files_under(root, &path));
        } else {
            v.push(path.strip_prefix(root).unwrap().to_string_lossy().into_owned());
        }
    }
    v.sort();
    v
}

fn cargo() -> String {
    std::env::var("CARGO").unwrap_or_else(|_| env!("CARGO").into())
}

fn cargo_home() -> PathBuf {
    std::env::var_os("CARGO_HOME")
        .map(PathBuf::from)
        .unwrap_or_else(|| Path::new(&std::env::var_os("HOME").expect("HOME")).join(".cargo"))
}

/// Copies the files git knows in `from` (tracked, and untracked but not ignored) to `to`.
fn copy_checkout(from: &Path, to: &Path) {
    let out = Command::new("git")
        .current_dir(from)
        .args(["ls-files", "-z", "--cached", "--others", "--exclude-standard"])
        .output()
        .expect("git");
    assert!(out.status.success(), "git ls-files: {}", String::from_utf8_lossy(&out.stderr));
    for name in out.stdout.split(|&b| b == 0).filter(|n| !n.is_empty()) {
        let name = std::str::from_utf8(name).unwrap();
        let source = from.join(name);
        if !source.is_file() {
            continue; // deleted in the work tree
        }
        let dest = to.join(name);
        std::fs::create_dir_all(dest.parent().unwrap()).unwrap();
        std::fs::copy(&source, &dest).unwrap();
    }
    // The venv (zig, cargo-zigbuild) is machine state, not part of the tree.
    std::os::unix::fs::symlink(from.join(".venv").canonicalize().unwrap(), to.join(".venv")).unwrap();
}

/// `cargo run -p fmu-build` in `root`, writing to `dist`, with `env` set.
fn fmu_build(root: &Path, dist: &Path, env: &[(&str, &Path)]) -> Command {
    let mut cmd = Command::new(cargo());
    // One target per binary format and linker (ELF, PE, Mach-O): the other two targets take the
    // same paths, and each full build costs minutes.
    cmd.current_dir(root).args(["run", "--release", "-q", "-p", "fmu-build", "--", "--one-per-format", "--dist"]);
    cmd.arg(dist);
    for (key, value) in env {
        cmd.env(key, value);
    }
    cmd
}

fn succeeds(mut cmd: Command) {
    let status = cmd.status().unwrap();
    assert!(status.success(), "{cmd:?} failed ({status})");
}

/// The entries of a zip archive by name.
fn entries(path: &Path) -> BTreeMap<String, Vec<u8>> {
    let mut zip = zip::ZipArchive::new(std::fs::File::open(path).unwrap()).unwrap();
    let mut out = BTreeMap::new();
    for i in 0..zip.len() {
        let mut file = zip.by_index(i).unwrap();
        let mut bytes = Vec::new();
        file.read_to_end(&mut bytes).unwrap();
        out.insert(file.name().to_string(), bytes);
    }
    out
}

fn contains(haystack: &[u8], needle: &str) -> bool {
    haystack.windows(needle.len()).any(|w| w == needle.as_bytes())
}

#[test]
fn another_folder_and_cargo_home_give_the_same_archives() {
    let here = common::workspace_root();
    let scratch = common::scratch_dir("reproducible");
    let dist_here = scratch.join("dist-here");
    let copy = scratch.join("elsewhere/checkout-of-wingrock-fmu");
    copy_checkout(&here, &copy);
    // Here the binaries are built already (the caller's target folder): mostly packing, which
    // runs beside the copy's build from scratch.
    let mut build_here = fmu_build(&here, &dist_here, &[]);
    let mut here_done = build_here.spawn().unwrap();
    let home = scratch.join("elsewhere/cargo-home");
    std::fs::create_dir_all(&home).unwrap();
    // cargo finds `cargo about` in $CARGO_HOME/bin or on PATH: the caller's installed tools.
    let tools = std::env::join_paths(
        std::iter::once(cargo_home().join("bin")).chain(std::env::split_paths(&std::env::var_os("PATH").unwrap())),
    )
    .unwrap();
    let dist_copy = scratch.join("dist-elsewhere");
    let target = copy.join("target");
    succeeds(fmu_build(
        &copy,
        &dist_copy,
        &[
            ("CARGO_HOME", &home),
            ("CARGO_TARGET_DIR", &target),
            ("CARGO_NET_OFFLINE", "false".as_ref()),
            ("PATH", tools.as_ref()),
        ],
    ));
    let status = here_done.wait().unwrap();
    assert!(status.success(), "{build_here:?} failed ({status})");
    assert!(home.join("registry").is_dir(), "the copy's build downloaded nothing into its cargo home");

    let names = |dir: &Path| files_under(dir, dir);
    assert_eq!(names(&dist_here), names(&dist_copy));
    assert!(names(&dist_here).contains(&"SHA256SUMS".to_string()));
    for name in names(&dist_here) {
        let (a, b) = (std::fs::read(dist_here.join(&name)).unwrap(), std::fs::read(dist_copy.join(&name)).unwrap());
        if a != b && (name.ends_with(".fmu") || name.ends_with(".ssp")) {
            let (ea, eb) = (entries(&dist_here.join(&name)), entries(&dist_copy.join(&name)));
            let differ: Vec<_> = ea.keys().filter(|k| ea.get(*k) != eb.get(*k)).collect();
            panic!("{name} differs between the two builds; entries: {differ:?}");
        }
        assert!(a == b, "{name} differs between the two builds");
    }
    let folders = [copy.to_str().unwrap(), home.to_str().unwrap(), "/root", "/work", "/home", ".cargo/registry"];
    let names_none = |what: &str, bytes: &[u8]| {
        for folder in folders {
            assert!(!contains(bytes, folder), "{what} names the build folder {folder}");
        }
    };
    // The FMI 2.0 and FMI 3.0 archives.
    for archive in common::MODELS.iter().flat_map(|id| [format!("{id}.fmu"), format!("fmi3/{id}.fmu")]) {
        for (file, bytes) in entries(&dist_copy.join(&archive)) {
            names_none(&format!("{archive} {file}"), &bytes);
        }
    }
    let sums = std::fs::read_to_string(dist_copy.join("SHA256SUMS")).unwrap();
    let check =
        Command::new("sha256sum").current_dir(&dist_copy).args(["-c", "--strict", "SHA256SUMS"]).output().unwrap();
    assert!(check.status.success(), "sha256sum -c:\n{sums}\n{}", String::from_utf8_lossy(&check.stdout));
    println!("{sums}");
    std::fs::remove_dir_all(scratch.join("elsewhere")).unwrap(); // the copy's target folder is large
}
