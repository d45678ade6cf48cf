//! # fmi_abi — the FMI C ABI from the master's side
//!
//! The one home of the FMI 2.0 and FMI 3.0 function tables for everything in the workspace
//! that *calls* an FMU binary: the importers (`fmi2_import`, `fmi3_import`), the reliability
//! harness and the fixture's tests. The export layers (`fmi2`, `fmi3`) mirror the headers from
//! the FMU's side and keep their own types, because the two sides trust different things:
//!
//! - every status and enumeration an FMU *returns* or writes is read as `c_int` (never as a Rust
//!   enum), so an out-of-range value is a value to report, not undefined behaviour;
//! - every `fmi3Boolean` is a `u8`, so any byte an FMU writes is safe to read.
//!
//! A table is declared once per standard ([`fmi2::Functions`], [`fmi3::Functions`]) and comes in
//! two [`Presence`]s: [`Complete`] (every function of the header must be exported; the fields are
//! plain function pointers: what a harness that tests *our* binaries wants) and [`AsDeclared`]
//! (the functions every Co-Simulation FMU must export are plain, the others `Option`: what an
//! importer of anyone's FMU wants, checking capability flags against what is there).

pub mod fmi2;
pub mod fmi3;
mod table;

pub use table::{AsDeclared, Complete, MissingSymbol, Presence};
