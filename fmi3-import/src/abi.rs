//! Stand-in for `fmi_abi::fmi3` until the lead's `fmi-abi` crate is on main: the Co-Simulation
//! subset of the FMI 3.0 function table, with the field names and types that crate declares
//! (snake case of the C name, statuses and enums as `c_int`, `fmi3Boolean` as `u8`). Replaced by
//! `fmi_abi::fmi3::Functions<AsDeclared>` when main has it.

use std::ffi::{CStr, c_char, c_int, c_void};
use std::fmt;

use libloading::Library;

pub type Instance = *mut c_void;
pub type FmuState = *mut c_void;
pub type Status = c_int;
pub type Vr = u32;

/// `fmi3LogMessageCallback`.
pub type LogMessageCallback = Option<
    unsafe extern "C" fn(
        env: *mut c_void,
        status: c_int,
        category: *const c_char,
        message: *const c_char,
    ),
>;
/// `fmi3IntermediateUpdateCallback` (never given: no intermediate update).
pub type IntermediateUpdateCallback =
    Option<unsafe extern "C" fn(*mut c_void, f64, u8, u8, u8, u8, *mut u8, *mut f64)>;

/// A function the binary does not export.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct MissingSymbol {
    pub symbol: &'static str,
}

impl fmt::Display for MissingSymbol {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "the binary does not export `{}`", self.symbol)
    }
}

impl std::error::Error for MissingSymbol {}

macro_rules! table {
    ($($field:ident : $c:literal => $ty:ty;)+) => {
        /// The FMI 3.0 functions a Co-Simulation master calls.
        #[derive(Clone, Copy)]
        pub struct Functions {
            $(pub $field: $ty,)+
        }

        impl Functions {
            /// # Safety
            /// `lib` must be an FMI 3.0 binary (its `fmi3…` symbols have the standard's types);
            /// the table must not outlive it.
            pub unsafe fn resolve(lib: &Library) -> Result<Self, MissingSymbol> {
                Ok(Functions {
                    $($field: {
                        let name: &CStr = $c;
                        // SAFETY: the caller's contract; the type is the header's.
                        match unsafe { lib.get::<$ty>(name) } {
                            Ok(s) => *s,
                            Err(_) => return Err(MissingSymbol { symbol: name.to_str().unwrap_or("?") }),
                        }
                    },)+
                })
            }
        }
    };
}

type GetN<T> = unsafe extern "C" fn(Instance, *const Vr, usize, *mut T, usize) -> Status;
type SetN<T> = unsafe extern "C" fn(Instance, *const Vr, usize, *const T, usize) -> Status;
type Simple = unsafe extern "C" fn(Instance) -> Status;

table! {
    get_version: c"fmi3GetVersion" => unsafe extern "C" fn() -> *const c_char;
    set_debug_logging: c"fmi3SetDebugLogging" =>
        unsafe extern "C" fn(Instance, u8, usize, *const *const c_char) -> Status;
    instantiate_co_simulation: c"fmi3InstantiateCoSimulation" => unsafe extern "C" fn(
        *const c_char, *const c_char, *const c_char, u8, u8, u8, u8, *const Vr, usize,
        *mut c_void, LogMessageCallback, IntermediateUpdateCallback,
    ) -> Instance;
    free_instance: c"fmi3FreeInstance" => unsafe extern "C" fn(Instance);
    enter_initialization_mode: c"fmi3EnterInitializationMode" =>
        unsafe extern "C" fn(Instance, u8, f64, f64, u8, f64) -> Status;
    exit_initialization_mode: c"fmi3ExitInitializationMode" => Simple;
    terminate: c"fmi3Terminate" => Simple;
    reset: c"fmi3Reset" => Simple;
    get_float64: c"fmi3GetFloat64" => GetN<f64>;
    set_float64: c"fmi3SetFloat64" => SetN<f64>;
    get_int32: c"fmi3GetInt32" => GetN<i32>;
    set_int32: c"fmi3SetInt32" => SetN<i32>;
    get_int64: c"fmi3GetInt64" => GetN<i64>;
    set_int64: c"fmi3SetInt64" => SetN<i64>;
    get_boolean: c"fmi3GetBoolean" => GetN<u8>;
    set_boolean: c"fmi3SetBoolean" => SetN<u8>;
    get_string: c"fmi3GetString" => GetN<*const c_char>;
    set_string: c"fmi3SetString" => SetN<*const c_char>;
    get_fmu_state: c"fmi3GetFMUState" => unsafe extern "C" fn(Instance, *mut FmuState) -> Status;
    set_fmu_state: c"fmi3SetFMUState" => unsafe extern "C" fn(Instance, FmuState) -> Status;
    free_fmu_state: c"fmi3FreeFMUState" => unsafe extern "C" fn(Instance, *mut FmuState) -> Status;
    serialized_fmu_state_size: c"fmi3SerializedFMUStateSize" =>
        unsafe extern "C" fn(Instance, FmuState, *mut usize) -> Status;
    serialize_fmu_state: c"fmi3SerializeFMUState" =>
        unsafe extern "C" fn(Instance, FmuState, *mut u8, usize) -> Status;
    deserialize_fmu_state: c"fmi3DeserializeFMUState" =>
        unsafe extern "C" fn(Instance, *const u8, usize, *mut FmuState) -> Status;
    do_step: c"fmi3DoStep" => unsafe extern "C" fn(
        Instance, f64, f64, u8, *mut u8, *mut u8, *mut u8, *mut f64,
    ) -> Status;
}
