//! Checks of a whole material file beyond single references: keys repeated in any map, subgraph
//! names that would hide a registered kind, and, once the graph is built, what the linker would
//! otherwise report without a location (no `color` output, ids clashing after expansion,
//! cycles among the nodes the outputs reach).

use super::errors::{MaterialError, MaterialErrorKind, list};
use super::loader::Loader;
use super::locate::Pos;
use super::{Entries, MaterialFile, NodeDecl};
use crate::graph::{COLOR_OUTPUT, Graph, NodeRef, Source};
use crate::suggest::closest;
use std::collections::HashMap;

impl Loader<'_> {
    /// Every key of `entries` at `path` that repeats an earlier one.
    fn duplicates<T>(&self, entries: &Entries<T>, path: &[&str], section: &str) {
        let mut first: HashMap<&str, usize> = HashMap::new();
        let tree = path.iter().try_fold(self.spans, |t, k| t.child(k));
        for (i, (key, _)) in entries.0.iter().enumerate() {
            let pos_of = |i: usize| {
                tree.and_then(|t| t.children.get(i))
                    .map(|(_, t)| t.pos)
                    .unwrap_or_default()
            };
            match first.get(key.as_str()) {
                Some(&j) => {
                    self.fail(
                        pos_of(i),
                        MaterialErrorKind::DuplicateKey {
                            section: section.to_string(),
                            key: key.clone(),
                            first_line: pos_of(j).line,
                        },
                    );
                }
                None => {
                    first.insert(key, i);
                }
            }
        }
    }

    fn node_duplicates(&self, n: &NodeDecl, path: &[&str], id: &str) {
        let at = |s: &'static str| -> Vec<&str> { [path, &[s]].concat() };
        self.duplicates(
            &n.options,
            &at("options"),
            &format!("the options of `{id}`"),
        );
        self.duplicates(&n.params, &at("params"), &format!("the params of `{id}`"));
        self.duplicates(&n.inputs, &at("inputs"), &format!("the inputs of `{id}`"));
    }

    /// Duplicate keys everywhere except node ids (reported as duplicate ids), and subgraph names
    /// that would hide a registered kind.
    pub(super) fn check_keys(&self, decl: &MaterialFile) {
        self.duplicates(&decl.outputs, &["outputs"], "the outputs");
        self.duplicates(&decl.subgraphs, &["subgraphs"], "the subgraphs");
        for (id, n) in &decl.nodes.0 {
            self.node_duplicates(n, &["nodes", id], id);
        }
        for (i, (name, sub)) in decl.subgraphs.0.iter().enumerate() {
            if self.registry.get(name).is_some() {
                self.fail(
                    self.section_pos("subgraphs", i),
                    MaterialErrorKind::BadSubgraph {
                        name: name.clone(),
                        message: "has the name of a registered node kind; rename the subgraph"
                            .into(),
                    },
                );
            }
            let base = ["subgraphs", name.as_str()];
            self.duplicates(&sub.outputs, &[&base[..], &["outputs"]].concat(), "outputs");
            self.duplicates(&sub.inputs, &[&base[..], &["inputs"]].concat(), "inputs");
            for (id, n) in &sub.nodes.0 {
                self.node_duplicates(n, &[&base[..], &["nodes", id]].concat(), id);
            }
        }
    }

    /// Checks the linker makes too, here with a location: the `color` output, ids clashing
    /// after expansion, and cycles among the nodes the outputs reach.
    pub(super) fn whole_graph_checks(&self, graph: &Graph, decl: &MaterialFile) {
        if !graph.outputs().contains_key(COLOR_OUTPUT) {
            let names: Vec<&str> = decl.outputs.0.iter().map(|(k, _)| k.as_str()).collect();
            let pos = self
                .spans
                .child("outputs")
                .map(|t| t.pos)
                .unwrap_or(self.spans.pos);
            self.fail(
                pos,
                MaterialErrorKind::MissingColorOutput {
                    known: list(&names),
                    suggestion: closest(COLOR_OUTPUT, names.iter().copied()).map(str::to_string),
                },
            );
        }
        let location_of = |r: NodeRef| {
            graph
                .node(r)
                .location
                .clone()
                .unwrap_or(self.at(Pos::default()))
        };
        for id in &graph.duplicate_ids {
            let mut nodes = graph.nodes().filter(|(_, n)| &n.id == id);
            let instance = id.rsplit_once('/').map_or(id.as_str(), |(a, _)| a);
            if let Some((r, _)) = nodes.next() {
                self.errors.borrow_mut().push(MaterialError {
                    location: location_of(r),
                    kind: MaterialErrorKind::DuplicateExpandedId {
                        id: id.clone(),
                        instance: instance.to_string(),
                    },
                });
            }
        }
        if let Some(cycle) = find_cycle(graph) {
            self.errors.borrow_mut().push(MaterialError {
                location: location_of(cycle[0]),
                kind: MaterialErrorKind::Cycle {
                    nodes: cycle.iter().map(|&r| graph.node(r).id.clone()).collect(),
                },
            });
        }
    }
}

/// A cycle among the nodes reachable from the outputs (iterative, linear in the graph), as the
/// nodes in input order ending where it started.
fn find_cycle(graph: &Graph) -> Option<Vec<NodeRef>> {
    #[derive(Clone, Copy, PartialEq)]
    enum Mark {
        New,
        Open,
        Done,
    }
    let inputs_of = |r: NodeRef| -> Vec<NodeRef> {
        graph
            .node(r)
            .inputs
            .values()
            .filter_map(|s| match s {
                Source::Output { node, .. } if node.index() < graph.len() => Some(*node),
                _ => None,
            })
            .collect()
    };
    let mut mark = vec![Mark::New; graph.len()];
    let roots: Vec<NodeRef> = graph
        .outputs()
        .values()
        .filter_map(|s| match s {
            Source::Output { node, .. } if node.index() < graph.len() => Some(*node),
            _ => None,
        })
        .collect();
    for root in roots {
        if mark[root.index()] != Mark::New {
            continue;
        }
        // The DFS path: each node with the inputs still to visit.
        let mut path: Vec<(NodeRef, Vec<NodeRef>)> = vec![(root, inputs_of(root))];
        mark[root.index()] = Mark::Open;
        while let Some((node, pending)) = path.last_mut() {
            let node = *node;
            match pending.pop() {
                Some(next) => match mark[next.index()] {
                    Mark::New => {
                        mark[next.index()] = Mark::Open;
                        path.push((next, inputs_of(next)));
                    }
                    Mark::Open => {
                        let start = path.iter().position(|(n, _)| *n == next).unwrap_or(0);
                        let mut cycle: Vec<NodeRef> =
                            path[start..].iter().map(|(n, _)| *n).collect();
                        cycle.push(next);
                        return Some(cycle);
                    }
                    Mark::Done => {}
                },
                None => {
                    mark[node.index()] = Mark::Done;
                    path.pop();
                }
            }
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use crate::Registry;
    use crate::material::{MaterialErrorKind, load_str_with};

    fn chain(n: usize) -> String {
        let mut text = String::from(
            "Material(name: \"chain\", uniforms: { \"u\": (type: \"f32\", default: 1.0) }, nodes: {\n",
        );
        let mut prev = "u".to_string();
        for i in 0..n {
            text.push_str(&format!(
                "\"n{i}\": (kind: \"math\", options: {{ \"op\": \"add\", \"type\": \"f32\" }}, inputs: {{ \"a\": \"{prev}\", \"b\": 0.5 }}),\n"
            ));
            prev = format!("n{i}");
        }
        text + &format!("}}, outputs: {{ \"color\": \"{prev}\" }})")
    }

    #[test]
    fn a_100k_node_chain_loads_and_the_node_limit_is_exact() {
        let registry = Registry::with_std();
        let limits = crate::Limits::default();
        let g = load_str_with(&chain(100_000), "c.ron", &registry, &limits).expect("loads");
        assert_eq!(g.len(), 100_001);
        let tight = crate::Limits {
            max_nodes: 100_000,
            ..limits
        };
        let e = load_str_with(&chain(100_000), "c.ron", &registry, &tight).unwrap_err();
        assert_eq!(e.0.len(), 1, "a limit stops the load: {e}");
        assert!(matches!(&e.0[0].kind, MaterialErrorKind::Limit(l) if l.found == 100_001));
    }

    #[test]
    fn a_cycle_through_a_subgraph_is_found_and_located() {
        let text = r#"Material(
    name: "c",
    subgraphs: { "s": (nodes: { "x": (kind: "math", options: { "op": "add", "type": "f32" }, inputs: { "b": 1.0 }) },
                       inputs: { "in": [("x", "a")] }, outputs: { "out": "x" }) },
    nodes: { "i": (kind: "s", inputs: { "in": "i" }) },
    outputs: { "color": "i" },
)"#;
        let e =
            load_str_with(text, "c.ron", &Registry::with_std(), &Default::default()).unwrap_err();
        assert!(
            matches!(&e.0[0].kind, MaterialErrorKind::Cycle { nodes } if nodes == &["i/x", "i/x"]),
            "{e}"
        );
        assert_eq!(e.0[0].location.line, 3);
    }
}
