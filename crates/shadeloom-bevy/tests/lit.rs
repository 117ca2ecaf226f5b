//! The engine-lit extension against Bevy's own features: a headless Bevy 0.20 app (lavapipe
//! through Bevy's wgpu) draws pairs of pictures, one with a shadeloom material as the
//! `ShadeloomExtension` of a `StandardMaterial`, one with the StandardMaterial feature that
//! does the same thing, and compares them.
//!
//! - `normal`: perturb-normal (tests/lit/bump.ron) against `normal_map_texture` over the same
//!   map, on a UV sphere with generated tangents under one directional light;
//! - `occlusion`: ao-modulate's visibility from an AO map (ao.ron) against
//!   `occlusion_texture`, lit by ambient light only (what occlusion darkens);
//! - `shadow`: a point light and a shadow-casting cube over a plane whose extension feeds only
//!   the base colour (albedo.ron) against the same scene with a StandardMaterial plane
//!   (`base_color_texture`): the shadow is Bevy's on both.
//!
//! Each comparison has a control that must fail it: the StandardMaterial's normal map read with
//! `flip_normal_map_y`, no occlusion texture, the point light's shadows off. A comparison counts
//! only when enough of the picture is drawn, and the shadow scene checks that its shadow is
//! there. Also: a material with an output Bevy has no `PbrInput` field for fails to load,
//! naming its node.
//!
//! Run with `render-check.sh` (or `cargo +nightly test --ignore-rust-version --test lit`); it
//! writes the pictures to target/tmp/bevy-lit-check.

use bevy::asset::LoadState;
use bevy::camera::Exposure;
use bevy::camera::visibility::RenderLayers;
use bevy::light::{GlobalAmbientLight, PointLightShadowMap};
use bevy::pbr::ParallaxMappingMethod;
use bevy::prelude::*;
use shadeloom_bevy::{ShadeloomExtension, ShadeloomLit};
use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex};

#[path = "common/compare.rs"]
mod compare;
#[path = "common/harness.rs"]
mod harness;
use compare::{CLEAR, checker, compare, load_std, sphere};
use harness::{Readbacks, View, save_png, settled, spawn_view, unpadded};

const SIZE: u32 = 64;
const MAX_FRAMES: usize = 2000;
/// A comparison counts only with this many drawn pixels (of 4096) on both sides.
const MIN_DRAWN: usize = 800;

/// What a mesh draws with.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Look {
    /// The extension from `tests/lit/<file>` over the scene's StandardMaterial.
    Extension(&'static str),
    /// The scene's StandardMaterial with its own feature on.
    Standard,
    /// The control: the feature on with the wrong convention, or off.
    Control,
    /// Parallax only, a second control: the extension from `tests/lit/<file>` without the
    /// v flip of the tangent-space view.
    Unflipped(&'static str),
    /// The extension from `tests/lit/<file>` over the scene's StandardMaterial with its own
    /// feature on, which the extension reads through a `@mesh.*` role the test does not set.
    MeshRole(&'static str),
}

#[derive(Clone, Copy, Debug, PartialEq)]
enum Scene {
    Normal,
    Occlusion,
    Shadow,
    ParallaxRelief,
    ParallaxOcclusion,
}

const SCENES: [Scene; 5] = [
    Scene::Normal,
    Scene::Occlusion,
    Scene::Shadow,
    Scene::ParallaxRelief,
    Scene::ParallaxOcclusion,
];

/// Parallax: Bevy's `parallax_depth_scale` and shadeloom's `scale` (= `bias`) in the
/// parallax_*.ron files, and Bevy's `max_parallax_layer_count` (their `max_layers`).
const DEPTH_SCALE: f32 = 0.08;
const MAX_LAYERS: f32 = 32.0;

#[derive(Clone, Debug)]
struct Case {
    scene: Scene,
    look: Look,
}

impl Case {
    fn label(&self) -> String {
        format!("{:?}/{:?}", self.scene, self.look)
    }
}

fn cases() -> Vec<Case> {
    let mut out = Vec::new();
    for (scene, file) in [
        (Scene::Normal, "bump.ron"),
        (Scene::Occlusion, "ao.ron"),
        (Scene::Shadow, "albedo.ron"),
        (Scene::ParallaxRelief, "parallax_relief.ron"),
        (Scene::ParallaxOcclusion, "parallax_occlusion.ron"),
    ] {
        for look in [Look::Extension(file), Look::Standard, Look::Control] {
            out.push(Case { scene, look });
        }
    }
    out.push(Case {
        scene: Scene::ParallaxRelief,
        look: Look::Unflipped("parallax_relief_unflipped.ron"),
    });
    out.push(Case {
        scene: Scene::ParallaxOcclusion,
        look: Look::Unflipped("parallax_occlusion_unflipped.ron"),
    });
    out.push(Case {
        scene: Scene::Shadow,
        look: Look::MeshRole("mesh_albedo.ron"),
    });
    out
}

/// The asset folder: this file's materials and the textures written next to them.
fn asset_dir() -> PathBuf {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let dir = std::env::var_os("SHADELOOM_BEVY_LIT_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| root.join("target/tmp/bevy-lit-check"));
    std::fs::create_dir_all(&dir).unwrap();
    for entry in std::fs::read_dir(Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/lit")).unwrap()
    {
        let path = entry.unwrap().path();
        std::fs::copy(&path, dir.join(path.file_name().unwrap())).unwrap();
    }
    dir
}

/// The input textures, 64 x 64, each written twice (`x.png` for the extension, `x_std.png` for
/// the StandardMaterial, so each side loads its own image with its own settings):
/// - `normal`: a grid of round bumps, OpenGL-style (green = +v);
/// - `ao`: occlusion 0.15 in the creases between the bumps, 1 on top, red channel;
/// - `albedo`: a checker of two colours.
fn write_textures(dir: &Path) {
    let n = 64usize;
    let mut normal = Vec::with_capacity(n * n * 4);
    let mut ao = Vec::with_capacity(n * n * 4);
    let mut albedo = Vec::with_capacity(n * n * 4);
    let tau = std::f32::consts::TAU;
    for y in 0..n {
        for x in 0..n {
            let (u, v) = ((x as f32 + 0.5) / n as f32, (y as f32 + 0.5) / n as f32);
            // h = sin(4 tau u) sin(4 tau v) / 4; the normal is (-dh/du, dh/dv, 1) scaled: v
            // grows downwards in the image while green is up.
            let k = 0.35;
            let dhdu = k * (4.0 * tau * u).cos() * (4.0 * tau * v).sin();
            let dhdv = k * (4.0 * tau * u).sin() * (4.0 * tau * v).cos();
            let nn = Vec3::new(-dhdu, dhdv, 1.0).normalize();
            let enc = |c: f32| ((c * 0.5 + 0.5) * 255.0).round() as u8;
            normal.extend([enc(nn.x), enc(nn.y), enc(nn.z), 255]);
            let h = (4.0 * tau * u).sin() * (4.0 * tau * v).sin();
            let occ = (0.15 + 0.85 * (0.5 + 0.5 * h)).clamp(0.0, 1.0);
            let o = (occ * 255.0).round() as u8;
            ao.extend([o, o, o, 255]);
            albedo.extend(checker(x, y));
        }
    }
    for (name, data) in [("normal", normal), ("ao", ao), ("albedo", albedo)] {
        save_png(&dir.join(format!("{name}.png")), 64, data.clone());
        save_png(&dir.join(format!("{name}_std.png")), 64, data);
    }
    // The relief, 128 x 128: h = 0.5 + 0.5 sin(4 pi u) sin(4 pi v), 1 = top. `height.png` for
    // shadeloom, `depth_std.png` (255 - h, exactly 1 - h in 8 bits) for Bevy, whose depth map
    // is depth below the surface; `height_std.png` is the control's depth map, not inverted.
    let n = 128usize;
    let (mut height, mut depth) = (Vec::with_capacity(n * n * 4), Vec::with_capacity(n * n * 4));
    for y in 0..n {
        for x in 0..n {
            let (u, v) = ((x as f32 + 0.5) / n as f32, (y as f32 + 0.5) / n as f32);
            let h = 0.5 + 0.5 * (2.0 * tau * u).sin() * (2.0 * tau * v).sin();
            let h = (h * 255.0).round() as u8;
            height.extend([h, h, h, 255]);
            depth.extend([255 - h, 255 - h, 255 - h, 255]);
        }
    }
    save_png(&dir.join("height.png"), 128, height.clone());
    save_png(&dir.join("height_std.png"), 128, height);
    save_png(&dir.join("depth_std.png"), 128, depth);
}

#[derive(Resource, Clone)]
struct Shared {
    cases: Vec<Case>,
    readbacks: Readbacks,
    failed_load: Arc<Mutex<Option<Handle<ShadeloomExtension>>>>,
}

fn setup(
    mut commands: Commands,
    shared: Res<Shared>,
    assets: Res<AssetServer>,
    mut images: ResMut<Assets<Image>>,
    mut meshes: ResMut<Assets<Mesh>>,
    mut materials: ResMut<Assets<StandardMaterial>>,
) {
    let exposure = Exposure::default();
    let sphere = meshes.add(sphere());
    let plane = meshes.add(
        Plane3d::new(Vec3::Y, Vec2::splat(2.0))
            .mesh()
            .build()
            .with_generated_tangents()
            .unwrap(),
    );
    let cube = meshes.add(Cuboid::new(0.8, 0.8, 0.8));
    let cube_material = materials.add(StandardMaterial {
        base_color: Color::srgb(0.8, 0.8, 0.8),
        ..default()
    });
    *shared.failed_load.lock().unwrap() = Some(assets.load("unlit_color.ron"));
    for (i, case) in shared.cases.iter().enumerate() {
        let layer = RenderLayers::layer(i + 1);
        // Every case has its own place as well as its own layer: a point light reaches 20 m.
        let origin = Vec3::new(100.0 * i as f32, 0.0, 0.0);
        let (eye, look_at) = match case.scene {
            Scene::Normal | Scene::Occlusion => (Vec3::new(0.0, 0.0, 3.2), Vec3::ZERO),
            Scene::Shadow => (Vec3::new(0.0, 4.0, 4.0), Vec3::new(0.0, 0.0, 0.3)),
            // About 50 degrees from the normal at the middle: the relief shifts the UV by
            // about one checker square.
            Scene::ParallaxRelief | Scene::ParallaxOcclusion => {
                (Vec3::new(0.0, 1.9, 2.3), Vec3::ZERO)
            }
        };
        spawn_view(
            &mut commands,
            &mut images,
            &shared.readbacks,
            View {
                index: i,
                size: SIZE,
                clear: Color::BLACK,
                projection: PerspectiveProjection {
                    fov: 45f32.to_radians(),
                    aspect_ratio: 1.0,
                    ..default()
                },
                transform: Transform::from_translation(origin + eye)
                    .looking_at(origin + look_at, Vec3::Y),
                exposure,
                layer: layer.clone(),
            },
        );

        // The scene's StandardMaterial, and the feature the extension stands in for.
        let (base, mesh) = match case.scene {
            Scene::Normal => {
                let base = StandardMaterial {
                    base_color: Color::srgb(0.8, 0.75, 0.7),
                    perceptual_roughness: 0.45,
                    ..default()
                };
                let with_map = StandardMaterial {
                    normal_map_texture: Some(load_std(&assets, "normal_std.png", false)),
                    // The control reads the map DirectX-style.
                    flip_normal_map_y: case.look == Look::Control,
                    ..base.clone()
                };
                (
                    if matches!(case.look, Look::Extension(_)) {
                        base
                    } else {
                        with_map
                    },
                    &sphere,
                )
            }
            Scene::Occlusion => {
                let base = StandardMaterial {
                    base_color: Color::srgb(0.8, 0.75, 0.7),
                    perceptual_roughness: 0.6,
                    ..default()
                };
                let with_map = StandardMaterial {
                    occlusion_texture: Some(load_std(&assets, "ao_std.png", false)),
                    ..base.clone()
                };
                (
                    if case.look == Look::Standard {
                        with_map
                    } else {
                        base
                    },
                    &sphere,
                )
            }
            Scene::Shadow => {
                let base = StandardMaterial {
                    base_color: Color::WHITE,
                    perceptual_roughness: 0.8,
                    ..default()
                };
                let with_texture = StandardMaterial {
                    base_color_texture: Some(load_std(&assets, "albedo_std.png", true)),
                    ..base.clone()
                };
                (
                    if matches!(case.look, Look::Extension(_)) {
                        base
                    } else {
                        with_texture
                    },
                    &plane,
                )
            }
            Scene::ParallaxRelief | Scene::ParallaxOcclusion => {
                // Base colour and normal map: both must be read at the shifted UV.
                let base = StandardMaterial {
                    base_color_texture: Some(load_std(&assets, "albedo_std.png", true)),
                    normal_map_texture: Some(load_std(&assets, "normal_std.png", false)),
                    perceptual_roughness: 0.5,
                    ..default()
                };
                let depth = match case.look {
                    Look::Standard => "depth_std.png",
                    // Bevy reads depth: the height map as it is is the wrong convention.
                    Look::Control => "height_std.png",
                    Look::Extension(_) | Look::Unflipped(_) | Look::MeshRole(_) => "",
                };
                let with_depth = StandardMaterial {
                    depth_map: Some(load_std(&assets, depth, false)),
                    parallax_depth_scale: DEPTH_SCALE,
                    max_parallax_layer_count: MAX_LAYERS,
                    parallax_mapping_method: if case.scene == Scene::ParallaxRelief {
                        ParallaxMappingMethod::Relief { max_steps: 8 }
                    } else {
                        ParallaxMappingMethod::Occlusion
                    },
                    ..base.clone()
                };
                (if depth.is_empty() { base } else { with_depth }, &plane)
            }
        };
        let mut entity = commands.spawn((
            Mesh3d(mesh.clone()),
            Transform::from_translation(origin),
            layer.clone(),
        ));
        match case.look {
            Look::Extension(file) | Look::Unflipped(file) | Look::MeshRole(file) => {
                entity.insert(ShadeloomLit {
                    base,
                    extension: assets.load(file),
                })
            }
            _ => entity.insert(MeshMaterial3d(materials.add(base))),
        };
        match case.scene {
            Scene::Normal | Scene::ParallaxRelief | Scene::ParallaxOcclusion => {
                commands.spawn((
                    DirectionalLight {
                        illuminance: 1.0 / exposure.exposure(),
                        shadow_maps_enabled: false,
                        ..default()
                    },
                    Transform::IDENTITY.looking_to(Vec3::new(-0.6, -0.5, -0.8), Vec3::Y),
                    layer.clone(),
                ));
            }
            Scene::Occlusion => {}
            Scene::Shadow => {
                commands.spawn((
                    Mesh3d(cube.clone()),
                    MeshMaterial3d(cube_material.clone()),
                    Transform::from_translation(origin + Vec3::new(0.0, 0.6, 0.0)),
                    layer.clone(),
                ));
                commands.spawn((
                    PointLight {
                        intensity: 60_000.0,
                        range: 20.0,
                        shadow_maps_enabled: case.look != Look::Control,
                        ..default()
                    },
                    Transform::from_translation(origin + Vec3::new(0.7, 2.6, -0.4)),
                    layer.clone(),
                ));
            }
        }
    }
}

/// Per scene: the tolerance (per channel, out of 255) and how many pixels may exceed it.
/// Measured on lavapipe (2026-12-24, crate README): in every scene the extension's picture is
/// within 1/255 of the StandardMaterial's everywhere (worst 1/255, mean 0.000 to 0.004/255),
/// so each tolerance is that measured worst with no pixel allowed over it; the controls
/// differ in hundreds to thousands of pixels by 29 to 69/255.
fn tolerance(scene: Scene) -> (u8, usize) {
    match scene {
        // shadeloom normalizes the interpolated normal and tangent before building the frame
        // (perturb_normal.rs), Bevy's MikkTSpace path uses them as interpolated: measured worst
        // 1/255 on this 48 x 24 sphere.
        Scene::Normal => (1, 0),
        // The same texel read the same way, multiplied into the same term: measured worst 1/255.
        Scene::Occlusion => (1, 0),
        // The same shader but the base colour source: measured worst 1/255.
        Scene::Shadow => (1, 0),
        // Two implementations of the same march, not one: Bevy's layer count is fractional,
        // mix(32, 1, |Vt.z|), and its loop runs while `i <= i32(layer_count)`; shadeloom's
        // occlusion rounds mix(max_layers, min_layers, V.z) and its relief marches 32 layers
        // at every angle; Bevy's binary search ends on its last step where shadeloom's takes
        // the middle of its last interval. Measured (lavapipe, 64 x 64, 3456 pixels drawn):
        // relief worst 4/255 (3 pixels over 1/255, mean 0.012/255), occlusion worst 4/255 (15
        // over 1/255, mean 0.035/255); the controls differ by up to 96/255 in 2855 pixels.
        Scene::ParallaxRelief | Scene::ParallaxOcclusion => (4, 0),
    }
}

#[test]
fn extension_matches_bevys_own_normal_map_occlusion_and_shadows() {
    let dir = asset_dir();
    write_textures(&dir);
    let cases = cases();
    let shared = Shared {
        readbacks: Readbacks::new(cases.len()),
        cases: cases.clone(),
        failed_load: Arc::new(Mutex::new(None)),
    };
    let readbacks = shared.readbacks.clone();
    let failed_load = shared.failed_load.clone();
    let mut app = harness::headless_app(&dir, false);
    app.insert_resource(GlobalAmbientLight {
        color: Color::WHITE,
        // Lights the occlusion scene alone (and the others a little, on both sides alike).
        brightness: 0.5 / Exposure::default().exposure(),
        ..default()
    })
    .insert_resource(PointLightShadowMap { size: 256 })
    .insert_resource(shared)
    .add_systems(Startup, setup);
    harness::start(&mut app);
    harness::run_until(&mut app, MAX_FRAMES, || {
        readbacks.lock().iter().all(|frames| settled(frames, CLEAR))
    });

    let mut failures = Vec::new();

    // An output Bevy's PbrInput has no field for: the load fails, naming the node.
    let handle = failed_load.lock().unwrap().clone().unwrap();
    match app.world().resource::<AssetServer>().load_state(&handle) {
        LoadState::Failed(e) => {
            let message = e.to_string();
            println!("unlit_color.ron: {message}");
            if !(message.contains("node `base`") && message.contains("no slot")) {
                failures.push(format!(
                    "unlit_color.ron failed without naming its node: {message}"
                ));
            }
        }
        other => failures.push(format!("unlit_color.ron loaded as an extension: {other:?}")),
    }

    let last = readbacks.last();
    let out = dir.join("out");
    std::fs::create_dir_all(&out).unwrap();
    let image = |case: &Case| {
        let i = cases
            .iter()
            .position(|c| c.scene == case.scene && c.look == case.look)
            .unwrap();
        let pixels = unpadded(
            last[i]
                .as_ref()
                .unwrap_or_else(|| panic!("{}: never read back", case.label())),
            SIZE,
        );
        save_png(
            &out.join(format!(
                "{}.png",
                format!("{:?}_{:?}", case.scene, case.look).replace(['(', ')', '"', '.'], "_")
            )),
            SIZE,
            pixels.clone(),
        );
        pixels
    };
    let mut compared = 0;
    for scene in SCENES {
        let of = |look: fn(&Look) -> bool| cases.iter().find(|c| c.scene == scene && look(&c.look));
        let extension = image(of(|l| matches!(l, Look::Extension(_))).unwrap());
        let standard = image(of(|l| *l == Look::Standard).unwrap());
        let (tol, allowed) = tolerance(scene);
        let same = compare(&extension, &standard, tol);
        // How many pixels differ at all (for the README).
        let differ = compare(&extension, &standard, 0).over;
        println!(
            "{scene:?}: extension vs StandardMaterial: {} pixels both drawn, {differ} differ, {} \
             over {tol}/255, worst {}/255, mean {:.3}/255",
            same.drawn, same.over, same.worst, same.mean
        );
        // Every control must fail by more than a few rounding pixels.
        let controls = [
            of(|l| *l == Look::Control),
            of(|l| matches!(l, Look::Unflipped(_))),
        ];
        for control in controls.into_iter().flatten() {
            let broken = compare(&image(control), &standard, tol);
            println!(
                "  control {:?} vs StandardMaterial: {} over {tol}/255, worst {}/255, mean \
                 {:.3}/255",
                control.look, broken.over, broken.worst, broken.mean
            );
            if broken.over < 50 {
                failures.push(format!(
                    "{}: the control differs in only {} pixels; the comparison cannot see it",
                    control.label(),
                    broken.over
                ));
            }
        }
        // A `@mesh.*` role left unbound is never drawn: the drawn-pixel check fails.
        for role in cases.iter().filter(|c| c.scene == scene) {
            let Look::MeshRole(file) = role.look else {
                continue;
            };
            let r = compare(&image(role), &standard, tol);
            println!(
                "  {file} (@mesh role) vs StandardMaterial: {} pixels both drawn, {} over \
                 {tol}/255, worst {}/255, mean {:.3}/255",
                r.drawn, r.over, r.worst, r.mean
            );
            if r.drawn < MIN_DRAWN || r.over > allowed {
                failures.push(format!(
                    "{}: {} pixels drawn, {} over {tol}/255",
                    role.label(),
                    r.drawn,
                    r.over
                ));
            }
        }
        if same.drawn < MIN_DRAWN {
            failures.push(format!(
                "{scene:?}: only {} pixels drawn on both sides",
                same.drawn
            ));
            continue;
        }
        if same.over > allowed {
            failures.push(format!(
                "{scene:?}: {} pixels over {tol}/255 (worst {}/255)",
                same.over, same.worst
            ));
        }
        compared += 1;
    }
    // The shadow is there: the shadowed picture is darker than the control without shadows.
    let luminance = |p: &[u8]| {
        p.chunks(4)
            .map(|c| u64::from(c[0]) + u64::from(c[1]) + u64::from(c[2]))
            .sum::<u64>()
    };
    let shadowed = image(&Case {
        scene: Scene::Shadow,
        look: Look::Standard,
    });
    let unshadowed = image(&Case {
        scene: Scene::Shadow,
        look: Look::Control,
    });
    let darker = shadowed
        .chunks(4)
        .zip(unshadowed.chunks(4))
        .filter(|(a, b)| {
            u32::from(a[0]) + u32::from(a[1]) + u32::from(a[2]) + 30
                < u32::from(b[0]) + u32::from(b[1]) + u32::from(b[2])
        })
        .count();
    println!(
        "Shadow: {darker} pixels darker by more than 30/765 with shadows on (sum {} vs {})",
        luminance(&shadowed),
        luminance(&unshadowed)
    );
    if darker < 100 {
        failures.push(format!("Shadow: only {darker} pixels in shadow"));
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
    assert_eq!(compared, SCENES.len(), "every scene compared");
    std::mem::forget(app);
}
