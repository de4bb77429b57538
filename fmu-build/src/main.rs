//! `cargo run --release -p fmu-build [-- --dist DIR]`: builds both cdylibs in release mode,
//! regenerates `modelDescription/*.xml` from the variable tables and writes `<DIR>/<id>.fmu`
//! and `<DIR>/WingRockClosedLoop.ssp` (default `dist/`).

mod docs;
mod package;
mod ssp;

use std::{
    path::{Path, PathBuf},
    process::{Command, ExitCode},
};

use fmi2_export::{model_description, validate_table, Model};
use wingrock_fmus::{ControllerFmu, PlantFmu, GENERATION_DATE};

/// One FMU to build: its cargo package (cdylib) and its model.
struct Target {
    package: &'static str,
    library: &'static str,
    model_identifier: &'static str,
    xml: String,
    documentation: String,
}

fn target<M: Model>(package: &'static str, library: &'static str) -> Result<Target, String> {
    validate_table::<M>().map_err(|e| format!("{}: {e}", M::MODEL_IDENTIFIER))?;
    Ok(Target {
        package,
        library,
        model_identifier: M::MODEL_IDENTIFIER,
        xml: model_description::<M>(GENERATION_DATE),
        documentation: docs::index_html::<M>(),
    })
}

fn workspace_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).parent().expect("fmu-build sits in the workspace").to_path_buf()
}

fn cargo_build(root: &Path, packages: &[&str]) -> Result<PathBuf, String> {
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    let mut cmd = Command::new(cargo);
    cmd.current_dir(root).args(["build", "--release"]);
    for p in packages {
        cmd.args(["-p", p]);
    }
    let status = cmd.status().map_err(|e| format!("cannot run cargo: {e}"))?;
    if !status.success() {
        return Err(format!("cargo build failed ({status})"));
    }
    let target_dir = std::env::var_os("CARGO_TARGET_DIR").map(PathBuf::from).unwrap_or_else(|| root.join("target"));
    let target_dir = if target_dir.is_absolute() { target_dir } else { root.join(target_dir) };
    Ok(target_dir.join("release"))
}

/// The output folder: `--dist DIR`, else `dist/` in the workspace.
fn dist_dir(root: &Path) -> Result<PathBuf, String> {
    let mut args = std::env::args().skip(1);
    match (args.next().as_deref(), args.next(), args.next()) {
        (None, ..) => Ok(root.join("dist")),
        (Some("--dist"), Some(dir), None) => Ok(PathBuf::from(dir)),
        _ => Err("usage: fmu-build [--dist DIR]".into()),
    }
}

fn run() -> Result<(), String> {
    let root = workspace_root();
    let dist = dist_dir(&root)?;
    let targets = [
        target::<PlantFmu>("wingrock-plant-fmu", "wingrock_plant_fmu")?,
        target::<ControllerFmu>("wingrock-controller-fmu", "wingrock_controller_fmu")?,
    ];
    let release = cargo_build(&root, &targets.iter().map(|t| t.package).collect::<Vec<_>>())?;
    std::fs::create_dir_all(&dist).map_err(|e| format!("{}: {e}", dist.display()))?;
    for t in &targets {
        let xml_path = root.join("modelDescription").join(format!("{}.xml", t.model_identifier));
        std::fs::write(&xml_path, &t.xml).map_err(|e| format!("{}: {e}", xml_path.display()))?;
        let library = release.join(package::library_file_name(t.library));
        let fmu = dist.join(format!("{}.fmu", t.model_identifier));
        package::write_fmu(&fmu, t.model_identifier, &t.xml, &library, &t.documentation)?;
        println!("wrote {}", fmu.display());
    }
    let ssp = dist.join(format!("{}.ssp", ssp::NAME));
    let fmu = |t: &Target| dist.join(format!("{}.fmu", t.model_identifier));
    ssp::write_ssp(&ssp, &fmu(&targets[0]), &fmu(&targets[1]))?;
    println!("wrote {}", ssp.display());
    Ok(())
}

fn main() -> ExitCode {
    match run() {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("fmu-build: {e}");
            ExitCode::FAILURE
        }
    }
}
