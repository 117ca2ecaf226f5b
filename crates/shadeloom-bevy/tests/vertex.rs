//! The standalone material's own vertex stage (issue 23 item 2): the per-vertex occlusion
//! reaches the material through the plugin's `ATTRIBUTE_OCCLUSION` when the file is loaded
//! with `ShadeloomSettings { occlusion_attribute: true }`.
//!
//! The material's colour is the occlusion (`tests/vertex/occlusion.ron`: `ao-modulate`, vertex
//! source, over a white ambient). A quad facing the camera, twice as wide as the view, carries
//! occlusion 0.2 at its left edge and 1.0 at its right, so at column `x` of a `SIZE`-wide
//! picture the interpolated value is `0.2 + 0.8 (ndc / 4 + 1/2)` with `ndc = (x + 1/2) / SIZE *
//! 2 - 1` (constant depth: perspective-correct interpolation is linear on screen). The test
//! computes that and its sRGB encoding itself; every pixel must be within [`TOLERANCE`].
//!
//! Controls, which must fail that check:
//! - the same file loaded without the setting: `ao-modulate` specializes without the
//!   occlusion (the mesh has none as far as the material knows) and the quad is white;
//! - the setting on, a quad without the attribute: Bevy cannot lay out its vertex buffer for
//!   the material's vertex stage and never draws it (the picture stays the clear colour).
//!
//! Needs a Vulkan adapter, as the other headless checks (render-check.sh runs it).

use bevy::asset::RenderAssetUsages;
use bevy::camera::Exposure;
use bevy::mesh::{Indices, PrimitiveTopology};
use bevy::prelude::*;
use shadeloom_bevy::{ATTRIBUTE_OCCLUSION, ShadeloomMaterial, ShadeloomSettings};
use std::path::{Path, PathBuf};

// The headless app and the pictures; the PNG writer is for the other checks.
#[allow(dead_code)]
#[path = "common/harness.rs"]
mod harness;
use harness::{Readbacks, settled, unpadded};

const SIZE: u32 = 32;
const TOLERANCE: u8 = 2;
const MAX_FRAMES: usize = 600;
/// The occlusion at the quad's left and right edges.
const LEFT: f32 = 0.2;
const RIGHT: f32 = 1.0;

fn asset_dir() -> PathBuf {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../target/tmp/bevy-vertex-check");
    std::fs::create_dir_all(&dir).unwrap();
    let source = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/vertex/occlusion.ron");
    // Two files: the asset server keeps one asset per path, whatever the settings.
    for name in ["occlusion.ron", "occlusion_plain.ron"] {
        std::fs::copy(&source, dir.join(name)).unwrap();
    }
    dir
}

/// Linear to 8-bit sRGB (bevy_color's transfer function, rounded).
fn srgb8(linear: f32) -> u8 {
    Srgba::from(LinearRgba::gray(linear)).to_u8_array()[0]
}

/// A quad in the XY plane facing +Z, `2 half` wide and high, with normals and, when
/// `occlusion`, the occlusion attribute from `LEFT` (x = -half) to `RIGHT` (x = +half).
fn quad(half: f32, occlusion: bool) -> Mesh {
    let positions = vec![
        [-half, -half, 0.0],
        [half, -half, 0.0],
        [half, half, 0.0],
        [-half, half, 0.0],
    ];
    let values: Vec<f32> = positions
        .iter()
        .map(|p| LEFT + (RIGHT - LEFT) * (p[0] / (2.0 * half) + 0.5))
        .collect();
    let mut mesh = Mesh::new(
        PrimitiveTopology::TriangleList,
        RenderAssetUsages::default(),
    )
    .with_inserted_attribute(Mesh::ATTRIBUTE_POSITION, positions)
    .with_inserted_attribute(Mesh::ATTRIBUTE_NORMAL, vec![[0.0, 0.0, 1.0]; 4])
    .with_inserted_indices(Indices::U32(vec![0, 1, 2, 0, 2, 3]));
    if occlusion {
        mesh.insert_attribute(ATTRIBUTE_OCCLUSION, values);
    }
    mesh
}

/// The picture the occlusion check expects: the interpolated occlusion, encoded to sRGB.
fn expected() -> Vec<u8> {
    let mut out = Vec::with_capacity((SIZE * SIZE * 4) as usize);
    for _y in 0..SIZE {
        for x in 0..SIZE {
            let ndc = (x as f32 + 0.5) / SIZE as f32 * 2.0 - 1.0;
            // The view spans half the quad's width: ndc -1..1 is x = -half/2..half/2.
            let o = LEFT + (RIGHT - LEFT) * (ndc / 4.0 + 0.5);
            let c = srgb8(o);
            out.extend([c, c, c, 255]);
        }
    }
    out
}

/// Pixels over the tolerance and the worst channel difference.
fn difference(a: &[u8], b: &[u8]) -> (usize, u8) {
    let mut over = 0;
    let mut worst = 0;
    for (p, q) in a.chunks(4).zip(b.chunks(4)) {
        let d = (0..3).map(|c| p[c].abs_diff(q[c])).max().unwrap_or(0);
        worst = worst.max(d);
        over += usize::from(d > TOLERANCE);
    }
    (over, worst)
}

#[test]
fn the_occlusion_attribute_reaches_the_material() {
    let dir = asset_dir();
    let mut app = harness::headless_app(&dir, false);
    let readbacks = Readbacks::new(3);
    let shared = readbacks.clone();
    app.add_systems(
        Startup,
        move |mut commands: Commands,
              assets: Res<AssetServer>,
              mut meshes: ResMut<Assets<Mesh>>,
              mut images: ResMut<Assets<Image>>| {
            let with: Handle<ShadeloomMaterial> = assets
                .load_builder()
                .with_settings(|s: &mut ShadeloomSettings| s.occlusion_attribute = true)
                .load("occlusion.ron");
            let plain: Handle<ShadeloomMaterial> = assets.load("occlusion_plain.ron");
            // The view's half-extent at the quad (3.2 m away, 45 degrees); the quad twice it.
            let half = 2.0 * 3.2 * 22.5f32.to_radians().tan();
            let cases = [(with.clone(), true), (plain, true), (with, false)];
            for (index, (material, occlusion)) in cases.into_iter().enumerate() {
                let (_, layer, origin) = harness::sphere_view(
                    &mut commands,
                    &mut images,
                    &shared,
                    index,
                    SIZE,
                    Exposure::default(),
                );
                commands.spawn((
                    Mesh3d(meshes.add(quad(half, occlusion))),
                    MeshMaterial3d(material),
                    Transform::from_translation(origin),
                    layer,
                ));
            }
        },
    );
    harness::start(&mut app);
    let clear = [0, 0, 0, 255];
    harness::run_until(&mut app, MAX_FRAMES, || {
        let all = readbacks.lock();
        settled(&all[0], clear) && settled(&all[1], clear)
    });
    // The quad without the attribute had as many frames to appear.
    let last = readbacks.last();
    let picture = |k: usize| {
        unpadded(
            last[k]
                .as_deref()
                .unwrap_or_else(|| panic!("picture {k} never read back")),
            SIZE,
        )
    };
    let want = expected();
    let (over, worst) = difference(&picture(0), &want);
    println!("occlusion attribute: {over} pixels over {TOLERANCE}/255, worst {worst}/255");
    let (plain_over, plain_worst) = difference(&picture(1), &want);
    println!("control, loaded without the setting: {plain_over} over, worst {plain_worst}/255");
    let missing = picture(2);
    let drawn = missing.chunks(4).filter(|p| *p != clear).count();
    println!("control, a mesh without the attribute: {drawn} pixels drawn");
    assert_eq!(over, 0, "the interpolated occlusion: worst {worst}/255");
    assert!(
        plain_over > 0,
        "the control without the setting must fail the check"
    );
    assert_eq!(drawn, 0, "a mesh without the attribute must not be drawn");
    std::mem::forget(app);
}
