//! Forwarding messages to the importer's logger (FMI 2.0 `fmi2CallbackLogger` or FMI 3.0
//! `fmi3LogMessageCallback`), filtered by log category.
//!
//! Messages are queued while an FMI call runs and delivered by the ABI layer after the call has
//! finished with the instance ([`Logger::take_queued`]), so a logger that calls back into the
//! instance never finds it in the middle of an operation.

use std::cell::{Cell, RefCell};
use std::ffi::{CStr, CString};
use std::fmt;

use crate::ffi::fmi3LogMessageCallback;
use crate::ffi::{fmi2CallbackLogger, fmi2ComponentEnvironment};

use crate::ffi::Status;

/// The log categories declared in `LogCategories`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Category {
    StatusWarning = 0,
    StatusError = 1,
    StatusFatal = 2,
    All = 3,
    Events = 4,
    StatusDiscard = 5,
}

/// Number of log categories.
const N: usize = 6;

/// `(name, description)` of every category, indexed by `Category as usize`.
pub const LOG_CATEGORIES: [(&str, &str); N] = [
    ("logStatusWarning", "Messages returned with status fmi2Warning"),
    ("logStatusError", "Messages returned with status fmi2Error (always logged)"),
    ("logStatusFatal", "Messages returned with status fmi2Fatal (always logged)"),
    ("logAll", "All messages, including call traces"),
    ("logEvents", "State-machine transitions and step results"),
    ("logStatusDiscard", "Messages returned with status fmi2Discard"),
];

/// A category description of [`LOG_CATEGORIES`] (written with FMI 2.0 status names, e.g.
/// `fmi2Warning`) with the status names of `prefix` (`"fmi3"`: `fmi3Warning`).
pub fn with_status_prefix(description: &str, prefix: &str) -> String {
    description.replace("fmi2", prefix)
}

impl Category {
    const ALL: [Category; N] = [
        Category::StatusWarning,
        Category::StatusError,
        Category::StatusFatal,
        Category::All,
        Category::Events,
        Category::StatusDiscard,
    ];

    /// Name as declared in the model description.
    pub fn name(self) -> &'static str {
        LOG_CATEGORIES[self as usize].0
    }

    /// Name as a C string, for the logger callback.
    pub fn c_name(self) -> &'static CStr {
        [c"logStatusWarning", c"logStatusError", c"logStatusFatal", c"logAll", c"logEvents", c"logStatusDiscard"]
            [self as usize]
    }

    /// Look a category up by its name.
    pub fn from_name(name: &[u8]) -> Option<Category> {
        Self::ALL.into_iter().find(|c| c.name().as_bytes() == name)
    }

    /// Default category for a message returned with `status`.
    pub fn for_status(status: Status) -> Category {
        match status {
            Status::Warning => Category::StatusWarning,
            Status::Discard => Category::StatusDiscard,
            Status::Error => Category::StatusError,
            Status::Fatal => Category::StatusFatal,
            Status::Ok | Status::Pending => Category::All,
        }
    }
}

/// The importer's logger, of either FMI version.
#[derive(Clone, Copy)]
pub enum Callback {
    /// FMI 2.0: `(env, instanceName, status, category, format, ...)`.
    Fmi2(fmi2CallbackLogger),
    /// FMI 3.0: `(env, status, category, message)`.
    Fmi3(fmi3LogMessageCallback),
}

impl Callback {
    /// Whether there is a function to call.
    #[inline]
    pub fn is_some(&self) -> bool {
        match self {
            Callback::Fmi2(c) => c.is_some(),
            Callback::Fmi3(c) => c.is_some(),
        }
    }
}

impl From<fmi2CallbackLogger> for Callback {
    fn from(c: fmi2CallbackLogger) -> Self {
        Callback::Fmi2(c)
    }
}

/// A formatted message waiting for delivery.
pub struct Message {
    pub status: Status,
    pub category: Category,
    pub text: CString,
}

/// Logger callback, its environment, the instance name, the category switches and the queue of
/// messages not yet delivered.
pub struct Logger {
    callback: Callback,
    env: fmi2ComponentEnvironment,
    instance_name: CString,
    enabled: [bool; N],
    queued: RefCell<Vec<Message>>,
    /// Whether `queued` holds a message: the one load the ABI layer's per-call check needs.
    pending: Cell<bool>,
}

// SAFETY: the callback and environment belong to the importer, which must call the instance
// from one thread at a time (FMI 2.0); moving the instance between threads is allowed.
unsafe impl Send for Logger {}

impl Logger {
    /// A logger for `instance_name`; all categories start as `logging_on`.
    pub fn new(
        callback: impl Into<Callback>,
        env: fmi2ComponentEnvironment,
        instance_name: CString,
        logging_on: bool,
    ) -> Self {
        Logger {
            callback: callback.into(),
            env,
            instance_name,
            enabled: [logging_on; N],
            queued: RefCell::new(Vec::new()),
            pending: Cell::new(false),
        }
    }

    /// The callback and its environment.
    pub fn callback(&self) -> (Callback, fmi2ComponentEnvironment) {
        (self.callback, self.env)
    }

    /// Whether messages are waiting for delivery.
    #[inline]
    pub fn has_queued(&self) -> bool {
        self.pending.get()
    }

    /// The messages queued since the last call, oldest first.
    pub fn take_queued(&self) -> Vec<Message> {
        self.pending.set(false);
        std::mem::take(&mut *self.queued.borrow_mut())
    }

    /// The queue, borrowed: a test's way to make the next log line panic ("already borrowed").
    #[cfg(test)]
    pub(crate) fn hold_queue(&self) -> std::cell::RefMut<'_, Vec<Message>> {
        self.queued.borrow_mut()
    }

    /// The instance name given at fmi2Instantiate.
    pub fn instance_name(&self) -> &CStr {
        &self.instance_name
    }

    /// Whether a non-error message in `category` would be forwarded.
    #[inline]
    pub fn is_enabled(&self, category: Category) -> bool {
        self.callback.is_some() && (self.enabled[category as usize] || self.enabled[Category::All as usize])
    }

    /// Whether any category is on.
    pub fn logging_on(&self) -> bool {
        self.enabled.iter().any(|&e| e)
    }

    /// Switch every category on or off.
    pub fn set_all(&mut self, on: bool) {
        self.enabled = [on; N];
    }

    /// Switch one category on or off.
    pub fn set(&mut self, category: Category, on: bool) {
        self.enabled[category as usize] = on;
    }

    /// Log `args` with `status` in the default category for that status.
    pub fn log(&self, status: Status, args: fmt::Arguments<'_>) {
        self.log_in(status, Category::for_status(status), args);
    }

    /// Log in an explicit category. Error and fatal messages are always forwarded; others only
    /// when their category (or logAll) is enabled. Formats (allocates) only when forwarding; the
    /// message is queued for delivery after the current call.
    #[inline]
    pub fn log_in(&self, status: Status, category: Category, args: fmt::Arguments<'_>) {
        let always = matches!(status, Status::Error | Status::Fatal);
        if always && self.callback.is_some() || self.is_enabled(category) {
            self.queue(status, category, args);
        }
    }

    /// Log whatever the category switches say (for the reason a call returned a non-OK status
    /// that the master must act on, e.g. terminateSimulation).
    pub fn log_always(&self, status: Status, category: Category, args: fmt::Arguments<'_>) {
        if self.callback.is_some() {
            self.queue(status, category, args);
        }
    }

    #[cold]
    #[inline(never)]
    fn queue(&self, status: Status, category: Category, args: fmt::Arguments<'_>) {
        let text = c_text(args);
        self.queued.borrow_mut().push(Message { status, category, text });
        self.pending.set(true);
    }
}

/// `args` as a C string (interior NULs written as `\0`).
fn c_text(args: fmt::Arguments<'_>) -> CString {
    CString::new(fmt::format(args).replace('\0', "\\0")).unwrap_or_default()
}

/// Format `args` and call the logger at once (for messages without an instance).
pub(crate) fn emit(
    callback: Callback,
    env: fmi2ComponentEnvironment,
    instance_name: &CStr,
    status: Status,
    category: Category,
    args: fmt::Arguments<'_>,
) {
    if callback.is_some() {
        emit_text(callback, env, instance_name, status, category, &c_text(args));
    }
}

/// Call the logger: FMI 2.0's variadic one as `logger(env, name, status, category, "%s", text)`,
/// FMI 3.0's as `logMessage(env, status, category, text)`.
pub(crate) fn emit_text(
    callback: Callback,
    env: fmi2ComponentEnvironment,
    instance_name: &CStr,
    status: Status,
    category: Category,
    text: &CStr,
) {
    match callback {
        // SAFETY: all strings are valid NUL-terminated C strings living across the call; the
        // message is passed as a "%s" argument, never as the format.
        Callback::Fmi2(Some(cb)) => unsafe {
            cb(env, instance_name.as_ptr(), status as u32, category.c_name().as_ptr(), c"%s".as_ptr(), text.as_ptr());
        },
        // SAFETY: as above; FMI 3.0 passes the message as it is.
        Callback::Fmi3(Some(cb)) => unsafe { cb(env, status as u32, category.c_name().as_ptr(), text.as_ptr()) },
        Callback::Fmi2(None) | Callback::Fmi3(None) => {}
    }
}
