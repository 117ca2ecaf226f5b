//! Byte ranges of the emitted WGSL and the node whose code they hold: naga's spans map back to
//! node ids (and, through them, RON positions).

use crate::error::NodeAt;
use std::ops::Range;
use std::sync::Arc;

#[derive(Debug, Clone, Default, PartialEq)]
pub struct SourceMap {
    ranges: Vec<(Range<usize>, usize)>,
    nodes: Arc<[NodeAt]>,
}

impl SourceMap {
    pub(crate) fn new(nodes: Arc<[NodeAt]>) -> Self {
        SourceMap {
            ranges: Vec::new(),
            nodes,
        }
    }
    pub(crate) fn push(&mut self, range: Range<usize>, node: usize) {
        self.ranges.push((range, node));
    }
    /// The node whose code contains byte `offset`.
    pub fn node_at(&self, offset: usize) -> Option<&NodeAt> {
        self.ranges
            .iter()
            .filter(|(r, _)| r.contains(&offset))
            .min_by_key(|(r, _)| r.len())
            .map(|(_, n)| &self.nodes[*n])
    }
    /// The live node `id` (with its RON position when it has one): how a back end that knows
    /// a node only by its id (a binding's `nodes`) names where it was written.
    pub fn node(&self, id: &str) -> Option<&NodeAt> {
        self.nodes.iter().find(|n| n.id == id)
    }
    /// Every node replaced by `f` of it (a cached material handed to a graph with other ids).
    pub(crate) fn relabel(&mut self, f: impl Fn(&NodeAt) -> NodeAt) {
        self.nodes = self.nodes.iter().map(f).collect();
    }
    /// The material's nodes in topological order (a node index of [`SourceMap::ranges`]; the
    /// `k` of core's value names `n<k>_<port>`).
    pub fn nodes(&self) -> &[NodeAt] {
        &self.nodes
    }
    /// Every (range, node index) pair, in output order.
    pub fn ranges(&self) -> impl Iterator<Item = (Range<usize>, usize)> + '_ {
        self.ranges.iter().cloned()
    }
    /// Every (range, node id) pair, in output order.
    pub fn entries(&self) -> impl Iterator<Item = (Range<usize>, &str)> {
        self.ranges
            .iter()
            .map(|(r, n)| (r.clone(), self.nodes[*n].id.as_str()))
    }
}
