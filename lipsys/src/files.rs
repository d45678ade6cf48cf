//! Reading and writing the system and gains files: `safe_files`'s bounded read of a regular
//! file (the path may come from an FMU parameter: `/dev/zero` or a FIFO must not hang the host,
//! as for the octorotor's gains, docs/reliability.md F6) and its atomic write (temporary
//! sibling, fsync, rename: a reader never sees half a file) — one implementation with `ftc`'s.

use std::path::Path;

pub use safe_files::write_atomic;

/// The UTF-8 text of a regular file of at most `max` bytes, or why not (as text).
pub fn read_bounded(path: &Path, max: u64) -> Result<String, String> {
    safe_files::read_bounded(path, max).map_err(|e| e.to_string())
}
