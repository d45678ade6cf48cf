//! `cargo xtask <command>`: the project's automation, in Rust so it runs wherever cargo does.
//!
//! - `paper`: builds the FMUs and the runner, then `octoftc paper --out out/paper`: the paper's
//!   three scenarios × every controller through the FMUs, with the metrics, the report and the
//!   figures;
//! - `test`: installs what a fresh machine lacks, then runs every check and test suite;
//! - `gains`: regenerates the committed default gains file (or, with `--plant`/`--out`, another
//!   plant's) with `synth design`, run as a subprocess: xtask must not depend on `lmi`/`synth`,
//!   whose BLAS it installs;
//! - `fmus`: builds and packages the plant and controller FMUs into `target/fmu/` (linux64,
//!   win64 and aarch64-linux binaries; `--platform linux64` for the quick Linux-only build),
//!   with the SSP file of their closed loop (`octoftc.ssp`);
//! - `wine-test`: the Windows binaries (FMU DLLs, `octoftc.exe`, the reliability campaign)
//!   tested under Wine against the Linux ones (run by `test`);
//! - `qemu-test`: the aarch64 Linux binaries (FMU `.so` files, tests, `octoftc`) tested under
//!   qemu-user against the x86_64 ones (run by `test`);
//! - `dist`: the release archives of the tools for x86_64-linux, aarch64-linux and
//!   x86_64-windows under `target/dist`, each tested natively, under qemu-user or under Wine;
//! - `native`: writes one native closed-loop run as CSV under the FMU variable names;
//! - `cluster-test`: runs the Slurm job array of docs/cluster.md on a one-node Slurm of its own;
//! - `fc-test`: the controller on an emulated Cortex-M7 flight controller (docs/flight-controller.md).

// Slurm and munge are Unix daemons (and the stage uses Unix signals and process ids).
#[cfg(unix)]
mod cluster;
mod compare;
mod cross;
#[cfg(unix)]
mod dist;
mod fc;
mod fmus;
mod glibc;
#[cfg(unix)]
mod interrupt;
mod native;
#[cfg(unix)]
mod owned;
mod paper;
mod platform;
mod process;
#[cfg(unix)]
mod qemu;
mod release;
mod setup;
#[cfg(unix)]
mod shipped;
mod ssp;
mod suite;
#[cfg(unix)]
mod wine;
mod zig;

use anyhow::{Result, bail};
use platform::Platform;
use std::path::PathBuf;

fn workspace_root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .expect("xtask lives one level below the workspace root")
        .to_path_buf()
}

/// Solver tolerances of the committed default gains (tightened from Clarabel's 1e-8, so that
/// `synth/tests/reproduce.rs` can compare objectives and margins to 1e-6 relative).
const GAINS_TOLERANCES: [&str; 6] = [
    "--gap-abs",
    "1e-12",
    "--gap-rel",
    "1e-10",
    "--feas-tol",
    "1e-10",
];

const USAGE: &str = "usage: cargo xtask <paper [--out DIR] [--plant PLANT.toml --gains GAINS.toml] | test | gains [--plant PLANT.toml] [--out GAINS.toml] \
| fmus [--platform linux64,win64,aarch64-linux|all] [--update-model-descriptions] [--plant PLANT.toml] [--system SYSTEM.toml --gains GAINS.toml --out DIR] | wine-test | qemu-test | dist | fc-test | native --scenario S --controller C --out FILE.csv [--duration D] | cluster-test>";

fn main() {
    if let Err(e) = run() {
        eprintln!("xtask: error: {e:#}");
        std::process::exit(1);
    }
}

fn run() -> Result<()> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let root = workspace_root();
    // Paths given by the caller are relative to where they ran the command.
    let caller_dir = std::env::current_dir()?;
    std::env::set_current_dir(&root)?;
    match args.first().map(String::as_str) {
        Some("paper") => {
            let mut out = root.join("out/paper");
            let mut airframe = Vec::new();
            let mut it = args[1..].iter();
            while let Some(flag) = it.next() {
                let value = it
                    .next()
                    .map(|v| caller_dir.join(v))
                    .ok_or_else(|| anyhow::anyhow!("{flag} needs a path\n{USAGE}"))?;
                match flag.as_str() {
                    "--out" => out = value,
                    // Passed on to `octoftc paper`: the airframe and its gains (issue 12).
                    "--plant" | "--gains" => airframe.extend([flag.into(), value.into_os_string()]),
                    other => bail!("unknown argument `{other}`\n{USAGE}"),
                }
            }
            paper::run(&root, &out, &airframe)
        }
        Some("test") => suite::run(&root),
        #[cfg(unix)]
        Some("wine-test") => wine::run(&root),
        #[cfg(not(unix))]
        Some("wine-test") => bail!("wine-test runs Wine, which needs a Linux host"),
        #[cfg(unix)]
        Some("qemu-test") => qemu::run(&root),
        #[cfg(unix)]
        Some("dist") => dist::run(&root),
        #[cfg(not(unix))]
        Some("dist") => bail!("dist tests the archives under Wine and qemu-user: a Linux host"),
        #[cfg(not(unix))]
        Some("qemu-test") => bail!("qemu-test runs qemu-user, which needs a Linux host"),
        Some("gains") => {
            let (mut plant, mut out) = (None, root.join(ftc::gains::DEFAULT_GAINS_PATH));
            let mut it = args[1..].iter();
            while let Some(flag) = it.next() {
                let value = it
                    .next()
                    .map(|v| caller_dir.join(v))
                    .ok_or_else(|| anyhow::anyhow!("{flag} needs a path\n{USAGE}"))?;
                match flag.as_str() {
                    "--plant" => plant = Some(value),
                    "--out" => out = value,
                    other => bail!("unknown argument `{other}`\n{USAGE}"),
                }
            }
            // A synth already built (`cargo xtask test` names the one `dist` built), or cargo's.
            let mut command = match std::env::var_os("OCTOFTC_SYNTH")
                .map(PathBuf::from)
                .filter(|p| p.is_file())
            {
                Some(synth) => std::process::Command::new(synth),
                None => {
                    setup::ensure_debian_packages(suite::DEBIAN_PACKAGES)?;
                    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
                    let mut c = std::process::Command::new(cargo);
                    c.args(["run", "--release", "-p", "synth", "--"]);
                    c
                }
            };
            command
                .args(["design", "--out"])
                .arg(&out)
                .args(GAINS_TOLERANCES);
            if let Some(plant) = &plant {
                command.arg("--plant").arg(plant);
            }
            let status = command.status()?;
            if !status.success() {
                bail!(
                    "synth design failed ({status}); {} left as it was",
                    out.display()
                );
            }
            Ok(())
        }
        Some("fmus") => {
            let (mut update, mut platforms, mut plant) = (false, Platform::defaults()?, None);
            let mut system = fmus::SystemRequest::default();
            let mut it = args[1..].iter();
            while let Some(flag) = it.next() {
                match flag.as_str() {
                    "--system" | "--gains" | "--out" => {
                        let path = it
                            .next()
                            .map(|v| caller_dir.join(v))
                            .ok_or_else(|| anyhow::anyhow!("{flag} needs a path\n{USAGE}"))?;
                        system.set(flag, path);
                    }
                    "--update-model-descriptions" => update = true,
                    "--platform" => {
                        let list = it.next().ok_or_else(|| {
                            anyhow::anyhow!(
                                "--platform needs a list (linux64, win64, aarch64-linux, all)\n{USAGE}"
                            )
                        })?;
                        platforms = Platform::parse_list(list)?;
                    }
                    "--plant" => {
                        let path = it
                            .next()
                            .map(|v| caller_dir.join(v))
                            .ok_or_else(|| anyhow::anyhow!("--plant needs a path\n{USAGE}"))?;
                        plant = Some(path);
                    }
                    other => bail!("unknown argument `{other}`\n{USAGE}"),
                }
            }
            // Read the plant file first: a bad one fails before the FMUs are built.
            let airframe = plant
                .map(|path| -> Result<(String, octorotor::PlantParams)> {
                    let params = octorotor::PlantParams::from_toml_file(&path)?;
                    let stem = path.file_stem().unwrap_or_default().to_string_lossy();
                    Ok((stem.into_owned(), params))
                })
                .transpose()?;
            // And the system file's: a bad one, or gains made for another system, fail here.
            let system = system.checked()?;
            let written = fmus::run(&root, &platforms, update)?;
            if let Some(request) = &system {
                fmus::system_fmus(&root, request)?;
            }
            if let Some((name, params)) = &airframe {
                let ssp = written[0].with_file_name("octoftc.ssp");
                ssp::write_with(
                    &written[0],
                    &written[1],
                    &ssp,
                    Some((name.as_str(), params)),
                )?;
                println!("wrote {} with resources/{name}.ssv", ssp.display());
            }
            Ok(())
        }
        Some("native") => {
            let mut native_args = native::parse(&args[1..])?;
            native_args.out = caller_dir.join(&native_args.out);
            native::run(&native_args)
        }
        #[cfg(unix)]
        Some("fc-test") => fc::run(&root),
        #[cfg(not(unix))]
        Some("fc-test") => {
            bail!("fc-test runs QEMU and Debian's toolchains, which need a Linux host")
        }
        #[cfg(unix)]
        Some("cluster-test") => cluster::run(&root),
        #[cfg(not(unix))]
        Some("cluster-test") => bail!("cluster-test runs Slurm, which needs a Unix host"),
        Some(other) => bail!("unknown command `{other}`\n{USAGE}"),
        None => bail!("{USAGE}"),
    }
}
