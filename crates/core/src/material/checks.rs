//! Checks of a whole material file beyond single references: keys repeated in any map, subgraph
//! names that would hide a registered kind, and, once the graph is built, what the linker would
//! otherwise report without a location (no `color` output, ids clashing after expansion,
//! cycles among the nodes the outputs reach).

use super::errors::{MaterialError, MaterialErrorKind};
use super::loader::Loader;
use super::locate::Pos;
use super::{Entries, MaterialFile, NodeDecl};
use crate::error::GraphError;
use crate::graph::{Graph, NodeRef};
use crate::link;
use std::collections::HashMap;

impl Loader<'_> {
    /// Every key of `entries` at `path` that repeats an earlier one.
    fn duplicates<T>(&self, entries: &Entries<T>, path: &[&str], section: &str) {
        self.duplicates_in(entries, (path, None), || section.to_string());
    }

    /// [`Self::duplicates`] of the section at `path` (and then `last`), its name made only when
    /// a key repeats.
    fn duplicates_in<T>(
        &self,
        entries: &Entries<T>,
        (path, last): (&[&str], Option<&str>),
        section: impl Fn() -> String,
    ) {
        let keys = &entries.0;
        if keys.len() < 2 {
            return;
        }
        // Small sections (a node's few inputs) compare in place; large ones use a table.
        let mut table: HashMap<&str, usize> = HashMap::new();
        let mut first_of = |i: usize, key: &str| -> Option<usize> {
            if keys.len() <= 8 {
                return keys[..i].iter().position(|(k, _)| k == key);
            }
            match table.get(key) {
                Some(&j) => Some(j),
                None => {
                    table.insert(keys[i].0.as_str(), i);
                    None
                }
            }
        };
        for (i, (key, _)) in keys.iter().enumerate() {
            let Some(j) = first_of(i, key) else {
                continue;
            };
            let tree = self
                .spans
                .get(path)
                .and_then(|t| last.map_or(Some(t), |l| t.child(l)));
            let pos_of = |i: usize| {
                tree.and_then(|t| t.children.get(i))
                    .map(|(_, t)| t.pos)
                    .unwrap_or_default()
            };
            self.fail(
                pos_of(i),
                MaterialErrorKind::DuplicateKey {
                    section: section(),
                    key: key.clone(),
                    first_line: pos_of(j).line,
                },
            );
        }
    }

    fn node_duplicates(&self, n: &NodeDecl, path: &[&str], id: &str) {
        let name = |section: &'static str| move || format!("the {section} of `{id}`");
        self.duplicates_in(&n.options, (path, Some("options")), name("options"));
        self.duplicates_in(&n.params, (path, Some("params")), name("params"));
        self.duplicates_in(&n.inputs, (path, Some("inputs")), name("inputs"));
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

    /// The linker's whole-graph checks run here to give their errors a location: the `color`
    /// output and cycles among the nodes the outputs reach (the linker's own functions), and
    /// ids clashing after expansion (with the instance that made the clash).
    pub(super) fn whole_graph_checks(&self, graph: &Graph, decl: &MaterialFile) {
        let names = decl.outputs.0.iter().map(|(k, _)| k.as_str());
        if let Err(e) = link::check_color_output(names) {
            let pos = self
                .spans
                .child("outputs")
                .map(|t| t.pos)
                .unwrap_or(self.spans.pos);
            self.fail(pos, MaterialErrorKind::Graph(e));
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
        if let Some(cycle) = link::find_cycle(graph) {
            self.errors.borrow_mut().push(MaterialError {
                location: location_of(cycle[0]),
                kind: MaterialErrorKind::Graph(GraphError::Cycle {
                    nodes: cycle.iter().map(|&r| graph.node(r).id.clone()).collect(),
                }),
            });
        }
    }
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
    fn a_material_output_of_the_wrong_type_is_located_at_its_entry() {
        let text = "Material(\n    name: \"m\",\n    textures: { \"t\": (source: \"@white\") },\n    outputs: { \"color\": \"t\" },\n)";
        let g = load_str_with(text, "m.ron", &Registry::with_std(), &Default::default())
            .expect("loads: the type is the linker's check");
        let e = crate::compile(&g, &crate::SceneInfo::default()).unwrap_err();
        let at = e.location().expect("located");
        assert_eq!(
            (at.file.as_str(), at.line, at.column),
            ("m.ron", 4, 16),
            "{e}"
        );
        assert!(
            e.to_string()
                .contains("material output `color` (m.ron:4:16)"),
            "{e}"
        );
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
            matches!(&e.0[0].kind, MaterialErrorKind::Graph(crate::GraphError::Cycle { nodes }) if nodes == &["i/x", "i/x"]),
            "{e}"
        );
        assert_eq!(e.0[0].location.line, 3);
    }
}
