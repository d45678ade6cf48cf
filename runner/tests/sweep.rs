//! `octoftc sweep` and `octoftc merge` through the built binary: shards merged give the
//! unsharded sweep's files byte for byte, runs are deterministic, bad parameters are named.

mod common;

use std::path::Path;

use common::{assert_fails_with, entries, octoftc, stderr};

fn sweep(out: &Path, extra: &[&str]) {
    let mut args = vec![
        "sweep",
        "--scenario",
        "actuator_sensor",
        "--duration",
        "3",
        "--quiet",
        "--out",
        out.to_str().unwrap(),
    ];
    args.extend(extra);
    let o = octoftc(&args);
    assert!(o.status.success(), "{}", stderr(&o));
}

fn read(dir: &Path, name: &str) -> Vec<u8> {
    std::fs::read(dir.join(name)).unwrap_or_else(|e| panic!("{}/{name}: {e}", dir.display()))
}

fn merge(out: &Path, shards: &[&Path]) -> std::process::Output {
    let mut args = vec!["merge", "--out", out.to_str().unwrap()];
    args.extend(shards.iter().map(|s| s.to_str().unwrap()));
    octoftc(&args)
}

#[test]
fn merged_shards_of_a_monte_carlo_sweep_equal_the_whole_sweep_byte_for_byte() {
    let tmp = tempfile::tempdir().unwrap();
    let t = tmp.path();
    let mc = [
        "--param",
        "loe[2]=0.2:0.9",
        "--param",
        "fault_time=1:2.5",
        "--runs",
        "7",
        "--seed",
        "11",
    ];
    sweep(&t.join("whole"), &mc);
    assert_eq!(
        entries(&t.join("whole")),
        [
            "runs.csv",
            "summary.json",
            "summary.png",
            "summary.svg",
            "sweep.json"
        ]
    );
    let shard_dirs: Vec<_> = (0..3).map(|k| t.join(format!("shard{k}"))).collect();
    for (k, dir) in shard_dirs.iter().enumerate() {
        let shard = format!("{k}/3");
        let mut args = mc.to_vec();
        args.extend(["--shard", &shard, "--jobs", "1"]);
        sweep(dir, &args);
        assert_eq!(entries(dir), ["runs.csv", "sweep.json"]);
    }
    let shard2 = std::fs::read_to_string(shard_dirs[2].join("runs.csv")).unwrap();
    let runs: Vec<&str> = shard2
        .lines()
        .skip(1)
        .map(|l| l.split(',').next().unwrap())
        .collect();
    assert_eq!(runs, ["2", "5"], "shard 2/3 holds runs i with i mod 3 = 2");

    // Shards given in any order.
    let refs: Vec<&Path> = [2, 0, 1].iter().map(|&k| shard_dirs[k].as_path()).collect();
    let o = merge(&t.join("merged"), &refs);
    assert!(o.status.success(), "{}", stderr(&o));
    for file in ["runs.csv", "sweep.json", "summary.json"] {
        assert_eq!(
            read(&t.join("merged"), file),
            read(&t.join("whole"), file),
            "{file} differs"
        );
    }
    let csv = String::from_utf8(read(&t.join("whole"), "runs.csv")).unwrap();
    assert_eq!(csv.lines().count(), 8);
    assert!(csv.starts_with("run,seed,loe[2],fault_time,stable,success,"));

    // A rerun is the same sweep, bit for bit.
    sweep(&t.join("again"), &mc);
    assert_eq!(
        read(&t.join("again"), "runs.csv"),
        read(&t.join("whole"), "runs.csv")
    );
    // Another seed is another sweep.
    let mut other = mc.to_vec();
    other[7] = "12";
    sweep(&t.join("other"), &other);
    assert_ne!(
        read(&t.join("other"), "runs.csv"),
        read(&t.join("whole"), "runs.csv")
    );

    // Incomplete or mixed shards are refused, and nothing is written.
    let o = merge(&t.join("partial"), &refs[..2]);
    assert_fails_with(&o, &["missing shards: 1/3"]);
    assert!(!t.join("partial").exists());
    let o = merge(
        &t.join("mixed"),
        &[&shard_dirs[0], &shard_dirs[1], &t.join("other")],
    );
    assert_fails_with(&o, &["not a shard of the same sweep"]);
    let o = merge(
        &t.join("twice"),
        &[&shard_dirs[0], &shard_dirs[0], &shard_dirs[1]],
    );
    assert_fails_with(&o, &["given twice"]);
}

#[test]
fn a_grid_sweep_runs_every_combination_with_the_first_parameter_slowest() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("grid");
    sweep(
        &out,
        &[
            "--param",
            "fault_scale=0.5:1.5:3",
            "--param",
            "ftc.eta_s=0.1:0.3:2",
            "--controller",
            "proposed-nosmc",
        ],
    );
    let csv = std::fs::read_to_string(out.join("runs.csv")).unwrap();
    let cells: Vec<Vec<&str>> = csv
        .lines()
        .skip(1)
        .map(|l| l.split(',').collect())
        .collect();
    let points: Vec<(&str, &str, &str)> = cells.iter().map(|c| (c[0], c[1], c[2])).collect();
    assert_eq!(
        points,
        [
            ("0", "0.5", "0.1"),
            ("1", "0.5", "0.3"),
            ("2", "1.0", "0.1"),
            ("3", "1.0", "0.3"),
            ("4", "1.5", "0.1"),
            ("5", "1.5", "0.3")
        ]
    );
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    assert_eq!(summary["runs"], 6);
    assert_eq!(summary["by"], "fault_scale");
    assert_eq!(summary["bins"].as_array().unwrap().len(), 3);
    let record: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("sweep.json")).unwrap()).unwrap();
    assert_eq!(record["mode"]["kind"], "grid");
    assert_eq!(record["controller"], "proposed-nosmc");
}

fn refused(args: &[&str], needles: &[&str]) {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("out");
    let mut all = vec![
        "sweep",
        "--scenario",
        "actuator_sensor",
        "--out",
        out.to_str().unwrap(),
    ];
    all.extend(args);
    let o = octoftc(&all);
    assert_fails_with(&o, needles);
    assert!(!out.exists());
    assert!(entries(tmp.path()).is_empty());
}

#[test]
fn bad_sweep_parameters_are_named_with_suggestions() {
    refused(
        &["--param", "loe[5]=0:1:3"],
        &[
            "unknown sweep parameter `loe[5]`",
            "did you mean",
            "`loe[1]`",
        ],
    );
    refused(
        &["--param", "sensor_bais[4]=0:1:3"],
        &[
            "unknown sweep parameter `sensor_bais[4]`",
            "`sensor_bias[4]`",
        ],
    );
    refused(&["--param", "ftc.eta=0:1:3"], &["`ftc.eta`", "`ftc.eta_s`"]);
    refused(
        &["--param", "faultscale=0:1:3"],
        &["`faultscale`", "`fault_scale`"],
    );
    refused(
        &["--param", "loe[2]=0:1.5:3"],
        &["`loe[2]`", "above the FMU's max = 1"],
    );
    refused(
        &["--param", "loe[2]=0.9:0.1:3"],
        &["LO 0.9 is above HI 0.1"],
    );
    refused(
        &["--param", "loe[2]=0:x:3"],
        &["HI `x` is not a finite number"],
    );
    refused(&["--param", "loe[2]=0:1"], &["has no N", "--runs"]);
    refused(&["--param", "loe[2]=0:1:3", "--runs", "10"], &["without N"]);
    refused(
        &["--param", "ftc.controller=0:4:5"],
        &["`ftc.controller` cannot be swept"],
    );
    refused(
        &["--param", "y[1]=0:1:2"],
        &["only Real, Integer and Boolean parameters"],
    );
    refused(
        &["--param", "loe[2]=0:1:2", "--shard", "3/3"],
        &["--shard `3/3`"],
    );
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("out");
    let o = octoftc(&[
        "sweep",
        "--scenario",
        "fault_free",
        "--param",
        "fault_time=1:2:2",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_fails_with(&o, &["scenario fault_free has no fault"]);
    assert!(!out.exists());
}
