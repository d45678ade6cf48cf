//! The plant FMU's variable table (issue 3, item 4; SPEC §2).
//!
//! Value references are `100 · group + index`: `y[3]` is vr 202, `loe[1]` is vr 3000, so a
//! value reference says which signal it is, and a vector's elements are consecutive. Names are
//! the parameter names of SPEC §2 and of `octorotor::FaultConfig` (1-based).

use fmi_core::blocks::{block, concat, total_len, with_units};
use fmi_core::{Variable, indexed_names};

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
    pub const X0: u32 = 2200;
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

/// `[prefix + label + suffix]` for each label.
macro_rules! labels {
    ($pre:literal, $post:literal; $($label:literal)+) => {
        [$(concat!($pre, $label, $post)),+]
    };
}

/// One description per state / measured channel, in the order x y z φ θ ψ ẋ ẏ ż p q r.
macro_rules! per_state {
    ($pre:literal, $post:literal) => {
        labels!($pre, $post; "x position" "y position" "altitude z" "roll angle φ"
            "pitch angle θ" "yaw angle ψ" "velocity ẋ" "velocity ẏ" "vertical velocity ż"
            "roll rate p" "pitch rate q" "yaw rate r")
    };
}

/// One description per inner-loop input channel (u_z, τφ, τθ, τψ).
macro_rules! per_channel {
    ($pre:literal, $post:literal) => {
        labels!($pre, $post; "u_z = τz/m − g" "the roll torque τφ" "the pitch torque τθ"
            "the yaw torque τψ")
    };
}

macro_rules! per_rotor {
    ($pre:literal, $post:literal) => {
        labels!($pre, $post; "1" "2" "3" "4" "5" "6" "7" "8")
    };
}

macro_rules! per_axis {
    ($pre:literal, $post:literal) => {
        labels!($pre, $post; "x" "y" "z")
    };
}

/// Units of the state and of each measured channel.
const STATE_UNITS: [&str; 12] = [
    "m", "m", "m", "rad", "rad", "rad", "m/s", "m/s", "m/s", "rad/s", "rad/s", "rad/s",
];
/// Units of a drift rate on each measured channel (channel unit per second).
const DRIFT_UNITS: [&str; 12] = [
    "m/s", "m/s", "m/s", "rad/s", "rad/s", "rad/s", "m/s2", "m/s2", "m/s2", "rad/s2", "rad/s2",
    "rad/s2",
];
/// Units of u_p = [u_z, τφ, τθ, τψ].
const INPUT_UNITS: [&str; 4] = ["m/s2", "N.m", "N.m", "N.m"];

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

/// The physical constants (SPEC §2; the paper's Table 2 is empty, these are the stand-ins of
/// docs/deviations.md D1).
const PHYSICAL: [Variable; 12] = [
    FIXED
        .named("m", vr::M)
        .start_num(1.64)
        .unit("kg")
        .min(0.0)
        .describe("Mass (must be > 0)"),
    FIXED
        .named("g", vr::G)
        .start_num(9.81)
        .unit("m/s2")
        .min(0.0)
        .describe("Gravitational acceleration (must be > 0)"),
    FIXED
        .named("Ixx", vr::IXX)
        .start_num(0.044)
        .unit("kg.m2")
        .min(0.0)
        .nominal(0.044)
        .describe("Roll moment of inertia (must be > 0)"),
    FIXED
        .named("Iyy", vr::IYY)
        .start_num(0.044)
        .unit("kg.m2")
        .min(0.0)
        .nominal(0.044)
        .describe("Pitch moment of inertia (must be > 0)"),
    FIXED
        .named("Izz", vr::IZZ)
        .start_num(0.088)
        .unit("kg.m2")
        .min(0.0)
        .nominal(0.088)
        .describe("Yaw moment of inertia (must be > 0)"),
    FIXED
        .named("Jr", vr::JR)
        .start_num(9e-5)
        .unit("kg.m2")
        .min(0.0)
        .nominal(9e-5)
        .describe("Rotor moment of inertia of the gyroscopic term; 0 switches it off"),
    FIXED
        .named("b", vr::B)
        .start_num(1e-5)
        .unit("N.s2")
        .min(0.0)
        .nominal(1e-5)
        .describe("Thrust coefficient: a rotor's thrust is b Ω² (must be > 0)"),
    FIXED
        .named("d", vr::D)
        .start_num(3e-7)
        .unit("N.m.s2")
        .min(0.0)
        .nominal(3e-7)
        .describe("Drag coefficient: a rotor's yaw torque is d Ω² (must be > 0)"),
    FIXED
        .named("l", vr::L)
        .start_num(0.4)
        .unit("m")
        .min(0.0)
        .describe("Arm length (must be > 0)"),
    FIXED
        .named("Omega_max", vr::OMEGA_MAX)
        .start_num(800.0)
        .unit("rad/s")
        .min(0.0)
        .nominal(800.0)
        .describe("Largest rotor speed; commands are clamped to [0, Omega_max]; must exceed the hover speed √(m g / (8 b))"),
    FIXED
        .named("tau_motor", vr::TAU_MOTOR)
        .unit("s")
        .min(0.0)
        .describe("Time constant of the first-order motor lag; 0 = ideal motor, as in the paper"),
    Variable::integer("geometry", vr::GEOMETRY)
        .parameter(0.0)
        .min(0.0)
        .max(2.0)
        .describe("Rotor map: 0 = B_Ω exactly as printed in (49) (default), 1 = the true 45° star, 2 = coaxial X8 (four arms, upper and lower rotor of opposite spin)"),
];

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
