//! The FMI 3.0 C types, written by hand from `fmi3PlatformTypes.h` and `fmi3FunctionTypes.h`
//! (FMI 3.0), checked against the header's values in `tests/c_types.rs`.
//!
//! As in FMI 2.0's types (`fmi2::types`), enumerations the FMU *receives* are `#[repr(transparent)]` integers (a
//! host may pass any value), and `fmi3Boolean` arrays the FMU reads are taken as bytes
//! ([`fmi3BooleanIn`]): a C `bool` holding a value other than 0 or 1 would be undefined
//! behaviour as a Rust `bool`.
#![allow(non_camel_case_types, non_snake_case, non_upper_case_globals)]

use core::ffi::{c_char, c_void};

pub type fmi3Instance = *mut c_void;
pub type fmi3InstanceEnvironment = *mut c_void;
pub type fmi3FMUState = *mut c_void;
pub type fmi3ValueReference = u32;
pub type fmi3Float32 = f32;
pub type fmi3Float64 = f64;
pub type fmi3Int8 = i8;
pub type fmi3UInt8 = u8;
pub type fmi3Int16 = i16;
pub type fmi3UInt16 = u16;
pub type fmi3Int32 = i32;
pub type fmi3UInt32 = u32;
pub type fmi3Int64 = i64;
pub type fmi3UInt64 = u64;
/// C `bool`, as the FMU writes it.
pub type fmi3Boolean = bool;
/// C `bool` as the FMU reads it from the host: one byte, any value.
pub type fmi3BooleanIn = u8;
pub type fmi3Char = c_char;
pub type fmi3String = *const fmi3Char;
pub type fmi3Byte = u8;
pub type fmi3Binary = *const fmi3Byte;
pub type fmi3Clock = bool;

pub const fmi3True: fmi3Boolean = true;
pub const fmi3False: fmi3Boolean = false;

/// `fmi3Version` of `fmi3Functions.h`.
pub const fmi3Version: &core::ffi::CStr = c"3.0";

/// Return status of every FMI 3.0 function (values as `fmi2Status` 0..=4).
#[repr(C)]
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub enum fmi3Status {
    OK = 0,
    Warning = 1,
    Discard = 2,
    Error = 3,
    Fatal = 4,
}

/// `fmi3DependencyKind`.
#[repr(transparent)]
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub struct fmi3DependencyKind(pub core::ffi::c_int);

impl fmi3DependencyKind {
    pub const Independent: Self = Self(0);
    pub const Constant: Self = Self(1);
    pub const Fixed: Self = Self(2);
    pub const Tunable: Self = Self(3);
    pub const Discrete: Self = Self(4);
    pub const Dependent: Self = Self(5);
}

/// `fmi3IntervalQualifier`.
#[repr(transparent)]
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub struct fmi3IntervalQualifier(pub core::ffi::c_int);

impl fmi3IntervalQualifier {
    pub const IntervalNotYetKnown: Self = Self(0);
    pub const IntervalUnchanged: Self = Self(1);
    pub const IntervalChanged: Self = Self(2);
}

/// `fmi3LogMessageCallback`: not variadic, no instance name, the status as a C enum (an
/// `int`); NULL is legal (the instance then logs nothing).
pub type fmi3LogMessageCallback = unsafe extern "C" fn(
    instanceEnvironment: fmi3InstanceEnvironment,
    status: core::ffi::c_int,
    category: fmi3String,
    message: fmi3String,
);

pub type fmi3ClockUpdateCallback =
    unsafe extern "C" fn(instanceEnvironment: fmi3InstanceEnvironment);

pub type fmi3IntermediateUpdateCallback = unsafe extern "C" fn(
    instanceEnvironment: fmi3InstanceEnvironment,
    intermediateUpdateTime: fmi3Float64,
    intermediateVariableSetRequested: fmi3Boolean,
    intermediateVariableGetAllowed: fmi3Boolean,
    intermediateStepFinished: fmi3Boolean,
    canReturnEarly: fmi3Boolean,
    earlyReturnRequested: *mut fmi3Boolean,
    earlyReturnTime: *mut fmi3Float64,
);

pub type fmi3LockPreemptionCallback = unsafe extern "C" fn();
pub type fmi3UnlockPreemptionCallback = unsafe extern "C" fn();
