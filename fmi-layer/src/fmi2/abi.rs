//! FMI 2.0's C functions: raw C arguments → safe [`Instance`] calls, through the one call wrapper
//! of both versions ([`crate::common::boundary::with`]: handle check, state table, panic
//! boundary, deferred log delivery).
//!
//! # Safety
//! All functions are `unsafe`: pointers other than the component must be what the FMI 2.0
//! standard says they are (arrays of the stated length, ...).
#![allow(clippy::missing_safety_doc)]

use crate::common::boundary::*;
use std::ffi::c_char;
use std::panic::{catch_unwind, AssertUnwindSafe};

/// An FMI 2.0 handle points to the core instance itself.
impl<M: Model> Hosted for Instance<M> {
    type Model = M;
    const API: Api = Api::Fmi2;
    #[inline(always)]
    fn core(&mut self) -> &mut Instance<M> {
        self
    }
}

use crate::common::instance::{Instance, Outcome};
use crate::common::logging::{emit, Category};
use crate::common::machine::{Api, Interface};
use crate::common::model::{validate_table, Model};
use crate::common::rules::Function;
use crate::common::uri::file_uri_to_path;
use crate::ffi::Status;
use crate::ffi::*;

/// `fmi2GetTypesPlatform`: `"default"`.
pub fn get_types_platform() -> *const c_char {
    c"default".as_ptr()
}

/// `fmi2GetVersion`: `"2.0"`.
pub fn get_version() -> *const c_char {
    c"2.0".as_ptr()
}

/// `fmi2Instantiate`: checks type and GUID, validates the variable table, parses the resource
/// location (a failure there is only a warning) and boxes a new [`Instance`].
pub unsafe fn instantiate<M: Model>(
    instance_name: fmi2String,
    fmu_type: fmi2Type,
    guid: fmi2String,
    resource_location: fmi2String,
    functions: *const fmi2CallbackFunctions,
    _visible: fmi2Boolean,
    logging_on: fmi2Boolean,
) -> fmi2Component {
    // SAFETY: FMI 2.0 §2.1.5: `functions` is NULL or points to callbacks valid for the
    // instance's lifetime (copied here); the strings are NULL or NUL-terminated.
    let (logger, env) = match unsafe { functions.as_ref() } {
        Some(f) => (f.logger, f.componentEnvironment),
        None => (None, std::ptr::null_mut()),
    };
    // SAFETY: as above.
    let (name_c, guid_c, resources_c) = unsafe { (c_str(instance_name), c_str(guid), c_str(resource_location)) };
    let fail = |msg: &str| {
        let name = name_c.unwrap_or(c"");
        emit(logger.into(), env, name, Status::Error, Category::StatusError, format_args!("fmi2Instantiate: {msg}"));
        std::ptr::null_mut()
    };
    let r = catch_unwind(AssertUnwindSafe(|| {
        let Some(name) = name_c else {
            return fail("instanceName is NULL");
        };
        const CO_SIMULATION: fmi2Type = fmi2Type_fmi2CoSimulation;
        const MODEL_EXCHANGE: fmi2Type = fmi2Type_fmi2ModelExchange;
        let interface = match fmu_type {
            CO_SIMULATION => Interface::CoSimulation,
            MODEL_EXCHANGE if crate::common::model::has_model_exchange::<M>() => Interface::ModelExchange,
            MODEL_EXCHANGE => {
                return fail("fmuType fmi2ModelExchange: this FMU implements Co-Simulation only");
            }
            _ => return fail(&format!("fmuType {fmu_type} is neither fmi2ModelExchange nor fmi2CoSimulation")),
        };
        let Some(g) = guid_c else {
            return fail("fmuGUID is NULL");
        };
        if let Err(e) = validate_table::<M>() {
            return fail(&format!("invalid model description: {e}"));
        }
        let expected = crate::fmi2::xml::guid::<M>();
        if g.to_bytes() != expected.as_bytes() {
            return fail(&format!("GUID '{}' does not match '{expected}'", g.to_string_lossy()));
        }
        let resources = match resources_c {
            None => Err("fmuResourceLocation is NULL".to_string()),
            Some(r) => {
                r.to_str().map_err(|_| "fmuResourceLocation is not UTF-8".to_string()).and_then(file_uri_to_path)
            }
        };
        let inst = Instance::<M>::new_for(
            interface,
            name.to_owned(),
            logger,
            env,
            logging_on != 0,
            resources.as_ref().ok().cloned(),
        );
        if let Err(e) = &resources {
            inst.logger().log(Status::Warning, format_args!("fmi2Instantiate: resources unavailable: {e}"));
        }
        register(inst, "fmi2Instantiate")
    }));
    r.unwrap_or_else(|p| fail(&format!("panic: {}", panic_text(&*p))))
}

/// `fmi2FreeInstance`: frees the instance and the FMU states the master still holds. Called from
/// the logger, or while another thread is in a call on the instance, it is carried out when
/// that call returns. A handle that is not a live instance of this model (NULL, freed, another
/// model's) is ignored, untouched; an FMI 3.0 instance is refused (fmi3FreeInstance frees it).
pub unsafe fn free_instance<M: Model>(c: fmi2Component) {
    // SAFETY: the caller's contract.
    unsafe { free_instance_as::<Instance<M>>(Function::FreeInstance, c) }
}

/// `fmi2SetDebugLogging`.
pub unsafe fn set_debug_logging<M: Model>(
    c: fmi2Component,
    logging_on: fmi2Boolean,
    n: usize,
    categories: *const fmi2String,
) -> fmi2Status {
    // SAFETY: the caller's contract.
    unsafe { set_debug_logging_as::<Instance<M>>(Function::SetDebugLogging, c, logging_on != 0, n, categories) }
}

/// `fmi2SetupExperiment`.
pub unsafe fn setup_experiment<M: Model>(
    c: fmi2Component,
    tolerance_defined: fmi2Boolean,
    tolerance: fmi2Real,
    start_time: fmi2Real,
    stop_time_defined: fmi2Boolean,
    stop_time: fmi2Real,
) -> fmi2Status {
    let tolerance = (tolerance_defined != 0).then_some(tolerance);
    let stop = (stop_time_defined != 0).then_some(stop_time);
    // SAFETY: `with` checks `c`.
    unsafe {
        with::<Instance<M>>(c, Function::SetupExperiment, |inst| inst.setup_experiment(tolerance, start_time, stop))
    }
}

/// `fmi2EnterInitializationMode`.
pub unsafe fn enter_initialization_mode<M: Model>(c: fmi2Component) -> fmi2Status {
    // SAFETY: `with` checks `c`.
    unsafe { with::<Instance<M>>(c, Function::EnterInitializationMode, |i| i.enter_initialization_mode()) }
}

/// `fmi2ExitInitializationMode`.
pub unsafe fn exit_initialization_mode<M: Model>(c: fmi2Component) -> fmi2Status {
    // SAFETY: `with` checks `c`.
    unsafe { with::<Instance<M>>(c, Function::ExitInitializationMode, |i| i.exit_initialization_mode()) }
}

/// `fmi2Terminate`.
pub unsafe fn terminate<M: Model>(c: fmi2Component) -> fmi2Status {
    // SAFETY: `with` checks `c`.
    unsafe { with::<Instance<M>>(c, Function::Terminate, |i| i.terminate()) }
}

/// `fmi2Reset`.
pub unsafe fn reset<M: Model>(c: fmi2Component) -> fmi2Status {
    // SAFETY: `with` checks `c`.
    unsafe { with::<Instance<M>>(c, Function::Reset, |i| i.reset()) }
}

macro_rules! getter {
    ($(#[$doc:meta])* $name:ident, $func:ident, $t:ty, $method:ident) => {
        $(#[$doc])*
        #[inline]
        pub unsafe fn $name<M: Model>(c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize, value: *mut $t) -> fmi2Status {
            // SAFETY: FMI 2.0 §2.1.7: `vr` and `value` hold `nvr` elements; `with` checks `c`.
            unsafe {
                let (vr, value) = (slice(vr, nvr), slice_mut(value, nvr));
                with::<Instance<M>>(c, Function::$func, |inst| inst.$method(vr.ok_or_else(|| null("vr"))?, value.ok_or_else(|| null("value"))?))
            }
        }
    };
}

macro_rules! setter {
    ($(#[$doc:meta])* $name:ident, $func:ident, $t:ty, $method:ident) => {
        $(#[$doc])*
        #[inline]
        pub unsafe fn $name<M: Model>(c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize, value: *const $t) -> fmi2Status {
            // SAFETY: FMI 2.0 §2.1.7: `vr` and `value` hold `nvr` elements; `with` checks `c`.
            unsafe {
                let (vr, value) = (slice(vr, nvr), slice(value, nvr));
                with::<Instance<M>>(c, Function::$func, |inst| inst.$method(vr.ok_or_else(|| null("vr"))?, value.ok_or_else(|| null("value"))?))
            }
        }
    };
}

getter!(/// `fmi2GetReal`.
    get_real, GetReal, fmi2Real, get_real);
getter!(/// `fmi2GetInteger`.
    get_integer, GetInteger, fmi2Integer, get_integer);
getter!(/// `fmi2GetBoolean`.
    get_boolean, GetBoolean, fmi2Boolean, get_boolean);
setter!(/// `fmi2SetReal`.
    set_real, SetReal, fmi2Real, set_real);
setter!(/// `fmi2SetInteger`.
    set_integer, SetInteger, fmi2Integer, set_integer);
setter!(/// `fmi2SetBoolean`.
    set_boolean, SetBoolean, fmi2Boolean, set_boolean);

/// `fmi2GetString`: no String variables.
pub unsafe fn get_string<M: Model>(
    c: fmi2Component,
    _vr: *const fmi2ValueReference,
    nvr: usize,
    _value: *mut fmi2String,
) -> fmi2Status {
    // SAFETY: `with` checks `c`; the arrays are not touched.
    unsafe { with::<Instance<M>>(c, Function::GetString, |inst| inst.string_access(nvr)) }
}

/// `fmi2SetString`: no String variables.
pub unsafe fn set_string<M: Model>(
    c: fmi2Component,
    _vr: *const fmi2ValueReference,
    nvr: usize,
    _value: *const fmi2String,
) -> fmi2Status {
    // SAFETY: `with` checks `c`; the arrays are not touched.
    unsafe { with::<Instance<M>>(c, Function::SetString, |inst| inst.string_access(nvr)) }
}

/// `fmi2GetFMUstate`: a new state, or overwrite `*state` in place when it is one of this instance's.
pub unsafe fn get_fmu_state<M: Model>(c: fmi2Component, state: *mut fmi2FMUstate) -> fmi2Status {
    // SAFETY: the caller's contract.
    unsafe { get_fmu_state_as::<Instance<M>>(Function::GetFMUstate, c, state) }
}

/// `fmi2SetFMUstate`: only a state this instance handed out (checked before it is read).
pub unsafe fn set_fmu_state<M: Model>(c: fmi2Component, state: fmi2FMUstate) -> fmi2Status {
    // SAFETY: the caller's contract.
    unsafe { set_fmu_state_as::<Instance<M>>(Function::SetFMUstate, c, state) }
}

/// `fmi2FreeFMUstate`: frees `*state` and sets it to NULL (NULL is ignored).
pub unsafe fn free_fmu_state<M: Model>(c: fmi2Component, state: *mut fmi2FMUstate) -> fmi2Status {
    // SAFETY: the caller's contract.
    unsafe { free_fmu_state_as::<Instance<M>>(Function::FreeFMUstate, c, state) }
}

/// `fmi2SerializedFMUstateSize`.
pub unsafe fn serialized_fmu_state_size<M: Model>(
    c: fmi2Component,
    state: fmi2FMUstate,
    size: *mut usize,
) -> fmi2Status {
    // SAFETY: the caller's contract.
    unsafe { serialized_fmu_state_size_as::<Instance<M>>(Function::SerializedFMUstateSize, c, state, size) }
}

/// `fmi2SerializeFMUstate`: `size` must be at least [`serialized_fmu_state_size`].
pub unsafe fn serialize_fmu_state<M: Model>(
    c: fmi2Component,
    state: fmi2FMUstate,
    buf: *mut fmi2Byte,
    size: usize,
) -> fmi2Status {
    // SAFETY: the caller's contract.
    unsafe { serialize_fmu_state_as::<Instance<M>>(Function::SerializeFMUstate, c, state, buf, size) }
}

/// `fmi2DeSerializeFMUstate`: a checked state into `*state`, new or reusing the state there.
pub unsafe fn de_serialize_fmu_state<M: Model>(
    c: fmi2Component,
    buf: *const fmi2Byte,
    size: usize,
    state: *mut fmi2FMUstate,
) -> fmi2Status {
    // SAFETY: the caller's contract.
    unsafe { de_serialize_fmu_state_as::<Instance<M>>(Function::DeSerializeFMUstate, c, buf, size, state) }
}

/// `fmi2GetDirectionalDerivative` (both interfaces; unsupported without
/// `providesDirectionalDerivative`).
pub unsafe fn get_directional_derivative<M: Model>(
    c: fmi2Component,
    unknown: *const fmi2ValueReference,
    n_unknown: usize,
    known: *const fmi2ValueReference,
    n_known: usize,
    dv_known: *const fmi2Real,
    dv_unknown: *mut fmi2Real,
) -> fmi2Status {
    // SAFETY: FMI 2.0 §2.1.9: `unknown` and `dv_unknown` hold `n_unknown` elements, `known` and
    // `dv_known` `n_known`; `with` checks `c`.
    unsafe {
        let (unknown, dv_unknown) = (slice(unknown, n_unknown), slice_mut(dv_unknown, n_unknown));
        let (known, dv_known) = (slice(known, n_known), slice(dv_known, n_known));
        with::<Instance<M>>(c, Function::GetDirectionalDerivative, |inst| {
            inst.get_directional_derivative(
                unknown.ok_or_else(|| null("vUnknown_ref"))?,
                known.ok_or_else(|| null("vKnown_ref"))?,
                dv_known.ok_or_else(|| null("dvKnown"))?,
                dv_unknown.ok_or_else(|| null("dvUnknown"))?,
            )
        })
    }
}

/// `fmi2SetRealInputDerivatives`: first derivatives of Real inputs, for models with
/// `canInterpolateInputs` (otherwise unsupported).
pub unsafe fn set_real_input_derivatives<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    order: *const fmi2Integer,
    value: *const fmi2Real,
) -> fmi2Status {
    // SAFETY: FMI 2.0 §2.1.7: the three arrays hold `nvr` elements; `with` checks `c`.
    unsafe {
        let (vr, order, value) = (slice(vr, nvr), slice(order, nvr), slice(value, nvr));
        with::<Instance<M>>(c, Function::SetRealInputDerivatives, |inst| {
            inst.set_real_input_derivatives(
                vr.ok_or_else(|| null("vr"))?,
                order.ok_or_else(|| null("order"))?,
                value.ok_or_else(|| null("value"))?,
            )
        })
    }
}

/// `fmi2GetRealOutputDerivatives`: unsupported (maxOutputDerivativeOrder=0).
pub unsafe fn get_real_output_derivatives<M: Model>(
    c: fmi2Component,
    _vr: *const fmi2ValueReference,
    _nvr: usize,
    _order: *const fmi2Integer,
    _value: *mut fmi2Real,
) -> fmi2Status {
    // SAFETY: `with` checks `c`; the arrays are not touched.
    unsafe {
        with::<Instance<M>>(c, Function::GetRealOutputDerivatives, |_| {
            Instance::<M>::unsupported("maxOutputDerivativeOrder=0")
        })
    }
}

/// `fmi2DoStep` (`noSetFMUStatePriorToCurrentPoint` is ignored).
#[inline]
pub unsafe fn do_step<M: Model>(
    c: fmi2Component,
    current_communication_point: fmi2Real,
    step: fmi2Real,
    _no_set_fmu_state_prior: fmi2Boolean,
) -> fmi2Status {
    // SAFETY: `with` checks `c`.
    unsafe { with::<Instance<M>>(c, Function::DoStep, |i| i.do_step(current_communication_point, step)) }
}

/// `fmi2CancelStep`: always fmi2Error (steps are synchronous: the state table allows it nowhere).
pub unsafe fn cancel_step<M: Model>(c: fmi2Component) -> fmi2Status {
    // SAFETY: `with` checks `c`.
    unsafe { with::<Instance<M>>(c, Function::CancelStep, |_| unreachable!("fmi2CancelStep is allowed in no state")) }
}

/// The shared shape of the fmi2Get*Status functions: check `value`, ask the instance, write the
/// answer as the C type.
///
/// # Safety
/// `value` is NULL or points to the master's variable; `c` as in `with`.
unsafe fn status_into<M: Model, T, C>(
    c: fmi2Component,
    func: Function,
    value: *mut C,
    query: impl FnOnce(&Instance<M>) -> Outcome<T>,
    to_c: impl FnOnce(T) -> C,
) -> fmi2Status {
    // SAFETY: the caller's contract.
    unsafe {
        let value = value.as_mut();
        with::<Instance<M>>(c, func, |inst| {
            let value = value.ok_or_else(|| null("value"))?;
            *value = to_c(query(inst)?);
            Ok(())
        })
    }
}

/// `fmi2GetStatus`: no kind can be delivered (there is never a pending step).
pub unsafe fn get_status<M: Model>(c: fmi2Component, kind: fmi2StatusKind, value: *mut fmi2Status) -> fmi2Status {
    // SAFETY: FMI 2.0 §4.2.3: `value` points to the master's variable.
    unsafe { status_into::<M, _, _>(c, Function::GetStatus, value, |i| i.get_status(kind), |s| s as fmi2Status) }
}

/// `fmi2GetRealStatus`: fmi2LastSuccessfulTime.
pub unsafe fn get_real_status<M: Model>(c: fmi2Component, kind: fmi2StatusKind, value: *mut fmi2Real) -> fmi2Status {
    // SAFETY: as `get_status`.
    unsafe { status_into::<M, _, _>(c, Function::GetRealStatus, value, |i| i.get_real_status(kind), |t| t) }
}

/// `fmi2GetIntegerStatus`: no kind applies.
pub unsafe fn get_integer_status<M: Model>(
    c: fmi2Component,
    kind: fmi2StatusKind,
    value: *mut fmi2Integer,
) -> fmi2Status {
    // SAFETY: as `get_status`.
    unsafe { status_into::<M, _, _>(c, Function::GetIntegerStatus, value, |i| i.get_integer_status(kind), |v| v) }
}

/// `fmi2GetBooleanStatus`: fmi2Terminated (always false).
pub unsafe fn get_boolean_status<M: Model>(
    c: fmi2Component,
    kind: fmi2StatusKind,
    value: *mut fmi2Boolean,
) -> fmi2Status {
    // SAFETY: as `get_status`.
    unsafe {
        status_into::<M, _, _>(
            c,
            Function::GetBooleanStatus,
            value,
            |i| i.get_boolean_status(kind),
            |b| b as fmi2Boolean,
        )
    }
}

/// `fmi2GetStringStatus`: fmi2PendingStatus is never available.
pub unsafe fn get_string_status<M: Model>(
    c: fmi2Component,
    kind: fmi2StatusKind,
    value: *mut fmi2String,
) -> fmi2Status {
    // SAFETY: as `get_status`.
    unsafe {
        status_into::<M, (), _>(
            c,
            Function::GetStringStatus,
            value,
            |i| i.get_string_status(kind),
            |()| std::ptr::null(),
        )
    }
}

// ---- Model Exchange ---------------------------------------------------------------------

/// `fmi2EnterEventMode`.
pub unsafe fn enter_event_mode<M: Model>(c: fmi2Component) -> fmi2Status {
    // SAFETY: `with` checks `c`.
    unsafe { with::<Instance<M>>(c, Function::EnterEventMode, |i| i.enter_event_mode()) }
}

/// `fmi2NewDiscreteStates`: the model's event update into `*event_info`.
pub unsafe fn new_discrete_states<M: Model>(c: fmi2Component, event_info: *mut fmi2EventInfo) -> fmi2Status {
    // SAFETY: FMI 2.0 §3.2.2: `event_info` is NULL or points to the master's fmi2EventInfo;
    // `with` checks `c`.
    unsafe {
        let out = event_info.as_mut();
        with::<Instance<M>>(c, Function::NewDiscreteStates, |inst| {
            let out = out.ok_or_else(|| null("fmi2eventInfo"))?;
            let mut info = crate::common::instance::EventInfo::default();
            let r = inst.new_discrete_states(&mut info);
            *out = fmi2EventInfo {
                newDiscreteStatesNeeded: fmi2False,
                terminateSimulation: info.terminate_simulation as fmi2Boolean,
                nominalsOfContinuousStatesChanged: fmi2False,
                valuesOfContinuousStatesChanged: fmi2False,
                nextEventTimeDefined: info.next_event_time.is_some() as fmi2Boolean,
                nextEventTime: info.next_event_time.unwrap_or(0.0),
            };
            r
        })
    }
}

/// `fmi2EnterContinuousTimeMode`.
pub unsafe fn enter_continuous_time_mode<M: Model>(c: fmi2Component) -> fmi2Status {
    // SAFETY: `with` checks `c`.
    unsafe { with::<Instance<M>>(c, Function::EnterContinuousTimeMode, |i| i.enter_continuous_time_mode()) }
}

/// `fmi2CompletedIntegratorStep` (`noSetFMUStatePriorToCurrentPoint` is ignored).
pub unsafe fn completed_integrator_step<M: Model>(
    c: fmi2Component,
    _no_set_fmu_state_prior: fmi2Boolean,
    enter_event_mode: *mut fmi2Boolean,
    terminate_simulation: *mut fmi2Boolean,
) -> fmi2Status {
    // SAFETY: FMI 2.0 §3.2.2: both are NULL or point to the master's fmi2Boolean; `with` checks `c`.
    unsafe {
        let (enter, terminate) = (enter_event_mode.as_mut(), terminate_simulation.as_mut());
        with::<Instance<M>>(c, Function::CompletedIntegratorStep, |inst| {
            let enter = enter.ok_or_else(|| null("enterEventMode"))?;
            let terminate = terminate.ok_or_else(|| null("terminateSimulation"))?;
            let mut flags = (false, false);
            let r = inst.completed_integrator_step(&mut flags);
            *enter = flags.0 as fmi2Boolean;
            *terminate = flags.1 as fmi2Boolean;
            r
        })
    }
}

/// `fmi2SetTime`.
pub unsafe fn set_time<M: Model>(c: fmi2Component, time: fmi2Real) -> fmi2Status {
    // SAFETY: `with` checks `c`.
    unsafe { with::<Instance<M>>(c, Function::SetTime, |i| i.set_time(time)) }
}

/// `fmi2SetContinuousStates`.
pub unsafe fn set_continuous_states<M: Model>(c: fmi2Component, x: *const fmi2Real, nx: usize) -> fmi2Status {
    // SAFETY: FMI 2.0 §3.2.2: `x` holds `nx` elements; `with` checks `c`.
    unsafe {
        let x = slice(x, nx);
        with::<Instance<M>>(c, Function::SetContinuousStates, |i| i.set_continuous_states(x.ok_or_else(|| null("x"))?))
    }
}

me_vector!(Instance; /// `fmi2GetEventIndicators`.
    get_event_indicators, GetEventIndicators, get_event_indicators, "eventIndicators");
me_vector!(Instance; /// `fmi2GetContinuousStates`.
    get_continuous_states, GetContinuousStates, get_continuous_states, "x");
me_vector!(Instance; /// `fmi2GetDerivatives`.
    get_derivatives, GetDerivatives, get_derivatives, "derivatives");
me_vector!(Instance; /// `fmi2GetNominalsOfContinuousStates`.
    get_nominals_of_continuous_states, GetNominalsOfContinuousStates, get_nominals, "x_nominal");
