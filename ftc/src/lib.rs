//! The controllers of the paper, as plain Rust (no FMI).
//!
//! - [`controller`]: the sampled controller in the order of SPEC §9, for every controller code;
//! - [`observer`]: the fault-estimation observers, designs A (augmented) and B (partitioned);
//! - [`inner`]: the inner-loop design model of SPEC §3;
//! - [`command_filter`], [`reference`]: the references the loops track;
//! - [`tunables`]: controller codes and tunable scalars;
//! - [`gains`]: the gains file of SPEC §5 (written by `synth design`);
//! - [`fixed_gains`]: the gains in fixed-size form, what [`ControllerCore`] runs on.
//!
//! With the default `std` feature off the crate is `no_std` and allocates nothing (the
//! flight-controller core, `ftc-fc`): [`ControllerCore`] from [`FixedGains`], f64 math from the
//! `libm` crate. The gains file, [`Controller`] (which keeps its gains file, warnings and
//! snapshots) and the observer's error-dynamics matrix need `std`.

#![cfg_attr(not(feature = "std"), no_std)]

pub mod command_filter;
pub mod controller;
pub mod fixed_gains;
pub mod gains;
pub mod inner;
pub mod observer;
pub mod reference;
pub mod tunables;

#[cfg(feature = "std")]
pub use controller::{Controller, ControllerConfig};
pub use controller::{ControllerCore, ControllerError, ControllerInputs, ControllerOutputs};
pub use fixed_gains::{FixedGains, FixedObserverGains};
pub use gains::ObserverDesign;
#[cfg(feature = "std")]
pub use gains::{Gains, GainsError};
pub use tunables::{ControllerKind, Tunables, Variant};
