//! `synth design`: Lipschitz constants, the four LMIs of SPEC §5/§7, the gains file.

use ftc::ObserverDesign;
use ftc::gains::{
    Certificates, DesignChoices, Envelope, FORMAT_VERSION, FeedbackCertificate, Ftc1Gains,
    Ftc2Gains, Gains, LipschitzForm, LmiReport, ObserverCertificate, ObserverGains, ObserverSet,
    SolverInfo, rows_of,
};
use lmi::{Bisection, ModelError, Settings, Solution, Status};
use nalgebra::DMatrix;
use octorotor::PlantParams;
use serde::Serialize;

use crate::lipschitz::{self, LipschitzBounds};
use crate::lmis::{self, names};
use crate::systems::{ControlSystem, ObserverSystem};

/// Clarabel's version, read from Cargo.lock at build time (its version constant is private).
pub const CLARABEL_VERSION: &str = env!("SYNTH_CLARABEL_VERSION");

/// Why a design did not produce a gains file.
#[derive(Debug, thiserror::Error)]
pub enum DesignError {
    #[error("{problem}: model error: {source}")]
    Model {
        problem: String,
        #[source]
        source: ModelError,
    },
    #[error("{problem}: {status}{detail}")]
    NotVerified {
        problem: String,
        status: Status,
        detail: String,
    },
    #[error(
        "observer A (augmented): no Σ scale σ₀ in [{lo:e}, {hi:e}] gave a verified solve ({outcome})"
    )]
    SigmaSearch { lo: f64, hi: f64, outcome: String },
    #[error("{0}")]
    Invalid(String),
}

/// One check of a solve, for reports.
#[derive(Debug, Clone, Serialize)]
pub struct CheckSummary {
    pub name: String,
    pub passed: bool,
    /// Achieved margin (LMIs, bounds) or residual (equalities).
    pub value: f64,
    pub kind: &'static str,
}

/// What one LMI solve reported, as `synth` prints and writes it.
#[derive(Debug, Clone, Serialize)]
pub struct LmiSummary {
    pub name: String,
    pub status: String,
    pub verified: bool,
    pub clarabel_status: String,
    pub iterations: u32,
    pub objective: f64,
    /// Achieved margin of the problem's main LMI (−λ_max of the assembled matrix).
    pub margin: f64,
    pub unknowns: usize,
    pub assembly_s: f64,
    pub clarabel_s: f64,
    /// Clarabel's own `solve_time` (its setup excluded), as cvxpy reports it too.
    pub clarabel_reported_s: f64,
    /// CPU time of Clarabel's solve on its thread (see `lmi::Timing::clarabel_cpu`).
    pub clarabel_cpu_s: f64,
    pub verification_s: f64,
    pub solve_time_s: f64,
    pub checks: Vec<CheckSummary>,
}

impl LmiSummary {
    pub fn new(name: &str, main: &str, unknowns: usize, sol: &Solution) -> Self {
        let r = &sol.report;
        let checks: Vec<CheckSummary> = r
            .checks
            .iter()
            .map(|c| match c {
                lmi::Check::Margin {
                    name,
                    achieved,
                    passed,
                    ..
                } => CheckSummary {
                    name: name.clone(),
                    passed: *passed,
                    value: *achieved,
                    kind: "margin",
                },
                lmi::Check::Equality {
                    name,
                    residual,
                    passed,
                    ..
                } => CheckSummary {
                    name: name.clone(),
                    passed: *passed,
                    value: *residual,
                    kind: "residual",
                },
            })
            .collect();
        let t = &r.timing;
        Self {
            name: name.into(),
            status: sol.status.to_string(),
            verified: sol.is_verified(),
            clarabel_status: format!("{:?}", r.solver_status),
            iterations: r.iterations,
            objective: r.objective,
            margin: r
                .check(main)
                .and_then(|c| c.achieved_margin())
                .unwrap_or(f64::NAN),
            unknowns,
            assembly_s: t.assembly.as_secs_f64(),
            clarabel_s: t.clarabel.as_secs_f64(),
            clarabel_reported_s: t.clarabel_reported,
            clarabel_cpu_s: t.clarabel_cpu.as_secs_f64(),
            verification_s: t.verification.as_secs_f64(),
            solve_time_s: (t.assembly + t.clarabel + t.verification).as_secs_f64(),
            checks,
        }
    }

    pub fn to_file_report(&self) -> LmiReport {
        LmiReport {
            name: self.name.clone(),
            status: if self.verified {
                "verified".into()
            } else {
                self.status.clone()
            },
            iterations: self.iterations,
            objective: self.objective,
            margin: self.margin,
            solve_time_s: self.solve_time_s,
        }
    }
}

/// Problem names (the `name` of each LMI report).
pub const OBSERVER_B: &str = "observer B (partitioned)";
pub const OBSERVER_A: &str = "observer A (augmented)";
pub const FEEDBACK: &str = "controller F";
pub const FTC2: &str = "FTC-II K∞ (bounded real)";

/// A solved observer design.
#[derive(Debug, Clone)]
pub struct ObserverResult {
    pub design: ObserverDesign,
    pub summary: LmiSummary,
    pub p: DMatrix<f64>,
    pub l: DMatrix<f64>,
    pub r: DMatrix<f64>,
    pub eps2: f64,
    pub eta: Option<f64>,
    pub gamma: Vec<f64>,
    pub sigma: Vec<f64>,
    pub sigma0: f64,
}

/// A solved state feedback (F or K∞).
#[derive(Debug, Clone)]
pub struct FeedbackResult {
    pub summary: LmiSummary,
    pub gain: DMatrix<f64>,
    pub q: DMatrix<f64>,
    pub lambda: f64,
    pub bound: f64,
}

/// The σ₀ search of design A.
#[derive(Debug, Clone, Serialize)]
pub struct SigmaSearch {
    /// Smallest σ₀ verified feasible.
    pub threshold: f64,
    /// Closest σ₀ below it that did not verify.
    pub not_verified: Option<f64>,
    pub steps: usize,
    /// Speculative solves the bisection did not need (`lmi::Bisection::discarded`).
    pub discarded: usize,
    pub used: f64,
    /// CPU time by which the bisection's second thread outlasted the first
    /// (`lmi::Bisection::speculative_excess_cpu`, summed over the tries).
    #[serde(skip)]
    pub speculative_excess_cpu: std::time::Duration,
}

/// Everything a design produced.
#[derive(Debug, Clone)]
pub struct Design {
    pub params: PlantParams,
    pub envelope: Envelope,
    pub choices: DesignChoices,
    pub lipschitz: LipschitzBounds,
    pub partitioned: ObserverResult,
    pub augmented: ObserverResult,
    pub sigma_search: SigmaSearch,
    pub feedback: FeedbackResult,
    pub ftc2: FeedbackResult,
    pub default_observer: ObserverDesign,
    pub settings: Settings,
    /// CPU time along the design's longest chain of dependent work (the set-up, then the
    /// longer of design A's bisection — each round counted at its longer thread — and
    /// observer B, F and K∞): its wall time on otherwise idle cores, whatever the load.
    pub critical_path_cpu: std::time::Duration,
}

pub fn require(problem: &str, sol: &Solution) -> Result<(), DesignError> {
    if sol.is_verified() {
        return Ok(());
    }
    let failed: Vec<String> = sol
        .report
        .checks
        .iter()
        .filter(|c| !c.passed())
        .map(|c| match c {
            lmi::Check::Margin {
                name,
                achieved,
                threshold,
                ..
            } => format!("{name}: margin {achieved:.3e} < accepted {threshold:.3e}"),
            lmi::Check::Equality {
                name,
                residual,
                tolerance,
                ..
            } => format!("{name}: residual {residual:.3e} > accepted {tolerance:.3e}"),
        })
        .collect();
    let detail = if failed.is_empty() || !matches!(sol.status, Status::SolvedButUnverified) {
        String::new()
    } else {
        format!(" (failed: {})", failed.join(", "))
    };
    Err(DesignError::NotVerified {
        problem: problem.into(),
        status: sol.status,
        detail,
    })
}

pub fn model_err(problem: &str) -> impl Fn(ModelError) -> DesignError + '_ {
    move |source| DesignError::Model {
        problem: problem.into(),
        source,
    }
}

/// Whether the observer LMI of `sys` imposes the matching equality: the octorotor's design B
/// always (C_r = I), its design A never (its zeros at s = 0), and a system file's design where
/// `synth analyze` finds it possible ([`ObserverSystem::exact_matching`]).
fn exact_matching(sys: &ObserverSystem) -> bool {
    sys.exact_matching
}

/// The observer model of one design at Σ_i = σ₀ ‖E_i‖², with Γ and Σ.
fn observer_problem(
    sys: &ObserverSystem,
    gamma_p: f64,
    sigma0: f64,
    d: &DesignChoices,
) -> Result<(lmis::ObserverModel, Vec<f64>, Vec<f64>), ModelError> {
    let (gamma, sigma) = lmis::adaptation_gains(&sys.e, d.gamma0, sigma0);
    let om = lmis::observer(sys, gamma_p, &sigma, exact_matching(sys), d)?;
    Ok((om, gamma, sigma))
}

fn observer_problem_name(sys: &ObserverSystem) -> &'static str {
    match sys.design {
        ObserverDesign::Partitioned => OBSERVER_B,
        ObserverDesign::Augmented => OBSERVER_A,
    }
}

/// Builds and solves the observer model at σ₀ (unchecked: the caller `require`s it).
pub fn solve_observer_at(
    sys: &ObserverSystem,
    gamma_p: f64,
    sigma0: f64,
    d: &DesignChoices,
    settings: &Settings,
) -> Result<Solution, DesignError> {
    solve_observer_model(sys, gamma_p, sigma0, d, settings)
        .map_err(model_err(observer_problem_name(sys)))
}

/// Builds and solves the observer model of [`observer_problem`].
fn solve_observer_model(
    sys: &ObserverSystem,
    gamma_p: f64,
    sigma0: f64,
    d: &DesignChoices,
    settings: &Settings,
) -> Result<Solution, ModelError> {
    observer_problem(sys, gamma_p, sigma0, d)?
        .0
        .model
        .solve(settings)
}

/// The observer gains and certificate of `sol`, a solve of [`observer_problem`] at `sigma0`.
pub fn observer_result(
    sys: &ObserverSystem,
    gamma_p: f64,
    sigma0: f64,
    d: &DesignChoices,
    sol: &Solution,
) -> Result<ObserverResult, DesignError> {
    let problem = observer_problem_name(sys);
    // The model is rebuilt for its variable handles (the same for the same inputs).
    let (om, gamma, sigma) =
        observer_problem(sys, gamma_p, sigma0, d).map_err(model_err(problem))?;
    let summary = LmiSummary::new(problem, names::OBSERVER, om.model.num_unknowns(), sol);
    let p = sol.value(om.p);
    let y = sol.value(om.y);
    let l = p
        .clone()
        .try_inverse()
        .map(|pi| pi * &y)
        .unwrap_or_else(|| DMatrix::from_element(y.nrows(), y.ncols(), f64::NAN));
    Ok(ObserverResult {
        design: sys.design,
        summary,
        r: sol.value(om.r),
        eps2: om.eps2.map_or(0.0, |v| sol.scalar(v)),
        eta: om.eta.map(|e| sol.scalar(e)),
        p,
        l,
        gamma,
        sigma,
        sigma0,
    })
}

/// Solves one observer design at Σ_i = σ₀ ‖E_i‖².
pub fn solve_observer(
    sys: &ObserverSystem,
    gamma_p: f64,
    sigma0: f64,
    d: &DesignChoices,
    settings: &Settings,
) -> Result<(Solution, ObserverResult), DesignError> {
    let problem = observer_problem_name(sys);
    let sol =
        solve_observer_model(sys, gamma_p, sigma0, d, settings).map_err(model_err(problem))?;
    let result = observer_result(sys, gamma_p, sigma0, d, &sol)?;
    Ok((sol, result))
}

/// Where design A's σ₀ threshold lies on every airframe measured (0.0503 on SPEC §2's and on
/// each of the family's tried, `synth/examples/family_bench.rs`: Σ scales with ‖E_i‖², which
/// takes the airframe out of it). It only steers which point [`augmented_sigma`] solves
/// speculatively beside the one the bisection needs; the result does not depend on it.
pub const EXPECTED_SIGMA0_THRESHOLD: f64 = 0.05;

/// Design A's Σ: the smallest σ₀ (bisected on log σ₀) at which the LMI verifies, times the
/// factor; with the solve of design A at that σ₀ (unchecked: the caller `require`s it).
///
/// The bisection runs on two threads ([`lmi::bisect_speculative`]), the second solving the
/// point the bisection needs next if the current one comes out as
/// [`EXPECTED_SIGMA0_THRESHOLD`] predicts, and the final solve beside the last probe: the same
/// points, result and bits as the sequential bisection followed by the final solve.
pub fn augmented_sigma(
    sys: &ObserverSystem,
    gamma_p: f64,
    d: &DesignChoices,
    settings: &Settings,
) -> Result<(SigmaSearch, Solution), DesignError> {
    // Σ − G₁ ≻ 0 needs σ₀ ‖E_i‖² > g₁ min(1, ‖E_i‖²) on every channel
    // (lmis::fault_error_weights): start just above that floor.
    let floor = lmis::channel_scales(&sys.e)
        .into_iter()
        .fold(0.0f64, |f, s| f.max(s.recip().min(1.0)));
    let lo = (d.g1 * floor * 1.01).ln();
    let expected = EXPECTED_SIGMA0_THRESHOLD.ln();
    let used = |log_threshold: f64| d.augmented_sigma_factor * log_threshold.exp();
    // The feasible end is σ₀ = 1e3; where Σ = 1e3 ‖E_i‖² is too stiff for the solver to verify
    // (Σ up to 1e5 against B_τ entries below 1 on heavy frames), 1e2 and then 10.
    let mut hi = 1e3f64.ln();
    let mut bisection: Bisection;
    let (mut discarded, mut excess) = (0, std::time::Duration::ZERO);
    loop {
        bisection = lmi::bisect_speculative(
            hi,
            lo,
            0.01,
            |log_s| log_s >= expected,
            |log_s| solve_observer_model(sys, gamma_p, log_s.exp(), d, settings),
            |log_threshold| solve_observer_model(sys, gamma_p, used(log_threshold), d, settings),
        )
        .map_err(model_err(OBSERVER_A))?;
        discarded += bisection.discarded;
        excess += bisection.speculative_excess_cpu;
        let retry = bisection.outcome == lmi::BisectOutcome::FeasibleEndNotVerified
            && hi > 10f64.ln() + 1e-9
            && 10f64.ln() > lo;
        if !retry {
            break;
        }
        hi -= 10f64.ln();
    }
    match (bisection.outcome, bisection.feasible, bisection.follow_up) {
        (lmi::BisectOutcome::FeasibleEndNotVerified, _, _) | (_, None, _) | (_, _, None) => {
            Err(DesignError::SigmaSearch {
                lo: lo.exp(),
                hi: hi.exp(),
                outcome: format!("{:?}", bisection.outcome),
            })
        }
        (_, Some(t), Some(final_solve)) => Ok((
            SigmaSearch {
                threshold: t.exp(),
                not_verified: bisection.not_verified.map(f64::exp),
                steps: bisection.steps.len(),
                discarded,
                used: used(t),
                speculative_excess_cpu: excess,
            },
            final_solve,
        )),
    }
}

pub fn solve_feedback(
    problem: &str,
    fm: lmis::FeedbackModel,
    main: &str,
    settings: &Settings,
) -> Result<FeedbackResult, DesignError> {
    let sol = fm.model.solve(settings).map_err(model_err(problem))?;
    require(problem, &sol)?;
    let summary = LmiSummary::new(problem, main, fm.model.num_unknowns(), &sol);
    let q = sol.value(fm.q);
    let w = sol.value(fm.w);
    let gain = &w
        * q.clone()
            .try_inverse()
            .ok_or_else(|| DesignError::Invalid(format!("{problem}: Q is singular")))?;
    Ok(FeedbackResult {
        summary,
        gain,
        q,
        lambda: sol.scalar(fm.lambda),
        bound: sol.scalar(fm.bound),
    })
}

/// F and K∞ in the input form of the Lipschitz term (SPEC §5), or, when either is not verified
/// there, both in the acceleration form (`LipschitzForm`, docs/synth.md); the error of an
/// airframe infeasible in both says which quantities make it so and which options to change.
fn state_feedback(
    ctl: &ControlSystem,
    lipschitz: &LipschitzBounds,
    choices: &DesignChoices,
    settings: &Settings,
) -> Result<(LipschitzForm, FeedbackResult, FeedbackResult), DesignError> {
    let mut failures = Vec::new();
    for form in [LipschitzForm::Input, LipschitzForm::Acceleration] {
        let d = DesignChoices {
            lipschitz_form: form,
            ..*choices
        };
        let gamma = lipschitz.for_form(form);
        let both = solve_feedback(
            FEEDBACK,
            lmis::feedback(ctl, gamma, &d).map_err(model_err(FEEDBACK))?,
            names::FEEDBACK,
            settings,
        )
        .and_then(|feedback| {
            let ftc2 = solve_feedback(
                FTC2,
                lmis::bounded_real(ctl, gamma, &d).map_err(model_err(FTC2))?,
                names::BOUNDED_REAL,
                settings,
            )?;
            Ok((form, feedback, ftc2))
        });
        match both {
            Ok(result) => return Ok(result),
            Err(e) => failures.push(format!("{} form: {e}", form.name())),
        }
    }
    let b_tau: Vec<String> = (0..4)
        .map(|i| format!("{:.4}", ctl.b_p[(4 + i, i)]))
        .collect();
    Err(DesignError::Invalid(format!(
        "the state feedback has no verified solution for this airframe ({}). Both forms of the \
         Lipschitz term were tried: the input form needs the nonlinearity γ_φ = {:.4} acting through \
         B_τ = diag({}) to be dominated inside the disk of radius r = {} with decay α = {}; the \
         acceleration form needs γ_p = {:.4} dominated through the same gains. Raise \
         --control-radius (a faster closed loop), lower --control-alpha, or fly a smaller \
         envelope (smaller angles and rates lower γ_p and γ_φ)",
        failures.join("; "),
        lipschitz.gamma_phi,
        b_tau.join(", "),
        choices.control_radius,
        choices.control_alpha,
        lipschitz.gamma_p,
    )))
}

/// How design A's σ₀ is chosen.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum AugmentedSigma {
    /// SPEC §5: bisect for the smallest feasible σ₀ and use `augmented_sigma_factor` × it.
    Bisect,
    /// Use this σ₀ (skips the bisection; for benchmarks and experiments).
    Fixed(f64),
}

/// The whole design for one plant.
pub fn design(
    params: &PlantParams,
    envelope: &Envelope,
    choices: &DesignChoices,
    a_f: f64,
    default_observer: ObserverDesign,
    settings: &Settings,
) -> Result<Design, DesignError> {
    design_with(
        params,
        envelope,
        choices,
        a_f,
        default_observer,
        AugmentedSigma::Bisect,
        settings,
    )
}

/// The filter pole a_f of `synth design`'s default (A_f = a_f I4).
pub const DEFAULT_A_F: f64 = 10.0;

/// What `synth design --plant FILE` runs at its defaults: SPEC §2's envelope and design choices,
/// a_f = [`DEFAULT_A_F`], design B for controller code 0, Clarabel's default tolerances.
pub fn design_at_defaults(params: &PlantParams) -> Result<Design, DesignError> {
    design(
        params,
        &Envelope::default(),
        &DesignChoices::default(),
        DEFAULT_A_F,
        ObserverDesign::Partitioned,
        &Settings::default(),
    )
}

/// [`design`] with a choice of how design A's σ₀ is found.
pub fn design_with(
    params: &PlantParams,
    envelope: &Envelope,
    choices: &DesignChoices,
    a_f: f64,
    default_observer: ObserverDesign,
    sigma: AugmentedSigma,
    settings: &Settings,
) -> Result<Design, DesignError> {
    let cpu_started = lmi::thread_cpu_time();
    params
        .validate()
        .map_err(|e| DesignError::Invalid(e.to_string()))?;
    if !(a_f.is_finite() && a_f > 0.0) {
        return Err(DesignError::Invalid(format!(
            "a_f = {a_f}: must be finite and > 0"
        )));
    }
    let lipschitz = lipschitz::bounds(params, envelope);
    let mut d = *choices;
    if let AugmentedSigma::Fixed(s) = sigma
        && !(s.is_finite() && s > 0.0)
    {
        return Err(DesignError::Invalid(format!(
            "design A σ₀ = {s}: must be finite and > 0"
        )));
    }

    // The four problems are independent: solve them on separate threads (each solve is
    // single-threaded — `Settings::blas_threads`, `Settings::kkt_threads` — so the results are
    // the same bits as a sequential run). Design A's σ bisection is the long pole; the other
    // three share the second thread.
    let ctl = ControlSystem::new(params);
    let set_up_cpu = lmi::thread_cpu_time().saturating_sub(cpu_started);
    let (augmented_branch, others) = std::thread::scope(|scope| {
        let d_a = d;
        let augmented = scope.spawn(move || -> Result<_, DesignError> {
            let cpu_started = lmi::thread_cpu_time();
            let sys_a = ObserverSystem::new(ObserverDesign::Augmented, params, a_f);
            let (sigma_search, sol_a) = match sigma {
                AugmentedSigma::Bisect => {
                    augmented_sigma(&sys_a, lipschitz.gamma_p, &d_a, settings)?
                }
                AugmentedSigma::Fixed(s) => (
                    SigmaSearch {
                        threshold: s / d_a.augmented_sigma_factor,
                        not_verified: None,
                        steps: 0,
                        discarded: 0,
                        used: s,
                        speculative_excess_cpu: std::time::Duration::ZERO,
                    },
                    solve_observer_model(&sys_a, lipschitz.gamma_p, s, &d_a, settings)
                        .map_err(model_err(OBSERVER_A))?,
                ),
            };
            let mut d_a = d_a;
            d_a.augmented_sigma0_threshold = sigma_search.threshold;
            d_a.augmented_sigma0 = sigma_search.used;
            let augmented =
                observer_result(&sys_a, lipschitz.gamma_p, sigma_search.used, &d_a, &sol_a)?;
            require(OBSERVER_A, &sol_a)?;
            let cpu = lmi::thread_cpu_time().saturating_sub(cpu_started)
                + sigma_search.speculative_excess_cpu;
            Ok((sigma_search, augmented, cpu))
        });
        let cpu_started = lmi::thread_cpu_time();
        let others = (|| -> Result<_, DesignError> {
            let sys_b = ObserverSystem::new(ObserverDesign::Partitioned, params, a_f);
            let (sol_b, partitioned) =
                solve_observer(&sys_b, lipschitz.gamma_p, d.sigma0, &d, settings)?;
            require(OBSERVER_B, &sol_b)?;
            let (form, feedback, ftc2) = state_feedback(&ctl, &lipschitz, &d, settings)?;
            let cpu = lmi::thread_cpu_time().saturating_sub(cpu_started);
            Ok((partitioned, feedback, ftc2, form, cpu))
        })();
        let augmented = augmented
            .join()
            .unwrap_or_else(|panic| std::panic::resume_unwind(panic));
        (augmented, others)
    });
    // Errors are reported in the order of a sequential design: observer B first.
    let (partitioned, feedback, ftc2, form, others_cpu) = others?;
    d.lipschitz_form = form;
    let (sigma_search, augmented, augmented_cpu) = augmented_branch?;
    d.augmented_sigma0_threshold = sigma_search.threshold;
    d.augmented_sigma0 = sigma_search.used;
    Ok(Design {
        params: *params,
        envelope: *envelope,
        choices: d,
        lipschitz,
        partitioned,
        augmented,
        sigma_search,
        feedback,
        ftc2,
        default_observer,
        settings: settings.clone(),
        critical_path_cpu: set_up_cpu + augmented_cpu.max(others_cpu),
    })
}

fn observer_gains(r: &ObserverResult, a_f: f64) -> ObserverGains {
    ObserverGains {
        a_f,
        l: rows_of(&r.l),
        r: rows_of(&r.r),
        gamma: r.gamma.clone(),
        sigma: r.sigma.clone(),
    }
}

fn observer_certificate(r: &ObserverResult) -> ObserverCertificate {
    ObserverCertificate {
        p: rows_of(&r.p),
        eps2: r.eps2,
        eta: r.eta,
    }
}

fn feedback_certificate(r: &FeedbackResult) -> FeedbackCertificate {
    FeedbackCertificate {
        q: rows_of(&r.q),
        lambda: r.lambda,
        bound: r.bound,
    }
}

impl Design {
    /// The four LMI reports, in solve order.
    pub fn summaries(&self) -> [&LmiSummary; 4] {
        [
            &self.partitioned.summary,
            &self.augmented.summary,
            &self.feedback.summary,
            &self.ftc2.summary,
        ]
    }

    /// The gains file.
    pub fn gains(&self, a_f: f64) -> Gains {
        Gains {
            format_version: FORMAT_VERSION,
            generated_by: format!("synth {} (synth design)", env!("CARGO_PKG_VERSION")),
            method: "lmi".into(),
            default_observer: self.default_observer,
            plant_hash: self.params.design_hash(),
            plant: self.params,
            envelope: self.envelope,
            gamma_p: Some(self.lipschitz.gamma_p),
            gamma_phi: Some(self.lipschitz.gamma_phi),
            f: rows_of(&self.feedback.gain),
            ftc2: Ftc2Gains {
                k_inf: rows_of(&self.ftc2.gain),
                gamma_inf: Some(self.ftc2.bound),
            },
            observer: ObserverSet {
                partitioned: observer_gains(&self.partitioned, a_f),
                augmented: observer_gains(&self.augmented, a_f),
            },
            ftc1: Ftc1Gains::default(),
            lmi: self
                .summaries()
                .iter()
                .map(|s| s.to_file_report())
                .collect(),
            solver: SolverInfo {
                name: "Clarabel (via the lmi crate)".into(),
                version: CLARABEL_VERSION.into(),
                gap_abs: self.settings.tol_gap_abs,
                gap_rel: self.settings.tol_gap_rel,
                feas_tol: self.settings.tol_feas,
            },
            design: self.choices,
            certificate: Certificates {
                partitioned: observer_certificate(&self.partitioned),
                augmented: observer_certificate(&self.augmented),
                f: feedback_certificate(&self.feedback),
                k_inf: feedback_certificate(&self.ftc2),
            },
        }
    }
}
