//! The panic handler of the static library (`panic-never`), and a deliberate panic path to
//! show that the handler catches one.
//!
//! A `no_std` static library needs a panic handler. This one calls a function nothing defines:
//! when no panic path is left after optimisation the handler is never referenced and the
//! linker drops it (`--gc-sections`); when one is left, linking the C example fails with an
//! undefined reference to `octoftc_panic_path_is_linked`. So a firmware that links is a
//! firmware with no panic path (docs/flight-controller.md). Rust firmware that depends on this
//! crate as an rlib brings its own handler and does not turn the feature on.

#[cfg(all(feature = "panic-never", not(test)))]
#[panic_handler]
fn panic(_: &core::panic::PanicInfo<'_>) -> ! {
    unsafe extern "C" {
        /// Defined nowhere, on purpose.
        fn octoftc_panic_path_is_linked() -> !;
    }
    // SAFETY: never runs: the link fails first.
    unsafe { octoftc_panic_path_is_linked() }
}

/// A panic path the optimiser cannot remove (the index comes from the caller): the control
/// experiment, a link that keeps it (`-Wl,--undefined=octoftc_panic_probe`) must fail. No
/// firmware can call it: a program that references it does not link. Not in the C header.
#[unsafe(no_mangle)]
pub extern "C" fn octoftc_panic_probe(index: usize) -> f64 {
    let values = [1.0, 2.0, 3.0];
    values[index]
}
