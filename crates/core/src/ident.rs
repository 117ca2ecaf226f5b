//! The safe alphabet of emitted identifiers. Nothing a user names (node ids, material names,
//! file paths) is ever written into WGSL as code; identifiers are built from node indices and
//! names declared in Rust by node implementations, checked here.

/// Whether `s` may be used as (part of) a WGSL identifier we emit: ASCII lower-case letters,
/// digits and single underscores, not starting with a digit or underscore.
pub fn is_safe_suffix(s: &str) -> bool {
    let bytes = s.as_bytes();
    // One pass (every emitted name is checked): the alphabet, and no `__`.
    let mut previous = b'_';
    !bytes.is_empty()
        && bytes[0].is_ascii_lowercase()
        && bytes.iter().all(|&b| {
            let ok =
                b.is_ascii_lowercase() || b.is_ascii_digit() || (b == b'_' && previous != b'_');
            previous = b;
            ok
        })
}

/// Maps any text onto the safe alphabet (used only for names declared by node code, as a
/// second line of defence; user text never reaches WGSL at all).
pub fn sanitize(s: &str) -> std::borrow::Cow<'_, str> {
    // Port names and most hints are already safe: no new string for them.
    if is_safe_suffix(s) && !s.ends_with('_') {
        return std::borrow::Cow::Borrowed(s);
    }
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        let c = c.to_ascii_lowercase();
        if c.is_ascii_lowercase() || c.is_ascii_digit() {
            out.push(c);
        } else if !out.ends_with('_') {
            out.push('_');
        }
    }
    let trimmed = out.trim_matches('_');
    if trimmed.is_empty() || trimmed.as_bytes()[0].is_ascii_digit() {
        format!("x{trimmed}").into()
    } else {
        trimmed.to_string().into()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sanitize_yields_safe_identifiers() {
        for s in [
            "x; } fn evil() {",
            "UV",
            "9lives",
            "__",
            "",
            "a__b",
            "naïve",
            "trailing_",
            "n12_out",
        ] {
            let id = sanitize(s);
            assert!(is_safe_suffix(&id), "{s:?} -> {id:?}");
            assert!(!id.ends_with('_'), "{s:?} -> {id:?}");
        }
        assert!(!is_safe_suffix("a b"));
        assert!(!is_safe_suffix("_a"));
        assert!(!is_safe_suffix("a__b"));
        assert!(!is_safe_suffix("n1__"));
        assert!(is_safe_suffix("n1_out_2"));
    }
}
