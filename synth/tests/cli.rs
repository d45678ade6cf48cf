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

fn examples() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../examples/systems")
}

#[test]
fn system_design_and_verify_work_at_the_defaults_and_write_a_named_gains_file() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("fj.toml");
    let system = examples().join("flexible_joint.toml");
    let doc = json(&synth(&[
        "design",
        "--system",
        system.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--json",
    ]));
    assert_eq!(doc["verification_passed"], true);
    assert_eq!(doc["gamma_method"], "interval");
    let text = std::fs::read_to_string(&out).unwrap();
    assert!(text.contains("system_hash = \"sha256:"), "{text}");
    let v = json(&synth(&[
        "verify",
        "--system",
        system.to_str().unwrap(),
        "--gains",
        out.to_str().unwrap(),
        "--json",
    ]));
    assert_eq!(v["passed"], true);
    // Gains verified against another system: refused, naming both hashes.
    let other = synth(&[
        "verify",
        "--system",
        examples().join("robot_arm.toml").to_str().unwrap(),
        "--gains",
        out.to_str().unwrap(),
    ]);
    assert!(!other.status.success());
    assert!(
        stderr(&other).contains("made for system `flexible_joint`"),
        "{}",
        stderr(&other)
    );
}

#[test]
fn analyze_refuses_both_positions_faulty_naming_the_channels_and_the_zeros() {
    let dir = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(examples().join("flexible_joint.toml"))
        .unwrap()
        .replace(
            r#"clean = { names = ["omega_m", "theta_l"], C = [[0, 1, 0, 0], [0, 0, 1, 0]] }"#,
            r#"clean = { names = ["omega_m"], C = [[0, 1, 0, 0]] }"#,
        )
        .replace(
            r#"faulty = { names = ["theta_m"], C = [[1, 0, 0, 0]] }"#,
            r#"faulty = { names = ["theta_m", "theta_l"], C = [[1, 0, 0, 0], [0, 0, 1, 0]] }"#,
        );
    let path = dir.path().join("both.toml");
    std::fs::write(&path, text).unwrap();
    let out = synth(&["analyze", "--system", path.to_str().unwrap(), "--json"]);
    assert!(!out.status.success());
    let doc: Value = serde_json::from_slice(&out.stdout).unwrap();
    let zeros = doc["structure"]["invariant_zeros"].as_array().unwrap();
    let at = |re: f64, im: f64| {
        zeros.iter().any(|z| {
            (z["re"].as_f64().unwrap() - re).abs() < 1e-6
                && (z["im"].as_f64().unwrap() - im).abs() < 0.05
        })
    };
    assert!(at(0.0, 0.0) && at(0.0, 4.4) && at(0.0, -4.4), "{zeros:?}");
    let err = stderr(&out);
    assert!(
        err.contains("sensor theta_m, sensor theta_l cannot be told apart"),
        "{err}"
    );
    assert!(
        err.contains("actuator u, sensor theta_l cannot be told apart"),
        "{err}"
    );
    let gains = dir.path().join("g.toml");
    let design = synth(&[
        "design",
        "--system",
        path.to_str().unwrap(),
        "--out",
        gains.to_str().unwrap(),
    ]);
    assert!(!design.status.success());
    assert!(stderr(&design).contains("refuses"), "{}", stderr(&design));
    assert!(!gains.exists(), "nothing written on failure");
}

/// A system file with `edit` applied to the flexible joint must fail `analyze` and `design`
/// naming `needle`, and write nothing.
fn system_fails_naming(edit: impl Fn(&str) -> String, needle: &str) {
    let dir = tempfile::tempdir().unwrap();
    let text = edit(&std::fs::read_to_string(examples().join("flexible_joint.toml")).unwrap());
    let path = dir.path().join("bad.toml");
    std::fs::write(&path, text).unwrap();
    let gains = dir.path().join("g.toml");
    for args in [
        vec!["analyze", "--system", path.to_str().unwrap()],
        vec![
            "design",
            "--system",
            path.to_str().unwrap(),
            "--out",
            gains.to_str().unwrap(),
        ],
    ] {
        let out = synth(&args);
        assert_eq!(out.status.code(), Some(1), "{args:?}");
        assert!(stderr(&out).contains(needle), "{args:?}: {}", stderr(&out));
    }
    assert!(!gains.exists());
}

#[test]
fn bad_system_files_are_named_by_key_and_value() {
    // A row of the wrong length, a wrong number of rows.
    system_fails_naming(
        |t| t.replace("[19.5, 0, -19.5, 0]", "[19.5, 0, -19.5]"),
        "`A[4]`: has 3 entries, expected 4",
    );
    system_fails_naming(
        |t| t.replace("B = [[0], [21.6], [0], [0]]", "B = [[0], [21.6], [0]]"),
        "`B`: has 3 rows, expected 4 (one per state)",
    );
    // An expression that does not parse, or names an unknown state (nearest name, column).
    system_fails_naming(
        |t| t.replace("-3.33 * sin(theta_l)", "-3.33 * sin(theta_l"),
        "column",
    );
    system_fails_naming(
        |t| t.replace("-3.33 * sin(theta_l)", "-3.33 * sin(theta_1)"),
        "unknown name `theta_1` at column 13 (nearest: `theta_l`)",
    );
    // A non-finite number; a reversed box bound; an unknown key.
    system_fails_naming(
        |t| t.replace("-48.6, -1.25", "-48.6, nan"),
        "`A[2][2]`: NaN is not a finite number",
    );
    system_fails_naming(
        |t| format!("{t}\n[lipschitz]\nbox = {{ theta_l = [3.2, -3.2] }}\n"),
        "`lipschitz.box.theta_l`: [3.2, -3.2] is reversed",
    );
    system_fails_naming(
        |t| t.replace("[faults]", "[faults]\nsensor = 1"),
        "`faults.sensor`: unknown key",
    );
    // A given γ that the Jacobian violates, named at the point.
    system_fails_naming(
        |t| format!("{t}\n[lipschitz]\ngamma = 3.0\nbox = {{ theta_l = [-3.2, 3.2] }}\n"),
        "`lipschitz.gamma` = 3 is violated",
    );
}

#[test]
fn design_reports_the_structure_and_a_forced_design_b_is_refused_naming_the_condition() {
    let dir = tempfile::tempdir().unwrap();
    let system = examples().join("vtol.toml");
    let out = dir.path().join("vtol.toml");
    let doc = json(&synth(&[
        "design",
        "--system",
        system.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--json",
    ]));
    assert_eq!(doc["observer"], "partitioned");
    assert_eq!(doc["dead_reckoned"], serde_json::json!(["theta"]));
    // The sampled-data loop needed Γ scaled down here (3 halvings of SPEC's γ₀ = 2000).
    assert_eq!(doc["gamma0_halvings"], 3);
    assert_eq!(doc["gamma0"], 250.0);
    let sampled = doc["sampled"].as_array().unwrap();
    assert_eq!(sampled.len(), 6, "three laws at h and 2h");
    assert!(
        sampled
            .iter()
            .all(|l| l["decay_rate"].as_f64().unwrap() <= -0.5 && l["neutral"] == 1)
    );
    let analyze = json(&synth(&[
        "analyze",
        "--system",
        system.to_str().unwrap(),
        "--json",
    ]));
    assert_eq!(analyze["observer"], "partitioned");
    assert!(
        analyze["partition"]
            .as_str()
            .unwrap()
            .contains("d(theta)/dt = q"),
        "{analyze}"
    );
    // Design B forced where the faulty sensor's state carries the nonlinearity (ω̇_l has
    // −3.33 sin θ_l): refused with the condition, nothing written; the default is design A.
    let text = std::fs::read_to_string(examples().join("flexible_joint.toml"))
        .unwrap()
        .replace(
            r#"clean = { names = ["omega_m", "theta_l"], C = [[0, 1, 0, 0], [0, 0, 1, 0]] }"#,
            r#"clean = { names = ["theta_m", "omega_m", "theta_l"], C = [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0]] }"#,
        )
        .replace(
            r#"faulty = { names = ["theta_m"], C = [[1, 0, 0, 0]] }"#,
            r#"faulty = { names = ["omega_l"], C = [[0, 0, 0, 1]] }"#,
        );
    let path = dir.path().join("rate_faulty.toml");
    std::fs::write(&path, text).unwrap();
    let gains = dir.path().join("g.toml");
    let forced = synth(&[
        "design",
        "--system",
        path.to_str().unwrap(),
        "--observer",
        "partitioned",
        "--out",
        gains.to_str().unwrap(),
    ]);
    assert_eq!(forced.status.code(), Some(1));
    assert!(
        stderr(&forced)
            .contains("design B's structure does not apply: f has a non-zero row for omega_l"),
        "{}",
        stderr(&forced)
    );
    assert!(!gains.exists(), "nothing written on failure");
    let auto = json(&synth(&[
        "analyze",
        "--system",
        path.to_str().unwrap(),
        "--json",
    ]));
    assert_eq!(auto["observer"], "augmented");
    assert!(
        auto["partition_refusal"]
            .as_str()
            .unwrap()
            .starts_with("f has a non-zero row for omega_l")
    );
    // --observer only with --system.
    let usage = synth(&["design", "--observer", "augmented"]);
    assert_eq!(usage.status.code(), Some(2));
}

#[test]
fn verify_refuses_a_gains_file_whose_sampled_loop_does_not_hold() {
    let dir = tempfile::tempdir().unwrap();
    let system = examples().join("vtol.toml");
    let out = dir.path().join("vtol.toml");
    assert!(
        synth(&[
            "design",
            "--system",
            system.to_str().unwrap(),
            "--out",
            out.to_str().unwrap()
        ])
        .status
        .success()
    );
    // Γ back at SPEC's γ₀ = 2000 (×8), the file consistent otherwise: the certificate's LMIs
    // still hold (Γ is not in them), the sampled-data loop does not.
    let mut g = lipsys::gains::SystemGains::from_file(&out).unwrap();
    for v in &mut g.observer.gamma {
        *v *= 8.0;
    }
    g.observer.gamma0 = 2000.0;
    g.sampled.gamma0_halvings = 0;
    g.write_atomic(&out).unwrap();
    let v = synth(&[
        "verify",
        "--system",
        system.to_str().unwrap(),
        "--gains",
        out.to_str().unwrap(),
        "--json",
    ]);
    assert_eq!(v.status.code(), Some(1));
    let doc: Value = serde_json::from_slice(&v.stdout).unwrap();
    let failed: Vec<&str> = doc["failed"]
        .as_array()
        .unwrap()
        .iter()
        .map(|f| f.as_str().unwrap())
        .collect();
    assert!(
        failed
            .iter()
            .any(|f| f.starts_with("sampled-data loop (proposed, h = 0.001 s)")),
        "{failed:?}"
    );
    assert!(
        failed.iter().all(|f| f.starts_with("sampled-data loop")),
        "only the sampled loop fails: {failed:?}"
    );
}
