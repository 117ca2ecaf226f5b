//! The material graph: node instances with ids, connections, parameter overrides and named
//! outputs, plus subgraphs (named groups usable as one node). This is also the Rust builder:
//! nodes are addressed by [`NodeRef`] handles, never by strings.

use crate::node::Node;
use crate::signature::Builtin;
use crate::types::{ParamValue, Value};
use rustc_hash::FxHashMap;
use std::collections::BTreeMap;
use std::sync::Arc;

/// Handle of a node in one [`Graph`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct NodeRef(pub(crate) u32);

impl NodeRef {
    /// A named output of the node.
    pub fn out(self, port: &str) -> Source {
        Source::Output {
            node: self,
            port: Some(port.to_string()),
        }
    }
    pub fn index(self) -> usize {
        self.0 as usize
    }
}

/// What feeds an input or a material output.
#[derive(Debug, Clone, PartialEq)]
pub enum Source {
    /// An output of a node; `None` = its first output.
    Output { node: NodeRef, port: Option<String> },
    /// An inline constant.
    Value(Value),
    /// A pipeline builtin.
    Builtin(Builtin),
}

impl From<NodeRef> for Source {
    fn from(node: NodeRef) -> Self {
        Source::Output { node, port: None }
    }
}
impl From<Value> for Source {
    fn from(v: Value) -> Self {
        Source::Value(v)
    }
}
impl From<Builtin> for Source {
    fn from(b: Builtin) -> Self {
        Source::Builtin(b)
    }
}
impl From<f32> for Source {
    fn from(x: f32) -> Self {
        Source::Value(Value::F32(x))
    }
}
impl From<[f32; 3]> for Source {
    fn from(v: [f32; 3]) -> Self {
        Source::Value(Value::Vec3(v))
    }
}
impl From<[f32; 4]> for Source {
    fn from(v: [f32; 4]) -> Self {
        Source::Value(Value::Vec4(v))
    }
}

/// Where a node was written (kept beside the node it locates).
pub use crate::location::Location;
use crate::location::NodeAt;

impl NodeAt {
    /// `node` of a graph, with its RON position when it has one.
    pub fn of(node: &GraphNode) -> NodeAt {
        NodeAt {
            id: node.id.clone(),
            location: node.location.clone(),
        }
    }
}

#[derive(Debug, Clone)]
pub struct GraphNode {
    pub id: String,
    pub node: Arc<dyn Node>,
    pub inputs: BTreeMap<String, Source>,
    pub params: BTreeMap<String, ParamValue>,
    pub location: Option<Location>,
}

/// The environment image a material file names (RON `environment: "sky.hdr"`): an equirect
/// Radiance HDR or OpenEXR file, its path relative to the material file, from which a host that
/// has no scene environment of its own bakes the environment roles (`@environment`,
/// `@irradiance`, `@specular`, `@specular_ggx`, `@dfg`). Nothing in the graph's shader depends
/// on it.
#[derive(Debug, Clone, PartialEq)]
pub struct EnvironmentSource {
    /// As written in the file.
    pub path: String,
    /// Where the file names it, for errors about the image.
    pub location: Option<Location>,
}

/// A material graph.
#[derive(Debug, Clone, Default)]
pub struct Graph {
    pub name: String,
    /// The environment image the material names, if any ([`EnvironmentSource`]).
    pub environment: Option<EnvironmentSource>,
    pub(crate) nodes: Vec<GraphNode>,
    pub(crate) outputs: BTreeMap<String, Source>,
    /// Where each material output was declared (RON files).
    output_locations: BTreeMap<String, Location>,
    /// Ids added twice (reported by the linker; the RON loader reports them with a location).
    pub(crate) duplicate_ids: Vec<String>,
    by_id: FxHashMap<String, NodeRef>,
}

/// The output every material must have: the fragment color (`vec4`, or `vec3` with alpha 1).
pub const COLOR_OUTPUT: &str = "color";

impl Graph {
    pub fn new(name: &str) -> Self {
        Graph {
            name: name.to_string(),
            ..Default::default()
        }
    }

    /// Adds a node under `id` (ids name nodes in errors, reflection and saved files).
    pub fn add(&mut self, id: &str, node: impl Node + 'static) -> NodeRef {
        self.add_arc(id, Arc::new(node))
    }

    pub fn add_arc(&mut self, id: &str, node: Arc<dyn Node>) -> NodeRef {
        let r = NodeRef(self.nodes.len() as u32);
        if self.by_id.insert(id.to_string(), r).is_some() {
            self.duplicate_ids.push(id.to_string());
        }
        self.nodes.push(GraphNode {
            id: id.to_string(),
            node,
            inputs: BTreeMap::new(),
            params: BTreeMap::new(),
            location: None,
        });
        r
    }

    /// Connects `source` to input `port` of `node` (replacing an earlier connection).
    pub fn connect(&mut self, source: impl Into<Source>, node: NodeRef, port: &str) -> &mut Self {
        if let Some(n) = self.nodes.get_mut(node.index()) {
            n.inputs.insert(port.to_string(), source.into());
        }
        self
    }

    /// Overrides the default of a parameter.
    pub fn set_param(
        &mut self,
        node: NodeRef,
        name: &str,
        value: impl Into<ParamValue>,
    ) -> &mut Self {
        if let Some(n) = self.nodes.get_mut(node.index()) {
            n.params.insert(name.to_string(), value.into());
        }
        self
    }

    /// Puts `with` in `node`'s place, its id, inputs and parameters kept (a variant of the
    /// same kind; see [`Graph::clear_wiring`] for another kind).
    pub fn replace_node(&mut self, node: NodeRef, with: Arc<dyn Node>) -> &mut Self {
        if let Some(n) = self.nodes.get_mut(node.index()) {
            n.node = with;
        }
        self
    }

    /// Removes `node`'s connections and parameter overrides (before it is wired anew).
    pub fn clear_wiring(&mut self, node: NodeRef) -> &mut Self {
        if let Some(n) = self.nodes.get_mut(node.index()) {
            n.inputs.clear();
            n.params.clear();
        }
        self
    }

    /// Declares a material output (`"color"` is the one every material needs).
    pub fn output(&mut self, name: &str, source: impl Into<Source>) -> &mut Self {
        self.outputs.insert(name.to_string(), source.into());
        self
    }

    /// Gives `node` the id `id` (the fluent builder's `.named`); an id another node has is
    /// reported by the linker as a duplicate, as with [`Graph::add`].
    pub(crate) fn rename(&mut self, node: NodeRef, id: &str) {
        let Some(n) = self.nodes.get_mut(node.index()) else {
            return;
        };
        if self.by_id.get(&n.id) == Some(&node) {
            self.by_id.remove(&n.id);
        }
        n.id = id.to_string();
        if self.by_id.insert(id.to_string(), node).is_some() {
            self.duplicate_ids.push(id.to_string());
        }
    }

    pub fn set_location(&mut self, node: NodeRef, location: Location) {
        if let Some(n) = self.nodes.get_mut(node.index()) {
            n.location = Some(location);
        }
    }

    /// Records where material output `name` was declared (the RON loader does), so that
    /// errors about the output name its place.
    pub fn set_output_location(&mut self, name: &str, location: Location) {
        self.output_locations.insert(name.to_string(), location);
    }

    /// Where material output `name` was declared, when the graph came from a RON file.
    pub fn output_location(&self, name: &str) -> Option<&Location> {
        self.output_locations.get(name)
    }

    pub fn find(&self, id: &str) -> Option<NodeRef> {
        self.by_id.get(id).copied()
    }

    pub fn node(&self, r: NodeRef) -> &GraphNode {
        &self.nodes[r.index()]
    }

    pub fn nodes(&self) -> impl Iterator<Item = (NodeRef, &GraphNode)> {
        self.nodes
            .iter()
            .enumerate()
            .map(|(i, n)| (NodeRef(i as u32), n))
    }

    pub fn outputs(&self) -> &BTreeMap<String, Source> {
        &self.outputs
    }

    pub fn len(&self) -> usize {
        self.nodes.len()
    }

    pub fn is_empty(&self) -> bool {
        self.nodes.is_empty()
    }

    /// Expands `subgraph` into this graph under `id`: inner node `n` becomes `id/n`.
    /// `inputs` feed the subgraph's exposed inputs; the result maps exposed outputs to sources.
    pub fn instance(
        &mut self,
        id: &str,
        subgraph: &Subgraph,
        inputs: &[(&str, Source)],
    ) -> Result<SubgraphInstance, crate::GraphError> {
        for (name, _) in inputs {
            if !subgraph.inputs.iter().any(|i| i.name == *name) {
                return Err(crate::GraphError::UnknownSubgraphPort {
                    subgraph: subgraph.name.clone(),
                    instance: id.to_string(),
                    port: name.to_string(),
                    direction: "input",
                });
            }
        }
        let base = self.nodes.len() as u32;
        let remap = |s: &Source| match s {
            Source::Output { node, port } => Source::Output {
                node: NodeRef(node.0 + base),
                port: port.clone(),
            },
            other => other.clone(),
        };
        for inner in &subgraph.graph.nodes {
            let r = self.add_arc(&format!("{id}/{}", inner.id), inner.node.clone());
            let n = &mut self.nodes[r.index()];
            n.inputs = inner
                .inputs
                .iter()
                .map(|(k, v)| (k.clone(), remap(v)))
                .collect();
            n.params = inner.params.clone();
            n.location = inner.location.clone();
        }
        for exposed in &subgraph.inputs {
            if let Some((_, source)) = inputs.iter().find(|(n, _)| *n == exposed.name) {
                for (node, port) in &exposed.targets {
                    let target = NodeRef(node.0 + base);
                    self.nodes[target.index()]
                        .inputs
                        .insert(port.clone(), source.clone());
                }
            }
        }
        let outputs = subgraph
            .outputs
            .iter()
            .map(|(name, s)| (name.clone(), remap(s)))
            .collect();
        let inputs = subgraph
            .inputs
            .iter()
            .map(|i| {
                let targets = i
                    .targets
                    .iter()
                    .map(|(n, p)| (NodeRef(n.0 + base), p.clone()))
                    .collect();
                (i.name.clone(), targets)
            })
            .collect();
        Ok(SubgraphInstance { outputs, inputs })
    }
}

/// A named group of nodes with exposed inputs and outputs, usable as one node.
#[derive(Debug, Clone)]
pub struct Subgraph {
    pub name: String,
    pub graph: Graph,
    pub inputs: Vec<SubgraphInput>,
    pub outputs: Vec<(String, Source)>,
}

/// An exposed input: feeds every listed inner (node, port). Unfed, the inner defaults apply.
#[derive(Debug, Clone)]
pub struct SubgraphInput {
    pub name: String,
    pub targets: Vec<(NodeRef, String)>,
}

impl Subgraph {
    pub fn new(name: &str) -> Self {
        Subgraph {
            name: name.to_string(),
            graph: Graph::new(name),
            inputs: vec![],
            outputs: vec![],
        }
    }
    /// Exposes inner input `port` of `node` as `name` (several targets may share a name).
    pub fn expose_input(&mut self, name: &str, node: NodeRef, port: &str) -> &mut Self {
        match self.inputs.iter_mut().find(|i| i.name == name) {
            Some(i) => i.targets.push((node, port.to_string())),
            None => self.inputs.push(SubgraphInput {
                name: name.to_string(),
                targets: vec![(node, port.to_string())],
            }),
        }
        self
    }
    pub fn expose_output(&mut self, name: &str, source: impl Into<Source>) -> &mut Self {
        self.outputs.push((name.to_string(), source.into()));
        self
    }
}

/// The exposed outputs of an expanded subgraph.
#[derive(Debug, Clone)]
pub struct SubgraphInstance {
    pub outputs: Vec<(String, Source)>,
    /// Exposed inputs and the expanded (node, port) pairs each one feeds.
    pub inputs: Vec<(String, Vec<(NodeRef, String)>)>,
}

impl SubgraphInstance {
    pub fn out(&self, name: &str) -> Option<Source> {
        self.outputs
            .iter()
            .find(|(n, _)| n == name)
            .map(|(_, s)| s.clone())
    }
}
