//! Which FMI 2.0 or 3.0 function may be called in which state: one table for both versions and
//! both interfaces, laid out
//! like the state tables of the standard (FMI 2.0.x §4.2.4, Co-Simulation; §3.2.3, Model
//! Exchange) and enforced in one place, [`crate::abi`]'s call wrapper, before any instance code
//! runs. A co-simulation instance only ever reaches the CS states (StepComplete, StepFailed), a
//! Model Exchange instance only the ME states (EventMode, ContinuousTimeMode); the `only` column
//! refuses a function of the other interface in the states the two share.
//!
//! Departures from the standard's tables, on purpose: `StepInProgress` and `StepCanceled` never
//! occur (steps are synchronous), so `fmi2CancelStep` is allowed nowhere; `fmi2FreeInstance`
//! is also allowed in `Fatal`, so a host can release an instance whose call panicked. An ME
//! instance has no separate error state: a refused call leaves it where it was.
//! Corrections from the errata: fmi2GetDerivatives in Initialization Mode (FMI 2.0.1), and
//! fmi2GetNominalsOfContinuousStates there (FMI 2.0.3). fmi2SetReal (fmi3SetFloat64) of a
//! continuous state in Continuous-Time Mode (and, FMI 3.0, Event Mode) is a per-variable rule
//! of the instance, not a row here.
//! The last column says which functions a logger may call on the instance whose message it is
//! handling (reads only; see [`crate::abi`]).

use crate::common::machine::{Api, Interface, MachineState};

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
    EnterEventMode,
    NewDiscreteStates,
    EnterContinuousTimeMode,
    CompletedIntegratorStep,
    SetTime,
    SetContinuousStates,
    GetEventIndicators,
    GetContinuousStates,
    GetDerivatives,
    GetNominalsOfContinuousStates,
    // FMI 3.0 (the functions that take an instance).
    Fmi3SetDebugLogging,
    Fmi3FreeInstance,
    Fmi3EnterInitializationMode,
    Fmi3ExitInitializationMode,
    Fmi3EnterEventMode,
    Fmi3Terminate,
    Fmi3Reset,
    Fmi3GetFloat32,
    Fmi3GetFloat64,
    Fmi3GetInt8,
    Fmi3GetUInt8,
    Fmi3GetInt16,
    Fmi3GetUInt16,
    Fmi3GetInt32,
    Fmi3GetUInt32,
    Fmi3GetInt64,
    Fmi3GetUInt64,
    Fmi3GetBoolean,
    Fmi3GetString,
    Fmi3GetBinary,
    Fmi3GetClock,
    Fmi3SetFloat32,
    Fmi3SetFloat64,
    Fmi3SetInt8,
    Fmi3SetUInt8,
    Fmi3SetInt16,
    Fmi3SetUInt16,
    Fmi3SetInt32,
    Fmi3SetUInt32,
    Fmi3SetInt64,
    Fmi3SetUInt64,
    Fmi3SetBoolean,
    Fmi3SetString,
    Fmi3SetBinary,
    Fmi3SetClock,
    Fmi3GetNumberOfVariableDependencies,
    Fmi3GetVariableDependencies,
    Fmi3GetFMUState,
    Fmi3SetFMUState,
    Fmi3FreeFMUState,
    Fmi3SerializedFMUStateSize,
    Fmi3SerializeFMUState,
    Fmi3DeserializeFMUState,
    Fmi3GetDirectionalDerivative,
    Fmi3GetAdjointDerivative,
    Fmi3EnterConfigurationMode,
    Fmi3ExitConfigurationMode,
    Fmi3GetIntervalDecimal,
    Fmi3GetIntervalFraction,
    Fmi3GetShiftDecimal,
    Fmi3GetShiftFraction,
    Fmi3SetIntervalDecimal,
    Fmi3SetIntervalFraction,
    Fmi3SetShiftDecimal,
    Fmi3SetShiftFraction,
    Fmi3EvaluateDiscreteStates,
    Fmi3UpdateDiscreteStates,
    Fmi3EnterContinuousTimeMode,
    Fmi3CompletedIntegratorStep,
    Fmi3SetTime,
    Fmi3SetContinuousStates,
    Fmi3GetContinuousStateDerivatives,
    Fmi3GetEventIndicators,
    Fmi3GetContinuousStates,
    Fmi3GetNominalsOfContinuousStates,
    Fmi3GetNumberOfEventIndicators,
    Fmi3GetNumberOfContinuousStates,
    Fmi3EnterStepMode,
    Fmi3GetOutputDerivatives,
    Fmi3DoStep,
    Fmi3ActivateModelPartition,
}

const Y: bool = true;
const N: bool = false;
const CS: Option<Interface> = Some(Interface::CoSimulation);
const ME: Option<Interface> = Some(Interface::ModelExchange);
const BOTH: Option<Interface> = None;

/// A row of [`STATE_TABLE`]: may `function` be called in each state, and from the logger.
pub struct Rule {
    pub function: Function,
    pub name: &'static str,
    /// Instantiated, InitializationMode, StepComplete, StepFailed, Terminated, Fatal, EventMode,
    /// ContinuousTimeMode: indexed by `state as usize` (the order of [`MachineState::ALL`]).
    pub states: [bool; 8],
    /// The interface the function belongs to (`None`: both).
    pub only: Option<Interface>,
    pub from_logger: bool,
}

const fn rule(
    function: Function,
    name: &'static str,
    states: [bool; 8],
    only: Option<Interface>,
    from_logger: bool,
) -> Rule {
    Rule { function, name, states, only, from_logger }
}

use Function as F;

/// The state rules of every function, in the order of [`Function`].
#[rustfmt::skip]
pub const STATE_TABLE: [Rule; 41 + 71] = [
    //                                                                       co-simulation          |  model exchange
    //                                                                  Inst Init Step Fail Term Fatal Event Cont  only  logger
    rule(F::SetDebugLogging,               "fmi2SetDebugLogging",               [Y,   Y,   Y,   Y,   Y,   N,   Y,   Y], BOTH, N),
    rule(F::FreeInstance,                  "fmi2FreeInstance",                  [Y,   Y,   Y,   Y,   Y,   Y,   Y,   Y], BOTH, N),
    rule(F::SetupExperiment,               "fmi2SetupExperiment",               [Y,   N,   N,   N,   N,   N,   N,   N], BOTH, N),
    rule(F::EnterInitializationMode,       "fmi2EnterInitializationMode",       [Y,   N,   N,   N,   N,   N,   N,   N], BOTH, N),
    rule(F::ExitInitializationMode,        "fmi2ExitInitializationMode",        [N,   Y,   N,   N,   N,   N,   N,   N], BOTH, N),
    rule(F::Terminate,                     "fmi2Terminate",                     [N,   N,   Y,   Y,   N,   N,   Y,   Y], BOTH, N),
    rule(F::Reset,                         "fmi2Reset",                         [Y,   Y,   Y,   Y,   Y,   N,   Y,   Y], BOTH, N),
    rule(F::GetReal,                       "fmi2GetReal",                       [N,   Y,   Y,   Y,   Y,   N,   Y,   Y], BOTH, Y),
    rule(F::GetInteger,                    "fmi2GetInteger",                    [N,   Y,   Y,   Y,   Y,   N,   Y,   Y], BOTH, Y),
    rule(F::GetBoolean,                    "fmi2GetBoolean",                    [N,   Y,   Y,   Y,   Y,   N,   Y,   Y], BOTH, Y),
    rule(F::GetString,                     "fmi2GetString",                     [N,   Y,   Y,   Y,   Y,   N,   Y,   Y], BOTH, Y),
    rule(F::SetReal,                       "fmi2SetReal",                       [Y,   Y,   Y,   N,   N,   N,   Y,   Y], BOTH, N),
    rule(F::SetInteger,                    "fmi2SetInteger",                    [Y,   Y,   Y,   N,   N,   N,   Y,   N], BOTH, N),
    rule(F::SetBoolean,                    "fmi2SetBoolean",                    [Y,   Y,   Y,   N,   N,   N,   Y,   N], BOTH, N),
    rule(F::SetString,                     "fmi2SetString",                     [Y,   Y,   Y,   N,   N,   N,   Y,   N], BOTH, N),
    rule(F::GetFMUstate,                   "fmi2GetFMUstate",                   [Y,   Y,   Y,   Y,   Y,   N,   Y,   Y], BOTH, N),
    rule(F::SetFMUstate,                   "fmi2SetFMUstate",                   [Y,   Y,   Y,   Y,   Y,   N,   Y,   Y], BOTH, N),
    rule(F::FreeFMUstate,                  "fmi2FreeFMUstate",                  [Y,   Y,   Y,   Y,   Y,   N,   Y,   Y], BOTH, N),
    rule(F::SerializedFMUstateSize,        "fmi2SerializedFMUstateSize",        [Y,   Y,   Y,   Y,   Y,   N,   Y,   Y], BOTH, N),
    rule(F::SerializeFMUstate,             "fmi2SerializeFMUstate",             [Y,   Y,   Y,   Y,   Y,   N,   Y,   Y], BOTH, N),
    rule(F::DeSerializeFMUstate,           "fmi2DeSerializeFMUstate",           [Y,   Y,   Y,   Y,   Y,   N,   Y,   Y], BOTH, N),
    rule(F::GetDirectionalDerivative,      "fmi2GetDirectionalDerivative",      [N,   Y,   Y,   Y,   Y,   N,   Y,   Y], BOTH, N),
    rule(F::SetRealInputDerivatives,       "fmi2SetRealInputDerivatives",       [Y,   Y,   Y,   N,   N,   N,   N,   N], CS,   N),
    rule(F::GetRealOutputDerivatives,      "fmi2GetRealOutputDerivatives",      [N,   N,   Y,   Y,   Y,   N,   N,   N], CS,   N),
    rule(F::DoStep,                        "fmi2DoStep",                        [N,   N,   Y,   N,   N,   N,   N,   N], CS,   N),
    rule(F::CancelStep,                    "fmi2CancelStep",                    [N,   N,   N,   N,   N,   N,   N,   N], CS,   N),
    rule(F::GetStatus,                     "fmi2GetStatus",                     [N,   N,   Y,   Y,   Y,   N,   N,   N], CS,   Y),
    rule(F::GetRealStatus,                 "fmi2GetRealStatus",                 [N,   N,   Y,   Y,   Y,   N,   N,   N], CS,   Y),
    rule(F::GetIntegerStatus,              "fmi2GetIntegerStatus",              [N,   N,   Y,   Y,   Y,   N,   N,   N], CS,   Y),
    rule(F::GetBooleanStatus,              "fmi2GetBooleanStatus",              [N,   N,   Y,   Y,   Y,   N,   N,   N], CS,   Y),
    rule(F::GetStringStatus,               "fmi2GetStringStatus",               [N,   N,   Y,   Y,   Y,   N,   N,   N], CS,   Y),
    rule(F::EnterEventMode,                "fmi2EnterEventMode",                [N,   N,   N,   N,   N,   N,   Y,   Y], ME,   N),
    rule(F::NewDiscreteStates,             "fmi2NewDiscreteStates",             [N,   N,   N,   N,   N,   N,   Y,   N], ME,   N),
    rule(F::EnterContinuousTimeMode,       "fmi2EnterContinuousTimeMode",       [N,   N,   N,   N,   N,   N,   Y,   N], ME,   N),
    rule(F::CompletedIntegratorStep,       "fmi2CompletedIntegratorStep",       [N,   N,   N,   N,   N,   N,   N,   Y], ME,   N),
    rule(F::SetTime,                       "fmi2SetTime",                       [N,   N,   N,   N,   N,   N,   Y,   Y], ME,   N),
    rule(F::SetContinuousStates,           "fmi2SetContinuousStates",           [N,   N,   N,   N,   N,   N,   N,   Y], ME,   N),
    rule(F::GetEventIndicators,            "fmi2GetEventIndicators",            [N,   Y,   N,   N,   Y,   N,   Y,   Y], ME,   Y),
    rule(F::GetContinuousStates,           "fmi2GetContinuousStates",           [N,   Y,   N,   N,   Y,   N,   Y,   Y], ME,   Y),
    rule(F::GetDerivatives,                "fmi2GetDerivatives",                [N,   Y,   N,   N,   Y,   N,   Y,   Y], ME,   Y),
    rule(F::GetNominalsOfContinuousStates, "fmi2GetNominalsOfContinuousStates", [Y,   Y,   N,   N,   Y,   N,   Y,   Y], ME,   Y),
    // FMI 3.0 (§2.3, §3.2, §4.2): the same states (Step Mode is StepComplete, a discarded or
    // failed step StepFailed); gets also in Instantiated (they return the start values, §2.3.2);
    // no Configuration Mode (no structural parameters), no clocks, no event mode in
    // Co-Simulation (so fmi3EnterStepMode is allowed nowhere). Unlike FMI 2.0, the nominals are
    // not available in Instantiated (§2.3.3 lists them from Initialization Mode on). The functions
    // of features the FMU lacks (clocks, variable dependencies, fmi3EvaluateDiscreteStates) are
    // allowed in every live state, as in the Reference FMUs, so that the call answers why.
    rule(F::Fmi3SetDebugLogging,                    "fmi3SetDebugLogging",                     [Y,   Y,   Y,   Y,   Y,   N,   Y,   Y], BOTH, N),
    rule(F::Fmi3FreeInstance,                       "fmi3FreeInstance",                        [Y,   Y,   Y,   Y,   Y,   Y,   Y,   Y], BOTH, N),
    rule(F::Fmi3EnterInitializationMode,            "fmi3EnterInitializationMode",             [Y,   N,   N,   N,   N,   N,   N,   N], BOTH, N),
    rule(F::Fmi3ExitInitializationMode,             "fmi3ExitInitializationMode",              [N,   Y,   N,   N,   N,   N,   N,   N], BOTH, N),
    rule(F::Fmi3EnterEventMode,                     "fmi3EnterEventMode",                      [N,   N,   N,   N,   N,   N,   N,   Y], ME,   N),
    rule(F::Fmi3Terminate,                          "fmi3Terminate",                           [N,   N,   Y,   Y,   N,   N,   Y,   Y], BOTH, N),
    rule(F::Fmi3Reset,                              "fmi3Reset",                               [Y,   Y,   Y,   Y,   Y,   N,   Y,   Y], BOTH, N),
    rule(F::Fmi3GetFloat32,                         "fmi3GetFloat32",                          [Y,   Y,   Y,   Y,   Y,   N,   Y,   Y], BOTH, Y),
    rule(F::Fmi3GetFloat64,                         "fmi3GetFloat64",                          [Y,   Y,   Y,   Y,   Y,   N,   Y,   Y], BOTH, Y),
    rule(F::Fmi3GetInt8,                            "fmi3GetInt8",                             [Y,   Y,   Y,   Y,   Y,   N,   Y,   Y], BOTH, Y),
    rule(F::Fmi3GetUInt8,                           "fmi3GetUInt8",                            [Y,   Y,   Y,   Y,   Y,   N,   Y,   Y], BOTH, Y),
    rule(F::Fmi3GetInt16,                           "fmi3GetInt16",                            [Y,   Y,   Y,   Y,   Y,   N,   Y,   Y], BOTH, Y),
    rule(F::Fmi3GetUInt16,                          "fmi3GetUInt16",                           [Y,   Y,   Y,   Y,   Y,   N,   Y,   Y], BOTH, Y),
    rule(F::Fmi3GetInt32,                           "fmi3GetInt32",                            [Y,   Y,   Y,   Y,   Y,   N,   Y,   Y], BOTH, Y),
    rule(F::Fmi3GetUInt32,                          "fmi3GetUInt32",                           [Y,   Y,   Y,   Y,   Y,   N,   Y,   Y], BOTH, Y),
    rule(F::Fmi3GetInt64,                           "fmi3GetInt64",                            [Y,   Y,   Y,   Y,   Y,   N,   Y,   Y], BOTH, Y),
    rule(F::Fmi3GetUInt64,                          "fmi3GetUInt64",                           [Y,   Y,   Y,   Y,   Y,   N,   Y,   Y], BOTH, Y),
    rule(F::Fmi3GetBoolean,                         "fmi3GetBoolean",                          [Y,   Y,   Y,   Y,   Y,   N,   Y,   Y], BOTH, Y),
    rule(F::Fmi3GetString,                          "fmi3GetString",                           [Y,   Y,   Y,   Y,   Y,   N,   Y,   Y], BOTH, Y),
    rule(F::Fmi3GetBinary,                          "fmi3GetBinary",                           [Y,   Y,   Y,   Y,   Y,   N,   Y,   Y], BOTH, Y),
    rule(F::Fmi3GetClock,                           "fmi3GetClock",                            [Y,   Y,   Y,   Y,   Y,   N,   Y,   Y], BOTH, Y),
    rule(F::Fmi3SetFloat32,                         "fmi3SetFloat32",                          [Y,   Y,   Y,   N,   N,   N,   Y,   Y], BOTH, N),
    rule(F::Fmi3SetFloat64,                         "fmi3SetFloat64",                          [Y,   Y,   Y,   N,   N,   N,   Y,   Y], BOTH, N),
    rule(F::Fmi3SetInt8,                            "fmi3SetInt8",                             [Y,   Y,   Y,   N,   N,   N,   Y,   N], BOTH, N),
    rule(F::Fmi3SetUInt8,                           "fmi3SetUInt8",                            [Y,   Y,   Y,   N,   N,   N,   Y,   N], BOTH, N),
    rule(F::Fmi3SetInt16,                           "fmi3SetInt16",                            [Y,   Y,   Y,   N,   N,   N,   Y,   N], BOTH, N),
    rule(F::Fmi3SetUInt16,                          "fmi3SetUInt16",                           [Y,   Y,   Y,   N,   N,   N,   Y,   N], BOTH, N),
    rule(F::Fmi3SetInt32,                           "fmi3SetInt32",                            [Y,   Y,   Y,   N,   N,   N,   Y,   N], BOTH, N),
    rule(F::Fmi3SetUInt32,                          "fmi3SetUInt32",                           [Y,   Y,   Y,   N,   N,   N,   Y,   N], BOTH, N),
    rule(F::Fmi3SetInt64,                           "fmi3SetInt64",                            [Y,   Y,   Y,   N,   N,   N,   Y,   N], BOTH, N),
    rule(F::Fmi3SetUInt64,                          "fmi3SetUInt64",                           [Y,   Y,   Y,   N,   N,   N,   Y,   N], BOTH, N),
    rule(F::Fmi3SetBoolean,                         "fmi3SetBoolean",                          [Y,   Y,   Y,   N,   N,   N,   Y,   N], BOTH, N),
    rule(F::Fmi3SetString,                          "fmi3SetString",                           [Y,   Y,   Y,   N,   N,   N,   Y,   N], BOTH, N),
    rule(F::Fmi3SetBinary,                          "fmi3SetBinary",                           [Y,   Y,   Y,   N,   N,   N,   Y,   N], BOTH, N),
    rule(F::Fmi3SetClock,                           "fmi3SetClock",                            [Y,   Y,   Y,   Y,   Y,   N,   Y,   Y], BOTH, N),
    rule(F::Fmi3GetNumberOfVariableDependencies,    "fmi3GetNumberOfVariableDependencies",     [Y,   Y,   Y,   Y,   Y,   N,   Y,   Y], BOTH, Y),
    rule(F::Fmi3GetVariableDependencies,            "fmi3GetVariableDependencies",             [Y,   Y,   Y,   Y,   Y,   N,   Y,   Y], BOTH, Y),
    rule(F::Fmi3GetFMUState,                        "fmi3GetFMUState",                         [Y,   Y,   Y,   Y,   Y,   N,   Y,   Y], BOTH, N),
    rule(F::Fmi3SetFMUState,                        "fmi3SetFMUState",                         [Y,   Y,   Y,   Y,   Y,   N,   Y,   Y], BOTH, N),
    rule(F::Fmi3FreeFMUState,                       "fmi3FreeFMUState",                        [Y,   Y,   Y,   Y,   Y,   N,   Y,   Y], BOTH, N),
    rule(F::Fmi3SerializedFMUStateSize,             "fmi3SerializedFMUStateSize",              [Y,   Y,   Y,   Y,   Y,   N,   Y,   Y], BOTH, N),
    rule(F::Fmi3SerializeFMUState,                  "fmi3SerializeFMUState",                   [Y,   Y,   Y,   Y,   Y,   N,   Y,   Y], BOTH, N),
    rule(F::Fmi3DeserializeFMUState,                "fmi3DeserializeFMUState",                 [Y,   Y,   Y,   Y,   Y,   N,   Y,   Y], BOTH, N),
    rule(F::Fmi3GetDirectionalDerivative,           "fmi3GetDirectionalDerivative",            [N,   Y,   Y,   Y,   Y,   N,   Y,   Y], BOTH, N),
    rule(F::Fmi3GetAdjointDerivative,               "fmi3GetAdjointDerivative",                [N,   Y,   Y,   Y,   Y,   N,   Y,   Y], BOTH, N),
    rule(F::Fmi3EnterConfigurationMode,             "fmi3EnterConfigurationMode",              [Y,   N,   Y,   N,   N,   N,   Y,   N], BOTH, N),
    rule(F::Fmi3ExitConfigurationMode,              "fmi3ExitConfigurationMode",               [N,   N,   N,   N,   N,   N,   N,   N], BOTH, N),
    rule(F::Fmi3GetIntervalDecimal,                 "fmi3GetIntervalDecimal",                  [Y,   Y,   Y,   Y,   Y,   N,   Y,   Y], BOTH, N),
    rule(F::Fmi3GetIntervalFraction,                "fmi3GetIntervalFraction",                 [Y,   Y,   Y,   Y,   Y,   N,   Y,   Y], BOTH, N),
    rule(F::Fmi3GetShiftDecimal,                    "fmi3GetShiftDecimal",                     [Y,   Y,   Y,   Y,   Y,   N,   Y,   Y], BOTH, N),
    rule(F::Fmi3GetShiftFraction,                   "fmi3GetShiftFraction",                    [Y,   Y,   Y,   Y,   Y,   N,   Y,   Y], BOTH, N),
    rule(F::Fmi3SetIntervalDecimal,                 "fmi3SetIntervalDecimal",                  [Y,   Y,   Y,   Y,   Y,   N,   Y,   Y], BOTH, N),
    rule(F::Fmi3SetIntervalFraction,                "fmi3SetIntervalFraction",                 [Y,   Y,   Y,   Y,   Y,   N,   Y,   Y], BOTH, N),
    rule(F::Fmi3SetShiftDecimal,                    "fmi3SetShiftDecimal",                     [Y,   Y,   Y,   Y,   Y,   N,   Y,   Y], BOTH, N),
    rule(F::Fmi3SetShiftFraction,                   "fmi3SetShiftFraction",                    [Y,   Y,   Y,   Y,   Y,   N,   Y,   Y], BOTH, N),
    rule(F::Fmi3EvaluateDiscreteStates,             "fmi3EvaluateDiscreteStates",              [Y,   Y,   Y,   Y,   Y,   N,   Y,   Y], BOTH, N),
    rule(F::Fmi3UpdateDiscreteStates,               "fmi3UpdateDiscreteStates",                [N,   N,   N,   N,   N,   N,   Y,   N], ME,   N),
    rule(F::Fmi3EnterContinuousTimeMode,            "fmi3EnterContinuousTimeMode",             [N,   N,   N,   N,   N,   N,   Y,   N], ME,   N),
    rule(F::Fmi3CompletedIntegratorStep,            "fmi3CompletedIntegratorStep",             [N,   N,   N,   N,   N,   N,   N,   Y], ME,   N),
    rule(F::Fmi3SetTime,                            "fmi3SetTime",                             [N,   N,   N,   N,   N,   N,   Y,   Y], ME,   N),
    rule(F::Fmi3SetContinuousStates,                "fmi3SetContinuousStates",                 [N,   N,   N,   N,   N,   N,   N,   Y], ME,   N),
    rule(F::Fmi3GetContinuousStateDerivatives,      "fmi3GetContinuousStateDerivatives",       [N,   Y,   N,   N,   Y,   N,   Y,   Y], ME,   Y),
    rule(F::Fmi3GetEventIndicators,                 "fmi3GetEventIndicators",                  [N,   Y,   N,   N,   Y,   N,   Y,   Y], ME,   Y),
    rule(F::Fmi3GetContinuousStates,                "fmi3GetContinuousStates",                 [N,   Y,   N,   N,   Y,   N,   Y,   Y], ME,   Y),
    rule(F::Fmi3GetNominalsOfContinuousStates,      "fmi3GetNominalsOfContinuousStates",       [N,   Y,   N,   N,   Y,   N,   Y,   Y], ME,   Y),
    rule(F::Fmi3GetNumberOfEventIndicators,         "fmi3GetNumberOfEventIndicators",          [Y,   Y,   N,   N,   Y,   N,   Y,   Y], ME,   Y),
    rule(F::Fmi3GetNumberOfContinuousStates,        "fmi3GetNumberOfContinuousStates",         [Y,   Y,   N,   N,   Y,   N,   Y,   Y], ME,   Y),
    rule(F::Fmi3EnterStepMode,                      "fmi3EnterStepMode",                       [N,   N,   N,   N,   N,   N,   N,   N], CS,   N),
    rule(F::Fmi3GetOutputDerivatives,               "fmi3GetOutputDerivatives",                [N,   N,   Y,   Y,   Y,   N,   N,   N], CS,   N),
    rule(F::Fmi3DoStep,                             "fmi3DoStep",                              [N,   N,   Y,   N,   N,   N,   N,   N], CS,   N),
    rule(F::Fmi3ActivateModelPartition,             "fmi3ActivateModelPartition",              [N,   N,   N,   N,   N,   N,   N,   N], BOTH, N),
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
        self.rule().states[state as usize]
    }

    /// May this function be called on an instance of `interface`?
    pub const fn available_in(self, interface: Interface) -> bool {
        match self.rule().only {
            None => true,
            Some(Interface::ModelExchange) => matches!(interface, Interface::ModelExchange),
            Some(Interface::CoSimulation) => matches!(interface, Interface::CoSimulation),
        }
    }

    /// The FMI version the function belongs to (its name's prefix).
    pub const fn api(self) -> Api {
        if self.name().as_bytes()[3] == b'3' {
            Api::Fmi3
        } else {
            Api::Fmi2
        }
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
            let variant = format!("{:?}", r.function);
            match variant.strip_prefix("Fmi3") {
                Some(name) => assert_eq!(format!("fmi3{name}"), r.name),
                None => assert_eq!(format!("fmi2{variant}"), r.name),
            }
        }
    }

    #[test]
    fn functions_of_one_interface_are_refused_in_the_states_of_the_other() {
        use MachineState as S;
        for r in &STATE_TABLE {
            let cs_states = [S::StepComplete, S::StepFailed];
            let me_states = [S::EventMode, S::ContinuousTimeMode];
            match r.only {
                Some(Interface::CoSimulation) => {
                    assert!(me_states.iter().all(|s| !r.function.allowed_in(*s)), "{}", r.name)
                }
                Some(Interface::ModelExchange) => {
                    assert!(cs_states.iter().all(|s| !r.function.allowed_in(*s)), "{}", r.name)
                }
                None => {}
            }
        }
    }
}
