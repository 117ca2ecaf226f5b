//! What tests/lit.rs and tests/tonemap.rs share: the picture comparison (how many pixels differ
//! by more than a tolerance, the worst and mean difference, and how many pixels are drawn on
//! both sides: a comparison of two empty pictures proves nothing), the StandardMaterial side's
//! textures and sampler, the checker, the sphere.

use bevy::image::{
    ImageAddressMode, ImageFilterMode, ImageLoaderSettings, ImageSampler, ImageSamplerDescriptor,
};
use bevy::prelude::*;

/// The sampler shadeloom's loader gives a `repeat` texture
/// (`shadeloom_bevy::sampler_descriptor`): the StandardMaterial's copy gets the same.
pub fn repeat_linear() -> ImageSamplerDescriptor {
    ImageSamplerDescriptor {
        address_mode_u: ImageAddressMode::Repeat,
        address_mode_v: ImageAddressMode::Repeat,
        address_mode_w: ImageAddressMode::Repeat,
        mag_filter: ImageFilterMode::Linear,
        min_filter: ImageFilterMode::Linear,
        mipmap_filter: ImageFilterMode::Linear,
        ..default()
    }
}

/// A texture for the StandardMaterial side, with [`repeat_linear`].
pub fn load_std(assets: &AssetServer, file: &'static str, srgb: bool) -> Handle<Image> {
    assets
        .load_builder()
        .with_settings(move |s: &mut ImageLoaderSettings| {
            s.is_srgb = srgb;
            s.sampler = ImageSampler::Descriptor(repeat_linear());
        })
        .load(file)
}

/// Texel (x, y) of the 64 x 64 checker of two colours, 8 texels a square.
pub fn checker(x: usize, y: usize) -> [u8; 4] {
    if ((x / 8) + (y / 8)).is_multiple_of(2) {
        [230, 200, 150, 255]
    } else {
        [90, 140, 200, 255]
    }
}

/// A UV sphere of radius 1, 48 x 24, with generated tangents.
pub fn sphere() -> Mesh {
    Sphere::new(1.0)
        .mesh()
        .uv(48, 24)
        .with_generated_tangents()
        .unwrap()
}

/// The clear colour: a pixel of it is not drawn.
pub const CLEAR: [u8; 4] = [0, 0, 0, 255];

pub struct Compared {
    pub over: usize,
    pub worst: u8,
    pub mean: f64,
    pub drawn: usize,
}

pub fn compare(a: &[u8], b: &[u8], tolerance: u8) -> Compared {
    let drawn = |p: &[u8]| p != CLEAR;
    let mut over = 0;
    let mut worst = 0;
    let mut sum = 0u64;
    let mut both_drawn = 0;
    for (pa, pb) in a.chunks(4).zip(b.chunks(4)) {
        if drawn(pa) && drawn(pb) {
            both_drawn += 1;
        }
        let d = pa
            .iter()
            .zip(pb)
            .map(|(x, y)| x.abs_diff(*y))
            .max()
            .unwrap();
        sum += pa
            .iter()
            .zip(pb)
            .map(|(x, y)| u64::from(x.abs_diff(*y)))
            .sum::<u64>();
        worst = worst.max(d);
        if d > tolerance {
            over += 1;
        }
    }
    Compared {
        over,
        worst,
        mean: sum as f64 / a.len() as f64,
        drawn: both_drawn,
    }
}
