//! `shadeloom showcase`: the README's main job. Renders one tile per technique after the
//! lecture's scenes into a labeled contact sheet, on the bundled assets only, and writes every
//! example material's source for every target.

use crate::bundled;
use clap::Args;
use glam::{Mat4, Vec3};
use image::{Rgba, RgbaImage};
use shadeloom_assets::MeshData;
use shadeloom_core::back::{self, Target};
use shadeloom_core::{CompiledMaterial, SceneInfo};
use shadeloom_techniques::precompute::ao::{AoOptions, bake_vertex_ao};
use shadeloom_wgpu::{
    Camera, Environment, EnvironmentOptions, FrameUniform, GpuMaterial, Light, Renderer, Scene,
    TargetFormat, TextureResources,
};
use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::time::Instant;

#[derive(Debug, Args)]
pub struct ShowcaseArgs {
    /// Output folder.
    #[arg(short, long, default_value = "out")]
    pub output: PathBuf,
    /// Tile size in pixels.
    #[arg(long, default_value_t = 320)]
    pub tile: u32,
}

#[derive(Clone, Copy)]
enum MeshChoice {
    Plane,
    Sphere,
    Torus,
    Bunny,
    /// The bunny standing on a ground square: contact occlusion is what AO is for.
    BunnyOnGround,
}

struct Tile {
    label: &'static str,
    material: &'static str,
    mesh: MeshChoice,
    env: &'static str,
    camera: Camera,
    lights: Vec<Light>,
}

fn tiles() -> Vec<Tile> {
    let grazing = vec![Light::directional(
        Vec3::new(-0.8, 0.6, 0.35),
        Vec3::splat(1.1),
    )];
    // Low over the wall, where parallax shows: the bricks' tops occlude the mortar behind.
    let wall_camera = Camera::look_at(Vec3::new(0.0, -1.9, 1.15), Vec3::new(0.0, 0.15, 0.0));
    let bunny_camera = Camera::look_at(Vec3::new(0.0, 0.25, 2.6), Vec3::new(0.0, 0.05, 0.0));
    let front = Camera::look_at(Vec3::new(0.0, 0.4, 3.2), Vec3::ZERO);
    let ground_camera = Camera::look_at(Vec3::new(0.0, 0.9, 2.6), Vec3::new(0.0, -0.1, 0.0));
    let above = Camera::look_at(Vec3::new(0.0, 1.7, 2.6), Vec3::ZERO);
    let key = vec![Light::directional(Vec3::new(0.5, 0.7, 0.6), Vec3::ONE)];
    let tile = |label, material, mesh, env, camera, lights: &Vec<Light>| Tile {
        label,
        material,
        mesh,
        env,
        camera,
        lights: lights.clone(),
    };
    vec![
        tile(
            "bump only",
            "brick_wall_bump_only.ron",
            MeshChoice::Plane,
            "",
            wall_camera,
            &grazing,
        ),
        tile(
            "bump + parallax",
            "brick_wall.ron",
            MeshChoice::Plane,
            "",
            wall_camera,
            &grazing,
        ),
        tile(
            "hemisphere (cos)",
            "hemisphere.ron",
            MeshChoice::Bunny,
            "",
            bunny_camera,
            &key,
        ),
        tile(
            "hemisphere (sin)",
            "hemisphere_legacy.ron",
            MeshChoice::Bunny,
            "",
            bunny_camera,
            &key,
        ),
        tile(
            "cube-map mirror",
            "mirror_cube.ron",
            MeshChoice::Torus,
            "courtyard",
            above,
            &key,
        ),
        tile(
            "lat-long mirror",
            "mirror_equirect.ron",
            MeshChoice::Sphere,
            "city",
            front,
            &key,
        ),
        tile(
            "IBL courtyard",
            "ibl.ron",
            MeshChoice::Sphere,
            "courtyard",
            front,
            &key,
        ),
        tile(
            "IBL sunset",
            "ibl.ron",
            MeshChoice::Sphere,
            "sunset",
            front,
            &key,
        ),
        tile(
            "SH Uffizi",
            "sh_uffizi.ron",
            MeshChoice::Bunny,
            "",
            bunny_camera,
            &key,
        ),
        tile(
            "IBL studio",
            "ibl_subgraph.ron",
            MeshChoice::Torus,
            "studio",
            above,
            &key,
        ),
        // Ambient only (no direct light), so the occlusion term is what the image shows.
        tile(
            "AO off",
            "ao_off.ron",
            MeshChoice::BunnyOnGround,
            "",
            ground_camera,
            &vec![],
        ),
        tile(
            "AO on",
            "ao_ambient.ron",
            MeshChoice::BunnyOnGround,
            "",
            ground_camera,
            &vec![],
        ),
    ]
}

/// The bunny, centred and scaled to a height of 1.6.
fn load_bunny() -> Result<MeshData, Box<dyn std::error::Error>> {
    let path = bundled::root().join("assets/meshes/bunny.obj");
    let mut mesh = MeshData::load(&path)?;
    let (mut lo, mut hi) = (Vec3::splat(f32::MAX), Vec3::splat(f32::MIN));
    for p in &mesh.positions {
        lo = lo.min(Vec3::from(*p));
        hi = hi.max(Vec3::from(*p));
    }
    let scale = 1.6 / (hi - lo).max_element();
    let centre = (lo + hi) * 0.5;
    mesh.transform(Mat4::from_scale(Vec3::splat(scale)) * Mat4::from_translation(-centre));
    Ok(mesh)
}

/// Adds a 3.2 x 3.2 ground square (normal +Y) under the mesh's lowest point, as a 64 x 64
/// grid: per-vertex AO needs vertices where the contact shadow falls.
fn with_ground(mut mesh: MeshData) -> MeshData {
    const GRID: u32 = 64;
    let floor = mesh.positions.iter().map(|p| p[1]).fold(f32::MAX, f32::min);
    let half = 1.6;
    let base = mesh.positions.len() as u32;
    for j in 0..=GRID {
        for i in 0..=GRID {
            let (x, z) = (i as f32 / GRID as f32, j as f32 / GRID as f32);
            mesh.positions
                .push([-half + 2.0 * half * x, floor, -half + 2.0 * half * z]);
        }
    }
    if let Some(n) = mesh.normals.as_mut() {
        n.extend(std::iter::repeat_n(
            [0.0, 1.0, 0.0],
            ((GRID + 1) * (GRID + 1)) as usize,
        ));
    }
    // Attributes the ground cannot supply consistently are dropped rather than padded.
    mesh.uv0 = None;
    mesh.uv1 = None;
    mesh.tangents = None;
    mesh.colors = None;
    let at = |i: u32, j: u32| base + j * (GRID + 1) + i;
    for j in 0..GRID {
        for i in 0..GRID {
            // Counter-clockwise seen from above (+Y), the front-face winding.
            mesh.indices.extend([
                at(i, j),
                at(i, j + 1),
                at(i + 1, j + 1),
                at(i, j),
                at(i + 1, j + 1),
                at(i + 1, j),
            ]);
        }
    }
    mesh
}

/// Bakes per-vertex AO (cosine-weighted accessibility) into the mesh's occlusion attribute.
fn with_ao(mut mesh: MeshData, what: &str) -> Result<MeshData, Box<dyn std::error::Error>> {
    let ao = bake_vertex_ao(
        &mesh,
        &AoOptions {
            samples: 256,
            progress: true,
            ..Default::default()
        },
    )?;
    let mean = ao.values.iter().sum::<f32>() / ao.values.len().max(1) as f32;
    println!(
        "baked per-vertex AO for {what}: {} vertices, mean {mean:.3}, {:.1} M rays/s",
        ao.values.len(),
        ao.rays_per_second() / 1e6
    );
    mesh.occlusion = Some(ao.values);
    Ok(mesh)
}

fn compile_for(
    path: &Path,
    mesh: &MeshData,
) -> Result<CompiledMaterial, crate::compile::MaterialFailure> {
    crate::compile::load_and_compile(
        path,
        &SceneInfo {
            attributes: mesh.attributes(),
        },
    )
}

pub fn run(args: ShowcaseArgs) -> Result<(), Box<dyn std::error::Error>> {
    let start = Instant::now();
    let out = &args.output;
    std::fs::create_dir_all(out.join("shaders"))?;
    let materials_dir = bundled::root().join("examples/materials");

    // Every example material for every target.
    let mut written = 0;
    let mut names: Vec<PathBuf> = std::fs::read_dir(&materials_dir)?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|e| e == "ron"))
        .collect();
    names.sort();
    for path in &names {
        let stem = path
            .file_stem()
            .unwrap_or_default()
            .to_string_lossy()
            .to_string();
        let compiled = crate::compile::load_and_compile(path, &SceneInfo::default())?;
        for target in Target::ALL {
            for file in back::write(&compiled, target)? {
                let name = format!("{stem}.{}.{}", target.name(), file.extension);
                std::fs::write(out.join("shaders").join(name), file.contents.as_bytes())?;
                written += 1;
            }
        }
        std::fs::write(
            out.join("shaders").join(format!("{stem}.reflection.json")),
            compiled.reflection.to_json(),
        )?;
        // Each node's share of the material (`compile --stats`), as JSON and as the table.
        let stats = shadeloom_core::stats::material_stats(&compiled)?;
        std::fs::write(
            out.join("shaders").join(format!("{stem}.stats.json")),
            stats.to_json(),
        )?;
        std::fs::write(
            out.join("shaders").join(format!("{stem}.stats.txt")),
            stats.table(),
        )?;
    }
    println!(
        "wrote {written} shader files for {} materials to {}",
        names.len(),
        out.join("shaders").display()
    );

    let renderer = Renderer::new()?;
    let info = renderer.adapter_info();
    println!("rendering on {} ({:?})", info.name, info.backend);
    let bunny = with_ao(load_bunny()?, "the bunny")?;
    let bunny_on_ground = with_ao(with_ground(load_bunny()?), "the bunny on the ground")?;
    let mut environments: HashMap<&str, Environment> = HashMap::new();
    let mut env_options: HashMap<&str, EnvironmentOptions> = HashMap::new();
    let tiles = tiles();
    let size = args.tile;
    let mut images = Vec::new();
    for tile in &tiles {
        let mesh = match tile.mesh {
            MeshChoice::Plane => MeshData::builtin("plane")?,
            MeshChoice::Sphere => MeshData::builtin("sphere")?,
            MeshChoice::Torus => MeshData::builtin("torus")?,
            MeshChoice::Bunny => bunny.clone(),
            MeshChoice::BunnyOnGround => bunny_on_ground.clone(),
        };
        let path = materials_dir.join(tile.material);
        let compiled = compile_for(&path, &mesh)?;
        let mut resources = TextureResources::new(materials_dir.clone());
        if !tile.env.is_empty() {
            // Baked with the lecture's maps, again with more where a tile's material reads
            // more (`pbr`'s `@specular_ggx` and `@dfg`).
            let options = env_options.entry(tile.env).or_default();
            if options.widen_for(&compiled.reflection) || !environments.contains_key(tile.env) {
                let hdr = bundled::root().join(format!("assets/hdri/{}.hdr", tile.env));
                let t = Instant::now();
                environments.insert(tile.env, Environment::load(&renderer, &hdr, options)?);
                println!(
                    "baked environment {} in {:.1} s",
                    hdr.display(),
                    t.elapsed().as_secs_f32()
                );
            }
            resources.set_environment(environments[tile.env].clone());
        }
        let material = GpuMaterial::from_compiled(&renderer, &compiled, &mut resources)?;
        let gpu_mesh = renderer.upload_mesh(&mesh)?;
        let target = renderer.create_target(size, size, TargetFormat::Rgba8UnormSrgb)?;
        let scene = Scene {
            camera: tile.camera,
            model: Mat4::IDENTITY,
            lights: tile.lights.clone(),
        };
        let frame = FrameUniform::new(&scene, 1.0)?;
        renderer.render(
            &material,
            &gpu_mesh,
            &frame,
            &target,
            [0.02, 0.02, 0.025, 1.0],
        )?;
        let image = renderer.read_target(&target)?.to_srgb8();
        let file = out.join(format!("tile_{}.png", slug(tile.label)));
        image.save(&file)?;
        images.push((tile.label, image));
    }
    let t = Instant::now();
    for (label, kind) in HEATMAP_TILES {
        let image = heatmap_tile(&renderer, &materials_dir, kind, size)?;
        image.save(out.join(format!("tile_{}.png", slug(label))))?;
        images.push((label, image));
    }
    println!(
        "rendered {} heatmap tiles in {:.2} s",
        HEATMAP_TILES.len(),
        t.elapsed().as_secs_f32()
    );
    let sheet = contact_sheet(&images, size, 4);
    let sheet_path = out.join("showcase.png");
    sheet.save(&sheet_path)?;
    println!(
        "wrote {} ({} tiles) and the single tiles next to it",
        sheet_path.display(),
        images.len()
    );
    crate::report::run(crate::report::ReportArgs {
        material: None,
        output: out.to_path_buf(),
        frames: 12,
    })?;
    println!(
        "charts: {} (one per technique, linked from report.md)",
        out.join("charts").display()
    );
    println!("done in {:.1} s", start.elapsed().as_secs_f32());
    Ok(())
}

/// The heatmap tiles: the brick wall's parallax (occlusion mapping, 8 to 32 layers) seen
/// as the bump + parallax tile sees it, its error against the height-field intersection
/// (relief 256+16), and its march's loop trips per pixel.
const HEATMAP_TILES: [(&str, crate::heatmap::HeatmapKind); 2] = [
    ("POM error", crate::heatmap::HeatmapKind::Error),
    (
        "POM loop trips",
        crate::heatmap::HeatmapKind::Cost(shadeloom_core::builder::CostCounter::LoopTrips),
    ),
];

/// One heatmap tile of `brick_wall.ron` (`render --heatmap`), its legend inside the tile.
fn heatmap_tile(
    renderer: &Renderer,
    materials_dir: &Path,
    kind: crate::heatmap::HeatmapKind,
    size: u32,
) -> Result<RgbaImage, Box<dyn std::error::Error>> {
    use crate::heatmap::{Against, HeatValues, heatmap_graph, render_values};
    let mesh = MeshData::builtin("plane")?;
    let registry = shadeloom_techniques::registry();
    let graph = crate::compile::load_material(
        &materials_dir.join("brick_wall.ron"),
        &registry,
        &shadeloom_core::Limits::default(),
    )?;
    let against = Against::Reference;
    let (heat, _) = heatmap_graph(
        &graph,
        &[],
        &registry,
        kind,
        against,
        shadeloom_core::heatmap::Picture::Raw,
    )?;
    let scene_info = SceneInfo {
        attributes: mesh.attributes(),
    };
    let compiled = shadeloom_core::compile(&heat, &scene_info)?;
    let mut resources = TextureResources::new(materials_dir.to_path_buf());
    let material = GpuMaterial::from_compiled(renderer, &compiled, &mut resources)?;
    let gpu_mesh = renderer.upload_mesh(&mesh)?;
    let wall = &tiles()[1];
    let scene = Scene {
        camera: wall.camera,
        model: Mat4::IDENTITY,
        lights: wall.lights.clone(),
    };
    // The legend takes the bottom of the tile.
    let height = size.saturating_sub(HeatValues::LEGEND_HEIGHT).max(1);
    let frame = FrameUniform::new(&scene, size as f32 / height as f32)?;
    let values = render_values(renderer, &material, &gpu_mesh, &frame, (size, height))?;
    let s = values.summary();
    println!(
        "heatmap tile {}: {} over {} pixels, max {}, mean {:.4}",
        kind.name(),
        kind.describe(against),
        s.pixels,
        crate::heatmap::format_value(s.max),
        s.mean
    );
    Ok(values.picture(values.auto_range(kind), &kind.describe(against)))
}

fn slug(label: &str) -> String {
    shadeloom_core::ident::sanitize(label).into_owned()
}

const LABEL_HEIGHT: u32 = 28;

/// Tiles in a grid, each with its label underneath (8x8 bitmap font at 2x).
fn contact_sheet(images: &[(&str, RgbaImage)], size: u32, columns: u32) -> RgbaImage {
    let rows = (images.len() as u32).div_ceil(columns);
    let (cw, ch) = (size + 8, size + LABEL_HEIGHT + 8);
    let mut sheet = RgbaImage::from_pixel(columns * cw + 8, rows * ch + 8, Rgba([16, 16, 20, 255]));
    for (i, (label, image)) in images.iter().enumerate() {
        let (x0, y0) = (8 + (i as u32 % columns) * cw, 8 + (i as u32 / columns) * ch);
        image::imageops::overlay(&mut sheet, image, i64::from(x0), i64::from(y0));
        draw_text(
            &mut sheet,
            label,
            x0 + 4,
            y0 + size + 6,
            2,
            Rgba([235, 235, 235, 255]),
        );
    }
    sheet
}

fn draw_text(img: &mut RgbaImage, text: &str, x: u32, y: u32, scale: u32, color: Rgba<u8>) {
    use font8x8::UnicodeFonts;
    let mut cx = x;
    for c in text.chars() {
        let glyph = font8x8::BASIC_FONTS.get(c).unwrap_or([0; 8]);
        for (row, bits) in glyph.iter().enumerate() {
            for col in 0..8 {
                if bits & (1 << col) != 0 {
                    for dy in 0..scale {
                        for dx in 0..scale {
                            let (px, py) = (cx + col * scale + dx, y + row as u32 * scale + dy);
                            if px < img.width() && py < img.height() {
                                img.put_pixel(px, py, color);
                            }
                        }
                    }
                }
            }
        }
        cx += 8 * scale;
    }
}
