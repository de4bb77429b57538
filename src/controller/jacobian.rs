//! Exact partial derivatives of the sampled outputs (u, s, e1, e2, f̂) with respect to the
//! inputs (φ, p and the external reference), at the controller's current adaptive states.
//!
//! θ, c, σ, kp, ki and ∫s are states, not inputs: the PI term contributes kp·∂s. The kinks of
//! the law are differentiated from the side the value is on: sat(s/Φ) has slope 1/Φ strictly
//! inside the boundary layer and 0 outside (the sign, Φ = 0, has slope 0), and a u cut by the
//! actuator limit has slope 0.
//!
//! Beyond the inputs, [`Controller::known_partials`] gives the derivatives with respect to time
//! and the parameters the outputs depend on directly at a sample ([`ControllerKnown`]): the
//! surface and reaching gains, the boundary layer, the actuator limit, the internal reference and
//! the `smc` model; and kp, the adaptive state a start value kp0 sets before the first step.

use nalgebra::{RowSVector, SMatrix, SVector};

use super::{Algorithm, Controller, Cores, Reference};
use crate::fuzzy::Point;
use crate::plant::AeroParameter;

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

/// A known of the sampled outputs other than the inputs: time, a parameter (by its field), or
/// the adaptive gain kp (which kp0 sets before the first step).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum ControllerKnown {
    /// t, through the internal reference φd = A·sin(Ω·t + ψ).
    Time,
    K1,
    K2,
    /// K of the linear reaching term (`smc`, `afsmc`).
    KGain,
    Eta,
    /// Φ of sat(s/Φ).
    PhiBoundary,
    UMax,
    RefAmplitude,
    RefOmega,
    RefPhase,
    /// The adaptive proportional gain kp (`mfsmc`).
    Kp,
    /// A parameter of the `smc` model f_m.
    Model(AeroParameter),
}

impl ControllerKnown {
    /// The parameters (and time), without the model's and kp.
    pub const SCALARS: [Self; 10] = [
        Self::Time,
        Self::K1,
        Self::K2,
        Self::KGain,
        Self::Eta,
        Self::PhiBoundary,
        Self::UMax,
        Self::RefAmplitude,
        Self::RefOmega,
        Self::RefPhase,
    ];

    /// The known an FMU variable of this name is (`None`: no direct known of the outputs): the
    /// parameters by their FMU names (`K`, `Phi`, `model_alpha`, …), `time`, and `kp0` for kp.
    pub fn named(name: &str) -> Option<Self> {
        Some(match name {
            "time" => Self::Time,
            "k1" => Self::K1,
            "k2" => Self::K2,
            "K" => Self::KGain,
            "eta" => Self::Eta,
            "Phi" => Self::PhiBoundary,
            "u_max" => Self::UMax,
            "ref_amplitude" => Self::RefAmplitude,
            "ref_omega" => Self::RefOmega,
            "ref_phase" => Self::RefPhase,
            "kp0" => Self::Kp,
            _ => return AeroParameter::named("model_", name).map(Self::Model),
        })
    }
}

/// ∂(u, s, e1, e2, f̂)/∂ one known: entry [`SampleOutput`] `as usize`.
pub type KnownColumn = SVector<f64, OUTPUTS>;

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

    /// The derivatives of what [`Controller::sample`] would return for these arguments with
    /// respect to `known`, at the current adaptive states, the inputs held; as
    /// [`Controller::output_jacobian`] changes nothing and allocates nothing. Time and the
    /// reference parameters act through the internal reference only (not with
    /// `external_reference`); the model's parameters through f̂ of `smc` only; kp in `mfsmc` only,
    /// K, η and Φ in `smc` and `afsmc` only. The kinks as in [`Controller::output_jacobian`]: a u
    /// cut by the limit has slope 0 in everything but u_max, where it has sign(u) (and a u_max of
    /// 0, no limit, slope 0); sat(s/Φ) has the slope −s/Φ² in Φ strictly inside the layer. `Err`:
    /// the model's parameters are invalid (asked for [`ControllerKnown::Model`] with `smc`).
    pub fn known_partials(
        &self,
        t: f64,
        phi: f64,
        p: f64,
        external: Reference,
        known: ControllerKnown,
    ) -> Result<KnownColumn, crate::params::ParamError> {
        use ControllerKnown as K;
        let prm = &self.params;
        let f_hat = match prm.algorithm {
            Algorithm::Mfsmc | Algorithm::Afsmc => {
                each_core!(&self.core, core => core.fuzzy.value_and_slope(&Point::new(phi, p))).0
            }
            Algorithm::Smc => self.model.f(phi, p),
        };
        let (out, unlimited) = self.law(self.reference(t, external), phi, p, f_hat);
        let dr = if prm.external_reference { Reference::default() } else { self.reference_partial(t, known) };
        let (de1, de2) = (-dr.phi, -dr.p);
        let mut ds = prm.k1 * de2 + prm.k2 * de1;
        let mut d_nominal = -(prm.k2 / prm.k1) * de2 + dr.pdot;
        let switching = matches!(prm.algorithm, Algorithm::Afsmc | Algorithm::Smc);
        let (sw, sw_slope) = self.switching(out.s);
        // The reaching term's derivative other than through s.
        let mut d_reaching = 0.0;
        let mut d_f = 0.0;
        match known {
            K::K1 => {
                ds += out.e2;
                d_nominal += prm.k2 / (prm.k1 * prm.k1) * out.e2;
                if switching {
                    d_reaching = -(prm.k_gain * out.s + prm.eta * sw) / (prm.k1 * prm.k1);
                }
            }
            K::K2 => {
                ds += out.e1;
                d_nominal -= out.e2 / prm.k1;
            }
            K::KGain if switching => d_reaching = out.s / prm.k1,
            K::Eta if switching => d_reaching = sw / prm.k1,
            K::PhiBoundary if switching => {
                let layer = prm.phi_boundary;
                if layer > 0.0 && (out.s / layer).abs() < 1.0 {
                    d_reaching = prm.eta * (-out.s / (layer * layer)) / prm.k1;
                }
            }
            K::Kp if prm.algorithm == Algorithm::Mfsmc => d_reaching = out.s,
            K::Model(a) if prm.algorithm == Algorithm::Smc => {
                d_f = prm.model.f_partials("model_", phi, p)?[a as usize];
            }
            _ => {}
        }
        let d_reaching = d_reaching
            + match prm.algorithm {
                Algorithm::Mfsmc => self.kp * ds,
                Algorithm::Afsmc | Algorithm::Smc => (prm.k_gain + prm.eta * sw_slope) * ds / prm.k1,
            };
        let du = if !self.limited(unlimited) {
            -d_f + d_nominal - d_reaching
        } else if known == K::UMax {
            unlimited.signum()
        } else {
            0.0
        };
        Ok(KnownColumn::from([du, ds, de1, de2, d_f]))
    }

    /// ∂(φd, φ̇d, φ̈d)/∂`known` of the internal reference A·sin(Ω·t + ψ) at `t` (zero for a known
    /// it does not depend on).
    fn reference_partial(&self, t: f64, known: ControllerKnown) -> Reference {
        let (a, w) = (self.params.ref_amplitude, self.params.ref_omega);
        let (sin, cos) = (w * t + self.params.ref_phase).sin_cos();
        let (phi, p, pdot) = match known {
            ControllerKnown::Time => (a * w * cos, -a * w * w * sin, -a * w * w * w * cos),
            ControllerKnown::RefAmplitude => (sin, w * cos, -w * w * sin),
            ControllerKnown::RefOmega => {
                (a * t * cos, a * cos - a * w * t * sin, -2.0 * a * w * sin - a * w * w * t * cos)
            }
            ControllerKnown::RefPhase => (a * cos, -a * w * sin, -a * w * w * cos),
            _ => (0.0, 0.0, 0.0),
        };
        Reference { phi, p, pdot }
    }
}

#[cfg(test)]
mod tests;
