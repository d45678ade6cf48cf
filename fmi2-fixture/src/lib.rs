//! Test FMU for the `fmi2` layer: a damped spring–mass, `m ẍ = F − k x − c ẋ`, integrated by
//! RK4 with `substeps` fixed substeps per communication step, the force `F` held (zero-order
//! hold). It exercises every variable type and causality the layer supports, and has a
//! `fault_mode` parameter that makes `do_step` misbehave on purpose:
//!
//! | fault_mode | do_step |
//! |---|---|
//! | 0 | normal |
//! | 1 | panics (the layer must return fmi2Fatal) |
//! | 2 | produces a NaN state (fmi2Fatal) |
//! | 3 | returns a model failure (fmi2Error, instance → error) |
//! | 4 | computes half the step and asks to terminate (fmi2Discard) |

use fmi_core::state::{Reader, Writer};
use fmi_core::{
    CoSimModel, Experiment, InstantiationInfo, Interface, Log, ModelError, ModelInfo, StepOutcome,
    Variability, Variable,
};
use std::fmt::Write as _;

pub mod vr {
    pub const TIME: u32 = 0;
    pub const M: u32 = 1;
    pub const K: u32 = 2;
    pub const C: u32 = 3;
    pub const X0: u32 = 4;
    pub const V0: u32 = 5;
    pub const F: u32 = 6;
    pub const X: u32 = 7;
    pub const V: u32 = 8;
    pub const A: u32 = 9;
    pub const OMEGA_N: u32 = 10;
    pub const ENERGY: u32 = 11;
    pub const SUBSTEPS: u32 = 12;
    pub const STEPS: u32 = 13;
    pub const MOVING: u32 = 14;
    pub const LABEL: u32 = 15;
    pub const STATUS: u32 = 16;
    pub const FAULT_MODE: u32 = 17;
    pub const ENABLED: u32 = 18;
}

const MOVING_THRESHOLD: f64 = 1e-6;

pub struct SpringMass {
    m: f64,
    k: f64,
    c: f64,
    x0: f64,
    v0: f64,
    f: f64,
    x: f64,
    v: f64,
    substeps: i32,
    steps: i32,
    fault_mode: i32,
    enabled: bool,
    initialized: bool,
    label: String,
    status: String,
}

impl SpringMass {
    fn pos(&self) -> f64 {
        if self.initialized { self.x } else { self.x0 }
    }
    fn vel(&self) -> f64 {
        if self.initialized { self.v } else { self.v0 }
    }
    fn force(&self) -> f64 {
        if self.enabled { self.f } else { 0.0 }
    }
    fn accel(&self, x: f64, v: f64) -> f64 {
        (self.force() - self.k * x - self.c * v) / self.m
    }
    fn update_status(&mut self) {
        self.status.clear();
        let _ = write!(self.status, "{}: {} steps", self.label, self.steps);
    }
    fn rk4(&mut self, h: f64) {
        let n = self.substeps.max(1);
        let dt = h / n as f64;
        for _ in 0..n {
            let (x, v) = (self.x, self.v);
            let k1 = (v, self.accel(x, v));
            let k2 = (
                v + 0.5 * dt * k1.1,
                self.accel(x + 0.5 * dt * k1.0, v + 0.5 * dt * k1.1),
            );
            let k3 = (
                v + 0.5 * dt * k2.1,
                self.accel(x + 0.5 * dt * k2.0, v + 0.5 * dt * k2.1),
            );
            let k4 = (v + dt * k3.1, self.accel(x + dt * k3.0, v + dt * k3.1));
            self.x = x + dt / 6.0 * (k1.0 + 2.0 * k2.0 + 2.0 * k3.0 + k4.0);
            self.v = v + dt / 6.0 * (k1.1 + 2.0 * k2.1 + 2.0 * k3.1 + k4.1);
        }
    }
}

/// The model information of the modelDescription.xml.
pub const INFO: ModelInfo = ModelInfo::new("fmi2_fixture", "SpringMass")
    .description("Damped spring-mass test model of the fmi2 layer")
    .version("0.1.0")
    .default_experiment(0.0, 10.0, 0.001);

/// The variable table, sorted by value reference.
pub static VARIABLES: [Variable; 19] = [
    Variable::real("time", vr::TIME)
        .independent()
        .unit("s")
        .describe("Simulation time"),
    Variable::real("m", vr::M)
        .parameter(1.0)
        .unit("kg")
        .min(1e-6)
        .describe("Mass"),
    Variable::real("k", vr::K)
        .parameter(10.0)
        .tunable()
        .unit("N/m")
        .min(0.0)
        .describe("Spring stiffness"),
    Variable::real("c", vr::C)
        .parameter(0.5)
        .tunable()
        .unit("N.s/m")
        .min(0.0)
        .describe("Damping coefficient"),
    Variable::real("x0", vr::X0)
        .parameter(0.1)
        .unit("m")
        .describe("Initial position"),
    Variable::real("v0", vr::V0)
        .parameter(0.0)
        .unit("m/s")
        .describe("Initial velocity"),
    Variable::real("F", vr::F)
        .input(0.0)
        .unit("N")
        .describe("External force, held over each communication step"),
    Variable::real("x", vr::X)
        .output()
        .unit("m")
        .describe("Position")
        .depends_on(&[])
        .initial_depends_on(&[vr::X0]),
    Variable::real("v", vr::V)
        .output()
        .unit("m/s")
        .describe("Velocity")
        .depends_on(&[])
        .initial_depends_on(&[vr::V0]),
    Variable::real("a", vr::A)
        .output()
        .unit("m/s2")
        .describe("Acceleration (direct feed-through of F)")
        .depends_on(&[vr::F])
        .initial_depends_on(&[vr::M, vr::K, vr::C, vr::X0, vr::V0, vr::F]),
    Variable::real("omega_n", vr::OMEGA_N)
        .calculated_parameter()
        .unit("rad/s")
        .describe("Undamped natural frequency sqrt(k/m)")
        .initial_depends_on(&[vr::M, vr::K]),
    Variable::real("energy", vr::ENERGY)
        .unit("J")
        .describe("Kinetic plus spring energy"),
    Variable::integer("substeps", vr::SUBSTEPS)
        .parameter(10.0)
        .min(1.0)
        .max(1000.0)
        .describe("RK4 substeps per communication step"),
    Variable::integer("steps", vr::STEPS)
        .output()
        .describe("Completed communication steps")
        .depends_on(&[])
        .initial_depends_on(&[]),
    Variable::boolean("moving", vr::MOVING)
        .output()
        .describe("|v| > 1e-6 m/s")
        .depends_on(&[])
        .initial_depends_on(&[vr::V0]),
    Variable::string("label", vr::LABEL)
        .parameter_str("spring")
        .describe("Free text shown in status (1 to 64 bytes)"),
    Variable::string("status", vr::STATUS)
        .output()
        .describe("\"<label>: <steps> steps\"")
        .depends_on(&[])
        .initial_depends_on(&[vr::LABEL]),
    Variable::integer("fault_mode", vr::FAULT_MODE)
        .parameter(0.0)
        .variability(Variability::Tunable)
        .min(0.0)
        .max(4.0)
        .describe("Test hook: 1 panic, 2 NaN state, 3 model error, 4 discard/terminate"),
    Variable::boolean("enabled", vr::ENABLED)
        .parameter(1.0)
        .tunable()
        .describe("Apply the force input F"),
];

impl CoSimModel for SpringMass {
    fn interface(_: &InstantiationInfo) -> Result<&'static Interface, ModelError> {
        Ok(Interface::compiled(&INFO, &VARIABLES)?)
    }

    fn new(_info: &InstantiationInfo, _: &'static Interface) -> Result<Self, ModelError> {
        let mut s = SpringMass {
            m: 1.0,
            k: 10.0,
            c: 0.5,
            x0: 0.1,
            v0: 0.0,
            f: 0.0,
            x: 0.1,
            v: 0.0,
            substeps: 10,
            steps: 0,
            fault_mode: 0,
            enabled: true,
            initialized: false,
            label: "spring".into(),
            status: String::with_capacity(96),
        };
        s.update_status();
        Ok(s)
    }

    fn get_real(&self, r: u32) -> Result<f64, ModelError> {
        Ok(match r {
            vr::M => self.m,
            vr::K => self.k,
            vr::C => self.c,
            vr::X0 => self.x0,
            vr::V0 => self.v0,
            vr::F => self.f,
            vr::X => self.pos(),
            vr::V => self.vel(),
            vr::A => self.accel(self.pos(), self.vel()),
            vr::OMEGA_N => (self.k / self.m).sqrt(),
            vr::ENERGY => {
                let (x, v) = (self.pos(), self.vel());
                0.5 * self.m * v * v + 0.5 * self.k * x * x
            }
            _ => return Err(ModelError::unknown_vr(r)),
        })
    }

    fn set_real(&mut self, r: u32, value: f64) -> Result<(), ModelError> {
        match r {
            vr::M => self.m = value,
            vr::K => self.k = value,
            vr::C => self.c = value,
            vr::X0 => self.x0 = value,
            vr::V0 => self.v0 = value,
            vr::F => self.f = value,
            _ => return Err(ModelError::unknown_vr(r)),
        }
        Ok(())
    }

    fn get_integer(&self, r: u32) -> Result<i32, ModelError> {
        match r {
            vr::SUBSTEPS => Ok(self.substeps),
            vr::STEPS => Ok(self.steps),
            vr::FAULT_MODE => Ok(self.fault_mode),
            _ => Err(ModelError::unknown_vr(r)),
        }
    }

    fn set_integer(&mut self, r: u32, value: i32) -> Result<(), ModelError> {
        match r {
            vr::SUBSTEPS => self.substeps = value,
            vr::FAULT_MODE => self.fault_mode = value,
            _ => return Err(ModelError::unknown_vr(r)),
        }
        Ok(())
    }

    fn get_boolean(&self, r: u32) -> Result<bool, ModelError> {
        match r {
            vr::MOVING => Ok(self.vel().abs() > MOVING_THRESHOLD),
            vr::ENABLED => Ok(self.enabled),
            _ => Err(ModelError::unknown_vr(r)),
        }
    }

    fn set_boolean(&mut self, r: u32, value: bool) -> Result<(), ModelError> {
        match r {
            vr::ENABLED => self.enabled = value,
            _ => return Err(ModelError::unknown_vr(r)),
        }
        Ok(())
    }

    fn get_string(&self, r: u32) -> Result<&str, ModelError> {
        match r {
            vr::LABEL => Ok(&self.label),
            vr::STATUS => Ok(&self.status),
            _ => Err(ModelError::unknown_vr(r)),
        }
    }

    fn validate_string(&self, _r: u32, value: &str) -> Result<(), ModelError> {
        if value.is_empty() || value.len() > 64 {
            return Err(ModelError::invalid(format!(
                "label must be 1 to 64 bytes, got {}",
                value.len()
            )));
        }
        Ok(())
    }

    fn set_string(&mut self, r: u32, value: &str) -> Result<(), ModelError> {
        match r {
            vr::LABEL => {
                self.label.clear();
                self.label.push_str(value);
                self.update_status();
                Ok(())
            }
            _ => Err(ModelError::unknown_vr(r)),
        }
    }

    fn enter_initialization(&mut self, exp: &Experiment, log: &mut Log) -> Result<(), ModelError> {
        log.info(format_args!(
            "initialization from t = {} (stop {:?})",
            exp.start_time, exp.stop_time
        ));
        Ok(())
    }

    fn exit_initialization(&mut self, log: &mut Log) -> Result<(), ModelError> {
        self.x = self.x0;
        self.v = self.v0;
        self.initialized = true;
        self.update_status();
        log.info(format_args!(
            "initialized: x = {}, v = {}, omega_n = {} rad/s",
            self.x,
            self.v,
            (self.k / self.m).sqrt()
        ));
        Ok(())
    }

    fn do_step(&mut self, t: f64, h: f64, _log: &mut Log) -> Result<StepOutcome, ModelError> {
        match self.fault_mode {
            1 => panic!("fault_mode = 1: deliberate panic in do_step at t = {t}"),
            2 => {
                self.x = f64::NAN;
                return Ok(StepOutcome::Complete);
            }
            3 => {
                return Err(ModelError::failed(
                    "fault_mode = 3: deliberate model failure",
                ));
            }
            4 => {
                self.rk4(0.5 * h);
                self.steps += 1;
                self.update_status();
                return Ok(StepOutcome::Discard {
                    reached: t + 0.5 * h,
                    terminate: true,
                });
            }
            _ => {}
        }
        self.rk4(h);
        self.steps += 1;
        self.update_status();
        Ok(StepOutcome::Complete)
    }

    fn save_state(&self, out: &mut Vec<u8>) {
        Writer(out)
            .f64s(&[
                self.m, self.k, self.c, self.x0, self.v0, self.f, self.x, self.v,
            ])
            .i32(self.substeps)
            .i32(self.steps)
            .i32(self.fault_mode)
            .bool(self.enabled)
            .bool(self.initialized)
            .str(&self.label);
    }

    fn restore_state(&mut self, bytes: &[u8]) -> Result<(), ModelError> {
        let bad = |e: String| ModelError::invalid(format!("spring-mass state: {e}"));
        let mut r = Reader::new(bytes);
        let mut f = [0.0; 8];
        for x in &mut f {
            *x = r.f64().map_err(bad)?;
        }
        let substeps = r.i32().map_err(bad)?;
        let steps = r.i32().map_err(bad)?;
        let fault_mode = r.i32().map_err(bad)?;
        let enabled = r.bool().map_err(bad)?;
        let initialized = r.bool().map_err(bad)?;
        let label = r.str().map_err(bad)?;
        r.finish().map_err(bad)?;
        // Everything parsed: assign.
        [
            self.m, self.k, self.c, self.x0, self.v0, self.f, self.x, self.v,
        ] = f;
        self.substeps = substeps;
        self.steps = steps;
        self.fault_mode = fault_mode;
        self.enabled = enabled;
        self.initialized = initialized;
        self.label.clear();
        self.label.push_str(label);
        self.update_status();
        Ok(())
    }
}

fmi2::export_fmi2!(SpringMass);

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn model_description_matches_table() {
        let xml = fmi2::model_description::<SpringMass>().unwrap();
        assert!(xml.contains("modelIdentifier=\"fmi2_fixture\""));
        assert!(xml.contains(&fmi2::guid::<SpringMass>()));
        for v in &VARIABLES {
            assert!(xml.contains(&format!("name=\"{}\"", v.name)), "{}", v.name);
        }
    }

    #[test]
    fn free_oscillation_matches_the_analytic_solution() {
        let info = InstantiationInfo {
            instance_name: "t".into(),
            resource_location: None,
            resource_dir: None,
            visible: false,
        };
        let mut m = SpringMass::new(&info, fmi_core::interface::<SpringMass>().unwrap()).unwrap();
        m.c = 0.0;
        let mut log = Log::silent();
        m.exit_initialization(&mut log).unwrap();
        let h = 0.01;
        for i in 0..100 {
            m.do_step(i as f64 * h, h, &mut log).unwrap();
        }
        let w = (m.k / m.m).sqrt();
        assert!((m.x - 0.1 * w.cos()).abs() < 1e-9, "x = {}", m.x);
    }
}
