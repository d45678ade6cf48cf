//! `octoftc sweep --system FILE --gains GAINS`: grid and Monte-Carlo sweeps over the generated
//! FMUs' own parameters (`fa.u`, `fs.theta_m.freq`, `x0.theta_l`, `ftc.gamma_scale`, …), split
//! into shards with `--shard K/N` and joined by `octoftc merge`, as the octorotor's sweeps are
//! (crate::sweep: the same run seeds and draws, the same shard order and merge checks), so the
//! Slurm scripts of docs/cluster.md run a system's sweep unchanged.
//!
//! Every run is a pure function of (sweep, run index): a grid point is a mixed-radix index into
//! the parameters' grids (the first varies slowest); Monte-Carlo run i draws each parameter
//! uniformly in [LO, HI] from `sweep::run_seed(seed, i)`, which also seeds the plant's
//! measurement noise (`noise_seed`). `runs.csv` has one row per run: its index (and seed), the
//! parameter values, the verdict and, per state, the tracking RMS after the first fault and,
//! per fault channel, the settled estimation RMS (onset + 3 s) — metrics.json's numbers.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use anyhow::{Context, Result, anyhow, bail};
use fmi_import::{Value, VarType};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::sweep::{self, Mode, RowsFile, Shard};
use crate::system_report::{Accumulator, SystemMetrics};
use crate::system_run::{Side, SystemFmus, SystemRun, fly};

/// One swept parameter of a system's FMUs.
#[derive(Debug, Clone, PartialEq)]
pub struct SystemParam {
    /// As the user wrote it: the CSV column.
    pub name: String,
    pub side: Side,
    /// The FMU's variable name.
    pub variable: String,
    pub integer: bool,
    pub lo: f64,
    pub hi: f64,
    /// Grid points (None for Monte Carlo).
    pub n: Option<usize>,
}

impl std::fmt::Display for SystemParam {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self.n {
            Some(n) => write!(f, "{}={:?}:{:?}:{n}", self.name, self.lo, self.hi),
            None => write!(f, "{}={:?}:{:?}", self.name, self.lo, self.hi),
        }
    }
}

/// Parameters a system sweep may not set: the run chooses them.
const RESERVED: [&str; 2] = ["controller", "noise_seed"];

/// Parses `NAME=LO:HI[:N]` and checks NAME and the range against the FMUs' descriptions.
pub fn parse_param(spec: &str, fmus: &SystemFmus) -> Result<SystemParam> {
    let what = format!("--param `{spec}`");
    let (name, lo, hi, n) = crate::params::parse_range(spec)?;
    let (side, variable, info) = fmus.resolve_name(name, &what)?;
    if RESERVED.contains(&variable.as_str()) {
        bail!(
            "{what}: `{variable}` is chosen by the sweep itself (--controller; noise_seed from --seed)"
        );
    }
    let integer = match info.var_type {
        VarType::Real => false,
        VarType::Integer => true,
        other => bail!(
            "{what}: `{variable}` is a {other} parameter; only Real and Integer ones can be swept"
        ),
    };
    if info.min.is_some_and(|m| lo < m) || info.max.is_some_and(|m| hi > m) {
        bail!(
            "{what}: [{lo}, {hi}] is outside `{variable}`'s range [{}, {}]",
            info.min.map_or("-inf".into(), |m| m.to_string()),
            info.max.map_or("inf".into(), |m| m.to_string())
        );
    }
    Ok(SystemParam {
        name: name.to_string(),
        side,
        variable,
        integer,
        lo,
        hi,
        n,
    })
}

/// A whole sweep of a system.
#[derive(Debug, Clone)]
pub struct SystemSweep {
    /// The run every point starts from: the duration, the step, `--set` and the controller.
    pub base: SystemRun,
    pub controller: String,
    pub params: Vec<SystemParam>,
    pub mode: Mode,
}

/// One run of a sweep: its index, its seed (Monte Carlo) and its parameter values.
#[derive(Debug, Clone, PartialEq)]
pub struct Point {
    pub run: usize,
    pub seed: Option<u64>,
    pub values: Vec<f64>,
}

impl SystemSweep {
    /// Checks what the FMUs cannot: the parameters against the mode.
    pub fn validate(&self) -> Result<()> {
        if self.params.is_empty() {
            bail!(
                "a sweep needs at least one --param NAME=LO:HI:N (grid) or NAME=LO:HI with --runs"
            );
        }
        let mut seen = std::collections::HashSet::new();
        for p in &self.params {
            if !seen.insert((p.side, p.variable.as_str())) {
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
        }
        if self.total_runs() == 0 {
            bail!("the sweep has no runs (--runs 0)");
        }
        Ok(())
    }

    pub fn total_runs(&self) -> usize {
        match self.mode {
            Mode::Grid => self.params.iter().map(|p| p.n.unwrap_or(1)).product(),
            Mode::MonteCarlo { runs, .. } => runs,
        }
    }

    /// Run `i`'s parameter values (an Integer parameter's rounded to the nearest integer).
    pub fn point(&self, i: usize) -> Point {
        let round = |p: &SystemParam, v: f64| if p.integer { v.round() } else { v };
        match self.mode {
            Mode::Grid => {
                let mut rest = i;
                let mut values = vec![0.0; self.params.len()];
                for (j, p) in self.params.iter().enumerate().rev() {
                    let n = p.n.unwrap_or(1);
                    values[j] = round(p, crate::params::grid_value(p.lo, p.hi, n, rest % n));
                    rest /= n;
                }
                Point {
                    run: i,
                    seed: None,
                    values,
                }
            }
            Mode::MonteCarlo { seed, .. } => {
                let s = sweep::run_seed(seed, i);
                let values = self
                    .params
                    .iter()
                    .enumerate()
                    .map(|(j, p)| round(p, p.lo + (p.hi - p.lo) * sweep::uniform(s, j)))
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
    pub fn spec(&self, point: &Point) -> SystemRun {
        let mut run = self.base.clone();
        if let Some(s) = point.seed {
            // The run's measurement noise: 31 bits of its seed (an FMI Integer), as the
            // octorotor's sweeps do.
            run.set(
                Side::Plant,
                "noise_seed".into(),
                Value::Integer((s >> 33) as i32),
            );
        }
        for (p, &v) in self.params.iter().zip(&point.values) {
            let value = if p.integer {
                Value::Integer(v as i32)
            } else {
                Value::Real(v)
            };
            run.set(p.side, p.variable.clone(), value);
        }
        run
    }

    /// The `runs.csv` header.
    pub fn header(&self, fmus: &SystemFmus) -> String {
        let sys = &fmus.system;
        let mut columns = vec!["run".to_string()];
        if matches!(self.mode, Mode::MonteCarlo { .. }) {
            columns.push("seed".into());
        }
        columns.extend(self.params.iter().map(|p| p.name.clone()));
        columns.extend(
            ["completed", "stable", "setpoint_held", "final_error"]
                .iter()
                .map(|c| c.to_string()),
        );
        columns.extend(sys.states.iter().map(|s| format!("rms_after.{s}")));
        columns.extend(
            sys.actuator_channels
                .iter()
                .map(|c| format!("fe_settled.fa.{c}")),
        );
        columns.extend(
            sys.faulty
                .names
                .iter()
                .map(|c| format!("fe_settled.fs.{c}")),
        );
        columns.join(",")
    }

    /// Run `point`'s row of `runs.csv`: empty cells where a metric has no value (no fault on
    /// that channel, a run that stopped before the window).
    pub fn row(&self, point: &Point, m: &SystemMetrics) -> String {
        let cell = |v: Option<f64>| v.map(|v| format!("{v:?}")).unwrap_or_default();
        let mut row = point.run.to_string();
        if let Some(s) = point.seed {
            write!(row, ",{s}").expect("write to a string");
        }
        for v in &point.values {
            write!(row, ",{v:?}").expect("write to a string");
        }
        let v = &m.verdict;
        write!(
            row,
            ",{},{},{},{}",
            v.completed,
            v.stable,
            v.setpoint_held,
            cell(v.final_error)
        )
        .expect("write to a string");
        for t in &m.tracking_rms {
            write!(row, ",{}", cell(t.after_faults)).expect("write to a string");
        }
        for f in &m.fault_estimation_rms {
            write!(row, ",{}", cell(f.settled)).expect("write to a string");
        }
        row
    }

    /// `sweep.json`.
    pub fn record(
        &self,
        fmus: &SystemFmus,
        files: (&Path, &Path),
        shard: Option<Shard>,
    ) -> SystemRecord {
        SystemRecord {
            format: 1,
            kind: SYSTEM_KIND.into(),
            system: fmus.system.name.clone(),
            system_hash: fmus.system.hash.clone(),
            system_file: files.0.display().to_string(),
            gains_file: files.1.display().to_string(),
            plant_guid: fmus.plant.token().to_owned(),
            controller_guid: fmus.ftc.token().to_owned(),
            controller: self.controller.clone(),
            params: self.params.iter().map(|p| p.to_string()).collect(),
            set: self
                .base
                .plant
                .iter()
                .map(|(n, v)| format!("plant.{n}={v}"))
                .chain(self.base.ftc.iter().map(|(n, v)| format!("ftc.{n}={v}")))
                .collect(),
            mode: self.mode,
            runs: self.total_runs(),
            duration: self.base.duration,
            step: self.base.step,
            header: self.header(fmus),
            shard,
        }
    }
}

/// `sweep.json`'s `kind` for a system's sweep (the octorotor's has none).
pub const SYSTEM_KIND: &str = "system";

/// A system sweep's `sweep.json`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SystemRecord {
    pub format: u32,
    pub kind: String,
    pub system: String,
    pub system_hash: String,
    pub system_file: String,
    pub gains_file: String,
    /// The generated FMUs' GUIDs: equal where the system and the gains are.
    pub plant_guid: String,
    pub controller_guid: String,
    pub controller: String,
    pub params: Vec<String>,
    /// The fixed parameters of every run (`--set` and the controller).
    pub set: Vec<String>,
    pub mode: Mode,
    pub runs: usize,
    pub duration: f64,
    pub step: f64,
    pub header: String,
    pub shard: Option<Shard>,
}

impl SystemRecord {
    /// What two shards of one sweep share: all but the shard and where the files were.
    fn unsharded(&self) -> Self {
        SystemRecord {
            shard: None,
            system_file: String::new(),
            gains_file: String::new(),
            ..self.clone()
        }
    }
}

/// Whether `dir/sweep.json` is a system sweep's.
pub fn is_system_sweep(dir: &Path) -> bool {
    std::fs::read_to_string(dir.join("sweep.json"))
        .ok()
        .and_then(|t| serde_json::from_str::<serde_json::Value>(&t).ok())
        .is_some_and(|v| v.get("kind").and_then(|k| k.as_str()) == Some(SYSTEM_KIND))
}

fn read_record(dir: &Path) -> Result<SystemRecord> {
    let json = dir.join("sweep.json");
    serde_json::from_str(
        &std::fs::read_to_string(&json).with_context(|| format!("reading {}", json.display()))?,
    )
    .with_context(|| format!("{} is not a system sweep's record", json.display()))
}

/// What a system sweep, a shard or a merge found, for `summary.json` and the console.
#[derive(Debug, Clone, Default, PartialEq, Serialize)]
pub struct SystemSummary {
    pub runs: usize,
    pub completed: usize,
    pub stable: usize,
    pub setpoint_held: usize,
    /// Per `fe_settled.*` and `rms_after.*` column: the largest value over the runs.
    pub worst: Vec<(String, f64)>,
}

impl SystemSummary {
    fn new(header: &str) -> Self {
        let worst = header
            .split(',')
            .filter(|c| c.starts_with("fe_settled.") || c.starts_with("rms_after."))
            .map(|c| (c.to_string(), 0.0))
            .collect();
        SystemSummary {
            worst,
            ..Default::default()
        }
    }

    /// Adds one `runs.csv` row of `header`.
    fn add(&mut self, header: &str, line: &str) -> Result<()> {
        self.runs += 1;
        let mut worst = self.worst.iter_mut();
        for (column, cell) in header.split(',').zip(line.split(',')) {
            let flag = || -> Result<bool> {
                cell.parse::<bool>()
                    .map_err(|_| anyhow!("runs.csv: `{cell}` in column {column} is not true/false"))
            };
            match column {
                "completed" => self.completed += flag()? as usize,
                "stable" => self.stable += flag()? as usize,
                "setpoint_held" => self.setpoint_held += flag()? as usize,
                c if c.starts_with("fe_settled.") || c.starts_with("rms_after.") => {
                    let slot = worst.next().expect("one slot per metric column");
                    if !cell.is_empty() {
                        let v: f64 = cell.parse().map_err(|_| {
                            anyhow!("runs.csv: `{cell}` in column {column} is not a number")
                        })?;
                        // NaN (a diverged run) is the worst.
                        if v.is_nan() || v > slot.1 {
                            slot.1 = v;
                        }
                    }
                }
                _ => {}
            }
        }
        Ok(())
    }
}

/// What a system sweep, shard or merge wrote.
#[derive(Debug)]
pub struct SystemWritten {
    pub record: SystemRecord,
    pub rows: usize,
    pub summary: Option<SystemSummary>,
}

/// Runs the shard's share of the sweep (all of it without a shard) on every core, streaming
/// `runs.csv` into `dir` in run order, block by block; then `sweep.json` and, for a whole
/// sweep, `summary.json`.
pub fn execute(
    dir: &Path,
    fmus: &SystemFmus,
    sweep: &SystemSweep,
    files: (&Path, &Path),
    shard: Option<Shard>,
) -> Result<SystemWritten> {
    let record = sweep.record(fmus, files, shard);
    let (first, step, count) = sweep::shard_runs(sweep.total_runs(), shard);
    let mut csv = RowsFile::create(dir, &record.header)?;
    let mut summary = shard.is_none().then(|| SystemSummary::new(&record.header));
    for start in (0..count).step_by(sweep::BLOCK) {
        crate::interrupt::check()?;
        let rows: Vec<String> = (start..(start + sweep::BLOCK).min(count))
            .into_par_iter()
            .map(|j| {
                let i = first + j * step;
                let point = sweep.point(i);
                let metrics = fly_point(fmus, sweep, &point).with_context(|| {
                    let values: Vec<String> = sweep
                        .params
                        .iter()
                        .zip(&point.values)
                        .map(|(p, v)| format!("{} = {v}", p.name))
                        .collect();
                    format!("run {i} ({})", values.join(", "))
                })?;
                Ok(sweep.row(&point, &metrics))
            })
            .collect::<Result<_>>()?;
        for row in &rows {
            csv.write(row)?;
            if let Some(s) = &mut summary {
                s.add(&record.header, row)?;
            }
        }
    }
    csv.finish()?;
    finish_outputs(dir, record, count, summary)
}

/// One run's metrics.
fn fly_point(fmus: &SystemFmus, sweep: &SystemSweep, point: &Point) -> Result<SystemMetrics> {
    let run = sweep.spec(point);
    let steps = run.steps();
    let mut metrics: Option<Accumulator> = None;
    let flight = fly(fmus, &run, &mut |setup, s| {
        metrics
            .get_or_insert_with(|| Accumulator::new(&fmus.system, run.duration, steps, setup))
            .push(s, setup);
        Ok(())
    })?;
    let metrics = metrics
        .unwrap_or_else(|| Accumulator::new(&fmus.system, run.duration, steps, &flight.setup));
    Ok(metrics.finish(
        &fmus.system,
        &flight.setup,
        &flight,
        steps,
        run.step,
        &sweep.controller,
        (String::new(), String::new(), ""),
        Vec::new(),
    ))
}

fn finish_outputs(
    dir: &Path,
    record: SystemRecord,
    rows: usize,
    summary: Option<SystemSummary>,
) -> Result<SystemWritten> {
    crate::output::write_file(
        dir,
        "sweep.json",
        (serde_json::to_string_pretty(&record)? + "\n").as_bytes(),
    )?;
    if let Some(s) = &summary {
        crate::output::write_file(
            dir,
            "summary.json",
            (serde_json::to_string_pretty(s)? + "\n").as_bytes(),
        )?;
    }
    Ok(SystemWritten {
        record,
        rows,
        summary,
    })
}

/// `octoftc merge` of a system sweep's shards: checked to be one whole sweep (their
/// `sweep.json` equal beyond the shard and where the files were), streamed into `dir` in run
/// order (crate::sweep::merge_rows), then `sweep.json` and `summary.json`.
pub fn merge(shards: &[PathBuf], dir: &Path) -> Result<SystemWritten> {
    let records = shards
        .iter()
        .map(|d| read_record(d))
        .collect::<Result<Vec<_>>>()?;
    let (mut record, ordered) =
        sweep::shard_order(shards, &records, |r| r.shard, SystemRecord::unsharded)?;
    // Where the files were: the first shard's.
    record.system_file = records[0].system_file.clone();
    record.gains_file = records[0].gains_file.clone();
    let mut summary = SystemSummary::new(&record.header);
    let header = record.header.clone();
    sweep::merge_rows(&ordered, &header, record.runs, dir, &mut |line| {
        summary.add(&header, line)
    })?;
    let rows = record.runs;
    finish_outputs(dir, record, rows, Some(summary))
}
