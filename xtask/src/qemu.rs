//! `cargo xtask qemu-test`: the aarch64 Linux binaries tested on this x86-64 machine under
//! qemu-user (issue 11; docs/fmi.md, "Platforms"). `cargo xtask test` runs it as one stage.
//!
//! 1. The packaged FMUs (the FMI 2.0 and 3.0 archives carry `binaries/aarch64-linux/<id>.so`)
//!    and the aarch64 build of `octoftc`, cross-built by [`crate::cross`] like the Windows
//!    binaries and linked by zig at the glibc floor ([`crate::zig`]).
//! 2. Each shipped aarch64 `.so` is an AArch64 ELF shared object (its header's `e_machine`) that
//!    needs only glibc's libraries ([`SYSTEM_LIBRARIES`], read with the cross `readelf -d`),
//!    none newer than the glibc floor, and is the same file in both archives.
//! 3. Under `qemu-aarch64 -L /usr/aarch64-linux-gnu` (cargo's target runner): the `fmi-core`,
//!    `fmi2` and `fmi3` crates' unit tests, and the `paths` and hostile-input tests of `reliability`
//!    through the shipped aarch64 `.so` files (`OCTOFTC_PLANT_SO` / `OCTOFTC_FTC_SO`).
//! 4. The aarch64 `octoftc run` of `actuator_sensor` with every controller through the FMI 2.0
//!    archives (`octoftc`'s FMI 2.0 master loading `binaries/aarch64-linux`) and again through
//!    the FMI 3.0 ones, and one `octoftc paper` through the FMI 3.0 ones, each against the same
//!    command of the x86_64 runner (the x86-64 binaries of the same archives): every number within
//!    [`TOLERANCE`], every text and verdict equal, the largest difference printed.
//!
//! qemu-user is no daemon: every process it runs is a foreground child of this stage, started
//! in a process group of its own and stopped by its pid on an error or Ctrl-C
//! ([`OwnedProcess::wait`]); what a test binary leaves behind is reaped as subreaper.

use anyhow::{Context, Result, bail};
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::Instant;

use crate::compare::{self, Agreement};
use crate::owned::{self, OwnedProcess};
use crate::platform::AARCH64_LINUX;
use crate::{cross, fmus, glibc, interrupt, paper, setup, shipped, zig};

/// Debian's qemu-user for AArch64 and the aarch64 glibc it loads programs against
/// (`libc6-arm64-cross`, a dependency of `libc6-dev-arm64-cross`).
pub const QEMU: &str = "/usr/bin/qemu-aarch64";
pub const SYSROOT: &str = "/usr/aarch64-linux-gnu";

/// The ELF `e_machine` of AArch64 (the ELF for the Arm 64-bit Architecture, §5.2).
const EM_AARCH64: u16 = 183;

/// What a shipped aarch64 `.so` may need: glibc's libraries (zig links against the 2.17
/// stubs, in which the pthread and dl functions are still in libraries of their own) and the
/// gcc runtime every aarch64 Linux distribution installs. Anything else would make `dlopen`
/// fail on some user's board.
pub const SYSTEM_LIBRARIES: &[&str] = &[
    "libc.so.6",
    "libm.so.6",
    "libpthread.so.0",
    "libdl.so.2",
    "librt.so.1",
    "libgcc_s.so.1",
    "ld-linux-aarch64.so.1",
];

/// Relative tolerance between a metric of the aarch64 run and of the x86_64 run (plus
/// [`compare::ABSOLUTE`] for numbers that are round-off themselves). Both are the same Rust
/// code (Rust contracts no `a * b + c` into a fused multiply-add unless asked), linked against
/// glibc's libm of each architecture, whose transcendental functions may round a last bit
/// differently (x86-64 picks FMA variants at run time); a stable closed loop does not amplify
/// that (measured: docs/fmi.md, "Platforms"). 1e-9 is the Wine stage's bound: far above
/// round-off, six orders below the 3–4 significant digits any metric is reported with.
pub const TOLERANCE: f64 = 1e-9;

/// `cargo`'s runner for the aarch64 test binaries: qemu with the aarch64 glibc as its root for
/// the dynamic loader.
fn runner() -> String {
    format!("{QEMU} -L {SYSROOT}")
}

/// `binaries/aarch64-linux/<id>.so` of a packaged FMI 3.0 FMU, unpacked into `dir`.
fn unpack_so(fmu: &Path, model_identifier: &str, dir: &Path) -> Result<PathBuf> {
    let tuple = AARCH64_LINUX.fmi3_folder;
    let extension = fmi3::package::library_extension(tuple)?;
    shipped::unpack(fmu, tuple, &format!("{model_identifier}.{extension}"), dir)
}

/// The ELF `e_machine` of `binary` (little-endian, as every aarch64 Linux binary is).
fn elf_machine(binary: &Path) -> Result<u16> {
    let bytes = std::fs::read(binary)?;
    if bytes.len() < 20 || &bytes[..4] != b"\x7fELF" || bytes[5] != 1 {
        bail!("{} is not a little-endian ELF file", binary.display());
    }
    Ok(u16::from_le_bytes([bytes[18], bytes[19]]))
}

/// The `NEEDED` libraries of ELF `binary` (`readelf -d` of the cross binutils).
fn needed_libraries(binary: &Path) -> Result<Vec<String>> {
    let text = shipped::binutils(&AARCH64_LINUX, "readelf", "-d", binary)?;
    // " 0x0000000000000001 (NEEDED)  Shared library: [libc.so.6]"
    Ok(text
        .lines()
        .filter(|l| l.contains("(NEEDED)"))
        .filter_map(|l| Some(l.split_once('[')?.1.split_once(']')?.0.to_string()))
        .collect())
}

/// Fails unless `binary` is an AArch64 ELF file needing only [`SYSTEM_LIBRARIES`]; returns
/// what it needs.
fn check_binary(binary: &Path) -> Result<Vec<String>> {
    let machine = elf_machine(binary)?;
    if machine != EM_AARCH64 {
        bail!(
            "{} is an ELF file for machine {machine}, not AArch64 ({EM_AARCH64})",
            binary.display()
        );
    }
    let needed = needed_libraries(binary)?;
    if needed.is_empty() {
        bail!("no NEEDED entries parsed from {}", binary.display());
    }
    shipped::check_allowed(binary, &needed, SYSTEM_LIBRARIES, "every aarch64 Linux")?;
    Ok(needed)
}

/// Runs `command` to its end as an owned process; its stderr (and stdout, unless `echo`) goes
/// to `log`, shown when it fails.
fn run_owned(name: &'static str, command: &mut Command, log: &Path, echo: bool) -> Result<()> {
    let file = std::fs::File::create(log)?;
    if !echo {
        command.stdout(file.try_clone()?);
    }
    command.stderr(file).stdin(Stdio::null());
    let status = OwnedProcess::spawn(name, command)?.wait()?;
    if !status.success() {
        bail!(
            "{name} failed ({status}): {command:?}\n{}",
            std::fs::read_to_string(log).unwrap_or_default()
        );
    }
    Ok(())
}

/// Stops what a test binary left behind (none should), whatever way the stage ends.
struct Adopted;

impl Drop for Adopted {
    fn drop(&mut self) {
        if let Err(e) = owned::reap_adopted() {
            eprintln!("xtask: {e:#}");
        }
    }
}

pub fn run(root: &Path) -> Result<()> {
    let started = Instant::now();
    interrupt::install()?;
    owned::become_subreaper()?;
    let _adopted = Adopted;
    setup::ensure_debian_packages(
        &[
            cross::debian_packages(&AARCH64_LINUX).as_slice(),
            cross::QEMU_PACKAGES,
        ]
        .concat(),
    )?;
    // The FMUs with their aarch64-linux binaries (and the aarch64 `octoftc`, built with them)
    // and the x86_64 runner.
    let (fmi2_fmus, linux_octoftc) = paper::build(root, &[AARCH64_LINUX])?;
    interrupt::check()?;
    println!(
        "qemu build: FMUs packaged and the x86_64 runner built ({:.0} s so far)",
        started.elapsed().as_secs_f64()
    );

    let scratch = tempfile::tempdir()?;
    let fmi3_fmus: Vec<PathBuf> = fmus::FMUS
        .iter()
        .map(|f| fmus::fmi3_archive(root, f.model_identifier))
        .collect();
    let sos = fmus::FMUS
        .iter()
        .zip(&fmi3_fmus)
        .map(|(f, fmu)| unpack_so(fmu, f.model_identifier, scratch.path()))
        .collect::<Result<Vec<_>>>()?;
    for ((so, fmu), fmi2_fmu) in sos.iter().zip(&fmus::FMUS).zip(&fmi2_fmus) {
        let needed = check_binary(so)?;
        // The FMI 2.0 archive's `binaries/aarch64-linux` (FMI 2.0.5) holds the same file.
        let fmi2_dir = scratch.path().join("fmi2");
        std::fs::create_dir_all(&fmi2_dir)?;
        let fmi2_so = unpack_so(fmi2_fmu, fmu.model_identifier, &fmi2_dir)?;
        if std::fs::read(&fmi2_so)? != std::fs::read(so)? {
            bail!(
                "binaries/aarch64-linux of {} differs from the FMI 3.0 archive's",
                fmi2_fmu.display()
            );
        }
        println!(
            "qemu binary {}: AArch64 ELF, needs {}, {}; the same file in both archives",
            so.file_name().unwrap_or_default().to_string_lossy(),
            needed.join(", "),
            glibc::describe(glibc::check(so, zig::GLIBC_FLOOR)?)
        );
    }

    // The aarch64 builds of the unit and ABI tests, run by cargo through qemu.
    let tests_started = Instant::now();
    for (package, tests) in [
        ("fmi-core", &["--lib"][..]),
        ("fmi2", &["--lib"][..]),
        ("fmi3", &["--lib"][..]),
        ("reliability", &["--test", "paths", "--test", "hostile"][..]),
    ] {
        let mut command = cross::cargo(root, &AARCH64_LINUX, "test")?;
        command
            .args(["-p", package])
            .args(tests)
            .env(cross::target_setting(&AARCH64_LINUX, "RUNNER")?, runner())
            .env("OCTOFTC_PLANT_SO", &sos[0])
            .env("OCTOFTC_FTC_SO", &sos[1]);
        let log = scratch.path().join(format!("test-{package}.log"));
        run_owned("cargo test (aarch64, under qemu)", &mut command, &log, true)
            .with_context(|| format!("the aarch64 build of {package}'s tests {tests:?}"))?;
    }
    println!(
        "qemu tests: fmi-core, fmi2 and fmi3 unit tests, reliability paths + hostile through the aarch64 .so files passed under qemu-aarch64 ({:.0} s)",
        tests_started.elapsed().as_secs_f64()
    );

    let runs_started = Instant::now();
    let agreement = compare_runs(
        root,
        &linux_octoftc,
        &[("FMI 2.0", &fmi2_fmus), ("FMI 3.0", &fmi3_fmus)],
        scratch.path(),
    )?;
    println!(
        "qemu figures: aarch64 octoftc through the aarch64-linux binaries (FMI 2.0 and 3.0 archives) against x86_64 octoftc through the x86-64 ones: {} numbers, {} (tolerance {TOLERANCE:e}); runs {:.0} s; stage {:.0} s",
        agreement.numbers,
        agreement.describe(),
        runs_started.elapsed().as_secs_f64(),
        started.elapsed().as_secs_f64()
    );
    Ok(())
}

/// The two runners of one comparison: the x86_64 one natively, the aarch64 one under qemu.
struct Runners {
    x86_64: PathBuf,
    aarch64: PathBuf,
}

impl Runners {
    /// `octoftc args… --plant-fmu P --controller-fmu C --out <scratch>/<arch>-<name>` by both
    /// runners through the archives `pair`; returns the two output folders (x86_64, aarch64).
    fn both(
        &self,
        args: &[&str],
        pair: &[PathBuf],
        scratch: &Path,
        name: &str,
    ) -> Result<(PathBuf, PathBuf)> {
        let run = |arch: &str, mut command: Command| -> Result<PathBuf> {
            let out = scratch.join(format!("{arch}-{name}"));
            command
                .args(args)
                .arg("--plant-fmu")
                .arg(&pair[0])
                .arg("--controller-fmu")
                .arg(&pair[1])
                .arg("--out")
                .arg(&out);
            let log = scratch.join(format!("{arch}-{name}.log"));
            run_owned("octoftc", &mut command, &log, false)?;
            Ok(out)
        };
        let mut qemu = Command::new(QEMU);
        qemu.args(["-L", SYSROOT]).arg(&self.aarch64);
        Ok((
            run("x86_64", Command::new(&self.x86_64))?,
            run("aarch64", qemu)?,
        ))
    }
}

/// `octoftc run` of `actuator_sensor` with every controller through each pair of archives
/// (the FMI 2.0 ones, so an FMI 2.0 master loading `binaries/aarch64-linux`, and the FMI 3.0
/// ones), and one `octoftc paper` through the last pair, by the aarch64 runner under qemu and
/// by the x86_64 runner; their metrics.json, metrics.csv and claims.json compared. Both read
/// the same files, so even the file locations they record must be equal.
fn compare_runs(
    root: &Path,
    linux_octoftc: &Path,
    pairs: &[(&str, &[PathBuf])],
    scratch: &Path,
) -> Result<Agreement> {
    let runners = Runners {
        x86_64: linux_octoftc.to_path_buf(),
        aarch64: cross::artefact_dir(root, &AARCH64_LINUX)?
            .join(AARCH64_LINUX.executable_file("octoftc")),
    };
    let needed = check_binary(&runners.aarch64)?;
    println!(
        "qemu binary octoftc: AArch64 ELF, needs {}, {}",
        needed.join(", "),
        glibc::describe(glibc::check(&runners.aarch64, zig::GLIBC_FLOOR)?)
    );
    let mut overall = Agreement::new();
    for (standard, pair) in pairs {
        for controller in compare::CONTROLLERS {
            let args = compare::run_args(controller);
            let name = format!("{controller}-{}", standard.replace([' ', '.'], ""));
            let (x86_64, aarch64) = runners.both(&args, pair, scratch, &name)?;
            let agreement = compare::files(&x86_64, &aarch64, "metrics.json", TOLERANCE, &[])
                .with_context(|| {
                    format!(
                        "metrics.json of actuator_sensor / {controller} ({standard}): aarch64 against x86_64"
                    )
                })?;
            println!(
                "qemu run actuator_sensor/{controller} ({standard}): {} metrics, {}",
                agreement.numbers,
                agreement.describe()
            );
            overall.merge(&agreement);
        }
    }
    let paper_started = Instant::now();
    let (_, last) = pairs.last().context("no archives to compare")?;
    let (x86_64, aarch64) = runners.both(&["paper"], last, scratch, "paper")?;
    for file in ["metrics.csv", "claims.json"] {
        let agreement = compare::files(&x86_64, &aarch64, file, TOLERANCE, &[])
            .with_context(|| format!("paper {file}: aarch64 against x86_64"))?;
        println!(
            "qemu paper {file}: {} numbers, {} ({:.0} s for both paper runs)",
            agreement.numbers,
            agreement.describe(),
            paper_started.elapsed().as_secs_f64()
        );
        overall.merge(&agreement);
    }
    Ok(overall)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn only_an_aarch64_elf_file_passes_the_machine_check() {
        let dir = tempfile::tempdir().unwrap();
        let mut header = vec![0u8; 64];
        header[..4].copy_from_slice(b"\x7fELF");
        header[4] = 2; // 64-bit
        header[5] = 1; // little-endian
        header[18..20].copy_from_slice(&EM_AARCH64.to_le_bytes());
        let aarch64 = dir.path().join("a.so");
        std::fs::write(&aarch64, &header).unwrap();
        assert_eq!(elf_machine(&aarch64).unwrap(), EM_AARCH64);
        header[18..20].copy_from_slice(&62u16.to_le_bytes()); // EM_X86_64
        let x86_64 = dir.path().join("x.so");
        std::fs::write(&x86_64, &header).unwrap();
        let e = check_binary(&x86_64).unwrap_err().to_string();
        assert!(e.contains("machine 62") && e.contains("AArch64"), "{e}");
        let text = dir.path().join("t.so");
        std::fs::write(&text, b"not an ELF file at all, just text").unwrap();
        assert!(elf_machine(&text).is_err());
    }
}
