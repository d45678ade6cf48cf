//! # fmi3_import — an FMI 3.0 Co-Simulation importer
//!
//! The FMI 3.0 importer on `fmi_import`, the core it shares with `fmi2_import` (archive
//! unpacking, library loading, the XML tree, attribute errors, "did you mean" names, call
//! errors, the message buffer, FMU states, the [`fmi_import::CoSimFmu`] / [`fmi_import::Slave`]
//! traits, implemented here); it does not depend on `fmi2_import`:
//!
//! * [`Fmu::open`] unpacks the archive, parses `modelDescription.xml` into a typed
//!   [`ModelDescription`] (`Float64`, `Int32`, `Boolean`, `String`, `Enumeration` variables,
//!   `<Dimension>` arrays, `instantiationToken`, causality / variability / initial), loads
//!   `binaries/<x86_64-linux|aarch64-linux|x86_64-windows|…>/<id>.<so|dll|dylib>` for the host
//!   ([`PLATFORM`]) and resolves the FMI 3.0 function table (`fmi_abi::fmi3::Functions<AsDeclared>`). Each failure names the file,
//!   element, attribute or symbol.
//! * [`Instance`]: `fmi3InstantiateCoSimulation` (the token of the description, or one given),
//!   initialization with tolerance and stop time, [`Instance::do_step`] with its out-arguments
//!   ([`StepResult`]), typed getters and setters whose `nValues` is the slice length (arrays:
//!   one call reads a whole vector), FMU states and their serialization, terminate, reset.
//!   The FMU's messages go to a per-instance buffer through FMI 3.0's (non-variadic) logger.
//! * Statuses map to `Ok(`[`Outcome`]`)` (`fmi3OK`, `fmi3Warning`) or `Err(`[`CallError`]`)`
//!   with the status, the function and the messages the FMU logged during the call.
//!
//! ```no_run
//! use fmi3_import::{Fmu, VarType};
//!
//! # fn main() -> Result<(), fmi3_import::Error> {
//! let fmu = Fmu::open("target/fmu/fmi3/octorotor_plant.fmu")?;
//! let y = fmu.vr("y", VarType::Float64)?;
//! let mut plant = fmu.instantiate("plant")?;
//! plant.enter_initialization_mode(None, 0.0, Some(1.0))?;
//! plant.exit_initialization_mode()?;
//! let mut out = [0.0; 12];
//! plant.get_float64(&[y], &mut out)?; // the whole array in one call
//! plant.do_step(0.0, 1e-3)?;
//! plant.terminate()?;
//! # Ok(())
//! # }
//! ```

#![warn(missing_docs)]

mod cosim;
mod description;
mod fmu;
mod instance;

pub use description::{
    Causality, CoSimulation, ModelDescription, ValueReference, VarType, Variable, VariableKind,
};
pub use fmi_import::{
    CallError, DefaultExperiment, DescriptionError, Echo, Error, FmuState, Initial, LogMessage,
    Outcome, Status, Variability,
};
pub use fmu::{Fmu, PLATFORM, binary_entry};
pub use instance::{Instance, InstanceOptions, StepResult};

// The threading contract, checked at compile time: `Fmu` may be shared, an `Instance` (and
// its states) moved to another thread but not shared.
const _: () = {
    const fn shared<T: Send + Sync>() {}
    const fn movable<T: Send>() {}
    shared::<Fmu>();
    shared::<Error>();
    movable::<Instance>();
    movable::<FmuState>();
};
