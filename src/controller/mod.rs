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

impl ControllerOutput {
    /// Whether every output is finite.
    pub fn is_finite(&self) -> bool {
        [self.u, self.s, self.e1, self.e2, self.f_hat].iter().all(|v| v.is_finite())
    }
}

/// Why the controller refused a point or a step: values that would not be finite (inputs or gains
/// far outside any physical range). The adaptive states are kept as they were.
#[derive(Clone, Debug, PartialEq)]
pub struct ControllerError {
    pub time: f64,
    pub reason: &'static str,
}

impl std::fmt::Display for ControllerError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "controller refused at t = {} s: {} (inputs or gains far outside any physical range)",
            self.time, self.reason
        )
    }
}

impl std::error::Error for ControllerError {}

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
    /// Sign of the PI adaptation: +1; a unit test flips it to show the loop then diverges.
    #[cfg(test)]
    pi_sign: f64,
    /// Scratch for ∂f̂/∂c and ∂f̂/∂σ, so `advance` does not allocate.
    dc: Vec<f64>,
    dsigma: Vec<f64>,
}

/// `(big, ratio)` with ‖v‖ = big·ratio, big = max |vᵢ|: huge entries do not overflow the ratio.
fn scaled_norm(v: impl Iterator<Item = f64> + Clone) -> (f64, f64) {
    let big = v.clone().fold(0.0_f64, |m, t| m.max(t.abs()));
    if big > 0.0 {
        (big, v.map(|t| (t / big).powi(2)).sum::<f64>().sqrt())
    } else {
        (0.0, 0.0)
    }
}

/// ‖θ‖; not finite if an entry is not, or if the norm overflows.
fn theta_norm(theta: &[f64]) -> f64 {
    if !theta.iter().all(|t| t.is_finite()) {
        return f64::NAN;
    }
    let (big, ratio) = scaled_norm(theta.iter().copied());
    big * ratio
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
            #[cfg(test)]
            pi_sign: 1.0,
            dc: vec![0.0; n],
            dsigma: vec![0.0; n],
            params,
        })
    }

    pub fn params(&self) -> &ControllerParams {
        &self.params
    }

    /// A controller rebuilt from the parameters and adaptive states of `self`, which come from a
    /// saved state and are checked as construction and the adaptive laws guarantee them: valid
    /// parameters, vector lengths matching the sets, finite states inside the projection sets.
    /// Derived data (the roll model, the basis, scratch) is recomputed, and the last sample is not
    /// carried over: call [`Controller::sample`] before [`Controller::advance`].
    pub fn rebuilt(&self) -> Result<Controller, String> {
        let p = &self.params;
        let f = &self.fuzzy;
        let n = INPUTS.checked_mul(p.sets);
        if p.sets.checked_mul(p.sets) != Some(f.theta.len()) || n != Some(f.c.len()) || n != Some(f.sigma.len()) {
            return Err(format!(
                "{} rule consequents, {} centres and {} widths do not fit {} sets per input",
                f.theta.len(),
                f.c.len(),
                f.sigma.len(),
                p.sets
            ));
        }
        let mut c = Controller::new(p.clone()).map_err(|e| e.to_string())?;
        let norm = theta_norm(&f.theta);
        if !(norm.is_finite() && norm <= p.m_f * (1.0 + 1e-12)) {
            return Err(format!("||theta|| = {norm} is not finite or above M_f = {}", p.m_f));
        }
        if let Some(k) = f.c.iter().position(|c| !(c.is_finite() && c.abs() <= p.m_c)) {
            return Err(format!("centre {k} = {} is not finite or outside |c| <= M_c = {}", f.c[k], p.m_c));
        }
        if let Some(k) = f.sigma.iter().position(|s| !(p.sigma_min..=p.sigma_max).contains(s)) {
            return Err(format!(
                "width {k} = {} is outside [sigma_min, sigma_max] = [{}, {}]",
                f.sigma[k], p.sigma_min, p.sigma_max
            ));
        }
        for (name, v) in [("kp", self.kp), ("ki", self.ki), ("the integral of s", self.int_s)] {
            if !v.is_finite() {
                return Err(format!("{name} = {v} is not finite"));
            }
        }
        c.fuzzy.theta.clone_from(&f.theta);
        c.fuzzy.c.clone_from(&f.c);
        c.fuzzy.sigma.clone_from(&f.sigma);
        [c.kp, c.ki, c.int_s] = [self.kp, self.ki, self.int_s];
        Ok(c)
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

    /// [`Controller::sample`], refusing outputs that are not finite.
    pub fn checked_sample(
        &mut self,
        t: f64,
        phi: f64,
        p: f64,
        external: Reference,
    ) -> Result<ControllerOutput, ControllerError> {
        let out = self.sample(t, phi, p, external);
        if out.is_finite() {
            Ok(out)
        } else {
            Err(ControllerError { time: t, reason: "control output not finite" })
        }
    }

    /// Advances the adaptive states from `t` over `h` with the last sample held. An update that
    /// would not be finite is not applied: the states stay as they were.
    pub fn advance(&mut self, t: f64, h: f64) -> Result<(), ControllerError> {
        let g = self.params.k1 * self.out.s;
        if self.try_advance(h, g) {
            Ok(())
        } else {
            Err(ControllerError { time: t, reason: "the adaptive states would not stay finite" })
        }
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
                let rate = self.pi_law_sign() * prm.gamma_pi * prm.k1 * s;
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

    /// θ̇ = γf·k1·s·ξ, projected onto ‖θ‖ ≤ M_f; false (θ untouched) unless every updated entry
    /// is finite. The update is formed twice on the fly (checked, then applied) instead of in a
    /// copy, so the step does not allocate.
    fn adapt_theta(&mut self, h: f64, g: f64) -> bool {
        let gain = h * self.params.gamma_f * g;
        if !gain.is_finite() {
            return false;
        }
        let m_f = self.params.m_f;
        let (theta, xi) = self.fuzzy.theta_and_xi();
        let next = |k: usize| theta[k] + gain * xi[k];
        if !(0..theta.len()).all(|k| next(k).is_finite()) {
            return false;
        }
        let (big, ratio) = scaled_norm((0..theta.len()).map(next));
        let norm = big * ratio;
        // The projection factor, also when the norm itself overflows though every entry is finite.
        let scale = if norm.is_finite() {
            if norm > m_f {
                m_f / norm
            } else {
                1.0
            }
        } else {
            (m_f / ratio) / big
        };
        for (t, x) in theta.iter_mut().zip(xi) {
            *t += gain * x;
            if scale != 1.0 {
                *t *= scale;
            }
        }
        true
    }

    fn pi_law_sign(&self) -> f64 {
        #[cfg(test)]
        return self.pi_sign;
        #[cfg(not(test))]
        1.0
    }

    #[cfg(test)]
    pub(crate) fn flip_pi_law(&mut self) {
        self.pi_sign = -1.0;
    }
}
