//! Background processes a test stage starts (a Wine server; Slurm's and munge's daemons) and
//! must stop. Each is recorded by its process id and stopped by that id, never by name, when
//! its guard is stopped or dropped: on success, on error, on a panic unwinding, and after
//! Ctrl-C or SIGTERM ([`crate::interrupt`] turns those into an error of the stage's next wait).
//! Each runs in a process group of its own, so a Ctrl-C at the terminal reaches xtask, which
//! stops the processes in order, rather than the processes themselves; and on Linux it is
//! asked to die with xtask should xtask be killed outright.

use anyhow::{Context, Result, bail};
use std::os::unix::process::CommandExt;
use std::process::{Child, Command, ExitStatus};
use std::time::{Duration, Instant};

/// How long a process may take to exit after SIGTERM before it gets SIGKILL.
const STOP_LIMIT: Duration = Duration::from_secs(10);
const POLL: Duration = Duration::from_millis(100);

/// A child process that is stopped, by its pid, when this is stopped or dropped.
pub struct OwnedProcess {
    pub name: &'static str,
    child: Option<Child>,
}

impl OwnedProcess {
    /// Starts `command` in its own process group.
    pub fn spawn(name: &'static str, command: &mut Command) -> Result<OwnedProcess> {
        command.process_group(0);
        #[cfg(target_os = "linux")]
        // SAFETY: prctl is async-signal-safe, so it may run between fork and exec.
        unsafe {
            command.pre_exec(|| {
                if libc::prctl(libc::PR_SET_PDEATHSIG, libc::SIGTERM, 0, 0, 0) != 0 {
                    return Err(std::io::Error::last_os_error());
                }
                Ok(())
            });
        }
        let child = command
            .spawn()
            .with_context(|| format!("cannot start {name}"))?;
        println!("xtask: started {name} (pid {})", child.id());
        Ok(OwnedProcess {
            name,
            child: Some(child),
        })
    }

    /// Its exit status, if it has exited already (it should not have while its stage runs).
    pub fn exited(&mut self) -> Result<Option<ExitStatus>> {
        match &mut self.child {
            Some(child) => Ok(child.try_wait()?),
            None => bail!("{} was stopped", self.name),
        }
    }

    /// Waits for the process to end; on Ctrl-C or SIGTERM ([`crate::interrupt`]) stops it
    /// instead and fails. For a foreground command that must not outlive an interrupted stage.
    pub fn wait(&mut self) -> Result<ExitStatus> {
        loop {
            let Some(child) = &mut self.child else {
                bail!("{} was stopped", self.name);
            };
            if let Some(status) = child.try_wait()? {
                self.child = None;
                return Ok(status);
            }
            if crate::interrupt::requested() {
                self.stop()?;
                crate::interrupt::check()?;
            }
            std::thread::sleep(POLL);
        }
    }

    /// SIGTERM, then SIGKILL after [`STOP_LIMIT`]; waits for the exit either way. Idempotent.
    pub fn stop(&mut self) -> Result<()> {
        let Some(mut child) = self.child.take() else {
            return Ok(());
        };
        if child.try_wait()?.is_some() {
            return Ok(());
        }
        let pid = libc::pid_t::try_from(child.id())?;
        // SAFETY: kill on a child that has not been waited for (so its pid is not reused).
        unsafe { libc::kill(pid, libc::SIGTERM) };
        let start = Instant::now();
        while start.elapsed() < STOP_LIMIT {
            if child.try_wait()?.is_some() {
                println!("xtask: stopped {} (pid {pid})", self.name);
                return Ok(());
            }
            std::thread::sleep(POLL);
        }
        child.kill()?;
        child.wait()?;
        bail!(
            "{} (pid {pid}) ignored SIGTERM for {} s; killed",
            self.name,
            STOP_LIMIT.as_secs()
        )
    }
}

impl Drop for OwnedProcess {
    fn drop(&mut self) {
        if let Err(e) = self.stop() {
            eprintln!("xtask: {e:#}");
        }
    }
}

/// Makes this process the reaper of its orphaned descendants (Linux `PR_SET_CHILD_SUBREAPER`):
/// a process an owned one double-forks (Slurm's job steps, Wine's `winedevice.exe` services)
/// becomes a child of xtask when its parent exits, so [`reap_adopted`] can stop it by its pid.
pub fn become_subreaper() -> Result<()> {
    // SAFETY: prctl with PR_SET_CHILD_SUBREAPER takes one integer argument.
    if unsafe { libc::prctl(libc::PR_SET_CHILD_SUBREAPER, 1, 0, 0, 0) } != 0 {
        bail!(
            "cannot become a child subreaper: {}",
            std::io::Error::last_os_error()
        );
    }
    Ok(())
}

/// Kills and reaps this process's children that it did not start itself: the descendants
/// adopted as subreaper (zombies of finished ones included). Called after every child it
/// started was waited for, so each child left is one of those.
pub fn reap_adopted() -> Result<()> {
    let start = Instant::now();
    loop {
        let adopted = children_of(std::process::id())?;
        if adopted.is_empty() {
            return Ok(());
        }
        if start.elapsed() > STOP_LIMIT {
            bail!("processes {adopted:?} would not exit");
        }
        for pid in adopted {
            // SAFETY: pid is our child and not reaped yet, so it is not reused before waitpid.
            unsafe {
                libc::kill(pid, libc::SIGKILL);
                libc::waitpid(pid, std::ptr::null_mut(), 0);
            }
        }
    }
}

/// The pids whose parent is `parent`, from /proc/PID/stat.
fn children_of(parent: u32) -> Result<Vec<libc::pid_t>> {
    let mut children = Vec::new();
    for entry in std::fs::read_dir("/proc")?.flatten() {
        let Some(pid) = entry.file_name().to_str().and_then(|s| s.parse().ok()) else {
            continue;
        };
        let Ok(stat) = std::fs::read_to_string(entry.path().join("stat")) else {
            continue; // exited meanwhile
        };
        // "pid (comm) state ppid ...": comm may contain spaces, so split after the last ')'.
        let ppid = stat
            .rsplit_once(')')
            .and_then(|(_, rest)| rest.split_whitespace().nth(1))
            .and_then(|p| p.parse::<u32>().ok());
        if ppid == Some(parent) {
            children.push(pid);
        }
    }
    Ok(children)
}
