//! `WingRockPlant`: the roll dynamics of SPEC §1 as an FMU model.

use fmi2_export::{Model, Variable};
use serde::{Deserialize, Serialize};
use wingrock::params::{Declarations, Declared, Host};
use wingrock::{Input, Plant, PlantParams};

use crate::{table, table_len};

/// Parameters and inputs as set by the master; the plant itself exists from initialization on.
#[derive(Clone, Debug, Default, Serialize, Deserialize)]
pub struct PlantFmu {
    params: PlantParams,
    /// Inputs; their rates come from fmi2SetRealInputDerivatives and last one step.
    u: Input,
    d_ext: Input,
    plant: Option<Plant>,
    f: f64,
}

impl PlantFmu {
    fn phi(&self) -> f64 {
        self.plant.as_ref().map_or(self.params.phi0, |p| p.phi)
    }
    fn p(&self) -> f64 {
        self.plant.as_ref().map_or(self.params.p0, |p| p.p)
    }
}

type V = Variable<PlantFmu>;

const VR_U: u32 = 10;
const VR_D_EXT: u32 = 11;

/// Outputs (value references 0–2) and inputs (10–11).
const SIGNALS: &[V] = &[
    V::real("phi", 0, "Roll angle", |m| m.phi()).output().unit("rad"),
    V::real("p", 1, "Roll rate", |m| m.p()).output().unit("rad/s"),
    V::real("f", 2, "True roll moment f(phi, p) without control and disturbance", |m| m.f).output().unit("rad/s2"),
    V::real("u", VR_U, "Control input (roll acceleration); held over the step, or extrapolated with its fmi2SetRealInputDerivatives rate", |m| m.u.value)
        .set_real(|m, v| m.u.value = v)
        .input()
        .unit("rad/s2"),
    V::real("d_ext", VR_D_EXT, "External disturbance added to Ad*cos(omega_d*t); held or extrapolated like u", |m| m.d_ext.value)
        .set_real(|m, v| m.d_ext.value = v)
        .input()
        .unit("rad/s2"),
];

/// Parameters: value reference 20 + position in `PlantParams`' declarations (append-only).
const PARAMETERS: Declarations<PlantFmu> = <PlantParams as Declared<PlantFmu>>::DECLARATIONS;

const VARIABLES: [V; table_len(&[SIGNALS], PARAMETERS)] = table(&[SIGNALS], PARAMETERS, 20);

impl Host<PlantParams> for PlantFmu {
    fn params(&self) -> &PlantParams {
        &self.params
    }
    fn params_mut(&mut self) -> &mut PlantParams {
        &mut self.params
    }
}

impl Model for PlantFmu {
    const MODEL_IDENTIFIER: &'static str = "WingRockPlant";
    const MODEL_NAME: &'static str = "WingRockPlant";
    /// Ends with the fingerprint of the model description (checked by a test).
    const GUID: fmi2_export::Guid = fmi2_export::Guid::Fingerprinted("6f1c2a4e-9b3d-4e57-8a21");
    const DESCRIPTION: &'static str =
        "Nayfeh-Elzebda wing-rock roll dynamics: phi' = p, p' = f(phi, p) + u + Ad*cos(omega_d*t) + d_ext";
    const VARIABLES: &'static [Variable<Self>] = &VARIABLES;
    const UNITS: &'static [fmi2_export::Unit] = crate::units::UNITS;
    const ENUMERATIONS: &'static [fmi2_export::EnumerationType] = &[];
    const DEFAULT_EXPERIMENT: fmi2_export::DefaultExperiment = crate::DEFAULT_EXPERIMENT;
    const GENERATION_TOOL: &'static str = crate::GENERATION_TOOL;

    fn initialize(&mut self, _start_time: f64) -> Result<(), String> {
        self.plant = Some(Plant::new(&self.params).map_err(|e| e.to_string())?);
        Ok(())
    }

    fn restored(&mut self, initialized: bool) -> Result<(), String> {
        match (&self.plant, initialized) {
            (Some(plant), true) => plant.check_restored(&self.params)?,
            (None, false) => {}
            (plant, _) => {
                return Err(format!(
                    "the plant is {} but the state was taken {} initialization",
                    if plant.is_some() { "built" } else { "missing" },
                    if initialized { "after" } else { "before" }
                ))
            }
        }
        for (name, rate) in [("u", self.u.rate), ("d_ext", self.d_ext.rate)] {
            if !rate.is_finite() {
                return Err(format!("the rate of input {name} = {rate} is not finite"));
            }
        }
        Ok(())
    }

    fn update_outputs(&mut self, _time: f64) -> Result<(), String> {
        let (phi, p) = (self.phi(), self.p());
        self.f = match &self.plant {
            Some(plant) => plant.f(),
            None => self.params.aero.coefficients().map_or(0.0, |k| k.f(phi, p)),
        };
        // The state is bounded by the runaway limit, but absurd custom coefficients can still
        // overflow f: refuse rather than hand a non-finite value to the master.
        if self.f.is_finite() {
            Ok(())
        } else {
            Err(format!("f(phi = {phi}, p = {p}) = {} is not finite (check a1..a5 and C)", self.f))
        }
    }

    fn do_step(&mut self, time: f64, step: f64) -> Result<(), String> {
        let plant = self.plant.as_mut().ok_or("plant not initialized")?;
        plant.step(time, step, self.u, self.d_ext).map_err(|e| e.to_string())?;
        self.u.rate = 0.0;
        self.d_ext.rate = 0.0;
        Ok(())
    }

    const CAN_INTERPOLATE_INPUTS: bool = true;

    fn set_input_derivative(&mut self, vr: u32, rate: f64) {
        match vr {
            VR_U => self.u.rate = rate,
            VR_D_EXT => self.d_ext.rate = rate,
            _ => {}
        }
    }
}
