//! Standalone validation of one node: a material holding just that node, every required input
//! fed a neutral value, every output observed. Tests run it for each registered kind.

use crate::compile::{CompiledMaterial, compile};
use crate::error::CompileError;
use crate::graph::Graph;
use crate::node::Node;
use crate::signature::{InputDefault, SceneInfo, Stage, TextureDimension};
use crate::std_nodes::Texture;
use crate::types::{Value, ValueType};
use std::sync::Arc;

/// A graph that makes every output of `node` live.
pub fn probe_graph(node: Arc<dyn Node>) -> Graph {
    let signature = node.signature();
    let stage = node.stage();
    let kind = node.kind().to_string();
    let mut g = Graph::new(&format!("probe {kind}"));
    let n = g.add_arc(&kind, node);
    for input in &signature.inputs {
        if input.default != InputDefault::Required {
            continue;
        }
        match input.ty {
            ValueType::Texture2d | ValueType::TextureCube => {
                let dimension = if input.ty == ValueType::TextureCube {
                    TextureDimension::Cube
                } else {
                    TextureDimension::D2
                };
                let t = g.add(
                    &format!("{}_texture", input.name),
                    Texture::new("@checker", dimension, crate::signature::ColorSpace::Linear),
                );
                g.connect(t, n, input.name);
            }
            ty => {
                if let Some(v) = Value::zero(ty) {
                    // Zero vectors would be degenerate for normalizing nodes; probe with a unit axis.
                    let v = match v {
                        Value::Vec3(_) => Value::Vec3([0.0, 0.0, 1.0]),
                        other => other,
                    };
                    g.connect(v, n, input.name);
                }
            }
        }
    }
    g.output("color", Value::Vec4([0.0, 0.0, 0.0, 1.0]));
    for o in &signature.outputs {
        let observable =
            !o.ty.is_resource() && (stage == Stage::Fragment || o.ty.is_interpolatable());
        if observable && o.ty != ValueType::Bool && o.ty != ValueType::Mat3 {
            g.output(&format!("probe_{}", o.name), n.out(o.name));
        }
    }
    g
}

/// Compiles the probe material of `node`.
pub fn validate_node(node: Arc<dyn Node>) -> Result<CompiledMaterial, CompileError> {
    compile(&probe_graph(node), &SceneInfo::default())
}
