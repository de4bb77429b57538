//! The C master `tests/c/closed_loop.c`, compiled with `cc -Wall -Wextra -Werror` against the
//! official FMI 2.0 headers, loads the shipped libraries, runs the closed loop in both orderings
//! and the error paths; its Gauss–Seidel result must equal the core's loop.

mod common;

use std::{path::PathBuf, process::Command};

use wingrock::{
    sim::{simulate, Grid},
    Aero, ControllerParams, PlantParams,
};

/// Compiles the C client once per test process.
fn build_client() -> PathBuf {
    let root = common::workspace_root();
    let exe = common::scratch_dir("c-client").join("closed_loop");
    common::run_ok(
        Command::new(common::c_compiler())
            .args(["-std=c99", "-pedantic", "-Wall", "-Wextra", "-Werror", "-O2"])
            .arg("-I")
            .arg(common::fmi2_headers_dir())
            .arg(root.join("tests/c/closed_loop.c"))
            .arg("-o")
            .arg(&exe)
            .args(["-ldl", "-lm"]),
    );
    exe
}

/// `PLANT_SO PLANT_GUID PLANT_RESOURCES CONTROLLER_SO CONTROLLER_GUID CONTROLLER_RESOURCES`.
fn client_args(plant: &common::Unpacked, ctrl: &common::Unpacked) -> Vec<String> {
    [plant, ctrl].iter().flat_map(|f| [f.library.display().to_string(), f.guid(), f.resources_uri.clone()]).collect()
}

/// The `#define VR_... <n>u /* <Model>.<variable> */` lines of the C source.
fn c_value_references() -> Vec<(String, String, u32)> {
    let src = std::fs::read_to_string(common::workspace_root().join("tests/c/closed_loop.c")).unwrap();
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

#[test]
fn hard_coded_value_references_match_the_model_descriptions() {
    let vrs = c_value_references();
    assert!(vrs.len() >= 10, "found only {} VR_ defines in closed_loop.c", vrs.len());
    for id in common::MODELS {
        let fmu = common::unpack(id, "c-vrs");
        for (_, var, vr) in vrs.iter().filter(|(m, ..)| m == id) {
            assert_eq!(fmu.value_reference(var), *vr, "closed_loop.c: VR of {id}.{var}");
        }
    }
}

/// Parses `RESULT <ordering> t=.. phi=.. p=.. u=.. e1=..`.
fn result(stdout: &str, ordering: &str) -> [f64; 5] {
    let line = stdout
        .lines()
        .find(|l| l.starts_with(&format!("RESULT {ordering} ")))
        .unwrap_or_else(|| panic!("no RESULT {ordering} line in:\n{stdout}"));
    let v: Vec<f64> =
        line.split_whitespace().skip(2).map(|kv| kv.split_once('=').unwrap().1.parse().unwrap()).collect();
    v.try_into().unwrap()
}

#[test]
fn c_client_runs_both_orderings_and_the_error_paths() {
    let exe = build_client();
    let (plant, ctrl) = (common::unpack("WingRockPlant", "c-run"), common::unpack("WingRockController", "c-run"));
    let out = Command::new(&exe).args(client_args(&plant, &ctrl)).output().unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    print!("{stdout}");
    assert!(
        out.status.success(),
        "closed_loop failed ({}):\n{stdout}\n{}",
        out.status,
        String::from_utf8_lossy(&out.stderr)
    );

    // Same large case, same clock (t += h): the C Gauss–Seidel run is the core's loop.
    let params =
        PlantParams { aero: Aero { alpha: 25.0, ..Aero::default() }, phi0: 1.8, p0: 1.0, ..PlantParams::default() };
    let core = simulate(&params, &ControllerParams::default(), Grid { step: 1e-3, stop: 1.0 }).unwrap();
    let last = core.last().unwrap();
    let [t, phi, p, u, e1] = result(&stdout, "gauss-seidel");
    assert!((t - last.t).abs() <= 1e-12, "C run ends at {t}, core at {}", last.t);
    for (what, c, r) in [("phi", phi, last.phi), ("p", p, last.p), ("u", u, last.u), ("e1", e1, last.e1)] {
        assert!((c - r).abs() <= 1e-12, "C Gauss-Seidel {what}(1 s) = {c}, core {r}");
    }
    let jacobi = result(&stdout, "jacobi");
    println!("C client final e1: Gauss-Seidel {e1:.3e}, Jacobi {:.3e}", jacobi[4]);
}

/// The harness notices a failing client: with the GUIDs swapped instantiation fails.
#[test]
fn c_client_fails_on_a_wrong_guid() {
    let exe = build_client();
    let (plant, ctrl) = (common::unpack("WingRockPlant", "c-guid"), common::unpack("WingRockController", "c-guid"));
    let mut args = client_args(&plant, &ctrl);
    args.swap(1, 4);
    let out = Command::new(&exe).args(&args).output().unwrap();
    assert!(!out.status.success(), "closed_loop succeeded with swapped GUIDs");
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(stderr.contains("GUID"), "no GUID complaint logged:\n{stderr}");
}
