//! The platforms an FMU carries binaries for: their `binaries/` folder names, their library
//! file names, and whether this machine builds them natively or cross.
//!
//! The host is known when xtask is compiled (`cfg!`), so `cargo xtask fmus` on a Mac builds
//! `darwin64` and on Windows `win64`, with the toolchain that runs it. From x86-64 Linux, the
//! Windows and aarch64 Linux binaries are cross-built ([`crate::cross`]); other cross targets
//! are not available here (darwin needs Apple's SDK).

use anyhow::{Result, bail};

/// One platform of the `binaries/` folders (FMI 2.0 §2.3, FMI 3.0 §2.5.1.1).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Platform {
    /// The FMI 2.0 folder name (`linux64`, `win64`, `darwin64`, and FMI 2.0.5's platform
    /// tuples for the others: `aarch64-linux`); `None` for a platform the FMI 2.0 archives do
    /// not carry.
    pub fmi2_folder: Option<&'static str>,
    /// The FMI 3.0 platform tuple (`x86_64-linux`, `x86_64-windows`, `aarch64-darwin`).
    pub fmi3_folder: &'static str,
    /// What the shared library of crate library `name` is called on this platform.
    library_style: LibraryStyle,
    /// The Rust target triple cross builds use; `None` for a platform only built natively.
    pub cross_target: Option<&'static str>,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum LibraryStyle {
    /// `lib<name>.so`
    Elf,
    /// `<name>.dll`
    Pe,
    /// `lib<name>.dylib`
    MachO,
}

pub const LINUX64: Platform = Platform {
    fmi2_folder: Some("linux64"),
    fmi3_folder: "x86_64-linux",
    library_style: LibraryStyle::Elf,
    cross_target: None,
};

/// Windows 7–11, x86-64: the `x86_64-win7-windows-gnu` target, whose DLL imports only what
/// every Windows (and Debian's Wine 8) has; the tier-1 `x86_64-pc-windows-gnu` DLL imports
/// `bcryptprimitives.dll` and `api-ms-win-core-synch-l1-2-0.dll`, which Wine 8 lacks, so it
/// could not be tested here (docs/fmi.md, "Platforms").
pub const WIN64: Platform = Platform {
    fmi2_folder: Some("win64"),
    fmi3_folder: "x86_64-windows",
    library_style: LibraryStyle::Pe,
    cross_target: Some("x86_64-win7-windows-gnu"),
};

/// Linux on 64-bit ARM (ARM boards for hardware-in-the-loop, ARM servers, the `linux/arm64`
/// containers of Apple-silicon machines), tested under qemu-user (`cargo xtask qemu-test`).
/// FMI 2.0 §2.3 lists no ARM folder; FMI 2.0.5 (§2.3, "the platform tuples of FMI 3.0 may be
/// used for other platforms") puts the binary in `binaries/aarch64-linux`, FMI 3.0's tuple.
pub const AARCH64_LINUX: Platform = Platform {
    fmi2_folder: Some("aarch64-linux"),
    fmi3_folder: "aarch64-linux",
    library_style: LibraryStyle::Elf,
    cross_target: Some("aarch64-unknown-linux-gnu"),
};

pub const DARWIN64: Platform = Platform {
    fmi2_folder: Some("darwin64"),
    fmi3_folder: if cfg!(target_arch = "aarch64") {
        "aarch64-darwin"
    } else {
        "x86_64-darwin"
    },
    library_style: LibraryStyle::MachO,
    cross_target: None,
};

/// Every platform `--platform` can name.
pub const ALL: [Platform; 4] = [LINUX64, WIN64, AARCH64_LINUX, DARWIN64];

impl Platform {
    /// The platform xtask itself was compiled for: where the native build's binaries go.
    pub const fn host() -> Option<Platform> {
        if cfg!(all(target_os = "linux", target_arch = "x86_64")) {
            Some(LINUX64)
        } else if cfg!(all(target_os = "windows", target_arch = "x86_64")) {
            Some(WIN64)
        } else if cfg!(target_os = "macos") {
            // FMI 2.0 names one macOS folder; a build on Apple silicon ships its arm64
            // binary there, which is what FMI 2.0 masters on that machine load.
            Some(DARWIN64)
        } else {
            None
        }
    }

    /// The platforms this host builds by default: its own, and the cross builds it can make
    /// (from x86-64 Linux: Windows and aarch64 Linux).
    pub fn defaults() -> Result<Vec<Platform>> {
        let host = Platform::host()
            .ok_or_else(|| anyhow::anyhow!("this host has no FMI 2.0 platform folder"))?;
        Ok(if host == LINUX64 {
            vec![LINUX64, WIN64, AARCH64_LINUX]
        } else {
            vec![host]
        })
    }

    /// The name messages and `--platform` use: the FMI 2.0 folder where there is one (`linux64`),
    /// else the FMI 3.0 tuple (`aarch64-linux`).
    pub fn name(&self) -> &'static str {
        self.fmi2_folder.unwrap_or(self.fmi3_folder)
    }

    /// `--platform` values: a comma-separated list of platform names (FMI 2.0 folders or FMI
    /// 3.0 tuples: `linux64` and `x86_64-linux` are one platform), or `all`.
    pub fn parse_list(text: &str) -> Result<Vec<Platform>> {
        if text == "all" {
            return Platform::defaults();
        }
        let mut list = Vec::new();
        for name in text.split(',').map(str::trim) {
            let Some(p) = ALL
                .iter()
                .find(|p| p.fmi2_folder == Some(name) || p.fmi3_folder == name)
            else {
                let names: Vec<&str> = ALL.iter().map(Platform::name).collect();
                bail!("unknown platform `{name}`; the platforms are {names:?} and `all`");
            };
            if !Platform::defaults()?.contains(p) {
                bail!(
                    "platform `{name}` cannot be built on this host (it builds {:?})",
                    Platform::defaults()?
                        .iter()
                        .map(Platform::name)
                        .collect::<Vec<_>>()
                );
            }
            if !list.contains(p) {
                list.push(*p);
            }
        }
        if !list.contains(&Platform::host().expect("defaults() checked the host")) {
            // The modelDescription.xml is read out of the host binary (docs/fmi.md).
            bail!("--platform must include this host's platform, which the packager reads");
        }
        Ok(list)
    }

    /// Built by the toolchain running xtask (no `--target`).
    pub fn is_host(&self) -> bool {
        Platform::host() == Some(*self)
    }

    /// The file cargo writes for cdylib `name` (`octorotor_plant`).
    pub fn library_file(&self, name: &str) -> String {
        match self.library_style {
            LibraryStyle::Elf => format!("lib{name}.so"),
            LibraryStyle::Pe => format!("{name}.dll"),
            LibraryStyle::MachO => format!("lib{name}.dylib"),
        }
    }

    /// The executable file name of binary `name`.
    pub fn executable_file(&self, name: &str) -> String {
        match self.library_style {
            LibraryStyle::Pe => format!("{name}.exe"),
            _ => name.to_string(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn library_names_follow_each_platform_s_convention() {
        assert_eq!(LINUX64.library_file("octorotor_ftc"), "liboctorotor_ftc.so");
        assert_eq!(WIN64.library_file("octorotor_ftc"), "octorotor_ftc.dll");
        assert_eq!(
            DARWIN64.library_file("octorotor_ftc"),
            "liboctorotor_ftc.dylib"
        );
        assert_eq!(
            AARCH64_LINUX.library_file("octorotor_ftc"),
            "liboctorotor_ftc.so"
        );
        assert_eq!(WIN64.executable_file("octoftc"), "octoftc.exe");
        assert_eq!(AARCH64_LINUX.executable_file("octoftc"), "octoftc");
        assert_eq!(LINUX64.executable_file("octoftc"), "octoftc");
    }

    #[test]
    fn platform_lists_name_the_unknown_and_need_the_host() {
        let e = Platform::parse_list("linux65").unwrap_err().to_string();
        assert!(e.contains("linux65") && e.contains("linux64"), "{e}");
        if Platform::host() == Some(LINUX64) {
            assert_eq!(Platform::parse_list("linux64").unwrap(), vec![LINUX64]);
            assert_eq!(
                Platform::parse_list("linux64,win64").unwrap(),
                vec![LINUX64, WIN64]
            );
            assert_eq!(
                Platform::parse_list("all").unwrap(),
                vec![LINUX64, WIN64, AARCH64_LINUX]
            );
            // FMI 3.0 tuples name platforms too (`x86_64-linux` is `linux64`).
            assert_eq!(
                Platform::parse_list("x86_64-linux,aarch64-linux,linux64").unwrap(),
                vec![LINUX64, AARCH64_LINUX]
            );
            assert!(Platform::parse_list("win64").is_err());
            assert!(Platform::parse_list("aarch64-linux").is_err());
            assert!(Platform::parse_list("darwin64").is_err());
        }
    }
}
