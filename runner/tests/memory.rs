//! Memory of a long run: a 1-hour flight (3.6 million steps) with `--trace-every 0` stays
//! under a bound independent of the duration. The bound is checked from the kernel's own
//! accounting of the child's peak resident set (`wait4`'s `ru_maxrss`: the child's VmHWM at
//! exit, for that child alone).

mod common;

use std::process::{Command, Stdio};

/// `octoftc run --trace-every 0` at any duration: the target.
const BOUND_KB: i64 = 50 * 1024;

#[test]
// The child is reaped by `wait4` (for its own rusage), not by `Child::wait`.
#[allow(clippy::zombie_processes)]
fn an_hour_long_run_without_trace_stays_under_50_mb() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("hour");
    let log = tmp.path().join("stderr.txt");
    let f = common::fmus();
    let child = Command::new(env!("CARGO_BIN_EXE_octoftc"))
        .args([
            "run",
            "--scenario",
            "actuator_sensor",
            "--controller",
            "proposed",
            "--duration",
            "3600",
            "--trace-every",
            "0",
            "--out",
            out.to_str().unwrap(),
        ])
        .env("OCTOROTOR_PLANT_FMU", &f.plant)
        .env("OCTOROTOR_FTC_FMU", &f.ftc)
        .stdout(Stdio::null())
        .stderr(std::fs::File::create(&log).unwrap())
        .spawn()
        .unwrap();
    let mut status = 0;
    // SAFETY: waiting for our own child by its id, into zeroed out-parameters.
    let mut usage: libc::rusage = unsafe { std::mem::zeroed() };
    let waited = unsafe { libc::wait4(child.id() as i32, &mut status, 0, &mut usage) };
    assert_eq!(waited, child.id() as i32);
    assert!(
        libc::WIFEXITED(status) && libc::WEXITSTATUS(status) == 0,
        "octoftc failed: {}",
        std::fs::read_to_string(&log).unwrap()
    );
    let metrics: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("metrics.json")).unwrap()).unwrap();
    assert_eq!(metrics["run"]["samples"], 3_600_000);
    assert_eq!(metrics["stable"], true);
    let peak = usage.ru_maxrss; // kB on Linux
    // Measured 8.4 MB with the release binary (before streaming: 2.74 GB, 760 bytes a step).
    assert!(
        peak < BOUND_KB,
        "peak resident set {peak} kB, over {BOUND_KB} kB"
    );
    assert!(peak > 1024, "ru_maxrss {peak} kB cannot be a whole process");
}
