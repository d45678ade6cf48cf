//! The bodies of the FMI 3.0 functions, generic over the model. [`crate::export_fmi3!`] emits
//! one `#[unsafe(no_mangle)] extern "C"` wrapper per function that forwards here.
//!
//! Every body runs in the shared core's frame (`fmi_core::frame::call` with [`Fmi3`]): the
//! same panic boundary, instance header check, state machine, call trace and error report as
//! the FMI 2.0 functions, on the core's `Instance<M, Fmi3>`. What is FMI 3.0 here: the argument lists, arrays (the Float64 functions, which a master calls every step,
//! pass each array whole to the core's run methods through
//! [`crate::layout::Layout::for_each_array`]; the other types expand a reference into its
//! elements' table references with [`crate::layout::Layout::expand`]; both check `nValues`
//! before anything is read or written), `bool` Booleans, the native `resourcePath`, the
//! non-variadic `logMessage`, and the functions a Co-Simulation FMU without events does not
//! support (each a logged `fmi3Error`).

use crate::Fmi3;
use crate::layout::{Layout, type_name};
use crate::types::*;
use core::ffi::{CStr, c_char, c_void};
use fmi_core::frame::{self, arg, c_str, instantiate_failed, slice, slice_mut};
use fmi_core::instance::{CallResult, Fail, Instance, mask};
use fmi_core::logging::{Log, Sink};
use fmi_core::table::VarType;
use fmi_core::{CoSimModel, InstantiationInfo, Status};
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::PathBuf;

/// The core's status as FMI 3.0's (the same values).
#[inline(always)]
pub fn status(s: Status) -> fmi3Status {
    match s {
        Status::OK => fmi3Status::OK,
        Status::Warning => fmi3Status::Warning,
        Status::Discard => fmi3Status::Discard,
        Status::Error => fmi3Status::Error,
        Status::Fatal => fmi3Status::Fatal,
    }
}

/// What the FMI 3.0 layer keeps per instance: the array layout of its interface (made at
/// instantiation, [`crate::layout::layout_of`]) and the scratch buffer an array reference is
/// expanded into (kept, so a per-step call allocates only the first time).
pub struct InstanceData {
    pub layout: &'static Layout,
    pub scratch: Vec<u32>,
}

#[inline(always)]
unsafe fn call<M: CoSimModel>(
    c: fmi3Instance,
    fname: &'static str,
    allowed: u16,
    body: impl FnOnce(&mut Instance<M, Fmi3>) -> CallResult,
) -> fmi3Status {
    status(unsafe { frame::call::<M, Fmi3>(c, fname, allowed, body) })
}

/// How the core's logger calls the host's `fmi3LogMessageCallback` (not variadic, no instance
/// name, the status as a C enum).
///
/// # Safety
/// `callback` is an `fmi3LogMessageCallback`.
unsafe fn emit(
    callback: *const (),
    env: *mut c_void,
    _instance_name: &CStr,
    status_: Status,
    category: &CStr,
    message: &CStr,
) {
    // SAFETY: per the contract, `callback` is the host's fmi3LogMessageCallback.
    let log: fmi3LogMessageCallback = unsafe { core::mem::transmute(callback) };
    // SAFETY: both strings are NUL-terminated and alive for the call.
    unsafe {
        log(
            env,
            status(status_) as core::ffi::c_int,
            category.as_ptr(),
            message.as_ptr(),
        )
    };
}

/// The logger of an FMI 3.0 instance: `logMessage` may be NULL (FMI 3.0 allows it; the
/// instance then logs nothing).
fn logger(
    log_message: Option<fmi3LogMessageCallback>,
    env: fmi3InstanceEnvironment,
    name: &str,
    logging_on: bool,
) -> Log {
    // SAFETY: `emit` calls the pointer as the fmi3LogMessageCallback it is.
    let sink = log_message.map(|l| unsafe { Sink::new(emit, l as *const ()) });
    Log::new(sink, env, name, logging_on)
}

// ---- functions without an instance -------------------------------------------------------

pub fn get_version() -> *const c_char {
    fmi3Version.as_ptr()
}

/// `fmi3InstantiateCoSimulation`: NULL on any error, logged through `logMessage` if given.
///
/// # Safety
/// Pointer arguments must be NULL or valid per FMI 3.0.
#[allow(clippy::too_many_arguments)]
pub unsafe fn instantiate_co_simulation<M: CoSimModel>(
    instance_name: fmi3String,
    instantiation_token: fmi3String,
    resource_path: fmi3String,
    visible: fmi3BooleanIn,
    logging_on: fmi3BooleanIn,
    event_mode_used: fmi3BooleanIn,
    _early_return_allowed: fmi3BooleanIn,
    _required_intermediate_variables: *const fmi3ValueReference,
    n_required_intermediate_variables: usize,
    instance_environment: fmi3InstanceEnvironment,
    log_message: Option<fmi3LogMessageCallback>,
    _intermediate_update: Option<fmi3IntermediateUpdateCallback>,
) -> fmi3Instance {
    const F: &str = "fmi3InstantiateCoSimulation";
    catch_unwind(AssertUnwindSafe(|| {
        let name = unsafe { c_str(instance_name, "instanceName") };
        let mut log = logger(
            log_message,
            instance_environment,
            name.as_deref().unwrap_or("?"),
            logging_on != 0,
        );
        let mut fail = |msg: &str| instantiate_failed(&mut log, F, msg);
        let name = match name {
            Ok(n) if !n.is_empty() => n,
            Ok(_) => return fail("instanceName is empty"),
            Err(e) => return fail(&e),
        };
        if event_mode_used != 0 {
            return fail("eventModeUsed = fmi3True, but this FMU has no Event Mode (hasEventMode=\"false\")");
        }
        if n_required_intermediate_variables != 0 {
            return fail(&format!(
                "{n_required_intermediate_variables} requiredIntermediateVariables given, but this FMU provides no intermediate update (providesIntermediateUpdate=\"false\")"
            ));
        }
        // FMI 3.0 passes a native path (with a trailing separator), not a URI.
        let location = unsafe { c_str(resource_path, "resourcePath") }
            .ok()
            .filter(|p| !p.is_empty())
            .map(str::to_owned);
        let info = InstantiationInfo {
            instance_name: name.to_owned(),
            resource_dir: location.as_deref().map(PathBuf::from),
            resource_location: location,
            visible: visible != 0,
        };
        let token = unsafe { c_str(instantiation_token, "instantiationToken") };
        frame::create_instance::<M, Fmi3>(log, F, "instantiationToken", token, info)
    }))
    .unwrap_or(core::ptr::null_mut())
}

/// `fmi3InstantiateModelExchange` / `fmi3InstantiateScheduledExecution`: refused, logged.
///
/// # Safety
/// `instance_name` NULL or a C string.
pub unsafe fn instantiate_unsupported(
    fname: &str,
    interface: &str,
    instance_name: fmi3String,
    logging_on: fmi3BooleanIn,
    instance_environment: fmi3InstanceEnvironment,
    log_message: Option<fmi3LogMessageCallback>,
) -> fmi3Instance {
    catch_unwind(AssertUnwindSafe(|| {
        let name = unsafe { c_str(instance_name, "instanceName") };
        let mut log = logger(
            log_message,
            instance_environment,
            name.as_deref().unwrap_or("?"),
            logging_on != 0,
        );
        instantiate_failed(
            &mut log,
            fname,
            &format!("{interface} is not supported: this FMU implements Co-Simulation only"),
        )
    }))
    .unwrap_or(core::ptr::null_mut())
}

/// # Safety
/// `c` NULL or a live instance.
pub unsafe fn free_instance<M: CoSimModel>(c: fmi3Instance) {
    unsafe { frame::free_instance::<M, Fmi3>(c, "fmi3FreeInstance") }
}

// ---- lifecycle -------------------------------------------------------------------------------

/// # Safety
/// FMI 3.0 pointer contract.
pub unsafe fn set_debug_logging<M: CoSimModel>(
    c: fmi3Instance,
    logging_on: fmi3BooleanIn,
    n: usize,
    categories: *const fmi3String,
) -> fmi3Status {
    status(unsafe {
        frame::set_debug_logging::<M, Fmi3>(
            c,
            "fmi3SetDebugLogging",
            logging_on != 0,
            n,
            categories,
        )
    })
}

/// `fmi3EnterInitializationMode`: the experiment (FMI 2.0's fmi2SetupExperiment) and the mode
/// change in one call; invalid times are an error in *Instantiated*, nothing changed.
///
/// # Safety
/// FMI 3.0 pointer contract.
pub unsafe fn enter_initialization_mode<M: CoSimModel>(
    c: fmi3Instance,
    tolerance_defined: fmi3BooleanIn,
    tolerance: fmi3Float64,
    start_time: fmi3Float64,
    stop_time_defined: fmi3BooleanIn,
    stop_time: fmi3Float64,
) -> fmi3Status {
    unsafe {
        call::<M>(c, "fmi3EnterInitializationMode", mask::INSTANTIATED, |i| {
            i.setup_experiment(
                (tolerance_defined != 0).then_some(tolerance),
                start_time,
                (stop_time_defined != 0).then_some(stop_time),
            )?;
            i.enter_initialization_mode()
        })
    }
}

/// # Safety
/// FMI 3.0 pointer contract.
pub unsafe fn exit_initialization_mode<M: CoSimModel>(c: fmi3Instance) -> fmi3Status {
    status(unsafe { frame::exit_initialization_mode::<M, Fmi3>(c, "fmi3ExitInitializationMode") })
}

/// # Safety
/// FMI 3.0 pointer contract.
pub unsafe fn terminate<M: CoSimModel>(c: fmi3Instance) -> fmi3Status {
    status(unsafe { frame::terminate::<M, Fmi3>(c, "fmi3Terminate") })
}

/// # Safety
/// FMI 3.0 pointer contract.
pub unsafe fn reset<M: CoSimModel>(c: fmi3Instance) -> fmi3Status {
    status(unsafe { frame::reset::<M, Fmi3>(c, "fmi3Reset") })
}

// ---- getters and setters ------------------------------------------------------------------

/// Run `f` on the table references of `vrs` (each array expanded), after checking types and
/// that they hold `n_values` values. The expansion reuses the instance's scratch buffer.
fn with_expanded<M: CoSimModel>(
    i: &mut Instance<M, Fmi3>,
    l: &Layout,
    vrs: &[u32],
    ty: VarType,
    n_values: usize,
    f: impl FnOnce(&mut Instance<M, Fmi3>, &[u32]) -> CallResult,
) -> CallResult {
    let mut ev = core::mem::take(&mut i.data_mut().scratch);
    ev.clear();
    let r = match l.expand(vrs, ty, n_values, &mut ev) {
        Ok(()) => f(i, &ev),
        Err(m) => Err(Fail::Arg(m)),
    };
    i.data_mut().scratch = ev;
    r
}

/// The frame of every getter: the pointers as slices (`values` holding `nValues`), then `read`.
#[allow(clippy::too_many_arguments)]
unsafe fn get_frame<M: CoSimModel, T>(
    c: fmi3Instance,
    fname: &'static str,
    vr: *const fmi3ValueReference,
    nvr: usize,
    values: *mut T,
    n_values: usize,
    read: impl FnOnce(&mut Instance<M, Fmi3>, &'static Layout, &[u32], &mut [T]) -> CallResult,
) -> fmi3Status {
    unsafe {
        call::<M>(c, fname, mask::GET, |i| {
            let l = i.data().layout;
            let vrs = slice(vr, nvr, "valueReferences")?;
            let out = slice_mut(values, n_values, "values")?;
            read(i, l, vrs, out)
        })
    }
}

/// The frame of every setter.
#[allow(clippy::too_many_arguments)]
unsafe fn set_frame<M: CoSimModel, T>(
    c: fmi3Instance,
    fname: &'static str,
    vr: *const fmi3ValueReference,
    nvr: usize,
    values: *const T,
    n_values: usize,
    write: impl FnOnce(&mut Instance<M, Fmi3>, &'static Layout, &[u32], &[T]) -> CallResult,
) -> fmi3Status {
    unsafe {
        call::<M>(c, fname, mask::SET, |i| {
            let l = i.data().layout;
            let vrs = slice(vr, nvr, "valueReferences")?;
            let vals = slice(values, n_values, "values")?;
            write(i, l, vrs, vals)
        })
    }
}

/// One typed getter or setter: its C signature, the frame (`get_frame` or `set_frame`), and
/// the body that gets the instance, the layout, the references and the values.
macro_rules! accessor {
    ($(#[$doc:meta])* $name:ident, $frame:ident, $fname:literal, $ptr:ty, $body:expr) => {
        $(#[$doc])*
        ///
        /// # Safety
        /// FMI 3.0 pointer contract.
        pub unsafe fn $name<M: CoSimModel>(
            c: fmi3Instance,
            vr: *const fmi3ValueReference,
            nvr: usize,
            values: $ptr,
            n_values: usize,
        ) -> fmi3Status {
            unsafe { $frame::<M, _>(c, $fname, vr, nvr, values, n_values, $body) }
        }
    };
}

/// A getter or setter on the core's scalar functions, each array expanded to its elements.
macro_rules! expanded {
    ($name:ident, $frame:ident, $fname:literal, $ty:ident, $ptr:ty, $method:ident) => {
        accessor!(
            /// Through the expanded table references.
            $name,
            $frame,
            $fname,
            $ptr,
            |i, l, vrs, v| with_expanded(i, l, vrs, VarType::$ty, v.len(), |i, ev| i.$method(ev, v))
        );
    };
}

accessor!(
    /// `fmi3GetFloat64`: each array read whole (the model's `get_real_run`), not expanded
    /// into its elements (that cost 2 k instructions a closed-loop step: docs/performance.md).
    get_float64,
    get_frame,
    "fmi3GetFloat64",
    *mut fmi3Float64,
    |i, l, vrs, out| {
        l.for_each_array(vrs, VarType::Real, out.len(), |vr, r| {
            i.get_real_run(vr, &mut out[r]).map(drop)
        })?;
        Ok(Status::OK)
    }
);

accessor!(
    /// `fmi3SetFloat64`: every array validated whole, then every array written whole.
    set_float64,
    set_frame,
    "fmi3SetFloat64",
    *const fmi3Float64,
    |i, l, vrs, vals| {
        l.for_each_array(vrs, VarType::Real, vals.len(), |vr, r| {
            i.validate_real_run(vr, &vals[r])
        })?;
        l.for_each_array(vrs, VarType::Real, vals.len(), |vr, r| {
            i.write_real_run(vr, &vals[r])
        })?;
        Ok(Status::OK)
    }
);

expanded!(
    get_int32,
    get_frame,
    "fmi3GetInt32",
    Integer,
    *mut fmi3Int32,
    get_integer
);
expanded!(
    set_int32,
    set_frame,
    "fmi3SetInt32",
    Integer,
    *const fmi3Int32,
    set_integer
);
expanded!(
    get_string,
    get_frame,
    "fmi3GetString",
    String,
    *mut fmi3String,
    get_string
);

accessor!(
    /// `fmi3GetBoolean`: the core's Booleans as C `bool`s.
    get_boolean,
    get_frame,
    "fmi3GetBoolean",
    *mut fmi3Boolean,
    |i, l, vrs, out| {
        with_expanded(i, l, vrs, VarType::Boolean, out.len(), |i, ev| {
            let mut ints = vec![0i32; ev.len()];
            let r = i.get_boolean(ev, &mut ints)?;
            for (o, x) in out.iter_mut().zip(ints) {
                *o = x != 0;
            }
            Ok(r)
        })
    }
);

accessor!(
    /// `fmi3SetBoolean`: Booleans are read as bytes (any value; 0 and 1 are accepted, others
    /// refused by the core).
    set_boolean,
    set_frame,
    "fmi3SetBoolean",
    *const fmi3BooleanIn,
    |i, l, vrs, v| {
        with_expanded(i, l, vrs, VarType::Boolean, v.len(), |i, ev| {
            let ints: Vec<i32> = v.iter().map(|&b| i32::from(b)).collect();
            i.set_boolean(ev, &ints)
        })
    }
);

accessor!(
    /// `fmi3SetString`: every value a C string, then the core's setter.
    set_string,
    set_frame,
    "fmi3SetString",
    *const fmi3String,
    |i, l, vrs, v| {
        with_expanded(i, l, vrs, VarType::String, v.len(), |i, ev| {
            let mut strs = Vec::with_capacity(v.len());
            for (k, &p) in v.iter().enumerate() {
                strs.push(c_str(p, &format!("values[{k}]")).map_err(Fail::Arg)?);
            }
            i.set_string(ev, &strs)
        })
    }
);

/// A getter or setter of a type this FMU has no variables of (Float32, Int8, …, Binary,
/// Clock): every reference is an error naming the variable it is, or unknown; an empty call
/// is fmi3OK when its `nValues` (None for the clock functions, which have none) is 0.
///
/// # Safety
/// FMI 3.0 pointer contract.
#[allow(clippy::too_many_arguments)]
pub unsafe fn no_variables_of_type<M: CoSimModel>(
    c: fmi3Instance,
    fname: &'static str,
    type_xml: &'static str,
    setter: bool,
    vr: *const fmi3ValueReference,
    nvr: usize,
    n_values: Option<usize>,
) -> fmi3Status {
    unsafe {
        call::<M>(c, fname, if setter { mask::SET } else { mask::GET }, |i| {
            let l = i.data().layout;
            let vrs = slice(vr, nvr, "valueReferences")?;
            match vrs.first() {
                None if n_values.is_some_and(|n| n != 0) => Err(Fail::Arg(format!(
                    "nValues = {}, but the 0 value references hold 0 values",
                    n_values.unwrap_or(0)
                ))),
                None => Ok(Status::OK),
                Some(&vr) => {
                    let v = l.get(vr).map_err(Fail::Arg)?;
                    Err(Fail::Arg(format!(
                        "value reference {vr} is \"{}\" of type {}, not {type_xml} (this FMU has no {type_xml} variables)",
                        v.name,
                        type_name(l.table[v.first].ty)
                    )))
                }
            }
        })
    }
}

// ---- FMU state -------------------------------------------------------------------------------

/// # Safety
/// FMI 3.0 pointer contract.
pub unsafe fn get_fmu_state<M: CoSimModel>(c: fmi3Instance, s: *mut fmi3FMUState) -> fmi3Status {
    status(unsafe { frame::get_fmu_state::<M, Fmi3>(c, "fmi3GetFMUState", s) })
}

/// # Safety
/// FMI 3.0 pointer contract.
pub unsafe fn set_fmu_state<M: CoSimModel>(c: fmi3Instance, s: fmi3FMUState) -> fmi3Status {
    status(unsafe { frame::set_fmu_state::<M, Fmi3>(c, "fmi3SetFMUState", s) })
}

/// # Safety
/// FMI 3.0 pointer contract.
pub unsafe fn free_fmu_state<M: CoSimModel>(c: fmi3Instance, s: *mut fmi3FMUState) -> fmi3Status {
    status(unsafe { frame::free_fmu_state::<M, Fmi3>(c, "fmi3FreeFMUState", s) })
}

/// # Safety
/// FMI 3.0 pointer contract.
pub unsafe fn serialized_fmu_state_size<M: CoSimModel>(
    c: fmi3Instance,
    s: fmi3FMUState,
    size: *mut usize,
) -> fmi3Status {
    status(unsafe {
        frame::serialized_fmu_state_size::<M, Fmi3>(c, "fmi3SerializedFMUStateSize", s, size)
    })
}

/// # Safety
/// FMI 3.0 pointer contract.
pub unsafe fn serialize_fmu_state<M: CoSimModel>(
    c: fmi3Instance,
    s: fmi3FMUState,
    buf: *mut fmi3Byte,
    size: usize,
) -> fmi3Status {
    status(unsafe {
        frame::serialize_fmu_state::<M, Fmi3>(
            c,
            "fmi3SerializeFMUState",
            "fmi3SerializedFMUStateSize",
            s,
            buf,
            size,
        )
    })
}

/// # Safety
/// FMI 3.0 pointer contract.
pub unsafe fn deserialize_fmu_state<M: CoSimModel>(
    c: fmi3Instance,
    buf: *const fmi3Byte,
    size: usize,
    s: *mut fmi3FMUState,
) -> fmi3Status {
    status(unsafe {
        frame::deserialize_fmu_state::<M, Fmi3>(c, "fmi3DeserializeFMUState", buf, size, s)
    })
}

// ---- stepping ---------------------------------------------------------------------------------

/// `fmi3DoStep`: the shared core's step; the out-arguments are written whatever the outcome
/// (after a discard, `lastSuccessfulTime` is the step's start). All four must be non-NULL.
///
/// # Safety
/// FMI 3.0 pointer contract.
#[allow(clippy::too_many_arguments)]
pub unsafe fn do_step<M: CoSimModel>(
    c: fmi3Instance,
    current_communication_point: fmi3Float64,
    communication_step_size: fmi3Float64,
    _no_set_fmu_state_prior_to_current_point: fmi3BooleanIn,
    event_handling_needed: *mut fmi3Boolean,
    terminate_simulation: *mut fmi3Boolean,
    early_return: *mut fmi3Boolean,
    last_successful_time: *mut fmi3Float64,
) -> fmi3Status {
    unsafe {
        call::<M>(c, "fmi3DoStep", mask::STEP_COMPLETE, |i| {
            if event_handling_needed.is_null()
                || terminate_simulation.is_null()
                || early_return.is_null()
                || last_successful_time.is_null()
            {
                return arg(
                    "an out-argument (eventHandlingNeeded, terminateSimulation, earlyReturn or lastSuccessfulTime) is NULL",
                );
            }
            let r = i.do_step(current_communication_point, communication_step_size);
            *event_handling_needed = false;
            *terminate_simulation = i.terminate_requested();
            *early_return = false;
            *last_successful_time = i.last_successful_time();
            r
        })
    }
}

// ---- functions this FMU does not support -------------------------------------------------------

/// A function a Co-Simulation FMU without events, clocks, structural parameters or
/// derivatives does not support: a logged `fmi3Error`, nothing changed.
///
/// # Safety
/// `c` NULL or a live instance.
pub unsafe fn unsupported<M: CoSimModel>(
    c: fmi3Instance,
    fname: &'static str,
    why: &'static str,
) -> fmi3Status {
    unsafe {
        call::<M>(c, fname, mask::NOT_FATAL, |_| {
            arg(&format!("not supported: {why}"))
        })
    }
}

/// Why each unsupported function is refused.
pub mod why {
    pub const EVENTS: &str = "this FMU has no Event Mode (hasEventMode=\"false\")";
    pub const CLOCKS: &str = "this FMU has no clocks";
    pub const CONFIGURATION: &str =
        "this FMU has no structural parameters, so no Configuration Mode";
    pub const MODEL_EXCHANGE: &str = "Model Exchange: this FMU implements Co-Simulation only";
    pub const SCHEDULED: &str = "Scheduled Execution: this FMU implements Co-Simulation only";
    pub const DIRECTIONAL: &str = "providesDirectionalDerivatives=\"false\"";
    pub const ADJOINT: &str = "providesAdjointDerivatives=\"false\"";
    pub const OUTPUT_DERIVATIVES: &str = "maxOutputDerivativeOrder=\"0\"";
    pub const DEPENDENCIES: &str = "providesPerElementDependencies=\"false\" (the dependencies are in modelDescription.xml's ModelStructure)";
}

// ---- build-time introspection ------------------------------------------------------------------

/// The texts `fmi3rs_get_text` returns (kinds as `fmi_core::frame::text_kind`; the model
/// description is the FMI 3.0 one, the GUID the instantiation token).
pub fn text<M: CoSimModel>(kind: i32) -> Result<String, String> {
    frame::text::<M>(kind, |i| {
        crate::xml::model_description(i.info(), i.variables()).map_err(|e| e.to_string())
    })
}

/// # Safety
/// `buf` NULL or `size` writable bytes.
pub unsafe fn get_text<M: CoSimModel>(kind: i32, buf: *mut c_char, size: usize) -> usize {
    unsafe { frame::get_text(|k| text::<M>(k), kind, buf, size) }
}
