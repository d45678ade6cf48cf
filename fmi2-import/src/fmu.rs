//! A loaded FMU: unpacked directory, parsed description, loaded binary, resolved functions.

use std::ffi::CString;
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::sync::atomic::{AtomicUsize, Ordering};

use libloading::Library;
use tempfile::TempDir;

use fmi_import::archive::{self, c_text};
use fmi_import::{Error, Expected};

use crate::description::{ModelDescription, ValueReference};
use crate::ffi::Api;
use crate::instance::{Instance, InstanceOptions};

/// An opened `.fmu`: cheap to clone (an `Arc`), `Send + Sync`.
///
/// It owns the temporary directory the archive was unpacked into and the loaded binary;
/// both stay alive while this value or any [`Instance`] made from it exists, and are
/// removed/unloaded after the last one is dropped. Opening the same file twice unpacks it
/// twice and loads two independent copies of the binary (distinct paths, so the dynamic
/// loader keeps their static data apart).
#[derive(Clone)]
pub struct Fmu {
    pub(crate) shared: Arc<Shared>,
}

/// Field order is drop order: the function table, then the library (dlclose), and only
/// then the unpacked directory.
pub(crate) struct Shared {
    pub api: Api,
    _library: Library,
    pub description: ModelDescription,
    pub path: PathBuf,
    pub binary: PathBuf,
    pub guid: CString,
    pub resource_uri: CString,
    pub resources: PathBuf,
    pub live_instances: AtomicUsize,
    dir: TempDir,
}

impl Fmu {
    /// Unpacks, parses and loads an FMI 2.0 Co-Simulation `.fmu`.
    ///
    /// Errors: [`Error::Io`] (cannot read the file), [`Error::Zip`] (not a zip / truncated),
    /// [`Error::MissingModelDescription`], [`Error::Description`] (malformed XML, wrong
    /// `fmiVersion`, no `<CoSimulation>`, bad attribute — each naming element, attribute and
    /// line), [`Error::MissingBinary`], [`Error::LoadLibrary`], [`Error::MissingSymbol`],
    /// [`Error::IncompatibleBinary`].
    pub fn open(path: impl AsRef<Path>) -> Result<Fmu, Error> {
        let path = path.as_ref();
        let archive::Opened {
            library,
            description,
            binary,
            resources,
            dir,
        } = archive::open(path, crate::PLATFORM, ModelDescription::parse, |d| {
            &d.co_simulation.model_identifier
        })?;
        let cs = &description.co_simulation;
        // SAFETY: the binary is an FMI 2.0 FMU by its modelDescription.xml; the table is
        // stored next to the library and dropped before it (field order of `Shared`).
        let api = unsafe { crate::ffi::resolve(&library, &binary, cs)? };
        check_abi(&api, &binary)?;

        let no_nul = |what, s: &str| CString::new(s).map_err(|_| Error::NulInString { what });
        let guid = no_nul("the guid", &description.guid)?;
        let resource_uri = no_nul("the resource directory", &archive::file_uri(&resources))?;

        Ok(Fmu {
            shared: Arc::new(Shared {
                api,
                _library: library,
                description,
                path: path.to_owned(),
                binary,
                guid,
                resource_uri,
                resources,
                live_instances: AtomicUsize::new(0),
                dir,
            }),
        })
    }

    /// The parsed `modelDescription.xml`.
    pub fn description(&self) -> &ModelDescription {
        &self.shared.description
    }

    /// The `.fmu` file this was opened from.
    pub fn path(&self) -> &Path {
        &self.shared.path
    }

    /// The temporary directory the archive was unpacked into.
    pub fn unpacked_dir(&self) -> &Path {
        self.shared.dir.path()
    }

    /// The loaded shared object.
    pub fn binary_path(&self) -> &Path {
        &self.shared.binary
    }

    /// The unpacked `resources/` directory (it may not exist).
    pub fn resource_dir(&self) -> &Path {
        &self.shared.resources
    }

    /// The `fmuResourceLocation` passed to `fmi2Instantiate`.
    pub fn resource_uri(&self) -> &str {
        self.shared.resource_uri.to_str().unwrap_or_default()
    }

    /// How many instances of this FMU are alive.
    pub fn live_instances(&self) -> usize {
        self.shared.live_instances.load(Ordering::Acquire)
    }

    /// `fmi2GetVersion()` of the binary.
    pub fn version(&self) -> String {
        // SAFETY: resolved from this library; returns a static string.
        unsafe { c_text((self.shared.api.get_version)()) }
    }

    /// `fmi2GetTypesPlatform()` of the binary.
    pub fn types_platform(&self) -> String {
        // SAFETY: as above.
        unsafe { c_text((self.shared.api.get_types_platform)()) }
    }

    /// Creates an instance with [`InstanceOptions::default`] (debug logging on, messages
    /// collected, not echoed).
    pub fn instantiate(&self, name: &str) -> Result<Instance, Error> {
        Instance::new(self, name, &InstanceOptions::default())
    }

    /// Creates an instance with the given options.
    pub fn instantiate_with(
        &self,
        name: &str,
        options: &InstanceOptions,
    ) -> Result<Instance, Error> {
        Instance::new(self, name, options)
    }

    /// Shorthand for [`ModelDescription::vr`].
    pub fn vr(&self, name: &str) -> Result<ValueReference, Error> {
        self.description().vr(name)
    }

    /// Shorthand for [`ModelDescription::vr_real`].
    pub fn vr_real(&self, name: &str) -> Result<ValueReference, Error> {
        self.description().vr_real(name)
    }

    /// Shorthand for [`ModelDescription::check_connections`].
    pub fn check_connections(&self, expected: &[Expected<'_>]) -> Result<(), Error> {
        self.description().check_connections(expected)
    }
}

impl std::fmt::Debug for Fmu {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Fmu")
            .field("path", &self.shared.path)
            .field("model_name", &self.shared.description.model_name)
            .field("binary", &self.shared.binary)
            .finish_non_exhaustive()
    }
}

/// The binary must speak FMI 2.0 with the default types platform (the one this crate's
/// ABI declarations assume).
fn check_abi(api: &Api, binary: &Path) -> Result<(), Error> {
    // SAFETY: both return static strings per the standard.
    let version = unsafe { c_text((api.get_version)()) };
    let platform = unsafe { c_text((api.get_types_platform)()) };
    let problem = if !version.starts_with("2.") {
        Some(format!(
            "fmi2GetVersion() returned \"{version}\", expected \"2.0\""
        ))
    } else if platform != "default" {
        Some(format!(
            "fmi2GetTypesPlatform() returned \"{platform}\", expected \"default\""
        ))
    } else {
        None
    };
    match problem {
        None => Ok(()),
        Some(reason) => Err(Error::IncompatibleBinary {
            path: binary.to_owned(),
            expected: "an FMI 2.0 binary with the default types platform",
            reason,
        }),
    }
}
