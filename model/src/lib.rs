//! The octorotor plant of the paper, §IV, equations (44)–(49), as a plain Rust library.
//!
//! It knows nothing of FMI: the plant FMU and the native closed loop both drive [`Plant`].
//! Deviations from the paper and the choices it leaves open are listed in `docs/deviations.md`;
//! SPEC §2 is the specification.
//!
//! Module map:
//! - [`params`]: physical parameters, their defaults (stand-ins for the paper's missing Table 2),
//!   validation, the TOML plant file (any subset of the plant FMU's parameter names) and the parameter hash that ties a gains file to a plant;
//! - [`geometry`]: the rotor map B_Ω of (49) (as printed, or the true 45° star), Ω_d of (45) and the
//!   pseudo-inverse allocation with clamping;
//! - [`dynamics`]: the 12-state right-hand side of (44);
//! - [`faults`]: actuator, rotor, sensor faults, noise, wind and gusts, each with its own onset;
//! - [`rk4`]: the fixed-step integrator and the substep rule `ceil(h/dt_max)`;
//! - [`plant`]: the plant as a sampled system (inputs held over a step, outputs at the grid);
//! - [`authority`]: the available-control-authority index of a (possibly damaged) rotor set;
//! - [`snapshot`]: a pointer-free byte format for saving and restoring states;
//! - [`names`]: nearest-name suggestions for unknown parameter names;
//! - [`time`]: the one tolerance used to compare times;
//! - [`float`]: f64 helpers that link no panic path.
//!
//! With the default `std` feature off the crate is `no_std` and allocates nothing (the plant on a
//! flight controller's emulator, docs/flight-controller.md): plant files, snapshots, owned error
//! text and the authority index need `std`, and f64 math comes from the `libm` crate.

#![cfg_attr(not(feature = "std"), no_std)]

#[cfg(feature = "std")]
pub mod authority;
pub mod dynamics;
pub mod faults;
pub mod float;
pub mod geometry;
#[cfg(feature = "std")]
pub mod names;
pub mod params;
pub mod plant;
pub mod rk4;
pub mod snapshot;
pub mod splitmix;
pub mod time;

pub use faults::FaultConfig;
pub use geometry::{Geometry, RotorMap};
pub use params::{ParamError, PlantParams};
pub use plant::{Plant, PlantOutputs};

/// Number of rotors.
pub const ROTORS: usize = 8;
/// Number of plant states `[x, y, z, φ, θ, ψ, ẋ, ẏ, ż, p, q, r]`.
pub const STATES: usize = 12;
