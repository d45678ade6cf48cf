//! Background processes xtask starts for a test stage (a Wine server, Slurm and munge daemons)
//! and must stop. Each is recorded by its process id when it starts and stopped by that id,
//! never by name: when its guard drops (success, error, panic unwinding) and, for Ctrl-C or
//! SIGTERM, by a handler that stops every recorded process before xtask exits.

use anyhow::{Context, Result};
use std::process::{Child, Command};
use std::sync::Mutex;
use std::time::{Duration, Instant};

/// The process ids of every live [`OwnedProcess`], for the signal handler.
static LIVE: Mutex<Vec<u32>> = Mutex::new(Vec::new());

/// A child process that is stopped, by its pid, when this is dropped.
pub struct OwnedProcess {
    name: String,
    child: Child,
}

impl OwnedProcess {
    /// Starts `command` and records its pid.
    pub fn spawn(name: &str, command: &mut Command) -> Result<OwnedProcess> {
        install_signal_handler();
        let child = command
            .spawn()
            .with_context(|| format!("cannot start {name} ({command:?})"))?;
        LIVE.lock()
            .unwrap_or_else(|e| e.into_inner())
            .push(child.id());
        Ok(OwnedProcess {
            name: name.to_string(),
            child,
        })
    }

    pub fn pid(&self) -> u32 {
        self.child.id()
    }

    /// Whether it has exited already (it should not have, while its stage runs).
    pub fn exited(&mut self) -> Option<std::process::ExitStatus> {
        self.child.try_wait().ok().flatten()
    }
}

impl Drop for OwnedProcess {
    fn drop(&mut self) {
        let pid = self.child.id();
        if self.child.try_wait().ok().flatten().is_none() {
            terminate(pid);
            let deadline = Instant::now() + Duration::from_secs(5);
            while self.child.try_wait().ok().flatten().is_none() && Instant::now() < deadline {
                std::thread::sleep(Duration::from_millis(50));
            }
            if self.child.try_wait().ok().flatten().is_none() {
                // SIGKILL, to this pid.
                let _ = self.child.kill();
                let _ = self.child.wait();
            }
            println!("xtask: stopped {} (pid {pid})", self.name);
        }
        LIVE.lock()
            .unwrap_or_else(|e| e.into_inner())
            .retain(|p| *p != pid);
    }
}

/// SIGTERM to `pid` (a polite stop first, so a daemon can clean up its socket).
fn terminate(pid: u32) {
    #[cfg(unix)]
    // SAFETY: kill(2) with a pid we started and have not reaped.
    unsafe {
        libc::kill(pid as libc::pid_t, libc::SIGTERM);
    }
    #[cfg(not(unix))]
    let _ = pid;
}

/// On Ctrl-C or SIGTERM: stop every recorded process by its pid, then exit 130.
fn install_signal_handler() {
    static ONCE: std::sync::Once = std::sync::Once::new();
    ONCE.call_once(|| {
        let installed = ctrlc::set_handler(|| {
            let pids = LIVE.lock().unwrap_or_else(|e| e.into_inner()).clone();
            for pid in &pids {
                terminate(*pid);
            }
            std::thread::sleep(Duration::from_millis(500));
            #[cfg(unix)]
            for pid in &pids {
                // SAFETY: as in `terminate`.
                unsafe {
                    libc::kill(*pid as libc::pid_t, libc::SIGKILL);
                }
            }
            eprintln!("xtask: interrupted; stopped the processes it had started (pids {pids:?})");
            std::process::exit(130);
        });
        if let Err(e) = installed {
            eprintln!("xtask: warning: no Ctrl-C handler ({e}); stop started processes by hand");
        }
    });
}
