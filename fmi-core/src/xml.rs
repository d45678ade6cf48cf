//! What both standards' `modelDescription.xml` and `documentation/index.html` share, written
//! from the variable table: the root attributes, `<CoSimulation>`, `<UnitDefinitions>`,
//! `<LogCategories>`, `<DefaultExperiment>`, number formatting, the documentation page. Each
//! standard's crate writes its own variables and `<ModelStructure>` (`fmi2::xml`, `fmi3::xml`).
//!
//! Rules (see also `docs/fmi.md`):
//! - the table is validated first ([`crate::table::validate`]); an invalid table is an error,
//!   never a silently wrong file;
//! - output is deterministic: no `generationDateAndTime`, units sorted by name, variables in
//!   value-reference order (= table order), floats in shortest round-trip form;
//! - `initial` is written explicitly wherever FMI allows it (its effective value).

use crate::logging::{CATEGORIES, LOG_ALL, PREFIX};
use crate::model::ModelInfo;
use crate::table::{Start, TableError, Variable};
use crate::units;
use quick_xml::Writer;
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

/// A start value as the XML writes it.
pub fn start_text(s: Start) -> String {
    match s {
        Start::Real(x) => fmt_f64(x),
        Start::Integer(i) => i.to_string(),
        Start::Boolean(b) => b.to_string(),
        Start::String(t) => t.to_string(),
    }
}

/// The units a table uses, sorted by name.
pub fn used_units(vars: &[Variable]) -> BTreeSet<&'static str> {
    vars.iter().filter_map(|v| v.unit).collect()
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
            let d = d.replace(PREFIX, prefix);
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

/// `s` with the XML special characters escaped.
pub fn esc(s: &str) -> String {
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

/// A complete `documentation/index.html`: title, the model description, the standard and its
/// GUID / token line (`standard`, e.g. "FMI 2.0 Co-Simulation, GUID"), the caller's prose (an
/// HTML fragment, inserted as given) and the variables table.
pub fn documentation_html(
    interface: &crate::Interface,
    standard: &str,
    prose_html: &str,
) -> String {
    let info = interface.info();
    documentation_page(
        info.model_name,
        info.description,
        standard,
        interface.guid(),
        prose_html,
        &documentation_table(interface.variables()),
    )
}

/// Assemble the HTML page from its parts (used by the packager, which gets the table fragment
/// from the binary).
pub fn documentation_page(
    model_name: &str,
    description: &str,
    standard: &str,
    guid: &str,
    prose_html: &str,
    table_html: &str,
) -> String {
    format!(
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>{name}</title>\n<style>body{{font-family:sans-serif;max-width:70em;margin:auto}}table{{border-collapse:collapse}}td,th{{border:1px solid #999;padding:2px 6px;text-align:left}}</style>\n</head>\n<body>\n<h1>{name}</h1>\n<p>{desc}</p>\n<p>{standard} <code>{guid}</code>.</p>\n{prose}\n<h2>Variables</h2>\n{table}</body>\n</html>\n",
        name = esc(model_name),
        desc = esc(description),
        standard = esc(standard),
        guid = esc(guid),
        prose = prose_html,
        table = table_html,
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn floats_round_trip() {
        for x in [0.001, 1e-9, 1.5, 100.0, 1e20, -3.25, 0.1 + 0.2] {
            assert_eq!(fmt_f64(x).parse::<f64>().unwrap(), x);
        }
        assert_eq!(fmt_f64(0.001), "0.001");
        assert_eq!(fmt_f64(1e-9), "1e-9");
    }

    #[test]
    fn an_identifier_that_is_not_a_c_identifier_is_refused() {
        assert!(check_info(&ModelInfo::new("has space", "x")).is_err());
        assert!(check_info(&ModelInfo::new("ok_1", "x")).is_ok());
    }
}
