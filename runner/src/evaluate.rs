//! One run through the FMUs, scored: the SPEC §8 metrics (`sim::metrics`, the same code that
//! scores the native loop) and the scenario's control-authority index — streamed as the run
//! goes ([`evaluate_streaming`], what the commands use), or from the kept trace ([`evaluate`]).

use std::path::PathBuf;

use anyhow::{Context, Result};
use ftc::gains::Envelope;
use octorotor::PlantParams;
use octorotor::authority::available_control_authority;
use octorotor::geometry::PerRotor;
use sim::fmu_names::{ENVELOPE_FIELDS, GainsOrigin, envelope_from_fields};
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
    /// The gains the controller FMU runs with, asked of the FMU: an instance is given the run's
    /// `gains_file` (`--gains F`, if any) and initialised, and reports the envelope and where
    /// its gains came from (`gains_file`, its `resources/gains.toml`, or the copy compiled into
    /// it) as calculated parameters. The probe accepts gains made for another airframe
    /// (`allow_gains_mismatch`): it asks for the envelope only, and the run itself checks the
    /// match with the run's parameters.
    pub fn resolve(fmus: &ClosedLoopFmus, gains_file: Option<&PathBuf>) -> Result<Self> {
        let controller = fmus.controller();
        let mut probe = crate::fmus::instantiate(&**controller, "gains")?;
        probe.setup(None, 0.0, None)?;
        let mut parameters = vec![("allow_gains_mismatch".to_string(), Value::Boolean(true))];
        if let Some(path) = gains_file {
            parameters.push((
                "gains_file".to_string(),
                Value::String(path.display().to_string()),
            ));
        }
        probe.set_parameters(&parameters)?;
        probe.initialize().with_context(|| match gains_file {
            Some(path) => format!("reading the gains file `{}`", path.display()),
            None => format!(
                "reading the gains of the controller FMU `{}`",
                controller.path().display()
            ),
        })?;
        let fields: Vec<(&str, usize)> = ENVELOPE_FIELDS.iter().map(|name| (*name, 1)).collect();
        let mut envelope = [0.0; ENVELOPE_FIELDS.len()];
        probe.read(&controller.reader(&fields)?, &mut envelope)?;
        let origin = probe.get_string("gains_source")?;
        let source = match (GainsOrigin::from_name(&origin), gains_file) {
            (Some(GainsOrigin::GainsFile), Some(path)) => path.display().to_string(),
            (Some(GainsOrigin::Resources), _) => format!(
                "{}: resources/{}",
                controller.path().display(),
                ftc::gains::RESOURCE_NAME
            ),
            (Some(GainsOrigin::Compiled), _) => "bundled (ftc/gains/default.toml)".into(),
            _ => anyhow::bail!(
                "the controller FMU `{}` reports gains_source = \"{origin}\" (expected gains_file, resources or compiled)",
                controller.path().display()
            ),
        };
        Ok(GainsInfo {
            envelope: envelope_from_fields(envelope),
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
