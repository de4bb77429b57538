//! Per-step cost of the FMUs against the monolithic Rust loop, every figure measured side by side
//! in one run (the benchmarks take turns, 9 rounds; medians of the thread's CPU time, so time
//! spent descheduled on a shared machine does not count).
//!
//!     cargo build --release -p wingrock-plant-fmu -p wingrock-controller-fmu   # for the C ABI rows
//!     cargo bench -p wingrock-fmus --bench per_step
//!
//! `scripts/bench.sh` does both and adds the FMPy row. The large paper case (α = 25 deg, φ0 =
//! 1.8 rad, p0 = 1 rad/s, `mfsmc`), 20,000 communication steps of 1 ms. Rows:
//!
//! - plant step: `Plant::step` with the recorded u, against `fmi2SetReal(u)`, `fmi2DoStep`,
//!   `fmi2GetReal(phi, p)` through the C ABI;
//! - controller step: `Controller::checked_sample` + `advance` at the recorded (φ, p), against
//!   `fmi2SetReal(phi, p)`, `fmi2GetReal(u)`, `fmi2DoStep`;
//! - the closed loop (Gauss–Seidel) through the layer's Rust `Instance` API, and through the C ABI
//!   of the two cdylibs, loaded with `dlopen`: two gets, two sets and two steps per step;
//! - the controller alone for m = 2..7 sets per input (m² rules; numerics only, the FMU has m = 2).
//!
//! The cdylibs are found in `$CARGO_TARGET_DIR/release` (else `target/release`), or at
//! `WINGROCK_PLANT_LIB` and `WINGROCK_CONTROLLER_LIB`; without them the C ABI rows are skipped.
//! `WINGROCK_FMPY_NS="CPU WALL"` (ns per step of the FMPy-driven loop, CPU and wall time, measured
//! by `scripts/bench.sh`) adds the FMPy row: its share inside our FMUs is the C ABI loop's time
//! over its CPU time.
//! `WINGROCK_PROFILE=abi:N` (or `layer:N`, `core:N`) runs only that closed loop, N times (for
//! `perf record` or callgrind).

use std::ffi::{c_char, c_void, CString};
use std::hint::black_box;
use std::path::PathBuf;
use std::time::Instant;

#[path = "../tests/common/mod.rs"]
mod common;

use common::{initialized, vr};
use fmi_layer::ffi::{
    fmi2Boolean, fmi2CallbackFunctions, fmi2Component, fmi2Real, fmi2Status, fmi2String, fmi2Type, fmi2ValueReference,
};
use fmi_layer::Model;
use wingrock::fuzzy::SETS;
use wingrock::sim::{run_closed_loop, Grid};
use wingrock::{Controller, ControllerParams, Input, Plant, PlantParams, Reference};
use wingrock_fmus::{ControllerFmu, PlantFmu};

const H: f64 = 1e-3;
const STEPS: usize = 20_000;
const ROUNDS: usize = 9;

/// Counts the allocations of the Rust `Instance` loop (this thread's; the cdylibs have their own allocator).
#[global_allocator]
static GLOBAL: fmi_layer_testing::Counting = fmi_layer_testing::Counting;

fn plant_params() -> PlantParams {
    PlantParams { phi0: 1.8, p0: 1.0, ..PlantParams::default() }
}

/// One step of the recorded monolithic run: the time, the plant state there and the u applied.
#[derive(Clone, Copy)]
struct Recorded {
    t: f64,
    phi: f64,
    p: f64,
    u: f64,
}

fn record() -> (Vec<Recorded>, f64) {
    let (mut plant, mut ctrl) =
        (Plant::new(&plant_params()).unwrap(), Controller::new(ControllerParams::default()).unwrap());
    let mut rows = Vec::with_capacity(STEPS + 1);
    run_closed_loop(&mut plant, &mut ctrl, grid(), Reference::default(), |s, _, _| {
        rows.push(Recorded { t: s.t, phi: s.phi, p: s.p, u: s.u })
    })
    .unwrap();
    let last = rows.pop().unwrap().phi;
    (rows, last)
}

fn grid() -> impl Iterator<Item = (f64, Option<f64>)> {
    Grid { step: H, stop: STEPS as f64 * H }.points()
}

/// The core's monolithic closed loop; φ at the end.
fn core_loop() -> f64 {
    let (mut plant, mut ctrl) =
        (Plant::new(&plant_params()).unwrap(), Controller::new(ControllerParams::default()).unwrap());
    let mut last = 0.0;
    run_closed_loop(&mut plant, &mut ctrl, grid(), Reference::default(), |s, _, _| last = s.phi).unwrap();
    last
}

fn core_plant(rec: &[Recorded]) -> f64 {
    let mut plant = Plant::new(&plant_params()).unwrap();
    for r in rec {
        plant.step(r.t, H, Input::held(r.u), Input::held(0.0)).unwrap();
        black_box((plant.phi, plant.p));
    }
    plant.phi
}

fn core_controller(rec: &[Recorded], params: &ControllerParams) -> f64 {
    let mut ctrl = Controller::new(params.clone()).unwrap();
    let mut u = 0.0;
    for r in rec {
        u = ctrl.checked_sample(r.t, r.phi, r.p, Reference::default()).unwrap().u;
        ctrl.advance(r.t, H).unwrap();
    }
    u
}

/// The closed loop through the layer's safe Rust API (no C ABI); φ at the end.
fn layer_loop() -> f64 {
    let mut plant = initialized::<PlantFmu>(&[("phi0", 1.8), ("p0", 1.0)]);
    let mut ctrl = initialized::<ControllerFmu>(&[]);
    let (p_out, c_in, c_out, p_in) = (
        [vr::<PlantFmu>("phi"), vr::<PlantFmu>("p")],
        [vr::<ControllerFmu>("phi"), vr::<ControllerFmu>("p")],
        [vr::<ControllerFmu>("u")],
        [vr::<PlantFmu>("u")],
    );
    let (mut x, mut u, mut t) = ([0.0; 2], [0.0; 1], 0.0);
    for _ in 0..STEPS {
        plant.get_real(&p_out, &mut x).unwrap();
        ctrl.set_real(&c_in, &x).unwrap();
        ctrl.get_real(&c_out, &mut u).unwrap();
        plant.set_real(&p_in, &u).unwrap();
        ctrl.do_step(t, H).unwrap();
        plant.do_step(t, H).unwrap();
        t += H;
    }
    plant.get_real(&p_out, &mut x).unwrap();
    x[0]
}

/// The FMI 2.0 functions the C ABI rows call, from one loaded cdylib (its own copy of the layer,
/// so not `fmi_layer_testing::Fmu`, which calls this binary's).
struct Cdylib {
    _lib: libloading::Library,
    instantiate: unsafe extern "C" fn(
        fmi2String,
        fmi2Type,
        fmi2String,
        fmi2String,
        *const fmi2CallbackFunctions,
        fmi2Boolean,
        fmi2Boolean,
    ) -> fmi2Component,
    free_instance: unsafe extern "C" fn(fmi2Component),
    setup_experiment:
        unsafe extern "C" fn(fmi2Component, fmi2Boolean, fmi2Real, fmi2Real, fmi2Boolean, fmi2Real) -> fmi2Status,
    enter_initialization_mode: unsafe extern "C" fn(fmi2Component) -> fmi2Status,
    exit_initialization_mode: unsafe extern "C" fn(fmi2Component) -> fmi2Status,
    get_real: unsafe extern "C" fn(fmi2Component, *const fmi2ValueReference, usize, *mut fmi2Real) -> fmi2Status,
    set_real: unsafe extern "C" fn(fmi2Component, *const fmi2ValueReference, usize, *const fmi2Real) -> fmi2Status,
    do_step: unsafe extern "C" fn(fmi2Component, fmi2Real, fmi2Real, fmi2Boolean) -> fmi2Status,
}

unsafe extern "C" {
    fn calloc(n: usize, size: usize) -> *mut c_void;
    fn free(p: *mut c_void);
}

const CALLBACKS: fmi2CallbackFunctions = fmi2CallbackFunctions {
    logger: None,
    allocateMemory: Some(calloc),
    freeMemory: Some(free),
    stepFinished: None,
    componentEnvironment: std::ptr::null_mut(),
};

impl Cdylib {
    fn load(path: &PathBuf) -> Result<Cdylib, String> {
        // SAFETY: our own cdylib, whose initialisers do nothing unusual; the symbols have the
        // FMI 2.0 signatures written here (checked against the official headers by fmu-build's tests).
        unsafe {
            let lib = libloading::Library::new(path).map_err(|e| format!("{}: {e}", path.display()))?;
            macro_rules! sym {
                ($name:literal) => {
                    *lib.get($name).map_err(|e| format!("{}: {e}", path.display()))?
                };
            }
            Ok(Cdylib {
                instantiate: sym!(b"fmi2Instantiate"),
                free_instance: sym!(b"fmi2FreeInstance"),
                setup_experiment: sym!(b"fmi2SetupExperiment"),
                enter_initialization_mode: sym!(b"fmi2EnterInitializationMode"),
                exit_initialization_mode: sym!(b"fmi2ExitInitializationMode"),
                get_real: sym!(b"fmi2GetReal"),
                set_real: sym!(b"fmi2SetReal"),
                do_step: sym!(b"fmi2DoStep"),
                _lib: lib,
            })
        }
    }

    /// An initialized co-simulation instance of model `M` with the Real start values `reals`.
    fn instance<M: Model>(&self, reals: &[(&str, f64)]) -> fmi2Component {
        let (name, guid) = (CString::new(M::MODEL_IDENTIFIER).unwrap(), CString::new(committed_guid::<M>()).unwrap());
        let ok = |s: fmi2Status| assert_eq!(s, 0, "{} set-up", M::MODEL_IDENTIFIER);
        // SAFETY: FMI 2.0 calls in their documented order with valid arguments.
        unsafe {
            let c =
                (self.instantiate)(name.as_ptr(), 1, guid.as_ptr(), c"".as_ptr() as *const c_char, &CALLBACKS, 0, 0);
            assert!(!c.is_null(), "fmi2Instantiate of {}", M::MODEL_IDENTIFIER);
            ok((self.setup_experiment)(c, 0, 0.0, 0.0, 0, 0.0));
            for (n, v) in reals {
                ok((self.set_real)(c, &vr::<M>(n), 1, v));
            }
            ok((self.enter_initialization_mode)(c));
            ok((self.exit_initialization_mode)(c));
            c
        }
    }
}

/// The GUID in the tree's committed model description (read, not computed, so that the bench
/// also runs on an older tree: `scripts/bench.sh --against REV`).
fn committed_guid<M: Model>() -> String {
    let path = format!("{}/../../modelDescription/{}.xml", env!("CARGO_MANIFEST_DIR"), M::MODEL_IDENTIFIER);
    let xml = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{path}: {e}"));
    let start = xml.find(" guid=\"").expect("a guid attribute") + 7;
    xml[start..].split('"').next().unwrap_or_default().to_string()
}

/// Both cdylibs, if built.
struct Libs {
    plant: Cdylib,
    controller: Cdylib,
}

fn libs() -> Result<Libs, String> {
    let dir = std::env::var_os("CARGO_TARGET_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../target"))
        .join("release");
    let path = |var: &str, file: &str| std::env::var_os(var).map(PathBuf::from).unwrap_or_else(|| dir.join(file));
    Ok(Libs {
        plant: Cdylib::load(&path("WINGROCK_PLANT_LIB", "libwingrock_plant_fmu.so"))?,
        controller: Cdylib::load(&path("WINGROCK_CONTROLLER_LIB", "libwingrock_controller_fmu.so"))?,
    })
}

const OK: fmi2Status = 0;

fn abi_plant(libs: &Libs, rec: &[Recorded]) -> f64 {
    let f = &libs.plant;
    let c = f.instance::<PlantFmu>(&[("phi0", 1.8), ("p0", 1.0)]);
    let (out, inp) = ([vr::<PlantFmu>("phi"), vr::<PlantFmu>("p")], [vr::<PlantFmu>("u")]);
    let mut x = [0.0; 2];
    // SAFETY: a live instance, arrays of the stated lengths.
    unsafe {
        for r in rec {
            assert_eq!((f.set_real)(c, inp.as_ptr(), 1, &r.u), OK);
            assert_eq!((f.do_step)(c, r.t, H, 1), OK);
            assert_eq!((f.get_real)(c, out.as_ptr(), 2, x.as_mut_ptr()), OK);
        }
        (f.free_instance)(c);
    }
    x[0]
}

fn abi_controller(libs: &Libs, rec: &[Recorded]) -> f64 {
    let f = &libs.controller;
    let c = f.instance::<ControllerFmu>(&[]);
    let (inp, out) = ([vr::<ControllerFmu>("phi"), vr::<ControllerFmu>("p")], [vr::<ControllerFmu>("u")]);
    let mut u = 0.0;
    // SAFETY: as in abi_plant.
    unsafe {
        for r in rec {
            assert_eq!((f.set_real)(c, inp.as_ptr(), 2, [r.phi, r.p].as_ptr()), OK);
            assert_eq!((f.get_real)(c, out.as_ptr(), 1, &mut u), OK);
            assert_eq!((f.do_step)(c, r.t, H, 1), OK);
        }
        (f.free_instance)(c);
    }
    u
}

/// The closed loop through the C ABI of both cdylibs, Gauss–Seidel as a master runs it; φ at the end.
fn abi_loop(libs: &Libs) -> f64 {
    let (pf, cf) = (&libs.plant, &libs.controller);
    let plant = pf.instance::<PlantFmu>(&[("phi0", 1.8), ("p0", 1.0)]);
    let ctrl = cf.instance::<ControllerFmu>(&[]);
    let (p_out, c_in, c_out, p_in) = (
        [vr::<PlantFmu>("phi"), vr::<PlantFmu>("p")],
        [vr::<ControllerFmu>("phi"), vr::<ControllerFmu>("p")],
        [vr::<ControllerFmu>("u")],
        [vr::<PlantFmu>("u")],
    );
    let (mut x, mut u, mut t) = ([0.0; 2], 0.0, 0.0);
    // SAFETY: as in abi_plant.
    unsafe {
        for _ in 0..STEPS {
            assert_eq!((pf.get_real)(plant, p_out.as_ptr(), 2, x.as_mut_ptr()), OK);
            assert_eq!((cf.set_real)(ctrl, c_in.as_ptr(), 2, x.as_ptr()), OK);
            assert_eq!((cf.get_real)(ctrl, c_out.as_ptr(), 1, &mut u), OK);
            assert_eq!((pf.set_real)(plant, p_in.as_ptr(), 1, &u), OK);
            assert_eq!((cf.do_step)(ctrl, t, H, 1), OK);
            assert_eq!((pf.do_step)(plant, t, H, 1), OK);
            t += H;
        }
        assert_eq!((pf.get_real)(plant, p_out.as_ptr(), 2, x.as_mut_ptr()), OK);
        (pf.free_instance)(plant);
        (cf.free_instance)(ctrl);
    }
    x[0]
}

#[repr(C)]
struct Timespec {
    tv_sec: i64,
    tv_nsec: i64,
}

unsafe extern "C" {
    fn clock_gettime(clock: i32, ts: *mut Timespec) -> i32;
}

/// This thread's CPU time (ns): on a machine shared with other jobs, time spent descheduled
/// does not count.
fn cpu_ns() -> f64 {
    const CLOCK_THREAD_CPUTIME_ID: i32 = 3;
    let mut ts = Timespec { tv_sec: 0, tv_nsec: 0 };
    // SAFETY: a valid out pointer; Linux's clock id.
    assert_eq!(unsafe { clock_gettime(CLOCK_THREAD_CPUTIME_ID, &mut ts) }, 0);
    ts.tv_sec as f64 * 1e9 + ts.tv_nsec as f64
}

/// A benchmark: its label and a run of STEPS steps returning a value to keep.
struct Bench<'a> {
    run: Box<dyn Fn() -> f64 + 'a>,
    ns: Vec<f64>,
}

impl<'a> Bench<'a> {
    fn new(run: impl Fn() -> f64 + 'a) -> Self {
        Bench { run: Box::new(run), ns: Vec::new() }
    }
    fn time(&mut self) {
        let start = cpu_ns();
        black_box((self.run)());
        self.ns.push((cpu_ns() - start) / STEPS as f64);
    }
    fn median(&self) -> f64 {
        let mut v = self.ns.clone();
        v.sort_by(f64::total_cmp);
        v[v.len() / 2]
    }
}

fn main() {
    let libs = libs();
    if let Ok(what) = std::env::var("WINGROCK_PROFILE") {
        // One loop only, N times, for `perf record` or callgrind: `abi:N`, `layer:N` or `core:N`.
        let (which, n) = what.split_once(':').unwrap_or((&what, "1"));
        let n: usize = n.parse().expect("WINGROCK_PROFILE=abi|layer|core:N");
        for _ in 0..n {
            let (start, cpu) = (Instant::now(), cpu_ns());
            black_box(match which {
                "abi" => abi_loop(libs.as_ref().expect("the cdylibs")),
                "layer" => layer_loop(),
                _ => core_loop(),
            });
            let per_step = |ns: f64| ns / STEPS as f64;
            eprintln!(
                "{which} loop: {:.0} ns/step CPU, {:.0} ns/step wall",
                per_step(cpu_ns() - cpu),
                per_step(start.elapsed().as_nanos() as f64)
            );
        }
        return;
    }
    let (rec, last_phi) = record();
    // The three ways round the loop agree bit for bit.
    assert_eq!(core_loop().to_bits(), last_phi.to_bits());
    assert_eq!(layer_loop().to_bits(), last_phi.to_bits(), "the Instance loop differs from the core's");
    if let Ok(l) = &libs {
        assert_eq!(abi_loop(l).to_bits(), last_phi.to_bits(), "the C ABI loop differs from the core's");
    }
    let before = fmi_layer_testing::allocations();
    black_box(layer_loop());
    let loop_allocations = fmi_layer_testing::allocations() - before;
    // The set-up of two instances allocates; the steps must not: compare with a run of no steps'
    // worth of set-up, measured as the same loop's allocations minus those of instantiation.
    let setup = {
        let before = fmi_layer_testing::allocations();
        black_box((initialized::<PlantFmu>(&[("phi0", 1.8), ("p0", 1.0)]), initialized::<ControllerFmu>(&[])));
        fmi_layer_testing::allocations() - before
    };

    let sets: Vec<(usize, ControllerParams)> = SETS.map(|m| (m, ControllerParams::with_sets(m))).collect();
    let mut benches = vec![
        Bench::new(core_loop),
        Bench::new(|| core_plant(&rec)),
        Bench::new(|| core_controller(&rec, &sets[0].1)),
        Bench::new(layer_loop),
    ];
    for (_, p) in &sets[1..] {
        benches.push(Bench::new(|| core_controller(&rec, p)));
    }
    if let Ok(l) = &libs {
        benches.push(Bench::new(|| abi_plant(l, &rec)));
        benches.push(Bench::new(|| abi_controller(l, &rec)));
        benches.push(Bench::new(|| abi_loop(l)));
    }
    for _ in 0..ROUNDS {
        for b in &mut benches {
            b.time();
        }
    }
    let m: Vec<f64> = benches.iter().map(Bench::median).collect();
    let (core, plant, controller, layer) = (m[0], m[1], m[2], m[3]);
    let abi = libs.as_ref().ok().map(|_| (m[m.len() - 3], m[m.len() - 2], m[m.len() - 1]));
    // "CPU [wall]": ns per step of the FMPy-driven loop, the process's CPU time and its wall time.
    let fmpy_var = std::env::var("WINGROCK_FMPY_NS").unwrap_or_default();
    let mut fmpy_fields = fmpy_var.split_whitespace().map(|v| v.parse::<f64>().ok());
    let (fmpy, fmpy_wall) = (fmpy_fields.next().flatten(), fmpy_fields.next().flatten());

    println!("Large case (alpha = 25 deg, phi0 = 1.8 rad, p0 = 1 rad/s, mfsmc), {STEPS} steps of 1 ms; ns per step,");
    println!("this thread's CPU time, median of {ROUNDS} rounds in which every row runs in turn.");
    println!();
    println!("| per 1 ms step | monolithic Rust | through the FMUs | ratio |");
    println!("|---|---:|---:|---:|");
    let row = |what: &str, mono: f64, fmu: Option<f64>| match fmu {
        Some(f) => println!("| {what} | {mono:.0} | {f:.0} | {:.2}x |", f / mono),
        None => println!("| {what} | {mono:.0} | — | — |"),
    };
    row("plant `fmi2DoStep` (+ set u, get φ, p), C ABI", plant, abi.map(|a| a.0));
    row("controller `fmi2DoStep` (+ set φ, p, get u), C ABI", controller, abi.map(|a| a.1));
    row("closed loop, layer's Rust `Instance` API", core, Some(layer));
    row("closed loop, C ABI of both cdylibs (Gauss–Seidel)", core, abi.map(|a| a.2));
    if let Some(f) = fmpy {
        let share = abi.map_or("—".to_string(), |a| format!("{:.0} % inside our FMUs", 100.0 * a.2 / f));
        let wall = fmpy_wall.map_or(String::new(), |w| {
            format!("; wall {w:.0} ns per step, {:.2} s for the 20 s run", w * STEPS as f64 * 1e-9)
        });
        println!(
            "| closed loop driven by FMPy `FMU2Slave` (Python) | {core:.0} | {f:.0} | {:.1}x; {share}{wall} |",
            f / core
        );
    }
    for (k, (sets, _)) in sets.iter().enumerate() {
        let ns = if k == 0 { controller } else { m[3 + k] };
        let rules = sets * sets;
        let slope = if k == 0 {
            String::new()
        } else {
            format!("; +{:.1} ns per rule over m = 2", (ns - controller) / (rules - 4) as f64)
        };
        println!(
            "| controller alone, m = {sets} ({rules} rules) | {ns:.0} | — | {:.2}x m = 2{slope} |",
            ns / controller
        );
    }
    println!(
        "| heap allocations in {STEPS} steps of the closed loop through the layer | 0 | {} | — |",
        loop_allocations.saturating_sub(setup)
    );
    if let Err(e) = &libs {
        println!();
        println!("C ABI rows skipped: {e} (cargo build --release -p wingrock-plant-fmu -p wingrock-controller-fmu)");
    }
}
