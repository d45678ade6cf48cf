//! What one run is: scenario, controller, the plant's faults, parameter overrides, the gains
//! file and the time grid — and the FMU parameter values that follow from it (through
//! `sim::fmu_names`, the one mapping of a plant configuration to the FMU's names).

use std::path::PathBuf;

use anyhow::{Result, bail};
use octorotor::dynamics::State;
use octorotor::{FaultConfig, PlantParams};
use sim::Scenario;
use sim::fmu_names::{self, ParameterValue};

/// A value for an FMU variable, with its FMI type (what the importers set).
pub use fmi_import::Value;

/// A plant parameter's value as the importers set it.
fn value(v: ParameterValue) -> Value {
    match v {
        ParameterValue::Real(x) => Value::Real(x),
        ParameterValue::Integer(i) => Value::Integer(i),
    }
}

/// A controller of the study: a variant of `ftc`'s one table of controllers (a kind, and
/// whether the proposed law's sliding term is on: `proposed-nosmc` measures what it
/// contributes). `ControllerChoice::STUDY` is what `paper` compares.
pub type ControllerChoice = ftc::Variant;

/// One closed-loop run through the FMUs.
#[derive(Debug, Clone, PartialEq)]
pub struct RunSpec {
    pub scenario: Scenario,
    pub controller: ControllerChoice,
    /// The plant's faults: the scenario's, unless a sweep changed them.
    pub faults: FaultConfig,
    /// Onset of the faults for the metrics' settle times (the scenario's unless swept).
    pub fault_time: Option<f64>,
    /// Plant FMU parameters set after the scenario's (by FMU name).
    pub plant_overrides: Vec<(String, Value)>,
    /// Controller FMU parameters set after the run's own (`controller`, `smc_enabled`).
    pub controller_overrides: Vec<(String, Value)>,
    /// The airframe both FMUs are set to (`--plant`): SPEC §2's unless given.
    pub plant: PlantParams,
    /// The controller's `gains_file` (absolute); None = the FMU's bundled gains.
    pub gains_file: Option<PathBuf>,
    /// Communication step and duration (s).
    pub step: f64,
    pub duration: f64,
}

impl RunSpec {
    /// `scenario` with `controller` on the SPEC §8 grid (h = 1 ms, 25 s).
    pub fn new(scenario: Scenario, controller: ControllerChoice) -> Self {
        Self {
            scenario,
            controller,
            faults: scenario.faults(),
            fault_time: scenario.fault_time(),
            plant_overrides: Vec::new(),
            controller_overrides: Vec::new(),
            plant: PlantParams::default(),
            gains_file: None,
            step: sim::scenario::STEP,
            duration: sim::scenario::DURATION,
        }
    }

    /// Number of communication steps: duration / step, rounded (as `sim::SimConfig::steps`).
    pub fn steps(&self) -> usize {
        (self.duration / self.step).round() as usize
    }

    pub fn validate(&self) -> Result<()> {
        let (h, d) = (self.step, self.duration);
        if !(h.is_finite() && h > 0.0 && d.is_finite() && d >= h) {
            bail!("step {h} s and duration {d} s must be finite, > 0, and give at least one step");
        }
        self.faults.validate()?;
        Ok(())
    }

    /// Every plant FMU parameter of this run: the scenario's configuration under the FMU's
    /// names, then the overrides.
    pub fn plant_parameters(&self) -> Result<Vec<(String, Value)>> {
        let mut values: Vec<(String, Value)> =
            fmu_names::plant_parameters(&self.plant, &self.faults, &State::zeros())?
                .into_iter()
                .map(|(n, v)| (n, value(v)))
                .collect();
        apply_overrides(&mut values, &self.plant_overrides);
        Ok(values)
    }

    /// Every controller FMU parameter the run sets.
    pub fn controller_parameters(&self) -> Vec<(String, Value)> {
        let mut values = vec![
            (
                "controller".to_string(),
                Value::Integer(self.controller.kind.code()),
            ),
            (
                "smc_enabled".to_string(),
                Value::Boolean(self.controller.smc_enabled),
            ),
        ];
        // The controller's model of the airframe: set only when it is not SPEC §2's, so that a
        // default run sets exactly what it set before.
        if self.plant != PlantParams::default() {
            values.extend(
                fmu_names::controller_physical_parameters(&self.plant)
                    .into_iter()
                    .map(|(n, v)| (n, value(v))),
            );
        }
        if let Some(path) = &self.gains_file {
            values.push((
                "gains_file".to_string(),
                Value::String(path.display().to_string()),
            ));
        }
        apply_overrides(&mut values, &self.controller_overrides);
        values
    }
}

/// Splits `--set NAME=VALUE`; NAME is checked against the FMUs by the caller, as a sweep
/// parameter is (`params::resolve`). `geometry` (and `ftc.geometry`) also take a geometry's name.
pub fn parse_set(text: &str) -> Result<(String, f64)> {
    let Some((name, value)) = text.split_once('=') else {
        bail!("--set `{text}`: expected NAME=VALUE");
    };
    let (name, value) = (name.trim(), value.trim());
    if name.trim_start_matches("ftc.") == "geometry"
        && let Some(g) = octorotor::Geometry::from_name(value)
    {
        return Ok((name.to_string(), f64::from(g.code())));
    }
    match value.parse::<f64>() {
        Ok(v) if v.is_finite() => Ok((name.to_string(), v)),
        _ => bail!("--set `{text}`: `{value}` is not a finite number"),
    }
}

/// Replaces values by name, appending names not yet present.
fn apply_overrides(values: &mut Vec<(String, Value)>, overrides: &[(String, Value)]) {
    for (name, value) in overrides {
        match values.iter_mut().find(|(n, _)| n == name) {
            Some(slot) => slot.1 = value.clone(),
            None => values.push((name.clone(), value.clone())),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn controller_names_round_trip_and_nosmc_switches_only_the_sliding_term() {
        use ftc::ControllerKind;
        for c in ControllerChoice::EVERY {
            assert_eq!(ControllerChoice::from_name(c.name()), Some(c));
        }
        let nosmc = ControllerChoice::from_name("proposed-nosmc").unwrap();
        assert_eq!(nosmc.kind, ControllerKind::Proposed);
        assert!(!nosmc.smc_enabled);
        assert_eq!(ControllerChoice::from_name("pid"), None);
        let spec = RunSpec::new(Scenario::Actuator, nosmc);
        let params = spec.controller_parameters();
        assert!(params.contains(&("controller".into(), Value::Integer(0))));
        assert!(params.contains(&("smc_enabled".into(), Value::Boolean(false))));
    }

    #[test]
    fn overrides_replace_the_scenarios_values_by_name() {
        use ftc::ControllerKind;
        let mut spec = RunSpec::new(
            Scenario::ActuatorSensor,
            ControllerChoice::new(ControllerKind::Proposed),
        );
        spec.plant_overrides = vec![("loe[2]".into(), Value::Real(0.3))];
        let values = spec.plant_parameters().unwrap();
        let loe2: Vec<_> = values.iter().filter(|(n, _)| n == "loe[2]").collect();
        assert_eq!(loe2, [&("loe[2]".to_string(), Value::Real(0.3))]);
        assert!(values.contains(&("sensor_bias[4]".into(), Value::Real(0.25))));
    }

    #[test]
    fn a_grid_without_a_step_is_refused() {
        use ftc::ControllerKind;
        let mut spec = RunSpec::new(
            Scenario::FaultFree,
            ControllerChoice::new(ControllerKind::Nominal),
        );
        spec.duration = 0.0;
        assert!(
            spec.validate()
                .unwrap_err()
                .to_string()
                .contains("duration")
        );
    }
}
