//! Every way opening an FMU or naming its variables can go wrong is a distinct, readable
//! error.

mod common;

use common::{LAG_XML, Variant, lag_fmu, package, scratch, zip_entries};
use fmi2_import::{Causality, DescriptionError, Error, Expected, Fmu, Mismatch, VarType};

fn open_err(path: impl AsRef<std::path::Path>) -> Error {
    match Fmu::open(path) {
        Ok(fmu) => panic!("expected an error, opened {fmu:?}"),
        Err(e) => e,
    }
}

#[test]
fn missing_file_is_an_io_error_naming_it() {
    let path = scratch().join("does_not_exist.fmu");
    let err = open_err(&path);
    assert!(
        matches!(&err, Error::Io { path: p, source } if p == &path
            && source.kind() == std::io::ErrorKind::NotFound),
        "{err:?}"
    );
    assert!(err.to_string().contains("does_not_exist.fmu"), "{err}");
}

#[test]
fn truncated_archive_is_a_zip_error() {
    let bytes = std::fs::read(lag_fmu()).unwrap();
    let path = scratch().join("truncated.fmu");
    std::fs::write(&path, &bytes[..bytes.len() / 2]).unwrap();
    let err = open_err(&path);
    assert!(
        matches!(&err, Error::Zip { path: p, .. } if p == &path),
        "{err:?}"
    );
    assert!(
        err.to_string().contains("is not a valid zip archive"),
        "{err}"
    );
}

#[test]
fn a_file_that_is_no_zip_at_all_is_a_zip_error() {
    let path = scratch().join("text.fmu");
    std::fs::write(&path, "this is not an FMU\n").unwrap();
    assert!(matches!(open_err(&path), Error::Zip { .. }));
}

#[test]
fn corrupted_entry_data_is_a_zip_error() {
    // Flip bytes inside the compressed binary: the central directory is intact, the CRC
    // (or the inflater) catches it while unpacking.
    let mut bytes = std::fs::read(lag_fmu()).unwrap();
    let middle = bytes.len() / 2;
    for b in &mut bytes[middle..middle + 64] {
        *b ^= 0x5a;
    }
    let path = scratch().join("corrupted.fmu");
    std::fs::write(&path, &bytes).unwrap();
    let err = open_err(&path);
    assert!(matches!(err, Error::Zip { .. }), "{err:?}");
}

#[test]
fn missing_model_description_is_named() {
    let err = open_err(package("no_md", None, Some(Variant::Full)));
    assert!(
        matches!(err, Error::MissingModelDescription { .. }),
        "{err:?}"
    );
    assert!(err.to_string().contains("no modelDescription.xml"), "{err}");
}

#[test]
fn malformed_model_description_gives_file_and_line() {
    let broken = LAG_XML.replace("</ModelVariables>", "</ModelVariable>");
    let err = open_err(package("malformed", Some(&broken), Some(Variant::Full)));
    let Error::Description { file, source } = &err else {
        panic!("{err:?}")
    };
    assert!(
        file.ends_with("malformed.fmu/modelDescription.xml"),
        "{file}"
    );
    let DescriptionError::Xml { line, .. } = &**source else {
        panic!("{source:?}")
    };
    let expected = LAG_XML
        .lines()
        .position(|l| l.contains("</ModelVariables>"))
        .unwrap()
        + 1;
    assert_eq!(*line, expected, "{err}");
}

#[test]
fn wrong_fmi_version_is_rejected() {
    let xml = LAG_XML.replace(r#"fmiVersion="2.0""#, r#"fmiVersion="1.0""#);
    let err = open_err(package("fmi1", Some(&xml), Some(Variant::Full)));
    let Error::Description { source, .. } = &err else {
        panic!("{err:?}")
    };
    assert!(
        matches!(&**source, DescriptionError::UnsupportedVersion { found, line: 2, .. } if found == "1.0"),
        "{err:?}"
    );
    assert!(err.to_string().contains("fmiVersion=\"1.0\""), "{err}");
}

#[test]
fn missing_attribute_and_bad_value_name_element_and_attribute() {
    let xml = LAG_XML.replace(r#"name="k" valueReference="3""#, r#"name="k""#);
    let err = open_err(package("no_vr", Some(&xml), Some(Variant::Full)));
    let text = err.to_string();
    assert!(
        text.contains("<ScalarVariable name=\"k\"> lacks the required attribute `valueReference`"),
        "{text}"
    );

    let xml = LAG_XML.replace(
        r#"causality="input" variability="continuous""#,
        r#"causality="sideways" variability="continuous""#,
    );
    let err = open_err(package("bad_causality", Some(&xml), Some(Variant::Full)));
    let text = err.to_string();
    assert!(
        text.contains("attribute `causality`=\"sideways\""),
        "{text}"
    );
    assert!(
        text.contains("\"input\""),
        "lists the allowed values: {text}"
    );
}

#[test]
fn fmu_without_co_simulation_is_rejected() {
    let start = LAG_XML.find("<CoSimulation").unwrap();
    let end = LAG_XML.find("<UnitDefinitions>").unwrap();
    let me_only = format!(
        "{}<ModelExchange modelIdentifier=\"lag\"/>\n  {}",
        &LAG_XML[..start],
        &LAG_XML[end..]
    );
    let err = open_err(package("me_only", Some(&me_only), Some(Variant::Full)));
    let Error::Description { source, .. } = &err else {
        panic!("{err:?}")
    };
    assert!(
        matches!(&**source, DescriptionError::NoCoSimulation { model_name, .. } if model_name == "lag"),
        "{err:?}"
    );
}

#[test]
fn missing_binary_names_the_expected_entry() {
    let err = open_err(package("no_binary", Some(LAG_XML), None));
    let Error::MissingBinary {
        entry,
        model_identifier,
        ..
    } = &err
    else {
        panic!("{err:?}")
    };
    assert_eq!(entry, &format!("binaries/{}/lag.so", fmi2_import::PLATFORM));
    assert_eq!(model_identifier, "lag");
}

#[test]
fn binary_that_is_not_a_shared_object_fails_to_load() {
    let path = scratch().join("garbage_binary.fmu");
    let entry = format!("binaries/{}/lag.so", fmi2_import::PLATFORM);
    zip_entries(
        &path,
        &[
            ("modelDescription.xml", LAG_XML.as_bytes()),
            (entry.as_str(), b"not an ELF file"),
        ],
    );
    let err = open_err(&path);
    assert!(matches!(err, Error::LoadLibrary { .. }), "{err:?}");
}

#[test]
fn missing_required_symbol_is_named() {
    let err = open_err(package(
        "no_do_step",
        Some(LAG_XML),
        Some(Variant::NoDoStep),
    ));
    assert!(
        matches!(
            err,
            Error::MissingSymbol {
                symbol: "fmi2DoStep",
                reason: None,
                ..
            }
        ),
        "{err:?}"
    );
    assert!(err.to_string().contains("does not export `fmi2DoStep`"));
}

#[test]
fn optional_symbol_missing_although_claimed_is_named_with_the_flag() {
    let err = open_err(package(
        "claims_states",
        Some(LAG_XML),
        Some(Variant::NoFmuState),
    ));
    assert!(
        matches!(
            err,
            Error::MissingSymbol {
                symbol: "fmi2GetFMUstate",
                reason: Some(_),
                ..
            }
        ),
        "{err:?}"
    );
    assert!(
        err.to_string()
            .contains("declares canGetAndSetFMUstate=\"true\""),
        "{err}"
    );
}

#[test]
fn entry_escaping_the_directory_is_refused() {
    let path = scratch().join("zip_slip.fmu");
    zip_entries(
        &path,
        &[
            ("modelDescription.xml", LAG_XML.as_bytes()),
            ("../../escaped.txt", b"nope"),
        ],
    );
    let err = open_err(&path);
    assert!(
        err.to_string().contains("outside the FMU's directory"),
        "{err}"
    );
}

#[test]
fn unknown_variable_name_is_an_error_with_suggestions() {
    let fmu = Fmu::open(lag_fmu()).unwrap();
    let err = fmu.vr("x_0").unwrap_err();
    assert!(
        matches!(&err, Error::UnknownVariable { name, model, suggestions }
            if name == "x_0" && model == "lag" && suggestions.contains(&"x0".to_owned())),
        "{err:?}"
    );
    assert_eq!(
        err.to_string(),
        "model `lag` has no variable `x_0` (did you mean `x0`?)"
    );
    let err = fmu.description().vr_real("steps").unwrap_err();
    assert_eq!(
        err.to_string(),
        "variable `steps` of model `lag` is Integer, not Real"
    );
}

#[test]
fn connection_check_reports_every_mismatch_at_once() {
    let fmu = Fmu::open(lag_fmu()).unwrap();
    fmu.check_connections(&[
        Expected::real_input("u"),
        Expected::real_output("y"),
        Expected::new("steps", VarType::Integer, Causality::Output),
        Expected::new("hold", VarType::Boolean, Causality::Input),
    ])
    .unwrap();

    let err = fmu
        .check_connections(&[
            Expected::real_input("u"),
            Expected::real_input("y"), // causality
            Expected::new("steps", VarType::Real, Causality::Output), // type
            Expected::new("hold", VarType::Integer, Causality::Parameter), // both
            Expected::real_output("Omega[1]"), // unknown
        ])
        .unwrap_err();
    let Error::Connections { model, mismatches } = &err else {
        panic!("{err:?}")
    };
    assert_eq!(model, "lag");
    assert_eq!(
        mismatches,
        &[
            Mismatch::Causality {
                name: "y".into(),
                expected: Causality::Input,
                found: Causality::Output
            },
            Mismatch::Type {
                name: "steps".into(),
                expected: VarType::Real,
                found: VarType::Integer
            },
            Mismatch::Type {
                name: "hold".into(),
                expected: VarType::Integer,
                found: VarType::Boolean
            },
            Mismatch::Causality {
                name: "hold".into(),
                expected: Causality::Parameter,
                found: Causality::Input
            },
            Mismatch::Unknown {
                name: "Omega[1]".into(),
                suggestions: vec![]
            },
        ]
    );
    let text = err.to_string();
    assert!(
        text.contains("`y`: expected causality input, declared output"),
        "{text}"
    );
    assert!(text.contains("`Omega[1]`: no such variable"), "{text}");
}
