//! The archive's documentation: `documentation/index.html` (equations in MathML, the coefficient
//! table, the parameter rules from the declarations, the wiring and a result plot as inline SVG,
//! version, commit, licence and citation; nothing external, so it works offline) and the icon
//! `model.png`. Everything is generated from the model and a run of the Rust core: the same
//! commit gives the same bytes (no dates, no paths).

mod diagram;
mod icon;
mod math;
mod plot;

use std::path::Path;

use fmi2_export::{
    model::{value_of, Value},
    Access, Causality, Model,
};
use wingrock::params::{rows, Row};
use wingrock::{plant::TABLE, ControllerParams, PlantParams};
use wingrock_fmus::{ControllerFmu, PlantFmu};

/// The paper the controller reproduces (docs/model.md §8). Its authors, venue and year are not in
/// the project's copy of the text.
const PAPER: &str = "<cite>Moving-fuzzy sliding mode control of aircraft wing-rock motion</cite>";
const PLANT_SOURCE: &str = "A. H. Nayfeh, J. M. Elzebda, D. T. Mook, <cite>Analytical study of the subsonic wing-rock \
     phenomenon for slender delta wings</cite>, Journal of Aircraft 26(9), 1989";
const LICENSE: &str = "MIT OR Apache-2.0";

/// What the page of a model says beyond its variable table.
pub trait Documented: Model {
    const ICON: icon::Kind;
    /// The equations (MathML) with a few words, citing docs/model.md.
    fn equations() -> String;
    /// The interfaces in words.
    fn interfaces() -> String;
    /// The parameters' meaning, unit, default and rule.
    fn parameter_rows() -> Vec<Row>;
    /// Rules that depend on other parameters (HTML), which no static bound of the model
    /// description can state.
    const CROSS_RULES: &'static str;
}

impl Documented for PlantFmu {
    const ICON: icon::Kind = icon::Kind::Plant;
    const CROSS_RULES: &'static str =
        "<code>alpha</code> is only checked without <code>custom_coefficients</code> (then any value is accepted \
         and ignored).";

    fn equations() -> String {
        format!(
            "<p>Roll angle φ (rad) and roll rate p (rad/s) of a slender delta wing; f, u and the disturbance d \
             are roll accelerations (rad/s²). The coefficients come from the aerodynamic coefficients a1…a5 \
             (the table below, or your own with <code>custom_coefficients</code>), C and the damping D \
             (docs/model.md §1.1–§1.3).</p>\n{}",
            math::plant()
        )
    }

    fn interfaces() -> String {
        let states: Vec<String> = fmi2_export::continuous_states::<Self>()
            .map(|(d, s)| {
                format!(
                    "<code>{}</code> (derivative <code>{}</code>)",
                    Self::VARIABLES[s].name,
                    Self::VARIABLES[d].name
                )
            })
            .collect();
        format!(
            "<p><b>Co-Simulation.</b> Each <code>fmi2DoStep</code> integrates the equations with Dormand–Prince 5(4) \
             and error control, the inputs <code>u</code>, <code>d_ext</code> held over the step (or ramped with \
             their first derivatives). A step whose state leaves the admissible region |φ| ≤ {limit:e} rad, \
             |p| ≤ {limit:e} rad/s (the open loop escapes in finite time from large states) ends the simulation \
             the FMI way: <code>fmi2DoStep</code> returns <code>fmi2Discard</code> with a log message naming the \
             time and state, <code>fmi2GetBooleanStatus(fmi2Terminated)</code> gives <code>fmi2True</code> and \
             <code>fmi2GetRealStatus(fmi2LastSuccessfulTime)</code> the start of that step, where the state stays \
             readable; a further <code>fmi2DoStep</code> is refused.</p>\n\
             <p><b>Model Exchange</b> (same binary and GUID): continuous states {}; {} event indicators, \
             <code>{limit:e} − |phi|</code> and <code>{limit:e} − |p|</code>, mark the admissible region; at their \
             crossing the event update sets <code>terminateSimulation</code> and returns <code>fmi2Warning</code> \
             with the time and state.</p>\n\
             <p><code>fmi2GetDirectionalDerivative</code> gives the exact Jacobian of the state derivatives and \
             outputs with respect to the states and inputs, in both interfaces (docs/model.md §1.4–§1.6, §5.1).</p>\n",
            states.join(", "),
            fmi2_export::number_of_event_indicators::<Self>(),
            limit = wingrock::plant::RUNAWAY_LIMIT,
        )
    }

    fn parameter_rows() -> Vec<Row> {
        rows(PlantParams::declarations(), &PlantParams::default())
    }
}

impl Documented for ControllerFmu {
    const ICON: icon::Kind = icon::Kind::Controller;
    const CROSS_RULES: &'static str =
        "|<code>c0[i,j]</code>| ≤ <code>M_c</code>, <code>sigma_min</code> ≤ <code>sigma0[i,j]</code> ≤ \
         <code>sigma_max</code>, <code>sigma_min</code> &lt; <code>sigma_max</code>; <code>model_alpha</code> is \
         only checked without <code>model_custom_coefficients</code>.";

    fn equations() -> String {
        format!(
            "<p>Tracking errors and sliding surface; the fuzzy system f̂ of (φ, p) with two Gaussian sets per input \
             (four rules); the <code>mfsmc</code> control law with its adaptive PI term and the actuator limit; the \
             adaptation laws and their projections; the <code>smc</code> baseline with a model f<sub>m</sub> \
             built from the <code>model_*</code> parameters (<code>afsmc</code>: f<sub>m</sub> replaced by θᵀξ with \
             fixed sets). docs/model.md §2.1–§2.6.</p>\n{}",
            math::controller()
        )
    }

    fn interfaces() -> String {
        "<p><b>Co-Simulation.</b> At each communication point the controller samples <code>phi</code>, <code>p</code> \
         (and the reference) and computes <code>u</code> at once: the outputs depend directly on the inputs, so a \
         Gauss–Seidel master reads <code>u</code> right after setting <code>phi</code>, <code>p</code>. \
         <code>fmi2DoStep</code> then moves the adaptive states (θ, centres, widths, kp, ki, ∫s dt) across the step \
         with that sample held.</p>\n\
         <p><b>Model Exchange</b> (same binary and GUID): a sampled unit. It has no continuous states and no event \
         indicators; instead a time event every <code>sample_period</code> (s) from the start time, reported as \
         <code>nextEventTime</code> by <code>fmi2NewDiscreteStates</code>. At each event it adapts over the elapsed \
         period, samples the inputs and holds <code>u</code> and the other outputs until the next event, which \
         reproduces the Co-Simulation controller with communication step <code>sample_period</code> \
         (docs/model.md §2.7, §5.2).</p>\n\
         <p><code>fmi2GetDirectionalDerivative</code> gives the exact derivatives of <code>u</code>, <code>s</code>, \
         <code>e1</code>, <code>e2</code> and <code>f_hat</code> with respect to <code>phi</code>, <code>p</code> and \
         the external reference, through the fuzzy system and the PI term (zero between Model Exchange events, \
         where the outputs are held).</p>\n"
            .into()
    }

    fn parameter_rows() -> Vec<Row> {
        let mut out = rows(ControllerParams::declarations(), &ControllerParams::default());
        let default = Self::default();
        out.extend(Self::VARIABLES.iter().filter(|v| v.name == "sample_period").map(|v| Row {
            name: v.name.into(),
            unit: v.unit.unwrap_or("").into(),
            default: start_text(v, &default),
            rule: "> 0".into(),
            variability: v.variability.as_str(),
            description: v.description,
        }));
        out
    }
}

fn escape(s: &str) -> String {
    s.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;").replace('"', "&quot;")
}

/// `s` escaped, with Markdown's `code` spans as `<code>`.
fn code_spans(s: &str) -> String {
    escape(s)
        .split('`')
        .enumerate()
        .map(|(k, part)| if k % 2 == 1 { format!("<code>{part}</code>") } else { part.into() })
        .collect()
}

fn start_text<M: Model>(v: &fmi2_export::Variable<M>, default: &M) -> String {
    if !v.has_start() {
        return String::new();
    }
    match (value_of(v, default), v.access) {
        (Value::Integer(k), Access::Enumeration { type_name, .. }) => M::ENUMERATIONS
            .iter()
            .find(|e| e.name == type_name)
            .and_then(|e| e.items.iter().find(|i| i.value == k))
            .map_or(k.to_string(), |i| i.name.to_string()),
        (Value::Real(x), _) => x.to_string(),
        (Value::Integer(k), _) => k.to_string(),
        (Value::Boolean(b), _) => b.to_string(),
    }
}

/// The α table with what each coefficient multiplies (docs/model.md §1.2).
fn coefficient_table() -> String {
    let mut t =
        String::from("<table><tr><th>α (deg)</th><th>a1</th><th>a2</th><th>a3</th><th>a4</th><th>a5</th></tr>\n");
    for (alpha, a) in TABLE {
        t.push_str(&format!("<tr><td>{alpha}</td>"));
        for v in a {
            t.push_str(&format!("<td>{}</td>", v.to_string().replace('-', "−")));
        }
        t.push_str("</tr>\n");
    }
    t.push_str(
        "</table>\n<p>Exactly 15, 21.5 and 25 deg select a row; in between each coefficient is interpolated \
         linearly in α (an approximation: only the rows are data); outside [15, 25] initialization fails unless \
         <code>custom_coefficients</code> is set, which uses <code>a1</code>…<code>a5</code> as given and ignores \
         <code>alpha</code>. The controller's <code>model_*</code> parameters build the model of <code>smc</code> \
         the same way.</p>\n\
         <table><tr><th>coefficient</th><th>from</th><th>multiplies in f</th></tr>\n\
         <tr><td>ω²</td><td>−C·a1</td><td>φ (stiffness)</td></tr>\n\
         <tr><td>μ1</td><td>C·a2 − D</td><td>p (linear damping; &gt; 0 destabilises the origin)</td></tr>\n\
         <tr><td>b1</td><td>C·a3</td><td>p³</td></tr>\n\
         <tr><td>μ2</td><td>C·a4</td><td>φ²·p (amplitude-dependent damping)</td></tr>\n\
         <tr><td>b2</td><td>C·a5</td><td>φ·p²</td></tr>\n</table>\n",
    );
    t
}

fn parameter_table(rows: &[Row], cross_rules: &str) -> String {
    let mut t =
        String::from("<table><tr><th>name</th><th>unit</th><th>default</th><th>rule</th><th>variability</th><th>description</th></tr>\n");
    for r in rows {
        t.push_str(&format!(
            "<tr><td><code>{}</code></td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>\n",
            escape(&r.name),
            escape(&r.unit),
            escape(&r.default),
            code_spans(&r.rule),
            r.variability,
            escape(r.description)
        ));
    }
    t.push_str(&format!(
        "</table>\n<p>Rules across parameters, checked at initialization: {cross_rules} A broken rule makes \
         <code>fmi2ExitInitializationMode</code> return <code>fmi2Error</code> with a message naming the \
         parameter. A <i>tunable</i> parameter may also be set during a run (Step Complete, Event Mode): it \
         acts from the next step or event, and a value the rules refuse makes that <code>fmi2SetReal</code> \
         return <code>fmi2Error</code> and leaves the parameters as they were.</p>\n"
    ));
    t
}

fn variable_table<M: Model>() -> String {
    let default = M::default();
    let mut t = String::from(
        "<table><tr><th>name</th><th>vr</th><th>causality</th><th>unit</th><th>start</th><th>description</th></tr>\n",
    );
    for v in M::VARIABLES {
        t.push_str(&format!(
            "<tr><td><code>{}</code></td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>\n",
            escape(v.name),
            v.value_reference,
            v.causality.as_str(),
            v.unit.unwrap_or(""),
            escape(&start_text(v, &default)),
            escape(v.description)
        ));
    }
    t.push_str("</table>\n");
    t
}

/// `git rev-parse HEAD` of the workspace ("unknown" without git or a checkout), marked when
/// tracked files differ from it.
fn commit(root: &Path) -> String {
    let git = |args: &[&str]| {
        std::process::Command::new("git")
            .arg("-C")
            .arg(root)
            .args(args)
            .output()
            .ok()
            .filter(|o| o.status.success())
            .and_then(|o| String::from_utf8(o.stdout).ok())
    };
    let Some(head) = git(&["rev-parse", "HEAD"]).map(|s| s.trim().to_string()) else {
        return "unknown".into();
    };
    if head.is_empty() || !head.chars().all(|c| c.is_ascii_hexdigit()) {
        return "unknown".into();
    }
    match git(&["status", "--porcelain", "--untracked-files=no"]) {
        Some(changes) if changes.trim().is_empty() => head,
        _ => format!("{head} with uncommitted changes"),
    }
}

const STYLE: &str = "body{font-family:sans-serif;max-width:64em;margin:2em auto;padding:0 1em;line-height:1.45;color:#222}\
table{border-collapse:collapse;margin:0.6em 0}td,th{border:1px solid #ccc;padding:2px 6px;text-align:left;vertical-align:top}\
th{background:#f2f2f2}math{font-family:\"STIX Two Math\",\"Latin Modern Math\",\"DejaVu Math TeX Gyre\",\"Cambria Math\",math}math[display=block]{margin:0.5em 0;font-size:1.15em}code{font-size:0.95em}\
figure{margin:1em 0}figcaption{font-size:0.9em;color:#555}.facts td:first-child{font-weight:bold}";

/// `documentation/index.html` of model `M` (the commit from the workspace at `root`).
pub fn index_html<M: Documented>(root: &Path) -> Result<String, String> {
    let run = plot::run()?;
    let inputs: Vec<_> = M::VARIABLES.iter().filter(|v| v.causality == Causality::Input).map(|v| v.name).collect();
    let outputs: Vec<_> = M::VARIABLES.iter().filter(|v| v.causality == Causality::Output).map(|v| v.name).collect();
    Ok(format!(
        r#"<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"><title>{id}</title>
<style>{STYLE}</style>
</head><body>
<h1>{id}</h1>
<p>{description}</p>
<table class="facts">
<tr><td>version</td><td>{version}</td></tr>
<tr><td>commit</td><td><code>{commit}</code></td></tr>
<tr><td>licence</td><td>{LICENSE}</td></tr>
<tr><td>interfaces</td><td>{interfaces}; variable communication steps, FMU state get/set and serialization</td></tr>
<tr><td>GUID</td><td><code>{guid}</code></td></tr>
<tr><td>default experiment</td><td>{start} s to {stop} s, step {step} s</td></tr>
<tr><td>inputs</td><td>{inputs}</td></tr>
<tr><td>outputs</td><td>{outputs}</td></tr>
</table>
<h2>1. Equations</h2>
{equations}
<h2>2. Aerodynamic coefficients</h2>
{coefficients}
<h2>3. The closed loop</h2>
<figure>{diagram}<figcaption>Wiring: <code>WingRockPlant.phi → WingRockController.phi</code>, <code>WingRockPlant.p → WingRockController.p</code>,
<code>WingRockController.u → WingRockPlant.u</code>; dashed: optional inputs.</figcaption></figure>
<figure>{plot}<figcaption>The paper's large case at α = 25 deg (φ(0) = 1.8 rad, p(0) = 1 rad/s, disturbance cos 10t), controller
defaults (<code>mfsmc</code>), 1 ms communication step, computed by the Rust core when this archive was built.</figcaption></figure>
<h2>4. Interfaces</h2>
{interface_text}
<h2>5. Parameters</h2>
{parameters}
<h2>6. Variables</h2>
{variables}
<h2>7. Citation and licence</h2>
<p>The controller and the test cases reproduce {PAPER}; the plant model is after {PLANT_SOURCE}. The repository's
<code>docs/model.md</code> documents the model in full (the section numbers above refer to it), including where the
paper's equations are corrected.</p>
<p>Built by wingrock-fmu {version} (commit <code>{commit}</code>). Licence: {LICENSE}, at your option.</p>
</body></html>
"#,
        id = M::MODEL_IDENTIFIER,
        description = escape(M::DESCRIPTION),
        version = env!("CARGO_PKG_VERSION"),
        commit = commit(root),
        interfaces = if fmi2_export::has_model_exchange::<M>() {
            "FMI 2.0 Co-Simulation and Model Exchange (one binary, one GUID)"
        } else {
            "FMI 2.0 Co-Simulation"
        },
        guid = fmi2_export::guid::<M>(),
        start = M::DEFAULT_EXPERIMENT.start_time,
        stop = M::DEFAULT_EXPERIMENT.stop_time,
        step = M::DEFAULT_EXPERIMENT.step_size,
        inputs = inputs.iter().map(|n| format!("<code>{}</code>", escape(n))).collect::<Vec<_>>().join(", "),
        outputs = outputs.iter().map(|n| format!("<code>{}</code>", escape(n))).collect::<Vec<_>>().join(", "),
        equations = M::equations(),
        coefficients = coefficient_table(),
        diagram = diagram::svg(M::MODEL_IDENTIFIER),
        plot = plot::svg(&run),
        interface_text = M::interfaces(),
        parameters = parameter_table(&M::parameter_rows(), M::CROSS_RULES),
        variables = variable_table::<M>(),
    ))
}

/// `model.png` of model `M`.
pub fn model_png<M: Documented>() -> Result<Vec<u8>, String> {
    icon::png(M::ICON)
}
