//! The C Model Exchange master `tests/c/model_exchange.c` (official FMI 2.0 headers, `cc -Wall
//! -Wextra -Werror`) on the shipped plant: its own RK4 over the ME interface agrees with the core's
//! Dormand–Prince plant, the Jacobian it reads is the exact one, the open-loop large start ends
//! with terminateSimulation at the runaway limit, misuse is refused. The same source,
//! cross-compiled with MinGW-w64, drives the archive's win64 DLL under Wine and must agree with the
//! Linux run: the ME interface ships and works on both platforms that can be run here.

mod common;

use std::{path::PathBuf, process::Command};

use common::wine;
use wingrock::{plant::RUNAWAY_LIMIT, Aero, Input, Plant, PlantParams};

const C_FLAGS: [&str; 6] = ["-std=c99", "-pedantic", "-Wall", "-Wextra", "-Werror", "-O2"];
const SOURCE: &str = "tests/c/model_exchange.c";

fn build_client() -> PathBuf {
    let exe = common::scratch_dir("c-me").join("model_exchange");
    common::run_ok(
        Command::new(common::c_compiler())
            .args(C_FLAGS)
            .arg("-I")
            .arg(common::fmi2_headers_dir())
            .arg(common::workspace_root().join(SOURCE))
            .arg("-o")
            .arg(&exe)
            .args(["-ldl", "-lm"]),
    );
    exe
}

/// The win64 client with the test-only `bcryptprimitives.dll` beside it (see `c_client.rs`).
fn build_win64_client() -> PathBuf {
    let root = common::workspace_root();
    let dir = common::scratch_dir("c-me-win64");
    let exe = dir.join("model_exchange.exe");
    common::run_ok(
        wine::mingw_cc()
            .args(C_FLAGS)
            .arg("-I")
            .arg(common::fmi2_headers_dir())
            .arg(root.join(SOURCE))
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

/// The `key=value` numbers of the line starting with `tag`.
fn line(stdout: &str, tag: &str) -> Vec<f64> {
    let l = stdout.lines().find(|l| l.starts_with(tag)).unwrap_or_else(|| panic!("no {tag} line in:\n{stdout}"));
    l[tag.len()..].split_whitespace().map(|kv| kv.split_once('=').unwrap().1.parse().unwrap()).collect()
}

#[test]
fn hard_coded_value_references_match_the_model_description() {
    let src = std::fs::read_to_string(common::workspace_root().join(SOURCE)).unwrap();
    let fmu = common::unpack("WingRockPlant", "c-me-vrs");
    let mut n = 0;
    for l in src.lines() {
        if let ["#define", name, vr, "/*", var, "*/"] = l.split_whitespace().collect::<Vec<_>>()[..] {
            if let (true, Some(("WingRockPlant", var))) = (name.starts_with("VR_"), var.split_once('.')) {
                assert_eq!(fmu.value_reference(var), vr.trim_end_matches('u').parse::<u32>().unwrap(), "{var}");
                n += 1;
            }
        }
    }
    assert_eq!(n, 7);
}

#[test]
fn c_model_exchange_master_on_linux_and_under_wine() {
    let plant = common::unpack("WingRockPlant", "c-me-run");
    let args = [plant.library.display().to_string(), plant.guid(), plant.resources_uri.clone()];
    let out = Command::new(build_client()).args(&args).output().unwrap();
    let (stdout, stderr) = (String::from_utf8_lossy(&out.stdout), String::from_utf8_lossy(&out.stderr));
    print!("{stdout}");
    assert!(out.status.success(), "model_exchange failed ({}):\n{stdout}\n{stderr}", out.status);
    assert!(stdout.contains("OK: 0 check(s) failed"));

    // RK4 at 1 ms over the ME interface vs the core's Dormand-Prince plant (u = 0.1 held).
    let mut core = Plant::new(&PlantParams {
        aero: Aero { alpha: 25.0, ..Aero::default() },
        phi0: 0.2,
        p0: 0.05,
        ..PlantParams::default()
    })
    .unwrap();
    core.step(0.0, 1.0, Input::held(0.1), Input::held(0.0)).unwrap();
    let rk4 = line(&stdout, "RESULT rk4 ");
    assert!((rk4[0] - 1.0).abs() < 1e-12);
    assert!((rk4[1] - core.phi).abs() < 1e-8 && (rk4[2] - core.p).abs() < 1e-8, "{rk4:?} vs {core:?}");
    let jacobian = line(&stdout, "JACOBIAN ");
    let (df_dphi, df_dp) = (core.coefficients.df_dphi(rk4[1], rk4[2]), core.coefficients.df_dp(rk4[1], rk4[2]));
    assert!((jacobian[0] - df_dphi).abs() < 1e-12 && (jacobian[1] - df_dp).abs() < 1e-12, "{jacobian:?}");
    let terminated = line(&stdout, "TERMINATED ");
    assert!(terminated[1].abs().max(terminated[2].abs()) >= 0.999 * RUNAWAY_LIMIT, "{terminated:?}");
    assert!(stderr.contains("fmi2NewDiscreteStates: terminateSimulation"), "{stderr}");

    // The archive's win64 DLL under Wine, same source, same archive.
    let win_args =
        [wine::windows_path(&plant.binary("win64")), plant.guid(), wine::file_uri(&plant.dir.join("resources"))];
    let prefix = wine::Prefix::new("c-me-wine-prefix");
    let (out, wstdout, wstderr) = prefix.run(&build_win64_client(), &win_args);
    print!("{wstdout}");
    assert!(out.status.success(), "model_exchange.exe failed under Wine ({}):\n{wstdout}\n{wstderr}", out.status);
    assert!(wstdout.contains("OK: 0 check(s) failed"));
    for tag in ["RESULT rk4 ", "JACOBIAN ", "TERMINATED "] {
        let (w, l) = (line(&wstdout, tag), line(&stdout, tag));
        for (a, b) in w.iter().zip(&l) {
            let rel = if a == b { 0.0 } else { (a - b).abs() / a.abs().max(b.abs()) };
            assert!(rel <= 1e-12, "{tag}: Wine {w:?} vs Linux {l:?}");
        }
    }
    assert_eq!(
        wstdout.lines().find(|l| l.starts_with("error paths")),
        stdout.lines().find(|l| l.starts_with("error paths"))
    );
}
