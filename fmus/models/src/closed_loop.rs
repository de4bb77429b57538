//! `WingRockClosedLoop` (docs/model.md §5.3): the plant under the controller, wired by their
//! FMI 3.0 terminals ([`crate::terminals`]): the measurement φ, p from the plant to the controller,
//! the command u back. The packer writes `WingRockClosedLoop.ssp` and the section "The closed
//! loop" of both pages from this declaration.

use wingrock::{
    cases::paper_cases,
    sim::{simulate, Grid},
    ControllerParams, PlantParams,
};

use crate::shipped::figure::{Block, Diagram, Figure, Note, Panel, Plot, Series, Wire};
use crate::shipped::system::{Component, Link, Page, ParameterSet, Part, System};
use crate::terminals::{COMMAND, MEASUREMENT};
use crate::{ControllerFmu, PlantFmu, DEFAULT_EXPERIMENT};

/// The closed loop: controller left, plant right in the diagrams.
pub const SYSTEM: System = System {
    name: "WingRockClosedLoop",
    description: "Wing-rock plant under the moving-fuzzy sliding-mode controller (docs/model.md §5.3)",
    components: &[
        Component { name: "plant", model: Part::of::<PlantFmu>(), geometry: [20.0, -20.0, 60.0, 20.0] },
        Component { name: "controller", model: Part::of::<ControllerFmu>(), geometry: [-60.0, -20.0, -20.0, 20.0] },
    ],
    links: &[
        Link { a: ("plant", MEASUREMENT.name), b: ("controller", MEASUREMENT.name) },
        Link { a: ("controller", COMMAND.name), b: ("plant", COMMAND.name) },
    ],
    // Not the inputs a user may drive (`d_ext`, `phi_ref`, `p_ref`, `pdot_ref`): FMPy 0.3.32's
    // `simulate_ssp` wires an unconnected component input to the source of the input before it
    // (`plant.d_ext` would get `controller.u`), and libcosim refuses the SSP-correct alternative,
    // system connectors with connections lacking a `startElement`.
    exposed: &[("controller", "e1")],
    experiment: DEFAULT_EXPERIMENT,
    parameter_sets,
    page: Page { title: "The closed loop", diagram: DIAGRAM, figures },
};

/// The SSVs: `default` (the defaults, bound by the system), then one per paper case; each sets
/// the plant's `alpha`, `phi0`, `p0` (the loop through the actuator has the same).
pub(crate) fn parameter_sets() -> Result<Vec<ParameterSet>, String> {
    let sets = std::iter::once(("default".to_string(), PlantParams::default()))
        .chain(paper_cases().into_iter().map(|c| (c.name, c.plant)));
    Ok(sets
        .map(|(name, plant)| ParameterSet {
            name,
            values: vec![
                ("plant", "alpha", plant.aero.alpha),
                ("plant", "phi0", plant.phi0),
                ("plant", "p0", plant.p0),
            ],
        })
        .collect())
}

/// The two boxes, the three connections and the optional inputs (dashed).
const DIAGRAM: Diagram = Diagram {
    width: 720.0,
    height: 260.0,
    label: "closed-loop wiring",
    blocks: &[
        Block { component: "controller", title: "MF-SMC, afsmc, smc", at: [90.0, 60.0, 220.0, 110.0] },
        Block { component: "plant", title: "roll dynamics φ, p", at: [430.0, 60.0, 220.0, 110.0] },
    ],
    wires: &[
        // u: controller → plant.
        Wire { path: "M310,95 L430,95", label: "u", label_at: (370.0, 88.0), optional: false },
        // phi and p: plant → controller, below the boxes.
        Wire {
            path: "M650,130 L690,130 L690,205 L40,205 L40,130 L90,130",
            label: "phi",
            label_at: (365.0, 199.0),
            optional: false,
        },
        Wire {
            path: "M650,150 L675,150 L675,235 L25,235 L25,150 L90,150",
            label: "p",
            label_at: (365.0, 229.0),
            optional: false,
        },
        Wire { path: "M540,15 L540,60", label: "d_ext (optional)", label_at: (548.0, 30.0), optional: true },
        Wire {
            path: "M200,15 L200,60",
            label: "phi_ref, p_ref, pdot_ref (if external_reference)",
            label_at: (208.0, 30.0),
            optional: true,
        },
    ],
    note: "dashed: optional inputs.",
};

/// Before this time u is off the lower panel's scale (the reaching transient); its peak is noted.
const U_FROM: f64 = 0.5;

/// The result plot: the paper's large case at α = 25 deg (docs/model.md §3) run by the Rust core
/// at build time, φ(t) against φd(t) and u(t).
fn figures() -> Result<Vec<Figure>, String> {
    let case = paper_cases().into_iter().find(|c| c.name == "alpha25_large").ok_or("no alpha25_large case")?;
    let samples = simulate(&case.plant, &ControllerParams::default(), Grid { step: 1e-3, stop: 20.0 })
        .map_err(|e| format!("the documentation page's run failed: {e}"))?;
    let deg = 180.0 / std::f64::consts::PI;
    let series = |y: &dyn Fn(&wingrock::sim::Sample) -> f64, style| Series {
        points: samples.iter().map(|s| (s.t, y(s))).collect(),
        style,
    };
    let angle = Panel {
        ylabel: "roll angle (deg)",
        series: vec![
            series(&|s| (s.phi - s.e1) * deg, "stroke=\"#999\" stroke-width=\"1.5\" stroke-dasharray=\"5 3\""),
            series(&|s| s.phi * deg, "stroke=\"#1f5fa8\" stroke-width=\"1.5\""),
        ],
        scale_from: 0.0,
        clip: "clip-phi",
        note: Note::Legend(&[("— φ(t)", "#1f5fa8"), ("– – reference φd(t) = sin t", "#777")]),
    };
    let control = Panel {
        ylabel: "control u (rad/s²)",
        series: vec![series(&|s| s.u, "stroke=\"#b5451b\" stroke-width=\"1.2\"")],
        scale_from: U_FROM,
        clip: "clip-u",
        note: Note::OffScalePeak { series: 0, name: "u(t)", unit: "rad/s²", colour: "#b5451b" },
    };
    Ok(vec![Figure {
        plot: Plot { label: "roll angle and control over time", panels: vec![angle, control] },
        caption: "The paper's large case at α = 25 deg (φ(0) = 1.8 rad, p(0) = 1 rad/s, disturbance cos 10t), \
                  controller\ndefaults (<code>mfsmc</code>), 1 ms communication step, computed by the Rust core when \
                  this archive was built.",
    }])
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::shipped::system::Connection;

    /// docs/model.md §5.3, derived from the terminals.
    #[test]
    fn wiring_is_the_closed_loop_of_the_model() {
        let c = |start, end| Connection { start, end };
        assert_eq!(
            SYSTEM.connections().unwrap(),
            [
                c(("plant", "phi"), ("controller", "phi")),
                c(("plant", "p"), ("controller", "p")),
                c(("controller", "u"), ("plant", "u")),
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
    }

    #[test]
    fn default_and_six_parameter_sets() {
        let sets = parameter_sets().unwrap();
        let names: Vec<_> = sets.iter().map(|s| s.name.as_str()).collect();
        assert_eq!(
            names,
            [
                "default",
                "alpha15_small",
                "alpha15_large",
                "alpha21p5_small",
                "alpha21p5_large",
                "alpha25_small",
                "alpha25_large"
            ]
        );
        assert_eq!(sets[6].values, [("plant", "alpha", 25.0), ("plant", "phi0", 1.8), ("plant", "p0", 1.0)]);
    }

    #[test]
    fn a_link_of_two_inputs_is_refused() {
        let mut wrong = SYSTEM;
        wrong.links = &[Link { a: ("controller", MEASUREMENT.name), b: ("controller", MEASUREMENT.name) }];
        let e = wrong.connections().unwrap_err();
        assert!(e.contains("not an output and an input"), "{e}");
        wrong.links = &[Link { a: ("plant", MEASUREMENT.name), b: ("controller", COMMAND.name) }];
        assert!(wrong.connections().unwrap_err().contains("one kind"));
    }
}
