//! RON material files: the schema, loading into a [`Graph`] with errors that carry
//! `file:line:col`, and saving a graph back (load -> save -> load is the identity).
//!
//! ```ron
//! // A textured, lit material. Node ids are free text: they name nodes in errors and in the
//! // reflection, and never reach the shader source.
//! Material(
//!     name: "textured",
//!     // Textures become `texture` nodes under these ids. `source` is a path relative to this
//!     // file, or a role the renderer fills: @environment, @irradiance, @specular, @checker...
//!     textures: {
//!         "albedo": (source: "textures/albedo.png", color_space: "srgb"),
//!     },
//!     // Named run-time values (fields of the material uniform block).
//!     uniforms: {
//!         "tint": (type: "vec3", default: [1.0, 0.9, 0.8]),
//!     },
//!     nodes: {
//!         // kind: a registered node kind (or a subgraph below); options are compile-time
//!         // choices, params override uniform defaults, inputs connect:
//!         //   "node"            first output of a node
//!         //   ("node", "port")  a named output
//!         //   "@uv0"            a builtin (position, normal, tangent, uv0, uv1, color,
//!         //                     occlusion, view_dir, light_dir0, light_color0, ...)
//!         //   0.5, [1, 0, 0]    a constant (f32, vec2, vec3, vec4 or mat3 by count)
//!         "base": (kind: "math", options: { "op": "multiply", "type": "vec3" },
//!                  inputs: { "a": "tint", "b": [0.5, 0.5, 0.5] }),
//!     },
//!     // `color` is required: vec4, vec3 (alpha 1) or f32.
//!     outputs: { "color": "base" },
//! )
//! ```
//!
//! Subgraphs are declared in `subgraphs: { "name": (nodes: {...}, inputs: { "x": [("node",
//! "port"), ...] }, outputs: { "y": ("node", "port") }) }` and used as `kind: "name"`.

pub mod locate;

use crate::graph::{Graph, Location, NodeRef, Source, Subgraph};
use crate::registry::{KindEntry, Registry, closest};
use crate::signature::{Builtin, OptionValue, Options};
use crate::types::{ParamValue, Value, ValueType};
use locate::{Pos, SpanTree};
use serde::de::{MapAccess, Visitor};
use serde::ser::SerializeMap;
use serde::{Deserialize, Deserializer, Serialize, Serializer};
use std::collections::HashMap;
use std::path::Path;

/// Map entries in file order, duplicates kept (so they can be reported).
#[derive(Debug, Clone, PartialEq)]
pub struct Entries<T>(pub Vec<(String, T)>);

impl<T> Default for Entries<T> {
    fn default() -> Self {
        Entries(Vec::new())
    }
}

impl<T> Entries<T> {
    pub fn is_empty(&self) -> bool {
        self.0.is_empty()
    }
    pub fn get(&self, key: &str) -> Option<&T> {
        self.0.iter().find(|(k, _)| k == key).map(|(_, v)| v)
    }
}

impl<T: Serialize> Serialize for Entries<T> {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let mut map = s.serialize_map(Some(self.0.len()))?;
        for (k, v) in &self.0 {
            map.serialize_entry(k, v)?;
        }
        map.end()
    }
}

impl<'de, T: Deserialize<'de>> Deserialize<'de> for Entries<T> {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V<T>(std::marker::PhantomData<T>);
        impl<'de, T: Deserialize<'de>> Visitor<'de> for V<T> {
            type Value = Entries<T>;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("a map")
            }
            fn visit_map<A: MapAccess<'de>>(self, mut a: A) -> Result<Self::Value, A::Error> {
                let mut out = Vec::new();
                while let Some((k, v)) = a.next_entry()? {
                    out.push((k, v));
                }
                Ok(Entries(out))
            }
        }
        d.deserialize_map(V(std::marker::PhantomData))
    }
}

/// One or more floats, nested lists flattened (`[[1, 0, 0], [0, 1, 0], [0, 0, 1]]`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum Floats {
    One(f32),
    Many(Vec<Floats>),
}

impl Floats {
    pub fn flatten(&self) -> Vec<f32> {
        match self {
            Floats::One(x) => vec![*x],
            Floats::Many(v) => v.iter().flat_map(Floats::flatten).collect(),
        }
    }
    fn from_flat(v: &[f32]) -> Floats {
        if v.len() == 1 {
            Floats::One(v[0])
        } else {
            Floats::Many(v.iter().map(|x| Floats::One(*x)).collect())
        }
    }
}

/// What feeds an input: see the module docs.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum InputRef {
    Port(String, String),
    Node(String),
    Value(Floats),
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TextureDecl {
    pub source: String,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub dimension: Option<String>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub color_space: Option<String>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub address: Option<String>,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct UniformDecl {
    #[serde(rename = "type")]
    pub ty: String,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub default: Option<Floats>,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct NodeDecl {
    pub kind: String,
    #[serde(default, skip_serializing_if = "Entries::is_empty")]
    pub options: Entries<OptionValue>,
    #[serde(default, skip_serializing_if = "Entries::is_empty")]
    pub params: Entries<Floats>,
    #[serde(default, skip_serializing_if = "Entries::is_empty")]
    pub inputs: Entries<InputRef>,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SubgraphDecl {
    pub nodes: Entries<NodeDecl>,
    #[serde(default, skip_serializing_if = "Entries::is_empty")]
    pub inputs: Entries<Vec<(String, String)>>,
    pub outputs: Entries<InputRef>,
}

/// The file format.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename = "Material")]
pub struct MaterialFile {
    pub name: String,
    #[serde(default, skip_serializing_if = "Entries::is_empty")]
    pub textures: Entries<TextureDecl>,
    #[serde(default, skip_serializing_if = "Entries::is_empty")]
    pub uniforms: Entries<UniformDecl>,
    #[serde(default, skip_serializing_if = "Entries::is_empty")]
    pub subgraphs: Entries<SubgraphDecl>,
    #[serde(default)]
    pub nodes: Entries<NodeDecl>,
    pub outputs: Entries<InputRef>,
}

/// A problem in a material file, with where it is.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{location}: {kind}")]
pub struct MaterialError {
    pub location: Location,
    pub kind: MaterialErrorKind,
}

#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum MaterialErrorKind {
    #[error("syntax error: {0}")]
    Syntax(String),
    #[error("cannot read the file: {0}")]
    Io(String),
    #[error("node id `{id}` is declared twice (first at line {first_line})")]
    DuplicateId { id: String, first_line: usize },
    #[error("node id `{id}` may not start with `@` (reserved for builtins)")]
    ReservedId { id: String },
    #[error("unknown node kind `{kind}`{}", suggest(.suggestion))]
    UnknownKind {
        kind: String,
        suggestion: Option<String>,
    },
    #[error("node `{node}`: {message}")]
    BadOptions { node: String, message: String },
    #[error("node `{node}` input `{port}` refers to `{target}`, which is not declared{}", suggest(.suggestion))]
    DanglingReference {
        node: String,
        port: String,
        target: String,
        suggestion: Option<String>,
    },
    #[error("node `{node}` (kind `{kind}`) has no input `{port}`{}; inputs: {known}", suggest(.suggestion))]
    UnknownInput {
        node: String,
        kind: String,
        port: String,
        known: String,
        suggestion: Option<String>,
    },
    #[error("`{target}` has no output `{port}`{}; outputs: {known}", suggest(.suggestion))]
    UnknownOutput {
        target: String,
        port: String,
        known: String,
        suggestion: Option<String>,
    },
    #[error("node `{node}` (kind `{kind}`) has no parameter `{param}`{}; parameters: {known}", suggest(.suggestion))]
    UnknownParam {
        node: String,
        kind: String,
        param: String,
        known: String,
        suggestion: Option<String>,
    },
    #[error("unknown builtin `@{name}`")]
    UnknownBuiltin { name: String },
    #[error("a constant of {count} floats matches no type (1 = f32, 2-4 = vecN, 9 = mat3)")]
    BadConstant { count: usize },
    #[error("uniform `{id}`: {message}")]
    BadUniform { id: String, message: String },
    #[error("subgraph `{name}`: {message}")]
    BadSubgraph { name: String, message: String },
    #[error("{0}")]
    Compile(String),
}

fn suggest(s: &Option<String>) -> String {
    s.as_ref()
        .map(|s| format!(" (did you mean `{s}`?)"))
        .unwrap_or_default()
}

/// Reads and loads a material file.
pub fn load_file(path: &Path, registry: &Registry) -> Result<Graph, MaterialError> {
    let file = path.display().to_string();
    let text = std::fs::read_to_string(path).map_err(|e| MaterialError {
        location: Location {
            file: file.clone(),
            line: 0,
            column: 0,
        },
        kind: MaterialErrorKind::Io(e.to_string()),
    })?;
    load_str(&text, &file, registry)
}

/// `default: [1, 2, 3]` rather than `default: Some([1, 2, 3])`, in reading and writing.
fn ron_options() -> ron::Options {
    ron::Options::default().with_default_extension(ron::extensions::Extensions::IMPLICIT_SOME)
}

/// Parses RON text into a material file (syntax and shape errors with line:col).
pub fn parse(text: &str, file: &str) -> Result<MaterialFile, MaterialError> {
    ron_options()
        .from_str::<MaterialFile>(text)
        .map_err(|e| MaterialError {
            location: Location {
                file: file.to_string(),
                line: e.span.start.line,
                column: e.span.start.col,
            },
            kind: MaterialErrorKind::Syntax(e.code.to_string()),
        })
}

/// Loads RON text (`file` names it in errors) into a graph.
pub fn load_str(text: &str, file: &str, registry: &Registry) -> Result<Graph, MaterialError> {
    let decl = parse(text, file)?;
    let spans = locate::scan(text);
    let root = spans.child("0").map(|_| &spans).unwrap_or(&spans);
    Loader {
        registry,
        file,
        spans: root,
        subgraphs: &decl.subgraphs,
    }
    .build(&decl)
}

/// A node id's entry: a plain node or an expanded subgraph.
enum Declared {
    Node(NodeRef),
    Instance {
        outputs: Vec<(String, Source)>,
        inputs: Vec<(String, Vec<(NodeRef, String)>)>,
    },
}

struct Loader<'a> {
    registry: &'a Registry,
    file: &'a str,
    spans: &'a SpanTree,
    subgraphs: &'a Entries<SubgraphDecl>,
}

impl Loader<'_> {
    fn at(&self, pos: Pos) -> Location {
        Location {
            file: self.file.to_string(),
            line: pos.line,
            column: pos.column,
        }
    }
    fn err(&self, pos: Pos, kind: MaterialErrorKind) -> MaterialError {
        MaterialError {
            location: self.at(pos),
            kind,
        }
    }

    fn build(&self, decl: &MaterialFile) -> Result<Graph, MaterialError> {
        let mut graph = Graph::new(&decl.name);
        let mut declared: HashMap<String, (Declared, Pos)> = HashMap::new();
        let mut order: Vec<String> = Vec::new();
        let section_pos = |section: &str, index: usize| -> Pos {
            self.spans
                .child(section)
                .and_then(|s| s.children.get(index))
                .map(|(_, t)| t.pos)
                .unwrap_or_default()
        };
        let mut declare =
            |id: &str, pos: Pos, d: Declared, declared: &mut HashMap<String, (Declared, Pos)>| {
                if id.starts_with('@') {
                    return Err(self.err(pos, MaterialErrorKind::ReservedId { id: id.to_string() }));
                }
                if let Some((_, first)) = declared.get(id) {
                    return Err(self.err(
                        pos,
                        MaterialErrorKind::DuplicateId {
                            id: id.to_string(),
                            first_line: first.line,
                        },
                    ));
                }
                declared.insert(id.to_string(), (d, pos));
                order.push(id.to_string());
                Ok(())
            };
        // Pass 1: every id becomes a node (subgraphs expanded), so references may point forward.
        for (i, (id, t)) in decl.textures.0.iter().enumerate() {
            let pos = section_pos("textures", i);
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
            let node = self.registry.create("texture", &o).map_err(|e| {
                self.err(
                    pos,
                    MaterialErrorKind::BadOptions {
                        node: id.clone(),
                        message: e.to_string(),
                    },
                )
            })?;
            let r = graph.add_arc(id, node);
            graph.set_location(r, self.at(pos));
            declare(id, pos, Declared::Node(r), &mut declared)?;
        }
        for (i, (id, u)) in decl.uniforms.0.iter().enumerate() {
            let pos = section_pos("uniforms", i);
            let ty = ValueType::from_name(&u.ty).ok_or_else(|| {
                self.err(
                    pos,
                    MaterialErrorKind::BadUniform {
                        id: id.clone(),
                        message: format!("unknown type `{}`", u.ty),
                    },
                )
            })?;
            let node = self
                .registry
                .create("uniform", &Options::new().with("type", ty.name()))
                .map_err(|e| {
                    self.err(
                        pos,
                        MaterialErrorKind::BadUniform {
                            id: id.clone(),
                            message: e.to_string(),
                        },
                    )
                })?;
            let r = graph.add_arc(id, node);
            graph.set_location(r, self.at(pos));
            if let Some(default) = &u.default {
                graph.set_param(r, "value", ParamValue(default.flatten()));
            }
            declare(id, pos, Declared::Node(r), &mut declared)?;
        }
        for (i, (id, n)) in decl.nodes.0.iter().enumerate() {
            let pos = section_pos("nodes", i);
            let d = self.instantiate(&mut graph, id, n, &["nodes", id], pos, 0)?;
            declare(id, pos, d, &mut declared)?;
        }
        // Pass 2: connections and parameters.
        for (id, n) in &decl.nodes.0 {
            let (d, _) = &declared[id];
            self.connect(&mut graph, &declared, id, n, d, &["nodes", id])?;
        }
        for (i, (name, r)) in decl.outputs.0.iter().enumerate() {
            let pos = section_pos("outputs", i);
            let source = self.resolve(&declared, "the material outputs", name, r, pos)?;
            graph.output(name, source);
        }
        Ok(graph)
    }

    /// Creates the node (or expands the subgraph) `id`.
    fn instantiate(
        &self,
        graph: &mut Graph,
        id: &str,
        n: &NodeDecl,
        path: &[&str],
        pos: Pos,
        depth: usize,
    ) -> Result<Declared, MaterialError> {
        let kind_pos = self.spans.find(&[path, &["kind"]].concat());
        if let Some(sub) = self.subgraphs.get(&n.kind) {
            let subgraph = self.subgraph(&n.kind, sub, depth)?;
            let inst = graph.instance(id, &subgraph, &[]).map_err(|e| {
                self.err(
                    pos,
                    MaterialErrorKind::BadSubgraph {
                        name: n.kind.clone(),
                        message: e.to_string(),
                    },
                )
            })?;
            return Ok(Declared::Instance {
                outputs: inst.outputs,
                inputs: inst.inputs,
            });
        }
        match self.registry.get(&n.kind) {
            Some(KindEntry::Subgraph(sub)) => {
                let inst = graph.instance(id, sub, &[]).map_err(|e| {
                    self.err(
                        pos,
                        MaterialErrorKind::BadSubgraph {
                            name: n.kind.clone(),
                            message: e.to_string(),
                        },
                    )
                })?;
                Ok(Declared::Instance {
                    outputs: inst.outputs,
                    inputs: inst.inputs,
                })
            }
            Some(KindEntry::Node { .. }) => {
                let options = Options(n.options.0.iter().cloned().collect());
                let node = self.registry.create(&n.kind, &options).map_err(|e| {
                    let message = match e {
                        crate::registry::RegistryError::BadOptions { error, .. } => {
                            error.to_string()
                        }
                        other => other.to_string(),
                    };
                    self.err(
                        pos,
                        MaterialErrorKind::BadOptions {
                            node: id.to_string(),
                            message,
                        },
                    )
                })?;
                let r = graph.add_arc(id, node);
                graph.set_location(r, self.at(pos));
                Ok(Declared::Node(r))
            }
            None => {
                let names = self
                    .registry
                    .kinds()
                    .map(|(k, _)| k)
                    .chain(self.subgraphs.0.iter().map(|(k, _)| k.as_str()));
                Err(self.err(
                    kind_pos,
                    MaterialErrorKind::UnknownKind {
                        kind: n.kind.clone(),
                        suggestion: closest(&n.kind, names).map(str::to_string),
                    },
                ))
            }
        }
    }

    /// Builds a declared subgraph as a [`Subgraph`].
    fn subgraph(
        &self,
        name: &str,
        decl: &SubgraphDecl,
        depth: usize,
    ) -> Result<Subgraph, MaterialError> {
        let pos = self.spans.find(&["subgraphs", name]);
        if depth > 16 {
            return Err(self.err(
                pos,
                MaterialErrorKind::BadSubgraph {
                    name: name.into(),
                    message: "subgraphs nest more than 16 deep (recursive?)".into(),
                },
            ));
        }
        let mut sub = Subgraph::new(name);
        let mut declared: HashMap<String, (Declared, Pos)> = HashMap::new();
        for (id, n) in &decl.nodes.0 {
            let path = ["subgraphs", name, "nodes", id.as_str()];
            let npos = self.spans.find(&path);
            if declared.contains_key(id) {
                return Err(self.err(
                    npos,
                    MaterialErrorKind::DuplicateId {
                        id: id.clone(),
                        first_line: declared[id].1.line,
                    },
                ));
            }
            let d = self.instantiate(&mut sub.graph, id, n, &path, npos, depth + 1)?;
            declared.insert(id.clone(), (d, npos));
        }
        for (id, n) in &decl.nodes.0 {
            let (d, _) = &declared[id];
            self.connect(
                &mut sub.graph,
                &declared,
                id,
                n,
                d,
                &["subgraphs", name, "nodes", id],
            )?;
        }
        for (input, targets) in &decl.inputs.0 {
            for (node, port) in targets {
                let ipos = self.spans.find(&["subgraphs", name, "inputs", input]);
                match declared.get(node) {
                    Some((Declared::Node(r), _)) => {
                        sub.expose_input(input, *r, port);
                    }
                    Some((Declared::Instance { inputs, .. }, _)) => {
                        let inner = inputs.iter().find(|(n, _)| n == port).ok_or_else(|| {
                            self.err(
                                ipos,
                                MaterialErrorKind::BadSubgraph {
                                    name: name.into(),
                                    message: format!("`{node}` has no input `{port}`"),
                                },
                            )
                        })?;
                        for (r, p) in &inner.1 {
                            sub.expose_input(input, *r, p);
                        }
                    }
                    None => {
                        return Err(self.err(
                            ipos,
                            MaterialErrorKind::DanglingReference {
                                node: format!("subgraph {name}"),
                                port: input.clone(),
                                target: node.clone(),
                                suggestion: closest(node, declared.keys().map(String::as_str))
                                    .map(str::to_string),
                            },
                        ));
                    }
                }
            }
        }
        for (output, r) in &decl.outputs.0 {
            let opos = self.spans.find(&["subgraphs", name, "outputs", output]);
            let source = self.resolve(&declared, &format!("subgraph {name}"), output, r, opos)?;
            sub.expose_output(output, source);
        }
        Ok(sub)
    }

    fn connect(
        &self,
        graph: &mut Graph,
        declared: &HashMap<String, (Declared, Pos)>,
        id: &str,
        n: &NodeDecl,
        d: &Declared,
        path: &[&str],
    ) -> Result<(), MaterialError> {
        for (port, r) in &n.inputs.0 {
            let pos = self
                .spans
                .find(&[path, &["inputs", port.as_str()]].concat());
            let source = self.resolve(declared, id, port, r, pos)?;
            match d {
                Declared::Node(target) => {
                    let sig = graph.node(*target).node.signature();
                    if sig.input(port).is_none() {
                        let names: Vec<&str> = sig.inputs.iter().map(|i| i.name).collect();
                        return Err(self.err(
                            pos,
                            MaterialErrorKind::UnknownInput {
                                node: id.to_string(),
                                kind: n.kind.clone(),
                                port: port.clone(),
                                known: list(&names),
                                suggestion: closest(port, names.iter().copied())
                                    .map(str::to_string),
                            },
                        ));
                    }
                    graph.connect(source, *target, port);
                }
                Declared::Instance { inputs, .. } => {
                    let Some((_, targets)) = inputs.iter().find(|(name, _)| name == port) else {
                        let names: Vec<&str> = inputs.iter().map(|(n, _)| n.as_str()).collect();
                        return Err(self.err(
                            pos,
                            MaterialErrorKind::UnknownInput {
                                node: id.to_string(),
                                kind: n.kind.clone(),
                                port: port.clone(),
                                known: list(&names),
                                suggestion: closest(port, names.iter().copied())
                                    .map(str::to_string),
                            },
                        ));
                    };
                    for (target, p) in targets {
                        graph.connect(source.clone(), *target, p);
                    }
                }
            }
        }
        if !n.params.is_empty() {
            let Declared::Node(target) = d else {
                let pos = self.spans.find(&[path, &["params"]].concat());
                return Err(self.err(
                    pos,
                    MaterialErrorKind::BadOptions {
                        node: id.to_string(),
                        message: "subgraph instances take no params".into(),
                    },
                ));
            };
            let sig = graph.node(*target).node.signature();
            for (param, value) in &n.params.0 {
                let pos = self
                    .spans
                    .find(&[path, &["params", param.as_str()]].concat());
                if sig.param(param).is_none() {
                    let names: Vec<&str> = sig.params.iter().map(|p| p.name).collect();
                    return Err(self.err(
                        pos,
                        MaterialErrorKind::UnknownParam {
                            node: id.to_string(),
                            kind: n.kind.clone(),
                            param: param.clone(),
                            known: list(&names),
                            suggestion: closest(param, names.iter().copied()).map(str::to_string),
                        },
                    ));
                }
                graph.set_param(*target, param, ParamValue(value.flatten()));
            }
        }
        Ok(())
    }

    fn resolve(
        &self,
        declared: &HashMap<String, (Declared, Pos)>,
        consumer: &str,
        port: &str,
        r: &InputRef,
        pos: Pos,
    ) -> Result<Source, MaterialError> {
        let (target, out_port) = match r {
            InputRef::Value(f) => {
                let v = f.flatten();
                let ty = ValueType::float_vector(v.len())
                    .or((v.len() == 9).then_some(ValueType::Mat3))
                    .ok_or_else(|| {
                        self.err(pos, MaterialErrorKind::BadConstant { count: v.len() })
                    })?;
                return Value::from_floats(ty, &v)
                    .map(Source::Value)
                    .ok_or_else(|| {
                        self.err(pos, MaterialErrorKind::BadConstant { count: v.len() })
                    });
            }
            InputRef::Node(t) => (t.as_str(), None),
            InputRef::Port(t, p) => (t.as_str(), Some(p.as_str())),
        };
        if let Some(name) = target.strip_prefix('@') {
            return Builtin::from_name(name)
                .map(Source::Builtin)
                .ok_or_else(|| {
                    self.err(
                        pos,
                        MaterialErrorKind::UnknownBuiltin {
                            name: name.to_string(),
                        },
                    )
                });
        }
        let Some((d, _)) = declared.get(target) else {
            return Err(self.err(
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
            Declared::Node(node) => Ok(Source::Output {
                node: *node,
                port: out_port.map(str::to_string),
            }),
            Declared::Instance { outputs, .. } => {
                let found = match out_port {
                    None => outputs.first(),
                    Some(p) => outputs.iter().find(|(n, _)| n == p),
                };
                found.map(|(_, s)| s.clone()).ok_or_else(|| {
                    let names: Vec<&str> = outputs.iter().map(|(n, _)| n.as_str()).collect();
                    self.err(
                        pos,
                        MaterialErrorKind::UnknownOutput {
                            target: target.to_string(),
                            port: out_port.unwrap_or("(first)").to_string(),
                            known: list(&names),
                            suggestion: out_port
                                .and_then(|p| closest(p, names.iter().copied()))
                                .map(str::to_string),
                        },
                    )
                })
            }
        }
    }
}

fn list(names: &[&str]) -> String {
    if names.is_empty() {
        "none".into()
    } else {
        names.join(", ")
    }
}

/// The file form of a graph. Subgraph instances are written expanded (ids `instance/inner`).
pub fn to_file(graph: &Graph) -> MaterialFile {
    let mut file = MaterialFile {
        name: graph.name.clone(),
        textures: Entries::default(),
        uniforms: Entries::default(),
        subgraphs: Entries::default(),
        nodes: Entries::default(),
        outputs: Entries::default(),
    };
    let source_ref = |s: &Source| -> InputRef {
        match s {
            Source::Output { node, port: None } => InputRef::Node(graph.node(*node).id.clone()),
            Source::Output {
                node,
                port: Some(p),
            } => InputRef::Port(graph.node(*node).id.clone(), p.clone()),
            Source::Value(v) => InputRef::Value(Floats::from_flat(&v.to_floats())),
            Source::Builtin(b) => InputRef::Node(format!("@{}", b.name())),
        }
    };
    for (_, n) in graph.nodes() {
        let options = n.node.options();
        let text = |k: &str| match options.get(k) {
            Some(OptionValue::Text(s)) => Some(s.clone()),
            _ => None,
        };
        match n.node.kind() {
            "texture" if n.inputs.is_empty() && n.params.is_empty() => {
                file.textures.0.push((
                    n.id.clone(),
                    TextureDecl {
                        source: text("source").unwrap_or_default(),
                        dimension: text("dimension"),
                        color_space: text("color_space"),
                        address: text("address"),
                    },
                ));
            }
            "uniform" if n.inputs.is_empty() => {
                file.uniforms.0.push((
                    n.id.clone(),
                    UniformDecl {
                        ty: text("type").unwrap_or_else(|| "f32".into()),
                        default: n.params.get("value").map(|v| Floats::from_flat(&v.0)),
                    },
                ));
            }
            kind => {
                file.nodes.0.push((
                    n.id.clone(),
                    NodeDecl {
                        kind: kind.to_string(),
                        options: Entries(options.0.into_iter().collect()),
                        params: Entries(
                            n.params
                                .iter()
                                .map(|(k, v)| (k.clone(), Floats::from_flat(&v.0)))
                                .collect(),
                        ),
                        inputs: Entries(
                            n.inputs
                                .iter()
                                .map(|(k, s)| (k.clone(), source_ref(s)))
                                .collect(),
                        ),
                    },
                ));
            }
        }
    }
    for (name, s) in graph.outputs() {
        file.outputs.0.push((name.clone(), source_ref(s)));
    }
    file
}

/// RON text of a graph.
pub fn save_str(graph: &Graph) -> String {
    let config = ron::ser::PrettyConfig::new()
        .struct_names(true)
        .indentor("    ".to_string());
    ron_options()
        .to_string_pretty(&to_file(graph), config)
        .unwrap_or_else(|e| format!("// cannot serialize: {e}"))
}
