//! The generated `@` patterns (`@bricks_albedo`, `@bricks_normal`, `@checker`, ...) as Bevy
//! images: the loader makes each from `shadeloom_assets`' texels, the ones shadeloom's wgpu
//! back end and `export-assets` use, with the full mip chain where the reflection's sampling
//! says `needs_mips` (Bevy's image loader makes none) and level 0 otherwise.

use bevy::asset::RenderAssetUsages;
use bevy::image::{Image, ImageSampler, ImageSamplerDescriptor};
use bevy::render::render_resource::{
    Extent3d, TextureDataOrder, TextureDimension, TextureFormat, TextureViewDescriptor,
    TextureViewDimension,
};
use shadeloom_assets::texture::{Texels, TextureData};

/// `data` as a Bevy image sampled with `sampler`: every layer (six for a cube, viewed as one),
/// with all its levels when `mips`, else level 0.
pub(crate) fn pattern_image(
    data: &TextureData,
    mips: bool,
    sampler: ImageSamplerDescriptor,
) -> Image {
    let levels = if mips { data.mip_levels } else { 1 };
    let format = match (&data.texels, data.srgb) {
        (Texels::Unorm8(_), true) => TextureFormat::Rgba8UnormSrgb,
        (Texels::Unorm8(_), false) => TextureFormat::Rgba8Unorm,
        (Texels::Float(_), _) => TextureFormat::Rgba32Float,
    };
    let mut image = layer_major_image(data, levels, format, |bytes, range| match &data.texels {
        Texels::Unorm8(v) => bytes.extend_from_slice(&v[range]),
        Texels::Float(v) => bytes.extend(v[range].iter().flat_map(|f| f.to_le_bytes())),
    });
    image.sampler = ImageSampler::Descriptor(sampler);
    image
}

/// `data`'s first `levels` levels of every layer as one Bevy image of `format`, six layers
/// viewed as a cube. `texel_bytes` appends the bytes of one level's texels (`data`'s range of
/// them), which it writes layer by layer, each with its levels: Bevy's `LayerMajor` order,
/// wgpu's.
pub(crate) fn layer_major_image(
    data: &TextureData,
    levels: u32,
    format: TextureFormat,
    mut texel_bytes: impl FnMut(&mut Vec<u8>, std::ops::Range<usize>),
) -> Image {
    let mut bytes = Vec::new();
    for layer in 0..data.layers {
        for level in 0..levels {
            texel_bytes(&mut bytes, data.level_range(layer, level));
        }
    }
    let mut image = Image::new_uninit(
        Extent3d {
            width: data.width,
            height: data.height,
            depth_or_array_layers: data.layers,
        },
        TextureDimension::D2,
        format,
        RenderAssetUsages::RENDER_WORLD,
    );
    image.data = Some(bytes);
    image.data_order = TextureDataOrder::LayerMajor;
    image.texture_descriptor.mip_level_count = levels;
    if data.layers == 6 {
        image.texture_view_descriptor = Some(TextureViewDescriptor {
            dimension: Some(TextureViewDimension::Cube),
            ..Default::default()
        });
    }
    image
}
