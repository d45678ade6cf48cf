//! What a generic FMU binary reads at instantiation: `resources/system.toml` (both FMUs) and
//! `resources/gains.toml` (the controller), validated as `synth` validates them, and the
//! interface built from them. Parsed once per process per distinct content (keyed by the
//! SHA-256 of the texts): a master instantiating a thousand runs of one FMU parses its system
//! once, as a compiled table is built once.

use std::path::Path;
use std::sync::{Arc, Mutex};

use fmi_core::{InstantiationInfo, Interface, ModelError};
use lipsys::System;
use lipsys::gains::SystemGains;
use sha2::{Digest, Sha256};

use crate::layout;

/// The files inside `resources/`.
pub const SYSTEM_FILE: &str = "system.toml";
pub const GAINS_FILE: &str = "gains.toml";

/// The plant FMU's definition.
#[derive(Debug)]
pub struct PlantDefinition {
    pub system: System,
    pub interface: &'static Interface,
    pub stride: u32,
}

/// The controller FMU's definition.
#[derive(Debug)]
pub struct FtcDefinition {
    pub system: System,
    pub gains: SystemGains,
    /// [`sha256_text`] of the gains file (the controller's `gains_hash`).
    pub gains_hash: String,
    pub interface: &'static Interface,
    pub stride: u32,
}

/// `sha256:` + hex of `text`, as the system hash is written.
pub fn sha256_text(text: &str) -> String {
    let digest = Sha256::digest(text.as_bytes());
    let mut s = String::from("sha256:");
    for b in digest {
        s.push_str(&format!("{b:02x}"));
    }
    s
}

/// The text of `dir/file`: a regular file of at most the size `lipsys` reads of its kind
/// (`lipsys::system::MAX_FILE_BYTES`, `lipsys::gains::MAX_FILE_BYTES`), as `synth` reads it.
/// The directory is the master's resource location, so `resources/system.toml` may be a FIFO
/// (an unbounded read would block the instantiation forever) or a link to `/dev/zero` (read
/// until the host runs out of memory): refused by kind before it is opened
/// (docs/reliability.md, F15, as F6 for the octorotor's gains file).
fn read(dir: &Path, file: &str) -> Result<String, ModelError> {
    let path = dir.join(file);
    let max = if file == GAINS_FILE {
        lipsys::gains::MAX_FILE_BYTES
    } else {
        lipsys::system::MAX_FILE_BYTES
    };
    lipsys::files::read_bounded(&path, max).map_err(|e| {
        ModelError::invalid(format!(
            "cannot read {}: {e} (a generated FMU carries its system in resources/{file})",
            path.display()
        ))
    })
}

fn resource_dir(info: &InstantiationInfo) -> Result<&Path, ModelError> {
    info.resource_dir.as_deref().ok_or_else(|| {
        ModelError::invalid(format!(
            "no resource location was given (or it is not a local file): this generic FMU reads \
             its system from resources/{SYSTEM_FILE}"
        ))
    })
}

/// The system of a text, with the file named in errors.
pub fn parse_system(text: &str) -> Result<System, ModelError> {
    System::from_toml_str(text)
        .map_err(|e| ModelError::invalid(format!("resources/{SYSTEM_FILE}: {e}")))
}

/// The gains of a text for `system`: refused when made for another system.
pub fn parse_gains(system: &System, text: &str) -> Result<SystemGains, ModelError> {
    let gains = SystemGains::from_toml_str(text)
        .map_err(|e| ModelError::invalid(format!("resources/{GAINS_FILE}: {e}")))?;
    gains
        .check_system(system)
        .map_err(|e| ModelError::invalid(format!("resources/{GAINS_FILE}: {e}")))?;
    Ok(gains)
}

/// One cache per definition type: (key, definition), for the life of the process.
struct Cache<T>(Mutex<Vec<([u8; 32], Arc<T>)>>);

impl<T> Cache<T> {
    const fn new() -> Self {
        Cache(Mutex::new(Vec::new()))
    }

    fn get_or_make(
        &self,
        texts: &[&str],
        make: impl FnOnce() -> Result<T, ModelError>,
    ) -> Result<Arc<T>, ModelError> {
        let mut h = Sha256::new();
        for t in texts {
            h.update((t.len() as u64).to_le_bytes());
            h.update(t.as_bytes());
        }
        let key: [u8; 32] = h.finalize().into();
        let mut known = self.0.lock().unwrap_or_else(|e| e.into_inner());
        if let Some((_, found)) = known.iter().find(|(k, _)| *k == key) {
            return Ok(found.clone());
        }
        let made = Arc::new(make()?);
        known.push((key, made.clone()));
        Ok(made)
    }
}

static PLANTS: Cache<PlantDefinition> = Cache::new();
static CONTROLLERS: Cache<FtcDefinition> = Cache::new();

/// The plant definition of a system text.
pub fn plant_from_text(system_text: &str) -> Result<Arc<PlantDefinition>, ModelError> {
    PLANTS.get_or_make(&[system_text], || {
        let system = parse_system(system_text)?;
        let interface = layout::plant_interface(&system)?;
        Ok(PlantDefinition {
            stride: layout::stride(&system),
            system,
            interface,
        })
    })
}

/// The controller definition of a system text and a gains text.
pub fn ftc_from_texts(
    system_text: &str,
    gains_text: &str,
) -> Result<Arc<FtcDefinition>, ModelError> {
    CONTROLLERS.get_or_make(&[system_text, gains_text], || {
        let system = parse_system(system_text)?;
        let gains = parse_gains(&system, gains_text)?;
        let gains_hash = sha256_text(gains_text);
        let interface = layout::ftc_interface(&system, &gains_hash)?;
        Ok(FtcDefinition {
            gains_hash,
            stride: layout::stride(&system),
            system,
            gains,
            interface,
        })
    })
}

/// The plant definition of an instantiation's resources.
pub fn plant(info: &InstantiationInfo) -> Result<Arc<PlantDefinition>, ModelError> {
    plant_from_text(&read(resource_dir(info)?, SYSTEM_FILE)?)
}

/// The controller definition of an instantiation's resources.
pub fn ftc(info: &InstantiationInfo) -> Result<Arc<FtcDefinition>, ModelError> {
    let dir = resource_dir(info)?;
    ftc_from_texts(&read(dir, SYSTEM_FILE)?, &read(dir, GAINS_FILE)?)
}
