//! Writing `.fmu` archives (feature `package`), for both standards' packagers (`fmi2::package`,
//! `fmi3::package`), which choose the platform folders and the text export the XML is read with.
//!
//! Layout: `modelDescription.xml`, `binaries/<platform>/<modelIdentifier>.<so|dll|dylib>` for
//! each platform given (no `lib` prefix: `binaries/linux64/x.so`, `binaries/win64/x.dll`),
//! `documentation/index.html`, `resources/<path>` for each resource given. Entries are written
//! in that fixed order (binaries in the order given, resources sorted), all with the DOS epoch timestamp (1980-01-01) and
//! fixed permissions, so the same inputs give a byte-identical archive. The file is written to
//! a temporary file in the target directory and renamed into place, so a reader never sees a
//! partial `.fmu`.

use crate::frame::text_kind;
use std::fmt;
use std::fs::{self, File};
use std::io::{self, Write};
use std::path::{Component, Path, PathBuf};
use zip::write::SimpleFileOptions;
use zip::{CompressionMethod, DateTime, ZipWriter};

#[derive(Debug)]
pub enum PackageError {
    Io(io::Error),
    Zip(zip::result::ZipError),
    /// The binary could not be loaded or does not export its text function.
    Binary(String),
    /// A resource path is absolute, escapes `resources/`, or is not UTF-8/forward-slashed.
    BadResourcePath(String),
    /// A platform binary is given twice, has no `.so`/`.dll`/`.dylib` extension, or none is given.
    BadBinary(String),
}

impl fmt::Display for PackageError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            PackageError::Io(e) => write!(f, "I/O error: {e}"),
            PackageError::Zip(e) => write!(f, "zip error: {e}"),
            PackageError::Binary(e) => write!(f, "FMU binary: {e}"),
            PackageError::BadResourcePath(p) => write!(f, "bad resource path \"{p}\""),
            PackageError::BadBinary(p) => write!(f, "bad platform binary: {p}"),
        }
    }
}

impl std::error::Error for PackageError {}

impl From<io::Error> for PackageError {
    fn from(e: io::Error) -> Self {
        PackageError::Io(e)
    }
}

impl From<zip::result::ZipError> for PackageError {
    fn from(e: zip::result::ZipError) -> Self {
        PackageError::Zip(e)
    }
}

/// Everything that goes into an `.fmu`.
#[derive(Clone, Debug)]
pub struct FmuContents {
    pub model_identifier: String,
    pub model_description_xml: String,
    /// The shared libraries to ship, one per platform: each goes to
    /// `binaries/<platform>/<model_identifier>.<its extension>`.
    pub binaries: Vec<PlatformBinary>,
    /// `(path inside resources/, file on disk)`.
    pub resources: Vec<(String, PathBuf)>,
    /// The complete `documentation/index.html`.
    pub documentation_html: String,
}

/// One platform's shared library.
#[derive(Clone, Debug)]
pub struct PlatformBinary {
    /// The `binaries/` folder (FMI 2.0 §2.3: `linux64`, `win64`, `darwin64`).
    pub platform: String,
    pub path: PathBuf,
}

impl PlatformBinary {
    pub fn new(platform: &str, path: impl Into<PathBuf>) -> Self {
        PlatformBinary {
            platform: platform.to_string(),
            path: path.into(),
        }
    }

    /// `binaries/<platform>/<model_identifier>.<extension>`.
    fn entry(&self, model_identifier: &str) -> Result<String, PackageError> {
        let extension = self
            .path
            .extension()
            .and_then(|e| e.to_str())
            .filter(|e| matches!(*e, "so" | "dll" | "dylib"))
            .ok_or_else(|| {
                PackageError::BadBinary(format!(
                    "{} is not a .so, .dll or .dylib",
                    self.path.display()
                ))
            })?;
        if self.platform.is_empty() || self.platform.contains(['/', '\\', '.']) {
            return Err(PackageError::BadBinary(format!(
                "platform folder \"{}\"",
                self.platform
            )));
        }
        Ok(format!(
            "binaries/{}/{model_identifier}.{extension}",
            self.platform
        ))
    }
}

/// The text artefacts read out of a built FMU binary.
#[derive(Clone, Debug)]
pub struct BinaryTexts {
    pub model_identifier: String,
    pub model_description_xml: String,
    pub documentation_table: String,
    pub guid: String,
    pub model_name: String,
    pub description: String,
}

/// `dlopen` a built FMU binary and read its texts through its text export `symbol`
/// (`fmi2rs_get_text` of the FMI 2.0 layer, `fmi3rs_get_text` of the FMI 3.0 layer, which
/// answers the FMI 3.0 modelDescription.xml; the kinds are [`crate::frame::text_kind`]).
pub fn read_binary_texts_via(binary: &Path, symbol: &str) -> Result<BinaryTexts, PackageError> {
    type GetText = unsafe extern "C" fn(core::ffi::c_int, *mut core::ffi::c_char, usize) -> usize;
    let b = |e: String| PackageError::Binary(format!("{}: {e}", binary.display()));
    // SAFETY: loading runs no Rust initialisers (the layer has no global constructors).
    let lib = unsafe { libloading::Library::new(binary) }.map_err(|e| b(e.to_string()))?;
    let get: libloading::Symbol<GetText> =
        unsafe { lib.get(symbol.as_bytes()) }.map_err(|e| b(e.to_string()))?;
    let read = |kind: i32| -> Result<String, PackageError> {
        // SAFETY: a NULL buffer asks for the size only.
        let need = unsafe { get(kind, core::ptr::null_mut(), 0) };
        if need == 0 {
            return Err(b(format!(
                "{symbol}({kind}) failed (invalid variable table?)"
            )));
        }
        let mut buf = vec![0u8; need];
        // SAFETY: `buf` has `need` bytes.
        let got = unsafe { get(kind, buf.as_mut_ptr() as *mut core::ffi::c_char, need) };
        if got != need {
            return Err(b(format!("{symbol}({kind}) changed size")));
        }
        buf.pop();
        String::from_utf8(buf).map_err(|_| b("text is not UTF-8".into()))
    };
    Ok(BinaryTexts {
        model_identifier: read(text_kind::MODEL_IDENTIFIER)?,
        model_description_xml: read(text_kind::MODEL_DESCRIPTION)?,
        documentation_table: read(text_kind::DOCUMENTATION_TABLE)?,
        guid: read(text_kind::GUID)?,
        model_name: read(text_kind::MODEL_NAME)?,
        description: read(text_kind::DESCRIPTION)?,
    })
}

fn check_resource_path(p: &str) -> Result<(), PackageError> {
    let bad = || PackageError::BadResourcePath(p.to_owned());
    if p.is_empty() || p.contains('\\') || p.starts_with('/') {
        return Err(bad());
    }
    for c in Path::new(p).components() {
        if !matches!(c, Component::Normal(_)) {
            return Err(bad());
        }
    }
    Ok(())
}

/// Write an `.fmu` atomically (temporary file in the same directory, then rename).
pub fn write_fmu(c: &FmuContents, out: &Path) -> Result<(), PackageError> {
    let entries = c
        .binaries
        .iter()
        .map(|b| Ok((b.entry(&c.model_identifier)?, b.path.clone())))
        .collect::<Result<Vec<_>, PackageError>>()?;
    write_archive(
        &c.model_description_xml,
        &entries,
        &c.documentation_html,
        &c.resources,
        out,
    )
}

/// Write an `.fmu` atomically: `modelDescription.xml`, each binary at its path in the archive
/// (`binaries/<platform>/<id>.<ext>`, in the order given), `documentation/index.html`, the
/// resources (sorted). Shared by the FMI 2.0 and FMI 3.0 packagers.
pub fn write_archive(
    model_description_xml: &str,
    binaries: &[(String, PathBuf)],
    documentation_html: &str,
    resources: &[(String, PathBuf)],
    out: &Path,
) -> Result<(), PackageError> {
    let mut resources = resources.to_vec();
    resources.sort_by(|a, b| a.0.cmp(&b.0));
    for w in resources.windows(2) {
        if w[0].0 == w[1].0 {
            return Err(PackageError::BadResourcePath(format!(
                "{} (given twice)",
                w[0].0
            )));
        }
    }
    for (p, _) in &resources {
        check_resource_path(p)?;
    }
    if binaries.is_empty() {
        return Err(PackageError::BadBinary("no binary given".into()));
    }
    for (i, (entry, _)) in binaries.iter().enumerate() {
        if binaries[..i].iter().any(|(e, _)| e == entry) {
            return Err(PackageError::BadBinary(format!("{entry} given twice")));
        }
    }
    let dir = match out.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_owned(),
        _ => PathBuf::from("."),
    };
    fs::create_dir_all(&dir)?;
    let file_name = out
        .file_name()
        .ok_or_else(|| PackageError::Io(io::Error::other("output path has no file name")))?;
    let tmp = dir.join(format!(
        ".{}.tmp-{}",
        file_name.to_string_lossy(),
        std::process::id()
    ));
    let result = (|| -> Result<(), PackageError> {
        let f = File::create(&tmp)?;
        let mut z = ZipWriter::new(f);
        let opts = |mode: u32| {
            SimpleFileOptions::default()
                .compression_method(CompressionMethod::Deflated)
                .last_modified_time(DateTime::default())
                .unix_permissions(mode)
        };
        z.start_file("modelDescription.xml", opts(0o644))?;
        z.write_all(model_description_xml.as_bytes())?;
        for (path, binary) in binaries {
            z.start_file(path.as_str(), opts(0o755))?;
            z.write_all(&fs::read(binary)?)?;
        }
        z.start_file("documentation/index.html", opts(0o644))?;
        z.write_all(documentation_html.as_bytes())?;
        for (p, src) in &resources {
            z.start_file(format!("resources/{p}"), opts(0o644))?;
            z.write_all(&fs::read(src)?)?;
        }
        let f = z.finish()?;
        f.sync_all()?;
        Ok(())
    })();
    match result {
        Ok(()) => {
            fs::rename(&tmp, out)?;
            Ok(())
        }
        Err(e) => {
            let _ = fs::remove_file(&tmp);
            Err(e)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::io::Read;

    fn contents(dir: &Path) -> FmuContents {
        let bin = dir.join("libx.so");
        fs::write(&bin, b"\x7fELF fake").unwrap();
        let dll = dir.join("x.dll");
        fs::write(&dll, b"MZ fake").unwrap();
        let res = dir.join("gains.toml");
        fs::write(&res, b"k = 1\n").unwrap();
        FmuContents {
            model_identifier: "x".into(),
            model_description_xml: "<fmiModelDescription/>".into(),
            binaries: vec![
                PlatformBinary::new("linux64", bin),
                PlatformBinary::new("win64", dll),
            ],
            resources: vec![("data/gains.toml".into(), res)],
            documentation_html: "<html></html>".into(),
        }
    }

    #[test]
    fn archive_layout_and_determinism() {
        let d = tempfile::tempdir().unwrap();
        let c = contents(d.path());
        let a = d.path().join("a.fmu");
        let b = d.path().join("out/b.fmu");
        write_fmu(&c, &a).unwrap();
        write_fmu(&c, &b).unwrap();
        assert_eq!(fs::read(&a).unwrap(), fs::read(&b).unwrap());
        let mut z = zip::ZipArchive::new(File::open(&a).unwrap()).unwrap();
        let names: Vec<String> = (0..z.len())
            .map(|i| z.by_index(i).unwrap().name().unwrap().to_string())
            .collect();
        assert_eq!(
            names,
            [
                "modelDescription.xml",
                "binaries/linux64/x.so",
                "binaries/win64/x.dll",
                "documentation/index.html",
                "resources/data/gains.toml"
            ]
        );
        let mut s = String::new();
        z.by_name("resources/data/gains.toml")
            .unwrap()
            .read_to_string(&mut s)
            .unwrap();
        assert_eq!(s, "k = 1\n");
        // No temporary file left behind.
        let left: Vec<_> = fs::read_dir(d.path())
            .unwrap()
            .filter_map(|e| e.ok())
            .filter(|e| e.file_name().to_string_lossy().contains(".tmp-"))
            .collect();
        assert!(left.is_empty());
    }

    #[test]
    fn bad_resource_paths_are_refused() {
        let d = tempfile::tempdir().unwrap();
        for p in ["../x", "/abs", "a\\b", "", "a/../../b"] {
            let mut c = contents(d.path());
            c.resources[0].0 = p.into();
            assert!(
                matches!(
                    write_fmu(&c, &d.path().join("x.fmu")),
                    Err(PackageError::BadResourcePath(_))
                ),
                "{p}"
            );
        }
        assert!(!d.path().join("x.fmu").exists());
    }

    #[test]
    fn bad_platform_binaries_are_refused() {
        let d = tempfile::tempdir().unwrap();
        let cases: [fn(&mut FmuContents); 4] = [
            |c| c.binaries.clear(),
            |c| c.binaries[1] = c.binaries[0].clone(),
            |c| {
                c.binaries[1].path.set_extension("exe");
            },
            |c| c.binaries[1].platform = "../win64".into(),
        ];
        for (i, edit) in cases.iter().enumerate() {
            let mut c = contents(d.path());
            edit(&mut c);
            assert!(
                matches!(
                    write_fmu(&c, &d.path().join("x.fmu")),
                    Err(PackageError::BadBinary(_))
                ),
                "case {i}"
            );
        }
        assert!(!d.path().join("x.fmu").exists());
    }
}
