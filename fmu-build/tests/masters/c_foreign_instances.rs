//! The C master `fmu-build/tests/c/foreign_instances.c` (issue 16, defect 1) on the shipped libraries of
//! both FMUs in one process: plant components given to every controller function and the reverse,
//! in both interfaces, and every function called on 20,000 freed instances of each FMU, must all
//! be refused with fmi2Error, without a crash. On linux64, and on the win64 DLLs under Wine (where
//! the heap decommits freed pages: a call that reads a freed instance faults there).

use crate::common;

use std::process::Command;
use std::time::Instant;

use common::{c, wine};

const PROGRAM: &str = "foreign_instances";
/// Instances of each FMU freed before the calls on freed pointers (a tenth is handed over).
const FREED: &str = "20000";
/// Calls refused: 40 functions (and fmi2FreeInstance, not counted) on each of 4 × 2,001 instances
/// handed over and 2 × 20,000 freed ones.
const REFUSED: u64 = 40 * (4 * 2_001 + 2 * 20_000);

/// Checks one run's output: exit 0, the OK line and the count of refused calls.
fn check(platform: &str, status: std::process::ExitStatus, stdout: &str, stderr: &str) {
    print!("{stdout}");
    assert!(status.success(), "{PROGRAM} on {platform} failed ({status}):\n{stdout}\n{stderr}");
    assert!(stdout.contains("OK: 0 check(s) failed"), "no OK line from {platform}:\n{stdout}\n{stderr}");
    let line = stdout.lines().find(|l| l.starts_with("REFUSED ")).unwrap_or_default();
    assert_eq!(line, format!("REFUSED {REFUSED} calls"), "{platform}: not every call was made and refused");
}

#[test]
fn foreign_and_freed_instances_are_refused_on_linux_and_under_wine() {
    let (plant, ctrl) =
        (common::unpack("WingRockPlant", "c-foreign"), common::unpack("WingRockController", "c-foreign"));

    let start = Instant::now();
    let mut args: Vec<String> = [&plant, &ctrl].into_iter().flat_map(c::args).collect();
    args.push(FREED.into());
    let out = Command::new(c::build(PROGRAM, "c-foreign-linux")).args(&args).output().unwrap();
    let (stdout, stderr) = (String::from_utf8_lossy(&out.stdout), String::from_utf8_lossy(&out.stderr));
    check("linux64", out.status, &stdout, &stderr);
    println!("linux64: {:.1} s", start.elapsed().as_secs_f64());

    let exe = c::build_win64(PROGRAM, "c-foreign-win64");
    let prefix = wine::Prefix::new("c-foreign-prefix");
    let mut args: Vec<String> = [&plant, &ctrl].into_iter().flat_map(c::win64_args).collect();
    args.push(FREED.into());
    let start = Instant::now();
    let (out, stdout, stderr) = prefix.run(&exe, &args);
    check("win64 under Wine", out.status, &stdout, &stderr);
    println!(
        "win64 under Wine: {:.1} s (prefix boot {:.1} s)",
        start.elapsed().as_secs_f64(),
        prefix.boot_time.as_secs_f64()
    );
}
