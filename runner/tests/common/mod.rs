//! Running the built `octoftc` binary in the tests, and a foreign FMU to feed it.
#![allow(dead_code)] // each test binary uses a different subset

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::sync::OnceLock;

/// The packaged octorotor FMUs (built by `cargo xtask fmus` when not given).
pub fn fmus() -> &'static fmu_tests::PackagedFmus {
    fmu_tests::packaged_fmus()
}

/// `octoftc ARGS…` with the packaged FMUs in the environment.
pub fn octoftc(args: &[&str]) -> Output {
    let f = fmus();
    Command::new(env!("CARGO_BIN_EXE_octoftc"))
        .args(args)
        .env("OCTOROTOR_PLANT_FMU", &f.plant)
        .env("OCTOROTOR_FTC_FMU", &f.ftc)
        .output()
        .expect("octoftc runs")
}

pub fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

pub fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

/// Asserts that a command failed with a message containing every `needle`.
pub fn assert_fails_with(o: &Output, needles: &[&str]) {
    let err = stderr(o);
    assert!(
        !o.status.success(),
        "expected a failure, got success:\n{}",
        stdout(o)
    );
    for n in needles {
        assert!(err.contains(n), "`{n}` not in the error:\n{err}");
    }
}

/// A directory of regular entries only (no leftover `.partial-` or `.old-` directories).
pub fn entries(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .flatten()
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    names
}

/// A first-order lag FMU written in C (fmi2-import's test FMU, against the official FMI 2.0
/// headers), compiled with the system compiler and zipped: an FMU that is not ours.
pub fn lag_fmu() -> PathBuf {
    static FMU: OnceLock<PathBuf> = OnceLock::new();
    FMU.get_or_init(|| {
        let c_fmu = Path::new(env!("CARGO_MANIFEST_DIR")).join("../fmi2-import/tests/c_fmu");
        let dir = Path::new(env!("CARGO_TARGET_TMPDIR"))
            .join("octoftc_tests")
            .join(format!("pid{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let so = dir.join("lag.so");
        let compiler = std::env::var("CC").unwrap_or_else(|_| "cc".to_owned());
        let output = Command::new(&compiler)
            .args(["-std=c99", "-O2", "-fPIC", "-shared", "-fvisibility=hidden"])
            .arg("-I")
            .arg(c_fmu.join("fmi2"))
            .arg(c_fmu.join("lag.c"))
            .arg("-o")
            .arg(&so)
            .arg("-lm")
            .output()
            .unwrap_or_else(|e| panic!("cannot run the C compiler `{compiler}`: {e}"));
        assert!(
            output.status.success(),
            "compiling lag.c failed:\n{}",
            String::from_utf8_lossy(&output.stderr)
        );
        let path = dir.join("lag.fmu");
        let mut zip = zip::ZipWriter::new(std::fs::File::create(&path).unwrap());
        let options = zip::write::SimpleFileOptions::default()
            .compression_method(zip::CompressionMethod::Deflated)
            .unix_permissions(0o755);
        zip.start_file("modelDescription.xml", options).unwrap();
        zip.write_all(&std::fs::read(c_fmu.join("modelDescription.xml")).unwrap())
            .unwrap();
        zip.start_file(
            format!("binaries/{}/lag.so", fmi2_import::PLATFORM),
            options,
        )
        .unwrap();
        zip.write_all(&std::fs::read(&so).unwrap()).unwrap();
        zip.finish().unwrap();
        path
    })
    .clone()
}
