//! What every body builder of a module reads: the shape the host chose, and the names the
//! emitter handed out before any body is built (node outputs, parameters, prefixes).

use super::interface::Interface;
use crate::builder::expr::{Expr, ValueId};
use crate::link::Linked;

/// How the body is wrapped, which a host's interface decides: entry points fed by vertex
/// attributes, varyings and the frame block, or plain functions of a surface record.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Shape {
    /// `vs_main` / `fs_main`: the frame block at group 0, the material block and the
    /// texture/sampler pairs at group 1 (see [`crate::reflect`]).
    EntryPoints,
    /// One function per material output, `fn(surface: Surface, material: Material, textures..)`,
    /// with no entry point and no binding: the caller's own `main` fills the surface record.
    /// Vertex-stage nodes run inside the function (at the caller's rate); the reflection's
    /// `varyings` name their outputs the rest of the body reads (`n<k>_<port>`, the values the
    /// functions bind), so a host with its own vertex stage can compute them there (three-tsl:
    /// TSL `varying()`).
    Functions,
}

/// The variable the function shape's surface record is passed in.
pub(crate) const SURFACE_VAR: &str = "surface";

/// A few values per node, stored in one list (a vector per node was an allocation per node,
/// three times over, for every module).
pub(crate) struct PerNode<T> {
    items: Vec<T>,
    /// Where node `k`'s values end in `items`.
    ends: Vec<u32>,
}

impl<T> PerNode<T> {
    /// Node by node, the values `of` appends for each of the `nodes`.
    pub fn build(nodes: usize, mut of: impl FnMut(usize, &mut Vec<T>)) -> Self {
        let mut items = Vec::with_capacity(nodes * 2);
        let mut ends = Vec::with_capacity(nodes);
        for k in 0..nodes {
            of(k, &mut items);
            ends.push(u32::try_from(items.len()).expect("fewer than 2^32 values"));
        }
        PerNode { items, ends }
    }
}

impl<T> std::ops::Index<usize> for PerNode<T> {
    type Output = [T];
    fn index(&self, k: usize) -> &[T] {
        let start = if k == 0 { 0 } else { self.ends[k - 1] as usize };
        &self.items[start..self.ends[k] as usize]
    }
}

/// Every node's name prefix, `n<topological index>`, in one string.
pub(crate) struct Prefixes {
    text: String,
    ends: Vec<u32>,
}

impl Prefixes {
    pub fn new(nodes: usize) -> Prefixes {
        let mut text = String::with_capacity(nodes * 6);
        let mut ends = Vec::with_capacity(nodes);
        for k in 0..nodes {
            text.push('n');
            crate::types::push_decimal(&mut text, k);
            ends.push(text.len() as u32);
        }
        Prefixes { text, ends }
    }
    pub fn get(&self, k: usize) -> &str {
        let start = if k == 0 { 0 } else { self.ends[k - 1] as usize };
        &self.text[start..self.ends[k] as usize]
    }
}

/// Names of everything a node's code may read from other nodes.
pub(crate) struct Shared<'a> {
    pub linked: &'a Linked,
    pub interface: &'a Interface,
    /// Per node, the value id of each output port (`None` for resource outputs).
    pub outputs: PerNode<Option<ValueId>>,
    /// Per node, the parameter expressions.
    pub params: PerNode<Expr>,
    /// Per node, the prefix of its names: `n<topological index>`.
    pub prefixes: Prefixes,
    pub shape: Shape,
    /// Function shape: the host runs the vertex-stage nodes in a vertex stage of its own
    /// ([`super::entry::vertex_function_body`]), and the output functions read their outputs from the
    /// surface record (fields named as the varyings) instead of computing them.
    pub host_vertex: bool,
}
