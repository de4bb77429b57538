//! Plant parameters (SPEC §5) and their validation.

use serde::{Deserialize, Serialize};

use super::{Aero, OMEGA_D_MAX, RUNAWAY_LIMIT};
use crate::params::{finite, ParamError};

/// Plant parameters with SPEC §5's defaults.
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

impl PlantParams {
    pub fn validate(&self) -> Result<(), ParamError> {
        self.aero.validate()?;
        finite("Ad", self.ad)?;
        finite("omega_d", self.omega_d)?;
        if self.omega_d.abs() > OMEGA_D_MAX {
            return Err(ParamError::new(
                "omega_d",
                format!(
                    "|{}| rad/s exceeds {OMEGA_D_MAX:e} rad/s: the disturbance could not be resolved by the integrator",
                    self.omega_d
                ),
            ));
        }
        finite("phi0", self.phi0)?;
        finite("p0", self.p0)?;
        for (name, v) in [("phi0", self.phi0), ("p0", self.p0)] {
            if v.abs() > RUNAWAY_LIMIT {
                return Err(ParamError::new(name, format!("|{v}| exceeds the runaway limit {RUNAWAY_LIMIT}")));
            }
        }
        Ok(())
    }
}
