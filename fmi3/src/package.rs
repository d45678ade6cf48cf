//! FMI 3.0 `.fmu` archives (feature `package`): the layout of FMI 3.0 §2.5 —
//! `binaries/<platform tuple>/<modelIdentifier>.<so|dll|dylib>` for every platform given —
//! written by the shared, deterministic and atomic `fmi_core::package::write_archive`.
//!
//! The modelDescription.xml is read out of the first binary (`fmi3rs_get_text`), which must be
//! loadable on the packaging machine; the others (e.g. `x86_64-windows`) are zipped as built.

pub use fmi_core::package::{BinaryTexts, PackageError, read_binary_texts_via, write_archive};
use std::path::{Path, PathBuf};

/// The file name extension of a shared library on an FMI 3.0 platform tuple
/// (`<arch>-<sys>`, FMI 3.0 §2.5.1.4): `linux` → `so`, `windows` → `dll`, `darwin` → `dylib`.
pub fn library_extension(platform: &str) -> Result<&'static str, PackageError> {
    let bad = || PackageError::Binary(format!("unknown FMI 3.0 platform tuple \"{platform}\""));
    let (arch, sys) = platform.split_once('-').ok_or_else(bad)?;
    if !matches!(
        arch,
        "aarch32" | "aarch64" | "x86" | "x86_64" | "riscv32" | "riscv64"
    ) {
        return Err(bad());
    }
    match sys {
        "linux" => Ok("so"),
        "windows" => Ok("dll"),
        "darwin" => Ok("dylib"),
        _ => Err(bad()),
    }
}

/// Package FMI 3.0 binaries (`(platform tuple, built library)`, the first loadable here) with
/// the caller's prose and resources into `out`; returns the texts read from the first binary.
pub fn package_binaries(
    binaries: &[(String, PathBuf)],
    resources: &[(String, PathBuf)],
    prose_html: &str,
    out: &Path,
) -> Result<BinaryTexts, PackageError> {
    let (_, first) = binaries
        .first()
        .ok_or_else(|| PackageError::Binary("no binary to package".into()))?;
    let t = read_binary_texts_via(first, "fmi3rs_get_text")?;
    let mut entries = Vec::with_capacity(binaries.len());
    for (platform, path) in binaries {
        let ext = library_extension(platform)?;
        entries.push((
            format!("binaries/{platform}/{}.{ext}", t.model_identifier),
            path.clone(),
        ));
    }
    let doc = fmi_core::xml::documentation_page(
        &t.model_name,
        &t.description,
        crate::DOCUMENTATION_STANDARD,
        &t.guid,
        prose_html,
        &t.documentation_table,
    );
    write_archive(&t.model_description_xml, &entries, &doc, resources, out)?;
    Ok(t)
}

#[cfg(test)]
mod tests {
    use super::library_extension;

    #[test]
    fn platform_tuples_name_their_library_extension() {
        assert_eq!(library_extension("x86_64-linux").unwrap(), "so");
        assert_eq!(library_extension("aarch64-linux").unwrap(), "so");
        assert_eq!(library_extension("x86_64-windows").unwrap(), "dll");
        assert_eq!(library_extension("aarch64-darwin").unwrap(), "dylib");
        assert!(library_extension("linux64").is_err());
        assert!(library_extension("x86_64-plan9").is_err());
    }
}
