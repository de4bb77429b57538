//! The C programs of `fmu-build/tests/c` for the tests: compiling one natively (`$CC`), for aarch64 Linux
//! (zig) or for win64 (MinGW-w64, with the test-only `bcryptprimitives.dll` beside it), against
//! the official FMI 2.0 headers; the arguments naming an unpacked FMU; reading back what the
//! programs print.

use std::{
    path::{Path, PathBuf},
    process::Command,
};

use super::{qemu, wine, Unpacked};

/// The flags of every C compile here, native, zig and MinGW-w64.
pub const C_FLAGS: [&str; 6] = ["-std=c99", "-pedantic", "-Wall", "-Wextra", "-Werror", "-O2"];
/// The libraries a Linux program links (`dlopen`, libm, threads).
const LINUX_LIBS: [&str; 3] = ["-ldl", "-lm", "-pthread"];

/// `fmu-build/tests/c/<name>.c`. Its `#include "fmi2_loader.h"` (or `"loader.h"`) is found beside it (the
/// quoted include looks in the source's own folder first), so only the FMI headers need a flag.
pub fn source(name: &str) -> PathBuf {
    super::workspace_root().join("fmu-build/tests/c").join(format!("{name}.c"))
}

/// `cc C_FLAGS -I <FMI 2.0 headers> -isystem <FMI 3.0 headers> tests/c/<name>.c -o exe`, to be
/// completed and run. The FMI 3.0 headers are system headers: their `()` callback types
/// (`fmi3LockPreemptionCallback`) trip clang's `-Wstrict-prototypes` under `-Werror`.
fn compile(mut cc: Command, name: &str, exe: &Path) -> Command {
    cc.args(C_FLAGS).arg("-I").arg(super::fmi2_headers_dir()).arg("-isystem").arg(super::fmi3_headers_dir());
    cc.arg(source(name)).arg("-o").arg(exe);
    cc
}

/// `fmu-build/tests/c/<name>.c` compiled natively into a fresh scratch folder `scratch`.
pub fn build(name: &str, scratch: &str) -> PathBuf {
    let exe = super::scratch_dir(scratch).join(name);
    super::run_ok(compile(Command::new(super::c_compiler()), name, &exe).args(LINUX_LIBS));
    exe
}

/// `fmu-build/tests/c/<name>.c` cross-compiled for aarch64 Linux (zig, glibc 2.17) into a fresh scratch
/// folder `scratch`, to run under [`qemu::command`].
pub fn build_aarch64(name: &str, scratch: &str) -> PathBuf {
    let exe = super::scratch_dir(scratch).join(name);
    super::run_ok(compile(qemu::zig_cc(), name, &exe).args(LINUX_LIBS));
    exe
}

/// `fmu-build/tests/c/<name>.c` cross-compiled for win64 (`<name>.exe`) into a fresh scratch folder
/// `scratch`, with the test-only `bcryptprimitives.dll` from `fmu-build/tests/c/bcryptprimitives.c` beside
/// it: Wine 8 has none, and the application folder comes first in the DLL search order. The
/// archives' DLLs stay untouched.
pub fn build_win64(name: &str, scratch: &str) -> PathBuf {
    let dir = super::scratch_dir(scratch);
    let exe = dir.join(format!("{name}.exe"));
    super::run_ok(&mut compile(wine::mingw_cc(), name, &exe));
    super::run_ok(
        wine::mingw_cc()
            .args(C_FLAGS)
            .arg("-shared")
            .arg(source("bcryptprimitives"))
            .arg("-o")
            .arg(dir.join("bcryptprimitives.dll"))
            .arg("-lbcrypt"),
    );
    exe
}

/// `LIB GUID RESOURCES` of an unpacked FMU for a native program: its `binaries/linux64` library
/// and the `file://` URI of its resources.
pub fn args(fmu: &Unpacked) -> [String; 3] {
    [fmu.library.display().to_string(), fmu.guid(), fmu.resources_uri.clone()]
}

/// [`args`] for an FMI 2.0 aarch64 Linux program: the FMI 3.0 archive `fmu3`'s
/// `binaries/aarch64-linux` library (it has the FMI 2.0 entry points too), with the FMI 2.0
/// archive `fmu`'s GUID and resources.
pub fn aarch64_args(fmu: &Unpacked, fmu3: &Unpacked) -> [String; 3] {
    [fmu3.binary("aarch64-linux").display().to_string(), fmu.guid(), fmu.resources_uri.clone()]
}

/// `LIB TOKEN RESOURCES` of an unpacked FMI 3.0 FMU for an FMI 3.0 program: its
/// `binaries/<platform>` library, instantiation token and resource path.
pub fn args3(fmu3: &Unpacked, platform: &str) -> [String; 3] {
    [fmu3.binary(platform).display().to_string(), fmu3.instantiation_token(), fmu3.resource_path()]
}

/// [`args`] for a win64 program: the archive's `binaries/win64` DLL and a `file:///Z:/...`
/// resource URI, as Wine sees the Linux paths.
pub fn win64_args(fmu: &Unpacked) -> [String; 3] {
    [wine::windows_path(&fmu.binary("win64")), fmu.guid(), wine::file_uri(&fmu.dir.join("resources"))]
}

/// The `#define VR_... <n>u /* <Model>.<variable> */` lines of `fmu-build/tests/c/<name>.c`, as
/// `(model, variable, value reference)`.
pub fn value_references(name: &str) -> Vec<(String, String, u32)> {
    let src = std::fs::read_to_string(source(name)).unwrap();
    src.lines()
        .filter_map(|l| {
            let cols: Vec<&str> = l.split_whitespace().collect();
            match cols.as_slice() {
                ["#define", name, vr, "/*", var, "*/"] if name.starts_with("VR_") => {
                    let (model, var) = var.split_once('.')?;
                    Some((model.to_string(), var.to_string(), vr.trim_end_matches('u').parse().ok()?))
                }
                _ => None,
            }
        })
        .collect()
}

/// The `key=value` numbers of the first line of `stdout` that starts with `tag`.
pub fn tagged_numbers(stdout: &str, tag: &str) -> Vec<f64> {
    let l = stdout.lines().find(|l| l.starts_with(tag)).unwrap_or_else(|| panic!("no {tag} line in:\n{stdout}"));
    l[tag.len()..].split_whitespace().map(|kv| kv.split_once('=').unwrap().1.parse().unwrap()).collect()
}

/// `|a - b|` relative to the larger magnitude; 0 when they are equal (zeros and infinities too).
pub fn rel_diff(a: f64, b: f64) -> f64 {
    if a == b {
        0.0
    } else {
        (a - b).abs() / a.abs().max(b.abs())
    }
}
