//! The environment roles baked from the HDRI a material file names (RON `environment:
//! "sky.hdr"`, core's `EnvironmentSource`) instead of the scene's `EnvironmentMapLight`: the
//! loader reads the file through Bevy's asset reader (relative to the `.ron`), decodes it with
//! `shadeloom_assets`' decoder (Radiance HDR or OpenEXR, non-finite texels black) and bakes every
//! role the material reads as the wgpu back end bakes it by default
//! (`shadeloom_wgpu::EnvironmentOptions::default()` with `for_materials`, what `shadeloom render
//! --env` uses; the back end is not a dependency here, so its figures are repeated):
//!
//! - `@environment` (cube): the HDRI resampled to a cube of 256 (`EquirectImage::to_cube`) with
//!   its box-filtered mips; `@environment` (2D): the HDRI itself with its mips;
//! - `@irradiance`: the HDRI halved to at most 128 wide, then `irradiance_cube_brute_force` at 16;
//! - `@specular`: `prefilter_specular` with [`bake::PHONG`] (base 64, 6 levels, 64 samples);
//! - `@specular_ggx`: `prefilter_ggx` with [`GGX`] (base 64, 6 levels, 256 samples, linear);
//! - `@dfg`: the techniques crate's table (32 x 32, 512 samples).
//!
//! All in this project's axes, stored RGBA16F. Units: the HDRI's radiance reaches the shader as
//! it is, as in `shadeloom render`: with Bevy's exposure, as an `EnvironmentMapLight` of
//! `intensity` 1 / exposure would (Bevy's lights reach the body times the exposure).
//! The bake runs in the loader (Bevy's asset task pool), before the material exists, so a
//! material naming an HDRI is drawn once it has loaded, and the scene's light is not read for
//! it (its roles are set; `fill_environment_roles` fills only unset ones).

use crate::bake::{self, BakeError, chain_image, float_image};
use crate::environment::{Role, dfg_image};
use bevy::image::Image;
use shadeloom_assets::env::{CubeImage, EquirectImage};
use shadeloom_assets::{Texels, TextureData};
use shadeloom_techniques::precompute::ggx::{GgxOptions, RoughnessMapping, prefilter_ggx};
use shadeloom_techniques::precompute::irradiance::irradiance_cube_brute_force;
use shadeloom_techniques::precompute::prefilter::prefilter_specular;

/// Face size of the `@environment` cube (the wgpu back end's `cube_size`).
pub const CUBE_SIZE: usize = 256;
/// Face size of `@irradiance`, and the widest source it is convolved from.
pub const IRRADIANCE_SIZE: usize = 16;
pub const IRRADIANCE_SOURCE_WIDTH: usize = 128;
/// The `@specular_ggx` chain (the wgpu back end's `DEFAULT_GGX`).
pub const GGX: GgxOptions = GgxOptions {
    base_size: 64,
    levels: 6,
    samples: 256,
    mapping: RoughnessMapping::Linear,
    lod_bias: 0.0,
};

/// RGB texels as RGBA float channel values.
fn rgba(texels: &[[f32; 3]]) -> Vec<f32> {
    texels
        .iter()
        .flat_map(|t| [t[0], t[1], t[2], 1.0])
        .collect()
}

/// A cube's base level as float texture data, with its box-filtered mips when `mips`.
fn cube_data(cube: &CubeImage, mips: bool) -> Result<TextureData, BakeError> {
    let n = cube.size() as u32;
    let texels = cube.faces().iter().flat_map(|f| rgba(f)).collect();
    let data = TextureData::new(n, n, 6, 1, false, Texels::Float(texels))?;
    Ok(if mips { data.with_mips() } else { data })
}

/// The image of `role` baked from `env` (module docs).
pub(crate) fn bake_role(env: &EquirectImage, role: Role) -> Result<Image, BakeError> {
    Ok(match role {
        Role::EnvironmentCube => float_image(&cube_data(&env.to_cube(CUBE_SIZE), true)?),
        Role::Equirect => {
            let data = TextureData::new(
                env.width() as u32,
                env.height() as u32,
                1,
                1,
                false,
                Texels::Float(rgba(env.texels())),
            )?;
            float_image(&data.with_mips())
        }
        Role::Irradiance => {
            let mut small: Option<EquirectImage> = None;
            loop {
                let current = small.as_ref().unwrap_or(env);
                if current.width() <= IRRADIANCE_SOURCE_WIDTH {
                    break;
                }
                match current.downsample2() {
                    Some(next) => small = Some(next),
                    None => break,
                }
            }
            let cube =
                irradiance_cube_brute_force(small.as_ref().unwrap_or(env), IRRADIANCE_SIZE, false);
            float_image(&cube_data(&cube, false)?)
        }
        Role::Specular => {
            let chain = prefilter_specular(env, &bake::PHONG)?;
            chain_image(&chain.levels.iter().map(|l| &l.cube).collect::<Vec<_>>())
        }
        Role::SpecularGgx => {
            let chain = prefilter_ggx(env, &GGX)?;
            chain_image(&chain.levels.iter().map(|l| &l.cube).collect::<Vec<_>>())
        }
        Role::Dfg => dfg_image(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use bevy::render::render_resource::TextureFormat;

    /// Every role bakes from a constant sky to the sizes and levels the wgpu back end gives it,
    /// RGBA16F, and constant where the role is a radiance (the cube, the equirect, both chains;
    /// irradiance is pi times it).
    #[test]
    fn every_role_bakes_from_a_constant_sky() {
        let env = EquirectImage::new(64, 32, vec![[0.5, 1.0, 2.0]; 64 * 32]).unwrap();
        let expect = [
            (Role::EnvironmentCube, CUBE_SIZE as u32, 6, 9, 1.0),
            (Role::Equirect, 64, 1, 7, 1.0),
            (
                Role::Irradiance,
                IRRADIANCE_SIZE as u32,
                6,
                1,
                std::f32::consts::PI,
            ),
            (Role::Specular, 64, 6, 6, 1.0),
            (Role::SpecularGgx, 64, 6, 6, 1.0),
        ];
        for (role, width, layers, levels, scale) in expect {
            let image = bake_role(&env, role).unwrap();
            let d = &image.texture_descriptor;
            assert_eq!(
                (
                    d.size.width,
                    d.size.depth_or_array_layers,
                    d.mip_level_count
                ),
                (width, layers, levels),
                "{role:?}"
            );
            assert_eq!(d.format, TextureFormat::Rgba16Float);
            let data = image.data.as_ref().unwrap();
            for t in data.chunks(8).step_by(97) {
                let r = crate::half::f16_to_f32(u16::from_le_bytes([t[0], t[1]]));
                let b = crate::half::f16_to_f32(u16::from_le_bytes([t[4], t[5]]));
                assert!(
                    (r - 0.5 * scale).abs() < 0.01 * scale
                        && (b - 2.0 * scale).abs() < 0.04 * scale,
                    "{role:?}: {r} {b}"
                );
            }
        }
        assert_eq!(
            bake_role(&env, Role::Dfg)
                .unwrap()
                .texture_descriptor
                .size
                .width,
            32
        );
    }
}
