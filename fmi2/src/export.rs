//! The [`export_fmi2!`](crate::export_fmi2) macro.

/// Export a [`CoSimModel`](fmi_core::CoSimModel) as an FMI 2.0 Co-Simulation binary.
///
/// Emits, in the calling crate (which must be a `cdylib`), `#[unsafe(no_mangle)]` definitions
/// of the 34 FMI 2.0 functions that a Co-Simulation master (fmpy's `FMU2Slave`) binds, each a
/// one-line forward to the generic body in [`crate::ffi`], plus:
///
/// - `fmi2rs_get_text(kind, buf, size) -> size_t`, which returns the modelDescription.xml,
///   the documentation table, the model identifier, GUID, name or description
///   (`fmi_core::frame::text_kind`). The packager reads the XML from the built `.so` with it, so
///   the XML always comes from the very binary it is zipped with, and any number of FMU crates
///   can be packaged by one tool without linking them (two linked FMU crates would clash on the
///   `fmi2*` symbols).
/// - a unit test `fmi2_export_tests::model_description_is_valid` that validates the table and
///   generates the XML, so every FMU crate's `cargo test` fails on an invalid table.
///
/// Use it once per crate.
#[macro_export]
macro_rules! export_fmi2 {
    (@exports $model:ty) => {
        #[doc(hidden)]
        pub mod fmi2_export {
            #![allow(non_snake_case, clippy::missing_safety_doc)]
            use super::*;
            use $crate::ffi as f;
            use $crate::types::*;
            type __M = $model;

            #[unsafe(no_mangle)]
            pub extern "C" fn fmi2GetTypesPlatform() -> *const ::core::ffi::c_char {
                f::get_types_platform()
            }
            #[unsafe(no_mangle)]
            pub extern "C" fn fmi2GetVersion() -> *const ::core::ffi::c_char {
                f::get_version()
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetDebugLogging(
                c: fmi2Component,
                loggingOn: fmi2Boolean,
                nCategories: usize,
                categories: *const fmi2String,
            ) -> fmi2Status {
                unsafe { f::set_debug_logging::<__M>(c, loggingOn, nCategories, categories) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2Instantiate(
                instanceName: fmi2String,
                fmuType: fmi2Type,
                fmuGUID: fmi2String,
                fmuResourceLocation: fmi2String,
                functions: *const fmi2CallbackFunctions,
                visible: fmi2Boolean,
                loggingOn: fmi2Boolean,
            ) -> fmi2Component {
                unsafe {
                    f::instantiate::<__M>(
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
            pub unsafe extern "C" fn fmi2FreeInstance(c: fmi2Component) {
                unsafe { f::free_instance::<__M>(c) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetupExperiment(
                c: fmi2Component,
                toleranceDefined: fmi2Boolean,
                tolerance: fmi2Real,
                startTime: fmi2Real,
                stopTimeDefined: fmi2Boolean,
                stopTime: fmi2Real,
            ) -> fmi2Status {
                unsafe {
                    f::setup_experiment::<__M>(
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
            pub unsafe extern "C" fn fmi2EnterInitializationMode(c: fmi2Component) -> fmi2Status {
                unsafe { f::enter_initialization_mode::<__M>(c) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2ExitInitializationMode(c: fmi2Component) -> fmi2Status {
                unsafe { f::exit_initialization_mode::<__M>(c) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2Terminate(c: fmi2Component) -> fmi2Status {
                unsafe { f::terminate::<__M>(c) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2Reset(c: fmi2Component) -> fmi2Status {
                unsafe { f::reset::<__M>(c) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetReal(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                nvr: usize,
                value: *mut fmi2Real,
            ) -> fmi2Status {
                unsafe { f::get_real::<__M>(c, vr, nvr, value) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetInteger(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                nvr: usize,
                value: *mut fmi2Integer,
            ) -> fmi2Status {
                unsafe { f::get_integer::<__M>(c, vr, nvr, value) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetBoolean(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                nvr: usize,
                value: *mut fmi2Boolean,
            ) -> fmi2Status {
                unsafe { f::get_boolean::<__M>(c, vr, nvr, value) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetString(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                nvr: usize,
                value: *mut fmi2String,
            ) -> fmi2Status {
                unsafe { f::get_string::<__M>(c, vr, nvr, value) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetReal(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                nvr: usize,
                value: *const fmi2Real,
            ) -> fmi2Status {
                unsafe { f::set_real::<__M>(c, vr, nvr, value) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetInteger(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                nvr: usize,
                value: *const fmi2Integer,
            ) -> fmi2Status {
                unsafe { f::set_integer::<__M>(c, vr, nvr, value) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetBoolean(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                nvr: usize,
                value: *const fmi2Boolean,
            ) -> fmi2Status {
                unsafe { f::set_boolean::<__M>(c, vr, nvr, value) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetString(
                c: fmi2Component,
                vr: *const fmi2ValueReference,
                nvr: usize,
                value: *const fmi2String,
            ) -> fmi2Status {
                unsafe { f::set_string::<__M>(c, vr, nvr, value) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetFMUstate(
                c: fmi2Component,
                FMUstate: *mut fmi2FMUstate,
            ) -> fmi2Status {
                unsafe { f::get_fmu_state::<__M>(c, FMUstate) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetFMUstate(
                c: fmi2Component,
                FMUstate: fmi2FMUstate,
            ) -> fmi2Status {
                unsafe { f::set_fmu_state::<__M>(c, FMUstate) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2FreeFMUstate(
                c: fmi2Component,
                FMUstate: *mut fmi2FMUstate,
            ) -> fmi2Status {
                unsafe { f::free_fmu_state::<__M>(c, FMUstate) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SerializedFMUstateSize(
                c: fmi2Component,
                FMUstate: fmi2FMUstate,
                size: *mut usize,
            ) -> fmi2Status {
                unsafe { f::serialized_fmu_state_size::<__M>(c, FMUstate, size) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SerializeFMUstate(
                c: fmi2Component,
                FMUstate: fmi2FMUstate,
                serializedState: *mut fmi2Byte,
                size: usize,
            ) -> fmi2Status {
                unsafe { f::serialize_fmu_state::<__M>(c, FMUstate, serializedState, size) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2DeSerializeFMUstate(
                c: fmi2Component,
                serializedState: *const fmi2Byte,
                size: usize,
                FMUstate: *mut fmi2FMUstate,
            ) -> fmi2Status {
                unsafe { f::de_serialize_fmu_state::<__M>(c, serializedState, size, FMUstate) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetDirectionalDerivative(
                c: fmi2Component,
                _vUnknown_ref: *const fmi2ValueReference,
                _nUnknown: usize,
                _vKnown_ref: *const fmi2ValueReference,
                _nKnown: usize,
                _dvKnown: *const fmi2Real,
                _dvUnknown: *mut fmi2Real,
            ) -> fmi2Status {
                unsafe { f::get_directional_derivative::<__M>(c) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2SetRealInputDerivatives(
                c: fmi2Component,
                _vr: *const fmi2ValueReference,
                _nvr: usize,
                _order: *const fmi2Integer,
                _value: *const fmi2Real,
            ) -> fmi2Status {
                unsafe { f::set_real_input_derivatives::<__M>(c) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetRealOutputDerivatives(
                c: fmi2Component,
                _vr: *const fmi2ValueReference,
                _nvr: usize,
                _order: *const fmi2Integer,
                _value: *mut fmi2Real,
            ) -> fmi2Status {
                unsafe { f::get_real_output_derivatives::<__M>(c) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2DoStep(
                c: fmi2Component,
                currentCommunicationPoint: fmi2Real,
                communicationStepSize: fmi2Real,
                noSetFMUStatePriorToCurrentPoint: fmi2Boolean,
            ) -> fmi2Status {
                unsafe {
                    f::do_step::<__M>(
                        c,
                        currentCommunicationPoint,
                        communicationStepSize,
                        noSetFMUStatePriorToCurrentPoint,
                    )
                }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2CancelStep(c: fmi2Component) -> fmi2Status {
                unsafe { f::cancel_step::<__M>(c) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetStatus(
                c: fmi2Component,
                s: fmi2StatusKind,
                value: *mut fmi2Status,
            ) -> fmi2Status {
                unsafe { f::get_status::<__M>(c, s, value) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetRealStatus(
                c: fmi2Component,
                s: fmi2StatusKind,
                value: *mut fmi2Real,
            ) -> fmi2Status {
                unsafe { f::get_real_status::<__M>(c, s, value) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetIntegerStatus(
                c: fmi2Component,
                s: fmi2StatusKind,
                value: *mut fmi2Integer,
            ) -> fmi2Status {
                unsafe { f::get_integer_status::<__M>(c, s, value) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetBooleanStatus(
                c: fmi2Component,
                s: fmi2StatusKind,
                value: *mut fmi2Boolean,
            ) -> fmi2Status {
                unsafe { f::get_boolean_status::<__M>(c, s, value) }
            }
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2GetStringStatus(
                c: fmi2Component,
                s: fmi2StatusKind,
                value: *mut fmi2String,
            ) -> fmi2Status {
                unsafe { f::get_string_status::<__M>(c, s, value) }
            }
            /// Non-standard: the model's text artefacts (see `fmi_core::frame::text_kind`).
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn fmi2rs_get_text(
                kind: ::core::ffi::c_int,
                buf: *mut ::core::ffi::c_char,
                size: usize,
            ) -> usize {
                unsafe { f::get_text::<__M>(kind, buf, size) }
            }

        }
    };
    ($model:ty) => {
        $crate::export_fmi2!(@exports $model);
        #[cfg(test)]
        mod fmi2_export_tests {
            #[allow(unused_imports)]
            use super::*;
            #[test]
            fn model_description_is_valid() {
                if let Err(e) = $crate::model_description::<$model>() {
                    panic!("{e}");
                }
            }
        }
    };
    // A model whose interface is built from its resources at instantiation (a generic FMU):
    // no build-time modelDescription.xml to check, and the text export answers nothing.
    ($model:ty, interface_at_instantiation) => {
        $crate::export_fmi2!(@exports $model);
    };
}

/// Names of the functions [`export_fmi2!`](crate::export_fmi2) defines (the 25 common and 9
/// Co-Simulation functions of FMI 2.0), for tests that check a binary's symbol table.
pub const EXPORTED_FUNCTIONS: [&str; 34] = [
    "fmi2GetTypesPlatform",
    "fmi2GetVersion",
    "fmi2SetDebugLogging",
    "fmi2Instantiate",
    "fmi2FreeInstance",
    "fmi2SetupExperiment",
    "fmi2EnterInitializationMode",
    "fmi2ExitInitializationMode",
    "fmi2Terminate",
    "fmi2Reset",
    "fmi2GetReal",
    "fmi2GetInteger",
    "fmi2GetBoolean",
    "fmi2GetString",
    "fmi2SetReal",
    "fmi2SetInteger",
    "fmi2SetBoolean",
    "fmi2SetString",
    "fmi2GetFMUstate",
    "fmi2SetFMUstate",
    "fmi2FreeFMUstate",
    "fmi2SerializedFMUstateSize",
    "fmi2SerializeFMUstate",
    "fmi2DeSerializeFMUstate",
    "fmi2GetDirectionalDerivative",
    "fmi2SetRealInputDerivatives",
    "fmi2GetRealOutputDerivatives",
    "fmi2DoStep",
    "fmi2CancelStep",
    "fmi2GetStatus",
    "fmi2GetRealStatus",
    "fmi2GetIntegerStatus",
    "fmi2GetBooleanStatus",
    "fmi2GetStringStatus",
];
