//! The traces of a run compared: the emulated M7's against the host `no_std` twin's (byte for
//! byte), and both against the `std` build's native loop (the FMU path: the FMUs reproduce it
//! bit for bit, fmu-tests and the fmpy suite check that), whose f64 functions are glibc's
//! rather than the `libm` crate's.

use anyhow::{Context, Result, bail};
use nalgebra::{SVector, Vector4};
use std::path::Path;

use fc_loop::record::{self, Record};
use fc_loop::trace::{self, Trailer};
use ftc::{ControllerKind, ControllerOutputs, Gains, Tunables};
use octorotor::PlantOutputs;
use sim::{Sample, Scenario, SimConfig, Termination, Trace};

/// A trace file: its records' bytes, and its trailer.
pub struct TraceFile {
    pub records: Vec<u8>,
    pub trailer: Trailer,
}

pub fn read(path: &Path) -> Result<TraceFile> {
    let bytes = std::fs::read(path).with_context(|| format!("reading {}", path.display()))?;
    let body = bytes
        .strip_prefix(&trace::HEADER[..])
        .with_context(|| format!("{}: not a trace file", path.display()))?;
    if body.len() < trace::TRAILER_LEN {
        bail!("{}: no trailer (the run did not finish)", path.display());
    }
    let (records, trailer) = body.split_at(body.len() - trace::TRAILER_LEN);
    let trailer = Trailer::decode(trailer)
        .with_context(|| format!("{}: a damaged trailer", path.display()))?;
    if records.len() != trailer.records as usize * record::LEN {
        bail!(
            "{}: {} bytes of records for {} records",
            path.display(),
            records.len(),
            trailer.records
        );
    }
    Ok(TraceFile {
        records: records.to_vec(),
        trailer,
    })
}

fn sample(r: &Record) -> Sample {
    Sample {
        t: r.t,
        reference: Vector4::from(r.reference),
        plant: PlantOutputs {
            y: SVector::from(r.y),
            x_true: SVector::from(r.x_true),
            fa_true: SVector::from(r.fa_true),
            fs_true: SVector::from(r.fs_true),
            omega_actual: SVector::from(r.omega_actual),
            omega_d: r.omega_d,
        },
        controller: ControllerOutputs {
            omega_cmd: SVector::from(r.controller.omega_cmd),
            u: SVector::from(r.controller.u),
            fa_hat: SVector::from(r.controller.fa_hat),
            fs_hat: SVector::from(r.controller.fs_hat),
            x_hat: SVector::from(r.controller.x_hat),
            delta: SVector::from(r.controller.delta),
            rho_bar: r.controller.rho_bar,
            att_cmd: SVector::from(r.controller.att_cmd),
            x_ref: SVector::from(r.controller.x_ref),
        },
    }
}

/// The trace file as `sim`'s trace of step `h`.
pub fn as_trace(file: &TraceFile, h: f64) -> Trace {
    let samples = file
        .records
        .chunks_exact(record::LEN)
        .filter_map(Record::decode)
        .map(|r| sample(&r))
        .collect();
    let termination = match file.trailer.end {
        0 => Termination::Completed,
        _ => Termination::NonFinite {
            t: file.trailer.t,
            message: format!(
                "run ended with code {} (status {})",
                file.trailer.end, file.trailer.status
            ),
        },
    };
    Trace {
        step: h,
        samples,
        termination,
    }
}

/// The run of `scenario` with `kind` (the sliding term on or off), at SPEC's defaults.
pub fn config(scenario: Scenario, kind: ControllerKind, smc: bool) -> SimConfig {
    let mut config = SimConfig::new(scenario, kind, Gains::bundled());
    config.tunables = Tunables {
        smc_enabled: smc,
        ..Tunables::default()
    };
    config
}

/// The metrics of `trace` (a run of `config`) as `octoftc run` scores it (JSON, for
/// [`crate::compare::json`]).
pub fn metrics(trace: &Trace, config: &SimConfig) -> Result<String> {
    let m = sim::compute_metrics(
        trace,
        &config.params,
        &config.gains.envelope,
        config.scenario.fault_time(),
    );
    Ok(serde_json::to_string(&m)?)
}

/// Where two traces first differ: the sample's time and the first field (by `sim`'s names)
/// whose bits differ, with the relative difference; `None` when every bit agrees.
pub fn first_difference(a: &Trace, b: &Trace) -> Option<String> {
    for (x, y) in a.samples.iter().zip(&b.samples) {
        let fields: [(&str, &[f64], &[f64]); 8] = [
            ("y", x.plant.y.as_slice(), y.plant.y.as_slice()),
            (
                "x_true",
                x.plant.x_true.as_slice(),
                y.plant.x_true.as_slice(),
            ),
            (
                "omega_cmd",
                x.controller.omega_cmd.as_slice(),
                y.controller.omega_cmd.as_slice(),
            ),
            ("u", x.controller.u.as_slice(), y.controller.u.as_slice()),
            (
                "fa_hat",
                x.controller.fa_hat.as_slice(),
                y.controller.fa_hat.as_slice(),
            ),
            (
                "fs_hat",
                x.controller.fs_hat.as_slice(),
                y.controller.fs_hat.as_slice(),
            ),
            (
                "x_hat",
                x.controller.x_hat.as_slice(),
                y.controller.x_hat.as_slice(),
            ),
            (
                "att_cmd",
                x.controller.att_cmd.as_slice(),
                y.controller.att_cmd.as_slice(),
            ),
        ];
        for (name, u, v) in fields {
            if let Some(i) = (0..u.len()).find(|&i| u[i].to_bits() != v[i].to_bits()) {
                let relative = (u[i] - v[i]).abs() / u[i].abs().max(v[i].abs());
                return Some(format!(
                    "t = {:.3} s, {name}[{}] ({:e} vs {:e}, {relative:.1e} relative)",
                    x.t,
                    i + 1,
                    u[i],
                    v[i]
                ));
            }
        }
    }
    (a.samples.len() != b.samples.len())
        .then(|| format!("{} samples against {}", a.samples.len(), b.samples.len()))
}

/// How often the `libm` crate's sin and cos (the `no_std` build's) round differently from
/// glibc's (the `std` build's) on the arguments of `config`'s run `trace`: every sample's true
/// and estimated roll, pitch and yaw, and the sensor faults' sine phases 2π f t (what the
/// plant's and the controller's sin_cos see, give or take the RK4 stages between samples).
pub fn libm_against_glibc(trace: &Trace, config: &SimConfig) -> String {
    let (mut arguments, mut sin, mut cos, mut ulps) = (0usize, 0usize, 0usize, 0u64);
    let ulp = |a: f64, b: f64| (a.to_bits() as i64).abs_diff(b.to_bits() as i64);
    let f = &config.faults;
    for s in &trace.samples {
        let x = &s.plant.x_true;
        let e = &s.controller.x_hat;
        let phases = (0..f.sensor_sine_amp.len())
            .filter(|&i| f.sensor_sine_amp[i] != 0.0)
            .map(|i| std::f64::consts::TAU * f.sensor_sine_freq[i] * s.t);
        for a in [x[3], x[4], x[5], e[1], e[2], e[3]]
            .into_iter()
            .chain(phases)
        {
            arguments += 1;
            let (ds, dc) = (ulp(libm::sin(a), a.sin()), ulp(libm::cos(a), a.cos()));
            sin += usize::from(ds != 0);
            cos += usize::from(dc != 0);
            ulps = ulps.max(ds).max(dc);
        }
    }
    format!(
        "over {arguments} arguments of the run, libm's sin differs from glibc's on {sin}, cos on \
         {cos}, by at most {ulps} ulp"
    )
}
