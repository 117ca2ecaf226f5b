//! `bake-ibl --lobe ggx --layout bevy`: the two KTX2 cubes Bevy 0.20's `EnvironmentMapLight`
//! loads (`diffuse_map`, `specular_map`), RGBA16F, as bevy_pbr 0.20.1's
//! `light_probe/environment_map.wesl` reads them:
//! - both are sampled at the direction with z negated (`sample_dir.z = -sample_dir.z`), so a
//!   Bevy texel at direction d holds this project's radiance from (d.x, d.y, -d.z);
//! - the specular map at level `perceptual_roughness * (mip count - 1)`: the linear mapping,
//!   every level in one file;
//! - the diffuse map times the diffuse colour with no 1/pi (`out.diffuse = (FmsEms + kD) *
//!   irradiance`), so it holds irradiance / pi, the cosine-weighted mean radiance.
//!
//! `EnvironmentMapLight { intensity: 1.0, .. }` then gives the HDR's radiance unscaled.

use super::BoxError;
use shadeloom_assets::env::{CubeFace, CubeImage};
use shadeloom_assets::texture::{Texels, TextureData, save_ktx2_half};
use std::path::Path;

pub const DIFFUSE_FILE: &str = "diffuse.ktx2";
pub const SPECULAR_FILE: &str = "specular.ktx2";

/// `cube` as Bevy samples it: its texel at face direction `s` holds this project's direction
/// `(s.x, s.y, -s.z)`.
pub fn to_bevy_axes(cube: &CubeImage) -> CubeImage {
    super::ggx::in_axes(cube, |s| glam::Vec3::new(s.x, s.y, -s.z))
}

/// A mip chain of cubes (level 0 first, each half the size of the one before) as one float
/// cube texture, every channel times `scale`, alpha 1.
pub fn chain_texture(levels: &[CubeImage], scale: f32) -> Result<TextureData, BoxError> {
    let size = levels.first().ok_or("no levels to write")?.size() as u32;
    let mut texels = Vec::new();
    for face in 0..CubeFace::ALL.len() {
        for level in levels {
            for t in &level.faces()[face] {
                texels.extend([t[0] * scale, t[1] * scale, t[2] * scale, 1.0]);
            }
        }
    }
    Ok(TextureData::new(
        size,
        size,
        6,
        levels.len() as u32,
        false,
        Texels::Float(texels),
    )?)
}

/// Writes `diffuse.ktx2` (from the irradiance cube, E / pi) and `specular.ktx2` (the chain)
/// into `out`, both in Bevy's axes; returns the file names written.
pub fn write(
    out: &Path,
    irradiance: Option<&CubeImage>,
    specular: &[CubeImage],
) -> Result<Vec<String>, BoxError> {
    let mut files = Vec::new();
    if let Some(e) = irradiance {
        let diffuse = chain_texture(&[to_bevy_axes(e)], std::f32::consts::FRAC_1_PI)?;
        save_ktx2_half(&out.join(DIFFUSE_FILE), &diffuse)?;
        files.push(DIFFUSE_FILE.to_string());
    }
    let chain: Vec<CubeImage> = specular.iter().map(to_bevy_axes).collect();
    save_ktx2_half(&out.join(SPECULAR_FILE), &chain_texture(&chain, 1.0)?)?;
    files.push(SPECULAR_FILE.to_string());
    Ok(files)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A cube whose every texel is its own direction (as RGB), at `size`.
    fn direction_cube(size: usize) -> CubeImage {
        let probe = CubeImage::from_texel_fn(size, |_, _, _| [0.0; 3]);
        CubeImage::from_texel_fn(size, |f, x, y| probe.texel_dir(f, x, y).to_array())
    }

    #[test]
    fn bevy_axes_negate_z_texel_for_texel() {
        let ours = direction_cube(6);
        let bevy = to_bevy_axes(&ours);
        for face in CubeFace::ALL {
            for y in 0..6 {
                for x in 0..6 {
                    let d = bevy.texel_dir(face, x, y);
                    let held = glam::Vec3::from_array(bevy.texel(face, x, y));
                    assert!(
                        (held - glam::Vec3::new(d.x, d.y, -d.z)).length() < 1e-6,
                        "{face:?} ({x}, {y}): holds {held}, Bevy samples it at {d}"
                    );
                }
            }
        }
    }

    #[test]
    fn the_files_load_as_bevy_reads_them() {
        let out =
            std::env::temp_dir().join(format!("shadeloom-bevy-layout-{}", std::process::id()));
        std::fs::create_dir_all(&out).unwrap();
        let irradiance = CubeImage::from_texel_fn(2, |_, _, _| [std::f32::consts::PI; 3]);
        let chain = [direction_cube(8), direction_cube(4), direction_cube(2)];
        let files = write(&out, Some(&irradiance), &chain).unwrap();
        assert_eq!(files, [DIFFUSE_FILE, SPECULAR_FILE]);
        // Read back with the `ktx2` crate, as bevy_image 0.20.1's loader does.
        let bytes = std::fs::read(out.join(SPECULAR_FILE)).unwrap();
        let reader = ktx2::Reader::new(&bytes[..]).unwrap();
        let header = reader.header();
        assert_eq!(header.format, Some(ktx2::Format::R16G16B16A16_SFLOAT));
        assert_eq!(
            (header.pixel_width, header.face_count, header.level_count),
            (8, 6, 3)
        );
        let diffuse = shadeloom_assets::texture::load_ktx2(
            &out.join(DIFFUSE_FILE),
            shadeloom_core::ColorSpace::Linear,
        )
        .unwrap();
        let Texels::Float(t) = diffuse.texels else {
            panic!("float texels");
        };
        // Irradiance pi (radiance 1 everywhere) is 1 in Bevy's diffuse map.
        assert!(
            t.chunks(4).all(|c| (c[0] - 1.0).abs() < 1e-3),
            "{:?}",
            &t[..4]
        );
        std::fs::remove_dir_all(&out).ok();
    }
}
