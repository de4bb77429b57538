//! The plant's right-hand side as a plain function of (t, φ, p, u, d_ext), its exact Jacobian
//! and the admissible region, for the Model Exchange interface (docs/model.md §1.1, §1.4).

use nalgebra::SMatrix;

use super::{phase, table_slope, Aero, AeroParameter, Plant, RollCoefficients, RUNAWAY_LIMIT};
use crate::params::ParamError;

/// ∂(φ̇, ṗ)/∂(φ, p, u, d_ext): rows φ̇, ṗ; columns φ, p, u, d_ext.
pub type Jacobian = SMatrix<f64, 2, 4>;

/// ∂f/∂(α, a1…a5, C, D): column [`AeroParameter`] `as usize`.
pub type AeroPartials = [f64; 8];

impl Aero {
    /// The exact partial derivatives of f(φ, p) = C·(a1·φ + a2·p + a3·p³ + a4·φ²·p + a5·φ·p²) − D·p
    /// with respect to the aerodynamic parameters ([`AeroParameter`]), a the coefficients in
    /// effect ([`Aero::effective_a`]): in a_i C times its term, with `custom_coefficients` only; in
    /// α (per degree) C times the table's slope on α's segment ([`table_slope`]: at a row, the
    /// segment above it), without `custom_coefficients` only; in C the bracket; in D −p. `Err`
    /// names the invalid parameter (with `prefix`).
    pub fn f_partials(&self, prefix: &str, phi: f64, p: f64) -> Result<AeroPartials, ParamError> {
        let a = self.effective_a(prefix)?;
        let terms = [phi, p, p * p * p, phi * phi * p, phi * p * p];
        let dot = |c: &[f64; 5]| c.iter().zip(&terms).map(|(c, t)| c * t).sum::<f64>();
        let custom = self.custom_coefficients;
        let mut out = [0.0; 8];
        out[AeroParameter::Alpha as usize] = if custom { 0.0 } else { self.c * dot(&table_slope(self.alpha)) };
        for (i, t) in terms.iter().enumerate() {
            out[AeroParameter::A1 as usize + i] = if custom { self.c * t } else { 0.0 };
        }
        out[AeroParameter::C as usize] = dot(&a);
        out[AeroParameter::D as usize] = -p;
        Ok(out)
    }
}

impl RollCoefficients {
    /// ∂f/∂φ = −ω² + 2μ2·φ·p + b2·p².
    #[inline]
    pub fn df_dphi(&self, phi: f64, p: f64) -> f64 {
        -self.omega2 + 2.0 * self.mu2 * phi * p + self.b2 * p * p
    }

    /// ∂f/∂p = μ1 + 3b1·p² + μ2·φ² + 2b2·φ·p.
    #[inline]
    pub fn df_dp(&self, phi: f64, p: f64) -> f64 {
        self.mu1 + 3.0 * self.b1 * p * p + self.mu2 * phi * phi + 2.0 * self.b2 * phi * p
    }

    /// The exact Jacobian of (φ̇, ṗ) = (p, f(φ, p) + u + d(t) + d_ext) with respect to
    /// (φ, p, u, d_ext); it does not depend on t, u or d_ext.
    pub fn jacobian(&self, phi: f64, p: f64) -> Jacobian {
        Jacobian::new(
            0.0,
            1.0,
            0.0,
            0.0, //
            self.df_dphi(phi, p),
            self.df_dp(phi, p),
            1.0,
            1.0,
        )
    }

    /// The linearisation at the origin, ∂(φ̇, ṗ)/∂(φ, p) = [[0, 1], [−ω², μ1]].
    pub fn state_matrix_at_origin(&self) -> SMatrix<f64, 2, 2> {
        self.jacobian(0.0, 0.0).fixed_columns::<2>(0).into_owned()
    }

    /// The eigenvalues of [`Self::state_matrix_at_origin`], (μ1 ± √(μ1² − 4ω²))/2, as
    /// (re, im) pairs, the one with the non-negative imaginary part (or the larger real part) first.
    pub fn eigenvalues_at_origin(&self) -> [(f64, f64); 2] {
        let disc = self.mu1 * self.mu1 - 4.0 * self.omega2;
        if disc >= 0.0 {
            let r = disc.sqrt();
            [((self.mu1 + r) / 2.0, 0.0), ((self.mu1 - r) / 2.0, 0.0)]
        } else {
            let i = (-disc).sqrt() / 2.0;
            [(self.mu1 / 2.0, i), (self.mu1 / 2.0, -i)]
        }
    }
}

impl Plant {
    /// (φ̇, ṗ) at time `t` for the state (φ, p) and the inputs `u`, `d_ext` (docs/model.md §1.1).
    #[inline]
    pub fn derivatives(&self, t: f64, phi: f64, p: f64, u: f64, d_ext: f64) -> super::RollState {
        super::rates(&self.coefficients, phi, p, [u, self.disturbance(t), d_ext])
    }

    /// [`RollCoefficients::jacobian`] of this plant's coefficients.
    pub fn jacobian(&self, phi: f64, p: f64) -> Jacobian {
        self.coefficients.jacobian(phi, p)
    }

    /// ∂ṗ/∂t at time `t`, the state and inputs held: the disturbance's −Ad·ωd·sin(ωd·t) (φ̇ = p
    /// does not depend on t), with the phase reduced as in [`Plant::disturbance`].
    #[inline]
    pub fn time_partial(&self, t: f64) -> f64 {
        -self.ad * self.omega_d * phase(self.omega_d, t).sin()
    }

    /// ∂ṗ/∂(Ad, ωd) at time `t`: (cos(ωd·t), −Ad·t·sin(ωd·t)).
    #[inline]
    pub fn disturbance_partials(&self, t: f64) -> [f64; 2] {
        let (sin, cos) = phase(self.omega_d, t).sin_cos();
        [cos, -self.ad * t * sin]
    }
}

/// The admissible region's event indicators: `RUNAWAY_LIMIT − |φ|` and `RUNAWAY_LIMIT − |p|`,
/// positive inside, zero on the boundary, negative outside (NaN for a non-finite state).
pub fn admissible_indicators(phi: f64, p: f64) -> [f64; 2] {
    [RUNAWAY_LIMIT - phi.abs(), RUNAWAY_LIMIT - p.abs()]
}

/// Whether (φ, p) is finite and inside the admissible region (`|φ|, |p| ≤ RUNAWAY_LIMIT`).
pub fn admissible(phi: f64, p: f64) -> bool {
    admissible_indicators(phi, p).iter().all(|z| *z >= 0.0)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::plant::{PlantParams, TABLE};

    fn plant(alpha: f64) -> Plant {
        Plant::new(&PlantParams { aero: Aero { alpha, ..Aero::default() }, ..PlantParams::default() }).unwrap()
    }

    /// Central finite differences of `derivatives` in (φ, p, u, d_ext).
    fn finite_differences(pl: &Plant, t: f64, x: [f64; 4]) -> Jacobian {
        let mut j = Jacobian::zeros();
        for k in 0..4 {
            let h = 1e-6 * x[k].abs().max(1.0);
            let (mut hi, mut lo) = (x, x);
            hi[k] += h;
            lo[k] -= h;
            let d = (pl.derivatives(t, hi[0], hi[1], hi[2], hi[3]) - pl.derivatives(t, lo[0], lo[1], lo[2], lo[3]))
                / (2.0 * h);
            j.set_column(k, &d.fixed_rows::<2>(0));
        }
        j
    }

    #[test]
    fn derivatives_are_the_spec_right_hand_side() {
        let pl = plant(25.0);
        let (t, phi, p, u, d) = (0.7, 0.3, -0.4, 0.25, -0.1);
        let x = pl.derivatives(t, phi, p, u, d);
        assert_eq!(x[0], p);
        assert_eq!(x[1], pl.coefficients.f(phi, p) + u + pl.ad * crate::plant::phase(pl.omega_d, t).cos() + d);
        assert!((pl.disturbance(t) - pl.ad * (pl.omega_d * t).cos()).abs() < 1e-15);
    }

    #[test]
    fn jacobian_matches_finite_differences() {
        for alpha in [15.0, 21.5, 25.0] {
            let pl = plant(alpha);
            for x in [[0.0, 0.0, 0.0, 0.0], [0.3, -0.4, 1.0, 0.2], [1.8, 1.0, -3.0, 0.0], [-2.5, 7.0, 0.0, 5.0]] {
                let exact = pl.jacobian(x[0], x[1]);
                let fd = finite_differences(&pl, 1.3, x);
                let scale = exact.amax().max(1.0);
                assert!((exact - fd).amax() <= 1e-7 * scale, "alpha {alpha}, x {x:?}: {exact} vs {fd}");
            }
        }
    }

    /// f at (φ, p) for `aero` (NaN if its parameters are invalid).
    fn f_of(aero: &Aero, phi: f64, p: f64) -> f64 {
        aero.coefficients().map_or(f64::NAN, |k| k.f(phi, p))
    }

    #[test]
    fn aero_partials_match_finite_differences_off_the_table_rows() {
        let custom = Aero { custom_coefficients: true, a: [-0.03, 0.02, 0.05, -0.2, 0.4], ..Aero::default() };
        for aero in [Aero { alpha: 18.0, ..Aero::default() }, Aero { alpha: 23.7, ..Aero::default() }, custom] {
            for (phi, p) in [(0.3, -0.4), (1.8, 1.0), (-2.5, 7.0)] {
                let exact = aero.f_partials("", phi, p).unwrap();
                for (k, which) in AeroParameter::ALL.into_iter().enumerate() {
                    let at = |dx: f64| {
                        let mut a = aero.clone();
                        match which {
                            AeroParameter::Alpha => a.alpha += dx,
                            AeroParameter::C => a.c += dx,
                            AeroParameter::D => a.d += dx,
                            _ => a.a[k - 1] += dx,
                        }
                        f_of(&a, phi, p)
                    };
                    let h = 1e-6;
                    let fd = (at(h) - at(-h)) / (2.0 * h);
                    let scale = 1.0 + fd.abs() + f_of(&aero, phi, p).abs();
                    assert!(
                        (exact[k] - fd).abs() <= 1e-8 * scale,
                        "{aero:?} at ({phi}, {p}), {which:?}: {} vs {fd}",
                        exact[k]
                    );
                }
            }
        }
    }

    #[test]
    fn the_alpha_slope_is_the_segment_s_at_and_between_the_rows() {
        let slope = |lo: usize| -> [f64; 5] {
            std::array::from_fn(|i| (TABLE[lo + 1].1[i] - TABLE[lo].1[i]) / (TABLE[lo + 1].0 - TABLE[lo].0))
        };
        assert_eq!(table_slope(15.0), slope(0));
        assert_eq!(table_slope(20.0), slope(0));
        assert_eq!(table_slope(21.5), slope(1), "at a row: the segment above it");
        assert_eq!(table_slope(25.0), slope(1), "at the top row: the last segment");
        // At the top row, the one-sided difference from below.
        let aero = Aero::default();
        let (phi, p) = (0.4, -0.3);
        let h = 1e-6;
        let fd = (f_of(&aero, phi, p) - f_of(&Aero { alpha: 25.0 - h, ..aero.clone() }, phi, p)) / h;
        let exact = aero.f_partials("", phi, p).unwrap()[AeroParameter::Alpha as usize];
        assert!((exact - fd).abs() <= 1e-8 * (1.0 + fd.abs()), "{exact} vs {fd}");
        assert_eq!(Aero { alpha: 30.0, ..aero.clone() }.f_partials("model_", phi, p).unwrap_err().name, "model_alpha");
    }

    #[test]
    fn time_and_disturbance_partials_match_finite_differences() {
        let pl = plant(25.0);
        let (phi, p, u, d) = (0.3, -0.4, 0.25, -0.1);
        for t in [0.0, 0.37, 12.5, 1.7e3] {
            let h = 1e-7;
            let pdot = |pl: &Plant, t: f64| pl.derivatives(t, phi, p, u, d)[1];
            let fd_t = (pdot(&pl, t + h) - pdot(&pl, t - h)) / (2.0 * h);
            assert!(
                (pl.time_partial(t) - fd_t).abs() <= 1e-6 * (1.0 + fd_t.abs()),
                "t {t}: {} vs {fd_t}",
                pl.time_partial(t)
            );
            let [d_ad, d_omega] = pl.disturbance_partials(t);
            let with = |ad: f64, omega_d: f64| Plant { ad, omega_d, ..pl.clone() };
            let fd_ad = (pdot(&with(pl.ad + h, pl.omega_d), t) - pdot(&with(pl.ad - h, pl.omega_d), t)) / (2.0 * h);
            let fd_omega = (pdot(&with(pl.ad, pl.omega_d + h), t) - pdot(&with(pl.ad, pl.omega_d - h), t)) / (2.0 * h);
            assert!((d_ad - fd_ad).abs() <= 1e-6 * (1.0 + fd_ad.abs()), "t {t}: {d_ad} vs {fd_ad}");
            assert!((d_omega - fd_omega).abs() <= 1e-6 * (1.0 + fd_omega.abs() + t), "t {t}: {d_omega} vs {fd_omega}");
        }
        assert_eq!(pl.time_partial(0.0), 0.0);
    }

    #[test]
    fn eigenvalues_at_origin_are_the_analytic_ones() {
        for alpha in [15.0, 21.5, 25.0] {
            let pl = plant(alpha);
            let a1 = crate::plant::table_coefficients(alpha).unwrap()[0];
            let a2 = crate::plant::table_coefficients(alpha).unwrap()[1];
            let (c, d) = (0.354, 0.001);
            let (omega2, mu1) = (-c * a1, c * a2 - d);
            let a = pl.coefficients.state_matrix_at_origin();
            assert_eq!(a, SMatrix::<f64, 2, 2>::new(0.0, 1.0, -omega2, mu1));
            // (μ1 ± √(μ1² − 4ω²))/2: complex for all three rows (ω² ≫ μ1²).
            let disc = mu1 * mu1 - 4.0 * omega2;
            assert!(disc < 0.0);
            let expected = [(mu1 / 2.0, (-disc).sqrt() / 2.0), (mu1 / 2.0, -(-disc).sqrt() / 2.0)];
            let ours = pl.coefficients.eigenvalues_at_origin();
            let numeric = a.complex_eigenvalues();
            for (k, (re, im)) in expected.into_iter().enumerate() {
                assert!((ours[k].0 - re).abs() < 1e-15 && (ours[k].1 - im).abs() < 1e-15, "alpha {alpha}");
                assert!(
                    numeric.iter().any(|z| (z.re - re).abs() < 1e-12 && (z.im - im).abs() < 1e-12),
                    "alpha {alpha}: {numeric} lacks {re} + {im}i"
                );
            }
            // Stability of the origin as in docs/model.md §1.5's table: stable at 15 deg, unstable at 21.5 and 25.
            assert_eq!(mu1 < 0.0, alpha == 15.0, "alpha {alpha}: mu1 = {mu1}");
        }
    }

    #[test]
    fn admissible_region() {
        assert!(admissible(0.0, 0.0));
        assert!(admissible(RUNAWAY_LIMIT, -RUNAWAY_LIMIT));
        assert!(!admissible(RUNAWAY_LIMIT * 1.0001, 0.0));
        assert!(!admissible(0.0, f64::NAN));
        assert!(!admissible(f64::INFINITY, 0.0));
        assert_eq!(admissible_indicators(3.0, -4.0), [RUNAWAY_LIMIT - 3.0, RUNAWAY_LIMIT - 4.0]);
    }
}
