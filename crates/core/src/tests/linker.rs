use super::*;
use crate::types::Value;

fn chain(n: usize) -> Graph {
    let mut g = Graph::new("chain");
    let mut prev: Source = Builtin::UV0.into();
    for i in 0..n {
        let m = g.add_arc(
            &format!("add{i}"),
            std_node("math", &[("op", "add"), ("type", "vec2")]),
        );
        g.connect(prev, m, "a")
            .connect(Value::Vec2([0.001, 0.0]), m, "b");
        prev = m.into();
    }
    let s = g.add_arc("xy0", std_node("combine", &[("type", "vec3")]));
    let split = g.add_arc("split", std_node("split", &[("type", "vec2")]));
    g.connect(prev, split, "in");
    g.connect(split.out("x"), s, "x")
        .connect(split.out("y"), s, "y");
    g.output("color", s);
    g
}

#[test]
fn ten_thousand_node_chain_compiles_without_recursion() {
    let g = chain(10_000);
    let m = compile_ok(&g);
    // Text on purpose: the identifier scheme (`n<topological index>_<port>`) is what is tested.
    assert!(m.wgsl.contains("n9999_out"));
}

#[test]
fn cycle_error_lists_the_cycle() {
    let mut g = Graph::new("cyclic");
    let a = g.add_arc("a", std_node("math", &[("op", "add")]));
    let b = g.add_arc("b", std_node("math", &[("op", "add")]));
    let c = g.add_arc("c", std_node("math", &[("op", "add")]));
    g.connect(b, a, "a").connect(c, b, "a").connect(a, c, "b");
    g.output("color", a);
    match compile(&g, &SceneInfo::default()) {
        Err(CompileError::Graph(GraphError::Cycle { nodes })) => {
            assert_eq!(nodes, ["a", "b", "c", "a"]);
        }
        other => panic!("expected a cycle, got {other:?}"),
    }
}

#[test]
fn self_loop_is_a_cycle() {
    let mut g = Graph::new("self");
    let a = g.add_arc("a", std_node("math", &[("op", "add")]));
    g.connect(a, a, "b");
    g.output("color", a);
    let err = compile(&g, &SceneInfo::default()).unwrap_err();
    assert!(
        matches!(err, CompileError::Graph(GraphError::Cycle { ref nodes }) if nodes == &["a", "a"]),
        "{err}"
    );
}

fn lit(g: &mut Graph, with_dead: bool) {
    let tint = g.add_arc("tint", std_node("uniform", &[("type", "vec3")]));
    g.set_param(tint, "value", [1.0, 0.5, 0.25]);
    if with_dead {
        let dead = g.add_arc("dead", std_node("uniform", &[("type", "vec4")]));
        let tex = g.add_arc(
            "unused_texture",
            std_node("texture", &[("source", "@checker")]),
        );
        let _ = (dead, tex);
    }
    let n = g.add_arc("normal", std_node("geometry", &[("attribute", "normal")]));
    let m = g.add_arc("shade", std_node("math", &[("op", "multiply")]));
    g.connect(tint, m, "a").connect(n, m, "b");
    g.output("color", m);
}

#[test]
fn dead_nodes_are_removed_and_change_nothing() {
    let mut live_only = Graph::new("m");
    lit(&mut live_only, false);
    let mut with_dead = Graph::new("m");
    lit(&mut with_dead, true);
    let a = compile_ok(&live_only);
    let b = compile_ok(&with_dead);
    assert_eq!(a.wgsl, b.wgsl);
    assert_eq!(b.reflection.uniforms.len(), 1);
    assert!(b.reflection.textures().next().is_none());
    // Only the attributes live nodes need: position and normal, no uv or tangent.
    let attrs: Vec<Attribute> = b
        .reflection
        .vertex_attributes
        .iter()
        .map(|a| a.attribute)
        .collect();
    assert_eq!(attrs, [Attribute::Position, Attribute::Normal]);
    // The vertex entry point takes exactly those two.
    assert_eq!(super::entry_locations(&b, naga::ShaderStage::Vertex), 2);
}

#[test]
fn insertion_order_does_not_change_output() {
    // The same graph built in two orders, with different ids.
    let build = |reverse: bool| {
        let mut g = Graph::new("order");
        let mut specs: Vec<(&str, Arc<dyn Node>)> = vec![
            ("u", std_node("uniform", &[("type", "vec3")])),
            ("n", std_node("geometry", &[("attribute", "normal")])),
            ("v", std_node("geometry", &[("attribute", "view_dir")])),
            ("d", std_node("math", &[("op", "dot")])),
            ("m", std_node("math", &[("op", "multiply")])),
        ];
        if reverse {
            specs.reverse();
        }
        let mut refs = std::collections::HashMap::new();
        for (id, node) in specs {
            let id2 = if reverse {
                format!("{id}_renamed")
            } else {
                id.to_string()
            };
            refs.insert(id, g.add_arc(&id2, node));
        }
        g.connect(refs["n"], refs["d"], "a")
            .connect(refs["v"], refs["d"], "b");
        g.connect(refs["u"], refs["m"], "a")
            .connect(refs["d"], refs["m"], "b");
        g.output("color", refs["m"]);
        compile_ok(&g).wgsl
    };
    assert_eq!(build(false), build(true));
}

#[test]
fn shared_node_is_emitted_once() {
    let mut g = Graph::new("shared");
    let n = g.add_arc("n", std_node("geometry", &[("attribute", "normal")]));
    let a = g.add_arc("a", std_node("math", &[("op", "add")]));
    let b = g.add_arc("b", std_node("math", &[("op", "multiply")]));
    g.connect(n, a, "a")
        .connect(n, a, "b")
        .connect(n, b, "a")
        .connect(a, b, "b");
    g.output("color", b);
    let m = compile_ok(&g);
    assert_eq!(m.wgsl.matches("let n0_out =").count(), 1, "{}", m.wgsl);
}

#[test]
fn helpers_are_emitted_once_per_module() {
    let r = registry_with_wave();
    let mut g = Graph::new("waves");
    let w1 = g.add_arc("w1", r.create("test-wave", &Options::new()).unwrap());
    let w2 = g.add_arc("w2", r.create("test-wave", &Options::new()).unwrap());
    g.set_param(w2, "frequency", 7.0);
    let m = g.add_arc(
        "m",
        std_node("math", &[("op", "multiply"), ("type", "f32")]),
    );
    g.connect(w1, m, "a").connect(w2, m, "b");
    g.output("color", m);
    let c = compile_ok(&g);
    assert_eq!(c.wgsl.matches("fn sl_test_wave(").count(), 1);
    assert_eq!(c.reflection.uniforms.len(), 2);
}

#[test]
fn hostile_ids_never_reach_the_source() {
    let evil = "x; } fn evil() {";
    let mut g = Graph::new("*/ fn evil2() {} /*");
    let u = g.add_arc(evil, std_node("uniform", &[("type", "vec3")]));
    g.output("color", u);
    let m = compile_ok(&g);
    // Text on purpose: no byte of the id may reach the source.
    assert!(!m.wgsl.contains(evil));
    assert!(!m.wgsl.contains("evil"), "{}", m.wgsl);
    // ...but the reflection still names the node for people.
    assert_eq!(m.reflection.uniforms[0].name, format!("{evil}.value"));
}

/// One vertex-stage wave node feeding the colour.
fn vertex_wave() -> Graph {
    let r = registry_with_wave();
    let mut g = Graph::new("vertex wave");
    let w = g.add_arc(
        "w",
        r.create("test-wave", &Options::new().with("vertex", true))
            .unwrap(),
    );
    g.output("color", w);
    g
}

#[test]
fn vertex_stage_outputs_become_varyings() {
    let m = compile_ok(&vertex_wave());
    assert_eq!(m.reflection.varyings.len(), 1);
    assert_eq!(m.reflection.varyings[0].ty, ValueType::F32);
    // The helper runs in the vertex stage only; the fragment stage reads its one varying.
    let (vs, fs) = (inspect::vertex(&m), inspect::fragment(&m));
    assert_eq!(vs.calls, ["sl_test_wave"], "{}", m.wgsl);
    assert!(fs.calls.is_empty(), "{}", m.wgsl);
    assert_eq!(
        super::entry_locations(&m, naga::ShaderStage::Fragment),
        1,
        "{}",
        m.wgsl
    );
    // The material block is visible to the vertex stage.
    let block = m
        .reflection
        .bindings
        .iter()
        .find(|b| b.name == "material")
        .unwrap();
    assert_eq!(block.stages, [Stage::Vertex]);
}

/// A host with a vertex stage of its own (`bevy`) gets the vertex-stage nodes in a vertex
/// function of their own, and the output functions read their outputs from the surface record;
/// control: the plain function shape runs them inside the output function.
#[test]
fn host_vertex_stage_runs_vertex_nodes_per_vertex() {
    let g = vertex_wave();
    let hosts = Hosts::with_std();
    let compile = |host: &str| {
        compile_for(&g, &SceneInfo::default(), hosts.get(host).unwrap())
            .unwrap_or_else(|e| panic!("{e}"))
    };
    // Which of the module's functions call the wave helper.
    let callers = |m: &CompiledMaterial| -> Vec<String> {
        let wave = m
            .module
            .functions
            .iter()
            .find(|(_, f)| f.name.as_deref() == Some("sl_test_wave"))
            .map(|(h, _)| h)
            .expect("the helper");
        m.module
            .functions
            .iter()
            .filter(|(_, f)| {
                f.body.iter().any(
                    |s| matches!(s, naga::Statement::Call { function, .. } if *function == wave),
                )
            })
            .filter_map(|(_, f)| f.name.clone())
            .collect()
    };
    let bevy = compile("bevy");
    let vertex = bevy
        .reflection
        .vertex_function
        .clone()
        .expect("a vertex function");
    assert_eq!(callers(&bevy), [vertex], "{}", bevy.wgsl);
    assert_eq!(bevy.reflection.varyings.len(), 1);
    let varying = &bevy.reflection.varyings[0].name;
    assert!(
        bevy.reflection.surface.iter().any(|f| &f.name == varying),
        "the varying arrives in the surface record"
    );
    let wesl = crate::back::write(&bevy, crate::back::Target::Wgsl)
        .unwrap()
        .into_iter()
        .find(|f| f.extension == "wesl")
        .and_then(|f| f.contents.text().map(str::to_string))
        .unwrap();
    assert!(wesl.contains("@vertex\nfn vertex("), "{wesl}");
    assert!(
        wesl.contains(&format!("mesh.{varying} = varyings.{varying};"))
            && wesl.contains(&format!("surface.{varying} = mesh.{varying};")),
        "{wesl}"
    );
    let function = compile("function");
    assert_eq!(function.reflection.vertex_function, None);
    let color = &function.reflection.functions[0].name;
    assert_eq!(
        callers(&function),
        std::slice::from_ref(color),
        "{}",
        function.wgsl
    );
}

#[test]
fn vertex_node_may_not_read_fragment_node() {
    let r = registry_with_wave();
    let mut g = Graph::new("bad stage");
    let frag = g.add_arc("frag", std_node("geometry", &[("attribute", "position")]));
    let w = g.add_arc(
        "w",
        r.create("test-wave", &Options::new().with("vertex", true))
            .unwrap(),
    );
    g.connect(frag, w, "p");
    g.output("color", w);
    let err = compile(&g, &SceneInfo::default()).unwrap_err();
    assert!(
        matches!(err, CompileError::Graph(GraphError::StageMismatch { .. })),
        "{err}"
    );
    assert!(
        err.to_string().contains("`w`") && err.to_string().contains("`frag`"),
        "{err}"
    );
}

#[test]
fn uniform_layout_follows_wgsl_rules() {
    let mut g = Graph::new("layout");
    let kinds = [
        ("a", "f32"),
        ("b", "vec3"),
        ("c", "f32"),
        ("d", "mat3"),
        ("e", "vec2"),
        ("f", "vec4"),
    ];
    let mut sum: Option<Source> = None;
    let mut refs = vec![];
    for (id, ty) in kinds {
        refs.push(g.add_arc(id, std_node("uniform", &[("type", ty)])));
    }
    for r in &refs {
        g.output(&format!("probe_{}", r.index()), *r);
        sum.get_or_insert_with(|| (*r).into());
    }
    g.output("color", refs[5]);
    let m = compile_ok(&g);
    let offsets: Vec<(String, u64, u64)> = m
        .reflection
        .uniforms
        .iter()
        .map(|u| (u.node.clone(), u.offset, u.size))
        .collect();
    // Nodes are emitted in topological order and outputs are visited by name: `color` (f)
    // first, then probe_0..4 (a..e). WGSL host-shareable layout, worked by hand: vec4 @0;
    // f32 @16; vec3 align 16 @32 (12 bytes); f32 packs into the vec3's tail @44; mat3x3
    // align 16 @48 (48 bytes); vec2 @96; struct size rounded up to 16: 112.
    let expect = [
        ("f", 0, 16),
        ("a", 16, 4),
        ("b", 32, 12),
        ("c", 44, 4),
        ("d", 48, 48),
        ("e", 96, 8),
    ];
    for ((node, off, size), (en, eo, es)) in offsets.iter().zip(expect) {
        assert_eq!((node.as_str(), *off, *size), (en, eo, es));
    }
    assert_eq!(m.reflection.uniform_size, 112);
    // Writing a mat3 puts each column on a 16-byte stride.
    let mut bytes = m.reflection.default_uniform_bytes();
    m.reflection
        .write_uniform(&mut bytes, "d.value", &[1., 2., 3., 4., 5., 6., 7., 8., 9.])
        .unwrap();
    let f = |at: usize| f32::from_le_bytes(bytes[at..at + 4].try_into().unwrap());
    assert_eq!(
        [f(48), f(52), f(56), f(64), f(80), f(88)],
        [1., 2., 3., 4., 7., 9.]
    );
    assert!(
        m.reflection
            .write_uniform(&mut bytes, "d.value", &[1.0])
            .is_err()
    );
    assert!(
        m.reflection
            .write_uniform(&mut bytes, "nope.value", &[1.0])
            .is_err()
    );
}

#[test]
fn missing_attribute_is_reported_with_the_node() {
    let mut g = Graph::new("needs uv");
    let uv = g.add_arc("my_uv", std_node("geometry", &[("attribute", "uv1")]));
    let c = g.add_arc("c", std_node("combine", &[("type", "vec3")]));
    let s = g.add_arc("s", std_node("split", &[("type", "vec2")]));
    g.connect(uv, s, "in").connect(s.out("x"), c, "x");
    g.output("color", c);
    let scene = SceneInfo {
        attributes: vec![Attribute::Normal],
    };
    let err = compile(&g, &scene).unwrap_err();
    assert!(
        matches!(&err, CompileError::Graph(GraphError::MissingAttribute { node, attribute }) if node.id == "my_uv" && attribute == "uv1"),
        "{err}"
    );
}

#[test]
fn subgraph_in_rust_expands_with_prefixed_ids() {
    let mut sub = Subgraph::new("scale-bias");
    let mul = sub
        .graph
        .add_arc("mul", std_node("math", &[("op", "multiply")]));
    let add = sub.graph.add_arc("add", std_node("math", &[("op", "add")]));
    sub.graph
        .connect(mul, add, "a")
        .connect(Value::Vec3([0.1, 0.1, 0.1]), add, "b");
    sub.expose_input("x", mul, "a")
        .expose_input("scale", mul, "b")
        .expose_output("y", add);

    let mut g = Graph::new("uses subgraph");
    let n = g.add_arc("n", std_node("geometry", &[("attribute", "normal")]));
    let inst = g
        .instance(
            "sb",
            &sub,
            &[("x", n.into()), ("scale", Value::F32(0.5).into())],
        )
        .unwrap();
    g.output("color", inst.out("y").unwrap());
    let m = compile_ok(&g);
    // The instance's constant input reaches the inner multiply.
    let times_half = super::entry_expressions(
        &m,
        naga::ShaderStage::Fragment,
        |_, e| matches!(e, naga::Expression::Literal(naga::Literal::F32(x)) if *x == 0.5),
    );
    assert_eq!(times_half, 1, "{}", m.wgsl);
    let ids: Vec<&str> = m.source_map.entries().map(|(_, id)| id).collect();
    assert!(
        ids.contains(&"sb/mul") && ids.contains(&"sb/add"),
        "{ids:?}"
    );
    assert!(g.instance("sb2", &sub, &[("nope", n.into())]).is_err());
}

#[test]
fn every_target_writes_a_material() {
    let mut g = Graph::new("targets");
    lit(&mut g, false);
    let m = compile_ok(&g);
    for target in back::Target::ALL {
        let files = back::write(&m, target).unwrap_or_else(|e| panic!("{target:?}: {e}"));
        assert!(!files.is_empty());
    }
}

#[test]
fn param_domains_bring_values_in_before_upload() {
    let unit = ParamDomain::UnitVector {
        fallback: [0.0, 1.0, 0.0],
    };
    assert_eq!(unit.apply(&[0.0, 0.0, 0.0]), vec![0.0, 1.0, 0.0]);
    assert_eq!(unit.apply(&[f32::NAN, 1.0, 0.0]), vec![0.0, 1.0, 0.0]);
    assert_eq!(unit.apply(&[0.0, f32::INFINITY, 0.0]), vec![0.0, 1.0, 0.0]);
    assert_eq!(unit.apply(&[0.0, 0.0, -4.0]), vec![0.0, 0.0, -1.0]);
    // Squares of these overflow / flush to zero in f32, not in f64.
    assert_eq!(
        unit.apply(&[3e38, 0.0, 3e38]),
        vec![0.70710677, 0.0, 0.70710677]
    );
    assert_eq!(unit.apply(&[1e-40, 0.0, 0.0]), vec![1.0, 0.0, 0.0]);
    let range = ParamDomain::Range { min: 1.0, max: 8.0 };
    assert_eq!(
        range.apply(&[-3.0, 4.0, 1e30, f32::NAN]),
        vec![1.0, 4.0, 8.0, 1.0]
    );
    assert_eq!(
        ParamDomain::Any.apply(&[f32::NAN])[0].to_bits(),
        f32::NAN.to_bits()
    );
}

/// Samples its texture input at uv0 (core has no sampling node of its own).
#[derive(Debug)]
struct SampleAtUv;

impl Node for SampleAtUv {
    fn kind(&self) -> &str {
        "test-sample"
    }
    fn signature(&self) -> Signature {
        Signature {
            inputs: vec![
                InputSpec::required("texture", ValueType::Texture2d),
                InputSpec::builtin("uv", Builtin::UV0),
            ],
            outputs: vec![OutputSpec::new("rgba", ValueType::Vec4)],
            ..Default::default()
        }
    }
    fn emit(&self, b: &mut NodeBuilder<'_>) {
        let (t, uv) = (b.texture("texture"), b.input("uv"));
        b.output("rgba", t.sample(&uv));
    }
}

#[test]
fn a_material_over_a_targets_texture_limit_is_refused_not_written() {
    // n textures summed: every one live.
    let graph = |n: usize| {
        let mut g = Graph::new("many textures");
        let mut sum = None;
        for i in 0..n {
            let t = g.add_arc(
                &format!("t{i}"),
                std_node("texture", &[("source", "@white")]),
            );
            let s = g.add(&format!("s{i}"), SampleAtUv);
            g.connect(t, s, "texture");
            sum = Some(match sum {
                None => s,
                Some(prev) => {
                    let m = g.add_arc(
                        &format!("m{i}"),
                        std_node("math", &[("op", "add"), ("type", "vec4")]),
                    );
                    g.connect(prev, m, "a").connect(s, m, "b");
                    m
                }
            });
        }
        g.output("color", sum.unwrap());
        compile_ok(&g)
    };
    let at_limit = graph(crate::back::MAX_TEXTURES_PER_STAGE);
    let over = graph(crate::back::MAX_TEXTURES_PER_STAGE + 1);
    for target in crate::back::Target::ALL {
        crate::back::write(&at_limit, target).unwrap_or_else(|e| panic!("{target:?}: {e}"));
        let err = crate::back::write(&over, target).unwrap_err().to_string();
        assert!(
            err.contains("17 textures") && err.contains("guarantees 16"),
            "{err}"
        );
    }
}

#[test]
fn builtins_keep_their_names_and_the_order_varyings_are_laid_out_in() {
    // The names RON files write (`@name`, the geometry node's `attribute`), in listing order.
    let names: Vec<String> = Builtin::all().map(Builtin::name).collect();
    assert_eq!(
        names,
        [
            "position",
            "normal",
            "tangent",
            "uv0",
            "uv1",
            "color",
            "occlusion",
            "view_dir",
            "camera_position",
            "view_rotation",
            "light_dir0",
            "light_color0",
            "light_dir1",
            "light_color1",
            "light_dir2",
            "light_color2",
            "light_dir3",
            "light_color3",
            "light_position0",
            "light_position1",
            "light_position2",
            "light_position3",
            "light_range0",
            "light_range1",
            "light_range2",
            "light_range3",
            "light_spot0",
            "light_spot1",
            "light_spot2",
            "light_spot3",
        ]
    );
    for b in Builtin::all() {
        assert_eq!(Builtin::from_name(&b.name()), Some(b));
    }
    assert_eq!(Builtin::from_name("uv"), Some(Builtin::UV0));
    for bad in [
        "light_dir4",
        "light_color9",
        "light_range4",
        "light_spot",
        "Normal",
        "uv2",
        "",
        "light_dir",
    ] {
        assert_eq!(Builtin::from_name(bad), None, "{bad}");
    }
    // The derived order, which orders builtin reads and varyings in the emitted WGSL: the
    // attributes in Attribute::ALL order, then the camera, the lights by index, the view.
    let mut sorted: Vec<Builtin> = Builtin::all().collect();
    sorted.sort();
    let expected: Vec<Builtin> = crate::Attribute::ALL
        .into_iter()
        .map(Builtin::Attribute)
        .chain([Builtin::ViewDir, Builtin::CameraPosition])
        .chain((0..crate::signature::MAX_LIGHTS).map(Builtin::LightDir))
        .chain((0..crate::signature::MAX_LIGHTS).map(Builtin::LightColor))
        .chain([Builtin::ViewRotation])
        .chain((0..crate::signature::MAX_LIGHTS).map(Builtin::LightPosition))
        .chain((0..crate::signature::MAX_LIGHTS).map(Builtin::LightRange))
        .chain((0..crate::signature::MAX_LIGHTS).map(Builtin::LightSpot))
        .collect();
    assert_eq!(sorted, expected);
    // Each attribute builtin has its attribute's type; only the position has no varying of
    // its own (it travels as the world position).
    for a in crate::Attribute::ALL {
        assert_eq!(Builtin::Attribute(a).ty(), a.ty());
        let own = (a != crate::Attribute::Position).then_some(a);
        assert_eq!(Builtin::Attribute(a).attribute(), own);
    }
}
