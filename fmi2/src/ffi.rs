//! The bodies of the exported FMI functions, generic over the model. [`crate::export_fmi2!`]
//! emits one `#[unsafe(no_mangle)] extern "C"` wrapper per function that only forwards here.
//!
//! Every function: runs entirely inside `catch_unwind` (a panic → `fmi2Fatal`, logged, the
//! instance marked *fatal*); checks the component pointer, then the state mask ("fmi2XXX:
//! Illegal call sequence"), then every pointer and array argument, before touching anything.

use crate::guid;
use crate::instance::{
    CallResult, Fail, FmuStateBox, Instance, MachineState, STATE_TAG, Version, is_ours, mask,
};
use crate::logging::{Category, Log};
use crate::model::{CoSimModel, InstantiationInfo};
use crate::table;
use crate::types::*;
use core::ffi::{CStr, c_char};
use std::any::Any;
use std::panic::{AssertUnwindSafe, catch_unwind};

fn panic_message(p: &(dyn Any + Send)) -> &str {
    if let Some(s) = p.downcast_ref::<&'static str>() {
        s
    } else if let Some(s) = p.downcast_ref::<String>() {
        s.as_str()
    } else {
        "(non-string panic payload)"
    }
}

/// The common frame of every instance function.
///
/// # Safety
/// `c` must be NULL or a live component returned by `fmi2Instantiate` of an FMU built with this
/// layer (this one's or another's: a foreign one is refused by its header, see
/// `instance::InstanceHeader`).
unsafe fn call<M: CoSimModel>(
    c: fmi2Component,
    fname: &'static str,
    allowed: u16,
    body: impl FnOnce(&mut Instance<M>) -> CallResult,
) -> fmi2Status {
    unsafe { call_in::<M>(c, Version::Fmi2, fname, allowed, body) }
}

/// [`call`] for an instance created through the API of `version`: the frame both the FMI 2.0
/// and the FMI 3.0 exports run in (panic boundary, header check, state mask, call trace,
/// error report). The status is FMI 2.0's enum; fmi3Status has the same values 0..=4.
///
/// # Safety
/// As [`call`].
#[doc(hidden)]
pub unsafe fn call_in<M: CoSimModel>(
    c: *mut core::ffi::c_void,
    version: Version,
    fname: &'static str,
    allowed: u16,
    body: impl FnOnce(&mut Instance<M>) -> CallResult,
) -> fmi2Status {
    let p = c as *mut Instance<M>;
    let r = catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: per the function contract; only the header is read before the check.
        if !unsafe { is_ours(p, version) } {
            return fmi2Status::Error;
        }
        // SAFETY: a live instance of this binary, so of `M`.
        let inst = unsafe { &mut *p };
        if allowed & inst.state.bit() == 0 {
            inst.log.log(
                fmi2Status::Error,
                Category::StatusError,
                format_args!(
                    "{fname}: Illegal call sequence (the instance is in state {})",
                    inst.state_name()
                ),
            );
            return fmi2Status::Error;
        }
        if inst.log.enabled(Category::Calls) {
            inst.log
                .log(fmi2Status::OK, Category::Calls, format_args!("{fname}"));
        }
        match body(inst) {
            Ok(s) => s,
            Err(f) => report(inst, fname, f),
        }
    }));
    match r {
        Ok(s) => s,
        Err(payload) => {
            let msg = panic_message(payload.as_ref()).to_owned();
            let _ = catch_unwind(AssertUnwindSafe(|| {
                // SAFETY: as above; the instance's fields are all valid even after a panic
                // (no invariant spans a panic point except the model's own data).
                if unsafe { is_ours(p, version) }
                    && let Some(inst) = unsafe { p.as_mut() }
                {
                    inst.state = MachineState::Fatal;
                    inst.log.log(
                        fmi2Status::Fatal,
                        Category::StatusFatal,
                        format_args!("{fname}: panic in the model: {msg}"),
                    );
                }
            }));
            fmi2Status::Fatal
        }
    }
}

fn report<M: CoSimModel>(inst: &mut Instance<M>, fname: &str, f: Fail) -> fmi2Status {
    match f {
        Fail::Arg(m) => {
            inst.log.log(
                fmi2Status::Error,
                Category::StatusError,
                format_args!("{fname}: {m}"),
            );
            fmi2Status::Error
        }
        Fail::Failed(m) => {
            inst.state = MachineState::Error;
            inst.log.log(
                fmi2Status::Error,
                Category::StatusError,
                format_args!("{fname}: {m} (the instance is now in state error)"),
            );
            fmi2Status::Error
        }
        Fail::Fatal(m) => {
            inst.state = MachineState::Fatal;
            inst.log.log(
                fmi2Status::Fatal,
                Category::StatusFatal,
                format_args!("{fname}: {m}"),
            );
            fmi2Status::Fatal
        }
        Fail::Discard(m) => {
            inst.log.log(
                fmi2Status::Discard,
                Category::StatusDiscard,
                format_args!("{fname}: {m}"),
            );
            fmi2Status::Discard
        }
    }
}

/// An argument error (`Err(Fail::Arg)`).
#[doc(hidden)]
pub fn arg<T>(msg: &str) -> Result<T, Fail> {
    Err(Fail::Arg(msg.to_owned()))
}

/// `(vr, nvr)` → slice; NULL is accepted only with `nvr == 0`.
///
/// # Safety
/// `p` must be NULL or point to `n` elements (the FMI contract).
#[doc(hidden)]
pub unsafe fn slice<'a, T>(p: *const T, n: usize, what: &str) -> Result<&'a [T], Fail> {
    if n == 0 {
        return Ok(&[]);
    }
    if p.is_null() {
        return Err(Fail::Arg(format!("{what} is NULL but nvr = {n}")));
    }
    // SAFETY: the host promises `n` elements (FMI contract).
    Ok(unsafe { core::slice::from_raw_parts(p, n) })
}

/// [`slice`], writable.
///
/// # Safety
/// As [`slice`].
#[doc(hidden)]
pub unsafe fn slice_mut<'a, T>(p: *mut T, n: usize, what: &str) -> Result<&'a mut [T], Fail> {
    if n == 0 {
        return Ok(&mut []);
    }
    if p.is_null() {
        return Err(Fail::Arg(format!("{what} is NULL but nvr = {n}")));
    }
    // SAFETY: as above.
    Ok(unsafe { core::slice::from_raw_parts_mut(p, n) })
}

/// A host string as `&str` (NULL and non-UTF-8 are errors naming `what`).
///
/// # Safety
/// `p` must be NULL or a NUL-terminated string.
#[doc(hidden)]
pub unsafe fn c_str<'a>(p: fmi2String, what: &str) -> Result<&'a str, String> {
    if p.is_null() {
        return Err(format!("{what} is NULL"));
    }
    // SAFETY: the host passes NUL-terminated strings.
    unsafe { CStr::from_ptr(p) }
        .to_str()
        .map_err(|_| format!("{what} is not valid UTF-8"))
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
        let mut log = Log::new(
            cb.logger,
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
            resource_dir: location.as_deref().and_then(crate::uri::file_uri_to_path),
            resource_location: location,
            visible: visible != fmi2False,
        };
        let guid = unsafe { c_str(fmu_guid, "fmuGUID") };
        create_instance::<M>(Version::Fmi2, log, "fmi2Instantiate", "fmuGUID", guid, info)
    }));
    r.unwrap_or(core::ptr::null_mut())
}

/// Log why an instantiation failed; the NULL instance to return.
#[doc(hidden)]
pub fn instantiate_failed(log: &mut Log, fname: &str, msg: &str) -> *mut core::ffi::c_void {
    log.log(
        fmi2Status::Error,
        Category::StatusError,
        format_args!("{fname}: {msg}"),
    );
    core::ptr::null_mut()
}

/// The part of instantiation both standards share, after their own argument checks: the
/// table, the GUID / instantiation token (`token`, named `token_name` in messages), the model,
/// the instance. NULL (logged) on any failure. Runs inside the caller's `catch_unwind`.
#[doc(hidden)]
pub fn create_instance<M: CoSimModel>(
    version: Version,
    mut log: Log,
    fname: &str,
    token_name: &str,
    token: Result<&str, String>,
    info: InstantiationInfo,
) -> *mut core::ffi::c_void {
    if let Err(e) = table::validate(M::VARIABLES) {
        return instantiate_failed(&mut log, fname, &e.to_string());
    }
    let g16 = guid::guid_bytes(&M::INFO, M::VARIABLES);
    let ours = guid::format_guid(&g16);
    match token {
        Ok(g) if g == ours => {}
        Ok(g) => {
            return instantiate_failed(
                &mut log,
                fname,
                &format!(
                    "{token_name} \"{g}\" does not match this binary's {what} \"{ours}\" (modelDescription.xml and binary differ)",
                    what = match version {
                        Version::Fmi2 => "GUID",
                        Version::Fmi3 => "instantiationToken",
                    }
                ),
            );
        }
        Err(e) => return instantiate_failed(&mut log, fname, &e),
    }
    let model = match M::new(&info) {
        Ok(m) => m,
        Err(e) => {
            return instantiate_failed(
                &mut log,
                fname,
                &format!("the model could not be created: {e}"),
            );
        }
    };
    if log.enabled(Category::Calls) {
        log.log(
            fmi2Status::OK,
            Category::Calls,
            format_args!("{fname}: {token_name} {ours}"),
        );
    }
    Box::into_raw(Box::new(Instance::new(model, log, info, g16, version))) as *mut _
}

/// # Safety
/// `c` must be NULL or a live instance of `M`.
pub unsafe fn free_instance<M: CoSimModel>(c: fmi2Component) {
    unsafe { free_instance_in::<M>(c, Version::Fmi2, "fmi2FreeInstance") }
}

/// [`free_instance`] for an instance of `version`.
///
/// # Safety
/// As [`free_instance`].
#[doc(hidden)]
pub unsafe fn free_instance_in<M: CoSimModel>(
    c: *mut core::ffi::c_void,
    version: Version,
    fname: &str,
) {
    let p = c as *mut Instance<M>;
    let _ = catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: per contract; only the header is read before the check.
        if !unsafe { is_ours(p, version) } {
            return;
        }
        // SAFETY: a live instance of this binary.
        let inst = unsafe { &mut *p };
        if inst.log.enabled(Category::Calls) {
            inst.log
                .log(fmi2Status::OK, Category::Calls, format_args!("{fname}"));
        }
        inst.release();
        // SAFETY: created by Box::into_raw in instantiate. `release` clears the magic, but a
        // second free reads freed memory: undefined behaviour in the master, not defended
        // (docs/reliability.md, "The line").
        drop(unsafe { Box::from_raw(p) });
    }));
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
    unsafe {
        set_debug_logging_in::<M>(
            c,
            Version::Fmi2,
            "fmi2SetDebugLogging",
            logging_on,
            n,
            categories,
        )
    }
}

/// [`set_debug_logging`] for an instance of `version`, reported as `fname` (shared with `fmi3`).
///
/// # Safety
/// The pointer contract of the standard.
#[doc(hidden)]
pub unsafe fn set_debug_logging_in<M: CoSimModel>(
    c: *mut core::ffi::c_void,
    version: Version,
    fname: &'static str,
    logging_on: fmi2Boolean,
    n: usize,
    categories: *const fmi2String,
) -> fmi2Status {
    unsafe {
        call_in::<M>(c, version, fname, mask::NOT_FATAL, |i| {
            let cats = slice(categories, n, "categories")?;
            let mut names = Vec::with_capacity(n);
            for &p in cats {
                names.push(c_str(p, "a category").map_err(Fail::Arg)?);
            }
            i.set_debug_logging(logging_on != fmi2False, &names)
        })
    }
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
    unsafe { exit_initialization_mode_in::<M>(c, Version::Fmi2, "fmi2ExitInitializationMode") }
}

/// [`exit_initialization_mode`] for an instance of `version`, reported as `fname` (shared with `fmi3`).
///
/// # Safety
/// The pointer contract of the standard.
#[doc(hidden)]
pub unsafe fn exit_initialization_mode_in<M: CoSimModel>(
    c: *mut core::ffi::c_void,
    version: Version,
    fname: &'static str,
) -> fmi2Status {
    unsafe {
        call_in::<M>(c, version, fname, mask::INIT, |i| {
            i.exit_initialization_mode()
        })
    }
}

/// # Safety
/// FMI 2.0 pointer contract.
pub unsafe fn terminate<M: CoSimModel>(c: fmi2Component) -> fmi2Status {
    unsafe { terminate_in::<M>(c, Version::Fmi2, "fmi2Terminate") }
}

/// [`terminate`] for an instance of `version`, reported as `fname` (shared with `fmi3`).
///
/// # Safety
/// The pointer contract of the standard.
#[doc(hidden)]
pub unsafe fn terminate_in<M: CoSimModel>(
    c: *mut core::ffi::c_void,
    version: Version,
    fname: &'static str,
) -> fmi2Status {
    unsafe { call_in::<M>(c, version, fname, mask::TERMINATE, |i| i.terminate()) }
}

/// # Safety
/// FMI 2.0 pointer contract.
pub unsafe fn reset<M: CoSimModel>(c: fmi2Component) -> fmi2Status {
    unsafe { reset_in::<M>(c, Version::Fmi2, "fmi2Reset") }
}

/// [`reset`] for an instance of `version`, reported as `fname` (shared with `fmi3`).
///
/// # Safety
/// The pointer contract of the standard.
#[doc(hidden)]
pub unsafe fn reset_in<M: CoSimModel>(
    c: *mut core::ffi::c_void,
    version: Version,
    fname: &'static str,
) -> fmi2Status {
    unsafe { call_in::<M>(c, version, fname, mask::NOT_FATAL, |i| i.reset()) }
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
    unsafe { get_fmu_state_in::<M>(c, Version::Fmi2, "fmi2GetFMUstate", state) }
}

/// [`get_fmu_state`] for an instance of `version`, reported as `fname` (shared with `fmi3`).
///
/// # Safety
/// The pointer contract of the standard.
#[doc(hidden)]
pub unsafe fn get_fmu_state_in<M: CoSimModel>(
    c: *mut core::ffi::c_void,
    version: Version,
    fname: &'static str,
    state: *mut fmi2FMUstate,
) -> fmi2Status {
    unsafe {
        call_in::<M>(c, version, fname, mask::GET_FMU_STATE, |i| {
            if state.is_null() {
                return arg("FMUstate (the pointer to the state) is NULL");
            }
            let existing = *state;
            if existing.is_null() {
                let mut bytes = Vec::new();
                i.save(&mut bytes);
                *state = i.new_state_box(bytes) as fmi2FMUstate;
            } else {
                // Overwrite a state we handed out before, reusing its buffer.
                let b = i.checked_state(existing)?;
                let mut bytes = core::mem::take(&mut (*b).bytes);
                i.save(&mut bytes);
                (*b).bytes = bytes;
            }
            Ok(fmi2Status::OK)
        })
    }
}

/// # Safety
/// FMI 2.0 pointer contract.
pub unsafe fn set_fmu_state<M: CoSimModel>(c: fmi2Component, state: fmi2FMUstate) -> fmi2Status {
    unsafe { set_fmu_state_in::<M>(c, Version::Fmi2, "fmi2SetFMUstate", state) }
}

/// [`set_fmu_state`] for an instance of `version`, reported as `fname` (shared with `fmi3`).
///
/// # Safety
/// The pointer contract of the standard.
#[doc(hidden)]
pub unsafe fn set_fmu_state_in<M: CoSimModel>(
    c: *mut core::ffi::c_void,
    version: Version,
    fname: &'static str,
    state: fmi2FMUstate,
) -> fmi2Status {
    unsafe {
        call_in::<M>(c, version, fname, mask::NOT_FATAL, |i| {
            let b = i.checked_state(state)?;
            let bytes = core::mem::take(&mut (*b).bytes);
            let r = i.restore(&bytes);
            (*b).bytes = bytes;
            r
        })
    }
}

/// # Safety
/// FMI 2.0 pointer contract.
pub unsafe fn free_fmu_state<M: CoSimModel>(
    c: fmi2Component,
    state: *mut fmi2FMUstate,
) -> fmi2Status {
    unsafe { free_fmu_state_in::<M>(c, Version::Fmi2, "fmi2FreeFMUstate", state) }
}

/// [`free_fmu_state`] for an instance of `version`, reported as `fname` (shared with `fmi3`).
///
/// # Safety
/// The pointer contract of the standard.
#[doc(hidden)]
pub unsafe fn free_fmu_state_in<M: CoSimModel>(
    c: *mut core::ffi::c_void,
    version: Version,
    fname: &'static str,
    state: *mut fmi2FMUstate,
) -> fmi2Status {
    unsafe {
        call_in::<M>(c, version, fname, mask::NOT_FATAL, |i| {
            if state.is_null() {
                return arg("FMUstate (the pointer to the state) is NULL");
            }
            if (*state).is_null() {
                return Ok(fmi2Status::OK);
            }
            i.free_state_box(*state as *mut FmuStateBox)?;
            *state = core::ptr::null_mut();
            Ok(fmi2Status::OK)
        })
    }
}

/// # Safety
/// FMI 2.0 pointer contract.
pub unsafe fn serialized_fmu_state_size<M: CoSimModel>(
    c: fmi2Component,
    state: fmi2FMUstate,
    size: *mut usize,
) -> fmi2Status {
    unsafe {
        serialized_fmu_state_size_in::<M>(
            c,
            Version::Fmi2,
            "fmi2SerializedFMUstateSize",
            state,
            size,
        )
    }
}

/// [`serialized_fmu_state_size`] for an instance of `version`, reported as `fname` (shared with `fmi3`).
///
/// # Safety
/// The pointer contract of the standard.
#[doc(hidden)]
pub unsafe fn serialized_fmu_state_size_in<M: CoSimModel>(
    c: *mut core::ffi::c_void,
    version: Version,
    fname: &'static str,
    state: fmi2FMUstate,
    size: *mut usize,
) -> fmi2Status {
    unsafe {
        call_in::<M>(c, version, fname, mask::NOT_FATAL, |i| {
            let b = i.checked_state(state)?;
            if size.is_null() {
                return arg("size is NULL");
            }
            *size = (*b).bytes.len();
            Ok(fmi2Status::OK)
        })
    }
}

/// # Safety
/// FMI 2.0 pointer contract.
pub unsafe fn serialize_fmu_state<M: CoSimModel>(
    c: fmi2Component,
    state: fmi2FMUstate,
    buf: *mut fmi2Byte,
    size: usize,
) -> fmi2Status {
    unsafe {
        serialize_fmu_state_in::<M>(
            c,
            Version::Fmi2,
            "fmi2SerializeFMUstate",
            state,
            buf as *mut u8,
            size,
        )
    }
}

/// [`serialize_fmu_state`] for an instance of `version`, reported as `fname` (shared with `fmi3`).
///
/// # Safety
/// The pointer contract of the standard.
#[doc(hidden)]
pub unsafe fn serialize_fmu_state_in<M: CoSimModel>(
    c: *mut core::ffi::c_void,
    version: Version,
    fname: &'static str,
    state: fmi2FMUstate,
    buf: *mut u8,
    size: usize,
) -> fmi2Status {
    unsafe {
        call_in::<M>(c, version, fname, mask::NOT_FATAL, |i| {
            let b = i.checked_state(state)?;
            let bytes = &(*b).bytes;
            if size < bytes.len() {
                return Err(Fail::Arg(format!(
                    "buffer of {size} bytes is too small: fmi2SerializedFMUstateSize says {}",
                    bytes.len()
                )));
            }
            let out = slice_mut(buf, bytes.len(), "serializedState")?;
            out.copy_from_slice(bytes);
            Ok(fmi2Status::OK)
        })
    }
}

/// # Safety
/// FMI 2.0 pointer contract.
pub unsafe fn de_serialize_fmu_state<M: CoSimModel>(
    c: fmi2Component,
    buf: *const fmi2Byte,
    size: usize,
    state: *mut fmi2FMUstate,
) -> fmi2Status {
    unsafe {
        de_serialize_fmu_state_in::<M>(
            c,
            Version::Fmi2,
            "fmi2DeSerializeFMUstate",
            buf as *const u8,
            size,
            state,
        )
    }
}

/// [`de_serialize_fmu_state`] for an instance of `version`, reported as `fname` (shared with `fmi3`).
///
/// # Safety
/// The pointer contract of the standard.
#[doc(hidden)]
pub unsafe fn de_serialize_fmu_state_in<M: CoSimModel>(
    c: *mut core::ffi::c_void,
    version: Version,
    fname: &'static str,
    buf: *const u8,
    size: usize,
    state: *mut fmi2FMUstate,
) -> fmi2Status {
    unsafe {
        call_in::<M>(c, version, fname, mask::NOT_FATAL, |i| {
            if state.is_null() {
                return arg("FMUstate (the pointer to the state) is NULL");
            }
            let bytes = slice(buf, size, "serializedState")?;
            i.check_bytes(bytes)?;
            let existing = *state;
            if existing.is_null() {
                *state = i.new_state_box(bytes.to_vec()) as fmi2FMUstate;
            } else {
                let b = i.checked_state(existing)?;
                debug_assert_eq!((*b).tag, STATE_TAG);
                (*b).bytes.clear();
                (*b).bytes.extend_from_slice(bytes);
            }
            Ok(fmi2Status::OK)
        })
    }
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
                i.state.name()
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
    f: impl FnOnce(&Instance<M>, fmi2StatusKind) -> Option<T>,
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
                    Ok(fmi2Status::OK)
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

/// What `fmi2rs_get_text` returns, by kind.
pub mod text_kind {
    pub const MODEL_DESCRIPTION: i32 = 0;
    pub const DOCUMENTATION_TABLE: i32 = 1;
    pub const MODEL_IDENTIFIER: i32 = 2;
    pub const GUID: i32 = 3;
    pub const MODEL_NAME: i32 = 4;
    pub const DESCRIPTION: i32 = 5;
}

/// The text artefacts of the model, computed from its table.
pub fn text<M: CoSimModel>(kind: i32) -> Result<String, String> {
    let (info, vars) = (&M::INFO, M::VARIABLES);
    match kind {
        text_kind::MODEL_DESCRIPTION => {
            crate::xml::model_description(info, vars).map_err(|e| e.to_string())
        }
        text_kind::DOCUMENTATION_TABLE => Ok(crate::xml::documentation_table(vars)),
        text_kind::MODEL_IDENTIFIER => Ok(info.model_identifier.to_owned()),
        text_kind::GUID => Ok(guid::guid(info, vars)),
        text_kind::MODEL_NAME => Ok(info.model_name.to_owned()),
        text_kind::DESCRIPTION => Ok(info.description.to_owned()),
        k => Err(format!("unknown text kind {k}")),
    }
}

/// `fmi2rs_get_text(kind, buf, size) -> size_t`: copy a NUL-terminated text into `buf` if
/// `size` is large enough, and return the size it needs (including the NUL); 0 on error.
///
/// # Safety
/// `buf` must be NULL or point to `size` writable bytes.
pub unsafe fn get_text<M: CoSimModel>(kind: i32, buf: *mut c_char, size: usize) -> usize {
    unsafe { get_text_with(|k| text::<M>(k), kind, buf, size) }
}

/// [`get_text`] for another set of texts (the FMI 3.0 layer's `fmi3rs_get_text`).
///
/// # Safety
/// As [`get_text`].
#[doc(hidden)]
pub unsafe fn get_text_with(
    text: impl FnOnce(i32) -> Result<String, String>,
    kind: i32,
    buf: *mut c_char,
    size: usize,
) -> usize {
    catch_unwind(AssertUnwindSafe(|| {
        let Ok(t) = text(kind) else { return 0 };
        let need = t.len() + 1;
        if !buf.is_null() && size >= need {
            // SAFETY: caller guarantees `size` bytes at `buf`.
            unsafe {
                core::ptr::copy_nonoverlapping(t.as_ptr(), buf as *mut u8, t.len());
                *buf.add(t.len()) = 0;
            }
        }
        need
    }))
    .unwrap_or(0)
}
