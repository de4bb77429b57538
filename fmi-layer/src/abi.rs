//! Raw C arguments → safe [`Instance`] calls, generic over the model. Every function catches
//! panics: a panic never crosses the C boundary; it is logged, the instance becomes Fatal and
//! fmi2Fatal (or NULL from [`instantiate`]) is returned. A component that is not a live instance
//! of this model ([`crate::registry`]: NULL, freed, another model's, garbage) gives fmi2Error
//! without being dereferenced.
//!
//! The reason a simulation ends (fmi2Warning with terminateSimulation, fmi2Discard of fmi2DoStep)
//! is logged whatever the categories, like fmi2Error ([`crate::instance::Report`]).
//!
//! Log messages are delivered after the instance call has returned, with no reference to the
//! instance alive. A logger may then call back into the same instance: gets and status queries
//! are served, any other function is refused with fmi2Error, and fmi2FreeInstance is deferred
//! until the outermost call returns (so it never frees an instance still in use).
//!
//! # Safety
//! All functions are `unsafe`: pointers other than the component must be what the FMI 2.0
//! standard says they are (arrays of the stated length, ...). The component handed out by
//! [`instantiate`] is a `Box<Instance<M>>` turned raw and registered until it is freed.
#![allow(clippy::missing_safety_doc)]

use std::ffi::{c_char, CStr};
use std::panic::{catch_unwind, AssertUnwindSafe};

use crate::ffi::Status;
use crate::ffi::*;
use crate::instance::{Instance, Outcome, Refusal};
use crate::logging::{emit, emit_text, Category};
use crate::machine::{Api, Interface, MachineState};
use crate::model::{validate_table, Model};
use crate::registry;
use crate::rules::Function;
use crate::uri::file_uri_to_path;

const ERROR: fmi2Status = Status::Error as fmi2Status;

pub(crate) fn panic_text(p: &(dyn std::any::Any + Send)) -> &str {
    p.downcast_ref::<&str>()
        .copied()
        .or_else(|| p.downcast_ref::<String>().map(String::as_str))
        .unwrap_or("(non-string payload)")
}

/// Why `func` may not run now, if it may not: the state table ([`crate::rules`]) and the
/// logger re-entrancy rule. `outer` is the call whose log messages are being delivered.
#[inline]
fn forbidden(
    func: Function,
    api: Api,
    interface: Interface,
    state: MachineState,
    outer: Option<&str>,
) -> Option<String> {
    if outer.is_none() && func.available_in(interface) && func.allowed_in(state) && func.api() == api {
        return None; // the per-step path: no message to build
    }
    refusal_text(func, api, interface, state, outer)
}

#[cold]
#[inline(never)]
fn refusal_text(
    func: Function,
    api: Api,
    interface: Interface,
    state: MachineState,
    outer: Option<&str>,
) -> Option<String> {
    if func.api() != api {
        return Some(format!(
            "refused: an {} function on an instance instantiated through {}",
            func.api().as_str(),
            api.as_str()
        ));
    }
    if !func.available_in(interface) {
        return Some(format!(
            "refused: not a function of the {} interface this instance was instantiated for",
            match interface {
                Interface::ModelExchange => "Model Exchange",
                Interface::CoSimulation => "Co-Simulation",
            }
        ));
    }
    if let Some(o) = outer.filter(|_| !func.allowed_from_logger()) {
        return Some(format!(
            "refused: called from the logger during {o} on the same instance (only gets and status queries may be \
             called from there)"
        ));
    }
    if func.allowed_in(state) {
        return None;
    }
    let allowed: Vec<String> =
        MachineState::ALL.iter().filter(|s| func.allowed_in(**s)).map(|s| format!("{s:?}")).collect();
    Some(if allowed.is_empty() && func == Function::CancelStep {
        format!("not allowed in state {state:?} (in no state of this FMU: steps are synchronous)")
    } else if allowed.is_empty() {
        format!("not allowed in state {state:?} (in no state of this FMU)")
    } else {
        format!("not allowed in state {state:?} (allowed in {})", allowed.join(", "))
    })
}

/// How deep the logger's calls back into its instance may nest with their own messages
/// delivered: the refusals of calls the logger makes while handling those are not delivered, so
/// a logger that calls back on every message cannot recurse without end.
const MAX_NESTED: u8 = 1;

/// Run `f` on the instance behind `c` if the state rules allow `func` now, catching panics;
/// a refusal becomes its status and one log line `"<func>: <message>"`. Then deliver the queued
/// log messages (and carry out an fmi2FreeInstance that came during the call). Everything after
/// the handle check runs inside the panic boundary; a second thread's call is refused.
#[inline(always)]
pub(crate) unsafe fn with<M: Model>(
    c: fmi2Component,
    func: Function,
    f: impl FnOnce(&mut Instance<M>) -> Outcome,
) -> fmi2Status {
    // Nothing behind a handle that is not a live instance of `M` is touched, so there is no
    // logger to tell: the status is all the master gets.
    let (slot, p, nested) = match registry::enter::<M>(c as usize) {
        None => return ERROR,
        Some(registry::Entry::Busy(slot)) => {
            let _ = catch_unwind(|| slot.refuse_concurrent(func.name()));
            return ERROR;
        }
        Some(registry::Entry::Outer(slot, p)) => (slot, p as *mut Instance<M>, false),
        Some(registry::Entry::Nested(slot, p)) => (slot, p as *mut Instance<M>, true),
    };
    // SAFETY: `p` is a live `Box<Instance<M>>` from `instantiate`, held by this call (or, nested,
    // by the call whose logger this is, which holds no reference to it meanwhile).
    let status = match catch_unwind(AssertUnwindSafe(|| unsafe { call(slot, p, func, f) })) {
        Ok(status) => status,
        Err(payload) => {
            // A panic in logging or delivery: no reference to the instance is alive any more.
            // SAFETY: as above.
            let _ = catch_unwind(AssertUnwindSafe(|| unsafe {
                (*p).calls = Default::default();
                slot.delivering(false);
                (*p).mark_fatal(func.name(), panic_text(&*payload));
                drop((*p).logger().take_queued());
            }));
            Status::Fatal as fmi2Status
        }
    };
    if !nested && slot.release() {
        // SAFETY: fmi2FreeInstance came during the call; nothing refers to the instance now.
        unsafe { drop_instance(slot, p) };
    }
    status
}

/// The body of [`with`], inside its panic boundary.
///
/// # Safety
/// `p` is live and held by this call or, nested, by the outer call on this thread.
#[inline(always)]
unsafe fn call<M: Model>(
    slot: &'static registry::Slot,
    p: *mut Instance<M>,
    func: Function,
    f: impl FnOnce(&mut Instance<M>) -> Outcome,
) -> fmi2Status {
    // SAFETY: the caller's contract; `inst` is not used after the delivery starts.
    let inst = unsafe { &mut *p };
    let outer = inst.calls.delivering;
    let status = match forbidden(func, inst.api(), inst.interface(), inst.state(), outer) {
        Some(why) => inst.error(func.name(), format_args!("{why}")) as fmi2Status,
        // The closure answers with the status (a refusal is logged inside it), so that what
        // crosses catch_unwind is one integer, not the whole Outcome.
        None => match catch_unwind(AssertUnwindSafe(|| match f(&mut *inst) {
            Ok(()) => Status::Ok as fmi2Status,
            Err(r) => refused(inst, func, r),
        })) {
            Ok(status) => status,
            Err(payload) => {
                let _ = catch_unwind(AssertUnwindSafe(|| inst.mark_fatal(func.name(), panic_text(&*payload))));
                Status::Fatal as fmi2Status
            }
        },
    };
    // SAFETY: `inst` is not used below; the delivery functions re-borrow the instance only
    // between logger callbacks.
    unsafe {
        match outer {
            None => finish_outer(slot, p, func.name()),
            // The messages of this nested call, still inside the outer delivery.
            Some(_) if (*p).calls.nested < MAX_NESTED => {
                (*p).calls.nested += 1;
                deliver(slot, p);
                (*p).calls.nested -= 1;
            }
            Some(_) => drop((*p).logger().take_queued()),
        }
    }
    status
}

/// Log the refusal `r` of `func`; its status.
#[cold]
#[inline(never)]
fn refused<M: Model>(inst: &Instance<M>, func: Function, r: Refusal) -> fmi2Status {
    inst.log_refusal(func.name(), &r);
    r.status as fmi2Status
}

/// After the outermost call `func`: deliver its messages (the logger may ask for the instance to
/// be freed meanwhile: [`registry::Slot::free_pending`]).
///
/// # Safety
/// `p` is a live instance of this library held by this call, with no reference to it alive.
pub(crate) unsafe fn finish_outer<M: Model>(slot: &'static registry::Slot, p: *mut Instance<M>, func: &'static str) {
    // SAFETY: the caller's contract; each access is a short re-borrow between logger callbacks.
    unsafe {
        if !(*p).logger().has_queued() {
            return; // the per-step path: nothing to deliver
        }
        (*p).calls.delivering = Some(func);
        slot.delivering(true);
        deliver(slot, p);
        slot.delivering(false);
        (*p).calls.delivering = None;
    }
}

/// Hand the queued messages to the logger. No reference to the instance is alive while the
/// logger runs; once it has asked for the instance to be freed, nothing more is delivered.
///
/// # Safety
/// As [`finish_outer`].
unsafe fn deliver<M: Model>(slot: &'static registry::Slot, p: *mut Instance<M>) {
    loop {
        // SAFETY: the caller's contract; the borrow ends before the logger is called.
        let batch = unsafe { (*p).logger().take_queued() };
        if batch.is_empty() {
            return;
        }
        // SAFETY: as above.
        let ((callback, env), name) = unsafe { ((*p).logger().callback(), (*p).instance_name().to_owned()) };
        for m in batch {
            // A free the logger asked for is deferred until the call returns, so `p` is live.
            if slot.free_pending() {
                return;
            }
            emit_text(callback, env, &name, m.status, m.category, &m.text);
        }
    }
}

/// Unregister and free the instance.
///
/// # Safety
/// `p` is the live instance in `slot` from [`instantiate`], held by this thread, with no
/// reference to it alive.
pub(crate) unsafe fn drop_instance<M: Model>(slot: &'static registry::Slot, p: *mut Instance<M>) {
    registry::remove(slot);
    // SAFETY: the caller's contract; unregistered, so no later call reaches it.
    let _ = catch_unwind(AssertUnwindSafe(|| drop(unsafe { Box::from_raw(p) })));
}

/// The instance behind a component handed out by this library, if it is a live instance of `M`
/// (NULL otherwise): for tests and embedders that look at an instance between calls.
pub fn instance_of<M: Model>(c: fmi2Component) -> *mut Instance<M> {
    registry::instance_ptr::<M>(c).map_or(std::ptr::null_mut(), |p| p as *mut Instance<M>)
}

/// The `n` elements at `p` (NULL is fine when `n` is 0).
///
/// # Safety
/// FMI 2.0 §2.1.7: a non-NULL array argument holds the stated number of elements and outlives the call.
pub(crate) unsafe fn slice<'a, T>(p: *const T, n: usize) -> Option<&'a [T]> {
    match (n, p.is_null()) {
        (0, _) => Some(&[]),
        (_, true) => None,
        // SAFETY: the caller's contract.
        _ => Some(unsafe { std::slice::from_raw_parts(p, n) }),
    }
}

/// As [`slice`], for output arrays.
///
/// # Safety
/// As [`slice`], and nothing else refers to the array during the call.
pub(crate) unsafe fn slice_mut<'a, T>(p: *mut T, n: usize) -> Option<&'a mut [T]> {
    match (n, p.is_null()) {
        (0, _) => Some(&mut []),
        (_, true) => None,
        // SAFETY: the caller's contract.
        _ => Some(unsafe { std::slice::from_raw_parts_mut(p, n) }),
    }
}

pub(crate) fn null(arg: &str) -> Refusal {
    Refusal::error(format!("argument '{arg}' is NULL"))
}

/// The C string at `p`, if not NULL.
///
/// # Safety
/// FMI 2.0 §2.1.2: a non-NULL `fmi2String` is a NUL-terminated string that outlives the call.
pub(crate) unsafe fn c_str<'a>(p: *const c_char) -> Option<&'a CStr> {
    // SAFETY: the caller's contract.
    (!p.is_null()).then(|| unsafe { CStr::from_ptr(p) })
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
            MODEL_EXCHANGE if crate::model::has_model_exchange::<M>() => Interface::ModelExchange,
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
        let expected = crate::xml::guid::<M>();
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

/// Box and register a new instance, then deliver what it logged (`func` instantiated it); NULL
/// if the logger freed it meanwhile, or if the library's table of instances is full.
pub(crate) fn register<M: Model>(inst: Instance<M>, func: &'static str) -> fmi2Component {
    let (callback, env) = inst.logger().callback();
    let (name, api) = (inst.instance_name().to_owned(), inst.api());
    let p = Box::into_raw(Box::new(inst));
    let Some((handle, slot)) = registry::insert(p as *mut (), api, callback, env as usize, &name) else {
        // SAFETY: `p` was just made and never handed out.
        let inst = unsafe { Box::from_raw(p) };
        let text = format_args!("{func}: refused: {} instances of this library are live already", registry::SLOTS);
        emit(callback, env, &name, Status::Error, Category::StatusError, text);
        drop(inst);
        return std::ptr::null_mut();
    };
    // SAFETY: `p` was just made, is held by this thread, and nothing else refers to it.
    unsafe { finish_outer(slot, p, func) };
    if slot.release() {
        // SAFETY: the logger asked for it to be freed; nothing refers to it.
        unsafe { drop_instance(slot, p) };
        return std::ptr::null_mut();
    }
    handle as fmi2Component
}

/// `fmi2FreeInstance`: frees the instance and the FMU states the master still holds. Called from
/// the logger, or while another thread is in a call on the instance, it is carried out when
/// that call returns. A handle that is not a live instance of this model (NULL, freed, another
/// model's) is ignored, untouched; an FMI 3.0 instance is refused (fmi3FreeInstance frees it).
pub unsafe fn free_instance<M: Model>(c: fmi2Component) {
    // SAFETY: the caller's contract.
    unsafe { free_instance_as::<M>(Function::FreeInstance, c) }
}

/// [`free_instance`] as `func` (fmi2FreeInstance or fmi3FreeInstance).
///
/// # Safety
/// As [`with`].
pub(crate) unsafe fn free_instance_as<M: Model>(func: Function, c: fmi2Component) {
    match registry::api_of::<M>(c as usize) {
        None => return,
        Some(api) if api != func.api() => {
            // SAFETY: `with` checks `c`; it refuses a function of the other FMI version.
            unsafe { with::<M>(c, func, |_| Ok(())) };
            return;
        }
        Some(_) => {}
    }
    match registry::enter::<M>(c as usize) {
        None => {}
        Some(registry::Entry::Busy(slot) | registry::Entry::Nested(slot, _)) => slot.request_free(),
        // SAFETY: held by this call, and no reference to the instance is alive.
        Some(registry::Entry::Outer(slot, p)) => unsafe { drop_instance(slot, p as *mut Instance<M>) },
    }
}

/// `fmi2SetDebugLogging`.
pub unsafe fn set_debug_logging<M: Model>(
    c: fmi2Component,
    logging_on: fmi2Boolean,
    n: usize,
    categories: *const fmi2String,
) -> fmi2Status {
    // SAFETY: the caller's contract.
    unsafe { set_debug_logging_as::<M>(Function::SetDebugLogging, c, logging_on != 0, n, categories) }
}

/// `fmi2SetDebugLogging` or `fmi3SetDebugLogging` (`func`).
///
/// # Safety
/// `categories` holds `n` strings (NULL or NUL-terminated); `c` as in `with`.
pub(crate) unsafe fn set_debug_logging_as<M: Model>(
    func: Function,
    c: fmi2Component,
    logging_on: bool,
    n: usize,
    categories: *const fmi2String,
) -> fmi2Status {
    // SAFETY: FMI 2.0 §2.1.5, FMI 3.0 §2.3.1: `categories` holds `n` strings (NULL or NUL-terminated).
    let cats =
        unsafe { slice(categories, n) }.map(|cats| cats.iter().map(|&p| unsafe { c_str(p) }).collect::<Vec<_>>());
    // SAFETY: `with` checks `c` (see there).
    unsafe { with::<M>(c, func, |inst| inst.set_debug_logging(logging_on, &cats.ok_or_else(|| null("categories"))?)) }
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
    unsafe { with::<M>(c, Function::SetupExperiment, |inst| inst.setup_experiment(tolerance, start_time, stop)) }
}

/// `fmi2EnterInitializationMode`.
pub unsafe fn enter_initialization_mode<M: Model>(c: fmi2Component) -> fmi2Status {
    // SAFETY: `with` checks `c`.
    unsafe { with::<M>(c, Function::EnterInitializationMode, |i| i.enter_initialization_mode()) }
}

/// `fmi2ExitInitializationMode`.
pub unsafe fn exit_initialization_mode<M: Model>(c: fmi2Component) -> fmi2Status {
    // SAFETY: `with` checks `c`.
    unsafe { with::<M>(c, Function::ExitInitializationMode, |i| i.exit_initialization_mode()) }
}

/// `fmi2Terminate`.
pub unsafe fn terminate<M: Model>(c: fmi2Component) -> fmi2Status {
    // SAFETY: `with` checks `c`.
    unsafe { with::<M>(c, Function::Terminate, |i| i.terminate()) }
}

/// `fmi2Reset`.
pub unsafe fn reset<M: Model>(c: fmi2Component) -> fmi2Status {
    // SAFETY: `with` checks `c`.
    unsafe { with::<M>(c, Function::Reset, |i| i.reset()) }
}

macro_rules! getter {
    ($(#[$doc:meta])* $name:ident, $func:ident, $t:ty, $method:ident) => {
        $(#[$doc])*
        #[inline]
        pub unsafe fn $name<M: Model>(c: fmi2Component, vr: *const fmi2ValueReference, nvr: usize, value: *mut $t) -> fmi2Status {
            // SAFETY: FMI 2.0 §2.1.7: `vr` and `value` hold `nvr` elements; `with` checks `c`.
            unsafe {
                let (vr, value) = (slice(vr, nvr), slice_mut(value, nvr));
                with::<M>(c, Function::$func, |inst| inst.$method(vr.ok_or_else(|| null("vr"))?, value.ok_or_else(|| null("value"))?))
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
                with::<M>(c, Function::$func, |inst| inst.$method(vr.ok_or_else(|| null("vr"))?, value.ok_or_else(|| null("value"))?))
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
    unsafe { with::<M>(c, Function::GetString, |inst| inst.string_access(nvr)) }
}

/// `fmi2SetString`: no String variables.
pub unsafe fn set_string<M: Model>(
    c: fmi2Component,
    _vr: *const fmi2ValueReference,
    nvr: usize,
    _value: *const fmi2String,
) -> fmi2Status {
    // SAFETY: `with` checks `c`; the arrays are not touched.
    unsafe { with::<M>(c, Function::SetString, |inst| inst.string_access(nvr)) }
}

/// `fmi2GetFMUstate`: a new state, or overwrite `*state` in place when it is one of this instance's.
pub unsafe fn get_fmu_state<M: Model>(c: fmi2Component, state: *mut fmi2FMUstate) -> fmi2Status {
    // SAFETY: the caller's contract.
    unsafe { get_fmu_state_as::<M>(Function::GetFMUstate, c, state) }
}

/// [`get_fmu_state`] as `func` (the FMI 2.0 or the FMI 3.0 function).
///
/// # Safety
/// As [`get_fmu_state`].
pub(crate) unsafe fn get_fmu_state_as<M: Model>(
    func: Function,
    c: fmi2Component,
    state: *mut fmi2FMUstate,
) -> fmi2Status {
    // SAFETY: FMI 2.0 §2.1.8: `state` is NULL or points to the master's FMUstate variable;
    // `with` checks `c`.
    unsafe {
        let slot = state.as_mut();
        with::<M>(c, func, |inst| inst.get_fmu_state(slot.ok_or_else(|| null("FMUstate"))?))
    }
}

/// `fmi2SetFMUstate`: only a state this instance handed out (checked before it is read).
pub unsafe fn set_fmu_state<M: Model>(c: fmi2Component, state: fmi2FMUstate) -> fmi2Status {
    // SAFETY: the caller's contract.
    unsafe { set_fmu_state_as::<M>(Function::SetFMUstate, c, state) }
}

/// [`set_fmu_state`] as `func` (the FMI 2.0 or the FMI 3.0 function).
///
/// # Safety
/// As [`set_fmu_state`].
pub(crate) unsafe fn set_fmu_state_as<M: Model>(func: Function, c: fmi2Component, state: fmi2FMUstate) -> fmi2Status {
    // SAFETY: `with` checks `c`; `state` is only compared with the instance's registry.
    unsafe {
        with::<M>(c, func, |inst| {
            if state.is_null() {
                return Err(null("FMUstate"));
            }
            inst.set_fmu_state(state)
        })
    }
}

/// `fmi2FreeFMUstate`: frees `*state` and sets it to NULL (NULL is ignored).
pub unsafe fn free_fmu_state<M: Model>(c: fmi2Component, state: *mut fmi2FMUstate) -> fmi2Status {
    // SAFETY: the caller's contract.
    unsafe { free_fmu_state_as::<M>(Function::FreeFMUstate, c, state) }
}

/// [`free_fmu_state`] as `func` (the FMI 2.0 or the FMI 3.0 function).
///
/// # Safety
/// As [`free_fmu_state`].
pub(crate) unsafe fn free_fmu_state_as<M: Model>(
    func: Function,
    c: fmi2Component,
    state: *mut fmi2FMUstate,
) -> fmi2Status {
    // SAFETY: as `get_fmu_state`.
    unsafe {
        let slot = state.as_mut();
        with::<M>(c, func, |inst| match slot {
            Some(slot) => inst.free_fmu_state(slot),
            None => Ok(()),
        })
    }
}

/// `fmi2SerializedFMUstateSize`.
pub unsafe fn serialized_fmu_state_size<M: Model>(
    c: fmi2Component,
    state: fmi2FMUstate,
    size: *mut usize,
) -> fmi2Status {
    // SAFETY: the caller's contract.
    unsafe { serialized_fmu_state_size_as::<M>(Function::SerializedFMUstateSize, c, state, size) }
}

/// [`serialized_fmu_state_size`] as `func` (the FMI 2.0 or the FMI 3.0 function).
///
/// # Safety
/// As [`serialized_fmu_state_size`].
pub(crate) unsafe fn serialized_fmu_state_size_as<M: Model>(
    func: Function,
    c: fmi2Component,
    state: fmi2FMUstate,
    size: *mut usize,
) -> fmi2Status {
    // SAFETY: `size` is NULL or points to the master's size_t; `with` checks `c`.
    unsafe {
        let size = size.as_mut();
        with::<M>(c, func, |inst| {
            let size = size.ok_or_else(|| null("size"))?;
            *size = inst.serialized_fmu_state_size(state)?;
            Ok(())
        })
    }
}

/// `fmi2SerializeFMUstate`: `size` must be at least [`serialized_fmu_state_size`].
pub unsafe fn serialize_fmu_state<M: Model>(
    c: fmi2Component,
    state: fmi2FMUstate,
    buf: *mut fmi2Byte,
    size: usize,
) -> fmi2Status {
    // SAFETY: the caller's contract.
    unsafe { serialize_fmu_state_as::<M>(Function::SerializeFMUstate, c, state, buf, size) }
}

/// [`serialize_fmu_state`] as `func` (the FMI 2.0 or the FMI 3.0 function).
///
/// # Safety
/// As [`serialize_fmu_state`].
pub(crate) unsafe fn serialize_fmu_state_as<M: Model>(
    func: Function,
    c: fmi2Component,
    state: fmi2FMUstate,
    buf: *mut fmi2Byte,
    size: usize,
) -> fmi2Status {
    // SAFETY: FMI 2.0 §2.1.8: `buf` holds `size` bytes; `with` checks `c`.
    unsafe {
        let buf = slice_mut(buf as *mut u8, size);
        with::<M>(c, func, |inst| inst.serialize_fmu_state(state, buf))
    }
}

/// `fmi2DeSerializeFMUstate`: a checked state into `*state`, new or reusing the state there.
pub unsafe fn de_serialize_fmu_state<M: Model>(
    c: fmi2Component,
    buf: *const fmi2Byte,
    size: usize,
    state: *mut fmi2FMUstate,
) -> fmi2Status {
    // SAFETY: the caller's contract.
    unsafe { de_serialize_fmu_state_as::<M>(Function::DeSerializeFMUstate, c, buf, size, state) }
}

/// [`de_serialize_fmu_state`] as `func` (the FMI 2.0 or the FMI 3.0 function).
///
/// # Safety
/// As [`de_serialize_fmu_state`].
pub(crate) unsafe fn de_serialize_fmu_state_as<M: Model>(
    func: Function,
    c: fmi2Component,
    buf: *const fmi2Byte,
    size: usize,
    state: *mut fmi2FMUstate,
) -> fmi2Status {
    // SAFETY: FMI 2.0 §2.1.8: `buf` holds `size` bytes, `state` points to the master's
    // FMUstate variable; `with` checks `c`.
    unsafe {
        let (bytes, slot) = (slice(buf as *const u8, size), state.as_mut());
        with::<M>(c, func, |inst| {
            inst.de_serialize_fmu_state(
                bytes.ok_or_else(|| null("serializedState"))?,
                slot.ok_or_else(|| null("FMUstate"))?,
            )
        })
    }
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
        with::<M>(c, Function::GetDirectionalDerivative, |inst| {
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
        with::<M>(c, Function::SetRealInputDerivatives, |inst| {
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
        with::<M>(c, Function::GetRealOutputDerivatives, |_| Instance::<M>::unsupported("maxOutputDerivativeOrder=0"))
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
    unsafe { with::<M>(c, Function::DoStep, |i| i.do_step(current_communication_point, step)) }
}

/// `fmi2CancelStep`: always fmi2Error (steps are synchronous: the state table allows it nowhere).
pub unsafe fn cancel_step<M: Model>(c: fmi2Component) -> fmi2Status {
    // SAFETY: `with` checks `c`.
    unsafe { with::<M>(c, Function::CancelStep, |_| unreachable!("fmi2CancelStep is allowed in no state")) }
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
        with::<M>(c, func, |inst| {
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
    unsafe { with::<M>(c, Function::EnterEventMode, |i| i.enter_event_mode()) }
}

/// `fmi2NewDiscreteStates`: the model's event update into `*event_info`.
pub unsafe fn new_discrete_states<M: Model>(c: fmi2Component, event_info: *mut fmi2EventInfo) -> fmi2Status {
    // SAFETY: FMI 2.0 §3.2.2: `event_info` is NULL or points to the master's fmi2EventInfo;
    // `with` checks `c`.
    unsafe {
        let out = event_info.as_mut();
        with::<M>(c, Function::NewDiscreteStates, |inst| {
            let out = out.ok_or_else(|| null("fmi2eventInfo"))?;
            let mut info = crate::instance::EventInfo::default();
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
    unsafe { with::<M>(c, Function::EnterContinuousTimeMode, |i| i.enter_continuous_time_mode()) }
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
        with::<M>(c, Function::CompletedIntegratorStep, |inst| {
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
    unsafe { with::<M>(c, Function::SetTime, |i| i.set_time(time)) }
}

/// `fmi2SetContinuousStates`.
pub unsafe fn set_continuous_states<M: Model>(c: fmi2Component, x: *const fmi2Real, nx: usize) -> fmi2Status {
    // SAFETY: FMI 2.0 §3.2.2: `x` holds `nx` elements; `with` checks `c`.
    unsafe {
        let x = slice(x, nx);
        with::<M>(c, Function::SetContinuousStates, |i| i.set_continuous_states(x.ok_or_else(|| null("x"))?))
    }
}

macro_rules! me_vector {
    ($(#[$doc:meta])* $name:ident, $func:ident, $method:ident, $arg:literal) => {
        $(#[$doc])*
        pub unsafe fn $name<M: Model>(c: fmi2Component, out: *mut fmi2Real, n: usize) -> fmi2Status {
            // SAFETY: FMI 2.0 §3.2.2: `out` holds `n` elements; `with` checks `c`.
            unsafe {
                let out = slice_mut(out, n);
                with::<M>(c, Function::$func, |i| i.$method(out.ok_or_else(|| null($arg))?))
            }
        }
    };
}

me_vector!(/// `fmi2GetEventIndicators`.
    get_event_indicators, GetEventIndicators, get_event_indicators, "eventIndicators");
me_vector!(/// `fmi2GetContinuousStates`.
    get_continuous_states, GetContinuousStates, get_continuous_states, "x");
me_vector!(/// `fmi2GetDerivatives`.
    get_derivatives, GetDerivatives, get_derivatives, "derivatives");
me_vector!(/// `fmi2GetNominalsOfContinuousStates`.
    get_nominals_of_continuous_states, GetNominalsOfContinuousStates, get_nominals, "x_nominal");

#[cfg(test)]
mod tests {
    use super::*;
    use std::ffi::c_void;

    /// A model with nothing in it: enough for the call wrapper.
    #[derive(Clone, Default, serde::Serialize, serde::Deserialize)]
    struct Nop;

    impl Model for Nop {
        const MODEL_IDENTIFIER: &'static str = "Nop";
        const MODEL_NAME: &'static str = "Nop";
        const GUID: crate::Guid = crate::Guid::Fixed("{nop}");
        const DESCRIPTION: &'static str = "nothing";
        const VARIABLES: &'static [crate::Variable<Self>] = &[];
        const UNITS: &'static [crate::Unit] = &[];
        const ENUMERATIONS: &'static [crate::EnumerationType] = &[];
        const DEFAULT_EXPERIMENT: crate::DefaultExperiment =
            crate::DefaultExperiment { start_time: 0.0, stop_time: 1.0, step_size: 0.1, tolerance: None };
        fn initialize(&mut self, _t0: f64) -> crate::ModelResult {
            Ok(())
        }
        fn update_outputs(&mut self, _t: f64) -> crate::ModelResult {
            Ok(())
        }
        fn do_step(&mut self, _t: f64, _h: f64) -> crate::Verdict {
            crate::Verdict::Continue
        }
    }

    extern "C" fn silent(
        _: *mut c_void,
        _: *const c_char,
        _: u32,
        _: *const c_char,
        _: *const c_char,
        _: *const c_char,
    ) {
    }

    /// Issue 27: the refusal's log line and the delivery run inside the panic boundary. With the
    /// message queue borrowed, logging the refusal of fmi2DoStep panics ("already borrowed"):
    /// the call answers fmi2Fatal instead of unwinding into the host (across `extern "C"`, an
    /// abort).
    #[test]
    fn a_panic_while_logging_is_contained() {
        type Fixed6 = extern "C" fn(*mut c_void, *const c_char, u32, *const c_char, *const c_char, *const c_char);
        // SAFETY: the first variadic argument arrives as a sixth fixed one (x86_64, aarch64).
        type Variadic =
            unsafe extern "C" fn(fmi2ComponentEnvironment, fmi2String, fmi2Status, fmi2String, fmi2String, ...);
        let logger: fmi2CallbackLogger = Some(unsafe { std::mem::transmute::<Fixed6, Variadic>(silent as Fixed6) });
        let inst = Instance::<Nop>::new(c"nop".into(), logger, std::ptr::null_mut(), false, None);
        let c = register(inst, "test");
        assert!(!c.is_null());
        // SAFETY: a live instance; the borrow is the fault this test injects.
        let held = unsafe { (*instance_of::<Nop>(c)).logger().hold_queue() };
        // SAFETY: `c` is live.
        let r = catch_unwind(AssertUnwindSafe(|| unsafe { with::<Nop>(c, Function::DoStep, |_| Ok(())) }));
        drop(held);
        assert_eq!(r.ok(), Some(Status::Fatal as fmi2Status), "the panic escaped the call");
        // SAFETY: as above.
        assert_eq!(unsafe { (*instance_of::<Nop>(c)).state() }, MachineState::Fatal);
        // SAFETY: `c` is live; fmi2FreeInstance is allowed in Fatal.
        unsafe { free_instance::<Nop>(c) };
        assert!(instance_of::<Nop>(c).is_null());
    }
}
