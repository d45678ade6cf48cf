//! Where the FMU binaries the harness loads come from.
//!
//! - `OCTOFTC_PLANT_SO` / `OCTOFTC_FTC_SO` name the `.so` files explicitly (the AddressSanitizer
//!   build of the long campaign, or `binaries/linux64/*.so` unpacked from the shipped `.fmu`);
//! - otherwise the cdylibs of this workspace's `debug` profile are built (`cargo build -p
//!   fmu-plant -p fmu-controller --lib`: a no-op when they are up to date, and `cargo test` would
//!   not build a cdylib-only crate for another crate's tests) and loaded from
//!   `target/debug/`. The debug build keeps overflow checks and debug assertions, so the fuzzer
//!   sees every panic a release build would turn into silent wrapping.

use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::OnceLock;

/// Which of our two FMUs.
#[derive(Copy, Clone, Debug, PartialEq, Eq, Hash)]
pub enum Which {
    Plant,
    Ftc,
}

impl Which {
    pub const BOTH: [Which; 2] = [Which::Plant, Which::Ftc];

    pub fn model_identifier(self) -> &'static str {
        match self {
            Which::Plant => "octorotor_plant",
            Which::Ftc => "octorotor_ftc",
        }
    }
    fn env_var(self) -> &'static str {
        match self {
            Which::Plant => "OCTOFTC_PLANT_SO",
            Which::Ftc => "OCTOFTC_FTC_SO",
        }
    }
    fn cdylib(self) -> &'static str {
        match self {
            Which::Plant => "liboctorotor_plant.so",
            Which::Ftc => "liboctorotor_ftc.so",
        }
    }
}

pub fn workspace_root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .expect("reliability lives one level below the workspace root")
}

fn target_dir() -> PathBuf {
    match std::env::var_os("CARGO_TARGET_DIR") {
        Some(d) => workspace_root().join(d),
        None => workspace_root().join("target"),
    }
}

/// Build the debug cdylibs once per process.
fn build_debug() -> Result<(), String> {
    static BUILT: OnceLock<Result<(), String>> = OnceLock::new();
    BUILT
        .get_or_init(|| {
            let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
            let out = Command::new(cargo)
                .args([
                    "build",
                    "--quiet",
                    "-p",
                    "fmu-plant",
                    "-p",
                    "fmu-controller",
                    "--lib",
                ])
                .current_dir(workspace_root())
                .output()
                .map_err(|e| format!("cannot run cargo: {e}"))?;
            if out.status.success() {
                Ok(())
            } else {
                Err(format!(
                    "cargo build -p fmu-plant -p fmu-controller --lib failed:\n{}",
                    String::from_utf8_lossy(&out.stderr)
                ))
            }
        })
        .clone()
}

/// The binary of `which`: from the environment, else the fresh debug cdylib.
pub fn binary(which: Which) -> Result<PathBuf, String> {
    if let Some(p) = std::env::var_os(which.env_var()) {
        let p = PathBuf::from(p);
        return if p.is_file() {
            Ok(p)
        } else {
            Err(format!(
                "{} = {} is not a file",
                which.env_var(),
                p.display()
            ))
        };
    }
    build_debug()?;
    let p = target_dir().join("debug").join(which.cdylib());
    if p.is_file() {
        Ok(p)
    } else {
        Err(format!("{} was not built", p.display()))
    }
}

/// `target/reliability/<name>/gains.toml` with `text`, written once per process (the same
/// content every time, so concurrent test processes agree).
fn resources_dir(name: &str, text: &[u8]) -> PathBuf {
    let dir = target_dir().join("reliability").join(name);
    std::fs::create_dir_all(&dir).expect("create the resources directory");
    let file = dir.join("gains.toml");
    if std::fs::read(&file).ok().as_deref() != Some(text) {
        let tmp = dir.join(format!("gains.toml.{}", std::process::id()));
        std::fs::write(&tmp, text).expect("write gains.toml");
        std::fs::rename(&tmp, &file).expect("rename gains.toml");
    }
    dir
}

/// A directory holding the controller's shipped gains as `gains.toml` (what `resources/`
/// holds in the packaged FMU).
pub fn ftc_resources() -> &'static Path {
    static DIR: OnceLock<PathBuf> = OnceLock::new();
    DIR.get_or_init(|| {
        let text = std::fs::read(workspace_root().join("ftc/gains/default.toml"))
            .expect("read ftc/gains/default.toml");
        resources_dir("resources", &text)
    })
}

/// A resources directory whose `gains.toml` is not a gains file.
pub fn corrupt_ftc_resources() -> &'static Path {
    static DIR: OnceLock<PathBuf> = OnceLock::new();
    DIR.get_or_init(|| resources_dir("resources-corrupt", b"format_version = 2\n[observer\n\xff"))
}
