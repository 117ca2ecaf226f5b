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
//! The same over a 16-bit PNG (`stripes16.ron`: columns 0 and 65535; Bevy loads it as
//! `Rgba16Unorm`, linear): the chain must stay `Rgba16Unorm` with 5 levels, level 0 byte for
//! byte, level 1 the mean 32768 (65535 / 2, rounded). Its control is the plugin before this
//! format was handled: one level, "never got a mip chain".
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
    for name in ["stripes.ron", "stripes16.ron"] {
        std::fs::copy(
            Path::new(env!("CARGO_MANIFEST_DIR"))
                .join("tests/mips")
                .join(name),
            dir.join(name),
        )
        .unwrap();
    }
    write_png16(&dir.join("stripes16.png"));
    let texels: Vec<u8> = (0..SIZE * SIZE)
        .flat_map(|i| {
            let v = if i.is_multiple_of(2) { 0 } else { 255 };
            [v, v, v, 255]
        })
        .collect();
    harness::save_png(&dir.join("stripes.png"), SIZE as u32, texels);
    dir
}

/// The 16-bit stripes: RGBA16, columns 0 and 65535 alternating, opaque.
fn write_png16(path: &Path) {
    let file = std::io::BufWriter::new(std::fs::File::create(path).unwrap());
    let mut encoder = png::Encoder::new(file, SIZE as u32, SIZE as u32);
    encoder.set_color(png::ColorType::Rgba);
    encoder.set_depth(png::BitDepth::Sixteen);
    let texels: Vec<u8> = (0..SIZE * SIZE)
        .flat_map(|i| {
            let v: u16 = if i.is_multiple_of(2) { 0 } else { 65535 };
            // PNG samples are big-endian.
            [v, v, v, 65535].into_iter().flat_map(u16::to_be_bytes)
        })
        .collect();
    let mut writer = encoder.write_header().unwrap();
    writer.write_image_data(&texels).unwrap();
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
struct Loaded(Vec<Handle<ShadeloomMaterial>>);

const FILES: [&str; 2] = ["stripes.ron", "stripes16.ron"];

/// The file texture of each of [`FILES`] once the plugin has given it a mip chain (one app:
/// the tests of a binary run in parallel, and one process holds one headless renderer here).
fn mipped() -> Vec<Image> {
    let dir = asset_dir();
    let mut app = harness::headless_app(&dir, false);
    app.add_systems(
        Startup,
        |mut commands: Commands, assets: Res<AssetServer>| {
            commands.insert_resource(Loaded(FILES.iter().map(|f| assets.load(*f)).collect()));
        },
    );
    harness::start(&mut app);
    let mut images: Vec<Option<Image>> = vec![None; FILES.len()];
    for _ in 0..300 {
        app.update();
        let world = app.world();
        for (k, handle) in world.resource::<Loaded>().0.iter().enumerate() {
            if let LoadState::Failed(e) = world.resource::<AssetServer>().load_state(handle) {
                panic!("{}: {e}", FILES[k]);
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
                images[k] = Some(i.clone());
            }
        }
        if images.iter().all(Option::is_some) {
            break;
        }
    }
    std::mem::forget(app);
    images
        .into_iter()
        .zip(FILES)
        .map(|(i, f)| {
            i.unwrap_or_else(|| panic!("{f}: never got a mip chain (Bevy's loader makes none)"))
        })
        .collect()
}

#[test]
fn file_textures_that_need_mips_get_their_chain() {
    let images = mipped();
    check_8bit(&images[0]);
    check_16bit(&images[1]);
}

fn check_8bit(image: &Image) {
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
}

fn check_16bit(image: &Image) {
    assert_eq!(
        image.texture_descriptor.format,
        bevy::render::render_resource::TextureFormat::Rgba16Unorm,
        "the file's own format"
    );
    assert_eq!(image.texture_descriptor.mip_level_count, 5, "16 .. 1");
    let data = image.data.as_ref().expect("CPU data kept");
    assert_eq!(
        data.len(),
        8 * (256 + 64 + 16 + 4 + 1),
        "five levels of RGBA16"
    );
    let texel = |level_start: usize, k: usize| -> [u16; 4] {
        let at = 8 * (level_start + k);
        std::array::from_fn(|c| u16::from_le_bytes([data[at + 2 * c], data[at + 2 * c + 1]]))
    };
    assert_eq!(
        [texel(0, 0), texel(0, 1)],
        [[0, 0, 0, 65535], [65535; 4]],
        "level 0"
    );
    for k in 0..64 {
        let px = texel(256, k);
        for c in &px[..3] {
            assert!(c.abs_diff(32768) <= 1, "level 1 texel {px:?}, want 32768");
        }
        assert_eq!(px[3], 65535, "opaque");
    }
    println!("stripes16.png: 5 levels, level 1 = {:?}", texel(256, 0));
}
