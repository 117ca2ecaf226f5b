use super::*;
use crate::signature::{InputSpec, OutputSpec, ParamSpec, Signature};
use crate::tests::{Wave, registry_with_wave};
use crate::{GraphError, Options, Registry, SceneInfo, compile};

fn kind_and_options(g: &Graph, id: &str) -> (String, Options) {
    let n = g.node(g.find(id).unwrap_or_else(|| panic!("no node `{id}`")));
    (n.node.kind().to_string(), n.node.options())
}

fn math(op: &str, ty: &str) -> (String, Options) {
    (
        "math".into(),
        Options::new().with("op", op).with("type", ty),
    )
}

/// The lib.rs example through the string-port API: a uniform times half-Lambert.
fn tint_by_strings() -> Graph {
    let registry = Registry::with_std();
    let create = |kind: &str, o: &[(&str, &str)]| {
        let mut options = Options::new();
        for (k, v) in o {
            options = options.with(k, *v);
        }
        registry.create(kind, &options).unwrap()
    };
    let mut g = Graph::new("tint");
    let tint = g.add_arc("tint", create("uniform", &[("type", "vec3")]));
    g.set_param(tint, "value", [1.0, 0.5, 0.25]);
    let dot = g.add_arc("dot", create("math", &[("op", "dot"), ("type", "vec3")]));
    g.connect(Builtin::NORMAL, dot, "a")
        .connect(Builtin::LightDir(0), dot, "b");
    let half = g.add_arc(
        "half",
        create("math", &[("op", "multiply"), ("type", "f32")]),
    );
    g.connect(0.5, half, "a").connect(dot, half, "b");
    let shade = g.add_arc("shade", create("math", &[("op", "add"), ("type", "f32")]));
    g.connect(0.5, shade, "a").connect(half, shade, "b");
    let lit = g.add_arc(
        "lit",
        create("math", &[("op", "multiply"), ("type", "vec3")]),
    );
    g.connect(tint, lit, "a").connect(shade, lit, "b");
    g.output("color", lit);
    g
}

#[test]
fn operators_add_the_math_nodes_a_ron_file_would_name() {
    let m = MaterialBuilder::new("tint");
    let tint = m.uniform([1.0, 0.5, 0.25]).named("tint");
    let dot = m.normal().dot(m.light_dir(0)).named("dot");
    let half = (0.5 * dot).named("half");
    let shade = (0.5 + half).named("shade");
    m.color((tint * shade).named("lit"));
    let g = m.finish().unwrap();
    assert_eq!(kind_and_options(&g, "dot"), math("dot", "vec3"));
    assert_eq!(kind_and_options(&g, "half"), math("multiply", "f32"));
    assert_eq!(kind_and_options(&g, "shade"), math("add", "f32"));
    // vec3 * f32: the f32 splats, the node is a vec3 multiply.
    assert_eq!(kind_and_options(&g, "lit"), math("multiply", "vec3"));
    let n = g.node(g.find("half").unwrap());
    assert_eq!(n.inputs["a"], Source::Value(Value::F32(0.5)));
    let fluent = compile(&g, &SceneInfo::default()).unwrap();
    let strings = compile(&tint_by_strings(), &SceneInfo::default()).unwrap();
    assert_eq!(fluent.wgsl, strings.wgsl);
    assert_eq!(fluent.reflection.to_json(), strings.reflection.to_json());
}

#[test]
fn swizzles_combines_and_splits_are_their_std_nodes() {
    let m = MaterialBuilder::new("parts");
    let tangent = m.tangent();
    let xyz = tangent.xyz().named("xyz");
    let parts = m.uv0().split().named("uv");
    let uvw = m.vec3(parts.x, parts.y, 1.0).named("uvw");
    let w = tangent.w().named("w");
    m.color(m.vec4(xyz.x(), uvw.y(), uvw.z(), w));
    let g = m.finish().unwrap();
    assert_eq!(
        kind_and_options(&g, "xyz"),
        (
            "swizzle".into(),
            Options::new()
                .with("from", "vec4")
                .with("components", "xyz")
        )
    );
    assert_eq!(
        kind_and_options(&g, "uv"),
        ("split".into(), Options::new().with("type", "vec2"))
    );
    assert_eq!(
        kind_and_options(&g, "uvw"),
        ("combine".into(), Options::new().with("type", "vec3"))
    );
    let uvw = g.node(g.find("uvw").unwrap());
    let split = g.find("uv").unwrap();
    assert_eq!(
        uvw.inputs["y"],
        Source::Output {
            node: split,
            port: Some("y".into())
        }
    );
    assert_eq!(uvw.inputs["z"], Source::Value(Value::F32(1.0)));
    compile(&g, &SceneInfo::default()).unwrap();
}

#[test]
fn clamp_is_max_then_min_and_saturate_one_node() {
    let m = MaterialBuilder::new("clamp");
    let before = m.snapshot().len();
    let c = m.uniform(2.0).clamp(0.25, 0.75);
    assert_eq!(m.snapshot().len() - before, 3);
    let s = c.saturate();
    assert_eq!(m.snapshot().len() - before, 4);
    m.color(s);
    let g = m.finish().unwrap();
    let ops: Vec<String> = g
        .nodes()
        .filter(|(_, n)| n.node.kind() == "math")
        .map(|(_, n)| format!("{}", n.node.options().get("op").unwrap()))
        .collect();
    assert_eq!(ops, ["\"max\"", "\"min\"", "\"clamp01\""]);
}

#[test]
fn unnamed_nodes_get_distinct_ids_and_a_clashing_name_is_a_duplicate() {
    let m = MaterialBuilder::new("ids");
    let a = m.uniform(1.0);
    let b = m.uniform(2.0);
    let ids: Vec<String> = m.snapshot().nodes().map(|(_, n)| n.id.clone()).collect();
    assert_eq!(ids, ["uniform#1", "uniform#2"]);
    m.color(a.named("x") + b.named("x"));
    let g = m.finish().unwrap();
    assert!(matches!(
        compile(&g, &SceneInfo::default()),
        Err(crate::CompileError::Graph(GraphError::DuplicateId { id })) if id == "x"
    ));
}

#[test]
fn mistakes_the_types_cannot_see_are_returned_by_finish() {
    let other = MaterialBuilder::new("other");
    let foreign = other.uniform(1.0);
    let m = MaterialBuilder::new("this");
    m.color(m.uniform(1.0) * foreign);
    assert_eq!(
        m.finish().unwrap_err(),
        FluentError::ForeignWire {
            from: "other".into(),
            into: "this".into()
        }
    );

    let m = MaterialBuilder::new("builtin");
    m.color(m.normal().named("n"));
    let e = m.finish().unwrap_err();
    assert_eq!(
        e.to_string(),
        "`.named(\"n\")` on the builtin `@normal`, which is no node: name `.as_node()` instead"
    );

    let m = MaterialBuilder::new("lights");
    m.color(m.light_color(4));
    assert_eq!(
        m.finish().unwrap_err(),
        FluentError::NoSuchLight { index: 4, max: 4 }
    );

    // A builtin through a geometry node can be named.
    let m = MaterialBuilder::new("geometry");
    m.color(m.normal().as_node().named("n"));
    let g = m.finish().unwrap();
    assert_eq!(
        kind_and_options(&g, "n"),
        (
            "geometry".into(),
            Options::new().with("attribute", "normal")
        )
    );
}

#[test]
fn a_third_party_node_gets_its_signature_and_typed_handle_from_one_declaration() {
    // The declaration's signature, as the node used to spell it by hand.
    assert_eq!(
        TypedNode::declared_signature(&Wave { vertex: true }),
        Signature {
            inputs: vec![InputSpec::builtin("p", Builtin::POSITION)],
            outputs: vec![OutputSpec::new("out", ValueType::F32)],
            params: vec![ParamSpec::f32("frequency", 3.0)],
            ..Default::default()
        }
    );
    let m = MaterialBuilder::new("wave");
    let wave = m
        .node(Wave { vertex: false })
        .p(m.position() * 2.0)
        .frequency(5.0)
        .named("wave");
    m.color(m.uniform([1.0, 0.5, 0.25]) * wave.out);
    let g = m.finish().unwrap();
    let n = g.node(g.find("wave").unwrap());
    assert_eq!(n.params["frequency"], ParamValue(vec![5.0]));
    let compiled = compile(&g, &SceneInfo::default()).unwrap();
    assert!(compiled.reflection.uniform("wave.frequency").is_some());
    // Saved and loaded back through the registry, the graph compiles to the same bytes.
    let text = crate::material::save_str(&g);
    let loaded = crate::material::load_str(&text, "wave.ron", &registry_with_wave()).unwrap();
    let again = compile(&loaded, &SceneInfo::default()).unwrap();
    assert_eq!(again.wgsl, compiled.wgsl);
    assert_eq!(again.reflection.to_json(), compiled.reflection.to_json());
}

#[test]
fn options_change_in_place_and_textures_keep_their_address() {
    let m = MaterialBuilder::new("options");
    let wave = m
        .node(Wave { vertex: false })
        .with(|w| Wave { vertex: !w.vertex });
    assert!(wave.slot().value().vertex);
    let t = m
        .texture_2d("@checker", crate::ColorSpace::Srgb)
        .address(AddressMode::Clamp)
        .named("t");
    m.color(wave.out);
    let _ = t;
    let g = m.finish().unwrap();
    let (_, o) = kind_and_options(&g, "t");
    assert_eq!(o.get("address"), Some(&"clamp".into()));
    assert_eq!(o.get("color_space"), Some(&"srgb".into()));
    assert_eq!(o.get("source"), Some(&"@checker".into()));
    let n = g
        .nodes()
        .find(|(_, n)| n.node.kind() == "test-wave")
        .unwrap()
        .1;
    assert_eq!(n.node.options().get("vertex"), Some(&true.into()));
}

/// A node with ports per light, as phong and to-tangent-space declare them.
#[derive(Debug, Clone, Copy)]
struct PerLight {
    lights: u8,
}

crate::node_ports! {
    struct PerLightNode for PerLight as |node| {
        inputs {
            base: Vec3 = Value::Vec3([1.0; 3]);
        }
        per_light_inputs(i < node.lights) {
            light: Vec3 = Builtin::LightDir(i);
            light_color: Vec3 = Builtin::LightColor(i);
        }
        outputs {
            color: Vec3;
        }
        per_light_outputs(i < node.lights) {
            moved: Vec3;
        }
    }
}

impl crate::Node for PerLight {
    fn kind(&self) -> &str {
        "test-per-light"
    }
    fn signature(&self) -> Signature {
        self.declared_signature()
    }
    fn emit(&self, b: &mut crate::NodeBuilder<'_>) {
        let (inputs, outputs) = (Self::INPUTS, Self::OUTPUTS);
        let mut sum = b.input(inputs.base);
        for i in 0..usize::from(self.lights) {
            let (l, c) = (b.input(inputs.light[i]), b.input(inputs.light_color[i]));
            sum = sum + l.clone() * c;
            b.output(outputs.moved[i], l);
        }
        b.output(outputs.color, sum);
    }
}

#[test]
fn ports_per_light_are_named_by_index_interleaved_and_counted_by_the_node() {
    let sig = PerLight { lights: 3 }.declared_signature();
    let mut expected = vec![InputSpec::value("base", Value::Vec3([1.0; 3]))];
    for i in 0..3 {
        expected.push(InputSpec::builtin(
            ["light0", "light1", "light2"][usize::from(i)],
            Builtin::LightDir(i),
        ));
        expected.push(InputSpec::builtin(
            ["light_color0", "light_color1", "light_color2"][usize::from(i)],
            Builtin::LightColor(i),
        ));
    }
    assert_eq!(sig.inputs, expected);
    assert_eq!(
        sig.outputs,
        [
            OutputSpec::new("color", ValueType::Vec3),
            OutputSpec::new("moved0", ValueType::Vec3),
            OutputSpec::new("moved1", ValueType::Vec3),
            OutputSpec::new("moved2", ValueType::Vec3),
        ]
    );
    assert_eq!(PerLight { lights: 0 }.declared_signature().inputs.len(), 1);
    assert_eq!(PerLight { lights: 4 }.declared_signature().inputs.len(), 9);

    // The handle connects `light_color1` by index and reads `moved1` by index.
    let m = MaterialBuilder::new("per-light");
    let n = m
        .node(PerLight { lights: 2 })
        .light_color(1, m.uniform([0.5, 0.25, 1.0]))
        .named("n");
    m.color(n.moved[1] + n.color);
    let g = m.finish().unwrap();
    let node = g.node(g.find("n").unwrap());
    assert_eq!(node.inputs.keys().collect::<Vec<_>>(), ["light_color1"]);
    compile(&g, &SceneInfo::default()).unwrap();

    // An index past the node's lights names a port it does not have: the linker says which.
    let m = MaterialBuilder::new("per-light");
    let n = m
        .node(PerLight { lights: 2 })
        .light(2, m.uniform([0.0, 0.0, 1.0]))
        .named("n");
    m.color(n.color);
    let e = compile(&m.finish().unwrap(), &SceneInfo::default()).unwrap_err();
    assert!(
        matches!(
            &e,
            crate::CompileError::Graph(GraphError::UnknownInput { node, port, .. })
                if node.id == "n" && port == "light2"
        ),
        "{e}"
    );
}
