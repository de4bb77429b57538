//! Gaussian grid fuzzy approximator f̂(x) = θᵀξ(x) with two inputs and `M` sets per input (docs/model.md §2.2).
//!
//! Rules form the full grid of (set j1 of φ, set j2 of p), product t-norm, centre-average
//! defuzzification. Because the rule base is a full grid, the normalised basis factorises: ξ is
//! the outer product of the per-input normalised memberships, ξ = ξ_p·ξ_φᵀ, each a softmax of
//! −((xi − cij)/σij)² computed after subtracting its largest exponent (no underflow to 0/0 far
//! from the centres), and f̂ = θᵀξ = ξ_pᵀ·Θ·ξ_φ with Θ the m×m matrix of consequents.
//!
//! Layouts (column-major, as nalgebra stores them): a [`RuleGrid`] has row j2 (set of p) and
//! column j1 (set of φ), so its storage is the rule order k = j1·m + j2 of the FMU's `theta[k]`;
//! a [`SetGrid`] has row j and column i (input), so its storage is the parameter order `[i·m + j]`
//! of `c0` and `sigma0`. The number of sets is the type's `M`; [`SETS`] is the range the
//! controller dispatches to.

use nalgebra::{SMatrix, SVector};
use serde::{Deserialize, Serialize};
use std::ops::RangeInclusive;

/// Number of inputs (φ, p).
pub const INPUTS: usize = 2;

/// The numbers of sets per input the controller is built for (one monomorphised core each).
pub const SETS: RangeInclusive<usize> = 2..=7;

/// The point x = (φ, p).
pub type Point = SVector<f64, INPUTS>;

/// One value per set of each input (centres, widths, memberships, their gradients): row j, column i.
pub type SetGrid<const M: usize> = SMatrix<f64, M, INPUTS>;

/// One value per rule (θ, ξ): row j2 (set of p), column j1 (set of φ).
pub type RuleGrid<const M: usize> = SMatrix<f64, M, M>;

/// Parameters θ, c, σ and the basis at the last evaluated point.
///
/// Serialized as [`FuzzyWire`] (lengths and `m` explicit), the layout saved FMU states have.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(into = "FuzzyWire", try_from = "FuzzyWire")]
pub struct Fuzzy<const M: usize> {
    pub theta: RuleGrid<M>,
    pub c: SetGrid<M>,
    pub sigma: SetGrid<M>,
    /// Per-input normalised memberships: column i is ξ of input i.
    marginal: SetGrid<M>,
    /// Normalised rule strengths ξ.
    xi: RuleGrid<M>,
    f_hat: f64,
}

/// Evenly spaced centres on [−1, 1] for each input, `m` per input, in the order `[i·m + j]`.
pub fn default_centres(m: usize) -> Vec<f64> {
    (0..INPUTS * m).map(|k| -1.0 + 2.0 * (k % m) as f64 / (m - 1) as f64).collect()
}

impl<const M: usize> Fuzzy<M> {
    /// θ = 0 with centres `c` and widths `sigma`.
    pub fn new(c: SetGrid<M>, sigma: SetGrid<M>) -> Self {
        const { assert!(M >= 2, "a grid needs at least 2 sets per input") };
        Self { theta: RuleGrid::zeros(), c, sigma, marginal: SetGrid::zeros(), xi: RuleGrid::zeros(), f_hat: 0.0 }
    }

    /// [`Self::new`] from centres and widths in the order `[i·m + j]`; None unless both have 2·M values.
    pub fn from_slices(c: &[f64], sigma: &[f64]) -> Option<Self> {
        Some(Self::new(from_storage(c)?, from_storage(sigma)?))
    }

    /// Evaluates ξ(x) and f̂(x) and keeps them for [`Self::xi`], [`Self::f_hat`] and the gradients.
    pub fn evaluate(&mut self, x: &Point) -> f64 {
        // Written in place: a returned basis would be copied (m² + 2m values) at every sample.
        self.f_hat = basis_into(&self.c, &self.sigma, &self.theta, x, &mut self.marginal, &mut self.xi);
        self.f_hat
    }

    /// f̂(x) and ∂f̂/∂x at `x`, from θ, c and σ only (the kept basis is untouched):
    /// ∂f̂/∂xi = −Σj ∂f̂/∂cij, as each membership depends on xi − cij only.
    pub fn value_and_slope(&self, x: &Point) -> (f64, Point) {
        let (_, xi, f_hat) = self.basis(x);
        let r = self.shares(&xi, f_hat);
        let d = self.offsets(x);
        let dc = d.zip_zip_map(&self.sigma, &r, centre_slope);
        (f_hat, -dc.row_sum_tr())
    }

    /// The per-input normalised memberships (column i: input i), ξ and f̂ = θᵀξ at `x`.
    fn basis(&self, x: &Point) -> (SetGrid<M>, RuleGrid<M>, f64) {
        let (mut marginal, mut xi) = (SetGrid::<M>::zeros(), RuleGrid::<M>::zeros());
        let f_hat = basis_into(&self.c, &self.sigma, &self.theta, x, &mut marginal, &mut xi);
        (marginal, xi, f_hat)
    }

    /// rij = Σ_{k∈Kij} ξk·(θk − f̂) for the basis `xi` with output `f_hat`, laid out like c.
    fn shares(&self, xi: &RuleGrid<M>, f_hat: f64) -> SetGrid<M> {
        // ξk·(θk − f̂) per rule, summed over the rules that use each set: down a column for a set
        // of φ, along a row for a set of p.
        let share = xi.component_mul(&self.theta.map(|t| t - f_hat));
        SetGrid::<M>::from_columns(&[share.row_sum_tr(), share.column_sum()])
    }

    /// xi − cij, laid out like c.
    fn offsets(&self, x: &Point) -> SetGrid<M> {
        SetGrid::<M>::from_fn(|j, i| x[i] - self.c[(j, i)])
    }

    /// ξ at the last evaluated point (= ∂f̂/∂θ).
    pub fn xi(&self) -> &RuleGrid<M> {
        &self.xi
    }

    /// f̂ at the last evaluated point.
    pub fn f_hat(&self) -> f64 {
        self.f_hat
    }

    /// ∂f̂/∂c and ∂f̂/∂σ at the last evaluated point `x`, laid out like c and σ:
    /// 2(xi − cij)/σij² · rij and 2(xi − cij)²/σij³ · rij with rij = Σ_{k∈Kij} ξk·(θk − f̂).
    pub fn gradients(&self, x: &Point) -> (SetGrid<M>, SetGrid<M>) {
        let r = self.shares(&self.xi, self.f_hat);
        let d = self.offsets(x);
        let dc = d.zip_zip_map(&self.sigma, &r, centre_slope);
        let dsigma = d.zip_zip_map(&self.sigma, &r, |d, s, r| 2.0 * d * d / (s * s * s) * r);
        (dc, dsigma)
    }
}

/// [`Fuzzy::basis`] from θ, c and σ, into `marginal` and `xi`; f̂.
fn basis_into<const M: usize>(
    c: &SetGrid<M>,
    sigma: &SetGrid<M>,
    theta: &RuleGrid<M>,
    x: &Point,
    marginal: &mut SetGrid<M>,
    xi: &mut RuleGrid<M>,
) -> f64 {
    for i in 0..INPUTS {
        let exponent = c.column(i).zip_map(&sigma.column(i), |c, s| {
            let z = (x[i] - c) / s;
            -z * z
        });
        let top = exponent.fold(f64::NEG_INFINITY, f64::max);
        // The largest exponent's weight is exp(0) = 1 exactly: one exp fewer per input.
        let finite = top.is_finite();
        let w = exponent.map(|e| if e == top && finite { 1.0 } else { (e - top).exp() });
        marginal.set_column(i, &(w / w.sum()));
    }
    *xi = marginal.column(1) * marginal.column(0).transpose();
    theta.dot(xi)
}

/// ∂f̂/∂cij = 2(xi − cij)/σij² · rij from the offset `d` = xi − cij, the width and the share rij.
fn centre_slope(d: f64, s: f64, r: f64) -> f64 {
    2.0 * d / (s * s) * r
}

/// A matrix from its values in storage (column-major) order; None if their number differs.
pub fn from_storage<const R: usize, const C: usize>(values: &[f64]) -> Option<SMatrix<f64, R, C>> {
    (values.len() == R * C).then(|| SMatrix::from_column_slice(values))
}

/// The serialized form of [`Fuzzy`]: `m` and each grid in storage order.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct FuzzyWire {
    pub m: usize,
    pub theta: Vec<f64>,
    pub c: Vec<f64>,
    pub sigma: Vec<f64>,
    pub marginal: Vec<f64>,
    pub xi: Vec<f64>,
    pub f_hat: f64,
}

impl<const M: usize> From<Fuzzy<M>> for FuzzyWire {
    fn from(f: Fuzzy<M>) -> Self {
        let v = |g: &[f64]| g.to_vec();
        FuzzyWire {
            m: M,
            theta: v(f.theta.as_slice()),
            c: v(f.c.as_slice()),
            sigma: v(f.sigma.as_slice()),
            marginal: v(f.marginal.as_slice()),
            xi: v(f.xi.as_slice()),
            f_hat: f.f_hat,
        }
    }
}

impl<const M: usize> TryFrom<FuzzyWire> for Fuzzy<M> {
    type Error = String;

    fn try_from(w: FuzzyWire) -> Result<Self, String> {
        let fit = || -> Option<Self> {
            if w.m != M {
                return None;
            }
            Some(Self {
                theta: from_storage(&w.theta)?,
                c: from_storage(&w.c)?,
                sigma: from_storage(&w.sigma)?,
                marginal: from_storage(&w.marginal)?,
                xi: from_storage(&w.xi)?,
                f_hat: w.f_hat,
            })
        };
        fit().ok_or_else(|| {
            format!(
                "{} sets per input with {} rule consequents, {} centres and {} widths do not fit {M} sets per input",
                w.m,
                w.theta.len(),
                w.c.len(),
                w.sigma.len()
            )
        })
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;

    /// A small deterministic generator (xorshift) so the test needs no dependency.
    pub(crate) fn rng(seed: &mut u64) -> f64 {
        *seed ^= *seed << 13;
        *seed ^= *seed >> 7;
        *seed ^= *seed << 17;
        (*seed >> 11) as f64 / (1u64 << 53) as f64
    }

    fn random_system<const M: usize>(seed: &mut u64) -> Fuzzy<M> {
        let c = SetGrid::from_fn(|_, _| 4.0 * rng(seed) - 2.0);
        let sigma = SetGrid::from_fn(|_, _| 0.3 + 2.0 * rng(seed));
        let mut f = Fuzzy::new(c, sigma);
        f.theta = RuleGrid::from_fn(|_, _| 10.0 * rng(seed) - 5.0);
        f
    }

    fn check_gradients<const M: usize>(x: Point, seed: &mut u64) {
        let mut f = random_system::<M>(seed);
        f.evaluate(&x);
        let (dc, ds) = f.gradients(&x);
        let xi = *f.xi();
        let h = 1e-6;
        let central = |g: &Fuzzy<M>, part: fn(&mut Fuzzy<M>) -> &mut [f64], k: usize| {
            let (mut plus, mut minus) = (g.clone(), g.clone());
            part(&mut plus)[k] += h;
            part(&mut minus)[k] -= h;
            (plus.evaluate(&x) - minus.evaluate(&x)) / (2.0 * h)
        };
        let scale = |a: f64| 1e-6 * (1.0 + a.abs());
        for k in 0..M * M {
            let fd = central(&f, |g| g.theta.as_mut_slice(), k);
            assert!((fd - xi[k]).abs() < scale(fd), "theta[{k}] at {x:?}: fd {fd} vs {}", xi[k]);
        }
        for k in 0..INPUTS * M {
            let fd = central(&f, |g| g.c.as_mut_slice(), k);
            assert!((fd - dc[k]).abs() < scale(fd), "c[{k}] at {x:?}: fd {fd} vs {}", dc[k]);
            let fd = central(&f, |g| g.sigma.as_mut_slice(), k);
            assert!((fd - ds[k]).abs() < scale(fd), "sigma[{k}] at {x:?}: fd {fd} vs {}", ds[k]);
        }
        let (value, slope) = f.value_and_slope(&x);
        assert_eq!(value, f.f_hat());
        for i in 0..INPUTS {
            let (mut plus, mut minus) = (x, x);
            plus[i] += h;
            minus[i] -= h;
            let fd = (f.clone().evaluate(&plus) - f.clone().evaluate(&minus)) / (2.0 * h);
            assert!((fd - slope[i]).abs() < scale(fd), "x[{i}] at {x:?}: fd {fd} vs {}", slope[i]);
        }
    }

    #[test]
    fn gradients_match_central_differences() {
        let mut seed = 0x9e37_79b9_7f4a_7c15;
        for _ in 0..25 {
            let mut x = || Point::new(6.0 * rng(&mut seed) - 3.0, 6.0 * rng(&mut seed) - 3.0);
            let (x2, x3, x4) = (x(), x(), x());
            check_gradients::<2>(x2, &mut seed);
            check_gradients::<3>(x3, &mut seed);
            check_gradients::<4>(x4, &mut seed);
        }
    }

    #[test]
    fn gradients_hold_far_from_the_centres() {
        let mut seed = 42;
        for x in [Point::new(1.8, 30.0), Point::new(-25.0, 2.0), Point::new(40.0, -35.0)] {
            check_gradients::<2>(x, &mut seed);
        }
    }

    #[test]
    fn rule_order_is_set_of_phi_major() {
        // θ of rule (j1, j2) = (set 2 of φ, set 1 of p) is theta[3] in the FMU's numbering (k = 2),
        // and the basis there is the product of those two memberships.
        let mut f = Fuzzy::<2>::from_slices(&default_centres(2), &[1.0; 4]).unwrap();
        f.theta.as_mut_slice()[2] = 1.0;
        let x = Point::new(0.7, -0.4);
        let f_hat = f.evaluate(&x);
        let membership = |x: f64, c: f64| (-(x - c) * (x - c)).exp();
        let phi2 = membership(0.7, 1.0) / (membership(0.7, -1.0) + membership(0.7, 1.0));
        let p1 = membership(-0.4, -1.0) / (membership(-0.4, -1.0) + membership(-0.4, 1.0));
        assert!((f_hat - phi2 * p1).abs() < 1e-15, "{f_hat} vs {}", phi2 * p1);
        assert_eq!(f.theta[(0, 1)], 1.0, "row j2 = 1, column j1 = 2");
    }

    #[test]
    fn basis_is_normalised_where_the_plain_product_underflows() {
        let mut f = Fuzzy::<2>::from_slices(&default_centres(2), &[1.0; 4]).unwrap();
        // exp(−(30 ∓ 1)²) underflows to 0 in every rule: the naive ξ would be 0/0.
        assert_eq!((-(29.0f64).powi(2)).exp() * (-(29.0f64).powi(2)).exp(), 0.0);
        f.evaluate(&Point::new(30.0, 30.0));
        assert!((f.xi().sum() - 1.0).abs() < 1e-15 && f.xi().iter().all(|v| v.is_finite()));
        assert!((f.xi()[(1, 1)] - 1.0).abs() < 1e-12, "the rule nearest (30, 30) dominates");
    }

    #[test]
    fn default_centres_are_evenly_spaced() {
        assert_eq!(default_centres(2), vec![-1.0, 1.0, -1.0, 1.0]);
        assert_eq!(default_centres(3), vec![-1.0, 0.0, 1.0, -1.0, 0.0, 1.0]);
    }

    #[test]
    fn the_serialized_form_round_trips_and_refuses_other_lengths() {
        let mut seed = 7;
        let mut f = random_system::<3>(&mut seed);
        f.evaluate(&Point::new(0.3, -1.2));
        let w = FuzzyWire::from(f.clone());
        assert_eq!((w.m, w.theta.len(), w.c.len()), (3, 9, 6));
        assert_eq!(w.theta.as_slice(), f.theta.as_slice());
        assert_eq!(Fuzzy::<3>::try_from(w.clone()), Ok(f));
        assert!(Fuzzy::<2>::try_from(w.clone()).is_err(), "m = 3 is not a 2-set system");
        let short = FuzzyWire { sigma: w.sigma[..5].to_vec(), ..w };
        assert!(Fuzzy::<3>::try_from(short).unwrap_err().contains("5 widths"));
    }
}
