//! The generic instance `Instance<M, S>` of model `M` created through standard `S`: the
//! Co-Simulation state machine, variable access rules, stepping and FMUstate handling, written
//! once for FMI 2.0 and FMI 3.0. What differs between the two is a [`Standard`] (the names of
//! states and functions in messages, the instance's magic word, what a discarded step does,
//! the standard's own per-instance data). Everything here is plain safe Rust on Rust types;
//! [`crate::frame`] turns C pointers into slices and calls these methods inside
//! `catch_unwind`.

use crate::interface::Interface;
use crate::logging::{Category, Log};
use crate::model::{CoSimModel, ErrorKind, Experiment, InstantiationInfo, ModelError, StepOutcome};
use crate::state::{self, FLAG_SETUP, FLAG_STOP, FLAG_TERMINATE, FLAG_TOL, Header};
use crate::status::Status;
use crate::table::{self, Causality, Initial, VarType, Variability, Variable};

/// The Co-Simulation states this layer can be in (FMI 2.0's names; FMI 3.0 calls them
/// Instantiated, Initialization Mode, Step Mode, …: [`Standard::state_name`]). FMI 2.0's
/// `stepInProgress` and `stepCanceled` never occur: steps are synchronous
/// (`canRunAsynchronuously = false`).
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
#[repr(u8)]
pub enum MachineState {
    Instantiated = 1,
    InitializationMode = 2,
    StepComplete = 3,
    StepFailed = 4,
    Terminated = 5,
    Error = 6,
    Fatal = 7,
}

/// What one FMI standard changes in the shared instance: implemented by the `fmi2` crate
/// (`fmi2::Fmi2`) and the `fmi3` crate (`fmi3::Fmi3`), which are otherwise translations of
/// their C API onto this core. The state machine, the variable rules, the FMU state, the panic
/// frame and the logging are this crate's, the same for both.
pub trait Standard: Sized + 'static {
    /// "FMI 2.0", "FMI 3.0".
    const NAME: &'static str;
    /// The first word of every instance made through this standard: an instance of the other
    /// standard (or of another binary), passed to this one's functions, is refused as foreign.
    const INSTANCE_MAGIC: u64;
    /// The step function's name, for the call trace ("fmi2DoStep").
    const DO_STEP: &'static str;
    /// What the GUID is called at instantiation ("GUID", "instantiationToken").
    const TOKEN: &'static str;
    /// The Boolean literals, for messages ("fmi2True", "fmi2False").
    const TRUE: &'static str;
    const FALSE: &'static str;
    /// Whether a step the model discarded without computing any of it keeps the instance in
    /// Step Mode, from which a master may retry (FMI 3.0 §2.2.3: "in the same state as before
    /// the call"), instead of entering stepFailed (FMI 2.0: only a restore, a reset or
    /// terminate lead on).
    const DISCARD_KEEPS_STEP_MODE: bool;
    /// What this standard's layer keeps per instance besides the core (FMI 3.0: the array
    /// layout of the interface and a scratch buffer).
    type InstanceData: Send + 'static;
    /// The state's name in this standard's words.
    fn state_name(s: MachineState) -> &'static str;
    /// This standard's data for an instance of `interface`; an error (an interface this
    /// standard cannot export) fails the instantiation with the message.
    fn instance_data(interface: &'static Interface) -> Result<Self::InstanceData, String>;
}

impl MachineState {
    /// The state's FMI 2.0 name (the name in messages of [`Standard::state_name`]).
    pub const fn name(self) -> &'static str {
        match self {
            MachineState::Instantiated => "instantiated",
            MachineState::InitializationMode => "initializationMode",
            MachineState::StepComplete => "stepComplete",
            MachineState::StepFailed => "stepFailed",
            MachineState::Terminated => "terminated",
            MachineState::Error => "error",
            MachineState::Fatal => "fatal",
        }
    }
    pub const fn bit(self) -> u16 {
        1 << (self as u8)
    }
    fn from_u8(b: u8) -> Option<Self> {
        Some(match b {
            1 => MachineState::Instantiated,
            2 => MachineState::InitializationMode,
            3 => MachineState::StepComplete,
            4 => MachineState::StepFailed,
            5 => MachineState::Terminated,
            6 => MachineState::Error,
            _ => return None,
        })
    }
}

/// Sets of states in which each function may be called (FMI 2.0 §4.2.4 table). Where this
/// layer differs from that table it says so in `docs/fmi.md`: `fmi2FreeInstance` is also
/// accepted in *fatal* (to release memory).
pub mod mask {
    use super::MachineState as S;
    pub const INSTANTIATED: u16 = S::Instantiated.bit();
    pub const INIT: u16 = S::InitializationMode.bit();
    pub const STEP_COMPLETE: u16 = S::StepComplete.bit();
    pub const ALL: u16 = S::Instantiated.bit()
        | S::InitializationMode.bit()
        | S::StepComplete.bit()
        | S::StepFailed.bit()
        | S::Terminated.bit()
        | S::Error.bit()
        | S::Fatal.bit();
    pub const NOT_FATAL: u16 = ALL & !S::Fatal.bit();
    pub const TERMINATE: u16 = S::StepComplete.bit() | S::StepFailed.bit();
    /// fmi2GetXXX: initializationMode, stepComplete, stepFailed, terminated, error (debugging).
    pub const GET: u16 = S::InitializationMode.bit()
        | S::StepComplete.bit()
        | S::StepFailed.bit()
        | S::Terminated.bit()
        | S::Error.bit();
    /// fmi2SetXXX: instantiated, initializationMode, stepComplete (per-variable rules apply).
    pub const SET: u16 =
        S::Instantiated.bit() | S::InitializationMode.bit() | S::StepComplete.bit();
    pub const GET_FMU_STATE: u16 = GET | S::Instantiated.bit();
    pub const DIRECTIONAL: u16 = GET;
    pub const INPUT_DERIVATIVES: u16 = SET;
    pub const OUTPUT_DERIVATIVES: u16 =
        S::StepComplete.bit() | S::StepFailed.bit() | S::Terminated.bit() | S::Error.bit();
    pub const STATUS: u16 = S::StepComplete.bit() | S::StepFailed.bit() | S::Terminated.bit();
}

/// Why a call failed, and what that does to the instance.
#[derive(Debug)]
pub enum Fail {
    /// Bad argument or a request the FMU does not support: `fmi2Error`, instance unchanged.
    Arg(String),
    /// The model failed: `fmi2Error`, the instance enters *error*.
    Failed(String),
    /// `fmi2Fatal`, the instance enters *fatal*.
    Fatal(String),
    /// `fmi2Discard` (already applied to the instance), logged under logStatusDiscard.
    Discard(String),
}

impl From<ModelError> for Fail {
    fn from(e: ModelError) -> Self {
        let m = e.message.into_owned();
        match e.kind {
            ErrorKind::Invalid => Fail::Arg(m),
            ErrorKind::Failed => Fail::Failed(m),
            ErrorKind::Fatal => Fail::Fatal(m),
            ErrorKind::Discard => Fail::Discard(m),
        }
    }
}

pub type CallResult = Result<Status, Fail>;

pub(crate) const STATE_TAG: u64 = u64::from_le_bytes(*b"FMI2SBOX");

/// The object behind an `fmi2FMUstate` pointer: the serialized state itself.
pub struct FmuStateBox {
    pub(crate) tag: u64,
    pub(crate) bytes: Vec<u8>,
}

/// One byte per FMU binary: its address names the library (each cdylib linking this crate has
/// its own copy), and a library exports one model.
static LIBRARY: u8 = 0;

/// The first 16 bytes of every instance, at offset 0 whatever the model (`Instance` is
/// `#[repr(C)]`). The layer reads them through the raw component pointer before it makes a
/// reference: a live instance of another FMU binary built with this layer has them too, so a
/// master that passes it to the wrong FMU's functions gets `fmi2Error`, not a read past the
/// end of a smaller struct (AddressSanitizer: heap-buffer-overflow) or a type confusion
/// (docs/reliability.md, F10).
#[repr(C)]
#[derive(Copy, Clone, PartialEq, Eq, Debug)]
pub(crate) struct InstanceHeader {
    magic: u64,
    library: usize,
}

impl InstanceHeader {
    fn ours(magic: u64) -> Self {
        InstanceHeader {
            magic,
            library: &LIBRARY as *const u8 as usize,
        }
    }
}

/// Is `p` a live instance made by this binary through the API of `S`? Reads the 16-byte
/// header only.
///
/// # Safety
/// `p` must be NULL or point to at least 16 readable bytes (a component returned by an FMU
/// built with this layer, live). A freed or garbage pointer is undefined behaviour in the master.
pub(crate) unsafe fn is_ours<M: CoSimModel, S: Standard>(p: *const Instance<M, S>) -> bool {
    // SAFETY: per the contract; an unaligned read, as `p` comes from the host.
    !p.is_null()
        && unsafe { (p as *const InstanceHeader).read_unaligned() }
            == InstanceHeader::ours(S::INSTANCE_MAGIC)
}

/// One FMU instance. Owns the model, its logger, the per-variable string buffers returned by
/// the String getter, and every FMUstate it handed out (freed with the instance).
#[repr(C)]
pub struct Instance<M: CoSimModel, S: Standard> {
    /// First, at offset 0 (see [`InstanceHeader`]).
    header: InstanceHeader,
    pub(crate) model: M,
    pub(crate) log: Log,
    info: InstantiationInfo,
    pub(crate) state: MachineState,
    time: f64,
    start_time: f64,
    stop_time: Option<f64>,
    tolerance: Option<f64>,
    setup_done: bool,
    last_successful_time: f64,
    terminate_requested: bool,
    /// The instance's interface; `vars`, `index` and `settable` are its parts, kept here so a
    /// per-value lookup reads them from the instance.
    interface: &'static Interface,
    vars: &'static [Variable],
    /// Table positions by value reference (O(1) lookups in the per-step calls).
    index: &'static table::VrIndex,
    /// The states each variable may be set in, by table position.
    settable: &'static [u16],
    /// String getter results, one buffer per table index (NUL-terminated when used).
    strings: Vec<Vec<u8>>,
    /// FMUstates created by this instance.
    states: Vec<*mut FmuStateBox>,
    /// The standard's own per-instance data ([`Standard::InstanceData`]).
    data: S::InstanceData,
}

// SAFETY: every raw pointer in `Instance` is to memory it owns exclusively (FMUstate boxes);
// the logger's environment pointer is only passed back to the host. FMI forbids concurrent
// calls on one instance, but an instance may move between threads.
unsafe impl<M: CoSimModel, S: Standard> Send for Instance<M, S> {}

/// Relative time tolerance of SPEC §9: 1e-9 · max(1, |t|).
pub fn time_tolerance(t: f64) -> f64 {
    1e-9 * t.abs().max(1.0)
}

/// The table position and variable of `vr`, which must be of type `ty`.
#[inline(always)]
fn var(
    vars: &'static [Variable],
    index: &table::VrIndex,
    vr: u32,
    ty: VarType,
) -> Result<(usize, &'static Variable), Fail> {
    match index.get(vr).map(|i| (i, &vars[i])) {
        Some((i, v)) if v.ty == ty => Ok((i, v)),
        found => Err(var_error(found.map(|(_, v)| v), vr, ty)),
    }
}

/// The message of a failed [`var`] (kept out of the per-value path).
#[cold]
#[inline(never)]
fn var_error(found: Option<&Variable>, vr: u32, ty: VarType) -> Fail {
    match found {
        None => Fail::Arg(format!("unknown value reference {vr}")),
        Some(v) => Fail::Arg(format!(
            "value reference {vr} is \"{}\" of type {}, not {}",
            v.name,
            v.ty.xml_name(),
            ty.xml_name()
        )),
    }
}

/// May `v` be set in state `st`, by the rules of FMI 2.0 §2.2.7 and the §4.2.4 table (with
/// inputs also accepted in *instantiated*, as fmpy and FMI 3.0 do)? The refusal names the
/// state as standard `S` does. The rules are the same in FMI 3.0 for a Co-Simulation FMU
/// without structural parameters (§2.3.3 / the Co-Simulation state table): before
/// initialization variables with initial exact/approx and inputs; in Initialization Mode
/// initial exact and inputs; in Step Mode inputs and tunable parameters.
#[inline]
pub fn settable<S: Standard>(v: &Variable, st: MachineState) -> Result<(), String> {
    allowed::<S>(v, settable_states(v), st)
}

/// The rule of [`settable`] with the variable's states already derived (the per-value path:
/// [`Interface::settable`]).
#[inline(always)]
fn allowed<S: Standard>(v: &Variable, states: u16, st: MachineState) -> Result<(), String> {
    if states & st.bit() != 0 {
        Ok(())
    } else {
        Err(not_settable::<S>(v, st))
    }
}

/// The states in which `v` may be set, as a mask of [`MachineState::bit`]s: the rules of
/// [`settable`] as a few comparisons, derived once per variable ([`Interface::settable`]) so
/// that a setter checks a value with one bit test (the per-value path of every step's inputs).
#[inline]
pub const fn settable_states(v: &Variable) -> u16 {
    if matches!(v.variability, Variability::Constant)
        || matches!(v.causality, Causality::Independent)
    {
        return 0;
    }
    if matches!(v.causality, Causality::Input) {
        return mask::SET;
    }
    let mut states = 0;
    let init = v.effective_initial();
    if matches!(init, Some(Initial::Exact | Initial::Approx)) {
        states |= mask::INSTANTIATED;
    }
    if matches!(init, Some(Initial::Exact)) {
        states |= mask::INIT;
    }
    if matches!(v.causality, Causality::Parameter) && matches!(v.variability, Variability::Tunable)
    {
        states |= mask::STEP_COMPLETE;
    }
    states
}

/// Why `v` cannot be set in `st` (the failure of [`settable`]).
#[cold]
#[inline(never)]
fn not_settable<S: Standard>(v: &Variable, st: MachineState) -> String {
    let why = if v.variability == Variability::Constant {
        "constants are never set"
    } else if v.causality == Causality::Independent {
        "the independent variable is set by the FMU"
    } else {
        match st {
            MachineState::Instantiated => {
                "before initialization only inputs and variables with initial exact/approx"
            }
            MachineState::InitializationMode => {
                "in initialization mode only inputs and variables with initial exact"
            }
            MachineState::StepComplete => {
                "at communication points only inputs and tunable parameters"
            }
            _ => "no variable can be set in this state",
        }
    };
    format!(
        "\"{}\" (causality={}, variability={}) cannot be set in state {}: {why}",
        v.name,
        v.causality.xml_name(),
        v.variability.xml_name(),
        S::state_name(st)
    )
}

#[inline]
fn check_bounds(v: &Variable, x: f64) -> Result<(), Fail> {
    if v.min.is_some_and(|m| x < m) || v.max.is_some_and(|m| x > m) {
        return Err(out_of_bounds(v, x));
    }
    Ok(())
}

#[cold]
#[inline(never)]
fn out_of_bounds(v: &Variable, x: f64) -> Fail {
    Fail::Arg(format!(
        "value {x} for \"{}\" is outside [{}, {}]",
        v.name,
        v.min.map_or("-inf".into(), |m| m.to_string()),
        v.max.map_or("+inf".into(), |m| m.to_string())
    ))
}

#[cold]
#[inline(never)]
fn not_finite(v: &Variable, x: f64) -> Fail {
    Fail::Arg(format!("value {x} for \"{}\" is not finite", v.name))
}

/// The value reference of element `k` of a run from `first_vr` (an error past `u32::MAX`).
#[inline]
fn run_vr(first_vr: u32, k: usize) -> Result<u32, Fail> {
    u32::try_from(k)
        .ok()
        .and_then(|k| first_vr.checked_add(k))
        .ok_or_else(|| {
            Fail::Arg(format!(
                "a run of values from value reference {first_vr} passes the largest value reference"
            ))
        })
}

/// The table position of `vr`, a variable of type `ty`, looked for first right after
/// `previous` (the position of the value before it in the call, `usize::MAX` for none): the
/// table is sorted by value reference, so the next element of a vector is there.
#[inline(always)]
fn next_position(
    vars: &'static [Variable],
    index: &table::VrIndex,
    previous: usize,
    vr: u32,
    ty: VarType,
) -> Result<usize, Fail> {
    match vars.get(previous.wrapping_add(1)) {
        Some(v) if v.vr == vr && v.ty == ty => Ok(previous.wrapping_add(1)),
        _ => var(vars, index, vr, ty).map(|(i, _)| i),
    }
}

impl<M: CoSimModel, S: Standard> Instance<M, S> {
    pub(crate) fn new(
        model: M,
        log: Log,
        info: InstantiationInfo,
        interface: &'static Interface,
        data: S::InstanceData,
    ) -> Self {
        Instance {
            header: InstanceHeader::ours(S::INSTANCE_MAGIC),
            model,
            log,
            info,
            state: MachineState::Instantiated,
            time: 0.0,
            start_time: 0.0,
            stop_time: None,
            tolerance: None,
            setup_done: false,
            last_successful_time: 0.0,
            terminate_requested: false,
            interface,
            vars: interface.variables(),
            index: interface.index(),
            settable: interface.settable(),
            strings: vec![Vec::new(); interface.variables().len()],
            states: Vec::new(),
            data,
        }
    }

    /// The interface this instance was created with.
    pub fn interface(&self) -> &'static Interface {
        self.interface
    }

    /// The standard's own data of this instance.
    pub fn data(&self) -> &S::InstanceData {
        &self.data
    }

    /// The standard's own data of this instance, writable.
    pub fn data_mut(&mut self) -> &mut S::InstanceData {
        &mut self.data
    }

    /// The current state (for the FMI 3.0 layer's out-arguments and messages).
    pub fn machine_state(&self) -> MachineState {
        self.state
    }

    /// The current state's name in this instance's standard.
    pub fn state_name(&self) -> &'static str {
        S::state_name(self.state)
    }

    /// Free every FMUstate and invalidate the instance (called by fmi2FreeInstance).
    pub(crate) fn release(&mut self) {
        for p in self.states.drain(..) {
            // SAFETY: every pointer in `states` came from Box::into_raw and is freed only here
            // or in free_fmu_state, which removes it from the list first.
            drop(unsafe { Box::from_raw(p) });
        }
        self.header.magic = 0;
    }

    pub fn time(&self) -> f64 {
        self.time
    }

    // ---- lifecycle ---------------------------------------------------------------------

    pub fn setup_experiment(
        &mut self,
        tolerance: Option<f64>,
        start: f64,
        stop: Option<f64>,
    ) -> CallResult {
        if !start.is_finite() {
            return Err(Fail::Arg(format!("startTime {start} is not finite")));
        }
        if let Some(s) = stop
            && !(s.is_finite() && s >= start)
        {
            return Err(Fail::Arg(format!(
                "stopTime {s} must be finite and >= startTime {start}"
            )));
        }
        if let Some(t) = tolerance
            && !(t.is_finite() && t >= 0.0)
        {
            return Err(Fail::Arg(format!("tolerance {t} must be finite and >= 0")));
        }
        self.tolerance = tolerance;
        self.start_time = start;
        self.stop_time = stop;
        self.time = start;
        self.setup_done = true;
        Ok(Status::OK)
    }

    pub fn enter_initialization_mode(&mut self) -> CallResult {
        let exp = Experiment {
            start_time: self.start_time,
            stop_time: self.stop_time,
            tolerance: self.tolerance,
        };
        self.model.enter_initialization(&exp, &mut self.log)?;
        self.time = self.start_time;
        self.state = MachineState::InitializationMode;
        Ok(Status::OK)
    }

    pub fn exit_initialization_mode(&mut self) -> CallResult {
        self.model.exit_initialization(&mut self.log)?;
        self.state = MachineState::StepComplete;
        self.last_successful_time = self.time;
        self.check_finite("after initialization")?;
        Ok(Status::OK)
    }

    pub fn terminate(&mut self) -> CallResult {
        self.model.terminate(&mut self.log)?;
        self.state = MachineState::Terminated;
        Ok(Status::OK)
    }

    pub fn reset(&mut self) -> CallResult {
        self.model.reset(&self.info, self.interface)?;
        self.state = MachineState::Instantiated;
        self.time = 0.0;
        self.start_time = 0.0;
        self.stop_time = None;
        self.tolerance = None;
        self.setup_done = false;
        self.last_successful_time = 0.0;
        self.terminate_requested = false;
        Ok(Status::OK)
    }

    pub fn set_debug_logging(&mut self, on: bool, categories: &[&str]) -> CallResult {
        self.log
            .set_debug_logging(on, categories)
            .map_err(Fail::Arg)?;
        Ok(Status::OK)
    }

    // ---- stepping ----------------------------------------------------------------------

    pub fn do_step(&mut self, t: f64, h: f64) -> CallResult {
        if !(h.is_finite() && h > 0.0) {
            return Err(Fail::Arg(format!(
                "communicationStepSize must be finite and > 0, got {h}"
            )));
        }
        let tol = time_tolerance(self.time);
        if !t.is_finite() || (t - self.time).abs() > tol {
            return Err(Fail::Arg(format!(
                "currentCommunicationPoint {t:.17e} does not match the FMU time {:.17e} (tolerance {tol:e})",
                self.time
            )));
        }
        let end = t + h;
        if let Some(stop) = self.stop_time
            && end > stop + time_tolerance(stop)
        {
            return Err(Fail::Arg(format!(
                "a step of {h} from {t} ends at {end}, past stopTime {stop}"
            )));
        }
        if self.log.enabled(Category::Calls) {
            self.log.log(
                Status::OK,
                Category::Calls,
                format_args!("{}: t = {t}, h = {h}", S::DO_STEP),
            );
        }
        // The master's communication point (within tolerance) becomes the FMU time, so the two
        // clocks never drift apart. Nothing is assigned before the model succeeds.
        let outcome = match self.model.do_step(t, h, &mut self.log) {
            Ok(o) => o,
            Err(e) if e.kind == ErrorKind::Discard => {
                // Nothing was computed: the instance stays at its time. FMI 2.0 then allows
                // only a restore, a reset or terminate (stepFailed). FMI 3.0's fmi3Discard
                // leaves the FMU "in the same state as before the call" (§2.2.3), from which
                // a master may retry (other inputs, a smaller step): it stays in Step Mode.
                let (state, retry) = if S::DISCARD_KEEPS_STEP_MODE {
                    (MachineState::StepComplete, ": the step may be retried")
                } else {
                    (MachineState::StepFailed, "")
                };
                self.state = state;
                self.last_successful_time = self.time;
                return Err(Fail::Discard(format!(
                    "{}; the step [{t}, {end}] was not computed, the instance stays at t = {} (state {}{retry})",
                    e.message,
                    self.time,
                    self.state_name()
                )));
            }
            Err(e) => return Err(e.into()),
        };
        match outcome {
            StepOutcome::Complete => {
                self.time = end;
                self.last_successful_time = end;
                self.check_finite("after the step")?;
                Ok(Status::OK)
            }
            StepOutcome::Discard { reached, terminate } => {
                if !(reached.is_finite() && reached >= t && reached <= end) {
                    return Err(Fail::Failed(format!(
                        "the model reported a discarded step reaching t = {reached}, outside [{t}, {end}]"
                    )));
                }
                self.time = reached;
                self.last_successful_time = reached;
                self.terminate_requested = terminate;
                self.state = MachineState::StepFailed;
                self.check_finite("after the step")?;
                Err(Fail::Discard(format!(
                    "the step [{t}, {end}] was computed only up to t = {reached}{}",
                    if terminate {
                        "; the model requests termination"
                    } else {
                        ""
                    }
                )))
            }
        }
    }

    /// Every Real output, local and calculated parameter must be finite.
    fn check_finite(&mut self, when: &str) -> Result<(), Fail> {
        // The model's own check when it has one; the per-variable reads below then only run to
        // name the culprit.
        if self.model.outputs_finite() == Some(true) {
            return Ok(());
        }
        for v in self.vars {
            if v.ty == VarType::Real
                && matches!(
                    v.causality,
                    Causality::Output | Causality::Local | Causality::CalculatedParameter
                )
            {
                // The step already happened: a read failure here is not an argument error.
                let x = self.model.get_real(v.vr).map_err(|e| match e.kind {
                    ErrorKind::Fatal => Fail::Fatal(e.message.into_owned()),
                    _ => Fail::Failed(format!("reading \"{}\" {when}: {e}", v.name)),
                })?;
                if !x.is_finite() {
                    return Err(Fail::Fatal(format!(
                        "non-finite value {x} of \"{}\" {when} (t = {})",
                        v.name, self.time
                    )));
                }
            }
        }
        Ok(())
    }

    // ---- getters -----------------------------------------------------------------------

    fn check_all(&self, vrs: &[u32], ty: VarType) -> Result<(), Fail> {
        for &vr in vrs {
            var(self.vars, self.index, vr, ty)?;
        }
        Ok(())
    }

    pub fn get_real(&self, vrs: &[u32], out: &mut [f64]) -> CallResult {
        // The model's fast path first: it answers only when every vr is one of its Real
        // outputs, which the check below would pass anyway (the lookups are ~7 % of a
        // closed-loop step). Otherwise `out` may hold partial values, overwritten below.
        if self.model.get_reals(vrs, out)? {
            return Ok(Status::OK);
        }
        self.check_all(vrs, VarType::Real)?;
        for (o, &vr) in out.iter_mut().zip(vrs) {
            // Every vr was just checked: a Real of this table.
            *o = self.real_value(vr)?;
        }
        Ok(Status::OK)
    }

    /// One checked Real's value: the time for the independent variable, else the model's.
    #[inline]
    fn real_value(&self, vr: u32) -> Result<f64, Fail> {
        let (_, v) = var(self.vars, self.index, vr, VarType::Real)?;
        Ok(if v.causality == Causality::Independent {
            self.time
        } else {
            self.model.get_real(vr)?
        })
    }

    /// The Reals with the consecutive value references `first_vr, first_vr + 1, …` into `out`
    /// (an FMI 3.0 array variable): the model's [`CoSimModel::get_real_run`] when it answers
    /// the whole run, else value by value with the checks of [`Instance::get_real`].
    #[inline]
    pub fn get_real_run(&self, first_vr: u32, out: &mut [f64]) -> CallResult {
        if self.model.get_real_run(first_vr, out)? {
            return Ok(Status::OK);
        }
        self.get_real_run_by_value(first_vr, out)
    }

    /// [`Instance::get_real_run`] when the model does not answer the run whole (a parameter,
    /// the time, an input): kept out of the per-step path.
    #[cold]
    #[inline(never)]
    fn get_real_run_by_value(&self, first_vr: u32, out: &mut [f64]) -> CallResult {
        for (k, o) in out.iter_mut().enumerate() {
            *o = self.real_value(run_vr(first_vr, k)?)?;
        }
        Ok(Status::OK)
    }

    pub fn get_integer(&self, vrs: &[u32], out: &mut [i32]) -> CallResult {
        self.check_all(vrs, VarType::Integer)?;
        for (o, &vr) in out.iter_mut().zip(vrs) {
            *o = self.model.get_integer(vr)?;
        }
        Ok(Status::OK)
    }

    pub fn get_boolean(&self, vrs: &[u32], out: &mut [i32]) -> CallResult {
        self.check_all(vrs, VarType::Boolean)?;
        for (o, &vr) in out.iter_mut().zip(vrs) {
            *o = self.model.get_boolean(vr)? as i32;
        }
        Ok(Status::OK)
    }

    /// Fills `out` with pointers into the instance's per-variable buffers; they stay valid
    /// until the next fmi2GetString for the same variable, or fmi2FreeInstance.
    pub fn get_string(&mut self, vrs: &[u32], out: &mut [*const core::ffi::c_char]) -> CallResult {
        self.check_all(vrs, VarType::String)?;
        for (o, &vr) in out.iter_mut().zip(vrs) {
            let (i, v) = var(self.vars, self.index, vr, VarType::String)?;
            let s = self.model.get_string(vr)?;
            if s.contains('\0') {
                return Err(Fail::Arg(format!(
                    "the model's value of \"{}\" contains a NUL character",
                    v.name
                )));
            }
            let buf = &mut self.strings[i];
            buf.clear();
            buf.extend_from_slice(s.as_bytes());
            buf.push(0);
            *o = buf.as_ptr() as *const core::ffi::c_char;
        }
        Ok(Status::OK)
    }

    // ---- setters: validate everything, then write ----------------------------------------

    fn after_validation(e: ModelError) -> Fail {
        match e.kind {
            ErrorKind::Fatal => Fail::Fatal(e.message.into_owned()),
            _ => Fail::Failed(format!(
                "the model rejected a value that passed validation ({}); the instance may be partially updated",
                e.message
            )),
        }
    }

    /// `fmi2SetReal`: every value validated, then every value written. A master writes
    /// vectors in order, so each reference is first looked for right after the previous one
    /// in the table (one comparison), then in the index.
    pub fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> CallResult {
        let mut previous = usize::MAX;
        for (&vr, &x) in vrs.iter().zip(values) {
            let i = next_position(self.vars, self.index, previous, vr, VarType::Real)?;
            self.check_real(i, &self.vars[i], x)?;
            previous = i;
        }
        for (&vr, &x) in vrs.iter().zip(values) {
            self.model.set_real(vr, x).map_err(Self::after_validation)?;
        }
        Ok(Status::OK)
    }

    /// May the Reals with value references `first_vr, first_vr + 1, …` (an FMI 3.0 array) be
    /// set to `values` now? The rules of [`Instance::set_real`], with one lookup for the run:
    /// the entries from `first_vr`'s position ([`table::consecutive`]).
    #[inline]
    pub fn validate_real_run(&self, first_vr: u32, values: &[f64]) -> Result<(), Fail> {
        if values.is_empty() {
            return Ok(());
        }
        let (start, _) = var(self.vars, self.index, first_vr, VarType::Real)?;
        let Some(run) = table::consecutive(self.vars, start, first_vr, values.len()) else {
            return Err(self.missing_from_run(first_vr, values.len()));
        };
        for (k, (v, &x)) in run.iter().zip(values).enumerate() {
            if v.ty != VarType::Real {
                return Err(var_error(Some(v), v.vr, VarType::Real));
            }
            self.check_real(start + k, v, x)?;
        }
        Ok(())
    }

    /// The first element of a run that is not a Real of the table, as an error.
    #[cold]
    #[inline(never)]
    fn missing_from_run(&self, first_vr: u32, len: usize) -> Fail {
        for k in 0..len {
            if let Err(e) =
                run_vr(first_vr, k).and_then(|vr| var(self.vars, self.index, vr, VarType::Real))
            {
                return e;
            }
        }
        Fail::Arg(format!(
            "the run of {len} values from value reference {first_vr} is not in the table"
        ))
    }

    /// Every setter's rules for one Real, the variable at table position `i`: settable in this
    /// state, finite, inside `[min, max]`, and the model's `validate_real`.
    #[inline(always)]
    fn check_real(&self, i: usize, v: &Variable, x: f64) -> Result<(), Fail> {
        allowed::<S>(v, self.settable[i], self.state).map_err(Fail::Arg)?;
        if !x.is_finite() {
            return Err(not_finite(v, x));
        }
        check_bounds(v, x)?;
        self.model.validate_real(v.vr, x)?;
        Ok(())
    }

    /// Write a run that [`Instance::validate_real_run`] accepted: the model's
    /// [`CoSimModel::set_real_run`] when it takes the whole run, else value by value.
    #[inline]
    pub fn write_real_run(&mut self, first_vr: u32, values: &[f64]) -> Result<(), Fail> {
        if self
            .model
            .set_real_run(first_vr, values)
            .map_err(Self::after_validation)?
        {
            return Ok(());
        }
        self.write_real_run_by_value(first_vr, values)
    }

    /// [`Instance::write_real_run`] when the model does not take the run whole.
    #[cold]
    #[inline(never)]
    fn write_real_run_by_value(&mut self, first_vr: u32, values: &[f64]) -> Result<(), Fail> {
        for (k, &x) in values.iter().enumerate() {
            self.model
                .set_real(first_vr + k as u32, x)
                .map_err(Self::after_validation)?;
        }
        Ok(())
    }

    pub fn set_integer(&mut self, vrs: &[u32], values: &[i32]) -> CallResult {
        for (&vr, &x) in vrs.iter().zip(values) {
            let (i, v) = var(self.vars, self.index, vr, VarType::Integer)?;
            allowed::<S>(v, self.settable[i], self.state).map_err(Fail::Arg)?;
            check_bounds(v, x as f64)?;
            self.model.validate_integer(vr, x)?;
        }
        for (&vr, &x) in vrs.iter().zip(values) {
            self.model
                .set_integer(vr, x)
                .map_err(Self::after_validation)?;
        }
        Ok(Status::OK)
    }

    pub fn set_boolean(&mut self, vrs: &[u32], values: &[i32]) -> CallResult {
        for (&vr, &x) in vrs.iter().zip(values) {
            let (i, v) = var(self.vars, self.index, vr, VarType::Boolean)?;
            allowed::<S>(v, self.settable[i], self.state).map_err(Fail::Arg)?;
            if x != 0 && x != 1 {
                return Err(Fail::Arg(format!(
                    "value {x} for \"{}\" is neither {} (1) nor {} (0)",
                    v.name,
                    S::TRUE,
                    S::FALSE
                )));
            }
        }
        for (&vr, &x) in vrs.iter().zip(values) {
            self.model
                .set_boolean(vr, x == 1)
                .map_err(Self::after_validation)?;
        }
        Ok(Status::OK)
    }

    pub fn set_string(&mut self, vrs: &[u32], values: &[&str]) -> CallResult {
        for (&vr, &x) in vrs.iter().zip(values) {
            let (i, v) = var(self.vars, self.index, vr, VarType::String)?;
            allowed::<S>(v, self.settable[i], self.state).map_err(Fail::Arg)?;
            self.model.validate_string(vr, x)?;
        }
        for (&vr, &x) in vrs.iter().zip(values) {
            self.model
                .set_string(vr, x)
                .map_err(Self::after_validation)?;
        }
        Ok(Status::OK)
    }

    // ---- status ------------------------------------------------------------------------

    pub fn last_successful_time(&self) -> f64 {
        self.last_successful_time
    }
    pub fn terminate_requested(&self) -> bool {
        self.terminate_requested
    }

    // ---- FMUstate ----------------------------------------------------------------------

    fn header(&self) -> Header {
        let mut flags = 0;
        if self.setup_done {
            flags |= FLAG_SETUP;
        }
        if self.stop_time.is_some() {
            flags |= FLAG_STOP;
        }
        if self.tolerance.is_some() {
            flags |= FLAG_TOL;
        }
        if self.terminate_requested {
            flags |= FLAG_TERMINATE;
        }
        Header {
            machine: self.state as u8,
            flags,
            time: self.time,
            start_time: self.start_time,
            stop_time: self.stop_time.unwrap_or(0.0),
            tolerance: self.tolerance.unwrap_or(0.0),
            last_successful_time: self.last_successful_time,
        }
    }

    /// Serialize the instance into `out` (reusing its capacity).
    pub fn save(&self, out: &mut Vec<u8>) {
        let h = self.header();
        state::encode(out, self.interface.guid_bytes(), &h, |o| {
            self.model.save_state(o)
        });
    }

    /// Validate a serialized state completely (not the model payload).
    pub fn check_bytes(&self, bytes: &[u8]) -> Result<(), Fail> {
        state::decode(bytes, self.interface.guid_bytes())
            .map(|_| ())
            .map_err(Fail::Arg)
    }

    /// Restore from serialized bytes; on error the instance is unchanged.
    pub fn restore(&mut self, bytes: &[u8]) -> CallResult {
        let (h, payload) = state::decode(bytes, self.interface.guid_bytes()).map_err(Fail::Arg)?;
        let machine = MachineState::from_u8(h.machine)
            .ok_or_else(|| Fail::Arg(format!("invalid machine state {}", h.machine)))?;
        self.model.restore_state(payload)?;
        self.state = machine;
        self.time = h.time;
        self.start_time = h.start_time;
        self.stop_time = (h.flags & FLAG_STOP != 0).then_some(h.stop_time);
        self.tolerance = (h.flags & FLAG_TOL != 0).then_some(h.tolerance);
        self.setup_done = h.flags & FLAG_SETUP != 0;
        self.terminate_requested = h.flags & FLAG_TERMINATE != 0;
        self.last_successful_time = h.last_successful_time;
        Ok(Status::OK)
    }

    pub(crate) fn owns_state(&self, p: *mut FmuStateBox) -> bool {
        !p.is_null() && self.states.contains(&p)
    }

    /// Check that `p` is a live FMUstate of this instance.
    pub(crate) fn checked_state(
        &self,
        p: *mut core::ffi::c_void,
    ) -> Result<*mut FmuStateBox, Fail> {
        let p = p as *mut FmuStateBox;
        if p.is_null() {
            return Err(Fail::Arg("FMUstate is NULL".into()));
        }
        if !self.owns_state(p) {
            return Err(Fail::Arg(
                "FMUstate was not created by this instance, or was already freed".into(),
            ));
        }
        Ok(p)
    }

    pub(crate) fn new_state_box(&mut self, bytes: Vec<u8>) -> *mut FmuStateBox {
        let p = Box::into_raw(Box::new(FmuStateBox {
            tag: STATE_TAG,
            bytes,
        }));
        self.states.push(p);
        p
    }

    pub(crate) fn free_state_box(&mut self, p: *mut FmuStateBox) -> Result<(), Fail> {
        let i = self.states.iter().position(|q| *q == p).ok_or_else(|| {
            Fail::Arg("FMUstate was not created by this instance, or was already freed".into())
        })?;
        self.states.swap_remove(i);
        // SAFETY: removed from the list above, so this is the only free.
        drop(unsafe { Box::from_raw(p) });
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use MachineState as S;

    /// A standard that names its states in capitals, to see whose names a refusal uses.
    struct Loud;

    impl Standard for Loud {
        const NAME: &'static str = "LOUD";
        const INSTANCE_MAGIC: u64 = u64::from_le_bytes(*b"LOUDINST");
        const DO_STEP: &'static str = "loudDoStep";
        const TOKEN: &'static str = "token";
        const TRUE: &'static str = "YES";
        const FALSE: &'static str = "NO";
        const DISCARD_KEEPS_STEP_MODE: bool = false;
        type InstanceData = ();
        fn state_name(s: MachineState) -> &'static str {
            match s {
                S::StepComplete => "STEP",
                other => other.name(),
            }
        }
        fn instance_data(_: &'static Interface) -> Result<(), String> {
            Ok(())
        }
    }

    const STATES: [MachineState; 7] = [
        S::Instantiated,
        S::InitializationMode,
        S::StepComplete,
        S::StepFailed,
        S::Terminated,
        S::Error,
        S::Fatal,
    ];

    /// Each kind of variable with the states FMI 2.0 §4.2.4 (footnote 3: per-variable rules,
    /// inputs also before initialization) lets it be set in, written out state by state.
    #[test]
    fn the_settable_states_are_the_standards_table() {
        let real = |name| Variable::real(name, 1);
        let cases: [(Variable, &[MachineState]); 9] = [
            (
                real("input").input(0.0),
                &[S::Instantiated, S::InitializationMode, S::StepComplete],
            ),
            (
                real("fixed parameter").parameter(1.0),
                &[S::Instantiated, S::InitializationMode],
            ),
            (
                real("tunable parameter").parameter(1.0).tunable(),
                &[S::Instantiated, S::InitializationMode, S::StepComplete],
            ),
            (real("calculated parameter").calculated_parameter(), &[]),
            (real("output").output(), &[]),
            (
                real("output, initial exact")
                    .output()
                    .initial(Initial::Exact)
                    .start_num(0.0),
                &[S::Instantiated, S::InitializationMode],
            ),
            (
                real("local, initial approx")
                    .causality(Causality::Local)
                    .initial(Initial::Approx)
                    .start_num(0.0),
                &[S::Instantiated],
            ),
            (
                real("constant output")
                    .output()
                    .variability(Variability::Constant)
                    .initial(Initial::Exact)
                    .start_num(0.0),
                &[],
            ),
            (real("time").independent(), &[]),
        ];
        for (v, allowed) in &cases {
            for st in STATES {
                let got = settable::<Loud>(v, st);
                assert_eq!(
                    got.is_ok(),
                    allowed.contains(&st),
                    "\"{}\" in {}: {got:?}",
                    v.name,
                    st.name()
                );
                if let Err(why) = got {
                    assert!(
                        why.contains(&format!("\"{}\"", v.name))
                            && why.contains(Loud::state_name(st)),
                        "{why}"
                    );
                }
            }
        }
    }

    #[test]
    fn a_refusal_names_the_state_of_its_standard_and_a_run_ends_at_the_largest_reference() {
        let v = Variable::real("k", 3).parameter(1.0);
        let e = settable::<Loud>(&v, S::StepComplete).unwrap_err();
        assert!(e.contains("in state STEP"), "{e}");
        assert_eq!(run_vr(u32::MAX, 0).ok(), Some(u32::MAX));
        assert!(run_vr(u32::MAX, 1).is_err());
    }
}
