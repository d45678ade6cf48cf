//! The closed loop of one run: on the host `fc-loop RUN TRACE` (the host twin), on QEMU's
//! mps2-an500 the firmware, which reads `run.bin` and writes `trace.bin` in QEMU's working
//! directory over semihosting.

#![cfg_attr(target_os = "none", no_std)]
#![cfg_attr(target_os = "none", no_main)]

#[cfg(target_os = "none")]
mod firmware;
#[cfg(not(target_os = "none"))]
mod host;

#[cfg(not(target_os = "none"))]
fn main() {
    if let Err(e) = host::main() {
        eprintln!("fc-loop: {e}");
        std::process::exit(1);
    }
}
