//! Units declared by the FMUs: angles and rates are displayed in degrees.

use fmi_layer::Unit;

const DEG_PER_RAD: f64 = 180.0 / std::f64::consts::PI;

const RAD_S2: Unit = Unit::new("rad/s2").rad(1).s(-2);
const S: Unit = Unit::new("s").s(1);

/// The plant's and the controller's (one list: both model descriptions declare every one).
pub const UNITS: &[Unit] = &[
    Unit::new("rad").rad(1).display("deg", DEG_PER_RAD),
    Unit::new("rad/s").rad(1).s(-1).display("deg/s", DEG_PER_RAD),
    RAD_S2,
    Unit::new("deg").rad(1).factor(std::f64::consts::PI / 180.0),
    S,
    Unit::new("1/s").s(-1),
    Unit::new("1/s2").s(-2),
    // The aerodynamic coefficients a3, a4, a5 (docs/model.md §1.1).
    Unit::new("s3/rad2").s(3).rad(-2),
    Unit::new("s/rad2").s(1).rad(-2),
    Unit::new("s2/rad2").s(2).rad(-2),
];

/// The actuator's (docs/model.md §9): its own list, so a unit it adds leaves the plant's and the
/// controller's model descriptions (and GUIDs) as they are.
pub const ACTUATOR_UNITS: &[Unit] = &[RAD_S2, Unit::new("rad/s3").rad(1).s(-3), S];
