//! The corrected LMIs of SPEC §5, as `lmi` models (derivations in `docs/synth.md`).
//!
//! - [`observer`]: the observer LMI in `[e; e_f; ζ; φ̃]` with the disk and the bounds on P₁;
//!   design B adds the matching equality E_rᵀ P₁ = R₁ C_r (zero cone), design A keeps the mismatch
//!   inside the LMI and bounds it with (23)'s η.
//! - [`feedback`]: the state feedback F from (30) by congruence with Q = P₂⁻¹, W = F Q, the
//!   matched Lipschitz term, the disk, Q ⪰ I and W Wᵀ ⪯ k I; minimise k.
//! - [`bounded_real`]: FTC-II's K∞, the bounded-real lemma with B_w = [B_p, M_p],
//!   C_z = diag(I4, 0.1 I4), the same matched Lipschitz term, α and disk; minimise γ∞.
//!
//! The block expressions are written once here; [`crate::certify`] re-assembles the same
//! matrices numerically from a gains file's stored matrices, independently of this module.

use ftc::gains::{DesignChoices, LipschitzForm};
use lmi::{Cell, Expr, Model, ModelError, Var};
use nalgebra::DMatrix;

use crate::systems::{ControlSystem, ObserverSystem};

/// Names of the constraints, shared with `certify` so that reports line up.
pub mod names {
    pub const OBSERVER: &str = "observer LMI";
    pub const OBSERVER_DISK: &str = "observer disk";
    pub const P_LOWER: &str = "P1 ⪰ I";
    pub const P_UPPER: &str = "P1 ⪯ p_max I";
    pub const MATCHING: &str = "Eᵀ P1 = R1 C";
    pub const ETA: &str = "(23) ‖Eᵀ P1 − R1 C‖ < η";
    pub const FEEDBACK: &str = "feedback LMI";
    pub const FEEDBACK_DISK: &str = "feedback disk";
    pub const Q_LOWER: &str = "Q ⪰ I";
    pub const GAIN_BOUND: &str = "W Wᵀ ⪯ k I";
    pub const BOUNDED_REAL: &str = "bounded-real LMI";
    pub const Q_POSITIVE: &str = "Q ≻ 0";
}

/// How far below zero `synth verify` accepts a non-strict bound's recomputed margin (P₁ ⪰ I,
/// P₁ ⪯ p_max I, Q ⪰ I, W Wᵀ ⪯ k I): the solver's feasibility tolerance.
pub const BOUND_TOLERANCE: f64 = 1e-8;

/// The relative margin the solve imposes those bounds with — P₁ ⪰ (1 + δ) I,
/// P₁ ⪯ (1 − δ) p_max I, Q ⪰ (1 + δ) I, W Wᵀ ⪯ (1 − δ) k I — so that the solver's residuals
/// (of the order of its feasibility tolerance times the size of the matrix) cannot take the
/// recomputed margin below −[`BOUND_TOLERANCE`]: δ = 100 × that tolerance. It moves the optimum
/// by a relative 1e-6 (k, γ∞ and ε² by as much), far below what any gain or figure shows.
pub const BOUND_MARGIN: f64 = 100.0 * BOUND_TOLERANCE;

/// Diagonal matrix from a slice.
pub fn diag(v: &[f64]) -> DMatrix<f64> {
    DMatrix::from_diagonal(&nalgebra::DVector::from_column_slice(v))
}

/// ‖E_i‖², the squared column norms of E: the per-channel scale of Γ and Σ (SPEC §4).
pub fn channel_scales(e: &DMatrix<f64>) -> Vec<f64> {
    (0..e.ncols()).map(|j| e.column(j).norm_squared()).collect()
}

/// G₁ = g₁ diag(min(1, ‖E_i‖²)): the Young's weight of the fault-error block −(Σ − G₁). Σ scales
/// with ‖E_i‖², so a channel with a small ‖E_i‖² (a heavy frame's 1/I_zz) would otherwise have
/// Σ_i below g₁ and the block could never be negative; on channels with ‖E_i‖² ≥ 1 (every channel
/// of SPEC §2's airframe) it is g₁ as in SPEC §5.
pub fn fault_error_weights(e: &DMatrix<f64>, g1: f64) -> Vec<f64> {
    channel_scales(e).iter().map(|s| g1 * s.min(1.0)).collect()
}

/// X of the controller LMIs' Young term λ X Xᵀ: B_p in the input form, H (where f enters;
/// [0; I4] for the octorotor) in the acceleration form (its Lipschitz constant: `LipschitzBounds::for_form`).
pub fn young_matrix(ctl: &ControlSystem, form: LipschitzForm) -> DMatrix<f64> {
    match form {
        LipschitzForm::Input => ctl.b_p.clone(),
        LipschitzForm::Acceleration => ctl.h.clone(),
    }
}

/// Γ_i = γ₀/‖E_i‖² and Σ_i = σ₀ ‖E_i‖² (SPEC §4).
pub fn adaptation_gains(e: &DMatrix<f64>, gamma0: f64, sigma0: f64) -> (Vec<f64>, Vec<f64>) {
    let scales = channel_scales(e);
    (
        scales.iter().map(|s| gamma0 / s).collect(),
        scales.iter().map(|s| sigma0 * s).collect(),
    )
}

/// The observer model and its variables.
pub struct ObserverModel {
    pub model: Model,
    pub p: Var,
    pub y: Var,
    pub r: Var,
    /// ε² (absent without a disturbance input M).
    pub eps2: Option<Var>,
    /// (23)'s η, design A only.
    pub eta: Option<Var>,
}

/// The corrected observer LMI of SPEC §5 for `sys` with Σ = diag(`sigma`).
///
/// `exact_matching`: impose E ᵀP₁ = R₁ C as an equality (design B); otherwise keep the mismatch in
/// the LMI and bound it by η (design A), minimising η + w ε².
pub fn observer(
    sys: &ObserverSystem,
    gamma_p: f64,
    sigma: &[f64],
    exact_matching: bool,
    d: &DesignChoices,
) -> Result<ObserverModel, ModelError> {
    let n = sys.states();
    let (a, e, c, mm, h) = (&sys.a, &sys.e, &sys.c, &sys.m, &sys.h);
    let nf = e.ncols();
    let mut model = Model::new();
    let p = model.symmetric("P1", n);
    let y = model.matrix("Y1", n, c.nrows());
    let r = model.matrix("R1", nf, c.nrows());
    // No disturbance input (M with no columns): no ζ block and no ε²; no nonlinearity (H with
    // no columns, γ = 0): no Lipschitz block.
    let eps2 = (mm.ncols() > 0).then(|| model.scalar("eps2"));
    let eps_m = d.margin;
    let sigma_block = diag(sigma) - diag(&fault_error_weights(e, d.g1));
    // [e; e_f; ζ; φ̃]: (16)–(21) with the Lipschitz term's Schur complement done right and the
    // σ-modification's −Σ on e_f (docs/synth.md, "observer").
    let mut rows: Vec<Vec<Cell>> = vec![
        vec![
            Cell::from(
                (p * a - y * c).he()
                    + sys.s.transpose() * &sys.s
                    + c.transpose() * c
                    + 2.0 * d.observer_alpha * p,
            ),
            Cell::from(p * e - c.transpose() * r.t()),
        ],
        vec![Cell::Star, Cell::from(-sigma_block)],
    ];
    let mut extra: Vec<Expr> = Vec::new();
    if let Some(eps2) = eps2 {
        rows[0].push(Cell::from(p * mm));
        extra.push(-eps2.times_identity(mm.ncols()));
    }
    if h.ncols() > 0 {
        rows[0].push(Cell::from(p * h));
        extra.push(Expr::constant(
            DMatrix::identity(h.ncols(), h.ncols()) * -gamma_p.powi(-2),
        ));
    }
    for _ in &extra {
        rows[1].push(Cell::Zero);
    }
    let width = rows[0].len();
    for (k, block) in extra.into_iter().enumerate() {
        let diagonal = 2 + k;
        let row = (0..width)
            .map(|j| match j {
                j if j < diagonal => Cell::Star,
                j if j == diagonal => Cell::from(block.clone()),
                _ => Cell::Zero,
            })
            .collect();
        rows.push(row);
    }
    let lmi = Expr::block(rows);
    model.nsd(names::OBSERVER, lmi, eps_m)?;
    let radius = d.observer_radius;
    model.nsd(
        names::OBSERVER_DISK,
        Expr::block([
            [Cell::from(-radius * p), Cell::from(p * a - y * c)],
            [Cell::Star, Cell::from(-radius * p)],
        ]),
        eps_m,
    )?;
    model.psd(
        names::P_LOWER,
        p - Expr::identity(n) * (1.0 + BOUND_MARGIN),
        0.0,
    )?;
    model.nsd(
        names::P_UPPER,
        p - Expr::identity(n) * ((1.0 - BOUND_MARGIN) * d.p_max),
        0.0,
    )?;
    let eta = if exact_matching {
        model.equal(names::MATCHING, &e.transpose() * p, r * c)?;
        if let Some(eps2) = eps2 {
            model.minimize(eps2)?;
        }
        None
    } else {
        let eta = model.scalar("eta");
        let mismatch = &e.transpose() * p - r * c;
        model.psd(
            names::ETA,
            Expr::block([
                [Cell::from(eta.times_identity(nf)), Cell::from(mismatch)],
                [Cell::Star, Cell::from(eta.times_identity(n))],
            ]),
            eps_m,
        )?;
        match eps2 {
            Some(eps2) => model.minimize(eta + d.augmented_eps_weight * eps2)?,
            None => model.minimize(eta)?,
        }
        Some(eta)
    };
    Ok(ObserverModel {
        model,
        p,
        y,
        r,
        eps2,
        eta,
    })
}

/// A state-feedback model and its variables: Q = P₂⁻¹, W = K Q, λ, and the minimised bound
/// (k of W Wᵀ ⪯ k I, or γ∞).
pub struct FeedbackModel {
    pub model: Model,
    pub q: Var,
    pub w: Var,
    pub lambda: Var,
    pub bound: Var,
}

/// He(A_p Q − B_p W) + λ X Xᵀ + 2α Q (X = B_p or H, [`young_matrix`]): the (1,1) block
/// common to both feedback LMIs.
fn closed_loop_block(
    ctl: &ControlSystem,
    x: &DMatrix<f64>,
    q: Var,
    w: Var,
    lambda: Var,
    alpha: f64,
) -> Expr {
    (&ctl.a_p * q - &ctl.b_p * w).he() + lambda.times_matrix(&(x * x.transpose())) + 2.0 * alpha * q
}

fn feedback_disk(
    model: &mut Model,
    ctl: &ControlSystem,
    q: Var,
    w: Var,
    d: &DesignChoices,
) -> Result<(), ModelError> {
    let r = d.control_radius;
    model.nsd(
        names::FEEDBACK_DISK,
        Expr::block([
            [Cell::from(-r * q), Cell::from(&ctl.a_p * q - &ctl.b_p * w)],
            [Cell::Star, Cell::from(-r * q)],
        ]),
        d.margin,
    )
}

/// [[X, γ Q Sᵀ], [*, −λ I]]: the closed-loop block X with the Schur complement of the
/// Lipschitz term λ⁻¹γ² Q SᵀS Q (S = I for the octorotor: SPEC §5's γ Q); X alone when f = 0.
fn lipschitz_block(ctl: &ControlSystem, closed: Expr, q: Var, lambda: Var, gamma: f64) -> Expr {
    let k = ctl.s.nrows();
    if k == 0 {
        return closed;
    }
    Expr::block([
        [
            Cell::from(closed),
            Cell::from(lipschitz_coupling(ctl, q, gamma)),
        ],
        [Cell::Star, Cell::from(-lambda.times_identity(k))],
    ])
}

/// γ Q Sᵀ; γ Q itself when S = I (the octorotor), so that its model is term for term the one
/// SPEC §5's design has always solved (the committed gains reproduce bit for bit).
fn lipschitz_coupling(ctl: &ControlSystem, q: Var, gamma: f64) -> Expr {
    let n = ctl.a_p.nrows();
    if ctl.s == DMatrix::<f64>::identity(n, n) {
        gamma * q
    } else {
        gamma * (q * &ctl.s.transpose())
    }
}

/// The corrected controller LMI of SPEC §5 (F = W Q⁻¹).
///
/// `gamma` is the Lipschitz constant of `d.lipschitz_form` (γ_φ for the input form, γ_p for the
/// acceleration form; [`young_matrix`]).
pub fn feedback(
    ctl: &ControlSystem,
    gamma: f64,
    d: &DesignChoices,
) -> Result<FeedbackModel, ModelError> {
    let x = young_matrix(ctl, d.lipschitz_form);
    let (n, m) = (ctl.a_p.nrows(), ctl.b_p.ncols());
    let mut model = Model::new();
    let q = model.symmetric("Q", n);
    let w = model.matrix("W", m, n);
    let lambda = model.scalar("lambda");
    let k = model.scalar("k");
    let closed = closed_loop_block(ctl, &x, q, w, lambda, d.control_alpha);
    model.nsd(
        names::FEEDBACK,
        lipschitz_block(ctl, closed, q, lambda, gamma),
        d.margin,
    )?;
    if ctl.s.nrows() == 0 {
        // f = 0: λ is in no block; fix it.
        model.ge("lambda", lambda, 1.0)?;
    }
    feedback_disk(&mut model, ctl, q, w, d)?;
    model.psd(
        names::Q_LOWER,
        q - Expr::identity(n) * (1.0 + BOUND_MARGIN),
        0.0,
    )?;
    // [[(1 − δ) k I, W], [Wᵀ, I]] ⪰ 0 ⇔ W Wᵀ ⪯ (1 − δ) k I (Schur complement on the I block).
    model.psd(
        names::GAIN_BOUND,
        Expr::block([
            [
                Cell::from((1.0 - BOUND_MARGIN) * k.times_identity(m)),
                Cell::from(w),
            ],
            [Cell::Star, Cell::from(Expr::identity(n))],
        ]),
        0.0,
    )?;
    model.minimize(k)?;
    Ok(FeedbackModel {
        model,
        q,
        w,
        lambda,
        bound: k,
    })
}

/// B_w = [B_p, M_p] and C_z = diag(I4, 0.1 I4) of FTC-II (SPEC §7).
pub fn performance_channels(ctl: &ControlSystem) -> (DMatrix<f64>, DMatrix<f64>) {
    let n = ctl.a_p.nrows();
    let mut b_w = DMatrix::zeros(n, ctl.b_p.ncols() + ctl.m_p.ncols());
    b_w.columns_mut(0, ctl.b_p.ncols()).copy_from(&ctl.b_p);
    b_w.columns_mut(ctl.b_p.ncols(), ctl.m_p.ncols())
        .copy_from(&ctl.m_p);
    let c_z = DMatrix::from_fn(n, n, |i, j| match (i == j, i < 4) {
        (true, true) => 1.0,
        (true, false) => 0.1,
        _ => 0.0,
    });
    (b_w, c_z)
}

/// FTC-II's bounded-real LMI (K∞ = W Q⁻¹), minimising γ∞; `gamma` as for [`feedback`].
pub fn bounded_real(
    ctl: &ControlSystem,
    gamma: f64,
    d: &DesignChoices,
) -> Result<FeedbackModel, ModelError> {
    let x = young_matrix(ctl, d.lipschitz_form);
    let (n, m) = (ctl.a_p.nrows(), ctl.b_p.ncols());
    let (b_w, c_z) = performance_channels(ctl);
    let (nw, nz) = (b_w.ncols(), c_z.nrows());
    let mut model = Model::new();
    let q = model.symmetric("Q", n);
    let w = model.matrix("W", m, n);
    let lambda = model.scalar("lambda");
    let g = model.scalar("gamma_inf");
    model.nsd(
        names::BOUNDED_REAL,
        Expr::block([
            [
                Cell::from(closed_loop_block(ctl, &x, q, w, lambda, d.control_alpha)),
                Cell::from(b_w),
                Cell::from(q * &c_z.transpose()),
                Cell::from(lipschitz_coupling(ctl, q, gamma)),
            ],
            [
                Cell::Star,
                Cell::from(-g.times_identity(nw)),
                Cell::Zero,
                Cell::Zero,
            ],
            [
                Cell::Star,
                Cell::Star,
                Cell::from(-g.times_identity(nz)),
                Cell::Zero,
            ],
            [
                Cell::Star,
                Cell::Star,
                Cell::Star,
                Cell::from(-lambda.times_identity(ctl.s.nrows())),
            ],
        ]),
        d.margin,
    )?;
    feedback_disk(&mut model, ctl, q, w, d)?;
    model.psd(names::Q_POSITIVE, q, d.margin)?;
    model.minimize(g)?;
    Ok(FeedbackModel {
        model,
        q,
        w,
        lambda,
        bound: g,
    })
}
