//! Nearest-name suggestions for unknown parameter names (plant files, `--set`, sweeps).

/// Levenshtein distance over chars (names are short).
pub fn edit_distance(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    let mut row: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.chars().enumerate() {
        let mut diagonal = row[0];
        row[0] = i + 1;
        for (j, &cb) in b.iter().enumerate() {
            let above = row[j + 1];
            row[j + 1] = (above + 1)
                .min(row[j] + 1)
                .min(diagonal + usize::from(ca != cb));
            diagonal = above;
        }
    }
    row[b.len()]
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
