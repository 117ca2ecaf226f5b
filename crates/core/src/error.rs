//! Errors of building, linking, emitting and validating a material. Every error about a node
//! names it (its id, and where it was written when it came from a RON file).

use crate::location::Location;
pub use crate::location::NodeAt;
use crate::suggest::did_you_mean as suggest;
use crate::types::{ParamType, ValueType};

#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum GraphError {
    #[error("node id `{id}` is used by more than one node")]
    DuplicateId { id: String },
    #[error("the material has no `color` output{}; outputs: {known}", suggest(.suggestion))]
    MissingColorOutput {
        known: String,
        suggestion: Option<String>,
        /// Where the outputs were written (the first one), when known.
        location: Option<Location>,
    },
    #[error(
        "material output `{output}`{} is {ty}: `color` must be vec4, vec3 or f32, other outputs any non-resource type",
        .location.as_ref().map(|l| format!(" ({l})")).unwrap_or_default()
    )]
    BadOutputType {
        output: String,
        ty: ValueType,
        /// Where the output is declared in its RON file ([`crate::Graph::output_location`]).
        location: Option<Location>,
    },
    #[error("{node} (kind `{kind}`) has no input `{port}`{}; inputs: {known}", suggest(.suggestion))]
    UnknownInput {
        node: NodeAt,
        kind: String,
        port: String,
        known: String,
        suggestion: Option<String>,
    },
    #[error(
        "{consumer} reads output `{port}` of {node}, which has no such output{}; outputs: {known}",
        suggest(.suggestion)
    )]
    UnknownOutput {
        consumer: String,
        node: NodeAt,
        port: String,
        known: String,
        suggestion: Option<String>,
    },
    #[error("{node} (kind `{kind}`) has no parameter `{param}`{}; parameters: {known}", suggest(.suggestion))]
    UnknownParam {
        node: NodeAt,
        kind: String,
        param: String,
        known: String,
        suggestion: Option<String>,
    },
    #[error("{node}: parameter `{param}` is {ty} ({expected} floats), got {got} values")]
    BadParamValue {
        node: NodeAt,
        param: String,
        ty: ParamType,
        expected: usize,
        got: usize,
    },
    #[error("{node}: parameter `{param}` holds a non-finite value")]
    NonFiniteParam { node: NodeAt, param: String },
    #[error("{node}: input `{port}` is a non-finite constant (WGSL has no literal for it)")]
    NonFiniteConstant { node: NodeAt, port: String },
    #[error("type mismatch: output `{from_port}` of {from} is {from_type}, but input `{to_port}` of {to} is {to_type}{}", hint(*.from_type, *.to_type))]
    TypeMismatch {
        from: NodeAt,
        from_port: String,
        from_type: ValueType,
        to: NodeAt,
        to_port: String,
        to_type: ValueType,
    },
    #[error("{node}: required input `{port}` ({ty}) is not connected")]
    MissingInput {
        node: NodeAt,
        port: String,
        ty: ValueType,
    },
    #[error("cycle through nodes {}", .nodes.iter().map(|n| format!("`{n}`")).collect::<Vec<_>>().join(" -> "))]
    Cycle { nodes: Vec<String> },
    #[error(
        "{node} runs in the vertex stage but input `{port}` comes from fragment-stage {source_node}"
    )]
    StageMismatch {
        node: NodeAt,
        port: String,
        source_node: NodeAt,
    },
    #[error(
        "output `{port}` of vertex-stage {node} is {ty}, which cannot be interpolated to the fragment stage"
    )]
    NotInterpolatable {
        node: NodeAt,
        port: String,
        ty: ValueType,
    },
    #[error(
        "{node}: output `{port}` is a resource ({ty}) but the node owns no resource of that name"
    )]
    UnboundResource {
        node: NodeAt,
        port: String,
        ty: ValueType,
    },
    #[error("{node} needs the mesh attribute `{attribute}`, which the scene's mesh does not have")]
    MissingAttribute { node: NodeAt, attribute: String },
    #[error("{node}: node implementation error: {message}")]
    NodeMisuse { node: NodeAt, message: String },
    #[error(
        "helper function `{name}` is defined differently by nodes of kind `{first}` and `{second}`"
    )]
    HelperConflict {
        name: String,
        first: String,
        second: String,
    },
    #[error("subgraph `{subgraph}` (instance `{instance}`) has no {direction} `{port}`")]
    UnknownSubgraphPort {
        subgraph: String,
        instance: String,
        port: String,
        direction: &'static str,
    },
    #[error("{node}: {message}")]
    BadNode { node: NodeAt, message: String },
}

fn hint(from: ValueType, to: ValueType) -> &'static str {
    match (from.components(), to.components()) {
        (Some(a), Some(b)) if a > b => " (narrowing needs an explicit `swizzle` node)",
        _ => "",
    }
}

/// A failure of naga on emitted WGSL, attributed to the node whose code holds the span.
#[derive(Debug, Clone, thiserror::Error)]
#[error("{stage} failed{}: {message}", .node.as_ref().map(|n| format!(" in the code of {n}")).unwrap_or_default())]
pub struct NagaError {
    pub stage: &'static str,
    pub node: Option<NodeAt>,
    /// naga's diagnostic with the offending WGSL quoted.
    pub message: String,
    /// Byte range in the emitted WGSL that naga points at first.
    pub span: Option<std::ops::Range<usize>>,
    /// naga's own typed error, spans and all.
    #[source]
    pub source: NagaSource,
}

/// naga's typed error behind a [`NagaError`].
#[derive(Debug, Clone, thiserror::Error)]
pub enum NagaSource {
    #[error("{0}")]
    Parse(naga::front::wgsl::ParseError),
    #[error("{0}")]
    Validation(naga::WithSpan<naga::valid::ValidationError>),
    #[error("{0}")]
    Layout(naga::proc::LayoutError),
    /// Something the reflection expected of the module is missing.
    #[error("{0}")]
    Reflection(String),
}

impl PartialEq for NagaError {
    /// Equal when they say the same thing about the same place (naga's errors have no `==`).
    fn eq(&self, other: &Self) -> bool {
        (self.stage, &self.node, &self.message, &self.span)
            == (other.stage, &other.node, &other.message, &other.span)
    }
}

#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum CompileError {
    #[error(transparent)]
    Graph(#[from] GraphError),
    #[error(transparent)]
    Naga(#[from] NagaError),
    #[error("{target} back end failed: {message}")]
    Backend { target: String, message: String },
}

impl CompileError {
    /// The node the error is about, if any.
    pub fn node(&self) -> Option<&NodeAt> {
        match self {
            CompileError::Naga(e) => e.node.as_ref(),
            CompileError::Graph(g) => match g {
                GraphError::UnknownInput { node, .. }
                | GraphError::UnknownOutput { node, .. }
                | GraphError::UnknownParam { node, .. }
                | GraphError::BadParamValue { node, .. }
                | GraphError::NonFiniteParam { node, .. }
                | GraphError::NonFiniteConstant { node, .. }
                | GraphError::MissingInput { node, .. }
                | GraphError::StageMismatch { node, .. }
                | GraphError::NotInterpolatable { node, .. }
                | GraphError::UnboundResource { node, .. }
                | GraphError::MissingAttribute { node, .. }
                | GraphError::NodeMisuse { node, .. }
                | GraphError::BadNode { node, .. } => Some(node),
                GraphError::TypeMismatch { to, .. } => Some(to),
                _ => None,
            },
            CompileError::Backend { .. } => None,
        }
    }

    /// Where in its RON file the error points: the node's location, or a material output's.
    pub fn location(&self) -> Option<&Location> {
        match self {
            CompileError::Graph(
                GraphError::BadOutputType { location, .. }
                | GraphError::MissingColorOutput { location, .. },
            ) => location.as_ref(),
            _ => self.node().and_then(|n| n.location.as_ref()),
        }
    }
}
