//! # fmi_core — the version-neutral core of the FMI Co-Simulation export layers
//!
//! No crate on crates.io exports FMI 2.0 or 3.0 Co-Simulation FMUs, so this workspace does,
//! in the shape of the Reference FMUs (one `cosimulation.c` under two thin `fmi2Functions.c` /
//! `fmi3Functions.c`): this crate is everything both standards share, and the `fmi2` and
//! `fmi3` crates are translations of their C API onto it, siblings that do not depend on each
//! other. A model is an interface (a variable table) plus a `do_step`:
//!
//! ```ignore
//! use fmi_core::{CoSimModel, Interface, ModelInfo, Variable, ModelError, StepOutcome, Log};
//! struct MyModel { /* fixed-size state */ }
//! const INFO: ModelInfo = ModelInfo::new("my_model", "MyModel");
//! static VARIABLES: [Variable; 3] = [ /* ... */ ];
//! impl CoSimModel for MyModel {
//!     fn interface(_: &InstantiationInfo) -> Result<&'static Interface, ModelError> {
//!         Ok(Interface::compiled(&INFO, &VARIABLES)?)
//!     }
//!     /* new, get_real/set_real..., do_step, save_state/restore_state */
//! }
//! fmi2::export_fmi2!(MyModel);
//! fmi3::export_fmi3!(MyModel); // the same cdylib: fmi2* and fmi3* symbols do not clash
//! ```
//!
//! ## What is here
//! - [`model`]: the [`CoSimModel`] trait, its errors and the values the layer hands it.
//! - [`interface`]: a model's [`Interface`] — its [`ModelInfo`] and variable table validated
//!   once, with the index, the per-variable set rules and the GUID derived from it — compiled
//!   into the binary ([`Interface::compiled`]) or built at run time from a file
//!   ([`Interface::intern`]), so one prebuilt binary can serve any interface.
//! - [`table`], [`blocks`], [`store`], [`units`]: the variable table (all 15 legal
//!   causality/variability pairs and the `initial` rules of FMI 2.0 §2.2.7, checked by
//!   [`table::validate`]), `const` blocks of vector signals, the parameters and inputs of a
//!   table kept at their start values, the unit grammar.
//! - [`instance`]: the instance `Instance<M, S>` of model `M` made through standard `S`
//!   ([`Standard`]): the state machine (instantiated → initializationMode →
//!   stepComplete/stepFailed → terminated, plus error and fatal), the per-variable set rules,
//!   the argument checks (argument errors leave the instance unchanged), stepping at the
//!   master's communication point, the status queries' values.
//! - [`frame`]: the frame every export runs in (`catch_unwind`, the instance-header check
//!   against foreign instances, the state mask, the call trace, the error report) and the
//!   bodies both standards share (instantiation after the standard's own argument checks,
//!   freeing, debug logging, the FMU-state functions, the build-time texts).
//! - [`state`]: the one versioned, pointer-free FMUstate byte format with a GUID check and a
//!   SHA-256 checksum (a state saved through either standard restores through either).
//! - [`logging`]: one logger per instance, sending through the standard's [`logging::Sink`].
//! - [`guid`], [`xml`]: the GUID (a SHA-256 of the interface: the same for both standards) and
//!   the parts of modelDescription.xml and documentation/index.html both standards write.
//! - [`uri`]: `file:` URIs; [`conformance`]: checks of a model's optional fast paths;
//!   `package` (feature `package`): deterministic, atomic `.fmu` archives.
//!
//! No global state except the per-process caches of interfaces, indexes and interned strings:
//! any number of instances, each `Send`. The layer allocates nothing in a step, in the Real
//! getters and in the Real setters (errors and enabled trace logging aside).

pub mod blocks;
pub mod conformance;
pub mod frame;
pub mod guid;
pub mod instance;
pub mod interface;
pub mod logging;
pub mod model;
#[cfg(feature = "package")]
pub mod package;
pub mod state;
pub mod status;
pub mod store;
pub mod table;
pub mod units;
pub mod uri;
pub mod xml;

pub use instance::{MachineState, Standard};
pub use interface::{Interface, intern_str, intern_vrs};
pub use logging::{Category, Log};
pub use model::{
    CoSimModel, DefaultExperiment, ErrorKind, Experiment, InstantiationInfo, ModelError, ModelInfo,
    StepOutcome,
};
pub use status::Status;
pub use table::{Causality, Initial, Start, TableError, VarType, Variability, Variable};

/// The build-time interface of a model ([`InstantiationInfo::build_time`]): what its
/// modelDescription.xml is written from and its unit tests check.
pub fn interface<M: CoSimModel>() -> Result<&'static Interface, ModelError> {
    M::interface(&InstantiationInfo::build_time())
}
