//! `cargo xtask paper [--out DIR] [--plant FILE --gains FILE]`: the paper's §V-B study end to end
//! through the FMUs, on SPEC §2's airframe or on the plant file's (with gains designed for it).
//!
//! Installs what a fresh machine lacks (a C compiler for the importer's logger shim, the font
//! the figures are drawn with, zig), builds and packages the FMUs with the runner in release
//! mode for the host's platform — and for each other platform whose cross build is already
//! there, so the archives `cargo xtask fmus` made stay complete (a first run builds no cross
//! binary: the study runs only the host's) — and runs `octoftc paper --out DIR` (default
//! `out/paper`): the three paper scenarios × every controller through the packaged `.fmu`
//! files, with `metrics.csv`, `report.md`, `claims.json` and the figures.

use anyhow::{Context, Result, bail};
use std::path::{Path, PathBuf};
use std::process::Command;

use crate::platform::Platform;
use crate::{fmus, release, setup};

/// What `octoftc paper` needs beyond the Rust toolchain: gcc (the `cc` crate builds
/// fmi2-import's variadic logger) and DejaVu Sans (plotters draws text with it, through
/// ab_glyph: no fontconfig/freetype).
pub const PACKAGES: &[&str] = &["gcc", "fonts-dejavu-core"];

/// Installs [`PACKAGES`], builds (`release::SHIPPED`: the FMU crates and the runner, one
/// build) and packages the FMUs for the host and for `also` and every platform already built
/// ([`fmus::host_and_built`]); returns the two FMUs (plant, controller) and the host's runner.
pub fn build(root: &Path, also: &[Platform]) -> Result<(Vec<PathBuf>, PathBuf)> {
    setup::ensure_debian_packages(PACKAGES)?;
    let mut platforms = fmus::host_and_built(root)?;
    for p in also {
        if !platforms.contains(p) {
            platforms.push(*p);
        }
    }
    let written = fmus::run(root, &platforms, false)?;
    let host = Platform::host().context("this host has no FMI platform")?;
    let runner = release::artefact_dir(root, &host)?.join(host.executable_file("octoftc"));
    Ok((written, runner))
}

/// `airframe`: extra `octoftc paper` arguments (`--plant FILE --gains FILE`), usually none.
pub fn run(root: &Path, out: &Path, airframe: &[std::ffi::OsString]) -> Result<()> {
    let (written, binary) = build(root, &[])?;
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
