//! # octoftc — the paper's study through the FMUs
//!
//! The `octoftc` binary is an FMI 2.0 and FMI 3.0 Co-Simulation master for the plant FMU
//! (`octorotor_plant.fmu`) and the controller FMU (`octorotor_ftc.fmu`): it loads them through
//! the C ABI (`fmi2_import` or `fmi3_import`, as each archive's `fmiVersion` says: unzip,
//! `dlopen`), connects them as `sim::fmu_names::CONNECTIONS`
//! declares and steps them in the Gauss–Seidel order of SPEC §9. Modules, one job each:
//!
//! - [`spec`]: what a run is (scenario, controller, faults, overrides, grid) and its FMU
//!   parameter values;
//! - [`fmus`]: one FMU of either standard, seen under the FMI 2.0 names;
//! - [`master`]: the FMUs, the connections and the stepping loop → a `sim::Trace`;
//! - [`evaluate`]: a run scored with `sim::metrics` (the native loop's metrics code), streamed;
//! - [`interrupt`]: Ctrl-C and SIGTERM as an orderly stop (no partial output);
//! - [`output`]: the all-or-nothing output directory, `trace.csv`, `metrics.json`;
//! - [`plots`]: figures as data, rendered with plotters (PNG and SVG); [`figures`]: the paper's
//!   Figures 3–9 and the sweep summary;
//! - [`report`]: `report.md` and the paper's claims checked against the runs; [`paper`]: the
//!   `paper` command;
//! - [`quantiles`]: exact order statistics of a stream in bounded memory (the sweep summary);
//! - [`params`]: sweep parameter names, checked against the FMUs' model descriptions;
//!   [`sweep`]: grid and Monte-Carlo sweeps, shards and `merge`;
//! - [`system_fmus`]: the generated FMUs of a system file (`octoftc fmus`); [`system_run`]:
//!   their closed loop (`octoftc run --system`); [`system_report`]: its trace, metrics, figures.

pub mod evaluate;
pub mod figures;
pub mod fmus;
pub mod interrupt;
pub mod master;
pub mod output;
pub mod paper;
pub mod params;
pub mod plots;
pub mod quantiles;
pub mod report;
pub mod spec;
pub mod sweep;
pub mod system_fmus;
pub mod system_report;
pub mod system_run;
pub mod system_sweep;

pub use master::ClosedLoopFmus;
pub use spec::{ControllerChoice, RunSpec, Value};
