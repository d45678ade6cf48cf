//! The importer's [`Error`]. A failed call is `fmi2_import`'s [`CallError`] (the FMI 3.0
//! statuses have the values of FMI 2.0's and are spelled `fmi3…` for `fmi3…` functions), and
//! the errors both importers share are `fmi2_import::Error` values ([`Error::Shared`]).

use std::path::PathBuf;

use fmi2_import::{CallError, LogMessage};

use crate::description::{ValueReference, VarType};

/// Everything that can go wrong opening an FMI 3.0 FMU or using it.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// An error of a kind both importers share, as `fmi2_import` reports it: reading or
    /// unpacking the archive (I/O, not a zip, no modelDescription.xml), modelDescription.xml
    /// malformed or not FMI 3.0 Co-Simulation (naming file, element, attribute and line),
    /// `dlopen`, an unknown
    /// variable name (with suggestions), a second instance of a once-per-process model, a
    /// state used with another instance, a NUL byte in a string.
    #[error(transparent)]
    Shared(#[from] fmi2_import::Error),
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
        source: fmi_abi::MissingSymbol,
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
    /// No variable with that value reference.
    #[error("model `{model}` has no variable with value reference {vr}")]
    UnknownValueReference {
        /// The value reference.
        vr: ValueReference,
        /// `modelName`.
        model: String,
    },
    /// The variable exists with another type.
    #[error("variable {variable} is {found}, not {expected}")]
    WrongType {
        /// `` `name` of model `modelName` ``.
        variable: String,
        /// The type asked for; the declared type.
        expected: VarType,
        #[allow(missing_docs)]
        found: VarType,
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
