//! Unpacking an `.fmu` (a zip archive) into a fresh temporary directory, and loading its
//! binary: the same for both standards, given the platform folder the importer loads.

use std::borrow::Cow;
use std::fs::File;
use std::io::{Read, Write};
use std::path::{Path, PathBuf};

use libloading::Library;
use tempfile::TempDir;
use zip::ZipArchive;
use zip::result::ZipError;

use crate::error::Error;

/// The file at the archive's root that every FMU has.
pub const MODEL_DESCRIPTION: &str = "modelDescription.xml";

/// Unpacks `fmu` into a new temporary directory (removed when the `TempDir` drops), leaving
/// out the binaries of every platform folder but `platform` (the importer's: `linux64` for
/// FMI 2.0, `x86_64-linux` for FMI 3.0).
///
/// Reading errors of the archive itself (truncated data, bad CRC, unsupported method) are
/// [`Error::Zip`]; errors writing the unpacked files are [`Error::Io`].
pub fn unpack(fmu: &Path, platform: &str) -> Result<TempDir, Error> {
    let zip_error = |source| Error::Zip {
        path: fmu.to_owned(),
        source,
    };
    let file = File::open(fmu).map_err(|source| Error::Io {
        path: fmu.to_owned(),
        source,
    })?;
    let mut archive = ZipArchive::new(file).map_err(zip_error)?;
    if archive.index_for_name(MODEL_DESCRIPTION).is_none() {
        return Err(Error::MissingModelDescription {
            path: fmu.to_owned(),
        });
    }

    let dir = tempfile::Builder::new()
        .prefix("fmi_import-")
        .tempdir()
        .map_err(|source| Error::Io {
            path: std::env::temp_dir(),
            source,
        })?;
    let io_error = |path: PathBuf| move |source| Error::Io { path, source };

    for index in 0..archive.len() {
        let mut entry = archive.by_index(index).map_err(zip_error)?;
        let Some(relative) = entry.enclosed_name() else {
            let name = String::from_utf8_lossy(entry.name_raw()).into_owned();
            return Err(zip_error(ZipError::InvalidArchive(Cow::Owned(format!(
                "entry `{name}` would be unpacked outside the FMU's directory"
            )))));
        };
        if for_another_platform(&relative, platform) {
            continue;
        }
        let target = dir.path().join(relative);
        if entry.is_dir() {
            std::fs::create_dir_all(&target).map_err(io_error(target.clone()))?;
            continue;
        }
        if let Some(parent) = target.parent() {
            std::fs::create_dir_all(parent).map_err(io_error(parent.to_owned()))?;
        }
        let mut out = File::create(&target).map_err(io_error(target.clone()))?;
        let mut buffer = [0u8; 64 * 1024];
        loop {
            let n = entry
                .read(&mut buffer)
                .map_err(|e| zip_error(ZipError::Io(e)))?;
            if n == 0 {
                break;
            }
            out.write_all(&buffer[..n])
                .map_err(io_error(target.clone()))?;
        }
    }
    Ok(dir)
}

/// `binaries/<platform>/…` of a platform other than this build's: not unpacked, as nothing
/// here loads it (the Windows DLLs in a two-platform archive were two thirds of the time
/// `octoftc run` spent opening its FMUs, callgrind).
fn for_another_platform(relative: &Path, platform: &str) -> bool {
    let mut parts = relative.components();
    parts.next().is_some_and(|c| c.as_os_str() == "binaries")
        && parts.next().is_some_and(|c| c.as_os_str() != platform)
}

/// The `fmiVersion` of an `.fmu`'s modelDescription.xml, read from the archive without
/// unpacking it: which importer (`fmi2_import`, `fmi3_import`) opens it.
///
/// Errors as [`unpack`]'s, and [`Error::Description`] for XML that is not well formed or
/// has no `fmiVersion`.
pub fn fmi_version(fmu: &Path) -> Result<String, Error> {
    let zip_error = |source| Error::Zip {
        path: fmu.to_owned(),
        source,
    };
    let file = File::open(fmu).map_err(|source| Error::Io {
        path: fmu.to_owned(),
        source,
    })?;
    let mut archive = ZipArchive::new(file).map_err(zip_error)?;
    let mut text = String::new();
    match archive.by_name(MODEL_DESCRIPTION) {
        Ok(mut entry) => entry
            .read_to_string(&mut text)
            .map_err(|e| zip_error(ZipError::Io(e)))?,
        Err(ZipError::FileNotFound) => {
            return Err(Error::MissingModelDescription {
                path: fmu.to_owned(),
            });
        }
        Err(e) => return Err(zip_error(e)),
    };
    let described = |source| Error::Description {
        file: format!("{}/{MODEL_DESCRIPTION}", fmu.display()),
        source: Box::new(source),
    };
    let root = crate::xml::parse(&text).map_err(described)?;
    crate::xml::required(&root, "fmiVersion")
        .map(|v| v.trim().to_owned())
        .map_err(described)
}

/// `dlopen` with `RTLD_NOW | RTLD_LOCAL`: unresolved symbols fail here, with the loader's
/// message, rather than at the first call; the FMU's symbols stay out of the global scope
/// so several FMUs (all exporting `fmi2DoStep` or `fmi3DoStep`) cannot clash.
pub fn load(binary: &Path) -> Result<Library, Error> {
    let error = |source| Error::LoadLibrary {
        path: binary.to_owned(),
        source,
    };
    #[cfg(unix)]
    {
        use libloading::os::unix::{Library as UnixLibrary, RTLD_LOCAL, RTLD_NOW};
        // SAFETY: loading runs the FMU's initialisers; trusting the FMU's code is inherent
        // to importing it.
        unsafe { UnixLibrary::open(Some(binary), RTLD_NOW | RTLD_LOCAL) }
            .map(Library::from)
            .map_err(error)
    }
    #[cfg(not(unix))]
    {
        // SAFETY: as above.
        unsafe { Library::new(binary) }.map_err(error)
    }
}

/// An `.fmu` unpacked, its description parsed and its binary loaded: what both importers'
/// `Fmu::open` start from. Field order is drop order: the library before the directory.
pub struct Opened<D> {
    /// The loaded binary.
    pub library: Library,
    /// The parsed `modelDescription.xml`.
    pub description: D,
    /// The loaded `binaries/<platform>/<model_identifier>.<suffix>`.
    pub binary: PathBuf,
    /// The unpacked `resources/` (it may not exist).
    pub resources: PathBuf,
    /// The unpacked archive, removed on drop.
    pub dir: TempDir,
}

/// Unpacks `fmu` for `platform`, parses its `modelDescription.xml` with `parse`, and loads the
/// binary of the model identifier `identifier` gives: each failure names the file, the entry or
/// what the archive has instead ([`Error::MissingBinary`] lists the platforms present).
pub fn open<D>(
    fmu: &Path,
    platform: &str,
    parse: impl FnOnce(&str) -> Result<D, crate::DescriptionError>,
    identifier: impl FnOnce(&D) -> &str,
) -> Result<Opened<D>, Error> {
    let dir = unpack(fmu, platform)?;
    let description = crate::xml::read_description(
        &dir.path().join(MODEL_DESCRIPTION),
        format_args!("{}/{MODEL_DESCRIPTION}", fmu.display()),
        parse,
    )?;
    let id = identifier(&description);
    let entry = binary_entry(platform, id);
    let binary = dir.path().join(&entry);
    if !binary.is_file() {
        return Err(Error::MissingBinary {
            fmu: fmu.to_owned(),
            entry,
            model_identifier: id.to_owned(),
            present: platforms_in(dir.path()),
        });
    }
    let library = load(&binary)?;
    Ok(Opened {
        library,
        description,
        binary,
        resources: dir.path().join("resources"),
        dir,
    })
}

/// # Safety
/// `p` is NULL or a NUL-terminated string that stays valid during the call.
pub unsafe fn c_text(p: *const std::ffi::c_char) -> String {
    if p.is_null() {
        String::new()
    } else {
        // SAFETY: forwarded to the caller.
        unsafe { std::ffi::CStr::from_ptr(p) }
            .to_string_lossy()
            .into_owned()
    }
}

/// The shared-library suffix of this platform.
pub const LIBRARY_SUFFIX: &str = if cfg!(target_os = "windows") {
    "dll"
} else if cfg!(target_os = "macos") {
    "dylib"
} else {
    "so"
};

/// `binaries/<platform>/<model_identifier>.<suffix>`, as an archive entry name.
pub fn binary_entry(platform: &str, model_identifier: &str) -> String {
    format!("binaries/{platform}/{model_identifier}.{LIBRARY_SUFFIX}")
}

/// The platform folders under an unpacked archive's `binaries/`, sorted (for the
/// missing-binary message).
pub fn platforms_in(dir: &Path) -> Vec<String> {
    let mut found: Vec<String> = std::fs::read_dir(dir.join("binaries"))
        .into_iter()
        .flatten()
        .flatten()
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .collect();
    found.sort();
    found
}

/// An RFC 8089 `file:` URI for an absolute path, percent-encoding all but unreserved
/// characters and `/` (what FMI 2.0 asks for in `fmuResourceLocation`).
pub fn file_uri(path: &Path) -> String {
    let mut uri = String::from("file://");
    let text = path.to_string_lossy();
    let text = text.replace('\\', "/");
    if !text.starts_with('/') {
        uri.push('/');
    }
    for byte in text.bytes() {
        match byte {
            b'A'..=b'Z' | b'a'..=b'z' | b'0'..=b'9' | b'-' | b'.' | b'_' | b'~' | b'/' => {
                uri.push(byte as char)
            }
            // Windows drive letters stay readable: file:///C:/…
            b':' => uri.push(':'),
            other => uri.push_str(&format!("%{other:02X}")),
        }
    }
    uri
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn file_uri_percent_encodes() {
        assert_eq!(
            file_uri(Path::new("/tmp/a b/résumé/resources")),
            "file:///tmp/a%20b/r%C3%A9sum%C3%A9/resources"
        );
        assert_eq!(file_uri(Path::new("/x/y")), "file:///x/y");
    }

    #[test]
    fn only_this_platforms_binaries_are_unpacked() {
        let skipped = |p: &str| super::for_another_platform(Path::new(p), "linux64");
        assert!(!skipped(&binary_entry("linux64", "lag")));
        assert!(skipped("binaries/plan9/lag.so"));
        assert!(!skipped("binaries"));
        assert!(!skipped("resources/binaries/x"));
        assert!(!skipped(MODEL_DESCRIPTION));
    }

    #[test]
    fn binary_entry_names_the_platform_folder() {
        assert_eq!(
            binary_entry("x86_64-linux", "lag"),
            format!("binaries/x86_64-linux/lag.{LIBRARY_SUFFIX}")
        );
    }
}
