//! The linker: specialization to the scene, canonical iterative topological order from the
//! material outputs (dead nodes never visited), cycle detection, parameter and type checks, and
//! stage assignment. Its result, [`Linked`], is what the emitter writes out.

use crate::error::{GraphError, NodeAt};
use crate::graph::{COLOR_OUTPUT, Graph, Source};
use crate::node::Node;
use crate::scene::{Diagnostic, LightKind, Scene};
use crate::signature::{InputDefault, SceneInfo, Signature, Stage};
use crate::types::{Conversion, ValueType, conversion};
use std::sync::Arc;

mod checks;
mod scene_notes;
mod select;

pub(crate) use checks::{
    check_color_output, check_input, check_output, check_param, consumer_of, find_cycle, list,
    material_output, missing_color_output, output_index, unknown_output,
};
pub use select::{
    Candidate, Choice, SelectError, Selection, VariantCost, VariantRow, VariantTable,
    select_variants,
};

/// Where a live node input gets its value.
#[derive(Debug, Clone)]
pub(crate) enum Feed {
    /// Output `port` (index into the source's outputs) of live node `node` (topological index).
    Node {
        node: usize,
        port: usize,
        conversion: Conversion,
    },
    Value(crate::types::Value, Conversion),
    Builtin(crate::signature::Builtin, Conversion),
}

/// A node that reaches a material output, in topological order.
#[derive(Debug, Clone)]
pub(crate) struct LiveNode {
    pub node: Arc<dyn Node>,
    pub signature: Signature,
    pub stage: Stage,
    /// One feed per signature input, in signature order.
    pub feeds: Vec<Feed>,
    /// Parameter values (overrides or defaults), in signature order.
    pub params: Vec<crate::types::ParamValue>,
    /// Per parameter: a compile-time constant of the scene (a literal, not a uniform field).
    pub constant: Vec<bool>,
}

/// A checked graph holding only live nodes, dependencies before dependents.
#[derive(Debug, Clone)]
pub struct Linked {
    pub(crate) name: String,
    pub(crate) nodes: Vec<LiveNode>,
    /// Material outputs by name (sorted), with the feed and its type.
    pub(crate) outputs: Vec<(String, Feed, ValueType)>,
    /// Shared with every source map emitted from this link (a clone is a reference count).
    pub(crate) ids: std::sync::Arc<[NodeAt]>,
    pub(crate) scene: SceneInfo,
    /// The kind of each frame light, when the scene says (`None`: each light's `w` decides
    /// at run time).
    pub(crate) light_kinds: Option<Vec<LightKind>>,
    /// What specialization to the scene did, in emission order.
    pub(crate) diagnostics: Vec<Diagnostic>,
    /// Where the first output was written, for errors about the outputs as a whole.
    pub(crate) outputs_location: Option<crate::location::Location>,
}

impl Linked {
    /// Number of live nodes.
    pub fn len(&self) -> usize {
        self.nodes.len()
    }
    pub fn is_empty(&self) -> bool {
        self.nodes.is_empty()
    }
    /// Ids of the live nodes in emission order.
    pub fn live_ids(&self) -> impl Iterator<Item = &str> {
        self.ids.iter().map(|n| n.id.as_str())
    }
    /// Folds, fallbacks and constants of the specialization, node by node.
    pub fn diagnostics(&self) -> &[Diagnostic] {
        &self.diagnostics
    }
}

fn at(graph: &Graph, index: usize) -> NodeAt {
    NodeAt::of(&graph.nodes[index])
}

/// Links `graph` for a scene known only by its mesh.
pub fn link(graph: &Graph, scene: &SceneInfo) -> Result<Linked, GraphError> {
    link_in(graph, &Scene::from(scene))
}

/// Links `graph` for `scene`: every node reached is first offered the scene
/// ([`Node::specialize_in`]); what it folds or falls back to is a [`Diagnostic`].
pub fn link_in(graph: &Graph, scene: &Scene) -> Result<Linked, GraphError> {
    if let Some(id) = graph.duplicate_ids.first() {
        return Err(GraphError::DuplicateId { id: id.clone() });
    }
    check_color_output(graph.outputs.keys().map(String::as_str))?;
    let count = graph.nodes.len();
    // Specialized instances and their signatures are made on first visit only: dead nodes
    // cost nothing.
    let mut instance: Vec<Option<Instance>> = vec![None; count];
    let mut visit_state = vec![Visit::New; count];
    let mut topo_index = vec![usize::MAX; count];
    let mut order: Vec<usize> = Vec::new();

    // Children of a node in signature-input order; the source of an unknown input is an error.
    // Ports are known by the unspecialized signature: a specialization may drop inputs, whose
    // sources are then not visited.
    let children =
        |index: usize, base: &Signature, signature: &Signature| -> Result<Vec<usize>, GraphError> {
            let gn = &graph.nodes[index];
            let known = union_names(
                base.inputs.iter().map(|i| i.name),
                signature.inputs.iter().map(|i| i.name),
            );
            for port in gn.inputs.keys() {
                check_input(|| at(graph, index), gn.node.kind(), port, &known)?;
            }
            let mut out = Vec::new();
            for spec in &signature.inputs {
                if let Some(Source::Output { node, .. }) = gn.inputs.get(spec.name) {
                    out.push(node.index());
                }
            }
            Ok(out)
        };

    let mut roots: Vec<usize> = Vec::new();
    for source in graph.outputs.values() {
        if let Source::Output { node, .. } = source {
            roots.push(node.index());
        }
    }

    // Iterative depth-first post-order: (node, its children, next child).
    let mut stack: Vec<(usize, Vec<usize>, usize)> = Vec::new();
    for root in roots {
        if root >= count {
            continue;
        }
        if visit_state[root] == Visit::Done {
            continue;
        }
        push(
            graph,
            scene,
            root,
            &mut instance,
            &mut visit_state,
            &mut stack,
            &children,
        )?;
        while let Some(top) = stack.last_mut() {
            let (node, kids, next) = (top.0, &top.1, &mut top.2);
            if *next < kids.len() {
                let child = kids[*next];
                *next += 1;
                if child >= count {
                    continue;
                }
                match visit_state[child] {
                    Visit::Done => {}
                    Visit::OnStack => {
                        let start = stack.iter().position(|(n, _, _)| *n == child).unwrap_or(0);
                        let mut nodes: Vec<String> = stack[start..]
                            .iter()
                            .map(|(n, _, _)| graph.nodes[*n].id.clone())
                            .collect();
                        nodes.push(graph.nodes[child].id.clone());
                        return Err(GraphError::Cycle { nodes });
                    }
                    Visit::New => push(
                        graph,
                        scene,
                        child,
                        &mut instance,
                        &mut visit_state,
                        &mut stack,
                        &children,
                    )?,
                }
            } else {
                visit_state[node] = Visit::Done;
                topo_index[node] = order.len();
                order.push(node);
                stack.pop();
            }
        }
    }

    let mut live: Vec<LiveNode> = Vec::with_capacity(order.len());
    let mut diagnostics = Vec::new();
    let ids: Vec<NodeAt> = order.iter().map(|&i| at(graph, i)).collect();
    for &index in &order {
        let Instance {
            node,
            signature,
            base,
            note,
        } = instance[index]
            .take()
            .expect("visited nodes are instantiated");
        let base = base.as_ref().unwrap_or(&signature);
        diagnostics.extend(note);
        let gn = &graph.nodes[index];
        let mut feeds = Vec::with_capacity(signature.inputs.len());
        for spec in &signature.inputs {
            let feed = match gn.inputs.get(spec.name) {
                Some(source) => resolve(
                    graph,
                    &live,
                    &topo_index,
                    source,
                    |from, from_port, ty| GraphError::TypeMismatch {
                        from,
                        from_port,
                        from_type: ty,
                        to: at(graph, index),
                        to_port: spec.name.to_string(),
                        to_type: spec.ty,
                    },
                    spec.ty,
                    &|| consumer_of(&gn.id, spec.name),
                )?,
                None => match &spec.default {
                    InputDefault::Required => {
                        return Err(GraphError::MissingInput {
                            node: at(graph, index),
                            port: spec.name.to_string(),
                            ty: spec.ty,
                        });
                    }
                    InputDefault::Value(v) => {
                        let c = conversion(v.ty(), spec.ty).ok_or_else(|| GraphError::BadNode {
                            node: at(graph, index),
                            message: format!("default of input `{}` is not {}", spec.name, spec.ty),
                        })?;
                        Feed::Value(v.clone(), c)
                    }
                    InputDefault::Builtin(b) => {
                        let c = conversion(b.ty(), spec.ty).ok_or_else(|| GraphError::BadNode {
                            node: at(graph, index),
                            message: format!("default of input `{}` is not {}", spec.name, spec.ty),
                        })?;
                        Feed::Builtin(*b, c)
                    }
                },
            };
            if let Feed::Value(v, _) = &feed
                && !v.is_finite()
            {
                return Err(GraphError::NonFiniteConstant {
                    node: at(graph, index),
                    port: spec.name.to_string(),
                });
            }
            feeds.push(feed);
        }
        let known = union_names(
            base.params.iter().map(|p| p.name),
            signature.params.iter().map(|p| p.name),
        );
        for name in gn.params.keys() {
            check_param(|| at(graph, index), node.kind(), name, &known)?;
        }
        let mut params = Vec::with_capacity(signature.params.len());
        let mut constant = Vec::with_capacity(signature.params.len());
        for spec in &signature.params {
            let declared = scene.constant(&gn.id, spec.name, base.params.len() == 1);
            let value = match declared {
                Some(crate::scene::Constant::Value(v)) => crate::types::ParamValue(v.clone()),
                _ => gn.params.get(spec.name).unwrap_or(&spec.default).clone(),
            };
            constant.push(declared.is_some() && scene_notes::foldable(spec.ty));
            let expected = spec.ty.float_count();
            if value.0.len() != expected {
                return Err(GraphError::BadParamValue {
                    node: at(graph, index),
                    param: spec.name.to_string(),
                    ty: spec.ty,
                    expected,
                    got: value.0.len(),
                });
            }
            if value.0.iter().any(|x| !x.is_finite()) {
                return Err(GraphError::NonFiniteParam {
                    node: at(graph, index),
                    param: spec.name.to_string(),
                });
            }
            params.push(value);
        }
        for output in &signature.outputs {
            if output.ty.is_resource() && !signature.resources.iter().any(|r| r.name == output.name)
            {
                return Err(GraphError::UnboundResource {
                    node: at(graph, index),
                    port: output.name.to_string(),
                    ty: output.ty,
                });
            }
        }
        let stage = node.stage();
        if stage == Stage::Vertex {
            for (spec, feed) in signature.inputs.iter().zip(&feeds) {
                if let Feed::Node { node: source, .. } = feed
                    && live[*source].stage == Stage::Fragment
                {
                    return Err(GraphError::StageMismatch {
                        node: at(graph, index),
                        port: spec.name.to_string(),
                        source_node: ids[*source].clone(),
                    });
                }
            }
        }
        live.push(LiveNode {
            node,
            signature,
            stage,
            feeds,
            params,
            constant,
        });
    }

    // Vertex-stage outputs read by the fragment stage must be interpolatable.
    for consumer in &live {
        if consumer.stage == Stage::Fragment {
            for feed in &consumer.feeds {
                check_crossing(&live, &ids, feed)?;
            }
        }
    }

    let mut outputs = Vec::new();
    for (name, source) in &graph.outputs {
        let feed = resolve_any(graph, &live, &topo_index, source, &|| material_output(name))?;
        let ty = feed_type(&live, &feed);
        let allowed = if name == COLOR_OUTPUT {
            matches!(ty, ValueType::Vec4 | ValueType::Vec3 | ValueType::F32)
        } else {
            !ty.is_resource()
        };
        if !allowed {
            return Err(GraphError::BadOutputType {
                output: name.clone(),
                ty,
                location: graph.output_location(name).cloned(),
            });
        }
        check_crossing(&live, &ids, &feed)?;
        outputs.push((name.clone(), feed, ty));
    }

    diagnostics.extend(scene_notes::notes(graph, scene, &live, &ids, &topo_index));
    Ok(Linked {
        name: graph.name.clone(),
        nodes: live,
        outputs,
        ids: ids.into(),
        scene: scene.mesh.clone(),
        light_kinds: scene.lights.clone(),
        diagnostics,
        outputs_location: graph
            .outputs
            .keys()
            .find_map(|name| graph.output_location(name))
            .cloned(),
    })
}

/// Lists a node's input sources in signature order (unspecialized and specialized signature).
type ChildrenOf<'a> = dyn Fn(usize, &Signature, &Signature) -> Result<Vec<usize>, GraphError> + 'a;

/// A visited node: its specialized instance and signature, the unspecialized signature (which
/// names the ports the graph may connect) and the specialization's diagnostic.
#[derive(Debug, Clone)]
struct Instance {
    node: Arc<dyn Node>,
    signature: Signature,
    /// The signature before specialization, where it differs (most nodes keep theirs).
    base: Option<Signature>,
    note: Option<Diagnostic>,
}

fn union_names<'a>(
    a: impl Iterator<Item = &'a str>,
    b: impl Iterator<Item = &'a str>,
) -> Vec<&'a str> {
    let mut names: Vec<&str> = a.collect();
    for n in b {
        if !names.contains(&n) {
            names.push(n);
        }
    }
    names
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Visit {
    New,
    OnStack,
    Done,
}

#[allow(clippy::too_many_arguments)]
fn push(
    graph: &Graph,
    scene: &Scene,
    index: usize,
    instance: &mut [Option<Instance>],
    state: &mut [Visit],
    stack: &mut Vec<(usize, Vec<usize>, usize)>,
    children: &ChildrenOf,
) -> Result<(), GraphError> {
    let original = &graph.nodes[index].node;
    let base = original.signature();
    let cx = scene_notes::context(graph, scene, index, &base);
    let instance_of = match original.specialize_in(&cx) {
        Some(special) => {
            let node: Arc<dyn Node> = Arc::from(special.node);
            let signature = node.signature();
            let note = Diagnostic::new(Some(at(graph, index)), special.kind, special.reason);
            Instance {
                node,
                signature,
                base: Some(base),
                note: Some(note),
            }
        }
        None => Instance {
            node: original.clone(),
            signature: base,
            base: None,
            note: None,
        },
    };
    let base = instance_of.base.as_ref().unwrap_or(&instance_of.signature);
    let kids = children(index, base, &instance_of.signature)?;
    instance[index] = Some(instance_of);
    state[index] = Visit::OnStack;
    stack.push((index, kids, 0));
    Ok(())
}

fn output_of<'a>(
    graph: &Graph,
    live: &'a [LiveNode],
    topo_index: &[usize],
    consumer: &dyn Fn() -> String,
    source_graph_index: usize,
    port: &Option<String>,
) -> Result<(usize, usize, &'a crate::signature::OutputSpec), GraphError> {
    let unknown = || GraphError::UnknownOutput {
        consumer: consumer(),
        node: NodeAt {
            id: format!("#{source_graph_index}"),
            location: None,
        },
        port: port.clone().unwrap_or_default(),
        known: "none (the handle belongs to another graph)".into(),
        suggestion: None,
    };
    let t = *topo_index.get(source_graph_index).ok_or_else(unknown)?;
    let source = live.get(t).ok_or_else(unknown)?;
    let outputs = &source.signature.outputs;
    // The error's words (and the node's id and location) are built only when it fails: this
    // runs for every connection of the graph.
    let pi = match output_index(port.as_deref(), outputs.iter().map(|o| o.name)) {
        Some(pi) => pi,
        None => {
            let known: Vec<&str> = outputs.iter().map(|o| o.name).collect();
            return Err(unknown_output(
                &consumer(),
                &at(graph, source_graph_index),
                port.as_deref(),
                &known,
            ));
        }
    };
    Ok((t, pi, &outputs[pi]))
}

#[allow(clippy::too_many_arguments)]
fn resolve(
    graph: &Graph,
    live: &[LiveNode],
    topo_index: &[usize],
    source: &Source,
    mismatch: impl Fn(NodeAt, String, ValueType) -> GraphError,
    want: ValueType,
    consumer: &dyn Fn() -> String,
) -> Result<Feed, GraphError> {
    let constant = |ty: ValueType, what: String| -> Result<Conversion, GraphError> {
        conversion(ty, want).ok_or_else(|| {
            mismatch(
                NodeAt {
                    id: what,
                    location: None,
                },
                "value".into(),
                ty,
            )
        })
    };
    match source {
        Source::Output { node, port } => {
            let index = node.index();
            let (t, pi, spec) = output_of(graph, live, topo_index, consumer, index, port)?;
            let c = conversion(spec.ty, want)
                .ok_or_else(|| mismatch(at(graph, index), spec.name.to_string(), spec.ty))?;
            Ok(Feed::Node {
                node: t,
                port: pi,
                conversion: c,
            })
        }
        Source::Value(v) => Ok(Feed::Value(
            v.clone(),
            constant(v.ty(), "(constant)".into())?,
        )),
        Source::Builtin(b) => Ok(Feed::Builtin(
            *b,
            constant(b.ty(), format!("(builtin {})", b.name()))?,
        )),
    }
}

fn resolve_any(
    graph: &Graph,
    live: &[LiveNode],
    topo_index: &[usize],
    source: &Source,
    consumer: &dyn Fn() -> String,
) -> Result<Feed, GraphError> {
    match source {
        Source::Output { node, port } => {
            let (t, pi, _) = output_of(graph, live, topo_index, consumer, node.index(), port)?;
            Ok(Feed::Node {
                node: t,
                port: pi,
                conversion: Conversion::Identity,
            })
        }
        Source::Value(v) => Ok(Feed::Value(v.clone(), Conversion::Identity)),
        Source::Builtin(b) => Ok(Feed::Builtin(*b, Conversion::Identity)),
    }
}

pub(crate) fn feed_type(live: &[LiveNode], feed: &Feed) -> ValueType {
    match feed {
        Feed::Node { node, port, .. } => live[*node].signature.outputs[*port].ty,
        Feed::Value(v, _) => v.ty(),
        Feed::Builtin(b, _) => b.ty(),
    }
}

fn check_crossing(live: &[LiveNode], ids: &[NodeAt], feed: &Feed) -> Result<(), GraphError> {
    if let Feed::Node { node, port, .. } = feed {
        let source = &live[*node];
        let spec = &source.signature.outputs[*port];
        if source.stage == Stage::Vertex && !spec.ty.is_interpolatable() {
            return Err(GraphError::NotInterpolatable {
                node: ids[*node].clone(),
                port: spec.name.to_string(),
                ty: spec.ty,
            });
        }
    }
    Ok(())
}
