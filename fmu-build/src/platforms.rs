//! The binaries of the archives, all built on this Linux host, each Rust target once; an FMI
//! version's archive takes them in its own platform folders ([`Built::binaries`]):
//!
//! | target | FMI 3.0 folder | FMI 2.0 folder | linker | floor |
//! |---|---|---|---|---|
//! | `x86_64-unknown-linux-gnu` | `x86_64-linux` | `linux64` | zig (cargo-zigbuild) against glibc 2.17 stubs | GLIBC 2.17 |
//! | `aarch64-unknown-linux-gnu` | `aarch64-linux` | none (FMI 2.0 names no ARM folder) | zig (cargo-zigbuild) against glibc 2.17 stubs | GLIBC 2.17 |
//! | `x86_64-pc-windows-gnu` | `x86_64-windows` | `win64` | MinGW-w64 | Windows 10 (std's `ProcessPrng`) |
//! | `x86_64-apple-darwin` | `x86_64-darwin` | `darwin64`: one universal dylib of both darwin targets | rust-lld (ld64) against zig's libSystem stubs | macOS 11.0 |
//! | `aarch64-apple-darwin` | `aarch64-darwin` | `darwin64` (as above) | rust-lld (ld64) against zig's libSystem stubs | macOS 11.0 |
//!
//! rust-lld rather than zig links the dylibs because zig's Mach-O linker ignores
//! `-exported_symbols_list`, which would export every Rust symbol. `--native` builds only the
//! host's library (quick, for development; the `.so` then needs the host's glibc) and names it
//! with the host's folder of each version. `--one-per-format` builds one target per binary format
//! and linker (ELF with zig, PE with MinGW-w64, Mach-O with rust-lld: `x86_64-linux`,
//! `x86_64-windows`, `x86_64-darwin`), for the reproducibility test.

use std::{
    path::{Path, PathBuf},
    process::Command,
};

/// Which binaries to build.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Selection {
    /// Every target of the table above (the shipped set).
    All,
    /// The host's platform only, with the host's toolchain.
    Native,
    /// The first target of each linker in the table above: one per binary format.
    OnePerFormat,
}

impl Selection {
    /// The shipped targets of this selection, in table order (none for [`Selection::Native`]).
    fn targets(self) -> Vec<&'static Target> {
        match self {
            Selection::All => TARGETS.iter().collect(),
            Selection::Native => Vec::new(),
            Selection::OnePerFormat => (TARGETS.iter().enumerate())
                .filter(|(i, t)| TARGETS[..*i].iter().all(|earlier| earlier.linker != t.linker))
                .map(|(_, t)| t)
                .collect(),
        }
    }
}

/// The FMI version of an archive: it decides the names of the binary folders (and a page's
/// function names, [`wingrock_fmus::shipped::Api`]).
pub use wingrock_fmus::shipped::FmiVersion;

/// glibc version whose symbol set the Linux libraries are linked against (manylinux2014's).
pub const GLIBC_FLOOR: &str = "2.17";
/// `MACOSX_DEPLOYMENT_TARGET` of the darwin dylibs.
pub const MACOS_FLOOR: &str = "11.0";

/// How a target's library is linked.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Linker {
    /// cargo-zigbuild against the glibc [`GLIBC_FLOOR`] stubs.
    Zig,
    MinGw,
    /// rust-lld (ld64) against zig's libSystem stubs.
    Lld,
}

/// The platform folders of one binary: FMI 3.0's `<arch>-<os>`, and FMI 2.0's where it has one.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
struct Folders {
    fmi2: Option<&'static str>,
    fmi3: &'static str,
}

impl Folders {
    fn of(self, version: FmiVersion) -> Option<&'static str> {
        match version {
            FmiVersion::V2 => self.fmi2,
            FmiVersion::V3 => Some(self.fmi3),
        }
    }
}

/// A Rust target of the shipped set.
struct Target {
    triple: &'static str,
    folders: Folders,
    linker: Linker,
}

const fn target(triple: &'static str, fmi3: &'static str, fmi2: Option<&'static str>, linker: Linker) -> Target {
    Target { triple, folders: Folders { fmi2, fmi3 }, linker }
}

/// The table above, in archive order; targets sharing an FMI 2.0 folder make one universal dylib.
const TARGETS: [Target; 5] = [
    target("x86_64-unknown-linux-gnu", "x86_64-linux", Some("linux64"), Linker::Zig),
    target("aarch64-unknown-linux-gnu", "aarch64-linux", None, Linker::Zig),
    target("x86_64-pc-windows-gnu", "x86_64-windows", Some("win64"), Linker::MinGw),
    target("x86_64-apple-darwin", "x86_64-darwin", Some("darwin64"), Linker::Lld),
    target("aarch64-apple-darwin", "aarch64-darwin", Some("darwin64"), Linker::Lld),
];

/// `items` grouped by their folder for `version`, in first-seen order; items without one left out.
fn by_folder<T>(items: impl IntoIterator<Item = (Folders, T)>, version: FmiVersion) -> Vec<(&'static str, Vec<T>)> {
    let mut groups: Vec<(&'static str, Vec<T>)> = Vec::new();
    for (folders, item) in items {
        let Some(folder) = folders.of(version) else { continue };
        match groups.iter_mut().find(|(f, _)| *f == folder) {
            Some((_, group)) => group.push(item),
            None => groups.push((folder, vec![item])),
        }
    }
    groups
}

/// The host's Rust target (`rustc -vV`).
fn host_triple() -> Result<String, String> {
    let out = Command::new("rustc").arg("-vV").output().map_err(|e| format!("cannot run rustc -vV: {e}"))?;
    let text = String::from_utf8_lossy(&out.stdout);
    text.lines()
        .find_map(|l| l.strip_prefix("host: "))
        .map(String::from)
        .ok_or_else(|| "rustc -vV names no host".into())
}

/// The host's platform folders: FMI 2.0's by operating system (`linux64` on any 64-bit Linux, as
/// importers look it up there), FMI 3.0's `<arch>-<os>`.
fn host_folders() -> Result<Folders, String> {
    let (fmi2, os) = if cfg!(target_os = "windows") {
        ("win64", "windows")
    } else if cfg!(target_os = "macos") {
        ("darwin64", "darwin")
    } else if cfg!(target_os = "linux") {
        ("linux64", "linux")
    } else {
        return Err(format!("no FMI platform folder for the host's system {}", std::env::consts::OS));
    };
    let fmi3 = match (std::env::consts::ARCH, os) {
        ("x86_64", "linux") => "x86_64-linux",
        ("aarch64", "linux") => "aarch64-linux",
        ("x86_64", "windows") => "x86_64-windows",
        ("aarch64", "windows") => "aarch64-windows",
        ("x86_64", "darwin") => "x86_64-darwin",
        ("aarch64", "darwin") => "aarch64-darwin",
        (arch, _) => return Err(format!("no FMI 3.0 platform folder for the host's architecture {arch}")),
    };
    Ok(Folders { fmi2: Some(fmi2), fmi3 })
}

/// Each platform folder of `selection` in `version`'s archive with the Rust targets its binary is
/// built for.
pub fn rust_targets(selection: Selection, version: FmiVersion) -> Result<Vec<(&'static str, Vec<String>)>, String> {
    let targets: Vec<(Folders, String)> = match selection {
        Selection::Native => vec![(host_folders()?, host_triple()?)],
        _ => selection.targets().into_iter().map(|t| (t.folders, t.triple.to_string())).collect(),
    };
    Ok(by_folder(targets, version))
}

/// One FMU's cdylib: the cargo package, its library name and the FMU's model identifier.
pub struct Library<'a> {
    pub package: &'a str,
    pub name: &'a str,
    pub model_identifier: &'a str,
}

/// A built binary and the path it takes inside the archive (`binaries/<folder>/<id>.<ext>`).
pub struct Binary {
    pub archive_path: String,
    pub bytes: Vec<u8>,
}

/// The cargo and zig tools, and where cargo writes.
pub struct Toolchain {
    root: PathBuf,
    cargo: String,
    target_dir: PathBuf,
}

impl Toolchain {
    pub fn new(root: &Path) -> Self {
        let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
        let target_dir = std::env::var_os("CARGO_TARGET_DIR").map(PathBuf::from).unwrap_or_else(|| root.join("target"));
        let target_dir = if target_dir.is_absolute() { target_dir } else { root.join(target_dir) };
        Toolchain { root: root.to_path_buf(), cargo, target_dir }
    }

    /// The cargo program fmu-build runs.
    pub fn cargo_program(&self) -> &str {
        &self.cargo
    }

    fn venv_bin(&self) -> Result<PathBuf, String> {
        let bin = self.root.join(".venv/bin");
        if bin.join("cargo-zigbuild").is_file() && bin.join("python").is_file() {
            Ok(bin)
        } else {
            Err(format!(
                "{} has no cargo-zigbuild and zig: run scripts/setup.sh first (or fmu-build --native for the host's \
                 library only)",
                bin.display()
            ))
        }
    }

    fn cargo(&self) -> Command {
        let mut cmd = Command::new(&self.cargo);
        cmd.current_dir(&self.root);
        cmd
    }

    /// Cargo for a shipped (cross) binary: symbol tables stripped, the dynamic exports stay, and
    /// the build machine's folders remapped ([`remap_flags`]) so that the bytes do not depend on
    /// where the checkout and the cargo home are.
    fn cross_cargo(&self) -> Command {
        let mut cmd = self.cargo();
        cmd.env("CARGO_PROFILE_RELEASE_STRIP", "symbols");
        let mut flags = user_rustflags();
        flags.extend(remap_flags(&self.root, &self.target_dir, &cargo_home()));
        cmd.env("CARGO_ENCODED_RUSTFLAGS", flags.join("\x1f")).env_remove("RUSTFLAGS");
        cmd
    }

    /// The `.venv` bin folder first on PATH: cargo finds `cargo-zigbuild` there, and
    /// cargo-zigbuild finds zig through that folder's `python3 -m ziglang`.
    fn zig_cargo(&self) -> Result<Command, String> {
        let bin = self.venv_bin()?;
        let path = std::env::var_os("PATH").unwrap_or_default();
        let mut paths = vec![bin];
        paths.extend(std::env::split_paths(&path));
        let mut cmd = self.cross_cargo();
        cmd.env("PATH", std::env::join_paths(paths).map_err(|e| e.to_string())?);
        Ok(cmd)
    }

    /// zig's stub `libSystem.tbd` laid out as a minimal SDK (`usr/lib/lib{System,c,m}.tbd`) for
    /// rust-lld's `-syslibroot`.
    fn macos_sdk(&self) -> Result<PathBuf, String> {
        let python = self.venv_bin()?.join("python");
        let out = Command::new(&python)
            .args(["-c", "import ziglang, pathlib; print(pathlib.Path(ziglang.__file__).parent / 'lib/libc/darwin')"])
            .output()
            .map_err(|e| format!("cannot run {}: {e}", python.display()))?;
        let darwin = PathBuf::from(String::from_utf8_lossy(&out.stdout).trim());
        let tbd = darwin.join("libSystem.tbd");
        if !out.status.success() || !tbd.is_file() {
            return Err(format!("zig's libSystem.tbd not found (looked in {})", darwin.display()));
        }
        let sdk = self.target_dir.join("fmu-build/macos-sdk");
        let lib = sdk.join("usr/lib");
        std::fs::create_dir_all(&lib).map_err(|e| format!("{}: {e}", lib.display()))?;
        for name in ["libSystem.tbd", "libc.tbd", "libm.tbd"] {
            std::fs::copy(&tbd, lib.join(name)).map_err(|e| format!("{}: {e}", lib.join(name).display()))?;
        }
        let settings = darwin.join("SDKSettings.json");
        if settings.is_file() {
            std::fs::copy(&settings, sdk.join("SDKSettings.json")).map_err(|e| e.to_string())?;
        }
        Ok(sdk)
    }
}

/// The rustflags the caller gave cargo (`CARGO_ENCODED_RUSTFLAGS`, else `RUSTFLAGS`), kept.
fn user_rustflags() -> Vec<String> {
    match std::env::var("CARGO_ENCODED_RUSTFLAGS") {
        Ok(encoded) => encoded.split('\x1f').filter(|f| !f.is_empty()).map(String::from).collect(),
        Err(_) => std::env::var("RUSTFLAGS").unwrap_or_default().split_whitespace().map(String::from).collect(),
    }
}

/// Cargo's home as cargo finds it: `$CARGO_HOME`, else `~/.cargo`.
fn cargo_home() -> PathBuf {
    std::env::var_os("CARGO_HOME")
        .map(PathBuf::from)
        .or_else(|| std::env::var_os("HOME").map(|home| Path::new(&home).join(".cargo")))
        .unwrap_or_default()
}

/// `--remap-path-prefix` flags that replace the folders of this machine in file names rustc
/// embeds (panic locations): the checkout by `.`, the target folder by `./target`, the cargo home
/// (dependencies' sources) by `$CARGO_HOME`. Each folder is given as named and resolved; rustc
/// applies the last matching rule, so the more specific folders come later.
fn remap_flags(root: &Path, target_dir: &Path, cargo_home: &Path) -> Vec<String> {
    let mut flags = Vec::new();
    for (from, to) in [(root, "."), (target_dir, "./target"), (cargo_home, "$CARGO_HOME")] {
        let mut forms = vec![from.to_path_buf()];
        forms.extend(std::fs::canonicalize(from).ok().filter(|c| c != from));
        for form in forms.iter().filter(|f| f.is_absolute()) {
            flags.push(format!("--remap-path-prefix={}={to}", form.display()));
        }
    }
    flags
}

fn run(mut cmd: Command, what: &str) -> Result<(), String> {
    let status = cmd.status().map_err(|e| format!("{what}: cannot run {cmd:?}: {e}"))?;
    if status.success() {
        Ok(())
    } else {
        Err(format!("{what}: {cmd:?} failed ({status})"))
    }
}

fn read(path: &Path) -> Result<Vec<u8>, String> {
    std::fs::read(path).map_err(|e| format!("{}: {e}", path.display()))
}

/// The file cargo writes for cdylib `name` on target `triple`, and its extension in an archive.
fn library_file(triple: &str, name: &str) -> (String, &'static str) {
    if triple.contains("-windows") {
        (format!("{name}.dll"), "dll")
    } else if triple.contains("-apple-") {
        (format!("lib{name}.dylib"), "dylib")
    } else {
        (format!("lib{name}.so"), "so")
    }
}

/// One cdylib built for each target of a selection; [`Built::binaries`] lays it out for an FMI
/// version.
pub struct Built {
    model_identifier: String,
    slices: Vec<Slice>,
}

/// The library built for one Rust target.
struct Slice {
    folders: Folders,
    ext: &'static str,
    bytes: Vec<u8>,
}

impl Built {
    /// The binaries of `version`'s archive, one per platform folder of that version in the order
    /// of the table; the slices sharing an FMI 2.0 folder (darwin64) make one universal dylib.
    pub fn binaries(&self, version: FmiVersion) -> Result<Vec<Binary>, String> {
        let id = &self.model_identifier;
        by_folder(self.slices.iter().map(|s| (s.folders, s)), version)
            .into_iter()
            .map(|(folder, slices)| {
                let bytes = match slices.as_slice() {
                    [one] => one.bytes.clone(),
                    many => universal(many).map_err(|e| format!("universal dylib {folder} of {id}: {e}"))?,
                };
                Ok(Binary { archive_path: format!("binaries/{folder}/{id}.{}", slices[0].ext), bytes })
            })
            .collect()
    }
}

/// A universal (fat) Mach-O of the slices, each kept byte for byte.
fn universal(slices: &[&Slice]) -> Result<Vec<u8>, String> {
    let mut fat = fat_macho::FatWriter::new();
    for slice in slices {
        fat.add(slice.bytes.clone()).map_err(|e| e.to_string())?;
    }
    let mut bytes = Vec::new();
    fat.write_to(&mut bytes).map_err(|e| e.to_string())?;
    Ok(bytes)
}

/// Builds `lib` for every target of `selection`, each once.
pub fn build(tools: &Toolchain, selection: Selection, lib: &Library) -> Result<Built, String> {
    let slices = match selection {
        Selection::Native => {
            let mut cmd = tools.cargo();
            cmd.args(["build", "--release", "-p", lib.package]);
            run(cmd, "native build")?;
            let (file, ext) = library_file(&host_triple()?, lib.name);
            vec![Slice { folders: host_folders()?, ext, bytes: read(&tools.target_dir.join("release").join(file))? }]
        }
        _ => {
            let mut sdk = None;
            let mut slices = Vec::new();
            for target in selection.targets() {
                slices.push(build_target(tools, lib, target, &mut sdk)?);
            }
            slices
        }
    };
    Ok(Built { model_identifier: lib.model_identifier.to_string(), slices })
}

/// Builds `lib` for `target`; `sdk` holds the macOS SDK once a darwin target made it.
fn build_target(tools: &Toolchain, lib: &Library, target: &Target, sdk: &mut Option<PathBuf>) -> Result<Slice, String> {
    let triple = target.triple;
    let (cmd, how) = match target.linker {
        Linker::Zig => {
            let mut cmd = tools.zig_cargo()?;
            cmd.args(["zigbuild", "--release", "-p", lib.package, "--target", &format!("{triple}.{GLIBC_FLOOR}")]);
            (cmd, "cargo zigbuild")
        }
        Linker::MinGw => {
            let mut cmd = tools.cross_cargo();
            cmd.args(["rustc", "--release", "-p", lib.package, "--target", triple, "--"]);
            // GNU ld writes the link time into the PE header unless told not to.
            cmd.args(["-C", "link-arg=-Wl,--no-insert-timestamp"]);
            (cmd, "MinGW-w64")
        }
        Linker::Lld => {
            let sdk = match sdk {
                Some(sdk) => sdk,
                None => sdk.insert(tools.macos_sdk()?),
            };
            let mut cmd = tools.cross_cargo();
            cmd.env("MACOSX_DEPLOYMENT_TARGET", MACOS_FLOOR).env("SDKROOT", &*sdk);
            cmd.args(["rustc", "--release", "-p", lib.package, "--target", triple, "--"]);
            let install_name = format!("@rpath/{}.dylib", lib.model_identifier);
            for arg in ["-C", "linker=rust-lld", "-C", "linker-flavor=ld64.lld"] {
                cmd.arg(arg);
            }
            // `-adhoc_codesign`: ld64.lld signs only arm64 by default; rustc's strip
            // (`rust-objcopy`) re-signs a linker-signed file, and lipo keeps slices byte for byte.
            let syslibroot = sdk.display().to_string();
            for link_arg in ["-syslibroot", &syslibroot, "-install_name", &install_name, "-adhoc_codesign"] {
                cmd.arg("-C").arg(format!("link-arg={link_arg}"));
            }
            (cmd, "rust-lld")
        }
    };
    run(cmd, &format!("{} ({triple}, {how})", target.folders.fmi3))?;
    let (file, ext) = library_file(triple, lib.name);
    Ok(Slice { folders: target.folders, ext, bytes: read(&tools.target_dir.join(triple).join("release").join(file))? })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn owned(groups: Vec<(&str, Vec<String>)>) -> Vec<(String, Vec<String>)> {
        groups.into_iter().map(|(f, t)| (f.to_string(), t)).collect()
    }

    fn pairs(list: &[(&str, &[&str])]) -> Vec<(String, Vec<String>)> {
        list.iter().map(|(f, t)| (f.to_string(), t.iter().map(|s| s.to_string()).collect())).collect()
    }

    /// FMI 2.0 keeps its three folders (darwin64 of both darwin targets); FMI 3.0 has one folder
    /// per target, aarch64-linux among them.
    #[test]
    fn each_version_names_its_folders_from_one_target_set() {
        let v2 = owned(rust_targets(Selection::All, FmiVersion::V2).unwrap());
        assert_eq!(
            v2,
            pairs(&[
                ("linux64", &["x86_64-unknown-linux-gnu"]),
                ("win64", &["x86_64-pc-windows-gnu"]),
                ("darwin64", &["x86_64-apple-darwin", "aarch64-apple-darwin"]),
            ])
        );
        let v3 = owned(rust_targets(Selection::All, FmiVersion::V3).unwrap());
        assert_eq!(
            v3,
            pairs(&[
                ("x86_64-linux", &["x86_64-unknown-linux-gnu"]),
                ("aarch64-linux", &["aarch64-unknown-linux-gnu"]),
                ("x86_64-windows", &["x86_64-pc-windows-gnu"]),
                ("x86_64-darwin", &["x86_64-apple-darwin"]),
                ("aarch64-darwin", &["aarch64-apple-darwin"]),
            ])
        );
    }

    #[cfg(all(target_os = "linux", target_arch = "x86_64"))]
    #[test]
    fn one_per_format_is_the_first_target_of_each_linker() {
        let v3 = owned(rust_targets(Selection::OnePerFormat, FmiVersion::V3).unwrap());
        let want: &[(&str, &[&str])] = &[
            ("x86_64-linux", &["x86_64-unknown-linux-gnu"]),
            ("x86_64-windows", &["x86_64-pc-windows-gnu"]),
            ("x86_64-darwin", &["x86_64-apple-darwin"]),
        ];
        assert_eq!(v3, pairs(want));
        let v2 = owned(rust_targets(Selection::OnePerFormat, FmiVersion::V2).unwrap());
        let want: &[(&str, &[&str])] = &[
            ("linux64", &["x86_64-unknown-linux-gnu"]),
            ("win64", &["x86_64-pc-windows-gnu"]),
            ("darwin64", &["x86_64-apple-darwin"]),
        ];
        assert_eq!(v2, pairs(want));
    }

    #[test]
    fn native_is_the_hosts_folder_of_each_version() {
        let host = vec!["x86_64-unknown-linux-gnu".to_string()];
        assert_eq!(rust_targets(Selection::Native, FmiVersion::V2).unwrap(), vec![("linux64", host.clone())]);
        assert_eq!(rust_targets(Selection::Native, FmiVersion::V3).unwrap(), vec![("x86_64-linux", host)]);
    }

    fn slice(folders: Folders, ext: &'static str, bytes: &[u8]) -> Slice {
        Slice { folders, ext, bytes: bytes.to_vec() }
    }

    /// One slice per target: FMI 3.0 takes each as it is; FMI 2.0 leaves out the one it has no
    /// folder for and keeps the others' bytes.
    #[test]
    fn binaries_lay_the_slices_out_per_version() {
        let folders = |i: usize| TARGETS[i].folders;
        let built = Built {
            model_identifier: "M".into(),
            slices: vec![
                slice(folders(0), "so", b"x86"),
                slice(folders(1), "so", b"arm"),
                slice(folders(2), "dll", b"win"),
            ],
        };
        let paths = |version| -> Vec<(String, Vec<u8>)> {
            built.binaries(version).unwrap().into_iter().map(|b| (b.archive_path, b.bytes)).collect()
        };
        assert_eq!(
            paths(FmiVersion::V2),
            [("binaries/linux64/M.so".into(), b"x86".to_vec()), ("binaries/win64/M.dll".into(), b"win".to_vec())]
        );
        assert_eq!(
            paths(FmiVersion::V3),
            [
                ("binaries/x86_64-linux/M.so".into(), b"x86".to_vec()),
                ("binaries/aarch64-linux/M.so".into(), b"arm".to_vec()),
                ("binaries/x86_64-windows/M.dll".into(), b"win".to_vec()),
            ]
        );
    }

    /// Slices sharing an FMI 2.0 folder must be Mach-O to be merged: anything else is an error
    /// naming the folder, not a file of one slice.
    #[test]
    fn slices_sharing_a_folder_are_merged_or_refused() {
        let built = Built {
            model_identifier: "M".into(),
            slices: vec![slice(TARGETS[3].folders, "dylib", b"not"), slice(TARGETS[4].folders, "dylib", b"macho")],
        };
        let err = built.binaries(FmiVersion::V2).err().expect("not Mach-O slices merged");
        assert!(err.contains("universal dylib darwin64 of M"), "{err}");
        assert_eq!(built.binaries(FmiVersion::V3).unwrap().len(), 2);
    }

    #[test]
    fn library_files_follow_the_targets_conventions() {
        assert_eq!(library_file("aarch64-unknown-linux-gnu", "x"), ("libx.so".into(), "so"));
        assert_eq!(library_file("x86_64-pc-windows-gnu", "x"), ("x.dll".into(), "dll"));
        assert_eq!(library_file("aarch64-apple-darwin", "x"), ("libx.dylib".into(), "dylib"));
    }
}
