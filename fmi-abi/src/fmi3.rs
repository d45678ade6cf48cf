//! FMI 3.0 (`fmi3PlatformTypes.h`, `fmi3FunctionTypes.h`): all 75 functions of `fmi3Functions.h`.

use std::ffi::{c_char, c_int, c_void};

use crate::table::function_table;

/// `fmi3Instance`.
pub type Instance = *mut c_void;
/// `fmi3InstanceEnvironment`.
pub type InstanceEnvironment = *mut c_void;
/// `fmi3FMUState`.
pub type FmuState = *mut c_void;
/// `fmi3ValueReference`.
pub type ValueReference = u32;
/// `fmi3Status`, as the FMU returns it: any `int`.
pub type Status = c_int;
/// `fmi3Boolean` (C `bool`), read and written as a byte.
pub type Boolean = u8;
/// `fmi3String`.
pub type String = *const c_char;
/// `fmi3Binary`.
pub type Binary = *const u8;
/// `fmi3Clock` (C `bool`).
pub type Clock = u8;
/// `fmi3DependencyKind` and `fmi3IntervalQualifier`, as the FMU writes them.
pub type Enumeration = c_int;

pub const TRUE: Boolean = 1;
pub const FALSE: Boolean = 0;

/// `fmi3Status` values.
pub const OK: Status = 0;
pub const WARNING: Status = 1;
pub const DISCARD: Status = 2;
pub const ERROR: Status = 3;
pub const FATAL: Status = 4;

/// The name of a status, for messages.
pub fn status_name(status: Status) -> &'static str {
    match status {
        OK => "fmi3OK",
        WARNING => "fmi3Warning",
        DISCARD => "fmi3Discard",
        ERROR => "fmi3Error",
        FATAL => "fmi3Fatal",
        _ => "(not an fmi3Status)",
    }
}

/// `fmi3LogMessageCallback` (not variadic in FMI 3.0; NULL is legal).
pub type LogMessageCallback = unsafe extern "C" fn(
    environment: InstanceEnvironment,
    status: Status,
    category: String,
    message: String,
);
/// `fmi3IntermediateUpdateCallback`.
pub type IntermediateUpdateCallback = unsafe extern "C" fn(
    environment: InstanceEnvironment,
    intermediate_update_time: f64,
    intermediate_variable_set_requested: Boolean,
    intermediate_variable_get_allowed: Boolean,
    intermediate_step_finished: Boolean,
    can_return_early: Boolean,
    early_return_requested: *mut Boolean,
    early_return_time: *mut f64,
);
/// `fmi3ClockUpdateCallback`.
pub type ClockUpdateCallback = unsafe extern "C" fn(environment: InstanceEnvironment);
/// `fmi3LockPreemptionCallback` and `fmi3UnlockPreemptionCallback`.
pub type PreemptionCallback = unsafe extern "C" fn();

type Vr = ValueReference;

pub type GetVersion = unsafe extern "C" fn() -> *const c_char;
pub type SetDebugLogging =
    unsafe extern "C" fn(Instance, Boolean, n_categories: usize, *const String) -> Status;
pub type InstantiateModelExchange = unsafe extern "C" fn(
    instance_name: String,
    instantiation_token: String,
    resource_path: String,
    visible: Boolean,
    logging_on: Boolean,
    environment: InstanceEnvironment,
    log_message: Option<LogMessageCallback>,
) -> Instance;
pub type InstantiateCoSimulation = unsafe extern "C" fn(
    instance_name: String,
    instantiation_token: String,
    resource_path: String,
    visible: Boolean,
    logging_on: Boolean,
    event_mode_used: Boolean,
    early_return_allowed: Boolean,
    required_intermediate_variables: *const Vr,
    n_required_intermediate_variables: usize,
    environment: InstanceEnvironment,
    log_message: Option<LogMessageCallback>,
    intermediate_update: Option<IntermediateUpdateCallback>,
) -> Instance;
pub type InstantiateScheduledExecution = unsafe extern "C" fn(
    instance_name: String,
    instantiation_token: String,
    resource_path: String,
    visible: Boolean,
    logging_on: Boolean,
    environment: InstanceEnvironment,
    log_message: Option<LogMessageCallback>,
    clock_update: Option<ClockUpdateCallback>,
    lock_preemption: Option<PreemptionCallback>,
    unlock_preemption: Option<PreemptionCallback>,
) -> Instance;
pub type FreeInstance = unsafe extern "C" fn(Instance);
/// Every function that takes only the instance.
pub type InstanceOnly = unsafe extern "C" fn(Instance) -> Status;
pub type EnterInitializationMode = unsafe extern "C" fn(
    Instance,
    tolerance_defined: Boolean,
    tolerance: f64,
    start_time: f64,
    stop_time_defined: Boolean,
    stop_time: f64,
) -> Status;
/// `fmi3Get<Type>` of the scalar types: values with their total count `nValues`.
pub type Get<T> =
    unsafe extern "C" fn(Instance, *const Vr, usize, values: *mut T, n_values: usize) -> Status;
/// `fmi3Set<Type>` of the scalar types.
pub type Set<T> =
    unsafe extern "C" fn(Instance, *const Vr, usize, values: *const T, n_values: usize) -> Status;
pub type GetBinary = unsafe extern "C" fn(
    Instance,
    *const Vr,
    usize,
    value_sizes: *mut usize,
    values: *mut Binary,
    n_values: usize,
) -> Status;
pub type SetBinary = unsafe extern "C" fn(
    Instance,
    *const Vr,
    usize,
    value_sizes: *const usize,
    values: *const Binary,
    n_values: usize,
) -> Status;
pub type GetClock = unsafe extern "C" fn(Instance, *const Vr, usize, values: *mut Clock) -> Status;
pub type SetClock =
    unsafe extern "C" fn(Instance, *const Vr, usize, values: *const Clock) -> Status;
pub type GetNumberOfVariableDependencies =
    unsafe extern "C" fn(Instance, Vr, n_dependencies: *mut usize) -> Status;
pub type GetVariableDependencies = unsafe extern "C" fn(
    Instance,
    dependent: Vr,
    element_indices_of_dependent: *mut usize,
    independents: *mut Vr,
    element_indices_of_independents: *mut usize,
    dependency_kinds: *mut Enumeration,
    n_dependencies: usize,
) -> Status;
pub type GetFmuState = unsafe extern "C" fn(Instance, *mut FmuState) -> Status;
pub type SetFmuState = unsafe extern "C" fn(Instance, FmuState) -> Status;
pub type SerializedFmuStateSize = unsafe extern "C" fn(Instance, FmuState, *mut usize) -> Status;
pub type SerializeFmuState = unsafe extern "C" fn(Instance, FmuState, *mut u8, usize) -> Status;
pub type DeserializeFmuState =
    unsafe extern "C" fn(Instance, *const u8, usize, *mut FmuState) -> Status;
/// `fmi3GetDirectionalDerivative` and `fmi3GetAdjointDerivative`.
pub type GetDerivative = unsafe extern "C" fn(
    Instance,
    unknowns: *const Vr,
    n_unknowns: usize,
    knowns: *const Vr,
    n_knowns: usize,
    seed: *const f64,
    n_seed: usize,
    sensitivity: *mut f64,
    n_sensitivity: usize,
) -> Status;
pub type GetIntervalDecimal = unsafe extern "C" fn(
    Instance,
    *const Vr,
    usize,
    intervals: *mut f64,
    qualifiers: *mut Enumeration,
) -> Status;
pub type GetIntervalFraction = unsafe extern "C" fn(
    Instance,
    *const Vr,
    usize,
    counters: *mut u64,
    resolutions: *mut u64,
    qualifiers: *mut Enumeration,
) -> Status;
pub type GetShiftDecimal = unsafe extern "C" fn(Instance, *const Vr, usize, *mut f64) -> Status;
pub type GetShiftFraction =
    unsafe extern "C" fn(Instance, *const Vr, usize, *mut u64, *mut u64) -> Status;
pub type SetIntervalDecimal =
    unsafe extern "C" fn(Instance, *const Vr, usize, *const f64) -> Status;
pub type SetIntervalFraction =
    unsafe extern "C" fn(Instance, *const Vr, usize, *const u64, *const u64) -> Status;
pub type SetShiftDecimal = unsafe extern "C" fn(Instance, *const Vr, usize, *const f64) -> Status;
pub type SetShiftFraction =
    unsafe extern "C" fn(Instance, *const Vr, usize, *const u64, *const u64) -> Status;
pub type UpdateDiscreteStates = unsafe extern "C" fn(
    Instance,
    discrete_states_need_update: *mut Boolean,
    terminate_simulation: *mut Boolean,
    nominals_of_continuous_states_changed: *mut Boolean,
    values_of_continuous_states_changed: *mut Boolean,
    next_event_time_defined: *mut Boolean,
    next_event_time: *mut f64,
) -> Status;
pub type CompletedIntegratorStep = unsafe extern "C" fn(
    Instance,
    no_set_fmu_state_prior_to_current_point: Boolean,
    enter_event_mode: *mut Boolean,
    terminate_simulation: *mut Boolean,
) -> Status;
pub type SetTime = unsafe extern "C" fn(Instance, f64) -> Status;
/// `fmi3SetContinuousStates`.
pub type SetReals = unsafe extern "C" fn(Instance, *const f64, usize) -> Status;
/// `fmi3GetContinuousStates`, `…StateDerivatives`, `…EventIndicators`, `…NominalsOf…`.
pub type GetReals = unsafe extern "C" fn(Instance, *mut f64, usize) -> Status;
/// `fmi3GetNumberOfEventIndicators`, `fmi3GetNumberOfContinuousStates`.
pub type GetCount = unsafe extern "C" fn(Instance, *mut usize) -> Status;
pub type GetOutputDerivatives = unsafe extern "C" fn(
    Instance,
    *const Vr,
    usize,
    orders: *const i32,
    values: *mut f64,
    n_values: usize,
) -> Status;
pub type DoStep = unsafe extern "C" fn(
    Instance,
    current_communication_point: f64,
    communication_step_size: f64,
    no_set_fmu_state_prior_to_current_point: Boolean,
    event_handling_needed: *mut Boolean,
    terminate_simulation: *mut Boolean,
    early_return: *mut Boolean,
    last_successful_time: *mut f64,
) -> Status;
pub type ActivateModelPartition = unsafe extern "C" fn(Instance, Vr, f64) -> Status;

function_table! {
    /// Every function of `fmi3Functions.h`. Required: the common functions and the
    /// Co-Simulation ones, which every Co-Simulation FMU exports (FMI 3.0 §2.2: a function a
    /// capability does not cover still exists and returns `fmi3Error`). Optional: those of Model
    /// Exchange and Scheduled Execution only.
    pub struct Functions {
        required {
            get_version: GetVersion = "fmi3GetVersion",
            set_debug_logging: SetDebugLogging = "fmi3SetDebugLogging",
            instantiate_co_simulation: InstantiateCoSimulation = "fmi3InstantiateCoSimulation",
            free_instance: FreeInstance = "fmi3FreeInstance",
            enter_initialization_mode: EnterInitializationMode = "fmi3EnterInitializationMode",
            exit_initialization_mode: InstanceOnly = "fmi3ExitInitializationMode",
            enter_event_mode: InstanceOnly = "fmi3EnterEventMode",
            terminate: InstanceOnly = "fmi3Terminate",
            reset: InstanceOnly = "fmi3Reset",
            get_float32: Get<f32> = "fmi3GetFloat32",
            get_float64: Get<f64> = "fmi3GetFloat64",
            get_int8: Get<i8> = "fmi3GetInt8",
            get_uint8: Get<u8> = "fmi3GetUInt8",
            get_int16: Get<i16> = "fmi3GetInt16",
            get_uint16: Get<u16> = "fmi3GetUInt16",
            get_int32: Get<i32> = "fmi3GetInt32",
            get_uint32: Get<u32> = "fmi3GetUInt32",
            get_int64: Get<i64> = "fmi3GetInt64",
            get_uint64: Get<u64> = "fmi3GetUInt64",
            get_boolean: Get<Boolean> = "fmi3GetBoolean",
            get_string: Get<String> = "fmi3GetString",
            get_binary: GetBinary = "fmi3GetBinary",
            get_clock: GetClock = "fmi3GetClock",
            set_float32: Set<f32> = "fmi3SetFloat32",
            set_float64: Set<f64> = "fmi3SetFloat64",
            set_int8: Set<i8> = "fmi3SetInt8",
            set_uint8: Set<u8> = "fmi3SetUInt8",
            set_int16: Set<i16> = "fmi3SetInt16",
            set_uint16: Set<u16> = "fmi3SetUInt16",
            set_int32: Set<i32> = "fmi3SetInt32",
            set_uint32: Set<u32> = "fmi3SetUInt32",
            set_int64: Set<i64> = "fmi3SetInt64",
            set_uint64: Set<u64> = "fmi3SetUInt64",
            set_boolean: Set<Boolean> = "fmi3SetBoolean",
            set_string: Set<String> = "fmi3SetString",
            set_binary: SetBinary = "fmi3SetBinary",
            set_clock: SetClock = "fmi3SetClock",
            get_number_of_variable_dependencies: GetNumberOfVariableDependencies =
                "fmi3GetNumberOfVariableDependencies",
            get_variable_dependencies: GetVariableDependencies = "fmi3GetVariableDependencies",
            get_fmu_state: GetFmuState = "fmi3GetFMUState",
            set_fmu_state: SetFmuState = "fmi3SetFMUState",
            free_fmu_state: GetFmuState = "fmi3FreeFMUState",
            serialized_fmu_state_size: SerializedFmuStateSize = "fmi3SerializedFMUStateSize",
            serialize_fmu_state: SerializeFmuState = "fmi3SerializeFMUState",
            deserialize_fmu_state: DeserializeFmuState = "fmi3DeserializeFMUState",
            get_directional_derivative: GetDerivative = "fmi3GetDirectionalDerivative",
            get_adjoint_derivative: GetDerivative = "fmi3GetAdjointDerivative",
            enter_configuration_mode: InstanceOnly = "fmi3EnterConfigurationMode",
            exit_configuration_mode: InstanceOnly = "fmi3ExitConfigurationMode",
            get_interval_decimal: GetIntervalDecimal = "fmi3GetIntervalDecimal",
            get_interval_fraction: GetIntervalFraction = "fmi3GetIntervalFraction",
            get_shift_decimal: GetShiftDecimal = "fmi3GetShiftDecimal",
            get_shift_fraction: GetShiftFraction = "fmi3GetShiftFraction",
            set_interval_decimal: SetIntervalDecimal = "fmi3SetIntervalDecimal",
            set_interval_fraction: SetIntervalFraction = "fmi3SetIntervalFraction",
            set_shift_decimal: SetShiftDecimal = "fmi3SetShiftDecimal",
            set_shift_fraction: SetShiftFraction = "fmi3SetShiftFraction",
            evaluate_discrete_states: InstanceOnly = "fmi3EvaluateDiscreteStates",
            update_discrete_states: UpdateDiscreteStates = "fmi3UpdateDiscreteStates",
            enter_step_mode: InstanceOnly = "fmi3EnterStepMode",
            get_output_derivatives: GetOutputDerivatives = "fmi3GetOutputDerivatives",
            do_step: DoStep = "fmi3DoStep",
        }
        optional {
            instantiate_model_exchange: InstantiateModelExchange = "fmi3InstantiateModelExchange",
            instantiate_scheduled_execution: InstantiateScheduledExecution =
                "fmi3InstantiateScheduledExecution",
            enter_continuous_time_mode: InstanceOnly = "fmi3EnterContinuousTimeMode",
            completed_integrator_step: CompletedIntegratorStep = "fmi3CompletedIntegratorStep",
            set_time: SetTime = "fmi3SetTime",
            set_continuous_states: SetReals = "fmi3SetContinuousStates",
            get_continuous_state_derivatives: GetReals = "fmi3GetContinuousStateDerivatives",
            get_event_indicators: GetReals = "fmi3GetEventIndicators",
            get_continuous_states: GetReals = "fmi3GetContinuousStates",
            get_nominals_of_continuous_states: GetReals = "fmi3GetNominalsOfContinuousStates",
            get_number_of_event_indicators: GetCount = "fmi3GetNumberOfEventIndicators",
            get_number_of_continuous_states: GetCount = "fmi3GetNumberOfContinuousStates",
            activate_model_partition: ActivateModelPartition = "fmi3ActivateModelPartition",
        }
    }
}
