//! What calls answer, in one place. A model's calls answer [`ModelResult`] (done, or
//! [`Refused`] with a message) or, for steps and events, a [`Verdict`]; the instance turns them
//! into an [`Outcome`]: done, or a [`Refusal`] with the status to return and how to log it
//! ([`Report`]). The C boundary alone turns an [`Outcome`] into a C status.

use crate::ffi::Status;

/// What a model's step or event update asks of the simulation.
#[must_use]
#[derive(Clone, Debug, PartialEq)]
pub enum Verdict {
    /// Go on.
    Continue,
    /// A legitimate end: the model's physics left its domain (`reason` names time and state).
    /// Co-Simulation: fmi2DoStep returns fmi2Discard with fmi2Terminated; Model Exchange:
    /// terminateSimulation with fmi2Warning.
    Terminate { reason: String },
    /// The call cannot be carried out (bad inputs or parameters, misuse): fmi2Error.
    Error(String),
}

impl From<ModelResult> for Verdict {
    fn from(r: ModelResult) -> Self {
        r.map_or_else(|e| Verdict::Error(e.0), |()| Verdict::Continue)
    }
}

/// A model's refusal of a call, in words (fmi2Error with this message; the instance stays as it
/// was). Made from a `String` or `&str`, so `?` and `.into()` turn messages into it.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Refused(pub String);

/// What a model's call that returns nothing gives: done, or [`Refused`].
pub type ModelResult<T = ()> = Result<T, Refused>;

impl From<String> for Refused {
    fn from(message: String) -> Self {
        Refused(message)
    }
}

impl From<&str> for Refused {
    fn from(message: &str) -> Self {
        Refused(message.into())
    }
}

impl From<Refused> for String {
    fn from(r: Refused) -> Self {
        r.0
    }
}

impl std::fmt::Display for Refused {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

/// Why an instance operation did not do what was asked: the status to return and the message
/// to log. [`crate::abi`] turns it into the C return value and, as [`Report`] says, one log line
/// `"<function>: <message>"`.
#[derive(Clone, Debug, PartialEq)]
pub struct Refusal {
    pub status: Status,
    pub message: String,
    pub report: Report,
}

/// How a [`Refusal`] is logged.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Report {
    /// In the category of its status (errors and fatal errors always).
    ByStatus,
    /// Whatever the categories: the end of the simulation, which the master must act on.
    Always,
    /// Not at all: the reason was logged before (a master that goes on after the end).
    Quiet,
}

impl Refusal {
    /// fmi2Error with `message`.
    pub fn error(message: impl Into<String>) -> Self {
        Refusal { status: Status::Error, message: message.into(), report: Report::ByStatus }
    }
    /// fmi2Discard with `message` (a status the FMU cannot deliver, FMI 2.0 §4.2.3).
    pub fn discard(message: impl Into<String>) -> Self {
        Refusal { status: Status::Discard, message: message.into(), report: Report::ByStatus }
    }
    /// `status` ending the simulation, for `message` (logged whatever the categories).
    pub fn end(status: Status, message: impl Into<String>) -> Self {
        Refusal { status, message: message.into(), report: Report::Always }
    }
    /// `status` again, without a log line.
    pub fn quiet(status: Status) -> Self {
        Refusal { status, message: String::new(), report: Report::Quiet }
    }
}

/// The result of an instance operation.
pub type Outcome<T = ()> = Result<T, Refusal>;

/// The FMI status an outcome answers with.
pub fn status_of<T>(outcome: &Outcome<T>) -> Status {
    match outcome {
        Ok(_) => Status::Ok,
        Err(r) => r.status,
    }
}
