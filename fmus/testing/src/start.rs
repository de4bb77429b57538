//! A start time near 0 with the disturbance phase of a late one, for tests of the plant's
//! independence from the origin of the time axis (`tests/numerics/plant.rs`, the plant FMU's tests).

use std::f64::consts::TAU;

/// The start in [0, 2π/ωd) whose disturbance phase is that of `t0`, on the 2^-48 s grid so that
/// the communication points of a 20 s run from it are exact too. The phase comes from libm's sin
/// and cos of the exact product ωd·t0 (a reduction independent of the plant's), and the grid
/// moves it by at most ωd·2^-49 rad.
pub fn equivalent_start(omega_d: f64, t0: f64) -> f64 {
    let x = omega_d * t0;
    assert_eq!(omega_d.mul_add(t0, -x), 0.0, "{omega_d}·{t0} must be an exact double");
    let grid = 2f64.powi(-48);
    (x.sin().atan2(x.cos()).rem_euclid(TAU) / omega_d / grid).round() * grid
}
