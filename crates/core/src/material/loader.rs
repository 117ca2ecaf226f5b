//! From a parsed [`MaterialFile`] to a [`Graph`]: ids declared, subgraphs expanded (each
//! declaration built once, the expansion counted against [`Limits::max_nodes`]), references
//! resolved, then the whole-graph checks of `checks.rs` that the linker would make unlocated
//! (missing `color`, cycles, ids clashing after expansion). Independent errors are all
//! collected; an error inside one node stops only that node.

use super::errors::{MaterialError, MaterialErrorKind};
use super::locate::{Pos, SpanTree};
use super::{Entries, InputRef, MaterialFile, NodeDecl, SubgraphDecl};
use crate::error::NodeAt;
use crate::graph::{Graph, Location, NodeRef, Source, Subgraph};
use crate::limits::{Limit, Limits};
use crate::link;
use crate::registry::{KindEntry, Registry, RegistryError, closest};
use crate::signature::{Builtin, Options};
use crate::types::{ParamValue, Value, ValueType};
use rustc_hash::FxHashMap as HashMap;
use std::cell::{Cell, RefCell};
use std::rc::Rc;

/// A reported error (the message is already in [`Loader::errors`]).
pub(super) struct Fail;

type Step<T> = Result<T, Fail>;

/// A node id's entry: a plain node, an expanded subgraph, or one that failed (references to
/// it are not reported again).
enum Declared {
    Node(NodeRef),
    Instance {
        outputs: Vec<(String, Source)>,
        inputs: Vec<(String, Vec<(NodeRef, String)>)>,
    },
    Failed,
}

type Scope = HashMap<String, (Declared, Pos)>;

pub(super) struct Loader<'a> {
    pub registry: &'a Registry,
    pub file: &'a str,
    pub spans: &'a SpanTree<'a>,
    pub subgraphs: &'a Entries<SubgraphDecl>,
    pub limits: &'a Limits,
    /// Nodes built so far, in the material and in subgraph declarations.
    created: Cell<usize>,
    /// Declared subgraphs built so far (`None`: failed, already reported).
    built: RefCell<HashMap<String, Option<Rc<Subgraph>>>>,
    /// Subgraphs being built, outermost first (a name twice means recursion).
    building: RefCell<Vec<String>>,
    /// A limit was hit: stop rather than report consequences.
    stop: Cell<bool>,
    pub errors: RefCell<Vec<MaterialError>>,
}

/// The consumer of the material's outputs, as errors name it.
const MATERIAL_OUTPUTS: &str = "the material outputs";

impl<'a> Loader<'a> {
    pub fn new(
        registry: &'a Registry,
        file: &'a str,
        spans: &'a SpanTree<'a>,
        subgraphs: &'a Entries<SubgraphDecl>,
        limits: &'a Limits,
    ) -> Self {
        Loader {
            registry,
            file,
            spans,
            subgraphs,
            limits,
            created: Cell::new(0),
            built: RefCell::default(),
            building: RefCell::default(),
            stop: Cell::new(false),
            errors: RefCell::default(),
        }
    }

    pub(super) fn at(&self, pos: Pos) -> Location {
        Location {
            file: self.file.to_string(),
            line: pos.line,
            column: pos.column,
        }
    }
    pub(super) fn fail(&self, pos: Pos, kind: MaterialErrorKind) -> Fail {
        self.errors.borrow_mut().push(MaterialError {
            location: self.at(pos),
            kind,
        });
        Fail
    }
    fn stopped(&self) -> bool {
        self.stop.get()
    }

    /// Counts `n` more nodes against the node limit.
    fn count_nodes(&self, n: usize, pos: Pos) -> Step<()> {
        let total = self.created.get().saturating_add(n);
        self.created.set(total);
        self.limits
            .check(
                Limit::Nodes,
                "the number of nodes after subgraph expansion",
                total as u64,
            )
            .map_err(|e| {
                self.stop.set(true);
                self.fail(pos, MaterialErrorKind::Limit(e))
            })
    }

    pub(super) fn section_pos(&self, section: &str, index: usize) -> Pos {
        self.spans
            .child(section)
            .and_then(|s| s.children.get(index))
            .map(|(_, t)| t.pos)
            .unwrap_or_default()
    }

    pub fn build(&self, decl: &MaterialFile) -> Option<Graph> {
        self.check_keys(decl);
        let mut graph = Graph::new(&decl.name);
        let mut declared: Scope = HashMap::default();
        let declare = |id: &str, pos: Pos, d: Step<Declared>, declared: &mut Scope| {
            if id.starts_with('@') {
                self.fail(pos, MaterialErrorKind::ReservedId { id: id.to_string() });
                return;
            }
            if let Some((_, first)) = declared.get(id) {
                self.fail(
                    pos,
                    MaterialErrorKind::DuplicateId {
                        id: id.to_string(),
                        first_line: first.line,
                    },
                );
                return;
            }
            declared.insert(id.to_string(), (d.unwrap_or(Declared::Failed), pos));
        };
        // Pass 1: every id becomes a node (subgraphs expanded), so references may point forward.
        for (i, (id, t)) in decl.textures.0.iter().enumerate() {
            let pos = self.section_pos("textures", i);
            let mut o = Options::new().with("source", t.source.as_str());
            for (key, value) in [
                ("dimension", &t.dimension),
                ("color_space", &t.color_space),
                ("address", &t.address),
            ] {
                if let Some(v) = value {
                    o = o.with(key, v.as_str());
                }
            }
            let d = self.plain(&mut graph, id, "texture", &o, pos, |message| {
                MaterialErrorKind::BadOptions {
                    node: id.clone(),
                    message,
                }
            });
            declare(id, pos, d, &mut declared);
        }
        for (i, (id, u)) in decl.uniforms.0.iter().enumerate() {
            let pos = self.section_pos("uniforms", i);
            let bad = |message| MaterialErrorKind::BadUniform {
                id: id.clone(),
                message,
            };
            let d = match ValueType::from_name(&u.ty) {
                None => Err(self.fail(pos, bad(format!("unknown type `{}`", u.ty)))),
                Some(ty) => {
                    let o = Options::new().with("type", ty.name());
                    self.plain(&mut graph, id, "uniform", &o, pos, bad)
                }
            };
            if let (Ok(Declared::Node(r)), Some(default)) = (&d, &u.default) {
                graph.set_param(*r, "value", ParamValue(default.flatten()));
            }
            declare(id, pos, d, &mut declared);
        }
        for (i, (id, n)) in decl.nodes.0.iter().enumerate() {
            if self.stopped() {
                break;
            }
            let pos = self.section_pos("nodes", i);
            let d = self.instantiate(&mut graph, id, n, &["nodes", id], pos);
            declare(id, pos, d, &mut declared);
        }
        if self.stopped() {
            return None;
        }
        // Pass 2: connections and parameters.
        for (id, n) in &decl.nodes.0 {
            if let Some((d, _)) = declared.get(id) {
                let _ = self.connect(&mut graph, &declared, id, n, d, &["nodes", id]);
            }
        }
        for (i, (name, r)) in decl.outputs.0.iter().enumerate() {
            let pos = self.section_pos("outputs", i);
            if let Ok(source) = self.resolve(&graph, &declared, MATERIAL_OUTPUTS, name, r, pos) {
                graph.output(name, source);
                graph.set_output_location(name, self.at(pos));
            }
        }
        if !self.errors.borrow().is_empty() {
            return None;
        }
        self.whole_graph_checks(&graph, decl);
        self.errors.borrow().is_empty().then_some(graph)
    }

    /// Creates a node of a registered kind and records its location.
    fn plain(
        &self,
        graph: &mut Graph,
        id: &str,
        kind: &str,
        options: &Options,
        pos: Pos,
        bad: impl FnOnce(String) -> MaterialErrorKind,
    ) -> Step<Declared> {
        self.count_nodes(1, pos)?;
        let node = self.registry.create(kind, options).map_err(|e| {
            let message = match e {
                RegistryError::BadOptions { error, .. } => error.to_string(),
                other => other.to_string(),
            };
            self.fail(pos, bad(message))
        })?;
        let r = graph.add_arc(id, node);
        graph.set_location(r, self.at(pos));
        Ok(Declared::Node(r))
    }

    /// Expands `subgraph` into `graph` under `id`, counting its nodes first.
    fn expand(&self, graph: &mut Graph, id: &str, subgraph: &Subgraph, pos: Pos) -> Step<Declared> {
        self.count_nodes(subgraph.graph.len(), pos)?;
        let inst = graph.instance(id, subgraph, &[]).map_err(|e| {
            self.fail(
                pos,
                MaterialErrorKind::BadSubgraph {
                    name: subgraph.name.clone(),
                    message: e.to_string(),
                },
            )
        })?;
        Ok(Declared::Instance {
            outputs: inst.outputs,
            inputs: inst.inputs,
        })
    }

    /// Creates the node (or expands the subgraph) `id`.
    fn instantiate(
        &self,
        graph: &mut Graph,
        id: &str,
        n: &NodeDecl,
        path: &[&str],
        pos: Pos,
    ) -> Step<Declared> {
        // A file's subgraph that takes a registered kind's name is an error of its own
        // (`check_keys`); the nodes using that name get the registered kind, so they report
        // nothing that follows only from the clash.
        if self.subgraphs.get(&n.kind).is_some() && self.registry.get(&n.kind).is_none() {
            let subgraph = self.subgraph(&n.kind, pos)?;
            return self.expand(graph, id, &subgraph, pos);
        }
        match self.registry.get(&n.kind) {
            Some(KindEntry::Subgraph(sub)) => self.expand(graph, id, sub, pos),
            Some(KindEntry::Node { .. }) => {
                let options = Options(n.options.0.iter().cloned().collect());
                self.plain(graph, id, &n.kind, &options, pos, |message| {
                    MaterialErrorKind::BadOptions {
                        node: id.to_string(),
                        message,
                    }
                })
            }
            None => {
                let names = self
                    .registry
                    .kinds()
                    .map(|(k, _)| k)
                    .chain(self.subgraphs.0.iter().map(|(k, _)| k.as_str()));
                let kind_pos = self.spans.find(&[path, &["kind"]].concat());
                Err(self.fail(
                    kind_pos,
                    MaterialErrorKind::UnknownKind {
                        kind: n.kind.clone(),
                        suggestion: closest(&n.kind, names).map(str::to_string),
                    },
                ))
            }
        }
    }

    /// The declared subgraph `name`, built on first use (`pos`: where it is used).
    fn subgraph(&self, name: &str, pos: Pos) -> Step<Rc<Subgraph>> {
        if let Some(done) = self.built.borrow().get(name) {
            return done.clone().ok_or(Fail);
        }
        let decl_pos = self.spans.find(&["subgraphs", name]);
        let chain = {
            let building = self.building.borrow();
            if building.iter().any(|b| b == name)
                || building.len() >= self.limits.max_subgraph_depth
            {
                Some(building.clone())
            } else {
                None
            }
        };
        if let Some(mut chain) = chain {
            chain.push(name.to_string());
            let recursive = chain[..chain.len() - 1].iter().any(|b| b == name);
            let kind = if recursive {
                MaterialErrorKind::BadSubgraph {
                    name: name.into(),
                    message: format!("uses itself ({})", chain.join(" -> ")),
                }
            } else {
                let e = self
                    .limits
                    .check(
                        Limit::SubgraphDepth,
                        format!("the subgraph nesting depth ({})", chain.join(" -> ")),
                        chain.len() as u64,
                    )
                    .err();
                match e {
                    Some(e) => MaterialErrorKind::Limit(e),
                    None => MaterialErrorKind::BadSubgraph {
                        name: name.into(),
                        message: "nests too deeply".into(),
                    },
                }
            };
            self.stop.set(true);
            return Err(self.fail(if recursive { decl_pos } else { pos }, kind));
        }
        let Some(decl) = self.subgraphs.get(name) else {
            return Err(Fail);
        };
        self.building.borrow_mut().push(name.to_string());
        let result = self.build_subgraph(name, decl);
        self.building.borrow_mut().pop();
        let result = result.map(Rc::new);
        self.built
            .borrow_mut()
            .insert(name.to_string(), result.as_ref().ok().cloned());
        result
    }

    fn build_subgraph(&self, name: &str, decl: &SubgraphDecl) -> Step<Subgraph> {
        let mut sub = Subgraph::new(name);
        let mut declared: Scope = HashMap::default();
        let mut failed = false;
        for (id, n) in &decl.nodes.0 {
            if self.stopped() {
                return Err(Fail);
            }
            let path = ["subgraphs", name, "nodes", id.as_str()];
            let npos = self.spans.find(&path);
            if let Some((_, first)) = declared.get(id) {
                self.fail(
                    npos,
                    MaterialErrorKind::DuplicateId {
                        id: id.clone(),
                        first_line: first.line,
                    },
                );
                failed = true;
                continue;
            }
            let d = self.instantiate(&mut sub.graph, id, n, &path, npos);
            failed |= d.is_err();
            declared.insert(id.clone(), (d.unwrap_or(Declared::Failed), npos));
        }
        if self.stopped() {
            return Err(Fail);
        }
        for (id, n) in &decl.nodes.0 {
            let (d, _) = &declared[id];
            let path = ["subgraphs", name, "nodes", id];
            failed |= self
                .connect(&mut sub.graph, &declared, id, n, d, &path)
                .is_err();
        }
        for (input, targets) in &decl.inputs.0 {
            let ipos = self.spans.find(&["subgraphs", name, "inputs", input]);
            for (node, port) in targets {
                let kind = decl.nodes.get(node).map_or("", |n| n.kind.as_str());
                let unknown = |known: &[&str]| {
                    link::check_input(|| NodeAt::unlocated(node), kind, port, known)
                        .map_err(|e| self.fail(ipos, MaterialErrorKind::Graph(e)))
                };
                match declared.get(node) {
                    Some((Declared::Node(r), _)) => {
                        let sig = sub.graph.node(*r).node.signature();
                        let known: Vec<&str> = sig.inputs.iter().map(|i| i.name).collect();
                        match unknown(&known) {
                            Ok(()) => {
                                sub.expose_input(input, *r, port);
                            }
                            Err(Fail) => failed = true,
                        }
                    }
                    Some((Declared::Instance { inputs, .. }, _)) => {
                        let known: Vec<&str> = inputs.iter().map(|(n, _)| n.as_str()).collect();
                        match unknown(&known) {
                            Ok(()) => {
                                let inner = inputs.iter().filter(|(n, _)| n == port);
                                for (r, p) in inner.flat_map(|(_, inner)| inner) {
                                    sub.expose_input(input, *r, p);
                                }
                            }
                            Err(Fail) => failed = true,
                        }
                    }
                    Some((Declared::Failed, _)) => failed = true,
                    None => {
                        self.fail(
                            ipos,
                            MaterialErrorKind::DanglingReference {
                                node: format!("subgraph {name}"),
                                port: input.clone(),
                                target: node.clone(),
                                suggestion: closest(node, declared.keys().map(String::as_str))
                                    .map(str::to_string),
                            },
                        );
                        failed = true;
                    }
                }
            }
        }
        for (output, r) in &decl.outputs.0 {
            let opos = self.spans.find(&["subgraphs", name, "outputs", output]);
            match self.resolve(
                &sub.graph,
                &declared,
                &format!("subgraph {name}"),
                output,
                r,
                opos,
            ) {
                Ok(source) => {
                    sub.expose_output(output, source);
                }
                Err(Fail) => failed = true,
            }
        }
        if failed { Err(Fail) } else { Ok(sub) }
    }

    fn connect(
        &self,
        graph: &mut Graph,
        declared: &Scope,
        id: &str,
        n: &NodeDecl,
        d: &Declared,
        path: &[&str],
    ) -> Step<()> {
        if matches!(d, Declared::Failed) {
            return Err(Fail);
        }
        let mut result = Ok(());
        // The node's own positions, looked up once (a path lookup per port would walk the
        // file's node table again for every connection).
        let node_spans = self.spans.get(path);
        let pos_in = |rest: &[&str]| match node_spans {
            Some(t) => t.find(rest),
            None => self.spans.find(&[path, rest].concat()),
        };
        let signature = match d {
            Declared::Node(target) => Some(graph.node(*target).node.signature()),
            _ => None,
        };
        for (port, r) in &n.inputs.0 {
            let pos = pos_in(&["inputs", port.as_str()]);
            let Ok(source) = self.resolve(graph, declared, id, port, r, pos) else {
                result = Err(Fail);
                continue;
            };
            let known: Vec<String> = match (d, &signature) {
                (Declared::Node(target), Some(sig)) => {
                    if sig.input(port).is_some() {
                        graph.connect(source, *target, port);
                        continue;
                    }
                    sig.inputs.iter().map(|i| i.name.to_string()).collect()
                }
                (Declared::Instance { inputs, .. }, _) => {
                    if let Some((_, targets)) = inputs.iter().find(|(name, _)| name == port) {
                        for (target, p) in targets {
                            graph.connect(source.clone(), *target, p);
                        }
                        continue;
                    }
                    inputs.iter().map(|(n, _)| n.clone()).collect()
                }
                _ => return Err(Fail),
            };
            let known: Vec<&str> = known.iter().map(String::as_str).collect();
            if let Err(e) = link::check_input(|| NodeAt::unlocated(id), &n.kind, port, &known) {
                result = Err(self.fail(pos, MaterialErrorKind::Graph(e)));
            }
        }
        if n.params.is_empty() {
            return result;
        }
        let (Declared::Node(target), Some(sig)) = (d, signature) else {
            let pos = pos_in(&["params"]);
            return Err(self.fail(
                pos,
                MaterialErrorKind::BadOptions {
                    node: id.to_string(),
                    message: "subgraph instances take no params".into(),
                },
            ));
        };
        for (param, value) in &n.params.0 {
            let pos = pos_in(&["params", param.as_str()]);
            let known: Vec<&str> = sig.params.iter().map(|p| p.name).collect();
            if let Err(e) = link::check_param(|| NodeAt::unlocated(id), &n.kind, param, &known) {
                result = Err(self.fail(pos, MaterialErrorKind::Graph(e)));
                continue;
            }
            graph.set_param(*target, param, ParamValue(value.flatten()));
        }
        result
    }

    /// The linker's output check, located at `pos`; `consumer` and its `port` as
    /// [`Self::resolve`] takes them.
    fn check_output(
        &self,
        (consumer, consumer_port): (&str, &str),
        target: &str,
        port: Option<&str>,
        known: &[&str],
        pos: Pos,
    ) -> Step<usize> {
        // Consumers are node ids, or the material / a subgraph's outputs in words.
        let consumer = if consumer == MATERIAL_OUTPUTS {
            link::material_output(consumer_port)
        } else if let Some(name) = consumer.strip_prefix("subgraph ") {
            format!("output `{consumer_port}` of subgraph `{name}`")
        } else {
            link::consumer_of(consumer, consumer_port)
        };
        link::check_output(&consumer, &NodeAt::unlocated(target), port, known)
            .map_err(|e| self.fail(pos, MaterialErrorKind::Graph(e)))
    }

    /// The source `r` names; `graph` holds the declared nodes (their output ports are checked
    /// here, where the reference is written).
    fn resolve(
        &self,
        graph: &Graph,
        declared: &Scope,
        consumer: &str,
        port: &str,
        r: &InputRef,
        pos: Pos,
    ) -> Step<Source> {
        let (target, out_port) = match r {
            InputRef::Value(f) => {
                let v = f.flatten();
                let bad = || self.fail(pos, MaterialErrorKind::BadConstant { count: v.len() });
                let ty = ValueType::float_vector(v.len())
                    .or((v.len() == 9).then_some(ValueType::Mat3))
                    .ok_or_else(bad)?;
                return Value::from_floats(ty, &v)
                    .map(Source::Value)
                    .ok_or_else(bad);
            }
            InputRef::Node(t) => (t.as_str(), None),
            InputRef::Port(t, p) => (t.as_str(), Some(p.as_str())),
        };
        if let Some(name) = target.strip_prefix('@') {
            return Builtin::from_name(name)
                .map(Source::Builtin)
                .ok_or_else(|| {
                    let owned: Vec<String> = Builtin::all().map(Builtin::name).collect();
                    let names: Vec<&str> = owned.iter().map(String::as_str).collect();
                    self.fail(
                        pos,
                        MaterialErrorKind::UnknownBuiltin {
                            name: name.to_string(),
                            suggestion: closest(name, names.iter().copied())
                                .map(|s| format!("@{s}")),
                            known: names
                                .iter()
                                .map(|n| format!("@{n}"))
                                .collect::<Vec<_>>()
                                .join(", "),
                        },
                    )
                });
        }
        let Some((d, _)) = declared.get(target) else {
            return Err(self.fail(
                pos,
                MaterialErrorKind::DanglingReference {
                    node: consumer.to_string(),
                    port: port.to_string(),
                    target: target.to_string(),
                    suggestion: closest(target, declared.keys().map(String::as_str))
                        .map(str::to_string),
                },
            ));
        };
        match d {
            Declared::Failed => Err(Fail),
            Declared::Node(node) => {
                if out_port.is_some() {
                    let sig = graph.node(*node).node.signature();
                    let known: Vec<&str> = sig.outputs.iter().map(|o| o.name).collect();
                    self.check_output((consumer, port), target, out_port, &known, pos)?;
                }
                Ok(Source::Output {
                    node: *node,
                    port: out_port.map(str::to_string),
                })
            }
            Declared::Instance { outputs, .. } => {
                let known: Vec<&str> = outputs.iter().map(|(n, _)| n.as_str()).collect();
                let k = self.check_output((consumer, port), target, out_port, &known, pos)?;
                Ok(outputs[k].1.clone())
            }
        }
    }
}
