//! `octoftc fmus --system FILE --gains GAINS --out DIR`: a system's plant and controller FMUs
//! (FMI 2.0 and 3.0) and their SSP, from the generic binaries shipped with octoftc
//! (`lipsys_fmu::package`) — no compiler on the user's machine.
//!
//! The binaries are found in `--binaries DIR`, else `$OCTOFTC_LIPSYS_BINARIES`, else
//! `lipsys-binaries/` beside the octoftc executable, else `fmu/lipsys-binaries/` one or two
//! folders up from it (the release archives' `bin/` → `fmu/`; `target/release` and
//! `target/<triple>/release` → `target/fmu/`, where `cargo xtask fmus` stages them), else
//! `target/fmu/lipsys-binaries/` of the working directory, as
//! `<platform folder>/lipsys_{plant,ftc}.{so,dll}`; every platform found there is packaged.

use std::path::{Path, PathBuf};

use anyhow::{Result, bail};
use lipsys_fmu::package::{PLATFORMS, PlatformBinaries};

/// The folder of the generic binaries.
pub const BINARIES_DIR: &str = "lipsys-binaries";
pub const BINARIES_ENV: &str = "OCTOFTC_LIPSYS_BINARIES";

/// The candidate folders, in the order they are tried.
pub fn candidates(given: Option<&Path>) -> Vec<PathBuf> {
    if let Some(dir) = given {
        return vec![dir.to_path_buf()];
    }
    if let Some(dir) = std::env::var_os(BINARIES_ENV) {
        return vec![PathBuf::from(dir)];
    }
    let mut out = Vec::new();
    if let Some(exe_dir) = std::env::current_exe()
        .ok()
        .and_then(|e| e.parent().map(Path::to_path_buf))
    {
        out.push(exe_dir.join(BINARIES_DIR));
        // A release archive's bin/ (→ fmu/), target/release and target/<triple>/release (→
        // target/fmu, where `cargo xtask fmus` stages them).
        for up in exe_dir.ancestors().skip(1).take(2) {
            out.push(up.join("fmu").join(BINARIES_DIR));
        }
    }
    out.push(Path::new("target/fmu").join(BINARIES_DIR));
    out
}

/// The platforms whose two binaries are both in `dir`.
pub fn binaries_in(dir: &Path) -> Vec<PlatformBinaries> {
    PLATFORMS
        .iter()
        .filter_map(|p| {
            let file = |model: &str| {
                dir.join(p.fmi2_folder)
                    .join(format!("lipsys_{model}.{}", p.extension))
            };
            let (plant, ftc) = (file("plant"), file("ftc"));
            (plant.is_file() && ftc.is_file()).then_some(PlatformBinaries {
                platform: *p,
                plant,
                ftc,
            })
        })
        .collect()
}

/// The binaries of the first candidate folder that has any.
pub fn locate(given: Option<&Path>) -> Result<Vec<PlatformBinaries>> {
    let tried = candidates(given);
    for dir in &tried {
        let found = binaries_in(dir);
        if !found.is_empty() {
            return Ok(found);
        }
    }
    let list = tried
        .iter()
        .map(|d| d.display().to_string())
        .collect::<Vec<_>>()
        .join(", ");
    bail!(
        "no generic FMU binaries (<platform>/lipsys_plant.so and lipsys_ftc.so, or .dll) in {list}; \
         build them with `cargo xtask fmus`, or name their folder with --binaries or ${BINARIES_ENV}"
    )
}
