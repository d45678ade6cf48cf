//! What one run is, as bytes the host writes and the firmware reads over semihosting: the
//! airframe, its faults, the initial state, the controller code and the grid.

use ftc_fc::bytes::{Reader, Visit, Writer};
use ftc_fc::ffi::TunablesAbi;
use octorotor::dynamics::State;
use octorotor::{FaultConfig, Geometry, PlantParams};

/// The first bytes of a run file, then its layout version.
const MAGIC: [u8; 8] = *b"OCTOFCRS";
const VERSION: u32 = 1;
/// The length of a run file.
pub const LEN: usize =
    8 + 4 + 4 + 4 + 8 + 8 + 8 * 11 + 4 + 8 * 12 + 8 * FAULT_VALUES + 8 + TUNABLES;
/// The tunables: 14 f64 and two flags.
const TUNABLES: usize = 8 * 14 + 2;
/// The f64 of a `FaultConfig`, its seed aside.
const FAULT_VALUES: usize = 4 + 4 + 8 + 8 + 6 * 12 + 3 + 3 + 1;

/// One closed-loop run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RunSpec {
    /// The controller code and tunables (`octoftc_init`'s).
    pub controller: i32,
    pub tunables: TunablesAbi,
    /// Number of communication steps and their length (s).
    pub steps: u64,
    pub step: f64,
    pub airframe: PlantParams,
    pub x0: State,
    pub faults: FaultConfig,
}

/// Why a run file was refused.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SpecError {
    Length,
    Magic,
    Version(u32),
    Geometry(i32),
}

fn layout<V: Visit>(v: &mut V, s: &mut RunSpec, geometry: &mut i32) {
    v.i32(&mut s.controller);
    v.u64(&mut s.steps);
    v.f64(&mut s.step);
    ftc_fc::bytes::airframe(v, &mut s.airframe);
    v.i32(geometry);
    v.f64s(s.x0.as_mut_slice());
    let f = &mut s.faults;
    for xs in [
        &mut f.loe[..],
        &mut f.loe_t0,
        &mut f.rotor_loe,
        &mut f.rotor_loe_t0,
        &mut f.sensor_bias,
        &mut f.sensor_sine_amp,
        &mut f.sensor_sine_freq,
        &mut f.sensor_drift,
        &mut f.sensor_t0,
        &mut f.noise_std,
        &mut f.wind,
        &mut f.gust_std,
    ] {
        v.f64s(xs);
    }
    v.f64(&mut f.gust_tau);
    v.u64(&mut f.noise_seed);
    let t = &mut s.tunables;
    for x in [
        &mut t.gamma_scale,
        &mut t.sigma_scale,
        &mut t.a_f,
        &mut t.eta_s,
        &mut t.rho_p,
        &mut t.k_rho,
        &mut t.rho_bar_max,
        &mut t.kp,
        &mut t.kd,
        &mut t.ki,
        &mut t.attitude_limit,
        &mut t.uc_tau,
        &mut t.filter_omega,
        &mut t.filter_zeta,
    ] {
        v.f64(x);
    }
    v.bytes(core::slice::from_mut(&mut t.smc_enabled));
    v.bytes(core::slice::from_mut(&mut t.use_builtin_reference));
}

impl RunSpec {
    pub fn encode(&self) -> [u8; LEN] {
        let mut out = [0; LEN];
        let mut s = *self;
        let mut geometry = s.airframe.geometry.code();
        let mut w = Writer::new(&mut out);
        w.put(&MAGIC);
        w.put(&VERSION.to_le_bytes());
        w.put(&0u32.to_le_bytes());
        layout(&mut w, &mut s, &mut geometry);
        out
    }

    pub fn decode(bytes: &[u8]) -> Result<Self, SpecError> {
        if bytes.len() != LEN {
            return Err(SpecError::Length);
        }
        let mut r = Reader::new(bytes);
        if r.take::<8>() != MAGIC {
            return Err(SpecError::Magic);
        }
        let version = u32::from_le_bytes(r.take());
        if version != VERSION {
            return Err(SpecError::Version(version));
        }
        let _reserved: [u8; 4] = r.take();
        let mut s = RunSpec {
            controller: 0,
            tunables: TunablesAbi::from(&ftc::Tunables::default()),
            steps: 0,
            step: 0.0,
            airframe: PlantParams::default(),
            x0: State::zeros(),
            faults: FaultConfig::default(),
        };
        let mut geometry = 0;
        layout(&mut r, &mut s, &mut geometry);
        s.airframe.geometry = Geometry::from_code(geometry).ok_or(SpecError::Geometry(geometry))?;
        Ok(s)
    }
}
