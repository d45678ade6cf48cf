//! The FMI 2.0 functions, generic over the model: each turns its C arguments into a call of the
//! shared core (`fmi_core::frame` and the instance `Instance<M, Fmi2>`) and its status into an
//! `fmi2Status`. [`crate::export_fmi2!`] emits one `#[unsafe(no_mangle)] extern "C"` wrapper
//! per function that only forwards here.
//!
//! What is FMI 2.0 here: the argument lists, the `fmi2Boolean` ints, `fmuResourceLocation` as
//! a `file:` URI, the variadic logger ([`emit`]), `fmi2SetupExperiment` apart from
//! `fmi2EnterInitializationMode`, the status queries, and the functions this FMU does not
//! support (each a logged `fmi2Error`).

use crate::Fmi2;
use crate::types::*;
use core::ffi::{CStr, c_char, c_void};
use fmi_core::frame::{self, arg, c_str, instantiate_failed, slice, slice_mut};
use fmi_core::instance::{CallResult, Fail, Instance, mask};
use fmi_core::logging::{Log, Sink};
use fmi_core::{CoSimModel, InstantiationInfo, Status};
use std::panic::{AssertUnwindSafe, catch_unwind};

/// The core's status as FMI 2.0's (the same values).
#[inline(always)]
pub fn status(s: Status) -> fmi2Status {
    match s {
        Status::OK => fmi2Status::OK,
        Status::Warning => fmi2Status::Warning,
        Status::Discard => fmi2Status::Discard,
        Status::Error => fmi2Status::Error,
        Status::Fatal => fmi2Status::Fatal,
    }
}

/// The core's frame for an FMI 2.0 instance.
///
/// # Safety
/// As `fmi_core::frame::call`.
#[inline(always)]
unsafe fn call<M: CoSimModel>(
    c: fmi2Component,
    fname: &'static str,
    allowed: u16,
    body: impl FnOnce(&mut Instance<M, Fmi2>) -> CallResult,
) -> fmi2Status {
    status(unsafe { frame::call::<M, Fmi2>(c, fname, allowed, body) })
}

/// How the core's logger calls the host's `fmi2CallbackLogger`: always with the format `"%s"`
/// and the message as the one variadic argument, so a `%` in a message is never interpreted.
///
/// # Safety
/// `callback` is an `fmi2CallbackLogger` (what [`instantiate`] gives the sink).
unsafe fn emit(
    callback: *const (),
    env: *mut c_void,
    instance_name: &CStr,
    status_: Status,
    category: &CStr,
    message: &CStr,
) {
    // SAFETY: per the contract, `callback` is the host's fmi2CallbackLogger.
    let logger: fmi2CallbackLogger = unsafe { core::mem::transmute(callback) };
    // SAFETY: "%s" consumes exactly one `char*`, a NUL-terminated string alive for the call.
    unsafe {
        logger(
            env,
            instance_name.as_ptr(),
            status(status_),
            category.as_ptr(),
            c"%s".as_ptr(),
            message.as_ptr(),
        )
    };
}

// ---- functions without an instance -------------------------------------------------------

pub fn get_types_platform() -> *const c_char {
    fmi2TypesPlatform.as_ptr()
}

pub fn get_version() -> *const c_char {
    fmi2Version.as_ptr()
}

/// `fmi2Instantiate`: NULL on any error, logged through `functions->logger` when there is one.
///
/// # Safety
/// Pointer arguments must be NULL or valid per FMI 2.0.
#[allow(clippy::too_many_arguments)]
pub unsafe fn instantiate<M: CoSimModel>(
    instance_name: fmi2String,
    fmu_type: fmi2Type,
    fmu_guid: fmi2String,
    resource_location: fmi2String,
    functions: *const fmi2CallbackFunctions,
    visible: fmi2Boolean,
    logging_on: fmi2Boolean,
) -> fmi2Component {
    if functions.is_null() {
        return core::ptr::null_mut();
    }
    let r = catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: non-null, points to the host's struct; we copy it (FMI allows the host to
        // free it after the call).
        let cb = unsafe { *functions };
        let name = unsafe { c_str(instance_name, "instanceName") };
        // SAFETY: `emit` calls the pointer as the fmi2CallbackLogger it is.
        let sink = cb
            .logger
            .map(|l| unsafe { Sink::new(emit, l as *const ()) });
        let mut log = Log::new(
            sink,
            cb.componentEnvironment,
            name.as_deref().unwrap_or("?"),
            logging_on != fmi2False,
        );
        let mut fail = |msg: String| instantiate_failed(&mut log, "fmi2Instantiate", &msg);
        let name = match name {
            Ok(n) if !n.is_empty() => n,
            Ok(_) => return fail("instanceName is empty".into()),
            Err(e) => return fail(e),
        };
        if fmu_type != fmi2Type::CoSimulation {
            return fail(format!(
                "fmuType {} is not supported: this FMU implements Co-Simulation only (fmi2CoSimulation = 1)",
                fmu_type.0
            ));
        }
        let location = unsafe { c_str(resource_location, "fmuResourceLocation") }
            .ok()
            .map(str::to_owned);
        let info = InstantiationInfo {
            instance_name: name.to_owned(),
            resource_dir: location
                .as_deref()
                .and_then(fmi_core::uri::file_uri_to_path),
            resource_location: location,
            visible: visible != fmi2False,
        };
        let guid = unsafe { c_str(fmu_guid, "fmuGUID") };
        frame::create_instance::<M, Fmi2>(log, "fmi2Instantiate", "fmuGUID", guid, info)
    }));
    r.unwrap_or(core::ptr::null_mut())
}

/// # Safety
/// `c` must be NULL or a live instance of `M`.
pub unsafe fn free_instance<M: CoSimModel>(c: fmi2Component) {
    unsafe { frame::free_instance::<M, Fmi2>(c, "fmi2FreeInstance") }
}

// ---- instance functions -------------------------------------------------------------------

/// # Safety
/// FMI 2.0 pointer contract.
pub unsafe fn set_debug_logging<M: CoSimModel>(
    c: fmi2Component,
    logging_on: fmi2Boolean,
    n: usize,
    categories: *const fmi2String,
) -> fmi2Status {
    status(unsafe {
        frame::set_debug_logging::<M, Fmi2>(
            c,
            "fmi2SetDebugLogging",
            logging_on != fmi2False,
            n,
            categories,
        )
    })
}

/// # Safety
/// FMI 2.0 pointer contract.
pub unsafe fn setup_experiment<M: CoSimModel>(
    c: fmi2Component,
    tolerance_defined: fmi2Boolean,
    tolerance: fmi2Real,
    start_time: fmi2Real,
    stop_time_defined: fmi2Boolean,
    stop_time: fmi2Real,
) -> fmi2Status {
    unsafe {
        call::<M>(c, "fmi2SetupExperiment", mask::INSTANTIATED, |i| {
            i.setup_experiment(
                (tolerance_defined != fmi2False).then_some(tolerance),
                start_time,
                (stop_time_defined != fmi2False).then_some(stop_time),
            )
        })
    }
}

/// # Safety
/// FMI 2.0 pointer contract.
pub unsafe fn enter_initialization_mode<M: CoSimModel>(c: fmi2Component) -> fmi2Status {
    unsafe {
        call::<M>(c, "fmi2EnterInitializationMode", mask::INSTANTIATED, |i| {
            i.enter_initialization_mode()
        })
    }
}

/// # Safety
/// FMI 2.0 pointer contract.
pub unsafe fn exit_initialization_mode<M: CoSimModel>(c: fmi2Component) -> fmi2Status {
    status(unsafe { frame::exit_initialization_mode::<M, Fmi2>(c, "fmi2ExitInitializationMode") })
}

/// # Safety
/// FMI 2.0 pointer contract.
pub unsafe fn terminate<M: CoSimModel>(c: fmi2Component) -> fmi2Status {
    status(unsafe { frame::terminate::<M, Fmi2>(c, "fmi2Terminate") })
}

/// # Safety
/// FMI 2.0 pointer contract.
pub unsafe fn reset<M: CoSimModel>(c: fmi2Component) -> fmi2Status {
    status(unsafe { frame::reset::<M, Fmi2>(c, "fmi2Reset") })
}

macro_rules! getter {
    ($name:ident, $fname:literal, $t:ty, $method:ident) => {
        /// # Safety
        /// FMI 2.0 pointer contract.
        pub unsafe fn $name<M: CoSimModel>(
            c: fmi2Component,
            vr: *const fmi2ValueReference,
            nvr: usize,
            value: *mut $t,
        ) -> fmi2Status {
            unsafe {
                call::<M>(c, $fname, mask::GET, |i| {
                    let vrs = slice(vr, nvr, "vr")?;
                    let out = slice_mut(value, nvr, "value")?;
                    i.$method(vrs, out)
                })
            }
        }
    };
}

getter!(get_real, "fmi2GetReal", fmi2Real, get_real);
getter!(get_integer, "fmi2GetInteger", fmi2Integer, get_integer);
getter!(get_boolean, "fmi2GetBoolean", fmi2Boolean, get_boolean);
getter!(get_string, "fmi2GetString", fmi2String, get_string);

macro_rules! setter {
    ($name:ident, $fname:literal, $t:ty, $method:ident) => {
        /// # Safety
        /// FMI 2.0 pointer contract.
        pub unsafe fn $name<M: CoSimModel>(
            c: fmi2Component,
            vr: *const fmi2ValueReference,
            nvr: usize,
            value: *const $t,
        ) -> fmi2Status {
            unsafe {
                call::<M>(c, $fname, mask::SET, |i| {
                    let vrs = slice(vr, nvr, "vr")?;
                    let vals = slice(value, nvr, "value")?;
                    i.$method(vrs, vals)
                })
            }
        }
    };
}

setter!(set_real, "fmi2SetReal", fmi2Real, set_real);
setter!(set_integer, "fmi2SetInteger", fmi2Integer, set_integer);
setter!(set_boolean, "fmi2SetBoolean", fmi2Boolean, set_boolean);

/// # Safety
/// FMI 2.0 pointer contract.
pub unsafe fn set_string<M: CoSimModel>(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2String,
) -> fmi2Status {
    unsafe {
        call::<M>(c, "fmi2SetString", mask::SET, |i| {
            let vrs = slice(vr, nvr, "vr")?;
            let vals = slice(value, nvr, "value")?;
            let mut strs = Vec::with_capacity(nvr);
            for (k, &p) in vals.iter().enumerate() {
                strs.push(c_str(p, &format!("value[{k}]")).map_err(Fail::Arg)?);
            }
            i.set_string(vrs, &strs)
        })
    }
}

// ---- FMUstate --------------------------------------------------------------------------------

/// # Safety
/// FMI 2.0 pointer contract.
pub unsafe fn get_fmu_state<M: CoSimModel>(
    c: fmi2Component,
    state: *mut fmi2FMUstate,
) -> fmi2Status {
    status(unsafe { frame::get_fmu_state::<M, Fmi2>(c, "fmi2GetFMUstate", state) })
}

/// # Safety
/// FMI 2.0 pointer contract.
pub unsafe fn set_fmu_state<M: CoSimModel>(c: fmi2Component, state: fmi2FMUstate) -> fmi2Status {
    status(unsafe { frame::set_fmu_state::<M, Fmi2>(c, "fmi2SetFMUstate", state) })
}

/// # Safety
/// FMI 2.0 pointer contract.
pub unsafe fn free_fmu_state<M: CoSimModel>(
    c: fmi2Component,
    state: *mut fmi2FMUstate,
) -> fmi2Status {
    status(unsafe { frame::free_fmu_state::<M, Fmi2>(c, "fmi2FreeFMUstate", state) })
}

/// # Safety
/// FMI 2.0 pointer contract.
pub unsafe fn serialized_fmu_state_size<M: CoSimModel>(
    c: fmi2Component,
    state: fmi2FMUstate,
    size: *mut usize,
) -> fmi2Status {
    status(unsafe {
        frame::serialized_fmu_state_size::<M, Fmi2>(c, "fmi2SerializedFMUstateSize", state, size)
    })
}

/// # Safety
/// FMI 2.0 pointer contract.
pub unsafe fn serialize_fmu_state<M: CoSimModel>(
    c: fmi2Component,
    state: fmi2FMUstate,
    buf: *mut fmi2Byte,
    size: usize,
) -> fmi2Status {
    status(unsafe {
        frame::serialize_fmu_state::<M, Fmi2>(
            c,
            "fmi2SerializeFMUstate",
            "fmi2SerializedFMUstateSize",
            state,
            buf as *mut u8,
            size,
        )
    })
}

/// # Safety
/// FMI 2.0 pointer contract.
pub unsafe fn de_serialize_fmu_state<M: CoSimModel>(
    c: fmi2Component,
    buf: *const fmi2Byte,
    size: usize,
    state: *mut fmi2FMUstate,
) -> fmi2Status {
    status(unsafe {
        frame::deserialize_fmu_state::<M, Fmi2>(
            c,
            "fmi2DeSerializeFMUstate",
            buf as *const u8,
            size,
            state,
        )
    })
}

// ---- unsupported optional functions ------------------------------------------------------

/// # Safety
/// FMI 2.0 pointer contract.
pub unsafe fn get_directional_derivative<M: CoSimModel>(c: fmi2Component) -> fmi2Status {
    unsafe {
        call::<M>(c, "fmi2GetDirectionalDerivative", mask::DIRECTIONAL, |_| {
            arg("not supported: providesDirectionalDerivative=\"false\"")
        })
    }
}

/// # Safety
/// FMI 2.0 pointer contract.
pub unsafe fn set_real_input_derivatives<M: CoSimModel>(c: fmi2Component) -> fmi2Status {
    unsafe {
        call::<M>(
            c,
            "fmi2SetRealInputDerivatives",
            mask::INPUT_DERIVATIVES,
            |_| {
                arg(
                    "not supported: canInterpolateInputs=\"false\" (inputs are held constant over a step)",
                )
            },
        )
    }
}

/// # Safety
/// FMI 2.0 pointer contract.
pub unsafe fn get_real_output_derivatives<M: CoSimModel>(c: fmi2Component) -> fmi2Status {
    unsafe {
        call::<M>(
            c,
            "fmi2GetRealOutputDerivatives",
            mask::OUTPUT_DERIVATIVES,
            |_| arg("not supported: maxOutputDerivativeOrder=\"0\""),
        )
    }
}

/// # Safety
/// FMI 2.0 pointer contract.
pub unsafe fn cancel_step<M: CoSimModel>(c: fmi2Component) -> fmi2Status {
    unsafe {
        call::<M>(c, "fmi2CancelStep", mask::NOT_FATAL, |i| {
            Err(Fail::Arg(format!(
                "Illegal call sequence (the instance is in state {}): fmi2CancelStep is only allowed while a step is pending, and fmi2DoStep never returns fmi2Pending (canRunAsynchronuously=\"false\")",
                i.state_name()
            )))
        })
    }
}

// ---- stepping and status -------------------------------------------------------------------

/// # Safety
/// FMI 2.0 pointer contract.
pub unsafe fn do_step<M: CoSimModel>(
    c: fmi2Component,
    current_communication_point: fmi2Real,
    communication_step_size: fmi2Real,
    _no_set_fmu_state_prior_to_current_point: fmi2Boolean,
) -> fmi2Status {
    unsafe {
        call::<M>(c, "fmi2DoStep", mask::STEP_COMPLETE, |i| {
            i.do_step(current_communication_point, communication_step_size)
        })
    }
}

fn status_kind(kind: fmi2StatusKind) -> Result<&'static str, Fail> {
    Ok(match kind {
        fmi2StatusKind::DoStepStatus => "fmi2DoStepStatus",
        fmi2StatusKind::PendingStatus => "fmi2PendingStatus",
        fmi2StatusKind::LastSuccessfulTime => "fmi2LastSuccessfulTime",
        fmi2StatusKind::Terminated => "fmi2Terminated",
        other => return Err(Fail::Arg(format!("unknown fmi2StatusKind {}", other.0))),
    })
}

fn not_available(kind: &str, value_type: &str) -> CallResult {
    Err(Fail::Discard(format!(
        "{kind} is not available as {value_type}: only fmi2GetRealStatus(fmi2LastSuccessfulTime) and fmi2GetBooleanStatus(fmi2Terminated) are (fmi2DoStep is synchronous and never returns fmi2Pending)"
    )))
}

unsafe fn status_call<M: CoSimModel, T>(
    c: fmi2Component,
    fname: &'static str,
    kind: fmi2StatusKind,
    value: *mut T,
    value_type: &'static str,
    f: impl FnOnce(&Instance<M, Fmi2>, fmi2StatusKind) -> Option<T>,
) -> fmi2Status {
    unsafe {
        call::<M>(c, fname, mask::STATUS, |i| {
            let kname = status_kind(kind)?;
            if value.is_null() {
                return arg("value is NULL");
            }
            match f(i, kind) {
                Some(v) => {
                    *value = v;
                    Ok(Status::OK)
                }
                None => not_available(kname, value_type),
            }
        })
    }
}

/// # Safety
/// FMI 2.0 pointer contract.
pub unsafe fn get_status<M: CoSimModel>(
    c: fmi2Component,
    kind: fmi2StatusKind,
    value: *mut fmi2Status,
) -> fmi2Status {
    unsafe { status_call::<M, _>(c, "fmi2GetStatus", kind, value, "fmi2Status", |_, _| None) }
}

/// # Safety
/// FMI 2.0 pointer contract.
pub unsafe fn get_real_status<M: CoSimModel>(
    c: fmi2Component,
    kind: fmi2StatusKind,
    value: *mut fmi2Real,
) -> fmi2Status {
    unsafe {
        status_call::<M, _>(c, "fmi2GetRealStatus", kind, value, "fmi2Real", |i, k| {
            (k == fmi2StatusKind::LastSuccessfulTime).then(|| i.last_successful_time())
        })
    }
}

/// # Safety
/// FMI 2.0 pointer contract.
pub unsafe fn get_integer_status<M: CoSimModel>(
    c: fmi2Component,
    kind: fmi2StatusKind,
    value: *mut fmi2Integer,
) -> fmi2Status {
    unsafe {
        status_call::<M, _>(
            c,
            "fmi2GetIntegerStatus",
            kind,
            value,
            "fmi2Integer",
            |_, _| None,
        )
    }
}

/// # Safety
/// FMI 2.0 pointer contract.
pub unsafe fn get_boolean_status<M: CoSimModel>(
    c: fmi2Component,
    kind: fmi2StatusKind,
    value: *mut fmi2Boolean,
) -> fmi2Status {
    unsafe {
        status_call::<M, _>(
            c,
            "fmi2GetBooleanStatus",
            kind,
            value,
            "fmi2Boolean",
            |i, k| {
                (k == fmi2StatusKind::Terminated).then(|| i.terminate_requested() as fmi2Boolean)
            },
        )
    }
}

/// # Safety
/// FMI 2.0 pointer contract.
pub unsafe fn get_string_status<M: CoSimModel>(
    c: fmi2Component,
    kind: fmi2StatusKind,
    value: *mut fmi2String,
) -> fmi2Status {
    unsafe {
        status_call::<M, _>(
            c,
            "fmi2GetStringStatus",
            kind,
            value,
            "fmi2String",
            |_, _| None,
        )
    }
}

// ---- build-time introspection ------------------------------------------------------------

/// What `fmi2rs_get_text` returns, by kind (the core's kinds).
pub use fmi_core::frame::text_kind;

/// The text artefacts of the model, computed from its build-time interface (the
/// modelDescription.xml is FMI 2.0's).
pub fn text<M: CoSimModel>(kind: i32) -> Result<String, String> {
    frame::text::<M>(kind, |i| {
        crate::xml::model_description(i.info(), i.variables()).map_err(|e| e.to_string())
    })
}

/// `fmi2rs_get_text(kind, buf, size) -> size_t`: copy a NUL-terminated text into `buf` if
/// `size` is large enough, and return the size it needs (including the NUL); 0 on error.
///
/// # Safety
/// `buf` must be NULL or point to `size` writable bytes.
pub unsafe fn get_text<M: CoSimModel>(kind: i32, buf: *mut c_char, size: usize) -> usize {
    unsafe { frame::get_text(|k| text::<M>(k), kind, buf, size) }
}
