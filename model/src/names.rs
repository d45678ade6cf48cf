//! Nearest-name suggestions for unknown parameter names (plant files, `--set`, sweeps).

/// Levenshtein distance over chars (`strsim`'s).
pub fn edit_distance(a: &str, b: &str) -> usize {
    strsim::levenshtein(a, b)
}

/// The known name closest to `name` (case-insensitive edit distance; ties go to the first).
pub fn nearest<'a>(name: &str, known: &[&'a str]) -> Option<&'a str> {
    let lower = name.to_lowercase();
    known
        .iter()
        .min_by_key(|k| edit_distance(&lower, &k.to_lowercase()))
        .copied()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn edit_distance_is_levenshtein() {
        assert_eq!(edit_distance("kitten", "sitting"), 3);
        assert_eq!(edit_distance("", "abc"), 3);
        assert_eq!(edit_distance("Omega[1]", "Omega[1]"), 0);
    }

    #[test]
    fn nearest_ignores_case_and_prefers_small_edits() {
        let known = ["m", "Ixx", "Iyy", "Omega_max"];
        assert_eq!(nearest("ixx", &known), Some("Ixx"));
        assert_eq!(nearest("omega_mx", &known), Some("Omega_max"));
        assert_eq!(nearest("x", &[]), None);
    }
}
