//! Memory of a long run: a 1-hour flight (3.6 million steps) with `--trace-every 0` stays
//! under a bound independent of the duration. The bound is checked from the kernel's own
//! accounting of the child's peak resident set (`getrusage(RUSAGE_CHILDREN).ru_maxrss`, the
//! child's VmHWM), so this file holds one test: no other child of this process can set it.

mod common;

use common::{octoftc, stderr};

/// `octoftc run --trace-every 0` at any duration: the target.
const BOUND_KB: i64 = 50 * 1024;

fn peak_child_kb() -> i64 {
    // SAFETY: getrusage on a zeroed struct.
    let mut usage: libc::rusage = unsafe { std::mem::zeroed() };
    assert_eq!(
        unsafe { libc::getrusage(libc::RUSAGE_CHILDREN, &mut usage) },
        0
    );
    usage.ru_maxrss // kB on Linux
}

#[test]
fn an_hour_long_run_without_trace_stays_under_50_mb() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("hour");
    let o = octoftc(&[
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
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let metrics: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("metrics.json")).unwrap()).unwrap();
    assert_eq!(metrics["run"]["samples"], 3_600_000);
    assert_eq!(metrics["stable"], true);
    let peak = peak_child_kb();
    // Measured about 13 MB (before streaming: 2.7 GB, ~760 bytes per step).
    assert!(
        peak < BOUND_KB,
        "peak resident set {peak} kB, over {BOUND_KB} kB"
    );
    assert!(peak > 1024, "ru_maxrss {peak} kB cannot be a whole process");
}
