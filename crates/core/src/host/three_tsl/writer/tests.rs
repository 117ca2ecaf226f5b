//! The writer on small WGSL modules: evaluation order, typed errors, names.

use super::*;

fn write_wgsl(wgsl: &str) -> Result<String, Error> {
    write_with_varyings(wgsl, &[])
}

fn write_with_varyings(wgsl: &str, varyings: &[&str]) -> Result<String, Error> {
    let (module, info) = crate::back::walk::validated(wgsl);
    let options = Options {
        exports: [("f".to_string(), "color".to_string())].into(),
        varyings: varyings.iter().map(|v| v.to_string()).collect(),
    };
    Writer::new(&module, &info, &options)
        .write()
        .map(|w| w.text)
}

#[test]
fn locals_loops_and_loads_keep_nagas_evaluation_order() {
    let text = write_wgsl(LOOP).unwrap();
    // A load is a constant where naga evaluates it, so `before` is the value before the store.
    assert!(text.contains("const a = float(0).toVar();"), "{text}");
    assert!(text.contains("Loop(() => {"), "{text}");
    assert!(text.contains("Break();"), "{text}");
    assert!(text.contains("const before = a.toConst();"), "{text}");
    assert!(text.contains("\"color\": (...args)"), "{text}");
    // Deterministic: the same module gives the same text.
    assert_eq!(text, write_wgsl(LOOP).unwrap());
}

const LOOP: &str = "fn f(x: f32) -> f32 {
        var a = x;
        var i = 0;
        loop {
            if i >= 4 { break; }
            let before = a;
            a = a * 2.0;
            i = i + 1;
            a = a + before;
        }
        return a;
    }";

#[test]
fn a_return_inside_control_flow_is_a_typed_error_with_its_span() {
    let wgsl =
        "fn f(x: f32) -> f32 {\n    if x > 0.0 {\n        return 1.0;\n    }\n    return 0.0;\n}\n";
    let e = write_wgsl(wgsl).unwrap_err();
    assert_eq!(e.function, "f");
    assert!(e.what.contains("return inside control flow"), "{e}");
    let span = e.span.clone().expect("a span");
    assert!(wgsl[span].contains("return 1.0"), "{e}");
}

#[test]
fn identifiers_never_shadow_tsl_or_javascript() {
    let text = write_wgsl(
        "fn f(x: f32) -> f32 {
            let float = x + 1.0;
            let arguments = float * float;
            return arguments;
        }",
    )
    .unwrap();
    assert!(text.contains("const float_ = "), "{text}");
    assert!(text.contains("const arguments_ = "), "{text}");
}

/// A value the reflection names as per vertex is a TSL `varying()` (evaluated in the vertex
/// stage, interpolated to the fragment); the other values stay fragment-stage constants.
#[test]
fn per_vertex_values_are_varyings() {
    let wgsl = "fn f(p: vec3<f32>) -> vec4<f32> {
        let n0_view = normalize(p) * 2.0;
        let n1_lit = n0_view * n0_view;
        return vec4<f32>(n1_lit, 1.0);
    }";
    let text = write_with_varyings(wgsl, &["n0_view"]).unwrap();
    assert!(
        text.contains("const n0_view = varying(normalize(p)"),
        "{text}"
    );
    assert!(
        text.contains("const n1_lit = n0_view.mul(n0_view).toConst();"),
        "{text}"
    );
    assert!(text.contains("varying"), "destructured: {text}");
    let fragment = write_wgsl(wgsl).unwrap();
    assert!(!fragment.contains("varying("), "{fragment}");
}
