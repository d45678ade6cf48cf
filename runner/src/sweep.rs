//! Grid and Monte-Carlo sweeps over scenario parameters, run in parallel (rayon), split into
//! shards that a cluster's scheduler distributes, and merged back.
//!
//! Every run is a pure function of (sweep, run index): grid point i is a mixed-radix index into
//! the parameters' grids (the first parameter varies slowest); Monte-Carlo run i draws each
//! parameter uniformly in [LO, HI] from a SplitMix64 stream seeded by `run_seed(K, i)`, which
//! also seeds the plant's noise and gusts. So `--shard K/N` (the runs with i mod N = K) computes
//! exactly the rows the unsharded sweep computes, and `merge` — rows sorted by run index — gives
//! a byte-identical `runs.csv`.

use std::fmt::Write as _;
use std::fs::File;
use std::io::{BufRead as _, BufReader, BufWriter, Write as _};
use std::path::{Path, PathBuf};

use anyhow::{Context, Result, anyhow, bail};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use sim::{Metrics, Scenario};

use crate::evaluate::{GainsInfo, evaluate_streaming};
use crate::master::ClosedLoopFmus;
use crate::params::{self, Param};
use crate::quantiles::Values;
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
pub use octorotor::splitmix::mix64;

/// The seed of Monte-Carlo run `i` of a sweep seeded with `k`.
pub fn run_seed(k: u64, i: usize) -> u64 {
    mix64(mix64(k) ^ i as u64)
}

/// Draw `j` of a run: uniform in [0, 1) with 53 random bits.
pub fn uniform(seed: u64, j: usize) -> f64 {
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

    /// Run `point`'s row of `runs.csv`.
    pub fn row(&self, point: &Point, m: &Metrics, end_time: f64) -> String {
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
            plant_guid: fmus.plant().token().to_owned(),
            controller_guid: fmus.controller().token().to_owned(),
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

/// Runs per block: a block's rows are computed in parallel, then written in run order before
/// the next block starts, so memory holds one block's rows whatever `--runs` is.
pub const BLOCK: usize = 4096;

/// What a sweep, a shard or a merge wrote.
pub struct Written {
    pub record: Record,
    pub rows: usize,
    /// For a whole sweep (not a shard).
    pub summary: Option<Summary>,
}

/// The runs of a shard (all of them without one): `first`, `first + step`, … below `total`.
pub fn shard_runs(total: usize, shard: Option<Shard>) -> (usize, usize, usize) {
    let (first, step) = shard.map_or((0, 1), |s| (s.k, s.n));
    let count = if first >= total {
        0
    } else {
        (total - first).div_ceil(step)
    };
    (first, step, count)
}

/// Runs the shard's share of the sweep (all of it without a shard) on every core, streaming
/// `runs.csv` into `dir` (header, then rows by run index) as the blocks of runs finish, then
/// writes `sweep.json` and, for a whole sweep, the summary. No sample and no row is kept
/// beyond the block being written; the summary's quantiles are exact ([`crate::quantiles`]).
pub fn execute(
    dir: &Path,
    fmus: &ClosedLoopFmus,
    sweep: &Sweep,
    gains: &GainsInfo,
    shard: Option<Shard>,
    progress: bool,
) -> Result<Written> {
    let record = sweep.record(gains, fmus, shard);
    let (first, step, count) = shard_runs(sweep.total_runs(), shard);
    let bar = if progress {
        ProgressBar::new(count as u64)
    } else {
        ProgressBar::with_draw_target(Some(count as u64), ProgressDrawTarget::hidden())
    };
    bar.set_style(
        ProgressStyle::with_template(
            "{elapsed_precise} [{bar:40}] {pos}/{len} runs ({per_sec}, ETA {eta})",
        )
        .expect("a valid template")
        .progress_chars("=> "),
    );
    let mut csv = RowsFile::create(dir, &record.header)?;
    let mut summary = shard
        .is_none()
        .then(|| SummaryBuilder::new(&record, dir))
        .transpose()?;
    for start in (0..count).step_by(BLOCK) {
        crate::interrupt::check()?;
        let rows: Vec<String> = (start..(start + BLOCK).min(count))
            .into_par_iter()
            .map(|j| {
                let i = first + j * step;
                let point = sweep.point(i);
                let spec = sweep.spec(&point);
                let scored =
                    evaluate_streaming(fmus, &spec, gains, &mut |_| Ok(())).with_context(|| {
                        let values: Vec<String> = sweep
                            .params
                            .iter()
                            .zip(&point.values)
                            .map(|(p, v)| format!("{} = {v}", p.name))
                            .collect();
                        format!("run {i} ({})", values.join(", "))
                    })?;
                bar.inc(1);
                Ok(sweep.row(&point, &scored.metrics, scored.end_time(&spec)))
            })
            .collect::<Result<_>>()?;
        for row in &rows {
            csv.write(row)?;
            if let Some(summary) = &mut summary {
                summary.add_line(row)?;
            }
        }
    }
    bar.finish_and_clear();
    csv.finish()?;
    finish_outputs(dir, record, count, summary)
}

/// Writes `sweep.json` and, with a summary, `summary.json` and its figure.
fn finish_outputs(
    dir: &Path,
    record: Record,
    rows: usize,
    summary: Option<SummaryBuilder>,
) -> Result<Written> {
    crate::output::write_file(
        dir,
        "sweep.json",
        (serde_json::to_string_pretty(&record)? + "\n").as_bytes(),
    )?;
    let summary = match summary {
        None => None,
        Some(builder) => {
            let (summary, plotted, every) = builder.finish()?;
            crate::output::write_file(
                dir,
                "summary.json",
                (serde_json::to_string_pretty(&summary)? + "\n").as_bytes(),
            )?;
            crate::figures::sweep_summary(
                dir,
                &format!("{} × {}", record.scenario, record.controller),
                &summary,
                &plotted,
                every,
                &record.success,
            )?;
            Some(summary)
        }
    };
    Ok(Written {
        record,
        rows,
        summary,
    })
}

/// `runs.csv` being written, row by row.
pub struct RowsFile {
    out: BufWriter<File>,
    path: PathBuf,
}

impl RowsFile {
    pub fn create(dir: &Path, header: &str) -> Result<Self> {
        let path = dir.join("runs.csv");
        let file = File::create(&path).with_context(|| format!("writing {}", path.display()))?;
        let mut rows = RowsFile {
            out: BufWriter::with_capacity(1 << 16, file),
            path,
        };
        rows.write(header)?;
        Ok(rows)
    }

    pub fn write(&mut self, line: &str) -> Result<()> {
        self.out
            .write_all(line.as_bytes())
            .and_then(|()| self.out.write_all(b"\n"))
            .with_context(|| format!("writing {}", self.path.display()))
    }

    pub fn finish(mut self) -> Result<()> {
        self.out
            .flush()
            .with_context(|| format!("writing {}", self.path.display()))
    }
}

/// Reads a shard's or a sweep's `sweep.json`.
fn read_record(dir: &Path) -> Result<Record> {
    let json = dir.join("sweep.json");
    serde_json::from_str(
        &std::fs::read_to_string(&json).with_context(|| format!("reading {}", json.display()))?,
    )
    .with_context(|| format!("{} is not a sweep record", json.display()))
}

/// Shards checked to be one whole sweep, by their records, before any row is read.
pub struct MergePlan {
    record: Record,
    /// The shards' directories, by shard index K.
    shards: Vec<PathBuf>,
}

impl MergePlan {
    /// Checks that the directories are the shards of one sweep, each once, none missing.
    pub fn open(dirs: &[PathBuf]) -> Result<Self> {
        if dirs.is_empty() {
            bail!("merge needs the shards' output directories");
        }
        let records = dirs
            .iter()
            .map(|d| read_record(d))
            .collect::<Result<Vec<_>>>()?;
        let (record, shards) = shard_order(
            dirs,
            &records,
            |r| r.shard,
            |r| Record {
                shard: None,
                ..r.clone()
            },
        )?;
        Ok(MergePlan { record, shards })
    }

    /// Streams the shards' rows into `dir/runs.csv` in run order — run i is the next row of
    /// shard i mod N, so each shard is read once, front to back, and nothing is held but one
    /// line and a small read buffer per shard — checking every run is there exactly once;
    /// then writes `sweep.json` and the summary.
    pub fn write(self, dir: &Path) -> Result<Written> {
        let MergePlan { record, shards } = self;
        let mut summary = SummaryBuilder::new(&record, dir)?;
        merge_rows(&shards, &record.header, record.runs, dir, &mut |line| {
            summary.add_line(line)
        })?;
        let rows = record.runs;
        finish_outputs(dir, record, rows, Some(summary))
    }
}

/// Streams the shards' rows (directories by shard index K) into `dir/runs.csv` in run order —
/// run i is the next row of shard i mod N, so each shard is read once, front to back, and
/// nothing is held but one line and a small read buffer per shard — checking every run is
/// there exactly once and every shard starts with `header`; `each` sees every row. Shared by
/// the octorotor's and a system's sweeps.
pub fn merge_rows(
    shards: &[PathBuf],
    header: &str,
    runs: usize,
    dir: &Path,
    each: &mut dyn FnMut(&str) -> Result<()>,
) -> Result<()> {
    let n = shards.len();
    raise_open_file_limit(n + 64);
    // 64 MB of read buffers in all, 4–64 kB per shard.
    let buffer = ((64 << 20) / n).clamp(4 << 10, 64 << 10);
    let mut readers = shards
        .iter()
        .map(|d| {
            let path = d.join("runs.csv");
            let file = File::open(&path).with_context(|| format!("reading {}", path.display()))?;
            Ok((BufReader::with_capacity(buffer, file), d))
        })
        .collect::<Result<Vec<_>>>()?;
    let mut line = String::new();
    let mut header_ok = Vec::with_capacity(n);
    for (reader, d) in &mut readers {
        header_ok.push(next_line(reader, d, &mut line)? && line == header);
    }
    if let Some(k) = header_ok.iter().position(|ok| !ok) {
        bail!(
            "{}/runs.csv does not start with the header its sweep.json records",
            shards[k].display()
        );
    }
    let mut csv = RowsFile::create(dir, header)?;
    for i in 0..runs {
        if i % BLOCK == 0 {
            crate::interrupt::check()?;
        }
        let (reader, d) = &mut readers[i % n];
        let shard = format!("{}/{n}", i % n);
        if !next_line(reader, d, &mut line)? {
            bail!(
                "{}/runs.csv (shard {shard}) ends before run {i}: the shards hold fewer than the sweep's {} runs",
                d.display(),
                runs
            );
        }
        let run: usize = line
            .split(',')
            .next()
            .and_then(|r| r.parse().ok())
            .ok_or_else(|| anyhow!("{}/runs.csv: a row without a run index", d.display()))?;
        if run != i {
            bail!(
                "{}/runs.csv: run {run} where shard {shard} holds run {i} next (a shard holds the runs i with i mod N = K, once each, in order)",
                d.display()
            );
        }
        csv.write(&line)?;
        each(&line)?;
    }
    for (reader, d) in &mut readers {
        if next_line(reader, d, &mut line)? {
            bail!(
                "{}/runs.csv: rows beyond the sweep's {} runs (`{line}`)",
                d.display(),
                runs
            );
        }
    }
    csv.finish()
}

/// Checks that `dirs` (with their `records`) are the shards of one sweep, each once, none
/// missing — records equal once unsharded — and returns the unsharded record and the
/// directories by shard index K. Shared by the octorotor's and a system's sweeps.
pub fn shard_order<R: Clone + PartialEq>(
    dirs: &[PathBuf],
    records: &[R],
    shard_of: impl Fn(&R) -> Option<Shard>,
    unsharded: impl Fn(&R) -> R,
) -> Result<(R, Vec<PathBuf>)> {
    if dirs.is_empty() {
        bail!("merge needs the shards' output directories");
    }
    let first = &records[0];
    let n = shard_of(first).map_or(1, |s| s.n);
    let mut shards: Vec<Option<PathBuf>> = vec![None; n];
    for (dir, record) in dirs.iter().zip(records) {
        if unsharded(record) != unsharded(first) {
            bail!(
                "{} is not a shard of the same sweep as {} (their sweep.json differ beyond the shard)",
                dir.display(),
                dirs[0].display()
            );
        }
        let k = match shard_of(record) {
            Some(s) => {
                if shard_of(first).map(|f| f.n) != Some(s.n) {
                    bail!("{}: shard {s} of a different split", dir.display());
                }
                if shards[s.k].is_some() {
                    bail!("shard {s} is given twice ({})", dir.display());
                }
                s.k
            }
            None if dirs.len() > 1 => bail!(
                "{} is a whole sweep, not a shard; merge joins shards",
                dir.display()
            ),
            None => 0,
        };
        shards[k] = Some(dir.clone());
    }
    let missing: Vec<String> = (0..n)
        .filter(|&k| shards[k].is_none())
        .map(|k| format!("{k}/{n}"))
        .collect();
    if !missing.is_empty() {
        bail!("missing shards: {}", missing.join(", "));
    }
    Ok((unsharded(first), shards.into_iter().flatten().collect()))
}

/// The next line of a shard's `runs.csv` into `line`, without its line end (as `str::lines`);
/// false at the end of the file.
fn next_line(reader: &mut BufReader<File>, d: &Path, line: &mut String) -> Result<bool> {
    line.clear();
    let read = reader
        .read_line(line)
        .with_context(|| format!("reading {}/runs.csv", d.display()))?;
    if line.ends_with('\n') {
        line.pop();
        if line.ends_with('\r') {
            line.pop();
        }
    }
    Ok(read > 0)
}

/// A merge of N shards holds N files open at once: lift the soft limit towards the hard one
/// (best effort; opening then fails with the system's message if it is still too low).
fn raise_open_file_limit(wanted: usize) {
    #[cfg(unix)]
    // SAFETY: getrlimit/setrlimit on a valid struct.
    unsafe {
        let mut limit: libc::rlimit = std::mem::zeroed();
        if libc::getrlimit(libc::RLIMIT_NOFILE, &mut limit) == 0
            && (limit.rlim_cur as usize) < wanted
        {
            limit.rlim_cur = (wanted as libc::rlim_t).min(limit.rlim_max);
            libc::setrlimit(libc::RLIMIT_NOFILE, &limit);
        }
    }
    #[cfg(not(unix))]
    let _ = wanted;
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

/// Where the summary's cells are in a row of `runs.csv`.
struct RowColumns {
    run: usize,
    x: usize,
    success: usize,
    stable: usize,
    rms_z: usize,
    rms_phi: usize,
}

impl RowColumns {
    fn new(record: &Record) -> Result<Self> {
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
        Ok(RowColumns {
            run: column("run")?,
            x: column(first_param)?,
            success: column("success")?,
            stable: column("stable")?,
            rms_z: column("rms_after_z")?,
            rms_phi: column("rms_after_phi")?,
        })
    }

    /// The run index and what the summary needs of one row.
    fn parse(&self, line: &str) -> Result<(usize, RunRow)> {
        let cells: Vec<&str> = line.split(',').collect();
        let bad = || anyhow!("runs.csv: bad row `{line}`");
        let f =
            |c: usize| -> Result<f64> { cells.get(c).and_then(|s| s.parse().ok()).ok_or_else(bad) };
        let run = cells
            .get(self.run)
            .and_then(|s| s.parse().ok())
            .ok_or_else(bad)?;
        Ok((
            run,
            RunRow {
                x: f(self.x)?,
                success: cells.get(self.success) == Some(&"true"),
                stable: cells.get(self.stable) == Some(&"true"),
                rms_z: f(self.rms_z)?,
                rms_phi: f(self.rms_phi)?,
            },
        ))
    }
}

/// Parses `runs.csv` for the summary: the first parameter and four metrics per run.
pub fn parse_rows(record: &Record, csv: &str) -> Result<Vec<RunRow>> {
    let columns = RowColumns::new(record)?;
    csv.lines()
        .skip(1)
        .map(|line| columns.parse(line).map(|(_, row)| row))
        .collect()
}

/// The summary's first parameter: its name and the bins' edges of a Monte-Carlo sweep (ten
/// equal bins over [LO, HI]; grids have one bin per value instead).
fn first_parameter(record: &Record) -> (String, Vec<(f64, f64)>) {
    let param = record.params.first().cloned().unwrap_or_default();
    let name = param.split('=').next().unwrap_or_default().to_string();
    let range: Vec<f64> = param
        .split('=')
        .nth(1)
        .unwrap_or_default()
        .split(':')
        .filter_map(|s| s.parse().ok())
        .collect();
    let (lo, hi) = (
        range.first().copied().unwrap_or(0.0),
        range.get(1).copied().unwrap_or(0.0),
    );
    let bins = if hi > lo { 10 } else { 1 };
    let edges = (0..bins)
        .map(|b| {
            (
                params::grid_value(lo, hi, bins + 1, b),
                params::grid_value(lo, hi, bins + 1, b + 1),
            )
        })
        .collect();
    (name, edges)
}

/// Whether Monte-Carlo bin `b` of `bins` over [lo, hi) holds x (the last bin includes hi).
fn in_bin(x: f64, (lo, hi): (f64, f64), b: usize, bins: usize) -> bool {
    x >= lo && (x < hi || (b + 1 == bins && x <= hi))
}

/// A non-finite RMS counts as +∞ in the quantiles.
fn ranked(x: f64) -> f64 {
    if x.is_finite() { x } else { f64::INFINITY }
}

/// Median, 90th percentile and maximum of `values`, exactly as [`spread`] of the same numbers.
fn spread_of(values: &mut Values) -> Result<Spread> {
    let n = values.len();
    if n == 0 {
        return Ok(Spread {
            median: f64::NAN,
            p90: f64::NAN,
            max: f64::NAN,
        });
    }
    let rank = |q: f64| ((n - 1) as f64 * q).round() as usize;
    let v = values.select(&[rank(0.5), rank(0.9), n - 1])?;
    Ok(Spread {
        median: v[0],
        p90: v[1],
        max: v[2],
    })
}

/// One bin being gathered.
struct BinValues {
    lo: f64,
    hi: f64,
    runs: usize,
    successes: usize,
    z: Values,
    phi: Values,
}

impl BinValues {
    fn new(lo: f64, hi: f64, dir: &Path, limit: usize) -> Self {
        BinValues {
            lo,
            hi,
            runs: 0,
            successes: 0,
            z: Values::with_limit(dir, limit),
            phi: Values::with_limit(dir, limit),
        }
    }

    fn add(&mut self, r: &RunRow) -> Result<()> {
        self.runs += 1;
        self.successes += usize::from(r.success);
        self.z.push(ranked(r.rms_z))?;
        self.phi.push(ranked(r.rms_phi))
    }

    fn finish(mut self) -> Result<Bin> {
        Ok(Bin {
            lo: self.lo,
            hi: self.hi,
            runs: self.runs,
            success_rate: if self.runs == 0 {
                f64::NAN
            } else {
                self.successes as f64 / self.runs as f64
            },
            median_rms_after_z: spread_of(&mut self.z)?.median,
            median_rms_after_phi: spread_of(&mut self.phi)?.median,
        })
    }
}

/// Points the summary figure shows per sweep at most; larger sweeps show every k-th run.
pub const PLOTTED_RUNS: usize = 20_000;

/// The summary of a sweep gathered row by row, in run order, in bounded memory: counts, and
/// the values of the quantiles (kept exactly, spilled to a temporary file beyond
/// [`crate::quantiles::MEMORY_LIMIT`]). The same figures as [`summarize`] of all the rows.
/// A grid's bins (one per value of its first parameter, which varies slowest) arrive one
/// after the other, so only the current one is open.
pub struct SummaryBuilder {
    columns: RowColumns,
    grid: bool,
    name: String,
    runs: usize,
    successes: usize,
    stable: usize,
    z: Values,
    phi: Values,
    /// Monte Carlo: every bin; grid: the current one.
    open: Vec<BinValues>,
    closed: Vec<Bin>,
    plot_every: usize,
    plotted: Vec<RunRow>,
    dir: PathBuf,
    limit: usize,
}

impl SummaryBuilder {
    /// Temporary files (if any) go into `dir`, unnamed.
    pub fn new(record: &Record, dir: &Path) -> Result<Self> {
        Self::with_memory_limit(record, dir, crate::quantiles::MEMORY_LIMIT)
    }

    /// With at most `limit` values of each quantile in memory (the tests force the spill).
    pub fn with_memory_limit(record: &Record, dir: &Path, limit: usize) -> Result<Self> {
        let (name, edges) = first_parameter(record);
        let grid = matches!(record.mode, Mode::Grid);
        Ok(SummaryBuilder {
            columns: RowColumns::new(record)?,
            grid,
            name,
            runs: 0,
            successes: 0,
            stable: 0,
            z: Values::with_limit(dir, limit),
            phi: Values::with_limit(dir, limit),
            open: if grid {
                Vec::new()
            } else {
                edges
                    .iter()
                    .map(|&(lo, hi)| BinValues::new(lo, hi, dir, limit))
                    .collect()
            },
            closed: Vec::new(),
            plot_every: record.runs.div_ceil(PLOTTED_RUNS).max(1),
            plotted: Vec::new(),
            dir: dir.to_path_buf(),
            limit,
        })
    }

    /// The next row of `runs.csv`.
    pub fn add_line(&mut self, line: &str) -> Result<()> {
        let (run, row) = self.columns.parse(line)?;
        self.add(run, row)
    }

    pub fn add(&mut self, run: usize, r: RunRow) -> Result<()> {
        self.runs += 1;
        self.successes += usize::from(r.success);
        self.stable += usize::from(r.stable);
        self.z.push(ranked(r.rms_z))?;
        self.phi.push(ranked(r.rms_phi))?;
        if self.grid {
            // A bin per distinct value (==, as summarize's dedup), its lo the value that sorts
            // first among equals (-0.0 before 0.0).
            if self.open.first().is_none_or(|b| b.lo != r.x) {
                if let Some(done) = self.open.pop() {
                    self.closed.push(done.finish()?);
                }
                self.open
                    .push(BinValues::new(r.x, r.x, &self.dir, self.limit));
            }
            let bin = &mut self.open[0];
            if r.x.total_cmp(&bin.lo).is_lt() {
                (bin.lo, bin.hi) = (r.x, r.x);
            }
            bin.add(&r)?;
        } else {
            let bins = self.open.len();
            for (b, bin) in self.open.iter_mut().enumerate() {
                if in_bin(r.x, (bin.lo, bin.hi), b, bins) {
                    bin.add(&r)?;
                }
            }
        }
        if run.is_multiple_of(self.plot_every) {
            self.plotted.push(r);
        }
        Ok(())
    }

    /// The summary, the rows the figure shows, and which share of the runs they are (1 in k).
    pub fn finish(mut self) -> Result<(Summary, Vec<RunRow>, usize)> {
        for bin in self.open.drain(..) {
            self.closed.push(bin.finish()?);
        }
        let mut bins = self.closed;
        if self.grid {
            bins.sort_by(|a, b| a.lo.total_cmp(&b.lo));
            if let Some(w) = bins.windows(2).find(|w| w[0].lo == w[1].lo) {
                bail!(
                    "runs.csv: the rows with {} = {} are not one after the other, as a grid's are",
                    self.name,
                    w[0].lo
                );
            }
        }
        let n = self.runs;
        let summary = Summary {
            runs: n,
            stable: self.stable,
            successes: self.successes,
            success_rate: if n == 0 {
                f64::NAN
            } else {
                self.successes as f64 / n as f64
            },
            rms_after_z: spread_of(&mut self.z)?,
            rms_after_phi: spread_of(&mut self.phi)?,
            by: self.name,
            bins,
        };
        Ok((summary, self.plotted, self.plot_every))
    }
}

/// The summary of a complete sweep from all its rows in memory: the kept reference for
/// [`SummaryBuilder`] (tests).
pub fn summarize(record: &Record, rows: &[RunRow]) -> Summary {
    let n = rows.len();
    let successes = rows.iter().filter(|r| r.success).count();
    let (name, monte_carlo_edges) = first_parameter(record);
    // Grid: one bin per grid value; Monte Carlo: ten equal bins over [LO, HI].
    let edges: Vec<(f64, f64)> = match record.mode {
        Mode::Grid => {
            let mut xs: Vec<f64> = rows.iter().map(|r| r.x).collect();
            xs.sort_by(f64::total_cmp);
            xs.dedup();
            xs.into_iter().map(|x| (x, x)).collect()
        }
        Mode::MonteCarlo { .. } => monte_carlo_edges,
    };
    let bins = edges
        .iter()
        .enumerate()
        .map(|(b, &(lo, hi))| {
            let inside: Vec<&RunRow> = rows
                .iter()
                .filter(|r| match record.mode {
                    Mode::Grid => r.x == lo,
                    Mode::MonteCarlo { .. } => in_bin(r.x, (lo, hi), b, edges.len()),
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

    fn record(mode: Mode, param: &str, runs: usize) -> Record {
        Record {
            format: 1,
            scenario: "actuator".into(),
            controller: "proposed".into(),
            params: vec![param.into()],
            mode,
            runs,
            duration: 1.0,
            step: 1e-3,
            success: Success {
                max_rms_z: 0.1,
                max_rms_angle: 0.05,
            },
            gains: String::new(),
            plant_guid: String::new(),
            controller_guid: String::new(),
            header: format!(
                "run,{},{}",
                param.split('=').next().unwrap(),
                METRIC_COLUMNS.join(",")
            ),
            shard: None,
        }
    }

    /// The streamed summary — values spilled to a file after 5 per quantile — equals the kept
    /// reference over all rows in memory, for Monte-Carlo bins and for grid bins, with NaN,
    /// infinite, signed-zero and repeated RMS values.
    #[test]
    fn the_streamed_summary_equals_the_buffered_one_when_spilled() {
        let dir = tempfile::tempdir().unwrap();
        let mut state = 3u64;
        let mut next = move || {
            state = mix64(state);
            state
        };
        for (mode, param, n) in [
            (
                Mode::MonteCarlo { runs: 0, seed: 1 },
                "loe[2]=0.2:0.9",
                997usize,
            ),
            (Mode::MonteCarlo { runs: 0, seed: 1 }, "loe[2]=0.5:0.5", 40),
            (Mode::Grid, "loe[1]=1:0:11", 11 * 23),
            (Mode::Grid, "fault_scale=-0:1:2", 2 * 9),
        ] {
            let record = record(mode, param, n);
            let grid_n = if param.starts_with("loe[1]") { 11 } else { 2 };
            let rows: Vec<RunRow> = (0..n)
                .map(|i| {
                    let u = (next() >> 11) as f64 / (1u64 << 53) as f64;
                    let rms = |r: u64| match r % 6 {
                        0 => f64::NAN,
                        1 => f64::INFINITY,
                        2 => 0.0,
                        3 => 0.25,
                        _ => (r >> 11) as f64 / (1u64 << 53) as f64,
                    };
                    RunRow {
                        x: match mode {
                            Mode::Grid if grid_n == 2 => [-0.0, 1.0][i * grid_n / n],
                            Mode::Grid => params::grid_value(1.0, 0.0, 11, i * grid_n / n),
                            Mode::MonteCarlo { .. } => 0.2 + 0.7 * u,
                        },
                        success: next() % 3 == 0,
                        stable: next() % 4 != 0,
                        rms_z: rms(next()),
                        rms_phi: rms(next()),
                    }
                })
                .collect();
            let mut builder = SummaryBuilder::with_memory_limit(&record, dir.path(), 5).unwrap();
            for (i, r) in rows.iter().enumerate() {
                builder.add(i, r.clone()).unwrap();
            }
            let (streamed, plotted, every) = builder.finish().unwrap();
            let buffered = summarize(&record, &rows);
            assert_eq!(format!("{streamed:?}"), format!("{buffered:?}"), "{param}");
            assert_eq!(
                serde_json::to_string_pretty(&streamed).unwrap(),
                serde_json::to_string_pretty(&buffered).unwrap()
            );
            // Every row is plotted (`{:?}`: the NaN RMS values compare as text).
            assert_eq!(every, 1);
            assert_eq!(format!("{plotted:?}"), format!("{rows:?}"));
        }
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 0);
    }

    #[test]
    fn a_large_sweep_plots_every_kth_run() {
        let dir = tempfile::tempdir().unwrap();
        let runs = 3 * PLOTTED_RUNS + 1;
        let record = record(Mode::MonteCarlo { runs, seed: 1 }, "loe[2]=0.2:0.9", runs);
        let mut builder = SummaryBuilder::new(&record, dir.path()).unwrap();
        for i in 0..runs {
            let row = RunRow {
                x: 0.5,
                success: true,
                stable: true,
                rms_z: i as f64,
                rms_phi: 0.0,
            };
            builder.add(i, row).unwrap();
        }
        let (summary, plotted, every) = builder.finish().unwrap();
        assert_eq!(every, 4);
        assert_eq!(plotted.len(), runs.div_ceil(4));
        assert_eq!(summary.runs, runs);
        // Exact quantiles over every run, not over the plotted ones.
        assert_eq!(summary.rms_after_z.median, 30_000.0);
        assert_eq!(summary.rms_after_z.max, (runs - 1) as f64);
    }

    #[test]
    fn quantiles_rank_non_finite_values_last() {
        let s = spread([3.0, f64::NAN, 1.0, 2.0].into_iter());
        assert_eq!(s.median, 3.0);
        assert_eq!(s.max, f64::INFINITY);
    }
}
