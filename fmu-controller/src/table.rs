//! The controller FMU's variable table (issue 3, item 5; SPEC §4–§6, §9).
//!
//! Value references are `100 · group + index`, as in the plant FMU. The plant parameters the
//! controller needs carry the plant FMU's names; the tunables carry the names that
//! `ftc::Tunables::validate` reports, so an error message names the FMU variable.

use fmi_core::blocks::{block, concat, total_len, vr_range, with_units};
use fmi_core::{Variable, indexed_names};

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

macro_rules! labels {
    ($pre:literal, $post:literal; $($label:literal)+) => {
        [$(concat!($pre, $label, $post)),+]
    };
}

/// Measured channels, in the plant's order x y z φ θ ψ ẋ ẏ ż p q r.
macro_rules! per_state {
    ($pre:literal, $post:literal) => {
        labels!($pre, $post; "x position" "y position" "altitude z" "roll angle φ"
            "pitch angle θ" "yaw angle ψ" "velocity ẋ" "velocity ẏ" "vertical velocity ż"
            "roll rate p" "pitch rate q" "yaw rate r")
    };
}

/// The inner-loop state x_p = [z, φ, θ, ψ, ż, p, q, r].
macro_rules! per_inner_state {
    ($pre:literal, $post:literal) => {
        labels!($pre, $post; "altitude z" "roll angle φ" "pitch angle θ" "yaw angle ψ"
            "vertical velocity ż" "roll rate p" "pitch rate q" "yaw rate r")
    };
}

/// The inner-loop input u_p = [u_z, τφ, τθ, τψ].
macro_rules! per_input {
    ($pre:literal, $post:literal) => {
        labels!($pre, $post; "u_z = τz/m − g" "the roll torque τφ" "the pitch torque τθ"
            "the yaw torque τψ")
    };
}

/// The four channels z, φ, θ, ψ of the sliding variable and of the sensor faults.
macro_rules! per_axis {
    ($pre:literal, $post:literal) => {
        labels!($pre, $post; "z" "φ" "θ" "ψ")
    };
}

const STATE_UNITS: [&str; 12] = [
    "m", "m", "m", "rad", "rad", "rad", "m/s", "m/s", "m/s", "rad/s", "rad/s", "rad/s",
];
const INNER_UNITS: [&str; 8] = ["m", "rad", "rad", "rad", "m/s", "rad/s", "rad/s", "rad/s"];
const INPUT_UNITS: [&str; 4] = ["m/s2", "N.m", "N.m", "N.m"];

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
        per_input!(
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
        per_input!(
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
        per_axis!(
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
    per_axis!(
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
        .parameter(0.0)
        .min(0.0)
        .max(4.0)
        .describe("Controller: 0 proposed (observer design B, partitioned), 1 proposed-augmented (observer design A), 2 ftc1, 3 ftc2, 4 nominal"),
    Variable::string("gains_file", vr::GAINS_FILE)
        .parameter_str("")
        .describe("Gains file (TOML, SPEC §5), a path or a file: URI; empty = the FMU's resources/gains.toml (falling back to the same gains compiled into the binary when the resources cannot be read)"),
    Variable::boolean("allow_gains_mismatch", vr::ALLOW_GAINS_MISMATCH)
        .parameter(0.0)
        .describe("Accept a gains file made for other plant parameters (its plant hash differs); logged as uncertified"),
    Variable::boolean("use_builtin_reference", vr::USE_BUILTIN_REFERENCE)
        .parameter(1.0)
        .describe("Track the SPEC §8 reference trajectory instead of the ref inputs, so the FMU runs with nothing connected to ref"),
    Variable::boolean("smc_enabled", vr::SMC_ENABLED)
        .parameter(1.0)
        .describe("Apply the sliding-mode term u_n of the proposed law (off: measure what it contributes)"),
];

/// The plant parameters the controller needs (allocation, hover, the design model), under the
/// plant FMU's names. They must match the gains file's plant unless allow_gains_mismatch.
const PHYSICAL: [Variable; 11] = [
    FIXED
        .named("m", vr::M)
        .start_num(1.64)
        .unit("kg")
        .min(0.0)
        .describe("Mass, as the plant's (must be > 0)"),
    FIXED
        .named("g", vr::G)
        .start_num(9.81)
        .unit("m/s2")
        .min(0.0)
        .describe("Gravitational acceleration, as the plant's"),
    FIXED
        .named("Ixx", vr::IXX)
        .start_num(0.044)
        .unit("kg.m2")
        .min(0.0)
        .nominal(0.044)
        .describe("Roll moment of inertia, as the plant's"),
    FIXED
        .named("Iyy", vr::IYY)
        .start_num(0.044)
        .unit("kg.m2")
        .min(0.0)
        .nominal(0.044)
        .describe("Pitch moment of inertia, as the plant's"),
    FIXED
        .named("Izz", vr::IZZ)
        .start_num(0.088)
        .unit("kg.m2")
        .min(0.0)
        .nominal(0.088)
        .describe("Yaw moment of inertia, as the plant's"),
    FIXED
        .named("Jr", vr::JR)
        .start_num(9e-5)
        .unit("kg.m2")
        .min(0.0)
        .nominal(9e-5)
        .describe("Rotor moment of inertia (the gyroscopic term M_p ζ), as the plant's"),
    FIXED
        .named("b", vr::B)
        .start_num(1e-5)
        .unit("N.s2")
        .min(0.0)
        .nominal(1e-5)
        .describe("Thrust coefficient, as the plant's"),
    FIXED
        .named("d", vr::D)
        .start_num(3e-7)
        .unit("N.m.s2")
        .min(0.0)
        .nominal(3e-7)
        .describe("Drag coefficient, as the plant's"),
    FIXED
        .named("l", vr::L)
        .start_num(0.4)
        .unit("m")
        .min(0.0)
        .describe("Arm length, as the plant's"),
    FIXED
        .named("Omega_max", vr::OMEGA_MAX)
        .start_num(800.0)
        .unit("rad/s")
        .min(0.0)
        .nominal(800.0)
        .describe("Largest rotor speed: the allocation clamps to [0, Omega_max]"),
    Variable::integer("geometry", vr::GEOMETRY)
        .parameter(0.0)
        .min(0.0)
        .max(2.0)
        .describe("Rotor map of the allocation: 0 = B_Ω as printed in (49), 1 = the true 45° star, 2 = coaxial X8"),
];

/// The tunable scalars of SPEC §4–§6 (`ftc::Tunables`); fixed during a run.
const TUNABLES: [Variable; 14] = [
    FIXED
        .named("gamma_scale", vr::GAMMA_SCALE)
        .start_num(1.0)
        .min(0.0)
        .describe("Multiplies the gains file's Γ (1 = as designed; otherwise logged as uncertified)"),
    FIXED
        .named("sigma_scale", vr::SIGMA_SCALE)
        .start_num(1.0)
        .min(0.0)
        .describe("Multiplies the gains file's Σ (1 = as designed; otherwise logged as uncertified)"),
    FIXED
        .named("a_f", vr::A_F)
        .start_num(10.0)
        .unit("1/s")
        .min(0.0)
        .describe("Pole a_f of the output filter A_f = a_f I4 (SPEC §4); the gains are certified only at the gains file's value"),
    FIXED
        .named("eta_s", vr::ETA_S)
        .start_num(0.3)
        .min(0.0)
        .describe("Reaching margin η_s of the sliding gain ρ (34)"),
    FIXED
        .named("rho_p", vr::RHO_P)
        .start_num(0.05)
        .min(0.0)
        .describe("Boundary-layer width ρ_p of u_n = −ρ δ / (‖δ‖ + ρ_p), (43) (must be > 0)"),
    FIXED
        .named("k_rho", vr::K_RHO)
        .start_num(0.5)
        .min(0.0)
        .describe("Adaptation rate k_ρ of ρ̄ (34)"),
    FIXED
        .named("rho_bar_max", vr::RHO_BAR_MAX)
        .start_num(20.0)
        .min(0.0)
        .describe("Cap on ρ̄ (D15)"),
    FIXED
        .named("kp", vr::KP)
        .start_num(1.2)
        .unit("1/s2")
        .min(0.0)
        .describe("Outer-loop PID proportional gain on x and y (SPEC §6)"),
    FIXED
        .named("kd", vr::KD)
        .start_num(1.8)
        .unit("1/s")
        .min(0.0)
        .describe("Outer-loop PID derivative gain on x and y"),
    FIXED
        .named("ki", vr::KI)
        .start_num(0.15)
        .unit("1/s3")
        .min(0.0)
        .describe("Outer-loop PID integral gain on x and y"),
    FIXED
        .named("attitude_limit", vr::ATTITUDE_LIMIT)
        .start_num(0.35)
        .unit("rad")
        .min(0.0)
        .describe("Largest outer-loop attitude command |φ_r|, |θ_r| (must be > 0)"),
    FIXED
        .named("uc_tau", vr::UC_TAU)
        .unit("s")
        .min(0.0)
        .describe("Time constant of the first-order low-pass on u_c = −f̂_a; 0 = off (SPEC §4)"),
    FIXED
        .named("filter_omega", vr::FILTER_OMEGA)
        .start_num(15.0)
        .unit("rad/s")
        .min(0.0)
        .describe("Natural frequency of the second-order command filter on every reference (SPEC §6)"),
    FIXED
        .named("filter_zeta", vr::FILTER_ZETA)
        .start_num(1.0)
        .min(0.0)
        .describe("Damping ratio of the command filter (must be > 0)"),
];

const BLOCKS: &[&[Variable]] = &[
    &TIME, &Y, &REF, &OMEGA_CMD, &U, &FA_HAT, &FS_HAT, &X_HAT, &DELTA, &RHO_BAR, &ATT_CMD, &X_REF,
    &SWITCHES, &PHYSICAL, &TUNABLES,
];

/// Number of variables.
pub const LEN: usize = total_len(BLOCKS);

/// The table, sorted by value reference.
pub static VARIABLES: [Variable; LEN] = concat(BLOCKS);

/// Value references of the measured inputs, for tests and hosts.
pub const Y_VRS: [u32; 12] = vr_range(vr::Y);
