//! Exact partial derivatives of the sampled outputs (u, s, e1, e2, f̂) with respect to the
//! inputs (φ, p and the external reference), at the controller's current adaptive states.
//!
//! θ, c, σ, kp, ki and ∫s are states, not inputs: the PI term contributes kp·∂s. The kinks of
//! the law are differentiated from the side the value is on: sat(s/Φ) has slope 1/Φ strictly
//! inside the boundary layer and 0 outside (the sign, Φ = 0, has slope 0), and a u cut by the
//! actuator limit has slope 0.

use nalgebra::{RowSVector, SMatrix};

use super::{Algorithm, Controller, Cores, Reference};
use crate::fuzzy::Point;

/// The rows of an [`OutputJacobian`]: the outputs of [`Controller::sample`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum SampleOutput {
    U,
    S,
    E1,
    E2,
    FHat,
}

/// The columns of an [`OutputJacobian`]: the inputs of [`Controller::sample`] (the external
/// reference acts only with `external_reference`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum SampleInput {
    Phi,
    P,
    PhiRef,
    PRef,
    PdotRef,
}

impl SampleOutput {
    /// In row order.
    pub const ALL: [Self; OUTPUTS] = [Self::U, Self::S, Self::E1, Self::E2, Self::FHat];

    /// The FMU variable's name.
    pub fn name(self) -> &'static str {
        ["u", "s", "e1", "e2", "f_hat"][self as usize]
    }
}

impl SampleInput {
    /// In column order.
    pub const ALL: [Self; INPUTS] = [Self::Phi, Self::P, Self::PhiRef, Self::PRef, Self::PdotRef];

    /// The FMU variable's name.
    pub fn name(self) -> &'static str {
        ["phi", "p", "phi_ref", "p_ref", "pdot_ref"][self as usize]
    }
}

const OUTPUTS: usize = 5;
const INPUTS: usize = 5;

/// One row: the derivatives of one output in the order of [`SampleInput`].
type Row = RowSVector<f64, INPUTS>;

/// ∂(u, s, e1, e2, f̂)/∂(φ, p, φ_ref, p_ref, φ̈_ref): row [`SampleOutput`] `as usize`, column
/// [`SampleInput`] `as usize`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OutputJacobian(pub SMatrix<f64, OUTPUTS, INPUTS>);

impl OutputJacobian {
    /// ∂output/∂input.
    pub fn get(&self, output: SampleOutput, input: SampleInput) -> f64 {
        self.0[(output as usize, input as usize)]
    }

    /// Whether every entry is finite.
    pub fn is_finite(&self) -> bool {
        self.0.iter().all(|v| v.is_finite())
    }
}

/// The unit row of `input`, times `scale`.
fn unit(input: SampleInput, scale: f64) -> Row {
    let mut row = Row::zeros();
    row[input as usize] = scale;
    row
}

impl Controller {
    /// The derivatives of what [`Controller::sample`] would return for these arguments, at the
    /// current adaptive states; changes nothing and allocates nothing, so it also answers before
    /// any sample (on [`Controller::new`]).
    pub fn output_jacobian(&self, t: f64, phi: f64, p: f64, external: Reference) -> OutputJacobian {
        use SampleInput::{PRef, PdotRef, Phi, PhiRef, P};
        let prm = &self.params;
        let (f_hat, slope) = match prm.algorithm {
            Algorithm::Mfsmc | Algorithm::Afsmc => {
                each_core!(&self.core, core => core.fuzzy.value_and_slope(&Point::new(phi, p)))
            }
            Algorithm::Smc => (self.model.f(phi, p), Point::new(self.model.df_dphi(phi, p), self.model.df_dp(phi, p))),
        };
        let (out, unlimited) = self.law(self.reference(t, external), phi, p, f_hat);
        // The reference's own derivatives: −1 in e1, e2 and +1 in the nominal term when external.
        let r = if prm.external_reference { 1.0 } else { 0.0 };
        let e1 = unit(Phi, 1.0) - unit(PhiRef, r);
        let e2 = unit(P, 1.0) - unit(PRef, r);
        let s = e2 * prm.k1 + e1 * prm.k2;
        let nominal = e2 * -(prm.k2 / prm.k1) + unit(PdotRef, r);
        let f = unit(Phi, slope[0]) + unit(P, slope[1]);
        let reaching = match prm.algorithm {
            Algorithm::Mfsmc => s * self.kp,
            Algorithm::Afsmc | Algorithm::Smc => s * ((prm.k_gain + prm.eta * self.switching(out.s).1) / prm.k1),
        };
        let u = if self.limited(unlimited) { Row::zeros() } else { -f + nominal - reaching };
        OutputJacobian(SMatrix::from_rows(&[u, s, e1, e2, f]))
    }
}

#[cfg(test)]
mod tests;
