//! # fmi3 — the FMI 3.0 Co-Simulation export layer
//!
//! The FMI 3.0 C API as a translation onto the version-neutral core `fmi_core`: the same
//! model (`fmi_core::CoSimModel`: an interface and a `do_step`) as the FMI 2.0 layer `fmi2`
//! exports, with nothing of the shared behaviour written again — the instance, its state
//! machine, the per-variable set rules, bounds and validation, the FMU-state format, the panic
//! boundary, the instance header check and the logging are the core's, run with [`Fmi3`]
//! (docs/fmi.md, "FMI 3.0"). This crate does not depend on `fmi2`. It adds:
//!
//! - [`types`]: the FMI 3.0 C types, by hand (checked in `tests/c_types.rs`);
//! - [`Fmi3`]: the core's [`Standard`] for FMI 3.0 — its state names, its magic word, a step
//!   discarded before any of it was computed keeps Step Mode, the array layout per instance;
//! - [`layout`]: the FMI 3.0 variables of the table (each `fmi_core::blocks` block an array);
//! - [`xml`]: the FMI 3.0 modelDescription.xml;
//! - [`ffi`] and [`export_fmi3!`]: the exported functions;
//! - `package` (feature `package`): `.fmu` archives with binaries for any list of platforms.
//!
//! ```ignore
//! fmi2::export_fmi2!(MyModel);
//! fmi3::export_fmi3!(MyModel); // same cdylib: fmi2* and fmi3* symbols do not clash
//! ```

pub mod export;
pub mod ffi;
pub mod layout;
#[cfg(feature = "package")]
pub mod package;
pub mod types;
pub mod xml;

#[doc(hidden)]
pub use fmi_core;
use fmi_core::{CoSimModel, Interface, MachineState, Standard};

/// FMI 3.0 as the core's [`Standard`].
pub struct Fmi3;

impl Standard for Fmi3 {
    const NAME: &'static str = "FMI 3.0";
    const INSTANCE_MAGIC: u64 = u64::from_le_bytes(*b"FMI3INST");
    const DO_STEP: &'static str = "fmi3DoStep";
    const TOKEN: &'static str = "instantiationToken";
    const TRUE: &'static str = "fmi3True";
    const FALSE: &'static str = "fmi3False";
    /// FMI 3.0 §2.2.3: fmi3Discard leaves the FMU "in the same state as before the call".
    const DISCARD_KEEPS_STEP_MODE: bool = true;
    type InstanceData = ffi::InstanceData;

    /// FMI 3.0 calls stepComplete *Step Mode*; stepFailed is Step Mode after an fmi3Discard of
    /// a step the model computed in part, from which only a restore, reset or terminate leads
    /// on (a discard of a step not computed at all keeps Step Mode).
    fn state_name(s: MachineState) -> &'static str {
        match s {
            MachineState::Instantiated => "Instantiated",
            MachineState::InitializationMode => "Initialization Mode",
            MachineState::StepComplete => "Step Mode",
            MachineState::StepFailed => "Step Mode after fmi3Discard",
            MachineState::Terminated => "Terminated",
            MachineState::Error => "error",
            MachineState::Fatal => "fatal",
        }
    }

    /// The array layout of the interface: a table whose blocks are not FMI 3.0 arrays is
    /// refused at `fmi3InstantiateCoSimulation`.
    fn instance_data(interface: &'static Interface) -> Result<ffi::InstanceData, String> {
        Ok(ffi::InstanceData {
            layout: layout::layout_of(interface.variables()).map_err(|e| e.to_string())?,
            scratch: Vec::new(),
        })
    }
}

/// The line of `documentation/index.html` that names the standard before the token.
pub const DOCUMENTATION_STANDARD: &str = "FMI 3.0 Co-Simulation, instantiation token";

/// The FMI 3.0 modelDescription.xml of a model (its build-time interface).
pub fn model_description<M: CoSimModel>() -> Result<String, String> {
    let i = fmi_core::interface::<M>().map_err(|e| e.to_string())?;
    xml::model_description(i.info(), i.variables()).map_err(|e| e.to_string())
}
