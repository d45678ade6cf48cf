//! A loaded FMI 3.0 FMU: unpacked directory, parsed description, loaded binary, function table.

use std::ffi::CString;
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::sync::atomic::{AtomicUsize, Ordering};

use fmi_import::Error;
use fmi_import::archive;
use libloading::Library;
use tempfile::TempDir;

use crate::description::{ModelDescription, ValueReference, VarType};
use crate::instance::{Instance, InstanceOptions};
use fmi_abi::AsDeclared;
use fmi_abi::fmi3::Functions;

/// The FMI 3.0 platform tuple of this build (FMI 3.0 §2.5.1.1): the `binaries/` folder loaded.
pub const PLATFORM: &str = if cfg!(all(target_arch = "x86_64", target_os = "linux")) {
    "x86_64-linux"
} else if cfg!(all(target_arch = "aarch64", target_os = "linux")) {
    "aarch64-linux"
} else if cfg!(all(target_arch = "x86_64", target_os = "windows")) {
    "x86_64-windows"
} else if cfg!(all(target_arch = "x86", target_os = "windows")) {
    "x86-windows"
} else if cfg!(all(target_arch = "x86_64", target_os = "macos")) {
    "x86_64-darwin"
} else if cfg!(all(target_arch = "aarch64", target_os = "macos")) {
    "aarch64-darwin"
} else {
    "unsupported-platform"
};

/// `binaries/<tuple>/<model_identifier>.<so|dll|dylib>` for this build.
pub fn binary_entry(model_identifier: &str) -> String {
    archive::binary_entry(PLATFORM, model_identifier)
}

/// An opened FMI 3.0 `.fmu`: cheap to clone (an `Arc`), `Send + Sync`. The unpacked directory
/// and the library live while this or any [`Instance`] made from it does.
#[derive(Clone)]
pub struct Fmu {
    pub(crate) shared: Arc<Shared>,
}

/// Field order is drop order: the table, the library (dlclose), then the directory.
pub(crate) struct Shared {
    pub functions: Functions<AsDeclared>,
    _library: Library,
    pub description: ModelDescription,
    pub path: PathBuf,
    pub binary: PathBuf,
    pub token: CString,
    pub resource_path: CString,
    pub resources: PathBuf,
    pub live_instances: AtomicUsize,
    dir: TempDir,
}

impl Fmu {
    /// Unpacks, parses and loads an FMI 3.0 Co-Simulation `.fmu`. Each way this fails names
    /// the file, element, attribute or symbol: [`Error::Io`], [`Error::Zip`],
    /// [`Error::MissingModelDescription`], [`Error::Description`], [`Error::LoadLibrary`],
    /// [`Error::MissingBinary`], [`Error::MissingSymbol`], [`Error::IncompatibleBinary`].
    pub fn open(path: impl AsRef<Path>) -> Result<Fmu, Error> {
        let path = path.as_ref();
        let archive::Opened {
            library,
            description,
            binary,
            resources,
            dir,
        } = archive::open(path, PLATFORM, ModelDescription::parse, |d| {
            &d.co_simulation.model_identifier
        })?;
        // SAFETY: an FMI 3.0 binary by its modelDescription.xml; the table is dropped before
        // the library (field order of `Shared`).
        let functions =
            unsafe { Functions::<AsDeclared>::resolve(&library) }.map_err(|source| {
                Error::MissingSymbol {
                    symbol: source.symbol,
                    path: binary.clone(),
                    reason: None,
                }
            })?;
        // SAFETY: fmi3GetVersion returns a static string.
        let version = unsafe { c_text((functions.get_version)()) };
        if !version.starts_with("3.") {
            return Err(Error::IncompatibleBinary {
                path: binary,
                expected: "an FMI 3.0 binary",
                reason: format!("fmi3GetVersion() returned \"{version}\""),
            });
        }

        let no_nul = |what, s: &str| CString::new(s).map_err(|_| Error::NulInString { what });
        let token = no_nul("the instantiation token", &description.instantiation_token)?;
        // FMI 3.0 passes a native path with a trailing separator (not a URI as FMI 2.0 did).
        let mut native = resources.display().to_string();
        native.push(std::path::MAIN_SEPARATOR);
        let resource_path = no_nul("the resource directory", &native)?;

        Ok(Fmu {
            shared: Arc::new(Shared {
                functions,
                _library: library,
                description,
                path: path.to_owned(),
                binary,
                token,
                resource_path,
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

    /// The unpacked `resources/` directory (it may not exist).
    pub fn resource_dir(&self) -> &Path {
        &self.shared.resources
    }

    /// The loaded shared library.
    pub fn binary_path(&self) -> &Path {
        &self.shared.binary
    }

    /// `fmi3GetVersion()` of the binary.
    pub fn version(&self) -> String {
        // SAFETY: a static string.
        unsafe { c_text((self.shared.functions.get_version)()) }
    }

    /// How many instances of this FMU are alive.
    pub fn live_instances(&self) -> usize {
        self.shared.live_instances.load(Ordering::Acquire)
    }

    /// An instance with [`InstanceOptions::default`] and the description's token.
    pub fn instantiate(&self, name: &str) -> Result<Instance, Error> {
        Instance::new(self, name, &InstanceOptions::default())
    }

    /// An instance with the given options.
    pub fn instantiate_with(
        &self,
        name: &str,
        options: &InstanceOptions,
    ) -> Result<Instance, Error> {
        Instance::new(self, name, options)
    }

    /// Shorthand for [`ModelDescription::vr_typed`].
    pub fn vr(&self, name: &str, var_type: VarType) -> Result<ValueReference, Error> {
        self.description().vr_typed(name, var_type)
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

pub(crate) use fmi_import::archive::c_text;
