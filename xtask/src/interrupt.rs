//! Ctrl-C and SIGTERM during a stage that owns background processes (`cluster-test`,
//! `wine-test`): the handler only records the request; every wait of the stage polls
//! [`requested`] and returns an error, so the [`crate::owned::OwnedProcess`] guards stop the
//! processes the same way as on any other failure.

use std::sync::atomic::{AtomicBool, Ordering};

static REQUESTED: AtomicBool = AtomicBool::new(false);

extern "C" fn record(_signal: libc::c_int) {
    // Only an atomic store: async-signal-safe.
    REQUESTED.store(true, Ordering::SeqCst);
}

/// Installs the handler for SIGINT and SIGTERM.
pub fn install() -> anyhow::Result<()> {
    for signal in [libc::SIGINT, libc::SIGTERM] {
        // SAFETY: `record` is async-signal-safe; a zeroed sigaction with an empty mask and no
        // flags is a valid argument.
        let failed = unsafe {
            let mut action: libc::sigaction = std::mem::zeroed();
            action.sa_sigaction = record as extern "C" fn(libc::c_int) as libc::sighandler_t;
            libc::sigemptyset(&mut action.sa_mask);
            libc::sigaction(signal, &action, std::ptr::null_mut()) != 0
        };
        if failed {
            anyhow::bail!(
                "cannot install the handler of signal {signal}: {}",
                std::io::Error::last_os_error()
            );
        }
    }
    Ok(())
}

/// Whether Ctrl-C or SIGTERM arrived.
pub fn requested() -> bool {
    REQUESTED.load(Ordering::SeqCst)
}

/// Fails when Ctrl-C or SIGTERM arrived.
pub fn check() -> anyhow::Result<()> {
    if requested() {
        anyhow::bail!("interrupted (Ctrl-C or SIGTERM)");
    }
    Ok(())
}
