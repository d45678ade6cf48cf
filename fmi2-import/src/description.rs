//! The typed `modelDescription.xml` of an FMI 2.0 Co-Simulation FMU, its parser, and the
//! name → value-reference lookups. The element tree, the attribute errors, the types and
//! enumerations both standards share are `fmi_import`'s.

use std::collections::HashMap;
use std::path::Path;

use fmi_import::xml::{
    self, Element, INT, flag, invalid, optional, optional_bool, optional_real, parse_enum, required,
};
use fmi_import::{
    Causality, DefaultExperiment, DescriptionError, Error, Expected, Initial, VarType, Variability,
    nearest_names,
};

/// An FMI 2.0 value reference.
pub type ValueReference = u32;

/// `modelDescription.xml`, as far as a Co-Simulation master needs it.
#[derive(Debug, Clone, PartialEq)]
pub struct ModelDescription {
    /// Always `"2.0"` (anything else is rejected).
    pub fmi_version: String,
    /// `modelName`.
    pub model_name: String,
    /// `guid`, passed to `fmi2Instantiate`.
    pub guid: String,
    /// `description`.
    pub description: Option<String>,
    /// `generationTool`.
    pub generation_tool: Option<String>,
    /// `<CoSimulation>`.
    pub co_simulation: CoSimulation,
    /// True when a `<ModelExchange>` element is present too (this importer ignores it).
    pub has_model_exchange: bool,
    /// `<DefaultExperiment>`, if any.
    pub default_experiment: Option<DefaultExperiment>,
    /// `<ModelVariables>`, in document order (`ModelStructure` indices are 1-based into this).
    pub variables: Vec<ScalarVariable>,
    /// `<ModelStructure>`.
    pub model_structure: ModelStructure,
    by_name: HashMap<String, usize>,
}

/// `<CoSimulation>` attributes (FMI 2.0 §4.3.1), with the standard's defaults.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct CoSimulation {
    /// The binary is `binaries/<platform>/<model_identifier>.so`.
    pub model_identifier: String,
    #[allow(missing_docs)]
    pub needs_execution_tool: bool,
    #[allow(missing_docs)]
    pub can_handle_variable_communication_step_size: bool,
    #[allow(missing_docs)]
    pub can_interpolate_inputs: bool,
    #[allow(missing_docs)]
    pub max_output_derivative_order: u32,
    /// Spelled `canRunAsynchronuously` in the standard.
    pub can_run_asynchronuously: bool,
    #[allow(missing_docs)]
    pub can_be_instantiated_only_once_per_process: bool,
    #[allow(missing_docs)]
    pub can_not_use_memory_management_functions: bool,
    #[allow(missing_docs)]
    pub can_get_and_set_fmu_state: bool,
    #[allow(missing_docs)]
    pub can_serialize_fmu_state: bool,
    #[allow(missing_docs)]
    pub provides_directional_derivative: bool,
}

/// One `<ScalarVariable>`.
#[derive(Debug, Clone, PartialEq)]
pub struct ScalarVariable {
    /// `name`, unique in the model.
    pub name: String,
    /// `valueReference`.
    pub value_reference: ValueReference,
    /// `description`.
    pub description: Option<String>,
    /// `causality` (default `local`).
    pub causality: Causality,
    /// `variability` (default `continuous`).
    pub variability: Variability,
    /// `initial` as declared (None when absent: the standard then implies one from
    /// causality and variability).
    pub initial: Option<Initial>,
    /// The type element and its attributes.
    pub kind: VariableKind,
}

impl ScalarVariable {
    /// The variable's type.
    pub fn var_type(&self) -> VarType {
        self.kind.var_type()
    }

    /// `unit` of a Real (from the variable, else from its `declaredType`).
    pub fn unit(&self) -> Option<&str> {
        match &self.kind {
            VariableKind::Real { unit, .. } => unit.as_deref(),
            _ => None,
        }
    }
}

/// The type element of a `<ScalarVariable>` with the attributes a master uses.
#[derive(Debug, Clone, PartialEq)]
pub enum VariableKind {
    /// `<Real>`
    Real {
        /// `declaredType`
        declared_type: Option<String>,
        /// `start`
        start: Option<f64>,
        /// `unit`, or the declared type's unit when the variable gives none.
        unit: Option<String>,
        /// `min`
        min: Option<f64>,
        /// `max`
        max: Option<f64>,
        /// `nominal`
        nominal: Option<f64>,
        /// `derivative`: 1-based index of the state this is the derivative of.
        derivative: Option<u32>,
    },
    /// `<Integer>`
    Integer {
        /// `declaredType`
        declared_type: Option<String>,
        /// `start`
        start: Option<i32>,
        /// `min`
        min: Option<i32>,
        /// `max`
        max: Option<i32>,
    },
    /// `<Boolean>`
    Boolean {
        /// `declaredType`
        declared_type: Option<String>,
        /// `start`
        start: Option<bool>,
    },
    /// `<String>`
    String {
        /// `declaredType`
        declared_type: Option<String>,
        /// `start`
        start: Option<String>,
    },
    /// `<Enumeration>` (set and got through the Integer functions)
    Enumeration {
        /// `declaredType` (required for enumerations)
        declared_type: String,
        /// `start`
        start: Option<i32>,
        /// `min`
        min: Option<i32>,
        /// `max`
        max: Option<i32>,
    },
}

impl VariableKind {
    /// The plain type.
    pub fn var_type(&self) -> VarType {
        match self {
            VariableKind::Real { .. } => VarType::Real,
            VariableKind::Integer { .. } => VarType::Integer,
            VariableKind::Boolean { .. } => VarType::Boolean,
            VariableKind::String { .. } => VarType::String,
            VariableKind::Enumeration { .. } => VarType::Enumeration,
        }
    }
}

/// `<ModelStructure>`: each list holds `<Unknown>` elements.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct ModelStructure {
    /// `<Outputs>`
    pub outputs: Vec<Unknown>,
    /// `<Derivatives>`
    pub derivatives: Vec<Unknown>,
    /// `<InitialUnknowns>`
    pub initial_unknowns: Vec<Unknown>,
}

/// `<Unknown index=… dependencies=…>`.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Unknown {
    /// 1-based index into [`ModelDescription::variables`].
    pub index: usize,
    /// `dependencies` (1-based indices); None when the attribute is absent (depends on all).
    pub dependencies: Option<Vec<usize>>,
}

impl ModelDescription {
    /// Parses `modelDescription.xml` text. Errors name the element, attribute and line.
    pub fn parse(text: &str) -> Result<Self, DescriptionError> {
        let root = xml::parse(text)?;
        from_root(&root)
    }

    /// Reads and parses a `modelDescription.xml` file.
    pub fn from_file(path: impl AsRef<Path>) -> Result<Self, Error> {
        xml::read_description(path.as_ref(), path.as_ref().display(), Self::parse)
    }

    /// The variable with this name.
    pub fn variable(&self, name: &str) -> Result<&ScalarVariable, Error> {
        match self.by_name.get(name) {
            Some(&i) => Ok(&self.variables[i]),
            None => Err(Error::UnknownVariable {
                name: name.to_owned(),
                model: self.model_name.clone(),
                suggestions: self.suggestions(name),
            }),
        }
    }

    /// Value reference of the variable with this name, whatever its type.
    pub fn vr(&self, name: &str) -> Result<ValueReference, Error> {
        self.variable(name).map(|v| v.value_reference)
    }

    /// Value reference of a variable that must have type `expected`.
    /// (`Enumeration` and `Integer` are distinct here even though both use the Integer calls.)
    pub fn vr_typed(&self, name: &str, expected: VarType) -> Result<ValueReference, Error> {
        let v = self.variable(name)?;
        if v.var_type() == expected {
            Ok(v.value_reference)
        } else {
            Err(Error::WrongType {
                name: name.to_owned(),
                model: self.model_name.clone(),
                expected: expected.to_string(),
                found: v.var_type().to_string(),
            })
        }
    }

    /// Value reference of a Real variable.
    pub fn vr_real(&self, name: &str) -> Result<ValueReference, Error> {
        self.vr_typed(name, VarType::Real)
    }

    /// Value reference of an Integer variable.
    pub fn vr_integer(&self, name: &str) -> Result<ValueReference, Error> {
        self.vr_typed(name, VarType::Integer)
    }

    /// Value reference of a Boolean variable.
    pub fn vr_boolean(&self, name: &str) -> Result<ValueReference, Error> {
        self.vr_typed(name, VarType::Boolean)
    }

    /// Value reference of a String variable.
    pub fn vr_string(&self, name: &str) -> Result<ValueReference, Error> {
        self.vr_typed(name, VarType::String)
    }

    /// Value references of several Real variables, in order (e.g. `Omega[1]`…`Omega[8]`),
    /// ready for [`Instance::get_real`](crate::Instance::get_real).
    pub fn vrs_real<S: AsRef<str>>(&self, names: &[S]) -> Result<Vec<ValueReference>, Error> {
        names.iter().map(|n| self.vr_real(n.as_ref())).collect()
    }

    /// Checks every expected connection at once and reports every mismatch (unknown name,
    /// wrong type, wrong causality) in one [`Error::Connections`].
    pub fn check_connections(&self, expected: &[Expected<'_>]) -> Result<(), Error> {
        fmi_import::description::check_connections(
            &self.model_name,
            expected,
            |name| {
                let v = &self.variables[*self.by_name.get(name)?];
                Some((v.var_type(), v.causality))
            },
            || self.variables.iter().map(|v| v.name.clone()).collect(),
        )
    }

    /// The variables listed in `<ModelStructure><Outputs>`.
    pub fn outputs(&self) -> impl Iterator<Item = &ScalarVariable> {
        self.model_structure
            .outputs
            .iter()
            .map(|u| &self.variables[u.index - 1])
    }

    /// Variables of a given causality, in document order.
    pub fn variables_with(&self, causality: Causality) -> impl Iterator<Item = &ScalarVariable> {
        self.variables
            .iter()
            .filter(move |v| v.causality == causality)
    }

    /// Up to three names within a small edit distance (or sharing the part before `[`).
    fn suggestions(&self, name: &str) -> Vec<String> {
        nearest_names(name, self.variables.iter().map(|v| v.name.as_str()))
    }
}

// ---------------------------------------------------------------------------------------
// Parsing
// ---------------------------------------------------------------------------------------

fn from_root(root: &Element) -> Result<ModelDescription, DescriptionError> {
    if root.name != "fmiModelDescription" {
        return Err(DescriptionError::WrongRoot {
            found: root.name.clone(),
            line: root.line,
        });
    }
    let fmi_version = required(root, "fmiVersion")?;
    if fmi_version.trim() != "2.0" {
        return Err(DescriptionError::UnsupportedVersion {
            found: fmi_version.to_owned(),
            line: root.line,
            standard: "FMI 2.0",
            version: "2.0",
        });
    }
    let model_name = required(root, "modelName")?.to_owned();
    let guid = required(root, "guid")?.to_owned();

    let co_simulation = match root.child("CoSimulation") {
        Some(cs) => parse_co_simulation(cs)?,
        None => {
            return Err(DescriptionError::NoCoSimulation {
                model_name,
                standard: "FMI 2.0",
            });
        }
    };

    let default_experiment = DefaultExperiment::of(root)?;

    let type_units = parse_type_definitions(root)?;

    let mut variables = Vec::new();
    let mut by_name = HashMap::new();
    let mut lines: HashMap<String, usize> = HashMap::new();
    if let Some(model_variables) = root.child("ModelVariables") {
        for sv in model_variables.children_named("ScalarVariable") {
            let variable = parse_scalar_variable(sv, &type_units)?;
            if let Some(&first_line) = lines.get(&variable.name) {
                return Err(DescriptionError::DuplicateName {
                    name: variable.name,
                    line: sv.line,
                    first_line,
                });
            }
            lines.insert(variable.name.clone(), sv.line);
            by_name.insert(variable.name.clone(), variables.len());
            variables.push(variable);
        }
    }

    let model_structure = match root.child("ModelStructure") {
        Some(ms) => parse_model_structure(ms, variables.len())?,
        None => {
            return Err(DescriptionError::MissingElement {
                element: root.name.clone(),
                expected: "a <ModelStructure> element",
                line: root.line,
            });
        }
    };
    if let Some(ms) = root.child("ModelStructure") {
        check_outputs(ms, &model_structure, &variables)?;
    }

    Ok(ModelDescription {
        fmi_version: fmi_version.trim().to_owned(),
        model_name,
        guid,
        description: root.attr("description").map(str::to_owned),
        generation_tool: root.attr("generationTool").map(str::to_owned),
        co_simulation,
        has_model_exchange: root.child("ModelExchange").is_some(),
        default_experiment,
        variables,
        model_structure,
        by_name,
    })
}

fn parse_co_simulation(cs: &Element) -> Result<CoSimulation, DescriptionError> {
    let model_identifier = xml::model_identifier(cs)?;
    Ok(CoSimulation {
        model_identifier: model_identifier.to_owned(),
        needs_execution_tool: flag(cs, "needsExecutionTool")?,
        can_handle_variable_communication_step_size: flag(
            cs,
            "canHandleVariableCommunicationStepSize",
        )?,
        can_interpolate_inputs: flag(cs, "canInterpolateInputs")?,
        max_output_derivative_order: optional(
            cs,
            "maxOutputDerivativeOrder",
            "an unsigned integer",
        )?
        .unwrap_or(0),
        can_run_asynchronuously: flag(cs, "canRunAsynchronuously")?,
        can_be_instantiated_only_once_per_process: flag(cs, "canBeInstantiatedOnlyOncePerProcess")?,
        can_not_use_memory_management_functions: flag(cs, "canNotUseMemoryManagementFunctions")?,
        can_get_and_set_fmu_state: flag(cs, "canGetAndSetFMUstate")?,
        can_serialize_fmu_state: flag(cs, "canSerializeFMUstate")?,
        provides_directional_derivative: flag(cs, "providesDirectionalDerivative")?,
    })
}

/// `SimpleType name` → unit of its `<Real>`, so variables can inherit it.
fn parse_type_definitions(
    root: &Element,
) -> Result<HashMap<String, Option<String>>, DescriptionError> {
    let mut units = HashMap::new();
    if let Some(defs) = root.child("TypeDefinitions") {
        for st in defs.children_named("SimpleType") {
            let name = required(st, "name")?;
            let unit = st
                .child("Real")
                .and_then(|r| r.attr("unit"))
                .map(str::to_owned);
            units.insert(name.to_owned(), unit);
        }
    }
    Ok(units)
}

fn parse_scalar_variable(
    sv: &Element,
    type_units: &HashMap<String, Option<String>>,
) -> Result<ScalarVariable, DescriptionError> {
    let name = required(sv, "name")?.to_owned();
    let vr_text = required(sv, "valueReference")?;
    let value_reference: ValueReference = vr_text
        .trim()
        .parse()
        .map_err(|_| invalid(sv, "valueReference", vr_text, "an unsigned 32-bit integer"))?;
    let causality = parse_enum(sv, "causality", Causality::EXPECTED)?.unwrap_or(Causality::Local);
    let variability =
        parse_enum(sv, "variability", Variability::EXPECTED)?.unwrap_or(Variability::Continuous);
    let initial = parse_enum(sv, "initial", Initial::EXPECTED)?;

    let type_element = sv
        .children
        .iter()
        .find(|c| {
            matches!(
                c.name.as_str(),
                "Real" | "Integer" | "Boolean" | "String" | "Enumeration"
            )
        })
        .ok_or_else(|| DescriptionError::MissingElement {
            element: sv.label(),
            expected: "a type element (<Real>, <Integer>, <Boolean>, <String> or <Enumeration>)",
            line: sv.line,
        })?;
    let t = type_element;
    let declared_type = t.attr("declaredType").map(str::to_owned);
    let kind = match t.name.as_str() {
        "Real" => VariableKind::Real {
            start: optional_real(t, "start")?,
            unit: t.attr("unit").map(str::to_owned).or_else(|| {
                declared_type
                    .as_ref()
                    .and_then(|d| type_units.get(d).cloned().flatten())
            }),
            min: optional_real(t, "min")?,
            max: optional_real(t, "max")?,
            nominal: optional_real(t, "nominal")?,
            derivative: optional(t, "derivative", "a 1-based variable index")?,
            declared_type,
        },
        "Integer" => VariableKind::Integer {
            start: optional(t, "start", INT)?,
            min: optional(t, "min", INT)?,
            max: optional(t, "max", INT)?,
            declared_type,
        },
        "Boolean" => VariableKind::Boolean {
            start: optional_bool(t, "start")?,
            declared_type,
        },
        "String" => VariableKind::String {
            start: t.attr("start").map(str::to_owned),
            declared_type,
        },
        _ => VariableKind::Enumeration {
            declared_type: required(t, "declaredType")?.to_owned(),
            start: optional(t, "start", INT)?,
            min: optional(t, "min", INT)?,
            max: optional(t, "max", INT)?,
        },
    };

    Ok(ScalarVariable {
        name,
        value_reference,
        description: sv.attr("description").map(str::to_owned),
        causality,
        variability,
        initial,
        kind,
    })
}

fn parse_unknowns(list: Option<&Element>, count: usize) -> Result<Vec<Unknown>, DescriptionError> {
    let Some(list) = list else {
        return Ok(Vec::new());
    };
    let expected = format!("a variable index in 1..={count}");
    let in_range = |u: &Element, attribute: &str, text: &str| -> Result<usize, DescriptionError> {
        match text.parse::<usize>() {
            Ok(i) if (1..=count).contains(&i) => Ok(i),
            _ => Err(invalid(u, attribute, text, &expected)),
        }
    };
    list.children_named("Unknown")
        .map(|u| {
            let index = in_range(u, "index", required(u, "index")?.trim())?;
            let dependencies = u
                .attr("dependencies")
                .map(|deps| {
                    deps.split_whitespace()
                        .map(|d| in_range(u, "dependencies", d))
                        .collect::<Result<Vec<_>, _>>()
                })
                .transpose()?;
            Ok(Unknown {
                index,
                dependencies,
            })
        })
        .collect()
}

fn parse_model_structure(ms: &Element, count: usize) -> Result<ModelStructure, DescriptionError> {
    Ok(ModelStructure {
        outputs: parse_unknowns(ms.child("Outputs"), count)?,
        derivatives: parse_unknowns(ms.child("Derivatives"), count)?,
        initial_unknowns: parse_unknowns(ms.child("InitialUnknowns"), count)?,
    })
}

/// FMI 2.0 §2.2.8: `<Outputs>` lists variables with causality `output`. (That it lists
/// *all* of them is not enforced: exporters get this wrong and a master does not need it.)
fn check_outputs(
    ms: &Element,
    structure: &ModelStructure,
    variables: &[ScalarVariable],
) -> Result<(), DescriptionError> {
    let outputs = ms.child("Outputs");
    for (u, element) in structure
        .outputs
        .iter()
        .zip(outputs.iter().flat_map(|o| o.children_named("Unknown")))
    {
        let v = &variables[u.index - 1];
        if v.causality != Causality::Output {
            return Err(invalid(
                element,
                "index",
                &u.index.to_string(),
                &format!(
                    "an output variable (variable {} `{}` has causality {})",
                    u.index, v.name, v.causality
                ),
            ));
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use fmi_import::Mismatch;

    const DOC: &str = r#"<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="demo" guid="{abc}" generationTool="hand">
  <CoSimulation modelIdentifier="demo" canHandleVariableCommunicationStepSize="true"
                canGetAndSetFMUstate="1" maxOutputDerivativeOrder="0"/>
  <UnitDefinitions><Unit name="rad/s"/></UnitDefinitions>
  <TypeDefinitions>
    <SimpleType name="AngularVelocity"><Real unit="rad/s"/></SimpleType>
    <SimpleType name="Mode">
      <Enumeration><Item name="a" value="1"/><Item name="b" value="2"/></Enumeration>
    </SimpleType>
  </TypeDefinitions>
  <DefaultExperiment startTime="0" stopTime="INF" stepSize="1e-3"/>
  <ModelVariables>
    <ScalarVariable name="Omega[1]" valueReference="10" causality="input">
      <Real declaredType="AngularVelocity" start="448"/>
    </ScalarVariable>
    <ScalarVariable name="Omega[2]" valueReference="11" causality="input">
      <Real declaredType="AngularVelocity" unit="1/s" start="448"/>
    </ScalarVariable>
    <ScalarVariable name="y" valueReference="0" causality="output" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="n" valueReference="1" causality="parameter" variability="fixed">
      <Integer start="-3" min="-10"/>
    </ScalarVariable>
    <ScalarVariable name="on" valueReference="0" causality="input" variability="discrete">
      <Boolean start="true"/>
    </ScalarVariable>
    <ScalarVariable name="label" valueReference="0" causality="parameter" variability="fixed">
      <String start="a &amp; b"/>
    </ScalarVariable>
    <ScalarVariable name="mode" valueReference="2" causality="parameter" variability="fixed">
      <Enumeration declaredType="Mode" start="2"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs><Unknown index="3" dependencies="1 2"/></Outputs>
    <InitialUnknowns><Unknown index="3"/></InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
"#;

    #[test]
    fn parses_every_variable_type_and_attribute() {
        let md = ModelDescription::parse(DOC).unwrap();
        assert_eq!(md.model_name, "demo");
        assert_eq!(md.guid, "{abc}");
        assert_eq!(md.generation_tool.as_deref(), Some("hand"));
        assert!(md.co_simulation.can_handle_variable_communication_step_size);
        assert!(md.co_simulation.can_get_and_set_fmu_state);
        assert!(!md.co_simulation.can_serialize_fmu_state);
        let de = md.default_experiment.unwrap();
        assert_eq!(de.stop_time, Some(f64::INFINITY));
        assert_eq!(de.step_size, Some(1e-3));
        assert_eq!(md.variables.len(), 7);

        let omega1 = md.variable("Omega[1]").unwrap();
        assert_eq!(omega1.value_reference, 10);
        assert_eq!(omega1.causality, Causality::Input);
        assert_eq!(omega1.variability, Variability::Continuous);
        assert_eq!(
            omega1.unit(),
            Some("rad/s"),
            "unit inherited from declaredType"
        );
        assert_eq!(md.variable("Omega[2]").unwrap().unit(), Some("1/s"));

        let y = md.variable("y").unwrap();
        assert_eq!(y.initial, Some(Initial::Calculated));
        assert!(matches!(y.kind, VariableKind::Real { start: None, .. }));
        assert!(matches!(
            md.variable("n").unwrap().kind,
            VariableKind::Integer {
                start: Some(-3),
                min: Some(-10),
                ..
            }
        ));
        assert!(matches!(
            md.variable("on").unwrap().kind,
            VariableKind::Boolean {
                start: Some(true),
                ..
            }
        ));
        assert_eq!(
            md.variable("label").unwrap().kind,
            VariableKind::String {
                declared_type: None,
                start: Some("a & b".into())
            }
        );
        assert_eq!(
            md.variable("mode").unwrap().var_type(),
            VarType::Enumeration
        );

        assert_eq!(md.model_structure.outputs.len(), 1);
        assert_eq!(md.model_structure.outputs[0].dependencies, Some(vec![1, 2]));
        assert_eq!(md.outputs().next().unwrap().name, "y");
        assert_eq!(md.model_structure.initial_unknowns[0].dependencies, None);
    }

    #[test]
    fn typed_lookup_distinguishes_types() {
        let md = ModelDescription::parse(DOC).unwrap();
        assert_eq!(md.vr_real("Omega[2]").unwrap(), 11);
        assert_eq!(
            md.vrs_real(&["Omega[1]", "Omega[2]"]).unwrap(),
            vec![10, 11]
        );
        assert_eq!(md.vr_boolean("on").unwrap(), 0);
        assert_eq!(md.vr_string("label").unwrap(), 0);
        let err = md.vr_real("n").unwrap_err();
        assert!(
            matches!(
                err,
                Error::WrongType { ref expected, ref found, .. }
                    if expected == "Real" && found == "Integer"
            ),
            "{err}"
        );
        assert!(matches!(
            md.vr_integer("mode"),
            Err(Error::WrongType { .. })
        ));
    }

    #[test]
    fn unknown_name_suggests_neighbours() {
        let md = ModelDescription::parse(DOC).unwrap();
        let err = md.vr("Omega[9]").unwrap_err();
        let text = err.to_string();
        assert!(text.contains("no variable `Omega[9]`"), "{text}");
        assert!(text.contains("`Omega[1]`"), "{text}");
    }

    #[test]
    fn missing_attribute_names_element_and_line() {
        let doc = DOC.replace(r#"name="n" valueReference="1""#, r#"name="n""#);
        let err = ModelDescription::parse(&doc).unwrap_err();
        assert_eq!(
            err,
            DescriptionError::MissingAttribute {
                element: "ScalarVariable name=\"n\"".into(),
                attribute: "valueReference",
                line: 23,
            }
        );
    }

    #[test]
    fn bad_values_are_rejected_with_their_attribute() {
        let cases = [
            (
                r#"valueReference="10""#,
                r#"valueReference="ten""#,
                "valueReference",
            ),
            (
                r#"causality="input">"#,
                r#"causality="inlet">"#,
                "causality",
            ),
            (r#"start="-3""#, r#"start="-3.5""#, "start"),
            (r#"index="3" dependencies="1 2""#, r#"index="9""#, "index"),
            (r#"index="3" dependencies="1 2""#, r#"index="1""#, "index"),
            (
                r#"canGetAndSetFMUstate="1""#,
                r#"canGetAndSetFMUstate="yes""#,
                "canGetAndSetFMUstate",
            ),
        ];
        for (from, to, attribute) in cases {
            let doc = DOC.replacen(from, to, 1);
            assert_ne!(doc, DOC, "{from}");
            match ModelDescription::parse(&doc) {
                Err(DescriptionError::InvalidAttribute { attribute: a, .. }) => {
                    assert_eq!(a, attribute, "{to}")
                }
                other => panic!("{to}: {other:?}"),
            }
        }
    }

    #[test]
    fn version_and_interface_are_checked() {
        let doc = DOC.replace(r#"fmiVersion="2.0""#, r#"fmiVersion="3.0""#);
        assert!(matches!(
            ModelDescription::parse(&doc),
            Err(DescriptionError::UnsupportedVersion { found, line: 2, .. }) if found == "3.0"
        ));
        let start = DOC.find("<CoSimulation").unwrap();
        let end = DOC.find("<UnitDefinitions>").unwrap();
        let doc = format!("{}{}", &DOC[..start], &DOC[end..]);
        assert!(matches!(
            ModelDescription::parse(&doc),
            Err(DescriptionError::NoCoSimulation { .. })
        ));
        let doc = DOC.replace(r#"modelIdentifier="demo""#, r#"modelIdentifier="../x""#);
        assert!(matches!(
            ModelDescription::parse(&doc),
            Err(DescriptionError::InvalidAttribute { .. })
        ));
    }

    #[test]
    fn duplicate_names_are_rejected() {
        let doc = DOC.replace(r#"name="Omega[2]""#, r#"name="Omega[1]""#);
        assert!(matches!(
            ModelDescription::parse(&doc),
            Err(DescriptionError::DuplicateName {
                line: 17,
                first_line: 14,
                ..
            })
        ));
    }

    #[test]
    fn connection_check_reports_every_mismatch() {
        let md = ModelDescription::parse(DOC).unwrap();
        md.check_connections(&[Expected::real_input("Omega[1]"), Expected::real_output("y")])
            .unwrap();
        let err = md
            .check_connections(&[
                Expected::real_input("Omega[1]"),
                Expected::real_input("y"),
                Expected::new("n", VarType::Real, Causality::Input),
                Expected::real_output("z"),
            ])
            .unwrap_err();
        let Error::Connections { mismatches, .. } = &err else {
            panic!("{err}")
        };
        assert_eq!(mismatches.len(), 4, "{err}");
        assert!(matches!(&mismatches[0], Mismatch::Causality { name, .. } if name == "y"));
        assert!(matches!(&mismatches[1], Mismatch::Type { name, .. } if name == "n"));
        assert!(matches!(&mismatches[2], Mismatch::Causality { name, .. } if name == "n"));
        assert!(matches!(&mismatches[3], Mismatch::Unknown { name, .. } if name == "z"));
    }

    #[test]
    fn byte_order_mark_and_comments_are_accepted() {
        let doc = format!(
            "\u{feff}{}",
            DOC.replacen("<ModelVariables>", "<!-- c --><ModelVariables>", 1)
        );
        assert_eq!(ModelDescription::parse(&doc).unwrap().variables.len(), 7);
    }
}
