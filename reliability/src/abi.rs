//! The FMI 2.0 C ABI of one FMU binary, resolved with libloading: every function a
//! Co-Simulation master can call, plus the layer's `fmi2rs_get_text`. Statuses are read as
//! plain `c_int` (never as a Rust enum), so an out-of-range value returned by an FMU is a
//! finding the harness reports, not undefined behaviour in the harness.

use core::ffi::{c_char, c_int, c_void};
use fmi2::types::fmi2CallbackFunctions;
use libloading::Library;
use std::ffi::CStr;
use std::path::{Path, PathBuf};

pub type C = *mut c_void;
pub type State = *mut c_void;

pub const OK: i32 = 0;
pub const WARNING: i32 = 1;
pub const DISCARD: i32 = 2;
pub const ERROR: i32 = 3;
pub const FATAL: i32 = 4;
pub const PENDING: i32 = 5;

/// The status name, for messages.
pub fn status_name(s: i32) -> &'static str {
    match s {
        OK => "fmi2OK",
        WARNING => "fmi2Warning",
        DISCARD => "fmi2Discard",
        ERROR => "fmi2Error",
        FATAL => "fmi2Fatal",
        PENDING => "fmi2Pending",
        _ => "(not an fmi2Status)",
    }
}

type Status1 = unsafe extern "C" fn(C) -> c_int;
type GetN<T> = unsafe extern "C" fn(C, *const u32, usize, *mut T) -> c_int;
type SetN<T> = unsafe extern "C" fn(C, *const u32, usize, *const T) -> c_int;
type StatusQ<T> = unsafe extern "C" fn(C, c_int, *mut T) -> c_int;

/// Function table of one loaded FMU binary.
pub struct Api {
    pub path: PathBuf,
    pub get_types_platform: unsafe extern "C" fn() -> *const c_char,
    pub get_version: unsafe extern "C" fn() -> *const c_char,
    pub set_debug_logging: unsafe extern "C" fn(C, c_int, usize, *const *const c_char) -> c_int,
    pub instantiate: unsafe extern "C" fn(
        *const c_char,
        c_int,
        *const c_char,
        *const c_char,
        *const fmi2CallbackFunctions,
        c_int,
        c_int,
    ) -> C,
    pub free_instance: unsafe extern "C" fn(C),
    pub setup_experiment: unsafe extern "C" fn(C, c_int, f64, f64, c_int, f64) -> c_int,
    pub enter_initialization_mode: Status1,
    pub exit_initialization_mode: Status1,
    pub terminate: Status1,
    pub reset: Status1,
    pub get_real: GetN<f64>,
    pub get_integer: GetN<c_int>,
    pub get_boolean: GetN<c_int>,
    pub get_string: GetN<*const c_char>,
    pub set_real: SetN<f64>,
    pub set_integer: SetN<c_int>,
    pub set_boolean: SetN<c_int>,
    pub set_string: SetN<*const c_char>,
    pub get_fmu_state: unsafe extern "C" fn(C, *mut State) -> c_int,
    pub set_fmu_state: unsafe extern "C" fn(C, State) -> c_int,
    pub free_fmu_state: unsafe extern "C" fn(C, *mut State) -> c_int,
    pub serialized_fmu_state_size: unsafe extern "C" fn(C, State, *mut usize) -> c_int,
    pub serialize_fmu_state: unsafe extern "C" fn(C, State, *mut c_char, usize) -> c_int,
    pub de_serialize_fmu_state: unsafe extern "C" fn(C, *const c_char, usize, *mut State) -> c_int,
    pub get_directional_derivative: unsafe extern "C" fn(
        C,
        *const u32,
        usize,
        *const u32,
        usize,
        *const f64,
        *mut f64,
    ) -> c_int,
    pub set_real_input_derivatives:
        unsafe extern "C" fn(C, *const u32, usize, *const c_int, *const f64) -> c_int,
    pub get_real_output_derivatives:
        unsafe extern "C" fn(C, *const u32, usize, *const c_int, *mut f64) -> c_int,
    pub do_step: unsafe extern "C" fn(C, f64, f64, c_int) -> c_int,
    pub cancel_step: Status1,
    pub get_status: StatusQ<c_int>,
    pub get_real_status: StatusQ<f64>,
    pub get_integer_status: StatusQ<c_int>,
    pub get_boolean_status: StatusQ<c_int>,
    pub get_string_status: StatusQ<*const c_char>,
    pub get_text: unsafe extern "C" fn(c_int, *mut c_char, usize) -> usize,
    /// Kept last: the function pointers above are valid while the library is loaded.
    _lib: Library,
}

impl Api {
    /// `dlopen` an FMU binary and resolve every function; an error names the missing symbol.
    pub fn load(path: &Path) -> Result<Api, String> {
        // SAFETY: loading runs the library's initialisers; our FMU binaries have none beyond
        // Rust's standard runtime.
        let lib = unsafe { Library::new(path) }
            .map_err(|e| format!("cannot load {}: {e}", path.display()))?;
        macro_rules! sym {
            ($n:literal) => {
                // SAFETY: the symbol has the FMI 2.0 signature declared in the field type.
                *unsafe { lib.get(concat!($n, "\0").as_bytes()) }
                    .map_err(|e| format!("{}: symbol {}: {e}", path.display(), $n))?
            };
        }
        Ok(Api {
            path: path.to_path_buf(),
            get_types_platform: sym!("fmi2GetTypesPlatform"),
            get_version: sym!("fmi2GetVersion"),
            set_debug_logging: sym!("fmi2SetDebugLogging"),
            instantiate: sym!("fmi2Instantiate"),
            free_instance: sym!("fmi2FreeInstance"),
            setup_experiment: sym!("fmi2SetupExperiment"),
            enter_initialization_mode: sym!("fmi2EnterInitializationMode"),
            exit_initialization_mode: sym!("fmi2ExitInitializationMode"),
            terminate: sym!("fmi2Terminate"),
            reset: sym!("fmi2Reset"),
            get_real: sym!("fmi2GetReal"),
            get_integer: sym!("fmi2GetInteger"),
            get_boolean: sym!("fmi2GetBoolean"),
            get_string: sym!("fmi2GetString"),
            set_real: sym!("fmi2SetReal"),
            set_integer: sym!("fmi2SetInteger"),
            set_boolean: sym!("fmi2SetBoolean"),
            set_string: sym!("fmi2SetString"),
            get_fmu_state: sym!("fmi2GetFMUstate"),
            set_fmu_state: sym!("fmi2SetFMUstate"),
            free_fmu_state: sym!("fmi2FreeFMUstate"),
            serialized_fmu_state_size: sym!("fmi2SerializedFMUstateSize"),
            serialize_fmu_state: sym!("fmi2SerializeFMUstate"),
            de_serialize_fmu_state: sym!("fmi2DeSerializeFMUstate"),
            get_directional_derivative: sym!("fmi2GetDirectionalDerivative"),
            set_real_input_derivatives: sym!("fmi2SetRealInputDerivatives"),
            get_real_output_derivatives: sym!("fmi2GetRealOutputDerivatives"),
            do_step: sym!("fmi2DoStep"),
            cancel_step: sym!("fmi2CancelStep"),
            get_status: sym!("fmi2GetStatus"),
            get_real_status: sym!("fmi2GetRealStatus"),
            get_integer_status: sym!("fmi2GetIntegerStatus"),
            get_boolean_status: sym!("fmi2GetBooleanStatus"),
            get_string_status: sym!("fmi2GetStringStatus"),
            get_text: sym!("fmi2rs_get_text"),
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
