//! The native loop's data under the FMUs' variable names.
//!
//! The plant FMU (`octorotor_plant`) and the controller FMU (`octorotor_ftc`) name their
//! variables as SPEC §2 and issue 3 prescribe (`loe[1]`, `sensor_t0[12]`, `y[3]`,
//! `Omega_cmd[8]`, …). Everything outside the FMUs that speaks to them — the fmpy tests' native
//! reference, the co-simulation runner, the SSP file — maps a plant configuration and a sample
//! to those names through this module, so there is one mapping. The FMU crates' tests check
//! every name produced here against their variable tables (existence, type and causality).

use ftc::ControllerOutputs;
use ftc::inner::InnerState;
use nalgebra::{Vector2, Vector4};
use octorotor::dynamics::State;
use octorotor::faults::Channels;
use octorotor::geometry::PerRotor;
use octorotor::{FaultConfig, PlantOutputs, PlantParams};

use crate::scenario::Scenario;
use crate::trace::Sample;

/// A parameter value with the FMI type it is set with.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ParameterValue {
    Real(f64),
    Integer(i32),
}

/// A value that no FMI parameter can hold.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("`{name}` = {value} does not fit the FMU's Integer parameter (0 ..= {max})")]
pub struct ParameterRangeError {
    pub name: &'static str,
    pub value: u64,
    pub max: i32,
}

/// `name[1]`, …, `name[n]` (FMI structured names are 1-based).
fn indexed(name: &str, values: &[f64], out: &mut Vec<(String, ParameterValue)>) {
    for (i, v) in values.iter().enumerate() {
        out.push((format!("{name}[{}]", i + 1), ParameterValue::Real(*v)));
    }
}

/// The plant FMU's physical parameters (`m`, `Ixx`, …, `tau_motor`, `geometry`).
pub fn physical_parameters(params: &PlantParams) -> Vec<(String, ParameterValue)> {
    let mut out: Vec<(String, ParameterValue)> = params
        .design_fields()
        .iter()
        .map(|(name, value)| (name.to_string(), ParameterValue::Real(*value)))
        .collect();
    out.push(("tau_motor".into(), ParameterValue::Real(params.tau_motor)));
    out.push((
        "geometry".into(),
        ParameterValue::Integer(params.geometry.code()),
    ));
    out
}

/// The controller FMU's plant parameters: the plant FMU's physical parameters except the motor
/// lag (the design model has an ideal motor, SPEC §3), so that a master sets both FMUs to one
/// airframe.
pub fn controller_physical_parameters(params: &PlantParams) -> Vec<(String, ParameterValue)> {
    physical_parameters(params)
        .into_iter()
        .filter(|(name, _)| name != "tau_motor")
        .collect()
}

/// Every fault and disturbance of SPEC §2 under the plant FMU's names.
pub fn fault_parameters(
    faults: &FaultConfig,
) -> Result<Vec<(String, ParameterValue)>, ParameterRangeError> {
    let mut out = Vec::new();
    let f = faults;
    for (name, values) in [
        ("loe", &f.loe[..]),
        ("loe_t0", &f.loe_t0),
        ("rotor_loe", &f.rotor_loe),
        ("rotor_loe_t0", &f.rotor_loe_t0),
        ("sensor_bias", &f.sensor_bias),
        ("sensor_sine_amp", &f.sensor_sine_amp),
        ("sensor_sine_freq", &f.sensor_sine_freq),
        ("sensor_drift", &f.sensor_drift),
        ("sensor_t0", &f.sensor_t0),
        ("noise_std", &f.noise_std),
        ("wind", &f.wind),
        ("gust_std", &f.gust_std),
    ] {
        indexed(name, values, &mut out);
    }
    out.push(("gust_tau".into(), ParameterValue::Real(f.gust_tau)));
    let seed = i32::try_from(f.noise_seed).map_err(|_| ParameterRangeError {
        name: "noise_seed",
        value: f.noise_seed,
        max: i32::MAX,
    })?;
    out.push(("noise_seed".into(), ParameterValue::Integer(seed)));
    Ok(out)
}

/// Every parameter of the plant FMU for this plant: physical constants, `x0[1..12]`, faults.
pub fn plant_parameters(
    params: &PlantParams,
    faults: &FaultConfig,
    x0: &State,
) -> Result<Vec<(String, ParameterValue)>, ParameterRangeError> {
    let mut out = physical_parameters(params);
    indexed("x0", x0.as_slice(), &mut out);
    out.extend(fault_parameters(faults)?);
    Ok(out)
}

impl Scenario {
    /// The plant FMU's parameter values for this scenario (default plant, at rest at the
    /// origin): what a master sets to run it.
    pub fn plant_parameters(self) -> Vec<(String, ParameterValue)> {
        plant_parameters(&PlantParams::default(), &self.faults(), &State::zeros())
            .expect("every scenario's seed fits an FMI Integer")
    }
}

/// The plant FMU's outputs, as (base name, length) in the order of [`plant_output_values`].
pub const PLANT_OUTPUTS: [(&str, usize); 6] = [
    ("y", 12),
    ("x_true", 12),
    ("fa_true", 4),
    ("fs_true", 12),
    ("Omega_actual", 8),
    ("Omega_d", 1),
];

/// The controller FMU's outputs, as (base name, length) in the order of
/// [`controller_output_values`].
pub const CONTROLLER_OUTPUTS: [(&str, usize); 9] = [
    ("Omega_cmd", 8),
    ("u", 4),
    ("fa_hat", 4),
    ("fs_hat", 4),
    ("x_hat", 8),
    ("delta", 4),
    ("rho_bar", 1),
    ("att_cmd", 2),
    ("x_ref", 8),
];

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

/// Which FMU a connection endpoint belongs to.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Side {
    /// `octorotor_plant`.
    Plant,
    /// `octorotor_ftc`.
    Controller,
}

/// One vector connection of the closed loop: `from.output[i]` → `to.input[i]` for i = 1..=len.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Connection {
    pub from: Side,
    pub output: &'static str,
    pub to: Side,
    pub input: &'static str,
    pub len: usize,
}

/// The closed loop of SPEC §9, declared once: every master we ship (the runner, the SSP file,
/// the fmpy tests) connects exactly these, and every other input keeps its start value (the
/// controller's `ref` inputs: its built-in reference is on by default).
pub const CONNECTIONS: [Connection; 2] = [
    Connection {
        from: Side::Plant,
        output: "y",
        to: Side::Controller,
        input: "y",
        len: 12,
    },
    Connection {
        from: Side::Controller,
        output: "Omega_cmd",
        to: Side::Plant,
        input: "Omega",
        len: 8,
    },
];

impl Connection {
    /// The element pairs `("y[1]", "y[1]")`, … of this connection.
    pub fn pairs(&self) -> Vec<(String, String)> {
        let element = |base: &str, i: usize| {
            if self.len == 1 {
                base.to_string()
            } else {
                format!("{base}[{i}]")
            }
        };
        (1..=self.len)
            .map(|i| (element(self.output, i), element(self.input, i)))
            .collect()
    }
}

/// A value list that does not have a block list's length.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{what}: expected {expected} values, got {got}")]
pub struct LengthError {
    pub what: &'static str,
    pub expected: usize,
    pub got: usize,
}

fn block_len(blocks: &[(&str, usize)]) -> usize {
    blocks.iter().map(|(_, n)| n).sum()
}

/// The inverse of [`plant_output_values`]: values in [`PLANT_OUTPUTS`] order.
pub fn plant_outputs_from_values(v: &[f64]) -> Result<PlantOutputs, LengthError> {
    let expected = block_len(&PLANT_OUTPUTS);
    if v.len() != expected {
        return Err(LengthError {
            what: "plant outputs",
            expected,
            got: v.len(),
        });
    }
    Ok(PlantOutputs {
        y: Channels::from_column_slice(&v[0..12]),
        x_true: State::from_column_slice(&v[12..24]),
        fa_true: Vector4::from_column_slice(&v[24..28]),
        fs_true: Channels::from_column_slice(&v[28..40]),
        omega_actual: PerRotor::from_column_slice(&v[40..48]),
        omega_d: v[48],
    })
}

/// The inverse of [`controller_output_values`]: values in [`CONTROLLER_OUTPUTS`] order.
pub fn controller_outputs_from_values(v: &[f64]) -> Result<ControllerOutputs, LengthError> {
    let expected = block_len(&CONTROLLER_OUTPUTS);
    if v.len() != expected {
        return Err(LengthError {
            what: "controller outputs",
            expected,
            got: v.len(),
        });
    }
    Ok(ControllerOutputs {
        omega_cmd: PerRotor::from_column_slice(&v[0..8]),
        u: Vector4::from_column_slice(&v[8..12]),
        fa_hat: Vector4::from_column_slice(&v[12..16]),
        fs_hat: Vector4::from_column_slice(&v[16..20]),
        x_hat: InnerState::from_column_slice(&v[20..28]),
        delta: Vector4::from_column_slice(&v[28..32]),
        rho_bar: v[32],
        att_cmd: Vector2::from_column_slice(&v[33..35]),
        x_ref: InnerState::from_column_slice(&v[35..43]),
    })
}

/// The plant's outputs in [`PLANT_OUTPUTS`] order.
pub fn plant_output_values(o: &PlantOutputs, out: &mut Vec<f64>) {
    for part in [
        o.y.as_slice(),
        o.x_true.as_slice(),
        o.fa_true.as_slice(),
        o.fs_true.as_slice(),
        o.omega_actual.as_slice(),
        &[o.omega_d],
    ] {
        out.extend_from_slice(part);
    }
}

/// The controller's outputs in [`CONTROLLER_OUTPUTS`] order.
pub fn controller_output_values(o: &ControllerOutputs, out: &mut Vec<f64>) {
    for part in [
        o.omega_cmd.as_slice(),
        o.u.as_slice(),
        o.fa_hat.as_slice(),
        o.fs_hat.as_slice(),
        o.x_hat.as_slice(),
        o.delta.as_slice(),
        &[o.rho_bar],
        o.att_cmd.as_slice(),
        o.x_ref.as_slice(),
    ] {
        out.extend_from_slice(part);
    }
}

/// Column names of a sample: `time`, the plant's outputs, the controller's outputs.
pub fn sample_columns() -> Vec<String> {
    let mut columns = vec!["time".to_string()];
    columns.extend(names(&PLANT_OUTPUTS));
    columns.extend(names(&CONTROLLER_OUTPUTS));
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
    fn the_connections_pair_the_plant_measurements_and_the_rotor_commands() {
        let pairs: Vec<_> = CONNECTIONS.iter().flat_map(|c| c.pairs()).collect();
        assert_eq!(pairs.len(), 20);
        assert_eq!(pairs[0], ("y[1]".to_string(), "y[1]".to_string()));
        assert_eq!(
            pairs[19],
            ("Omega_cmd[8]".to_string(), "Omega[8]".to_string())
        );
        let outputs = names(&PLANT_OUTPUTS);
        assert!(
            CONNECTIONS[0]
                .pairs()
                .iter()
                .all(|(o, _)| outputs.contains(o))
        );
        let outputs = names(&CONTROLLER_OUTPUTS);
        assert!(
            CONNECTIONS[1]
                .pairs()
                .iter()
                .all(|(o, _)| outputs.contains(o))
        );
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

    #[test]
    fn a_seed_beyond_an_fmi_integer_is_refused_by_name() {
        let faults = FaultConfig {
            noise_seed: u64::from(u32::MAX),
            ..Default::default()
        };
        let err = fault_parameters(&faults).unwrap_err().to_string();
        assert!(err.contains("`noise_seed`"), "{err}");
    }
}
