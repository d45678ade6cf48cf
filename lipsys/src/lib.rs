//! # lipsys — your own Lipschitz system, in the paper's form
//!
//! The paper's method is stated for a general Lipschitz nonlinear system (its (1)–(3)); this
//! crate is that system as data, with everything that runs it and nothing of FMI or of the LMIs:
//!
//! - [`system`]: the system file (TOML) — states, inputs, A, B, f, M, clean and faulty sensors,
//!   actuator fault channels, the Lipschitz box, design options — validated with errors that name
//!   the key and the value, and its hash;
//! - [`expr`], [`program`], [`interval`]: the expressions of f parsed (by `evalexpr`), folded
//!   into one hash-consed graph, differentiated symbolically, compiled once to a flat program
//!   (one instruction per node, no allocation per evaluation), and bounded by interval
//!   arithmetic;
//! - [`lipschitz`]: γ given-and-checked (sampled) or an upper bound by interval arithmetic;
//! - [`gains`]: the general gains file (names the system file and its hash; validated with
//!   named fields; written atomically);
//! - [`partition`]: where SPEC §4's design B applies (a block of states dead-reckoned from the
//!   clean sensors), checked exactly;
//! - [`plant`], [`controller`]: the sampled plant with additive actuator and sensor faults and
//!   the sampled FTC controller (observer of design A's or design B's structure + SPEC §6's
//!   control law), in
//!   SPEC §9's sampling convention, for any dimensions, allocation-free per step.
//!
//! `synth` designs the gains (`synth design --system FILE`); the generic FMUs of issue 21 run
//! [`plant::Plant`] and [`controller::Controller`].

pub mod closed_loop;
pub mod controller;
pub mod equilibrium;
pub mod expr;
pub mod files;
pub mod gains;
pub mod interval;
pub mod linalg;
pub mod lipschitz;
pub mod partition;
pub mod plant;
pub mod program;
pub mod rk4;
pub mod sparse;
pub mod system;
pub mod toml_read;

pub use system::{System, SystemError};
