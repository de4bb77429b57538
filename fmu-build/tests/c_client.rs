//! The C master `tests/c/closed_loop.c`, compiled with `cc -Wall -Wextra -Werror` against the
//! official FMI 2.0 headers, loads the shipped libraries, runs the closed loop in both orderings
//! and the error paths; its Gauss–Seidel result must equal the core's loop. The same source,
//! cross-compiled with MinGW-w64, runs the archives' win64 DLLs under Wine and must agree with the
//! Linux run.

mod common;

use std::{
    path::{Path, PathBuf},
    process::Command,
    time::Instant,
};

use common::wine;

use wingrock::{
    sim::{simulate, Grid},
    Aero, ControllerParams, PlantParams,
};

/// The flags of every C compile here, native and MinGW-w64.
const C_FLAGS: [&str; 6] = ["-std=c99", "-pedantic", "-Wall", "-Wextra", "-Werror", "-O2"];

/// Compiles the C client (once per test that needs it).
fn build_client() -> PathBuf {
    let root = common::workspace_root();
    let exe = common::scratch_dir("c-client").join("closed_loop");
    common::run_ok(
        Command::new(common::c_compiler())
            .args(C_FLAGS)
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

/// The client cross-compiled for win64 (`closed_loop.exe`), with the test-only
/// `bcryptprimitives.dll` from `tests/c/bcryptprimitives.c` beside it: Wine 8 has none, and the
/// application folder comes first in the DLL search order. The archives' DLLs stay untouched.
fn build_win64_client() -> PathBuf {
    let root = common::workspace_root();
    let dir = common::scratch_dir("c-client-win64");
    let exe = dir.join("closed_loop.exe");
    common::run_ok(
        wine::mingw_cc()
            .args(C_FLAGS)
            .arg("-I")
            .arg(common::fmi2_headers_dir())
            .arg(root.join("tests/c/closed_loop.c"))
            .arg("-o")
            .arg(&exe),
    );
    common::run_ok(
        wine::mingw_cc()
            .args(C_FLAGS)
            .arg("-shared")
            .arg(root.join("tests/c/bcryptprimitives.c"))
            .arg("-o")
            .arg(dir.join("bcryptprimitives.dll"))
            .arg("-lbcrypt"),
    );
    exe
}

/// [`client_args`] for the win64 client: the archives' `binaries/win64` DLLs and `file:///Z:/...`
/// resource URIs, as Wine sees the Linux paths.
fn win64_client_args(plant: &common::Unpacked, ctrl: &common::Unpacked) -> Vec<String> {
    [plant, ctrl]
        .iter()
        .flat_map(|f| [wine::windows_path(&f.binary("win64")), f.guid(), wine::file_uri(&f.dir.join("resources"))])
        .collect()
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

/// The lines the FMUs' logger calls printed (`  [instance|category|status] message`).
fn logged(stderr: &str) -> Vec<&str> {
    stderr.lines().filter(|l| l.starts_with("  [")).collect()
}

/// The `error paths: ...` summary line.
fn error_paths_line(stdout: &str) -> &str {
    stdout
        .lines()
        .find(|l| l.starts_with("error paths:"))
        .unwrap_or_else(|| panic!("no error paths line in:\n{stdout}"))
}

/// The archives' win64 DLLs under Wine: the cross-compiled client runs both orderings and every
/// error path, and agrees with the Linux run of the same source on the same archives' `.so` to
/// 1e-12 relative (msvcrt's libm is not glibc's, so the last digits may differ).
#[test]
fn win64_dlls_under_wine_agree_with_linux() {
    const REL_TOL: f64 = 1e-12;
    let start = Instant::now();
    let (plant, ctrl) = (common::unpack("WingRockPlant", "c-wine"), common::unpack("WingRockController", "c-wine"));
    let win_args = win64_client_args(&plant, &ctrl);
    let exe = build_win64_client();

    let linux = Command::new(build_client()).args(client_args(&plant, &ctrl)).output().unwrap();
    let (linux_out, linux_err) = (String::from_utf8_lossy(&linux.stdout), String::from_utf8_lossy(&linux.stderr));
    assert!(linux.status.success(), "Linux closed_loop failed ({}):\n{linux_out}\n{linux_err}", linux.status);

    let prefix = wine::Prefix::new("c-wine-prefix");
    let boot = prefix.boot_time;
    let run_start = Instant::now();
    let (out, stdout, stderr) = prefix.run(&exe, &win_args);
    let run_time = run_start.elapsed();
    print!("{stdout}");
    assert!(out.status.success(), "closed_loop.exe failed under Wine ({}):\n{stdout}\n{stderr}", out.status);
    assert!(stdout.contains("OK: 0 check(s) failed"), "no OK line from the Wine run:\n{stdout}");

    // Every error path refused the call and logged the same reason as on Linux.
    assert_eq!(error_paths_line(&stdout), error_paths_line(&linux_out), "error paths, Wine vs Linux");
    assert_eq!(logged(&stderr), logged(&linux_err), "logged messages, Wine vs Linux");
    assert!(!stderr.contains("resources unavailable"), "the Z: resource URIs were refused:\n{stderr}");

    let names = ["t", "phi", "p", "u", "e1"];
    for ordering in ["gauss-seidel", "jacobi"] {
        let (w, l) = (result(&stdout, ordering), result(&linux_out, ordering));
        let rel: Vec<f64> =
            w.iter().zip(&l).map(|(w, l)| if w == l { 0.0 } else { (w - l).abs() / l.abs().max(w.abs()) }).collect();
        let shown: Vec<String> = names.iter().zip(&rel).map(|(n, r)| format!("{n} {r:.1e}")).collect();
        println!("Wine vs Linux, {ordering}: relative difference {}", shown.join(", "));
        for ((n, r), (w, l)) in names.iter().zip(&rel).zip(w.iter().zip(&l)) {
            assert!(*r <= REL_TOL, "{ordering} {n}(1 s): Wine {w}, Linux {l}, relative difference {r:.2e}");
        }
    }

    // The harness sees a failing client under Wine too: swapped GUIDs make instantiation fail.
    let mut swapped = win_args.clone();
    swapped.swap(1, 4);
    let (out, _, stderr) = prefix.run(&exe, &swapped);
    assert!(!out.status.success(), "closed_loop.exe succeeded under Wine with swapped GUIDs");
    assert!(stderr.contains("GUID"), "no GUID complaint logged under Wine:\n{stderr}");

    drop(prefix);
    println!(
        "Wine: prefix boot {:.1} s, client run {:.2} s, whole test {:.1} s",
        boot.as_secs_f64(),
        run_time.as_secs_f64(),
        start.elapsed().as_secs_f64()
    );
}

/// A missing Wine is a failure that names the set-up command, not a skip.
#[test]
fn missing_wine_fails_naming_the_setup_command() {
    let err = wine::loader_from(Some("/nonexistent/wine64".into())).unwrap_err();
    assert!(err.contains("scripts/setup.sh --tests") && err.contains("/nonexistent/wine64"), "{err}");
    let not_executable = Path::new(env!("CARGO_MANIFEST_DIR")).join("Cargo.toml");
    assert!(wine::loader_from(Some(not_executable.into())).is_err(), "a plain file passed as the Wine loader");
}
