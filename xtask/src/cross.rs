//! Cross builds for the platforms rustup cannot add here (no downloads): Debian's own Rust
//! (`rustc-web`/`cargo-web`, with the standard library's sources in `rust-web-src`, where that
//! rustc's sysroot looks for them) builds the standard library for the target itself
//! (`-Zbuild-std`, allowed on a stable compiler by `RUSTC_BOOTSTRAP=1`), linked by Debian's
//! mingw gcc (Windows) or by zig at the glibc floor (aarch64 Linux, [`crate::zig`]): one row of
//! [`TOOLCHAINS`] per target. The Linux build
//! stays on the project's own toolchain; only the cross artefacts come from Debian's compiler,
//! in a target directory of their own (`target/cross`), so the two compilers never share build
//! outputs. The standard library is built once per profile and
//! then cached there: every cross build is `--release`, tests included.

use anyhow::Result;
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
    /// The cross binutils' prefix: its `-ar` archives the `cc`-built C files, its `-strip`,
    /// `-objdump` and `-readelf` read the binaries; with [`Linker::Gcc`] its `-gcc` links them
    /// (and compiles the C files).
    pub binutils_prefix: &'static str,
    linker: Linker,
    /// The Debian packages of those binutils (and gcc) and of the target's C library for
    /// running the binaries, beyond [`DEBIAN_RUST`].
    packages: &'static [&'static str],
}

/// What links a target's binaries and compiles its C files.
enum Linker {
    /// `<binutils_prefix>-gcc`.
    Gcc,
    /// zig at the glibc floor ([`crate::zig`]): Linux binaries that load on old systems.
    Zig,
}

/// Every cross build this host makes: one row per target, one code path for all.
const TOOLCHAINS: [Toolchain; 2] = [
    Toolchain {
        target: "x86_64-win7-windows-gnu",
        binutils_prefix: "x86_64-w64-mingw32",
        linker: Linker::Gcc,
        packages: &["gcc-mingw-w64-x86-64"],
    },
    Toolchain {
        target: "aarch64-unknown-linux-gnu",
        binutils_prefix: "aarch64-linux-gnu",
        linker: Linker::Zig,
        // The binutils, and the aarch64 glibc qemu-user loads the binaries against (`-L`).
        packages: &["binutils-aarch64-linux-gnu", "libc6-arm64-cross"],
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
    let toolchain = toolchain(platform)?;
    let triple = toolchain.target;
    let prefix = toolchain.binutils_prefix;
    let env_triple = triple.replace('-', "_");
    let mut command = match toolchain.linker {
        Linker::Gcc => {
            let mut c = Command::new(DEBIAN_CARGO);
            c.arg(subcommand)
                .args(["--target", triple])
                .env(target_setting(platform, "LINKER")?, format!("{prefix}-gcc"))
                .env(format!("CC_{env_triple}"), format!("{prefix}-gcc"));
            c
        }
        Linker::Zig => crate::zig::cargo(root, DEBIAN_CARGO, subcommand, triple)?,
    };
    command
        .args(["--release", "-Zbuild-std=std,panic_unwind"])
        .args(crate::release::FEATURE_UNIFICATION)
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
        .env(format!("AR_{env_triple}"), format!("{prefix}-ar"));
    Ok(command)
}

/// Builds `packages` (release) for `platform` (`crate::release::build`, which says what and
/// how long).
pub fn build(root: &Path, platform: &Platform, packages: &[&str]) -> Result<()> {
    crate::release::build(root, platform, packages)
}
