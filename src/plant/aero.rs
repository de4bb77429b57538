//! Aerodynamic coefficients a1…a5 by angle of attack, and the roll coefficients derived from them.

use serde::{Deserialize, Serialize};

use crate::params::{check_all, finite, Declarations, Declared, Host, ParamError};

/// Nayfeh–Elzebda–Mook delta-wing table (docs/model.md §1.2): α in degrees, then a1…a5.
pub const TABLE: [(f64, [f64; 5]); 3] = [
    (15.0, [-0.01026, -0.02117, -0.14181, 0.99735, -0.83478]),
    (21.5, [-0.04207, 0.01456, 0.04714, -0.18583, 0.24234]),
    (25.0, [-0.05686, 0.03254, 0.07334, -0.35970, 1.46810]),
];

/// Where the aerodynamic coefficients come from: the table at `alpha`, or `a` when `custom_coefficients`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Aero {
    /// Angle of attack (deg), in [15, 25]; the three table rows exactly, linear in between.
    pub alpha: f64,
    pub custom_coefficients: bool,
    /// a1…a5, used only when `custom_coefficients` is set.
    pub a: [f64; 5],
    /// C = ρU∞Sb / 2Ixx.
    pub c: f64,
    /// Damping D in μ1 = C·a2 − D.
    pub d: f64,
}

impl Default for Aero {
    fn default() -> Self {
        Self { alpha: 25.0, custom_coefficients: false, a: TABLE[2].1, c: 0.354, d: 0.001 }
    }
}

/// The coefficients of f(φ, p) = −ω²φ + μ1·p + b1·p³ + μ2·φ²·p + b2·φ·p².
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct RollCoefficients {
    pub omega2: f64,
    pub mu1: f64,
    pub b1: f64,
    pub mu2: f64,
    pub b2: f64,
}

impl RollCoefficients {
    /// The roll-moment function f(φ, p).
    #[inline]
    pub fn f(&self, phi: f64, p: f64) -> f64 {
        -self.omega2 * phi + self.mu1 * p + self.b1 * p * p * p + self.mu2 * phi * phi * p + self.b2 * phi * p * p
    }

    /// Averaging estimate of the limit-cycle amplitude, `A² = −4μ1/(μ2 + 3·b1·ω²)`; None if A² ≤ 0.
    pub fn averaged_amplitude(&self) -> Option<f64> {
        let a2 = -4.0 * self.mu1 / (self.mu2 + 3.0 * self.b1 * self.omega2);
        (a2 > 0.0 && a2.is_finite()).then(|| a2.sqrt())
    }
}

/// A Real parameter of an [`Aero`] by the name the FMUs give it (after their prefix: the
/// controller's `model_`), in the order of the declarations; the columns of [`Aero::f_partials`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum AeroParameter {
    Alpha,
    A1,
    A2,
    A3,
    A4,
    A5,
    C,
    D,
}

impl AeroParameter {
    /// In column order.
    pub const ALL: [Self; 8] = [Self::Alpha, Self::A1, Self::A2, Self::A3, Self::A4, Self::A5, Self::C, Self::D];

    /// The parameter's name without a prefix (`alpha`, `a1`…`a5`, `C`, `D`).
    pub fn name(self) -> &'static str {
        ["alpha", "a1", "a2", "a3", "a4", "a5", "C", "D"][self as usize]
    }

    /// The parameter called `name` once `prefix` is taken off it (`None`: no such parameter).
    pub fn named(prefix: &str, name: &str) -> Option<Self> {
        let bare = name.strip_prefix(prefix)?;
        Self::ALL.into_iter().find(|a| a.name() == bare)
    }
}

/// The slope of [`table_coefficients`] in alpha (per degree) on the table segment alpha lies on:
/// `[a0, a1)` with `a0 <= alpha < a1` (at a row, the segment above it), the last one at the top
/// row 25. Outside the table range, the nearest end segment's (the table is not used there).
pub fn table_slope(alpha: f64) -> [f64; 5] {
    let last = TABLE.len() - 2;
    let k = TABLE.windows(2).position(|w| alpha < w[1].0).unwrap_or(last);
    let ((a0, c0), (a1, c1)) = (TABLE[k], TABLE[k + 1]);
    std::array::from_fn(|i| (c1[i] - c0[i]) / (a1 - a0))
}

/// Table coefficients at `alpha` (deg): exact rows at 15, 21.5 and 25, piecewise-linear in between.
pub fn table_coefficients(alpha: f64) -> Result<[f64; 5], ParamError> {
    tabulated("", alpha)
}

/// [`table_coefficients`], with errors naming `{prefix}alpha` and the other prefixed parameters.
fn tabulated(prefix: &str, alpha: f64) -> Result<[f64; 5], ParamError> {
    let name = format!("{prefix}alpha");
    finite(&name, alpha)?;
    let (lo, hi) = (TABLE[0].0, TABLE[TABLE.len() - 1].0);
    if !(lo..=hi).contains(&alpha) {
        return Err(ParamError::new(
            name,
            format!(
                "{alpha} deg is outside the tabulated range [{lo}, {hi}] deg; set {prefix}custom_coefficients and \
                 {prefix}a1..{prefix}a5 instead"
            ),
        ));
    }
    if let Some((_, row)) = TABLE.iter().find(|(a, _)| *a == alpha) {
        return Ok(*row);
    }
    let w = TABLE.windows(2).find(|w| alpha < w[1].0).expect("alpha checked against the table range");
    let ((a0, c0), (a1, c1)) = (w[0], w[1]);
    let s = (alpha - a0) / (a1 - a0);
    Ok(std::array::from_fn(|i| c0[i] + s * (c1[i] - c0[i])))
}

/// The rules of an `Aero` on its own (the plant and the controller declare theirs with the same
/// macro, under their names).
impl<H: Host<Aero>> Declared<H> for Aero {
    const DECLARATIONS: Declarations<H> = &[&crate::aero_params!(Aero, "", "")];
}

impl Aero {
    pub fn validate(&self) -> Result<(), ParamError> {
        self.coefficients().map(|_| ())
    }

    /// The roll coefficients, or the parameter that makes them invalid.
    pub fn coefficients(&self) -> Result<RollCoefficients, ParamError> {
        self.coefficients_named("")
    }

    /// a1…a5 in effect: `a` with `custom_coefficients`, else the table's at `alpha`; errors name
    /// the parameters with `prefix`.
    pub fn effective_a(&self, prefix: &str) -> Result<[f64; 5], ParamError> {
        self.coefficients_named(prefix)?;
        Ok(if self.custom_coefficients { self.a } else { tabulated(prefix, self.alpha)? })
    }

    /// [`Self::coefficients`] with parameter names prefixed (the controller's `model_…`).
    pub fn coefficients_named(&self, prefix: &str) -> Result<RollCoefficients, ParamError> {
        check_all(<Self as Declared<Self>>::DECLARATIONS, self)
            .map_err(|e| ParamError::new(format!("{prefix}{}", e.name), e.message))?;
        let a = if self.custom_coefficients { self.a } else { tabulated(prefix, self.alpha)? };
        let c = self.c;
        Ok(RollCoefficients { omega2: -c * a[0], mu1: c * a[1] - self.d, b1: c * a[2], mu2: c * a[3], b2: c * a[4] })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn table_rows_are_exact_and_interpolation_is_linear() {
        for (alpha, row) in TABLE {
            assert_eq!(table_coefficients(alpha).unwrap(), row);
        }
        let mid = table_coefficients(18.25).unwrap();
        for i in 0..5 {
            assert!((mid[i] - 0.5 * (TABLE[0].1[i] + TABLE[1].1[i])).abs() < 1e-15);
        }
    }

    #[test]
    fn alpha_outside_table_is_rejected_unless_custom() {
        let mut aero = Aero { alpha: 30.0, ..Aero::default() };
        assert_eq!(aero.validate().unwrap_err().name, "alpha");
        aero.custom_coefficients = true;
        assert!(aero.validate().is_ok());
        aero.a[3] = f64::NAN;
        assert_eq!(aero.validate().unwrap_err().name, "a4");
    }

    #[test]
    fn averaging_estimates_match_spec() {
        for (alpha, expected) in [(25.0, 0.578), (21.5, 0.506), (15.0, 0.311)] {
            let k = Aero { alpha, ..Aero::default() }.coefficients().unwrap();
            let a = k.averaged_amplitude().unwrap();
            assert!((a - expected).abs() < 2e-3, "alpha {alpha}: {a}");
        }
    }
}
