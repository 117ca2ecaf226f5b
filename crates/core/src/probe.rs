//! Probes. Standalone validation of one node ([`probe_graph`], [`validate_node`]): a material
//! holding just that node, every required input fed a neutral value, every output observed;
//! tests run it for each registered kind. And the probe of one port of a material
//! ([`probe_port`], `--probe NODE[.PORT]`): the material with that value's picture
//! ([`crate::visualize`]) as its colour, compiled like any material, so it works for every host
//! and target, and whatever does not feed the port is pruned.

use crate::compile::{CompiledMaterial, compile};
use crate::error::CompileError;
use crate::graph::Graph;
use crate::location::NodeAt;
use crate::node::Node;
use crate::signature::{InputDefault, OutputSpec, SceneInfo, Stage, TextureDimension};
use crate::std_nodes::Texture;
use crate::suggest::{closest, did_you_mean};
use crate::types::{Value, ValueType};
use crate::visualize::{View, Visualize};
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

/// A port to probe: `NODE` (its first output) or `NODE.PORT`, as `--probe` takes it.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct PortRef {
    pub node: String,
    pub port: Option<String>,
}

impl PortRef {
    /// Parses `NODE[.PORT]` against `graph`: the part after the last `.` is a port unless the
    /// whole text is a node id (ids may hold dots).
    pub fn parse(text: &str, graph: &Graph) -> PortRef {
        match text.rsplit_once('.') {
            Some((node, port)) if graph.find(text).is_none() && !port.is_empty() => PortRef {
                node: node.to_string(),
                port: Some(port.to_string()),
            },
            _ => PortRef {
                node: text.to_string(),
                port: None,
            },
        }
    }
}

impl std::fmt::Display for PortRef {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match &self.port {
            Some(p) => write!(f, "{}.{p}", self.node),
            None => write!(f, "{}", self.node),
        }
    }
}

/// Why a port cannot be probed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ProbeError {
    #[error("no node `{node}` to probe{}; nodes: {known}", did_you_mean(.suggestion))]
    UnknownNode {
        node: String,
        known: String,
        suggestion: Option<String>,
    },
    #[error("{node} has no output `{port}` to probe{}; outputs: {known}", did_you_mean(.suggestion))]
    UnknownPort {
        node: NodeAt,
        port: String,
        known: String,
        suggestion: Option<String>,
    },
    #[error("{node}: output `{port}` is {ty}, which has no picture (probe a vector or a scalar)")]
    NoPicture {
        node: NodeAt,
        port: String,
        ty: ValueType,
    },
    #[error(
        "{node}: output `{port}` ({ty}) cannot be shown as `{view}`; it can be shown as {known}"
    )]
    BadView {
        node: NodeAt,
        port: String,
        ty: ValueType,
        view: &'static str,
        known: String,
    },
}

/// What a probe shows: the port, its type, the view and (for scalars) the range.
#[derive(Debug, Clone)]
pub struct Probed {
    /// The material whose `color` is the probed value's picture; everything that does not feed
    /// the port is dead and pruned by the linker as usual.
    pub graph: Graph,
    pub node: NodeAt,
    pub port: String,
    pub ty: ValueType,
    pub view: View,
    pub range: [f32; 2],
}

impl Probed {
    /// One line for people: what is on screen and how to read it.
    pub fn legend(&self) -> String {
        let how = match self.view {
            View::Direction => "0.5 + 0.5 n (+X red, +Y green, +Z blue)".to_string(),
            View::Color => "the value as colour".to_string(),
            View::Uv => format!(
                "red = fract(u), green = fract(v), blue = checker of {} cells per unit",
                crate::visualize::CHECKER_CELLS
            ),
            View::Scalar => format!(
                "colour map from {} (violet) to {} (yellow), clamped",
                self.range[0], self.range[1]
            ),
        };
        format!(
            "probe: {}.{} ({}) shown as {}: {how}",
            self.node,
            self.port,
            self.ty,
            self.view.name()
        )
    }
}

/// `graph` with its outputs replaced by a single `color`: the picture of `target`'s value under
/// `view` (the type's default view when `None`; a port declared unit-length, or named like a
/// normal or a direction, defaults to [`View::Direction`]). `range` maps scalars.
pub fn probe_port(
    graph: &Graph,
    target: &PortRef,
    view: Option<View>,
    range: [f32; 2],
) -> Result<Probed, ProbeError> {
    let Some(node_ref) = graph.find(&target.node) else {
        let ids: Vec<&str> = graph.nodes().map(|(_, n)| n.id.as_str()).collect();
        return Err(ProbeError::UnknownNode {
            node: target.node.clone(),
            suggestion: closest(&target.node, ids.iter().copied()).map(str::to_string),
            known: ids.join(", "),
        });
    };
    let node = graph.node(node_ref);
    let at = NodeAt::of(node);
    let signature = node.node.signature();
    let outputs: Vec<&OutputSpec> = signature.outputs.iter().collect();
    let spec = match &target.port {
        None => outputs.first().copied(),
        Some(p) => outputs.iter().find(|o| o.name == p).copied(),
    };
    let Some(spec) = spec else {
        let names: Vec<&str> = outputs.iter().map(|o| o.name).collect();
        let port = target.port.clone().unwrap_or_default();
        return Err(ProbeError::UnknownPort {
            node: at,
            suggestion: closest(&port, names.iter().copied()).map(str::to_string),
            port,
            known: names.join(", "),
        });
    };
    let views = View::for_type(spec.ty);
    if views.is_empty() {
        return Err(ProbeError::NoPicture {
            node: at,
            port: spec.name.to_string(),
            ty: spec.ty,
        });
    }
    let looks_like_direction = spec.unit
        || ["normal", "dir", "tangent", "bitangent"]
            .iter()
            .any(|w| spec.name.contains(w));
    let view = match view {
        Some(v) if views.contains(&v) => v,
        Some(v) => {
            return Err(ProbeError::BadView {
                node: at,
                port: spec.name.to_string(),
                ty: spec.ty,
                view: v.name(),
                known: views
                    .iter()
                    .map(|v| v.name())
                    .collect::<Vec<_>>()
                    .join(", "),
            });
        }
        None if looks_like_direction && views.contains(&View::Direction) => View::Direction,
        None => views[0],
    };
    let mut probed = graph.clone();
    probed.name = format!("{} (probe {}.{})", graph.name, target.node, spec.name);
    probed.outputs.clear();
    let visualize = Visualize::new(view, spec.ty).expect("a view of the type");
    let mut id = format!("probe_{}", target.node);
    while probed.find(&id).is_some() {
        id.push('_');
    }
    let shown = probed.add(&id, visualize);
    probed.connect(node_ref.out(spec.name), shown, "value");
    if view == View::Scalar {
        probed.set_param(shown, "range", range);
    }
    probed.output(crate::graph::COLOR_OUTPUT, shown);
    Ok(Probed {
        graph: probed,
        node: at,
        port: spec.name.to_string(),
        ty: spec.ty,
        view,
        range,
    })
}
