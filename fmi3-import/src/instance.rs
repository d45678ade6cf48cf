//! One FMI 3.0 Co-Simulation instance (`fmi3Instance`), its logger and its FMU states.

use std::ffi::{CString, c_char, c_int, c_void};
use std::ptr::{self, NonNull};
use std::sync::Arc;
use std::sync::atomic::Ordering;

use fmi_import::{
    CallError, Echo, Error, FmuState, LogBuffer, LogMessage, Outcome, States, Status,
};

use crate::description::ValueReference;
use crate::fmu::Fmu;
use fmi_abi::AsDeclared;
use fmi_abi::fmi3::{self as abi, Functions};

/// How to create an instance.
#[derive(Debug, Clone)]
pub struct InstanceOptions {
    /// `loggingOn` of `fmi3InstantiateCoSimulation` (default true).
    pub logging_on: bool,
    /// `visible` (default false).
    pub visible: bool,
    /// Also print or forward messages as they arrive (default: only collect).
    pub echo: Echo,
    /// How many messages the instance keeps (default 1000).
    pub max_messages: usize,
    /// The token to pass instead of the description's `instantiationToken` (to check how an FMU
    /// treats a wrong one); None = the description's.
    pub instantiation_token: Option<String>,
    /// Pass NULL as `logMessage` (legal in FMI 3.0: the FMU then logs nothing).
    pub no_logger: bool,
}

impl Default for InstanceOptions {
    fn default() -> Self {
        InstanceOptions {
            logging_on: true,
            visible: false,
            echo: Echo::Off,
            max_messages: 1000,
            instantiation_token: None,
            no_logger: false,
        }
    }
}

/// What `fmi3DoStep` reported besides its status.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepResult {
    /// `fmi3OK` or `fmi3Warning`.
    pub outcome: Outcome,
    /// `eventHandlingNeeded` (only with event mode).
    pub event_handling_needed: bool,
    /// `terminateSimulation`: the FMU asks the master to stop.
    pub terminate_simulation: bool,
    /// `earlyReturn`: the step ended before `t + h`.
    pub early_return: bool,
    /// `lastSuccessfulTime`: the time the FMU reached.
    pub last_successful_time: f64,
}

/// What `instanceEnvironment` points at: where the logger puts messages.
struct LogEnv {
    buffer: Arc<LogBuffer>,
    instance: String,
}

/// The `fmi3LogMessageCallback` given to every instance (FMI 3.0's logger is not variadic).
///
/// # Safety
/// `env` is the [`LogEnv`] of a live instance; the strings are NULL or NUL-terminated.
unsafe extern "C" fn log_message(
    env: *mut c_void,
    status: c_int,
    category: *const c_char,
    message: *const c_char,
) {
    // SAFETY: the FMU passes back the environment we gave it, alive until fmi3FreeInstance.
    let env = unsafe { &*(env as *const LogEnv) };
    // SAFETY: the caller's contract.
    let (category, message) =
        unsafe { (crate::fmu::c_text(category), crate::fmu::c_text(message)) };
    let entry = LogMessage {
        status: Status::from_raw(status),
        category,
        instance: env.instance.clone(),
        message,
    };
    // No unwinding into C: a panicking echo callback loses its message.
    let _ = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| env.buffer.push(entry)));
}

/// An instantiated FMI 3.0 Co-Simulation FMU: freed on drop, `Send` but not `Sync` (calls on one
/// instance must not be concurrent). Calls return `Ok(Outcome)` for `fmi3OK` / `fmi3Warning`
/// and `Err(CallError)` otherwise, with the status, the function and what the FMU logged.
pub struct Instance {
    instance: NonNull<c_void>,
    fmu: Fmu,
    name: String,
    log: Arc<LogBuffer>,
    /// Box::into_raw'd; the FMU holds it until fmi3FreeInstance.
    env: *mut LogEnv,
    states: States,
}

// SAFETY: the instance and its environment are owned by this value and used only through it;
// FMI 3.0 allows calls from another thread as long as they are not concurrent (`!Sync`).
unsafe impl Send for Instance {}

#[inline(always)]
fn fmi3_bool(b: bool) -> u8 {
    u8::from(b)
}

impl Instance {
    pub(crate) fn new(fmu: &Fmu, name: &str, options: &InstanceOptions) -> Result<Self, Error> {
        let shared = &fmu.shared;
        let cs = &shared.description.co_simulation;
        let name_c = CString::new(name).map_err(|_| Error::NulInString {
            what: "the instance name",
        })?;
        let token = match &options.instantiation_token {
            Some(t) => CString::new(t.as_str()).map_err(|_| Error::NulInString {
                what: "the instantiation token",
            })?,
            None => shared.token.clone(),
        };
        let previous = shared.live_instances.fetch_add(1, Ordering::AcqRel);
        if cs.can_be_instantiated_only_once_per_process && previous > 0 {
            shared.live_instances.fetch_sub(1, Ordering::AcqRel);
            return Err(Error::OnlyOncePerProcess {
                model_identifier: cs.model_identifier.clone(),
            });
        }
        let log = Arc::new(LogBuffer::new(options.max_messages, options.echo.clone()));
        let env = Box::into_raw(Box::new(LogEnv {
            buffer: log.clone(),
            instance: name.to_owned(),
        }));
        let logger: Option<abi::LogMessageCallback> = if options.no_logger {
            None
        } else {
            Some(log_message)
        };
        // SAFETY: the strings outlive the call; `env` stays valid until after fmi3FreeInstance
        // (Drop); no event mode, no early return, no intermediate update.
        let raw = unsafe {
            (shared.functions.instantiate_co_simulation)(
                name_c.as_ptr(),
                token.as_ptr(),
                shared.resource_path.as_ptr(),
                fmi3_bool(options.visible),
                fmi3_bool(options.logging_on),
                0,
                0,
                ptr::null(),
                0,
                env.cast(),
                logger,
                None,
            )
        };
        let Some(instance) = NonNull::new(raw) else {
            let messages = log.take();
            // SAFETY: no instance refers to the environment.
            drop(unsafe { Box::from_raw(env) });
            shared.live_instances.fetch_sub(1, Ordering::AcqRel);
            return Err(Error::Instantiate {
                function: "fmi3InstantiateCoSimulation",
                instance: name.to_owned(),
                messages,
            });
        };
        Ok(Instance {
            instance,
            fmu: fmu.clone(),
            name: name.to_owned(),
            log,
            env,
            states: States::new(),
        })
    }

    #[inline(always)]
    fn raw(&self) -> abi::Instance {
        self.instance.as_ptr()
    }

    #[inline(always)]
    fn api(&self) -> &Functions<AsDeclared> {
        &self.fmu.shared.functions
    }

    #[inline(always)]
    fn check(&self, raw: c_int, function: &'static str, mark: u64) -> Result<Outcome, CallError> {
        self.log.check(raw, function, &self.name, mark)
    }

    /// The instance name.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The FMU this instance belongs to; its description is `fmu().description()`.
    pub fn fmu(&self) -> &Fmu {
        &self.fmu
    }

    /// The messages the FMU logged (the last `max_messages`): `log().snapshot()` copies them,
    /// `log().take()` removes them.
    pub fn log(&self) -> &LogBuffer {
        &self.log
    }

    /// `fmi3SetDebugLogging`; an empty `categories` means all.
    pub fn set_debug_logging(&mut self, on: bool, categories: &[&str]) -> Result<Outcome, Error> {
        let owned = c_strings(categories, "a log category")?;
        let ptrs: Vec<*const c_char> = owned.iter().map(|c| c.as_ptr()).collect();
        let mark = self.log.mark();
        // SAFETY: `ptrs` holds `ptrs.len()` strings alive for the call.
        let raw = unsafe {
            (self.api().set_debug_logging)(self.raw(), fmi3_bool(on), ptrs.len(), ptrs.as_ptr())
        };
        Ok(self.check(raw, "fmi3SetDebugLogging", mark)?)
    }

    /// `fmi3EnterInitializationMode(tolerance, startTime, stopTime)`.
    pub fn enter_initialization_mode(
        &mut self,
        tolerance: Option<f64>,
        start_time: f64,
        stop_time: Option<f64>,
    ) -> Result<Outcome, CallError> {
        let mark = self.log.mark();
        // SAFETY: plain values.
        let raw = unsafe {
            (self.api().enter_initialization_mode)(
                self.raw(),
                fmi3_bool(tolerance.is_some()),
                tolerance.unwrap_or(0.0),
                start_time,
                fmi3_bool(stop_time.is_some()),
                stop_time.unwrap_or(0.0),
            )
        };
        self.check(raw, "fmi3EnterInitializationMode", mark)
    }

    fn simple(
        &mut self,
        f: unsafe extern "C" fn(abi::Instance) -> c_int,
        function: &'static str,
    ) -> Result<Outcome, CallError> {
        let mark = self.log.mark();
        // SAFETY: resolved from this instance's library.
        let raw = unsafe { f(self.raw()) };
        self.check(raw, function, mark)
    }

    /// `fmi3ExitInitializationMode`.
    pub fn exit_initialization_mode(&mut self) -> Result<Outcome, CallError> {
        self.simple(
            self.api().exit_initialization_mode,
            "fmi3ExitInitializationMode",
        )
    }

    /// `fmi3Terminate`.
    pub fn terminate(&mut self) -> Result<Outcome, CallError> {
        self.simple(self.api().terminate, "fmi3Terminate")
    }

    /// `fmi3Reset`: back to the state right after instantiation.
    pub fn reset(&mut self) -> Result<Outcome, CallError> {
        self.simple(self.api().reset, "fmi3Reset")
    }

    /// `fmi3DoStep(t, h, noSetFMUStatePriorToCurrentPoint = true)` and its out-arguments.
    #[inline]
    pub fn do_step(&mut self, current_time: f64, step_size: f64) -> Result<StepResult, CallError> {
        let (mut event, mut terminate, mut early, mut last) = (0u8, 0u8, 0u8, current_time);
        let mark = self.log.mark();
        // SAFETY: the out-pointers are valid; any byte is a readable u8.
        let raw = unsafe {
            (self.api().do_step)(
                self.raw(),
                current_time,
                step_size,
                1,
                &mut event,
                &mut terminate,
                &mut early,
                &mut last,
            )
        };
        let outcome = self.check(raw, "fmi3DoStep", mark)?;
        Ok(StepResult {
            outcome,
            event_handling_needed: event != 0,
            terminate_simulation: terminate != 0,
            early_return: early != 0,
            last_successful_time: last,
        })
    }

    /// `fmi3GetFloat64`: the values of `vrs` (arrays row-major, one after the other) into
    /// `values`; `nValues` = `values.len()`, which the FMU checks against the variables' sizes
    /// (a mismatch is its `fmi3Error` with a logged reason). No allocation.
    #[inline]
    pub fn get_float64(
        &self,
        vrs: &[ValueReference],
        values: &mut [f64],
    ) -> Result<Outcome, CallError> {
        let mark = self.log.mark();
        // SAFETY: each pointer is valid for the length passed with it.
        let raw = unsafe {
            (self.api().get_float64)(
                self.raw(),
                vrs.as_ptr(),
                vrs.len(),
                values.as_mut_ptr(),
                values.len(),
            )
        };
        self.check(raw, "fmi3GetFloat64", mark)
    }

    /// `fmi3SetFloat64`, `nValues` = `values.len()`. No allocation.
    #[inline]
    pub fn set_float64(
        &mut self,
        vrs: &[ValueReference],
        values: &[f64],
    ) -> Result<Outcome, CallError> {
        let mark = self.log.mark();
        // SAFETY: as above.
        let raw = unsafe {
            (self.api().set_float64)(
                self.raw(),
                vrs.as_ptr(),
                vrs.len(),
                values.as_ptr(),
                values.len(),
            )
        };
        self.check(raw, "fmi3SetFloat64", mark)
    }

    /// `fmi3GetInt32`.
    pub fn get_int32(
        &self,
        vrs: &[ValueReference],
        values: &mut [i32],
    ) -> Result<Outcome, CallError> {
        let mark = self.log.mark();
        // SAFETY: as above.
        let raw = unsafe {
            (self.api().get_int32)(
                self.raw(),
                vrs.as_ptr(),
                vrs.len(),
                values.as_mut_ptr(),
                values.len(),
            )
        };
        self.check(raw, "fmi3GetInt32", mark)
    }

    /// `fmi3SetInt32`.
    pub fn set_int32(
        &mut self,
        vrs: &[ValueReference],
        values: &[i32],
    ) -> Result<Outcome, CallError> {
        let mark = self.log.mark();
        // SAFETY: as above.
        let raw = unsafe {
            (self.api().set_int32)(
                self.raw(),
                vrs.as_ptr(),
                vrs.len(),
                values.as_ptr(),
                values.len(),
            )
        };
        self.check(raw, "fmi3SetInt32", mark)
    }

    /// `fmi3GetInt64` (FMI 3.0 enumerations).
    pub fn get_int64(
        &self,
        vrs: &[ValueReference],
        values: &mut [i64],
    ) -> Result<Outcome, CallError> {
        let mark = self.log.mark();
        // SAFETY: as above.
        let raw = unsafe {
            (self.api().get_int64)(
                self.raw(),
                vrs.as_ptr(),
                vrs.len(),
                values.as_mut_ptr(),
                values.len(),
            )
        };
        self.check(raw, "fmi3GetInt64", mark)
    }

    /// `fmi3SetInt64` (FMI 3.0 enumerations).
    pub fn set_int64(
        &mut self,
        vrs: &[ValueReference],
        values: &[i64],
    ) -> Result<Outcome, CallError> {
        let mark = self.log.mark();
        // SAFETY: as above.
        let raw = unsafe {
            (self.api().set_int64)(
                self.raw(),
                vrs.as_ptr(),
                vrs.len(),
                values.as_ptr(),
                values.len(),
            )
        };
        self.check(raw, "fmi3SetInt64", mark)
    }

    /// `fmi3GetBoolean`, read as bytes (any byte the FMU writes is safe) and then as `!= 0`.
    pub fn get_boolean(
        &self,
        vrs: &[ValueReference],
        values: &mut [bool],
    ) -> Result<Outcome, CallError> {
        let mut bytes = vec![0u8; values.len()];
        let mark = self.log.mark();
        // SAFETY: as above.
        let raw = unsafe {
            (self.api().get_boolean)(
                self.raw(),
                vrs.as_ptr(),
                vrs.len(),
                bytes.as_mut_ptr(),
                bytes.len(),
            )
        };
        let outcome = self.check(raw, "fmi3GetBoolean", mark)?;
        for (v, b) in values.iter_mut().zip(bytes) {
            *v = b != 0;
        }
        Ok(outcome)
    }

    /// `fmi3SetBoolean`.
    pub fn set_boolean(
        &mut self,
        vrs: &[ValueReference],
        values: &[bool],
    ) -> Result<Outcome, CallError> {
        let bytes: Vec<u8> = values.iter().map(|&b| fmi3_bool(b)).collect();
        let mark = self.log.mark();
        // SAFETY: as above.
        let raw = unsafe {
            (self.api().set_boolean)(
                self.raw(),
                vrs.as_ptr(),
                vrs.len(),
                bytes.as_ptr(),
                bytes.len(),
            )
        };
        self.check(raw, "fmi3SetBoolean", mark)
    }

    /// `fmi3GetString`: `n_values` strings, copied before the next call.
    pub fn get_string(
        &self,
        vrs: &[ValueReference],
        n_values: usize,
    ) -> Result<Vec<String>, CallError> {
        let mut ptrs: Vec<*const c_char> = vec![ptr::null(); n_values];
        let mark = self.log.mark();
        // SAFETY: as above.
        let raw = unsafe {
            (self.api().get_string)(
                self.raw(),
                vrs.as_ptr(),
                vrs.len(),
                ptrs.as_mut_ptr(),
                n_values,
            )
        };
        self.check(raw, "fmi3GetString", mark)?;
        // SAFETY: NULL or strings owned by the FMU, valid until its next call.
        Ok(ptrs
            .iter()
            .map(|&p| unsafe { crate::fmu::c_text(p) })
            .collect())
    }

    /// `fmi3SetString`.
    pub fn set_string(
        &mut self,
        vrs: &[ValueReference],
        values: &[&str],
    ) -> Result<Outcome, Error> {
        let owned = c_strings(values, "a String value")?;
        let ptrs: Vec<*const c_char> = owned.iter().map(|c| c.as_ptr()).collect();
        let mark = self.log.mark();
        // SAFETY: `ptrs` holds `ptrs.len()` strings alive for the call.
        let raw = unsafe {
            (self.api().set_string)(
                self.raw(),
                vrs.as_ptr(),
                vrs.len(),
                ptrs.as_ptr(),
                ptrs.len(),
            )
        };
        Ok(self.check(raw, "fmi3SetString", mark)?)
    }

    // ----- FMU states ------------------------------------------------------------------

    fn require(&self, serialize: bool, function: &'static str) -> Result<(), Error> {
        let cs = &self.fmu.description().co_simulation;
        let (flag, claimed) = if serialize {
            ("canSerializeFMUState", cs.can_serialize_fmu_state)
        } else {
            ("canGetAndSetFMUState", cs.can_get_and_set_fmu_state)
        };
        if claimed {
            Ok(())
        } else {
            Err(Error::Unsupported {
                function,
                reason: format!("modelDescription.xml does not declare {flag}=\"true\""),
            })
        }
    }

    /// `fmi3GetFMUState` into a new state.
    pub fn get_fmu_state(&mut self) -> Result<FmuState, Error> {
        self.require(false, "fmi3GetFMUState")?;
        let mut p: abi::FmuState = ptr::null_mut();
        let mark = self.log.mark();
        // SAFETY: *p == NULL asks for a new state.
        let raw = unsafe { (self.api().get_fmu_state)(self.raw(), &mut p) };
        self.check(raw, "fmi3GetFMUState", mark)?;
        self.states.adopt(p, "fmi3GetFMUState", &self.name)
    }

    /// `fmi3SetFMUState`: restore a state of this instance.
    pub fn set_fmu_state(&mut self, state: &FmuState) -> Result<Outcome, Error> {
        self.states.check(state)?;
        self.require(false, "fmi3SetFMUState")?;
        let mark = self.log.mark();
        // SAFETY: a live state of this instance.
        let raw = unsafe { (self.api().set_fmu_state)(self.raw(), state.ptr()) };
        Ok(self.check(raw, "fmi3SetFMUState", mark)?)
    }

    /// `fmi3FreeFMUState`.
    pub fn free_fmu_state(&mut self, state: FmuState) -> Result<Outcome, Error> {
        self.states.check(&state)?;
        let mut p = self.states.forget(state);
        let mark = self.log.mark();
        // SAFETY: a live state of this instance, no longer tracked.
        let raw = unsafe { (self.api().free_fmu_state)(self.raw(), &mut p) };
        Ok(self.check(raw, "fmi3FreeFMUState", mark)?)
    }

    /// `fmi3SerializedFMUStateSize` + `fmi3SerializeFMUState`.
    pub fn serialize_fmu_state(&mut self, state: &FmuState) -> Result<Vec<u8>, Error> {
        self.states.check(state)?;
        self.require(true, "fmi3SerializeFMUState")?;
        let mut size = 0usize;
        let mark = self.log.mark();
        // SAFETY: a live state; a valid out-pointer.
        let raw =
            unsafe { (self.api().serialized_fmu_state_size)(self.raw(), state.ptr(), &mut size) };
        self.check(raw, "fmi3SerializedFMUStateSize", mark)?;
        let mut bytes = vec![0u8; size];
        let mark = self.log.mark();
        // SAFETY: `bytes` has `size` bytes.
        let raw = unsafe {
            (self.api().serialize_fmu_state)(self.raw(), state.ptr(), bytes.as_mut_ptr(), size)
        };
        self.check(raw, "fmi3SerializeFMUState", mark)?;
        Ok(bytes)
    }

    /// `fmi3DeserializeFMUState` into a new state of this instance.
    pub fn deserialize_fmu_state(&mut self, bytes: &[u8]) -> Result<FmuState, Error> {
        self.require(true, "fmi3DeserializeFMUState")?;
        let mut p: abi::FmuState = ptr::null_mut();
        let mark = self.log.mark();
        // SAFETY: `bytes` is readable for its length; *p == NULL asks for a new state.
        let raw = unsafe {
            (self.api().deserialize_fmu_state)(self.raw(), bytes.as_ptr(), bytes.len(), &mut p)
        };
        self.check(raw, "fmi3DeserializeFMUState", mark)?;
        self.states.adopt(p, "fmi3DeserializeFMUState", &self.name)
    }
}

impl Drop for Instance {
    fn drop(&mut self) {
        let f = *self.api();
        for mut p in self.states.drain() {
            // SAFETY: live states of this instance; the status cannot be acted on here.
            unsafe { (f.free_fmu_state)(self.instance.as_ptr(), &mut p) };
        }
        // SAFETY: freed exactly once; the environment only after the FMU let go of it.
        unsafe {
            (f.free_instance)(self.instance.as_ptr());
            drop(Box::from_raw(self.env));
        }
        self.fmu
            .shared
            .live_instances
            .fetch_sub(1, Ordering::AcqRel);
    }
}

impl std::fmt::Debug for Instance {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Instance")
            .field("name", &self.name)
            .field("model", &self.fmu.description().model_name)
            .field("live_states", &self.states.len())
            .finish_non_exhaustive()
    }
}

fn c_strings(values: &[&str], what: &'static str) -> Result<Vec<CString>, Error> {
    values
        .iter()
        .map(|v| CString::new(*v).map_err(|_| Error::NulInString { what }))
        .collect()
}
