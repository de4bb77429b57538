//! Which FMI 2.0 function may be called in which state: one table, laid out like the state
//! table of the standard (FMI 2.0.x §4.2.4, Co-Simulation) and enforced in one place,
//! [`crate::abi`]'s call wrapper, before any instance code runs.
//!
//! Departures from the standard's table, on purpose: `StepInProgress` and `StepCanceled` never
//! occur (steps are synchronous), so `fmi2CancelStep` is allowed nowhere; `fmi2FreeInstance`
//! is also allowed in `Fatal`, so a host can release an instance whose call panicked.
//! The last column says which functions a logger may call on the instance whose message it is
//! handling (reads only; see [`crate::abi`]).

use crate::instance::MachineState;

/// The FMI 2.0 functions that take an instance (all but `fmi2GetTypesPlatform`,
/// `fmi2GetVersion` and `fmi2Instantiate`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Function {
    SetDebugLogging,
    FreeInstance,
    SetupExperiment,
    EnterInitializationMode,
    ExitInitializationMode,
    Terminate,
    Reset,
    GetReal,
    GetInteger,
    GetBoolean,
    GetString,
    SetReal,
    SetInteger,
    SetBoolean,
    SetString,
    GetFMUstate,
    SetFMUstate,
    FreeFMUstate,
    SerializedFMUstateSize,
    SerializeFMUstate,
    DeSerializeFMUstate,
    GetDirectionalDerivative,
    SetRealInputDerivatives,
    GetRealOutputDerivatives,
    DoStep,
    CancelStep,
    GetStatus,
    GetRealStatus,
    GetIntegerStatus,
    GetBooleanStatus,
    GetStringStatus,
}

const Y: bool = true;
const N: bool = false;

/// A row of [`STATE_TABLE`]: may `function` be called in each state, and from the logger.
pub struct Rule {
    pub function: Function,
    pub name: &'static str,
    /// Instantiated, InitializationMode, StepComplete, StepFailed, Terminated, Fatal.
    pub states: [bool; 6],
    pub from_logger: bool,
}

const fn rule(function: Function, name: &'static str, states: [bool; 6], from_logger: bool) -> Rule {
    Rule { function, name, states, from_logger }
}

use Function as F;

/// The state rules of every function, in the order of [`Function`].
#[rustfmt::skip]
pub const STATE_TABLE: [Rule; 31] = [
    //                                                             Inst Init Step Fail Term Fatal  logger
    rule(F::SetDebugLogging,          "fmi2SetDebugLogging",          [Y,   Y,   Y,   Y,   Y,   N],  N),
    rule(F::FreeInstance,             "fmi2FreeInstance",             [Y,   Y,   Y,   Y,   Y,   Y],  N),
    rule(F::SetupExperiment,          "fmi2SetupExperiment",          [Y,   N,   N,   N,   N,   N],  N),
    rule(F::EnterInitializationMode,  "fmi2EnterInitializationMode",  [Y,   N,   N,   N,   N,   N],  N),
    rule(F::ExitInitializationMode,   "fmi2ExitInitializationMode",   [N,   Y,   N,   N,   N,   N],  N),
    rule(F::Terminate,                "fmi2Terminate",                [N,   N,   Y,   Y,   N,   N],  N),
    rule(F::Reset,                    "fmi2Reset",                    [Y,   Y,   Y,   Y,   Y,   N],  N),
    rule(F::GetReal,                  "fmi2GetReal",                  [N,   Y,   Y,   Y,   Y,   N],  Y),
    rule(F::GetInteger,               "fmi2GetInteger",               [N,   Y,   Y,   Y,   Y,   N],  Y),
    rule(F::GetBoolean,               "fmi2GetBoolean",               [N,   Y,   Y,   Y,   Y,   N],  Y),
    rule(F::GetString,                "fmi2GetString",                [N,   Y,   Y,   Y,   Y,   N],  Y),
    rule(F::SetReal,                  "fmi2SetReal",                  [Y,   Y,   Y,   N,   N,   N],  N),
    rule(F::SetInteger,               "fmi2SetInteger",               [Y,   Y,   Y,   N,   N,   N],  N),
    rule(F::SetBoolean,               "fmi2SetBoolean",               [Y,   Y,   Y,   N,   N,   N],  N),
    rule(F::SetString,                "fmi2SetString",                [Y,   Y,   Y,   N,   N,   N],  N),
    rule(F::GetFMUstate,              "fmi2GetFMUstate",              [Y,   Y,   Y,   Y,   Y,   N],  N),
    rule(F::SetFMUstate,              "fmi2SetFMUstate",              [Y,   Y,   Y,   Y,   Y,   N],  N),
    rule(F::FreeFMUstate,             "fmi2FreeFMUstate",             [Y,   Y,   Y,   Y,   Y,   N],  N),
    rule(F::SerializedFMUstateSize,   "fmi2SerializedFMUstateSize",   [Y,   Y,   Y,   Y,   Y,   N],  N),
    rule(F::SerializeFMUstate,        "fmi2SerializeFMUstate",        [Y,   Y,   Y,   Y,   Y,   N],  N),
    rule(F::DeSerializeFMUstate,      "fmi2DeSerializeFMUstate",      [Y,   Y,   Y,   Y,   Y,   N],  N),
    rule(F::GetDirectionalDerivative, "fmi2GetDirectionalDerivative", [N,   Y,   Y,   Y,   Y,   N],  N),
    rule(F::SetRealInputDerivatives,  "fmi2SetRealInputDerivatives",  [Y,   Y,   Y,   N,   N,   N],  N),
    rule(F::GetRealOutputDerivatives, "fmi2GetRealOutputDerivatives", [N,   N,   Y,   Y,   Y,   N],  N),
    rule(F::DoStep,                   "fmi2DoStep",                   [N,   N,   Y,   N,   N,   N],  N),
    rule(F::CancelStep,               "fmi2CancelStep",               [N,   N,   N,   N,   N,   N],  N),
    rule(F::GetStatus,                "fmi2GetStatus",                [N,   N,   Y,   Y,   Y,   N],  Y),
    rule(F::GetRealStatus,            "fmi2GetRealStatus",            [N,   N,   Y,   Y,   Y,   N],  Y),
    rule(F::GetIntegerStatus,         "fmi2GetIntegerStatus",         [N,   N,   Y,   Y,   Y,   N],  Y),
    rule(F::GetBooleanStatus,         "fmi2GetBooleanStatus",         [N,   N,   Y,   Y,   Y,   N],  Y),
    rule(F::GetStringStatus,          "fmi2GetStringStatus",          [N,   N,   Y,   Y,   Y,   N],  Y),
];

/// The states in the column order of [`STATE_TABLE`].
pub const STATES: [MachineState; 6] = [
    MachineState::Instantiated,
    MachineState::InitializationMode,
    MachineState::StepComplete,
    MachineState::StepFailed,
    MachineState::Terminated,
    MachineState::Fatal,
];

impl Function {
    /// This function's row of [`STATE_TABLE`].
    pub const fn rule(self) -> &'static Rule {
        &STATE_TABLE[self as usize]
    }

    /// The C name, e.g. `"fmi2DoStep"`.
    pub const fn name(self) -> &'static str {
        self.rule().name
    }

    /// May this function be called in `state`?
    pub const fn allowed_in(self, state: MachineState) -> bool {
        let column = match state {
            MachineState::Instantiated => 0,
            MachineState::InitializationMode => 1,
            MachineState::StepComplete => 2,
            MachineState::StepFailed => 3,
            MachineState::Terminated => 4,
            MachineState::Fatal => 5,
        };
        self.rule().states[column]
    }

    /// May a logger call it on the instance whose message it is handling?
    pub const fn allowed_from_logger(self) -> bool {
        self.rule().from_logger
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rows_are_in_enum_order_and_named_after_their_function() {
        for (k, r) in STATE_TABLE.iter().enumerate() {
            assert_eq!(r.function as usize, k, "{} is out of place", r.name);
            assert_eq!(format!("fmi2{:?}", r.function), r.name);
        }
    }

    #[test]
    fn state_columns_follow_the_enum() {
        for (k, s) in STATES.iter().enumerate() {
            let column: Vec<bool> = STATE_TABLE.iter().map(|r| r.states[k]).collect();
            let asked: Vec<bool> = STATE_TABLE.iter().map(|r| r.function.allowed_in(*s)).collect();
            assert_eq!(column, asked, "column {k} is not {s:?}");
        }
    }
}
