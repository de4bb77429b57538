//! Running aarch64-linux programs under qemu-user for the tests: zig's C compiler (the `.venv`'s
//! `python -m ziglang cc`) for aarch64 against the glibc 2.17 stubs, and `qemu-aarch64` (on PATH)
//! with the aarch64 C runtime of Debian's libc6-arm64-cross as its `-L` sysroot.
//!
//! Missing tools are failures that name the set-up command, never silent skips.

use std::{
    path::{Path, PathBuf},
    process::Command,
};

/// The qemu-user program for aarch64 Linux, looked up on PATH.
pub const QEMU: &str = "qemu-aarch64";
/// qemu's `-L` prefix: the aarch64 programs' interpreter and libraries are looked up under it.
pub const SYSROOT: &str = "/usr/aarch64-linux-gnu";
/// The interpreter an aarch64 program names (`/lib/ld-linux-aarch64.so.1`), under [`SYSROOT`].
pub const LOADER: &str = "/usr/aarch64-linux-gnu/lib/ld-linux-aarch64.so.1";
/// zig's target: aarch64 Linux with the glibc floor of the shipped libraries.
pub const ZIG_TARGET: &str = "aarch64-linux-gnu.2.17";

const SETUP_HINT: &str = "install the test prerequisites with `scripts/setup.sh --tests`";

/// [`QEMU`] on `path` (a PATH value), else an error naming the set-up command.
pub fn find_qemu(path: Option<std::ffi::OsString>) -> Result<PathBuf, String> {
    let dirs = path.unwrap_or_default();
    std::env::split_paths(&dirs)
        .map(|d| d.join(QEMU))
        .find(|p| p.is_file())
        .ok_or_else(|| format!("no {QEMU} on PATH; the aarch64-linux C client test needs qemu-user: {SETUP_HINT}"))
}

/// `qemu-aarch64 -L SYSROOT <exe>`; panics with the set-up hint if qemu or the aarch64 C runtime
/// is missing.
pub fn command(exe: &Path) -> Command {
    let qemu = find_qemu(std::env::var_os("PATH")).unwrap_or_else(|e| panic!("{e}"));
    assert!(Path::new(LOADER).is_file(), "no aarch64 C runtime ({LOADER} is missing): {SETUP_HINT}");
    let mut cmd = Command::new(qemu);
    cmd.arg("-L").arg(SYSROOT).arg(exe);
    cmd
}

/// `python -m ziglang cc -target` [`ZIG_TARGET`], the `.venv`'s zig; panics with the set-up hint
/// if it cannot run.
pub fn zig_cc() -> Command {
    let python = super::workspace_root().join(".venv/bin/python");
    let zig = || {
        let mut cmd = Command::new(&python);
        cmd.args(["-m", "ziglang"]);
        cmd
    };
    let runs = zig().arg("version").output().map(|o| o.status.success());
    assert!(matches!(runs, Ok(true)), "cannot run {} -m ziglang ({runs:?}): {SETUP_HINT}", python.display());
    let mut cc = zig();
    cc.args(["cc", "-target", ZIG_TARGET]);
    cc
}
