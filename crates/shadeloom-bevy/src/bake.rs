//! The two environment roles that need a bake, `@specular` (the lecture's Phong-prefiltered
//! chain) and the 2D `@environment` (an equirect), made from Bevy's specular cube level 0 on
//! Bevy's `AsyncComputeTaskPool` (src/environment.rs starts the task and polls it), so that no
//! frame waits for them; a material reading either is drawn once they exist.
//!
//! Bevy's specular cube level 0 is the unfiltered radiance at that cube's size (what `shadeloom
//! bake-ibl --lobe ggx --layout bevy` writes). From it, in this project's axes and units (the
//! caller permutes and scales it, as for the other roles):
//! - the equirect is that cube resampled by `shadeloom_assets`' [`CubeImage::to_equirect`]
//!   (area filtered) at [`equirect_size`]: 4N x 2N for faces of N, the cube's resolution at the
//!   equator, where its coarsest texel (a face's centre, 90 / N degrees a side) lies, so no
//!   detail the cube holds is lost there; towards the poles the equirect's texels narrow in
//!   longitude and only interpolate. What is lost is what the cube never had: the wgpu back end
//!   reads the HDRI itself, so an HDRI finer than 4N x 2N is sharper there (the render check in
//!   tests/pbr.rs measures it), and the resampling's bilinear lookup blurs by up to a texel.
//!   Its mip chain is `shadeloom_assets`' box filter (`TextureData::with_mips`), the wgpu back
//!   end's for its `@environment` 2D;
//! - the Phong chain is the techniques crate's [`prefilter_specular`] of that equirect with
//!   [`PHONG`], the options the wgpu back end bakes `@specular` with by default (base 64, 6
//!   levels, 64 samples: crates/backend-wgpu/src/env.rs, `EnvironmentOptions::default`). Its
//!   mirror level (base 64) is a resampling of the resampling; from mip 1 on (roughness 0.2, a
//!   lobe of about 2 degrees) the lobe is wider than a texel of a cube of 64 or more, so a
//!   source at Bevy's size changes it little (measured in tests/pbr.rs).
//!
//! Both are stored RGBA16F, as the other roles are (the wgpu back end uploads RGBA32F where the
//! adapter filters it: a difference of at most 1/2048 relative, far below 1/255 of the picture).

use crate::half::f32_to_f16;
use bevy::asset::RenderAssetUsages;
use bevy::prelude::*;
use bevy::render::render_resource::{
    Extent3d, TextureDataOrder, TextureDimension, TextureFormat, TextureViewDescriptor,
    TextureViewDimension,
};
use shadeloom_assets::env::{CubeFace, CubeImage, EnvError, EquirectImage};
use shadeloom_assets::{Texels, TextureData, TextureDataError};
use shadeloom_techniques::precompute::prefilter::{
    PrefilterError, PrefilterOptions, prefilter_specular,
};

/// The `@specular` chain's options: the wgpu back end's defaults
/// (`shadeloom_wgpu::EnvironmentOptions::default().specular`), so that a material reads the
/// same lobes in both (the wgpu back end is not a dependency here: it would build a second
/// wgpu beside Bevy's).
pub const PHONG: PrefilterOptions = PrefilterOptions {
    base_size: 64,
    levels: 6,
    samples: 64,
    error_probes: 0,
    progress: false,
};

/// Why a bake failed (logged; the materials reading the roles then stay undrawn).
#[derive(Debug, thiserror::Error)]
pub enum BakeError {
    #[error("the @specular Phong chain: {0}")]
    Prefilter(#[from] PrefilterError),
    #[error("the @environment equirect: {0}")]
    Texture(#[from] TextureDataError),
    #[error("the specular cube: {0}")]
    Cube(#[from] EnvError),
    #[error("the specular cube's level 0 has {got} texels a face, not {size} x {size}")]
    FaceSize { size: u32, got: usize },
}

/// The baked roles, ready for `Assets<Image>`.
pub struct Baked {
    /// The 2D `@environment`: the equirect with its box-filtered mip chain.
    pub equirect: Image,
    /// The `@specular` chain: mip k at perceptual roughness k / (levels - 1).
    pub specular: Image,
}

/// The equirect's size for cube faces of `face`: 4N x 2N (module docs).
pub fn equirect_size(face: u32) -> (u32, u32) {
    (4 * face.max(1), 2 * face.max(1))
}

/// The equirect resampled from `cube` (its level 0, in this project's axes), as
/// `shadeloom_assets` keeps it: the source the Phong chain is baked from.
pub fn equirect(cube: &CubeImage) -> EquirectImage {
    let (w, h) = equirect_size(cube.size() as u32);
    cube.to_equirect(w as usize, h as usize)
}

/// A cube of `size` from six faces of RGBA texels (row-major, alpha dropped).
pub fn cube_from_faces(size: u32, faces: &[Vec<[f32; 4]>]) -> Result<CubeImage, BakeError> {
    let n = size as usize;
    if faces.len() != 6 || faces.iter().any(|f| f.len() != n * n) {
        return Err(BakeError::FaceSize {
            size,
            got: faces.iter().map(Vec::len).min().unwrap_or(0),
        });
    }
    let faces = std::array::from_fn(|f| faces[f].iter().map(|t| [t[0], t[1], t[2]]).collect());
    Ok(CubeImage::new(n, faces)?)
}

/// Bakes both roles from `cube` (Bevy's specular level 0 in this project's axes, already scaled).
pub fn bake(cube: &CubeImage) -> Result<Baked, BakeError> {
    let env = equirect(cube);
    let chain = prefilter_specular(&env, &PHONG)?;
    let rgba: Vec<f32> = env
        .texels()
        .iter()
        .flat_map(|t| [t[0], t[1], t[2], 1.0])
        .collect();
    let equirect = TextureData::new(
        env.width() as u32,
        env.height() as u32,
        1,
        1,
        false,
        Texels::Float(rgba),
    )?
    .with_mips();
    let levels: Vec<&CubeImage> = chain.levels.iter().map(|l| &l.cube).collect();
    Ok(Baked {
        equirect: float_image(&equirect),
        specular: chain_image(&levels),
    })
}

/// Float texels as RGBA16F bytes.
fn half_bytes(texels: impl IntoIterator<Item = f32>) -> Vec<u8> {
    texels
        .into_iter()
        .flat_map(|v| f32_to_f16(v).to_le_bytes())
        .collect()
}

/// A float texture with its mips as an RGBA16F image: a 2D texture, or six layers viewed as a
/// cube (layer by layer, each with its levels: Bevy's default `LayerMajor` order).
pub(crate) fn float_image(data: &TextureData) -> Image {
    let Texels::Float(texels) = &data.texels else {
        unreachable!("the bakes are float")
    };
    crate::patterns::layer_major_image(
        data,
        data.mip_levels,
        TextureFormat::Rgba16Float,
        |bytes, range| bytes.extend(half_bytes(texels[range].iter().copied())),
    )
}

/// Cube levels (base first, each a size half the last's) as one RGBA16F cube image with that
/// mip chain.
pub(crate) fn chain_image(levels: &[&CubeImage]) -> Image {
    let size = levels.first().map_or(1, |l| l.size()) as u32;
    let mut texels = Vec::new();
    for face in CubeFace::ALL {
        for level in levels {
            texels.extend(
                level
                    .face(face)
                    .iter()
                    .flat_map(|t| [t[0], t[1], t[2], 1.0]),
            );
        }
    }
    rgba16f_cube(size, levels.len() as u32, half_bytes(texels))
}

/// An RGBA16F cube image of faces `size` and `levels` mips from its bytes, laid out face by
/// face (`LayerMajor`: each face's levels back to back), for the render world only (the
/// plugin keeps no main-world copy of a role).
pub(crate) fn rgba16f_cube(size: u32, levels: u32, bytes: Vec<u8>) -> Image {
    let mut image = Image::new_uninit(
        Extent3d {
            width: size,
            height: size,
            depth_or_array_layers: 6,
        },
        TextureDimension::D2,
        TextureFormat::Rgba16Float,
        RenderAssetUsages::RENDER_WORLD,
    );
    image.data = Some(bytes);
    image.data_order = TextureDataOrder::LayerMajor;
    image.texture_descriptor.mip_level_count = levels;
    image.texture_view_descriptor = Some(TextureViewDescriptor {
        dimension: Some(TextureViewDimension::Cube),
        ..default()
    });
    image
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A constant environment stays constant through the resampling and every Phong level
    /// (the lobe integrates to 1), and the images have the sizes and levels the roles need.
    #[test]
    fn a_constant_cube_bakes_to_constant_roles() {
        let n = 16u32;
        let faces = vec![vec![[0.5, 1.0, 2.0, 1.0]; (n * n) as usize]; 6];
        let cube = cube_from_faces(n, &faces).unwrap();
        let env = equirect(&cube);
        assert_eq!((env.width(), env.height()), (64, 32));
        for t in env.texels() {
            assert!(
                (t[0] - 0.5).abs() < 1e-5 && (t[2] - 2.0).abs() < 1e-5,
                "{t:?}"
            );
        }
        let baked = bake(&cube).unwrap();
        assert_eq!(baked.equirect.texture_descriptor.mip_level_count, 7);
        assert_eq!(baked.specular.texture_descriptor.mip_level_count, 6);
        assert_eq!(baked.specular.texture_descriptor.size.width, 64);
        let data = baked.specular.data.as_ref().unwrap();
        // 64^2 + 32^2 + ... + 2^2 texels a face, six faces, 8 bytes a texel.
        let per_face: usize = (1..=6).map(|k| (128usize >> k).pow(2)).sum();
        assert_eq!(data.len(), per_face * 6 * 8);
        for t in data.chunks(8) {
            let r = crate::half::f16_to_f32(u16::from_le_bytes([t[0], t[1]]));
            let b = crate::half::f16_to_f32(u16::from_le_bytes([t[4], t[5]]));
            assert!((r - 0.5).abs() < 2e-3 && (b - 2.0).abs() < 8e-3, "{r} {b}");
        }
    }

    #[test]
    fn a_wrong_face_size_is_an_error() {
        let faces = vec![vec![[0.0; 4]; 15]; 6];
        assert!(matches!(
            cube_from_faces(4, &faces),
            Err(BakeError::FaceSize { size: 4, got: 15 })
        ));
    }
}
