//! Did-you-mean: the nearest known name to a misspelt one.

/// ` (did you mean `x`?)` for a suggestion, nothing without one.
pub(crate) fn did_you_mean(s: &Option<String>) -> String {
    s.as_ref()
        .map(|s| format!(" (did you mean `{s}`?)"))
        .unwrap_or_default()
}

/// Names longer than this get no suggestion: typos are made in names people type, and the
/// edit distance costs the product of the two lengths.
const MAX_SUGGEST_CHARS: usize = 64;

/// The candidate nearest to `name` by edit distance, if it is near enough to be a typo.
/// Bounded work: candidates whose length differs by more than the allowed distance are skipped
/// without comparing, and names over [`MAX_SUGGEST_CHARS`] characters are not compared at all.
pub fn closest<'a>(name: &str, candidates: impl Iterator<Item = &'a str>) -> Option<&'a str> {
    let len = name.chars().count();
    if len > MAX_SUGGEST_CHARS {
        return None;
    }
    let limit = (len / 3).max(2);
    candidates
        .filter(|c| {
            let n = c.chars().count();
            n <= MAX_SUGGEST_CHARS && n.abs_diff(len) <= limit
        })
        .map(|c| (edit_distance(name, c), c))
        .filter(|(d, _)| *d <= limit)
        .min()
        .map(|(_, c)| c)
}

fn edit_distance(a: &str, b: &str) -> usize {
    let a: Vec<char> = a.chars().collect();
    let b: Vec<char> = b.chars().collect();
    let mut prev: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.iter().enumerate() {
        let mut row = vec![i + 1; b.len() + 1];
        for (j, cb) in b.iter().enumerate() {
            row[j + 1] = (prev[j] + usize::from(ca != cb))
                .min(prev[j + 1] + 1)
                .min(row[j] + 1);
        }
        prev = row;
    }
    prev[b.len()]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn suggests_near_names_only() {
        let names = ["perturb-normal", "parallax-offset", "phong"];
        assert_eq!(
            closest("perturb-norml", names.into_iter()),
            Some("perturb-normal")
        );
        assert_eq!(closest("phnog", names.into_iter()), Some("phong"));
        assert_eq!(closest("completely-else", names.into_iter()), None);
    }

    #[test]
    fn long_names_get_no_suggestion_and_cost_nothing() {
        let long_a = "a".repeat(300_000);
        let long_b = format!("{}b", "a".repeat(299_999));
        assert_eq!(closest(&long_a, [long_b.as_str()].into_iter()), None);
        // A short name is never compared with a long candidate.
        assert_eq!(
            closest("phong", [long_b.as_str(), "phong"].into_iter()),
            Some("phong")
        );
    }
}
