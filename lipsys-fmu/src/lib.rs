//! # lipsys-fmu — the FMUs of your own system
//!
//! One prebuilt pair of binaries serves every system file: the plant FMU ([`PlantModel`]:
//! `lipsys::plant::Plant` with additive actuator and sensor faults and measurement noise) and
//! the FTC controller FMU ([`FtcModel`]: the observer and SPEC §6's control law of
//! `lipsys::controller`). What is per system lives in the archive: `resources/system.toml`
//! (and the controller's `resources/gains.toml`), read at instantiation, and the
//! modelDescription.xml, written by `octoftc fmus` ([`package`], feature `package`) from the
//! same table the binary builds ([`layout`]) — so the GUID, the names and the value references
//! agree without a compiler on the user's machine.
//!
//! The binaries are the cdylib crates `lipsys-plant-fmu` and `lipsys-ftc-fmu` (one each: two
//! FMU models in one binary would clash on the fmi2*/fmi3* symbols, docs/fmi.md).

pub mod definition;
pub mod ftc;
pub mod layout;
#[cfg(feature = "package")]
pub mod package;
pub mod plant;
mod values;

pub use ftc::FtcModel;
pub use plant::PlantModel;
