//! # Plant FMU `octorotor_plant`
//!
//! The octorotor of SPEC §2 (`octorotor::Plant`) as an FMI 2.0 Co-Simulation FMU: rotor speeds
//! in, measurements (with sensor faults and noise) and the true signals out, every physical
//! constant, the initial state and every fault a parameter. This crate is a variable table
//! ([`table`]) and a step function; the mathematics is the `octorotor` crate's.
//!
//! - **Time base**: `fmi2DoStep(t_k, h)` calls `Plant::step(t_k, h)` with the master's
//!   communication point (the layer has checked it against the FMU's own time, SPEC §9), which
//!   is what the native loop does with t_k = k h.
//! - **No direct feed-through**: `Omega[i]` is stored when set and applied at the start of the
//!   next step; the outputs are recomputed after each step only. So the outputs depend on the
//!   state alone (declared `dependencies=""`), even with an ideal motor, whose actual speed is
//!   the held command.
//! - **Parameters** are fixed: set before `fmi2ExitInitializationMode`, validated there by
//!   `PlantParams::validate` and `FaultConfig::validate`; a bad value is `fmi2Error` with a
//!   message naming the variable, and the instance stays in initialization mode. The outputs at
//!   t_0 exist after `fmi2ExitInitializationMode` (and, for inspection, in initialization mode).
//! - **FMUstate**: the stored parameters and inputs, the start time and the plant's own
//!   snapshot (`Plant::save`), so a restored instance continues bit for bit.
//! - No heap allocation in `fmi2DoStep`, `fmi2GetReal` or `fmi2SetReal` (a test counts).

pub mod table;

use fmi_core::state::{Reader, Writer};
use fmi_core::store::Store;
use fmi_core::{
    Causality, CoSimModel, Experiment, InstantiationInfo, Interface, Log, ModelError, ModelInfo,
    StepOutcome,
};
use octorotor::dynamics::State;
use octorotor::geometry::PerRotor;
use octorotor::plant::PlantError;
use octorotor::{FaultConfig, Geometry, Plant, PlantOutputs, PlantParams};

pub use table::vr;

/// The plant FMU instance's model.
pub struct PlantFmu {
    /// Every parameter and input, as set (starting at the table's start values).
    store: Store<{ table::LEN }>,
    /// `startTime` of `fmi2SetupExperiment`: the plant starts there.
    start_time: f64,
    /// The plant, from `fmi2ExitInitializationMode` on.
    plant: Option<Plant>,
    /// The plant's outputs at the current time (valid while `plant` is `Some`).
    outputs: PlantOutputs,
}

impl PlantFmu {
    fn real(&self, vr: u32) -> f64 {
        self.store
            .real(vr)
            .unwrap_or_else(|| panic!("vr {vr} is a stored Real of the table"))
    }

    fn integer(&self, vr: u32) -> i32 {
        self.store
            .integer(vr)
            .unwrap_or_else(|| panic!("vr {vr} is a stored Integer of the table"))
    }

    /// The physical parameters as set.
    pub fn params(&self) -> Result<PlantParams, ModelError> {
        let code = self.integer(vr::GEOMETRY);
        let geometry = Geometry::from_code(code).ok_or_else(|| {
            ModelError::invalid(format!(
                "plant parameter `geometry` = {code} is invalid: 0 = printed, 1 = star45, 2 = coaxial"
            ))
        })?;
        Ok(PlantParams {
            m: self.real(vr::M),
            g: self.real(vr::G),
            ixx: self.real(vr::IXX),
            iyy: self.real(vr::IYY),
            izz: self.real(vr::IZZ),
            jr: self.real(vr::JR),
            b: self.real(vr::B),
            d: self.real(vr::D),
            l: self.real(vr::L),
            omega_max: self.real(vr::OMEGA_MAX),
            tau_motor: self.real(vr::TAU_MOTOR),
            geometry,
        })
    }

    /// The faults and disturbances as set.
    pub fn faults(&self) -> Result<FaultConfig, ModelError> {
        let s = &self.store;
        let seed = self.integer(vr::NOISE_SEED);
        let noise_seed = u64::try_from(seed).map_err(|_| {
            ModelError::invalid(format!(
                "fault parameter `noise_seed` = {seed} is invalid: must be >= 0"
            ))
        })?;
        Ok(FaultConfig {
            loe: s.reals(vr::LOE),
            loe_t0: s.reals(vr::LOE_T0),
            rotor_loe: s.reals(vr::ROTOR_LOE),
            rotor_loe_t0: s.reals(vr::ROTOR_LOE_T0),
            sensor_bias: s.reals(vr::SENSOR_BIAS),
            sensor_sine_amp: s.reals(vr::SENSOR_SINE_AMP),
            sensor_sine_freq: s.reals(vr::SENSOR_SINE_FREQ),
            sensor_drift: s.reals(vr::SENSOR_DRIFT),
            sensor_t0: s.reals(vr::SENSOR_T0),
            noise_std: s.reals(vr::NOISE_STD),
            noise_seed,
            wind: s.reals(vr::WIND),
            gust_std: s.reals(vr::GUST_STD),
            gust_tau: self.real(vr::GUST_TAU),
        })
    }

    /// The initial state `x0[1..12]`.
    pub fn x0(&self) -> State {
        State::from(self.store.reals::<12>(vr::X0))
    }

    /// A plant from the parameters as set, at the start time. Every validation error names the
    /// FMU variable (`m`, `loe[1]`, `x0[5]`, …).
    fn build_plant(&self) -> Result<Plant, ModelError> {
        let plant = Plant::new(self.params()?, self.faults()?, self.x0(), self.start_time)
            .map_err(|e| ModelError::invalid(e.to_string()))?;
        if let Some((name, x)) = non_finite_output(&plant.outputs()) {
            return Err(ModelError::invalid(format!(
                "the initial output `{name}` would be {x}: x0, the sensor faults or the physical \
                 parameters are beyond what f64 represents"
            )));
        }
        Ok(plant)
    }
}

/// The first output that is not finite, by name: a finite state can still give an infinite
/// measurement (y = x + a sensor fault of 1e308) or a NaN fault signal (f_a with m = 1e-300), and
/// an FMU must not adopt such outputs (docs/reliability.md, F4).
fn non_finite_output(o: &PlantOutputs) -> Option<(&'static str, f64)> {
    table::VARIABLES
        .iter()
        .filter(|v| v.causality == Causality::Output)
        .find_map(|v| {
            output(o, v.vr)
                .filter(|x| !x.is_finite())
                .map(|x| (v.name, x))
        })
}

/// The output with value reference `vr`, if it is one.
/// Every Real output is finite (every one is a field of `PlantOutputs`; the table has no locals).
fn finite(o: &PlantOutputs) -> bool {
    [
        o.y.as_slice(),
        o.x_true.as_slice(),
        o.fa_true.as_slice(),
        o.fs_true.as_slice(),
        o.omega_actual.as_slice(),
        &[o.omega_d],
    ]
    .iter()
    .all(|part| part.iter().all(|x| x.is_finite()))
}

#[inline]
fn output(o: &PlantOutputs, vr: u32) -> Option<f64> {
    output_block(o, vr - vr % 100)?
        .get((vr % 100) as usize)
        .copied()
}

/// The outputs of one value-reference group (`100 · group`), as a slice indexed by `vr % 100`.
#[inline]
fn output_block(o: &PlantOutputs, group: u32) -> Option<&[f64]> {
    match group {
        vr::Y => Some(o.y.as_slice()),
        vr::X_TRUE => Some(o.x_true.as_slice()),
        vr::FA_TRUE => Some(o.fa_true.as_slice()),
        vr::FS_TRUE => Some(o.fs_true.as_slice()),
        vr::OMEGA_ACTUAL => Some(o.omega_actual.as_slice()),
        vr::OMEGA_D => Some(std::slice::from_ref(&o.omega_d)),
        _ => None,
    }
}

/// The model information of the modelDescription.xml (both standards).
pub const INFO: ModelInfo = ModelInfo::new("octorotor_plant", "OctorotorPlant")
    .description(
        "Octorotor of (44)-(49) with actuator, rotor and sensor faults, noise, wind and gusts \
             (SPEC §2): rotor speeds in, measurements and the true signals out",
    )
    .author("octoftc")
    .version(env!("CARGO_PKG_VERSION"))
    .default_experiment(0.0, 25.0, 0.001);

impl CoSimModel for PlantFmu {
    fn interface(_: &InstantiationInfo) -> Result<&'static Interface, ModelError> {
        Ok(Interface::compiled(&INFO, &table::VARIABLES)?)
    }

    fn new(_info: &InstantiationInfo, _: &'static Interface) -> Result<Self, ModelError> {
        let params = PlantParams::default();
        let placeholder = Plant::new(params, FaultConfig::default(), State::zeros(), 0.0)
            .map_err(|e| ModelError::fatal(format!("default plant: {e}")))?
            .outputs();
        Ok(PlantFmu {
            store: Store::new(&table::VARIABLES),
            start_time: 0.0,
            plant: None,
            outputs: placeholder,
        })
    }

    #[inline]
    fn get_real(&self, vr: u32) -> Result<f64, ModelError> {
        // Outputs first: they are what a master reads every step.
        if self.plant.is_some()
            && let Some(x) = output(&self.outputs, vr)
        {
            return Ok(x);
        }
        if let Some(x) = self.store.real(vr) {
            return Ok(x);
        }
        let value = match &self.plant {
            Some(_) => None,
            // Initialization mode: the outputs the parameters as set give at t_0.
            None => output(&self.build_plant()?.outputs(), vr),
        };
        value.ok_or_else(|| ModelError::unknown_vr(vr))
    }

    fn get_reals(&self, vrs: &[u32], out: &mut [f64]) -> Result<bool, ModelError> {
        if self.plant.is_none() {
            return Ok(false);
        }
        // Anything but an output (a parameter or the time): the layer reads value by value.
        Ok(fmi_core::blocks::read_blocks(vrs, out, 100, |group| {
            output_block(&self.outputs, group)
        }))
    }

    fn get_real_run(&self, first_vr: u32, out: &mut [f64]) -> Result<bool, ModelError> {
        if self.plant.is_none() {
            return Ok(false);
        }
        Ok(fmi_core::blocks::read_run(first_vr, out, 100, |group| {
            output_block(&self.outputs, group)
        }))
    }

    fn set_real(&mut self, vr: u32, value: f64) -> Result<(), ModelError> {
        if self.store.set_real(vr, value) {
            Ok(())
        } else {
            Err(ModelError::unknown_vr(vr))
        }
    }

    fn set_real_run(&mut self, first_vr: u32, values: &[f64]) -> Result<bool, ModelError> {
        Ok(self.store.set_real_run(first_vr, values))
    }

    fn get_integer(&self, vr: u32) -> Result<i32, ModelError> {
        self.store
            .integer(vr)
            .ok_or_else(|| ModelError::unknown_vr(vr))
    }

    fn set_integer(&mut self, vr: u32, value: i32) -> Result<(), ModelError> {
        if self.store.set_integer(vr, value) {
            Ok(())
        } else {
            Err(ModelError::unknown_vr(vr))
        }
    }

    fn enter_initialization(&mut self, exp: &Experiment, _log: &mut Log) -> Result<(), ModelError> {
        self.start_time = exp.start_time;
        Ok(())
    }

    fn exit_initialization(&mut self, log: &mut Log) -> Result<(), ModelError> {
        let plant = self.build_plant()?;
        self.outputs = plant.outputs();
        log.info(format_args!(
            "plant initialised at t = {}: geometry {}, hover speed {} rad/s",
            self.start_time,
            plant.params().geometry.name(),
            plant.params().hover_speed()
        ));
        self.plant = Some(plant);
        Ok(())
    }

    fn do_step(&mut self, t: f64, h: f64, _log: &mut Log) -> Result<StepOutcome, ModelError> {
        let plant = self
            .plant
            .as_mut()
            .ok_or_else(|| ModelError::failed("the plant is not initialised"))?;
        // Step in place from a checkpoint of what a step changes, so that a failure leaves the
        // instance exactly as it was (copying the whole plant every step cost ~5 % of a
        // closed-loop step: docs/performance.md).
        let before = plant.checkpoint();
        plant.set_rotor_commands(&PerRotor::from(self.store.reals::<8>(vr::OMEGA)));
        let outcome = plant.step(t, h).map_err(|e| match e {
            // The step diverged; rolled back below: fmi2Discard at t (docs/reliability.md, F3).
            PlantError::NonFinite(_) => ModelError::discard(format!(
                "{e}: the inputs and parameters drive the plant beyond what f64 represents"
            )),
            other => ModelError::invalid(other.to_string()),
        });
        let outcome = outcome.and_then(|()| {
            let outputs = plant.outputs();
            // The cheap check every step; the search by name only when it fails (walking the
            // variable table every step cost ~2 000 instructions, docs/performance.md).
            match (!finite(&outputs)).then(|| non_finite_output(&outputs)).flatten() {
                Some((name, x)) => Err(ModelError::discard(format!(
                    "the output `{name}` would be {x} at t = {}: the sensor faults or the state are \
                     beyond what f64 represents",
                    t + h
                ))),
                None => Ok(outputs),
            }
        });
        match outcome {
            Ok(outputs) => {
                self.outputs = outputs;
                Ok(StepOutcome::Complete)
            }
            Err(e) => {
                plant.rollback(&before);
                Err(e)
            }
        }
    }

    fn outputs_finite(&self) -> Option<bool> {
        self.plant.as_ref()?;
        Some(finite(&self.outputs))
    }

    fn save_state(&self, out: &mut Vec<u8>) {
        let mut w = Writer(out);
        self.store.save(&mut w);
        w.f64(self.start_time);
        match &self.plant {
            Some(plant) => w.bool(true).bytes(&plant.save()),
            None => w.bool(false),
        };
    }

    fn restore_state(&mut self, bytes: &[u8]) -> Result<(), ModelError> {
        let bad = |e: String| ModelError::invalid(format!("plant FMU state: {e}"));
        let mut r = Reader::new(bytes);
        let store = self.store.restore(&mut r).map_err(bad)?;
        let start_time = r.f64().map_err(bad)?;
        let plant = if r.bool().map_err(bad)? {
            let snapshot = r.bytes().map_err(bad)?;
            Some(Plant::restore(snapshot).map_err(|e| bad(e.to_string()))?)
        } else {
            None
        };
        r.finish().map_err(bad)?;
        if !start_time.is_finite() {
            return Err(bad(format!("start time {start_time}")));
        }
        // The plant is built from the stored parameters: a re-signed buffer must not pair one
        // set of parameters (what fmi2GetReal shows) with another (what the plant integrates),
        // nor restore outputs a step would refuse (docs/reliability.md, F8).
        let outputs = match &plant {
            Some(p) => {
                let stored = PlantFmu {
                    store: store.clone(),
                    start_time,
                    plant: None,
                    outputs: self.outputs,
                };
                if p.params() != &stored.params()? || p.faults() != &stored.faults()? {
                    return Err(bad(
                        "the plant's parameters differ from the stored parameters".into(),
                    ));
                }
                let outputs = p.outputs();
                if let Some((name, x)) = non_finite_output(&outputs) {
                    return Err(bad(format!("the output `{name}` would be {x}")));
                }
                outputs
            }
            None => self.outputs,
        };
        // Everything parsed: assign.
        self.outputs = outputs;
        self.store = store;
        self.start_time = start_time;
        self.plant = plant;
        Ok(())
    }
}

fmi2::export_fmi2!(PlantFmu);
// The same binary is the FMI 3.0 FMU: all its symbols are fmi3*, none clashes (docs/fmi.md).
fmi3::export_fmi3!(PlantFmu);

#[cfg(test)]
mod tests;
