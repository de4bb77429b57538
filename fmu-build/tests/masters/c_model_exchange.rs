//! The C Model Exchange master `fmu-build/tests/c/model_exchange.c` (official FMI 2.0 headers, `cc -Wall
//! -Wextra -Werror`) on the shipped plant: its own RK4 over the ME interface agrees with the core's
//! Dormand–Prince plant, the Jacobian it reads is the exact one, the open-loop large start ends
//! with terminateSimulation at the runaway limit, misuse is refused. The same source,
//! cross-compiled with MinGW-w64, drives the archive's win64 DLL under Wine and must agree with the
//! Linux run: the ME interface ships and works on both platforms that can be run here.

use crate::common;

use std::process::Command;

use common::{c, wine};
use wingrock::{plant::RUNAWAY_LIMIT, Input};

const PROGRAM: &str = "model_exchange";

/// The program's state-layout arguments NX, PHI_INDEX, P_INDEX, from the model description.
fn state_layout(fmu: &common::Unpacked) -> [String; 3] {
    let states = fmu.state_names();
    let at =
        |name: &str| states.iter().position(|s| s == name).unwrap_or_else(|| panic!("no state {name}: {states:?}"));
    [states.len(), at("phi"), at("p")].map(|n| n.to_string())
}

#[test]
fn the_state_layout_is_read_from_the_model_description() {
    let fmu = common::unpack("WingRockPlant", "c-me-states");
    let want: Vec<String> = fmi_layer::continuous_states::<wingrock_fmus::PlantFmu>()
        .map(|(_, s)| <wingrock_fmus::PlantFmu as fmi_layer::Model>::VARIABLES[s].name.to_string())
        .collect();
    assert_eq!(fmu.state_names(), want);
}

#[test]
fn hard_coded_value_references_match_the_model_description() {
    let fmu = common::unpack("WingRockPlant", "c-me-vrs");
    let mut n = 0;
    for (_, var, vr) in c::value_references(PROGRAM).iter().filter(|(m, ..)| m == "WingRockPlant") {
        assert_eq!(fmu.value_reference(var), *vr, "{var}");
        n += 1;
    }
    assert_eq!(n, 7);
}

#[test]
fn c_model_exchange_master_on_linux_and_under_wine() {
    let plant = common::unpack("WingRockPlant", "c-me-run");
    let layout = state_layout(&plant);
    let out = Command::new(c::build(PROGRAM, "c-me")).args(c::args(&plant)).args(&layout).output().unwrap();
    let (stdout, stderr) = (String::from_utf8_lossy(&out.stdout), String::from_utf8_lossy(&out.stderr));
    print!("{stdout}");
    assert!(out.status.success(), "model_exchange failed ({}):\n{stdout}\n{stderr}", out.status);
    assert!(stdout.contains("OK: 0 check(s) failed"));

    // RK4 at 1 ms over the ME interface vs the core's Dormand-Prince plant (u = 0.1 held).
    let mut core = common::core_plant(25.0, 0.2, 0.05);
    core.step(0.0, 1.0, Input::held(0.1), Input::held(0.0)).unwrap();
    let rk4 = c::tagged_numbers(&stdout, "RESULT rk4 ");
    assert!((rk4[0] - 1.0).abs() < 1e-12);
    assert!((rk4[1] - core.phi).abs() < 1e-8 && (rk4[2] - core.p).abs() < 1e-8, "{rk4:?} vs {core:?}");
    let jacobian = c::tagged_numbers(&stdout, "JACOBIAN ");
    let (df_dphi, df_dp) = (core.coefficients.df_dphi(rk4[1], rk4[2]), core.coefficients.df_dp(rk4[1], rk4[2]));
    assert!((jacobian[0] - df_dphi).abs() < 1e-12 && (jacobian[1] - df_dp).abs() < 1e-12, "{jacobian:?}");
    let terminated = c::tagged_numbers(&stdout, "TERMINATED ");
    assert!(terminated[1].abs().max(terminated[2].abs()) >= 0.999 * RUNAWAY_LIMIT, "{terminated:?}");
    assert!(stderr.contains("fmi2NewDiscreteStates: terminateSimulation"), "{stderr}");

    // The archive's win64 DLL under Wine, same source, same archive.
    let prefix = wine::Prefix::new("c-me-wine-prefix");
    let args: Vec<String> = c::win64_args(&plant).into_iter().chain(layout).collect();
    let (out, wstdout, wstderr) = prefix.run(&c::build_win64(PROGRAM, "c-me-win64"), &args);
    print!("{wstdout}");
    assert!(out.status.success(), "model_exchange.exe failed under Wine ({}):\n{wstdout}\n{wstderr}", out.status);
    assert!(wstdout.contains("OK: 0 check(s) failed"));
    for tag in ["RESULT rk4 ", "JACOBIAN ", "TERMINATED "] {
        let (w, l) = (c::tagged_numbers(&wstdout, tag), c::tagged_numbers(&stdout, tag));
        for (a, b) in w.iter().zip(&l) {
            assert!(c::rel_diff(*a, *b) <= 1e-12, "{tag}: Wine {w:?} vs Linux {l:?}");
        }
    }
    assert_eq!(
        wstdout.lines().find(|l| l.starts_with("error paths")),
        stdout.lines().find(|l| l.starts_with("error paths"))
    );
}
