//! The sampled-data closed loop of a system design, linearised: what `lipsys`'s plant and
//! controller do in SPEC §9's order (the controller computes u from y(t_k) and its states at
//! t_k, then integrates with y, u and u_l held; the plant integrates with u held; RK4 in
//! ceil(h / 1 ms) substeps), as one transition matrix z_{k+1} = T z_k on z = [x; controller
//! states].
//!
//! The continuous-time checks of `synth verify` (every spectrum in the open left half plane and
//! inside RK4's region) say nothing about the holds: y held over a step while x̂ moves is a
//! delay of about h/2 in the innovation, and the fault compensation u_c = −B⁺E f̂_a closes a
//! loop through it. An observer whose error matrix has fast, lightly damped modes (large
//! Γ R C) is destabilised by that delay although every continuous-time spectrum is stable
//! (docs/synth.md, "The sampled-data loop"). This module computes T exactly for the linear
//! part — RK4 applied to a linear system with held inputs is the polynomial map
//! x ← P(Z) x + dt Q(Z) W w, P(Z) = I + Z + Z²/2 + Z³/6 + Z⁴/24, Q(Z) = I + Z/2 + Z²/6 + Z³/24,
//! Z = A dt — from the same matrices the runtime compiles ([`lipsys::controller::Matrices`]).
//!
//! Linearised about an equilibrium of the loop (x̂ = x = x_r, f̂ = 0, δ = 0, ρ̄ = 0): f's
//! Jacobian J_x, J_u at the operating point (zero for the linear part, which is what `verify`
//! checks, as its continuous-time spectra do); the sliding term −ρ δ/(‖δ‖ + ρ_p) has the
//! derivative −(η_s/ρ_p) I there; ρ̄ sits in its dead zone and is left out, and so is δ's
//! integral for the laws without the sliding term (an integrator nothing reads).

use lipsys::System;
use lipsys::controller::{Matrices, Variant};
use lipsys::gains::{GainsError, SystemGains};
use lipsys::rk4::{DT_MAX, substeps};
use nalgebra::{Complex, DMatrix};
use serde::Serialize;

use crate::analysis::{eigenvalues, eigenvalues_balanced_first};

/// The linearisation point's Jacobians of f (n × n and n × m); `None` for the linear part.
#[derive(Debug, Clone, PartialEq)]
pub struct Jacobians {
    pub x: DMatrix<f64>,
    pub u: DMatrix<f64>,
}

/// The linear loop in continuous time: plant ẋ = A_p x + B_p u, y = C x; controller
/// ṡ = A_c s + B_y y + B_u u + B_l u_l; u = K_u s and u_l = K_l s at t_k.
#[derive(Debug, Clone, PartialEq)]
pub struct LinearLoop {
    pub a_p: DMatrix<f64>,
    pub b_p: DMatrix<f64>,
    pub c: DMatrix<f64>,
    pub a_c: DMatrix<f64>,
    pub b_y: DMatrix<f64>,
    pub b_u: DMatrix<f64>,
    pub b_l: DMatrix<f64>,
    pub k_u: DMatrix<f64>,
    pub k_l: DMatrix<f64>,
    /// For each row of s, its index in the runtime controller's state vector.
    pub controller_states: Vec<usize>,
}

/// What the check reports for one control law.
#[derive(Debug, Clone, Serialize)]
pub struct LoopSpectrum {
    pub variant: String,
    /// Communication step h (s).
    pub step: f64,
    /// Neutral modes set aside: eigenvalues of T at z = 1 that the continuous loop has at
    /// λ = 0 (design B's dead-reckoning offsets: x₁ − x̂₁ is never corrected, SPEC §4).
    pub neutral: usize,
    /// max |z| of T over the other eigenvalues.
    pub spectral_radius: f64,
    /// The slowest mode as a continuous-time rate: ln(max |z|) / h (< 0: stable).
    pub decay_rate: f64,
    /// The dominant eigenvalue of T as s = ln(z) / h (re, im).
    pub dominant: (f64, f64),
    /// max Re λ of the continuous-time loop (the h → 0 limit), for comparison.
    pub continuous_max_real: f64,
}

/// How close to z = 1 (and, relative to the loop's largest entry, to λ = 0) a neutral mode is.
pub const NEUTRAL_TOLERANCE: f64 = 1e-9;

fn eye(n: usize) -> DMatrix<f64> {
    DMatrix::identity(n, n)
}

impl LinearLoop {
    /// The loop of `variant` from the system, its gains and the runtime's matrices.
    pub fn new(
        sys: &System,
        gains: &SystemGains,
        variant: Variant,
        jacobians: Option<&Jacobians>,
    ) -> Result<Self, GainsError> {
        let mx = Matrices::new(sys, gains)?;
        let lay = mx.layout;
        let (n, m, pc, pf, qa, q, p) = (lay.n, lay.m, lay.pc, lay.pf, lay.qa, lay.q(), lay.p());
        let (jx, ju) = match jacobians {
            Some(j) => (j.x.clone(), j.u.clone()),
            None => (DMatrix::zeros(n, n), DMatrix::zeros(n, m)),
        };
        let a_p = &sys.a + &jx;
        let b_p = &sys.b + &ju;
        let c = DMatrix::from_fn(p, n, |i, j| {
            if i < pc {
                sys.clean.c[(i, j)]
            } else {
                sys.faulty.c[(i - pc, j)]
            }
        });
        // The controller's states kept: x̂, ω̂, ω, f̂ and (with the sliding term) δ's integral.
        let with_integral = variant == Variant::Proposed && m > 0;
        let dim = lay.integral() + if with_integral { m } else { 0 };
        let (xh, wh, w, fh, int) = (0, lay.omega_hat(), lay.omega(), lay.f_hat(), lay.integral());
        // e_y = E_y y + E_s s: [y_c − C_c x̂; ω − ω̂].
        let mut e_y = DMatrix::zeros(p, p);
        let mut e_s = DMatrix::zeros(p, dim);
        for i in 0..pc {
            e_y[(i, i)] = 1.0;
            for j in 0..n {
                e_s[(i, xh + j)] = -sys.clean.c[(i, j)];
            }
        }
        for k in 0..pf {
            e_s[(pc + k, w + k)] = 1.0;
            e_s[(pc + k, wh + k)] = -1.0;
        }
        let l_e_s = &mx.l * &e_s;
        let l_e_y = &mx.l * &e_y;
        let mut a_c = DMatrix::zeros(dim, dim);
        let mut b_y = DMatrix::zeros(dim, p);
        let mut b_u = DMatrix::zeros(dim, m);
        let mut b_l = DMatrix::zeros(dim, m);
        // x̂̇ = (A + J) x̂ + (B + J_u) u + E f̂_a + L_x e_y; design B's rows ẋ₁ = K y_c.
        for i in 0..n {
            if let Some(k) = mx.dead_reckoned.iter().position(|&d| d == i) {
                for j in 0..pc {
                    b_y[(xh + i, j)] = mx.rate_map[(k, j)];
                }
                continue;
            }
            for j in 0..n {
                a_c[(xh + i, xh + j)] = a_p[(i, j)];
            }
            for j in 0..qa {
                a_c[(xh + i, fh + j)] = sys.e[(i, j)];
            }
            for j in 0..m {
                b_u[(xh + i, j)] = b_p[(i, j)];
            }
            for j in 0..dim {
                a_c[(xh + i, j)] += l_e_s[(i, j)];
            }
            for j in 0..p {
                b_y[(xh + i, j)] = l_e_y[(i, j)];
            }
        }
        // ω̂̇ = A_f (C_f x̂ + f̂_s − ω̂) + L_ω e_y;  ω̇ = A_f (y_f − ω).
        let a_f = mx.a_f;
        for k in 0..pf {
            for j in 0..n {
                a_c[(wh + k, xh + j)] = a_f * sys.faulty.c[(k, j)];
            }
            a_c[(wh + k, fh + qa + k)] += a_f;
            a_c[(wh + k, wh + k)] -= a_f;
            for j in 0..dim {
                a_c[(wh + k, j)] += l_e_s[(n + k, j)];
            }
            for j in 0..p {
                b_y[(wh + k, j)] = l_e_y[(n + k, j)];
            }
            a_c[(w + k, w + k)] = -a_f;
            b_y[(w + k, pc + k)] = a_f;
        }
        // f̂̇ = Γ (R e_y − Σ f̂).
        let r_e_s = &mx.r * &e_s;
        let r_e_y = &mx.r * &e_y;
        for i in 0..q {
            let g = mx.gamma[i];
            for j in 0..dim {
                a_c[(fh + i, j)] = g * r_e_s[(i, j)];
            }
            a_c[(fh + i, fh + i)] -= g * mx.sigma[i];
            for j in 0..p {
                b_y[(fh + i, j)] = g * r_e_y[(i, j)];
            }
        }
        // u = −F x̂ − B⁺E f̂_a − (η_s/ρ_p)(B⁺ x̂ − ∫); u_l = −F x̂ (both at t_k).
        let mut k_u = DMatrix::zeros(m, dim);
        let mut k_l = DMatrix::zeros(m, dim);
        for i in 0..m {
            for j in 0..n {
                k_u[(i, xh + j)] = -mx.f[(i, j)];
                k_l[(i, xh + j)] = -mx.f[(i, j)];
            }
        }
        if variant != Variant::Linear
            && let Some(comp) = &mx.compensation
        {
            for i in 0..m {
                for j in 0..qa {
                    k_u[(i, fh + j)] += comp[(i, j)];
                }
            }
        }
        if with_integral {
            // ∫̇ = B⁺ ((A + J) x̂ + J_u u) + u_l.
            let bp_a = &mx.b_pinv * &a_p;
            let bp_ju = &mx.b_pinv * &ju;
            for i in 0..m {
                for j in 0..n {
                    a_c[(int + i, xh + j)] = bp_a[(i, j)];
                }
                for j in 0..m {
                    b_u[(int + i, j)] = bp_ju[(i, j)];
                }
                b_l[(int + i, i)] = 1.0;
            }
            let gain = gains.ismc.eta_s / gains.ismc.rho_p;
            for i in 0..m {
                for j in 0..n {
                    k_u[(i, xh + j)] -= gain * mx.b_pinv[(i, j)];
                }
                k_u[(i, int + i)] += gain;
            }
        }
        Ok(Self {
            a_p,
            b_p,
            c,
            a_c,
            b_y,
            b_u,
            b_l,
            k_u,
            k_l,
            controller_states: (0..dim).collect(),
        })
    }

    /// The continuous-time loop matrix (h → 0).
    pub fn continuous(&self) -> DMatrix<f64> {
        let (n, d) = (self.a_p.nrows(), self.a_c.nrows());
        let mut a = DMatrix::zeros(n + d, n + d);
        a.view_mut((0, 0), (n, n)).copy_from(&self.a_p);
        a.view_mut((0, n), (n, d))
            .copy_from(&(&self.b_p * &self.k_u));
        a.view_mut((n, 0), (d, n)).copy_from(&(&self.b_y * &self.c));
        a.view_mut((n, n), (d, d))
            .copy_from(&(&self.a_c + &self.b_u * &self.k_u + &self.b_l * &self.k_l));
        a
    }

    /// T of one communication step h (RK4 in `lipsys::rk4::substeps(h)` substeps).
    pub fn transition(&self, h: f64) -> Option<DMatrix<f64>> {
        let steps = substeps(h, DT_MAX)?;
        let dt = h / steps as f64;
        let (n, d) = (self.a_p.nrows(), self.a_c.nrows());
        let (pp, gp) = held_map(&self.a_p, dt, steps);
        let (pc, gc) = held_map(&self.a_c, dt, steps);
        let drive = &self.b_y * &self.c;
        let feedback = &self.b_u * &self.k_u + &self.b_l * &self.k_l;
        let mut t = DMatrix::zeros(n + d, n + d);
        t.view_mut((0, 0), (n, n)).copy_from(&pp);
        t.view_mut((0, n), (n, d))
            .copy_from(&(&gp * &self.b_p * &self.k_u));
        t.view_mut((n, 0), (d, n)).copy_from(&(&gc * drive));
        t.view_mut((n, n), (d, d)).copy_from(&(pc + &gc * feedback));
        Some(t)
    }

    /// The spectra of T at h and of the continuous loop, the neutral modes set aside: as many
    /// eigenvalues of T within [`NEUTRAL_TOLERANCE`] of 1 as the continuous loop has within it
    /// of 0 (a mode the continuous loop does not have at 0 is never set aside).
    pub fn spectrum(&self, variant: Variant, h: f64) -> Option<LoopSpectrum> {
        let t = self.transition(h)?;
        let mut z = eigenvalues(&t)?;
        let continuous_matrix = self.continuous();
        let continuous = eigenvalues_balanced_first(&continuous_matrix)?;
        let scale = 1.0 + continuous_matrix.amax();
        let zero_modes = continuous
            .iter()
            .filter(|l| l.norm() <= NEUTRAL_TOLERANCE * scale)
            .count();
        let one = Complex::new(1.0, 0.0);
        z.sort_by(|a, b| (a - one).norm().total_cmp(&(b - one).norm()));
        let neutral = z
            .iter()
            .take(zero_modes)
            .take_while(|w| (*w - one).norm() <= NEUTRAL_TOLERANCE)
            .count();
        let dominant = z[neutral..]
            .iter()
            .copied()
            .max_by(|a, b| a.norm().total_cmp(&b.norm()))
            .unwrap_or(Complex::new(0.0, 0.0));
        let rho = dominant.norm();
        let continuous_max_real = continuous
            .iter()
            .filter(|l| l.norm() > NEUTRAL_TOLERANCE * scale)
            .map(|l| l.re)
            .fold(f64::NEG_INFINITY, f64::max);
        Some(LoopSpectrum {
            variant: variant.name().into(),
            step: h,
            neutral,
            spectral_radius: rho,
            decay_rate: rho.ln() / h,
            dominant: (rho.ln() / h, dominant.im.atan2(dominant.re) / h),
            continuous_max_real,
        })
    }
}

/// (P^N, (Σ_{j<N} P^j) dt Q) of N RK4 steps of dt on ż = A z + w, w held: z_N = P^N z_0 + that
/// times w.
fn held_map(a: &DMatrix<f64>, dt: f64, steps: usize) -> (DMatrix<f64>, DMatrix<f64>) {
    let n = a.nrows();
    let z = a * dt;
    let z2 = &z * &z;
    let z3 = &z2 * &z;
    let z4 = &z3 * &z;
    let p = eye(n) + &z + &z2 / 2.0 + &z3 / 6.0 + &z4 / 24.0;
    let q = (eye(n) + &z / 2.0 + &z2 / 6.0 + &z3 / 24.0) * dt;
    let (mut power, mut sum) = (eye(n), DMatrix::zeros(n, n));
    for _ in 0..steps {
        sum += &power;
        power = &p * power;
    }
    (power, sum * q)
}
