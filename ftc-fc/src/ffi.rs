//! The C ABI (`include/octoftc_fc.h`, generated from this file by cbindgen).
//!
//! Every function checks its pointers and returns a [`Status`]; none can panic (the firmware
//! build links no panic path: `cargo xtask fc-test` proves it). Arrays are read and written
//! unaligned, so a caller's buffer of the stated length is enough. The context is the caller's
//! memory: a zeroed or never-initialised one is recognised (its magic word is not ours), a
//! context the caller overwrote after init is not.

use core::ffi::c_char;
use core::mem::{align_of, size_of};
use core::ptr;

use ftc::{ControllerKind, Tunables};
use octorotor::{Geometry, PlantParams};

use crate::bytes::array;
use crate::flight::FlightController;
use crate::status::Status;

/// The version of this ABI (`octoftc_abi_version`): bumped on any change of a type or function.
pub const OCTOFTC_ABI_VERSION: u32 = 1;
/// Bytes of a context; its storage is 8-byte aligned.
pub const OCTOFTC_CTX_SIZE: usize = 4096;
/// Bytes of a gains blob of the layout this library reads.
pub const OCTOFTC_BLOB_LEN: usize = 3396;
/// The gains blob's layout version.
pub const OCTOFTC_BLOB_VERSION: u32 = 1;

// Literals above, so that cbindgen writes them into the header; the library's values here.
const _: () = assert!(OCTOFTC_BLOB_LEN == crate::blob::LEN);
const _: () = assert!(OCTOFTC_BLOB_VERSION == crate::blob::VERSION);
const _: () = assert!(OCTOFTC_CTX_SIZE == 8 * 512);

/// A controller's state: declare one per controller (static storage is fine), pass it to
/// `octoftc_init`, then to every call. Opaque: its layout is not part of the ABI.
#[repr(C)]
pub struct Context {
    /// `OCTOFTC_CTX_SIZE` bytes.
    pub storage: [u64; 512],
}

/// What the storage holds after a successful init.
#[repr(C)]
struct Slot {
    /// [`MAGIC`] when `controller` is valid: read first, as a plain integer.
    magic: u64,
    controller: FlightController,
}

/// "octoftc\x01": an initialised context.
const MAGIC: u64 = u64::from_le_bytes(*b"octoftc\x01");

const _: () = assert!(size_of::<Slot>() <= size_of::<Context>());
const _: () = assert!(align_of::<Slot>() <= align_of::<Context>());

/// The airframe the controller flies: the plant FMU's parameter names. `geometry` is 0
/// (printed B_Ω), 1 (45° star) or 2 (coaxial X8).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Airframe {
    pub m: f64,
    pub g: f64,
    pub ixx: f64,
    pub iyy: f64,
    pub izz: f64,
    pub jr: f64,
    pub b: f64,
    pub d: f64,
    pub l: f64,
    pub omega_max: f64,
    pub tau_motor: f64,
    pub geometry: i32,
}

impl Airframe {
    /// The plant parameters, `None` for an unknown geometry code. A plant parameter the
    /// controller does not take keeps its default, so a new plant-only parameter leaves this
    /// C struct (and the flight controller's ABI) as it is.
    #[allow(
        clippy::needless_update,
        reason = "every field is given today; the update keeps a new plant-only field compiling"
    )]
    pub fn params(&self) -> Option<PlantParams> {
        Some(PlantParams {
            m: self.m,
            g: self.g,
            ixx: self.ixx,
            iyy: self.iyy,
            izz: self.izz,
            jr: self.jr,
            b: self.b,
            d: self.d,
            l: self.l,
            omega_max: self.omega_max,
            tau_motor: self.tau_motor,
            geometry: Geometry::from_code(self.geometry)?,
            ..PlantParams::DEFAULT
        })
    }
}

impl From<&PlantParams> for Airframe {
    fn from(p: &PlantParams) -> Self {
        Self {
            m: p.m,
            g: p.g,
            ixx: p.ixx,
            iyy: p.iyy,
            izz: p.izz,
            jr: p.jr,
            b: p.b,
            d: p.d,
            l: p.l,
            omega_max: p.omega_max,
            tau_motor: p.tau_motor,
            geometry: p.geometry.code(),
        }
    }
}

/// The controller's tunable scalars (the controller FMU's parameters of the same names);
/// `octoftc_tunables_default` fills SPEC §4–§6's values. Flags are 0 or 1.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TunablesAbi {
    pub gamma_scale: f64,
    pub sigma_scale: f64,
    pub a_f: f64,
    pub eta_s: f64,
    pub rho_p: f64,
    pub k_rho: f64,
    pub rho_bar_max: f64,
    pub kp: f64,
    pub kd: f64,
    pub ki: f64,
    pub attitude_limit: f64,
    pub uc_tau: f64,
    pub filter_omega: f64,
    pub filter_zeta: f64,
    pub smc_enabled: u8,
    /// 1: the SPEC §8 reference (the paper's trajectory) instead of the `reference` argument.
    pub use_builtin_reference: u8,
}

impl From<&Tunables> for TunablesAbi {
    fn from(t: &Tunables) -> Self {
        Self {
            gamma_scale: t.gamma_scale,
            sigma_scale: t.sigma_scale,
            a_f: t.a_f,
            eta_s: t.eta_s,
            rho_p: t.rho_p,
            k_rho: t.k_rho,
            rho_bar_max: t.rho_bar_max,
            kp: t.kp,
            kd: t.kd,
            ki: t.ki,
            attitude_limit: t.attitude_limit,
            uc_tau: t.uc_tau,
            filter_omega: t.filter.omega,
            filter_zeta: t.filter.zeta,
            smc_enabled: u8::from(t.smc_enabled),
            use_builtin_reference: u8::from(t.use_builtin_reference),
        }
    }
}

impl TunablesAbi {
    /// `None` for a flag other than 0 or 1.
    pub fn tunables(&self) -> Option<Tunables> {
        let flag = |f: u8| match f {
            0 => Some(false),
            1 => Some(true),
            _ => None,
        };
        Some(Tunables {
            gamma_scale: self.gamma_scale,
            sigma_scale: self.sigma_scale,
            a_f: self.a_f,
            eta_s: self.eta_s,
            rho_p: self.rho_p,
            k_rho: self.k_rho,
            rho_bar_max: self.rho_bar_max,
            smc_enabled: flag(self.smc_enabled)?,
            kp: self.kp,
            kd: self.kd,
            ki: self.ki,
            attitude_limit: self.attitude_limit,
            uc_tau: self.uc_tau,
            filter: ftc::command_filter::CommandFilter {
                omega: self.filter_omega,
                zeta: self.filter_zeta,
            },
            use_builtin_reference: flag(self.use_builtin_reference)?,
        })
    }
}

/// Everything a step computed, for logging and for a flight stack's own allocator (the
/// controller FMU's outputs, plus the thrust and torques of `u`).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Outputs {
    /// Time of the step these belong to (s); NaN before the first.
    pub t: f64,
    /// Rotor speed commands (rad/s), what `octoftc_step` wrote.
    pub omega_cmd: [f64; 8],
    /// u_p = [u_z (m/s²), τφ, τθ, τψ (N m)] before allocation.
    pub u: [f64; 4],
    /// The same as a wrench for an external allocator: total thrust m (u_z + g) (N), then the
    /// body torques τφ, τθ, τψ (N m).
    pub thrust: f64,
    pub torque: [f64; 3],
    /// Estimated actuator faults on (u_z, τφ, τθ, τψ) and sensor faults on (z, φ, θ, ψ).
    pub fa_hat: [f64; 4],
    pub fs_hat: [f64; 4],
    /// x̂_p = [z, φ, θ, ψ, ż, p, q, r] (the raw measurements without an observer).
    pub x_hat: [f64; 8],
    /// Sliding variable δ and adaptive gain ρ̄ of the proposed law.
    pub delta: [f64; 4],
    pub rho_bar: f64,
    /// Outer-loop attitude commands [φ_r, θ_r] and the filtered inner reference x_r.
    pub att_cmd: [f64; 2],
    pub x_ref: [f64; 8],
}

/// The slot of an initialised context; NULL or misaligned is [`Status::Pointer`], a context
/// `octoftc_init` never filled [`Status::NotInitialised`].
///
/// # Safety
/// `ctx` is NULL or points to a whole `Context`.
unsafe fn slot(ctx: *const Context) -> Result<*mut Slot, Status> {
    if ctx.is_null() || !(ctx as usize).is_multiple_of(align_of::<Context>()) {
        return Err(Status::Pointer);
    }
    // SAFETY: aligned and non-null; any bit pattern is a valid u64.
    if unsafe { ptr::read(ctx.cast::<u64>()) } != MAGIC {
        return Err(Status::NotInitialised);
    }
    // The magic word is only written by `octoftc_init`, beside a valid controller.
    Ok(ctx.cast::<Slot>().cast_mut())
}

/// Makes a controller in `ctx` from the gains `blob` (`blob_len` bytes, as `synth export`
/// writes it) for `airframe`, controller code `controller` (0 proposed, 1 proposed with
/// observer design A, 2 FTC-I, 3 FTC-II, 4 nominal), stepping every `period_s` seconds, with
/// `tunables` (NULL: the defaults). On any error `ctx` is left as it was.
///
/// # Safety
/// `ctx` points to a `Context`, `blob` to `blob_len` bytes, `airframe` and `tunables` (if not
/// NULL) to their structs.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn octoftc_init(
    ctx: *mut Context,
    blob: *const u8,
    blob_len: usize,
    airframe: *const Airframe,
    controller: i32,
    period_s: f64,
    tunables: *const TunablesAbi,
) -> Status {
    if ctx.is_null()
        || !(ctx as usize).is_multiple_of(align_of::<Context>())
        || blob.is_null()
        || airframe.is_null()
    {
        return Status::Pointer;
    }
    // SAFETY: the caller's contract.
    let blob = unsafe { core::slice::from_raw_parts(blob, blob_len) };
    let Some(params) = unsafe { ptr::read_unaligned(airframe) }.params() else {
        return Status::AirframeInvalid;
    };
    let Some(kind) = ControllerKind::from_code(controller) else {
        return Status::ControllerCode;
    };
    let tunables = if tunables.is_null() {
        Tunables::default()
    } else {
        match unsafe { ptr::read_unaligned(tunables) }.tunables() {
            Some(t) => t,
            None => return Status::Tunables,
        }
    };
    match FlightController::new(blob, &params, kind, period_s, &tunables) {
        Ok(controller) => {
            // SAFETY: aligned, and `Context` is large enough (checked at compile time).
            unsafe {
                ptr::write(
                    ctx.cast::<Slot>(),
                    Slot {
                        magic: MAGIC,
                        controller,
                    },
                )
            };
            Status::Ok
        }
        Err(status) => status,
    }
}

/// One period from time `t` (s, increasing): `y` = 12 measurements (x y z φ θ ψ ẋ ẏ ż p q r:
/// NED-free world frame of the paper, z up; see docs/flight-controller.md), `reference` = 4
/// values [x, y, z, ψ] (may be NULL with the built-in reference). Writes 8 rotor speed
/// commands to `omega_cmd`: on a refusal, the last command (hover before the first step), or 0
/// on every rotor when the context was never initialised.
///
/// # Safety
/// `ctx` points to a `Context`; `y`, `reference` (if not NULL) and `omega_cmd` to 12, 4 and 8
/// doubles.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn octoftc_step(
    ctx: *mut Context,
    t: f64,
    y: *const f64,
    reference: *const f64,
    omega_cmd: *mut f64,
) -> Status {
    if omega_cmd.is_null() {
        return Status::Pointer;
    }
    // SAFETY: the caller's contract.
    let (status, out) = unsafe { step(ctx, t, y, reference) };
    unsafe { ptr::write_unaligned(omega_cmd.cast::<[f64; 8]>(), out) };
    status
}

/// The status of a step and the commands it leaves: 0 without a controller, the last command
/// on a refusal.
///
/// # Safety
/// As [`octoftc_step`].
unsafe fn step(
    ctx: *mut Context,
    t: f64,
    y: *const f64,
    reference: *const f64,
) -> (Status, [f64; 8]) {
    let fc = match unsafe { slot(ctx) } {
        // SAFETY: `slot` checked the context.
        Ok(slot) => unsafe { &mut (*slot).controller },
        Err(status) => return (status, [0.0; 8]),
    };
    let held = array(fc.outputs().omega_cmd.as_slice());
    if y.is_null() {
        return (Status::Pointer, held);
    }
    let y = unsafe { ptr::read_unaligned(y.cast::<[f64; 12]>()) };
    let reference = if !reference.is_null() {
        unsafe { ptr::read_unaligned(reference.cast::<[f64; 4]>()) }
    } else if fc.core().tunables().use_builtin_reference {
        [0.0; 4]
    } else {
        return (Status::Pointer, held);
    };
    let mut out = [0.0; 8];
    let status = fc.step(t, &y, &reference, &mut out);
    (status, out)
}

/// Copies what the last successful step computed to `out` (before the first step: hover, zeros
/// and t = NaN).
///
/// # Safety
/// `ctx` points to a `Context`, `out` to an `octoftc_outputs`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn octoftc_get_outputs(ctx: *const Context, out: *mut Outputs) -> Status {
    if out.is_null() {
        return Status::Pointer;
    }
    let fc = match unsafe { slot(ctx) } {
        // SAFETY: `slot` checked the context.
        Ok(slot) => unsafe { &(*slot).controller },
        Err(status) => return status,
    };
    let o = fc.outputs();
    let p = fc.core().params();
    let wrench = octorotor::geometry::wrench_from_inner_input(&o.u, p);
    let outputs = Outputs {
        t: fc.last_time().unwrap_or(f64::NAN),
        omega_cmd: array(o.omega_cmd.as_slice()),
        u: array(o.u.as_slice()),
        thrust: wrench[0],
        torque: [wrench[1], wrench[2], wrench[3]],
        fa_hat: array(o.fa_hat.as_slice()),
        fs_hat: array(o.fs_hat.as_slice()),
        x_hat: array(o.x_hat.as_slice()),
        delta: array(o.delta.as_slice()),
        rho_bar: o.rho_bar,
        att_cmd: array(o.att_cmd.as_slice()),
        x_ref: array(o.x_ref.as_slice()),
    };
    unsafe { ptr::write_unaligned(out, outputs) };
    Status::Ok
}

/// The 1-based index of the measurement (or reference value) the last
/// `OCTOFTC_STATUS_MEASUREMENT_*` / `OCTOFTC_STATUS_REFERENCE` named; 0 for none or an
/// uninitialised context.
///
/// # Safety
/// `ctx` is NULL or points to a `Context`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn octoftc_last_input(ctx: *const Context) -> u32 {
    // SAFETY: `slot` checked the context.
    unsafe { slot(ctx) }.map_or(0, |slot| unsafe { (*slot).controller.last_input() })
}

/// Fills `out` with SPEC §4–§6's tunables (what the FMU and the paper's study use).
///
/// # Safety
/// `out` is NULL or points to an `octoftc_tunables`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn octoftc_tunables_default(out: *mut TunablesAbi) -> Status {
    if out.is_null() {
        return Status::Pointer;
    }
    unsafe { ptr::write_unaligned(out, TunablesAbi::from(&Tunables::default())) };
    Status::Ok
}

/// Copies the airframe `blob` was designed for to `out` (after the blob's own checks), so that
/// an integrator can compare it with the board's.
///
/// # Safety
/// `blob` points to `blob_len` bytes, `out` to an `octoftc_airframe`.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn octoftc_blob_airframe(
    blob: *const u8,
    blob_len: usize,
    out: *mut Airframe,
) -> Status {
    if blob.is_null() || out.is_null() {
        return Status::Pointer;
    }
    let blob = unsafe { core::slice::from_raw_parts(blob, blob_len) };
    match crate::blob::decode(blob) {
        Ok(gains) => {
            unsafe { ptr::write_unaligned(out, Airframe::from(&gains.plant)) };
            Status::Ok
        }
        Err(e) => e.into(),
    }
}

/// The status's name (`"OCTOFTC_STATUS_TIME"`), a static NUL-terminated string; an unknown
/// code gives `"OCTOFTC_STATUS_UNKNOWN"`.
#[unsafe(no_mangle)]
pub extern "C" fn octoftc_status_name(status: i32) -> *const c_char {
    Status::ALL
        .iter()
        .find(|s| **s as i32 == status)
        .map_or(c"OCTOFTC_STATUS_UNKNOWN", |s| s.name())
        .as_ptr()
}

/// [`OCTOFTC_ABI_VERSION`], to check the header against the library at run time.
#[unsafe(no_mangle)]
pub extern "C" fn octoftc_abi_version() -> u32 {
    OCTOFTC_ABI_VERSION
}
