//! `cargo xtask fmus [--platform LIST] [--update-model-descriptions]`: builds the two FMU
//! crates as release cdylibs for every platform (by default this host's and, from x86-64
//! Linux, the Windows and aarch64 Linux cross builds: `binaries/linux64/*.so` beside
//! `binaries/win64/*.dll`) and packages them as `target/fmu/octorotor_plant.fmu` and
//! `target/fmu/octorotor_ftc.fmu` with `fmi2::package`, then writes the SSP of the closed loop,
//! `target/fmu/octoftc.ssp` (`ssp.rs`). `--platform linux64` is the quick Linux-only build of
//! the edit–test loop.
//!
//! FMI 3.0: the same cdylibs also export the FMI 3.0 ABI (`fmi3::export_fmi3!`) and are
//! packaged again as `target/fmu/fmi3/<id>.fmu` (`binaries/<tuple>/<id>.<so|dll>`, FMI 3.0's
//! platform tuples: `x86_64-linux`, `x86_64-windows`, `aarch64-linux`), checked against
//! `modelDescription/fmi3/<id>.xml`. The FMI 2.0 archives carry the aarch64 Linux binary in
//! `binaries/aarch64-linux`, FMI 3.0's tuple, as FMI 2.0.5 recommends for platforms its list
//! lacks.
//!
//! Every Linux binary is linked by zig at the glibc floor (`release.rs`, `zig.rs`); each one
//! packaged is checked against the floor here (`glibc.rs`), so no archive ships a `.so` that
//! an older Linux cannot load.
//!
//! The modelDescription.xml of each archive is read out of the host's built binary itself
//! (`fmi2rs_get_text`, docs/fmi.md); every platform's binary is built from the same sources.
//! It must equal the committed copy under `modelDescription/`; with
//! `--update-model-descriptions` the committed copy is rewritten from the binary instead
//! (atomically), to be reviewed and committed with the table change.

use anyhow::{Context, Result, bail};
use std::path::{Path, PathBuf};
use std::process::Command;

use crate::platform::Platform;
use crate::{glibc, release, zig};
use fmi2::package::PlatformBinary;

/// One FMU crate and what goes into its archive.
pub struct FmuCrate {
    pub package: &'static str,
    /// The cdylib's crate name (`lib<name>.so`, `<name>.dll`): the model identifier.
    pub model_identifier: &'static str,
    /// `(path inside resources/, file relative to the workspace root)`.
    pub resources: &'static [(&'static str, &'static str)],
    /// HTML fragment (relative to the workspace root) for documentation/index.html.
    pub prose: &'static str,
}

pub const FMUS: [FmuCrate; 2] = [
    FmuCrate {
        package: "fmu-plant",
        model_identifier: "octorotor_plant",
        resources: &[],
        prose: "fmu-plant/documentation.html",
    },
    FmuCrate {
        package: "fmu-controller",
        model_identifier: "octorotor_ftc",
        resources: &[("gains.toml", ftc::gains::DEFAULT_GAINS_PATH)],
        prose: "fmu-controller/documentation.html",
    },
];

/// The library names of the generic FMU binaries of any system file (crates `lipsys-plant-fmu`
/// and `lipsys-ftc-fmu`, in `release::SHIPPED`): `octoftc fmus --system` packages them with a
/// system's own modelDescription.xml.
pub const SYSTEM_BINARIES: [&str; 2] = ["lipsys_plant", "lipsys_ftc"];

/// Where the stripped generic binaries go, as `octoftc` looks for them
/// (`runner/src/system_fmus.rs`): `target/fmu/lipsys-binaries/<folder>/lipsys_<model>.<so|dll>`.
pub fn system_binaries_dir(root: &Path) -> PathBuf {
    target_dir(root).join("fmu").join(SYSTEM_BINARIES_FOLDER)
}

/// `cargo xtask fmus --system FILE --gains FILE --out DIR`: a system file's FMUs, written by the
/// host's `octoftc fmus` from the generic binaries just built.
#[derive(Debug, Default)]
pub struct SystemRequest {
    system: Option<PathBuf>,
    gains: Option<PathBuf>,
    out: Option<PathBuf>,
}

impl SystemRequest {
    pub fn set(&mut self, flag: &str, path: PathBuf) {
        match flag {
            "--system" => self.system = Some(path),
            "--gains" => self.gains = Some(path),
            _ => self.out = Some(path),
        }
    }

    /// `None` without `--system`; else all three, the system and gains files read and matched
    /// (lipsys's own checks, as `octoftc fmus` makes them) before anything is built.
    pub fn checked(self) -> Result<Option<SystemFiles>> {
        let Some(system) = self.system else {
            if self.gains.is_some() || self.out.is_some() {
                bail!(
                    "--gains and --out go with --system FILE (the octorotor's FMUs go to target/fmu)"
                );
            }
            return Ok(None);
        };
        let (Some(gains), Some(out)) = (self.gains, self.out) else {
            bail!("--system needs --gains GAINS.toml and --out DIR");
        };
        let parsed = lipsys::System::from_file(&system)
            .with_context(|| format!("system file {}", system.display()))?;
        lipsys::gains::SystemGains::from_file(&gains)
            .and_then(|g| g.check_system(&parsed))
            .with_context(|| format!("gains file {}", gains.display()))?;
        Ok(Some(SystemFiles { system, gains, out }))
    }
}

/// A checked [`SystemRequest`].
#[derive(Debug)]
pub struct SystemFiles {
    system: PathBuf,
    gains: PathBuf,
    out: PathBuf,
}

/// Runs the host's `octoftc fmus` on `files` with the binaries [`run`] staged.
pub fn system_fmus(root: &Path, files: &SystemFiles) -> Result<()> {
    let host = Platform::host().context("this host has no FMI platform")?;
    let octoftc = release::artefact_dir(root, &host)?.join(host.executable_file("octoftc"));
    let status = Command::new(&octoftc)
        .arg("fmus")
        .arg("--system")
        .arg(&files.system)
        .arg("--gains")
        .arg(&files.gains)
        .arg("--out")
        .arg(&files.out)
        .arg("--binaries")
        .arg(system_binaries_dir(root))
        .status()
        .with_context(|| format!("cannot run {}", octoftc.display()))?;
    if !status.success() {
        bail!("octoftc fmus --system failed ({status})");
    }
    Ok(())
}

/// The folder's name, under `target/fmu/` and under a release archive's `fmu/`.
pub const SYSTEM_BINARIES_FOLDER: &str = "lipsys-binaries";

/// The folder of `platform` under [`system_binaries_dir`]: its FMI 2.0 folder, else its FMI 3.0
/// tuple (`lipsys_fmu::package::PLATFORMS`).
pub fn system_binaries_folder(platform: &Platform) -> &'static str {
    platform.fmi2_folder.unwrap_or(platform.fmi3_folder)
}

/// `CARGO_TARGET_DIR`, or `<root>/target`.
pub fn target_dir(root: &Path) -> PathBuf {
    match std::env::var_os("CARGO_TARGET_DIR") {
        Some(dir) => root.join(dir),
        None => root.join("target"),
    }
}

/// The committed FMI 3.0 modelDescription.xml of a model.
pub fn committed_fmi3_model_description(root: &Path, model_identifier: &str) -> PathBuf {
    root.join("modelDescription")
        .join("fmi3")
        .join(format!("{model_identifier}.xml"))
}

/// The FMI 3.0 archive `cargo xtask fmus` writes for a model: `target/fmu/fmi3/<id>.fmu`.
pub fn fmi3_archive(root: &Path, model_identifier: &str) -> PathBuf {
    target_dir(root)
        .join("fmu")
        .join("fmi3")
        .join(format!("{model_identifier}.fmu"))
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
fn stripped_copy(binary: &Path, dir: &Path, strip: &str) -> Result<PathBuf> {
    std::fs::create_dir_all(dir)?;
    let copy = dir.join(binary.file_name().context("a binary has a file name")?);
    let status = Command::new(strip)
        .arg("--strip-debug")
        .arg("-o")
        .arg(&copy)
        .arg(binary)
        .status()
        .with_context(|| {
            format!("cannot run `{strip}` (binutils; `cargo xtask test` installs it)")
        })?;
    if !status.success() {
        bail!("{strip} --strip-debug {} failed", binary.display());
    }
    Ok(copy)
}

/// Where `platform`'s release build of FMU crate `fmu` is, and the `strip` that reads it.
fn built_binary(root: &Path, platform: &Platform, fmu: &FmuCrate) -> Result<(PathBuf, String)> {
    let file = platform.library_file(fmu.model_identifier);
    Ok((
        release::artefact_dir(root, platform)?.join(file),
        release::strip(platform)?,
    ))
}

/// The platforms `cargo xtask paper` packages: the host's, and each other default platform
/// whose release build of both FMU crates is already there (rebuilt if stale, which is quick
/// when nothing changed), so a first run builds only what the study uses while a later one
/// keeps the archives `cargo xtask fmus` made complete.
pub fn host_and_built(root: &Path) -> Result<Vec<Platform>> {
    let mut platforms = Vec::new();
    for platform in Platform::defaults()? {
        let built = FMUS
            .iter()
            .all(|f| built_binary(root, &platform, f).is_ok_and(|(binary, _)| binary.is_file()));
        if platform.is_host() || built {
            platforms.push(platform);
        }
    }
    Ok(platforms)
}

/// Builds both FMU crates, with the runner (`release::SHIPPED`, one invocation per platform),
/// for every platform of `platforms`.
fn build(root: &Path, platforms: &[Platform]) -> Result<()> {
    for platform in platforms {
        release::build_shipped(root, platform)?;
    }
    Ok(())
}

/// Strips every platform's generic system-file FMU binaries into [`system_binaries_dir`] (the
/// names `octoftc fmus` looks for: `lipsys_plant.so`, not `liblipsys_plant.so`), each checked
/// against the glibc floor.
fn stage_system_binaries(root: &Path, platforms: &[Platform]) -> Result<()> {
    for platform in platforms {
        let dir = system_binaries_dir(root).join(system_binaries_folder(platform));
        for library in SYSTEM_BINARIES {
            let file = platform.library_file(library);
            let binary = release::artefact_dir(root, platform)?.join(&file);
            let copy = stripped_copy(&binary, &dir, &release::strip(platform)?)?;
            check_glibc_floor(&copy, platform)?;
            let extension = copy
                .extension()
                .unwrap_or_default()
                .to_string_lossy()
                .into_owned();
            let named = dir.join(format!("{library}.{extension}"));
            std::fs::rename(&copy, &named)
                .with_context(|| format!("renaming {} to {}", copy.display(), named.display()))?;
        }
    }
    println!(
        "wrote {} (the generic binaries of `octoftc fmus --system`)",
        system_binaries_dir(root).display()
    );
    Ok(())
}

/// Fails unless the ELF file `binary` of `platform` needs no glibc newer than the floor; says
/// what it needs. Other platforms' binaries (PE, Mach-O) have no glibc.
pub fn check_glibc_floor(binary: &Path, platform: &Platform) -> Result<()> {
    if !glibc::is_elf(binary) {
        return Ok(());
    }
    let newest = glibc::check(binary, zig::GLIBC_FLOOR)?;
    println!(
        "glibc floor: {} ({}) needs {} (floor GLIBC_{}.{})",
        binary.file_name().unwrap_or_default().to_string_lossy(),
        platform.fmi3_folder,
        glibc::describe(newest),
        zig::GLIBC_FLOOR.0,
        zig::GLIBC_FLOOR.1
    );
    Ok(())
}

/// Builds and packages both FMUs for `platforms`; returns the `.fmu` paths.
pub fn run(
    root: &Path,
    platforms: &[Platform],
    update_model_descriptions: bool,
) -> Result<Vec<PathBuf>> {
    let host = platforms
        .iter()
        .find(|p| p.is_host())
        .context("the platforms must include this host's, whose binary the packager reads")?;
    build(root, platforms)?;
    let target = target_dir(root);
    let out_dir = target.join("fmu");
    std::fs::create_dir_all(&out_dir)?;
    let mut written = Vec::new();
    for fmu in &FMUS {
        let (host_binary, _) = built_binary(root, host, fmu)?;
        let texts = fmi2::package::read_binary_texts(&host_binary)
            .with_context(|| format!("reading {}", host_binary.display()))?;
        if texts.model_identifier != fmu.model_identifier {
            bail!(
                "{} reports modelIdentifier {}, expected {}",
                host_binary.display(),
                texts.model_identifier,
                fmu.model_identifier
            );
        }
        check_committed(
            &committed_model_description(root, fmu.model_identifier),
            &texts.model_description_xml,
            update_model_descriptions,
            fmu.package,
        )?;
        let fmi3_texts = fmi2::package::read_binary_texts_via(&host_binary, "fmi3rs_get_text")
            .with_context(|| format!("reading the FMI 3.0 texts of {}", host_binary.display()))?;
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
        // Every platform's stripped binary; the FMI 2.0 archive takes those FMI 2.0 has a
        // folder for, the FMI 3.0 archive all of them.
        let mut stripped = Vec::new();
        for platform in platforms {
            let (binary, strip) = built_binary(root, platform, fmu)?;
            let dir = target.join("fmu-binaries").join(platform.fmi3_folder);
            let copy = stripped_copy(&binary, &dir, &strip)?;
            check_glibc_floor(&copy, platform)?;
            stripped.push((platform, copy));
        }
        let shipped: Vec<PlatformBinary> = stripped
            .iter()
            .filter_map(|(p, copy)| Some(PlatformBinary::new(p.fmi2_folder?, copy.clone())))
            .collect();
        let out = out_dir.join(format!("{}.fmu", fmu.model_identifier));
        fmi2::package::package_binaries(&host_binary, &shipped, &resources, &prose, &out)
            .with_context(|| format!("packaging {}", out.display()))?;
        let folders: Vec<&str> = platforms.iter().filter_map(|p| p.fmi2_folder).collect();
        println!(
            "wrote {} ({}; GUID {})",
            out.display(),
            folders.join(" + "),
            texts.guid
        );
        written.push(out);
        // FMI 3.0: the same stripped binaries under FMI 3.0's platform tuples, the host's
        // first (the packager reads the XML out of it).
        let mut shipped3: Vec<(String, PathBuf)> = stripped
            .iter()
            .map(|(p, copy)| (p.fmi3_folder.to_string(), copy.clone()))
            .collect();
        shipped3.sort_by_key(|(tuple, _)| *tuple != host.fmi3_folder);
        let out3 = fmi3_archive(root, fmu.model_identifier);
        let t3 = fmi3::package::package_binaries(&shipped3, &resources, &prose, &out3)
            .with_context(|| format!("packaging {}", out3.display()))?;
        println!(
            "wrote {} ({}; instantiationToken {})",
            out3.display(),
            shipped3
                .iter()
                .map(|(t, _)| t.as_str())
                .collect::<Vec<_>>()
                .join(" + "),
            t3.guid
        );
    }
    stage_system_binaries(root, platforms)?;
    let ssp = out_dir.join("octoftc.ssp");
    crate::ssp::write(&written[0], &written[1], &ssp)?;
    println!(
        "wrote {} (both FMUs, their connections, a parameter set per scenario)",
        ssp.display()
    );
    Ok(written)
}
