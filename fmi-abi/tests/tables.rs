//! The tables name exactly the header's functions and resolve from real binaries: our FMUs
//! export every one, the FMI 2.0-only fixture none of FMI 3.0.

use std::collections::BTreeSet;

use fmi_abi::{AsDeclared, Complete, MissingSymbol, fmi2, fmi3};
use libloading::Library;

fn names(required: &[&'static str], optional: &[&'static str]) -> BTreeSet<&'static str> {
    let all: BTreeSet<_> = required.iter().chain(optional).copied().collect();
    assert_eq!(
        all.len(),
        required.len() + optional.len(),
        "a name is listed twice"
    );
    all
}

#[test]
fn the_fmi2_table_names_every_function_the_export_layer_defines() {
    let table = names(
        fmi2::Functions::<Complete>::REQUIRED,
        fmi2::Functions::<Complete>::OPTIONAL,
    );
    let exported: BTreeSet<_> = ::fmi2::export::EXPORTED_FUNCTIONS.into_iter().collect();
    assert_eq!(table, exported);
}

#[test]
fn the_fmi3_table_names_every_function_of_the_header() {
    let table = names(
        fmi3::Functions::<Complete>::REQUIRED,
        fmi3::Functions::<Complete>::OPTIONAL,
    );
    let exported: BTreeSet<_> = ::fmi3::export::EXPORTED_FUNCTIONS.into_iter().collect();
    assert_eq!(table.len(), 75);
    assert_eq!(table, exported);
}

fn load(package: &str, library: &str) -> Library {
    let path = fmu_tests::cdylib(package, library);
    // SAFETY: our own FMU binaries; loading runs only Rust's runtime initialisers.
    unsafe { Library::new(&path) }.unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

#[test]
fn both_tables_resolve_completely_from_an_fmu_binary() {
    let lib = load("fmu-plant", "liboctorotor_plant.so");
    // SAFETY: the plant exports the FMI 2.0 and FMI 3.0 functions with the standard's signatures.
    let two = unsafe { fmi2::Functions::<Complete>::resolve(&lib) }.expect("FMI 2.0 table");
    let three = unsafe { fmi3::Functions::<Complete>::resolve(&lib) }.expect("FMI 3.0 table");
    // SAFETY: both return static NUL-terminated strings.
    let (v2, v3) = unsafe {
        (
            std::ffi::CStr::from_ptr((two.get_version)()),
            std::ffi::CStr::from_ptr((three.get_version)()),
        )
    };
    assert_eq!(v2.to_str(), Ok("2.0"));
    assert_eq!(v3.to_str(), Ok("3.0"));
}

#[test]
fn a_binary_without_the_functions_names_the_first_missing_one() {
    let lib = load("fmi2_fixture", "libfmi2_fixture.so");
    // SAFETY: only looks symbols up; nothing is called.
    let fmi3_table = unsafe { fmi3::Functions::<AsDeclared>::resolve(&lib) };
    assert_eq!(
        fmi3_table.err(),
        Some(MissingSymbol {
            symbol: "fmi3GetVersion"
        })
    );
    // SAFETY: as above; the fixture is an FMI 2.0 binary.
    assert!(unsafe { fmi2::Functions::<Complete>::resolve(&lib) }.is_ok());
}
