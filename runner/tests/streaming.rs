//! The streamed pipeline against the buffered one: the metrics `octoftc` computes while a run
//! goes on equal the kept reference computation over the whole trace (bit for bit, every paper
//! scenario × controller, through the packaged FMUs); runs too long to finish are refused with
//! the reason or stream and stop cleanly on a signal, leaving nothing behind.

mod common;

use std::path::Path;
use std::time::{Duration, Instant};

use common::{assert_fails_with, entries, fmus, octoftc, stderr};
use octoftc::evaluate::{GainsInfo, evaluate, evaluate_streaming};
use octoftc::{ClosedLoopFmus, ControllerChoice, RunSpec};
use sim::Scenario;

fn open() -> ClosedLoopFmus {
    let paths = fmus();
    ClosedLoopFmus::open(&paths.plant, &paths.ftc).expect("the packaged FMUs open")
}

#[test]
fn streamed_metrics_equal_the_buffered_ones_on_every_paper_run_through_the_fmus() {
    let fmus = open();
    let gains = GainsInfo::resolve(&fmus, None).unwrap();
    for scenario in Scenario::PAPER {
        for controller in ControllerChoice::STUDY {
            let spec = RunSpec::new(scenario, controller);
            let buffered = evaluate(&fmus, &spec, &gains).unwrap();
            let mut seen = 0usize;
            let streamed = evaluate_streaming(&fmus, &spec, &gains, &mut |s| {
                // The stream is the trace, sample by sample.
                assert_eq!(*s, buffered.trace.samples[seen]);
                seen += 1;
                Ok(())
            })
            .unwrap();
            let what = format!("{scenario} × {controller}");
            // `{:?}` tells -0.0 from 0.0 and prints NaN: equal text, equal bits.
            assert_eq!(
                format!("{:?}", streamed.metrics),
                format!("{:?}", buffered.metrics),
                "{what}"
            );
            assert_eq!(streamed.samples, buffered.trace.samples.len(), "{what}");
            assert_eq!(streamed.termination, buffered.trace.termination, "{what}");
            assert_eq!(seen, 25_000, "{what}");
        }
    }
}

/// Nothing of `name` in `parent`: neither the output nor a temporary `.name.partial-*`.
fn nothing_left(parent: &Path, name: &str) {
    let left: Vec<String> = entries(parent)
        .into_iter()
        .filter(|e| e.contains(name))
        .collect();
    assert!(left.is_empty(), "left behind: {left:?}");
}

/// Starts `octoftc ARGS`, waits until its temporary output exists and the run is under way,
/// sends `signal`, and returns how it ended.
fn interrupted(parent: &Path, name: &str, args: &[&str], signal: i32) -> std::process::Output {
    let f = fmus();
    let child = std::process::Command::new(env!("CARGO_BIN_EXE_octoftc"))
        .args(args)
        .env("OCTOROTOR_PLANT_FMU", &f.plant)
        .env("OCTOROTOR_FTC_FMU", &f.ftc)
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    let start = Instant::now();
    let partial = format!(".{name}.partial-");
    while !entries(parent).iter().any(|e| e.starts_with(&partial)) {
        assert!(
            start.elapsed() < Duration::from_secs(60),
            "no temporary output"
        );
        std::thread::sleep(Duration::from_millis(20));
    }
    // Well into the loop (the FMUs are opened before the directory is created).
    std::thread::sleep(Duration::from_millis(700));
    // SAFETY: signalling our own child by its id.
    assert_eq!(unsafe { libc::kill(child.id() as i32, signal) }, 0);
    child.wait_with_output().unwrap()
}

#[test]
fn an_absurd_duration_streams_and_a_signal_leaves_no_output_and_no_temporary_file() {
    let tmp = tempfile::tempdir().unwrap();
    let t = tmp.path();
    // 10^12 steps: it used to abort on a 776 TB allocation; now it streams until stopped.
    let out = t.join("long");
    let o = interrupted(
        t,
        "long",
        &[
            "run",
            "--scenario",
            "actuator_sensor",
            "--controller",
            "proposed",
            "--duration",
            "1e9",
            "--trace-every",
            "0",
            "--out",
            out.to_str().unwrap(),
        ],
        libc::SIGINT,
    );
    assert_eq!(o.status.code(), Some(130), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("interrupted by SIGINT"),
        "{}",
        stderr(&o)
    );
    nothing_left(t, "long");

    // With a trace being written, and SIGTERM (a batch system's stop).
    let out = t.join("traced");
    let o = interrupted(
        t,
        "traced",
        &[
            "run",
            "--scenario",
            "actuator",
            "--controller",
            "ftc2",
            "--duration",
            "3600",
            "--out",
            out.to_str().unwrap(),
        ],
        libc::SIGTERM,
    );
    assert_eq!(o.status.code(), Some(143), "{}", stderr(&o));
    nothing_left(t, "traced");

    // A sweep between its blocks of runs.
    let out = t.join("sweep");
    let o = interrupted(
        t,
        "sweep",
        &[
            "sweep",
            "--scenario",
            "actuator",
            "--param",
            "loe[2]=0.2:0.9",
            "--runs",
            "100000",
            "--duration",
            "0.5",
            "--quiet",
            "--out",
            out.to_str().unwrap(),
        ],
        libc::SIGINT,
    );
    assert_eq!(o.status.code(), Some(130), "{}", stderr(&o));
    nothing_left(t, "sweep");
}

#[test]
fn runs_that_cannot_be_written_or_finished_are_refused_with_the_reason() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("run");
    let run = |duration: &str, every: &str| {
        octoftc(&[
            "run",
            "--scenario",
            "actuator",
            "--controller",
            "proposed",
            "--duration",
            duration,
            "--trace-every",
            every,
            "--out",
            out.to_str().unwrap(),
        ])
    };
    // 10^12 rows of trace: no disk holds them.
    assert_fails_with(
        &run("1e9", "1"),
        &["trace.csv would be at least", "--trace-every"],
    );
    // Past 2^53 steps t_k = k h is no longer exact.
    assert_fails_with(&run("1e20", "0"), &["more than 2^53", "years"]);
    assert!(!out.exists());
    nothing_left(tmp.path(), "run");
}
