//! Renaming whole identifiers in C-family shader text (GLSL from naga's writer): the hosts
//! whose contract is the names (`webgl2`) replace exactly the identifiers naga reported or
//! documents, token by token, never substrings.

use std::collections::BTreeMap;

/// `text` with every identifier token found in `map` replaced by its value. Identifiers are
/// `[A-Za-z_][A-Za-z0-9_]*` not preceded by a digit or `.`: number literals (`1e10`) and
/// member accesses (`x.frame`) are left alone.
pub(crate) fn rename_identifiers(text: &str, map: &BTreeMap<String, String>) -> String {
    let bytes = text.as_bytes();
    let mut out = String::with_capacity(text.len());
    let mut i = 0;
    while i < bytes.len() {
        let c = bytes[i];
        let starts = c.is_ascii_alphabetic() || c == b'_';
        let after_member_or_digit =
            i > 0 && (bytes[i - 1] == b'.' || bytes[i - 1].is_ascii_digit());
        if starts && !after_member_or_digit {
            let start = i;
            while i < bytes.len() && (bytes[i].is_ascii_alphanumeric() || bytes[i] == b'_') {
                i += 1;
            }
            let word = &text[start..i];
            out.push_str(map.get(word).map_or(word, String::as_str));
        } else {
            // Skip a whole run of a literal or member name so its tail is not read as a token.
            let start = i;
            i += 1;
            if (c.is_ascii_digit() || c == b'.') && i < bytes.len() {
                while i < bytes.len() && (bytes[i].is_ascii_alphanumeric() || bytes[i] == b'_') {
                    i += 1;
                }
            }
            out.push_str(&text[start..i]);
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::rename_identifiers;

    #[test]
    fn only_whole_identifiers_are_renamed() {
        let map = [("_a", "frame"), ("x", "y")]
            .into_iter()
            .map(|(a, b)| (a.to_string(), b.to_string()))
            .collect();
        assert_eq!(
            rename_identifiers("_a _ab x.x 1e5x x(_a.x) _a;", &map),
            "frame _ab y.x 1e5x y(frame.x) frame;"
        );
    }
}
