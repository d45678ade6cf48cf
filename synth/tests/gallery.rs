//! The examples of examples/systems/, each designed by `synth design --system`'s defaults and
//! flown natively (RK4, 1 ms) with `lipsys`'s plant and controller in SPEC §9's order: from
//! x = 0 to an equilibrium setpoint, with a fault on every actuator channel (steps) and on every
//! faulty sensor (steps or sines) from t = 5 s. After the settling time every fault estimate
//! tracks its fault (RMS error ≤ 10 % of that fault's size, per channel) and the closed loop
//! holds its setpoint — for each control law the controller offers (the linear law, which
//! does not compensate, only for the estimates). The measured figures are docs/synth.md's
//! gallery (printed with `--nocapture`).

use std::path::Path;

use lipsys::System;
use lipsys::closed_loop::{self, rms};
use lipsys::controller::{Controller, ControllerConfig, Variant};
use lipsys::equilibrium::equilibrium;
use lipsys::plant::{FaultSignal, Plant, PlantConfig};
use lmi::Settings;

struct Case {
    file: &'static str,
    /// States held at the setpoint (the others free, found by `equilibrium`).
    fixed: &'static [(&'static str, f64)],
    /// One per actuator fault channel, one per faulty sensor.
    actuator: Vec<FaultSignal>,
    sensor: Vec<FaultSignal>,
}

const ONSET: f64 = 5.0;
/// The window the errors are measured over: from 3 s after the onset to the end.
const SETTLED: f64 = 8.0;
const DURATION: f64 = 20.0;
const H: f64 = 1e-3;
/// RMS estimation error per channel, as a fraction of that channel's fault size.
const ESTIMATE_FRACTION: f64 = 0.10;
/// RMS ‖x − x_r‖ over the window, as a fraction of max(1, ‖x_r‖): at the defaults (design B
/// everywhere), and with design A forced (its estimates of the position-like states are not
/// exact; the flexible joint measured 0.97 %).
const REGULATION_FRACTION: f64 = 0.01;
const REGULATION_FRACTION_A: f64 = 0.02;

fn step(a: f64) -> FaultSignal {
    FaultSignal::step(a, ONSET)
}

fn sine(a: f64, hz: f64) -> FaultSignal {
    FaultSignal::sine(a, ONSET, hz)
}

fn cases() -> Vec<Case> {
    vec![
        Case {
            file: "flexible_joint.toml",
            fixed: &[("theta_l", 0.5), ("omega_m", 0.0), ("omega_l", 0.0)],
            actuator: vec![step(0.5)],
            sensor: vec![sine(0.1, 0.5)],
        },
        Case {
            file: "octorotor_inner.toml",
            fixed: &[
                ("z", 1.0),
                ("phi", 0.0),
                ("theta", 0.0),
                ("psi", 0.0),
                ("w", 0.0),
                ("p", 0.0),
                ("q", 0.0),
                ("r", 0.0),
            ],
            // u_z: a 2 m/s² loss of thrust; torques of 2–5 % of what the airframe can make;
            // SPEC §8's altitude sine (0.5 m, 0.5 Hz), angle biases and a slow yaw sine.
            actuator: vec![step(-2.0), step(0.02), step(-0.02), step(0.01)],
            sensor: vec![sine(0.5, 0.5), step(0.05), step(-0.05), sine(0.1, 0.2)],
        },
        Case {
            file: "vtol.toml",
            fixed: &[("theta", 0.05), ("q", 0.0)],
            actuator: vec![step(0.5), step(-0.3)],
            sensor: vec![sine(0.05, 0.5)],
        },
        Case {
            file: "robot_arm.toml",
            fixed: &[("theta", 0.5), ("omega", 0.0)],
            actuator: vec![step(1.0)],
            sensor: vec![step(0.1)],
        },
    ]
}

fn system(file: &str) -> System {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../examples/systems")
        .join(file);
    System::from_file(&path).unwrap_or_else(|e| panic!("{file}: {e}"))
}

fn describe(names: &[String], faults: &[FaultSignal]) -> String {
    names
        .iter()
        .zip(faults)
        .map(|(n, f)| {
            if f.frequency == 0.0 {
                format!("{n} step {}", f.magnitude)
            } else {
                format!("{n} sine {} at {} Hz", f.magnitude, f.frequency)
            }
        })
        .collect::<Vec<_>>()
        .join(", ")
}

fn percent(errors: &[f64], faults: &[FaultSignal]) -> String {
    errors
        .iter()
        .zip(faults)
        .map(|(e, f)| format!("{:.2}", 100.0 * e / f.magnitude.abs()))
        .collect::<Vec<_>>()
        .join(" / ")
}

/// What one flight measured.
struct Flight {
    /// RMS estimation error per actuator channel and per faulty sensor over the window.
    actuator: Vec<f64>,
    sensor: Vec<f64>,
    /// RMS ‖x − x_r‖ over the window.
    regulation: f64,
    /// ‖x_r‖, at least 1.
    scale: f64,
}

fn fly(case: &Case, sys: &System, gains: &lipsys::gains::SystemGains, variant: Variant) -> Flight {
    let fixed: Vec<(usize, f64)> = case
        .fixed
        .iter()
        .map(|(name, v)| (sys.variable(name).expect("a state"), *v))
        .collect();
    let (x_r, _) = equilibrium(sys, &fixed, &vec![0.0; sys.n()]).unwrap();
    let scale = x_r.iter().map(|v| v * v).sum::<f64>().sqrt().max(1.0);
    let mut config = PlantConfig::fault_free(sys, vec![0.0; sys.n()]);
    config.actuator_faults.clone_from(&case.actuator);
    config.sensor_faults.clone_from(&case.sensor);
    let mut plant = Plant::new(sys, config).unwrap();
    let mut controller =
        Controller::new(sys, gains, ControllerConfig::new(sys, variant, x_r.clone())).unwrap();
    let (qa, pf) = (case.actuator.len(), case.sensor.len());
    let mut fa_err = vec![Vec::new(); qa];
    let mut fs_err = vec![Vec::new(); pf];
    let mut reg = Vec::new();
    let steps = (DURATION / H).round() as usize;
    closed_loop::run(&mut controller, &mut plant, H, steps, |p, c, t| {
        if t >= SETTLED {
            let o = c.outputs();
            for (k, errors) in fa_err.iter_mut().enumerate() {
                errors.push(o.fa_hat[k] - p.actuator_fault(k, t));
            }
            for (k, errors) in fs_err.iter_mut().enumerate() {
                errors.push(o.fs_hat[k] - p.sensor_fault(k, t));
            }
            let e: f64 = p
                .state()
                .iter()
                .zip(&x_r)
                .map(|(x, r)| (x - r) * (x - r))
                .sum();
            reg.push(e.sqrt());
        }
    })
    .unwrap_or_else(|e| panic!("{} ({}): {e}", case.file, variant.name()));
    Flight {
        actuator: fa_err.into_iter().map(rms).collect(),
        sensor: fs_err.into_iter().map(rms).collect(),
        regulation: rms(reg),
        scale,
    }
}

/// `value ≤ bound`, a NaN (a diverged flight) failing it.
fn at_most(value: f64, bound: f64) -> bool {
    value.partial_cmp(&bound).is_some_and(|o| o.is_le())
}

/// The failures of the convergence check: every channel's RMS error ≤ 10 % of its fault, and
/// (for the laws that compensate) the setpoint held.
fn check(
    case: &Case,
    sys: &System,
    variant: Variant,
    f: &Flight,
    label: &str,
    regulation: f64,
) -> Vec<String> {
    let mut failures = Vec::new();
    for (kind, names, errors, faults) in [
        (
            "actuator",
            &sys.actuator_channels,
            &f.actuator,
            &case.actuator,
        ),
        ("sensor", &sys.faulty.names, &f.sensor, &case.sensor),
    ] {
        for ((name, e), fault) in names.iter().zip(errors).zip(faults) {
            if !at_most(*e, ESTIMATE_FRACTION * fault.magnitude.abs()) {
                failures.push(format!(
                    "{} ({label}, {}): {kind} {name}: RMS estimation error {e} > {} × {}",
                    case.file,
                    variant.name(),
                    ESTIMATE_FRACTION,
                    fault.magnitude.abs()
                ));
            }
        }
    }
    // The linear law does not compensate: the actuator faults move its equilibrium.
    if variant != Variant::Linear && !at_most(f.regulation, regulation * f.scale) {
        failures.push(format!(
            "{} ({label}, {}): regulation RMS error {} > {regulation} × {}",
            case.file,
            variant.name(),
            f.regulation,
            f.scale
        ));
    }
    failures
}

#[test]
fn every_example_designs_at_the_defaults_and_flies_its_fault_scenario() {
    let mut failures = Vec::new();
    for case in cases() {
        let sys = system(case.file);
        let started = std::time::Instant::now();
        let design = synth::general::design(&sys, &Settings::default())
            .unwrap_or_else(|e| panic!("{}: {e}", case.file));
        let design_s = started.elapsed().as_secs_f64();
        let gains = design.gains(&sys, Path::new(case.file));
        let verification = synth::certify::verify_system(&sys, &gains).unwrap();
        assert!(
            verification.passed,
            "{}: {:?}",
            case.file,
            verification.failures().collect::<Vec<_>>()
        );
        assert_eq!(case.actuator.len(), sys.actuator_channels.len());
        assert_eq!(case.sensor.len(), sys.faulty.names.len());
        for variant in synth::general::variants(&sys) {
            let f = fly(&case, &sys, &gains, variant);
            let l = &design.lipschitz;
            println!(
                "| {} ({}, {}) | {}/{}/{} | {}; {} | γ = {:.4} ({}) | {:.2} s | γ₀ = {} | observer {:.2e}, F {:.2e} | f̂_a {} %; f̂_s {} % | {:.2e} |",
                sys.name,
                gains.observer.structure,
                variant.name(),
                sys.n(),
                sys.m(),
                sys.clean.names.len() + sys.faulty.names.len(),
                describe(&sys.actuator_channels, &case.actuator),
                describe(&sys.faulty.names, &case.sensor),
                l.gamma,
                l.method.code(),
                design_s,
                design.gamma0,
                design.observer.summary.margin,
                design.feedback.summary.margin,
                percent(&f.actuator, &case.actuator),
                percent(&f.sensor, &case.sensor),
                f.regulation
            );
            failures.extend(check(
                &case,
                &sys,
                variant,
                &f,
                "defaults",
                REGULATION_FRACTION,
            ));
        }
    }
    assert!(failures.is_empty(), "{failures:#?}");
}

/// Design A's structure forced (`--observer augmented`): the VTOL's proposed law diverged with
/// it before the sampled-data check (ρ(T) = 1.0235 at γ₀ = 2000); now every example flies.
/// Where design A's matching is exact (the flexible joint, the VTOL) the estimates converge as
/// at the defaults; where its zeros at s = 0 force the η-relaxation (the octorotor, the robot
/// arm) Σ biases them — measured (docs/synth.md), and asserted here only to stay bounded.
#[test]
fn design_a_forced_flies_every_example() {
    let mut failures = Vec::new();
    for case in cases() {
        let sys = system(case.file);
        let design = synth::general::design_with(
            &sys,
            &Settings::default(),
            synth::general::ObserverChoice::Augmented,
        )
        .unwrap_or_else(|e| panic!("{}: {e}", case.file));
        let gains = design.gains(&sys, Path::new(case.file));
        assert!(synth::certify::verify_system(&sys, &gains).unwrap().passed);
        let f = fly(&case, &sys, &gains, Variant::Proposed);
        println!(
            "| {} (augmented, {} matching, γ₀ = {}) | f̂_a {} %; f̂_s {} % | {:.2e} |",
            sys.name,
            gains.observer.matching,
            design.gamma0,
            percent(&f.actuator, &case.actuator),
            percent(&f.sensor, &case.sensor),
            f.regulation
        );
        if design.exact_matching {
            failures.extend(check(
                &case,
                &sys,
                Variant::Proposed,
                &f,
                "design A",
                REGULATION_FRACTION_A,
            ));
        } else if f.regulation.is_nan() || f.regulation >= f.scale {
            failures.push(format!(
                "{} (design A, relaxed): regulation RMS error {} ≥ {}",
                case.file, f.regulation, f.scale
            ));
        }
    }
    assert!(failures.is_empty(), "{failures:#?}");
}
