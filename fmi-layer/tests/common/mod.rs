//! Toy models (a first-order lag, a Model Exchange decay) shared by the integration tests, and
//! the shared C-ABI driver ([`fmi_layer_testing`]) for them.
#![allow(dead_code)]

use fmi_layer::ffi::*;
use fmi_layer::{
    DefaultExperiment, EnumerationItem, EnumerationType, Model, ModelExchange, ModelExchangeFns, Unit, Variable,
    Verdict,
};
use serde::{Deserialize, Serialize};

/// y' = (u - y)/T, z = K*u + y (direct feedthrough), counter of steps, enumeration method.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Lag {
    pub t: f64,
    pub k: f64,
    pub u: f64,
    pub y: f64,
    pub z: f64,
    pub fail_above: f64,
    pub rate: f64,
    pub method: i32,
    pub enabled: bool,
    pub steps: i32,
    pub history: Vec<f64>,
}

impl Default for Lag {
    fn default() -> Self {
        Lag {
            t: 1.0,
            k: 2.0,
            u: 0.0,
            y: 0.0,
            z: 0.0,
            fail_above: 1e6,
            rate: 0.0,
            method: 2,
            enabled: true,
            steps: 0,
            history: Vec::new(),
        }
    }
}

pub const VR_T: u32 = 0;
pub const VR_K: u32 = 1;
pub const VR_U: u32 = 2;
pub const VR_Y: u32 = 3;
pub const VR_Z: u32 = 4;
pub const VR_FAIL: u32 = 5;
pub const VR_RATE: u32 = 6;
pub const VR_METHOD: u32 = 7; // unique across types, as FMI 3.0 requires
pub const VR_STEPS: u32 = 8;
pub const VR_ENABLED: u32 = 9;

/// Input value that makes `do_step` panic (to test panic containment).
pub const PANIC_INPUT: f64 = 999.0;

/// Input value with which `do_step` ends the simulation ([`Verdict::Terminate`]).
pub const END_INPUT: f64 = 777.0;

impl Model for Lag {
    const MODEL_IDENTIFIER: &'static str = "Lag";
    const MODEL_NAME: &'static str = "Lag";
    const GUID: fmi_layer::Guid = fmi_layer::Guid::Fixed("{5d0c2b6e-lag-test}");
    const DESCRIPTION: &'static str = "First-order lag <test> & \"quotes\"";
    const VARIABLES: &'static [Variable<Self>] = &[
        Variable::real("T", VR_T, "Time constant", |m: &Lag| m.t)
            .set_real(|m, v| m.t = v)
            .parameter()
            .unit("s")
            .min(0.0),
        Variable::real("K", VR_K, "Feedthrough gain", |m: &Lag| m.k).set_real(|m, v| m.k = v).tunable_parameter(),
        Variable::real("u", VR_U, "Input", |m: &Lag| m.u).set_real(|m, v| m.u = v).input(),
        Variable::real("y", VR_Y, "Lag output", |m: &Lag| m.y).output(),
        Variable::real("z[1]", VR_Z, "K*u + y", |m: &Lag| m.z).output().depends_on(&[VR_U]),
        Variable::real("fail_above", VR_FAIL, "Refuse steps when |y| exceeds this", |m: &Lag| m.fail_above)
            .set_real(|m, v| m.fail_above = v)
            .parameter(),
        Variable::real("rate", VR_RATE, "1/T", |m: &Lag| m.rate).calculated_parameter().unit("1/s"),
        Variable::enumeration("method", VR_METHOD, "Integration method", "Lag.Method", |m: &Lag| m.method)
            .set_integer(|m, v| m.method = v)
            .parameter(),
        Variable::boolean("enabled", VR_ENABLED, "Integrate when true", |m: &Lag| m.enabled)
            .set_boolean(|m, v| m.enabled = v)
            .parameter(),
        Variable::integer("steps", VR_STEPS, "Number of steps taken", |m: &Lag| m.steps).output(),
    ];
    const UNITS: &'static [Unit] = &[
        Unit::new("s").s(1).display("ms", 1000.0),
        Unit::new("1/s").s(-1),
        Unit::new("deg").rad(1).factor(std::f64::consts::PI / 180.0),
    ];
    const ENUMERATIONS: &'static [EnumerationType] = &[EnumerationType {
        name: "Lag.Method",
        description: "Integration method",
        items: &[
            EnumerationItem { name: "euler", value: 1, description: "Explicit Euler" },
            EnumerationItem { name: "exact", value: 2, description: "Exact discretization" },
        ],
    }];
    const DEFAULT_EXPERIMENT: DefaultExperiment =
        DefaultExperiment { start_time: 0.0, stop_time: 10.0, step_size: 0.01, tolerance: Some(1e-6) };

    fn initialize(&mut self, _start_time: f64) -> fmi_layer::ModelResult {
        if self.t.is_nan() || self.t <= 0.0 {
            return Err(format!("parameter T must be > 0, got {}", self.t).into());
        }
        self.rate = 1.0 / self.t;
        Ok(())
    }

    /// K acts at once: the outputs read it.
    fn retune(&mut self) -> fmi_layer::ModelResult {
        Ok(())
    }
    fn update_outputs(&mut self, _time: f64) -> fmi_layer::ModelResult {
        self.z = self.k * self.u + self.y;
        if self.z.is_finite() {
            Ok(())
        } else {
            Err(format!("z = K*u + y = {} is not finite", self.z).into())
        }
    }

    fn do_step(&mut self, time: f64, h: f64) -> Verdict {
        if self.u == PANIC_INPUT {
            panic!("test panic inside do_step");
        }
        if self.u == END_INPUT {
            return Verdict::Terminate { reason: format!("u = {END_INPUT} ends the simulation at t = {time}") };
        }
        if self.enabled {
            self.y = match self.method {
                1 => self.y + h * (self.u - self.y) / self.t,
                _ => self.u + (self.y - self.u) * (-h / self.t).exp(),
            };
        }
        self.steps += 1;
        if self.history.len() < 4 {
            self.history.push(self.y); // exercises non-Copy state in snapshots
        }
        if self.y.abs() > self.fail_above {
            return Verdict::Error(format!("|y| = {} exceeds fail_above = {}", self.y.abs(), self.fail_above));
        }
        Verdict::Continue
    }
}

/// A Model Exchange toy: x' = -k*x + u, one event indicator x - level (the simulation ends when x
/// reaches level), an Integer and a Boolean parameter with the value references of Lag's.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Decay {
    pub k: f64,
    pub level: f64,
    pub u: f64,
    pub x0: f64,
    pub x: f64,
    pub mode: i32,
    pub enabled: bool,
    pub events: i32,
}

impl Default for Decay {
    fn default() -> Self {
        Decay { k: 1.0, level: 0.5, u: 0.0, x0: 1.0, x: 1.0, mode: 1, enabled: true, events: 0 }
    }
}

pub const DVR_K: u32 = 0;
pub const DVR_LEVEL: u32 = 1;
pub const DVR_U: u32 = 2; // = VR_U
pub const DVR_X: u32 = 3;
pub const DVR_DER_X: u32 = 4;
pub const DVR_X0: u32 = 5;
pub const DVR_EVENTS: u32 = 8;

impl Decay {
    fn reached(&self, time: f64) -> Verdict {
        if self.x <= self.level {
            Verdict::Terminate { reason: format!("x = {} reached level {} at t = {time}", self.x, self.level) }
        } else {
            Verdict::Continue
        }
    }
}

impl Model for Decay {
    const MODEL_IDENTIFIER: &'static str = "Decay";
    const MODEL_NAME: &'static str = "Decay";
    const GUID: fmi_layer::Guid = fmi_layer::Guid::Fixed("{decay-me-test}");
    const DESCRIPTION: &'static str = "x' = -k*x + u";
    const VARIABLES: &'static [Variable<Self>] = &[
        Variable::real("k", DVR_K, "Rate", |m: &Decay| m.k).set_real(|m, v| m.k = v).parameter(),
        Variable::real("level", DVR_LEVEL, "Terminate at x = level", |m: &Decay| m.level)
            .set_real(|m, v| m.level = v)
            .parameter(),
        Variable::real("u", DVR_U, "Input", |m: &Decay| m.u).set_real(|m, v| m.u = v).input(),
        Variable::real("x", DVR_X, "State", |m: &Decay| m.x)
            .output()
            .state(|m, v| m.x = v)
            .nominal(2.0)
            .depends_on(&[DVR_X])
            // x0 sets x only at fmi2ExitInitializationMode: before it, x does not follow x0.
            .partials(|_, _, knowns, d| {
                for (d, &k) in d.iter_mut().zip(knowns) {
                    *d = if k == DVR_X { 1.0 } else { 0.0 };
                }
                Ok(())
            })
            .initial_depends_on(&["x0"]),
        Variable::real("der(x)", DVR_DER_X, "x'", |m: &Decay| {
            if m.u == PANIC_INPUT {
                panic!("test panic inside get_derivatives");
            }
            -m.k * m.x + m.u
        })
        .derivative_of(DVR_X)
        .depends_on(&[DVR_X, DVR_U])
        .partials(|m, _, knowns, d| {
            for (d, &k) in d.iter_mut().zip(knowns) {
                *d = match k {
                    DVR_X => -m.k,
                    DVR_U => 1.0,
                    DVR_K => -m.x,
                    _ => 0.0, // x0: see x
                };
            }
            Ok(())
        })
        .initial_depends_on(&["x0", "k"]),
        Variable::real("x0", DVR_X0, "Initial x", |m: &Decay| m.x0).set_real(|m, v| m.x0 = v).parameter(),
        Variable::integer("mode", VR_METHOD, "A fixed Integer", |m: &Decay| m.mode)
            .set_integer(|m, v| m.mode = v)
            .parameter(),
        Variable::boolean("enabled", VR_ENABLED, "A fixed Boolean", |m: &Decay| m.enabled)
            .set_boolean(|m, v| m.enabled = v)
            .parameter(),
        Variable::integer("events", DVR_EVENTS, "Event updates so far", |m: &Decay| m.events).output(),
    ];
    const UNITS: &'static [Unit] = &[];
    const ENUMERATIONS: &'static [EnumerationType] = &[];
    const DEFAULT_EXPERIMENT: DefaultExperiment =
        DefaultExperiment { start_time: 0.0, stop_time: 10.0, step_size: 0.01, tolerance: None };
    const MODEL_EXCHANGE: Option<ModelExchangeFns<Self>> = Some(ModelExchangeFns::of());
    const PROVIDES_DIRECTIONAL_DERIVATIVE: bool = true;

    fn initialize(&mut self, _start_time: f64) -> fmi_layer::ModelResult {
        self.x = self.x0;
        Ok(())
    }
    fn update_outputs(&mut self, _time: f64) -> fmi_layer::ModelResult {
        Ok(())
    }
    fn do_step(&mut self, _time: f64, h: f64) -> Verdict {
        let steady = self.u / self.k;
        self.x = steady + (self.x - steady) * (-self.k * h).exp();
        Verdict::Continue
    }
}

impl ModelExchange for Decay {
    const NUMBER_OF_EVENT_INDICATORS: usize = 1;
    fn initialize_model_exchange(&mut self) -> fmi_layer::ModelResult {
        Ok(())
    }
    fn next_event_time(&self) -> Option<f64> {
        None
    }
    fn check_states(&self, x: &[f64]) -> fmi_layer::ModelResult {
        if x[0].abs() > 1e6 {
            return Err(format!("x = {} is beyond 1e6", x[0]).into());
        }
        Ok(())
    }
    fn get_event_indicators(&mut self, _time: f64, z: &mut [f64]) -> fmi_layer::ModelResult {
        z[0] = self.x - self.level;
        Ok(())
    }
    fn event_update(&mut self, time: f64) -> Verdict {
        self.events += 1;
        self.reached(time)
    }
    fn completed_integrator_step(&mut self, time: f64) -> Verdict {
        self.reached(time)
    }
}

/// `bad_model!(Name, &[variables], [guid], [model_exchange: true])`: a model `Name` (fields `a`,
/// `b`: f64, `i`: i32) with just these variables, for tests of what the layer makes of a table.
#[allow(unused_macros)] // not every test binary uses it
macro_rules! bad_model {
    ($name:ident, $vars:expr $(, model_exchange: $me:expr)?) => {
        bad_model!($name, $vars, fmi_layer::Guid::Fixed("{bad}") $(, model_exchange: $me)?);
    };
    ($name:ident, $vars:expr, $guid:expr $(, model_exchange: $me:expr)?) => {
        #[derive(Clone, Default, serde::Serialize, serde::Deserialize)]
        struct $name {
            a: f64,
            b: f64,
            i: i32,
        }
        impl Model for $name {
            const MODEL_IDENTIFIER: &'static str = "Bad";
            const MODEL_NAME: &'static str = "Bad";
            const GUID: fmi_layer::Guid = $guid;
            const DESCRIPTION: &'static str = "";
            const VARIABLES: &'static [Variable<Self>] = $vars;
            const UNITS: &'static [fmi_layer::Unit] = &[fmi_layer::Unit::new("s").s(1)];
            const ENUMERATIONS: &'static [fmi_layer::EnumerationType] = &[];
            const DEFAULT_EXPERIMENT: fmi_layer::DefaultExperiment =
                fmi_layer::DefaultExperiment { start_time: 0.0, stop_time: 1.0, step_size: 0.1, tolerance: None };
            const MODEL_EXCHANGE: Option<fmi_layer::ModelExchangeFns<Self>> =
                if false $(|| $me)? { Some(fmi_layer::ModelExchangeFns::of()) } else { None };
            fn initialize(&mut self, _: f64) -> fmi_layer::ModelResult {
                Ok(())
            }
            fn update_outputs(&mut self, _: f64) -> fmi_layer::ModelResult {
                Ok(())
            }
            fn do_step(&mut self, _: f64, _: f64) -> fmi_layer::Verdict {
                fmi_layer::Verdict::Continue
            }
        }
        impl fmi_layer::ModelExchange for $name {
            const NUMBER_OF_EVENT_INDICATORS: usize = 0;
            fn initialize_model_exchange(&mut self) -> fmi_layer::ModelResult {
                Ok(())
            }
            fn get_event_indicators(&mut self, _: f64, _: &mut [f64]) -> fmi_layer::ModelResult {
                Ok(())
            }
            fn event_update(&mut self, _: f64) -> fmi_layer::Verdict {
                fmi_layer::Verdict::Continue
            }
            fn next_event_time(&self) -> Option<f64> {
                None
            }
            fn completed_integrator_step(&mut self, _: f64) -> fmi_layer::Verdict {
                fmi_layer::Verdict::Continue
            }
            fn check_states(&self, _: &[f64]) -> fmi_layer::ModelResult {
                Ok(())
            }
        }
    };
}

#[allow(unused_imports)] // each test binary uses a part
pub use fmi_layer_testing::{callbacks, Log, DISCARD, ERROR, FATAL, OK, WARNING};

/// The shared C-ABI driver, of [`Lag`] unless told otherwise.
pub type Fmu<M = Lag> = fmi_layer_testing::Fmu<M>;

/// The co-simulation [`Lag`] instances most tests start from.
pub trait LagFmu {
    fn new(logging_on: bool) -> Self;
    /// Instantiated → StepComplete at t = 0 with stop time 10.
    fn initialized() -> Self;
}

impl LagFmu for Fmu<Lag> {
    fn new(logging_on: bool) -> Self {
        Fmu::instantiate(fmi2Type_fmi2CoSimulation, logging_on)
    }
    fn initialized() -> Self {
        Fmu::initialized_as(fmi2Type_fmi2CoSimulation)
    }
}
