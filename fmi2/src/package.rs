//! FMI 2.0 `.fmu` archives (feature `package`): `binaries/<platform>/<modelIdentifier>.<so|dll|dylib>`
//! in FMI 2.0's platform folders (§2.3: `linux64`, `win64`, `darwin64`), the modelDescription.xml
//! read out of the binary with `fmi2rs_get_text`. The archive itself (deterministic, atomic,
//! the resources checked) is written by `fmi_core::package`, shared with the FMI 3.0 packager.

pub use fmi_core::package::{
    BinaryTexts, FmuContents, PackageError, PlatformBinary, read_binary_texts_via, write_archive,
    write_fmu,
};
use std::path::{Path, PathBuf};

/// `dlopen` an FMU binary built with [`crate::export_fmi2!`] and read its texts through
/// `fmi2rs_get_text`.
pub fn read_binary_texts(binary: &Path) -> Result<BinaryTexts, PackageError> {
    read_binary_texts_via(binary, "fmi2rs_get_text")
}

/// Package a built `linux64` FMU binary: read its modelDescription.xml and documentation table
/// from the binary itself, add the caller's prose (an HTML fragment) and resources, and write
/// `out` atomically. Returns the texts read (model identifier, GUID, ...).
pub fn package_binary(
    binary: &Path,
    resources: &[(String, PathBuf)],
    prose_html: &str,
    out: &Path,
) -> Result<BinaryTexts, PackageError> {
    let binaries = [PlatformBinary::new("linux64", binary)];
    package_binaries(binary, &binaries, resources, prose_html, out)
}

/// Package the binaries of one FMU for several platforms, its texts read from `host_binary`
/// (the one this machine can load; every platform's binary is built from the same sources, so
/// the same table).
pub fn package_binaries(
    host_binary: &Path,
    binaries: &[PlatformBinary],
    resources: &[(String, PathBuf)],
    prose_html: &str,
    out: &Path,
) -> Result<BinaryTexts, PackageError> {
    let t = read_binary_texts(host_binary)?;
    let doc = fmi_core::xml::documentation_page(
        &t.model_name,
        &t.description,
        crate::DOCUMENTATION_STANDARD,
        &t.guid,
        prose_html,
        &t.documentation_table,
    );
    write_fmu(
        &FmuContents {
            model_identifier: t.model_identifier.clone(),
            model_description_xml: t.model_description_xml.clone(),
            binaries: binaries.to_vec(),
            resources: resources.to_vec(),
            documentation_html: doc,
        },
        out,
    )?;
    Ok(t)
}
