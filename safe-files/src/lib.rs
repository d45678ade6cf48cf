//! The two file operations octoftc's file formats share (the octorotor's gains file in `ftc`,
//! the system and gains files of `lipsys`), written once:
//!
//! - [`read_bounded`]: the UTF-8 text of a **regular** file of at most `max` bytes. The path
//!   may come from an FMU parameter, i.e. from whatever master loads the FMU: `/dev/zero` was
//!   once read until the host ran out of memory, and a FIFO would block the read forever
//!   (docs/reliability.md, F6). The kind is checked first, so a FIFO is never opened.
//! - [`write_atomic`]: a temporary sibling, written, fsynced and renamed over the target; on
//!   error the target is untouched and the temporary file removed, so a reader never sees
//!   half a file.
//!
//! std only and without dependencies, so that a `no_std` crate can take it behind its `std`
//! feature without pulling anything else in.

use std::io::{Read as _, Write as _};
use std::path::Path;

/// Why [`read_bounded`] refused a file.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum ReadError {
    /// The file system's error, as text.
    Io(String),
    /// Not a regular file (a directory, a device, a FIFO …).
    NotRegular,
    /// Larger than the bound (bytes).
    TooLarge(u64),
    NotUtf8,
}

impl std::fmt::Display for ReadError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            ReadError::Io(e) => f.write_str(e),
            ReadError::NotRegular => f.write_str("not a regular file"),
            ReadError::TooLarge(max) => write!(f, "larger than {max} bytes"),
            ReadError::NotUtf8 => f.write_str("not UTF-8 text"),
        }
    }
}

impl std::error::Error for ReadError {}

/// The UTF-8 text of a regular file of at most `max` bytes, or why not.
pub fn read_bounded(path: &Path, max: u64) -> Result<String, ReadError> {
    let meta = std::fs::metadata(path).map_err(|e| ReadError::Io(e.to_string()))?;
    if !meta.is_file() {
        return Err(ReadError::NotRegular);
    }
    let mut bytes = Vec::new();
    std::fs::File::open(path)
        .and_then(|f| f.take(max + 1).read_to_end(&mut bytes))
        .map_err(|e| ReadError::Io(e.to_string()))?;
    if bytes.len() as u64 > max {
        return Err(ReadError::TooLarge(max));
    }
    String::from_utf8(bytes).map_err(|_| ReadError::NotUtf8)
}

/// Writes `bytes` to `path` atomically (temporary sibling + fsync + rename); on error the
/// target is untouched and the temporary file removed.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    let dir = match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    };
    let name = path.file_name().ok_or_else(|| {
        std::io::Error::new(std::io::ErrorKind::InvalidInput, "path has no file name")
    })?;
    let temp = dir.join(format!(
        ".{}.tmp-{}",
        name.to_string_lossy(),
        std::process::id()
    ));
    let result = (|| {
        let mut file = std::fs::File::create(&temp)?;
        file.write_all(bytes)?;
        file.sync_all()?;
        std::fs::rename(&temp, path)
    })();
    if result.is_err() {
        let _ = std::fs::remove_file(&temp);
    }
    result
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_write_replaces_the_file_whole_and_a_failed_one_leaves_nothing() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("a.toml");
        write_atomic(&path, b"one").unwrap();
        write_atomic(&path, b"two").unwrap();
        assert_eq!(read_bounded(&path, 10).unwrap(), "two");
        let missing = dir.path().join("no/such/dir/a.toml");
        assert!(write_atomic(&missing, b"x").is_err());
        let left: Vec<_> = std::fs::read_dir(dir.path()).unwrap().collect();
        assert_eq!(left.len(), 1, "only a.toml: no temporary file left");
    }

    #[test]
    fn a_read_refuses_what_is_not_a_small_regular_text_file() {
        let dir = tempfile::tempdir().unwrap();
        assert_eq!(read_bounded(dir.path(), 10), Err(ReadError::NotRegular));
        let big = dir.path().join("big");
        std::fs::write(&big, [b'x'; 11]).unwrap();
        assert_eq!(read_bounded(&big, 10), Err(ReadError::TooLarge(10)));
        assert_eq!(read_bounded(&big, 11).unwrap().len(), 11);
        let binary = dir.path().join("bin");
        std::fs::write(&binary, [0xff, 0xfe]).unwrap();
        assert_eq!(read_bounded(&binary, 10), Err(ReadError::NotUtf8));
        #[cfg(unix)]
        assert_eq!(
            read_bounded(Path::new("/dev/zero"), 10),
            Err(ReadError::NotRegular)
        );
        assert!(matches!(
            read_bounded(&dir.path().join("none"), 10),
            Err(ReadError::Io(_))
        ));
    }
}
