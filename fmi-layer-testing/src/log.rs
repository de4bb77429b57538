//! The capturing logger: every message an instance logs, and an optional call back into the
//! instance from inside the logger (the re-entrancy tests and the fuzz harness).

use std::cell::Cell;
use std::ffi::{c_char, c_void, CStr};
use std::sync::Mutex;

use fmi_layer::ffi::*;

/// A logged message: (status, category, message).
pub type Message = (u32, String, String);

/// What the logger does, once, after recording its next message.
pub enum Reentry {
    /// fmi2FreeInstance of the instance (the [`crate::Fmu`] then no longer frees it).
    Free,
    /// Any call on the component; its status is kept for [`Log::reentry_status`].
    Call(Box<dyn FnOnce(fmi2Component) -> u32>),
}

/// The logger's environment: the messages received, and the instance they are about.
#[derive(Default)]
pub struct Log {
    messages: Mutex<Vec<Message>>,
    /// Messages beyond this many are dropped (`None`: all are kept).
    limit: Cell<Option<usize>>,
    pub(crate) component: Cell<fmi2Component>,
    pub(crate) free: Cell<Option<unsafe fn(fmi2Component)>>,
    pub(crate) freed: Cell<bool>,
    armed: Cell<Option<Reentry>>,
    reentry_status: Cell<Option<u32>>,
}

impl Log {
    /// The messages received since the last `take`.
    pub fn take(&self) -> Vec<Message> {
        std::mem::take(&mut *self.messages.lock().unwrap())
    }
    /// Whether a message received (and not taken) contains `needle`.
    pub fn contains(&self, needle: &str) -> bool {
        self.messages.lock().unwrap().iter().any(|(_, _, m)| m.contains(needle))
    }
    /// The messages not taken, for an assertion's message.
    pub fn dump(&self) -> String {
        format!("{:#?}", self.messages.lock().unwrap())
    }
    /// The messages not taken, one a line.
    pub fn lines(&self) -> String {
        self.messages.lock().unwrap().iter().map(|(_, _, m)| m.as_str()).collect::<Vec<_>>().join("\n")
    }
    /// Keep at most `n` messages (a fuzzer's long call sequences).
    pub fn limit(&self, n: usize) {
        self.limit.set(Some(n));
    }
    /// At the next message, after recording it, the logger does `r` on the instance.
    pub fn arm(&self, r: Reentry) {
        self.armed.set(Some(r));
    }
    /// The armed [`Reentry`], no longer armed.
    pub fn disarm(&self) -> Option<Reentry> {
        self.armed.take()
    }
    /// The status of the last [`Reentry`] the logger carried out (fmi2OK for `Free`), taken.
    pub fn reentry_status(&self) -> Option<u32> {
        self.reentry_status.take()
    }

    fn record(&self, status: u32, category: String, message: String) {
        let mut messages = self.messages.lock().unwrap();
        if self.limit.get().is_none_or(|n| messages.len() < n) {
            messages.push((status, category, message));
        }
    }

    fn reenter(&self) {
        let Some(r) = self.armed.take() else { return };
        let c = self.component.get();
        let s = match r {
            Reentry::Free => {
                let free = self.free.get().expect("an instance to free");
                // SAFETY: `c` is the instance this log was given to, not freed before (`freed`).
                unsafe { free(c) };
                self.freed.set(true);
                fmi2Status_fmi2OK
            }
            Reentry::Call(f) => f(c),
        };
        self.reentry_status.set(Some(s));
    }
}

/// Non-variadic stand-in for the variadic logger: on x86_64 SysV (and aarch64 Linux) the first
/// variadic pointer argument arrives exactly like a sixth fixed one.
extern "C" fn logger(
    env: *mut c_void,
    name: *const c_char,
    status: u32,
    category: *const c_char,
    fmt: *const c_char,
    msg: *const c_char,
) {
    // SAFETY: `env` is the `Log` given to fmi2Instantiate, which outlives the instance; the
    // strings are C strings living across the call.
    unsafe {
        assert_eq!(CStr::from_ptr(fmt).to_bytes(), b"%s", "message must not be passed as the format");
        assert!(!name.is_null());
        let log = &*(env as *const Log);
        log.record(
            status,
            CStr::from_ptr(category).to_string_lossy().into_owned(),
            CStr::from_ptr(msg).to_string_lossy().into_owned(),
        );
        log.reenter();
    }
}

/// The FMI 3.0 logger (`fmi3LogMessageCallback`): records into the `Log` at `env`.
pub extern "C" fn log_message(env: *mut c_void, status: u32, category: *const c_char, message: *const c_char) {
    // SAFETY: `env` is the `Log` given to fmi3Instantiate*, which outlives the instance; the
    // strings are C strings living across the call.
    unsafe {
        let log = &*(env as *const Log);
        log.record(
            status,
            CStr::from_ptr(category).to_string_lossy().into_owned(),
            CStr::from_ptr(message).to_string_lossy().into_owned(),
        );
        log.reenter();
    }
}

/// A logger written as a function of six fixed arguments, `(env, name, status, category, "%s",
/// message)` (see `logger`).
pub type FixedLogger = extern "C" fn(*mut c_void, *const c_char, u32, *const c_char, *const c_char, *const c_char);
type Variadic = unsafe extern "C" fn(fmi2ComponentEnvironment, fmi2String, fmi2Status, fmi2String, fmi2String, ...);

/// Callbacks whose logger records into `log` (which must outlive the instance); no allocator.
pub fn callbacks(log: &Log) -> fmi2CallbackFunctions {
    callbacks_with(logger, log as *const Log as *mut c_void)
}

/// Callbacks with the logger `f` and the environment `env` (which must outlive the instance).
pub fn callbacks_with(f: FixedLogger, env: *mut c_void) -> fmi2CallbackFunctions {
    fmi2CallbackFunctions {
        // SAFETY: see `logger`.
        logger: Some(unsafe { std::mem::transmute::<FixedLogger, Variadic>(f) }),
        allocateMemory: None,
        freeMemory: None,
        stepFinished: None,
        componentEnvironment: env,
    }
}
