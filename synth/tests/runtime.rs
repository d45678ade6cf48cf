//! lipsys's sampled plant and controller on a designed system: allocation-free steps, the
//! bad-call rules (a refused step changes nothing, errors name the input), the setpoint rules,
//! gains for another system refused, and two loops of the same types giving the same bits.

use std::alloc::{GlobalAlloc, Layout, System as SystemAlloc};
use std::path::Path;
use std::sync::atomic::{AtomicUsize, Ordering};

use lipsys::System;
use lipsys::closed_loop;
use lipsys::controller::{Controller, ControllerConfig, ControllerError, Variant};
use lipsys::gains::{GainsError, SystemGains};
use lipsys::plant::{FaultSignal, Plant, PlantConfig};
use lmi::Settings;
use synth::general::ObserverChoice;

/// Counts the allocations of the threads that ask for it (tests run in parallel).
struct Counting;
static ALLOCATIONS: AtomicUsize = AtomicUsize::new(0);
thread_local! {
    static WATCHED: std::cell::Cell<bool> = const { std::cell::Cell::new(false) };
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        if WATCHED.with(|w| w.get()) {
            ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        }
        unsafe { SystemAlloc.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { SystemAlloc.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

/// The flexible joint at the defaults (design B: θ_m dead-reckoned from ω_m).
fn flexible_joint() -> (System, SystemGains) {
    flexible_joint_with(ObserverChoice::Auto)
}

fn flexible_joint_with(choice: ObserverChoice) -> (System, SystemGains) {
    let path =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../examples/systems/flexible_joint.toml");
    let sys = System::from_file(&path).unwrap();
    let gains = synth::general::design_with(&sys, &Settings::default(), choice)
        .unwrap()
        .gains(&sys, &path);
    (sys, gains)
}

fn setpoint(sys: &System) -> Vec<f64> {
    let theta_l = 0.5f64;
    let mut x = vec![0.0; sys.n()];
    x[2] = theta_l;
    x[0] = theta_l + 3.33 / 19.5 * theta_l.sin();
    x
}

fn faulty_plant(sys: &System) -> Plant {
    let mut config = PlantConfig::fault_free(sys, vec![0.0; 4]);
    config.actuator_faults[0] = FaultSignal::step(0.5, 0.2);
    config.sensor_faults[0] = FaultSignal::sine(0.1, 0.2, 0.5);
    Plant::new(sys, config).unwrap()
}

#[test]
fn steps_allocate_nothing_and_two_loops_agree_bit_for_bit() {
    for (choice, structure) in [
        (ObserverChoice::Auto, "partitioned"),
        (ObserverChoice::Augmented, "augmented"),
    ] {
        let (sys, gains) = flexible_joint_with(choice);
        assert_eq!(gains.observer.structure, structure);
        for variant in Variant::ALL {
            allocation_free_and_deterministic(&sys, &gains, variant);
        }
    }
}

fn allocation_free_and_deterministic(sys: &System, gains: &SystemGains, variant: Variant) {
    let (sys, gains) = (sys.clone(), gains.clone());
    let run = || {
        let mut plant = faulty_plant(&sys);
        let config = ControllerConfig::new(&sys, variant, setpoint(&sys));
        let mut controller = Controller::new(&sys, &gains, config).unwrap();
        let mut y = plant.outputs().to_vec();
        let mut u = vec![0.0; sys.m()];
        let before = ALLOCATIONS.load(Ordering::Relaxed);
        WATCHED.with(|w| w.set(true));
        for k in 0..2000 {
            let t = k as f64 * 1e-3;
            y.copy_from_slice(plant.outputs());
            u.copy_from_slice(&controller.step(t, 1e-3, &y).unwrap().u);
            plant.set_inputs(&u).unwrap();
            plant.step(t, 1e-3).unwrap();
        }
        WATCHED.with(|w| w.set(false));
        let allocations = ALLOCATIONS.load(Ordering::Relaxed) - before;
        (
            allocations,
            plant.state().to_vec(),
            controller.state().to_vec(),
        )
    };
    let (allocations, x1, c1) = run();
    assert_eq!(
        allocations,
        0,
        "allocations in 2000 closed-loop steps ({}, {})",
        gains.observer.structure,
        variant.name()
    );
    let (_, x2, c2) = run();
    let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
    assert_eq!(bits(&x1), bits(&x2));
    assert_eq!(bits(&c1), bits(&c2));
    // And closed_loop::run is that same loop.
    let mut plant = faulty_plant(&sys);
    let config = ControllerConfig::new(&sys, variant, setpoint(&sys));
    let mut controller = Controller::new(&sys, &gains, config).unwrap();
    closed_loop::run(&mut controller, &mut plant, 1e-3, 2000, |_, _, _| {}).unwrap();
    assert_eq!(bits(plant.state()), bits(&x1));
    assert_eq!(bits(controller.state()), bits(&c1));
}

#[test]
fn design_b_starts_from_the_faulty_sensor_and_dead_reckons_from_the_clean_ones() {
    let (sys, gains) = flexible_joint();
    let config = ControllerConfig::new(&sys, Variant::Linear, setpoint(&sys));
    let mut c = Controller::new(&sys, &gains, config).unwrap();
    // y = [ω_m, θ_l, θ_m]: x̂(0) takes θ_m from its (faulty) sensor, θ_l and ω_m from theirs,
    // ω_l (unmeasured) from the setpoint; then θ̂_m integrates the held ω_m exactly.
    let y = [0.2, 0.4, 0.7];
    let out = c.step(0.0, 1e-3, &y).unwrap();
    assert_eq!(out.x_hat, vec![0.7, 0.2, 0.4, 0.0]);
    let theta_m = c.state()[0];
    assert!((theta_m - (0.7 + 0.2 * 1e-3)).abs() < 1e-15, "{theta_m}");
    // A wrong gains structure for this system is refused, named.
    let mut wrong = gains.clone();
    wrong.observer.dead_reckoned = vec!["theta_l".into()];
    let err = Controller::new(
        &sys,
        &wrong,
        ControllerConfig::new(&sys, Variant::Linear, setpoint(&sys)),
    )
    .unwrap_err();
    assert!(
        err.to_string().contains("`observer.dead_reckoned`"),
        "{err}"
    );
}

#[test]
fn set_state_is_refused_before_the_first_step_and_for_a_bad_vector() {
    let (sys, gains) = flexible_joint();
    let config = ControllerConfig::new(&sys, Variant::Proposed, setpoint(&sys));
    let mut c = Controller::new(&sys, &gains, config).unwrap();
    let len = c.state().len();
    assert!(matches!(
        c.set_state(&vec![0.0; len]),
        Err(ControllerError::NotStarted)
    ));
    c.step(0.0, 1e-3, &[0.0; 3]).unwrap();
    let before = c.clone();
    assert!(matches!(
        c.set_state(&vec![0.0; len - 1]),
        Err(ControllerError::Length { .. })
    ));
    let mut bad = c.state().to_vec();
    bad[2] = f64::NAN;
    assert!(
        c.set_state(&bad)
            .unwrap_err()
            .to_string()
            .contains("state[2]")
    );
    assert_eq!(c, before);
    let mut other = c.state().to_vec();
    other[0] += 0.1;
    c.set_state(&other).unwrap();
    assert_eq!(c.state(), &other[..]);
    let mut p = faulty_plant(&sys);
    let err = p.set_state(&[0.0, f64::INFINITY, 0.0, 0.0]).unwrap_err();
    assert!(err.to_string().contains("`x.omega_m`"), "{err}");
    p.set_state(&[0.1, 0.0, 0.0, 0.0]).unwrap();
    assert_eq!(p.outputs(), &[0.0, 0.0, 0.1]);
}

#[test]
fn a_refused_step_changes_nothing_and_names_the_input() {
    let (sys, gains) = flexible_joint();
    let config = ControllerConfig::new(&sys, Variant::Proposed, setpoint(&sys));
    let mut c = Controller::new(&sys, &gains, config).unwrap();
    c.step(0.0, 1e-3, &[0.0, 0.0, 0.0]).unwrap();
    let before = c.clone();
    let err = c.step(1e-3, 1e-3, &[0.0, f64::NAN, 0.0]).unwrap_err();
    assert!(err.to_string().contains("`theta_l`"), "{err}");
    assert!(matches!(
        c.step(1e-3, 1e-3, &[0.0, 0.0]),
        Err(ControllerError::Length { .. })
    ));
    assert!(matches!(
        c.step(1e-3, 0.0, &[0.0; 3]),
        Err(ControllerError::Step(_))
    ));
    assert!(matches!(
        c.step(0.5, 1e-3, &[0.0; 3]),
        Err(ControllerError::Time { .. })
    ));
    assert_eq!(c, before);
    let mut p = faulty_plant(&sys);
    let err = p.set_inputs(&[f64::INFINITY]).unwrap_err();
    assert!(err.to_string().contains("`u`"), "{err}");
}

#[test]
fn a_setpoint_the_inputs_cannot_hold_or_outside_the_box_is_refused() {
    let (sys, gains) = flexible_joint();
    // θ_m = θ_l = 0.5: the link's spring cannot hold gravity; ω̇_l ≠ 0 at every input.
    let config = ControllerConfig::new(&sys, Variant::Proposed, vec![0.5, 0.0, 0.5, 0.0]);
    let err = Controller::new(&sys, &gains, config).unwrap_err();
    assert!(err.to_string().contains("d(omega_l)/dt"), "{err}");
    let held = Controller::new(
        &sys,
        &gains,
        ControllerConfig::new(&sys, Variant::Proposed, setpoint(&sys)),
    )
    .unwrap();
    // u_ff = 48.6 (θ_m − θ_l) / 21.6 holds it.
    let x = setpoint(&sys);
    assert!((held.feed_forward()[0] - 48.6 * (x[0] - x[2]) / 21.6).abs() < 1e-9);
    // A box on θ_l: a setpoint outside it is refused, named.
    let text = std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../examples/systems/flexible_joint.toml"),
    )
    .unwrap();
    let boxed = System::from_toml_str(&format!(
        "{text}\n[lipschitz]\nbox = {{ theta_l = [-0.3, 0.3] }}\n"
    ))
    .unwrap();
    let boxed_gains = synth::general::design(&boxed, &Settings::default())
        .unwrap()
        .gains(&boxed, Path::new("boxed.toml"));
    let err = Controller::new(
        &boxed,
        &boxed_gains,
        ControllerConfig::new(&boxed, Variant::Proposed, setpoint(&boxed)),
    )
    .unwrap_err();
    assert!(
        err.to_string()
            .contains("`theta_l` = 0.5 is outside the Lipschitz box"),
        "{err}"
    );
    // The boxed system's gains are not the unboxed one's.
    let err = Controller::new(
        &sys,
        &boxed_gains,
        ControllerConfig::new(&sys, Variant::Proposed, setpoint(&sys)),
    )
    .unwrap_err();
    assert!(
        matches!(
            err,
            ControllerError::Gains(GainsError::SystemMismatch { .. })
        ),
        "{err}"
    );
}

#[test]
fn the_gains_file_round_trips_and_names_a_bad_field() {
    let (sys, gains) = flexible_joint();
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("g.toml");
    gains.write_atomic(&path).unwrap();
    let back = SystemGains::from_file(&path).unwrap();
    assert_eq!(back, gains);
    back.check_system(&sys).unwrap();
    let text = gains.to_toml_string();
    let bad = text.replacen("a_f = 10.0", "a_f = -10.0", 1);
    let err = SystemGains::from_toml_str(&bad).unwrap_err();
    assert!(err.to_string().contains("`observer.a_f`"), "{err}");
    let mut short = gains.clone();
    short.control.f[0].pop();
    let err = short.validate().unwrap_err();
    assert!(
        err.to_string()
            .contains("`control.F[1]` is invalid: has 3 entries, expected 4"),
        "{err}"
    );
    let mut other = gains.clone();
    other.format = "octoftc-gains".into();
    assert!(
        other
            .validate()
            .unwrap_err()
            .to_string()
            .contains("`format`")
    );
}
