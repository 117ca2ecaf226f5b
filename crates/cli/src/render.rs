//! `shadeloom render MATERIAL.ron --mesh sphere|plane|cube|torus|FILE --env FILE.hdr --size WxH
//! -o out.png|out.exr`: renders one material headless and writes the image.

use crate::input;
use clap::Args;
use shadeloom_assets::mesh::gltf_material::load_mesh_with_material_with;
use shadeloom_wgpu::{
    Camera, Environment, EnvironmentOptions, FrameUniform, GltfMaterialUpload, GpuMaterial, Light,
    Renderer, Scene, TargetFormat, TextureResources,
};
use std::path::{Path, PathBuf};
use std::time::Instant;

#[derive(Debug, Clone, Args)]
pub struct RenderArgs {
    /// The material file (RON).
    pub material: PathBuf,
    /// A built-in mesh (plane, sphere, cube, torus) or a .obj / .gltf / .glb file.
    #[arg(long, default_value = "sphere")]
    pub mesh: String,
    /// Equirect HDR environment (.hdr or .exr) for @environment, @irradiance, @specular (Phong
    /// chain), @specular_ggx (GGX chain) and @dfg (split-sum table).
    #[arg(long)]
    pub env: Option<PathBuf>,
    /// Image size, WIDTHxHEIGHT (each at most --max-image-dimension).
    #[arg(long, default_value = "512x512", value_parser = parse_size, allow_hyphen_values = true)]
    pub size: (u32, u32),
    /// Output image: .png (8-bit sRGB) or .exr (half-float target, linear).
    #[arg(short = 'o', long = "output", default_value = "out.png")]
    pub output: PathBuf,
    /// Camera yaw around +Y in degrees (0 looks from +Z).
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    pub yaw: f32,
    /// Camera pitch in degrees (positive looks from above).
    #[arg(long, default_value_t = 15.0, allow_negative_numbers = true)]
    pub pitch: f32,
    /// Camera distance from the origin.
    #[arg(long, default_value_t = 3.5, allow_negative_numbers = true)]
    pub distance: f32,
    /// A parameter override, `node.param=v1,v2,...` (repeatable).
    #[arg(long = "param", value_parser = parse_param)]
    pub params: Vec<(String, Vec<f32>)>,
    /// Background color, linear `r,g,b`.
    #[arg(long, default_value = "0.02,0.02,0.025", value_parser = parse_rgb)]
    pub background: [f32; 3],
    /// Show per-pixel cost or error instead of the colour, in false colour with its legend
    /// (PNG): samples (texture lookups), loop-trips (entries into loop bodies: a parallax
    /// march's iterations), or error (against --error-against).
    #[arg(long, value_parser = crate::heatmap::parse_heatmap)]
    pub heatmap: Option<crate::heatmap::HeatmapKind>,
    /// What `--heatmap error` compares with: reference (each technique's exact reference) or
    /// most-accurate (the most accurate measured variant of each node the scene's budgets
    /// chose).
    #[arg(long, value_enum, default_value_t, requires = "heatmap")]
    pub error_against: crate::heatmap::Against,
    /// The range the heatmap's colours span, LOW,HIGH (default: 0 to the largest value).
    #[arg(long, value_delimiter = ',', num_args = 2, requires = "heatmap")]
    pub heatmap_range: Option<Vec<f32>>,
    #[command(flatten)]
    pub scene: crate::compile::SceneArgs,
    #[command(flatten)]
    pub input: crate::input::InputArgs,
}

pub fn parse_size(s: &str) -> Result<(u32, u32), String> {
    let (w, h) = s
        .split_once(['x', 'X'])
        .ok_or_else(|| format!("size `{s}` is not WIDTHxHEIGHT"))?;
    let parse = |v: &str| {
        v.trim()
            .parse::<u32>()
            .ok()
            .filter(|n| *n > 0)
            .ok_or_else(|| format!("size `{s}`: `{v}` is not a positive integer"))
    };
    Ok((parse(w)?, parse(h)?))
}

fn parse_floats(s: &str) -> Result<Vec<f32>, String> {
    s.split(',')
        .map(|v| {
            v.trim()
                .parse::<f32>()
                .ok()
                .filter(|x| x.is_finite())
                .ok_or_else(|| format!("`{v}` is not a finite number"))
        })
        .collect()
}

fn parse_param(s: &str) -> Result<(String, Vec<f32>), String> {
    let (name, values) = s
        .split_once('=')
        .ok_or_else(|| format!("parameter `{s}` is not node.param=v1,v2,..."))?;
    Ok((name.trim().to_string(), parse_floats(values)?))
}

fn parse_rgb(s: &str) -> Result<[f32; 3], String> {
    let v = parse_floats(s)?;
    <[f32; 3]>::try_from(v).map_err(|_| format!("background `{s}` needs three numbers r,g,b"))
}

/// The command line's scene: an orbit camera around the origin (radians), a white key light
/// from the upper right front and a dim fill from the back left.
pub fn studio_scene(distance: f32, yaw: f32, pitch: f32) -> Scene {
    Scene {
        camera: Camera::orbit(glam::Vec3::ZERO, distance, yaw, pitch),
        model: glam::Mat4::IDENTITY,
        lights: vec![
            Light::directional(glam::Vec3::new(0.5, 0.7, 0.6), glam::Vec3::splat(1.0)),
            Light::directional(glam::Vec3::new(-0.6, 0.2, -0.4), glam::Vec3::splat(0.25)),
        ],
    }
}

pub fn run_render(args: RenderArgs) -> Result<(), Box<dyn std::error::Error>> {
    let start = Instant::now();
    let limits = args.input.limits();
    let (width, height) = args.size;
    // RGBA8 for .png, RGBA16F for .exr: 8 bytes a texel bounds both.
    limits.check_image("the render target (--size)", width, height, 8)?;
    input::positive_finite("--distance", args.distance)?;
    let mut inputs = vec![args.material.as_path()];
    inputs.extend(args.env.as_deref());
    let mesh_path = Path::new(&args.mesh);
    if mesh_path.extension().is_some() {
        inputs.push(mesh_path);
    }
    input::check_outputs(&inputs, &[&args.output])?;
    if let Some(env) = &args.env {
        // Float RGB as decoded; the renderer's cube and mips add about as much again.
        input::check_image_file(env, &limits, 12)?;
    }
    let registry = shadeloom_techniques::registry();
    let graph = crate::compile::load_material(&args.material, &registry, &limits)?;
    let (mesh, gltf) =
        load_mesh_with_material_with(&args.mesh, &limits, &args.input.roots(mesh_path))?;
    // The scene may declare fewer attributes than the mesh has (to see a fallback), not more.
    let mut scene = args.scene.load(&limits)?;
    let provided = mesh.attributes();
    scene.mesh.attributes.retain(|a| provided.contains(a));
    let heatmap = args.heatmap;
    let against = args.error_against;
    let compiled = crate::compile::specialize_and_compile_with(
        &graph,
        &scene,
        &registry,
        shadeloom_core::host::standalone(),
        args.scene.explain,
        args.scene.probe(),
        |g, choices| match heatmap {
            None => Ok(g),
            Some(kind) => {
                let (g, notes) = crate::heatmap::heatmap_graph(
                    &g,
                    choices,
                    &registry,
                    kind,
                    against,
                    shadeloom_core::heatmap::Picture::Raw,
                )?;
                for n in notes {
                    eprintln!("note: heatmap: {n}");
                }
                Ok(g)
            }
        },
    )
    .map_err(|e| crate::compile::located(&args.material, &limits, e))?;

    let renderer = Renderer::new()?;
    let base_dir = args
        .material
        .parent()
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from("."));
    let mut resources =
        TextureResources::new(base_dir).with_input(args.input.roots(&args.material), limits);
    if let Some(env) = &args.env {
        // The full-size equirect with its mips is most of an environment's memory (715 MB of
        // the 8192 x 4096 maximum), the GGX chain and the DFG table only `pbr` reads: each made
        // only for a material that reads it.
        let opts = EnvironmentOptions::default().for_materials([&compiled.reflection]);
        let environment = Environment::load(&renderer, env, &opts)?;
        if !environment.sanitized.is_clean() {
            eprintln!("warning: {}: {}", env.display(), environment.sanitized);
        }
        resources.set_environment(environment);
    }
    gltf.register(&renderer, &mut resources)?;
    let mut material = GpuMaterial::from_compiled(&renderer, &compiled, &mut resources)?;
    gltf.apply(&mut material)?;
    for (name, values) in &args.params {
        material.set_param(name, values)?;
    }
    let gpu_mesh = renderer.upload_mesh(&mesh)?;

    let format = match args
        .output
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase)
        .as_deref()
    {
        Some("exr") => TargetFormat::Rgba16Float,
        Some("png") => TargetFormat::Rgba8UnormSrgb,
        _ => {
            return Err(format!(
                "output `{}` must end in .png or .exr",
                args.output.display()
            )
            .into());
        }
    };
    let scene = studio_scene(
        args.distance,
        args.yaw.to_radians(),
        args.pitch.to_radians(),
    );
    let frame = FrameUniform::new(&scene, width as f32 / height as f32)?;
    if let Some(kind) = heatmap {
        if format != TargetFormat::Rgba8UnormSrgb {
            return Err("--heatmap writes a .png (the legend is part of the picture)".into());
        }
        let values = crate::heatmap::render_values(
            &renderer,
            &material,
            &gpu_mesh,
            &frame,
            (width, height),
        )?;
        let s = values.summary();
        let range = match args.heatmap_range.as_deref() {
            Some([low, high]) if high > low => [*low, *high],
            Some(_) => return Err("--heatmap-range needs LOW,HIGH with LOW < HIGH".into()),
            None => values.auto_range(kind),
        };
        let what = kind.describe(against);
        println!(
            "heatmap: {what} over {} pixels: min {}, max {}, mean {:.4}; colours span {} (violet) to {} (yellow)",
            s.pixels,
            crate::heatmap::format_value(s.min),
            crate::heatmap::format_value(s.max),
            s.mean,
            crate::heatmap::format_value(range[0]),
            crate::heatmap::format_value(range[1]),
        );
        let staged = input::Staged::new(&args.output)?;
        values.picture(range, &what).save(staged.temp_path())?;
        staged.commit()?;
        println!(
            "rendered the {} heatmap of `{}` at {width}x{height} -> {} ({:.2} s)",
            kind.name(),
            compiled.name,
            args.output.display(),
            start.elapsed().as_secs_f64()
        );
        return Ok(());
    }
    let target = renderer.create_target(width, height, format)?;
    let [r, g, b] = args.background.map(f64::from);
    renderer.render(&material, &gpu_mesh, &frame, &target, [r, g, b, 1.0])?;
    let image = renderer.read_target(&target)?;
    let staged = input::Staged::new(&args.output)?;
    image.save(staged.temp_path())?;
    staged.commit()?;
    println!(
        "rendered `{}` on {} ({} triangles) with {} at {width}x{height} -> {} ({:.2} s)",
        compiled.name,
        mesh.name,
        mesh.triangle_count(),
        renderer.adapter_info().name,
        args.output.display(),
        start.elapsed().as_secs_f64()
    );
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn arguments_parse_and_reject_bad_values() {
        assert_eq!(parse_size("640x480"), Ok((640, 480)));
        assert!(parse_size("640").is_err());
        assert!(parse_size("0x10").is_err());
        assert_eq!(
            parse_param("tint.value=1,0.5,0"),
            Ok(("tint.value".into(), vec![1.0, 0.5, 0.0]))
        );
        assert!(parse_param("tint.value").is_err());
        assert!(parse_param("tint.value=1,nan").is_err());
        assert_eq!(parse_rgb("0,0.5,1"), Ok([0.0, 0.5, 1.0]));
        assert!(parse_rgb("0,1").is_err());
    }
}
