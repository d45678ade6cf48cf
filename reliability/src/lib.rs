//! # reliability — how hard are the FMUs to break?
//!
//! The reliability campaign of `docs/reliability.md`: the two FMU binaries are driven as a
//! master we do not control would drive them, through their FMI 2.0 and FMI 3.0 C ABIs only
//! (`dlopen`, never by linking the FMU crates).
//!
//! - [`abi`]: every exported function of one binary, resolved with libloading;
//! - [`log`]: the C-variadic logger (`csrc/logger.c`) and the per-instance message sink;
//! - [`binaries`]: which `.so` files are loaded (the fresh debug cdylibs, or the files named
//!   by `OCTOFTC_PLANT_SO` / `OCTOFTC_FTC_SO`, e.g. an AddressSanitizer build), and for the
//!   generated FMUs of a system file (`LIPSYS_PLANT_SO` / `LIPSYS_FTC_SO`) their resources;
//! - [`closed_loop`]: the plant and the controller connected as SPEC §9 steps them (the
//!   dead-rotor cases, the threads test, the soak), every step folded into a digest;
//! - [`face`]: each standard's C ABI as the plain master [`slave`] drives it, one trait for
//!   both (the slave has no per-standard code);
//! - [`fmu`]: a loaded binary and its modelDescription.xml;
//! - [`fuzz`]: the call-sequence fuzzer — programs decoded from bytes, an oracle written from
//!   `docs/fmi.md`, and the executor that checks it after every call.

pub mod abi;
pub mod binaries;
pub mod closed_loop;
pub mod face;
pub mod fmu;
pub mod fuzz;
pub mod log;
pub mod slave;
