//! `octoftc run` through the built binary: its outputs against the native loop, and every kind
//! of bad input → a clear error, a non-zero exit and no output directory.

mod common;

use common::{assert_fails_with, entries, lag_fmu, octoftc, stderr};
use ftc::{ControllerKind, Gains};
use serde_json::Value;
use sim::{Scenario, SimConfig};

/// `--trace-every N` keeps rows 0, N, 2N, … of the full trace and leaves the metrics alone;
/// `--trace-every 0` writes no trace.csv.
#[test]
fn trace_every_thins_the_trace_and_not_the_metrics() {
    let tmp = tempfile::tempdir().unwrap();
    let run = |name: &str, every: &str| {
        let out = tmp.path().join(name);
        let o = octoftc(&[
            "run",
            "--scenario",
            "actuator",
            "--controller",
            "ftc2",
            "--duration",
            "1",
            "--trace-every",
            every,
            "--out",
            out.to_str().unwrap(),
        ]);
        assert!(o.status.success(), "{}", stderr(&o));
        out
    };
    let (full, thin, none) = (run("full", "1"), run("thin", "7"), run("none", "0"));
    assert_eq!(entries(&none), ["metrics.json"]);
    let read = |dir: &std::path::Path, file: &str| std::fs::read_to_string(dir.join(file)).unwrap();
    let full_rows: Vec<String> = read(&full, "trace.csv").lines().map(String::from).collect();
    let thin_rows: Vec<String> = read(&thin, "trace.csv").lines().map(String::from).collect();
    assert_eq!(full_rows.len(), 1001);
    let mut want = vec![full_rows[0].clone()];
    want.extend(full_rows[1..].iter().step_by(7).cloned());
    assert_eq!(thin_rows, want);
    let metrics = |dir: &std::path::Path| {
        let mut v: Value = serde_json::from_str(&read(dir, "metrics.json")).unwrap();
        v.as_object_mut().unwrap().remove("run");
        v
    };
    assert_eq!(metrics(&thin), metrics(&full));
    assert_eq!(metrics(&none), metrics(&full));
}

#[test]
fn run_writes_the_trace_and_the_metrics_of_the_native_loop() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("run");
    let o = octoftc(&[
        "run",
        "--scenario",
        "actuator_sensor",
        "--controller",
        "proposed",
        "--duration",
        "6",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(entries(&out), ["metrics.json", "trace.csv"]);
    assert_eq!(entries(tmp.path()), ["run"], "no temporary directory left");

    let config = SimConfig {
        duration: 6.0,
        ..SimConfig::new(
            Scenario::ActuatorSensor,
            ControllerKind::Proposed,
            Gains::bundled(),
        )
    };
    let native = sim::simulate(&config).unwrap();

    // trace.csv: the native loop's samples, exactly (shortest round-trip numbers).
    let text = std::fs::read_to_string(out.join("trace.csv")).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    assert_eq!(header, octoftc::output::trace_columns());
    for name in [
        "time",
        "y[3]",
        "Omega_cmd[8]",
        "fa_true[2]",
        "fs_true[4]",
        "fa_hat[2]",
        "fs_hat[2]",
        "ref[3]",
    ] {
        assert!(header.contains(&name), "{name}");
    }
    let rows: Vec<&str> = lines.collect();
    assert_eq!(rows.len(), 6000);
    for k in [0, 4999, 5000, 5999] {
        let got: Vec<f64> = rows[k].split(',').map(|x| x.parse().unwrap()).collect();
        let mut want = Vec::new();
        sim::fmu_names::sample_values(&native.samples[k], &mut want);
        want.extend(native.samples[k].reference.iter());
        assert_eq!(
            got.iter().map(|v| v.to_bits()).collect::<Vec<_>>(),
            want.iter().map(|v| v.to_bits()).collect::<Vec<_>>(),
            "row {k}"
        );
    }

    // metrics.json: the keys of issue 5, with the native loop's values.
    let m: Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("metrics.json")).unwrap()).unwrap();
    for key in [
        "scenario",
        "controller",
        "stable",
        "rms",
        "rms_after_fault",
        "fault_estimate_rms",
        "max_rotor_speed",
        "saturation_time",
        "effort",
        "chattering",
        "rho_bar_final",
        "envelope_ok",
    ] {
        assert!(m.get(key).is_some(), "metrics.json lacks `{key}`");
    }
    for axis in ["x", "y", "z", "phi", "theta", "psi"] {
        assert!(m["rms"][axis].is_f64() && m["rms_after_fault"][axis].is_f64());
    }
    for channel in [
        "fa_uz",
        "fa_tau_phi",
        "fa_tau_theta",
        "fa_tau_psi",
        "fs_z",
        "fs_phi",
        "fs_theta",
        "fs_psi",
    ] {
        assert!(m["fault_estimate_rms"][channel].is_f64(), "{channel}");
    }
    let expected = sim::compute_metrics(
        &native,
        &config.params,
        &Gains::bundled().envelope,
        Scenario::ActuatorSensor.fault_time(),
    );
    assert_eq!(m["scenario"], "actuator_sensor");
    assert_eq!(m["controller"], "proposed");
    assert_eq!(m["stable"], Value::Bool(expected.stable));
    assert_eq!(
        m["rms_after_fault"]["z"].as_f64(),
        Some(expected.rms_after_fault.z)
    );
    assert_eq!(
        m["fault_estimate_rms"]["fs_phi"].as_f64(),
        Some(expected.fault_estimate_rms.fs_phi)
    );
    assert_eq!(m["effort"].as_f64(), Some(expected.effort));
    assert_eq!(m["run"]["termination"], "completed");
}

#[test]
fn proposed_nosmc_switches_the_sliding_term_off_in_the_controller_fmu() {
    let tmp = tempfile::tempdir().unwrap();
    let read = |controller: &str| -> Value {
        let out = tmp.path().join(controller);
        let o = octoftc(&[
            "run",
            "--scenario",
            "actuator",
            "--controller",
            controller,
            "--duration",
            "7",
            "--out",
            out.to_str().unwrap(),
        ]);
        assert!(o.status.success(), "{}", stderr(&o));
        serde_json::from_str(&std::fs::read_to_string(out.join("metrics.json")).unwrap()).unwrap()
    };
    let (on, off) = (read("proposed"), read("proposed-nosmc"));
    assert_eq!(off["controller"], "proposed-nosmc");
    assert_ne!(
        on["rms_filtered_after_fault"]["z"], off["rms_filtered_after_fault"]["z"],
        "the sliding term changes the run"
    );
}

fn no_output(args: &[&str], needles: &[&str]) {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("out");
    let mut all: Vec<&str> = args.to_vec();
    let out_str = out.to_str().unwrap().to_owned();
    all.extend(["--out", &out_str]);
    let o = octoftc(&all);
    assert_fails_with(&o, needles);
    assert_eq!(o.status.code(), Some(1));
    assert!(!out.exists(), "{} was created", out.display());
    assert!(
        entries(tmp.path()).is_empty(),
        "left behind: {:?}",
        entries(tmp.path())
    );
}

const RUN: [&str; 5] = ["run", "--scenario", "actuator", "--controller", "proposed"];

#[test]
fn an_unknown_scenario_or_controller_is_named_with_the_known_ones() {
    no_output(
        &[
            "run",
            "--scenario",
            "actuator_sensr",
            "--controller",
            "proposed",
        ],
        &[
            "unknown scenario `actuator_sensr`",
            "actuator_sensor",
            "rotor_loss_2_opposite",
        ],
    );
    no_output(
        &["run", "--scenario", "actuator", "--controller", "pid"],
        &["unknown controller `pid`", "proposed-nosmc", "ftc2"],
    );
}

#[test]
fn a_missing_fmu_is_named() {
    let mut args = RUN.to_vec();
    args.extend(["--plant-fmu", "/nonexistent/plant.fmu"]);
    no_output(&args, &["/nonexistent/plant.fmu", "does not exist"]);
}

#[test]
fn a_corrupt_fmu_is_refused_as_not_a_zip() {
    let tmp = tempfile::tempdir().unwrap();
    let bad = tmp.path().join("broken.fmu");
    // The first kilobyte of a real FMU: a truncated archive.
    let real = std::fs::read(&common::fmus().ftc).unwrap();
    std::fs::write(&bad, &real[..1024]).unwrap();
    let mut args = RUN.to_vec();
    let bad_str = bad.to_str().unwrap().to_owned();
    args.extend(["--controller-fmu", &bad_str]);
    no_output(&args, &["broken.fmu", "not a valid zip archive"]);
}

#[test]
fn an_fmu_that_does_not_match_the_connections_is_refused_with_every_mismatch() {
    // Our plant as the controller: loads fine, then every controller variable is missing.
    let plant = common::fmus().plant.to_str().unwrap().to_owned();
    let mut args = RUN.to_vec();
    args.extend(["--controller-fmu", &plant]);
    no_output(
        &args,
        &[
            "cannot be the controller of the closed loop",
            "`Omega_cmd[1]`: no such variable",
            "`y[1]`: expected causality input, declared output",
            "`controller`: no such variable",
        ],
    );
    // An FMU that is not ours (C, hand-written): loaded, and refused by name.
    let lag = lag_fmu().to_str().unwrap().to_owned();
    let mut args = RUN.to_vec();
    args.extend(["--plant-fmu", &lag]);
    no_output(
        &args,
        &[
            "cannot be the plant of the closed loop",
            "model `lag`",
            "`Omega[1]`: no such variable",
        ],
    );
}

#[test]
fn a_gains_file_the_controller_refuses_leaves_no_output() {
    let tmp = tempfile::tempdir().unwrap();
    let gains = tmp.path().join("gains.toml");
    std::fs::write(&gains, "format_version = 99\n").unwrap();
    let mut args = RUN.to_vec();
    let g = gains.to_str().unwrap().to_owned();
    args.extend(["--gains", &g]);
    no_output(&args, &["gains.toml"]);
}

#[test]
fn an_existing_output_directory_is_replaced_only_with_force() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("out");
    std::fs::create_dir(&out).unwrap();
    std::fs::write(out.join("keep.txt"), "mine").unwrap();
    let out_str = out.to_str().unwrap();
    let mut args = RUN.to_vec();
    args.extend(["--duration", "0.1", "--out", out_str]);
    let o = octoftc(&args);
    assert_fails_with(&o, &["exists and is not empty", "--force"]);
    assert_eq!(entries(&out), ["keep.txt"]);
    args.push("--force");
    let o = octoftc(&args);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(entries(&out), ["metrics.json", "trace.csv"]);
    assert_eq!(entries(tmp.path()), ["out"], "the old directory is gone");
}

#[test]
fn a_bad_duration_is_refused() {
    let mut args = RUN.to_vec();
    args.extend(["--duration", "0"]);
    no_output(&args, &["duration 0 s"]);
}
