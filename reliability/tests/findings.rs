//! One regression test per finding of the reliability campaign (docs/reliability.md,
//! "Findings"), each through the C ABI of the FMU binaries as a master would see it.

use reliability::abi;
use reliability::binaries::Which;
use reliability::fmu::Loaded;
use reliability::fuzz::Std;
use reliability::slave::Slave;
use std::sync::mpsc;
use std::time::{Duration, Instant};

/// Run `f` on a thread and fail (instead of hanging the suite) when it does not finish.
fn within(limit: Duration, f: impl FnOnce() + Send + 'static) {
    let (tx, rx) = mpsc::channel();
    let worker = std::thread::spawn(move || {
        f();
        let _ = tx.send(());
    });
    match rx.recv_timeout(limit) {
        Ok(()) => worker.join().expect("worker"),
        Err(mpsc::RecvTimeoutError::Disconnected) => {
            std::panic::resume_unwind(worker.join().expect_err("the worker panicked"))
        }
        Err(mpsc::RecvTimeoutError::Timeout) => panic!("still running after {limit:?}: hung"),
    }
}

fn loaded(which: Which) -> Loaded {
    Loaded::load(which).unwrap_or_else(|e| panic!("{e}"))
}

fn last_error(s: &Slave) -> String {
    s.messages()
        .iter()
        .rev()
        .find(|e| e.status == abi::ERROR || e.status == abi::FATAL)
        .map(|e| e.message.clone())
        .unwrap_or_default()
}

/// F1: a communication step of 1e300 s never returned (usize::MAX RK4 substeps), one of 1e6 s
/// took 1e9 substeps, and f64::MAX made a single NaN substep (fmi2Fatal). Steps longer than
/// 100 s are now an argument error, at once, with the instance unchanged.
#[test]
fn a_huge_communication_step_is_refused_at_once_and_changes_nothing() {
    within(Duration::from_secs(120), || {
        for which in Which::BOTH {
            let fmu = loaded(which);
            let mut s = Slave::new(&fmu, "huge-step", None).unwrap();
            s.initialize(0.0, &[], &[]).unwrap();
            assert_eq!(s.step(1e-3), abi::OK);
            let before = s.state_bytes().unwrap();
            for h in [100.001, 1e3, 1e6, 1e300, f64::MAX] {
                let started = Instant::now();
                assert_eq!(s.step(h), abi::ERROR, "{which:?}, h = {h}");
                assert!(
                    started.elapsed() < Duration::from_secs(1),
                    "{which:?}, h = {h}"
                );
                assert!(
                    last_error(&s).contains("longer than 100 s"),
                    "{}",
                    last_error(&s)
                );
                assert_eq!(s.state_bytes().unwrap(), before, "{which:?}, h = {h}");
            }
            let started = Instant::now();
            assert_eq!(s.step(100.0), abi::OK, "{which:?}: {}", last_error(&s));
            eprintln!(
                "{which:?}: a 100 s step (100 000 substeps) took {:.2} s",
                started.elapsed().as_secs_f64()
            );
            assert_eq!(s.step(1e-3), abi::OK);
        }
    });
}

/// F2: valid-looking rotor coefficients (l = 1e-300: b·l underflows in B_Ω B_Ωᵀ) made
/// `RotorMap::new` panic at fmi2ExitInitializationMode (caught: fmi2Fatal, the instance lost).
/// They are now refused by the parameter validation, naming b, d and l, and the instance stays
/// in initialization mode so the value can be corrected.
#[test]
fn a_singular_rotor_map_is_a_parameter_error_not_a_panic() {
    for which in Which::BOTH {
        let fmu = loaded(which);
        let api = &fmu.api;
        let mut s = Slave::new(&fmu, "rotor-map", None).unwrap();
        let c = s.component();
        unsafe {
            assert_eq!((api.setup_experiment)(c, 0, 0.0, 0.0, 0, 0.0), abi::OK);
            assert_eq!((api.enter_initialization_mode)(c), abi::OK);
        }
        let l = fmu.vr("l");
        for bad in [1e-300, 1e-160] {
            assert_eq!(s.set_real(l, bad), abi::OK);
            assert_eq!(
                unsafe { (api.exit_initialization_mode)(c) },
                abi::ERROR,
                "{which:?}"
            );
            let e = last_error(&s);
            assert!(
                e.contains("rotor map") && e.contains("l = "),
                "{which:?}: {e}"
            );
            assert!(!s.messages().iter().any(|m| m.message.contains("panic")));
        }
        assert_eq!(s.set_real(l, 0.4), abi::OK, "still in initialization mode");
        assert_eq!(unsafe { (api.exit_initialization_mode)(c) }, abi::OK);
        assert_eq!(s.step(1e-3), abi::OK);
    }
}

/// F3: a state that becomes non-finite inside a step (finite but huge inputs or parameters,
/// measurements far outside the envelope) was fmi2Fatal, which loses the instance although the
/// step had been computed on a copy. It is now fmi2Discard with the reason always logged; the
/// instance stays at t_k in stepFailed with its last, finite outputs, and an FMUstate saved
/// earlier restores it.
#[test]
fn a_diverging_step_is_a_discard_at_the_step_start_with_the_reason() {
    // The plant: body rates of 1e200 rad/s overflow the gyroscopic products in one substep.
    let plant = loaded(Which::Plant);
    let mut s = Slave::new(&plant, "diverging-plant", None).unwrap();
    s.initialize(
        0.0,
        &[("x0[10]", 1e200), ("x0[11]", 1e200), ("x0[12]", 1e200)],
        &[],
    )
    .unwrap();
    check_discard(&mut s, "plant state became non-finite");
    // The controller: roll rate held at 1e3 rad/s, observer design A (the measured divergence
    // time is about 20 ms; every command until then is in [0, Omega_max]).
    let ftc = loaded(Which::Ftc);
    let mut s = Slave::new(&ftc, "diverging-ftc", None).unwrap();
    s.initialize(0.0, &[], &[("controller", 1)]).unwrap();
    let (y, cmd) = measurements_and_commands(&ftc);
    let hostile = ROLL_RATE_1E3;
    let mut out = [0.0; 8];
    for k in 0.. {
        assert!(
            k < 1000,
            "the controller did not diverge: the case lost its point"
        );
        assert_eq!(s.set_reals(&y, &hostile), abi::OK);
        let before = s.state_bytes().unwrap();
        let r = s.step_to(1e-3, (k + 1) as f64 * 1e-3);
        if r != abi::OK {
            let after = s.state_bytes().unwrap();
            let payload = |b: &[u8]| b[80..b.len() - 32].to_vec();
            assert!(
                payload(&after) == payload(&before),
                "the model adopted nothing"
            );
            check_discard_status(&mut s, r, "controller state or outputs became non-finite");
            break;
        }
        assert_eq!(s.get_reals(&cmd, &mut out), abi::OK);
        assert!(out.iter().all(|w| (0.0..=800.0).contains(w)), "{out:?}");
    }
}

/// The controller's value references of `y[1..12]` and `Omega_cmd[1..8]`.
fn measurements_and_commands(ftc: &Loaded) -> (Vec<u32>, Vec<u32>) {
    let y = (1..=12).map(|i| ftc.vr(&format!("y[{i}]"))).collect();
    let cmd = (1..=8)
        .map(|i| ftc.vr(&format!("Omega_cmd[{i}]")))
        .collect();
    (y, cmd)
}

/// Measurements that diverge the controller (design A) in about 20 ms: a roll rate of 1e3 rad/s.
const ROLL_RATE_1E3: [f64; 12] = {
    let mut y = [0.0; 12];
    y[9] = 1e3;
    y
};

fn check_discard(s: &mut Slave, reason: &str) {
    let r = s.step(1e-3);
    check_discard_status(s, r, reason);
}

fn check_discard_status(s: &mut Slave, r: i32, reason: &str) {
    assert_eq!(r, abi::DISCARD, "{:?}", s.messages().last());
    let lines: Vec<_> = s
        .messages()
        .into_iter()
        .filter(|e| e.status == abi::DISCARD)
        .collect();
    assert_eq!(
        lines.len(),
        1,
        "one line saying why, with logging off: {lines:?}"
    );
    assert!(
        lines[0].message.starts_with("fmi2DoStep: ") && lines[0].message.contains(reason),
        "{}",
        lines[0].message
    );
    assert_eq!(s.last_successful_time(), (abi::OK, s.time), "stays at t_k");
    // stepFailed: the outputs can be read and are finite; another step is refused.
    let outputs: Vec<u32> = s
        .fmu
        .vars
        .iter()
        .filter(|v| v.causality == fmi2_import::Causality::Output)
        .map(|v| v.vr)
        .collect();
    let mut xs = vec![0.0; outputs.len()];
    assert_eq!(s.get_reals(&outputs, &mut xs), abi::OK);
    assert!(xs.iter().all(|x| x.is_finite()));
    assert_eq!(
        s.step(1e-3),
        abi::ERROR,
        "stepFailed: fmi2DoStep is illegal"
    );
    assert!(last_error(s).contains("Illegal call sequence"));
}

/// F4: finite states can give non-finite outputs (y = x + a sensor bias or drift near f64::MAX). The plant adopted them and the layer's output check made the call
/// fmi2Fatal, at fmi2ExitInitializationMode or after a step. The plant now checks its outputs
/// before adopting anything: at initialization a parameter error naming the output (the instance
/// stays in initialization mode, and a read there fails the same way instead of returning inf);
/// in a step fmi2Discard at t_k.
#[test]
fn non_finite_outputs_are_refused_before_they_are_adopted() {
    let plant = loaded(Which::Plant);
    let api = &plant.api;
    let mut s = Slave::new(&plant, "overflowing-outputs", None).unwrap();
    let c = s.component();
    unsafe {
        assert_eq!((api.setup_experiment)(c, 0, 0.0, 0.0, 0, 0.0), abi::OK);
        assert_eq!((api.enter_initialization_mode)(c), abi::OK);
    }
    assert_eq!(s.set_real(plant.vr("x0[1]"), 1e308), abi::OK);
    assert_eq!(s.set_real(plant.vr("sensor_bias[1]"), 1e308), abi::OK);
    let mut y = [0.0];
    assert_eq!(s.get_reals(&[plant.vr("y[1]")], &mut y), abi::ERROR);
    assert!(
        last_error(&s).contains("`y[1]` would be inf"),
        "{}",
        last_error(&s)
    );
    assert_eq!(unsafe { (api.exit_initialization_mode)(c) }, abi::ERROR);
    assert!(
        last_error(&s).contains("`y[1]` would be inf"),
        "{}",
        last_error(&s)
    );
    // Still in initialization mode: correct it, then drift into overflow at t = 1.2 s.
    assert_eq!(s.set_real(plant.vr("x0[1]"), 0.0), abi::OK);
    assert_eq!(s.set_real(plant.vr("sensor_bias[1]"), 0.0), abi::OK);
    assert_eq!(s.set_real(plant.vr("sensor_drift[1]"), 1.5e308), abi::OK);
    assert_eq!(unsafe { (api.exit_initialization_mode)(c) }, abi::OK);
    assert_eq!(s.step(1.0), abi::OK);
    let r = s.step(0.25);
    check_discard_status(&mut s, r, "the output `y[1]` would be inf");
}

/// F5: the controller's outputs in initialization mode (hover on every rotor) came from its `m`,
/// `g`, `b` unchecked: b = 0 (allowed by the table's min = 0) returned Omega_cmd = +inf with
/// fmi2OK, m = 0 NaN. A read there now fails with the parameter validation message, as the
/// plant's does.
#[test]
fn controller_outputs_before_initialization_never_are_non_finite() {
    let ftc = loaded(Which::Ftc);
    let api = &ftc.api;
    for (name, bad) in [("b", 0.0), ("m", 0.0), ("g", 0.0)] {
        let mut s = Slave::new(&ftc, "init-mode-outputs", None).unwrap();
        let c = s.component();
        unsafe {
            assert_eq!((api.setup_experiment)(c, 0, 0.0, 0.0, 0, 0.0), abi::OK);
            assert_eq!((api.enter_initialization_mode)(c), abi::OK);
        }
        assert_eq!(s.set_real(ftc.vr(name), bad), abi::OK);
        let mut w = [f64::NAN];
        assert_eq!(
            s.get_reals(&[ftc.vr("Omega_cmd[1]")], &mut w),
            abi::ERROR,
            "{name}"
        );
        assert!(
            last_error(&s).contains(&format!("`{name}` = 0")),
            "{}",
            last_error(&s)
        );
        assert_eq!(s.set_real(ftc.vr(name), 1.0), abi::OK);
        assert_eq!(s.get_reals(&[ftc.vr("Omega_cmd[1]")], &mut w), abi::OK);
        assert!(w[0].is_finite() && w[0] > 0.0, "{w:?}");
    }
}

/// F6: `gains_file` is a path a master sets: "/dev/zero" was read to the end, i.e. until the
/// host process was killed for lack of memory (measured: 24 GB resident, then the OOM killer);
/// a FIFO would have blocked forever. Only regular files of at most 1 MiB are read now, so
/// fmi2ExitInitializationMode refuses such a path at once, naming it. The check runs in a child
/// process capped at 3 GB of address space, so a regression fails this test instead of taking
/// the machine's memory.
#[test]
fn a_gains_file_that_never_ends_is_refused_without_reading_it() {
    if std::env::var_os("RELIABILITY_F6_CHILD").is_some() {
        return endless_gains_files_are_refused();
    }
    let so = reliability::binaries::binary(Which::Ftc).unwrap();
    let exe = std::env::current_exe().unwrap();
    let out = std::process::Command::new("sh")
        .arg("-c")
        .arg("ulimit -v 3000000 && exec \"$0\" \"$@\"")
        .arg(&exe)
        .args([
            "a_gains_file_that_never_ends_is_refused_without_reading_it",
            "--exact",
            "--nocapture",
            "--test-threads=1",
        ])
        .env("RELIABILITY_F6_CHILD", "1")
        .env("OCTOFTC_FTC_SO", so)
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success() && stdout.contains("1 passed"),
        "the capped child failed ({}):\n{stdout}\n{}",
        out.status,
        String::from_utf8_lossy(&out.stderr)
    );
}

fn endless_gains_files_are_refused() {
    within(Duration::from_secs(60), || {
        let ftc = loaded(Which::Ftc);
        let api = &ftc.api;
        for path in ["/dev/zero", "/dev/urandom", "/tmp", "file:///dev/zero"] {
            let s = Slave::new(&ftc, "endless-gains", None).unwrap();
            let c = s.component();
            unsafe {
                assert_eq!((api.setup_experiment)(c, 0, 0.0, 0.0, 0, 0.0), abi::OK);
                assert_eq!((api.enter_initialization_mode)(c), abi::OK);
                let vr = ftc.vr("gains_file");
                let value = std::ffi::CString::new(path).unwrap();
                let p = value.as_ptr();
                assert_eq!((api.set_string)(c, &vr, 1, &p), abi::OK);
                assert_eq!((api.exit_initialization_mode)(c), abi::ERROR, "{path}");
            }
            let e = last_error(&s);
            assert!(e.contains("not a regular file"), "{path}: {e}");
        }
    });
}

/// An FMUstate edited and re-signed the way any master could (the SHA-256 checksum detects
/// damage, it is no signature). `edit` gets the whole buffer.
fn resigned(mut b: Vec<u8>, edit: impl FnOnce(&mut Vec<u8>)) -> Vec<u8> {
    edit(&mut b);
    reliability::fuzz::oracle::resign(&mut b);
    b
}

/// fmi2DeSerializeFMUstate, then fmi2SetFMUstate: the status of each.
fn load_state(s: &Slave, bytes: &[u8]) -> (i32, i32) {
    let api = &s.fmu.api;
    let c = s.component();
    let mut st = std::ptr::null_mut();
    let r = unsafe {
        (api.de_serialize_fmu_state)(c, bytes.as_ptr() as *const _, bytes.len(), &mut st)
    };
    if r != abi::OK {
        return (r, r);
    }
    let set = unsafe { (api.set_fmu_state)(c, st) };
    assert_eq!(unsafe { (api.free_fmu_state)(c, &mut st) }, abi::OK);
    (r, set)
}

/// The payload offset of a stored Real: `Store::save` writes every table entry's f64 in table
/// (= value reference) order first, so variable k of the model description is at 80 + 8 k.
fn stored_real_offset(fmu: &Loaded, name: &str) -> usize {
    80 + 8 * fmu.vars.iter().position(|v| v.name == name).unwrap()
}

fn stored_integer_offset(fmu: &Loaded, name: &str) -> usize {
    80 + 8 * fmu.vars.len() + 4 * fmu.vars.iter().position(|v| v.name == name).unwrap()
}

/// F7: the layer's loader checked an FMUstate's envelope (length, magic, version, checksum,
/// GUID, state byte, flags, times), then handed the payload's stored parameters and inputs to
/// the model unchecked, and kept header fields that no call can produce. A re-signed buffer
/// could thus set Omega[1] = NaN, loe[1] = 2, controller = 7, or a NaN stop time. Every stored
/// value must now be one the setter accepts, and the header what fmi2SetupExperiment accepts;
/// either failure is an fmi2Error with the instance unchanged.
#[test]
fn a_resigned_state_cannot_carry_values_the_setters_refuse() {
    for which in Which::BOTH {
        let fmu = loaded(which);
        let mut s = Slave::new(&fmu, "resigned", None).unwrap();
        s.initialize(0.0, &[], &[]).unwrap();
        assert_eq!(s.step(1e-3), abi::OK);
        let good = s.state_bytes().unwrap();
        assert_eq!(
            load_state(&s, &resigned(good.clone(), |_| {})),
            (abi::OK, abi::OK)
        );
        let f64_at =
            |o: usize, x: f64| move |b: &mut Vec<u8>| b[o..o + 8].copy_from_slice(&x.to_le_bytes());
        // Header fields: refused by fmi2DeSerializeFMUstate already.
        for (what, bad) in [
            (
                "NaN stop time",
                resigned(good.clone(), |b| {
                    b[29] |= 2;
                    f64_at(48, f64::NAN)(b)
                }),
            ),
            (
                "tolerance behind a clear flag",
                resigned(good.clone(), f64_at(56, 1e-3)),
            ),
        ] {
            assert_eq!(load_state(&s, &bad).0, abi::ERROR, "{which:?}: {what}");
        }
        // Stored values: refused by fmi2SetFMUstate.
        let (input, bounded, integer) = match which {
            Which::Plant => ("Omega[1]", ("loe[1]", 2.0), ("geometry", 7i32)),
            Which::Ftc => ("y[1]", ("filter_zeta", -1.0), ("controller", 7i32)),
        };
        let cases = [
            (
                format!("{input} = NaN"),
                resigned(
                    good.clone(),
                    f64_at(stored_real_offset(&fmu, input), f64::NAN),
                ),
            ),
            (
                format!("{} = {}", bounded.0, bounded.1),
                resigned(
                    good.clone(),
                    f64_at(stored_real_offset(&fmu, bounded.0), bounded.1),
                ),
            ),
            (
                format!("{} = {}", integer.0, integer.1),
                resigned(good.clone(), |b| {
                    let o = stored_integer_offset(&fmu, integer.0);
                    b[o..o + 4].copy_from_slice(&integer.1.to_le_bytes())
                }),
            ),
        ];
        for (what, bad) in cases {
            let before = s.state_bytes().unwrap();
            assert_eq!(
                load_state(&s, &bad),
                (abi::OK, abi::ERROR),
                "{which:?}: {what}"
            );
            assert!(
                last_error(&s).contains("is not one fmi2Set"),
                "{}",
                last_error(&s)
            );
            assert_eq!(
                s.state_bytes().unwrap(),
                before,
                "{which:?}: {what}: unchanged"
            );
        }
        assert_eq!(s.step(1e-3), abi::OK);
    }
}

/// Offsets of the f64 `x` in the model's snapshot: after the stored parameters and inputs
/// (`Store::save`: 8 + 4 + 1 bytes per table entry), so not the parameter itself.
fn snapshot_offsets(fmu: &Loaded, b: &[u8], x: f64) -> Vec<usize> {
    let from = 80 + 13 * fmu.vars.len();
    let bytes = x.to_le_bytes();
    (from..b.len() - 32 - 8)
        .filter(|&i| b[i..i + 8] == bytes)
        .collect()
}

/// F8: the model snapshots inside an FMUstate (`Plant::save`, `Controller::save`) were parsed
/// but not checked: a re-signed buffer restored a NaN state, a negative or above-Ω_max rotor
/// speed or command, or a plant whose parameters differ from the ones fmi2GetReal shows, all
/// with fmi2OK. Each is now refused (fmi2Error, the instance unchanged).
#[test]
fn a_resigned_state_cannot_restore_what_no_step_produces() {
    let plant = loaded(Which::Plant);
    let mut s = Slave::new(&plant, "resigned-plant", None).unwrap();
    s.initialize(0.0, &[("x0[1]", 1.2345678)], &[]).unwrap();
    let omega: Vec<u32> = (1..=8).map(|i| plant.vr(&format!("Omega[{i}]"))).collect();
    assert_eq!(s.set_reals(&omega, &[451.25; 8]), abi::OK);
    assert_eq!(s.step(1e-3), abi::OK);
    let good = s.state_bytes().unwrap();
    let x = snapshot_offsets(&plant, &good, 1.2345678);
    let speeds = snapshot_offsets(&plant, &good, 451.25);
    let mass = snapshot_offsets(&plant, &good, 1.64);
    assert_eq!(
        (x.len(), speeds.len(), mass.len()),
        (1, 16, 1),
        "the layout this test assumes"
    );
    let cases = [
        ("x = NaN", x[0], f64::NAN),
        ("a motor speed of -1", speeds[0], -1.0),
        ("a command of 801", speeds[15], 801.0),
        ("m = 1.7 in the plant, 1.64 stored", mass[0], 1.7),
    ];
    check_refused(&mut s, &good, &cases);

    let ftc = loaded(Which::Ftc);
    let mut s = Slave::new(&ftc, "resigned-ftc", None).unwrap();
    s.initialize(0.0, &[], &[]).unwrap();
    let good = s.state_bytes().unwrap();
    let hover = s.real("Omega_cmd[1]");
    let commands = snapshot_offsets(&ftc, &good, hover);
    let kp = snapshot_offsets(&ftc, &good, 1.2);
    assert_eq!(
        (commands.len(), kp.len()),
        (8, 1),
        "the layout this test assumes"
    );
    let cases = [
        ("Omega_cmd[1] = NaN", commands[0], f64::NAN),
        ("Omega_cmd[1] = -5", commands[0], -5.0),
        ("Omega_cmd[8] = 900", commands[7], 900.0),
        ("kp = 1.3 in the controller, 1.2 stored", kp[0], 1.3),
    ];
    check_refused(&mut s, &good, &cases);
}

fn check_refused(s: &mut Slave, good: &[u8], cases: &[(&str, usize, f64)]) {
    for &(what, at, x) in cases {
        let before = s.state_bytes().unwrap();
        let bad = resigned(good.to_vec(), |b| {
            b[at..at + 8].copy_from_slice(&x.to_le_bytes())
        });
        let (deserialized, set) = load_state(s, &bad);
        assert_eq!((deserialized, set), (abi::OK, abi::ERROR), "{what}");
        let e = last_error(s);
        assert!(e.contains("FMU state"), "{what}: {e}");
        assert!(
            s.state_bytes().unwrap() == before,
            "{what}: the instance changed"
        );
    }
    assert_eq!(
        load_state(s, good),
        (abi::OK, abi::OK),
        "the unedited state still loads"
    );
}

/// F9: a motor lag tau_motor > 0 faster than about 0.36 ms (dt / τ beyond RK4's stability limit
/// of 2.78 with 1 ms substeps) made the lag diverge: with 0.35 ms and a step of the command to
/// 800 rad/s, Omega_actual reached -1.7e7 rad/s within 100 ms, with fmi2OK; with 0.1 ms it
/// overflowed. Such a lag is now a parameter error (0 or at least 0.5 ms), and the fastest one
/// allowed follows a command step monotonically, inside [0, Omega_max].
#[test]
fn a_motor_lag_too_fast_for_the_substep_is_refused() {
    let plant = loaded(Which::Plant);
    for tau in [3.5e-4, 1e-4, 1e-6] {
        let mut s = Slave::new(&plant, "fast-motor", None).unwrap();
        let e = s.initialize(0.0, &[("tau_motor", tau)], &[]).unwrap_err();
        assert!(e.contains("ExitInitializationMode"), "{e}");
        assert!(last_error(&s).contains("`tau_motor`"), "{}", last_error(&s));
    }
    let mut s = Slave::new(&plant, "fastest-motor", None).unwrap();
    s.initialize(0.0, &[("tau_motor", 5e-4)], &[]).unwrap();
    let omega: Vec<u32> = (1..=8).map(|i| plant.vr(&format!("Omega[{i}]"))).collect();
    let actual = [plant.vr("Omega_actual[1]")];
    assert_eq!(s.set_reals(&omega, &[800.0; 8]), abi::OK);
    let mut previous = s.real("Omega_actual[1]");
    for _ in 0..100 {
        assert_eq!(s.step(1e-3), abi::OK);
        let mut w = [0.0];
        assert_eq!(s.get_reals(&actual, &mut w), abi::OK);
        assert!(w[0] >= previous && w[0] <= 800.0, "{previous} -> {}", w[0]);
        previous = w[0];
    }
    assert!(previous > 799.9, "{previous}");
}

/// F10: a live instance of one FMU passed to the other FMU's functions (a master that mixes up
/// its two handles) was checked by reading a magic word at the offset that field has in the
/// *callee's* instance type: past the end of the smaller plant instance (AddressSanitizer:
/// heap-buffer-overflow in `is_valid`, found by the libFuzzer campaign), and a type confusion
/// whenever the word read happened to be the magic. Every instance now starts with a 16-byte
/// header naming its binary; a foreign one is an fmi2Error (unlogged: the callee has no
/// logger of that instance), and the instance it belongs to is untouched.
#[test]
fn an_instance_of_the_other_fmu_is_refused_and_left_untouched() {
    let plant = loaded(Which::Plant);
    let ftc = loaded(Which::Ftc);
    let mut p = Slave::new(&plant, "victim-plant", None).unwrap();
    p.initialize(0.0, &[], &[]).unwrap();
    let mut c = Slave::new(&ftc, "victim-ftc", None).unwrap();
    c.initialize(0.0, &[], &[]).unwrap();
    for (callee, victim) in [(&ftc, &mut p), (&plant, &mut c)] {
        let api = &callee.api;
        let v = victim.component();
        let before = victim.state_bytes().unwrap();
        let mark = victim.messages().len();
        let mut x = [0.0; 4];
        let vrs = [0u32, 1, 2, 3];
        let mut st = std::ptr::null_mut();
        let statuses = unsafe {
            [
                (api.setup_experiment)(v, 0, 0.0, 0.0, 0, 0.0),
                (api.enter_initialization_mode)(v),
                (api.exit_initialization_mode)(v),
                (api.do_step)(v, 0.0, 1e-3, 1),
                (api.get_real)(v, vrs.as_ptr(), 4, x.as_mut_ptr()),
                (api.set_real)(v, vrs[1..].as_ptr(), 1, x.as_ptr()),
                (api.get_fmu_state)(v, &mut st),
                (api.terminate)(v),
                (api.reset)(v),
                (api.set_debug_logging)(v, 1, 0, std::ptr::null()),
            ]
        };
        unsafe { (api.free_instance)(v) };
        assert!(statuses.iter().all(|s| *s == abi::ERROR), "{statuses:?}");
        assert!(st.is_null());
        assert_eq!(
            victim.messages().len(),
            mark,
            "nothing logged into the victim"
        );
        assert!(
            victim.state_bytes().unwrap() == before,
            "the victim is untouched"
        );
        assert_eq!(victim.step(1e-3), abi::OK, "and alive");
    }
}

/// F11 (found by the stable campaign, seed 2027, `--max-len 8192`): the controller's snapshot
/// carries its gains as TOML text and `Controller::restore` parsed any text that parses. A
/// re-signed FMUstate whose gains text was edited without changing its meaning (here a space
/// before `=` turned into a tab) was accepted, and the state then read back with other bytes
/// (the canonical text), against "a state set reads back byte for byte". The text must now be
/// the canonical form the controller writes; anything else is refused, the instance unchanged.
#[test]
fn a_resigned_state_with_non_canonical_gains_text_is_refused() {
    let fmu = loaded(Which::Ftc);
    let uri = reliability::closed_loop::ftc_resource_uri();
    let mut s = Slave::new(&fmu, "gains-text", Some(&uri)).unwrap();
    s.initialize(0.0, &[], &[]).unwrap();
    assert_eq!(s.step(1e-3), abi::OK);
    let good = s.state_bytes().unwrap();
    // " = " as the snapshot writes text: one little-endian u32 per byte.
    let needle: Vec<u8> = b" = "
        .iter()
        .flat_map(|&c| u32::from(c).to_le_bytes())
        .collect();
    let at = good
        .windows(needle.len())
        .position(|w| w == needle)
        .expect("the gains text in the controller's snapshot");
    let bad = resigned(good.clone(), |b| b[at] = b'\t');
    let (deserialized, set) = load_state(&s, &bad);
    assert_eq!(deserialized, abi::OK, "the envelope is intact");
    assert_eq!(
        set,
        abi::ERROR,
        "accepted; reads back as {} bytes",
        s.state_bytes().unwrap().len()
    );
    let e = last_error(&s);
    assert!(e.contains("FMU state") && e.contains("canonical"), "{e}");
    assert!(s.state_bytes().unwrap() == good, "the instance changed");
    assert_eq!(load_state(&s, &good), (abi::OK, abi::OK));
    assert_eq!(s.step(1e-3), abi::OK);
}

/// F14: after an `fmi3DoStep` that returned `fmi3Discard`, the FMU refused every further
/// `fmi3DoStep` (FMI 2.0's stepFailed, which the FMI 3.0 layer shares). FMI 3.0 §2.2.3: a
/// discard leaves the FMU "in the same state as before the call", and a master may retry with
/// other arguments. The FMI 3.0 instance now stays in Step Mode and takes the retry, which
/// computes, bit for bit, what an instance that never saw the discarded step computes. (This
/// controller is past saving when it diverges, so both discard again; fmi3/tests/abi.rs shows
/// a retry that succeeds.) FMI 2.0 keeps stepFailed, where a retry is an illegal call.
#[test]
fn an_fmi3_discarded_step_leaves_no_trace_and_may_be_retried() {
    const H: f64 = 1e-3;
    let ftc = loaded(Which::Ftc);
    let (y, cmd) = measurements_and_commands(&ftc);
    // F3's case until the controller diverges; then calm.
    let hostile = ROLL_RATE_1E3;
    let calm = [0.0; 12];
    let new = |name: &str, std: Std| {
        let mut s = Slave::new_in(&ftc, name, None, std).unwrap();
        s.initialize(0.0, &[], &[("controller", 1)]).unwrap();
        s
    };
    // Hostile steps until the first discard; `k` steps went through before it.
    let until_discard = |s: &mut Slave| {
        for k in 0..1000 {
            assert_eq!(s.set_reals(&y, &hostile), abi::OK);
            match s.step_to(H, (k + 1) as f64 * H) {
                r if r == abi::DISCARD => return k,
                r => assert_eq!(r, abi::OK, "step {k}"),
            }
        }
        panic!("the controller did not diverge: the case lost its point");
    };
    let next = |k: usize| (k + 1) as f64 * H;

    let mut retried = new("retried", Std::Fmi3);
    let k = until_discard(&mut retried);
    let said = |s: &Slave| {
        s.messages()
            .iter()
            .rev()
            .find(|m| m.status == abi::DISCARD)
            .map(|m| m.message.clone())
            .unwrap_or_default()
    };
    assert!(
        said(&retried).contains("(state Step Mode: the step may be retried)"),
        "{}",
        said(&retried)
    );
    assert_eq!(
        retried.set_reals(&y, &calm),
        abi::OK,
        "inputs are settable in Step Mode"
    );
    let retry = retried.step_to(H, next(k));
    assert_ne!(
        retry,
        abi::ERROR,
        "the retry was refused: {}",
        last_error(&retried)
    );

    let mut never = new("never-discarded", Std::Fmi3);
    for j in 0..k {
        assert_eq!(never.set_reals(&y, &hostile), abi::OK);
        assert_eq!(never.step_to(H, next(j)), abi::OK);
    }
    assert_eq!(never.set_reals(&y, &calm), abi::OK);
    assert_eq!(
        never.step_to(H, next(k)),
        retry,
        "the retry and a first try differ"
    );

    let (mut a, mut b) = ([0.0; 8], [0.0; 8]);
    assert_eq!(retried.get_reals(&cmd, &mut a), abi::OK);
    assert_eq!(never.get_reals(&cmd, &mut b), abi::OK);
    assert_eq!(a.map(f64::to_bits), b.map(f64::to_bits), "Omega_cmd");
    // The model state itself (the serialized FMUstate without its header and checksum).
    let payload = |b: Vec<u8>| b[80..b.len() - 32].to_vec();
    assert!(
        payload(retried.state_bytes().unwrap()) == payload(never.state_bytes().unwrap()),
        "the discarded step left a trace in the model state"
    );

    // FMI 2.0: stepFailed, from which neither the inputs nor a step are accepted.
    let mut fmi2 = new("fmi2", Std::Fmi2);
    assert_eq!(
        until_discard(&mut fmi2),
        k,
        "the same step discards through FMI 2.0"
    );
    assert_eq!(fmi2.set_reals(&y, &calm), abi::ERROR);
    assert_eq!(fmi2.step_to(H, next(k)), abi::ERROR);
    assert!(
        last_error(&fmi2).contains("Illegal call sequence"),
        "{}",
        last_error(&fmi2)
    );
}

/// F15: the generated FMUs of a system file read `resources/system.toml` (and the controller
/// `resources/gains.toml`) from the master's resource location at instantiation with an
/// unbounded read: a FIFO there blocked fmi2Instantiate forever, and a link to `/dev/zero` was
/// read until the address space ran out (1 GB in 1 s under `ulimit -v 2000000`; without a
/// limit, the host's memory). Both files are now read as `synth` reads them (a regular file of
/// at most `lipsys`'s bound, its kind checked before it is opened): the instantiation returns
/// NULL at once with the reason logged, through both ABIs.
#[cfg(unix)]
#[test]
fn a_resources_file_that_never_ends_is_refused_without_reading_it() {
    within(Duration::from_secs(60), || {
        let files = reliability::binaries::system_files();
        let dir = tempfile::tempdir().unwrap();
        let system = std::fs::read(&files.system).unwrap();
        let gains = std::fs::read(&files.gains).unwrap();
        // (directory, file replaced by something that never ends, how it never ends)
        let mut cases = Vec::new();
        for (k, (endless, kind)) in [
            ("system.toml", "fifo"),
            ("system.toml", "zero"),
            ("gains.toml", "fifo"),
            ("gains.toml", "zero"),
            ("system.toml", "dir"),
        ]
        .into_iter()
        .enumerate()
        {
            let d = dir.path().join(format!("case{k}"));
            std::fs::create_dir(&d).unwrap();
            for (name, text) in [("system.toml", &system), ("gains.toml", &gains)] {
                if name != endless {
                    std::fs::write(d.join(name), text).unwrap();
                }
            }
            let target = d.join(endless);
            match kind {
                "fifo" => assert!(
                    std::process::Command::new("mkfifo")
                        .arg(&target)
                        .status()
                        .unwrap()
                        .success()
                ),
                "zero" => std::os::unix::fs::symlink("/dev/zero", &target).unwrap(),
                _ => std::fs::create_dir(&target).unwrap(),
            }
            cases.push((d, endless));
        }
        for std in Std::BOTH {
            for which in Which::BOTH {
                let fmu = Loaded::load_system(which, files).unwrap();
                for (d, endless) in &cases {
                    if which == Which::Plant && *endless == "gains.toml" {
                        continue; // the plant reads no gains
                    }
                    let started = Instant::now();
                    let location = format!("file://{}/", d.display());
                    let e = Slave::new_in(&fmu, "endless", Some(&location), std)
                        .err()
                        .unwrap_or_else(|| panic!("{std:?} {which:?} {d:?} was accepted"));
                    assert!(
                        e.contains("not a regular file"),
                        "{std:?} {which:?} {d:?}: {e}"
                    );
                    assert!(started.elapsed() < Duration::from_secs(2), "{d:?}");
                }
            }
        }
    });
}

/// F16 (found by `fuzz-campaign --fmus system --std both --seed 2026 --seconds 300`, FMI 2.0
/// program 359 501): the generated controller with setpoints of ±f64::MAX (`r.theta_m`,
/// `r.theta_l` of the flexible-joint robot) returned fmi2Fatal at ExitInitializationMode ("non-finite
/// value NaN of \"u\" after initialization", the layer's last guard): A x_r overflowed, so the
/// equilibrium check compared a NaN residual with an infinite tolerance, which never fails, and
/// u_ff = NaN was taken for the input that holds the setpoint. `lipsys::equilibrium` now
/// refuses a setpoint whose residual overflows ("beyond what f64 represents"), so the FMU
/// returns fmi2Error naming it and stays in initialization mode, where a sane setpoint is
/// accepted — through both ABIs.
#[test]
fn a_setpoint_beyond_f64_is_a_parameter_error_not_a_fatal() {
    let files = reliability::binaries::system_files();
    let location = format!("file://{}/", files.resources.display());
    let fmu = Loaded::load_system(Which::Ftc, files).unwrap();
    let setpoints: Vec<String> = fmu
        .vars
        .iter()
        .filter(|v| v.name.starts_with("r."))
        .map(|v| v.name.clone())
        .collect();
    assert!(setpoints.len() >= 2, "{setpoints:?}");
    let huge = [f64::MAX, -f64::MAX];
    for std in Std::BOTH {
        for (k, name) in setpoints.iter().enumerate() {
            for x in huge {
                let other = &setpoints[(k + 2) % setpoints.len()];
                let mut s = Slave::new_in(&fmu, "huge-setpoint", Some(&location), std).unwrap();
                let e = s
                    .initialize(0.0, &[(name.as_str(), x), (other.as_str(), x)], &[])
                    .expect_err("a setpoint beyond f64 was accepted");
                assert!(e.contains("fmi2Error"), "{std:?} {name} = {x}: {e}");
                let reason = last_error(&s);
                assert!(
                    reason.contains("beyond what f64 represents"),
                    "{std:?} {name} = {x}: {reason}"
                );
                assert!(
                    s.messages().iter().all(|m| m.status != abi::FATAL),
                    "{std:?}"
                );
                // Still in initialization mode: a sane setpoint initialises.
                for n in [name, other] {
                    assert_eq!(s.set_real(fmu.vr(n), 0.0), abi::OK, "{std:?} {n}");
                }
                let c = s.component();
                // SAFETY: `c` is the live instance of `s`.
                let r = unsafe { fmu.abi(std).exit_initialization_mode(c) };
                assert_eq!(r, abi::OK, "{std:?}: {:?}", s.messages().last());
            }
        }
    }
}
