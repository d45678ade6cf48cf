//! The plant FMU of a system: `lipsys::plant::Plant` behind the table of
//! [`crate::layout::plant_interface`], with the octorotor plant FMU's step rules (SPEC §9): the
//! inputs stored when set and applied over the next step, the outputs recomputed after each
//! step only (no direct feed-through), parameters validated at ExitInitializationMode with the
//! variable named, a failed step leaving the instance as it was.

use std::sync::Arc;

use fmi_core::state::{Reader, Writer};
use fmi_core::{CoSimModel, InstantiationInfo, Interface, Log, ModelError, StepOutcome};
use lipsys::plant::{FaultSignal, Plant, PlantConfig, PlantError};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal};

use crate::definition::{self, PlantDefinition};
use crate::layout::{PlantGroup as G, decode, plant_misc};
use crate::values::Values;

/// Key of the measurement-noise stream derived from `noise_seed`.
const NOISE_KEY: u64 = 0x6e6f_6973_655f_6b65; // "noise_ke"

pub struct PlantModel {
    def: Arc<PlantDefinition>,
    values: Values,
    start_time: f64,
    plant: Option<Plant>,
    /// The outputs: the plant's sensors with noise, at the current time.
    readings: Vec<f64>,
    /// Output samples taken since the start: indexes the noise stream.
    sample: u64,
    /// The state at the start of the step in progress (no allocation per step).
    backup: Vec<f64>,
}

impl PlantModel {
    fn vr(&self, group: G, index: usize) -> u32 {
        group as u32 * self.def.stride + index as u32
    }

    fn group(&self, group: G, len: usize) -> &[f64] {
        self.values.reals(self.vr(group, 0), len)
    }

    fn faults(&self, magnitude: G, onset: G, frequency: Option<G>, n: usize) -> Vec<FaultSignal> {
        let (a, t0) = (self.group(magnitude, n), self.group(onset, n));
        let hz = frequency.map(|f| self.group(f, n));
        (0..n)
            .map(|k| FaultSignal {
                magnitude: a[k],
                onset: t0[k],
                frequency: hz.map_or(0.0, |hz| hz[k]),
            })
            .collect()
    }

    /// The plant the parameters as set give, at the start time.
    fn build_plant(&self) -> Result<Plant, ModelError> {
        let sys = &self.def.system;
        let config = PlantConfig {
            x0: self.group(G::InitialState, sys.n()).to_vec(),
            actuator_faults: self.faults(
                G::ActuatorFault,
                G::ActuatorOnset,
                None,
                sys.actuator_channels.len(),
            ),
            sensor_faults: self.faults(
                G::SensorFault,
                G::SensorOnset,
                Some(G::SensorFrequency),
                sys.faulty.names.len(),
            ),
        };
        let mut plant = Plant::new(sys, config).map_err(|e| ModelError::invalid(e.to_string()))?;
        plant
            .set_time(self.start_time)
            .map_err(|e| ModelError::invalid(e.to_string()))?;
        Ok(plant)
    }

    fn noise_seed(&self) -> u64 {
        let vr = self.vr(G::Misc, plant_misc::NOISE_SEED as usize);
        self.values.integer(vr).unwrap_or(1) as u32 as u64
    }

    /// `readings` = the plant's outputs plus the noise of sample `sample`; `false` (and
    /// `readings` unchanged) when one would not be finite.
    fn readings_of(&self, plant: &Plant, sample: u64, out: &mut [f64]) -> Result<(), ModelError> {
        let y = plant.outputs();
        out.copy_from_slice(y);
        let std = self.group(G::Noise, y.len());
        if std.iter().any(|&s| s > 0.0) {
            let mut rng = ChaCha8Rng::seed_from_u64(self.noise_seed() ^ NOISE_KEY);
            rng.set_stream(sample);
            for (o, s) in out.iter_mut().zip(std) {
                let n: f64 = StandardNormal.sample(&mut rng);
                *o += s * n;
            }
        }
        match out.iter().position(|v| !v.is_finite()) {
            None => Ok(()),
            Some(i) => Err(ModelError::discard(format!(
                "the output `{}` would be {} at t = {}: the sensor faults or the state are beyond \
                 what f64 represents",
                self.def.system.sensor_names()[i],
                out[i],
                plant.time()
            ))),
        }
    }

    fn output(&self, plant: &Plant, readings: &[f64], vr: u32) -> Option<f64> {
        let (group, i) = decode(vr, self.def.stride);
        if group == G::Sensor as u32 {
            readings.get(i).copied()
        } else if group == G::State as u32 {
            plant.state().get(i).copied()
        } else {
            None
        }
    }
}

impl CoSimModel for PlantModel {
    fn interface(info: &InstantiationInfo) -> Result<&'static Interface, ModelError> {
        Ok(definition::plant(info)?.interface)
    }

    fn new(info: &InstantiationInfo, interface: &'static Interface) -> Result<Self, ModelError> {
        let def = definition::plant(info)?;
        if !core::ptr::eq(def.interface, interface) {
            return Err(ModelError::invalid(
                "resources/system.toml changed while the FMU was being instantiated",
            ));
        }
        let p = def.system.sensor_names().len();
        Ok(PlantModel {
            values: Values::new(interface),
            start_time: 0.0,
            plant: None,
            readings: vec![0.0; p],
            sample: 0,
            backup: vec![0.0; def.system.n()],
            def,
        })
    }

    fn get_real(&self, vr: u32) -> Result<f64, ModelError> {
        if let Some(plant) = &self.plant
            && let Some(x) = self.output(plant, &self.readings, vr)
        {
            return Ok(x);
        }
        if let Some(x) = self.values.real(vr) {
            return Ok(x);
        }
        if self.plant.is_none() {
            // Initialization mode: the outputs the parameters as set give at t_0.
            let plant = self.build_plant()?;
            let mut readings = vec![0.0; self.readings.len()];
            self.readings_of(&plant, 0, &mut readings)
                .map_err(|e| ModelError::invalid(e.message))?;
            if let Some(x) = self.output(&plant, &readings, vr) {
                return Ok(x);
            }
        }
        Err(ModelError::unknown_vr(vr))
    }

    fn set_real(&mut self, vr: u32, value: f64) -> Result<(), ModelError> {
        self.values.put_real(vr, value)
    }

    fn get_integer(&self, vr: u32) -> Result<i32, ModelError> {
        self.values.integer(vr)
    }

    fn set_integer(&mut self, vr: u32, value: i32) -> Result<(), ModelError> {
        self.values.put_integer(vr, value)
    }

    fn get_string(&self, vr: u32) -> Result<&str, ModelError> {
        if vr == self.vr(G::Misc, plant_misc::SYSTEM_HASH as usize) {
            Ok(&self.def.system.hash)
        } else {
            Err(ModelError::unknown_vr(vr))
        }
    }

    fn enter_initialization(
        &mut self,
        exp: &fmi_core::Experiment,
        _log: &mut Log,
    ) -> Result<(), ModelError> {
        self.start_time = exp.start_time;
        Ok(())
    }

    fn exit_initialization(&mut self, log: &mut Log) -> Result<(), ModelError> {
        let plant = self.build_plant()?;
        let mut readings = vec![0.0; self.readings.len()];
        self.readings_of(&plant, 0, &mut readings)
            .map_err(|e| ModelError::invalid(e.message))?;
        log.info(format_args!(
            "plant of the system `{}` ({}) initialised at t = {}",
            self.def.system.name, self.def.system.hash, self.start_time
        ));
        self.readings = readings;
        self.sample = 0;
        self.plant = Some(plant);
        Ok(())
    }

    fn do_step(&mut self, t: f64, h: f64, _log: &mut Log) -> Result<StepOutcome, ModelError> {
        let sys = &self.def.system;
        let (m, d) = (sys.m(), sys.disturbances.len());
        let mut plant = self
            .plant
            .take()
            .ok_or_else(|| ModelError::failed("the plant is not initialised"))?;
        self.backup.copy_from_slice(plant.state());
        let before_t = plant.time();
        let inputs = self.values.reals(self.vr(G::Input, 0), m);
        let zeta = self.values.reals(self.vr(G::Disturbance, 0), d);
        let result = plant
            .set_inputs(inputs)
            .and_then(|()| plant.set_disturbance(zeta))
            .and_then(|()| plant.step(t, h))
            .map_err(|e| match e {
                PlantError::NonFinite(_) => ModelError::discard(format!(
                    "{e}: the inputs and parameters drive the plant beyond what f64 represents"
                )),
                other => ModelError::invalid(other.to_string()),
            });
        let mut readings = std::mem::take(&mut self.readings);
        let result = result.and_then(|()| self.readings_of(&plant, self.sample + 1, &mut readings));
        match result {
            Ok(()) => {
                self.sample += 1;
                self.readings = readings;
                self.plant = Some(plant);
                Ok(StepOutcome::Complete)
            }
            Err(e) => {
                // Back to the step's start (Plant::step leaves the state on its own errors;
                // a non-finite reading is refused after the state moved).
                plant
                    .set_state(&self.backup)
                    .and_then(|()| plant.set_time(before_t))
                    .map_err(|e| ModelError::failed(e.to_string()))?;
                let _ = self.readings_of(&plant, self.sample, &mut readings);
                self.readings = readings;
                self.plant = Some(plant);
                Err(e)
            }
        }
    }

    fn save_state(&self, out: &mut Vec<u8>) {
        let mut w = Writer(out);
        self.values.save(&mut w);
        w.f64(self.start_time);
        match &self.plant {
            Some(p) => {
                w.bool(true).f64(p.time()).f64s(p.state()).u64(self.sample);
            }
            None => {
                w.bool(false);
            }
        }
    }

    fn restore_state(&mut self, bytes: &[u8]) -> Result<(), ModelError> {
        let bad = |e: String| ModelError::invalid(format!("plant FMU state: {e}"));
        let mut r = Reader::new(bytes);
        let values = self.values.restore(&mut r).map_err(bad)?;
        let start_time = r.f64().map_err(bad)?;
        let snapshot = if r.bool().map_err(bad)? {
            let time = r.f64().map_err(bad)?;
            let mut x = vec![0.0; self.def.system.n()];
            for v in &mut x {
                *v = r.f64().map_err(bad)?;
            }
            Some((time, x, r.u64().map_err(bad)?))
        } else {
            None
        };
        r.finish().map_err(bad)?;
        if !start_time.is_finite() {
            return Err(bad(format!("start time {start_time}")));
        }
        // The plant is rebuilt from the stored parameters, so what the getters show is what
        // it integrates (docs/reliability.md, F8).
        let mut restored = PlantModel {
            def: self.def.clone(),
            values,
            start_time,
            plant: None,
            readings: vec![0.0; self.readings.len()],
            sample: 0,
            backup: self.backup.clone(),
        };
        if let Some((time, x, sample)) = snapshot {
            let mut plant = restored.build_plant().map_err(|e| bad(e.message.into()))?;
            plant
                .set_state(&x)
                .and_then(|()| plant.set_time(time))
                .map_err(|e| bad(e.to_string()))?;
            let mut readings = vec![0.0; self.readings.len()];
            restored
                .readings_of(&plant, sample, &mut readings)
                .map_err(|e| bad(e.message.into()))?;
            restored.readings = readings;
            restored.sample = sample;
            restored.plant = Some(plant);
        }
        *self = restored;
        Ok(())
    }
}
