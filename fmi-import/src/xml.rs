//! A minimal element tree over quick-xml: modelDescription.xml is small and read once, and
//! walking a tree gives clearer errors (element, attribute, line) than a streaming state machine.
//!
//! Public for `fmi3_import`, which reads FMI 3.0's modelDescription.xml with the same tree and
//! the same attribute helpers (one home for how a bad attribute is reported).

use std::str::FromStr;

use quick_xml::XmlVersion;
use quick_xml::events::{BytesStart, Event};
use quick_xml::reader::Reader;

use std::path::Path;

use crate::error::{DescriptionError, Error};

/// One element: its name, attributes in document order, child elements, and 1-based line.
#[derive(Debug)]
pub struct Element {
    /// The tag name.
    pub name: String,
    /// `(name, normalized value)` in document order.
    pub attributes: Vec<(String, String)>,
    /// Child elements in document order.
    pub children: Vec<Element>,
    /// 1-based line of the start tag.
    pub line: usize,
}

impl Element {
    /// The value of attribute `key`.
    pub fn attr(&self, key: &str) -> Option<&str> {
        self.attributes
            .iter()
            .find(|(k, _)| k == key)
            .map(|(_, v)| v.as_str())
    }

    /// The first child element named `name`.
    pub fn child(&self, name: &str) -> Option<&Element> {
        self.children.iter().find(|c| c.name == name)
    }

    /// Every child element named `name`.
    pub fn children_named<'a>(&'a self, name: &'a str) -> impl Iterator<Item = &'a Element> + 'a {
        self.children.iter().filter(move |c| c.name == name)
    }

    /// `<ScalarVariable name="u">` style label for messages.
    pub fn label(&self) -> String {
        match self.attr("name") {
            Some(n) => format!("{} name=\"{n}\"", self.name),
            None => self.name.clone(),
        }
    }
}

/// Counts lines up to a byte offset, incrementally (offsets only grow while parsing).
struct LineCounter<'a> {
    text: &'a [u8],
    offset: usize,
    line: usize,
}

impl LineCounter<'_> {
    fn line_at(&mut self, offset: usize) -> usize {
        let offset = offset.min(self.text.len());
        if offset < self.offset {
            self.offset = 0;
            self.line = 1;
        }
        self.line += self.text[self.offset..offset]
            .iter()
            .filter(|&&b| b == b'\n')
            .count();
        self.offset = offset;
        self.line
    }
}

/// Parses a whole document and returns its root element.
pub fn parse(text: &str) -> Result<Element, DescriptionError> {
    let mut reader = Reader::from_str(text);
    reader.config_mut().trim_text(true);
    reader.config_mut().check_end_names = true;
    let mut lines = LineCounter {
        text: text.as_bytes(),
        offset: 0,
        line: 1,
    };
    let mut stack: Vec<Element> = Vec::new();
    let mut root: Option<Element> = None;

    loop {
        let before = reader.buffer_position() as usize;
        let event = reader.read_event().map_err(|e| DescriptionError::Xml {
            line: lines.line_at(reader.error_position() as usize),
            message: e.to_string(),
        })?;
        // The tag starts at the first '<' after `before` (trimmed whitespace precedes it).
        let tag_start = text.as_bytes()[before..]
            .iter()
            .position(|&b| b == b'<')
            .map_or(before, |p| before + p);
        match event {
            Event::Start(start) => {
                let element = element_from(&start, lines.line_at(tag_start))?;
                stack.push(element);
            }
            Event::Empty(start) => {
                let element = element_from(&start, lines.line_at(tag_start))?;
                attach(&mut stack, &mut root, element, &mut lines, tag_start)?;
            }
            Event::End(_) => {
                // check_end_names guarantees a matching Start on the stack.
                if let Some(element) = stack.pop() {
                    attach(&mut stack, &mut root, element, &mut lines, tag_start)?;
                }
            }
            Event::Eof => break,
            // Text (e.g. inside <Annotations>), comments, declarations: not needed.
            _ => {}
        }
    }
    if let Some(open) = stack.last() {
        return Err(DescriptionError::Xml {
            line: open.line,
            message: format!("element <{}> is never closed", open.name),
        });
    }
    root.ok_or(DescriptionError::Xml {
        line: 1,
        message: "the document has no root element".into(),
    })
}

fn attach(
    stack: &mut [Element],
    root: &mut Option<Element>,
    element: Element,
    lines: &mut LineCounter<'_>,
    offset: usize,
) -> Result<(), DescriptionError> {
    if let Some(parent) = stack.last_mut() {
        parent.children.push(element);
    } else if root.is_none() {
        *root = Some(element);
    } else {
        return Err(DescriptionError::Xml {
            line: lines.line_at(offset),
            message: format!("a second root element <{}>", element.name),
        });
    }
    Ok(())
}

fn element_from(start: &BytesStart<'_>, line: usize) -> Result<Element, DescriptionError> {
    let name: String = start.name().as_ref().to_owned();
    let mut attributes = Vec::new();
    for attribute in start.attributes() {
        let attribute = attribute.map_err(|e| DescriptionError::Xml {
            line,
            message: format!("<{name}>: {e}"),
        })?;
        let key: String = attribute.key.as_ref().to_owned();
        let value = attribute
            .normalized_value(XmlVersion::Implicit1_0)
            .map_err(|e| DescriptionError::Xml {
                line,
                message: format!("<{name}> attribute `{key}`: {e}"),
            })?
            .into_owned();
        attributes.push((key, value));
    }
    Ok(Element {
        name,
        attributes,
        children: Vec::new(),
        line,
    })
}

/// Reads the modelDescription.xml at `path` and parses it with `parse`; a parse error is an
/// [`Error::Description`] naming the file as `shown` (e.g. `plant.fmu/modelDescription.xml`).
pub fn read_description<T>(
    path: &Path,
    shown: impl std::fmt::Display,
    parse: impl FnOnce(&str) -> Result<T, DescriptionError>,
) -> Result<T, Error> {
    let text = std::fs::read_to_string(path).map_err(|source| Error::Io {
        path: path.to_owned(),
        source,
    })?;
    parse(&text).map_err(|source| Error::Description {
        file: shown.to_string(),
        source: Box::new(source),
    })
}

// ---------------------------------------------------------------------------------------
// Attribute helpers: each error names the element, the attribute and the line.
// ---------------------------------------------------------------------------------------

/// A required attribute.
pub fn required<'e>(e: &'e Element, attribute: &'static str) -> Result<&'e str, DescriptionError> {
    e.attr(attribute)
        .ok_or_else(|| DescriptionError::MissingAttribute {
            element: e.label(),
            attribute,
            line: e.line,
        })
}

/// An [`DescriptionError::InvalidAttribute`] for `attribute`=`value` of `e`.
pub fn invalid(e: &Element, attribute: &str, value: &str, expected: &str) -> DescriptionError {
    DescriptionError::InvalidAttribute {
        element: e.label(),
        attribute: attribute.to_owned(),
        value: value.to_owned(),
        expected: expected.to_owned(),
        line: e.line,
    }
}

/// An optional attribute parsed with `FromStr`; `expected` describes the type for errors.
pub fn optional<T: FromStr>(
    e: &Element,
    attribute: &str,
    expected: &str,
) -> Result<Option<T>, DescriptionError> {
    match e.attr(attribute) {
        None => Ok(None),
        Some(v) => v
            .trim()
            .parse()
            .map(Some)
            .map_err(|_| invalid(e, attribute, v, expected)),
    }
}

/// xs:boolean: `true`, `false`, `1`, `0`.
pub fn parse_bool(v: &str) -> Option<bool> {
    match v.trim() {
        "true" | "1" => Some(true),
        "false" | "0" => Some(false),
        _ => None,
    }
}

/// An optional xs:boolean attribute.
pub fn optional_bool(e: &Element, attribute: &str) -> Result<Option<bool>, DescriptionError> {
    match e.attr(attribute) {
        None => Ok(None),
        Some(v) => parse_bool(v)
            .map(Some)
            .ok_or_else(|| invalid(e, attribute, v, "a boolean (true/false)")),
    }
}

/// An optional xs:boolean attribute, false when absent (the capability flags).
pub fn flag(e: &Element, attribute: &str) -> Result<bool, DescriptionError> {
    Ok(optional_bool(e, attribute)?.unwrap_or(false))
}

/// What a real attribute must be, for messages.
pub const REAL: &str = "a real number";
/// What a 32-bit integer attribute must be, for messages.
pub const INT: &str = "a 32-bit integer";

/// xs:double, which accepts INF, -INF and NaN (Rust's parser spells them differently).
pub fn parse_real(v: &str) -> Option<f64> {
    match v.trim() {
        "INF" => Some(f64::INFINITY),
        "-INF" => Some(f64::NEG_INFINITY),
        "NaN" => Some(f64::NAN),
        other => other.parse().ok(),
    }
}

/// An optional xs:double attribute.
pub fn optional_real(e: &Element, attribute: &str) -> Result<Option<f64>, DescriptionError> {
    match e.attr(attribute) {
        None => Ok(None),
        Some(v) => parse_real(v)
            .map(Some)
            .ok_or_else(|| invalid(e, attribute, v, REAL)),
    }
}

/// `modelIdentifier` of `<CoSimulation>`: it names a file, so anything that could leave
/// `binaries/<platform>/` (a path separator, a leading dot, nothing) is refused.
pub fn model_identifier(cs: &Element) -> Result<&str, DescriptionError> {
    let id = required(cs, "modelIdentifier")?;
    if id.is_empty() || id.contains(['/', '\\']) || id.starts_with('.') {
        return Err(invalid(
            cs,
            "modelIdentifier",
            id,
            "a plain file name (no path separators)",
        ));
    }
    Ok(id)
}

/// An optional attribute with one of an enumeration's spellings (`expected` lists them).
pub fn parse_enum<T: FromStr>(
    e: &Element,
    attribute: &str,
    expected: &'static str,
) -> Result<Option<T>, DescriptionError> {
    match e.attr(attribute) {
        None => Ok(None),
        Some(v) => v
            .parse()
            .map(Some)
            .map_err(|_| invalid(e, attribute, v, expected)),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn builds_a_tree_with_lines() {
        let root = parse(
            "<?xml version=\"1.0\"?>\n<a x=\"1\">\n  <b/>\n  <c y=\"&amp;\">\n  </c>\n</a>\n",
        )
        .unwrap();
        assert_eq!(root.name, "a");
        assert_eq!(root.line, 2);
        assert_eq!(root.attr("x"), Some("1"));
        assert_eq!(root.children.len(), 2);
        assert_eq!(root.children[0].line, 3);
        assert_eq!(root.children[1].attr("y"), Some("&"));
        assert_eq!(root.children[1].line, 4);
    }

    #[test]
    fn mismatched_end_tag_reports_a_line() {
        let err = parse("<a>\n<b>\n</c>\n</a>").unwrap_err();
        match err {
            DescriptionError::Xml { line, .. } => assert!(line >= 2, "line {line}"),
            other => panic!("{other:?}"),
        }
    }

    #[test]
    fn unclosed_element_is_an_error() {
        assert!(matches!(
            parse("<a>\n<b>\n"),
            Err(DescriptionError::Xml { .. })
        ));
    }
}
