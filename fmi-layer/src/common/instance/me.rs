//! The Model Exchange side of [`Instance`] (FMI 2.0 §3): time and continuous states set by the
//! master's integrator, derivatives, event indicators, event mode, and the directional
//! derivative of both interfaces. Each operation assumes its call-state rule holds
//! ([`crate::common::rules`]); the lengths and values of its arrays are checked here.

use super::{refuse, Instance, MachineState as S, Outcome, Refusal};
use crate::common::clock::check_clock;
use crate::common::machine::{Api, Interface};
use crate::common::model::{
    continuous_states, is_state, number_of_states, read_states, real_value, Model, ModelExchangeFns, Verdict,
};
use crate::common::state::{check_states, state_name};
use crate::common::variables::{BaseType, Causality, Variable, MAX_DEPENDENCIES};
use crate::ffi::Status;

/// What fmi2NewDiscreteStates reports (`fmi2EventInfo`): the model's request to end the
/// simulation and its next time event ([`Model::next_event_time`]); no further event iteration,
/// states and nominals unchanged.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct EventInfo {
    pub terminate_simulation: bool,
    pub next_event_time: Option<f64>,
}

impl<M: Model> Instance<M> {
    /// The interface the instance was instantiated for.
    pub fn interface(&self) -> Interface {
        self.interface
    }

    /// A snapshot taken in `state` may be restored into this instance: the states of one
    /// interface (StepComplete and StepFailed, EventMode and ContinuousTimeMode) not into the other.
    pub(crate) fn check_interface_of(&self, state: S) -> Result<(), String> {
        let ok = state.interface().is_none_or(|i| i == self.interface);
        if ok {
            Ok(())
        } else {
            Err(format!("the state was taken in {state:?}, which a {:?} instance never reaches", self.interface))
        }
    }

    /// The model's Model Exchange functions (an ME instance exists only for a model with them).
    fn me() -> Outcome<ModelExchangeFns<M>> {
        M::MODEL_EXCHANGE.ok_or_else(|| Refusal::error("not a Model Exchange FMU"))
    }

    fn check_len(what: &str, n: usize, expected: usize) -> Outcome {
        if n == expected {
            Ok(())
        } else {
            refuse(format!("{what} = {n}, but the model has {expected}"))
        }
    }

    /// `fmi2SetTime`: finite and not before the start time. Past the stop time is fine: an
    /// integrator with error control evaluates the derivatives beyond its output point and
    /// interpolates back (CVODE does).
    pub fn set_time(&mut self, time: f64) -> Outcome {
        check_clock(time, self.start_time).map_err(Refusal::error)?;
        self.time = time;
        self.stale = true;
        Ok(())
    }

    /// `fmi2SetContinuousStates`: `x` in the order of the state derivatives, every value finite;
    /// a refused vector leaves the state as it was.
    pub fn set_continuous_states(&mut self, x: &[f64]) -> Outcome {
        Self::check_len("nx", x.len(), number_of_states::<M>())?;
        check_states::<M>(x).map_err(|m| Refusal::error(format!("{m} at t = {}; states unchanged", self.time)))?;
        (Self::me()?.check_states)(&self.model, x)
            .map_err(|m| Refusal::error(format!("states refused at t = {}: {m}", self.time)))?;
        for ((_, s), &value) in continuous_states::<M>().zip(x) {
            if let Some(set) = M::VARIABLES[s].set_state {
                set(&mut self.model, value);
            }
        }
        self.stale = true;
        Ok(())
    }

    /// Whether fmi2SetReal (fmi3SetFloat64) may set a continuous state now: FMI 2.0 §3.2.3 in
    /// Continuous-Time Mode, FMI 3.0 §3.2 in Continuous-Time Mode and Event Mode.
    pub(crate) fn sets_states(&self) -> bool {
        match self.state {
            S::ContinuousTimeMode => true,
            S::EventMode => self.api == crate::common::machine::Api::Fmi3,
            _ => false,
        }
    }

    /// fmi2SetReal of continuous states (and other variables): the other values as any set, then
    /// the states as one fmi2SetContinuousStates of the current vector with them replaced (the
    /// same checks; a refused state leaves the states unchanged).
    #[cold]
    #[inline(never)]
    pub(crate) fn set_real_with_states(&mut self, vrs: &[u32], vals: &[f64]) -> Outcome {
        let mut x = vec![0.0; number_of_states::<M>()];
        read_states(&self.model, &mut x);
        let (mut rest, mut rest_vals) = (Vec::new(), Vec::new());
        for (&vr, &v) in vrs.iter().zip(vals) {
            match continuous_states::<M>().position(|(_, s)| M::VARIABLES[s].value_reference == vr) {
                Some(k) => x[k] = v,
                None => {
                    rest.push(vr);
                    rest_vals.push(v);
                }
            }
        }
        if !rest.is_empty() {
            self.set_real(&rest, &rest_vals)?;
        }
        self.set_continuous_states(&x)
    }

    /// `fmi2GetContinuousStates`: the states' getters.
    pub fn get_continuous_states(&mut self, x: &mut [f64]) -> Outcome {
        Self::check_len("nx", x.len(), number_of_states::<M>())?;
        read_states(&self.model, x);
        Ok(())
    }

    /// `fmi2GetNominalsOfContinuousStates`: the states' `nominal` (1 if none is declared).
    pub fn get_nominals(&mut self, x: &mut [f64]) -> Outcome {
        Self::check_len("nx", x.len(), number_of_states::<M>())?;
        for ((_, s), out) in continuous_states::<M>().zip(x) {
            *out = M::VARIABLES[s].nominal.unwrap_or(1.0);
        }
        Ok(())
    }

    /// `fmi2GetDerivatives` at the instance time: the state derivatives' getters, the outputs
    /// brought up to date first; a non-finite derivative refuses the call.
    pub fn get_derivatives(&mut self, dx: &mut [f64]) -> Outcome {
        Self::check_len("nx", dx.len(), number_of_states::<M>())?;
        let t = self.time;
        self.refresh()?;
        for ((d, _), out) in continuous_states::<M>().zip(dx.iter_mut()) {
            *out = real_value(&M::VARIABLES[d], &self.model);
        }
        if let Some(k) = dx.iter().position(|v| !v.is_finite()) {
            return refuse(format!("the derivative of '{}' at t = {t} is {}, not finite", state_name::<M>(k), dx[k]));
        }
        Ok(())
    }

    /// `fmi2GetEventIndicators` at the instance time.
    pub fn get_event_indicators(&mut self, z: &mut [f64]) -> Outcome {
        let me = Self::me()?;
        Self::check_len("ni", z.len(), me.number_of_event_indicators)?;
        let t = self.time;
        (me.event_indicators)(&mut self.model, t, z)
            .map_err(|m| Refusal::error(format!("event indicators at t = {t}: {m}")))
    }

    /// `fmi2EnterEventMode`.
    pub fn enter_event_mode(&mut self) -> Outcome {
        self.state = S::EventMode;
        self.event(format_args!("entered event mode at t={}", self.time));
        Ok(())
    }

    /// `fmi2EnterContinuousTimeMode`.
    pub fn enter_continuous_time_mode(&mut self) -> Outcome {
        self.state = S::ContinuousTimeMode;
        self.event(format_args!("entered continuous-time mode at t={}", self.time));
        Ok(())
    }

    /// The answer of the model at an event or after an integrator step: [`Verdict::Terminate`]
    /// asks the master to end the simulation. The reason comes back as an fmi2Warning (so the
    /// call's status says that the simulation cannot go on) after `write` has stored the flags;
    /// it is logged once per instance, later requests only answer with the status (a master
    /// that ignores terminateSimulation would otherwise flood its log).
    fn verdict(&mut self, asked: Verdict, write: impl FnOnce(bool)) -> Outcome {
        match asked {
            Verdict::Continue => {
                write(false);
                self.stale = true;
                Ok(())
            }
            Verdict::Terminate { reason } => {
                write(true);
                self.stale = true;
                if std::mem::replace(&mut self.end_told, true) {
                    Err(Refusal::quiet(Status::Warning))
                } else {
                    Err(Refusal::end(Status::Warning, format!("terminateSimulation: {reason}")))
                }
            }
            Verdict::Error(m) => refuse(format!("at t = {}: {m}", self.time)),
        }
    }

    /// `fmi2NewDiscreteStates`: the model's event update and its next time event; no further
    /// event iteration, states and nominals unchanged. A next event time that is not finite or
    /// not after the instance time would stall the master: the call is refused instead.
    pub fn new_discrete_states(&mut self, out: &mut EventInfo) -> Outcome {
        let me = Self::me()?;
        let asked = (me.event_update)(&mut self.model, self.time);
        let next = (me.next_event_time)(&self.model);
        let t = self.time;
        if !matches!(asked, Verdict::Error(_)) {
            if let Some(te) = next.filter(|te| !(te.is_finite() && *te > t)) {
                *out = EventInfo::default();
                return refuse(format!("the model's next time event {te} is not finite and after t = {t}"));
            }
        }
        self.verdict(asked, |terminate| *out = EventInfo { terminate_simulation: terminate, next_event_time: next })
    }

    /// `fmi2CompletedIntegratorStep`: `(enterEventMode, terminateSimulation)`; the model never asks
    /// for step events.
    pub fn completed_integrator_step(&mut self, out: &mut (bool, bool)) -> Outcome {
        let asked = (Self::me()?.completed_integrator_step)(&mut self.model, self.time);
        self.verdict(asked, |terminate| *out = (false, terminate))
    }

    fn real_variable(&self, vr: u32, role: &str) -> Outcome<&'static Variable<M>> {
        self.lookup(BaseType::Real, vr).map_err(|r| Refusal::error(format!("{role}: {}", r.message)))
    }

    /// The state's name in the words of the instance's FMI version.
    fn mode_name(&self) -> &'static str {
        match (self.state, self.api) {
            (S::Instantiated, _) => "Instantiated",
            (S::InitializationMode, _) => "Initialization Mode",
            (S::StepComplete, Api::Fmi2) => "Step Complete",
            (S::StepComplete, Api::Fmi3) => "Step Mode",
            (S::StepFailed, _) => "the state after a refused or discarded step",
            (S::Terminated, _) => "Terminated",
            (S::Fatal, _) => "the fatal state",
            (S::EventMode, _) => "Event Mode",
            (S::ContinuousTimeMode, _) => "Continuous-Time Mode",
            (S::ConfigurationMode, _) => "Configuration Mode",
        }
    }

    /// Whether the Real parameter at `index` of `M::VARIABLES` is a known of the derivative
    /// functions now: the knowns are what the master can change in the current state (FMI 3.0
    /// §2.2.12, FMI 2.0 §2.1.9), and which those are per state the `ModelStructure` says (FMI 3.0
    /// §2.4.8, FMI 2.0 §2.2.8, `dependencies`).
    /// - FMI 2.0: in Initialization Mode (the knowns of the InitialUnknowns: inputs, variables with
    ///   initial = exact, the independent variable), never after it (the knowns of Outputs and
    ///   Derivatives are the inputs, the continuous states and the independent variable).
    /// - FMI 3.0: where it can be set: in Initialization Mode any parameter (§2.3.3), in Event Mode
    ///   and Step Mode a tunable one (§2.3.5, §4.2.1), in Continuous-Time Mode none (§3.2.1), nor
    ///   after a refused step or fmi3Terminate.
    pub fn parameter_known(&self, index: usize) -> Result<(), String> {
        let v = &M::VARIABLES[index];
        let ((name, vr), mode) = (self.shown(v), self.mode_name());
        if v.causality != Causality::Parameter || v.base_type() != BaseType::Real {
            return Err(format!("vKnown_ref: '{name}' (vr {vr}) is not a Real parameter"));
        }
        let settable = self.index.setting[index].settable & (1 << self.state as u16) != 0;
        let why = match self.api {
            Api::Fmi2 if self.state == S::InitializationMode && settable => return Ok(()),
            Api::Fmi2 => format!(
                "FMI 2.0 counts parameters among the knowns in Initialization Mode only (§2.1.9, §2.2.8: the \
                 knowns of the InitialUnknowns); in {mode} the knowns are the inputs, the continuous states and \
                 the independent variable"
            ),
            Api::Fmi3 if settable => return Ok(()),
            Api::Fmi3 => {
                let rule = "the knowns are the variables the importer can change in the current state (FMI 3.0 \
                            §2.2.12, §2.4.8)";
                match self.state {
                    S::ContinuousTimeMode => format!(
                        "in Continuous-Time Mode no parameter can be set (§3.2.1), and {rule}; a tunable one is a \
                         known in Event Mode, every one in Initialization Mode"
                    ),
                    S::StepComplete | S::EventMode => format!(
                        "it is {} and after Initialization Mode only tunable parameters can be set (§2.3.5, \
                         §4.2.1), and {rule}; it is a known in Initialization Mode",
                        v.variability.as_str()
                    ),
                    _ => format!("no parameter can be set in {mode}, and {rule}"),
                }
            }
        };
        Err(format!("vKnown_ref: '{name}' (vr {vr}) is a parameter, not a known in {mode}: {why}"))
    }

    /// A known of the derivative functions: a Real input, continuous state or the independent
    /// variable, or a Real parameter where [`Self::parameter_known`] lets it be one.
    fn check_known(&self, vr: u32) -> Outcome<&'static Variable<M>> {
        let index =
            self.lookup_index(BaseType::Real, vr).map_err(|r| Refusal::error(format!("vKnown_ref: {}", r.message)))?;
        let v = &M::VARIABLES[index];
        match v.causality {
            Causality::Input | Causality::Independent => Ok(v),
            _ if is_state::<M>(vr) => Ok(v),
            Causality::Parameter => self.parameter_known(index).map(|()| v).map_err(Refusal::error),
            _ => {
                let (name, vr) = self.shown(v);
                refuse(format!(
                    "vKnown_ref: '{name}' (vr {vr}, causality {}) is neither an input nor a continuous state (nor \
                     a parameter or the independent variable)",
                    v.causality.as_str()
                ))
            }
        }
    }

    /// The partial derivative of `v` against the known `k` (value reference `k_vr`) beyond its
    /// `depends_on`: against the independent variable or a parameter the `ModelStructure` lists
    /// for it, from its [`Variable::partials`]; `None` for any other known (a partial that is
    /// identically zero).
    #[inline(never)]
    fn listed_partial(&self, v: &Variable<M>, k_vr: u32, t: f64) -> Outcome<Option<f64>> {
        let Some(k) = self.variable(BaseType::Real, k_vr) else { return Ok(None) };
        if !matches!(k.causality, Causality::Independent | Causality::Parameter) || !v.lists_known(k) {
            return Ok(None);
        }
        let Some(f) = v.partials else {
            return refuse(format!(
                "'{}' declares no partial derivatives (against '{}')",
                self.shown(v).0,
                self.shown(k).0
            ));
        };
        let mut out = [f64::NAN];
        f(&self.model, t, &[k_vr], &mut out).map_err(|m| {
            Refusal::error(format!(
                "the partial derivative of '{}' against '{}' at t = {t} cannot be computed: {m}",
                self.shown(v).0,
                self.shown(k).0
            ))
        })?;
        Ok(Some(out[0]))
    }

    /// `fmi2GetDirectionalDerivative` (both interfaces), and through [`crate::fmi3::values`]
    /// `fmi3GetDirectionalDerivative` and `fmi3GetAdjointDerivative`: `dv_unknown = J · dv_known`
    /// with J = ∂unknowns/∂knowns at the current point; unknowns must be Real outputs or state
    /// derivatives, knowns Real inputs, continuous states, the independent variable or (where
    /// [`Self::parameter_known`] says so) Real parameters, the seed finite. A known the
    /// `ModelStructure` does not list for an unknown has the partial 0 (FMI 3.0 §2.4.8); the
    /// others come from the unknown's [`Variable::partials`].
    pub fn get_directional_derivative(
        &mut self,
        unknowns: &[u32],
        knowns: &[u32],
        dv_known: &[f64],
        dv_unknown: &mut [f64],
    ) -> Outcome {
        if !M::PROVIDES_DIRECTIONAL_DERIVATIVE {
            return Self::unsupported("providesDirectionalDerivative=false");
        }
        for &vr in unknowns {
            let v = self.real_variable(vr, "vUnknown_ref")?;
            if !(v.causality == Causality::Output || v.is_derivative()) {
                let (name, vr) = self.shown(v);
                return refuse(format!(
                    "vUnknown_ref: '{name}' (vr {vr}, causality {}) is neither an output nor a state derivative",
                    v.causality.as_str()
                ));
            }
        }
        for (&vr, &seed) in knowns.iter().zip(dv_known) {
            let v = self.check_known(vr)?;
            if !seed.is_finite() {
                let (name, vr) = self.shown(v);
                return refuse(format!("dvKnown for '{name}' (vr {vr}) is {seed}, not finite"));
            }
        }
        self.refresh()?;
        let t = self.time;
        let mut partials = [0.0; MAX_DEPENDENCIES];
        for (&u, out) in unknowns.iter().zip(dv_unknown.iter_mut()) {
            let v = self.real_variable(u, "vUnknown_ref")?;
            let partials = &mut partials[..v.depends_on.len()];
            if v.partials.is_none() && !v.depends_on.is_empty() {
                return refuse(format!("'{}' declares no partial derivatives", self.shown(v).0));
            }
            if let Some(f) = v.partials {
                f(&self.model, t, v.depends_on, partials).map_err(|m| {
                    Refusal::error(format!(
                        "the partial derivatives of '{}' at t = {t} cannot be computed: {m}",
                        self.shown(v).0
                    ))
                })?;
            }
            let mut sum = 0.0;
            for (&k, &seed) in knowns.iter().zip(dv_known) {
                if let Some(j) = v.depends_on.iter().position(|&d| d == k) {
                    sum += partials[j] * seed;
                } else if let Some(d) = self.listed_partial(v, k, t)? {
                    sum += d * seed;
                }
                // Against a known it does not depend on, the derivative is 0.
            }
            if !sum.is_finite() {
                let name = self.shown(v).0;
                return refuse(format!("the directional derivative of '{name}' at t = {t} is {sum}, not finite"));
            }
            *out = sum;
        }
        Ok(())
    }
}
