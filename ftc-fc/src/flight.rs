//! The controller as a flight controller runs it: made once from a gains blob, then one
//! [`FlightController::step`] per period, every refusal a [`Status`] with a stated output.

use ftc::Tunables;
use ftc::{ControllerCore, ControllerError, ControllerInputs, ControllerKind, ControllerOutputs};
use nalgebra::{SVector, Vector4};
use octorotor::PlantParams;
use octorotor::rk4::{self, DT_MAX};

use crate::blob;
use crate::status::Status;

/// The ranges the controller accepts its measurements in (docs/flight-controller.md). Outside
/// them the design model of SPEC §3 means nothing (tilts past 90°) or a sensor has failed
/// (a rate beyond a MEMS gyro's ±2000 °/s full scale).
pub mod limits {
    /// |x|, |y|, |z| (m).
    pub const POSITION: f64 = 1.0e4;
    /// |φ|, |θ| (rad).
    pub const TILT: f64 = core::f64::consts::FRAC_PI_2;
    /// |ψ| (rad): yaw is continuous (unwrapped), as the reference is.
    pub const YAW: f64 = 1.0e3;
    /// |ẋ|, |ẏ|, |ż| (m/s).
    pub const SPEED: f64 = 100.0;
    /// |p|, |q|, |r| (rad/s), about 2000 °/s.
    pub const RATE: f64 = 35.0;

    /// The limit of measurement `i` (order x y z φ θ ψ ẋ ẏ ż p q r).
    pub const MEASUREMENT: [f64; 12] = [
        POSITION, POSITION, POSITION, TILT, TILT, YAW, SPEED, SPEED, SPEED, RATE, RATE, RATE,
    ];
    /// The limit of reference value `i` (order x y z ψ).
    pub const REFERENCE: [f64; 4] = [POSITION, POSITION, POSITION, YAW];
}

/// A controller ready to step: the law, its period and what the last call saw.
#[derive(Debug, Clone, PartialEq)]
pub struct FlightController {
    core: ControllerCore,
    /// The fixed period (s) every step integrates over.
    period: f64,
    /// The time of the last successful step (NaN before the first).
    last_t: f64,
    /// The input a measurement or reference status named (1-based), 0 for none.
    last_input: u32,
}

impl FlightController {
    /// Checks, in order, the blob, the airframe, that the gains were designed for it, the
    /// period, the tunables; the first failure is the status.
    pub fn new(
        blob: &[u8],
        airframe: &PlantParams,
        kind: ControllerKind,
        period: f64,
        tunables: &Tunables,
    ) -> Result<Self, Status> {
        let gains = blob::decode(blob)?;
        if airframe.validate().is_err() {
            return Err(Status::AirframeInvalid);
        }
        if airframe.design_digest() != gains.plant_digest {
            return Err(Status::AirframeMismatch);
        }
        if !(period.is_finite() && period > 0.0) || rk4::substeps(period, DT_MAX).is_none() {
            return Err(Status::Period);
        }
        if tunables.validate().is_err() {
            return Err(Status::Tunables);
        }
        let core =
            ControllerCore::new(kind, *airframe, *tunables, &gains).map_err(|e| match e {
                ControllerError::Tunable(_) => Status::Tunables,
                _ => Status::AirframeInvalid,
            })?;
        Ok(Self {
            core,
            period,
            last_t: f64::NAN,
            last_input: 0,
        })
    }

    /// One period from `t`: measurements `y` (x y z φ θ ψ ẋ ẏ ż p q r, the controller FMU's
    /// inputs), the reference `[x, y, z, ψ]` (ignored with the built-in reference). Writes the
    /// rotor speed commands; on any refusal writes the last command instead (hover before the
    /// first step) and leaves the controller as it was.
    pub fn step(
        &mut self,
        t: f64,
        y: &[f64; 12],
        reference: &[f64; 4],
        omega_cmd: &mut [f64; 8],
    ) -> Status {
        let status = self.try_step(t, y, reference);
        omega_cmd.copy_from_slice(self.core.outputs().omega_cmd.as_slice());
        status
    }

    fn try_step(&mut self, t: f64, y: &[f64; 12], reference: &[f64; 4]) -> Status {
        self.last_input = 0;
        // NaN > anything is false: the first step takes any finite time.
        if !t.is_finite() || self.last_t >= t {
            return Status::Time;
        }
        if let Some(status) = self.check(y, &limits::MEASUREMENT, Status::MeasurementRange) {
            return status;
        }
        if !self.core.tunables().use_builtin_reference
            && let Some(status) = self.check(reference, &limits::REFERENCE, Status::Reference)
        {
            return status;
        }
        let inputs = ControllerInputs {
            y: SVector::from(*y),
            reference: Vector4::from(*reference),
        };
        match self.core.step(t, self.period, &inputs) {
            Ok(_) => {
                self.last_t = t;
                Status::Ok
            }
            Err(ControllerError::NonFinite(_)) => Status::Diverged,
            // The checks above refuse every other input first.
            Err(_) => Status::MeasurementNotFinite,
        }
    }

    /// The first value of `values` that is not finite, or beyond its limit, as `out_of_range`
    /// (a non-finite measurement is [`Status::MeasurementNotFinite`]).
    fn check<const N: usize>(
        &mut self,
        values: &[f64; N],
        limits: &[f64; N],
        out_of_range: Status,
    ) -> Option<Status> {
        for (i, (v, limit)) in values.iter().zip(limits).enumerate() {
            if !v.is_finite() || v.abs() > *limit {
                self.last_input = i as u32 + 1;
                return Some(if v.is_finite() || out_of_range == Status::Reference {
                    out_of_range
                } else {
                    Status::MeasurementNotFinite
                });
            }
        }
        None
    }

    /// Everything the last successful step computed (before the first: hover and zeros).
    pub fn outputs(&self) -> &ControllerOutputs {
        self.core.outputs()
    }

    /// The law and its state.
    pub fn core(&self) -> &ControllerCore {
        &self.core
    }

    pub fn period(&self) -> f64 {
        self.period
    }

    /// The time of the last successful step, `None` before the first.
    pub fn last_time(&self) -> Option<f64> {
        (!self.last_t.is_nan()).then_some(self.last_t)
    }

    /// The 1-based index of the measurement or reference value the last refusal named, 0 for
    /// none.
    pub fn last_input(&self) -> u32 {
        self.last_input
    }
}
