//! `octoftc run --system FILE --gains GAINS`: a system's generated plant and controller FMUs
//! (`octoftc fmus`) in closed loop, in SPEC §9's Gauss–Seidel order — the same order as
//! `lipsys::closed_loop::run`, so the two agree bit for bit — with `--set NAME=VALUE` on the
//! FMUs' own parameter names (docs/fmi.md, "The generated FMUs of a system file").
//!
//! Each step t_k = k h: the plant's sensors → the controller's inputs; the controller's
//! `DoStep(t_k, h)` (u at t_k from y(t_k)); its commands → the plant's inputs; the sample at
//! t_k is recorded; the plant's `DoStep(t_k, h)`.

use std::path::Path;

use anyhow::{Context, Result, anyhow, bail};
use fmi_import::{Reader, Slave, Value, VarInfo, Writer};
use lipsys::System;
use lipsys::plant::FaultSignal;
use tempfile::TempDir;

use crate::fmus::{self, FmiVersion, LoopFmu};

/// A system's FMU pair, opened.
pub struct SystemFmus {
    pub system: System,
    pub plant: LoopFmu,
    pub ftc: LoopFmu,
    /// The generated archives, when made for this run.
    _generated: Option<TempDir>,
}

impl SystemFmus {
    /// Generates the pair of `system` with `gains` (`octoftc fmus`, into a temporary
    /// directory) and opens the FMUs of standard `fmi`.
    pub fn generate(
        system: &Path,
        gains: &Path,
        binaries: Option<&Path>,
        fmi: FmiVersion,
    ) -> Result<Self> {
        let bins = crate::system_fmus::locate(binaries)?;
        let dir = tempfile::Builder::new()
            .prefix("octoftc-system-fmus-")
            .tempdir()
            .context("creating a temporary directory for the generated FMUs")?;
        let written = lipsys_fmu::package::write_fmus(system, gains, &bins, dir.path())?;
        let sub = match fmi {
            FmiVersion::Fmi2 => dir.path().to_path_buf(),
            FmiVersion::Fmi3 => dir.path().join("fmi3"),
        };
        let mut fmus = Self::open(
            &sub.join(format!("{}_plant.fmu", written.system)),
            &sub.join(format!("{}_ftc.fmu", written.system)),
        )?;
        fmus._generated = Some(dir);
        Ok(fmus)
    }

    /// Opens a generated pair: the system is the plant's `resources/system.toml`, and the
    /// controller must be of the same system (its `system_hash`).
    pub fn open(plant_path: &Path, ftc_path: &Path) -> Result<Self> {
        let plant = fmus::open(plant_path)?;
        let ftc = fmus::open(ftc_path)?;
        let text_path = plant
            .resource_dir()
            .join(lipsys_fmu::definition::SYSTEM_FILE);
        let text = std::fs::read_to_string(&text_path).with_context(|| {
            format!(
                "`{}` is not a generated FMU of a system file: no resources/{}",
                plant_path.display(),
                lipsys_fmu::definition::SYSTEM_FILE
            )
        })?;
        let system =
            System::from_toml_str(&text).map_err(|e| anyhow!("{}: {e}", text_path.display()))?;
        Ok(SystemFmus {
            system,
            plant,
            ftc,
            _generated: None,
        })
    }

    /// Every parameter of the two FMUs: (FMU, name).
    fn parameters(&self) -> Vec<(Side, String)> {
        let mut out = Vec::new();
        for (side, fmu) in [(Side::Plant, &self.plant), (Side::Ftc, &self.ftc)] {
            for v in fmu.variables() {
                if v.causality == fmi_import::description::Causality::Parameter {
                    out.push((side, v.name));
                }
            }
        }
        out
    }

    /// `NAME=VALUE` of `--set`: a parameter of either FMU by its name (`x0.theta_l`, `fa.u`,
    /// `fs.theta_m.freq`, `r.theta_l`, `controller`), optionally prefixed `plant.` or `ftc.`.
    pub fn resolve_set(&self, text: &str) -> Result<(Side, String, Value)> {
        let (name, value) = text
            .split_once('=')
            .map(|(n, v)| (n.trim(), v.trim()))
            .ok_or_else(|| anyhow!("--set `{text}`: expected NAME=VALUE"))?;
        let (side, bare, info) = self.resolve_name(name, &format!("--set `{text}`"))?;
        let value =
            match info.var_type {
                fmi_import::description::VarType::Integer => value
                    .parse::<i32>()
                    .map(Value::Integer)
                    .map_err(|_| anyhow!("--set `{text}`: `{value}` is not an integer"))?,
                _ => match value.parse::<f64>() {
                    Ok(v) if v.is_finite() => Value::Real(v),
                    _ => bail!("--set `{text}`: `{value}` is not a finite number"),
                },
            };
        Ok((side, bare, value))
    }

    /// A parameter of the two FMUs by name (`plant.` or `ftc.` in front where it is on both
    /// sides): its FMU, bare name and variable; else an error starting with `what` that names
    /// the nearest parameter.
    pub fn resolve_name(&self, name: &str, what: &str) -> Result<(Side, String, VarInfo)> {
        let (only, bare) = match name.split_once('.') {
            Some(("plant", rest)) => (Some(Side::Plant), rest),
            Some(("ftc", rest)) => (Some(Side::Ftc), rest),
            _ => (None, name),
        };
        let params = self.parameters();
        let Some((side, _)) = params
            .iter()
            .find(|(s, n)| n == bare && only.is_none_or(|o| o == *s))
        else {
            let names: Vec<&str> = params.iter().map(|(_, n)| n.as_str()).collect();
            let hint = octorotor::names::nearest(bare, &names)
                .map(|n| format!("; did you mean `{n}`?"))
                .unwrap_or_default();
            bail!(
                "{what}: `{bare}` is not a parameter of the {} FMUs{hint} (known: {})",
                self.system.name,
                names.join(", ")
            );
        };
        let fmu = match side {
            Side::Plant => &self.plant,
            Side::Ftc => &self.ftc,
        };
        Ok((*side, bare.to_string(), fmu.variable(bare)?))
    }
}

/// Which FMU a parameter belongs to.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Side {
    Plant,
    Ftc,
}

/// What a run is.
#[derive(Debug, Clone)]
pub struct SystemRun {
    pub duration: f64,
    pub step: f64,
    pub plant: Vec<(String, Value)>,
    pub ftc: Vec<(String, Value)>,
}

impl SystemRun {
    pub fn new(duration: f64, step: f64) -> Result<Self> {
        if !(duration.is_finite() && duration > 0.0) {
            bail!("--duration {duration} must be finite and > 0");
        }
        if !(step.is_finite() && step > 0.0 && step <= duration) {
            bail!("--step {step} must be finite, > 0 and at most the duration");
        }
        Ok(SystemRun {
            duration,
            step,
            plant: Vec::new(),
            ftc: Vec::new(),
        })
    }

    /// Sets a parameter (the last value given wins).
    pub fn set(&mut self, side: Side, name: String, value: Value) {
        let list = match side {
            Side::Plant => &mut self.plant,
            Side::Ftc => &mut self.ftc,
        };
        list.retain(|(n, _)| *n != name);
        list.push((name, value));
    }

    pub fn steps(&self) -> usize {
        (self.duration / self.step).round() as usize
    }
}

/// One sample at t_k: the true state and faults, the measurements, the command and the
/// controller's estimates.
#[derive(Debug, Clone, PartialEq)]
pub struct Sample {
    pub t: f64,
    pub x: Vec<f64>,
    pub y: Vec<f64>,
    pub u: Vec<f64>,
    pub x_hat: Vec<f64>,
    pub fa: Vec<f64>,
    pub fa_hat: Vec<f64>,
    pub fs: Vec<f64>,
    pub fs_hat: Vec<f64>,
}

/// What a run was set to, read back from the FMUs after initialization: the setpoint and the
/// faults.
#[derive(Debug, Clone, PartialEq)]
pub struct Setup {
    pub setpoint: Vec<f64>,
    pub actuator_faults: Vec<FaultSignal>,
    pub sensor_faults: Vec<FaultSignal>,
}

/// What a run gives besides its samples.
#[derive(Debug, Clone)]
pub struct Flight {
    pub steps: usize,
    /// Why the run stopped early, if it did.
    pub stopped: Option<String>,
    pub setup: Setup,
}

fn reader(fmu: &LoopFmu, names: &[String]) -> Result<Reader> {
    let blocks: Vec<(&str, usize)> = names.iter().map(|n| (n.as_str(), 1)).collect();
    Ok(fmu.reader(&blocks)?)
}

fn writer(fmu: &LoopFmu, names: &[String]) -> Result<Writer> {
    let blocks: Vec<(&str, usize, std::ops::Range<usize>)> = names
        .iter()
        .enumerate()
        .map(|(i, n)| (n.as_str(), 1, i..i + 1))
        .collect();
    Ok(fmu.writer(&blocks)?)
}

fn prefixed(prefix: &str, names: &[String]) -> Vec<String> {
    names.iter().map(|n| format!("{prefix}{n}")).collect()
}

fn read_once(slave: &mut dyn Slave, r: &Reader) -> Result<Vec<f64>> {
    let mut out = vec![0.0; r.len()];
    slave.read(r, &mut out)?;
    Ok(out)
}

/// The faults the plant FMU was set to, read back from its parameters.
fn faults(
    slave: &mut dyn Slave,
    fmu: &LoopFmu,
    sys: &System,
) -> Result<(Vec<FaultSignal>, Vec<FaultSignal>)> {
    let channels = &sys.actuator_channels;
    let sensors = &sys.faulty.names;
    let read = |slave: &mut dyn Slave, names: Vec<String>| -> Result<Vec<f64>> {
        read_once(slave, &reader(fmu, &names)?)
    };
    let a = read(slave, prefixed("fa.", channels))?;
    let a0 = read(
        slave,
        channels.iter().map(|c| format!("fa.{c}.t0")).collect(),
    )?;
    let s = read(slave, prefixed("fs.", sensors))?;
    let s0 = read(
        slave,
        sensors.iter().map(|c| format!("fs.{c}.t0")).collect(),
    )?;
    let hz = read(
        slave,
        sensors.iter().map(|c| format!("fs.{c}.freq")).collect(),
    )?;
    Ok((
        (0..a.len())
            .map(|k| FaultSignal::step(a[k], a0[k]))
            .collect(),
        (0..s.len())
            .map(|k| FaultSignal::sine(s[k], s0[k], hz[k]))
            .collect(),
    ))
}

/// Runs the closed loop; `record` gets the setup and every sample. A step an FMU refuses
/// ends the run early ([`Flight::stopped`]); an error of `record` ends it with that error.
pub fn fly(
    fmus: &SystemFmus,
    run: &SystemRun,
    record: &mut dyn FnMut(&Setup, &Sample) -> Result<()>,
) -> Result<Flight> {
    let sys = &fmus.system;
    let sensors: Vec<String> = sys.sensor_names().iter().map(|s| s.to_string()).collect();
    let mut plant = fmus::instantiate(fmus.plant.as_ref(), "plant")?;
    let mut ftc = fmus::instantiate(fmus.ftc.as_ref(), "ftc")?;
    for (slave, params, what) in [
        (&mut plant, &run.plant, "plant"),
        (&mut ftc, &run.ftc, "controller"),
    ] {
        slave.setup(None, 0.0, Some(run.duration))?;
        slave
            .set_parameters(params)
            .with_context(|| format!("setting the {what} FMU's parameters"))?;
        slave
            .initialize()
            .with_context(|| format!("initializing the {what} FMU"))?;
    }
    let y_reader = reader(&fmus.plant, &sensors)?;
    let x_reader = reader(&fmus.plant, &prefixed("x.", &sys.states))?;
    let y_writer = writer(&fmus.ftc, &sensors)?;
    let ftc_outputs: Vec<String> = sys
        .inputs
        .iter()
        .cloned()
        .chain(prefixed("xhat.", &sys.states))
        .chain(prefixed("fa_hat.", &sys.actuator_channels))
        .chain(prefixed("fs_hat.", &sys.faulty.names))
        .collect();
    let out_reader = reader(&fmus.ftc, &ftc_outputs)?;
    let u_writer = writer(&fmus.plant, &sys.inputs)?;
    let setpoint = read_once(
        ftc.as_mut(),
        &reader(&fmus.ftc, &prefixed("r.", &sys.states))?,
    )?;
    let (actuator_faults, sensor_faults) = faults(plant.as_mut(), &fmus.plant, sys)?;
    let setup = Setup {
        setpoint,
        actuator_faults,
        sensor_faults,
    };

    let (n, m, qa, pf) = (
        sys.n(),
        sys.m(),
        sys.actuator_channels.len(),
        sys.faulty.names.len(),
    );
    let mut s = Sample {
        t: 0.0,
        x: vec![0.0; n],
        y: vec![0.0; sensors.len()],
        u: vec![0.0; m],
        x_hat: vec![0.0; n],
        fa: vec![0.0; qa],
        fa_hat: vec![0.0; qa],
        fs: vec![0.0; pf],
        fs_hat: vec![0.0; pf],
    };
    let mut outputs = vec![0.0; out_reader.len()];
    let steps = run.steps();
    let mut stopped = None;
    let mut done = 0;
    for k in 0..steps {
        let t = k as f64 * run.step;
        s.t = t;
        plant.read(&y_reader, &mut s.y)?;
        plant.read(&x_reader, &mut s.x)?;
        ftc.write(&y_writer, &s.y)?;
        if let Err(e) = ftc.do_step(t, run.step) {
            stopped = Some(format!("the controller FMU at t = {t} s: {e}"));
            break;
        }
        ftc.read(&out_reader, &mut outputs)?;
        s.u.copy_from_slice(&outputs[..m]);
        s.x_hat.copy_from_slice(&outputs[m..m + n]);
        s.fa_hat.copy_from_slice(&outputs[m + n..m + n + qa]);
        s.fs_hat.copy_from_slice(&outputs[m + n + qa..]);
        for (v, f) in s.fa.iter_mut().zip(&setup.actuator_faults) {
            *v = f.value(t);
        }
        for (v, f) in s.fs.iter_mut().zip(&setup.sensor_faults) {
            *v = f.value(t);
        }
        plant.write(&u_writer, &s.u)?;
        record(&setup, &s)?;
        if let Err(e) = plant.do_step(t, run.step) {
            stopped = Some(format!("the plant FMU at t = {t} s: {e}"));
            break;
        }
        done = k + 1;
        if crate::interrupt::received().is_some() {
            bail!("interrupted");
        }
    }
    let _ = plant.terminate();
    let _ = ftc.terminate();
    Ok(Flight {
        steps: done,
        stopped,
        setup,
    })
}
