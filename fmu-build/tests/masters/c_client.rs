//! The C master `fmu-build/tests/c/closed_loop.c`, compiled with `cc -Wall -Wextra -Werror` against the
//! official FMI 2.0 headers, loads the shipped libraries, runs the closed loop in both orderings
//! and the error paths; its Gauss–Seidel result must equal the core's loop. The same source,
//! cross-compiled with MinGW-w64, runs the archives' win64 DLLs under Wine, and cross-compiled
//! with zig, the FMI 3.0 archives' aarch64-linux libraries under qemu-user; both must agree with
//! the Linux run. Its FMI 3.0 counterpart `fmu-build/tests/c/closed_loop3.c` runs the FMI 3.0 archives
//! through their FMI 3.0 entry points: bit for bit the FMI 2.0 run on x86_64, and the same on
//! aarch64-linux under qemu-user.

use crate::common;

use std::{
    path::{Path, PathBuf},
    process::{Command, ExitStatus, Output},
    time::Instant,
};

use common::{c, qemu, wine};

use wingrock::{
    sim::{simulate, Grid},
    ControllerParams,
};

const PROGRAM: &str = "closed_loop";
/// The FMI 3.0 client.
const PROGRAM3: &str = "closed_loop3";

/// Compiles the C client (once per test that needs it).
fn build_client() -> PathBuf {
    c::build(PROGRAM, "c-client")
}

/// `PLANT_SO PLANT_GUID PLANT_RESOURCES CONTROLLER_SO CONTROLLER_GUID CONTROLLER_RESOURCES`.
fn client_args(plant: &common::Unpacked, ctrl: &common::Unpacked) -> Vec<String> {
    [plant, ctrl].into_iter().flat_map(c::args).collect()
}

/// [`client_args`] for the win64 client `closed_loop.exe` (see [`c::build_win64`]): the archives'
/// `binaries/win64` DLLs and `file:///Z:/...` resource URIs, as Wine sees the Linux paths.
fn win64_client_args(plant: &common::Unpacked, ctrl: &common::Unpacked) -> Vec<String> {
    [plant, ctrl].into_iter().flat_map(c::win64_args).collect()
}

/// [`client_args`] for the aarch64 client (see [`c::build_aarch64`]): the FMI 3.0 archives'
/// aarch64-linux libraries with the FMI 2.0 archives' GUIDs and resources.
fn aarch64_client_args(fmus: [&common::Unpacked; 2], fmus3: [&common::Unpacked; 2]) -> Vec<String> {
    fmus.into_iter().zip(fmus3).flat_map(|(f, f3)| c::aarch64_args(f, f3)).collect()
}

/// `PLANT_LIB PLANT_TOKEN PLANT_RESOURCES CONTROLLER_LIB ...` of the FMI 3.0 client: the FMI 3.0
/// archives' `binaries/<platform>` libraries.
fn client3_args(plant3: &common::Unpacked, ctrl3: &common::Unpacked, platform: &str) -> Vec<String> {
    [plant3, ctrl3].into_iter().flat_map(|f| c::args3(f, platform)).collect()
}

/// What one run of the client gave, its output with `\r\n` turned into `\n`.
struct Run {
    status: ExitStatus,
    stdout: String,
    stderr: String,
}

impl From<Output> for Run {
    fn from(out: Output) -> Run {
        let text = |b: &[u8]| String::from_utf8_lossy(b).replace("\r\n", "\n");
        Run { status: out.status, stdout: text(&out.stdout), stderr: text(&out.stderr) }
    }
}

/// The native client on the archives' linux64 libraries: the run the other platforms must match.
fn linux_run(plant: &common::Unpacked, ctrl: &common::Unpacked) -> Run {
    let linux: Run = Command::new(build_client()).args(client_args(plant, ctrl)).output().unwrap().into();
    assert!(linux.status.success(), "Linux closed_loop failed ({}):\n{}\n{}", linux.status, linux.stdout, linux.stderr);
    linux
}

/// A run of the same client source on `platform` matches the Linux x86_64 run `linux` on the
/// same archives: it ran both orderings and every error path, refused each path with the same
/// logged reason, read its resources, and ends within 1e-12 relative (another libm may change
/// the last digits).
fn assert_agrees_with_linux(platform: &str, run: &Run, linux: &Run) {
    const REL_TOL: f64 = 1e-12;
    let (stdout, stderr) = (&run.stdout, &run.stderr);
    print!("{stdout}");
    assert!(run.status.success(), "closed_loop failed on {platform} ({}):\n{stdout}\n{stderr}", run.status);
    assert!(stdout.contains("OK: 0 check(s) failed"), "no OK line from the {platform} run:\n{stdout}");
    assert_eq!(error_paths_line(stdout), error_paths_line(&linux.stdout), "error paths, {platform} vs Linux");
    assert_eq!(logged(stderr), logged(&linux.stderr), "logged messages, {platform} vs Linux");
    assert!(!stderr.contains("resources unavailable"), "the resource URIs were refused on {platform}:\n{stderr}");

    let names = ["t", "phi", "p", "u", "e1"];
    for ordering in ["gauss-seidel", "jacobi"] {
        let (w, l) = (result(stdout, ordering), result(&linux.stdout, ordering));
        let rel: Vec<f64> = w.iter().zip(&l).map(|(w, l)| c::rel_diff(*w, *l)).collect();
        let shown: Vec<String> = names.iter().zip(&rel).map(|(n, r)| format!("{n} {r:.1e}")).collect();
        println!("{platform} vs Linux, {ordering}: relative difference {}", shown.join(", "));
        for ((n, r), (w, l)) in names.iter().zip(&rel).zip(w.iter().zip(&l)) {
            assert!(*r <= REL_TOL, "{ordering} {n}(1 s): {platform} {w}, Linux {l}, relative difference {r:.2e}");
        }
    }
}

/// The harness sees a failing client on `platform` too: with the GUIDs (instantiation tokens) of
/// `args` swapped, instantiation fails and the log names the `id` ("GUID", "instantiationToken").
fn assert_fails_on_swapped_ids(platform: &str, args: &[String], id: &str, run: impl Fn(&[String]) -> Run) {
    let mut swapped = args.to_vec();
    swapped.swap(1, 4);
    let out = run(&swapped);
    assert!(!out.status.success(), "the client succeeded on {platform} with swapped {id}s");
    assert!(out.stderr.contains(id), "no {id} complaint logged on {platform}:\n{}", out.stderr);
}

/// The `VR_` defines of both clients are the value references of their FMI version's archives.
#[test]
fn hard_coded_value_references_match_the_model_descriptions() {
    type Unpack = fn(&str, &str) -> common::Unpacked;
    type Lookup = fn(&common::Unpacked, &str) -> u32;
    let clients: [(&str, Unpack, Lookup); 2] = [
        (PROGRAM, common::unpack, common::Unpacked::value_reference),
        (PROGRAM3, common::unpack3, common::Unpacked::value_reference3),
    ];
    for (program, unpack, value_reference) in clients {
        let vrs = c::value_references(program);
        assert!(vrs.len() >= 10, "found only {} VR_ defines in {program}.c", vrs.len());
        for id in common::MODELS {
            let fmu = unpack(id, "c-vrs");
            for (_, var, vr) in vrs.iter().filter(|(m, ..)| m == id) {
                assert_eq!(value_reference(&fmu, var), *vr, "{program}.c: VR of {id}.{var}");
            }
        }
    }
}

/// Parses `RESULT <ordering> t=.. phi=.. p=.. u=.. e1=..`.
fn result(stdout: &str, ordering: &str) -> [f64; 5] {
    c::tagged_numbers(stdout, &format!("RESULT {ordering} ")).try_into().unwrap()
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
    let params = common::plant_params(25.0, 1.8, 1.0);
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
/// error path, and agrees with the Linux run of the same source on the same archives' `.so`
/// ([`assert_agrees_with_linux`]; msvcrt's libm is not glibc's).
#[test]
fn win64_dlls_under_wine_agree_with_linux() {
    let start = Instant::now();
    let (plant, ctrl) = (common::unpack("WingRockPlant", "c-wine"), common::unpack("WingRockController", "c-wine"));
    let win_args = win64_client_args(&plant, &ctrl);
    let exe = c::build_win64(PROGRAM, "c-client-win64");
    let linux = linux_run(&plant, &ctrl);

    let prefix = wine::Prefix::new("c-wine-prefix");
    let boot = prefix.boot_time;
    let wine_run = |args: &[String]| -> Run {
        let (out, stdout, stderr) = prefix.run(&exe, args);
        Run { status: out.status, stdout, stderr }
    };
    let run_start = Instant::now();
    let run = wine_run(&win_args);
    let run_time = run_start.elapsed();
    assert_agrees_with_linux("Wine", &run, &linux);
    assert_fails_on_swapped_ids("Wine", &win_args, "GUID", wine_run);

    drop(prefix);
    println!(
        "Wine: prefix boot {:.1} s, client run {:.2} s, whole test {:.1} s",
        boot.as_secs_f64(),
        run_time.as_secs_f64(),
        start.elapsed().as_secs_f64()
    );
}

/// The FMI 3.0 archives' aarch64-linux libraries under qemu-user through their FMI 2.0 entry
/// points: the client cross-compiled with zig for aarch64 (glibc 2.17) runs them with the aarch64
/// C runtime and agrees with the x86_64 Linux run ([`assert_agrees_with_linux`]).
#[test]
fn aarch64_linux_libraries_under_qemu_agree_with_x86_64() {
    let start = Instant::now();
    let (plant, ctrl) = (common::unpack("WingRockPlant", "c-qemu"), common::unpack("WingRockController", "c-qemu"));
    let (plant3, ctrl3) =
        (common::unpack3("WingRockPlant", "c-qemu3"), common::unpack3("WingRockController", "c-qemu3"));
    let args = aarch64_client_args([&plant, &ctrl], [&plant3, &ctrl3]);
    let exe = c::build_aarch64(PROGRAM, "c-client-aarch64");
    let linux = linux_run(&plant, &ctrl);

    let qemu_run = |args: &[String]| -> Run { qemu::command(&exe).args(args).output().unwrap().into() };
    let run_start = Instant::now();
    let run = qemu_run(&args);
    let run_time = run_start.elapsed();
    assert_agrees_with_linux("aarch64-linux (qemu)", &run, &linux);
    assert_fails_on_swapped_ids("aarch64-linux (qemu)", &args, "GUID", qemu_run);
    println!(
        "qemu-user: client run {:.2} s, whole test {:.1} s",
        run_time.as_secs_f64(),
        start.elapsed().as_secs_f64()
    );
}

/// The FMI 3.0 client on the FMI 3.0 archives' x86_64-linux libraries: both orderings and the
/// error paths pass, and the results equal the FMI 2.0 client's on the FMI 2.0 archives bit for
/// bit (same master clock, same steps).
#[test]
fn fmi3_client_equals_the_fmi2_client_bit_for_bit() {
    let (plant, ctrl) = (common::unpack("WingRockPlant", "c3-eq"), common::unpack("WingRockController", "c3-eq"));
    let (plant3, ctrl3) = (common::unpack3("WingRockPlant", "c3-eq3"), common::unpack3("WingRockController", "c3-eq3"));
    let linux = linux_run(&plant, &ctrl);
    let exe = c::build(PROGRAM3, "c3-client");
    let args = client3_args(&plant3, &ctrl3, "x86_64-linux");
    let run3 = |args: &[String]| -> Run { Command::new(&exe).args(args).output().unwrap().into() };
    let run = run3(&args);
    print!("{}", run.stdout);
    assert!(run.status.success(), "closed_loop3 failed ({}):\n{}\n{}", run.status, run.stdout, run.stderr);
    assert!(run.stdout.contains("OK: 0 check(s) failed"), "no OK line:\n{}", run.stdout);
    for ordering in ["gauss-seidel", "jacobi"] {
        let (v3, v2) = (result(&run.stdout, ordering), result(&linux.stdout, ordering));
        assert_eq!(v3.map(f64::to_bits), v2.map(f64::to_bits), "{ordering}: FMI 3.0 {v3:?}, FMI 2.0 {v2:?}");
    }
    assert_fails_on_swapped_ids("x86_64-linux (FMI 3.0)", &args, "instantiationToken", run3);
}

/// The FMI 3.0 archives' aarch64-linux libraries under qemu-user through their FMI 3.0 entry
/// points: the FMI 3.0 client cross-compiled with zig agrees with its x86_64 run
/// ([`assert_agrees_with_linux`]).
#[test]
fn aarch64_linux_fmi3_under_qemu_agrees_with_x86_64() {
    let (plant3, ctrl3) =
        (common::unpack3("WingRockPlant", "c3-qemu"), common::unpack3("WingRockController", "c3-qemu"));
    let x86: Run = Command::new(c::build(PROGRAM3, "c3-client-x86"))
        .args(client3_args(&plant3, &ctrl3, "x86_64-linux"))
        .output()
        .unwrap()
        .into();
    assert!(x86.status.success(), "x86_64 closed_loop3 failed ({}):\n{}\n{}", x86.status, x86.stdout, x86.stderr);
    let exe = c::build_aarch64(PROGRAM3, "c3-client-aarch64");
    let args = client3_args(&plant3, &ctrl3, "aarch64-linux");
    let qemu_run = |args: &[String]| -> Run { qemu::command(&exe).args(args).output().unwrap().into() };
    assert_agrees_with_linux("aarch64-linux FMI 3.0 (qemu)", &qemu_run(&args), &x86);
    assert_fails_on_swapped_ids("aarch64-linux FMI 3.0 (qemu)", &args, "instantiationToken", qemu_run);
}

/// A missing Wine is a failure that names the set-up command, not a skip.
#[test]
fn missing_wine_fails_naming_the_setup_command() {
    let err = wine::loader_from(Some("/nonexistent/wine64".into())).unwrap_err();
    assert!(err.contains("scripts/setup.sh --tests") && err.contains("/nonexistent/wine64"), "{err}");
    let not_executable = Path::new(env!("CARGO_MANIFEST_DIR")).join("Cargo.toml");
    assert!(wine::loader_from(Some(not_executable.into())).is_err(), "a plain file passed as the Wine loader");
}

/// A missing qemu-aarch64 is a failure that names the set-up command, not a skip.
#[test]
fn missing_qemu_fails_naming_the_setup_command() {
    let err = qemu::find_qemu(Some("/nonexistent/bin".into())).unwrap_err();
    assert!(err.contains("scripts/setup.sh --tests") && err.contains(qemu::QEMU), "{err}");
}
