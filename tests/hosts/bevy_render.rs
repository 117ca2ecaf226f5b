//! The wgpu side of the Bevy render check: `crates/shadeloom-bevy/tests/render.rs` draws the
//! example materials in a headless Bevy 0.20 app through the plugin, and compares each image
//! with the one written here. Bevy cannot be built in this workspace (see
//! `crates/shadeloom-bevy/README.md`), so the check is two steps, run together by
//! `crates/shadeloom-bevy/render-check.sh`: this (ignored) test writes the check's directory,
//! then the plugin's test reads it.
//!
//! The directory (`target/tmp/bevy-render-check`, or `$SHADELOOM_BEVY_REFERENCE`) holds
//! - `scene.json`: the image size, the camera, the model matrix, the directional lights, the
//!   point and spot lights of the `punctual` case in Bevy's units (lumens, the camera's EV100)
//!   and the mesh (the browser tests' harness quad, whose inputs vary across the screen; also
//!   with one normal everywhere, `flat_mesh`), and one case per material: its file, its
//!   textures, how many lights it reads, its mesh and its reference image;
//! - `materials/*.ron`: every example material (those reading the per-vertex occlusion, which
//!   Bevy's `VertexOutput` lacks, fold their AO node on both sides), and `file_textures.ron`,
//!   the bump-only brick wall reading two PNG files, so that the plugin's own image loading is
//!   checked, `two_lights.ron`, Blinn-Phong over both lights (every example reads one),
//!   `punctual.ron`, Blinn-Phong in physical units over two slots under point and spot lights,
//!   `patterns_mipmapped.ron`, brick_wall_bump_only again, its patterns with their mip chains
//!   here and made by the plugin's loader there (no texels travel),
//!   `hot_reload.ron` / `hot_reload_after.ron`, the hemisphere under two sky colours (the
//!   plugin's test overwrites the first with the second while the app runs);
//! - `textures/*.bin`: each `@` texture's texels as both renders upload them (level 0 only,
//!   so that the hand-set images and the reference agree), layer by layer, in the GPU format
//!   the case names: `rgba8` / `srgb8_alpha8` bytes, `rgba32f` little-endian f32, `rgba16f`
//!   little-endian f16 (the wgpu renderer's float format where the adapter cannot filter
//!   f32, e.g. wgpu's GL back end on llvmpipe; it rounds the f32 texels to f16 on upload);
//! - `adapter` in `scene.json`: the wgpu back end and adapter that drew the references. The
//!   plugin's test requires Bevy's to be the same: on the same texels, wgpu's GL back end
//!   (llvmpipe) draws every cube-map case differently from its Vulkan back end (lavapipe) in
//!   a few pixels on short lines (measured: 5 to 31 pixels over 3/255, worst 15 to 130/255;
//!   every 2D case within 1/255, the f16 equirect included), so a reference drawn on another
//!   back end than Bevy's fails for reasons outside the plugin;
//! - `reference/*.png`: the wgpu (lavapipe) render, 8-bit sRGB as Bevy's view target stores it.
//!
//! Both sides compile the material for the same mesh attributes (all but the occlusion), so
//! they specialize alike; Bevy's camera is the same look-at and vertical field of view (its
//! reverse-Z depth changes nothing visible) and its lights are `DirectionalLight`s whose
//! colour times illuminance times the camera's exposure is the light colour here; the
//! `punctual` case's are Bevy's `PointLight`s and `SpotLight`s in lumens, which this side
//! converts as Bevy does ([`BevyLight::frame_light`]).

use super::browser::{self, SIZE};
use super::three::scene as three_scene;
use super::webgl2::textures;
use super::{example_materials, stem};
use glam::Vec3;
use shadeloom_assets::texture;
use shadeloom_core::compile_for;
use shadeloom_core::host::Hosts;
use shadeloom_core::host::bevy::mesh_attributes;
use shadeloom_core::material::load_str;
use shadeloom_wgpu::frame::{Light, Projection};
use shadeloom_wgpu::harness::Affine;
use shadeloom_wgpu::{FrameUniform, GpuMaterial, TargetFormat, test_renderer};
use std::path::{Path, PathBuf};

fn out_dir() -> PathBuf {
    std::env::var_os("SHADELOOM_BEVY_REFERENCE")
        .map(PathBuf::from)
        .unwrap_or_else(|| Path::new(env!("CARGO_TARGET_TMPDIR")).join("bevy-render-check"))
}

/// The bump-only brick wall with its two maps as PNG files beside it.
const FILE_TEXTURES: &str = r#"// Written by tests/hosts/bevy_render.rs: brick_wall_bump_only.ron reading PNG files.
Material(
    name: "brick wall (bump only, PNG files)",
    textures: {
        "albedo": (source: "bricks_albedo.png", color_space: "srgb"),
        "normal_map": (source: "bricks_normal.png", color_space: "linear"),
    },
    nodes: {
        "bump": (kind: "perturb-normal", options: { "space": "world" },
                 inputs: { "map": "normal_map" }),
        "base": (kind: "texture-sample", inputs: { "texture": "albedo" }),
        "lit": (kind: "phong",
                params: { "specular_color": [0.25, 0.25, 0.25], "exponent": 24.0, "ambient": [0.08, 0.08, 0.08] },
                inputs: { "normal": ("bump", "normal"), "base_color": ("base", "rgb") }),
    },
    outputs: { "color": ("lit", "color") },
)
"#;

/// Two lights summed: with one light per example, this is what reads Bevy's second light.
const TWO_LIGHTS: &str = r#"// Written by tests/hosts/bevy_render.rs: Blinn-Phong over two lights.
Material(
    name: "two lights",
    nodes: {
        "lit": (kind: "blinn-phong", options: { "lights": 2 },
                params: { "specular_color": [0.3, 0.3, 0.3], "exponent": 32.0, "ambient": [0.05, 0.05, 0.05] },
                inputs: { "base_color": [0.7, 0.55, 0.4] }),
    },
    outputs: { "color": ("lit", "color") },
)
"#;

/// Blinn-Phong in physical units over two light slots: the point and spot light case.
const PUNCTUAL: &str = r#"// Written by tests/hosts/bevy_render.rs: Blinn-Phong (physical units) over two light slots.
Material(
    name: "point and spot lights",
    nodes: {
        "lit": (kind: "blinn-phong", options: { "lights": 2, "physical": true },
                params: { "specular_color": [0.25, 0.25, 0.25], "exponent": 24.0, "ambient": [0.0, 0.0, 0.0] },
                inputs: { "base_color": [0.75, 0.7, 0.65] }),
    },
    outputs: { "color": ("lit", "color") },
)
"#;

/// The `punctual` case's lights as a Bevy app writes them: `PointLight` / `SpotLight`
/// intensity in lumens, linear colour, range, cone half angles, under a camera of `EV100`.
/// A bright point light, a spot light and a point light 5000 times dimmer than the first: the
/// material reads two slots, and Bevy's cluster lists both point lights before the spot, so
/// only a choice by brightness at the fragment reads the spot (the dim light adds under
/// 1/255 wherever it is chosen instead, outside the spot's cone).
const EV100: f32 = 7.0;
struct BevyLight {
    position: Vec3,
    /// Spot lights: where it shines and its inner and outer half angles.
    spot: Option<(Vec3, f32, f32)>,
    color: Vec3,
    lumens: f32,
    range: f32,
}

fn punctual_lights() -> [BevyLight; 3] {
    [
        BevyLight {
            position: Vec3::new(-0.6, 0.5, 1.0),
            spot: None,
            color: Vec3::new(1.0, 0.85, 0.7),
            lumens: 2500.0,
            range: 6.0,
        },
        BevyLight {
            position: Vec3::new(0.9, -0.6, 0.8),
            spot: None,
            color: Vec3::new(0.4, 0.6, 1.0),
            lumens: 0.5,
            range: 6.0,
        },
        BevyLight {
            position: Vec3::new(0.2, 1.2, 1.3),
            spot: Some((Vec3::new(-0.1, -1.4, -1.3), 0.25, 0.5)),
            color: Vec3::new(0.7, 0.9, 1.0),
            lumens: 6000.0,
            range: 8.0,
        },
    ]
}

impl BevyLight {
    /// The frame record's light, in Bevy's meaning of its units (bevy_pbr 0.20.1
    /// `render/light.rs`: candela = lumens / 4 pi for point and spot lights alike; the shader
    /// scales every light by the camera's exposure, `2^-EV100 / 1.2`).
    fn frame_light(&self) -> Light {
        let exposure = (-EV100).exp2() / 1.2;
        let color = self.color * self.lumens / (4.0 * std::f32::consts::PI) * exposure;
        match self.spot {
            None => Light::Point {
                position: self.position,
                color,
                range: self.range,
            },
            Some((direction, inner, outer)) => Light::Spot {
                position: self.position,
                direction,
                color,
                range: self.range,
                inner,
                outer,
            },
        }
    }

    fn json(&self) -> serde_json::Value {
        serde_json::json!({
            "position": self.position.to_array(),
            "spot": self.spot.map(|(d, inner, outer)| serde_json::json!({
                "direction": d.to_array(), "inner": inner, "outer": outer,
            })),
            "color": self.color.to_array(),
            "lumens": self.lumens,
            "range": self.range,
        })
    }
}

fn write_pattern_png(name: &str, srgb: bool, path: &Path) {
    let data = texture::pattern(name, srgb).unwrap_or_else(|| panic!("no pattern {name}"));
    let texture::Texels::Unorm8(texels) = &data.texels else {
        panic!("{name} is not 8-bit");
    };
    let level0 = texels[data.level_range(0, 0)].to_vec();
    image::RgbaImage::from_raw(data.width, data.height, level0)
        .unwrap()
        .save(path)
        .unwrap();
}

/// Each texture of the page JSON `textures` (base64 per layer and level) as one file of
/// level-0 texels, layer after layer; the JSON entry for `scene.json`.
fn write_textures(dir: &Path, case: &str, page: &serde_json::Value) -> Vec<serde_json::Value> {
    let mut out = Vec::new();
    for (binding, t) in page.as_object().unwrap() {
        let images = t["images"].as_array().unwrap();
        // The page's float texels are f32 whatever its `format` (WebGL's internal format,
        // which the driver rounds to); this file holds the texels in the format it names, as
        // the wgpu render uploaded them: for `rgba16f` the renderer's own f32 -> f16 rounding
        // (`Renderer::upload_texture`), so the Bevy side samples the very same halves.
        let half = match t["format"].as_str().unwrap() {
            "rgba16f" => true,
            "rgba32f" | "rgba8" | "srgb8_alpha8" => false,
            other => panic!("{case} {binding}: no file layout for format {other}"),
        };
        let mut bytes = Vec::new();
        for layer in images {
            let levels = layer.as_array().unwrap();
            assert_eq!(levels.len(), 1, "{case} {binding}: level 0 only");
            let level = base64::decode(levels[0].as_str().unwrap()).unwrap();
            if half {
                bytes.extend(level.chunks_exact(4).flat_map(|b| {
                    half::f16::from_f32(f32::from_le_bytes([b[0], b[1], b[2], b[3]])).to_le_bytes()
                }));
            } else {
                bytes.extend(level);
            }
        }
        let file = format!("textures/{case}_{binding}.bin");
        std::fs::write(dir.join(&file), bytes).unwrap();
        out.push(serde_json::json!({
            "binding": binding,
            "source": t["source"],
            "dimension": t["dimension"],
            "width": t["width"],
            "height": t["height"],
            "layers": images.len(),
            "format": t["format"],
            "file": file,
        }));
    }
    out
}

#[test]
#[ignore = "writes the wgpu side of the Bevy render check; run by crates/shadeloom-bevy/render-check.sh"]
fn bevy_render_reference() {
    let renderer = test_renderer().expect("the Bevy render check needs a wgpu adapter");
    let dir = out_dir();
    for sub in ["materials", "textures", "reference"] {
        std::fs::create_dir_all(dir.join(sub)).unwrap();
    }
    let quad = browser::harness_scene().mesh();
    // The same quad with one normal everywhere: see `flat_normals` below.
    let mut flat_scene = browser::harness_scene();
    flat_scene.normal = Affine {
        origin: Vec3::Z,
        dx: Vec3::ZERO,
        dy: Vec3::ZERO,
    };
    let flat = flat_scene.mesh();
    let (gpu_quad, gpu_flat) = (
        renderer.upload_mesh(&quad).unwrap(),
        renderer.upload_mesh(&flat).unwrap(),
    );
    let target = renderer
        .create_target(SIZE, SIZE, TargetFormat::Rgba8UnormSrgb)
        .unwrap();
    let env = textures::environment();
    let lights = vec![
        Light::directional(Vec3::new(0.4, 0.6, 1.0), Vec3::new(1.0, 0.9, 0.8)),
        Light::directional(Vec3::new(-0.7, 0.3, 0.6), Vec3::new(0.3, 0.4, 0.6)),
    ];
    let scene = three_scene(lights.clone());
    let clear = [1.0, 0.0, 1.0, 1.0];

    let mut materials: Vec<(String, String)> = Vec::new();
    for path in example_materials() {
        materials.push((stem(&path), std::fs::read_to_string(&path).unwrap()));
    }
    write_pattern_png(
        "@bricks_albedo",
        true,
        &dir.join("materials/bricks_albedo.png"),
    );
    write_pattern_png(
        "@bricks_normal",
        false,
        &dir.join("materials/bricks_normal.png"),
    );
    materials.push(("file_textures".into(), FILE_TEXTURES.into()));
    materials.push(("two_lights".into(), TWO_LIGHTS.into()));
    materials.push(("punctual".into(), PUNCTUAL.into()));
    // The plugin's loader makes the generated `@` patterns itself, with their mip chains
    // where the reflection says `needs_mips`: this case's reference samples them with mips,
    // and its Bevy side sets no texture.
    let bump_only = materials
        .iter()
        .find(|(n, _)| n == "brick_wall_bump_only")
        .expect("brick_wall_bump_only.ron reads two patterns")
        .1
        .clone();
    materials.push(("patterns_mipmapped".into(), bump_only));
    // The bright point light and the spot: the two the brightness choice keeps.
    let punctual: Vec<Light> = punctual_lights()
        .iter()
        .filter(|l| l.lumens > 1.0)
        .map(BevyLight::frame_light)
        .collect();
    // Hot reload: the plugin's test loads `hot_reload.ron`, then overwrites it with
    // `hot_reload_after.ron` (another sky colour) and must draw that one's picture.
    let hemisphere = std::fs::read_to_string(
        example_materials()
            .iter()
            .find(|p| stem(p) == "hemisphere")
            .unwrap(),
    )
    .unwrap();
    let after = hemisphere.replace("[0.60, 0.72, 0.95]", "[0.95, 0.55, 0.30]");
    assert_ne!(after, hemisphere, "the sky colour is in hemisphere.ron");
    // The text to start from again: a run that stopped half-way leaves `hot_reload.ron` edited.
    std::fs::write(dir.join("materials/hot_reload_before.ron"), &hemisphere).unwrap();
    materials.push(("hot_reload".into(), hemisphere));
    materials.push(("hot_reload_after".into(), after));
    // A vertex-stage node (brick_wall's `to-tangent-space`) runs per vertex in the standalone
    // host and per fragment in Bevy's (a fragment shader is all a Bevy material gives), which
    // differ where normals vary across a triangle; with one normal the tangent-space view is
    // linear in the position, so interpolating it is exact and the two must agree.
    let flat_normals = ["brick_wall"];

    let registry = shadeloom::registry();
    let hosts = Hosts::with_std();
    let (standalone, bevy) = (hosts.get("standalone").unwrap(), hosts.get("bevy").unwrap());
    let mut cases = Vec::new();
    let runs = materials.iter().map(|(n, t)| (n.clone(), t, false)).chain(
        materials
            .iter()
            .filter(|(n, _)| flat_normals.contains(&n.as_str()))
            .map(|(n, t)| (n.clone(), t, true)),
    );
    for (name, text, flat_normals) in runs {
        let file = format!("materials/{name}.ron");
        let (name, mesh) = if flat_normals {
            (format!("{name}_flat_normals"), &gpu_flat)
        } else {
            (name, &gpu_quad)
        };
        let name = &name;
        let graph = load_str(text, &file, &registry).unwrap_or_else(|e| panic!("{e}"));
        // The plugin's loader compiles for these attributes too: a material reading the
        // per-vertex occlusion folds its AO node (a diagnostic names it) on both sides.
        compile_for(&graph, &mesh_attributes(), bevy.clone())
            .unwrap_or_else(|e| panic!("{name}: the bevy host: {e}"));
        let m = compile_for(&graph, &mesh_attributes(), standalone.clone())
            .unwrap_or_else(|e| panic!("{name}: {e}"));
        std::fs::write(dir.join(&file), text).unwrap();
        let mipmapped = name == "patterns_mipmapped";
        let (mut resources, page) = textures::textures(
            &renderer,
            &m,
            &env,
            &dir.join("materials"),
            false,
            !mipmapped,
        );
        // File textures are the plugin's to load; only `@` sources travel as texels, and for
        // the mipmapped case none: the plugin makes the patterns.
        let page: serde_json::Map<String, serde_json::Value> = page
            .as_object()
            .unwrap()
            .iter()
            .filter(|(_, t)| !mipmapped && t["source"].as_str().is_some_and(|s| s.starts_with('@')))
            .map(|(k, v)| (k.clone(), v.clone()))
            .collect();
        let texture_files = write_textures(&dir, name, &serde_json::Value::Object(page));

        let material = GpuMaterial::from_compiled(&renderer, &m, &mut resources).unwrap();
        let draw = |lights: &[Light]| {
            let frame = FrameUniform::new(&three_scene(lights.to_vec()), 1.0).unwrap();
            renderer
                .render(&material, mesh, &frame, &target, clear)
                .unwrap();
            renderer.read_target(&target).unwrap().to_srgb8()
        };
        let is_punctual = name == "punctual";
        let image = draw(if is_punctual { &punctual } else { &lights });
        // Bevy orders its directional lights by render-world entity, which an app does not
        // choose: a case gives Bevy only the lights its picture depends on (the first alone
        // when the second changes nothing: the material reads one light, or none). The
        // punctual case has no directional light, only `punctual_lights`.
        let lights_read = if is_punctual {
            0
        } else if draw(&lights[..1]) == image {
            1
        } else {
            lights.len()
        };
        let drawn = image.pixels().filter(|p| p.0 != [255, 0, 255, 255]).count();
        assert!(
            drawn > 200,
            "{name}: the wgpu render drew only {drawn} pixels"
        );
        let reference = format!("reference/{name}.png");
        image.save(dir.join(&reference)).unwrap();
        cases.push(serde_json::json!({
            "name": name,
            "material": file,
            "textures": texture_files,
            "lights": lights_read,
            "flat_normals": flat_normals,
            "punctual": is_punctual,
            "reference": reference,
        }));
    }
    let c = scene.camera;
    let Projection::Perspective { fovy, near, far } = c.projection else {
        unreachable!("a perspective camera")
    };
    let adapter = renderer.adapter_info();
    let json = serde_json::json!({
        "adapter": {
            "backend": format!("{:?}", adapter.backend),
            "name": adapter.name,
            "driver": adapter.driver,
            "driver_info": adapter.driver_info,
        },
        "size": SIZE,
        "clear": clear,
        "camera": {
            "eye": c.eye.to_array(), "target": c.target.to_array(), "up": c.up.to_array(),
            "fovy_degrees": fovy.to_degrees(), "near": near, "far": far,
        },
        "model": scene.model.to_cols_array(),
        "lights": lights.iter().map(|l| match *l {
            Light::Directional { towards, color } => serde_json::json!({
                "towards": towards.to_array(), "color": color.to_array(),
            }),
            Light::Point { .. } | Light::Spot { .. } => {
                unreachable!("Bevy's body reads directional lights only")
            }
        }).collect::<Vec<_>>(),
        "punctual": {
            "ev100": EV100,
            "lights": punctual_lights().iter().map(BevyLight::json).collect::<Vec<_>>(),
        },
        "mesh": browser::mesh_json(&quad),
        "flat_mesh": browser::mesh_json(&flat),
        "cases": cases,
    });
    assert!(
        cases.iter().any(|c| c["lights"] == 2),
        "some case reads the second light"
    );
    std::fs::write(
        dir.join("scene.json"),
        serde_json::to_string_pretty(&json).unwrap(),
    )
    .unwrap();
    println!(
        "wrote {} cases to {} ({:?}, {})",
        cases.len(),
        dir.display(),
        adapter.backend,
        adapter.name
    );
}
