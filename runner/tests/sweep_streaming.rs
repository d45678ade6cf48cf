//! `octoftc sweep` and `merge` stream their rows and compute the summary without holding them:
//! their `runs.csv` rows are what the buffered pipeline (the whole trace kept, the reference
//! metrics) gives, run by run, and `summary.json` is the kept reference summary of those rows.

mod common;

use std::path::Path;

use common::{octoftc, stderr};
use octoftc::evaluate::{GainsInfo, evaluate};
use octoftc::sweep::{self, Mode, Record, Success, Sweep};
use octoftc::{ClosedLoopFmus, ControllerChoice};
use sim::Scenario;

fn read(dir: &Path, name: &str) -> String {
    std::fs::read_to_string(dir.join(name)).unwrap()
}

fn check_against_the_buffered_pipeline(args: &[&str], params: &[&str], mode: Mode) {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("sweep");
    let mut all = vec![
        "sweep",
        "--scenario",
        "actuator",
        "--duration",
        "6",
        "--quiet",
        "--out",
        out.to_str().unwrap(),
    ];
    all.extend(args);
    let o = octoftc(&all);
    assert!(o.status.success(), "{}", stderr(&o));
    let csv = read(&out, "runs.csv");
    let record: Record = serde_json::from_str(&read(&out, "sweep.json")).unwrap();

    // Every row, recomputed through the buffered path.
    let paths = common::fmus();
    let fmus = ClosedLoopFmus::open(&paths.plant, &paths.ftc).unwrap();
    let gains = GainsInfo::resolve(&fmus, None).unwrap();
    let sweep = Sweep {
        scenario: Scenario::Actuator,
        controller: ControllerChoice::from_name("proposed").unwrap(),
        params: params
            .iter()
            .map(|p| octoftc::params::parse(p, &fmus).unwrap())
            .collect(),
        mode,
        duration: 6.0,
        success: Success {
            max_rms_z: 0.1,
            max_rms_angle: 0.05,
        },
        gains_file: None,
        plant: octorotor::PlantParams::default(),
    };
    let lines: Vec<&str> = csv.lines().collect();
    assert_eq!(lines[0], sweep.header());
    assert_eq!(lines.len(), sweep.total_runs() + 1);
    for (i, line) in lines[1..].iter().enumerate() {
        let point = sweep.point(i);
        let spec = sweep.spec(&point);
        let e = evaluate(&fmus, &spec, &gains).unwrap();
        let end = match &e.trace.termination {
            sim::Termination::Completed => spec.steps() as f64 * spec.step,
            sim::Termination::NonFinite { t, .. } => *t,
        };
        assert_eq!(*line, sweep.row(&point, &e.metrics, end), "run {i}");
    }

    // The summary: the reference computation over all rows in memory.
    let rows = sweep::parse_rows(&record, &csv).unwrap();
    let reference = serde_json::to_string_pretty(&sweep::summarize(&record, &rows)).unwrap() + "\n";
    assert_eq!(read(&out, "summary.json"), reference);
}

#[test]
fn a_monte_carlo_sweep_streams_the_rows_and_the_summary_of_the_buffered_pipeline() {
    check_against_the_buffered_pipeline(
        &["--param", "loe[2]=0.2:0.9", "--runs", "12", "--seed", "5"],
        &["loe[2]=0.2:0.9"],
        Mode::MonteCarlo { runs: 12, seed: 5 },
    );
}

#[test]
fn a_grid_sweep_streams_the_rows_and_the_summary_of_the_buffered_pipeline() {
    check_against_the_buffered_pipeline(
        &[
            "--param",
            "fault_scale=0.5:1.5:3",
            "--param",
            "ftc.eta_s=0.1:0.3:2",
        ],
        &["fault_scale=0.5:1.5:3", "ftc.eta_s=0.1:0.3:2"],
        Mode::Grid,
    );
}
