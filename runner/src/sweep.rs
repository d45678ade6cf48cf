//! Grid and Monte-Carlo sweeps over scenario parameters, run in parallel (rayon), split into
//! shards that a cluster's scheduler distributes, and merged back.
//!
//! Every run is a pure function of (sweep, run index): grid point i is a mixed-radix index into
//! the parameters' grids (the first parameter varies slowest); Monte-Carlo run i draws each
//! parameter uniformly in [LO, HI] from a SplitMix64 stream seeded by `run_seed(K, i)`, which
//! also seeds the plant's noise and gusts. So `--shard K/N` (the runs with i mod N = K) computes
//! exactly the rows the unsharded sweep computes, and `merge` — rows sorted by run index — gives
//! a byte-identical `runs.csv`.

use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use anyhow::{Context, Result, anyhow, bail};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use sim::{Metrics, Scenario};

use crate::evaluate::{GainsInfo, score};
use crate::master::ClosedLoopFmus;
use crate::params::{self, Param};
use crate::spec::{ControllerChoice, RunSpec, Value};

/// How the runs are chosen.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Mode {
    /// Every combination of the parameters' grid points.
    Grid,
    /// `runs` uniform draws, seeded by `seed`.
    MonteCarlo { runs: usize, seed: u64 },
}

/// When a run counts as a success: stable (SPEC §8) and tracking after the fault within these.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Success {
    /// Largest RMS z error after 5.5 s (m).
    pub max_rms_z: f64,
    /// Largest RMS φ and θ error after 5.5 s (rad).
    pub max_rms_angle: f64,
}

impl Success {
    pub fn judge(&self, m: &Metrics) -> bool {
        m.stable
            && m.rms_after_fault.z <= self.max_rms_z
            && m.rms_after_fault.phi <= self.max_rms_angle
            && m.rms_after_fault.theta <= self.max_rms_angle
    }
}

/// A whole sweep.
#[derive(Debug, Clone)]
pub struct Sweep {
    pub scenario: Scenario,
    pub controller: ControllerChoice,
    pub params: Vec<Param>,
    pub mode: Mode,
    pub duration: f64,
    pub success: Success,
    pub gains_file: Option<PathBuf>,
    /// The airframe both FMUs fly (`--plant`).
    pub plant: octorotor::PlantParams,
}

/// `K/N`: the runs whose index i has i mod N = K (0 ≤ K < N).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct Shard {
    pub k: usize,
    pub n: usize,
}

impl std::str::FromStr for Shard {
    type Err = anyhow::Error;
    fn from_str(text: &str) -> Result<Self> {
        let bad = || anyhow!("--shard `{text}`: expected K/N with 0 ≤ K < N (e.g. 0/100)");
        let (k, n) = text.split_once('/').ok_or_else(bad)?;
        let (k, n): (usize, usize) = (
            k.trim().parse().map_err(|_| bad())?,
            n.trim().parse().map_err(|_| bad())?,
        );
        if n == 0 || k >= n {
            return Err(bad());
        }
        Ok(Shard { k, n })
    }
}

impl std::fmt::Display for Shard {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}/{}", self.k, self.n)
    }
}

impl Shard {
    pub fn contains(&self, run: usize) -> bool {
        run % self.n == self.k
    }
}

/// SplitMix64's output function (Steele, Lea & Flood 2014): a bijective 64-bit mixer.
pub fn mix64(x: u64) -> u64 {
    let mut z = x.wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// The seed of Monte-Carlo run `i` of a sweep seeded with `k`.
pub fn run_seed(k: u64, i: usize) -> u64 {
    mix64(mix64(k) ^ i as u64)
}

/// Draw `j` of a run: uniform in [0, 1) with 53 random bits.
fn uniform(seed: u64, j: usize) -> f64 {
    let bits = mix64(seed ^ (j as u64 + 1).wrapping_mul(0xD1B5_4A32_D192_ED03));
    (bits >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
}

/// One run of a sweep: its index, its seed (Monte Carlo) and its parameter values.
#[derive(Debug, Clone, PartialEq)]
pub struct Point {
    pub run: usize,
    pub seed: Option<u64>,
    pub values: Vec<f64>,
}

/// Text of a number in the CSV: Rust's shortest round-trip form.
fn num(v: f64) -> String {
    format!("{v:?}")
}

/// The metric columns of `runs.csv`, after `run`, `seed` (Monte Carlo) and the parameters.
pub const METRIC_COLUMNS: [&str; 27] = [
    "stable",
    "success",
    "rms_after_x",
    "rms_after_y",
    "rms_after_z",
    "rms_after_phi",
    "rms_after_theta",
    "rms_after_psi",
    "rms_filtered_after_z",
    "rms_filtered_after_phi",
    "rms_filtered_after_theta",
    "rms_filtered_after_psi",
    "fe_fa_uz",
    "fe_fa_tau_phi",
    "fe_fa_tau_theta",
    "fe_fa_tau_psi",
    "fe_fs_z",
    "fe_fs_phi",
    "fe_fs_theta",
    "fe_fs_psi",
    "max_rotor_speed",
    "saturation_time",
    "effort",
    "chattering",
    "rho_bar_final",
    "envelope_ok",
    "end_time",
];

impl Sweep {
    /// Checks what the FMUs cannot: the mode against the parameters, faults to act on.
    pub fn validate(&self) -> Result<()> {
        if self.params.is_empty() {
            bail!(
                "a sweep needs at least one --param NAME=LO:HI:N (grid) or NAME=LO:HI with --runs"
            );
        }
        let mut seen = std::collections::HashSet::new();
        for p in &self.params {
            if !seen.insert(p.name.as_str()) {
                bail!("--param `{}` is given twice", p.name);
            }
            match (self.mode, p.n) {
                (Mode::Grid, None) => bail!(
                    "--param `{p}` has no N: give NAME=LO:HI:N for a grid, or --runs N for Monte Carlo"
                ),
                (Mode::MonteCarlo { .. }, Some(_)) => bail!(
                    "--param `{p}`: a Monte-Carlo sweep (--runs) draws in [LO, HI]; give NAME=LO:HI without N"
                ),
                _ => {}
            }
            if matches!(
                p.target,
                params::Target::FaultScale | params::Target::FaultTime
            ) && !params::scenario_has_faults(&self.base())
            {
                bail!(
                    "--param `{}`: scenario {} has no fault for it to act on",
                    p.name,
                    self.scenario
                );
            }
        }
        if self.total_runs() == 0 {
            bail!("the sweep has no runs (--runs 0)");
        }
        self.base().validate()
    }

    /// The run every point starts from.
    fn base(&self) -> RunSpec {
        let mut spec = RunSpec::new(self.scenario, self.controller);
        spec.duration = self.duration;
        spec.gains_file = self.gains_file.clone();
        spec.plant = self.plant;
        spec
    }

    pub fn total_runs(&self) -> usize {
        match self.mode {
            Mode::Grid => self.params.iter().map(|p| p.n.unwrap_or(1)).product(),
            Mode::MonteCarlo { runs, .. } => runs,
        }
    }

    /// Run `i`'s parameter values.
    pub fn point(&self, i: usize) -> Point {
        match self.mode {
            Mode::Grid => {
                let mut rest = i;
                let mut values = vec![0.0; self.params.len()];
                for (j, p) in self.params.iter().enumerate().rev() {
                    let n = p.n.unwrap_or(1);
                    values[j] = params::grid_value(p.lo, p.hi, n, rest % n);
                    rest /= n;
                }
                Point {
                    run: i,
                    seed: None,
                    values,
                }
            }
            Mode::MonteCarlo { seed, .. } => {
                let s = run_seed(seed, i);
                let values = self
                    .params
                    .iter()
                    .enumerate()
                    .map(|(j, p)| p.lo + (p.hi - p.lo) * uniform(s, j))
                    .collect();
                Point {
                    run: i,
                    seed: Some(s),
                    values,
                }
            }
        }
    }

    /// The run of a point.
    pub fn spec(&self, point: &Point) -> RunSpec {
        let mut spec = self.base();
        if let Some(s) = point.seed {
            // The noise and gusts of the run: 31 bits of its seed (an FMI Integer).
            spec.plant_overrides
                .push(("noise_seed".into(), Value::Integer((s >> 33) as i32)));
        }
        for (p, &v) in self.params.iter().zip(&point.values) {
            p.target.apply(&mut spec, v);
        }
        spec
    }

    /// The `runs.csv` header.
    pub fn header(&self) -> String {
        let mut columns = vec!["run".to_string()];
        if matches!(self.mode, Mode::MonteCarlo { .. }) {
            columns.push("seed".into());
        }
        columns.extend(self.params.iter().map(|p| p.name.clone()));
        columns.extend(METRIC_COLUMNS.iter().map(|c| c.to_string()));
        columns.join(",")
    }

    fn row(&self, point: &Point, m: &Metrics, end_time: f64) -> String {
        let mut row = point.run.to_string();
        if let Some(s) = point.seed {
            write!(row, ",{s}").expect("write to a string");
        }
        for v in &point.values {
            write!(row, ",{}", num(*v)).expect("write to a string");
        }
        let a = &m.rms_after_fault;
        let f = &m.rms_filtered_after_fault;
        write!(row, ",{},{}", m.stable, self.success.judge(m)).expect("write to a string");
        for v in [
            a.x, a.y, a.z, a.phi, a.theta, a.psi, f.z, f.phi, f.theta, f.psi,
        ]
        .into_iter()
        .chain(m.fault_estimate_rms.to_array())
        .chain([
            m.max_rotor_speed,
            m.saturation_time,
            m.effort,
            m.chattering,
            m.rho_bar_final,
        ]) {
            write!(row, ",{}", num(v)).expect("write to a string");
        }
        write!(row, ",{},{}", m.envelope_ok, num(end_time)).expect("write to a string");
        row
    }

    /// `sweep.json`: everything that defines the rows (a shard's also names the shard).
    pub fn record(&self, gains: &GainsInfo, fmus: &ClosedLoopFmus, shard: Option<Shard>) -> Record {
        Record {
            format: 1,
            scenario: self.scenario.name().into(),
            controller: self.controller.name().into(),
            params: self.params.iter().map(|p| p.to_string()).collect(),
            mode: self.mode,
            runs: self.total_runs(),
            duration: self.duration,
            step: sim::scenario::STEP,
            success: self.success,
            gains: gains.source.clone(),
            plant_guid: fmus.plant().description().guid.clone(),
            controller_guid: fmus.controller().description().guid.clone(),
            header: self.header(),
            shard,
        }
    }
}

/// `sweep.json`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Record {
    pub format: u32,
    pub scenario: String,
    pub controller: String,
    pub params: Vec<String>,
    pub mode: Mode,
    pub runs: usize,
    pub duration: f64,
    pub step: f64,
    pub success: Success,
    pub gains: String,
    pub plant_guid: String,
    pub controller_guid: String,
    pub header: String,
    pub shard: Option<Shard>,
}

/// Runs the shard's share of the sweep (all of it without a shard) on every core; returns
/// `runs.csv`'s text (header, then rows by run index).
pub fn execute(
    fmus: &ClosedLoopFmus,
    sweep: &Sweep,
    gains: &GainsInfo,
    shard: Option<Shard>,
    progress: bool,
) -> Result<String> {
    let runs: Vec<usize> = (0..sweep.total_runs())
        .filter(|&i| shard.is_none_or(|s| s.contains(i)))
        .collect();
    let bar = if progress {
        ProgressBar::new(runs.len() as u64)
    } else {
        ProgressBar::with_draw_target(Some(runs.len() as u64), ProgressDrawTarget::hidden())
    };
    bar.set_style(
        ProgressStyle::with_template(
            "{elapsed_precise} [{bar:40}] {pos}/{len} runs ({per_sec}, ETA {eta})",
        )
        .expect("a valid template")
        .progress_chars("=> "),
    );
    let rows: Result<Vec<String>> = runs
        .par_iter()
        .map_init(Vec::new, |buffer, &i| {
            let point = sweep.point(i);
            let spec = sweep.spec(&point);
            let trace = fmus
                .run_reusing(&spec, std::mem::take(buffer))
                .with_context(|| {
                    let values: Vec<String> = sweep
                        .params
                        .iter()
                        .zip(&point.values)
                        .map(|(p, v)| format!("{} = {v}", p.name))
                        .collect();
                    format!("run {i} ({})", values.join(", "))
                })?;
            let metrics = score(&trace, &spec, gains);
            let end_time = match &trace.termination {
                sim::Termination::Completed => spec.steps() as f64 * spec.step,
                sim::Termination::NonFinite { t, .. } => *t,
            };
            *buffer = trace.samples;
            bar.inc(1);
            Ok(sweep.row(&point, &metrics, end_time))
        })
        .collect();
    bar.finish_and_clear();
    let mut text = sweep.header();
    text.push('\n');
    for row in rows? {
        text.push_str(&row);
        text.push('\n');
    }
    Ok(text)
}

/// Reads a shard's or a sweep's directory: its `sweep.json` and `runs.csv`.
fn read_part(dir: &Path) -> Result<(Record, String)> {
    let json = dir.join("sweep.json");
    let record: Record = serde_json::from_str(
        &std::fs::read_to_string(&json).with_context(|| format!("reading {}", json.display()))?,
    )
    .with_context(|| format!("{} is not a sweep record", json.display()))?;
    let csv = dir.join("runs.csv");
    let text =
        std::fs::read_to_string(&csv).with_context(|| format!("reading {}", csv.display()))?;
    Ok((record, text))
}

/// Joins shards' outputs into the sweep's: checks they are shards of one sweep and cover it
/// exactly once, then sorts the rows by run index. Returns the record (no shard) and
/// `runs.csv`'s text.
pub fn merge(dirs: &[PathBuf]) -> Result<(Record, String)> {
    if dirs.is_empty() {
        bail!("merge needs the shards' output directories");
    }
    let mut parts = Vec::new();
    for dir in dirs {
        parts.push((dir, read_part(dir)?));
    }
    let (first_dir, (first, _)) = &parts[0];
    let unsharded = |r: &Record| Record {
        shard: None,
        ..r.clone()
    };
    let mut rows: BTreeMap<usize, String> = BTreeMap::new();
    let mut shards_seen = std::collections::BTreeSet::new();
    for (dir, (record, text)) in &parts {
        if unsharded(record) != unsharded(first) {
            bail!(
                "{} is not a shard of the same sweep as {} (their sweep.json differ beyond the shard)",
                dir.display(),
                first_dir.display()
            );
        }
        let shard = record.shard;
        if let Some(s) = shard {
            if first.shard.map(|f| f.n) != Some(s.n) {
                bail!("{}: shard {s} of a different split", dir.display());
            }
            if !shards_seen.insert(s.k) {
                bail!("shard {s} is given twice ({})", dir.display());
            }
        } else if parts.len() > 1 {
            bail!(
                "{} is a whole sweep, not a shard; merge joins shards",
                dir.display()
            );
        }
        let mut lines = text.lines();
        if lines.next() != Some(record.header.as_str()) {
            bail!(
                "{}/runs.csv does not start with the header its sweep.json records",
                dir.display()
            );
        }
        for line in lines {
            let run: usize = line
                .split(',')
                .next()
                .and_then(|r| r.parse().ok())
                .ok_or_else(|| anyhow!("{}/runs.csv: a row without a run index", dir.display()))?;
            if shard.is_some_and(|s| !s.contains(run)) || run >= record.runs {
                bail!(
                    "{}/runs.csv: run {run} does not belong to shard {}",
                    dir.display(),
                    shard.map(|s| s.to_string()).unwrap_or_default()
                );
            }
            if rows.insert(run, line.to_string()).is_some() {
                bail!("run {run} appears twice ({})", dir.display());
            }
        }
    }
    if let Some(s) = first.shard {
        let missing: Vec<String> = (0..s.n)
            .filter(|k| !shards_seen.contains(k))
            .map(|k| format!("{k}/{}", s.n))
            .collect();
        if !missing.is_empty() {
            bail!("missing shards: {}", missing.join(", "));
        }
    }
    if rows.len() != first.runs {
        let missing: Vec<String> = (0..first.runs)
            .filter(|i| !rows.contains_key(i))
            .take(10)
            .map(|i| i.to_string())
            .collect();
        bail!(
            "the shards hold {} of {} runs; missing runs {}{}",
            rows.len(),
            first.runs,
            missing.join(", "),
            if first.runs - rows.len() > 10 {
                ", …"
            } else {
                ""
            }
        );
    }
    let mut text = first.header.clone();
    text.push('\n');
    for row in rows.values() {
        text.push_str(row);
        text.push('\n');
    }
    Ok((unsharded(first), text))
}

/// Success rate and RMS of the runs, overall and per bin of the first parameter.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Summary {
    pub runs: usize,
    pub stable: usize,
    pub successes: usize,
    pub success_rate: f64,
    pub rms_after_z: Spread,
    pub rms_after_phi: Spread,
    /// The parameter the bins are over.
    pub by: String,
    pub bins: Vec<Bin>,
}

/// Median, 90th percentile and maximum (NaN-free values only; a non-finite RMS counts as +∞).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Spread {
    pub median: f64,
    pub p90: f64,
    pub max: f64,
}

#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Bin {
    pub lo: f64,
    pub hi: f64,
    pub runs: usize,
    pub success_rate: f64,
    pub median_rms_after_z: f64,
    pub median_rms_after_phi: f64,
}

/// One row of `runs.csv`, as the summary and the plot need it.
#[derive(Debug, Clone, PartialEq)]
pub struct RunRow {
    pub x: f64,
    pub success: bool,
    pub stable: bool,
    pub rms_z: f64,
    pub rms_phi: f64,
}

fn quantile(sorted: &[f64], q: f64) -> f64 {
    if sorted.is_empty() {
        return f64::NAN;
    }
    let i = ((sorted.len() - 1) as f64 * q).round() as usize;
    sorted[i]
}

fn spread(values: impl Iterator<Item = f64>) -> Spread {
    let mut v: Vec<f64> = values
        .map(|x| if x.is_finite() { x } else { f64::INFINITY })
        .collect();
    v.sort_by(f64::total_cmp);
    Spread {
        median: quantile(&v, 0.5),
        p90: quantile(&v, 0.9),
        max: v.last().copied().unwrap_or(f64::NAN),
    }
}

/// Parses `runs.csv` for the summary: the first parameter and four metrics per run.
pub fn parse_rows(record: &Record, csv: &str) -> Result<Vec<RunRow>> {
    let header: Vec<&str> = record.header.split(',').collect();
    let column = |name: &str| {
        header
            .iter()
            .position(|c| *c == name)
            .ok_or_else(|| anyhow!("runs.csv has no column `{name}`"))
    };
    let first_param = record
        .params
        .first()
        .and_then(|p| p.split('=').next())
        .ok_or_else(|| anyhow!("the sweep has no parameter"))?;
    let (cx, cs, cst, cz, cp) = (
        column(first_param)?,
        column("success")?,
        column("stable")?,
        column("rms_after_z")?,
        column("rms_after_phi")?,
    );
    csv.lines()
        .skip(1)
        .map(|line| {
            let cells: Vec<&str> = line.split(',').collect();
            let f = |c: usize| -> Result<f64> {
                cells
                    .get(c)
                    .and_then(|s| s.parse().ok())
                    .ok_or_else(|| anyhow!("runs.csv: bad row `{line}`"))
            };
            Ok(RunRow {
                x: f(cx)?,
                success: cells.get(cs) == Some(&"true"),
                stable: cells.get(cst) == Some(&"true"),
                rms_z: f(cz)?,
                rms_phi: f(cp)?,
            })
        })
        .collect()
}

/// The summary of a complete sweep.
pub fn summarize(record: &Record, rows: &[RunRow]) -> Summary {
    let n = rows.len();
    let successes = rows.iter().filter(|r| r.success).count();
    let param = record.params.first().cloned().unwrap_or_default();
    let name = param.split('=').next().unwrap_or_default().to_string();
    let range: Vec<f64> = param
        .split('=')
        .nth(1)
        .unwrap_or_default()
        .split(':')
        .filter_map(|s| s.parse().ok())
        .collect();
    // Grid: one bin per grid value; Monte Carlo: ten equal bins over [LO, HI].
    let edges: Vec<(f64, f64)> = match record.mode {
        Mode::Grid => {
            let mut xs: Vec<f64> = rows.iter().map(|r| r.x).collect();
            xs.sort_by(f64::total_cmp);
            xs.dedup();
            xs.into_iter().map(|x| (x, x)).collect()
        }
        Mode::MonteCarlo { .. } => {
            let (lo, hi) = (
                range.first().copied().unwrap_or(0.0),
                range.get(1).copied().unwrap_or(0.0),
            );
            let bins = if hi > lo { 10 } else { 1 };
            (0..bins)
                .map(|b| {
                    (
                        params::grid_value(lo, hi, bins + 1, b),
                        params::grid_value(lo, hi, bins + 1, b + 1),
                    )
                })
                .collect()
        }
    };
    let last = edges.len().saturating_sub(1);
    let bins = edges
        .iter()
        .enumerate()
        .map(|(b, &(lo, hi))| {
            let inside: Vec<&RunRow> = rows
                .iter()
                .filter(|r| match record.mode {
                    Mode::Grid => r.x == lo,
                    Mode::MonteCarlo { .. } => r.x >= lo && (r.x < hi || (b == last && r.x <= hi)),
                })
                .collect();
            let rate = if inside.is_empty() {
                f64::NAN
            } else {
                inside.iter().filter(|r| r.success).count() as f64 / inside.len() as f64
            };
            Bin {
                lo,
                hi,
                runs: inside.len(),
                success_rate: rate,
                median_rms_after_z: spread(inside.iter().map(|r| r.rms_z)).median,
                median_rms_after_phi: spread(inside.iter().map(|r| r.rms_phi)).median,
            }
        })
        .collect();
    Summary {
        runs: n,
        stable: rows.iter().filter(|r| r.stable).count(),
        successes,
        success_rate: if n == 0 {
            f64::NAN
        } else {
            successes as f64 / n as f64
        },
        rms_after_z: spread(rows.iter().map(|r| r.rms_z)),
        rms_after_phi: spread(rows.iter().map(|r| r.rms_phi)),
        by: name,
        bins,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shards_partition_the_runs() {
        let shards: Vec<Shard> = (0..3).map(|k| Shard { k, n: 3 }).collect();
        for i in 0..100 {
            assert_eq!(shards.iter().filter(|s| s.contains(i)).count(), 1);
        }
        assert_eq!("2/3".parse::<Shard>().unwrap(), shards[2]);
        for bad in ["3/3", "1", "a/2", "0/0", "-1/2"] {
            let e = bad.parse::<Shard>().unwrap_err().to_string();
            assert!(e.contains(bad), "{e}");
        }
    }

    #[test]
    fn run_seeds_are_distinct_and_uniforms_stay_in_the_unit_interval() {
        let seeds: std::collections::HashSet<u64> = (0..10_000).map(|i| run_seed(7, i)).collect();
        assert_eq!(seeds.len(), 10_000);
        assert_ne!(run_seed(7, 0), run_seed(8, 0));
        let draws: Vec<f64> = (0..10_000).map(|i| uniform(run_seed(1, i), 0)).collect();
        assert!(draws.iter().all(|&u| (0.0..1.0).contains(&u)));
        let mean = draws.iter().sum::<f64>() / draws.len() as f64;
        assert!((mean - 0.5).abs() < 0.01, "mean {mean}");
    }

    #[test]
    fn quantiles_rank_non_finite_values_last() {
        let s = spread([3.0, f64::NAN, 1.0, 2.0].into_iter());
        assert_eq!(s.median, 3.0);
        assert_eq!(s.max, f64::INFINITY);
    }
}
