//! Error types of both importers: one [`Error`] for loading, lookups and the master's calls,
//! one [`CallError`] for an FMI call that returned a status worse than Warning, and the
//! [`Status`] / [`Outcome`] pair. FMI 2.0 and FMI 3.0 number their statuses alike (0..=4);
//! a status is spelled after the function that returned it (`fmi3Error` for `fmi3DoStep`).

use std::fmt;
use std::path::PathBuf;

use crate::description::{Causality, VarType};
use crate::logging::LogMessage;

/// A status as returned by an FMU (or passed to its logger): `fmi2Status` or `fmi3Status`.
///
/// `Unknown` keeps a value outside the standard's enumeration: the ABI carries a C `int`,
/// and a misbehaving FMU must not become undefined behaviour on our side.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Status {
    /// `fmi2OK`
    Ok,
    /// `fmi2Warning`
    Warning,
    /// `fmi2Discard`
    Discard,
    /// `fmi2Error`
    Error,
    /// `fmi2Fatal`
    Fatal,
    /// `fmi2Pending` (only `fmi2DoStep` of an asynchronous FMU may return it)
    Pending,
    /// A value that is not an `fmi2Status`.
    Unknown(i32),
}

impl Status {
    /// Converts the raw C value.
    pub fn from_raw(raw: i32) -> Self {
        match raw {
            0 => Status::Ok,
            1 => Status::Warning,
            2 => Status::Discard,
            3 => Status::Error,
            4 => Status::Fatal,
            5 => Status::Pending,
            other => Status::Unknown(other),
        }
    }

    /// The name the standard gives this status (`fmi2OK`, `fmi2Warning`, …).
    pub fn name(self) -> &'static str {
        match self {
            Status::Ok => "fmi2OK",
            Status::Warning => "fmi2Warning",
            Status::Discard => "fmi2Discard",
            Status::Error => "fmi2Error",
            Status::Fatal => "fmi2Fatal",
            Status::Pending => "fmi2Pending",
            Status::Unknown(_) => "an invalid fmi2Status",
        }
    }
}

impl Status {
    /// The status as the standard of `function` spells it: `fmi3Error` for an `fmi3…`
    /// function (`fmi3_import` shares these types; the values 0–4 are the same in FMI 3.0).
    pub fn spelled_for(self, function: &str) -> String {
        let text = self.to_string();
        if function.starts_with("fmi3") {
            text.replacen("fmi2", "fmi3", 1)
        } else {
            text
        }
    }
}

impl fmt::Display for Status {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Status::Unknown(raw) => write!(f, "an invalid fmi2Status ({raw})"),
            other => f.write_str(other.name()),
        }
    }
}

/// A call that succeeded: `fmi2OK`, or `fmi2Warning` (the call took effect; the FMU's
/// messages are in the instance's log), or `fmi2Pending` from an asynchronous `fmi2DoStep`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Outcome {
    /// `fmi2OK`
    Ok,
    /// `fmi2Warning`: the result is usable, the FMU had something to say.
    Warning,
    /// `fmi2Pending`: an asynchronous step is still running.
    Pending,
}

impl Outcome {
    /// True for `fmi2Warning`.
    pub fn is_warning(self) -> bool {
        self == Outcome::Warning
    }
}

/// An FMI call that returned `fmi2Discard`, `fmi2Error`, `fmi2Fatal` (or a status the
/// call may not return), with the messages the FMU logged during that call.
#[derive(Debug, Clone, PartialEq)]
pub struct CallError {
    /// The FMI function, e.g. `"fmi2DoStep"`.
    pub function: &'static str,
    /// What it returned.
    pub status: Status,
    /// The instance name given to the instantiation.
    pub instance: String,
    /// Everything the FMU logged while this call ran, oldest first.
    pub messages: Vec<LogMessage>,
}

impl CallError {
    /// Discard: the call did not take effect but the instance is usable (for a step: the step
    /// was not completed, e.g. a smaller step may succeed).
    pub fn is_discard(&self) -> bool {
        self.status == Status::Discard
    }

    /// `fmi2Error`: this instance may only be reset or freed (or, after a bad argument,
    /// the FMU may have left its state unchanged; see its documentation).
    pub fn is_error(&self) -> bool {
        self.status == Status::Error
    }

    /// `fmi2Fatal`, or a value that is not an `fmi2Status`: nothing but freeing is safe.
    pub fn is_fatal(&self) -> bool {
        matches!(self.status, Status::Fatal | Status::Unknown(_))
    }
}

impl fmt::Display for CallError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{} returned {} (instance `{}`)",
            self.function,
            self.status.spelled_for(self.function),
            self.instance
        )?;
        if self.messages.is_empty() {
            f.write_str("; the FMU logged nothing during the call")
        } else {
            f.write_str(": ")?;
            for (i, m) in self.messages.iter().enumerate() {
                if i > 0 {
                    f.write_str(" | ")?;
                }
                write!(f, "[{}] {}", m.category, m.message)?;
            }
            Ok(())
        }
    }
}

impl std::error::Error for CallError {}

/// An error in `modelDescription.xml`. `line` is 1-based where known.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum DescriptionError {
    /// Not well-formed XML.
    #[error("line {line}: malformed XML: {message}")]
    Xml {
        /// Where the parser stopped.
        line: usize,
        /// The parser's message.
        message: String,
    },
    /// The root element is not `<fmiModelDescription>`.
    #[error("line {line}: root element is <{found}>, expected <fmiModelDescription>")]
    WrongRoot {
        /// The element found.
        found: String,
        /// Its line.
        line: usize,
    },
    /// `fmiVersion` is not the importer's.
    #[error(
        "line {line}: <fmiModelDescription fmiVersion=\"{found}\">: this importer reads {standard} only (fmiVersion=\"{version}\")"
    )]
    UnsupportedVersion {
        /// The version found.
        found: String,
        /// Its line.
        line: usize,
        /// The importer's standard ("FMI 2.0") and its `fmiVersion` ("2.0").
        standard: &'static str,
        #[allow(missing_docs)]
        version: &'static str,
    },
    /// There is no `<CoSimulation>` element.
    #[error(
        "model `{model_name}` has no <CoSimulation> element: it is not an {standard} Co-Simulation FMU"
    )]
    NoCoSimulation {
        /// `modelName`.
        model_name: String,
        /// The importer's standard.
        standard: &'static str,
    },
    /// A required attribute is absent.
    #[error("line {line}: <{element}> lacks the required attribute `{attribute}`")]
    MissingAttribute {
        /// The element, with its `name` when it has one, e.g. `ScalarVariable name="u"`.
        element: String,
        /// The attribute.
        attribute: &'static str,
        /// The element's line.
        line: usize,
    },
    /// An attribute whose value cannot be used.
    #[error("line {line}: <{element}> attribute `{attribute}`=\"{value}\": expected {expected}")]
    InvalidAttribute {
        /// The element, with its `name` when it has one.
        element: String,
        /// The attribute.
        attribute: String,
        /// Its value.
        value: String,
        /// What was expected.
        expected: String,
        /// The element's line.
        line: usize,
    },
    /// A required child element is absent (e.g. a `ScalarVariable` without a type element).
    #[error("line {line}: <{element}> lacks {expected}")]
    MissingElement {
        /// The parent element.
        element: String,
        /// What child was expected.
        expected: &'static str,
        /// The parent's line.
        line: usize,
    },
    /// Two variables with one name.
    #[error("line {line}: variable name `{name}` is used twice (first on line {first_line})")]
    DuplicateName {
        /// The name.
        name: String,
        /// The second use.
        line: usize,
        /// The first use.
        first_line: usize,
    },
}

/// One way an FMU's interface differs from what a caller expects; see
/// [`CoSimFmu::check_connections`](crate::CoSimFmu::check_connections).
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Mismatch {
    /// No variable of that name.
    Unknown {
        /// The expected name.
        name: String,
        /// Up to three similar names in the model.
        suggestions: Vec<String>,
    },
    /// The variable has another type.
    Type {
        /// The name.
        name: String,
        /// Expected type.
        expected: VarType,
        /// Declared type.
        found: VarType,
    },
    /// The variable has another causality.
    Causality {
        /// The name.
        name: String,
        /// Expected causality.
        expected: Causality,
        /// Declared causality.
        found: Causality,
    },
}

impl fmt::Display for Mismatch {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Mismatch::Unknown { name, suggestions } => {
                write!(f, "`{name}`: no such variable")?;
                write_suggestions(f, suggestions)
            }
            Mismatch::Type {
                name,
                expected,
                found,
            } => write!(f, "`{name}`: expected type {expected}, declared {found}"),
            Mismatch::Causality {
                name,
                expected,
                found,
            } => write!(
                f,
                "`{name}`: expected causality {expected}, declared {found}"
            ),
        }
    }
}

fn write_suggestions(f: &mut fmt::Formatter<'_>, suggestions: &[String]) -> fmt::Result {
    if !suggestions.is_empty() {
        f.write_str(" (did you mean ")?;
        for (i, s) in suggestions.iter().enumerate() {
            if i > 0 {
                f.write_str(", ")?;
            }
            write!(f, "`{s}`")?;
        }
        f.write_str("?)")?;
    }
    Ok(())
}

/// Everything but a failed FMI call's status (that is [`CallError`], also wrapped here).
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// The `.fmu` file could not be read, or unpacking it failed on disk.
    #[error("FMU `{path}`: {source}")]
    Io {
        /// The file or directory involved.
        path: PathBuf,
        /// The OS error.
        source: std::io::Error,
    },
    /// The `.fmu` is not a readable zip archive (missing central directory, truncated, …).
    #[error("FMU `{path}` is not a valid zip archive: {source}")]
    Zip {
        /// The `.fmu` file.
        path: PathBuf,
        /// What the zip reader said.
        source: zip::result::ZipError,
    },
    /// The archive has no `modelDescription.xml` at its root.
    #[error("FMU `{path}` has no modelDescription.xml at the root of the archive")]
    MissingModelDescription {
        /// The `.fmu` file.
        path: PathBuf,
    },
    /// `modelDescription.xml` is malformed or not of the importer's standard.
    #[error("{file}: {source}")]
    Description {
        /// `<fmu>/modelDescription.xml` (or the file a description was read from).
        file: String,
        /// What is wrong (boxed: it is large and rare).
        source: Box<DescriptionError>,
    },
    /// No binary for this platform.
    #[error(
        "FMU `{fmu}` has no binary `{entry}` for this platform (model identifier `{model_identifier}`; the archive has {})",
        if present.is_empty() { String::from("no binaries/ entries") } else { present.join(", ") }
    )]
    MissingBinary {
        /// The `.fmu` file.
        fmu: PathBuf,
        /// The archive entry looked for, e.g. `binaries/linux64/lag.so`.
        entry: String,
        /// `CoSimulation/@modelIdentifier`.
        model_identifier: String,
        /// The platform folders the archive does have.
        present: Vec<String>,
    },
    /// `dlopen` failed (the message says why: wrong architecture, undefined symbol, …).
    #[error("cannot load `{path}`: {source}")]
    LoadLibrary {
        /// The shared object.
        path: PathBuf,
        /// The loader's error.
        source: libloading::Error,
    },
    /// A function the importer needs is not exported by the binary.
    #[error("`{path}` does not export `{symbol}`{}", reason.map(|r| format!(" ({r})")).unwrap_or_default())]
    MissingSymbol {
        /// The function name, e.g. `fmi2DoStep`.
        symbol: &'static str,
        /// The shared object.
        path: PathBuf,
        /// Why it is required when it is one of the optional functions.
        reason: Option<&'static str>,
    },
    /// The binary answers its version query (`fmi2GetVersion`, `fmi2GetTypesPlatform`,
    /// `fmi3GetVersion`) with something other than the ABI the importer declares.
    #[error("`{path}` is not {expected}: {reason}")]
    IncompatibleBinary {
        /// The shared object.
        path: PathBuf,
        /// What the importer loads ("an FMI 2.0 binary with the default types platform").
        expected: &'static str,
        /// What it answered.
        reason: String,
    },
    /// The instantiation function returned NULL.
    #[error("{function}(\"{instance}\") returned NULL{}", fmt_messages(messages))]
    Instantiate {
        /// `fmi2Instantiate`, `fmi3InstantiateCoSimulation`.
        function: &'static str,
        /// The instance name asked for.
        instance: String,
        /// What the FMU logged meanwhile.
        messages: Vec<LogMessage>,
    },
    /// `canBeInstantiatedOnlyOncePerProcess="true"` and an instance already exists.
    #[error(
        "model `{model_identifier}` declares canBeInstantiatedOnlyOncePerProcess and already has a live instance"
    )]
    OnlyOncePerProcess {
        /// `CoSimulation/@modelIdentifier`.
        model_identifier: String,
    },
    /// An FMI call failed.
    #[error(transparent)]
    Call(#[from] CallError),
    /// The FMU does not offer this (optional) function, or its capability flag is false.
    #[error("{function} is not available: {reason}")]
    Unsupported {
        /// The FMI function.
        function: &'static str,
        /// Which symbol or capability flag is missing.
        reason: String,
    },
    /// No variable with that name.
    #[error(
        "model `{model}` has no variable `{name}`{}",
        fmt_suggestions(suggestions)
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
        vr: u32,
        /// `modelName`.
        model: String,
    },
    /// The variable exists with another type (in its standard's names).
    #[error("variable `{name}` of model `{model}` is {found}, not {expected}")]
    WrongType {
        /// The name.
        name: String,
        /// `modelName`.
        model: String,
        /// The type asked for.
        expected: String,
        /// The declared type.
        found: String,
    },
    /// A parameter could not be set: its name and value, then why.
    #[error("`{name}` = {value}")]
    Parameter {
        /// The parameter.
        name: String,
        /// The value given, as a user writes it.
        value: String,
        /// Why it was refused.
        source: Box<Error>,
    },
    /// The FMU's interface differs from the expected connections (every difference listed).
    #[error(
        "model `{model}` does not match the expected connections: {}",
        fmt_list(mismatches)
    )]
    Connections {
        /// `modelName`.
        model: String,
        /// Every difference.
        mismatches: Vec<Mismatch>,
    },
    /// An [`FmuState`](crate::state::FmuState) used with an instance that did not create it.
    #[error("this FMU state belongs to another instance")]
    ForeignState,
    /// A string for the FMU contains a NUL byte.
    #[error("{what} contains a NUL byte")]
    NulInString {
        /// Which argument.
        what: &'static str,
    },
}

fn fmt_messages(messages: &[LogMessage]) -> String {
    if messages.is_empty() {
        String::from("; the FMU logged nothing")
    } else {
        let texts: Vec<String> = messages
            .iter()
            .map(|m| format!("[{}] {}", m.category, m.message))
            .collect();
        format!(": {}", texts.join(" | "))
    }
}

fn fmt_suggestions(suggestions: &[String]) -> String {
    struct S<'a>(&'a [String]);
    impl fmt::Display for S<'_> {
        fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
            write_suggestions(f, self.0)
        }
    }
    S(suggestions).to_string()
}

fn fmt_list(mismatches: &[Mismatch]) -> String {
    let texts: Vec<String> = mismatches.iter().map(ToString::to_string).collect();
    texts.join("; ")
}
