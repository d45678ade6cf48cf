//! The physical parameters of `octorotor::PlantParams` as both FMUs declare them: one row per
//! parameter, in the order of `octorotor::params::FIELDS` (SPEC §2; the paper's Table 2 is
//! empty, the defaults are the stand-ins of docs/deviations.md D1, and they come from
//! `PlantParams::DEFAULT`, where they are written once).
//!
//! Parameter `i` of a block has the value reference `base + 100 · i` in each FMU (plant: 1000,
//! controller: 3000), so a new parameter is one row here and one field in `octorotor`; the
//! controller takes the parameters its design model and allocation need, which are all but the
//! motor lag (its design model has an ideal motor, SPEC §3), under the plant's names.

use fmi_core::store::Store;
use fmi_core::{ModelError, Variable};
use octorotor::params::FieldValue;
use octorotor::{Geometry, PlantParams};

use crate::ParameterValue;

/// One physical parameter: its table entry in the plant FMU (name, start value, unit, bounds,
/// description) and, when the controller FMU takes it too, the controller's description.
#[derive(Clone, Copy)]
pub(crate) struct Row {
    pub(crate) plant: Variable,
    pub(crate) controller: Option<&'static str>,
}

const D: PlantParams = PlantParams::DEFAULT;

const fn real(name: &'static str, start: f64, unit: &'static str) -> Variable {
    Variable::real(name, 0).parameter(start).unit(unit).min(0.0)
}

/// Every physical parameter, in the order of `octorotor::params::FIELDS` (a test checks it).
pub(crate) const ROWS: [Row; 12] = [
    Row {
        plant: real("m", D.m, "kg").describe("Mass (must be > 0)"),
        controller: Some("Mass, as the plant's (must be > 0)"),
    },
    Row {
        plant: real("g", D.g, "m/s2").describe("Gravitational acceleration (must be > 0)"),
        controller: Some("Gravitational acceleration, as the plant's"),
    },
    Row {
        plant: real("Ixx", D.ixx, "kg.m2")
            .nominal(D.ixx)
            .describe("Roll moment of inertia (must be > 0)"),
        controller: Some("Roll moment of inertia, as the plant's"),
    },
    Row {
        plant: real("Iyy", D.iyy, "kg.m2")
            .nominal(D.iyy)
            .describe("Pitch moment of inertia (must be > 0)"),
        controller: Some("Pitch moment of inertia, as the plant's"),
    },
    Row {
        plant: real("Izz", D.izz, "kg.m2")
            .nominal(D.izz)
            .describe("Yaw moment of inertia (must be > 0)"),
        controller: Some("Yaw moment of inertia, as the plant's"),
    },
    Row {
        plant: real("Jr", D.jr, "kg.m2")
            .nominal(D.jr)
            .describe("Rotor moment of inertia of the gyroscopic term; 0 switches it off"),
        controller: Some("Rotor moment of inertia (the gyroscopic term M_p ζ), as the plant's"),
    },
    Row {
        plant: real("b", D.b, "N.s2")
            .nominal(D.b)
            .describe("Thrust coefficient: a rotor's thrust is b Ω² (must be > 0)"),
        controller: Some("Thrust coefficient, as the plant's"),
    },
    Row {
        plant: real("d", D.d, "N.m.s2")
            .nominal(D.d)
            .describe("Drag coefficient: a rotor's yaw torque is d Ω² (must be > 0)"),
        controller: Some("Drag coefficient, as the plant's"),
    },
    Row {
        plant: real("l", D.l, "m").describe("Arm length (must be > 0)"),
        controller: Some("Arm length, as the plant's"),
    },
    Row {
        plant: real("Omega_max", D.omega_max, "rad/s")
            .nominal(D.omega_max)
            .describe("Largest rotor speed; commands are clamped to [0, Omega_max]; must exceed the hover speed √(m g / (8 b))"),
        controller: Some("Largest rotor speed: the allocation clamps to [0, Omega_max]"),
    },
    Row {
        plant: real("tau_motor", D.tau_motor, "s")
            .describe("Time constant of the first-order motor lag; 0 = ideal motor, as in the paper"),
        controller: None,
    },
    Row {
        plant: Variable::integer("geometry", 0)
            .parameter(D.geometry.code() as f64)
            .min(0.0)
            .max((Geometry::ALL.len() - 1) as f64)
            .describe("Rotor map: 0 = B_Ω exactly as printed in (49) (default), 1 = the true 45° star, 2 = coaxial X8 (four arms, upper and lower rotor of opposite spin)"),
        controller: Some("Rotor map of the allocation: 0 = B_Ω as printed in (49), 1 = the true 45° star, 2 = coaxial X8"),
    },
];

/// How many rows the controller takes.
pub(crate) const CONTROLLER_COUNT: usize = {
    let mut n = 0;
    let mut i = 0;
    while i < ROWS.len() {
        if ROWS[i].controller.is_some() {
            n += 1;
        }
        i += 1;
    }
    n
};

/// The value reference of row `i` in a block from `base`.
pub(crate) const fn vr(base: u32, i: usize) -> u32 {
    base + 100 * i as u32
}

/// The block of the physical parameters from `base`: every row (the plant), or the rows the
/// controller takes with its descriptions.
pub(crate) const fn block<const N: usize>(base: u32, controller: bool) -> [Variable; N] {
    let mut out = [ROWS[0].plant; N];
    let (mut i, mut k) = (0, 0);
    while i < ROWS.len() {
        let row = ROWS[i];
        let v = row.plant.named(row.plant.name, vr(base, i));
        match (controller, row.controller) {
            (false, _) => {
                out[k] = v;
                k += 1;
            }
            (true, Some(description)) => {
                out[k] = v.describe(description);
                k += 1;
            }
            (true, None) => {}
        }
        i += 1;
    }
    assert!(k == N, "the block's length differs from its rows");
    out
}

/// The physical parameters stored from `base`, as `PlantParams` (the rows the controller does
/// not take keep their defaults); every error names the FMU variable.
pub(crate) fn read<const N: usize>(
    store: &Store<N>,
    base: u32,
    controller: bool,
) -> Result<PlantParams, ModelError> {
    let mut params = PlantParams::DEFAULT;
    for (i, row) in ROWS.iter().enumerate() {
        if controller && row.controller.is_none() {
            continue;
        }
        let (name, vr) = (row.plant.name, vr(base, i));
        let value = match store.integer(vr) {
            Some(code) if name == "geometry" => {
                params.geometry = Geometry::from_code(code).ok_or_else(|| {
                    ModelError::invalid(format!(
                        "plant parameter `geometry` = {code} is invalid: 0 = printed, 1 = star45, 2 = coaxial"
                    ))
                })?;
                continue;
            }
            _ => store
                .real(vr)
                .unwrap_or_else(|| panic!("vr {vr} is the stored Real `{name}` of the table")),
        };
        params
            .set(name, FieldValue::Number(value))
            .map_err(|e| ModelError::fatal(format!("the table's `{name}`: {e}")))?;
    }
    Ok(params)
}

/// The physical parameters under the FMU names, with their FMI types: every row (the plant),
/// or the controller's.
pub(crate) fn values(params: &PlantParams, controller: bool) -> Vec<(String, ParameterValue)> {
    ROWS.iter()
        .filter(|row| !controller || row.controller.is_some())
        .map(|row| {
            let name = row.plant.name;
            let value = match params.number(name) {
                Some(x) => ParameterValue::Real(x),
                None => ParameterValue::Integer(params.geometry.code()),
            };
            (name.to_string(), value)
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_rows_are_the_plant_parameters_in_their_order_with_their_defaults() {
        let names: Vec<&str> = ROWS.iter().map(|r| r.plant.name).collect();
        assert_eq!(names, octorotor::params::FIELDS);
        for (name, value) in values(&PlantParams::default(), false) {
            let row = ROWS.iter().find(|r| r.plant.name == name).unwrap();
            let start = match value {
                ParameterValue::Real(x) => fmi_core::Start::Real(x),
                ParameterValue::Integer(i) => fmi_core::Start::Integer(i),
            };
            assert_eq!(row.plant.start, Some(start), "{name}");
        }
        assert_eq!(
            ROWS.iter()
                .filter(|r| r.controller.is_none())
                .map(|r| r.plant.name)
                .collect::<Vec<_>>(),
            ["tau_motor"],
            "the controller's design model has an ideal motor (SPEC §3)"
        );
    }
}
