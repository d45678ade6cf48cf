//! A one-node Slurm cluster of the test's own: its configuration, munge key, sockets, state
//! and logs in one directory, and `munged`, `slurmctld` and `slurmd` as child processes of this
//! process. They are stopped by their process ids — by [`Cluster::stop`] or, on any other way
//! out (an error, a panic, Ctrl-C through [`super::interrupt`]), by `Drop` — never by name.
//!
//! Slurm's job steps (`slurmstepd`) are started by `slurmd` with a double fork, so they are not
//! `slurmd`'s children; this process makes itself a child subreaper, which makes them (and
//! anything they leave) its own, and [`Cluster::stop`] ends and reaps whatever it adopted.

use anyhow::{Context, Result, bail};
use std::io::Read as _;
use std::os::unix::fs::{OpenOptionsExt as _, PermissionsExt as _};
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use crate::interrupt;
use crate::owned::{self, OwnedProcess};

/// The node's name in slurm.conf (slurmd is started with `-N` so the host's name does not matter).
const NODE: &str = "octoftc";

/// How long the daemons may take to bring the node up, and to stop.
const IDLE_LIMIT: Duration = Duration::from_secs(60);
const STOP_LIMIT: Duration = Duration::from_secs(10);
const POLL: Duration = Duration::from_millis(200);

struct Daemon {
    process: OwnedProcess,
    /// Its stdout and stderr.
    log: PathBuf,
}

pub struct Cluster {
    dir: PathBuf,
    conf: PathBuf,
    /// In start order; stopped in reverse.
    daemons: Vec<Daemon>,
    /// From starting munged to `sinfo` showing the node idle.
    pub time_to_idle: Duration,
    pub cpus: usize,
}

impl Cluster {
    /// Writes the configuration into `dir` (which must exist), starts the daemons and waits
    /// until the node is idle.
    pub fn start(dir: &Path) -> Result<Cluster> {
        owned::become_subreaper()?;
        let cpus: usize = command_output(&mut Command::new("nproc"))?
            .trim()
            .parse()
            .context("nproc printed no number")?;
        let memory = real_memory()?;
        for sub in ["state", "spool"] {
            std::fs::create_dir_all(dir.join(sub))?;
        }
        let conf = dir.join("slurm.conf");
        let socket = dir.join("munge.socket");
        std::fs::write(
            &conf,
            slurm_conf(
                dir,
                &socket,
                &controller_host()?,
                cpus,
                memory,
                free_ports()?,
            ),
        )?;
        write_munge_key(&dir.join("munge.key"))?;

        let started = Instant::now();
        let mut cluster = Cluster {
            dir: dir.to_path_buf(),
            conf,
            daemons: Vec::new(),
            time_to_idle: Duration::ZERO,
            cpus,
        };
        let mut munged = Command::new("munged");
        munged
            .args(["--foreground", "--force"])
            .arg(format!("--socket={}", socket.display()))
            .arg(format!("--key-file={}", dir.join("munge.key").display()))
            .arg(format!("--pid-file={}", dir.join("munged.pid").display()))
            .arg(format!("--log-file={}", dir.join("munged.log").display()))
            .arg(format!("--seed-file={}", dir.join("munged.seed").display()));
        cluster.spawn("munged", munged)?;
        cluster.wait_until("munged's socket", IDLE_LIMIT, |_| {
            Ok(socket.exists().then_some(()))
        })?;
        let mut slurmctld = Command::new("slurmctld");
        slurmctld.arg("-D").arg("-f").arg(&cluster.conf);
        cluster.spawn("slurmctld", slurmctld)?;
        let mut slurmd = Command::new("slurmd");
        slurmd
            .arg("-D")
            .arg("-f")
            .arg(&cluster.conf)
            .args(["-N", NODE]);
        cluster.spawn("slurmd", slurmd)?;
        cluster.wait_until("the node to be idle in sinfo", IDLE_LIMIT, |cluster| {
            // Fails while slurmctld is not listening yet: keep polling.
            let state = command_output(cluster.client("sinfo").args(["-h", "-N", "-o", "%t"]));
            Ok(state.is_ok_and(|s| s.trim() == "idle").then_some(()))
        })?;
        cluster.time_to_idle = started.elapsed();
        Ok(cluster)
    }

    /// Starts a daemon as an [`OwnedProcess`] (its own process group, dies with this process).
    fn spawn(&mut self, name: &'static str, mut command: Command) -> Result<()> {
        let log = self.dir.join(format!("{name}.out"));
        let out = std::fs::File::create(&log)?;
        command
            .env("SLURM_CONF", &self.conf)
            .stdin(Stdio::null())
            .stdout(out.try_clone()?)
            .stderr(out);
        let process = OwnedProcess::spawn(name, &mut command)?;
        self.daemons.push(Daemon { process, log });
        Ok(())
    }

    /// A Slurm client command (sbatch, squeue, sinfo, scancel, scontrol, or a script that runs
    /// them) pointed at this cluster.
    pub fn client(&self, program: impl AsRef<std::ffi::OsStr>) -> Command {
        let mut command = Command::new(program);
        command.env("SLURM_CONF", &self.conf);
        command
    }

    /// Polls `poll` until it gives a value, at most `limit`; fails early when a daemon died or
    /// Ctrl-C arrived.
    pub fn wait_until<T>(
        &mut self,
        what: &str,
        limit: Duration,
        mut poll: impl FnMut(&Cluster) -> Result<Option<T>>,
    ) -> Result<T> {
        let start = Instant::now();
        loop {
            interrupt::check()?;
            if let Some(value) = poll(self)? {
                return Ok(value);
            }
            for daemon in &mut self.daemons {
                if let Some(status) = daemon.process.exited()? {
                    bail!(
                        "{} exited ({status}) while waiting for {what}; its output:\n{}",
                        daemon.process.name,
                        tail(&daemon.log)
                    );
                }
            }
            if start.elapsed() > limit {
                bail!(
                    "waited {} s for {what} in vain; daemons' output:\n{}",
                    limit.as_secs(),
                    self.logs()
                );
            }
            std::thread::sleep(POLL);
        }
    }

    /// The end of every daemon's output, for error messages.
    pub fn logs(&self) -> String {
        self.daemons
            .iter()
            .map(|d| format!("--- {}:\n{}", d.process.name, tail(&d.log)))
            .collect::<Vec<_>>()
            .join("\n")
    }

    /// Cancels every job, stops the daemons (slurmd, slurmctld, munged) by their pids, then ends
    /// and reaps whatever this process adopted (job steps). Idempotent.
    pub fn stop(&mut self) -> Result<()> {
        if self.daemons.is_empty() {
            return Ok(());
        }
        let mut problems = Vec::new();
        if let Err(e) = self.cancel_all_jobs() {
            problems.push(format!("cancelling the jobs: {e:#}"));
        }
        while let Some(mut daemon) = self.daemons.pop() {
            if let Err(e) = daemon.process.stop() {
                problems.push(format!("{e:#}"));
            }
        }
        if let Err(e) = owned::reap_adopted() {
            problems.push(format!("reaping job steps: {e:#}"));
        }
        if problems.is_empty() {
            Ok(())
        } else {
            bail!("stopping the cluster: {}", problems.join("; "))
        }
    }

    fn cancel_all_jobs(&self) -> Result<()> {
        let controller_alive = self.daemons.iter().any(|d| d.process.name == "slurmctld");
        if !controller_alive {
            return Ok(());
        }
        let jobs = command_output(self.client("squeue").args(["-h", "-o", "%A"]))?;
        let jobs: Vec<&str> = jobs.split_whitespace().collect();
        if jobs.is_empty() {
            return Ok(());
        }
        command_output(self.client("scancel").args(&jobs))?;
        let start = Instant::now();
        while start.elapsed() < STOP_LIMIT {
            let running =
                command_output(self.client("squeue").args(["-h", "-t", "R,CG", "-o", "%A"]))?;
            if running.trim().is_empty() {
                return Ok(());
            }
            std::thread::sleep(POLL);
        }
        bail!(
            "jobs still running {} s after scancel",
            STOP_LIMIT.as_secs()
        )
    }
}

impl Drop for Cluster {
    fn drop(&mut self) {
        if let Err(e) = self.stop() {
            eprintln!("cluster-test: {e:#}");
        }
    }
}

/// The configuration of the one-node cluster (facts measured with Debian's slurm-wlm 22.05 in
/// a container without systemd, as root: see docs/cluster.md). No AccountingStorageType line:
/// 22.05 has no `accounting_storage/none`.
fn slurm_conf(
    dir: &Path,
    socket: &Path,
    host: &str,
    cpus: usize,
    memory_mb: u64,
    (controller_port, node_port): (u16, u16),
) -> String {
    let d = dir.display();
    format!(
        "ClusterName=octoftc
SlurmctldHost={host}(127.0.0.1)
SlurmctldPort={controller_port}
SlurmdPort={node_port}
AuthType=auth/munge
AuthInfo=socket={socket}
CredType=cred/munge
SlurmUser=root
SlurmdUser=root
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
MpiDefault=none
MailProg=/bin/true
ReturnToService=2
StateSaveLocation={d}/state
SlurmdSpoolDir={d}/spool
SlurmctldPidFile={d}/slurmctld.pid
SlurmdPidFile={d}/slurmd.pid
SlurmctldLogFile={d}/slurmctld.log
SlurmdLogFile={d}/slurmd.log
NodeName={NODE} NodeAddr=127.0.0.1 CPUs={cpus} RealMemory={memory_mb} State=UNKNOWN
PartitionName=main Nodes={NODE} Default=YES MaxTime=INFINITE State=UP
",
        socket = socket.display()
    )
}

/// slurmctld accepts to run only on the host named by SlurmctldHost: this one's short name.
fn controller_host() -> Result<String> {
    let name = std::fs::read_to_string("/proc/sys/kernel/hostname")?;
    let short = name.trim().split('.').next().unwrap_or_default();
    if short.is_empty() {
        bail!("this machine has no host name");
    }
    Ok(short.to_string())
}

/// The node's memory as slurmd measures it (`slurmd -C`): configuring more would drain the
/// node, and the scripts' `--mem` must fit.
fn real_memory() -> Result<u64> {
    let line = command_output(Command::new("slurmd").arg("-C"))?;
    line.split_whitespace()
        .find_map(|field| field.strip_prefix("RealMemory="))
        .and_then(|m| m.parse().ok())
        .with_context(|| format!("no RealMemory in `slurmd -C`: {line}"))
}

/// Two TCP ports free now, so that the test's daemons do not meet a cluster of the machine.
fn free_ports() -> Result<(u16, u16)> {
    let a = std::net::TcpListener::bind("127.0.0.1:0")?;
    let b = std::net::TcpListener::bind("127.0.0.1:0")?;
    Ok((a.local_addr()?.port(), b.local_addr()?.port()))
}

/// 1024 random bytes, owned by the `munge` user, mode 0400 (what munged checks).
fn write_munge_key(path: &Path) -> Result<()> {
    let mut key = vec![0u8; 1024];
    std::fs::File::open("/dev/urandom")?.read_exact(&mut key)?;
    let mut file = std::fs::OpenOptions::new()
        .write(true)
        .create_new(true)
        .mode(0o400)
        .open(path)
        .with_context(|| format!("creating {}", path.display()))?;
    std::io::Write::write_all(&mut file, &key)?;
    let id = |flag: &str| -> Result<u32> {
        command_output(Command::new("id").args([flag, "munge"]))?
            .trim()
            .parse()
            .context("`id munge` printed no number")
    };
    std::os::unix::fs::chown(path, Some(id("-u")?), Some(id("-g")?))?;
    std::fs::set_permissions(path, std::fs::Permissions::from_mode(0o400))?;
    Ok(())
}

/// Runs `command`; its stdout, or an error with its stderr.
pub fn command_output(command: &mut Command) -> Result<String> {
    let program = format!("{command:?}");
    let output = command
        .stdin(Stdio::null())
        .output()
        .with_context(|| format!("cannot start {program}"))?;
    if !output.status.success() {
        bail!(
            "{program} failed ({}): {}{}",
            output.status,
            String::from_utf8_lossy(&output.stdout),
            String::from_utf8_lossy(&output.stderr)
        );
    }
    Ok(String::from_utf8_lossy(&output.stdout).into_owned())
}

/// The last lines of a log file.
pub fn tail(path: &Path) -> String {
    let text = std::fs::read_to_string(path).unwrap_or_default();
    let lines: Vec<&str> = text.lines().collect();
    lines[lines.len().saturating_sub(20)..].join("\n")
}
