//! The release builds of everything shipped (the FMUs' binaries, `octoftc`, `synth`), for
//! every platform, in one place: which cargo builds them, with which linker, into which
//! target directory. Every stage that needs a shipped binary (`fmus`, `paper`, the Wine and
//! qemu stages, `dist`) asks here, so a binary is built once and found again by the others.
//!
//! | platform | cargo | linker | artefacts |
//! |---|---|---|---|
//! | host x86-64 Linux | the project's (`$CARGO`) via cargo-zigbuild | zig at glibc 2.17 | `target/x86_64-unknown-linux-gnu/release` |
//! | aarch64 Linux | Debian's, `-Zbuild-std`, via cargo-zigbuild | zig at glibc 2.17 | `target/cross/aarch64-unknown-linux-gnu/release` |
//! | Windows | Debian's, `-Zbuild-std` | mingw gcc | `target/cross/x86_64-win7-windows-gnu/release` |
//! | another host (a Mac, Windows) | the host's | the host's | `target/release` |
//!
//! The host's shipped build has a `--target` of its own so that changing its linker never
//! invalidates the plain `target/release` build a developer makes (and the build scripts keep
//! the host's linker). The profile is always `release`.
//!
//! **One build per target.** Cargo unifies the features of the dependencies over the packages
//! one invocation selects, so `cargo build -p reliability` after `cargo build -p octoftc` would
//! build `num-traits`, `clap`, `flate2`, … again with other features, and with them every crate
//! above them (nalgebra, the FMU crates). Every release invocation here (and every cross test
//! invocation, `cross::cargo`) therefore unifies over the whole workspace
//! ([`FEATURE_UNIFICATION`]): each dependency has one feature set per target and mode, whatever
//! a stage selects, so the FMUs, `octoftc`, `synth` and the reliability campaign share one
//! dependency build, and the cross tests (which add the dev-dependencies' features) one more.

use anyhow::{Context, Result, bail};
use std::path::{Path, PathBuf};
use std::process::Command;

use crate::platform::{LINUX64, Platform};
use crate::{cross, fmus};

/// What every platform's release build holds: the octorotor FMU crates, the generic binaries of
/// the FMUs `octoftc fmus --system` writes for any system file, and the runner.
pub const SHIPPED: [&str; 5] = [
    "fmu-plant",
    "fmu-controller",
    "lipsys-plant-fmu",
    "lipsys-ftc-fmu",
    "octoftc",
];

/// cargo's workspace-wide feature unification (unstable: `-Zfeature-unification`, with
/// `RUSTC_BOOTSTRAP=1` for Debian's cargo and cargo's channel override for the project's, as
/// `-Zbuild-std` and cargo-zigbuild do).
pub const FEATURE_UNIFICATION: [&str; 3] = [
    "-Zfeature-unification",
    "--config",
    "resolver.feature-unification=\"workspace\"",
];

/// The Rust target of the host's own shipped build when it is linked by zig.
const HOST_ZIG_TRIPLE: &str = "x86_64-unknown-linux-gnu";

/// Whether `platform`'s build is the host's, linked by zig.
fn host_zig(platform: &Platform) -> bool {
    platform.is_host() && *platform == LINUX64
}

/// `cargo <subcommand> --release` for `platform`'s shipped binaries: the caller adds the
/// packages (and any runner).
pub fn cargo(root: &Path, platform: &Platform, subcommand: &str) -> Result<Command> {
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    if !platform.is_host() {
        return cross::cargo(root, platform, subcommand);
    }
    let mut command = if host_zig(platform) {
        crate::zig::cargo(root, &cargo, subcommand, HOST_ZIG_TRIPLE)?
    } else {
        let mut c = Command::new(&cargo);
        c.arg(subcommand);
        c
    };
    command
        .arg("--release")
        .args(FEATURE_UNIFICATION)
        .env("__CARGO_TEST_CHANNEL_OVERRIDE_DO_NOT_USE_THIS", "nightly")
        .current_dir(root);
    Ok(command)
}

/// Where `platform`'s release artefacts land.
pub fn artefact_dir(root: &Path, platform: &Platform) -> Result<PathBuf> {
    if !platform.is_host() {
        return cross::artefact_dir(root, platform);
    }
    let target = fmus::target_dir(root);
    Ok(if host_zig(platform) {
        target.join(HOST_ZIG_TRIPLE).join("release")
    } else {
        target.join("release")
    })
}

/// The `strip` that reads `platform`'s binaries.
pub fn strip(platform: &Platform) -> Result<String> {
    Ok(if platform.is_host() {
        "strip".into()
    } else {
        format!("{}-strip", cross::binutils_prefix(platform)?)
    })
}

/// Builds `packages` (release) for `platform`, saying what and how long.
pub fn build(root: &Path, platform: &Platform, packages: &[&str]) -> Result<()> {
    let mut command = cargo(root, platform, "build")?;
    command.arg("--quiet");
    for p in packages {
        command.args(["-p", p]);
    }
    let how = if platform.is_host() {
        "the project's rustc".to_string()
    } else {
        format!(
            "Debian's rustc (the standard library is built once, then cached in {})",
            cross::target_dir(root).display()
        )
    };
    println!(
        "xtask: building {packages:?} for {} with {how}",
        platform.name()
    );
    let started = std::time::Instant::now();
    let status = command
        .status()
        .with_context(|| format!("cannot run the {} build", platform.name()))?;
    if !status.success() {
        bail!(
            "the {} release build of {packages:?} failed ({status})",
            platform.name()
        );
    }
    println!(
        "xtask: {} release build of {packages:?}: {:.0} s",
        platform.name(),
        started.elapsed().as_secs_f64()
    );
    Ok(())
}

/// Builds [`SHIPPED`] for `platform`; returns its artefact directory.
pub fn build_shipped(root: &Path, platform: &Platform) -> Result<PathBuf> {
    build(root, platform, &SHIPPED)?;
    artefact_dir(root, platform)
}

/// What the release builds made more than once, for the summary of `cargo xtask test`: per
/// target directory, how many builds of the standard library (`-Zbuild-std`: one expected) and
/// which crates were compiled in more than one configuration (another feature set or profile),
/// read from the `lib<crate>-<hash>.rlib` files of its `deps/`.
pub fn build_audit(root: &Path) -> Vec<String> {
    let target = fmus::target_dir(root);
    let mut dirs = vec![target.join(HOST_ZIG_TRIPLE).join("release/deps")];
    if let Ok(entries) = std::fs::read_dir(cross::target_dir(root)) {
        for entry in entries.flatten() {
            dirs.push(entry.path().join("release/deps"));
        }
    }
    let mut lines = Vec::new();
    for dir in dirs.iter().filter(|d| d.is_dir()) {
        let mut counts = std::collections::BTreeMap::<String, usize>::new();
        for entry in std::fs::read_dir(dir).into_iter().flatten().flatten() {
            let name = entry.file_name().to_string_lossy().into_owned();
            if let Some(stem) = name
                .strip_prefix("lib")
                .and_then(|n| n.strip_suffix(".rlib"))
                && let Some((krate, _hash)) = stem.rsplit_once('-')
            {
                *counts.entry(krate.to_string()).or_default() += 1;
            }
        }
        let twice: Vec<String> = counts
            .iter()
            .filter(|(_, n)| **n > 1)
            .map(|(k, n)| format!("{k} ×{n}"))
            .collect();
        let label = dir
            .parent()
            .and_then(Path::parent)
            .and_then(Path::file_name)
            .unwrap_or_default()
            .to_string_lossy()
            .into_owned();
        lines.push(format!(
            "{label}: {} std build(s), {} crates; built more than once: {}",
            counts.get("std").copied().unwrap_or(0),
            counts.len(),
            if twice.is_empty() {
                "none".into()
            } else {
                twice.join(", ")
            }
        ));
    }
    lines
}
