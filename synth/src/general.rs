//! `synth analyze|design|verify --system FILE`: the paper's observer and control law for any
//! system file (issue 19), through the same LMIs, solves and checks as the octorotor's designs
//! A and B (`lmis::observer`, `design::augmented_sigma`, `lmis::feedback`, `certify`) — built
//! here from a [`lipsys::System`] instead of from plant parameters.
//!
//! The observer's structure: SPEC §4's design B (`partitioned`) where the system allows it
//! (`lipsys::partition`: the faulty sensors read states whose derivative the clean sensors
//! give), else design A (`augmented`). Then the sampled-data loop (`crate::sampled`) is
//! checked, and the adaptation gains Γ scaled down until it holds (docs/synth.md, "The
//! sampled-data loop").

use std::path::Path;

use ftc::gains::{DesignChoices, LipschitzForm};
use lipsys::System;
use lipsys::gains::{
    CertificateSection, ControlSection, DesignSection, IsmcSection, LipschitzSection, LmiReport,
    ObserverSection, SampledLoop, SampledSection, SolverSection, SystemGains, rows_of,
};
use lipsys::lipschitz::{self, LipschitzBound};
use lmi::Settings;
use nalgebra::DMatrix;
use serde::Serialize;

use lipsys::controller::Variant;
use lipsys::partition::Partition;

use crate::analysis::{self, StructuralReport};
use crate::design::{
    self, CLARABEL_VERSION, DesignError, FeedbackResult, LmiSummary, ObserverResult, SigmaSearch,
};
use crate::lmis::{self, names};
use crate::sampled::{LinearLoop, LoopSpectrum};
use crate::systems::{ControlSystem, FaultyPlant, ObserverSystem, selection};

/// Problem names of a system design (the `name` of each LMI report).
pub const OBSERVER_AUGMENTED: &str = "observer (design A structure)";
pub const OBSERVER_PARTITIONED: &str = "observer (design B structure)";
pub const FEEDBACK: &str = "controller F";

/// Which observer structure `synth design --system` builds.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum ObserverChoice {
    /// Design B where it applies and its analysis admits it, else design A.
    #[default]
    Auto,
    /// Design A's structure (forced).
    Augmented,
    /// Design B's structure (forced; refused, naming the failed condition, where it does not
    /// apply).
    Partitioned,
}

/// The observer structure of a design.
#[derive(Debug, Clone, PartialEq)]
pub enum Structure {
    Augmented,
    Partitioned(Partition),
}

impl Structure {
    pub fn name(&self) -> &'static str {
        match self {
            Structure::Augmented => lipsys::gains::AUGMENTED,
            Structure::Partitioned(_) => lipsys::gains::PARTITIONED,
        }
    }

    pub fn problem(&self) -> &'static str {
        match self {
            Structure::Augmented => OBSERVER_AUGMENTED,
            Structure::Partitioned(_) => OBSERVER_PARTITIONED,
        }
    }

    /// The structure a gains file names (checked against the system by
    /// `SystemGains::check_system`).
    pub fn of_gains(sys: &System, gains: &SystemGains) -> Result<Self, lipsys::gains::GainsError> {
        gains.check_system(sys)?;
        Ok(if gains.is_partitioned() {
            Structure::Partitioned(Partition::find(sys).expect("check_system found it"))
        } else {
            Structure::Augmented
        })
    }
}

/// S (k × n): the states the Lipschitz bound is measured against; `None` for every state
/// (`columns = "all"`, SPEC §5's I over the whole augmented state).
fn lipschitz_columns(sys: &System) -> Option<DMatrix<f64>> {
    if sys.lipschitz.all_columns {
        return None;
    }
    let rows = sys.nonlinear_rows();
    Some(selection(sys.n(), &lipschitz::dependent_columns(sys, &rows)).transpose())
}

/// The observer design's matrices for the system in `structure`, with A_f = a_f I on its
/// faulty sensors.
pub fn observer_system(sys: &System, structure: &Structure, a_f: f64) -> ObserverSystem {
    let h = selection(sys.n(), &sys.nonlinear_rows());
    let s = lipschitz_columns(sys);
    let plant = FaultyPlant {
        a: &sys.a,
        e: &sys.e,
        c_clean: &sys.clean.c,
        c_faulty: &sys.faulty.c,
        m: &sys.m,
        h: &h,
        channels: sys.fault_channels(),
        s: s.as_ref(),
    };
    match structure {
        Structure::Augmented => ObserverSystem::augmented(&plant, a_f),
        Structure::Partitioned(p) => {
            ObserverSystem::partitioned(&plant, &p.rest, &p.clean_used, a_f)
        }
    }
}

/// The control model (A, B, M, H).
pub fn control_system(sys: &System) -> ControlSystem {
    ControlSystem {
        a_p: sys.a.clone(),
        b_p: sys.b.clone(),
        m_p: sys.m.clone(),
        h: selection(sys.n(), &sys.nonlinear_rows()),
        s: lipschitz_columns(sys).unwrap_or_else(|| DMatrix::identity(sys.n(), sys.n())),
    }
}

/// Whether E_p lies in the range of B (u_c = −B⁺ E_p f̂_a compensates the actuator faults).
pub fn actuator_matched(sys: &System) -> bool {
    if sys.e.ncols() == 0 {
        return true;
    }
    if sys.m() == 0 {
        return false;
    }
    let Ok(pinv) = sys.b.clone().pseudo_inverse(1e-12) else {
        return false;
    };
    let residual = &sys.e - &sys.b * (pinv * &sys.e);
    residual.amax() <= 1e-9 * (1.0 + sys.e.amax())
}

/// Everything `synth analyze --system` reports.
#[derive(Debug, Clone, Serialize)]
pub struct SystemAnalysis {
    pub system: String,
    pub hash: String,
    pub states: usize,
    pub inputs: usize,
    pub clean_sensors: Vec<String>,
    pub faulty_sensors: Vec<String>,
    pub fault_channels: Vec<String>,
    pub a_f: f64,
    /// The observer structure chosen (`partitioned` or `augmented`) and why.
    pub observer: String,
    pub observer_reason: String,
    /// Design B's structure: what is dead-reckoned from what, or the condition that fails.
    pub partition: Option<String>,
    pub partition_refusal: Option<String>,
    /// The chosen structure's analysis.
    pub structure: StructuralReport,
    #[serde(skip)]
    pub chosen: Structure,
    /// E_p in the range of B.
    pub actuator_matched: bool,
    /// f in the range of B (the controller LMI's input form applies).
    pub nonlinearity_matched: bool,
    pub gamma: Option<f64>,
    pub gamma_input: Option<f64>,
    pub gamma_method: Option<String>,
    pub lipschitz_error: Option<String>,
    /// Reasons `synth design --system` refuses (the structure's and the Lipschitz constant's).
    pub refusals: Vec<String>,
    pub warnings: Vec<String>,
}

impl SystemAnalysis {
    pub fn designable(&self) -> bool {
        self.refusals.is_empty()
    }
}

/// The structural facts and the Lipschitz constant, before any LMI, for the default structure.
pub fn analyze(sys: &System) -> Result<(SystemAnalysis, Option<LipschitzBound>), DesignError> {
    analyze_with(sys, ObserverChoice::Auto)
}

fn structural(sys: &System, structure: &Structure) -> Result<StructuralReport, DesignError> {
    let obs = observer_system(sys, structure, sys.design.a_f);
    analysis::analyze(&obs).map_err(|e| DesignError::Invalid(e.to_string()))
}

/// [`analyze`] with the observer structure chosen by `choice`.
pub fn analyze_with(
    sys: &System,
    choice: ObserverChoice,
) -> Result<(SystemAnalysis, Option<LipschitzBound>), DesignError> {
    let a_f = sys.design.a_f;
    let partition = Partition::find(sys);
    let mut refusals = Vec::new();
    let (chosen, structure, observer_reason) = match (choice, &partition) {
        (ObserverChoice::Augmented, _) => (
            Structure::Augmented,
            structural(sys, &Structure::Augmented)?,
            "design A's structure, as asked (--observer augmented)".to_string(),
        ),
        (ObserverChoice::Partitioned, Err(e)) => {
            refusals.push(format!(
                "--observer partitioned: design B's structure does not apply: {e}"
            ));
            (
                Structure::Augmented,
                structural(sys, &Structure::Augmented)?,
                "design B was asked for but does not apply".to_string(),
            )
        }
        (ObserverChoice::Partitioned, Ok(p)) => {
            let s = Structure::Partitioned(p.clone());
            let r = structural(sys, &s)?;
            (
                s,
                r,
                "design B's structure, as asked (--observer partitioned)".into(),
            )
        }
        (ObserverChoice::Auto, Ok(p)) => {
            let s = Structure::Partitioned(p.clone());
            let r = structural(sys, &s)?;
            if r.refusals.is_empty() {
                (
                    s,
                    r,
                    "design B's structure applies (SPEC §4's default): the faulty sensors read \
                     states whose derivative the clean sensors give"
                        .into(),
                )
            } else {
                (
                    Structure::Augmented,
                    structural(sys, &Structure::Augmented)?,
                    format!(
                        "design B's structure applies, but its analysis refuses it ({}); design \
                         A's structure instead",
                        r.refusals.join("; ")
                    ),
                )
            }
        }
        (ObserverChoice::Auto, Err(e)) => (
            Structure::Augmented,
            structural(sys, &Structure::Augmented)?,
            format!("design B's structure does not apply ({e}); design A's structure"),
        ),
    };
    let bound = lipschitz::bound(sys);
    refusals.extend(structure.refusals.iter().cloned());
    let mut warnings = structure.warnings.clone();
    if let Structure::Partitioned(_) = chosen {
        warnings.push(
            "design B dead-reckons the states the faulty sensors read from the clean sensors: \
             the estimate assumes the faults are absent at the first step (SPEC §4), and a bias \
             on a clean sensor makes it drift"
                .into(),
        );
    }
    let actuator_matched = actuator_matched(sys);
    if !actuator_matched {
        warnings.push(format!(
            "the actuator faults ({}) are not matched (E_p is not in the range of B): they are \
             estimated but not compensated (u_c = −B⁺ E_p f̂_a needs E_p = B B⁺ E_p)",
            sys.actuator_channels.join(", ")
        ));
    }
    let lipschitz_error = bound.as_ref().err().map(|e| e.to_string());
    if let Some(e) = &lipschitz_error {
        refusals.push(e.clone());
    }
    let nonlinearity_matched = lipschitz::matched_gain(sys, &sys.nonlinear_rows()).is_some();
    let b = bound.as_ref().ok().cloned();
    Ok((
        SystemAnalysis {
            system: sys.name.clone(),
            hash: sys.hash.clone(),
            states: sys.n(),
            inputs: sys.m(),
            clean_sensors: sys.clean.names.clone(),
            faulty_sensors: sys.faulty.names.clone(),
            fault_channels: sys.fault_channels(),
            a_f,
            observer: chosen.name().into(),
            observer_reason,
            partition: partition.as_ref().ok().map(|p| p.describe(sys)),
            partition_refusal: partition.as_ref().err().map(|e| e.to_string()),
            structure,
            chosen,
            actuator_matched,
            nonlinearity_matched,
            gamma: b.as_ref().map(|b| b.gamma),
            gamma_input: b.as_ref().and_then(|b| b.gamma_input),
            gamma_method: b.as_ref().map(|b| b.method.name().to_string()),
            lipschitz_error,
            refusals,
            warnings,
        },
        b,
    ))
}

/// The design choices of SPEC §4–§6 from the system file's `[design]` section.
pub fn choices(sys: &System) -> DesignChoices {
    let o = &sys.design;
    DesignChoices {
        observer_alpha: o.observer_alpha,
        observer_radius: o.observer_radius,
        p_max: o.p_max,
        g1: o.g1,
        gamma0: o.gamma0,
        sigma0: o.sigma0,
        augmented_sigma0: o.sigma0,
        augmented_sigma0_threshold: o.sigma0,
        control_alpha: o.control_alpha,
        control_radius: o.control_radius,
        step: o.step,
        ..DesignChoices::default()
    }
}

/// A designed system.
#[derive(Debug, Clone)]
pub struct SystemDesign {
    pub analysis: SystemAnalysis,
    pub lipschitz: LipschitzBound,
    pub choices: DesignChoices,
    pub observer: ObserverResult,
    /// The σ₀ bisection (relaxed matching only).
    pub sigma_search: Option<SigmaSearch>,
    pub exact_matching: bool,
    pub feedback: FeedbackResult,
    pub form: LipschitzForm,
    pub settings: Settings,
    pub warnings: Vec<String>,
    /// The γ₀ of Γ_i = γ₀/‖E_i‖² used, and how many times the requested one was halved for
    /// the sampled-data loop.
    pub gamma0: f64,
    pub gamma0_halvings: u32,
    /// The sampled-data loops at the final Γ.
    pub sampled: Vec<LoopSpectrum>,
    /// CPU time of the longest chain of dependent work (see `Design::critical_path_cpu`).
    pub critical_path_cpu: std::time::Duration,
}

/// F in the input form (when f is matched) or the acceleration form; the first that verifies.
fn state_feedback(
    ctl: &ControlSystem,
    bound: &LipschitzBound,
    choices: &DesignChoices,
    settings: &Settings,
) -> Result<(LipschitzForm, FeedbackResult), DesignError> {
    let mut forms = Vec::new();
    if let Some(g) = bound.gamma_input {
        forms.push((LipschitzForm::Input, g));
    }
    forms.push((LipschitzForm::Acceleration, bound.gamma));
    let mut failures = Vec::new();
    for (form, gamma) in forms {
        let d = DesignChoices {
            lipschitz_form: form,
            ..*choices
        };
        let model = lmis::feedback(ctl, gamma, &d).map_err(design::model_err(FEEDBACK))?;
        match design::solve_feedback(FEEDBACK, model, names::FEEDBACK, settings) {
            Ok(f) => return Ok((form, f)),
            Err(e) => failures.push(format!("{} form (γ = {gamma:.6}): {e}", form.name())),
        }
    }
    Err(DesignError::Invalid(format!(
        "the state feedback has no verified solution ({}). The Lipschitz term γ must be \
         dominated inside the disk of radius r = {} with decay α = {}: raise \
         `design.control_radius`, lower `design.control_alpha`, or shrink `lipschitz.box`",
        failures.join("; "),
        choices.control_radius,
        choices.control_alpha
    )))
}

/// The communication steps the sampled-data loop is checked at, as multiples of the design
/// step h: h itself and 2h (a master may step the controller twice as coarsely and the loop
/// must still hold: a margin of 2 on the hold's delay).
pub const SAMPLED_STEP_FACTORS: [f64; 2] = [1.0, 2.0];

/// How many times γ₀ may be halved for the sampled-data loop before the design is refused.
pub const MAX_GAMMA0_HALVINGS: u32 = 20;

/// The decay rate every sampled loop must keep (1/s): half the controller LMI's α, so that the
/// holds cost at most half of what the continuous-time design promises.
pub fn required_decay(d: &DesignChoices) -> f64 {
    required_decay_of(d.control_alpha)
}

/// [`required_decay`] of a controller decay α.
pub fn required_decay_of(control_alpha: f64) -> f64 {
    0.5 * control_alpha
}

/// The control laws a controller of this system can run (the sliding term and the
/// compensation need B⁺ B = I).
pub fn variants(sys: &System) -> Vec<Variant> {
    let full_rank = sys.m() > 0
        && sys
            .b
            .clone()
            .pseudo_inverse(1e-12)
            .map(|p| (p * &sys.b - DMatrix::<f64>::identity(sys.m(), sys.m())).amax() <= 1e-9)
            .unwrap_or(false);
    if full_rank {
        Variant::ALL.to_vec()
    } else {
        vec![Variant::Linear]
    }
}

/// The sampled-data loop of every control law at every checked step ([`SAMPLED_STEP_FACTORS`]).
pub fn sampled_loops(
    sys: &System,
    gains: &SystemGains,
) -> Result<Vec<LoopSpectrum>, lipsys::gains::GainsError> {
    let mut out = Vec::new();
    for variant in variants(sys) {
        let lin = LinearLoop::new(sys, gains, variant, None)?;
        for factor in SAMPLED_STEP_FACTORS {
            let h = factor * gains.design.step;
            match lin.spectrum(variant, h) {
                Some(s) => out.push(s),
                None => out.push(LoopSpectrum {
                    variant: variant.name().into(),
                    step: h,
                    neutral: 0,
                    spectral_radius: f64::NAN,
                    decay_rate: f64::NAN,
                    dominant: (f64::NAN, f64::NAN),
                    continuous_max_real: f64::NAN,
                }),
            }
        }
    }
    Ok(out)
}

/// Whether a loop keeps the required decay (a NaN — eigenvalues not found — does not).
pub fn loop_passes(l: &LoopSpectrum, required: f64) -> bool {
    l.decay_rate <= -required
}

/// The whole design for a system file at the defaults ([`ObserverChoice::Auto`]).
pub fn design(sys: &System, settings: &Settings) -> Result<SystemDesign, DesignError> {
    design_with(sys, settings, ObserverChoice::Auto)
}

/// The whole design: refuses with analyze's reasons, then the observer in the chosen structure
/// (exact matching where analyze finds it possible, else design A's σ₀ bisection with (23)'s
/// η) and F, on two threads; then the sampled-data loop, with γ₀ halved until it holds.
pub fn design_with(
    sys: &System,
    settings: &Settings,
    choice: ObserverChoice,
) -> Result<SystemDesign, DesignError> {
    let cpu_started = lmi::thread_cpu_time();
    let (analysis, bound) = analyze_with(sys, choice)?;
    if !analysis.designable() {
        return Err(DesignError::Invalid(format!(
            "`synth analyze --system` refuses this system: {}",
            analysis.refusals.join("; ")
        )));
    }
    let bound = bound.expect("designable means the Lipschitz constant was found");
    let d = choices(sys);
    let problem = analysis.chosen.problem();
    let mut obs = observer_system(sys, &analysis.chosen, sys.design.a_f);
    obs.exact_matching = analysis.structure.exact_matching;
    let ctl = control_system(sys);
    let set_up_cpu = lmi::thread_cpu_time().saturating_sub(cpu_started);
    let mut warnings = analysis.warnings.clone();
    let (observer_branch, feedback_branch) = std::thread::scope(|scope| {
        let obs = &obs;
        let observer = scope.spawn(move || -> Result<_, DesignError> {
            let cpu_started = lmi::thread_cpu_time();
            let mut notes = Vec::new();
            if obs.exact_matching {
                let sol = design::solve_observer_at(obs, bound.gamma, d.sigma0, &d, settings)?;
                if sol.is_verified() {
                    let r = design::observer_result(obs, bound.gamma, d.sigma0, &d, &sol)?;
                    let cpu = lmi::thread_cpu_time().saturating_sub(cpu_started);
                    return Ok((r, None, true, notes, cpu));
                }
                notes.push(format!(
                    "the observer LMI with the exact matching Eᵀ P₁ = R₁ C did not verify \
                     ({}); the η-relaxation (23) with the σ₀ bisection was used instead",
                    sol.status
                ));
            }
            let relaxed = ObserverSystem {
                exact_matching: false,
                ..obs.clone()
            };
            let (search, sol) = design::augmented_sigma(&relaxed, bound.gamma, &d, settings)?;
            let mut d_used = d;
            d_used.augmented_sigma0 = search.used;
            d_used.augmented_sigma0_threshold = search.threshold;
            let r = design::observer_result(&relaxed, bound.gamma, search.used, &d_used, &sol)?;
            design::require(problem, &sol)?;
            let cpu =
                lmi::thread_cpu_time().saturating_sub(cpu_started) + search.speculative_excess_cpu;
            Ok((r, Some(search), false, notes, cpu))
        });
        let cpu_started = lmi::thread_cpu_time();
        let feedback = state_feedback(&ctl, &bound, &d, settings)
            .map(|r| (r, lmi::thread_cpu_time().saturating_sub(cpu_started)));
        let observer = observer
            .join()
            .unwrap_or_else(|panic| std::panic::resume_unwind(panic));
        (observer, feedback)
    });
    let (mut observer, sigma_search, exact, notes, observer_cpu) = observer_branch?;
    let ((form, feedback), feedback_cpu) = feedback_branch?;
    warnings.extend(notes);
    observer.summary.name = problem.into();
    let mut choices = d;
    choices.lipschitz_form = form;
    if let Some(s) = &sigma_search {
        choices.augmented_sigma0 = s.used;
        choices.augmented_sigma0_threshold = s.threshold;
    }
    let mut design = SystemDesign {
        analysis,
        lipschitz: bound,
        choices,
        observer,
        sigma_search,
        exact_matching: exact,
        feedback,
        form,
        settings: settings.clone(),
        warnings,
        gamma0: d.gamma0,
        gamma0_halvings: 0,
        sampled: Vec::new(),
        critical_path_cpu: std::time::Duration::ZERO,
    };
    let sampled_started = lmi::thread_cpu_time();
    design.fit_sampled_loop(sys, &obs)?;
    let sampled_cpu = lmi::thread_cpu_time().saturating_sub(sampled_started);
    design.critical_path_cpu = set_up_cpu + observer_cpu.max(feedback_cpu) + sampled_cpu;
    Ok(design)
}

impl SystemDesign {
    /// Γ at γ₀ = the requested one / 2^k for the smallest k at which every sampled loop keeps
    /// [`required_decay`]; Γ is not in the observer LMI (it cancels in V = eᵀP₁e +
    /// e_fᵀΓ⁻¹e_f), so the certificate stands for every k.
    fn fit_sampled_loop(&mut self, sys: &System, obs: &ObserverSystem) -> Result<(), DesignError> {
        let required = required_decay(&self.choices);
        let requested = self.gamma0;
        let mut worst = Vec::new();
        for k in 0..=MAX_GAMMA0_HALVINGS {
            let gamma0 = requested / 2f64.powi(k as i32);
            self.gamma0 = gamma0;
            self.gamma0_halvings = k;
            self.observer.gamma = lmis::adaptation_gains(&obs.e, gamma0, self.observer.sigma0).0;
            let gains = self.gains(sys, Path::new("<design>"));
            let loops = sampled_loops(sys, &gains)
                .map_err(|e| DesignError::Invalid(format!("the designed gains: {e}")))?;
            let passed = loops.iter().all(|l| loop_passes(l, required));
            if k == 0 && !passed {
                worst = loops
                    .iter()
                    .filter(|l| !loop_passes(l, required))
                    .map(|l| {
                        format!(
                            "{} at h = {} s: ρ(T) = {:.6} (ln ρ / h = {:.3})",
                            l.variant, l.step, l.spectral_radius, l.decay_rate
                        )
                    })
                    .collect();
            }
            self.sampled = loops;
            if passed {
                if k > 0 {
                    self.warnings.push(format!(
                        "the sampled-data loop at γ₀ = {requested} does not keep the decay \
                         {required} 1/s ({}): Γ scaled by 1/2^{k} (γ₀ = {gamma0}); the \
                         observer's certificate does not depend on Γ",
                        worst.join("; ")
                    ));
                }
                return Ok(());
            }
        }
        Err(DesignError::Invalid(format!(
            "the sampled-data loop does not keep the decay {required} 1/s at the design step \
             h = {} s and 2h for any γ₀ from {requested} down to {} ({}): shorten \
             `design.step`, lower `design.observer_radius` or `design.a_f`",
            self.choices.step,
            self.gamma0,
            worst.join("; ")
        )))
    }
}

fn report(s: &LmiSummary) -> LmiReport {
    let r = s.to_file_report();
    LmiReport {
        name: r.name,
        status: r.status,
        iterations: r.iterations,
        objective: r.objective,
        margin: r.margin,
        solve_time_s: r.solve_time_s,
    }
}

impl SystemDesign {
    /// The gains file; `system_file` is how the system file was named on the command line.
    pub fn gains(&self, sys: &System, system_file: &Path) -> SystemGains {
        let d = &self.choices;
        let o = &sys.design;
        SystemGains {
            format: lipsys::gains::FORMAT.into(),
            format_version: lipsys::gains::FORMAT_VERSION,
            generated_by: format!(
                "synth {} (synth design --system)",
                env!("CARGO_PKG_VERSION")
            ),
            system: sys.name.clone(),
            system_file: system_file.display().to_string(),
            system_hash: sys.hash.clone(),
            states: sys.n(),
            inputs: sys.m(),
            clean_sensors: sys.clean.names.len(),
            faulty_sensors: sys.faulty.names.len(),
            actuator_channels: sys.actuator_channels.len(),
            lipschitz: LipschitzSection {
                gamma: self.lipschitz.gamma,
                gamma_input: self.lipschitz.gamma_input,
                method: self.lipschitz.method.code().into(),
                rows: self.lipschitz.rows.iter().map(|r| r + 1).collect(),
                columns: self.lipschitz.columns.iter().map(|c| c + 1).collect(),
                sampled_max: self
                    .lipschitz
                    .sampled_max
                    .is_finite()
                    .then_some(self.lipschitz.sampled_max),
                samples: self.lipschitz.samples,
            },
            observer: ObserverSection {
                structure: self.analysis.chosen.name().into(),
                dead_reckoned: match &self.analysis.chosen {
                    Structure::Augmented => Vec::new(),
                    Structure::Partitioned(p) => p
                        .dead_reckoned
                        .iter()
                        .map(|&i| sys.states[i].clone())
                        .collect(),
                },
                clean_used: match &self.analysis.chosen {
                    Structure::Augmented => sys.clean.names.clone(),
                    Structure::Partitioned(p) => p
                        .clean_used
                        .iter()
                        .map(|&i| sys.clean.names[i].clone())
                        .collect(),
                },
                a_f: o.a_f,
                l: rows_of(&self.observer.l),
                r: rows_of(&self.observer.r),
                gamma: self.observer.gamma.clone(),
                sigma: self.observer.sigma.clone(),
                matching: if self.exact_matching {
                    "exact"
                } else {
                    "relaxed"
                }
                .into(),
                sigma0: self.observer.sigma0,
                gamma0: self.gamma0,
            },
            control: ControlSection {
                f: rows_of(&self.feedback.gain),
                lipschitz_form: self.form.name().into(),
                matched: self.analysis.actuator_matched,
            },
            ismc: IsmcSection {
                eta_s: o.eta_s,
                rho_p: o.rho_p,
                k_rho: o.k_rho,
                rho_bar_max: o.rho_bar_max,
            },
            design: DesignSection {
                margin: d.margin,
                observer_alpha: d.observer_alpha,
                observer_radius: d.observer_radius,
                p_max: d.p_max,
                g1: d.g1,
                augmented_eps_weight: d.augmented_eps_weight,
                sigma0_threshold: self.sigma_search.as_ref().map(|s| s.threshold),
                sigma_factor: d.augmented_sigma_factor,
                control_alpha: d.control_alpha,
                control_radius: d.control_radius,
                step: d.step,
            },
            certificate: CertificateSection {
                p: rows_of(&self.observer.p),
                eps2: (sys.m.ncols() > 0).then_some(self.observer.eps2),
                eta: self.observer.eta,
                q: rows_of(&self.feedback.q),
                lambda: self.feedback.lambda,
                k: self.feedback.bound,
            },
            sampled: SampledSection {
                gamma0_requested: d.gamma0,
                gamma0_halvings: self.gamma0_halvings,
                required_decay: required_decay(d),
                loops: self
                    .sampled
                    .iter()
                    .map(|l| SampledLoop {
                        variant: l.variant.clone(),
                        step: l.step,
                        spectral_radius: l.spectral_radius,
                        decay_rate: l.decay_rate,
                    })
                    .collect(),
            },
            lmi: vec![
                report(&self.observer.summary),
                report(&self.feedback.summary),
            ],
            solver: SolverSection {
                name: "Clarabel (via the lmi crate)".into(),
                version: CLARABEL_VERSION.into(),
                gap_abs: self.settings.tol_gap_abs,
                gap_rel: self.settings.tol_gap_rel,
                feas_tol: self.settings.tol_feas,
            },
            warnings: self.warnings.clone(),
        }
    }
}

/// ‖M‖₂.
pub fn norm2(m: &DMatrix<f64>) -> f64 {
    if m.is_empty() {
        return 0.0;
    }
    m.clone().svd(false, false).singular_values.max()
}
