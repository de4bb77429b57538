//! `WingRockActuator`: the roll-control actuator of docs/model.md §9 as an FMU model, between the
//! controller's `u` (its input `u_cmd`) and the plant's `u` (its output `u`).

use fmi_layer::{Model, ModelExchange, ModelExchangeFns, Variable, Verdict};
use serde::{Deserialize, Serialize};
use wingrock::params::{Declarations, Declared, Host};
use wingrock::{Actuator, ActuatorParams};

use crate::{table, table_len};

/// Parameters and the input as set by the master; the actuator itself exists from initialization
/// on. The outputs are computed when read, from the state and the input.
#[derive(Clone, Debug, Default, Serialize, Deserialize)]
pub struct ActuatorFmu {
    params: ActuatorParams,
    /// The command, held over a step (the controller's output is held between its samples).
    u_cmd: f64,
    actuator: Option<Actuator>,
}

impl ActuatorFmu {
    /// The applied u: the state, or `u0` before initialization.
    #[inline]
    fn u(&self) -> f64 {
        self.actuator.as_ref().map_or(self.params.u0, |a| a.u)
    }

    /// `what` of the actuator, or before initialization of the one the parameters would build
    /// (`Err` naming the parameter if they are invalid).
    fn with_actuator<R>(&self, what: impl FnOnce(&Actuator) -> R) -> Result<R, String> {
        match &self.actuator {
            Some(a) => Ok(what(a)),
            None => Actuator::new(&self.params).map(|a| what(&a)).map_err(|e| e.to_string()),
        }
    }

    /// der(u) = clamp((sat(u_cmd) − u)/tau, ±rate_max); NaN (refused by the get) before
    /// initialization with invalid parameters.
    fn der_u(&self) -> f64 {
        let u_cmd = self.u_cmd;
        self.with_actuator(|a| a.derivative(a.u, u_cmd)).unwrap_or(f64::NAN)
    }

    /// ∂der(u)/∂ each of `knowns` (value references), into `out`: against u and u_cmd the
    /// core's [`Actuator::jacobian`], against tau, rate_max and u_max its
    /// [`Actuator::parameter_jacobian`], exact off the kinks, the linear side's at a kink (§9.3);
    /// against u0, before initialization (where it is the state), the one against u, and 0 after.
    fn jacobian(&self, knowns: &[u32], out: &mut [f64]) -> fmi_layer::ModelResult {
        let u_cmd = self.u_cmd;
        let before_initialization = self.actuator.is_none();
        let (j, p) = self.with_actuator(|a| (a.jacobian(a.u, u_cmd), a.parameter_jacobian(a.u, u_cmd)))?;
        for (o, &vr) in out.iter_mut().zip(knowns) {
            *o = match vr {
                VR_U => j.d_u,
                VR_U_CMD => j.d_u_cmd,
                _ => match crate::real_name::<Self>(vr) {
                    Some("tau") => p.d_tau,
                    Some("rate_max") => p.d_rate_max,
                    Some("u_max") => p.d_u_max,
                    Some("u0") if before_initialization => j.d_u,
                    Some("u0") => 0.0,
                    _ => return Err(format!("vr {vr} is not a known of der(u)").into()),
                },
            };
            if !o.is_finite() {
                return Err(format!("the partial derivative {o} is not finite (tau = {})", self.params.tau).into());
            }
        }
        Ok(())
    }
}

type V = Variable<ActuatorFmu>;

const VR_U: u32 = 0;
const VR_DER_U: u32 = 1;
const VR_U_CMD: u32 = 10;

/// Every parameter acts on der(u) (§9.1): u0 through the state, the others directly.
const DER_U_INITIAL: [&str; 4] = ["tau", "rate_max", "u_max", "u0"];

/// The independent variable (value reference 5), the output u (0, the continuous state), its
/// derivative (1), the input u_cmd (10).
const SIGNALS: &[V] = &[
    V::time("time", crate::VR_TIME, "Simulation time"),
    V::real("u", VR_U, "Applied roll acceleration, the plant's input u (the actuator's continuous state)", |m| m.u())
        .output()
        .unit("rad/s2")
        .state(|m, v| m.actuator.iter_mut().for_each(|a| a.u = v))
        .depends_on(&[VR_U])
        .partials(|m, _, knowns, d| {
            // 1 against itself, and before initialization against u0, which it is then.
            for (o, &vr) in d.iter_mut().zip(knowns) {
                *o = match vr {
                    VR_U => 1.0,
                    _ if crate::real_name::<ActuatorFmu>(vr) == Some("u0") => m.actuator.is_none() as u8 as f64,
                    _ => return Err(format!("vr {vr} is not a known of u").into()),
                };
            }
            Ok(())
        })
        .initial_depends_on(&["u0"]),
    V::real("u_cmd", VR_U_CMD, "Commanded roll acceleration (the controller's u), held over the step", |m| m.u_cmd)
        .set_real(|m, v| m.u_cmd = v)
        .input()
        .unit("rad/s2"),
    V::real(
        "der(u)",
        VR_DER_U,
        "Rate of the applied u: clamp((sat(u_cmd) - u)/tau, -rate_max, rate_max), sat clipping to +-u_max",
        |m| m.der_u(),
    )
    .derivative_of(VR_U)
    .unit("rad/s3")
    .depends_on(&[VR_U, VR_U_CMD])
    .partials(|m, _, knowns, d| m.jacobian(knowns, d))
    .initial_depends_on(&DER_U_INITIAL),
];

/// Parameters: value reference 20 + position in `ActuatorParams`' declarations (append-only).
const PARAMETERS: Declarations<ActuatorFmu> = <ActuatorParams as Declared<ActuatorFmu>>::DECLARATIONS;

const VARIABLES: [V; table_len(&[SIGNALS], PARAMETERS)] = table(&[SIGNALS], PARAMETERS, 20);

impl Host<ActuatorParams> for ActuatorFmu {
    fn params(&self) -> &ActuatorParams {
        &self.params
    }
    fn params_mut(&mut self) -> &mut ActuatorParams {
        &mut self.params
    }
}

impl Model for ActuatorFmu {
    const MODEL_IDENTIFIER: &'static str = "WingRockActuator";
    const MODEL_NAME: &'static str = "WingRockActuator";
    /// Ends with the fingerprint of the model description (checked by a test).
    const GUID: fmi_layer::Guid = fmi_layer::Guid::Fingerprinted("6f1c2a4e-9b3d-4e57-8a23");
    const DESCRIPTION: &'static str = "Roll-control actuator: first-order lag with rate and position limits, \
                                       u' = clamp((sat(u_cmd) - u)/tau, -rate_max, rate_max)";
    const VARIABLES: &'static [Variable<Self>] = &VARIABLES;
    const UNITS: &'static [fmi_layer::Unit] = crate::units::ACTUATOR_UNITS;
    const ENUMERATIONS: &'static [fmi_layer::EnumerationType] = &[];
    const DEFAULT_EXPERIMENT: fmi_layer::DefaultExperiment = crate::DEFAULT_EXPERIMENT;
    const GENERATION_TOOL: &'static str = crate::GENERATION_TOOL;
    const ABOUT: fmi_layer::About = crate::ABOUT;

    fn initialize(&mut self, _start_time: f64) -> fmi_layer::ModelResult {
        self.actuator = Some(Actuator::new(&self.params).map_err(|e| e.to_string())?);
        Ok(())
    }

    /// `tau`, `rate_max` and `u_max` act from the next step (or, in Model Exchange, at once).
    fn retune(&mut self) -> fmi_layer::ModelResult {
        let a = self.actuator.as_mut().ok_or("actuator not initialized")?;
        a.retune(&self.params).map_err(|e| e.to_string().into())
    }

    fn restored(&mut self, initialized: bool) -> fmi_layer::ModelResult {
        crate::check_restored(&self.actuator, initialized, "actuator", |a| a.check_restored(&self.params))?;
        if !self.u_cmd.is_finite() {
            return Err(format!("the input u_cmd = {} is not finite", self.u_cmd).into());
        }
        Ok(())
    }

    /// The outputs are computed when read.
    fn update_outputs(&mut self, _time: f64) -> fmi_layer::ModelResult {
        Ok(())
    }

    /// The exact solution over the step with u_cmd held ([`Actuator::step`], docs/model.md §9.4):
    /// every step of finite inputs succeeds.
    fn do_step(&mut self, _time: f64, step: f64) -> Verdict {
        match self.actuator.as_mut() {
            Some(a) => {
                a.step(step, self.u_cmd);
                Verdict::Continue
            }
            None => Verdict::Error("actuator not initialized".into()),
        }
    }

    const PROVIDES_DIRECTIONAL_DERIVATIVE: bool = true;
    const MODEL_EXCHANGE: Option<ModelExchangeFns<Self>> = Some(ModelExchangeFns::of());
}

/// The state u (any finite value: one beyond u_max returns inside by the dynamics), no event
/// indicators and no time events: the right-hand side is continuous, its kinks need no event
/// (docs/model.md §9.3).
impl ModelExchange for ActuatorFmu {
    const NUMBER_OF_EVENT_INDICATORS: usize = 0;

    /// Nothing beyond the co-simulation parameters.
    fn initialize_model_exchange(&mut self) -> fmi_layer::ModelResult {
        Ok(())
    }

    /// Any finite state (checked by the layer).
    fn check_states(&self, _x: &[f64]) -> fmi_layer::ModelResult {
        Ok(())
    }

    fn next_event_time(&self) -> Option<f64> {
        None
    }

    fn get_event_indicators(&mut self, _time: f64, _z: &mut [f64]) -> fmi_layer::ModelResult {
        Ok(()) // none
    }

    fn event_update(&mut self, _time: f64) -> Verdict {
        Verdict::Continue
    }

    fn completed_integrator_step(&mut self, _time: f64) -> Verdict {
        Verdict::Continue
    }
}

// What fmu-build ships beside the library, at the end (the code above keeps the line numbers its
// panic messages carry) and only with the feature `packaging` (so the library stays the same).
#[cfg(feature = "packaging")]
pub(crate) mod shipped;
