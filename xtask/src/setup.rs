//! What a fresh machine lacks: Debian packages, the Python venv of the fmpy suite and the one of
//! the zig linker (`crate::zig`).

use anyhow::{Result, bail};
use sha2::{Digest, Sha256};
use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::{Duration, Instant};

use crate::process::run_checked;

/// How long the installer waits for another apt or dpkg process (an unattended upgrade on a
/// fresh machine, another install) to release the package database before it gives up.
pub const LOCK_WAIT: Duration = Duration::from_secs(900);

/// The locks apt-get takes (apt's `pkgSystem::Lock` and `GetLock`): dpkg's frontend and
/// database locks, the package lists' (for `apt-get update`) and the download cache's.
const APT_LOCKS: [&str; 4] = [
    "/var/lib/dpkg/lock-frontend",
    "/var/lib/dpkg/lock",
    "/var/lib/apt/lists/lock",
    "/var/cache/apt/archives/lock",
];

/// Installs the Debian packages that are missing (as root with apt-get; otherwise fails with the
/// exact command to run).
pub fn ensure_debian_packages(packages: &[&str]) -> Result<()> {
    let missing: Vec<&str> = packages
        .iter()
        .copied()
        .filter(|p| !is_installed(p))
        .collect();
    if missing.is_empty() {
        return Ok(());
    }
    let command = format!(
        "apt-get install -y --no-install-recommends {}",
        missing.join(" ")
    );
    if !is_root() {
        bail!(
            "missing Debian packages {missing:?}; install them with:\n  sudo apt-get update && sudo {command}"
        );
    }
    println!("xtask: installing Debian packages {missing:?}");
    let deadline = Instant::now() + LOCK_WAIT;
    for args in [
        &["update", "-q"][..],
        &["install", "-y", "-q", "--no-install-recommends"][..],
    ] {
        wait_for_locks(&APT_LOCKS, deadline, Duration::from_secs(2))?;
        // apt's own bounded wait too, for a process that takes a lock between our look and
        // apt-get's (apt ≥ 1.9.11 waits for dpkg's frontend lock this long).
        let left = deadline.saturating_duration_since(Instant::now()).as_secs();
        let mut apt = Command::new("apt-get");
        apt.arg("-o")
            .arg(format!("DPkg::Lock::Timeout={left}"))
            .args(args)
            .env("DEBIAN_FRONTEND", "noninteractive");
        if args[0] == "install" {
            apt.args(&missing);
        }
        run_checked(&mut apt)?;
    }
    Ok(())
}

/// The process holding an fcntl write lock on `path` (how apt and dpkg lock), if another one
/// does; `None` when the file is free or absent. Looks only (`F_GETLK`): takes no lock.
#[cfg(unix)]
fn lock_holder(path: &Path) -> Option<(i32, String)> {
    use std::os::fd::AsRawFd;
    let file = std::fs::File::open(path).ok()?;
    // SAFETY: a zeroed flock is a valid value; F_GETLK only writes into it.
    let mut probe: libc::flock = unsafe { std::mem::zeroed() };
    probe.l_type = libc::F_WRLCK as libc::c_short;
    probe.l_whence = libc::SEEK_SET as libc::c_short;
    // SAFETY: the descriptor is open for the call's duration and `probe` outlives it.
    let r = unsafe { libc::fcntl(file.as_raw_fd(), libc::F_GETLK, &mut probe) };
    if r != 0 || probe.l_type == libc::F_UNLCK as libc::c_short {
        return None;
    }
    let command = std::fs::read(format!("/proc/{}/cmdline", probe.l_pid))
        .map(|b| {
            String::from_utf8_lossy(&b)
                .split('\0')
                .filter(|a| !a.is_empty())
                .collect::<Vec<_>>()
                .join(" ")
        })
        .unwrap_or_default();
    Some((probe.l_pid, command))
}

#[cfg(not(unix))]
fn lock_holder(_: &Path) -> Option<(i32, String)> {
    None
}

/// Waits until no other process holds any of `locks`, saying once who holds which; fails at
/// `deadline` naming the holder, so that a stuck install is reported rather than waited on
/// forever.
fn wait_for_locks(locks: &[&str], deadline: Instant, poll: Duration) -> Result<()> {
    let mut told = None;
    loop {
        let held = locks
            .iter()
            .find_map(|l| lock_holder(Path::new(l)).map(|h| (*l, h)));
        let Some((lock, (pid, command))) = held else {
            return Ok(());
        };
        let now = Instant::now();
        if now >= deadline {
            bail!(
                "{lock} is still held by process {pid} ({command}) after waiting {} s; \
                 let it finish (or stop it) and run the command again",
                LOCK_WAIT.as_secs()
            );
        }
        if told != Some(pid) {
            println!(
                "xtask: waiting for {lock}, held by process {pid} ({command}), up to {} s more",
                (deadline - now).as_secs()
            );
            told = Some(pid);
        }
        std::thread::sleep(poll.min(deadline - now));
    }
}

fn is_installed(package: &str) -> bool {
    Command::new("dpkg-query")
        .args(["-W", "-f=${Status}", package])
        .output()
        .map(|o| String::from_utf8_lossy(&o.stdout).contains("install ok installed"))
        .unwrap_or(false)
}

fn is_root() -> bool {
    Command::new("id")
        .arg("-u")
        .output()
        .map(|o| String::from_utf8_lossy(&o.stdout).trim() == "0")
        .unwrap_or(false)
}

/// Creates `.venv` and installs `tests/requirements.txt` into it, again only when the requirements
/// changed. Returns the venv's python.
pub fn ensure_venv(root: &Path) -> Result<PathBuf> {
    ensure_venv_at(&root.join(".venv"), &root.join("tests/requirements.txt"))
}

/// Creates the venv `venv` and installs `requirements` into it, again only when the
/// requirements changed. Returns the venv's python.
pub fn ensure_venv_at(venv: &Path, requirements: &Path) -> Result<PathBuf> {
    let venv = venv.to_path_buf();
    let python = venv.join("bin/python");
    let requirements = requirements.to_path_buf();
    let wanted = hex(&Sha256::digest(std::fs::read(&requirements)?));
    let stamp = venv.join(".requirements.sha256");
    if python.exists() && std::fs::read_to_string(&stamp).is_ok_and(|s| s.trim() == wanted) {
        return Ok(python);
    }
    if !python.exists() {
        println!("xtask: creating the Python venv {}", venv.display());
        let made = Command::new("python3")
            .args(["-m", "venv"])
            .arg(&venv)
            .status();
        if !made.is_ok_and(|s| s.success()) {
            if is_root() {
                ensure_debian_packages(&["python3-venv"])?;
                run_checked(Command::new("python3").args(["-m", "venv"]).arg(&venv))?;
            } else {
                bail!(
                    "`python3 -m venv` failed; install it with: sudo apt-get install -y python3-venv"
                );
            }
        }
    }
    println!("xtask: installing {}", requirements.display());
    run_checked(Command::new(&python).args(["-m", "pip", "install", "-q", "--upgrade", "pip"]))?;
    run_checked(
        Command::new(&python)
            .args(["-m", "pip", "install", "-q", "-r"])
            .arg(&requirements),
    )?;
    std::fs::write(&stamp, &wanted)?;
    Ok(python)
}

fn hex(bytes: &[u8]) -> String {
    bytes.iter().map(|b| format!("{b:02x}")).collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::io::BufRead;

    /// A lock held by another process (fcntl, as apt holds it) is waited for and reported by
    /// its holder's pid; once that process is gone the wait ends.
    #[cfg(unix)]
    #[test]
    fn a_held_lock_is_waited_for_then_reported_with_its_holder() {
        let dir = tempfile::tempdir().unwrap();
        let lock = dir.path().join("lock");
        std::fs::write(&lock, b"").unwrap();
        let script = "import fcntl, sys, time\n\
                      f = open(sys.argv[1], 'r+')\n\
                      fcntl.lockf(f, fcntl.LOCK_EX)\n\
                      print('locked', flush=True)\n\
                      time.sleep(60)\n";
        let mut holder = Command::new("python3")
            .args(["-c", script])
            .arg(&lock)
            .stdout(std::process::Stdio::piped())
            .spawn()
            .unwrap();
        let mut line = String::new();
        std::io::BufReader::new(holder.stdout.take().unwrap())
            .read_line(&mut line)
            .unwrap();
        assert_eq!(line.trim(), "locked");
        let path = lock.to_str().unwrap();
        let started = Instant::now();
        let e = wait_for_locks(
            &[path],
            Instant::now() + Duration::from_millis(600),
            Duration::from_millis(100),
        )
        .unwrap_err()
        .to_string();
        assert!(started.elapsed() >= Duration::from_millis(600), "it waited");
        assert!(
            e.contains(&format!("held by process {}", holder.id())) && e.contains("python3"),
            "{e}"
        );
        holder.kill().unwrap();
        holder.wait().unwrap();
        wait_for_locks(&[path], Instant::now(), Duration::from_millis(10)).unwrap();
        // A lock file nobody holds, and one that does not exist, are free.
        assert!(lock_holder(&lock).is_none());
        assert!(lock_holder(&dir.path().join("absent")).is_none());
    }
}
