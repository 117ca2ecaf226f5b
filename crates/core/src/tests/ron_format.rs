use super::*;
use crate::material::{MaterialErrorKind, load_str, save_str};

const GOOD: &str = r#"// A material using a node kind defined outside core.
Material(
    name: "wave",
    uniforms: {
        "tint": (type: "vec3", default: [1.0, 0.5, 0.25]),
    },
    subgraphs: {
        "scaled": (
            nodes: {
                "mul": (kind: "math", options: { "op": "multiply", "type": "vec3" }),
            },
            inputs: { "x": [("mul", "a")], "s": [("mul", "b")] },
            outputs: { "y": "mul" },
        ),
    },
    nodes: {
        "wave": (kind: "test-wave", options: { "vertex": true }, params: { "frequency": 5.0 }),
        "tinted": (kind: "scaled", inputs: { "x": "tint", "s": "wave" }),
        "dead": (kind: "math", inputs: { "a": "@normal" }),
    },
    outputs: { "color": ("tinted", "y") },
)
"#;

#[test]
fn third_party_node_loads_from_ron_like_a_builtin() {
    let r = registry_with_wave();
    let g = load_str(GOOD, "wave.ron", &r).unwrap_or_else(|e| panic!("{e}"));
    let m = compile_ok(&g);
    // The wave runs in the vertex stage (`vertex: true`) through its helper.
    assert_eq!(inspect::vertex(&m).calls, ["sl_test_wave"]);
    assert_eq!(
        m.reflection.uniform("wave.frequency").unwrap().default.0,
        [5.0]
    );
    assert_eq!(
        m.reflection.uniform("tint.value").unwrap().default.0,
        [1.0, 0.5, 0.25]
    );
    // Locations recorded for nodes: the `wave` entry is on line 17.
    let wave = g.find("wave").unwrap();
    assert_eq!(
        g.node(wave).location.as_ref().map(|l| (l.line, l.column)),
        Some((17, 9))
    );
}

#[test]
fn load_save_load_round_trips() {
    let r = registry_with_wave();
    let g1 = load_str(GOOD, "wave.ron", &r).unwrap();
    let text1 = save_str(&g1);
    let g2 = load_str(&text1, "saved.ron", &r).unwrap_or_else(|e| panic!("{e}\n{text1}"));
    let text2 = save_str(&g2);
    assert_eq!(text1, text2);
    assert_eq!(compile_ok(&g1).wgsl, compile_ok(&g2).wgsl);
}

fn load_err(text: &str) -> crate::material::MaterialError {
    load_str(text, "bad.ron", &registry_with_wave())
        .err()
        .unwrap_or_else(|| panic!("loaded: {text}"))
}

#[test]
fn syntax_error_has_line_and_column() {
    let e = load_err(
        "Material(\n    name: \"x\",\n    nodes: { \"a\": (kind: \"math\" },\n    outputs: {},\n)",
    );
    assert!(matches!(e.kind, MaterialErrorKind::Syntax(_)));
    assert_eq!(e.location.line, 3, "{e}");
    assert!(e.to_string().starts_with("bad.ron:3:"), "{e}");
}

#[test]
fn unknown_kind_suggests_the_nearest() {
    let e = load_err(
        "Material(name: \"x\",\n nodes: {\n  \"a\": (kind: \"test-wav\"),\n },\n outputs: { \"color\": \"a\" })",
    );
    assert!(
        matches!(&e.kind, MaterialErrorKind::UnknownKind { suggestion: Some(s), .. } if s == "test-wave"),
        "{e}"
    );
    assert_eq!((e.location.line, e.location.column), (3, 9), "{e}");
}

#[test]
fn unknown_port_param_and_dangling_reference() {
    let e = load_err(
        "Material(name: \"x\", nodes: {\n \"a\": (kind: \"math\", inputs: { \"aa\": \"@normal\" }),\n}, outputs: { \"color\": \"a\" })",
    );
    assert!(
        matches!(&e.kind, MaterialErrorKind::Graph(GraphError::UnknownInput { suggestion: Some(s), .. }) if s == "a"),
        "{e}"
    );
    assert_eq!((e.location.line, e.location.column), (2, 32), "{e}");

    let e = load_err(
        "Material(name: \"x\", nodes: {\n \"w\": (kind: \"test-wave\", params: { \"freq\": 1.0 }),\n}, outputs: { \"color\": \"w\" })",
    );
    assert!(
        matches!(
            e.kind,
            MaterialErrorKind::Graph(GraphError::UnknownParam { .. })
        ),
        "{e}"
    );
    assert_eq!(e.location.line, 2);

    let e = load_err(
        "Material(name: \"x\", nodes: {\n \"wave\": (kind: \"test-wave\"),\n \"m\": (kind: \"math\", inputs: { \"a\": \"wav\" }),\n}, outputs: { \"color\": \"m\" })",
    );
    assert!(
        matches!(&e.kind, MaterialErrorKind::DanglingReference { suggestion: Some(s), .. } if s == "wave"),
        "{e}"
    );
    assert_eq!(e.location.line, 3);

    let e = load_err("Material(name: \"x\", nodes: {}, outputs: {\n \"color\": \"nothing\" })");
    assert!(
        matches!(e.kind, MaterialErrorKind::DanglingReference { .. }),
        "{e}"
    );
    assert_eq!(e.location.line, 2);

    let e = load_err(
        "Material(name: \"x\", nodes: { \"m\": (kind: \"math\", inputs: { \"a\": \"@nope\" }) }, outputs: { \"color\": \"m\" })",
    );
    assert!(
        matches!(e.kind, MaterialErrorKind::UnknownBuiltin { .. }),
        "{e}"
    );
}

#[test]
fn duplicate_ids_are_reported_with_both_lines() {
    let e = load_err(
        "Material(name: \"x\",\n uniforms: { \"a\": (type: \"f32\") },\n nodes: {\n  \"a\": (kind: \"math\"),\n },\n outputs: { \"color\": \"a\" })",
    );
    assert!(
        matches!(e.kind, MaterialErrorKind::DuplicateId { first_line: 2, .. }),
        "{e}"
    );
    assert_eq!(e.location.line, 4);
    let e = load_err(
        "Material(name: \"x\",\n nodes: {\n  \"a\": (kind: \"math\"),\n  \"a\": (kind: \"math\"),\n },\n outputs: { \"color\": \"a\" })",
    );
    assert!(
        matches!(e.kind, MaterialErrorKind::DuplicateId { first_line: 3, .. }),
        "{e}"
    );
    assert_eq!(e.location.line, 4);
}

#[test]
fn wrong_types_are_reported_at_the_node() {
    let text = "Material(name: \"x\",\n nodes: {\n  \"uv\": (kind: \"geometry\", options: { \"attribute\": \"uv0\" }),\n  \"m\": (kind: \"math\", options: { \"type\": \"vec3\" }, inputs: { \"a\": \"uv\" }),\n },\n outputs: { \"color\": \"m\" })";
    let g = load_str(text, "types.ron", &registry_with_wave()).unwrap();
    let err = compile(&g, &SceneInfo::default()).unwrap_err();
    let s = err.to_string();
    assert!(
        s.contains("types.ron:4:3") && s.contains("types.ron:3:3") && s.contains("vec2<f32>"),
        "{s}"
    );
}

#[test]
fn bad_options_and_constants_are_located() {
    let e = load_err(
        "Material(name: \"x\", nodes: {\n \"m\": (kind: \"math\", options: { \"op\": \"sum\" }),\n}, outputs: { \"color\": \"m\" })",
    );
    assert!(
        matches!(e.kind, MaterialErrorKind::BadOptions { .. }) && e.location.line == 2,
        "{e}"
    );
    let e = load_err(
        "Material(name: \"x\", nodes: {\n \"m\": (kind: \"math\", inputs: { \"a\": [1, 2, 3, 4, 5] }),\n}, outputs: { \"color\": \"m\" })",
    );
    assert!(
        matches!(e.kind, MaterialErrorKind::BadConstant { count: 5 }),
        "{e}"
    );
    let e = load_err(
        "Material(name: \"x\", nodes: { \"@m\": (kind: \"math\") }, outputs: { \"color\": \"@m\" })",
    );
    assert!(
        matches!(e.kind, MaterialErrorKind::ReservedId { .. }),
        "{e}"
    );
}

#[test]
fn garbage_never_panics() {
    let r = registry_with_wave();
    for text in [
        "",
        "(",
        "Material",
        "Material(name: 1)",
        "\u{0}\u{1}",
        "Material(name: \"x\", nodes: { \"a\": (kind: \"scaled\") }, outputs: {})",
        "Material(name: \"x\", subgraphs: { \"s\": (nodes: { \"i\": (kind: \"s\") }, outputs: {}) }, nodes: { \"a\": (kind: \"s\") }, outputs: { \"color\": \"a\" })",
    ] {
        let _ = load_str(text, "g.ron", &r);
    }
}

#[test]
fn a_subgraph_input_naming_an_unknown_port_is_located() {
    // The linker's input check, run by the loader where the subgraph exposes the port.
    let e = load_err(
        r#"Material(
    name: "s",
    subgraphs: { "s": (nodes: { "x": (kind: "math", options: { "op": "add", "type": "f32" }, inputs: { "b": 1.0 }) },
                       inputs: { "in": [("x", "q")] }, outputs: { "out": "x" }) },
    nodes: { "i": (kind: "s", inputs: { "in": 0.5 }) },
    outputs: { "color": "i" },
)"#,
    );
    assert!(
        matches!(&e.kind, MaterialErrorKind::Graph(GraphError::UnknownInput { port, kind, .. }) if port == "q" && kind == "math"),
        "{e}"
    );
    assert_eq!(e.location.line, 4, "{e}");
}

/// Files over the size at which `ron` and the position scanner run on two threads report what
/// a small file reports, at the same line and column: the errors are those of a small file
/// with a long comment of blank lines in front (so every position moves by the same lines).
#[test]
fn large_files_report_the_errors_of_small_ones_at_the_same_places() {
    let padding = format!("//{}\n", " ".repeat(300 * 1024));
    let cases = [
        // An unknown kind (found by the loader through the scanner's positions).
        "Material(name: \"x\",\n nodes: {\n  \"a\": (kind: \"test-wav\"),\n },\n outputs: { \"color\": \"a\" })",
        // A syntax error (found by `ron`).
        "Material(\n    name: \"x\",\n    nodes: { \"a\": (kind: \"math\" },\n    outputs: {},\n)",
        // Too deep (found by the depth check, which must win over `ron`'s own limit).
        &format!(
            "Material(name: \"x\", nodes: {{}}, outputs: {{ \"color\": {}1{} }})",
            "[".repeat(200),
            "]".repeat(200)
        ),
        // A duplicate key inside a node (the loader's checks).
        "Material(name: \"x\", nodes: {\n \"a\": (kind: \"math\", options: { \"op\": \"add\", \"op\": \"mul\" }),\n}, outputs: { \"color\": \"a\" })",
    ];
    for small in cases {
        let large = format!("{padding}{small}");
        assert!(large.len() > 256 * 1024);
        let (s, l) = (load_err(small), load_err(&large));
        assert_eq!(s.kind.to_string(), l.kind.to_string(), "{small}");
        assert_eq!(
            (s.location.line + 1, s.location.column),
            (l.location.line, l.location.column),
            "{small}: {s} / {l}"
        );
    }
    // And a large file without errors loads as the small one does.
    let ok = "Material(name: \"x\", nodes: {\n \"a\": (kind: \"math\", inputs: { \"a\": \"@normal\" }),\n}, outputs: { \"color\": \"a\" })";
    let (s, l) = (
        load_str(ok, "ok.ron", &registry_with_wave()).expect("small"),
        load_str(&format!("{padding}{ok}"), "ok.ron", &registry_with_wave()).expect("large"),
    );
    assert_eq!(compile_ok(&s).wgsl, compile_ok(&l).wgsl);
    let line = |g: &Graph| {
        g.node(g.find("a").expect("a"))
            .location
            .as_ref()
            .map(|p| p.line)
    };
    assert_eq!((line(&s), line(&l)), (Some(2), Some(3)));
}

/// A material with `environment: PATH` before its outputs (line 4).
fn with_environment(path: &str) -> String {
    format!(
        "Material(\n    name: \"env\",\n    nodes: {{ \"c\": (kind: \"math\", inputs: {{ \"a\": [1.0, 0.5, 0.25] }}) }},\n    environment: \"{path}\",\n    outputs: {{ \"color\": \"c\" }},\n)\n"
    )
}

#[test]
fn environment_is_read_located_and_saved() {
    let r = registry_with_wave();
    let g = load_str(&with_environment("sky/courtyard.hdr"), "env.ron", &r).unwrap();
    let env = g
        .environment
        .clone()
        .expect("the file names an environment");
    assert_eq!(env.path, "sky/courtyard.hdr");
    let at = env.location.unwrap();
    assert_eq!((at.file.as_str(), at.line, at.column), ("env.ron", 4, 5));
    // Saved and read back unchanged; a file without one saves without the field.
    let saved = save_str(&g);
    assert!(
        saved.contains("environment: \"sky/courtyard.hdr\""),
        "{saved}"
    );
    let again = load_str(&saved, "saved.ron", &r).unwrap();
    assert_eq!(again.environment.map(|e| e.path), Some(env.path));
    assert!(!save_str(&load_str(GOOD, "wave.ron", &r).unwrap()).contains("environment"));
    // An empty path is an error at its line.
    let e = load_err(&with_environment(" "));
    assert!(
        matches!(e.kind, MaterialErrorKind::BadEnvironment { .. }),
        "{e}"
    );
    assert_eq!(e.location.line, 4, "{e}");
}

#[test]
fn a_missing_environment_file_is_an_error_at_its_line() {
    let dir = std::env::temp_dir().join(format!("shadeloom-env-{}", std::process::id()));
    std::fs::create_dir_all(dir.join("sky")).unwrap();
    let material = dir.join("env.ron");
    let r = registry_with_wave();
    let limits = crate::Limits::default();
    std::fs::write(&material, with_environment("sky/missing.hdr")).unwrap();
    let e = crate::material::load_file_with(&material, &r, &limits)
        .expect_err("the image is missing")
        .first();
    assert!(
        matches!(&e.kind, MaterialErrorKind::BadEnvironment { path, .. } if path == "sky/missing.hdr"),
        "{e}"
    );
    assert_eq!((e.location.line, e.location.column), (4, 5), "{e}");
    assert!(e.to_string().contains("env.ron:4:5"), "{e}");
    // The control: the same file beside an existing image loads.
    std::fs::write(dir.join("sky/missing.hdr"), b"#?RADIANCE\n").unwrap();
    let g = crate::material::load_file_with(&material, &r, &limits).unwrap();
    assert!(g.environment.is_some());
    std::fs::remove_dir_all(&dir).unwrap();
}
