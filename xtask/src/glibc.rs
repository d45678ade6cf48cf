//! The glibc symbol versions a shipped Linux ELF file needs, read from its version-needs section
//! (`.gnu.version_r`, what the dynamic loader checks before it runs a line of the binary:
//! "version `GLIBC_2.34' not found" is this check failing), and the check against
//! [`crate::zig::GLIBC_FLOOR`]. `readelf` reads ELF files of every architecture, so the host's
//! binutils check the aarch64 binaries too.

use anyhow::{Context, Result, bail};
use std::path::Path;
use std::process::Command;

/// A glibc symbol version (`GLIBC_2.14` is `(2, 14)`; `GLIBC_2.2.5` is `(2, 2)`: the third
/// number never decides against a floor of the form x.y).
pub type Version = (u32, u32);

/// The `GLIBC_*` versions named in `readelf --version-info` output's version-needs section;
/// `GLIBC_PRIVATE` (glibc's internal interface, never stable across releases) is an error.
pub fn needed_versions(readelf_text: &str) -> Result<Vec<Version>> {
    let mut versions = Vec::new();
    let mut in_needs = false;
    for line in readelf_text.lines() {
        if line.starts_with("Version needs section") {
            in_needs = true;
            continue;
        }
        if line.starts_with("Version ") && !line.starts_with("Version needs section") {
            in_needs = false;
        }
        if !in_needs {
            continue;
        }
        // "  0x0010:   Name: GLIBC_2.14  Flags: none  Version: 4"
        let Some(name) = line
            .split("Name: ")
            .nth(1)
            .and_then(|r| r.split_whitespace().next())
        else {
            continue;
        };
        let Some(number) = name.strip_prefix("GLIBC_") else {
            continue;
        };
        if number == "PRIVATE" {
            bail!("needs GLIBC_PRIVATE, glibc's internal interface");
        }
        let mut parts = number.split('.').map(str::parse::<u32>);
        match (parts.next(), parts.next()) {
            (Some(Ok(major)), Some(Ok(minor))) => versions.push((major, minor)),
            _ => bail!("cannot read the glibc version `{name}`"),
        }
    }
    versions.sort();
    versions.dedup();
    Ok(versions)
}

/// The newest glibc version `binary` needs (`None`: it needs no versioned glibc symbol).
pub fn newest_needed(binary: &Path) -> Result<Option<Version>> {
    let out = Command::new("readelf")
        .args(["--version-info", "--wide"])
        .arg(binary)
        .output()
        .context("cannot run readelf (binutils; `cargo xtask test` installs it)")?;
    if !out.status.success() {
        bail!(
            "readelf --version-info {} failed: {}",
            binary.display(),
            String::from_utf8_lossy(&out.stderr)
        );
    }
    let versions = needed_versions(&String::from_utf8_lossy(&out.stdout))
        .with_context(|| binary.display().to_string())?;
    Ok(versions.last().copied())
}

/// Fails when `binary` needs a glibc newer than `floor`, naming the version; returns the
/// newest it needs.
pub fn check(binary: &Path, floor: Version) -> Result<Option<Version>> {
    let newest = newest_needed(binary)?;
    if let Some(v) = newest.filter(|v| *v > floor) {
        bail!(
            "{} needs GLIBC_{}.{}, newer than the floor {}.{} (docs/fmi.md, \"Platforms\"): \
             it was not linked by zig at the floor",
            binary.display(),
            v.0,
            v.1,
            floor.0,
            floor.1
        );
    }
    Ok(newest)
}

/// `GLIBC_2.14`, or `no versioned glibc symbol`.
pub fn describe(newest: Option<Version>) -> String {
    match newest {
        Some((major, minor)) => format!("GLIBC_{major}.{minor}"),
        None => "no versioned glibc symbol".into(),
    }
}

/// Whether `path` starts with the ELF magic.
pub fn is_elf(path: &Path) -> bool {
    use std::io::Read;
    let mut magic = [0u8; 4];
    std::fs::File::open(path)
        .and_then(|mut f| f.read_exact(&mut magic))
        .is_ok()
        && magic == *b"\x7fELF"
}

#[cfg(test)]
mod tests {
    use super::*;

    const READELF: &str = "\
Version symbols section '.gnu.version' contains 3 entries:
 Addr: 0x0000000000000a2c  Offset: 0x000a2c  Link: 4 (.dynsym)
  000:   0 (*local*)       2 (GLIBC_2.2.5)   3 (GLIBC_2.34)

Version definition section '.gnu.version_d' contains 1 entry:
  000000: Rev: 1  Flags: BASE  Index: 1  Cnt: 1  Name: GLIBC_2.99

Version needs section '.gnu.version_r' contains 2 entries:
 Addr: 0x0000000000000a40  Offset: 0x000a40  Link: 5 (.dynstr)
  000000: Version: 1  File: libm.so.6  Cnt: 1
  0x0010:   Name: GLIBC_2.29  Flags: none  Version: 4
  0x0020: Version: 1  File: libc.so.6  Cnt: 2
  0x0030:   Name: GLIBC_2.2.5  Flags: none  Version: 3
  0x0040:   Name: GLIBC_2.14  Flags: none  Version: 2
";

    #[test]
    fn only_the_version_needs_are_read_and_sorted() {
        // GLIBC_2.99 is a version *defined* (as libc itself does), not needed: not counted.
        assert_eq!(
            needed_versions(READELF).unwrap(),
            vec![(2, 2), (2, 14), (2, 29)]
        );
        let private = READELF.replace("GLIBC_2.14", "GLIBC_PRIVATE");
        assert!(
            needed_versions(&private)
                .unwrap_err()
                .to_string()
                .contains("GLIBC_PRIVATE")
        );
        assert_eq!(needed_versions("no sections here").unwrap(), vec![]);
    }

    /// A binary of this machine's own gcc needs this machine's glibc (2.34 on Debian 12:
    /// `__libc_start_main@GLIBC_2.34`), so the check must refuse it at 2.17 and pass it at its
    /// own version.
    #[test]
    fn a_binary_linked_against_this_machine_s_glibc_fails_the_floor() {
        let binary = std::env::current_exe().unwrap();
        let newest = newest_needed(&binary).unwrap().expect("links glibc");
        assert!(newest > (2, 17), "{newest:?}");
        let e = check(&binary, (2, 17)).unwrap_err().to_string();
        assert!(
            e.contains(&format!("needs {}", describe(Some(newest)))) && e.contains("2.17"),
            "{e}"
        );
        assert_eq!(check(&binary, newest).unwrap(), Some(newest));
        assert!(is_elf(&binary));
        assert!(!is_elf(Path::new("Cargo.toml")));
    }
}
