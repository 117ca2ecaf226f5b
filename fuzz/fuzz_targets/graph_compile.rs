//! Graph construction and compilation from `arbitrary` choices: registered kinds, options
//! from the vocabulary the nodes use, connections to earlier nodes' ports, builtins and
//! constants. Every compile either succeeds (and then naga has validated the WGSL) or fails
//! with a typed error; never a panic.
#![no_main]

use arbitrary::{Result, Unstructured};
use libfuzzer_sys::fuzz_target;
use shadeloom_core::{Builtin, Graph, OptionValue, Options, Registry, SceneInfo, Source, Value};
use std::sync::OnceLock;

const KEYS: [&str; 12] = [
    "op", "type", "source", "dimension", "color_space", "order", "space", "encoding", "channel",
    "mode", "multibounce", "components",
];
const WORDS: [&str; 16] = [
    "add", "multiply", "mix", "f32", "vec2", "vec3", "vec4", "2d", "cube", "srgb", "linear",
    "@checker", "tangent", "xyz", "vertex", "texture",
];
const BUILTINS: [Builtin; 6] = [
    Builtin::POSITION,
    Builtin::NORMAL,
    Builtin::UV0,
    Builtin::ViewDir,
    Builtin::COLOR,
    Builtin::LightDir(0),
];

fn option(u: &mut Unstructured) -> Result<OptionValue> {
    Ok(match u.int_in_range(0..=2)? {
        0 => OptionValue::Text(u.choose(&WORDS)?.to_string()),
        1 => OptionValue::Number(f64::from(u.int_in_range(0..=4u8)?)),
        _ => OptionValue::Bool(u.arbitrary()?),
    })
}

fn build(u: &mut Unstructured, registry: &Registry) -> Result<Graph> {
    let kinds: Vec<&str> = registry.kinds().filter(|(_, d)| d.is_some()).map(|(k, _)| k).collect();
    let mut g = Graph::new("fuzz");
    let mut made = Vec::new();
    for i in 0..u.int_in_range(1..=12)? {
        let kind = *u.choose(&kinds)?;
        let mut options = Options::new();
        for _ in 0..u.int_in_range(0..=3)? {
            options = options.with(u.choose(&KEYS)?, option(u)?);
        }
        let Ok(node) = registry.create(kind, &options) else {
            continue;
        };
        let r = g.add_arc(&format!("n{i}"), node);
        let inputs: Vec<String> = g.node(r).node.signature().inputs.iter().map(|s| s.name.to_string()).collect();
        for port in inputs {
            let source: Source = match u.int_in_range(0..=3)? {
                0 => continue,
                1 if !made.is_empty() => {
                    let from = *u.choose(&made)?;
                    let outs: Vec<String> = g.node(from).node.signature().outputs.iter().map(|o| o.name.to_string()).collect();
                    match u.choose(&outs) {
                        Ok(p) => from.out(p),
                        Err(_) => continue,
                    }
                }
                2 => Source::Builtin(*u.choose(&BUILTINS)?),
                _ => Source::Value(Value::F32(u.arbitrary::<f32>()?)),
            };
            g.connect(source, r, &port);
        }
        made.push(r);
    }
    if let Some(last) = made.last() {
        g.output("color", *last);
    }
    Ok(g)
}

fuzz_target!(|data: &[u8]| {
    static REGISTRY: OnceLock<Registry> = OnceLock::new();
    let registry = REGISTRY.get_or_init(shadeloom_techniques::registry);
    let mut u = Unstructured::new(data);
    if let Ok(graph) = build(&mut u, registry) {
        let _ = shadeloom_core::compile(&graph, &SceneInfo::default());
    }
});
