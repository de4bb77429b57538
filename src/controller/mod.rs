//! Sliding-mode controllers (SPEC §2): moving-fuzzy SMC and the two baselines.
//!
//! Sampled-data use, as inside the controller FMU: [`Controller::sample`] takes the inputs at a
//! communication point and returns u (direct feedthrough); [`Controller::advance`] then moves the
//! adaptive states across the step with those inputs held: one explicit Euler step of the
//! adaptive laws, projected onto the constraint sets (‖θ‖ ≤ M_f, |c| ≤ M_c, σmin ≤ σ ≤ σmax).
//! Projecting the Euler step onto the (convex) set is the discrete form of SPEC §2's projection
//! (removing the outward component at the boundary): it agrees to first order in h, keeps the
//! bounds exactly, and is continuous in its inputs, so rounding-level input differences stay
//! rounding-level.

mod params;

pub use params::{Algorithm, ControllerParams};

use serde::{Deserialize, Serialize};

use crate::fuzzy::{Fuzzy, INPUTS};
use crate::params::ParamError;
use crate::plant::RollCoefficients;

/// Reference trajectory value: φd (rad), φ̇d (rad/s), φ̈d (rad/s²).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Reference {
    pub phi: f64,
    pub p: f64,
    pub pdot: f64,
}

/// What the controller computes at a communication point.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct ControllerOutput {
    /// Control input applied to the plant (after the actuator limit).
    pub u: f64,
    pub s: f64,
    pub e1: f64,
    pub e2: f64,
    /// The controller's estimate of f(φ, p): θᵀξ, or the true model for `smc`.
    pub f_hat: f64,
    pub reference: Reference,
}

/// A controller instance: parameters, adaptive states and the last sample.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Controller {
    params: ControllerParams,
    model: RollCoefficients,
    fuzzy: Fuzzy,
    /// Adaptive PI gains and the integral ∫s dt.
    kp: f64,
    ki: f64,
    int_s: f64,
    /// Inputs and outputs of the last [`Controller::sample`].
    x: [f64; INPUTS],
    out: ControllerOutput,
    /// Sign of the PI adaptation (always +1; a test flips it to show the loop then diverges).
    pi_sign: f64,
    /// The last `advance` was refused (its result would not have been finite).
    diverged: bool,
    /// Scratch for ∂f̂/∂c and ∂f̂/∂σ, so `advance` does not allocate.
    dc: Vec<f64>,
    dsigma: Vec<f64>,
}

fn sat(v: f64) -> f64 {
    v.clamp(-1.0, 1.0)
}

impl Controller {
    pub fn new(params: ControllerParams) -> Result<Self, ParamError> {
        params.validate()?;
        let model = params.model.coefficients_named("model_")?;
        let n = INPUTS * params.sets;
        Ok(Self {
            model,
            fuzzy: Fuzzy::new(params.sets, params.c0.clone(), params.sigma0.clone()),
            kp: params.kp0,
            ki: params.ki0,
            int_s: 0.0,
            x: [0.0; INPUTS],
            out: ControllerOutput::default(),
            pi_sign: 1.0,
            diverged: false,
            dc: vec![0.0; n],
            dsigma: vec![0.0; n],
            params,
        })
    }

    pub fn fuzzy(&self) -> &Fuzzy {
        &self.fuzzy
    }

    pub fn kp(&self) -> f64 {
        self.kp
    }

    pub fn ki(&self) -> f64 {
        self.ki
    }

    /// The reference at `t`: the internal sine, or `external` when `external_reference` is set.
    pub fn reference(&self, t: f64, external: Reference) -> Reference {
        if self.params.external_reference {
            return external;
        }
        let (a, w) = (self.params.ref_amplitude, self.params.ref_omega);
        let arg = w * t + self.params.ref_phase;
        let (sin, cos) = arg.sin_cos();
        Reference { phi: a * sin, p: a * w * cos, pdot: -a * w * w * sin }
    }

    /// Samples φ, p (and the external reference) at `t` and computes u and the surface.
    pub fn sample(&mut self, t: f64, phi: f64, p: f64, external: Reference) -> ControllerOutput {
        let r = self.reference(t, external);
        let prm = &self.params;
        let (e1, e2) = (phi - r.phi, p - r.p);
        let s = prm.k1 * e2 + prm.k2 * e1;
        let nominal = -(prm.k2 / prm.k1) * e2 + r.pdot;
        let switching = || {
            let sw =
                if prm.phi_boundary > 0.0 { sat(s / prm.phi_boundary) } else { s.signum() * (s != 0.0) as u8 as f64 };
            (prm.k_gain * s + prm.eta * sw) / prm.k1
        };
        let (f_hat, u) = match prm.algorithm {
            Algorithm::Mfsmc => {
                let f_hat = self.fuzzy.evaluate([phi, p]);
                (f_hat, -f_hat + nominal - (self.kp * s + self.ki * self.int_s))
            }
            Algorithm::Afsmc => {
                let f_hat = self.fuzzy.evaluate([phi, p]);
                (f_hat, -f_hat + nominal - switching())
            }
            Algorithm::Smc => {
                let f = self.model.f(phi, p);
                (f, -f + nominal - switching())
            }
        };
        let u = if prm.u_max > 0.0 { u.clamp(-prm.u_max, prm.u_max) } else { u };
        self.x = [phi, p];
        self.out = ControllerOutput { u, s, e1, e2, f_hat, reference: r };
        self.out
    }

    /// Advances the adaptive states over `h` with the last sample held. An update that would not
    /// be finite (absurd gains or inputs) is not applied: the states stay as they were and
    /// [`Controller::diverged`] says so.
    pub fn advance(&mut self, h: f64) {
        let g = self.params.k1 * self.out.s;
        self.diverged = !self.try_advance(h, g);
    }

    /// Whether the last [`Controller::advance`] was refused because its result was not finite.
    pub fn diverged(&self) -> bool {
        self.diverged
    }

    fn try_advance(&mut self, h: f64, g: f64) -> bool {
        match self.params.algorithm {
            Algorithm::Smc => true,
            Algorithm::Afsmc => self.adapt_theta(h, g),
            Algorithm::Mfsmc => {
                self.fuzzy.gradients(self.x, &mut self.dc, &mut self.dsigma);
                let prm = &self.params;
                let (gc, gs) = (h * prm.gamma_c * g, h * prm.gamma_sigma * g);
                let s = self.out.s;
                let rate = self.pi_sign * prm.gamma_pi * prm.k1 * s;
                let pi = [self.kp + h * rate * s, self.ki + h * rate * self.int_s, self.int_s + h * s];
                let finite = self.dc.iter().all(|d| (gc * d).is_finite())
                    && self.dsigma.iter().all(|d| (gs * d).is_finite())
                    && pi.iter().all(|v| v.is_finite());
                if !finite || !self.adapt_theta(h, g) {
                    return false;
                }
                let prm = &self.params;
                for k in 0..self.dc.len() {
                    let c = &mut self.fuzzy.c[k];
                    *c = (*c + gc * self.dc[k]).clamp(-prm.m_c, prm.m_c);
                    let sigma = &mut self.fuzzy.sigma[k];
                    *sigma = (*sigma + gs * self.dsigma[k]).clamp(prm.sigma_min, prm.sigma_max);
                }
                [self.kp, self.ki, self.int_s] = pi;
                true
            }
        }
    }

    /// θ̇ = γf·k1·s·ξ, projected onto ‖θ‖ ≤ M_f; false (θ untouched) if the step is not finite.
    fn adapt_theta(&mut self, h: f64, g: f64) -> bool {
        let gain = h * self.params.gamma_f * g;
        if !gain.is_finite() {
            return false;
        }
        let m_f = self.params.m_f;
        let (theta, xi) = self.fuzzy.theta_and_xi();
        for (t, x) in theta.iter_mut().zip(xi) {
            *t += gain * x;
        }
        // ‖θ‖ scaled by its largest entry, so huge entries do not overflow the norm.
        let big = theta.iter().fold(0.0_f64, |m, t| m.max(t.abs()));
        let norm = if big > 0.0 { big * theta.iter().map(|t| (t / big).powi(2)).sum::<f64>().sqrt() } else { 0.0 };
        if norm > m_f {
            theta.iter_mut().for_each(|t| *t *= m_f / norm);
        }
        true
    }

    #[cfg(test)]
    pub(crate) fn flip_pi_law(&mut self) {
        self.pi_sign = -1.0;
    }
}
