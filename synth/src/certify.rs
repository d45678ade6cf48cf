//! `synth verify`: re-checks a gains file from its stored matrices alone.
//!
//! Every LMI of SPEC §5/§7 is re-assembled numerically — written out here a second time, not taken
//! from [`crate::lmis`], so that a mistake in one is caught by the other — from the file's plant
//! parameters, design choices, gains and certificates (Y₁ = P₁ L, W = K Q), and its extreme
//! eigenvalue is recomputed with nalgebra's symmetric eigensolver. The closed-loop matrices
//! A_p − B_p F, A_p − B_p K∞ and each observer's error matrix [[A − LC, E], [−ΓRC, −ΓΣ]] must have
//! every eigenvalue in the open left half plane, and every eigenvalue λ must satisfy
//! |R(λh)| < 1 for RK4's amplification factor R at the controller step h.

use ftc::ObserverDesign;
use ftc::gains::{Gains, dynamic_matrix};
use nalgebra::{Complex, DMatrix};
use serde::Serialize;

use crate::analysis::eigenvalues;
use crate::lmis::{self, diag, names};
use crate::systems::{ControlSystem, ObserverSystem};

/// One verified item.
#[derive(Debug, Clone, Serialize)]
pub struct Item {
    pub name: String,
    pub passed: bool,
    /// The recomputed number (margin, residual, largest real part …).
    pub value: f64,
    /// What it was compared with.
    pub detail: String,
}

/// Eigenvalue summary of one matrix.
#[derive(Debug, Clone, Serialize)]
pub struct Spectrum {
    pub name: String,
    /// (re, im) of every eigenvalue.
    pub eigenvalues: Vec<(f64, f64)>,
    pub max_real: f64,
    pub min_real: f64,
    pub max_abs: f64,
    /// max |λ| h at the controller step.
    pub max_abs_lambda_h: f64,
    /// max |R(λh)| of RK4 (< 1: inside the stability region).
    pub rk4_max_amplification: f64,
}

/// RK4's amplification factor R(z) = 1 + z + z²/2 + z³/6 + z⁴/24.
pub fn rk4_amplification(z: Complex<f64>) -> f64 {
    let one = Complex::new(1.0, 0.0);
    (one + z + z * z / 2.0 + z * z * z / 6.0 + z * z * z * z / 24.0).norm()
}

pub fn spectrum(name: &str, m: &DMatrix<f64>, h: f64) -> Option<Spectrum> {
    let ev = eigenvalues(m)?;
    let re = ev.iter().map(|z| z.re);
    Some(Spectrum {
        name: name.into(),
        eigenvalues: ev.iter().map(|z| (z.re, z.im)).collect(),
        max_real: re.clone().fold(f64::NEG_INFINITY, f64::max),
        min_real: re.fold(f64::INFINITY, f64::min),
        max_abs: ev.iter().map(|z| z.norm()).fold(0.0, f64::max),
        max_abs_lambda_h: ev.iter().map(|z| z.norm() * h).fold(0.0, f64::max),
        rk4_max_amplification: ev
            .iter()
            .map(|z| rk4_amplification(z * h))
            .fold(0.0, f64::max),
    })
}

fn block(rows: &[&[&DMatrix<f64>]]) -> DMatrix<f64> {
    let heights: Vec<usize> = rows.iter().map(|r| r[0].nrows()).collect();
    let widths: Vec<usize> = rows[0].iter().map(|m| m.ncols()).collect();
    let mut out = DMatrix::zeros(heights.iter().sum(), widths.iter().sum());
    let mut r0 = 0;
    for (i, row) in rows.iter().enumerate() {
        let mut c0 = 0;
        for (j, m) in row.iter().enumerate() {
            assert_eq!(m.shape(), (heights[i], widths[j]), "block ({i},{j})");
            out.view_mut((r0, c0), m.shape()).copy_from(m);
            c0 += widths[j];
        }
        r0 += heights[i];
    }
    out
}

fn he(m: &DMatrix<f64>) -> DMatrix<f64> {
    m + m.transpose()
}

fn z(r: usize, c: usize) -> DMatrix<f64> {
    DMatrix::zeros(r, c)
}

fn eye(n: usize) -> DMatrix<f64> {
    DMatrix::identity(n, n)
}

/// λ_max of a symmetrised matrix.
fn lambda_max(m: &DMatrix<f64>) -> f64 {
    let s = (m + m.transpose()) * 0.5;
    s.symmetric_eigenvalues().max()
}

fn lambda_min(m: &DMatrix<f64>) -> f64 {
    let s = (m + m.transpose()) * 0.5;
    s.symmetric_eigenvalues().min()
}

/// The observer LMI of SPEC §5 at given values (see `lmis::observer`).
#[allow(clippy::too_many_arguments)]
pub fn observer_lmi(
    sys: &ObserverSystem,
    p: &DMatrix<f64>,
    y: &DMatrix<f64>,
    r: &DMatrix<f64>,
    sigma: &[f64],
    eps2: f64,
    gamma_p: f64,
    alpha: f64,
    g1: f64,
) -> DMatrix<f64> {
    let (a, e, c, m, h) = (&sys.a, &sys.e, &sys.c, &sys.m, &sys.h);
    let (nf, nz, nh) = (e.ncols(), m.ncols(), h.ncols());
    let b11 =
        he(&(p * a - y * c)) + sys.s.transpose() * &sys.s + c.transpose() * c + p * (2.0 * alpha);
    let b12 = p * e - c.transpose() * r.transpose();
    let b13 = p * m;
    let b14 = p * h;
    // G₁ = g₁ diag(min(1, ‖E_i‖²)) (lmis::fault_error_weights), written out again.
    let g1_diag: Vec<f64> = (0..nf)
        .map(|j| g1 * e.column(j).norm_squared().min(1.0))
        .collect();
    let b22 = -(diag(sigma) - diag(&g1_diag));
    let b33 = eye(nz) * -eps2;
    let b44 = eye(nh) * -gamma_p.powi(-2);
    block(&[
        &[&b11, &b12, &b13, &b14],
        &[&b12.transpose(), &b22, &z(nf, nz), &z(nf, nh)],
        &[&b13.transpose(), &z(nz, nf), &b33, &z(nz, nh)],
        &[&b14.transpose(), &z(nh, nf), &z(nh, nz), &b44],
    ])
}

/// [[−r X, M], [Mᵀ, −r X]]: eigenvalues of the closed loop in the disk of radius r.
pub fn disk(x: &DMatrix<f64>, m: &DMatrix<f64>, radius: f64) -> DMatrix<f64> {
    let rx = x * -radius;
    block(&[&[&rx, m], &[&m.transpose(), &rx]])
}

/// The matrix X of the Young term λ X Xᵀ and its Lipschitz constant (see
/// `lmis::lipschitz_channel`): (B_p, γ_φ) in the input form, (H = [0; I4], γ_p) in the
/// acceleration form.
pub fn young_channel(
    ctl: &ControlSystem,
    form: ftc::gains::LipschitzForm,
    gamma_p: f64,
    gamma_phi: f64,
) -> (DMatrix<f64>, f64) {
    match form {
        ftc::gains::LipschitzForm::Input => (ctl.b_p.clone(), gamma_phi),
        ftc::gains::LipschitzForm::Acceleration => (ctl.h.clone(), gamma_p),
    }
}

/// The controller LMI (30) after congruence (see `lmis::feedback`); `x` and `gamma` from
/// [`young_channel`].
pub fn feedback_lmi(
    ctl: &ControlSystem,
    x: &DMatrix<f64>,
    q: &DMatrix<f64>,
    w: &DMatrix<f64>,
    lambda: f64,
    gamma: f64,
    alpha: f64,
) -> DMatrix<f64> {
    let b = &ctl.b_p;
    let b11 = he(&(&ctl.a_p * q - b * w)) + x * x.transpose() * lambda + q * (2.0 * alpha);
    let b12 = q * ctl.s.transpose() * gamma;
    let k = ctl.s.nrows();
    block(&[&[&b11, &b12], &[&b12.transpose(), &(eye(k) * -lambda)]])
}

/// FTC-II's bounded-real LMI (see `lmis::bounded_real`); `x` and `gamma` as for
/// [`feedback_lmi`].
#[allow(clippy::too_many_arguments)]
pub fn bounded_real_lmi(
    ctl: &ControlSystem,
    x: &DMatrix<f64>,
    q: &DMatrix<f64>,
    w: &DMatrix<f64>,
    lambda: f64,
    gamma_inf: f64,
    gamma: f64,
    alpha: f64,
) -> DMatrix<f64> {
    let b = &ctl.b_p;
    let (b_w, c_z) = lmis::performance_channels(ctl);
    let (nw, nz) = (b_w.ncols(), c_z.nrows());
    let b11 = he(&(&ctl.a_p * q - b * w)) + x * x.transpose() * lambda + q * (2.0 * alpha);
    let b13 = q * c_z.transpose();
    let b14 = q * ctl.s.transpose() * gamma;
    let nk = ctl.s.nrows();
    block(&[
        &[&b11, &b_w, &b13, &b14],
        &[
            &b_w.transpose(),
            &(eye(nw) * -gamma_inf),
            &z(nw, nz),
            &z(nw, nk),
        ],
        &[
            &b13.transpose(),
            &z(nz, nw),
            &(eye(nz) * -gamma_inf),
            &z(nz, nk),
        ],
        &[
            &b14.transpose(),
            &z(nk, nw),
            &z(nk, nz),
            &(eye(nk) * -lambda),
        ],
    ])
}

/// [[A − LC, E], [−ΓRC, −ΓΣ]]: the linear part of the estimator's error dynamics in (e, e_f).
pub fn observer_error_matrix(
    sys: &ObserverSystem,
    l: &DMatrix<f64>,
    r: &DMatrix<f64>,
    gamma: &[f64],
    sigma: &[f64],
) -> DMatrix<f64> {
    let g = diag(gamma);
    let top = &sys.a - l * &sys.c;
    let bottom_left = -(&g * r * &sys.c);
    let bottom_right = -(&g * diag(sigma));
    block(&[&[&top, &sys.e], &[&bottom_left, &bottom_right]])
}

/// The result of `synth verify`.
#[derive(Debug, Clone, Serialize)]
pub struct Verification {
    pub passed: bool,
    pub items: Vec<Item>,
    pub spectra: Vec<Spectrum>,
}

impl Verification {
    pub fn failures(&self) -> impl Iterator<Item = &Item> {
        self.items.iter().filter(|i| !i.passed)
    }
}

/// One LMI report of a gains file, as the checker compares it.
struct Reported {
    name: String,
    status: String,
    margin: f64,
}

struct Checker {
    items: Vec<Item>,
    /// ε_m of the file's design choices.
    eps: f64,
    reports: Vec<Reported>,
}

impl Checker {
    fn new(eps: f64, reports: impl IntoIterator<Item = (String, String, f64)>) -> Self {
        Self {
            items: Vec::new(),
            eps,
            reports: reports
                .into_iter()
                .map(|(name, status, margin)| Reported {
                    name,
                    status,
                    margin,
                })
                .collect(),
        }
    }

    fn push(&mut self, name: String, passed: bool, value: f64, detail: String) {
        self.items.push(Item {
            name,
            passed,
            value,
            detail,
        });
    }

    /// −λ_max(m) ≥ ½ ε_m (a strict LMI stays strictly definite, with room for round-off).
    fn negative(&mut self, problem: &str, lmi: &str, m: &DMatrix<f64>, strict: bool) -> f64 {
        let margin = -lambda_max(m);
        self.margin(problem, lmi, margin, strict);
        margin
    }

    fn positive(&mut self, problem: &str, lmi: &str, m: &DMatrix<f64>, strict: bool) -> f64 {
        let margin = lambda_min(m);
        self.margin(problem, lmi, margin, strict);
        margin
    }

    fn margin(&mut self, problem: &str, lmi: &str, margin: f64, strict: bool) {
        let eps = self.eps;
        // A non-strict bound (P ⪰ I written as P − I ⪰ 0) is accepted down to −1e-8 (the solver's
        // tolerance; the solve imposes it with a margin 100× larger, `lmis::BOUND_MARGIN`); a
        // strict one must keep half its requested margin.
        let floor = if strict {
            0.5 * eps
        } else {
            -lmis::BOUND_TOLERANCE
        };
        self.push(
            format!("{problem}: {lmi}"),
            margin >= floor,
            margin,
            format!("recomputed margin {margin:.6e}, required ≥ {floor:.1e}"),
        );
    }

    /// The file's reported margin must be the recomputed one (a report cannot claim more).
    fn reported(&mut self, problem: &str, recomputed: f64, scale: f64) {
        let Some(report) = self.reports.iter().find(|r| r.name == problem) else {
            self.push(
                format!("{problem}: report"),
                false,
                f64::NAN,
                "no LMI report of this name in the file".into(),
            );
            return;
        };
        let verified = report.status == "verified";
        let tol = 1e-3 * recomputed.abs() + 1e-13 * scale.max(1.0);
        let agrees = (report.margin - recomputed).abs() <= tol;
        self.push(
            format!("{problem}: reported status and margin"),
            verified && agrees && report.margin > 0.0,
            report.margin,
            format!(
                "file says status `{}`, margin {:.6e}; recomputed {recomputed:.6e} (tolerance {tol:.1e})",
                report.status, report.margin
            ),
        );
    }
}

fn matrix_norm(m: &DMatrix<f64>) -> f64 {
    m.iter().fold(0.0f64, |a, v| a.max(v.abs())) * m.nrows() as f64
}

/// One observer design's stored matrices, as [`check_observer`] re-checks them.
struct ObserverFile<'a> {
    /// The LMI report's name, and the spectra's prefix ("observer partitioned", "observer").
    problem: &'a str,
    label: String,
    sys: &'a ObserverSystem,
    l: &'a DMatrix<f64>,
    r: &'a DMatrix<f64>,
    p: &'a DMatrix<f64>,
    gamma: &'a [f64],
    sigma: &'a [f64],
    eps2: f64,
    /// `None`: the matching equality was imposed; else (23)'s η.
    eta: Option<f64>,
    /// γ₀, σ₀ the fault law's Γ, Σ must come from.
    gamma0: f64,
    sigma0: f64,
}

/// The design choices the observer checks need.
struct ObserverChoices {
    gamma_p: f64,
    alpha: f64,
    radius: f64,
    p_max: f64,
    g1: f64,
    step: f64,
}

/// Every check of one observer design: the LMI and its report, the disk, P₁'s bounds, the
/// matching equality or (23), Γ and Σ from γ₀ and σ₀, and the spectra.
fn check_observer(
    ck: &mut Checker,
    spectra: &mut Vec<Spectrum>,
    o: &ObserverFile<'_>,
    c: &ObserverChoices,
) {
    let (sys, p, l, r, problem) = (o.sys, o.p, o.l, o.r, o.problem);
    let n = sys.states();
    let y = p * l;
    let main = observer_lmi(sys, p, &y, r, o.sigma, o.eps2, c.gamma_p, c.alpha, c.g1);
    let margin = ck.negative(problem, names::OBSERVER, &main, true);
    ck.reported(problem, margin, matrix_norm(&main));
    let closed = &sys.a - l * &sys.c;
    ck.negative(
        problem,
        names::OBSERVER_DISK,
        &disk(p, &(p * &closed), c.radius),
        true,
    );
    ck.positive(problem, names::P_LOWER, &(p - eye(n)), false);
    ck.negative(problem, names::P_UPPER, &(p - eye(n) * c.p_max), false);
    let mismatch = sys.e.transpose() * p - r * &sys.c;
    match o.eta {
        None => {
            let residual = mismatch.amax();
            let tol = 1e-7 * p.amax().max(1.0);
            ck.push(
                format!("{problem}: {}", names::MATCHING),
                residual <= tol,
                residual,
                format!("max |Eᵀ P1 − R1 C| = {residual:.3e}, tolerance {tol:.1e}"),
            );
        }
        Some(eta) => {
            let q = sys.e.ncols();
            let m = block(&[
                &[&(eye(q) * eta), &mismatch],
                &[&mismatch.transpose(), &(eye(n) * eta)],
            ]);
            ck.positive(problem, names::ETA, &m, true);
        }
    }
    // The fault-law scales the certificate was made for (SPEC §4).
    let (gamma, sigma) = lmis::adaptation_gains(&sys.e, o.gamma0, o.sigma0);
    let agree = |a: &[f64], b: &[f64]| {
        a.len() == b.len()
            && a.iter()
                .zip(b)
                .all(|(x, y)| (x - y).abs() <= 1e-12 * y.abs())
    };
    ck.push(
        format!("{problem}: Γ, Σ from γ₀, σ₀"),
        agree(o.gamma, &gamma) && agree(o.sigma, &sigma),
        o.sigma0,
        format!("Γ_i = {}/‖E_i‖², Σ_i = {:e}·‖E_i‖²", o.gamma0, o.sigma0),
    );
    let err = observer_error_matrix(sys, l, r, o.gamma, o.sigma);
    push_spectrum(
        ck,
        spectra,
        &format!("{} error matrix [[A − LC, E], [−ΓRC, −ΓΣ]]", o.label),
        &err,
        c.step,
    );
    push_spectrum(ck, spectra, &format!("{} A − LC", o.label), &closed, c.step);
}

/// One state feedback's stored gain and certificate, as [`check_feedback`] re-checks it.
struct FeedbackFile<'a> {
    problem: &'a str,
    /// The closed loop's spectrum name ("A_p − B_p F").
    label: &'a str,
    ctl: &'a ControlSystem,
    /// The Young term's matrix and Lipschitz constant ([`young_channel`]).
    x: &'a DMatrix<f64>,
    gamma: f64,
    k: &'a DMatrix<f64>,
    q: &'a DMatrix<f64>,
    lambda: f64,
    /// k of W Wᵀ ⪯ k I (F) or γ∞ (the bounded-real LMI of K∞).
    bound: f64,
    bounded_real: bool,
    alpha: f64,
    radius: f64,
    step: f64,
}

/// Every check of one state feedback: its LMI and report, the disk, Q's bound and W Wᵀ ⪯ k I
/// (F) or Q ≻ 0 (K∞), and the closed loop's spectrum.
fn check_feedback(ck: &mut Checker, spectra: &mut Vec<Spectrum>, f: &FeedbackFile<'_>) {
    let (ctl, k, q, problem) = (f.ctl, f.k, f.q, f.problem);
    let (n, m) = (ctl.a_p.nrows(), ctl.b_p.ncols());
    let w = k * q;
    let (main, main_name) = if f.bounded_real {
        (
            bounded_real_lmi(ctl, f.x, q, &w, f.lambda, f.bound, f.gamma, f.alpha),
            names::BOUNDED_REAL,
        )
    } else {
        (
            feedback_lmi(ctl, f.x, q, &w, f.lambda, f.gamma, f.alpha),
            names::FEEDBACK,
        )
    };
    let margin = ck.negative(problem, main_name, &main, true);
    ck.reported(problem, margin, matrix_norm(&main));
    let closed = &ctl.a_p - &ctl.b_p * k;
    ck.negative(
        problem,
        names::FEEDBACK_DISK,
        &disk(q, &(&closed * q), f.radius),
        true,
    );
    if f.bounded_real {
        ck.positive(problem, names::Q_POSITIVE, q, true);
    } else {
        ck.positive(problem, names::Q_LOWER, &(q - eye(n)), false);
        let bound = block(&[&[&(eye(m) * f.bound), &w], &[&w.transpose(), &eye(n)]]);
        ck.positive(problem, names::GAIN_BOUND, &bound, false);
    }
    push_spectrum(ck, spectra, f.label, &closed, f.step);
}

/// Re-checks a (parsed and validated) gains file.
pub fn verify(gains: &Gains) -> Result<Verification, ftc::GainsError> {
    let d = gains.design;
    let params = &gains.plant;
    let mut ck = Checker::new(
        d.margin,
        gains
            .lmi
            .iter()
            .map(|r| (r.name.clone(), r.status.clone(), r.margin)),
    );
    let mut spectra = Vec::new();
    let gamma_p = gains.gamma_p.ok_or_else(|| ftc::GainsError::Invalid {
        field: "gamma_p".into(),
        reason: "missing: the observer LMI cannot be re-assembled without it".into(),
    })?;
    let gamma_phi = gains.gamma_phi.ok_or_else(|| ftc::GainsError::Invalid {
        field: "gamma_phi".into(),
        reason: "missing: the controller LMI cannot be re-assembled without it".into(),
    })?;
    let recomputed = crate::lipschitz::bounds(params, &gains.envelope);
    for (name, stored, fresh) in [
        ("gamma_p", gamma_p, recomputed.gamma_p),
        ("gamma_phi", gamma_phi, recomputed.gamma_phi),
    ] {
        ck.push(
            format!("{name} over the file's envelope"),
            stored >= fresh * (1.0 - 1e-12),
            stored,
            format!("file {stored:.9}, recomputed from the envelope {fresh:.9}"),
        );
    }

    let choices = ObserverChoices {
        gamma_p,
        alpha: d.observer_alpha,
        radius: d.observer_radius,
        p_max: d.p_max,
        g1: d.g1,
        step: d.step,
    };
    for (design, problem, cert) in [
        (
            ObserverDesign::Partitioned,
            crate::design::OBSERVER_B,
            &gains.certificate.partitioned,
        ),
        (
            ObserverDesign::Augmented,
            crate::design::OBSERVER_A,
            &gains.certificate.augmented,
        ),
    ] {
        let og = gains.observer(design);
        let section = format!("observer.{}", design.name());
        let n = design.observer_states();
        let sys = ObserverSystem::new(design, params, og.a_f);
        let l = dynamic_matrix(&format!("{section}.L"), &og.l, n, 8)?;
        let r = dynamic_matrix(&format!("{section}.R"), &og.r, 8, 8)?;
        let p = dynamic_matrix(&format!("certificate.{}.P", design.name()), &cert.p, n, n)?;
        let (eta, sigma0) = match design {
            ObserverDesign::Partitioned => (None, d.sigma0),
            ObserverDesign::Augmented => (Some(cert.eta.unwrap_or(f64::NAN)), d.augmented_sigma0),
        };
        check_observer(
            &mut ck,
            &mut spectra,
            &ObserverFile {
                problem,
                label: format!("observer {}", design.name()),
                sys: &sys,
                l: &l,
                r: &r,
                p: &p,
                gamma: &og.gamma,
                sigma: &og.sigma,
                eps2: cert.eps2,
                eta,
                gamma0: d.gamma0,
                sigma0,
            },
            &choices,
        );
    }

    let ctl = ControlSystem::new(params);
    let (x, gamma) = young_channel(&ctl, d.lipschitz_form, gamma_p, gamma_phi);
    for (problem, field, gain_rows, cert, bounded_real, label) in [
        (
            crate::design::FEEDBACK,
            "F",
            &gains.f,
            &gains.certificate.f,
            false,
            "A_p − B_p F",
        ),
        (
            crate::design::FTC2,
            "ftc2.k_inf",
            &gains.ftc2.k_inf,
            &gains.certificate.k_inf,
            true,
            "A_p − B_p K∞",
        ),
    ] {
        let k = dynamic_matrix(field, gain_rows, 4, 8)?;
        let q = dynamic_matrix(&format!("certificate.{field}.Q"), &cert.q, 8, 8)?;
        check_feedback(
            &mut ck,
            &mut spectra,
            &FeedbackFile {
                problem,
                label,
                ctl: &ctl,
                x: &x,
                gamma,
                k: &k,
                q: &q,
                lambda: cert.lambda,
                bound: cert.bound,
                bounded_real,
                alpha: d.control_alpha,
                radius: d.control_radius,
                step: d.step,
            },
        );
        if bounded_real && let Some(g) = gains.ftc2.gamma_inf {
            ck.push(
                format!("{problem}: γ∞ in ftc2 = certificate's"),
                g == cert.bound,
                g,
                format!("ftc2.gamma_inf {g}, certificate.k_inf.bound {}", cert.bound),
            );
        }
    }
    let passed = ck.items.iter().all(|i| i.passed);
    Ok(Verification {
        passed,
        items: ck.items,
        spectra,
    })
}

fn push_spectrum(
    ck: &mut Checker,
    spectra: &mut Vec<Spectrum>,
    name: &str,
    m: &DMatrix<f64>,
    h: f64,
) {
    match spectrum(name, m, h) {
        Some(s) => {
            ck.push(
                format!("{name}: eigenvalues in the open left half plane"),
                s.max_real < 0.0,
                s.max_real,
                format!("max Re λ = {:.6e}", s.max_real),
            );
            ck.push(
                format!("{name}: inside RK4's stability region at h = {h} s"),
                s.rk4_max_amplification < 1.0,
                s.max_abs_lambda_h,
                format!(
                    "max |λ| h = {:.4}, max |R(λh)| = {:.6}",
                    s.max_abs_lambda_h, s.rk4_max_amplification
                ),
            );
            spectra.push(s);
        }
        None => ck.push(
            format!("{name}: eigenvalues"),
            false,
            f64::NAN,
            "the Schur iteration did not converge".into(),
        ),
    }
}

/// `synth verify --system FILE --gains GAINS`: every LMI of a system design re-assembled from
/// the system file and the gains file's matrices, as [`verify`] does for the octorotor.
pub fn verify_system(
    sys: &lipsys::System,
    gains: &lipsys::gains::SystemGains,
) -> Result<Verification, lipsys::gains::GainsError> {
    use lipsys::gains::GainsError;
    let resolved = gains.validate()?;
    gains.check_system(sys)?;
    let d = &gains.design;
    let mut ck = Checker::new(
        d.margin,
        gains
            .lmi
            .iter()
            .map(|r| (r.name.clone(), r.status.clone(), r.margin)),
    );
    let mut spectra = Vec::new();
    let l = &gains.lipschitz;
    match lipsys::lipschitz::bound(sys) {
        Ok(fresh) => {
            ck.push(
                "γ over the system file's box".into(),
                l.gamma >= fresh.gamma * (1.0 - 1e-12) && l.method == fresh.method.code(),
                l.gamma,
                format!(
                    "file {:.9} ({}), recomputed {:.9} ({})",
                    l.gamma,
                    l.method,
                    fresh.gamma,
                    fresh.method.code()
                ),
            );
            if let (Some(stored), Some(fresh)) = (l.gamma_input, fresh.gamma_input) {
                ck.push(
                    "γ_input over the box".into(),
                    stored >= fresh * (1.0 - 1e-12),
                    stored,
                    format!("file {stored:.9}, recomputed {fresh:.9}"),
                );
            }
        }
        Err(e) => ck.push(
            "γ over the system file's box".into(),
            false,
            f64::NAN,
            e.to_string(),
        ),
    }
    let structure = crate::general::Structure::of_gains(sys, gains)?;
    let o = &gains.observer;
    let obs = crate::general::observer_system(sys, &structure, o.a_f);
    let eta = match o.matching.as_str() {
        "exact" => None,
        _ => Some(gains.certificate.eta.ok_or_else(|| GainsError::Invalid {
            field: "certificate.eta".into(),
            reason: "missing: the relaxed matching needs (23)'s η".into(),
        })?),
    };
    check_observer(
        &mut ck,
        &mut spectra,
        &ObserverFile {
            problem: structure.problem(),
            label: "observer".into(),
            sys: &obs,
            l: &resolved.l,
            r: &resolved.r,
            p: &resolved.p,
            gamma: &o.gamma,
            sigma: &o.sigma,
            eps2: gains.certificate.eps2.unwrap_or(0.0),
            eta,
            gamma0: o.gamma0,
            sigma0: o.sigma0,
        },
        &ObserverChoices {
            gamma_p: l.gamma,
            alpha: d.observer_alpha,
            radius: d.observer_radius,
            p_max: d.p_max,
            g1: d.g1,
            step: d.step,
        },
    );

    let ctl = crate::general::control_system(sys);
    let (x, gamma) = match gains.control.lipschitz_form.as_str() {
        "input" => (
            ctl.b_p.clone(),
            l.gamma_input.ok_or_else(|| GainsError::Invalid {
                field: "lipschitz.gamma_input".into(),
                reason: "missing: control.lipschitz_form = \"input\" needs it".into(),
            })?,
        ),
        _ => (ctl.h.clone(), l.gamma),
    };
    let cert = &gains.certificate;
    check_feedback(
        &mut ck,
        &mut spectra,
        &FeedbackFile {
            problem: crate::general::FEEDBACK,
            label: "A − B F",
            ctl: &ctl,
            x: &x,
            gamma,
            k: &resolved.f,
            q: &resolved.q,
            lambda: cert.lambda,
            bound: cert.k,
            bounded_real: false,
            alpha: d.control_alpha,
            radius: d.control_radius,
            step: d.step,
        },
    );

    // The sampled-data loop (crate::sampled), recomputed from the two files.
    let sd = &gains.sampled;
    let required = crate::general::required_decay_of(d.control_alpha);
    ck.push(
        "sampled-data loop: required decay".into(),
        (sd.required_decay - required).abs() <= 1e-12 * required.max(1.0),
        sd.required_decay,
        format!(
            "file {} 1/s, ½ control_alpha = {required} 1/s",
            sd.required_decay
        ),
    );
    for l in crate::general::sampled_loops(sys, gains)? {
        let stored = sd
            .loops
            .iter()
            .find(|s| s.variant == l.variant && (s.step - l.step).abs() <= 1e-15 * l.step);
        let agrees = stored.is_some_and(|s| {
            (s.spectral_radius - l.spectral_radius).abs() <= 1e-9 * l.spectral_radius.max(1.0)
        });
        ck.push(
            format!(
                "sampled-data loop ({}, h = {} s): ln ρ(T)/h ≤ −{required}",
                l.variant, l.step
            ),
            crate::general::loop_passes(&l, required) && agrees,
            l.decay_rate,
            format!(
                "ρ(T) = {:.9} (ln ρ / h = {:.4}; dominant s = {:.3} {:+.3}i; continuous max Re λ \
                 = {:.4}){}",
                l.spectral_radius,
                l.decay_rate,
                l.dominant.0,
                l.dominant.1,
                l.continuous_max_real,
                match stored {
                    None => "; not in the file".to_string(),
                    Some(s) if !agrees => format!("; the file says ρ = {:.9}", s.spectral_radius),
                    _ => String::new(),
                }
            ),
        );
    }
    let passed = ck.items.iter().all(|i| i.passed);
    Ok(Verification {
        passed,
        items: ck.items,
        spectra,
    })
}
