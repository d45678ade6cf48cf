//! One run through the FMUs, scored: the SPEC §8 metrics (`sim::metrics`, the same code that
//! scores the native loop) and the scenario's control-authority index — streamed as the run
//! goes ([`evaluate_streaming`], what the commands use), or from the kept trace ([`evaluate`]).

use std::path::PathBuf;

use anyhow::{Context, Result};
use ftc::Gains;
use ftc::gains::Envelope;
use ftc::gains::GainsSource;
use octorotor::PlantParams;
use octorotor::authority::available_control_authority;
use octorotor::geometry::PerRotor;
use sim::metrics::Accumulator;
use sim::{Metrics, Sample, Termination, Trace};

use crate::master::ClosedLoopFmus;
use crate::spec::{RunSpec, Value};

/// The gains file the controller runs with, for the metrics' envelope (SPEC §5).
#[derive(Debug, Clone)]
pub struct GainsInfo {
    pub envelope: Envelope,
    /// Where they came from (a path, or "bundled").
    pub source: String,
}

impl GainsInfo {
    /// The gains the controller FMU runs with, by the FMU's own rule (`ftc::gains::locate`):
    /// `--gains F` if given (the run passes it as `gains_file`), else the controller FMU's
    /// bundled `resources/gains.toml`, else the gains compiled into `ftc` (what the FMU itself
    /// falls back to) — read through `ftc`'s parser, from the resources directory the importer
    /// gives the FMU.
    pub fn resolve(fmus: &ClosedLoopFmus, gains_file: Option<&PathBuf>) -> Result<Self> {
        let controller = fmus.controller();
        let located = ftc::gains::locate(
            gains_file.map(PathBuf::as_path),
            Some(controller.resource_dir()),
            Gains::from_toml_str,
        );
        let (gains, source) = located.map_err(|failed| {
            let (source, e) = *failed;
            let path = match source {
                GainsSource::Given(p) | GainsSource::Resources(p) => p,
                GainsSource::Compiled(_) => PathBuf::from(ftc::gains::DEFAULT_GAINS_PATH),
            };
            anyhow::Error::new(e).context(format!("reading the gains file `{}`", path.display()))
        })?;
        let source = match source {
            GainsSource::Given(path) => path.display().to_string(),
            GainsSource::Resources(_) => format!(
                "{}: resources/{}",
                controller.path().display(),
                ftc::gains::RESOURCE_NAME
            ),
            GainsSource::Compiled(_) => "bundled (ftc/gains/default.toml)".into(),
        };
        Ok(GainsInfo {
            envelope: gains.envelope,
            source,
        })
    }
}

/// The plant parameters the metrics need (g, Ω_max; the airframe for the authority index), with
/// the run's overrides.
pub fn metric_params(spec: &RunSpec) -> PlantParams {
    let mut params = spec.plant;
    for (name, value) in &spec.plant_overrides {
        if let Value::Real(v) = value {
            match name.as_str() {
                "g" => params.g = *v,
                "Omega_max" => params.omega_max = *v,
                _ => {}
            }
        }
    }
    params
}

/// SPEC §8's available-control-authority index of the run's rotor faults (the scenario's, with
/// any `rotor_loe[i]` override).
pub fn authority(spec: &RunSpec) -> f64 {
    let mut lambda = PerRotor::from_column_slice(&spec.faults.rotor_loe);
    for (name, value) in &spec.plant_overrides {
        let index = name
            .strip_prefix("rotor_loe[")
            .and_then(|r| r.strip_suffix(']'))
            .and_then(|i| i.parse::<usize>().ok());
        if let (Some(i @ 1..=8), Value::Real(v)) = (index, value) {
            lambda[i - 1] = *v;
        }
    }
    available_control_authority(&metric_params(spec), &lambda)
}

/// A scored run with its whole trace (the buffered path: tests, small runs).
pub struct Evaluated {
    pub trace: Trace,
    pub metrics: Metrics,
    pub authority: f64,
}

/// Runs `spec` through the FMUs, keeping every sample, and scores it with the kept reference
/// computation (`sim::compute_metrics` over the trace).
pub fn evaluate(fmus: &ClosedLoopFmus, spec: &RunSpec, gains: &GainsInfo) -> Result<Evaluated> {
    let trace = fmus
        .run(spec)
        .with_context(|| format!("{} × {}", spec.scenario, spec.controller))?;
    let metrics = score(&trace, spec, gains);
    Ok(Evaluated {
        trace,
        metrics,
        authority: authority(spec),
    })
}

/// The SPEC §8 metrics of a trace of `spec`.
pub fn score(trace: &Trace, spec: &RunSpec, gains: &GainsInfo) -> Metrics {
    sim::compute_metrics(
        trace,
        &metric_params(spec),
        &gains.envelope,
        spec.fault_time,
    )
}

/// A scored run whose samples were not kept.
#[derive(Debug, Clone)]
pub struct Scored {
    pub metrics: Metrics,
    pub termination: Termination,
    /// Samples the run took.
    pub samples: usize,
    pub authority: f64,
}

impl Scored {
    /// When the run ended: its duration, or the time it went non-finite.
    pub fn end_time(&self, spec: &RunSpec) -> f64 {
        match &self.termination {
            Termination::Completed => spec.steps() as f64 * spec.step,
            Termination::NonFinite { t, .. } => *t,
        }
    }
}

/// Runs `spec` through the FMUs, scoring every sample as it is taken (`sim::metrics::Accumulator`,
/// bit-identical to [`score`] of the whole trace) and handing it to `observe` (the trace writer,
/// the figures' decimation, or nothing); no sample is kept here.
pub fn evaluate_streaming(
    fmus: &ClosedLoopFmus,
    spec: &RunSpec,
    gains: &GainsInfo,
    observe: &mut dyn FnMut(&Sample) -> Result<()>,
) -> Result<Scored> {
    let mut metrics = Accumulator::new(spec.step, &metric_params(spec));
    let termination = fmus
        .run_streaming(spec, &mut |s: &Sample| {
            metrics.push(s);
            observe(s)
        })
        .with_context(|| format!("{} × {}", spec.scenario, spec.controller))?;
    if let Some(e) = metrics.error() {
        anyhow::bail!("{} × {}: {e}", spec.scenario, spec.controller);
    }
    Ok(Scored {
        metrics: metrics.finish(&termination, &gains.envelope, spec.fault_time),
        termination,
        samples: metrics.samples(),
        authority: authority(spec),
    })
}
