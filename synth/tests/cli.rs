//! The `synth` binary end to end: its commands' JSON, verification of the committed gains and of
//! tampered copies, and bad input (named in the error, non-zero exit, no output file touched).

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use serde_json::Value;

fn synth(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_synth"))
        .args(args)
        .output()
        .expect("synth runs")
}

fn committed() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../ftc/gains/default.toml")
}

fn json(out: &Output) -> Value {
    assert!(
        out.status.success(),
        "exit {:?}\n{}",
        out.status,
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).expect("stdout is JSON")
}

fn stderr(out: &Output) -> String {
    String::from_utf8_lossy(&out.stderr).into_owned()
}

#[test]
fn every_command_has_help() {
    for cmd in ["design", "check-paper", "analyze", "verify"] {
        let out = synth(&[cmd, "--help"]);
        assert!(out.status.success(), "{cmd}");
        assert!(
            String::from_utf8_lossy(&out.stdout).contains("Usage"),
            "{cmd}"
        );
    }
}

#[test]
fn check_paper_reports_the_printed_lmis_infeasible_and_the_corrected_verified() {
    let doc = json(&synth(&["check-paper", "--json"]));
    assert!(doc["reading"].as_str().unwrap().contains("I₁₆"));
    let lmis = doc["lmis"].as_array().unwrap();
    for item in lmis {
        for key in ["name", "as_printed", "status", "verified", "reason"] {
            assert!(item.get(key).is_some(), "{key} missing in {item}");
        }
    }
    let find = |name: &str| {
        lmis.iter()
            .find(|i| i["name"] == name)
            .unwrap_or_else(|| panic!("{name} not listed"))
    };
    for name in [
        "(9) as printed",
        "(9) with (10) as printed",
        "(23) with (9) as printed",
        "(26) as printed",
    ] {
        let item = find(name);
        assert_eq!(item["as_printed"], true);
        assert_eq!(item["verified"], false, "{name}");
        assert_eq!(
            item["status"], "infeasible (Farkas certificate checked)",
            "{name}"
        );
        assert_eq!(item["certificate"]["checked"], true, "{name}");
        assert!(
            item["reason"]
                .as_str()
                .unwrap()
                .contains("Structural reason")
        );
    }
    assert!(
        find("(9) as printed")["reason"]
            .as_str()
            .unwrap()
            .contains("G₁ + I")
    );
    let corrected: Vec<&Value> = lmis.iter().filter(|i| i["as_printed"] == false).collect();
    assert_eq!(corrected.len(), 4);
    for item in corrected {
        assert_eq!(item["verified"], true, "{item}");
    }
}

#[test]
fn analyze_finds_design_a_s_zeros_at_the_origin_and_none_for_design_b() {
    let doc = json(&synth(&["analyze", "--json"]));
    let designs = doc["designs"].as_array().unwrap();
    assert_eq!(designs.len(), 2);
    let b = &designs[0];
    assert_eq!(b["design"], "partitioned");
    assert_eq!(b["invariant_zeros"].as_array().unwrap().len(), 0);
    assert!(
        b["channels"]
            .as_array()
            .unwrap()
            .iter()
            .all(|c| c["estimable"] == true)
    );
    let a = &designs[1];
    assert_eq!(a["design"], "augmented");
    assert_eq!(a["observable"], true);
    let zeros = a["invariant_zeros"].as_array().unwrap();
    assert_eq!(zeros.len(), 4);
    for z in zeros {
        assert!(z["re"].as_f64().unwrap().abs() < 1e-6 && z["im"].as_f64().unwrap().abs() < 1e-6);
    }
    let blocked: Vec<&str> = a["channels"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|c| c["estimable"] == false)
        .map(|c| c["channel"].as_str().unwrap())
        .collect();
    assert_eq!(blocked, ["sensor z", "sensor φ", "sensor θ", "sensor ψ"]);
    // One design on its own.
    let only = json(&synth(&["analyze", "--design", "augmented", "--json"]));
    assert_eq!(only["designs"].as_array().unwrap().len(), 1);
}

#[test]
fn verify_passes_on_the_committed_file() {
    let path = committed();
    let out = synth(&["verify", path.to_str().unwrap(), "--json"]);
    let doc = json(&out);
    assert_eq!(doc["passed"], true);
    assert!(doc["failed"].as_array().unwrap().is_empty());
    assert!(doc["items"].as_array().unwrap().len() >= 30);
}

fn tampered(replace: impl Fn(&str) -> String) -> (tempfile::TempDir, PathBuf) {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("tampered.toml");
    let text = std::fs::read_to_string(committed()).unwrap();
    let changed = replace(&text);
    assert_ne!(changed, text, "the tampering changed nothing");
    std::fs::write(&path, changed).unwrap();
    (dir, path)
}

#[test]
fn verify_names_the_lmi_broken_by_a_tampered_gain() {
    // Flip the sign of design B's L: A − LC becomes unstable, so neither the observer LMI nor the
    // eigenvalue check can pass. (Halving L is not enough to break the LMI — it only makes the
    // reported margin disagree with the recomputed one, which the next test covers.)
    let (_dir, path) = tampered(|text| {
        let mut g: ftc::Gains = toml::from_str(text).unwrap();
        for row in &mut g.observer.partitioned.l {
            for v in row.iter_mut() {
                *v = -*v;
            }
        }
        g.to_toml_string()
    });
    let out = synth(&["verify", path.to_str().unwrap(), "--json"]);
    assert!(!out.status.success());
    let doc: Value = serde_json::from_slice(&out.stdout).unwrap();
    let failed: Vec<&str> = doc["failed"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_str().unwrap())
        .collect();
    assert!(
        failed.contains(&"observer B (partitioned): observer LMI"),
        "{failed:?}"
    );
    assert!(
        failed.contains(&"observer partitioned A − LC: eigenvalues in the open left half plane"),
        "{failed:?}"
    );
    assert!(stderr(&out).contains("observer B (partitioned): observer LMI"));
}

#[test]
fn verify_names_a_report_that_claims_more_margin_than_the_matrices_have() {
    let (_dir, path) = tampered(|text| {
        let mut g: ftc::Gains = toml::from_str(text).unwrap();
        g.lmi[2].margin = 0.5;
        g.to_toml_string()
    });
    let out = synth(&["verify", path.to_str().unwrap()]);
    assert!(!out.status.success());
    assert!(
        stderr(&out).contains("controller F: reported status and margin"),
        "{}",
        stderr(&out)
    );
}

#[test]
fn verify_rejects_an_unreadable_file_with_its_field() {
    let (_dir, path) = tampered(|text| text.replacen("eps2 = ", "eps3 = ", 1));
    let out = synth(&["verify", path.to_str().unwrap()]);
    assert!(!out.status.success());
    assert!(stderr(&out).contains("eps3"), "{}", stderr(&out));
}

/// Runs `synth design` into a file that already holds a sentinel, expects failure with `needle` in
/// the error, and checks that the file is untouched.
fn design_fails_naming(args: &[&str], plant: Option<&str>, needle: &str) {
    let dir = tempfile::tempdir().unwrap();
    let out_path = dir.path().join("gains.toml");
    std::fs::write(&out_path, "sentinel").unwrap();
    let mut all: Vec<String> = vec![
        "design".into(),
        "--out".into(),
        out_path.display().to_string(),
    ];
    if let Some(text) = plant {
        let plant_path = dir.path().join("plant.toml");
        std::fs::write(&plant_path, text).unwrap();
        all.extend(["--plant".into(), plant_path.display().to_string()]);
    }
    all.extend(args.iter().map(|s| s.to_string()));
    let refs: Vec<&str> = all.iter().map(String::as_str).collect();
    let out = synth(&refs);
    assert!(!out.status.success(), "{refs:?} succeeded");
    assert!(
        stderr(&out).contains(needle),
        "{needle} not in: {}",
        stderr(&out)
    );
    assert_eq!(std::fs::read_to_string(&out_path).unwrap(), "sentinel");
    let leftovers = std::fs::read_dir(dir.path()).unwrap().count();
    assert_eq!(
        leftovers,
        1 + plant.is_some() as usize,
        "no temporary file left"
    );
}

const PLANT: &str = "m = 1.64\ng = 9.81\nIxx = 0.044\nIyy = 0.044\nIzz = 0.088\nJr = 0.00009\n\
b = 0.00001\nd = 0.0000003\nl = 0.4\nOmega_max = 800.0\n";

#[test]
fn a_plant_file_with_an_unknown_field_names_it_and_the_nearest_valid_one() {
    // A missing field takes SPEC §2's default (model/src/params.rs tests it); an unknown one is
    // refused before any solve.
    design_fails_naming(
        &[],
        Some(&PLANT.replace("Omega_max = 800.0", "Omega_mx = 800.0")),
        "`Omega_mx` (did you mean `Omega_max`?)",
    );
}

#[test]
fn a_non_positive_inertia_is_named() {
    design_fails_naming(
        &[],
        Some(&PLANT.replace("Izz = 0.088", "Izz = -0.088")),
        "Izz",
    );
}

#[test]
fn an_unknown_design_name_is_named() {
    design_fails_naming(&["--design", "kalman"], None, "kalman");
}

#[test]
fn an_absurd_observer_decay_rate_names_the_observer_lmi() {
    design_fails_naming(
        &["--observer-alpha", "1000"],
        None,
        "observer B (partitioned)",
    );
}

#[test]
fn an_absurd_control_decay_rate_names_the_controller_lmi() {
    // A decay rate beyond the disk radius (100) cannot be met; σ₀ of design A given to skip its
    // bisection.
    design_fails_naming(
        &["--control-alpha", "150", "--augmented-sigma0", "0.08"],
        None,
        "controller F",
    );
}
