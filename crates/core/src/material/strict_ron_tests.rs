//! The strict reader against `ron` itself: what it accepts it reads as `ron` does, what `ron`
//! refuses it refuses, and the files the project ships stay on its fast path.

use super::from_str;
use crate::material::{MaterialFile, ron_options};
use std::path::{Path, PathBuf};

fn by_ron(text: &str) -> Result<MaterialFile, ron::error::SpannedError> {
    ron_options().from_str::<MaterialFile>(text)
}

/// The strict reader's answer for `text`, checked against `ron`'s: `Some` only with `ron`'s
/// value, never where `ron` refuses.
fn agreed(text: &str) -> Option<MaterialFile> {
    let strict = from_str::<MaterialFile>(text, 128);
    match (&strict, by_ron(text)) {
        (Some(ours), Ok(theirs)) => assert_eq!(ours, &theirs, "read differently: {text}"),
        (Some(_), Err(e)) => panic!("accepted what ron refuses ({e}): {text}"),
        (None, _) => {}
    }
    strict
}

fn ron_files(dir: &Path, out: &mut Vec<PathBuf>) {
    for entry in std::fs::read_dir(dir).into_iter().flatten().flatten() {
        let path = entry.path();
        if path.is_dir() {
            ron_files(&path, out);
        } else if path.extension().is_some_and(|e| e == "ron") {
            out.push(path);
        }
    }
}

#[test]
fn shipped_material_files_read_as_ron_reads_them() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let mut files = Vec::new();
    for dir in [
        "examples",
        "tests/in",
        "tests/hosts",
        "crates/shadeloom-bevy/tests",
    ] {
        ron_files(&root.join(dir), &mut files);
    }
    let (mut materials, mut fast, mut slow) = (0, 0, Vec::new());
    for path in &files {
        let text = std::fs::read_to_string(path).expect("a shipped file reads");
        let strict = agreed(&text);
        if by_ron(&text).is_ok() {
            materials += 1;
            if strict.is_some() {
                fast += 1;
            } else if let Some(name) = path.file_name() {
                slow.push(name.to_string_lossy().into_owned());
            }
        }
    }
    // Every material the project ships is plain but the two error cases that write `inf`
    // and `NaN`, which are `ron`'s spellings.
    assert!(materials >= 30, "found only {materials} material files");
    slow.sort();
    assert_eq!(slow, ["non_finite_constant.ron", "non_finite_param.ron"]);
    assert_eq!(fast + 2, materials);
}

#[test]
fn the_subset_reads_as_ron_does() {
    let plain = [
        r#"Material(name: "a", outputs: {"color": "n"})"#,
        r#"(name: "a", outputs: {"color": "n",},)"#,
        "Material (\n  // a comment\n  name: \"a\", // after\n  outputs: { \"color\": [1, -2, 0.5, 1e3, -2.5E-2, .5, 3.] },\n)\n",
        r#"Material(name: "ü ✓", nodes: {"n": (kind: "math", options: {"op": "add", "on": true, "k": -3, "f": 0.25}, params: {"p": [[1, 0], [0, 1]]}, inputs: {"a": ("m", "out"), "b": 2})}, outputs: {"color": "n"})"#,
        r#"Material(name: "a", uniforms: {"t": (type: "vec3", default: [0.9, 0.9, 0.9])}, textures: {"x": (source: "@checker", color_space: "srgb")}, outputs: {"color": "x"})"#,
        r#"Material(name: "a", subgraphs: {"s": (nodes: {}, inputs: {"i": [("n", "a"), ("m", "b")]}, outputs: {"o": "n"})}, outputs: {"color": 1})"#,
        r#"Material(name: "a", outputs: {"color": 123456789012345})"#,
        "Material(name: \"a\", outputs: {\"color\": \"n\"}) // no line break at the end",
    ];
    for text in plain {
        assert!(agreed(text).is_some(), "left the fast path: {text}");
    }
}

#[test]
fn what_ron_refuses_the_subset_refuses() {
    // Each is refused by `ron` (checked by `agreed`) and must not be read here.
    let refused = [
        r#"Materia(name: "a", outputs: {"color": "n"})"#,
        r#"Material(name: "a" outputs: {"color": "n"})"#,
        r#"Material(name: "a", outputs: {"color": "n"}) x"#,
        r#"Material(name: "a", outputs: {"color": "n"},, )"#,
        r#"Material(name: "a", outputs: {"color": [1 2]})"#,
        r#"Material(name: "a", outputs: {"color": [1,,2]})"#,
        r#"Material(name: "a", outputs: {"color": "n"}, extra: 1)"#,
        r#"Material(name: "a")"#,
        r#"Material(name: 1, outputs: {})"#,
        r#"Material(name: "a", outputs: {"color": 1.2.3})"#,
        r#"Material(name: "a", outputs: {"color": 1f})"#,
        r#"Material(name: "a", outputs: {"color": -})"#,
        r#"Material(name: "a", outputs: {"color": "unclosed})"#,
        r#"Material(name: "a", outputs: {"color": true})"#,
        r#"Material(name: "a", outputs: {"color": ("n", "p", "q")})"#,
    ];
    for text in refused {
        assert!(by_ron(text).is_err(), "ron accepts: {text}");
        assert!(agreed(text).is_none(), "accepted: {text}");
    }
}

#[test]
fn what_lies_outside_the_subset_is_left_to_ron() {
    // Valid RON that this reader does not read: `ron` must, with the value it always gave.
    let outside = [
        "Material(name: \"a\\\"b\", outputs: {\"color\": \"n\"})",
        r##"Material(name: r#"a"#, outputs: {"color": "n"})"##,
        r#"Material(/* block */ name: "a", outputs: {"color": "n"})"#,
        r#"Material(name: "a", uniforms: {"t": (type: "f32", default: Some(1))}, outputs: {"color": "n"})"#,
        r#"Material(name: "a", outputs: {"color": 0x10})"#,
        r#"Material(name: "a", outputs: {"color": 1_000})"#,
        r#"Material(name: "a", outputs: {"color": 1.5f32})"#,
        r#"Material(name: "a", outputs: {"color": 12345678901234567})"#,
        "#![enable(implicit_some)]\nMaterial(name: \"a\", outputs: {\"color\": \"n\"})",
        "Material(name: \"a\",\u{2028}outputs: {\"color\": \"n\"})",
    ];
    for text in outside {
        assert!(by_ron(text).is_ok(), "ron refuses: {text}");
        assert!(agreed(text).is_none(), "read here: {text}");
    }
}

#[test]
fn nesting_past_the_bound_is_left_to_ron() {
    let deep = format!(
        "Material(name: \"a\", outputs: {{\"color\": {}1{}}})",
        "[".repeat(40),
        "]".repeat(40)
    );
    assert!(from_str::<MaterialFile>(&deep, 16).is_none());
    assert!(from_str::<MaterialFile>(&deep, 64).is_some());
}

#[test]
fn empty_and_spaced_brackets_read_as_ron_reads_them() {
    // Whichever way each goes, `agreed` checks it goes `ron`'s way.
    for value in [
        "( )",
        "()",
        "[ ]",
        "{ }",
        "( \"n\" , \"p\" , )",
        "[ [ ] ]",
        "(1)",
        "(1, 2)",
    ] {
        agreed(&format!(
            "Material(name: \"a\", outputs: {{\"color\": {value}}})"
        ));
    }
}
