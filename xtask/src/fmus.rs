//! `cargo xtask fmus [--update-model-descriptions]`: builds the two FMU crates as release
//! cdylibs and packages them as `target/fmu/octorotor_plant.fmu` and
//! `target/fmu/octorotor_ftc.fmu` with `fmi2::package`, then writes the SSP of the closed
//! loop, `target/fmu/octoftc.ssp` (`ssp.rs`).
//!
//! FMI 3.0: the same cdylibs also export the FMI 3.0 ABI (`fmi3::export_fmi3!`) and are
//! packaged again as `target/fmu/fmi3/<id>.fmu` (`binaries/x86_64-linux/<id>.so`, see
//! [`fmi3_binaries`]), checked against `modelDescription/fmi3/<id>.xml`.
//!
//! The modelDescription.xml of each archive is read out of the built binary itself
//! (`fmi2rs_get_text`, docs/fmi.md). It must equal the committed copy under
//! `modelDescription/`; with `--update-model-descriptions` the committed copy is rewritten from
//! the binary instead (atomically), to be reviewed and committed with the table change.

use anyhow::{Context, Result, bail};
use std::path::{Path, PathBuf};
use std::process::Command;

/// One FMU crate and what goes into its archive.
pub struct FmuCrate {
    pub package: &'static str,
    /// The cdylib's file name (`lib<name>.so`).
    pub library: &'static str,
    pub model_identifier: &'static str,
    /// `(path inside resources/, file relative to the workspace root)`.
    pub resources: &'static [(&'static str, &'static str)],
    /// HTML fragment (relative to the workspace root) for documentation/index.html.
    pub prose: &'static str,
}

pub const FMUS: [FmuCrate; 2] = [
    FmuCrate {
        package: "fmu-plant",
        library: "liboctorotor_plant.so",
        model_identifier: "octorotor_plant",
        resources: &[],
        prose: "fmu-plant/documentation.html",
    },
    FmuCrate {
        package: "fmu-controller",
        library: "liboctorotor_ftc.so",
        model_identifier: "octorotor_ftc",
        resources: &[("gains.toml", ftc::gains::DEFAULT_GAINS_PATH)],
        prose: "fmu-controller/documentation.html",
    },
];

/// `CARGO_TARGET_DIR`, or `<root>/target`.
pub fn target_dir(root: &Path) -> PathBuf {
    match std::env::var_os("CARGO_TARGET_DIR") {
        Some(dir) => root.join(dir),
        None => root.join("target"),
    }
}

/// The FMI 3.0 platforms packaged into `target/fmu/fmi3/*.fmu`: `(platform tuple, the
/// cdylib's path relative to the target directory)`. The first must load on this machine (the
/// packager reads the XML out of it). The same cdylib serves FMI 2.0 and FMI 3.0, so a
/// cross-built binary (x86_64-windows, aarch64-linux) is added here as one more pair.
pub fn fmi3_binaries(target: &Path, fmu: &FmuCrate) -> Vec<(String, PathBuf)> {
    vec![(
        "x86_64-linux".to_owned(),
        target.join("release").join(fmu.library),
    )]
}

/// The committed FMI 3.0 modelDescription.xml of a model.
pub fn committed_fmi3_model_description(root: &Path, model_identifier: &str) -> PathBuf {
    root.join("modelDescription")
        .join("fmi3")
        .join(format!("{model_identifier}.xml"))
}

/// Compare `xml` with the committed copy, or rewrite the copy (atomically) when updating.
fn check_committed(committed: &Path, xml: &str, update: bool, package: &str) -> Result<()> {
    if update {
        std::fs::create_dir_all(committed.parent().expect("has a parent"))?;
        ftc::gains::write_atomic(committed, xml.as_bytes())?;
        println!("updated {}", committed.display());
    } else {
        let current = std::fs::read_to_string(committed).unwrap_or_default();
        if current != xml {
            bail!(
                "{} differs from the modelDescription.xml the {package} binary generates; \
                 run `cargo xtask fmus --update-model-descriptions`, review the diff and commit it",
                committed.display(),
            );
        }
    }
    Ok(())
}

/// The committed modelDescription.xml of a model.
pub fn committed_model_description(root: &Path, model_identifier: &str) -> PathBuf {
    root.join("modelDescription")
        .join(format!("{model_identifier}.xml"))
}

/// A copy of `binary` in `dir` without its debug sections (the release profile's line tables,
/// kept for the workspace's own binaries): the shipped `.so` is ~6× smaller, so an FMU unzips
/// faster in every master (docs/performance.md). Symbols stay, for profilers and backtraces.
fn stripped_copy(binary: &Path, dir: &Path) -> Result<PathBuf> {
    std::fs::create_dir_all(dir)?;
    let copy = dir.join(binary.file_name().context("a binary has a file name")?);
    let status = Command::new("strip")
        .arg("--strip-debug")
        .arg("-o")
        .arg(&copy)
        .arg(binary)
        .status()
        .context("cannot run `strip` (binutils; `cargo xtask test` installs it)")?;
    if !status.success() {
        bail!("strip --strip-debug {} failed", binary.display());
    }
    Ok(copy)
}

/// Builds and packages both FMUs; returns the `.fmu` paths.
pub fn run(root: &Path, update_model_descriptions: bool) -> Result<Vec<PathBuf>> {
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    let mut build = Command::new(cargo);
    build.args(["build", "--release", "--quiet"]);
    for fmu in &FMUS {
        build.args(["-p", fmu.package]);
    }
    let status = build
        .current_dir(root)
        .status()
        .context("cannot run cargo build")?;
    if !status.success() {
        bail!("cargo build --release of the FMU crates failed");
    }
    let target = target_dir(root);
    let out_dir = target.join("fmu");
    std::fs::create_dir_all(&out_dir)?;
    let mut written = Vec::new();
    for fmu in &FMUS {
        let binary = target.join("release").join(fmu.library);
        let texts = fmi2::package::read_binary_texts(&binary)
            .with_context(|| format!("reading {}", binary.display()))?;
        if texts.model_identifier != fmu.model_identifier {
            bail!(
                "{} reports modelIdentifier {}, expected {}",
                binary.display(),
                texts.model_identifier,
                fmu.model_identifier
            );
        }
        let committed = committed_model_description(root, fmu.model_identifier);
        check_committed(
            &committed,
            &texts.model_description_xml,
            update_model_descriptions,
            fmu.package,
        )?;
        let fmi3_texts = fmi2::package::read_binary_texts_via(&binary, "fmi3rs_get_text")
            .with_context(|| format!("reading the FMI 3.0 texts of {}", binary.display()))?;
        check_committed(
            &committed_fmi3_model_description(root, fmu.model_identifier),
            &fmi3_texts.model_description_xml,
            update_model_descriptions,
            fmu.package,
        )?;
        let resources: Vec<(String, PathBuf)> = fmu
            .resources
            .iter()
            .map(|(name, path)| (name.to_string(), root.join(path)))
            .collect();
        let prose = std::fs::read_to_string(root.join(fmu.prose))
            .with_context(|| format!("reading {}", fmu.prose))?;
        let shipped = stripped_copy(&binary, &target.join("fmu-binaries"))?;
        let out = out_dir.join(format!("{}.fmu", fmu.model_identifier));
        fmi2::package::package_binary(&shipped, &resources, &prose, &out)
            .with_context(|| format!("packaging {}", out.display()))?;
        println!("wrote {} (GUID {})", out.display(), texts.guid);
        written.push(out);
        // FMI 3.0: the same (stripped) binaries, one per platform.
        let mut shipped3 = Vec::new();
        for (platform, built) in fmi3_binaries(&target, fmu) {
            let dir = target.join("fmu-binaries").join(&platform);
            shipped3.push((platform, stripped_copy(&built, &dir)?));
        }
        let out3 = out_dir
            .join("fmi3")
            .join(format!("{}.fmu", fmu.model_identifier));
        let t3 = fmi3::package::package_binaries(&shipped3, &resources, &prose, &out3)
            .with_context(|| format!("packaging {}", out3.display()))?;
        println!("wrote {} (instantiationToken {})", out3.display(), t3.guid);
    }
    let ssp = out_dir.join("octoftc.ssp");
    crate::ssp::write(&written[0], &written[1], &ssp)?;
    println!(
        "wrote {} (both FMUs, their connections, a parameter set per scenario)",
        ssp.display()
    );
    Ok(written)
}
