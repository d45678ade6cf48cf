//! What a command writes: an output directory that appears complete or not at all, the trace
//! CSV (streamed as the run goes) and the metrics JSON.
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
/// round-trip form (the run's exact values). What [`TraceWriter`] streams, from a kept trace.
pub fn write_trace_csv(path: &Path, trace: &Trace, every: usize) -> Result<()> {
    let mut writer = TraceWriter::create(path, every)?;
    for sample in &trace.samples {
        writer.push(sample)?;
    }
    writer.finish()
}

/// Samples per batch handed to the formatting thread (~3 MB).
const BATCH: usize = 4096;
/// Batches in flight at most: queued, being formatted, being filled (so ~12 MB of samples and
/// their text at any duration).
const QUEUED: usize = 2;

/// `trace.csv` written while the run goes on: every `every`-th sample (the first included) is
/// copied into a batch; full batches go to a thread that formats them (rows in parallel chunks,
/// numbers in shortest round-trip form, ryu) and writes them in order. Memory is a few batches,
/// whatever the run's duration. The file is inside the command's temporary output directory,
/// which is renamed into place only when everything succeeded.
pub struct TraceWriter {
    every: usize,
    index: usize,
    batch: Vec<Sample>,
    full: Option<std::sync::mpsc::SyncSender<Vec<Sample>>>,
    empty: std::sync::mpsc::Receiver<Vec<Sample>>,
    thread: Option<std::thread::JoinHandle<Result<()>>>,
}

impl TraceWriter {
    /// Creates `path` with the header and starts the formatting thread.
    pub fn create(path: &Path, every: usize) -> Result<Self> {
        let file =
            std::fs::File::create(path).with_context(|| format!("writing {}", path.display()))?;
        let mut out = std::io::BufWriter::with_capacity(1 << 20, file);
        let columns = trace_columns();
        writeln!(out, "{}", columns.join(","))
            .with_context(|| format!("writing {}", path.display()))?;
        let (full, batches) = std::sync::mpsc::sync_channel::<Vec<Sample>>(QUEUED);
        let (recycle, empty) = std::sync::mpsc::sync_channel::<Vec<Sample>>(QUEUED + 2);
        let display = path.display().to_string();
        let thread = std::thread::Builder::new()
            .name("trace.csv".into())
            .spawn(move || -> Result<()> {
                for mut batch in batches {
                    out.write_all(format_rows(&batch, columns.len()).as_bytes())
                        .with_context(|| format!("writing {display}"))?;
                    batch.clear();
                    let _ = recycle.try_send(batch);
                }
                out.flush().with_context(|| format!("writing {display}"))
            })
            .context("starting the trace writer")?;
        Ok(TraceWriter {
            every: every.max(1),
            index: 0,
            batch: Vec::with_capacity(BATCH),
            full: Some(full),
            empty,
            thread: Some(thread),
        })
    }

    /// The next sample of the run (written if its index is a multiple of `every`).
    #[inline]
    pub fn push(&mut self, sample: &Sample) -> Result<()> {
        let keep = self.index.is_multiple_of(self.every);
        self.index += 1;
        if keep {
            self.batch.push(*sample);
            if self.batch.len() == BATCH {
                self.send()?;
            }
        }
        Ok(())
    }

    fn send(&mut self) -> Result<()> {
        let next = self
            .empty
            .try_recv()
            .unwrap_or_else(|_| Vec::with_capacity(BATCH));
        let batch = std::mem::replace(&mut self.batch, next);
        let sent = self.full.as_ref().map(|f| f.send(batch).is_ok());
        if sent != Some(true) {
            // The thread stopped: its error says why.
            return self.join().and_then(|()| bail!("the trace writer stopped"));
        }
        Ok(())
    }

    fn join(&mut self) -> Result<()> {
        self.full = None;
        match self.thread.take().map(|t| t.join()) {
            Some(Ok(done)) => done,
            Some(Err(_)) => bail!("the trace writer panicked"),
            None => Ok(()),
        }
    }

    /// Writes what is left and closes the file.
    pub fn finish(mut self) -> Result<()> {
        if !self.batch.is_empty() {
            self.send()?;
        }
        self.join()
    }
}

impl Drop for TraceWriter {
    /// A run that failed still stops the thread before its directory is removed.
    fn drop(&mut self) {
        let _ = self.join();
    }
}

/// CSV rows of `samples` (every column of `trace_columns`), formatted in parallel chunks.
fn format_rows(samples: &[Sample], columns: usize) -> String {
    use rayon::prelude::*;
    let chunks: Vec<String> = samples
        .par_chunks(512)
        .map(|chunk| {
            let mut values = Vec::with_capacity(columns);
            let mut text = String::with_capacity(chunk.len() * columns * 20);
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
    chunks.concat()
}

/// Bytes free for an unprivileged writer in the file system holding `dir` (None if unknown).
pub fn available_bytes(dir: &Path) -> Option<u64> {
    #[cfg(unix)]
    {
        use std::os::unix::ffi::OsStrExt as _;
        let path = std::ffi::CString::new(dir.as_os_str().as_bytes()).ok()?;
        // SAFETY: a zeroed statvfs is valid; `path` is NUL-terminated.
        let mut st: libc::statvfs = unsafe { std::mem::zeroed() };
        if unsafe { libc::statvfs(path.as_ptr(), &mut st) } != 0 {
            return None;
        }
        Some((st.f_bavail as u64).saturating_mul(st.f_frsize as u64))
    }
    #[cfg(not(unix))]
    {
        let _ = dir;
        None
    }
}

/// A row of trace.csv is 1.6 kB at least in practice (97 numbers; 41 MB for 25 001 rows); the
/// refusal below uses 1 kB, so it only refuses what surely does not fit.
const TRACE_ROW_BYTES_AT_LEAST: f64 = 1000.0;

/// Refuses a trace that cannot fit in the free space beside the output (a long run with the
/// full trace would otherwise fill the disk and fail at the end).
pub fn check_trace_fits(dir: &Path, steps: usize, every: usize) -> Result<()> {
    if every == 0 {
        return Ok(());
    }
    let rows = steps.div_ceil(every) as f64;
    let need = rows * TRACE_ROW_BYTES_AT_LEAST;
    if let Some(free) = available_bytes(dir)
        && need > free as f64
    {
        bail!(
            "trace.csv would be at least {:.3e} bytes ({rows:e} rows of ≥ 1 kB) and {} has {:.3e} bytes free; thin it with --trace-every N or leave it out with --trace-every 0",
            need,
            dir.display(),
            free as f64
        );
    }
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
    "octoftc: FMI 2.0 / 3.0 CS through the C ABI, fixed step, Gauss-Seidel (SPEC §9), t_k = k h";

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
