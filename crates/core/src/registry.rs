//! Node kinds by name, as RON files spell them. Built-in kinds and those of other crates
//! register the same way: [`Registry::register`] with a factory from [`Options`].

use crate::graph::Subgraph;
use crate::node::{Node, Options};
use std::collections::BTreeMap;
use std::sync::Arc;

/// Makes a node instance from its options; the message of an `Err` names the bad option.
pub type NodeFactory = Arc<dyn Fn(&Options) -> Result<Arc<dyn Node>, String> + Send + Sync>;

#[derive(Clone)]
pub enum KindEntry {
    Node {
        doc: &'static str,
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
    #[error("bad options for `{kind}`: {message}")]
    BadOptions { kind: String, message: String },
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

    /// A registry holding core's generic nodes (`geometry`, `uniform`, `texture`, `math`,
    /// `swizzle`, `combine`, `split`).
    pub fn with_std() -> Self {
        let mut r = Self::new();
        crate::std_nodes::register(&mut r);
        r
    }

    /// Registers (or replaces) a node kind.
    pub fn register(
        &mut self,
        kind: &str,
        doc: &'static str,
        factory: impl Fn(&Options) -> Result<Arc<dyn Node>, String> + Send + Sync + 'static,
    ) {
        self.kinds.insert(
            kind.to_string(),
            KindEntry::Node {
                doc,
                factory: Arc::new(factory),
            },
        );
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
                factory(options).map_err(|message| RegistryError::BadOptions {
                    kind: kind.to_string(),
                    message,
                })
            }
            Some(KindEntry::Subgraph(_)) => Err(RegistryError::BadOptions {
                kind: kind.to_string(),
                message: "is a subgraph; instantiate it with Graph::instance".into(),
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
    pub fn kinds(&self) -> impl Iterator<Item = (&str, Option<&'static str>)> {
        self.kinds.iter().map(|(k, e)| {
            (
                k.as_str(),
                match e {
                    KindEntry::Node { doc, .. } => Some(*doc),
                    KindEntry::Subgraph(_) => None,
                },
            )
        })
    }
}

/// Names longer than this get no suggestion: typos are made in names people type, and the
/// edit distance costs the product of the two lengths.
const MAX_SUGGEST_CHARS: usize = 64;

/// The candidate nearest to `name` by edit distance, if it is near enough to be a typo.
/// Bounded work: candidates whose length differs by more than the allowed distance are skipped
/// without comparing, and names over [`MAX_SUGGEST_CHARS`] characters are not compared at all.
pub fn closest<'a>(name: &str, candidates: impl Iterator<Item = &'a str>) -> Option<&'a str> {
    let len = name.chars().count();
    if len > MAX_SUGGEST_CHARS {
        return None;
    }
    let limit = (len / 3).max(2);
    candidates
        .filter(|c| {
            let n = c.chars().count();
            n <= MAX_SUGGEST_CHARS && n.abs_diff(len) <= limit
        })
        .map(|c| (edit_distance(name, c), c))
        .filter(|(d, _)| *d <= limit)
        .min()
        .map(|(_, c)| c)
}

fn edit_distance(a: &str, b: &str) -> usize {
    let a: Vec<char> = a.chars().collect();
    let b: Vec<char> = b.chars().collect();
    let mut prev: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.iter().enumerate() {
        let mut row = vec![i + 1; b.len() + 1];
        for (j, cb) in b.iter().enumerate() {
            row[j + 1] = (prev[j] + usize::from(ca != cb))
                .min(prev[j + 1] + 1)
                .min(row[j] + 1);
        }
        prev = row;
    }
    prev[b.len()]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn suggests_near_names_only() {
        let names = ["perturb-normal", "parallax-offset", "phong"];
        assert_eq!(
            closest("perturb-norml", names.into_iter()),
            Some("perturb-normal")
        );
        assert_eq!(closest("phnog", names.into_iter()), Some("phong"));
        assert_eq!(closest("completely-else", names.into_iter()), None);
    }

    #[test]
    fn long_names_get_no_suggestion_and_cost_nothing() {
        let long_a = "a".repeat(300_000);
        let long_b = format!("{}b", "a".repeat(299_999));
        assert_eq!(closest(&long_a, [long_b.as_str()].into_iter()), None);
        // A short name is never compared with a long candidate.
        assert_eq!(
            closest("phong", [long_b.as_str(), "phong"].into_iter()),
            Some("phong")
        );
    }
}
