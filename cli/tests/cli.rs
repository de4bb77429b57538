//! The `wingrock` command: CSVs match the library, flags from the declarations, errors name
//! their parameter; every FMU parameter has a flag of the same name.

use std::process::Command;

use fmi_layer::{Causality, Model};
use wingrock::{
    metrics::RunMetrics,
    sim::{simulate, simulate_ordered, Grid, Ordering},
    ControllerParams, PlantParams,
};
use wingrock_fmus::{ControllerFmu, PlantFmu};

fn wingrock(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_wingrock")).args(args).output().unwrap()
}

#[test]
fn writes_the_spec_csv_and_matches_the_library() {
    let dir = std::env::temp_dir().join(format!("wingrock-cli-{}", std::process::id()));
    let out = dir.join("run.csv");
    let o = wingrock(&[
        "simulate",
        "--alpha",
        "25",
        "--phi0",
        "1.8",
        "--p0",
        "1.0",
        "--algorithm",
        "mfsmc",
        "--step",
        "1e-3",
        "--stop",
        "2",
        "--gamma-f",
        "12",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = std::fs::read_to_string(&out).unwrap();
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some("t,phi,p,u,e1,e2,s,f,f_hat"));
    let rows: Vec<Vec<f64>> = lines.map(|l| l.split(',').map(|v| v.parse().unwrap()).collect()).collect();
    assert_eq!(rows.len(), 2001);
    assert_eq!(rows[0][0], 0.0);
    assert_eq!(rows[0][1], 1.8);
    let plant = PlantParams { phi0: 1.8, p0: 1.0, ..PlantParams::default() };
    let lib = simulate(
        &plant,
        &ControllerParams { gamma_f: 12.0, ..ControllerParams::default() },
        Grid { step: 1e-3, stop: 2.0 },
    )
    .unwrap();
    let last = lib.last().unwrap();
    assert_eq!(rows[2000][1], last.phi);
    assert_eq!(rows[2000][3], last.u);
    std::fs::remove_dir_all(dir).ok();
}

#[test]
fn takes_negative_lists_and_keeps_the_rows_before_a_runaway() {
    let dir = std::env::temp_dir().join(format!("wingrock-cli-partial-{}", std::process::id()));
    let out = dir.join("sub").join("ol.csv");
    let o = wingrock(&[
        "simulate",
        "--sets",
        "3",
        "--c0",
        "-1,0,1,-2,0,2",
        "--stop",
        "0.5",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let o = wingrock(&["open-loop", "--phi0", "1.8", "--p0", "1", "--out", out.to_str().unwrap()]);
    assert!(!o.status.success());
    let rows = std::fs::read_to_string(&out).unwrap().lines().count() - 1;
    assert!(rows > 1000 && String::from_utf8_lossy(&o.stderr).contains(&format!("wrote {rows} rows")));
    std::fs::remove_dir_all(dir).ok();
}

#[test]
fn tracks_a_constant_external_reference() {
    let out = std::env::temp_dir().join(format!("wingrock-cli-ext-{}.csv", std::process::id()));
    let o = wingrock(&[
        "simulate",
        "--external-reference",
        "--phi-ref",
        "0.3",
        "--stop",
        "5",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = std::fs::read_to_string(&out).unwrap();
    let last: Vec<f64> = text.lines().last().unwrap().split(',').map(|v| v.parse().unwrap()).collect();
    assert!((last[1] - 0.3).abs() < 1e-3 && (last[4] - (last[1] - 0.3)).abs() < 1e-15, "{last:?}");
    std::fs::remove_file(out).ok();
}

#[test]
fn rejects_bad_arguments_with_a_message() {
    for (args, needle) in [
        (&["simulate", "--k1", "-1"][..], "k1"),
        (&["simulate", "--alpha", "40"][..], "alpha"),
        (&["simulate", "--algorithm", "pid"][..], "pid"),
        (&["simulate", "--sigma-min", "2", "--sigma-max", "1"][..], "sigma_min"),
        (&["simulate", "--step", "0"][..], "step"),
        (&["simulate", "--no-such-flag"][..], "no-such-flag"),
        (&["open-loop", "--phi0", "1.8", "--p0", "1"][..], "ran away"),
        (&["simulate", "--stop", "-1"][..], "stop"),
        (&["simulate", "--sets", "3", "--c0", "-1,0,1"][..], "c0"),
    ] {
        let o = wingrock(args);
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(!o.status.success() && err.contains(needle), "{args:?}: {err}");
    }
}

/// The long flags `wingrock <sub> --help` lists.
fn flags(sub: &str) -> Vec<String> {
    let o = wingrock(&[sub, "--help"]);
    assert!(o.status.success());
    String::from_utf8_lossy(&o.stdout)
        .split_whitespace()
        .filter_map(|w| w.strip_prefix("--"))
        .map(|w| w.trim_end_matches(|c: char| !c.is_alphanumeric()).to_string())
        .collect()
}

/// A parameter `name` or `name[i,j]` of the variable table, as its flag.
fn parameter_flags<M: Model>() -> Vec<String> {
    let mut out: Vec<String> = M::VARIABLES
        .iter()
        .filter(|v| v.causality == Causality::Parameter)
        .map(|v| v.name.split('[').next().unwrap().replace('_', "-"))
        .collect();
    out.dedup();
    out
}

#[test]
fn every_fmu_parameter_has_a_flag_of_the_same_name() {
    let simulate = flags("simulate");
    let open_loop = flags("open-loop");
    for f in parameter_flags::<PlantFmu>() {
        assert!(simulate.contains(&f) && open_loop.contains(&f), "no --{f}");
    }
    for f in parameter_flags::<ControllerFmu>() {
        // The FMU-only sample_period (the Model Exchange time events) is the CLI's --step.
        let f = if f == "sample-period" { "step".to_string() } else { f };
        assert!(simulate.contains(&f), "no --{f}");
    }
}

/// A fresh path in the temp folder for test `what`.
fn temp(what: &str) -> std::path::PathBuf {
    std::env::temp_dir().join(format!("wingrock-cli-{what}-{}", std::process::id()))
}

fn stderr(o: &std::process::Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// The rows of a CSV file (header dropped), as text fields.
fn csv_rows(path: &std::path::Path) -> Vec<Vec<String>> {
    let text = std::fs::read_to_string(path).unwrap();
    text.lines().skip(1).map(|l| l.split(',').map(str::to_string).collect()).collect()
}

#[test]
fn numeric_options_take_values_that_start_with_a_hyphen() {
    let out = temp("hyphen.csv");
    let o = wingrock(&["simulate", "--phi0", "-1e-3", "--a1", "-5.686e-2", "--custom-coefficients", "--stop", "0.01"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let o = wingrock(&[
        "simulate",
        "--phi0",
        "-1e-3",
        "--ref-phase",
        "-2e-1",
        "--stop",
        "1e-2",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(csv_rows(&out)[0][1], "-0.001");
    for flag in ["--step", "--stop"] {
        let o = wingrock(&["simulate", flag, "-1e-3"]);
        assert!(!o.status.success() && stderr(&o).contains("must be > 0 (got -0.001)"), "{flag}: {}", stderr(&o));
    }
    let o = wingrock(&["sweep", "--set", "phi0=-1e-3", "--step", "-1e-3"]);
    assert!(!o.status.success() && stderr(&o).contains("must be > 0"), "{}", stderr(&o));
    std::fs::remove_file(out).ok();
}

#[test]
fn parameter_names_are_spelled_one_way_with_dash_or_underscore() {
    // Every sweepable FMU parameter is a sweep name as the model description spells it, and with `-`.
    // (Not the groups c0, sigma0, the Booleans, or the FMU-only sample_period, as the sweep's help says.)
    let sweepable = |c: Causality, name: &str, element: &str| {
        c == Causality::Parameter && !name.contains('[') && element != "Boolean" && name != "sample_period"
    };
    let plant = PlantFmu::VARIABLES.iter().filter(|v| sweepable(v.causality, v.name, v.access.element_name()));
    let ctrl = ControllerFmu::VARIABLES.iter().filter(|v| sweepable(v.causality, v.name, v.access.element_name()));
    let names: Vec<&str> = plant.map(|v| v.name).chain(ctrl.map(|v| v.name)).collect();
    assert!(names.len() > 30, "{names:?}");
    for name in names {
        assert_eq!(wingrock::sweep::canonical(name), Some(name));
        assert_eq!(wingrock::sweep::canonical(&name.replace('_', "-")), Some(name), "{name} with -");
    }
    // The CLI takes both spellings; the CSV column is the declared name.
    let dir = temp("names");
    let csv = |flag: &str| {
        let out = dir.join(format!("{flag}.csv"));
        let o = wingrock(&["simulate", flag, "5", "--M_f", "2", "--stop", "0.05", "--out", out.to_str().unwrap()]);
        assert!(o.status.success(), "{flag}: {}", stderr(&o));
        std::fs::read_to_string(out).unwrap()
    };
    assert_eq!(csv("--omega-d"), csv("--omega_d"));
    let out = dir.join("sweep.csv");
    let o = wingrock(&[
        "sweep",
        "--set",
        "omega-d=5",
        "--grid",
        "M-f=1,2",
        "--random",
        "gamma-f=1:2",
        "--samples",
        "1",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let header = std::fs::read_to_string(&out).unwrap().lines().next().unwrap().to_string();
    assert!(header.starts_with("case,omega_d,M_f,gamma_f,status,"), "{header}");
    std::fs::remove_dir_all(dir).ok();
}

#[test]
fn a_sweep_prints_its_case_count_then_progress_lines_off_a_terminal() {
    let o = wingrock(&["sweep", "--grid", "k2=20:100:12", "--jobs", "2", "--out", "/dev/null"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let err = stderr(&o);
    let lines: Vec<&str> = err.lines().collect();
    assert!(lines[0].starts_with("sweep: 12 cases on 2 threads"), "{err}");
    let progress: Vec<&str> = lines.iter().copied().filter(|l| l.contains("cases done")).collect();
    // A line per tenth of the cases (12 / 10 -> every case), the last at 100 %.
    assert_eq!(progress.len(), 12, "{err}");
    assert!(progress[11].starts_with("sweep: 12/12 cases done (100%)"), "{err}");
    assert!(lines.last().unwrap().contains("12 ran to the end"), "{err}");
}

#[test]
fn a_sweep_of_only_invalid_cases_fails() {
    let o = wingrock(&["sweep", "--grid", "alpha=40,41", "--out", "/dev/null"]);
    assert!(!o.status.success() && stderr(&o).contains("every case was invalid"), "{}", stderr(&o));
    let o = wingrock(&["sweep", "--grid", "alpha=25,40", "--stop", "20", "--out", "/dev/null"]);
    assert!(o.status.success(), "one valid case: {}", stderr(&o));
}

#[test]
fn a_swept_step_is_not_also_given_as_the_step_option() {
    let o = wingrock(&["sweep", "--step", "2e-3", "--grid", "step=1e-3,2e-3", "--out", "/dev/null"]);
    assert!(
        !o.status.success() && stderr(&o).contains("given both as --step and as a sweep parameter"),
        "{}",
        stderr(&o)
    );
    let o = wingrock(&["sweep", "--grid", "step=1e-3,2e-3", "--set", "ordering=jacobi", "--out", "-"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = String::from_utf8_lossy(&o.stdout).into_owned();
    assert!(text.starts_with("case,ordering,step,status,") && text.contains("\n1,jacobi,0.002,ok,"), "{text}");
}

#[test]
fn a_stop_time_before_the_end_of_the_rms_window_is_refused_where_rms_is_reported() {
    for args in [&["sweep", "--stop", "10"][..], &["cases", "--stop", "5"][..]] {
        let o = wingrock(args);
        assert!(!o.status.success() && stderr(&o).contains("start of the RMS e1 window"), "{args:?}: {}", stderr(&o));
    }
    for sub in ["sweep", "cases"] {
        let help = String::from_utf8_lossy(&wingrock(&[sub, "--help"]).stdout).into_owned();
        assert!(help.contains("over 10, the start of the RMS e1 window 10-20 s (else an error)"), "{help}");
    }
    // Inside the window the RMS covers 10 s to the stop, as the library computes it.
    let o = wingrock(&["sweep", "--stop", "12", "--out", "-"]);
    let plant = PlantParams::default();
    let samples = simulate(&plant, &ControllerParams::default(), Grid { step: 1e-3, stop: 12.0 }).unwrap();
    let rms = RunMetrics::of(&samples).rms_e1;
    assert!(rms.is_finite() && String::from_utf8_lossy(&o.stdout).contains(&format!(",{rms},")), "{rms}");
    // simulate writes its CSV and says which window its RMS covers, or that it has none.
    let o = wingrock(&["simulate", "--stop", "5", "--out", "/dev/null"]);
    assert!(o.status.success() && stderr(&o).contains("RMS e1 n/a (the run stops before 10 s)"), "{}", stderr(&o));
    let o = wingrock(&["simulate", "--stop", "12", "--out", "/dev/null"]);
    assert!(stderr(&o).contains(&format!("RMS e1 10-12 s {rms:.3e} rad")), "{}", stderr(&o));
}

#[test]
fn the_time_column_is_k_times_h_and_numbers_print_plainly() {
    let out = temp("plain.csv");
    for (step, second_last) in [("1e-3", "19.999"), ("3e-3", "19.998")] {
        let o = wingrock(&["simulate", "--step", step, "--stop", "20", "--out", out.to_str().unwrap()]);
        assert!(o.status.success(), "{}", stderr(&o));
        let rows = csv_rows(&out);
        let times: Vec<&str> = rows.iter().map(|r| r[0].as_str()).collect();
        assert_eq!((times[times.len() - 2], times[times.len() - 1]), (second_last, "20"));
        if step == "1e-3" {
            assert_eq!(
                &times[..11],
                ["0", "0.001", "0.002", "0.003", "0.004", "0.005", "0.006", "0.007", "0.008", "0.009", "0.01"]
            );
            assert!(times.iter().all(|t| t.len() <= 6), "a time with rounding noise");
        }
        for field in rows.iter().flatten() {
            let x: f64 = field.parse().unwrap();
            assert_eq!(*field, wingrock::number::plain(x), "not plain");
            assert!(!field.ends_with("e0") && field != "-0", "{field}");
        }
    }
    std::fs::remove_file(out).ok();
}

#[test]
fn mended_texts_c0_units_row_count_and_the_cases_label() {
    let help = String::from_utf8_lossy(&wingrock(&["simulate", "--help"]).stdout).into_owned();
    assert!(!help.contains("--c0 <rad>") && help.contains("--c0 <VALUES>"), "{help}");
    assert!(help.contains("phi's sets (rad) then p's (rad/s)"), "{help}");
    // One 10 s step of the large start runs away: one row before it.
    let out = temp("one-row.csv");
    let o = wingrock(&["open-loop", "--phi0", "1.8", "--p0", "1", "--step", "10", "--out", out.to_str().unwrap()]);
    assert!(!o.status.success() && stderr(&o).contains("(wrote 1 row before it"), "{}", stderr(&o));
    std::fs::remove_file(out).ok();
    let dir = temp("cases");
    let o = wingrock(&["cases", "--out-dir", dir.to_str().unwrap()]);
    assert!(o.status.success() && stderr(&o).starts_with("cases: 18 runs in"), "{}", stderr(&o));
    std::fs::remove_dir_all(dir).ok();
}

#[test]
fn simulate_prints_a_one_line_summary_of_the_library_figures() {
    let o = wingrock(&["simulate", "--alpha", "25", "--phi0", "1.8", "--p0", "1", "--out", "/dev/null"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let plant = PlantParams { phi0: 1.8, p0: 1.0, ..PlantParams::default() };
    let m = RunMetrics::of(&simulate(&plant, &ControllerParams::default(), Grid { step: 1e-3, stop: 20.0 }).unwrap());
    let want = format!(
        "simulate: 20001 points to 20 s (gauss-seidel, step 0.001 s): settling e1 {:.3} s, e2 {:.3} s; RMS e1 10-20 s {:.3e} rad; peak |u| {:.1} rad/s2\n",
        m.settling_position.unwrap(),
        m.settling_velocity.unwrap(),
        m.rms_e1,
        m.peak_u
    );
    assert_eq!(stderr(&o), want);
}

#[test]
fn simulate_runs_either_ordering_as_the_library_does() {
    let out = temp("ordering.csv");
    let mut last = Vec::new();
    for ordering in Ordering::ALL {
        let o = wingrock(&[
            "simulate",
            "--phi0",
            "1.8",
            "--p0",
            "1",
            "--step",
            "3e-3",
            "--stop",
            "2",
            "--ordering",
            ordering.name(),
            "--out",
            out.to_str().unwrap(),
        ]);
        assert!(o.status.success(), "{}", stderr(&o));
        let plant = PlantParams { phi0: 1.8, p0: 1.0, ..PlantParams::default() };
        let lib =
            simulate_ordered(&plant, &ControllerParams::default(), Grid { step: 3e-3, stop: 2.0 }, ordering).unwrap();
        let want: Vec<Vec<String>> = lib.iter().map(|s| s.csv_row().split(',').map(str::to_string).collect()).collect();
        let rows = csv_rows(&out);
        assert_eq!(rows, want, "{ordering}");
        last.push(rows.last().unwrap().clone());
    }
    assert_ne!(last[0], last[1], "the orderings should differ");
    let o = wingrock(&["simulate", "--ordering", "sideways"]);
    assert!(!o.status.success() && stderr(&o).contains("gauss-seidel or jacobi"), "{}", stderr(&o));
    std::fs::remove_file(out).ok();
}

/// `[default: …]` of each long flag in `wingrock <sub> --help` (a group's `[default for --sets 2: …]`).
fn help_defaults(sub: &str) -> Vec<(String, String)> {
    let o = wingrock(&[sub, "--help"]);
    let text = String::from_utf8_lossy(&o.stdout).into_owned();
    let mut blocks: Vec<String> = Vec::new();
    for line in text.lines().map(str::trim) {
        match line.strip_prefix("--") {
            Some(start) => blocks.push(start.to_string()),
            None if !line.is_empty() && !line.ends_with(':') => {
                blocks.last_mut().into_iter().for_each(|b| *b += &format!(" {line}"))
            }
            None => {}
        }
    }
    blocks
        .iter()
        .filter_map(|b| {
            let flag = b.split(|c: char| c.is_whitespace() || c == '[').next().unwrap().to_string();
            let rest = b.split("[default").nth(1)?;
            Some((flag, rest.split_once(": ").unwrap().1.split(']').next().unwrap().to_string()))
        })
        .collect()
}

/// (name, start) of the parameters of a committed model description, enumerations by item name.
fn xml_starts(model: &str) -> Vec<(String, String)> {
    let path = format!("{}/../modelDescription/{model}.xml", env!("CARGO_MANIFEST_DIR"));
    let xml = std::fs::read_to_string(path).unwrap();
    let attr = |s: &str, a: &str| s.split(&format!(" {a}=\"")).nth(1).map(|r| r.split('"').next().unwrap().to_string());
    let items: Vec<(String, String)> = xml
        .split("<Item ")
        .skip(1)
        .map(|i| (attr(&format!(" {i}"), "value").unwrap(), attr(&format!(" {i}"), "name").unwrap()))
        .collect();
    xml.split("<ScalarVariable")
        .skip(1)
        .filter(|v| v.contains("causality=\"parameter\""))
        .map(|v| {
            let start = attr(v, "start").unwrap();
            let start = match v.contains("<Enumeration") {
                true => items.iter().find(|(value, _)| *value == start).unwrap().1.clone(),
                false => start,
            };
            (attr(v, "name").unwrap(), start)
        })
        .collect()
}

#[test]
fn every_default_of_the_cli_is_the_fmus_start_value() {
    for (sub, models) in
        [("simulate", &["WingRockPlant", "WingRockController"][..]), ("open-loop", &["WingRockPlant"][..])]
    {
        let help = help_defaults(sub);
        let mut checked = 0;
        for model in models {
            let starts = xml_starts(model);
            let mut groups: Vec<(String, Vec<String>)> = Vec::new();
            for (name, start) in &starts {
                match name.split_once('[') {
                    Some((group, _)) => match groups.iter_mut().find(|(g, _)| g == group) {
                        Some((_, v)) => v.push(start.clone()),
                        None => groups.push((group.to_string(), vec![start.clone()])),
                    },
                    None => groups.push((name.clone(), vec![start.clone()])),
                }
            }
            for (name, values) in groups.into_iter().filter(|(n, _)| n != "sample_period") {
                let flag = name.replace('_', "-");
                let cli =
                    help.iter().find(|(f, _)| *f == flag).unwrap_or_else(|| panic!("{sub}: no default for --{flag}"));
                assert_eq!(cli.1, values.join(","), "{sub} --{flag}: the CLI's default is not the {model} FMU's");
                checked += 1;
            }
        }
        assert!(checked >= if sub == "simulate" { 45 } else { 11 }, "{sub}: {checked}");
    }
    let o = wingrock(&["simulate", "--help"]);
    assert!(!String::from_utf8_lossy(&o.stdout).contains("default to the plant"), "a second rule in the help");
}

#[test]
fn the_smc_model_of_simulate_keeps_the_fmus_model_alpha_whatever_the_plant_alpha() {
    let out = temp("smc-model.csv");
    let o =
        wingrock(&["simulate", "--alpha", "15", "--algorithm", "smc", "--stop", "0.5", "--out", out.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let plant =
        PlantParams { aero: wingrock::Aero { alpha: 15.0, ..wingrock::Aero::default() }, ..PlantParams::default() };
    let ctrl = ControllerParams { algorithm: wingrock::Algorithm::Smc, ..ControllerParams::default() };
    assert_eq!(ctrl.model.alpha, 25.0);
    let lib = simulate(&plant, &ctrl, Grid { step: 1e-3, stop: 0.5 }).unwrap();
    let rows = csv_rows(&out);
    assert_eq!(rows.len(), lib.len());
    assert_eq!(rows.last().unwrap()[3].parse::<f64>().unwrap(), lib.last().unwrap().u);
    std::fs::remove_file(out).ok();
}
