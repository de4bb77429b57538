//! Dormand–Prince 5(4) with step-size control, for small fixed-size systems.
//!
//! No allocation: the state and the stages are fixed-size vectors ([`State`]). The caller owns the
//! last accepted step size (`h_hint`) so a run continued from a saved state takes exactly the same
//! substeps.

use nalgebra::SVector;

/// A state of `N` components, and each stage (a slope) of the method.
pub type State<const N: usize> = SVector<f64, N>;

/// The right-hand side y' = f(t, y) of [`dopri5_rhs`]: any `FnMut(f64, &State<N>) -> State<N>`, or
/// a type of its own, whose `eval` can be marked `#[inline(always)]` so that the stages run
/// inside the integrator's loop rather than through calls (which would spill its stages).
pub trait Rhs<const N: usize> {
    fn eval(&mut self, t: f64, y: &State<N>) -> State<N>;
}

impl<const N: usize, F: FnMut(f64, &State<N>) -> State<N>> Rhs<N> for F {
    #[inline(always)]
    fn eval(&mut self, t: f64, y: &State<N>) -> State<N> {
        self(t, y)
    }
}

/// Tolerances and safety limits of [`dopri5`].
#[derive(Clone, Copy, Debug)]
pub struct Tolerances {
    pub rtol: f64,
    pub atol: f64,
    /// Largest number of attempted substeps in one call.
    pub max_substeps: usize,
}

impl Default for Tolerances {
    fn default() -> Self {
        // ~0.1 s of work at most: a master is never kept waiting for seconds by one step.
        Self { rtol: 1e-11, atol: 1e-12, max_substeps: 100_000 }
    }
}

/// Why an integration stopped early.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum IntegrationFailure {
    /// The state left the region accepted by the `admissible` predicate (or became non-finite).
    Inadmissible { t: f64 },
    /// The step size fell below `min_step` (stiffness, a finite-time escape too fast to follow).
    StepSizeCollapse { t: f64, min_step: f64 },
    /// `max_substeps` were not enough to reach the end of the span.
    TooManySubsteps { t: f64 },
}

// Dormand–Prince coefficients (Hairer, Nørsett & Wanner, Table 5.2).
const C2: f64 = 1.0 / 5.0;
const C3: f64 = 3.0 / 10.0;
const C4: f64 = 4.0 / 5.0;
const C5: f64 = 8.0 / 9.0;
const A21: f64 = 1.0 / 5.0;
const A31: f64 = 3.0 / 40.0;
const A32: f64 = 9.0 / 40.0;
const A41: f64 = 44.0 / 45.0;
const A42: f64 = -56.0 / 15.0;
const A43: f64 = 32.0 / 9.0;
const A51: f64 = 19372.0 / 6561.0;
const A52: f64 = -25360.0 / 2187.0;
const A53: f64 = 64448.0 / 6561.0;
const A54: f64 = -212.0 / 729.0;
const A61: f64 = 9017.0 / 3168.0;
const A62: f64 = -355.0 / 33.0;
const A63: f64 = 46732.0 / 5247.0;
const A64: f64 = 49.0 / 176.0;
const A65: f64 = -5103.0 / 18656.0;
const B1: f64 = 35.0 / 384.0;
const B3: f64 = 500.0 / 1113.0;
const B4: f64 = 125.0 / 192.0;
const B5: f64 = -2187.0 / 6784.0;
const B6: f64 = 11.0 / 84.0;
// Error coefficients: 5th-order minus embedded 4th-order weights.
const E1: f64 = 71.0 / 57600.0;
const E3: f64 = -71.0 / 16695.0;
const E4: f64 = 71.0 / 1920.0;
const E5: f64 = -17253.0 / 339200.0;
const E6: f64 = 22.0 / 525.0;
const E7: f64 = -1.0 / 40.0;

/// An error norm at or below this grows the step by the cap 5: 0.9·(1.8e-4)^(−1/5) ≈ 5.05 > 5,
/// a margin far above the rounding of `powf`, so skipping it changes no result.
const GROWTH_CAPPED: f64 = 1.8e-4;

/// y + h·Σ aⱼ·kⱼ: a stage's argument, or the solution.
fn comb<const N: usize>(y: &State<N>, h: f64, terms: &[(f64, &State<N>)]) -> State<N> {
    y + terms.iter().fold(State::zeros(), |acc, &(a, k)| acc + k * a) * h
}

fn scale(tol: Tolerances, y: f64) -> f64 {
    tol.atol + tol.rtol * y.abs()
}

/// Starting step size (Hairer, Nørsett & Wanner, II.4): small enough that an explicit Euler
/// step changes the state and its slope by about 1 % in the error norm.
fn initial_step<const N: usize>(rhs: &mut impl Rhs<N>, t0: f64, y: &State<N>, f0: &State<N>, tol: Tolerances) -> f64 {
    let norm = |v: &State<N>| v.zip_map(y, |v, y| (v / scale(tol, y)).powi(2)).sum().sqrt() / (N as f64).sqrt();
    let (d0, d1) = (norm(y), norm(f0));
    let h0 = if d0 < 1e-5 || d1 < 1e-5 { 1e-6 } else { 0.01 * d0 / d1 };
    let f1 = rhs.eval(t0 + h0, &(y + f0 * h0));
    let d2 = norm(&(f1 - f0)) / h0;
    let h1 = if d1.max(d2) <= 1e-15 { (h0 * 1e-3).max(1e-6) } else { (0.01 / d1.max(d2)).powf(0.2) };
    let h = (100.0 * h0).min(h1);
    if h.is_finite() && h > 0.0 {
        h
    } else {
        1e-6
    }
}

/// Integrates `y' = rhs(t, y)` from `t0` to `t1`, in place.
///
/// `h_hint` is the initial trial step and receives the last accepted step size.
/// `admissible` is checked on every accepted state; non-finite states are always rejected.
/// The smallest step is relative to max(|t0|, t1 − t0, 1): a caller that needs fine steps far
/// from t = 0 integrates in local time (from 0), as the plant does.
pub fn dopri5<const N: usize>(
    rhs: impl FnMut(f64, &State<N>) -> State<N>,
    admissible: impl Fn(&State<N>) -> bool,
    t0: f64,
    t1: f64,
    y: &mut State<N>,
    h_hint: &mut f64,
    tol: Tolerances,
) -> Result<(), IntegrationFailure> {
    dopri5_rhs(rhs, admissible, t0, t1, y, h_hint, tol)
}

/// [`dopri5`] for any [`Rhs`].
#[inline]
pub fn dopri5_rhs<const N: usize>(
    mut rhs: impl Rhs<N>,
    admissible: impl Fn(&State<N>) -> bool,
    t0: f64,
    t1: f64,
    y: &mut State<N>,
    h_hint: &mut f64,
    tol: Tolerances,
) -> Result<(), IntegrationFailure> {
    let span = t1 - t0;
    if span <= 0.0 {
        return Ok(());
    }
    let mut t = t0;
    let mut k1 = rhs.eval(t, y);
    let mut h = if h_hint.is_finite() && *h_hint > 0.0 { *h_hint } else { initial_step(&mut rhs, t0, y, &k1, tol) };
    let min_h = 1e-14 * span.max(t0.abs()).max(1.0);
    for _ in 0..tol.max_substeps {
        let last = t + h >= t1 - 1e-12 * span;
        let h_full = h;
        if last {
            h = t1 - t;
        }
        let k2 = rhs.eval(t + C2 * h, &comb(y, h, &[(A21, &k1)]));
        let k3 = rhs.eval(t + C3 * h, &comb(y, h, &[(A31, &k1), (A32, &k2)]));
        let k4 = rhs.eval(t + C4 * h, &comb(y, h, &[(A41, &k1), (A42, &k2), (A43, &k3)]));
        let k5 = rhs.eval(t + C5 * h, &comb(y, h, &[(A51, &k1), (A52, &k2), (A53, &k3), (A54, &k4)]));
        let k6 = rhs.eval(t + h, &comb(y, h, &[(A61, &k1), (A62, &k2), (A63, &k3), (A64, &k4), (A65, &k5)]));
        let y_new = comb(y, h, &[(B1, &k1), (B3, &k3), (B4, &k4), (B5, &k5), (B6, &k6)]);
        let k7 = rhs.eval(t + h, &y_new);
        // Error relative to the state at the start of the substep: a wild trial step cannot
        // excuse its own error by growing the scale it is measured against.
        let e = (k1 * E1 + k3 * E3 + k4 * E4 + k5 * E5 + k6 * E6 + k7 * E7) * h;
        let err = e.zip_fold(y, 0.0_f64, |err, e, y| err.max((e / scale(tol, y)).abs()));
        if !err.is_finite() {
            // Non-finite trial: shrink hard and retry.
            h *= 0.1;
        } else if err <= 1.0 {
            if !y_new.iter().all(|v| v.is_finite()) || !admissible(&y_new) {
                return Err(IntegrationFailure::Inadmissible { t: t + h });
            }
            t = if last { t1 } else { t + h };
            *y = y_new;
            k1 = k7;
            // Below GROWTH_CAPPED the proposal 0.9·err^(−1/5) exceeds the cap 5 anyway: no pow.
            let factor = if err <= GROWTH_CAPPED { 5.0 } else { (0.9 * err.powf(-0.2)).clamp(0.2, 5.0) };
            if last {
                // The next call starts from here: a comfortable step cut short by the end of the
                // span keeps its full length, otherwise the error-based proposal.
                *h_hint = if factor >= 1.0 { (h * factor).max(h_full) } else { h * factor };
                return Ok(());
            }
            h *= factor;
            *h_hint = h;
        } else {
            h *= (0.9 * err.powf(-0.2)).clamp(0.1, 1.0);
        }
        if h < min_h {
            return Err(IntegrationFailure::StepSizeCollapse { t, min_step: min_h });
        }
    }
    Err(IntegrationFailure::TooManySubsteps { t })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn harmonic_oscillator_is_accurate() {
        let mut y = State::<2>::new(1.0, 0.0);
        let mut h = 0.0;
        let tol = Tolerances::default();
        dopri5(|_, y| State::<2>::new(y[1], -y[0]), |_| true, 0.0, 10.0, &mut y, &mut h, tol).unwrap();
        assert!((y[0] - 10f64.cos()).abs() < 1e-9, "{y:?}");
        assert!((y[1] + 10f64.sin()).abs() < 1e-9, "{y:?}");
    }

    #[test]
    fn one_huge_first_step_of_a_bounded_solution_is_not_a_runaway() {
        // A stiff-ish decaying system integrated over a long span in one call from a cold start.
        let mut y = State::<2>::new(1.0, 0.0);
        let mut h = 0.0;
        let f = |_: f64, y: &State<2>| State::<2>::new(y[1], -4.0 * y[0] - 0.5 * y[1] - y[1] * y[1] * y[1]);
        dopri5(f, |y| y[0].abs() < 1e4 && y[1].abs() < 1e4, 0.0, 500.0, &mut y, &mut h, Tolerances::default()).unwrap();
        assert!(y[0].abs() < 1e-3 && y[1].abs() < 1e-3, "{y:?}");
    }

    #[test]
    fn finite_time_escape_is_reported() {
        // y' = y², y(0) = 1 escapes at t = 1.
        let mut y = State::<1>::new(1.0);
        let mut h = 0.0;
        let r = dopri5(
            |_, y| State::<1>::new(y[0] * y[0]),
            |y| y[0].abs() < 1e6,
            0.0,
            2.0,
            &mut y,
            &mut h,
            Tolerances::default(),
        );
        match r {
            Err(IntegrationFailure::Inadmissible { t } | IntegrationFailure::StepSizeCollapse { t, .. }) => {
                assert!(t > 0.99 && t <= 1.0, "t = {t}")
            }
            other => panic!("escape not detected: {other:?}"),
        }
    }
}
