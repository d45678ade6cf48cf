//! libFuzzer target: as `call_sequence`, through the FMI 3.0 ABI of the same two binaries
//! (`fmi3*` symbols), with the FMI 3.0 oracle (`reliability::fuzz::oracle`, `Std::Fmi3`).
#![no_main]

use libfuzzer_sys::fuzz_target;
use reliability::fuzz::{Options, run_bytes};

fuzz_target!(|data: &[u8]| {
    run_bytes(data, &Options::fmi3());
});
