//! # fmi_import — the core of the FMI Co-Simulation importers
//!
//! What importing an FMU is in both standards, written once; `fmi2_import` and `fmi3_import`
//! are the FMI 2.0 and FMI 3.0 importers on it, siblings that do not depend on each other:
//!
//! * [`archive`]: an `.fmu` unpacked into a temporary directory (the binaries of other
//!   platforms left out), its `fmiVersion` read without unpacking, its binary `dlopen`ed;
//! * [`xml`]: the modelDescription.xml element tree and the attribute helpers whose errors
//!   name element, attribute and line ([`DescriptionError`]);
//! * [`description`]: what both standards' descriptions share — `<DefaultExperiment>`, the
//!   types and causality / variability / initial in FMI 2.0's names, the expected connections,
//!   the "did you mean" of an unknown name;
//! * [`error`]: the [`Error`] of both importers, the [`CallError`] of a failed call with what
//!   the FMU logged during it, the [`Status`] / [`Outcome`] pair;
//! * [`logging`]: the per-instance [`LogBuffer`] the FMU's logger fills;
//! * [`state`]: FMU states ([`FmuState`]) usable only with the instance that made them;
//! * [`slave`]: the [`CoSimFmu`] an importer opens and the [`Slave`] it instantiates — the
//!   one interface the runner's master, the tests and any other master drive an FMU of either
//!   standard through, with variables under FMI 2.0-style names and values moved a block at a
//!   time.
//!
//! Threading: an opened FMU is `Send + Sync`; an instance is `Send` but not `Sync` (FMI: the
//! functions of one instance are not called concurrently).

#![warn(missing_docs)]

pub mod archive;
pub mod description;
pub mod error;
pub mod logging;
#[allow(missing_docs)]
pub mod slave;
pub mod state;
pub mod xml;

pub use archive::file_uri;
pub use description::{
    Causality, DefaultExperiment, Expected, Initial, VarType, Variability, nearest_names,
};
pub use error::{CallError, DescriptionError, Error, Mismatch, Outcome, Status};
pub use logging::{Echo, LogBuffer, LogMessage};
pub use slave::{
    CoSimFmu, FmiVersion, Reader, Slave, SlaveOptions, Value, VarInfo, Writer, element_names,
    split_element,
};
pub use state::{FmuState, States};
