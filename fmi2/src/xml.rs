//! The FMI 2.0 `modelDescription.xml`, written from the variable table: every variable a
//! `<ScalarVariable>`, `<ModelStructure>` with `<Outputs>` and `<InitialUnknowns>` by
//! ScalarVariable index. The parts both standards share (root attributes, units, log
//! categories, default experiment, number formatting) are `fmi_core::xml`'s.
//!
//! Rules (see also `docs/fmi.md`): the table is validated first; output is deterministic;
//! `initial` is written explicitly wherever FMI allows it; `<Outputs>` lists every output,
//! `<InitialUnknowns>` every output with initial approx/calculated and every calculated
//! parameter, both with explicit `dependencies` (ScalarVariable indices, 1-based, ascending);
//! an undeclared dependency list is written as the complete list of knowns, never omitted.

use fmi_core::guid::{CAPABILITIES, guid};
use fmi_core::model::ModelInfo;
use fmi_core::table::{self, Causality, TableError, VarType, Variable};
use fmi_core::xml::{
    check_info, fmt_f64, root_attributes, start_text, write_co_simulation,
    write_default_experiment, write_log_categories, write_unit_definitions,
};
use quick_xml::Writer;
use quick_xml::events::{BytesDecl, BytesText, Event};
use std::io;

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

/// Generate `modelDescription.xml` (validating the table first).
pub fn model_description(info: &ModelInfo, vars: &[Variable]) -> Result<String, TableError> {
    table::validate(vars)?;
    check_info(info)?;
    let g = guid(info, vars);
    write_xml(info, vars, &g).map_err(|e| TableError {
        problems: vec![format!("XML writer failed: {e}")],
    })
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

#[cfg(test)]
mod tests {
    use super::*;
    use fmi_core::table::Variability;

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
}
