//! FMI 2.0 (`fmi2FunctionTypes.h`, `fmi2TypesPlatform.h`) as far as Co-Simulation uses it.

use std::ffi::{c_char, c_int, c_void};

use crate::table::function_table;

/// `fmi2Component`.
pub type Component = *mut c_void;
/// `fmi2FMUstate`.
pub type FmuState = *mut c_void;
/// `fmi2ValueReference`.
pub type ValueReference = u32;
/// `fmi2Status`, as the FMU returns it: any `int`.
pub type Status = c_int;
/// `fmi2Boolean` (an `int`).
pub type Boolean = c_int;

pub const TRUE: Boolean = 1;
pub const FALSE: Boolean = 0;

/// `fmi2Status` values.
pub const OK: Status = 0;
pub const WARNING: Status = 1;
pub const DISCARD: Status = 2;
pub const ERROR: Status = 3;
pub const FATAL: Status = 4;
pub const PENDING: Status = 5;

/// `fmi2CoSimulation` in the `fmi2Type` enum.
pub const CO_SIMULATION: c_int = 1;

/// `fmi2StatusKind` values.
pub const DO_STEP_STATUS: c_int = 0;
pub const PENDING_STATUS: c_int = 1;
pub const LAST_SUCCESSFUL_TIME: c_int = 2;
pub const TERMINATED: c_int = 3;

/// The name of a status, for messages.
pub fn status_name(status: Status) -> &'static str {
    match status {
        OK => "fmi2OK",
        WARNING => "fmi2Warning",
        DISCARD => "fmi2Discard",
        ERROR => "fmi2Error",
        FATAL => "fmi2Fatal",
        PENDING => "fmi2Pending",
        _ => "(not an fmi2Status)",
    }
}

/// `fmi2CallbackLogger`: C-variadic, so a master defines it in C.
pub type Logger = unsafe extern "C" fn(
    environment: *mut c_void,
    instance_name: *const c_char,
    status: Status,
    category: *const c_char,
    message: *const c_char,
    ...
);
/// `fmi2CallbackAllocateMemory`.
pub type AllocateMemory = unsafe extern "C" fn(nobj: usize, size: usize) -> *mut c_void;
/// `fmi2CallbackFreeMemory`.
pub type FreeMemory = unsafe extern "C" fn(obj: *mut c_void);
/// `fmi2StepFinished`.
pub type StepFinished = unsafe extern "C" fn(environment: *mut c_void, status: Status);

/// `fmi2CallbackFunctions`; NULL function pointers are `None` (same layout).
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct CallbackFunctions {
    pub logger: Option<Logger>,
    pub allocate_memory: Option<AllocateMemory>,
    pub free_memory: Option<FreeMemory>,
    pub step_finished: Option<StepFinished>,
    pub component_environment: *mut c_void,
}

type Vr = ValueReference;

pub type GetTypesPlatform = unsafe extern "C" fn() -> *const c_char;
pub type GetVersion = unsafe extern "C" fn() -> *const c_char;
pub type SetDebugLogging =
    unsafe extern "C" fn(Component, Boolean, usize, *const *const c_char) -> Status;
pub type Instantiate = unsafe extern "C" fn(
    instance_name: *const c_char,
    fmu_type: c_int,
    guid: *const c_char,
    resource_location: *const c_char,
    functions: *const CallbackFunctions,
    visible: Boolean,
    logging_on: Boolean,
) -> Component;
pub type FreeInstance = unsafe extern "C" fn(Component);
pub type SetupExperiment = unsafe extern "C" fn(
    Component,
    tolerance_defined: Boolean,
    tolerance: f64,
    start_time: f64,
    stop_time_defined: Boolean,
    stop_time: f64,
) -> Status;
/// Every function that takes only the component.
pub type ComponentOnly = unsafe extern "C" fn(Component) -> Status;
pub type Get<T> = unsafe extern "C" fn(Component, *const Vr, usize, *mut T) -> Status;
pub type Set<T> = unsafe extern "C" fn(Component, *const Vr, usize, *const T) -> Status;
pub type GetFmuState = unsafe extern "C" fn(Component, *mut FmuState) -> Status;
pub type SetFmuState = unsafe extern "C" fn(Component, FmuState) -> Status;
pub type SerializedFmuStateSize = unsafe extern "C" fn(Component, FmuState, *mut usize) -> Status;
pub type SerializeFmuState =
    unsafe extern "C" fn(Component, FmuState, *mut c_char, usize) -> Status;
pub type DeSerializeFmuState =
    unsafe extern "C" fn(Component, *const c_char, usize, *mut FmuState) -> Status;
pub type GetDirectionalDerivative = unsafe extern "C" fn(
    Component,
    unknowns: *const Vr,
    n_unknowns: usize,
    knowns: *const Vr,
    n_knowns: usize,
    seed: *const f64,
    sensitivity: *mut f64,
) -> Status;
pub type SetRealInputDerivatives =
    unsafe extern "C" fn(Component, *const Vr, usize, *const c_int, *const f64) -> Status;
pub type GetRealOutputDerivatives =
    unsafe extern "C" fn(Component, *const Vr, usize, *const c_int, *mut f64) -> Status;
pub type DoStep = unsafe extern "C" fn(
    Component,
    current_communication_point: f64,
    communication_step_size: f64,
    no_set_fmu_state_prior_to_current_point: Boolean,
) -> Status;
/// `fmi2GetStatus`, `fmi2GetIntegerStatus`, `fmi2GetBooleanStatus`.
pub type GetStatus<T> = unsafe extern "C" fn(Component, kind: c_int, *mut T) -> Status;

function_table! {
    /// Every FMI 2.0 function a Co-Simulation master may call. The optional ones belong to
    /// capabilities `<CoSimulation>` may leave off (FMU states, derivatives, asynchronous steps)
    /// and to the status queries.
    pub struct Functions {
        required {
            get_types_platform: GetTypesPlatform = "fmi2GetTypesPlatform",
            get_version: GetVersion = "fmi2GetVersion",
            set_debug_logging: SetDebugLogging = "fmi2SetDebugLogging",
            instantiate: Instantiate = "fmi2Instantiate",
            free_instance: FreeInstance = "fmi2FreeInstance",
            setup_experiment: SetupExperiment = "fmi2SetupExperiment",
            enter_initialization_mode: ComponentOnly = "fmi2EnterInitializationMode",
            exit_initialization_mode: ComponentOnly = "fmi2ExitInitializationMode",
            terminate: ComponentOnly = "fmi2Terminate",
            reset: ComponentOnly = "fmi2Reset",
            get_real: Get<f64> = "fmi2GetReal",
            get_integer: Get<c_int> = "fmi2GetInteger",
            get_boolean: Get<Boolean> = "fmi2GetBoolean",
            get_string: Get<*const c_char> = "fmi2GetString",
            set_real: Set<f64> = "fmi2SetReal",
            set_integer: Set<c_int> = "fmi2SetInteger",
            set_boolean: Set<Boolean> = "fmi2SetBoolean",
            set_string: Set<*const c_char> = "fmi2SetString",
            do_step: DoStep = "fmi2DoStep",
        }
        optional {
            get_fmu_state: GetFmuState = "fmi2GetFMUstate",
            set_fmu_state: SetFmuState = "fmi2SetFMUstate",
            free_fmu_state: GetFmuState = "fmi2FreeFMUstate",
            serialized_fmu_state_size: SerializedFmuStateSize = "fmi2SerializedFMUstateSize",
            serialize_fmu_state: SerializeFmuState = "fmi2SerializeFMUstate",
            de_serialize_fmu_state: DeSerializeFmuState = "fmi2DeSerializeFMUstate",
            get_directional_derivative: GetDirectionalDerivative = "fmi2GetDirectionalDerivative",
            set_real_input_derivatives: SetRealInputDerivatives = "fmi2SetRealInputDerivatives",
            get_real_output_derivatives: GetRealOutputDerivatives = "fmi2GetRealOutputDerivatives",
            cancel_step: ComponentOnly = "fmi2CancelStep",
            get_status: GetStatus<Status> = "fmi2GetStatus",
            get_real_status: GetStatus<f64> = "fmi2GetRealStatus",
            get_integer_status: GetStatus<c_int> = "fmi2GetIntegerStatus",
            get_boolean_status: GetStatus<Boolean> = "fmi2GetBooleanStatus",
            get_string_status: GetStatus<*const c_char> = "fmi2GetStringStatus",
        }
    }
}
