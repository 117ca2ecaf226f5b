//! The writer on small WGSL modules: evaluation order, typed errors, names.

use super::*;

fn write_wgsl(wgsl: &str) -> Result<String, Error> {
    let module = naga::front::wgsl::parse_str(wgsl).expect("parses");
    let info = naga::valid::Validator::new(
        naga::valid::ValidationFlags::all(),
        naga::valid::Capabilities::empty(),
    )
    .validate(&module)
    .expect("validates");
    let options = Options {
        exports: [("f".to_string(), "color".to_string())].into(),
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
