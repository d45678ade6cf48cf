//! # fmi2 — the FMI 2.0 Co-Simulation export layer
//!
//! The FMI 2.0 C API as a translation onto the version-neutral core `fmi_core` (the model
//! trait, the instance and its state machine, the FMU-state format, the panic frame, logging,
//! the variable table): this crate adds only what FMI 2.0 spells its own way.
//!
//! - [`types`]: the FMI 2.0 C types, by hand (checked in `tests/c_types.rs`);
//! - [`Fmi2`]: the core's [`Standard`] for FMI 2.0 — its state names, its magic word, a
//!   discarded step enters *stepFailed*;
//! - [`ffi`] and [`export_fmi2!`]: the 34 exported functions;
//! - [`xml`]: the FMI 2.0 modelDescription.xml (every variable a `<ScalarVariable>`);
//! - `package` (feature `package`): `.fmu` archives with `linux64`/`win64`/`darwin64` binaries.
//!
//! ```ignore
//! impl fmi_core::CoSimModel for MyModel { /* interface, new, get/set, do_step, state */ }
//! fmi2::export_fmi2!(MyModel);
//! ```
//!
//! ## What is supported
//! - **FMI 2.0 Co-Simulation only** (`fmuType = fmi2CoSimulation`; Model Exchange is refused
//!   at `fmi2Instantiate`), binary FMUs for `linux64` and `win64` (docs/fmi.md, "Platforms").
//! - Real, Integer, Boolean and String variables; every rule of the core (`fmi_core`): the
//!   state machine of FMI 2.0 §4.2.4, argument errors that leave the instance unchanged, the
//!   panic frame, FMUstate get/set/free and serialization, logging through the host's variadic
//!   logger, always as `("%s", message)`.
//! - Capability flags: `canHandleVariableCommunicationStepSize`, `canGetAndSetFMUstate`,
//!   `canSerializeFMUstate`, `canNotUseMemoryManagementFunctions` = true;
//!   `canInterpolateInputs`, `providesDirectionalDerivative`, `canRunAsynchronuously` = false;
//!   `maxOutputDerivativeOrder` = 0. The corresponding functions
//!   (`fmi2GetDirectionalDerivative`, `fmi2SetRealInputDerivatives`,
//!   `fmi2GetRealOutputDerivatives`, `fmi2CancelStep`) return a logged `fmi2Error`; the status
//!   queries return `fmi2Discard` except `fmi2GetRealStatus(fmi2LastSuccessfulTime)` and
//!   `fmi2GetBooleanStatus(fmi2Terminated)`, as FMI 2.0 prescribes.
//!
//! ## How an FMU crate gets its modelDescription.xml
//! [`export_fmi2!`] adds a non-standard symbol `fmi2rs_get_text` to the binary. The packager
//! (`package::package_binary`, feature `package`, also the `fmi2-pack` tool) `dlopen`s the
//! built `.so`, reads the XML and the documentation table from it and zips them with the same
//! binary. This works for any number of FMU crates in one workspace — linking two FMU crates
//! into one tool would clash on the `fmi2*` symbols — and the XML can never come from another
//! build than the binary. In unit tests, call [`model_description::<M>()`] directly.

pub mod export;
pub mod ffi;
#[cfg(feature = "package")]
pub mod package;
pub mod types;
pub mod xml;

#[doc(hidden)]
pub use fmi_core;
use fmi_core::{CoSimModel, Interface, MachineState, Standard};

/// FMI 2.0 as the core's [`Standard`].
pub struct Fmi2;

impl Standard for Fmi2 {
    const NAME: &'static str = "FMI 2.0";
    const INSTANCE_MAGIC: u64 = u64::from_le_bytes(*b"FMI2INST");
    const DO_STEP: &'static str = "fmi2DoStep";
    const TOKEN: &'static str = "GUID";
    const TRUE: &'static str = "fmi2True";
    const FALSE: &'static str = "fmi2False";
    /// FMI 2.0 §4.2.2: after `fmi2Discard` only a restore, a reset or terminate lead on.
    const DISCARD_KEEPS_STEP_MODE: bool = false;
    type InstanceData = ();

    fn state_name(s: MachineState) -> &'static str {
        s.name()
    }

    fn instance_data(_: &'static Interface) -> Result<(), String> {
        Ok(())
    }
}

/// The line of `documentation/index.html` that names the standard before the GUID.
pub const DOCUMENTATION_STANDARD: &str = "FMI 2.0 Co-Simulation, GUID";

/// The FMI 2.0 modelDescription.xml of a model (its build-time interface).
pub fn model_description<M: CoSimModel>() -> Result<String, String> {
    let i = fmi_core::interface::<M>().map_err(|e| e.to_string())?;
    xml::model_description(i.info(), i.variables()).map_err(|e| e.to_string())
}

/// The GUID of a model, as written into its modelDescription.xml.
pub fn guid<M: CoSimModel>() -> String {
    fmi_core::interface::<M>()
        .map(|i| i.guid().to_owned())
        .unwrap_or_default()
}

/// A complete documentation/index.html for a model, with the caller's prose (HTML fragment).
pub fn documentation_html<M: CoSimModel>(prose_html: &str) -> Result<String, String> {
    let i = fmi_core::interface::<M>().map_err(|e| e.to_string())?;
    Ok(fmi_core::xml::documentation_html(
        i,
        DOCUMENTATION_STANDARD,
        prose_html,
    ))
}
