//! What `octoftc run --system` writes of a run: `trace.csv` (streamed), `metrics.json` and the
//! figures (states against the setpoint, fault estimates against the true faults).
//!
//! The metrics, accumulated as the run goes (no trace is kept in memory):
//! - `tracking_rms` per state: RMS of x_i − r_i over the whole run, and `after_faults` from the
//!   last fault's onset on (the whole run when there is no fault);
//! - `fault_estimation_rms` per actuator channel and faulty sensor: RMS of f̂ − f from that
//!   fault's onset on, and `settled` from 3 s after it (`SETTLE`);
//! - the verdict: `completed` (every step taken), `setpoint_held` (the RMS of ‖x − r‖ over the
//!   last 10 % of the run at most 5 % of max(1, ‖r‖)) and `stable` (both).

use std::io::Write as _;
use std::path::Path;

use anyhow::{Context, Result};
use lipsys::System;
use lipsys::plant::FaultSignal;
use serde::Serialize;

use crate::plots::{self, Figure, Panel, Series, Style};
use crate::system_run::{Flight, Sample, Setup};

/// The settling allowance of the `settled` fault-estimation RMS (s after each onset).
pub const SETTLE: f64 = 3.0;
/// `setpoint_held`: the last fraction of the run, and the tolerance on its RMS ‖x − r‖.
pub const HOLD_WINDOW: f64 = 0.1;
pub const HOLD_TOLERANCE: f64 = 0.05;
/// Points per series in a figure.
const FIGURE_POINTS: usize = 2000;

/// A running root-mean-square.
#[derive(Debug, Clone, Copy, Default)]
struct Rms {
    sum: f64,
    count: usize,
}

impl Rms {
    fn push(&mut self, v: f64) {
        self.sum += v * v;
        self.count += 1;
    }
    /// `None` when empty (a window the run never reached).
    fn value(&self) -> Option<f64> {
        (self.count > 0).then(|| (self.sum / self.count as f64).sqrt())
    }
}

/// The metrics of a run, accumulated sample by sample.
pub struct Accumulator {
    duration: f64,
    faults_from: f64,
    tracking: Vec<(Rms, Rms)>,
    actuator: Vec<(Rms, Rms)>,
    sensor: Vec<(Rms, Rms)>,
    hold: Rms,
    /// Every `stride`-th sample, for the figures.
    kept: Vec<Sample>,
    stride: usize,
    index: usize,
}

fn onset_of(faults: &[FaultSignal]) -> impl Iterator<Item = f64> + '_ {
    faults
        .iter()
        .filter(|f| f.magnitude != 0.0)
        .map(|f| f.onset)
}

impl Accumulator {
    pub fn new(sys: &System, duration: f64, steps: usize, setup: &Setup) -> Self {
        let faults_from = onset_of(&setup.actuator_faults)
            .chain(onset_of(&setup.sensor_faults))
            .fold(None, |a: Option<f64>, t| Some(a.map_or(t, |a| a.max(t))))
            .unwrap_or(0.0);
        Accumulator {
            duration,
            faults_from,
            tracking: vec![Default::default(); sys.n()],
            actuator: vec![Default::default(); sys.actuator_channels.len()],
            sensor: vec![Default::default(); sys.faulty.names.len()],
            hold: Rms::default(),
            kept: Vec::new(),
            stride: steps.div_ceil(FIGURE_POINTS).max(1),
            index: 0,
        }
    }

    pub fn push(&mut self, s: &Sample, setup: &Setup) {
        let mut error = 0.0;
        for (i, (all, after)) in self.tracking.iter_mut().enumerate() {
            let e = s.x[i] - setup.setpoint[i];
            all.push(e);
            if s.t >= self.faults_from {
                after.push(e);
            }
            error += e * e;
        }
        if s.t >= (1.0 - HOLD_WINDOW) * self.duration {
            self.hold.push(error.sqrt());
        }
        let estimates = [
            (&mut self.actuator, &s.fa_hat, &s.fa, &setup.actuator_faults),
            (&mut self.sensor, &s.fs_hat, &s.fs, &setup.sensor_faults),
        ];
        for (rms, hat, truth, faults) in estimates {
            for (k, (from_onset, settled)) in rms.iter_mut().enumerate() {
                if s.t >= faults[k].onset {
                    from_onset.push(hat[k] - truth[k]);
                    if s.t >= faults[k].onset + SETTLE {
                        settled.push(hat[k] - truth[k]);
                    }
                }
            }
        }
        if self.index.is_multiple_of(self.stride) {
            self.kept.push(s.clone());
        }
        self.index += 1;
    }
}

#[derive(Debug, Serialize)]
pub struct StateRms {
    pub state: String,
    pub setpoint: f64,
    pub rms: Option<f64>,
    pub after_faults: Option<f64>,
}

#[derive(Debug, Serialize)]
pub struct FaultRms {
    pub channel: String,
    pub kind: &'static str,
    pub magnitude: f64,
    pub onset: f64,
    pub frequency: f64,
    pub rms: Option<f64>,
    pub settled: Option<f64>,
}

#[derive(Debug, Serialize)]
pub struct Verdict {
    pub completed: bool,
    pub setpoint_held: bool,
    pub stable: bool,
    /// RMS ‖x − r‖ over the last 10 % of the run.
    pub final_error: Option<f64>,
    pub stopped: Option<String>,
}

#[derive(Debug, Serialize)]
pub struct SystemMetrics {
    pub system: String,
    pub system_hash: String,
    pub controller: String,
    pub duration: f64,
    pub step: f64,
    pub steps: usize,
    pub steps_done: usize,
    pub faults_from: f64,
    pub tracking_rms: Vec<StateRms>,
    pub fault_estimation_rms: Vec<FaultRms>,
    pub verdict: Verdict,
    /// The system and gains files, and the standard of the FMUs flown.
    pub system_file: String,
    pub gains_file: String,
    pub fmi: &'static str,
    pub parameters: Vec<(String, String)>,
}

impl Accumulator {
    /// The metrics of the finished run.
    #[allow(clippy::too_many_arguments)]
    pub fn finish(
        &self,
        sys: &System,
        setup: &Setup,
        flight: &Flight,
        steps: usize,
        step: f64,
        controller: &str,
        files: (String, String, &'static str),
        parameters: Vec<(String, String)>,
    ) -> SystemMetrics {
        let tracking_rms = sys
            .states
            .iter()
            .zip(&self.tracking)
            .zip(&setup.setpoint)
            .map(|((state, (all, after)), r)| StateRms {
                state: state.clone(),
                setpoint: *r,
                rms: all.value(),
                after_faults: after.value(),
            })
            .collect();
        let mut fault_estimation_rms = Vec::new();
        for (kind, names, rms, faults) in [
            (
                "actuator",
                &sys.actuator_channels,
                &self.actuator,
                &setup.actuator_faults,
            ),
            (
                "sensor",
                &sys.faulty.names,
                &self.sensor,
                &setup.sensor_faults,
            ),
        ] {
            for ((name, (from_onset, settled)), f) in names.iter().zip(rms).zip(faults) {
                fault_estimation_rms.push(FaultRms {
                    channel: name.clone(),
                    kind,
                    magnitude: f.magnitude,
                    onset: f.onset,
                    frequency: f.frequency,
                    rms: from_onset.value(),
                    settled: settled.value(),
                });
            }
        }
        let scale = setup
            .setpoint
            .iter()
            .map(|r| r * r)
            .sum::<f64>()
            .sqrt()
            .max(1.0);
        let completed = flight.stopped.is_none() && flight.steps == steps;
        let final_error = self.hold.value();
        let setpoint_held = final_error.is_some_and(|e| e <= HOLD_TOLERANCE * scale);
        SystemMetrics {
            system: sys.name.clone(),
            system_hash: sys.hash.clone(),
            controller: controller.to_string(),
            duration: self.duration,
            step,
            steps,
            steps_done: flight.steps,
            faults_from: self.faults_from,
            tracking_rms,
            fault_estimation_rms,
            verdict: Verdict {
                completed,
                setpoint_held,
                stable: completed && setpoint_held,
                final_error,
                stopped: flight.stopped.clone(),
            },
            system_file: files.0,
            gains_file: files.1,
            fmi: files.2,
            parameters,
        }
    }

    /// `states.{png,svg}` and `estimates.{png,svg}` in `dir`.
    pub fn figures(&self, sys: &System, setup: &Setup, dir: &Path) -> Result<()> {
        let series =
            |label: String, color: usize, style: Style, f: &dyn Fn(&Sample) -> f64| Series {
                label,
                color: plots::PALETTE[color % plots::PALETTE.len()],
                style,
                points: self.kept.iter().map(|s| (s.t, f(s))).collect(),
            };
        let end = self.kept.last().map_or(0.0, |s| s.t);
        let onsets: Vec<(f64, String)> = onset_of(&setup.actuator_faults)
            .chain(onset_of(&setup.sensor_faults))
            .map(|t| (t, "fault".to_string()))
            .collect();
        let states = (0..sys.n())
            .map(|i| {
                let r = setup.setpoint[i];
                Panel {
                    title: sys.states[i].clone(),
                    x_label: "t (s)".into(),
                    y_label: sys.states[i].clone(),
                    series: vec![
                        series("x".into(), 0, Style::Line, &|s| s.x[i]),
                        series("x̂".into(), 1, Style::Dashed, &|s| s.x_hat[i]),
                        Series {
                            label: "r".into(),
                            color: plots::PALETTE[7],
                            style: Style::Dashed,
                            points: vec![(0.0, r), (end, r)],
                        },
                    ],
                    vlines: onsets.clone(),
                    legend: i == 0,
                    ..Default::default()
                }
            })
            .collect();
        let mut estimates = Vec::new();
        for (k, c) in sys.actuator_channels.iter().enumerate() {
            estimates.push(Panel {
                title: format!("actuator fault {c}"),
                x_label: "t (s)".into(),
                y_label: format!("fa.{c}"),
                series: vec![
                    series("true".into(), 7, Style::Line, &|s| s.fa[k]),
                    series("estimate".into(), 0, Style::Dashed, &|s| s.fa_hat[k]),
                ],
                vlines: onsets.clone(),
                legend: k == 0,
                ..Default::default()
            });
        }
        for (k, c) in sys.faulty.names.iter().enumerate() {
            estimates.push(Panel {
                title: format!("sensor fault {c}"),
                x_label: "t (s)".into(),
                y_label: format!("fs.{c}"),
                series: vec![
                    series("true".into(), 7, Style::Line, &|s| s.fs[k]),
                    series("estimate".into(), 0, Style::Dashed, &|s| s.fs_hat[k]),
                ],
                vlines: onsets.clone(),
                legend: estimates.is_empty(),
                ..Default::default()
            });
        }
        let figure = |title: String, panels: Vec<Panel>| {
            let cols = panels.len().clamp(1, 2);
            let rows = panels.len().div_ceil(cols).max(1) as u32;
            Figure {
                title,
                cols,
                panels,
                size: (1200, 320 * rows + 60),
            }
        };
        plots::save(
            &figure(format!("{}: states and the setpoint", sys.name), states),
            dir,
            "states",
        )?;
        if !estimates.is_empty() {
            plots::save(
                &figure(format!("{}: fault estimates", sys.name), estimates),
                dir,
                "estimates",
            )?;
        }
        Ok(())
    }
}

/// The columns of a system run's `trace.csv`.
pub fn trace_columns(sys: &System) -> Vec<String> {
    let mut c = vec!["t".to_string()];
    let with = |prefix: &str, names: &[String]| -> Vec<String> {
        names.iter().map(|n| format!("{prefix}{n}")).collect()
    };
    c.extend(with("x.", &sys.states));
    c.extend(sys.sensor_names().iter().map(|s| s.to_string()));
    c.extend(sys.inputs.iter().cloned());
    c.extend(with("xhat.", &sys.states));
    c.extend(with("fa.", &sys.actuator_channels));
    c.extend(with("fa_hat.", &sys.actuator_channels));
    c.extend(with("fs.", &sys.faulty.names));
    c.extend(with("fs_hat.", &sys.faulty.names));
    c
}

/// `trace.csv`, every `every`-th sample, numbers in their shortest round-trip form.
pub struct SystemTrace {
    out: std::io::BufWriter<std::fs::File>,
    every: usize,
    index: usize,
    line: String,
}

impl SystemTrace {
    pub fn create(path: &Path, sys: &System, every: usize) -> Result<Self> {
        let file =
            std::fs::File::create(path).with_context(|| format!("writing {}", path.display()))?;
        let mut out = std::io::BufWriter::with_capacity(1 << 20, file);
        writeln!(out, "{}", trace_columns(sys).join(","))?;
        Ok(SystemTrace {
            out,
            every: every.max(1),
            index: 0,
            line: String::new(),
        })
    }

    pub fn push(&mut self, s: &Sample) -> Result<()> {
        let keep = self.index.is_multiple_of(self.every);
        self.index += 1;
        if !keep {
            return Ok(());
        }
        self.line.clear();
        let mut buffer = ryu::Buffer::new();
        let mut first = true;
        let blocks: [&[f64]; 9] = [
            std::slice::from_ref(&s.t),
            &s.x,
            &s.y,
            &s.u,
            &s.x_hat,
            &s.fa,
            &s.fa_hat,
            &s.fs,
            &s.fs_hat,
        ];
        for v in blocks.iter().flat_map(|b| b.iter()) {
            if !first {
                self.line.push(',');
            }
            first = false;
            self.line.push_str(buffer.format(*v));
        }
        self.line.push('\n');
        self.out.write_all(self.line.as_bytes())?;
        Ok(())
    }

    pub fn finish(mut self) -> Result<()> {
        self.out.flush().context("writing trace.csv")
    }
}
