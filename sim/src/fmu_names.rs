//! The native loop's data under the FMUs' variable names.
//!
//! The names, value references and orders are the one description of the FMUs' interface,
//! `fmu_interface` (read by the FMU crates too); this module adds what only the native loop
//! has: a scenario's parameters and a sample's columns. Everything outside the FMUs that
//! speaks to them — the fmpy tests' native reference, the co-simulation runner, the SSP file —
//! maps a plant configuration and a sample to the FMU names through here.

use ftc::ControllerOutputs;
use octorotor::dynamics::State;
use octorotor::{PlantOutputs, PlantParams};

pub use fmu_interface::controller::{
    ENVELOPE_FIELDS, GainsOrigin, envelope_from_fields, output_values as controller_output_values,
    outputs_from_values as controller_outputs_from_values,
    physical_parameters as controller_physical_parameters,
};
pub use fmu_interface::plant::{
    fault_parameters, output_values as plant_output_values,
    outputs_from_values as plant_outputs_from_values, parameters as plant_parameters,
    physical_parameters,
};
pub use fmu_interface::{
    CONNECTIONS, Connection, LengthError, ParameterRangeError, ParameterValue, Side,
};

use crate::scenario::Scenario;
use crate::trace::Sample;

/// The plant FMU's outputs, as (base name, length) in the order of [`plant_output_values`].
pub const PLANT_OUTPUTS: [(&str, usize); PlantOutputs::PARTS] =
    fmu_interface::shapes(&fmu_interface::plant::OUTPUTS);

/// The controller FMU's outputs, as (base name, length) in the order of
/// [`controller_output_values`].
pub const CONTROLLER_OUTPUTS: [(&str, usize); ControllerOutputs::PARTS] =
    fmu_interface::shapes(&fmu_interface::controller::OUTPUTS);

/// Element names of a block list: `y[1]`…`y[12]`, and a length-1 block by its bare name.
pub fn names(blocks: &[(&str, usize)]) -> Vec<String> {
    blocks
        .iter()
        .flat_map(|&(base, n)| {
            (1..=n).map(move |i| {
                if n == 1 {
                    base.to_string()
                } else {
                    format!("{base}[{i}]")
                }
            })
        })
        .collect()
}

impl Scenario {
    /// The plant FMU's parameter values for this scenario (default plant, at rest at the
    /// origin): what a master sets to run it.
    pub fn plant_parameters(self) -> Vec<(String, ParameterValue)> {
        plant_parameters(&PlantParams::default(), &self.faults(), &State::zeros())
            .expect("every scenario's seed fits an FMI Integer")
    }
}

/// Column names of a sample: `time`, the plant's outputs, the controller's outputs.
pub fn sample_columns() -> Vec<String> {
    let mut columns = vec!["time".to_string()];
    columns.extend(fmu_interface::names(&fmu_interface::plant::OUTPUTS));
    columns.extend(fmu_interface::names(&fmu_interface::controller::OUTPUTS));
    columns
}

/// One sample's values in [`sample_columns`] order.
pub fn sample_values(sample: &Sample, out: &mut Vec<f64>) {
    out.push(sample.t);
    plant_output_values(&sample.plant, out);
    controller_output_values(&sample.controller, out);
}

#[cfg(test)]
mod tests {
    use super::*;
    use ftc::{ControllerKind, Gains};

    #[test]
    fn names_and_values_have_the_same_length() {
        let trace = crate::simulate(&crate::SimConfig {
            duration: 2e-3,
            ..crate::SimConfig::new(
                Scenario::FaultFree,
                ControllerKind::Nominal,
                Gains::bundled(),
            )
        })
        .unwrap();
        let mut values = Vec::new();
        sample_values(&trace.samples[0], &mut values);
        assert_eq!(values.len(), sample_columns().len());
        let mut plant = Vec::new();
        plant_output_values(&trace.samples[0].plant, &mut plant);
        assert_eq!(plant.len(), names(&PLANT_OUTPUTS).len());
    }

    #[test]
    fn values_map_back_to_the_same_outputs() {
        let trace = crate::simulate(&crate::SimConfig {
            duration: 6.0,
            ..crate::SimConfig::new(
                Scenario::ActuatorSensor,
                ControllerKind::Proposed,
                Gains::bundled(),
            )
        })
        .unwrap();
        let s = trace.samples.last().unwrap();
        let (mut p, mut c) = (Vec::new(), Vec::new());
        plant_output_values(&s.plant, &mut p);
        controller_output_values(&s.controller, &mut c);
        assert_eq!(plant_outputs_from_values(&p).unwrap(), s.plant);
        assert_eq!(controller_outputs_from_values(&c).unwrap(), s.controller);
        let err = plant_outputs_from_values(&p[1..]).unwrap_err().to_string();
        assert!(err.contains("expected 49 values, got 48"), "{err}");
        assert!(controller_outputs_from_values(&p).is_err());
    }

    #[test]
    fn scenario_parameters_carry_its_faults_under_one_based_names() {
        let p = Scenario::ActuatorSensor.plant_parameters();
        let get = |n: &str| p.iter().find(|(name, _)| name == n).map(|(_, v)| *v);
        assert_eq!(get("loe[2]"), Some(ParameterValue::Real(0.8)));
        assert_eq!(get("sensor_bias[4]"), Some(ParameterValue::Real(0.25)));
        assert_eq!(get("sensor_t0[4]"), Some(ParameterValue::Real(5.0)));
        assert_eq!(get("sensor_sine_freq[3]"), Some(ParameterValue::Real(0.5)));
        assert_eq!(get("noise_seed"), Some(ParameterValue::Integer(1)));
        assert_eq!(get("geometry"), Some(ParameterValue::Integer(0)));
        assert_eq!(get("m"), Some(ParameterValue::Real(1.64)));
        assert_eq!(get("x0[12]"), Some(ParameterValue::Real(0.0)));
        assert_eq!(get("loe[0]"), None);
        let mut names: Vec<&String> = p.iter().map(|(n, _)| n).collect();
        names.sort();
        names.dedup();
        assert_eq!(names.len(), p.len(), "names are unique");
    }
}
