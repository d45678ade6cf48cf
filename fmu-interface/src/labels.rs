//! The per-element descriptions and units both octorotor FMUs' tables are written with: one
//! list per kind of vector (the state, the inner-loop state, the input channels, the rotors),
//! in the order of `octorotor` and `ftc`.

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

/// The inner-loop state x_p = [z, φ, θ, ψ, ż, p, q, r].
macro_rules! per_inner_state {
    ($pre:literal, $post:literal) => {
        labels!($pre, $post; "altitude z" "roll angle φ" "pitch angle θ" "yaw angle ψ"
            "vertical velocity ż" "roll rate p" "pitch rate q" "yaw rate r")
    };
}

/// One description per inner-loop input channel u_p = [u_z, τφ, τθ, τψ].
macro_rules! per_channel {
    ($pre:literal, $post:literal) => {
        labels!($pre, $post; "u_z = τz/m − g" "the roll torque τφ" "the pitch torque τθ"
            "the yaw torque τψ")
    };
}

/// The four channels z, φ, θ, ψ of the sliding variable and of the sensor faults.
macro_rules! per_axis4 {
    ($pre:literal, $post:literal) => {
        labels!($pre, $post; "z" "φ" "θ" "ψ")
    };
}

macro_rules! per_rotor {
    ($pre:literal, $post:literal) => {
        labels!($pre, $post; "1" "2" "3" "4" "5" "6" "7" "8")
    };
}

/// The world axes x, y, z.
macro_rules! per_axis {
    ($pre:literal, $post:literal) => {
        labels!($pre, $post; "x" "y" "z")
    };
}

pub(crate) use {labels, per_axis, per_axis4, per_channel, per_inner_state, per_rotor, per_state};

/// Units of the state and of each measured channel.
pub(crate) const STATE_UNITS: [&str; 12] = [
    "m", "m", "m", "rad", "rad", "rad", "m/s", "m/s", "m/s", "rad/s", "rad/s", "rad/s",
];
/// Units of a drift rate on each measured channel (channel unit per second).
pub(crate) const DRIFT_UNITS: [&str; 12] = [
    "m/s", "m/s", "m/s", "rad/s", "rad/s", "rad/s", "m/s2", "m/s2", "m/s2", "rad/s2", "rad/s2",
    "rad/s2",
];
/// Units of the inner-loop state x_p.
pub(crate) const INNER_UNITS: [&str; 8] =
    ["m", "rad", "rad", "rad", "m/s", "rad/s", "rad/s", "rad/s"];
/// Units of u_p = [u_z, τφ, τθ, τψ].
pub(crate) const INPUT_UNITS: [&str; 4] = ["m/s2", "N.m", "N.m", "N.m"];
