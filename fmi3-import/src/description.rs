//! The typed `modelDescription.xml` of an FMI 3.0 Co-Simulation FMU and its parser. The
//! element tree, the attribute helpers and their errors are `fmi_import`'s (one home for how a
//! bad attribute is reported); what is FMI 3.0's own is here: the typed variable elements,
//! `<Dimension>` arrays, `instantiationToken`, `<Output valueReference=…>`.

use std::collections::HashMap;
use std::fmt;
use std::path::Path;

use fmi_import::xml::{
    self, Element, INT, flag, invalid, optional, optional_real, parse_bool, parse_enum, parse_real,
    required,
};
use fmi_import::{DefaultExperiment, DescriptionError, Error, Initial, Variability, nearest_names};

/// An FMI 3.0 value reference.
pub type ValueReference = u32;

fmi_import::xml_enum!(
    /// `causality` of an FMI 3.0 variable.
    Causality {
        StructuralParameter = "structuralParameter",
        Parameter = "parameter",
        CalculatedParameter = "calculatedParameter",
        Input = "input",
        Output = "output",
        Local = "local",
        Independent = "independent",
    }
);

/// The variable types this importer reads and writes (the others are parsed as
/// [`VarType::Other`] so that an FMU using them still loads).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum VarType {
    #[allow(missing_docs)]
    Float64,
    #[allow(missing_docs)]
    Int32,
    #[allow(missing_docs)]
    Boolean,
    #[allow(missing_docs)]
    String,
    /// FMI 3.0 enumerations are accessed with `fmi3GetInt64` / `fmi3SetInt64`.
    Enumeration,
    /// Float32, the other integer widths, Binary, Clock: declared, not accessible here.
    Other,
}

impl fmt::Display for VarType {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            VarType::Float64 => "Float64",
            VarType::Int32 => "Int32",
            VarType::Boolean => "Boolean",
            VarType::String => "String",
            VarType::Enumeration => "Enumeration",
            VarType::Other => "a type this importer does not access",
        })
    }
}

/// The type element of a variable with the attributes a master uses. `start` holds one value
/// per element (row-major) for an array, one for a scalar, none when absent.
#[derive(Debug, Clone, PartialEq)]
pub enum VariableKind {
    /// `<Float64>`
    Float64 {
        #[allow(missing_docs)]
        declared_type: Option<String>,
        #[allow(missing_docs)]
        start: Vec<f64>,
        #[allow(missing_docs)]
        unit: Option<String>,
        #[allow(missing_docs)]
        min: Option<f64>,
        #[allow(missing_docs)]
        max: Option<f64>,
    },
    /// `<Int32>`
    Int32 {
        #[allow(missing_docs)]
        declared_type: Option<String>,
        #[allow(missing_docs)]
        start: Vec<i32>,
        #[allow(missing_docs)]
        min: Option<i32>,
        #[allow(missing_docs)]
        max: Option<i32>,
    },
    /// `<Boolean>`
    Boolean {
        #[allow(missing_docs)]
        start: Vec<bool>,
    },
    /// `<String>` (start values are `<Start value=…>` children)
    String {
        #[allow(missing_docs)]
        start: Vec<String>,
    },
    /// `<Enumeration declaredType=…>`
    Enumeration {
        #[allow(missing_docs)]
        declared_type: String,
        #[allow(missing_docs)]
        start: Vec<i64>,
        #[allow(missing_docs)]
        min: Option<i64>,
        #[allow(missing_docs)]
        max: Option<i64>,
    },
    /// Any other type element, by name (`Float32`, `UInt8`, `Binary`, …).
    Other {
        /// The element name.
        element: String,
    },
}

impl VariableKind {
    /// The plain type.
    pub fn var_type(&self) -> VarType {
        match self {
            VariableKind::Float64 { .. } => VarType::Float64,
            VariableKind::Int32 { .. } => VarType::Int32,
            VariableKind::Boolean { .. } => VarType::Boolean,
            VariableKind::String { .. } => VarType::String,
            VariableKind::Enumeration { .. } => VarType::Enumeration,
            VariableKind::Other { .. } => VarType::Other,
        }
    }
}

/// One variable of `<ModelVariables>`.
#[derive(Debug, Clone, PartialEq)]
pub struct Variable {
    /// `name`, unique in the model.
    pub name: String,
    /// `valueReference`, unique in the model.
    pub value_reference: ValueReference,
    /// `description`.
    pub description: Option<String>,
    /// `causality` (default `local`).
    pub causality: Causality,
    /// `variability` (default `continuous` for Float64, `discrete` otherwise).
    pub variability: Variability,
    /// `initial` as declared.
    pub initial: Option<Initial>,
    /// The type and its attributes.
    pub kind: VariableKind,
    /// The array's extents from its `<Dimension>` elements (empty for a scalar); a dimension
    /// given by a structural parameter has that parameter's start value.
    pub shape: Vec<usize>,
}

impl Variable {
    /// The variable's type.
    pub fn var_type(&self) -> VarType {
        self.kind.var_type()
    }

    /// How many values the variable has: the product of its extents (1 for a scalar). What
    /// this variable adds to `nValues` of a get/set call.
    pub fn size(&self) -> usize {
        self.shape.iter().product()
    }
}

/// `<CoSimulation>` attributes (FMI 3.0 §4.2.1), with the standard's defaults.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
#[allow(missing_docs)]
pub struct CoSimulation {
    /// The binary is `binaries/<platform tuple>/<model_identifier>.<so|dll|dylib>`.
    pub model_identifier: String,
    pub needs_execution_tool: bool,
    pub can_be_instantiated_only_once_per_process: bool,
    pub can_get_and_set_fmu_state: bool,
    pub can_serialize_fmu_state: bool,
    pub can_handle_variable_communication_step_size: bool,
    pub has_event_mode: bool,
    pub might_return_early_from_do_step: bool,
    pub provides_intermediate_update: bool,
    pub max_output_derivative_order: u32,
}

/// `modelDescription.xml` of an FMI 3.0 Co-Simulation FMU, as far as a master needs it.
#[derive(Debug, Clone, PartialEq)]
pub struct ModelDescription {
    /// `fmiVersion` (`3.0`, or a 3.x release).
    pub fmi_version: String,
    /// `modelName`.
    pub model_name: String,
    /// `instantiationToken`, passed to `fmi3InstantiateCoSimulation`.
    pub instantiation_token: String,
    /// `description`.
    pub description: Option<String>,
    /// `generationTool`.
    pub generation_tool: Option<String>,
    /// `<CoSimulation>`.
    pub co_simulation: CoSimulation,
    /// `<DefaultExperiment>`, if any.
    pub default_experiment: Option<DefaultExperiment>,
    /// `<ModelVariables>` in document order.
    pub variables: Vec<Variable>,
    /// `<ModelStructure><Output valueReference=…>` in document order.
    pub outputs: Vec<ValueReference>,
    by_name: HashMap<String, usize>,
    by_vr: HashMap<ValueReference, usize>,
}

const TYPE_ELEMENTS: [&str; 15] = [
    "Float32",
    "Float64",
    "Int8",
    "UInt8",
    "Int16",
    "UInt16",
    "Int32",
    "UInt32",
    "Int64",
    "UInt64",
    "Boolean",
    "String",
    "Binary",
    "Enumeration",
    "Clock",
];

impl ModelDescription {
    /// Parses `modelDescription.xml` text. Errors name the element, attribute and line.
    pub fn parse(text: &str) -> Result<Self, DescriptionError> {
        from_root(&xml::parse(text)?)
    }

    /// Reads and parses a `modelDescription.xml` file.
    pub fn from_file(path: impl AsRef<Path>) -> Result<Self, Error> {
        let path = path.as_ref();
        xml::read_description(path, path.display(), Self::parse)
    }

    /// The variable with this name; an unknown name suggests close ones.
    pub fn variable(&self, name: &str) -> Result<&Variable, Error> {
        match self.by_name.get(name) {
            Some(&i) => Ok(&self.variables[i]),
            None => Err(Error::UnknownVariable {
                name: name.to_owned(),
                model: self.model_name.clone(),
                suggestions: nearest_names(name, self.variables.iter().map(|v| v.name.as_str())),
            }),
        }
    }

    /// The variable with this value reference.
    pub fn by_value_reference(&self, vr: ValueReference) -> Option<&Variable> {
        self.by_vr.get(&vr).map(|&i| &self.variables[i])
    }

    /// Value reference of a variable that must have type `expected`.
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

    /// The `nValues` a get/set of these value references must pass: the sum of the variables'
    /// sizes. An unknown reference is an error naming it.
    pub fn value_count(&self, vrs: &[ValueReference]) -> Result<usize, Error> {
        vrs.iter()
            .map(|&vr| {
                self.by_value_reference(vr)
                    .map(Variable::size)
                    .ok_or_else(|| Error::UnknownValueReference {
                        vr,
                        model: self.model_name.clone(),
                    })
            })
            .sum()
    }
}

fn from_root(root: &Element) -> Result<ModelDescription, DescriptionError> {
    if root.name != "fmiModelDescription" {
        return Err(DescriptionError::WrongRoot {
            found: root.name.clone(),
            line: root.line,
        });
    }
    let fmi_version = required(root, "fmiVersion")?.trim();
    if !fmi_version.starts_with("3.") {
        return Err(invalid(
            root,
            "fmiVersion",
            fmi_version,
            "\"3.0\" (this importer reads FMI 3.0; FMI 2.0 FMUs go through fmi2_import)",
        ));
    }
    let model_name = required(root, "modelName")?.to_owned();
    let instantiation_token = required(root, "instantiationToken")?.to_owned();
    let Some(cs) = root.child("CoSimulation") else {
        return Err(DescriptionError::MissingElement {
            element: format!("fmiModelDescription modelName=\"{model_name}\""),
            expected: "a <CoSimulation> element (only FMI 3.0 Co-Simulation FMUs are imported)",
            line: root.line,
        });
    };
    let co_simulation = parse_co_simulation(cs)?;
    let default_experiment = DefaultExperiment::of(root)?;

    let mut elements: Vec<&Element> = Vec::new();
    if let Some(mv) = root.child("ModelVariables") {
        elements.extend(
            mv.children
                .iter()
                .filter(|c| TYPE_ELEMENTS.contains(&c.name.as_str())),
        );
    }
    // Value references first: a <Dimension valueReference=…> may name a later variable.
    let mut by_vr: HashMap<ValueReference, usize> = HashMap::new();
    let mut by_name: HashMap<String, usize> = HashMap::new();
    let mut vrs = Vec::with_capacity(elements.len());
    for (i, e) in elements.iter().enumerate() {
        let name = required(e, "name")?;
        let text = required(e, "valueReference")?;
        let vr: ValueReference = text
            .trim()
            .parse()
            .map_err(|_| invalid(e, "valueReference", text, "an unsigned 32-bit integer"))?;
        if let Some(&first) = by_name.get(name) {
            return Err(DescriptionError::DuplicateName {
                name: name.to_owned(),
                line: e.line,
                first_line: elements[first].line,
            });
        }
        if let Some(&first) = by_vr.get(&vr) {
            return Err(invalid(
                e,
                "valueReference",
                text,
                &format!(
                    "a value reference of its own (line {} uses {vr})",
                    elements[first].line
                ),
            ));
        }
        by_name.insert(name.to_owned(), i);
        by_vr.insert(vr, i);
        vrs.push(vr);
    }
    let variables = elements
        .iter()
        .zip(&vrs)
        .map(|(e, &vr)| parse_variable(e, vr, &elements, &by_vr))
        .collect::<Result<Vec<_>, _>>()?;

    let mut outputs = Vec::new();
    if let Some(ms) = root.child("ModelStructure") {
        for o in ms.children_named("Output") {
            let text = required(o, "valueReference")?;
            let vr = text.trim().parse().ok().filter(|vr| by_vr.contains_key(vr));
            let Some(vr) = vr else {
                return Err(invalid(
                    o,
                    "valueReference",
                    text,
                    "the value reference of a declared variable",
                ));
            };
            if variables[by_vr[&vr]].causality != Causality::Output {
                return Err(invalid(
                    o,
                    "valueReference",
                    text,
                    "an output variable (causality=\"output\")",
                ));
            }
            outputs.push(vr);
        }
    }

    Ok(ModelDescription {
        fmi_version: fmi_version.to_owned(),
        model_name,
        instantiation_token,
        description: root.attr("description").map(str::to_owned),
        generation_tool: root.attr("generationTool").map(str::to_owned),
        co_simulation,
        default_experiment,
        variables,
        outputs,
        by_name,
        by_vr,
    })
}

fn parse_co_simulation(cs: &Element) -> Result<CoSimulation, DescriptionError> {
    let model_identifier = xml::model_identifier(cs)?;
    Ok(CoSimulation {
        model_identifier: model_identifier.to_owned(),
        needs_execution_tool: flag(cs, "needsExecutionTool")?,
        can_be_instantiated_only_once_per_process: flag(cs, "canBeInstantiatedOnlyOncePerProcess")?,
        can_get_and_set_fmu_state: flag(cs, "canGetAndSetFMUState")?,
        can_serialize_fmu_state: flag(cs, "canSerializeFMUState")?,
        can_handle_variable_communication_step_size: flag(
            cs,
            "canHandleVariableCommunicationStepSize",
        )?,
        has_event_mode: flag(cs, "hasEventMode")?,
        might_return_early_from_do_step: flag(cs, "mightReturnEarlyFromDoStep")?,
        provides_intermediate_update: flag(cs, "providesIntermediateUpdate")?,
        max_output_derivative_order: optional(
            cs,
            "maxOutputDerivativeOrder",
            "an unsigned integer",
        )?
        .unwrap_or(0),
    })
}

/// The extents of `<Dimension start=…/>` or `<Dimension valueReference=…/>` children.
fn parse_shape(
    e: &Element,
    elements: &[&Element],
    by_vr: &HashMap<ValueReference, usize>,
) -> Result<Vec<usize>, DescriptionError> {
    e.children_named("Dimension")
        .map(|d| {
            if let Some(n) = optional::<usize>(d, "start", "a non-negative integer")? {
                return Ok(n);
            }
            let text = d
                .attr("valueReference")
                .ok_or(DescriptionError::MissingAttribute {
                    element: format!("Dimension of {}", e.label()),
                    attribute: "start",
                    line: d.line,
                })?;
            let parameter = text
                .trim()
                .parse::<ValueReference>()
                .ok()
                .and_then(|vr| by_vr.get(&vr))
                .map(|&i| elements[i])
                .filter(|p| p.attr("causality") == Some("structuralParameter"));
            let start = parameter.and_then(|p| p.attr("start")?.trim().parse::<usize>().ok());
            start.ok_or_else(|| {
                invalid(
                    d,
                    "valueReference",
                    text,
                    "a structural parameter with a non-negative integer start",
                )
            })
        })
        .collect()
}

/// A `start` list (`start="1 2 3"`), each value parsed with `parse`.
fn start_list<T>(
    e: &Element,
    expected: &str,
    parse: impl Fn(&str) -> Option<T>,
) -> Result<Vec<T>, DescriptionError> {
    let Some(text) = e.attr("start") else {
        return Ok(Vec::new());
    };
    text.split_whitespace()
        .map(|v| parse(v).ok_or_else(|| invalid(e, "start", text, expected)))
        .collect()
}

fn parse_variable(
    e: &Element,
    value_reference: ValueReference,
    elements: &[&Element],
    by_vr: &HashMap<ValueReference, usize>,
) -> Result<Variable, DescriptionError> {
    let name = required(e, "name")?.to_owned();
    let causality = parse_enum(e, "causality", Causality::EXPECTED)?.unwrap_or(Causality::Local);
    let default_variability = if e.name == "Float64" || e.name == "Float32" {
        Variability::Continuous
    } else {
        Variability::Discrete
    };
    let variability =
        parse_enum(e, "variability", Variability::EXPECTED)?.unwrap_or(default_variability);
    let initial = parse_enum(e, "initial", Initial::EXPECTED)?;
    let shape = parse_shape(e, elements, by_vr)?;
    let declared_type = e.attr("declaredType").map(str::to_owned);
    let kind = match e.name.as_str() {
        "Float64" => VariableKind::Float64 {
            start: start_list(e, "real numbers", parse_real)?,
            unit: e.attr("unit").map(str::to_owned),
            min: optional_real(e, "min")?,
            max: optional_real(e, "max")?,
            declared_type,
        },
        "Int32" => VariableKind::Int32 {
            start: start_list(e, "32-bit integers", |v| v.parse().ok())?,
            min: optional(e, "min", INT)?,
            max: optional(e, "max", INT)?,
            declared_type,
        },
        "Boolean" => VariableKind::Boolean {
            start: start_list(e, "booleans (true/false)", parse_bool)?,
        },
        "String" => VariableKind::String {
            start: e
                .children_named("Start")
                .map(|s| required(s, "value").map(str::to_owned))
                .collect::<Result<_, _>>()?,
        },
        "Enumeration" => VariableKind::Enumeration {
            declared_type: required(e, "declaredType")?.to_owned(),
            start: start_list(e, "64-bit integers", |v| v.parse().ok())?,
            min: optional(e, "min", "a 64-bit integer")?,
            max: optional(e, "max", "a 64-bit integer")?,
        },
        other => VariableKind::Other {
            element: other.to_owned(),
        },
    };
    let size: usize = shape.iter().product();
    let starts = match &kind {
        VariableKind::Float64 { start, .. } => start.len(),
        VariableKind::Int32 { start, .. } => start.len(),
        VariableKind::Boolean { start } => start.len(),
        VariableKind::String { start } => start.len(),
        VariableKind::Enumeration { start, .. } => start.len(),
        VariableKind::Other { .. } => 0,
    };
    if starts != 0 && starts != size {
        return Err(invalid(
            e,
            "start",
            e.attr("start").unwrap_or("<Start> elements"),
            &format!("{size} value(s), one per element of the variable"),
        ));
    }
    Ok(Variable {
        name,
        value_reference,
        description: e.attr("description").map(str::to_owned),
        causality,
        variability,
        initial,
        kind,
        shape,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    const DOC: &str = r#"<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="demo" instantiationToken="{tok}">
  <CoSimulation modelIdentifier="demo" canGetAndSetFMUState="true" hasEventMode="false"/>
  <DefaultExperiment startTime="0" stopTime="25" stepSize="0.001"/>
  <ModelVariables>
    <Float64 name="time" valueReference="0" causality="independent"/>
    <Float64 name="y" valueReference="200" causality="output" initial="calculated">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="u" valueReference="100" causality="input" start="1 2.5 INF">
      <Dimension valueReference="7"/>
    </Float64>
    <Int32 name="n" valueReference="7" causality="structuralParameter" variability="fixed" start="3"/>
    <Int32 name="mode" valueReference="8" causality="parameter" variability="fixed" min="0" max="4" start="2"/>
    <Boolean name="on" valueReference="9" causality="parameter" variability="fixed" start="true"/>
    <String name="file" valueReference="10" causality="parameter" variability="fixed">
      <Start value="a &amp; b"/>
    </String>
    <Enumeration name="e" valueReference="11" declaredType="E" causality="parameter" variability="fixed" start="2"/>
    <UInt8 name="byte" valueReference="12"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="200"/>
  </ModelStructure>
</fmiModelDescription>
"#;

    #[test]
    fn parses_arrays_types_and_the_token() {
        let md = ModelDescription::parse(DOC).unwrap();
        assert_eq!(md.instantiation_token, "{tok}");
        assert!(md.co_simulation.can_get_and_set_fmu_state);
        assert!(!md.co_simulation.can_serialize_fmu_state);
        assert_eq!(md.variables.len(), 9);
        let y = md.variable("y").unwrap();
        assert_eq!((y.shape.clone(), y.size()), (vec![3], 3));
        assert_eq!(y.initial, Some(Initial::Calculated));
        let u = md.variable("u").unwrap();
        assert_eq!(u.size(), 3, "dimension from the structural parameter n");
        assert!(matches!(
            &u.kind,
            VariableKind::Float64 { start, .. } if start[..2] == [1.0, 2.5] && start[2].is_infinite()
        ));
        assert_eq!(
            md.variable("n").unwrap().causality,
            Causality::StructuralParameter
        );
        assert_eq!(
            md.variable("time").unwrap().variability,
            Variability::Continuous
        );
        assert_eq!(md.variable("mode").unwrap().var_type(), VarType::Int32);
        assert_eq!(
            md.variable("file").unwrap().kind,
            VariableKind::String {
                start: vec!["a & b".into()]
            }
        );
        assert_eq!(md.variable("e").unwrap().var_type(), VarType::Enumeration);
        assert_eq!(md.variable("byte").unwrap().var_type(), VarType::Other);
        assert_eq!(
            md.variable("byte").unwrap().variability,
            Variability::Discrete
        );
        assert_eq!(md.outputs, [200]);
        assert_eq!(md.value_count(&[200, 100, 8]).unwrap(), 7);
        assert!(matches!(
            md.value_count(&[5]),
            Err(Error::UnknownValueReference { vr: 5, .. })
        ));
    }

    #[test]
    fn typed_lookup_names_both_types_and_unknown_names_suggest() {
        let md = ModelDescription::parse(DOC).unwrap();
        assert_eq!(md.vr_typed("u", VarType::Float64).unwrap(), 100);
        let text = md
            .vr_typed("mode", VarType::Float64)
            .unwrap_err()
            .to_string();
        assert!(text.contains("Int32") && text.contains("Float64"), "{text}");
        let text = md.variable("yy").unwrap_err().to_string();
        assert!(text.contains("`y`"), "{text}");
    }

    fn attribute_of(doc: &str) -> String {
        match ModelDescription::parse(doc) {
            Err(DescriptionError::InvalidAttribute { attribute, .. }) => attribute,
            Err(DescriptionError::MissingAttribute { attribute, .. }) => attribute.to_owned(),
            other => panic!("{other:?}"),
        }
    }

    #[test]
    fn bad_attributes_are_named() {
        for (from, to, attribute) in [
            (r#"fmiVersion="3.0""#, r#"fmiVersion="2.0""#, "fmiVersion"),
            (r#" instantiationToken="{tok}""#, "", "instantiationToken"),
            (r#"start="1 2.5 INF""#, r#"start="1 2.5""#, "start"),
            (r#"start="1 2.5 INF""#, r#"start="1 x 3""#, "start"),
            (
                r#"<Dimension start="3"/>"#,
                r#"<Dimension start="-3"/>"#,
                "start",
            ),
            (
                r#"<Dimension valueReference="7"/>"#,
                r#"<Dimension valueReference="8"/>"#,
                "valueReference",
            ),
            (
                r#"<Output valueReference="200"/>"#,
                r#"<Output valueReference="100"/>"#,
                "valueReference",
            ),
            (
                r#"name="mode" valueReference="8""#,
                r#"name="mode" valueReference="7""#,
                "valueReference",
            ),
            (r#"causality="input""#, r#"causality="inlet""#, "causality"),
            (
                r#"modelIdentifier="demo""#,
                r#"modelIdentifier="../demo""#,
                "modelIdentifier",
            ),
        ] {
            let doc = DOC.replacen(from, to, 1);
            assert_ne!(doc, DOC, "{from}");
            assert_eq!(attribute_of(&doc), attribute, "{to}");
        }
    }

    #[test]
    fn malformed_xml_and_a_missing_co_simulation_are_errors() {
        assert!(matches!(
            ModelDescription::parse("<fmiModelDescription fmiVersion=\"3.0\">\n<a>\n</b>"),
            Err(DescriptionError::Xml { .. })
        ));
        let start = DOC.find("<CoSimulation").unwrap();
        let end = DOC.find("<DefaultExperiment").unwrap();
        let doc = format!("{}{}", &DOC[..start], &DOC[end..]);
        let err = ModelDescription::parse(&doc).unwrap_err().to_string();
        assert!(err.contains("<CoSimulation>"), "{err}");
        let doc = DOC.replace(r#"name="u""#, r#"name="y""#);
        assert!(matches!(
            ModelDescription::parse(&doc),
            Err(DescriptionError::DuplicateName { .. })
        ));
    }
}
