//! Parameter sweeps of the closed loop: grids and seeded random samples over parameters named as
//! the FMUs name them, run in parallel, one [`Outcome`] (docs/model.md §4 figures or the failure) per case.
//!
//! A case is a list of assignments `name = value` applied to the defaults of [`PlantParams`] and
//! [`ControllerParams`]: every declared parameter of either by its FMU name ([`parameter_names`]:
//! Reals, the Booleans `true`/`false`, `algorithm` by item name, and the elements of the groups
//! `c0`, `sigma0` as `c0[1,2]`). The controller's model (used by `smc`) takes the plant's α, `C`
//! and `D` unless a case sets `model_alpha`, `model_C`, ...: without them and without model
//! error, `smc` cancels the true f. The sweep's own names ([`OWN_PARAMETERS`]):
//! - `model_error`: factor f on the plant's coefficients, which run as `custom_coefficients`
//!   f·(table row at α), while the controller's model keeps the nominal row;
//! - `sets`: Gaussian sets per input (the initial centres and widths follow the defaults, then
//!   the case's `c0[i,j]`, `sigma0[i,j]`);
//! - `step` and `ordering` (`gauss-seidel`, `jacobi`): the master's communication step and
//!   ordering ([`crate::sim::Ordering`]), by default the sweep's grid step and Gauss–Seidel.
//!
//! The controller FMU's `sample_period` (its Model Exchange time events) is the master's `step`
//! here. Names are matched as declared, or with `-` for `_` when that is unambiguous (`omega-d`,
//! `M-f`), as the CLI's flags are; cases and CSV columns carry the declared name.

use rayon::prelude::*;
use std::fmt;

use crate::controller::{Algorithm, ControllerParams};
use crate::metrics::{self, RunMetrics, RunningMetrics};
use crate::number::plain;
use crate::params::{self, Access, Param, ParamError};
use crate::plant::{table_coefficients, Aero, PlantFailure, PlantParams};
use crate::sim::{simulate_observed, Grid, Ordering, SimError};

/// The sweep's own names (see the module documentation).
pub const OWN_PARAMETERS: [&str; 4] = ["sets", "model_error", "step", "ordering"];

/// The declaration of FMU variable `name` (a group element by its element name, `c0[1,2]`).
fn declared<H>(declarations: params::Declarations<H>, name: &str) -> Option<&'static Param<H>> {
    params::each(declarations).find(|d| d.name == name)
}

fn plant_parameter(name: &str) -> Option<&'static Param<PlantParams>> {
    declared(PlantParams::declarations(), name)
}

fn controller_parameter(name: &str) -> Option<&'static Param<ControllerParams>> {
    declared(ControllerParams::declarations(), name)
}

/// Every name a case may set: the plant FMU's parameters, the controller FMU's (but
/// `sample_period`, the master's `step` here), in declaration order, then the sweep's own.
pub fn parameter_names() -> Vec<&'static str> {
    let plant = params::each(PlantParams::declarations()).map(|d| d.name);
    let ctrl = params::each(ControllerParams::declarations()).map(|d| d.name);
    plant.chain(ctrl).chain(OWN_PARAMETERS).collect()
}

/// The refusal of a name that is not a sweep parameter; it lists the ones there are.
pub fn not_a_parameter(name: &str) -> ParamError {
    ParamError::new(name, format!("is not a sweep parameter; the sweep parameters: {}", parameter_names().join(", ")))
}

/// Whether `name` can be swept.
pub fn is_parameter(name: &str) -> bool {
    canonical(name).is_some()
}

/// The declared name `name` stands for: itself, or the one name equal to it with `-` for `_`.
/// Case matters: `phi` is not the controller's `Phi`.
pub fn canonical(name: &str) -> Option<&'static str> {
    let names = parameter_names();
    if let Some(n) = names.iter().find(|n| **n == name) {
        return Some(n);
    }
    let fold = |n: &str| n.replace('-', "_");
    let mut matches = names.into_iter().filter(|n| fold(n) == fold(name));
    match (matches.next(), matches.next()) {
        (Some(n), None) => Some(n),
        _ => None,
    }
}

/// Whether `name` is a Boolean parameter.
fn is_boolean(name: &str) -> bool {
    plant_parameter(name).is_some_and(|d| matches!(d.access, Access::Boolean { .. }))
        || controller_parameter(name).is_some_and(|d| matches!(d.access, Access::Boolean { .. }))
}

/// Whether the values of `name` are words (no ranges).
fn is_choice(name: &str) -> bool {
    name == "algorithm" || name == "ordering" || is_boolean(name)
}

/// A parameter value: a number, a Boolean, an algorithm for `algorithm`, an ordering for `ordering`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Value {
    Real(f64),
    Boolean(bool),
    Algorithm(Algorithm),
    Ordering(Ordering),
}

impl fmt::Display for Value {
    /// Numbers as [`plain`] prints them, Booleans `true`/`false`, algorithms and orderings by name.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Value::Real(v) => f.write_str(&plain(*v)),
            Value::Boolean(b) => write!(f, "{b}"),
            Value::Algorithm(a) => f.write_str(a.name()),
            Value::Ordering(o) => f.write_str(o.name()),
        }
    }
}

impl Value {
    /// `text` as a value of parameter `name`.
    pub fn parse(name: &str, text: &str) -> Result<Self, ParamError> {
        let text = text.trim();
        if name == "ordering" {
            return text.parse().map(Value::Ordering).map_err(|e| ParamError::new(name, e));
        }
        if controller_parameter(name).is_some_and(|d| matches!(d.access, Access::Choice { .. })) {
            return text.parse().map(Value::Algorithm).map_err(|e| ParamError::new(name, e));
        }
        if is_boolean(name) {
            return text
                .parse()
                .map(Value::Boolean)
                .map_err(|_| ParamError::new(name, format!("`{text}` is not true or false")));
        }
        text.parse::<f64>().map(Value::Real).map_err(|_| ParamError::new(name, format!("`{text}` is not a number")))
    }

    fn real(self, name: &str) -> Result<f64, ParamError> {
        match self {
            Value::Real(v) => Ok(v),
            other => Err(ParamError::new(name, format!("takes a number, not {other}"))),
        }
    }
}

/// Splits `name=rest`, giving the declared name.
fn split_spec(spec: &str) -> Result<(&'static str, &str), ParamError> {
    let (name, rest) = spec
        .split_once('=')
        .ok_or_else(|| ParamError::new(spec, "expected name=values (e.g. phi0=-2:2:21 or alpha=15,25)"))?;
    let name = name.trim();
    let name = canonical(name).ok_or_else(|| not_a_parameter(name))?;
    Ok((name, rest))
}

/// `name=value`, a fixed setting.
pub fn parse_setting(spec: &str) -> Result<(String, Value), ParamError> {
    let (name, value) = split_spec(spec)?;
    Ok((name.into(), Value::parse(name, value)?))
}

/// A number of a range spec.
fn number(name: &str, text: &str) -> Result<f64, ParamError> {
    Value::parse(name, text)?.real(name)
}

/// Point i of n from lo to hi (both ends exact), evenly or geometrically spaced.
pub fn spaced(lo: f64, hi: f64, i: usize, n: usize, log: bool) -> f64 {
    if n == 1 || i == 0 {
        return lo;
    }
    if i + 1 == n {
        return hi;
    }
    let t = i as f64 / (n - 1) as f64;
    if log {
        (lo.ln() + (hi.ln() - lo.ln()) * t).exp()
    } else {
        lo + (hi - lo) * t
    }
}

/// `lo:hi` or `lo:hi:log`, checked; the log flag.
fn range(name: &str, lo: &str, hi: &str, log: Option<&str>) -> Result<(f64, f64, bool), ParamError> {
    let (lo, hi) = (number(name, lo)?, number(name, hi)?);
    let log = match log {
        None => false,
        Some("log") => true,
        Some(other) => return Err(ParamError::new(name, format!("unknown spacing `{other}` (expected log)"))),
    };
    if !(lo.is_finite() && hi.is_finite()) || (log && !(lo > 0.0 && hi > 0.0)) {
        return Err(ParamError::new(name, format!("bad range {lo}..{hi} (log spacing needs both ends > 0)")));
    }
    Ok((lo, hi, log))
}

/// One grid dimension: a parameter and its values.
#[derive(Clone, Debug, PartialEq)]
pub struct Axis {
    pub name: String,
    pub values: Vec<Value>,
}

impl Axis {
    /// `name=v1,v2,...` (numbers, or algorithm names), or `name=lo:hi:n[:log]`: n points from lo
    /// to hi inclusive, evenly (or geometrically) spaced.
    pub fn parse(spec: &str) -> Result<Self, ParamError> {
        let (name, rest) = split_spec(spec)?;
        let parts: Vec<&str> = rest.split(':').collect();
        let values = match parts.as_slice() {
            [lo, hi, n, log @ ..] if log.len() <= 1 && !is_choice(name) => {
                let (lo, hi, log) = range(name, lo, hi, log.first().copied())?;
                let n: usize = n
                    .trim()
                    .parse()
                    .ok()
                    .filter(|n| *n >= 1)
                    .ok_or_else(|| ParamError::new(name, format!("`{n}` is not a count >= 1")))?;
                (0..n).map(|i| Value::Real(spaced(lo, hi, i, n, log))).collect()
            }
            [list] => list.split(',').map(|v| Value::parse(name, v)).collect::<Result<Vec<_>, _>>()?,
            _ => return Err(ParamError::new(name, format!("`{rest}`: expected v1,v2,... or lo:hi:n[:log]"))),
        };
        Ok(Self { name: name.into(), values })
    }
}

/// How a random parameter is drawn.
#[derive(Clone, Debug, PartialEq)]
pub enum Distribution {
    /// Uniform on [lo, hi), or log-uniform when `log`.
    Uniform { lo: f64, hi: f64, log: bool },
    /// One of the values, each equally likely.
    Choice(Vec<Value>),
}

/// A randomly sampled parameter.
#[derive(Clone, Debug, PartialEq)]
pub struct RandomAxis {
    pub name: String,
    pub distribution: Distribution,
}

impl RandomAxis {
    /// `name=lo:hi[:log]` (uniform, or log-uniform) or `name=v1,v2,...` (a choice).
    pub fn parse(spec: &str) -> Result<Self, ParamError> {
        let (name, rest) = split_spec(spec)?;
        let parts: Vec<&str> = rest.split(':').collect();
        let distribution = match parts.as_slice() {
            [lo, hi, log @ ..] if log.len() <= 1 && !is_choice(name) => {
                let (lo, hi, log) = range(name, lo, hi, log.first().copied())?;
                Distribution::Uniform { lo, hi, log }
            }
            [list] => Distribution::Choice(list.split(',').map(|v| Value::parse(name, v)).collect::<Result<_, _>>()?),
            _ => return Err(ParamError::new(name, format!("`{rest}`: expected lo:hi[:log] or v1,v2,..."))),
        };
        Ok(Self { name: name.into(), distribution })
    }
}

/// SplitMix64 (Steele, Lea & Flood 2014): small, fast and fully determined by its seed.
#[derive(Clone, Debug)]
pub struct SplitMix64(u64);

impl SplitMix64 {
    pub fn new(seed: u64) -> Self {
        Self(seed)
    }

    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform on [0, 1), 53 random bits.
    pub fn next_f64(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }

    fn draw(&mut self, d: &Distribution) -> Value {
        let u = self.next_f64();
        match d {
            Distribution::Uniform { lo, hi, log: false } => Value::Real(lo + (hi - lo) * u),
            Distribution::Uniform { lo, hi, log: true } => Value::Real((lo.ln() + (hi.ln() - lo.ln()) * u).exp()),
            Distribution::Choice(values) => values[((u * values.len() as f64) as usize).min(values.len() - 1)],
        }
    }
}

/// What to run: fixed settings, a grid, and random draws per grid point.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Sweep {
    /// Applied to every case, first.
    pub fixed: Vec<(String, Value)>,
    /// Cartesian product, the first axis varying slowest.
    pub grid: Vec<Axis>,
    /// Drawn `samples` times for each grid point (a single point when `grid` is empty).
    pub random: Vec<RandomAxis>,
    pub samples: usize,
    pub seed: u64,
}

/// One case: its number in the sweep and its assignments, in [`Sweep::columns`] order.
#[derive(Clone, Debug, PartialEq)]
pub struct Case {
    pub index: usize,
    pub values: Vec<(String, Value)>,
}

impl Sweep {
    /// The parameter names of every case, in order: fixed, grid, random.
    pub fn columns(&self) -> Vec<String> {
        let fixed = self.fixed.iter().map(|(n, _)| n.clone());
        fixed
            .chain(self.grid.iter().map(|a| a.name.clone()))
            .chain(self.random.iter().map(|a| a.name.clone()))
            .collect()
    }

    /// All cases, grid-major; the random draws come from one generator seeded with `seed`, in
    /// case order, so they do not depend on how the cases are later run.
    pub fn cases(&self) -> Result<Vec<Case>, ParamError> {
        let columns = self.columns();
        if let Some((i, name)) = columns.iter().enumerate().find(|(i, n)| columns[..*i].contains(n)) {
            return Err(ParamError::new(name.clone(), format!("given twice (column {})", i + 1)));
        }
        if let Some(a) = self.grid.iter().find(|a| a.values.is_empty()) {
            return Err(ParamError::new(a.name.clone(), "has no values"));
        }
        if let Some(a) = self.random.iter().find(|a| matches!(&a.distribution, Distribution::Choice(v) if v.is_empty()))
        {
            return Err(ParamError::new(a.name.clone(), "has no values"));
        }
        let draws = match (self.random.is_empty(), self.samples) {
            (true, 0) => 1,
            (true, _) => return Err(ParamError::new("samples", "needs at least one random parameter")),
            (false, 0) => return Err(ParamError::new("samples", "random parameters need samples >= 1")),
            (false, n) => n,
        };
        let points: usize = self.grid.iter().map(|a| a.values.len()).product();
        let mut rng = SplitMix64::new(self.seed);
        let mut cases = Vec::with_capacity(points * draws);
        for point in 0..points {
            // Mixed-radix digits of `point`, the last axis fastest.
            let mut rest = point;
            let mut grid_values = vec![Value::Real(0.0); self.grid.len()];
            for (k, axis) in self.grid.iter().enumerate().rev() {
                grid_values[k] = axis.values[rest % axis.values.len()];
                rest /= axis.values.len();
            }
            for _ in 0..draws {
                let values = self
                    .fixed
                    .iter()
                    .map(|(n, v)| (n.clone(), *v))
                    .chain(self.grid.iter().zip(&grid_values).map(|(a, v)| (a.name.clone(), *v)))
                    .chain(self.random.iter().map(|a| (a.name.clone(), rng.draw(&a.distribution))))
                    .collect();
                cases.push(Case { index: cases.len(), values });
            }
        }
        Ok(cases)
    }
}

impl Case {
    /// The plant and controller parameters of this case (not yet validated).
    pub fn params(&self) -> Result<(PlantParams, ControllerParams), ParamError> {
        let mut plant = PlantParams::default();
        let mut ctrl = ControllerParams::default();
        let mut model_error = 1.0;
        // The plant first: the controller's model follows it unless a case sets `model_…`.
        for (name, value) in &self.values {
            if let Some(d) = plant_parameter(name) {
                assign(d, &mut plant, *value)?;
            }
        }
        let aero = &mut plant.aero;
        ctrl.model = Aero { alpha: aero.alpha, c: aero.c, d: aero.d, ..Aero::default() };
        // `sets` before the groups' elements, which it resets.
        if let Some((name, value)) = self.values.iter().find(|(n, _)| n == "sets") {
            let v = value.real(name)?;
            let (lo, hi) = (*crate::fuzzy::SETS.start(), *crate::fuzzy::SETS.end());
            if !(v.fract() == 0.0 && (lo as f64..=hi as f64).contains(&v)) {
                return Err(ParamError::new(name, format!("must be a whole number in {lo}..={hi} (got {v})")));
            }
            let m = ControllerParams::with_sets(v as usize);
            (ctrl.sets, ctrl.c0, ctrl.sigma0) = (m.sets, m.c0, m.sigma0);
        }
        for (name, value) in &self.values {
            let name = name.as_str();
            if let Some(d) = controller_parameter(name) {
                assign(d, &mut ctrl, *value)?;
            } else if name == "model_error" {
                model_error = value.real(name)?;
            } else if plant_parameter(name).is_none() && !OWN_PARAMETERS.contains(&name) {
                return Err(not_a_parameter(name));
            }
        }
        if model_error != 1.0 {
            if !model_error.is_finite() {
                return Err(ParamError::new("model_error", format!("must be finite (got {model_error})")));
            }
            aero.a = table_coefficients(aero.alpha)?.map(|a| model_error * a);
            aero.custom_coefficients = true;
        }
        Ok((plant, ctrl))
    }
}

impl Case {
    /// The communication grid and ordering of this case: `default`'s step and Gauss–Seidel unless
    /// the case sets `step` or `ordering` (the grid is not yet validated).
    pub fn master(&self, default: Grid) -> Result<(Grid, Ordering), ParamError> {
        let (mut grid, mut ordering) = (default, Ordering::GaussSeidel);
        for (name, value) in &self.values {
            match (name.as_str(), value) {
                ("step", v) => grid.step = v.real(name)?,
                ("ordering", Value::Ordering(o)) => ordering = *o,
                ("ordering", v) => return Err(ParamError::new(name, format!("takes gauss-seidel or jacobi, not {v}"))),
                _ => {}
            }
        }
        Ok((grid, ordering))
    }
}

/// Sets the declared parameter `d` of `host` to `value`; a group's element `name[i,j]` is set j
/// of input i whatever the number of sets.
fn assign<H>(d: &Param<H>, host: &mut H, value: Value) -> Result<(), ParamError> {
    match (d.access, value, &d.group) {
        (_, Value::Real(v), Some(g)) => {
            let values = (g.values_mut)(host);
            let (per_row, m) = (params::GROUP_SETS, values.len() / g.rows);
            values[g.index / per_row * m + g.index % per_row] = v;
        }
        (Access::Real { set, .. }, Value::Real(v), None) => set(host, v),
        (Access::Boolean { set, .. }, Value::Boolean(b), _) => set(host, b),
        (Access::Choice { set, .. }, Value::Algorithm(a), _) => set(host, a as i32),
        (Access::Choice { .. }, Value::Real(v), _) => {
            return Err(ParamError::new(d.name, format!("takes mfsmc, afsmc or smc, not {v}")))
        }
        (_, v, _) => return Err(ParamError::new(d.name, format!("takes a number, not {v}"))),
    }
    Ok(())
}

/// How a case ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Status {
    /// The run reached its stop time.
    Ok,
    /// The plant's state escaped (runaway).
    Runaway,
    /// The plant could not resolve a communication step (more internal steps than its budget,
    /// or its step size collapsed).
    Substeps,
    /// The controller refused (non-finite output or adaptive states).
    Controller,
    /// A parameter was refused before the run.
    Invalid,
}

impl Status {
    pub fn name(self) -> &'static str {
        match self {
            Status::Ok => "ok",
            Status::Runaway => "runaway",
            Status::Substeps => "substeps",
            Status::Controller => "controller",
            Status::Invalid => "invalid",
        }
    }
}

/// Why a case did not finish: status, time of the refused step (none if invalid), message.
#[derive(Clone, Debug, PartialEq)]
pub struct Failure {
    pub status: Status,
    pub time: Option<f64>,
    pub reason: String,
}

impl From<SimError> for Failure {
    fn from(e: SimError) -> Self {
        let reason = e.to_string();
        let (status, time) = match &e {
            SimError::Param(_) => (Status::Invalid, None),
            SimError::Plant { error, .. } => match error.cause {
                PlantFailure::Runaway => (Status::Runaway, Some(error.step_start)),
                PlantFailure::Unresolvable(_) => (Status::Substeps, Some(error.step_start)),
            },
            SimError::Controller { error, .. } => (Status::Controller, Some(error.time)),
        };
        Self { status, time, reason }
    }
}

/// A case and its result.
#[derive(Clone, Debug, PartialEq)]
pub struct Outcome {
    pub case: Case,
    pub result: Result<RunMetrics, Failure>,
}

/// The metric columns of the CSV, after the case number and the parameters.
pub const METRIC_COLUMNS: [&str; 10] = [
    "status",
    "settling_position",
    "settling_velocity",
    "rms_e1",
    "peak_u",
    "chattering",
    "max_approx_error",
    "finite",
    "fail_time",
    "reason",
];

/// The CSV header for cases with parameter `columns`.
pub fn csv_header(columns: &[String]) -> String {
    let mut names = vec!["case".to_string()];
    names.extend(columns.iter().cloned());
    names.extend(METRIC_COLUMNS.iter().map(|c| c.to_string()));
    names.join(",")
}

impl Outcome {
    /// One CSV row: metrics in shortest round-trip form, `inf` for a settling time never
    /// reached, empty metrics after a failure; the reason quoted.
    pub fn csv_row(&self) -> String {
        let mut row = vec![self.case.index.to_string()];
        row.extend(self.case.values.iter().map(|(_, v)| v.to_string()));
        let settle = |t: Option<f64>| plain(t.unwrap_or(f64::INFINITY));
        match &self.result {
            Ok(m) => row.extend([
                Status::Ok.name().to_string(),
                settle(m.settling_position),
                settle(m.settling_velocity),
                plain(m.rms_e1),
                plain(m.peak_u),
                plain(m.chattering),
                plain(m.max_approx_error),
                m.finite.to_string(),
                String::new(),
                String::new(),
            ]),
            Err(f) => {
                row.push(f.status.name().to_string());
                row.extend(std::iter::repeat_n(String::new(), 7));
                row.push(f.time.map_or(String::new(), plain));
                row.push(format!("\"{}\"", f.reason.replace('"', "\"\"")));
            }
        }
        row.join(",")
    }
}

/// Runs one case over the communication grid `grid` (its step unless the case sets `step`); the
/// failure time is the nominal time of the refused point ([`Grid::time`]).
pub fn run_case(case: &Case, grid: Grid) -> Outcome {
    let run = || -> Result<RunMetrics, Failure> {
        let (grid, ordering) = case.master(grid).map_err(|e| Failure::from(SimError::Param(e)))?;
        let (plant, ctrl) = case.params().map_err(|e| Failure::from(SimError::Param(e)))?;
        // The figures as the samples come ([`RunningMetrics`]): a run's samples are not kept.
        let mut figures = RunningMetrics::new(grid.time(grid.steps()));
        match simulate_observed(&plant, &ctrl, grid, ordering, |s| figures.push(s)) {
            Ok(()) => Ok(figures.finish()),
            Err(e) => {
                let mut failure = Failure::from(e);
                failure.time = failure.time.map(|t| grid.time((t / grid.step).round() as usize));
                Err(failure)
            }
        }
    };
    Outcome { case: case.clone(), result: run() }
}

/// Runs `cases` on `jobs` threads (0: one per core), calling `progress` as each case finishes;
/// the outcomes are in case order whatever the number of threads. Refused if `grid` stops before
/// the end of the RMS e1 window ([`metrics::cover_window`]).
pub fn run(cases: &[Case], grid: Grid, jobs: usize, progress: impl Fn() + Sync) -> Result<Vec<Outcome>, String> {
    metrics::cover_window(grid.stop).map_err(|e| e.to_string())?;
    let pool = rayon::ThreadPoolBuilder::new().num_threads(jobs).build().map_err(|e| e.to_string())?;
    Ok(pool.install(|| {
        cases
            .par_iter()
            .map(|case| {
                let outcome = run_case(case, grid);
                progress();
                outcome
            })
            .collect()
    }))
}
