//! The Model Exchange side of [`Instance`] (FMI 2.0 §3): time and continuous states set by the
//! master's integrator, derivatives, event indicators, event mode, and the directional
//! derivative of both interfaces. Each operation assumes its call-state rule holds
//! ([`crate::common::rules`]); the lengths and values of its arrays are checked here.

use super::{refuse, Instance, MachineState as S, Outcome, Refusal};
use crate::common::clock::check_clock;
use crate::common::machine::Interface;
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

    /// `fmi2GetDirectionalDerivative` (both interfaces): `dv_unknown = J · dv_known` with
    /// J = ∂unknowns/∂knowns at the current point; unknowns must be Real outputs or state
    /// derivatives, knowns Real inputs or continuous states, the seed finite.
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
                return refuse(format!(
                    "vUnknown_ref: '{}' (vr {vr}, causality {}) is neither an output nor a state derivative",
                    v.name,
                    v.causality.as_str()
                ));
            }
        }
        for (&vr, &seed) in knowns.iter().zip(dv_known) {
            let v = self.real_variable(vr, "vKnown_ref")?;
            if !(v.causality == Causality::Input || is_state::<M>(vr)) {
                return refuse(format!(
                    "vKnown_ref: '{}' (vr {vr}, causality {}) is neither an input nor a continuous state",
                    v.name,
                    v.causality.as_str()
                ));
            }
            if !seed.is_finite() {
                return refuse(format!("dvKnown for '{}' (vr {vr}) is {seed}, not finite", v.name));
            }
        }
        self.refresh()?;
        let t = self.time;
        let mut partials = [0.0; MAX_DEPENDENCIES];
        for (&u, out) in unknowns.iter().zip(dv_unknown.iter_mut()) {
            let v = self.real_variable(u, "vUnknown_ref")?;
            let partials = &mut partials[..v.depends_on.len()];
            if v.partials.is_none() && !v.depends_on.is_empty() {
                return refuse(format!("'{}' declares no partial derivatives", v.name));
            }
            if let Some(f) = v.partials {
                f(&self.model, t, v.depends_on, partials).map_err(|m| {
                    Refusal::error(format!(
                        "the partial derivatives of '{}' at t = {t} cannot be computed: {m}",
                        v.name
                    ))
                })?;
            }
            let mut sum = 0.0;
            for (&k, &seed) in knowns.iter().zip(dv_known) {
                // Against a known it does not depend on, the derivative is 0.
                if let Some(j) = v.depends_on.iter().position(|&d| d == k) {
                    sum += partials[j] * seed;
                }
            }
            if !sum.is_finite() {
                return refuse(format!("the directional derivative of '{}' at t = {t} is {sum}, not finite", v.name));
            }
            *out = sum;
        }
        Ok(())
    }
}
