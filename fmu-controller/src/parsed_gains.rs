//! Gains files parsed once per process. A sweep instantiates the controller thousands of times
//! with the same file, and parsing its 26 kB of TOML was most of an instance's initialization
//! (docs/performance.md). The key is the file's whole text, so an edited file is parsed anew;
//! a file that fails is never kept, so its error is reported at every instantiation.

use std::sync::Mutex;

use ftc::Gains;
use ftc::gains::GainsError;

/// Distinct texts kept: a sweep uses one file, a study a handful.
const ENTRIES: usize = 4;

static PARSED: Mutex<Vec<(String, Gains)>> = Mutex::new(Vec::new());

/// [`Gains::from_toml_str`], answered from the process's earlier parses of the same text.
pub(crate) fn parse(text: &str) -> Result<Gains, GainsError> {
    // A panic while the lock was held cannot leave a half-written entry (entries are pushed
    // whole), so a poisoned lock is still a valid cache.
    let lock = || PARSED.lock().unwrap_or_else(|e| e.into_inner());
    if let Some((_, gains)) = lock().iter().find(|(t, _)| t == text) {
        return Ok(gains.clone());
    }
    let gains = Gains::from_toml_str(text)?;
    let mut cache = lock();
    if cache.len() == ENTRIES {
        cache.remove(0);
    }
    cache.push((text.to_owned(), gains.clone()));
    Ok(gains)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_text_parses_to_what_the_parser_gives_and_errors_are_not_kept() {
        let text = ftc::gains::DEFAULT_GAINS_TOML;
        let first = parse(text).unwrap();
        assert_eq!(first, Gains::from_toml_str(text).unwrap());
        assert_eq!(parse(text).unwrap(), first);
        let edited = text.replace("format_version = 2", "format_version = 9");
        assert!(matches!(
            parse(&edited),
            Err(GainsError::Version { found: 9 })
        ));
        assert!(matches!(
            parse(&edited),
            Err(GainsError::Version { found: 9 })
        ));
        assert!(!PARSED.lock().unwrap().iter().any(|(t, _)| *t == edited));
    }

    #[test]
    fn the_compiled_in_gains_come_from_the_cache_as_the_bundled_ones() {
        // `ftc::gains::locate` parses the compiled-in text with the parser it is given.
        let (gains, _) = ftc::gains::locate(None, None, parse).unwrap();
        assert_eq!(gains, Gains::bundled());
        let text = ftc::gains::DEFAULT_GAINS_TOML;
        assert!(PARSED.lock().unwrap().iter().any(|(t, _)| t == text));
    }
}
