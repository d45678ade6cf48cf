//! libFuzzer target: one program of FMI calls per input, run against both FMU binaries
//! (`OCTOFTC_PLANT_SO` / `OCTOFTC_FTC_SO`, normally their AddressSanitizer builds) with every
//! invariant of `reliability::fuzz::world` checked after every call. A violated invariant
//! panics, which libFuzzer reports as a crash with the input that caused it.
#![no_main]

use libfuzzer_sys::fuzz_target;
use reliability::fuzz::{Options, run_bytes};

fuzz_target!(|data: &[u8]| {
    run_bytes(data, &Options::default());
});
