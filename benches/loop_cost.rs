//! What a sweep case costs against its bare closed loop, and the closed loop's cost per step, in
//! this thread's CPU time (time spent descheduled on a shared machine does not count).
//!
//!     cargo bench -p wingrock --bench loop_cost
//!
//! Rows:
//! - the monolithic closed loop of the large paper case (α = 25 deg, φ0 = 1.8 rad, p0 = 1 rad/s,
//!   `mfsmc`, 20,000 steps of 1 ms, Gauss–Seidel), ns per step: the loop of `benches/per_step.rs`
//!   in `fmus/models` (the "monolithic Rust" closed-loop row), median of the rounds;
//! - that case through [`sweep::run_case`] (parameters, loop, recording, figures) against its loop;
//! - the README's sweep grid (α × algorithm × φ0 × p0, 2,601 cases of 20 s; every `STRIDE`-th case
//!   unless `WINGROCK_GRID_STRIDE` says otherwise), each case through `run_case` and through its bare
//!   loop (the same parameters and grid, stopping where the case stops), in turn: the sums' ratio;
//! - the large case's plant alone (the recorded u) and its controller alone (the recorded φ, p).
//!
//! `WINGROCK_PROFILE=loop:N` (or `plant:N`, `controller:N`, `case:N`, `grid:N`) runs only that,
//! N times, for `perf record` or callgrind.

use std::hint::black_box;

use wingrock::sim::{run_closed_loop_ordered, Grid};
use wingrock::sweep::{self, Axis, Case, Sweep};
use wingrock::{Controller, ControllerParams, Input, Plant, PlantParams, Reference};

const H: f64 = 1e-3;
const STEPS: usize = 20_000;
const ROUNDS: usize = 9;
const STRIDE: usize = 7;

#[repr(C)]
struct Timespec {
    tv_sec: i64,
    tv_nsec: i64,
}

unsafe extern "C" {
    fn clock_gettime(clock: i32, ts: *mut Timespec) -> i32;
}

/// This thread's CPU time (ns).
fn cpu_ns() -> f64 {
    const CLOCK_THREAD_CPUTIME_ID: i32 = 3;
    let mut ts = Timespec { tv_sec: 0, tv_nsec: 0 };
    // SAFETY: a valid out pointer; Linux's clock id.
    assert_eq!(unsafe { clock_gettime(CLOCK_THREAD_CPUTIME_ID, &mut ts) }, 0);
    ts.tv_sec as f64 * 1e9 + ts.tv_nsec as f64
}

fn grid() -> Grid {
    Grid { step: H, stop: STEPS as f64 * H }
}

/// The monolithic closed loop of the large case; φ at the end.
fn large_loop() -> f64 {
    let params = PlantParams { phi0: 1.8, p0: 1.0, ..PlantParams::default() };
    let (mut plant, mut ctrl) = (Plant::new(&params).unwrap(), Controller::new(ControllerParams::default()).unwrap());
    let mut last = 0.0;
    run_closed_loop_ordered(
        &mut plant,
        &mut ctrl,
        grid().points(),
        Reference::default(),
        Default::default(),
        |s, _, _| last = s.phi,
    )
    .unwrap();
    last
}

/// One step of the large case's loop: the time, the plant state there and the u applied.
#[derive(Clone, Copy)]
struct Recorded {
    t: f64,
    phi: f64,
    p: f64,
    u: f64,
}

fn record() -> Vec<Recorded> {
    let params = PlantParams { phi0: 1.8, p0: 1.0, ..PlantParams::default() };
    let (mut plant, mut ctrl) = (Plant::new(&params).unwrap(), Controller::new(ControllerParams::default()).unwrap());
    let mut rows = Vec::with_capacity(STEPS + 1);
    run_closed_loop_ordered(
        &mut plant,
        &mut ctrl,
        grid().points(),
        Reference::default(),
        Default::default(),
        |s, _, _| rows.push(Recorded { t: s.t, phi: s.phi, p: s.p, u: s.u }),
    )
    .unwrap();
    rows.pop();
    rows
}

/// The large case's plant alone, with the recorded u.
fn plant_alone(rec: &[Recorded]) -> f64 {
    let mut plant = Plant::new(&PlantParams { phi0: 1.8, p0: 1.0, ..PlantParams::default() }).unwrap();
    for r in rec {
        plant.step(r.t, H, Input::held(r.u), Input::held(0.0)).unwrap();
        black_box((plant.phi, plant.p));
    }
    plant.phi
}

/// The large case's controller alone, at the recorded φ, p.
fn controller_alone(rec: &[Recorded]) -> f64 {
    let mut ctrl = Controller::new(ControllerParams::default()).unwrap();
    let mut u = 0.0;
    for r in rec {
        u = ctrl.checked_sample(r.t, r.phi, r.p, Reference::default()).unwrap().u;
        ctrl.advance(r.t, H).unwrap();
    }
    u
}

/// The bare loop of a sweep case: its models and grid, no recording; φ where it ended.
fn case_loop(case: &Case) -> f64 {
    let (grid, ordering) = case.master(grid()).unwrap();
    let Ok((plant, ctrl)) = case.params() else { return 0.0 };
    let (Ok(mut plant), Ok(mut ctrl)) = (Plant::new(&plant), Controller::new(ctrl)) else { return 0.0 };
    let mut last = 0.0;
    let _ = run_closed_loop_ordered(&mut plant, &mut ctrl, grid.points(), Reference::default(), ordering, |s, _, _| {
        last = s.phi
    });
    last
}

fn case_run(case: &Case) -> f64 {
    let outcome = sweep::run_case(case, grid());
    outcome.result.map_or(-1.0, |m| m.rms_e1)
}

fn readme_grid() -> Vec<Case> {
    let axes = ["alpha=15,21.5,25", "algorithm=mfsmc,afsmc,smc", "phi0=-3:3:17", "p0=-4:4:17"];
    Sweep { grid: axes.iter().map(|a| Axis::parse(a).unwrap()).collect(), ..Sweep::default() }.cases().unwrap()
}

fn large_case() -> Case {
    Sweep { fixed: ["phi0=1.8", "p0=1"].map(|s| sweep::parse_setting(s).unwrap()).to_vec(), ..Sweep::default() }
        .cases()
        .unwrap()
        .remove(0)
}

fn timed(f: impl FnOnce() -> f64) -> f64 {
    let start = cpu_ns();
    black_box(f());
    cpu_ns() - start
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn main() {
    let stride = std::env::var("WINGROCK_GRID_STRIDE").ok().and_then(|s| s.parse().ok()).unwrap_or(STRIDE);
    let cases: Vec<Case> = readme_grid().into_iter().step_by(stride).collect();
    let large = large_case();
    if let Ok(what) = std::env::var("WINGROCK_PROFILE") {
        let (which, n) = what.split_once(':').unwrap_or((&what, "1"));
        let n: usize = n.parse().expect("WINGROCK_PROFILE=loop|plant|controller|case|grid:N");
        let rec = if which == "plant" || which == "controller" { record() } else { Vec::new() };
        for _ in 0..n {
            let ns = match which {
                "loop" => timed(large_loop) / STEPS as f64,
                "plant" => timed(|| plant_alone(&rec)) / STEPS as f64,
                "controller" => timed(|| controller_alone(&rec)) / STEPS as f64,
                "case" => timed(|| case_run(&large)) / STEPS as f64,
                _ => timed(|| cases.iter().map(case_run).sum()) / cases.len() as f64 / 1e6,
            };
            eprintln!("{which}: {ns:.1} {}", if which == "grid" { "ms per case" } else { "ns per step" });
        }
        return;
    }
    let rec = record();
    let (mut lp, mut cs, mut pl, mut ct) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    for _ in 0..ROUNDS {
        lp.push(timed(large_loop) / STEPS as f64);
        cs.push(timed(|| case_run(&large)) / STEPS as f64);
        pl.push(timed(|| plant_alone(&rec)) / STEPS as f64);
        ct.push(timed(|| controller_alone(&rec)) / STEPS as f64);
    }
    let (lp, cs, pl, ct) = (median(lp), median(cs), median(pl), median(ct));
    let (mut grid_case, mut grid_loop) = (0.0, 0.0);
    for case in &cases {
        grid_loop += timed(|| case_loop(case));
        grid_case += timed(|| case_run(case));
    }
    let per = |ns: f64| ns / cases.len() as f64 / 1e6;
    println!("CPU time of this thread; the large case: median of {ROUNDS} rounds");
    println!("| what | loop | sweep case | case / loop |");
    println!("|---|---:|---:|---:|");
    println!("| large case, ns per 1 ms step | {lp:.1} | {cs:.1} | {:.3}x |", cs / lp);
    println!("| large case, its plant alone (recorded u), ns per step | {pl:.1} | — | — |");
    println!("| large case, its controller alone (recorded φ, p), ns per step | {ct:.1} | — | — |");
    println!(
        "| README grid, every {stride}th of 2601 cases ({}), ms per case | {:.3} | {:.3} | {:.3}x |",
        cases.len(),
        per(grid_loop),
        per(grid_case),
        grid_case / grid_loop
    );
}
