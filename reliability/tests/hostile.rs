//! Numerical hostility (issue 6, item 2; docs/reliability.md, "Hostile inputs"): inputs that
//! drive the plant out of its envelope, and measurements no flight produces fed to the
//! controller, through the C ABI as a master would send them.
//!
//! The invariant of every case: the plant never outputs a non-finite value with fmi2OK (it
//! keeps integrating, or stops with fmi2Discard/fmi2Error and a logged reason), and every
//! `Omega_cmd` the controller returns is finite and in [0, Omega_max]. Each case also asserts
//! the physical outcome it should have, and prints one `HOSTILE |` row with what was measured
//! (the table in docs/reliability.md: `cargo test -p reliability --test hostile -- --nocapture`).
//!
//! Every case runs through both C ABIs of the binaries, FMI 2.0 and FMI 3.0 (`Slave::new_in`),
//! and the FMI 3.0 run must measure exactly what the FMI 2.0 run does: the same statuses at the
//! same steps and the same outputs, bit for bit.

use reliability::abi;
use reliability::binaries::Which;
use reliability::closed_loop::{self, Loop};
use reliability::fmu::Loaded;
use reliability::fuzz::Std;
use reliability::slave::Slave;
use sim::Scenario;
use sim::fmu_names::{PLANT_OUTPUTS, names};

const H: f64 = 1e-3;
/// Default Omega_max of both FMUs (modelDescription/*.xml).
const OMEGA_MAX: f64 = 800.0;
/// Default g of the plant.
const G: f64 = 9.81;

fn loaded(which: Which) -> Loaded {
    Loaded::load(which).unwrap_or_else(|e| panic!("{e}"))
}

fn row(case: &str, outcome: &str) {
    eprintln!("HOSTILE | {case} | {outcome} |");
}

/// The last message logged with a non-OK status (the reason of a refusal).
fn reason(s: &Slave) -> String {
    s.messages()
        .iter()
        .rev()
        .find(|e| e.status != abi::OK && e.status != abi::WARNING)
        .map(|e| e.message.clone())
        .unwrap_or_default()
}

/// How a held-input run ended.
#[derive(Debug, PartialEq)]
enum End {
    /// Every step returned fmi2OK.
    Completed,
    /// fmi2Discard or fmi2Error at `t` (the step's start) with its logged reason.
    Stopped { status: i32, t: f64, reason: String },
}

/// An FMI 3.0 message in FMI 2.0's words: its function and state names (after a discard FMI
/// 3.0 stays in Step Mode, where FMI 2.0 is in stepFailed).
fn fmi2_words(m: &str) -> String {
    m.replace("Step Mode: the step may be retried", "stepFailed")
        .replace("fmi3", "fmi2")
}

impl End {
    /// The same end with the FMI 3.0 function names of its reason as FMI 2.0's (the one
    /// thing an FMI 3.0 run may say differently).
    fn in_fmi2_words(&self) -> End {
        match self {
            End::Completed => End::Completed,
            End::Stopped { status, t, reason } => End::Stopped {
                status: *status,
                t: *t,
                reason: fmi2_words(reason),
            },
        }
    }

    fn describe(&self, steps: usize) -> String {
        match self {
            End::Completed => format!("{steps} steps fmi2OK"),
            End::Stopped { status, t, reason } => format!(
                "{} at t = {t:.3} s after {steps} fmi2OK steps: \"{reason}\"",
                abi::status_name(*status)
            ),
        }
    }
}

/// A non-OK step must be Discard or Error with a reason, leave the outputs of t_k finite,
/// and (for Discard) report t_k as the last successful time.
fn stopped(s: &mut Slave, out_vrs: &[u32], status: i32) -> End {
    assert!(
        status == abi::DISCARD || status == abi::ERROR,
        "a hostile step returned {}: {:?}",
        abi::status_name(status),
        s.messages().last()
    );
    let why = reason(s);
    assert!(
        !why.is_empty(),
        "{} without a logged reason",
        abi::status_name(status)
    );
    let mut out = vec![0.0; out_vrs.len()];
    assert_eq!(s.get_reals(out_vrs, &mut out), abi::OK);
    assert!(
        out.iter().all(|x| x.is_finite()),
        "outputs after a refused step"
    );
    if status == abi::DISCARD {
        // The FMU's clock is the end of its last step, t_{k-1} + h; the master's is k·h. They
        // agree to SPEC §9's clock tolerance, not always to the bit (which one a run hits
        // depends on the step it stops at).
        let (r, t) = s.last_successful_time();
        assert_eq!(r, abi::OK, "fmi2GetRealStatus(fmi2LastSuccessfulTime)");
        assert!(
            (t - s.time).abs() <= 1e-9 * s.time.abs().max(1.0),
            "last successful time {t} is not t_k = {}",
            s.time
        );
    }
    End::Stopped {
        status,
        t: s.time,
        reason: why,
    }
}

/// What a plant run measured.
#[derive(Debug, PartialEq)]
struct PlantRun {
    end: End,
    steps: usize,
    /// x_true[1..12] at the end.
    x: Vec<f64>,
    /// Largest |φ| and |θ| seen.
    max_tilt: f64,
    /// Range of Omega_actual seen.
    omega_range: (f64, f64),
    /// Every step's outputs, for comparisons between runs.
    outputs: Vec<u64>,
}

/// The plant alone with `params`, its rotor commands held at `omega` for `seconds`; every
/// output after every fmi2OK step must be finite.
fn hold_plant(params: &[(&str, f64)], omega: [f64; 8], seconds: f64) -> PlantRun {
    let fmi2 = hold_plant_in(Std::Fmi2, params, omega, seconds);
    let mut fmi3 = hold_plant_in(Std::Fmi3, params, omega, seconds);
    fmi3.end = fmi3.end.in_fmi2_words();
    assert_eq!(fmi3, fmi2, "the FMI 3.0 run differs from the FMI 2.0 run");
    fmi2
}

fn hold_plant_in(std: Std, params: &[(&str, f64)], omega: [f64; 8], seconds: f64) -> PlantRun {
    let fmu = loaded(Which::Plant);
    let mut s = Slave::new_in(&fmu, "hostile-plant", None, std).unwrap();
    s.initialize(0.0, params, &[]).unwrap();
    let omega_vrs = closed_loop::vrs(&fmu, &names(&[("Omega", 8)]));
    let out_names = names(&PLANT_OUTPUTS);
    let out_vrs = closed_loop::vrs(&fmu, &out_names);
    let x_at = out_names.iter().position(|n| n == "x_true[1]").unwrap();
    let w_at = out_names
        .iter()
        .position(|n| n == "Omega_actual[1]")
        .unwrap();
    let mut out = vec![0.0; out_vrs.len()];
    let mut run = PlantRun {
        end: End::Completed,
        steps: 0,
        x: Vec::new(),
        max_tilt: 0.0,
        omega_range: (f64::INFINITY, f64::NEG_INFINITY),
        outputs: Vec::new(),
    };
    let n = (seconds / H).round() as usize;
    for k in 0..n {
        assert_eq!(
            s.set_reals(&omega_vrs, &omega),
            abi::OK,
            "{:?}",
            s.messages().last()
        );
        let r = s.step_to(H, (k + 1) as f64 * H);
        if r != abi::OK {
            run.end = stopped(&mut s, &out_vrs, r);
            break;
        }
        run.steps += 1;
        assert_eq!(s.get_reals(&out_vrs, &mut out), abi::OK);
        if let Some(i) = out.iter().position(|x| !x.is_finite()) {
            panic!(
                "fmi2OK with {} = {} at t = {}",
                out_names[i], out[i], s.time
            );
        }
        run.max_tilt = run
            .max_tilt
            .max(out[x_at + 3].abs())
            .max(out[x_at + 4].abs());
        for w in &out[w_at..w_at + 8] {
            run.omega_range = (run.omega_range.0.min(*w), run.omega_range.1.max(*w));
        }
        run.outputs.extend(out.iter().map(|x| x.to_bits()));
    }
    run.x = out[x_at..x_at + 12].to_vec();
    run
}

#[test]
fn rotors_stopped_for_five_seconds_is_a_free_fall() {
    let run = hold_plant(&[], [0.0; 8], 5.0);
    assert_eq!(run.end, End::Completed);
    // The default motor is ideal (tau_motor = 0) and there is no drag: the rotors stop at
    // once and the plant falls as ½ g t² (RK4 is exact on a quadratic).
    let ideal = -0.5 * G * 25.0;
    let z = run.x[2];
    assert!(
        (z - ideal).abs() < 1e-6 * ideal.abs(),
        "z = {z}, ideal {ideal}"
    );
    assert!(run.omega_range.0 >= 0.0 && run.omega_range.1 <= OMEGA_MAX);
    row(
        "plant: all Omega = 0 held 5 s",
        &format!(
            "{}; free fall, z(5 s) = {z:.2} m (½ g t² = {ideal:.2} m), every output finite",
            run.end.describe(run.steps)
        ),
    );
}

#[test]
fn rotors_at_full_speed_for_five_seconds_climb_and_commands_above_the_limit_are_clamped() {
    let full = hold_plant(&[], [OMEGA_MAX; 8], 5.0);
    assert_eq!(full.end, End::Completed);
    // Thrust 8 b Ω_max² = m g (Ω_max / Ω_hover)²: a net climb of g ((Ω_max/Ω_hover)² − 1).
    let hover = 448.447_321_321_022_f64;
    let ideal = 0.5 * G * ((OMEGA_MAX / hover).powi(2) - 1.0) * 25.0;
    let z = full.x[2];
    assert!((z - ideal).abs() < 1e-6 * ideal, "z = {z}, ideal {ideal}");
    assert!(full.omega_range.1 <= OMEGA_MAX);
    row(
        "plant: all Omega = Omega_max held 5 s",
        &format!(
            "{}; climb, z(5 s) = {z:.1} m (ideal {ideal:.1} m), Omega_actual ≤ {OMEGA_MAX}",
            full.end.describe(full.steps)
        ),
    );
    // A command of 1e6 rad/s (or f64::MAX) is held at Omega_max: the same flight, bit for bit.
    for above in [1e6, f64::MAX] {
        let clamped = hold_plant(&[], [above; 8], 5.0);
        assert_eq!(clamped.end, End::Completed);
        assert!(clamped.outputs == full.outputs, "Omega = {above:e}");
    }
    row(
        "plant: all Omega = 1e6 and f64::MAX held 5 s",
        "5000 steps fmi2OK; clamped to Omega_max: outputs bit-identical to the Omega_max run",
    );
}

#[test]
fn a_sustained_differential_command_tumbles_the_plant_past_90_degrees_with_finite_outputs() {
    // Rotors 1–4 at Omega_max, 5–8 stopped: a large roll/pitch torque held for 5 s.
    let mut omega = [0.0; 8];
    omega[..4].fill(OMEGA_MAX);
    let run = hold_plant(&[], omega, 5.0);
    assert_eq!(run.end, End::Completed);
    assert!(
        run.max_tilt > std::f64::consts::FRAC_PI_2,
        "{}",
        run.max_tilt
    );
    row(
        "plant: rotors 1–4 at Omega_max, 5–8 at 0, held 5 s",
        &format!(
            "{}; tumbles: max |φ|,|θ| = {:.0} rad, |p|,|q|,|r| ≤ {:.0} rad/s at 5 s, every output finite",
            run.end.describe(run.steps),
            run.max_tilt,
            run.x[9..12].iter().fold(0.0_f64, |m, x| m.max(x.abs()))
        ),
    );
}

#[test]
fn an_initial_attitude_past_90_degrees_keeps_integrating() {
    let hover = [448.447_321_321_022; 8];
    for (phi, theta) in [
        (0.0, std::f64::consts::FRAC_PI_2),
        (0.0, 1.7),
        (2.0, 0.0),
        (std::f64::consts::PI, 0.0),
    ] {
        let run = hold_plant(&[("x0[4]", phi), ("x0[5]", theta)], hover, 2.0);
        assert_eq!(run.end, End::Completed);
        // The body rates stay zero under equal rotor speeds; the thrust points sideways or
        // down, so the plant falls.
        assert!(run.x[9..12].iter().all(|w| w.abs() < 1e-9), "{:?}", run.x);
        assert!(run.x[2] < 0.0, "z = {}", run.x[2]);
        row(
            &format!("plant: x0 φ = {phi:.4}, θ = {theta:.4} rad, hover commands held 2 s"),
            &format!(
                "{}; attitude held, thrust off vertical: z(2 s) = {:.2} m, every output finite",
                run.end.describe(run.steps),
                run.x[2]
            ),
        );
    }
}

#[test]
fn non_finite_and_negative_rotor_commands_are_refused_at_the_setter() {
    for std in Std::BOTH {
        rotor_commands_refused(std);
    }
}

fn rotor_commands_refused(std: Std) {
    let fmu = loaded(Which::Plant);
    let mut s = Slave::new_in(&fmu, "hostile-omega", None, std).unwrap();
    s.initialize(0.0, &[], &[]).unwrap();
    let vr = fmu.vr("Omega[1]");
    let before = s.real("Omega[1]");
    for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY, -1.0, -f64::MAX] {
        assert_eq!(s.set_real(vr, bad), abi::ERROR, "Omega[1] = {bad}");
        assert!(reason(&s).contains("Omega[1]"), "{}", reason(&s));
        assert_eq!(s.real("Omega[1]").to_bits(), before.to_bits());
    }
    assert_eq!(s.step(H), abi::OK, "the instance stays usable");
    row(
        &format!(
            "plant ({}): Omega[1] = NaN, ±inf, -1, -f64::MAX",
            std.name()
        ),
        &format!(
            "Error at the setter naming Omega[1] (\"{}\"), value unchanged, next step OK",
            reason(&s)
        ),
    );
}

/// The closed loop with `scenario`'s faults for `seconds`: every plant output finite, every
/// command in [0, Omega_max]; returns how it ended, the largest tilt and the final altitude.
fn closed_loop_case(scenario: Scenario, controller: i32, seconds: f64) -> (String, f64, f64) {
    let fmi2 = closed_loop_case_in(Std::Fmi2, scenario, controller, seconds);
    let fmi3 = closed_loop_case_in(Std::Fmi3, scenario, controller, seconds);
    assert_eq!(
        (
            &fmi2_words(&fmi3.0),
            fmi3.1.to_bits(),
            fmi3.2.to_bits(),
            fmi3.3
        ),
        (&fmi2.0, fmi2.1.to_bits(), fmi2.2.to_bits(), fmi2.3),
        "the FMI 3.0 loop differs from the FMI 2.0 loop (every step's outputs are in the digest)"
    );
    (fmi2.0, fmi2.1, fmi2.2)
}

fn closed_loop_case_in(
    std: Std,
    scenario: Scenario,
    controller: i32,
    seconds: f64,
) -> (String, f64, f64, [u8; 32]) {
    let plant = loaded(Which::Plant);
    let ftc = loaded(Which::Ftc);
    let mut l = Loop::new_in(&plant, &ftc, "hostile-loop", scenario, &[], controller, std).unwrap();
    let n = (seconds / l.h).round() as u64;
    let mut max_tilt = 0.0_f64;
    let mut end = format!("{n} steps fmi2OK");
    for _ in 0..n {
        if let Err(stop) = l.step() {
            assert!(
                stop.status == abi::DISCARD || stop.status == abi::ERROR,
                "{stop:?}"
            );
            assert!(!stop.reason.is_empty(), "{stop:?}");
            end = format!(
                "{} {} at t = {:.3} s: \"{}\"",
                stop.side,
                abi::status_name(stop.status),
                stop.time,
                stop.reason
            );
            break;
        }
        assert!(
            l.plant_out.iter().all(|x| x.is_finite()),
            "t = {}",
            l.time()
        );
        for w in l.omega_cmd() {
            assert!(
                w.is_finite() && (0.0..=OMEGA_MAX).contains(w),
                "Omega_cmd = {w} at t = {}",
                l.time()
            );
        }
        max_tilt = max_tilt.max(l.x_true()[3].abs()).max(l.x_true()[4].abs());
    }
    (end, max_tilt, l.x_true()[2], l.digest())
}

#[test]
fn a_dead_rotor_pair_adjacent_or_opposite_keeps_every_command_in_range() {
    for scenario in [Scenario::RotorLoss2Adjacent, Scenario::RotorLoss2Opposite] {
        for controller in 0..=4 {
            let (end, tilt, z) = closed_loop_case(scenario, controller, 12.0);
            row(
                &format!(
                    "closed loop: {} (rotor_loe = 1 from 5 s), controller {controller}, 12 s",
                    scenario.name()
                ),
                &format!(
                    "{end}; max |φ|,|θ| = {tilt:.3} rad, z(end) = {z:.2} m; Omega_cmd in [0, 800]"
                ),
            );
        }
    }
}

/// The controller with the measurements held at `y` for `seconds`.
fn hold_controller(controller: i32, y: [f64; 12], seconds: f64) -> (End, usize, (f64, f64)) {
    let fmi2 = hold_controller_in(Std::Fmi2, controller, y, seconds);
    let fmi3 = hold_controller_in(Std::Fmi3, controller, y, seconds);
    // F13: the FMI 3.0 reason speaks FMI 3.0 (its function and state names).
    if let End::Stopped { reason, .. } = &fmi3.0 {
        assert!(
            !reason.contains("fmi2") && !reason.contains("stepFailed"),
            "an FMI 3.0 reason in FMI 2.0 words: {reason}"
        );
    }
    assert_eq!(
        fmi3.0.in_fmi2_words(),
        fmi2.0,
        "controller {controller}, y = {y:?}: FMI 3.0 vs FMI 2.0"
    );
    assert_eq!(fmi3.1, fmi2.1);
    assert_eq!(
        (fmi3.2.0.to_bits(), fmi3.2.1.to_bits()),
        (fmi2.2.0.to_bits(), fmi2.2.1.to_bits())
    );
    fmi2
}

fn hold_controller_in(
    std: Std,
    controller: i32,
    y: [f64; 12],
    seconds: f64,
) -> (End, usize, (f64, f64)) {
    let fmu = loaded(Which::Ftc);
    let uri = closed_loop::ftc_resource_uri();
    let mut s = Slave::new_in(&fmu, "hostile-ftc", Some(&uri), std).unwrap();
    s.initialize(0.0, &[], &[("controller", controller)])
        .unwrap();
    let y_vrs = closed_loop::vrs(&fmu, &names(&[("y", 12)]));
    let cmd_vrs = closed_loop::vrs(&fmu, &names(&[("Omega_cmd", 8)]));
    let mut cmd = [0.0; 8];
    let mut range = (f64::INFINITY, f64::NEG_INFINITY);
    let n = (seconds / H).round() as usize;
    for k in 0..n {
        assert_eq!(
            s.set_reals(&y_vrs, &y),
            abi::OK,
            "{:?}",
            s.messages().last()
        );
        let r = s.step_to(H, (k + 1) as f64 * H);
        if r != abi::OK {
            return (stopped(&mut s, &cmd_vrs, r), k, range);
        }
        assert_eq!(s.get_reals(&cmd_vrs, &mut cmd), abi::OK);
        for w in cmd {
            assert!(
                w.is_finite() && (0.0..=OMEGA_MAX).contains(&w),
                "controller {controller}, y = {y:?}: Omega_cmd = {w} at t = {}",
                s.time
            );
            range = (range.0.min(w), range.1.max(w));
        }
    }
    (End::Completed, n, range)
}

#[test]
fn hostile_measurements_never_make_the_controller_command_out_of_range() {
    let mut past_90 = [0.0; 12];
    past_90[3] = 2.0; // φ
    past_90[4] = 1.7; // θ
    let mut upside_down = [0.0; 12];
    upside_down[3] = std::f64::consts::PI;
    let mut far = [0.0; 12];
    far[..3].fill(1e6); // 1000 km away
    let cases: [(&str, [f64; 12]); 5] = [
        ("φ = 2.0, θ = 1.7 rad (past 90°)", past_90),
        ("φ = π (upside down)", upside_down),
        ("position 1e6 m on x, y, z", far),
        ("every channel 1e6", [1e6; 12]),
        ("every channel 1e300", [1e300; 12]),
    ];
    for (what, y) in cases {
        for controller in 0..=4 {
            let (end, steps, range) = hold_controller(controller, y, 3.0);
            let saturated = if range.0 <= range.1 {
                format!("Omega_cmd in [{:.1}, {:.1}]", range.0, range.1)
            } else {
                "no command after the first step".into()
            };
            row(
                &format!("controller {controller}: y held at {what}, 3 s"),
                &format!("{}; {saturated}", end.describe(steps)),
            );
        }
    }
}

#[test]
fn non_finite_measurements_are_refused_at_the_setter() {
    for std in Std::BOTH {
        measurements_refused(std);
    }
}

fn measurements_refused(std: Std) {
    let fmu = loaded(Which::Ftc);
    let uri = closed_loop::ftc_resource_uri();
    let mut s = Slave::new_in(&fmu, "hostile-nan", Some(&uri), std).unwrap();
    s.initialize(0.0, &[], &[]).unwrap();
    assert_eq!(s.step(H), abi::OK);
    for name in ["y[1]", "y[4]", "y[12]", "ref[3]"] {
        let vr = fmu.vr(name);
        let before = s.real(name);
        for bad in [f64::NAN, -f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            assert_eq!(s.set_real(vr, bad), abi::ERROR, "{name} = {bad}");
            assert!(reason(&s).contains(name), "{}", reason(&s));
            assert_eq!(s.real(name).to_bits(), before.to_bits());
        }
    }
    assert_eq!(s.step(H), abi::OK, "the instance stays usable");
    let cmd: Vec<f64> = (1..=8)
        .map(|i| s.real(&format!("Omega_cmd[{i}]")))
        .collect();
    assert!(cmd.iter().all(|w| (0.0..=OMEGA_MAX).contains(w)), "{cmd:?}");
    row(
        &format!(
            "controller ({}): y[1], y[4], y[12], ref[3] = ±NaN, ±inf",
            std.name()
        ),
        &format!(
            "Error at the setter naming the variable (\"{}\"), value unchanged, next step OK",
            reason(&s)
        ),
    );
}
