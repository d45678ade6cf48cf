//! One way to drive a Co-Simulation FMU of either standard: the [`CoSimFmu`] an importer opens
//! and the [`Slave`] it instantiates, implemented by `fmi2_import` and `fmi3_import`. A master
//! (the runner's, a test's) is written once against these; what differs between the standards
//! stays in the importers:
//!
//! - variables are seen under FMI 2.0-style names: an FMI 3.0 array element is `name[i]`
//!   (1-based), a scalar its name; types are [`VarType`]'s (FMI 3.0 Float64 → Real, Int32 →
//!   Integer);
//! - values are read and written a block at a time ([`Reader`], [`Writer`]): one FMI 2.0 call
//!   per list of scalars, one FMI 3.0 call per array;
//! - a run's experiment and parameters go through [`Slave::setup`], [`Slave::set_parameters`]
//!   and [`Slave::initialize`], in the order each standard needs.

use std::fmt;
use std::ops::Range;
use std::path::Path;

use crate::description::{Causality, Expected, VarType};
use crate::error::{CallError, Error, Outcome};
use crate::logging::{Echo, LogBuffer};
use crate::state::FmuState;

/// The standard of an opened FMU (what `--fmi 2` / `--fmi 3` name): a description, not a
/// dispatch — every call goes through the traits.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum FmiVersion {
    Fmi2,
    Fmi3,
}

impl FmiVersion {
    pub fn name(self) -> &'static str {
        match self {
            FmiVersion::Fmi2 => "FMI 2.0",
            FmiVersion::Fmi3 => "FMI 3.0",
        }
    }
}

/// A variable as a master sees it: an FMI 2.0 scalar, or one element of an FMI 3.0 array,
/// typed in FMI 2.0's terms.
#[derive(Debug, Clone, PartialEq)]
pub struct VarInfo {
    pub name: String,
    pub var_type: VarType,
    pub causality: Causality,
    pub min: Option<f64>,
    pub max: Option<f64>,
}

/// A value for a variable, with its FMI type.
#[derive(Debug, Clone, PartialEq)]
pub enum Value {
    Real(f64),
    Integer(i32),
    Boolean(bool),
    String(String),
}

impl fmt::Display for Value {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Value::Real(v) => write!(f, "{v:?}"),
            Value::Integer(v) => write!(f, "{v}"),
            Value::Boolean(v) => write!(f, "{v}"),
            Value::String(v) => write!(f, "{v:?}"),
        }
    }
}

/// Reads a list of blocks into one array: the value references an importer resolved for it
/// (FMI 2.0: every scalar; FMI 3.0: every array), and how many values a read gives. Made by
/// [`CoSimFmu::reader`] and used with an instance of that FMU.
#[derive(Debug, Clone)]
pub struct Reader {
    vrs: Vec<u32>,
    total: usize,
}

impl Reader {
    /// A reader of `total` values through the references `vrs`.
    pub fn new(vrs: Vec<u32>, total: usize) -> Self {
        Reader { vrs, total }
    }

    /// The references one read passes.
    pub fn vrs(&self) -> &[u32] {
        &self.vrs
    }

    /// How many values a read gives.
    pub fn len(&self) -> usize {
        self.total
    }

    pub fn is_empty(&self) -> bool {
        self.total == 0
    }
}

/// Sets inputs from a source array (another FMU's recorded outputs): per input block, the
/// references one setter call passes (FMI 2.0: the block's scalars; FMI 3.0: its array) and
/// the range of the source that holds its values. Made by [`CoSimFmu::writer`].
#[derive(Debug, Clone)]
pub struct Writer {
    blocks: Vec<(Vec<u32>, Range<usize>)>,
}

impl Writer {
    /// A writer of the given blocks.
    pub fn new(blocks: Vec<(Vec<u32>, Range<usize>)>) -> Self {
        Writer { blocks }
    }

    /// Every block: its references and its range of the source.
    pub fn blocks(&self) -> &[(Vec<u32>, Range<usize>)] {
        &self.blocks
    }
}

/// How to create an instance, in either standard.
#[derive(Debug, Clone)]
pub struct SlaveOptions {
    /// `loggingOn` of the instantiation (our FMUs log errors regardless).
    pub logging_on: bool,
    /// `visible`.
    pub visible: bool,
    /// Also print or forward the FMU's messages as they arrive.
    pub echo: Echo,
    /// How many messages the instance keeps.
    pub max_messages: usize,
}

impl Default for SlaveOptions {
    fn default() -> Self {
        SlaveOptions {
            logging_on: true,
            visible: false,
            echo: Echo::Off,
            max_messages: 1000,
        }
    }
}

/// An opened Co-Simulation FMU of either standard (`fmi2_import::Fmu`, `fmi3_import::Fmu`).
pub trait CoSimFmu: Send + Sync + fmt::Debug {
    /// The FMU's standard.
    fn fmi_version(&self) -> FmiVersion;
    /// The `.fmu` file it was opened from.
    fn path(&self) -> &Path;
    /// `modelName`.
    fn model_name(&self) -> &str;
    /// The FMI 2.0 `guid` or the FMI 3.0 `instantiationToken`.
    fn token(&self) -> &str;
    /// The unpacked `resources/` directory (what the FMU is given as its resource location;
    /// it may not exist when the archive has no resources).
    fn resource_dir(&self) -> &Path;
    /// Every variable under FMI 2.0-style names, in document order (arrays element by
    /// element).
    fn variables(&self) -> Vec<VarInfo>;
    /// The variable (or array element) named `name`; an unknown name suggests close ones.
    fn variable(&self, name: &str) -> Result<VarInfo, Error>;
    /// The reader of `blocks` (base name, length), in that order: FMI 2.0 `name[1..len]`
    /// (a length-1 block by its bare name), FMI 3.0 the Float64 array `name` of `len` values.
    fn reader(&self, blocks: &[(&str, usize)]) -> Result<Reader, Error>;
    /// The writer of the Real inputs `(base name, length, range of the source array)`.
    fn writer(&self, inputs: &[(&str, usize, Range<usize>)]) -> Result<Writer, Error>;
    /// An instance named `name`.
    fn instantiate(&self, name: &str, options: &SlaveOptions) -> Result<Box<dyn Slave>, Error>;

    /// Every expected connection at once: every mismatch (unknown, type, causality) in one
    /// [`Error::Connections`].
    fn check_connections(&self, expected: &[Expected<'_>]) -> Result<(), Error> {
        crate::description::check_connections(
            self.model_name(),
            expected,
            |name| self.variable(name).ok().map(|v| (v.var_type, v.causality)),
            || self.variables().into_iter().map(|v| v.name).collect(),
        )
    }
}

/// An instance of a [`CoSimFmu`], freed on drop. Calls return `Ok(Outcome)` for OK and Warning
/// and `Err(CallError)` otherwise, with the status, the function and what the FMU logged.
pub trait Slave: Send {
    /// The experiment: FMI 2.0 `fmi2SetupExperiment` now; FMI 3.0 keeps it for
    /// `fmi3EnterInitializationMode`. Before [`set_parameters`](Self::set_parameters).
    fn setup(
        &mut self,
        tolerance: Option<f64>,
        start: f64,
        stop: Option<f64>,
    ) -> Result<(), CallError>;
    /// Each parameter by name with the setter of its type (FMI 3.0: the elements `name[i]` of
    /// an array gathered and the array set in one call, the elements not given at the
    /// description's start values). A failure names the parameter ([`Error::Parameter`]).
    fn set_parameters(&mut self, values: &[(String, Value)]) -> Result<(), Error>;
    /// Enters and leaves initialization mode (FMI 3.0: with the experiment of
    /// [`setup`](Self::setup)).
    fn initialize(&mut self) -> Result<(), CallError>;
    /// The String variable `name` (a parameter, or a calculated parameter the FMU computed).
    fn get_string(&mut self, name: &str) -> Result<String, Error>;
    /// Reads `reader`'s blocks into `out` (of `reader.len()` values). No allocation.
    fn read(&mut self, reader: &Reader, out: &mut [f64]) -> Result<(), CallError>;
    /// Sets the inputs of `writer` from `source`. No allocation.
    fn write(&mut self, writer: &Writer, source: &[f64]) -> Result<(), CallError>;
    /// One `doStep` from `t` to `t + h`.
    fn do_step(&mut self, t: f64, h: f64) -> Result<Outcome, CallError>;
    /// Terminate.
    fn terminate(&mut self) -> Result<Outcome, CallError>;
    /// Reset: back to the state right after instantiation.
    fn reset(&mut self) -> Result<Outcome, CallError>;
    /// The messages the FMU logged (the last `max_messages`).
    fn log(&self) -> &LogBuffer;
    /// GetFMUstate into a new state of this instance.
    fn get_fmu_state(&mut self) -> Result<FmuState, Error>;
    /// SetFMUstate: restore a state of this instance.
    fn set_fmu_state(&mut self, state: &FmuState) -> Result<Outcome, Error>;
    /// FreeFMUstate.
    fn free_fmu_state(&mut self, state: FmuState) -> Result<Outcome, Error>;
    /// SerializedFMUstateSize + SerializeFMUstate.
    fn serialize_fmu_state(&mut self, state: &FmuState) -> Result<Vec<u8>, Error>;
    /// DeSerializeFMUstate into a new state of this instance.
    fn deserialize_fmu_state(&mut self, bytes: &[u8]) -> Result<FmuState, Error>;
}

/// `name[i]` → (`name`, i − 1); a plain name → (name, None).
pub fn split_element(name: &str) -> (&str, Option<usize>) {
    if let Some((base, rest)) = name.split_once('[')
        && let Some(index) = rest.strip_suffix(']')
        && let Ok(i) = index.parse::<usize>()
        && i >= 1
    {
        return (base, Some(i - 1));
    }
    (name, None)
}

/// Element names of a block list: `y[1]`…`y[12]`, and a length-1 block by its bare name.
pub fn element_names(blocks: &[(&str, usize)]) -> Vec<String> {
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn element_names_are_one_based_and_a_single_value_is_bare() {
        assert_eq!(
            element_names(&[("y", 2), ("rho", 1)]),
            ["y[1]", "y[2]", "rho"]
        );
        assert_eq!(split_element("loe[2]"), ("loe", Some(1)));
        assert_eq!(split_element("loe[0]"), ("loe[0]", None));
        assert_eq!(split_element("m"), ("m", None));
        assert_eq!(split_element("a[x]"), ("a[x]", None));
    }

    #[test]
    fn values_print_as_a_user_writes_them() {
        assert_eq!(Value::Real(0.5).to_string(), "0.5");
        assert_eq!(Value::Real(1.0).to_string(), "1.0");
        assert_eq!(Value::String("a b".into()).to_string(), "\"a b\"");
    }
}
