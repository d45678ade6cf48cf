//! This importer as `fmi_import`'s [`CoSimFmu`] and [`Slave`]: what a master written for
//! either standard drives an FMI 3.0 FMU through. The variables are seen under FMI 2.0-style
//! names (element `i` of the array `y` is `y[i]`, 1-based) and types (Float64 → Real, Int32 →
//! Integer); a block is an FMI 3.0 array, read or written whole in one call.

use std::ops::Range;
use std::path::Path;

use fmi_import::{
    CallError, Causality as Causality2, CoSimFmu, Error, FmiVersion, FmuState, LogBuffer, Outcome,
    Reader, Slave, SlaveOptions, Value, VarInfo, VarType as VarType2, Writer, nearest_names,
    split_element,
};

use crate::description::{Causality, VarType, Variable, VariableKind};
use crate::{Fmu, Instance, InstanceOptions};

fn var_type(t: VarType) -> Option<VarType2> {
    match t {
        VarType::Float64 => Some(VarType2::Real),
        VarType::Int32 => Some(VarType2::Integer),
        VarType::Boolean => Some(VarType2::Boolean),
        VarType::String => Some(VarType2::String),
        VarType::Enumeration => Some(VarType2::Enumeration),
        VarType::Other => None,
    }
}

fn causality(c: Causality) -> Causality2 {
    match c {
        Causality::Parameter => Causality2::Parameter,
        Causality::CalculatedParameter => Causality2::CalculatedParameter,
        Causality::Input => Causality2::Input,
        Causality::Output => Causality2::Output,
        Causality::Independent => Causality2::Independent,
        // Not settable by a master's run, like a local.
        Causality::StructuralParameter | Causality::Local => Causality2::Local,
    }
}

/// The FMI 2.0-style name of element `i` (0-based) of a variable.
fn element_name(v: &Variable, i: usize) -> String {
    if v.shape.is_empty() {
        v.name.clone()
    } else {
        format!("{}[{}]", v.name, i + 1)
    }
}

fn info(v: &Variable, name: String) -> Option<VarInfo> {
    let (min, max) = match &v.kind {
        VariableKind::Float64 { min, max, .. } => (*min, *max),
        VariableKind::Int32 { min, max, .. } => (min.map(f64::from), max.map(f64::from)),
        VariableKind::Enumeration { min, max, .. } => {
            (min.map(|m| m as f64), max.map(|m| m as f64))
        }
        _ => (None, None),
    };
    Some(VarInfo {
        name,
        var_type: var_type(v.var_type())?,
        causality: causality(v.causality),
        min,
        max,
    })
}

impl Fmu {
    /// The value reference of a whole block (`y`, 12 values): the Float64 array of that name,
    /// which must have `len` elements (a scalar is a block of one).
    fn block(&self, base: &str, len: usize) -> Result<u32, Error> {
        let v = self.description().variable(base)?;
        let size = if v.shape.is_empty() { 1 } else { v.size() };
        if v.var_type() != VarType::Float64 || size != len {
            return Err(Error::WrongType {
                name: base.to_owned(),
                model: self.description().model_name.clone(),
                expected: format!("a Float64 of {len} value(s)"),
                found: format!("a {} of {size} value(s)", v.var_type()),
            });
        }
        Ok(v.value_reference)
    }
}

impl CoSimFmu for Fmu {
    fn fmi_version(&self) -> FmiVersion {
        FmiVersion::Fmi3
    }

    fn path(&self) -> &Path {
        Fmu::path(self)
    }

    fn model_name(&self) -> &str {
        &self.description().model_name
    }

    fn token(&self) -> &str {
        &self.description().instantiation_token
    }

    fn resource_dir(&self) -> &Path {
        Fmu::resource_dir(self)
    }

    fn variables(&self) -> Vec<VarInfo> {
        self.description()
            .variables
            .iter()
            .flat_map(|v| (0..v.size()).filter_map(move |i| info(v, element_name(v, i))))
            .collect()
    }

    fn variable(&self, name: &str) -> Result<VarInfo, Error> {
        let d = self.description();
        let unknown = || {
            let names: Vec<String> = self.variables().into_iter().map(|v| v.name).collect();
            Error::UnknownVariable {
                name: name.to_owned(),
                model: d.model_name.clone(),
                suggestions: nearest_names(name, names.iter().map(String::as_str)),
            }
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
        info(v, element_name(v, i)).ok_or_else(|| Error::WrongType {
            name: name.to_owned(),
            model: d.model_name.clone(),
            expected: "a type a master sets or reads".into(),
            found: v.var_type().to_string(),
        })
    }

    fn reader(&self, blocks: &[(&str, usize)]) -> Result<Reader, Error> {
        let vrs = blocks
            .iter()
            .map(|&(base, len)| self.block(base, len))
            .collect::<Result<_, _>>()?;
        Ok(Reader::new(vrs, blocks.iter().map(|b| b.1).sum()))
    }

    fn writer(&self, inputs: &[(&str, usize, Range<usize>)]) -> Result<Writer, Error> {
        let blocks = inputs
            .iter()
            .map(|(base, len, range)| Ok((vec![self.block(base, *len)?], range.clone())))
            .collect::<Result<_, Error>>()?;
        Ok(Writer::new(blocks))
    }

    fn instantiate(&self, name: &str, options: &SlaveOptions) -> Result<Box<dyn Slave>, Error> {
        let options = InstanceOptions {
            logging_on: options.logging_on,
            visible: options.visible,
            echo: options.echo.clone(),
            max_messages: options.max_messages,
            ..Default::default()
        };
        Ok(Box::new(Instantiated {
            instance: self.instantiate_with(name, &options)?,
            experiment: (None, 0.0, None),
        }))
    }
}

/// An FMI 3.0 instance as a [`Slave`]: the experiment given to [`Slave::setup`] is kept for
/// `fmi3EnterInitializationMode`, which takes it.
struct Instantiated {
    instance: Instance,
    experiment: (Option<f64>, f64, Option<f64>),
}

/// Scalars by name; the elements `name[i]` of an array gathered and the array set in one call
/// (the elements not given keep the description's start values).
fn set_parameters(instance: &mut Instance, values: &[(String, Value)]) -> Result<(), Error> {
    let fail = |name: &str, value: String, e: Error| Error::Parameter {
        name: name.to_owned(),
        value,
        source: Box::new(e),
    };
    let mut arrays: Vec<(String, Vec<f64>)> = Vec::new();
    let fmu = instance.fmu().clone();
    let d = fmu.description();
    for (name, value) in values {
        let context = |e: Error| fail(name, value.to_string(), e);
        if let (base, Some(i)) = split_element(name) {
            let v = d.variable(base).map_err(context)?;
            let (VariableKind::Float64 { start, .. }, Value::Real(x)) = (&v.kind, value) else {
                return Err(context(Error::WrongType {
                    name: name.clone(),
                    model: d.model_name.clone(),
                    expected:
                        "an element of a Float64 array (only those are set element by element)"
                            .into(),
                    found: format!("an element of a {}", v.var_type()),
                }));
            };
            if i >= v.size() {
                return Err(context(Error::UnknownVariable {
                    name: name.clone(),
                    model: d.model_name.clone(),
                    suggestions: vec![format!("{base}[{}]", v.size())],
                }));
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
        let done: Result<Outcome, Error> = (|| match value {
            Value::Real(x) => {
                let vr = d.vr_typed(name, VarType::Float64)?;
                Ok(instance.set_float64(&[vr], &[*x])?)
            }
            Value::Integer(x) => match d.variable(name)?.var_type() {
                VarType::Enumeration => {
                    let vr = d.vr_typed(name, VarType::Enumeration)?;
                    Ok(instance.set_int64(&[vr], &[i64::from(*x)])?)
                }
                _ => {
                    let vr = d.vr_typed(name, VarType::Int32)?;
                    Ok(instance.set_int32(&[vr], &[*x])?)
                }
            },
            Value::Boolean(x) => {
                let vr = d.vr_typed(name, VarType::Boolean)?;
                Ok(instance.set_boolean(&[vr], &[*x])?)
            }
            Value::String(x) => {
                let vr = d.vr_typed(name, VarType::String)?;
                instance.set_string(&[vr], &[x.as_str()])
            }
        })();
        done.map_err(context)?;
    }
    for (base, values) in &arrays {
        let vr = d.vr_typed(base, VarType::Float64)?;
        instance
            .set_float64(&[vr], values)
            .map_err(|e| fail(base, format!("{values:?}"), e.into()))?;
    }
    Ok(())
}

impl Slave for Instantiated {
    fn setup(
        &mut self,
        tolerance: Option<f64>,
        start: f64,
        stop: Option<f64>,
    ) -> Result<(), CallError> {
        self.experiment = (tolerance, start, stop);
        Ok(())
    }

    fn set_parameters(&mut self, values: &[(String, Value)]) -> Result<(), Error> {
        set_parameters(&mut self.instance, values)
    }

    fn get_string(&mut self, name: &str) -> Result<String, Error> {
        let vr = self
            .instance
            .fmu()
            .description()
            .vr_typed(name, VarType::String)?;
        let values = self.instance.get_string(&[vr], 1)?;
        Ok(values.into_iter().next().unwrap_or_default())
    }

    fn initialize(&mut self) -> Result<(), CallError> {
        let (tolerance, start, stop) = self.experiment;
        self.instance
            .enter_initialization_mode(tolerance, start, stop)?;
        self.instance.exit_initialization_mode()?;
        Ok(())
    }

    #[inline]
    fn read(&mut self, reader: &Reader, out: &mut [f64]) -> Result<(), CallError> {
        self.instance.get_float64(reader.vrs(), out).map(drop)
    }

    #[inline]
    fn write(&mut self, writer: &Writer, source: &[f64]) -> Result<(), CallError> {
        for (vrs, range) in writer.blocks() {
            self.instance.set_float64(vrs, &source[range.clone()])?;
        }
        Ok(())
    }

    #[inline]
    fn do_step(&mut self, t: f64, h: f64) -> Result<Outcome, CallError> {
        self.instance.do_step(t, h).map(|r| r.outcome)
    }

    fn terminate(&mut self) -> Result<Outcome, CallError> {
        self.instance.terminate()
    }

    fn reset(&mut self) -> Result<Outcome, CallError> {
        self.instance.reset()
    }

    fn log(&self) -> &LogBuffer {
        self.instance.log()
    }

    fn get_fmu_state(&mut self) -> Result<FmuState, Error> {
        self.instance.get_fmu_state()
    }

    fn set_fmu_state(&mut self, state: &FmuState) -> Result<Outcome, Error> {
        self.instance.set_fmu_state(state)
    }

    fn free_fmu_state(&mut self, state: FmuState) -> Result<Outcome, Error> {
        self.instance.free_fmu_state(state)
    }

    fn serialize_fmu_state(&mut self, state: &FmuState) -> Result<Vec<u8>, Error> {
        self.instance.serialize_fmu_state(state)
    }

    fn deserialize_fmu_state(&mut self, bytes: &[u8]) -> Result<FmuState, Error> {
        self.instance.deserialize_fmu_state(bytes)
    }
}
