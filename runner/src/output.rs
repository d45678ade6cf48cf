//! What a command writes: an output directory that appears complete or not at all, the trace
//! CSV and the metrics JSON.
//!
//! Every command writes into a temporary directory beside `--out` and renames it into place
//! only when everything succeeded, so a failure (bad input, a crash, Ctrl-C) never leaves a
//! half-written output directory.

use std::io::Write as _;
use std::path::{Path, PathBuf};

use anyhow::{Context, Result, bail};
use serde::Serialize;
use sim::{Metrics, Sample, Termination, Trace};
use tempfile::TempDir;

/// A directory being written, renamed to its final path by [`OutputDir::commit`].
pub struct OutputDir {
    tmp: TempDir,
    target: PathBuf,
}

fn name_of(target: &Path) -> Result<String> {
    target
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .ok_or_else(|| anyhow::anyhow!("--out `{}` has no directory name", target.display()))
}

impl OutputDir {
    /// Starts writing `target`. An existing non-empty directory is replaced only with
    /// `replace` (the CLI's `--force`); an existing file is never replaced.
    pub fn create(target: &Path, replace: bool) -> Result<Self> {
        let name = name_of(target)?;
        if target.exists() {
            if !target.is_dir() {
                bail!("--out `{}` exists and is not a directory", target.display());
            }
            let empty = std::fs::read_dir(target)
                .with_context(|| format!("reading {}", target.display()))?
                .next()
                .is_none();
            if !empty && !replace {
                bail!(
                    "--out `{}` exists and is not empty; pass --force to replace it",
                    target.display()
                );
            }
        }
        let parent = match target.parent() {
            Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
            _ => PathBuf::from("."),
        };
        std::fs::create_dir_all(&parent)
            .with_context(|| format!("creating {}", parent.display()))?;
        let tmp = tempfile::Builder::new()
            .prefix(&format!(".{name}.partial-"))
            .tempdir_in(&parent)
            .with_context(|| format!("creating a temporary directory in {}", parent.display()))?;
        Ok(OutputDir {
            tmp,
            target: target.to_path_buf(),
        })
    }

    /// Where to write meanwhile.
    pub fn path(&self) -> &Path {
        self.tmp.path()
    }

    /// Moves the finished directory to its final path (replacing an old one).
    pub fn commit(self) -> Result<PathBuf> {
        let OutputDir { tmp, target } = self;
        let parent = tmp
            .path()
            .parent()
            .expect("a temp dir has a parent")
            .to_owned();
        let old = if target.exists() {
            let trash = tempfile::Builder::new()
                .prefix(&format!(".{}.old-", name_of(&target)?))
                .tempdir_in(&parent)?;
            let trash_path = trash.path().join("old");
            std::fs::rename(&target, &trash_path)
                .with_context(|| format!("moving the old {} aside", target.display()))?;
            Some(trash)
        } else {
            None
        };
        let finished = tmp.keep();
        if let Err(e) = std::fs::rename(&finished, &target) {
            let _ = std::fs::remove_dir_all(&finished);
            return Err(e).with_context(|| format!("renaming the output to {}", target.display()));
        }
        drop(old); // removes the replaced directory
        Ok(target)
    }
}

/// Writes `bytes` to `dir/name`.
pub fn write_file(dir: &Path, name: &str, bytes: &[u8]) -> Result<()> {
    let path = dir.join(name);
    std::fs::write(&path, bytes).with_context(|| format!("writing {}", path.display()))
}

/// The columns of `trace.csv`: `sim::fmu_names::sample_columns()` (time, every plant output,
/// every controller output — the columns of `cargo xtask native`), then the reference.
pub fn trace_columns() -> Vec<String> {
    let mut columns = sim::fmu_names::sample_columns();
    columns.extend((1..=4).map(|i| format!("ref[{i}]")));
    columns
}

/// Appends a number in its shortest round-trip form (ryu: the same digits as Rust's `{:?}`,
/// several times faster; the trace CSV holds 2.4 million numbers).
fn push_number(line: &mut String, buffer: &mut ryu::Buffer, v: f64) {
    line.push_str(buffer.format(v));
}

/// Writes every `every`-th sample of a trace (the first included) as CSV; numbers in shortest
/// round-trip form (the run's exact values). Rows are formatted in parallel chunks and written
/// in order.
pub fn write_trace_csv(path: &Path, trace: &Trace, every: usize) -> Result<()> {
    use rayon::prelude::*;
    let file =
        std::fs::File::create(path).with_context(|| format!("writing {}", path.display()))?;
    let mut out = std::io::BufWriter::with_capacity(1 << 20, file);
    let columns = trace_columns();
    writeln!(out, "{}", columns.join(","))?;
    let rows: Vec<&Sample> = trace.samples.iter().step_by(every.max(1)).collect();
    let chunks: Vec<String> = rows
        .par_chunks(2048)
        .map(|chunk| {
            let mut values = Vec::with_capacity(columns.len());
            let mut text = String::with_capacity(chunk.len() * columns.len() * 20);
            let mut buffer = ryu::Buffer::new();
            for sample in chunk {
                values.clear();
                sim::fmu_names::sample_values(sample, &mut values);
                values.extend(sample.reference.iter());
                for (i, v) in values.iter().enumerate() {
                    if i > 0 {
                        text.push(',');
                    }
                    push_number(&mut text, &mut buffer, *v);
                }
                text.push('\n');
            }
            text
        })
        .collect();
    for chunk in &chunks {
        out.write_all(chunk.as_bytes())?;
    }
    out.flush()
        .with_context(|| format!("writing {}", path.display()))?;
    Ok(())
}

/// How a run ended, for JSON.
pub fn termination_text(t: &Termination) -> String {
    match t {
        Termination::Completed => "completed".into(),
        Termination::NonFinite { t, message } => format!("ended at t = {t} s: {message}"),
    }
}

/// `metrics.json`: the run's identity, then every SPEC §8 metric (`sim::Metrics`), then how it
/// was run.
#[derive(Serialize)]
pub struct MetricsJson<'a> {
    pub scenario: &'a str,
    pub controller: &'a str,
    #[serde(flatten)]
    pub metrics: &'a Metrics,
    pub control_authority: f64,
    pub run: RunInfo,
}

/// How a run was made.
#[derive(Serialize)]
pub struct RunInfo {
    pub plant_fmu: String,
    pub controller_fmu: String,
    pub gains: String,
    pub step: f64,
    pub duration: f64,
    pub steps: usize,
    pub samples: usize,
    pub termination: String,
    pub master: &'static str,
}

/// The master's description, for run records.
pub const MASTER: &str =
    "octoftc: FMI 2.0 CS through the C ABI, fixed step, Gauss-Seidel (SPEC §9), t_k = k h";

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_read_back_bit_for_bit() {
        let mut buffer = ryu::Buffer::new();
        for v in [
            0.0,
            -0.0,
            0.1,
            1e-7,
            1e16,
            123456.789,
            -2.5e-300,
            f64::MAX,
            f64::MIN_POSITIVE,
        ] {
            let mut s = String::new();
            push_number(&mut s, &mut buffer, v);
            assert_eq!(
                s.parse::<f64>().unwrap().to_bits(),
                v.to_bits(),
                "{v:?} → {s}"
            );
        }
        for v in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            let mut s = String::new();
            push_number(&mut s, &mut buffer, v);
            let back: f64 = s.parse().unwrap();
            assert!(
                back.is_nan() == v.is_nan() && (v.is_nan() || back == v),
                "{s}"
            );
        }
    }
}
