//! The fuzzer's programs: a sequence of FMI calls with their arguments, decoded from a byte
//! string. libFuzzer (the coverage-guided campaign) and `fuzz-campaign`'s seeded generator
//! (the CI smoke run and the stable long run) both hand the fuzzer bytes, so there is one
//! decoder; every byte string decodes to a valid program (missing bytes read as zero), and
//! shorter strings give shorter programs, which is what libFuzzer's minimisation needs.
//!
//! Arguments are drawn from what a master may pass *and* from what it must not, as far as
//! the callee can tell without undefined behaviour (docs/reliability.md, "The line"): NULL
//! pointers, garbage or freed FMUstate pointer values (compared, never dereferenced, by the
//! layer), value-reference arrays that are empty, out of range, mistyped or duplicated,
//! non-finite and huge numbers, truncated, corrupted or re-signed state buffers. Array
//! lengths always match real allocations: a master that lies about a length is undefined
//! behaviour in the master.

use crate::binaries::{Fmus, Which};

/// Reads the fuzz input.
pub struct Src<'a> {
    data: &'a [u8],
    pos: usize,
}

impl<'a> Src<'a> {
    pub fn new(data: &'a [u8]) -> Self {
        Src { data, pos: 0 }
    }
    pub fn exhausted(&self) -> bool {
        self.pos >= self.data.len()
    }
    pub fn u8(&mut self) -> u8 {
        let b = self.data.get(self.pos).copied().unwrap_or(0);
        self.pos += 1;
        b
    }
    pub fn u16(&mut self) -> u16 {
        u16::from_le_bytes([self.u8(), self.u8()])
    }
    pub fn u32(&mut self) -> u32 {
        u32::from_le_bytes([self.u8(), self.u8(), self.u8(), self.u8()])
    }
    pub fn u64(&mut self) -> u64 {
        u64::from(self.u32()) | (u64::from(self.u32()) << 32)
    }
    /// Uniform-ish in `0..n` (n ≥ 1).
    pub fn below(&mut self, n: usize) -> usize {
        debug_assert!(n > 0);
        if n <= 256 {
            self.u8() as usize % n
        } else {
            self.u32() as usize % n
        }
    }
    pub fn bool(&mut self) -> bool {
        self.u8() & 1 == 1
    }
    /// True with probability about 1/n.
    pub fn one_in(&mut self, n: u8) -> bool {
        self.u8().is_multiple_of(n)
    }
    pub fn pick<T: Copy>(&mut self, xs: &[T]) -> T {
        xs[self.below(xs.len())]
    }
    /// An `fmi2Boolean` as a master may pass it: mostly 0/1, sometimes any int.
    pub fn c_bool(&mut self) -> i32 {
        match self.u8() % 8 {
            0..=2 => 0,
            3..=5 => 1,
            6 => 2,
            _ => self.u32() as i32,
        }
    }
    /// A Real from the hostile classes: NaN (several payloads), ±inf, ±max, subnormals,
    /// ±0, huge and tiny, small integers, plain values, raw bits.
    pub fn hostile_f64(&mut self) -> f64 {
        match self.u8() % 24 {
            0 => f64::NAN,
            1 => -f64::NAN,
            2 => f64::from_bits(0x7ff0_0000_0000_0001), // signalling NaN
            3 => f64::INFINITY,
            4 => f64::NEG_INFINITY,
            5 => f64::MAX,
            6 => f64::MIN,
            7 => f64::MIN_POSITIVE,
            8 => 5e-324,
            9 => -0.0,
            10 => 0.0,
            11 => 1e300,
            12 => -1e300,
            13 => 1e-300,
            14 => 1.0,
            15 => -1.0,
            16 => 1e6,
            17 => -1e6,
            18 => f64::from_bits(self.u64()),
            _ => self.plain_f64(),
        }
    }
    /// A finite value of moderate size, in [−1000, 1000].
    pub fn plain_f64(&mut self) -> f64 {
        (f64::from(self.u32()) / f64::from(u32::MAX) - 0.5) * 2000.0
    }
    /// A number in [0, 1].
    pub fn unit(&mut self) -> f64 {
        f64::from(self.u16()) / f64::from(u16::MAX)
    }
}

/// Which instance a call goes to.
#[derive(Copy, Clone, Debug)]
pub enum Target {
    /// The live instance in this slot of the FMU (NULL when the slot is empty).
    Slot(u8),
    /// A NULL component.
    Null,
    /// A live instance of the *other* FMU passed to this FMU's function (a master that mixes
    /// up its handles). Only generated when [`Options::cross_fmu`] is on.
    OtherFmu(u8),
}

/// An `fmi2FMUstate` value handed to a state function.
#[derive(Copy, Clone, Debug)]
pub enum Handle {
    Null,
    /// A live state of the target instance (NULL if it has none).
    Own(u8),
    /// A live state of another instance (any FMU), or garbage if there is none.
    Foreign(u8),
    /// A value that was a state of some instance and was freed since.
    Freed(u8),
    /// A pointer value that never was a state.
    Garbage(u8),
}

/// A value-reference pick.
#[derive(Copy, Clone, Debug)]
pub enum Pick {
    /// The i-th variable of the call's type.
    Valid(u16),
    /// The i-th variable of another type.
    OtherType(u16),
    /// Any 32-bit value.
    Raw(u32),
    /// One past the largest value reference.
    Beyond,
    /// The k-th pick before this one again (a duplicate).
    Dup(u8),
}

/// The `(vr, nvr)` argument pair.
#[derive(Clone, Debug)]
pub enum Vrs {
    /// nvr = 0, vr = NULL or a valid pointer.
    Empty {
        null: bool,
    },
    /// nvr > 0 with vr = NULL.
    NullWithLen(u8),
    /// Every variable of the call's type, in order.
    All,
    List(Vec<Pick>),
}

/// The variable types of the Get/Set functions.
#[derive(Copy, Clone, Debug, PartialEq, Eq)]
pub enum Ty {
    Real,
    Integer,
    Boolean,
    String,
}

/// A string argument.
#[derive(Clone, Debug)]
pub enum Str {
    Null,
    Text(&'static str),
    NotUtf8,
    Long(u16),
    /// A path the harness knows: 0 the shipped gains file, 1 a corrupt gains file.
    Path(u8),
}

pub const TEXTS: &[&str] = &[
    "",
    "abc",
    "%s%s%s%n%x%d",
    "/nonexistent/gains.toml",
    "/dev/null",
    "/tmp",
    "file:///nonexistent/gains.toml",
    "file://server/share/gains.toml",
    "file:///dev/null",
    "file:///bad%zz",
    "http://example.invalid/gains.toml",
    "é\u{1F681}ünïcödé",
    "/dev/zero",
    "/dev/urandom",
    "/proc/self/mem",
];

/// Values of a Set call, one per vr.
#[derive(Clone, Debug)]
pub enum Values {
    Reals(Vec<f64>),
    Integers(Vec<i32>),
    Booleans(Vec<i32>),
    Strings(Vec<Str>),
}

/// The serialized-state buffer of fmi2DeSerializeFMUstate.
#[derive(Clone, Debug)]
pub enum Blob {
    /// A buffer some instance serialized (any FMU), unchanged.
    Pool(u8),
    /// One of those, changed.
    Mutated(u8, Mutation),
    /// Random bytes of this length.
    Random(u16, u64),
    /// size = 0, buffer NULL or not.
    Empty { null: bool },
    /// buffer NULL with size > 0.
    NullWithLen(u16),
}

/// How a pooled buffer is damaged.
#[derive(Clone, Debug)]
pub enum Mutation {
    Truncate(u16),
    FlipBit(u16, u8),
    Append(u16),
    /// Change one byte and recompute the payload length and checksum, so the envelope is
    /// valid again and the check falls to the header fields or the model's payload parser.
    Resign(ResignedEdit),
}

#[derive(Clone, Debug)]
pub enum ResignedEdit {
    /// A byte anywhere in [12, end of payload).
    Byte(u16, u8),
    MachineState(u8),
    Flags(u8),
    /// One of the five header times (time, start, stop, tolerance, last successful time).
    Time(u8, f64),
    /// One of the model payload's f64 values (8-aligned from its start).
    PayloadF64(u16, f64),
    /// Cut the payload at this length (header length fixed).
    TruncatePayload(u16),
    /// Swap the payload for the payload of another pooled buffer (same or other FMU).
    PayloadOf(u8),
}

/// The buffer size given to fmi2SerializeFMUstate.
#[derive(Copy, Clone, Debug)]
pub enum Size {
    Exact,
    Minus(u16),
    Plus(u16),
    Zero,
    NullBuffer,
}

/// Inputs the `Run` macro applies before each step.
#[derive(Copy, Clone, Debug)]
pub enum Drive {
    /// Plant: hover on every rotor. Controller: measurements of a hovering plant.
    Hover,
    /// Values around the operating point, random each step.
    Jitter,
    /// Hostile values from [`Src::hostile_f64`] (rejected when non-finite).
    Hostile,
    /// The plant: 0 or Ω_max per rotor. The controller: attitudes ±π, rates ±1e3, positions ±1e4.
    Edge,
}

/// An FMI call, or a short, legal sequence of them (`Init`, `Run`) that gets the fuzzer deep
/// into the state machine quickly.
///
/// The ops are the same for both ABIs; in an FMI 3.0 program (`Options::std`) the FMI 2.0
/// names map to their FMI 3.0 counterparts: `Instantiate` is `fmi3InstantiateCoSimulation`
/// (`guid` the instantiation token, `callbacks` 0 and 1 a NULL `logMessage`, which is legal,
/// `fmu_type` ≠ 1 asks for Event Mode or intermediate variables, which this FMU refuses,
/// `resources` a native path), `Setup` is `fmi3EnterInitializationMode` with those experiment
/// arguments, `Lifecycle` 0 the same with the defaults and 4 `fmi3EnterStepMode`, `Get`/`Set`
/// pick FMI 3.0 variables (arrays) and may pass a wrong `nValues`, `Status` becomes
/// [`Op::Fmi3Only`], `Unsupported` the FMI 3.0 derivative functions, `Platform`
/// `fmi3GetVersion`.
#[derive(Clone, Debug)]
pub enum Op {
    Instantiate {
        fmu: Which,
        slot: u8,
        name: Str,
        fmu_type: i32,
        /// 0 right, 1 the other FMU's, 2 garbage, 3 NULL.
        guid: u8,
        /// 0 NULL, 1 the shipped resources, 2 resources with a corrupt gains file (the
        /// generated pair: with the gains of another system), 3 a directory that does not
        /// exist, 4 a non-file URI, 5 garbage; the generated pair only: 6 the resources of
        /// another system (a valid directory of another interface).
        resources: u8,
        /// 0 NULL `functions`, 1 no logger, 2 our logger.
        callbacks: u8,
        visible: i32,
        logging_on: i32,
    },
    FreeInstance(Which, Target),
    Setup {
        fmu: Which,
        target: Target,
        tol_defined: i32,
        tol: f64,
        start: f64,
        stop_defined: i32,
        stop: f64,
    },
    /// 0 Enter, 1 Exit, 2 Terminate, 3 Reset, 4 CancelStep.
    Lifecycle(Which, Target, u8),
    DebugLogging {
        fmu: Which,
        target: Target,
        on: i32,
        /// None: NULL array (with `n`); else the category strings.
        categories: Option<Vec<Str>>,
        n: u8,
    },
    Get {
        fmu: Which,
        target: Target,
        ty: Ty,
        vrs: Vrs,
        value_null: bool,
        /// FMI 3.0: `nValues` minus the variables' total size (0 right; always 0 in FMI 2.0).
        n_values: i16,
    },
    Set {
        fmu: Which,
        target: Target,
        vrs: Vrs,
        values: Values,
        value_null: bool,
        /// As for `Get`.
        n_values: i16,
    },
    DoStep {
        fmu: Which,
        target: Target,
        /// 0 the FMU time, 1 within the tolerance, 2 beyond it, 3 any.
        t_kind: u8,
        t_offset: f64,
        h: f64,
        no_set_prior: i32,
        /// FMI 3.0: 0 every out-argument given, k = 1..4 the k-th one NULL (always 0 in FMI 2.0).
        null_out: u8,
    },
    /// Setup (start 0, optional stop), Enter, a few parameter writes, Exit.
    Init {
        fmu: Which,
        target: Target,
        stop: Option<f64>,
        params: Vec<(u16, f64)>,
    },
    /// `steps` steps of `h`, inputs set before each, stopping at the first status ≠ OK.
    Run {
        fmu: Which,
        target: Target,
        steps: u16,
        h: f64,
        drive: Drive,
        seed: u64,
    },
    GetState {
        fmu: Which,
        target: Target,
        into: Handle,
        outer_null: bool,
    },
    SetState(Which, Target, Handle),
    FreeState {
        fmu: Which,
        target: Target,
        handle: Handle,
        outer_null: bool,
    },
    StateSize {
        fmu: Which,
        target: Target,
        handle: Handle,
        size_null: bool,
    },
    Serialize {
        fmu: Which,
        target: Target,
        handle: Handle,
        size: Size,
    },
    Deserialize {
        fmu: Which,
        target: Target,
        blob: Blob,
        into: Handle,
        outer_null: bool,
    },
    /// 0 fmi2GetStatus, 1 Real, 2 Integer, 3 Boolean, 4 String.
    Status {
        fmu: Which,
        target: Target,
        function: u8,
        kind: i32,
        value_null: bool,
    },
    /// 0 GetDirectionalDerivative, 1 SetRealInputDerivatives, 2 GetRealOutputDerivatives
    /// (with garbage arguments: they are never read).
    Unsupported(Which, Target, u8),
    /// fmi2GetTypesPlatform and fmi2GetVersion.
    Platform(Which),
    /// FMI 3.0 only: a function this Co-Simulation FMU without events, clocks, structural
    /// parameters or derivatives does not support, or a getter/setter of a type it has no
    /// variables of, with `n` value references (index into `world::FMI3_ONLY`).
    Fmi3Only {
        fmu: Which,
        target: Target,
        function: u8,
        n: u8,
    },
}

/// The C ABI a program drives: both binaries export both (docs/fmi.md, "FMI 3.0").
#[derive(Copy, Clone, Debug, PartialEq, Eq, Hash, Default)]
pub enum Std {
    #[default]
    Fmi2,
    Fmi3,
}

impl Std {
    pub const BOTH: [Std; 2] = [Std::Fmi2, Std::Fmi3];
    pub fn name(self) -> &'static str {
        match self {
            Std::Fmi2 => "FMI 2.0",
            Std::Fmi3 => "FMI 3.0",
        }
    }
}

/// Generator switches.
#[derive(Copy, Clone, Debug)]
pub struct Options {
    /// Generate [`Target::OtherFmu`].
    pub cross_fmu: bool,
    /// Largest number of ops per program.
    pub max_ops: usize,
    /// The ABI the program drives. FMI 2.0 programs decode exactly as before FMI 3.0 was
    /// added (the FMI 3.0 arguments read extra bytes only in FMI 3.0 programs), so their
    /// reproducers and the seeded figures stay valid.
    pub std: Std,
    /// The pair of binaries the program drives. Octorotor programs decode exactly as before
    /// the generated pair was added; for the generated pair, whose binaries refuse to
    /// instantiate without their resources, `resources` reads its byte differently (the right
    /// directory about half of the time, and the other system's resources as a seventh case).
    pub fmus: Fmus,
}

impl Default for Options {
    fn default() -> Self {
        Options {
            cross_fmu: true,
            max_ops: 256,
            std: Std::Fmi2,
            fmus: Fmus::Octorotor,
        }
    }
}

impl Options {
    pub fn fmi3() -> Self {
        Options {
            std: Std::Fmi3,
            ..Options::default()
        }
    }
}

/// Step sizes: mostly ordinary, sometimes hostile.
const STEPS: &[f64] = &[
    1e-3,
    1e-3,
    1e-3,
    2e-3,
    5e-4,
    2.5e-3,
    1e-2,
    0.1,
    1.0,
    7e-3,
    1e-9,
    1e-300,
    5e-324,
    0.0,
    -0.0,
    -1e-3,
    f64::NAN,
    f64::INFINITY,
    f64::NEG_INFINITY,
    1e3,
    1e6,
    1e300,
    f64::MAX,
];

/// Slots per FMU.
pub const SLOTS: u8 = 3;

fn which(s: &mut Src) -> Which {
    if s.bool() { Which::Plant } else { Which::Ftc }
}

fn target(s: &mut Src, o: &Options) -> Target {
    match s.u8() % 16 {
        0 => Target::Null,
        1 if o.cross_fmu => Target::OtherFmu(s.u8() % SLOTS),
        _ => Target::Slot(s.u8() % SLOTS),
    }
}

fn handle(s: &mut Src) -> Handle {
    match s.u8() % 10 {
        0 => Handle::Null,
        1..=5 => Handle::Own(s.u8()),
        6 => Handle::Foreign(s.u8()),
        7 => Handle::Freed(s.u8()),
        _ => Handle::Garbage(s.u8()),
    }
}

fn string(s: &mut Src) -> Str {
    match s.u8() % 12 {
        0 => Str::Null,
        1 => Str::NotUtf8,
        2 => Str::Long(s.u16()),
        3 | 4 => Str::Path(s.u8() % 2),
        _ => Str::Text(s.pick(TEXTS)),
    }
}

fn vrs(s: &mut Src) -> Vrs {
    match s.u8() % 16 {
        0 => Vrs::Empty { null: s.bool() },
        1 => Vrs::NullWithLen(1 + s.u8() % 16),
        2 | 3 => Vrs::All,
        _ => {
            let limit = if s.one_in(8) { 300 } else { 12 };
            let n = 1 + s.below(limit);
            let picks = (0..n)
                .map(|_| match s.u8() % 16 {
                    0 => Pick::OtherType(s.u16()),
                    1 => Pick::Raw(s.u32()),
                    2 => Pick::Beyond,
                    3 => Pick::Dup(s.u8()),
                    _ => Pick::Valid(s.u16()),
                })
                .collect();
            Vrs::List(picks)
        }
    }
}

/// How many values a Set needs for `vrs` (None: the count of the type, known at run time).
fn count(vrs: &Vrs) -> usize {
    match vrs {
        Vrs::Empty { .. } => 0,
        Vrs::NullWithLen(n) => *n as usize,
        Vrs::All => 300,
        Vrs::List(p) => p.len(),
    }
}

fn values(s: &mut Src, ty: Ty, n: usize) -> Values {
    match ty {
        Ty::Real => Values::Reals(
            (0..n)
                .map(|_| {
                    if s.one_in(4) {
                        s.hostile_f64()
                    } else {
                        // Near the variable's start value, set at run time: scale in [0, 2].
                        f64::from_bits(0x7ff8_dead_0000_0000 | u64::from(s.u16()))
                    }
                })
                .collect(),
        ),
        Ty::Integer => Values::Integers(
            (0..n)
                .map(|_| match s.u8() % 6 {
                    0 => s.u32() as i32,
                    1 => i32::MIN,
                    2 => i32::MAX,
                    _ => i32::from(s.u8() % 8) - 2,
                })
                .collect(),
        ),
        Ty::Boolean => Values::Booleans(
            (0..n)
                .map(|_| match s.u8() % 8 {
                    0 => 2,
                    1 => -1,
                    2 => s.u32() as i32,
                    3..=5 => 1,
                    _ => 0,
                })
                .collect(),
        ),
        Ty::String => Values::Strings((0..n).map(|_| string(s)).collect()),
    }
}

/// The marker [`values`] uses for "near the start value, scaled by (payload / 65535) × 2".
pub fn near_start_scale(x: f64) -> Option<f64> {
    let bits = x.to_bits();
    (bits & 0xffff_ffff_0000_0000 == 0x7ff8_dead_0000_0000)
        .then(|| 2.0 * (bits & 0xffff) as f64 / 65535.0)
}

/// FMI 3.0's `nValues` error: mostly right, sometimes off by one or by more.
fn n_values(s: &mut Src, o: &Options) -> i16 {
    if o.std == Std::Fmi2 {
        return 0;
    }
    match s.u8() % 10 {
        0 => -1,
        1 => 1,
        2 => -(1 + i16::from(s.u8() % 16)),
        3 => 1 + i16::from(s.u8()),
        _ => 0,
    }
}

fn ty(s: &mut Src) -> Ty {
    match s.u8() % 8 {
        0..=3 => Ty::Real,
        4 => Ty::Integer,
        5 => Ty::Boolean,
        _ => Ty::String,
    }
}

fn blob(s: &mut Src) -> Blob {
    match s.u8() % 12 {
        0 => Blob::Empty { null: s.bool() },
        1 => Blob::NullWithLen(1 + s.u16() % 4096),
        2 => Blob::Random(s.u16() % 8192, s.u64()),
        3..=5 => Blob::Pool(s.u8()),
        _ => {
            let i = s.u8();
            let m = match s.u8() % 8 {
                0 => Mutation::Truncate(s.u16()),
                1 => Mutation::FlipBit(s.u16(), s.u8()),
                2 => Mutation::Append(1 + u16::from(s.u8())),
                _ => Mutation::Resign(match s.u8() % 9 {
                    0 => ResignedEdit::Byte(s.u16(), s.u8()),
                    1 => ResignedEdit::MachineState(s.u8()),
                    2 => ResignedEdit::Flags(s.u8()),
                    3 => ResignedEdit::Time(s.u8() % 5, s.hostile_f64()),
                    4 => ResignedEdit::TruncatePayload(s.u16()),
                    5 => ResignedEdit::PayloadOf(s.u8()),
                    _ => ResignedEdit::PayloadF64(s.u16(), s.hostile_f64()),
                }),
            };
            Blob::Mutated(i, m)
        }
    }
}

fn op(s: &mut Src, o: &Options) -> Op {
    let fmu = which(s);
    match s.u8() % 40 {
        0..=2 => Op::Instantiate {
            fmu,
            slot: s.u8() % SLOTS,
            name: if s.one_in(4) {
                string(s)
            } else {
                Str::Text("inst")
            },
            fmu_type: match s.u8() % 8 {
                0 => 0,
                1 => s.u32() as i32,
                _ => 1,
            },
            guid: match s.u8() % 10 {
                0 => 1,
                1 => 2,
                2 => 3,
                _ => 0,
            },
            resources: match o.fmus {
                Fmus::Octorotor => s.u8() % 6,
                Fmus::System => match s.u8() % 14 {
                    k @ 0..=6 => k,
                    _ => 1,
                },
            },
            callbacks: match s.u8() % 10 {
                0 => 0,
                1 => 1,
                _ => 2,
            },
            visible: s.c_bool(),
            logging_on: s.c_bool(),
        },
        3 => Op::FreeInstance(fmu, target(s, o)),
        4 | 5 => Op::Setup {
            fmu,
            target: target(s, o),
            tol_defined: s.c_bool(),
            tol: if s.bool() { 1e-6 } else { s.hostile_f64() },
            start: if s.bool() { 0.0 } else { s.hostile_f64() },
            stop_defined: s.c_bool(),
            stop: if s.bool() { 10.0 } else { s.hostile_f64() },
        },
        6..=9 => Op::Lifecycle(fmu, target(s, o), s.u8() % 5),
        10 => {
            let on = s.c_bool();
            let t = target(s, o);
            if s.one_in(4) {
                Op::DebugLogging {
                    fmu,
                    target: t,
                    on,
                    categories: None,
                    n: s.u8() % 4,
                }
            } else {
                let n = s.u8() % 4;
                let cats = (0..n)
                    .map(|_| match s.u8() % 10 {
                        0 => string(s),
                        1 => Str::Text("logAll"),
                        k => Str::Text(
                            [
                                "logEvents",
                                "logStatusWarning",
                                "logStatusDiscard",
                                "logStatusError",
                                "logStatusFatal",
                                "logCalls",
                                "logcalls",
                                "logNothing",
                            ][k as usize - 2],
                        ),
                    })
                    .collect();
                Op::DebugLogging {
                    fmu,
                    target: t,
                    on,
                    categories: Some(cats),
                    n,
                }
            }
        }
        11..=14 => Op::Get {
            fmu,
            target: target(s, o),
            ty: ty(s),
            vrs: vrs(s),
            value_null: s.one_in(16),
            n_values: n_values(s, o),
        },
        15..=18 => {
            let t = target(s, o);
            let ty = ty(s);
            let v = vrs(s);
            let n = count(&v);
            Op::Set {
                fmu,
                target: t,
                values: values(s, ty, n),
                vrs: v,
                value_null: s.one_in(16),
                n_values: n_values(s, o),
            }
        }
        19..=21 => Op::DoStep {
            fmu,
            target: target(s, o),
            t_kind: match s.u8() % 8 {
                0 => 1,
                1 => 2,
                2 => 3,
                _ => 0,
            },
            t_offset: s.hostile_f64(),
            h: s.pick(STEPS),
            no_set_prior: s.c_bool(),
            null_out: if o.std == Std::Fmi3 && s.one_in(12) {
                1 + s.u8() % 4
            } else {
                0
            },
        },
        22..=24 => Op::Init {
            fmu,
            target: target(s, o),
            stop: match s.u8() % 4 {
                0 => Some(0.05 + s.unit()),
                _ => None,
            },
            params: (0..s.u8() % 4)
                .map(|_| {
                    (
                        s.u16(),
                        if s.one_in(2) {
                            s.hostile_f64()
                        } else {
                            f64::from_bits(0x7ff8_dead_0000_0000 | u64::from(s.u16()))
                        },
                    )
                })
                .collect(),
        },
        25..=27 => Op::Run {
            fmu,
            target: target(s, o),
            steps: 1 + s.u16() % 64,
            h: s.pick(&[1e-3, 1e-3, 1e-3, 2e-3, 5e-4, 1e-2]),
            drive: match s.u8() % 8 {
                0 | 1 => Drive::Hover,
                2 | 3 => Drive::Jitter,
                4 | 5 => Drive::Edge,
                _ => Drive::Hostile,
            },
            seed: s.u64(),
        },
        28 | 29 => Op::GetState {
            fmu,
            target: target(s, o),
            into: if s.bool() { Handle::Null } else { handle(s) },
            outer_null: s.one_in(16),
        },
        30 | 31 => Op::SetState(fmu, target(s, o), handle(s)),
        32 => Op::FreeState {
            fmu,
            target: target(s, o),
            handle: handle(s),
            outer_null: s.one_in(16),
        },
        33 => Op::StateSize {
            fmu,
            target: target(s, o),
            handle: handle(s),
            size_null: s.one_in(8),
        },
        34 => Op::Serialize {
            fmu,
            target: target(s, o),
            handle: handle(s),
            size: match s.u8() % 10 {
                0 => Size::Minus(s.u16()),
                1 => Size::Plus(s.u16() % 1024),
                2 => Size::Zero,
                3 => Size::NullBuffer,
                _ => Size::Exact,
            },
        },
        35 | 36 => Op::Deserialize {
            fmu,
            target: target(s, o),
            blob: blob(s),
            into: if s.bool() { Handle::Null } else { handle(s) },
            outer_null: s.one_in(16),
        },
        37 if o.std == Std::Fmi3 => Op::Fmi3Only {
            fmu,
            target: target(s, o),
            function: s.u8(),
            n: if s.bool() { 0 } else { 1 + s.u8() % 3 },
        },
        37 => Op::Status {
            fmu,
            target: target(s, o),
            function: s.u8() % 5,
            kind: match s.u8() % 8 {
                0 => s.u32() as i32,
                k => i32::from(k % 4),
            },
            value_null: s.one_in(8),
        },
        38 => Op::Unsupported(fmu, target(s, o), s.u8() % 3),
        _ => Op::Platform(fmu),
    }
}

/// Decode a whole program.
pub fn decode(data: &[u8], o: &Options) -> Vec<Op> {
    let mut s = Src::new(data);
    let mut ops = Vec::new();
    while !s.exhausted() && ops.len() < o.max_ops {
        ops.push(op(&mut s, o));
    }
    ops
}
