//! FMI 3.0 terminals (`terminalsAndIcons/terminalsAndIcons.xml`, FMI 3.0 §2.4.9): how plant and
//! controller connect, so a master can wire them from the archives alone. Both sides declare
//! the same two terminals with the same member names (matching rule `plug`: every member must be
//! connected): the roll-axis measurement φ, p (plant outputs, controller inputs) and the control
//! command u (controller output, plant input).

use crate::{ControllerFmu, PlantFmu};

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
