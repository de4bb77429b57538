//! Reference material of each archive, in the FMI-LS-REF layout of the Modelica Reference FMUs
//! (`extra/org.fmi-standard.fmi-ls-ref/`): the manifest, `<id>_out.csv` (the default experiment,
//! inputs at their start values, as the Reference FMUs ship it) and `experiments.xml`
//! (MA-HS-Experiments) with one experiment per [`Case`]: start values (SSV), stimuli and
//! reference outputs (CSV, FMI Cross-Check rules) and `<case>_ref.opt` (experiment and the
//! comparison tolerances, Cross-Check format).
//!
//! The same files go into the FMI 2.0 and the FMI 3.0 archive: FMI-LS-REF is written for both
//! versions and names no version-specific file; every name used is a scalar in both.
//!
//! Everything is computed here, at build time, by the Rust core with the FMUs' semantics: at each
//! communication point t_k the inputs are the stimuli interpolated linearly at t_k (as FMPy
//! applies them), the outputs are read, then the step to t_k+1 is taken with the inputs held.
//! FMPy and fmusim read the outputs of t_k before they set the inputs of t_k; the controller's
//! stimuli ([`Table::held`]) make the two orders record the same outputs, and the plant's outputs
//! depend on its state only. The plant's cases are open loops that stay small, driven by a known
//! stimulus piecewise linear between its rows, so a Model Exchange importer interpolating it
//! reads the same function; their `_ref.opt` states the ME tolerances too. Every stimulus file
//! names every input of its FMU (those a case leaves out at their start value 0).

use std::fmt::Write as _;

use fmi_layer::{BaseType, Causality, Model};
use wingrock::{
    cases::paper_cases,
    integrate::Tolerances,
    sim::{simulate, Grid},
    Aero, Controller, ControllerParams, Input, Plant, PlantParams, Reference,
};
use wingrock_fmus::{ControllerFmu, PlantFmu, DEFAULT_EXPERIMENT};

use crate::{package::Entry, ssp};

/// Folder of the layered standard inside the archive.
pub const DIR: &str = "extra/org.fmi-standard.fmi-ls-ref";
const LS_VERSION: &str = "1.0.0-alpha.1";
/// The fixed description the FMI-LS-REF manifest schema requires.
const LS_DESCRIPTION: &str = "Layered Standard providing information on related files included in an FMU.";
const NS_LS: &str = "http://fmi-standard.org/fmi-ls-manifest";
const NS_EXPERIMENTS: &str = "http://modelica.org/HSExperiments1/HSExperiments";

/// Communication points per recorded output row (1 ms steps, 10 ms rows).
const THIN: usize = 10;
/// Comparison: |y - y_ref| <= ATOL + RTOL·|y_ref| at every row.
pub const RTOL: f64 = 1e-6;
pub const ATOL: f64 = 1e-9;

/// A time series: `time` and the named columns, one row per recorded instant.
#[derive(Clone, Debug, PartialEq)]
pub struct Table {
    pub columns: Vec<&'static str>,
    /// Each row: time, then one value per column.
    pub rows: Vec<Vec<f64>>,
}

impl Table {
    fn new(columns: &[&'static str]) -> Self {
        Table { columns: columns.to_vec(), rows: Vec::new() }
    }

    /// Column `c` linearly interpolated at `t` (clamped to the ends), as FMPy interpolates inputs.
    fn at(&self, c: usize, t: f64) -> f64 {
        let i = self.rows.partition_point(|r| r[0] <= t);
        match i {
            0 => self.rows[0][c + 1],
            _ if i == self.rows.len() => self.rows[i - 1][c + 1],
            _ => {
                let (a, b) = (&self.rows[i - 1], &self.rows[i]);
                a[c + 1] + (b[c + 1] - a[c + 1]) * (t - a[0]) / (b[0] - a[0])
            }
        }
    }

    /// The stimuli that hold each recorded row's values (every [`THIN`]th row of a table with a
    /// row per communication point) over the next [`THIN`] points, from `start` (the inputs' start
    /// values) at time 0: the value changes only between a recorded point t_k and t_k + h, on a
    /// ramp no communication point lies on. So every communication point reads the held value
    /// (linear interpolation or sample-and-hold alike), and at each recorded point the inputs equal
    /// those of the point before: outputs recorded there are the same whether a master records
    /// them before or after it sets the inputs of that point (FMPy and fmusim record before).
    fn held(&self, start: &[f64], h: f64) -> Table {
        let mut rows = vec![std::iter::once(0.0).chain(start.iter().copied()).collect::<Vec<_>>()];
        let recorded: Vec<&Vec<f64>> = self.rows.iter().step_by(THIN).collect();
        for pair in recorded.windows(2) {
            let values: Vec<f64> = pair[0][1..].iter().map(|&v| round_printed(v)).collect();
            for t in [pair[0][0] + h, pair[1][0]] {
                rows.push(std::iter::once(round_time(t)).chain(values.iter().copied()).collect());
            }
        }
        Table { columns: self.columns.clone(), rows }
    }

    /// The FMI Cross-Check CSV: quoted names, `time` first, numbers in C notation.
    pub fn csv(&self) -> String {
        let mut s = String::from("\"time\"");
        for c in &self.columns {
            write!(s, ",\"{c}\"").unwrap();
        }
        s.push('\n');
        for r in &self.rows {
            write!(s, "{}", r[0]).unwrap();
            for v in &r[1..] {
                write!(s, ",{v:.7e}").unwrap();
            }
            s.push('\n');
        }
        s
    }
}

/// One reference experiment of one FMU.
#[derive(Clone, Debug)]
pub struct Case {
    /// File-name stem, e.g. `alpha25_small`.
    pub name: String,
    pub description: String,
    /// Real parameters set before initialization (FMU variable names).
    pub start_values: Vec<(&'static str, f64)>,
    pub stop: f64,
    pub step: f64,
    pub stimuli: Option<Table>,
    pub outputs: Table,
    /// The comparison tolerances (relative, absolute) of a Model Exchange replay with a
    /// variable-step solver at [`ME_SOLVER_RTOL`], if the case states them.
    pub me: Option<(f64, f64)>,
}

impl Case {
    /// The experiment's `tolerance`: the model description's, else the relative tolerance of
    /// the plant's integrator (which Co-Simulation uses whatever the master asks).
    pub fn tolerance(&self) -> f64 {
        DEFAULT_EXPERIMENT.tolerance.unwrap_or(Tolerances::default().rtol)
    }

    /// `<case>_ref.opt` in the FMI Cross-Check format; `RelTol`/`AbsTol` are the comparison's
    /// in Co-Simulation, and a case with Model Exchange tolerances adds `MERelTol`/`MEAbsTol`
    /// and the solver's relative tolerance they hold for, `MESolverRelTol`.
    pub fn ref_opt(&self) -> String {
        let mut opt = self.ref_opt_with(self.step, RTOL, ATOL);
        if let Some((rtol, atol)) = self.me {
            write!(opt, "MERelTol, {rtol:e}\nMEAbsTol, {atol:e}\nMESolverRelTol, {ME_SOLVER_RTOL:e}\n").unwrap();
        }
        opt
    }

    /// `_ref.opt` with another step (0: a variable-step solver) and comparison tolerances.
    pub fn ref_opt_with(&self, step: f64, rtol: f64, atol: f64) -> String {
        let interval = self.outputs.rows.get(1).map_or(self.step, |r| r[0]);
        format!(
            "StartTime, 0.0\nStopTime, {}\nStepSize, {step}\nRelTol, {rtol:e}\nAbsTol, {atol:e}\nOutputIntervalLength, {interval}\n",
            self.stop
        )
    }
}

const PLANT_OUTPUTS: [&str; 3] = ["phi", "p", "f"];
const CONTROLLER_OUTPUTS: [&str; 5] = ["u", "s", "e1", "e2", "f_hat"];

/// The communication points of `grid` with a flag: recorded (every [`THIN`]th and the last).
fn points(grid: Grid) -> impl Iterator<Item = (f64, Option<f64>, bool)> {
    grid.points().enumerate().map(|(k, (t, h))| (t, h, k % THIN == 0 || h.is_none()))
}

/// The plant alone, `u` from `stimuli` (column 0) or 0.
fn run_plant(params: &PlantParams, stimuli: Option<&Table>, grid: Grid) -> Result<Table, String> {
    let mut plant = Plant::new(params).map_err(|e| e.to_string())?;
    let mut out = Table::new(&PLANT_OUTPUTS);
    for (t, h, record) in points(grid) {
        if record {
            out.rows.push(vec![round_time(t), plant.phi, plant.p, plant.f()]);
        }
        if let Some(h) = h {
            let u = stimuli.map_or(0.0, |s| s.at(0, t));
            plant.step(t, h, Input::held(u), Input::held(0.0)).map_err(|e| e.to_string())?;
        }
    }
    Ok(out)
}

/// The controller alone, φ and p from `stimuli` (columns 0, 1) or 0.
fn run_controller(params: &ControllerParams, stimuli: Option<&Table>, grid: Grid) -> Result<Table, String> {
    let mut ctrl = Controller::new(params.clone()).map_err(|e| e.to_string())?;
    let mut out = Table::new(&CONTROLLER_OUTPUTS);
    for (t, h, record) in points(grid) {
        let (phi, p) = stimuli.map_or((0.0, 0.0), |s| (s.at(0, t), s.at(1, t)));
        let y = ctrl.checked_sample(t, phi, p, Reference::default()).map_err(|e| e.to_string())?;
        if record {
            out.rows.push(vec![round_time(t), y.u, y.s, y.e1, y.e2, y.f_hat]);
        }
        if let Some(h) = h {
            ctrl.advance(t, h).map_err(|e| e.to_string())?;
        }
    }
    Ok(out)
}

/// `v` as [`Table::csv`] prints it (8 significant digits), read back.
fn round_printed(v: f64) -> f64 {
    format!("{v:.7e}").parse().expect("a printed f64")
}

/// The time of a recorded row to the microsecond (the accumulated clock's last bits dropped).
fn round_time(t: f64) -> f64 {
    (t * 1e6).round() / 1e6
}

fn default_grid() -> Grid {
    Grid { step: DEFAULT_EXPERIMENT.step_size, stop: DEFAULT_EXPERIMENT.stop_time }
}

/// The controller's inputs φ, p recorded from the closed loop of a paper case, [`Table::held`]
/// from their start values 0.
fn closed_loop(plant: &PlantParams) -> Result<Table, String> {
    let grid = default_grid();
    let samples = simulate(plant, &ControllerParams::default(), grid).map_err(|e| e.to_string())?;
    let mut y = Table::new(&["phi", "p"]);
    for s in &samples {
        y.rows.push(vec![round_time(s.t), s.phi, s.p]);
    }
    Ok(y.held(&[0.0, 0.0], grid.step))
}

/// The plant's start values that make `plant` (only α, φ0, p0 vary between the cases).
fn plant_start_values(plant: &PlantParams) -> Vec<(&'static str, f64)> {
    vec![("alpha", plant.aero.alpha), ("phi0", plant.phi0), ("p0", plant.p0)]
}

/// Open-loop limit cycle: α = 25 deg, no control, no disturbance, started on the cycle (its φ
/// amplitude, 0.588 rad, from a 1000 s run), over two periods (45 s each): its phase drifts with
/// any change of the numerics, so a longer horizon compares phases rather than the cycle.
pub const LIMIT_CYCLE: (&str, f64, f64) = ("open_loop_limit_cycle", 0.588, 0.0);
const LIMIT_CYCLE_GRID: Grid = Grid { step: 0.01, stop: 90.0 };

/// The plant's open-loop cases: per α, the horizon (s) over which the unstable open loop, started
/// at [`OPEN_LOOP_START`] with the disturbance on and driven by [`open_loop_stimulus`], stays
/// small (well below its escape or its limit cycle), so the replay is well-conditioned.
const OPEN_LOOP: [(f64, f64); 3] = [(15.0, 10.0), (21.5, 20.0), (25.0, 20.0)];
/// φ0 (rad), p0 (rad/s) of the open-loop cases.
const OPEN_LOOP_START: (f64, f64) = (0.01, 0.0);
/// The open-loop stimulus u = A·sin(ω·t): amplitude A (rad/s²), ω (rad/s), one row per 10 ms.
const OPEN_LOOP_U: (f64, f64, f64) = (0.05, 2.0, 0.01);
/// Comparison tolerances of an open-loop case's Model Exchange replay (CVode at
/// [`ME_SOLVER_RTOL`]): the ME importer interpolates u linearly between the rows where
/// Co-Simulation holds the sample of each communication point over its step, a delay of half a
/// step (0.5 ms) of the sinusoid: the core's run with u ramped instead of held differs from the
/// references by up to 2.7e-5 in φ and p, FMPy's CVode misses them by 1.6e-5 to 2.9e-5 at 1e-10
/// and 1e-11 (1.2e-4 at 1e-9; mxstep at 1e-12), so the bound is about 3 times the floor.
const ME_RTOL: f64 = 1e-3;
const ME_ATOL: f64 = 1e-4;
/// The limit cycle's ME tolerances: no input, so CVode's accuracy over the cycle's periods sets
/// them (FMPy's CVode at 1e-10 misses by up to 2e-8 in φ).
const LIMIT_CYCLE_ME: (f64, f64) = (1e-6, 1e-7);
/// The relative tolerance of the variable-step solver the ME tolerances are stated for.
pub const ME_SOLVER_RTOL: f64 = 1e-10;

/// The open-loop stimulus, piecewise linear between its rows (so linear interpolation, which
/// FMPy applies in both interfaces, reproduces it exactly), the values rounded as printed.
fn open_loop_stimulus(stop: f64) -> Table {
    let (a, omega, dt) = OPEN_LOOP_U;
    let mut u = Table::new(&["u"]);
    let n = (stop / dt).round() as usize;
    u.rows =
        (0..=n).map(|k| k as f64 * dt).map(|t| vec![round_time(t), round_printed(a * (omega * t).sin())]).collect();
    u
}

/// The plant's open-loop case at `alpha` over `stop` s (the name says the α, as the paper cases).
fn open_loop_case(alpha: f64, stop: f64) -> Result<Case, String> {
    let (phi0, p0) = OPEN_LOOP_START;
    let (a, omega, _) = OPEN_LOOP_U;
    let plant = PlantParams { aero: Aero { alpha, ..Aero::default() }, phi0, p0, ..PlantParams::default() };
    let grid = Grid { step: DEFAULT_EXPERIMENT.step_size, stop };
    let u = open_loop_stimulus(stop);
    Ok(Case {
        name: format!("alpha{}_open_loop", alpha.to_string().replace('.', "p")),
        description: format!(
            "Plant alone, open loop: alpha = {alpha} deg, phi0 = {phi0} rad, p0 = {p0} rad/s, disturbance on, \
             u = {a}*sin({omega}*t) piecewise linear between its rows, {stop} s"
        ),
        start_values: plant_start_values(&plant),
        stop,
        step: grid.step,
        outputs: run_plant(&plant, Some(&u), grid)?,
        stimuli: Some(covering::<PlantFmu>(u)),
        me: Some((ME_RTOL, ME_ATOL)),
    })
}

/// The reference cases of one FMU: for the controller the six paper cases (φ, p recorded from
/// the closed loop under the default controller); for the plant, which open loop is unstable,
/// an open-loop case per α ([`OPEN_LOOP`]) and the limit cycle.
pub fn cases(model_identifier: &str) -> Result<Vec<Case>, String> {
    if model_identifier == PlantFmu::MODEL_IDENTIFIER {
        let mut cases =
            OPEN_LOOP.iter().map(|&(alpha, stop)| open_loop_case(alpha, stop)).collect::<Result<Vec<_>, _>>()?;
        cases.push(limit_cycle_case()?);
        return Ok(cases);
    }
    let grid = default_grid();
    paper_cases()
        .into_iter()
        .map(|pc| {
            let y = closed_loop(&pc.plant)?;
            let what = format!("alpha = {} deg, phi0 = {} rad, p0 = {} rad/s", pc.alpha, pc.plant.phi0, pc.plant.p0);
            Ok(Case {
                name: pc.name,
                description: format!(
                    "Controller alone (default MF-SMC); phi, p from 0, then recorded from the closed loop every \
                     10 ms and held, {what}"
                ),
                start_values: Vec::new(),
                stop: grid.stop,
                step: grid.step,
                outputs: run_controller(&ControllerParams::default(), Some(&y), grid)?,
                stimuli: Some(covering::<ControllerFmu>(y)),
                me: None,
            })
        })
        .collect()
}

/// The open-loop limit cycle (α = 25 deg, u = 0, no disturbance).
fn limit_cycle_case() -> Result<Case, String> {
    let (name, phi0, p0) = LIMIT_CYCLE;
    let plant =
        PlantParams { aero: Aero { alpha: 25.0, ..Aero::default() }, ad: 0.0, phi0, p0, ..PlantParams::default() };
    let mut start_values = plant_start_values(&plant);
    start_values.push(("Ad", 0.0));
    Ok(Case {
        name: name.into(),
        description: format!("Open-loop limit cycle: alpha = 25 deg, u = 0, no disturbance, phi0 = {phi0} rad"),
        start_values,
        stop: LIMIT_CYCLE_GRID.stop,
        step: LIMIT_CYCLE_GRID.step,
        outputs: run_plant(&plant, None, LIMIT_CYCLE_GRID)?,
        stimuli: None,
        me: Some(LIMIT_CYCLE_ME),
    })
}

/// The default experiment (default parameters, inputs at their start values 0), as the
/// Reference FMUs' `<id>_out.csv`.
pub fn default_result(model_identifier: &str) -> Result<Table, String> {
    if model_identifier == PlantFmu::MODEL_IDENTIFIER {
        run_plant(&PlantParams::default(), None, default_grid())
    } else {
        run_controller(&ControllerParams::default(), None, default_grid())
    }
}

/// The experiment of the FMI Cross-Check tree: no start values (the Cross-Check has none) and
/// stimuli naming every input of the FMU (the rules ask for them), the ones a case leaves out
/// at their start value 0. The plant: its default experiment (inputs 0), which a Model Exchange
/// importer reproduces too (the recorded closed-loop `u` is held over each communication step,
/// which ME's interpolated inputs are not). The controller: the paper case with the default
/// α, φ0, p0, its φ and p recorded from the closed loop (ME samples them at its time events).
pub fn cross_check_case(model_identifier: &str) -> Result<Case, String> {
    let case = if model_identifier == PlantFmu::MODEL_IDENTIFIER {
        let grid = default_grid();
        Case {
            name: "default".into(),
            description: "Plant alone, default experiment: alpha = 25 deg, phi0 = 0.2 rad, p0 = 0.05 rad/s, u = 0, \
                          d_ext = 0, disturbance Ad*cos(omega_d*t)"
                .into(),
            start_values: Vec::new(),
            stop: grid.stop,
            step: grid.step,
            stimuli: Some(covering::<PlantFmu>(Table { columns: Vec::new(), rows: vec![vec![0.0], vec![grid.stop]] })),
            outputs: default_result(model_identifier)?,
            me: None,
        }
    } else {
        let default = PlantParams::default();
        let name = paper_cases()
            .into_iter()
            .find(|c| c.plant == default)
            .ok_or("no paper case has the default parameters")?
            .name;
        cases(model_identifier)?.into_iter().find(|c| c.name == name).ok_or_else(|| format!("no case {name}"))?
    };
    Ok(case)
}

/// `stimuli` with a column at the start value 0 for each input of `M` it leaves out, so an
/// importer finds every input in it.
fn covering<M: Model>(mut stimuli: Table) -> Table {
    for n in other_inputs::<M>(&stimuli.columns) {
        stimuli.columns.push(n);
        stimuli.rows.iter_mut().for_each(|r| r.push(0.0));
    }
    stimuli
}

/// The inputs of `M` not among `columns`.
fn other_inputs<M: Model>(columns: &[&str]) -> Vec<&'static str> {
    M::VARIABLES
        .iter()
        .filter(|v| v.causality == Causality::Input && !columns.contains(&v.name))
        .map(|v| v.name)
        .collect()
}

fn xml_escape(s: &str) -> String {
    s.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;").replace('"', "&quot;")
}

/// The real parameter `name` of `M` (to type and unit an SSV entry), or an error.
fn parameter<M: Model>(name: &str) -> Result<Option<&'static str>, String> {
    in_both_versions::<M>(name)?;
    M::VARIABLES
        .iter()
        .find(|v| v.name == name && v.causality == Causality::Parameter && v.access.base_type() == BaseType::Real)
        .map(|v| v.unit)
        .ok_or_else(|| format!("{} has no Real parameter {name}", M::MODEL_IDENTIFIER))
}

/// Checks that the columns of a case name variables of `M` of the right causality.
fn check_columns<M: Model>(table: &Table, causality: Causality) -> Result<(), String> {
    for c in &table.columns {
        in_both_versions::<M>(c)?;
        if !M::VARIABLES.iter().any(|v| v.name == *c && v.causality == causality) {
            return Err(format!("{}: {c} is not a {causality:?} variable", M::MODEL_IDENTIFIER));
        }
    }
    Ok(())
}

/// Checks that `name` is a scalar of `M`'s FMI 3.0 variables too: the FMI 2.0 and 3.0 archives
/// carry the same material, so it may name no array element (`theta[1]` is no FMI 3.0 name).
fn in_both_versions<M: Model>(name: &str) -> Result<(), String> {
    let views = fmi_layer::fmi3::view::variables::<M>()?;
    match views.iter().any(|v| v.name == name && v.shape == fmi_layer::fmi3::view::Shape::Scalar) {
        true => Ok(()),
        false => Err(format!(
            "{}: {name} is no scalar FMI 3.0 variable, but the reference material serves both FMI versions",
            M::MODEL_IDENTIFIER
        )),
    }
}

/// The input convention `experiments.xml` states for the cases of `id`.
fn convention(id: &str) -> &'static str {
    if id == PlantFmu::MODEL_IDENTIFIER {
        "Open-loop cases and the open-loop limit cycle, computed by the wingrock Rust core. Co-Simulation: at each \
         communication point t_k the stimulus u interpolated linearly at t_k is set and held over the step to \
         t_k+1 (the FMU holds its inputs); outputs recorded at t_k before or after the inputs of t_k are set are the \
         same, as the FMU computes them from its state. Model Exchange: u interpolated linearly at every solver \
         time (the stimulus is piecewise linear between its rows, so both interfaces read the same function); the \
         difference to the held input is what the MERelTol, MEAbsTol of the case's _ref.opt allow for, with a \
         variable-step solver at MESolverRelTol. Compare each row with |y - y_ref| &lt;= AbsTol + RelTol*|y_ref|."
    } else {
        "The paper's cases, computed by the wingrock Rust core with the stimuli interpolated linearly at each \
         communication point t_k and held over the step to t_k+1 (Co-Simulation). The controller's stimuli change \
         only between two communication points (a value held over 10 ms), so its outputs recorded at t_k are the \
         same whether a master records them before or after it sets the inputs of t_k. Compare each row with \
         |y - y_ref| &lt;= AbsTol + RelTol*|y_ref| of the case's _ref.opt"
    }
}

fn entries_of<M: Model>() -> Result<Vec<Entry>, String> {
    let id = M::MODEL_IDENTIFIER;
    let cases = cases(id)?;
    let out = default_result(id)?;
    check_columns::<M>(&out, Causality::Output)?;
    let mut files = vec![Entry::new(format!("{DIR}/{id}_out.csv"), out.csv())];
    let mut experiments = format!(
        "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<Experiments xmlns=\"{NS_EXPERIMENTS}\" name=\"{id}\" \
         description=\"{}\">\n",
        convention(id)
    );
    for c in &cases {
        check_columns::<M>(&c.outputs, Causality::Output)?;
        let n = &c.name;
        writeln!(
            experiments,
            "  <TransientExperiment name=\"{n}\" description=\"{}\" startTime=\"0\" stopTime=\"{}\" stepSize=\"{}\" tolerance=\"{:e}\">",
            xml_escape(&c.description),
            c.stop,
            c.step,
            c.tolerance()
        )
        .unwrap();
        if !c.start_values.is_empty() {
            let values = c
                .start_values
                .iter()
                .map(|(name, v)| Ok((*name, v.to_string(), parameter::<M>(name)?)))
                .collect::<Result<Vec<_>, String>>()?;
            files.push(Entry::new(format!("{DIR}/{n}/{n}.ssv"), ssp::parameter_set(n, "", &values, M::UNITS)?));
            writeln!(experiments, "    <Parameters source=\"{n}/{n}.ssv\"/>").unwrap();
        }
        if let Some(s) = &c.stimuli {
            check_columns::<M>(s, Causality::Input)?;
            files.push(Entry::new(format!("{DIR}/{n}/{n}_in.csv"), s.csv()));
            writeln!(experiments, "    <Stimuli source=\"{n}/{n}_in.csv\"/>").unwrap();
        }
        files.push(Entry::new(format!("{DIR}/{n}/{n}_ref.csv"), c.outputs.csv()));
        files.push(Entry::new(format!("{DIR}/{n}/{n}_ref.opt"), c.ref_opt()));
        writeln!(experiments, "    <References source=\"{n}/{n}_ref.csv\"/>\n  </TransientExperiment>").unwrap();
    }
    experiments.push_str("</Experiments>\n");
    let manifest = format!(
        "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<fmiReferences\n    xmlns:fmi-ls=\"{NS_LS}\"\n    \
         fmi-ls:fmi-ls-name=\"org.fmi-standard.fmi-ls-ref\"\n    fmi-ls:fmi-ls-version=\"{LS_VERSION}\"\n    \
         fmi-ls:fmi-ls-description=\"{LS_DESCRIPTION}\">\n    \
         <Related type=\"text/csv\" source=\"{id}_out.csv\" role=\"result\" description=\"Output of the default experiment\"/>\n    \
         <Related type=\"application/x-ma-hs-experiments\" source=\"experiments.xml\" role=\"experiment/validation\" \
         description=\"Reference experiments: start values, stimuli, reference outputs and comparison tolerances\"/>\n\
         </fmiReferences>\n"
    );
    files.insert(0, Entry::new(format!("{DIR}/fmi-ls-manifest.xml"), manifest));
    files.insert(1, Entry::new(format!("{DIR}/experiments.xml"), experiments));
    Ok(files)
}

/// The archive entries of the reference material of `M` (plant or controller).
pub fn entries<M: Model>() -> Result<Vec<Entry>, String> {
    match M::MODEL_IDENTIFIER {
        id if id == PlantFmu::MODEL_IDENTIFIER => entries_of::<PlantFmu>(),
        id if id == ControllerFmu::MODEL_IDENTIFIER => entries_of::<ControllerFmu>(),
        id => Err(format!("no reference material for {id}")),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn material_names_only_variables_of_both_versions() {
        let table = |c: &'static str| Table { columns: vec![c], rows: Vec::new() };
        check_columns::<ControllerFmu>(&table("u"), Causality::Output).unwrap();
        // An output of the FMI 2.0 table, but only an element of the FMI 3.0 array `theta`.
        let e = check_columns::<ControllerFmu>(&table("theta[1]"), Causality::Output).unwrap_err();
        assert!(e.contains("no scalar FMI 3.0 variable"), "{e}");
        assert!(parameter::<ControllerFmu>("c0[1,1]").is_err());
        assert_eq!(parameter::<PlantFmu>("phi0").unwrap(), Some("rad"));
    }

    #[test]
    fn interpolation_is_linear_and_clamped() {
        let t = Table { columns: vec!["u"], rows: vec![vec![0.0, 1.0], vec![1.0, 3.0]] };
        assert_eq!(t.at(0, 0.25), 1.5);
        assert_eq!(t.at(0, -1.0), 1.0);
        assert_eq!(t.at(0, 2.0), 3.0);
        assert_eq!(t.at(0, 1.0), 3.0);
    }

    #[test]
    fn plant_cases_stay_small_and_state_model_exchange_tolerances() {
        for c in cases(PlantFmu::MODEL_IDENTIFIER).unwrap() {
            assert!(c.me.is_some() && c.ref_opt().contains("MESolverRelTol"), "{}", c.name);
            let peak = c.outputs.rows.iter().map(|r| r[1].abs()).fold(0.0, f64::max);
            assert!(peak < 0.6, "{}: max |phi| = {peak}", c.name);
        }
    }

    #[test]
    fn limit_cycle_is_a_cycle() {
        // The amplitude of φ over the last two thirds changes by less than 1 %.
        let c = cases(PlantFmu::MODEL_IDENTIFIER).unwrap().pop().unwrap();
        let n = c.outputs.rows.len();
        let peak = |rows: &[Vec<f64>]| rows.iter().map(|r| r[1].abs()).fold(0.0, f64::max);
        let (a, b) = (peak(&c.outputs.rows[n / 3..2 * n / 3]), peak(&c.outputs.rows[2 * n / 3..]));
        assert!((a - b).abs() < 0.01 * b, "amplitudes {a} and {b}");
    }
}
