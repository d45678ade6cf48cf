//! Programs on QEMU's mps2-an500 (`qemu-system-arm`, Cortex-M7 with a double-precision FPU):
//! semihosting carries the firmware's files and exit code. QEMU is a foreground child, started
//! in a process group of its own and stopped by its pid on a timeout, an error or Ctrl-C.

use anyhow::{Context, Result, bail};
use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::{Duration, Instant};

use crate::owned::OwnedProcess;

const QEMU: &str = "/usr/bin/qemu-system-arm";

/// How one program on QEMU is run.
pub struct Emulation<'a> {
    pub elf: &'a Path,
    /// QEMU's working directory: where semihosting opens files.
    pub dir: &'a Path,
    /// The instruction-window plugin and the marker addresses, if counting.
    pub plugin: Option<(&'a Path, u64, u64)>,
    /// `-icount shift=0,sleep=off`: virtual time from the instruction count, idle time skipped
    /// (the C example's 1 kHz SysTick loop runs at full speed rather than in real time).
    pub icount: bool,
    pub timeout: Duration,
}

impl<'a> Emulation<'a> {
    /// The same run in another working directory.
    pub fn at<'b>(&self, dir: &'b Path) -> Emulation<'b>
    where
        'a: 'b,
    {
        Emulation { dir, ..*self }
    }
}

/// What a run left: its exit code and its console (stdout and stderr, semihosting's output).
pub struct Ran {
    pub code: Option<i32>,
    pub console: String,
    pub elapsed: Duration,
}

/// The file QEMU's console is written to in `dir`.
fn console_path(dir: &Path) -> PathBuf {
    dir.join("qemu-console.txt")
}

/// The plugin's output in `dir`.
pub fn counts_path(dir: &Path) -> PathBuf {
    dir.join("counts.bin")
}

/// Starts QEMU on `e` (returns at once).
pub fn start(name: &'static str, e: &Emulation<'_>) -> Result<OwnedProcess> {
    std::fs::create_dir_all(e.dir)?;
    let console = std::fs::File::create(console_path(e.dir))?;
    let mut command = Command::new(QEMU);
    command
        .args(["-M", "mps2-an500", "-display", "none", "-monitor", "none"])
        .args([
            "-serial",
            "none",
            "-semihosting-config",
            "enable=on,target=native",
        ])
        .arg("-kernel")
        .arg(e.elf)
        .current_dir(e.dir)
        .stdin(std::process::Stdio::null())
        .stdout(console.try_clone()?)
        .stderr(console);
    if e.icount {
        command.args(["-icount", "shift=0,sleep=off"]);
    }
    if let Some((plugin, begin, end)) = e.plugin {
        let out = counts_path(e.dir);
        command.arg("-plugin").arg(format!(
            "{},begin={begin:#x},end={end:#x},out={}",
            plugin.display(),
            out.display()
        ));
        command.args(["-d", "plugin"]);
    }
    OwnedProcess::spawn(name, &mut command)
}

/// Waits for `process` (started by [`start`] for `e`) to end, stopping it after the timeout.
pub fn finish(mut process: OwnedProcess, e: &Emulation<'_>, started: Instant) -> Result<Ran> {
    let code = loop {
        if let Some(status) = process.exited()? {
            break status.code();
        }
        crate::interrupt::check()?;
        if started.elapsed() > e.timeout {
            process.stop()?;
            bail!(
                "{} on QEMU ran past {} s; stopped",
                e.elf.display(),
                e.timeout.as_secs()
            );
        }
        std::thread::sleep(Duration::from_millis(50));
    };
    drop(process);
    let console = std::fs::read_to_string(console_path(e.dir))
        .with_context(|| format!("reading QEMU's console in {}", e.dir.display()))?;
    Ok(Ran {
        code,
        console,
        elapsed: started.elapsed(),
    })
}

/// [`start`] then [`finish`].
pub fn run(name: &'static str, e: &Emulation<'_>) -> Result<Ran> {
    let started = Instant::now();
    let process = start(name, e)?;
    finish(process, e, started)
}

/// The address of `symbol` in `elf` (binutils' `nm`).
pub fn symbol(elf: &Path, symbol: &str) -> Result<u64> {
    let out = Command::new("arm-none-eabi-nm")
        .arg(elf)
        .output()
        .context("cannot run arm-none-eabi-nm")?;
    String::from_utf8_lossy(&out.stdout)
        .lines()
        .find_map(|line| {
            let mut fields = line.split_whitespace();
            let (address, _kind, name) = (fields.next()?, fields.next()?, fields.next()?);
            (name == symbol).then(|| u64::from_str_radix(address, 16).ok())?
        })
        .with_context(|| format!("no symbol {symbol} in {}", elf.display()))
}

/// Every symbol `elf` defines or references, by name (binutils' `nm`).
pub fn symbols(elf: &Path) -> Result<Vec<String>> {
    let out = Command::new("arm-none-eabi-nm")
        .arg(elf)
        .output()
        .context("cannot run arm-none-eabi-nm")?;
    Ok(String::from_utf8_lossy(&out.stdout)
        .lines()
        .filter_map(|l| l.split_whitespace().last().map(str::to_string))
        .collect())
}

/// The instruction counts the plugin wrote: one per window, in order.
pub fn counts(dir: &Path) -> Result<Vec<u64>> {
    let path = counts_path(dir);
    let bytes = std::fs::read(&path).with_context(|| format!("reading {}", path.display()))?;
    if bytes.len() % 8 != 0 {
        bail!("{}: not a whole number of counts", path.display());
    }
    Ok(bytes
        .chunks_exact(8)
        .map(|c| u64::from_le_bytes(c.try_into().expect("8 bytes")))
        .collect())
}
