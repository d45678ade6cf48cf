//! # fmu_interface — the one description of the octorotor FMUs' interface
//!
//! Everything that speaks to the plant FMU (`octorotor_plant`) or the controller FMU
//! (`octorotor_ftc`) reads it from here: the two FMU crates (their variable tables, and how
//! they map stored parameters to `octorotor` / `ftc` values and outputs to value references),
//! `sim::fmu_names` (the native loop's data under the FMU names: the fmpy tests' reference),
//! the runner's master and its parameter checks, and the XML generation (`fmi2::xml`,
//! `fmi3::xml` on [`plant::VARIABLES`] and [`controller::VARIABLES`]).
//!
//! - [`plant`], [`controller`]: value references, the `const` tables, the order outputs are
//!   recorded in (one block per part of `PlantOutputs` / `ControllerOutputs`), the parameters
//!   under their FMU names, and their reading back from an FMU's `Store`;
//! - `physical`: the physical parameters both FMUs take, one row each, start values from
//!   `octorotor::PlantParams::DEFAULT`;
//! - [`CONNECTIONS`]: the closed loop of SPEC §9, declared once.
//!
//! It knows the octorotor and its controllers, and of FMI only the variable table: no C ABI.

mod labels;
mod outputs;
mod physical;

pub mod controller;
pub mod plant;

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

/// A value list that does not have a block list's length.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{what}: expected {expected} values, got {got}")]
pub struct LengthError {
    pub what: &'static str,
    pub expected: usize,
    pub got: usize,
}

/// A vector signal of an FMU: its base name, its first value reference and its length (the
/// elements are `name[1]`…`name[len]`, a length-1 block is its bare name).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Block {
    pub name: &'static str,
    pub vr: u32,
    pub len: usize,
}

impl Block {
    pub const fn new(name: &'static str, vr: u32, len: usize) -> Self {
        Block { name, vr, len }
    }
}

/// The (base name, length) pairs of blocks: what a master looks an FMU's vectors up by.
pub const fn shapes<const N: usize>(blocks: &[Block; N]) -> [(&'static str, usize); N] {
    let mut out = [("", 0); N];
    let mut i = 0;
    while i < N {
        out[i] = (blocks[i].name, blocks[i].len);
        i += 1;
    }
    out
}

/// Element names of a block list: `y[1]`…`y[12]`, and a length-1 block by its bare name.
pub fn names(blocks: &[Block]) -> Vec<String> {
    blocks
        .iter()
        .flat_map(|b| {
            (1..=b.len).map(move |i| {
                if b.len == 1 {
                    b.name.to_string()
                } else {
                    format!("{}[{i}]", b.name)
                }
            })
        })
        .collect()
}

/// How many values a block list holds.
pub fn block_len(blocks: &[Block]) -> usize {
    blocks.iter().map(|b| b.len).sum()
}

/// Which FMU a connection endpoint belongs to.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Side {
    /// `octorotor_plant`.
    Plant,
    /// `octorotor_ftc`.
    Controller,
}

impl Side {
    /// The outputs the side records, in order.
    pub fn outputs(self) -> &'static [Block] {
        match self {
            Side::Plant => &plant::OUTPUTS,
            Side::Controller => &controller::OUTPUTS,
        }
    }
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

#[cfg(test)]
mod tests {
    use super::*;
    use fmi_core::table::{Causality, Variable};

    const PLANT_XML: &str = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../modelDescription/octorotor_plant.xml"
    );
    const FTC_XML: &str = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../modelDescription/octorotor_ftc.xml"
    );
    const PLANT_XML3: &str = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../modelDescription/fmi3/octorotor_plant.xml"
    );
    const FTC_XML3: &str = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../modelDescription/fmi3/octorotor_ftc.xml"
    );

    /// Both standards' committed files are what the tables give.
    #[test]
    fn the_committed_model_descriptions_are_the_tables() {
        for (info, vars, two, three) in [
            (&plant::INFO, &plant::VARIABLES[..], PLANT_XML, PLANT_XML3),
            (
                &controller::INFO,
                &controller::VARIABLES[..],
                FTC_XML,
                FTC_XML3,
            ),
        ] {
            let read = |p: &str| std::fs::read_to_string(p).unwrap_or_default();
            assert!(
                fmi2::xml::model_description(info, vars).unwrap() == read(two),
                "{two} differs from the table; regenerate it with `cargo xtask fmus \
                 --update-model-descriptions` and commit it"
            );
            assert!(
                fmi3::xml::model_description(info, vars).unwrap() == read(three),
                "{three} differs from the table; regenerate it with `cargo xtask fmus \
                 --update-model-descriptions` and commit it"
            );
        }
    }

    fn variable(vars: &'static [Variable], name: &str) -> &'static Variable {
        vars.iter()
            .find(|v| v.name == name)
            .unwrap_or_else(|| panic!("no variable {name}"))
    }

    #[test]
    fn the_connections_pair_outputs_and_inputs_of_the_tables() {
        let pairs: Vec<_> = CONNECTIONS.iter().flat_map(|c| c.pairs()).collect();
        assert_eq!(pairs.len(), 20);
        assert_eq!(pairs[0], ("y[1]".to_string(), "y[1]".to_string()));
        assert_eq!(
            pairs[19],
            ("Omega_cmd[8]".to_string(), "Omega[8]".to_string())
        );
        let table = |side| match side {
            Side::Plant => &plant::VARIABLES[..],
            Side::Controller => &controller::VARIABLES[..],
        };
        for c in &CONNECTIONS {
            for (output, input) in c.pairs() {
                assert_eq!(
                    variable(table(c.from), &output).causality,
                    Causality::Output
                );
                assert_eq!(variable(table(c.to), &input).causality, Causality::Input);
            }
            assert!(names(c.from.outputs()).contains(&c.pairs()[0].0));
        }
    }

    #[test]
    fn every_plant_parameter_produced_is_one_of_the_table_of_its_type_and_all_are_produced() {
        let produced = plant::parameters(
            &octorotor::PlantParams::default(),
            &octorotor::FaultConfig::default(),
            &octorotor::dynamics::State::zeros(),
        )
        .unwrap();
        for (name, value) in &produced {
            let v = variable(&plant::VARIABLES, name);
            let ty = match value {
                ParameterValue::Real(_) => fmi_core::VarType::Real,
                ParameterValue::Integer(_) => fmi_core::VarType::Integer,
            };
            assert_eq!((v.causality, v.ty), (Causality::Parameter, ty), "{name}");
        }
        for v in plant::VARIABLES
            .iter()
            .filter(|v| v.causality == Causality::Parameter)
        {
            assert!(
                produced.iter().any(|(n, _)| n == v.name),
                "{} not produced",
                v.name
            );
        }
        for (name, _) in controller::physical_parameters(&octorotor::PlantParams::default()) {
            let v = variable(&controller::VARIABLES, &name);
            assert_eq!(v.causality, Causality::Parameter, "{name}");
        }
    }

    #[test]
    fn a_seed_beyond_an_fmi_integer_is_refused_by_name() {
        let faults = octorotor::FaultConfig {
            noise_seed: u64::from(u32::MAX),
            ..Default::default()
        };
        let err = plant::fault_parameters(&faults).unwrap_err().to_string();
        assert!(err.contains("`noise_seed`"), "{err}");
    }
}
