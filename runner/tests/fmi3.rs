//! `octoftc` through the FMI 3.0 pair (`--fmi 3`, the archives under target/fmu/fmi3/) gives
//! the FMI 2.0 pair's results bit for bit: `run` for every controller on actuator_sensor
//! (trace.csv byte for byte, every metric), a `paper` scenario, and a sharded sweep.

mod common;

use std::path::Path;
use std::process::{Command, Output};

use common::{assert_fails_with, octoftc, stderr};
use octoftc::ControllerChoice;

/// `octoftc --fmi 3 …`: the FMI 3.0 archives named the way the fmpy tests name them.
fn octoftc3(args: &[&str]) -> Output {
    let f = fmu_tests::packaged_fmi3_fmus();
    let mut all = args.to_vec();
    all.extend(["--fmi", "3"]);
    Command::new(env!("CARGO_BIN_EXE_octoftc"))
        .args(&all)
        .env_remove("OCTOROTOR_PLANT_FMU")
        .env_remove("OCTOROTOR_FTC_FMU")
        .env("OCTOROTOR_PLANT_FMU3", &f.plant)
        .env("OCTOROTOR_FTC_FMU3", &f.ftc)
        .output()
        .expect("octoftc runs")
}

fn ok(o: Output) -> Output {
    assert!(o.status.success(), "{}", stderr(&o));
    o
}

fn read(dir: &Path, name: &str) -> Vec<u8> {
    std::fs::read(dir.join(name)).unwrap_or_else(|e| panic!("{}/{name}: {e}", dir.display()))
}

/// metrics.json without the run record's FMU paths and master text (which name the files).
fn metrics(dir: &Path) -> serde_json::Value {
    let mut v: serde_json::Value = serde_json::from_slice(&read(dir, "metrics.json")).unwrap();
    let run = v["run"].as_object_mut().unwrap();
    for key in ["plant_fmu", "controller_fmu", "gains"] {
        run.remove(key);
    }
    v
}

#[test]
fn run_through_fmi3_equals_fmi2_bit_for_bit_for_every_controller() {
    let tmp = tempfile::tempdir().unwrap();
    for c in ControllerChoice::STUDY {
        let (d2, d3) = (
            tmp.path().join(format!("{c}-2")),
            tmp.path().join(format!("{c}-3")),
        );
        let args = |out: &Path| {
            [
                "run",
                "--scenario",
                "actuator_sensor",
                "--controller",
                c.name(),
                "--out",
                out.to_str().unwrap(),
            ]
            .map(str::to_owned)
        };
        let a2 = args(&d2);
        let a3 = args(&d3);
        ok(octoftc(&a2.iter().map(String::as_str).collect::<Vec<_>>()));
        ok(octoftc3(&a3.iter().map(String::as_str).collect::<Vec<_>>()));
        let (t2, t3) = (read(&d2, "trace.csv"), read(&d3, "trace.csv"));
        assert!(t2.len() > 1_000_000, "{c}: a full 25 s trace");
        assert!(
            t2 == t3,
            "{c}: trace.csv differs between FMI 2.0 and FMI 3.0"
        );
        assert_eq!(metrics(&d2), metrics(&d3), "{c}: metrics differ");
        let m3: serde_json::Value = serde_json::from_slice(&read(&d3, "metrics.json")).unwrap();
        assert!(
            m3["run"]["plant_fmu"].as_str().unwrap().contains("fmi3"),
            "{c}: the FMI 3.0 archive ran"
        );
        // Two 40 MB traces a controller: keep only one pair on disk at a time.
        for d in [&d2, &d3] {
            std::fs::remove_dir_all(d).unwrap();
        }
    }
}

#[test]
fn a_paper_scenario_through_fmi3_equals_fmi2() {
    let tmp = tempfile::tempdir().unwrap();
    let (d2, d3) = (tmp.path().join("p2"), tmp.path().join("p3"));
    let args = |out: &Path| {
        [
            "paper",
            "--scenario",
            "actuator",
            "--controller",
            "proposed",
            "--controller",
            "nominal",
            "--out",
            out.to_str().unwrap(),
        ]
        .map(str::to_owned)
    };
    let (a2, a3) = (args(&d2), args(&d3));
    ok(octoftc(&a2.iter().map(String::as_str).collect::<Vec<_>>()));
    ok(octoftc3(&a3.iter().map(String::as_str).collect::<Vec<_>>()));
    assert!(read(&d2, "metrics.csv") == read(&d3, "metrics.csv"));
}

#[test]
fn a_sharded_fmi3_sweep_merges_to_the_fmi2_sweep() {
    let tmp = tempfile::tempdir().unwrap();
    let t = tmp.path();
    let sweep = |run: fn(&[&str]) -> Output, out: &Path, shard: Option<&str>| {
        let mut args = vec![
            "sweep",
            "--scenario",
            "actuator_sensor",
            "--duration",
            "3",
            "--quiet",
            "--param",
            "loe[2]=0.2:0.9:3",
            "--param",
            "ftc.eta_s=0.2:0.4:2",
            "--out",
            out.to_str().unwrap(),
        ];
        if let Some(s) = shard {
            args.extend(["--shard", s]);
        }
        ok(run(&args));
    };
    sweep(octoftc, &t.join("whole2"), None);
    sweep(octoftc3, &t.join("s0"), Some("0/2"));
    sweep(octoftc3, &t.join("s1"), Some("1/2"));
    let s0 = t.join("s0");
    let s1 = t.join("s1");
    let merged = t.join("merged3");
    ok(octoftc(&[
        "merge",
        "--out",
        merged.to_str().unwrap(),
        s0.to_str().unwrap(),
        s1.to_str().unwrap(),
    ]));
    assert!(read(&t.join("whole2"), "runs.csv") == read(&merged, "runs.csv"));
}

#[test]
fn fmi3_with_an_fmi2_fmu_named_is_refused_with_the_file() {
    let f2 = common::fmus();
    let o = octoftc3(&[
        "run",
        "--scenario",
        "fault_free",
        "--controller",
        "nominal",
        "--duration",
        "0.01",
        "--plant-fmu",
        f2.plant.to_str().unwrap(),
        "--out",
        tempfile::tempdir()
            .unwrap()
            .path()
            .join("x")
            .to_str()
            .unwrap(),
    ]);
    assert_fails_with(&o, &["--fmi 3", "octorotor_plant.fmu", "FMI 2.0 FMU"]);
}

#[test]
fn an_unknown_fmi3_parameter_element_suggests_the_array_elements() {
    let o = octoftc3(&[
        "run",
        "--scenario",
        "fault_free",
        "--controller",
        "nominal",
        "--duration",
        "0.01",
        "--set",
        "loe[9]=0.5",
        "--out",
        tempfile::tempdir()
            .unwrap()
            .path()
            .join("x")
            .to_str()
            .unwrap(),
    ]);
    assert_fails_with(&o, &["loe[9]", "loe[1]"]);
}
