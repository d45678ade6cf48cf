//! The built FMU binary may only need what every Linux host has (issue 3: in particular no
//! BLAS). The shipped release binary is checked the same way by the pytest suite.

use std::path::PathBuf;
use std::process::Command;

/// `target/<profile>/liboctorotor_plant.so`, built for this test (`cargo test` does not build a
/// cdylib-only crate's library for its integration tests).
fn so_path() -> PathBuf {
    fmu_tests::cdylib("fmu-plant", "liboctorotor_plant.so")
}

#[test]
fn readelf_needed_is_only_libc_libm_libgcc_s_and_the_loader() {
    let so = so_path();
    let out = Command::new("readelf")
        .arg("-d")
        .arg(&so)
        .output()
        .expect("readelf must be installed (binutils)");
    assert!(out.status.success(), "readelf failed on {}", so.display());
    let text = String::from_utf8_lossy(&out.stdout);
    let needed: Vec<&str> = text
        .lines()
        .filter(|l| l.contains("(NEEDED)"))
        .filter_map(|l| l.split('[').nth(1)?.split(']').next())
        .collect();
    assert!(!needed.is_empty(), "no NEEDED entries parsed:\n{text}");
    let allowed = ["libc.so.", "libm.so.", "libgcc_s.so.", "ld-linux"];
    for lib in &needed {
        assert!(
            allowed.iter().any(|a| lib.starts_with(a)),
            "{} needs {lib}; allowed: {allowed:?}",
            so.display()
        );
    }
}
