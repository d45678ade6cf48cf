//! What the platform stages (Wine, qemu) read of a shipped binary: the file itself, out of a
//! packaged FMU, and its dependencies, read by the platform's cross binutils and checked
//! against the libraries every system of that platform has.

use anyhow::{Context, Result, bail};
use std::path::{Path, PathBuf};
use std::process::Command;

use crate::cross;
use crate::platform::Platform;

/// `binaries/<folder>/<file>` of the packaged FMU `fmu`, unpacked into `dir` as `<file>`.
pub fn unpack(fmu: &Path, folder: &str, file: &str, dir: &Path) -> Result<PathBuf> {
    let mut archive = zip::ZipArchive::new(std::fs::File::open(fmu)?)
        .with_context(|| format!("opening {}", fmu.display()))?;
    let entry = format!("binaries/{folder}/{file}");
    let mut packed = archive
        .by_name(&entry)
        .with_context(|| format!("{} has no {entry}", fmu.display()))?;
    let out = dir.join(file);
    std::io::copy(&mut packed, &mut std::fs::File::create(&out)?)?;
    Ok(out)
}

/// The standard output of `platform`'s cross binutils `tool` (`objdump`, `readelf`) run with
/// `flag` on `binary`.
pub fn binutils(platform: &Platform, tool: &str, flag: &str, binary: &Path) -> Result<String> {
    let program = format!("{}-{tool}", cross::binutils_prefix(platform)?);
    let out = Command::new(&program)
        .arg(flag)
        .arg(binary)
        .output()
        .with_context(|| format!("cannot run {program}"))?;
    if !out.status.success() {
        bail!("{program} {flag} {} failed", binary.display());
    }
    Ok(String::from_utf8_lossy(&out.stdout).into_owned())
}

/// Fails unless every library in `needed` (what `binary` imports) is one of `allowed`, naming
/// the others; `system` says whose installation the allowed ones are (`every Windows`).
pub fn check_allowed(
    binary: &Path,
    needed: &[String],
    allowed: &[&str],
    system: &str,
) -> Result<()> {
    let foreign: Vec<&String> = needed
        .iter()
        .filter(|d| !allowed.contains(&d.as_str()))
        .collect();
    if !foreign.is_empty() {
        bail!(
            "{} imports {foreign:?}, which not {system} has (allowed: {allowed:?})",
            binary.display()
        );
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_library_outside_the_allowed_list_is_named() {
        let needed = ["libc.so.6".to_string(), "libopenblas.so.0".to_string()];
        let e = check_allowed(Path::new("x.so"), &needed, &["libc.so.6"], "every Linux")
            .unwrap_err()
            .to_string();
        // Only the foreign library is named as imported; the allowed list follows.
        assert!(
            e.contains("imports [\"libopenblas.so.0\"], which not every Linux has"),
            "{e}"
        );
        assert!(
            check_allowed(
                Path::new("x.so"),
                &needed[..1],
                &["libc.so.6"],
                "every Linux"
            )
            .is_ok()
        );
    }
}
