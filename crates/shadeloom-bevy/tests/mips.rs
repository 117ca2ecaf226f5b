//! Mips for file textures (issue 23 item 2): a `.ron` material samples `stripes.png` with
//! implicit derivatives (the reflection's sampling: `needs_mips`); once Bevy's image loader has
//! loaded it (one level: Bevy makes no mip chain), the plugin must replace the image by its full
//! chain, averaged in linear light.
//!
//! The texture is 16 x 16 one-texel columns, sRGB 0 and 255 alternating, so level 1 must be
//! linear 0.5 everywhere, which the test encodes to sRGB itself (188), and the chain must have
//! 5 levels (16 .. 1). A chain averaged in sRGB bytes would give 128 (the check tells them
//! apart); without the plugin's system the image keeps one level and the test fails (the
//! control, run by hand: removing `mips::mip_file_textures` from the plugin).
//!
//! Needs a Vulkan adapter, as the other headless checks (render-check.sh runs it).

use bevy::asset::LoadState;
use bevy::prelude::*;
use shadeloom_bevy::ShadeloomMaterial;
use std::path::{Path, PathBuf};

// The headless app and the PNG writer; the cameras are for the picture checks.
#[allow(dead_code)]
#[path = "common/harness.rs"]
mod harness;

const SIZE: usize = 16;

fn asset_dir() -> PathBuf {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../target/tmp/bevy-mips-check");
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::copy(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/mips/stripes.ron"),
        dir.join("stripes.ron"),
    )
    .unwrap();
    let texels: Vec<u8> = (0..SIZE * SIZE)
        .flat_map(|i| {
            let v = if i.is_multiple_of(2) { 0 } else { 255 };
            [v, v, v, 255]
        })
        .collect();
    harness::save_png(&dir.join("stripes.png"), SIZE as u32, texels);
    dir
}

/// Linear to 8-bit sRGB (the sRGB transfer function, rounded).
fn srgb8(linear: f32) -> u8 {
    let s = if linear <= 0.003_130_8 {
        12.92 * linear
    } else {
        1.055 * linear.powf(1.0 / 2.4) - 0.055
    };
    (s * 255.0).round() as u8
}

#[derive(Resource)]
struct Loaded(Handle<ShadeloomMaterial>);

#[test]
fn file_textures_that_need_mips_get_their_chain() {
    let dir = asset_dir();
    let mut app = harness::headless_app(&dir, false);
    app.add_systems(
        Startup,
        |mut commands: Commands, assets: Res<AssetServer>| {
            commands.insert_resource(Loaded(assets.load("stripes.ron")));
        },
    );
    harness::start(&mut app);
    let mut image = None;
    for _ in 0..300 {
        app.update();
        let world = app.world();
        let handle = &world.resource::<Loaded>().0;
        if let LoadState::Failed(e) = world.resource::<AssetServer>().load_state(handle) {
            panic!("stripes.ron: {e}");
        }
        let Some(material) = world.resource::<Assets<ShadeloomMaterial>>().get(handle) else {
            continue;
        };
        let sampling = material
            .reflection
            .sampling
            .iter()
            .find(|s| s.texture == material.textures[0].0)
            .expect("the texture's sampling");
        assert!(sampling.needs_mips, "implicit lookups need mips");
        let texture = material.textures[0].1.clone().expect("a file texture");
        if let Some(i) = world.resource::<Assets<Image>>().get(&texture)
            && i.texture_descriptor.mip_level_count > 1
        {
            image = Some(i.clone());
            break;
        }
    }
    let image = image.expect("stripes.png never got a mip chain (Bevy's loader makes none)");
    assert_eq!(image.texture_descriptor.mip_level_count, 5, "16 .. 1");
    let data = image.data.as_ref().expect("CPU data kept");
    assert_eq!(
        data.len(),
        4 * (256 + 64 + 16 + 4 + 1),
        "five levels of RGBA8"
    );
    // Level 0 unchanged, level 1 the linear mean of a black and a white column.
    assert_eq!(&data[..8], &[0, 0, 0, 255, 255, 255, 255, 255]);
    let want = srgb8(0.5);
    let level1 = &data[4 * 256..4 * (256 + 64)];
    for px in level1.chunks(4) {
        for &c in &px[..3] {
            assert!(c.abs_diff(want) <= 1, "level 1 texel {px:?}, want {want}");
        }
    }
    println!(
        "stripes.png: 5 levels, level 1 = {:?} (want {want})",
        &level1[..4]
    );
    std::mem::forget(app);
}
