//! One pass over an OBJ file's text before `tobj` reads it: the size limits (line length,
//! vertex and triangle counts, counted before anything is allocated for them) and the
//! mistakes `tobj` reports without a line (a malformed `v` / `vt` / `vn`, a face corner that is
//! not `v`, `v/vt`, `v//vn` or `v/vt/vn`, an index 0 or outside the file, faces of one object
//! with and without normals). Every finding names its 1-based line.

use shadeloom_core::Limits;
use shadeloom_core::limits::Limit;

/// What the scan found wrong, with the line it is on.
#[derive(Debug)]
pub(crate) enum ScanError {
    Limit {
        line: usize,
        error: shadeloom_core::LimitError,
    },
    Syntax {
        line: usize,
        message: String,
    },
}

/// The three index spaces a face corner refers to.
#[derive(Clone, Copy)]
enum Space {
    Position,
    Texcoord,
    Normal,
}

impl Space {
    fn word(self) -> &'static str {
        match self {
            Space::Position => "vertex",
            Space::Texcoord => "texture coordinate",
            Space::Normal => "normal",
        }
    }

    fn plural(self) -> &'static str {
        match self {
            Space::Position => "vertices",
            Space::Texcoord => "texture coordinates",
            Space::Normal => "normals",
        }
    }
}

/// Per index space: how many are defined, and the largest absolute reference with its line
/// (OBJ lets a face refer to a vertex defined further down, as `tobj` does, so absolute
/// references are checked against the final count).
#[derive(Default, Clone, Copy)]
struct Counts {
    defined: usize,
    largest: Option<(usize, usize)>,
}

pub(crate) fn scan(bytes: &[u8], limits: &Limits) -> Result<(), ScanError> {
    let over = |line: usize, which: Limit, what: &str, found: usize| {
        limits
            .check(which, what, found as u64)
            .map_err(|error| ScanError::Limit { line, error })
    };
    let syntax = |line: usize, message: String| Err(ScanError::Syntax { line, message });
    let mut counts = [Counts::default(); 3];
    let mut triangles = 0usize;
    // Within one object (`o` / `g`), faces carry normals all or none: `tobj` would otherwise
    // return fewer normals than positions. The first face of the object sets the rule.
    let mut object_normals: Option<(bool, usize)> = None;
    for (i, raw) in bytes.split(|&b| b == b'\n').enumerate() {
        let line = i + 1;
        over(
            line,
            Limit::LineBytes,
            "the length of a line in bytes",
            raw.len(),
        )?;
        let text = String::from_utf8_lossy(raw);
        let mut words = text.split_whitespace();
        let Some(keyword) = words.next() else {
            continue;
        };
        let rest: Vec<&str> = words.collect();
        let numbers = |need: usize, what: &str| -> Result<(), ScanError> {
            let parsed = rest.iter().take(need).filter(|w| w.parse::<f32>().is_ok());
            if rest.len() < need || parsed.count() < need {
                return syntax(
                    line,
                    format!(
                        "`{keyword}` needs {need} numbers ({what}), found `{}`",
                        rest.join(" ")
                    ),
                );
            }
            Ok(())
        };
        match keyword {
            "v" => {
                numbers(3, "x y z")?;
                counts[Space::Position as usize].defined += 1;
                let vertices = counts[Space::Position as usize].defined;
                over(line, Limit::Vertices, "the number of vertices", vertices)?;
            }
            "vt" => {
                numbers(2, "u v")?;
                counts[Space::Texcoord as usize].defined += 1;
            }
            "vn" => {
                numbers(3, "x y z")?;
                counts[Space::Normal as usize].defined += 1;
            }
            "o" | "g" => object_normals = None,
            "f" => {
                if rest.len() < 3 {
                    return syntax(
                        line,
                        format!("a face needs at least 3 corners, found {}", rest.len()),
                    );
                }
                // A polygon of k corners becomes k - 2 triangles, each with 3 new vertices
                // in the worst case (tobj gives every distinct corner its own vertex).
                triangles += rest.len() - 2;
                over(line, Limit::Triangles, "the number of triangles", triangles)?;
                over(
                    line,
                    Limit::Vertices,
                    "the number of face corners",
                    3 * triangles,
                )?;
                let mut with_normal = None;
                for corner in &rest {
                    let has_normal = check_corner(corner, line, &mut counts)?;
                    match with_normal {
                        None => with_normal = Some(has_normal),
                        Some(previous) if previous != has_normal => {
                            return syntax(
                                line,
                                "some corners of this face have a normal index and some do not"
                                    .into(),
                            );
                        }
                        Some(_) => {}
                    }
                }
                let has_normal = with_normal.unwrap_or(false);
                match object_normals {
                    None => object_normals = Some((has_normal, line)),
                    Some((first, first_line)) if first != has_normal => {
                        let (this, that) = if has_normal {
                            ("has", "has none")
                        } else {
                            ("has no", "has")
                        };
                        return syntax(
                            line,
                            format!(
                                "this face {this} normals but the face on line {first_line} of \
                                 the same object {that}; give every face of an object normals \
                                 or none"
                            ),
                        );
                    }
                    Some(_) => {}
                }
            }
            _ => {}
        }
    }
    for space in [Space::Position, Space::Texcoord, Space::Normal] {
        let c = counts[space as usize];
        if let Some((index, line)) = c.largest
            && index > c.defined
        {
            return syntax(
                line,
                format!(
                    "refers to {} {index}, but the file defines {}",
                    space.word(),
                    c.defined
                ),
            );
        }
    }
    Ok(())
}

/// Checks one face corner; returns whether it has a normal index.
fn check_corner(corner: &str, line: usize, counts: &mut [Counts; 3]) -> Result<bool, ScanError> {
    let parts: Vec<&str> = corner.split('/').collect();
    let bad = |why: &str| {
        Err(ScanError::Syntax {
            line,
            message: format!("face corner `{corner}` {why}"),
        })
    };
    if parts.len() > 3 || parts[0].is_empty() {
        return bad("is not `v`, `v/vt`, `v//vn` or `v/vt/vn`");
    }
    let spaces = [Space::Position, Space::Texcoord, Space::Normal];
    for (part, space) in parts.iter().zip(spaces) {
        if part.is_empty() {
            continue;
        }
        let Ok(index) = part.parse::<i64>() else {
            return bad(&format!(
                "has `{part}` where a {} index belongs",
                space.word()
            ));
        };
        let c = &mut counts[space as usize];
        if index == 0 {
            return bad("uses index 0 (OBJ counts from 1; negative indices count back)");
        }
        if index < 0 {
            // Relative: counts back from the last one defined so far.
            if index.unsigned_abs() as usize > c.defined {
                return bad(&format!(
                    "counts back {} {}, but only {} are defined above it",
                    -index,
                    space.plural(),
                    c.defined
                ));
            }
        } else {
            let index = usize::try_from(index).unwrap_or(usize::MAX);
            if c.largest.is_none_or(|(largest, _)| index > largest) {
                c.largest = Some((index, line));
            }
        }
    }
    Ok(parts.get(2).is_some_and(|p| !p.is_empty()))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn error(text: &str) -> (usize, String) {
        match scan(text.as_bytes(), &Limits::default()) {
            Err(ScanError::Syntax { line, message }) => (line, message),
            Err(ScanError::Limit { line, error }) => (line, error.to_string()),
            Ok(()) => panic!("accepted:\n{text}"),
        }
    }

    const TRIANGLE: &str = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";

    #[test]
    fn each_mistake_is_found_on_its_line() {
        let (line, m) = error("v 0 0 0\nv 1 zero 0\n");
        assert_eq!(line, 2, "{m}");
        assert!(m.contains("`v` needs 3 numbers"), "{m}");
        let (line, m) = error(&format!("{TRIANGLE}vn 0 1\n"));
        assert_eq!((line, m.contains("`vn` needs 3 numbers")), (4, true), "{m}");
        let (line, m) = error(&format!("{TRIANGLE}\n# c\nf 1 2 9\n"));
        assert_eq!(line, 6, "{m}");
        assert!(
            m.contains("refers to vertex 9, but the file defines 3"),
            "{m}"
        );
        let (line, m) = error(&format!("{TRIANGLE}f 1 0 2\n"));
        assert_eq!((line, m.contains("index 0")), (4, true), "{m}");
        let (line, m) = error(&format!("{TRIANGLE}f -1 -2 -4\n"));
        assert_eq!(
            (line, m.contains("counts back 4 vertices")),
            (4, true),
            "{m}"
        );
        let (line, m) = error(&format!("{TRIANGLE}f 1 2 x\n"));
        assert_eq!(
            (line, m.contains("`x` where a vertex index")),
            (4, true),
            "{m}"
        );
        let (line, m) = error(&format!("{TRIANGLE}f 1 2\n"));
        assert_eq!((line, m.contains("at least 3 corners")), (4, true), "{m}");
        let (line, m) = error(&format!("{TRIANGLE}vn 0 0 1\nf 1//1 2//1 3\n"));
        assert_eq!((line, m.contains("some corners")), (5, true), "{m}");
        let (line, m) = error(&format!("{TRIANGLE}vn 0 0 1\nf 1//1 2//1 3//1\nf 1 2 3\n"));
        assert_eq!(line, 6, "{m}");
        assert!(m.contains("face on line 5 of the same object has"), "{m}");
        let (line, m) = error(&format!("{TRIANGLE}vt 0 0\nf 1/1 2/2 3/1\n"));
        assert_eq!(line, 5, "{m}");
        assert!(
            m.contains("texture coordinate 2, but the file defines 1"),
            "{m}"
        );
    }

    #[test]
    fn valid_files_pass_including_forward_and_relative_references() {
        let ok = |text: &str| scan(text.as_bytes(), &Limits::default()).expect(text);
        ok(&format!("{TRIANGLE}f 1 2 3\nf -3 -2 -1\n"));
        // A face before the vertices it names (tobj accepts it; so does the scan).
        ok("f 1 2 3\nv 0 0 0\nv 1 0 0\nv 0 1 0\n");
        // Objects may differ in whether they have normals.
        ok(&format!(
            "{TRIANGLE}vn 0 0 1\no a\nf 1//1 2//1 3//1\no b\nf 1 2 3\n"
        ));
        ok(&format!(
            "{TRIANGLE}vt 0 0\nvt 1 0\nvt 0 1\nf 1/1 2/2 3/3\n# end"
        ));
    }
}
