//! Hostile material files: bombs, long chains, long names, silent mistakes, unhelpful errors.

use crate::hostile::{PLAIN, scratch, shadeloom, write};

fn compile(name: &str, text: &str, cap: bool) -> crate::hostile::Run {
    let dir = scratch(name);
    write(&dir, "m.ron", text);
    shadeloom(&dir, &["compile", "m.ron", "-o", "out.wgsl"], cap)
}

/// Subgraphs that instance each other `width` times per level, `depth` levels.
fn bomb(width: usize, depth: usize) -> String {
    let mut subs = vec![
        r#""s0": (nodes: { "x": (kind: "math", options: { "op": "add", "type": "f32" }, inputs: { "a": 1.0, "b": 2.0 }) }, outputs: { "out": "x" })"#
            .to_string(),
    ];
    for d in 1..=depth {
        let nodes: Vec<String> = (0..width)
            .map(|k| format!(r#""i{k}": (kind: "s{}")"#, d - 1))
            .collect();
        subs.push(format!(
            r#""s{d}": (nodes: {{ {} }}, outputs: {{ "out": "i0" }})"#,
            nodes.join(", ")
        ));
    }
    format!(
        "Material(name: \"bomb\", subgraphs: {{\n{}\n}}, nodes: {{ \"top\": (kind: \"s{depth}\") }}, outputs: {{ \"color\": \"top\" }})",
        subs.join(",\n")
    )
}

#[test]
fn subgraph_expansion_bombs_stop_at_the_node_limit_with_a_location() {
    // 4 instances per level, 16 levels: 4^15 nodes if expanded.
    let run = compile("bomb4", &bomb(4, 15), true);
    run.fails_with(&[
        "m.ron:",
        "max_nodes",
        "--max-nodes",
        "after subgraph expansion",
    ]);
    // 2^15 = 32,768 nodes: within the limit, so it compiles (each subgraph is built once).
    compile("bomb2", &bomb(2, 15), true).succeeds();
}

#[test]
fn recursive_and_too_deep_subgraphs_are_located() {
    let text = r#"Material(
    name: "r",
    subgraphs: {
        "a": (nodes: { "x": (kind: "b") }, outputs: { "out": "x" }),
        "b": (nodes: { "y": (kind: "a") }, outputs: { "out": "y" }),
    },
    nodes: { "top": (kind: "a") },
    outputs: { "color": "top" },
)"#;
    compile("recursive", text, false).fails_with(&["m.ron:4:9", "uses itself (a -> b -> a)"]);
    compile("deep", &bomb(1, 20), false)
        .fails_with(&["max_subgraph_depth", "--max-subgraph-depth"]);
}

#[test]
fn a_long_chain_compiles() {
    // Linear in load, link and emit; naga's WGSL front end is quadratic in one function's
    // length (see the README's Limits), so the chain here is 20,000 nodes.
    let mut text = String::from(
        "Material(name: \"chain\", uniforms: { \"u\": (type: \"f32\", default: 1.0) }, nodes: {\n",
    );
    let mut prev = "u".to_string();
    for i in 0..20_000 {
        text.push_str(&format!(
            "\"n{i}\": (kind: \"math\", options: {{ \"op\": \"add\", \"type\": \"f32\" }}, inputs: {{ \"a\": \"{prev}\", \"b\": 0.5 }}),\n"
        ));
        prev = format!("n{i}");
    }
    text.push_str(&format!("}}, outputs: {{ \"color\": \"{prev}\" }})"));
    compile("chain", &text, true).succeeds();
}

#[test]
fn huge_names_hit_the_identifier_limit_and_did_you_mean_stays_bounded() {
    let long = "a".repeat(300_000);
    let text = format!(
        "Material(name: \"x\", nodes: {{ \"{long}\": (kind: \"math\") }}, outputs: {{ \"color\": \"b{long}\" }})"
    );
    compile("longid", &text, true).fails_with(&["m.ron:1:30", "max_identifier_len", "300000"]);
    // A long reference (a value, not a name) gets no suggestion, quickly.
    let text = format!(
        "Material(name: \"x\", uniforms: {{ \"u\": (type: \"f32\") }}, outputs: {{ \"color\": \"b{long}\" }})"
    );
    let run = compile("longref", &text, true);
    run.fails_with(&["m.ron:1:", "which is not declared"]);
    assert!(
        !run.stderr.contains("did you mean"),
        "{}",
        &run.stderr[..200]
    );
}

#[test]
fn misspelt_fields_and_sections_are_errors_with_suggestions() {
    let text = r#"Material(
    name: "typo",
    uniforms: { "u": (type: "vec3") },
    nodes: {
        "m": (kind: "math", optoins: { "op": "add" }),
    },
    outputs: { "color": "u" },
)"#;
    compile("field", text, false).fails_with(&[
        "m.ron:5:",
        "a node has no field `optoins` (did you mean `options`?)",
    ]);
    let text = PLAIN.replace("uniforms:", "uniformz:");
    compile("section", &text, false)
        .fails_with(&["m.ron:3:", "no field `uniformz` (did you mean `uniforms`?)"]);
}

#[test]
fn duplicate_keys_are_reported_where_they_repeat() {
    let text = r#"Material(
    name: "dup",
    uniforms: { "u": (type: "f32", default: 1.0) },
    nodes: {
        "m": (kind: "math", options: { "op": "add", "op": "multiply", "type": "f32" },
              inputs: { "a": "u", "a": 2.0, "b": 1.0 }),
    },
    outputs: { "color": "m", "color": "u" },
)"#;
    let run = compile("dup", text, false);
    // Three independent errors, all reported, in file order.
    run.fails_with(&[
        "m.ron:5:53: key `op` appears twice in the options of `m` (first at line 5)",
        "m.ron:6:35: key `a` appears twice in the inputs of `m` (first at line 6)",
        "m.ron:8:30: key `color` appears twice in the outputs (first at line 8)",
    ]);
}

#[test]
fn a_byte_order_mark_is_accepted_and_deep_nesting_is_a_limit() {
    compile("bom", &format!("\u{feff}{PLAIN}"), false).succeeds();
    let deep = format!(
        "Material(name: \"d\", uniforms: {{ \"u\": (type: \"f32\", default: {}1.0{}) }}, outputs: {{ \"color\": \"u\" }})",
        "[".repeat(100),
        "]".repeat(100)
    );
    // 100 nested lists are within the nesting limit (and ron's recursion limit follows it).
    compile("deep100", &deep, false).succeeds();
    let deeper = deep.replace("[", "[[").replace("]", "]]");
    compile("deep200", &deeper, true).fails_with(&["m.ron:1:", "max_nesting", "--max-nesting"]);
}

#[test]
fn whole_graph_errors_have_locations() {
    let cycle = r#"Material(
    name: "cycle",
    nodes: {
        "lit": (kind: "math", options: { "op": "add", "type": "f32" }, inputs: { "a": "lit", "b": 1.0 }),
    },
    outputs: { "color": "lit" },
)"#;
    compile("cycle", cycle, false).fails_with(&["m.ron:4:9", "cycle through nodes `lit` -> `lit`"]);
    let missing = PLAIN.replace("\"color\"", "\"colour\"");
    compile("nocolor", &missing, false)
        .fails_with(&["m.ron:4:5", "no `color` output (did you mean `colour`?)"]);
    let clash = r#"Material(
    name: "clash",
    subgraphs: { "s": (nodes: { "x": (kind: "math", options: { "op": "add", "type": "f32" }, inputs: { "a": 1.0, "b": 1.0 }) }, outputs: { "out": "x" }) },
    nodes: {
        "a": (kind: "s"),
        "a/x": (kind: "math", options: { "op": "add", "type": "f32" }, inputs: { "a": "a", "b": 1.0 }),
    },
    outputs: { "color": "a/x" },
)"#;
    compile("clash", clash, false).fails_with(&[
        "m.ron:",
        "`a/x` is used by two nodes after subgraph expansion",
    ]);
    let shadow = r#"Material(
    name: "shadow",
    subgraphs: { "math": (nodes: { "x": (kind: "swizzle") }, outputs: { "out": "x" }) },
    nodes: { "m": (kind: "math", options: { "op": "add", "type": "vec3" }, inputs: { "a": [1.0, 0.0, 0.0], "b": "u" }) },
    uniforms: { "u": (type: "vec3") },
    outputs: { "color": "m" },
)"#;
    let run = compile("shadow", shadow, false);
    run.fails_with(&[
        "m.ron:3:18",
        "subgraph `math`: has the name of a registered node kind",
    ]);
    // The node of kind `math` is the built-in one: no follow-on "has no input `a`".
    assert_eq!(run.stderr.matches("error:").count(), 1, "{}", run.stderr);
}

#[test]
fn serde_internals_never_reach_the_user() {
    let text = PLAIN.replace(
        "outputs: { \"color\": \"tint\" }",
        "outputs: { \"color\": true }",
    );
    let run = compile("untagged", &text, false);
    run.fails_with(&["m.ron:", "expected an input"]);
    assert!(!run.stderr.contains("untagged"), "{}", run.stderr);
}

#[test]
fn look_alike_names_are_escaped_and_builtins_get_suggestions() {
    let text = PLAIN.replace("\"color\": \"tint\"", "\"color\": \"t\u{0456}nt\"");
    compile("homoglyph", &text, false)
        .fails_with(&["refers to `t\\u{456}nt`, which is not declared (did you mean `tint`?)"]);
    let text = PLAIN.replace("\"color\": \"tint\"", "\"color\": \"@normall\"");
    compile("builtin", &text, false).fails_with(&[
        "unknown builtin `@normall` (did you mean `@normal`?)",
        "builtins: @position",
    ]);
}

#[test]
fn a_misspelt_output_port_is_located_at_the_reference() {
    let text = PLAIN.replace("\"color\": \"tint\"", "\"color\": (\"tint\", \"valeu\")");
    compile("port", &text, false).fails_with(&[
        "m.ron:4:16",
        "reads output `valeu` of node `tint`, which has no such output (did you mean `value`?)",
    ]);
}

#[test]
fn independent_errors_are_all_reported() {
    let text = r#"Material(
    name: "many",
    nodes: {
        "a": (kind: "phnog"),
        "b": (kind: "math", options: { "op": "add", "type": "f32" }, inputs: { "a": "nowhere", "b": 1.0 }),
    },
    outputs: { "color": "b" },
)"#;
    compile("many", text, false).fails_with(&[
        "m.ron:4:15: unknown node kind `phnog` (did you mean `phong`?)",
        "m.ron:5:80: node `b` input `a` refers to `nowhere`",
    ]);
}

#[test]
fn invalid_utf8_is_located() {
    let dir = scratch("utf8");
    write(&dir, "m.ron", b"Material(\n  name: \"\xff\",\n)");
    shadeloom(&dir, &["compile", "m.ron", "-o", "o.wgsl"], false)
        .fails_with(&["m.ron:2:10", "not valid UTF-8"]);
}
