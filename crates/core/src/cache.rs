//! The permutation cache: compiled materials filed under a stable hash of the normalized graph
//! (node ids, insertion order, locations and dead nodes canonicalized away) plus the scene key
//! and the host. Two materials that differ only in their node ids (or their names) share an
//! entry: the shader, bindings and offsets are the same for both, and a hit hands out the
//! entry relabelled with the requesting graph's ids, name and RON positions (the same ids read
//! from another file are relabelled too), so that its reflection (`node.param` uniform names,
//! binding users, sampling levels), diagnostics and source map are what compiling that graph
//! alone gives.

use crate::compile::compile_in;
use crate::compiled::{CompiledMaterial, Host};
use crate::error::{CompileError, NodeAt};
use crate::graph::{Graph, Source};
use crate::scene::{Scene, stable_hash};
use std::collections::HashMap;
use std::fmt::Write as _;
use std::sync::Arc;

/// The normalized text of `graph`: nodes reachable from the outputs numbered in the order a
/// depth-first walk from the sorted outputs meets them (inputs in port-name order), each as
/// kind, options, parameter overrides and inputs by canonical number. Ids never appear.
pub fn normalized_graph(graph: &Graph) -> String {
    canonical(graph).0
}

/// [`normalized_graph`] and the node indices in canonical order.
fn canonical(graph: &Graph) -> (String, Vec<usize>) {
    let mut number: HashMap<usize, usize> = HashMap::new();
    let mut order: Vec<usize> = Vec::new();
    let mut stack: Vec<usize> = Vec::new();
    let mut outputs = String::new();
    let visit = |start: usize,
                 number: &mut HashMap<usize, usize>,
                 order: &mut Vec<usize>,
                 stack: &mut Vec<usize>| {
        stack.push(start);
        while let Some(n) = stack.pop() {
            if n >= graph.nodes.len() || number.contains_key(&n) {
                continue;
            }
            number.insert(n, order.len());
            order.push(n);
            // Reverse so the first port is walked first.
            for source in graph.nodes[n].inputs.values().rev() {
                if let Source::Output { node, .. } = source {
                    stack.push(node.index());
                }
            }
        }
    };
    for (name, source) in &graph.outputs {
        if let Source::Output { node, .. } = source {
            visit(node.index(), &mut number, &mut order, &mut stack);
        }
        let _ = write!(outputs, "{name}=");
        write_source(&mut outputs, source, &number);
        outputs.push(';');
    }
    let mut text = String::new();
    for (k, &n) in order.iter().enumerate() {
        let gn = &graph.nodes[n];
        let options = serde_json::to_string(&gn.node.options()).unwrap_or_default();
        let _ = write!(text, "#{k} {} {options} params{{", gn.node.kind());
        for (name, value) in &gn.params {
            let _ = write!(text, "{name}={:?},", value.0);
        }
        text.push_str("} inputs{");
        for (port, source) in &gn.inputs {
            let _ = write!(text, "{port}=");
            write_source(&mut text, source, &number);
            text.push(',');
        }
        text.push_str("}\n");
    }
    (text + &outputs, order)
}

fn write_source(out: &mut String, source: &Source, number: &HashMap<usize, usize>) {
    match source {
        Source::Output { node, port } => {
            let n = number.get(&node.index()).map_or(-1, |n| *n as i64);
            let _ = write!(out, "#{n}.{}", port.as_deref().unwrap_or(""));
        }
        Source::Value(v) => {
            let _ = write!(out, "{v:?}");
        }
        Source::Builtin(b) => {
            let _ = write!(out, "@{}", b.name());
        }
    }
}

/// The stable hash of [`normalized_graph`] `graph`.
pub fn graph_key(graph: &Graph) -> u64 {
    stable_hash(normalized_graph(graph).as_bytes())
}

/// Compiled materials by (normalized graph, canonical scene, host). The entries are keyed by
/// the texts that [`graph_key`] and [`Scene::key`] hash, not by the 64-bit hashes themselves:
/// a hash collision must not hand one material another's shader (the stable hashes are for
/// caches kept across runs, which store the text beside them).
#[derive(Debug, Default)]
pub struct PermutationCache {
    entries: HashMap<(String, String, &'static str), Entry>,
    hits: usize,
}

/// A compiled material and the nodes (ids and RON positions) of the graph it was compiled
/// from, in canonical order.
#[derive(Debug)]
struct Entry {
    material: Arc<CompiledMaterial>,
    nodes: Vec<NodeAt>,
}

impl PermutationCache {
    pub fn new() -> Self {
        Self::default()
    }

    /// The entry for `graph` in `scene` on `host`, compiled on first use.
    pub fn get_or_compile(
        &mut self,
        graph: &Graph,
        scene: &Scene,
        host: Arc<dyn Host>,
    ) -> Result<Arc<CompiledMaterial>, CompileError> {
        let (text, order) = canonical(graph);
        let nodes: Vec<NodeAt> = order.iter().map(|&n| NodeAt::of(&graph.nodes[n])).collect();
        let key = (text, scene.canonical_text(), host.name());
        if let Some(entry) = self.entries.get(&key) {
            self.hits += 1;
            if entry.nodes == nodes && entry.material.name == graph.name {
                return Ok(entry.material.clone());
            }
            return Ok(Arc::new(relabelled(
                &entry.material,
                &entry.nodes,
                graph,
                &order,
            )));
        }
        let m = Arc::new(compile_in(graph, scene, host)?);
        self.entries.insert(
            key,
            Entry {
                material: m.clone(),
                nodes,
            },
        );
        Ok(m)
    }

    /// Distinct entries compiled.
    pub fn len(&self) -> usize {
        self.entries.len()
    }
    pub fn is_empty(&self) -> bool {
        self.entries.is_empty()
    }
    /// Requests answered from an existing entry.
    pub fn hits(&self) -> usize {
        self.hits
    }
}

/// `material` (compiled from a graph whose canonical nodes were `nodes`) as `graph` (whose
/// canonical nodes are `order`) compiles: every node id, `node.param` name and RON position
/// taken from `graph`. Ids outside the canonical walk (none reach the reflection) stay.
fn relabelled(
    material: &CompiledMaterial,
    nodes: &[NodeAt],
    graph: &Graph,
    order: &[usize],
) -> CompiledMaterial {
    let by_old: HashMap<&str, NodeAt> = nodes
        .iter()
        .zip(order)
        .map(|(old, &n)| (old.id.as_str(), NodeAt::of(&graph.nodes[n])))
        .collect();
    let at = |old: &NodeAt| {
        by_old
            .get(old.id.as_str())
            .cloned()
            .unwrap_or_else(|| old.clone())
    };
    let id = |old: &str| by_old.get(old).map_or(old.to_string(), |n| n.id.clone());
    let mut m = material.clone();
    m.name = graph.name.clone();
    let r = &mut m.reflection;
    for b in &mut r.bindings {
        for n in &mut b.nodes {
            *n = id(n);
        }
    }
    // A uniform is named `node.param`, or by its `uniform` node's id alone.
    let mut renamed: HashMap<String, String> = HashMap::new();
    for u in &mut r.uniforms {
        let node = id(&u.node);
        let name = if u.name == u.node {
            node.clone()
        } else {
            format!("{node}.{}", u.param)
        };
        renamed.insert(std::mem::replace(&mut u.name, name.clone()), name);
        u.node = node;
    }
    for level in r.sampling.iter_mut().flat_map(|s| &mut s.levels) {
        if let Some(u) = &mut level.uniform {
            *u = renamed
                .get(u.as_str())
                .cloned()
                .unwrap_or_else(|| u.clone());
        }
    }
    for d in &mut m.diagnostics {
        if let Some(node) = &mut d.node {
            *node = at(node);
        }
    }
    m.source_map.relabel(at);
    m
}
