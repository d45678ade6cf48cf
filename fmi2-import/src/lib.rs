//! # fmi2_import — an FMI 2.0 Co-Simulation importer
//!
//! Loads any FMI 2.0 Co-Simulation `.fmu` through the FMI C ABI — it knows nothing of how
//! the FMU was built — and wraps it in safe types. What importing is in both standards (the
//! archive, the XML tree and its errors, call errors, the message buffer, FMU states, the
//! [`fmi_import::CoSimFmu`] / [`fmi_import::Slave`] traits, implemented here) is
//! `fmi_import`'s; `fmi3_import` is the FMI 3.0 sibling.
//!
//! * [`Fmu::open`] unpacks the archive into a temporary directory owned by the [`Fmu`],
//!   parses `modelDescription.xml` into a typed [`ModelDescription`], `dlopen`s
//!   `binaries/linux64/<modelIdentifier>.so` and resolves every Co-Simulation function up
//!   front. Each way this can fail is a distinct [`Error`] naming the file, element,
//!   attribute or symbol.
//! * [`Fmu::instantiate`] gives an [`Instance`]: typed calls for the whole Co-Simulation
//!   state machine, getters/setters by value reference on slices (Real and Integer get/set
//!   never allocate), FMU states ([`FmuState`]) and their serialization. The instance is
//!   freed on drop and keeps the library loaded meanwhile; several instances of one FMU and
//!   FMUs from different files can coexist.
//! * A call returns `Ok(`[`Outcome`]`)` for `fmi2OK` / `fmi2Warning` and
//!   `Err(`[`CallError`]`)` for `fmi2Discard` / `fmi2Error` / `fmi2Fatal`, carrying the
//!   status, the function name and the messages the FMU logged during the call.
//! * The FMU's logger (a C variadic function, so it lives in `csrc/logger.c`, compiled by
//!   `build.rs`) formats each message with `vsnprintf` and hands it to the instance, which
//!   keeps the last [`InstanceOptions::max_messages`] and can echo them ([`Echo`]).
//! * [`ModelDescription::vr_real`] and friends map names to value references (an unknown
//!   name is an error that suggests close names); [`ModelDescription::check_connections`]
//!   checks a whole interface and reports every mismatch at once.
//!
//! ```no_run
//! use fmi2_import::{Expected, Fmu};
//!
//! # fn main() -> Result<(), fmi2_import::Error> {
//! let fmu = Fmu::open("lag.fmu")?;
//! fmu.check_connections(&[Expected::real_input("u"), Expected::real_output("y")])?;
//! let (u, y) = (fmu.vr_real("u")?, fmu.vr_real("y")?);
//!
//! let mut slave = fmu.instantiate("lag1")?;
//! slave.setup_experiment(None, 0.0, Some(1.0))?;
//! slave.enter_initialization_mode()?;
//! slave.exit_initialization_mode()?;
//! let (mut t, h) = (0.0, 1e-3);
//! let mut out = [0.0];
//! for _ in 0..1000 {
//!     slave.set_real(&[u], &[1.0])?;
//!     if let Err(e) = slave.do_step(t, h) {
//!         // e.g. "fmi2DoStep returned fmi2Error (instance `lag1`): [logStatusError] …"
//!         eprintln!("{e}");
//!         return Err(e.into());
//!     }
//!     t += h;
//!     slave.get_real(&[y], &mut out)?;
//! }
//! slave.terminate()?;
//! # Ok(())
//! # }
//! ```
//!
//! Threading: [`Fmu`] is `Send + Sync`; [`Instance`] is `Send` but not `Sync`. FMI 2.0.5
//! §2.1 says the functions of one instance need not be thread-safe (so calls on an instance
//! must be serialized: `&mut self`, no `Sync`) while functions of *different* instances may
//! run in parallel threads; `canBeInstantiatedOnlyOncePerProcess` is enforced.
//!
//! Lifetimes at the C boundary: the `fmi2CallbackFunctions` struct and the component
//! environment are kept alive until `fmi2FreeInstance` returns, although FMI 2.0.5 only
//! requires the struct during `fmi2Instantiate` — FMUs written against earlier wording keep
//! the pointer, and this costs nothing.

#![warn(missing_docs)]

mod cosim;
mod description;
mod ffi;
mod fmu;
mod instance;
mod logging;

pub use description::{CoSimulation, ModelDescription, ModelStructure, ScalarVariable, Unknown};
pub use description::{ValueReference, VariableKind};
pub use fmi_import::{
    CallError, Causality, DefaultExperiment, DescriptionError, Echo, Error, Expected, FmuState,
    Initial, LogBuffer, LogMessage, Mismatch, Outcome, Status, VarType, Variability, archive,
    file_uri, nearest_names, xml,
};
pub use fmu::Fmu;
pub use instance::{Instance, InstanceOptions};

/// The platform folder under `binaries/` for this build (FMI 2.0 §2.3 names:
/// `linux64`, `darwin64`, `win64`, …; for a platform that list lacks, FMI 2.0.5's FMI 3.0
/// platform tuple: `aarch64-linux`).
pub const PLATFORM: &str = if cfg!(all(target_os = "linux", target_arch = "x86_64")) {
    "linux64"
} else if cfg!(all(target_os = "linux", target_arch = "aarch64")) {
    "aarch64-linux"
} else if cfg!(all(target_os = "linux", target_arch = "x86")) {
    "linux32"
} else if cfg!(all(target_os = "macos", target_arch = "x86_64")) {
    "darwin64"
} else if cfg!(all(target_os = "windows", target_arch = "x86_64")) {
    "win64"
} else if cfg!(all(target_os = "windows", target_arch = "x86")) {
    "win32"
} else {
    "unsupported-platform"
};

#[cfg(test)]
mod tests {
    fn send_sync<T: Send + Sync>() {}
    fn send<T: Send>() {}

    #[test]
    fn thread_safety_markers() {
        send_sync::<super::Fmu>();
        send_sync::<super::ModelDescription>();
        send_sync::<super::Error>();
        send::<super::Instance>();
        send::<super::FmuState>();
    }
}
