//! The controllers of the paper, as plain Rust (no FMI).
//!
//! - [`controller`]: the sampled controller in the order of SPEC §9, for every controller code;
//! - [`observer`]: the fault-estimation observers, designs A (augmented) and B (partitioned);
//! - [`inner`]: the inner-loop design model of SPEC §3;
//! - [`command_filter`], [`reference`]: the references the loops track;
//! - [`tunables`]: controller codes and tunable scalars;
//! - [`gains`]: the gains file of SPEC §5 (written by `synth design`).

pub mod command_filter;
pub mod controller;
pub mod gains;
pub mod inner;
pub mod observer;
pub mod reference;
pub mod tunables;

pub use controller::{
    Controller, ControllerConfig, ControllerError, ControllerInputs, ControllerOutputs,
};
pub use gains::{Gains, GainsError, ObserverDesign};
pub use tunables::{ControllerKind, Tunables, Variant};
