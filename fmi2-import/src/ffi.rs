//! The FMI 2.0 C ABI as this importer uses it: the function table is `fmi_abi`'s (the one home
//! of the workspace's FMI tables), resolved with the functions a Co-Simulation FMU may leave
//! out as `Option`s; this module checks them against the capability flags the FMU declares.
//!
//! Every `fmi2Status` and `fmi2Type` crosses the boundary as `c_int`: reading an
//! out-of-range value into a Rust enum would be undefined behaviour.

use std::ffi::c_void;
use std::path::Path;

use fmi_abi::AsDeclared;
use libloading::Library;

use crate::description::CoSimulation;
use fmi_import::Error;

pub(crate) use fmi_abi::fmi2::{
    Boolean as Fmi2Boolean, CO_SIMULATION as FMI2_CO_SIMULATION, CallbackFunctions, Component,
    ComponentOnly, DO_STEP_STATUS as FMI2_DO_STEP_STATUS, FALSE as FMI2_FALSE,
    FmuState as FmuStatePtr, LAST_SUCCESSFUL_TIME as FMI2_LAST_SUCCESSFUL_TIME,
    PENDING_STATUS as FMI2_PENDING_STATUS, Status as RawStatus, TERMINATED as FMI2_TERMINATED,
    TRUE as FMI2_TRUE,
};

unsafe extern "C" {
    // The C library's allocator, as the standard suggests (FMI 2.0 §2.1.5).
    pub(crate) fn calloc(nobj: usize, size: usize) -> *mut c_void;
    pub(crate) fn free(obj: *mut c_void);
}

/// Every FMI 2.0 function a Co-Simulation master may call, resolved once at load.
pub(crate) type Api = fmi_abi::fmi2::Functions<AsDeclared>;

/// Resolves every Co-Simulation function of `library` (loaded from `path`): a required one
/// missing, or an optional one missing although its capability flag claims it, is an error
/// naming the symbol.
///
/// # Safety
/// `library` must be an FMI 2.0 binary: its `fmi2…` symbols are taken to have the
/// standard's signatures. The returned table must not outlive `library`.
pub(crate) unsafe fn resolve(
    library: &Library,
    path: &Path,
    cs: &CoSimulation,
) -> Result<Api, Error> {
    // SAFETY: forwarded to the caller.
    let api = unsafe { Api::resolve(library) }.map_err(|m| Error::MissingSymbol {
        symbol: m.symbol,
        path: path.to_owned(),
        reason: None,
    })?;
    macro_rules! declares {
        ($flag:literal) => {
            concat!("modelDescription.xml declares ", $flag, "=\"true\"")
        };
    }
    let claims: [(bool, bool, &'static str, &'static str); 10] = [
        (
            api.get_fmu_state.is_some(),
            cs.can_get_and_set_fmu_state,
            "fmi2GetFMUstate",
            declares!("canGetAndSetFMUstate"),
        ),
        (
            api.set_fmu_state.is_some(),
            cs.can_get_and_set_fmu_state,
            "fmi2SetFMUstate",
            declares!("canGetAndSetFMUstate"),
        ),
        (
            api.free_fmu_state.is_some(),
            cs.can_get_and_set_fmu_state,
            "fmi2FreeFMUstate",
            declares!("canGetAndSetFMUstate"),
        ),
        (
            api.serialized_fmu_state_size.is_some(),
            cs.can_serialize_fmu_state,
            "fmi2SerializedFMUstateSize",
            declares!("canSerializeFMUstate"),
        ),
        (
            api.serialize_fmu_state.is_some(),
            cs.can_serialize_fmu_state,
            "fmi2SerializeFMUstate",
            declares!("canSerializeFMUstate"),
        ),
        (
            api.de_serialize_fmu_state.is_some(),
            cs.can_serialize_fmu_state,
            "fmi2DeSerializeFMUstate",
            declares!("canSerializeFMUstate"),
        ),
        (
            api.get_directional_derivative.is_some(),
            cs.provides_directional_derivative,
            "fmi2GetDirectionalDerivative",
            declares!("providesDirectionalDerivative"),
        ),
        (
            api.set_real_input_derivatives.is_some(),
            cs.can_interpolate_inputs,
            "fmi2SetRealInputDerivatives",
            declares!("canInterpolateInputs"),
        ),
        (
            api.cancel_step.is_some(),
            cs.can_run_asynchronuously,
            "fmi2CancelStep",
            declares!("canRunAsynchronuously"),
        ),
        (
            api.get_status.is_some(),
            cs.can_run_asynchronuously,
            "fmi2GetStatus",
            declares!("canRunAsynchronuously"),
        ),
    ];
    for (present, claimed, symbol, reason) in claims {
        if claimed && !present {
            return Err(Error::MissingSymbol {
                symbol,
                path: path.to_owned(),
                reason: Some(reason),
            });
        }
    }
    if cs.max_output_derivative_order > 0 && api.get_real_output_derivatives.is_none() {
        return Err(Error::MissingSymbol {
            symbol: "fmi2GetRealOutputDerivatives",
            path: path.to_owned(),
            reason: Some("modelDescription.xml declares a non-zero maxOutputDerivativeOrder"),
        });
    }
    Ok(api)
}
