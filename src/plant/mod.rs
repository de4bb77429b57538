//! The wing-rock roll plant (docs/model.md §1.1): φ̇ = p, ṗ = f(φ, p) + u + d(t).

mod aero;
mod linear;
mod params;
mod phase;

pub use aero::{table_coefficients, Aero, RollCoefficients, TABLE};
pub use linear::{admissible, admissible_indicators, Jacobian};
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
        let (k, ad) = (self.coefficients, self.ad);
        let phase0 = if ad == 0.0 { 0.0 } else { phase(self.omega_d, t) };
        let refuse = |tau: f64, cause| PlantError { step_start: t, time: t + tau, phi: self.phi, p: self.p, cause };
        if !phase0.is_finite() {
            return Err(refuse(0.0, PlantFailure::Unresolvable(Unresolvable::PhaseOverflow)));
        }
        let (sin0, cos0) = if ad == 0.0 { (0.0, 1.0) } else { phase0.sin_cos() };
        self.stage_memo.keep_for(self.omega_d);
        let rhs = StepRates { k, ad, cos0, sin0, u, d_ext, memo: &mut self.stage_memo };
        let admissible = |x: &RollState| x.iter().all(|v| v.abs() <= RUNAWAY_LIMIT);
        let mut x = RollState::new(self.phi, self.p);
        let mut h_hint = self.h_hint;
        let result = dopri5_rhs(rhs, admissible, 0.0, h, &mut x, &mut h_hint, Tolerances::default());
        match result {
            Ok(()) => {
                [self.phi, self.p] = [x[0], x[1]];
                self.h_hint = h_hint;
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
struct StepRates<'a> {
    k: RollCoefficients,
    ad: f64,
    cos0: f64,
    sin0: f64,
    u: Input,
    d_ext: Input,
    memo: &'a mut StageMemo,
}

impl Rhs<2> for StepRates<'_> {
    #[inline(always)]
    fn eval(&mut self, tau: f64, x: &RollState) -> RollState {
        let disturbance = if self.ad == 0.0 {
            0.0
        } else {
            let (cos, sin) = self.memo.cos_sin(tau);
            self.ad * (self.cos0 * cos - self.sin0 * sin)
        };
        rates(&self.k, x[0], x[1], [self.u.at(tau), disturbance, self.d_ext.at(tau)])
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
