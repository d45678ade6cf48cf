//! The sampled plant of a system file (SPEC §2's rules for any system): ẋ = A x + f(x, u) +
//! B u + E (f_a) + M ζ with the inputs and ζ held over each communication step, RK4 in
//! ceil(h / 1 ms) substeps; outputs y = [C_c x; C_f x + f_s] on the grid. Each actuator fault
//! channel and each faulty sensor carries an additive fault with its own onset, a step or a
//! sine. Dimensions come from the system; nothing is allocated per step.
// Clippy: the right-hand side indexes several parallel slices by one row index.
#![allow(clippy::needless_range_loop)]

use crate::program::Program;
use crate::rk4::{self, DT_MAX, Stages};
use crate::sparse::Sparse;
use crate::system::System;

/// An additive fault on one channel: 0 before `onset`, then `magnitude` (a step) or
/// `magnitude · sin(2π frequency (t − onset))` (a sine of `frequency` Hz, continuous at its
/// onset).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct FaultSignal {
    pub magnitude: f64,
    pub onset: f64,
    /// Hz; 0 is a step.
    pub frequency: f64,
}

impl FaultSignal {
    pub fn step(magnitude: f64, onset: f64) -> Self {
        Self {
            magnitude,
            onset,
            frequency: 0.0,
        }
    }

    pub fn sine(magnitude: f64, onset: f64, frequency: f64) -> Self {
        Self {
            magnitude,
            onset,
            frequency,
        }
    }

    #[inline]
    pub fn value(&self, t: f64) -> f64 {
        if t < self.onset {
            0.0
        } else if self.frequency == 0.0 {
            self.magnitude
        } else {
            self.magnitude * (std::f64::consts::TAU * self.frequency * (t - self.onset)).sin()
        }
    }

    fn validate(&self, name: &str) -> Result<(), PlantError> {
        for (what, v) in [
            ("magnitude", self.magnitude),
            ("onset", self.onset),
            ("frequency", self.frequency),
        ] {
            if !v.is_finite() || (what == "frequency" && v < 0.0) {
                return Err(PlantError::Parameter {
                    name: format!("{name}.{what}"),
                    value: v,
                    reason: "must be finite (and a frequency >= 0)",
                });
            }
        }
        Ok(())
    }
}

/// What configures a plant beyond its system.
#[derive(Debug, Clone, PartialEq)]
pub struct PlantConfig {
    /// Initial state (n).
    pub x0: Vec<f64>,
    /// One per actuator fault channel.
    pub actuator_faults: Vec<FaultSignal>,
    /// One per faulty sensor.
    pub sensor_faults: Vec<FaultSignal>,
}

impl PlantConfig {
    /// At rest at x0, no faults.
    pub fn fault_free(sys: &System, x0: Vec<f64>) -> Self {
        Self {
            x0,
            actuator_faults: vec![FaultSignal::default(); sys.actuator_channels.len()],
            sensor_faults: vec![FaultSignal::default(); sys.faulty.names.len()],
        }
    }
}

#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PlantError {
    #[error("plant parameter `{name}` = {value} is invalid: {reason}")]
    Parameter {
        name: String,
        value: f64,
        reason: &'static str,
    },
    #[error("plant configuration: `{name}` has {found} entries, expected {expected}")]
    Length {
        name: &'static str,
        found: usize,
        expected: usize,
    },
    #[error("input `{name}` = {value} is not finite")]
    Input { name: String, value: f64 },
    #[error(
        "communication step {0} s is not finite and > 0, or needs more than a million 1 ms substeps"
    )]
    Step(f64),
    #[error("step starts at t = {given} s, but the plant is at t = {at} s")]
    Time { given: f64, at: f64 },
    #[error("the plant state became non-finite at t = {0} s")]
    NonFinite(f64),
}

/// The plant's constant part, shared by [`Plant`] and the closed loop.
#[derive(Debug, Clone, PartialEq)]
struct Model {
    n: usize,
    m: usize,
    a: Sparse,
    b: Sparse,
    e: Sparse,
    md: Sparse,
    c_clean: Sparse,
    c_faulty: Sparse,
    f: Program,
    state_names: Vec<String>,
    input_names: Vec<String>,
    actuator_names: Vec<String>,
    faulty_names: Vec<String>,
}

/// The sampled plant.
#[derive(Debug, Clone, PartialEq)]
pub struct Plant {
    model: Model,
    config: PlantConfig,
    x: Vec<f64>,
    u: Vec<f64>,
    zeta: Vec<f64>,
    y: Vec<f64>,
    time: f64,
    backup: Vec<f64>,
    scratch: Scratch,
    stages: Stages,
}

/// Buffers of the right-hand side, sized once.
#[derive(Debug, Clone, PartialEq)]
struct Scratch {
    vars: Vec<f64>,
    regs: Vec<f64>,
    fx: Vec<f64>,
    fa: Vec<f64>,
}

/// ẋ at (time, s) with the held u and ζ.
#[allow(clippy::too_many_arguments)]
#[inline]
fn derivative(
    md: &Model,
    config: &PlantConfig,
    u: &[f64],
    zeta: &[f64],
    sc: &mut Scratch,
    time: f64,
    s: &[f64],
    ds: &mut [f64],
) {
    let (n, m) = (md.n, md.m);
    sc.vars[..n].copy_from_slice(s);
    sc.vars[n..n + m].copy_from_slice(u);
    md.f.eval(&sc.vars, &mut sc.regs, &mut sc.fx);
    for (k, f) in config.actuator_faults.iter().enumerate() {
        sc.fa[k] = f.value(time);
    }
    for i in 0..n {
        ds[i] = md.a.row_dot(i, s)
            + sc.fx[i]
            + md.b.row_dot(i, u)
            + md.e.row_dot(i, &sc.fa)
            + md.md.row_dot(i, zeta);
    }
}

impl Plant {
    pub fn new(sys: &System, config: PlantConfig) -> Result<Self, PlantError> {
        let (n, m) = (sys.n(), sys.m());
        for (name, found, expected) in [
            ("x0", config.x0.len(), n),
            (
                "actuator_faults",
                config.actuator_faults.len(),
                sys.actuator_channels.len(),
            ),
            (
                "sensor_faults",
                config.sensor_faults.len(),
                sys.faulty.names.len(),
            ),
        ] {
            if found != expected {
                return Err(PlantError::Length {
                    name,
                    found,
                    expected,
                });
            }
        }
        for (i, v) in config.x0.iter().enumerate() {
            if !v.is_finite() {
                return Err(PlantError::Parameter {
                    name: format!("x0.{}", sys.states[i]),
                    value: *v,
                    reason: "must be finite",
                });
            }
        }
        for (f, name) in config.actuator_faults.iter().zip(&sys.actuator_channels) {
            f.validate(&format!("fa.{name}"))?;
        }
        for (f, name) in config.sensor_faults.iter().zip(&sys.faulty.names) {
            f.validate(&format!("fs.{name}"))?;
        }
        let model = Model {
            n,
            m,
            a: Sparse::from_dense(&sys.a),
            b: Sparse::from_dense(&sys.b),
            e: Sparse::from_dense(&sys.e),
            md: Sparse::from_dense(&sys.m),
            c_clean: Sparse::from_dense(&sys.clean.c),
            c_faulty: Sparse::from_dense(&sys.faulty.c),
            f: sys.field.program.clone(),
            state_names: sys.states.clone(),
            input_names: sys.inputs.clone(),
            actuator_names: sys.actuator_channels.clone(),
            faulty_names: sys.faulty.names.clone(),
        };
        let mut plant = Self {
            x: config.x0.clone(),
            u: vec![0.0; m],
            zeta: vec![0.0; sys.m.ncols()],
            y: vec![0.0; sys.clean.names.len() + sys.faulty.names.len()],
            time: 0.0,
            backup: vec![0.0; n],
            scratch: Scratch {
                vars: vec![0.0; n + m],
                regs: vec![0.0; model.f.registers()],
                fx: vec![0.0; n],
                fa: vec![0.0; sys.actuator_channels.len()],
            },
            stages: Stages::new(n),
            config,
            model,
        };
        plant.update_outputs();
        Ok(plant)
    }

    pub fn time(&self) -> f64 {
        self.time
    }

    /// The true state.
    pub fn state(&self) -> &[f64] {
        &self.x
    }

    /// Replaces the true state (a snapshot restored, or a perturbation); the outputs follow.
    pub fn set_state(&mut self, x: &[f64]) -> Result<(), PlantError> {
        if x.len() != self.x.len() {
            return Err(PlantError::Length {
                name: "state",
                found: x.len(),
                expected: self.x.len(),
            });
        }
        if let Some(i) = x.iter().position(|v| !v.is_finite()) {
            return Err(PlantError::Parameter {
                name: format!("x.{}", self.model.state_names[i]),
                value: x[i],
                reason: "must be finite",
            });
        }
        self.x.copy_from_slice(x);
        self.update_outputs();
        Ok(())
    }

    /// Moves the plant's clock to `t` (a start time other than 0, or a snapshot restored);
    /// the outputs follow (the sensor faults depend on the time).
    pub fn set_time(&mut self, t: f64) -> Result<(), PlantError> {
        if !t.is_finite() {
            return Err(PlantError::Parameter {
                name: "time".into(),
                value: t,
                reason: "must be finite",
            });
        }
        self.time = t;
        self.update_outputs();
        Ok(())
    }

    /// The measurements: the clean sensors, then the faulty ones (with their faults).
    pub fn outputs(&self) -> &[f64] {
        &self.y
    }

    pub fn inputs(&self) -> &[f64] {
        &self.u
    }

    pub fn config(&self) -> &PlantConfig {
        &self.config
    }

    /// The true actuator faults at t.
    pub fn actuator_fault(&self, k: usize, t: f64) -> f64 {
        self.config.actuator_faults[k].value(t)
    }

    /// The true sensor faults at t.
    pub fn sensor_fault(&self, k: usize, t: f64) -> f64 {
        self.config.sensor_faults[k].value(t)
    }

    /// Sets the inputs held over the next step.
    pub fn set_inputs(&mut self, u: &[f64]) -> Result<(), PlantError> {
        if u.len() != self.model.m {
            return Err(PlantError::Length {
                name: "inputs",
                found: u.len(),
                expected: self.model.m,
            });
        }
        if let Some(i) = u.iter().position(|v| !v.is_finite()) {
            return Err(PlantError::Input {
                name: self.model.input_names[i].clone(),
                value: u[i],
            });
        }
        self.u.copy_from_slice(u);
        Ok(())
    }

    /// Sets the disturbance ζ held over the next step (M's columns).
    pub fn set_disturbance(&mut self, zeta: &[f64]) -> Result<(), PlantError> {
        if zeta.len() != self.zeta.len() {
            return Err(PlantError::Length {
                name: "disturbance",
                found: zeta.len(),
                expected: self.zeta.len(),
            });
        }
        if let Some(i) = zeta.iter().position(|v| !v.is_finite()) {
            return Err(PlantError::Input {
                name: format!("disturbance {}", i + 1),
                value: zeta[i],
            });
        }
        self.zeta.copy_from_slice(zeta);
        Ok(())
    }

    fn update_outputs(&mut self) {
        let pc = self.model.c_clean.rows();
        for i in 0..pc {
            self.y[i] = self.model.c_clean.row_dot(i, &self.x);
        }
        for k in 0..self.model.c_faulty.rows() {
            self.y[pc + k] = self.model.c_faulty.row_dot(k, &self.x)
                + self.config.sensor_faults[k].value(self.time);
        }
    }

    /// One communication step [t, t + h] with the inputs held. On error nothing changes.
    pub fn step(&mut self, t: f64, h: f64) -> Result<(), PlantError> {
        if (t - self.time).abs() > 1e-9 * self.time.abs().max(1.0) {
            return Err(PlantError::Time {
                given: t,
                at: self.time,
            });
        }
        let substeps = rk4::substeps(h, DT_MAX).ok_or(PlantError::Step(h))?;
        let dt = h / substeps as f64;
        self.backup.copy_from_slice(&self.x);
        for j in 0..substeps {
            let start = t + j as f64 * dt;
            let (model, config, u, zeta, scratch) = (
                &self.model,
                &self.config,
                &self.u,
                &self.zeta,
                &mut self.scratch,
            );
            self.stages.step(
                |time, s, ds| derivative(model, config, u, zeta, scratch, time, s, ds),
                start,
                &mut self.x,
                dt,
            );
        }
        if !self.x.iter().all(|v| v.is_finite()) {
            self.x.copy_from_slice(&self.backup);
            return Err(PlantError::NonFinite(t + h));
        }
        self.time = t + h;
        self.update_outputs();
        Ok(())
    }

    pub fn state_names(&self) -> &[String] {
        &self.model.state_names
    }

    pub fn actuator_names(&self) -> &[String] {
        &self.model.actuator_names
    }

    pub fn faulty_names(&self) -> &[String] {
        &self.model.faulty_names
    }
}
