//! The paper's Figures 3–9, per scenario, from the runs' decimated samples ([`Decimated`]: what
//! a figure can show, kept while the run goes on): every controller overlaid, the fault onset
//! marked.
//!
//! | file | content | paper |
//! |---|---|---|
//! | `<scenario>_tracking` | z, φ, θ, ψ against the reference | Fig. 3a, 5a, 7a |
//! | `<scenario>_xy` | x–y track, x(t), y(t) | Fig. 3b, 5b, 7b |
//! | `<scenario>_inputs` | u_p = (u_z, τφ, τθ, τψ) | Fig. 4a, 6a, 8a |
//! | `<scenario>_sliding` | ‖δ‖ of (32) and the adaptive gain ρ̄ of (34) | Fig. 4b, 6b, 9 |
//! | `<scenario>_faults` | true against estimated actuator and sensor faults | Fig. 6b, 8b |

use std::path::Path;

use anyhow::Result;
use sim::{Sample, Scenario};

use crate::plots::{self, Figure, PALETTE, Panel, Series, Style};
use crate::spec::ControllerChoice;

const BLACK: plotters::style::RGBColor = plotters::style::RGBColor(0, 0, 0);
/// Plot every STRIDE-th sample (2 500 points over 25 s at 1 ms)…
const STRIDE: usize = 10;
/// … and in longer runs no more than this many points per signal (what a figure ~1 600 pixels
/// wide can show), so what a figure keeps does not grow with the duration.
const MAX_POINTS: usize = 2_500;

/// A plotted channel: title, unit, the value of a sample.
type Channel = (&'static str, &'static str, fn(&Sample) -> f64);
/// A black reference line for panel i, if any.
type Reference<'r> = &'r dyn Fn(usize) -> Option<(String, Vec<(f64, f64)>)>;

/// What the figures keep of a run while it goes on: every `stride`-th sample and the last one.
/// Points taken from it are exactly what `plots::decimate` gives over the whole trace.
#[derive(Debug, Clone)]
pub struct Decimated {
    stride: usize,
    index: usize,
    kept: Vec<Sample>,
    last: Option<Sample>,
}

impl Decimated {
    /// For a run of `steps` samples: every 10th, or fewer for runs over 25 000 steps.
    pub fn new(steps: usize) -> Self {
        let stride = STRIDE.max(steps.div_ceil(MAX_POINTS));
        Decimated {
            stride,
            index: 0,
            kept: Vec::with_capacity(steps.div_ceil(stride).min(MAX_POINTS + 1)),
            last: None,
        }
    }

    /// Every sample of a kept trace (the tests' path).
    pub fn of(samples: &[Sample]) -> Self {
        let mut d = Decimated::new(samples.len());
        samples.iter().for_each(|s| d.push(s));
        d
    }

    pub fn push(&mut self, s: &Sample) {
        if self.index.is_multiple_of(self.stride) {
            self.kept.push(*s);
        }
        self.index += 1;
        self.last = Some(*s);
    }

    /// The plotted points: the kept samples', then the last sample's if it differs (as
    /// `plots::decimate`).
    fn points(&self, f: impl Fn(&Sample) -> (f64, f64)) -> Vec<(f64, f64)> {
        let mut out: Vec<(f64, f64)> = self.kept.iter().map(&f).collect();
        if let (Some(last), Some(kept)) = (self.last.as_ref().map(&f), out.last())
            && last != *kept
        {
            out.push(last);
        }
        out
    }
}

/// One controller's run for the figures.
pub struct Run<'a> {
    pub controller: ControllerChoice,
    pub samples: &'a Decimated,
}

fn color(i: usize) -> plotters::style::RGBColor {
    PALETTE[i % PALETTE.len()]
}

fn signal(samples: &Decimated, f: impl Fn(&Sample) -> f64) -> Vec<(f64, f64)> {
    samples.points(|s| (s.t, f(s)))
}

fn onset(scenario: Scenario, fault_time: Option<f64>) -> Vec<(f64, String)> {
    match fault_time {
        Some(t) if scenario != Scenario::Wind => vec![(t, format!("fault onset {t} s"))],
        _ => Vec::new(),
    }
}

fn paper_figure(scenario: Scenario, what: &str) -> &'static str {
    match (scenario, what) {
        (Scenario::FaultFree, "tracking") => " (paper Fig. 3a)",
        (Scenario::FaultFree, "xy") => " (paper Fig. 3b)",
        (Scenario::FaultFree, "inputs") => " (paper Fig. 4a)",
        (Scenario::FaultFree, "sliding") => " (paper Fig. 4b)",
        (Scenario::Actuator, "tracking") => " (paper Fig. 5a)",
        (Scenario::Actuator, "xy") => " (paper Fig. 5b)",
        (Scenario::Actuator, "inputs") => " (paper Fig. 6a)",
        (Scenario::Actuator, "sliding") => " (paper Fig. 6b, 9)",
        (Scenario::Actuator, "faults") => " (paper Fig. 6b)",
        (Scenario::ActuatorSensor, "tracking") => " (paper Fig. 7a)",
        (Scenario::ActuatorSensor, "xy") => " (paper Fig. 7b)",
        (Scenario::ActuatorSensor, "inputs") => " (paper Fig. 8a)",
        (Scenario::ActuatorSensor, "sliding") => " (paper Fig. 9)",
        (Scenario::ActuatorSensor, "faults") => " (paper Fig. 8b)",
        _ => "",
    }
}

/// One panel per channel with every run overlaid, plus an optional black reference.
fn channel_panels(
    runs: &[Run<'_>],
    channels: &[Channel],
    reference: Option<Reference<'_>>,
    markers: &[(f64, String)],
) -> Vec<Panel> {
    channels
        .iter()
        .enumerate()
        .map(|(c, (title, unit, f))| {
            let mut series: Vec<Series> = runs
                .iter()
                .enumerate()
                .map(|(i, r)| Series {
                    label: r.controller.name().to_string(),
                    color: color(i),
                    style: Style::Line,
                    points: signal(r.samples, f),
                })
                .collect();
            if let Some((label, points)) = reference.and_then(|r| r(c)) {
                series.push(Series {
                    label,
                    color: BLACK,
                    style: Style::Dashed,
                    points,
                });
            }
            Panel {
                title: title.to_string(),
                x_label: "t (s)".into(),
                y_label: unit.to_string(),
                series,
                vlines: markers.to_vec(),
                legend: c == 0,
                ..Panel::default()
            }
        })
        .collect()
}

/// Writes the five figures of a scenario (PNG and SVG) into `dir`; returns their stems.
pub fn scenario_figures(
    dir: &Path,
    scenario: Scenario,
    fault_time: Option<f64>,
    epsilon_delta: f64,
    runs: &[Run<'_>],
) -> Result<Vec<String>> {
    let markers = onset(scenario, fault_time);
    let mut written = Vec::new();
    let mut save = |what: &str, title: &str, cols: usize, size, panels: Vec<Panel>| -> Result<()> {
        let stem = format!("{}_{what}", scenario.name());
        let fig = Figure {
            title: format!("{scenario}: {title}{}", paper_figure(scenario, what)),
            cols,
            panels,
            size,
        };
        plots::save(&fig, dir, &stem)?;
        written.push(stem);
        Ok(())
    };
    let Some(first) = runs.first() else {
        return Ok(written);
    };

    // Tracking: z and ψ against the raw reference, φ and θ against the first controller's
    // outer-loop commands (each controller has its own; the proposed scheme's is shown).
    let tracking: [Channel; 4] = [
        ("height z", "m", |s| s.plant.x_true[2]),
        ("roll φ", "rad", |s| s.plant.x_true[3]),
        ("pitch θ", "rad", |s| s.plant.x_true[4]),
        ("yaw ψ", "rad", |s| s.plant.x_true[5]),
    ];
    let reference = |c: usize| -> Option<(String, Vec<(f64, f64)>)> {
        let tr = first.samples;
        let (label, f): (String, fn(&Sample) -> f64) = match c {
            0 => ("reference".into(), |s| s.reference[2]),
            1 => (format!("φ command ({})", first.controller), |s| {
                s.controller.att_cmd[0]
            }),
            2 => (format!("θ command ({})", first.controller), |s| {
                s.controller.att_cmd[1]
            }),
            _ => ("reference".into(), |s| s.reference[3]),
        };
        Some((label, signal(tr, f)))
    };
    save(
        "tracking",
        "height, roll, pitch and yaw tracking",
        2,
        (1600, 1000),
        channel_panels(runs, &tracking, Some(&reference), &markers),
    )?;

    // x–y track and x(t), y(t).
    let mut xy = Panel {
        title: "x–y track".into(),
        x_label: "x (m)".into(),
        y_label: "y (m)".into(),
        legend: true,
        ..Panel::default()
    };
    for (i, r) in runs.iter().enumerate() {
        xy.series.push(Series {
            label: r.controller.name().into(),
            color: color(i),
            style: Style::Line,
            points: r.samples.points(|s| (s.plant.x_true[0], s.plant.x_true[1])),
        });
    }
    xy.series.push(Series {
        label: "reference".into(),
        color: BLACK,
        style: Style::Dashed,
        points: first.samples.points(|s| (s.reference[0], s.reference[1])),
    });
    let positions: [Channel; 2] = [
        ("x(t)", "m", |s| s.plant.x_true[0]),
        ("y(t)", "m", |s| s.plant.x_true[1]),
    ];
    let position_reference = |c: usize| -> Option<(String, Vec<(f64, f64)>)> {
        let f: fn(&Sample) -> f64 = if c == 0 {
            |s| s.reference[0]
        } else {
            |s| s.reference[1]
        };
        Some(("reference".into(), signal(first.samples, f)))
    };
    let mut panels = vec![xy];
    let mut timed = channel_panels(runs, &positions, Some(&position_reference), &markers);
    timed.iter_mut().for_each(|p| p.legend = false);
    panels.extend(timed);
    save("xy", "x–y position", 3, (1800, 560), panels)?;

    let inputs: [Channel; 4] = [
        ("u_z = τz/m − g", "m/s²", |s| s.controller.u[0]),
        ("τφ", "N m", |s| s.controller.u[1]),
        ("τθ", "N m", |s| s.controller.u[2]),
        ("τψ", "N m", |s| s.controller.u[3]),
    ];
    save(
        "inputs",
        "control inputs u_p",
        2,
        (1600, 1000),
        channel_panels(runs, &inputs, None, &markers),
    )?;

    // The sliding variable and the adaptive gain belong to the proposed law.
    let proposed: Vec<Run<'_>> = runs
        .iter()
        .filter(|r| {
            matches!(
                r.controller.kind,
                ftc::ControllerKind::Proposed | ftc::ControllerKind::ProposedAugmented
            )
        })
        .map(|r| Run {
            controller: r.controller,
            samples: r.samples,
        })
        .collect();
    if !proposed.is_empty() {
        let sliding: [Channel; 2] = [
            ("‖δ‖, sliding variable of (32)", "–", |s| {
                s.controller.delta.norm()
            }),
            ("adaptive gain of (34), rho_bar", "–", |s| {
                s.controller.rho_bar
            }),
        ];
        let mut panels = channel_panels(&proposed, &sliding, None, &markers);
        panels[0]
            .hlines
            .push((epsilon_delta, format!("dead zone ε_δ = {epsilon_delta}")));
        save(
            "sliding",
            "sliding variable and adaptive gain",
            1,
            (1500, 900),
            panels,
        )?;
    }

    // Fault estimates: the controllers with an estimator, against the plant's true faults.
    let estimating: Vec<Run<'_>> = runs
        .iter()
        .filter(|r| {
            !matches!(
                r.controller.kind,
                ftc::ControllerKind::Ftc1 | ftc::ControllerKind::Nominal
            )
        })
        .map(|r| Run {
            controller: r.controller,
            samples: r.samples,
        })
        .collect();
    if scenario != Scenario::FaultFree && !estimating.is_empty() {
        let faults: [Channel; 8] = [
            ("f_a on u_z", "m/s²", |s| s.controller.fa_hat[0]),
            ("f_s on z", "m", |s| s.controller.fs_hat[0]),
            ("f_a on τφ", "N m", |s| s.controller.fa_hat[1]),
            ("f_s on φ", "rad", |s| s.controller.fs_hat[1]),
            ("f_a on τθ", "N m", |s| s.controller.fa_hat[2]),
            ("f_s on θ", "rad", |s| s.controller.fs_hat[2]),
            ("f_a on τψ", "N m", |s| s.controller.fa_hat[3]),
            ("f_s on ψ", "rad", |s| s.controller.fs_hat[3]),
        ];
        let truth = |c: usize| -> Option<(String, Vec<(f64, f64)>)> {
            // Panels alternate actuator (even) and sensor (odd) channels.
            let channel = c / 2;
            let points = if c.is_multiple_of(2) {
                signal(first.samples, |s| s.plant.fa_true[channel])
            } else {
                signal(first.samples, |s| s.plant.fs_true[2 + channel])
            };
            // f_a = −w ⊙ u_p depends on each run's u_p; the first run's is shown.
            Some((format!("true ({}'s run)", first.controller), points))
        };
        let mut panels = channel_panels(&estimating, &faults, Some(&truth), &markers);
        for p in &mut panels {
            p.title = format!("{}: estimated, true dashed", p.title);
        }
        save(
            "faults",
            "true and estimated actuator and sensor faults",
            2,
            (1600, 1600),
            panels,
        )?;
    }
    Ok(written)
}

/// `summary.png` / `summary.svg` of a sweep: the success rate per bin of the first parameter,
/// and the runs' RMS z and φ errors after 5.5 s against it (successes and failures apart) —
/// every run, or for sweeps over [`crate::sweep::PLOTTED_RUNS`] runs every `every`-th (said in
/// the title); the success rates are over all runs.
pub fn sweep_summary(
    dir: &Path,
    title: &str,
    summary: &crate::sweep::Summary,
    rows: &[crate::sweep::RunRow],
    every: usize,
    success: &crate::sweep::Success,
) -> Result<()> {
    let centre = |b: &crate::sweep::Bin| 0.5 * (b.lo + b.hi);
    let rate = Panel {
        title: format!("success rate per bin of {}", summary.by),
        x_label: summary.by.clone(),
        y_label: "success rate (%)".into(),
        series: vec![
            Series {
                label: "success rate".into(),
                color: PALETTE[0],
                style: Style::Line,
                points: summary
                    .bins
                    .iter()
                    .filter(|b| b.runs > 0)
                    .map(|b| (centre(b), 100.0 * b.success_rate))
                    .collect(),
            },
            Series {
                label: String::new(),
                color: PALETTE[0],
                style: Style::Points,
                points: summary
                    .bins
                    .iter()
                    .filter(|b| b.runs > 0)
                    .map(|b| (centre(b), 100.0 * b.success_rate))
                    .collect(),
            },
        ],
        y_range: Some((-5.0, 105.0)),
        legend: false,
        ..Panel::default()
    };
    let scatter = |metric: fn(&crate::sweep::RunRow) -> f64, unit: &str, limit: f64| {
        let part = |ok: bool| -> Vec<(f64, f64)> {
            rows.iter()
                .filter(|r| r.success == ok)
                .map(|r| (r.x, metric(r)))
                .collect()
        };
        Panel {
            title: format!("RMS error after 5.5 s ({unit}) per run"),
            x_label: summary.by.clone(),
            y_label: unit.into(),
            series: vec![
                Series {
                    label: "success".into(),
                    color: PALETTE[2],
                    style: Style::Points,
                    points: part(true),
                },
                Series {
                    label: "failure".into(),
                    color: PALETTE[3],
                    style: Style::Points,
                    points: part(false),
                },
            ],
            hlines: vec![(limit, format!("success limit {limit}"))],
            legend: true,
            ..Panel::default()
        }
    };
    let fig = Figure {
        title: format!(
            "{title}: {} runs, {:.1} % successful{}",
            summary.runs,
            100.0 * summary.success_rate,
            if every > 1 {
                format!(" (every {every}th run plotted)")
            } else {
                String::new()
            }
        ),
        cols: 1,
        panels: vec![
            rate,
            scatter(|r| r.rms_z, "z, m", success.max_rms_z),
            scatter(|r| r.rms_phi, "φ, rad", success.max_rms_angle),
        ],
        size: (1400, 1400),
    };
    plots::save(&fig, dir, "summary")
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Points from the samples kept while streaming are exactly `plots::decimate` over the
    /// whole trace (the figures were drawn from that): any length, NaN at the end included.
    #[test]
    fn streamed_decimation_equals_decimating_the_whole_trace() {
        let trace = sim::simulate(&sim::SimConfig {
            duration: 0.1,
            ..sim::SimConfig::new(
                Scenario::Actuator,
                ftc::ControllerKind::Ftc2,
                ftc::Gains::bundled(),
            )
        })
        .unwrap();
        let f = |s: &Sample| (s.t, s.controller.u[0]);
        for n in [1, 2, 9, 10, 11, 20, 21, 100] {
            let mut samples = trace.samples[..n].to_vec();
            for nan_at_end in [false, true] {
                if nan_at_end {
                    samples[n - 1].controller.u[0] = f64::NAN;
                }
                let whole = plots::decimate(samples.iter().map(f), STRIDE);
                let streamed = Decimated::of(&samples).points(f);
                let bits = |p: &[(f64, f64)]| -> Vec<(u64, u64)> {
                    p.iter().map(|(a, b)| (a.to_bits(), b.to_bits())).collect()
                };
                assert_eq!(bits(&streamed), bits(&whole), "n = {n}, NaN {nan_at_end}");
            }
        }
    }

    #[test]
    fn long_runs_keep_at_most_what_a_figure_shows() {
        assert_eq!(Decimated::new(25_000).stride, STRIDE);
        let hour = Decimated::new(3_600_000);
        assert!(3_600_000_usize.div_ceil(hour.stride) <= MAX_POINTS);
    }
}
