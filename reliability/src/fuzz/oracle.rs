//! What the harness expects of the FMUs, written from `docs/fmi.md` (the state-machine table,
//! the per-variable set rules, the argument errors, the FMUstate byte format) independently of
//! the layer's code: the fuzzer checks the binaries against the documentation.
//!
//! FMI 3.0 ([`F::allowed_in`] with [`Std::Fmi3`]) is written from the standard's state machine
//! (FMI 3.0.2, §2.3 "State Machine and Semantics" and §4.2 "State Machine for Co-Simulation",
//! docs/2_3_common_states.adoc and docs/4_2_co-simulation_api.adoc of
//! modelica/fmi-standard at tag v3.0.2) and the deviations docs/fmi.md, "FMI 3.0", documents.

pub use super::ops::Std;
use crate::binaries::{Fmus, Which};
use crate::fmu::{Loaded, Var};
use fmi2_import::{Causality, Initial, VarType, Variability};
use sha2::{Digest, Sha256};

/// The FMI 2.0 Co-Simulation states of docs/fmi.md, numbered as in the FMUstate header.
#[derive(Copy, Clone, Debug, PartialEq, Eq, Hash)]
pub enum M {
    Instantiated = 1,
    Init = 2,
    StepComplete = 3,
    StepFailed = 4,
    Terminated = 5,
    Error = 6,
    Fatal = 7,
}

impl M {
    pub const ALL: [M; 7] = [
        M::Instantiated,
        M::Init,
        M::StepComplete,
        M::StepFailed,
        M::Terminated,
        M::Error,
        M::Fatal,
    ];
    pub fn from_byte(b: u8) -> Option<M> {
        M::ALL.iter().copied().find(|m| *m as u8 == b)
    }
    pub fn name(self) -> &'static str {
        match self {
            M::Instantiated => "instantiated",
            M::Init => "initializationMode",
            M::StepComplete => "stepComplete",
            M::StepFailed => "stepFailed",
            M::Terminated => "terminated",
            M::Error => "error",
            M::Fatal => "fatal",
        }
    }
}

/// The exported functions a master calls on an instance.
#[derive(Copy, Clone, Debug, PartialEq, Eq, Hash)]
pub enum F {
    SetDebugLogging,
    FreeInstance,
    SetupExperiment,
    EnterInitializationMode,
    ExitInitializationMode,
    Terminate,
    Reset,
    GetReal,
    GetInteger,
    GetBoolean,
    GetString,
    SetReal,
    SetInteger,
    SetBoolean,
    SetString,
    GetFMUstate,
    SetFMUstate,
    FreeFMUstate,
    SerializedFMUstateSize,
    SerializeFMUstate,
    DeSerializeFMUstate,
    GetDirectionalDerivative,
    SetRealInputDerivatives,
    GetRealOutputDerivatives,
    DoStep,
    CancelStep,
    GetStatus,
    GetRealStatus,
    GetIntegerStatus,
    GetBooleanStatus,
    GetStringStatus,
    Instantiate,
    GetTypesPlatform,
    GetVersion,
    // FMI 3.0 only: every one is refused by this FMU (docs/fmi.md, "FMI 3.0").
    EnterEventMode,
    EnterStepMode,
    EnterConfigurationMode,
    ExitConfigurationMode,
    EvaluateDiscreteStates,
    UpdateDiscreteStates,
    GetNumberOfVariableDependencies,
    GetVariableDependencies,
    GetAdjointDerivative,
    GetIntervalDecimal,
    SetIntervalDecimal,
    GetShiftDecimal,
    // FMI 3.0 getters and setters of types the FMUs have no variables of.
    GetFloat32,
    SetFloat32,
    GetInt8,
    SetUInt64,
    GetBinary,
    SetBinary,
    GetClock,
    SetClock,
}

/// The FMI 3.0 functions without an FMI 2.0 counterpart that the fuzzer calls: all refused by
/// these FMUs (docs/fmi.md, "FMI 3.0"); the getters and setters of types they have no
/// variables of refuse every reference and accept an empty call.
pub const FMI3_ONLY: [F; 20] = [
    F::EnterEventMode,
    F::EnterStepMode,
    F::EnterConfigurationMode,
    F::ExitConfigurationMode,
    F::EvaluateDiscreteStates,
    F::UpdateDiscreteStates,
    F::GetNumberOfVariableDependencies,
    F::GetVariableDependencies,
    F::GetAdjointDerivative,
    F::GetIntervalDecimal,
    F::SetIntervalDecimal,
    F::GetShiftDecimal,
    F::GetFloat32,
    F::SetFloat32,
    F::GetInt8,
    F::SetUInt64,
    F::GetBinary,
    F::SetBinary,
    F::GetClock,
    F::SetClock,
];

impl F {
    /// FMI 2.0 functions.
    pub const COUNT: usize = 34;
    /// FMI 3.0 functions the fuzzer calls (the FMI 2.0-only ones mapped or left out).
    pub const COUNT3: usize = 45;

    pub fn name(self) -> &'static str {
        match self {
            F::SetDebugLogging => "fmi2SetDebugLogging",
            F::FreeInstance => "fmi2FreeInstance",
            F::SetupExperiment => "fmi2SetupExperiment",
            F::EnterInitializationMode => "fmi2EnterInitializationMode",
            F::ExitInitializationMode => "fmi2ExitInitializationMode",
            F::Terminate => "fmi2Terminate",
            F::Reset => "fmi2Reset",
            F::GetReal => "fmi2GetReal",
            F::GetInteger => "fmi2GetInteger",
            F::GetBoolean => "fmi2GetBoolean",
            F::GetString => "fmi2GetString",
            F::SetReal => "fmi2SetReal",
            F::SetInteger => "fmi2SetInteger",
            F::SetBoolean => "fmi2SetBoolean",
            F::SetString => "fmi2SetString",
            F::GetFMUstate => "fmi2GetFMUstate",
            F::SetFMUstate => "fmi2SetFMUstate",
            F::FreeFMUstate => "fmi2FreeFMUstate",
            F::SerializedFMUstateSize => "fmi2SerializedFMUstateSize",
            F::SerializeFMUstate => "fmi2SerializeFMUstate",
            F::DeSerializeFMUstate => "fmi2DeSerializeFMUstate",
            F::GetDirectionalDerivative => "fmi2GetDirectionalDerivative",
            F::SetRealInputDerivatives => "fmi2SetRealInputDerivatives",
            F::GetRealOutputDerivatives => "fmi2GetRealOutputDerivatives",
            F::DoStep => "fmi2DoStep",
            F::CancelStep => "fmi2CancelStep",
            F::GetStatus => "fmi2GetStatus",
            F::GetRealStatus => "fmi2GetRealStatus",
            F::GetIntegerStatus => "fmi2GetIntegerStatus",
            F::GetBooleanStatus => "fmi2GetBooleanStatus",
            F::GetStringStatus => "fmi2GetStringStatus",
            F::Instantiate => "fmi2Instantiate",
            F::GetTypesPlatform => "fmi2GetTypesPlatform",
            F::GetVersion => "fmi2GetVersion",
            fmi3_only => fmi3_only.name_in(Std::Fmi3),
        }
    }

    /// The C name in `std` (FMI 2.0 functions without an FMI 3.0 twin keep their name).
    pub fn name_in(self, std: Std) -> &'static str {
        if std == Std::Fmi2 {
            return self.name();
        }
        match self {
            F::SetDebugLogging => "fmi3SetDebugLogging",
            F::FreeInstance => "fmi3FreeInstance",
            F::SetupExperiment | F::EnterInitializationMode => "fmi3EnterInitializationMode",
            F::ExitInitializationMode => "fmi3ExitInitializationMode",
            F::Terminate => "fmi3Terminate",
            F::Reset => "fmi3Reset",
            F::GetReal => "fmi3GetFloat64",
            F::GetInteger => "fmi3GetInt32",
            F::GetBoolean => "fmi3GetBoolean",
            F::GetString => "fmi3GetString",
            F::SetReal => "fmi3SetFloat64",
            F::SetInteger => "fmi3SetInt32",
            F::SetBoolean => "fmi3SetBoolean",
            F::SetString => "fmi3SetString",
            F::GetFMUstate => "fmi3GetFMUState",
            F::SetFMUstate => "fmi3SetFMUState",
            F::FreeFMUstate => "fmi3FreeFMUState",
            F::SerializedFMUstateSize => "fmi3SerializedFMUStateSize",
            F::SerializeFMUstate => "fmi3SerializeFMUState",
            F::DeSerializeFMUstate => "fmi3DeserializeFMUState",
            F::GetDirectionalDerivative => "fmi3GetDirectionalDerivative",
            F::GetRealOutputDerivatives => "fmi3GetOutputDerivatives",
            F::DoStep => "fmi3DoStep",
            F::Instantiate => "fmi3InstantiateCoSimulation",
            F::GetVersion => "fmi3GetVersion",
            F::EnterEventMode => "fmi3EnterEventMode",
            F::EnterStepMode => "fmi3EnterStepMode",
            F::EnterConfigurationMode => "fmi3EnterConfigurationMode",
            F::ExitConfigurationMode => "fmi3ExitConfigurationMode",
            F::EvaluateDiscreteStates => "fmi3EvaluateDiscreteStates",
            F::UpdateDiscreteStates => "fmi3UpdateDiscreteStates",
            F::GetNumberOfVariableDependencies => "fmi3GetNumberOfVariableDependencies",
            F::GetVariableDependencies => "fmi3GetVariableDependencies",
            F::GetAdjointDerivative => "fmi3GetAdjointDerivative",
            F::GetIntervalDecimal => "fmi3GetIntervalDecimal",
            F::SetIntervalDecimal => "fmi3SetIntervalDecimal",
            F::GetShiftDecimal => "fmi3GetShiftDecimal",
            F::GetFloat32 => "fmi3GetFloat32",
            F::SetFloat32 => "fmi3SetFloat32",
            F::GetInt8 => "fmi3GetInt8",
            F::SetUInt64 => "fmi3SetUInt64",
            F::GetBinary => "fmi3GetBinary",
            F::SetBinary => "fmi3SetBinary",
            F::GetClock => "fmi3GetClock",
            F::SetClock => "fmi3SetClock",
            other => other.name(),
        }
    }

    /// The state table of `std`: may `self` be called in `m`?
    ///
    /// FMI 3.0 (FMI 3.0.2 §2.3, §4.2; the states numbered as FMI 2.0's, docs/fmi.md "FMI
    /// 3.0": Step Mode = stepComplete; an fmi3Discard of fmi3DoStep leaves the FMU in Step
    /// Mode, §2.2.3, so stepFailed is not reached through the FMI 3.0 ABI):
    /// - super state *FMU State Settable* (every state but *fatal*, which FMI 3.0 leaves
    ///   through fmi3FreeInstance only): fmi3SetDebugLogging, fmi3Reset, fmi3FreeInstance and
    ///   the six FMU-state functions;
    /// - *Instantiated*: fmi3Set{VariableType} (per variable: variability ≠ constant,
    ///   initial exact or approx), fmi3EnterConfigurationMode, fmi3EnterInitializationMode;
    /// - *Initialization Mode*: fmi3Set (initial = exact, and inputs), fmi3Get,
    ///   fmi3ExitInitializationMode (→ Step Mode, as `eventModeUsed` is false);
    /// - super state *Initialized* (Step Mode): fmi3Terminate;
    /// - *Step Mode*: fmi3Set (inputs, tunable parameters), fmi3Get, fmi3DoStep,
    ///   fmi3GetOutputDerivatives, fmi3GetDirectionalDerivative / AdjointDerivative;
    /// - *Terminated*: fmi3Get (and the derivatives);
    /// - *Configuration*, *Reconfiguration* and *Event Mode* cannot be entered: "must not be
    ///   called if the FMU contains no structural parameter" (fmi3EnterConfigurationMode) and
    ///   "must not be called, if fmi3InstantiateCoSimulation signaled eventModeUsed = fmi3False,
    ///   which can be forced by the FMU with hasEventMode = false" (fmi3EnterEventMode); so
    ///   fmi3EnterStepMode (Event Mode → Step Mode) has no legal call either.
    ///
    /// The deviations docs/fmi.md documents (the FMI 2.0 ones, kept for FMI 3.0): fmi3Error
    /// for an argument error leaves the instance as it was instead of entering *Terminated*
    /// (FMI 3.0 §2.3.1; SPEC §9 needs the instance usable); getters stay allowed in the
    /// *error* state for debugging; fmi3FreeInstance is accepted in *fatal*. The functions
    /// the FMU does not support are refused as "not supported" in every state but *fatal*
    /// (where the standard forbids them anyway, the result is the same fmi3Error), so they
    /// count as allowed here and their prediction is an error.
    pub fn allowed_in(self, std: Std, m: M) -> bool {
        if std == Std::Fmi2 {
            return self.allowed(m);
        }
        let get = matches!(
            m,
            M::Init | M::StepComplete | M::StepFailed | M::Terminated | M::Error
        );
        let set = matches!(m, M::Instantiated | M::Init | M::StepComplete);
        match self {
            F::GetFloat32 | F::GetInt8 | F::GetBinary | F::GetClock => get,
            F::SetFloat32 | F::SetUInt64 | F::SetBinary | F::SetClock => set,
            F::GetDirectionalDerivative | F::GetRealOutputDerivatives => m != M::Fatal,
            f if f.fmi3_only() => m != M::Fatal,
            // Shared with FMI 2.0: the same masks of the shared core, which the list above
            // agrees with (fmi3EnterInitializationMode is FMI 2.0's SetupExperiment + Enter).
            f => f.allowed(m),
        }
    }

    /// The state-machine table of docs/fmi.md: may `self` be called in `m`?
    pub fn allowed(self, m: M) -> bool {
        use M::*;
        let get = matches!(m, Init | StepComplete | StepFailed | Terminated | Error);
        let set = matches!(m, Instantiated | Init | StepComplete);
        let not_fatal = m != Fatal;
        match self {
            F::GetTypesPlatform | F::GetVersion | F::FreeInstance | F::Instantiate => true,
            F::SetDebugLogging | F::Reset | F::CancelStep => not_fatal,
            F::SetupExperiment | F::EnterInitializationMode => m == Instantiated,
            F::ExitInitializationMode => m == Init,
            F::Terminate => matches!(m, StepComplete | StepFailed),
            F::GetReal | F::GetInteger | F::GetBoolean | F::GetString => get,
            F::SetReal | F::SetInteger | F::SetBoolean | F::SetString => set,
            F::GetFMUstate => get || m == Instantiated,
            F::SetFMUstate
            | F::FreeFMUstate
            | F::SerializedFMUstateSize
            | F::SerializeFMUstate
            | F::DeSerializeFMUstate => not_fatal,
            F::GetDirectionalDerivative => get,
            F::SetRealInputDerivatives => set,
            F::GetRealOutputDerivatives => {
                matches!(m, StepComplete | StepFailed | Terminated | Error)
            }
            F::DoStep => m == StepComplete,
            F::GetStatus
            | F::GetRealStatus
            | F::GetIntegerStatus
            | F::GetBooleanStatus
            | F::GetStringStatus => matches!(m, StepComplete | StepFailed | Terminated),
            // Only the FMI 3.0-only functions are left (every FMI 2.0 one is named above).
            _ => F::allowed_in(self, Std::Fmi3, m),
        }
    }

    /// Calls that must leave the instance's saved state byte for byte as it was, whatever they
    /// return.
    pub fn pure(self) -> bool {
        matches!(
            self,
            F::SetDebugLogging
                | F::GetReal
                | F::GetInteger
                | F::GetBoolean
                | F::GetString
                | F::GetFMUstate
                | F::FreeFMUstate
                | F::SerializedFMUstateSize
                | F::SerializeFMUstate
                | F::DeSerializeFMUstate
                | F::GetDirectionalDerivative
                | F::SetRealInputDerivatives
                | F::GetRealOutputDerivatives
                | F::CancelStep
                | F::GetStatus
                | F::GetRealStatus
                | F::GetIntegerStatus
                | F::GetBooleanStatus
                | F::GetStringStatus
        ) || self.fmi3_only()
    }

    /// The FMI 3.0 functions without an FMI 2.0 counterpart (all refused by these FMUs).
    pub fn fmi3_only(self) -> bool {
        FMI3_ONLY.contains(&self)
    }
}

/// May an instantiation with the resource location `resources` (the codes of
/// `Op::Instantiate`: 0 NULL, 1 the pair's resources, 2 a corrupt gains file or, for the
/// generated pair, the gains of another system, 3 a missing directory, 4 not a local location
/// of the standard's form, 5 garbage, 6 another system's resources) succeed, all other
/// arguments being right?
///
/// - The octorotor FMUs have their interface compiled in and read nothing at instantiation
///   (the controller's gains are a parameter read at initialization): every location is
///   accepted.
/// - The generated pair (docs/fmi.md, "The generated FMUs of a system file") builds its
///   interface at instantiation from `resources/system.toml` (the controller: and
///   `resources/gains.toml`) in the location the master passes. Without a local directory
///   holding them (0, 3, 4, 5) there is no interface, so no instance; the controller refuses
///   gains made for another system (2; the plant reads no gains); another system's valid
///   resources (6) are another interface, whose GUID is not this pair's.
///
/// A refusal is a NULL instance with one logged error line naming the function (checked by
/// the executor), never a crash.
pub fn instantiation_accepts(fmus: Fmus, which: Which, resources: u8) -> bool {
    match fmus {
        Fmus::Octorotor => true,
        Fmus::System => resources == 1 || (resources == 2 && which == Which::Plant),
    }
}

/// docs/fmi.md, per-variable set rules (footnote 3 of the state table).
pub fn settable(v: &Var, m: M) -> bool {
    if v.variability == Variability::Constant || v.causality == Causality::Independent {
        return false;
    }
    let input = v.causality == Causality::Input;
    match m {
        M::Instantiated => input || matches!(v.initial, Some(Initial::Exact | Initial::Approx)),
        M::Init => input || v.initial == Some(Initial::Exact),
        M::StepComplete => {
            input || (v.causality == Causality::Parameter && v.variability == Variability::Tunable)
        }
        _ => false,
    }
}

/// Relative time tolerance of SPEC §9.
pub fn time_tolerance(t: f64) -> f64 {
    1e-9 * t.abs().max(1.0)
}

/// Is `vr` a variable of type `ty`? (Enumerations are not used by our FMUs.)
pub fn typed(fmu: &Loaded, vr: u32, ty: VarType) -> Option<&Var> {
    fmu.var(vr).filter(|v| v.ty == ty)
}

/// The instance-level header of a saved state (docs/fmi.md, FMUstate byte format).
#[derive(Copy, Clone, Debug, PartialEq)]
pub struct Header {
    pub machine: u8,
    pub flags: u8,
    pub time: f64,
    pub start: f64,
    pub stop: f64,
    pub tolerance: f64,
    pub last_successful_time: f64,
}

pub const HEADER_LEN: usize = 80;
pub const CHECKSUM_LEN: usize = 32;

impl Header {
    pub fn parse(b: &[u8]) -> Option<Header> {
        if b.len() < HEADER_LEN {
            return None;
        }
        let f = |o: usize| f64::from_le_bytes(b[o..o + 8].try_into().unwrap_or_default());
        Some(Header {
            machine: b[28],
            flags: b[29],
            time: f(32),
            start: f(40),
            stop: f(48),
            tolerance: f(56),
            last_successful_time: f(64),
        })
    }
    pub fn stop_time(&self) -> Option<f64> {
        (self.flags & 2 != 0).then_some(self.stop)
    }
}

/// The loading checks of docs/fmi.md, in its order: length, magic, version, announced
/// length, checksum, interface hash, machine state and flags, finite times, the experiment
/// fields as fmi2SetupExperiment accepts them. `Ok` means `fmi2DeSerializeFMUstate` must
/// accept the buffer.
pub fn envelope_check(b: &[u8], guid16: &[u8; 16]) -> Result<(), &'static str> {
    if b.len() < HEADER_LEN + CHECKSUM_LEN {
        return Err("too short");
    }
    if &b[0..8] != b"FMI2STAT" {
        return Err("magic");
    }
    if u16::from_le_bytes([b[8], b[9]]) != 1 {
        return Err("version");
    }
    let n = u64::from_le_bytes(b[72..80].try_into().unwrap_or_default());
    if (HEADER_LEN as u64)
        .checked_add(n)
        .and_then(|x| x.checked_add(CHECKSUM_LEN as u64))
        != Some(b.len() as u64)
    {
        return Err("announced length");
    }
    let body = b.len() - CHECKSUM_LEN;
    if Sha256::digest(&b[..body])[..] != b[body..] {
        return Err("checksum");
    }
    if &b[12..28] != guid16 {
        return Err("GUID");
    }
    let h = Header::parse(b).ok_or("header")?;
    if !(1..=6).contains(&h.machine) {
        return Err("machine state");
    }
    if h.flags & !0x0f != 0 {
        return Err("flags");
    }
    if !(h.time.is_finite() && h.start.is_finite() && h.last_successful_time.is_finite()) {
        return Err("times");
    }
    // What fmi2SetupExperiment accepts, and zeros where a flag is clear.
    if b[10..12] != [0, 0] || b[30..32] != [0, 0] {
        return Err("reserved");
    }
    let setup = h.flags & 1 != 0;
    if !setup && (h.flags & 6 != 0 || h.start.to_bits() != 0) {
        return Err("no experiment");
    }
    if h.flags & 2 != 0 {
        if !(h.stop.is_finite() && h.stop >= h.start) {
            return Err("stop time");
        }
    } else if h.stop.to_bits() != 0 {
        return Err("stop time without flag");
    }
    if h.flags & 4 != 0 {
        if !(h.tolerance.is_finite() && h.tolerance >= 0.0) {
            return Err("tolerance");
        }
    } else if h.tolerance.to_bits() != 0 {
        return Err("tolerance without flag");
    }
    Ok(())
}

/// Recompute the payload length and the checksum of a (possibly edited) buffer.
pub fn resign(b: &mut Vec<u8>) {
    if b.len() < HEADER_LEN + CHECKSUM_LEN {
        return;
    }
    b.truncate(b.len() - CHECKSUM_LEN);
    let n = (b.len() - HEADER_LEN) as u64;
    b[72..80].copy_from_slice(&n.to_le_bytes());
    let d = Sha256::digest(&b[..]);
    b.extend_from_slice(&d);
}

/// The payload of a well-formed buffer.
pub fn payload(b: &[u8]) -> &[u8] {
    if b.len() < HEADER_LEN + CHECKSUM_LEN {
        return &[];
    }
    &b[HEADER_LEN..b.len() - CHECKSUM_LEN]
}

/// The log categories declared in `<LogCategories>` (docs/fmi.md, Logging).
pub const CATEGORIES: [&str; 7] = [
    "logEvents",
    "logStatusWarning",
    "logStatusDiscard",
    "logStatusError",
    "logStatusFatal",
    "logCalls",
    "logAll",
];
