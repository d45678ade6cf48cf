//! One FMU instance (`fmi2Component`) and its FMU states.

use std::ffi::{CStr, CString, c_char, c_int, c_void};
use std::ptr::{self, NonNull};
use std::sync::Arc;
use std::sync::atomic::Ordering;

use fmi_import::{
    CallError, Echo, Error, FmuState, LogBuffer, LogMessage, Outcome, States, Status,
};

use crate::description::{ModelDescription, ValueReference};
use crate::ffi::{
    self, CallbackFunctions, FMI2_CO_SIMULATION, FMI2_DO_STEP_STATUS, FMI2_FALSE,
    FMI2_LAST_SUCCESSFUL_TIME, FMI2_PENDING_STATUS, FMI2_TERMINATED, FMI2_TRUE, FmuStatePtr,
    RawStatus,
};
use crate::fmu::Fmu;
use crate::logging::{LogEnv, fmi2_import_c_logger};

/// How to create an instance.
#[derive(Debug, Clone)]
pub struct InstanceOptions {
    /// `loggingOn` of `fmi2Instantiate` (default true: many FMUs log the reason for an
    /// `fmi2Error` only when debug logging is on).
    pub logging_on: bool,
    /// When set (and `logging_on`), `fmi2SetDebugLogging` is called right after
    /// instantiation with these categories only.
    pub categories: Option<Vec<String>>,
    /// `visible` of `fmi2Instantiate` (default false).
    pub visible: bool,
    /// Also print or forward messages as they arrive (default: only collect).
    pub echo: Echo,
    /// How many messages the instance keeps; older ones are dropped (default 1000).
    pub max_messages: usize,
}

impl Default for InstanceOptions {
    fn default() -> Self {
        InstanceOptions {
            logging_on: true,
            categories: None,
            visible: false,
            echo: Echo::Off,
            max_messages: 1000,
        }
    }
}

/// An instantiated FMI 2.0 Co-Simulation slave.
///
/// Freed (`fmi2FreeInstance`) on drop; holds the [`Fmu`] (library and unpacked directory)
/// alive meanwhile. `Send` — an instance may move to another thread — but not `Sync`: FMI
/// 2.0 does not allow concurrent calls on one instance, and state-changing calls take
/// `&mut self`.
///
/// Every call returns `Ok(Outcome)` for `fmi2OK`/`fmi2Warning` (and `fmi2Pending` from
/// [`do_step`](Self::do_step)), and `Err(CallError)` otherwise, carrying the status, the
/// function name and the messages the FMU logged during the call.
pub struct Instance {
    component: NonNull<c_void>,
    fmu: Fmu,
    name: String,
    log: Arc<LogBuffer>,
    /// Box::into_raw'd; the FMU holds pointers to both until fmi2FreeInstance.
    env: *mut LogEnv,
    callbacks: *mut CallbackFunctions,
    /// FMU states created by this instance and not yet freed.
    states: States,
}

// SAFETY: the component, the callback struct and the log environment are owned by this
// value and used only through it; FMI 2.0 permits calling an instance from a thread other
// than the one that created it as long as calls are not concurrent, which `!Sync` ensures.
unsafe impl Send for Instance {}

/// Booleans are converted in chunks of this size on the stack (no allocation).
const BOOL_CHUNK: usize = 64;

impl Instance {
    pub(crate) fn new(fmu: &Fmu, name: &str, options: &InstanceOptions) -> Result<Self, Error> {
        let shared = &fmu.shared;
        let cs = &shared.description.co_simulation;
        let name_c = CString::new(name).map_err(|_| Error::NulInString {
            what: "the instance name",
        })?;
        let categories: Vec<CString> = match &options.categories {
            Some(list) => list
                .iter()
                .map(|c| {
                    CString::new(c.as_str()).map_err(|_| Error::NulInString {
                        what: "a log category",
                    })
                })
                .collect::<Result<_, _>>()?,
            None => Vec::new(),
        };

        let previous = shared.live_instances.fetch_add(1, Ordering::AcqRel);
        if cs.can_be_instantiated_only_once_per_process && previous > 0 {
            shared.live_instances.fetch_sub(1, Ordering::AcqRel);
            return Err(Error::OnlyOncePerProcess {
                model_identifier: cs.model_identifier.clone(),
            });
        }

        let log = Arc::new(LogBuffer::new(options.max_messages, options.echo.clone()));
        let env = Box::into_raw(Box::new(LogEnv::new(log.clone())));
        let callbacks = Box::into_raw(Box::new(CallbackFunctions {
            logger: Some(fmi2_import_c_logger),
            allocate_memory: Some(ffi::calloc),
            free_memory: Some(ffi::free),
            step_finished: None,
            component_environment: env.cast(),
        }));

        // SAFETY: all strings are NUL-terminated and outlive the call; `callbacks` and the
        // environment it points at stay valid until after fmi2FreeInstance (see Drop).
        let component = unsafe {
            (shared.api.instantiate)(
                name_c.as_ptr(),
                FMI2_CO_SIMULATION,
                shared.guid.as_ptr(),
                shared.resource_uri.as_ptr(),
                callbacks,
                fmi2_bool(options.visible),
                fmi2_bool(options.logging_on),
            )
        };
        let Some(component) = NonNull::new(component) else {
            let messages = log.take();
            // SAFETY: the FMU returned no instance, so nothing refers to these any more.
            unsafe {
                drop(Box::from_raw(callbacks));
                drop(Box::from_raw(env));
            }
            shared.live_instances.fetch_sub(1, Ordering::AcqRel);
            return Err(Error::Instantiate {
                function: "fmi2Instantiate",
                instance: name.to_owned(),
                messages,
            });
        };

        let mut instance = Instance {
            component,
            fmu: fmu.clone(),
            name: name.to_owned(),
            log,
            env,
            callbacks,
            states: States::new(),
        };
        if options.logging_on && options.categories.is_some() {
            let refs: Vec<&str> = categories.iter().filter_map(|c| c.to_str().ok()).collect();
            instance.set_debug_logging(true, &refs)?;
        }
        Ok(instance)
    }

    #[inline(always)]
    fn raw(&self) -> ffi::Component {
        self.component.as_ptr()
    }

    #[inline(always)]
    fn api(&self) -> &ffi::Api {
        &self.fmu.shared.api
    }

    /// Maps a returned status; `fmi2Pending` is an error except from `fmi2DoStep`.
    #[inline(always)]
    fn check(
        &self,
        raw: RawStatus,
        function: &'static str,
        mark: u64,
    ) -> Result<Outcome, CallError> {
        self.log.check(raw, function, &self.name, mark)
    }

    /// The name given to `fmi2Instantiate`.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The FMU this instance belongs to.
    pub fn fmu(&self) -> &Fmu {
        &self.fmu
    }

    /// Shorthand for `self.fmu().description()`.
    pub fn description(&self) -> &ModelDescription {
        &self.fmu.shared.description
    }

    /// The messages the FMU logged (the last `max_messages`): `log().snapshot()` copies them,
    /// `log().take()` removes them.
    pub fn log(&self) -> &LogBuffer {
        &self.log
    }

    /// A copy of the messages collected so far (at most `max_messages`, oldest first).
    pub fn messages(&self) -> Vec<LogMessage> {
        self.log.snapshot()
    }

    /// The messages collected so far, removing them from the instance.
    pub fn take_messages(&mut self) -> Vec<LogMessage> {
        self.log.take()
    }

    /// `fmi2SetDebugLogging`. An empty `categories` means all categories.
    pub fn set_debug_logging(
        &mut self,
        logging_on: bool,
        categories: &[&str],
    ) -> Result<Outcome, Error> {
        let owned: Vec<CString> = categories
            .iter()
            .map(|c| {
                CString::new(*c).map_err(|_| Error::NulInString {
                    what: "a log category",
                })
            })
            .collect::<Result<_, _>>()?;
        let ptrs: Vec<*const c_char> = owned.iter().map(|c| c.as_ptr()).collect();
        let mark = self.log.mark();
        // SAFETY: `ptrs` holds `ptrs.len()` valid strings for the duration of the call.
        let raw = unsafe {
            (self.api().set_debug_logging)(
                self.raw(),
                fmi2_bool(logging_on),
                ptrs.len(),
                if ptrs.is_empty() {
                    ptr::null()
                } else {
                    ptrs.as_ptr()
                },
            )
        };
        Ok(self.check(raw, "fmi2SetDebugLogging", mark)?)
    }

    /// `fmi2SetupExperiment`.
    pub fn setup_experiment(
        &mut self,
        tolerance: Option<f64>,
        start_time: f64,
        stop_time: Option<f64>,
    ) -> Result<Outcome, CallError> {
        let mark = self.log.mark();
        // SAFETY: plain values.
        let raw = unsafe {
            (self.api().setup_experiment)(
                self.raw(),
                fmi2_bool(tolerance.is_some()),
                tolerance.unwrap_or(0.0),
                start_time,
                fmi2_bool(stop_time.is_some()),
                stop_time.unwrap_or(0.0),
            )
        };
        self.check(raw, "fmi2SetupExperiment", mark)
    }

    fn simple(
        &mut self,
        f: ffi::ComponentOnly,
        function: &'static str,
    ) -> Result<Outcome, CallError> {
        let mark = self.log.mark();
        // SAFETY: `f` was resolved from this instance's library.
        let raw = unsafe { f(self.raw()) };
        self.check(raw, function, mark)
    }

    /// `fmi2EnterInitializationMode`.
    pub fn enter_initialization_mode(&mut self) -> Result<Outcome, CallError> {
        self.simple(
            self.api().enter_initialization_mode,
            "fmi2EnterInitializationMode",
        )
    }

    /// `fmi2ExitInitializationMode`.
    pub fn exit_initialization_mode(&mut self) -> Result<Outcome, CallError> {
        self.simple(
            self.api().exit_initialization_mode,
            "fmi2ExitInitializationMode",
        )
    }

    /// `fmi2Terminate`.
    pub fn terminate(&mut self) -> Result<Outcome, CallError> {
        self.simple(self.api().terminate, "fmi2Terminate")
    }

    /// `fmi2Reset`: back to the state right after instantiation.
    pub fn reset(&mut self) -> Result<Outcome, CallError> {
        self.simple(self.api().reset, "fmi2Reset")
    }

    /// `fmi2GetReal`: `values[i]` ← variable `vrs[i]`. No allocation.
    ///
    /// # Panics
    /// If the slices differ in length.
    #[inline]
    pub fn get_real(
        &self,
        vrs: &[ValueReference],
        values: &mut [f64],
    ) -> Result<Outcome, CallError> {
        assert_eq!(
            vrs.len(),
            values.len(),
            "fmi2GetReal: one value per reference"
        );
        let mark = self.log.mark();
        // SAFETY: both slices have `vrs.len()` elements.
        let raw = unsafe {
            (self.api().get_real)(self.raw(), vrs.as_ptr(), vrs.len(), values.as_mut_ptr())
        };
        self.check(raw, "fmi2GetReal", mark)
    }

    /// `fmi2SetReal`: variable `vrs[i]` ← `values[i]`. No allocation.
    ///
    /// # Panics
    /// If the slices differ in length.
    #[inline]
    pub fn set_real(
        &mut self,
        vrs: &[ValueReference],
        values: &[f64],
    ) -> Result<Outcome, CallError> {
        assert_eq!(
            vrs.len(),
            values.len(),
            "fmi2SetReal: one value per reference"
        );
        let mark = self.log.mark();
        // SAFETY: both slices have `vrs.len()` elements.
        let raw =
            unsafe { (self.api().set_real)(self.raw(), vrs.as_ptr(), vrs.len(), values.as_ptr()) };
        self.check(raw, "fmi2SetReal", mark)
    }

    /// `fmi2GetInteger` (also for Enumeration variables). No allocation.
    ///
    /// # Panics
    /// If the slices differ in length.
    pub fn get_integer(
        &self,
        vrs: &[ValueReference],
        values: &mut [i32],
    ) -> Result<Outcome, CallError> {
        assert_eq!(
            vrs.len(),
            values.len(),
            "fmi2GetInteger: one value per reference"
        );
        let mark = self.log.mark();
        // SAFETY: both slices have `vrs.len()` elements; fmi2Integer is a C int (i32).
        let raw = unsafe {
            (self.api().get_integer)(self.raw(), vrs.as_ptr(), vrs.len(), values.as_mut_ptr())
        };
        self.check(raw, "fmi2GetInteger", mark)
    }

    /// `fmi2SetInteger` (also for Enumeration variables). No allocation.
    ///
    /// # Panics
    /// If the slices differ in length.
    pub fn set_integer(
        &mut self,
        vrs: &[ValueReference],
        values: &[i32],
    ) -> Result<Outcome, CallError> {
        assert_eq!(
            vrs.len(),
            values.len(),
            "fmi2SetInteger: one value per reference"
        );
        let mark = self.log.mark();
        // SAFETY: both slices have `vrs.len()` elements.
        let raw = unsafe {
            (self.api().set_integer)(self.raw(), vrs.as_ptr(), vrs.len(), values.as_ptr())
        };
        self.check(raw, "fmi2SetInteger", mark)
    }

    /// `fmi2GetBoolean`. Converts through a stack buffer (one FMI call per 64 values).
    ///
    /// # Panics
    /// If the slices differ in length.
    pub fn get_boolean(
        &self,
        vrs: &[ValueReference],
        values: &mut [bool],
    ) -> Result<Outcome, CallError> {
        assert_eq!(
            vrs.len(),
            values.len(),
            "fmi2GetBoolean: one value per reference"
        );
        let mut outcome = Outcome::Ok;
        let mut raw_values = [FMI2_FALSE; BOOL_CHUNK];
        for (vr_chunk, out_chunk) in vrs.chunks(BOOL_CHUNK).zip(values.chunks_mut(BOOL_CHUNK)) {
            let n = vr_chunk.len();
            let mark = self.log.mark();
            // SAFETY: `raw_values` has room for `n` ≤ BOOL_CHUNK values.
            let raw = unsafe {
                (self.api().get_boolean)(self.raw(), vr_chunk.as_ptr(), n, raw_values.as_mut_ptr())
            };
            outcome = worse(outcome, self.check(raw, "fmi2GetBoolean", mark)?);
            for (out, &v) in out_chunk.iter_mut().zip(&raw_values[..n]) {
                *out = v != FMI2_FALSE;
            }
        }
        Ok(outcome)
    }

    /// `fmi2SetBoolean`. Converts through a stack buffer (one FMI call per 64 values).
    ///
    /// # Panics
    /// If the slices differ in length.
    pub fn set_boolean(
        &mut self,
        vrs: &[ValueReference],
        values: &[bool],
    ) -> Result<Outcome, CallError> {
        assert_eq!(
            vrs.len(),
            values.len(),
            "fmi2SetBoolean: one value per reference"
        );
        let mut outcome = Outcome::Ok;
        let mut raw_values = [FMI2_FALSE; BOOL_CHUNK];
        for (vr_chunk, in_chunk) in vrs.chunks(BOOL_CHUNK).zip(values.chunks(BOOL_CHUNK)) {
            let n = vr_chunk.len();
            for (slot, &v) in raw_values.iter_mut().zip(in_chunk) {
                *slot = fmi2_bool(v);
            }
            let mark = self.log.mark();
            // SAFETY: `raw_values[..n]` is initialised.
            let raw = unsafe {
                (self.api().set_boolean)(self.raw(), vr_chunk.as_ptr(), n, raw_values.as_ptr())
            };
            outcome = worse(outcome, self.check(raw, "fmi2SetBoolean", mark)?);
        }
        Ok(outcome)
    }

    /// `fmi2GetString`: copies the FMU's strings (which are only valid until its next call).
    ///
    /// # Panics
    /// If the slices differ in length.
    pub fn get_string(
        &self,
        vrs: &[ValueReference],
        values: &mut [String],
    ) -> Result<Outcome, CallError> {
        assert_eq!(
            vrs.len(),
            values.len(),
            "fmi2GetString: one value per reference"
        );
        let mut ptrs: Vec<*const c_char> = vec![ptr::null(); vrs.len()];
        let mark = self.log.mark();
        // SAFETY: `ptrs` has `vrs.len()` slots.
        let raw = unsafe {
            (self.api().get_string)(self.raw(), vrs.as_ptr(), vrs.len(), ptrs.as_mut_ptr())
        };
        let outcome = self.check(raw, "fmi2GetString", mark)?;
        for (out, &p) in values.iter_mut().zip(&ptrs) {
            out.clear();
            if !p.is_null() {
                // SAFETY: the FMU returned NUL-terminated strings, valid until its next call.
                out.push_str(&unsafe { CStr::from_ptr(p) }.to_string_lossy());
            }
        }
        Ok(outcome)
    }

    /// `fmi2SetString`.
    ///
    /// # Panics
    /// If the slices differ in length.
    pub fn set_string(
        &mut self,
        vrs: &[ValueReference],
        values: &[&str],
    ) -> Result<Outcome, Error> {
        assert_eq!(
            vrs.len(),
            values.len(),
            "fmi2SetString: one value per reference"
        );
        let owned: Vec<CString> = values
            .iter()
            .map(|v| {
                CString::new(*v).map_err(|_| Error::NulInString {
                    what: "a String value",
                })
            })
            .collect::<Result<_, _>>()?;
        let ptrs: Vec<*const c_char> = owned.iter().map(|c| c.as_ptr()).collect();
        let mark = self.log.mark();
        // SAFETY: `ptrs` holds `vrs.len()` valid strings for the duration of the call.
        let raw =
            unsafe { (self.api().set_string)(self.raw(), vrs.as_ptr(), vrs.len(), ptrs.as_ptr()) };
        Ok(self.check(raw, "fmi2SetString", mark)?)
    }

    /// `fmi2DoStep(t, h, noSetFMUStatePriorToCurrentPoint = true)`.
    #[inline]
    pub fn do_step(&mut self, current_time: f64, step_size: f64) -> Result<Outcome, CallError> {
        self.do_step_with(current_time, step_size, true)
    }

    /// `fmi2DoStep` with an explicit `noSetFMUStatePriorToCurrentPoint` (false when the
    /// master may roll back to an earlier state with [`set_fmu_state`](Self::set_fmu_state)).
    #[inline]
    pub fn do_step_with(
        &mut self,
        current_time: f64,
        step_size: f64,
        no_set_fmu_state_prior: bool,
    ) -> Result<Outcome, CallError> {
        let mark = self.log.mark();
        // SAFETY: plain values.
        let raw = unsafe {
            (self.api().do_step)(
                self.raw(),
                current_time,
                step_size,
                fmi2_bool(no_set_fmu_state_prior),
            )
        };
        if raw == 5 {
            return Ok(Outcome::Pending);
        }
        self.check(raw, "fmi2DoStep", mark)
    }

    fn optional<T>(f: Option<T>, function: &'static str) -> Result<T, Error> {
        f.ok_or_else(|| Error::Unsupported {
            function,
            reason: format!("the binary does not export {function}"),
        })
    }

    /// `fmi2CancelStep` (asynchronous FMUs).
    pub fn cancel_step(&mut self) -> Result<Outcome, Error> {
        let f = Self::optional(self.api().cancel_step, "fmi2CancelStep")?;
        Ok(self.simple(f, "fmi2CancelStep")?)
    }

    /// `fmi2GetStatus(fmi2DoStepStatus)`: the status of an asynchronous step that returned
    /// [`Outcome::Pending`].
    pub fn do_step_status(&self) -> Result<Status, Error> {
        let f = Self::optional(self.api().get_status, "fmi2GetStatus")?;
        let mut value: c_int = 0;
        let mark = self.log.mark();
        // SAFETY: `value` is a valid out-pointer.
        let raw = unsafe { f(self.raw(), FMI2_DO_STEP_STATUS, &mut value) };
        self.check(raw, "fmi2GetStatus", mark)?;
        Ok(Status::from_raw(value))
    }

    /// `fmi2GetStringStatus(fmi2PendingStatus)`: what a pending step is doing.
    pub fn pending_status(&self) -> Result<String, Error> {
        let f = Self::optional(self.api().get_string_status, "fmi2GetStringStatus")?;
        let mut value: *const c_char = ptr::null();
        let mark = self.log.mark();
        // SAFETY: `value` is a valid out-pointer.
        let raw = unsafe { f(self.raw(), FMI2_PENDING_STATUS, &mut value) };
        self.check(raw, "fmi2GetStringStatus", mark)?;
        Ok(if value.is_null() {
            String::new()
        } else {
            // SAFETY: a NUL-terminated string owned by the FMU, read before its next call.
            unsafe { CStr::from_ptr(value) }
                .to_string_lossy()
                .into_owned()
        })
    }

    /// `fmi2GetRealStatus(fmi2LastSuccessfulTime)`: after a discarded step, the time the
    /// FMU reached.
    pub fn last_successful_time(&self) -> Result<f64, Error> {
        let f = Self::optional(self.api().get_real_status, "fmi2GetRealStatus")?;
        let mut value = 0.0;
        let mark = self.log.mark();
        // SAFETY: `value` is a valid out-pointer.
        let raw = unsafe { f(self.raw(), FMI2_LAST_SUCCESSFUL_TIME, &mut value) };
        self.check(raw, "fmi2GetRealStatus", mark)?;
        Ok(value)
    }

    /// `fmi2GetBooleanStatus(fmi2Terminated)`: after `fmi2Discard` from a step, whether the
    /// FMU wants the simulation to end.
    pub fn terminated(&self) -> Result<bool, Error> {
        let f = Self::optional(self.api().get_boolean_status, "fmi2GetBooleanStatus")?;
        let mut value: c_int = FMI2_FALSE;
        let mark = self.log.mark();
        // SAFETY: `value` is a valid out-pointer.
        let raw = unsafe { f(self.raw(), FMI2_TERMINATED, &mut value) };
        self.check(raw, "fmi2GetBooleanStatus", mark)?;
        Ok(value != FMI2_FALSE)
    }

    /// `fmi2GetDirectionalDerivative`: `dv_unknown = (∂unknown/∂known) · dv_known`.
    ///
    /// # Panics
    /// If `unknown`/`dv_unknown` or `known`/`dv_known` differ in length.
    pub fn get_directional_derivative(
        &self,
        unknown: &[ValueReference],
        known: &[ValueReference],
        dv_known: &[f64],
        dv_unknown: &mut [f64],
    ) -> Result<Outcome, Error> {
        assert_eq!(unknown.len(), dv_unknown.len());
        assert_eq!(known.len(), dv_known.len());
        let f = Self::optional(
            self.api().get_directional_derivative,
            "fmi2GetDirectionalDerivative",
        )?;
        let mark = self.log.mark();
        // SAFETY: slice lengths checked above.
        let raw = unsafe {
            f(
                self.raw(),
                unknown.as_ptr(),
                unknown.len(),
                known.as_ptr(),
                known.len(),
                dv_known.as_ptr(),
                dv_unknown.as_mut_ptr(),
            )
        };
        Ok(self.check(raw, "fmi2GetDirectionalDerivative", mark)?)
    }

    /// `fmi2SetRealInputDerivatives` (FMUs with `canInterpolateInputs`).
    ///
    /// # Panics
    /// If the slices differ in length.
    pub fn set_real_input_derivatives(
        &mut self,
        vrs: &[ValueReference],
        orders: &[i32],
        values: &[f64],
    ) -> Result<Outcome, Error> {
        assert!(vrs.len() == orders.len() && vrs.len() == values.len());
        let f = Self::optional(
            self.api().set_real_input_derivatives,
            "fmi2SetRealInputDerivatives",
        )?;
        let mark = self.log.mark();
        // SAFETY: slice lengths checked above.
        let raw = unsafe {
            f(
                self.raw(),
                vrs.as_ptr(),
                vrs.len(),
                orders.as_ptr(),
                values.as_ptr(),
            )
        };
        Ok(self.check(raw, "fmi2SetRealInputDerivatives", mark)?)
    }

    /// `fmi2GetRealOutputDerivatives` (FMUs with `maxOutputDerivativeOrder` > 0).
    ///
    /// # Panics
    /// If the slices differ in length.
    pub fn get_real_output_derivatives(
        &self,
        vrs: &[ValueReference],
        orders: &[i32],
        values: &mut [f64],
    ) -> Result<Outcome, Error> {
        assert!(vrs.len() == orders.len() && vrs.len() == values.len());
        let f = Self::optional(
            self.api().get_real_output_derivatives,
            "fmi2GetRealOutputDerivatives",
        )?;
        let mark = self.log.mark();
        // SAFETY: slice lengths checked above.
        let raw = unsafe {
            f(
                self.raw(),
                vrs.as_ptr(),
                vrs.len(),
                orders.as_ptr(),
                values.as_mut_ptr(),
            )
        };
        Ok(self.check(raw, "fmi2GetRealOutputDerivatives", mark)?)
    }

    // ----- FMU states ------------------------------------------------------------------

    fn state_fn<T>(&self, f: Option<T>, function: &'static str) -> Result<T, Error> {
        let cs = &self.description().co_simulation;
        let (flag, claimed) = if function.contains("erializ") {
            ("canSerializeFMUstate", cs.can_serialize_fmu_state)
        } else {
            ("canGetAndSetFMUstate", cs.can_get_and_set_fmu_state)
        };
        if !claimed {
            return Err(Error::Unsupported {
                function,
                reason: format!("modelDescription.xml does not declare {flag}=\"true\""),
            });
        }
        Self::optional(f, function)
    }

    /// `fmi2GetFMUstate` into a new state.
    pub fn get_fmu_state(&mut self) -> Result<FmuState, Error> {
        let f = self.state_fn(self.api().get_fmu_state, "fmi2GetFMUstate")?;
        let mut p: FmuStatePtr = ptr::null_mut();
        let mark = self.log.mark();
        // SAFETY: *p == NULL asks the FMU for a new state.
        let raw = unsafe { f(self.raw(), &mut p) };
        self.check(raw, "fmi2GetFMUstate", mark)?;
        self.states.adopt(p, "fmi2GetFMUstate", &self.name)
    }

    /// `fmi2GetFMUstate` overwriting an existing state of this instance.
    pub fn update_fmu_state(&mut self, state: &mut FmuState) -> Result<Outcome, Error> {
        self.states.check(state)?;
        let f = self.state_fn(self.api().get_fmu_state, "fmi2GetFMUstate")?;
        let mut p = state.ptr();
        let mark = self.log.mark();
        // SAFETY: `p` is a live state of this instance; the FMU overwrites it in place.
        let raw = unsafe { f(self.raw(), &mut p) };
        let outcome = self.check(raw, "fmi2GetFMUstate", mark)?;
        // The FMU may have replaced the state object: track the new pointer.
        self.states.replace(state, p);
        Ok(outcome)
    }

    /// `fmi2SetFMUstate`: restore a state of this instance.
    pub fn set_fmu_state(&mut self, state: &FmuState) -> Result<Outcome, Error> {
        self.states.check(state)?;
        let f = self.state_fn(self.api().set_fmu_state, "fmi2SetFMUstate")?;
        let mark = self.log.mark();
        // SAFETY: a live state of this instance.
        let raw = unsafe { f(self.raw(), state.ptr()) };
        Ok(self.check(raw, "fmi2SetFMUstate", mark)?)
    }

    /// `fmi2FreeFMUstate`.
    pub fn free_fmu_state(&mut self, state: FmuState) -> Result<Outcome, Error> {
        self.states.check(&state)?;
        let f = self.state_fn(self.api().free_fmu_state, "fmi2FreeFMUstate")?;
        let mut p = self.states.forget(state);
        let mark = self.log.mark();
        // SAFETY: a live state of this instance, no longer tracked.
        let raw = unsafe { f(self.raw(), &mut p) };
        Ok(self.check(raw, "fmi2FreeFMUstate", mark)?)
    }

    /// `fmi2SerializedFMUstateSize` + `fmi2SerializeFMUstate`.
    pub fn serialize_fmu_state(&mut self, state: &FmuState) -> Result<Vec<u8>, Error> {
        self.states.check(state)?;
        let size_fn = self.state_fn(
            self.api().serialized_fmu_state_size,
            "fmi2SerializedFMUstateSize",
        )?;
        let serialize = self.state_fn(self.api().serialize_fmu_state, "fmi2SerializeFMUstate")?;
        let mut size = 0usize;
        let mark = self.log.mark();
        // SAFETY: a live state; `size` is a valid out-pointer.
        let raw = unsafe { size_fn(self.raw(), state.ptr(), &mut size) };
        self.check(raw, "fmi2SerializedFMUstateSize", mark)?;
        let mut bytes = vec![0u8; size];
        let mark = self.log.mark();
        // SAFETY: `bytes` has `size` bytes.
        let raw = unsafe { serialize(self.raw(), state.ptr(), bytes.as_mut_ptr().cast(), size) };
        self.check(raw, "fmi2SerializeFMUstate", mark)?;
        Ok(bytes)
    }

    /// `fmi2DeSerializeFMUstate` into a new state of this instance.
    pub fn deserialize_fmu_state(&mut self, bytes: &[u8]) -> Result<FmuState, Error> {
        let f = self.state_fn(self.api().de_serialize_fmu_state, "fmi2DeSerializeFMUstate")?;
        let mut p: FmuStatePtr = ptr::null_mut();
        let mark = self.log.mark();
        // SAFETY: `bytes` is readable for its length; *p == NULL asks for a new state.
        let raw = unsafe { f(self.raw(), bytes.as_ptr().cast(), bytes.len(), &mut p) };
        self.check(raw, "fmi2DeSerializeFMUstate", mark)?;
        self.states.adopt(p, "fmi2DeSerializeFMUstate", &self.name)
    }
}

impl Drop for Instance {
    fn drop(&mut self) {
        let api = *self.api();
        if let Some(free_state) = api.free_fmu_state {
            for mut p in self.states.drain() {
                // SAFETY: live states of this instance; the status cannot be acted on here.
                unsafe { free_state(self.component.as_ptr(), &mut p) };
            }
        }
        // SAFETY: the component is live and freed exactly once; the callbacks and the log
        // environment are released only after the FMU has let go of them.
        unsafe {
            (api.free_instance)(self.component.as_ptr());
            drop(Box::from_raw(self.callbacks));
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
            .field("model", &self.description().model_name)
            .field("live_states", &self.states.len())
            .finish_non_exhaustive()
    }
}

#[inline(always)]
fn fmi2_bool(b: bool) -> ffi::Fmi2Boolean {
    if b { FMI2_TRUE } else { FMI2_FALSE }
}

fn worse(a: Outcome, b: Outcome) -> Outcome {
    if a == Outcome::Warning || b == Outcome::Warning {
        Outcome::Warning
    } else {
        a
    }
}
