//! Toy model (first-order lag) and C-style test harness shared by the integration tests.
#![allow(dead_code)]

use std::ffi::{c_char, c_void, CStr, CString};
use std::sync::Mutex;

use fmi2_export::ffi::*;
use fmi2_export::{abi, DefaultExperiment, EnumerationItem, EnumerationType, Model, Unit, Variable, Verdict};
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
pub const VR_METHOD: u32 = 0; // Integer space
pub const VR_STEPS: u32 = 1; // Integer space
pub const VR_ENABLED: u32 = 0; // Boolean space

/// Input value that makes `do_step` panic (to test panic containment).
pub const PANIC_INPUT: f64 = 999.0;

/// Input value with which `do_step` ends the simulation ([`Verdict::Terminate`]).
pub const END_INPUT: f64 = 777.0;

impl Model for Lag {
    const MODEL_IDENTIFIER: &'static str = "Lag";
    const MODEL_NAME: &'static str = "Lag";
    const GUID: fmi2_export::Guid = fmi2_export::Guid::Fixed("{5d0c2b6e-lag-test}");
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

    fn initialize(&mut self, _start_time: f64) -> Result<(), String> {
        if self.t.is_nan() || self.t <= 0.0 {
            return Err(format!("parameter T must be > 0, got {}", self.t));
        }
        self.rate = 1.0 / self.t;
        Ok(())
    }

    /// K acts at once: the outputs read it.
    fn retune(&mut self) -> Result<(), String> {
        Ok(())
    }
    fn update_outputs(&mut self, _time: f64) -> Result<(), String> {
        self.z = self.k * self.u + self.y;
        if self.z.is_finite() {
            Ok(())
        } else {
            Err(format!("z = K*u + y = {} is not finite", self.z))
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
pub const DVR_EVENTS: u32 = 1; // Integer space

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
    const GUID: fmi2_export::Guid = fmi2_export::Guid::Fixed("{decay-me-test}");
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
            .partials(|_, _, _, d| Ok(d[0] = 1.0))
            .initial_depends_on(&["x0"]),
        Variable::real("der(x)", DVR_DER_X, "x'", |m: &Decay| {
            if m.u == PANIC_INPUT {
                panic!("test panic inside get_derivatives");
            }
            -m.k * m.x + m.u
        })
        .derivative_of(DVR_X)
        .depends_on(&[DVR_X, DVR_U])
        .partials(|m, _, _, d| Ok(d.copy_from_slice(&[-m.k, 1.0])))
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
    const MODEL_EXCHANGE: bool = true;
    const NUMBER_OF_EVENT_INDICATORS: usize = 1;
    const PROVIDES_DIRECTIONAL_DERIVATIVE: bool = true;

    fn initialize(&mut self, _start_time: f64) -> Result<(), String> {
        self.x = self.x0;
        Ok(())
    }
    fn update_outputs(&mut self, _time: f64) -> Result<(), String> {
        Ok(())
    }
    fn do_step(&mut self, _time: f64, h: f64) -> Verdict {
        let steady = self.u / self.k;
        self.x = steady + (self.x - steady) * (-self.k * h).exp();
        Verdict::Continue
    }
    fn check_states(&self, x: &[f64]) -> Result<(), String> {
        if x[0].abs() > 1e6 {
            return Err(format!("x = {} is beyond 1e6", x[0]));
        }
        Ok(())
    }
    fn get_event_indicators(&mut self, _time: f64, z: &mut [f64]) -> Result<(), String> {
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

/// Messages received by the test logger: (status, category, message).
#[derive(Default)]
pub struct Log(pub Mutex<Vec<(u32, String, String)>>);

impl Log {
    pub fn take(&self) -> Vec<(u32, String, String)> {
        std::mem::take(&mut *self.0.lock().unwrap())
    }
    pub fn contains(&self, needle: &str) -> bool {
        self.0.lock().unwrap().iter().any(|(_, _, m)| m.contains(needle))
    }
    pub fn dump(&self) -> String {
        format!("{:#?}", self.0.lock().unwrap())
    }
}

/// Non-variadic stand-in for the variadic logger: on x86_64 SysV (and aarch64 Linux) the
/// first variadic pointer argument arrives exactly like a sixth fixed one.
extern "C" fn test_logger(
    env: *mut c_void,
    name: *const c_char,
    status: u32,
    category: *const c_char,
    fmt: *const c_char,
    msg: *const c_char,
) {
    unsafe {
        assert_eq!(CStr::from_ptr(fmt).to_bytes(), b"%s", "message must not be passed as the format");
        assert!(!name.is_null());
        let log = &*(env as *const Log);
        log.0.lock().unwrap().push((
            status,
            CStr::from_ptr(category).to_string_lossy().into_owned(),
            CStr::from_ptr(msg).to_string_lossy().into_owned(),
        ));
    }
}

type Fixed6 = extern "C" fn(*mut c_void, *const c_char, u32, *const c_char, *const c_char, *const c_char);

pub fn callbacks(log: &Log) -> fmi2CallbackFunctions {
    let logger: fmi2CallbackLogger = Some(unsafe {
        std::mem::transmute::<
            Fixed6,
            unsafe extern "C" fn(fmi2ComponentEnvironment, fmi2String, fmi2Status, fmi2String, fmi2String, ...),
        >(test_logger)
    });
    fmi2CallbackFunctions {
        logger,
        allocateMemory: None,
        freeMemory: None,
        stepFinished: None,
        componentEnvironment: log as *const Log as *mut c_void,
    }
}

pub const OK: u32 = fmi2Status_fmi2OK;
pub const WARNING: u32 = fmi2Status_fmi2Warning;
pub const DISCARD: u32 = fmi2Status_fmi2Discard;
pub const ERROR: u32 = fmi2Status_fmi2Error;
pub const FATAL: u32 = fmi2Status_fmi2Fatal;

/// An instance with a capturing logger; frees itself on drop.
pub struct Fmu<M: Model = Lag> {
    pub c: fmi2Component,
    pub log: Box<Log>,
    _model: std::marker::PhantomData<fn() -> M>,
}

// The component is only used by one thread at a time.
unsafe impl<M: Model> Send for Fmu<M> {}

impl Fmu<Lag> {
    pub fn new(logging_on: bool) -> Fmu {
        Fmu::instantiate(fmi2Type_fmi2CoSimulation, logging_on)
    }

    /// Instantiated → StepComplete at t = 0 with stop time 10.
    pub fn initialized() -> Fmu {
        Fmu::initialized_as(fmi2Type_fmi2CoSimulation)
    }
}

impl<M: Model> Fmu<M> {
    /// A new instance of `M` for `fmu_type`; panics if fmi2Instantiate fails.
    pub fn instantiate(fmu_type: fmi2Type, logging_on: bool) -> Fmu<M> {
        let log = Box::new(Log::default());
        let cb = callbacks(&log);
        let name = CString::new("inst").unwrap();
        let guid = CString::new(fmi2_export::guid::<M>()).unwrap();
        let res = CString::new("file:///tmp/lag%20resources").unwrap();
        let c = unsafe {
            abi::instantiate::<M>(name.as_ptr(), fmu_type, guid.as_ptr(), res.as_ptr(), &cb, 0, logging_on as i32)
        };
        assert!(!c.is_null(), "{}", log.dump());
        Fmu { c, log, _model: std::marker::PhantomData }
    }

    /// Instantiated → StepComplete (ME: EventMode) at t = 0 with stop time 10.
    pub fn initialized_as(fmu_type: fmi2Type) -> Fmu<M> {
        let f = Fmu::instantiate(fmu_type, false);
        assert_eq!(f.setup(0.0, Some(10.0)), OK);
        assert_eq!(f.enter(), OK);
        assert_eq!(f.exit(), OK, "{}", f.log.dump());
        f
    }

    pub fn setup(&self, start: f64, stop: Option<f64>) -> u32 {
        unsafe { abi::setup_experiment::<M>(self.c, 0, 0.0, start, stop.is_some() as i32, stop.unwrap_or(0.0)) }
    }
    pub fn enter(&self) -> u32 {
        unsafe { abi::enter_initialization_mode::<M>(self.c) }
    }
    pub fn exit(&self) -> u32 {
        unsafe { abi::exit_initialization_mode::<M>(self.c) }
    }
    pub fn step(&self, t: f64, h: f64) -> u32 {
        unsafe { abi::do_step::<M>(self.c, t, h, 1) }
    }
    pub fn get_real(&self, vr: u32) -> (u32, f64) {
        let mut v = f64::NAN;
        let s = unsafe { abi::get_real::<M>(self.c, &vr, 1, &mut v) };
        (s, v)
    }
    pub fn real(&self, vr: u32) -> f64 {
        let (s, v) = self.get_real(vr);
        assert_eq!(s, OK, "{}", self.log.dump());
        v
    }
    pub fn set_real(&self, vr: u32, v: f64) -> u32 {
        unsafe { abi::set_real::<M>(self.c, &vr, 1, &v) }
    }
    pub fn set_reals(&self, vrs: &[u32], vs: &[f64]) -> u32 {
        unsafe { abi::set_real::<M>(self.c, vrs.as_ptr(), vrs.len(), vs.as_ptr()) }
    }
    pub fn get_int(&self, vr: u32) -> (u32, i32) {
        let mut v = -7;
        let s = unsafe { abi::get_integer::<M>(self.c, &vr, 1, &mut v) };
        (s, v)
    }
    pub fn set_int(&self, vr: u32, v: i32) -> u32 {
        unsafe { abi::set_integer::<M>(self.c, &vr, 1, &v) }
    }
    pub fn get_bool(&self, vr: u32) -> (u32, i32) {
        let mut v = -7;
        let s = unsafe { abi::get_boolean::<M>(self.c, &vr, 1, &mut v) };
        (s, v)
    }
    pub fn set_bool(&self, vr: u32, v: i32) -> u32 {
        unsafe { abi::set_boolean::<M>(self.c, &vr, 1, &v) }
    }
    pub fn get_state(&self, state: &mut fmi2FMUstate) -> u32 {
        unsafe { abi::get_fmu_state::<M>(self.c, state) }
    }
    pub fn set_state(&self, state: fmi2FMUstate) -> u32 {
        unsafe { abi::set_fmu_state::<M>(self.c, state) }
    }
    pub fn free_state(&self, state: &mut fmi2FMUstate) -> u32 {
        unsafe { abi::free_fmu_state::<M>(self.c, state) }
    }
    pub fn serialize(&self, state: fmi2FMUstate) -> Vec<u8> {
        let mut n = 0usize;
        assert_eq!(unsafe { abi::serialized_fmu_state_size::<M>(self.c, state, &mut n) }, OK);
        let mut buf = vec![0u8; n];
        let s = unsafe { abi::serialize_fmu_state::<M>(self.c, state, buf.as_mut_ptr() as *mut fmi2Byte, n) };
        assert_eq!(s, OK, "{}", self.log.dump());
        buf
    }
    pub fn deserialize(&self, bytes: &[u8], state: &mut fmi2FMUstate) -> u32 {
        unsafe { abi::de_serialize_fmu_state::<M>(self.c, bytes.as_ptr() as *const fmi2Byte, bytes.len(), state) }
    }
    pub fn set_time(&self, t: f64) -> u32 {
        unsafe { abi::set_time::<M>(self.c, t) }
    }
    pub fn set_states(&self, x: &[f64]) -> u32 {
        unsafe { abi::set_continuous_states::<M>(self.c, x.as_ptr(), x.len()) }
    }
    pub fn states(&self, nx: usize) -> (u32, Vec<f64>) {
        let mut x = vec![f64::NAN; nx];
        let s = unsafe { abi::get_continuous_states::<M>(self.c, x.as_mut_ptr(), nx) };
        (s, x)
    }
    pub fn derivatives(&self, nx: usize) -> (u32, Vec<f64>) {
        let mut x = vec![f64::NAN; nx];
        let s = unsafe { abi::get_derivatives::<M>(self.c, x.as_mut_ptr(), nx) };
        (s, x)
    }
    pub fn indicators(&self, ni: usize) -> (u32, Vec<f64>) {
        let mut z = vec![f64::NAN; ni];
        let s = unsafe { abi::get_event_indicators::<M>(self.c, z.as_mut_ptr(), ni) };
        (s, z)
    }
    pub fn nominals(&self, nx: usize) -> (u32, Vec<f64>) {
        let mut x = vec![f64::NAN; nx];
        let s = unsafe { abi::get_nominals_of_continuous_states::<M>(self.c, x.as_mut_ptr(), nx) };
        (s, x)
    }
    pub fn enter_event_mode(&self) -> u32 {
        unsafe { abi::enter_event_mode::<M>(self.c) }
    }
    pub fn enter_continuous_time_mode(&self) -> u32 {
        unsafe { abi::enter_continuous_time_mode::<M>(self.c) }
    }
    /// fmi2NewDiscreteStates: (status, event info).
    pub fn new_discrete_states(&self) -> (u32, fmi2EventInfo) {
        let mut info = fmi2EventInfo { newDiscreteStatesNeeded: 7, terminateSimulation: 7, ..Default::default() };
        let s = unsafe { abi::new_discrete_states::<M>(self.c, &mut info) };
        (s, info)
    }
    /// fmi2CompletedIntegratorStep: (status, enterEventMode, terminateSimulation).
    pub fn completed_integrator_step(&self) -> (u32, i32, i32) {
        let (mut enter, mut terminate) = (7, 7);
        let s = unsafe { abi::completed_integrator_step::<M>(self.c, 1, &mut enter, &mut terminate) };
        (s, enter, terminate)
    }
    /// fmi2GetDirectionalDerivative.
    pub fn directional(&self, unknowns: &[u32], knowns: &[u32], seed: &[f64]) -> (u32, Vec<f64>) {
        let mut out = vec![f64::NAN; unknowns.len()];
        let s = unsafe {
            abi::get_directional_derivative::<M>(
                self.c,
                unknowns.as_ptr(),
                unknowns.len(),
                knowns.as_ptr(),
                knowns.len(),
                seed.as_ptr(),
                out.as_mut_ptr(),
            )
        };
        (s, out)
    }
    pub fn instance(&self) -> &fmi2_export::Instance<M> {
        unsafe { &*(self.c as *const fmi2_export::Instance<M>) }
    }
}

impl<M: Model> Drop for Fmu<M> {
    fn drop(&mut self) {
        unsafe { abi::free_instance::<M>(self.c) }
    }
}
