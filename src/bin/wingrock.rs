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
    fuzzy::default_centres,
    metrics::RunMetrics,
    sim::{run_closed_loop, run_open_loop, simulate, Grid, Sample},
    sweep::{self, Sweep},
    Aero, Algorithm, Controller, ControllerParams, Plant, PlantParams, Reference,
};

#[derive(Parser)]
#[command(version, about = "Wing-rock roll plant and moving-fuzzy sliding-mode control (no FMI involved)")]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
#[allow(clippy::large_enum_variant)] // parsed once
enum Command {
    /// Closed loop with the FMUs' sampled-data semantics; writes t,phi,p,u,e1,e2,s,f,f_hat.
    Simulate {
        #[command(flatten)]
        plant: PlantArgs,
        #[command(flatten)]
        controller: ControllerArgs,
        #[command(flatten)]
        run: RunArgs,
    },
    /// The plant alone with u = 0 (e.g. the limit cycles); writes t,phi,p,f.
    OpenLoop {
        #[command(flatten)]
        plant: PlantArgs,
        #[command(flatten)]
        run: RunArgs,
    },
    /// Parameter sweep in parallel: one CSV row of SPEC §4 figures (or the failure) per case.
    Sweep(SweepArgs),
    /// The paper's six cases with all three algorithms: prints SPEC §4's figures, writes CSVs.
    Cases {
        /// Folder for `<case>_<algorithm>.csv`.
        #[arg(long, default_value = "results/rust")]
        out_dir: PathBuf,
        /// Communication step (s).
        #[arg(long, default_value_t = 1e-3)]
        step: f64,
        /// Stop time (s).
        #[arg(long, default_value_t = 20.0)]
        stop: f64,
    },
}

/// Parameters are named as the FMUs name them (alpha, phi0, p0, Ad, omega_d, C, D, algorithm,
/// k1, k2, gamma_f, gamma_c, gamma_sigma, gamma_pi, M_f, M_c, sigma_min, sigma_max, sets, kp0,
/// ki0, K, eta, Phi, u_max, ref_amplitude, ref_omega, ref_phase), plus model_error (the plant runs
/// model_error x the table row at alpha; the smc model keeps the row) and model_alpha (the smc
/// model's alpha, default the plant's).
#[derive(Args)]
struct SweepArgs {
    /// Grid axis, repeatable (first slowest): name=v1,v2,... or name=lo:hi:n[:log].
    #[arg(long, allow_hyphen_values = true)]
    grid: Vec<String>,
    /// Random parameter, repeatable: name=lo:hi[:log] (uniform) or name=v1,v2,... (a choice).
    #[arg(long, allow_hyphen_values = true)]
    random: Vec<String>,
    /// Random draws per grid point.
    #[arg(long, default_value_t = 0)]
    samples: usize,
    /// Seed of the random draws.
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// Fixed setting for every case, repeatable: name=value.
    #[arg(long, allow_hyphen_values = true)]
    set: Vec<String>,
    /// Worker threads (0: one per core).
    #[arg(long, default_value_t = 0)]
    jobs: usize,
    /// Communication step (s).
    #[arg(long, default_value_t = 1e-3)]
    step: f64,
    /// Stop time (s).
    #[arg(long, default_value_t = 20.0)]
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
    let grid = Grid { step: args.step, stop: args.stop };
    grid.validate().map_err(err)?;
    let cases = sweep.cases().map_err(err)?;
    let bar = indicatif::ProgressBar::new(cases.len() as u64).with_style(
        indicatif::ProgressStyle::with_template("{bar:40} {pos}/{len} cases, {per_sec}, {eta} left")
            .expect("valid template"),
    );
    let start = Instant::now();
    let outcomes = sweep::run(&cases, grid, args.jobs, || bar.inc(1))?;
    bar.finish_and_clear();
    let seconds = start.elapsed().as_secs_f64();
    let threads = if args.jobs == 0 { std::thread::available_parallelism().map_or(1, |n| n.get()) } else { args.jobs };
    let ok = outcomes.iter().filter(|o| o.result.is_ok()).count();
    eprintln!(
        "sweep: {} cases in {seconds:.2} s on {threads} threads ({:.1} cases/s); {ok} ran to the end, {} stopped",
        cases.len(),
        cases.len() as f64 / seconds,
        cases.len() - ok
    );
    write_csv(&args.out, &sweep::csv_header(&sweep.columns()), outcomes.iter().map(sweep::Outcome::csv_row))
        .map_err(|e| format!("{}: {e}", args.out.display()))
}

#[derive(Args)]
struct RunArgs {
    /// Communication step (s).
    #[arg(long, default_value_t = 1e-3, allow_negative_numbers = true)]
    step: f64,
    /// Stop time (s).
    #[arg(long, default_value_t = 20.0, allow_negative_numbers = true)]
    stop: f64,
    /// Output CSV file ("-" for standard output); missing folders are created. After a refused
    /// step (runaway) the rows before it are still written.
    #[arg(long, default_value = "-")]
    out: PathBuf,
}

#[derive(Args)]
#[command(next_help_heading = "Plant (SPEC §1)")]
struct PlantArgs {
    /// Angle of attack (deg): 15, 21.5, 25 are the table rows, linear in between.
    #[arg(long, default_value_t = Aero::default().alpha)]
    alpha: f64,
    /// Use --a1..--a5 instead of the table.
    #[arg(long)]
    custom_coefficients: bool,
    /// Aerodynamic coefficient a1 (used with --custom-coefficients).
    #[arg(long, default_value_t = Aero::default().a[0], allow_negative_numbers = true)]
    a1: f64,
    /// Aerodynamic coefficient a2 (used with --custom-coefficients).
    #[arg(long, default_value_t = Aero::default().a[1], allow_negative_numbers = true)]
    a2: f64,
    /// Aerodynamic coefficient a3 (used with --custom-coefficients).
    #[arg(long, default_value_t = Aero::default().a[2], allow_negative_numbers = true)]
    a3: f64,
    /// Aerodynamic coefficient a4 (used with --custom-coefficients).
    #[arg(long, default_value_t = Aero::default().a[3], allow_negative_numbers = true)]
    a4: f64,
    /// Aerodynamic coefficient a5 (used with --custom-coefficients).
    #[arg(long, default_value_t = Aero::default().a[4], allow_negative_numbers = true)]
    a5: f64,
    /// C = rho U S b / 2 Ixx.
    #[arg(long = "C", default_value_t = Aero::default().c)]
    c: f64,
    /// Damping D in mu1 = C a2 - D.
    #[arg(long = "D", default_value_t = Aero::default().d, allow_negative_numbers = true)]
    d: f64,
    /// Disturbance amplitude (rad/s^2) of Ad cos(omega_d t).
    #[arg(long = "Ad", default_value_t = PlantParams::default().ad, allow_negative_numbers = true)]
    ad: f64,
    /// Disturbance frequency (rad/s).
    #[arg(long, default_value_t = PlantParams::default().omega_d, allow_negative_numbers = true)]
    omega_d: f64,
    /// Initial roll angle (rad).
    #[arg(long, default_value_t = PlantParams::default().phi0, allow_negative_numbers = true)]
    phi0: f64,
    /// Initial roll rate (rad/s).
    #[arg(long, default_value_t = PlantParams::default().p0, allow_negative_numbers = true)]
    p0: f64,
}

impl PlantArgs {
    fn params(&self) -> PlantParams {
        PlantParams {
            aero: Aero {
                alpha: self.alpha,
                custom_coefficients: self.custom_coefficients,
                a: [self.a1, self.a2, self.a3, self.a4, self.a5],
                c: self.c,
                d: self.d,
            },
            ad: self.ad,
            omega_d: self.omega_d,
            phi0: self.phi0,
            p0: self.p0,
        }
    }
}

fn defaults() -> ControllerParams {
    ControllerParams::default()
}

#[derive(Args)]
#[command(next_help_heading = "Controller (SPEC §2)")]
struct ControllerArgs {
    /// mfsmc (moving-fuzzy SMC), afsmc (fixed fuzzy sets), smc (true model).
    #[arg(long, default_value_t = defaults().algorithm)]
    algorithm: Algorithm,
    /// Surface s = k1 e2 + k2 e1.
    #[arg(long, default_value_t = defaults().k1, allow_negative_numbers = true)]
    k1: f64,
    #[arg(long, default_value_t = defaults().k2, allow_negative_numbers = true)]
    k2: f64,
    /// Adaptation gain of theta.
    #[arg(long, default_value_t = defaults().gamma_f, allow_negative_numbers = true)]
    gamma_f: f64,
    /// Adaptation gain of the centres.
    #[arg(long, default_value_t = defaults().gamma_c, allow_negative_numbers = true)]
    gamma_c: f64,
    /// Adaptation gain of the widths.
    #[arg(long, default_value_t = defaults().gamma_sigma, allow_negative_numbers = true)]
    gamma_sigma: f64,
    /// Adaptation gain of kp, ki.
    #[arg(long, default_value_t = defaults().gamma_pi, allow_negative_numbers = true)]
    gamma_pi: f64,
    /// Projection bound on |theta|.
    #[arg(long = "M-f", alias = "m-f", default_value_t = defaults().m_f, allow_negative_numbers = true)]
    m_f: f64,
    /// Projection bound on |c|.
    #[arg(long = "M-c", alias = "m-c", default_value_t = defaults().m_c, allow_negative_numbers = true)]
    m_c: f64,
    /// Lower bound of the widths.
    #[arg(long, default_value_t = defaults().sigma_min, allow_negative_numbers = true)]
    sigma_min: f64,
    /// Upper bound of the widths.
    #[arg(long, default_value_t = defaults().sigma_max, allow_negative_numbers = true)]
    sigma_max: f64,
    /// Gaussian sets per input (m; m^2 rules). The FMU uses 2.
    #[arg(long, default_value_t = defaults().sets)]
    sets: usize,
    /// Initial centres, 2m comma-separated values: phi's sets, then p's [default: evenly on -1..1].
    #[arg(long, value_delimiter = ',', allow_hyphen_values = true)]
    c0: Option<Vec<f64>>,
    /// Initial widths, 2m comma-separated values [default: all 1].
    #[arg(long, value_delimiter = ',', allow_hyphen_values = true)]
    sigma0: Option<Vec<f64>>,
    /// Initial PI gains.
    #[arg(long, default_value_t = defaults().kp0, allow_negative_numbers = true)]
    kp0: f64,
    #[arg(long, default_value_t = defaults().ki0, allow_negative_numbers = true)]
    ki0: f64,
    /// Linear reaching gain of smc/afsmc.
    #[arg(long = "K", default_value_t = defaults().k_gain, allow_negative_numbers = true)]
    k_gain: f64,
    /// Switching gain of smc/afsmc.
    #[arg(long, default_value_t = defaults().eta, allow_negative_numbers = true)]
    eta: f64,
    /// Boundary layer of sat(s/Phi); 0 = sign.
    #[arg(long = "Phi", default_value_t = defaults().phi_boundary, allow_negative_numbers = true)]
    phi_boundary: f64,
    /// Actuator limit |u| <= u_max (rad/s^2); 0 = none.
    #[arg(long, default_value_t = defaults().u_max, allow_negative_numbers = true)]
    u_max: f64,
    /// Angle of attack (deg) of the model smc cancels [default: the plant's, i.e. the true model;
    /// the FMU's default is 25].
    #[arg(long)]
    model_alpha: Option<f64>,
    /// The smc model uses --model-a1..--model-a5 [default: as the plant].
    #[arg(long)]
    model_custom_coefficients: Option<bool>,
    /// smc model coefficients a1..a5, C and D [default: the plant's].
    #[arg(long, allow_negative_numbers = true)]
    model_a1: Option<f64>,
    #[arg(long, allow_negative_numbers = true)]
    model_a2: Option<f64>,
    #[arg(long, allow_negative_numbers = true)]
    model_a3: Option<f64>,
    #[arg(long, allow_negative_numbers = true)]
    model_a4: Option<f64>,
    #[arg(long, allow_negative_numbers = true)]
    model_a5: Option<f64>,
    #[arg(long = "model-C", allow_negative_numbers = true)]
    model_c: Option<f64>,
    #[arg(long = "model-D", allow_negative_numbers = true)]
    model_d: Option<f64>,
    /// Track the constant external reference --phi-ref, --p-ref, --pdot-ref instead of the sine.
    #[arg(long)]
    external_reference: bool,
    /// External reference roll angle (rad), with --external-reference.
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    phi_ref: f64,
    /// External reference roll rate (rad/s), with --external-reference.
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    p_ref: f64,
    /// External reference roll acceleration (rad/s^2), with --external-reference.
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    pdot_ref: f64,
    /// Reference amplitude A (rad) of phi_d = A sin(Omega t + psi).
    #[arg(long, default_value_t = defaults().ref_amplitude, allow_negative_numbers = true)]
    ref_amplitude: f64,
    /// Reference frequency Omega (rad/s).
    #[arg(long, default_value_t = defaults().ref_omega, allow_negative_numbers = true)]
    ref_omega: f64,
    /// Reference phase psi (rad).
    #[arg(long, default_value_t = defaults().ref_phase, allow_negative_numbers = true)]
    ref_phase: f64,
}

impl ControllerArgs {
    fn params(&self, plant: &PlantParams) -> ControllerParams {
        let base = ControllerParams::with_sets(self.sets);
        ControllerParams {
            algorithm: self.algorithm,
            k1: self.k1,
            k2: self.k2,
            gamma_f: self.gamma_f,
            gamma_c: self.gamma_c,
            gamma_sigma: self.gamma_sigma,
            gamma_pi: self.gamma_pi,
            m_f: self.m_f,
            m_c: self.m_c,
            sigma_min: self.sigma_min,
            sigma_max: self.sigma_max,
            sets: self.sets,
            c0: self.c0.clone().unwrap_or_else(|| default_centres(self.sets.max(2))),
            sigma0: self.sigma0.clone().unwrap_or(base.sigma0),
            kp0: self.kp0,
            ki0: self.ki0,
            k_gain: self.k_gain,
            eta: self.eta,
            phi_boundary: self.phi_boundary,
            u_max: self.u_max,
            model: {
                let p = &plant.aero;
                let a = [self.model_a1, self.model_a2, self.model_a3, self.model_a4, self.model_a5];
                Aero {
                    alpha: self.model_alpha.unwrap_or(p.alpha),
                    custom_coefficients: self.model_custom_coefficients.unwrap_or(p.custom_coefficients),
                    a: std::array::from_fn(|i| a[i].unwrap_or(p.a[i])),
                    c: self.model_c.unwrap_or(p.c),
                    d: self.model_d.unwrap_or(p.d),
                }
            },
            external_reference: self.external_reference,
            ref_amplitude: self.ref_amplitude,
            ref_omega: self.ref_omega,
            ref_phase: self.ref_phase,
        }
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

fn run_cases(out_dir: &Path, grid: Grid) -> Result<(), String> {
    let start = Instant::now();
    println!(
        "| case | algorithm | settle e1 (s) | settle e2 (s) | RMS e1 10-20 s (rad) | peak abs(u) (rad/s2) | chattering | max abs(f - f_hat), 2nd half |"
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
    eprintln!("study: 18 runs in {:.2} s, CSVs in {}", start.elapsed().as_secs_f64(), out_dir.display());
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
    result.map_err(|e| format!("{e}\n(wrote the {n} rows before it to {})", out.display()))
}

fn run(cli: Cli) -> Result<(), String> {
    match cli.command {
        Command::Simulate { plant, controller, run } => {
            let grid = Grid { step: run.step, stop: run.stop };
            grid.validate().map_err(|e| e.to_string())?;
            let plant_params = plant.params();
            let mut model = Plant::new(&plant_params).map_err(|e| e.to_string())?;
            let mut ctrl = Controller::new(controller.params(&plant_params)).map_err(|e| e.to_string())?;
            let mut rows = Vec::with_capacity(grid.steps() + 1);
            let external = Reference { phi: controller.phi_ref, p: controller.p_ref, pdot: controller.pdot_ref };
            let result =
                run_closed_loop(&mut model, &mut ctrl, grid.points(), external, |s, _, _| rows.push(s.csv_row()));
            finish(&run.out, Sample::CSV_HEADER, rows, result)
        }
        Command::OpenLoop { plant, run } => {
            let grid = Grid { step: run.step, stop: run.stop };
            grid.validate().map_err(|e| e.to_string())?;
            let mut model = Plant::new(&plant.params()).map_err(|e| e.to_string())?;
            let mut rows = Vec::with_capacity(grid.steps() + 1);
            let result = run_open_loop(&mut model, grid.points(), |s| {
                rows.push(format!("{:e},{:e},{:e},{:e}", s.t, s.phi, s.p, s.f))
            });
            finish(&run.out, "t,phi,p,f", rows, result)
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
