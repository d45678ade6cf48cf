//! Ctrl-C (SIGINT) and SIGTERM (what Slurm sends at a job's time limit) as an orderly stop: the
//! handler only raises a flag; the run loops check it every step and return an error, so the
//! command unwinds like any other failure and its temporary output is removed — nothing
//! partial is left. A second signal kills at once (the handler is installed once,
//! `SA_RESETHAND`).

use std::sync::atomic::{AtomicI32, Ordering};

use anyhow::{Result, bail};

/// The signal received, 0 while none.
static SIGNAL: AtomicI32 = AtomicI32::new(0);

/// The exit code of a command stopped by `signal` (the shell's 128 + N).
pub fn exit_code(signal: i32) -> u8 {
    (128 + signal).clamp(0, 255) as u8
}

/// The signal that stopped the command, if one did.
pub fn received() -> Option<i32> {
    match SIGNAL.load(Ordering::Relaxed) {
        0 => None,
        s => Some(s),
    }
}

/// `Err` once a stop was asked for. Cheap (one relaxed load): called every step.
#[inline]
pub fn check() -> Result<()> {
    match received() {
        None => Ok(()),
        Some(s) => bail!(
            "interrupted by {} (nothing written)",
            if s == 15 { "SIGTERM" } else { "SIGINT" }
        ),
    }
}

#[cfg(unix)]
extern "C" fn on_signal(signal: libc::c_int) {
    // Only an atomic store: async-signal-safe.
    SIGNAL.store(signal, Ordering::Relaxed);
}

/// Installs the handler for SIGINT and SIGTERM (no-op where there are no POSIX signals).
pub fn install() {
    #[cfg(unix)]
    // SAFETY: a zeroed sigaction is valid; the handler only stores to an atomic.
    unsafe {
        let mut action: libc::sigaction = std::mem::zeroed();
        action.sa_sigaction = on_signal as extern "C" fn(libc::c_int) as libc::sighandler_t;
        action.sa_flags = libc::SA_RESETHAND;
        libc::sigemptyset(&mut action.sa_mask);
        for signal in [libc::SIGINT, libc::SIGTERM] {
            libc::sigaction(signal, &action, std::ptr::null_mut());
        }
    }
}
