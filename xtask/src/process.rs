//! Running commands: echo their output and keep the lines a summary needs.

use anyhow::{Context, Result, bail};
use std::io::{BufRead, BufReader};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

/// Result of one command.
pub struct Outcome {
    pub success: bool,
    pub elapsed: Duration,
    /// Output lines that matched the caller's filter.
    pub kept: Vec<String>,
}

/// Runs `command`, streaming its stdout and stderr through (each line after `[label] ` when
/// a label is given: two commands print at once), keeping lines for which `keep` is true.
pub fn run_streaming(
    command: &mut Command,
    keep: impl Fn(&str) -> bool + Send + Sync + Copy,
    label: Option<&str>,
) -> Result<Outcome> {
    let start = Instant::now();
    let program = format!("{command:?}");
    let mut child = command
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .with_context(|| format!("cannot start {program}"))?;
    let stdout = child.stdout.take().expect("piped");
    let stderr = child.stderr.take().expect("piped");
    let (kept_out, kept_err) = std::thread::scope(|scope| {
        let out = scope.spawn(move || echo(BufReader::new(stdout), false, keep, label));
        let err = scope.spawn(move || echo(BufReader::new(stderr), true, keep, label));
        (out.join().expect("reader"), err.join().expect("reader"))
    });
    let status = child.wait()?;
    Ok(Outcome {
        success: status.success(),
        elapsed: start.elapsed(),
        kept: kept_out.into_iter().chain(kept_err).collect(),
    })
}

fn echo(
    reader: impl BufRead,
    to_stderr: bool,
    keep: impl Fn(&str) -> bool,
    label: Option<&str>,
) -> Vec<String> {
    let tag = label.map(|l| format!("[{l}] ")).unwrap_or_default();
    let mut kept = Vec::new();
    // Bytes, not `lines()`: a line that is not UTF-8 (Wine's and QEMU's output can hold such)
    // must not end the echo, or the child would block on a full pipe.
    for line in reader.split(b'\n').map_while(Result::ok) {
        let line = String::from_utf8_lossy(&line);
        let line = line.trim_end_matches('\r');
        if to_stderr {
            eprintln!("{tag}{line}");
        } else {
            println!("{tag}{line}");
        }
        if keep(line) {
            kept.push(line.to_string());
        }
    }
    kept
}

/// Runs `command` quietly and fails with its output if it fails.
pub fn run_checked(command: &mut Command) -> Result<()> {
    let program = format!("{command:?}");
    let output = command
        .output()
        .with_context(|| format!("cannot start {program}"))?;
    if !output.status.success() {
        bail!(
            "{program} failed:\n{}{}",
            String::from_utf8_lossy(&output.stdout),
            String::from_utf8_lossy(&output.stderr)
        );
    }
    Ok(())
}
