//! This importer as `fmi_import`'s [`CoSimFmu`] and [`Slave`]: what a master written for
//! either standard drives an FMI 2.0 FMU through. Every variable is a scalar here, so a block
//! is its list of scalars and a read or write of blocks one `fmi2GetReal` / `fmi2SetReal` per
//! list.

use std::ops::Range;
use std::path::Path;

use fmi_import::{
    CallError, CoSimFmu, Error, Expected, FmiVersion, FmuState, LogBuffer, Outcome, Reader, Slave,
    SlaveOptions, Value, VarInfo, Writer, element_names,
};

use crate::description::{ScalarVariable, VariableKind};
use crate::{Fmu, Instance, InstanceOptions};

fn info(v: &ScalarVariable) -> VarInfo {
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

impl CoSimFmu for Fmu {
    fn fmi_version(&self) -> FmiVersion {
        FmiVersion::Fmi2
    }

    fn path(&self) -> &Path {
        Fmu::path(self)
    }

    fn model_name(&self) -> &str {
        &self.description().model_name
    }

    fn token(&self) -> &str {
        &self.description().guid
    }

    fn resource_dir(&self) -> &Path {
        Fmu::resource_dir(self)
    }

    fn variables(&self) -> Vec<VarInfo> {
        self.description().variables.iter().map(info).collect()
    }

    fn variable(&self, name: &str) -> Result<VarInfo, Error> {
        self.description().variable(name).map(info)
    }

    fn reader(&self, blocks: &[(&str, usize)]) -> Result<Reader, Error> {
        let vrs = self.description().vrs_real(&element_names(blocks))?;
        let total = vrs.len();
        Ok(Reader::new(vrs, total))
    }

    fn writer(&self, inputs: &[(&str, usize, Range<usize>)]) -> Result<Writer, Error> {
        let blocks = inputs
            .iter()
            .map(|(base, len, range)| {
                let vrs = self
                    .description()
                    .vrs_real(&element_names(&[(base, *len)]))?;
                Ok((vrs, range.clone()))
            })
            .collect::<Result<_, Error>>()?;
        Ok(Writer::new(blocks))
    }

    fn instantiate(&self, name: &str, options: &SlaveOptions) -> Result<Box<dyn Slave>, Error> {
        let options = InstanceOptions {
            logging_on: options.logging_on,
            categories: None,
            visible: options.visible,
            echo: options.echo.clone(),
            max_messages: options.max_messages,
        };
        Ok(Box::new(self.instantiate_with(name, &options)?))
    }

    fn check_connections(&self, expected: &[Expected<'_>]) -> Result<(), Error> {
        self.description().check_connections(expected)
    }
}

/// `name = value` with the setter of the value's type.
fn set(instance: &mut Instance, name: &str, value: &Value) -> Result<(), Error> {
    let description = instance.description();
    match value {
        Value::Real(v) => {
            let vr = description.vr_real(name)?;
            instance.set_real(&[vr], &[*v])?;
        }
        Value::Integer(v) => {
            let vr = description.vr_integer(name)?;
            instance.set_integer(&[vr], &[*v])?;
        }
        Value::Boolean(v) => {
            let vr = description.vr_boolean(name)?;
            instance.set_boolean(&[vr], &[*v])?;
        }
        Value::String(v) => {
            let vr = description.vr_string(name)?;
            instance.set_string(&[vr], &[v.as_str()])?;
        }
    }
    Ok(())
}

impl Slave for Instance {
    fn setup(
        &mut self,
        tolerance: Option<f64>,
        start: f64,
        stop: Option<f64>,
    ) -> Result<(), CallError> {
        self.setup_experiment(tolerance, start, stop).map(drop)
    }

    fn set_parameters(&mut self, values: &[(String, Value)]) -> Result<(), Error> {
        for (name, value) in values {
            set(self, name, value).map_err(|e| Error::Parameter {
                name: name.clone(),
                value: value.to_string(),
                source: Box::new(e),
            })?;
        }
        Ok(())
    }

    fn get_string(&mut self, name: &str) -> Result<String, Error> {
        let vr = self.description().vr_string(name)?;
        let mut value = [String::new()];
        Instance::get_string(self, &[vr], &mut value)?;
        let [value] = value;
        Ok(value)
    }

    fn initialize(&mut self) -> Result<(), CallError> {
        self.enter_initialization_mode()?;
        self.exit_initialization_mode()?;
        Ok(())
    }

    #[inline]
    fn read(&mut self, reader: &Reader, out: &mut [f64]) -> Result<(), CallError> {
        self.get_real(reader.vrs(), out).map(drop)
    }

    #[inline]
    fn write(&mut self, writer: &Writer, source: &[f64]) -> Result<(), CallError> {
        for (vrs, range) in writer.blocks() {
            self.set_real(vrs, &source[range.clone()])?;
        }
        Ok(())
    }

    #[inline]
    fn do_step(&mut self, t: f64, h: f64) -> Result<Outcome, CallError> {
        Instance::do_step(self, t, h)
    }

    fn terminate(&mut self) -> Result<Outcome, CallError> {
        Instance::terminate(self)
    }

    fn reset(&mut self) -> Result<Outcome, CallError> {
        Instance::reset(self)
    }

    fn log(&self) -> &LogBuffer {
        Instance::log(self)
    }

    fn get_fmu_state(&mut self) -> Result<FmuState, Error> {
        Instance::get_fmu_state(self)
    }

    fn set_fmu_state(&mut self, state: &FmuState) -> Result<Outcome, Error> {
        Instance::set_fmu_state(self, state)
    }

    fn free_fmu_state(&mut self, state: FmuState) -> Result<Outcome, Error> {
        Instance::free_fmu_state(self, state)
    }

    fn serialize_fmu_state(&mut self, state: &FmuState) -> Result<Vec<u8>, Error> {
        Instance::serialize_fmu_state(self, state)
    }

    fn deserialize_fmu_state(&mut self, bytes: &[u8]) -> Result<FmuState, Error> {
        Instance::deserialize_fmu_state(self, bytes)
    }
}
