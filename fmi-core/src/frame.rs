//! The frame every exported function runs in, and the bodies both standards share, generic
//! over the model `M` and the standard `S`. The `fmi2` and `fmi3` crates' functions turn their
//! C arguments into these calls; their export macros emit one `#[unsafe(no_mangle)]` wrapper
//! per function that forwards there.
//!
//! Every function: runs entirely inside `catch_unwind` (a panic → a fatal status, logged, the
//! instance marked *fatal*); checks the instance pointer, then the state mask ("fmi2XXX:
//! Illegal call sequence"), then every pointer and array argument, before touching anything.

use crate::instance::{
    CallResult, Fail, FmuStateBox, Instance, MachineState, STATE_TAG, Standard, is_ours, mask,
};
use crate::logging::{Category, Log};
use crate::model::{CoSimModel, InstantiationInfo};
use crate::status::Status;
use core::ffi::{CStr, c_char, c_void};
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

/// The common frame of every instance function of standard `S`: panic boundary, header check,
/// state mask, call trace, error report.
///
/// # Safety
/// `c` must be NULL or a live instance returned by the instantiation function of an FMU built
/// with this layer (this one's or another's: a foreign one is refused by its header, see
/// `instance::InstanceHeader`).
pub unsafe fn call<M: CoSimModel, S: Standard>(
    c: *mut c_void,
    fname: &'static str,
    allowed: u16,
    body: impl FnOnce(&mut Instance<M, S>) -> CallResult,
) -> Status {
    let p = c as *mut Instance<M, S>;
    let r = catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: per the function contract; only the header is read before the check.
        if !unsafe { is_ours(p) } {
            return Status::Error;
        }
        // SAFETY: a live instance of this binary and standard, so of `M`.
        let inst = unsafe { &mut *p };
        if allowed & inst.state.bit() == 0 {
            inst.log.log(
                Status::Error,
                Category::StatusError,
                format_args!(
                    "{fname}: Illegal call sequence (the instance is in state {})",
                    inst.state_name()
                ),
            );
            return Status::Error;
        }
        if inst.log.enabled(Category::Calls) {
            inst.log
                .log(Status::OK, Category::Calls, format_args!("{fname}"));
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
                if unsafe { is_ours(p) }
                    && let Some(inst) = unsafe { p.as_mut() }
                {
                    inst.state = MachineState::Fatal;
                    inst.log.log(
                        Status::Fatal,
                        Category::StatusFatal,
                        format_args!("{fname}: panic in the model: {msg}"),
                    );
                }
            }));
            Status::Fatal
        }
    }
}

fn report<M: CoSimModel, S: Standard>(inst: &mut Instance<M, S>, fname: &str, f: Fail) -> Status {
    match f {
        Fail::Arg(m) => {
            inst.log.log(
                Status::Error,
                Category::StatusError,
                format_args!("{fname}: {m}"),
            );
            Status::Error
        }
        Fail::Failed(m) => {
            inst.state = MachineState::Error;
            inst.log.log(
                Status::Error,
                Category::StatusError,
                format_args!("{fname}: {m} (the instance is now in state error)"),
            );
            Status::Error
        }
        Fail::Fatal(m) => {
            inst.state = MachineState::Fatal;
            inst.log.log(
                Status::Fatal,
                Category::StatusFatal,
                format_args!("{fname}: {m}"),
            );
            Status::Fatal
        }
        Fail::Discard(m) => {
            inst.log.log(
                Status::Discard,
                Category::StatusDiscard,
                format_args!("{fname}: {m}"),
            );
            Status::Discard
        }
    }
}

/// An argument error (`Err(Fail::Arg)`).
pub fn arg<T>(msg: &str) -> Result<T, Fail> {
    Err(Fail::Arg(msg.to_owned()))
}

/// `(pointer, count)` → slice; NULL is accepted only with `n == 0`.
///
/// # Safety
/// `p` must be NULL or point to `n` elements (the FMI contract).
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
pub unsafe fn c_str<'a>(p: *const c_char, what: &str) -> Result<&'a str, String> {
    if p.is_null() {
        return Err(format!("{what} is NULL"));
    }
    // SAFETY: the host passes NUL-terminated strings.
    unsafe { CStr::from_ptr(p) }
        .to_str()
        .map_err(|_| format!("{what} is not valid UTF-8"))
}

// ---- instantiation and freeing ---------------------------------------------------------------

/// Log why an instantiation failed; the NULL instance to return.
pub fn instantiate_failed(log: &mut Log, fname: &str, msg: &str) -> *mut c_void {
    log.log(
        Status::Error,
        Category::StatusError,
        format_args!("{fname}: {msg}"),
    );
    core::ptr::null_mut()
}

/// The part of instantiation both standards share, after their own argument checks: the
/// model's interface, the GUID / instantiation token (`token`, named `token_name` in
/// messages), the standard's instance data, the model, the instance. NULL (logged) on any
/// failure. Runs inside the caller's `catch_unwind`.
pub fn create_instance<M: CoSimModel, S: Standard>(
    mut log: Log,
    fname: &str,
    token_name: &str,
    token: Result<&str, String>,
    info: InstantiationInfo,
) -> *mut c_void {
    let interface = match M::interface(&info) {
        Ok(i) => i,
        Err(e) => return instantiate_failed(&mut log, fname, &e.message),
    };
    let ours = interface.guid();
    match token {
        Ok(g) if g == ours => {}
        Ok(g) => {
            return instantiate_failed(
                &mut log,
                fname,
                &format!(
                    "{token_name} \"{g}\" does not match this binary's {} \"{ours}\" (modelDescription.xml and binary differ)",
                    S::TOKEN
                ),
            );
        }
        Err(e) => return instantiate_failed(&mut log, fname, &e),
    }
    let data = match S::instance_data(interface) {
        Ok(d) => d,
        Err(e) => return instantiate_failed(&mut log, fname, &e),
    };
    let model = match M::new(&info, interface) {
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
            Status::OK,
            Category::Calls,
            format_args!("{fname}: {token_name} {ours}"),
        );
    }
    Box::into_raw(Box::new(Instance::<M, S>::new(
        model, log, info, interface, data,
    ))) as *mut _
}

/// FreeInstance of standard `S`, reported as `fname`.
///
/// # Safety
/// `c` must be NULL or a live instance of `M`.
pub unsafe fn free_instance<M: CoSimModel, S: Standard>(c: *mut c_void, fname: &str) {
    let p = c as *mut Instance<M, S>;
    let _ = catch_unwind(AssertUnwindSafe(|| {
        // SAFETY: per contract; only the header is read before the check.
        if !unsafe { is_ours(p) } {
            return;
        }
        // SAFETY: a live instance of this binary.
        let inst = unsafe { &mut *p };
        if inst.log.enabled(Category::Calls) {
            inst.log
                .log(Status::OK, Category::Calls, format_args!("{fname}"));
        }
        inst.release();
        // SAFETY: created by Box::into_raw in create_instance. `release` clears the magic, but
        // a second free reads freed memory: undefined behaviour in the master, not defended
        // (docs/reliability.md, "The line").
        drop(unsafe { Box::from_raw(p) });
    }));
}

// ---- instance functions both standards have ----------------------------------------------------

/// SetDebugLogging, reported as `fname`.
///
/// # Safety
/// The pointer contract of the standard.
pub unsafe fn set_debug_logging<M: CoSimModel, S: Standard>(
    c: *mut c_void,
    fname: &'static str,
    logging_on: bool,
    n: usize,
    categories: *const *const c_char,
) -> Status {
    unsafe {
        call::<M, S>(c, fname, mask::NOT_FATAL, |i| {
            let cats = slice(categories, n, "categories")?;
            let mut names = Vec::with_capacity(n);
            for &p in cats {
                names.push(c_str(p, "a category").map_err(Fail::Arg)?);
            }
            i.set_debug_logging(logging_on, &names)
        })
    }
}

/// ExitInitializationMode, reported as `fname`.
///
/// # Safety
/// The pointer contract of the standard.
pub unsafe fn exit_initialization_mode<M: CoSimModel, S: Standard>(
    c: *mut c_void,
    fname: &'static str,
) -> Status {
    unsafe { call::<M, S>(c, fname, mask::INIT, |i| i.exit_initialization_mode()) }
}

/// Terminate, reported as `fname`.
///
/// # Safety
/// The pointer contract of the standard.
pub unsafe fn terminate<M: CoSimModel, S: Standard>(c: *mut c_void, fname: &'static str) -> Status {
    unsafe { call::<M, S>(c, fname, mask::TERMINATE, |i| i.terminate()) }
}

/// Reset, reported as `fname`.
///
/// # Safety
/// The pointer contract of the standard.
pub unsafe fn reset<M: CoSimModel, S: Standard>(c: *mut c_void, fname: &'static str) -> Status {
    unsafe { call::<M, S>(c, fname, mask::NOT_FATAL, |i| i.reset()) }
}

// ---- FMUstate -----------------------------------------------------------------------------------

/// GetFMUstate, reported as `fname`.
///
/// # Safety
/// The pointer contract of the standard.
pub unsafe fn get_fmu_state<M: CoSimModel, S: Standard>(
    c: *mut c_void,
    fname: &'static str,
    state: *mut *mut c_void,
) -> Status {
    unsafe {
        call::<M, S>(c, fname, mask::GET_FMU_STATE, |i| {
            if state.is_null() {
                return arg("FMUstate (the pointer to the state) is NULL");
            }
            let existing = *state;
            if existing.is_null() {
                let mut bytes = Vec::new();
                i.save(&mut bytes);
                *state = i.new_state_box(bytes) as *mut c_void;
            } else {
                // Overwrite a state we handed out before, reusing its buffer.
                let b = i.checked_state(existing)?;
                let mut bytes = core::mem::take(&mut (*b).bytes);
                i.save(&mut bytes);
                (*b).bytes = bytes;
            }
            Ok(Status::OK)
        })
    }
}

/// SetFMUstate, reported as `fname`.
///
/// # Safety
/// The pointer contract of the standard.
pub unsafe fn set_fmu_state<M: CoSimModel, S: Standard>(
    c: *mut c_void,
    fname: &'static str,
    state: *mut c_void,
) -> Status {
    unsafe {
        call::<M, S>(c, fname, mask::NOT_FATAL, |i| {
            let b = i.checked_state(state)?;
            let bytes = core::mem::take(&mut (*b).bytes);
            let r = i.restore(&bytes);
            (*b).bytes = bytes;
            r
        })
    }
}

/// FreeFMUstate, reported as `fname`.
///
/// # Safety
/// The pointer contract of the standard.
pub unsafe fn free_fmu_state<M: CoSimModel, S: Standard>(
    c: *mut c_void,
    fname: &'static str,
    state: *mut *mut c_void,
) -> Status {
    unsafe {
        call::<M, S>(c, fname, mask::NOT_FATAL, |i| {
            if state.is_null() {
                return arg("FMUstate (the pointer to the state) is NULL");
            }
            if (*state).is_null() {
                return Ok(Status::OK);
            }
            i.free_state_box(*state as *mut FmuStateBox)?;
            *state = core::ptr::null_mut();
            Ok(Status::OK)
        })
    }
}

/// SerializedFMUstateSize, reported as `fname`.
///
/// # Safety
/// The pointer contract of the standard.
pub unsafe fn serialized_fmu_state_size<M: CoSimModel, S: Standard>(
    c: *mut c_void,
    fname: &'static str,
    state: *mut c_void,
    size: *mut usize,
) -> Status {
    unsafe {
        call::<M, S>(c, fname, mask::NOT_FATAL, |i| {
            let b = i.checked_state(state)?;
            if size.is_null() {
                return arg("size is NULL");
            }
            *size = (*b).bytes.len();
            Ok(Status::OK)
        })
    }
}

/// SerializeFMUstate, reported as `fname`; `size_fname` names the size query in the message
/// of a buffer too small.
///
/// # Safety
/// The pointer contract of the standard.
pub unsafe fn serialize_fmu_state<M: CoSimModel, S: Standard>(
    c: *mut c_void,
    fname: &'static str,
    size_fname: &'static str,
    state: *mut c_void,
    buf: *mut u8,
    size: usize,
) -> Status {
    unsafe {
        call::<M, S>(c, fname, mask::NOT_FATAL, |i| {
            let b = i.checked_state(state)?;
            let bytes = &(*b).bytes;
            if size < bytes.len() {
                return Err(Fail::Arg(format!(
                    "buffer of {size} bytes is too small: {size_fname} says {}",
                    bytes.len()
                )));
            }
            let out = slice_mut(buf, bytes.len(), "serializedState")?;
            out.copy_from_slice(bytes);
            Ok(Status::OK)
        })
    }
}

/// DeSerializeFMUstate, reported as `fname`.
///
/// # Safety
/// The pointer contract of the standard.
pub unsafe fn deserialize_fmu_state<M: CoSimModel, S: Standard>(
    c: *mut c_void,
    fname: &'static str,
    buf: *const u8,
    size: usize,
    state: *mut *mut c_void,
) -> Status {
    unsafe {
        call::<M, S>(c, fname, mask::NOT_FATAL, |i| {
            if state.is_null() {
                return arg("FMUstate (the pointer to the state) is NULL");
            }
            let bytes = slice(buf, size, "serializedState")?;
            i.check_bytes(bytes)?;
            let existing = *state;
            if existing.is_null() {
                *state = i.new_state_box(bytes.to_vec()) as *mut c_void;
            } else {
                let b = i.checked_state(existing)?;
                debug_assert_eq!((*b).tag, STATE_TAG);
                (*b).bytes.clear();
                (*b).bytes.extend_from_slice(bytes);
            }
            Ok(Status::OK)
        })
    }
}

// ---- build-time introspection ------------------------------------------------------------------

/// The kinds of text the non-standard `fmi2rs_get_text` / `fmi3rs_get_text` export answers
/// (the packager reads the modelDescription.xml out of a built binary with it).
pub mod text_kind {
    pub const MODEL_DESCRIPTION: i32 = 0;
    pub const DOCUMENTATION_TABLE: i32 = 1;
    pub const MODEL_IDENTIFIER: i32 = 2;
    pub const GUID: i32 = 3;
    pub const MODEL_NAME: i32 = 4;
    pub const DESCRIPTION: i32 = 5;
}

/// The texts of `M`'s build-time interface ([`InstantiationInfo::build_time`]) by kind, with
/// the standard's modelDescription.xml from `model_description`.
pub fn text<M: CoSimModel>(
    kind: i32,
    model_description: impl FnOnce(&crate::Interface) -> Result<String, String>,
) -> Result<String, String> {
    let interface = M::interface(&InstantiationInfo::build_time()).map_err(|e| e.to_string())?;
    let info = interface.info();
    match kind {
        text_kind::MODEL_DESCRIPTION => model_description(interface),
        text_kind::DOCUMENTATION_TABLE => {
            Ok(crate::xml::documentation_table(interface.variables()))
        }
        text_kind::MODEL_IDENTIFIER => Ok(info.model_identifier.to_owned()),
        text_kind::GUID => Ok(interface.guid().to_owned()),
        text_kind::MODEL_NAME => Ok(info.model_name.to_owned()),
        text_kind::DESCRIPTION => Ok(info.description.to_owned()),
        k => Err(format!("unknown text kind {k}")),
    }
}

/// `*rs_get_text(kind, buf, size) -> size_t`: copy a NUL-terminated text into `buf` if
/// `size` is large enough, and return the size it needs (including the NUL); 0 on error.
///
/// # Safety
/// `buf` must be NULL or point to `size` writable bytes.
pub unsafe fn get_text(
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
