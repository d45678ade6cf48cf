//! Where the FMU binaries the harness loads come from.
//!
//! - `OCTOFTC_PLANT_SO` / `OCTOFTC_FTC_SO` name the `.so` files explicitly (the AddressSanitizer
//!   build of the long campaign, or `binaries/linux64/*.so` unpacked from the shipped `.fmu`);
//! - otherwise the cdylibs of this workspace's `debug` profile are built (`cargo build -p
//!   fmu-plant -p fmu-controller --lib`: a no-op when they are up to date, and `cargo test` would
//!   not build a cdylib-only crate for another crate's tests) and loaded from
//!   `target/debug/`. The debug build keeps overflow checks and debug assertions, so the fuzzer
//!   sees every panic a release build would turn into silent wrapping.
//!
//! The generated pair of a system file ([`Fmus::System`], docs/fmi.md "The generated FMUs of a
//! system file") is the generic binaries `liblipsys_plant.so` / `liblipsys_ftc.so` (named by
//! `LIPSYS_PLANT_SO` / `LIPSYS_FTC_SO`, else built from `lipsys-plant-fmu` / `lipsys-ftc-fmu`
//! in the debug profile) with the resources directories of [`SystemFiles`]: those binaries
//! have no interface of their own, they build it at instantiation from the resources.

use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::OnceLock;

/// Which pair of FMU binaries a campaign drives.
#[derive(Copy, Clone, Debug, PartialEq, Eq, Hash, Default)]
pub enum Fmus {
    /// The octorotor plant and controller (`fmu-plant`, `fmu-controller`): an interface
    /// compiled into each binary.
    #[default]
    Octorotor,
    /// The generic pair of a system file (`lipsys-plant-fmu`, `lipsys-ftc-fmu`) with the
    /// resources of [`system_files`].
    System,
}

impl Fmus {
    pub fn name(self) -> &'static str {
        match self {
            Fmus::Octorotor => "octorotor",
            Fmus::System => "system",
        }
    }
}

/// Which of our two FMUs (in either pair: the plant or the controller).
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
    fn system_env_var(self) -> &'static str {
        match self {
            Which::Plant => "LIPSYS_PLANT_SO",
            Which::Ftc => "LIPSYS_FTC_SO",
        }
    }
    fn system_cdylib(self) -> &'static str {
        match self {
            Which::Plant => "liblipsys_plant.so",
            Which::Ftc => "liblipsys_ftc.so",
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

/// Build the debug cdylibs of a pair once per process.
fn build_debug(fmus: Fmus) -> Result<(), String> {
    static BUILT: [OnceLock<Result<(), String>>; 2] = [OnceLock::new(), OnceLock::new()];
    let packages: [&str; 2] = match fmus {
        Fmus::Octorotor => ["fmu-plant", "fmu-controller"],
        Fmus::System => ["lipsys-plant-fmu", "lipsys-ftc-fmu"],
    };
    BUILT[fmus as usize]
        .get_or_init(|| {
            let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
            let out = Command::new(cargo)
                .args([
                    "build",
                    "--quiet",
                    "-p",
                    packages[0],
                    "-p",
                    packages[1],
                    "--lib",
                ])
                .current_dir(workspace_root())
                .output()
                .map_err(|e| format!("cannot run cargo: {e}"))?;
            if out.status.success() {
                Ok(())
            } else {
                Err(format!(
                    "cargo build -p {} -p {} --lib failed:\n{}",
                    packages[0],
                    packages[1],
                    String::from_utf8_lossy(&out.stderr)
                ))
            }
        })
        .clone()
}

/// The binary of `which`: from the environment, else the fresh debug cdylib.
pub fn binary(which: Which) -> Result<PathBuf, String> {
    binary_of(Fmus::Octorotor, which)
}

/// The binary of `which` in the pair `fmus`: from the environment, else the fresh debug cdylib.
pub fn binary_of(fmus: Fmus, which: Which) -> Result<PathBuf, String> {
    let (var, cdylib) = match fmus {
        Fmus::Octorotor => (which.env_var(), which.cdylib()),
        Fmus::System => (which.system_env_var(), which.system_cdylib()),
    };
    if let Some(p) = std::env::var_os(var) {
        let p = PathBuf::from(p);
        return if p.is_file() {
            Ok(p)
        } else {
            Err(format!("{var} = {} is not a file", p.display()))
        };
    }
    build_debug(fmus)?;
    let p = target_dir().join("debug").join(cdylib);
    if p.is_file() {
        Ok(p)
    } else {
        Err(format!("{} was not built", p.display()))
    }
}

/// `target/reliability/<name>/gains.toml` with `text`, written once per process (the same
/// content every time, so concurrent test processes agree).
fn resources_dir(name: &str, text: &[u8]) -> PathBuf {
    resources_dir_with(name, &[("gains.toml", text)])
}

/// `target/reliability/<name>/` holding `files` (name, content), each written atomically and
/// only when its content differs.
fn resources_dir_with(name: &str, files: &[(&str, &[u8])]) -> PathBuf {
    let dir = target_dir().join("reliability").join(name);
    std::fs::create_dir_all(&dir).expect("create the resources directory");
    for (name, text) in files {
        let file = dir.join(name);
        if std::fs::read(&file).ok().as_deref() != Some(*text) {
            let tmp = dir.join(format!("{name}.{}", std::process::id()));
            std::fs::write(&tmp, text).expect("write a resource file");
            std::fs::rename(&tmp, &file).expect("rename a resource file");
        }
    }
    dir
}

/// The system file and gains file of the generated pair the fuzzer drives, and the resources
/// directories it instantiates them with.
#[derive(Clone, Debug)]
pub struct SystemFiles {
    pub system: PathBuf,
    pub gains: PathBuf,
    /// `resources/` as `octoftc fmus` packs it: the system file and its gains.
    pub resources: PathBuf,
    /// The same system file with the gains of another system: the controller must refuse it
    /// at instantiation (the plant reads no gains and accepts it).
    pub other_gains: PathBuf,
    /// Another system's `system.toml` and gains: a valid resources directory of another
    /// interface, so another GUID, which an instantiation with this pair's GUID must refuse.
    pub other_system: PathBuf,
}

/// The example systems in the repository, the first being the default of [`system_files`].
const EXAMPLES: [(&str, &str); 2] = [
    (
        "examples/systems/flexible_joint.toml",
        "examples/systems/gains/flexible_joint.toml",
    ),
    (
        "examples/systems/robot_arm.toml",
        "examples/systems/gains/robot_arm.toml",
    ),
];

static SYSTEM: OnceLock<SystemFiles> = OnceLock::new();

/// Choose the system of [`Fmus::System`] before its first use (without a call: the
/// flexible-joint robot of examples/systems/). The "other system" is the first example whose
/// file differs; an error if the process already uses another system.
pub fn set_system_files(system: &Path, gains: &Path) -> Result<&'static SystemFiles, String> {
    let made = make_system_files(system, gains)?;
    let set = SYSTEM.get_or_init(|| made.clone());
    if set.system != made.system || set.gains != made.gains {
        return Err(format!(
            "the system of this process is already {}",
            set.system.display()
        ));
    }
    Ok(set)
}

/// The system files of [`Fmus::System`] (the flexible-joint robot unless
/// [`set_system_files`] chose another).
pub fn system_files() -> &'static SystemFiles {
    SYSTEM.get_or_init(|| {
        let root = workspace_root();
        make_system_files(&root.join(EXAMPLES[0].0), &root.join(EXAMPLES[0].1))
            .unwrap_or_else(|e| panic!("{e}"))
    })
}

fn make_system_files(system: &Path, gains: &Path) -> Result<SystemFiles, String> {
    let read = |p: &Path| std::fs::read(p).map_err(|e| format!("{}: {e}", p.display()));
    let (system_text, gains_text) = (read(system)?, read(gains)?);
    let root = workspace_root();
    let (other_system, other_gains) = EXAMPLES
        .iter()
        .map(|(s, g)| (root.join(s), root.join(g)))
        .find(|(s, _)| read(s).ok().as_deref() != Some(&system_text[..]))
        .ok_or("no example system differs from the one given")?;
    let (other_system_text, other_gains_text) = (read(&other_system)?, read(&other_gains)?);
    // One directory set per content, so two systems never share a directory.
    let mut key = std::hash::DefaultHasher::new();
    std::hash::Hash::hash(&(&system_text, &gains_text), &mut key);
    let tag = format!("system-{:016x}", std::hash::Hasher::finish(&key));
    let dir =
        |what: &str, files: &[(&str, &[u8])]| resources_dir_with(&format!("{tag}/{what}"), files);
    Ok(SystemFiles {
        system: system.to_path_buf(),
        gains: gains.to_path_buf(),
        resources: dir(
            "resources",
            &[("system.toml", &system_text), ("gains.toml", &gains_text)],
        ),
        other_gains: dir(
            "resources-other-gains",
            &[
                ("system.toml", &system_text),
                ("gains.toml", &other_gains_text),
            ],
        ),
        other_system: dir(
            "resources-other-system",
            &[
                ("system.toml", &other_system_text),
                ("gains.toml", &other_gains_text),
            ],
        ),
    })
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
