//! The trait a model implements to be exported as an FMU (FMI 2.0 and 3.0 Co-Simulation, and Model
//! Exchange for models that opt in).

use crate::common::guid::Guid;
pub use crate::common::outcome::{ModelResult, Refused, Verdict};
use std::borrow::Cow;

use crate::common::machine::Api;
use crate::common::variables::{
    Access, BaseType, Causality, Dim, EnumerationType, Initial, Unit, Variability, Variable,
};

/// `DefaultExperiment` of the model description.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DefaultExperiment {
    pub start_time: f64,
    pub stop_time: f64,
    pub step_size: f64,
    pub tolerance: Option<f64>,
}

/// A model: plain data plus a static variable table. Every model is a co-simulation unit; one
/// that implements [`ModelExchange`] too (and says so with [`Model::MODEL_EXCHANGE`]) is also a
/// Model Exchange FMU.
pub trait Model: Default + Clone + Send + serde::Serialize + serde::de::DeserializeOwned + 'static {
    const MODEL_IDENTIFIER: &'static str;
    const MODEL_NAME: &'static str;
    /// Fixed, or fingerprinted from the model description; [`crate::common::guid()`] gives the text
    /// (checked at fmi2Instantiate, written to the XML and to serialized FMU states).
    const GUID: Guid;
    const DESCRIPTION: &'static str;
    const VARIABLES: &'static [Variable<Self>];
    const UNITS: &'static [Unit];
    const ENUMERATIONS: &'static [EnumerationType];
    const DEFAULT_EXPERIMENT: DefaultExperiment;
    /// Whether [`Model::do_step`] starts from the outputs (see there); false spares a model
    /// whose step needs only its state an output evaluation per step.
    const STEP_USES_OUTPUTS: bool = false;
    /// `generationTool` of the model description.
    const GENERATION_TOOL: &'static str = concat!("fmi-layer ", env!("CARGO_PKG_VERSION"));
    /// `author`, `version`, `copyright` and `license` of the model description.
    const ABOUT: crate::common::text::About = crate::common::text::About::NONE;

    /// At fmi2ExitInitializationMode: validate parameters and set the initial state from them.
    /// `Err(message naming the parameter)` refuses initialization.
    fn initialize(&mut self, start_time: f64) -> ModelResult;

    /// After fmi2SetReal/Integer/Boolean changed tunable parameters in Step Complete or Event
    /// Mode: validate every parameter (rules that tie two of them included) and make the new
    /// values act from the next step or event on (outputs are recomputed before they are read).
    /// `Err(message)` refuses the call with fmi2Error; the layer then puts the whole model back as
    /// it was before the call. A model with tunable parameters must implement it.
    fn retune(&mut self) -> ModelResult {
        Err("this model has no tunable parameters".into())
    }

    /// Recompute outputs that depend on inputs/state at `time`. Called lazily by the layer.
    /// `Err(message)` when they cannot be computed (e.g. not finite): the get that asked for them
    /// fails with fmi2Error instead of handing garbage to the master. Must not allocate on success.
    fn update_outputs(&mut self, time: f64) -> ModelResult;

    /// Advance from `time` to `time + step` with inputs held (or extrapolated with the rates of
    /// [`Model::set_input_derivative`]). With [`Model::STEP_USES_OUTPUTS`] the layer calls it
    /// with the outputs up to date at `time` ([`Model::update_outputs`] has run since the inputs
    /// last changed), so a model whose step starts from its outputs (a sampled controller) need
    /// not track that itself. [`Verdict::Terminate`] ends the simulation at `time` (fmi2Discard),
    /// [`Verdict::Error`] refuses the step; either leaves the state at `time`. Must not allocate
    /// when it continues.
    fn do_step(&mut self, time: f64, step: f64) -> Verdict;

    /// Check a model value restored from an FMU state (fmi2SetFMUstate, fmi2DeSerializeFMUstate)
    /// with the rules of initialization and simulation: shapes the variable getters rely on,
    /// finite states within their limits, consistency with the parameters. The rules must be
    /// those of the set functions: every state a simulation reaches with fmi2OK is accepted
    /// (the admissible set is defined once and shared by both). `initialized` tells
    /// whether the state was taken after fmi2ExitInitializationMode. The model may also rebuild
    /// data derived from the rest (caches, scratch) instead of trusting it. The layer checks
    /// afterwards that inputs and parameters are finite and enumeration values among the items,
    /// and recomputes the outputs before they are read. `Err(message)` refuses the state.
    fn restored(&mut self, _initialized: bool) -> ModelResult {
        Ok(())
    }

    /// `canInterpolateInputs`: the model extrapolates Real inputs linearly over a step from the
    /// first derivatives a master passes with `fmi2SetRealInputDerivatives`.
    const CAN_INTERPOLATE_INPUTS: bool = false;

    /// The first time derivative of the Real input `vr` (validated by the layer: an input, order 1,
    /// finite), for the next `do_step` only: the model drops it after that step.
    fn set_input_derivative(&mut self, _vr: u32, _rate: f64) {}

    /// `providesDirectionalDerivative` (both interfaces): every output and state derivative with
    /// dependencies declares its exact [`Variable::partials`] (checked by [`validate_table`]).
    const PROVIDES_DIRECTIONAL_DERIVATIVE: bool = false;

    /// The model's Model Exchange side: `Some(ModelExchangeFns::of())` for a model that
    /// implements [`ModelExchange`] (`<ModelExchange>` in the XML, fmi2Instantiate with
    /// fmi2ModelExchange accepted); `None`, a co-simulation unit only.
    const MODEL_EXCHANGE: Option<ModelExchangeFns<Self>> = None;
}

/// A model that is also a Model Exchange FMU (FMI 2.0 §3). Its continuous states are the
/// variables named by the `derivative_of` of the state derivatives in `VARIABLES`, in the order of
/// those derivatives ([`continuous_states`]): the layer reads them and their derivatives with the
/// getters, writes them with the states' `set_state`, and takes their nominals from `nominal`.
/// Opt in with [`Model::MODEL_EXCHANGE`].
pub trait ModelExchange: Model {
    /// `numberOfEventIndicators`: the length of every slice of [`Self::get_event_indicators`].
    const NUMBER_OF_EVENT_INDICATORS: usize;

    /// At fmi2ExitInitializationMode of a Model Exchange instance, after [`Model::initialize`]:
    /// validate what only Model Exchange uses. `Err(message)` refuses initialization.
    fn initialize_model_exchange(&mut self) -> ModelResult;

    /// fmi2GetEventIndicators at `time`: a sign change of one of them is a state event.
    fn get_event_indicators(&mut self, time: f64, z: &mut [f64]) -> ModelResult;

    /// fmi2NewDiscreteStates at `time` (an event: a crossing of an event indicator, a time event,
    /// or the first event iteration after initialization). [`Verdict::Terminate`] ends the
    /// simulation: terminateSimulation = fmi2True, and the reason is logged (once per instance).
    fn event_update(&mut self, time: f64) -> Verdict;

    /// The next time event, asked after every [`Self::event_update`] (fmi2NewDiscreteStates's
    /// `nextEventTimeDefined`/`nextEventTime`): `Some(t)` with `t` finite and after the event's
    /// time makes the master enter event mode at `t`; `None`, no time event.
    fn next_event_time(&self) -> Option<f64>;

    /// fmi2CompletedIntegratorStep at `time`: [`Verdict::Terminate`] ends the simulation as in
    /// [`Self::event_update`].
    fn completed_integrator_step(&mut self, time: f64) -> Verdict;

    /// The model's rule for a continuous state vector (in the order of [`continuous_states`]),
    /// beyond the layer's (every value finite): fmi2SetContinuousStates refuses a vector it
    /// refuses, and so does the restore of an FMU state (one admissible set for both).
    fn check_states(&self, x: &[f64]) -> ModelResult;
}

/// The Model Exchange functions of a [`ModelExchange`] model, for the layer generic over
/// [`Model`] (the value of [`Model::MODEL_EXCHANGE`]).
pub struct ModelExchangeFns<M> {
    pub number_of_event_indicators: usize,
    pub initialize: fn(&mut M) -> ModelResult,
    pub event_indicators: fn(&mut M, f64, &mut [f64]) -> ModelResult,
    pub event_update: fn(&mut M, f64) -> Verdict,
    pub next_event_time: fn(&M) -> Option<f64>,
    pub completed_integrator_step: fn(&mut M, f64) -> Verdict,
    pub check_states: fn(&M, &[f64]) -> ModelResult,
}

impl<M: ModelExchange> ModelExchangeFns<M> {
    /// The functions of `M`'s [`ModelExchange`] implementation.
    pub const fn of() -> Self {
        ModelExchangeFns {
            number_of_event_indicators: M::NUMBER_OF_EVENT_INDICATORS,
            initialize: M::initialize_model_exchange,
            event_indicators: M::get_event_indicators,
            event_update: M::event_update,
            next_event_time: M::next_event_time,
            completed_integrator_step: M::completed_integrator_step,
            check_states: M::check_states,
        }
    }
}

// Manual impls: derives would needlessly require `M: Clone`.
impl<M> Clone for ModelExchangeFns<M> {
    fn clone(&self) -> Self {
        *self
    }
}
impl<M> Copy for ModelExchangeFns<M> {}

/// Whether `M` is also a Model Exchange FMU.
pub const fn has_model_exchange<M: Model>() -> bool {
    M::MODEL_EXCHANGE.is_some()
}

/// `numberOfEventIndicators` of `M` (0 without Model Exchange).
pub const fn number_of_event_indicators<M: Model>() -> usize {
    match M::MODEL_EXCHANGE {
        Some(me) => me.number_of_event_indicators,
        None => 0,
    }
}

/// The continuous states of `M`: `(index of the state derivative, index of its state)` in
/// `M::VARIABLES`, in the order of the derivatives (the order of every ME state vector).
pub fn continuous_states<M: Model>() -> impl Iterator<Item = (usize, usize)> {
    M::VARIABLES.iter().enumerate().filter_map(|(i, v)| {
        let state = v.derivative_of?;
        M::VARIABLES.iter().position(|s| s.value_reference == state && s.base_type() == BaseType::Real).map(|k| (i, k))
    })
}

/// The value of a Real variable (NaN for another type: states and derivatives are Real, as
/// [`validate_table`] checks).
pub(crate) fn real_value<M>(v: &Variable<M>, model: &M) -> f64 {
    match v.access {
        Access::Real { get, .. } => get(model),
        _ => f64::NAN,
    }
}

/// The continuous state vector of `model` (fmi2GetContinuousStates) into `x`.
pub(crate) fn read_states<M: Model>(model: &M, x: &mut [f64]) {
    for ((_, s), out) in continuous_states::<M>().zip(x) {
        *out = real_value(&M::VARIABLES[s], model);
    }
}

/// The number of continuous states of `M`.
pub fn number_of_states<M: Model>() -> usize {
    M::VARIABLES.iter().filter(|v| v.is_derivative()).count()
}

/// Whether the Real value reference `vr` is a continuous state of `M`.
pub(crate) fn is_state<M: Model>(vr: u32) -> bool {
    M::VARIABLES.iter().any(|v| v.derivative_of == Some(vr))
}

/// Whether `v` is an unknown of initialization (FMI 2.0 §2.2.8): an output, continuous state or
/// state derivative whose initial value is approx or calculated, or a calculated parameter.
pub fn is_initial_unknown<M: Model>(v: &Variable<M>) -> bool {
    let state = v.base_type() == BaseType::Real && is_state::<M>(v.value_reference);
    let computed = v.effective_initial() != Some(Initial::Exact);
    ((v.causality == Causality::Output || v.is_derivative() || state) && computed)
        || v.causality == Causality::CalculatedParameter
}

/// The 0-based index of the exact-initial parameter `name` of `M`.
pub(crate) fn parameter_index<M: Model>(name: &str) -> Result<usize, String> {
    M::VARIABLES
        .iter()
        .position(|p| {
            p.name == name && p.causality == Causality::Parameter && p.effective_initial() == Some(Initial::Exact)
        })
        .ok_or_else(|| format!("initial_depends_on '{name}' is not an exact-initial parameter"))
}

/// Start value of a variable read from `M::default()`, for the XML.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Value {
    Real(f64),
    Integer(i32),
    Boolean(bool),
}

/// Read the current value of `v` from `model`.
pub fn value_of<M>(v: &Variable<M>, model: &M) -> Value {
    match v.access {
        Access::Real { get, .. } => Value::Real(get(model)),
        Access::Integer { get, .. } | Access::Enumeration { get, .. } => Value::Integer(get(model)),
        Access::Boolean { get, .. } => Value::Boolean(get(model)),
    }
}

/// The value of the structural parameter at `index` of the table in `model` (0 if it is no
/// Integer variable, which the FMI 3.0 view rules out).
pub fn structural_value<M: Model>(index: usize, model: &M) -> usize {
    match M::VARIABLES[index].access {
        Access::Integer { get, .. } => usize::try_from(get(model)).unwrap_or(0),
        _ => 0,
    }
}

/// The name and value reference by which a message names `v` to the master of an `api`
/// instance. FMI 2.0: its own. FMI 3.0 names an element of an array by the array's value
/// reference and the element's indices at the array's current size in `model`, as its model
/// description does: `'c0[1,3]'` and the value reference of `c0` at m = 3, not the table row's.
pub fn shown_name<M: Model>(v: &Variable<M>, api: Api, model: &M) -> (Cow<'static, str>, u32) {
    let own = (Cow::Borrowed(v.name), v.value_reference);
    let Some(e) = v.element_of.filter(|_| api == Api::Fmi3) else { return own };
    let same_array = |w: &&Variable<M>| w.element_of.is_some_and(|f| f.array == e.array && f.index == 0);
    let Some(first) = M::VARIABLES.iter().find(same_array) else { return own };
    let name = match e.dims {
        Some([_, cols]) => {
            let cols = match cols {
                Dim::Fixed(n) => n,
                Dim::Parameter(vr) => M::VARIABLES
                    .iter()
                    .position(|w| w.value_reference == vr && w.causality == Causality::StructuralParameter)
                    .map_or(0, |i| structural_value(i, model)),
            }
            .max(1);
            Cow::Owned(format!("{}[{},{}]", e.array, e.index / cols + 1, e.index % cols + 1))
        }
        None => Cow::Borrowed(v.name),
    };
    (name, first.value_reference)
}

/// The variables both FMI versions have: the table but its [`Variable::fmi3_only`] variables,
/// which come last ([`validate_table`]), so positions are the table's.
pub fn shared_variables<M: Model>() -> &'static [Variable<M>] {
    let n = M::VARIABLES.iter().position(|v| v.fmi3_only).unwrap_or(M::VARIABLES.len());
    &M::VARIABLES[..n]
}

/// Check the static description of `M` for consistency: unique names and value references
/// (per base type), known units and enumeration types, legal causality/variability/initial
/// combinations, setters where FMI lets the importer set, `depends_on` naming inputs, start
/// values inside `[min, max]` and among the enumeration items, and (with
/// `PROVIDES_DIRECTIONAL_DERIVATIVE`) partial derivatives on every unknown with a listed known.
pub fn validate_table<M: Model>() -> Result<(), String> {
    let vars = M::VARIABLES;
    if M::MODEL_IDENTIFIER.is_empty() || M::GUID.text().is_empty() {
        return Err("MODEL_IDENTIFIER and GUID must not be empty".into());
    }
    for (i, u) in M::UNITS.iter().enumerate() {
        if M::UNITS[..i].iter().any(|o| o.name == u.name) {
            return Err(format!("duplicate unit '{}'", u.name));
        }
        if !(u.factor.is_finite() && u.factor != 0.0) {
            return Err(format!("unit '{}': factor must be finite and nonzero", u.name));
        }
        if u.display.is_some_and(|d| d.name.is_empty() || !(d.factor.is_finite() && d.factor != 0.0)) {
            return Err(format!("unit '{}': a display unit needs a name and a finite nonzero factor", u.name));
        }
    }
    for (i, e) in M::ENUMERATIONS.iter().enumerate() {
        if M::ENUMERATIONS[..i].iter().any(|o| o.name == e.name) {
            return Err(format!("duplicate enumeration type '{}'", e.name));
        }
        if e.items.is_empty() {
            return Err(format!("enumeration type '{}' has no items", e.name));
        }
        for (j, it) in e.items.iter().enumerate() {
            if e.items[..j].iter().any(|o| o.value == it.value || o.name == it.name) {
                return Err(format!("enumeration type '{}': duplicate item '{}'", e.name, it.name));
            }
        }
    }
    let default = M::default();
    for (i, v) in vars.iter().enumerate() {
        let err = |msg: &str| Err(format!("variable '{}' (vr {}): {msg}", v.name, v.value_reference));
        if !v.fmi3_only && vars[..i].iter().any(|o| o.fmi3_only) {
            return err("the FMI 3.0-only variables must come last (FMI 2.0 numbers its variables by position)");
        }
        if v.name.is_empty() {
            return Err(format!("variable #{} has an empty name", i + 1));
        }
        if vars[..i].iter().any(|o| o.name == v.name) {
            return err("duplicate name");
        }
        if vars[..i].iter().any(|o| o.value_reference == v.value_reference && o.base_type() == v.base_type()) {
            return err("duplicate value reference for this base type");
        }
        use Causality as C;
        use Variability as V;
        let combo_ok = match v.causality {
            C::Parameter | C::CalculatedParameter => matches!(v.variability, V::Fixed | V::Tunable),
            // Fixed only: no Reconfiguration Mode (its arrays keep their size during a run).
            C::StructuralParameter => {
                v.variability == V::Fixed
                    && v.fmi3_only
                    && matches!(v.access, Access::Integer { .. })
                    && v.min.is_some_and(|m| m >= 0.0)
                    && v.max.is_some()
            }
            C::Input => matches!(v.variability, V::Discrete | V::Continuous),
            C::Output => matches!(v.variability, V::Constant | V::Discrete | V::Continuous),
            C::Local => true,
            C::Independent => v.variability == V::Continuous && v.base_type() == BaseType::Real,
        };
        if !combo_ok {
            return err("illegal causality/variability combination");
        }
        if v.variability == V::Continuous && v.base_type() != BaseType::Real {
            return err("only Real variables can be continuous");
        }
        if let Some(init) = v.initial {
            let allowed: &[Initial] = match (v.causality, v.variability) {
                (C::Input | C::Independent, _) => &[],
                (C::Parameter | C::StructuralParameter, _) | (_, V::Constant) => &[Initial::Exact],
                (C::CalculatedParameter, _) | (C::Local, V::Fixed | V::Tunable) => {
                    &[Initial::Approx, Initial::Calculated]
                }
                _ => &[Initial::Exact, Initial::Approx, Initial::Calculated],
            };
            if !allowed.contains(&init) {
                return err("initial attribute not allowed for this causality/variability");
            }
        }
        let needs_setter = matches!(v.causality, C::Input | C::Parameter | C::StructuralParameter);
        if needs_setter && !v.access.has_setter() {
            return err("inputs and parameters need a setter");
        }
        if v.unit.is_some() && v.base_type() != BaseType::Real {
            return err("unit on a non-Real variable");
        }
        if let Some(u) = v.unit {
            if !M::UNITS.iter().any(|d| d.name == u) {
                return err(&format!("unknown unit '{u}'"));
            }
        }
        let enum_type = match v.access {
            Access::Enumeration { type_name, .. } => match M::ENUMERATIONS.iter().find(|e| e.name == type_name) {
                Some(e) => Some(e),
                None => return err(&format!("unknown enumeration type '{type_name}'")),
            },
            _ => None,
        };
        for b in [v.min, v.max].into_iter().flatten() {
            if b.is_nan() {
                return err("min/max is NaN");
            }
            if v.base_type() == BaseType::Boolean {
                return err("min/max on a Boolean variable");
            }
            if v.base_type() == BaseType::Integer && (b.fract() != 0.0 || b.abs() > i32::MAX as f64) {
                return err("min/max of an Integer/Enumeration must be an i32");
            }
        }
        if let (Some(lo), Some(hi)) = (v.min, v.max) {
            if lo > hi {
                return err("min > max");
            }
        }
        // An element only a larger size of its array has, has no start value at the default size.
        let beyond_default = v.fmi3_only && v.element_of.is_some();
        if v.has_start() && !beyond_default {
            let x = match value_of(v, &default) {
                Value::Real(x) if !x.is_finite() => return err("start value is not finite"),
                Value::Real(x) => Some(x),
                Value::Integer(k) => {
                    if let Some(e) = enum_type {
                        if !e.contains(k) {
                            return err(&format!("start value {k} is not an item of '{}'", e.name));
                        }
                    }
                    Some(k as f64)
                }
                Value::Boolean(_) => None,
            };
            if let Some(x) = x {
                if v.min.is_some_and(|lo| x < lo) || v.max.is_some_and(|hi| x > hi) {
                    return err("start value outside [min, max]");
                }
            }
        }
        if !v.depends_on.is_empty() && v.causality != C::Output && !v.is_derivative() {
            return err("depends_on is only meaningful for outputs and state derivatives");
        }
        if v.depends_on_time && v.causality != C::Output && !v.is_derivative() {
            return err("depends_on_time is only meaningful for outputs and state derivatives");
        }
        if v.depends_on_time && !vars.iter().any(|t| t.causality == C::Independent) {
            return err("depends_on_time, but the table declares no independent variable");
        }
        for (k, &d) in v.depends_on.iter().enumerate() {
            if v.depends_on[..k].contains(&d) {
                return err(&format!("depends_on lists vr {d} twice"));
            }
            known_index::<M>(d).map_err(|m| format!("variable '{}': {m}", v.name))?;
        }
        let unknown = v.causality == C::Output || v.is_derivative();
        if v.partials.is_some() && !unknown {
            return err("partials are only meaningful for outputs and state derivatives");
        }
        if v.partials.is_some() && v.depends_on.len() > crate::common::variables::MAX_DEPENDENCIES {
            return err(&format!("more than {} dependencies", crate::common::variables::MAX_DEPENDENCIES));
        }
        if M::PROVIDES_DIRECTIONAL_DERIVATIVE && unknown && !v.depends_on.is_empty() && v.partials.is_none() {
            return err("depends on inputs or states but declares no partial derivatives, and the model says \
                        providesDirectionalDerivative=\"true\"");
        }
        let real_parameter = |p: &Variable<M>| p.base_type() == BaseType::Real && v.lists_parameter(p);
        let beyond = v.depends_on_time || vars.iter().any(real_parameter);
        let real_unknown = unknown && v.base_type() == BaseType::Real;
        if M::PROVIDES_DIRECTIONAL_DERIVATIVE && real_unknown && beyond && v.partials.is_none() {
            return err("depends on time or Real parameters but declares no partial derivatives, and the model \
                        says providesDirectionalDerivative=\"true\" (the derivative functions answer for every \
                        known the ModelStructure lists)");
        }
        if v.initial_depends_on.is_some() && !is_initial_unknown::<M>(v) {
            return err("initial_depends_on is only meaningful for the unknowns of initialization");
        }
        let initial = v.initial_depends_on.map_or(&[][..], |d| d.names());
        for (k, name) in initial.iter().enumerate() {
            if initial[..k].contains(name) {
                return err(&format!("initial_depends_on lists '{name}' twice"));
            }
            parameter_index::<M>(name).map_err(|m| format!("variable '{}': {m}", v.name))?;
        }
        if v.event_indicator
            && (v.base_type() != BaseType::Real
                || v.variability != V::Continuous
                || !matches!(v.causality, C::Local | C::Output))
        {
            return err("an event indicator must be a continuous Real local or output");
        }
        if let Some(state) = v.derivative_of {
            if v.base_type() != BaseType::Real || v.variability != V::Continuous || v.causality != C::Local {
                return err("a state derivative must be a continuous Real local");
            }
            if vars[..i].iter().any(|o| o.derivative_of == Some(state)) {
                return err(&format!("a second derivative of the state vr {state}"));
            }
            match vars.iter().find(|s| s.value_reference == state && s.base_type() == BaseType::Real) {
                None => return err(&format!("derivative_of vr {state}: no Real variable has it")),
                Some(s) if s.variability != V::Continuous || !matches!(s.causality, C::Output | C::Local) => {
                    return err(&format!(
                        "derivative_of '{}': a continuous state must be a continuous Real output or local",
                        s.name
                    ))
                }
                Some(s) if s.is_derivative() => {
                    return err(&format!("derivative_of '{}': second derivatives are not supported", s.name))
                }
                Some(_) => {}
            }
        }
    }
    let indicators = vars.iter().filter(|v| v.event_indicator).count();
    if indicators > 0 && indicators != number_of_event_indicators::<M>() {
        return Err(format!(
            "{indicators} variables are declared event indicators, but the model has {} (NUMBER_OF_EVENT_INDICATORS)",
            number_of_event_indicators::<M>()
        ));
    }
    if !has_model_exchange::<M>() && number_of_states::<M>() > 0 {
        return Err("continuous states need Model Exchange (Model::MODEL_EXCHANGE)".into());
    }
    for v in vars {
        let err = |msg: &str| Err(format!("variable '{}' (vr {}): {msg}", v.name, v.value_reference));
        let is_a_state = v.base_type() == BaseType::Real && is_state::<M>(v.value_reference);
        if is_a_state != v.set_state.is_some() {
            return err(if is_a_state {
                "a continuous state needs a state setter (Variable::state)"
            } else {
                "a state setter on a variable that is not a continuous state"
            });
        }
        if v.nominal.is_some_and(|n| !(n.is_finite() && n > 0.0)) || (v.nominal.is_some() && !is_a_state) {
            return err("a nominal must be finite and > 0, and belongs to a continuous state");
        }
    }
    Ok(())
}

/// 0-based index in `M::VARIABLES` of the unique known (input or continuous state) with the Real
/// or other value reference `vr` a `depends_on` names.
pub(crate) fn known_index<M: Model>(vr: u32) -> Result<usize, String> {
    if is_state::<M>(vr) {
        if let Some(k) = M::VARIABLES.iter().position(|s| s.value_reference == vr && s.base_type() == BaseType::Real) {
            return Ok(k);
        }
    }
    input_index::<M>(vr).map_err(|_| format!("depends_on vr {vr} is not an input or a continuous state"))
}

/// 0-based index in `M::VARIABLES` of the unique input with value reference `vr`.
pub(crate) fn input_index<M: Model>(vr: u32) -> Result<usize, String> {
    let mut found = None;
    for (i, v) in M::VARIABLES.iter().enumerate() {
        if v.value_reference == vr && v.causality == Causality::Input {
            if found.is_some() {
                return Err(format!("depends_on vr {vr} is ambiguous (several inputs with that vr)"));
            }
            found = Some(i);
        }
    }
    found.ok_or_else(|| format!("depends_on vr {vr} is not an input"))
}
