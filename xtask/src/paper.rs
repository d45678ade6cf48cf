//! `cargo xtask paper [--out DIR] [--plant FILE --gains FILE]`: the paper's §V-B study end to end
//! through the FMUs, on SPEC §2's airframe or on the plant file's (with gains designed for it).
//!
//! Installs what a fresh machine lacks (a C compiler for the importer's logger shim, the font
//! the figures are drawn with), builds and packages the FMUs for every platform (`cargo xtask
//! fmus`: linux64, win64 and aarch64-linux from x86-64 Linux), builds the
//! runner in release mode, and runs `octoftc paper --out DIR` (default `out/paper`): the three
//! paper scenarios × every controller through the packaged `.fmu` files, with `metrics.csv`,
//! `report.md`, `claims.json` and the figures.

use anyhow::{Context, Result, bail};
use std::path::Path;
use std::process::Command;

use crate::platform::Platform;
use crate::{fmus, setup};

/// What `octoftc paper` needs beyond the Rust toolchain: gcc (the `cc` crate builds
/// fmi2-import's variadic logger) and DejaVu Sans (plotters draws text with it, through
/// ab_glyph: no fontconfig/freetype).
pub const PACKAGES: &[&str] = &["gcc", "fonts-dejavu-core"];

/// Installs [`PACKAGES`], builds and packages the FMUs and builds the release runner; returns
/// the two FMUs (plant, controller) and the runner binary.
pub fn build(root: &Path) -> Result<(Vec<std::path::PathBuf>, std::path::PathBuf)> {
    setup::ensure_debian_packages(PACKAGES)?;
    let written = fmus::run(root, &Platform::defaults()?, false)?;
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    let status = Command::new(&cargo)
        .args(["build", "--release", "--quiet", "-p", "octoftc"])
        .current_dir(root)
        .status()
        .context("cannot run cargo build")?;
    if !status.success() {
        bail!("cargo build --release -p octoftc failed");
    }
    Ok((written, fmus::target_dir(root).join("release/octoftc")))
}

/// `airframe`: extra `octoftc paper` arguments (`--plant FILE --gains FILE`), usually none.
pub fn run(root: &Path, out: &Path, airframe: &[std::ffi::OsString]) -> Result<()> {
    let (written, binary) = build(root)?;
    let status = Command::new(&binary)
        .arg("paper")
        .arg("--plant-fmu")
        .arg(&written[0])
        .arg("--controller-fmu")
        .arg(&written[1])
        .arg("--out")
        .arg(out)
        .arg("--force")
        .args(airframe)
        .current_dir(root)
        .status()
        .with_context(|| format!("cannot run {}", binary.display()))?;
    if !status.success() {
        bail!(
            "octoftc paper failed ({status}); {} left as it was",
            out.display()
        );
    }
    Ok(())
}
