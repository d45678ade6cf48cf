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

#[cfg(test)]
mod tests {
    use super::*;

    fn example(file: &str) -> String {
        let path = Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../examples/systems")
            .join(file);
        std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
    }

    /// (name, value reference) of every variable.
    fn table(interface: &Interface) -> Vec<(&'static str, u32)> {
        interface
            .variables()
            .iter()
            .map(|v| (v.name, v.vr))
            .collect()
    }

    #[test]
    fn the_plant_table_is_named_after_the_system_in_groups_of_its_stride() {
        let def = plant_from_text(&example("flexible_joint.toml")).unwrap();
        assert_eq!(def.stride, 100);
        let t = table(def.interface);
        for (name, vr) in [
            ("u", 100),
            ("omega_m", 300),
            ("theta_l", 301),
            ("theta_m", 302),
            ("x.theta_m", 400),
            ("x.omega_l", 403),
            ("x0.theta_l", 502),
            ("fa.u", 600),
            ("fa.u.t0", 700),
            ("fs.theta_m", 800),
            ("fs.theta_m.t0", 900),
            ("fs.theta_m.freq", 1000),
            ("noise.theta_m", 1102),
            ("noise_seed", 1200),
            ("system_hash", 1201),
        ] {
            assert!(t.contains(&(name, vr)), "{name} = {vr} in {t:?}");
        }
        // Nothing but time, the groups above and the disturbances (none here).
        assert_eq!(t.len(), 1 + 1 + 3 + 4 + 4 + 2 + 3 + 3 + 2);
    }

    #[test]
    fn the_controller_table_has_the_commands_estimates_setpoints_and_tunables() {
        let system = example("flexible_joint.toml");
        let gains = example("gains/flexible_joint.toml");
        let def = ftc_from_texts(&system, &gains).unwrap();
        let t = table(def.interface);
        for (name, vr) in [
            ("omega_m", 100),
            ("theta_m", 102),
            ("u", 200),
            ("fa_hat.u", 300),
            ("fs_hat.theta_m", 400),
            ("xhat.omega_l", 503),
            ("r.theta_l", 602),
            ("u_ff.u", 700),
            ("controller", 800),
            ("gamma_scale", 801),
            ("sigma_scale", 802),
            ("rho_bar", 803),
            ("system_hash", 804),
            ("gains_hash", 805),
        ] {
            assert!(t.contains(&(name, vr)), "{name} = {vr} in {t:?}");
        }
        assert_eq!(def.gains_hash, sha256_text(&gains));
    }

    #[test]
    fn the_guid_follows_the_system_and_the_gains_and_a_text_is_parsed_once() {
        let fj = example("flexible_joint.toml");
        let arm = example("robot_arm.toml");
        let a = plant_from_text(&fj).unwrap();
        let again = plant_from_text(&fj).unwrap();
        assert!(
            Arc::ptr_eq(&a, &again),
            "the cache keeps one definition per text"
        );
        let other = plant_from_text(&arm).unwrap();
        assert_ne!(a.interface.guid(), other.interface.guid());
        // A change that keeps every name (a coefficient of A) is another system: another GUID.
        let edited = fj.replacen("-48.6, -1.25", "-48.6, -1.5", 1);
        assert_ne!(edited, fj);
        assert_ne!(
            plant_from_text(&edited).unwrap().interface.guid(),
            a.interface.guid()
        );
        // The controller's GUID follows its gains file too.
        let gains = example("gains/flexible_joint.toml");
        let c = ftc_from_texts(&fj, &gains).unwrap();
        let c2 = ftc_from_texts(&fj, &format!("{gains}\n# a comment\n")).unwrap();
        assert_ne!(c.interface.guid(), c2.interface.guid());
    }

    #[test]
    fn gains_of_another_system_and_a_bad_system_file_are_refused_by_name() {
        let fj = example("flexible_joint.toml");
        let err = ftc_from_texts(&fj, &example("gains/robot_arm.toml"))
            .expect_err("another system's gains");
        assert!(
            err.to_string().contains("robot_arm"),
            "names the gains' system: {err}"
        );
        let bad = fj.replace("states = [", "statez = [");
        let err = plant_from_text(&bad).expect_err("a bad system file");
        assert!(err.to_string().contains("states"), "{err}");
    }

    #[test]
    fn a_larger_system_gets_a_longer_stride() {
        let n = 120;
        let names: Vec<String> = (0..n).map(|i| format!("\"x{i}\"")).collect();
        let zeros = format!("[{}]", vec!["0"; n].join(", "));
        let a = format!("[{}]", vec![zeros.as_str(); n].join(", "));
        let mut b_rows = vec!["[0]".to_string(); n];
        b_rows[n - 1] = "[1]".into();
        let f = format!("[{}]", vec!["\"0\""; n].join(", "));
        let mut c_row = vec!["0"; n];
        c_row[0] = "1";
        let text = format!(
            "name = \"big\"\nstates = [{}]\ninputs = [\"u\"]\nA = {a}\nB = [{}]\nf = {f}\n\n[sensors]\nclean = {{ names = [\"y\"], C = [[{}]] }}\n\n[faults]\nactuator = \"B\"\n",
            names.join(", "),
            b_rows.join(", "),
            c_row.join(", ")
        );
        let sys = System::from_toml_str(&text).expect("a 120-state system file");
        assert_eq!(layout::stride(&sys), 1000);
        let def = plant_from_text(&text).expect("its plant table");
        assert_eq!(def.stride, 1000);
        let t = table(def.interface);
        assert!(t.contains(&("x.x119", 4 * 1000 + 119)));
        assert!(t.contains(&("x0.x0", 5 * 1000)));
    }
}
