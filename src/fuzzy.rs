//! Gaussian grid fuzzy approximator f̂(x) = θᵀξ(x) with two inputs and `m` sets per input (SPEC §2).
//!
//! Rules form the grid k = j1·m + j2 (set j1 of input 1, set j2 of input 2), product t-norm,
//! centre-average defuzzification. Because the rule base is a full grid, the normalised basis
//! factorises, ξk = ξ¹(j1)·ξ²(j2), with each factor a softmax of −((xi − cij)/σij)² computed
//! after subtracting its largest exponent: no underflow to 0/0 far from the centres.

use serde::{Deserialize, Serialize};

/// Number of inputs (φ, p).
pub const INPUTS: usize = 2;

/// Parameters θ, c, σ and the basis at the last evaluated point. Layout: `c[i·m + j]`, `sigma[i·m + j]`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Fuzzy {
    m: usize,
    pub theta: Vec<f64>,
    pub c: Vec<f64>,
    pub sigma: Vec<f64>,
    /// Per-input normalised memberships, `[i·m + j]`.
    marginal: Vec<f64>,
    /// Normalised rule strengths ξ.
    xi: Vec<f64>,
    f_hat: f64,
}

/// Evenly spaced centres on [−1, 1] for each input, `m` per input.
pub fn default_centres(m: usize) -> Vec<f64> {
    (0..INPUTS * m).map(|k| -1.0 + 2.0 * (k % m) as f64 / (m - 1) as f64).collect()
}

impl Fuzzy {
    /// θ = 0, centres `c` and widths `sigma` (length 2m each, `[i·m + j]`).
    pub fn new(m: usize, c: Vec<f64>, sigma: Vec<f64>) -> Self {
        assert!(m >= 2 && c.len() == INPUTS * m && sigma.len() == INPUTS * m);
        Self { m, theta: vec![0.0; m * m], c, sigma, marginal: vec![0.0; INPUTS * m], xi: vec![0.0; m * m], f_hat: 0.0 }
    }

    /// Evaluates ξ(x) and f̂(x) and keeps them for [`Self::xi`], [`Self::f_hat`] and the gradients.
    pub fn evaluate(&mut self, x: [f64; INPUTS]) -> f64 {
        let m = self.m;
        for (i, &xi) in x.iter().enumerate() {
            let range = i * m..(i + 1) * m;
            let mut top = f64::NEG_INFINITY;
            for k in range.clone() {
                let z = (xi - self.c[k]) / self.sigma[k];
                self.marginal[k] = -z * z;
                top = top.max(self.marginal[k]);
            }
            let mut sum = 0.0;
            for k in range.clone() {
                self.marginal[k] = (self.marginal[k] - top).exp();
                sum += self.marginal[k];
            }
            for k in range {
                self.marginal[k] /= sum;
            }
        }
        let mut f_hat = 0.0;
        for j1 in 0..m {
            for j2 in 0..m {
                let k = j1 * m + j2;
                self.xi[k] = self.marginal[j1] * self.marginal[m + j2];
                f_hat += self.theta[k] * self.xi[k];
            }
        }
        self.f_hat = f_hat;
        f_hat
    }

    /// ξ at the last evaluated point (= ∂f̂/∂θ).
    pub fn xi(&self) -> &[f64] {
        &self.xi
    }

    /// θ for updating, beside ξ at the last evaluated point.
    pub fn theta_and_xi(&mut self) -> (&mut [f64], &[f64]) {
        (&mut self.theta, &self.xi)
    }

    /// Σ_{k∈K_ij} ξk·(θk − f̂): the share of set j of input i in f̂'s sensitivity.
    fn rule_sum(&self, i: usize, j: usize) -> f64 {
        let m = self.m;
        (0..m)
            .map(|other| if i == 0 { j * m + other } else { other * m + j })
            .map(|k| self.xi[k] * (self.theta[k] - self.f_hat))
            .sum()
    }

    /// Writes ∂f̂/∂c_ij and ∂f̂/∂σ_ij at the last evaluated point `x` into `dc`, `dsigma` (length 2m).
    pub fn gradients(&self, x: [f64; INPUTS], dc: &mut [f64], dsigma: &mut [f64]) {
        let m = self.m;
        for i in 0..INPUTS {
            for j in 0..m {
                let k = i * m + j;
                let (d, s) = (x[i] - self.c[k], self.sigma[k]);
                let r = self.rule_sum(i, j);
                dc[k] = 2.0 * d / (s * s) * r;
                dsigma[k] = 2.0 * d * d / (s * s * s) * r;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A small deterministic generator (xorshift) so the test needs no dependency.
    fn rng(seed: &mut u64) -> f64 {
        *seed ^= *seed << 13;
        *seed ^= *seed >> 7;
        *seed ^= *seed << 17;
        (*seed >> 11) as f64 / (1u64 << 53) as f64
    }

    fn random_system(m: usize, seed: &mut u64) -> Fuzzy {
        let c = (0..2 * m).map(|_| 4.0 * rng(seed) - 2.0).collect();
        let sigma = (0..2 * m).map(|_| 0.3 + 2.0 * rng(seed)).collect();
        let mut f = Fuzzy::new(m, c, sigma);
        for t in f.theta.iter_mut() {
            *t = 10.0 * rng(seed) - 5.0;
        }
        f
    }

    fn check_gradients(m: usize, x: [f64; 2], seed: &mut u64) {
        let mut f = random_system(m, seed);
        f.evaluate(x);
        let (mut dc, mut ds) = (vec![0.0; 2 * m], vec![0.0; 2 * m]);
        f.gradients(x, &mut dc, &mut ds);
        let xi = f.xi().to_vec();
        let h = 1e-6;
        let central = |g: &mut Fuzzy, set: fn(&mut Fuzzy, usize, f64), k: usize| {
            let mut plus = g.clone();
            set(&mut plus, k, h);
            let mut minus = g.clone();
            set(&mut minus, k, -h);
            (plus.evaluate(x) - minus.evaluate(x)) / (2.0 * h)
        };
        let scale = |a: f64| 1e-6 * (1.0 + a.abs());
        for k in 0..m * m {
            let fd = central(&mut f, |g, k, d| g.theta[k] += d, k);
            assert!((fd - xi[k]).abs() < scale(fd), "theta[{k}] at {x:?}: fd {fd} vs {}", xi[k]);
        }
        for k in 0..2 * m {
            let fd = central(&mut f, |g, k, d| g.c[k] += d, k);
            assert!((fd - dc[k]).abs() < scale(fd), "c[{k}] at {x:?}: fd {fd} vs {}", dc[k]);
            let fd = central(&mut f, |g, k, d| g.sigma[k] += d, k);
            assert!((fd - ds[k]).abs() < scale(fd), "sigma[{k}] at {x:?}: fd {fd} vs {}", ds[k]);
        }
    }

    #[test]
    fn gradients_match_central_differences() {
        let mut seed = 0x9e37_79b9_7f4a_7c15;
        for m in [2, 3, 4] {
            for _ in 0..25 {
                let x = [6.0 * rng(&mut seed) - 3.0, 6.0 * rng(&mut seed) - 3.0];
                check_gradients(m, x, &mut seed);
            }
        }
    }

    #[test]
    fn gradients_hold_far_from_the_centres() {
        let mut seed = 42;
        for x in [[1.8, 30.0], [-25.0, 2.0], [40.0, -35.0]] {
            check_gradients(2, x, &mut seed);
        }
    }

    #[test]
    fn basis_is_normalised_where_the_plain_product_underflows() {
        let mut f = Fuzzy::new(2, default_centres(2), vec![1.0; 4]);
        // exp(−(30 ∓ 1)²) underflows to 0 in every rule: the naive ξ would be 0/0.
        assert_eq!((-(29.0f64).powi(2)).exp() * (-(29.0f64).powi(2)).exp(), 0.0);
        f.evaluate([30.0, 30.0]);
        let sum: f64 = f.xi().iter().sum();
        assert!((sum - 1.0).abs() < 1e-15 && f.xi().iter().all(|v| v.is_finite()));
        assert!((f.xi()[3] - 1.0).abs() < 1e-12, "the rule nearest (30, 30) dominates");
    }

    #[test]
    fn default_centres_are_evenly_spaced() {
        assert_eq!(default_centres(2), vec![-1.0, 1.0, -1.0, 1.0]);
        assert_eq!(default_centres(3), vec![-1.0, 0.0, 1.0, -1.0, 0.0, 1.0]);
    }
}
