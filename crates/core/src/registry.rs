//! Node kinds by name, as RON files spell them. Built-in kinds and those of other crates
//! register the same way: [`Registry::register`] with a factory from [`Options`].

use crate::declare::DeclaredNode;
use crate::graph::Subgraph;
use crate::node::Node;
use crate::signature::{OptionError, Options};
use std::collections::BTreeMap;
use std::sync::Arc;

/// Makes a node instance from its options; the message of an `Err` names the bad option.
pub type NodeFactory = Arc<dyn Fn(&Options) -> Result<Arc<dyn Node>, OptionError> + Send + Sync>;

#[derive(Clone)]
pub enum KindEntry {
    Node {
        /// What people read (`shadeloom nodes`, node editors).
        doc: Arc<str>,
        factory: NodeFactory,
    },
    Subgraph(Arc<Subgraph>),
}

/// The set of node kinds a material may use.
#[derive(Clone, Default)]
pub struct Registry {
    kinds: BTreeMap<String, KindEntry>,
}

impl std::fmt::Debug for Registry {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_list().entries(self.kinds.keys()).finish()
    }
}

#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum RegistryError {
    #[error("unknown node kind `{kind}`{}", did_you_mean(.suggestion))]
    UnknownKind {
        kind: String,
        suggestion: Option<String>,
    },
    #[error("bad options for `{kind}`: {error}")]
    BadOptions {
        kind: String,
        #[source]
        error: OptionError,
    },
    #[error("`{kind}` is a subgraph; instantiate it with Graph::instance")]
    Subgraph { kind: String },
}

fn did_you_mean(s: &Option<String>) -> String {
    s.as_ref()
        .map(|s| format!(" (did you mean `{s}`?)"))
        .unwrap_or_default()
}

impl Registry {
    /// An empty registry.
    pub fn new() -> Self {
        Self::default()
    }

    /// Registers (or replaces) a node kind.
    pub fn register(
        &mut self,
        kind: &str,
        doc: impl Into<Arc<str>>,
        factory: impl Fn(&Options) -> Result<Arc<dyn Node>, OptionError> + Send + Sync + 'static,
    ) {
        self.kinds.insert(
            kind.to_string(),
            KindEntry::Node {
                doc: doc.into(),
                factory: Arc::new(factory),
            },
        );
    }

    /// Registers a kind declared with [`node_ports!`](crate::node_ports): its name, its
    /// description and its factory all come from the declaration.
    pub fn register_declared<N: DeclaredNode>(&mut self) {
        self.register(N::KIND, N::describe(), |o| {
            Ok(Arc::new(N::from_options(o)?) as Arc<dyn Node>)
        });
    }

    /// Registers a subgraph as a kind: instances are expanded in place.
    pub fn register_subgraph(&mut self, subgraph: Subgraph) {
        self.kinds.insert(
            subgraph.name.clone(),
            KindEntry::Subgraph(Arc::new(subgraph)),
        );
    }

    pub fn get(&self, kind: &str) -> Option<&KindEntry> {
        self.kinds.get(kind)
    }

    /// Makes a node of a registered (non-subgraph) kind.
    pub fn create(&self, kind: &str, options: &Options) -> Result<Arc<dyn Node>, RegistryError> {
        match self.kinds.get(kind) {
            Some(KindEntry::Node { factory, .. }) => {
                factory(options).map_err(|error| RegistryError::BadOptions {
                    kind: kind.to_string(),
                    error,
                })
            }
            Some(KindEntry::Subgraph(_)) => Err(RegistryError::Subgraph {
                kind: kind.to_string(),
            }),
            None => Err(self.unknown(kind)),
        }
    }

    pub(crate) fn unknown(&self, kind: &str) -> RegistryError {
        RegistryError::UnknownKind {
            kind: kind.to_string(),
            suggestion: closest(kind, self.kinds.keys().map(String::as_str)).map(str::to_string),
        }
    }

    /// Registered kind names, sorted, with their docs (`None` for subgraphs).
    pub fn kinds(&self) -> impl Iterator<Item = (&str, Option<&str>)> {
        self.kinds.iter().map(|(k, e)| {
            (
                k.as_str(),
                match e {
                    KindEntry::Node { doc, .. } => Some(&**doc),
                    KindEntry::Subgraph(_) => None,
                },
            )
        })
    }
}

pub use crate::suggest::closest;
