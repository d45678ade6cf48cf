//! The importer's [`Error`]. A failed call is `fmi2_import`'s [`CallError`] (the FMI 3.0
//! statuses have the values of FMI 2.0's and are spelled `fmi3…` for `fmi3…` functions), and
//! reading the archive fails with `fmi2_import`'s errors (the archive is unpacked by its code).

use std::path::PathBuf;

use fmi2_import::{CallError, DescriptionError, LogMessage};

use crate::description::{ValueReference, VarType};

/// Everything that can go wrong opening an FMI 3.0 FMU or using it.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// Reading or unpacking the archive failed (I/O, not a zip, no modelDescription.xml), or
    /// `dlopen` failed.
    #[error(transparent)]
    Open(#[from] fmi2_import::Error),
    /// `modelDescription.xml` is malformed or not FMI 3.0 Co-Simulation.
    #[error("{file}: {source}")]
    Description {
        /// `<fmu>/modelDescription.xml`, or the file read.
        file: String,
        /// What is wrong, naming element, attribute and line.
        source: Box<DescriptionError>,
    },
    /// No binary for this platform in the archive.
    #[error(
        "FMU `{fmu}` has no binary `{entry}` for this platform (model identifier `{model_identifier}`; the archive has {})",
        if present.is_empty() { String::from("no binaries/ entries") } else { present.join(", ") }
    )]
    MissingBinary {
        /// The `.fmu` file.
        fmu: PathBuf,
        /// The entry looked for, e.g. `binaries/x86_64-linux/octorotor_plant.so`.
        entry: String,
        /// `CoSimulation/@modelIdentifier`.
        model_identifier: String,
        /// The platform tuples the archive does have.
        present: Vec<String>,
    },
    /// A function of the FMI 3.0 Co-Simulation interface is not exported.
    #[error("`{path}`: {source}")]
    MissingSymbol {
        /// The shared library.
        path: PathBuf,
        /// Which symbol.
        source: crate::abi::MissingSymbol,
    },
    /// `fmi3GetVersion` answers something other than 3.x.
    #[error("`{path}` is not an FMI 3.0 binary: fmi3GetVersion() returned \"{version}\"")]
    IncompatibleBinary {
        /// The shared library.
        path: PathBuf,
        /// What it answered.
        version: String,
    },
    /// `fmi3InstantiateCoSimulation` returned NULL (for example: a wrong instantiation token).
    #[error(
        "fmi3InstantiateCoSimulation(\"{instance}\") returned NULL{}",
        messages_text(messages)
    )]
    Instantiate {
        /// The instance name asked for.
        instance: String,
        /// What the FMU logged meanwhile.
        messages: Vec<LogMessage>,
    },
    /// `canBeInstantiatedOnlyOncePerProcess="true"` and an instance exists.
    #[error(
        "model `{model_identifier}` declares canBeInstantiatedOnlyOncePerProcess and already has a live instance"
    )]
    OnlyOncePerProcess {
        /// `CoSimulation/@modelIdentifier`.
        model_identifier: String,
    },
    /// An FMI call returned `fmi3Discard`, `fmi3Error` or `fmi3Fatal`.
    #[error(transparent)]
    Call(#[from] CallError),
    /// A capability flag of `<CoSimulation>` is false.
    #[error("{function} is not available: modelDescription.xml does not declare {flag}=\"true\"")]
    Unsupported {
        /// The FMI function.
        function: &'static str,
        /// The capability flag.
        flag: &'static str,
    },
    /// No variable of that name.
    #[error(
        "model `{model}` has no variable `{name}`{}",
        suggestions_text(suggestions)
    )]
    UnknownVariable {
        /// The name asked for.
        name: String,
        /// `modelName`.
        model: String,
        /// Up to three similar names.
        suggestions: Vec<String>,
    },
    /// No variable with that value reference.
    #[error("model `{model}` has no variable with value reference {vr}")]
    UnknownValueReference {
        /// The value reference.
        vr: ValueReference,
        /// `modelName`.
        model: String,
    },
    /// The variable exists with another type.
    #[error("variable `{name}` of model `{model}` is {found}, not {expected}")]
    WrongType {
        /// The name.
        name: String,
        /// `modelName`.
        model: String,
        /// The type asked for.
        expected: VarType,
        /// The declared type.
        found: VarType,
    },
    /// An [`FmuState`](crate::FmuState) used with an instance that did not make it.
    #[error("this FMU state belongs to another instance")]
    ForeignState,
    /// A string for the FMU contains a NUL byte.
    #[error("{what} contains a NUL byte")]
    NulInString {
        /// Which argument.
        what: &'static str,
    },
}

fn messages_text(messages: &[LogMessage]) -> String {
    if messages.is_empty() {
        String::from("; the FMU logged nothing")
    } else {
        let texts: Vec<String> = messages.iter().map(|m| m.message.clone()).collect();
        format!(": {}", texts.join(" | "))
    }
}

fn suggestions_text(suggestions: &[String]) -> String {
    if suggestions.is_empty() {
        String::new()
    } else {
        let quoted: Vec<String> = suggestions.iter().map(|s| format!("`{s}`")).collect();
        format!(" (did you mean {}?)", quoted.join(", "))
    }
}
