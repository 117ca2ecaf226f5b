//! Random well-typed graphs built from every registered node kind: each one must validate in
//! naga and compile with every back end.

use proptest::prelude::*;
use shadeloom_core::back::{self, Target};
use shadeloom_core::types::conversion;
use shadeloom_core::{
    Graph, InputDefault, Node, Options, SceneInfo, Source, Value, ValueType, compile,
};
use std::sync::Arc;

/// Node prototypes: every kind that builds with default options, plus option sets for the
/// kinds that need some.
fn prototypes() -> Vec<Arc<dyn Node>> {
    let registry = shadeloom_techniques::registry();
    let mut out = Vec::new();
    for (kind, doc) in registry.kinds() {
        if doc.is_some()
            && let Ok(n) = registry.create(kind, &Options::new())
        {
            out.push(n);
        }
    }
    let extra: &[(&str, &[(&str, &str)])] = &[
        ("geometry", &[("attribute", "normal")]),
        ("geometry", &[("attribute", "uv0")]),
        ("geometry", &[("attribute", "view_dir")]),
        ("geometry", &[("attribute", "tangent")]),
        ("uniform", &[("type", "vec3")]),
        ("uniform", &[("type", "f32")]),
        ("swizzle", &[("from", "vec4"), ("components", "xyz")]),
        ("math", &[("op", "mix"), ("type", "vec3")]),
        ("math", &[("op", "dot"), ("type", "vec3")]),
        ("math", &[("op", "normalize"), ("type", "vec3")]),
        ("math", &[("op", "divide"), ("type", "vec3")]),
        ("math", &[("op", "divide"), ("type", "f32")]),
        ("math", &[("op", "pow"), ("type", "f32")]),
        ("math", &[("op", "length"), ("type", "vec2")]),
        ("math", &[("op", "cross"), ("type", "vec3")]),
        ("math", &[("op", "clamp01"), ("type", "vec4")]),
        ("combine", &[("type", "vec4")]),
        ("split", &[("type", "vec4")]),
    ];
    for (kind, opts) in extra {
        let mut o = Options::new();
        for (k, v) in *opts {
            o = o.with(k, *v);
        }
        out.push(
            registry
                .create(kind, &o)
                .unwrap_or_else(|e| panic!("{kind}: {e}")),
        );
    }
    out
}

/// A small deterministic generator so one u64 seed is one graph.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        self.0
    }
    fn below(&mut self, n: usize) -> usize {
        (self.next() % n as u64) as usize
    }
}

/// A texture node `tex{i}_{input}` (a node may have several texture inputs: `pbr`).
fn texture_for(g: &mut Graph, ty: ValueType, i: usize, input: &str) -> Source {
    let registry = shadeloom_core::Registry::with_std();
    let dim = if ty == ValueType::TextureCube {
        "cube"
    } else {
        "2d"
    };
    let t = registry
        .create(
            "texture",
            &Options::new()
                .with("source", "@checker")
                .with("dimension", dim),
        )
        .unwrap();
    g.add_arc(&format!("tex{i}_{input}"), t).into()
}

fn random_graph(seed: u64, protos: &[Arc<dyn Node>], size: usize) -> Graph {
    let mut rng = Rng(seed | 1);
    let mut g = Graph::new("random");
    // (source, type) of every numeric output so far.
    let mut outputs: Vec<(Source, ValueType)> = Vec::new();
    for i in 0..size {
        let proto = protos[rng.below(protos.len())].clone();
        let sig = proto.signature();
        let node = g.add_arc(&format!("n{i}"), proto);
        for input in &sig.inputs {
            let candidates: Vec<&(Source, ValueType)> = outputs
                .iter()
                .filter(|(_, t)| conversion(*t, input.ty).is_some())
                .collect();
            let connect = !candidates.is_empty()
                && (input.default == InputDefault::Required || rng.below(3) > 0);
            if connect {
                let (s, _) = candidates[rng.below(candidates.len())].clone();
                g.connect(s, node, input.name);
            } else if input.default == InputDefault::Required {
                let s = match input.ty {
                    ValueType::Texture2d | ValueType::TextureCube => {
                        texture_for(&mut g, input.ty, i, input.name)
                    }
                    ty => Value::zero(ty)
                        .map(Source::Value)
                        .unwrap_or(Source::Value(Value::F32(0.0))),
                };
                g.connect(s, node, input.name);
            }
        }
        let vertex = proto_stage_is_vertex(&g, node);
        for o in &sig.outputs {
            // Vertex-stage mat3/bool outputs cannot cross to the fragment stage.
            if !o.ty.is_resource() && (!vertex || o.ty.is_interpolatable()) {
                outputs.push((node.out(o.name), o.ty));
            }
        }
    }
    // The color is the last vec4/vec3/f32 output; every output is observed so nothing is dead.
    let color = outputs
        .iter()
        .rev()
        .find(|(_, t)| matches!(t, ValueType::Vec4 | ValueType::Vec3 | ValueType::F32))
        .map(|(s, _)| s.clone())
        .unwrap_or(Source::Value(Value::Vec3([0.0; 3])));
    g.output("color", color);
    for (k, (s, t)) in outputs.iter().enumerate() {
        if *t != ValueType::Bool && *t != ValueType::Mat3 {
            g.output(&format!("observe{k:04}"), s.clone());
        }
    }
    g
}

fn proto_stage_is_vertex(g: &Graph, node: shadeloom_core::NodeRef) -> bool {
    g.node(node).node.stage() == shadeloom_core::Stage::Vertex
}

proptest! {
    // PROPTEST_CASES raises the count for a longer hunt.
    #![proptest_config(ProptestConfig::with_cases(
        std::env::var("PROPTEST_CASES").ok().and_then(|v| v.parse().ok()).unwrap_or(64)
    ))]

    #[test]
    fn random_well_typed_graphs_compile_everywhere(seed in any::<u64>(), size in 1usize..24) {
        let protos = prototypes();
        let g = random_graph(seed, &protos, size);
        let m = match compile(&g, &SceneInfo::default()) {
            Ok(m) => m,
            // A vertex-stage node reading a fragment-stage output is a typed error, not a bug.
            Err(shadeloom_core::CompileError::Graph(shadeloom_core::GraphError::StageMismatch { .. })) => return Ok(()),
            Err(e) => panic!("seed {seed} size {size}: {e}"),
        };
        for target in Target::ALL {
            back::write(&m, target).unwrap_or_else(|e| panic!("seed {seed}: {target:?}: {e}\n{}", m.wgsl));
        }
    }
}
