//! Compiles the C-variadic logger (`csrc/logger.c`): FMI 2.0's logger callback is a C variadic
//! function, which stable Rust cannot define.
fn main() {
    println!("cargo::rerun-if-changed=csrc/logger.c");
    cc::Build::new()
        .file("csrc/logger.c")
        .warnings(true)
        .extra_warnings(true)
        .compile("reliability_logger");
}
