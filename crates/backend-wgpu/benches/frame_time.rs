//! Frame time of generated materials against hand-written WGSL of the same effect (both through
//! the same back end, pipeline state, bindings and mesh), and the SPIR-V size of both (naga's
//! SPIR-V writer: words and instructions). Covers a `lambert` graph built in code and every
//! example material in `examples/materials` that renders with bundled inputs; the hand-written
//! shaders are in `benches/handwritten/`. Before timing, each pair is rendered once and the
//! images must agree within 2/255 (`handwritten_bench_shaders_render_like_the_generated_materials`
//! in tests/gpu.rs checks the same at a small size). Prints a table of the ratios at the end;
//! criterion reports the timings.
//!
//! `cargo bench -p shadeloom-wgpu --bench frame_time` (lavapipe here: CPU rasterization, so the
//! fragment work dominates).

use criterion::{Criterion, criterion_group, criterion_main};
use shadeloom_assets::MeshData;
use shadeloom_core::reflect::Reflection;
use shadeloom_core::{Builtin, CompiledMaterial, Graph, Options, Registry, SceneInfo, compile};
use shadeloom_wgpu::*;
use std::time::{Duration, Instant};

const SIZE: u32 = 512;
/// Interleaved timing rounds per case and frames per round (the table shows the median round).
const ROUNDS: usize = 9;
const FRAMES: u32 = 6;

struct Case {
    name: &'static str,
    generated: CompiledMaterial,
    handwritten: &'static str,
    /// Further hand-written variants whose SPIR-V size is reported (not timed).
    variants: &'static [(&'static str, &'static str)],
    /// Drawn on the sphere with a synthetic `occlusion` attribute.
    occlusion: bool,
}

/// Example materials (file stem, hand-written shader, needs `occlusion`). Not covered:
/// `ao_off` (ao_ambient with strength 0, the same shader), `ibl_subgraph` (ibl through a
/// subgraph, the same WGSL up to names) and `ao_texture` (its AO map is the `@white`
/// placeholder, so it measures nothing beyond `hemisphere`).
const EXAMPLES: [(&str, &str, bool); 9] = [
    (
        "brick_wall",
        include_str!("handwritten/brick_wall.wgsl"),
        false,
    ),
    (
        "brick_wall_bump_only",
        include_str!("handwritten/brick_wall_bump_only.wgsl"),
        false,
    ),
    (
        "hemisphere",
        include_str!("handwritten/hemisphere.wgsl"),
        false,
    ),
    (
        "hemisphere_legacy",
        include_str!("handwritten/hemisphere_legacy.wgsl"),
        false,
    ),
    (
        "mirror_cube",
        include_str!("handwritten/mirror_cube.wgsl"),
        false,
    ),
    (
        "mirror_equirect",
        include_str!("handwritten/mirror_equirect.wgsl"),
        false,
    ),
    ("ibl", include_str!("handwritten/ibl.wgsl"), false),
    (
        "sh_uffizi",
        include_str!("handwritten/sh_uffizi.wgsl"),
        false,
    ),
    (
        "ao_ambient",
        include_str!("handwritten/ao_ambient.wgsl"),
        true,
    ),
];

fn examples_dir() -> std::path::PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/materials")
}

fn example(name: &str, scene: &SceneInfo) -> CompiledMaterial {
    let registry = shadeloom_techniques::registry();
    let path = examples_dir().join(format!("{name}.ron"));
    let graph = shadeloom_core::material::load_file(&path, &registry)
        .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    compile(&graph, scene).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// The displaced sphere with a synthetic per-vertex occlusion (0.5 + 0.5 n.y: dark underneath).
fn with_occlusion(mesh: &MeshData) -> MeshData {
    let mut m = mesh.clone();
    m.occlusion = m
        .normals
        .as_ref()
        .map(|n| n.iter().map(|n| 0.5 + 0.5 * n[1]).collect());
    m.name = format!("{} + occlusion", mesh.name);
    m
}

/// Largest difference of any channel of any pixel, in 1/255 steps.
fn max_abs_diff(a: &Readback, b: &Readback) -> u8 {
    let (a, b) = (a.to_srgb8(), b.to_srgb8());
    assert_eq!(a.dimensions(), b.dimensions());
    a.as_raw()
        .iter()
        .zip(b.as_raw())
        .map(|(x, y)| x.abs_diff(*y))
        .max()
        .unwrap_or(0)
}

fn lambert(registry: &Registry, scene: &SceneInfo) -> CompiledMaterial {
    let make = |kind: &str, o: Options| registry.create(kind, &o).expect("std node");
    let mut g = Graph::new("lambert");
    let ndl = g.add_arc(
        "ndl",
        make(
            "math",
            Options::new().with("op", "dot").with("type", "vec3"),
        ),
    );
    g.connect(Builtin::NORMAL, ndl, "a")
        .connect(Builtin::LightDir(0), ndl, "b");
    let clamp = g.add_arc(
        "clamp",
        make("math", Options::new().with("op", "max").with("type", "f32")),
    );
    g.connect(ndl, clamp, "a").connect(0.0, clamp, "b");
    let tint = g.add_arc("tint", make("uniform", Options::new().with("type", "vec3")));
    g.set_param(tint, "value", [0.8, 0.3, 0.2]);
    let lit = g.add_arc(
        "lit",
        make(
            "math",
            Options::new().with("op", "multiply").with("type", "vec3"),
        ),
    );
    g.connect(tint, lit, "a").connect(clamp, lit, "b");
    let out = g.add_arc(
        "out",
        make(
            "math",
            Options::new().with("op", "multiply").with("type", "vec3"),
        ),
    );
    g.connect(lit, out, "a")
        .connect(Builtin::LightColor(0), out, "b");
    g.output("color", out);
    compile(&g, scene).expect("lambert compiles")
}

/// Words and instructions of the module as SPIR-V (no debug info).
fn spirv_size(wgsl: &str) -> (usize, usize) {
    let module = naga::front::wgsl::parse_str(wgsl).expect("WGSL parses");
    let info = naga::valid::Validator::new(
        naga::valid::ValidationFlags::all(),
        naga::valid::Capabilities::default(),
    )
    .validate(&module)
    .expect("WGSL validates");
    let options = naga::back::spv::Options {
        flags: naga::back::spv::WriterFlags::empty(),
        ..Default::default()
    };
    let words = naga::back::spv::write_vec(&module, &info, &options, None).expect("SPIR-V");
    // After the 5-word header each instruction's first word holds its word count in the high
    // half.
    let (mut at, mut instructions) = (5, 0);
    while at < words.len() {
        let count = (words[at] >> 16) as usize;
        instructions += 1;
        at += count.max(1);
    }
    (words.len(), instructions)
}

/// The generated WGSL with core's zero-safe normalizations,
/// `v * inverseSqrt(max(dot(v, v), 1e-30))`, written as plain `normalize(v)` as the
/// hand-written shaders do: what the NaN guards alone cost in SPIR-V (not timed, not used).
fn without_guards(wgsl: &str) -> String {
    const MID: &str = " * inverseSqrt(max(dot(";
    let mut out = String::new();
    let mut rest = wgsl;
    while let Some(at) = rest.find(MID) {
        let head = &rest[..at];
        let start = head
            .rfind(|c: char| !(c.is_ascii_alphanumeric() || c == '_'))
            .map_or(0, |i| i + 1);
        let ident = &head[start..];
        let after = &rest[at + MID.len()..];
        let tail = format!("{ident}, {ident}), 1e-30))");
        if !ident.is_empty() && after.starts_with(&tail) {
            out.push_str(&head[..start]);
            out.push_str(&format!("normalize({ident})"));
            rest = &after[tail.len()..];
        } else {
            out.push_str(&rest[..at + MID.len()]);
            rest = after;
        }
    }
    out.push_str(rest);
    out
}

/// A hand-written shader with core's frame block in front (the files leave it out).
fn with_frame(handwritten: &str) -> String {
    format!("{}\n{handwritten}", shadeloom_core::frame::frame_wgsl())
}

/// The hand-written shader bound with the generated material's reflection: the same bindings
/// and attribute locations by construction of the hand-written file.
fn handwritten_material(
    renderer: &Renderer,
    case: &Case,
    reflection: &Reflection,
    resources: &mut TextureResources,
) -> GpuMaterial {
    GpuMaterial::new(
        renderer,
        &format!("{} (hand-written)", case.name),
        &with_frame(case.handwritten),
        reflection,
        resources,
    )
    .expect("hand-written material")
}

fn mean_frame(renderer: &Renderer, draw: &dyn Fn(), frames: u32) -> Duration {
    draw();
    renderer.wait().expect("gpu");
    let start = Instant::now();
    for _ in 0..frames {
        draw();
        renderer.wait().expect("gpu");
    }
    start.elapsed() / frames
}

fn median(mut v: Vec<Duration>) -> Duration {
    v.sort();
    v[v.len() / 2]
}

struct Row {
    name: &'static str,
    generated_ms: f64,
    handwritten_ms: f64,
    generated_instructions: usize,
    handwritten_instructions: usize,
    unguarded_instructions: usize,
}

fn bench(c: &mut Criterion) {
    let renderer = match Renderer::new() {
        Ok(r) => r,
        Err(e) => {
            eprintln!("no adapter, nothing to benchmark: {e}");
            return;
        }
    };
    println!("adapter: {}", renderer.adapter_info().name);
    let mesh_data = MeshData::displaced_sphere(224);
    let ao_mesh_data = with_occlusion(&mesh_data);
    let scene_info = SceneInfo {
        attributes: mesh_data.attributes(),
    };
    let ao_scene_info = SceneInfo {
        attributes: ao_mesh_data.attributes(),
    };
    let mesh = renderer.upload_mesh(&mesh_data).expect("mesh");
    let ao_mesh = renderer.upload_mesh(&ao_mesh_data).expect("mesh");
    let hdri = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../assets/hdri/courtyard_256x128.hdr");
    let environment = Environment::load(&renderer, &hdri, &EnvironmentOptions::default())
        .expect("courtyard environment");
    let mut resources = TextureResources::new(examples_dir());
    resources.set_environment(environment);
    let registry = Registry::with_std();
    let mut cases = vec![Case {
        name: "lambert",
        generated: lambert(&registry, &scene_info),
        handwritten: include_str!("handwritten/lambert.wgsl"),
        variants: &[("guarded", include_str!("handwritten/lambert_guarded.wgsl"))],
        occlusion: false,
    }];
    for (name, handwritten, occlusion) in EXAMPLES {
        let scene = if occlusion {
            &ao_scene_info
        } else {
            &scene_info
        };
        cases.push(Case {
            name,
            generated: example(name, scene),
            handwritten,
            variants: &[],
            occlusion,
        });
    }
    let target = renderer
        .create_target(SIZE, SIZE, TargetFormat::Rgba8UnormSrgb)
        .expect("target");
    let frame = FrameUniform::new(&Scene::default(), 1.0).expect("frame");
    let mut group = c.benchmark_group("frame_time");
    group
        .sample_size(10)
        .sampling_mode(criterion::SamplingMode::Flat)
        .warm_up_time(Duration::from_millis(300))
        .measurement_time(Duration::from_secs(1));
    let mut rows = Vec::new();
    for case in &cases {
        let generated = GpuMaterial::from_compiled(&renderer, &case.generated, &mut resources)
            .expect("generated material");
        let hand =
            handwritten_material(&renderer, case, &case.generated.reflection, &mut resources);
        let mesh = if case.occlusion { &ao_mesh } else { &mesh };
        let draw = |m: &GpuMaterial| {
            renderer
                .render(m, mesh, &frame, &target, [0.0, 0.0, 0.0, 1.0])
                .expect("draw")
        };
        // The comparison is only fair if both compute the same image.
        draw(&generated);
        let a = renderer.read_target(&target).expect("readback");
        draw(&hand);
        let b = renderer.read_target(&target).expect("readback");
        let diff = max_abs_diff(&a, &b);
        assert!(
            diff <= 2,
            "{}: hand-written image differs from the generated one by {diff}/255",
            case.name
        );
        group.bench_function(format!("{}/generated", case.name), |b| {
            b.iter(|| {
                draw(&generated);
                renderer.wait().expect("gpu");
            })
        });
        group.bench_function(format!("{}/handwritten", case.name), |b| {
            b.iter(|| {
                draw(&hand);
                renderer.wait().expect("gpu");
            })
        });
        // Interleaved repeats so that machine load drifts hit both sides alike; the median
        // round is reported.
        let (mut tg, mut th) = (Vec::new(), Vec::new());
        for _ in 0..ROUNDS {
            tg.push(mean_frame(&renderer, &|| draw(&generated), FRAMES));
            th.push(mean_frame(&renderer, &|| draw(&hand), FRAMES));
        }
        let (tg, th) = (median(tg), median(th));
        let (gw, gi) = spirv_size(&case.generated.wgsl);
        let (hw, hi) = spirv_size(&with_frame(case.handwritten));
        let (_, unguarded) = spirv_size(&without_guards(&case.generated.wgsl));
        println!(
            "{}: images agree within {diff}/255; frame {:.2} ms generated vs {:.2} ms hand-written, ratio {:.3}; SPIR-V {gi} vs {hi} instructions (ratio {:.3}), {gw} vs {hw} words",
            case.name,
            tg.as_secs_f64() * 1e3,
            th.as_secs_f64() * 1e3,
            tg.as_secs_f64() / th.as_secs_f64(),
            gi as f64 / hi as f64,
        );
        for (variant, wgsl) in case.variants {
            let (vw, vi) = spirv_size(&with_frame(wgsl));
            println!(
                "{}: SPIR-V hand-written {variant}: {vi} instructions, {vw} words; generated / {variant} = {:.3}",
                case.name,
                gi as f64 / vi as f64
            );
        }
        rows.push(Row {
            name: case.name,
            generated_ms: tg.as_secs_f64() * 1e3,
            handwritten_ms: th.as_secs_f64() * 1e3,
            generated_instructions: gi,
            handwritten_instructions: hi,
            unguarded_instructions: unguarded,
        });
    }
    group.finish();
    println!(
        "\nframe time on {} at {SIZE}x{SIZE}, {} triangles (median of {ROUNDS} interleaved rounds of {FRAMES} frames); SPIR-V instructions from naga; goals <= 1.05",
        renderer.adapter_info().name,
        mesh_data.triangle_count()
    );
    println!(
        "{:<22} {:>10} {:>10} {:>7} {:>9} {:>9} {:>7} {:>20}",
        "material", "gen ms", "hand ms", "ratio", "gen SPV", "hand SPV", "ratio", "w/o NaN guards"
    );
    for r in &rows {
        println!(
            "{:<22} {:>10.2} {:>10.2} {:>7.3} {:>9} {:>9} {:>7.3} {:>12} {:>7.3}",
            r.name,
            r.generated_ms,
            r.handwritten_ms,
            r.generated_ms / r.handwritten_ms,
            r.generated_instructions,
            r.handwritten_instructions,
            r.generated_instructions as f64 / r.handwritten_instructions as f64,
            r.unguarded_instructions,
            r.unguarded_instructions as f64 / r.handwritten_instructions as f64
        );
    }
}

criterion_group!(benches, bench);
criterion_main!(benches);
