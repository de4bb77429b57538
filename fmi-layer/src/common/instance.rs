//! One FMU instance in safe Rust: the FMI 2.0 co-simulation state machine and value dispatch.
//!
//! Operations return [`Outcome`]; they assume the call-state rule of their function holds
//! ([`crate::common::rules`]), which [`crate::abi`] checks before calling them.

use std::any::TypeId;
use std::ffi::{CStr, CString};
use std::fmt;
use std::path::{Path, PathBuf};

use crate::ffi::{fmi2CallbackLogger, fmi2ComponentEnvironment, fmi2FMUstate};

use crate::common::clock::step_end;
use crate::common::logging::{Category, Logger, LOG_CATEGORIES};
use crate::common::machine::{Api, Interface};
use crate::common::model::{Model, Verdict};
use crate::common::state::{self, Registry, Snapshot};
use crate::common::variables::{Access, BaseType, Causality, Initial, Variability, Variable};
use crate::ffi::Status;

pub use crate::common::machine::MachineState;
pub use crate::common::outcome::{status_of, Outcome, Refusal, Report};

use MachineState as S;

mod me;

pub use me::EventInfo;

/// Whether `v` may be set in `state` (FMI 2.0 CS and ME rules).
fn settable_in<M>(v: &Variable<M>, state: MachineState) -> bool {
    if !v.access.has_setter() || v.variability == Variability::Constant {
        return false;
    }
    // FMI 3.0 §2.3.3: structural parameters in Configuration Mode, nothing else there.
    if (v.causality == Causality::StructuralParameter) != (state == S::ConfigurationMode) {
        return false;
    }
    let init = v.effective_initial();
    match state {
        S::ConfigurationMode => true,
        // FMI 2.0 CS calling sequence: inputs, and any variable with initial exact (or approx,
        // before initialization mode).
        S::Instantiated | S::InitializationMode => {
            v.causality == Causality::Input
                || init == Some(Initial::Exact)
                || (state == S::Instantiated && init == Some(Initial::Approx))
        }
        S::StepComplete | S::EventMode => {
            v.causality == Causality::Input
                || (v.causality == Causality::Parameter && v.variability == Variability::Tunable)
        }
        // FMI 2.0 ME: only continuous inputs between events.
        S::ContinuousTimeMode => v.causality == Causality::Input && v.variability == Variability::Continuous,
        _ => false,
    }
}

/// Value reference → index into `M::VARIABLES`, per base type: a direct table when the value
/// references are small (one load per lookup on the get/set path), else a sorted list searched
/// by bisection. The Real variables also in one table of everything fmi2GetReal and fmi2SetReal
/// need, by value reference (when the direct table is built).
struct Index<M: 'static> {
    real: Lookup,
    integer: Lookup,
    boolean: Lookup,
    /// Per variable (in `M::VARIABLES` order), computed once.
    setting: Vec<Setting>,
    /// `reals[vr]`: the Real variable of value reference `vr` ([`RealEntry::flags`] without
    /// [`KNOWN`] if there is none); empty without the direct table. Built from the direct table,
    /// so it holds the variables the instance's API serves.
    reals: Vec<RealEntry<M>>,
}

/// A Real variable as the get and set paths need it: its accessors and setting, one load from
/// its value reference.
struct RealEntry<M: 'static> {
    get: fn(&M) -> f64,
    set: Option<fn(&mut M, f64)>,
    /// Its position in `M::VARIABLES`, or [`NONE`].
    index: u32,
    /// [`Setting::settable`] and [`Setting::retunes`] (0 for a value reference without a variable).
    settable: u16,
    retunes: u16,
    /// [`KNOWN`], [`COMPUTED`], [`INDEPENDENT`].
    flags: u8,
}

/// [`RealEntry::flags`]: a Real variable has this value reference.
const KNOWN: u8 = 1;
/// [`RealEntry::flags`]: a get needs the outputs up to date ([`Setting::computed`]).
const COMPUTED: u8 = 2;
/// [`RealEntry::flags`]: the independent variable (a get reads the instance's time).
const INDEPENDENT: u8 = 4;

impl<M> Clone for RealEntry<M> {
    fn clone(&self) -> Self {
        *self
    }
}
impl<M> Copy for RealEntry<M> {}

/// When a variable may be set: bit `state as u16` of `settable` if in that state
/// ([`settable_in`]), of `retunes` if setting it there retunes the model (a tunable parameter
/// during a run, [`Model::retune`]).
#[derive(Clone, Copy)]
struct Setting {
    settable: u16,
    retunes: u16,
    /// Whether a get of it needs the outputs up to date (an output, a calculated parameter, a
    /// local that is not a continuous state): a get of inputs, parameters and states does not.
    computed: bool,
}

impl Setting {
    fn of<M: Model>(v: &Variable<M>) -> Setting {
        let states = |rule: &dyn Fn(MachineState) -> bool| {
            S::ALL.iter().filter(|&&st| rule(st)).fold(0, |bits, &st| bits | 1 << st as u16)
        };
        let tunable = v.causality == Causality::Parameter && v.variability == Variability::Tunable;
        let computed = match v.causality {
            Causality::Output | Causality::CalculatedParameter => true,
            Causality::Local => {
                !(v.base_type() == BaseType::Real && crate::common::model::is_state::<M>(v.value_reference))
            }
            Causality::Input | Causality::Parameter | Causality::StructuralParameter | Causality::Independent => false,
        };
        Setting {
            settable: states(&|st| settable_in(v, st)),
            retunes: states(&|st| tunable && settable_in(v, st) && matches!(st, S::StepComplete | S::EventMode)),
            computed,
        }
    }
}

/// The largest value reference a direct table is built for (one `u32` per value reference up
/// to it); above it, the sorted list alone.
const DIRECT_MAX: u32 = 1 << 14;

/// Marks a value reference that has no variable in a direct table.
const NONE: u32 = u32::MAX;

/// The variables of one base type.
#[derive(Default)]
struct Lookup {
    /// `(value reference, index into M::VARIABLES)` sorted by value reference.
    sorted: Vec<(u32, usize)>,
    /// `direct[vr]` = the index of `vr`'s variable, or [`NONE`]; empty if a value reference
    /// exceeds [`DIRECT_MAX`].
    direct: Vec<u32>,
}

impl Lookup {
    fn build(&mut self) {
        self.sorted.sort_unstable();
        if let Some(&(top, _)) = self.sorted.last() {
            if top <= DIRECT_MAX && self.sorted.len() < NONE as usize {
                self.direct = vec![NONE; top as usize + 1];
                for &(vr, i) in &self.sorted {
                    self.direct[vr as usize] = i as u32;
                }
            }
        }
    }

    #[inline]
    fn find(&self, vr: u32) -> Option<usize> {
        if !self.direct.is_empty() {
            return match self.direct.get(vr as usize) {
                Some(&i) if i != NONE => Some(i as usize),
                _ => None,
            };
        }
        let tab = &self.sorted;
        tab.binary_search_by_key(&vr, |e| e.0).ok().map(|k| tab[k].1)
    }
}

impl<M: Model> Index<M> {
    /// The variables an instance of `api` serves: FMI 2.0 leaves out the FMI 3.0-only ones.
    fn new(api: Api) -> Index<M> {
        let mut ix = Index {
            real: Lookup::default(),
            integer: Lookup::default(),
            boolean: Lookup::default(),
            setting: M::VARIABLES.iter().map(Setting::of).collect(),
            reals: Vec::new(),
        };
        for (i, v) in M::VARIABLES.iter().enumerate() {
            if !(v.fmi3_only && api == Api::Fmi2) {
                ix.table_mut(v.base_type()).sorted.push((v.value_reference, i));
            }
        }
        for t in [&mut ix.real, &mut ix.integer, &mut ix.boolean] {
            t.build();
        }
        let none = RealEntry { get: |_| f64::NAN, set: None, index: NONE, settable: 0, retunes: 0, flags: 0 };
        ix.reals = ix
            .real
            .direct
            .iter()
            .map(|&i| match M::VARIABLES.get(i as usize) {
                Some(Variable { access: Access::Real { get, set }, causality, .. }) if i != NONE => {
                    let setting = ix.setting[i as usize];
                    let independent = *causality == Causality::Independent;
                    RealEntry {
                        get: *get,
                        set: *set,
                        index: i,
                        settable: setting.settable,
                        retunes: setting.retunes,
                        flags: KNOWN
                            | if setting.computed { COMPUTED } else { 0 }
                            | if independent { INDEPENDENT } else { 0 },
                    }
                }
                _ => none,
            })
            .collect();
        ix
    }

    /// The Real variable of `vr`, from the table of [`RealEntry`]s (which must not be empty).
    #[inline(always)]
    fn real_entry(&self, vr: u32) -> Option<&RealEntry<M>> {
        self.reals.get(vr as usize).filter(|e| e.flags & KNOWN != 0)
    }

    #[inline]
    fn table(&self, t: BaseType) -> &Lookup {
        match t {
            BaseType::Real => &self.real,
            BaseType::Integer => &self.integer,
            BaseType::Boolean => &self.boolean,
        }
    }

    fn table_mut(&mut self, t: BaseType) -> &mut Lookup {
        match t {
            BaseType::Real => &mut self.real,
            BaseType::Integer => &mut self.integer,
            BaseType::Boolean => &mut self.boolean,
        }
    }

    #[inline]
    fn find(&self, t: BaseType, vr: u32) -> Option<usize> {
        self.table(t).find(vr)
    }
}

/// An instance of model `M`: a co-simulation unit, or a Model Exchange FMU (see `me.rs`).
///
/// `#[repr(C)]` with the model's `TypeId` first: [`crate::common::registry`] reads it at the address of
/// any live instance of this library, whatever its model.
#[repr(C)]
pub struct Instance<M: Model> {
    model_type: TypeId,
    // What every call reads comes first (a few cache lines), the model last.
    state: MachineState,
    interface: Interface,
    /// The FMI version of the functions that may be called on it.
    api: Api,
    stale: bool,
    /// Model Exchange: the model's reason to end the simulation was logged; later requests are
    /// answered without a log line (once per instance, until fmi2Reset).
    end_told: bool,
    time: f64,
    stop_time: Option<f64>,
    start_time: f64,
    tolerance: Option<f64>,
    /// Re-entrancy bookkeeping of the ABI layer.
    pub(crate) calls: Calls,
    index: Index<M>,
    logger: Logger,
    /// Co-Simulation: why the model ended the simulation (fmi2DoStep answered fmi2Discard; the
    /// state stays at `time`). Part of the FMU state; cleared by fmi2Reset.
    ended: Option<String>,
    resource_dir: Option<PathBuf>,
    /// The FMU states handed out to the master; freed with the instance.
    states: Registry<M>,
    model: M,
}

/// What the ABI layer knows about the FMI call in progress on an instance.
#[derive(Default)]
pub(crate) struct Calls {
    /// The outermost call whose queued log messages are being delivered, if any.
    pub(crate) delivering: Option<&'static str>,
    /// How deep the logger's calls back into the instance nest (their messages are delivered
    /// up to [`crate::abi`]'s limit).
    pub(crate) nested: u8,
    /// The function being served (`fmi2DoStep`, `fmi3DoStep`), for the trace lines of the
    /// instance operations: each version logs its own names.
    pub(crate) current: Option<crate::common::rules::Function>,
}

fn refuse<T>(message: String) -> Outcome<T> {
    Err(Refusal::error(message))
}

fn type_name(t: BaseType) -> &'static str {
    match t {
        BaseType::Real => "Real",
        BaseType::Integer => "Integer",
        BaseType::Boolean => "Boolean",
    }
}

impl<M: Model> Instance<M> {
    /// A fresh co-simulation instance in state Instantiated holding `M::default()`. Log messages
    /// are queued for the ABI layer, which delivers them after each call (see [`crate::abi`]).
    pub fn new(
        instance_name: CString,
        logger: fmi2CallbackLogger,
        env: fmi2ComponentEnvironment,
        logging_on: bool,
        resource_dir: Option<PathBuf>,
    ) -> Self {
        Self::new_for(Interface::CoSimulation, instance_name, logger, env, logging_on, resource_dir)
    }

    /// [`Instance::new`] for `interface` (Model Exchange only for a model with
    /// [`Model::MODEL_EXCHANGE`]; [`crate::abi::instantiate`] checks that).
    pub fn new_for(
        interface: Interface,
        instance_name: CString,
        logger: fmi2CallbackLogger,
        env: fmi2ComponentEnvironment,
        logging_on: bool,
        resource_dir: Option<PathBuf>,
    ) -> Self {
        Self::with_logger(interface, Api::Fmi2, Logger::new(logger, env, instance_name, logging_on), resource_dir)
    }

    /// A fresh instance for `interface`, of FMI version `api`, logging through `logger`.
    pub(crate) fn with_logger(interface: Interface, api: Api, logger: Logger, resource_dir: Option<PathBuf>) -> Self {
        Instance {
            model_type: TypeId::of::<M>(),
            interface,
            api,
            logger,
            state: S::Instantiated,
            time: 0.0,
            start_time: 0.0,
            stop_time: None,
            tolerance: None,
            stale: false,
            model: M::default(),
            resource_dir,
            index: Index::new(api),
            ended: None,
            end_told: false,
            states: Registry::default(),
            calls: Calls::default(),
        }
    }

    /// The FMI version it was instantiated through.
    pub fn api(&self) -> Api {
        self.api
    }
    /// Current state-machine state.
    pub fn state(&self) -> MachineState {
        self.state
    }
    /// Current simulation time.
    pub fn time(&self) -> f64 {
        self.time
    }
    /// Start time from fmi2SetupExperiment (0 by default).
    pub fn start_time(&self) -> f64 {
        self.start_time
    }
    /// Stop time from fmi2SetupExperiment, if defined.
    pub fn stop_time(&self) -> Option<f64> {
        self.stop_time
    }
    /// Tolerance from fmi2SetupExperiment, if defined.
    pub fn tolerance(&self) -> Option<f64> {
        self.tolerance
    }
    /// The model value.
    pub fn model(&self) -> &M {
        &self.model
    }
    /// The unpacked `resources` directory, when the location was a parsable file URI.
    pub fn resource_dir(&self) -> Option<&Path> {
        self.resource_dir.as_deref()
    }
    /// The instance name.
    pub fn instance_name(&self) -> &CStr {
        self.logger.instance_name()
    }
    /// The logger (for messages from the ABI layer).
    pub fn logger(&self) -> &Logger {
        &self.logger
    }

    /// Log `"{func}: {args}"` as an error and return [`Status::Error`] (for the ABI layer's own
    /// refusals, before an instance operation runs); after the model ended the simulation, the
    /// message says so.
    pub fn error(&self, func: &str, args: fmt::Arguments<'_>) -> Status {
        match &self.ended {
            Some(_) => self.logger.log(
                Status::Error,
                format_args!(
                    "{func}: {args}: the simulation has terminated at t = {} ({})",
                    self.time,
                    match self.api {
                        Api::Fmi2 => "fmi2DoStep returned fmi2Discard",
                        Api::Fmi3 => "fmi3DoStep returned fmi3Discard with terminateSimulation",
                    }
                ),
            ),
            None => self.logger.log(Status::Error, format_args!("{func}: {args}")),
        }
        Status::Error
    }

    /// Log the refusal of `func` as its [`Report`] says (for the ABI layer).
    pub fn log_refusal(&self, func: &str, r: &Refusal) {
        let category = Category::for_status(r.status);
        match r.report {
            Report::ByStatus => self.logger.log(r.status, format_args!("{func}: {}", r.message)),
            Report::Always => self.logger.log_always(r.status, category, format_args!("{func}: {}", r.message)),
            Report::Quiet => {}
        }
    }

    /// Whether the model ended a co-simulation (fmi2Terminated).
    pub fn ended(&self) -> Option<&str> {
        self.ended.as_deref()
    }

    /// The C name of the function being served, for trace lines.
    fn current_name(&self) -> &'static str {
        self.calls.current.map_or("", crate::common::rules::Function::name)
    }

    fn trace(&self, args: fmt::Arguments<'_>) {
        self.logger.log_in(Status::Ok, Category::All, args);
    }

    fn event(&self, args: fmt::Arguments<'_>) {
        self.logger.log_in(Status::Ok, Category::Events, args);
    }

    /// After a caught panic: enter the Fatal state and log.
    pub fn mark_fatal(&mut self, func: &str, what: &str) {
        self.state = S::Fatal;
        self.logger.log(Status::Fatal, format_args!("{func}: panic: {what}; the instance is unusable"));
    }

    /// `fmi2SetDebugLogging`. `categories` empty = all categories. Unknown or NULL names are
    /// refused before anything changes.
    pub fn set_debug_logging(&mut self, on: bool, categories: &[Option<&CStr>]) -> Outcome {
        let mut parsed = [None; LOG_CATEGORIES.len()];
        for (k, c) in categories.iter().enumerate() {
            let Some(c) = c else {
                return refuse(format!("category #{k} is NULL"));
            };
            match Category::from_name(c.to_bytes()) {
                Some(cat) => parsed[cat as usize] = Some(cat),
                None => return refuse(format!("unknown log category '{}'", c.to_string_lossy())),
            }
        }
        if categories.is_empty() {
            self.logger.set_all(on);
        } else {
            for cat in parsed.into_iter().flatten() {
                self.logger.set(cat, on);
            }
        }
        Ok(())
    }

    /// `fmi2SetupExperiment`.
    pub fn setup_experiment(&mut self, tolerance: Option<f64>, start: f64, stop: Option<f64>) -> Outcome {
        if !start.is_finite() {
            return refuse(format!("startTime {start} is not finite"));
        }
        if let Some(stop) = stop {
            if !(stop.is_finite() && stop >= start) {
                return refuse(format!("stopTime {stop} must be finite and >= startTime {start}"));
            }
        }
        if let Some(tol) = tolerance {
            if !(tol.is_finite() && tol > 0.0) {
                return refuse(format!("tolerance {tol} must be finite and > 0"));
            }
        }
        self.tolerance = tolerance;
        self.start_time = start;
        self.stop_time = stop;
        self.time = start;
        self.trace(format_args!("{}: start {start}, stop {stop:?}, tolerance {tolerance:?}", self.current_name()));
        Ok(())
    }

    /// `fmi2EnterInitializationMode`.
    pub fn enter_initialization_mode(&mut self) -> Outcome {
        self.time = self.start_time;
        self.state = S::InitializationMode;
        self.stale = true;
        self.event(format_args!("entered initialization mode at t={}", self.time));
        Ok(())
    }

    /// `fmi2ExitInitializationMode`: runs `Model::initialize` on a copy and commits it only on
    /// success, so a refused parameter set leaves the instance in initialization mode.
    pub fn exit_initialization_mode(&mut self) -> Outcome {
        let mut m = self.model.clone();
        let checked = m.initialize(self.start_time).and_then(|()| match self.interface {
            Interface::ModelExchange => match M::MODEL_EXCHANGE {
                Some(me) => (me.initialize)(&mut m),
                None => Err("not a Model Exchange FMU".into()),
            },
            Interface::CoSimulation => Ok(()),
        });
        if let Err(msg) = checked {
            return refuse(format!("initialization failed: {msg}"));
        }
        self.model = m;
        self.stale = true; // outputs are computed at the first get
        self.state = match self.interface {
            Interface::CoSimulation => S::StepComplete,
            Interface::ModelExchange => S::EventMode,
        };
        self.event(format_args!("initialized at t={}", self.time));
        Ok(())
    }

    /// `fmi2Terminate`.
    pub fn terminate(&mut self) -> Outcome {
        self.state = S::Terminated;
        self.event(format_args!("terminated at t={}", self.time));
        Ok(())
    }

    /// `fmi3EnterConfigurationMode`: from Instantiated into Configuration Mode, where the
    /// structural parameters (and only they) may be set. They are fixed, so there is no
    /// Reconfiguration Mode: refused after initialization, and for a model without any.
    pub fn enter_configuration_mode(&mut self) -> Outcome {
        if !M::VARIABLES.iter().any(|v| v.causality == Causality::StructuralParameter) {
            return Self::unsupported("the FMU has no structural parameters");
        }
        if self.state != S::Instantiated {
            return refuse(
                "the structural parameters are fixed: they are set in Configuration Mode before initialization \
                 (there is no Reconfiguration Mode)"
                    .to_string(),
            );
        }
        self.state = S::ConfigurationMode;
        self.event(format_args!("configuration mode"));
        Ok(())
    }

    /// `fmi3ExitConfigurationMode`: back to Instantiated, the arrays sized by the structural
    /// parameters as set.
    pub fn exit_configuration_mode(&mut self) -> Outcome {
        self.state = S::Instantiated;
        self.stale = true;
        self.event(format_args!("instantiated"));
        Ok(())
    }

    /// `fmi2Reset`: back to Instantiated with `M::default()`; logging settings are kept.
    pub fn reset(&mut self) -> Outcome {
        self.model = M::default();
        self.state = S::Instantiated;
        self.time = 0.0;
        self.start_time = 0.0;
        self.stop_time = None;
        self.tolerance = None;
        self.stale = false;
        self.ended = None;
        self.end_told = false;
        self.event(format_args!("reset"));
        Ok(())
    }

    #[inline]
    fn variable(&self, t: BaseType, vr: u32) -> Option<&'static Variable<M>> {
        self.index.find(t, vr).map(|i| &M::VARIABLES[i])
    }

    /// Look up `vr` of base type `t`, explaining type mismatches.
    #[inline]
    fn lookup(&self, t: BaseType, vr: u32) -> Outcome<&'static Variable<M>> {
        self.lookup_index(t, vr).map(|i| &M::VARIABLES[i])
    }

    /// [`Self::lookup`], giving the position in `M::VARIABLES`.
    #[inline]
    fn lookup_index(&self, t: BaseType, vr: u32) -> Outcome<usize> {
        match self.index.find(t, vr) {
            Some(i) => Ok(i),
            None => self.unknown(t, vr),
        }
    }

    #[cold]
    #[inline(never)]
    fn unknown<T>(&self, t: BaseType, vr: u32) -> Outcome<T> {
        let other = [BaseType::Real, BaseType::Integer, BaseType::Boolean]
            .into_iter()
            .find_map(|o| self.variable(o, vr).filter(|_| o != t));
        refuse(match other {
            Some(v) => format!("vr {vr} ('{}') has type {}, not {}", v.name, v.access.element_name(), type_name(t)),
            None => format!("unknown {} value reference {vr}", type_name(t)),
        })
    }

    /// Recomputes stale outputs; an output the model cannot compute refuses the calling function.
    #[inline]
    fn refresh(&mut self) -> Outcome {
        // Also after a refused step and after fmi2Terminate: FMI lets the master read the final
        // values there, and the model still holds a consistent state at `self.time`.
        if self.stale && !matches!(self.state, S::Instantiated | S::Fatal) {
            if let Err(msg) = self.model.update_outputs(self.time) {
                return self.outputs_failed(msg.0);
            }
            self.stale = false;
        }
        Ok(())
    }

    #[cold]
    #[inline(never)]
    fn outputs_failed(&self, msg: String) -> Outcome {
        refuse(format!("outputs at t = {} cannot be computed: {msg}", self.time))
    }

    #[cold]
    #[inline(never)]
    fn not_settable(&self, v: &Variable<M>) -> Outcome {
        let (name, vr) = self.shown(v);
        refuse(format!(
            "variable '{name}' (vr {vr}, causality {}, variability {}) cannot be set in state {:?}",
            v.causality.as_str(),
            v.variability.as_str(),
            self.state
        ))
    }

    #[cold]
    #[inline(never)]
    fn retune_refused(msg: String) -> Outcome {
        refuse(format!("the tunable parameters were not changed: {msg}"))
    }

    #[cold]
    #[inline(never)]
    fn invalid_value(&self, v: &Variable<M>, msg: String) -> Outcome {
        let (name, vr) = self.shown(v);
        refuse(format!("variable '{name}' (vr {vr}): {msg}"))
    }

    /// A value the model computed that may not reach the master (a non-finite Real).
    #[cold]
    #[inline(never)]
    fn not_finite(&self, v: &Variable<M>, x: &dyn fmt::Display) -> Outcome {
        let (name, vr) = self.shown(v);
        refuse(format!("outputs at t = {} cannot be computed: '{name}' (vr {vr}) = {x} is not finite", self.time))
    }

    /// How messages name `v` to this instance's master ([`crate::common::model::shown_name`]).
    pub(crate) fn shown(&self, v: &Variable<M>) -> (std::borrow::Cow<'static, str>, u32) {
        crate::common::model::shown_name(v, self.api, &self.model)
    }

    /// Look up every value reference, bring the outputs up to date, then read; a value that
    /// fails `valid` refuses the call and is not written.
    #[inline(always)]
    fn get_values<T: Copy + fmt::Display>(
        &mut self,
        t: BaseType,
        vrs: &[u32],
        out: &mut [T],
        read: impl Fn(&Variable<M>, &M) -> T,
        valid: impl Fn(T) -> bool,
    ) -> Outcome {
        let mut computed = false;
        for &vr in vrs {
            computed |= self.index.setting[self.lookup_index(t, vr)?].computed;
        }
        if computed {
            self.refresh()?;
        }
        for (&vr, o) in vrs.iter().zip(out.iter_mut()) {
            if let Some(v) = self.variable(t, vr) {
                let x = read(v, &self.model);
                if !valid(x) {
                    return self.not_finite(v, &x);
                }
                *o = x;
            }
        }
        Ok(())
    }

    /// Check every value (the value reference, whether it may be set now, `check`), then set
    /// them all.
    #[inline(always)]
    fn set_values<T: Copy + fmt::Debug>(
        &mut self,
        t: BaseType,
        vrs: &[u32],
        vals: &[T],
        check: impl Fn(&Variable<M>, T) -> Result<(), String>,
        read: impl Fn(&Access<M>, &M) -> T,
        apply: impl Fn(&Access<M>, &mut M, T),
    ) -> Outcome {
        let now = 1 << self.state as u16;
        let mut retunes = 0;
        for (&vr, &x) in vrs.iter().zip(vals) {
            let i = self.lookup_index(t, vr)?;
            let (v, setting) = (&M::VARIABLES[i], self.index.setting[i]);
            if setting.settable & now == 0 {
                return self.not_settable(v);
            }
            if let Err(msg) = check(v, x) {
                return self.invalid_value(v, msg);
            }
            retunes |= setting.retunes;
        }
        if retunes & now != 0 {
            return self.retune_with(t, vrs, vals, read, apply);
        }
        for (&vr, &x) in vrs.iter().zip(vals) {
            if let Some(v) = self.variable(t, vr) {
                apply(&v.access, &mut self.model, x);
            }
        }
        if !vrs.is_empty() {
            self.stale = true;
        }
        Ok(())
    }

    /// [`Self::set_values`] of checked values that set a tunable parameter during a run: the
    /// model checks the new set of parameters, and a refusal puts back the values this call set
    /// (kept on the stack: no allocation for up to 16; a longer call keeps a copy of the model).
    #[cold]
    #[inline(never)]
    fn retune_with<T: Copy>(
        &mut self,
        t: BaseType,
        vrs: &[u32],
        vals: &[T],
        read: impl Fn(&Access<M>, &M) -> T,
        apply: impl Fn(&Access<M>, &mut M, T),
    ) -> Outcome {
        let mut kept = [None; 16];
        let copy = (vrs.len() > kept.len()).then(|| self.model.clone());
        for (k, (&vr, &x)) in vrs.iter().zip(vals).enumerate() {
            if let Some(v) = self.variable(t, vr) {
                if k < kept.len() {
                    kept[k] = Some(read(&v.access, &self.model));
                }
                apply(&v.access, &mut self.model, x);
            }
        }
        if let Err(msg) = self.model.retune() {
            match copy {
                Some(model) => self.model = model,
                // In reverse: a value reference set twice gets its first old value.
                None => {
                    for (&vr, old) in vrs.iter().zip(kept).rev() {
                        if let (Some(v), Some(old)) = (self.variable(t, vr), old) {
                            apply(&v.access, &mut self.model, old);
                        }
                    }
                }
            }
            return Self::retune_refused(msg.0);
        }
        self.stale = true;
        Ok(())
    }

    /// `fmi2GetReal`; a value that is not finite refuses the call (the model could not compute
    /// it) and is not written.
    #[inline]
    pub fn get_real(&mut self, vrs: &[u32], out: &mut [f64]) -> Outcome {
        if self.index.reals.is_empty() {
            return self.get_real_sorted(vrs, out);
        }
        // As `get_values`, each value reference looked up in the table of Real entries.
        let mut any = 0;
        for &vr in vrs {
            match self.index.real_entry(vr) {
                Some(e) => any |= e.flags,
                None => return self.unknown(BaseType::Real, vr),
            }
        }
        if any & COMPUTED != 0 {
            self.refresh()?;
        }
        for (&vr, o) in vrs.iter().zip(out.iter_mut()) {
            if let Some(e) = self.index.real_entry(vr) {
                let x = if e.flags & INDEPENDENT != 0 { self.time } else { (e.get)(&self.model) };
                if !x.is_finite() {
                    return self.not_finite(&M::VARIABLES[e.index as usize], &x);
                }
                *o = x;
            }
        }
        Ok(())
    }

    /// [`Self::get_real`] without the table of Real entries (value references too large for it).
    #[inline(never)]
    fn get_real_sorted(&mut self, vrs: &[u32], out: &mut [f64]) -> Outcome {
        let time = self.time;
        self.get_values(
            BaseType::Real,
            vrs,
            out,
            move |v, m| match v.access {
                _ if v.causality == Causality::Independent => time,
                Access::Real { get, .. } => get(m),
                _ => f64::NAN,
            },
            f64::is_finite,
        )
    }

    /// `fmi2GetInteger` (Integer and Enumeration variables).
    pub fn get_integer(&mut self, vrs: &[u32], out: &mut [i32]) -> Outcome {
        self.get_values(
            BaseType::Integer,
            vrs,
            out,
            |v, m| match v.access {
                Access::Integer { get, .. } | Access::Enumeration { get, .. } => get(m),
                _ => 0,
            },
            |_| true,
        )
    }

    /// `fmi2GetBoolean`; writes 1 for true and 0 for false.
    pub fn get_boolean(&mut self, vrs: &[u32], out: &mut [i32]) -> Outcome {
        self.get_values(
            BaseType::Boolean,
            vrs,
            out,
            |v, m| match v.access {
                Access::Boolean { get, .. } => get(m) as i32,
                _ => 0,
            },
            |_| true,
        )
    }

    /// `fmi2SetReal`; NaN and infinities are refused. A Model Exchange instance also takes its
    /// continuous states by value reference where the standard allows it ([`Self::sets_states`]).
    #[inline]
    pub fn set_real(&mut self, vrs: &[u32], vals: &[f64]) -> Outcome {
        if self.sets_states() && vrs.iter().any(|&vr| crate::common::model::is_state::<M>(vr)) {
            return self.set_real_with_states(vrs, vals);
        }
        if self.index.reals.is_empty() {
            return self.set_real_sorted(vrs, vals);
        }
        // As `set_values`, each value reference looked up in the table of Real entries: one pass
        // checks them all (settable now, finite; a value reference without a variable is settable
        // nowhere), the refusal of the first that fails is found out of line, the next pass sets.
        let now = 1 << self.state as u16;
        let (mut settable, mut finite, mut retunes) = (now, true, 0);
        for (&vr, &x) in vrs.iter().zip(vals) {
            let (s, r) = self.index.reals.get(vr as usize).map_or((0, 0), |e| (e.settable, e.retunes));
            (settable, finite, retunes) = (settable & s, finite & x.is_finite(), retunes | r);
        }
        if settable == 0 || !finite {
            return self.set_real_refusal(vrs, vals);
        }
        if retunes & now != 0 {
            return self.retune_with(BaseType::Real, vrs, vals, Self::read_real, Self::apply_real);
        }
        for (&vr, &x) in vrs.iter().zip(vals) {
            if let Some(set) = self.index.reals.get(vr as usize).and_then(|e| e.set) {
                set(&mut self.model, x);
            }
        }
        if !vrs.is_empty() {
            self.stale = true;
        }
        Ok(())
    }

    /// The refusal of [`Self::set_real`]: the first value reference that fails the checks, in
    /// `set_values`' order (known, settable now, finite).
    #[cold]
    #[inline(never)]
    fn set_real_refusal(&self, vrs: &[u32], vals: &[f64]) -> Outcome {
        let now = 1 << self.state as u16;
        for (&vr, &x) in vrs.iter().zip(vals) {
            let Some(e) = self.index.real_entry(vr) else {
                return self.unknown(BaseType::Real, vr);
            };
            let v = &M::VARIABLES[e.index as usize];
            if e.settable & now == 0 {
                return self.not_settable(v);
            }
            if !x.is_finite() {
                return self.invalid_value(v, format!("value {x} is not finite"));
            }
        }
        Ok(())
    }

    /// [`Self::set_real`] without the table of Real entries (value references too large for it).
    #[inline(never)]
    fn set_real_sorted(&mut self, vrs: &[u32], vals: &[f64]) -> Outcome {
        self.set_values(
            BaseType::Real,
            vrs,
            vals,
            |_, x| {
                if x.is_finite() {
                    Ok(())
                } else {
                    Err(format!("value {x} is not finite"))
                }
            },
            Self::read_real,
            Self::apply_real,
        )
    }

    fn read_real(a: &Access<M>, m: &M) -> f64 {
        match a {
            Access::Real { get, .. } => get(m),
            _ => 0.0,
        }
    }

    fn apply_real(a: &Access<M>, m: &mut M, x: f64) {
        if let Access::Real { set: Some(set), .. } = a {
            set(m, x)
        }
    }

    /// `fmi2SetInteger`; Enumeration values must be among the items.
    pub fn set_integer(&mut self, vrs: &[u32], vals: &[i32]) -> Outcome {
        self.set_values(
            BaseType::Integer,
            vrs,
            vals,
            |v, x| match v.access {
                Access::Enumeration { type_name, .. } => match M::ENUMERATIONS.iter().find(|e| e.name == type_name) {
                    Some(e) if e.contains(x) => Ok(()),
                    _ => Err(format!("{x} is not an item of enumeration '{type_name}'")),
                },
                // A structural parameter sizes arrays: a value beyond its bounds has no table rows.
                _ if v.causality == Causality::StructuralParameter => {
                    let (lo, hi) = (v.min.unwrap_or(f64::MIN), v.max.unwrap_or(f64::MAX));
                    if (lo..=hi).contains(&f64::from(x)) {
                        Ok(())
                    } else {
                        Err(format!("{x} is outside [{lo}, {hi}]"))
                    }
                }
                _ => Ok(()),
            },
            |a, m| match a {
                Access::Integer { get, .. } | Access::Enumeration { get, .. } => get(m),
                _ => 0,
            },
            |a, m, x| match a {
                Access::Integer { set: Some(set), .. } | Access::Enumeration { set: Some(set), .. } => set(m, x),
                _ => {}
            },
        )
    }

    /// `fmi2SetBoolean`; nonzero is true.
    pub fn set_boolean(&mut self, vrs: &[u32], vals: &[i32]) -> Outcome {
        self.set_values(
            BaseType::Boolean,
            vrs,
            vals,
            |_, _| Ok(()),
            |a, m| match a {
                Access::Boolean { get, .. } => get(m) as i32,
                _ => 0,
            },
            |a, m, x| {
                if let Access::Boolean { set: Some(set), .. } = a {
                    set(m, x != 0)
                }
            },
        )
    }

    /// `fmi2GetString` / `fmi2SetString`: there are no String variables.
    pub fn string_access(&mut self, nvr: usize) -> Outcome {
        if nvr > 0 {
            return refuse("the model has no String variables".into());
        }
        Ok(())
    }

    /// `fmi2DoStep`: advance from `tc` (the instance time, within the clock's tolerance) by
    /// `h` > 0 ([`crate::common::clock::step_end`]).
    #[inline(always)]
    pub fn do_step(&mut self, tc: f64, h: f64) -> Outcome {
        let end = match step_end(self.time, tc, h, self.stop_time) {
            Ok(end) => end,
            Err(why) => return self.step_refused(why, tc, h),
        };
        if self.logger.is_enabled(Category::All) {
            self.trace_step(tc, h);
        }
        // The one notion of stale outputs: a model that steps from its outputs gets them computed
        // at `tc` from the current inputs (Model::do_step's contract), also when a get computed
        // them at the instance time, which may differ from `tc` by the clock's tolerance: a step
        // at `tc` samples at `tc`, whether or not the master read an output or restored a state.
        let outputs = if M::STEP_USES_OUTPUTS && (self.stale || self.time != tc) {
            let r = self.model.update_outputs(tc);
            self.stale = r.is_err();
            r
        } else {
            Ok(())
        };
        match outputs.map_or_else(|e| Verdict::Error(e.0), |()| self.model.do_step(tc, h)) {
            Verdict::Continue => {
                // Outputs are refreshed lazily at the next get: a Gauss–Seidel master sets new
                // inputs first, so computing them here would be wasted work.
                self.time = end;
                self.stale = true;
                Ok(())
            }
            Verdict::Terminate { reason } => self.step_ended(tc, h, reason),
            Verdict::Error(msg) => self.step_failed(tc, h, msg),
        }
    }

    /// The clock rule refused the step from `tc` by `h`.
    #[cold]
    #[inline(never)]
    fn step_refused(&self, why: crate::common::clock::StepRefused, tc: f64, h: f64) -> Outcome {
        refuse(why.message(self.time, tc, h))
    }

    /// The trace line of a step (logAll; the arguments are built only then).
    #[cold]
    #[inline(never)]
    fn trace_step(&self, tc: f64, h: f64) {
        self.trace(format_args!("{}: t={tc}, h={h}", self.current_name()));
    }

    #[cold]
    #[inline(never)]
    fn step_failed(&mut self, tc: f64, h: f64, msg: String) -> Outcome {
        // The clock stays at the instance time, which the clock rule took for `tc` (a point
        // within its tolerance may lie before the start time).
        self.state = S::StepFailed;
        refuse(format!("step from t={tc} with h={h} failed: {msg}"))
    }

    /// The model ended the simulation in the step from `tc` (FMI 2.0 §4.2.2): fmi2Discard, the
    /// state stays valid at `tc` (fmi2LastSuccessfulTime), fmi2Terminated is true, and only the
    /// functions of StepFailed remain (no further step).
    #[cold]
    #[inline(never)]
    fn step_ended(&mut self, tc: f64, h: f64, reason: String) -> Outcome {
        // As `step_failed`: the clock stays at the instance time.
        let now = self.time;
        self.state = S::StepFailed;
        self.stale = true;
        let message = match self.api {
            Api::Fmi2 => format!(
                "step from t={tc} with h={h} ended the simulation: {reason}; fmi2Terminated = fmi2True, results valid \
                 up to fmi2LastSuccessfulTime = {now}; no further step from this state: restore an FMU state taken \
                 before it (fmi2SetFMUstate) and step again (e.g. with shorter steps), or call fmi2Terminate"
            ),
            Api::Fmi3 => format!(
                "step from t={tc} with h={h} ended the simulation: {reason}; terminateSimulation = fmi3True, results \
                 valid up to lastSuccessfulTime = {now}; no further step from this state: restore an FMU state taken \
                 before it (fmi3SetFMUState) and step again (e.g. with shorter steps), or call fmi3Terminate"
            ),
        };
        self.ended = Some(reason);
        Err(Refusal::end(Status::Discard, message))
    }

    /// `fmi2SetRealInputDerivatives`: first derivatives of Real inputs for the next step
    /// (models with [`Model::CAN_INTERPOLATE_INPUTS`]; higher orders are refused).
    pub fn set_real_input_derivatives(&mut self, vrs: &[u32], orders: &[i32], vals: &[f64]) -> Outcome {
        if !M::CAN_INTERPOLATE_INPUTS {
            return Self::unsupported("canInterpolateInputs=false");
        }
        for ((&vr, &order), &x) in vrs.iter().zip(orders).zip(vals) {
            let v = self.lookup(BaseType::Real, vr)?;
            let problem = if v.causality != Causality::Input {
                Some(format!("is not an input (causality {})", v.causality.as_str()))
            } else if order != 1 {
                Some(format!("derivative order {order} is not supported (only 1)"))
            } else if !x.is_finite() {
                Some(format!("derivative {x} is not finite"))
            } else {
                None
            };
            if let Some(p) = problem {
                let (name, vr) = self.shown(v);
                return refuse(format!("variable '{name}' (vr {vr}): {p}"));
            }
        }
        for (&vr, &x) in vrs.iter().zip(vals) {
            self.model.set_input_derivative(vr, x);
        }
        Ok(())
    }

    /// An unsupported optional function (`why`: the capability flag that says so).
    pub fn unsupported<T>(why: &str) -> Outcome<T> {
        refuse(format!("not supported: {why}"))
    }

    /// `fmi2GetStatus`: there is never a pending asynchronous step.
    pub fn get_status(&self, kind: u32) -> Outcome<Status> {
        Err(Self::status_kind(kind))
    }

    /// `fmi2GetRealStatus`: fmi2LastSuccessfulTime is the current time (after a step that ended
    /// the simulation, its start).
    pub fn get_real_status(&self, kind: u32) -> Outcome<f64> {
        if kind == crate::ffi::fmi2StatusKind_fmi2LastSuccessfulTime {
            Ok(self.time)
        } else {
            Err(Self::status_kind(kind))
        }
    }

    /// `fmi2GetIntegerStatus`: no integer status is defined in FMI 2.0.
    pub fn get_integer_status(&self, kind: u32) -> Outcome<i32> {
        Err(Self::status_kind(kind))
    }

    /// `fmi2GetBooleanStatus`: fmi2Terminated is true once the model ended the simulation.
    pub fn get_boolean_status(&self, kind: u32) -> Outcome<bool> {
        if kind == crate::ffi::fmi2StatusKind_fmi2Terminated {
            Ok(self.ended.is_some())
        } else {
            Err(Self::status_kind(kind))
        }
    }

    /// `fmi2GetStringStatus`: fmi2PendingStatus is never available.
    pub fn get_string_status(&self, kind: u32) -> Outcome<()> {
        Err(Self::status_kind(kind))
    }

    /// The answer for a status kind a function cannot deliver.
    fn status_kind(kind: u32) -> Refusal {
        use crate::ffi as f;
        const DO_STEP: u32 = f::fmi2StatusKind_fmi2DoStepStatus;
        const PENDING: u32 = f::fmi2StatusKind_fmi2PendingStatus;
        const LAST_TIME: u32 = f::fmi2StatusKind_fmi2LastSuccessfulTime;
        const TERMINATED: u32 = f::fmi2StatusKind_fmi2Terminated;
        match kind {
            // FMI 2.0 §4.2.3: a status the FMU cannot deliver is answered with fmi2Discard.
            DO_STEP | PENDING => Refusal::discard("no asynchronous step (fmi2DoStep never returns fmi2Pending)"),
            LAST_TIME | TERMINATED => Refusal::discard(format!("status kind {kind} is not of this type")),
            _ => Refusal::error(format!("invalid status kind {kind}")),
        }
    }

    /// A snapshot of everything that evolves during a simulation.
    pub fn snapshot(&self) -> Snapshot<M> {
        Snapshot {
            model: self.model.clone(),
            time: self.time,
            start_time: self.start_time,
            stop_time: self.stop_time,
            tolerance: self.tolerance,
            state: self.state,
            stale: self.stale,
            ended: self.ended.clone(),
        }
    }

    /// Overwrite `snap` in place (reusing its allocations where `M::clone_from` can).
    pub fn snapshot_into(&self, snap: &mut Snapshot<M>) {
        snap.model.clone_from(&self.model);
        snap.time = self.time;
        snap.start_time = self.start_time;
        snap.stop_time = self.stop_time;
        snap.tolerance = self.tolerance;
        snap.state = self.state;
        snap.stale = self.stale;
        snap.ended.clone_from(&self.ended);
    }

    /// Restore `snap` after [`Snapshot::validate`]; a refused snapshot leaves the instance as it
    /// was. Outputs are recomputed before they are read.
    pub fn restore(&mut self, mut snap: Snapshot<M>) -> Result<(), String> {
        snap.validate()?;
        self.check_interface_of(snap.state)?;
        self.check_structure_of(&snap.model)?;
        self.model = snap.model;
        self.time = snap.time;
        self.start_time = snap.start_time;
        self.stop_time = snap.stop_time;
        self.tolerance = snap.tolerance;
        self.state = snap.state;
        self.stale = true;
        self.ended = snap.ended;
        self.event(format_args!("FMU state restored (t={}, {:?})", self.time, self.state));
        Ok(())
    }

    /// A state restores only into an instance whose structural parameters have the state's
    /// values (the arrays it holds have their sizes): an FMI 2.0 instance has their start values,
    /// an FMI 3.0 instance those set in Configuration Mode.
    fn check_structure_of(&self, model: &M) -> Result<(), String> {
        for v in M::VARIABLES.iter().filter(|v| v.causality == Causality::StructuralParameter) {
            if let Access::Integer { get, .. } = v.access {
                let (theirs, ours) = (get(model), get(&self.model));
                if theirs != ours {
                    let how = match self.api {
                        Api::Fmi2 => "an FMI 2.0 instance has its start value only",
                        Api::Fmi3 => "set it in Configuration Mode before restoring the state",
                    };
                    return Err(format!(
                        "the FMU state has structural parameter '{}' = {theirs}, this instance {ours} ({how})",
                        v.name
                    ));
                }
            }
        }
        Ok(())
    }

    /// Number of FMU states handed out and not yet freed.
    pub fn fmu_states(&self) -> usize {
        self.states.len()
    }

    fn not_ours(handle: fmi2FMUstate) -> Refusal {
        Refusal::error(format!(
            "FMUstate {handle:?} is not an FMU state of this instance (freed, of another instance or model, or \
             never handed out); not used"
        ))
    }

    fn registered(&self, handle: fmi2FMUstate) -> Outcome<&Snapshot<M>> {
        self.states.get(handle).ok_or_else(|| Self::not_ours(handle))
    }

    /// `fmi2GetFMUstate`: a new state into a NULL `*slot`, else overwrite the registered state
    /// there in place (FMI 2.0 lets the master pass an existing state to reuse).
    pub fn get_fmu_state(&mut self, slot: &mut fmi2FMUstate) -> Outcome {
        if slot.is_null() {
            let snap = self.snapshot();
            *slot = self.states.insert(snap);
            return Ok(());
        }
        // Moved out for the call, so the snapshot can borrow the rest of the instance.
        let mut states = std::mem::take(&mut self.states);
        let r = match states.get_mut(*slot) {
            Some(existing) => {
                self.snapshot_into(existing);
                Ok(())
            }
            None => Err(Self::not_ours(*slot)),
        };
        self.states = states;
        r
    }

    /// `fmi2SetFMUstate`: only a state of this instance, checked again before it is restored.
    pub fn set_fmu_state(&mut self, handle: fmi2FMUstate) -> Outcome {
        let snap = self.registered(handle)?.clone();
        self.restore(snap).map_err(|e| Refusal::error(format!("FMU state refused, instance unchanged: {e}")))
    }

    /// `fmi2FreeFMUstate`: frees `*slot` and sets it to NULL (NULL is ignored).
    pub fn free_fmu_state(&mut self, slot: &mut fmi2FMUstate) -> Outcome {
        if slot.is_null() {
            return Ok(());
        }
        if !self.states.remove(*slot) {
            return Err(Self::not_ours(*slot));
        }
        *slot = std::ptr::null_mut();
        Ok(())
    }

    /// `fmi2SerializedFMUstateSize`.
    pub fn serialized_fmu_state_size(&self, handle: fmi2FMUstate) -> Outcome<usize> {
        state::serialized_size(self.registered(handle)?).map_err(|e| Refusal::error(e.to_string()))
    }

    /// `fmi2SerializeFMUstate` into `buf` (`None` = the master passed NULL).
    pub fn serialize_fmu_state(&self, handle: fmi2FMUstate, buf: Option<&mut [u8]>) -> Outcome {
        let bytes = state::serialize(self.registered(handle)?).map_err(|e| Refusal::error(e.to_string()))?;
        let Some(out) = buf else {
            return refuse("argument 'serializedState' is NULL".into());
        };
        if out.len() < bytes.len() {
            return refuse(format!("buffer of {} bytes is too small, {} needed", out.len(), bytes.len()));
        }
        out[..bytes.len()].copy_from_slice(&bytes);
        Ok(())
    }

    /// `fmi2DeSerializeFMUstate`: a checked state into `*slot`, new or reusing the state there.
    pub fn de_serialize_fmu_state(&mut self, bytes: &[u8], slot: &mut fmi2FMUstate) -> Outcome {
        let snap = state::deserialize::<M>(bytes).map_err(|e| Refusal::error(e.to_string()))?;
        self.check_interface_of(snap.state).map_err(|e| Refusal::error(format!("FMU state refused: {e}")))?;
        if slot.is_null() {
            *slot = self.states.insert(snap);
            return Ok(());
        }
        match self.states.get_mut(*slot) {
            Some(existing) => {
                *existing = snap;
                Ok(())
            }
            None => Err(Self::not_ours(*slot)),
        }
    }
}
