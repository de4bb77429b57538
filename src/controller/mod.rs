//! Sliding-mode controllers (docs/model.md §2): moving-fuzzy SMC and the two baselines.
//!
//! Sampled-data use, as inside the controller FMU: [`Controller::sample`] takes the inputs at a
//! communication point and returns u (direct feedthrough); [`Controller::advance`] then moves the
//! adaptive states across the step with those inputs held: one explicit Euler step of the
//! adaptive laws, projected onto the constraint sets (‖θ‖ ≤ M_f, |c| ≤ M_c, σmin ≤ σ ≤ σmax).
//! Projecting the Euler step onto the (convex) set is the discrete form of docs/model.md §2.4's projection
//! (removing the outward component at the boundary): it agrees to first order in h, keeps the
//! bounds exactly, and is continuous in its inputs, so rounding-level input differences stay
//! rounding-level.

mod params;

pub use jacobian::{ControllerKnown, KnownColumn, OutputJacobian, SampleInput, SampleOutput};
pub use params::{Algorithm, ControllerParams};

use serde::{Deserialize, Serialize};

use crate::fuzzy::{from_storage, Fuzzy, FuzzyWire, Point, SetGrid, INPUTS, SETS};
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

/// The fuzzy approximator for `M` sets per input, with the gradients of its last `mfsmc` step.
#[derive(Clone, Debug, PartialEq)]
struct Core<const M: usize> {
    fuzzy: Fuzzy<M>,
    /// ∂f̂/∂c and ∂f̂/∂σ of the last step (saved with the state).
    dc: SetGrid<M>,
    dsigma: SetGrid<M>,
}

/// A [`Core`] for each m of [`SETS`], chosen once at construction from `sets`: every call on the
/// step path is one `match` into code built for its m, working on fixed-size values on the stack.
#[derive(Clone, Debug, PartialEq)]
#[expect(clippy::large_enum_variant, reason = "inline, so a controller and its steps allocate nothing")]
enum Cores {
    M2(Core<2>),
    M3(Core<3>),
    M4(Core<4>),
    M5(Core<5>),
    M6(Core<6>),
    M7(Core<7>),
}

/// `$body` with `$core` bound to the [`Core`] inside `$cores`, whatever its m.
macro_rules! each_core {
    ($cores:expr, $core:ident => $body:expr) => {
        match $cores {
            Cores::M2($core) => $body,
            Cores::M3($core) => $body,
            Cores::M4($core) => $body,
            Cores::M5($core) => $body,
            Cores::M6($core) => $body,
            Cores::M7($core) => $body,
        }
    };
}

/// `Some` [`Cores`] holding `$body`, built with the const `$m` set to the run-time `$sets`;
/// None for a number of sets outside [`SETS`].
macro_rules! build_core {
    (@arms $sets:expr, $m:ident, $body:expr, $($n:literal => $variant:ident),+) => {
        match $sets {
            $($n => Some(Cores::$variant({
                const $m: usize = $n;
                $body
            })),)+
            _ => None,
        }
    };
    ($sets:expr, $m:ident => $body:expr) => {
        build_core!(@arms $sets, $m, $body, 2 => M2, 3 => M3, 4 => M4, 5 => M5, 6 => M6, 7 => M7)
    };
}

// After the macros, which it uses.
mod jacobian;

impl<const M: usize> Core<M> {
    fn new(fuzzy: Fuzzy<M>) -> Self {
        Self { fuzzy, dc: SetGrid::zeros(), dsigma: SetGrid::zeros() }
    }

    fn from_wire(fuzzy: FuzzyWire, dc: &[f64], dsigma: &[f64]) -> Result<Self, String> {
        let gradient = |g: &[f64]| {
            from_storage(g).ok_or_else(|| format!("{} gradient values do not fit {M} sets per input", g.len()))
        };
        Ok(Self { fuzzy: fuzzy.try_into()?, dc: gradient(dc)?, dsigma: gradient(dsigma)? })
    }

    /// θ̇ = γf·k1·s·ξ over the step (`gain` = h·γf·k1·s), projected onto ‖θ‖ ≤ M_f; false (θ
    /// untouched) unless every updated entry is finite.
    fn adapt_theta(&mut self, gain: f64, m_f: f64) -> bool {
        if !gain.is_finite() {
            return false;
        }
        let next = self.fuzzy.theta + self.fuzzy.xi() * gain;
        if !next.iter().all(|t| t.is_finite()) {
            return false;
        }
        if surely_within(next.as_slice(), m_f) {
            // What the projection below leaves as it is (scale 1), without its divisions and
            // square root, which lie on the loop's critical path.
            self.fuzzy.theta = next;
            return true;
        }
        let (big, ratio) = scaled_norm(next.as_slice());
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
        self.fuzzy.theta = if scale != 1.0 { next * scale } else { next };
        true
    }

    /// The `mfsmc` step of θ, c and σ from the sample at `x` (`g` = k1·s), projected onto their
    /// sets; false (nothing changed but the kept gradients) unless it and `others_finite` are finite.
    fn adapt_moving(&mut self, x: &Point, h: f64, g: f64, prm: &ControllerParams, others_finite: bool) -> bool {
        (self.dc, self.dsigma) = self.fuzzy.gradients(x);
        let (step_c, step_sigma) = (self.dc * (h * prm.gamma_c * g), self.dsigma * (h * prm.gamma_sigma * g));
        let finite = step_c.iter().chain(step_sigma.iter()).all(|d| d.is_finite());
        if !(finite && others_finite && self.adapt_theta(h * prm.gamma_f * g, prm.m_f)) {
            return false;
        }
        self.fuzzy.c = (self.fuzzy.c + step_c).map(|c| c.clamp(-prm.m_c, prm.m_c));
        self.fuzzy.sigma = (self.fuzzy.sigma + step_sigma).map(|s| s.clamp(prm.sigma_min, prm.sigma_max));
        true
    }
}

/// θ, c and σ of a controller in the FMU's order (`theta[k]`, k = j1·m + j2; `c[i·m + j]`), whatever m.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Adapted<'a> {
    pub theta: &'a [f64],
    pub c: &'a [f64],
    pub sigma: &'a [f64],
}

/// A controller instance: parameters, adaptive states and the last sample.
///
/// Serialized as [`ControllerWire`]: `m` and vectors, the layout saved FMU states have.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(into = "ControllerWire", try_from = "ControllerWire")]
pub struct Controller {
    params: ControllerParams,
    model: RollCoefficients,
    core: Cores,
    /// Adaptive PI gains and the integral ∫s dt.
    kp: f64,
    ki: f64,
    int_s: f64,
    /// Inputs and outputs of the last [`Controller::sample`].
    x: Point,
    out: ControllerOutput,
}

/// The serialized form of [`Controller`]: field for field the layout of the vector-based
/// controller that preceded the fixed-size types, so saved states keep their bytes.
#[derive(Serialize, Deserialize)]
struct ControllerWire {
    params: ControllerParams,
    model: RollCoefficients,
    fuzzy: FuzzyWire,
    kp: f64,
    ki: f64,
    int_s: f64,
    x: [f64; INPUTS],
    out: ControllerOutput,
    dc: Vec<f64>,
    dsigma: Vec<f64>,
}

impl From<Controller> for ControllerWire {
    fn from(c: Controller) -> Self {
        let (fuzzy, dc, dsigma) = each_core!(c.core, core => (core.fuzzy.into(), core.dc.as_slice().to_vec(), core.dsigma.as_slice().to_vec()));
        let Controller { params, model, kp, ki, int_s, x, out, .. } = c;
        ControllerWire { params, model, fuzzy, kp, ki, int_s, x: x.into(), out, dc, dsigma }
    }
}

impl TryFrom<ControllerWire> for Controller {
    type Error = String;

    fn try_from(w: ControllerWire) -> Result<Self, String> {
        let sets = w.fuzzy.m;
        let core = build_core!(sets, M => Core::<M>::from_wire(w.fuzzy, &w.dc, &w.dsigma)?)
            .ok_or_else(|| unsupported(sets))?;
        let ControllerWire { params, model, kp, ki, int_s, x, out, .. } = w;
        Ok(Controller { params, model, core, kp, ki, int_s, x: x.into(), out })
    }
}

fn unsupported(sets: usize) -> String {
    format!("{sets} sets per input; supported are {} to {}", SETS.start(), SETS.end())
}

/// `(big, ratio)` with ‖v‖ = big·ratio, big = max |vᵢ|: huge entries do not overflow the ratio.
fn scaled_norm(v: &[f64]) -> (f64, f64) {
    let big = v.iter().fold(0.0_f64, |m, t| m.max(t.abs()));
    if big > 0.0 {
        (big, v.iter().map(|t| (t / big).powi(2)).sum::<f64>().sqrt())
    } else {
        (0.0, 0.0)
    }
}

/// Whether Σ vᵢ² alone proves that [`scaled_norm`]'s big·ratio is at most `m_f`, for up to
/// [`MAX_RULES`] entries: both are within γ₅₂ ≈ 6e-15 (relative) of the exact norm (rounding
/// errors of the squares, the divisions, the sum and the square root), so Σ vᵢ² ≤ m_f²·(1 − 1e-12)
/// leaves a margin of 5e-13 on the norm, far above them. m_f² below 1e-290 is never proved
/// (squares that underflow would count against the margin), nor any against an m_f² that overflows.
fn surely_within(v: &[f64], m_f: f64) -> bool {
    debug_assert!(v.len() <= MAX_RULES);
    let bound = m_f * m_f * (1.0 - 1e-12);
    let sum = v.iter().fold(0.0, |s, t| s + t * t);
    bound.is_finite() && bound >= 1e-290 && sum <= bound
}

/// The most rules of any core (m = 7).
const MAX_RULES: usize = 49;
const _: () = assert!(*SETS.end() * *SETS.end() <= MAX_RULES);

/// ‖θ‖; not finite if an entry is not, or if the norm overflows.
fn theta_norm(theta: &[f64]) -> f64 {
    if !theta.iter().all(|t| t.is_finite()) {
        return f64::NAN;
    }
    let (big, ratio) = scaled_norm(theta);
    big * ratio
}

fn sat(v: f64) -> f64 {
    v.clamp(-1.0, 1.0)
}

/// What the closed loop drives: sampled at each communication point, then advanced over the step
/// with that sample held (the controller FMU's semantics).
pub trait SampledController {
    /// The outputs at `t` for the plant's φ, p and the external reference; refused if not finite.
    fn checked_sample(
        &mut self,
        t: f64,
        phi: f64,
        p: f64,
        external: Reference,
    ) -> Result<ControllerOutput, ControllerError>;

    /// Moves the adaptive states from `t` over `h` with the last sample held.
    fn advance(&mut self, t: f64, h: f64) -> Result<(), ControllerError>;
}

impl SampledController for Controller {
    fn checked_sample(
        &mut self,
        t: f64,
        phi: f64,
        p: f64,
        external: Reference,
    ) -> Result<ControllerOutput, ControllerError> {
        Controller::checked_sample(self, t, phi, p, external)
    }

    fn advance(&mut self, t: f64, h: f64) -> Result<(), ControllerError> {
        Controller::advance(self, t, h)
    }
}

impl Controller {
    pub fn new(params: ControllerParams) -> Result<Self, ParamError> {
        params.validate()?;
        let model = params.model.coefficients_named("model_")?;
        let core = build_core!(params.sets, M => Core::new(
            Fuzzy::<M>::from_slices(&params.c0, &params.sigma0).expect("validate() checks the lengths"),
        ))
        .expect("validate() checks the number of sets");
        Ok(Self {
            model,
            core,
            kp: params.kp0,
            ki: params.ki0,
            int_s: 0.0,
            x: Point::zeros(),
            out: ControllerOutput::default(),
            params,
        })
    }

    pub fn params(&self) -> &ControllerParams {
        &self.params
    }

    /// Retunes the controller during a run: `next` must be valid and differ from the parameters
    /// in effect only in tunable ones ([`crate::params::Param::tunable`]); they act from the next
    /// sample and step on, the adaptive states carry over. Allocation-free. `Err` changes nothing.
    pub fn retune(&mut self, next: &ControllerParams) -> Result<(), ParamError> {
        next.validate()?;
        let declarations = ControllerParams::declarations();
        crate::params::only_tunables_changed(declarations, &self.params, next)?;
        crate::params::copy_tunables(declarations, next, &mut self.params);
        Ok(())
    }

    /// A controller rebuilt from the parameters and adaptive states of `self`, which come from a
    /// saved state and are checked as construction and the adaptive laws guarantee them: valid
    /// parameters, vector lengths matching the sets, finite states inside the projection sets.
    /// Derived data (the roll model, the basis, scratch) is recomputed, and the last sample is not
    /// carried over: call [`Controller::sample`] before [`Controller::advance`].
    pub fn rebuilt(&self) -> Result<Controller, String> {
        let p = &self.params;
        let f = self.fuzzy();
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
        let norm = theta_norm(f.theta);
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
        // Same m (checked above), so the lengths agree.
        each_core!(&mut c.core, core => {
            core.fuzzy.theta.copy_from_slice(f.theta);
            core.fuzzy.c.copy_from_slice(f.c);
            core.fuzzy.sigma.copy_from_slice(f.sigma);
        });
        [c.kp, c.ki, c.int_s] = [self.kp, self.ki, self.int_s];
        Ok(c)
    }

    /// The adapted θ, c and σ.
    pub fn fuzzy(&self) -> Adapted<'_> {
        each_core!(&self.core, core => Adapted {
            theta: core.fuzzy.theta.as_slice(),
            c: core.fuzzy.c.as_slice(),
            sigma: core.fuzzy.sigma.as_slice(),
        })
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
        let f_hat = match self.params.algorithm {
            Algorithm::Mfsmc | Algorithm::Afsmc => {
                each_core!(&mut self.core, core => core.fuzzy.evaluate(&Point::new(phi, p)))
            }
            Algorithm::Smc => self.model.f(phi, p),
        };
        let (out, _) = self.law(r, phi, p, f_hat);
        self.x = Point::new(phi, p);
        self.out = out;
        out
    }

    /// The outputs of the control law (docs/model.md §2) at (φ, p) with the reference `r` and the
    /// estimate `f_hat`, and u before the actuator limit.
    fn law(&self, r: Reference, phi: f64, p: f64, f_hat: f64) -> (ControllerOutput, f64) {
        let prm = &self.params;
        let (e1, e2) = (phi - r.phi, p - r.p);
        let s = prm.k1 * e2 + prm.k2 * e1;
        let nominal = -(prm.k2 / prm.k1) * e2 + r.pdot;
        let reaching = match prm.algorithm {
            Algorithm::Mfsmc => self.kp * s + self.ki * self.int_s,
            Algorithm::Afsmc | Algorithm::Smc => (prm.k_gain * s + prm.eta * self.switching(s).0) / prm.k1,
        };
        let unlimited = -f_hat + nominal - reaching;
        let u = if self.limited(unlimited) { unlimited.clamp(-prm.u_max, prm.u_max) } else { unlimited };
        (ControllerOutput { u, s, e1, e2, f_hat, reference: r }, unlimited)
    }

    /// sat(s/Φ) (the sign of s for Φ = 0) and its derivative in s: 1/Φ strictly inside the
    /// boundary layer, 0 outside it and for the sign.
    fn switching(&self, s: f64) -> (f64, f64) {
        let phi = self.params.phi_boundary;
        if phi > 0.0 {
            let v = s / phi;
            (sat(v), if v.abs() < 1.0 { 1.0 / phi } else { 0.0 })
        } else {
            (s.signum() * (s != 0.0) as u8 as f64, 0.0)
        }
    }

    /// Whether the actuator limit cuts u (`unlimited` strictly beyond u_max; never for u_max = 0).
    fn limited(&self, unlimited: f64) -> bool {
        self.params.u_max > 0.0 && unlimited.abs() > self.params.u_max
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
        let prm = &self.params;
        match prm.algorithm {
            Algorithm::Smc => true,
            Algorithm::Afsmc => each_core!(&mut self.core, core => core.adapt_theta(h * prm.gamma_f * g, prm.m_f)),
            Algorithm::Mfsmc => {
                // k̇p = γPI·k1·s², k̇i = γPI·k1·s·∫s dt.
                let s = self.out.s;
                let rate = prm.gamma_pi * prm.k1 * s;
                let pi = [self.kp + h * rate * s, self.ki + h * rate * self.int_s, self.int_s + h * s];
                let pi_finite = pi.iter().all(|v| v.is_finite());
                let x = self.x;
                if !each_core!(&mut self.core, core => core.adapt_moving(&x, h, g, prm, pi_finite)) {
                    return false;
                }
                [self.kp, self.ki, self.int_s] = pi;
                true
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fuzzy::tests::rng;

    #[test]
    fn the_sum_of_squares_never_claims_what_the_scaled_norm_denies() {
        let mut seed = 0x51ed_270b_a3f4_9c1d;
        let (mut claimed, mut near_claimed) = (0, 0);
        for n in [4, 9, 16, 25, 36, 49] {
            for m_f in [1e-140, 1e-3, 1.0, 10.0, 1e100, 1e150] {
                for k in 0..4000 {
                    // Entries over many magnitudes, scaled to a norm just around m_f (most of them
                    // within a few times the margin), or well inside.
                    let mut v: Vec<f64> =
                        (0..n).map(|_| (rng(&mut seed) - 0.5) * 10f64.powf(-12.0 * rng(&mut seed))).collect();
                    let exact = v.iter().map(|t| t * t).sum::<f64>().sqrt();
                    let offset = match k % 4 {
                        0 => -1e-3 * rng(&mut seed),
                        _ => (rng(&mut seed) - 0.5) * 4e-12,
                    };
                    v.iter_mut().for_each(|t| *t *= m_f * (1.0 + offset) / exact);
                    let (big, ratio) = scaled_norm(&v);
                    if surely_within(&v, m_f) {
                        assert!(big * ratio <= m_f, "n {n}, m_f {m_f:e}: {} > {m_f:e}", big * ratio);
                        claimed += 1;
                        near_claimed += (offset > -1e-11) as usize;
                    }
                }
            }
        }
        assert!(claimed > 30_000 && near_claimed > 1_000, "{claimed} {near_claimed}");
        assert!(!surely_within(&[1e-150, 0.0], 1e-146), "m_f² too small to prove anything");
        assert!(!surely_within(&[1e300, 1e300], 1e160), "a sum that overflows");
        assert!(!surely_within(&[1.0, 1.0], 1e200), "an m_f² that overflows");
    }
}
