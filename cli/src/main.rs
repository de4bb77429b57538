//! `wingrock`: run the wing-rock closed loop, the open-loop plant, or the paper's study, in Rust.

use std::{
    fs,
    io::Write,
    path::{Path, PathBuf},
    process::ExitCode,
    time::Instant,
};

use clap::{Args, Parser, Subcommand};
use wingrock::{
    cases::paper_cases,
    metrics::{self, RunMetrics},
    number::plain,
    sim::{run_grid, run_open_loop_grid, simulate, Grid, OpenLoopSample, Ordering, Sample},
    sweep::{self, Status, Sweep},
    Algorithm, Controller, ControllerParams, Plant, PlantParams, Reference,
};

mod declared;
mod progress;
use declared::{Declared, Heading};
use progress::Progress;

#[derive(Parser)]
#[command(version, about = "Wing-rock roll plant and moving-fuzzy sliding-mode control (no FMI involved)")]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
#[allow(clippy::large_enum_variant)] // parsed once
enum Command {
    /// Closed loop with the FMUs' sampled-data semantics; writes t,phi,p,u,e1,e2,s,f,f_hat and
    /// prints a one-line summary (settling times, RMS e1, peak |u|) to standard error.
    Simulate {
        #[command(flatten)]
        plant: PlantArgs,
        #[command(flatten)]
        controller: ControllerArgs,
        #[command(flatten)]
        run: RunArgs,
        /// Master ordering: gauss-seidel (u_k from phi_k, p_k) or jacobi (all outputs read, then
        /// all inputs set: u_k from the previous point's phi, p).
        #[arg(long, default_value = "gauss-seidel", value_parser = parse_ordering)]
        ordering: Ordering,
    },
    /// The plant alone with u = 0 (e.g. the limit cycles); writes t,phi,p,f.
    OpenLoop {
        #[command(flatten)]
        plant: PlantArgs,
        #[command(flatten)]
        run: RunArgs,
    },
    /// Parameter sweep in parallel: one CSV row of docs/model.md §4 figures (or the failure) per case.
    Sweep(SweepArgs),
    /// The paper's six cases with all three algorithms: prints docs/model.md §4's figures, writes CSVs.
    Cases {
        /// Folder for `<case>_<algorithm>.csv`.
        #[arg(long, default_value = "results/rust", alias = "out_dir")]
        out_dir: PathBuf,
        /// Communication step (s).
        #[arg(long, default_value_t = 1e-3, allow_hyphen_values = true)]
        step: f64,
        /// Stop time (s): over 10, the start of the RMS e1 window 10-20 s (else an error); below
        /// 20 the RMS covers 10 s to the stop.
        #[arg(long, default_value_t = 20.0, allow_hyphen_values = true)]
        stop: f64,
    },
}

fn parse_ordering(text: &str) -> Result<Ordering, String> {
    text.parse()
}

/// Parameters are named as the FMUs name them (`-` for `_` accepted, case as declared: omega-d, M-f):
/// every parameter of both FMUs (Booleans true/false, the groups' elements as c0[1,2]) but the
/// controller's sample_period, plus `sets`, `model_error` (the plant runs model_error x the table
/// row at alpha; the smc model keeps the row), and the master's `step` (s) and `ordering`
/// (gauss-seidel, jacobi; default gauss-seidel). The smc model (model_alpha, model_C, model_D)
/// follows the plant's alpha, C and D unless a case sets them. Prints the case count, then
/// progress (a bar on a terminal, else a line every 10 % or 10 s); fails if every case is invalid.
#[derive(Args)]
#[command(after_help = format!("Parameters: {}.", sweep::parameter_names().join(", ")))]
struct SweepArgs {
    /// Grid axis, repeatable (first slowest): name=v1,v2,... or name=lo:hi:n[:log].
    #[arg(long, allow_hyphen_values = true)]
    grid: Vec<String>,
    /// Random parameter, repeatable: name=lo:hi[:log] (uniform) or name=v1,v2,... (a choice).
    #[arg(long, allow_hyphen_values = true)]
    random: Vec<String>,
    /// Random draws per grid point.
    #[arg(long, default_value_t = 0, allow_hyphen_values = true)]
    samples: usize,
    /// Seed of the random draws.
    #[arg(long, default_value_t = 0, allow_hyphen_values = true)]
    seed: u64,
    /// Fixed setting for every case, repeatable: name=value.
    #[arg(long, allow_hyphen_values = true)]
    set: Vec<String>,
    /// Worker threads (0: one per core).
    #[arg(long, default_value_t = 0, allow_hyphen_values = true)]
    jobs: usize,
    /// Communication step (s) of the cases that do not set `step` [default: 0.001].
    #[arg(long, allow_hyphen_values = true)]
    step: Option<f64>,
    /// Stop time (s): over 10, the start of the RMS e1 window 10-20 s (else an error); below 20
    /// the RMS covers 10 s to the stop.
    #[arg(long, default_value_t = 20.0, allow_hyphen_values = true)]
    stop: f64,
    /// Output CSV file ("-" for standard output); missing folders are created.
    #[arg(long, default_value = "-")]
    out: PathBuf,
}

fn run_sweep(args: &SweepArgs) -> Result<(), String> {
    let err = |e: wingrock::ParamError| e.to_string();
    let sweep = Sweep {
        fixed: args.set.iter().map(|s| sweep::parse_setting(s)).collect::<Result<_, _>>().map_err(err)?,
        grid: args.grid.iter().map(|s| sweep::Axis::parse(s)).collect::<Result<_, _>>().map_err(err)?,
        random: args.random.iter().map(|s| sweep::RandomAxis::parse(s)).collect::<Result<_, _>>().map_err(err)?,
        samples: args.samples,
        seed: args.seed,
    };
    if args.step.is_some() && sweep.columns().iter().any(|c| c == "step") {
        return Err("step: given both as --step and as a sweep parameter".into());
    }
    let grid = Grid { step: args.step.unwrap_or(1e-3), stop: args.stop };
    grid.validate().map_err(err)?;
    metrics::cover_window(grid.stop).map_err(err)?;
    let cases = sweep.cases().map_err(err)?;
    let threads = if args.jobs == 0 { std::thread::available_parallelism().map_or(1, |n| n.get()) } else { args.jobs };
    eprintln!("sweep: {} cases on {threads} threads", cases.len());
    let progress = Progress::new(cases.len());
    let start = Instant::now();
    let outcomes = sweep::run(&cases, grid, args.jobs, || progress.done_one())?;
    progress.finish();
    let seconds = start.elapsed().as_secs_f64();
    let ok = outcomes.iter().filter(|o| o.result.is_ok()).count();
    eprintln!(
        "sweep: {} cases in {seconds:.2} s ({:.1} cases/s); {ok} ran to the end, {} stopped",
        cases.len(),
        cases.len() as f64 / seconds,
        cases.len() - ok
    );
    write_csv(&args.out, &sweep::csv_header(&sweep.columns()), outcomes.iter().map(sweep::Outcome::csv_row))
        .map_err(|e| format!("{}: {e}", args.out.display()))?;
    let invalid = |o: &sweep::Outcome| matches!(&o.result, Err(f) if f.status == Status::Invalid);
    match outcomes.first().map(|o| &o.result) {
        Some(Err(first)) if outcomes.iter().all(invalid) => {
            Err(format!("every case was invalid (the first: {})", first.reason))
        }
        _ => Ok(()),
    }
}

#[derive(Args)]
struct RunArgs {
    /// Communication step (s).
    #[arg(long, default_value_t = 1e-3, allow_hyphen_values = true)]
    step: f64,
    /// Stop time (s).
    #[arg(long, default_value_t = 20.0, allow_hyphen_values = true)]
    stop: f64,
    /// Output CSV file ("-" for standard output); missing folders are created. After a refused
    /// step (runaway) the rows before it are still written.
    #[arg(long, default_value = "-")]
    out: PathBuf,
}

/// Plant flags, one per declared parameter (docs/model.md §1).
type PlantArgs = Declared<PlantParams>;

#[derive(Args)]
struct ControllerArgs {
    #[command(flatten)]
    declared: Declared<ControllerParams>,
    /// Gaussian sets per input (m; m^2 rules). The FMU uses 2.
    #[arg(long, default_value_t = ControllerParams::default().sets, allow_hyphen_values = true, help_heading = ControllerParams::HEADING)]
    sets: usize,
    /// External reference roll angle (rad), with --external-reference.
    #[arg(long, default_value_t = 0.0, allow_hyphen_values = true, alias = "phi_ref", help_heading = ControllerParams::HEADING)]
    phi_ref: f64,
    /// External reference roll rate (rad/s), with --external-reference.
    #[arg(long, default_value_t = 0.0, allow_hyphen_values = true, alias = "p_ref", help_heading = ControllerParams::HEADING)]
    p_ref: f64,
    /// External reference roll acceleration (rad/s^2), with --external-reference.
    #[arg(long, default_value_t = 0.0, allow_hyphen_values = true, alias = "pdot_ref", help_heading = ControllerParams::HEADING)]
    pdot_ref: f64,
}

impl ControllerArgs {
    /// The FMU's defaults (for `--sets`), then the flags given: the smc model keeps its own
    /// `model_*` defaults (the 25 deg row) whatever the plant's alpha, as the controller FMU does.
    fn params(&self) -> ControllerParams {
        let mut params = ControllerParams::with_sets(self.sets);
        self.declared.apply(&mut params);
        params
    }
}

fn write_csv(path: &Path, header: &str, rows: impl Iterator<Item = String>) -> std::io::Result<()> {
    let mut text = String::from(header);
    text.push('\n');
    for row in rows {
        text.push_str(&row);
        text.push('\n');
    }
    if path.as_os_str() == "-" {
        std::io::stdout().write_all(text.as_bytes())
    } else {
        if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
            fs::create_dir_all(dir)?;
        }
        fs::write(path, text)
    }
}

fn fmt_time(t: Option<f64>) -> String {
    t.map_or("never".into(), |t| format!("{t:.3}"))
}

fn settle(t: Option<f64>) -> String {
    t.map_or("never".into(), |t| format!("{t:.3} s"))
}

/// `simulate`'s one-line summary of a finished run.
fn summary(samples: &[Sample], grid: Grid, ordering: Ordering) -> String {
    let m = RunMetrics::of(samples);
    let rms = match metrics::covered_window(grid.stop) {
        Some((w0, w1)) => format!("RMS e1 {w0}-{} s {:.3e} rad", plain(w1), m.rms_e1),
        None => format!("RMS e1 n/a (the run stops before {} s)", metrics::RMS_WINDOW.0),
    };
    format!(
        "simulate: {} points to {} s ({ordering}, step {} s): settling e1 {}, e2 {}; {rms}; peak |u| {:.1} rad/s2",
        samples.len(),
        plain(grid.stop),
        plain(grid.step),
        settle(m.settling_position),
        settle(m.settling_velocity),
        m.peak_u
    )
}

fn run_cases(out_dir: &Path, grid: Grid) -> Result<(), String> {
    grid.validate().map_err(|e| e.to_string())?;
    metrics::cover_window(grid.stop).map_err(|e| e.to_string())?;
    let (w0, w1) = metrics::covered_window(grid.stop).expect("checked");
    let start = Instant::now();
    println!(
        "| case | algorithm | settle e1 (s) | settle e2 (s) | RMS e1 {w0}-{} s (rad) | peak abs(u) (rad/s2) | chattering | max abs(f - f_hat), 2nd half |",
        plain(w1)
    );
    println!("|---|---|---|---|---|---|---|---|");
    for case in paper_cases() {
        for algorithm in Algorithm::ALL {
            let controller =
                ControllerParams { algorithm, model: case.plant.aero.clone(), ..ControllerParams::default() };
            let samples = simulate(&case.plant, &controller, grid).map_err(|e| format!("{}: {e}", case.name))?;
            let m = RunMetrics::of(&samples);
            println!(
                "| {} | {} | {} | {} | {:.3e} | {:.1} | {:.1} | {:.3} |",
                case.name,
                algorithm,
                fmt_time(m.settling_position),
                fmt_time(m.settling_velocity),
                m.rms_e1,
                m.peak_u,
                m.chattering,
                m.max_approx_error
            );
            let path = out_dir.join(format!("{}_{}.csv", case.name, algorithm));
            write_csv(&path, Sample::CSV_HEADER, samples.iter().map(Sample::csv_row))
                .map_err(|e| format!("{}: {e}", path.display()))?;
        }
    }
    eprintln!("cases: 18 runs in {:.2} s, CSVs in {}", start.elapsed().as_secs_f64(), out_dir.display());
    Ok(())
}

/// Writes the rows a run produced (all of them, or those before a refused step), then reports
/// the refusal as the command's error.
fn finish<E: std::fmt::Display>(
    out: &Path,
    header: &str,
    rows: Vec<String>,
    result: Result<(), E>,
) -> Result<(), String> {
    let n = rows.len();
    write_csv(out, header, rows.into_iter()).map_err(|e| format!("{}: {e}", out.display()))?;
    let rows = if n == 1 { "1 row".to_string() } else { format!("{n} rows") };
    result.map_err(|e| format!("{e}\n(wrote {rows} before it to {})", out.display()))
}

fn run(cli: Cli) -> Result<(), String> {
    match cli.command {
        Command::Simulate { plant, controller, run, ordering } => {
            let grid = Grid { step: run.step, stop: run.stop };
            grid.validate().map_err(|e| e.to_string())?;
            let plant_params = plant.params();
            let mut model = Plant::new(&plant_params).map_err(|e| e.to_string())?;
            let mut ctrl = Controller::new(controller.params()).map_err(|e| e.to_string())?;
            let external = Reference { phi: controller.phi_ref, p: controller.p_ref, pdot: controller.pdot_ref };
            let (samples, result) = run_grid(&mut model, &mut ctrl, grid, external, ordering);
            let line = result.is_ok().then(|| summary(&samples, grid, ordering));
            finish(&run.out, Sample::CSV_HEADER, samples.iter().map(Sample::csv_row).collect(), result)?;
            eprintln!("{}", line.expect("a finished run"));
            Ok(())
        }
        Command::OpenLoop { plant, run } => {
            let grid = Grid { step: run.step, stop: run.stop };
            grid.validate().map_err(|e| e.to_string())?;
            let mut model = Plant::new(&plant.params()).map_err(|e| e.to_string())?;
            let (samples, result) = run_open_loop_grid(&mut model, grid);
            finish(&run.out, OpenLoopSample::CSV_HEADER, samples.iter().map(OpenLoopSample::csv_row).collect(), result)
        }
        Command::Cases { out_dir, step, stop } => run_cases(&out_dir, Grid { step, stop }),
        Command::Sweep(args) => run_sweep(&args),
    }
}

fn main() -> ExitCode {
    match run(Cli::parse()) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
    }
}
