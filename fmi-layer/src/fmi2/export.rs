//! The `export_fmi2!` macro emitting the C entry points of a cdylib.

/// Emit `#[no_mangle] extern "C"` definitions of all 44 FMI 2.0 functions (common, co-simulation
/// and Model Exchange) for the model type, each delegating to [`crate::abi`]. Invoke once per cdylib:
/// `fmi_layer::export_fmi2!(MyModel);`. `export_fmi2!(MyModel, check_signatures: fmi_sys::fmi2)`
/// also checks each signature at compile time against the `fmi2*TYPE` definitions of a bindgen
/// crate made from the official headers (the tests do; the cdylibs do not link `fmi-sys`).
#[macro_export]
macro_rules! export_fmi2 {
    (@emit $model:ty; $($sys:ident)::*) => {
        const _: () = {
            use $crate::abi;
            use $crate::ffi::*;
            type M = $model;

            #[unsafe(no_mangle)]
            #[allow(non_snake_case)]
            pub extern "C" fn fmi2GetTypesPlatform() -> *const ::std::ffi::c_char {
                abi::get_types_platform()
            }
            #[unsafe(no_mangle)]
            #[allow(non_snake_case)]
            pub extern "C" fn fmi2GetVersion() -> *const ::std::ffi::c_char {
                abi::get_version()
            }
            #[unsafe(no_mangle)]
            #[allow(non_snake_case)]
            pub unsafe extern "C" fn fmi2SetDebugLogging(
                c: fmi2Component,
                loggingOn: fmi2Boolean,
                nCategories: usize,
                categories: *const fmi2String,
            ) -> fmi2Status {
                // SAFETY: the master keeps FMI 2.0's rules for these arguments (§2.1); abi checks what it can.
                unsafe { abi::set_debug_logging::<M>(c, loggingOn, nCategories, categories) }
            }
            #[unsafe(no_mangle)]
            #[allow(non_snake_case)]
            pub unsafe extern "C" fn fmi2Instantiate(
                instanceName: fmi2String,
                fmuType: fmi2Type,
                fmuGUID: fmi2String,
                fmuResourceLocation: fmi2String,
                functions: *const fmi2CallbackFunctions,
                visible: fmi2Boolean,
                loggingOn: fmi2Boolean,
            ) -> fmi2Component {
                // SAFETY: the master keeps FMI 2.0's rules for these arguments (§2.1); abi checks what it can.
                unsafe {
                    abi::instantiate::<M>(
                        instanceName,
                        fmuType,
                        fmuGUID,
                        fmuResourceLocation,
                        functions,
                        visible,
                        loggingOn,
                    )
                }
            }
            #[unsafe(no_mangle)]
            #[allow(non_snake_case)]
            pub unsafe extern "C" fn fmi2FreeInstance(c: fmi2Component) {
                // SAFETY: the master keeps FMI 2.0's rules for these arguments (§2.1); abi checks what it can.
                unsafe { abi::free_instance::<M>(c) }
            }
            #[unsafe(no_mangle)]
            #[allow(non_snake_case)]
            pub unsafe extern "C" fn fmi2SetupExperiment(
                c: fmi2Component,
                toleranceDefined: fmi2Boolean,
                tolerance: fmi2Real,
                startTime: fmi2Real,
                stopTimeDefined: fmi2Boolean,
                stopTime: fmi2Real,
            ) -> fmi2Status {
                // SAFETY: the master keeps FMI 2.0's rules for these arguments (§2.1); abi checks what it can.
                unsafe {
                    abi::setup_experiment::<M>(
                        c,
                        toleranceDefined,
                        tolerance,
                        startTime,
                        stopTimeDefined,
                        stopTime,
                    )
                }
            }
            #[unsafe(no_mangle)]
            #[allow(non_snake_case)]
            pub unsafe extern "C" fn fmi2EnterInitializationMode(c: fmi2Component) -> fmi2Status {
                // SAFETY: the master keeps FMI 2.0's rules for these arguments (§2.1); abi checks what it can.
                unsafe { abi::enter_initialization_mode::<M>(c) }
            }
            #[unsafe(no_mangle)]
            #[allow(non_snake_case)]
            pub unsafe extern "C" fn fmi2ExitInitializationMode(c: fmi2Component) -> fmi2Status {
                // SAFETY: the master keeps FMI 2.0's rules for these arguments (§2.1); abi checks what it can.
                unsafe { abi::exit_initialization_mode::<M>(c) }
            }
            #[unsafe(no_mangle)]
            #[allow(non_snake_case)]
            pub unsafe extern "C" fn fmi2Terminate(c: fmi2Component) -> fmi2Status {
                // SAFETY: the master keeps FMI 2.0's rules for these arguments (§2.1); abi checks what it can.
                unsafe { abi::terminate::<M>(c) }
            }
            #[unsafe(no_mangle)]
            #[allow(non_snake_case)]
            pub unsafe extern "C" fn fmi2Reset(c: fmi2Component) -> fmi2Status {
                // SAFETY: the master keeps FMI 2.0's rules for these arguments (§2.1); abi checks what it can.
                unsafe { abi::reset::<M>(c) }
            }
            #[unsafe(no_mangle)]
            #[allow(non_snake_case)]
            pub unsafe extern "C" fn fmi2GetReal(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                nvr: usize,
                value: *mut fmi2Real,
            ) -> fmi2Status {
                // SAFETY: the master keeps FMI 2.0's rules for these arguments (§2.1); abi checks what it can.
                unsafe { abi::get_real::<M>(c, vr, nvr, value) }
            }
            #[unsafe(no_mangle)]
            #[allow(non_snake_case)]
            pub unsafe extern "C" fn fmi2GetInteger(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                nvr: usize,
                value: *mut fmi2Integer,
            ) -> fmi2Status {
                // SAFETY: the master keeps FMI 2.0's rules for these arguments (§2.1); abi checks what it can.
                unsafe { abi::get_integer::<M>(c, vr, nvr, value) }
            }
            #[unsafe(no_mangle)]
            #[allow(non_snake_case)]
            pub unsafe extern "C" fn fmi2GetBoolean(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                nvr: usize,
                value: *mut fmi2Boolean,
            ) -> fmi2Status {
                // SAFETY: the master keeps FMI 2.0's rules for these arguments (§2.1); abi checks what it can.
                unsafe { abi::get_boolean::<M>(c, vr, nvr, value) }
            }
            #[unsafe(no_mangle)]
            #[allow(non_snake_case)]
            pub unsafe extern "C" fn fmi2GetString(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                nvr: usize,
                value: *mut fmi2String,
            ) -> fmi2Status {
                // SAFETY: the master keeps FMI 2.0's rules for these arguments (§2.1); abi checks what it can.
                unsafe { abi::get_string::<M>(c, vr, nvr, value) }
            }
            #[unsafe(no_mangle)]
            #[allow(non_snake_case)]
            pub unsafe extern "C" fn fmi2SetReal(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                nvr: usize,
                value: *const fmi2Real,
            ) -> fmi2Status {
                // SAFETY: the master keeps FMI 2.0's rules for these arguments (§2.1); abi checks what it can.
                unsafe { abi::set_real::<M>(c, vr, nvr, value) }
            }
            #[unsafe(no_mangle)]
            #[allow(non_snake_case)]
            pub unsafe extern "C" fn fmi2SetInteger(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                nvr: usize,
                value: *const fmi2Integer,
            ) -> fmi2Status {
                // SAFETY: the master keeps FMI 2.0's rules for these arguments (§2.1); abi checks what it can.
                unsafe { abi::set_integer::<M>(c, vr, nvr, value) }
            }
            #[unsafe(no_mangle)]
            #[allow(non_snake_case)]
            pub unsafe extern "C" fn fmi2SetBoolean(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                nvr: usize,
                value: *const fmi2Boolean,
            ) -> fmi2Status {
                // SAFETY: the master keeps FMI 2.0's rules for these arguments (§2.1); abi checks what it can.
                unsafe { abi::set_boolean::<M>(c, vr, nvr, value) }
            }
            #[unsafe(no_mangle)]
            #[allow(non_snake_case)]
            pub unsafe extern "C" fn fmi2SetString(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                nvr: usize,
                value: *const fmi2String,
            ) -> fmi2Status {
                // SAFETY: the master keeps FMI 2.0's rules for these arguments (§2.1); abi checks what it can.
                unsafe { abi::set_string::<M>(c, vr, nvr, value) }
            }
            #[unsafe(no_mangle)]
            #[allow(non_snake_case)]
            pub unsafe extern "C" fn fmi2GetFMUstate(
                c: fmi2Component,
                FMUstate: *mut fmi2FMUstate,
            ) -> fmi2Status {
                // SAFETY: the master keeps FMI 2.0's rules for these arguments (§2.1); abi checks what it can.
                unsafe { abi::get_fmu_state::<M>(c, FMUstate) }
            }
            #[unsafe(no_mangle)]
            #[allow(non_snake_case)]
            pub unsafe extern "C" fn fmi2SetFMUstate(c: fmi2Component, FMUstate: fmi2FMUstate) -> fmi2Status {
                // SAFETY: the master keeps FMI 2.0's rules for these arguments (§2.1); abi checks what it can.
                unsafe { abi::set_fmu_state::<M>(c, FMUstate) }
            }
            #[unsafe(no_mangle)]
            #[allow(non_snake_case)]
            pub unsafe extern "C" fn fmi2FreeFMUstate(
                c: fmi2Component,
                FMUstate: *mut fmi2FMUstate,
            ) -> fmi2Status {
                // SAFETY: the master keeps FMI 2.0's rules for these arguments (§2.1); abi checks what it can.
                unsafe { abi::free_fmu_state::<M>(c, FMUstate) }
            }
            #[unsafe(no_mangle)]
            #[allow(non_snake_case)]
            pub unsafe extern "C" fn fmi2SerializedFMUstateSize(
                c: fmi2Component,
                FMUstate: fmi2FMUstate,
                size: *mut usize,
            ) -> fmi2Status {
                // SAFETY: the master keeps FMI 2.0's rules for these arguments (§2.1); abi checks what it can.
                unsafe { abi::serialized_fmu_state_size::<M>(c, FMUstate, size) }
            }
            #[unsafe(no_mangle)]
            #[allow(non_snake_case)]
            pub unsafe extern "C" fn fmi2SerializeFMUstate(
                c: fmi2Component,
                FMUstate: fmi2FMUstate,
                serializedState: *mut fmi2Byte,
                size: usize,
            ) -> fmi2Status {
                // SAFETY: the master keeps FMI 2.0's rules for these arguments (§2.1); abi checks what it can.
                unsafe { abi::serialize_fmu_state::<M>(c, FMUstate, serializedState, size) }
            }
            #[unsafe(no_mangle)]
            #[allow(non_snake_case)]
            pub unsafe extern "C" fn fmi2DeSerializeFMUstate(
                c: fmi2Component,
                serializedState: *const fmi2Byte,
                size: usize,
                FMUstate: *mut fmi2FMUstate,
            ) -> fmi2Status {
                // SAFETY: the master keeps FMI 2.0's rules for these arguments (§2.1); abi checks what it can.
                unsafe { abi::de_serialize_fmu_state::<M>(c, serializedState, size, FMUstate) }
            }
            #[unsafe(no_mangle)]
            #[allow(non_snake_case)]
            pub unsafe extern "C" fn fmi2GetDirectionalDerivative(
                c: fmi2Component,
                vUnknown_ref: *const fmi2ValueReference,
                nUnknown: usize,
                vKnown_ref: *const fmi2ValueReference,
                nKnown: usize,
                dvKnown: *const fmi2Real,
                dvUnknown: *mut fmi2Real,
            ) -> fmi2Status {
                // SAFETY: the master keeps FMI 2.0's rules for these arguments (§2.1); abi checks what it can.
                unsafe {
                    abi::get_directional_derivative::<M>(
                        c,
                        vUnknown_ref,
                        nUnknown,
                        vKnown_ref,
                        nKnown,
                        dvKnown,
                        dvUnknown,
                    )
                }
            }
            #[unsafe(no_mangle)]
            #[allow(non_snake_case)]
            pub unsafe extern "C" fn fmi2SetRealInputDerivatives(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                nvr: usize,
                order: *const fmi2Integer,
                value: *const fmi2Real,
            ) -> fmi2Status {
                // SAFETY: the master keeps FMI 2.0's rules for these arguments (§2.1); abi checks what it can.
                unsafe { abi::set_real_input_derivatives::<M>(c, vr, nvr, order, value) }
            }
            #[unsafe(no_mangle)]
            #[allow(non_snake_case)]
            pub unsafe extern "C" fn fmi2GetRealOutputDerivatives(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                nvr: usize,
                order: *const fmi2Integer,
                value: *mut fmi2Real,
            ) -> fmi2Status {
                // SAFETY: the master keeps FMI 2.0's rules for these arguments (§2.1); abi checks what it can.
                unsafe { abi::get_real_output_derivatives::<M>(c, vr, nvr, order, value) }
            }
            #[unsafe(no_mangle)]
            #[allow(non_snake_case)]
            pub unsafe extern "C" fn fmi2DoStep(
                c: fmi2Component,
                currentCommunicationPoint: fmi2Real,
                communicationStepSize: fmi2Real,
                noSetFMUStatePriorToCurrentPoint: fmi2Boolean,
            ) -> fmi2Status {
                // SAFETY: the master keeps FMI 2.0's rules for these arguments (§2.1); abi checks what it can.
                unsafe {
                    abi::do_step::<M>(
                        c,
                        currentCommunicationPoint,
                        communicationStepSize,
                        noSetFMUStatePriorToCurrentPoint,
                    )
                }
            }
            #[unsafe(no_mangle)]
            #[allow(non_snake_case)]
            pub unsafe extern "C" fn fmi2CancelStep(c: fmi2Component) -> fmi2Status {
                // SAFETY: the master keeps FMI 2.0's rules for these arguments (§2.1); abi checks what it can.
                unsafe { abi::cancel_step::<M>(c) }
            }
            #[unsafe(no_mangle)]
            #[allow(non_snake_case)]
            pub unsafe extern "C" fn fmi2GetStatus(
                c: fmi2Component,
                s: fmi2StatusKind,
                value: *mut fmi2Status,
            ) -> fmi2Status {
                // SAFETY: the master keeps FMI 2.0's rules for these arguments (§2.1); abi checks what it can.
                unsafe { abi::get_status::<M>(c, s, value) }
            }
            #[unsafe(no_mangle)]
            #[allow(non_snake_case)]
            pub unsafe extern "C" fn fmi2GetRealStatus(
                c: fmi2Component,
                s: fmi2StatusKind,
                value: *mut fmi2Real,
            ) -> fmi2Status {
                // SAFETY: the master keeps FMI 2.0's rules for these arguments (§2.1); abi checks what it can.
                unsafe { abi::get_real_status::<M>(c, s, value) }
            }
            #[unsafe(no_mangle)]
            #[allow(non_snake_case)]
            pub unsafe extern "C" fn fmi2GetIntegerStatus(
                c: fmi2Component,
                s: fmi2StatusKind,
                value: *mut fmi2Integer,
            ) -> fmi2Status {
                // SAFETY: the master keeps FMI 2.0's rules for these arguments (§2.1); abi checks what it can.
                unsafe { abi::get_integer_status::<M>(c, s, value) }
            }
            #[unsafe(no_mangle)]
            #[allow(non_snake_case)]
            pub unsafe extern "C" fn fmi2GetBooleanStatus(
                c: fmi2Component,
                s: fmi2StatusKind,
                value: *mut fmi2Boolean,
            ) -> fmi2Status {
                // SAFETY: the master keeps FMI 2.0's rules for these arguments (§2.1); abi checks what it can.
                unsafe { abi::get_boolean_status::<M>(c, s, value) }
            }
            #[unsafe(no_mangle)]
            #[allow(non_snake_case)]
            pub unsafe extern "C" fn fmi2GetStringStatus(
                c: fmi2Component,
                s: fmi2StatusKind,
                value: *mut fmi2String,
            ) -> fmi2Status {
                // SAFETY: the master keeps FMI 2.0's rules for these arguments (§2.1); abi checks what it can.
                unsafe { abi::get_string_status::<M>(c, s, value) }
            }

            #[unsafe(no_mangle)]
            #[allow(non_snake_case)]
            pub unsafe extern "C" fn fmi2EnterEventMode(c: fmi2Component) -> fmi2Status {
                // SAFETY: the master keeps FMI 2.0's rules for these arguments (§2.1); abi checks what it can.
                unsafe { abi::enter_event_mode::<M>(c) }
            }
            #[unsafe(no_mangle)]
            #[allow(non_snake_case)]
            pub unsafe extern "C" fn fmi2NewDiscreteStates(
                c: fmi2Component,
                fmi2eventInfo: *mut fmi2EventInfo,
            ) -> fmi2Status {
                // SAFETY: the master keeps FMI 2.0's rules for these arguments (§2.1); abi checks what it can.
                unsafe { abi::new_discrete_states::<M>(c, fmi2eventInfo) }
            }
            #[unsafe(no_mangle)]
            #[allow(non_snake_case)]
            pub unsafe extern "C" fn fmi2EnterContinuousTimeMode(c: fmi2Component) -> fmi2Status {
                // SAFETY: the master keeps FMI 2.0's rules for these arguments (§2.1); abi checks what it can.
                unsafe { abi::enter_continuous_time_mode::<M>(c) }
            }
            #[unsafe(no_mangle)]
            #[allow(non_snake_case)]
            pub unsafe extern "C" fn fmi2CompletedIntegratorStep(
                c: fmi2Component,
                noSetFMUStatePriorToCurrentPoint: fmi2Boolean,
                enterEventMode: *mut fmi2Boolean,
                terminateSimulation: *mut fmi2Boolean,
            ) -> fmi2Status {
                // SAFETY: the master keeps FMI 2.0's rules for these arguments (§2.1); abi checks what it can.
                unsafe {
                    abi::completed_integrator_step::<M>(
                        c,
                        noSetFMUStatePriorToCurrentPoint,
                        enterEventMode,
                        terminateSimulation,
                    )
                }
            }
            #[unsafe(no_mangle)]
            #[allow(non_snake_case)]
            pub unsafe extern "C" fn fmi2SetTime(c: fmi2Component, time: fmi2Real) -> fmi2Status {
                // SAFETY: the master keeps FMI 2.0's rules for these arguments (§2.1); abi checks what it can.
                unsafe { abi::set_time::<M>(c, time) }
            }
            #[unsafe(no_mangle)]
            #[allow(non_snake_case)]
            pub unsafe extern "C" fn fmi2SetContinuousStates(
                c: fmi2Component,
                x: *const fmi2Real,
                nx: usize,
            ) -> fmi2Status {
                // SAFETY: the master keeps FMI 2.0's rules for these arguments (§2.1); abi checks what it can.
                unsafe { abi::set_continuous_states::<M>(c, x, nx) }
            }
            #[unsafe(no_mangle)]
            #[allow(non_snake_case)]
            pub unsafe extern "C" fn fmi2GetDerivatives(
                c: fmi2Component,
                derivatives: *mut fmi2Real,
                nx: usize,
            ) -> fmi2Status {
                // SAFETY: the master keeps FMI 2.0's rules for these arguments (§2.1); abi checks what it can.
                unsafe { abi::get_derivatives::<M>(c, derivatives, nx) }
            }
            #[unsafe(no_mangle)]
            #[allow(non_snake_case)]
            pub unsafe extern "C" fn fmi2GetEventIndicators(
                c: fmi2Component,
                eventIndicators: *mut fmi2Real,
                ni: usize,
            ) -> fmi2Status {
                // SAFETY: the master keeps FMI 2.0's rules for these arguments (§2.1); abi checks what it can.
                unsafe { abi::get_event_indicators::<M>(c, eventIndicators, ni) }
            }
            #[unsafe(no_mangle)]
            #[allow(non_snake_case)]
            pub unsafe extern "C" fn fmi2GetContinuousStates(
                c: fmi2Component,
                x: *mut fmi2Real,
                nx: usize,
            ) -> fmi2Status {
                // SAFETY: the master keeps FMI 2.0's rules for these arguments (§2.1); abi checks what it can.
                unsafe { abi::get_continuous_states::<M>(c, x, nx) }
            }
            #[unsafe(no_mangle)]
            #[allow(non_snake_case)]
            pub unsafe extern "C" fn fmi2GetNominalsOfContinuousStates(
                c: fmi2Component,
                x_nominal: *mut fmi2Real,
                nx: usize,
            ) -> fmi2Status {
                // SAFETY: the master keeps FMI 2.0's rules for these arguments (§2.1); abi checks what it can.
                unsafe { abi::get_nominals_of_continuous_states::<M>(c, x_nominal, nx) }
            }

            $crate::__fmi2_signature_checks!($($sys)::*);
        };
    };
    ($model:ty) => {
        $crate::export_fmi2!(@emit $model;);
    };
    ($model:ty, check_signatures: $($sys:ident)::+) => {
        $crate::export_fmi2!(@emit $model; $($sys)::+);
    };
}

/// The compile-time checks of [`export_fmi2!`]'s `check_signatures:` form: each exported function
/// coerces to the `fmi2*TYPE` of the given bindgen module. `fmi2Instantiate` and
/// `fmi2NewDiscreteStates` are left out: their `fmi2CallbackFunctions` and `fmi2EventInfo` are
/// structs of each crate's own; `tests/export.rs` compares the layouts.
#[doc(hidden)]
#[macro_export]
macro_rules! __fmi2_signature_checks {
    () => {};
    ($($sys:ident)::+) => {
        const _: $($sys)::+::fmi2GetTypesPlatformTYPE = Some(fmi2GetTypesPlatform);
        const _: $($sys)::+::fmi2GetVersionTYPE = Some(fmi2GetVersion);
        const _: $($sys)::+::fmi2SetDebugLoggingTYPE = Some(fmi2SetDebugLogging);
        const _: $($sys)::+::fmi2FreeInstanceTYPE = Some(fmi2FreeInstance);
        const _: $($sys)::+::fmi2SetupExperimentTYPE = Some(fmi2SetupExperiment);
        const _: $($sys)::+::fmi2EnterInitializationModeTYPE = Some(fmi2EnterInitializationMode);
        const _: $($sys)::+::fmi2ExitInitializationModeTYPE = Some(fmi2ExitInitializationMode);
        const _: $($sys)::+::fmi2TerminateTYPE = Some(fmi2Terminate);
        const _: $($sys)::+::fmi2ResetTYPE = Some(fmi2Reset);
        const _: $($sys)::+::fmi2GetRealTYPE = Some(fmi2GetReal);
        const _: $($sys)::+::fmi2GetIntegerTYPE = Some(fmi2GetInteger);
        const _: $($sys)::+::fmi2GetBooleanTYPE = Some(fmi2GetBoolean);
        const _: $($sys)::+::fmi2GetStringTYPE = Some(fmi2GetString);
        const _: $($sys)::+::fmi2SetRealTYPE = Some(fmi2SetReal);
        const _: $($sys)::+::fmi2SetIntegerTYPE = Some(fmi2SetInteger);
        const _: $($sys)::+::fmi2SetBooleanTYPE = Some(fmi2SetBoolean);
        const _: $($sys)::+::fmi2SetStringTYPE = Some(fmi2SetString);
        const _: $($sys)::+::fmi2GetFMUstateTYPE = Some(fmi2GetFMUstate);
        const _: $($sys)::+::fmi2SetFMUstateTYPE = Some(fmi2SetFMUstate);
        const _: $($sys)::+::fmi2FreeFMUstateTYPE = Some(fmi2FreeFMUstate);
        const _: $($sys)::+::fmi2SerializedFMUstateSizeTYPE = Some(fmi2SerializedFMUstateSize);
        const _: $($sys)::+::fmi2SerializeFMUstateTYPE = Some(fmi2SerializeFMUstate);
        const _: $($sys)::+::fmi2DeSerializeFMUstateTYPE = Some(fmi2DeSerializeFMUstate);
        const _: $($sys)::+::fmi2GetDirectionalDerivativeTYPE = Some(fmi2GetDirectionalDerivative);
        const _: $($sys)::+::fmi2SetRealInputDerivativesTYPE = Some(fmi2SetRealInputDerivatives);
        const _: $($sys)::+::fmi2GetRealOutputDerivativesTYPE = Some(fmi2GetRealOutputDerivatives);
        const _: $($sys)::+::fmi2DoStepTYPE = Some(fmi2DoStep);
        const _: $($sys)::+::fmi2CancelStepTYPE = Some(fmi2CancelStep);
        const _: $($sys)::+::fmi2GetStatusTYPE = Some(fmi2GetStatus);
        const _: $($sys)::+::fmi2GetRealStatusTYPE = Some(fmi2GetRealStatus);
        const _: $($sys)::+::fmi2GetIntegerStatusTYPE = Some(fmi2GetIntegerStatus);
        const _: $($sys)::+::fmi2GetBooleanStatusTYPE = Some(fmi2GetBooleanStatus);
        const _: $($sys)::+::fmi2GetStringStatusTYPE = Some(fmi2GetStringStatus);
        const _: $($sys)::+::fmi2EnterEventModeTYPE = Some(fmi2EnterEventMode);
        const _: $($sys)::+::fmi2EnterContinuousTimeModeTYPE = Some(fmi2EnterContinuousTimeMode);
        const _: $($sys)::+::fmi2CompletedIntegratorStepTYPE = Some(fmi2CompletedIntegratorStep);
        const _: $($sys)::+::fmi2SetTimeTYPE = Some(fmi2SetTime);
        const _: $($sys)::+::fmi2SetContinuousStatesTYPE = Some(fmi2SetContinuousStates);
        const _: $($sys)::+::fmi2GetDerivativesTYPE = Some(fmi2GetDerivatives);
        const _: $($sys)::+::fmi2GetEventIndicatorsTYPE = Some(fmi2GetEventIndicators);
        const _: $($sys)::+::fmi2GetContinuousStatesTYPE = Some(fmi2GetContinuousStates);
        const _: $($sys)::+::fmi2GetNominalsOfContinuousStatesTYPE = Some(fmi2GetNominalsOfContinuousStates);
    };
}
