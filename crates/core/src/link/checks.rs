//! The checks a graph's names must pass, in one home: ports, parameters and the `color` output
//! by name (with did-you-mean), and cycles among the nodes the outputs reach. The linker makes
//! them on a graph; the RON loader makes them on the declarations as it builds them and adds
//! the RON position to the same typed [`GraphError`].

use crate::error::{GraphError, NodeAt};
use crate::graph::{COLOR_OUTPUT, Graph, NodeRef, Source};
use crate::suggest::closest;

/// Comma-separated names, or "none".
pub(crate) fn list(names: &[&str]) -> String {
    if names.is_empty() {
        "none".into()
    } else {
        names.join(", ")
    }
}

/// `None` when `name` is one of `known`, else the list of `known` and the nearest of them.
fn unknown(name: &str, known: &[&str]) -> Option<(String, Option<String>)> {
    let suggestion = || closest(name, known.iter().copied()).map(str::to_string);
    (!known.contains(&name)).then(|| (list(known), suggestion()))
}

/// Input `port` of `node` (kind `kind`) is one of `known`.
/// `node` is called only to report an error: this runs for every port of every node.
pub(crate) fn check_input(
    node: impl FnOnce() -> NodeAt,
    kind: &str,
    port: &str,
    known: &[&str],
) -> Result<(), GraphError> {
    match unknown(port, known) {
        None => Ok(()),
        Some((known, suggestion)) => Err(GraphError::UnknownInput {
            node: node(),
            kind: kind.to_string(),
            port: port.to_string(),
            known,
            suggestion,
        }),
    }
}

/// Parameter `param` of `node` (kind `kind`) is one of `known`.
/// `node` is called only to report an error.
pub(crate) fn check_param(
    node: impl FnOnce() -> NodeAt,
    kind: &str,
    param: &str,
    known: &[&str],
) -> Result<(), GraphError> {
    let (known, suggestion) = match unknown(param, known) {
        None => return Ok(()),
        Some(u) => u,
    };
    Err(GraphError::UnknownParam {
        node: node(),
        kind: kind.to_string(),
        param: param.to_string(),
        known,
        suggestion,
    })
}

/// The index among `known` of output `port` of `node` (`None`: the first output) that
/// `consumer` reads.
pub(crate) fn check_output(
    consumer: &str,
    node: &NodeAt,
    port: Option<&str>,
    known: &[&str],
) -> Result<usize, GraphError> {
    output_index(port, known.iter().copied())
        .ok_or_else(|| unknown_output(consumer, node, port, known))
}

/// Which of the outputs named `names` a reference to `port` means: the first when the
/// reference names none.
pub(crate) fn output_index<'a>(
    port: Option<&str>,
    mut names: impl Iterator<Item = &'a str>,
) -> Option<usize> {
    match port {
        None => names.next().map(|_| 0),
        Some(p) => names.position(|n| n == p),
    }
}

/// The error of a reference to output `port` (the first when `None`) that `node`, whose
/// outputs are `known`, does not have.
pub(crate) fn unknown_output(
    consumer: &str,
    node: &NodeAt,
    port: Option<&str>,
    known: &[&str],
) -> GraphError {
    GraphError::UnknownOutput {
        consumer: consumer.to_string(),
        node: node.clone(),
        port: port.unwrap_or("(first)").to_string(),
        known: list(known),
        suggestion: port
            .and_then(|p| closest(p, known.iter().copied()))
            .map(str::to_string),
    }
}

/// The material has outputs, and either one is `color` or none is a misspelling of it.
/// Whether `color` itself is needed is the host's to say: hosts that draw the material need
/// it ([`missing_color_output`], checked while emitting); hosts whose outputs are slots of an
/// engine's lit material (normal, uv, occlusion) do not.
pub(crate) fn check_color_output<'a>(
    outputs: impl Iterator<Item = &'a str> + Clone,
) -> Result<(), GraphError> {
    let none = outputs.clone().next().is_none();
    match missing_color_output(outputs, None) {
        Some(e)
            if none
                || matches!(&e, GraphError::MissingColorOutput { suggestion, .. }
                    if suggestion.is_some()) =>
        {
            Err(e)
        }
        _ => Ok(()),
    }
}

/// The error for material outputs `outputs` (written at `location`) without `color`, or
/// `None` when they have it.
pub(crate) fn missing_color_output<'a>(
    outputs: impl Iterator<Item = &'a str> + Clone,
    location: Option<crate::location::Location>,
) -> Option<GraphError> {
    if outputs.clone().any(|o| o == COLOR_OUTPUT) {
        return None;
    }
    let names: Vec<&str> = outputs.collect();
    Some(GraphError::MissingColorOutput {
        known: list(&names),
        suggestion: closest(COLOR_OUTPUT, names.iter().copied()).map(str::to_string),
        location,
    })
}

/// What errors call the reader of an output: input `port` of node `id`.
pub(crate) fn consumer_of(id: &str, port: &str) -> String {
    format!("input `{port}` of node `{id}`")
}

/// What errors call material output `name` as the reader of an output.
pub(crate) fn material_output(name: &str) -> String {
    format!("material output `{name}`")
}

/// A cycle among the nodes reachable from the outputs through any input (iterative, linear in
/// the graph), as the nodes in input order ending where it started: what the RON loader reports
/// with a location before linking (the link itself finds cycles during its topological order).
pub(crate) fn find_cycle(graph: &Graph) -> Option<Vec<NodeRef>> {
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
