//! `WingRockActuatedLoop` (docs/model.md §9.7): the plant under the controller through the
//! roll-control actuator, wired by their FMI 3.0 terminals ([`crate::terminals`]): the measurement
//! φ, p from the plant to the controller, the controller's command u to the actuator's `u_cmd`,
//! the actuator's applied `u` to the plant. The packer writes `WingRockActuatedLoop.ssp` and the
//! section "The loop through the actuator" of the three pages from this declaration.

use wingrock::{
    sim::{run_grid_with, Grid, LoopError, Ordering},
    Actuator, ActuatorParams, Controller, ControllerParams, Plant, PlantParams,
};

use crate::shipped::figure::{Block, Diagram, Figure, Note, Panel, Plot, Series, Wire};
use crate::shipped::system::{Component, Link, Page, Part, System};
use crate::terminals::{ACTUATOR_COMMAND, APPLIED_COMMAND, COMMAND, MEASUREMENT};
use crate::{ActuatorFmu, ControllerFmu, PlantFmu, DEFAULT_EXPERIMENT};

/// The closed loop's components and the actuator; controller, actuator, plant from left to right in
/// the diagrams.
pub const SYSTEM: System = System {
    name: "WingRockActuatedLoop",
    description: "Wing-rock plant under the moving-fuzzy sliding-mode controller through the roll-control actuator \
                  (docs/model.md §9.7)",
    components: &[
        Component { name: "plant", model: Part::of::<PlantFmu>(), geometry: [60.0, -20.0, 100.0, 20.0] },
        Component { name: "controller", model: Part::of::<ControllerFmu>(), geometry: [-100.0, -20.0, -60.0, 20.0] },
        Component { name: "actuator", model: Part::of::<ActuatorFmu>(), geometry: [-20.0, -20.0, 20.0, 20.0] },
    ],
    links: &[
        Link { a: ("plant", MEASUREMENT.name), b: ("controller", MEASUREMENT.name) },
        Link { a: ("controller", COMMAND.name), b: ("actuator", ACTUATOR_COMMAND.name) },
        Link { a: ("actuator", APPLIED_COMMAND.name), b: ("plant", COMMAND.name) },
    ],
    // As in the closed loop, no input a user may drive (FMPy's `simulate_ssp` would wire it).
    exposed: &[("controller", "e1")],
    experiment: DEFAULT_EXPERIMENT,
    // The closed loop's: the defaults, then the paper's cases (the runs of docs/model.md §9.7).
    parameter_sets: crate::closed_loop::parameter_sets,
    page: Page { title: "The loop through the actuator", diagram: DIAGRAM, figures },
};

/// The three boxes, the four connections and the optional inputs (dashed).
const DIAGRAM: Diagram = Diagram {
    width: 720.0,
    height: 260.0,
    label: "wiring of the loop through the actuator",
    blocks: &[
        Block { component: "controller", title: "MF-SMC, afsmc, smc", at: [60.0, 60.0, 180.0, 110.0] },
        Block { component: "actuator", title: "lag, rate and position limits", at: [300.0, 60.0, 180.0, 110.0] },
        Block { component: "plant", title: "roll dynamics φ, p", at: [540.0, 60.0, 150.0, 110.0] },
    ],
    wires: &[
        // u: controller → actuator (its u_cmd), actuator → plant.
        Wire { path: "M240,95 L300,95", label: "u", label_at: (270.0, 88.0), optional: false },
        Wire { path: "M480,95 L540,95", label: "u", label_at: (510.0, 88.0), optional: false },
        // phi and p: plant → controller, below the boxes.
        Wire {
            path: "M690,130 L705,130 L705,205 L30,205 L30,130 L60,130",
            label: "phi",
            label_at: (375.0, 199.0),
            optional: false,
        },
        Wire {
            path: "M690,150 L698,150 L698,235 L15,235 L15,150 L60,150",
            label: "p",
            label_at: (375.0, 229.0),
            optional: false,
        },
        Wire { path: "M575,15 L575,60", label: "d_ext (optional)", label_at: (583.0, 30.0), optional: true },
        Wire {
            path: "M150,15 L150,60",
            label: "phi_ref, p_ref, pdot_ref (if external_reference)",
            label_at: (158.0, 30.0),
            optional: true,
        },
    ],
    note: "the actuator's input is u_cmd, its output u; dashed: optional inputs.",
};

/// The result plot: the default case (the paper's small case at α = 25 deg) through the default
/// actuator, run by the Rust core at build time up to the plant's runaway (docs/model.md §9.7):
/// φ(t) against φd(t), and the applied u against the command clipped to the position limit (the
/// command itself winds up far beyond).
fn figures() -> Result<Vec<Figure>, String> {
    let actuator = ActuatorParams::default();
    let mut plant = Plant::new(&PlantParams::default()).map_err(|e| e.to_string())?;
    let mut act = Actuator::new(&actuator).map_err(|e| e.to_string())?;
    let mut ctrl = Controller::new(ControllerParams::default()).map_err(|e| e.to_string())?;
    let grid = Grid { step: DEFAULT_EXPERIMENT.step_size, stop: DEFAULT_EXPERIMENT.stop_time };
    let (samples, result) =
        run_grid_with(&mut plant, Some(&mut act), &mut ctrl, grid, Default::default(), Ordering::GaussSeidel);
    let runaway = match result {
        Err(LoopError::Plant(e)) => e.time,
        Err(e) => return Err(format!("the documentation page's run failed: {e}")),
        Ok(()) => return Err("the default loop through the actuator no longer runs away: update its page".into()),
    };
    let shown: Vec<_> = samples.iter().filter(|s| s.t <= SHOWN_UNTIL).collect();
    let deg = 180.0 / std::f64::consts::PI;
    let series = |y: &dyn Fn(&wingrock::sim::Sample) -> f64, style| Series {
        points: shown.iter().map(|s| (s.t, y(s))).collect(),
        style,
    };
    let angle = Panel {
        ylabel: "roll angle (deg)",
        series: vec![
            series(&|s| (s.phi - s.e1) * deg, "stroke=\"#999\" stroke-width=\"1.5\" stroke-dasharray=\"5 3\""),
            series(&|s| s.phi * deg, "stroke=\"#1f5fa8\" stroke-width=\"1.5\""),
        ],
        scale_from: 0.0,
        clip: "clip-actuated-phi",
        note: Note::Legend(&[("— φ(t)", "#1f5fa8"), ("– – reference φd(t) = sin t", "#777")]),
    };
    let u_max = actuator.u_max;
    let control = Panel {
        ylabel: "roll acceleration (rad/s²)",
        series: vec![
            series(&move |s| s.u.clamp(-u_max, u_max), "stroke=\"#999\" stroke-width=\"1.2\" stroke-dasharray=\"4 3\""),
            series(&|s| s.u_applied, "stroke=\"#b5451b\" stroke-width=\"1.5\""),
        ],
        scale_from: 0.0,
        clip: "clip-actuated-u",
        note: Note::Legend(&[("— applied u(t)", "#b5451b"), ("– – command clipped to ±u_max", "#777")]),
    };
    if (runaway - RUNAWAY_AT).abs() > 5e-3 {
        return Err(format!(
            "the default loop through the actuator runs away at {runaway} s, its caption says {RUNAWAY_AT}"
        ));
    }
    Ok(vec![Figure {
        plot: Plot { label: "roll angle and roll acceleration through the actuator", panels: vec![angle, control] },
        caption: "The default case (α = 25 deg, φ(0) = 0.2 rad, p(0) = 0.05 rad/s, disturbance cos 10t) with the \
                  controller's and the actuator's defaults, 1 ms communication step, Gauss–Seidel, computed by the \
                  Rust core when this archive was built: the applied u slews at the rate limit behind the command, \
                  which winds up far beyond u_max, and the roll runs away at t = 1.85 s (shown to 1.8 s; \
                  docs/model.md §9.7: the paper's gains need a controller that knows the actuator's limits).",
    }])
}

/// The plant's runaway in the default case, as the caption states it (s).
const RUNAWAY_AT: f64 = 1.85;

/// The time the plot ends: before the runaway's last milliseconds, whose φ would set the scale.
const SHOWN_UNTIL: f64 = 1.8;

#[cfg(test)]
mod tests {
    use super::*;
    use crate::shipped::system::Connection;

    /// docs/model.md §9.5's wiring, derived from the terminals: the closed loop's with the
    /// actuator in the command's path.
    #[test]
    fn wiring_puts_the_actuator_between_controller_and_plant() {
        let c = |start, end| Connection { start, end };
        assert_eq!(
            SYSTEM.connections().unwrap(),
            [
                c(("plant", "phi"), ("controller", "phi")),
                c(("plant", "p"), ("controller", "p")),
                c(("controller", "u"), ("actuator", "u_cmd")),
                c(("actuator", "u"), ("plant", "u")),
            ]
        );
    }

    #[test]
    fn diagram_draws_each_connection_and_each_component() {
        let connections = SYSTEM.connections().unwrap();
        let solid: Vec<&str> = DIAGRAM.wires.iter().filter(|w| !w.optional).map(|w| w.label).collect();
        for c in &connections {
            assert!(solid.contains(&c.start.1), "no wire for {c:?}");
        }
        assert_eq!(solid.len(), connections.len());
        for c in SYSTEM.components {
            assert_eq!(DIAGRAM.blocks.iter().filter(|b| b.component == c.name).count(), 1, "{}", c.name);
        }
        // The boxes, left to right, do not overlap, in the order of the signal.
        let x = |name| DIAGRAM.blocks.iter().find(|b| b.component == name).unwrap().at;
        let (c, a, p) = (x("controller"), x("actuator"), x("plant"));
        assert!(c[0] + c[2] < a[0] && a[0] + a[2] < p[0] && p[0] + p[2] < DIAGRAM.width);
    }

    /// The page's run ends at the runaway its caption states, and the shown part is before it.
    #[test]
    fn figure_is_the_runaway_of_the_default_case() {
        let figures = figures().unwrap();
        let panels = &figures[0].plot.panels;
        let last = panels[0].series[1].points.last().unwrap().0;
        assert!((last - SHOWN_UNTIL).abs() < 1e-9 && SHOWN_UNTIL < RUNAWAY_AT);
        // The applied u stays within the position limit.
        let u_max = ActuatorParams::default().u_max;
        assert!(panels[1].series[1].points.iter().all(|(_, u)| u.abs() <= u_max));
    }

    #[test]
    fn parameter_sets_are_the_closed_loops() {
        assert_eq!((SYSTEM.parameter_sets)().unwrap(), (crate::closed_loop::SYSTEM.parameter_sets)().unwrap());
    }
}
