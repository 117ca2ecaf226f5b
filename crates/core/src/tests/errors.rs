use super::*;

/// A node whose WGSL is wrong, to check that naga's errors come back attributed to it.
#[derive(Debug)]
struct Broken;

impl Node for Broken {
    fn kind(&self) -> &str {
        "test-broken"
    }
    fn signature(&self) -> Signature {
        Signature {
            outputs: vec![OutputSpec::new("out", ValueType::Vec3)],
            ..Default::default()
        }
    }
    fn emit(&self, b: &mut NodeBuilder<'_>) {
        // A type error only naga finds: the raw-snippet escape hatch is not type-checked by
        // core (vec3 + f32 is fine in WGSL, vec3 + vec2 is not).
        let wrong = b.snippet("vec3<f32>(1.0) + vec2<f32>(1.0)", &[], Ty::Vec3);
        b.output("out", wrong);
    }
}

#[derive(Debug)]
struct Misuses;

impl Node for Misuses {
    fn kind(&self) -> &str {
        "test-misuse"
    }
    fn signature(&self) -> Signature {
        Signature {
            outputs: vec![OutputSpec::new("out", ValueType::Vec3)],
            ..Default::default()
        }
    }
    fn emit(&self, b: &mut NodeBuilder<'_>) {
        let v = b.input("not_declared");
        b.output("out", v);
    }
}

#[test]
fn naga_errors_name_the_node_whose_code_failed() {
    let mut g = Graph::new("broken");
    let n = g.add_arc("fine", std_node("geometry", &[("attribute", "normal")]));
    let b = g.add("culprit", Broken);
    let m = g.add_arc("m", std_node("math", &[("op", "add")]));
    g.connect(n, m, "a").connect(b, m, "b");
    g.output("color", m);
    let err = compile(&g, &SceneInfo::default()).unwrap_err();
    let node = err.node().unwrap_or_else(|| panic!("no node in {err}"));
    assert_eq!(node.id, "culprit", "{err}");
    // naga's typed error is kept, with the span that located the node.
    let CompileError::Naga(naga) = &err else {
        panic!("not a naga error: {err}")
    };
    assert!(matches!(naga.source, NagaSource::Validation(_)), "{err}");
    assert!(naga.span.is_some(), "{err}");
}

#[test]
fn node_misuse_of_the_context_is_an_error_not_a_panic() {
    let mut g = Graph::new("misuse");
    let b = g.add("misuser", Misuses);
    g.output("color", b);
    let err = compile(&g, &SceneInfo::default()).unwrap_err();
    assert!(
        err.to_string().contains("misuser") && err.to_string().contains("not_declared"),
        "{err}"
    );
}

#[test]
fn type_mismatch_names_both_nodes_ports_and_types() {
    let mut g = Graph::new("types");
    let uv = g.add_arc("the_uv", std_node("geometry", &[("attribute", "uv0")]));
    let m = g.add_arc(
        "the_math",
        std_node("math", &[("op", "add"), ("type", "vec3")]),
    );
    g.connect(uv, m, "a");
    g.output("color", m);
    let err = compile(&g, &SceneInfo::default()).unwrap_err();
    let text = err.to_string();
    for needle in [
        "`the_uv`",
        "`out`",
        "vec2<f32>",
        "`the_math`",
        "`a`",
        "vec3<f32>",
    ] {
        assert!(text.contains(needle), "{needle} missing from: {text}");
    }
}

#[test]
fn narrowing_needs_a_swizzle() {
    let mut g = Graph::new("narrow");
    let t = g.add_arc("tangent", std_node("geometry", &[("attribute", "tangent")]));
    let m = g.add_arc("m", std_node("math", &[("op", "normalize")]));
    g.connect(t, m, "a");
    g.output("color", m);
    let err = compile(&g, &SceneInfo::default()).unwrap_err();
    assert!(err.to_string().contains("swizzle"), "{err}");
    // With the explicit swizzle it compiles.
    let s = g.add_arc(
        "xyz",
        std_node("swizzle", &[("from", "vec4"), ("components", "xyz")]),
    );
    g.connect(t, s, "in").connect(s, m, "a");
    compile_ok(&g);
}

#[test]
fn scalar_splats_into_vectors() {
    // length(N) <op> N: an f32 meets a vec3.
    let wgsl = |op: &str| {
        let mut g = Graph::new("splat");
        let l = g.add_arc("len", std_node("math", &[("op", "length")]));
        let m = g.add_arc("m", std_node("math", &[("op", op)]));
        g.connect(Builtin::NORMAL, l, "a")
            .connect(l, m, "a")
            .connect(Builtin::NORMAL, m, "b");
        g.output("color", m);
        compile_ok(&g)
    };
    let fs = naga::ShaderStage::Fragment;
    let splats = |m: &CompiledMaterial| {
        super::entry_expressions(m, fs, |_, e| matches!(e, naga::Expression::Splat { .. }))
    };
    // Arithmetic mixes the scalar in as is (WGSL allows vector * scalar): no splat, and the
    // module validated, so the multiply takes the scalar itself ...
    let multiply = wgsl("multiply");
    assert_eq!(splats(&multiply), 0, "{}", multiply.wgsl);
    // ... other operators get the splat.
    let min = wgsl("min");
    assert_eq!(splats(&min), 1, "{}", min.wgsl);
}

#[test]
fn structural_errors() {
    let scene = SceneInfo::default();
    // No color output.
    let g = Graph::new("empty");
    assert!(matches!(
        compile(&g, &scene),
        Err(CompileError::Graph(GraphError::MissingColorOutput { .. }))
    ));
    // Duplicate id.
    let mut g = Graph::new("dup");
    let a = g.add_arc("same", std_node("uniform", &[]));
    g.add_arc("same", std_node("uniform", &[]));
    g.output("color", a);
    assert!(matches!(
        compile(&g, &scene),
        Err(CompileError::Graph(GraphError::DuplicateId { .. }))
    ));
    // Unknown input / param / output port.
    let mut g = Graph::new("ports");
    let a = g.add_arc("a", std_node("math", &[("op", "add")]));
    g.connect(Builtin::NORMAL, a, "c");
    g.output("color", a);
    let e = compile(&g, &scene).unwrap_err();
    assert!(
        matches!(&e, CompileError::Graph(GraphError::UnknownInput { node, kind, port, known, suggestion })
            if node.id == "a" && kind == "math" && port == "c" && known == "a, b" && suggestion.as_deref() == Some("a")),
        "{e}"
    );
    let mut g = Graph::new("params");
    let a = g.add_arc("a", std_node("uniform", &[]));
    g.set_param(a, "valu", 1.0);
    g.output("color", a);
    let e = compile(&g, &scene).unwrap_err();
    assert!(
        matches!(&e, CompileError::Graph(GraphError::UnknownParam { param, suggestion, .. })
            if param == "valu" && suggestion.as_deref() == Some("value")),
        "{e}"
    );
    let mut g = Graph::new("outs");
    let a = g.add_arc("a", std_node("uniform", &[]));
    g.output("color", a.out("nope"));
    let e = compile(&g, &scene).unwrap_err();
    assert!(
        matches!(&e, CompileError::Graph(GraphError::UnknownOutput { consumer, port, .. })
            if consumer == "material output `color`" && port == "nope"),
        "{e}"
    );
    // Bad parameter value and non-finite constants.
    let mut g = Graph::new("values");
    let a = g.add_arc("a", std_node("uniform", &[("type", "vec3")]));
    g.set_param(a, "value", 1.0);
    g.output("color", a);
    assert!(matches!(
        compile(&g, &scene),
        Err(CompileError::Graph(GraphError::BadParamValue { .. }))
    ));
    g.set_param(a, "value", [f32::NAN, 0.0, 0.0]);
    assert!(matches!(
        compile(&g, &scene),
        Err(CompileError::Graph(GraphError::NonFiniteParam { .. }))
    ));
    let mut g = Graph::new("inf");
    let m = g.add_arc("m", std_node("math", &[("op", "add")]));
    g.connect(Value::Vec3([f32::INFINITY, 0.0, 0.0]), m, "a");
    g.output("color", m);
    assert!(matches!(
        compile(&g, &scene),
        Err(CompileError::Graph(GraphError::NonFiniteConstant { .. }))
    ));
    // Missing required input.
    let mut g = Graph::new("required");
    let s = g.add_arc("s", std_node("swizzle", &[("components", "xyz")]));
    g.output("color", s);
    assert!(matches!(
        compile(&g, &scene),
        Err(CompileError::Graph(GraphError::MissingInput { .. }))
    ));
    // A resource can't be the color.
    let mut g = Graph::new("resource out");
    let t = g.add_arc("t", std_node("texture", &[("source", "@white")]));
    g.output("color", t);
    assert!(matches!(
        compile(&g, &scene),
        Err(CompileError::Graph(GraphError::BadOutputType { .. }))
    ));
    // Light index out of range.
    let mut g = Graph::new("lights");
    g.output("color", Builtin::LightColor(7));
    assert!(compile(&g, &scene).is_err());
}

#[test]
fn bad_options_are_errors_with_hints() {
    let r = Registry::with_std();
    let e = r
        .create("math", &Options::new().with("opp", "add"))
        .err()
        .unwrap()
        .to_string();
    assert!(e.contains("did you mean `op`"), "{e}");
    let e = r
        .create("math", &Options::new().with("op", "ad"))
        .err()
        .unwrap()
        .to_string();
    assert!(e.contains("expected one of"), "{e}");
    let e = r
        .create(
            "swizzle",
            &Options::new()
                .with("from", "vec2")
                .with("components", "xyz"),
        )
        .err()
        .unwrap();
    assert!(e.to_string().contains("not a swizzle"));
    let e = r
        .create("maths", &Options::new())
        .err()
        .unwrap()
        .to_string();
    assert!(e.contains("did you mean `math`"), "{e}");
}

/// Type errors in node code are misuses reported with the node id, never WGSL for naga.
#[derive(Debug)]
struct WrongCondition;

impl Node for WrongCondition {
    fn kind(&self) -> &str {
        "test-wrong-condition"
    }
    fn signature(&self) -> Signature {
        Signature {
            outputs: vec![OutputSpec::new("out", ValueType::F32)],
            ..Default::default()
        }
    }
    fn emit(&self, b: &mut NodeBuilder<'_>) {
        let x = b.var("x", Expr::f32(0.0));
        // An f32 where a bool belongs, then a vec3 assigned to the f32 variable.
        b.if_(Expr::f32(1.0), |b| b.assign(&x, Expr::vec3(1.0, 2.0, 3.0)));
        b.output("out", x.get());
    }
}

#[test]
fn node_code_type_errors_are_misuses_with_the_node_id() {
    let mut g = Graph::new("typed");
    let n = g.add("culprit", WrongCondition);
    g.output("color", n);
    let err = compile(&g, &SceneInfo::default()).unwrap_err();
    let text = err.to_string();
    assert!(
        matches!(err, CompileError::Graph(GraphError::NodeMisuse { .. })),
        "{text}"
    );
    assert!(
        text.contains("culprit") && text.contains("an if condition is bool, not f32"),
        "{text}"
    );
}
