//! Units declared by both FMUs.

use fmi2_export::Unit;

pub const UNITS: &[Unit] = &[
    Unit::new("rad").rad(1),
    Unit::new("rad/s").rad(1).s(-1),
    Unit::new("rad/s2").rad(1).s(-2),
    Unit::new("deg").rad(1).factor(std::f64::consts::PI / 180.0),
    Unit::new("s").s(1),
    Unit::new("1/s").s(-1),
    Unit::new("1/s2").s(-2),
];
