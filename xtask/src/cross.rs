//! Cross builds for the platforms rustup cannot add here (no downloads): Debian's own Rust
//! (`rustc-web`/`cargo-web`, with the standard library's sources in `rust-web-src`, where that
//! rustc's sysroot looks for them) builds the standard library for the target itself
//! (`-Zbuild-std`, allowed on a stable compiler by `RUSTC_BOOTSTRAP=1`), linked by Debian's
//! cross gcc: one row of [`TOOLCHAINS`] per target (Windows, aarch64 Linux). The Linux build
//! stays on the project's own toolchain; only the cross artefacts come from Debian's compiler,
//! in a target directory of their own (`target/cross`), so the two compilers never share build
//! outputs. The standard library is built once per profile and
//! then cached there: every cross build is `--release`, tests included.

use anyhow::{Result, bail};
use std::path::{Path, PathBuf};
use std::process::Command;

use crate::platform::Platform;

/// Debian's compiler and cargo (not rustup's proxies in `~/.cargo/bin`).
const DEBIAN_RUSTC: &str = "/usr/bin/rustc";
const DEBIAN_CARGO: &str = "/usr/bin/cargo";

/// Debian's Wine (64-bit only: the Windows binaries are x86-64), which runs them here.
pub const WINE_PACKAGES: &[&str] = &["wine64"];

/// Debian's qemu-user (`qemu-aarch64`), which runs the aarch64 Linux binaries here.
pub const QEMU_PACKAGES: &[&str] = &["qemu-user"];

/// Debian's Rust, shared by every cross build: the compiler, its cargo and the standard
/// library's sources that `-Zbuild-std` compiles.
const DEBIAN_RUST: &[&str] = &["rustc-web", "cargo-web", "rust-web-src"];

/// One cross target: what links and strips its binaries, and where that comes from.
pub struct Toolchain {
    /// The Rust target triple (`Platform::cross_target`).
    pub target: &'static str,
    /// The cross binutils' prefix: its `-gcc` links (and compiles the `cc`-built C files), its
    /// `-ar` archives them, its `-strip`, `-objdump` and `-readelf` read the binaries.
    pub binutils_prefix: &'static str,
    /// The Debian packages of that gcc and of the target's C library, beyond [`DEBIAN_RUST`].
    packages: &'static [&'static str],
}

/// Every cross build this host makes: one row per target, one code path for all.
const TOOLCHAINS: [Toolchain; 2] = [
    Toolchain {
        target: "x86_64-win7-windows-gnu",
        binutils_prefix: "x86_64-w64-mingw32",
        packages: &["gcc-mingw-w64-x86-64"],
    },
    Toolchain {
        target: "aarch64-unknown-linux-gnu",
        binutils_prefix: "aarch64-linux-gnu",
        packages: &["gcc-aarch64-linux-gnu", "libc6-dev-arm64-cross"],
    },
];

/// The cross toolchain of `platform`.
pub fn toolchain(platform: &Platform) -> Result<&'static Toolchain> {
    let triple = triple(platform)?;
    TOOLCHAINS
        .iter()
        .find(|t| t.target == triple)
        .ok_or_else(|| anyhow::anyhow!("no cross toolchain for {triple}"))
}

/// The Debian packages of the cross toolchain for `platform` (empty for a native build).
pub fn debian_packages(platform: &Platform) -> Vec<&'static str> {
    match toolchain(platform) {
        Ok(t) => [DEBIAN_RUST, t.packages].concat(),
        Err(_) => Vec::new(),
    }
}

/// The cross gcc's prefix for `platform` (`x86_64-w64-mingw32`, `aarch64-linux-gnu`).
pub fn binutils_prefix(platform: &Platform) -> Result<&'static str> {
    Ok(toolchain(platform)?.binutils_prefix)
}

/// The name of cargo's per-target setting `key` (`RUNNER`, `LINKER`) for `platform`:
/// `CARGO_TARGET_AARCH64_UNKNOWN_LINUX_GNU_RUNNER`.
pub fn target_setting(platform: &Platform, key: &str) -> Result<String> {
    let triple = triple(platform)?;
    Ok(format!(
        "CARGO_TARGET_{}_{key}",
        triple.replace('-', "_").to_uppercase()
    ))
}

/// `target/cross` (under `CARGO_TARGET_DIR` if set).
pub fn target_dir(root: &Path) -> PathBuf {
    crate::fmus::target_dir(root).join("cross")
}

/// Where the release artefacts of `platform` land.
pub fn artefact_dir(root: &Path, platform: &Platform) -> Result<PathBuf> {
    let triple = triple(platform)?;
    Ok(target_dir(root).join(triple).join("release"))
}

fn triple(platform: &Platform) -> Result<&'static str> {
    platform
        .cross_target
        .ok_or_else(|| anyhow::anyhow!("{} is built natively", platform.name()))
}

/// `cargo <subcommand> --release` for `platform` with Debian's toolchain; the caller adds the
/// packages and any runner.
pub fn cargo(root: &Path, platform: &Platform, subcommand: &str) -> Result<Command> {
    crate::setup::ensure_debian_packages(&debian_packages(platform))?;
    let triple = triple(platform)?;
    let prefix = binutils_prefix(platform)?;
    let env_triple = triple.replace('-', "_");
    let mut command = Command::new(DEBIAN_CARGO);
    command
        .arg(subcommand)
        .args([
            "--release",
            "-Zbuild-std=std,panic_unwind",
            "--target",
            triple,
        ])
        .arg("--target-dir")
        .arg(target_dir(root))
        .current_dir(root)
        // rustup's environment must not leak into Debian's cargo.
        .env_remove("RUSTUP_TOOLCHAIN")
        .env_remove("RUSTC_WRAPPER")
        .env_remove("RUSTFLAGS")
        .env_remove("CARGO_ENCODED_RUSTFLAGS")
        .env("RUSTC", DEBIAN_RUSTC)
        .env("RUSTC_BOOTSTRAP", "1")
        .env(target_setting(platform, "LINKER")?, format!("{prefix}-gcc"))
        .env(format!("CC_{env_triple}"), format!("{prefix}-gcc"))
        .env(format!("AR_{env_triple}"), format!("{prefix}-ar"));
    Ok(command)
}

/// Builds `packages` (release) for `platform`.
pub fn build(root: &Path, platform: &Platform, packages: &[&str]) -> Result<()> {
    let mut command = cargo(root, platform, "build")?;
    command.arg("--quiet");
    for p in packages {
        command.args(["-p", p]);
    }
    println!(
        "xtask: cross-building {packages:?} for {} with Debian's rustc (the standard library \
         is built once, then cached in {})",
        platform.name(),
        target_dir(root).display()
    );
    let started = std::time::Instant::now();
    let status = command.status()?;
    if !status.success() {
        bail!(
            "the {} cross build of {packages:?} failed ({status})",
            platform.name()
        );
    }
    println!(
        "xtask: {} cross build of {packages:?}: {:.0} s",
        platform.name(),
        started.elapsed().as_secs_f64()
    );
    Ok(())
}
