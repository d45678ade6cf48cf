//! Threads and soak (issue 6, item 3; docs/reliability.md, "Threads and soak").

use reliability::binaries::Which;
use reliability::closed_loop::Loop;
use reliability::fmu::Loaded;
use reliability::fuzz::Std;
use sim::Scenario;
use std::process::Command;
use std::sync::Barrier;

/// Simulated seconds of each closed loop: the whole actuator_sensor scenario (25 s) and as
/// long again in steady flight.
const SECONDS: f64 = 60.0;

fn loaded(which: Which) -> Loaded {
    Loaded::load(which).unwrap_or_else(|e| panic!("{e}"))
}

/// The digest of every step's outputs of one closed loop with controller `code`.
fn run(plant: &Loaded, ftc: &Loaded, name: &str, code: i32, barrier: Option<&Barrier>) -> [u8; 32] {
    let mut l = Loop::new_in(
        plant,
        ftc,
        name,
        Scenario::ActuatorSensor,
        &[],
        code,
        Std::Fmi2,
    )
    .unwrap_or_else(|e| panic!("{name}: {e}"));
    // All threads start stepping together, so their steps interleave.
    if let Some(b) = barrier {
        b.wait();
    }
    let n = (SECONDS / l.h).round() as u64;
    for _ in 0..n {
        l.step().unwrap_or_else(|e| panic!("{name}: {e:?}"));
    }
    l.digest()
}

/// Four plant and four controller instances of the same two loaded binaries, stepped in closed
/// loop from four threads at once (controllers 0, 1, 2 and 0 again), give every step's
/// outputs bit for bit as the serial runs do: no state is shared between instances.
#[test]
fn concurrent_closed_loops_are_bit_identical_to_the_serial_runs() {
    let plant = loaded(Which::Plant);
    let ftc = loaded(Which::Ftc);
    let codes = [0, 1, 2, 0];
    let serial: Vec<[u8; 32]> = codes
        .iter()
        .map(|&c| run(&plant, &ftc, &format!("serial-{c}"), c, None))
        .collect();
    assert_ne!(
        serial[0], serial[1],
        "different controllers fly differently"
    );
    assert_eq!(serial[0], serial[3], "the serial run is deterministic");
    let barrier = Barrier::new(codes.len());
    let concurrent: Vec<[u8; 32]> = std::thread::scope(|scope| {
        let handles: Vec<_> = codes
            .iter()
            .enumerate()
            .map(|(i, &c)| {
                let (plant, ftc, barrier) = (&plant, &ftc, &barrier);
                scope.spawn(move || run(plant, ftc, &format!("thread-{i}"), c, Some(barrier)))
            })
            .collect();
        handles
            .into_iter()
            .map(|h| h.join().expect("a loop thread"))
            .collect()
    });
    assert_eq!(concurrent, serial);
}

/// The soak binary's short version (60 simulated seconds, about a second in the debug build):
/// within the envelope, memory reported, no growth.
#[test]
fn a_short_soak_stays_within_the_envelope_without_memory_growth() {
    let out = Command::new(env!("CARGO_BIN_EXE_soak"))
        .args(["--seconds", "60", "--report-every", "20"])
        .output()
        .expect("run soak");
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{stdout}\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(stdout.contains("60000 steps in"), "{stdout}");
    let reports = stdout.lines().filter(|l| l.starts_with("t = ")).count();
    assert_eq!(reports, 3, "a report every 20 s: {stdout}");
    for line in ["memory at start: VmRSS", "memory at end: VmRSS", "VmHWM +"] {
        assert!(stdout.contains(line), "{line}: {stdout}");
    }
    assert!(stdout.contains("soak: within the envelope"), "{stdout}");
}

/// Bad arguments name the argument and exit with status 2.
#[test]
fn soak_refuses_bad_arguments_by_name() {
    for (args, name) in [
        (&["--seconds", "-5"][..], "--seconds"),
        (&["--scenario", "loop_the_loop"][..], "--scenario"),
        (&["--controller", "7"][..], "--controller"),
    ] {
        let out = Command::new(env!("CARGO_BIN_EXE_soak"))
            .args(args)
            .output()
            .unwrap();
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {stderr}");
        assert!(stderr.contains(name), "{args:?}: {stderr}");
    }
}
