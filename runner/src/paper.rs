//! `octoftc paper`: the paper's §V-B study through the FMUs — the three scenarios × every
//! controller (and `proposed-nosmc`), `metrics.csv`, `report.md`, `claims.json` and the
//! Figures 3–9 equivalents per scenario.

use std::fmt::Write as _;
use std::path::PathBuf;

use anyhow::Result;
use rayon::prelude::*;
use sim::{Metrics, Scenario};

use crate::evaluate::{self, GainsInfo};
use crate::figures::{self, Decimated, Run};
use crate::master::ClosedLoopFmus;
use crate::output::{self, OutputDir};
use crate::plots;
use crate::report::{self, ReportContext, RunSummary, RunSummaryBuilder, ScenarioResult};
use crate::spec::{ControllerChoice, RunSpec};

/// What to run.
#[derive(Debug, Clone)]
pub struct PaperOptions {
    pub out: PathBuf,
    pub force: bool,
    pub scenarios: Vec<Scenario>,
    pub controllers: Vec<ControllerChoice>,
    pub duration: f64,
    pub gains_file: Option<PathBuf>,
    /// The airframe both FMUs fly (`--plant`).
    pub plant: octorotor::PlantParams,
}

/// `metrics.csv`'s header (one row per scenario × controller).
pub const CSV_HEADER: &str = "scenario,controller,stable,rms_x,rms_y,rms_z,rms_phi,rms_theta,rms_psi,\
rms_after_x,rms_after_y,rms_after_z,rms_after_phi,rms_after_theta,rms_after_psi,\
rms_filtered_z,rms_filtered_phi,rms_filtered_theta,rms_filtered_psi,\
rms_filtered_after_z,rms_filtered_after_phi,rms_filtered_after_theta,rms_filtered_after_psi,\
fe_fa_uz,fe_fa_tau_phi,fe_fa_tau_theta,fe_fa_tau_psi,fe_fs_z,fe_fs_phi,fe_fs_theta,fe_fs_psi,\
max_rotor_speed,saturation_time,effort,chattering,rho_bar_final,envelope_ok,control_authority";

fn csv_row(
    scenario: Scenario,
    controller: ControllerChoice,
    m: &Metrics,
    authority: f64,
) -> String {
    let r = |a: &sim::metrics::Axes| [a.x, a.y, a.z, a.phi, a.theta, a.psi];
    let f = |a: &sim::metrics::InnerAxes| [a.z, a.phi, a.theta, a.psi];
    let mut row = format!("{},{},{}", scenario.name(), controller.name(), m.stable);
    for v in r(&m.rms)
        .into_iter()
        .chain(r(&m.rms_after_fault))
        .chain(f(&m.rms_filtered))
        .chain(f(&m.rms_filtered_after_fault))
        .chain(m.fault_estimate_rms.to_array())
        .chain([
            m.max_rotor_speed,
            m.saturation_time,
            m.effort,
            m.chattering,
            m.rho_bar_final,
        ])
    {
        write!(row, ",{v:?}").expect("write to a string");
    }
    write!(row, ",{},{authority:?}", m.envelope_ok).expect("write to a string");
    row
}

/// One run of the study, streamed: no trace, only what the outputs use.
struct PaperRun {
    metrics: Metrics,
    authority: f64,
    summary: RunSummary,
    figure: Decimated,
}

/// What the study produced.
pub struct PaperOutcome {
    pub dir: PathBuf,
    pub results: Vec<ScenarioResult>,
    pub claims: Vec<report::Claim>,
}

/// Runs the study and writes everything; nothing is written unless all of it succeeds.
pub fn run(fmus: &ClosedLoopFmus, options: &PaperOptions) -> Result<PaperOutcome> {
    plots::ensure_font()?;
    let gains = GainsInfo::resolve(fmus, options.gains_file.as_ref())?;
    let epsilon_delta = ftc::Tunables::default().epsilon_delta();
    let out = OutputDir::create(&options.out, options.force)?;
    let mut csv = String::from(CSV_HEADER);
    csv.push('\n');
    let mut results = Vec::new();
    let mut figure_stems = Vec::new();
    println!(
        "octoftc paper: {} scenarios × {} controllers through {} and {}; gains {}",
        options.scenarios.len(),
        options.controllers.len(),
        fmus.plant().path().display(),
        fmus.controller().path().display(),
        gains.source
    );
    for &scenario in &options.scenarios {
        let specs: Vec<RunSpec> = options
            .controllers
            .iter()
            .map(|&c| {
                let mut spec = RunSpec::new(scenario, c);
                spec.duration = options.duration;
                spec.gains_file = options.gains_file.clone();
                spec.plant = options.plant;
                spec
            })
            .collect();
        // Streamed: each run keeps its metrics, its report summary and what its figures plot.
        let runs: Vec<PaperRun> = specs
            .par_iter()
            .map(|spec| {
                let mut figure = Decimated::new(spec.steps());
                let mut summary = RunSummaryBuilder::new(spec.fault_time, epsilon_delta);
                let scored = evaluate::evaluate_streaming(fmus, spec, &gains, &mut |s| {
                    figure.push(s);
                    summary.push(s);
                    Ok(())
                })?;
                Ok(PaperRun {
                    summary: summary.finish(spec.controller, scored.metrics.clone()),
                    metrics: scored.metrics,
                    authority: scored.authority,
                    figure,
                })
            })
            .collect::<Result<_>>()?;
        let authority = evaluate::authority(&specs[0]);
        println!(
            "\n{scenario}: {} — control authority index {authority:.3}",
            scenario.description()
        );
        println!(
            "  {:<24} {:>6} {:>9} {:>9} {:>9} {:>9} {:>9} {:>9} | filtered: {:>9} {:>9}",
            "controller (after 5.5 s)",
            "stable",
            "RMS z",
            "RMS φ",
            "RMS θ",
            "RMS ψ",
            "RMS x",
            "RMS y",
            "z",
            "φ"
        );
        for (spec, e) in specs.iter().zip(&runs) {
            let m = &e.metrics;
            let a = &m.rms_after_fault;
            println!(
                "  {:<24} {:>6} {:>9.4} {:>9.4} {:>9.4} {:>9.4} {:>9.4} {:>9.4} |           {:>9.5} {:>9.5}",
                spec.controller.name(),
                if m.stable { "yes" } else { "NO" },
                a.z,
                a.phi,
                a.theta,
                a.psi,
                a.x,
                a.y,
                m.rms_filtered_after_fault.z,
                m.rms_filtered_after_fault.phi
            );
            csv.push_str(&csv_row(scenario, spec.controller, m, e.authority));
            csv.push('\n');
        }
        let figure_runs: Vec<Run<'_>> = specs
            .iter()
            .zip(&runs)
            .map(|(spec, e)| Run {
                controller: spec.controller,
                samples: &e.figure,
            })
            .collect();
        let stems = figures::scenario_figures(
            out.path(),
            scenario,
            specs[0].fault_time,
            epsilon_delta,
            &figure_runs,
        )?;
        figure_stems.push((scenario, stems));
        results.push(ScenarioResult {
            scenario,
            authority,
            fault_time: specs[0].fault_time,
            runs: runs.into_iter().map(|e| e.summary).collect(),
        });
    }
    let claims = report::claims(&results, epsilon_delta);
    let context = ReportContext {
        plant_fmu: fmus.plant().path().display().to_string(),
        controller_fmu: fmus.controller().path().display().to_string(),
        gains: gains.source.clone(),
        step: sim::scenario::STEP,
        duration: options.duration,
        epsilon_delta,
        figures: figure_stems,
    };
    output::write_file(out.path(), "metrics.csv", csv.as_bytes())?;
    output::write_file(
        out.path(),
        "report.md",
        report::markdown(&results, &claims, &context).as_bytes(),
    )?;
    output::write_file(
        out.path(),
        "claims.json",
        (serde_json::to_string_pretty(&claims)? + "\n").as_bytes(),
    )?;
    let dir = out.commit()?;
    println!("\nthe paper's claims against these runs:");
    for c in &claims {
        println!("  {} {:<14} {}", c.id, format!("{:?}", c.verdict), c.claim);
    }
    println!(
        "\nwrote {}/{{metrics.csv, report.md, claims.json, *.png, *.svg}}",
        dir.display()
    );
    Ok(PaperOutcome {
        dir,
        results,
        claims,
    })
}
