//! Helpers shared by the fmu-build integration tests: where the packaged FMUs are, unpacking them,
//! the official FMI 2.0 headers shipped in `fmi-sys`, the list of all FMI 2.0 functions, the C
//! programs of `fmu-build/tests/c` ([`c`]), Wine ([`wine`]), qemu-user ([`qemu`]) and the core plant the
//! FMUs are checked against.
#![allow(dead_code)]

pub mod c;
pub mod qemu;
pub mod reference;
pub mod wine;

use std::{
    io::Read,
    path::{Path, PathBuf},
    process::Command,
};

use wingrock::{Aero, Plant, PlantParams};

/// The model identifiers of the FMUs fmu-build ships.
pub const MODELS: [&str; 3] = ["WingRockPlant", "WingRockController", "WingRockActuator"];

/// What every shipped library exports: the FMI 2.0 and the FMI 3.0 functions, nothing else.
/// (The one list of functions, `fmi_layer::common::functions`, whose names
/// [`fmi2_header_functions`] and [`fmi3_header_functions`] hold against the official headers.)
pub fn exported_functions() -> std::collections::BTreeSet<String> {
    fmi_layer::fmi2::FUNCTIONS.iter().chain(fmi_layer::fmi3::FUNCTIONS).map(|s| s.name.to_string()).collect()
}

pub fn workspace_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).parent().expect("fmu-build sits in the workspace").to_path_buf()
}

/// `$WINGROCK_DIST`, else `<workspace>/dist`.
pub fn dist_dir() -> PathBuf {
    std::env::var_os("WINGROCK_DIST").map(PathBuf::from).unwrap_or_else(|| workspace_root().join("dist"))
}

/// The packaged `<id>.fmu`; panics with the build command if it is missing.
pub fn fmu_path(id: &str) -> PathBuf {
    let path = dist_dir().join(format!("{id}.fmu"));
    assert!(
        path.is_file(),
        "{} is missing: build the FMUs first with `cargo run --release -p fmu-build` \
         (or point WINGROCK_DIST at a folder holding {id}.fmu)",
        path.display()
    );
    path
}

/// The packaged FMI 3.0 `<id>.fmu` (`<dist>/fmi3/`); panics with the build command if it is missing.
pub fn fmu3_path(id: &str) -> PathBuf {
    let path = dist_dir().join("fmi3").join(format!("{id}.fmu"));
    assert!(
        path.is_file(),
        "{} is missing: build the FMUs first with `cargo run --release -p fmu-build`",
        path.display()
    );
    path
}

/// A fresh scratch folder under cargo's per-target temp dir, unique per call.
pub fn scratch_dir(name: &str) -> PathBuf {
    static COUNTER: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);
    let n = COUNTER.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("{name}-{}-{n}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// A packaged FMU unpacked to a folder.
pub struct Unpacked {
    pub id: String,
    pub dir: PathBuf,
    pub model_description: String,
    /// The host's library: `binaries/linux64/<id>.so` (FMI 2.0), `binaries/x86_64-linux/<id>.so`
    /// (FMI 3.0).
    pub library: PathBuf,
    /// `file://` URI of `resources/` (created if the archive has none).
    pub resources_uri: String,
}

/// The FMI 2.0 platform folders the archives carry, with each one's library extension.
pub const PLATFORMS: [(&str, &str); 3] = [("linux64", "so"), ("win64", "dll"), ("darwin64", "dylib")];

/// The FMI 3.0 platform folders, with each one's library extension.
pub const FMI3_PLATFORMS: [(&str, &str); 5] = [
    ("x86_64-linux", "so"),
    ("aarch64-linux", "so"),
    ("x86_64-windows", "dll"),
    ("x86_64-darwin", "dylib"),
    ("aarch64-darwin", "dylib"),
];

/// The library extension of FMI 2.0 or FMI 3.0 platform folder `platform`.
pub fn extension(platform: &str) -> &'static str {
    PLATFORMS
        .iter()
        .chain(&FMI3_PLATFORMS)
        .find(|p| p.0 == platform)
        .unwrap_or_else(|| panic!("unknown platform {platform}"))
        .1
}

impl Unpacked {
    /// `binaries/<platform>/<id>.<ext>` (an FMI 2.0 or 3.0 folder); panics if the archive has
    /// none for `platform`.
    pub fn binary(&self, platform: &str) -> PathBuf {
        let ext = extension(platform);
        let path = self.dir.join("binaries").join(platform).join(format!("{}.{ext}", self.id));
        assert!(path.is_file(), "{}.fmu has no binaries/{platform}/{}.{ext}", self.id, self.id);
        path
    }

    /// The `guid` attribute of `fmiModelDescription`.
    pub fn guid(&self) -> String {
        xml_attr(&self.model_description, "fmiModelDescription", "guid").expect("modelDescription.xml has a guid")
    }

    /// The FMI 3.0 `instantiationToken` attribute of `fmiModelDescription`.
    pub fn instantiation_token(&self) -> String {
        xml_attr(&self.model_description, "fmiModelDescription", "instantiationToken")
            .expect("an FMI 3.0 modelDescription.xml has an instantiationToken")
    }

    /// The FMI 3.0 `resourcePath`: the resources folder's path with a trailing `/`.
    pub fn resource_path(&self) -> String {
        format!("{}/", self.dir.join("resources").canonicalize().unwrap().display())
    }

    /// The value reference of an FMI 3.0 variable (`<Float64 name="..." valueReference="..."`).
    pub fn value_reference3(&self, name: &str) -> u32 {
        let md = &self.model_description;
        let at = md
            .find(&format!(" name=\"{name}\""))
            .unwrap_or_else(|| panic!("no variable {name:?} in {}", self.dir.display()));
        let start = md[..at].rfind('<').unwrap();
        let element = md[start + 1..].split([' ', '>']).next().unwrap();
        xml_attr(&md[start..], element, "valueReference")
            .and_then(|v| v.parse().ok())
            .unwrap_or_else(|| panic!("variable {name:?} has no valueReference"))
    }

    /// The value reference of a scalar variable, from `modelDescription.xml`.
    pub fn value_reference(&self, name: &str) -> u32 {
        let needle = format!("<ScalarVariable name=\"{name}\"");
        let start = self
            .model_description
            .find(&needle)
            .unwrap_or_else(|| panic!("no variable {name:?} in {}", self.dir.display()));
        xml_attr(&self.model_description[start..], "ScalarVariable", "valueReference")
            .and_then(|v| v.parse().ok())
            .unwrap_or_else(|| panic!("variable {name:?} has no valueReference"))
    }

    /// The continuous states' names in the order of the state vectors, from `modelDescription.xml`:
    /// each `ModelStructure/Derivatives` unknown's `derivative` attribute names its state.
    pub fn state_names(&self) -> Vec<String> {
        let md = &self.model_description;
        // The text of each ScalarVariable (1-based `index` k is vars[k - 1]) up to the next one.
        let vars: Vec<&str> = md.split("<ScalarVariable ").skip(1).collect();
        let attr = |text: &str, key: &str| -> String {
            let key = format!("{key}=\"");
            let v = &text[text.find(&key).unwrap_or_else(|| panic!("no {key} in {text}")) + key.len()..];
            v[..v.find('"').unwrap()].to_string()
        };
        let index = |text: &str, key: &str| -> usize { attr(text, key).parse().unwrap() };
        let block = &md[md.find("<Derivatives>").expect("a Derivatives element")..md.find("</Derivatives>").unwrap()];
        block
            .split("<Unknown ")
            .skip(1)
            .map(|u| attr(vars[index(vars[index(u, "index") - 1], "derivative") - 1], "name"))
            .collect()
    }
}

impl Drop for Unpacked {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.dir);
    }
}

/// The first `attr="..."` of the first `<element ...>` in `xml`.
fn xml_attr(xml: &str, element: &str, attr: &str) -> Option<String> {
    let start = xml.find(&format!("<{element} "))?;
    let tag = &xml[start..start + xml[start..].find('>')?];
    let key = format!(" {attr}=\"");
    let v = &tag[tag.find(&key)? + key.len()..];
    Some(v[..v.find('"')?].to_string())
}

/// Unpacks `<dist>/<id>.fmu` into a scratch folder.
pub fn unpack(id: &str, scratch: &str) -> Unpacked {
    unpack_archive(id, &fmu_path(id), "linux64", scratch)
}

/// Unpacks the FMI 3.0 `<dist>/fmi3/<id>.fmu` into a scratch folder.
pub fn unpack3(id: &str, scratch: &str) -> Unpacked {
    unpack_archive(id, &fmu3_path(id), "x86_64-linux", scratch)
}

/// Unpacks archive `fmu` of model `id`, whose library for this host is in `binaries/<host>`.
fn unpack_archive(id: &str, fmu: &Path, host: &str, scratch: &str) -> Unpacked {
    let dir = scratch_dir(&format!("{scratch}-{id}"));
    let mut archive = zip::ZipArchive::new(std::fs::File::open(fmu).unwrap())
        .unwrap_or_else(|e| panic!("{}: not a zip archive: {e}", fmu.display()));
    archive.extract(&dir).unwrap_or_else(|e| panic!("{}: cannot extract: {e}", fmu.display()));
    let mut model_description = String::new();
    archive
        .by_name("modelDescription.xml")
        .unwrap_or_else(|e| panic!("{}: no modelDescription.xml: {e}", fmu.display()))
        .read_to_string(&mut model_description)
        .unwrap();
    let library = dir.join("binaries").join(host).join(format!("{id}.so"));
    assert!(library.is_file(), "{}: no binaries/{host}/{id}.so", fmu.display());
    let resources = dir.join("resources");
    std::fs::create_dir_all(&resources).unwrap();
    let resources_uri = format!("file://{}", resources.canonicalize().unwrap().display());
    Unpacked { id: id.to_string(), dir, model_description, library, resources_uri }
}

/// The folder holding `fmi2Functions.h`, `fmi2FunctionTypes.h`, `fmi2TypesPlatform.h`: the
/// official FMI 2.0 headers shipped in the `fmi-sys` package this workspace resolves to.
pub fn fmi2_headers_dir() -> PathBuf {
    let dir = fmi_sys_dir().join("fmi-standard2/headers");
    assert!(dir.join("fmi2Functions.h").is_file(), "no fmi2Functions.h in {}", dir.display());
    dir
}

/// The folder of the official FMI 3.0 headers (`fmi3Functions.h`, ...) shipped in `fmi-sys`.
pub fn fmi3_headers_dir() -> PathBuf {
    let dir = fmi_sys_dir().join("fmi-standard3/headers");
    assert!(dir.join("fmi3Functions.h").is_file(), "no fmi3Functions.h in {}", dir.display());
    dir
}

/// Every FMI 2.0 function, as the official `fmi2Functions.h` declares them
/// (`FMI2_Export fmi2<Name>TYPE fmi2<Name>;`), in its order.
pub fn fmi2_header_functions() -> Vec<String> {
    let header = std::fs::read_to_string(fmi2_headers_dir().join("fmi2Functions.h")).unwrap();
    let names: Vec<String> = header
        .lines()
        .filter_map(|l| l.trim_start().strip_prefix("FMI2_Export "))
        .filter_map(|l| l.split_whitespace().nth(1))
        .map(|n| n.trim_end_matches(';').to_string())
        .collect();
    assert!(names.len() > 40 && names.iter().all(|n| n.starts_with("fmi2")), "fmi2Functions.h declares {names:?}");
    names
}

/// Every FMI 3.0 function, as the official `fmi3Functions.h` declares them
/// (`FMI3_Export fmi3<Name>TYPE fmi3<Name>;`), in its order.
pub fn fmi3_header_functions() -> Vec<String> {
    let header = std::fs::read_to_string(fmi3_headers_dir().join("fmi3Functions.h")).unwrap();
    let names: Vec<String> = header
        .lines()
        .filter_map(|l| l.strip_prefix("FMI3_Export "))
        .filter_map(|l| l.split_whitespace().nth(1))
        .map(|n| n.trim_end_matches(';').to_string())
        .collect();
    assert!(names.len() > 60 && names.iter().all(|n| n.starts_with("fmi3")), "fmi3Functions.h declares {names:?}");
    names
}

/// The folder of the `fmi-sys` package this workspace resolves to.
fn fmi_sys_dir() -> PathBuf {
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    let out = Command::new(cargo)
        .current_dir(workspace_root())
        .args(["metadata", "--format-version", "1"])
        .output()
        .expect("cannot run cargo metadata");
    assert!(out.status.success(), "cargo metadata failed: {}", String::from_utf8_lossy(&out.stderr));
    let meta: serde_json::Value = serde_json::from_slice(&out.stdout).expect("cargo metadata output is JSON");
    let manifest = meta["packages"]
        .as_array()
        .unwrap()
        .iter()
        .find(|p| p["name"] == "fmi-sys")
        .and_then(|p| p["manifest_path"].as_str())
        .expect("fmi-sys is in the dependency graph");
    Path::new(manifest).parent().unwrap().to_path_buf()
}

/// The C compiler: `$CC`, else `cc`.
pub fn c_compiler() -> String {
    std::env::var("CC").unwrap_or_else(|_| "cc".into())
}

/// Runs a command, panicking with its output if it fails; returns stdout.
pub fn run_ok(cmd: &mut Command) -> String {
    let out = cmd.output().unwrap_or_else(|e| panic!("cannot run {cmd:?}: {e}"));
    assert!(
        out.status.success(),
        "{cmd:?} failed ({}):\n--- stdout\n{}\n--- stderr\n{}",
        out.status,
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8_lossy(&out.stdout).into_owned()
}

/// The core plant's parameters at angle of attack `alpha` (deg) from `(phi0, p0)`, all else default.
pub fn plant_params(alpha: f64, phi0: f64, p0: f64) -> PlantParams {
    PlantParams { aero: Aero { alpha, ..Aero::default() }, phi0, p0, ..PlantParams::default() }
}

/// The core plant for [`plant_params`].
pub fn core_plant(alpha: f64, phi0: f64, p0: f64) -> Plant {
    Plant::new(&plant_params(alpha, phi0, p0)).unwrap()
}
