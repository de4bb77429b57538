//! FMI 3.0 terminals (`terminalsAndIcons/terminalsAndIcons.xml`, FMI 3.0 §2.4.9): how plant,
//! controller and actuator connect, so a master can wire them from the archives alone. Every
//! terminal is matched by member name (matching rule `plug`: every member must be connected) and
//! joins terminals of its own kind only:
//!
//! - the roll-axis measurement (kind `RollMeasurement`, members φ, p): plant outputs, controller
//!   inputs, a terminal `roll_measurement` on both;
//! - the control command (kind `RollCommand`, member `u`): the controller's output `u` and the
//!   plant's input `u` (terminal `roll_command` on both), and on the actuator two terminals of
//!   the kind, `roll_command` for the command it takes (its input `u_cmd`) and
//!   `applied_roll_command` for the one it applies (its output `u`).
//!
//! A master pairs terminals of one kind, each terminal with one other of another FMU, each member
//! from the side where it is an output to the side where it is an input. Of plant and controller
//! that gives the closed loop; with the actuator among them the only pairing that connects every
//! terminal is controller → actuator → plant (the direct controller → plant pair would leave
//! both of the actuator's terminals unconnected, and its own two terminals are of one FMU).

use crate::{ActuatorFmu, ControllerFmu, PlantFmu};

/// One terminal: a named group of variables matched by member name.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Terminal {
    pub name: &'static str,
    /// FMI 3.0's predefined `plug`: connect only when every member has a partner.
    pub matching_rule: &'static str,
    /// Vendor terminal kind (FMI 3.0 recommends a leading `_vendor`).
    pub kind: &'static str,
    pub description: &'static str,
    /// (member name, variable name of the model description); every member is a `signal`.
    pub members: &'static [(&'static str, &'static str)],
}

/// The roll-axis measurement, φ and p.
pub const MEASUREMENT: Terminal = Terminal {
    name: "roll_measurement",
    matching_rule: "plug",
    kind: "_wingrock_fmu_RollMeasurement",
    description: "Roll-axis measurement: roll angle phi (rad) and roll rate p (rad/s)",
    members: &[("phi", "phi"), ("p", "p")],
};

/// The control command, the commanded roll acceleration u.
pub const COMMAND: Terminal = Terminal {
    name: "roll_command",
    matching_rule: "plug",
    kind: "_wingrock_fmu_RollCommand",
    description: "Control command: roll acceleration u (rad/s2)",
    members: &[("u", "u")],
};

/// The actuator's command in: the controller's `u` as its `u_cmd`.
pub const ACTUATOR_COMMAND: Terminal = Terminal {
    name: "roll_command",
    matching_rule: "plug",
    kind: COMMAND.kind,
    description: "Control command in: commanded roll acceleration u (rad/s2), the actuator's u_cmd",
    members: &[("u", "u_cmd")],
};

/// The actuator's command out: the applied roll acceleration, the plant's `u`.
pub const APPLIED_COMMAND: Terminal = Terminal {
    name: "applied_roll_command",
    matching_rule: "plug",
    kind: COMMAND.kind,
    description: "Control command out: applied roll acceleration u (rad/s2), the actuator's output u",
    members: &[("u", "u")],
};

/// The terminals of a model's FMI 3.0 archive.
pub trait Terminals {
    const TERMINALS: &'static [Terminal];
}

impl Terminals for PlantFmu {
    const TERMINALS: &'static [Terminal] = &[MEASUREMENT, COMMAND];
}

impl Terminals for ControllerFmu {
    const TERMINALS: &'static [Terminal] = &[MEASUREMENT, COMMAND];
}

impl Terminals for ActuatorFmu {
    const TERMINALS: &'static [Terminal] = &[ACTUATOR_COMMAND, APPLIED_COMMAND];
}
