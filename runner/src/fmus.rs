//! One FMU of the closed loop in either standard: FMI 2.0 through `fmi2_import`, FMI 3.0
//! through `fmi3_import` (the archive's `fmiVersion` says which). The master loop
//! ([`crate::master`]) and the parameter checks ([`crate::params`]) are written once against
//! this: variables are seen under the FMI 2.0 names (`loe[2]`, `y[3]`: an FMI 3.0 array
//! element is `name[i]`, 1-based), values are read and written a whole block at a time (one
//! FMI 3.0 call per array, one FMI 2.0 call per list of scalars).

use std::ops::Range;
use std::path::Path;

use anyhow::{Context, Result, anyhow, bail};
use fmi2_import::{Causality, Expected, Mismatch, VarType, VariableKind};
use fmi3_import as fmi3;

use crate::spec::Value;

/// The FMI version of an FMU, as the runner names it (`--fmi 2`, `--fmi 3`).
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

/// A variable as the runner sees it: an FMI 2.0 scalar, or one element of an FMI 3.0 array,
/// typed in FMI 2.0's terms (Float64 → Real, Int32 → Integer).
#[derive(Debug, Clone, PartialEq)]
pub struct VarInfo {
    pub name: String,
    pub var_type: VarType,
    pub causality: Causality,
    pub min: Option<f64>,
    pub max: Option<f64>,
}

/// An opened FMU of either standard.
#[derive(Debug, Clone)]
pub enum LoopFmu {
    Fmi2(fmi2_import::Fmu),
    Fmi3(fmi3::Fmu),
}

fn var_type3(t: fmi3::VarType) -> Option<VarType> {
    match t {
        fmi3::VarType::Float64 => Some(VarType::Real),
        fmi3::VarType::Int32 => Some(VarType::Integer),
        fmi3::VarType::Boolean => Some(VarType::Boolean),
        fmi3::VarType::String => Some(VarType::String),
        fmi3::VarType::Enumeration => Some(VarType::Enumeration),
        fmi3::VarType::Other => None,
    }
}

fn causality3(c: fmi3::Causality) -> Causality {
    match c {
        fmi3::Causality::Parameter => Causality::Parameter,
        fmi3::Causality::CalculatedParameter => Causality::CalculatedParameter,
        fmi3::Causality::Input => Causality::Input,
        fmi3::Causality::Output => Causality::Output,
        fmi3::Causality::Independent => Causality::Independent,
        // Not settable by a run, like a local.
        fmi3::Causality::StructuralParameter | fmi3::Causality::Local => Causality::Local,
    }
}

/// The FMI 2.0-style name of element `i` (0-based) of an FMI 3.0 variable.
fn element_name(v: &fmi3::Variable, i: usize) -> String {
    if v.shape.is_empty() {
        v.name.clone()
    } else {
        format!("{}[{}]", v.name, i + 1)
    }
}

/// `name[i]` → (`name`, i − 1); a plain name → (name, None).
fn split_element(name: &str) -> (&str, Option<usize>) {
    if let Some((base, rest)) = name.split_once('[')
        && let Some(index) = rest.strip_suffix(']')
        && let Ok(i) = index.parse::<usize>()
        && i >= 1
    {
        return (base, Some(i - 1));
    }
    (name, None)
}

fn info3(v: &fmi3::Variable, name: String) -> Option<VarInfo> {
    let (min, max) = match &v.kind {
        fmi3::VariableKind::Float64 { min, max, .. } => (*min, *max),
        fmi3::VariableKind::Int32 { min, max, .. } => (min.map(f64::from), max.map(f64::from)),
        fmi3::VariableKind::Enumeration { min, max, .. } => {
            (min.map(|m| m as f64), max.map(|m| m as f64))
        }
        _ => (None, None),
    };
    Some(VarInfo {
        name,
        var_type: var_type3(v.var_type())?,
        causality: causality3(v.causality),
        min,
        max,
    })
}

fn info2(v: &fmi2_import::ScalarVariable) -> VarInfo {
    let (min, max) = match &v.kind {
        VariableKind::Real { min, max, .. } => (*min, *max),
        VariableKind::Integer { min, max, .. } | VariableKind::Enumeration { min, max, .. } => {
            (min.map(f64::from), max.map(f64::from))
        }
        _ => (None, None),
    };
    VarInfo {
        name: v.name.clone(),
        var_type: v.var_type(),
        causality: v.causality,
        min,
        max,
    }
}

impl LoopFmu {
    /// Opens `path` with the importer of its `fmiVersion`.
    pub fn open(path: &Path) -> Result<Self> {
        let version = fmi2_import::archive::fmi_version(path)?;
        match version.as_str() {
            "2.0" => Ok(LoopFmu::Fmi2(fmi2_import::Fmu::open(path)?)),
            v if v.starts_with("3.") => Ok(LoopFmu::Fmi3(fmi3::Fmu::open(path)?)),
            other => bail!(
                "`{}` declares fmiVersion=\"{other}\": octoftc runs FMI 2.0 and FMI 3.0 FMUs",
                path.display()
            ),
        }
    }

    pub fn version(&self) -> FmiVersion {
        match self {
            LoopFmu::Fmi2(_) => FmiVersion::Fmi2,
            LoopFmu::Fmi3(_) => FmiVersion::Fmi3,
        }
    }

    pub fn path(&self) -> &Path {
        match self {
            LoopFmu::Fmi2(f) => f.path(),
            LoopFmu::Fmi3(f) => f.path(),
        }
    }

    pub fn unpacked_dir(&self) -> &Path {
        match self {
            LoopFmu::Fmi2(f) => f.unpacked_dir(),
            LoopFmu::Fmi3(f) => f.unpacked_dir(),
        }
    }

    pub fn model_name(&self) -> &str {
        match self {
            LoopFmu::Fmi2(f) => &f.description().model_name,
            LoopFmu::Fmi3(f) => &f.description().model_name,
        }
    }

    /// The FMI 2.0 `guid` or the FMI 3.0 `instantiationToken`.
    pub fn token(&self) -> &str {
        match self {
            LoopFmu::Fmi2(f) => &f.description().guid,
            LoopFmu::Fmi3(f) => &f.description().instantiation_token,
        }
    }

    /// Every variable under the FMI 2.0 names, in document order (arrays element by element).
    pub fn variables(&self) -> Vec<VarInfo> {
        match self {
            LoopFmu::Fmi2(f) => f.description().variables.iter().map(info2).collect(),
            LoopFmu::Fmi3(f) => f
                .description()
                .variables
                .iter()
                .flat_map(|v| (0..v.size()).filter_map(move |i| info3(v, element_name(v, i))))
                .collect(),
        }
    }

    /// The variable (or array element) named `name`; an unknown name suggests close ones.
    pub fn variable(&self, name: &str) -> Result<VarInfo> {
        match self {
            LoopFmu::Fmi2(f) => Ok(info2(f.description().variable(name)?)),
            LoopFmu::Fmi3(f) => {
                let d = f.description();
                let unknown = || {
                    let names: Vec<String> = self.variables().into_iter().map(|v| v.name).collect();
                    anyhow!(
                        "model `{}` has no variable `{name}`{}",
                        d.model_name,
                        suggestion_text(&fmi2_import::nearest_names(
                            name,
                            names.iter().map(String::as_str)
                        ))
                    )
                };
                let (v, i) = match split_element(name) {
                    (_, None) => match d.variable(name) {
                        Ok(v) if v.shape.is_empty() => (v, 0),
                        _ => return Err(unknown()),
                    },
                    (base, Some(i)) => match d.variable(base) {
                        Ok(v) if !v.shape.is_empty() && i < v.size() => (v, i),
                        _ => return Err(unknown()),
                    },
                };
                info3(v, element_name(v, i)).ok_or_else(|| {
                    anyhow!(
                        "variable `{name}` of model `{}` has a type octoftc does not set or read",
                        d.model_name
                    )
                })
            }
        }
    }

    /// Every expected connection at once: every mismatch (unknown, type, causality) reported in
    /// one error, as `fmi2_import`'s check does for FMI 2.0.
    pub fn check_connections(&self, expected: &[Expected<'_>]) -> Result<()> {
        if let LoopFmu::Fmi2(f) = self {
            return Ok(f.check_connections(expected)?);
        }
        let mut mismatches = Vec::new();
        for e in expected {
            match self.variable(e.name) {
                Err(_) => mismatches.push(Mismatch::Unknown {
                    name: e.name.to_owned(),
                    suggestions: fmi2_import::nearest_names(
                        e.name,
                        self.variables().iter().map(|v| v.name.as_str()),
                    ),
                }),
                Ok(v) => {
                    if v.var_type != e.var_type {
                        mismatches.push(Mismatch::Type {
                            name: e.name.to_owned(),
                            expected: e.var_type,
                            found: v.var_type,
                        });
                    }
                    if v.causality != e.causality {
                        mismatches.push(Mismatch::Causality {
                            name: e.name.to_owned(),
                            expected: e.causality,
                            found: v.causality,
                        });
                    }
                }
            }
        }
        if mismatches.is_empty() {
            Ok(())
        } else {
            Err(fmi2_import::Error::Connections {
                model: self.model_name().to_owned(),
                mismatches,
            }
            .into())
        }
    }

    /// The value reference of a whole block (`y`, 12 values): the FMI 3.0 array of that name,
    /// which must have `len` elements. FMI 2.0 has no blocks (None).
    fn block3(&self, base: &str, len: usize) -> Result<Option<u32>> {
        let LoopFmu::Fmi3(f) = self else {
            return Ok(None);
        };
        let v = f.description().variable(base)?;
        let size = if v.shape.is_empty() { 1 } else { v.size() };
        if v.var_type() != fmi3::VarType::Float64 || size != len {
            bail!(
                "`{}`: `{base}` is a {} of {size} value(s), expected a Float64 of {len}",
                self.path().display(),
                v.var_type()
            );
        }
        Ok(Some(v.value_reference))
    }

    /// The reader of the blocks `blocks` (base name, length), in that order.
    pub fn reader(&self, blocks: &[(&str, usize)]) -> Result<Reader> {
        let total = blocks.iter().map(|b| b.1).sum();
        let vrs = match self {
            LoopFmu::Fmi2(f) => f.description().vrs_real(&sim::fmu_names::names(blocks))?,
            LoopFmu::Fmi3(_) => blocks
                .iter()
                .map(|&(base, len)| Ok(self.block3(base, len)?.expect("FMI 3.0")))
                .collect::<Result<_>>()?,
        };
        Ok(Reader { vrs, total })
    }

    /// The writer of the inputs `(base name, length, range of the source array)`.
    pub fn writer(&self, inputs: &[(&str, usize, Range<usize>)]) -> Result<Writer> {
        match self {
            LoopFmu::Fmi2(f) => {
                let (mut vrs, mut source) = (Vec::new(), Vec::new());
                for (base, len, range) in inputs {
                    let names = sim::fmu_names::names(&[(base, *len)]);
                    vrs.extend(f.description().vrs_real(&names)?);
                    source.extend(range.clone());
                }
                Ok(Writer::Scalars {
                    values: vec![0.0; vrs.len()],
                    vrs,
                    source,
                })
            }
            LoopFmu::Fmi3(_) => Ok(Writer::Arrays(
                inputs
                    .iter()
                    .map(|(base, len, range)| {
                        Ok(([self.block3(base, *len)?.expect("FMI 3.0")], range.clone()))
                    })
                    .collect::<Result<_>>()?,
            )),
        }
    }

    /// An instance named `name`, FMU logging off (our FMUs log errors regardless).
    pub fn instantiate(&self, name: &str) -> Result<Slave> {
        Ok(match self {
            LoopFmu::Fmi2(f) => Slave::Fmi2(f.instantiate_with(
                name,
                &fmi2_import::InstanceOptions {
                    logging_on: false,
                    ..Default::default()
                },
            )?),
            LoopFmu::Fmi3(f) => Slave::Fmi3(f.instantiate_with(
                name,
                &fmi3::InstanceOptions {
                    logging_on: false,
                    ..Default::default()
                },
            )?),
        })
    }
}

fn suggestion_text(suggestions: &[String]) -> String {
    if suggestions.is_empty() {
        String::new()
    } else {
        let quoted: Vec<String> = suggestions.iter().map(|s| format!("`{s}`")).collect();
        format!(" (did you mean {}?)", quoted.join(", "))
    }
}

/// Reads a list of blocks into one array: one `fmi2GetReal` of every scalar, or one
/// `fmi3GetFloat64` of every array.
#[derive(Debug, Clone)]
pub struct Reader {
    vrs: Vec<u32>,
    total: usize,
}

impl Reader {
    /// How many values a read gives.
    pub fn len(&self) -> usize {
        self.total
    }

    pub fn is_empty(&self) -> bool {
        self.total == 0
    }
}

/// Sets inputs from another FMU's recorded outputs.
#[derive(Debug, Clone)]
pub enum Writer {
    /// FMI 2.0: `values[j] ← source_array[source[j]]`, then one `fmi2SetReal`.
    Scalars {
        vrs: Vec<u32>,
        source: Vec<usize>,
        values: Vec<f64>,
    },
    /// FMI 3.0: one `fmi3SetFloat64` per input array, straight from its range of the source.
    Arrays(Vec<([u32; 1], Range<usize>)>),
}

/// An instance of either standard.
pub enum Slave {
    Fmi2(fmi2_import::Instance),
    Fmi3(fmi3::Instance),
}

impl Slave {
    /// Sets the run's parameters, after instantiation and before initialization (FMI 2.0:
    /// after `fmi2SetupExperiment` with the stop time; FMI 3.0 takes it at initialization).
    pub fn set_parameters(&mut self, stop: f64, parameters: &[(String, Value)]) -> Result<()> {
        match self {
            Slave::Fmi2(i) => {
                i.setup_experiment(None, 0.0, Some(stop))?;
                set_parameters2(i, parameters)
            }
            Slave::Fmi3(i) => set_parameters3(i, parameters),
        }
    }

    /// Enters and leaves initialization mode (FMI 3.0: with the stop time).
    pub fn initialize(&mut self, stop: f64) -> Result<()> {
        match self {
            Slave::Fmi2(i) => {
                i.enter_initialization_mode()?;
                i.exit_initialization_mode()?;
            }
            Slave::Fmi3(i) => {
                i.enter_initialization_mode(None, 0.0, Some(stop))?;
                i.exit_initialization_mode()?;
            }
        }
        Ok(())
    }

    /// Reads `reader`'s blocks into `out` (of `reader.len()` values). No allocation.
    #[inline]
    pub fn read(&mut self, reader: &Reader, out: &mut [f64]) -> Result<()> {
        match self {
            Slave::Fmi2(i) => i.get_real(&reader.vrs, out)?,
            Slave::Fmi3(i) => i.get_float64(&reader.vrs, out)?,
        };
        Ok(())
    }

    /// Sets the inputs of `writer` from `source`. No allocation.
    #[inline]
    pub fn write(&mut self, writer: &mut Writer, source: &[f64]) -> Result<()> {
        match (self, writer) {
            (
                Slave::Fmi2(i),
                Writer::Scalars {
                    vrs,
                    source: from,
                    values,
                },
            ) => {
                for (dst, &src) in values.iter_mut().zip(from.iter()) {
                    *dst = source[src];
                }
                i.set_real(vrs, values)?;
            }
            (Slave::Fmi3(i), Writer::Arrays(arrays)) => {
                for (vr, range) in arrays.iter() {
                    i.set_float64(vr, &source[range.clone()])?;
                }
            }
            _ => bail!("internal: a writer used with an FMU of the other standard"),
        }
        Ok(())
    }

    /// One `doStep` from `t` to `t + h`; `Err` carries the failure's text (status and the
    /// FMU's messages).
    #[inline]
    pub fn do_step(&mut self, t: f64, h: f64) -> Result<(), String> {
        match self {
            Slave::Fmi2(i) => i.do_step(t, h).map(|_| ()).map_err(|e| e.to_string()),
            Slave::Fmi3(i) => i.do_step(t, h).map(|_| ()).map_err(|e| e.to_string()),
        }
    }
}

/// FMI 2.0: each parameter by name with the setter of its type.
fn set_parameters2(instance: &mut fmi2_import::Instance, values: &[(String, Value)]) -> Result<()> {
    for (name, value) in values {
        let description = instance.description();
        let done = match value {
            Value::Real(v) => {
                let vr = description.vr_real(name)?;
                instance.set_real(&[vr], &[*v]).map_err(Into::into)
            }
            Value::Integer(v) => {
                let vr = description.vr_integer(name)?;
                instance.set_integer(&[vr], &[*v]).map_err(Into::into)
            }
            Value::Boolean(v) => {
                let vr = description.vr_boolean(name)?;
                instance.set_boolean(&[vr], &[*v]).map_err(Into::into)
            }
            Value::String(v) => {
                let vr = description.vr_string(name)?;
                instance.set_string(&[vr], &[v.as_str()])
            }
        };
        done.map_err(anyhow::Error::from)
            .with_context(|| format!("`{name}` = {value}"))?;
    }
    Ok(())
}

/// FMI 3.0: scalars by name; the elements `name[i]` of an array gathered and the array set in
/// one call (the elements not given keep the description's start values).
fn set_parameters3(instance: &mut fmi3::Instance, values: &[(String, Value)]) -> Result<()> {
    let mut arrays: Vec<(String, Vec<f64>)> = Vec::new();
    for (name, value) in values {
        let d = instance.fmu().description();
        let context = || format!("`{name}` = {value}");
        if let (base, Some(i)) = split_element(name) {
            let v = d.variable(base).with_context(context)?;
            let (fmi3::VariableKind::Float64 { start, .. }, Value::Real(x)) = (&v.kind, value)
            else {
                bail!(
                    "{}: only Float64 arrays are set element by element",
                    context()
                );
            };
            if i >= v.size() {
                bail!("{}: `{base}` has {} elements", context(), v.size());
            }
            let slot = match arrays.iter().position(|(n, _)| n == base) {
                Some(p) => p,
                None => {
                    let mut initial = start.clone();
                    initial.resize(v.size(), 0.0);
                    arrays.push((base.to_owned(), initial));
                    arrays.len() - 1
                }
            };
            arrays[slot].1[i] = *x;
            continue;
        }
        let done = match value {
            Value::Real(x) => {
                let vr = d.vr_typed(name, fmi3::VarType::Float64)?;
                instance.set_float64(&[vr], &[*x]).map_err(Into::into)
            }
            Value::Integer(x) => match d.variable(name)?.var_type() {
                fmi3::VarType::Enumeration => {
                    let vr = d.vr_typed(name, fmi3::VarType::Enumeration)?;
                    instance
                        .set_int64(&[vr], &[i64::from(*x)])
                        .map_err(Into::into)
                }
                _ => {
                    let vr = d.vr_typed(name, fmi3::VarType::Int32)?;
                    instance.set_int32(&[vr], &[*x]).map_err(Into::into)
                }
            },
            Value::Boolean(x) => {
                let vr = d.vr_typed(name, fmi3::VarType::Boolean)?;
                instance.set_boolean(&[vr], &[*x]).map_err(Into::into)
            }
            Value::String(x) => {
                let vr = d.vr_typed(name, fmi3::VarType::String)?;
                instance.set_string(&[vr], &[x.as_str()])
            }
        };
        done.map_err(anyhow::Error::from).with_context(context)?;
    }
    for (base, values) in &arrays {
        let vr = instance
            .fmu()
            .description()
            .vr_typed(base, fmi3::VarType::Float64)?;
        instance
            .set_float64(&[vr], values)
            .with_context(|| format!("`{base}` = {values:?}"))?;
    }
    Ok(())
}
