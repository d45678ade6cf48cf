//! `cargo xtask dist`: the release archives of the tools, one per platform, for users without
//! Rust — and each one tested where this machine can run it.
//!
//! `target/dist/octoftc-<version>-<tuple>.<tar.gz|zip>` (x86_64-linux, aarch64-linux:
//! `.tar.gz`; x86_64-windows: `.zip`), each holding one folder `octoftc-<version>-<tuple>/`:
//!
//! - `bin/octoftc[.exe]` — the runner, the same release build the FMUs were built with
//!   (`release::SHIPPED`), without its debug sections; `bin/synth` where it can be shipped
//!   (x86_64-linux: OpenBLAS and its Fortran runtime linked in statically, see [`synth`]);
//! - `fmu/` — both FMI 2.0 FMUs (every platform's binary), `octoftc.ssp`, `fmu/fmi3/` the
//!   FMI 3.0 FMUs, and `fmu/lipsys-binaries/` every platform's generic binaries of the FMUs
//!   `octoftc fmus --system` writes for a system file: the files `cargo xtask fmus` writes;
//! - `examples/` — the committed default gains, the coaxial airframe of docs/runner.md with
//!   its designed gains, and two example system files with theirs (`examples/systems/`);
//! - `share/DejaVuSans.ttf` and its licence — the font of the figures, which `octoftc` finds
//!   there where the system has none (Windows, RHEL's other font path);
//! - `README.md`, `USAGE.md` (the commands, relative to the folder), `LICENSE-MIT`,
//!   `LICENSE-APACHE`, and `SHA256SUMS` (`sha256sum -c` format) of every other file.
//!
//! `target/dist/SHA256SUMS` lists the archives. Every Linux ELF file in an archive is checked
//! against the glibc floor. Then each archive is unpacked into a scratch folder, its
//! `SHA256SUMS` verified, and its `octoftc paper` run (natively, under qemu-user, under Wine)
//! through its own FMUs; its `metrics.csv` and `claims.json` must reproduce the host's
//! `octoftc paper` (bit for bit natively; within the qemu and Wine stages' tolerance
//! elsewhere). Its `octoftc fmus --system` and `octoftc run --system` of the flexible-joint
//! robot package and fly that platform's generic binaries; the run's `metrics.json` and
//! `trace.csv` must reproduce the host's the same way. Where `synth` ships, `synth design` writes a gains file and `synth verify` must
//! accept it.

use anyhow::{Context, Result, bail};
use sha2::{Digest, Sha256};
use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Instant;

use crate::compare::{self, Agreement};
use crate::platform::{AARCH64_LINUX, LINUX64, Platform, WIN64};
use crate::{fmus, interrupt, paper, qemu, release, setup, wine};

/// The version in every archive's name: the workspace's.
const VERSION: &str = env!("CARGO_PKG_VERSION");

/// Files of the repository copied into each archive: `(path in the archive, path in the repo)`.
const REPOSITORY_FILES: [(&str, &str); 10] = [
    ("README.md", "README.md"),
    ("LICENSE-MIT", "LICENSE-MIT"),
    ("LICENSE-APACHE", "LICENSE-APACHE"),
    (
        "examples/default_gains.toml",
        ftc::gains::DEFAULT_GAINS_PATH,
    ),
    (
        "examples/coaxial_plant.toml",
        "runner/tests/data/coaxial_plant.toml",
    ),
    (
        "examples/coaxial_gains.toml",
        "runner/tests/data/coaxial_gains.toml",
    ),
    // A system file of one's own, with its designed gains: `octoftc fmus --system` and
    // `octoftc run --system` (README). The archive's test flies the first.
    (SYSTEM_FILE, SYSTEM_FILE),
    (SYSTEM_GAINS, SYSTEM_GAINS),
    (
        "examples/systems/robot_arm.toml",
        "examples/systems/robot_arm.toml",
    ),
    (
        "examples/systems/gains/robot_arm.toml",
        "examples/systems/gains/robot_arm.toml",
    ),
];

/// The system file each archive's test flies through FMUs generated from it, and its gains
/// (the same path inside the archive as in the repository).
const SYSTEM_FILE: &str = "examples/systems/flexible_joint.toml";
const SYSTEM_GAINS: &str = "examples/systems/gains/flexible_joint.toml";
/// Its faults: an actuator step and a sensor sine from t = 2 s (docs/fmi.md's example).
const SYSTEM_FAULTS: [&str; 5] = [
    "fa.u=0.5",
    "fa.u.t0=2",
    "fs.theta_m=0.1",
    "fs.theta_m.t0=2",
    "fs.theta_m.freq=0.5",
];

/// Debian's DejaVu Sans and its copyright file (`fonts-dejavu-core`).
const FONT: &str = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";
const FONT_COPYRIGHT: &str = "/usr/share/doc/fonts-dejavu-core/copyright";

/// The FMU files of `target/fmu` each archive carries: `(path under fmu/, path under
/// target/fmu/)`.
const FMU_FILES: [&str; 5] = [
    "octorotor_plant.fmu",
    "octorotor_ftc.fmu",
    "octoftc.ssp",
    "fmi3/octorotor_plant.fmu",
    "fmi3/octorotor_ftc.fmu",
];

/// `synth` needs BLAS and LAPACK (Clarabel's SDP solver, through `lmi`). It ships where this
/// machine has a static OpenBLAS for the target: Debian's `libopenblas-dev` (x86-64), with
/// gfortran's runtime (`libgfortran.a`, `libquadmath.a`) for its Fortran LAPACK. Debian 12 has
/// no OpenBLAS (nor any LAPACK) built for MinGW, and its arm64 OpenBLAS installs only as a
/// foreign architecture of dpkg (multiarch), which this build does not impose on the machine;
/// there, `USAGE.md` says what to do instead.
fn ships_synth(platform: &Platform) -> bool {
    *platform == LINUX64
}

/// What `USAGE.md` says where `synth` is not in the archive.
const NO_SYNTH: &str = "\
`synth` (the LMI design of the gains) is not in this archive: it needs BLAS and LAPACK, and the
build machine has no static OpenBLAS for this platform. The gains file it writes is plain TOML
and the same on every platform, so design on any x86-64 Linux machine with the x86_64-linux
archive (`bin/synth design --plant my_octorotor.toml --out my_gains.toml`) and use the file
here; or build `synth` from the sources with your system's OpenBLAS (`cargo build --release -p
synth`, docs/synth.md).
";

/// What the archives need beyond the builds: the static OpenBLAS and Fortran runtime `synth`
/// links, the font they ship.
pub const PACKAGES: [&str; 3] = [synth::PACKAGES[0], synth::PACKAGES[1], "fonts-dejavu-core"];

/// The release archive of one platform: its staging folder and the archive file.
struct Archive {
    platform: Platform,
    /// `octoftc-<version>-<tuple>`.
    name: String,
    file: PathBuf,
}

pub fn run(root: &Path) -> Result<()> {
    let started = Instant::now();
    interrupt::install()?;
    setup::ensure_debian_packages(&PACKAGES)?;
    let platforms = Platform::defaults()?;
    // Every platform's FMU binaries and runner (one build each, shared with the other stages).
    let (_, host_octoftc) = paper::build(root, &platforms)?;
    let synth = synth::build(root)?;
    interrupt::check()?;
    let dist = fmus::target_dir(root).join("dist");
    if dist.exists() {
        std::fs::remove_dir_all(&dist).with_context(|| format!("clearing {}", dist.display()))?;
    }
    std::fs::create_dir_all(&dist)?;
    let mut archives = Vec::new();
    for platform in &platforms {
        let synth = ships_synth(platform).then_some(synth.as_path());
        archives.push(assemble(root, &dist, platform, synth)?);
    }
    let mut sums = String::new();
    for a in &archives {
        let name = a.file.file_name().unwrap_or_default().to_string_lossy();
        sums += &format!("{}  {name}\n", sha256_file(&a.file)?);
    }
    ftc::gains::write_atomic(&dist.join("SHA256SUMS"), sums.as_bytes())?;
    println!(
        "dist: wrote {} archives and {} ({:.0} s)",
        archives.len(),
        dist.join("SHA256SUMS").display(),
        started.elapsed().as_secs_f64()
    );

    // The reference: the host's own runner through the host's packaged FMUs.
    let scratch = tempfile::tempdir()?;
    let reference = scratch.path().join("host-paper");
    let fmu_dir = fmus::target_dir(root).join("fmu");
    run_checked(
        Command::new(&host_octoftc)
            .arg("paper")
            .arg("--plant-fmu")
            .arg(fmu_dir.join("octorotor_plant.fmu"))
            .arg("--controller-fmu")
            .arg(fmu_dir.join("octorotor_ftc.fmu"))
            .arg("--out")
            .arg(&reference),
        "the host's octoftc paper",
    )?;
    let system_reference = scratch.path().join("host-system");
    run_checked(
        Command::new(&host_octoftc)
            .args(system_run_args(root, &system_reference, false))
            .env("OCTOFTC_LIPSYS_BINARIES", fmus::system_binaries_dir(root)),
        "the host's octoftc run --system",
    )?;
    let references = References {
        paper: reference,
        system: system_reference,
    };
    for archive in &archives {
        interrupt::check()?;
        test(root, archive, &references, scratch.path())?;
    }
    println!(
        "dist figures: {} archives built and tested in {:.0} s",
        archives.len(),
        started.elapsed().as_secs_f64()
    );
    Ok(())
}

/// Stages and packs the archive of `platform`.
fn assemble(
    root: &Path,
    dist: &Path,
    platform: &Platform,
    synth: Option<&Path>,
) -> Result<Archive> {
    let name = format!("octoftc-{VERSION}-{}", platform.fmi3_folder);
    let staging = dist.join("staging").join(&name);
    std::fs::create_dir_all(staging.join("bin"))?;
    let octoftc = release::artefact_dir(root, platform)?.join(platform.executable_file("octoftc"));
    strip_into(platform, &octoftc, &staging.join("bin"))?;
    if let Some(synth) = synth {
        strip_into(platform, synth, &staging.join("bin"))?;
    }
    let fmu_dir = fmus::target_dir(root).join("fmu");
    for file in FMU_FILES {
        copy(&fmu_dir.join(file), &staging.join("fmu").join(file))?;
    }
    // The generic binaries `octoftc fmus --system` packages (it looks in <bin>/../fmu/).
    for platform in Platform::defaults()? {
        let folder = fmus::system_binaries_folder(&platform);
        for entry in std::fs::read_dir(fmus::system_binaries_dir(root).join(folder))
            .with_context(|| format!("the generic binaries of {folder} (cargo xtask fmus)"))?
        {
            let file = entry?.path();
            let inside = Path::new(fmus::SYSTEM_BINARIES_FOLDER)
                .join(folder)
                .join(file.file_name().context("a binary has a file name")?);
            copy(&file, &staging.join("fmu").join(inside))?;
        }
    }
    for (inside, repo) in REPOSITORY_FILES {
        copy(&root.join(repo), &staging.join(inside))?;
    }
    copy(Path::new(FONT), &staging.join("share/DejaVuSans.ttf"))?;
    copy(
        Path::new(FONT_COPYRIGHT),
        &staging.join("share/DejaVuSans-COPYRIGHT"),
    )?;
    std::fs::write(staging.join("USAGE.md"), usage(platform, synth.is_some()))?;
    // Every Linux ELF file (the runner, synth, each archive's aarch64/x86-64 .so are checked
    // when packaged) against the glibc floor.
    if platform.fmi3_folder.ends_with("-linux") {
        for entry in std::fs::read_dir(staging.join("bin"))? {
            fmus::check_glibc_floor(&entry?.path(), platform)?;
        }
    }
    let listing = sha256_list(&staging)?;
    std::fs::write(staging.join("SHA256SUMS"), listing)?;
    let file = pack(&staging, dist, &name, platform)?;
    println!(
        "dist: {} ({:.1} MB)",
        file.display(),
        std::fs::metadata(&file)?.len() as f64 / 1e6
    );
    Ok(Archive {
        platform: *platform,
        name,
        file,
    })
}

/// The archive's own instructions, relative to its folder.
fn usage(platform: &Platform, synth: bool) -> String {
    let exe = |name: &str| format!("bin/{}", platform.executable_file(name));
    let octoftc = exe("octoftc");
    let mut text = format!(
        "# octoftc {VERSION} for {tuple}\n\n\
         Run from this folder:\n\n\
         \x20   {octoftc} paper --plant-fmu fmu/octorotor_plant.fmu --controller-fmu fmu/octorotor_ftc.fmu --out paper\n\
         \x20   {octoftc} run --scenario actuator_sensor --controller proposed --plant-fmu fmu/octorotor_plant.fmu --controller-fmu fmu/octorotor_ftc.fmu --out run\n\
         \x20   {octoftc} paper --plant examples/coaxial_plant.toml --gains examples/coaxial_gains.toml --plant-fmu fmu/octorotor_plant.fmu --controller-fmu fmu/octorotor_ftc.fmu --out coaxial\n\n\
         A Lipschitz system of your own (the format: {SYSTEM_FILE}): its plant and controller \
         FMUs, FMI 2.0 and 3.0, every platform, and a flight of them:\n\n\
         \x20   {octoftc} fmus --system {SYSTEM_FILE} --gains {SYSTEM_GAINS} --out flexible_joint_fmus\n\
         \x20   {octoftc} run --system {SYSTEM_FILE} --gains {SYSTEM_GAINS} --set fa.u=0.5 --set fs.theta_m=0.1 --set fs.theta_m.freq=0.5 --out flexible_joint_run\n\n\
         `fmu/` holds the FMI 2.0 Co-Simulation FMUs (binaries for x86-64 Linux, aarch64 Linux and \
         x86-64 Windows in each), their SSP file `octoftc.ssp`, `fmu/fmi3/` the FMI 3.0 ones, and \
         `fmu/lipsys-binaries/` the generic binaries `octoftc fmus --system` packages. \
         The figures use `share/DejaVuSans.ttf` unless the system has DejaVu Sans or OCTOFTC_FONT \
         names another .ttf file. `SHA256SUMS` lists every file's SHA-256.\n\n",
        tuple = platform.fmi3_folder,
    );
    if platform.fmi3_folder.ends_with("-linux") {
        text += &format!(
            "The Linux binaries need glibc {}.{} or newer (CentOS 7, RHEL/Alma/Rocky 8 and 9, \
             SLES 12 and 15, Ubuntu 14.04 and later) and nothing else.\n\n",
            crate::zig::GLIBC_FLOOR.0,
            crate::zig::GLIBC_FLOOR.1
        );
    }
    if synth {
        text += &format!(
            "The LMI design of the gains (OpenBLAS is linked in):\n\n\
             \x20   {synth} design --out my_gains.toml\n\
             \x20   {synth} design --plant examples/coaxial_plant.toml --out coaxial_gains.toml\n\
             \x20   {synth} verify my_gains.toml\n",
            synth = exe("synth")
        );
    } else {
        text += NO_SYNTH;
    }
    text
}

/// `sha256sum` lines of every file under `dir`, sorted by path.
fn sha256_list(dir: &Path) -> Result<String> {
    let mut files = Vec::new();
    collect_files(dir, dir, &mut files)?;
    files.sort();
    let mut text = String::new();
    for relative in files {
        text += &format!("{}  {relative}\n", sha256_file(&dir.join(&relative))?);
    }
    Ok(text)
}

fn collect_files(base: &Path, dir: &Path, out: &mut Vec<String>) -> Result<()> {
    for entry in std::fs::read_dir(dir)? {
        let path = entry?.path();
        if path.is_dir() {
            collect_files(base, &path, out)?;
        } else {
            let relative = path
                .strip_prefix(base)?
                .to_string_lossy()
                .replace('\\', "/");
            out.push(relative);
        }
    }
    Ok(())
}

fn sha256_file(path: &Path) -> Result<String> {
    let bytes = std::fs::read(path).with_context(|| format!("reading {}", path.display()))?;
    Ok(Sha256::digest(&bytes)
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect())
}

/// Fails unless every line of `SHA256SUMS` in `dir` matches its file and every file is listed.
fn verify_sha256_list(dir: &Path) -> Result<usize> {
    let listed = std::fs::read_to_string(dir.join("SHA256SUMS"))?;
    let mut files = Vec::new();
    collect_files(dir, dir, &mut files)?;
    files.retain(|f| f != "SHA256SUMS");
    files.sort();
    let mut names = Vec::new();
    for line in listed.lines() {
        let (sum, name) = line
            .split_once("  ")
            .with_context(|| format!("malformed SHA256SUMS line `{line}`"))?;
        if sha256_file(&dir.join(name))? != sum {
            bail!("{name}: SHA-256 differs from SHA256SUMS");
        }
        names.push(name.to_string());
    }
    if names != files {
        bail!("SHA256SUMS lists {names:?}, the folder holds {files:?}");
    }
    Ok(names.len())
}

fn copy(from: &Path, to: &Path) -> Result<()> {
    std::fs::create_dir_all(to.parent().context("a file has a parent")?)?;
    std::fs::copy(from, to)
        .with_context(|| format!("copying {} to {}", from.display(), to.display()))?;
    Ok(())
}

/// `binary` without its debug sections, into `dir`, executable.
fn strip_into(platform: &Platform, binary: &Path, dir: &Path) -> Result<()> {
    let out = dir.join(binary.file_name().context("a binary has a file name")?);
    let strip = release::strip(platform)?;
    run_checked(
        Command::new(&strip)
            .arg("--strip-debug")
            .arg("-o")
            .arg(&out)
            .arg(binary),
        &strip,
    )
}

/// Packs `staging` (the folder `name`) as `<dist>/<name>.tar.gz` (Linux) or `.zip` (Windows),
/// with fixed timestamps and owners so that the same files give the same archive.
fn pack(staging: &Path, dist: &Path, name: &str, platform: &Platform) -> Result<PathBuf> {
    let parent = staging.parent().context("staging has a parent")?;
    if *platform == WIN64 {
        let file = dist.join(format!("{name}.zip"));
        let mut files = Vec::new();
        collect_files(staging, staging, &mut files)?;
        files.sort();
        let mut zip = zip::ZipWriter::new(std::fs::File::create(&file)?);
        let options = zip::write::SimpleFileOptions::default()
            .compression_method(zip::CompressionMethod::Deflated)
            .last_modified_time(zip::DateTime::default());
        for relative in files {
            zip.start_file(format!("{name}/{relative}"), options)?;
            std::io::copy(&mut std::fs::File::open(staging.join(&relative))?, &mut zip)?;
        }
        zip.finish()?;
        Ok(file)
    } else {
        let file = dist.join(format!("{name}.tar.gz"));
        run_checked(
            Command::new("tar")
                .args([
                    "--sort=name",
                    "--mtime=@0",
                    "--owner=0",
                    "--group=0",
                    "--numeric-owner",
                    "-czf",
                ])
                .arg(&file)
                .arg("-C")
                .arg(parent)
                .arg(name)
                .env("GZIP", "-n"),
            "tar",
        )?;
        Ok(file)
    }
}

/// Unpacks `archive` into `dir`; returns its folder.
fn unpack(archive: &Archive, dir: &Path) -> Result<PathBuf> {
    std::fs::create_dir_all(dir)?;
    if archive.platform == WIN64 {
        zip::ZipArchive::new(std::fs::File::open(&archive.file)?)?.extract(dir)?;
    } else {
        run_checked(
            Command::new("tar")
                .arg("-xzf")
                .arg(&archive.file)
                .arg("-C")
                .arg(dir),
            "tar -x",
        )?;
    }
    Ok(dir.join(&archive.name))
}

/// The host's own results each archive's must reproduce.
struct References {
    /// `octoftc paper` through the host's packaged FMUs.
    paper: PathBuf,
    /// `octoftc run --system` of [`SYSTEM_FILE`] through FMUs generated from it.
    system: PathBuf,
}

/// Unpacks `archive`, verifies its checksums and runs its tools where this machine can: its
/// `paper` through its own octorotor FMUs, and `fmus --system` + `run --system` of
/// [`SYSTEM_FILE`], which package and fly that platform's generic binaries.
fn test(root: &Path, archive: &Archive, references: &References, scratch: &Path) -> Result<()> {
    let started = Instant::now();
    let tuple = archive.platform.fmi3_folder;
    let folder = unpack(archive, &scratch.join(format!("unpacked-{tuple}")))?;
    let files = verify_sha256_list(&folder)?;
    let out = scratch.join(format!("paper-{tuple}"));
    let system_out = scratch.join(format!("system-{tuple}"));
    let windows = archive.platform == WIN64;
    let system_commands = [
        (
            system_fmus_args(&folder, &system_out.join("fmus"), windows),
            "the archive's octoftc fmus --system",
        ),
        (
            system_run_args(&folder, &system_out.join("run"), windows),
            "the archive's octoftc run --system",
        ),
    ];
    let octoftc = folder
        .join("bin")
        .join(archive.platform.executable_file("octoftc"));
    let mut font_note = "the system font";
    let tolerance = match archive.platform {
        p if p == LINUX64 => {
            // With the system's DejaVu hidden (a mount namespace of its own, where `unshare`
            // may), so the archive's own font must be found beside the binary.
            let hidden = scratch.join("no-fonts");
            std::fs::create_dir_all(&hidden)?;
            let system_font_dir = Path::new(FONT).parent().context("the font has a folder")?;
            let mut isolated = Command::new("unshare");
            isolated
                .args([
                    "--mount",
                    "sh",
                    "-c",
                    "mount --bind \"$0\" \"$1\" && shift && exec \"$@\"",
                ])
                .arg(&hidden)
                .arg(system_font_dir)
                .arg(&octoftc)
                .args(paper_args(&folder, &out, false))
                .current_dir(&folder)
                .env_remove("OCTOFTC_FONT");
            match run_checked(
                &mut isolated,
                "the archive's octoftc paper without the system font",
            ) {
                Ok(()) => font_note = "the archive's font (system font hidden)",
                Err(e) => {
                    println!("dist: {e:#}; running it with the system font instead");
                    run_checked(
                        Command::new(&octoftc)
                            .args(paper_args(&folder, &out, false))
                            .current_dir(&folder)
                            .env_remove("OCTOFTC_FONT"),
                        "the archive's octoftc paper",
                    )?;
                    font_note = "the system font";
                }
            }
            for (args, what) in &system_commands {
                run_checked(Command::new(&octoftc).args(args).current_dir(&folder), what)?;
            }
            0.0
        }
        p if p == AARCH64_LINUX => {
            setup::ensure_debian_packages(crate::cross::QEMU_PACKAGES)?;
            run_checked(
                Command::new(qemu::QEMU)
                    .args(["-L", qemu::SYSROOT])
                    .arg(&octoftc)
                    .args(paper_args(&folder, &out, false))
                    .current_dir(&folder)
                    .env_remove("OCTOFTC_FONT"),
                "the archive's aarch64 octoftc paper under qemu",
            )?;
            for (args, what) in &system_commands {
                run_checked(
                    Command::new(qemu::QEMU)
                        .args(["-L", qemu::SYSROOT])
                        .arg(&octoftc)
                        .args(args)
                        .current_dir(&folder),
                    what,
                )?;
            }
            qemu::TOLERANCE
        }
        p if p == WIN64 => {
            setup::ensure_debian_packages(crate::cross::WINE_PACKAGES)?;
            let server = wine::Wine::start(&fmus::target_dir(root).join("wine-dist"))?;
            // No OCTOFTC_FONT: the archive's own font must be found beside octoftc.exe.
            server.run(&octoftc, &paper_args(&folder, &out, true), &[])?;
            for (args, _) in &system_commands {
                server.run(&octoftc, args, &[])?;
            }
            wine::TOLERANCE
        }
        other => bail!("no test for the {} archive", other.name()),
    };
    let mut agreement = Agreement::new();
    for file in ["metrics.csv", "claims.json"] {
        let a = compare::files(&references.paper, &out, file, tolerance, &FILE_LOCATIONS)
            .with_context(|| format!("{file} of the {tuple} archive's paper against the host's"))?;
        agreement.merge(&a);
    }
    let mut system_agreement = Agreement::new();
    for file in ["metrics.json", "trace.csv"] {
        let a = compare::files(
            &references.system,
            &system_out.join("run"),
            file,
            tolerance,
            &SYSTEM_FILE_LOCATIONS,
        )
        .with_context(|| {
            format!("{file} of the {tuple} archive's run --system against the host's")
        })?;
        system_agreement.merge(&a);
    }
    for fmu in [
        "flexible_joint_plant.fmu",
        "fmi3/flexible_joint_ftc.fmu",
        "flexible_joint.ssp",
    ] {
        let file = system_out.join("fmus").join(fmu);
        if !file.is_file() {
            bail!(
                "the {tuple} archive's octoftc fmus --system wrote no {}",
                file.display()
            );
        }
    }
    let mut synth_note = String::from("no synth");
    let synth = folder
        .join("bin")
        .join(archive.platform.executable_file("synth"));
    if synth.exists() {
        let gains = scratch.join(format!("gains-{tuple}.toml"));
        let designed = Instant::now();
        run_checked(
            Command::new(&synth).arg("design").arg("--out").arg(&gains),
            "the archive's synth design",
        )?;
        run_checked(
            Command::new(&synth).arg("verify").arg(&gains),
            "the archive's synth verify of the gains it designed",
        )?;
        synth_note = format!(
            "synth design + verify {:.0} s",
            designed.elapsed().as_secs_f64()
        );
    }
    println!(
        "dist {tuple}: {files} files match SHA256SUMS; octoftc paper (figures with {font_note}) against the host's: {} numbers, {} (tolerance {tolerance:e}); its run --system of {SYSTEM_FILE} through FMUs it generated: {} numbers, {}; {synth_note}; {:.0} s",
        agreement.numbers,
        agreement.describe(),
        system_agreement.numbers,
        system_agreement.describe(),
        started.elapsed().as_secs_f64()
    );
    Ok(())
}

/// What `metrics.json`/`claims.json` record of where the files were: each run has its own.
const FILE_LOCATIONS: [&str; 3] = ["$.run.plant_fmu", "$.run.controller_fmu", "$.run.gains"];

/// What `run --system`'s metrics.json records of where the files were.
const SYSTEM_FILE_LOCATIONS: [&str; 2] = ["$.system_file", "$.gains_file"];

/// `p` as the archive's runner names it (Windows paths under Wine).
fn runner_path(p: &Path, windows: bool) -> String {
    if windows {
        wine::windows_path(p)
    } else {
        p.display().to_string()
    }
}

/// `fmus --system` of [`SYSTEM_FILE`] (under `folder`) into `out`.
fn system_fmus_args(folder: &Path, out: &Path, windows: bool) -> Vec<String> {
    let path = |p: &Path| runner_path(p, windows);
    vec![
        "fmus".into(),
        "--system".into(),
        path(&folder.join(SYSTEM_FILE)),
        "--gains".into(),
        path(&folder.join(SYSTEM_GAINS)),
        "--out".into(),
        path(out),
    ]
}

/// `run --system` of [`SYSTEM_FILE`] (under `folder`) with [`SYSTEM_FAULTS`] into `out`.
fn system_run_args(folder: &Path, out: &Path, windows: bool) -> Vec<String> {
    let path = |p: &Path| runner_path(p, windows);
    let mut args: Vec<String> = vec![
        "run".into(),
        "--system".into(),
        path(&folder.join(SYSTEM_FILE)),
        "--gains".into(),
        path(&folder.join(SYSTEM_GAINS)),
        "--duration".into(),
        "10".into(),
        "--out".into(),
        path(out),
    ];
    for fault in SYSTEM_FAULTS {
        args.push("--set".into());
        args.push(fault.into());
    }
    args
}

/// `paper` through the archive's own FMUs into `out` (Windows paths under Wine).
fn paper_args(folder: &Path, out: &Path, windows: bool) -> Vec<String> {
    let path = |p: &Path| runner_path(p, windows);
    vec![
        "paper".into(),
        "--plant-fmu".into(),
        path(&folder.join("fmu/octorotor_plant.fmu")),
        "--controller-fmu".into(),
        path(&folder.join("fmu/octorotor_ftc.fmu")),
        "--out".into(),
        path(out),
    ]
}

fn run_checked(command: &mut Command, what: &str) -> Result<()> {
    let out = command
        .output()
        .with_context(|| format!("cannot run {what}"))?;
    interrupt::check()?;
    if !out.status.success() {
        bail!(
            "{what} failed ({}):\n{}{}",
            out.status,
            String::from_utf8_lossy(&out.stdout),
            String::from_utf8_lossy(&out.stderr)
        );
    }
    Ok(())
}

/// The x86-64 Linux `synth` with OpenBLAS linked in statically.
mod synth {
    use super::*;

    /// Debian's OpenBLAS (its static library is in libopenblas-dev's pthread flavour) and
    /// gfortran's static runtime for its Fortran LAPACK.
    pub const PACKAGES: [&str; 2] = ["libopenblas-dev", "libgfortran-12-dev"];

    /// Builds `synth` for x86-64 Linux (zig at the glibc floor, like everything shipped) with
    /// `lmi`'s `links = "openblas"` build script overridden (cargo's `target.<triple>.openblas`
    /// configuration): instead of pkg-config's dynamic `-lopenblas`, the static OpenBLAS,
    /// libgfortran and libquadmath, so the binary needs only glibc. Returns the binary.
    pub fn build(root: &Path) -> Result<PathBuf> {
        let openblas = pkg_config_variable("openblas", "libdir")?;
        let gfortran = gcc_file("libgfortran.a")?;
        let quadmath = gcc_file("libquadmath.a")?;
        let dirs: Vec<String> = [openblas.clone(), parent(&gfortran)?, parent(&quadmath)?]
            .iter()
            .map(|d| format!("\"native={d}\""))
            .collect();
        let key = "target.x86_64-unknown-linux-gnu.openblas";
        let mut command = release::cargo(root, &LINUX64, "build")?;
        command
            .args(["--quiet", "-p", "synth", "--config"])
            .arg(format!("{key}.rustc-link-search=[{}]", dirs.join(",")))
            .arg("--config")
            .arg(format!(
                "{key}.rustc-link-lib=[\"static=openblas\",\"static=gfortran\",\"static=quadmath\"]"
            ));
        println!("xtask: building synth for x86_64-linux with the static OpenBLAS of {openblas}");
        let started = Instant::now();
        let status = command.status().context("cannot run the synth build")?;
        if !status.success() {
            bail!("the x86_64-linux release build of synth failed ({status})");
        }
        println!(
            "xtask: x86_64-linux synth build: {:.0} s",
            started.elapsed().as_secs_f64()
        );
        let binary = release::artefact_dir(root, &LINUX64)?.join("synth");
        let needed = needed(&binary)?;
        if needed
            .iter()
            .any(|l| l.contains("blas") || l.contains("gfortran") || l.contains("quadmath"))
        {
            bail!("{} still needs {needed:?}", binary.display());
        }
        Ok(binary)
    }

    fn pkg_config_variable(package: &str, variable: &str) -> Result<String> {
        let out = Command::new("pkg-config")
            .arg(format!("--variable={variable}"))
            .arg(package)
            .output()
            .context("cannot run pkg-config")?;
        let value = String::from_utf8_lossy(&out.stdout).trim().to_string();
        if !out.status.success() || value.is_empty() {
            bail!("pkg-config knows no {package} ({variable}); install libopenblas-dev");
        }
        Ok(value.trim_end_matches('/').to_string())
    }

    /// The path of `file` among gcc's libraries (`gcc -print-file-name`).
    fn gcc_file(file: &str) -> Result<String> {
        let out = Command::new("gcc")
            .arg(format!("-print-file-name={file}"))
            .output()
            .context("cannot run gcc")?;
        let path = String::from_utf8_lossy(&out.stdout).trim().to_string();
        if !Path::new(&path).is_absolute() {
            bail!("gcc has no {file}; install libgfortran-12-dev");
        }
        Ok(path)
    }

    fn parent(path: &str) -> Result<String> {
        Ok(Path::new(path)
            .parent()
            .context("a library has a folder")?
            .display()
            .to_string())
    }

    /// The `NEEDED` libraries of ELF `binary`.
    fn needed(binary: &Path) -> Result<Vec<String>> {
        let out = Command::new("readelf").arg("-d").arg(binary).output()?;
        Ok(String::from_utf8_lossy(&out.stdout)
            .lines()
            .filter(|l| l.contains("(NEEDED)"))
            .filter_map(|l| Some(l.split_once('[')?.1.split_once(']')?.0.to_string()))
            .collect())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_checksum_list_covers_every_file_and_catches_a_change() {
        let dir = tempfile::tempdir().unwrap();
        std::fs::create_dir_all(dir.path().join("bin")).unwrap();
        std::fs::write(dir.path().join("bin/tool"), b"binary").unwrap();
        std::fs::write(dir.path().join("README.md"), b"readme").unwrap();
        let list = sha256_list(dir.path()).unwrap();
        assert_eq!(
            list.lines()
                .map(|l| l.split_once("  ").unwrap().1)
                .collect::<Vec<_>>(),
            ["README.md", "bin/tool"]
        );
        std::fs::write(dir.path().join("SHA256SUMS"), &list).unwrap();
        assert_eq!(verify_sha256_list(dir.path()).unwrap(), 2);
        std::fs::write(dir.path().join("bin/tool"), b"changed").unwrap();
        let e = verify_sha256_list(dir.path()).unwrap_err().to_string();
        assert!(e.contains("bin/tool"), "{e}");
        std::fs::write(dir.path().join("bin/tool"), b"binary").unwrap();
        std::fs::write(dir.path().join("extra"), b"unlisted").unwrap();
        let e = verify_sha256_list(dir.path()).unwrap_err().to_string();
        assert!(e.contains("extra"), "{e}");
    }

    #[test]
    fn usage_says_what_to_do_where_synth_is_not_shipped() {
        assert!(usage(&WIN64, false).contains("bin/octoftc.exe paper"));
        assert!(usage(&WIN64, false).contains("not in this archive"));
        assert!(!usage(&WIN64, false).contains("glibc"));
        let linux = usage(&LINUX64, true);
        assert!(linux.contains("bin/synth design") && linux.contains("glibc 2.17"));
    }
}
