//! What the modelDescription.xml of both standards shares, as a master reads it: the
//! `<DefaultExperiment>`, the scalar types and the causality / variability / initial
//! enumerations in FMI 2.0's names (the view [`crate::CoSimFmu`] gives of either standard),
//! the expected connections and the "did you mean" of an unknown name. Each importer parses its
//! own standard's variables.

use std::fmt;

use crate::error::{DescriptionError, Error, Mismatch};
use crate::xml::{Element, optional_real};

/// `<DefaultExperiment>`.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct DefaultExperiment {
    #[allow(missing_docs)]
    pub start_time: Option<f64>,
    #[allow(missing_docs)]
    pub stop_time: Option<f64>,
    #[allow(missing_docs)]
    pub tolerance: Option<f64>,
    #[allow(missing_docs)]
    pub step_size: Option<f64>,
}

impl DefaultExperiment {
    /// The `<DefaultExperiment>` child of `root`, if any (the same element in FMI 2.0 and 3.0).
    pub fn of(root: &Element) -> Result<Option<Self>, DescriptionError> {
        root.child("DefaultExperiment")
            .map(|e| {
                Ok(DefaultExperiment {
                    start_time: optional_real(e, "startTime")?,
                    stop_time: optional_real(e, "stopTime")?,
                    tolerance: optional_real(e, "tolerance")?,
                    step_size: optional_real(e, "stepSize")?,
                })
            })
            .transpose()
    }
}

/// The five scalar types, in FMI 2.0's names (how a master sees an FMU of either standard:
/// FMI 3.0 Float64 is Real, Int32 Integer).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum VarType {
    #[allow(missing_docs)]
    Real,
    #[allow(missing_docs)]
    Integer,
    #[allow(missing_docs)]
    Boolean,
    #[allow(missing_docs)]
    String,
    /// Accessed with the Integer functions (FMI 2.0) or Int64 ones (FMI 3.0).
    Enumeration,
}

impl fmt::Display for VarType {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            VarType::Real => "Real",
            VarType::Integer => "Integer",
            VarType::Boolean => "Boolean",
            VarType::String => "String",
            VarType::Enumeration => "Enumeration",
        })
    }
}

/// An enumeration of modelDescription.xml spellings with `as_str`, `FromStr`, `Display` and the
/// `EXPECTED` list for messages (also used by the importers for their standard's enumerations).
#[doc(hidden)]
#[macro_export]
macro_rules! xml_enum {
    ($(#[$doc:meta])* $name:ident { $($variant:ident = $text:literal),+ $(,)? }) => {
        $(#[$doc])*
        #[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
        pub enum $name {
            $(#[doc = concat!("`", $text, "`")] $variant),+
        }

        impl $name {
            /// The spelling in modelDescription.xml.
            pub fn as_str(self) -> &'static str {
                match self { $($name::$variant => $text),+ }
            }

            /// The accepted spellings, for messages.
            pub const EXPECTED: &'static str = concat!("one of", $(" \"", $text, "\""),+);
        }

        impl ::std::str::FromStr for $name {
            type Err = ();
            fn from_str(s: &str) -> Result<Self, ()> {
                match s { $($text => Ok($name::$variant),)+ _ => Err(()) }
            }
        }

        impl ::std::fmt::Display for $name {
            fn fmt(&self, f: &mut ::std::fmt::Formatter<'_>) -> ::std::fmt::Result {
                f.write_str(self.as_str())
            }
        }
    };
}

xml_enum!(
    /// `causality` of a variable (FMI 2.0's; FMI 3.0 adds `structuralParameter`).
    Causality {
        Parameter = "parameter",
        CalculatedParameter = "calculatedParameter",
        Input = "input",
        Output = "output",
        Local = "local",
        Independent = "independent",
    }
);

xml_enum!(
    /// `variability` of a variable.
    Variability {
        Constant = "constant",
        Fixed = "fixed",
        Tunable = "tunable",
        Discrete = "discrete",
        Continuous = "continuous",
    }
);

xml_enum!(
    /// `initial` of a variable.
    Initial {
        Exact = "exact",
        Approx = "approx",
        Calculated = "calculated",
    }
);

/// One connection a caller expects the FMU to offer; see
/// [`CoSimFmu::check_connections`](crate::CoSimFmu::check_connections).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Expected<'a> {
    /// Variable name.
    pub name: &'a str,
    /// Its type.
    pub var_type: VarType,
    /// Its causality.
    pub causality: Causality,
}

impl<'a> Expected<'a> {
    /// An expected variable.
    pub fn new(name: &'a str, var_type: VarType, causality: Causality) -> Self {
        Expected {
            name,
            var_type,
            causality,
        }
    }

    /// An expected Real input.
    pub fn real_input(name: &'a str) -> Self {
        Self::new(name, VarType::Real, Causality::Input)
    }

    /// An expected Real output.
    pub fn real_output(name: &'a str) -> Self {
        Self::new(name, VarType::Real, Causality::Output)
    }
}

/// Up to three of `names` within a small edit distance of `name` (or sharing the part before
/// `[`), closest first: the "did you mean" of an unknown variable.
pub fn nearest_names<'a>(name: &str, names: impl IntoIterator<Item = &'a str>) -> Vec<String> {
    let limit = (name.chars().count() / 3).clamp(1, 3);
    let mut scored: Vec<(usize, &str)> = names
        .into_iter()
        .filter_map(|candidate| {
            let d = edit_distance(name, candidate);
            let same_array = match (name.split_once('['), candidate.split_once('[')) {
                (Some((a, _)), Some((b, _))) => a == b,
                _ => false,
            };
            (d <= limit || same_array).then_some((d, candidate))
        })
        .collect();
    scored.sort();
    scored
        .into_iter()
        .take(3)
        .map(|(_, n)| n.to_owned())
        .collect()
}

/// Levenshtein distance over chars (`strsim`'s).
fn edit_distance(a: &str, b: &str) -> usize {
    strsim::levenshtein(a, b)
}

/// Every expected connection of model `model` checked at once: every mismatch (unknown name,
/// wrong type, wrong causality) in one [`Error::Connections`]. `find` gives a variable's type
/// and causality, `names` every variable's name (for the suggestions, asked only when a name
/// is unknown).
pub fn check_connections(
    model: &str,
    expected: &[Expected<'_>],
    find: impl Fn(&str) -> Option<(VarType, Causality)>,
    names: impl FnOnce() -> Vec<String>,
) -> Result<(), Error> {
    let mut mismatches = Vec::new();
    let mut names = Some(names);
    let mut known: Vec<String> = Vec::new();
    for e in expected {
        let Some((var_type, causality)) = find(e.name) else {
            if let Some(all) = names.take() {
                known = all();
            }
            mismatches.push(Mismatch::Unknown {
                name: e.name.to_owned(),
                suggestions: nearest_names(e.name, known.iter().map(String::as_str)),
            });
            continue;
        };
        if var_type != e.var_type {
            mismatches.push(Mismatch::Type {
                name: e.name.to_owned(),
                expected: e.var_type,
                found: var_type,
            });
        }
        if causality != e.causality {
            mismatches.push(Mismatch::Causality {
                name: e.name.to_owned(),
                expected: e.causality,
                found: causality,
            });
        }
    }
    if mismatches.is_empty() {
        Ok(())
    } else {
        Err(Error::Connections {
            model: model.to_owned(),
            mismatches,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn edit_distance_is_levenshtein() {
        assert_eq!(edit_distance("kitten", "sitting"), 3);
        assert_eq!(edit_distance("", "abc"), 3);
        assert_eq!(edit_distance("Omega[1]", "Omega[1]"), 0);
    }

    #[test]
    fn close_names_and_elements_of_the_same_array_are_suggested() {
        let names = ["Omega[1]", "Omega[2]", "m", "Ixx", "gust_tau"];
        assert_eq!(nearest_names("ixx", names), ["Ixx"]);
        assert_eq!(nearest_names("Omega[9]", names), ["Omega[1]", "Omega[2]"]);
        assert!(nearest_names("completely_else", names).is_empty());
    }
}
