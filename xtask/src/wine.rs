//! `cargo xtask wine-test`: the Windows binaries tested on this Linux machine under Wine
//! (issue 10; docs/fmi.md, "Platforms"). `cargo xtask test` runs it as one stage.
//!
//! 1. The packaged FMUs (both platforms) and the Windows builds of `octoftc.exe` and the
//!    reliability campaign (`fuzz-campaign.exe`, the `paths` and `hostile` tests).
//! 2. Each shipped DLL and `octoftc.exe` import only DLLs every Windows has
//!    ([`SYSTEM_DLLS`], read with the cross binutils' `objdump -p`).
//! 3. A Wine server of its own (its own prefix under `target/wine`), started in the foreground
//!    and stopped by its pid on every way out ([`crate::owned`]).
//! 4. Under Wine: the `fmi-core` and `fmi2` crates' unit tests (the URI decoding among them,
//!    now with the Windows convention as the host's), the `paths` test (gains_file as `C:\…`, `C:/…`,
//!    `file:///C:/…`; a resource location under a folder with spaces and non-ASCII letters)
//!    and the hostile-input cases through the win64 DLLs; the seeded call-sequence fuzzer
//!    against the win64 DLLs, 0 violations.
//! 5. `octoftc.exe run` of `actuator_sensor` with every controller, through the FMI 2.0 archives
//!    (`binaries/win64`) and again through the FMI 3.0 ones (`binaries/x86_64-windows`), and one
//!    `octoftc.exe paper`, against the same commands of the Linux runner through the Linux
//!    binaries: every metric within [`TOLERANCE`], the largest difference printed.

use anyhow::{Context, Result, bail};
use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::Instant;

use crate::compare::{self, Agreement};
use crate::owned::{self, OwnedProcess};
use crate::platform::WIN64;
use crate::{cross, fmus, interrupt, paper, setup, shipped};

/// The `wine64` launcher of Debian's `wine64` package (not on PATH) and its server.
const WINE: &str = "/usr/lib/wine/wine64";
const WINESERVER: &str = "/usr/lib/wine/wineserver64";

/// DLLs every Windows 7–11 installation has. Anything else (`libgcc_s_seh-1.dll`,
/// `libwinpthread-1.dll`, a Visual C++ runtime, `bcryptprimitives.dll`, api-set DLLs) would make
/// `LoadLibrary` fail on some user's machine.
pub const SYSTEM_DLLS: &[&str] = &[
    "kernel32.dll",
    "ntdll.dll",
    "msvcrt.dll",
    "advapi32.dll",
    "userenv.dll",
    "ws2_32.dll",
    "bcrypt.dll",
    "user32.dll",
    "shell32.dll",
    "ole32.dll",
    "oleaut32.dll",
    "secur32.dll",
    "crypt32.dll",
];

/// Relative tolerance between a metric of the Windows run and of the Linux run (plus
/// [`compare::ABSOLUTE`] for numbers that are round-off themselves). Both run the same Rust code
/// on the same inputs in the same order; they differ only where mingw's C runtime and glibc
/// round a transcendental function's last bit differently (measured: docs/fmi.md, "Platforms").
/// 1e-9 is far above that and six orders below the precision any metric is reported or judged
/// with (the report prints 3–4 significant digits), so it can only fail on a real difference
/// of behaviour.
pub const TOLERANCE: f64 = 1e-9;

/// What `metrics.json` records of where the files were: each platform spells paths its own way.
const FILE_LOCATIONS: [&str; 3] = ["$.run.plant_fmu", "$.run.controller_fmu", "$.run.gains"];

/// The fuzz smoke run under Wine: seed, programs and the time cap.
const FUZZ_SEED: &str = "20261218";
const FUZZ_PROGRAMS: &str = "10000";
const FUZZ_CAP_SECONDS: &str = "120";

/// `Z:\…`: how a Windows program under Wine sees an absolute Linux path.
pub fn windows_path(path: &Path) -> String {
    let absolute = std::path::absolute(path).unwrap_or_else(|_| path.to_path_buf());
    format!("Z:{}", absolute.display()).replace('/', "\\")
}

/// A Wine server of our own and its prefix (also used by `cargo xtask dist`).
pub struct Wine {
    prefix: PathBuf,
    server: OwnedProcess,
}

impl Drop for Wine {
    /// Wine's own services (`winedevice.exe`, started by the first program in a prefix) outlive
    /// the programs and would hold the stage's output pipes open: the server ends every client
    /// of this prefix (`wineserver -k`, to our server), then the server is stopped by its pid,
    /// then whatever was orphaned to xtask (the subreaper) is killed by its pid.
    fn drop(&mut self) {
        let _ = self
            .env(&mut Command::new(WINESERVER))
            .arg("-k")
            .stdin(std::process::Stdio::null())
            .status();
        if let Err(e) = self.server.stop() {
            eprintln!("xtask: {e:#}");
        }
        if let Err(e) = owned::reap_adopted() {
            eprintln!("xtask: {e:#}");
        }
    }
}

impl Wine {
    /// A Wine server of our own for `prefix`, in the foreground, so its pid is ours.
    pub fn start(prefix: &Path) -> Result<Wine> {
        owned::become_subreaper()?;
        std::fs::create_dir_all(prefix)?;
        let mut server = OwnedProcess::spawn(
            "wineserver",
            Command::new(WINESERVER)
                .args(["--foreground", "--persistent"])
                .env("WINEPREFIX", prefix),
        )?;
        std::thread::sleep(std::time::Duration::from_millis(300));
        if let Some(status) = server.exited()? {
            bail!(
                "wineserver exited at once ({status}): is another one running for {}?",
                prefix.display()
            );
        }
        Ok(Wine {
            prefix: prefix.to_path_buf(),
            server,
        })
    }

    /// `command` with this Wine's environment.
    fn env<'c>(&self, command: &'c mut Command) -> &'c mut Command {
        command
            .env("WINEPREFIX", &self.prefix)
            .env("WINEDEBUG", "-all")
            // No Mono or Gecko installer dialogs when the prefix is created.
            .env("WINEDLLOVERRIDES", "mscoree,mshtml=")
            .env("WINESERVER", WINESERVER)
    }

    /// `wine64 program args…`, checked.
    pub fn run(&self, program: &Path, args: &[String], extra_env: &[(&str, String)]) -> Result<()> {
        let mut command = Command::new(WINE);
        self.env(&mut command)
            .arg(program)
            .args(args)
            .stdin(std::process::Stdio::null());
        for (k, v) in extra_env {
            command.env(k, v);
        }
        // The output goes to files, not pipes: the first program in a fresh prefix starts Wine's
        // services (services.exe, winedevice.exe, …), which inherit its stdout and stderr and
        // outlive it, so reading pipes to their end (`output()`) waited for ever — the dist
        // stage's Windows check hung so until CI's time limit (measured: the program had ended,
        // services.exe held the pipes). A file has no end to wait for; the wait is for the
        // program alone.
        let captured = tempfile::tempdir_in(&self.prefix)?;
        let (stdout, stderr) = (
            captured.path().join("stdout"),
            captured.path().join("stderr"),
        );
        let status = command
            .stdout(std::fs::File::create(&stdout)?)
            .stderr(std::fs::File::create(&stderr)?)
            .status()
            .with_context(|| format!("cannot run {WINE}"))?;
        interrupt::check()?;
        if !status.success() {
            let read = |p: &Path| {
                String::from_utf8_lossy(&std::fs::read(p).unwrap_or_default()).into_owned()
            };
            bail!(
                "{} {} failed under Wine ({status}):\n{}{}",
                program.display(),
                args.join(" "),
                read(&stdout),
                read(&stderr)
            );
        }
        Ok(())
    }
}

/// The DLL names a PE file imports (`objdump -p`'s "DLL Name:" lines), lower-cased.
pub fn imported_dlls(binary: &Path) -> Result<Vec<String>> {
    let text = shipped::binutils(&WIN64, "objdump", "-p", binary)?;
    let mut dlls: Vec<String> = text
        .lines()
        .filter_map(|l| l.trim().strip_prefix("DLL Name:"))
        .map(|n| n.trim().to_ascii_lowercase())
        .collect();
    // An executable imports from one DLL in several blocks (its own and the runtime's).
    dlls.sort();
    dlls.dedup();
    if dlls.is_empty() {
        bail!("no imports parsed from objdump -p {}", binary.display());
    }
    Ok(dlls)
}

fn check_imports(binary: &Path) -> Result<Vec<String>> {
    let dlls = imported_dlls(binary)?;
    shipped::check_allowed(binary, &dlls, SYSTEM_DLLS, "every Windows")?;
    Ok(dlls)
}

/// `binaries/win64/<id>.dll` of a packaged FMU, unpacked into `dir`.
fn unpack_dll(fmu: &Path, model_identifier: &str, dir: &Path) -> Result<PathBuf> {
    let file = WIN64.library_file(model_identifier);
    shipped::unpack(fmu, WIN64.name(), &file, dir)
}

pub fn run(root: &Path) -> Result<()> {
    let started = Instant::now();
    interrupt::install()?;
    setup::ensure_debian_packages(cross::WINE_PACKAGES)?;
    // The FMUs with their win64 binaries (and `octoftc.exe`, built with them) and the Linux
    // runner; then the reliability campaign for Windows.
    let (fmus, linux_octoftc) = paper::build(root, &[WIN64])?;
    interrupt::check()?;
    cross::build(root, &WIN64, &["reliability"])?;
    interrupt::check()?;
    let windows_bin = cross::artefact_dir(root, &WIN64)?;
    let octoftc_exe = windows_bin.join(WIN64.executable_file("octoftc"));
    let fuzz_exe = windows_bin.join(WIN64.executable_file("fuzz-campaign"));
    println!(
        "xtask: built {} ({:.0} s so far)",
        octoftc_exe.display(),
        started.elapsed().as_secs_f64()
    );

    let scratch = tempfile::tempdir()?;
    let dlls = [
        unpack_dll(&fmus[0], fmus::FMUS[0].model_identifier, scratch.path())?,
        unpack_dll(&fmus[1], fmus::FMUS[1].model_identifier, scratch.path())?,
    ];
    for binary in dlls.iter().chain([&octoftc_exe]) {
        let imports = check_imports(binary)?;
        println!("imports of {}: {}", binary.display(), imports.join(", "));
    }

    let wine = Wine::start(&fmus::target_dir(root).join("wine"))?;
    let dll_env = [
        ("OCTOFTC_PLANT_SO", windows_path(&dlls[0])),
        ("OCTOFTC_FTC_SO", windows_path(&dlls[1])),
    ];

    // The Windows builds of the unit and ABI tests, run by cargo through Wine.
    for (package, tests) in [
        ("fmi-core", &["--lib"][..]),
        ("fmi2", &["--lib"][..]),
        ("reliability", &["--test", "paths", "--test", "hostile"][..]),
    ] {
        let mut command = cross::cargo(root, &WIN64, "test")?;
        command
            .args(["-p", package])
            .args(tests)
            .env("CARGO_TARGET_X86_64_WIN7_WINDOWS_GNU_RUNNER", WINE);
        wine.env(&mut command);
        for (k, v) in &dll_env {
            command.env(k, v);
        }
        let status = command.status()?;
        interrupt::check()?;
        if !status.success() {
            bail!("the Windows build of {package}'s tests {tests:?} failed under Wine");
        }
    }

    let fuzz_started = Instant::now();
    wine.run(
        &fuzz_exe,
        &[
            "--seed".into(),
            FUZZ_SEED.into(),
            "--programs".into(),
            FUZZ_PROGRAMS.into(),
            "--seconds".into(),
            FUZZ_CAP_SECONDS.into(),
        ],
        &dll_env,
    )?;
    println!(
        "wine fuzz smoke: {FUZZ_PROGRAMS} programs (seed {FUZZ_SEED}) through the win64 DLLs in {:.1} s, 0 violations",
        fuzz_started.elapsed().as_secs_f64()
    );

    // The FMI 3.0 archives of the same binaries (x86_64-linux and x86_64-windows folders).
    let fmi3_fmus: Vec<PathBuf> = fmus::FMUS
        .iter()
        .map(|f| fmus::fmi3_archive(root, f.model_identifier))
        .collect();
    let fmu_args = |fmus: &[PathBuf], windows: bool| -> Vec<String> {
        let p = |f: &Path| {
            if windows {
                windows_path(f)
            } else {
                f.display().to_string()
            }
        };
        vec![
            "--plant-fmu".into(),
            p(&fmus[0]),
            "--controller-fmu".into(),
            p(&fmus[1]),
        ]
    };
    let both = |args: &[String], fmus: &[PathBuf], out: &str| -> Result<(PathBuf, PathBuf)> {
        let linux_out = scratch.path().join(format!("linux-{out}"));
        let windows_out = scratch.path().join(format!("windows-{out}"));
        let mut linux_args = args.to_vec();
        linux_args.extend(fmu_args(fmus, false));
        linux_args.extend(["--out".into(), linux_out.display().to_string()]);
        let o = Command::new(&linux_octoftc).args(&linux_args).output()?;
        if !o.status.success() {
            bail!(
                "octoftc {} failed: {}",
                linux_args.join(" "),
                String::from_utf8_lossy(&o.stderr)
            );
        }
        let mut windows_args = args.to_vec();
        windows_args.extend(fmu_args(fmus, true));
        windows_args.extend(["--out".into(), windows_path(&windows_out)]);
        let font = windows_path(Path::new("/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf"));
        wine.run(&octoftc_exe, &windows_args, &[("OCTOFTC_FONT", font)])?;
        Ok((linux_out, windows_out))
    };
    let mut overall = Agreement::new();
    // Every controller through the FMI 2.0 pair, then through the FMI 3.0 pair (the runner
    // reads the standard from each archive).
    for (standard, pair) in [("FMI 2.0", &fmus), ("FMI 3.0", &fmi3_fmus)] {
        for controller in compare::CONTROLLERS {
            let args = compare::run_args(controller).map(String::from).to_vec();
            let out = format!("{controller}-{}", standard.replace([' ', '.'], ""));
            let (l, w) = both(&args, pair, &out)?;
            let agreement = compare::files(&l, &w, "metrics.json", TOLERANCE, &FILE_LOCATIONS)
                .with_context(|| {
                    format!(
                        "metrics.json of actuator_sensor / {controller} ({standard}): Windows against Linux"
                    )
                })?;
            println!(
                "wine run actuator_sensor/{controller} ({standard}): {} metrics, {}",
                agreement.numbers,
                agreement.describe()
            );
            overall.merge(&agreement);
        }
    }
    let paper_started = Instant::now();
    let (l, w) = both(&["paper".into()], &fmus, "paper")?;
    for file in ["metrics.csv", "claims.json"] {
        let agreement = compare::files(&l, &w, file, TOLERANCE, &FILE_LOCATIONS)
            .with_context(|| format!("paper {file}: Windows against Linux"))?;
        println!(
            "wine paper {file}: {} numbers, {}",
            agreement.numbers,
            agreement.describe()
        );
        overall.merge(&agreement);
    }
    println!(
        "wine figures: octoftc.exe through the win64 DLLs (FMI 2.0 and 3.0 archives) against octoftc through the Linux binaries: {} numbers, {} (tolerance {TOLERANCE:e}); paper {:.1} s; stage {:.0} s",
        overall.numbers,
        overall.describe(),
        paper_started.elapsed().as_secs_f64(),
        started.elapsed().as_secs_f64()
    );
    Ok(())
}
