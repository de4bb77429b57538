//! Per-step cost of the closed loop: the core's monolithic loop against the same loop through the
//! generic FMI layer (`Instance` get/set/doStep), measured side by side in one run.
//!
//!     cargo bench -p wingrock-fmus --bench per_step
//!
//! Prints ns per communication step for both and their ratio (median of 7 repetitions).

use std::{hint::black_box, time::Instant};

#[path = "../tests/common/mod.rs"]
mod common;

use common::{initialized, vr};
use wingrock::{
    sim::{run_closed_loop, Grid},
    Controller, ControllerParams, Plant, PlantParams, Reference,
};
use wingrock_fmus::{ControllerFmu, PlantFmu};

const H: f64 = 1e-3;
const STEPS: usize = 20_000;

fn core_loop() -> f64 {
    let mut plant = Plant::new(&PlantParams { phi0: 1.8, p0: 1.0, ..PlantParams::default() }).unwrap();
    let mut ctrl = Controller::new(ControllerParams::default()).unwrap();
    let mut last = 0.0;
    run_closed_loop(
        &mut plant,
        &mut ctrl,
        Grid { step: H, stop: STEPS as f64 * H }.points(),
        Reference::default(),
        |s, _, _| last = s.phi,
    )
    .unwrap();
    last
}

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
    x[0]
}

fn median_ns_per_step(f: fn() -> f64) -> f64 {
    let mut runs: Vec<f64> = (0..7)
        .map(|_| {
            let start = Instant::now();
            black_box(f());
            start.elapsed().as_nanos() as f64 / STEPS as f64
        })
        .collect();
    runs.sort_by(f64::total_cmp);
    runs[3]
}

fn main() {
    let core = median_ns_per_step(core_loop);
    let layer = median_ns_per_step(layer_loop);
    println!("closed loop, large case, {STEPS} steps of {H} s (median of 7):");
    println!("  core monolithic loop      {core:8.0} ns/step");
    println!("  through the FMI layer     {layer:8.0} ns/step  ({:.2}x the core)", layer / core);
}
