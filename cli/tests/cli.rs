//! The `wingrock` command: CSVs match the library, flags from the declarations, errors name
//! their parameter; every FMU parameter has a flag of the same name.

use std::process::Command;

use fmi2_export::{Causality, Model};
use wingrock::{
    sim::{simulate, Grid},
    ControllerParams, PlantParams,
};
use wingrock_fmus::{ControllerFmu, PlantFmu};

fn wingrock(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_wingrock")).args(args).output().unwrap()
}

#[test]
fn writes_the_spec_csv_and_matches_the_library() {
    let dir = std::env::temp_dir().join(format!("wingrock-cli-{}", std::process::id()));
    let out = dir.join("run.csv");
    let o = wingrock(&[
        "simulate",
        "--alpha",
        "25",
        "--phi0",
        "1.8",
        "--p0",
        "1.0",
        "--algorithm",
        "mfsmc",
        "--step",
        "1e-3",
        "--stop",
        "2",
        "--gamma-f",
        "12",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = std::fs::read_to_string(&out).unwrap();
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some("t,phi,p,u,e1,e2,s,f,f_hat"));
    let rows: Vec<Vec<f64>> = lines.map(|l| l.split(',').map(|v| v.parse().unwrap()).collect()).collect();
    assert_eq!(rows.len(), 2001);
    assert_eq!(rows[0][0], 0.0);
    assert_eq!(rows[0][1], 1.8);
    let plant = PlantParams { phi0: 1.8, p0: 1.0, ..PlantParams::default() };
    let lib = simulate(
        &plant,
        &ControllerParams { gamma_f: 12.0, ..ControllerParams::default() },
        Grid { step: 1e-3, stop: 2.0 },
    )
    .unwrap();
    let last = lib.last().unwrap();
    assert_eq!(rows[2000][1], last.phi);
    assert_eq!(rows[2000][3], last.u);
    std::fs::remove_dir_all(dir).ok();
}

#[test]
fn takes_negative_lists_and_keeps_the_rows_before_a_runaway() {
    let dir = std::env::temp_dir().join(format!("wingrock-cli-partial-{}", std::process::id()));
    let out = dir.join("sub").join("ol.csv");
    let o = wingrock(&[
        "simulate",
        "--sets",
        "3",
        "--c0",
        "-1,0,1,-2,0,2",
        "--stop",
        "0.5",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let o = wingrock(&["open-loop", "--phi0", "1.8", "--p0", "1", "--out", out.to_str().unwrap()]);
    assert!(!o.status.success());
    let rows = std::fs::read_to_string(&out).unwrap().lines().count() - 1;
    assert!(rows > 1000 && String::from_utf8_lossy(&o.stderr).contains(&format!("wrote the {rows} rows")));
    std::fs::remove_dir_all(dir).ok();
}

#[test]
fn tracks_a_constant_external_reference() {
    let out = std::env::temp_dir().join(format!("wingrock-cli-ext-{}.csv", std::process::id()));
    let o = wingrock(&[
        "simulate",
        "--external-reference",
        "--phi-ref",
        "0.3",
        "--stop",
        "5",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = std::fs::read_to_string(&out).unwrap();
    let last: Vec<f64> = text.lines().last().unwrap().split(',').map(|v| v.parse().unwrap()).collect();
    assert!((last[1] - 0.3).abs() < 1e-3 && (last[4] - (last[1] - 0.3)).abs() < 1e-15, "{last:?}");
    std::fs::remove_file(out).ok();
}

#[test]
fn rejects_bad_arguments_with_a_message() {
    for (args, needle) in [
        (&["simulate", "--k1", "-1"][..], "k1"),
        (&["simulate", "--alpha", "40"][..], "alpha"),
        (&["simulate", "--algorithm", "pid"][..], "pid"),
        (&["simulate", "--sigma-min", "2", "--sigma-max", "1"][..], "sigma_min"),
        (&["simulate", "--step", "0"][..], "step"),
        (&["simulate", "--no-such-flag"][..], "no-such-flag"),
        (&["open-loop", "--phi0", "1.8", "--p0", "1"][..], "ran away"),
        (&["simulate", "--stop", "-1"][..], "stop"),
        (&["simulate", "--sets", "3", "--c0", "-1,0,1"][..], "c0"),
    ] {
        let o = wingrock(args);
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(!o.status.success() && err.contains(needle), "{args:?}: {err}");
    }
}

/// The long flags `wingrock <sub> --help` lists.
fn flags(sub: &str) -> Vec<String> {
    let o = wingrock(&[sub, "--help"]);
    assert!(o.status.success());
    String::from_utf8_lossy(&o.stdout)
        .split_whitespace()
        .filter_map(|w| w.strip_prefix("--"))
        .map(|w| w.trim_end_matches(|c: char| !c.is_alphanumeric()).to_string())
        .collect()
}

/// A parameter `name` or `name[i,j]` of the variable table, as its flag.
fn parameter_flags<M: Model>() -> Vec<String> {
    let mut out: Vec<String> = M::VARIABLES
        .iter()
        .filter(|v| v.causality == Causality::Parameter)
        .map(|v| v.name.split('[').next().unwrap().replace('_', "-"))
        .collect();
    out.dedup();
    out
}

#[test]
fn every_fmu_parameter_has_a_flag_of_the_same_name() {
    let simulate = flags("simulate");
    let open_loop = flags("open-loop");
    for f in parameter_flags::<PlantFmu>() {
        assert!(simulate.contains(&f) && open_loop.contains(&f), "no --{f}");
    }
    for f in parameter_flags::<ControllerFmu>() {
        // The FMU-only sample_period (the Model Exchange time events) is the CLI's --step.
        let f = if f == "sample-period" { "step".to_string() } else { f };
        assert!(simulate.contains(&f), "no --{f}");
    }
}
