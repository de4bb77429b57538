//! The FMI Cross-Check results tree of an FMU (rules 4.1, §9.1.4–9.1.5):
//! `<dist>/cross-check/fmus/{2.0,3.0}/{cs,me}/<platform>/wingrock-fmu/<version>/<id>/` with the FMU,
//! `<id>_ref.csv`, `<id>_in.csv`, `<id>_ref.opt`, `ReadMe.txt` and the licence files. The
//! experiment is the model's (`Reference::cross_check`): no start values. Model Exchange states
//! a variable-step solver and looser tolerances: CVode at 1e-10 (FMPy) meets them, the values
//! read after the time events of the controller.

use std::path::{Path, PathBuf};

use wingrock_fmus::shipped::reference::Case;

use crate::{reference, Target};

/// `{Tool_Name}` of the tree.
pub const TOOL: &str = "wingrock-fmu";
/// `{Tool_Version}` of the tree.
pub const VERSION: &str = env!("CARGO_PKG_VERSION");
/// Comparison tolerances of the Model Exchange references (RelTol, AbsTol).
const ME_TOLERANCES: (f64, f64) = (1e-5, 1e-6);

fn write(path: &Path, bytes: impl AsRef<[u8]>) -> Result<(), String> {
    std::fs::write(path, bytes).map_err(|e| format!("{}: {e}", path.display()))
}

fn readme(id: &str, case: &Case, interface: &str, licences: &[PathBuf]) -> String {
    let names: Vec<_> = licences.iter().filter_map(|l| l.file_name()).map(|n| n.to_string_lossy()).collect();
    let licence = match names.is_empty() {
        true => env!("CARGO_PKG_LICENSE").to_string(),
        false => format!("{} (texts: {})", env!("CARGO_PKG_LICENSE"), names.join(", ")),
    };
    let inputs = match &case.stimuli {
        Some(s) => format!("{id}_in.csv gives the inputs {} (interpolate linearly; in Model Exchange read the outputs after the events).", s.columns.join(", ")),
        None => "The FMU has no inputs in this experiment.".into(),
    };
    format!(
        "{id} ({interface}) exported by {TOOL} {VERSION}\n\n\
         Experiment: {} (start values: the defaults of modelDescription.xml).\n\
         {inputs}\n\
         {id}_ref.csv holds the outputs {} every {} s, computed by the wingrock Rust core with the\n\
         FMU's semantics (outputs at t_k follow the inputs at t_k); {id}_ref.opt gives start, stop,\n\
         communication step and the comparison tolerances RelTol/AbsTol.\n\
         The same material and more cases (start values as SSV) are inside the FMU, in\n\
         {}/.\n\n\
         Licence: {licence}.\n",
        case.description,
        case.outputs.columns.join(", "),
        case.outputs.rows.get(1).map_or(case.step, |r| r[0]),
        reference::DIR,
    )
}

/// The licence files of the workspace root (`LICENSE*`), to copy beside each FMU.
fn licences(root: &Path) -> Vec<PathBuf> {
    let mut files: Vec<_> = std::fs::read_dir(root)
        .into_iter()
        .flatten()
        .flatten()
        .map(|e| e.path())
        .filter(|p| p.is_file() && p.file_name().is_some_and(|n| n.to_string_lossy().starts_with("LICENSE")))
        .collect();
    files.sort();
    files
}

/// Writes the tree of `t` (archive `fmu` of FMI version `fmi_version`, "2.0" or "3.0") for
/// each of `platforms`, CS and (if the FMU has it) ME; returns `<dist>/cross-check`.
pub fn write_tree(
    dist: &Path,
    fmi_version: &str,
    t: &Target,
    fmu: &Path,
    platforms: &[&str],
) -> Result<PathBuf, String> {
    let root = dist.join("cross-check");
    let (id, case, model_exchange) = (t.model_identifier, &t.cross_check, t.model_exchange);
    let workspace = Path::new(env!("CARGO_MANIFEST_DIR")).parent().expect("fmu-build sits in the workspace");
    let licences = licences(workspace);
    let interfaces: &[(&str, &str)] =
        if model_exchange { &[("cs", "Co-Simulation"), ("me", "Model Exchange")] } else { &[("cs", "Co-Simulation")] };
    for (dir, interface) in interfaces {
        for platform in platforms {
            let d = root.join("fmus").join(fmi_version).join(dir).join(platform).join(TOOL).join(VERSION).join(id);
            if d.exists() {
                std::fs::remove_dir_all(&d).map_err(|e| format!("{}: {e}", d.display()))?;
            }
            std::fs::create_dir_all(&d).map_err(|e| format!("{}: {e}", d.display()))?;
            std::fs::copy(fmu, d.join(format!("{id}.fmu"))).map_err(|e| format!("{}: {e}", fmu.display()))?;
            write(&d.join(format!("{id}_ref.csv")), case.outputs.csv())?;
            if let Some(s) = &case.stimuli {
                write(&d.join(format!("{id}_in.csv")), s.csv())?;
            }
            let opt = match *dir {
                "me" => case.ref_opt_with(0.0, ME_TOLERANCES.0, ME_TOLERANCES.1),
                _ => case.ref_opt(),
            };
            write(&d.join(format!("{id}_ref.opt")), opt)?;
            write(&d.join("ReadMe.txt"), readme(id, case, interface, &licences))?;
            for l in &licences {
                let name = l.file_name().expect("a file");
                std::fs::copy(l, d.join(name)).map_err(|e| format!("{}: {e}", l.display()))?;
            }
        }
    }
    Ok(root)
}
