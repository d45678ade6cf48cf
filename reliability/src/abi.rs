//! The FMI 2.0 C ABI of one FMU binary: `fmi_abi`'s table of every function a Co-Simulation
//! master can call (all of them must be there: these are our binaries), plus the layer's
//! `fmi2rs_get_text`. Statuses are read as plain `c_int` (never as a Rust enum), so an
//! out-of-range value returned by an FMU is a finding the harness reports, not undefined
//! behaviour in the harness.

use core::ffi::{c_char, c_int};
use fmi_abi::Complete;
use libloading::Library;
use std::ffi::CStr;
use std::ops::Deref;
use std::path::{Path, PathBuf};

pub use fmi_abi::fmi2::{
    CallbackFunctions, Component as C, DISCARD, ERROR, FATAL, FmuState as State, OK, PENDING,
    WARNING, status_name,
};

/// The layer's own export (`fmi2::ffi::text_kind`): not part of the standard.
type GetText = unsafe extern "C" fn(c_int, *mut c_char, usize) -> usize;

/// Function table of one loaded FMU binary; derefs to the FMI 2.0 functions.
pub struct Api {
    pub path: PathBuf,
    functions: fmi_abi::fmi2::Functions<Complete>,
    pub get_text: GetText,
    /// Kept last: the function pointers above are valid while the library is loaded.
    _lib: Library,
}

impl Deref for Api {
    type Target = fmi_abi::fmi2::Functions<Complete>;
    fn deref(&self) -> &Self::Target {
        &self.functions
    }
}

impl Api {
    /// `dlopen` an FMU binary and resolve every function; an error names the missing symbol.
    pub fn load(path: &Path) -> Result<Api, String> {
        // SAFETY: loading runs the library's initialisers; our FMU binaries have none beyond
        // Rust's standard runtime.
        let lib = unsafe { Library::new(path) }
            .map_err(|e| format!("cannot load {}: {e}", path.display()))?;
        // SAFETY: an FMI 2.0 binary: its symbols have the standard's signatures.
        let functions = unsafe { fmi_abi::fmi2::Functions::<Complete>::resolve(&lib) }
            .map_err(|e| format!("{}: {e}", path.display()))?;
        // SAFETY: the layer's text export has this signature (`fmi2::ffi`).
        let get_text: GetText = *unsafe { lib.get(b"fmi2rs_get_text\0") }
            .map_err(|e| format!("{}: symbol fmi2rs_get_text: {e}", path.display()))?;
        Ok(Api {
            path: path.to_path_buf(),
            functions,
            get_text,
            _lib: lib,
        })
    }

    /// One of the layer's text artefacts (`fmi2::ffi::text_kind`).
    pub fn text(&self, kind: i32) -> Result<String, String> {
        // SAFETY: NULL with size 0 only asks for the size.
        let n = unsafe { (self.get_text)(kind, core::ptr::null_mut(), 0) };
        if n == 0 {
            return Err(format!("fmi2rs_get_text({kind}) failed"));
        }
        let mut b = vec![0u8; n];
        // SAFETY: `b` has `n` bytes.
        unsafe { (self.get_text)(kind, b.as_mut_ptr() as *mut c_char, n) };
        b.pop();
        String::from_utf8(b).map_err(|_| format!("fmi2rs_get_text({kind}) is not UTF-8"))
    }

    pub fn types_platform(&self) -> String {
        // SAFETY: the function returns a static NUL-terminated string.
        unsafe { CStr::from_ptr((self.get_types_platform)()) }
            .to_string_lossy()
            .into_owned()
    }

    pub fn version(&self) -> String {
        // SAFETY: as above.
        unsafe { CStr::from_ptr((self.get_version)()) }
            .to_string_lossy()
            .into_owned()
    }
}
