//! The controller FMU `octorotor_ftc`'s interface (SPEC §4–§6, §9): its variable table, the
//! order its outputs are recorded in, and its parameters — what the FMU, the native loop's
//! reference (`sim::fmu_names`), the runner and the XML all read.
//!
//! Value references are `100 · group + index`, as in the plant FMU. The plant parameters the
//! controller needs carry the plant FMU's names; the tunables carry the names that
//! `ftc::Tunables::validate` reports, so an error message names the FMU variable.

use fmi_core::blocks::{block, concat, total_len, vr_range, with_units};
use fmi_core::store::Store;
use fmi_core::{ModelError, ModelInfo, Variable, indexed_names};
use ftc::command_filter::CommandFilter;
use ftc::gains::{Envelope, GainsSource};
use ftc::{ControllerKind, ControllerOutputs, Tunables};
use octorotor::PlantParams;

use crate::labels::{
    INNER_UNITS, INPUT_UNITS, STATE_UNITS, labels, per_axis4, per_channel, per_inner_state,
    per_state,
};
use crate::{Block, ParameterValue, outputs, physical};

/// The model information of both standards' modelDescription.xml.
pub const INFO: ModelInfo = ModelInfo::new("octorotor_ftc", "OctorotorFtc")
    .description(
        "Fault-tolerant octorotor controller (SPEC §4-§7): outer-loop PID, fault-estimation \
         observer, linear feedback, fault compensation, adaptive integral sliding mode and \
         control allocation; also FTC-I, FTC-II and a nominal controller",
    )
    .author("octoftc")
    .version(env!("CARGO_PKG_VERSION"))
    .default_experiment(0.0, 25.0, 0.001);

/// Value references: the first element of each group.
pub mod vr {
    pub const TIME: u32 = 0;
    pub const Y: u32 = 100;
    pub const REF: u32 = 200;
    pub const OMEGA_CMD: u32 = 300;
    pub const U: u32 = 400;
    pub const FA_HAT: u32 = 500;
    pub const FS_HAT: u32 = 600;
    pub const X_HAT: u32 = 700;
    pub const DELTA: u32 = 800;
    pub const RHO_BAR: u32 = 900;
    pub const ATT_CMD: u32 = 1000;
    pub const X_REF: u32 = 1100;
    pub const CONTROLLER: u32 = 2000;
    pub const GAINS_FILE: u32 = 2100;
    pub const ALLOW_GAINS_MISMATCH: u32 = 2200;
    pub const USE_BUILTIN_REFERENCE: u32 = 2300;
    pub const SMC_ENABLED: u32 = 2400;
    /// The gains' envelope, [`super::ENVELOPE_FIELDS`] in order.
    pub const ENVELOPE: u32 = 2500;
    pub const GAINS_SOURCE: u32 = 2600;
    pub const M: u32 = 3000;
    pub const G: u32 = 3100;
    pub const IXX: u32 = 3200;
    pub const IYY: u32 = 3300;
    pub const IZZ: u32 = 3400;
    pub const JR: u32 = 3500;
    pub const B: u32 = 3600;
    pub const D: u32 = 3700;
    pub const L: u32 = 3800;
    pub const OMEGA_MAX: u32 = 3900;
    pub const GEOMETRY: u32 = 4100;
    const _: () = assert!(
        crate::physical::vr(M, crate::physical::ROWS.len()) <= GAMMA_SCALE,
        "the physical parameters have outgrown their room before the tunables (vr 5000)"
    );
    pub const GAMMA_SCALE: u32 = 5000;
    pub const SIGMA_SCALE: u32 = 5100;
    pub const A_F: u32 = 5200;
    pub const ETA_S: u32 = 5300;
    pub const RHO_P: u32 = 5400;
    pub const K_RHO: u32 = 5500;
    pub const RHO_BAR_MAX: u32 = 5600;
    pub const KP: u32 = 5700;
    pub const KD: u32 = 5800;
    pub const KI: u32 = 5900;
    pub const ATTITUDE_LIMIT: u32 = 6000;
    pub const UC_TAU: u32 = 6100;
    pub const FILTER_OMEGA: u32 = 6200;
    pub const FILTER_ZETA: u32 = 6300;
}

/// Outputs change only inside fmi2DoStep (SPEC §9: u is computed from the y held before the
/// step), so none depends directly on an input: the one-step delay that keeps a master from
/// seeing an algebraic loop. Before the first step they are hover and zeros, which depend on
/// no known at all (Omega_cmd: on m, g and b).
const OUTPUT: Variable = Variable::real("", 0)
    .output()
    .depends_on(&[])
    .initial_depends_on(&[]);
const FIXED: Variable = Variable::real("", 0).parameter(0.0);
const HOVER_DEPENDENCIES: [u32; 3] = [vr::M, vr::G, vr::B];

const TIME: [Variable; 1] = [Variable::real("time", vr::TIME)
    .independent()
    .unit("s")
    .describe("Simulation time")];

const Y: [Variable; 12] = with_units(
    block(
        Variable::real("", 0).input(0.0),
        vr::Y,
        indexed_names!("y"; 1 2 3 4 5 6 7 8 9 10 11 12),
        per_state!(
            "Measured ",
            " (connect the plant's y[i]); held over the step"
        ),
    ),
    STATE_UNITS,
);

const REF: [Variable; 4] = with_units(
    block(
        Variable::real("", 0).input(0.0),
        vr::REF,
        indexed_names!("ref"; 1 2 3 4),
        labels!("Reference ", " (used only when use_builtin_reference = false)";
            "x position" "y position" "altitude z" "yaw angle ψ"),
    ),
    ["m", "m", "m", "rad"],
);

const OMEGA_CMD: [Variable; 8] = block(
    OUTPUT
        .unit("rad/s")
        .min(0.0)
        .nominal(450.0)
        .initial_depends_on(&HOVER_DEPENDENCIES),
    vr::OMEGA_CMD,
    indexed_names!("Omega_cmd"; 1 2 3 4 5 6 7 8),
    labels!(
        "Commanded speed of rotor ",
        ": the allocation of u, clamped to [0, Omega_max]; the hover speed √(m g / (8 b)) before the first step";
        "1" "2" "3" "4" "5" "6" "7" "8"
    ),
);

const U: [Variable; 4] = with_units(
    block(
        OUTPUT,
        vr::U,
        indexed_names!("u"; 1 2 3 4),
        per_channel!(
            "Commanded ",
            " of u_p (proposed law: u_ff − F (x̂_p − x_r) − f̂_a + u_n)"
        ),
    ),
    INPUT_UNITS,
);

const FA_HAT: [Variable; 4] = with_units(
    block(
        OUTPUT,
        vr::FA_HAT,
        indexed_names!("fa_hat"; 1 2 3 4),
        per_channel!(
            "Estimated actuator fault on ",
            " (0 for ftc1 and nominal, which have no estimator)"
        ),
    ),
    INPUT_UNITS,
);

const FS_HAT: [Variable; 4] = with_units(
    block(
        OUTPUT,
        vr::FS_HAT,
        indexed_names!("fs_hat"; 1 2 3 4),
        per_axis4!(
            "Estimated sensor fault on the measured ",
            " (the position and angle sensors; the rate sensors are taken as healthy, D4)"
        ),
    ),
    ["m", "rad", "rad", "rad"],
);

const X_HAT: [Variable; 8] = with_units(
    block(
        OUTPUT,
        vr::X_HAT,
        indexed_names!("x_hat"; 1 2 3 4 5 6 7 8),
        per_inner_state!(
            "Estimated ",
            " of x_p (the raw measurement for ftc1 and nominal)"
        ),
    ),
    INNER_UNITS,
);

const DELTA: [Variable; 4] = block(
    OUTPUT,
    vr::DELTA,
    indexed_names!("delta"; 1 2 3 4),
    per_axis4!(
        "Sliding variable δ of (32) on channel ",
        " (units of B_τ⁻¹ times a velocity; ftc1: its sliding variable s, in the channel's rate unit)"
    ),
);

const RHO_BAR: [Variable; 1] = [OUTPUT
    .named("rho_bar", vr::RHO_BAR)
    .describe("Adaptive sliding gain ρ̄ of (34), with a dead-zone and a cap (D15)")];

const ATT_CMD: [Variable; 2] = block(
    OUTPUT.unit("rad"),
    vr::ATT_CMD,
    indexed_names!("att_cmd"; 1 2),
    labels!("Outer-loop ", " command of the PID on x and y, clamped to ±attitude_limit, before the command filter";
        "roll φ_r" "pitch θ_r"),
);

const X_REF: [Variable; 8] = with_units(
    block(
        OUTPUT,
        vr::X_REF,
        indexed_names!("x_ref"; 1 2 3 4 5 6 7 8),
        per_inner_state!(
            "Command-filtered reference for the ",
            ": the x_r the inner loop tracks"
        ),
    ),
    INNER_UNITS,
);

const SWITCHES: [Variable; 5] = [
    Variable::integer("controller", vr::CONTROLLER)
        .parameter(ControllerKind::Proposed.code() as f64)
        .min(0.0)
        .max(ControllerKind::MAX_CODE as f64)
        .describe(ControllerKind::FMU_DESCRIPTION),
    Variable::string("gains_file", vr::GAINS_FILE)
        .parameter_str("")
        .describe("Gains file (TOML, SPEC §5), a path or a file: URI; empty = the FMU's resources/gains.toml (falling back to the same gains compiled into the binary when the resources cannot be read)"),
    Variable::boolean("allow_gains_mismatch", vr::ALLOW_GAINS_MISMATCH)
        .parameter(0.0)
        .describe("Accept a gains file made for other plant parameters (its plant hash differs); logged as uncertified"),
    Variable::boolean("use_builtin_reference", vr::USE_BUILTIN_REFERENCE)
        .parameter(T.use_builtin_reference as u8 as f64)
        .describe("Track the SPEC §8 reference trajectory instead of the ref inputs, so the FMU runs with nothing connected to ref"),
    Variable::boolean("smc_enabled", vr::SMC_ENABLED)
        .parameter(T.smc_enabled as u8 as f64)
        .describe("Apply the sliding-mode term u_n of the proposed law (off: measure what it contributes)"),
];

/// What a master needs to know of the gains the FMU runs with, asked of the FMU (not read from its
/// resources): the Lipschitz envelope the metrics check a flight against (SPEC §5, §8) and where
/// the gains came from. Known once the gains are read: in Initialization Mode from the
/// `gains_file` set so far, fixed from fmi2ExitInitializationMode on.
const GAINS_INFO: [Variable; ENVELOPE_FIELDS.len() + 1] = [
    ENVELOPE_INFO
        .named(ENVELOPE_FIELDS[0], vr::ENVELOPE)
        .unit("rad")
        .describe("Largest |φ| and |θ| of the gains file's Lipschitz envelope"),
    ENVELOPE_INFO
        .named(ENVELOPE_FIELDS[1], vr::ENVELOPE + 1)
        .unit("rad/s")
        .describe("Largest |p|, |q|, |r| of the gains file's Lipschitz envelope"),
    ENVELOPE_INFO
        .named(ENVELOPE_FIELDS[2], vr::ENVELOPE + 2)
        .describe("Smallest τz / (m g) of the gains file's Lipschitz envelope"),
    ENVELOPE_INFO
        .named(ENVELOPE_FIELDS[3], vr::ENVELOPE + 3)
        .describe("Largest τz / (m g) of the gains file's Lipschitz envelope"),
    ENVELOPE_INFO
        .named(ENVELOPE_FIELDS[4], vr::ENVELOPE + 4)
        .describe("Factor the gains file applied to the sampled Jacobian bound"),
    Variable::string("gains_source", vr::GAINS_SOURCE)
        .calculated_parameter()
        .initial_depends_on(&[vr::GAINS_FILE])
        .describe("Where the gains in use came from: gains_file, resources (the FMU's resources/gains.toml) or compiled (the same file compiled into the binary, used when the resources cannot be read)"),
];
const ENVELOPE_INFO: Variable = Variable::real("", 0)
    .calculated_parameter()
    .initial_depends_on(&[vr::GAINS_FILE]);

/// The FMU names of the envelope's fields, from `vr::ENVELOPE` on.
pub const ENVELOPE_FIELDS: [&str; 5] = [
    "envelope_angle_max",
    "envelope_rate_max",
    "envelope_thrust_ratio_min",
    "envelope_thrust_ratio_max",
    "envelope_safety_factor",
];

/// Field `i` of the envelope ([`ENVELOPE_FIELDS`] order).
pub fn envelope_field(e: &Envelope, i: usize) -> Option<f64> {
    Some(match i {
        0 => e.angle_max,
        1 => e.rate_max,
        2 => e.thrust_ratio_min,
        3 => e.thrust_ratio_max,
        4 => e.safety_factor,
        _ => return None,
    })
}

/// The envelope from its fields in [`ENVELOPE_FIELDS`] order.
pub fn envelope_from_fields(f: [f64; ENVELOPE_FIELDS.len()]) -> Envelope {
    Envelope {
        angle_max: f[0],
        rate_max: f[1],
        thrust_ratio_min: f[2],
        thrust_ratio_max: f[3],
        safety_factor: f[4],
    }
}

/// The values of `gains_source`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum GainsOrigin {
    /// The file `gains_file` names.
    GainsFile,
    /// The FMU's `resources/gains.toml`.
    Resources,
    /// The gains compiled into the binary.
    Compiled,
}

impl GainsOrigin {
    pub const ALL: [GainsOrigin; 3] = [Self::GainsFile, Self::Resources, Self::Compiled];

    pub const fn name(self) -> &'static str {
        match self {
            Self::GainsFile => "gains_file",
            Self::Resources => "resources",
            Self::Compiled => "compiled",
        }
    }

    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|o| o.name() == name)
    }

    pub fn of(source: &GainsSource) -> Self {
        match source {
            GainsSource::Given(_) => Self::GainsFile,
            GainsSource::Resources(_) => Self::Resources,
            GainsSource::Compiled(_) => Self::Compiled,
        }
    }
}

/// The plant parameters the controller needs (allocation, hover, the design model), under the
/// plant FMU's names (the rows of `physical`). They must match the gains file's plant unless
/// allow_gains_mismatch.
const PHYSICAL: [Variable; physical::CONTROLLER_COUNT] = physical::block(vr::M, true);

/// The defaults of the tunables (`ftc::Tunables::DEFAULT`): the table's start values.
const T: Tunables = Tunables::DEFAULT;

/// The tunable scalars of SPEC §4–§6 (`ftc::Tunables`); fixed during a run.
const TUNABLES: [Variable; 14] = [
    FIXED
        .named("gamma_scale", vr::GAMMA_SCALE)
        .start_num(T.gamma_scale)
        .min(0.0)
        .describe("Multiplies the gains file's Γ (1 = as designed; otherwise logged as uncertified)"),
    FIXED
        .named("sigma_scale", vr::SIGMA_SCALE)
        .start_num(T.sigma_scale)
        .min(0.0)
        .describe("Multiplies the gains file's Σ (1 = as designed; otherwise logged as uncertified)"),
    FIXED
        .named("a_f", vr::A_F)
        .start_num(T.a_f)
        .unit("1/s")
        .min(0.0)
        .describe("Pole a_f of the output filter A_f = a_f I4 (SPEC §4); the gains are certified only at the gains file's value"),
    FIXED
        .named("eta_s", vr::ETA_S)
        .start_num(T.eta_s)
        .min(0.0)
        .describe("Reaching margin η_s of the sliding gain ρ (34)"),
    FIXED
        .named("rho_p", vr::RHO_P)
        .start_num(T.rho_p)
        .min(0.0)
        .describe("Boundary-layer width ρ_p of u_n = −ρ δ / (‖δ‖ + ρ_p), (43) (must be > 0)"),
    FIXED
        .named("k_rho", vr::K_RHO)
        .start_num(T.k_rho)
        .min(0.0)
        .describe("Adaptation rate k_ρ of ρ̄ (34)"),
    FIXED
        .named("rho_bar_max", vr::RHO_BAR_MAX)
        .start_num(T.rho_bar_max)
        .min(0.0)
        .describe("Cap on ρ̄ (D15)"),
    FIXED
        .named("kp", vr::KP)
        .start_num(T.kp)
        .unit("1/s2")
        .min(0.0)
        .describe("Outer-loop PID proportional gain on x and y (SPEC §6)"),
    FIXED
        .named("kd", vr::KD)
        .start_num(T.kd)
        .unit("1/s")
        .min(0.0)
        .describe("Outer-loop PID derivative gain on x and y"),
    FIXED
        .named("ki", vr::KI)
        .start_num(T.ki)
        .unit("1/s3")
        .min(0.0)
        .describe("Outer-loop PID integral gain on x and y"),
    FIXED
        .named("attitude_limit", vr::ATTITUDE_LIMIT)
        .start_num(T.attitude_limit)
        .unit("rad")
        .min(0.0)
        .describe("Largest outer-loop attitude command |φ_r|, |θ_r| (must be > 0)"),
    FIXED
        .named("uc_tau", vr::UC_TAU)
        .start_num(T.uc_tau)
        .unit("s")
        .min(0.0)
        .describe("Time constant of the first-order low-pass on u_c = −f̂_a; 0 = off (SPEC §4)"),
    FIXED
        .named("filter_omega", vr::FILTER_OMEGA)
        .start_num(T.filter.omega)
        .unit("rad/s")
        .min(0.0)
        .describe("Natural frequency of the second-order command filter on every reference (SPEC §6)"),
    FIXED
        .named("filter_zeta", vr::FILTER_ZETA)
        .start_num(T.filter.zeta)
        .min(0.0)
        .describe("Damping ratio of the command filter (must be > 0)"),
];

const BLOCKS: &[&[Variable]] = &[
    &TIME,
    &Y,
    &REF,
    &OMEGA_CMD,
    &U,
    &FA_HAT,
    &FS_HAT,
    &X_HAT,
    &DELTA,
    &RHO_BAR,
    &ATT_CMD,
    &X_REF,
    &SWITCHES,
    &GAINS_INFO,
    &PHYSICAL,
    &TUNABLES,
];

/// Number of variables.
pub const LEN: usize = total_len(BLOCKS);

/// The table, sorted by value reference.
pub static VARIABLES: [Variable; LEN] = concat(BLOCKS);

/// Value references of the measured inputs, for tests and hosts.
pub const Y_VRS: [u32; 12] = vr_range(vr::Y);

// ---- outputs ---------------------------------------------------------------------------------

/// The outputs, in the order a sample records them: one block per part of `ControllerOutputs`
/// (`ControllerOutputs::parts`, whose count ties the two at compile time).
pub const OUTPUTS: [Block; ControllerOutputs::PARTS] = [
    Block::new("Omega_cmd", vr::OMEGA_CMD, 8),
    Block::new("u", vr::U, 4),
    Block::new("fa_hat", vr::FA_HAT, 4),
    Block::new("fs_hat", vr::FS_HAT, 4),
    Block::new("x_hat", vr::X_HAT, 8),
    Block::new("delta", vr::DELTA, 4),
    Block::new("rho_bar", vr::RHO_BAR, 1),
    Block::new("att_cmd", vr::ATT_CMD, 2),
    Block::new("x_ref", vr::X_REF, 8),
];

outputs::output_functions!(ControllerOutputs, vr::OMEGA_CMD, "controller outputs");

// ---- parameters --------------------------------------------------------------------------------

/// The controller FMU's plant parameters: the plant FMU's physical parameters except the motor
/// lag (the design model has an ideal motor, SPEC §3), so that a master sets both FMUs to one
/// airframe.
pub fn physical_parameters(params: &PlantParams) -> Vec<(String, ParameterValue)> {
    physical::values(params, true)
}

fn real(store: &Store<LEN>, vr: u32) -> f64 {
    store
        .real(vr)
        .unwrap_or_else(|| panic!("vr {vr} is a stored Real of the table"))
}

fn boolean(store: &Store<LEN>, vr: u32) -> bool {
    store
        .boolean(vr)
        .unwrap_or_else(|| panic!("vr {vr} is a stored Boolean of the table"))
}

/// The controller code stored in the FMU.
pub fn read_kind(store: &Store<LEN>) -> Result<ControllerKind, ModelError> {
    let code = store
        .integer(vr::CONTROLLER)
        .unwrap_or_else(|| panic!("`controller` is a stored Integer of the table"));
    ControllerKind::from_code(code).ok_or_else(|| {
        ModelError::invalid(format!(
            "controller parameter `controller` = {code} is invalid: {}",
            ControllerKind::CODES
        ))
    })
}

/// The plant parameters stored in the FMU (the controller has no motor model: `tau_motor` = 0).
pub fn read_params(store: &Store<LEN>) -> Result<PlantParams, ModelError> {
    physical::read(store, vr::M, true)
}

/// The tunables stored in the FMU.
pub fn read_tunables(store: &Store<LEN>) -> Tunables {
    Tunables {
        gamma_scale: real(store, vr::GAMMA_SCALE),
        sigma_scale: real(store, vr::SIGMA_SCALE),
        a_f: real(store, vr::A_F),
        eta_s: real(store, vr::ETA_S),
        rho_p: real(store, vr::RHO_P),
        k_rho: real(store, vr::K_RHO),
        rho_bar_max: real(store, vr::RHO_BAR_MAX),
        smc_enabled: boolean(store, vr::SMC_ENABLED),
        kp: real(store, vr::KP),
        kd: real(store, vr::KD),
        ki: real(store, vr::KI),
        attitude_limit: real(store, vr::ATTITUDE_LIMIT),
        uc_tau: real(store, vr::UC_TAU),
        filter: CommandFilter {
            omega: real(store, vr::FILTER_OMEGA),
            zeta: real(store, vr::FILTER_ZETA),
        },
        use_builtin_reference: boolean(store, vr::USE_BUILTIN_REFERENCE),
    }
}

/// `allow_gains_mismatch` as stored in the FMU.
pub fn read_allow_gains_mismatch(store: &Store<LEN>) -> bool {
    boolean(store, vr::ALLOW_GAINS_MISMATCH)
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
    }

    #[test]
    fn the_stored_defaults_are_the_libraries() {
        let store = Store::<LEN>::new(&VARIABLES);
        assert_eq!(read_kind(&store).unwrap(), ControllerKind::Proposed);
        assert_eq!(read_params(&store).unwrap(), PlantParams::DEFAULT);
        assert_eq!(read_tunables(&store), Tunables::DEFAULT);
        assert!(!read_allow_gains_mismatch(&store));
    }
}
