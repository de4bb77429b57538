//! Actuator parameters (docs/model.md §9.2, §9.6): the struct, its declarations and their validation.

use serde::{Deserialize, Serialize};

use crate::params::{check_all, Declarations, Declared, Host, Param, ParamError, Rule};

/// Actuator parameters with docs/model.md §9.2's defaults.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ActuatorParams {
    /// Time constant τ of the first-order lag (s).
    pub tau: f64,
    /// Rate limit on |du/dt| of the applied roll acceleration (rad/s³).
    pub rate_max: f64,
    /// Position limit on |u|: the command is clipped to ±u_max (rad/s²).
    pub u_max: f64,
    /// Initial applied roll acceleration (rad/s²), |u0| ≤ u_max.
    pub u0: f64,
}

impl Default for ActuatorParams {
    fn default() -> Self {
        Self { tau: 0.02, rate_max: 80.0, u_max: 20.0, u0: 0.0 }
    }
}

/// Append-only (the FMU's value references follow the order, see [`crate::params`]).
impl<H: Host<ActuatorParams>> Declared<H> for ActuatorParams {
    const DECLARATIONS: Declarations<H> = &[&[
        Param::<H>::real(
            "tau",
            "Time constant of the first-order lag from the clipped command to the applied u",
            |h| h.params().tau,
            |h, v| h.params_mut().tau = v,
        )
        .unit("s")
        .rule(Rule::Positive)
        .tunable(),
        Param::<H>::real(
            "rate_max",
            "Rate limit on |du/dt| of the applied roll acceleration",
            |h| h.params().rate_max,
            |h, v| h.params_mut().rate_max = v,
        )
        .unit("rad/s3")
        .rule(Rule::Positive)
        .tunable(),
        Param::<H>::real(
            "u_max",
            "Position limit: the command is clipped to [-u_max, u_max] before the lag",
            |h| h.params().u_max,
            |h, v| h.params_mut().u_max = v,
        )
        .unit("rad/s2")
        .rule(Rule::Positive)
        .tunable(),
        Param::<H>::real(
            "u0",
            "Initial applied roll acceleration; must lie in [-u_max, u_max]",
            |h| h.params().u0,
            |h, v| h.params_mut().u0 = v,
        )
        .unit("rad/s2"),
    ]];
}

impl ActuatorParams {
    /// The declarations with the struct as its own host (CLI, sweep, docs).
    pub fn declarations() -> Declarations<Self> {
        <Self as Declared<Self>>::DECLARATIONS
    }

    /// Every declaration's rule, then |u0| ≤ u_max (a rule across parameters).
    pub fn validate(&self) -> Result<(), ParamError> {
        check_all(Self::declarations(), self)?;
        if self.u0.abs() > self.u_max {
            return Err(ParamError::new(
                "u0",
                format!("must lie in [-u_max, u_max] = [{}, {}] (got {})", -self.u_max, self.u_max, self.u0),
            ));
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rejected(change: impl FnOnce(&mut ActuatorParams)) -> String {
        let mut p = ActuatorParams::default();
        change(&mut p);
        p.validate().unwrap_err().name
    }

    #[test]
    fn defaults_are_valid_and_each_rule_names_its_parameter() {
        ActuatorParams::default().validate().unwrap();
        assert_eq!(rejected(|p| p.tau = 0.0), "tau");
        assert_eq!(rejected(|p| p.tau = f64::NAN), "tau");
        assert_eq!(rejected(|p| p.rate_max = -1.0), "rate_max");
        assert_eq!(rejected(|p| p.u_max = 0.0), "u_max");
        assert_eq!(rejected(|p| p.u0 = f64::INFINITY), "u0");
        assert_eq!(rejected(|p| p.u0 = 20.5), "u0");
        let edge = ActuatorParams { u0: -20.0, ..ActuatorParams::default() };
        edge.validate().expect("|u0| = u_max is admitted");
        assert_eq!(rejected(|p| (p.u_max, p.u0) = (5.0, 6.0)), "u0");
    }
}
