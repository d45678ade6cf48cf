//! `file:` URIs (RFC 8089) as local paths: the `fmuResourceLocation` a master passes, and
//! path-valued parameters such as the controller's `gains_file`.
//!
//! Masters spell the same folder differently, and the spelling depends on the host: fmpy passes
//! `file:///C:/Users/me/AppData/Local/Temp/tmpab12/resources` on Windows and
//! `file:///tmp/tmpab12/resources` on Linux; older tools pass `file:/C:/dir` or even
//! `file://C:/dir`; a UNC share is `file://server/share/dir`; anything outside unreserved ASCII
//! (spaces, `é`, `ü`) is percent-encoded UTF-8. The decoding itself is host-independent and is
//! written once here for both path conventions ([`PathStyle`]), so the Windows rules are unit
//! tested on Linux too; [`file_uri_to_path`] applies the host's.

use std::path::PathBuf;

/// Which operating system's path convention a decoded URI is turned into.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PathStyle {
    /// `/dir/file`; only an empty host or `localhost` is local.
    Posix,
    /// `C:\dir\file`, and `\\server\share\file` for a URI with a host.
    Windows,
}

impl PathStyle {
    /// The convention of the platform this binary was built for.
    pub const HOST: PathStyle = if cfg!(windows) {
        PathStyle::Windows
    } else {
        PathStyle::Posix
    };
}

/// `file:` URI → path of this host (percent-decoded); other schemes, foreign hosts on a POSIX
/// host, malformed escapes and empty paths → `None`.
pub fn file_uri_to_path(uri: &str) -> Option<PathBuf> {
    file_uri_to_path_text(uri, PathStyle::HOST).map(PathBuf::from)
}

/// A path-valued parameter: a `file:` URI (decoded as [`file_uri_to_path`] does) or else a
/// path as the user wrote it (`C:\dir\gains.toml` and `C:/dir/gains.toml` are both Windows
/// paths as they stand). `None` only for a `file:` URI that does not name a local file.
pub fn path_or_file_uri(text: &str) -> Option<PathBuf> {
    if has_file_scheme(text) {
        file_uri_to_path(text)
    } else {
        Some(PathBuf::from(text))
    }
}

/// Whether `text` starts with the `file:` scheme (schemes are case-insensitive, RFC 3986 §3.1).
pub fn has_file_scheme(text: &str) -> bool {
    text.get(..5)
        .is_some_and(|s| s.eq_ignore_ascii_case("file:"))
}

/// The decoding of [`file_uri_to_path`] for a given path convention, as text.
pub fn file_uri_to_path_text(uri: &str, style: PathStyle) -> Option<String> {
    if !has_file_scheme(uri) {
        return None;
    }
    let rest = &uri[5..];
    let (host, path) = match rest.strip_prefix("//") {
        Some(authority_and_path) => {
            let slash = authority_and_path.find('/')?;
            authority_and_path.split_at(slash)
        }
        None => ("", rest),
    };
    let host = percent_decode(host)?;
    let path = percent_decode(path)?;
    if path.is_empty() {
        return None;
    }
    let local = host.is_empty() || host.eq_ignore_ascii_case("localhost");
    match style {
        PathStyle::Posix => local.then_some(path),
        PathStyle::Windows => Some(windows_path(&host, local, &path)),
    }
}

/// `/C:/dir` → `C:\dir`; `file://C:/dir` (a drive written as the host) → `C:\dir`;
/// a real host → the UNC path `\\host\share\dir`.
fn windows_path(host: &str, local: bool, path: &str) -> String {
    let joined = if is_drive(host) {
        format!("{host}{path}")
    } else if !local {
        format!("//{host}{path}")
    } else {
        match path.strip_prefix('/') {
            Some(after) if is_drive_prefix(after) => after.to_string(),
            _ => path.to_string(),
        }
    };
    // The legacy `C|` spelling of a drive (RFC 8089 appendix E.2.2).
    let joined = match joined.as_bytes() {
        [letter, b'|', ..] if letter.is_ascii_alphabetic() => {
            format!("{}:{}", *letter as char, &joined[2..])
        }
        _ => joined,
    };
    joined.replace('/', "\\")
}

/// `C:` or `c|`.
fn is_drive(text: &str) -> bool {
    matches!(text.as_bytes(), [letter, b':' | b'|'] if letter.is_ascii_alphabetic())
}

/// `C:`, `C:/…`, `C|/…`.
fn is_drive_prefix(text: &str) -> bool {
    match text.as_bytes() {
        [letter, b':' | b'|'] => letter.is_ascii_alphabetic(),
        [letter, b':' | b'|', b'/', ..] => letter.is_ascii_alphabetic(),
        _ => false,
    }
}

/// `%XX` escapes to bytes; the result must be UTF-8 without NUL (a NUL cannot be in a path).
fn percent_decode(text: &str) -> Option<String> {
    let bytes = text.as_bytes();
    let mut out = Vec::with_capacity(bytes.len());
    let mut i = 0;
    while i < bytes.len() {
        if bytes[i] == b'%' {
            let hex = std::str::from_utf8(bytes.get(i + 1..i + 3)?).ok()?;
            out.push(u8::from_str_radix(hex, 16).ok()?);
            i += 3;
        } else {
            out.push(bytes[i]);
            i += 1;
        }
    }
    if out.contains(&0) {
        return None;
    }
    String::from_utf8(out).ok()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn posix(uri: &str) -> Option<String> {
        file_uri_to_path_text(uri, PathStyle::Posix)
    }
    fn windows(uri: &str) -> Option<String> {
        file_uri_to_path_text(uri, PathStyle::Windows)
    }

    #[test]
    fn posix_uris_decode_to_absolute_paths() {
        assert_eq!(posix("file:///a/b%20c/").as_deref(), Some("/a/b c/"));
        assert_eq!(posix("file:/tmp/x").as_deref(), Some("/tmp/x"));
        assert_eq!(posix("file://localhost/tmp").as_deref(), Some("/tmp"));
        assert_eq!(posix("FILE:///tmp").as_deref(), Some("/tmp"));
        assert_eq!(
            posix("file:///tmp/%C3%BCber%20gr%C3%B6%C3%9Fe").as_deref(),
            Some("/tmp/über größe")
        );
    }

    #[test]
    fn posix_refuses_foreign_hosts_other_schemes_and_bad_escapes() {
        assert_eq!(posix("file://server/share"), None);
        assert_eq!(posix("http://x/y"), None);
        assert_eq!(posix("file:///bad%zz"), None);
        assert_eq!(posix("file:///truncated%2"), None);
        assert_eq!(posix("file:///nul%00byte"), None);
        assert_eq!(posix("file:///not-utf8%FF"), None);
        assert_eq!(posix("file://"), None);
        assert_eq!(posix("file:"), None);
    }

    #[test]
    fn windows_drive_uris_in_every_spelling_masters_use() {
        let want = Some(r"C:\dir\gains.toml".to_string());
        assert_eq!(windows("file:///C:/dir/gains.toml"), want);
        assert_eq!(windows("file:/C:/dir/gains.toml"), want);
        assert_eq!(windows("file://C:/dir/gains.toml"), want);
        assert_eq!(windows("file://localhost/C:/dir/gains.toml"), want);
        assert_eq!(windows("file:///C|/dir/gains.toml"), want);
        assert_eq!(windows("file:///C%3A/dir/gains.toml"), want);
        assert_eq!(windows("file:C:/dir/gains.toml"), want);
    }

    #[test]
    fn windows_spaces_and_non_ascii_letters_are_decoded() {
        assert_eq!(
            windows(
                "file:///C:/Users/J%C3%BCrgen%20M%C3%BCller/AppData/Local/Temp/fmu%201/resources/"
            )
            .as_deref(),
            Some(r"C:\Users\Jürgen Müller\AppData\Local\Temp\fmu 1\resources\")
        );
        assert_eq!(
            windows("file:///Z:/tmp/%E6%B5%8B%E8%AF%95/").as_deref(),
            Some(r"Z:\tmp\测试\")
        );
    }

    #[test]
    fn windows_hosts_are_unc_shares() {
        assert_eq!(
            windows("file://server/share/dir/gains.toml").as_deref(),
            Some(r"\\server\share\dir\gains.toml")
        );
        assert_eq!(windows("http://server/share"), None);
    }

    #[test]
    fn parameters_are_paths_unless_they_are_file_uris() {
        assert_eq!(
            path_or_file_uri(r"C:\dir\gains.toml"),
            Some(PathBuf::from(r"C:\dir\gains.toml"))
        );
        assert_eq!(
            path_or_file_uri("C:/dir/gains.toml"),
            Some(PathBuf::from("C:/dir/gains.toml"))
        );
        assert_eq!(
            path_or_file_uri("relative/gains.toml"),
            Some(PathBuf::from("relative/gains.toml"))
        );
        assert_eq!(
            path_or_file_uri("file://server/x"),
            file_uri_to_path("file://server/x")
        );
    }

    /// The host's own convention, so this runs differently (and both ways are checked) on the
    /// Linux build and on the Windows build under Wine.
    #[test]
    fn the_host_convention_is_the_platform_s() {
        if cfg!(windows) {
            assert_eq!(
                file_uri_to_path("file:///C:/a%20b/c"),
                Some(PathBuf::from(r"C:\a b\c"))
            );
        } else {
            assert_eq!(
                file_uri_to_path("file:///a%20b/c"),
                Some(PathBuf::from("/a b/c"))
            );
        }
    }
}
