//! Plant parameters (docs/model.md §6.1): the struct, its declarations and their validation.

use serde::{Deserialize, Serialize};

use super::{Aero, OMEGA_D_MAX, RUNAWAY_LIMIT};
use crate::params::{check_all, Declarations, Declared, Host, Param, ParamError, Rule};

/// Plant parameters with docs/model.md §6.1's defaults.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PlantParams {
    pub aero: Aero,
    /// Disturbance amplitude Ad (rad/s²) in d(t) = Ad·cos(ωd·t) + d_ext.
    pub ad: f64,
    /// Disturbance frequency ωd (rad/s).
    pub omega_d: f64,
    /// Initial roll angle (rad).
    pub phi0: f64,
    /// Initial roll rate (rad/s).
    pub p0: f64,
}

impl Default for PlantParams {
    fn default() -> Self {
        Self { aero: Aero::default(), ad: 1.0, omega_d: 10.0, phi0: 0.2, p0: 0.05 }
    }
}

const RUNAWAY: Rule = Rule::Magnitude { max: RUNAWAY_LIMIT, reason: "the runaway limit" };

/// Append-only (the FMU's value references follow the order, see [`crate::params`]).
impl<H: Host<PlantParams>> Declared<H> for PlantParams {
    const DECLARATIONS: Declarations<H> = &[
        &crate::aero_params!(PlantParams, "", "", aero),
        &[
            Param::<H>::real(
                "Ad",
                "Amplitude of the disturbance Ad*cos(omega_d*t), a roll acceleration",
                |h| h.params().ad,
                |h, v| h.params_mut().ad = v,
            )
            .unit("rad/s2")
            .tunable(),
            Param::<H>::real(
                "omega_d",
                "Disturbance frequency",
                |h| h.params().omega_d,
                |h, v| h.params_mut().omega_d = v,
            )
            .unit("rad/s")
            .rule(Rule::Magnitude {
                max: OMEGA_D_MAX,
                reason: "the disturbance could not be resolved by the integrator",
            })
            .tunable(),
            Param::<H>::real("phi0", "Initial roll angle", |h| h.params().phi0, |h, v| h.params_mut().phi0 = v)
                .unit("rad")
                .rule(RUNAWAY),
            Param::<H>::real("p0", "Initial roll rate", |h| h.params().p0, |h, v| h.params_mut().p0 = v)
                .unit("rad/s")
                .rule(RUNAWAY),
        ],
    ];
}

impl PlantParams {
    /// The declarations with the struct as its own host (CLI, sweep, README).
    pub fn declarations() -> Declarations<Self> {
        <Self as Declared<Self>>::DECLARATIONS
    }

    pub fn validate(&self) -> Result<(), ParamError> {
        check_all(Self::declarations(), self)
    }
}
