//! The FMI-LS-REF reference material of an unpacked archive (`extra/org.fmi-standard.fmi-ls-ref/`):
//! each case's start values (`.ssv`), stimuli (`_in.csv`), reference outputs (`_ref.csv`) and
//! `_ref.opt`, read as plain text.

use std::path::{Path, PathBuf};

use super::Unpacked;

/// Folder of the reference material inside an archive.
pub const DIR: &str = "extra/org.fmi-standard.fmi-ls-ref";

/// A CSV of the material: column names (without `time`) and rows (time first).
pub struct Csv {
    pub names: Vec<String>,
    pub rows: Vec<Vec<f64>>,
}

/// One case of the material.
pub struct Case {
    pub name: String,
    /// `(parameter, value)` of the `.ssv`, none without one.
    pub start_values: Vec<(String, f64)>,
    pub stimuli: Option<Csv>,
    pub reference: Csv,
    /// `_ref.opt` as `(key, value)`: StopTime, StepSize, RelTol, AbsTol, ...
    pub opt: Vec<(String, f64)>,
}

impl Case {
    /// The `_ref.opt` value of `key`; panics if the file has none.
    pub fn opt(&self, key: &str) -> f64 {
        self.opt.iter().find(|(k, _)| k == key).unwrap_or_else(|| panic!("{}: no {key} in _ref.opt", self.name)).1
    }
}

/// Reads a Cross-Check CSV: quoted names, `time` first.
pub fn read_csv(path: &Path) -> Csv {
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let mut lines = text.lines();
    let header = lines.next().expect("a header line");
    let names = header.split(',').skip(1).map(|n| n.trim_matches('"').to_string()).collect();
    let rows = lines.map(|l| l.split(',').map(|v| v.parse().expect("a number")).collect()).collect();
    Csv { names, rows }
}

/// The `<ssv:Parameter name="..."><ssv:Real value="..."/>` pairs of an SSV file.
fn read_ssv(path: &Path) -> Vec<(String, f64)> {
    let text = std::fs::read_to_string(path).unwrap();
    let quoted =
        |s: &str, key: &str| s.split_once(&format!("{key}=\"")).map(|(_, r)| r.split('"').next().unwrap().to_string());
    text.split("<ssv:Parameter ")
        .skip(1)
        .map(|p| (quoted(p, "name").unwrap(), quoted(p, "value").unwrap().parse().unwrap()))
        .collect()
}

/// Every case of `fmu`'s material, in the order of the case folders' names.
pub fn cases(fmu: &Unpacked) -> Vec<Case> {
    let root = fmu.dir.join(DIR);
    let mut dirs: Vec<PathBuf> =
        std::fs::read_dir(&root).unwrap().map(|e| e.unwrap().path()).filter(|p| p.is_dir()).collect();
    dirs.sort();
    dirs.iter().map(|d| case(d)).collect()
}

/// The case in folder `dir` (its files are named after the folder).
fn case(dir: &Path) -> Case {
    let name = dir.file_name().unwrap().to_string_lossy().into_owned();
    let file = |suffix: &str| dir.join(format!("{name}{suffix}"));
    let opt = std::fs::read_to_string(file("_ref.opt")).unwrap();
    Case {
        start_values: if file(".ssv").exists() { read_ssv(&file(".ssv")) } else { Vec::new() },
        stimuli: file("_in.csv").exists().then(|| read_csv(&file("_in.csv"))),
        reference: read_csv(&file("_ref.csv")),
        opt: opt
            .lines()
            .map(|l| l.split_once(',').unwrap())
            .map(|(k, v)| (k.trim().to_string(), v.trim().parse().unwrap()))
            .collect(),
        name,
    }
}
