//! # fmi2 — a generic FMI 2.0 Co-Simulation export layer
//!
//! No crate on crates.io exports FMI 2.0, so this one does, in the shape of the Reference
//! FMUs' single C wrapper: one generic layer owns the C ABI, the call-sequence checks, the
//! logging and the FMUstate; a model is a variable table plus a `do_step`.
//!
//! ```ignore
//! use fmi2::{CoSimModel, ModelInfo, Variable, ModelError, StepOutcome, Log};
//! struct MyModel { /* fixed-size state */ }
//! impl CoSimModel for MyModel {
//!     const INFO: ModelInfo = ModelInfo::new("my_model", "MyModel");
//!     const VARIABLES: &'static [Variable] = &[ /* ... */ ];
//!     /* new, get_real/set_real..., do_step, save_state/restore_state */
//! }
//! fmi2::export_fmi2!(MyModel);
//! ```
//!
//! ## What is supported
//! - **FMI 2.0 Co-Simulation only** (`fmuType = fmi2CoSimulation`; Model Exchange is refused
//!   at `fmi2Instantiate`), binary FMUs for `linux64` and `win64` (docs/fmi.md, "Platforms").
//! - Real, Integer, Boolean and String variables; all 15 legal causality/variability pairs and
//!   the `initial` rules of FMI 2.0 §2.2.7, checked ([`table::validate`]) at instantiation, when
//!   the XML is generated and in a unit test the macro adds to every FMU crate.
//! - The full state machine of FMI 2.0 §4.2.4 (instantiated → initializationMode →
//!   stepComplete/stepFailed → terminated, plus error and fatal); each call out of sequence
//!   returns `fmi2Error` and logs "fmi2XXX: Illegal call sequence". Per-variable set rules:
//!   see [`instance::settable`].
//! - **Argument errors leave the instance unchanged** (unlike the Reference FMUs, which move to
//!   *terminated*): NULL pointers, unknown or mistyped value references (the whole vr array is
//!   checked before anything is written), non-finite or out-of-[min, max] Reals, Booleans other
//!   than 0/1, a step size that is not finite and > 0, a communication point that differs from
//!   the FMU time by more than 1e-9·max(1, |t|), a step past `stopTime`.
//!   A *model* failure ([`ErrorKind::Failed`]) moves the instance to *error* (only
//!   `fmi2Reset`, `fmi2SetFMUstate`, `fmi2FreeInstance` and debugging getters are then allowed);
//!   a panic anywhere, or a non-finite Real output/local after a step, returns `fmi2Fatal` and
//!   moves it to *fatal* (only `fmi2FreeInstance`). Every export runs inside `catch_unwind`,
//!   so FMU crates must keep the default `panic = "unwind"`.
//! - FMUstate get/set/free and serialization in one versioned, pointer-free byte format with a
//!   GUID check and a SHA-256 checksum ([`state`]); a state saved in one process restores in
//!   another; a truncated, corrupted or foreign buffer is rejected with the instance unchanged.
//! - Capability flags: `canHandleVariableCommunicationStepSize`, `canGetAndSetFMUstate`,
//!   `canSerializeFMUstate`, `canNotUseMemoryManagementFunctions` = true;
//!   `canInterpolateInputs`, `providesDirectionalDerivative`, `canRunAsynchronuously` = false;
//!   `maxOutputDerivativeOrder` = 0. The corresponding functions
//!   (`fmi2GetDirectionalDerivative`, `fmi2SetRealInputDerivatives`,
//!   `fmi2GetRealOutputDerivatives`, `fmi2CancelStep`) return a logged `fmi2Error`; the status
//!   queries return `fmi2Discard` except `fmi2GetRealStatus(fmi2LastSuccessfulTime)` and
//!   `fmi2GetBooleanStatus(fmi2Terminated)`, as FMI 2.0 prescribes.
//! - Logging through the host's variadic logger, always as `("%s", message)`; categories
//!   `logEvents`, `logStatusWarning`, `logStatusDiscard`, `logStatusError`, `logStatusFatal`,
//!   `logCalls`, `logAll`. Errors are always sent when a logger exists.
//! - No global state: any number of instances, each `Send`. The layer allocates nothing in
//!   `fmi2DoStep`, `fmi2GetReal` and `fmi2SetReal` (errors and enabled trace logging aside).
//! - The GUID is a SHA-256 of the interface ([`guid`]), known to the binary from its table.
//!
//! Helpers for models with many variables: [`blocks`] builds indexed variable blocks
//! (`y[1]`…`y[12]`) into a `const` table; [`store::Store`] keeps every parameter and input at
//! its start value and as set, allocation-free.
//!
//! ## How an FMU crate gets its modelDescription.xml
//! [`export_fmi2!`] adds a non-standard symbol `fmi2rs_get_text` to the binary. The packager
//! ([`package::package_binary`], feature `package`, also the `fmi2-pack` tool) `dlopen`s the
//! built `.so`, reads the XML and the documentation table from it and zips them with the same
//! binary. This works for any number of FMU crates in one workspace — linking two FMU crates
//! into one tool would clash on the `fmi2*` symbols — and the XML can never come from another
//! build than the binary. In unit tests, call [`model_description::<M>()`] directly.

pub mod blocks;
pub mod conformance;
pub mod export;
pub mod ffi;
pub mod guid;
pub mod instance;
pub mod logging;
pub mod model;
#[cfg(feature = "package")]
pub mod package;
pub mod state;
pub mod store;
pub mod table;
pub mod types;
pub mod units;
pub mod uri;
pub mod xml;

pub use logging::{Category, Log};
pub use model::{
    CoSimModel, DefaultExperiment, ErrorKind, Experiment, InstantiationInfo, ModelError, ModelInfo,
    StepOutcome,
};
pub use table::{Causality, Initial, Start, TableError, VarType, Variability, Variable};

/// The modelDescription.xml of a model (validates its table first).
pub fn model_description<M: CoSimModel>() -> Result<String, TableError> {
    xml::model_description(&M::INFO, M::VARIABLES)
}

/// The GUID of a model, as written into its modelDescription.xml.
pub fn guid<M: CoSimModel>() -> String {
    guid::guid(&M::INFO, M::VARIABLES)
}

/// A complete documentation/index.html for a model, with the caller's prose (HTML fragment).
pub fn documentation_html<M: CoSimModel>(prose_html: &str) -> String {
    xml::documentation_html(&M::INFO, M::VARIABLES, prose_html)
}
