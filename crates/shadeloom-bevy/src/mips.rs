//! Mip chains for file textures the reflection's `sampling` marks `needs_mips` (a lookup other
//! than level 0): Bevy's image loader makes none, so without this a minified texture aliases
//! where shadeloom's wgpu back end samples its mip chain.
//!
//! For the standalone `ShadeloomMaterial` only: the engine-lit extension's textures stay as
//! Bevy loads them, as its StandardMaterial's own do, so that both read their textures alike
//! (tests/lit.rs compares the two: with the extension's mipped and Bevy's not, its normal map,
//! occlusion and parallax cases differed by up to 36/255).
//!
//! Once such an image has loaded (8-bit RGBA, sRGB or linear, one layer, with its CPU data:
//! the image loader's default usage keeps it), its level 0 goes through `shadeloom_assets`'
//! `TextureData::with_mips`, the box filter in linear light the wgpu back end and the generated
//! patterns use, and the image is replaced by the full chain with its own sampler. A reloaded
//! file (hot reload) arrives with one level again and is mipped again.

use crate::{ShadeloomCompiled, ShadeloomMaterial};
use bevy::image::ImageSampler;
use bevy::prelude::*;
use bevy::render::render_resource::TextureFormat;
use shadeloom_assets::texture::{Texels, TextureData};

/// Whether the plugin makes the mip chains (default `MipFileTextures(true)`). A test whose
/// reference samples file textures at level 0 (as Bevy's loader leaves them) turns it off.
#[derive(Resource, Clone, Copy, Debug, PartialEq, Eq)]
pub struct MipFileTextures(pub bool);

impl Default for MipFileTextures {
    fn default() -> Self {
        Self(true)
    }
}

/// The images `compiled` reads through a binding whose sampling needs mips.
fn needing_mips(compiled: &ShadeloomCompiled) -> impl Iterator<Item = AssetId<Image>> + '_ {
    compiled.textures.iter().filter_map(|(name, handle)| {
        let needs = compiled
            .reflection
            .sampling
            .iter()
            .any(|s| &s.texture == name && s.needs_mips);
        handle.as_ref().filter(|_| needs).map(Handle::id)
    })
}

/// `image` with its full mip chain, or `None` when it has one, or is not a one-layer 8-bit RGBA
/// image with CPU data.
fn with_mips(image: &Image) -> Option<Image> {
    let desc = &image.texture_descriptor;
    if desc.mip_level_count > 1 || desc.size.depth_or_array_layers != 1 {
        return None;
    }
    let srgb = match desc.format {
        TextureFormat::Rgba8UnormSrgb => true,
        TextureFormat::Rgba8Unorm => false,
        _ => return None,
    };
    let (width, height) = (desc.size.width, desc.size.height);
    if width.max(height) < 2 {
        return None;
    }
    let data = image.data.as_ref()?;
    let level0 = TextureData::new(width, height, 1, 1, srgb, Texels::Unorm8(data.clone())).ok()?;
    let sampler = match &image.sampler {
        ImageSampler::Descriptor(d) => d.clone(),
        // The loader gives every file texture a descriptor; Bevy's default otherwise.
        ImageSampler::Default => bevy::image::ImageSamplerDescriptor::linear(),
    };
    let mut mipped = crate::patterns::pattern_image(&level0.with_mips(), true, sampler);
    mipped.asset_usage = image.asset_usage;
    Some(mipped)
}

/// Gives every loaded file texture that a `ShadeloomMaterial` samples with mips its chain.
pub(crate) fn mip_file_textures(
    enabled: Res<MipFileTextures>,
    materials: Res<Assets<ShadeloomMaterial>>,
    mut images: ResMut<Assets<Image>>,
) {
    if !enabled.0 {
        return;
    }
    let wanted: Vec<AssetId<Image>> = materials
        .iter()
        .map(|(_, m)| &m.compiled)
        .flat_map(needing_mips)
        .collect();
    for id in wanted {
        // Only an image that needs it is touched (`get_mut` re-uploads it).
        if let Some(mipped) = images.get(id).and_then(with_mips)
            && let Some(mut image) = images.get_mut(id)
        {
            *image = mipped;
        }
    }
}
