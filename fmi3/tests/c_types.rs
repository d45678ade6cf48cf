//! The hand-written FMI 3.0 C types against the values of `fmi3PlatformTypes.h` and
//! `fmi3FunctionTypes.h` (FMI 3.0), and the exported function names against the list of
//! `fmi3Functions.h`.

use core::mem::size_of;
use fmi3::types::*;

#[test]
fn enum_values_match_the_header() {
    // typedef enum { fmi3OK, fmi3Warning, fmi3Discard, fmi3Error, fmi3Fatal } fmi3Status;
    assert_eq!(fmi3Status::OK as i32, 0);
    assert_eq!(fmi3Status::Warning as i32, 1);
    assert_eq!(fmi3Status::Discard as i32, 2);
    assert_eq!(fmi3Status::Error as i32, 3);
    assert_eq!(fmi3Status::Fatal as i32, 4);
    // fmi3Independent, fmi3Constant, fmi3Fixed, fmi3Tunable, fmi3Discrete, fmi3Dependent
    assert_eq!(fmi3DependencyKind::Independent.0, 0);
    assert_eq!(fmi3DependencyKind::Constant.0, 1);
    assert_eq!(fmi3DependencyKind::Fixed.0, 2);
    assert_eq!(fmi3DependencyKind::Tunable.0, 3);
    assert_eq!(fmi3DependencyKind::Discrete.0, 4);
    assert_eq!(fmi3DependencyKind::Dependent.0, 5);
    // fmi3IntervalNotYetKnown, fmi3IntervalUnchanged, fmi3IntervalChanged
    assert_eq!(fmi3IntervalQualifier::IntervalNotYetKnown.0, 0);
    assert_eq!(fmi3IntervalQualifier::IntervalUnchanged.0, 1);
    assert_eq!(fmi3IntervalQualifier::IntervalChanged.0, 2);
    // #define fmi3True true / fmi3False false; #define fmi3Version "3.0"
    const { assert!(fmi3True && !fmi3False) };
    assert_eq!(fmi3Version.to_str().unwrap(), "3.0");
}

#[test]
fn the_core_status_maps_to_the_same_fmi3_value() {
    use fmi_core::Status as S;
    for s in [S::OK, S::Warning, S::Discard, S::Error, S::Fatal] {
        assert_eq!(fmi3::ffi::status(s) as i32, s as i32);
    }
}

#[test]
fn scalar_types_match_the_header() {
    assert_eq!(size_of::<fmi3Status>(), size_of::<core::ffi::c_int>());
    assert_eq!(size_of::<fmi3ValueReference>(), 4); // uint32_t
    assert_eq!(size_of::<fmi3Float32>(), 4);
    assert_eq!(size_of::<fmi3Float64>(), 8);
    assert_eq!(size_of::<fmi3Int8>(), 1);
    assert_eq!(size_of::<fmi3UInt8>(), 1);
    assert_eq!(size_of::<fmi3Int16>(), 2);
    assert_eq!(size_of::<fmi3UInt16>(), 2);
    assert_eq!(size_of::<fmi3Int32>(), 4);
    assert_eq!(size_of::<fmi3UInt32>(), 4);
    assert_eq!(size_of::<fmi3Int64>(), 8);
    assert_eq!(size_of::<fmi3UInt64>(), 8);
    assert_eq!(size_of::<fmi3Boolean>(), 1); // C99 bool
    assert_eq!(size_of::<fmi3BooleanIn>(), 1);
    assert_eq!(size_of::<fmi3Clock>(), 1);
    assert_eq!(size_of::<fmi3Byte>(), 1);
    assert_eq!(size_of::<fmi3String>(), size_of::<*const u8>());
    assert_eq!(size_of::<fmi3DependencyKind>(), 4);
    assert_eq!(size_of::<fmi3IntervalQualifier>(), 4);
    // Function pointers are nullable through Option at the size of a pointer.
    assert_eq!(
        size_of::<Option<fmi3LogMessageCallback>>(),
        size_of::<*const u8>()
    );
    assert_eq!(
        size_of::<Option<fmi3IntermediateUpdateCallback>>(),
        size_of::<*const u8>()
    );
}

/// Every `fmi3XXXTYPE` of `fmi3FunctionTypes.h`, as `fmi3Functions.h` declares them.
const HEADER_FUNCTIONS: [&str; 75] = [
    "fmi3ActivateModelPartition",
    "fmi3CompletedIntegratorStep",
    "fmi3DeserializeFMUState",
    "fmi3DoStep",
    "fmi3EnterConfigurationMode",
    "fmi3EnterContinuousTimeMode",
    "fmi3EnterEventMode",
    "fmi3EnterInitializationMode",
    "fmi3EnterStepMode",
    "fmi3EvaluateDiscreteStates",
    "fmi3ExitConfigurationMode",
    "fmi3ExitInitializationMode",
    "fmi3FreeFMUState",
    "fmi3FreeInstance",
    "fmi3GetAdjointDerivative",
    "fmi3GetBinary",
    "fmi3GetBoolean",
    "fmi3GetClock",
    "fmi3GetContinuousStateDerivatives",
    "fmi3GetContinuousStates",
    "fmi3GetDirectionalDerivative",
    "fmi3GetEventIndicators",
    "fmi3GetFMUState",
    "fmi3GetFloat32",
    "fmi3GetFloat64",
    "fmi3GetInt16",
    "fmi3GetInt32",
    "fmi3GetInt64",
    "fmi3GetInt8",
    "fmi3GetIntervalDecimal",
    "fmi3GetIntervalFraction",
    "fmi3GetNominalsOfContinuousStates",
    "fmi3GetNumberOfContinuousStates",
    "fmi3GetNumberOfEventIndicators",
    "fmi3GetNumberOfVariableDependencies",
    "fmi3GetOutputDerivatives",
    "fmi3GetShiftDecimal",
    "fmi3GetShiftFraction",
    "fmi3GetString",
    "fmi3GetUInt16",
    "fmi3GetUInt32",
    "fmi3GetUInt64",
    "fmi3GetUInt8",
    "fmi3GetVariableDependencies",
    "fmi3GetVersion",
    "fmi3InstantiateCoSimulation",
    "fmi3InstantiateModelExchange",
    "fmi3InstantiateScheduledExecution",
    "fmi3Reset",
    "fmi3SerializeFMUState",
    "fmi3SerializedFMUStateSize",
    "fmi3SetBinary",
    "fmi3SetBoolean",
    "fmi3SetClock",
    "fmi3SetContinuousStates",
    "fmi3SetDebugLogging",
    "fmi3SetFMUState",
    "fmi3SetFloat32",
    "fmi3SetFloat64",
    "fmi3SetInt16",
    "fmi3SetInt32",
    "fmi3SetInt64",
    "fmi3SetInt8",
    "fmi3SetIntervalDecimal",
    "fmi3SetIntervalFraction",
    "fmi3SetShiftDecimal",
    "fmi3SetShiftFraction",
    "fmi3SetString",
    "fmi3SetTime",
    "fmi3SetUInt16",
    "fmi3SetUInt32",
    "fmi3SetUInt64",
    "fmi3SetUInt8",
    "fmi3Terminate",
    "fmi3UpdateDiscreteStates",
];

#[test]
fn the_macro_exports_exactly_the_header_functions() {
    let mut ours = fmi3::export::EXPORTED_FUNCTIONS.to_vec();
    ours.sort_unstable();
    let mut header = HEADER_FUNCTIONS.to_vec();
    header.sort_unstable();
    assert_eq!(ours, header);
}
