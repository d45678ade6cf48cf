//! # fmi3 — FMI 3.0 Co-Simulation on the shared core of `fmi2`
//!
//! The same model (`fmi2::CoSimModel`: a variable table and a `do_step`) exported through the
//! FMI 3.0 C ABI. Nothing of the FMI 2.0 layer's behaviour is written again: the instance, its
//! state machine, the per-variable set rules, bounds and validation, the FMU-state format, the
//! panic boundary, the instance header check and the logging are `fmi2`'s, run with
//! `fmi2::instance::Version::Fmi3` (docs/fmi.md, "FMI 3.0"). This crate adds:
//!
//! - [`types`]: the FMI 3.0 C types, by hand (checked in `tests/c_types.rs`);
//! - [`layout`]: the FMI 3.0 variables of the table (each `fmi2::blocks` block an array);
//! - [`xml`]: the FMI 3.0 modelDescription.xml;
//! - [`ffi`] and [`export_fmi3!`]: the exported functions;
//! - `package` (feature `package`): `.fmu` archives with binaries for any list of platforms.
//!
//! ```ignore
//! fmi2::export_fmi2!(MyModel);
//! fmi3::export_fmi3!(MyModel); // same cdylib: fmi2* and fmi3* symbols do not clash
//! ```

pub use fmi2;

pub mod export;
pub mod ffi;
pub mod layout;
#[cfg(feature = "package")]
pub mod package;
pub mod types;
pub mod xml;

/// The FMI 3.0 modelDescription.xml of a model.
pub fn model_description<M: fmi2::CoSimModel>() -> Result<String, fmi2::TableError> {
    xml::model_description(&M::INFO, M::VARIABLES)
}
