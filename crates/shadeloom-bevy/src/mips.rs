//! Mip chains for file textures the reflection's `sampling` marks `needs_mips` (a lookup other
//! than level 0): Bevy's image loader makes none, so without this a minified texture aliases
//! where shadeloom's wgpu back end samples its mip chain.
//!
//! For the standalone `ShadeloomMaterial` only: the engine-lit extension's textures stay as
//! Bevy loads them, as its StandardMaterial's own do, so that both read their textures alike
//! (tests/lit.rs compares the two: with the extension's mipped and Bevy's not, its normal map,
//! occlusion and parallax cases differed by up to 36/255).
//!
//! Once such an image has loaded (one layer, with its CPU data: the image loader's default
//! usage keeps it), its level 0 goes through `shadeloom_assets`' `TextureData::with_mips`, the
//! box filter in linear light the wgpu back end and the generated patterns use, and the image
//! is replaced by the full chain with its own sampler. A reloaded file (hot reload) arrives
//! with one level again and is mipped again.
//!
//! Formats: 8-bit RGBA, sRGB or linear (the 8-bit path, sRGB decoded before filtering), and in
//! the image's own format, filtered as the values the GPU samples: the other formats Bevy's
//! PNG loader makes (`R8Unorm`, `Rg8Unorm` for grey 8-bit files; `R16Unorm`, `Rg16Unorm`,
//! `Rgba16Unorm` for 16-bit ones, which Bevy loads linear whatever `is_srgb` says) and
//! `Rgba32Float` (Bevy's HDR and EXR loaders). Level 0 is kept byte for byte; each level is
//! rounded back to the format. Other formats keep their one level.

use crate::{ShadeloomCompiled, ShadeloomMaterial};
use bevy::image::ImageSampler;
use bevy::prelude::*;
use bevy::render::render_resource::TextureFormat;
use shadeloom_assets::texture::{Texels, TextureData, full_mip_count};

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

/// `image` with its full mip chain, or `None` when it has one, or is not a one-layer image
/// with CPU data in one of the formats above.
fn with_mips(image: &Image) -> Option<Image> {
    let desc = &image.texture_descriptor;
    if desc.mip_level_count > 1 || desc.size.depth_or_array_layers != 1 {
        return None;
    }
    let (width, height) = (desc.size.width, desc.size.height);
    if width.max(height) < 2 {
        return None;
    }
    let data = image.data.as_ref()?;
    let sampler = match &image.sampler {
        ImageSampler::Descriptor(d) => d.clone(),
        // The loader gives every file texture a descriptor; Bevy's default otherwise.
        ImageSampler::Default => bevy::image::ImageSamplerDescriptor::linear(),
    };
    let srgb = match desc.format {
        TextureFormat::Rgba8UnormSrgb => Some(true),
        TextureFormat::Rgba8Unorm => Some(false),
        _ => None,
    };
    let mut mipped = if let Some(srgb) = srgb {
        let level0 =
            TextureData::new(width, height, 1, 1, srgb, Texels::Unorm8(data.clone())).ok()?;
        crate::patterns::pattern_image(&level0.with_mips(), true, sampler)
    } else {
        let layout = Layout::of(desc.format)?;
        let chain = layout.chain(data, width, height)?;
        let mut mipped = image.clone();
        mipped.data = Some(chain);
        mipped.texture_descriptor.mip_level_count = full_mip_count(width, height);
        mipped.sampler = ImageSampler::Descriptor(sampler);
        mipped
    };
    mipped.asset_usage = image.asset_usage;
    Some(mipped)
}

/// How texels of a non-RGBA8 format are stored: channels per texel and the channel's type.
#[derive(Clone, Copy)]
struct Layout {
    channels: usize,
    kind: Channel,
}

#[derive(Clone, Copy)]
enum Channel {
    Unorm8,
    Unorm16,
    Float32,
}

impl Layout {
    fn of(format: TextureFormat) -> Option<Layout> {
        let (channels, kind) = match format {
            TextureFormat::R8Unorm => (1, Channel::Unorm8),
            TextureFormat::Rg8Unorm => (2, Channel::Unorm8),
            TextureFormat::R16Unorm => (1, Channel::Unorm16),
            TextureFormat::Rg16Unorm => (2, Channel::Unorm16),
            TextureFormat::Rgba16Unorm => (4, Channel::Unorm16),
            TextureFormat::Rgba32Float => (4, Channel::Float32),
            _ => return None,
        };
        Some(Layout { channels, kind })
    }

    fn bytes(self) -> usize {
        match self.kind {
            Channel::Unorm8 => 1,
            Channel::Unorm16 => 2,
            Channel::Float32 => 4,
        }
    }

    /// Level 0 (`data`, verbatim) and every level below it, filtered in RGBA float by
    /// `with_mips` and stored back in this layout. `None` when `data` is not one level of
    /// `width` x `height` or holds a non-finite float.
    fn chain(self, data: &[u8], width: u32, height: u32) -> Option<Vec<u8>> {
        let texel = self.channels * self.bytes();
        if data.len() != width as usize * height as usize * texel {
            return None;
        }
        let mut rgba = Vec::with_capacity(width as usize * height as usize * 4);
        for px in data.chunks_exact(texel) {
            let mut v = [0.0, 0.0, 0.0, 1.0];
            for (c, bytes) in px.chunks_exact(self.bytes()).enumerate() {
                v[c] = match self.kind {
                    Channel::Unorm8 => f32::from(bytes[0]) / 255.0,
                    Channel::Unorm16 => {
                        f32::from(u16::from_le_bytes([bytes[0], bytes[1]])) / 65535.0
                    }
                    Channel::Float32 => {
                        f32::from_le_bytes([bytes[0], bytes[1], bytes[2], bytes[3]])
                    }
                };
            }
            rgba.extend(v);
        }
        let chain = TextureData::new(width, height, 1, 1, false, Texels::Float(rgba))
            .ok()?
            .with_mips();
        let Texels::Float(levels) = chain.texels else {
            return None;
        };
        let mut out = data.to_vec();
        for px in levels[width as usize * height as usize * 4..].chunks_exact(4) {
            for v in &px[..self.channels] {
                match self.kind {
                    Channel::Unorm8 => out.push((v.clamp(0.0, 1.0) * 255.0).round() as u8),
                    Channel::Unorm16 => {
                        out.extend(((v.clamp(0.0, 1.0) * 65535.0).round() as u16).to_le_bytes())
                    }
                    Channel::Float32 => out.extend(v.to_le_bytes()),
                }
            }
        }
        Some(out)
    }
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
