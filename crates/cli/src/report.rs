//! `shadeloom report`: every technique's speed against its error, measured, written as
//! Markdown. Error comes from each technique's CPU reference against its ground truth; speed
//! is the GPU time of a full-screen 512x512 pass of a material holding just that node (median
//! of repeated frames on the current adapter, lavapipe here) and the SPIR-V instruction count
//! of that material.

use clap::Args;
use glam::{DVec2, DVec3, Vec2, Vec3};
use shadeloom_core::back::{self, ShaderContents, Target};
use shadeloom_core::{Graph, Node, Options, SceneInfo, Source, ValueType, compile};
use shadeloom_techniques::hemisphere::{
    HemisphereAmbient, HemisphereForm, sky_view_factor, sky_weight_from_cos,
};
use shadeloom_techniques::normal::{Encoding, PerturbNormal, reference as normal_ref};
use shadeloom_techniques::parallax::{ParallaxOffset, reference as parallax_ref};
use shadeloom_wgpu::harness::HarnessScene;
use shadeloom_wgpu::{GpuMaterial, Renderer, TargetFormat, TextureResources};
use std::fmt::Write;
use std::path::PathBuf;
use std::sync::Arc;
use std::time::{Duration, Instant};

#[derive(Debug, Args)]
pub struct ReportArgs {
    /// Output Markdown file.
    #[arg(short, long, default_value = "out/report.md")]
    pub output: PathBuf,
    /// Frames timed per variant.
    #[arg(long, default_value_t = 12)]
    pub frames: u32,
}

const SIZE: u32 = 512;

/// GPU cost of one node: a material whose color is that node's first numeric output.
struct Cost {
    gpu_ms: Option<f64>,
    spirv_instructions: usize,
}

struct Timer {
    renderer: Renderer,
    frames: u32,
}

fn material_for(node: Arc<dyn Node>, textures: &[(&str, &str, &str)]) -> Result<Graph, String> {
    let registry = shadeloom_techniques::registry();
    let sig = node.signature();
    let mut g = Graph::new(node.kind());
    let n = g.add_arc("node", node.clone());
    for (port, source, dimension) in textures {
        let t = registry
            .create(
                "texture",
                &Options::new()
                    .with("source", *source)
                    .with("dimension", *dimension),
            )
            .map_err(|e| e.to_string())?;
        let t = g.add_arc(&format!("texture_{port}"), t);
        g.connect(t, n, port);
    }
    for input in &sig.inputs {
        if input.default == shadeloom_core::InputDefault::Required
            && !input.ty.is_resource()
            && input.ty == ValueType::Vec3
        {
            // Tangent-space view for parallax: the world view is a fair stand-in for timing.
            g.connect(shadeloom_core::Builtin::ViewDir, n, input.name);
        }
    }
    let out = sig
        .outputs
        .iter()
        .find(|o| !o.ty.is_resource())
        .ok_or_else(|| format!("{} has no numeric output", node.kind()))?;
    let color: Source = match out.ty {
        ValueType::Vec2 => {
            let split = g.add_arc(
                "split",
                registry
                    .create("split", &Options::new().with("type", "vec2"))
                    .map_err(|e| e.to_string())?,
            );
            let combine = g.add_arc(
                "combine",
                registry
                    .create("combine", &Options::new().with("type", "vec3"))
                    .map_err(|e| e.to_string())?,
            );
            g.connect(n.out(out.name), split, "in");
            g.connect(split.out("x"), combine, "x")
                .connect(split.out("y"), combine, "y");
            combine.into()
        }
        _ => n.out(out.name),
    };
    g.output("color", color);
    Ok(g)
}

fn spirv_instructions(words: &[u32]) -> usize {
    // Header is 5 words; each instruction's first word holds its length in the high 16 bits.
    let mut i = 5;
    let mut count = 0;
    while i < words.len() {
        let len = (words[i] >> 16) as usize;
        if len == 0 {
            break;
        }
        i += len;
        count += 1;
    }
    count
}

impl Timer {
    fn cost(
        &self,
        node: Arc<dyn Node>,
        textures: &[(&str, &str, &str)],
    ) -> Result<Cost, Box<dyn std::error::Error>> {
        let g = material_for(node, textures)?;
        let compiled = compile(&g, &SceneInfo::default())?;
        let spirv_instructions = match back::write(&compiled, Target::SpirV)?
            .first()
            .map(|f| &f.contents)
        {
            Some(ShaderContents::SpirV(words)) => spirv_instructions(words),
            _ => 0,
        };
        let scene = HarnessScene::new(SIZE, SIZE);
        let mut resources = TextureResources::new(".");
        let material = GpuMaterial::from_compiled(&self.renderer, &compiled, &mut resources)?;
        let mesh = self.renderer.upload_mesh(&scene.mesh())?;
        let target = self
            .renderer
            .create_target(SIZE, SIZE, TargetFormat::Rgba16Float)?;
        let frame = scene.frame()?;
        // The first draw compiles the pipeline; time the rest.
        self.renderer
            .render(&material, &mesh, &frame, &target, [0.0; 4])?;
        self.renderer.wait()?;
        let mut times: Vec<Duration> = Vec::new();
        for _ in 0..self.frames {
            let t = Instant::now();
            self.renderer
                .render(&material, &mesh, &frame, &target, [0.0; 4])?;
            self.renderer.wait()?;
            times.push(t.elapsed());
        }
        times.sort();
        let gpu_ms = times.get(times.len() / 2).map(|d| d.as_secs_f64() * 1e3);
        Ok(Cost {
            gpu_ms,
            spirv_instructions,
        })
    }
}

impl Cost {
    /// The last two cells of a report row: GPU ms and SPIR-V instructions.
    fn cells(&self) -> String {
        let ms = self
            .gpu_ms
            .map_or_else(|| "-".to_string(), |ms| format!("{ms:.2}"));
        format!("{ms} | {} |", self.spirv_instructions)
    }
}

/// The analytic height field of the parallax accuracy tests.
fn height(p: DVec2) -> f64 {
    use std::f64::consts::PI;
    0.5 + 0.25 * (4.0 * PI * p.x + 0.3).sin() + 0.25 * (6.0 * PI * p.y).sin()
}

/// Mean and max UV error of a parallax variant over view angles 0..=75 degrees, and the max at 85.
fn parallax_error(node: &ParallaxOffset) -> (f64, f64, f64) {
    let (scale, bias) = (0.04f64, 0.02f64);
    let h32 = |p: Vec2| height(p.as_dvec2()) as f32;
    let mut sum = 0.0;
    let mut n = 0usize;
    let mut max = 0.0f64;
    let mut max85 = 0.0f64;
    for degrees in [0.0f64, 30.0, 60.0, 75.0, 85.0] {
        for k in 0..128 {
            let phi = k as f64 * 2.399963;
            let theta = degrees.to_radians();
            let view = DVec3::new(
                theta.sin() * phi.cos(),
                theta.sin() * phi.sin(),
                theta.cos(),
            );
            let uv = DVec2::new((k as f64 * 0.618034).fract(), (k as f64 * 0.381966).fract());
            let Some(truth) = parallax_ref::ground_truth(uv, view, scale, bias, &height) else {
                continue;
            };
            let got = parallax_ref::parallax_uv(
                node,
                uv.as_vec2(),
                view.as_vec3(),
                scale as f32,
                bias as f32,
                &h32,
            );
            let e = got.as_dvec2().distance(truth);
            if degrees == 85.0 {
                max85 = max85.max(e);
            } else {
                sum += e;
                n += 1;
                max = max.max(e);
            }
        }
    }
    (sum / n.max(1) as f64, max, max85)
}

/// `n` directions spread evenly over the sphere (a Fibonacci lattice, Y up).
fn fibonacci_sphere(n: usize) -> Vec<Vec3> {
    (0..n)
        .map(|k| {
            let y = 1.0 - 2.0 * (k as f32 + 0.5) / n as f32;
            let r = (1.0 - y * y).max(0.0).sqrt();
            let phi = k as f32 * 2.399963;
            Vec3::new(r * phi.cos(), y, r * phi.sin())
        })
        .collect()
}

/// A Markdown table's header row and separator.
fn table_header(md: &mut String, header: &str) {
    let columns = header.matches('|').count().saturating_sub(1);
    let _ = writeln!(md, "{header}\n|{}", "---|".repeat(columns));
}

/// The angle between two directions in degrees, accurate for tiny angles too (acos of an f32
/// dot product cannot resolve below ~0.03 degrees).
fn angle_deg(a: Vec3, b: Vec3) -> f64 {
    let (a, b) = (a.as_dvec3().normalize(), b.as_dvec3().normalize());
    a.cross(b).length().atan2(a.dot(b)).to_degrees()
}

/// Max angle (degrees) between a unit normal and its 8-bit encode -> decode, per encoding.
fn normal_quantization_error(encoding: Encoding) -> f64 {
    let mut max = 0.0f64;
    for k in 0..4096 {
        let z = 0.05 + 0.95 * (k as f32 + 0.5) / 4096.0;
        let phi = k as f32 * 2.399963;
        let r = (1.0 - z * z).sqrt();
        let n = Vec3::new(r * phi.cos(), r * phi.sin(), z);
        let stored = match encoding {
            Encoding::DirectX => Vec3::new(n.x, -n.y, n.z),
            _ => n,
        };
        let texel = normal_ref::encode_unorm8(stored);
        let decoded = normal_ref::decode(texel, encoding, 1.0);
        max = max.max(
            f64::from(decoded.dot(n).clamp(-1.0, 1.0))
                .acos()
                .to_degrees(),
        );
    }
    max
}

pub fn run(args: ReportArgs) -> Result<(), Box<dyn std::error::Error>> {
    let start = Instant::now();
    let timer = Timer {
        renderer: Renderer::new()?,
        frames: args.frames.max(1),
    };
    let info = timer.renderer.adapter_info();
    let mut md = String::new();
    let _ = writeln!(md, "# shadeloom technique report\n");
    let _ = writeln!(
        md,
        "Speed: median GPU time of a full-screen {SIZE}x{SIZE} pass of a material holding only the node, \
         over {} frames on `{}` ({:?}), and the SPIR-V instruction count of that material. \
         Error: the node's CPU reference (the same function as its WGSL) against ground truth.\n",
        timer.frames, info.name, info.backend
    );

    let _ = writeln!(md, "## parallax-offset\n");
    let _ = writeln!(
        md,
        "UV error against the exact ray / height-field intersection (scale 0.04, bias 0.02, 128 rays per angle).\n"
    );
    table_header(
        &mut md,
        "| variant | mean err 0-75° | max err 0-75° | max err 85° | GPU ms | SPIR-V instr |",
    );
    let variants: Vec<(String, ParallaxOffset)> = vec![
        (
            "offset-limiting (lecture)".into(),
            ParallaxOffset::offset_limiting(),
        ),
        ("kaneko".into(), ParallaxOffset::kaneko()),
        ("iterative 4".into(), ParallaxOffset::iterative(4)?),
        ("iterative 8".into(), ParallaxOffset::iterative(8)?),
        ("steep 8".into(), ParallaxOffset::steep(8)?),
        ("steep 32".into(), ParallaxOffset::steep(32)?),
        ("occlusion 8-32".into(), ParallaxOffset::occlusion(8, 32)?),
        ("relief 16+6".into(), ParallaxOffset::relief(16, 6)?),
    ];
    for (name, node) in variants {
        let (mean, max, max85) = parallax_error(&node);
        let cost = timer.cost(Arc::new(node), &[("map", "@bricks_height", "2d")])?;
        let _ = writeln!(
            md,
            "| {name} | {mean:.2e} | {max:.2e} | {max85:.2e} | {}",
            cost.cells()
        );
    }

    let _ = writeln!(md, "\n## hemisphere-ambient\n");
    let _ = writeln!(
        md,
        "Sky weight against the exact sky view factor (1 + cos θ)/2 of a Lambertian surface, θ in 0..180°.\n"
    );
    table_header(&mut md, "| form | max err | at θ | GPU ms | SPIR-V instr |");
    for (name, form, node) in [
        (
            "cosine",
            HemisphereForm::Cosine,
            HemisphereAmbient::cosine(),
        ),
        (
            "legacy-sin (Rost)",
            HemisphereForm::LegacySin,
            HemisphereAmbient::legacy_sin(),
        ),
    ] {
        let (mut max, mut at) = (0.0f64, 0.0f64);
        for d in 0..=1800 {
            let theta = (d as f64 / 10.0).to_radians();
            let e = (f64::from(sky_weight_from_cos(form, theta.cos() as f32))
                - sky_view_factor(theta))
            .abs();
            if e > max {
                (max, at) = (e, theta.to_degrees());
            }
        }
        let cost = timer.cost(Arc::new(node), &[])?;
        let _ = writeln!(md, "| {name} | {max:.4} | {at:.1}° | {}", cost.cells());
    }

    let _ = writeln!(md, "\n## perturb-normal\n");
    let _ = writeln!(
        md,
        "Angular error of an 8-bit normal map (encode, then the node's decode) over 4096 normals within 87° of +Z.\n"
    );
    table_header(
        &mut md,
        "| encoding / frame | max err | GPU ms | SPIR-V instr |",
    );
    for (name, encoding) in [
        ("rgb", Encoding::Rgb),
        ("two-channel", Encoding::TwoChannel),
        ("directx", Encoding::DirectX),
    ] {
        for frame in ["vertex", "cotangent"] {
            let node = PerturbNormal::from_options(
                &Options::new().with("encoding", name).with("frame", frame),
            )?;
            let err = normal_quantization_error(encoding);
            let cost = timer.cost(Arc::new(node), &[("map", "@bricks_normal", "2d")])?;
            let _ = writeln!(md, "| {name} / {frame} | {err:.3}° | {}", cost.cells());
        }
    }

    env_section(&mut md, &timer)?;
    sh_section(&mut md, &timer)?;

    let _ = writeln!(md, "\nGenerated in {:.1} s.", start.elapsed().as_secs_f32());
    if let Some(dir) = args.output.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir)?;
    }
    std::fs::write(&args.output, &md)?;
    println!("wrote {}", args.output.display());
    Ok(())
}

fn env_section(md: &mut String, timer: &Timer) -> Result<(), Box<dyn std::error::Error>> {
    use shadeloom_techniques::env::{
        EnvLookup, equirect_uv, equirect_uv_to_direction, sphere_uv, sphere_uv_to_dir,
    };
    use shadeloom_techniques::precompute::env::{
        cube_dir_to_face_uv, cube_face_uv_to_dir, cube_texel_solid_angle,
        equirect_texel_solid_angle,
    };
    let _ = writeln!(md, "\n## env-lookup\n");
    let _ = writeln!(
        md,
        "Mapping error: max angle of direction -> uv -> direction over 20,000 directions (those within 1° \
         of a singularity excluded). Texel spread: max/min texel solid angle of a 256-texel-high map \
         (the resolution a map wastes where it over-samples).\n"
    );
    table_header(
        md,
        "| mapping | round trip max err | texel spread | GPU ms | SPIR-V instr |",
    );
    let dirs = fibonacci_sphere(20_000);
    let angle = angle_deg;
    let far_from = |d: Vec3, s: Vec3| d.dot(s) < 1f32.to_radians().cos();
    let mut cube_err = 0.0f64;
    let mut eq_err = 0.0f64;
    let mut sphere_err = 0.0f64;
    for &d in &dirs {
        let (face, s, t) = cube_dir_to_face_uv(d);
        cube_err = cube_err.max(angle(d, cube_face_uv_to_dir(face, s, t)));
        if far_from(d, Vec3::Y) && far_from(d, -Vec3::Y) {
            eq_err = eq_err.max(angle(d, equirect_uv_to_direction(equirect_uv(d))));
        }
        if far_from(d, -Vec3::Z) {
            sphere_err = sphere_err.max(angle(d, sphere_uv_to_dir(sphere_uv(d))));
        }
    }
    let spread = |v: Vec<f64>| {
        let max = v.iter().copied().fold(f64::MIN, f64::max);
        let min = v.iter().copied().fold(f64::MAX, f64::min);
        max / min
    };
    let cube_spread = spread(
        (0..256)
            .flat_map(|y| (0..256).map(move |x| cube_texel_solid_angle(256, x, y)))
            .collect(),
    );
    let eq_spread = spread(
        (0..256)
            .map(|y| equirect_texel_solid_angle(512, 256, y))
            .collect(),
    );
    for (name, mapping, dimension, err, spread_text) in [
        (
            "cube",
            "cube",
            "cube",
            cube_err,
            format!("{cube_spread:.2}"),
        ),
        (
            "equirect",
            "equirect",
            "2d",
            eq_err,
            format!("{eq_spread:.0}"),
        ),
        (
            "sphere",
            "sphere",
            "2d",
            sphere_err,
            "unbounded near (0,0,-1)".to_string(),
        ),
    ] {
        let node = EnvLookup::from_options(&Options::new().with("mapping", mapping))?;
        let cost = timer.cost(Arc::new(node), &[("map", "@checker", dimension)])?;
        let _ = writeln!(
            md,
            "| {name} | {err:.2e}° | {spread_text} | {}",
            cost.cells()
        );
    }
    Ok(())
}

fn sh_section(md: &mut String, timer: &Timer) -> Result<(), Box<dyn std::error::Error>> {
    use shadeloom_techniques::precompute::env::load_equirect;
    use shadeloom_techniques::precompute::sh::project_equirect;
    use shadeloom_techniques::sh::ShEval;
    let _ = writeln!(md, "\n## sh-eval on the bundled HDRIs\n");
    let _ = writeln!(
        md,
        "Irradiance (luminance) from projected coefficients against brute-force cosine integration \
         of the same 256x128 image, at 96 normals: mean and max of |E_sh - E| / E.\n"
    );
    table_header(
        md,
        "| HDRI | L1 (4) mean | L1 max | L2 (9) mean | L2 max | L2 clamped max |",
    );
    let normals = fibonacci_sphere(96);
    let luminance = |c: Vec3| f64::from(c.x + c.y + c.z) / 3.0;
    let dir = crate::bundled::root().join("assets/hdri");
    let mut names: Vec<PathBuf> = std::fs::read_dir(&dir)?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.to_string_lossy().ends_with("_256x128.hdr"))
        .collect();
    names.sort();
    let l1 = ShEval::irradiance(1)?;
    let l2 = ShEval::irradiance(2)?;
    let l2c = ShEval::irradiance(2)?.with_clamp(true);
    for path in &names {
        let env = load_equirect(path)?.image;
        // Truth: sum over texels of L max(0, n.d) dω.
        let texels: Vec<(Vec3, f64, f64)> = (0..env.height())
            .flat_map(|y| (0..env.width()).map(move |x| (x, y)))
            .map(|(x, y)| {
                let t = env.texel(x, y);
                (
                    env.texel_dir(x, y),
                    f64::from(t[0] + t[1] + t[2]) / 3.0,
                    env.texel_solid_angle(y),
                )
            })
            .collect();
        let coeffs: Vec<Vec3> = project_equirect(&env, 2)?.sh9().to_vec();
        let mut stats = [(0.0f64, 0.0f64); 3];
        for &n in &normals {
            let truth: f64 = texels
                .iter()
                .map(|(d, l, w)| l * w * f64::from(n.dot(*d).max(0.0)))
                .sum();
            for (k, (eval, count)) in [(&l1, 4usize), (&l2, 9), (&l2c, 9)].into_iter().enumerate() {
                let e = luminance(eval.reference(&coeffs[..count], n, 1.0)?);
                let rel = (e - truth).abs() / truth.max(1e-12);
                stats[k].0 += rel / normals.len() as f64;
                stats[k].1 = stats[k].1.max(rel);
            }
        }
        let name = path
            .file_name()
            .unwrap_or_default()
            .to_string_lossy()
            .replace("_256x128.hdr", "");
        let _ = writeln!(
            md,
            "| {name} | {:.1}% | {:.1}% | {:.1}% | {:.1}% | {:.1}% |",
            100.0 * stats[0].0,
            100.0 * stats[0].1,
            100.0 * stats[1].0,
            100.0 * stats[1].1,
            100.0 * stats[2].1
        );
    }
    md.push('\n');
    table_header(md, "| order | GPU ms | SPIR-V instr |");
    for (name, node) in [("L1 (4 coefficients)", l1), ("L2 (9 coefficients)", l2)] {
        let cost = timer.cost(Arc::new(node), &[])?;
        let _ = writeln!(md, "| {name} | {}", cost.cells());
    }
    Ok(())
}
