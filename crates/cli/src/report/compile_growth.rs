//! Compile time against graph size: a chain of `math` add nodes (the shape a node editor's
//! long graphs take) compiled at growing sizes, each stage timed, and the growth judged from
//! the time per node. A compiler linear in the graph keeps the time per node flat; the check
//! says whether the largest chain's time per node stays within [`LINEAR_SLACK`] of the
//! smallest's. Measured here, reported, never asserted on in a test.

use serde::Serialize;
use shadeloom_core::material;
use shadeloom_core::{Limits, Registry, SceneInfo};
use std::time::Instant;

/// Chain lengths measured (nodes).
pub const SIZES: [usize; 3] = [10_000, 40_000, 100_000];

/// How much the time per node may grow from the smallest to the largest chain and still read
/// as linear (allocation and cache effects grow a little with size; quadratic growth here would
/// be 10x).
pub const LINEAR_SLACK: f64 = 2.0;

/// One chain's stages, in seconds.
#[derive(Debug, Clone, Serialize)]
pub struct GrowthRow {
    pub nodes: usize,
    /// The RON file to a graph (`ron`, the position scanner beside it, the loader's checks).
    pub load: f64,
    pub link: f64,
    pub emit: f64,
    /// naga's WGSL front end and validator (what `compile` runs after emitting).
    pub parse_validate: f64,
    pub total: f64,
    /// Functions in the module (entry points and the parts of split bodies).
    pub functions: usize,
}

/// The measured rows and the verdict.
#[derive(Debug, Clone, Serialize)]
pub struct Growth {
    pub rows: Vec<GrowthRow>,
    /// Time per node of the largest chain over that of the smallest.
    pub per_node_growth: f64,
    pub linear: bool,
}

/// `n` nodes as a material file, one node per line: a normal, then `n - 1` adds of a
/// constant, each reading the one before (the file `shadeloom compile` is timed on).
pub fn add_chain_ron(n: usize) -> String {
    use std::fmt::Write;
    let mut text = String::from(
        "Material(\n    name: \"chain\",\n    nodes: {\n        \"c0\": (kind: \"geometry\", \
         options: { \"attribute\": \"normal\" }),\n",
    );
    for i in 1..n.max(1) {
        let _ = writeln!(
            text,
            "        \"c{i}\": (kind: \"math\", options: {{ \"op\": \"add\", \"type\": \"vec3\" }}, \
             inputs: {{ \"a\": \"c{}\", \"b\": [0.001, 0.002, 0.003] }}),",
            i - 1
        );
    }
    let _ = write!(
        text,
        "    }},\n    outputs: {{ \"color\": \"c{}\" }},\n)\n",
        n.max(1) - 1
    );
    text
}

/// Compiles each chain of [`SIZES`] from its RON text once (after one warm-up at the smallest
/// size), as `shadeloom compile` does.
pub fn measure(registry: &Registry) -> Result<Growth, Box<dyn std::error::Error>> {
    let scene = SceneInfo::default();
    let limits = Limits::default();
    let seconds = |t: Instant| t.elapsed().as_secs_f64();
    let load = |text: &str| material::load_str_with(text, "chain.ron", registry, &limits);
    drop(shadeloom_core::compile(
        &load(&add_chain_ron(SIZES[0]))?,
        &scene,
    )?);
    let mut rows = Vec::new();
    for n in SIZES {
        let text = add_chain_ron(n);
        let start = Instant::now();
        let graph = load(&text)?;
        let load = seconds(start);
        let t = Instant::now();
        let linked = shadeloom_core::link::link(&graph, &scene)?;
        let link = seconds(t);
        let t = Instant::now();
        let emitted = shadeloom_core::emit::emit(&linked)?;
        let emit = seconds(t);
        let t = Instant::now();
        let material = shadeloom_core::compile::validate(&linked, emitted)?;
        let parse_validate = seconds(t);
        let total = seconds(start);
        rows.push(GrowthRow {
            nodes: graph.len(),
            load,
            link,
            emit,
            parse_validate,
            total,
            functions: material.module.functions.len() + material.module.entry_points.len(),
        });
    }
    let per_node = |r: &GrowthRow| r.total / r.nodes as f64;
    let (first, last) = (&rows[0], &rows[rows.len() - 1]);
    let per_node_growth = per_node(last) / per_node(first);
    Ok(Growth {
        linear: per_node_growth <= LINEAR_SLACK,
        per_node_growth,
        rows,
    })
}

/// The section of `report.md`.
pub fn markdown(g: &Growth) -> String {
    use std::fmt::Write;
    let ms = |s: f64| format!("{:.1}", s * 1e3);
    let mut md = String::from(
        "\n## Compile time against graph size\n\nA chain of `math` add nodes, one per line of a \
         RON file, compiled for the standalone host as `shadeloom compile` does: load (`ron` and \
         the position scanner side by side, the loader's checks), link (order, check, prune), \
         emit (WGSL), then naga's parse and \
         validation (bodies over 1,024 statements are written as functions of about 32 so that \
         naga's per-function costs stay small). Milliseconds, one run each after a warm-up.\n\n\
         | nodes | load | link | emit | parse + validate | total | µs per node | functions |\n\
         |---|---|---|---|---|---|---|---|\n",
    );
    for r in &g.rows {
        let _ = writeln!(
            md,
            "| {} | {} | {} | {} | {} | {} | {:.2} | {} |",
            r.nodes,
            ms(r.load),
            ms(r.link),
            ms(r.emit),
            ms(r.parse_validate),
            ms(r.total),
            r.total / r.nodes as f64 * 1e6,
            r.functions
        );
    }
    let _ = writeln!(
        md,
        "\nTime per node grows {:.2}x from {} to {} nodes: **{}** (linear means at most {:.1}x).",
        g.per_node_growth,
        g.rows[0].nodes,
        g.rows[g.rows.len() - 1].nodes,
        if g.linear { "linear" } else { "NOT linear" },
        LINEAR_SLACK
    );
    md
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_timed_chain_file_loads_as_that_many_nodes() {
        let registry = shadeloom_techniques::registry();
        for n in [1, 2, 7] {
            let text = add_chain_ron(n);
            let graph = material::load_str(&text, "chain.ron", &registry)
                .unwrap_or_else(|e| panic!("{e}\n{text}"));
            assert_eq!(graph.len(), n, "{text}");
            shadeloom_core::compile(&graph, &SceneInfo::default()).expect("compiles");
        }
    }
}
