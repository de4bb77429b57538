//! Running win64 programs under Wine for the tests: the MinGW-w64 C compiler, a throwaway
//! `WINEPREFIX` whose wineserver is stopped on drop, and Linux paths as Wine sees them.
//!
//! Missing tools are failures that name the set-up command, never silent skips.

use std::{
    ffi::OsString,
    path::{Path, PathBuf},
    process::{Command, Output},
    time::{Duration, Instant},
};

/// Debian's wine64 package puts its 64-bit loader here, not on PATH (scripts/prereqs.py installs it).
pub const DEFAULT_LOADER: &str = "/usr/lib/wine/wine64";

/// The MinGW-w64 C compiler for x86_64 Windows.
pub const MINGW_CC: &str = "x86_64-w64-mingw32-gcc";

const SETUP_HINT: &str = "install the test prerequisites with `scripts/setup.sh --tests`";

/// The Wine loader: `override` (the value of `$WINE`: a path, or a bare name looked up on PATH)
/// or [`DEFAULT_LOADER`]; an error naming the set-up command if it is not an executable file.
pub fn loader_from(override_: Option<OsString>) -> Result<PathBuf, String> {
    let (mut path, from) = match override_ {
        Some(p) if !p.is_empty() => (PathBuf::from(p), "$WINE"),
        _ => (PathBuf::from(DEFAULT_LOADER), "the default"),
    };
    if path.components().count() == 1 {
        if let Some(found) = std::env::var_os("PATH")
            .and_then(|dirs| std::env::split_paths(&dirs).map(|d| d.join(&path)).find(|p| p.is_file()))
        {
            path = found;
        }
    }
    let executable = std::fs::metadata(&path).map(|m| {
        use std::os::unix::fs::PermissionsExt;
        m.is_file() && m.permissions().mode() & 0o111 != 0
    });
    match executable {
        Ok(true) => Ok(path),
        _ => Err(format!(
            "no Wine loader at {} ({from}); the win64 C client test needs Wine: {SETUP_HINT} \
             (or point $WINE at a wine64 loader)",
            path.display()
        )),
    }
}

/// [`loader_from`] `$WINE`, panicking with the set-up hint.
pub fn loader() -> PathBuf {
    loader_from(std::env::var_os("WINE")).unwrap_or_else(|e| panic!("{e}"))
}

/// The wineserver that goes with `loader`: `$WINESERVER`, else `wineserver` next to the loader
/// or next to what a symlinked loader points at (how Wine itself finds it), else `wineserver` on
/// PATH.
pub fn server_for(loader: &Path) -> PathBuf {
    if let Some(s) = std::env::var_os("WINESERVER").filter(|s| !s.is_empty()) {
        return PathBuf::from(s);
    }
    let real = loader.canonicalize().unwrap_or_else(|_| loader.to_path_buf());
    [loader, real.as_path()]
        .iter()
        .map(|l| l.with_file_name("wineserver"))
        .find(|s| s.is_file())
        .unwrap_or_else(|| PathBuf::from("wineserver"))
}

/// A [`MINGW_CC`] command; panics with the set-up hint if the compiler cannot run.
pub fn mingw_cc() -> Command {
    let runs = Command::new(MINGW_CC).arg("--version").output().map(|o| o.status.success());
    assert!(matches!(runs, Ok(true)), "cannot run {MINGW_CC} ({runs:?}): {SETUP_HINT}");
    Command::new(MINGW_CC)
}

/// `Z:\a\b` for the absolute Linux path `/a/b` (a new prefix maps drive Z: to `/`).
pub fn windows_path(path: &Path) -> String {
    let abs = path.canonicalize().unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    format!("Z:{}", abs.to_str().expect("UTF-8 path").replace('/', "\\"))
}

/// `file:///Z:/a/b` for the absolute Linux path `/a/b`, percent-encoded (FMI 2.0 §2.1.6).
pub fn file_uri(path: &Path) -> String {
    let abs = path.canonicalize().unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let mut uri = String::from("file:///Z:");
    for b in abs.to_str().expect("UTF-8 path").bytes() {
        if b.is_ascii_alphanumeric() || b"/-._~".contains(&b) {
            uri.push(b as char);
        } else {
            uri.push_str(&format!("%{b:02X}"));
        }
    }
    uri
}

/// A fresh `WINEPREFIX`, initialised with `wineboot`; dropping it stops its wineserver and
/// removes the folder.
pub struct Prefix {
    pub dir: PathBuf,
    pub loader: PathBuf,
    pub server: PathBuf,
    /// How long `wineboot --init` took.
    pub boot_time: Duration,
}

impl Prefix {
    pub fn new(scratch: &str) -> Prefix {
        let loader = loader();
        let server = server_for(&loader);
        let dir = super::scratch_dir(scratch).join("prefix");
        let mut prefix = Prefix { dir, loader, server, boot_time: Duration::ZERO };
        let start = Instant::now();
        let out =
            prefix.command("wineboot").arg("--init").output().unwrap_or_else(|e| {
                panic!("cannot run the Wine loader {} ({e}): {SETUP_HINT}", prefix.loader.display())
            });
        assert!(
            out.status.success(),
            "wineboot --init failed ({}) in {}:\n{}",
            out.status,
            prefix.dir.display(),
            String::from_utf8_lossy(&out.stderr)
        );
        prefix.wait_server();
        prefix.boot_time = start.elapsed();
        prefix
    }

    /// `wine64 <program>` in this prefix, quiet, headless, without the desktop integration and
    /// the .NET/HTML engines (which a fresh prefix would otherwise offer to download).
    pub fn command(&self, program: impl AsRef<std::ffi::OsStr>) -> Command {
        let mut cmd = Command::new(&self.loader);
        self.env(&mut cmd);
        cmd.arg(program);
        cmd
    }

    /// Runs `program args` and returns its output with `\r\n` turned into `\n`.
    pub fn run(&self, program: &Path, args: &[String]) -> (Output, String, String) {
        let out = self
            .command(windows_path(program))
            .args(args)
            .output()
            .unwrap_or_else(|e| panic!("cannot run {} under Wine: {e}", program.display()));
        let text = |b: &[u8]| String::from_utf8_lossy(b).replace("\r\n", "\n");
        let (stdout, stderr) = (text(&out.stdout), text(&out.stderr));
        (out, stdout, stderr)
    }

    fn env(&self, cmd: &mut Command) {
        cmd.env("WINEPREFIX", &self.dir)
            .env("WINEDEBUG", "-all")
            .env("WINEDLLOVERRIDES", "winemenubuilder.exe=d;mscoree=d;mshtml=d")
            .env("WINEARCH", "win64")
            .env_remove("DISPLAY")
            .env_remove("WAYLAND_DISPLAY");
    }

    /// Waits until this prefix's wineserver has exited (`wineserver -w`).
    fn wait_server(&self) {
        let mut cmd = Command::new(&self.server);
        self.env(&mut cmd);
        let status = cmd.arg("-w").status();
        assert!(matches!(status, Ok(s) if s.success()), "{} -w failed: {status:?}", self.server.display());
    }
}

impl Drop for Prefix {
    fn drop(&mut self) {
        // -k fails when no server is running (the usual case: Debian's wrapper starts it with
        // -p0, so it exits with its last client); -w then returns at once.
        let mut kill = Command::new(&self.server);
        self.env(&mut kill);
        let _ = kill.arg("-k").output();
        let mut wait = Command::new(&self.server);
        self.env(&mut wait);
        let _ = wait.arg("-w").output();
        if let Some(parent) = self.dir.parent() {
            let _ = std::fs::remove_dir_all(parent);
        }
    }
}
