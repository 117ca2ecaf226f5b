//! Where things were written: a [`Location`] in a RON file and a [`NodeAt`], a node as errors
//! and diagnostics name it. The lowest layer of core, so every layer above (graph, scene,
//! linker, emitter, loaders) can name a node without depending on the others.

use std::fmt;

/// Where a node was written in a RON file (1-based line and column; line 0 = the whole file).
#[derive(Debug, Clone, PartialEq, Eq, Hash, PartialOrd, Ord, serde::Serialize)]
pub struct Location {
    pub file: String,
    pub line: usize,
    pub column: usize,
}

impl fmt::Display for Location {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.line == 0 {
            write!(f, "{}", self.file)
        } else {
            write!(f, "{}:{}:{}", self.file, self.line, self.column)
        }
    }
}

/// A node as errors name it: its id and, for RON materials, its file location.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct NodeAt {
    pub id: String,
    pub location: Option<Location>,
}

impl NodeAt {
    /// A place without a RON position (core's own outputs, graphs built in Rust).
    pub fn unlocated(id: &str) -> NodeAt {
        NodeAt {
            id: id.to_string(),
            location: None,
        }
    }
}

impl fmt::Display for NodeAt {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match &self.location {
            Some(l) => write!(f, "node `{}` ({l})", self.id),
            None => write!(f, "node `{}`", self.id),
        }
    }
}
