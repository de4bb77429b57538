//! Controller parameters (docs/model.md §2, §6.2) and their validation.

use serde::{Deserialize, Serialize};
use std::{fmt, str::FromStr};

use crate::fuzzy::{default_centres, INPUTS, SETS};
use crate::params::{check_all, Declarations, Declared, Host, Item, Param, ParamError, Rule};
use crate::plant::Aero;

/// Which control law runs (the FMU's `Algorithm` enumeration, items numbered from 1).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum Algorithm {
    /// Moving-fuzzy SMC: θ, centres and widths adapt, adaptive PI reaching term.
    Mfsmc = 1,
    /// Adaptive fuzzy SMC with fixed membership functions and a saturated switching term.
    Afsmc = 2,
    /// Classical SMC with the true model and a saturated switching term.
    Smc = 3,
}

impl Algorithm {
    pub const ALL: [Algorithm; 3] = [Algorithm::Mfsmc, Algorithm::Afsmc, Algorithm::Smc];

    /// The items of the `algorithm` parameter, in [`Self::ALL`]'s order.
    pub const ITEMS: &'static [Item] = &[
        Item { name: "mfsmc", value: 1, description: "Moving-fuzzy SMC (adapted theta, centres, widths; adaptive PI)" },
        Item { name: "afsmc", value: 2, description: "Adaptive fuzzy SMC with fixed membership functions" },
        Item { name: "smc", value: 3, description: "Classical SMC with the true model" },
    ];

    pub fn name(self) -> &'static str {
        Self::ITEMS[self as usize - 1].name
    }

    /// The algorithm with FMI enumeration value `value` (1, 2, 3).
    pub fn from_value(value: i32) -> Option<Self> {
        Self::ALL.into_iter().find(|a| *a as i32 == value)
    }
}

impl fmt::Display for Algorithm {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for Algorithm {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        Self::ALL
            .into_iter()
            .find(|a| a.name() == s)
            .ok_or_else(|| format!("unknown algorithm `{s}` (expected mfsmc, afsmc or smc)"))
    }
}

/// All controller parameters with docs/model.md §2.8's defaults. Names follow the FMU variables.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ControllerParams {
    pub algorithm: Algorithm,
    /// Sliding surface s = k1·e2 + k2·e1.
    pub k1: f64,
    pub k2: f64,
    /// Adaptation gains of θ, centres, widths and the PI gains.
    pub gamma_f: f64,
    pub gamma_c: f64,
    pub gamma_sigma: f64,
    pub gamma_pi: f64,
    /// Projection bounds: ‖θ‖ ≤ M_f, |c| ≤ M_c, σ in [sigma_min, sigma_max].
    pub m_f: f64,
    pub m_c: f64,
    pub sigma_min: f64,
    pub sigma_max: f64,
    /// Gaussian sets per input (m ≥ 2; m² rules).
    pub sets: usize,
    /// Initial centres and widths, `[i·m + j]` for set j of input i (i = 0: φ, i = 1: p).
    pub c0: Vec<f64>,
    pub sigma0: Vec<f64>,
    /// Initial PI gains.
    pub kp0: f64,
    pub ki0: f64,
    /// Switching term (K·s + η·sat(s/Φ))/k1 of `smc` and `afsmc`; Φ = 0 is the pure sign.
    pub k_gain: f64,
    pub eta: f64,
    pub phi_boundary: f64,
    /// Actuator limit |u| ≤ u_max (rad/s²); 0 = none.
    pub u_max: f64,
    /// The "true model" `smc` cancels.
    pub model: Aero,
    /// Use the reference inputs instead of φd = A·sin(Ω·t + ψ).
    pub external_reference: bool,
    pub ref_amplitude: f64,
    pub ref_omega: f64,
    pub ref_phase: f64,
}

impl Default for ControllerParams {
    fn default() -> Self {
        Self::with_sets(2)
    }
}

impl ControllerParams {
    /// Defaults with `m` sets per input: centres evenly spaced on [−1, 1], widths 1.
    pub fn with_sets(m: usize) -> Self {
        Self {
            algorithm: Algorithm::Mfsmc,
            k1: 1.0,
            k2: 60.0,
            gamma_f: 10.0,
            gamma_c: 0.5,
            gamma_sigma: 0.5,
            gamma_pi: 0.3,
            m_f: 10.0,
            m_c: 5.0,
            sigma_min: 0.05,
            sigma_max: 10.0,
            sets: m,
            c0: default_centres(m.max(2)),
            sigma0: vec![1.0; INPUTS * m.max(2)],
            kp0: 0.0,
            ki0: 0.0,
            k_gain: 20.0,
            eta: 1.5,
            phi_boundary: 0.05,
            u_max: 0.0,
            model: Aero::default(),
            external_reference: false,
            ref_amplitude: 1.0,
            ref_omega: 1.0,
            ref_phase: 0.0,
        }
    }

    /// The declarations with the struct as its own host (CLI, sweep, README).
    pub fn declarations() -> Declarations<Self> {
        <Self as Declared<Self>>::DECLARATIONS
    }

    /// The shapes, every declaration's rule, then the cross-parameter rules.
    pub fn validate(&self) -> Result<(), ParamError> {
        if !SETS.contains(&self.sets) {
            let (lo, hi) = (SETS.start(), SETS.end());
            return Err(ParamError::new(
                "sets",
                format!("supported are {lo} to {hi} sets per input (got {})", self.sets),
            ));
        }
        let n = INPUTS * self.sets;
        for (name, v) in [("c0", &self.c0), ("sigma0", &self.sigma0)] {
            if v.len() != n {
                return Err(ParamError::new(
                    name,
                    format!("needs {n} values (2 inputs x {} sets), got {}", self.sets, v.len()),
                ));
            }
        }
        check_all(Self::declarations(), self)?;
        if self.sigma_min >= self.sigma_max {
            return Err(ParamError::new(
                "sigma_min",
                format!("must be below sigma_max (got {} >= {})", self.sigma_min, self.sigma_max),
            ));
        }
        for k in 0..n {
            let name = |base: &str| format!("{base}[{},{}]", k / self.sets + 1, k % self.sets + 1);
            let (c, s) = (self.c0[k], self.sigma0[k]);
            if c.abs() > self.m_c {
                return Err(ParamError::new(name("c0"), format!("must satisfy |c| <= M_c = {} (got {c})", self.m_c)));
            }
            if !(self.sigma_min..=self.sigma_max).contains(&s) {
                return Err(ParamError::new(
                    name("sigma0"),
                    format!("must lie in [sigma_min, sigma_max] = [{}, {}] (got {s})", self.sigma_min, self.sigma_max),
                ));
            }
        }
        Ok(())
    }
}

/// A Real controller parameter at `host.params().<field>`.
macro_rules! real {
    ($name:literal, $desc:literal, $field:ident) => {
        Param::<H>::real($name, $desc, |h| h.params().$field, |h, v| h.params_mut().$field = v)
    };
}

/// Append-only (the FMU's value references follow the order, see [`crate::params`]).
impl<H: Host<ControllerParams>> Declared<H> for ControllerParams {
    const DECLARATIONS: Declarations<H> = &[
        &[
            Param::<H>::choice(
                "algorithm",
                "Control law",
                "Algorithm",
                Algorithm::ITEMS,
                |h| h.params().algorithm as i32,
                |h, v| {
                    if let Some(a) = Algorithm::from_value(v) {
                        h.params_mut().algorithm = a
                    }
                },
            ),
            real!("k1", "Surface gain on e2 (k1 > 0)", k1).rule(Rule::Positive).tunable(),
            real!("k2", "Surface gain on e1 (k2 > 0)", k2).unit("1/s").rule(Rule::Positive).tunable(),
            real!("gamma_f", "Adaptation gain of theta", gamma_f).rule(Rule::NonNegative).tunable(),
            real!("gamma_c", "Adaptation gain of the centres", gamma_c).rule(Rule::NonNegative).tunable(),
            real!("gamma_sigma", "Adaptation gain of the widths", gamma_sigma).rule(Rule::NonNegative).tunable(),
            real!("gamma_pi", "Adaptation gain of kp and ki", gamma_pi).rule(Rule::NonNegative).tunable(),
            real!("M_f", "Projection bound on the norm of theta", m_f).unit("rad/s2").rule(Rule::Positive),
            real!("M_c", "Projection bound on the centres", m_c).rule(Rule::Positive),
            real!("sigma_min", "Lower bound of the widths", sigma_min).rule(Rule::Positive),
            real!("sigma_max", "Upper bound of the widths", sigma_max).rule(Rule::Positive),
        ],
        &crate::grid_group!(ControllerParams, "c0", "Initial centre", Rule::Finite, c0),
        &crate::grid_group!(ControllerParams, "sigma0", "Initial width", Rule::Positive, sigma0),
        &[
            real!("kp0", "Initial kp", kp0).unit("1/s"),
            real!("ki0", "Initial ki", ki0).unit("1/s2"),
            real!("K", "Linear reaching gain of smc and afsmc", k_gain).unit("1/s").rule(Rule::NonNegative).tunable(),
            real!("eta", "Switching gain of smc and afsmc", eta).unit("rad/s2").rule(Rule::NonNegative).tunable(),
            real!("Phi", "Boundary layer of sat(s/Phi); 0 = sign(s)", phi_boundary)
                .unit("rad/s")
                .rule(Rule::NonNegative)
                .tunable(),
            real!("u_max", "Actuator limit on |u|; 0 = none", u_max).unit("rad/s2").rule(Rule::NonNegative).tunable(),
            Param::<H>::boolean(
                "external_reference",
                "Track phi_ref, p_ref, pdot_ref instead of the internal sine",
                |h| h.params().external_reference,
                |h, v| h.params_mut().external_reference = v,
            ),
            real!("ref_amplitude", "Internal reference amplitude A of A*sin(Omega*t + psi)", ref_amplitude)
                .unit("rad")
                .tunable(),
            real!("ref_omega", "Internal reference frequency Omega", ref_omega).unit("rad/s").tunable(),
            real!("ref_phase", "Internal reference phase psi", ref_phase).unit("rad").tunable(),
        ],
        &crate::aero_params!(ControllerParams, "model_", "smc model: ", model),
    ];
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rejected(change: impl FnOnce(&mut ControllerParams)) -> String {
        let mut p = ControllerParams::default();
        change(&mut p);
        p.validate().expect_err("should be rejected").name
    }

    #[test]
    fn defaults_are_valid() {
        ControllerParams::default().validate().unwrap();
        ControllerParams::with_sets(5).validate().unwrap();
    }

    #[test]
    fn each_rule_names_its_parameter() {
        assert_eq!(rejected(|p| p.k1 = 0.0), "k1");
        assert_eq!(rejected(|p| p.k2 = -1.0), "k2");
        assert_eq!(rejected(|p| p.gamma_f = -0.1), "gamma_f");
        assert_eq!(rejected(|p| p.gamma_c = f64::NAN), "gamma_c");
        assert_eq!(rejected(|p| p.gamma_sigma = -1.0), "gamma_sigma");
        assert_eq!(rejected(|p| p.gamma_pi = f64::INFINITY), "gamma_pi");
        assert_eq!(rejected(|p| p.m_f = 0.0), "M_f");
        assert_eq!(rejected(|p| p.m_c = -2.0), "M_c");
        assert_eq!(rejected(|p| p.sigma_min = 0.0), "sigma_min");
        assert_eq!(rejected(|p| p.sigma_min = 20.0), "sigma_min");
        assert_eq!(rejected(|p| p.sigma_max = f64::NAN), "sigma_max");
        assert_eq!(rejected(|p| p.sets = 1), "sets");
        assert_eq!(
            rejected(|p| {
                p.c0.pop();
            }),
            "c0"
        );
        assert_eq!(rejected(|p| p.c0[3] = 7.0), "c0[2,2]");
        assert_eq!(rejected(|p| p.sigma0[1] = 0.0), "sigma0[1,2]");
        assert_eq!(rejected(|p| p.sigma0[2] = -1.0), "sigma0[2,1]");
        assert_eq!(rejected(|p| p.k_gain = -1.0), "K");
        assert_eq!(rejected(|p| p.eta = -1.0), "eta");
        assert_eq!(rejected(|p| p.phi_boundary = -0.1), "Phi");
        assert_eq!(rejected(|p| p.u_max = -5.0), "u_max");
        assert_eq!(rejected(|p| p.kp0 = f64::NAN), "kp0");
        assert_eq!(rejected(|p| p.ref_omega = f64::NEG_INFINITY), "ref_omega");
        assert_eq!(
            rejected(|p| {
                p.algorithm = Algorithm::Smc;
                p.model.alpha = 40.0
            }),
            "model_alpha"
        );
        assert_eq!(rejected(|p| p.model.alpha = 40.0), "model_alpha");
        assert_eq!(
            rejected(|p| {
                p.model.custom_coefficients = true;
                p.model.a[2] = f64::NAN
            }),
            "model_a3"
        );
    }

    #[test]
    fn algorithm_names_round_trip() {
        for a in Algorithm::ALL {
            assert_eq!(a.name().parse::<Algorithm>().unwrap(), a);
            assert_eq!(Algorithm::from_value(a as i32), Some(a));
        }
        assert!("sign".parse::<Algorithm>().is_err());
        assert_eq!(Algorithm::from_value(0), None);
    }
}
