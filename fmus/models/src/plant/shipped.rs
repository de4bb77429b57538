//! What fmu-build ships of `WingRockPlant` beside its library: the page's texts, the icon and
//! the reference material ([`reference`]).

mod equations;
mod reference;

use fmi_layer::Model;
use wingrock::params::rows;
use wingrock::plant::{RUNAWAY_LIMIT, TABLE};
use wingrock::PlantParams;

use crate::shipped::icon::{Icon, Mark, Paint, Segment};
use crate::shipped::{Api, FmiVersion, Package, Row, Section, Shipped};
use crate::PlantFmu;

impl Shipped for PlantFmu {
    const PACKAGE: Package =
        Package { name: "wingrock-plant-fmu", manifest: "fmus/plant/Cargo.toml", library: "wingrock_plant_fmu" };
    const CITATION: &'static str = crate::shared::CITATION;

    /// The wing with its roll: an arc under it with an arrowhead.
    fn icon() -> Icon {
        let arc = vec![Segment::MoveTo(22.0, 96.0), Segment::QuadTo(64.0, 124.0, 106.0, 96.0)];
        let head = vec![
            Segment::MoveTo(114.0, 88.0),
            Segment::LineTo(108.0, 108.0),
            Segment::LineTo(96.0, 94.0),
            Segment::Close,
        ];
        Icon {
            tile: [0xe4, 0xee, 0xfb],
            marks: vec![
                crate::shared::wing(),
                Mark { path: arc, ink: crate::shared::ACCENT, paint: Paint::Stroke(5.0), rotate: None },
                Mark { path: head, ink: crate::shared::ACCENT, paint: Paint::Fill, rotate: None },
            ],
        }
    }

    fn equations() -> String {
        format!(
            "<p>Roll angle φ (rad) and roll rate p (rad/s) of a slender delta wing; f, u and the disturbance d \
             are roll accelerations (rad/s²). The coefficients come from the aerodynamic coefficients a1…a5 \
             (the table below, or your own with <code>custom_coefficients</code>), C and the damping D \
             (docs/model.md §1.1–§1.3).</p>\n{}",
            equations::plant()
        )
    }

    fn sections() -> Vec<Section> {
        vec![coefficients()]
    }

    fn cross_rules(_: &Api) -> String {
        "<code>alpha</code> is only checked without <code>custom_coefficients</code> (then any value is accepted \
         and ignored)."
            .into()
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
            limit = RUNAWAY_LIMIT,
        )
    }

    fn parameter_rows() -> Vec<Row> {
        rows(PlantParams::declarations(), &PlantParams::default())
    }

    fn reference() -> Result<crate::shipped::reference::Reference, String> {
        reference::reference()
    }
}

/// The α table with what each coefficient multiplies (docs/model.md §1.2): a section of the
/// plant's page and of the controller's, whose `model_*` parameters build the model of `smc`
/// from it.
pub(crate) fn coefficients() -> Section {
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
    Section { title: "Aerodynamic coefficients", html: t }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The runaway in FMI 3.0 Co-Simulation: out-arguments of fmi3DoStep, no status functions;
    /// in FMI 2.0 the status functions.
    #[test]
    fn interfaces_end_the_runaway_the_way_of_each_version() {
        let three = PlantFmu::interfaces(&Api::of(FmiVersion::V3));
        for must in ["fmi3Discard", "<code>terminateSimulation</code> is <code>fmi3True</code>", "lastSuccessfulTime"] {
            assert!(three.contains(must), "no {must} in the plant's FMI 3.0 interfaces");
        }
        assert!(!three.contains("fmi2"));
        let two = PlantFmu::interfaces(&Api::of(FmiVersion::V2));
        assert!(two.contains("fmi2GetRealStatus(fmi2LastSuccessfulTime)"));
        assert!(!two.contains("fmi3"));
    }

    #[test]
    fn package_is_the_cdylib_exporting_the_plant() {
        crate::shipped::tests::check_package::<PlantFmu>();
    }
}
