//! The model side of the layer: the [`CoSimModel`] trait an FMU crate implements, its error
//! type and the values the layer hands it. Nothing here is of one FMI version: the `fmi2` and
//! `fmi3` crates export the same model through their standard's C API.

use crate::interface::Interface;
use crate::logging::Log;
use std::borrow::Cow;
use std::fmt;
use std::path::PathBuf;

/// What the layer does with a [`ModelError`].
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub enum ErrorKind {
    /// The request was invalid (a value out of the model's domain, a bad resource file):
    /// `fmi2Error` / `fmi3Error` is returned and the instance is left exactly as it was, in the same state.
    /// The model must not have changed itself when it returns this kind.
    Invalid,
    /// The model failed and its state may be inconsistent: an error status, the instance enters
    /// the FMI *error* state (only Reset, SetFMUstate, FreeInstance and debugging getters are
    /// then allowed).
    Failed,
    /// Irrecoverable: a fatal status, the instance enters the *fatal* state.
    Fatal,
    /// From [`CoSimModel::do_step`]: the step cannot be computed (the model's state would become
    /// non-finite), and nothing of it was: the model must be exactly as before the call.
    /// A discard status at the step's start time: FMI 2.0 moves the instance to *stepFailed*
    /// (§4.2.2: the master may restore an FMUstate, reset or terminate), FMI 3.0 keeps it in
    /// Step Mode ([`crate::Standard::DISCARD_KEEPS_STEP_MODE`]). Elsewhere it is returned as a
    /// discard with the instance unchanged.
    Discard,
}

/// A typed error with a message, returned by every fallible [`CoSimModel`] method. The layer
/// logs the message through the host's logger.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ModelError {
    pub kind: ErrorKind,
    pub message: Cow<'static, str>,
}

impl ModelError {
    pub fn invalid(message: impl Into<Cow<'static, str>>) -> Self {
        ModelError {
            kind: ErrorKind::Invalid,
            message: message.into(),
        }
    }
    pub fn failed(message: impl Into<Cow<'static, str>>) -> Self {
        ModelError {
            kind: ErrorKind::Failed,
            message: message.into(),
        }
    }
    pub fn fatal(message: impl Into<Cow<'static, str>>) -> Self {
        ModelError {
            kind: ErrorKind::Fatal,
            message: message.into(),
        }
    }
    pub fn discard(message: impl Into<Cow<'static, str>>) -> Self {
        ModelError {
            kind: ErrorKind::Discard,
            message: message.into(),
        }
    }
    /// The standard error for a value reference the model does not handle (should not happen:
    /// the layer checks every vr against the table first).
    pub fn unknown_vr(vr: u32) -> Self {
        Self::invalid(format!("value reference {vr} is not handled by the model"))
    }
}

impl fmt::Display for ModelError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.message)
    }
}

impl std::error::Error for ModelError {}

/// An invalid table is an invalid request (what [`CoSimModel::interface`] answers for it).
impl From<crate::table::TableError> for ModelError {
    fn from(e: crate::table::TableError) -> Self {
        ModelError::invalid(e.to_string())
    }
}

/// Result of [`CoSimModel::do_step`].
#[derive(Copy, Clone, Debug, PartialEq)]
pub enum StepOutcome {
    /// The whole step `[t, t + h]` was computed.
    Complete,
    /// Only `[t, reached]` was computed (a discard). With `terminate = true` the model asks
    /// the master to end the simulation (FMI 2.0 `fmi2GetBooleanStatus(fmi2Terminated)`, FMI 3.0
    /// `terminateSimulation` of `fmi3DoStep`).
    Discard { reached: f64, terminate: bool },
}

/// `<DefaultExperiment>` of the model description.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct DefaultExperiment {
    pub start_time: f64,
    pub stop_time: f64,
    pub step_size: f64,
    pub tolerance: Option<f64>,
}

/// Model-level metadata: everything in the model description that is not a variable.
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct ModelInfo {
    /// `modelIdentifier`: the binary's name (`binaries/linux64/<id>.so`) and a C identifier.
    pub model_identifier: &'static str,
    pub model_name: &'static str,
    pub description: &'static str,
    pub author: &'static str,
    pub version: &'static str,
    pub generation_tool: &'static str,
    pub default_experiment: DefaultExperiment,
    /// Bump to force a new GUID when the behaviour (or the state byte layout) changes without
    /// a change in the variable table.
    pub interface_revision: u32,
}

impl ModelInfo {
    pub const fn new(model_identifier: &'static str, model_name: &'static str) -> Self {
        ModelInfo {
            model_identifier,
            model_name,
            description: "",
            author: "",
            version: "",
            generation_tool: concat!("octoftc fmi-core ", env!("CARGO_PKG_VERSION")),
            default_experiment: DefaultExperiment {
                start_time: 0.0,
                stop_time: 1.0,
                step_size: 0.001,
                tolerance: None,
            },
            interface_revision: 0,
        }
    }
    pub const fn description(mut self, d: &'static str) -> Self {
        self.description = d;
        self
    }
    pub const fn author(mut self, a: &'static str) -> Self {
        self.author = a;
        self
    }
    pub const fn version(mut self, v: &'static str) -> Self {
        self.version = v;
        self
    }
    pub const fn default_experiment(mut self, start: f64, stop: f64, step: f64) -> Self {
        self.default_experiment = DefaultExperiment {
            start_time: start,
            stop_time: stop,
            step_size: step,
            tolerance: self.default_experiment.tolerance,
        };
        self
    }
    pub const fn tolerance(mut self, tol: f64) -> Self {
        self.default_experiment.tolerance = Some(tol);
        self
    }
    pub const fn interface_revision(mut self, r: u32) -> Self {
        self.interface_revision = r;
        self
    }
}

/// What `fmi2Instantiate` / `fmi3InstantiateCoSimulation` was given, decoded.
#[derive(Clone, Debug)]
pub struct InstantiationInfo {
    pub instance_name: String,
    /// The resource location as given (FMI 2.0: a URI; FMI 3.0: a native path), if any.
    pub resource_location: Option<String>,
    /// The resources directory, when known (FMI 2.0: a `file:` URI, percent-decoded).
    pub resource_dir: Option<PathBuf>,
    pub visible: bool,
}

impl InstantiationInfo {
    /// What a build-time tool asks for: no instance, no resources (the texts a packager reads
    /// out of a binary, `model_description` in a unit test). A model whose interface is built
    /// from its resources answers an error here.
    pub fn build_time() -> Self {
        InstantiationInfo {
            instance_name: String::new(),
            resource_location: None,
            resource_dir: None,
            visible: false,
        }
    }
}

/// The experiment (FMI 2.0 `fmi2SetupExperiment`, FMI 3.0 the arguments of
/// `fmi3EnterInitializationMode`), passed to [`CoSimModel::enter_initialization`].
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct Experiment {
    pub start_time: f64,
    pub stop_time: Option<f64>,
    pub tolerance: Option<f64>,
}

/// A Co-Simulation model. Implement this, then `fmi2::export_fmi2!(MyModel);` and/or
/// `fmi3::export_fmi3!(MyModel);`.
///
/// The layer guarantees, before calling any method: the value reference exists in the
/// instance's [`Interface`] with the matching type; a setter is only called for a variable
/// that FMI allows to be set in the current state; Real values are finite and inside
/// `[min, max]`; `do_step` is only called with a finite `h > 0` at the instance's own time. It
/// also handles the independent variable (`time`) itself: getters are never called for it.
///
/// Methods run inside `catch_unwind`: a panic becomes a fatal status, never an abort. Keep
/// `get_real`, `set_real` and `do_step` allocation-free (the layer adds no allocation there).
pub trait CoSimModel: Sized + Send + 'static {
    /// The interface of an instantiation: its [`ModelInfo`] and variable table. A model with a
    /// table compiled into the binary answers [`Interface::compiled`] whatever `info` says; a
    /// generic model builds its table from the instantiation's resources (a system file) with
    /// [`Interface::intern`], so one binary serves any interface — the layer checks the GUID /
    /// instantiation token against the interface returned here. Called once per
    /// instantiation and by the build-time texts (with [`InstantiationInfo::build_time`]),
    /// never in a step.
    fn interface(info: &InstantiationInfo) -> Result<&'static Interface, ModelError>;

    /// Create an instance with every variable of `interface` at its start value.
    fn new(info: &InstantiationInfo, interface: &'static Interface) -> Result<Self, ModelError>;

    fn get_real(&self, vr: u32) -> Result<f64, ModelError>;
    fn set_real(&mut self, vr: u32, value: f64) -> Result<(), ModelError>;
    /// A getter of many Reals at once (`fmi2GetReal`), when the model can answer them all faster than
    /// one [`get_real`](Self::get_real) call each (its outputs, read by a master every step).
    /// The layer calls it before it checks the value references (the per-step case pays no
    /// lookups), so answer `Ok(true)` only when every `vrs[i]` is a Real variable of the table
    /// the model answers itself, and never fail on an unknown one. Return `Ok(false)` (the
    /// default) to have the layer check the references and read each value through `get_real`
    /// instead — also when only some of them are the model's to answer (the independent
    /// variable, a parameter, an unknown reference): whatever was written to `out` is then
    /// overwritten or, on an error, undefined as FMI allows.
    fn get_reals(&self, _vrs: &[u32], _out: &mut [f64]) -> Result<bool, ModelError> {
        Ok(false)
    }
    /// The Reals with the consecutive value references `first_vr, first_vr + 1, …`, all at
    /// once (an FMI 3.0 array variable, read whole by a master every step). The same contract
    /// as [`get_reals`](Self::get_reals): `Ok(true)` only when the model answers the whole
    /// run itself; `Ok(false)` (the default) to have the layer check and read each value.
    fn get_real_run(&self, _first_vr: u32, _out: &mut [f64]) -> Result<bool, ModelError> {
        Ok(false)
    }
    /// Write the Reals with the consecutive value references `first_vr, first_vr + 1, …` at
    /// once. The layer calls it only after validating every value of the call, as for
    /// [`set_real`](Self::set_real). `Ok(false)` (the default) when the model does not take the
    /// run whole — it must then have written nothing — and the layer calls `set_real` for each.
    fn set_real_run(&mut self, _first_vr: u32, _values: &[f64]) -> Result<bool, ModelError> {
        Ok(false)
    }
    /// Check a value before any variable of a setter call is written (the layer calls
    /// this for every element first, so a rejected array leaves the model untouched).
    fn validate_real(&self, _vr: u32, _value: f64) -> Result<(), ModelError> {
        Ok(())
    }

    fn get_integer(&self, vr: u32) -> Result<i32, ModelError> {
        Err(ModelError::unknown_vr(vr))
    }
    fn set_integer(&mut self, vr: u32, _value: i32) -> Result<(), ModelError> {
        Err(ModelError::unknown_vr(vr))
    }
    fn validate_integer(&self, _vr: u32, _value: i32) -> Result<(), ModelError> {
        Ok(())
    }

    fn get_boolean(&self, vr: u32) -> Result<bool, ModelError> {
        Err(ModelError::unknown_vr(vr))
    }
    fn set_boolean(&mut self, vr: u32, _value: bool) -> Result<(), ModelError> {
        Err(ModelError::unknown_vr(vr))
    }

    fn get_string(&self, vr: u32) -> Result<&str, ModelError> {
        Err(ModelError::unknown_vr(vr))
    }
    fn set_string(&mut self, vr: u32, _value: &str) -> Result<(), ModelError> {
        Err(ModelError::unknown_vr(vr))
    }
    fn validate_string(&self, _vr: u32, _value: &str) -> Result<(), ModelError> {
        Ok(())
    }

    /// EnterInitializationMode.
    fn enter_initialization(
        &mut self,
        _exp: &Experiment,
        _log: &mut Log,
    ) -> Result<(), ModelError> {
        Ok(())
    }
    /// ExitInitializationMode: compute calculated parameters and initial outputs.
    fn exit_initialization(&mut self, _log: &mut Log) -> Result<(), ModelError> {
        Ok(())
    }
    /// Advance from `t` to `t + h`, inputs held.
    fn do_step(&mut self, t: f64, h: f64, log: &mut Log) -> Result<StepOutcome, ModelError>;
    /// Whether every Real output, local and calculated parameter is finite, if the model can
    /// tell faster than the layer reading each through [`get_real`](Self::get_real) after
    /// every step (default `None`: the layer reads each). `Some(false)` makes the layer read
    /// them to name the non-finite one.
    fn outputs_finite(&self) -> Option<bool> {
        None
    }
    /// Terminate.
    fn terminate(&mut self, _log: &mut Log) -> Result<(), ModelError> {
        Ok(())
    }
    /// Reset: back to the state right after `new` (default: construct anew).
    fn reset(
        &mut self,
        info: &InstantiationInfo,
        interface: &'static Interface,
    ) -> Result<(), ModelError> {
        *self = Self::new(info, interface)?;
        Ok(())
    }

    /// Append the complete model state (everything `do_step` reads or writes, parameters and
    /// inputs included) to `out`, pointer-free and platform-independent (little-endian is
    /// recommended; see [`crate::state::Writer`]). `out` is reused between calls.
    fn save_state(&self, out: &mut Vec<u8>);
    /// Restore from bytes written by `save_state`. On `Err` the model must be unchanged: parse
    /// everything first, then assign.
    fn restore_state(&mut self, bytes: &[u8]) -> Result<(), ModelError>;
}
