//! The C program `fmu-build/tests/c/replay.c` (official FMI 2.0 headers) replays every FMI-LS-REF reference
//! case of every archive in Co-Simulation, natively, in fmusim's convention (record the outputs of
//! t_k, set the inputs of t_k, step), and each case's outputs agree with its `_ref.csv` within the
//! tolerances of its `_ref.opt`.

use std::process::Command;

use crate::common::{self, c, reference};

const PROGRAM: &str = "replay";

/// The program's arguments for `case` of `fmu`: stop, step, stimuli, and the value references.
fn replay_args(fmu: &common::Unpacked, case: &reference::Case) -> Vec<String> {
    let dir = fmu.dir.join(reference::DIR).join(&case.name);
    let mut args = vec![case.opt("StopTime").to_string(), case.opt("StepSize").to_string()];
    match &case.stimuli {
        Some(s) => {
            args.push(dir.join(format!("{}_in.csv", case.name)).display().to_string());
            args.extend(s.names.iter().map(|n| format!("in:{}", fmu.value_reference(n))));
        }
        None => args.push("-".into()),
    }
    args.extend(case.reference.names.iter().map(|n| format!("out:{}", fmu.value_reference(n))));
    args.extend(case.start_values.iter().map(|(n, v)| format!("set:{}={v:e}", fmu.value_reference(n))));
    args
}

/// Checks every reference row against the program's row of the same communication point.
fn compare(case: &reference::Case, stdout: &str) {
    let rows: Vec<Vec<f64>> = stdout.lines().map(|l| l.split(',').map(|v| v.parse().unwrap()).collect()).collect();
    let (step, rtol, atol) = (case.opt("StepSize"), case.opt("RelTol"), case.opt("AbsTol"));
    for r in &case.reference.rows {
        let k = (r[0] / step).round() as usize;
        let got = rows.get(k).unwrap_or_else(|| panic!("{}: no row at t = {}", case.name, r[0]));
        assert!((got[0] - r[0]).abs() < 1e-9, "{}: row {k} at t = {} for {}", case.name, got[0], r[0]);
        for (j, name) in case.reference.names.iter().enumerate() {
            let (y, y_ref) = (got[j + 1], r[j + 1]);
            assert!(
                (y - y_ref).abs() <= atol + rtol * y_ref.abs(),
                "{} {name} at t = {}: {y} vs {y_ref} (RelTol {rtol}, AbsTol {atol})",
                case.name,
                r[0]
            );
        }
    }
}

#[test]
fn c_loop_replays_every_reference_case_of_every_fmu() {
    let exe = c::build(PROGRAM, "c-replay");
    for id in common::MODELS {
        let fmu = common::unpack(id, &format!("c-replay-{id}"));
        let cases = reference::cases(&fmu);
        assert!(cases.len() >= 4, "{id}: {} cases", cases.len());
        for case in &cases {
            let mut cmd = Command::new(&exe);
            cmd.args(c::args(&fmu)).args(replay_args(&fmu, case));
            compare(case, &common::run_ok(&mut cmd));
        }
    }
}
