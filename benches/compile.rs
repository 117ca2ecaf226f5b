//! Compile-time benchmark: each example material and generated 1,000- and 10,000-node graphs,
//! split into our stages (build, link = check + prune, emit) and naga's (parse, validate, each
//! back end). `cargo bench --bench compile` prints criterion's figures; the summary printed at
//! the end gives our share relative to naga's parse + validate of the same output.
//!
//! It runs with the system allocator, as a program using the library does by default; the
//! `shadeloom` binary uses mimalloc, so its compile times (the report's growth section) are
//! lower than these for the same graph.

use criterion::{BenchmarkId, Criterion, criterion_group};
use shadeloom_core::back::{self, Target};
use shadeloom_core::emit::emit;
use shadeloom_core::link::link;
use shadeloom_core::{Builtin, Graph, Options, Registry, SceneInfo, Source, Value, compile};
use std::path::Path;
use std::time::{Duration, Instant};

/// A generated graph of about `n` nodes: a long mixing chain with side branches, the shape
/// node editors produce (every node live).
fn generated(n: usize, registry: &Registry) -> Graph {
    let math = |op: &str| {
        registry
            .create("math", &Options::new().with("op", op).with("type", "vec3"))
            .unwrap()
    };
    let mut g = Graph::new("generated");
    let normal = g.add_arc(
        "normal",
        registry
            .create("geometry", &Options::new().with("attribute", "normal"))
            .unwrap(),
    );
    let mut prev: Source = normal.into();
    let mut i = 1;
    while i < n {
        let tint = g.add_arc(
            &format!("tint{i}"),
            registry
                .create("uniform", &Options::new().with("type", "vec3"))
                .unwrap(),
        );
        let mul = g.add_arc(&format!("mul{i}"), math("multiply"));
        let mix = g.add_arc(&format!("mix{i}"), math("mix"));
        g.connect(prev.clone(), mul, "a").connect(tint, mul, "b");
        g.connect(mul, mix, "a")
            .connect(Builtin::NORMAL, mix, "b")
            .connect(Value::F32(0.5), mix, "t");
        prev = mix.into();
        i += 3;
    }
    g.output("color", prev);
    g
}

fn materials(registry: &Registry) -> Vec<(String, Graph)> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/materials");
    let mut files: Vec<_> = std::fs::read_dir(dir)
        .unwrap()
        .filter_map(|e| e.ok())
        .map(|e| e.path())
        .collect();
    files.sort();
    files
        .into_iter()
        .filter(|p| p.extension().is_some_and(|e| e == "ron"))
        .map(|p| {
            let name = p.file_stem().unwrap().to_string_lossy().to_string();
            (
                name,
                shadeloom_core::material::load_file(&p, registry).unwrap(),
            )
        })
        .collect()
}

fn bench_stages(c: &mut Criterion) {
    let registry = shadeloom_techniques::registry();
    let scene = SceneInfo::default();
    let mut cases = materials(&registry);
    cases.push(("generated_1000".into(), generated(1000, &registry)));
    cases.push(("generated_10000".into(), generated(10_000, &registry)));
    let mut group = c.benchmark_group("compile");
    group
        .sample_size(10)
        .measurement_time(Duration::from_secs(2))
        .warm_up_time(Duration::from_millis(300));
    for (name, graph) in &cases {
        let linked = link(graph, &scene).unwrap();
        let emitted = emit(&linked).unwrap();
        let module = naga::front::wgsl::parse_str(&emitted.wgsl).unwrap();
        let compiled = compile(graph, &scene).unwrap();
        if name.starts_with("generated") {
            let n = graph.len();
            group.bench_function(BenchmarkId::new("build", name), |b| {
                b.iter(|| generated(n, &registry))
            });
        }
        group.bench_function(BenchmarkId::new("link", name), |b| {
            b.iter(|| link(graph, &scene).unwrap())
        });
        group.bench_function(BenchmarkId::new("emit", name), |b| {
            b.iter(|| emit(&linked).unwrap())
        });
        group.bench_function(BenchmarkId::new("naga_parse", name), |b| {
            b.iter(|| naga::front::wgsl::parse_str(&emitted.wgsl).unwrap())
        });
        group.bench_function(BenchmarkId::new("naga_validate", name), |b| {
            b.iter(|| {
                naga::valid::Validator::new(
                    naga::valid::ValidationFlags::all(),
                    naga::valid::Capabilities::default(),
                )
                .validate(&module)
                .unwrap()
            })
        });
        for target in [
            Target::GlslEs300,
            Target::HlslSm51,
            Target::Msl,
            Target::SpirV,
        ] {
            group.bench_function(
                BenchmarkId::new(format!("naga_{}", target.name()), name),
                |b| b.iter(|| back::write(&compiled, target).unwrap()),
            );
        }
    }
    group.finish();
}

/// Median of repeated runs, for the ratio summary.
fn median(mut f: impl FnMut(), runs: usize) -> Duration {
    let mut t: Vec<Duration> = (0..runs)
        .map(|_| {
            let start = Instant::now();
            f();
            start.elapsed()
        })
        .collect();
    t.sort();
    t[runs / 2]
}

fn summary() {
    let registry = shadeloom_techniques::registry();
    let scene = SceneInfo::default();
    let mut cases = materials(&registry);
    // Sizes doubling, to read the growth with node count off the table.
    for n in [1000, 2000, 4000, 8000, 16_000] {
        cases.push((format!("generated_{n}"), generated(n, &registry)));
    }
    println!("\nstage summary (median of 15 runs, microseconds):");
    println!(
        "{:<24} {:>7} {:>9} {:>9} {:>10} {:>10} {:>8}",
        "material", "nodes", "link", "emit", "naga parse", "validate", "ours/naga"
    );
    for (name, graph) in &cases {
        let linked = link(graph, &scene).unwrap();
        let emitted = emit(&linked).unwrap();
        let module = naga::front::wgsl::parse_str(&emitted.wgsl).unwrap();
        let t_link = median(|| drop(link(graph, &scene).unwrap()), 15);
        let t_emit = median(|| drop(emit(&linked).unwrap()), 15);
        let t_parse = median(
            || drop(naga::front::wgsl::parse_str(&emitted.wgsl).unwrap()),
            15,
        );
        let t_val = median(
            || {
                drop(
                    naga::valid::Validator::new(
                        naga::valid::ValidationFlags::all(),
                        naga::valid::Capabilities::default(),
                    )
                    .validate(&module)
                    .unwrap(),
                )
            },
            15,
        );
        let ours = (t_link + t_emit).as_secs_f64();
        let naga = (t_parse + t_val).as_secs_f64();
        let us = |d: Duration| d.as_secs_f64() * 1e6;
        println!(
            "{:<24} {:>7} {:>9.1} {:>9.1} {:>10.1} {:>10.1} {:>7.1}%",
            name,
            linked.len(),
            us(t_link),
            us(t_emit),
            us(t_parse),
            us(t_val),
            100.0 * ours / naga
        );
    }
}

/// Compile time of the generated graph at 10k, 40k and 100k nodes (median of 3 whole
/// compiles): time per node stays flat when compiling is linear in the graph (long bodies are
/// split into functions, so naga's per-function costs stay small).
///
/// This graph has a parameter (`uniform`) for every third node, and there the time per node
/// still grows (measured at load ~8: 45, 65 and 192 us per node): naga 30's WGSL front end
/// finds a struct member by a linear search over the members (`front/wgsl/lower/mod.rs`,
/// `Member` access), so each of the k reads of `material.<field>` walks a struct of k fields.
/// A chain with few parameters (the report's "Compile time against graph size") is linear.
/// Splitting the material block into nested structs would remove it, at the cost of a
/// layout every host's upload code would have to follow.
fn growth() {
    let registry = shadeloom_techniques::registry();
    let scene = SceneInfo::default();
    println!("\ngrowth (median of 3 compiles):");
    println!("{:>8} {:>10} {:>12}", "nodes", "ms", "us per node");
    for n in [10_000, 40_000, 100_000] {
        let graph = generated(n, &registry);
        let t = median(|| drop(compile(&graph, &scene).unwrap()), 3);
        println!(
            "{:>8} {:>10.1} {:>12.2}",
            graph.len(),
            t.as_secs_f64() * 1e3,
            t.as_secs_f64() * 1e6 / graph.len() as f64
        );
    }
}

criterion_group!(benches, bench_stages);

fn main() {
    benches();
    summary();
    growth();
    Criterion::default().configure_from_args().final_summary();
}
