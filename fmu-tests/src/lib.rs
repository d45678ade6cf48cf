//! Where the FMU binaries the workspace's tests load are, built when they are missing (tests
//! load them through the FMI C ABI and never link the FMU crates).
//!
//! - [`packaged_fmus`]: the packaged `.fmu` files. `cargo xtask test` packages them first (for
//!   every platform) and names them in `OCTOROTOR_PLANT_FMU` and `OCTOROTOR_FTC_FMU`; otherwise
//!   the first call runs `cargo xtask fmus --platform linux64` (incremental, this host's binaries
//!   only) so that `cargo test` works on its own.
//! - [`cdylib`]: a cdylib-only crate's library in the calling test's profile, which
//!   `cargo test` does not build for another target's tests.

use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::OnceLock;

/// The two packaged FMUs.
#[derive(Debug, Clone)]
pub struct PackagedFmus {
    pub plant: PathBuf,
    pub ftc: PathBuf,
}

fn workspace_root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .expect("fmu-tests lives one level below the workspace root")
}

/// `target/fmu/octorotor_plant.fmu` and `target/fmu/octorotor_ftc.fmu`, built if not given.
pub fn packaged_fmus() -> &'static PackagedFmus {
    static FMUS: OnceLock<PackagedFmus> = OnceLock::new();
    FMUS.get_or_init(|| {
        let given = |var: &str| {
            std::env::var_os(var)
                .map(PathBuf::from)
                .filter(|p| p.is_file())
        };
        if let (Some(plant), Some(ftc)) = (given("OCTOROTOR_PLANT_FMU"), given("OCTOROTOR_FTC_FMU"))
        {
            return PackagedFmus { plant, ftc };
        }
        let root = workspace_root();
        let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
        let status = Command::new(cargo)
            .args(["xtask", "fmus", "--platform", "linux64"])
            .current_dir(root)
            .status()
            .expect("cargo runs");
        assert!(
            status.success(),
            "`cargo xtask fmus --platform linux64` failed"
        );
        let dir = match std::env::var_os("CARGO_TARGET_DIR") {
            Some(d) => root.join(d),
            None => root.join("target"),
        }
        .join("fmu");
        PackagedFmus {
            plant: dir.join("octorotor_plant.fmu"),
            ftc: dir.join("octorotor_ftc.fmu"),
        }
    })
}

/// The FMI 3.0 archives of the two FMUs: `OCTOROTOR_PLANT_FMU3` / `OCTOROTOR_FTC_FMU3` when
/// both name files (as `tests/test_fmi3.py` reads them), else `fmi3/<name>` beside the packaged
/// FMI 2.0 FMUs (where `cargo xtask fmus` writes them, built as [`packaged_fmus`] builds).
pub fn packaged_fmi3_fmus() -> &'static PackagedFmus {
    static FMUS: OnceLock<PackagedFmus> = OnceLock::new();
    FMUS.get_or_init(|| {
        let given = |var: &str| {
            std::env::var_os(var)
                .map(PathBuf::from)
                .filter(|p| p.is_file())
        };
        if let (Some(plant), Some(ftc)) =
            (given("OCTOROTOR_PLANT_FMU3"), given("OCTOROTOR_FTC_FMU3"))
        {
            return PackagedFmus { plant, ftc };
        }
        let fmi2 = packaged_fmus();
        let beside = |p: &Path| {
            let file = p.file_name().expect("an .fmu file name");
            p.parent().unwrap_or(Path::new(".")).join("fmi3").join(file)
        };
        let fmus = PackagedFmus {
            plant: beside(&fmi2.plant),
            ftc: beside(&fmi2.ftc),
        };
        for p in [&fmus.plant, &fmus.ftc] {
            assert!(
                p.is_file(),
                "the FMI 3.0 archive `{}` is missing (cargo xtask fmus writes it)",
                p.display()
            );
        }
        fmus
    })
}

/// `target/<profile>/<library>` of cdylib crate `package`, built (`cargo build -p package
/// --lib`, a no-op when up to date) in the profile of the test binary calling this.
pub fn cdylib(package: &str, library: &str) -> PathBuf {
    let exe = std::env::current_exe().expect("test binary path");
    let profile_dir = exe
        .parent()
        .and_then(|deps| deps.parent())
        .expect("target/<profile>/deps/<test>")
        .to_path_buf();
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    let mut build = Command::new(cargo);
    build
        .args(["build", "--quiet", "--lib", "-p", package])
        .current_dir(workspace_root());
    if profile_dir.ends_with("release") {
        build.arg("--release");
    }
    let status = build.status().expect("cargo runs");
    assert!(status.success(), "cargo build -p {package} --lib failed");
    profile_dir.join(library)
}
