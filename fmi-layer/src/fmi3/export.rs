//! The `export_fmi3!` macro emitting the FMI 3.0 C entry points of a cdylib.

/// Emit `#[no_mangle] extern "C"` definitions of all 75 FMI 3.0 functions (common,
/// Model Exchange, Co-Simulation, and the refusing Scheduled Execution ones) for the model type,
/// each delegating to [`crate::fmi3::abi`]. Invoke once per cdylib, beside
/// [`crate::export_fmi2!`]: `fmi_layer::export_fmi3!(MyModel);`. A Co-Simulation-only model
/// refuses fmi3InstantiateModelExchange. `export_fmi3!(MyModel, check_signatures: some::bindings)`
/// also checks each signature at compile time against the `fmi3*TYPE` definitions of a bindgen
/// crate made from the official headers.
#[macro_export]
macro_rules! export_fmi3 {
    (@emit $model:ty; $($sys:ident)::*) => {
        const _: () = {
            use $crate::fmi3::abi;
            use $crate::ffi::*;
            #[allow(unused_imports)]
            use $crate::{Function, Interface};
            type M = $model;

            #[unsafe(no_mangle)]
            #[allow(non_snake_case)]
            pub extern "C" fn fmi3GetVersion(

            ) -> *const ::std::ffi::c_char {
                abi::get_version()
            }
            #[unsafe(no_mangle)]
            #[allow(non_snake_case)]
            pub unsafe extern "C" fn fmi3SetDebugLogging(
                instance: fmi3Instance,
                loggingOn: fmi3Boolean,
                nCategories: usize,
                categories: *const fmi3String
            ) -> fmi3Status {
                // SAFETY: the importer keeps FMI 3.0's rules for these arguments; abi checks what it can.
                unsafe {
                    abi::set_debug_logging::<M>(instance, loggingOn, nCategories, categories)
                }
            }
            #[unsafe(no_mangle)]
            #[allow(non_snake_case)]
            pub unsafe extern "C" fn fmi3InstantiateModelExchange(
                instanceName: fmi3String,
                instantiationToken: fmi3String,
                resourcePath: fmi3String,
                visible: fmi3Boolean,
                loggingOn: fmi3Boolean,
                instanceEnvironment: fmi3InstanceEnvironment,
                logMessage: fmi3LogMessageCallback
            ) -> fmi3Instance {
                // SAFETY: the importer keeps FMI 3.0's rules for these arguments; abi checks what it can.
                unsafe {
                    let _ = visible;
                    abi::instantiate::<M>(Interface::ModelExchange, instanceName, instantiationToken, resourcePath, loggingOn, false, 0, instanceEnvironment, logMessage)
                }
            }
            #[unsafe(no_mangle)]
            #[allow(non_snake_case)]
            pub unsafe extern "C" fn fmi3InstantiateCoSimulation(
                instanceName: fmi3String,
                instantiationToken: fmi3String,
                resourcePath: fmi3String,
                visible: fmi3Boolean,
                loggingOn: fmi3Boolean,
                eventModeUsed: fmi3Boolean,
                earlyReturnAllowed: fmi3Boolean,
                requiredIntermediateVariables: *const fmi3ValueReference,
                nRequiredIntermediateVariables: usize,
                instanceEnvironment: fmi3InstanceEnvironment,
                logMessage: fmi3LogMessageCallback,
                intermediateUpdate: fmi3IntermediateUpdateCallback
            ) -> fmi3Instance {
                // SAFETY: the importer keeps FMI 3.0's rules for these arguments; abi checks what it can.
                unsafe {
                    let _ = (visible, earlyReturnAllowed, requiredIntermediateVariables, intermediateUpdate);
                    abi::instantiate::<M>(Interface::CoSimulation, instanceName, instantiationToken, resourcePath, loggingOn, eventModeUsed, nRequiredIntermediateVariables, instanceEnvironment, logMessage)
                }
            }
            #[unsafe(no_mangle)]
            #[allow(non_snake_case)]
            pub unsafe extern "C" fn fmi3InstantiateScheduledExecution(
                instanceName: fmi3String,
                instantiationToken: fmi3String,
                resourcePath: fmi3String,
                visible: fmi3Boolean,
                loggingOn: fmi3Boolean,
                instanceEnvironment: fmi3InstanceEnvironment,
                logMessage: fmi3LogMessageCallback,
                clockUpdate: fmi3ClockUpdateCallback,
                lockPreemption: fmi3LockPreemptionCallback,
                unlockPreemption: fmi3UnlockPreemptionCallback
            ) -> fmi3Instance {
                // SAFETY: the importer keeps FMI 3.0's rules for these arguments; abi checks what it can.
                unsafe {
                    let _ = (instantiationToken, resourcePath, visible, loggingOn, clockUpdate, lockPreemption, unlockPreemption);
                    abi::instantiate_scheduled_execution(instanceName, instanceEnvironment, logMessage)
                }
            }
            #[unsafe(no_mangle)]
            #[allow(non_snake_case)]
            pub unsafe extern "C" fn fmi3FreeInstance(
                instance: fmi3Instance
            ) {
                // SAFETY: the importer keeps FMI 3.0's rules for these arguments; abi checks what it can.
                unsafe {
                    abi::free_instance::<M>(instance)
                }
            }
            #[unsafe(no_mangle)]
            #[allow(non_snake_case)]
            pub unsafe extern "C" fn fmi3EnterInitializationMode(
                instance: fmi3Instance,
                toleranceDefined: fmi3Boolean,
                tolerance: fmi3Float64,
                startTime: fmi3Float64,
                stopTimeDefined: fmi3Boolean,
                stopTime: fmi3Float64
            ) -> fmi3Status {
                // SAFETY: the importer keeps FMI 3.0's rules for these arguments; abi checks what it can.
                unsafe {
                    abi::enter_initialization_mode::<M>(instance, toleranceDefined, tolerance, startTime, stopTimeDefined, stopTime)
                }
            }
            #[unsafe(no_mangle)]
            #[allow(non_snake_case)]
            pub unsafe extern "C" fn fmi3ExitInitializationMode(
                instance: fmi3Instance
            ) -> fmi3Status {
                // SAFETY: the importer keeps FMI 3.0's rules for these arguments; abi checks what it can.
                unsafe {
                    abi::exit_initialization_mode::<M>(instance)
                }
            }
            #[unsafe(no_mangle)]
            #[allow(non_snake_case)]
            pub unsafe extern "C" fn fmi3EnterEventMode(
                instance: fmi3Instance
            ) -> fmi3Status {
                // SAFETY: the importer keeps FMI 3.0's rules for these arguments; abi checks what it can.
                unsafe {
                    abi::enter_event_mode::<M>(instance)
                }
            }
            #[unsafe(no_mangle)]
            #[allow(non_snake_case)]
            pub unsafe extern "C" fn fmi3Terminate(
                instance: fmi3Instance
            ) -> fmi3Status {
                // SAFETY: the importer keeps FMI 3.0's rules for these arguments; abi checks what it can.
                unsafe {
                    abi::terminate::<M>(instance)
                }
            }
            #[unsafe(no_mangle)]
            #[allow(non_snake_case)]
            pub unsafe extern "C" fn fmi3Reset(
                instance: fmi3Instance
            ) -> fmi3Status {
                // SAFETY: the importer keeps FMI 3.0's rules for these arguments; abi checks what it can.
                unsafe {
                    abi::reset::<M>(instance)
                }
            }
            #[unsafe(no_mangle)]
            #[allow(non_snake_case)]
            pub unsafe extern "C" fn fmi3EnterContinuousTimeMode(
                instance: fmi3Instance
            ) -> fmi3Status {
                // SAFETY: the importer keeps FMI 3.0's rules for these arguments; abi checks what it can.
                unsafe {
                    abi::enter_continuous_time_mode::<M>(instance)
                }
            }
            #[unsafe(no_mangle)]
            #[allow(non_snake_case)]
            pub unsafe extern "C" fn fmi3GetFloat32(
                instance: fmi3Instance,
                valueReferences: *const fmi3ValueReference,
                nValueReferences: usize,
                values: *mut fmi3Float32,
                nValues: usize
            ) -> fmi3Status {
                // SAFETY: the importer keeps FMI 3.0's rules for these arguments; abi checks what it can.
                unsafe {
                    let _ = (values, nValues);
                    abi::no_variables_of::<M>(instance, Function::Fmi3GetFloat32, "Float32", valueReferences, nValueReferences)
                }
            }
            #[unsafe(no_mangle)]
            #[allow(non_snake_case)]
            pub unsafe extern "C" fn fmi3SetFloat32(
                instance: fmi3Instance,
                valueReferences: *const fmi3ValueReference,
                nValueReferences: usize,
                values: *const fmi3Float32,
                nValues: usize
            ) -> fmi3Status {
                // SAFETY: the importer keeps FMI 3.0's rules for these arguments; abi checks what it can.
                unsafe {
                    let _ = (values, nValues);
                    abi::no_variables_of::<M>(instance, Function::Fmi3SetFloat32, "Float32", valueReferences, nValueReferences)
                }
            }
            #[unsafe(no_mangle)]
            #[allow(non_snake_case)]
            pub unsafe extern "C" fn fmi3GetFloat64(
                instance: fmi3Instance,
                valueReferences: *const fmi3ValueReference,
                nValueReferences: usize,
                values: *mut fmi3Float64,
                nValues: usize
            ) -> fmi3Status {
                // SAFETY: the importer keeps FMI 3.0's rules for these arguments; abi checks what it can.
                unsafe {
                    abi::get_float64::<M>(instance, valueReferences, nValueReferences, values, nValues)
                }
            }
            #[unsafe(no_mangle)]
            #[allow(non_snake_case)]
            pub unsafe extern "C" fn fmi3SetFloat64(
                instance: fmi3Instance,
                valueReferences: *const fmi3ValueReference,
                nValueReferences: usize,
                values: *const fmi3Float64,
                nValues: usize
            ) -> fmi3Status {
                // SAFETY: the importer keeps FMI 3.0's rules for these arguments; abi checks what it can.
                unsafe {
                    abi::set_float64::<M>(instance, valueReferences, nValueReferences, values, nValues)
                }
            }
            #[unsafe(no_mangle)]
            #[allow(non_snake_case)]
            pub unsafe extern "C" fn fmi3GetInt8(
                instance: fmi3Instance,
                valueReferences: *const fmi3ValueReference,
                nValueReferences: usize,
                values: *mut fmi3Int8,
                nValues: usize
            ) -> fmi3Status {
                // SAFETY: the importer keeps FMI 3.0's rules for these arguments; abi checks what it can.
                unsafe {
                    let _ = (values, nValues);
                    abi::no_variables_of::<M>(instance, Function::Fmi3GetInt8, "Int8", valueReferences, nValueReferences)
                }
            }
            #[unsafe(no_mangle)]
            #[allow(non_snake_case)]
            pub unsafe extern "C" fn fmi3SetInt8(
                instance: fmi3Instance,
                valueReferences: *const fmi3ValueReference,
                nValueReferences: usize,
                values: *const fmi3Int8,
                nValues: usize
            ) -> fmi3Status {
                // SAFETY: the importer keeps FMI 3.0's rules for these arguments; abi checks what it can.
                unsafe {
                    let _ = (values, nValues);
                    abi::no_variables_of::<M>(instance, Function::Fmi3SetInt8, "Int8", valueReferences, nValueReferences)
                }
            }
            #[unsafe(no_mangle)]
            #[allow(non_snake_case)]
            pub unsafe extern "C" fn fmi3GetUInt8(
                instance: fmi3Instance,
                valueReferences: *const fmi3ValueReference,
                nValueReferences: usize,
                values: *mut fmi3UInt8,
                nValues: usize
            ) -> fmi3Status {
                // SAFETY: the importer keeps FMI 3.0's rules for these arguments; abi checks what it can.
                unsafe {
                    let _ = (values, nValues);
                    abi::no_variables_of::<M>(instance, Function::Fmi3GetUInt8, "UInt8", valueReferences, nValueReferences)
                }
            }
            #[unsafe(no_mangle)]
            #[allow(non_snake_case)]
            pub unsafe extern "C" fn fmi3SetUInt8(
                instance: fmi3Instance,
                valueReferences: *const fmi3ValueReference,
                nValueReferences: usize,
                values: *const fmi3UInt8,
                nValues: usize
            ) -> fmi3Status {
                // SAFETY: the importer keeps FMI 3.0's rules for these arguments; abi checks what it can.
                unsafe {
                    let _ = (values, nValues);
                    abi::no_variables_of::<M>(instance, Function::Fmi3SetUInt8, "UInt8", valueReferences, nValueReferences)
                }
            }
            #[unsafe(no_mangle)]
            #[allow(non_snake_case)]
            pub unsafe extern "C" fn fmi3GetInt16(
                instance: fmi3Instance,
                valueReferences: *const fmi3ValueReference,
                nValueReferences: usize,
                values: *mut fmi3Int16,
                nValues: usize
            ) -> fmi3Status {
                // SAFETY: the importer keeps FMI 3.0's rules for these arguments; abi checks what it can.
                unsafe {
                    let _ = (values, nValues);
                    abi::no_variables_of::<M>(instance, Function::Fmi3GetInt16, "Int16", valueReferences, nValueReferences)
                }
            }
            #[unsafe(no_mangle)]
            #[allow(non_snake_case)]
            pub unsafe extern "C" fn fmi3SetInt16(
                instance: fmi3Instance,
                valueReferences: *const fmi3ValueReference,
                nValueReferences: usize,
                values: *const fmi3Int16,
                nValues: usize
            ) -> fmi3Status {
                // SAFETY: the importer keeps FMI 3.0's rules for these arguments; abi checks what it can.
                unsafe {
                    let _ = (values, nValues);
                    abi::no_variables_of::<M>(instance, Function::Fmi3SetInt16, "Int16", valueReferences, nValueReferences)
                }
            }
            #[unsafe(no_mangle)]
            #[allow(non_snake_case)]
            pub unsafe extern "C" fn fmi3GetUInt16(
                instance: fmi3Instance,
                valueReferences: *const fmi3ValueReference,
                nValueReferences: usize,
                values: *mut fmi3UInt16,
                nValues: usize
            ) -> fmi3Status {
                // SAFETY: the importer keeps FMI 3.0's rules for these arguments; abi checks what it can.
                unsafe {
                    let _ = (values, nValues);
                    abi::no_variables_of::<M>(instance, Function::Fmi3GetUInt16, "UInt16", valueReferences, nValueReferences)
                }
            }
            #[unsafe(no_mangle)]
            #[allow(non_snake_case)]
            pub unsafe extern "C" fn fmi3SetUInt16(
                instance: fmi3Instance,
                valueReferences: *const fmi3ValueReference,
                nValueReferences: usize,
                values: *const fmi3UInt16,
                nValues: usize
            ) -> fmi3Status {
                // SAFETY: the importer keeps FMI 3.0's rules for these arguments; abi checks what it can.
                unsafe {
                    let _ = (values, nValues);
                    abi::no_variables_of::<M>(instance, Function::Fmi3SetUInt16, "UInt16", valueReferences, nValueReferences)
                }
            }
            #[unsafe(no_mangle)]
            #[allow(non_snake_case)]
            pub unsafe extern "C" fn fmi3GetInt32(
                instance: fmi3Instance,
                valueReferences: *const fmi3ValueReference,
                nValueReferences: usize,
                values: *mut fmi3Int32,
                nValues: usize
            ) -> fmi3Status {
                // SAFETY: the importer keeps FMI 3.0's rules for these arguments; abi checks what it can.
                unsafe {
                    abi::get_int32::<M>(instance, valueReferences, nValueReferences, values, nValues)
                }
            }
            #[unsafe(no_mangle)]
            #[allow(non_snake_case)]
            pub unsafe extern "C" fn fmi3SetInt32(
                instance: fmi3Instance,
                valueReferences: *const fmi3ValueReference,
                nValueReferences: usize,
                values: *const fmi3Int32,
                nValues: usize
            ) -> fmi3Status {
                // SAFETY: the importer keeps FMI 3.0's rules for these arguments; abi checks what it can.
                unsafe {
                    abi::set_int32::<M>(instance, valueReferences, nValueReferences, values, nValues)
                }
            }
            #[unsafe(no_mangle)]
            #[allow(non_snake_case)]
            pub unsafe extern "C" fn fmi3GetUInt32(
                instance: fmi3Instance,
                valueReferences: *const fmi3ValueReference,
                nValueReferences: usize,
                values: *mut fmi3UInt32,
                nValues: usize
            ) -> fmi3Status {
                // SAFETY: the importer keeps FMI 3.0's rules for these arguments; abi checks what it can.
                unsafe {
                    let _ = (values, nValues);
                    abi::no_variables_of::<M>(instance, Function::Fmi3GetUInt32, "UInt32", valueReferences, nValueReferences)
                }
            }
            #[unsafe(no_mangle)]
            #[allow(non_snake_case)]
            pub unsafe extern "C" fn fmi3SetUInt32(
                instance: fmi3Instance,
                valueReferences: *const fmi3ValueReference,
                nValueReferences: usize,
                values: *const fmi3UInt32,
                nValues: usize
            ) -> fmi3Status {
                // SAFETY: the importer keeps FMI 3.0's rules for these arguments; abi checks what it can.
                unsafe {
                    let _ = (values, nValues);
                    abi::no_variables_of::<M>(instance, Function::Fmi3SetUInt32, "UInt32", valueReferences, nValueReferences)
                }
            }
            #[unsafe(no_mangle)]
            #[allow(non_snake_case)]
            pub unsafe extern "C" fn fmi3GetInt64(
                instance: fmi3Instance,
                valueReferences: *const fmi3ValueReference,
                nValueReferences: usize,
                values: *mut fmi3Int64,
                nValues: usize
            ) -> fmi3Status {
                // SAFETY: the importer keeps FMI 3.0's rules for these arguments; abi checks what it can.
                unsafe {
                    abi::get_int64::<M>(instance, valueReferences, nValueReferences, values, nValues)
                }
            }
            #[unsafe(no_mangle)]
            #[allow(non_snake_case)]
            pub unsafe extern "C" fn fmi3SetInt64(
                instance: fmi3Instance,
                valueReferences: *const fmi3ValueReference,
                nValueReferences: usize,
                values: *const fmi3Int64,
                nValues: usize
            ) -> fmi3Status {
                // SAFETY: the importer keeps FMI 3.0's rules for these arguments; abi checks what it can.
                unsafe {
                    abi::set_int64::<M>(instance, valueReferences, nValueReferences, values, nValues)
                }
            }
            #[unsafe(no_mangle)]
            #[allow(non_snake_case)]
            pub unsafe extern "C" fn fmi3GetUInt64(
                instance: fmi3Instance,
                valueReferences: *const fmi3ValueReference,
                nValueReferences: usize,
                values: *mut fmi3UInt64,
                nValues: usize
            ) -> fmi3Status {
                // SAFETY: the importer keeps FMI 3.0's rules for these arguments; abi checks what it can.
                unsafe {
                    let _ = (values, nValues);
                    abi::no_variables_of::<M>(instance, Function::Fmi3GetUInt64, "UInt64", valueReferences, nValueReferences)
                }
            }
            #[unsafe(no_mangle)]
            #[allow(non_snake_case)]
            pub unsafe extern "C" fn fmi3SetUInt64(
                instance: fmi3Instance,
                valueReferences: *const fmi3ValueReference,
                nValueReferences: usize,
                values: *const fmi3UInt64,
                nValues: usize
            ) -> fmi3Status {
                // SAFETY: the importer keeps FMI 3.0's rules for these arguments; abi checks what it can.
                unsafe {
                    let _ = (values, nValues);
                    abi::no_variables_of::<M>(instance, Function::Fmi3SetUInt64, "UInt64", valueReferences, nValueReferences)
                }
            }
            #[unsafe(no_mangle)]
            #[allow(non_snake_case)]
            pub unsafe extern "C" fn fmi3GetBoolean(
                instance: fmi3Instance,
                valueReferences: *const fmi3ValueReference,
                nValueReferences: usize,
                values: *mut fmi3Boolean,
                nValues: usize
            ) -> fmi3Status {
                // SAFETY: the importer keeps FMI 3.0's rules for these arguments; abi checks what it can.
                unsafe {
                    abi::get_boolean::<M>(instance, valueReferences, nValueReferences, values, nValues)
                }
            }
            #[unsafe(no_mangle)]
            #[allow(non_snake_case)]
            pub unsafe extern "C" fn fmi3SetBoolean(
                instance: fmi3Instance,
                valueReferences: *const fmi3ValueReference,
                nValueReferences: usize,
                values: *const fmi3Boolean,
                nValues: usize
            ) -> fmi3Status {
                // SAFETY: the importer keeps FMI 3.0's rules for these arguments; abi checks what it can.
                unsafe {
                    abi::set_boolean::<M>(instance, valueReferences, nValueReferences, values, nValues)
                }
            }
            #[unsafe(no_mangle)]
            #[allow(non_snake_case)]
            pub unsafe extern "C" fn fmi3GetString(
                instance: fmi3Instance,
                valueReferences: *const fmi3ValueReference,
                nValueReferences: usize,
                values: *mut fmi3String,
                nValues: usize
            ) -> fmi3Status {
                // SAFETY: the importer keeps FMI 3.0's rules for these arguments; abi checks what it can.
                unsafe {
                    let _ = (values, nValues);
                    abi::no_variables_of::<M>(instance, Function::Fmi3GetString, "String", valueReferences, nValueReferences)
                }
            }
            #[unsafe(no_mangle)]
            #[allow(non_snake_case)]
            pub unsafe extern "C" fn fmi3SetString(
                instance: fmi3Instance,
                valueReferences: *const fmi3ValueReference,
                nValueReferences: usize,
                values: *const fmi3String,
                nValues: usize
            ) -> fmi3Status {
                // SAFETY: the importer keeps FMI 3.0's rules for these arguments; abi checks what it can.
                unsafe {
                    let _ = (values, nValues);
                    abi::no_variables_of::<M>(instance, Function::Fmi3SetString, "String", valueReferences, nValueReferences)
                }
            }
            #[unsafe(no_mangle)]
            #[allow(non_snake_case)]
            pub unsafe extern "C" fn fmi3GetBinary(
                instance: fmi3Instance,
                valueReferences: *const fmi3ValueReference,
                nValueReferences: usize,
                valueSizes: *mut usize,
                values: *mut fmi3Binary,
                nValues: usize
            ) -> fmi3Status {
                // SAFETY: the importer keeps FMI 3.0's rules for these arguments; abi checks what it can.
                unsafe {
                    let _ = (valueSizes, values, nValues);
                    abi::no_variables_of::<M>(instance, Function::Fmi3GetBinary, "Binary", valueReferences, nValueReferences)
                }
            }
            #[unsafe(no_mangle)]
            #[allow(non_snake_case)]
            pub unsafe extern "C" fn fmi3SetBinary(
                instance: fmi3Instance,
                valueReferences: *const fmi3ValueReference,
                nValueReferences: usize,
                valueSizes: *const usize,
                values: *const fmi3Binary,
                nValues: usize
            ) -> fmi3Status {
                // SAFETY: the importer keeps FMI 3.0's rules for these arguments; abi checks what it can.
                unsafe {
                    let _ = (valueSizes, values, nValues);
                    abi::no_variables_of::<M>(instance, Function::Fmi3SetBinary, "Binary", valueReferences, nValueReferences)
                }
            }
            #[unsafe(no_mangle)]
            #[allow(non_snake_case)]
            pub unsafe extern "C" fn fmi3GetClock(
                instance: fmi3Instance,
                valueReferences: *const fmi3ValueReference,
                nValueReferences: usize,
                values: *mut fmi3Clock
            ) -> fmi3Status {
                // SAFETY: the importer keeps FMI 3.0's rules for these arguments; abi checks what it can.
                unsafe {
                    let _ = values;
                    abi::no_variables_of::<M>(instance, Function::Fmi3GetClock, "Clock", valueReferences, nValueReferences)
                }
            }
            #[unsafe(no_mangle)]
            #[allow(non_snake_case)]
            pub unsafe extern "C" fn fmi3SetClock(
                instance: fmi3Instance,
                valueReferences: *const fmi3ValueReference,
                nValueReferences: usize,
                values: *const fmi3Clock
            ) -> fmi3Status {
                // SAFETY: the importer keeps FMI 3.0's rules for these arguments; abi checks what it can.
                unsafe {
                    let _ = values;
                    abi::no_variables_of::<M>(instance, Function::Fmi3SetClock, "Clock", valueReferences, nValueReferences)
                }
            }
            #[unsafe(no_mangle)]
            #[allow(non_snake_case)]
            pub unsafe extern "C" fn fmi3GetNumberOfVariableDependencies(
                instance: fmi3Instance,
                valueReference: fmi3ValueReference,
                nDependencies: *mut usize
            ) -> fmi3Status {
                // SAFETY: the importer keeps FMI 3.0's rules for these arguments; abi checks what it can.
                unsafe {
                    let _ = (valueReference, nDependencies);
                    abi::unsupported::<M>(instance, Function::Fmi3GetNumberOfVariableDependencies, "providesPerElementDependencies=false")
                }
            }
            #[unsafe(no_mangle)]
            #[allow(non_snake_case)]
            pub unsafe extern "C" fn fmi3GetVariableDependencies(
                instance: fmi3Instance,
                dependent: fmi3ValueReference,
                elementIndicesOfDependent: *mut usize,
                independents: *mut fmi3ValueReference,
                elementIndicesOfIndependents: *mut usize,
                dependencyKinds: *mut fmi3DependencyKind,
                nDependencies: usize
            ) -> fmi3Status {
                // SAFETY: the importer keeps FMI 3.0's rules for these arguments; abi checks what it can.
                unsafe {
                    let _ = (dependent, elementIndicesOfDependent, independents, elementIndicesOfIndependents, dependencyKinds, nDependencies);
                    abi::unsupported::<M>(instance, Function::Fmi3GetVariableDependencies, "providesPerElementDependencies=false")
                }
            }
            #[unsafe(no_mangle)]
            #[allow(non_snake_case)]
            pub unsafe extern "C" fn fmi3GetFMUState(
                instance: fmi3Instance,
                FMUState: *mut fmi3FMUState
            ) -> fmi3Status {
                // SAFETY: the importer keeps FMI 3.0's rules for these arguments; abi checks what it can.
                unsafe {
                    abi::get_fmu_state::<M>(instance, FMUState)
                }
            }
            #[unsafe(no_mangle)]
            #[allow(non_snake_case)]
            pub unsafe extern "C" fn fmi3SetFMUState(
                instance: fmi3Instance,
                FMUState: fmi3FMUState
            ) -> fmi3Status {
                // SAFETY: the importer keeps FMI 3.0's rules for these arguments; abi checks what it can.
                unsafe {
                    abi::set_fmu_state::<M>(instance, FMUState)
                }
            }
            #[unsafe(no_mangle)]
            #[allow(non_snake_case)]
            pub unsafe extern "C" fn fmi3FreeFMUState(
                instance: fmi3Instance,
                FMUState: *mut fmi3FMUState
            ) -> fmi3Status {
                // SAFETY: the importer keeps FMI 3.0's rules for these arguments; abi checks what it can.
                unsafe {
                    abi::free_fmu_state::<M>(instance, FMUState)
                }
            }
            #[unsafe(no_mangle)]
            #[allow(non_snake_case)]
            pub unsafe extern "C" fn fmi3SerializedFMUStateSize(
                instance: fmi3Instance,
                FMUState: fmi3FMUState,
                size: *mut usize
            ) -> fmi3Status {
                // SAFETY: the importer keeps FMI 3.0's rules for these arguments; abi checks what it can.
                unsafe {
                    abi::serialized_fmu_state_size::<M>(instance, FMUState, size)
                }
            }
            #[unsafe(no_mangle)]
            #[allow(non_snake_case)]
            pub unsafe extern "C" fn fmi3SerializeFMUState(
                instance: fmi3Instance,
                FMUState: fmi3FMUState,
                serializedState: *mut fmi3Byte,
                size: usize
            ) -> fmi3Status {
                // SAFETY: the importer keeps FMI 3.0's rules for these arguments; abi checks what it can.
                unsafe {
                    abi::serialize_fmu_state::<M>(instance, FMUState, serializedState, size)
                }
            }
            #[unsafe(no_mangle)]
            #[allow(non_snake_case)]
            pub unsafe extern "C" fn fmi3DeserializeFMUState(
                instance: fmi3Instance,
                serializedState: *const fmi3Byte,
                size: usize,
                FMUState: *mut fmi3FMUState
            ) -> fmi3Status {
                // SAFETY: the importer keeps FMI 3.0's rules for these arguments; abi checks what it can.
                unsafe {
                    abi::deserialize_fmu_state::<M>(instance, serializedState, size, FMUState)
                }
            }
            #[unsafe(no_mangle)]
            #[allow(non_snake_case)]
            pub unsafe extern "C" fn fmi3GetDirectionalDerivative(
                instance: fmi3Instance,
                unknowns: *const fmi3ValueReference,
                nUnknowns: usize,
                knowns: *const fmi3ValueReference,
                nKnowns: usize,
                seed: *const fmi3Float64,
                nSeed: usize,
                sensitivity: *mut fmi3Float64,
                nSensitivity: usize
            ) -> fmi3Status {
                // SAFETY: the importer keeps FMI 3.0's rules for these arguments; abi checks what it can.
                unsafe {
                    abi::get_directional_derivative::<M>(instance, unknowns, nUnknowns, knowns, nKnowns, seed, nSeed, sensitivity, nSensitivity)
                }
            }
            #[unsafe(no_mangle)]
            #[allow(non_snake_case)]
            pub unsafe extern "C" fn fmi3GetAdjointDerivative(
                instance: fmi3Instance,
                unknowns: *const fmi3ValueReference,
                nUnknowns: usize,
                knowns: *const fmi3ValueReference,
                nKnowns: usize,
                seed: *const fmi3Float64,
                nSeed: usize,
                sensitivity: *mut fmi3Float64,
                nSensitivity: usize
            ) -> fmi3Status {
                // SAFETY: the importer keeps FMI 3.0's rules for these arguments; abi checks what it can.
                unsafe {
                    abi::get_adjoint_derivative::<M>(instance, unknowns, nUnknowns, knowns, nKnowns, seed, nSeed, sensitivity, nSensitivity)
                }
            }
            #[unsafe(no_mangle)]
            #[allow(non_snake_case)]
            pub unsafe extern "C" fn fmi3EnterConfigurationMode(
                instance: fmi3Instance
            ) -> fmi3Status {
                // SAFETY: the importer keeps FMI 3.0's rules for these arguments; abi checks what it can.
                unsafe {
                    abi::unsupported::<M>(instance, Function::Fmi3EnterConfigurationMode, "the FMU has no structural parameters")
                }
            }
            #[unsafe(no_mangle)]
            #[allow(non_snake_case)]
            pub unsafe extern "C" fn fmi3ExitConfigurationMode(
                instance: fmi3Instance
            ) -> fmi3Status {
                // SAFETY: the importer keeps FMI 3.0's rules for these arguments; abi checks what it can.
                unsafe {
                    abi::unsupported::<M>(instance, Function::Fmi3ExitConfigurationMode, "the FMU has no structural parameters")
                }
            }
            #[unsafe(no_mangle)]
            #[allow(non_snake_case)]
            pub unsafe extern "C" fn fmi3GetIntervalDecimal(
                instance: fmi3Instance,
                valueReferences: *const fmi3ValueReference,
                nValueReferences: usize,
                intervals: *mut fmi3Float64,
                qualifiers: *mut fmi3IntervalQualifier
            ) -> fmi3Status {
                // SAFETY: the importer keeps FMI 3.0's rules for these arguments; abi checks what it can.
                unsafe {
                    let _ = (valueReferences, nValueReferences, intervals, qualifiers);
                    abi::unsupported::<M>(instance, Function::Fmi3GetIntervalDecimal, "the FMU has no clocks")
                }
            }
            #[unsafe(no_mangle)]
            #[allow(non_snake_case)]
            pub unsafe extern "C" fn fmi3GetIntervalFraction(
                instance: fmi3Instance,
                valueReferences: *const fmi3ValueReference,
                nValueReferences: usize,
                counters: *mut fmi3UInt64,
                resolutions: *mut fmi3UInt64,
                qualifiers: *mut fmi3IntervalQualifier
            ) -> fmi3Status {
                // SAFETY: the importer keeps FMI 3.0's rules for these arguments; abi checks what it can.
                unsafe {
                    let _ = (valueReferences, nValueReferences, counters, resolutions, qualifiers);
                    abi::unsupported::<M>(instance, Function::Fmi3GetIntervalFraction, "the FMU has no clocks")
                }
            }
            #[unsafe(no_mangle)]
            #[allow(non_snake_case)]
            pub unsafe extern "C" fn fmi3GetShiftDecimal(
                instance: fmi3Instance,
                valueReferences: *const fmi3ValueReference,
                nValueReferences: usize,
                shifts: *mut fmi3Float64
            ) -> fmi3Status {
                // SAFETY: the importer keeps FMI 3.0's rules for these arguments; abi checks what it can.
                unsafe {
                    let _ = (valueReferences, nValueReferences, shifts);
                    abi::unsupported::<M>(instance, Function::Fmi3GetShiftDecimal, "the FMU has no clocks")
                }
            }
            #[unsafe(no_mangle)]
            #[allow(non_snake_case)]
            pub unsafe extern "C" fn fmi3GetShiftFraction(
                instance: fmi3Instance,
                valueReferences: *const fmi3ValueReference,
                nValueReferences: usize,
                counters: *mut fmi3UInt64,
                resolutions: *mut fmi3UInt64
            ) -> fmi3Status {
                // SAFETY: the importer keeps FMI 3.0's rules for these arguments; abi checks what it can.
                unsafe {
                    let _ = (valueReferences, nValueReferences, counters, resolutions);
                    abi::unsupported::<M>(instance, Function::Fmi3GetShiftFraction, "the FMU has no clocks")
                }
            }
            #[unsafe(no_mangle)]
            #[allow(non_snake_case)]
            pub unsafe extern "C" fn fmi3SetIntervalDecimal(
                instance: fmi3Instance,
                valueReferences: *const fmi3ValueReference,
                nValueReferences: usize,
                intervals: *const fmi3Float64
            ) -> fmi3Status {
                // SAFETY: the importer keeps FMI 3.0's rules for these arguments; abi checks what it can.
                unsafe {
                    let _ = (valueReferences, nValueReferences, intervals);
                    abi::unsupported::<M>(instance, Function::Fmi3SetIntervalDecimal, "the FMU has no clocks")
                }
            }
            #[unsafe(no_mangle)]
            #[allow(non_snake_case)]
            pub unsafe extern "C" fn fmi3SetIntervalFraction(
                instance: fmi3Instance,
                valueReferences: *const fmi3ValueReference,
                nValueReferences: usize,
                counters: *const fmi3UInt64,
                resolutions: *const fmi3UInt64
            ) -> fmi3Status {
                // SAFETY: the importer keeps FMI 3.0's rules for these arguments; abi checks what it can.
                unsafe {
                    let _ = (valueReferences, nValueReferences, counters, resolutions);
                    abi::unsupported::<M>(instance, Function::Fmi3SetIntervalFraction, "the FMU has no clocks")
                }
            }
            #[unsafe(no_mangle)]
            #[allow(non_snake_case)]
            pub unsafe extern "C" fn fmi3SetShiftDecimal(
                instance: fmi3Instance,
                valueReferences: *const fmi3ValueReference,
                nValueReferences: usize,
                shifts: *const fmi3Float64
            ) -> fmi3Status {
                // SAFETY: the importer keeps FMI 3.0's rules for these arguments; abi checks what it can.
                unsafe {
                    let _ = (valueReferences, nValueReferences, shifts);
                    abi::unsupported::<M>(instance, Function::Fmi3SetShiftDecimal, "the FMU has no clocks")
                }
            }
            #[unsafe(no_mangle)]
            #[allow(non_snake_case)]
            pub unsafe extern "C" fn fmi3SetShiftFraction(
                instance: fmi3Instance,
                valueReferences: *const fmi3ValueReference,
                nValueReferences: usize,
                counters: *const fmi3UInt64,
                resolutions: *const fmi3UInt64
            ) -> fmi3Status {
                // SAFETY: the importer keeps FMI 3.0's rules for these arguments; abi checks what it can.
                unsafe {
                    let _ = (valueReferences, nValueReferences, counters, resolutions);
                    abi::unsupported::<M>(instance, Function::Fmi3SetShiftFraction, "the FMU has no clocks")
                }
            }
            #[unsafe(no_mangle)]
            #[allow(non_snake_case)]
            pub unsafe extern "C" fn fmi3EvaluateDiscreteStates(
                instance: fmi3Instance
            ) -> fmi3Status {
                // SAFETY: the importer keeps FMI 3.0's rules for these arguments; abi checks what it can.
                unsafe {
                    abi::unsupported::<M>(instance, Function::Fmi3EvaluateDiscreteStates, "providesEvaluateDiscreteStates=false")
                }
            }
            #[unsafe(no_mangle)]
            #[allow(non_snake_case)]
            pub unsafe extern "C" fn fmi3UpdateDiscreteStates(
                instance: fmi3Instance,
                discreteStatesNeedUpdate: *mut fmi3Boolean,
                terminateSimulation: *mut fmi3Boolean,
                nominalsOfContinuousStatesChanged: *mut fmi3Boolean,
                valuesOfContinuousStatesChanged: *mut fmi3Boolean,
                nextEventTimeDefined: *mut fmi3Boolean,
                nextEventTime: *mut fmi3Float64
            ) -> fmi3Status {
                // SAFETY: the importer keeps FMI 3.0's rules for these arguments; abi checks what it can.
                unsafe {
                    abi::update_discrete_states::<M>(instance, discreteStatesNeedUpdate, terminateSimulation, nominalsOfContinuousStatesChanged, valuesOfContinuousStatesChanged, nextEventTimeDefined, nextEventTime)
                }
            }
            #[unsafe(no_mangle)]
            #[allow(non_snake_case)]
            pub unsafe extern "C" fn fmi3CompletedIntegratorStep(
                instance: fmi3Instance,
                noSetFMUStatePriorToCurrentPoint: fmi3Boolean,
                enterEventMode: *mut fmi3Boolean,
                terminateSimulation: *mut fmi3Boolean
            ) -> fmi3Status {
                // SAFETY: the importer keeps FMI 3.0's rules for these arguments; abi checks what it can.
                unsafe {
                    abi::completed_integrator_step::<M>(instance, noSetFMUStatePriorToCurrentPoint, enterEventMode, terminateSimulation)
                }
            }
            #[unsafe(no_mangle)]
            #[allow(non_snake_case)]
            pub unsafe extern "C" fn fmi3SetTime(
                instance: fmi3Instance,
                time: fmi3Float64
            ) -> fmi3Status {
                // SAFETY: the importer keeps FMI 3.0's rules for these arguments; abi checks what it can.
                unsafe {
                    abi::set_time::<M>(instance, time)
                }
            }
            #[unsafe(no_mangle)]
            #[allow(non_snake_case)]
            pub unsafe extern "C" fn fmi3SetContinuousStates(
                instance: fmi3Instance,
                continuousStates: *const fmi3Float64,
                nContinuousStates: usize
            ) -> fmi3Status {
                // SAFETY: the importer keeps FMI 3.0's rules for these arguments; abi checks what it can.
                unsafe {
                    abi::set_continuous_states::<M>(instance, continuousStates, nContinuousStates)
                }
            }
            #[unsafe(no_mangle)]
            #[allow(non_snake_case)]
            pub unsafe extern "C" fn fmi3GetContinuousStateDerivatives(
                instance: fmi3Instance,
                derivatives: *mut fmi3Float64,
                nContinuousStates: usize
            ) -> fmi3Status {
                // SAFETY: the importer keeps FMI 3.0's rules for these arguments; abi checks what it can.
                unsafe {
                    abi::get_continuous_state_derivatives::<M>(instance, derivatives, nContinuousStates)
                }
            }
            #[unsafe(no_mangle)]
            #[allow(non_snake_case)]
            pub unsafe extern "C" fn fmi3GetEventIndicators(
                instance: fmi3Instance,
                eventIndicators: *mut fmi3Float64,
                nEventIndicators: usize
            ) -> fmi3Status {
                // SAFETY: the importer keeps FMI 3.0's rules for these arguments; abi checks what it can.
                unsafe {
                    abi::get_event_indicators::<M>(instance, eventIndicators, nEventIndicators)
                }
            }
            #[unsafe(no_mangle)]
            #[allow(non_snake_case)]
            pub unsafe extern "C" fn fmi3GetContinuousStates(
                instance: fmi3Instance,
                continuousStates: *mut fmi3Float64,
                nContinuousStates: usize
            ) -> fmi3Status {
                // SAFETY: the importer keeps FMI 3.0's rules for these arguments; abi checks what it can.
                unsafe {
                    abi::get_continuous_states::<M>(instance, continuousStates, nContinuousStates)
                }
            }
            #[unsafe(no_mangle)]
            #[allow(non_snake_case)]
            pub unsafe extern "C" fn fmi3GetNominalsOfContinuousStates(
                instance: fmi3Instance,
                nominals: *mut fmi3Float64,
                nContinuousStates: usize
            ) -> fmi3Status {
                // SAFETY: the importer keeps FMI 3.0's rules for these arguments; abi checks what it can.
                unsafe {
                    abi::get_nominals_of_continuous_states::<M>(instance, nominals, nContinuousStates)
                }
            }
            #[unsafe(no_mangle)]
            #[allow(non_snake_case)]
            pub unsafe extern "C" fn fmi3GetNumberOfEventIndicators(
                instance: fmi3Instance,
                nEventIndicators: *mut usize
            ) -> fmi3Status {
                // SAFETY: the importer keeps FMI 3.0's rules for these arguments; abi checks what it can.
                unsafe {
                    abi::get_number_of_event_indicators::<M>(instance, nEventIndicators)
                }
            }
            #[unsafe(no_mangle)]
            #[allow(non_snake_case)]
            pub unsafe extern "C" fn fmi3GetNumberOfContinuousStates(
                instance: fmi3Instance,
                nContinuousStates: *mut usize
            ) -> fmi3Status {
                // SAFETY: the importer keeps FMI 3.0's rules for these arguments; abi checks what it can.
                unsafe {
                    abi::get_number_of_continuous_states::<M>(instance, nContinuousStates)
                }
            }
            #[unsafe(no_mangle)]
            #[allow(non_snake_case)]
            pub unsafe extern "C" fn fmi3EnterStepMode(
                instance: fmi3Instance
            ) -> fmi3Status {
                // SAFETY: the importer keeps FMI 3.0's rules for these arguments; abi checks what it can.
                unsafe {
                    abi::unsupported::<M>(instance, Function::Fmi3EnterStepMode, "hasEventMode=false")
                }
            }
            #[unsafe(no_mangle)]
            #[allow(non_snake_case)]
            pub unsafe extern "C" fn fmi3GetOutputDerivatives(
                instance: fmi3Instance,
                valueReferences: *const fmi3ValueReference,
                nValueReferences: usize,
                orders: *const fmi3Int32,
                values: *mut fmi3Float64,
                nValues: usize
            ) -> fmi3Status {
                // SAFETY: the importer keeps FMI 3.0's rules for these arguments; abi checks what it can.
                unsafe {
                    let _ = (valueReferences, nValueReferences, orders, values, nValues);
                    abi::unsupported::<M>(instance, Function::Fmi3GetOutputDerivatives, "maxOutputDerivativeOrder=0")
                }
            }
            #[unsafe(no_mangle)]
            #[allow(non_snake_case)]
            pub unsafe extern "C" fn fmi3DoStep(
                instance: fmi3Instance,
                currentCommunicationPoint: fmi3Float64,
                communicationStepSize: fmi3Float64,
                noSetFMUStatePriorToCurrentPoint: fmi3Boolean,
                eventHandlingNeeded: *mut fmi3Boolean,
                terminateSimulation: *mut fmi3Boolean,
                earlyReturn: *mut fmi3Boolean,
                lastSuccessfulTime: *mut fmi3Float64
            ) -> fmi3Status {
                // SAFETY: the importer keeps FMI 3.0's rules for these arguments; abi checks what it can.
                unsafe {
                    abi::do_step::<M>(instance, currentCommunicationPoint, communicationStepSize, noSetFMUStatePriorToCurrentPoint, eventHandlingNeeded, terminateSimulation, earlyReturn, lastSuccessfulTime)
                }
            }
            #[unsafe(no_mangle)]
            #[allow(non_snake_case)]
            pub unsafe extern "C" fn fmi3ActivateModelPartition(
                instance: fmi3Instance,
                clockReference: fmi3ValueReference,
                activationTime: fmi3Float64
            ) -> fmi3Status {
                // SAFETY: the importer keeps FMI 3.0's rules for these arguments; abi checks what it can.
                unsafe {
                    let _ = (clockReference, activationTime);
                    abi::unsupported::<M>(instance, Function::Fmi3ActivateModelPartition, "the FMU has no model partitions (no Scheduled Execution)")
                }
            }

            $crate::__fmi3_signature_checks!($($sys)::*);
        };
    };
    ($model:ty) => {
        $crate::export_fmi3!(@emit $model;);
    };
    ($model:ty, check_signatures: $($sys:ident)::+) => {
        $crate::export_fmi3!(@emit $model; $($sys)::+);
    };
}

/// The compile-time checks of [`export_fmi3!`]'s `check_signatures:` form: each exported function
/// coerces to the `fmi3*TYPE` of the given bindgen module.
#[doc(hidden)]
#[macro_export]
macro_rules! __fmi3_signature_checks {
    () => {};
    ($($sys:ident)::+) => {
        const _: $($sys)::+::fmi3GetVersionTYPE = Some(fmi3GetVersion);
        const _: $($sys)::+::fmi3SetDebugLoggingTYPE = Some(fmi3SetDebugLogging);
        const _: $($sys)::+::fmi3InstantiateModelExchangeTYPE = Some(fmi3InstantiateModelExchange);
        const _: $($sys)::+::fmi3InstantiateCoSimulationTYPE = Some(fmi3InstantiateCoSimulation);
        const _: $($sys)::+::fmi3InstantiateScheduledExecutionTYPE = Some(fmi3InstantiateScheduledExecution);
        const _: $($sys)::+::fmi3FreeInstanceTYPE = Some(fmi3FreeInstance);
        const _: $($sys)::+::fmi3EnterInitializationModeTYPE = Some(fmi3EnterInitializationMode);
        const _: $($sys)::+::fmi3ExitInitializationModeTYPE = Some(fmi3ExitInitializationMode);
        const _: $($sys)::+::fmi3EnterEventModeTYPE = Some(fmi3EnterEventMode);
        const _: $($sys)::+::fmi3TerminateTYPE = Some(fmi3Terminate);
        const _: $($sys)::+::fmi3ResetTYPE = Some(fmi3Reset);
        const _: $($sys)::+::fmi3EnterContinuousTimeModeTYPE = Some(fmi3EnterContinuousTimeMode);
        const _: $($sys)::+::fmi3GetFloat32TYPE = Some(fmi3GetFloat32);
        const _: $($sys)::+::fmi3SetFloat32TYPE = Some(fmi3SetFloat32);
        const _: $($sys)::+::fmi3GetFloat64TYPE = Some(fmi3GetFloat64);
        const _: $($sys)::+::fmi3SetFloat64TYPE = Some(fmi3SetFloat64);
        const _: $($sys)::+::fmi3GetInt8TYPE = Some(fmi3GetInt8);
        const _: $($sys)::+::fmi3SetInt8TYPE = Some(fmi3SetInt8);
        const _: $($sys)::+::fmi3GetUInt8TYPE = Some(fmi3GetUInt8);
        const _: $($sys)::+::fmi3SetUInt8TYPE = Some(fmi3SetUInt8);
        const _: $($sys)::+::fmi3GetInt16TYPE = Some(fmi3GetInt16);
        const _: $($sys)::+::fmi3SetInt16TYPE = Some(fmi3SetInt16);
        const _: $($sys)::+::fmi3GetUInt16TYPE = Some(fmi3GetUInt16);
        const _: $($sys)::+::fmi3SetUInt16TYPE = Some(fmi3SetUInt16);
        const _: $($sys)::+::fmi3GetInt32TYPE = Some(fmi3GetInt32);
        const _: $($sys)::+::fmi3SetInt32TYPE = Some(fmi3SetInt32);
        const _: $($sys)::+::fmi3GetUInt32TYPE = Some(fmi3GetUInt32);
        const _: $($sys)::+::fmi3SetUInt32TYPE = Some(fmi3SetUInt32);
        const _: $($sys)::+::fmi3GetInt64TYPE = Some(fmi3GetInt64);
        const _: $($sys)::+::fmi3SetInt64TYPE = Some(fmi3SetInt64);
        const _: $($sys)::+::fmi3GetUInt64TYPE = Some(fmi3GetUInt64);
        const _: $($sys)::+::fmi3SetUInt64TYPE = Some(fmi3SetUInt64);
        const _: $($sys)::+::fmi3GetBooleanTYPE = Some(fmi3GetBoolean);
        const _: $($sys)::+::fmi3SetBooleanTYPE = Some(fmi3SetBoolean);
        const _: $($sys)::+::fmi3GetStringTYPE = Some(fmi3GetString);
        const _: $($sys)::+::fmi3SetStringTYPE = Some(fmi3SetString);
        const _: $($sys)::+::fmi3GetBinaryTYPE = Some(fmi3GetBinary);
        const _: $($sys)::+::fmi3SetBinaryTYPE = Some(fmi3SetBinary);
        const _: $($sys)::+::fmi3GetClockTYPE = Some(fmi3GetClock);
        const _: $($sys)::+::fmi3SetClockTYPE = Some(fmi3SetClock);
        const _: $($sys)::+::fmi3GetNumberOfVariableDependenciesTYPE = Some(fmi3GetNumberOfVariableDependencies);
        const _: $($sys)::+::fmi3GetVariableDependenciesTYPE = Some(fmi3GetVariableDependencies);
        const _: $($sys)::+::fmi3GetFMUStateTYPE = Some(fmi3GetFMUState);
        const _: $($sys)::+::fmi3SetFMUStateTYPE = Some(fmi3SetFMUState);
        const _: $($sys)::+::fmi3FreeFMUStateTYPE = Some(fmi3FreeFMUState);
        const _: $($sys)::+::fmi3SerializedFMUStateSizeTYPE = Some(fmi3SerializedFMUStateSize);
        const _: $($sys)::+::fmi3SerializeFMUStateTYPE = Some(fmi3SerializeFMUState);
        const _: $($sys)::+::fmi3DeserializeFMUStateTYPE = Some(fmi3DeserializeFMUState);
        const _: $($sys)::+::fmi3GetDirectionalDerivativeTYPE = Some(fmi3GetDirectionalDerivative);
        const _: $($sys)::+::fmi3GetAdjointDerivativeTYPE = Some(fmi3GetAdjointDerivative);
        const _: $($sys)::+::fmi3EnterConfigurationModeTYPE = Some(fmi3EnterConfigurationMode);
        const _: $($sys)::+::fmi3ExitConfigurationModeTYPE = Some(fmi3ExitConfigurationMode);
        const _: $($sys)::+::fmi3GetIntervalDecimalTYPE = Some(fmi3GetIntervalDecimal);
        const _: $($sys)::+::fmi3GetIntervalFractionTYPE = Some(fmi3GetIntervalFraction);
        const _: $($sys)::+::fmi3GetShiftDecimalTYPE = Some(fmi3GetShiftDecimal);
        const _: $($sys)::+::fmi3GetShiftFractionTYPE = Some(fmi3GetShiftFraction);
        const _: $($sys)::+::fmi3SetIntervalDecimalTYPE = Some(fmi3SetIntervalDecimal);
        const _: $($sys)::+::fmi3SetIntervalFractionTYPE = Some(fmi3SetIntervalFraction);
        const _: $($sys)::+::fmi3SetShiftDecimalTYPE = Some(fmi3SetShiftDecimal);
        const _: $($sys)::+::fmi3SetShiftFractionTYPE = Some(fmi3SetShiftFraction);
        const _: $($sys)::+::fmi3EvaluateDiscreteStatesTYPE = Some(fmi3EvaluateDiscreteStates);
        const _: $($sys)::+::fmi3UpdateDiscreteStatesTYPE = Some(fmi3UpdateDiscreteStates);
        const _: $($sys)::+::fmi3CompletedIntegratorStepTYPE = Some(fmi3CompletedIntegratorStep);
        const _: $($sys)::+::fmi3SetTimeTYPE = Some(fmi3SetTime);
        const _: $($sys)::+::fmi3SetContinuousStatesTYPE = Some(fmi3SetContinuousStates);
        const _: $($sys)::+::fmi3GetContinuousStateDerivativesTYPE = Some(fmi3GetContinuousStateDerivatives);
        const _: $($sys)::+::fmi3GetEventIndicatorsTYPE = Some(fmi3GetEventIndicators);
        const _: $($sys)::+::fmi3GetContinuousStatesTYPE = Some(fmi3GetContinuousStates);
        const _: $($sys)::+::fmi3GetNominalsOfContinuousStatesTYPE = Some(fmi3GetNominalsOfContinuousStates);
        const _: $($sys)::+::fmi3GetNumberOfEventIndicatorsTYPE = Some(fmi3GetNumberOfEventIndicators);
        const _: $($sys)::+::fmi3GetNumberOfContinuousStatesTYPE = Some(fmi3GetNumberOfContinuousStates);
        const _: $($sys)::+::fmi3EnterStepModeTYPE = Some(fmi3EnterStepMode);
        const _: $($sys)::+::fmi3GetOutputDerivativesTYPE = Some(fmi3GetOutputDerivatives);
        const _: $($sys)::+::fmi3DoStepTYPE = Some(fmi3DoStep);
        const _: $($sys)::+::fmi3ActivateModelPartitionTYPE = Some(fmi3ActivateModelPartition);
    };
}
