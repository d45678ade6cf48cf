//! The controller FMU finds its gains through every path spelling a master of this platform
//! uses (issue 10): `gains_file` as a native path, with forward slashes and as a `file:` URI,
//! and the `fmuResourceLocation` URI of an archive unpacked under a folder whose name has
//! spaces and non-ASCII letters. Through the C ABI, like a foreign master.
//!
//! This runs on the Linux build (`/tmp/…`, `file:///tmp/…`) and, under Wine, on the Windows
//! build (`C:\…`, `C:/…`, `file:///C:/…`) with `OCTOFTC_FTC_SO` naming the DLL: the spellings
//! below are the host's. A file the FMU must find is proven found by planting a broken one
//! there: only a file that was opened and read can fail to parse.

use reliability::binaries::Which;
use reliability::fmu::Loaded;
use reliability::slave::Slave;
use std::path::{Path, PathBuf};

/// A folder name a user's profile or an unpacking master can produce.
const AWKWARD: &str = "fmu dir ü é 测试";

fn ftc() -> Loaded {
    Loaded::load(Which::Ftc).unwrap_or_else(|e| panic!("{e}"))
}

fn good_gains() -> Vec<u8> {
    std::fs::read(reliability::binaries::workspace_root().join("ftc/gains/default.toml"))
        .expect("read ftc/gains/default.toml")
}

/// Parses as TOML up to a broken table header: the error names where, so it cannot be
/// mistaken for "file not found".
const BROKEN_GAINS: &[u8] = b"format_version = 2\n[observer\n";

fn awkward_dir() -> (tempfile::TempDir, PathBuf) {
    let root = tempfile::tempdir().expect("a temporary directory");
    let dir = root.path().join(AWKWARD);
    std::fs::create_dir_all(&dir).expect("create the awkward directory");
    (root, dir)
}

/// Every spelling of `file` a user of this platform may type into `gains_file`.
fn spellings(file: &Path) -> Vec<String> {
    let native = file.to_str().expect("a UTF-8 temp path").to_string();
    let uri = fmi2_import::file_uri(file);
    if cfg!(windows) {
        assert!(
            native.as_bytes().get(1) == Some(&b':'),
            "a Windows temp path starts with a drive: {native}"
        );
        vec![native.clone(), native.replace('\\', "/"), uri]
    } else {
        vec![native, uri]
    }
}

/// Instantiate, set `gains_file`, initialise: Ok, or the logged reason.
fn initialise(fmu: &Loaded, resources: Option<&str>, gains_file: &str) -> Result<(), String> {
    let mut slave = Slave::new(fmu, "paths", resources)?;
    // SAFETY: live instance; no experiment options.
    let r = unsafe { (fmu.api.setup_experiment)(slave.component(), 0, 0.0, 0.0, 0, 0.0) };
    assert_eq!(r, reliability::abi::OK);
    let r = unsafe { (fmu.api.enter_initialization_mode)(slave.component()) };
    assert_eq!(r, reliability::abi::OK);
    slave.set_string("gains_file", gains_file)?;
    let r = unsafe { (fmu.api.exit_initialization_mode)(slave.component()) };
    if r == reliability::abi::OK {
        Ok(())
    } else {
        Err(slave
            .messages()
            .last()
            .map(|m| m.message.clone())
            .unwrap_or_default())
    }
}

#[test]
fn gains_file_is_found_in_every_spelling_of_this_platform() {
    let fmu = ftc();
    let (_root, dir) = awkward_dir();
    let good = dir.join("gains.toml");
    let broken = dir.join("broken gains.toml");
    std::fs::write(&good, good_gains()).unwrap();
    std::fs::write(&broken, BROKEN_GAINS).unwrap();
    for spelling in spellings(&good) {
        initialise(&fmu, None, &spelling)
            .unwrap_or_else(|e| panic!("gains_file = {spelling:?} was refused: {e}"));
    }
    for spelling in spellings(&broken) {
        let e = initialise(&fmu, None, &spelling)
            .expect_err(&format!("a broken gains_file {spelling:?} was accepted"));
        assert!(
            e.contains("observer") && !e.to_lowercase().contains("cannot read"),
            "gains_file = {spelling:?} was not read as a file: {e}"
        );
    }
    let missing = dir.join("missing.toml");
    for spelling in spellings(&missing) {
        let e = initialise(&fmu, None, &spelling)
            .expect_err(&format!("a missing gains_file {spelling:?} was accepted"));
        assert!(e.contains("gains_file"), "{spelling:?}: {e}");
    }
}

#[test]
fn the_resource_location_of_an_awkward_folder_resolves_to_its_gains() {
    let fmu = ftc();
    let (_root, dir) = awkward_dir();
    let resources = dir.join("resources");
    std::fs::create_dir_all(&resources).unwrap();
    let uri = fmi2_import::file_uri(&resources);
    assert!(
        uri.contains("%20") && uri.contains("%C3%BC"),
        "the URI is percent-encoded as a master sends it: {uri}"
    );
    if cfg!(windows) {
        assert!(
            uri.starts_with("file:///") && uri.as_bytes()[9] == b':',
            "{uri}"
        );
    }
    // With the trailing slash fmpy adds, and without.
    for location in [uri.clone(), format!("{uri}/")] {
        std::fs::write(resources.join("gains.toml"), BROKEN_GAINS).unwrap();
        let e = initialise(&fmu, Some(&location), "")
            .expect_err("the broken resources/gains.toml was not read");
        assert!(
            e.contains("bundled gains file") && e.contains(AWKWARD),
            "fmuResourceLocation {location:?} did not resolve to resources/gains.toml: {e}"
        );
        std::fs::write(resources.join("gains.toml"), good_gains()).unwrap();
        initialise(&fmu, Some(&location), "").unwrap_or_else(|e| {
            panic!("fmuResourceLocation {location:?} with good gains was refused: {e}")
        });
    }
}
