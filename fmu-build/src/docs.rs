//! The archive's documentation: `documentation/index.html` (equations in MathML, the coefficient
//! table, the parameter rules from the declarations, the wiring and a result plot as inline SVG,
//! version, commit, licence and citation; nothing external, so it works offline) and the icon
//! `model.png`. Everything is generated from the model and a run of the Rust core: the same
//! commit gives the same bytes (no dates, no paths). One generator for both FMI versions: the
//! [`Api`] of the version names its functions, and the FMI 3.0 page lists the variables as the
//! FMI 3.0 model description declares them (arrays as one row with their shape).

mod diagram;
mod icon;
mod math;
mod plot;

use std::path::Path;

use fmi_layer::{
    fmi3::view::{self, Shape, View},
    model::{value_of, Value},
    Access, Causality, Model,
};
use wingrock::params::{rows, Row};
use wingrock::{plant::TABLE, ControllerParams, PlantParams};
use wingrock_fmus::{ControllerFmu, PlantFmu};

use crate::{package::Entry, platforms::FmiVersion};

/// The paper the controller reproduces (docs/model.md §8). Its authors, venue and year are not in
/// the project's copy of the text.
const PAPER: &str = "<cite>Moving-fuzzy sliding mode control of aircraft wing-rock motion</cite>";
const PLANT_SOURCE: &str = "A. H. Nayfeh, J. M. Elzebda, D. T. Mook, <cite>Analytical study of the subsonic wing-rock \
     phenomenon for slender delta wings</cite>, Journal of Aircraft 26(9), 1989";
const LICENSE: &str = "MIT OR Apache-2.0";

/// How one FMI version names what the page mentions: `{f}` prefixes (`fmi2`, `fmi3`) give the
/// functions and statuses both versions share by name, the fields the ones they name apart.
pub struct Api {
    pub version: FmiVersion,
    /// "2.0" or "3.0".
    pub number: &'static str,
    /// `fmi2` or `fmi3`.
    pub f: &'static str,
    /// The setter of a Real (`fmi2SetReal`, `fmi3SetFloat64`).
    pub set_real: &'static str,
    /// The event update of Model Exchange (`fmi2NewDiscreteStates`, `fmi3UpdateDiscreteStates`).
    pub event_update: &'static str,
    /// The model description attribute the instantiation checks (`guid`, `instantiationToken`).
    pub token: &'static str,
    /// The Co-Simulation state between steps (FMI 2.0 Step Complete, FMI 3.0 Step Mode).
    pub step_state: &'static str,
}

impl Api {
    pub const fn of(version: FmiVersion) -> Api {
        match version {
            FmiVersion::V2 => Api {
                version,
                number: "2.0",
                f: "fmi2",
                set_real: "fmi2SetReal",
                event_update: "fmi2NewDiscreteStates",
                token: "GUID",
                step_state: "Step Complete",
            },
            FmiVersion::V3 => Api {
                version,
                number: "3.0",
                f: "fmi3",
                set_real: "fmi3SetFloat64",
                event_update: "fmi3UpdateDiscreteStates",
                token: "instantiationToken",
                step_state: "Step Mode",
            },
        }
    }

    /// The directional-derivative functions (FMI 3.0 adds the adjoint, vᵀJ).
    fn derivatives(&self) -> String {
        match self.version {
            FmiVersion::V2 => "<code>fmi2GetDirectionalDerivative</code> gives".into(),
            FmiVersion::V3 => "<code>fmi3GetDirectionalDerivative</code> (J·v) and \
                               <code>fmi3GetAdjointDerivative</code> (vᵀ·J) give"
                .into(),
        }
    }

    /// Element (i, j) of the 2×2 array `name` in a rule: `name[i,j]` in FMI 2.0, where each
    /// element is a variable; the array `name`, element-wise, in FMI 3.0.
    fn element(&self, name: &str) -> String {
        match self.version {
            FmiVersion::V2 => format!("<code>{name}[i,j]</code>"),
            FmiVersion::V3 => format!("<code>{name}</code>"),
        }
    }
}

/// What the page of a model says beyond its variable table.
pub trait Documented: Model {
    const ICON: icon::Kind;
    /// The equations (MathML) with a few words, citing docs/model.md.
    fn equations() -> String;
    /// The interfaces in words, with the functions of `api`.
    fn interfaces(api: &Api) -> String;
    /// The parameters' meaning, unit, default and rule (FMI 2.0 names: a 2×2 group is one row
    /// `name[i,j]`).
    fn parameter_rows() -> Vec<Row>;
    /// Rules that depend on other parameters (HTML), which no static bound of the model
    /// description can state.
    fn cross_rules(api: &Api) -> String;
}

impl Documented for PlantFmu {
    const ICON: icon::Kind = icon::Kind::Plant;

    fn cross_rules(_: &Api) -> String {
        "<code>alpha</code> is only checked without <code>custom_coefficients</code> (then any value is accepted \
         and ignored)."
            .into()
    }

    fn equations() -> String {
        format!(
            "<p>Roll angle φ (rad) and roll rate p (rad/s) of a slender delta wing; f, u and the disturbance d \
             are roll accelerations (rad/s²). The coefficients come from the aerodynamic coefficients a1…a5 \
             (the table below, or your own with <code>custom_coefficients</code>), C and the damping D \
             (docs/model.md §1.1–§1.3).</p>\n{}",
            math::plant()
        )
    }

    fn interfaces(api: &Api) -> String {
        let states: Vec<String> = fmi_layer::continuous_states::<Self>()
            .map(|(d, s)| {
                format!(
                    "<code>{}</code> (derivative <code>{}</code>)",
                    Self::VARIABLES[s].name,
                    Self::VARIABLES[d].name
                )
            })
            .collect();
        let (f, token, event_update) = (api.f, api.token, api.event_update);
        let (held, ended) = match api.version {
            FmiVersion::V2 => (
                "held over the step (or ramped with their first derivatives)",
                "<code>fmi2GetBooleanStatus(fmi2Terminated)</code> gives <code>fmi2True</code> and \
                 <code>fmi2GetRealStatus(fmi2LastSuccessfulTime)</code> the start of that step, where the state stays \
                 readable; a further <code>fmi2DoStep</code> is refused.",
            ),
            FmiVersion::V3 => (
                "held over the step (FMI 3.0 has no input derivatives)",
                "its out-argument <code>terminateSimulation</code> is <code>fmi3True</code> and \
                 <code>lastSuccessfulTime</code> the start of that step, where the state stays readable; the master \
                 then calls <code>fmi3Terminate</code> (a further <code>fmi3DoStep</code> is refused). \
                 <code>fmi3DoStep</code> never returns early and never asks for event handling \
                 (<code>earlyReturn</code> and <code>eventHandlingNeeded</code> are <code>fmi3False</code>).",
            ),
        };
        format!(
            "<p><b>Co-Simulation.</b> Each <code>{f}DoStep</code> integrates the equations with Dormand–Prince 5(4) \
             and error control, the inputs <code>u</code>, <code>d_ext</code> {held}. A step whose state leaves the \
             admissible region |φ| ≤ {limit:e} rad, |p| ≤ {limit:e} rad/s (the open loop escapes in finite time from \
             large states) ends the simulation the FMI way: <code>{f}DoStep</code> returns <code>{f}Discard</code> \
             with a log message naming the time and state, {ended}</p>\n\
             <p><b>Model Exchange</b> (same binary and {token}): continuous states {}; {} event indicators, \
             <code>{limit:e} − |phi|</code> and <code>{limit:e} − |p|</code>, mark the admissible region; at their \
             crossing <code>{event_update}</code> sets <code>terminateSimulation</code> and returns <code>{f}Warning</code> \
             with the time and state (as does <code>{f}CompletedIntegratorStep</code> after an integrator step that \
             ends outside the region).</p>\n\
             <p>{} the exact Jacobian of the state derivatives and outputs with respect to the states and inputs, in \
             both interfaces (docs/model.md §1.4–§1.6, §5.1).</p>\n",
            states.join(", "),
            fmi_layer::number_of_event_indicators::<Self>(),
            api.derivatives(),
            limit = wingrock::plant::RUNAWAY_LIMIT,
        )
    }

    fn parameter_rows() -> Vec<Row> {
        rows(PlantParams::declarations(), &PlantParams::default())
    }
}

impl Documented for ControllerFmu {
    const ICON: icon::Kind = icon::Kind::Controller;

    fn cross_rules(api: &Api) -> String {
        format!(
            "|{c0}| ≤ <code>M_c</code>, <code>sigma_min</code> ≤ {sigma0} ≤ <code>sigma_max</code>{each}, \
             <code>sigma_min</code> &lt; <code>sigma_max</code>; <code>model_alpha</code> is only checked without \
             <code>model_custom_coefficients</code>.",
            c0 = api.element("c0"),
            sigma0 = api.element("sigma0"),
            each = if api.version == FmiVersion::V3 { " (element-wise)" } else { "" },
        )
    }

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

    fn interfaces(api: &Api) -> String {
        let (f, token, event_update) = (api.f, api.token, api.event_update);
        format!(
            "<p><b>Co-Simulation.</b> At each communication point the controller samples <code>phi</code>, \
             <code>p</code> (and the reference) and computes <code>u</code> at once: the outputs depend directly on \
             the inputs, so a Gauss–Seidel master reads <code>u</code> right after setting <code>phi</code>, \
             <code>p</code>. <code>{f}DoStep</code> then moves the adaptive states (θ, centres, widths, kp, ki, \
             ∫s dt) across the step with that sample held.</p>\n\
             <p><b>Model Exchange</b> (same binary and {token}): a sampled unit. It has no continuous states and no \
             event indicators; instead a time event every <code>sample_period</code> (s) from the start time, \
             reported as <code>nextEventTime</code> by <code>{event_update}</code>. At each event it adapts over the \
             elapsed period, samples the inputs and holds <code>u</code> and the other outputs until the next \
             event, which reproduces the Co-Simulation controller with communication step \
             <code>sample_period</code> (docs/model.md §2.7, §5.2).</p>\n\
             <p>{} the exact derivatives of <code>u</code>, <code>s</code>, <code>e1</code>, <code>e2</code> and \
             <code>f_hat</code> with respect to <code>phi</code>, <code>p</code> and the external reference, through \
             the fuzzy system and the PI term (zero between Model Exchange events, where the outputs are held).</p>\n",
            api.derivatives()
        )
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

fn start_text<M: Model>(v: &fmi_layer::Variable<M>, default: &M) -> String {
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

/// A name cell: the name as code, then an array's shape (`<code>c0</code> [2, 2]`).
fn name_cell(name: &str, shape: Shape) -> String {
    let dims: Vec<String> = shape.dimensions().iter().map(usize::to_string).collect();
    match dims.is_empty() {
        true => format!("<code>{}</code>", escape(name)),
        false => format!("<code>{}</code> [{}]", escape(name), dims.join(", ")),
    }
}

/// The start values of an FMI 3.0 variable as its model description writes them (an array's
/// space-separated, row-major); empty without a start.
fn view_start<M: Model>(v: &View<M>, default: &M) -> String {
    let starts: Vec<String> = v.element_variables().iter().map(|e| start_text(e, default)).collect();
    if starts.iter().all(String::is_empty) {
        return String::new();
    }
    starts.join(" ")
}

/// The unit of an FMI 3.0 variable: the one its elements share, else per row of a matrix whose
/// rows each share one (`rad (row 1), rad/s (row 2)`), else each element's.
fn view_unit<M: Model>(v: &View<M>) -> String {
    if let Some(u) = v.unit {
        return u.into();
    }
    let units: Vec<&str> = v.element_variables().iter().map(|e| e.unit.unwrap_or("")).collect();
    if units.iter().all(|u| u.is_empty()) {
        return String::new();
    }
    if let Shape::Matrix(_, columns) = v.shape {
        let rows: Vec<&[&str]> = units.chunks(columns).collect();
        if rows.iter().all(|r| r.iter().all(|u| *u == r[0])) {
            return rows
                .iter()
                .enumerate()
                .map(|(k, r)| format!("{} (row {})", r[0], k + 1))
                .collect::<Vec<_>>()
                .join(", ");
        }
    }
    units.join(" ")
}

/// The parameter rows as `api`'s version names them: FMI 2.0 as declared; FMI 3.0 with each
/// group `name[i,j]` as its array `name`, its shape, unit and start values as the FMI 3.0 model
/// description declares them. An error names a row with no FMI 3.0 variable of its kind.
fn parameter_lines<M: Documented>(api: &Api, views: &[View<M>]) -> Result<Vec<(Row, Shape)>, String> {
    let rows = M::parameter_rows();
    if api.version == FmiVersion::V2 {
        return Ok(rows.into_iter().map(|r| (r, Shape::Scalar)).collect());
    }
    let default = M::default();
    rows.into_iter()
        .map(|mut r| {
            let (name, group) = match r.name.strip_suffix("[i,j]") {
                Some(base) => (base.to_string(), true),
                None => (r.name.clone(), false),
            };
            let v = views
                .iter()
                .find(|v| v.name == name && (v.shape != Shape::Scalar) == group)
                .ok_or_else(|| format!("{}: parameter row {} has no FMI 3.0 variable", M::MODEL_IDENTIFIER, r.name))?;
            if group {
                r.default = view_start(v, &default);
                r.unit = view_unit(v);
            }
            r.name = name;
            Ok((r, v.shape))
        })
        .collect()
}

fn parameter_table(api: &Api, lines: &[(Row, Shape)], cross_rules: &str) -> String {
    let mut t =
        String::from("<table><tr><th>name</th><th>unit</th><th>default</th><th>rule</th><th>variability</th><th>description</th></tr>\n");
    for (r, shape) in lines {
        t.push_str(&format!(
            "<tr><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>\n",
            name_cell(&r.name, *shape),
            escape(&r.unit),
            escape(&r.default),
            code_spans(&r.rule),
            r.variability,
            escape(r.description)
        ));
    }
    let (f, set_real, step_state) = (api.f, api.set_real, api.step_state);
    t.push_str(&format!(
        "</table>\n<p>Rules across parameters, checked at initialization: {cross_rules} A broken rule makes \
         <code>{f}ExitInitializationMode</code> return <code>{f}Error</code> with a message naming the \
         parameter. A <i>tunable</i> parameter may also be set during a run ({step_state}, Event Mode): it \
         acts from the next step or event, and a value the rules refuse makes that <code>{set_real}</code> \
         return <code>{f}Error</code> and leaves the parameters as they were.</p>\n"
    ));
    t
}

/// One row of the variable table.
struct VariableLine {
    name: &'static str,
    shape: Shape,
    value_reference: u32,
    /// The FMI 3.0 type (the FMI 2.0 table has no type column).
    ty: Option<&'static str>,
    causality: &'static str,
    unit: String,
    start: String,
    description: &'static str,
}

/// The variables as `api`'s version declares them: FMI 2.0 every scalar of the table, FMI 3.0
/// every variable of its view (an array one line).
fn variable_lines<M: Model>(api: &Api, views: &[View<M>]) -> Vec<VariableLine> {
    let default = M::default();
    match api.version {
        FmiVersion::V2 => M::VARIABLES
            .iter()
            .map(|v| VariableLine {
                name: v.name,
                shape: Shape::Scalar,
                value_reference: v.value_reference,
                ty: None,
                causality: v.causality.as_str(),
                unit: v.unit.unwrap_or("").into(),
                start: start_text(v, &default),
                description: v.description,
            })
            .collect(),
        FmiVersion::V3 => views
            .iter()
            .map(|v| VariableLine {
                name: v.name,
                shape: v.shape,
                value_reference: v.value_reference,
                ty: Some(v.ty.element_name()),
                causality: v.first.causality.as_str(),
                unit: view_unit(v),
                start: view_start(v, &default),
                description: v.description,
            })
            .collect(),
    }
}

fn variable_table<M: Model>(api: &Api, views: &[View<M>]) -> String {
    let lines = variable_lines(api, views);
    let typed = api.version == FmiVersion::V3;
    let mut t = format!(
        "<table><tr><th>name</th><th>vr</th>{}<th>causality</th><th>unit</th><th>start</th><th>description</th></tr>\n",
        if typed { "<th>type</th>" } else { "" }
    );
    for l in lines {
        t.push_str(&format!(
            "<tr><td>{}</td><td>{}</td>{}<td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>\n",
            name_cell(l.name, l.shape),
            l.value_reference,
            l.ty.map_or(String::new(), |ty| format!("<td>{ty}</td>")),
            l.causality,
            escape(&l.unit),
            escape(&l.start),
            escape(l.description)
        ));
    }
    t.push_str("</table>\n");
    t
}

/// What FMI 3.0 changes in how the variables are read (nothing for FMI 2.0): arrays are one
/// variable, enumerations have their own functions.
fn fmi3_variables_text<M: Model>(api: &Api, views: &[View<M>]) -> String {
    if api.version != FmiVersion::V3 {
        return String::new();
    }
    let list = |pick: &dyn Fn(&View<M>) -> bool| {
        views.iter().filter(|v| pick(v)).map(|v| name_cell(v.name, v.shape)).collect::<Vec<_>>().join(", ")
    };
    let arrays = list(&|v| v.shape != Shape::Scalar);
    let types: Vec<view::Type> = views.iter().filter(|v| v.shape != Shape::Scalar).map(|v| v.ty).collect();
    let access = |what: &str| match types.first() {
        Some(ty) if types.iter().all(|t| t == ty) => format!("<code>fmi3{what}{}</code>", ty.access_name()),
        _ => format!("<code>fmi3{what}</code> of its type"),
    };
    let enums = list(&|v| v.ty == view::Type::Enumeration);
    let mut p = String::from("<p><b>FMI 3.0 variables.</b>");
    if !arrays.is_empty() {
        p.push_str(&format!(
            " The arrays {arrays} are one variable each, with one value reference (that of their first element \
             in the FMI 2.0 FMU): one {get} or {set} of it passes all its values in row-major order.",
            get = access("Get"),
            set = access("Set"),
        ));
    }
    if !enums.is_empty() {
        p.push_str(&format!(
            " {enums}: an Enumeration (its items in the parameter table), read and set with \
             <code>fmi3GetInt64</code> and <code>fmi3SetInt64</code>."
        ));
    }
    if let Some(t) = views.iter().find(|v| v.first.causality == Causality::Independent) {
        p.push_str(&format!(" The independent variable is <code>{}</code>.", escape(t.name)));
    }
    p.push_str("</p>\n");
    p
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

/// `documentation/index.html` of model `M` in the archive of FMI version `version` (the commit
/// from the workspace at `root`).
pub fn index_html<M: Documented>(root: &Path, version: FmiVersion) -> Result<String, String> {
    let api = Api::of(version);
    let views = view::variables::<M>().map_err(|e| format!("{}: {e}", M::MODEL_IDENTIFIER))?;
    let run = plot::run()?;
    let lines = variable_lines(&api, &views);
    let of = |causality: Causality| {
        let names = lines.iter().filter(|l| l.causality == causality.as_str()).map(|l| name_cell(l.name, l.shape));
        names.collect::<Vec<_>>().join(", ")
    };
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
<tr><td>{token}</td><td><code>{guid}</code></td></tr>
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
{interface_text}{variables_text}{threads_text}
<h2>5. Parameters</h2>
{parameters}
<h2>6. Variables</h2>
{variables}
<h2>7. Citation and licence</h2>
<p>The controller and the test cases reproduce {PAPER}; the plant model is after {PLANT_SOURCE}. The repository's
<code>docs/model.md</code> documents the model in full (the section numbers above refer to it), including where the
paper's equations are corrected.</p>
<p>Built by wingrock-fmu {version} (commit <code>{commit}</code>). Licence: {LICENSE}, at your option.</p>
<h2>8. Files in this archive</h2>
{files}
</body></html>
"#,
        id = M::MODEL_IDENTIFIER,
        description = escape(M::DESCRIPTION),
        version = env!("CARGO_PKG_VERSION"),
        commit = commit(root),
        interfaces = if fmi_layer::has_model_exchange::<M>() {
            format!("FMI {} Co-Simulation and Model Exchange (one binary, one {})", api.number, api.token)
        } else {
            format!("FMI {} Co-Simulation", api.number)
        },
        token = api.token,
        guid = match version {
            FmiVersion::V2 => fmi_layer::guid::<M>(),
            FmiVersion::V3 => fmi_layer::fmi3::xml::instantiation_token::<M>(),
        },
        start = M::DEFAULT_EXPERIMENT.start_time,
        stop = M::DEFAULT_EXPERIMENT.stop_time,
        step = M::DEFAULT_EXPERIMENT.step_size,
        inputs = of(Causality::Input),
        outputs = of(Causality::Output),
        equations = M::equations(),
        coefficients = coefficient_table(),
        diagram = diagram::svg(M::MODEL_IDENTIFIER),
        plot = plot::svg(&run),
        interface_text = M::interfaces(&api),
        variables_text = fmi3_variables_text(&api, &views),
        threads_text = threads_text(&api),
        parameters = parameter_table(&api, &parameter_lines::<M>(&api, &views)?, &M::cross_rules(&api)),
        variables = variable_table(&api, &views),
        files = files_list(M::MODEL_IDENTIFIER, version),
    ))
}

/// The archive's other files that the page links to: (path in the archive, what it is).
pub fn linked_files(id: &str, version: FmiVersion) -> Vec<(String, &'static str)> {
    let (lic, refs) = (crate::licenses::FOLDER, crate::reference::DIR);
    vec![
        ("modelDescription.xml".into(), "the model description"),
        (icon_path(version).into(), "the icon"),
        (format!("{lic}/LICENSE-MIT"), "the MIT licence"),
        (format!("{lic}/LICENSE-APACHE"), "the Apache-2.0 licence"),
        (format!("{lic}/{}", crate::licenses::LIST), "the third-party crates and their licence texts"),
        (format!("{refs}/fmi-ls-manifest.xml"), "the reference material's manifest (FMI-LS-REF)"),
        (format!("{refs}/experiments.xml"), "the reference experiments: start values, stimuli, outputs, tolerances"),
        (format!("{refs}/{id}_out.csv"), "the default experiment's outputs"),
    ]
}

/// `path` (from the archive's root) relative to `documentation/`.
fn from_documentation(path: &str) -> String {
    path.strip_prefix("documentation/").map_or_else(|| format!("../{path}"), str::to_string)
}

/// The list of [`linked_files`] as relative links.
fn files_list(id: &str, version: FmiVersion) -> String {
    let items = linked_files(id, version).into_iter().map(|(path, what)| {
        format!("<li><a href=\"{}\"><code>{}</code></a>: {what}</li>", from_documentation(&path), escape(&path))
    });
    format!("<ul>\n{}\n</ul>", items.collect::<Vec<_>>().join("\n"))
}

/// The thread-safety contract (the repository's `docs/reliability.md`).
fn threads_text(api: &Api) -> String {
    let f = api.f;
    format!(
        "<p><b>Threads.</b> Distinct instances may be called from any threads at the same time; they share \
         nothing but the library's table of live instances. One instance is called from one thread at a time: a \
         call that comes while another thread is in a call on the same instance is refused with \
         <code>{f}Error</code> and a log message, and does not wait. A handle that was freed stays refused, \
         even when a new instance takes its memory; <code>{f}FreeInstance</code> during another thread's call \
         on the instance frees it when that call returns.</p>\n"
    )
}

/// Where an archive of `version` carries the model's icon: `model.png` (FMI 2.0 §2.3),
/// `terminalsAndIcons/icon.png` (FMI 3.0 §2.4.9; FMI 3.0 has no `model.png`).
pub const fn icon_path(version: FmiVersion) -> &'static str {
    match version {
        FmiVersion::V2 => "model.png",
        FmiVersion::V3 => "terminalsAndIcons/icon.png",
    }
}

/// The documentation of `M` in an archive of `version`: the page and the icon.
pub fn entries<M: Documented>(root: &Path, version: FmiVersion) -> Result<Vec<Entry>, String> {
    Ok(vec![
        Entry::new("documentation/index.html", index_html::<M>(root, version)?),
        Entry::new(icon_path(version), icon::png(M::ICON)?),
    ])
}

#[cfg(test)]
mod tests {
    use super::*;
    use quick_xml::events::Event;
    use wingrock_fmus::GENERATION_DATE;

    fn page<M: Documented>(version: FmiVersion) -> String {
        index_html::<M>(&crate::workspace_root(), version).unwrap()
    }

    /// The cells of each row of the table after heading `h2` (tags inside a cell kept).
    fn table_after(html: &str, h2: &str) -> Vec<Vec<String>> {
        let at = html.find(&format!("<h2>{h2}</h2>")).unwrap_or_else(|| panic!("no section {h2}"));
        let table = &html[at..at + html[at..].find("</table>").unwrap()];
        table
            .split("<tr><td>")
            .skip(1)
            .map(|r| r.trim_end_matches("</td></tr>\n").split("</td><td>").map(String::from).collect())
            .collect()
    }

    /// `<code>name</code>` or `<code>name</code> [2, 2]` as (name, dimensions).
    fn name_and_shape(cell: &str) -> (String, Vec<usize>) {
        let rest = cell.strip_prefix("<code>").unwrap_or_else(|| panic!("name cell {cell}"));
        let (name, shape) = rest.split_once("</code>").unwrap();
        let dims = shape.trim().trim_start_matches('[').trim_end_matches(']');
        (name.into(), dims.split(", ").filter(|d| !d.is_empty()).map(|d| d.parse().unwrap()).collect())
    }

    /// The FMI 3.0 model description's variables: name, dimensions, value reference, type,
    /// causality, start (enumeration starts as item names, as the page writes them).
    fn described<M: Model>() -> Vec<(String, Vec<usize>, String, String, String, String)> {
        let xml = fmi_layer::fmi3::xml::model_description::<M>(GENERATION_DATE);
        let mut reader = quick_xml::Reader::from_str(&xml);
        let (mut out, mut inside) = (Vec::new(), false);
        loop {
            let (e, empty) = match reader.read_event().unwrap() {
                Event::Start(e) => (e, false),
                Event::Empty(e) => (e, true),
                Event::End(e) if e.name().as_ref() == b"ModelVariables" => break,
                Event::Eof => panic!("no ModelVariables"),
                _ => continue,
            };
            let tag = String::from_utf8(e.name().as_ref().to_vec()).unwrap();
            let attr = |key: &str| {
                e.attributes()
                    .map(Result::unwrap)
                    .find(|a| a.key.as_ref() == key.as_bytes())
                    .map(|a| a.unescape_value().unwrap().into_owned())
            };
            match tag.as_str() {
                "ModelVariables" => inside = true,
                "Dimension" if inside => {
                    let last: &mut (String, Vec<usize>, String, String, String, String) = out.last_mut().unwrap();
                    last.1.push(attr("start").unwrap().parse().unwrap());
                }
                _ if inside => {
                    let mut start = attr("start").unwrap_or_default();
                    if let Some(ty) = attr("declaredType").filter(|_| tag == "Enumeration") {
                        let e = M::ENUMERATIONS.iter().find(|e| e.name == ty).unwrap();
                        start = e.items.iter().find(|i| i.value.to_string() == start).unwrap().name.into();
                    }
                    let causality = attr("causality").unwrap_or_else(|| "local".into());
                    out.push((attr("name").unwrap(), vec![], attr("valueReference").unwrap(), tag, causality, start));
                    let _ = empty;
                }
                _ => {}
            }
        }
        out
    }

    /// The text around the first `needle` in `html`, if any.
    fn around(html: &str, needle: &str) -> Option<String> {
        let at = html.find(needle)?;
        let from = html.floor_char_boundary(at.saturating_sub(80));
        Some(html[from..html.ceil_char_boundary((at + 80).min(html.len()))].to_string())
    }

    /// The page without its variable table, whose descriptions are the model description's,
    /// the same text in both versions.
    fn prose(html: &str) -> String {
        let (at, end) = (html.find("<h2>6. Variables</h2>").unwrap(), html.find("<h2>7.").unwrap());
        format!("{}{}", &html[..at], &html[end..])
    }

    fn check_versions<M: Documented>() {
        let (two, three) = (prose(&page::<M>(FmiVersion::V2)), prose(&page::<M>(FmiVersion::V3)));
        let id = M::MODEL_IDENTIFIER;
        for (html, wrong) in [(&two, "fmi3"), (&two, "instantiationToken"), (&three, "fmi2"), (&three, "GUID")] {
            assert_eq!(around(html, wrong), None, "{id}: {wrong} on the other version's page");
        }
        for must in ["fmi2DoStep", "fmi2GetDirectionalDerivative", "fmi2NewDiscreteStates", "fmi2SetReal", "GUID"] {
            assert!(two.contains(must), "{id}: no {must} on the 2.0 page");
        }
        for must in [
            "FMI 3.0 Co-Simulation",
            "<td>instantiationToken</td>",
            "fmi3DoStep",
            "fmi3UpdateDiscreteStates",
            "fmi3GetDirectionalDerivative",
            "fmi3GetAdjointDerivative",
            "fmi3ExitInitializationMode",
            "fmi3SetFloat64",
            "Step Mode",
        ] {
            assert!(three.contains(must), "{id}: no {must} on the 3.0 page");
        }
        assert!(three.contains(fmi_layer::fmi3::xml::instantiation_token::<M>()));
    }

    #[test]
    fn each_page_names_its_own_version() {
        check_versions::<PlantFmu>();
        check_versions::<ControllerFmu>();
        // The runaway in FMI 3.0 Co-Simulation: out-arguments of fmi3DoStep, no status functions.
        let plant = page::<PlantFmu>(FmiVersion::V3);
        for must in ["fmi3Discard", "<code>terminateSimulation</code> is <code>fmi3True</code>", "lastSuccessfulTime"] {
            assert!(plant.contains(must), "no {must} on the plant's 3.0 page");
        }
        assert!(page::<PlantFmu>(FmiVersion::V2).contains("fmi2GetRealStatus(fmi2LastSuccessfulTime)"));
    }

    /// Issue 27: the thread-safety contract on every page, with the page's own status names.
    #[test]
    fn each_page_states_the_thread_contract() {
        for (version, f) in [(FmiVersion::V2, "fmi2"), (FmiVersion::V3, "fmi3")] {
            for html in [page::<PlantFmu>(version), page::<ControllerFmu>(version)] {
                assert!(html.contains("Distinct instances may be called from any threads"), "{f}");
                assert!(html.contains(&format!("refused with <code>{f}Error</code>")), "{f}");
            }
        }
    }

    fn check_variable_table<M: Documented>() {
        let rows = table_after(&page::<M>(FmiVersion::V3), "6. Variables");
        let listed: Vec<_> = rows
            .iter()
            .map(|r| {
                let (name, dims) = name_and_shape(&r[0]);
                (name, dims, r[1].clone(), r[2].clone(), r[3].clone(), r[5].clone())
            })
            .collect();
        assert_eq!(listed, described::<M>(), "{}: the 3.0 page's variables", M::MODEL_IDENTIFIER);
    }

    #[test]
    fn fmi3_variable_table_is_the_fmi3_model_description() {
        check_variable_table::<PlantFmu>();
        check_variable_table::<ControllerFmu>();
        // FMI 2.0: one row per scalar, the elements by their own names.
        let two = table_after(&page::<ControllerFmu>(FmiVersion::V2), "6. Variables");
        assert_eq!(two.len(), ControllerFmu::VARIABLES.len());
        assert!(two.iter().any(|r| r[0] == "<code>theta[4]</code>"));
    }

    #[test]
    fn fmi3_parameter_table_has_each_array_as_one_row() {
        let three = page::<ControllerFmu>(FmiVersion::V3);
        let rows = table_after(&three, "5. Parameters");
        let c0 = rows.iter().find(|r| r[0].starts_with("<code>c0</code>")).expect("a c0 row");
        assert_eq!(c0[..3], ["<code>c0</code> [2, 2]", "rad (row 1), rad/s (row 2)", "-1 1 -1 1"]);
        let sigma0 = rows.iter().find(|r| r[0].starts_with("<code>sigma0</code>")).expect("a sigma0 row");
        assert_eq!(sigma0[..3], ["<code>sigma0</code> [2, 2]", "rad (row 1), rad/s (row 2)", "1 1 1 1"]);
        for element in ["[i,j]", "c0[", "theta["] {
            assert_eq!(around(&three, element), None, "an FMI 2.0 element name on the 3.0 page");
        }
        // Every FMI 3.0 parameter once, nothing else.
        let mut names: Vec<String> = rows.iter().map(|r| name_and_shape(&r[0]).0).collect();
        let mut parameters: Vec<String> =
            described::<ControllerFmu>().into_iter().filter(|v| v.4 == "parameter").map(|v| v.0).collect();
        names.sort();
        parameters.sort();
        assert_eq!(names, parameters);
        // FMI 2.0 keeps the declarations' group rows.
        let two = table_after(&page::<ControllerFmu>(FmiVersion::V2), "5. Parameters");
        assert!(two.iter().any(|r| r[0] == "<code>c0[i,j]</code>" && r[2] == "-1,1,-1,1"));
    }
}
