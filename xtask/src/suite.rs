//! `cargo xtask test`: every check and test suite, with a summary at the end.

use anyhow::{Result, bail};
use std::path::Path;
use std::process::Command;

use crate::process::{Outcome, run_streaming};
use crate::setup;

/// Debian packages the build and the tests need (beyond what the Rust toolchain image has).
/// gcc builds the C pieces of the tests (the importer's logger and C test FMU, the fixture's
/// logger); binutils gives the `readelf` the FMU dependency tests use; libopenblas-dev (found with
/// pkg-config) is the BLAS/LAPACK that Clarabel's SDP solver in `lmi` links — only `lmi` and
/// `synth` link it, never the FMUs. xtask itself must not depend on `lmi`: it installs these
/// packages before anything that needs them is compiled. fonts-dejavu-core is the TrueType
/// font octoftc's figures are drawn with (plotters through ab_glyph, no fontconfig).
pub const DEBIAN_PACKAGES: &[&str] = &[
    "pkg-config",
    "gcc",
    "binutils",
    "libopenblas-dev",
    "fonts-dejavu-core",
];

/// The fuzz smoke run: seed, number of programs (about 30 s on a loaded 2-core machine) and
/// the time cap.
const FUZZ_SMOKE_SEED: &str = "20261214";
const FUZZ_SMOKE_PROGRAMS: &str = "30000";
const FUZZ_SMOKE_CAP_SECONDS: &str = "110";
/// The same through the FMI 3.0 ABI of the same binaries (issue 11): fewer programs, as an FMI
/// 3.0 program costs more (arrays, every op through the array layout); about 30 s too.
const FUZZ3_SMOKE_SEED: &str = "20261218";
const FUZZ3_SMOKE_PROGRAMS: &str = "10000";
/// The generated FMUs of a system file (the flexible-joint robot; issue 21), through both ABIs
/// in one run: 10 000 programs through each took 5.9 s in all (0 violations) on the loaded
/// 2-core machine (docs/reliability.md, "The generated FMUs of a system file").
const FUZZ_SYSTEM_SMOKE_SEED: &str = "20261225";
const FUZZ_SYSTEM_SMOKE_PROGRAMS: &str = "10000";

/// clippy-driver as the workspace's rustc wrapper, with clippy's arguments as `cargo clippy --
/// -D warnings` passes them (`CLIPPY_ARGS`, separated by `__CLIPPY_HACKERY__`).
struct ClippyInBuild {
    driver: std::path::PathBuf,
}

impl ClippyInBuild {
    fn apply(&self, command: &mut Command) {
        command.env("RUSTC_WORKSPACE_WRAPPER", &self.driver).env(
            "CLIPPY_ARGS",
            "-D__CLIPPY_HACKERY__warnings__CLIPPY_HACKERY__",
        );
    }
}

/// The clippy-driver next to the cargo that runs the suite (rustup puts both in one `bin`), or
/// the first on `PATH`.
fn clippy_in_build() -> Result<ClippyInBuild> {
    let name = format!("clippy-driver{}", std::env::consts::EXE_SUFFIX);
    let beside_cargo = std::env::var_os("CARGO")
        .map(std::path::PathBuf::from)
        .and_then(|c| c.parent().map(|d| d.join(&name)))
        .filter(|p| p.is_file());
    let on_path = || {
        std::env::var_os("PATH").and_then(|paths| {
            std::env::split_paths(&paths)
                .map(|d| d.join(&name))
                .find(|p| p.is_file())
        })
    };
    match beside_cargo.or_else(on_path) {
        Some(driver) => Ok(ClippyInBuild { driver }),
        None => bail!(
            "cannot find {name} beside $CARGO or on PATH: install clippy (`rustup component add clippy`)"
        ),
    }
}

/// clippy's findings (`error:` lines with their location) and cargo's verdict, so a lint
/// failure is visible in the summary.
fn is_lint_summary(line: &str) -> bool {
    line.starts_with("error") || line.starts_with("  --> ") || line.starts_with(" --> ")
}

struct Stage {
    name: &'static str,
    /// The lane it ran in, when two ran at once.
    lane: Option<&'static str>,
    outcome: Outcome,
    /// Seconds since the suite started.
    ended_at: f64,
}

/// What a stage runs, made when the stage starts (a command may depend on what earlier stages
/// of its lane built: the fuzz smoke looks for the test build's binary).
type Step<'a> = Box<dyn FnOnce() -> Result<Command> + Send + 'a>;
/// Which of a stage's output lines the summary keeps.
type Keep = fn(&str) -> bool;

/// How a stage of one lane waits for, or tells, the other lane.
enum Gate {
    None,
    /// Wait until the other lane has packaged the FMUs (or given up on them).
    AwaitPackagedFmus(std::sync::mpsc::Receiver<()>),
    /// Tell the other lane when this stage (the FMUs) has ended, whatever its result.
    Announce(std::sync::mpsc::Sender<()>),
}

/// Runs one stage, its output lines labelled with `lane` when lanes run at once.
fn run_stage(
    name: &'static str,
    lane: Option<&'static str>,
    command: &mut Command,
    keep: Keep,
    suite_started: std::time::Instant,
) -> Result<Stage> {
    let tag = lane.map(|l| format!("[{l}] ")).unwrap_or_default();
    println!("\n{tag}==> {name}");
    let outcome = run_streaming(command, keep, lane)?;
    let ended_at = suite_started.elapsed().as_secs_f64();
    // Printed as each stage ends, so a run stopped by a time limit still says where its time
    // went (the table comes only at the end).
    println!(
        "{tag}==> {name}: {} after {:.0} s (suite at {ended_at:.0} s)",
        if outcome.success { "ok" } else { "FAILED" },
        outcome.elapsed.as_secs_f64(),
    );
    Ok(Stage {
        name,
        lane,
        outcome,
        ended_at,
    })
}

/// Runs a lane's stages one after another (each whatever the one before it gave, as the suite
/// always has: every failure is reported, not only the first).
fn run_lane(
    lane: &'static str,
    steps: Vec<(&'static str, Step<'_>, Keep, Gate)>,
    suite_started: std::time::Instant,
) -> Result<Vec<Stage>> {
    let mut stages = Vec::new();
    for (name, step, keep, gate) in steps {
        if let Gate::AwaitPackagedFmus(rx) = &gate {
            println!("[{lane}] {name} waits for the packaged FMUs of the release lane");
            // An error means the other lane ended without telling: go on, the tests package
            // the FMUs themselves if they find none.
            let _ = rx.recv();
        }
        let outcome = step()
            .and_then(|mut command| run_stage(name, Some(lane), &mut command, keep, suite_started));
        if let Gate::Announce(tx) = gate {
            let _ = tx.send(());
        }
        stages.push(outcome?);
    }
    Ok(stages)
}

/// A copy of the running xtask in target/xtask-suite, for the stages to run: the test build
/// replaces target/debug/xtask while they run.
fn stable_copy_of_this_xtask(root: &Path) -> Result<std::path::PathBuf> {
    let dir = crate::fmus::target_dir(root).join("xtask-suite");
    std::fs::create_dir_all(&dir)?;
    let copy = dir.join(format!("xtask{}", std::env::consts::EXE_SUFFIX));
    let temp = dir.join(format!(".xtask-{}", std::process::id()));
    std::fs::copy(std::env::current_exe()?, &temp)?;
    std::fs::rename(&temp, &copy)?;
    Ok(copy)
}

/// cargo's per-binary result lines, and pytest's last line ("6 passed in 30.28s", with or without
/// its `=` frame).
fn is_summary(line: &str) -> bool {
    let counts = line.contains(" passed") || line.contains(" failed") || line.contains(" error");
    let timed = line
        .trim_matches('=')
        .trim()
        .split(" in ")
        .nth(1)
        .is_some_and(|t| t.trim_end().ends_with('s'));
    line.starts_with("test result:") || (counts && timed)
}

/// A seeded fuzz-campaign run through the `std` ABI (`fmi2` | `fmi3` | `both`) of the pair
/// `fmus` (`octorotor` | `system`, the generated FMUs of the default system file): the binary
/// `cargo test` built (cargo builds a package's binaries for its integration tests), run as it
/// is — `cargo run -p reliability` would unify the dependencies' features over `reliability`
/// alone and build some of them again.
fn fuzz_smoke(
    root: &Path,
    cargo: &str,
    fmus: &str,
    std: &str,
    seed: &str,
    programs: &str,
) -> Command {
    let debug = crate::fmus::target_dir(root).join("debug");
    let built = debug.join(format!("fuzz-campaign{}", std::env::consts::EXE_SUFFIX));
    // The debug cdylibs the reliability tests built (reliability/src/binaries.rs), named, so
    // the campaign does not build them again.
    let cdylibs: [(&str, &str); 2] = if fmus == "system" {
        [
            ("LIPSYS_PLANT_SO", crate::fmus::SYSTEM_BINARIES[0]),
            ("LIPSYS_FTC_SO", crate::fmus::SYSTEM_BINARIES[1]),
        ]
    } else {
        [
            ("OCTOFTC_PLANT_SO", crate::fmus::FMUS[0].model_identifier),
            ("OCTOFTC_FTC_SO", crate::fmus::FMUS[1].model_identifier),
        ]
    };
    let mut c = if built.is_file() {
        let mut c = Command::new(built);
        for (var, name) in cdylibs {
            let so = debug.join(format!(
                "{}{name}{}",
                std::env::consts::DLL_PREFIX,
                std::env::consts::DLL_SUFFIX
            ));
            if so.is_file() {
                c.env(var, so);
            }
        }
        c
    } else {
        let mut c = Command::new(cargo);
        c.args([
            "run",
            "--quiet",
            "-p",
            "reliability",
            "--bin",
            "fuzz-campaign",
            "--",
        ]);
        c
    };
    if fmus == "system" {
        c.args(["--fmus", "system"]);
    }
    c.current_dir(root).args([
        "--std",
        std,
        "--seed",
        seed,
        "--programs",
        programs,
        "--seconds",
        FUZZ_SMOKE_CAP_SECONDS,
    ]);
    c
}

/// fuzz-campaign's figures line, its time-cap notice and its violations.
fn is_fuzz_figure(line: &str) -> bool {
    line.starts_with("fuzz figures:")
        || line.starts_with("the time cap")
        || line.starts_with("VIOLATION")
}

pub fn run(root: &Path) -> Result<()> {
    let suite_started = std::time::Instant::now();
    // Everything the stages need, in one apt-get run: the cross toolchain of the win64 FMU
    // binaries (`cargo xtask fmus` builds both platforms) and Wine for the stage that tests them.
    let windows = crate::cross::debian_packages(&crate::platform::WIN64);
    // The aarch64 Linux cross toolchain and qemu-user (the qemu stage).
    let aarch64 = crate::cross::debian_packages(&crate::platform::AARCH64_LINUX);
    #[cfg(unix)]
    let dist_packages: &[&str] = &crate::dist::PACKAGES;
    #[cfg(not(unix))]
    let dist_packages: &[&str] = &[];
    let packages: Vec<&str> = [
        DEBIAN_PACKAGES,
        &windows,
        crate::cross::WINE_PACKAGES,
        &aarch64,
        crate::cross::QEMU_PACKAGES,
        dist_packages,
    ]
    .concat();
    setup::ensure_debian_packages(&packages)?;
    let python_tests = root.join("tests/requirements.txt").exists()
        && std::fs::read_dir(root.join("tests"))?
            .flatten()
            .any(|e| e.file_name().to_string_lossy().starts_with("test_"));
    let python = if python_tests {
        Some(setup::ensure_venv(root)?)
    } else {
        None
    };

    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    // The xtask stages run this binary (a copy: the test build rewrites target/debug/xtask), not
    // `cargo xtask`: cargo would take target/debug's build lock to check xtask, and wait for
    // the test build of the other lane to release it.
    let xtask = stable_copy_of_this_xtask(root)?;
    let xtask_stage = |args: &'static [&'static str]| -> Step {
        let xtask = xtask.clone();
        Box::new(move || {
            let mut c = Command::new(&xtask);
            c.args(args);
            Ok(c)
        })
    };
    let mut stages = Vec::new();
    stages.push(run_stage(
        "cargo fmt --check",
        None,
        Command::new(&cargo).args(["fmt", "--all", "--check"]),
        is_summary,
        suite_started,
    )?);

    // clippy's lints run inside the test build instead of a `cargo clippy` of their own:
    // cargo's check units (`--emit=metadata`) share nothing with the build units `cargo test`
    // needs, so a separate clippy stage checked every dependency once more (617 s on the loaded
    // machine, measured). With clippy-driver as the workspace's rustc wrapper (exactly what
    // `cargo clippy` sets up), the same lints at `-D warnings` run on every workspace target
    // while it is compiled for the tests; the dependencies are compiled by plain rustc as before.
    let lints = clippy_in_build()?;
    let fmu_dir = crate::fmus::target_dir(root).join("fmu");
    // The FMI 2.0 archives' folders (`aarch64-linux` among them, FMI 2.0.5).
    let expected_platforms = crate::platform::Platform::defaults()?
        .iter()
        .filter_map(|p| p.fmi2_folder)
        .collect::<Vec<_>>()
        .join(",");
    // The packaged FMUs, for the independent-importer test and pytest (named to both, so
    // neither packages them again; a test that finds no file packages the FMUs itself).
    let with_fmus = |command: &mut Command| {
        command
            .env("OCTOROTOR_PLANT_FMU", fmu_dir.join("octorotor_plant.fmu"))
            .env("OCTOROTOR_FTC_FMU", fmu_dir.join("octorotor_ftc.fmu"))
            .env("OCTOFTC_EXPECT_PLATFORMS", &expected_platforms);
    };

    // Two lanes at once: the host's debug build and what runs on it, and the release builds of
    // every platform and what runs on them. They share no build directory (target/debug against
    // target/<triple>/release, target/cross, target/fc), and each lane's stages often leave a
    // core idle (tests under Wine and qemu-user, single-threaded test binaries, links), which
    // the other lane's compiles fill. `cargo test` waits for the packaged FMUs it runs.
    let (packaged_tx, packaged_rx) = std::sync::mpsc::channel::<()>();
    let host_lane: Vec<(&'static str, Step, Keep, Gate)> = vec![
        (
            "cargo clippy (-D warnings) + test build",
            Box::new(|| {
                let mut c = Command::new(&cargo);
                c.args(["test", "--workspace", "--all-targets", "--no-run"]);
                lints.apply(&mut c);
                Ok(c)
            }),
            is_lint_summary,
            Gate::None,
        ),
        (
            "cargo test",
            Box::new(|| {
                let mut c = Command::new(&cargo);
                // Every failing test binary reported, not only the first.
                c.args(["test", "--workspace", "--no-fail-fast"]);
                // The build's wrapper, or cargo would compile every workspace crate again.
                lints.apply(&mut c);
                with_fmus(&mut c);
                Ok(c)
            }),
            is_summary,
            Gate::AwaitPackagedFmus(packaged_rx),
        ),
        // The seeded fuzz smoke run (docs/reliability.md): after the tests, which built the
        // debug FMU binaries it loads and the campaign binary itself (same profile, so nothing
        // more is compiled). Fixed seed and program count; the time cap only keeps a slow
        // machine within the two minutes the issue allows.
        (
            "fuzz smoke",
            Box::new(|| {
                Ok(fuzz_smoke(
                    root,
                    &cargo,
                    "octorotor",
                    "fmi2",
                    FUZZ_SMOKE_SEED,
                    FUZZ_SMOKE_PROGRAMS,
                ))
            }),
            is_fuzz_figure,
            Gate::None,
        ),
        // The FMI 3.0 smoke run (docs/reliability.md, "FMI 3.0"): the FMI 3.0 oracle and ABI.
        (
            "fuzz smoke (FMI 3.0)",
            Box::new(|| {
                Ok(fuzz_smoke(
                    root,
                    &cargo,
                    "octorotor",
                    "fmi3",
                    FUZZ3_SMOKE_SEED,
                    FUZZ3_SMOKE_PROGRAMS,
                ))
            }),
            is_fuzz_figure,
            Gate::None,
        ),
        // The generated FMUs of a system file (docs/reliability.md, "The generated FMUs of a
        // system file"): both ABIs in one run, each program through each.
        (
            "fuzz smoke (generated pair)",
            Box::new(|| {
                Ok(fuzz_smoke(
                    root,
                    &cargo,
                    "system",
                    "both",
                    FUZZ_SYSTEM_SMOKE_SEED,
                    FUZZ_SYSTEM_SMOKE_PROGRAMS,
                ))
            }),
            is_fuzz_figure,
            Gate::None,
        ),
        // The controller on an emulated Cortex-M7 (docs/flight-controller.md; target/fc).
        (
            "fc-test",
            xtask_stage(&["fc-test"]),
            |l| l.starts_with("fc "),
            Gate::None,
        ),
        // The Slurm job array of docs/cluster.md on a one-node Slurm of its own (issue 13):
        // here because this lane ends first (measured: 2035 s against the release lane's 2272 s
        // at the end of qemu); the runner it needs is the release lane's first build.
        (
            "cluster-test",
            xtask_stage(&["cluster-test"]),
            |l| l.starts_with("cluster figures:") || l.starts_with("cluster-test: SKIPPED"),
            Gate::None,
        ),
    ];
    let release_lane: Vec<(&'static str, Step, Keep, Gate)> = vec![
        (
            "cargo xtask fmus",
            xtask_stage(&["fmus"]),
            is_summary,
            Gate::Announce(packaged_tx),
        ),
        // The win64 binaries under Wine against the linux64 ones (docs/fmi.md, "Platforms").
        (
            "wine (win64)",
            xtask_stage(&["wine-test"]),
            is_wine_figure,
            Gate::None,
        ),
        // The aarch64-linux binaries under qemu-user against the x86_64-linux ones (docs/fmi.md,
        // "Platforms").
        (
            "qemu (aarch64)",
            xtask_stage(&["qemu-test"]),
            is_qemu_figure,
            Gate::None,
        ),
        // The release archives of every platform from the builds above, each unpacked and run
        // (README, "Release archives").
        (
            "dist",
            xtask_stage(&["dist"]),
            |l| l.starts_with("dist ") || l.starts_with("glibc floor:"),
            Gate::None,
        ),
    ];
    let (host, release) = std::thread::scope(|scope| {
        let host = scope.spawn(|| run_lane("host", host_lane, suite_started));
        let release = scope.spawn(|| run_lane("release", release_lane, suite_started));
        (
            host.join().expect("the host lane"),
            release.join().expect("the release lane"),
        )
    });
    stages.extend(host?);
    stages.extend(release?);

    if let Some(python) = python {
        let mut pytest = Command::new(python);
        pytest
            .args(["-m", "pytest", "-q", "tests"])
            .current_dir(root);
        with_fmus(&mut pytest);
        // What the fixtures would otherwise ask cargo for, already built: this xtask (`cargo
        // xtask native` would check it under other settings), the runner the test build made,
        // and the test build's wrapper for the fixture FMU's `cargo build`, so it reuses that
        // build instead of compiling the workspace crates once more without clippy.
        pytest.env("OCTOFTC_XTASK", &xtask);
        let octoftc = crate::fmus::target_dir(root)
            .join("debug")
            .join(format!("octoftc{}", std::env::consts::EXE_SUFFIX));
        if octoftc.is_file() {
            pytest.env("OCTOFTC_BIN", octoftc);
        }
        // The synth `dist` built (static OpenBLAS), for `cargo xtask gains` in the fixtures:
        // `cargo run --release -p synth` would build it once more into target/release.
        let synth = crate::release::artefact_dir(root, &crate::platform::LINUX64)?.join("synth");
        if synth.is_file() {
            pytest.env("OCTOFTC_SYNTH", synth);
        }
        lints.apply(&mut pytest);
        stages.push(run_stage(
            "pytest",
            None,
            &mut pytest,
            is_summary,
            suite_started,
        )?);
    }

    println!("\n==> summary");
    // The stage table first (what CI time goes to), then each stage's kept lines.
    println!("| stage | lane | result | seconds | ended at (s) |\n|---|---|---|---:|---:|");
    for s in &stages {
        let verdict = if s.outcome.success { "ok" } else { "FAILED" };
        println!(
            "| {} | {} | {verdict} | {:.0} | {:.0} |",
            s.name,
            s.lane.unwrap_or("—"),
            s.outcome.elapsed.as_secs_f64(),
            s.ended_at
        );
    }
    let total: f64 = stages.iter().map(|s| s.outcome.elapsed.as_secs_f64()).sum();
    println!(
        "| all stages, one after another | | | {total:.0} | |\n| the suite (two lanes at once, with the setup) | | | {:.0} | |",
        suite_started.elapsed().as_secs_f64()
    );
    for line in crate::release::build_audit(root) {
        println!("build audit: {line}");
    }
    let mut failed = Vec::new();
    for s in &stages {
        let verdict = if s.outcome.success { "ok" } else { "FAILED" };
        println!(
            "{:<20} {verdict:<7} {:>7.1} s",
            s.name,
            s.outcome.elapsed.as_secs_f64()
        );
        // cargo's per-binary results summed into one line, every other kept line as it is.
        if let Some(total) = aggregate_cargo_results(&s.outcome.kept) {
            println!("    {total}");
        }
        s.outcome
            .kept
            .iter()
            .filter(|line| !line.starts_with("test result:"))
            .for_each(|line| println!("    {line}"));
        if !s.outcome.success {
            failed.push(s.name);
        }
    }
    if !failed.is_empty() {
        bail!("failed: {}", failed.join(", "));
    }
    Ok(())
}

/// The Wine stage's figures: the import tables, the fuzz run, the agreement with Linux.
fn is_wine_figure(line: &str) -> bool {
    line.starts_with("wine ") || line.starts_with("imports of") || is_summary(line)
}

/// The qemu stage's figures: the binaries' checks, the tests, the agreement with x86_64.
fn is_qemu_figure(line: &str) -> bool {
    line.starts_with("qemu ") || is_summary(line)
}

/// Sums cargo's per-binary "test result:" lines into one.
fn aggregate_cargo_results(lines: &[String]) -> Option<String> {
    let results: Vec<&String> = lines
        .iter()
        .filter(|l| l.starts_with("test result:"))
        .collect();
    if results.is_empty() {
        return None;
    }
    let count = |line: &str, word: &str| -> u64 {
        line.split(';')
            .find_map(|part| {
                let part = part
                    .trim()
                    .trim_start_matches("test result: ok.")
                    .trim_start_matches("test result: FAILED.");
                part.trim()
                    .strip_suffix(word)
                    .and_then(|n| n.trim().parse().ok())
            })
            .unwrap_or(0)
    };
    let (passed, failed, ignored) = results.iter().fold((0, 0, 0), |(p, f, i), l| {
        (
            p + count(l, "passed"),
            f + count(l, "failed"),
            i + count(l, "ignored"),
        )
    });
    Some(format!(
        "test result: {passed} passed; {failed} failed; {ignored} ignored ({} test binaries)",
        results.len()
    ))
}
