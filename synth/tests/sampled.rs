//! `synth::sampled`'s transition matrix is the runtime's: for every example, in both observer
//! structures and for each control law, the one-step map of `lipsys`'s plant and controller in
//! SPEC §9's order (`closed_loop::run`'s body), differentiated by central differences about the
//! equilibrium at a setpoint, equals the analytic T built with f's Jacobians there. And the
//! cause of the VTOL's divergence, as measured: at SPEC §4's γ₀ = 2000 its sampled loop is
//! unstable although the continuous-time loop is not; at the design's γ₀ it is stable.

use std::path::Path;

use lipsys::System;
use lipsys::controller::{Controller, ControllerConfig, Variant};
use lipsys::equilibrium::equilibrium;
use lipsys::gains::SystemGains;
use lipsys::plant::{Plant, PlantConfig};
use lmi::Settings;
use nalgebra::DMatrix;
use synth::general::{self, ObserverChoice};
use synth::sampled::{Jacobians, LinearLoop};

const H: f64 = 1e-3;

fn system(file: &str) -> System {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../examples/systems")
        .join(file);
    System::from_file(&path).unwrap()
}

fn setpoint(sys: &System, fixed: &[(&str, f64)]) -> Vec<f64> {
    let fixed: Vec<(usize, f64)> = fixed
        .iter()
        .map(|(n, v)| (sys.variable(n).unwrap(), *v))
        .collect();
    equilibrium(sys, &fixed, &vec![0.0; sys.n()]).unwrap().0
}

/// T of the runtime by central differences (step `eps`) about the loop's equilibrium at x_r,
/// on [x; the controller's state vector].
fn runtime_transition(
    sys: &System,
    gains: &SystemGains,
    variant: Variant,
    x_r: &[f64],
    eps: f64,
) -> (DMatrix<f64>, Vec<f64>) {
    let mut plant = Plant::new(sys, PlantConfig::fault_free(sys, x_r.to_vec())).unwrap();
    let mut controller = Controller::new(
        sys,
        gains,
        ControllerConfig::new(sys, variant, x_r.to_vec()),
    )
    .unwrap();
    // One step from the equilibrium initialises the controller there.
    let u = controller.step(0.0, H, plant.outputs()).unwrap().u.clone();
    plant.set_inputs(&u).unwrap();
    plant.step(0.0, H).unwrap();
    let u_ff = controller.feed_forward().to_vec();
    let (xp, xc) = (plant.state().to_vec(), controller.state().to_vec());
    let n = xp.len();
    let one_step = |z: &[f64]| {
        let (mut p, mut c) = (plant.clone(), controller.clone());
        p.set_state(&z[..n]).unwrap();
        c.set_state(&z[n..]).unwrap();
        let y = p.outputs().to_vec();
        let u = c.step(H, H, &y).unwrap().u.clone();
        p.set_inputs(&u).unwrap();
        p.step(H, H).unwrap();
        p.state()
            .iter()
            .chain(c.state())
            .copied()
            .collect::<Vec<f64>>()
    };
    let z0: Vec<f64> = xp.iter().chain(&xc).copied().collect();
    let drift = one_step(&z0)
        .iter()
        .zip(&z0)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    assert!(
        drift < 1e-12,
        "not an equilibrium of the loop: drift {drift:e}"
    );
    let dim = z0.len();
    let mut t = DMatrix::zeros(dim, dim);
    for j in 0..dim {
        let (mut plus, mut minus) = (z0.clone(), z0.clone());
        plus[j] += eps;
        minus[j] -= eps;
        let (a, b) = (one_step(&plus), one_step(&minus));
        for i in 0..dim {
            t[(i, j)] = (a[i] - b[i]) / (2.0 * eps);
        }
    }
    (t, u_ff)
}

#[test]
fn the_analytic_transition_matrix_is_the_runtime_s() {
    let cases: [(&str, &[(&str, f64)]); 4] = [
        (
            "flexible_joint.toml",
            &[("theta_l", 0.5), ("omega_m", 0.0), ("omega_l", 0.0)],
        ),
        ("vtol.toml", &[("theta", 0.05), ("q", 0.0)]),
        ("robot_arm.toml", &[("theta", 0.5), ("omega", 0.0)]),
        (
            "octorotor_inner.toml",
            &[
                ("z", 1.0),
                ("phi", 0.05),
                ("theta", 0.0),
                ("psi", 0.0),
                ("w", 0.0),
                ("p", 0.0),
                ("q", 0.0),
                ("r", 0.0),
            ],
        ),
    ];
    for (file, fixed) in cases {
        let sys = system(file);
        let x_r = setpoint(&sys, fixed);
        for choice in [ObserverChoice::Partitioned, ObserverChoice::Augmented] {
            let design = general::design_with(&sys, &Settings::default(), choice).unwrap();
            let gains = design.gains(&sys, Path::new(file));
            for variant in general::variants(&sys) {
                // The sliding term's central difference is off by ε/ρ_p relative.
                let eps = if variant == Variant::Proposed {
                    1e-8
                } else {
                    1e-6
                };
                let (t_runtime, u_ff) = runtime_transition(&sys, &gains, variant, &x_r, eps);
                let jac = Jacobians {
                    x: sys.jacobian(&x_r, &u_ff),
                    u: sys.input_jacobian(&x_r, &u_ff),
                };
                let lin = LinearLoop::new(&sys, &gains, variant, Some(&jac)).unwrap();
                let t = lin.transition(H).unwrap();
                let n = sys.n();
                let keep: Vec<usize> = (0..n)
                    .chain(lin.controller_states.iter().map(|s| n + s))
                    .collect();
                let sub =
                    DMatrix::from_fn(keep.len(), keep.len(), |i, j| t_runtime[(keep[i], keep[j])]);
                let diff = (&t - &sub).amax();
                // Measured: ≤ 5e-11 relative; ≤ 5e-9 with the sliding term (round-off at ε = 1e-8).
                let tol = if variant == Variant::Proposed {
                    2e-8
                } else {
                    1e-9
                } * sub.amax();
                println!(
                    "{file} ({}, {}): max |T − T_runtime| = {diff:.2e} of max |T| = {:.2e}",
                    gains.observer.structure,
                    variant.name(),
                    sub.amax()
                );
                assert!(
                    diff <= tol,
                    "{file} ({}, {}): max |T − T_runtime| = {diff:e} > {tol:e}",
                    gains.observer.structure,
                    variant.name()
                );
                // The states left out (ρ̄; δ's integral without the sliding term) drive nothing.
                for j in (0..t_runtime.ncols()).filter(|j| !keep.contains(j)) {
                    for &i in &keep {
                        assert!(
                            t_runtime[(i, j)].abs() <= 1e-9,
                            "{file}: left-out state {j} drives {i}"
                        );
                    }
                }
            }
        }
    }
}

#[test]
fn the_vtol_s_sampled_loop_is_unstable_at_spec_s_gamma0_and_stable_as_designed() {
    let sys = system("vtol.toml");
    for choice in [ObserverChoice::Augmented, ObserverChoice::Partitioned] {
        let design = general::design_with(&sys, &Settings::default(), choice).unwrap();
        assert!(design.gamma0_halvings > 0, "{choice:?}");
        let gains = design.gains(&sys, Path::new("vtol.toml"));
        let mut at_spec = gains.clone();
        at_spec.observer.gamma0 = 2000.0;
        at_spec.sampled.gamma0_halvings = 0;
        let scale = 2f64.powi(design.gamma0_halvings as i32);
        for g in &mut at_spec.observer.gamma {
            *g *= scale;
        }
        for variant in [Variant::Proposed, Variant::NoSliding] {
            let unstable = LinearLoop::new(&sys, &at_spec, variant, None)
                .unwrap()
                .spectrum(variant, H)
                .unwrap();
            assert!(
                unstable.spectral_radius > 1.0 && unstable.continuous_max_real < 0.0,
                "{choice:?} {}: {unstable:?}",
                variant.name()
            );
            let designed = LinearLoop::new(&sys, &gains, variant, None)
                .unwrap()
                .spectrum(variant, H)
                .unwrap();
            assert!(
                designed.decay_rate <= -general::required_decay(&design.choices),
                "{designed:?}"
            );
        }
        // And at γ₀ = 2000 the verification refuses the file, naming the sampled loop.
        let v = synth::certify::verify_system(&sys, &at_spec).unwrap();
        assert!(
            v.failures()
                .any(|i| i.name.starts_with("sampled-data loop (proposed")),
            "{:?}",
            v.failures().collect::<Vec<_>>()
        );
    }
}
