//! The [`export_fmi3!`](crate::export_fmi3) macro.

/// Export a [`CoSimModel`](fmi_core::CoSimModel) as an FMI 3.0 Co-Simulation binary.
///
/// Emits, in the calling crate, `#[unsafe(no_mangle)]` definitions of every function of
/// `fmi3Functions.h` (FMI 3.0), each forwarding to [`crate::ffi`]; the functions of Model
/// Exchange, Scheduled Execution, Event Mode, clocks, Configuration Mode and derivatives return
/// a logged `fmi3Error` (their instantiation functions NULL). Also `fmi3rs_get_text`, the FMI
/// 3.0 twin of `fmi2rs_get_text` (the packager reads the FMI 3.0 modelDescription.xml with it),
/// and a unit test that generates the XML.
///
/// The symbols are all `fmi3*`, so it can be used in the same `cdylib` as
/// `fmi2::export_fmi2!`: one binary serves both standards (docs/fmi.md, "FMI 3.0").
#[macro_export]
macro_rules! export_fmi3 {
    (@exports $model:ty) => {
        #[doc(hidden)]
        pub mod fmi3_export {
            #![allow(non_snake_case, clippy::missing_safety_doc, clippy::too_many_arguments)]
            use super::*;
            use ::core::ffi::c_char;
            use $crate::ffi as f;
            use $crate::ffi::why;
            use $crate::types::*;
            type __M = $model;
            type VR = *const fmi3ValueReference;

            #[unsafe(no_mangle)]
            pub extern "C" fn fmi3GetVersion() -> *const c_char {
                f::get_version()
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3SetDebugLogging(
                c: fmi3Instance,
                loggingOn: fmi3BooleanIn,
                nCategories: usize,
                categories: *const fmi3String,
            ) -> fmi3Status {
                unsafe { f::set_debug_logging::<__M>(c, loggingOn, nCategories, categories) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3InstantiateCoSimulation(
                instanceName: fmi3String,
                instantiationToken: fmi3String,
                resourcePath: fmi3String,
                visible: fmi3BooleanIn,
                loggingOn: fmi3BooleanIn,
                eventModeUsed: fmi3BooleanIn,
                earlyReturnAllowed: fmi3BooleanIn,
                requiredIntermediateVariables: VR,
                nRequiredIntermediateVariables: usize,
                instanceEnvironment: fmi3InstanceEnvironment,
                logMessage: Option<fmi3LogMessageCallback>,
                intermediateUpdate: Option<fmi3IntermediateUpdateCallback>,
            ) -> fmi3Instance {
                unsafe {
                    f::instantiate_co_simulation::<__M>(
                        instanceName,
                        instantiationToken,
                        resourcePath,
                        visible,
                        loggingOn,
                        eventModeUsed,
                        earlyReturnAllowed,
                        requiredIntermediateVariables,
                        nRequiredIntermediateVariables,
                        instanceEnvironment,
                        logMessage,
                        intermediateUpdate,
                    )
                }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3InstantiateModelExchange(
                instanceName: fmi3String,
                _instantiationToken: fmi3String,
                _resourcePath: fmi3String,
                _visible: fmi3BooleanIn,
                loggingOn: fmi3BooleanIn,
                instanceEnvironment: fmi3InstanceEnvironment,
                logMessage: Option<fmi3LogMessageCallback>,
            ) -> fmi3Instance {
                unsafe {
                    f::instantiate_unsupported(
                        "fmi3InstantiateModelExchange",
                        "Model Exchange",
                        instanceName,
                        loggingOn,
                        instanceEnvironment,
                        logMessage,
                    )
                }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3InstantiateScheduledExecution(
                instanceName: fmi3String,
                _instantiationToken: fmi3String,
                _resourcePath: fmi3String,
                _visible: fmi3BooleanIn,
                loggingOn: fmi3BooleanIn,
                instanceEnvironment: fmi3InstanceEnvironment,
                logMessage: Option<fmi3LogMessageCallback>,
                _clockUpdate: Option<fmi3ClockUpdateCallback>,
                _lockPreemption: Option<fmi3LockPreemptionCallback>,
                _unlockPreemption: Option<fmi3UnlockPreemptionCallback>,
            ) -> fmi3Instance {
                unsafe {
                    f::instantiate_unsupported(
                        "fmi3InstantiateScheduledExecution",
                        "Scheduled Execution",
                        instanceName,
                        loggingOn,
                        instanceEnvironment,
                        logMessage,
                    )
                }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3FreeInstance(c: fmi3Instance) {
                unsafe { f::free_instance::<__M>(c) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3EnterInitializationMode(
                c: fmi3Instance,
                toleranceDefined: fmi3BooleanIn,
                tolerance: fmi3Float64,
                startTime: fmi3Float64,
                stopTimeDefined: fmi3BooleanIn,
                stopTime: fmi3Float64,
            ) -> fmi3Status {
                unsafe {
                    f::enter_initialization_mode::<__M>(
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
            pub unsafe extern "C" fn fmi3ExitInitializationMode(c: fmi3Instance) -> fmi3Status {
                unsafe { f::exit_initialization_mode::<__M>(c) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3Terminate(c: fmi3Instance) -> fmi3Status {
                unsafe { f::terminate::<__M>(c) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3Reset(c: fmi3Instance) -> fmi3Status {
                unsafe { f::reset::<__M>(c) }
            }
            // The typed getters and setters: one line per type (`typed_access!`).
            $crate::typed_access! {
                served {
                    fmi3GetFloat64 => get_float64(*mut fmi3Float64),
                    fmi3SetFloat64 => set_float64(*const fmi3Float64),
                    fmi3GetInt32 => get_int32(*mut fmi3Int32),
                    fmi3SetInt32 => set_int32(*const fmi3Int32),
                    fmi3GetBoolean => get_boolean(*mut fmi3Boolean),
                    fmi3SetBoolean => set_boolean(*const fmi3BooleanIn),
                    fmi3GetString => get_string(*mut fmi3String),
                    fmi3SetString => set_string(*const fmi3String),
                }
                none {
                    "Float32": fmi3GetFloat32(*mut fmi3Float32), fmi3SetFloat32(*const fmi3Float32);
                    "Int8": fmi3GetInt8(*mut fmi3Int8), fmi3SetInt8(*const fmi3Int8);
                    "UInt8": fmi3GetUInt8(*mut fmi3UInt8), fmi3SetUInt8(*const fmi3UInt8);
                    "Int16": fmi3GetInt16(*mut fmi3Int16), fmi3SetInt16(*const fmi3Int16);
                    "UInt16": fmi3GetUInt16(*mut fmi3UInt16), fmi3SetUInt16(*const fmi3UInt16);
                    "UInt32": fmi3GetUInt32(*mut fmi3UInt32), fmi3SetUInt32(*const fmi3UInt32);
                    "Int64": fmi3GetInt64(*mut fmi3Int64), fmi3SetInt64(*const fmi3Int64);
                    "UInt64": fmi3GetUInt64(*mut fmi3UInt64), fmi3SetUInt64(*const fmi3UInt64);
                }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3GetBinary(
                c: fmi3Instance,
                vr: VR,
                nvr: usize,
                _valueSizes: *mut usize,
                _values: *mut fmi3Binary,
                nValues: usize,
            ) -> fmi3Status {
                unsafe {
                    f::no_variables_of_type::<__M>(
                        c,
                        "fmi3GetBinary",
                        "Binary",
                        false,
                        vr,
                        nvr,
                        Some(nValues),
                    )
                }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3SetBinary(
                c: fmi3Instance,
                vr: VR,
                nvr: usize,
                _valueSizes: *const usize,
                _values: *const fmi3Binary,
                nValues: usize,
            ) -> fmi3Status {
                unsafe {
                    f::no_variables_of_type::<__M>(
                        c,
                        "fmi3SetBinary",
                        "Binary",
                        true,
                        vr,
                        nvr,
                        Some(nValues),
                    )
                }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3GetClock(
                c: fmi3Instance,
                vr: VR,
                nvr: usize,
                _values: *mut fmi3Clock,
            ) -> fmi3Status {
                unsafe {
                    f::no_variables_of_type::<__M>(c, "fmi3GetClock", "Clock", false, vr, nvr, None)
                }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3SetClock(
                c: fmi3Instance,
                vr: VR,
                nvr: usize,
                _values: *const fmi3BooleanIn,
            ) -> fmi3Status {
                unsafe {
                    f::no_variables_of_type::<__M>(c, "fmi3SetClock", "Clock", true, vr, nvr, None)
                }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3GetFMUState(
                c: fmi3Instance,
                FMUState: *mut fmi3FMUState,
            ) -> fmi3Status {
                unsafe { f::get_fmu_state::<__M>(c, FMUState) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3SetFMUState(
                c: fmi3Instance,
                FMUState: fmi3FMUState,
            ) -> fmi3Status {
                unsafe { f::set_fmu_state::<__M>(c, FMUState) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3FreeFMUState(
                c: fmi3Instance,
                FMUState: *mut fmi3FMUState,
            ) -> fmi3Status {
                unsafe { f::free_fmu_state::<__M>(c, FMUState) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3SerializedFMUStateSize(
                c: fmi3Instance,
                FMUState: fmi3FMUState,
                size: *mut usize,
            ) -> fmi3Status {
                unsafe { f::serialized_fmu_state_size::<__M>(c, FMUState, size) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3SerializeFMUState(
                c: fmi3Instance,
                FMUState: fmi3FMUState,
                serializedState: *mut fmi3Byte,
                size: usize,
            ) -> fmi3Status {
                unsafe { f::serialize_fmu_state::<__M>(c, FMUState, serializedState, size) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3DeserializeFMUState(
                c: fmi3Instance,
                serializedState: *const fmi3Byte,
                size: usize,
                FMUState: *mut fmi3FMUState,
            ) -> fmi3Status {
                unsafe { f::deserialize_fmu_state::<__M>(c, serializedState, size, FMUState) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3DoStep(
                c: fmi3Instance,
                currentCommunicationPoint: fmi3Float64,
                communicationStepSize: fmi3Float64,
                noSetFMUStatePriorToCurrentPoint: fmi3BooleanIn,
                eventHandlingNeeded: *mut fmi3Boolean,
                terminateSimulation: *mut fmi3Boolean,
                earlyReturn: *mut fmi3Boolean,
                lastSuccessfulTime: *mut fmi3Float64,
            ) -> fmi3Status {
                unsafe {
                    f::do_step::<__M>(
                        c,
                        currentCommunicationPoint,
                        communicationStepSize,
                        noSetFMUStatePriorToCurrentPoint,
                        eventHandlingNeeded,
                        terminateSimulation,
                        earlyReturn,
                        lastSuccessfulTime,
                    )
                }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3EnterEventMode(c: fmi3Instance) -> fmi3Status {
                unsafe { f::unsupported::<__M>(c, "fmi3EnterEventMode", why::EVENTS) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3EnterStepMode(c: fmi3Instance) -> fmi3Status {
                unsafe { f::unsupported::<__M>(c, "fmi3EnterStepMode", why::EVENTS) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3EvaluateDiscreteStates(c: fmi3Instance) -> fmi3Status {
                unsafe { f::unsupported::<__M>(c, "fmi3EvaluateDiscreteStates", why::EVENTS) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3UpdateDiscreteStates(
                c: fmi3Instance,
                _a: *mut fmi3Boolean,
                _b: *mut fmi3Boolean,
                _cn: *mut fmi3Boolean,
                _d: *mut fmi3Boolean,
                _e: *mut fmi3Boolean,
                _t: *mut fmi3Float64,
            ) -> fmi3Status {
                unsafe { f::unsupported::<__M>(c, "fmi3UpdateDiscreteStates", why::EVENTS) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3EnterConfigurationMode(c: fmi3Instance) -> fmi3Status {
                unsafe {
                    f::unsupported::<__M>(c, "fmi3EnterConfigurationMode", why::CONFIGURATION)
                }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3ExitConfigurationMode(c: fmi3Instance) -> fmi3Status {
                unsafe { f::unsupported::<__M>(c, "fmi3ExitConfigurationMode", why::CONFIGURATION) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3GetNumberOfVariableDependencies(
                c: fmi3Instance,
                _vr: fmi3ValueReference,
                _n: *mut usize,
            ) -> fmi3Status {
                unsafe {
                    f::unsupported::<__M>(
                        c,
                        "fmi3GetNumberOfVariableDependencies",
                        why::DEPENDENCIES,
                    )
                }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3GetVariableDependencies(
                c: fmi3Instance,
                _vr: fmi3ValueReference,
                _ei: *mut usize,
                _ind: *mut fmi3ValueReference,
                _eii: *mut usize,
                _k: *mut fmi3DependencyKind,
                _n: usize,
            ) -> fmi3Status {
                unsafe {
                    f::unsupported::<__M>(c, "fmi3GetVariableDependencies", why::DEPENDENCIES)
                }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3GetDirectionalDerivative(
                c: fmi3Instance,
                _u: VR,
                _nu: usize,
                _k: VR,
                _nk: usize,
                _s: *const fmi3Float64,
                _ns: usize,
                _o: *mut fmi3Float64,
                _no: usize,
            ) -> fmi3Status {
                unsafe {
                    f::unsupported::<__M>(c, "fmi3GetDirectionalDerivative", why::DIRECTIONAL)
                }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3GetAdjointDerivative(
                c: fmi3Instance,
                _u: VR,
                _nu: usize,
                _k: VR,
                _nk: usize,
                _s: *const fmi3Float64,
                _ns: usize,
                _o: *mut fmi3Float64,
                _no: usize,
            ) -> fmi3Status {
                unsafe { f::unsupported::<__M>(c, "fmi3GetAdjointDerivative", why::ADJOINT) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3GetOutputDerivatives(
                c: fmi3Instance,
                _vr: VR,
                _nvr: usize,
                _o: *const fmi3Int32,
                _v: *mut fmi3Float64,
                _n: usize,
            ) -> fmi3Status {
                unsafe {
                    f::unsupported::<__M>(c, "fmi3GetOutputDerivatives", why::OUTPUT_DERIVATIVES)
                }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3GetIntervalDecimal(
                c: fmi3Instance,
                _vr: VR,
                _nvr: usize,
                _i: *mut fmi3Float64,
                _q: *mut fmi3IntervalQualifier,
            ) -> fmi3Status {
                unsafe { f::unsupported::<__M>(c, "fmi3GetIntervalDecimal", why::CLOCKS) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3GetIntervalFraction(
                c: fmi3Instance,
                _vr: VR,
                _nvr: usize,
                _cn: *mut fmi3UInt64,
                _r: *mut fmi3UInt64,
                _q: *mut fmi3IntervalQualifier,
            ) -> fmi3Status {
                unsafe { f::unsupported::<__M>(c, "fmi3GetIntervalFraction", why::CLOCKS) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3GetShiftDecimal(
                c: fmi3Instance,
                _vr: VR,
                _nvr: usize,
                _s: *mut fmi3Float64,
            ) -> fmi3Status {
                unsafe { f::unsupported::<__M>(c, "fmi3GetShiftDecimal", why::CLOCKS) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3GetShiftFraction(
                c: fmi3Instance,
                _vr: VR,
                _nvr: usize,
                _cn: *mut fmi3UInt64,
                _r: *mut fmi3UInt64,
            ) -> fmi3Status {
                unsafe { f::unsupported::<__M>(c, "fmi3GetShiftFraction", why::CLOCKS) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3SetIntervalDecimal(
                c: fmi3Instance,
                _vr: VR,
                _nvr: usize,
                _i: *const fmi3Float64,
            ) -> fmi3Status {
                unsafe { f::unsupported::<__M>(c, "fmi3SetIntervalDecimal", why::CLOCKS) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3SetIntervalFraction(
                c: fmi3Instance,
                _vr: VR,
                _nvr: usize,
                _cn: *const fmi3UInt64,
                _r: *const fmi3UInt64,
            ) -> fmi3Status {
                unsafe { f::unsupported::<__M>(c, "fmi3SetIntervalFraction", why::CLOCKS) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3SetShiftDecimal(
                c: fmi3Instance,
                _vr: VR,
                _nvr: usize,
                _s: *const fmi3Float64,
            ) -> fmi3Status {
                unsafe { f::unsupported::<__M>(c, "fmi3SetShiftDecimal", why::CLOCKS) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3SetShiftFraction(
                c: fmi3Instance,
                _vr: VR,
                _nvr: usize,
                _cn: *const fmi3UInt64,
                _r: *const fmi3UInt64,
            ) -> fmi3Status {
                unsafe { f::unsupported::<__M>(c, "fmi3SetShiftFraction", why::CLOCKS) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3EnterContinuousTimeMode(c: fmi3Instance) -> fmi3Status {
                unsafe {
                    f::unsupported::<__M>(c, "fmi3EnterContinuousTimeMode", why::MODEL_EXCHANGE)
                }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3CompletedIntegratorStep(
                c: fmi3Instance,
                _n: fmi3BooleanIn,
                _e: *mut fmi3Boolean,
                _t: *mut fmi3Boolean,
            ) -> fmi3Status {
                unsafe {
                    f::unsupported::<__M>(c, "fmi3CompletedIntegratorStep", why::MODEL_EXCHANGE)
                }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3SetTime(c: fmi3Instance, _t: fmi3Float64) -> fmi3Status {
                unsafe { f::unsupported::<__M>(c, "fmi3SetTime", why::MODEL_EXCHANGE) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3SetContinuousStates(
                c: fmi3Instance,
                _x: *const fmi3Float64,
                _n: usize,
            ) -> fmi3Status {
                unsafe { f::unsupported::<__M>(c, "fmi3SetContinuousStates", why::MODEL_EXCHANGE) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3GetContinuousStateDerivatives(
                c: fmi3Instance,
                _x: *mut fmi3Float64,
                _n: usize,
            ) -> fmi3Status {
                unsafe {
                    f::unsupported::<__M>(
                        c,
                        "fmi3GetContinuousStateDerivatives",
                        why::MODEL_EXCHANGE,
                    )
                }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3GetEventIndicators(
                c: fmi3Instance,
                _x: *mut fmi3Float64,
                _n: usize,
            ) -> fmi3Status {
                unsafe { f::unsupported::<__M>(c, "fmi3GetEventIndicators", why::MODEL_EXCHANGE) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3GetContinuousStates(
                c: fmi3Instance,
                _x: *mut fmi3Float64,
                _n: usize,
            ) -> fmi3Status {
                unsafe { f::unsupported::<__M>(c, "fmi3GetContinuousStates", why::MODEL_EXCHANGE) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3GetNominalsOfContinuousStates(
                c: fmi3Instance,
                _x: *mut fmi3Float64,
                _n: usize,
            ) -> fmi3Status {
                unsafe {
                    f::unsupported::<__M>(
                        c,
                        "fmi3GetNominalsOfContinuousStates",
                        why::MODEL_EXCHANGE,
                    )
                }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3GetNumberOfEventIndicators(
                c: fmi3Instance,
                _n: *mut usize,
            ) -> fmi3Status {
                unsafe {
                    f::unsupported::<__M>(c, "fmi3GetNumberOfEventIndicators", why::MODEL_EXCHANGE)
                }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3GetNumberOfContinuousStates(
                c: fmi3Instance,
                _n: *mut usize,
            ) -> fmi3Status {
                unsafe {
                    f::unsupported::<__M>(c, "fmi3GetNumberOfContinuousStates", why::MODEL_EXCHANGE)
                }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3ActivateModelPartition(
                c: fmi3Instance,
                _clock: fmi3ValueReference,
                _t: fmi3Float64,
            ) -> fmi3Status {
                unsafe { f::unsupported::<__M>(c, "fmi3ActivateModelPartition", why::SCHEDULED) }
            }
            /// Non-standard: the model's texts, with the FMI 3.0 modelDescription.xml.
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi3rs_get_text(
                kind: ::core::ffi::c_int,
                buf: *mut c_char,
                size: usize,
            ) -> usize {
                unsafe { f::get_text::<__M>(kind, buf, size) }
            }

        }
    };
    ($model:ty) => {
        $crate::export_fmi3!(@exports $model);
        #[cfg(test)]
        mod fmi3_export_tests {
            #[allow(unused_imports)]
            use super::*;
            #[test]
            fn fmi3_model_description_is_valid() {
                if let Err(e) = $crate::model_description::<$model>() {
                    panic!("{e}");
                }
            }
        }
    };
    // A model whose interface is built from its resources at instantiation (a generic FMU):
    // no build-time modelDescription.xml to check, and the text export answers nothing.
    ($model:ty, interface_at_instantiation) => {
        $crate::export_fmi3!(@exports $model);
    };
}

/// Names of the functions [`export_fmi3!`](crate::export_fmi3) defines: every function of
/// `fmi3Functions.h`, for tests that check a binary's symbol table.
pub const EXPORTED_FUNCTIONS: [&str; 75] = [
    "fmi3GetVersion",
    "fmi3SetDebugLogging",
    "fmi3InstantiateCoSimulation",
    "fmi3InstantiateModelExchange",
    "fmi3InstantiateScheduledExecution",
    "fmi3FreeInstance",
    "fmi3EnterInitializationMode",
    "fmi3ExitInitializationMode",
    "fmi3Terminate",
    "fmi3Reset",
    "fmi3GetFloat64",
    "fmi3SetFloat64",
    "fmi3GetInt32",
    "fmi3SetInt32",
    "fmi3GetBoolean",
    "fmi3SetBoolean",
    "fmi3GetString",
    "fmi3SetString",
    "fmi3GetFloat32",
    "fmi3SetFloat32",
    "fmi3GetInt8",
    "fmi3SetInt8",
    "fmi3GetUInt8",
    "fmi3SetUInt8",
    "fmi3GetInt16",
    "fmi3SetInt16",
    "fmi3GetUInt16",
    "fmi3SetUInt16",
    "fmi3GetUInt32",
    "fmi3SetUInt32",
    "fmi3GetInt64",
    "fmi3SetInt64",
    "fmi3GetUInt64",
    "fmi3SetUInt64",
    "fmi3GetBinary",
    "fmi3SetBinary",
    "fmi3GetClock",
    "fmi3SetClock",
    "fmi3GetFMUState",
    "fmi3SetFMUState",
    "fmi3FreeFMUState",
    "fmi3SerializedFMUStateSize",
    "fmi3SerializeFMUState",
    "fmi3DeserializeFMUState",
    "fmi3DoStep",
    "fmi3EnterEventMode",
    "fmi3EnterStepMode",
    "fmi3EvaluateDiscreteStates",
    "fmi3UpdateDiscreteStates",
    "fmi3EnterConfigurationMode",
    "fmi3ExitConfigurationMode",
    "fmi3GetNumberOfVariableDependencies",
    "fmi3GetVariableDependencies",
    "fmi3GetDirectionalDerivative",
    "fmi3GetAdjointDerivative",
    "fmi3GetOutputDerivatives",
    "fmi3GetIntervalDecimal",
    "fmi3GetIntervalFraction",
    "fmi3GetShiftDecimal",
    "fmi3GetShiftFraction",
    "fmi3SetIntervalDecimal",
    "fmi3SetIntervalFraction",
    "fmi3SetShiftDecimal",
    "fmi3SetShiftFraction",
    "fmi3EnterContinuousTimeMode",
    "fmi3CompletedIntegratorStep",
    "fmi3SetTime",
    "fmi3SetContinuousStates",
    "fmi3GetContinuousStateDerivatives",
    "fmi3GetEventIndicators",
    "fmi3GetContinuousStates",
    "fmi3GetNominalsOfContinuousStates",
    "fmi3GetNumberOfEventIndicators",
    "fmi3GetNumberOfContinuousStates",
    "fmi3ActivateModelPartition",
];

/// The typed getters and setters inside [`export_fmi3!`](crate::export_fmi3), one pair per
/// line: `served` types forward to the [`crate::ffi`] body of that name (which the shared core
/// serves), `none` types — this FMU has no variables of them — to
/// [`crate::ffi::no_variables_of_type`]. Expands in the export module, so `__M`, `f` and `VR`
/// are the ones [`export_fmi3!`](crate::export_fmi3) defines there.
#[doc(hidden)]
#[macro_export]
macro_rules! typed_access {
    (
        served { $($name:ident => $body:ident($ty:ty),)* }
        none { $($xml:literal: $get:ident($gty:ty), $set:ident($sty:ty);)* }
    ) => {
        $(
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn $name(
                c: fmi3Instance,
                vr: VR,
                nvr: usize,
                values: $ty,
                nValues: usize,
            ) -> fmi3Status {
                unsafe { f::$body::<__M>(c, vr, nvr, values, nValues) }
            }
        )*
        $(
            $crate::typed_access!(@none $xml, $get, $gty, false);
            $crate::typed_access!(@none $xml, $set, $sty, true);
        )*
    };
    (@none $xml:literal, $name:ident, $ty:ty, $setter:expr) => {
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn $name(
            c: fmi3Instance,
            vr: VR,
            nvr: usize,
            _values: $ty,
            nValues: usize,
        ) -> fmi3Status {
            unsafe {
                f::no_variables_of_type::<__M>(
                    c,
                    stringify!($name),
                    $xml,
                    $setter,
                    vr,
                    nvr,
                    Some(nValues),
                )
            }
        }
    };
}
