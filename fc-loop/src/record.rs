//! One sample of a run's trace as bytes: what `sim::Sample` holds (the time, the raw
//! reference, the plant's outputs) and everything `octoftc_get_outputs` returned, in a fixed
//! order.

use ftc_fc::bytes::{Reader, Visit, Writer, array};
use ftc_fc::ffi::Outputs;
use nalgebra::Vector4;
use octorotor::PlantOutputs;

/// The f64 of a record: the time, the reference, the plant's outputs, the controller's.
const VALUES: usize =
    1 + 4 + (12 + 12 + 4 + 12 + 8 + 1) + (1 + 8 + 4 + 1 + 3 + 4 + 4 + 8 + 4 + 1 + 2 + 8);
/// Bytes of a record.
pub const LEN: usize = 8 * VALUES;

/// One sample (names as in `sim::Sample` and `PlantOutputs`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Record {
    pub t: f64,
    pub reference: [f64; 4],
    pub y: [f64; 12],
    pub x_true: [f64; 12],
    pub fa_true: [f64; 4],
    pub fs_true: [f64; 12],
    pub omega_actual: [f64; 8],
    pub omega_d: f64,
    /// The controller's outputs of the step at `t`, through the C ABI.
    pub controller: Outputs,
}

fn layout<V: Visit>(v: &mut V, r: &mut Record) {
    v.f64(&mut r.t);
    v.f64s(&mut r.reference);
    v.f64s(&mut r.y);
    v.f64s(&mut r.x_true);
    v.f64s(&mut r.fa_true);
    v.f64s(&mut r.fs_true);
    v.f64s(&mut r.omega_actual);
    v.f64(&mut r.omega_d);
    let c = &mut r.controller;
    v.f64(&mut c.t);
    v.f64s(&mut c.omega_cmd);
    v.f64s(&mut c.u);
    v.f64(&mut c.thrust);
    v.f64s(&mut c.torque);
    v.f64s(&mut c.fa_hat);
    v.f64s(&mut c.fs_hat);
    v.f64s(&mut c.x_hat);
    v.f64s(&mut c.delta);
    v.f64(&mut c.rho_bar);
    v.f64s(&mut c.att_cmd);
    v.f64s(&mut c.x_ref);
}

impl Record {
    pub fn of(t: f64, reference: &Vector4<f64>, plant: &PlantOutputs, c: &Outputs) -> Self {
        Self {
            t,
            reference: array(reference.as_slice()),
            y: array(plant.y.as_slice()),
            x_true: array(plant.x_true.as_slice()),
            fa_true: array(plant.fa_true.as_slice()),
            fs_true: array(plant.fs_true.as_slice()),
            omega_actual: array(plant.omega_actual.as_slice()),
            omega_d: plant.omega_d,
            controller: *c,
        }
    }

    pub fn encode(&self) -> [u8; LEN] {
        let mut out = [0; LEN];
        let mut r = *self;
        layout(&mut Writer::new(&mut out), &mut r);
        out
    }

    /// `None` unless `bytes` is one record long.
    pub fn decode(bytes: &[u8]) -> Option<Self> {
        if bytes.len() != LEN {
            return None;
        }
        let mut r = Record::of(
            0.0,
            &Vector4::zeros(),
            &PlantOutputs {
                y: Default::default(),
                x_true: Default::default(),
                fa_true: Default::default(),
                fs_true: Default::default(),
                omega_actual: Default::default(),
                omega_d: 0.0,
            },
            &Outputs {
                t: 0.0,
                omega_cmd: [0.0; 8],
                u: [0.0; 4],
                thrust: 0.0,
                torque: [0.0; 3],
                fa_hat: [0.0; 4],
                fs_hat: [0.0; 4],
                x_hat: [0.0; 8],
                delta: [0.0; 4],
                rho_bar: 0.0,
                att_cmd: [0.0; 2],
                x_ref: [0.0; 8],
            },
        );
        layout(&mut Reader::new(bytes), &mut r);
        Some(r)
    }
}
