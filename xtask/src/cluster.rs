//! `cargo xtask cluster-test`: the cluster path of docs/cluster.md run for real. Brings up a
//! one-node Slurm of its own ([`slurm::Cluster`]), submits a Monte-Carlo sweep through the
//! shipped `cluster/submit.sh` (the job array of `cluster/sweep.sbatch`, then
//! `cluster/merge.sbatch` after it), and checks that the merged result is byte for byte what
//! `octoftc sweep` writes on one machine. Then the failure path: a task that fails leaves the
//! merge pending forever, `octoftc merge` by hand names the missing shard, and resubmitting
//! only that task (as docs/cluster.md says) gives the same bytes again.

mod slurm;

use anyhow::{Context, Result, bail};
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use crate::{interrupt, paper, setup};
use slurm::{Cluster, command_output, tail};

/// What the test needs beyond the build's packages.
pub const PACKAGES: &[&str] = &["slurm-wlm", "munge"];

/// The test's sweep: the job array's tasks and the whole sweep's runs.
const SHARDS: usize = 8;
const RUNS: usize = 400;
/// The task made to fail in the failure path.
const FAILING_TASK: usize = 3;
/// The files compared byte for byte with the one-machine sweep.
const COMPARED: [&str; 3] = ["runs.csv", "sweep.json", "summary.json"];

/// Bounds of the waits: against a hang, not a budget (a sweep takes about 15 s on 2 idle
/// cores, 70 s on a loaded one).
const SWEEP_LIMIT: Duration = Duration::from_secs(300);
const STATE_LIMIT: Duration = Duration::from_secs(30);

/// The sweep of `cluster/sweep.sbatch` on one machine, for the reference result. Its arguments
/// are those of the script: were they to differ, `sweep.json` would, and the test would fail.
fn reference_sweep(install: &Path, out: &Path) -> Command {
    let mut command = Command::new(install.join("octoftc"));
    command
        .arg("sweep")
        .arg("--plant-fmu")
        .arg(install.join("octorotor_plant.fmu"))
        .arg("--controller-fmu")
        .arg(install.join("octorotor_ftc.fmu"))
        .args(["--scenario", "actuator_sensor", "--controller", "proposed"])
        .args(["--param", "loe[2]=0.0:0.95"])
        .args(["--param", "sensor_bias[4]=0.0:0.5"])
        .args(["--param", "fault_time=2:15"])
        .args(["--runs", &RUNS.to_string(), "--seed", "2024", "--quiet"])
        .arg("--out")
        .arg(out);
    command
}

pub fn run(root: &Path) -> Result<()> {
    // SAFETY: geteuid has no preconditions.
    // The daemons run as root (SlurmUser=root, the munge key chowned to munge): without root
    // the test cannot run, and says so.
    if unsafe { libc::geteuid() } != 0 {
        let why = match setup::ensure_debian_packages(PACKAGES) {
            Err(e) => format!("{e:#}"),
            Ok(()) => "slurmctld, slurmd and munged run as root here".into(),
        };
        println!("cluster-test: SKIPPED, not root: {why}");
        return Ok(());
    }
    setup::ensure_debian_packages(PACKAGES)?;
    interrupt::install()?;
    let built = Instant::now();
    let (fmus, binary) = paper::build(root, &[])?;
    let build_time = built.elapsed();
    interrupt::check()?;

    // Declared before the cluster, so dropped after it: the daemons live in it.
    let tmp = tempfile::Builder::new()
        .prefix("octoftc-cluster-")
        .tempdir()
        .context("creating the test's directory")?;
    let work = tmp.path();
    // The install directory of docs/cluster.md: the runner and the two FMUs side by side.
    let install = work.join("octoftc");
    std::fs::create_dir_all(&install)?;
    for file in fmus.iter().chain([&binary]) {
        let name = file.file_name().context("a built file has a name")?;
        std::fs::copy(file, install.join(name))
            .with_context(|| format!("copying {}", file.display()))?;
    }

    let started = Instant::now();
    let reference = work.join("reference");
    run_bounded(
        &mut reference_sweep(&install, &reference),
        work,
        SWEEP_LIMIT,
    )
    .context("the one-machine sweep")?;
    let one_machine = started.elapsed();

    let slurm_dir = work.join("slurm");
    std::fs::create_dir_all(&slurm_dir)?;
    let mut cluster = Cluster::start(&slurm_dir)?;
    let submit = Submit {
        script: root.join("cluster/submit.sh"),
        install: install.clone(),
        work: work.to_path_buf(),
    };

    // The whole sweep: every task succeeds, the merge runs after them.
    let started = Instant::now();
    let out = work.join("sweep");
    let jobs = submit.submit(&cluster, &out, None)?;
    wait_for_merge(&mut cluster, &jobs, &out)?;
    compare(&out.join("merged"), &reference)?;
    let to_merged = started.elapsed();

    // The failure path: a file where a shard's directory goes makes that task fail
    // (`octoftc sweep` never replaces a file), so the merge's afterok can never be satisfied.
    let started = Instant::now();
    let out = work.join("failure");
    let blocker = out.join(format!("shard-{FAILING_TASK}"));
    std::fs::create_dir_all(&out)?;
    std::fs::write(&blocker, "not a directory\n")?;
    let jobs = submit.submit(&cluster, &out, None)?;
    expect_merge_blocked(&mut cluster, &jobs)?;
    command_output(cluster.client("scancel").arg(&jobs.merge))?;
    expect_missing_shard(&install, &out, work)?;
    // Rerun only the failed task, as docs/cluster.md says, with a new merge after it.
    std::fs::remove_file(&blocker)?;
    let rerun = submit.submit(&cluster, &out, Some(&FAILING_TASK.to_string()))?;
    wait_for_merge(&mut cluster, &rerun, &out)?;
    compare(&out.join("merged"), &reference)?;
    let failure_path = started.elapsed();

    cluster.stop()?;
    println!(
        "cluster figures: {SHARDS} shards, {RUNS} runs, {} CPUs; node idle after {:.1} s; \
         merged result after {:.1} s (one machine: {:.1} s); failure path and rerun {:.1} s; \
         {} byte-identical to the one-machine sweep; building the FMUs and the runner {:.1} s",
        cluster.cpus,
        cluster.time_to_idle.as_secs_f64(),
        to_merged.as_secs_f64(),
        one_machine.as_secs_f64(),
        failure_path.as_secs_f64(),
        COMPARED.join(", "),
        build_time.as_secs_f64()
    );
    Ok(())
}

/// How the test runs `cluster/submit.sh`: its settings as the environment variables the
/// script documents.
struct Submit {
    script: PathBuf,
    install: PathBuf,
    work: PathBuf,
}

/// The job ids submit.sh printed.
struct Jobs {
    array: String,
    merge: String,
}

impl Submit {
    fn submit(&self, cluster: &Cluster, out: &Path, tasks: Option<&str>) -> Result<Jobs> {
        let mut command = cluster.client("bash");
        command
            .arg(&self.script)
            .current_dir(&self.work)
            .env("OCTOFTC_OUT", out)
            .env("OCTOFTC_DIR", &self.install)
            .env("OCTOFTC_SHARDS", SHARDS.to_string())
            .env("OCTOFTC_RUNS", RUNS.to_string())
            // One CPU a task, so that a 2-core machine runs two tasks at once.
            .env("OCTOFTC_CPUS", "1");
        match tasks {
            Some(tasks) => command.env("OCTOFTC_TASKS", tasks),
            None => command.env_remove("OCTOFTC_TASKS"),
        };
        let printed = command_output(&mut command)?;
        let words: Vec<&str> = printed.split_whitespace().collect();
        match words.as_slice() {
            ["array", array, "merge", merge] => {
                println!("cluster-test: submitted job array {array}, merge {merge} after it");
                Ok(Jobs {
                    array: array.to_string(),
                    merge: merge.to_string(),
                })
            }
            _ => bail!(
                "submit.sh printed `{}`, not `array ID merge ID`",
                printed.trim()
            ),
        }
    }
}

/// One job's (or array task's) state, from `scontrol -o show job`.
#[derive(Debug)]
struct JobState {
    task: Option<String>,
    state: String,
    reason: String,
}

/// Every record of a job id (an array's id gives one per task).
fn job_states(cluster: &Cluster, id: &str) -> Result<Vec<JobState>> {
    let text = command_output(cluster.client("scontrol").args(["-o", "show", "job", id]))?;
    Ok(text
        .lines()
        .filter(|l| !l.trim().is_empty())
        .map(|line| {
            let field = |name: &str| {
                line.split_whitespace()
                    .find_map(|f| f.strip_prefix(name))
                    .map(str::to_string)
            };
            JobState {
                task: field("ArrayTaskId="),
                state: field("JobState=").unwrap_or_default(),
                reason: field("Reason=").unwrap_or_default(),
            }
        })
        .collect())
}

/// States a job leaves only by being purged.
fn is_final(state: &str) -> bool {
    !matches!(
        state,
        "PENDING" | "RUNNING" | "COMPLETING" | "CONFIGURING" | "SUSPENDED" | "REQUEUED"
    )
}

/// Waits for the merge job to end, and fails unless it completed.
fn wait_for_merge(cluster: &mut Cluster, jobs: &Jobs, out: &Path) -> Result<()> {
    let state = cluster.wait_until("the merge job", SWEEP_LIMIT, |cluster| {
        let states = job_states(cluster, &jobs.merge)?;
        Ok(states
            .into_iter()
            .next()
            .filter(|s| is_final(&s.state) || s.reason == "DependencyNeverSatisfied"))
    })?;
    if state.state != "COMPLETED" {
        let tasks = job_states(cluster, &jobs.array)?;
        bail!(
            "the merge job ended {} ({}); the array's tasks: {tasks:?}; merge log:\n{}",
            state.state,
            state.reason,
            tail(&out.join("logs/merge.out"))
        );
    }
    Ok(())
}

/// After the failing task, every other task completed and the merge waits on a dependency that
/// can never be satisfied.
fn expect_merge_blocked(cluster: &mut Cluster, jobs: &Jobs) -> Result<()> {
    cluster.wait_until("the array's tasks to end", SWEEP_LIMIT, |cluster| {
        let states = job_states(cluster, &jobs.array)?;
        let ended = states.len() == SHARDS && states.iter().all(|s| is_final(&s.state));
        Ok(ended.then_some(()))
    })?;
    for task in job_states(cluster, &jobs.array)? {
        let expected = if task.task.as_deref() == Some(&FAILING_TASK.to_string()) {
            "FAILED"
        } else {
            "COMPLETED"
        };
        if task.state != expected {
            bail!(
                "array task {:?} is {}, expected {expected}",
                task.task,
                task.state
            );
        }
    }
    // slurmctld re-evaluates dependencies on its scheduling passes: wait for the verdict.
    let merge = cluster.wait_until("the merge's dependency verdict", STATE_LIMIT, |cluster| {
        let state = job_states(cluster, &jobs.merge)?.into_iter().next();
        Ok(state.filter(|s| s.reason != "Dependency"))
    })?;
    if merge.state != "PENDING" || merge.reason != "DependencyNeverSatisfied" {
        bail!(
            "after task {FAILING_TASK} failed the merge is {} ({}), expected PENDING \
             (DependencyNeverSatisfied)",
            merge.state,
            merge.reason
        );
    }
    println!(
        "cluster-test: task {FAILING_TASK} failed; the merge is PENDING (DependencyNeverSatisfied)"
    );
    Ok(())
}

/// `octoftc merge` by hand on the shards that exist refuses and names the missing one.
fn expect_missing_shard(install: &Path, out: &Path, work: &Path) -> Result<()> {
    let shards: Vec<PathBuf> = (0..SHARDS)
        .map(|k| out.join(format!("shard-{k}")))
        .filter(|d| d.is_dir())
        .collect();
    let output = Command::new(install.join("octoftc"))
        .arg("merge")
        .arg("--out")
        .arg(work.join("incomplete"))
        .args(&shards)
        .stdin(Stdio::null())
        .output()?;
    let stderr = String::from_utf8_lossy(&output.stderr);
    let named = format!("missing shards: {FAILING_TASK}/{SHARDS}");
    if output.status.success() || !stderr.contains(&named) {
        bail!(
            "octoftc merge of {} shards: {}, expected a failure naming `{named}`; stderr:\n{stderr}",
            shards.len(),
            output.status
        );
    }
    println!("cluster-test: octoftc merge by hand: {}", stderr.trim());
    Ok(())
}

/// The cluster's merged files are the one-machine sweep's, byte for byte.
fn compare(merged: &Path, reference: &Path) -> Result<()> {
    for name in COMPARED {
        let read = |dir: &Path| {
            std::fs::read(dir.join(name))
                .with_context(|| format!("reading {}", dir.join(name).display()))
        };
        let (a, b) = (read(merged)?, read(reference)?);
        if a != b {
            let line = a
                .split(|&c| c == b'\n')
                .zip(b.split(|&c| c == b'\n'))
                .position(|(x, y)| x != y)
                .map_or_else(
                    || "a prefix of the other".to_string(),
                    |i| format!("line {}", i + 1),
                );
            bail!(
                "{name}: the cluster's ({} bytes) differs from one machine's ({} bytes) at {line}",
                a.len(),
                b.len()
            );
        }
    }
    Ok(())
}

/// Runs a command to its end, at most `limit`, killing it on Ctrl-C; its output goes to a
/// file of `work`, shown when it fails.
fn run_bounded(command: &mut Command, work: &Path, limit: Duration) -> Result<()> {
    let log = work.join("command.out");
    let file = std::fs::File::create(&log)?;
    let program = format!("{command:?}");
    let mut child = command
        .stdin(Stdio::null())
        .stdout(file.try_clone()?)
        .stderr(file)
        .spawn()
        .with_context(|| format!("cannot start {program}"))?;
    let start = Instant::now();
    let status = loop {
        if let Some(status) = child.try_wait()? {
            break status;
        }
        if interrupt::requested() || start.elapsed() > limit {
            child.kill()?;
            child.wait()?;
            interrupt::check()?;
            bail!(
                "{program} still running after {} s; killed",
                limit.as_secs()
            );
        }
        std::thread::sleep(Duration::from_millis(100));
    };
    if !status.success() {
        interrupt::check()?; // a Ctrl-C at the terminal reaches the child too
        bail!("{program} failed ({status}):\n{}", tail(&log));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use std::path::Path;

    const MARKER: &str = "<!-- file: ";

    /// The fenced blocks of `doc` that follow a `<!-- file: PATH -->` line: (PATH, content).
    fn quoted_files(doc: &str) -> Vec<(String, String)> {
        let mut quoted = Vec::new();
        let mut lines = doc.split_inclusive('\n');
        while let Some(line) = lines.next() {
            let Some(path) = line.trim_end().strip_prefix(MARKER) else {
                continue;
            };
            let path = path.trim_end_matches("-->").trim().to_string();
            let fence = lines.next().unwrap_or_default();
            assert!(
                fence.starts_with("```"),
                "{path}: no fenced block after its marker"
            );
            let content: String = lines
                .by_ref()
                .take_while(|l| l.trim_end() != "```")
                .collect();
            quoted.push((path, content));
        }
        quoted
    }

    #[test]
    fn docs_cluster_md_quotes_every_cluster_file_byte_for_byte() {
        let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
        let doc = std::fs::read_to_string(root.join("docs/cluster.md")).unwrap();
        let quoted = quoted_files(&doc);
        let mut shipped: Vec<String> = std::fs::read_dir(root.join("cluster"))
            .unwrap()
            .map(|e| format!("cluster/{}", e.unwrap().file_name().to_string_lossy()))
            .collect();
        shipped.sort();
        let mut named: Vec<String> = quoted.iter().map(|(p, _)| p.clone()).collect();
        named.sort();
        assert_eq!(
            named, shipped,
            "docs/cluster.md must quote each file of cluster/ once"
        );
        for (path, content) in quoted {
            let file = std::fs::read_to_string(root.join(&path)).unwrap();
            assert!(
                content == file,
                "docs/cluster.md's copy of {path} differs from the file"
            );
        }
    }

    #[test]
    fn quoted_files_reads_the_block_after_each_marker_only() {
        let doc = "text\n<!-- file: a.sh -->\n```bash\necho a\n\n```\n```\nnot quoted\n```\n";
        assert_eq!(
            quoted_files(doc),
            vec![("a.sh".to_string(), "echo a\n\n".to_string())]
        );
    }
}
