//! The plant as a sampled system: rotor commands held over a communication step, RK4 inside, the
//! outputs of SPEC §2 on the grid.

use nalgebra::{SVector, Vector3};

use crate::dynamics::{RigidBody, State};
use crate::faults::{Channels, FaultConfig, FaultError};
use crate::geometry::{self, PerRotor, RotorMap};
use crate::params::{ParamError, PlantParams};
use crate::rk4::{self, DT_MAX};
#[cfg(feature = "std")]
use crate::snapshot::Writer;
use crate::snapshot::{Reader, SnapshotError};
use crate::{ROTORS, STATES};

/// Integrated state: the rigid body and the rotor speeds (a state only with a motor lag).
type Full = SVector<f64, { STATES + ROTORS }>;

/// Why a plant could not be built or stepped.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PlantError {
    #[error(transparent)]
    Param(#[from] ParamError),
    #[error(transparent)]
    Fault(#[from] FaultError),
    #[error("initial state `x0[{index}]` = {value} is not finite")]
    InitialState { index: usize, value: f64 },
    #[error("communication step {0} s is not finite and > 0")]
    Step(f64),
    #[error(
        "communication step {0} s is longer than {max} s: it would need more than {n} RK4 substeps of at most 1 ms",
        max = rk4::MAX_STEP,
        n = rk4::MAX_SUBSTEPS
    )]
    StepTooLong(f64),
    #[error("the plant state became non-finite at t = {0} s")]
    NonFinite(f64),
}

/// Everything the plant outputs at one grid time (SPEC §2).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct PlantOutputs {
    /// Measurements: true state + sensor faults + noise, order x y z φ θ ψ ẋ ẏ ż p q r.
    pub y: Channels,
    /// True state.
    pub x_true: State,
    /// True actuator fault f_a = u_p,eff − u_p on (u_z, τφ, τθ, τψ).
    pub fa_true: SVector<f64, 4>,
    /// True sensor fault per measured channel (without noise).
    pub fs_true: Channels,
    /// Actual rotor speeds (after clamping and motor lag).
    pub omega_actual: PerRotor,
    /// Residual rotor speed Ω_d of (45).
    pub omega_d: f64,
}

impl PlantOutputs {
    /// How many parts [`PlantOutputs::parts`] has.
    pub const PARTS: usize = 6;

    /// Part `i` of [`PlantOutputs::parts`], if there is one.
    #[inline]
    pub fn part(&self, i: usize) -> Option<&[f64]> {
        Some(match i {
            0 => self.y.as_slice(),
            1 => self.x_true.as_slice(),
            2 => self.fa_true.as_slice(),
            3 => self.fs_true.as_slice(),
            4 => self.omega_actual.as_slice(),
            5 => core::slice::from_ref(&self.omega_d),
            _ => return None,
        })
    }

    /// Every output, part by part (the field order: y, x_true, fa_true, fs_true,
    /// omega_actual, omega_d) — the one order every flattening of the outputs uses.
    pub fn parts(&self) -> [&[f64]; Self::PARTS] {
        [
            self.y.as_slice(),
            self.x_true.as_slice(),
            self.fa_true.as_slice(),
            self.fs_true.as_slice(),
            self.omega_actual.as_slice(),
            core::slice::from_ref(&self.omega_d),
        ]
    }

    /// [`PlantOutputs::parts`], writable.
    pub fn parts_mut(&mut self) -> [&mut [f64]; Self::PARTS] {
        [
            self.y.as_mut_slice(),
            self.x_true.as_mut_slice(),
            self.fa_true.as_mut_slice(),
            self.fs_true.as_mut_slice(),
            self.omega_actual.as_mut_slice(),
            core::slice::from_mut(&mut self.omega_d),
        ]
    }

    /// Every output is finite.
    pub fn is_finite(&self) -> bool {
        self.parts()
            .iter()
            .all(|part| part.iter().all(|x| x.is_finite()))
    }
}

/// The octorotor with its faults.
#[derive(Debug, Clone, PartialEq)]
pub struct Plant {
    params: PlantParams,
    faults: FaultConfig,
    map: RotorMap,
    body: RigidBody,
    state: State,
    motor: PerRotor,
    command: PerRotor,
    gust: Vector3<f64>,
    time: f64,
    /// Output samples taken since the start: indexes the measurement-noise stream.
    sample: u64,
    /// Internal steps taken since the start: indexes the gust stream.
    substep: u64,
}

/// Everything a step or a rotor command changes, and nothing else: what
/// [`Plant::checkpoint`] saves, so that a caller that must leave a plant unchanged when a step
/// fails (the FMU's `fmi2DoStep`) restores a few hundred bytes instead of copying the whole
/// plant (parameters, faults, rotor map) every step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Checkpoint {
    state: State,
    motor: PerRotor,
    command: PerRotor,
    gust: Vector3<f64>,
    time: f64,
    sample: u64,
    substep: u64,
}

const SNAPSHOT_TAG: [u8; 4] = *b"OCTP";
const SNAPSHOT_VERSION: u32 = 1;

impl Plant {
    /// A plant at rest in state `x0` at time `t0`, rotors at hover speed.
    pub fn new(
        params: PlantParams,
        faults: FaultConfig,
        x0: State,
        t0: f64,
    ) -> Result<Self, PlantError> {
        params.validate()?;
        faults.validate()?;
        if let Some(index) = x0.iter().position(|v| !v.is_finite()) {
            return Err(PlantError::InitialState {
                index: index + 1,
                value: x0[index],
            });
        }
        let hover = PerRotor::repeat(params.hover_speed());
        Ok(Self {
            params,
            faults,
            map: RotorMap::new(&params),
            body: RigidBody::new(&params),
            state: x0,
            motor: hover,
            command: hover,
            gust: Vector3::zeros(),
            time: t0,
            sample: 0,
            substep: 0,
        })
    }

    pub fn params(&self) -> &PlantParams {
        &self.params
    }

    pub fn faults(&self) -> &FaultConfig {
        &self.faults
    }

    pub fn rotor_map(&self) -> &RotorMap {
        &self.map
    }

    pub fn time(&self) -> f64 {
        self.time
    }

    pub fn state(&self) -> &State {
        &self.state
    }

    /// Receives rotor speed commands, clamped to [0, Ω_max] (SPEC §2, edges). Held until the next
    /// call (zero-order hold).
    pub fn set_rotor_commands(&mut self, omega: &PerRotor) {
        self.command = self.map.clamp(omega);
        if self.params.tau_motor == 0.0 {
            self.motor = self.command;
        }
    }

    /// The part of the plant that [`Plant::set_rotor_commands`] and [`Plant::step`] change.
    pub fn checkpoint(&self) -> Checkpoint {
        Checkpoint {
            state: self.state,
            motor: self.motor,
            command: self.command,
            gust: self.gust,
            time: self.time,
            sample: self.sample,
            substep: self.substep,
        }
    }

    /// Back to `saved`, taken from this plant by [`Plant::checkpoint`].
    pub fn rollback(&mut self, saved: &Checkpoint) {
        self.state = saved.state;
        self.motor = saved.motor;
        self.command = saved.command;
        self.gust = saved.gust;
        self.time = saved.time;
        self.sample = saved.sample;
        self.substep = saved.substep;
    }

    /// The clamped command currently held.
    pub fn rotor_commands(&self) -> &PerRotor {
        &self.command
    }

    /// Integrates over [t, t + h] with RK4 in `ceil(h / 1 ms)` equal substeps. `t` is the master's
    /// communication point; the plant's time becomes `t + h`.
    pub fn step(&mut self, t: f64, h: f64) -> Result<(), PlantError> {
        if !(h.is_finite() && h > 0.0) {
            return Err(PlantError::Step(h));
        }
        let n = rk4::substeps(h, DT_MAX).ok_or(PlantError::StepTooLong(h))?;
        let dt = h / n as f64;
        let mut full = Full::zeros();
        full.fixed_rows_mut::<STATES>(0).copy_from(&self.state);
        full.fixed_rows_mut::<ROTORS>(STATES).copy_from(&self.motor);
        for j in 0..n {
            let start = t + j as f64 * dt;
            // Fault factors and the gust force are held over each internal step, sampled at its
            // start, so that an onset on the grid acts from exactly that step on.
            let w = self.faults.virtual_loe(start);
            let lambda = self.faults.rotor_loss(start);
            let force = Vector3::from(self.faults.wind) + self.gust;
            full = rk4::step(
                |_, z| self.derivative(z, &w, &lambda, &force),
                start,
                &full,
                dt,
            );
            self.gust = self.faults.advance_gust(&self.gust, self.substep, dt);
            self.substep += 1;
        }
        self.state = full.fixed_rows::<STATES>(0).into_owned();
        self.motor = full.fixed_rows::<ROTORS>(STATES).into_owned();
        self.time = t + h;
        self.sample += 1;
        if !(self.state.iter().all(|v| v.is_finite()) && self.motor.iter().all(|v| v.is_finite())) {
            return Err(PlantError::NonFinite(self.time));
        }
        Ok(())
    }

    /// Effective inner-loop input: per-rotor LOE on Ω², then the virtual-channel LOE on u_p.
    fn effective_input(
        &self,
        omega: &PerRotor,
        w: &SVector<f64, 4>,
        lambda: &PerRotor,
    ) -> SVector<f64, 4> {
        let omega_squared = PerRotor::from_fn(|i, _| (1.0 - lambda[i]) * omega[i] * omega[i]);
        let u_p = geometry::inner_input_from_wrench(&self.map.wrench(&omega_squared), &self.params);
        u_p.component_mul(&w.map(|wi| 1.0 - wi))
    }

    fn derivative(
        &self,
        z: &Full,
        w: &SVector<f64, 4>,
        lambda: &PerRotor,
        force: &Vector3<f64>,
    ) -> Full {
        let s: State = z.fixed_rows::<STATES>(0).into_owned();
        let omega: PerRotor = z.fixed_rows::<ROTORS>(STATES).into_owned();
        let u_eff = self.effective_input(&omega, w, lambda);
        let wrench = geometry::wrench_from_inner_input(&u_eff, &self.params);
        // Rotor LOE reduces thrust and drag, not the spinning mass: Ω_d uses the actual speeds.
        let ds = self
            .body
            .derivative(&s, &wrench, self.map.residual_speed(&omega), force);
        let mut dz = Full::zeros();
        dz.fixed_rows_mut::<STATES>(0).copy_from(&ds);
        if self.params.tau_motor > 0.0 {
            let domega = (self.command - omega) / self.params.tau_motor;
            dz.fixed_rows_mut::<ROTORS>(STATES).copy_from(&domega);
        }
        dz
    }

    /// The outputs at the plant's current time.
    pub fn outputs(&self) -> PlantOutputs {
        let t = self.time;
        let fs_true = self.faults.sensor_fault(t);
        let y = self.state + fs_true + self.faults.noise(self.sample);
        let nominal = self.effective_input(&self.motor, &SVector::zeros(), &PerRotor::zeros());
        let effective = self.effective_input(
            &self.motor,
            &self.faults.virtual_loe(t),
            &self.faults.rotor_loss(t),
        );
        PlantOutputs {
            y,
            x_true: self.state,
            fa_true: effective - nominal,
            fs_true,
            omega_actual: self.motor,
            omega_d: self.map.residual_speed(&self.motor),
        }
    }

    /// Saves everything, parameters included, in the pointer-free format of [`crate::snapshot`].
    #[cfg(feature = "std")]
    pub fn save(&self) -> Vec<u8> {
        let mut w = Writer::new(SNAPSHOT_TAG, SNAPSHOT_VERSION);
        self.params.save(&mut w);
        let f = &self.faults;
        for values in [&f.loe[..], &f.loe_t0, &f.rotor_loe, &f.rotor_loe_t0] {
            w.f64s(values);
        }
        for values in [
            &f.sensor_bias,
            &f.sensor_sine_amp,
            &f.sensor_sine_freq,
            &f.sensor_drift,
            &f.sensor_t0,
            &f.noise_std,
        ] {
            w.f64s(values);
        }
        w.u64(f.noise_seed);
        w.f64s(&f.wind);
        w.f64s(&f.gust_std);
        w.f64(f.gust_tau);
        w.f64s(self.state.as_slice());
        w.f64s(self.motor.as_slice());
        w.f64s(self.command.as_slice());
        w.f64s(self.gust.as_slice());
        w.f64(self.time);
        w.u64(self.sample);
        w.u64(self.substep);
        w.finish()
    }

    /// Restores a plant saved by [`Plant::save`]; a truncated, foreign or inconsistent snapshot is
    /// rejected whole.
    pub fn restore(bytes: &[u8]) -> Result<Self, SnapshotError> {
        let mut r = Reader::new(bytes, SNAPSHOT_TAG, SNAPSHOT_VERSION)?;
        let params = PlantParams::restore(&mut r)?;
        let mut f = FaultConfig::default();
        for values in [&mut f.loe[..], &mut f.loe_t0] {
            r.f64s(values)?;
        }
        for values in [&mut f.rotor_loe, &mut f.rotor_loe_t0] {
            r.f64s(values)?;
        }
        for values in [
            &mut f.sensor_bias,
            &mut f.sensor_sine_amp,
            &mut f.sensor_sine_freq,
            &mut f.sensor_drift,
            &mut f.sensor_t0,
            &mut f.noise_std,
        ] {
            r.f64s(values)?;
        }
        f.noise_seed = r.u64()?;
        r.f64s(&mut f.wind)?;
        r.f64s(&mut f.gust_std)?;
        f.gust_tau = r.f64()?;
        let mut plant = Plant::new(params, f, State::zeros(), 0.0)
            .map_err(|_| SnapshotError::Invalid("parameters fail validation"))?;
        r.f64s(plant.state.as_mut_slice())?;
        r.f64s(plant.motor.as_mut_slice())?;
        r.f64s(plant.command.as_mut_slice())?;
        r.f64s(plant.gust.as_mut_slice())?;
        plant.time = r.f64()?;
        plant.sample = r.u64()?;
        plant.substep = r.u64()?;
        r.finish()?;
        // What `new` and `step` can produce, and nothing else: a re-signed FMUstate could
        // otherwise restore a NaN state or a negative rotor speed (docs/reliability.md, F8).
        let finite = |xs: &[f64]| xs.iter().all(|v| v.is_finite());
        if !(finite(plant.state.as_slice())
            && finite(plant.gust.as_slice())
            && plant.time.is_finite())
        {
            return Err(SnapshotError::Invalid("non-finite state, gust or time"));
        }
        let speed = |w: &f64| (0.0..=params.omega_max).contains(w);
        if !(plant.motor.iter().all(speed) && plant.command.iter().all(speed)) {
            return Err(SnapshotError::Invalid(
                "a rotor speed outside [0, Omega_max]",
            ));
        }
        if params.tau_motor == 0.0 && plant.motor != plant.command {
            return Err(SnapshotError::Invalid("an ideal motor not at its command"));
        }
        Ok(plant)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dynamics::index;

    fn hover_plant(faults: FaultConfig) -> Plant {
        Plant::new(PlantParams::default(), faults, State::zeros(), 0.0).unwrap()
    }

    fn run(plant: &mut Plant, h: f64, steps: usize) {
        for k in 0..steps {
            plant.step(k as f64 * h, h).unwrap();
        }
    }

    /// A rollback to a checkpoint restores everything a command and a step changed: the plant
    /// equals its own earlier clone, and stepping on gives what it gave the first time.
    #[test]
    fn rollback_undoes_a_command_and_a_step() {
        let faults = FaultConfig {
            gust_std: [0.5; 3],
            noise_seed: 3,
            ..FaultConfig::default()
        };
        let mut plant = hover_plant(faults);
        run(&mut plant, 1e-3, 100);
        let earlier = plant.clone();
        let saved = plant.checkpoint();
        plant.set_rotor_commands(&PerRotor::from_element(600.0));
        plant.step(0.1, 2.5e-3).unwrap();
        assert_ne!(plant, earlier);
        plant.rollback(&saved);
        assert_eq!(plant, earlier);
        let mut again = earlier.clone();
        for p in [&mut plant, &mut again] {
            p.set_rotor_commands(&PerRotor::from_element(600.0));
            p.step(0.1, 2.5e-3).unwrap();
        }
        assert_eq!(plant, again);
    }

    #[test]
    fn hover_stays_put_for_ten_seconds() {
        let mut plant = hover_plant(FaultConfig::default());
        run(&mut plant, 1e-3, 10_000);
        assert!(plant.state().abs().max() < 1e-9, "{}", plant.state());
        let out = plant.outputs();
        assert!(out.fa_true.abs().max() < 1e-12);
        assert_eq!(out.y, out.x_true);
    }

    /// Torque-free axisymmetric spin (Ixx = Iyy, no rotor speed): p, q rotate at rate r, kinetic
    /// energy and the angular-momentum magnitude are conserved, and RK4 is fourth order on it.
    fn spin_error(steps: usize) -> (f64, f64, f64) {
        let params = PlantParams {
            jr: 0.0,
            ..Default::default()
        };
        let mut x0 = State::zeros();
        let (p0, q0, r0) = (0.3, -0.2, 2.0);
        x0[index::P] = p0;
        x0[index::Q] = q0;
        x0[index::R] = r0;
        let mut plant = Plant::new(params, FaultConfig::default(), x0, 0.0).unwrap();
        plant.set_rotor_commands(&PerRotor::zeros());
        let t_end = 2.0;
        let h = t_end / steps as f64;
        run(&mut plant, h, steps);
        let s = plant.state();
        // Ixx = Iyy: ṗ = (Iyy − Izz)/Ixx q r = −q r, q̇ = p r, r constant.
        let lambda = (params.izz - params.ixx) / params.ixx * r0;
        let (sl, cl) = (lambda * t_end).sin_cos();
        let p_exact = p0 * cl - q0 * sl;
        let q_exact = p0 * sl + q0 * cl;
        let error = ((s[index::P] - p_exact).powi(2) + (s[index::Q] - q_exact).powi(2)).sqrt();
        let energy =
            |p: f64, q: f64, r: f64| params.ixx * p * p + params.iyy * q * q + params.izz * r * r;
        let momentum = |p: f64, q: f64, r: f64| {
            ((params.ixx * p).powi(2) + (params.iyy * q).powi(2) + (params.izz * r).powi(2)).sqrt()
        };
        let de = (energy(s[index::P], s[index::Q], s[index::R]) - energy(p0, q0, r0)).abs();
        let dh = (momentum(s[index::P], s[index::Q], s[index::R]) - momentum(p0, q0, r0)).abs();
        (error, de, dh)
    }

    #[test]
    fn torque_free_spin_conserves_energy_and_momentum() {
        // 1 ms communication step with 4 ms of spin per rotation step: plenty accurate.
        let (error, de, dh) = spin_error(2000);
        assert!(error < 1e-10, "{error}");
        assert!(de < 1e-12, "energy drift {de}");
        assert!(dh < 1e-12, "momentum drift {dh}");
    }

    #[test]
    fn rk4_order_on_the_plant_is_four() {
        // Steps of 0.1 s and 0.05 s force 100 and 50 internal substeps of ≤ 1 ms… too accurate to
        // see the order; use one communication step per internal step by going below 1 ms.
        let e1 = spin_error(2000).0; // 1 ms
        let e2 = spin_error(4000).0; // 0.5 ms
        let ratio = e1 / e2;
        assert!(
            (ratio - 16.0).abs() < 1.5,
            "error ratio {ratio} ({e1:e} / {e2:e})"
        );
    }

    #[test]
    fn substeps_depend_only_on_the_communication_step() {
        // One 7 ms step and seven 1 ms steps integrate the same substeps.
        let mut x0 = State::zeros();
        x0[index::P] = 0.4;
        x0[index::R] = 1.0;
        let params = PlantParams::default();
        let mut a = Plant::new(params, FaultConfig::default(), x0, 0.0).unwrap();
        let mut b = a.clone();
        a.step(0.0, 7e-3).unwrap();
        run(&mut b, 1e-3, 7);
        assert!((a.state() - b.state()).abs().max() < 1e-15);
    }

    #[test]
    fn virtual_loe_gives_the_physical_fault_sign_and_drops_altitude() {
        let mut faults = FaultConfig::default();
        faults.loe[0] = 0.8;
        faults.loe_t0[0] = 0.5;
        let mut plant = hover_plant(faults);
        let omega = PerRotor::repeat(plant.params().hover_speed() * 1.1);
        plant.set_rotor_commands(&omega);
        run(&mut plant, 1e-3, 499);
        assert_eq!(plant.outputs().fa_true, SVector::<f64, 4>::zeros());
        let climbing = plant.state()[index::VZ];
        assert!(climbing > 0.0);
        run(&mut plant, 1e-3, 600);
        let out = plant.outputs();
        // u_z > 0 (more thrust than weight), so f_a = −w u_z < 0: a loss, not a gain.
        let u_z = (1.21 - 1.0) * plant.params().g; // τz = 1.21 m g
        assert!(
            (out.fa_true[0] + 0.8 * u_z).abs() < 1e-9,
            "{}",
            out.fa_true[0]
        );
    }

    #[test]
    fn dead_rotor_removes_its_thrust_but_not_its_spin() {
        let mut faults = FaultConfig::default();
        faults.rotor_loe[0] = 1.0;
        let mut plant = hover_plant(faults);
        run(&mut plant, 1e-3, 1);
        let out = plant.outputs();
        let p = *plant.params();
        let hover_sq = p.hover_speed().powi(2);
        // Rotor 1 carried τz b Ω², τθ b l Ω² and τψ −d Ω².
        assert!((out.fa_true[0] + p.b * hover_sq / p.m).abs() < 1e-9);
        assert!((out.fa_true[2] + p.b * p.l * hover_sq).abs() < 1e-9);
        assert!((out.fa_true[3] - p.d * hover_sq).abs() < 1e-9);
        assert_eq!(out.omega_d, 0.0, "Ω_d still counts the dead rotor's speed");
        assert_eq!(out.omega_actual[0], p.hover_speed());
    }

    #[test]
    fn commands_are_clamped_and_motor_lag_follows() {
        let params = PlantParams {
            tau_motor: 0.05,
            ..Default::default()
        };
        let mut plant = Plant::new(params, FaultConfig::default(), State::zeros(), 0.0).unwrap();
        plant.set_rotor_commands(&PerRotor::repeat(1e4));
        assert!(plant.rotor_commands().iter().all(|&w| w == 800.0));
        run(&mut plant, 1e-3, 50); // one time constant
        let hover = params.hover_speed();
        let expected = 800.0 + (hover - 800.0) * (-1.0f64).exp();
        let actual = plant.outputs().omega_actual[0];
        assert!((actual - expected).abs() < 1e-6, "{actual} vs {expected}");
    }

    #[test]
    fn measurement_adds_sensor_fault_and_noise() {
        let mut faults = FaultConfig::default();
        faults.sensor_bias[3] = 0.25;
        faults.noise_std[0] = 0.01;
        let mut plant = hover_plant(faults);
        run(&mut plant, 1e-3, 3);
        let out = plant.outputs();
        assert_eq!(out.fs_true[3], 0.25);
        assert!((out.y[3] - out.x_true[3] - 0.25).abs() < 1e-15);
        assert_eq!(out.y[0] - out.x_true[0], faults.noise(3)[0]);
    }

    #[test]
    fn snapshot_restores_bit_identical_continuation() {
        let mut faults = FaultConfig {
            gust_std: [0.3, 0.2, 0.1],
            noise_std: [0.01; STATES],
            ..Default::default()
        };
        faults.loe[1] = 0.5;
        let mut plant = hover_plant(faults);
        plant.set_rotor_commands(&PerRotor::repeat(450.0));
        run(&mut plant, 1e-3, 100);
        let saved = plant.save();
        let mut copy = Plant::restore(&saved).unwrap();
        assert_eq!(copy, plant);
        for k in 100..200 {
            plant.step(k as f64 * 1e-3, 1e-3).unwrap();
            copy.step(k as f64 * 1e-3, 1e-3).unwrap();
        }
        assert_eq!(copy.outputs(), plant.outputs());
        assert!(Plant::restore(&saved[..saved.len() - 1]).is_err());
        let mut bad = saved.clone();
        bad.push(0);
        assert!(Plant::restore(&bad).is_err());
    }

    #[test]
    fn a_snapshot_holding_what_no_step_produces_is_refused() {
        let plant = hover_plant(FaultConfig::default());
        let saved = plant.save();
        // The state follows the parameters, the faults and the seed: 4 + 4 + 12 + 1 + 4·4·8 …
        // find it instead, from the hover command (the motor and the command: 16 values).
        let hover = plant.params().hover_speed().to_le_bytes();
        let at: Vec<usize> = (0..saved.len() - 8)
            .filter(|&i| saved[i..i + 8] == hover)
            .collect();
        assert_eq!(at.len(), 16, "motor and command");
        for (k, bad) in [(0, -1.0), (0, 801.0), (0, f64::NAN), (8, 450.0)] {
            let mut b = saved.clone();
            b[at[k]..at[k] + 8].copy_from_slice(&f64::to_le_bytes(bad));
            assert!(Plant::restore(&b).is_err(), "speed {k} = {bad}");
        }
        let state_at = at[0] - 8 * STATES;
        let mut b = saved.clone();
        b[state_at..state_at + 8].copy_from_slice(&f64::NAN.to_le_bytes());
        assert!(Plant::restore(&b).is_err(), "NaN x");
    }

    #[test]
    fn bad_step_and_initial_state_are_rejected() {
        let mut plant = hover_plant(FaultConfig::default());
        assert_eq!(plant.step(0.0, 0.0), Err(PlantError::Step(0.0)));
        assert!(plant.step(0.0, f64::NAN).is_err());
        let before = plant.clone();
        for h in [1e3, 1e300, f64::MAX] {
            assert_eq!(plant.step(0.0, h), Err(PlantError::StepTooLong(h)));
        }
        assert_eq!(plant, before, "a refused step changes nothing");
        let mut x0 = State::zeros();
        x0[4] = f64::INFINITY;
        let err = Plant::new(PlantParams::default(), FaultConfig::default(), x0, 0.0).unwrap_err();
        assert!(err.to_string().contains("x0[5]"), "{err}");
    }
}
