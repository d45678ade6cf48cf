//! # Plant FMU `octorotor_plant`
//!
//! The octorotor of SPEC §2 (`octorotor::Plant`) as an FMI 2.0 and FMI 3.0 Co-Simulation FMU
//! (one binary exports both): rotor speeds in, measurements (with sensor faults and noise) and
//! the true signals out, every physical constant, the initial state and every fault a
//! parameter. This crate is a step function on the interface `fmu_interface::plant` describes
//! (its table, re-exported as [`table`]); the mathematics is the `octorotor` crate's.
//!
//! - **Time base**: `fmi2DoStep(t_k, h)` (`fmi3DoStep`) calls `Plant::step(t_k, h)` with the master's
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

use fmi_core::state::{Reader, Writer};
use fmi_core::store::Store;
use fmi_core::{
    Causality, CoSimModel, Experiment, InstantiationInfo, Interface, Log, ModelError, StepOutcome,
};
use fmu_interface::plant::{output, output_block};
use octorotor::dynamics::State;
use octorotor::geometry::PerRotor;
use octorotor::plant::PlantError;
use octorotor::{FaultConfig, Plant, PlantOutputs, PlantParams};

/// The FMU's variable table and value references (`fmu_interface::plant`).
pub use fmu_interface::plant as table;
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
    /// The physical parameters as set.
    pub fn params(&self) -> Result<PlantParams, ModelError> {
        table::read_params(&self.store)
    }

    /// The faults and disturbances as set.
    pub fn faults(&self) -> Result<FaultConfig, ModelError> {
        table::read_faults(&self.store)
    }

    /// The initial state `x0[1..12]`.
    pub fn x0(&self) -> State {
        table::read_x0(&self.store)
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

impl CoSimModel for PlantFmu {
    fn interface(_: &InstantiationInfo) -> Result<&'static Interface, ModelError> {
        Ok(Interface::compiled(&table::INFO, &table::VARIABLES)?)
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
        self.store.put_real(vr, value)
    }

    fn set_real_run(&mut self, first_vr: u32, values: &[f64]) -> Result<bool, ModelError> {
        Ok(self.store.set_real_run(first_vr, values))
    }

    fn get_integer(&self, vr: u32) -> Result<i32, ModelError> {
        self.store.get_integer(vr)
    }

    fn set_integer(&mut self, vr: u32, value: i32) -> Result<(), ModelError> {
        self.store.put_integer(vr, value)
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
            match (!outputs.is_finite()).then(|| non_finite_output(&outputs)).flatten() {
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
        Some(self.outputs.is_finite())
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
