//! Sampled-data closed loop with exactly the FMUs' semantics, and the open-loop plant run.
//!
//! At each communication point t_k (see [`Grid`]) the outputs move along the wires in one of the
//! two [`Ordering`]s of an FMI master, the controller advances its adaptive states over the step,
//! and the plant integrates over [t_k, t_k+1] with u_k held. With the actuator stage
//! (docs/model.md §9.7: controller → actuator → plant) the controller's u_k is the actuator's
//! command, held over the step, and the plant holds the actuator's output at t_k instead.

use serde::Serialize;
use std::{fmt, str::FromStr};

use crate::actuator::{Actuator, ActuatorParams};
use crate::controller::{Controller, ControllerError, ControllerParams, Reference, SampledController};
use crate::number::plain;
use crate::params::{positive, ParamError};
use crate::plant::{Input, Plant, PlantError, PlantParams};

/// One CSV row of a closed-loop run (docs/model.md §5.4: `t,phi,p,u,e1,e2,s,f,f_hat`), and the
/// roll acceleration the plant receives.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Sample {
    pub t: f64,
    pub phi: f64,
    pub p: f64,
    /// The controller's output: the plant's input, or with the actuator stage its command.
    pub u: f64,
    /// The roll acceleration applied to the plant over the step from `t`: `u` itself, or with the
    /// actuator stage the actuator's output (not in the CSV row).
    pub u_applied: f64,
    pub e1: f64,
    pub e2: f64,
    pub s: f64,
    pub f: f64,
    pub f_hat: f64,
}

impl Sample {
    pub const CSV_HEADER: &'static str = "t,phi,p,u,e1,e2,s,f,f_hat";

    pub fn csv_row(&self) -> String {
        let v = [self.t, self.phi, self.p, self.u, self.e1, self.e2, self.s, self.f, self.f_hat];
        v.map(plain).join(",")
    }
}

/// How a master moves values along the wires at a communication point (docs/model.md §5.3).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum Ordering {
    /// Plant outputs to the controller's inputs, then u read at the same point (u_k from φ_k, p_k).
    #[default]
    GaussSeidel,
    /// All outputs read first, then all inputs set: u_k comes from the inputs set at t_k−1 (the
    /// controller's start values 0 at t_0), sampled at t_k; the step then samples φ_k, p_k, as
    /// the controller FMU does for a stepped instance whose inputs changed.
    Jacobi,
}

impl Ordering {
    pub const ALL: [Ordering; 2] = [Ordering::GaussSeidel, Ordering::Jacobi];

    pub fn name(self) -> &'static str {
        match self {
            Ordering::GaussSeidel => "gauss-seidel",
            Ordering::Jacobi => "jacobi",
        }
    }
}

impl fmt::Display for Ordering {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for Ordering {
    type Err = String;

    /// `gauss-seidel` (or `gauss_seidel`) or `jacobi`.
    fn from_str(s: &str) -> Result<Self, String> {
        Ordering::ALL
            .into_iter()
            .find(|o| o.name() == s.trim().replace('_', "-"))
            .ok_or_else(|| format!("unknown ordering `{s}` (expected gauss-seidel or jacobi)"))
    }
}

/// Communication grid: step size and stop time.
///
/// The models run on a master's clock, t_k+1 = t_k + h (the FMUs' own time after a step is
/// tc + h, so a master counting this way hands each FMU exactly its time, and reproduces a run
/// bit for bit); the last step is shortened to end at `stop` when `step` does not divide it.
/// The samples of [`simulate`] and [`open_loop`] carry the nominal times [`Grid::time`] k·h
/// instead, which differ from that clock by its rounding only.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Grid {
    pub step: f64,
    pub stop: f64,
}

impl Grid {
    pub fn validate(&self) -> Result<(), ParamError> {
        positive("step", self.step)?;
        positive("stop", self.stop)
    }

    /// Number of steps.
    pub fn steps(&self) -> usize {
        (self.stop / self.step - 1e-9).ceil().max(0.0) as usize
    }

    /// The nominal time of point k: k·h as the double nearest the decimal k·h when `step` has a
    /// short decimal form (h = m·10^−d: (k·m)/10^d, so 1 ms gives 0.009, not 0.009000000000000001),
    /// else k·h in floating point; `stop` at the last point. [`Grid::times`] gives the same for
    /// every point without working out the decimal form each time.
    pub fn time(&self, k: usize) -> f64 {
        self.times().at(k)
    }

    /// [`Grid::time`] of every point, with the step's decimal form worked out once.
    pub fn times(&self) -> Times {
        Times {
            steps: self.steps(),
            step: self.step,
            stop: self.stop,
            decimal: decimal(self.step).map(|(m, d)| (m, 10f64.powi(d))),
        }
    }

    /// The communication points t_0 = 0, …, t_n ≈ stop, each with the step that leaves it
    /// (`None` at the last point).
    pub fn points(&self) -> impl Iterator<Item = (f64, Option<f64>)> {
        let (n, step, stop) = (self.steps(), self.step, self.stop);
        let mut t = 0.0;
        (0..=n).map(move |k| {
            // A last step shorter than `step` only when `step` does not divide `stop`.
            let h = match k {
                _ if k == n => None,
                _ if k + 1 == n && stop - t < step * (1.0 - 1e-6) => Some(stop - t),
                _ => Some(step),
            };
            let point = (t, h);
            t += h.unwrap_or(0.0);
            point
        })
    }
}

/// The nominal times of a grid's points ([`Grid::time`]), from [`Grid::times`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Times {
    steps: usize,
    step: f64,
    stop: f64,
    /// m and 10^d of the step's decimal form m·10^−d, if it has one.
    decimal: Option<(u64, f64)>,
}

impl Times {
    /// The nominal time of point k ([`Grid::time`]).
    #[inline]
    pub fn at(&self, k: usize) -> f64 {
        if k >= self.steps {
            return self.stop;
        }
        match self.decimal {
            Some((m, scale)) if (k as u64).checked_mul(m).is_some_and(|km| km < 1 << 53) => {
                (k as u64 * m) as f64 / scale
            }
            _ => k as f64 * self.step,
        }
    }
}

/// `h` as m·10^−d with integer m < 2^53 and 0 ≤ d ≤ 22 (both exact in f64), from its shortest
/// round-trip decimal form; None if it has none such.
fn decimal(h: f64) -> Option<(u64, i32)> {
    let text = format!("{h:e}");
    let (mantissa, exp) = text.split_once('e')?;
    let digits: String = mantissa.chars().filter(|c| *c != '.').collect();
    let d = (digits.len() as i32 - 1) - exp.parse::<i32>().ok()?;
    let m: u64 = digits.parse().ok()?;
    let (m, d) = if d < 0 { (m.checked_mul(10u64.checked_pow((-d) as u32)?)?, 0) } else { (m, d) };
    (m < 1 << 53 && d <= 22 && m as f64 / 10f64.powi(d) == h).then_some((m, d))
}

/// A refused point or step of the loop, as the FMUs would refuse it with `fmi2Error`.
#[derive(Clone, Debug, PartialEq)]
pub enum LoopError {
    Plant(PlantError),
    Controller(ControllerError),
}

impl fmt::Display for LoopError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            LoopError::Plant(e) => e.fmt(f),
            LoopError::Controller(e) => e.fmt(f),
        }
    }
}

impl std::error::Error for LoopError {}

impl From<PlantError> for LoopError {
    fn from(e: PlantError) -> Self {
        LoopError::Plant(e)
    }
}

impl From<ControllerError> for LoopError {
    fn from(e: ControllerError) -> Self {
        LoopError::Controller(e)
    }
}

/// Why a run stopped.
#[derive(Clone, Debug, PartialEq)]
pub enum SimError {
    Param(ParamError),
    /// The plant refused a step; `completed` holds the rows up to the last good point.
    Plant {
        error: PlantError,
        completed: usize,
    },
    /// The controller refused a point or a step; `completed` as for `Plant`.
    Controller {
        error: ControllerError,
        completed: usize,
    },
}

impl SimError {
    fn stopped(error: LoopError, completed: usize) -> Self {
        match error {
            LoopError::Plant(error) => SimError::Plant { error, completed },
            LoopError::Controller(error) => SimError::Controller { error, completed },
        }
    }
}

impl fmt::Display for SimError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            SimError::Param(e) => e.fmt(f),
            SimError::Plant { error, .. } => error.fmt(f),
            SimError::Controller { error, .. } => error.fmt(f),
        }
    }
}

impl std::error::Error for SimError {}

impl From<ParamError> for SimError {
    fn from(e: ParamError) -> Self {
        SimError::Param(e)
    }
}

/// Runs the Gauss–Seidel loop from built models over communication points `(t_k, h_k)`
/// (`h_k = None` at the last point; [`Grid::points`] or any variable-step sequence), calling
/// `observe` at every point. `external` is the controller's reference input (used with
/// `external_reference`), held constant.
pub fn run_closed_loop<C: SampledController>(
    plant: &mut Plant,
    controller: &mut C,
    points: impl IntoIterator<Item = (f64, Option<f64>)>,
    external: Reference,
    observe: impl FnMut(&Sample, &Plant, &C),
) -> Result<(), LoopError> {
    run_closed_loop_ordered(plant, controller, points, external, Ordering::GaussSeidel, observe)
}

/// [`run_closed_loop`] in either ordering, exactly as an FMI master drives the two FMUs: the
/// sample at t_k is the controller's outputs as read there, the plant's as read there.
pub fn run_closed_loop_ordered<C: SampledController>(
    plant: &mut Plant,
    controller: &mut C,
    points: impl IntoIterator<Item = (f64, Option<f64>)>,
    external: Reference,
    ordering: Ordering,
    observe: impl FnMut(&Sample, &Plant, &C),
) -> Result<(), LoopError> {
    run_closed_loop_with(plant, None, controller, points, external, ordering, observe)
}

/// [`run_closed_loop_ordered`] with an optional actuator stage between controller and plant
/// (docs/model.md §9.7), as a master drives the three FMUs: at t_k the controller's u_k (read in
/// either ordering) is set as the actuator's command `u_cmd`, the actuator's output at t_k (no
/// direct feedthrough: its state) as the plant's u; over the step the actuator integrates with
/// u_k held ([`Actuator::step`], exact) and the plant with its u held. `None` is the two-block
/// loop, bit for bit.
pub fn run_closed_loop_with<C: SampledController>(
    plant: &mut Plant,
    mut actuator: Option<&mut Actuator>,
    controller: &mut C,
    points: impl IntoIterator<Item = (f64, Option<f64>)>,
    external: Reference,
    ordering: Ordering,
    mut observe: impl FnMut(&Sample, &Plant, &C),
) -> Result<(), LoopError> {
    // The controller's inputs as last set (their start values before the first point).
    let mut inputs = (0.0, 0.0);
    for (t, h) in points {
        if ordering == Ordering::GaussSeidel {
            inputs = (plant.phi, plant.p);
        }
        let out = controller.checked_sample(t, inputs.0, inputs.1, external)?;
        let u_applied = actuator.as_ref().map_or(out.u, |a| a.u);
        let sample = Sample {
            t,
            phi: plant.phi,
            p: plant.p,
            u: out.u,
            u_applied,
            e1: out.e1,
            e2: out.e2,
            s: out.s,
            f: plant.f(),
            f_hat: out.f_hat,
        };
        observe(&sample, plant, controller);
        if let Some(h) = h {
            if ordering == Ordering::Jacobi {
                // The inputs set after the outputs were read: the step samples them first.
                inputs = (plant.phi, plant.p);
                controller.checked_sample(t, inputs.0, inputs.1, external)?;
            }
            controller.advance(t, h)?;
            if let Some(a) = actuator.as_deref_mut() {
                a.step(h, out.u);
            }
            plant.step(t, h, Input::held(u_applied), Input::held(0.0))?;
        }
    }
    Ok(())
}

/// The Gauss–Seidel closed loop from parameters; all samples (at the nominal times
/// [`Grid::time`]), or the error and how far it got.
pub fn simulate(plant: &PlantParams, controller: &ControllerParams, grid: Grid) -> Result<Vec<Sample>, SimError> {
    simulate_ordered(plant, controller, grid, Ordering::GaussSeidel)
}

/// [`simulate`] in either ordering.
pub fn simulate_ordered(
    plant: &PlantParams,
    controller: &ControllerParams,
    grid: Grid,
    ordering: Ordering,
) -> Result<Vec<Sample>, SimError> {
    simulate_with(plant, None, controller, grid, ordering)
}

/// The three-block loop controller → actuator → plant from parameters (docs/model.md §9.7), in
/// either ordering; the samples' `u` is the command, `u_applied` the actuator's output.
pub fn simulate_actuated(
    plant: &PlantParams,
    actuator: &ActuatorParams,
    controller: &ControllerParams,
    grid: Grid,
    ordering: Ordering,
) -> Result<Vec<Sample>, SimError> {
    simulate_with(plant, Some(actuator), controller, grid, ordering)
}

fn simulate_with(
    plant: &PlantParams,
    actuator: Option<&ActuatorParams>,
    controller: &ControllerParams,
    grid: Grid,
    ordering: Ordering,
) -> Result<Vec<Sample>, SimError> {
    grid.validate()?;
    let mut samples = Vec::with_capacity(grid.steps() + 1);
    simulate_observed_with(plant, actuator, controller, grid, ordering, |s| samples.push(*s))?;
    Ok(samples)
}

/// [`simulate_ordered`] without keeping the samples: `observe` gets each in turn (those before
/// a refusal, when the run stops early).
pub fn simulate_observed(
    plant: &PlantParams,
    controller: &ControllerParams,
    grid: Grid,
    ordering: Ordering,
    observe: impl FnMut(&Sample),
) -> Result<(), SimError> {
    simulate_observed_with(plant, None, controller, grid, ordering, observe)
}

fn simulate_observed_with(
    plant: &PlantParams,
    actuator: Option<&ActuatorParams>,
    controller: &ControllerParams,
    grid: Grid,
    ordering: Ordering,
    observe: impl FnMut(&Sample),
) -> Result<(), SimError> {
    grid.validate()?;
    let mut plant = Plant::new(plant)?;
    let mut actuator = actuator.map(Actuator::new).transpose()?;
    let mut controller = Controller::new(controller.clone())?;
    let (completed, result) = run_grid_observed_with(
        &mut plant,
        actuator.as_mut(),
        &mut controller,
        grid,
        Reference::default(),
        ordering,
        observe,
    );
    result.map_err(|error| SimError::stopped(error, completed))
}

/// The loop from built models over `grid` (not validated here): the samples at the nominal
/// times [`Grid::time`] (all of them, or those before a refusal) and how the run ended.
pub fn run_grid<C: SampledController>(
    plant: &mut Plant,
    controller: &mut C,
    grid: Grid,
    external: Reference,
    ordering: Ordering,
) -> (Vec<Sample>, Result<(), LoopError>) {
    run_grid_with(plant, None, controller, grid, external, ordering)
}

/// [`run_grid`] with an optional actuator stage ([`run_closed_loop_with`]).
pub fn run_grid_with<C: SampledController>(
    plant: &mut Plant,
    actuator: Option<&mut Actuator>,
    controller: &mut C,
    grid: Grid,
    external: Reference,
    ordering: Ordering,
) -> (Vec<Sample>, Result<(), LoopError>) {
    let mut samples = Vec::with_capacity(grid.steps() + 1);
    let (_, result) =
        run_grid_observed_with(plant, actuator, controller, grid, external, ordering, |s| samples.push(*s));
    (samples, result)
}

/// [`run_grid`] handing each sample to `observe` instead of keeping it: how many samples there
/// were and how the run ended.
pub fn run_grid_observed<C: SampledController>(
    plant: &mut Plant,
    controller: &mut C,
    grid: Grid,
    external: Reference,
    ordering: Ordering,
    observe: impl FnMut(&Sample),
) -> (usize, Result<(), LoopError>) {
    run_grid_observed_with(plant, None, controller, grid, external, ordering, observe)
}

/// [`run_grid_observed`] with an optional actuator stage.
fn run_grid_observed_with<C: SampledController>(
    plant: &mut Plant,
    actuator: Option<&mut Actuator>,
    controller: &mut C,
    grid: Grid,
    external: Reference,
    ordering: Ordering,
    mut observe: impl FnMut(&Sample),
) -> (usize, Result<(), LoopError>) {
    let (times, mut k) = (grid.times(), 0);
    let result = run_closed_loop_with(plant, actuator, controller, grid.points(), external, ordering, |s, _, _| {
        observe(&Sample { t: times.at(k), ..*s });
        k += 1;
    });
    (k, result)
}

/// One row of an open-loop run (u = 0): `t,phi,p,f`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct OpenLoopSample {
    pub t: f64,
    pub phi: f64,
    pub p: f64,
    pub f: f64,
}

impl OpenLoopSample {
    pub const CSV_HEADER: &'static str = "t,phi,p,f";

    pub fn csv_row(&self) -> String {
        [self.t, self.phi, self.p, self.f].map(plain).join(",")
    }
}

/// The plant alone with u = 0 over communication points `(t_k, h_k)`, calling `observe` at each.
pub fn run_open_loop(
    plant: &mut Plant,
    points: impl IntoIterator<Item = (f64, Option<f64>)>,
    mut observe: impl FnMut(&OpenLoopSample),
) -> Result<(), PlantError> {
    for (t, h) in points {
        observe(&OpenLoopSample { t, phi: plant.phi, p: plant.p, f: plant.f() });
        if let Some(h) = h {
            plant.step(t, h, Input::held(0.0), Input::held(0.0))?;
        }
    }
    Ok(())
}

/// The plant alone with u = 0 (disturbance as configured), at the nominal times [`Grid::time`].
pub fn open_loop(params: &PlantParams, grid: Grid) -> Result<Vec<OpenLoopSample>, SimError> {
    grid.validate()?;
    let mut plant = Plant::new(params)?;
    let (samples, result) = run_open_loop_grid(&mut plant, grid);
    result.map_err(|error| SimError::Plant { error, completed: samples.len() })?;
    Ok(samples)
}

/// The plant alone over `grid` (not validated here): the samples at the nominal times (all, or
/// those before a refused step) and how the run ended.
pub fn run_open_loop_grid(plant: &mut Plant, grid: Grid) -> (Vec<OpenLoopSample>, Result<(), PlantError>) {
    let (mut samples, times) = (Vec::with_capacity(grid.steps() + 1), grid.times());
    let result =
        run_open_loop(plant, grid.points(), |s| samples.push(OpenLoopSample { t: times.at(samples.len()), ..*s }));
    (samples, result)
}
