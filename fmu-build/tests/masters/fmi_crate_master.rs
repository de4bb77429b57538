//! A Rust master we did not write, the `fmi` crate (0.8, FMI 2), drives both packaged FMUs in a
//! closed loop: Gauss–Seidel at 1 ms against the core's monolithic loop (to 1e-12 at every
//! point), Jacobi, and a variable communication step.

use crate::common;

use fmi::{
    fmi2::{
        import::Fmi2Import,
        instance::{CoSimulation, Common, InstanceCS},
    },
    traits::{FmiImport, FmiInstance},
};
use wingrock::{
    sim::{run_closed_loop, simulate, Grid},
    Aero, Controller, ControllerParams, Plant, PlantParams, Reference,
};

/// The large case at α = 25 (docs/model.md §3).
const ALPHA: f64 = 25.0;
const PHI0: f64 = 1.8;
const P0: f64 = 1.0;

fn plant_params() -> PlantParams {
    PlantParams { aero: Aero { alpha: ALPHA, ..Aero::default() }, phi0: PHI0, p0: P0, ..PlantParams::default() }
}

/// One imported FMU and an initialized co-simulation instance of it.
struct Slave {
    import: Fmi2Import,
    inst: InstanceCS,
}

impl Slave {
    fn load(id: &str, name: &str, start: &[(&str, f64)]) -> Self {
        let path = common::fmu_path(id);
        let import: Fmi2Import =
            fmi::import::from_path(&path).unwrap_or_else(|e| panic!("fmi crate cannot import {}: {e}", path.display()));
        let mut inst =
            import.instantiate_cs(name, false, false).unwrap_or_else(|e| panic!("{id}: fmi2Instantiate failed: {e}"));
        let mut slave_vrs = Vec::new();
        let mut values = Vec::new();
        for &(var, value) in start {
            slave_vrs.push(vr(&import, var));
            values.push(value);
        }
        // Parameters are set in the "instantiated" state, before initialization mode.
        inst.set_real(&slave_vrs, &values).unwrap_or_else(|e| panic!("{id}: setting {start:?}: {e}"));
        // fmi2SetupExperiment(start 0, no tolerance, no stop time) + fmi2EnterInitializationMode.
        FmiInstance::enter_initialization_mode(&mut inst, None, 0.0, None)
            .unwrap_or_else(|e| panic!("{id}: enter init: {e}"));
        FmiInstance::exit_initialization_mode(&mut inst).unwrap_or_else(|e| panic!("{id}: exit init: {e}"));
        Self { import, inst }
    }

    fn vrs(&self, names: &[&str]) -> Vec<u32> {
        names.iter().map(|n| vr(&self.import, n)).collect()
    }

    fn step(&mut self, t: f64, h: f64) {
        let name = self.inst.name().to_owned();
        self.inst.do_step(t, h, true).unwrap_or_else(|e| panic!("{name}: fmi2DoStep({t}, {h}): {e}"));
    }
}

fn vr(import: &Fmi2Import, name: &str) -> u32 {
    import.model_description().model_variable_by_name(name).unwrap_or_else(|e| panic!("{name}: {e}")).value_reference
}

#[derive(Clone, Copy, PartialEq)]
pub(crate) enum Ordering {
    GaussSeidel,
    Jacobi,
}

/// One communication point as the master saw it.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Point {
    pub t: f64,
    pub phi: f64,
    pub p: f64,
    pub u: f64,
    pub e1: f64,
}

/// Runs the loop over communication points `(t_k, h_k)`; `h_k` is `None` at the last point.
fn cosimulate(grid: &[(f64, Option<f64>)], ordering: Ordering) -> Vec<Point> {
    cosimulate_from(&[("alpha", ALPHA), ("phi0", PHI0), ("p0", P0)], grid, ordering).0
}

/// [`cosimulate`] with the plant's parameters `plant_start`; also the controller's `theta` at the
/// end (`theta[1]` … `theta[4]`).
pub(crate) fn cosimulate_from(
    plant_start: &[(&str, f64)],
    grid: &[(f64, Option<f64>)],
    ordering: Ordering,
) -> (Vec<Point>, [f64; 4]) {
    let mut plant = Slave::load("WingRockPlant", "plant", plant_start);
    let mut ctrl = Slave::load("WingRockController", "controller", &[]);
    let (p_out, p_u) = (plant.vrs(&["phi", "p"]), plant.vrs(&["u"]));
    let (c_in, c_out) = (ctrl.vrs(&["phi", "p"]), ctrl.vrs(&["u", "e1"]));
    let mut points = Vec::with_capacity(grid.len());
    let (mut y, mut cu) = ([0.0; 2], [0.0; 2]);
    for &(t, h) in grid {
        plant.inst.get_real(&p_out, &mut y).expect("plant fmi2GetReal");
        match ordering {
            Ordering::GaussSeidel => {
                ctrl.inst.set_real(&c_in, &y).expect("controller fmi2SetReal");
                ctrl.inst.get_real(&c_out, &mut cu).expect("controller fmi2GetReal");
            }
            Ordering::Jacobi => {
                ctrl.inst.get_real(&c_out, &mut cu).expect("controller fmi2GetReal");
                ctrl.inst.set_real(&c_in, &y).expect("controller fmi2SetReal");
            }
        }
        plant.inst.set_real(&p_u, &cu[..1]).expect("plant fmi2SetReal");
        points.push(Point { t, phi: y[0], p: y[1], u: cu[0], e1: cu[1] });
        if let Some(h) = h {
            ctrl.step(t, h);
            plant.step(t, h);
        }
    }
    let mut theta = [0.0; 4];
    ctrl.inst.get_real(&ctrl.vrs(&["theta[1]", "theta[2]", "theta[3]", "theta[4]"]), &mut theta).expect("theta");
    Common::terminate(&mut ctrl.inst).expect("controller fmi2Terminate");
    Common::terminate(&mut plant.inst).expect("plant fmi2Terminate");
    (points, theta)
}

/// The master's clock t_{k+1} = t_k + h_k over the steps `hs` (the clock of FMPy's loop and of
/// `wingrock::sim::Grid::points`, so the FMU's own time tc + h equals the next point exactly).
pub(crate) fn accumulated(hs: impl IntoIterator<Item = f64>) -> Vec<(f64, Option<f64>)> {
    let mut t = 0.0;
    let mut grid: Vec<(f64, Option<f64>)> = hs
        .into_iter()
        .map(|h| {
            let point = (t, Some(h));
            t += h;
            point
        })
        .collect();
    grid.push((t, None));
    grid
}

/// The master's clock t_k = k·h (the FMU's tc + h is then off by rounding).
fn multiplied(h: f64, n: usize) -> Vec<(f64, Option<f64>)> {
    (0..=n).map(|k| (k as f64 * h, (k < n).then_some(h))).collect()
}

/// The core's sampled-data loop on any grid.
fn monolithic(grid: &[(f64, Option<f64>)]) -> Vec<Point> {
    let mut plant = Plant::new(&plant_params()).unwrap();
    let mut ctrl = Controller::new(ControllerParams::default()).unwrap();
    let mut points = Vec::new();
    run_closed_loop(&mut plant, &mut ctrl, grid.iter().copied(), Reference::default(), |s, _, _| {
        points.push(Point { t: s.t, phi: s.phi, p: s.p, u: s.u, e1: s.e1 })
    })
    .unwrap();
    points
}

/// Largest |a − b| of φ, p and u over the run, and where.
fn max_diff(a: &[Point], b: &[Point]) -> (f64, f64) {
    assert_eq!(a.len(), b.len());
    let mut worst = (0.0, 0.0);
    for (x, y) in a.iter().zip(b) {
        assert!((x.t - y.t).abs() <= 1e-9, "grids differ: {} vs {}", x.t, y.t);
        for d in [x.phi - y.phi, x.p - y.p, x.u - y.u] {
            if d.is_nan() || d.abs() > worst.0 {
                worst = (d.abs(), x.t);
            }
        }
    }
    worst
}

/// docs/model.md §4's position tolerance: |e1| ≤ 0.01 rad after 2 s, with e1 = φ − sin t recomputed here.
fn assert_tracks(run: &[Point], what: &str) {
    let mut worst: f64 = 0.0;
    for pt in run {
        assert!(pt.phi.is_finite() && pt.p.is_finite() && pt.u.is_finite(), "{what}: non-finite at t = {}", pt.t);
        if pt.t >= 2.0 {
            worst = worst.max((pt.phi - pt.t.sin()).abs());
        }
    }
    println!("{what}: max |e1| after 2 s = {worst:.3e}, final e1 = {:.3e}", run.last().unwrap().e1);
    assert!(worst <= 0.01, "{what}: |e1| reaches {worst:e} rad after 2 s");
}

/// `wingrock::sim::simulate` at 1 ms for 20 s.
fn core_run() -> Vec<Point> {
    let grid = Grid { step: 1e-3, stop: 20.0 };
    simulate(&plant_params(), &ControllerParams::default(), grid)
        .expect("monolithic run")
        .iter()
        .map(|s| Point { t: s.t, phi: s.phi, p: s.p, u: s.u, e1: s.e1 })
        .collect()
}

#[test]
fn gauss_seidel_reproduces_the_monolithic_loop() {
    let grid = accumulated(std::iter::repeat_n(1e-3, 20_000));
    let fmi = cosimulate(&grid, Ordering::GaussSeidel);
    let core = core_run();
    let (diff, at) = max_diff(&fmi, &core);
    println!(
        "Gauss-Seidel (t += h) vs monolithic: {} points, max |diff| of phi, p, u = {diff:e} (t = {at})",
        fmi.len()
    );
    assert!(diff <= 1e-12, "fmi-crate co-simulation departs from the core by {diff:e} at t = {at}");
    assert!(fmi.iter().zip(&core).all(|(a, b)| (a.e1 - b.e1).abs() <= 1e-12), "controller e1 differs");
    assert_tracks(&fmi, "Gauss-Seidel 1 ms");
}

/// A master counting t_k = k·h passes communication points that differ from the FMU's time by
/// rounding: the FMU must accept them, and the run then differs from the core (whose clock is
/// t += h) only by the loop's amplification of that rounding, measured at ~4e-11 on u (the core
/// driven on a k·h clock moves as much), far below anything physical.
#[test]
fn gauss_seidel_on_a_k_times_h_clock_agrees_to_rounding() {
    let fmi = cosimulate(&multiplied(1e-3, 20_000), Ordering::GaussSeidel);
    let (diff, at) = max_diff(&fmi, &core_run());
    println!("Gauss-Seidel (t = k*h) vs monolithic: max |diff| of phi, p, u = {diff:e} (t = {at})");
    assert!(diff <= 1e-9, "k*h-clock co-simulation departs from the core by {diff:e} at t = {at}");
    assert_tracks(&fmi, "Gauss-Seidel 1 ms, t = k*h");
}

#[test]
fn jacobi_tracks_and_stays_close_to_gauss_seidel() {
    let grid = accumulated(std::iter::repeat_n(1e-3, 20_000));
    let jacobi = cosimulate(&grid, Ordering::Jacobi);
    assert_tracks(&jacobi, "Jacobi 1 ms");
    // Jacobi feeds u back one step late; after the transient both orderings follow sin t.
    let gs = monolithic(&grid);
    let late = |r: &[Point]| r.iter().filter(|p| p.t >= 2.0).map(|p| p.phi).collect::<Vec<_>>();
    let gap = late(&jacobi).iter().zip(late(&gs)).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
    println!("Jacobi vs Gauss-Seidel: max |phi diff| after 2 s = {gap:e}");
    assert!(gap <= 0.01, "Jacobi and Gauss-Seidel differ by {gap:e} rad after 2 s");
}

#[test]
fn variable_step_tracks_and_matches_the_core_on_the_same_grid() {
    // Alternating 1 ms / 0.5 ms for 20 s.
    let grid = accumulated((0..26_666).map(|k| if k % 2 == 0 { 1e-3 } else { 0.5e-3 }));
    let fmi = cosimulate(&grid, Ordering::GaussSeidel);
    assert_tracks(&fmi, "Gauss-Seidel 1 ms / 0.5 ms");
    let (diff, at) = max_diff(&fmi, &monolithic(&grid));
    println!("variable step vs core on the same grid: {} points, max |diff| = {diff:e} (t = {at})", grid.len());
    assert!(diff <= 1e-12, "variable-step co-simulation departs from the core by {diff:e} at t = {at}");
}
