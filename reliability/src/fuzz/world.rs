//! The executor: runs a program against both FMU binaries through the C ABI, keeps a shadow
//! of every instance (its state, time, stop time and FMUstates, predicted from the
//! documentation), and checks after every call:
//!
//! 1. the status is an `fmi2Status` and never `fmi2Pending`; no call returns `fmi2Fatal` and
//!    no panic reaches the boundary (a caught panic is logged "panic in the model");
//! 2. every log line uses the format `"%s"`, a declared category and the instance's name; a
//!    call returning `fmi2Discard`/`fmi2Error`/`fmi2Fatal` to an instance with a logger logs
//!    exactly one line with that status, starting with the function's name, and a call
//!    returning `fmi2OK` logs no such line;
//! 3. the state machine: a call the table forbids returns `fmi2Error` ("Illegal call
//!    sequence"); a call predicted to be invalid (NULL array with nvr > 0, unknown, mistyped,
//!    non-finite, out-of-range or unsettable values, bad step, bad time, bad FMUstate…) returns
//!    `fmi2Error`; a valid one returns what the documentation says; the machine state and the
//!    time read back from the instance's own FMUstate equal the shadow's;
//! 4. an `fmi2Error` that does not announce the *error* state, and every query (getters,
//!    status, FMUstate serialisation, logging switches), leaves the instance's serialized state
//!    byte for byte unchanged; a state set with `fmi2SetFMUstate` reads back byte for byte;
//! 5. every Real returned with `fmi2OK` is finite, Booleans are 0/1, strings are valid; the
//!    controller's `Omega_cmd` and the plant's `Omega_actual` are in [0, Ω_max] once
//!    initialised.
//!
//! A violation panics with the program position and the call; the callers (the smoke run,
//! libFuzzer, the campaign binary) report it.
//!
//! The same executor drives the FMI 3.0 ABI of the same binaries (`World::with_std`): the
//! shadow, the oracle's predictions and every check above are shared; what differs (the
//! argument lists, arrays and `nValues`, the `logMessage` callback, the out-arguments of
//! `fmi3DoStep`, the functions FMI 3.0 adds) is in `world_fmi3.rs`.

use super::ops::*;
use super::oracle::{self, F, Header, M};
use crate::abi::{self, C, State};
use crate::binaries::{self, Fmus, Which};
use crate::fmu::Loaded;
use crate::log::{self, Sink};
use abi3::{Abi, GUARD, GUARD_PTR, Refs, var_type};
use core::ffi::{c_char, c_int, c_void};
use fmi_abi::fmi2::CallbackFunctions;
use fmi2_import::VarType;
use octorotor::splitmix::SplitMix64;
use std::collections::{HashMap, HashSet};
use std::ffi::{CStr, CString};
use std::fmt::Write as _;
use std::hash::{DefaultHasher, Hash, Hasher};

/// Both FMUs of a pair, loaded once per process.
pub struct Harness {
    /// Which pair.
    pub fmus: Fmus,
    pub plant: Loaded,
    pub ftc: Loaded,
    /// The resource locations of `Op::Instantiate`'s codes 1, 2 and 6 as `file:` URIs
    /// (FMI 2.0's `fmuResourceLocation`): the pair's resources, the corrupt (octorotor) or
    /// another system's (generated pair) gains, another system's resources.
    uris: [String; 3],
    /// The same directories as native paths (FMI 3.0's `resourcePath`).
    dirs: [String; 3],
    gains_ok: String,
    gains_bad: String,
}

impl Harness {
    /// The octorotor pair.
    pub fn load() -> Result<Harness, String> {
        let ok_dir = binaries::ftc_resources();
        let bad_dir = binaries::corrupt_ftc_resources();
        Ok(Harness {
            fmus: Fmus::Octorotor,
            plant: Loaded::load(Which::Plant)?,
            ftc: Loaded::load(Which::Ftc)?,
            uris: [ok_dir, bad_dir, ok_dir].map(uri),
            dirs: [ok_dir, bad_dir, ok_dir].map(dir),
            gains_ok: ok_dir.join("gains.toml").display().to_string(),
            gains_bad: bad_dir.join("gains.toml").display().to_string(),
        })
    }
    /// The generated pair of [`binaries::system_files`]: the generic binaries, the XML
    /// `octoftc fmus` writes for that system, its resources directories.
    pub fn load_system() -> Result<Harness, String> {
        let f = binaries::system_files();
        let dirs = [&f.resources, &f.other_gains, &f.other_system];
        Ok(Harness {
            fmus: Fmus::System,
            plant: Loaded::load_system(Which::Plant, f)?,
            ftc: Loaded::load_system(Which::Ftc, f)?,
            uris: dirs.map(|d| uri(d)),
            dirs: dirs.map(|d| dir(d)),
            gains_ok: f.resources.join("gains.toml").display().to_string(),
            gains_bad: f.other_gains.join("gains.toml").display().to_string(),
        })
    }
    pub fn fmu(&self, w: Which) -> &Loaded {
        match w {
            Which::Plant => &self.plant,
            Which::Ftc => &self.ftc,
        }
    }
    /// The process-wide octorotor harness (libFuzzer and fuzz-campaign run many programs per
    /// process).
    pub fn global() -> &'static Harness {
        Self::global_for(Fmus::Octorotor)
    }
    /// The process-wide harness of a pair.
    pub fn global_for(fmus: Fmus) -> &'static Harness {
        static H: [std::sync::OnceLock<Harness>; 2] =
            [std::sync::OnceLock::new(), std::sync::OnceLock::new()];
        H[fmus as usize].get_or_init(|| {
            match fmus {
                Fmus::Octorotor => Harness::load(),
                Fmus::System => Harness::load_system(),
            }
            .unwrap_or_else(|e| panic!("{e}"))
        })
    }
}

fn uri(p: &std::path::Path) -> String {
    format!("file://{}/", p.display())
}
fn dir(p: &std::path::Path) -> String {
    format!("{}/", p.display())
}

fn idx(w: Which) -> usize {
    match w {
        Which::Plant => 0,
        Which::Ftc => 1,
    }
}
fn other(w: Which) -> Which {
    match w {
        Which::Plant => Which::Ftc,
        Which::Ftc => Which::Plant,
    }
}

/// Figures of a campaign.
#[derive(Default, Debug, Clone)]
pub struct Stats {
    pub programs: u64,
    /// FMI calls made by programs (the harness's own state probes not counted).
    pub calls: u64,
    /// (fmu, function, state before, status) seen.
    pub coverage: HashSet<(u8, F, M, i32)>,
    /// Hashes of each program's call sequence [(fmu, function, status)].
    pub sequences: HashSet<u64>,
    /// Calls per returned status.
    pub statuses: [u64; 6],
    /// fmi2Error calls that moved an instance into the *error* state.
    pub into_error_state: u64,
    /// Distinct first lines of error messages (function: reason up to the first digit).
    pub reasons: HashMap<String, u64>,
}

impl Stats {
    pub fn merge(&mut self, o: &Stats) {
        self.programs += o.programs;
        self.calls += o.calls;
        self.coverage.extend(o.coverage.iter().copied());
        self.sequences.extend(o.sequences.iter().copied());
        for (a, b) in self.statuses.iter_mut().zip(o.statuses) {
            *a += b;
        }
        self.into_error_state += o.into_error_state;
        for (k, v) in &o.reasons {
            *self.reasons.entry(k.clone()).or_default() += v;
        }
    }
    /// (state, function) pairs exercised, of the 7 × 34 × 2 possible.
    pub fn state_function_pairs(&self) -> usize {
        self.coverage
            .iter()
            .map(|(w, f, m, _)| (*w, *f, *m))
            .collect::<HashSet<_>>()
            .len()
    }
}

/// The shadow of one instance.
#[derive(Clone, Debug)]
struct Shadow {
    m: M,
    time: f64,
    start: f64,
    stop: Option<f64>,
    last_successful_time: f64,
    /// Live FMUstates and the bytes each holds.
    handles: Vec<(State, Vec<u8>)>,
}

struct Inst {
    c: C,
    name: String,
    sink: Box<Sink>,
    _callbacks: Box<CallbackFunctions>,
    logger: bool,
    sh: Shadow,
    /// The instance's serialized state after the last call (None: unknown or fatal).
    cached: Option<Vec<u8>>,
}

/// Where a call goes.
#[derive(Copy, Clone)]
enum Dest {
    Live(Which, usize),
    Null,
    /// A live instance of `.0` passed to the other FMU's function.
    Cross(Which, usize),
}

/// What a call must return, given the shadow.
#[derive(Copy, Clone, Debug, PartialEq)]
enum Pred {
    /// The state table forbids the call.
    Illegal,
    MustError,
    MustOk,
    MustDiscard,
    /// OK, or Error (model-level validation), or, for DoStep, Discard.
    Any,
}

/// The `Run` macro's inputs: a SplitMix64 stream, with a symmetric draw in [-1, 1).
struct Mix(SplitMix64);
impl Mix {
    fn next(&mut self) -> u64 {
        self.0.next_u64()
    }
    fn sym(&mut self) -> f64 {
        2.0 * self.0.unit() - 1.0
    }
}

/// One program's world.
pub struct World<'h> {
    h: &'h Harness,
    slots: [[Option<Inst>; SLOTS as usize]; 2],
    freed: Vec<State>,
    pool: Vec<Vec<u8>>,
    pool_next: usize,
    trace: DefaultHasher,
    pub stats: Stats,
    step: usize,
    op: String,
    counter: u64,
    /// Keeps garbage-pointer targets alive for the program.
    scratch: Vec<u64>,
    /// Accept fmi2Fatal (never, in the campaign; tests of known-fatal paths set it).
    pub allow_fatal: bool,
    /// The ABI the program drives.
    pub std: Std,
}

macro_rules! violation {
    ($w:expr, $($arg:tt)*) => {
        panic!("invariant violated at op {} ({}): {}", $w.step, $w.op, format!($($arg)*))
    };
}

// After the macro, which it uses.
#[path = "world_fmi3.rs"]
mod abi3;
pub use abi3::FMI3_ONLY;

impl<'h> World<'h> {
    pub fn new(h: &'h Harness) -> Self {
        Self::with_std(h, Std::Fmi2)
    }

    /// A world that drives the `std` ABI of both binaries.
    pub fn with_std(h: &'h Harness, std: Std) -> Self {
        World {
            std,
            h,
            slots: Default::default(),
            freed: Vec::new(),
            pool: Vec::new(),
            pool_next: 0,
            trace: DefaultHasher::new(),
            stats: Stats::default(),
            step: 0,
            op: String::new(),
            counter: 0,
            scratch: vec![0; 64],
            allow_fatal: false,
        }
    }

    fn inst(&self, w: Which, s: usize) -> &Inst {
        self.slots[idx(w)][s].as_ref().expect("live slot")
    }
    fn inst_mut(&mut self, w: Which, s: usize) -> &mut Inst {
        self.slots[idx(w)][s].as_mut().expect("live slot")
    }

    fn dest(&self, w: Which, t: Target) -> Dest {
        match t {
            Target::Null => Dest::Null,
            Target::Slot(s) => {
                let s = s as usize % SLOTS as usize;
                if self.slots[idx(w)][s].is_some() {
                    Dest::Live(w, s)
                } else {
                    Dest::Null
                }
            }
            Target::OtherFmu(s) => {
                let s = s as usize % SLOTS as usize;
                if self.slots[idx(other(w))][s].is_some() {
                    Dest::Cross(other(w), s)
                } else {
                    Dest::Null
                }
            }
        }
    }

    /// The instance's serialized state, through its own FMUstate functions.
    fn probe(&mut self, w: Which, s: usize) -> Option<Vec<u8>> {
        let (c, m) = {
            let i = self.inst(w, s);
            (i.c, i.sh.m)
        };
        if m == M::Fatal {
            return None;
        }
        if let Some(b) = &self.inst(w, s).cached {
            return Some(b.clone());
        }
        let api = self.abi(w);
        let mark = self.inst(w, s).sink.len();
        let mut st: State = core::ptr::null_mut();
        // SAFETY: `c` is live; the pointers are valid locals.
        let r = unsafe { api.get_fmu_state(c, &mut st) };
        if r != abi::OK || st.is_null() {
            violation!(
                self,
                "probe: fmi2GetFMUstate returned {} in state {}: {:?}",
                self.status_name(r),
                m.name(),
                self.inst(w, s).sink.since(mark)
            );
        }
        let mut n = 0usize;
        let r = unsafe { api.serialized_fmu_state_size(c, st, &mut n) };
        if r != abi::OK {
            violation!(self, "probe: fmi2SerializedFMUstateSize returned {r}");
        }
        let mut b = vec![0u8; n];
        let r = unsafe { api.serialize_fmu_state(c, st, b.as_mut_ptr(), n) };
        if r != abi::OK {
            violation!(self, "probe: fmi2SerializeFMUstate returned {r}");
        }
        let r = unsafe { api.free_fmu_state(c, &mut st) };
        if r != abi::OK || !st.is_null() {
            violation!(self, "probe: fmi2FreeFMUstate returned {r}");
        }
        let h = Header::parse(&b);
        let Some(h) = h else {
            violation!(self, "probe: a state of {} bytes", b.len());
        };
        if oracle::envelope_check(&b, &self.h.fmu(w).guid16).is_err() {
            violation!(
                self,
                "probe: the FMU's own state fails the documented checks"
            );
        }
        if h.machine != m as u8 {
            violation!(
                self,
                "{} is in state {} (byte {}), the documentation says {}",
                self.inst(w, s).name,
                M::from_byte(h.machine).map_or("?", M::name),
                h.machine,
                m.name()
            );
        }
        self.inst_mut(w, s).cached = Some(b.clone());
        Some(b)
    }

    fn add_to_pool(&mut self, b: Vec<u8>) {
        const POOL: usize = 24;
        if self.pool.len() < POOL {
            self.pool.push(b);
        } else {
            self.pool[self.pool_next % POOL] = b;
            self.pool_next += 1;
        }
    }

    /// Run `call` on `d` and check the invariants common to every instance function.
    /// Returns the status and the messages of the call.
    fn invoke(
        &mut self,
        fw: Which,
        d: Dest,
        f: F,
        mut pred: Pred,
        call: impl FnOnce(Abi<'h>, C) -> i32,
    ) -> (i32, Vec<log::Entry>) {
        let api = self.abi(fw);
        let (c, before) = match d {
            Dest::Null => {
                let r = call(api, core::ptr::null_mut());
                self.record(fw, f, M::Instantiated, r, true);
                if f != F::FreeInstance && r != abi::ERROR {
                    violation!(
                        self,
                        "{} with a NULL component returned {r}",
                        f.name_in(self.std)
                    );
                }
                return (r, Vec::new());
            }
            Dest::Cross(w, s) => {
                let before = self.probe(w, s);
                let victim = self.inst(w, s).c;
                let mark = self.inst(w, s).sink.len();
                let r = call(api, victim);
                self.record(fw, f, M::Instantiated, r, true);
                if f != F::FreeInstance && r != abi::ERROR {
                    violation!(
                        self,
                        "{} of {} accepted an instance of {} ({})",
                        f.name_in(self.std),
                        self.h.fmu(fw).identifier,
                        self.h.fmu(w).identifier,
                        self.status_name(r)
                    );
                }
                let logged = self.inst(w, s).sink.since(mark);
                if !logged.is_empty() {
                    violation!(self, "a foreign call logged into the victim: {logged:?}");
                }
                self.inst_mut(w, s).cached = None;
                if self.probe(w, s) != before {
                    violation!(self, "a call through the wrong FMU changed the instance");
                }
                return (r, Vec::new());
            }
            Dest::Live(w, s) => (self.inst(w, s).c, self.probe(w, s)),
        };
        let Dest::Live(w, s) = d else { unreachable!() };
        let m = self.inst(w, s).sh.m;
        if !f.allowed_in(self.std, m) {
            pred = Pred::Illegal;
        }
        let mark = self.inst(w, s).sink.len();
        let r = call(api, c);
        self.record(w, f, m, r, false);
        let msgs = self.inst(w, s).sink.since(mark);
        self.check_log(w, s, f, r, &msgs);
        if !(0..=4).contains(&r) {
            violation!(
                self,
                "{} returned {r}, not an fmi2Status",
                f.name_in(self.std)
            );
        }
        if r == abi::FATAL {
            self.inst_mut(w, s).sh.m = M::Fatal;
            self.inst_mut(w, s).cached = None;
            if msgs.iter().any(|e| e.message.contains("panic")) {
                violation!(self, "a panic reached the boundary: {msgs:?}");
            }
            if !self.allow_fatal {
                violation!(self, "{} returned fmi2Fatal: {msgs:?}", f.name_in(self.std));
            }
            return (r, msgs);
        }
        let error_text = || {
            msgs.iter()
                .find(|e| e.status == abi::ERROR)
                .map(|e| e.message.clone())
                .unwrap_or_default()
        };
        let ok = match pred {
            Pred::Illegal => {
                r == abi::ERROR
                    && (!self.inst(w, s).logger
                        || (error_text().contains("Illegal call sequence")
                            || (f == F::CancelStep && error_text().contains("Illegal"))))
            }
            Pred::MustError => r == abi::ERROR,
            Pred::MustOk => r == abi::OK,
            Pred::MustDiscard => r == abi::DISCARD,
            Pred::Any => r == abi::OK || r == abi::ERROR || (r == abi::DISCARD && f == F::DoStep),
        };
        if !ok {
            violation!(
                self,
                "{} in state {} returned {}, expected {pred:?}; log: {msgs:?}",
                f.name_in(self.std),
                m.name(),
                self.status_name(r)
            );
        }
        if r == abi::ERROR {
            let text = error_text();
            // "fmi2SetReal: value -inf for \"y[3]\" …" → "fmi2SetReal: value -inf for ": the
            // function, then the reason up to its first number or quoted name.
            let (function, rest) = text.split_once(": ").unwrap_or(("", &text));
            if let Some(k) = rest.split(|c: char| c.is_ascii_digit() || c == '"').next() {
                let key = format!("{function}: {k}");
                *self.stats.reasons.entry(key).or_default() += 1;
            }
            if text.contains("(the instance is now in state error)") {
                self.stats.into_error_state += 1;
                self.inst_mut(w, s).sh.m = M::Error;
                self.inst_mut(w, s).cached = None;
            } else {
                // Argument errors leave the instance unchanged (docs/fmi.md, Errors).
                self.inst_mut(w, s).cached = None;
                let after = self.probe(w, s);
                if after != before {
                    violation!(
                        self,
                        "{} returned fmi2Error ({text}) but changed the instance",
                        f.name_in(self.std)
                    );
                }
            }
        } else if f.pure() {
            self.inst_mut(w, s).cached = None;
            let after = self.probe(w, s);
            if after != before {
                violation!(self, "{} changed the instance's state", f.name_in(self.std));
            }
        } else {
            self.inst_mut(w, s).cached = None;
        }
        (r, msgs)
    }

    fn record(&mut self, w: Which, f: F, m: M, r: i32, null: bool) {
        self.stats.calls += 1;
        let st = if null { M::Instantiated } else { m };
        self.stats.coverage.insert((idx(w) as u8, f, st, r));
        if (0..6).contains(&r) {
            self.stats.statuses[r as usize] += 1;
        }
        (idx(w), f, r).hash(&mut self.trace);
    }

    fn check_log(&self, w: Which, s: usize, f: F, r: i32, msgs: &[log::Entry]) {
        let i = self.inst(w, s);
        // FMI 3.0's logMessage has neither a format string nor the instance name.
        for e in msgs.iter().filter(|_| self.std == Std::Fmi2) {
            if e.format.as_deref() != Some("%s") {
                violation!(self, "log line not sent as (\"%s\", message): {e:?}");
            }
            if e.instance != i.name {
                violation!(
                    self,
                    "log line names instance {:?}, not {:?}",
                    e.instance,
                    i.name
                );
            }
        }
        for e in msgs {
            if !oracle::CATEGORIES.contains(&e.category.as_str()) {
                violation!(self, "undeclared log category: {e:?}");
            }
        }
        if !i.logger {
            if !msgs.is_empty() {
                violation!(self, "an instance without logger logged");
            }
            return;
        }
        let errors: Vec<&log::Entry> = msgs
            .iter()
            .filter(|e| {
                e.status == abi::ERROR || e.status == abi::FATAL || e.status == abi::DISCARD
            })
            .collect();
        if r == abi::ERROR || r == abi::FATAL || r == abi::DISCARD {
            if errors.len() != 1 || errors[0].status != r {
                violation!(
                    self,
                    "{} returned {} with {} error lines: {msgs:?}",
                    f.name_in(self.std),
                    self.status_name(r),
                    errors.len()
                );
            }
            let m = &errors[0].message;
            let prefix = format!("{}: ", f.name_in(self.std));
            if !m.starts_with(&prefix) || m.len() <= prefix.len() + 3 {
                violation!(
                    self,
                    "error line does not say which call failed and why: {m:?}"
                );
            }
        } else if !errors.is_empty() {
            violation!(
                self,
                "{} returned {} but logged an error: {errors:?}",
                f.name_in(self.std),
                self.status_name(r)
            );
        }
    }

    /// After a call that may change the instance: its state byte and time must be the shadow's.
    fn verify(&mut self, w: Which, s: usize) {
        if let Some(b) = self.probe(w, s) {
            let h = Header::parse(&b).expect("probed");
            let sh = &self.inst(w, s).sh;
            if h.time.to_bits() != sh.time.to_bits() && !(h.time == 0.0 && sh.time == 0.0) {
                violation!(
                    self,
                    "the FMU time is {:e}, the documentation says {:e}",
                    h.time,
                    sh.time
                );
            }
            if h.last_successful_time != sh.last_successful_time {
                violation!(
                    self,
                    "last successful time {:e}, the documentation says {:e}",
                    h.last_successful_time,
                    sh.last_successful_time
                );
            }
            self.add_to_pool(b);
        }
    }

    // ---- argument construction -----------------------------------------------------------

    fn vrs_of(&self, w: Which, ty: Ty) -> (&'h [u32], [&'h [u32]; 3]) {
        let f = self.h.fmu(w);
        let (a, b, c, d) = match self.std {
            Std::Fmi2 => (
                &f.reals[..],
                &f.integers[..],
                &f.booleans[..],
                &f.strings[..],
            ),
            Std::Fmi3 => (
                &f.refs3[0][..],
                &f.refs3[1][..],
                &f.refs3[2][..],
                &f.refs3[3][..],
            ),
        };
        match ty {
            Ty::Real => (a, [b, c, d]),
            Ty::Integer => (b, [a, c, d]),
            Ty::Boolean => (c, [a, b, d]),
            Ty::String => (d, [a, b, c]),
        }
    }

    /// The vr array (None: NULL pointer) and nvr.
    fn build_vrs(&self, w: Which, ty: Ty, v: &Vrs) -> (Option<Vec<u32>>, usize) {
        let (own, others) = self.vrs_of(w, ty);
        match v {
            Vrs::Empty { null: true } => (None, 0),
            Vrs::Empty { null: false } => (Some(Vec::new()), 0),
            Vrs::NullWithLen(n) => (None, *n as usize),
            Vrs::All => (Some(own.to_vec()), own.len()),
            Vrs::List(picks) => {
                let mut out: Vec<u32> = Vec::with_capacity(picks.len());
                for p in picks {
                    let vr = match *p {
                        Pick::Valid(i) if !own.is_empty() => own[i as usize % own.len()],
                        Pick::OtherType(i) => {
                            let pool: Vec<u32> =
                                others.iter().flat_map(|x| x.iter()).copied().collect();
                            if pool.is_empty() {
                                u32::MAX
                            } else {
                                pool[i as usize % pool.len()]
                            }
                        }
                        // FMI 3.0: an array element's FMI 2.0 reference is not a reference.
                        Pick::Raw(x)
                            if self.std == Std::Fmi3
                                && x % 4 == 0
                                && !self.h.fmu(w).inner3.is_empty() =>
                        {
                            let inner = &self.h.fmu(w).inner3;
                            inner[(x / 4) as usize % inner.len()]
                        }
                        Pick::Raw(x) => x,
                        Pick::Beyond => self.h.fmu(w).max_vr + 1,
                        Pick::Dup(k) if !out.is_empty() => {
                            out[out.len() - 1 - (k as usize % out.len())]
                        }
                        _ => self.h.fmu(w).max_vr.wrapping_add(7),
                    };
                    out.push(vr);
                }
                let n = out.len();
                (Some(out), n)
            }
        }
    }

    fn c_string(&self, s: &Str) -> Option<Vec<u8>> {
        let mut b = match s {
            Str::Null => return None,
            Str::Text(t) => t.as_bytes().to_vec(),
            Str::NotUtf8 => vec![b'g', 0xff, 0xfe, b'x'],
            Str::Long(n) => vec![b'a'; 1 + *n as usize % 20_000],
            Str::Path(0) => self.h.gains_ok.as_bytes().to_vec(),
            Str::Path(_) => self.h.gains_bad.as_bytes().to_vec(),
        };
        b.push(0);
        Some(b)
    }

    fn str_ok(&self, s: &Str) -> bool {
        !matches!(s, Str::Null | Str::NotUtf8)
    }

    fn live_handles_except(&self, w: Which, s: usize) -> Vec<State> {
        let mut out = Vec::new();
        for (wi, slots) in self.slots.iter().enumerate() {
            for (si, i) in slots.iter().enumerate() {
                if let Some(i) = i
                    && !(wi == idx(w) && si == s)
                {
                    out.extend(i.sh.handles.iter().map(|(p, _)| *p));
                }
            }
        }
        out
    }

    /// The pointer value for `h`, and whether it is a live state of the target.
    fn handle(&mut self, d: Dest, h: Handle) -> (State, Option<usize>) {
        let (w, s) = match d {
            Dest::Live(w, s) => (w, s),
            _ => (Which::Plant, usize::MAX),
        };
        let own: Vec<State> = match d {
            Dest::Live(w, s) => self.inst(w, s).sh.handles.iter().map(|(p, _)| *p).collect(),
            _ => Vec::new(),
        };
        let position = |p: State| own.iter().position(|q| *q == p);
        let garbage = |k: u8, me: &mut Self| -> State {
            match k % 8 {
                0 => 1usize as State,
                1 => 0x10 as State,
                2 => 0x1000 as State,
                3 => (usize::MAX & !7) as State,
                4 => me.scratch.as_mut_ptr() as State,
                5 => match d {
                    Dest::Live(w, s) => me.inst(w, s).c,
                    _ => 8 as State,
                },
                6 => {
                    // A fake state box: the layer's tag, then junk.
                    me.scratch[0] = u64::from_le_bytes(*b"FMI2SBOX");
                    me.scratch.as_mut_ptr() as State
                }
                _ => usize::MAX as State,
            }
        };
        let p = match h {
            Handle::Null => core::ptr::null_mut(),
            Handle::Own(i) if !own.is_empty() => own[i as usize % own.len()],
            Handle::Own(_) => core::ptr::null_mut(),
            Handle::Foreign(i) => {
                let f = self.live_handles_except(w, s);
                if f.is_empty() {
                    garbage(i, self)
                } else {
                    f[i as usize % f.len()]
                }
            }
            Handle::Freed(i) if !self.freed.is_empty() => self.freed[i as usize % self.freed.len()],
            Handle::Freed(i) | Handle::Garbage(i) => garbage(i, self),
        };
        // A freed pointer value may have been reused for a live state (ABA): resolve.
        (p, if p.is_null() { None } else { position(p) })
    }

    fn blob(&mut self, b: &Blob, w: Which) -> (Option<Vec<u8>>, usize) {
        let pooled = |i: u8, me: &Self| -> Vec<u8> {
            if me.pool.is_empty() {
                Vec::new()
            } else {
                me.pool[i as usize % me.pool.len()].clone()
            }
        };
        match b {
            Blob::Empty { null: true } => (None, 0),
            Blob::Empty { null: false } => (Some(Vec::new()), 0),
            Blob::NullWithLen(n) => (None, *n as usize),
            Blob::Random(n, seed) => {
                let mut m = Mix(SplitMix64(*seed));
                let mut v: Vec<u8> = (0..*n).map(|_| m.next() as u8).collect();
                if v.len() >= 8 && m.next().is_multiple_of(2) {
                    v[..8].copy_from_slice(b"FMI2STAT");
                }
                let n = v.len();
                (Some(v), n)
            }
            Blob::Pool(i) => {
                let v = pooled(*i, self);
                let n = v.len();
                (Some(v), n)
            }
            Blob::Mutated(i, m) => {
                let mut v = pooled(*i, self);
                match m {
                    Mutation::Truncate(k) => {
                        let k = *k as usize % v.len().max(1);
                        v.truncate(k);
                    }
                    Mutation::FlipBit(pos, bit) => {
                        if !v.is_empty() {
                            let p = *pos as usize % v.len();
                            v[p] ^= 1 << (bit % 8);
                        }
                    }
                    Mutation::Append(n) => v.extend(std::iter::repeat_n(0xa5, *n as usize)),
                    Mutation::Resign(e) => {
                        let len = v.len();
                        if len >= oracle::HEADER_LEN + oracle::CHECKSUM_LEN {
                            match e {
                                ResignedEdit::Byte(pos, x) => {
                                    let span = len - oracle::CHECKSUM_LEN - 12;
                                    v[12 + *pos as usize % span] = *x;
                                }
                                ResignedEdit::MachineState(x) => v[28] = *x,
                                ResignedEdit::Flags(x) => v[29] = *x,
                                ResignedEdit::Time(k, x) => {
                                    let o = 32 + 8 * *k as usize;
                                    v[o..o + 8].copy_from_slice(&x.to_le_bytes());
                                }
                                ResignedEdit::PayloadF64(k, x) => {
                                    let n = (len - oracle::HEADER_LEN - oracle::CHECKSUM_LEN) / 8;
                                    if n > 0 {
                                        let o = oracle::HEADER_LEN + 8 * (*k as usize % n);
                                        v[o..o + 8].copy_from_slice(&x.to_le_bytes());
                                    }
                                }
                                ResignedEdit::TruncatePayload(k) => {
                                    let n = len - oracle::HEADER_LEN - oracle::CHECKSUM_LEN;
                                    let keep = *k as usize % n.max(1);
                                    v.drain(oracle::HEADER_LEN + keep..len - oracle::CHECKSUM_LEN);
                                }
                                ResignedEdit::PayloadOf(j) => {
                                    let src = pooled(*j, self);
                                    let p = oracle::payload(&src).to_vec();
                                    v.splice(oracle::HEADER_LEN..len - oracle::CHECKSUM_LEN, p);
                                }
                            }
                            // Keep the target FMU's GUID unless the edit was to the GUID itself.
                            let _ = w;
                            oracle::resign(&mut v);
                        }
                    }
                }
                let n = v.len();
                (Some(v), n)
            }
        }
    }

    // ---- the ops ---------------------------------------------------------------------------

    pub fn run(&mut self, ops: &[Op]) {
        self.stats.programs += 1;
        for (k, op) in ops.iter().enumerate() {
            self.step = k;
            self.op.clear();
            let _ = write!(self.op, "{op:?}");
            if self.op.len() > 300 {
                let cut = (0..=300)
                    .rev()
                    .find(|i| self.op.is_char_boundary(*i))
                    .unwrap_or(0);
                self.op.truncate(cut);
                self.op.push('…');
            }
            self.exec(op);
        }
        self.step = ops.len();
        self.op = "end of program: freeing every instance".into();
        // Free in an order that depends on the program: FMUstates the master never freed go
        // with their instance.
        let mut live: Vec<(Which, usize)> = Vec::new();
        for w in Which::BOTH {
            for s in 0..SLOTS as usize {
                if self.slots[idx(w)][s].is_some() {
                    live.push((w, s));
                }
            }
        }
        let n = live.len().max(1);
        live.rotate_left(ops.len() % n);
        if ops.len() % 2 == 1 {
            live.reverse();
        }
        for (w, s) in live {
            self.free(w, s);
        }
        self.stats.sequences.insert(self.trace.finish());
    }

    fn free(&mut self, w: Which, s: usize) {
        let Some(i) = self.slots[idx(w)][s].take() else {
            return;
        };
        let api = self.abi(w);
        let mark = i.sink.len();
        // SAFETY: `i.c` is live; it is not used again.
        unsafe { api.free_instance(i.c) };
        self.record(w, F::FreeInstance, i.sh.m, abi::OK, false);
        for e in i.sink.since(mark) {
            if e.status == abi::ERROR || e.status == abi::FATAL {
                violation!(self, "fmi2FreeInstance logged an error: {e:?}");
            }
        }
        self.freed.extend(i.sh.handles.iter().map(|(p, _)| *p));
        drop(i);
    }

    fn exec(&mut self, op: &Op) {
        match op {
            Op::Instantiate {
                fmu,
                slot,
                name,
                fmu_type,
                guid,
                resources,
                callbacks,
                visible,
                logging_on,
            } => self.instantiate(
                *fmu,
                *slot as usize,
                name,
                *fmu_type,
                *guid,
                *resources,
                *callbacks,
                *visible,
                *logging_on,
            ),
            Op::FreeInstance(w, t) => match self.dest(*w, *t) {
                Dest::Live(w, s) => self.free(w, s),
                d => {
                    self.invoke(*w, d, F::FreeInstance, Pred::Any, |api, c| {
                        unsafe { api.free_instance(c) };
                        abi::ERROR
                    });
                }
            },
            Op::Setup {
                fmu,
                target,
                tol_defined,
                tol,
                start,
                stop_defined,
                stop,
            } => {
                self.setup(
                    *fmu,
                    *target,
                    *tol_defined,
                    *tol,
                    *start,
                    *stop_defined,
                    *stop,
                );
            }
            Op::Lifecycle(w, t, k) => {
                self.lifecycle(*w, *t, *k);
            }
            Op::DebugLogging {
                fmu,
                target,
                on,
                categories,
                n,
            } => self.debug_logging(*fmu, *target, *on, categories.as_deref(), *n),
            Op::Get {
                fmu,
                target,
                ty,
                vrs,
                value_null,
                n_values,
            } => {
                self.get(*fmu, *target, *ty, vrs, *value_null, *n_values);
            }
            Op::Set {
                fmu,
                target,
                vrs,
                values,
                value_null,
                n_values,
            } => {
                self.set(*fmu, *target, vrs, values, *value_null, *n_values);
            }
            Op::DoStep {
                fmu,
                target,
                t_kind,
                t_offset,
                h,
                no_set_prior,
                null_out,
            } => {
                self.do_step(
                    *fmu,
                    *target,
                    *t_kind,
                    *t_offset,
                    *h,
                    *no_set_prior,
                    *null_out,
                );
            }
            Op::Init {
                fmu,
                target,
                stop,
                params,
            } => self.init(*fmu, *target, *stop, params),
            Op::Run {
                fmu,
                target,
                steps,
                h,
                drive,
                seed,
            } => self.run_steps(*fmu, *target, *steps, *h, *drive, *seed),
            Op::GetState {
                fmu,
                target,
                into,
                outer_null,
            } => self.get_state(*fmu, *target, *into, *outer_null),
            Op::SetState(w, t, h) => self.set_state(*w, *t, *h),
            Op::FreeState {
                fmu,
                target,
                handle,
                outer_null,
            } => self.free_state(*fmu, *target, *handle, *outer_null),
            Op::StateSize {
                fmu,
                target,
                handle,
                size_null,
            } => self.state_size(*fmu, *target, *handle, *size_null),
            Op::Serialize {
                fmu,
                target,
                handle,
                size,
            } => self.serialize(*fmu, *target, *handle, *size),
            Op::Deserialize {
                fmu,
                target,
                blob,
                into,
                outer_null,
            } => self.deserialize(*fmu, *target, blob, *into, *outer_null),
            Op::Status {
                fmu,
                target,
                function,
                kind,
                value_null,
            } if self.std == Std::Fmi2 => self.status(*fmu, *target, *function, *kind, *value_null),
            // Never decoded for FMI 3.0 (which has no status queries); `Fmi3Only` instead.
            Op::Status { fmu, target, .. } => self.fmi3_only(*fmu, *target, 0, 0),
            Op::Unsupported(w, t, k) => self.unsupported(*w, *t, *k),
            Op::Fmi3Only {
                fmu,
                target,
                function,
                n,
            } => self.fmi3_only(*fmu, *target, *function, *n),
            Op::Platform(w) if self.std == Std::Fmi3 => self.version3(*w),
            Op::Platform(w) => {
                let api = &self.h.fmu(*w).api;
                self.stats.calls += 2;
                if api.types_platform() != "default" || api.version() != "2.0" {
                    violation!(self, "fmi2GetTypesPlatform/fmi2GetVersion");
                }
            }
        }
    }

    #[allow(clippy::too_many_arguments)]
    fn instantiate(
        &mut self,
        w: Which,
        slot: usize,
        name: &Str,
        fmu_type: i32,
        guid: u8,
        resources: u8,
        callbacks: u8,
        visible: i32,
        logging_on: i32,
    ) {
        let (name_bytes, name_ok) = self.instance_name(w, slot, name);
        let fmu = self.h.fmu(w);
        let (guid_s, res) = self.identity(w, guid, resources);
        // The generated pair's interface comes from the resources (oracle).
        let resources_ok = oracle::instantiation_accepts(self.h.fmus, w, resources);
        let sink = Box::<Sink>::default();
        let cb = Box::new(log::callbacks(&*sink, callbacks == 2));
        let functions: *const CallbackFunctions = if callbacks == 0 {
            core::ptr::null()
        } else {
            &*cb
        };
        let name_ptr = name_bytes
            .as_ref()
            .map_or(core::ptr::null(), |b| b.as_ptr() as *const c_char);
        let (c, expect_ok) = match self.std {
            // SAFETY: every pointer is NULL or a valid NUL-terminated string / struct that
            // outlives the call (and, for the callbacks and sink, the instance).
            Std::Fmi2 => (
                unsafe {
                    (fmu.api.instantiate)(
                        name_ptr,
                        fmu_type,
                        guid_s.as_ref().map_or(core::ptr::null(), |g| g.as_ptr()),
                        res.as_ref().map_or(core::ptr::null(), |r| r.as_ptr()),
                        functions,
                        visible,
                        logging_on,
                    )
                },
                callbacks != 0 && name_ok && fmu_type == 1 && guid == 0 && resources_ok,
            ),
            // A NULL logMessage is legal in FMI 3.0: the instance then logs nothing.
            Std::Fmi3 => (
                self.instantiate3(
                    w,
                    name_ptr,
                    [&guid_s, &res],
                    &sink,
                    fmu_type,
                    callbacks == 2,
                    [visible, logging_on],
                ),
                name_ok && fmu_type == 1 && guid == 0 && resources_ok,
            ),
        };
        for e in sink.all().iter().filter(|_| self.std == Std::Fmi2) {
            if e.format.as_deref() != Some("%s") {
                violation!(self, "log line not sent as (\"%s\", message): {e:?}");
            }
        }
        self.instantiated(w, c, expect_ok, callbacks == 2, &sink);
        if c.is_null() {
            return;
        }
        self.adopt(w, slot, c, &name_bytes, sink, cb, callbacks == 2);
    }

    /// The GUID / instantiation token (0 right, 1 the other FMU's, 2 garbage, 3 NULL) and the
    /// resource location (0 NULL, 1 the shipped resources, 2 with a corrupt gains file or
    /// another system's gains, 3 a directory that does not exist, 4 not what the standard asks
    /// for, 5 garbage, 6 another system's resources): a `file:` URI in FMI 2.0, a native path
    /// with a trailing separator in FMI 3.0.
    fn identity(&self, w: Which, guid: u8, resources: u8) -> (Option<CString>, Option<CString>) {
        let guid_s: Option<CString> = match guid {
            0 => Some(CString::new(self.h.fmu(w).guid.clone()).expect("GUID")),
            1 => Some(CString::new(self.h.fmu(other(w)).guid.clone()).expect("GUID")),
            2 => Some(c"{not-a-guid}%s".to_owned()),
            _ => None,
        };
        let h = self.h;
        let (known, missing, wrong) = match self.std {
            Std::Fmi2 => (
                &h.uris,
                "file:///nonexistent/resources/",
                "http://example.invalid/resources/",
            ),
            Std::Fmi3 => (&h.dirs, "/nonexistent/resources/", &h.uris[0][..]),
        };
        let res: Option<CString> = match resources {
            0 => None,
            1 => Some(CString::new(known[0].clone()).expect("location")),
            2 => Some(CString::new(known[1].clone()).expect("location")),
            3 => Some(CString::new(missing).expect("location")),
            4 => Some(CString::new(wrong).expect("location")),
            6 => Some(CString::new(known[2].clone()).expect("location")),
            _ => Some(c"\x01%s%n".to_owned()),
        };
        (guid_s, res)
    }

    /// The checks after an instantiation function: NULL exactly when the arguments are bad,
    /// then one error line naming the function (if there is a logger), else no error line.
    fn instantiated(&mut self, w: Which, c: C, expect_ok: bool, logger: bool, sink: &Sink) {
        let f = F::Instantiate.name_in(self.std);
        let status = if c.is_null() { abi::ERROR } else { abi::OK };
        self.record(w, F::Instantiate, M::Instantiated, status, false);
        let msgs = sink.all();
        let errors = msgs.iter().filter(|e| e.status == abi::ERROR).count();
        if c.is_null() {
            if expect_ok {
                violation!(self, "{f} returned NULL: {msgs:?}");
            }
            let prefix = format!("{f}: ");
            if logger && (errors != 1 || !msgs.iter().any(|e| e.message.starts_with(&prefix))) {
                violation!(self, "a failed {f} must log one error line: {msgs:?}");
            }
            return;
        }
        if !expect_ok {
            violation!(self, "{f} accepted bad arguments");
        }
        if errors != 0 {
            violation!(self, "a successful {f} logged an error: {msgs:?}");
        }
    }

    /// Free the slot for a new instance; its name as bytes (None: NULL) and whether the name
    /// is one the FMU must accept.
    fn instance_name(&mut self, w: Which, slot: usize, name: &Str) -> (Option<Vec<u8>>, bool) {
        if self.slots[idx(w)][slot].is_some() {
            self.free(w, slot);
        }
        self.counter += 1;
        let name_bytes = match name {
            Str::Text("inst") => {
                let mut b =
                    format!("{}-{slot}-{}", self.h.fmu(w).identifier, self.counter).into_bytes();
                b.push(0);
                Some(b)
            }
            other => self.c_string(other),
        };
        (
            name_bytes,
            self.str_ok(name) && !matches!(name, Str::Text("")),
        )
    }

    /// A new instance in `slot`, with a fresh shadow, checked at once.
    #[allow(clippy::too_many_arguments)]
    fn adopt(
        &mut self,
        w: Which,
        slot: usize,
        c: C,
        name_bytes: &Option<Vec<u8>>,
        sink: Box<Sink>,
        cb: Box<CallbackFunctions>,
        logger: bool,
    ) {
        let name = CStr::from_bytes_with_nul(name_bytes.as_deref().unwrap_or(b"\0"))
            .map(|c| c.to_string_lossy().into_owned())
            .unwrap_or_default();
        self.slots[idx(w)][slot] = Some(Inst {
            c,
            name,
            sink,
            _callbacks: cb,
            logger,
            sh: Shadow {
                m: M::Instantiated,
                time: 0.0,
                start: 0.0,
                stop: None,
                last_successful_time: 0.0,
                handles: Vec::new(),
            },
            cached: None,
        });
        self.verify(w, slot);
    }

    #[allow(clippy::too_many_arguments)]
    fn setup(
        &mut self,
        w: Which,
        t: Target,
        tol_defined: i32,
        tol: f64,
        start: f64,
        stop_defined: i32,
        stop: f64,
    ) -> i32 {
        let d = self.dest(w, t);
        let bad = !start.is_finite()
            || (stop_defined != 0 && !(stop.is_finite() && stop >= start))
            || (tol_defined != 0 && !(tol.is_finite() && tol >= 0.0));
        let pred = if bad { Pred::MustError } else { Pred::MustOk };
        // FMI 3.0 has no fmi2SetupExperiment: its arguments are fmi3EnterInitializationMode's.
        let f = match self.std {
            Std::Fmi2 => F::SetupExperiment,
            Std::Fmi3 => F::EnterInitializationMode,
        };
        let (r, _) = self.invoke(w, d, f, pred, |api, c| unsafe {
            match api {
                Abi::V2(a) => (a.setup_experiment)(c, tol_defined, tol, start, stop_defined, stop),
                Abi::V3(a) => (a.enter_initialization_mode)(
                    c,
                    u8::from(tol_defined != 0),
                    tol,
                    start,
                    u8::from(stop_defined != 0),
                    stop,
                ),
            }
        });
        if let Dest::Live(w, s) = d {
            if r == abi::OK {
                let fmi3 = self.std == Std::Fmi3;
                let sh = &mut self.inst_mut(w, s).sh;
                sh.start = start;
                sh.time = start;
                sh.stop = (stop_defined != 0).then_some(stop);
                if fmi3 {
                    sh.m = M::Init;
                }
            }
            self.verify(w, s);
        }
        r
    }

    fn lifecycle(&mut self, w: Which, t: Target, k: u8) -> i32 {
        if k == 0 && self.std == Std::Fmi3 {
            // The experiment of a master that has none: no tolerance, from 0, no stop time.
            return self.setup(w, t, 0, 0.0, 0.0, 0, 0.0);
        }
        let d = self.dest(w, t);
        let (f, pred) = match k {
            0 => (F::EnterInitializationMode, Pred::MustOk),
            1 => (F::ExitInitializationMode, Pred::Any),
            2 => (F::Terminate, Pred::MustOk),
            3 => (F::Reset, Pred::MustOk),
            _ if self.std == Std::Fmi3 => (F::EnterStepMode, Pred::MustError),
            _ => (F::CancelStep, Pred::MustError),
        };
        let (r, _) = self.invoke(w, d, f, pred, |api, c| unsafe {
            match (k, api) {
                (0, Abi::V2(a)) => (a.enter_initialization_mode)(c),
                (1, _) => api.exit_initialization_mode(c),
                (2, _) => api.terminate(c),
                (3, _) => api.reset(c),
                (_, Abi::V2(a)) => (a.cancel_step)(c),
                (_, Abi::V3(a)) => (a.enter_step_mode)(c),
            }
        });
        if let Dest::Live(w, s) = d {
            if r == abi::OK {
                let sh = &mut self.inst_mut(w, s).sh;
                match f {
                    F::EnterInitializationMode => {
                        sh.m = M::Init;
                        sh.time = sh.start;
                    }
                    F::ExitInitializationMode => {
                        sh.m = M::StepComplete;
                        sh.last_successful_time = sh.time;
                    }
                    F::Terminate => sh.m = M::Terminated,
                    F::Reset => {
                        sh.m = M::Instantiated;
                        sh.time = 0.0;
                        sh.start = 0.0;
                        sh.stop = None;
                        sh.last_successful_time = 0.0;
                    }
                    _ => {}
                }
            }
            self.verify(w, s);
        }
        r
    }

    fn debug_logging(&mut self, w: Which, t: Target, on: i32, cats: Option<&[Str]>, n: u8) {
        let d = self.dest(w, t);
        let known = [
            "logEvents",
            "logStatusWarning",
            "logStatusDiscard",
            "logStatusError",
            "logStatusFatal",
            "logCalls",
            "logAll",
        ];
        let (strings, pred, count): (Vec<Option<Vec<u8>>>, Pred, usize) = match cats {
            None => (
                Vec::new(),
                if n == 0 {
                    Pred::MustOk
                } else {
                    Pred::MustError
                },
                n as usize,
            ),
            Some(list) => {
                let valid = list
                    .iter()
                    .all(|s| matches!(s, Str::Text(t) if known.contains(t)));
                (
                    list.iter().map(|s| self.c_string(s)).collect(),
                    if valid { Pred::MustOk } else { Pred::MustError },
                    list.len(),
                )
            }
        };
        let ptrs: Vec<*const c_char> = strings
            .iter()
            .map(|s| {
                s.as_ref()
                    .map_or(core::ptr::null(), |b| b.as_ptr() as *const c_char)
            })
            .collect();
        let arr = if cats.is_none() {
            core::ptr::null()
        } else {
            ptrs.as_ptr()
        };
        self.invoke(w, d, F::SetDebugLogging, pred, |api, c| unsafe {
            match api {
                Abi::V2(a) => (a.set_debug_logging)(c, on, count, arr),
                // fmi3Boolean is a byte: an int other than 0/1 arrives truncated, as from C.
                Abi::V3(a) => (a.set_debug_logging)(c, on as u8, count, arr),
            }
        });
    }

    /// Are all vrs valid for `ty`?
    fn vrs_valid(&self, w: Which, ty: Ty, vrs: &[u32]) -> bool {
        let vt = match ty {
            Ty::Real => VarType::Real,
            Ty::Integer => VarType::Integer,
            Ty::Boolean => VarType::Boolean,
            Ty::String => VarType::String,
        };
        vrs.iter()
            .all(|vr| oracle::typed(self.h.fmu(w), *vr, vt).is_some())
    }

    /// The reference array of a Get/Set call and what the oracle knows of it.
    fn refs(&self, w: Which, ty: Ty, v: &Vrs) -> Refs {
        let (vrs, nvr) = self.build_vrs(w, ty, v);
        let fmu = self.h.fmu(w);
        let mut elems: Vec<Option<u32>> = Vec::new();
        let mut ok = true;
        match (&vrs, self.std) {
            (None, _) => elems.resize(nvr, None),
            (Some(x), Std::Fmi2) => {
                ok = self.vrs_valid(w, ty, x);
                elems.extend(x.iter().map(|vr| Some(*vr)));
            }
            // An FMI 3.0 reference is a variable: an array stands for all its elements.
            (Some(x), Std::Fmi3) => {
                for vr in x {
                    match fmu.var3(*vr).filter(|v| v.ty == var_type(ty)) {
                        Some(v) => elems.extend(v.elements.iter().map(|e| Some(*e))),
                        None => {
                            ok = false;
                            elems.push(None);
                        }
                    }
                }
            }
        }
        Refs {
            vrs,
            nvr,
            elems,
            ok,
        }
    }

    /// The `nValues` a call passes (FMI 3.0; FMI 2.0 has one value per reference).
    fn count_values(&self, rf: &Refs, delta: i16) -> usize {
        match self.std {
            Std::Fmi2 => rf.nvr,
            Std::Fmi3 => (rf.elems.len() as i64 + i64::from(delta)).max(0) as usize,
        }
    }

    fn get(
        &mut self,
        w: Which,
        t: Target,
        ty: Ty,
        v: &Vrs,
        value_null: bool,
        n_values: i16,
    ) -> (i32, Vec<f64>) {
        let d = self.dest(w, t);
        let rf = self.refs(w, ty, v);
        let nv = self.count_values(&rf, n_values);
        let state = match d {
            Dest::Live(w, s) => self.inst(w, s).sh.m,
            _ => M::Instantiated,
        };
        let valid = rf.ok
            && nv == rf.elems.len()
            && (rf.nvr == 0 || rf.vrs.is_some())
            && (nv == 0 || !value_null);
        let pred = if !valid {
            Pred::MustError
        } else if state == M::Init {
            Pred::Any
        } else {
            Pred::MustOk
        };
        let (vp, nvr) = (
            rf.vrs.as_ref().map_or(core::ptr::null(), |x| x.as_ptr()),
            rf.nvr,
        );
        // `nValues` values and a guard after them: nothing may be written past `nValues`.
        let mut reals = vec![f64::from_bits(0x7ff4_0000_dead_beef); nv + GUARD];
        let mut ints = vec![i32::MIN + 7; nv + GUARD];
        let mut bytes = vec![0xa5u8; nv + GUARD];
        let mut strs: Vec<*const c_char> = vec![GUARD_PTR; nv + GUARD];
        let p = self.value_buffer(
            ty,
            value_null,
            [
                reals.as_mut_ptr().cast(),
                ints.as_mut_ptr().cast(),
                bytes.as_mut_ptr(),
                strs.as_mut_ptr().cast(),
            ],
        );
        // In initialization mode a read of a computed output may fail with the parameters'
        // validation message (docs/fmi.md); the error line itself is checked by `invoke`.
        let (r, _) = self.invoke(w, d, F::GetReal.typed(ty), pred, |api, c| unsafe {
            abi3::values_call(api, c, ty, false, vp, nvr, p, nv)
        });
        let guards_intact = reals[nv..]
            .iter()
            .all(|x| x.to_bits() == 0x7ff4_0000_dead_beef)
            && ints[nv..].iter().all(|x| *x == i32::MIN + 7)
            && bytes[nv..].iter().all(|x| *x == 0xa5)
            && strs[nv..].iter().all(|x| *x == GUARD_PTR);
        if !guards_intact {
            violation!(self, "a getter wrote past nValues = {nv}");
        }
        if r != abi::OK || !matches!(d, Dest::Live(..)) {
            return (r, Vec::new());
        }
        let Dest::Live(w, s) = d else { unreachable!() };
        let vrs: Vec<u32> = rf.elems.iter().flatten().copied().collect();
        match ty {
            Ty::Real => {
                reals.truncate(nv);
                self.check_reals(w, s, &vrs, &reals);
                return (r, reals);
            }
            Ty::Boolean => {
                let bad = match self.std {
                    Std::Fmi2 => ints[..nv].iter().find(|b| **b != 0 && **b != 1).copied(),
                    Std::Fmi3 => bytes[..nv].iter().find(|b| **b > 1).map(|b| i32::from(*b)),
                };
                if let Some(b) = bad {
                    violation!(self, "{} returned {b}", F::GetBoolean.name_in(self.std));
                }
            }
            Ty::Integer => {
                for (vr, x) in vrs.iter().zip(&ints) {
                    let v = self.h.fmu(w).var(*vr).expect("valid");
                    if v.min.is_some_and(|m| f64::from(*x) < m)
                        || v.max.is_some_and(|m| f64::from(*x) > m)
                    {
                        violation!(self, "{} = {x} is outside its declared range", v.name);
                    }
                }
            }
            Ty::String => {
                for p in &strs[..nv] {
                    if p.is_null() {
                        violation!(self, "the string getter returned a NULL string with OK");
                    }
                    // SAFETY: the FMU returned a string it owns until the next call.
                    if unsafe { CStr::from_ptr(*p) }.to_str().is_err() {
                        violation!(self, "the string getter returned invalid UTF-8");
                    }
                }
            }
        }
        (r, Vec::new())
    }

    /// Values returned with fmi2OK: finite, duplicates equal, rotor speeds in [0, Ω_max].
    fn check_reals(&mut self, w: Which, s: usize, vrs: &[u32], xs: &[f64]) {
        let fmu = self.h.fmu(w);
        let mut seen: HashMap<u32, u64> = HashMap::new();
        for (vr, x) in vrs.iter().zip(xs) {
            let v = fmu.var(*vr).expect("valid vr");
            if !x.is_finite() {
                violation!(self, "fmi2GetReal returned {} = {x} with fmi2OK", v.name);
            }
            if let Some(prev) = seen.insert(*vr, x.to_bits())
                && prev != x.to_bits()
            {
                violation!(self, "one call returned two values for {}", v.name);
            }
        }
        let m = self.inst(w, s).sh.m;
        if matches!(m, M::Instantiated | M::Init) {
            return;
        }
        let speeds = match w {
            Which::Ftc => "Omega_cmd[",
            Which::Plant => "Omega_actual[",
        };
        if !vrs
            .iter()
            .any(|vr| fmu.var(*vr).is_some_and(|v| v.name.starts_with(speeds)))
        {
            return;
        }
        let omega_max = self.read_real(w, s, fmu.vr("Omega_max"));
        for (vr, x) in vrs.iter().zip(xs) {
            let v = fmu.var(*vr).expect("valid vr");
            if v.name.starts_with(speeds) && !(0.0..=omega_max).contains(x) {
                violation!(
                    self,
                    "{} = {x} is outside [0, Omega_max = {omega_max}]",
                    v.name
                );
            }
        }
    }

    /// A harness-side read (not counted, not a program call).
    fn read_real(&self, w: Which, s: usize, vr: u32) -> f64 {
        let c = self.inst(w, s).c;
        let fmu = self.h.fmu(w);
        let (r, x) = match self.std {
            Std::Fmi2 => {
                let mut x = f64::NAN;
                (unsafe { (fmu.api.get_real)(c, &vr, 1, &mut x) }, x)
            }
            // FMI 3.0 reads an element with its whole array.
            Std::Fmi3 => {
                let (var, k) = fmu.array_of(vr).expect("an element of a variable");
                let mut xs = vec![f64::NAN; var.elements.len()];
                let r = unsafe { (fmu.api3.get_float64)(c, &var.vr, 1, xs.as_mut_ptr(), xs.len()) };
                (r, xs[k])
            }
        };
        if r != abi::OK {
            violation!(self, "reading vr {vr} returned {r}");
        }
        x
    }

    fn near_start(&self, w: Which, vr: u32, x: f64) -> f64 {
        match near_start_scale(x) {
            Some(k) => match self.h.fmu(w).var(vr).and_then(|v| v.start) {
                Some(s) if s != 0.0 => s * k,
                _ => (k - 1.0) * 10.0,
            },
            None => x,
        }
    }

    fn set(
        &mut self,
        w: Which,
        t: Target,
        v: &Vrs,
        values: &Values,
        value_null: bool,
        n_values: i16,
    ) -> i32 {
        let ty = match values {
            Values::Reals(_) => Ty::Real,
            Values::Integers(_) => Ty::Integer,
            Values::Booleans(_) => Ty::Boolean,
            Values::Strings(_) => Ty::String,
        };
        let d = self.dest(w, t);
        let rf = self.refs(w, ty, v);
        let n = rf.elems.len();
        let nv = self.count_values(&rf, n_values);
        let state = match d {
            Dest::Live(w, s) => self.inst(w, s).sh.m,
            _ => M::Instantiated,
        };
        let fmu = self.h.fmu(w);
        let cycle = |len: usize, k: usize| if len == 0 { 0 } else { k % len };
        let mut valid =
            rf.ok && nv == n && (rf.nvr == 0 || rf.vrs.is_some()) && (nv == 0 || !value_null);
        let mut reals = Vec::new();
        let mut ints = Vec::new();
        let mut strings: Vec<Option<Vec<u8>>> = Vec::new();
        // One value per element, then as many more as a wrong `nValues` asks for (they are
        // never an element's: the call must be refused).
        for k in 0..n.max(nv) {
            let vr = rf.elems.get(k).copied().flatten();
            let var = vr.and_then(|vr| fmu.var(vr));
            if let Some(var) = var
                && !oracle::settable(var, state)
            {
                valid = false;
            }
            match values {
                Values::Reals(xs) => {
                    let raw = xs.get(cycle(xs.len(), k)).copied().unwrap_or(0.0);
                    let x = vr.map_or(raw, |vr| self.near_start(w, vr, raw));
                    if !x.is_finite()
                        || var.is_some_and(|v| {
                            v.min.is_some_and(|m| x < m) || v.max.is_some_and(|m| x > m)
                        })
                    {
                        valid &= k >= n;
                    }
                    reals.push(x);
                }
                Values::Integers(xs) | Values::Booleans(xs) => {
                    let x = xs.get(cycle(xs.len(), k)).copied().unwrap_or(0);
                    // FMI 3.0 passes a Boolean as a byte: what a C master's cast makes of x.
                    let b = match self.std {
                        Std::Fmi2 => x,
                        Std::Fmi3 => i32::from(x as u8),
                    };
                    if ty == Ty::Boolean && b != 0 && b != 1 {
                        valid &= k >= n;
                    }
                    if ty == Ty::Integer
                        && var.is_some_and(|v| {
                            v.min.is_some_and(|m| f64::from(x) < m)
                                || v.max.is_some_and(|m| f64::from(x) > m)
                        })
                    {
                        valid = false;
                    }
                    ints.push(x);
                }
                Values::Strings(xs) => {
                    let s = xs.get(cycle(xs.len(), k)).cloned().unwrap_or(Str::Text(""));
                    if !self.str_ok(&s) {
                        valid &= k >= n;
                    }
                    strings.push(self.c_string(&s));
                }
            }
        }
        // The arrays hold exactly `nValues` values (a master that lies about a length is
        // undefined behaviour in the master).
        reals.truncate(nv);
        ints.truncate(nv);
        strings.truncate(nv);
        let bytes: Vec<u8> = ints.iter().map(|x| *x as u8).collect();
        let pred = if valid { Pred::MustOk } else { Pred::MustError };
        let (vp, nvr) = (
            rf.vrs.as_ref().map_or(core::ptr::null(), |x| x.as_ptr()),
            rf.nvr,
        );
        let sptrs: Vec<*const c_char> = strings
            .iter()
            .map(|s| {
                s.as_ref()
                    .map_or(core::ptr::null(), |b| b.as_ptr() as *const c_char)
            })
            .collect();
        let f = match ty {
            Ty::Real => F::SetReal,
            Ty::Integer => F::SetInteger,
            Ty::Boolean => F::SetBoolean,
            Ty::String => F::SetString,
        };
        // (A setter only reads the buffer.)
        let p = self.value_buffer(
            ty,
            value_null,
            [
                reals.as_ptr().cast_mut().cast(),
                ints.as_ptr().cast_mut().cast(),
                bytes.as_ptr().cast_mut(),
                sptrs.as_ptr().cast_mut().cast(),
            ],
        );
        let (r, _) = self.invoke(w, d, f, pred, |api, c| unsafe {
            abi3::values_call(api, c, ty, true, vp, nvr, p, nv)
        });
        if r == abi::OK
            && let Dest::Live(w, s) = d
        {
            // Read back what was written (last write wins for duplicates).
            if ty == Ty::Real && n > 0 {
                let mut last: HashMap<u32, f64> = HashMap::new();
                for (vr, x) in rf.elems.iter().flatten().zip(&reals) {
                    last.insert(*vr, *x);
                }
                for (vr, x) in last {
                    let y = self.read_real_any(w, s, vr);
                    if let Some(y) = y
                        && y.to_bits() != x.to_bits()
                    {
                        violation!(self, "vr {vr} set to {x:e} reads back {y:e}");
                    }
                }
            }
            self.verify(w, s);
        }
        r
    }

    /// Read a Real if the state allows reads (None otherwise).
    fn read_real_any(&self, w: Which, s: usize, vr: u32) -> Option<f64> {
        let m = self.inst(w, s).sh.m;
        if !F::GetReal.allowed(m) {
            return None;
        }
        Some(self.read_real(w, s, vr))
    }

    #[allow(clippy::too_many_arguments)]
    fn do_step(
        &mut self,
        w: Which,
        t: Target,
        t_kind: u8,
        t_offset: f64,
        h: f64,
        nsp: i32,
        null_out: u8,
    ) -> i32 {
        let d = self.dest(w, t);
        let (time, stop) = match d {
            Dest::Live(w, s) => (self.inst(w, s).sh.time, self.inst(w, s).sh.stop),
            _ => (0.0, None),
        };
        let tol = oracle::time_tolerance(time);
        let tk = match t_kind {
            0 => time,
            1 => time + tol * 0.5 * (t_offset.fract().abs().min(1.0) * 2.0 - 1.0),
            2 => time + tol * (2.0 + t_offset.abs().min(1e6)),
            _ => t_offset,
        };
        let end = tk + h;
        let bad = !(h.is_finite() && h > 0.0 && tk.is_finite())
            || (tk - time).abs() > tol
            || stop.is_some_and(|st| end > st + oracle::time_tolerance(st))
            || null_out != 0;
        let pred = if bad { Pred::MustError } else { Pred::Any };
        // fmi3DoStep's out-arguments: eventHandlingNeeded, terminateSimulation, earlyReturn
        // (bytes, pre-set to a value the FMU must overwrite) and lastSuccessfulTime.
        let mut flags = [0xa5u8; 3];
        let mut last = f64::NAN;
        let (fp, lp) = (flags.as_mut_ptr(), &mut last as *mut f64);
        let out = |k: u8| {
            if null_out == k {
                core::ptr::null_mut()
            } else {
                unsafe { fp.add(k as usize - 1) }
            }
        };
        let (r, msgs) = self.invoke(w, d, F::DoStep, pred, |api, c| unsafe {
            match api {
                Abi::V2(a) => (a.do_step)(c, tk, h, nsp),
                Abi::V3(a) => (a.do_step)(
                    c,
                    tk,
                    h,
                    nsp as u8,
                    out(1),
                    out(2),
                    out(3),
                    if null_out == 4 {
                        core::ptr::null_mut()
                    } else {
                        lp
                    },
                ),
            }
        });
        if self.std == Std::Fmi3
            && let Dest::Live(w, s) = d
            && (r == abi::OK || r == abi::DISCARD)
        {
            self.check_step_outputs(w, s, r, flags, last, end);
        }
        if let Dest::Live(w, s) = d {
            if r == abi::OK {
                let sh = &mut self.inst_mut(w, s).sh;
                sh.time = end;
                sh.last_successful_time = end;
            } else if r == abi::DISCARD {
                // FMI 2.0: stepFailed. FMI 3.0 (§2.2.3): fmi3Discard leaves the FMU "in the
                // same state as before the call", so Step Mode at the same time, and the step
                // may be retried.
                let after = match self.std {
                    Std::Fmi2 => M::StepFailed,
                    Std::Fmi3 => M::StepComplete,
                };
                self.inst_mut(w, s).sh.m = after;
                let b = self.probe(w, s).expect("not fatal");
                let hd = Header::parse(&b).expect("probed");
                // Nothing computed: the FMU stays at its own time (which may differ from the
                // master's t_k within the tolerance), or (FMI 2.0) reached a point of the step.
                if self.std == Std::Fmi3 && hd.time != time {
                    violation!(
                        self,
                        "an fmi3Discard moved the FMU from t = {time} to {}: it must leave the FMU in the state before the call",
                        hd.time
                    );
                } else if !(hd.time == time || (hd.time >= tk && hd.time <= end)) {
                    violation!(
                        self,
                        "a discarded step reached {} outside [{tk}, {end}]",
                        hd.time
                    );
                }
                let sh = &mut self.inst_mut(w, s).sh;
                sh.m = after;
                sh.time = hd.time;
                sh.last_successful_time = hd.time;
                if msgs.is_empty() && self.inst(w, s).logger {
                    // Discard lines are only sent with logStatusDiscard on; nothing to check.
                }
            }
            self.verify(w, s);
        }
        r
    }

    fn init(&mut self, w: Which, t: Target, stop: Option<f64>, params: &[(u16, f64)]) {
        let d = self.dest(w, t);
        let Dest::Live(w, s) = d else {
            self.setup(w, t, 0, 0.0, 0.0, 0, 0.0);
            return;
        };
        let m = self.inst(w, s).sh.m;
        // FMI 3.0's fmi3EnterInitializationMode is the setup and the mode change in one.
        if self.setup(
            w,
            t,
            0,
            0.0,
            0.0,
            stop.is_some() as i32,
            stop.unwrap_or(0.0),
        ) != abi::OK
            || m != M::Instantiated
        {
            return;
        }
        if self.std == Std::Fmi2 && self.lifecycle(w, t, 0) != abi::OK {
            return;
        }
        let params_vrs = &self.h.fmu(w).real_parameters;
        for (k, x) in params {
            let vr = params_vrs[*k as usize % params_vrs.len()];
            let (picks, _) = self.picks_of(w, &[vr]);
            // (FMI 3.0: an array parameter gets `x` in every element.)
            self.set(w, t, &Vrs::List(picks), &Values::Reals(vec![*x]), false, 0);
        }
        self.lifecycle(w, t, 1);
    }

    fn run_steps(&mut self, w: Which, t: Target, steps: u16, h: f64, drive: Drive, seed: u64) {
        let d = self.dest(w, t);
        let Dest::Live(w, s) = d else {
            self.do_step(w, t, 0, 0.0, h, 1, 0);
            return;
        };
        let fmu = self.h.fmu(w);
        let (inputs_picks, inputs) = self.picks_of(w, &fmu.real_inputs);
        let outputs: Vec<u32> = fmu
            .vars
            .iter()
            .filter(|v| v.ty == VarType::Real && v.causality == fmi2_import::Causality::Output)
            .map(|v| v.vr)
            .collect();
        let (outputs_picks, _) = self.picks_of(w, &outputs);
        let mut rng = Mix(SplitMix64(seed));
        let mut src_bytes = [0u8; 64];
        for _ in 0..steps {
            if self.inst(w, s).sh.m != M::StepComplete {
                self.do_step(w, t, 0, 0.0, h, 1, 0);
                return;
            }
            let values: Vec<f64> = inputs
                .iter()
                .enumerate()
                .map(|(k, vr)| {
                    let var = fmu.var(*vr).expect("input");
                    match (w, drive) {
                        (Which::Plant, Drive::Hover) => var.start.unwrap_or(0.0),
                        (Which::Plant, Drive::Jitter) => {
                            var.start.unwrap_or(0.0) * (1.0 + 0.2 * rng.sym())
                        }
                        (Which::Plant, Drive::Edge) => match rng.next() % 3 {
                            0 => 0.0,
                            1 => 800.0,
                            _ => 1e4,
                        },
                        (Which::Ftc, Drive::Hover) => 0.0,
                        (Which::Ftc, Drive::Jitter) => 0.3 * rng.sym(),
                        (Which::Ftc, Drive::Edge) => match k % 12 {
                            3..=5 => std::f64::consts::PI * rng.sym().signum(),
                            9..=11 => 1e3 * rng.sym(),
                            _ => 1e4 * rng.sym(),
                        },
                        (_, Drive::Hostile) => {
                            for b in src_bytes.iter_mut() {
                                *b = rng.next() as u8;
                            }
                            Src::new(&src_bytes).hostile_f64()
                        }
                    }
                })
                .collect();
            let all = Vrs::List(inputs_picks.clone());
            self.set(w, t, &all, &Values::Reals(values), false, 0);
            if self.do_step(w, t, 0, 0.0, h, 1, 0) != abi::OK {
                return;
            }
            self.get(w, t, Ty::Real, &Vrs::List(outputs_picks.clone()), false, 0);
        }
    }

    /// The Real picks that reach the elements `vrs` (FMI 2.0 references, in order), and the
    /// elements those picks stand for: the same list in FMI 2.0, each array whole (once) in
    /// FMI 3.0.
    fn picks_of(&self, w: Which, vrs: &[u32]) -> (Vec<Pick>, Vec<u32>) {
        let fmu = self.h.fmu(w);
        let (own, _) = self.vrs_of(w, Ty::Real);
        let mut picks = Vec::new();
        let mut elements = Vec::new();
        for vr in vrs {
            let reference = match self.std {
                Std::Fmi2 => *vr,
                Std::Fmi3 => fmu.array_of(*vr).expect("an element").0.vr,
            };
            if self.std == Std::Fmi3 && elements.contains(vr) {
                continue;
            }
            let i = own.iter().position(|v| *v == reference).expect("a Real");
            picks.push(Pick::Valid(i as u16));
            match self.std {
                Std::Fmi2 => elements.push(*vr),
                Std::Fmi3 => elements.extend(&fmu.var3(reference).expect("a variable").elements),
            }
        }
        (picks, elements)
    }

    fn get_state(&mut self, w: Which, t: Target, into: Handle, outer_null: bool) {
        let d = self.dest(w, t);
        let (mut p, own) = self.handle(d, into);
        let pred = if outer_null {
            Pred::MustError
        } else if p.is_null() || own.is_some() {
            Pred::MustOk
        } else {
            Pred::MustError
        };
        let pp: *mut State = if outer_null {
            core::ptr::null_mut()
        } else {
            &mut p
        };
        let (r, _) = self.invoke(w, d, F::GetFMUstate, pred, |api, c| unsafe {
            api.get_fmu_state(c, pp)
        });
        if r == abi::OK
            && let Dest::Live(w, s) = d
        {
            let now = self.probe(w, s).expect("not fatal");
            let got = self.serialize_handle(w, s, p);
            if got != now {
                violation!(
                    self,
                    "fmi2GetFMUstate saved something else than the instance"
                );
            }
            let sh = &mut self.inst_mut(w, s).sh;
            match own {
                Some(i) => sh.handles[i].1 = now,
                None => sh.handles.push((p, now)),
            }
            self.freed.retain(|q| *q != p);
        }
    }

    /// The bytes of a live handle of the instance (harness-side).
    fn serialize_handle(&self, w: Which, s: usize, p: State) -> Vec<u8> {
        let api = self.abi(w);
        let c = self.inst(w, s).c;
        let mut n = 0;
        let r = unsafe { api.serialized_fmu_state_size(c, p, &mut n) };
        if r != abi::OK {
            violation!(
                self,
                "fmi2SerializedFMUstateSize of a live state returned {r}"
            );
        }
        let mut b = vec![0u8; n];
        let r = unsafe { api.serialize_fmu_state(c, p, b.as_mut_ptr(), n) };
        if r != abi::OK {
            violation!(self, "fmi2SerializeFMUstate of a live state returned {r}");
        }
        b
    }

    fn set_state(&mut self, w: Which, t: Target, h: Handle) {
        let d = self.dest(w, t);
        let (p, own) = self.handle(d, h);
        let pred = if own.is_some() {
            Pred::Any
        } else {
            Pred::MustError
        };
        let bytes = match (d, own) {
            (Dest::Live(w, s), Some(i)) => Some(self.inst(w, s).sh.handles[i].1.clone()),
            _ => None,
        };
        let (r, _) = self.invoke(w, d, F::SetFMUstate, pred, |api, c| unsafe {
            api.set_fmu_state(c, p)
        });
        if let Dest::Live(w, s) = d {
            if r == abi::OK {
                let b = bytes.expect("own");
                let hd = Header::parse(&b).expect("accepted");
                let Some(m) = M::from_byte(hd.machine) else {
                    violation!(
                        self,
                        "fmi2SetFMUstate accepted machine state {}",
                        hd.machine
                    );
                };
                let sh = &mut self.inst_mut(w, s).sh;
                sh.m = m;
                sh.time = hd.time;
                sh.start = hd.start;
                sh.stop = hd.stop_time();
                sh.last_successful_time = hd.last_successful_time;
                let now = self.probe(w, s).expect("not fatal");
                if now != b {
                    let at = now.iter().zip(&b).position(|(x, y)| x != y);
                    violation!(
                        self,
                        "the state set does not read back byte for byte: {} vs {} bytes, first difference at {at:?} (header ends at 80)",
                        now.len(),
                        b.len()
                    );
                }
                self.check_outputs(w, s);
            }
            self.verify(w, s);
        }
    }

    /// Every Real output readable now must be finite (and the speeds in range).
    fn check_outputs(&mut self, w: Which, s: usize) {
        let m = self.inst(w, s).sh.m;
        if !F::GetReal.allowed(m) || m == M::Init {
            return;
        }
        let fmu = self.h.fmu(w);
        let vrs: Vec<u32> = fmu.reals.clone();
        let mut xs = vec![0.0; vrs.len()];
        let c = self.inst(w, s).c;
        let mark = self.inst(w, s).sink.len();
        let r = match self.std {
            Std::Fmi2 => unsafe { (fmu.api.get_real)(c, vrs.as_ptr(), vrs.len(), xs.as_mut_ptr()) },
            // Every Float64 variable in one call: the elements in the same order as `reals`.
            Std::Fmi3 => {
                let refs = &fmu.refs3[0];
                unsafe {
                    (fmu.api3.get_float64)(c, refs.as_ptr(), refs.len(), xs.as_mut_ptr(), xs.len())
                }
            }
        };
        if r != abi::OK {
            violation!(
                self,
                "reading every Real in state {} returned {r}: {:?}",
                m.name(),
                self.inst(w, s).sink.since(mark)
            );
        }
        self.check_reals(w, s, &vrs, &xs);
    }

    fn free_state(&mut self, w: Which, t: Target, h: Handle, outer_null: bool) {
        let d = self.dest(w, t);
        let (mut p, own) = self.handle(d, h);
        let pred = if outer_null {
            Pred::MustError
        } else if p.is_null() || own.is_some() {
            Pred::MustOk
        } else {
            Pred::MustError
        };
        let before = p;
        let pp: *mut State = if outer_null {
            core::ptr::null_mut()
        } else {
            &mut p
        };
        let (r, _) = self.invoke(w, d, F::FreeFMUstate, pred, |api, c| unsafe {
            api.free_fmu_state(c, pp)
        });
        if r == abi::OK
            && let (Dest::Live(w, s), Some(i)) = (d, own)
        {
            if !p.is_null() {
                violation!(self, "fmi2FreeFMUstate did not set the pointer to NULL");
            }
            self.inst_mut(w, s).sh.handles.remove(i);
            self.freed.push(before);
        }
    }

    fn state_size(&mut self, w: Which, t: Target, h: Handle, size_null: bool) {
        let d = self.dest(w, t);
        let (p, own) = self.handle(d, h);
        let pred = if own.is_some() && !size_null {
            Pred::MustOk
        } else {
            Pred::MustError
        };
        let mut n = usize::MAX;
        let np: *mut usize = if size_null {
            core::ptr::null_mut()
        } else {
            &mut n
        };
        let (r, _) = self.invoke(w, d, F::SerializedFMUstateSize, pred, |api, c| unsafe {
            api.serialized_fmu_state_size(c, p, np)
        });
        if r == abi::OK
            && let (Dest::Live(w, s), Some(i)) = (d, own)
            && n != self.inst(w, s).sh.handles[i].1.len()
        {
            violation!(self, "fmi2SerializedFMUstateSize = {n}");
        }
    }

    fn serialize(&mut self, w: Which, t: Target, h: Handle, size: Size) {
        let d = self.dest(w, t);
        let (p, own) = self.handle(d, h);
        let len = match (d, own) {
            (Dest::Live(w, s), Some(i)) => self.inst(w, s).sh.handles[i].1.len(),
            _ => 112,
        };
        let (n, null) = match size {
            Size::Exact => (len, false),
            Size::Minus(k) => (len.saturating_sub(1 + k as usize % len.max(1)), false),
            Size::Plus(k) => (len + k as usize, false),
            Size::Zero => (0, false),
            Size::NullBuffer => (len, true),
        };
        let mut buf = vec![0x5au8; n.max(1)];
        let bp = if null {
            core::ptr::null_mut()
        } else {
            buf.as_mut_ptr()
        };
        let pred = if own.is_some() && !null && n >= len {
            Pred::MustOk
        } else {
            Pred::MustError
        };
        let (r, _) = self.invoke(w, d, F::SerializeFMUstate, pred, |api, c| unsafe {
            api.serialize_fmu_state(c, p, bp, n)
        });
        if r == abi::OK
            && let (Dest::Live(w, s), Some(i)) = (d, own)
        {
            let want = &self.inst(w, s).sh.handles[i].1;
            if &buf[..len] != want.as_slice() || buf[len..].iter().any(|b| *b != 0x5a) {
                violation!(
                    self,
                    "fmi2SerializeFMUstate wrote other bytes than the state's"
                );
            }
            let b = buf[..len].to_vec();
            self.add_to_pool(b);
        }
    }

    fn deserialize(&mut self, w: Which, t: Target, blob: &Blob, into: Handle, outer_null: bool) {
        let d = self.dest(w, t);
        let (bytes, n) = self.blob(blob, w);
        let (mut p, own) = self.handle(d, into);
        let envelope = bytes
            .as_deref()
            .map(|b| oracle::envelope_check(b, &self.h.fmu(w).guid16));
        let pred = if outer_null || (bytes.is_none() && n > 0) {
            Pred::MustError
        } else if envelope.is_some_and(|e| e.is_err()) || (bytes.is_none() && n == 0) {
            // A NULL buffer of size 0 is an empty (too short) buffer.
            Pred::MustError
        } else if p.is_null() || own.is_some() {
            Pred::MustOk
        } else {
            Pred::MustError
        };
        let bp = bytes.as_ref().map_or(core::ptr::null(), |b| b.as_ptr());
        let pp: *mut State = if outer_null {
            core::ptr::null_mut()
        } else {
            &mut p
        };
        let (r, _) = self.invoke(w, d, F::DeSerializeFMUstate, pred, |api, c| unsafe {
            api.deserialize_fmu_state(c, bp, n, pp)
        });
        if r == abi::OK
            && let Dest::Live(w, s) = d
        {
            let b = bytes.expect("accepted");
            let got = self.serialize_handle(w, s, p);
            if got != b {
                violation!(
                    self,
                    "the deserialized state does not serialize to its bytes"
                );
            }
            let sh = &mut self.inst_mut(w, s).sh;
            match own {
                Some(i) => sh.handles[i].1 = b,
                None => sh.handles.push((p, b)),
            }
            self.freed.retain(|q| *q != p);
        }
    }

    fn status(&mut self, w: Which, t: Target, function: u8, kind: i32, value_null: bool) {
        let d = self.dest(w, t);
        let f = [
            F::GetStatus,
            F::GetRealStatus,
            F::GetIntegerStatus,
            F::GetBooleanStatus,
            F::GetStringStatus,
        ][function as usize % 5];
        let pred = if !(0..=3).contains(&kind) || value_null {
            Pred::MustError
        } else if (f == F::GetRealStatus && kind == 2) || (f == F::GetBooleanStatus && kind == 3) {
            Pred::MustOk
        } else {
            Pred::MustDiscard
        };
        let mut real = f64::NAN;
        let mut int: c_int = -99;
        let mut sp: *const c_char = core::ptr::null();
        let vp: *mut c_void = if value_null {
            core::ptr::null_mut()
        } else {
            match f {
                F::GetRealStatus => (&mut real) as *mut f64 as *mut c_void,
                F::GetStringStatus => (&mut sp) as *mut *const c_char as *mut c_void,
                _ => (&mut int) as *mut c_int as *mut c_void,
            }
        };
        let (r, _) = self.invoke(w, d, f, pred, |api, c| unsafe {
            let api = api.v2();
            match f {
                F::GetStatus => (api.get_status)(c, kind, vp as *mut c_int),
                F::GetRealStatus => (api.get_real_status)(c, kind, vp as *mut f64),
                F::GetIntegerStatus => (api.get_integer_status)(c, kind, vp as *mut c_int),
                F::GetBooleanStatus => (api.get_boolean_status)(c, kind, vp as *mut c_int),
                _ => (api.get_string_status)(c, kind, vp as *mut *const c_char),
            }
        });
        if r == abi::OK
            && let Dest::Live(w, s) = d
        {
            if f == F::GetRealStatus && real != self.inst(w, s).sh.last_successful_time {
                violation!(self, "fmi2LastSuccessfulTime = {real}");
            }
            if f == F::GetBooleanStatus && int != 0 && int != 1 {
                violation!(self, "fmi2Terminated = {int}");
            }
        }
    }

    /// The derivative functions, which these FMUs do not provide (FMI 3.0: see
    /// `unsupported3`).
    fn unsupported(&mut self, w: Which, t: Target, k: u8) {
        let d = self.dest(w, t);
        let f = match self.std {
            Std::Fmi2 => [
                F::GetDirectionalDerivative,
                F::SetRealInputDerivatives,
                F::GetRealOutputDerivatives,
            ],
            Std::Fmi3 => [
                F::GetDirectionalDerivative,
                F::GetAdjointDerivative,
                F::GetRealOutputDerivatives,
            ],
        }[k as usize % 3];
        if self.std == Std::Fmi3 {
            return self.unsupported3(w, d, f);
        }
        let junk = self.scratch.as_mut_ptr();
        self.invoke(w, d, f, Pred::MustError, |api, c| unsafe {
            let api = api.v2();
            match f {
                F::GetDirectionalDerivative => (api.get_directional_derivative)(
                    c,
                    junk as *const u32,
                    3,
                    core::ptr::null(),
                    usize::MAX,
                    junk as *const f64,
                    core::ptr::null_mut(),
                ),
                F::SetRealInputDerivatives => (api.set_real_input_derivatives)(
                    c,
                    core::ptr::null(),
                    7,
                    junk as *const c_int,
                    core::ptr::null(),
                ),
                _ => (api.get_real_output_derivatives)(
                    c,
                    junk as *const u32,
                    usize::MAX,
                    core::ptr::null(),
                    junk as *mut f64,
                ),
            }
        });
    }
}

impl F {
    /// The getter for a type.
    fn typed(self, ty: Ty) -> F {
        match ty {
            Ty::Real => F::GetReal,
            Ty::Integer => F::GetInteger,
            Ty::Boolean => F::GetBoolean,
            Ty::String => F::GetString,
        }
    }
}

impl Drop for World<'_> {
    fn drop(&mut self) {
        // A program that stopped on a violation still frees what it made (no harness leaks
        // in the leak checker's report).
        for w in Which::BOTH {
            for s in 0..SLOTS as usize {
                if let Some(i) = self.slots[idx(w)][s].take() {
                    unsafe { self.abi(w).free_instance(i.c) };
                }
            }
        }
    }
}
