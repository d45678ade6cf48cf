//! The plant FMU `octorotor_plant`'s interface (SPEC §2): its variable table, the order its
//! outputs are recorded in, and its parameters under their FMU names — what the FMU, the native
//! loop's reference (`sim::fmu_names`), the runner and the XML all read.
//!
//! Value references are `100 · group + index`: `y[3]` is vr 202, `loe[1]` is vr 3000, so a
//! value reference says which signal it is, and a vector's elements are consecutive. Names are
//! the parameter names of SPEC §2 and of `octorotor::FaultConfig` (1-based).

use fmi_core::blocks::{block, concat, total_len, with_units};
use fmi_core::store::Store;
use fmi_core::{ModelError, ModelInfo, Variable, indexed_names};
use octorotor::dynamics::State;
use octorotor::{FaultConfig, PlantOutputs, PlantParams};

use crate::labels::{
    DRIFT_UNITS, INPUT_UNITS, STATE_UNITS, labels, per_axis, per_channel, per_rotor, per_state,
};
use crate::{Block, ParameterRangeError, ParameterValue, outputs, physical};

/// The model information of both standards' modelDescription.xml.
pub const INFO: ModelInfo = ModelInfo::new("octorotor_plant", "OctorotorPlant")
    .description(
        "Octorotor of (44)-(49) with actuator, rotor and sensor faults, noise, wind and gusts \
         (SPEC §2): rotor speeds in, measurements and the true signals out",
    )
    .author("octoftc")
    .version(env!("CARGO_PKG_VERSION"))
    .default_experiment(0.0, 25.0, 0.001);

/// Value references: the first element of each group.
pub mod vr {
    pub const TIME: u32 = 0;
    pub const OMEGA: u32 = 100;
    pub const Y: u32 = 200;
    pub const X_TRUE: u32 = 300;
    pub const FA_TRUE: u32 = 400;
    pub const FS_TRUE: u32 = 500;
    pub const OMEGA_ACTUAL: u32 = 600;
    pub const OMEGA_D: u32 = 700;
    pub const M: u32 = 1000;
    pub const G: u32 = 1100;
    pub const IXX: u32 = 1200;
    pub const IYY: u32 = 1300;
    pub const IZZ: u32 = 1400;
    pub const JR: u32 = 1500;
    pub const B: u32 = 1600;
    pub const D: u32 = 1700;
    pub const L: u32 = 1800;
    pub const OMEGA_MAX: u32 = 1900;
    pub const TAU_MOTOR: u32 = 2000;
    pub const GEOMETRY: u32 = 2100;
    /// Right after the physical parameters' block (2200 with its 12 rows), so that a new
    /// physical parameter moves the initial state up instead of colliding with it.
    pub const X0: u32 = crate::physical::vr(M, crate::physical::ROWS.len());
    const _: () = assert!(
        X0 + 100 <= LOE,
        "the physical parameters and x0 have outgrown the room before the faults (vr 3000)"
    );
    pub const LOE: u32 = 3000;
    pub const LOE_T0: u32 = 3100;
    pub const ROTOR_LOE: u32 = 3200;
    pub const ROTOR_LOE_T0: u32 = 3300;
    pub const SENSOR_BIAS: u32 = 3400;
    pub const SENSOR_SINE_AMP: u32 = 3500;
    pub const SENSOR_SINE_FREQ: u32 = 3600;
    pub const SENSOR_DRIFT: u32 = 3700;
    pub const SENSOR_T0: u32 = 3800;
    pub const NOISE_STD: u32 = 3900;
    pub const NOISE_SEED: u32 = 4000;
    pub const WIND: u32 = 4100;
    pub const GUST_STD: u32 = 4200;
    pub const GUST_TAU: u32 = 4300;
}

/// Hover speed √(m g / (8 b)) of the default parameters: the start value of `Omega[i]`, so a
/// plant left unconnected hovers (a test checks it equals `PlantParams::default()`'s).
pub const HOVER_SPEED: f64 = 448.447321321022;

/// An output with no direct feed-through: the plant's outputs depend on its state only (the
/// rotor commands act through the next step), so masters see no algebraic loop.
const OUTPUT: Variable = Variable::real("", 0).output().depends_on(&[]);
const FIXED: Variable = Variable::real("", 0).parameter(0.0);

const TIME: [Variable; 1] = [Variable::real("time", vr::TIME)
    .independent()
    .unit("s")
    .describe("Simulation time")];

const OMEGA: [Variable; 8] = block(
    Variable::real("", 0)
        .input(HOVER_SPEED)
        .unit("rad/s")
        .min(0.0)
        .nominal(450.0),
    vr::OMEGA,
    indexed_names!("Omega"; 1 2 3 4 5 6 7 8),
    per_rotor!(
        "Commanded speed of rotor ",
        ", held over the step and clamped to [0, Omega_max] (Omega_max is a parameter, so only min = 0 is declared)"
    ),
);

const Y: [Variable; 12] = with_units(
    block(
        OUTPUT,
        vr::Y,
        indexed_names!("y"; 1 2 3 4 5 6 7 8 9 10 11 12),
        per_state!("Measured ", ": true state + sensor fault + noise"),
    ),
    STATE_UNITS,
);

const X_TRUE: [Variable; 12] = with_units(
    block(
        OUTPUT,
        vr::X_TRUE,
        indexed_names!("x_true"; 1 2 3 4 5 6 7 8 9 10 11 12),
        per_state!("True ", " (Euler-angle rates equal body rates, as in (44))"),
    ),
    STATE_UNITS,
);

const FA_TRUE: [Variable; 4] = with_units(
    block(
        OUTPUT,
        vr::FA_TRUE,
        indexed_names!("fa_true"; 1 2 3 4),
        per_channel!(
            "True actuator fault on ",
            ": u_p,eff − u_p, from the virtual-channel and per-rotor LOE (SPEC §2)"
        ),
    ),
    INPUT_UNITS,
);

const FS_TRUE: [Variable; 12] = with_units(
    block(
        OUTPUT,
        vr::FS_TRUE,
        indexed_names!("fs_true"; 1 2 3 4 5 6 7 8 9 10 11 12),
        per_state!(
            "True sensor fault on the measured ",
            ": bias + sine + drift, without the noise"
        ),
    ),
    STATE_UNITS,
);

const OMEGA_ACTUAL: [Variable; 8] = block(
    OUTPUT.unit("rad/s").min(0.0).nominal(450.0),
    vr::OMEGA_ACTUAL,
    indexed_names!("Omega_actual"; 1 2 3 4 5 6 7 8),
    per_rotor!(
        "Actual speed of rotor ",
        " (the clamped command, through the motor lag when tau_motor > 0)"
    ),
);

const OMEGA_D: [Variable; 1] = [OUTPUT
    .unit("rad/s")
    .describe("Residual rotor speed Ω_d = −Ω1 − Ω2 + Ω3 + Ω4 − Ω5 − Ω6 + Ω7 + Ω8 of (45), of the actual speeds")
    .named("Omega_d", vr::OMEGA_D)];

/// The physical constants (SPEC §2; the rows of `physical`: names, units, bounds, the
/// defaults of `PlantParams::DEFAULT`).
const PHYSICAL: [Variable; physical::ROWS.len()] = physical::block(vr::M, false);

const X0: [Variable; 12] = with_units(
    block(
        FIXED,
        vr::X0,
        indexed_names!("x0"; 1 2 3 4 5 6 7 8 9 10 11 12),
        per_state!("Initial ", ""),
    ),
    STATE_UNITS,
);

const LOE: [Variable; 4] = block(
    FIXED.min(0.0).max(1.0),
    vr::LOE,
    indexed_names!("loe"; 1 2 3 4),
    per_channel!(
        "Virtual-channel loss of effectiveness w on ",
        ": u_p,eff = (1 − w) u_p from loe_t0[i] (the paper's w_p; SPEC §2)"
    ),
);

const LOE_T0: [Variable; 4] = block(
    FIXED.unit("s"),
    vr::LOE_T0,
    indexed_names!("loe_t0"; 1 2 3 4),
    per_channel!("Onset time of loe[i], the loss on ", ""),
);

const ROTOR_LOE: [Variable; 8] = block(
    FIXED.min(0.0).max(1.0),
    vr::ROTOR_LOE,
    indexed_names!("rotor_loe"; 1 2 3 4 5 6 7 8),
    per_rotor!(
        "Loss of effectiveness λ of rotor ",
        ": its thrust and drag scale by (1 − λ) from rotor_loe_t0[i]; 1 = a dead rotor"
    ),
);

const ROTOR_LOE_T0: [Variable; 8] = block(
    FIXED.unit("s"),
    vr::ROTOR_LOE_T0,
    indexed_names!("rotor_loe_t0"; 1 2 3 4 5 6 7 8),
    per_rotor!("Onset time of the loss of rotor ", ""),
);

const SENSOR_BIAS: [Variable; 12] = with_units(
    block(
        FIXED,
        vr::SENSOR_BIAS,
        indexed_names!("sensor_bias"; 1 2 3 4 5 6 7 8 9 10 11 12),
        per_state!("Constant bias on the measured ", ", from sensor_t0[i]"),
    ),
    STATE_UNITS,
);

const SENSOR_SINE_AMP: [Variable; 12] = with_units(
    block(
        FIXED,
        vr::SENSOR_SINE_AMP,
        indexed_names!("sensor_sine_amp"; 1 2 3 4 5 6 7 8 9 10 11 12),
        per_state!(
            "Amplitude a of the sine fault a sin(2π f t) on the measured ",
            ", from sensor_t0[i] (t is absolute time, as in (55))"
        ),
    ),
    STATE_UNITS,
);

const SENSOR_SINE_FREQ: [Variable; 12] = block(
    FIXED.unit("Hz").min(0.0),
    vr::SENSOR_SINE_FREQ,
    indexed_names!("sensor_sine_freq"; 1 2 3 4 5 6 7 8 9 10 11 12),
    per_state!(
        "Frequency f (in Hz, docs/deviations.md D8) of the sine fault on the measured ",
        ""
    ),
);

const SENSOR_DRIFT: [Variable; 12] = with_units(
    block(
        FIXED,
        vr::SENSOR_DRIFT,
        indexed_names!("sensor_drift"; 1 2 3 4 5 6 7 8 9 10 11 12),
        per_state!(
            "Drift rate (channel unit per second) of the measured ",
            ", counted from sensor_t0[i]"
        ),
    ),
    DRIFT_UNITS,
);

const SENSOR_T0: [Variable; 12] = block(
    FIXED.unit("s"),
    vr::SENSOR_T0,
    indexed_names!("sensor_t0"; 1 2 3 4 5 6 7 8 9 10 11 12),
    per_state!(
        "Onset time of the bias, sine and drift faults on the measured ",
        ""
    ),
);

const NOISE_STD: [Variable; 12] = with_units(
    block(
        FIXED.min(0.0),
        vr::NOISE_STD,
        indexed_names!("noise_std"; 1 2 3 4 5 6 7 8 9 10 11 12),
        per_state!(
            "Standard deviation of the white noise on the measured ",
            " (seeded by noise_seed; a pure function of the seed and the sample index)"
        ),
    ),
    STATE_UNITS,
);

const NOISE_SEED: [Variable; 1] = [Variable::integer("noise_seed", vr::NOISE_SEED)
    .parameter(1.0)
    .min(0.0)
    .max(2147483647.0)
    .describe("Seed of the measurement noise and of the gusts (two independent streams)")];

const WIND: [Variable; 3] = block(
    FIXED.unit("N"),
    vr::WIND,
    indexed_names!("wind"; 1 2 3),
    per_axis!("Constant wind force along the world ", " axis"),
);

const GUST_STD: [Variable; 3] = block(
    FIXED.unit("N").min(0.0),
    vr::GUST_STD,
    indexed_names!("gust_std"; 1 2 3),
    per_axis!(
        "Standard deviation of the first-order (Dryden-like) gust force along the world ",
        " axis"
    ),
);

const GUST_TAU: [Variable; 1] = [FIXED
    .named("gust_tau", vr::GUST_TAU)
    .start_num(1.0)
    .unit("s")
    .min(0.0)
    .describe("Correlation time of the gusts (must be > 0)")];

const BLOCKS: &[&[Variable]] = &[
    &TIME,
    &OMEGA,
    &Y,
    &X_TRUE,
    &FA_TRUE,
    &FS_TRUE,
    &OMEGA_ACTUAL,
    &OMEGA_D,
    &PHYSICAL,
    &X0,
    &LOE,
    &LOE_T0,
    &ROTOR_LOE,
    &ROTOR_LOE_T0,
    &SENSOR_BIAS,
    &SENSOR_SINE_AMP,
    &SENSOR_SINE_FREQ,
    &SENSOR_DRIFT,
    &SENSOR_T0,
    &NOISE_STD,
    &NOISE_SEED,
    &WIND,
    &GUST_STD,
    &GUST_TAU,
];

/// Number of variables.
pub const LEN: usize = total_len(BLOCKS);

/// The table, sorted by value reference.
pub static VARIABLES: [Variable; LEN] = concat(BLOCKS);

/// The hover speed of the start values is `Omega`'s start: a test checks it is
/// `PlantParams::DEFAULT.hover_speed()` (a square root, which `const` cannot compute).
const _: () = assert!(HOVER_SPEED > 0.0);

// ---- outputs ---------------------------------------------------------------------------------

/// The outputs, in the order a sample records them: one block per part of `PlantOutputs`
/// (`PlantOutputs::parts`, whose count ties the two at compile time).
pub const OUTPUTS: [Block; PlantOutputs::PARTS] = [
    Block::new("y", vr::Y, 12),
    Block::new("x_true", vr::X_TRUE, 12),
    Block::new("fa_true", vr::FA_TRUE, 4),
    Block::new("fs_true", vr::FS_TRUE, 12),
    Block::new("Omega_actual", vr::OMEGA_ACTUAL, 8),
    Block::new("Omega_d", vr::OMEGA_D, 1),
];

outputs::output_functions!(PlantOutputs, vr::Y, "plant outputs");

// ---- parameters --------------------------------------------------------------------------------

/// A fault or disturbance parameter vector of `FaultConfig` under its FMU name.
struct FaultBlock {
    name: &'static str,
    vr: u32,
    field: fn(&mut FaultConfig) -> &mut [f64],
}

/// The fault and disturbance vectors, in the order a master sets them (the table holds each as
/// the block of the same name and value reference; a test checks both).
const FAULTS: [FaultBlock; 12] = [
    FaultBlock {
        name: "loe",
        vr: vr::LOE,
        field: |f| &mut f.loe,
    },
    FaultBlock {
        name: "loe_t0",
        vr: vr::LOE_T0,
        field: |f| &mut f.loe_t0,
    },
    FaultBlock {
        name: "rotor_loe",
        vr: vr::ROTOR_LOE,
        field: |f| &mut f.rotor_loe,
    },
    FaultBlock {
        name: "rotor_loe_t0",
        vr: vr::ROTOR_LOE_T0,
        field: |f| &mut f.rotor_loe_t0,
    },
    FaultBlock {
        name: "sensor_bias",
        vr: vr::SENSOR_BIAS,
        field: |f| &mut f.sensor_bias,
    },
    FaultBlock {
        name: "sensor_sine_amp",
        vr: vr::SENSOR_SINE_AMP,
        field: |f| &mut f.sensor_sine_amp,
    },
    FaultBlock {
        name: "sensor_sine_freq",
        vr: vr::SENSOR_SINE_FREQ,
        field: |f| &mut f.sensor_sine_freq,
    },
    FaultBlock {
        name: "sensor_drift",
        vr: vr::SENSOR_DRIFT,
        field: |f| &mut f.sensor_drift,
    },
    FaultBlock {
        name: "sensor_t0",
        vr: vr::SENSOR_T0,
        field: |f| &mut f.sensor_t0,
    },
    FaultBlock {
        name: "noise_std",
        vr: vr::NOISE_STD,
        field: |f| &mut f.noise_std,
    },
    FaultBlock {
        name: "wind",
        vr: vr::WIND,
        field: |f| &mut f.wind,
    },
    FaultBlock {
        name: "gust_std",
        vr: vr::GUST_STD,
        field: |f| &mut f.gust_std,
    },
];

/// `name[1]`, …, `name[n]` (FMI structured names are 1-based).
fn indexed(name: &str, values: &[f64], out: &mut Vec<(String, ParameterValue)>) {
    for (i, v) in values.iter().enumerate() {
        out.push((format!("{name}[{}]", i + 1), ParameterValue::Real(*v)));
    }
}

/// The plant FMU's physical parameters (`m`, `Ixx`, …, `tau_motor`, `geometry`).
pub fn physical_parameters(params: &PlantParams) -> Vec<(String, ParameterValue)> {
    physical::values(params, false)
}

/// Every fault and disturbance of SPEC §2 under the plant FMU's names.
pub fn fault_parameters(
    faults: &FaultConfig,
) -> Result<Vec<(String, ParameterValue)>, ParameterRangeError> {
    let mut out = Vec::new();
    let mut f = *faults;
    for b in &FAULTS {
        indexed(b.name, (b.field)(&mut f), &mut out);
    }
    out.push(("gust_tau".into(), ParameterValue::Real(f.gust_tau)));
    let seed = i32::try_from(f.noise_seed).map_err(|_| ParameterRangeError {
        name: "noise_seed",
        value: f.noise_seed,
        max: i32::MAX,
    })?;
    out.push(("noise_seed".into(), ParameterValue::Integer(seed)));
    Ok(out)
}

/// Every parameter of the plant FMU for this plant: physical constants, `x0[1..12]`, faults.
pub fn parameters(
    params: &PlantParams,
    faults: &FaultConfig,
    x0: &State,
) -> Result<Vec<(String, ParameterValue)>, ParameterRangeError> {
    let mut out = physical_parameters(params);
    indexed("x0", x0.as_slice(), &mut out);
    out.extend(fault_parameters(faults)?);
    Ok(out)
}

/// The physical parameters stored in the FMU, as `PlantParams`.
pub fn read_params(store: &Store<LEN>) -> Result<PlantParams, ModelError> {
    physical::read(store, vr::M, false)
}

/// The faults and disturbances stored in the FMU.
pub fn read_faults(store: &Store<LEN>) -> Result<FaultConfig, ModelError> {
    let mut f = FaultConfig::default();
    for b in &FAULTS {
        let field = (b.field)(&mut f);
        for (k, x) in field.iter_mut().enumerate() {
            *x = store
                .real(b.vr + k as u32)
                .unwrap_or_else(|| panic!("`{}[{}]` is a stored Real of the table", b.name, k + 1));
        }
    }
    f.gust_tau = store
        .real(vr::GUST_TAU)
        .unwrap_or_else(|| panic!("`gust_tau` is a stored Real of the table"));
    let seed = store
        .integer(vr::NOISE_SEED)
        .unwrap_or_else(|| panic!("`noise_seed` is a stored Integer of the table"));
    f.noise_seed = u64::try_from(seed).map_err(|_| {
        ModelError::invalid(format!(
            "fault parameter `noise_seed` = {seed} is invalid: must be >= 0"
        ))
    })?;
    Ok(f)
}

/// The initial state `x0[1..12]` stored in the FMU.
pub fn read_x0(store: &Store<LEN>) -> State {
    State::from(store.reals::<12>(vr::X0))
}

#[cfg(test)]
mod tests {
    use super::*;
    use fmi_core::table::Causality;

    #[test]
    fn every_output_of_the_table_is_in_its_block_in_recorded_order() {
        let outputs: Vec<&str> = VARIABLES
            .iter()
            .filter(|v| v.causality == Causality::Output)
            .map(|v| v.name)
            .collect();
        assert_eq!(crate::names(&OUTPUTS), outputs);
        for b in &OUTPUTS {
            let first = VARIABLES.iter().position(|v| v.vr == b.vr).unwrap();
            assert!(
                VARIABLES[first..first + b.len]
                    .iter()
                    .all(|v| v.causality == Causality::Output)
            );
        }
    }

    #[test]
    fn every_fault_block_is_the_tables_block_of_its_name() {
        let mut f = FaultConfig::default();
        for b in &FAULTS {
            let len = (b.field)(&mut f).len();
            for k in 0..len {
                let v = VARIABLES.iter().find(|v| v.vr == b.vr + k as u32).unwrap();
                assert_eq!(v.name, format!("{}[{}]", b.name, k + 1));
                assert_eq!(v.causality, Causality::Parameter);
            }
        }
    }

    #[test]
    fn the_hover_speed_start_is_the_default_airframes() {
        assert_eq!(
            HOVER_SPEED.to_bits(),
            PlantParams::DEFAULT.hover_speed().to_bits()
        );
    }
}
