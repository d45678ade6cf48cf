//! The flight-controller builds, all in `target/fc` (a target directory of their own, so
//! that Debian's compiler never shares outputs with the project's): Debian's cargo and rustc
//! (rustc-web, with the standard library's sources in rust-web-src) build `core` for
//! thumbv7em-none-eabihf once (`-Zbuild-std=core`, no `alloc`: nothing can allocate) and cache
//! it there; the host builds use that rustc's own host `std`. Every build is the `firmware`
//! profile (fat LTO, one codegen unit, abort on panic).

use anyhow::{Context, Result, bail};
use std::path::{Path, PathBuf};
use std::process::Command;

/// The emulated MCU's target and the host's.
pub const THUMB: &str = "thumbv7em-none-eabihf";
pub const HOST: &str = "x86_64-unknown-linux-gnu";
const PROFILE: &str = "firmware";

/// Debian's compiler and cargo (not rustup's proxies), as in `crate::cross`.
const DEBIAN_RUSTC: &str = "/usr/bin/rustc";
const DEBIAN_CARGO: &str = "/usr/bin/cargo";

/// Cortex-M7 (its double-precision FPU: no soft-float calls for f64), linked by binutils'
/// `ld` with cortex-m-rt's script (fc-loop/build.rs); Debian ships no `rust-lld`.
const THUMB_RUSTFLAGS: &str =
    "-C target-cpu=cortex-m7 -C linker=arm-none-eabi-ld -C linker-flavor=ld";

/// The C compiler flags of the example on the M7: its FPU (FPv5, double precision, 16
/// registers) and the hard-float ABI that thumbv7em-none-eabihf uses.
pub const ARM_CFLAGS: &[&str] = &[
    "-mcpu=cortex-m7",
    "-mfpu=fpv5-d16",
    "-mfloat-abi=hard",
    "-mthumb",
    "-O2",
    "-ffunction-sections",
    "-fdata-sections",
    "-Wall",
    "-Wextra",
    "-Werror",
];

/// `target/fc`.
pub fn target_dir(root: &Path) -> PathBuf {
    crate::fmus::target_dir(root).join("fc")
}

/// Where the `firmware` profile's outputs for `target` land.
pub fn out_dir(root: &Path, target: &str) -> PathBuf {
    target_dir(root).join(target).join(PROFILE)
}

fn cargo(root: &Path, subcommand: &str, target: &str) -> Command {
    let mut command = Command::new(DEBIAN_CARGO);
    command
        .args([
            subcommand,
            "--quiet",
            "--profile",
            PROFILE,
            "--target",
            target,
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
        .env(
            "CARGO_TARGET_THUMBV7EM_NONE_EABIHF_RUSTFLAGS",
            THUMB_RUSTFLAGS,
        );
    if target == THUMB {
        command.arg("-Zbuild-std=core");
    }
    command
}

fn status(command: &mut Command, what: &str) -> Result<()> {
    let status = command
        .status()
        .with_context(|| format!("cannot run {command:?}"))?;
    if !status.success() {
        bail!("{what} failed ({status})");
    }
    Ok(())
}

/// fc-loop's binary for `target`: the firmware on THUMB, the host twin on HOST.
pub fn fc_loop(root: &Path, target: &str) -> Result<PathBuf> {
    status(
        cargo(root, "build", target).args(["-p", "fc-loop", "--bin", "fc-loop"]),
        &format!("the {target} build of fc-loop"),
    )?;
    Ok(out_dir(root, target).join("fc-loop"))
}

/// ftc-fc's static library for `target` with `features` (`panic-never`), copied to `name`
/// beside it.
pub fn static_library(root: &Path, target: &str, features: &str, name: &str) -> Result<PathBuf> {
    status(
        cargo(root, "rustc", target).args([
            "-p",
            "ftc-fc",
            "--lib",
            "--crate-type",
            "staticlib",
            "--features",
            features,
        ]),
        &format!("the {target} static library of ftc-fc ({features})"),
    )?;
    let dir = out_dir(root, target);
    let copy = dir.join(name);
    std::fs::copy(dir.join("libftc_fc.a"), &copy)
        .with_context(|| format!("copying libftc_fc.a to {}", copy.display()))?;
    Ok(copy)
}

/// What a C link produced.
pub struct Link {
    pub success: bool,
    /// The linker's and compiler's messages.
    pub messages: String,
}

/// Compiles each of `sources` to its own object in `dir` (so the map names them), then links
/// them with `library` into `output`; `cc` is `gcc` or `arm-none-eabi-gcc`.
pub fn c_program(
    cc: &str,
    cflags: &[&str],
    sources: &[PathBuf],
    library: &Path,
    ldflags: &[String],
    dir: &Path,
    output: &Path,
) -> Result<Link> {
    std::fs::create_dir_all(dir)?;
    let mut objects = Vec::new();
    for source in sources {
        let stem = source.file_stem().unwrap_or_default().to_string_lossy();
        let object = dir.join(format!("{stem}.o"));
        let out = Command::new(cc)
            .args(cflags)
            .arg("-c")
            .arg(source)
            .arg("-o")
            .arg(&object)
            .output()
            .with_context(|| format!("cannot run {cc}"))?;
        if !out.status.success() {
            bail!(
                "{cc} {}:\n{}",
                source.display(),
                String::from_utf8_lossy(&out.stderr)
            );
        }
        objects.push(object);
    }
    let out = Command::new(cc)
        .args(cflags)
        .args(&objects)
        .arg(library)
        .args(ldflags)
        .arg("-o")
        .arg(output)
        .output()
        .with_context(|| format!("cannot run {cc}"))?;
    Ok(Link {
        success: out.status.success(),
        messages: format!(
            "{}{}",
            String::from_utf8_lossy(&out.stdout),
            String::from_utf8_lossy(&out.stderr)
        ),
    })
}

/// The TCG plugin that counts instructions per controller step (fc-loop/plugin).
pub fn plugin(root: &Path) -> Result<PathBuf> {
    let so = target_dir(root).join("libinsn_window.so");
    status(
        Command::new("gcc")
            .args([
                "-shared", "-fPIC", "-O2", "-Wall", "-Wextra", "-Werror", "-o",
            ])
            .arg(&so)
            .arg(root.join("fc-loop/plugin/insn_window.c")),
        "the TCG plugin",
    )?;
    Ok(so)
}
