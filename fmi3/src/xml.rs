//! The FMI 3.0 `modelDescription.xml`, generated from the same table as the FMI 2.0 one
//! (through [`crate::layout`]): blocks become arrays, `Real` → `Float64`, `Integer` → `Int32`,
//! the GUID is the `instantiationToken`. Deterministic like the FMI 2.0 file (fmi2::xml).
//!
//! An FMI 3.0 array has one unit, one min/max/nominal and one description; where a block's
//! elements differ (`y` is in m, rad, m/s and rad/s), the attribute is left out and the
//! per-element values are written into the description, and the element-wise bounds are still
//! enforced by the shared core (they are the table's).

use crate::layout::{Layout, Var3, layout_of, type_name};
use fmi_core::guid::guid;
use fmi_core::model::ModelInfo;
use fmi_core::table::{self, Causality, Start, TableError, VarType, Variable};
use fmi_core::xml::fmt_f64;
use quick_xml::Writer;
use quick_xml::events::{BytesDecl, Event};
use std::collections::BTreeSet;
use std::io;

/// `<CoSimulation>` capability flags (FMI 3.0 §4.3.1), after `modelIdentifier`.
pub const CAPABILITIES: [(&str, &str); 12] = [
    ("needsExecutionTool", "false"),
    ("canBeInstantiatedOnlyOncePerProcess", "false"),
    ("canGetAndSetFMUState", "true"),
    ("canSerializeFMUState", "true"),
    ("providesDirectionalDerivatives", "false"),
    ("providesAdjointDerivatives", "false"),
    ("providesPerElementDependencies", "false"),
    ("canHandleVariableCommunicationStepSize", "true"),
    ("maxOutputDerivativeOrder", "0"),
    ("providesIntermediateUpdate", "false"),
    ("mightReturnEarlyFromDoStep", "false"),
    ("hasEventMode", "false"),
];

/// The FMI 3.0 modelDescription.xml of a model (validates its table and layout first).
pub fn model_description(
    info: &ModelInfo,
    vars: &'static [Variable],
) -> Result<String, TableError> {
    let layout = layout_of(vars)?;
    fmi_core::xml::check_info(info)?;
    let token = guid(info, vars);
    write_xml(info, layout, &token).map_err(|e| TableError {
        problems: vec![format!("XML writer failed: {e}")],
    })
}

/// One value of a start list.
fn start_text(s: Start) -> String {
    match s {
        Start::Real(x) => fmt_f64(x),
        Start::Integer(i) => i.to_string(),
        Start::Boolean(b) => b.to_string(),
        Start::String(t) => t.to_string(),
    }
}

/// The common value of `f` over the elements, if they all agree.
fn common<T: PartialEq + Copy>(e: &[Variable], f: impl Fn(&Variable) -> T) -> Option<T> {
    let first = f(&e[0]);
    e.iter().all(|v| f(v) == first).then_some(first)
}

/// The FMI 3.0 references (sorted, unique) of the variables owning table references `vrs`.
fn dependency_list(l: &Layout, vrs: impl Iterator<Item = u32>) -> String {
    let set: BTreeSet<u32> = vrs
        .filter_map(|vr| table::lookup(l.table, vr).map(|i| l.owner_of(i).vr))
        .collect();
    set.iter()
        .map(|x| x.to_string())
        .collect::<Vec<_>>()
        .join(" ")
}

/// What an output depends on at communication points (the union over its elements).
fn output_dependencies(l: &Layout, e: &[Variable]) -> String {
    let inputs = || {
        l.table
            .iter()
            .filter(|k| k.causality == Causality::Input)
            .map(|k| k.vr)
    };
    let mut all = Vec::new();
    for v in e {
        match v.depends_on {
            Some(d) => all.extend_from_slice(d),
            None => all.extend(inputs()),
        }
    }
    dependency_list(l, all.into_iter())
}

/// What an initial unknown depends on (the union over its elements).
fn initial_dependencies(l: &Layout, e: &[Variable]) -> String {
    let mut all = Vec::new();
    for v in e {
        match v.initial_depends_on {
            Some(d) => all.extend_from_slice(d),
            None => all.extend(
                l.table
                    .iter()
                    .filter(|k| k.is_initial_known())
                    .map(|k| k.vr),
            ),
        }
    }
    dependency_list(l, all.into_iter())
}

fn write_xml(info: &ModelInfo, l: &Layout, token: &str) -> io::Result<String> {
    let mut w = Writer::new_with_indent(Vec::new(), b' ', 2);
    w.write_event(Event::Decl(BytesDecl::new("1.0", Some("UTF-8"), None)))?;
    let root =
        w.create_element("fmiModelDescription")
            .with_attributes(fmi_core::xml::root_attributes(
                info,
                "3.0",
                ("instantiationToken", token),
            ));
    root.write_inner_content(|w| {
        fmi_core::xml::write_co_simulation(w, info, &CAPABILITIES)?;
        fmi_core::xml::write_unit_definitions(w, l.table)?;
        fmi_core::xml::write_log_categories(w, "fmi3")?;
        fmi_core::xml::write_default_experiment(w, info)?;
        w.create_element("ModelVariables")
            .write_inner_content(|w| {
                for v in &l.vars {
                    write_variable(w, l, v)?;
                }
                Ok(())
            })?;
        w.create_element("ModelStructure")
            .write_inner_content(|w| {
                for v in &l.vars {
                    let e = l.elements(v);
                    if e[0].causality == Causality::Output {
                        unknown(w, "Output", v, &output_dependencies(l, e))?;
                    }
                }
                for v in &l.vars {
                    let e = l.elements(v);
                    if e[0].is_initial_unknown() {
                        unknown(w, "InitialUnknown", v, &initial_dependencies(l, e))?;
                    }
                }
                Ok(())
            })?;
        Ok(())
    })?;
    let mut s = String::from_utf8(w.into_inner()).map_err(io::Error::other)?;
    s.push('\n');
    Ok(s)
}

fn unknown(w: &mut Writer<Vec<u8>>, tag: &str, v: &Var3, deps: &str) -> io::Result<()> {
    let vr = v.vr.to_string();
    w.create_element(tag)
        .with_attribute(("valueReference", vr.as_str()))
        .with_attribute(("dependencies", deps))
        .write_empty()?;
    Ok(())
}

/// The description of an FMI 3.0 variable: the elements' own if they agree; else their common
/// beginning and end around the list of what differs (`Measured {x position, …}: true state`),
/// or each element's, numbered; and the element units where they differ.
fn description(e: &[Variable]) -> String {
    let mut d = match common(e, |v| v.description) {
        Some(d) => d.to_owned(),
        None => varying_description(e),
    };
    if common(e, |v| v.unit).is_none() {
        let units: Vec<&str> = e.iter().map(|v| v.unit.unwrap_or("1")).collect();
        d.push_str(&format!(" (element units: {})", units.join(", ")));
    }
    d
}

fn varying_description(e: &[Variable]) -> String {
    let ds: Vec<&str> = e.iter().map(|v| v.description).collect();
    let shortest = ds.iter().map(|d| d.len()).min().unwrap_or(0);
    let mut pre = 0;
    while pre < shortest
        && ds
            .iter()
            .all(|d| d.as_bytes()[pre] == ds[0].as_bytes()[pre])
    {
        pre += 1;
    }
    while !ds.iter().all(|d| d.is_char_boundary(pre)) {
        pre -= 1;
    }
    // Split at a word boundary: the common beginning ends after a space.
    pre = ds[0][..pre].rfind(' ').map_or(0, |i| i + 1);
    let mut suf = 0;
    while suf < shortest - pre
        && ds
            .iter()
            .all(|d| d.as_bytes()[d.len() - 1 - suf] == ds[0].as_bytes()[ds[0].len() - 1 - suf])
    {
        suf += 1;
    }
    while !ds.iter().all(|d| d.is_char_boundary(d.len() - suf)) {
        suf -= 1;
    }
    // ... and the common end starts with punctuation or a space, not inside a word.
    while suf > 0
        && ds[0][ds[0].len() - suf..]
            .chars()
            .next()
            .is_some_and(char::is_alphanumeric)
    {
        suf -= 1;
        while !ds.iter().all(|d| d.is_char_boundary(d.len() - suf)) {
            suf -= 1;
        }
    }
    if pre + suf == 0 {
        return ds
            .iter()
            .enumerate()
            .map(|(k, d)| format!("[{}] {d}", k + 1))
            .collect::<Vec<_>>()
            .join("; ");
    }
    let middles: Vec<&str> = ds.iter().map(|d| &d[pre..d.len() - suf]).collect();
    format!(
        "{}{{{}}}{}",
        &ds[0][..pre],
        middles.join(", "),
        &ds[0][ds[0].len() - suf..]
    )
}

fn write_variable(w: &mut Writer<Vec<u8>>, l: &Layout, v: &Var3) -> io::Result<()> {
    let e = l.elements(v);
    let first = &e[0];
    let vr = v.vr.to_string();
    let desc = description(e);
    let mut attrs: Vec<(&str, String)> = vec![("name", v.name.clone()), ("valueReference", vr)];
    if !desc.is_empty() {
        attrs.push(("description", desc));
    }
    attrs.push(("causality", first.causality.xml_name().into()));
    attrs.push(("variability", first.variability.xml_name().into()));
    let num = |x: f64| match first.ty {
        VarType::Integer => format!("{}", x as i64),
        _ => fmt_f64(x),
    };
    if let Some(Some(u)) = common(e, |v| v.unit) {
        attrs.push(("unit", u.into()));
    }
    if let Some(Some(x)) = common(e, |v| v.min) {
        attrs.push(("min", num(x)));
    }
    if let Some(Some(x)) = common(e, |v| v.max) {
        attrs.push(("max", num(x)));
    }
    if let Some(Some(x)) = common(e, |v| v.nominal) {
        attrs.push(("nominal", fmt_f64(x)));
    }
    if !table::allowed_initials(first.causality, first.variability).is_empty()
        && let Some(i) = first.effective_initial()
    {
        attrs.push(("initial", i.xml_name().into()));
    }
    let starts: Vec<Start> = e.iter().filter_map(|v| v.start).collect();
    let strings = first.ty == VarType::String;
    if !strings && !starts.is_empty() {
        let list: Vec<String> = starts.iter().map(|s| start_text(*s)).collect();
        attrs.push(("start", list.join(" ")));
    }
    let el = w
        .create_element(type_name(first.ty))
        .with_attributes(attrs.iter().map(|(k, x)| (*k, x.as_str())));
    let has_children = v.array || (strings && !starts.is_empty());
    if !has_children {
        el.write_empty()?;
        return Ok(());
    }
    el.write_inner_content(|w| {
        if strings {
            for s in &starts {
                w.create_element("Start")
                    .with_attribute(("value", start_text(*s).as_str()))
                    .write_empty()?;
            }
        }
        if v.array {
            w.create_element("Dimension")
                .with_attribute(("start", v.len.to_string().as_str()))
                .write_empty()?;
        }
        Ok(())
    })?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn with(ds: &[&'static str]) -> Vec<Variable> {
        ds.iter()
            .map(|d| Variable::real("", 0).describe(d))
            .collect()
    }

    #[test]
    fn element_descriptions_are_folded_around_what_differs() {
        let e = with(&["Measured x position: noisy", "Measured yaw angle ψ: noisy"]);
        assert_eq!(description(&e), "Measured {x position, yaw angle ψ}: noisy");
        let e = with(&["alpha", "beta"]);
        assert_eq!(description(&e), "[1] alpha; [2] beta");
        let e = with(&["same", "same"]);
        assert_eq!(description(&e), "same");
    }
}
