//! Units declared by both FMUs: angles and rates are displayed in degrees.

use fmi_layer::Unit;

const DEG_PER_RAD: f64 = 180.0 / std::f64::consts::PI;

pub const UNITS: &[Unit] = &[
    Unit::new("rad").rad(1).display("deg", DEG_PER_RAD),
    Unit::new("rad/s").rad(1).s(-1).display("deg/s", DEG_PER_RAD),
    Unit::new("rad/s2").rad(1).s(-2),
    Unit::new("deg").rad(1).factor(std::f64::consts::PI / 180.0),
    Unit::new("s").s(1),
    Unit::new("1/s").s(-1),
    Unit::new("1/s2").s(-2),
    // The aerodynamic coefficients a3, a4, a5 (docs/model.md §1.1).
    Unit::new("s3/rad2").s(3).rad(-2),
    Unit::new("s/rad2").s(1).rad(-2),
    Unit::new("s2/rad2").s(2).rad(-2),
];
