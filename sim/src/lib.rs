//! The native closed loop of the paper's study.
//!
//! - [`scenario`]: the scenarios of SPEC §8;
//! - [`simulate`]: plant and controller linked directly, in the order of SPEC §9 — the reference
//!   every FMU co-simulation is compared with;
//! - [`trace`]: the samples of a run; [`metrics`]: the metrics of SPEC §8 from a trace;
//! - [`fmu_names`]: a plant configuration and a sample under the FMUs' variable names.

pub mod fmu_names;
pub mod metrics;
pub mod scenario;
pub mod simulate;
mod staircase;
pub mod trace;

pub use metrics::{Metrics, compute as compute_metrics};
pub use scenario::Scenario;
pub use simulate::{SimConfig, SimError, simulate};
pub use trace::{Sample, Termination, Trace};
