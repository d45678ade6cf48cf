//! A hand-written native closed loop of the flexible-joint robot
//! (`examples/systems/flexible_joint.toml`), the baseline of issue 21's speed item: the same
//! mathematics as `lipsys::plant::Plant` + `lipsys::controller::Controller` (SPEC §2, §4 design B,
//! §6 proposed law with the sliding term, §9 order), but coded the way an engineer writes it for
//! this one system — fixed-size arrays and nalgebra `SMatrix`, A and B as literals,
//! f₄ = −3.33 sin(θ_l) coded directly, the gain matrices read once (`Matrices::new`).
//!
//! Scenario: x(0) = 0, setpoint 0, h = 1 ms, an actuator step fault fa.u = 0.5 from t = 1 s and a
//! sensor sine fault on theta_m (0.1, 0.5 Hz) from t = 1 s.
//!
//! ```text
//! cargo run --release -p lipsys --example flexible_joint_native -- [STEPS] [--lipsys | --check]
//!     [--system FILE] [--gains FILE]
//! ```
//!
//! STEPS (default 5000) steps of h. Default: the hand-written loop only; `--lipsys`: only the
//! generic native loop `lipsys::closed_loop::run` (for benchmarking); `--check`: both, printing the
//! largest differences of the plant and controller states, and exiting 1 if a final state differs
//! by more than 1e-9 relative (|Δ| ≤ 1e-9 max(|x_lipsys|, 1e-12)).

use std::path::PathBuf;
use std::process::ExitCode;

use lipsys::System;
use lipsys::closed_loop;
use lipsys::controller::{Controller, ControllerConfig, Matrices, Variant};
use lipsys::gains::SystemGains;
use lipsys::plant::{FaultSignal, Plant, PlantConfig};
use nalgebra::{SMatrix, SVector};

const H: f64 = 1e-3;
const TOLERANCE: f64 = 1e-9;

// The plant: ẋ = A x + f(x) + B u + B f_a (E = B).
const A: [[f64; 4]; 4] = [
    [0.0, 1.0, 0.0, 0.0],
    [-48.6, -1.25, 48.6, 0.0],
    [0.0, 0.0, 0.0, 1.0],
    [19.5, 0.0, -19.5, 0.0],
];
const B1: f64 = 21.6;
const GRAVITY: f64 = 3.33;

// The scenario's faults.
const FA_STEP: f64 = 0.5;
const FA_ONSET: f64 = 1.0;
const FS_AMPLITUDE: f64 = 0.1;
const FS_ONSET: f64 = 1.0;
const FS_HZ: f64 = 0.5;

type V4 = SVector<f64, 4>;
/// [θ̂_m, ω̂_m, θ̂_l, ω̂_l, ω̂, ω, f̂_a, f̂_s, ∫ B⁺(A x̂ + f + B u_l), ρ̄]
type Ctrl = SVector<f64, 10>;
const OMEGA_HAT: usize = 4;
const OMEGA: usize = 5;
const FA_HAT: usize = 6;
const FS_HAT: usize = 7;
const INTEGRAL: usize = 8;
const RHO_BAR: usize = 9;

/// A x + f(x): the drift, with the gravity torque of the link.
#[inline(always)]
fn drift(x: &[f64]) -> V4 {
    V4::new(
        x[1],
        -48.6 * x[0] - 1.25 * x[1] + 48.6 * x[2],
        x[3],
        19.5 * x[0] - 19.5 * x[2] - GRAVITY * x[2].sin(),
    )
}

#[inline(always)]
fn actuator_fault(t: f64) -> f64 {
    if t < FA_ONSET { 0.0 } else { FA_STEP }
}

#[inline(always)]
fn sensor_fault(t: f64) -> f64 {
    if t < FS_ONSET {
        0.0
    } else {
        FS_AMPLITUDE * (std::f64::consts::TAU * FS_HZ * (t - FS_ONSET)).sin()
    }
}

/// One classical RK4 step of ẋ = rhs(t, x).
#[inline(always)]
fn rk4<const D: usize>(
    mut rhs: impl FnMut(f64, &SVector<f64, D>) -> SVector<f64, D>,
    t: f64,
    x: &mut SVector<f64, D>,
    dt: f64,
) {
    let k1 = rhs(t, x);
    let k2 = rhs(t + 0.5 * dt, &(*x + k1 * (0.5 * dt)));
    let k3 = rhs(t + 0.5 * dt, &(*x + k2 * (0.5 * dt)));
    let k4 = rhs(t + dt, &(*x + k3 * dt));
    *x += (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (dt / 6.0);
}

/// The controller's constants, read once from the gains file.
struct Gains {
    /// On e_y = [ω_m − ω̂_m; θ_l − θ̂_l; ω − ω̂]: rows x̂ (θ̂_m's zero) and ω̂.
    l: SMatrix<f64, 5, 3>,
    r: SMatrix<f64, 2, 3>,
    gamma: [f64; 2],
    sigma: [f64; 2],
    a_f: f64,
    /// θ̂̇_m = K [ω_m; θ_l] (design B's dead reckoning).
    k: SMatrix<f64, 1, 2>,
    init_y: SMatrix<f64, 4, 3>,
    init_r: SMatrix<f64, 4, 4>,
    f: SMatrix<f64, 1, 4>,
    f_norm: f64,
    b_pinv: SMatrix<f64, 1, 4>,
    /// −B⁺ E.
    compensation: f64,
    eta_s: f64,
    rho_p: f64,
    k_rho: f64,
    rho_bar_max: f64,
}

fn fixed<const R: usize, const C: usize>(
    m: &nalgebra::DMatrix<f64>,
    what: &str,
) -> SMatrix<f64, R, C> {
    assert_eq!(m.shape(), (R, C), "{what}: unexpected dimensions");
    SMatrix::from_fn(|i, j| m[(i, j)])
}

impl Gains {
    fn new(sys: &System, gains: &SystemGains) -> Self {
        // The literals above are this system file's.
        for (i, row) in A.iter().enumerate() {
            for (j, a) in row.iter().enumerate() {
                assert_eq!(sys.a[(i, j)], *a, "A[{i}][{j}] of the system file");
            }
        }
        assert_eq!(
            sys.b.as_slice(),
            &[0.0, B1, 0.0, 0.0],
            "B of the system file"
        );
        assert_eq!(sys.e, sys.b, "E = B");
        assert_eq!(sys.f_text[3], "-3.33 * sin(theta_l)");
        let mx = Matrices::new(sys, gains).expect("the gains fit the system");
        assert_eq!(mx.dead_reckoned, [0], "design B dead-reckons theta_m");
        let compensation: SMatrix<f64, 1, 1> =
            fixed(mx.compensation.as_ref().expect("matched"), "compensation");
        let f = fixed(&mx.f, "F");
        Self {
            l: fixed(&mx.l, "L"),
            r: fixed(&mx.r, "R"),
            gamma: [mx.gamma[0], mx.gamma[1]],
            sigma: [mx.sigma[0], mx.sigma[1]],
            a_f: mx.a_f,
            k: fixed(&mx.rate_map, "rate map"),
            init_y: fixed(&mx.init_y, "init_y"),
            init_r: fixed(&mx.init_r, "init_r"),
            f,
            f_norm: f.norm(),
            b_pinv: fixed(&mx.b_pinv, "B⁺"),
            compensation: compensation[0],
            eta_s: gains.ismc.eta_s,
            rho_p: gains.ismc.rho_p,
            k_rho: gains.ismc.k_rho,
            rho_bar_max: gains.ismc.rho_bar_max,
        }
    }
}

/// The controller state's derivative with y, u and u_l held over the step.
#[inline(always)]
fn controller_rhs(g: &Gains, y: &[f64; 3], u: f64, u_l: f64, x0: &V4, s: &Ctrl) -> Ctrl {
    let x_hat: V4 = s.fixed_rows::<4>(0).into_owned();
    let e_y = SVector::<f64, 3>::new(y[0] - s[1], y[1] - s[2], s[OMEGA] - s[OMEGA_HAT]);
    let correction = g.l * e_y;
    let ax = drift(x_hat.as_slice());
    let mut ds = Ctrl::zeros();
    ds[0] = g.k[0] * y[0] + g.k[1] * y[1];
    ds[1] = ax[1] + B1 * u + B1 * s[FA_HAT] + correction[1];
    ds[2] = ax[2] + correction[2];
    ds[3] = ax[3] + correction[3];
    ds[OMEGA_HAT] = g.a_f * (s[0] + s[FS_HAT] - s[OMEGA_HAT]) + correction[4];
    ds[OMEGA] = g.a_f * (y[2] - s[OMEGA]);
    let re = g.r * e_y;
    ds[FA_HAT] = g.gamma[0] * (re[0] - g.sigma[0] * s[FA_HAT]);
    ds[FS_HAT] = g.gamma[1] * (re[1] - g.sigma[1] * s[FS_HAT]);
    ds[INTEGRAL] = g.b_pinv.dot(&ax.transpose()) + u_l;
    let delta = (g.b_pinv.dot(&(x_hat - x0).transpose()) - s[INTEGRAL]).abs();
    if delta > 2.0 * g.rho_p && s[RHO_BAR] < g.rho_bar_max {
        ds[RHO_BAR] = g.k_rho * g.f_norm * x_hat.norm() * delta;
    }
    ds
}

/// The hand-written loop: the plant's and the controller's final states after `steps` steps,
/// and the plant's state at every t_k.
fn hand_written(g: &Gains, steps: usize, mut record: impl FnMut(&V4, &Ctrl)) -> (V4, Ctrl) {
    let mut x = V4::zeros();
    let mut s = Ctrl::zeros();
    let mut x0 = V4::zeros();
    // Plant outputs at t = 0: [ω_m, θ_l, θ_m + f_s].
    let mut y = [x[1], x[2], x[0] + sensor_fault(0.0)];
    for k in 0..steps {
        let t = k as f64 * H;
        if k == 0 {
            // x̂(0) = init_y y + init_r x_r (x_r = 0); ω = ω̂ = y_f.
            let x_hat = g.init_y * SVector::<f64, 3>::from(y) + g.init_r * V4::zeros();
            s.fixed_rows_mut::<4>(0).copy_from(&x_hat);
            s[OMEGA_HAT] = y[2];
            s[OMEGA] = y[2];
            x0 = x_hat;
        }
        // The control at t_k (u_ff = 0, x_r = 0).
        let x_hat = s.fixed_rows::<4>(0).into_owned();
        let u_l = -(g.f * x_hat)[0];
        let delta = g.b_pinv.dot(&(x_hat - x0).transpose()) - s[INTEGRAL];
        let rho = g.f_norm * x_hat.norm() * s[RHO_BAR] + g.eta_s;
        let u = u_l + g.compensation * s[FA_HAT] - delta * (rho / (delta.abs() + g.rho_p));
        // The controller over [t_k, t_k + h], y and u held.
        rk4(|_, s| controller_rhs(g, &y, u, u_l, &x0, s), t, &mut s, H);
        s[RHO_BAR] = s[RHO_BAR].min(g.rho_bar_max);
        record(&x, &s);
        // The plant over [t_k, t_k + h], u held.
        rk4(
            |t, x| {
                V4::new(
                    x[1],
                    -48.6 * x[0] - 1.25 * x[1] + 48.6 * x[2] + B1 * u + B1 * actuator_fault(t),
                    x[3],
                    19.5 * x[0] - 19.5 * x[2] - GRAVITY * x[2].sin(),
                )
            },
            t,
            &mut x,
            H,
        );
        y = [x[1], x[2], x[0] + sensor_fault(t + H)];
    }
    (x, s)
}

/// The same scenario through the generic native loop.
fn generic(
    sys: &System,
    gains: &SystemGains,
    steps: usize,
    mut record: impl FnMut(&[f64], &[f64]),
) -> (Vec<f64>, Vec<f64>) {
    let mut config = PlantConfig::fault_free(sys, vec![0.0; 4]);
    config.actuator_faults = vec![FaultSignal::step(FA_STEP, FA_ONSET)];
    config.sensor_faults = vec![FaultSignal::sine(FS_AMPLITUDE, FS_ONSET, FS_HZ)];
    let mut plant = Plant::new(sys, config).expect("plant");
    let config = ControllerConfig::new(sys, Variant::Proposed, vec![0.0; 4]);
    let mut controller = Controller::new(sys, gains, config).expect("controller");
    closed_loop::run(&mut controller, &mut plant, H, steps, |p, c, _| {
        record(p.state(), c.state())
    })
    .expect("the generic loop");
    (plant.state().to_vec(), controller.state().to_vec())
}

fn print_state(label: &str, x: &[f64], s: &[f64]) {
    let show = |v: &[f64]| {
        v.iter()
            .map(|x| format!("{x:.17e}"))
            .collect::<Vec<_>>()
            .join(" ")
    };
    println!("{label} x: {}", show(x));
    println!("{label} controller: {}", show(s));
}

/// max |a − b| and max |a − b| / max(|b|, 1e-12).
fn differences(a: &[f64], b: &[f64]) -> (f64, f64) {
    a.iter()
        .zip(b)
        .fold((0.0f64, 0.0f64), |(abs, rel), (a, b)| {
            let d = (a - b).abs();
            (abs.max(d), rel.max(d / b.abs().max(1e-12)))
        })
}

fn main() -> ExitCode {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..");
    let mut system = root.join("examples/systems/flexible_joint.toml");
    let mut gains_file = root.join("examples/systems/gains/flexible_joint.toml");
    let (mut steps, mut mode) = (5000usize, "hand");
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        match a.as_str() {
            "--lipsys" => mode = "lipsys",
            "--check" => mode = "check",
            "--system" => system = args.next().expect("--system FILE").into(),
            "--gains" => gains_file = args.next().expect("--gains FILE").into(),
            n => match n.parse() {
                Ok(n) => steps = n,
                Err(_) => {
                    eprintln!(
                        "usage: flexible_joint_native [STEPS] [--lipsys | --check] [--system FILE] [--gains FILE]"
                    );
                    return ExitCode::from(2);
                }
            },
        }
    }
    let sys = System::from_file(&system).expect("the system file");
    let gains = SystemGains::from_file(&gains_file).expect("the gains file");
    match mode {
        "hand" => {
            let g = Gains::new(&sys, &gains);
            let (x, s) = hand_written(&g, steps, |_, _| {});
            print_state("hand-written", x.as_slice(), s.as_slice());
        }
        "lipsys" => {
            let (x, s) = generic(&sys, &gains, steps, |_, _| {});
            print_state("lipsys", &x, &s);
        }
        _ => {
            let g = Gains::new(&sys, &gains);
            let mut hand = Vec::with_capacity(steps);
            let (x, s) = hand_written(&g, steps, |x, s| hand.push((*x, *s)));
            let mut trajectory = 0.0f64;
            let mut first_bit = None;
            let mut k = 0;
            let (gx, gs) = generic(&sys, &gains, steps, |x, s| {
                let (hx, hs) = &hand[k];
                trajectory = trajectory.max(differences(hx.as_slice(), x).0);
                let same = |a: &[f64], b: &[f64]| a.iter().zip(b).all(|(a, b)| a == b);
                if first_bit.is_none() && !(same(hx.as_slice(), x) && same(hs.as_slice(), s)) {
                    first_bit = Some(k);
                }
                k += 1;
            });
            print_state("hand-written", x.as_slice(), s.as_slice());
            print_state("lipsys", &gx, &gs);
            let (px_abs, px_rel) = differences(x.as_slice(), &gx);
            let (cs_abs, cs_rel) = differences(s.as_slice(), &gs);
            println!(
                "after {steps} steps ({} s): plant state max |Δ| = {px_abs:e} (relative {px_rel:e}), controller state max |Δ| = {cs_abs:e} (relative {cs_rel:e}); plant state max |Δ| over every t_k = {trajectory:e}; tolerance {TOLERANCE:e} relative",
                steps as f64 * H
            );
            match first_bit {
                Some(k) => println!(
                    "the two loops' states first differ (in any bit) after the controller's step at t = {} s",
                    k as f64 * H
                ),
                None => println!("the two loops' states agree bit for bit at every t_k"),
            }
            if px_rel.max(cs_rel) > TOLERANCE {
                println!("FAIL: above tolerance");
                return ExitCode::FAILURE;
            }
            println!("ok");
        }
    }
    ExitCode::SUCCESS
}
