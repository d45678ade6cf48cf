//! `modelDescription.xml` and `documentation/index.html`, generated from the variable table.
//!
//! Rules (see also `docs/fmi.md`):
//! - the table is validated first ([`crate::table::validate`]); an invalid table is an error,
//!   never a silently wrong file;
//! - output is deterministic: no `generationDateAndTime`, units sorted by name, variables in
//!   value-reference order (= table order), floats in shortest round-trip form;
//! - `initial` is written explicitly wherever FMI allows it (its effective value);
//! - `<Outputs>` lists every output, `<InitialUnknowns>` every output with initial
//!   approx/calculated and every calculated parameter, both with explicit `dependencies`
//!   (ScalarVariable indices, 1-based, ascending); an undeclared dependency list is written as
//!   the complete list of knowns, never omitted.

use crate::guid::{CAPABILITIES, guid};
use crate::logging::{CATEGORIES, LOG_ALL};
use crate::model::ModelInfo;
use crate::table::{self, Causality, Start, TableError, VarType, Variable};
use crate::units;
use quick_xml::Writer;
use quick_xml::events::{BytesDecl, BytesText, Event};
use std::collections::BTreeSet;
use std::io;

/// Shortest round-trip decimal form, exponent notation only for very small/large values.
pub fn fmt_f64(x: f64) -> String {
    let a = x.abs();
    if x == 0.0 {
        "0".into()
    } else if (1e-5..1e16).contains(&a) {
        format!("{x}")
    } else {
        format!("{x:e}")
    }
}

fn start_text(s: Start) -> String {
    match s {
        Start::Real(x) => fmt_f64(x),
        Start::Integer(i) => i.to_string(),
        Start::Boolean(b) => b.to_string(),
        Start::String(t) => t.to_string(),
    }
}

fn index_list(vars: &[Variable], vrs: impl Iterator<Item = u32>) -> String {
    let mut idx: Vec<usize> = vrs
        .filter_map(|vr| table::lookup(vars, vr).map(|i| i + 1))
        .collect();
    idx.sort_unstable();
    idx.dedup();
    idx.iter()
        .map(|i| i.to_string())
        .collect::<Vec<_>>()
        .join(" ")
}

/// Dependencies of an output at communication points, as ScalarVariable indices.
pub fn output_dependencies(vars: &[Variable], v: &Variable) -> String {
    match v.depends_on {
        Some(d) => index_list(vars, d.iter().copied()),
        None => index_list(
            vars,
            vars.iter()
                .filter(|k| k.causality == Causality::Input)
                .map(|k| k.vr),
        ),
    }
}

/// Dependencies of an initial unknown, as ScalarVariable indices.
pub fn initial_dependencies(vars: &[Variable], v: &Variable) -> String {
    match v.initial_depends_on {
        Some(d) => index_list(vars, d.iter().copied()),
        None => index_list(
            vars,
            vars.iter().filter(|k| k.is_initial_known()).map(|k| k.vr),
        ),
    }
}

fn used_units(vars: &[Variable]) -> BTreeSet<&'static str> {
    vars.iter().filter_map(|v| v.unit).collect()
}

/// Generate `modelDescription.xml` (validating the table first).
pub fn model_description(info: &ModelInfo, vars: &[Variable]) -> Result<String, TableError> {
    table::validate(vars)?;
    check_info(info)?;
    let g = guid(info, vars);
    write_xml(info, vars, &g).map_err(|e| TableError {
        problems: vec![format!("XML writer failed: {e}")],
    })
}

/// The checks of `ModelInfo` both standards' XML generators make.
pub fn check_info(info: &ModelInfo) -> Result<(), TableError> {
    let mut p = Vec::new();
    let id = info.model_identifier;
    let ok_id = !id.is_empty()
        && id
            .bytes()
            .next()
            .is_some_and(|c| c.is_ascii_alphabetic() || c == b'_')
        && id.bytes().all(|c| c.is_ascii_alphanumeric() || c == b'_');
    if !ok_id {
        p.push(format!("modelIdentifier \"{id}\" is not a C identifier"));
    }
    if info.model_name.is_empty() {
        p.push("modelName is empty".into());
    }
    let d = info.default_experiment;
    if !(d.start_time.is_finite() && d.stop_time.is_finite() && d.stop_time > d.start_time) {
        p.push("DefaultExperiment needs finite startTime < stopTime".into());
    }
    if !(d.step_size.is_finite() && d.step_size > 0.0) {
        p.push("DefaultExperiment stepSize must be > 0".into());
    }
    if d.tolerance.is_some_and(|t| !(t.is_finite() && t > 0.0)) {
        p.push("DefaultExperiment tolerance must be > 0".into());
    }
    if p.is_empty() {
        Ok(())
    } else {
        Err(TableError { problems: p })
    }
}

fn write_xml(info: &ModelInfo, vars: &[Variable], guid: &str) -> io::Result<String> {
    let mut w = Writer::new_with_indent(Vec::new(), b' ', 2);
    w.write_event(Event::Decl(BytesDecl::new("1.0", Some("UTF-8"), None)))?;
    let root = w
        .create_element("fmiModelDescription")
        .with_attributes(root_attributes(info, "2.0", ("guid", guid)))
        .with_attribute(("numberOfEventIndicators", "0"));
    root.write_inner_content(|w| {
        write_co_simulation(w, info, &CAPABILITIES)?;

        write_unit_definitions(w, vars)?;

        write_log_categories(w, "fmi2")?;

        write_default_experiment(w, info)?;

        w.create_element("ModelVariables")
            .write_inner_content(|w| {
                for (i, v) in vars.iter().enumerate() {
                    w.write_event(Event::Comment(BytesText::new(&format!(
                        " index {} ",
                        i + 1
                    ))))?;
                    write_variable(w, v)?;
                }
                Ok(())
            })?;

        w.create_element("ModelStructure")
            .write_inner_content(|w| {
                let outputs: Vec<&Variable> = vars
                    .iter()
                    .filter(|v| v.causality == Causality::Output)
                    .collect();
                if !outputs.is_empty() {
                    w.create_element("Outputs").write_inner_content(|w| {
                        for v in &outputs {
                            unknown(w, vars, v, &output_dependencies(vars, v))?;
                        }
                        Ok(())
                    })?;
                }
                let inits: Vec<&Variable> =
                    vars.iter().filter(|v| v.is_initial_unknown()).collect();
                if !inits.is_empty() {
                    w.create_element("InitialUnknowns")
                        .write_inner_content(|w| {
                            for v in &inits {
                                unknown(w, vars, v, &initial_dependencies(vars, v))?;
                            }
                            Ok(())
                        })?;
                }
                Ok(())
            })?;
        Ok(())
    })?;
    let mut s = String::from_utf8(w.into_inner()).map_err(io::Error::other)?;
    s.push('\n');
    Ok(s)
}

/// The attributes of `<fmiModelDescription>` both standards write, in this order:
/// `fmiVersion`, `modelName`, the GUID / instantiation token, the optional `description`,
/// `author` and `version`, `generationTool`, `variableNamingConvention`.
pub fn root_attributes<'a>(
    info: &'a ModelInfo,
    fmi_version: &'a str,
    token: (&'a str, &'a str),
) -> Vec<(&'a str, &'a str)> {
    let mut a = vec![
        ("fmiVersion", fmi_version),
        ("modelName", info.model_name),
        token,
    ];
    for (k, v) in [
        ("description", info.description),
        ("author", info.author),
        ("version", info.version),
    ] {
        if !v.is_empty() {
            a.push((k, v));
        }
    }
    a.push(("generationTool", info.generation_tool));
    a.push(("variableNamingConvention", "structured"));
    a
}

/// `<CoSimulation modelIdentifier=… capability…/>` (the flags differ between the standards).
pub fn write_co_simulation(
    w: &mut Writer<Vec<u8>>,
    info: &ModelInfo,
    capabilities: &[(&str, &str)],
) -> io::Result<()> {
    w.create_element("CoSimulation")
        .with_attribute(("modelIdentifier", info.model_identifier))
        .with_attributes(capabilities.iter().copied())
        .write_empty()?;
    Ok(())
}

/// `<LogCategories>`, the status names in the descriptions with the prefix of the standard
/// (`fmi2` or `fmi3`: "calls that return fmi3Error").
pub fn write_log_categories(w: &mut Writer<Vec<u8>>, prefix: &str) -> io::Result<()> {
    w.create_element("LogCategories").write_inner_content(|w| {
        for (c, d) in CATEGORIES.iter().chain(core::iter::once(&LOG_ALL)) {
            let name = c.to_str().map_err(io::Error::other)?;
            let d = d.replace("fmi2", prefix);
            w.create_element("Category")
                .with_attribute(("name", name))
                .with_attribute(("description", d.as_str()))
                .write_empty()?;
        }
        Ok(())
    })?;
    Ok(())
}

/// `<UnitDefinitions>` of the units the table uses (the same element in FMI 2.0 and 3.0).
pub fn write_unit_definitions(w: &mut Writer<Vec<u8>>, vars: &[Variable]) -> io::Result<()> {
    let units = used_units(vars);
    if !units.is_empty() {
        w.create_element("UnitDefinitions")
            .write_inner_content(|w| {
                for u in &units {
                    let b = units::parse(u).map_err(io::Error::other)?;
                    let mut attrs: Vec<(&str, String)> = b
                        .exponents()
                        .iter()
                        .filter(|(_, e)| *e != 0)
                        .map(|(n, e)| (*n, e.to_string()))
                        .collect();
                    if b.factor != 1.0 {
                        attrs.push(("factor", fmt_f64(b.factor)));
                    }
                    w.create_element("Unit")
                        .with_attribute(("name", *u))
                        .write_inner_content(|w| {
                            w.create_element("BaseUnit")
                                .with_attributes(attrs.iter().map(|(k, v)| (*k, v.as_str())))
                                .write_empty()?;
                            Ok(())
                        })?;
                }
                Ok(())
            })?;
    }
    Ok(())
}

/// `<DefaultExperiment>` (the same element in FMI 2.0 and 3.0).
pub fn write_default_experiment(w: &mut Writer<Vec<u8>>, info: &ModelInfo) -> io::Result<()> {
    let d = info.default_experiment;
    let mut de = w
        .create_element("DefaultExperiment")
        .with_attribute(("startTime", fmt_f64(d.start_time).as_str()))
        .with_attribute(("stopTime", fmt_f64(d.stop_time).as_str()));
    if let Some(t) = d.tolerance {
        de = de.with_attribute(("tolerance", fmt_f64(t).as_str()));
    }
    de.with_attribute(("stepSize", fmt_f64(d.step_size).as_str()))
        .write_empty()?;
    Ok(())
}

fn unknown(w: &mut Writer<Vec<u8>>, vars: &[Variable], v: &Variable, deps: &str) -> io::Result<()> {
    let index = (table::lookup(vars, v.vr).unwrap_or(0) + 1).to_string();
    w.create_element("Unknown")
        .with_attribute(("index", index.as_str()))
        .with_attribute(("dependencies", deps))
        .write_empty()?;
    Ok(())
}

fn write_variable(w: &mut Writer<Vec<u8>>, v: &Variable) -> io::Result<()> {
    let vr = v.vr.to_string();
    let mut sv = w
        .create_element("ScalarVariable")
        .with_attribute(("name", v.name))
        .with_attribute(("valueReference", vr.as_str()));
    if !v.description.is_empty() {
        sv = sv.with_attribute(("description", v.description));
    }
    sv = sv
        .with_attribute(("causality", v.causality.xml_name()))
        .with_attribute(("variability", v.variability.xml_name()));
    if !table::allowed_initials(v.causality, v.variability).is_empty()
        && let Some(i) = v.effective_initial()
    {
        sv = sv.with_attribute(("initial", i.xml_name()));
    }
    sv.write_inner_content(|w| {
        let mut attrs: Vec<(&str, String)> = Vec::new();
        if let Some(u) = v.unit {
            attrs.push(("unit", u.to_string()));
        }
        let num = |x: f64| match v.ty {
            VarType::Integer => format!("{}", x as i64),
            _ => fmt_f64(x),
        };
        if let Some(x) = v.min {
            attrs.push(("min", num(x)));
        }
        if let Some(x) = v.max {
            attrs.push(("max", num(x)));
        }
        if let Some(x) = v.nominal {
            attrs.push(("nominal", fmt_f64(x)));
        }
        if let Some(s) = v.start {
            attrs.push(("start", start_text(s)));
        }
        w.create_element(v.ty.xml_name())
            .with_attributes(attrs.iter().map(|(k, x)| (*k, x.as_str())))
            .write_empty()?;
        Ok(())
    })?;
    Ok(())
}

fn esc(s: &str) -> String {
    quick_xml::escape::escape(s).into_owned()
}

/// The variables table of `documentation/index.html` (an HTML fragment).
pub fn documentation_table(vars: &[Variable]) -> String {
    let mut s = String::from(
        "<table>\n<thead><tr><th>Name</th><th>vr</th><th>Type</th><th>Causality</th><th>Variability</th><th>Unit</th><th>Start</th><th>Min</th><th>Max</th><th>Description</th></tr></thead>\n<tbody>\n",
    );
    for v in vars {
        let o = |x: Option<f64>| x.map(fmt_f64).unwrap_or_default();
        s.push_str(&format!(
            "<tr><td><code>{}</code></td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>\n",
            esc(v.name),
            v.vr,
            v.ty.xml_name(),
            v.causality.xml_name(),
            v.variability.xml_name(),
            esc(v.unit.unwrap_or("")),
            esc(&v.start.map(start_text).unwrap_or_default()),
            o(v.min),
            o(v.max),
            esc(v.description),
        ));
    }
    s.push_str("</tbody>\n</table>\n");
    s
}

/// A complete `documentation/index.html`: title, the model description, the caller's prose
/// (an HTML fragment, inserted as given) and the variables table.
pub fn documentation_html(info: &ModelInfo, vars: &[Variable], prose_html: &str) -> String {
    documentation_page(
        info.model_name,
        info.description,
        &guid(info, vars),
        prose_html,
        &documentation_table(vars),
    )
}

/// Assemble the HTML page from its parts (used by the packager, which gets the table fragment
/// from the binary).
pub fn documentation_page(
    model_name: &str,
    description: &str,
    guid: &str,
    prose_html: &str,
    table_html: &str,
) -> String {
    format!(
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>{name}</title>\n<style>body{{font-family:sans-serif;max-width:70em;margin:auto}}table{{border-collapse:collapse}}td,th{{border:1px solid #999;padding:2px 6px;text-align:left}}</style>\n</head>\n<body>\n<h1>{name}</h1>\n<p>{desc}</p>\n<p>FMI 2.0 Co-Simulation, GUID <code>{guid}</code>.</p>\n{prose}\n<h2>Variables</h2>\n{table}</body>\n</html>\n",
        name = esc(model_name),
        desc = esc(description),
        guid = esc(guid),
        prose = prose_html,
        table = table_html,
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::table::Variability;

    const INFO: ModelInfo = ModelInfo::new("demo", "Demo").description("a <demo> & test");
    const VARS: &[Variable] = &[
        Variable::real("time", 0).independent(),
        Variable::real("k", 1).parameter(2.0).unit("N/m").min(0.0),
        Variable::real("u", 2).input(0.0).unit("N"),
        Variable::real("y", 3).output().unit("m").depends_on(&[2]),
        Variable::real("wn", 4)
            .calculated_parameter()
            .unit("rad/s")
            .initial_depends_on(&[1]),
        Variable::integer("n", 5)
            .parameter(3.0)
            .variability(Variability::Tunable),
        Variable::string("label", 6).parameter_str("a&b"),
    ];

    #[test]
    fn xml_is_deterministic_and_complete() {
        let a = model_description(&INFO, VARS).unwrap();
        let b = model_description(&INFO, VARS).unwrap();
        assert_eq!(a, b);
        assert!(!a.contains("generationDateAndTime"));
        assert!(a.contains("fmiVersion=\"2.0\""));
        assert!(a.contains("variableNamingConvention=\"structured\""));
        assert!(a.contains("description=\"a &lt;demo&gt; &amp; test\""));
        assert!(a.contains("<Unit name=\"N/m\">"));
        assert!(a.contains("<BaseUnit kg=\"1\" s=\"-2\"/>"));
        assert!(!a.contains("name=\"kg\""), "only used units are declared");
        assert!(a.contains("<Unknown index=\"4\" dependencies=\"3\"/>"));
        // InitialUnknowns: y (all knowns: time, k, u, n, label) and wn (k).
        assert!(a.contains("<Unknown index=\"4\" dependencies=\"1 2 3 6 7\"/>"));
        assert!(a.contains("<Unknown index=\"5\" dependencies=\"2\"/>"));
        assert!(a.contains("start=\"a&amp;b\""));
        assert!(a.contains("stepSize=\"0.001\""));
        // Inputs and the independent variable carry no initial attribute.
        let line = a.lines().find(|l| l.contains("name=\"u\"")).unwrap();
        assert!(!line.contains("initial="));
    }

    #[test]
    fn invalid_table_is_an_error() {
        let bad = [Variable::real("x", 0)
            .parameter(1.0)
            .variability(Variability::Continuous)];
        assert!(model_description(&INFO, &bad).is_err());
        let bad_id = ModelInfo::new("has space", "x");
        assert!(model_description(&bad_id, VARS).is_err());
    }

    #[test]
    fn floats_round_trip() {
        for x in [0.001, 1e-9, 1.5, 100.0, 1e20, -3.25, 0.1 + 0.2] {
            assert_eq!(fmt_f64(x).parse::<f64>().unwrap(), x);
        }
        assert_eq!(fmt_f64(0.001), "0.001");
        assert_eq!(fmt_f64(1e-9), "1e-9");
    }
}
