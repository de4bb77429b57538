//! The wing-rock roll plant (docs/model.md §1.1): φ̇ = p, ṗ = f(φ, p) + u + d(t).

mod aero;
mod linear;
mod params;
mod phase;

pub use aero::{table_coefficients, table_slope, Aero, AeroParameter, RollCoefficients, TABLE};
pub use linear::{admissible, admissible_indicators, AeroPartials, Jacobian};
pub use params::PlantParams;
pub use phase::phase;

use serde::{Deserialize, Serialize};
use std::fmt;

use crate::integrate::{dopri5_rhs, IntegrationFailure, Rhs, State, Tolerances};
use crate::params::ParamError;

/// |φ| or |p| beyond this is a runaway (the cubic terms escape in finite time).
pub const RUNAWAY_LIMIT: f64 = 1e4;

/// Largest accepted |ωd| (rad/s). The integrator resolves the disturbance to its tolerance with
/// about a thousand substeps per period: at this bound a 1 ms communication step needs ~2000
/// substeps; far above it no step finishes within the substep budget.
pub const OMEGA_D_MAX: f64 = 1e4;

/// A refused step (the state escaped, or the step cannot be resolved), with when and where.
#[derive(Clone, Debug, PartialEq)]
pub struct PlantError {
    /// Start of the refused communication step (s); the state stays at its value there.
    pub step_start: f64,
    /// Time inside the step at which the integration stopped (s).
    pub time: f64,
    /// State at `step_start`, which the plant keeps.
    pub phi: f64,
    pub p: f64,
    pub cause: PlantFailure,
}

/// What made the plant refuse a step: the physics ended the simulation, or the numerics could not
/// follow it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum PlantFailure {
    /// |φ| or |p| passed [`RUNAWAY_LIMIT`] or became non-finite: the cubic terms escape in finite
    /// time, a legitimate end of the simulation.
    Runaway,
    /// The step cannot be resolved (the state need not be escaping).
    Unresolvable(Unresolvable),
}

/// Why a step cannot be resolved.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Unresolvable {
    /// The integrator's step size fell below `min_step` (s): the dynamics are faster than the
    /// integrator can follow (stiff coefficients, or an escape too fast to trace).
    StepSizeCollapse { min_step: f64 },
    /// The communication step needed more internal steps than the integrator's budget.
    TooManySubsteps,
    /// The disturbance phase ωd·t is not finite (it overflows).
    PhaseOverflow,
}

impl fmt::Display for PlantError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let t = self.time;
        match self.cause {
            PlantFailure::Runaway => {
                write!(f, "plant state ran away at t = {t} s (|phi| or |p| above {RUNAWAY_LIMIT:e}, or not finite)")
            }
            PlantFailure::Unresolvable(why) => {
                write!(f, "the step cannot be resolved at t = {t} s: ")?;
                match why {
                    Unresolvable::StepSizeCollapse { min_step } => write!(
                        f,
                        "the integrator's step size fell below {min_step:e} s (the dynamics are too fast or too stiff \
                         for it: check a1..a5 and C)"
                    ),
                    Unresolvable::TooManySubsteps => write!(
                        f,
                        "{} internal steps were not enough (the state is escaping to infinity, or the communication \
                         step is too long for the dynamics, which shorter steps from an earlier state may resolve)",
                        Tolerances::default().max_substeps
                    ),
                    Unresolvable::PhaseOverflow => write!(f, "the disturbance phase omega_d*t is not finite"),
                }
            }
        }?;
        write!(
            f,
            " in the step from t = {} s; step refused, the state stays at its value at t = {} s: phi = {} rad, \
             p = {} rad/s",
            self.step_start, self.step_start, self.phi, self.p
        )
    }
}

impl std::error::Error for PlantError {}

/// An input over a communication step: `value` at the step's start, changing at `rate` per second
/// (0 = zero-order hold; a master's first input derivative gives first-order extrapolation).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Input {
    pub value: f64,
    pub rate: f64,
}

impl Input {
    /// `value` held over the step.
    pub const fn held(value: f64) -> Self {
        Self { value, rate: 0.0 }
    }

    #[inline]
    fn at(&self, dt: f64) -> f64 {
        self.value + self.rate * dt
    }
}

/// The plant state x = (φ, p).
pub type RollState = State<2>;

/// The plant: coefficients, disturbance and state. `Copy`-cheap and serialisable.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Plant {
    pub coefficients: RollCoefficients,
    pub ad: f64,
    pub omega_d: f64,
    /// Roll angle φ (rad).
    pub phi: f64,
    /// Roll rate p (rad/s).
    pub p: f64,
    /// Last accepted internal step size (s), carried so a restored state re-steps identically.
    h_hint: f64,
    /// The disturbance's cosines and sines at the last stage offsets.
    #[serde(skip)]
    stage_memo: StageMemo,
}

/// Stage offsets τ with (cos ωd·τ, sin ωd·τ), for the disturbance at τ into a step of phase φ0,
/// Ad·(cos φ0·cos ωd·τ − sin φ0·sin ωd·τ): equal communication steps taken in one substep each
/// meet the same six offsets every step, so such a step evaluates one sine and cosine, of φ0.
/// A cache only: not saved with the state (a restored plant computes the same bits again),
/// ignored by `==`; kept for one ωd.
#[derive(Clone, Copy, Debug)]
struct StageMemo {
    omega_d: f64,
    tau: [f64; STAGE_SLOTS],
    cos_sin: [(f64, f64); STAGE_SLOTS],
    /// The slot the next new offset goes to.
    next: usize,
    /// The slot after the last one looked up: where the next stage's offset is expected.
    cursor: usize,
    /// The bits of the time the next step is expected to start at (where the last one ended),
    /// and (sin, cos) of the disturbance's phase there, worked out ahead: the cosine and sine
    /// are then off the start of that step's chain of stages.
    ahead: Option<(u64, (f64, f64))>,
}

/// Six distinct stage offsets per substep (Dormand–Prince's last two share τ), and room to spare.
const STEP_OFFSETS: usize = 6;
const STAGE_SLOTS: usize = 8;

impl Default for StageMemo {
    fn default() -> Self {
        StageMemo {
            omega_d: f64::NAN,
            tau: [f64::NAN; STAGE_SLOTS],
            cos_sin: [(1.0, 0.0); STAGE_SLOTS],
            next: 0,
            cursor: 0,
            ahead: None,
        }
    }
}

impl PartialEq for StageMemo {
    fn eq(&self, _: &Self) -> bool {
        true
    }
}

impl StageMemo {
    /// Empties the memo if it was kept for another ωd than `omega_d`.
    fn keep_for(&mut self, omega_d: f64) {
        if self.omega_d != omega_d {
            *self = StageMemo { omega_d, ..StageMemo::default() };
        }
    }

    /// (cos ωd·τ, sin ωd·τ), from the memo when τ is one of its offsets (NaN never matches).
    ///
    /// The slots hold distinct offsets, so where one is found does not change what is returned.
    /// Equal steps of one substep each look their six offsets up in the order they were stored
    /// (one after the other, from some slot on), the last one twice, then start again from the
    /// first: those three places are tried first.
    #[inline(always)]
    fn cos_sin(&mut self, tau: f64) -> (f64, f64) {
        let i = self.cursor;
        if self.tau[i] == tau {
            self.cursor = (i + 1) % STAGE_SLOTS;
            return self.cos_sin[i];
        }
        let last = (i + STAGE_SLOTS - 1) % STAGE_SLOTS;
        if self.tau[last] == tau {
            return self.cos_sin[last];
        }
        let first = (i + STAGE_SLOTS - STEP_OFFSETS) % STAGE_SLOTS;
        if self.tau[first] == tau {
            self.cursor = (first + 1) % STAGE_SLOTS;
            return self.cos_sin[first];
        }
        self.cos_sin_search(tau)
    }

    /// [`Self::cos_sin`] for an offset that is not where it is expected: anywhere in the memo,
    /// or computed and stored.
    #[inline(never)]
    fn cos_sin_search(&mut self, tau: f64) -> (f64, f64) {
        let i = match self.tau.iter().position(|&x| x == tau) {
            Some(i) => i,
            None => {
                let i = self.next;
                (self.tau[i], self.cos_sin[i], self.next) =
                    (tau, cos_sin_call(self.omega_d * tau), (i + 1) % STAGE_SLOTS);
                i
            }
        };
        self.cursor = (i + 1) % STAGE_SLOTS;
        self.cos_sin[i]
    }
}

/// `(x.cos(), x.sin())` behind a call: inlined, LLVM may evaluate the intrinsics before the
/// branch that should skip them (they count as cheap and free of side effects), and the memo
/// would save nothing.
#[inline(never)]
fn cos_sin_call(x: f64) -> (f64, f64) {
    let (sin, cos) = x.sin_cos();
    (cos, sin)
}

impl Plant {
    pub fn new(params: &PlantParams) -> Result<Self, ParamError> {
        params.validate()?;
        Ok(Self {
            coefficients: params.aero.coefficients()?,
            ad: params.ad,
            omega_d: params.omega_d,
            phi: params.phi0,
            p: params.p0,
            h_hint: 0.0,
            stage_memo: StageMemo::default(),
        })
    }

    /// Check a plant restored from a saved state against the parameters it was built from: the
    /// same coefficients and disturbance, a finite state, a usable step-size hint. The state may
    /// lie beyond [`RUNAWAY_LIMIT`]: a Model Exchange integrator sets such states (and is told
    /// to stop there); a step from one ends at once as a runaway.
    pub fn check_restored(&self, params: &PlantParams) -> Result<(), String> {
        let fresh = Plant::new(params).map_err(|e| e.to_string())?;
        if fresh.coefficients != self.coefficients || fresh.ad != self.ad || fresh.omega_d != self.omega_d {
            return Err("the plant's coefficients or disturbance differ from its parameters".into());
        }
        for (name, v) in [("phi", self.phi), ("p", self.p)] {
            if !v.is_finite() {
                return Err(format!("{name} = {v} is not finite"));
            }
        }
        if !(self.h_hint.is_finite() && self.h_hint >= 0.0) {
            return Err(format!("the integrator's step-size hint {} is not finite and >= 0", self.h_hint));
        }
        Ok(())
    }

    /// Retunes the disturbance during a run ([`crate::params::Param::tunable`]: `Ad`, `omega_d`):
    /// `next` must be valid and give the same roll coefficients; it acts from the next step on,
    /// the state carries over. `Err` changes nothing.
    pub fn retune(&mut self, next: &PlantParams) -> Result<(), ParamError> {
        next.validate()?;
        if next.aero.coefficients()? != self.coefficients {
            return Err(ParamError::new(
                "alpha",
                "the aerodynamic parameters are fixed: they cannot change during a run",
            ));
        }
        (self.ad, self.omega_d) = (next.ad, next.omega_d);
        Ok(())
    }

    /// The state x = (φ, p).
    pub fn state(&self) -> RollState {
        RollState::new(self.phi, self.p)
    }

    /// f(φ, p) at the current state.
    pub fn f(&self) -> f64 {
        self.coefficients.f(self.phi, self.p)
    }

    /// Built-in disturbance Ad·cos(ωd·t).
    #[inline]
    pub fn disturbance(&self, t: f64) -> f64 {
        disturbance(self.ad, self.omega_d, t)
    }

    /// Advances from `t` to `t + h` under the inputs `u` and `d_ext`. On error the state is unchanged.
    ///
    /// The step is integrated in local time τ ∈ [0, h], with the disturbance's phase at `t` from
    /// [`phase`]: the result depends on `t` only through that phase, so it is the same at any
    /// start of the time axis.
    pub fn step(&mut self, t: f64, h: f64, u: Input, d_ext: Input) -> Result<(), PlantError> {
        // ẋ = (p, f(φ, p) + u + d(t + τ)). The stages use local copies of the coefficients, not
        // `self`'s (the instance lives on the heap inside the FMU). The disturbance's cosine and
        // sine at each stage offset are remembered across stages and steps ([`StageMemo`]), the
        // same bits; without a disturbance nothing is evaluated.
        let (k, ad, omega_d) = (self.coefficients, self.ad, self.omega_d);
        let refuse = |tau: f64, cause| PlantError { step_start: t, time: t + tau, phi: self.phi, p: self.p, cause };
        self.stage_memo.keep_for(omega_d);
        let (sin0, cos0) = match self.stage_memo.ahead.take() {
            _ if ad == 0.0 => (0.0, 1.0),
            Some((start, sin_cos)) if start == t.to_bits() => sin_cos,
            _ => {
                let phase0 = phase(omega_d, t);
                if !phase0.is_finite() {
                    return Err(refuse(0.0, PlantFailure::Unresolvable(Unresolvable::PhaseOverflow)));
                }
                phase0.sin_cos()
            }
        };
        let admissible = |x: &RollState| x.iter().all(|v| v.abs() <= RUNAWAY_LIMIT);
        let mut x = RollState::new(self.phi, self.p);
        let mut h_hint = self.h_hint;
        let memo = &mut self.stage_memo;
        let tol = Tolerances::default();
        // The integrator built for the terms that are there (see `StepRates`).
        let result = match (ad != 0.0, d_ext != Input::held(0.0)) {
            (true, false) => {
                let rhs = StepRates::<true, false> { k, ad, cos0, sin0, u, d_ext, memo };
                dopri5_rhs(rhs, admissible, 0.0, h, &mut x, &mut h_hint, tol)
            }
            (true, true) => {
                let rhs = StepRates::<true, true> { k, ad, cos0, sin0, u, d_ext, memo };
                dopri5_rhs(rhs, admissible, 0.0, h, &mut x, &mut h_hint, tol)
            }
            (false, false) => {
                let rhs = StepRates::<false, false> { k, ad, cos0, sin0, u, d_ext, memo };
                dopri5_rhs(rhs, admissible, 0.0, h, &mut x, &mut h_hint, tol)
            }
            (false, true) => {
                let rhs = StepRates::<false, true> { k, ad, cos0, sin0, u, d_ext, memo };
                dopri5_rhs(rhs, admissible, 0.0, h, &mut x, &mut h_hint, tol)
            }
        };
        match result {
            Ok(()) => {
                [self.phi, self.p] = [x[0], x[1]];
                self.h_hint = h_hint;
                // A master's next step starts at t + h, as the grid's points do.
                if ad != 0.0 {
                    let next = t + h;
                    let phase1 = phase(omega_d, next);
                    if phase1.is_finite() {
                        self.stage_memo.ahead = Some((next.to_bits(), phase1.sin_cos()));
                    }
                }
                Ok(())
            }
            // The integrator's times are local: τ into the step.
            Err(failure) => Err(match failure {
                IntegrationFailure::Inadmissible { t: tau } => refuse(tau, PlantFailure::Runaway),
                IntegrationFailure::StepSizeCollapse { t: tau, min_step } => {
                    refuse(tau, PlantFailure::Unresolvable(Unresolvable::StepSizeCollapse { min_step }))
                }
                IntegrationFailure::TooManySubsteps { t: tau } => {
                    refuse(tau, PlantFailure::Unresolvable(Unresolvable::TooManySubsteps))
                }
            }),
        }
    }
}

/// The right-hand side of one step in local time τ: [`rates`] with u and d_ext at τ and the
/// disturbance Ad·cos(φ0 + ωd·τ) from the cosine and sine of the step's phase φ0 and the memo's
/// of ωd·τ.
struct StepRates<'a, const DISTURBED: bool, const EXTERNAL: bool> {
    k: RollCoefficients,
    ad: f64,
    cos0: f64,
    sin0: f64,
    u: Input,
    d_ext: Input,
    memo: &'a mut StageMemo,
}

impl<const DISTURBED: bool, const EXTERNAL: bool> Rhs<2> for StepRates<'_, DISTURBED, EXTERNAL> {
    /// [`rates`]: f + u + d + d_ext in that order, but without the terms that are exactly zero
    /// all through the step: the disturbance unless `DISTURBED`, d_ext unless `EXTERNAL`.
    /// Adding such a term changes nothing but the sign of a zero acceleration, and no state
    /// depends on that: the stages enter the solution and the next stages' arguments through
    /// sums that start from +0 (which never turn −0), the error estimate through |·|. Each
    /// addition left out is one off every stage's chain of dependent operations.
    #[inline(always)]
    fn eval(&mut self, tau: f64, x: &RollState) -> RollState {
        let (phi, p) = (x[0], x[1]);
        let mut acceleration = self.k.f(phi, p) + self.u.at(tau);
        if DISTURBED {
            let (cos, sin) = self.memo.cos_sin(tau);
            acceleration += self.ad * (self.cos0 * cos - self.sin0 * sin);
        }
        if EXTERNAL {
            acceleration += self.d_ext.at(tau);
        }
        RollState::new(p, acceleration)
    }
}

/// The right-hand side ẋ = (p, f(φ, p) + u + d + d_ext) of docs/model.md §1.1, the one place it
/// is written: `accelerations` = (u, Ad·cos(ωd·t), d_ext), added in that order.
#[inline]
pub fn rates(k: &RollCoefficients, phi: f64, p: f64, accelerations: [f64; 3]) -> RollState {
    let [u, d, d_ext] = accelerations;
    RollState::new(p, k.f(phi, p) + u + d + d_ext)
}

/// Ad·cos(ωd·t), with the phase reduced exactly ([`phase`]).
#[inline]
pub fn disturbance(ad: f64, omega_d: f64, t: f64) -> f64 {
    ad * phase(omega_d, t).cos()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::integrate::dopri5;

    /// `Plant::step` as it was first written: every stage from [`rates`] with all three
    /// accelerations, the disturbance's cosine and sine of ωd·τ evaluated at every stage.
    fn step_as_written(plant: &mut Plant, t: f64, h: f64, u: Input, d_ext: Input) -> Result<(), IntegrationFailure> {
        let (k, ad, omega_d) = (plant.coefficients, plant.ad, plant.omega_d);
        let (sin0, cos0) = if ad == 0.0 { (0.0, 1.0) } else { phase(omega_d, t).sin_cos() };
        let disturbance = |tau: f64| {
            if ad == 0.0 {
                return 0.0;
            }
            let (sin, cos) = (omega_d * tau).sin_cos();
            ad * (cos0 * cos - sin0 * sin)
        };
        let rhs = |tau: f64, x: &RollState| rates(&k, x[0], x[1], [u.at(tau), disturbance(tau), d_ext.at(tau)]);
        let admissible = |x: &RollState| x.iter().all(|v| v.abs() <= RUNAWAY_LIMIT);
        let mut x = RollState::new(plant.phi, plant.p);
        dopri5(rhs, admissible, 0.0, h, &mut x, &mut plant.h_hint, Tolerances::default())?;
        [plant.phi, plant.p] = [x[0], x[1]];
        Ok(())
    }

    #[test]
    fn steps_are_bit_for_bit_those_of_the_plain_right_hand_side() {
        let bits = |p: &Plant| [p.phi.to_bits(), p.p.to_bits(), p.h_hint.to_bits()];
        let (mut steps, mut failures) = (0, 0);
        for alpha in [15.0, 25.0] {
            for (ad, omega_d) in [(0.0, 10.0), (1.5, 10.0), (-0.7, 900.0)] {
                for external in 0..4 {
                    for (phi0, p0, h) in [(0.0, 0.0, 1e-3), (1.8, 1.0, 1e-3), (0.3, -0.2, 7e-3), (2.5, 3.0, 0.05)] {
                        let params = PlantParams { aero: Aero { alpha, ..Aero::default() }, ad, omega_d, phi0, p0 };
                        let (mut fast, mut plain) = (Plant::new(&params).unwrap(), Plant::new(&params).unwrap());
                        for k in 0..1500 {
                            let t = k as f64 * h;
                            if k == 700 {
                                // A master setting the state, as Model Exchange does.
                                (fast.phi, fast.p, plain.phi, plain.p) = (-0.0, 0.0, -0.0, 0.0);
                            }
                            // The last runs are pushed away until they run away.
                            let gain = if h == 0.05 { 8.0 } else { -2.0 };
                            let value = -3.0 * fast.phi + gain * fast.p + (3.0 * t).sin();
                            let u = Input { value, rate: if k % 3 == 0 { 0.0 } else { (5.0 * t).cos() } };
                            let d_ext = match external {
                                0 => Input::held(0.0),
                                1 => Input::held(-0.0),
                                2 => Input { value: 0.0, rate: 0.4 },
                                _ => Input { value: 0.25 * (t).sin(), rate: -0.0 },
                            };
                            let (a, b) = (fast.step(t, h, u, d_ext), step_as_written(&mut plain, t, h, u, d_ext));
                            match (a, b) {
                                (Ok(()), Ok(())) => {}
                                (Err(a), Err(b)) => {
                                    let tau = match b {
                                        IntegrationFailure::Inadmissible { t }
                                        | IntegrationFailure::StepSizeCollapse { t, .. }
                                        | IntegrationFailure::TooManySubsteps { t } => t,
                                    };
                                    assert_eq!(a.time.to_bits(), (t + tau).to_bits(), "{params:?} step {k}");
                                    failures += 1;
                                    break;
                                }
                                (a, b) => panic!("{params:?} step {k}: {a:?} vs {b:?}"),
                            }
                            assert_eq!(bits(&fast), bits(&plain), "{params:?}, d_ext {d_ext:?}, step {k}");
                            steps += 1;
                        }
                    }
                }
            }
        }
        assert!(steps > 100_000 && failures > 0, "{steps} steps, {failures} runs ended by a refused step");
    }
}
