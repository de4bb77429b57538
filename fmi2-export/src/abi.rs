//! Raw C arguments → safe [`Instance`] calls, generic over the model. Every function catches
//! panics: a panic never crosses the C boundary; it is logged, the instance becomes Fatal and
//! fmi2Fatal (or NULL from [`instantiate`]) is returned. A NULL component gives fmi2Error.
//!
//! Log messages are delivered after the instance call has returned, with no reference to the
//! instance alive. A logger may then call back into the same instance: gets and status queries
//! are served, any other function is refused with fmi2Error, and fmi2FreeInstance is deferred
//! until the outermost call returns (so it never frees an instance still in use).
//!
//! # Safety
//! All functions are `unsafe`: pointers must be what the FMI 2.0 standard says they are
//! (a component from [`instantiate`] of the same `M`, arrays of the stated length, ...).
//! The component handed out by [`instantiate`] is a `Box<Instance<M>>` turned raw.
#![allow(clippy::missing_safety_doc)]

use std::ffi::{c_char, CStr};
use std::panic::{catch_unwind, AssertUnwindSafe};

use crate::ffi::*;

use crate::instance::Instance;
use crate::logging::{emit, emit_text, Category};
use crate::model::{validate_table, Model};
use crate::uri::file_uri_to_path;
use crate::Status;

const ERROR: fmi2Status = Status::Error as fmi2Status;

fn panic_text(p: &(dyn std::any::Any + Send)) -> &str {
    p.downcast_ref::<&str>()
        .copied()
        .or_else(|| p.downcast_ref::<String>().map(String::as_str))
        .unwrap_or("(non-string payload)")
}

/// Functions a logger may call on the instance whose message it is handling (reads only).
const REENTRANT_OK: &[&str] = &[
    "fmi2GetReal",
    "fmi2GetInteger",
    "fmi2GetBoolean",
    "fmi2GetString",
    "fmi2GetStatus",
    "fmi2GetRealStatus",
    "fmi2GetIntegerStatus",
    "fmi2GetBooleanStatus",
    "fmi2GetStringStatus",
];

/// Run `f` on the instance behind `c`, catching panics, then deliver the queued log messages
/// (and carry out an fmi2FreeInstance the logger asked for). A call made from the logger during
/// that delivery is refused unless it is in [`REENTRANT_OK`].
unsafe fn with<M: Model>(
    c: fmi2Component,
    func: &'static str,
    f: impl FnOnce(&mut Instance<M>) -> Status,
) -> fmi2Status {
    let p = c as *mut Instance<M>;
    if p.is_null() || !(*p).magic_ok() {
        return ERROR;
    }
    let outer = (*p).calls.delivering;
    let status = match outer {
        Some(o) if !REENTRANT_OK.contains(&func) => (*p).error(
            func,
            format_args!(
                "refused: called from the logger during {o} on the same instance (only gets and status \
                 queries may be called from there)"
            ),
        ) as fmi2Status,
        _ => match catch_unwind(AssertUnwindSafe(|| f(&mut *p))) {
            Ok(s) => s as fmi2Status,
            Err(payload) => {
                let _ = catch_unwind(AssertUnwindSafe(|| (*p).mark_fatal(func, panic_text(&*payload))));
                Status::Fatal as fmi2Status
            }
        },
    };
    if outer.is_none() {
        finish_outer(p, func);
    } else {
        deliver(p); // the messages of this nested call, still inside the outer delivery
    }
    status
}

/// After the outermost call `func`: deliver its messages, then carry out an fmi2FreeInstance the
/// logger asked for. False if the instance was freed.
unsafe fn finish_outer<M: Model>(p: *mut Instance<M>, func: &'static str) -> bool {
    (*p).calls.delivering = Some(func);
    deliver(p);
    (*p).calls.delivering = None;
    if (*p).calls.free_pending {
        drop_instance(p);
        return false;
    }
    true
}

/// Hand the queued messages to the logger. No reference to the instance is alive while the
/// logger runs; once it has asked for the instance to be freed, nothing more is delivered.
unsafe fn deliver<M: Model>(p: *mut Instance<M>) {
    loop {
        let batch = (*p).logger().take_queued();
        if batch.is_empty() {
            return;
        }
        let (callback, env) = (*p).logger().callback();
        let name = (*p).instance_name().to_owned();
        for m in batch {
            if (*p).calls.free_pending {
                return;
            }
            emit_text(callback, env, &name, m.status, m.category, &m.text);
        }
    }
}

unsafe fn drop_instance<M: Model>(p: *mut Instance<M>) {
    let _ = catch_unwind(AssertUnwindSafe(|| {
        (*p).clear_magic();
        drop(Box::from_raw(p));
    }));
}

unsafe fn slice<'a, T>(p: *const T, n: usize) -> Option<&'a [T]> {
    match (n, p.is_null()) {
        (0, _) => Some(&[]),
        (_, true) => None,
        _ => Some(std::slice::from_raw_parts(p, n)),
    }
}

unsafe fn slice_mut<'a, T>(p: *mut T, n: usize) -> Option<&'a mut [T]> {
    match (n, p.is_null()) {
        (0, _) => Some(&mut []),
        (_, true) => None,
        _ => Some(std::slice::from_raw_parts_mut(p, n)),
    }
}

fn null<M: Model>(inst: &Instance<M>, func: &str, arg: &str) -> Status {
    inst.error(func, format_args!("argument '{arg}' is NULL"))
}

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
    let (logger, env) = match functions.as_ref() {
        Some(f) => (f.logger, f.componentEnvironment),
        None => (None, std::ptr::null_mut()),
    };
    let name_c = (!instance_name.is_null()).then(|| CStr::from_ptr(instance_name));
    let fail = |msg: &str| {
        let name = name_c.unwrap_or(c"");
        emit(
            logger,
            env,
            name,
            Status::Error,
            Category::StatusError,
            format_args!("fmi2Instantiate: {msg}"),
        );
        std::ptr::null_mut()
    };
    let r = catch_unwind(AssertUnwindSafe(|| {
        let Some(name) = name_c else {
            return fail("instanceName is NULL");
        };
        if fmu_type != fmi2Type_fmi2CoSimulation {
            return fail(&format!(
                "fmuType {fmu_type} is not fmi2CoSimulation; only Co-Simulation is supported"
            ));
        }
        if guid.is_null() {
            return fail("fmuGUID is NULL");
        }
        let g = CStr::from_ptr(guid);
        if g.to_bytes() != M::GUID.as_bytes() {
            return fail(&format!(
                "GUID '{}' does not match '{}'",
                g.to_string_lossy(),
                M::GUID
            ));
        }
        if let Err(e) = validate_table::<M>() {
            return fail(&format!("invalid model description: {e}"));
        }
        let resources = if resource_location.is_null() {
            Err("fmuResourceLocation is NULL".to_string())
        } else {
            CStr::from_ptr(resource_location)
                .to_str()
                .map_err(|_| "fmuResourceLocation is not UTF-8".to_string())
                .and_then(file_uri_to_path)
        };
        let inst = Instance::<M>::new(
            name.to_owned(),
            logger,
            env,
            logging_on != 0,
            resources.as_ref().ok().cloned(),
        );
        if let Err(e) = &resources {
            inst.logger().log(
                Status::Warning,
                format_args!("fmi2Instantiate: resources unavailable: {e}"),
            );
        }
        let p = Box::into_raw(Box::new(inst));
        if finish_outer(p, "fmi2Instantiate") {
            p as fmi2Component
        } else {
            std::ptr::null_mut()
        }
    }));
    r.unwrap_or_else(|p| fail(&format!("panic: {}", panic_text(&*p))))
}

/// `fmi2FreeInstance` (NULL is ignored): frees the instance and the FMU states the master still
/// holds. Called from the logger, it is carried out when the outermost call returns.
pub unsafe fn free_instance<M: Model>(c: fmi2Component) {
    let p = c as *mut Instance<M>;
    if p.is_null() || !(*p).magic_ok() {
        return;
    }
    if (*p).calls.delivering.is_some() {
        (*p).calls.free_pending = true;
    } else {
        drop_instance(p);
    }
}

/// `fmi2SetDebugLogging`.
pub unsafe fn set_debug_logging<M: Model>(
    c: fmi2Component,
    logging_on: fmi2Boolean,
    n: usize,
    categories: *const fmi2String,
) -> fmi2Status {
    const F: &str = "fmi2SetDebugLogging";
    with::<M>(c, F, |inst| {
        let Some(cats) = slice(categories, n) else {
            return null(inst, F, "categories");
        };
        let cats: Vec<Option<&CStr>> = cats
            .iter()
            .map(|&p| (!p.is_null()).then(|| CStr::from_ptr(p)))
            .collect();
        inst.set_debug_logging(logging_on != 0, &cats)
    })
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
    with::<M>(c, "fmi2SetupExperiment", |inst| {
        inst.setup_experiment(
            (tolerance_defined != 0).then_some(tolerance),
            start_time,
            (stop_time_defined != 0).then_some(stop_time),
        )
    })
}

/// `fmi2EnterInitializationMode`.
pub unsafe fn enter_initialization_mode<M: Model>(c: fmi2Component) -> fmi2Status {
    with::<M>(c, "fmi2EnterInitializationMode", |i| {
        i.enter_initialization_mode()
    })
}

/// `fmi2ExitInitializationMode`.
pub unsafe fn exit_initialization_mode<M: Model>(c: fmi2Component) -> fmi2Status {
    with::<M>(c, "fmi2ExitInitializationMode", |i| i.exit_initialization_mode())
}

/// `fmi2Terminate`.
pub unsafe fn terminate<M: Model>(c: fmi2Component) -> fmi2Status {
    with::<M>(c, "fmi2Terminate", |i| i.terminate())
}

/// `fmi2Reset`.
pub unsafe fn reset<M: Model>(c: fmi2Component) -> fmi2Status {
    with::<M>(c, "fmi2Reset", |i| i.reset())
}

macro_rules! getter {
    ($(#[$doc:meta])* $name:ident, $func:literal, $t:ty, $method:ident) => {
        $(#[$doc])*
        pub unsafe fn $name<M: Model>(c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize, value: *mut $t) -> fmi2Status {
            with::<M>(c, $func, |inst| {
                let Some(vr) = slice(vr, nvr) else { return null(inst, $func, "vr") };
                let Some(value) = slice_mut(value, nvr) else { return null(inst, $func, "value") };
                inst.$method(vr, value)
            })
        }
    };
}

macro_rules! setter {
    ($(#[$doc:meta])* $name:ident, $func:literal, $t:ty, $method:ident) => {
        $(#[$doc])*
        pub unsafe fn $name<M: Model>(c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize, value: *const $t) -> fmi2Status {
            with::<M>(c, $func, |inst| {
                let Some(vr) = slice(vr, nvr) else { return null(inst, $func, "vr") };
                let Some(value) = slice(value, nvr) else { return null(inst, $func, "value") };
                inst.$method(vr, value)
            })
        }
    };
}

getter!(/// `fmi2GetReal`.
    get_real, "fmi2GetReal", fmi2Real, get_real);
getter!(/// `fmi2GetInteger`.
    get_integer, "fmi2GetInteger", fmi2Integer, get_integer);
getter!(/// `fmi2GetBoolean`.
    get_boolean, "fmi2GetBoolean", fmi2Boolean, get_boolean);
setter!(/// `fmi2SetReal`.
    set_real, "fmi2SetReal", fmi2Real, set_real);
setter!(/// `fmi2SetInteger`.
    set_integer, "fmi2SetInteger", fmi2Integer, set_integer);
setter!(/// `fmi2SetBoolean`.
    set_boolean, "fmi2SetBoolean", fmi2Boolean, set_boolean);

/// `fmi2GetString`: no String variables.
pub unsafe fn get_string<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2String,
) -> fmi2Status {
    let _ = (vr, value);
    with::<M>(c, "fmi2GetString", |inst| {
        inst.string_access("fmi2GetString", nvr)
    })
}

/// `fmi2SetString`: no String variables.
pub unsafe fn set_string<M: Model>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2String,
) -> fmi2Status {
    let _ = (vr, value);
    with::<M>(c, "fmi2SetString", |inst| {
        inst.string_access("fmi2SetString", nvr)
    })
}

/// `fmi2GetFMUstate`: a new state, or overwrite `*state` in place when it is one of this instance's.
pub unsafe fn get_fmu_state<M: Model>(c: fmi2Component, state: *mut fmi2FMUstate) -> fmi2Status {
    const F: &str = "fmi2GetFMUstate";
    with::<M>(c, F, |inst| match state.as_mut() {
        Some(slot) => inst.get_fmu_state(slot),
        None => null(inst, F, "FMUstate"),
    })
}

/// `fmi2SetFMUstate`.
pub unsafe fn set_fmu_state<M: Model>(c: fmi2Component, state: fmi2FMUstate) -> fmi2Status {
    const F: &str = "fmi2SetFMUstate";
    with::<M>(c, F, |inst| {
        if state.is_null() {
            return null(inst, F, "FMUstate");
        }
        inst.set_fmu_state(state)
    })
}

/// `fmi2FreeFMUstate`: frees `*state` and sets it to NULL (NULL is ignored; allowed in any state).
pub unsafe fn free_fmu_state<M: Model>(c: fmi2Component, state: *mut fmi2FMUstate) -> fmi2Status {
    with::<M>(c, "fmi2FreeFMUstate", |inst| match state.as_mut() {
        Some(slot) => inst.free_fmu_state(slot),
        None => Status::Ok,
    })
}

/// `fmi2SerializedFMUstateSize`.
pub unsafe fn serialized_fmu_state_size<M: Model>(
    c: fmi2Component,
    state: fmi2FMUstate,
    size: *mut usize,
) -> fmi2Status {
    const F: &str = "fmi2SerializedFMUstateSize";
    with::<M>(c, F, |inst| {
        let Some(size) = size.as_mut() else {
            return null(inst, F, "size");
        };
        match inst.serialized_fmu_state_size(state) {
            Ok(n) => {
                *size = n;
                Status::Ok
            }
            Err(s) => s,
        }
    })
}

/// `fmi2SerializeFMUstate`: `size` must be at least [`serialized_fmu_state_size`].
pub unsafe fn serialize_fmu_state<M: Model>(
    c: fmi2Component,
    state: fmi2FMUstate,
    buf: *mut fmi2Byte,
    size: usize,
) -> fmi2Status {
    with::<M>(c, "fmi2SerializeFMUstate", |inst| {
        inst.serialize_fmu_state(state, slice_mut(buf as *mut u8, size))
    })
}

/// `fmi2DeSerializeFMUstate`: a checked state into `*state`, new or reusing the state there.
pub unsafe fn de_serialize_fmu_state<M: Model>(
    c: fmi2Component,
    buf: *const fmi2Byte,
    size: usize,
    state: *mut fmi2FMUstate,
) -> fmi2Status {
    const F: &str = "fmi2DeSerializeFMUstate";
    with::<M>(c, F, |inst| {
        let Some(bytes) = slice(buf as *const u8, size) else {
            return null(inst, F, "serializedState");
        };
        let Some(slot) = state.as_mut() else {
            return null(inst, F, "FMUstate");
        };
        inst.de_serialize_fmu_state(bytes, slot)
    })
}

/// `fmi2GetDirectionalDerivative`: unsupported (providesDirectionalDerivative=false).
pub unsafe fn get_directional_derivative<M: Model>(
    c: fmi2Component,
    _unknown: *const fmi2ValueReference,
    _n_unknown: usize,
    _known: *const fmi2ValueReference,
    _n_known: usize,
    _dv_known: *const fmi2Real,
    _dv_unknown: *mut fmi2Real,
) -> fmi2Status {
    const F: &str = "fmi2GetDirectionalDerivative";
    with::<M>(c, F, |i| i.unsupported(F, "providesDirectionalDerivative=false"))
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
    const F: &str = "fmi2SetRealInputDerivatives";
    with::<M>(c, F, |inst| {
        let Some(vr) = slice(vr, nvr) else {
            return null(inst, F, "vr");
        };
        let Some(order) = slice(order, nvr) else {
            return null(inst, F, "order");
        };
        let Some(value) = slice(value, nvr) else {
            return null(inst, F, "value");
        };
        inst.set_real_input_derivatives(vr, order, value)
    })
}

/// `fmi2GetRealOutputDerivatives`: unsupported (maxOutputDerivativeOrder=0).
pub unsafe fn get_real_output_derivatives<M: Model>(
    c: fmi2Component,
    _vr: *const fmi2ValueReference,
    _nvr: usize,
    _order: *const fmi2Integer,
    _value: *mut fmi2Real,
) -> fmi2Status {
    const F: &str = "fmi2GetRealOutputDerivatives";
    with::<M>(c, F, |i| i.unsupported(F, "maxOutputDerivativeOrder=0"))
}

/// `fmi2DoStep` (`noSetFMUStatePriorToCurrentPoint` is ignored).
pub unsafe fn do_step<M: Model>(
    c: fmi2Component,
    current_communication_point: fmi2Real,
    step: fmi2Real,
    _no_set_fmu_state_prior: fmi2Boolean,
) -> fmi2Status {
    with::<M>(c, "fmi2DoStep", |i| i.do_step(current_communication_point, step))
}

/// `fmi2CancelStep`: always fmi2Error (steps are synchronous).
pub unsafe fn cancel_step<M: Model>(c: fmi2Component) -> fmi2Status {
    with::<M>(c, "fmi2CancelStep", |i| i.cancel_step())
}

/// The shared shape of the fmi2Get*Status functions: check `value`, ask the instance, write the
/// answer (if any) as the C type.
unsafe fn status_into<M: Model, T, C>(
    c: fmi2Component,
    func: &'static str,
    value: *mut C,
    query: impl FnOnce(&Instance<M>) -> Result<T, Status>,
    to_c: impl FnOnce(T) -> C,
) -> fmi2Status {
    with::<M>(c, func, |inst| {
        let Some(value) = value.as_mut() else {
            return null(inst, func, "value");
        };
        match query(inst) {
            Ok(v) => {
                *value = to_c(v);
                Status::Ok
            }
            Err(s) => s,
        }
    })
}

/// `fmi2GetStatus`.
pub unsafe fn get_status<M: Model>(
    c: fmi2Component,
    kind: fmi2StatusKind,
    value: *mut fmi2Status,
) -> fmi2Status {
    status_into::<M, (), _>(c, "fmi2GetStatus", value, |i| Err(i.get_status(kind)), |()| 0)
}

/// `fmi2GetRealStatus`: fmi2LastSuccessfulTime.
pub unsafe fn get_real_status<M: Model>(
    c: fmi2Component,
    kind: fmi2StatusKind,
    value: *mut fmi2Real,
) -> fmi2Status {
    status_into::<M, _, _>(c, "fmi2GetRealStatus", value, |i| i.get_real_status(kind), |t| t)
}

/// `fmi2GetIntegerStatus`: no kind applies.
pub unsafe fn get_integer_status<M: Model>(
    c: fmi2Component,
    kind: fmi2StatusKind,
    value: *mut fmi2Integer,
) -> fmi2Status {
    status_into::<M, (), _>(
        c,
        "fmi2GetIntegerStatus",
        value,
        |i| Err(i.get_integer_status(kind)),
        |()| 0,
    )
}

/// `fmi2GetBooleanStatus`: fmi2Terminated (always false).
pub unsafe fn get_boolean_status<M: Model>(
    c: fmi2Component,
    kind: fmi2StatusKind,
    value: *mut fmi2Boolean,
) -> fmi2Status {
    status_into::<M, _, _>(
        c,
        "fmi2GetBooleanStatus",
        value,
        |i| i.get_boolean_status(kind),
        |b| b as fmi2Boolean,
    )
}

/// `fmi2GetStringStatus`: fmi2PendingStatus is never available.
pub unsafe fn get_string_status<M: Model>(
    c: fmi2Component,
    kind: fmi2StatusKind,
    value: *mut fmi2String,
) -> fmi2Status {
    status_into::<M, (), _>(
        c,
        "fmi2GetStringStatus",
        value,
        |i| Err(i.get_string_status(kind)),
        |()| std::ptr::null(),
    )
}
