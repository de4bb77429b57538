//! What fmu-build ships of `WingRockActuator` beside its library: the page's texts, the icon and
//! the reference material ([`reference`]).

mod equations;
mod reference;

use fmi_layer::Model;
use wingrock::params::rows;
use wingrock::ActuatorParams;

use crate::shipped::icon::{polyline, Icon, Mark, Paint};
use crate::shipped::{Api, FmiVersion, Package, Row, Section, Shipped};
use crate::ActuatorFmu;

impl Shipped for ActuatorFmu {
    const PACKAGE: Package = Package {
        name: "wingrock-actuator-fmu",
        manifest: "fmus/actuator/Cargo.toml",
        library: "wingrock_actuator_fmu",
    };
    const CITATION: &'static str = crate::shared::CITATION;

    /// The wing over a step command (thin) and the actuator's answer to it: the slew at the rate
    /// limit, then the lag's approach.
    fn icon() -> Icon {
        let command = polyline([(18.0, 112.0), (36.0, 112.0), (36.0, 80.0), (110.0, 80.0)]);
        let slew = [(36.0, 112.0), (58.0, 88.0)];
        let lag = (1..=25).map(|k| {
            let x = 58.0 + 2.0 * k as f32;
            (x, 80.0 + 8.0 * (-(x - 58.0) / 9.0).exp())
        });
        Icon {
            tile: [0xe6, 0xf2, 0xe4],
            marks: vec![
                crate::shared::wing(),
                Mark { path: command, ink: crate::shared::INK, paint: Paint::Stroke(2.5), rotate: None },
                Mark {
                    path: polyline(slew.into_iter().chain(lag)),
                    ink: crate::shared::ACCENT,
                    paint: Paint::Stroke(5.0),
                    rotate: None,
                },
            ],
        }
    }

    fn equations() -> String {
        format!(
            "<p>The applied roll acceleration u (rad/s²), the plant's input, follows the command u<sub>cmd</sub> \
             (the controller's u) through a first-order lag of time constant τ (<code>tau</code>), towards the \
             command clipped to the position limit ±u<sub>max</sub> (<code>u_max</code>), its rate limited to \
             ±u̇<sub>max</sub> (<code>rate_max</code>); u(0) = <code>u0</code> (docs/model.md §9.1). Over a \
             communication step of length h with the command held the solution is known in closed form (§9.4), \
             with c the clipped command: on the lag within u̇<sub>max</sub>·τ of c, else at the rate limit for a \
             time t<sub>1</sub> and on the lag from there.</p>\n{}",
            equations::actuator()
        )
    }

    fn sections() -> Vec<Section> {
        vec![limits()]
    }

    fn cross_rules(_: &Api) -> String {
        "|<code>u0</code>| ≤ <code>u_max</code> (also when a tunable is set: a <code>u_max</code> below \
         |<code>u0</code>| is refused)."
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
        let held = match api.version {
            FmiVersion::V2 => "held over the step (<code>canInterpolateInputs</code> is false)",
            FmiVersion::V3 => "held over the step (FMI 3.0 has no input derivatives)",
        };
        format!(
            "<p><b>Co-Simulation.</b> Each <code>{f}DoStep</code> advances u by the exact solution over the step, \
             the input <code>u_cmd</code> {held}: no integrator and no tolerance, for any step and any τ &gt; 0; u \
             never passes the clipped command, and every step of finite inputs succeeds. The output \
             <code>u</code> is the state, so it does not depend on <code>u_cmd</code> directly: a master may read \
             it before it sets the command.</p>\n\
             <p><b>Model Exchange</b> (same binary and {token}): continuous state {}; no event indicators and no \
             time events (<code>{event_update}</code> has nothing to do): the right-hand side is continuous \
             across its kinks, the edges of the lag's band and of the position limit, so an integrator steps \
             over them without an event.</p>\n\
             <p>{} the exact partial derivatives of <code>der(u)</code> with respect to <code>u</code> and \
             <code>u_cmd</code> where the right-hand side is differentiable, and at a kink those of its linear \
             side (the table above; docs/model.md §9.3), in both interfaces.</p>\n",
            states.join(", "),
            api.derivatives(),
        )
    }

    fn parameter_rows() -> Vec<Row> {
        rows(ActuatorParams::declarations(), &ActuatorParams::default())
    }

    fn reference() -> Result<crate::shipped::reference::Reference, String> {
        reference::reference()
    }
}

/// Where each limit acts and the partial derivatives there (docs/model.md §9.3), with the
/// defaults' numbers.
fn limits() -> Section {
    let d = ActuatorParams::default();
    let html = format!(
        "<table><tr><th>region</th><th>u̇</th><th>∂u̇/∂u</th><th>∂u̇/∂u<sub>cmd</sub></th></tr>\n\
         <tr><td>on the lag, |u<sub>cmd</sub>| ≤ u<sub>max</sub></td><td>(u<sub>cmd</sub> − u)/τ</td>\
         <td>−1/τ</td><td>1/τ</td></tr>\n\
         <tr><td>on the lag, command clipped (|u<sub>cmd</sub>| &gt; u<sub>max</sub>)</td>\
         <td>(±u<sub>max</sub> − u)/τ</td><td>−1/τ</td><td>0</td></tr>\n\
         <tr><td>at the rate limit (|sat(u<sub>cmd</sub>) − u|/τ &gt; u̇<sub>max</sub>)</td>\
         <td>±u̇<sub>max</sub></td><td>0</td><td>0</td></tr>\n</table>\n\
         <p>With the defaults (τ = {tau} s, u<sub>max</sub> = {u_max} rad/s², u̇<sub>max</sub> = {rate} rad/s³) \
         the actuator is the linear lag within u̇<sub>max</sub>·τ = {band} rad/s² of the clipped command and \
         slews at {rate} rad/s³ farther away: full authority from neutral takes {full} s, a reversal from \
         −u<sub>max</sub> to u<sub>max</sub> {reversal} s (docs/model.md §9.2). Each limit acts strictly \
         beyond its kink; the command is clipped, not the state, so a u that starts inside the limits stays \
         inside, and one left outside (a <code>u_max</code> lowered during a run) returns at the rate limit. \
         <code>tau</code>, <code>rate_max</code> and <code>u_max</code> are tunable: they act from the next step \
         (in Model Exchange at once), the state carries over.</p>\n",
        tau = d.tau,
        u_max = d.u_max,
        rate = d.rate_max,
        band = d.rate_max * d.tau,
        full = d.u_max / d.rate_max,
        reversal = 2.0 * d.u_max / d.rate_max,
    );
    Section { title: "Limits and kinks", html }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn package_is_the_cdylib_exporting_the_actuator() {
        crate::shipped::tests::check_package::<ActuatorFmu>();
    }

    /// FMI 2.0 names its status and functions, FMI 3.0 its own; the state is named from the table.
    #[test]
    fn interfaces_name_each_versions_functions_and_the_state() {
        let three = ActuatorFmu::interfaces(&Api::of(FmiVersion::V3));
        assert!(three.contains("fmi3UpdateDiscreteStates") && three.contains("fmi3GetAdjointDerivative"));
        assert!(three.contains("<code>u</code> (derivative <code>der(u)</code>)") && !three.contains("fmi2"));
        let two = ActuatorFmu::interfaces(&Api::of(FmiVersion::V2));
        assert!(two.contains("fmi2NewDiscreteStates") && !two.contains("fmi3"));
    }

    #[test]
    fn parameter_rows_are_the_declarations() {
        let names: Vec<String> = ActuatorFmu::parameter_rows().into_iter().map(|r| r.name).collect();
        assert_eq!(names, ["tau", "rate_max", "u_max", "u0"]);
    }
}
