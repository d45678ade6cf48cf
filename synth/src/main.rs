//! `synth`: the LMI design CLI (SPEC §5). See `docs/synth.md`.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::{Context, Result, bail};
use clap::{Args, Parser, Subcommand, ValueEnum};
use ftc::ObserverDesign;
use ftc::gains::{DesignChoices, Envelope, Gains};
use lmi::Settings;
use octorotor::PlantParams;
use serde_json::json;

use synth::analysis;
use synth::certify::{self, Spectrum, Verification};
use synth::design::{self, Design};
use synth::general;
use synth::paper;
use synth::systems::ObserverSystem;

/// LMI design of the octorotor FTC gains (SPEC §5) with Clarabel.
#[derive(Parser)]
#[command(name = "synth", version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Clone, Copy, ValueEnum)]
enum DesignName {
    Partitioned,
    Augmented,
}

impl From<DesignName> for ObserverDesign {
    fn from(d: DesignName) -> Self {
        match d {
            DesignName::Partitioned => ObserverDesign::Partitioned,
            DesignName::Augmented => ObserverDesign::Augmented,
        }
    }
}

/// The observer structure of `--system` designs.
#[derive(Clone, Copy, ValueEnum)]
enum ObserverName {
    /// Design B where it applies and its analysis admits it, else design A.
    Auto,
    /// Design A's structure: every state estimated, the clean sensors and ω measured.
    Augmented,
    /// Design B's structure: the states the faulty sensors read dead-reckoned from the clean
    /// sensors (refused, naming the condition, where it does not apply).
    Partitioned,
}

impl From<ObserverName> for general::ObserverChoice {
    fn from(o: ObserverName) -> Self {
        match o {
            ObserverName::Auto => general::ObserverChoice::Auto,
            ObserverName::Augmented => general::ObserverChoice::Augmented,
            ObserverName::Partitioned => general::ObserverChoice::Partitioned,
        }
    }
}

#[derive(Args, Clone)]
struct Common {
    /// Plant parameter file (TOML, the plant FMU's parameter names); default: SPEC §2's values.
    #[arg(long, value_name = "FILE")]
    plant: Option<PathBuf>,
    /// Filter pole a_f (A_f = a_f I4).
    #[arg(long, default_value_t = synth::design::DEFAULT_A_F)]
    a_f: f64,
    /// Clarabel's relative duality-gap tolerance (Clarabel's default 1e-8).
    #[arg(long, value_name = "TOL", default_value_t = 1e-8)]
    gap_rel: f64,
    /// Clarabel's absolute duality-gap tolerance (Clarabel's default 1e-8). The observer's
    /// objective ε² is of order 1e-6, so an absolute gap of 1e-8 leaves it uncertain by ~1 %:
    /// lower this (e.g. 1e-14) to make the relative gap decide.
    #[arg(long, value_name = "TOL", default_value_t = 1e-8)]
    gap_abs: f64,
    /// Clarabel's feasibility tolerance (Clarabel's default 1e-8).
    #[arg(long, value_name = "TOL", default_value_t = 1e-8)]
    feas_tol: f64,
    /// Machine-readable output (JSON) on stdout.
    #[arg(long)]
    json: bool,
}

#[derive(Subcommand)]
enum Command {
    /// Solve the observer, controller and FTC-II LMIs and write the gains file atomically.
    /// With `--system FILE`: the observer (design B's structure where it applies, else design
    /// A's; `--observer`) and F for that system, Γ fitted to the sampled-data loop.
    Design {
        /// A system file (docs/synth.md, "The system file"): design for it instead of the
        /// octorotor. Its design choices come from the file's `[design]` section.
        #[arg(long, value_name = "FILE")]
        system: Option<PathBuf>,
        /// With `--system`: the observer structure (default: design B where it applies).
        #[arg(long, value_enum, default_value = "auto", requires = "system")]
        observer: ObserverName,
        /// Observer design used by controller code 0 (both designs are always written).
        #[arg(long, value_enum, default_value = "partitioned")]
        design: DesignName,
        /// Gains file to write.
        #[arg(long, value_name = "FILE", default_value = "gains.toml")]
        out: PathBuf,
        /// Observer decay rate α.
        #[arg(long, default_value_t = DesignChoices::default().observer_alpha, conflicts_with = "system")]
        observer_alpha: f64,
        /// Observer disk radius r.
        #[arg(long, default_value_t = DesignChoices::default().observer_radius, conflicts_with = "system")]
        observer_radius: f64,
        /// State-feedback decay rate α (F and K∞).
        #[arg(long, default_value_t = DesignChoices::default().control_alpha, conflicts_with = "system")]
        control_alpha: f64,
        /// State-feedback disk radius r (F and K∞).
        #[arg(long, default_value_t = DesignChoices::default().control_radius, conflicts_with = "system")]
        control_radius: f64,
        /// Use this σ₀ for design A instead of bisecting for it (SPEC §5's rule: 1.5 × the
        /// smallest σ₀ the LMI accepts); the file then records σ₀/1.5 as the threshold, unchecked.
        #[arg(long, value_name = "SIGMA0", conflicts_with = "system")]
        augmented_sigma0: Option<f64>,
        #[command(flatten)]
        common: Common,
    },
    /// Build (9), (9) with (10), (23) with (9) and (26) as printed, solve them, and show the
    /// evidence that they are infeasible, next to the corrected LMIs.
    CheckPaper {
        #[command(flatten)]
        common: Common,
    },
    /// Structural facts before any LMI: observability, matching, invariant zeros, estimability.
    /// With `--system FILE`: for that system, with the Lipschitz constant and whether
    /// `synth design --system` can design it (exit 1 naming the reasons when not).
    Analyze {
        /// A system file: analyse it instead of the octorotor's designs.
        #[arg(long, value_name = "FILE", conflicts_with = "design")]
        system: Option<PathBuf>,
        /// With `--system`: the observer structure to analyse (default: design B where it
        /// applies).
        #[arg(long, value_enum, default_value = "auto", requires = "system")]
        observer: ObserverName,
        /// One design only (default: both).
        #[arg(long, value_enum)]
        design: Option<DesignName>,
        #[command(flatten)]
        common: Common,
    },
    /// Re-check a gains file: every LMI re-assembled from the stored matrices, margins
    /// recomputed, closed-loop eigenvalues in the left half plane.
    Verify {
        /// The gains file (or `--gains`).
        gains_file: Option<PathBuf>,
        /// The gains file.
        #[arg(long, value_name = "FILE", conflicts_with = "gains_file")]
        gains: Option<PathBuf>,
        /// The system file the gains were designed for (`synth design --system`).
        #[arg(long, value_name = "FILE")]
        system: Option<PathBuf>,
        /// Machine-readable output (JSON) on stdout.
        #[arg(long)]
        json: bool,
    },
    /// Write a gains file for a flight controller: ftc-fc's checksummed blob (PREFIX.bin) and
    /// a C source and header that compile it in (docs/flight-controller.md).
    Export(synth::export::ExportArgs),
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    match run(cli) {
        Ok(code) => code,
        Err(e) => {
            eprintln!("synth: error: {e:#}");
            ExitCode::FAILURE
        }
    }
}

fn plant(common: &Common) -> Result<PlantParams> {
    match &common.plant {
        Some(path) => PlantParams::from_toml_file(path).map_err(anyhow::Error::from),
        None => Ok(PlantParams::default()),
    }
}

fn settings(common: &Common) -> Result<Settings> {
    for (flag, v) in [
        ("--gap-rel", common.gap_rel),
        ("--gap-abs", common.gap_abs),
        ("--feas-tol", common.feas_tol),
    ] {
        if !(v.is_finite() && v > 0.0) {
            bail!("{flag} {v}: must be finite and > 0");
        }
    }
    Settings::builder()
        .gap_tolerance(common.gap_abs, common.gap_rel)
        .feasibility_tolerance(common.feas_tol)
        .build()
        .context("solver settings")
}

fn run(cli: Cli) -> Result<ExitCode> {
    match cli.command {
        Command::Design {
            system: Some(system),
            observer,
            out,
            common,
            ..
        } => run_system_design(&system, observer.into(), &out, &common),
        Command::Design {
            system: None,
            observer: _,
            design,
            out,
            observer_alpha,
            observer_radius,
            control_alpha,
            control_radius,
            augmented_sigma0,
            common,
        } => {
            let params = plant(&common)?;
            let choices = DesignChoices {
                observer_alpha,
                observer_radius,
                control_alpha,
                control_radius,
                ..DesignChoices::default()
            };
            let sigma = match augmented_sigma0 {
                Some(s) => design::AugmentedSigma::Fixed(s),
                None => design::AugmentedSigma::Bisect,
            };
            run_design(&params, &choices, design.into(), sigma, &out, &common)
        }
        Command::CheckPaper { common } => run_check_paper(&plant(&common)?, &common),
        Command::Analyze {
            system: Some(system),
            observer,
            common,
            ..
        } => run_system_analyze(&system, observer.into(), &common),
        Command::Analyze {
            system: None,
            design,
            common,
            ..
        } => {
            let params = plant(&common)?;
            let designs: Vec<ObserverDesign> = match design {
                Some(d) => vec![d.into()],
                None => vec![ObserverDesign::Partitioned, ObserverDesign::Augmented],
            };
            run_analyze(&params, &designs, &common)
        }
        Command::Verify {
            gains_file,
            gains,
            system,
            json,
        } => {
            let Some(gains_file) = gains_file.or(gains) else {
                bail!("no gains file: give it as an argument or with --gains");
            };
            match system {
                Some(system) => run_system_verify(&system, &gains_file, json),
                None => run_verify(&gains_file, json),
            }
        }
        Command::Export(args) => synth::export::run(&args).map(|()| ExitCode::SUCCESS),
    }
}

fn fmt_spectrum(s: &Spectrum) -> String {
    format!(
        "  {:<58} Re λ ∈ [{:>10.4}, {:>9.4}], max |λ| = {:>9.3}, max |λ|h = {:.4}, RK4 max |R(λh)| = {:.6}",
        s.name, s.min_real, s.max_real, s.max_abs, s.max_abs_lambda_h, s.rk4_max_amplification
    )
}

fn print_lmi(s: &design::LmiSummary) {
    println!(
        "  {:<26} {:<9} {:>3} it  objective {:>14.8e}  margin {:>12.6e}  {:>4} unknowns  {:>7.1} ms (assembly {:.1}, Clarabel {:.1}, verification {:.1})",
        s.name,
        if s.verified { "verified" } else { &s.status },
        s.iterations,
        s.objective,
        s.margin,
        s.unknowns,
        s.solve_time_s * 1e3,
        s.assembly_s * 1e3,
        s.clarabel_s * 1e3,
        s.verification_s * 1e3
    );
    for c in &s.checks {
        println!(
            "      {:<36} {} {:>13.6e}{}",
            c.name,
            c.kind,
            c.value,
            if c.passed { "" } else { "  FAILED" }
        );
    }
}

fn envelope_line(e: &Envelope) -> String {
    format!(
        "|φ|, |θ| ≤ {} rad, |p|, |q|, |r| ≤ {} rad/s, τz/(m g) ∈ [{}, {}], safety factor {}",
        e.angle_max, e.rate_max, e.thrust_ratio_min, e.thrust_ratio_max, e.safety_factor
    )
}

fn norm2(m: &nalgebra::DMatrix<f64>) -> f64 {
    m.clone().svd(false, false).singular_values.max()
}

fn run_design(
    params: &PlantParams,
    choices: &DesignChoices,
    default_observer: ObserverDesign,
    sigma: design::AugmentedSigma,
    out: &Path,
    common: &Common,
) -> Result<ExitCode> {
    let started = std::time::Instant::now();
    let settings = settings(common)?;
    let envelope = Envelope::default();
    let d: Design = design::design_with(
        params,
        &envelope,
        choices,
        common.a_f,
        default_observer,
        sigma,
        &settings,
    )
    .context("no gains file written")?;
    let gains = d.gains(common.a_f);
    gains
        .validate()
        .context("the designed gains do not validate")?;
    let verification = certify::verify(&gains)?;
    let elapsed = started.elapsed().as_secs_f64();
    let gain_norms = json!({
        "F": norm2(&d.feedback.gain),
        "K_inf": norm2(&d.ftc2.gain),
        "L_partitioned": norm2(&d.partitioned.l),
        "R_partitioned": norm2(&d.partitioned.r),
        "L_augmented": norm2(&d.augmented.l),
        "R_augmented": norm2(&d.augmented.r),
    });
    if common.json {
        let doc = json!({
            "out": out.display().to_string(),
            "plant_hash": gains.plant_hash,
            "envelope": envelope,
            "gamma_p": d.lipschitz.gamma_p,
            "gamma_phi": d.lipschitz.gamma_phi,
            "lipschitz_samples": d.lipschitz.samples,
            "lipschitz_worst_point": d.lipschitz.worst_point,
            "design": d.choices,
            "sigma_search": d.sigma_search,
            "lmis": d.summaries(),
            "eps2": {"partitioned": d.partitioned.eps2, "augmented": d.augmented.eps2},
            "eta_augmented": d.augmented.eta,
            "k": d.feedback.bound,
            "gamma_inf": d.ftc2.bound,
            "gain_norms": gain_norms,
            "spectra": verification.spectra,
            "verification_passed": verification.passed,
            "solver": gains.solver,
            "wall_time_s": elapsed,
            "critical_path_cpu_s": d.critical_path_cpu.as_secs_f64(),
            "written": verification.passed,
        });
        println!("{}", serde_json::to_string_pretty(&doc)?);
    } else {
        print_design(&d, &gains, &verification, &envelope, elapsed);
    }
    write_if_verified(&verification, out, common.json, |path| {
        gains.write_atomic(path)
    })
}

/// Writes the gains file (atomically, with `write`) only if its own verification passed.
fn write_if_verified(
    verification: &Verification,
    out: &Path,
    json_out: bool,
    write: impl FnOnce(&Path) -> std::io::Result<()>,
) -> Result<ExitCode> {
    let failures: Vec<String> = verification
        .failures()
        .map(|i| format!("{} ({})", i.name, i.detail))
        .collect();
    if !failures.is_empty() {
        bail!(
            "the designed gains fail their own verification, no gains file written: {}",
            failures.join("; ")
        );
    }
    write(out).with_context(|| format!("writing {}", out.display()))?;
    if !json_out {
        println!("wrote {}", out.display());
    }
    Ok(ExitCode::SUCCESS)
}

fn print_design(
    d: &Design,
    gains: &Gains,
    verification: &Verification,
    envelope: &Envelope,
    elapsed: f64,
) {
    println!("synth design — Clarabel {}", design::CLARABEL_VERSION);
    println!("plant {}", gains.plant_hash);
    println!("envelope: {}", envelope_line(envelope));
    println!(
        "Lipschitz bounds ({} samples): γ_p = {:.6}, γ_φ = {:.6} (worst point φ, θ, p, q, r, τz/mg = {:?})",
        d.lipschitz.samples, d.lipschitz.gamma_p, d.lipschitz.gamma_phi, d.lipschitz.worst_point
    );
    println!(
        "design A Σ: smallest verified σ₀ = {:.6e} ({} solves, two at a time; {} speculative \
         solves not needed), used {} × = {:.6e}",
        d.sigma_search.threshold,
        d.sigma_search.steps,
        d.sigma_search.discarded,
        d.choices.augmented_sigma_factor,
        d.sigma_search.used
    );
    println!("LMIs:");
    for s in d.summaries() {
        print_lmi(s);
    }
    println!(
        "objectives: ε²(B) = {:.6e}; η(A) = {:.6e}, ε²(A) = {:.6e}; k = {:.6e}; γ∞ = {:.6e}",
        d.partitioned.eps2,
        d.augmented.eta.unwrap_or(f64::NAN),
        d.augmented.eps2,
        d.feedback.bound,
        d.ftc2.bound
    );
    println!(
        "gain norms (spectral): ‖F‖ = {:.4}, ‖K∞‖ = {:.4}, ‖L_B‖ = {:.4}, ‖R_B‖ = {:.4}, ‖L_A‖ = {:.4}, ‖R_A‖ = {:.4}",
        norm2(&d.feedback.gain),
        norm2(&d.ftc2.gain),
        norm2(&d.partitioned.l),
        norm2(&d.partitioned.r),
        norm2(&d.augmented.l),
        norm2(&d.augmented.r)
    );
    println!("eigenvalues (h = {} s for RK4):", d.choices.step);
    for s in &verification.spectra {
        println!("{}", fmt_spectrum(s));
    }
    println!(
        "verification of the gains: {} of {} items passed; designed in {:.2} s (critical path \
         {:.2} s of CPU: the wall time on idle cores)",
        verification.items.iter().filter(|i| i.passed).count(),
        verification.items.len(),
        elapsed,
        d.critical_path_cpu.as_secs_f64()
    );
}

fn run_check_paper(params: &PlantParams, common: &Common) -> Result<ExitCode> {
    let settings = settings(common)?;
    let choices = DesignChoices::default();
    let envelope = Envelope::default();
    let lip = synth::lipschitz::bounds(params, &envelope);
    let mut items =
        paper::check_printed(params, lip.gamma_p, common.a_f, choices.margin, &settings)?;
    let corrected = design::design(
        params,
        &envelope,
        &choices,
        common.a_f,
        ObserverDesign::Partitioned,
        &settings,
    );
    match &corrected {
        Ok(d) => {
            for s in d.summaries() {
                items.push(paper::PaperItem {
                    name: format!("{} (corrected, SPEC §5)", s.name),
                    as_printed: false,
                    status: s.status.clone(),
                    verified: s.verified,
                    reason: format!(
                        "corrected LMI: {}; main LMI margin {:.3e} ≥ ε_m/2, every one of the {} checks passed",
                        s.status,
                        s.margin,
                        s.checks.len()
                    ),
                    iterations: s.iterations,
                    objective: s.objective,
                    unknowns: s.unknowns,
                    solve_time_s: s.solve_time_s,
                    certificate: None,
                });
            }
        }
        Err(e) => items.push(paper::PaperItem {
            name: "corrected LMIs (SPEC §5)".into(),
            as_printed: false,
            status: "failed".into(),
            verified: false,
            reason: format!("{e:#}"),
            iterations: 0,
            objective: f64::NAN,
            unknowns: 0,
            solve_time_s: 0.0,
            certificate: None,
        }),
    }
    if common.json {
        let doc = json!({
            "reading": paper::READING,
            "gamma_p": lip.gamma_p,
            "gamma_phi": lip.gamma_phi,
            "lmis": items,
        });
        println!("{}", serde_json::to_string_pretty(&doc)?);
    } else {
        println!("synth check-paper — Clarabel {}", design::CLARABEL_VERSION);
        println!("{}", paper::READING);
        println!("γ_p = {:.6}, γ_φ = {:.6}\n", lip.gamma_p, lip.gamma_phi);
        for it in &items {
            println!(
                "{:<46} {:<11} verified: {:<5} {} it, {} unknowns, {:.1} ms",
                it.name,
                if it.as_printed {
                    "AS PRINTED"
                } else {
                    "corrected"
                },
                it.verified,
                it.iterations,
                it.unknowns,
                it.solve_time_s * 1e3
            );
            println!("    status: {}", it.status);
            println!("    {}\n", it.reason);
        }
    }
    Ok(ExitCode::SUCCESS)
}

fn run_analyze(
    params: &PlantParams,
    designs: &[ObserverDesign],
    common: &Common,
) -> Result<ExitCode> {
    let mut reports = Vec::new();
    for &d in designs {
        let sys = ObserverSystem::new(d, params, common.a_f);
        reports.push(
            analysis::analyze(&sys).with_context(|| format!("analysing design {}", d.name()))?,
        );
    }
    if common.json {
        println!(
            "{}",
            serde_json::to_string_pretty(&json!({ "designs": reports }))?
        );
        return Ok(ExitCode::SUCCESS);
    }
    for r in &reports {
        println!(
            "design {} ({} states, {} outputs, {} fault channels), a_f = {}",
            r.design, r.states, r.outputs, r.faults, common.a_f
        );
        print_structure(r);
        for c in &r.channels {
            println!("  {}", c.reason);
        }
        println!();
    }
    Ok(ExitCode::SUCCESS)
}

/// Observability, the matching condition and the invariant zeros with the channels their
/// directions involve (the octorotor's designs and a system's observer alike).
fn print_structure(r: &analysis::StructuralReport) {
    println!(
        "  (A, C) observable: {}; detectable: {}; unobservable modes: {:?}",
        r.observable, r.detectable, r.unobservable_modes
    );
    println!(
        "  matching condition rank(CE) = rank(E): {} (rank CE = {}, rank E = {})",
        r.matching_condition, r.rank_ce, r.rank_e
    );
    if r.invariant_zeros.is_empty() {
        println!("  invariant zeros of (A, E, C): none");
        return;
    }
    println!(
        "  invariant zeros of (A, E, C): {}",
        r.invariant_zeros.len()
    );
    for z in &r.invariant_zeros {
        println!(
            "    s = {:+.4e} {:+.4e}i, directions involve: {}{}",
            z.re,
            z.im,
            if z.blocked_channels.is_empty() {
                "-".to_string()
            } else {
                z.blocked_channels.join(", ")
            },
            if z.confounded {
                " (cannot be told apart)"
            } else {
                ""
            }
        );
    }
}

fn run_verify(path: &Path, json_out: bool) -> Result<ExitCode> {
    let gains = Gains::from_file(path).context("cannot verify")?;
    let v: Verification = certify::verify(&gains)?;
    report_verification(path, &v, json_out)
}

fn report_verification(path: &Path, v: &Verification, json_out: bool) -> Result<ExitCode> {
    if json_out {
        let failed: Vec<&str> = v.failures().map(|i| i.name.as_str()).collect();
        println!(
            "{}",
            serde_json::to_string_pretty(&json!({
                "file": path.display().to_string(),
                "passed": v.passed,
                "failed": failed,
                "items": v.items,
                "spectra": v.spectra,
            }))?
        );
    } else {
        println!("synth verify {}", path.display());
        for i in &v.items {
            println!(
                "  [{}] {} — {}",
                if i.passed { " ok " } else { "FAIL" },
                i.name,
                i.detail
            );
        }
        for s in &v.spectra {
            println!("{}", fmt_spectrum(s));
        }
    }
    if v.passed {
        if !json_out {
            println!("verified: {} items passed", v.items.len());
        }
        Ok(ExitCode::SUCCESS)
    } else {
        let failed: Vec<String> = v
            .failures()
            .map(|i| format!("{} ({})", i.name, i.detail))
            .collect();
        eprintln!("synth: verification FAILED: {}", failed.join("; "));
        Ok(ExitCode::FAILURE)
    }
}

fn load_system(path: &Path) -> Result<lipsys::System> {
    lipsys::System::from_file(path).map_err(anyhow::Error::from)
}

fn print_system_analysis(a: &general::SystemAnalysis) {
    println!(
        "system {} ({}): {} states, {} inputs; clean sensors [{}], faulty sensors [{}]; a_f = {}",
        a.system,
        a.hash,
        a.states,
        a.inputs,
        a.clean_sensors.join(", "),
        a.faulty_sensors.join(", "),
        a.a_f
    );
    match (&a.gamma, &a.lipschitz_error) {
        (Some(g), _) => println!(
            "  Lipschitz constant γ = {g:.6} ({}){}",
            a.gamma_method.as_deref().unwrap_or(""),
            a.gamma_input
                .map(|gi| format!("; f is matched, γ_input = {gi:.6}"))
                .unwrap_or_else(|| "; f is not matched (acceleration form)".into())
        ),
        (None, Some(e)) => println!("  Lipschitz constant: {e}"),
        _ => {}
    }
    match (&a.partition, &a.partition_refusal) {
        (Some(p), _) => println!("  design B's structure applies: {p}"),
        (None, Some(e)) => println!("  design B's structure does not apply: {e}"),
        _ => {}
    }
    println!(
        "  observer structure: {} — {}",
        a.observer, a.observer_reason
    );
    let r = &a.structure;
    println!(
        "  observer's error system: {} states, {} measured signals, {} fault channels ({})",
        r.states,
        r.outputs,
        r.faults,
        a.fault_channels.join(", ")
    );
    print_structure(r);
    println!(
        "  actuator faults matched (E_p in the range of B, compensation possible): {}",
        a.actuator_matched
    );
    println!(
        "  observer matching: {}",
        if r.exact_matching {
            "exact (Eᵀ P₁ = R₁ C)"
        } else {
            "relaxed ((23)'s η, σ₀ bisection)"
        }
    );
    for c in &r.channels {
        println!("  {}", c.reason);
    }
    for w in &a.warnings {
        println!("  warning: {w}");
    }
    for e in &a.refusals {
        println!("  REFUSED: {e}");
    }
}

fn run_system_analyze(
    path: &Path,
    choice: general::ObserverChoice,
    common: &Common,
) -> Result<ExitCode> {
    let sys = load_system(path)?;
    let (a, _) = general::analyze_with(&sys, choice)?;
    if common.json {
        println!("{}", serde_json::to_string_pretty(&a)?);
    } else {
        print_system_analysis(&a);
    }
    if a.designable() {
        Ok(ExitCode::SUCCESS)
    } else {
        bail!(
            "{} cannot be designed for: {}",
            path.display(),
            a.refusals.join("; ")
        )
    }
}

fn run_system_design(
    path: &Path,
    choice: general::ObserverChoice,
    out: &Path,
    common: &Common,
) -> Result<ExitCode> {
    let started = std::time::Instant::now();
    let settings = settings(common)?;
    let sys = load_system(path)?;
    let d = general::design_with(&sys, &settings, choice).context("no gains file written")?;
    let gains = d.gains(&sys, path);
    gains
        .validate()
        .context("the designed gains do not validate; no gains file written")?;
    let verification = certify::verify_system(&sys, &gains)?;
    let elapsed = started.elapsed().as_secs_f64();
    if common.json {
        let doc = json!({
            "out": out.display().to_string(),
            "system": sys.name,
            "system_hash": sys.hash,
            "gamma": d.lipschitz.gamma,
            "gamma_input": d.lipschitz.gamma_input,
            "gamma_method": d.lipschitz.method.code(),
            "observer": gains.observer.structure,
            "dead_reckoned": gains.observer.dead_reckoned,
            "matching": gains.observer.matching,
            "sigma_search": d.sigma_search,
            "gamma0": d.gamma0,
            "gamma0_halvings": d.gamma0_halvings,
            "sampled": d.sampled,
            "lipschitz_form": d.form.name(),
            "actuator_matched": d.analysis.actuator_matched,
            "lmis": [&d.observer.summary, &d.feedback.summary],
            "gain_norms": {"L": general::norm2(&d.observer.l), "R": general::norm2(&d.observer.r), "F": general::norm2(&d.feedback.gain)},
            "spectra": verification.spectra,
            "verification_passed": verification.passed,
            "warnings": d.warnings,
            "wall_time_s": elapsed,
            "critical_path_cpu_s": d.critical_path_cpu.as_secs_f64(),
            "written": verification.passed,
        });
        println!("{}", serde_json::to_string_pretty(&doc)?);
    } else {
        println!(
            "synth design --system — Clarabel {}",
            design::CLARABEL_VERSION
        );
        print_system_analysis(&d.analysis);
        println!(
            "Lipschitz: γ = {:.6} ({}){}",
            d.lipschitz.gamma,
            d.lipschitz.method.name(),
            if d.lipschitz.sampled_max.is_finite() {
                format!(
                    ", largest ‖∂φ/∂x‖ at {} sampled points {:.6}",
                    d.lipschitz.samples, d.lipschitz.sampled_max
                )
            } else {
                String::new()
            }
        );
        match &d.sigma_search {
            Some(s) => println!(
                "observer: relaxed matching; smallest verified σ₀ = {:.6e} ({} solves), used {:.6e}",
                s.threshold, s.steps, s.used
            ),
            None => println!(
                "observer: exact matching Eᵀ P₁ = R₁ C, σ₀ = {:e}",
                d.observer.sigma0
            ),
        }
        println!("controller LMI in the {} form", d.form.name());
        println!(
            "adaptation: Γ_i = γ₀/‖E_i‖² with γ₀ = {} ({} × 1/2 from {} for the sampled-data loop)",
            d.gamma0, d.gamma0_halvings, d.choices.gamma0
        );
        println!(
            "sampled-data loop (linear part, SPEC §9's holds, RK4 substeps; required ln ρ(T)/h ≤ −{}):",
            general::required_decay(&d.choices)
        );
        for l in &d.sampled {
            println!(
                "  {:<15} h = {:<6} ρ(T) = {:.9}  ln ρ/h = {:>9.4}  dominant s = {:>9.3} {:+9.3}i  continuous max Re λ = {:.4}{}",
                l.variant,
                l.step,
                l.spectral_radius,
                l.decay_rate,
                l.dominant.0,
                l.dominant.1,
                l.continuous_max_real,
                if l.neutral > 0 {
                    format!("  ({} neutral: dead-reckoning offsets)", l.neutral)
                } else {
                    String::new()
                }
            );
        }
        println!("LMIs:");
        print_lmi(&d.observer.summary);
        print_lmi(&d.feedback.summary);
        println!(
            "gain norms (spectral): ‖L‖ = {:.4}, ‖R‖ = {:.4}, ‖F‖ = {:.4}",
            general::norm2(&d.observer.l),
            general::norm2(&d.observer.r),
            general::norm2(&d.feedback.gain)
        );
        println!("eigenvalues (h = {} s for RK4):", d.choices.step);
        for s in &verification.spectra {
            println!("{}", fmt_spectrum(s));
        }
        let analysis_warnings = &d.analysis.warnings;
        for w in d.warnings.iter().filter(|w| !analysis_warnings.contains(w)) {
            println!("warning: {w}");
        }
        println!(
            "verification of the gains: {} of {} items passed; designed in {:.2} s (critical \
             path {:.2} s of CPU)",
            verification.items.iter().filter(|i| i.passed).count(),
            verification.items.len(),
            elapsed,
            d.critical_path_cpu.as_secs_f64()
        );
    }
    write_if_verified(&verification, out, common.json, |path| {
        gains.write_atomic(path)
    })
}

fn run_system_verify(system: &Path, path: &Path, json_out: bool) -> Result<ExitCode> {
    let sys = load_system(system)?;
    let gains = lipsys::gains::SystemGains::from_file(path).context("cannot verify")?;
    let v = certify::verify_system(&sys, &gains)?;
    report_verification(path, &v, json_out)
}
