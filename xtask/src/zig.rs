//! The linker of every shipped Linux binary: zig's `cc` through cargo-zigbuild, so that the
//! `.so` files, `octoftc` and `synth` need no glibc newer than [`GLIBC_FLOOR`] (2.17, the
//! manylinux2014 floor: CentOS 7, RHEL/Alma/Rocky 8 and 9, SLES 12 and 15, Ubuntu ≥ 14.04,
//! Debian ≥ 8) whatever glibc the build machine has.
//!
//! Why zig: a binary linked by the system gcc records the symbol versions of the build
//! machine's glibc (GLIBC_2.34 on this Debian 12, whose `pthread_*` and `__libc_start_main`
//! moved into libc.so.6 in 2.34), and no Debian package carries an older glibc to link
//! against. zig ships stub libraries of every glibc release from 2.17 on, generated from
//! glibc's own abilists, and links against the release named in its target
//! (`x86_64-linux-gnu.2.17`); cargo-zigbuild is the cargo wrapper that passes that target and
//! adapts rustc's linker arguments (maturin's manylinux builds use the same pair). Both come
//! from PyPI's `ziglang` and `cargo-zigbuild` wheels, pinned in `xtask/zig-requirements.txt`,
//! into a venv of their own under `target/zig` — nothing is downloaded from elsewhere, and
//! zig's caches (its compiled C runtime pieces and glibc stubs) stay in that folder too.
//!
//! The one behaviour change: Rust's std on `*-linux-gnu` asks for `-lgcc_s` (the unwinder);
//! cargo-zigbuild links LLVM's libunwind, compiled by zig, statically instead, so the binaries
//! no longer need `libgcc_s.so.1` (the hostile-input and panic tests run on the shipped
//! binaries, so unwinding through them is tested).

use anyhow::{Context, Result};
use std::path::{Path, PathBuf};
use std::process::Command;

use crate::setup;

/// The newest glibc symbol version a shipped Linux binary may need (major, minor).
pub const GLIBC_FLOOR: (u32, u32) = (2, 17);

/// The venv with `zig` and `cargo-zigbuild`, and zig's caches: `target/zig`.
fn dir(root: &Path) -> PathBuf {
    crate::fmus::target_dir(root).join("zig")
}

/// Installs the pinned `ziglang` and `cargo-zigbuild` wheels (once, and again when the pins
/// change); returns the venv.
fn ensure(root: &Path) -> Result<PathBuf> {
    let venv = dir(root).join("venv");
    setup::ensure_venv_at(&venv, &root.join("xtask/zig-requirements.txt"))
        .context("installing zig and cargo-zigbuild from PyPI (xtask/zig-requirements.txt)")?;
    Ok(venv)
}

/// `cargo-zigbuild <subcommand> --target <triple>.2.17`, run with `cargo` (the project's or
/// Debian's): cargo-zigbuild sets zig as `triple`'s linker and C compiler and leaves build
/// scripts and proc-macros to the host's linker.
pub fn cargo(root: &Path, cargo: &str, subcommand: &str, triple: &str) -> Result<Command> {
    let venv = ensure(root)?;
    let cache = dir(root).join("cache");
    let mut command = Command::new(venv.join("bin/cargo-zigbuild"));
    command
        .arg(subcommand)
        .arg("--target")
        .arg(format!("{triple}.{}.{}", GLIBC_FLOOR.0, GLIBC_FLOOR.1))
        .env("CARGO", cargo)
        // cargo-zigbuild finds zig as `python -m ziglang` with the venv's python.
        .env("CARGO_ZIGBUILD_PYTHON_PATH", venv.join("bin/python"))
        .env("CARGO_ZIGBUILD_CACHE_DIR", cache.join("cargo-zigbuild"))
        .env("ZIG_GLOBAL_CACHE_DIR", cache.join("zig"))
        .env("ZIG_LOCAL_CACHE_DIR", cache.join("zig"));
    Ok(command)
}
