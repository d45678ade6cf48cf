//! The octorotor is one system among others: its inner loop written as a system file
//! (examples/systems/octorotor_inner.toml) goes through `synth design --system`'s path and gives
//! today's design B (its default, SPEC §4) and design A observers and controller F on the
//! paper's airframe — the same matrices into the same LMI code, so the same gains to the
//! solver's tolerance.

use std::path::Path;

use ftc::ObserverDesign;
use lipsys::System;
use lmi::Settings;
use octorotor::PlantParams;
use synth::general::{self, ObserverChoice, Structure};
use synth::systems::{ControlSystem, ObserverSystem};

fn octorotor_system() -> System {
    let path =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../examples/systems/octorotor_inner.toml");
    System::from_file(&path).expect("the octorotor system file is valid")
}

fn close(name: &str, a: &nalgebra::DMatrix<f64>, b: &nalgebra::DMatrix<f64>, rel: f64) {
    assert_eq!(a.shape(), b.shape(), "{name}");
    let diff = (a - b).amax();
    let scale = b.amax().max(1e-12);
    assert!(
        diff <= rel * scale,
        "{name}: max difference {diff:e} of {scale:e}"
    );
}

#[test]
fn the_system_file_builds_design_a_s_matrices_exactly() {
    let sys = octorotor_system();
    let params = PlantParams::default();
    let sampled = synth::lipschitz::bounds(&params, &ftc::gains::Envelope::default());
    let bound = lipsys::lipschitz::bound(&sys).unwrap();
    assert_eq!(bound.method, lipsys::lipschitz::Method::GivenSampled);
    assert_eq!(
        bound.gamma, sampled.gamma_p,
        "the file's γ is the sampled γ_p"
    );
    assert_eq!(bound.gamma_input, Some(sampled.gamma_phi));
    assert!(bound.sampled_max <= bound.gamma);
    // The same matrices (the channel names differ: `tau_phi` in the file, `τφ` in the octorotor's).
    let same = |general: ObserverSystem, today: ObserverSystem| {
        assert_eq!(general.channels.len(), today.channels.len());
        assert_eq!(
            ObserverSystem {
                channels: today.channels.clone(),
                ..general
            },
            today
        );
    };
    let general = general::observer_system(&sys, &Structure::Augmented, 10.0);
    let today = ObserverSystem::new(ObserverDesign::Augmented, &params, 10.0);
    same(general, today);
    // Design B: the positions and angles dead-reckoned from the rates.
    let partition = lipsys::partition::Partition::find(&sys).expect("design B applies");
    assert_eq!(partition.dead_reckoned, vec![0, 1, 2, 3]);
    assert_eq!(partition.rest, vec![4, 5, 6, 7]);
    assert_eq!(partition.clean_used, vec![0, 1, 2, 3]);
    let general = general::observer_system(&sys, &Structure::Partitioned(partition), 10.0);
    let today = ObserverSystem::new(ObserverDesign::Partitioned, &params, 10.0);
    same(general, today);
    let ctl = general::control_system(&sys);
    assert_eq!(ctl, ControlSystem::new(&params));
    let (analysis, _) = general::analyze_with(&sys, ObserverChoice::Augmented).unwrap();
    assert!(analysis.designable(), "{:?}", analysis.refusals);
    assert!(
        !analysis.structure.exact_matching,
        "design A's zeros at s = 0"
    );
    assert!(analysis.actuator_matched && analysis.nonlinearity_matched);
    // At the defaults, SPEC §4's default: design B, exact matching, no zeros.
    let (analysis, _) = general::analyze(&sys).unwrap();
    assert_eq!(analysis.observer, "partitioned");
    assert!(analysis.structure.exact_matching);
    assert!(analysis.structure.invariant_zeros.is_empty());
}

#[test]
fn the_general_path_gives_design_a_s_and_design_b_s_observers_and_f() {
    let sys = octorotor_system();
    let today = synth::design::design_at_defaults(&PlantParams::default()).unwrap();
    // Design B, the default of both paths.
    let general = general::design(&sys, &Settings::default()).unwrap();
    assert!(general.sigma_search.is_none(), "design B's exact matching");
    close(
        "L (design B)",
        &general.observer.l,
        &today.partitioned.l,
        1e-6,
    );
    close(
        "R (design B)",
        &general.observer.r,
        &today.partitioned.r,
        1e-6,
    );
    close(
        "P (design B)",
        &general.observer.p,
        &today.partitioned.p,
        1e-6,
    );
    assert_eq!(general.observer.sigma, today.partitioned.sigma);
    // Γ at SPEC §4's γ₀ (the sampled-data loop needs no halving here), as in the octorotor's.
    assert_eq!(general.gamma0_halvings, 0);
    assert_eq!(general.observer.gamma, today.partitioned.gamma);
    close("F", &general.feedback.gain, &today.feedback.gain, 1e-6);
    let gains = general.gains(&sys, Path::new("octorotor_inner.toml"));
    let v = synth::certify::verify_system(&sys, &gains).unwrap();
    assert!(v.passed, "{:?}", v.failures().collect::<Vec<_>>());
    // Design A, forced.
    let general =
        general::design_with(&sys, &Settings::default(), ObserverChoice::Augmented).unwrap();
    let search = general
        .sigma_search
        .as_ref()
        .expect("relaxed matching bisects σ₀");
    assert_eq!(search.threshold, today.sigma_search.threshold);
    assert_eq!(search.used, today.sigma_search.used);
    close("L", &general.observer.l, &today.augmented.l, 1e-6);
    close("R", &general.observer.r, &today.augmented.r, 1e-6);
    close("P", &general.observer.p, &today.augmented.p, 1e-6);
    assert_eq!(general.observer.gamma, today.augmented.gamma);
    assert_eq!(general.observer.sigma, today.augmented.sigma);
    assert_eq!(general.form, today.choices.lipschitz_form);
    close("F", &general.feedback.gain, &today.feedback.gain, 1e-6);
    // And the gains file the general path writes passes the general verification.
    let gains = general.gains(&sys, Path::new("octorotor_inner.toml"));
    let v = synth::certify::verify_system(&sys, &gains).unwrap();
    assert!(v.passed, "{:?}", v.failures().collect::<Vec<_>>());
}
