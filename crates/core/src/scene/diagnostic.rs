//! What the compiler did for the scene, node by node: every fold, fallback, constant and
//! variant choice, returned with the compiled material (the CLI prints them).

use crate::location::NodeAt;
use std::fmt;

/// One thing the compiler did (or could not do) for the scene.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Diagnostic {
    /// The node it concerns; `None` for the scene as a whole.
    pub node: Option<NodeAt>,
    pub kind: DiagnosticKind,
    pub message: String,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum DiagnosticKind {
    /// A node folded away what cannot contribute in this scene.
    Fold,
    /// A node took a variant that works with what the scene lacks (no tangents ...).
    Fallback,
    /// A parameter became a compile-time constant (it left the uniform block).
    Constant,
    /// The error-budget selection picked a variant.
    Selection,
    /// The scene names something the compiler could not use (an id the material lacks, a
    /// constant texture whose readers do not fold).
    Unused,
}

impl DiagnosticKind {
    pub fn label(self) -> &'static str {
        match self {
            DiagnosticKind::Fold => "folded",
            DiagnosticKind::Fallback => "fallback",
            DiagnosticKind::Constant => "constant",
            DiagnosticKind::Selection => "selected",
            DiagnosticKind::Unused => "unused",
        }
    }
}

impl Diagnostic {
    pub fn new(node: Option<NodeAt>, kind: DiagnosticKind, message: impl Into<String>) -> Self {
        Diagnostic {
            node,
            kind,
            message: message.into(),
        }
    }
}

impl fmt::Display for Diagnostic {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match &self.node {
            Some(n) => write!(f, "{}: {n}: {}", self.kind.label(), self.message),
            None => write!(f, "{}: scene: {}", self.kind.label(), self.message),
        }
    }
}
