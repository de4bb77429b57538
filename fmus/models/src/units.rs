//! Units declared by both FMUs.

use fmi2_export::Unit;

pub const UNITS: &[Unit] = &[
    Unit::new("rad", 1, 0),
    Unit::new("rad/s", 1, -1),
    Unit::new("rad/s2", 1, -2),
    Unit { name: "deg", rad: 1, s: 0, factor: std::f64::consts::PI / 180.0 },
    Unit::new("s", 0, 1),
    Unit::new("1/s", 0, -1),
    Unit::new("1/s2", 0, -2),
];
