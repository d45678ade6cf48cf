//! The importer on the packaged FMI 3.0 octorotor FMUs (built by `cargo xtask fmus` when not
//! given, as every FMU test finds them), and its error paths on archives made from them.

use std::io::{Read, Write};
use std::path::{Path, PathBuf};
use std::process::Command;

use fmi3_import::{Error, Fmu, InstanceOptions, Status, VarType};

fn plant_path() -> PathBuf {
    fmu_tests::packaged_fmi3_fmus().plant.clone()
}

/// A copy of the plant archive at `dir/name` with `edit` applied to each (entry, bytes): None
/// drops the entry.
fn repacked(dir: &Path, name: &str, edit: impl Fn(&str, Vec<u8>) -> Option<Vec<u8>>) -> PathBuf {
    let mut from = zip::ZipArchive::new(std::fs::File::open(plant_path()).unwrap()).unwrap();
    let path = dir.join(name);
    let mut to = zip::ZipWriter::new(std::fs::File::create(&path).unwrap());
    let options = zip::write::SimpleFileOptions::default().unix_permissions(0o755);
    for i in 0..from.len() {
        let mut entry = from.by_index(i).unwrap();
        if entry.is_dir() {
            continue;
        }
        let entry_name = String::from_utf8_lossy(entry.name_raw()).into_owned();
        let mut bytes = Vec::new();
        entry.read_to_end(&mut bytes).unwrap();
        if let Some(bytes) = edit(&entry_name, bytes) {
            to.start_file(entry_name, options).unwrap();
            to.write_all(&bytes).unwrap();
        }
    }
    to.finish().unwrap();
    path
}

fn initialized(fmu: &Fmu, name: &str) -> fmi3_import::Instance {
    let mut i = fmu.instantiate(name).unwrap();
    i.enter_initialization_mode(None, 0.0, Some(1.0)).unwrap();
    i.exit_initialization_mode().unwrap();
    i
}

#[test]
fn the_plant_opens_and_reads_a_whole_array_in_one_call() {
    let fmu = Fmu::open(plant_path()).unwrap();
    assert!(fmu.version().starts_with("3."));
    let d = fmu.description();
    assert_eq!(d.variable("y").unwrap().size(), 12);
    assert_eq!(d.variable("Omega").unwrap().size(), 8);
    assert!(d.co_simulation.can_get_and_set_fmu_state && !d.co_simulation.has_event_mode);
    let (y, x_true) = (
        fmu.vr("y", VarType::Float64).unwrap(),
        fmu.vr("x_true", VarType::Float64).unwrap(),
    );
    let mut plant = initialized(&fmu, "plant");
    let mut out = [f64::NAN; 24];
    plant.get_float64(&[y, x_true], &mut out).unwrap();
    assert!(out.iter().all(|v| v.is_finite()), "{out:?}");
    let step = plant.do_step(0.0, 1e-3).unwrap();
    assert!(!step.terminate_simulation && !step.early_return);
    assert_eq!(step.last_successful_time, 1e-3);
    plant.terminate().unwrap();
}

#[test]
fn a_wrong_value_count_is_an_error_from_the_fmu_with_its_reason() {
    let fmu = Fmu::open(plant_path()).unwrap();
    let y = fmu.vr("y", VarType::Float64).unwrap();
    let plant = initialized(&fmu, "plant");
    let mut short = [0.0; 11];
    let err = plant.get_float64(&[y], &mut short).unwrap_err();
    assert_eq!(err.status, Status::Error);
    assert_eq!(err.function, "fmi3GetFloat64");
    let text = err.to_string();
    assert!(text.contains("fmi3Error"), "{text}");
    assert!(!err.messages.is_empty(), "the FMU logs why: {text}");
    assert_eq!(fmu.description().value_count(&[y]).unwrap(), 12);
}

#[test]
fn a_wrong_instantiation_token_is_refused_with_the_fmus_message() {
    let fmu = Fmu::open(plant_path()).unwrap();
    let options = InstanceOptions {
        instantiation_token: Some("{00000000-0000-0000-0000-000000000000}".into()),
        ..InstanceOptions::default()
    };
    let err = fmu.instantiate_with("plant", &options).unwrap_err();
    let Error::Instantiate { messages, .. } = &err else {
        panic!("{err}")
    };
    assert!(!messages.is_empty(), "{err}");
    assert_eq!(fmu.live_instances(), 0);
}

#[test]
fn states_restore_and_round_trip_through_serialization() {
    let fmu = Fmu::open(plant_path()).unwrap();
    let x_true = fmu.vr("x_true", VarType::Float64).unwrap();
    let omega = fmu.vr("Omega", VarType::Float64).unwrap();
    let mut plant = initialized(&fmu, "plant");
    plant.set_float64(&[omega], &[460.0; 8]).unwrap();
    let saved = plant.get_fmu_state().unwrap();
    let bytes = plant.serialize_fmu_state(&saved).unwrap();
    let run = |p: &mut fmi3_import::Instance| {
        for k in 0..50 {
            p.do_step(k as f64 * 1e-3, 1e-3).unwrap();
        }
        let mut x = [0.0; 12];
        p.get_float64(&[x_true], &mut x).unwrap();
        x
    };
    let first = run(&mut plant);
    plant.set_fmu_state(&saved).unwrap();
    assert_eq!(run(&mut plant), first, "restored state replays bit for bit");
    let restored = plant.deserialize_fmu_state(&bytes).unwrap();
    plant.set_fmu_state(&restored).unwrap();
    assert_eq!(
        run(&mut plant),
        first,
        "deserialized state replays bit for bit"
    );
    plant.free_fmu_state(restored).unwrap();
    let mut other = initialized(&fmu, "other");
    assert!(matches!(
        other.set_fmu_state(&saved),
        Err(Error::ForeignState)
    ));
    plant.reset().unwrap();
}

#[test]
fn a_null_logger_is_legal_and_errors_still_map_to_statuses() {
    let fmu = Fmu::open(plant_path()).unwrap();
    let options = InstanceOptions {
        no_logger: true,
        ..InstanceOptions::default()
    };
    let plant = fmu.instantiate_with("quiet", &options).unwrap();
    let y = fmu.vr("y", VarType::Float64).unwrap();
    let err = plant.get_float64(&[y], &mut [0.0; 3]).unwrap_err();
    assert_eq!(err.status, Status::Error);
    assert!(err.messages.is_empty(), "nothing logged without a logger");
}

#[test]
fn malformed_xml_names_the_file_and_line() {
    let dir = tempfile::tempdir().unwrap();
    let bad = repacked(dir.path(), "bad.fmu", |name, bytes| {
        Some(if name == "modelDescription.xml" {
            String::from_utf8(bytes)
                .unwrap()
                .replacen("</ModelVariables>", "</ModelVariable>", 1)
                .into_bytes()
        } else {
            bytes
        })
    });
    let err = Fmu::open(&bad).unwrap_err();
    let text = err.to_string();
    assert!(matches!(err, Error::Description { .. }), "{text}");
    assert!(text.contains("bad.fmu/modelDescription.xml"), "{text}");
    assert!(text.contains("line"), "{text}");
}

#[test]
fn a_missing_binary_names_the_entry_and_what_the_archive_has() {
    let dir = tempfile::tempdir().unwrap();
    let host = format!("binaries/{}/", fmi3_import::PLATFORM);
    let stripped = repacked(dir.path(), "nobin.fmu", |name, bytes| {
        (!name.starts_with(&host)).then_some(bytes)
    });
    let err = Fmu::open(&stripped).unwrap_err();
    let text = err.to_string();
    assert!(matches!(err, Error::MissingBinary { .. }), "{text}");
    assert!(
        text.contains(&fmi3_import::binary_entry("octorotor_plant")),
        "{text}"
    );
}

#[test]
fn an_fmi2_description_is_refused_by_its_version_attribute() {
    let dir = tempfile::tempdir().unwrap();
    let old = repacked(dir.path(), "v2.fmu", |name, bytes| {
        Some(if name == "modelDescription.xml" {
            String::from_utf8(bytes)
                .unwrap()
                .replacen("fmiVersion=\"3.0\"", "fmiVersion=\"2.0\"", 1)
                .into_bytes()
        } else {
            bytes
        })
    });
    let text = Fmu::open(&old).unwrap_err().to_string();
    assert!(
        text.contains("fmiVersion") && text.contains("FMI 3.0"),
        "{text}"
    );
}

#[test]
fn a_binary_without_the_interface_names_the_missing_symbol() {
    let dir = tempfile::tempdir().unwrap();
    let c = dir.path().join("partial.c");
    std::fs::write(&c, "const char* fmi3GetVersion(void) { return \"3.0\"; }\n").unwrap();
    let so = dir.path().join("partial.so");
    let compiler = std::env::var("CC").unwrap_or_else(|_| "cc".to_owned());
    let status = Command::new(&compiler)
        .args(["-shared", "-fPIC", "-o"])
        .arg(&so)
        .arg(&c)
        .status()
        .unwrap_or_else(|e| panic!("cannot run the C compiler `{compiler}`: {e}"));
    assert!(status.success());
    let library = std::fs::read(&so).unwrap();
    let entry = fmi3_import::binary_entry("octorotor_plant");
    let partial = repacked(dir.path(), "partial.fmu", |name, bytes| {
        Some(if name == entry {
            library.clone()
        } else {
            bytes
        })
    });
    let err = Fmu::open(&partial).unwrap_err();
    let text = err.to_string();
    assert!(matches!(err, Error::MissingSymbol { .. }), "{text}");
    assert!(text.contains("fmi3"), "names the symbol: {text}");
}
