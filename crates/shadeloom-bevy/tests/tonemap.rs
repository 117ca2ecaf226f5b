//! Bevy's tone mapping on both kinds of shadeloom material (issue 23 item 2): a headless Bevy
//! 0.20 app draws each material beside the StandardMaterial that should look the same, under
//! the camera's tone mapping, and compares.
//!
//! A camera without `Hdr` tone-maps (and dithers) in the material's own fragment
//! (`TONEMAP_IN_SHADER`, bevy_pbr's `main_pass_post_lighting_processing`); an `Hdr` camera in
//! a pass of its own. So:
//! - the standalone-lit `ShadeloomMaterial` (tests/lit/hdr_color.ron: 3 x an sRGB checker)
//!   against an unlit StandardMaterial of the same colour, under the camera's default
//!   (`Tonemapping::TonyMcMapface` with `DebandDither::Enabled`), `ReinhardLuminance` with
//!   dither, `AcesFitted` on an `Hdr` camera, and `Tonemapping::None`;
//! - the engine-lit extension (albedo.ron, base colour only) against a StandardMaterial with
//!   the same `base_color_texture`, lit by a directional light, under `ReinhardLuminance`.
//!
//! Control (must fail): the standalone material under `Tonemapping::None` against the
//! StandardMaterial under Reinhard, which is what the material drew before the `bevy` host
//! called Bevy's `tone_mapping` (the shader writes linear colour, and nothing tone-maps it on
//! a camera without `Hdr`).
//!
//! This crate builds Bevy without `tonemapping_luts` (README, Building): TonyMcMapface, the
//! camera's default, then reads Bevy's placeholder LUT (Bevy logs an error) and paints every
//! drawn pixel magenta on both sides, so the default case shows only that the material goes
//! through Bevy's tone mapping; ReinhardLuminance and AcesFitted need no LUT and carry the
//! check.
//!
//! Run with `render-check.sh` (or `cargo +nightly test --ignore-rust-version --test
//! tonemap`); the pictures go to target/tmp/bevy-tonemap-check/out.

use bevy::camera::Exposure;
use bevy::camera::Hdr;
use bevy::prelude::*;
use bevy::render::view::{DebandDither, Tonemapping};
use shadeloom_bevy::{ShadeloomLit, ShadeloomMaterial};
use std::path::{Path, PathBuf};

#[path = "common/compare.rs"]
mod compare;
#[path = "common/harness.rs"]
mod harness;
use compare::{CLEAR, checker, compare, load_std, sphere};
use harness::{Readbacks, save_png, settled, unpadded};

const SIZE: u32 = 64;
const MAX_FRAMES: usize = 2000;
/// A comparison counts only with this many drawn pixels (of 4096) on both sides.
const MIN_DRAWN: usize = 800;
/// Per channel, out of 255: room for rounding only.
const TOLERANCE: u8 = 1;

#[derive(Clone, Copy, Debug, PartialEq)]
enum Look {
    /// tests/lit/hdr_color.ron as a `ShadeloomMaterial`.
    Standalone,
    /// An unlit StandardMaterial: base colour linear (3, 3, 3) x the checker.
    StandardUnlit,
    /// tests/lit/albedo.ron as the extension of a lit StandardMaterial.
    Extension,
    /// A lit StandardMaterial with the checker as its base colour texture.
    StandardLit,
}

#[derive(Clone, Copy, Debug)]
struct Case {
    look: Look,
    tonemapping: Tonemapping,
    /// Bevy's default `DebandDither::Enabled` (the harness turns it off).
    dither: bool,
    hdr: bool,
}

fn case(look: Look, tonemapping: Tonemapping, dither: bool, hdr: bool) -> Case {
    Case {
        look,
        tonemapping,
        dither,
        hdr,
    }
}

/// The pictures; `PAIRS` and `CONTROL` index them.
fn cases() -> Vec<Case> {
    use Look::*;
    let default = Tonemapping::default();
    vec![
        case(Standalone, default, true, false),
        case(StandardUnlit, default, true, false),
        case(Standalone, Tonemapping::ReinhardLuminance, true, false),
        case(StandardUnlit, Tonemapping::ReinhardLuminance, true, false),
        case(Standalone, Tonemapping::AcesFitted, false, true),
        case(StandardUnlit, Tonemapping::AcesFitted, false, true),
        case(Extension, Tonemapping::ReinhardLuminance, true, false),
        case(StandardLit, Tonemapping::ReinhardLuminance, true, false),
        // The control: the standalone material with no tone mapping.
        case(Standalone, Tonemapping::None, true, false),
        case(StandardUnlit, Tonemapping::None, true, false),
    ]
}

/// (shadeloom, Bevy's own) pictures that must agree: the default, Reinhard (with dither),
/// ACES on an `Hdr` camera, the extension under Reinhard, and both with no tone mapping.
const PAIRS: [(usize, usize); 5] = [(0, 1), (2, 3), (4, 5), (6, 7), (8, 9)];
/// (control, Bevy's own) that must differ: no tone mapping against Reinhard's.
const CONTROL: (usize, usize) = (8, 3);
/// Pixels a pair may have over [`TOLERANCE`]. Measured (lavapipe, 2026-12-24): 0 under the
/// default and ACES; 6 or 7 under Reinhard (standalone and extension) and with no tone mapping
/// at all, on one checker corner at the picture's middle, worst 59 to 104/255: there the two
/// sides read the checker's other colour. So it is where the texture is sampled (shadeloom's
/// `textureSample` against the StandardMaterial's `textureSampleBias`, on a corner where four
/// texels meet), not the tone mapping, which maps each pixel alone; not explained further.
const ALLOWED: usize = 8;

fn asset_dir() -> PathBuf {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let dir = root.join("target/tmp/bevy-tonemap-check");
    std::fs::create_dir_all(&dir).unwrap();
    for file in ["hdr_color.ron", "albedo.ron"] {
        let from = Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("tests/lit")
            .join(file);
        std::fs::copy(&from, dir.join(file)).unwrap();
    }
    // A checker of two colours, the same bytes for both sides.
    let albedo: Vec<u8> = (0..64 * 64).flat_map(|i| checker(i % 64, i / 64)).collect();
    save_png(&dir.join("albedo.png"), 64, albedo.clone());
    save_png(&dir.join("albedo_std.png"), 64, albedo);
    dir
}

#[derive(Resource, Clone)]
struct Shared {
    cases: Vec<Case>,
    readbacks: Readbacks,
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
    // The sampler shadeloom's loader gives `albedo.png` (`address: "repeat"`, linear): the
    // sphere's seam reads across u = 0 / 1.
    let checker = load_std(&assets, "albedo_std.png", true);
    for (i, case) in shared.cases.iter().enumerate() {
        let (camera, layer, origin) = harness::sphere_view(
            &mut commands,
            &mut images,
            &shared.readbacks,
            i,
            SIZE,
            exposure,
        );
        let mut camera = commands.entity(camera);
        camera.insert(case.tonemapping);
        if case.dither {
            camera.insert(DebandDither::Enabled);
        }
        if case.hdr {
            camera.insert(Hdr);
        }
        let mut mesh = commands.spawn((
            Mesh3d(sphere.clone()),
            Transform::from_translation(origin),
            layer.clone(),
        ));
        let lit = StandardMaterial {
            base_color_texture: Some(checker.clone()),
            perceptual_roughness: 0.6,
            ..default()
        };
        match case.look {
            Look::Standalone => {
                mesh.insert(MeshMaterial3d::<ShadeloomMaterial>(
                    assets.load("hdr_color.ron"),
                ));
            }
            Look::StandardUnlit => {
                mesh.insert(MeshMaterial3d(materials.add(StandardMaterial {
                    base_color: Color::linear_rgb(3.0, 3.0, 3.0),
                    base_color_texture: Some(checker.clone()),
                    unlit: true,
                    ..default()
                })));
            }
            Look::Extension => {
                mesh.insert(ShadeloomLit {
                    base: StandardMaterial {
                        base_color_texture: None,
                        ..lit
                    },
                    extension: assets.load("albedo.ron"),
                });
            }
            Look::StandardLit => {
                mesh.insert(MeshMaterial3d(materials.add(lit)));
            }
        }
        if matches!(case.look, Look::Extension | Look::StandardLit) {
            // Bright enough that the tone mapping compresses the highlights.
            commands.spawn((
                DirectionalLight {
                    illuminance: 3.0 / exposure.exposure(),
                    shadow_maps_enabled: false,
                    ..default()
                },
                Transform::IDENTITY.looking_to(Vec3::new(-0.6, -0.5, -0.8), Vec3::Y),
                layer,
            ));
        }
    }
}

#[test]
fn materials_take_the_cameras_tone_mapping() {
    let dir = asset_dir();
    let cases = cases();
    let shared = Shared {
        readbacks: Readbacks::new(cases.len()),
        cases: cases.clone(),
    };
    let readbacks = shared.readbacks.clone();
    let mut app = harness::headless_app(&dir, false);
    // The StandardMaterial side's checker has one level (Bevy's loader): the standalone
    // material's must too, or the two sample different levels (tests/mips.rs checks the
    // plugin's chains).
    app.insert_resource(shadeloom_bevy::MipFileTextures(false))
        .insert_resource(shared)
        .add_systems(Startup, setup);
    harness::start(&mut app);
    harness::run_until(&mut app, MAX_FRAMES, || {
        readbacks.lock().iter().all(|frames| settled(frames, CLEAR))
    });
    let out = dir.join("out");
    std::fs::create_dir_all(&out).unwrap();
    let pictures: Vec<Vec<u8>> = readbacks
        .last()
        .into_iter()
        .enumerate()
        .map(|(i, data)| {
            let c = &cases[i];
            let data = data.unwrap_or_else(|| panic!("{c:?}: never read back"));
            let pixels = unpadded(&data, SIZE);
            let name = format!("{i}_{:?}_{:?}_hdr{}.png", c.look, c.tonemapping, c.hdr);
            save_png(&out.join(name), SIZE, pixels.clone());
            pixels
        })
        .collect();

    let mut failures = Vec::new();
    for (a, b) in PAIRS {
        let same = compare(&pictures[a], &pictures[b], TOLERANCE);
        let differ = compare(&pictures[a], &pictures[b], 0).over;
        let (ca, cb) = (&cases[a], &cases[b]);
        println!(
            "{:?} vs {:?} under {:?} (hdr {}, dither {}): {} pixels both drawn, {differ} differ, \
             {} over {TOLERANCE}/255, worst {}/255, mean {:.3}/255",
            ca.look,
            cb.look,
            ca.tonemapping,
            ca.hdr,
            ca.dither,
            same.drawn,
            same.over,
            same.worst,
            same.mean
        );
        if same.drawn < MIN_DRAWN {
            failures.push(format!("{ca:?}: only {} pixels drawn", same.drawn));
        } else if same.over > ALLOWED {
            failures.push(format!(
                "{ca:?} vs {cb:?}: {} pixels over {TOLERANCE}/255 (worst {}/255)",
                same.over, same.worst
            ));
        }
    }
    let (a, b) = CONTROL;
    let broken = compare(&pictures[a], &pictures[b], TOLERANCE);
    println!(
        "control: the standalone material without tone mapping vs the StandardMaterial under \
         Reinhard: {} \
         over {TOLERANCE}/255, worst {}/255, mean {:.3}/255",
        broken.over, broken.worst, broken.mean
    );
    if broken.over < 50 {
        failures.push(format!(
            "the control differs in only {} pixels: the comparison cannot see the tone mapping",
            broken.over
        ));
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
    std::mem::forget(app);
}
