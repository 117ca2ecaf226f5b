//! Both materials' environment roles (`@environment`, `@irradiance`, `@specular`,
//! `@specular_ggx`, `@dfg`; the engine-lit extension's slots are 2D, so for it the 2D
//! `@environment` and `@dfg`) from the scene's `EnvironmentMapLight`, so that the app no
//! longer sets them with `set_texture`.
//!
//! Bevy's two cubes (`shadeloom bake-ibl --lobe ggx --layout bevy` writes them; bevy_pbr
//! 0.20.1's `light_probe/environment_map.wesl` reads them) hold the same bakes the roles hold,
//! in Bevy's axes and units:
//! - Bevy samples both at the direction with z negated (cube maps are left-handed to it), so
//!   the role's texel at direction d is Bevy's at (d.x, d.y, -d.z): a texel permutation
//!   ([`to_our_axes`]), exact at every level;
//! - the diffuse cube holds E / pi (Bevy multiplies it by the diffuse colour with no 1 / pi);
//!   `@irradiance` holds E (the `pbr` node divides by pi): times pi;
//! - the specular cube's level k is perceptual roughness k / (levels - 1), Bevy's linear
//!   mapping and `@specular_ggx`'s (the `pbr` node's `max_lod` = levels - 1): the chain as it
//!   is; `@environment` (a cube) is its level 0, the unfiltered radiance at that size;
//! - Bevy scales both by `EnvironmentMapLight::intensity` and the view's exposure: the roles
//!   are written times both, the exposure of the camera the light is on (the shader reads the
//!   roles as they are, while Bevy's lights already reach it times the exposure).
//!
//! `@dfg` (the split-sum table) is environment-independent: baked here by the techniques
//! crate's `dfg_lut`, the table shadeloom's wgpu back end uploads. `@specular` (the lecture's
//! Phong chain, another lobe: it cannot be made from the GGX chain's filtered levels) and the
//! 2D `@environment` (an equirect) are baked from the specular cube's level 0 (src/bake.rs) on
//! Bevy's `AsyncComputeTaskPool`, once a material reads one of them; until the task is done
//! those materials are not drawn.

use crate::bake::{self, BakeError, Baked};
use crate::half::{f16_to_f32, f32_to_f16};
use crate::{ShadeloomCompiled, ShadeloomLitMaterial, ShadeloomMaterial};
use bevy::asset::RenderAssetUsages;
use bevy::camera::Exposure;
use bevy::image::ImageSampler;
use bevy::light::EnvironmentMapLight;
use bevy::prelude::*;
use bevy::render::render_resource::{Extent3d, TextureDataOrder, TextureDimension, TextureFormat};
use bevy::tasks::{AsyncComputeTaskPool, Task, futures::check_ready};
use shadeloom_assets::env::CubeImage;

/// Side and samples per texel of the `@dfg` table (those of shadeloom's wgpu back end).
const DFG_SIZE: usize = 32;
const DFG_SAMPLES: u32 = 512;

/// The roles made from one `EnvironmentMapLight`, and what they were made from.
#[derive(Default)]
pub(crate) struct Roles {
    made_from: Option<(AssetId<Image>, AssetId<Image>, u32)>,
    irradiance: Handle<Image>,
    specular_ggx: Handle<Image>,
    environment: Handle<Image>,
    dfg: Handle<Image>,
    /// The specular cube's level 0 in our axes, scaled, until the bake of `@specular` and the
    /// 2D `@environment` takes it (the first frame a material reads one of them).
    bake_source: Option<CubeImage>,
    /// That bake, in flight (dropped, so cancelled, when the light changes).
    bake: Option<Task<Result<Baked, BakeError>>>,
    /// Its results, once it is done.
    specular: Option<Handle<Image>>,
    equirect: Option<Handle<Image>>,
}

/// Which role a binding's source is: the ones made as the light loads, and the two baked off
/// the frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Role {
    Irradiance,
    SpecularGgx,
    EnvironmentCube,
    Dfg,
    Specular,
    Equirect,
}

impl Role {
    pub(crate) fn of(source: &str, dimension: shadeloom_core::TextureDimension) -> Option<Role> {
        Some(match source {
            "@irradiance" => Role::Irradiance,
            "@specular_ggx" => Role::SpecularGgx,
            "@specular" => Role::Specular,
            "@dfg" => Role::Dfg,
            "@environment" if dimension == shadeloom_core::TextureDimension::D2 => Role::Equirect,
            "@environment" => Role::EnvironmentCube,
            _ => return None,
        })
    }
}

impl Roles {
    /// The role's image, `None` while it is being baked.
    fn get(&self, role: Role) -> Option<&Handle<Image>> {
        match role {
            Role::Irradiance => Some(&self.irradiance),
            Role::SpecularGgx => Some(&self.specular_ggx),
            Role::EnvironmentCube => Some(&self.environment),
            Role::Dfg => Some(&self.dfg),
            Role::Specular => self.specular.as_ref(),
            Role::Equirect => self.equirect.as_ref(),
        }
    }

    /// Starts the bake on the async compute pool, once per light.
    fn start_bake(&mut self) {
        if let Some(cube) = self.bake_source.take() {
            self.bake = Some(AsyncComputeTaskPool::get().spawn(async move { bake::bake(&cube) }));
        }
    }

    /// Takes the bake's images into `images` when it has finished (logging a failure).
    fn poll_bake(&mut self, images: &mut Assets<Image>) {
        let Some(result) = self.bake.as_mut().and_then(check_ready) else {
            return;
        };
        self.bake = None;
        match result {
            Ok(baked) => {
                self.specular = Some(images.add(baked.specular));
                self.equirect = Some(images.add(baked.equirect));
            }
            Err(e) => error!("shadeloom: {e}; @specular and the 2D @environment stay unset"),
        }
    }
}

/// A cube's texels as f32 RGBA: per level (0 first) its six faces, each row-major.
type CubeLevels = Vec<Vec<Vec<[f32; 4]>>>;

/// A cube image's texels as f32 RGBA, per level per face (level-major), with its size and level
/// count; `None` for a format this does not read (RGBA16F and RGBA32F, what the bakes and Bevy's
/// KTX2 loader give) or an image without CPU data.
fn cube_levels(image: &Image) -> Option<(u32, CubeLevels)> {
    let size = image.texture_descriptor.size.width;
    let levels = image.texture_descriptor.mip_level_count;
    if image.texture_descriptor.size.depth_or_array_layers != 6 {
        return None;
    }
    let texel_bytes = match image.texture_descriptor.format {
        TextureFormat::Rgba16Float => 8,
        TextureFormat::Rgba32Float => 16,
        _ => return None,
    };
    let data = image.data.as_ref()?;
    let decode = |b: &[u8]| -> [f32; 4] {
        let mut t = [0.0; 4];
        for (c, v) in t.iter_mut().enumerate() {
            *v = if texel_bytes == 8 {
                f16_to_f32(u16::from_le_bytes([b[2 * c], b[2 * c + 1]]))
            } else {
                f32::from_le_bytes(b[4 * c..4 * c + 4].try_into().unwrap())
            };
        }
        t
    };
    let level_bytes = |l: u32| ((size >> l).max(1) as usize).pow(2) * texel_bytes;
    let mut out = vec![vec![Vec::new(); 6]; levels as usize];
    let mut at = 0;
    // Bevy's KTX2 loader lays the data out level by level (`MipMajor`), an image made in code
    // face by face (`LayerMajor`, the default).
    let mut read = |level: u32, face: usize| -> Option<()> {
        let n = level_bytes(level);
        let bytes = data.get(at..at + n)?;
        at += n;
        out[level as usize][face] = bytes.chunks(texel_bytes).map(decode).collect();
        Some(())
    };
    match image.data_order {
        TextureDataOrder::MipMajor => {
            for level in 0..levels {
                for face in 0..6 {
                    read(level, face)?;
                }
            }
        }
        _ => {
            for face in 0..6 {
                for level in 0..levels {
                    read(level, face)?;
                }
            }
        }
    }
    Some((size, out))
}

/// Texel (x, y) of face `face` (+X, -X, +Y, -Y, +Z, -Z) at direction d, in a cube of `n`, is
/// where Bevy's sampling of (d.x, d.y, -d.z) lands. With wgpu's face coordinates (+X: s = -z,
/// t = -y; -X: s = z; +Y: s = x, t = z; -Y: t = -z; +Z: s = x, t = -y; -Z: s = -x) negating z
/// mirrors the X faces in s, the Y faces in t, and swaps +Z and -Z mirrored in s. An
/// involution: the same map takes Bevy's texels to ours and ours to Bevy's.
pub fn to_our_axes(face: usize, x: usize, y: usize, n: usize) -> (usize, usize, usize) {
    match face {
        0 | 1 => (face, n - 1 - x, y),
        2 | 3 => (face, x, n - 1 - y),
        4 => (5, n - 1 - x, y),
        _ => (4, n - 1 - x, y),
    }
}

/// A cube image of `levels` (level-major lists of six faces) in our axes, every channel times
/// `scale` (alpha 1), RGBA16F as the bakes are, laid out face by face.
fn cube_image(size: u32, levels: &[Vec<Vec<[f32; 4]>>], scale: f32) -> Image {
    let mut bytes = Vec::new();
    for face in 0..6 {
        for (l, level) in levels.iter().enumerate() {
            let n = (size >> l).max(1) as usize;
            for y in 0..n {
                for x in 0..n {
                    let (f, sx, sy) = to_our_axes(face, x, y, n);
                    let t = level[f][sy * n + sx];
                    for v in [t[0] * scale, t[1] * scale, t[2] * scale, 1.0] {
                        bytes.extend(f32_to_f16(v).to_le_bytes());
                    }
                }
            }
        }
    }
    bake::rgba16f_cube(size, levels.len() as u32, bytes)
}

/// The bake's source: level 0 of Bevy's specular cube (`faces`, six of `size`^2 texels) in our
/// axes, times `scale`.
fn bake_source(size: u32, faces: &[Vec<[f32; 4]>], scale: f32) -> Result<CubeImage, BakeError> {
    let n = size as usize;
    let ours: Vec<Vec<[f32; 4]>> = (0..6)
        .map(|face| {
            (0..n * n)
                .map(|i| {
                    let (f, x, y) = to_our_axes(face, i % n, i / n, n);
                    // `cube_levels` read six faces of n^2 texels.
                    let t = faces[f][y * n + x];
                    [t[0] * scale, t[1] * scale, t[2] * scale, 1.0]
                })
                .collect()
        })
        .collect();
    bake::cube_from_faces(size, &ours)
}

/// The split-sum table as an RGBA16F 2D image (R = A, G = B), row j at roughness j / (size - 1).
pub(crate) fn dfg_image() -> Image {
    let table = shadeloom_techniques::precompute::ggx::dfg_lut(DFG_SIZE, DFG_SAMPLES);
    let bytes = table
        .texels
        .iter()
        .flat_map(|t| [t.x, t.y, t.z, t.w])
        .flat_map(|v| f32_to_f16(v).to_le_bytes())
        .collect();
    Image::new(
        Extent3d {
            width: table.width as u32,
            height: table.height as u32,
            depth_or_array_layers: 1,
        },
        TextureDimension::D2,
        bytes,
        TextureFormat::Rgba16Float,
        RenderAssetUsages::RENDER_WORLD,
    )
}

/// A material whose environment roles this fills: the standalone material or the engine-lit
/// one (its extension's textures).
#[derive(Clone, Copy)]
enum Target {
    Standalone(AssetId<ShadeloomMaterial>),
    Lit(AssetId<ShadeloomLitMaterial>),
}

/// The (binding, role) pairs of `compiled`'s environment roles that are still unset.
fn unset_roles(compiled: &ShadeloomCompiled) -> Vec<(String, Role)> {
    compiled
        .unset_textures()
        .filter_map(|(name, t)| Some((name.to_string(), Role::of(&t.source, t.dimension)?)))
        .collect()
}

/// Sets each of `missing` that `roles` has, with the sampler its binding asks for.
fn set_roles(
    compiled: &mut ShadeloomCompiled,
    missing: Vec<(String, Role)>,
    roles: &Roles,
    images: &mut Assets<Image>,
) {
    for (binding, role) in missing {
        let Some(handle) = roles.get(role).cloned() else {
            continue;
        };
        if let Some(mut image) = images.get_mut(&handle) {
            image.sampler = ImageSampler::Descriptor(compiled.sampler(&binding));
        }
        compiled
            .set_texture(&binding, handle)
            .expect("the binding is the material's");
    }
}

/// Fills every unset `@environment` (cube or 2D), `@irradiance`, `@specular`, `@specular_ggx`
/// and `@dfg` texture of every [`ShadeloomMaterial`] and of every engine-lit
/// [`ShadeloomLitMaterial`]'s extension (whose slots are 2D: its 2D `@environment` and `@dfg`)
/// from the scene's `EnvironmentMapLight`: that of the camera with the lowest `Camera::order`
/// that has one (one environment for every material, whichever camera draws it; a texture the
/// app set stays). The roles are made once per light (its two images and intensity) when both
/// images have loaded, with their CPU data (an image loaded with
/// `RenderAssetUsages::RENDER_WORLD` only has none, and is skipped with a warning);
/// `@specular` and the 2D `@environment` a few frames later, when their bake is done.
pub(crate) fn fill_environment_roles(
    cameras: Query<(&Camera, &EnvironmentMapLight, Option<&Exposure>)>,
    mut images: ResMut<Assets<Image>>,
    mut materials: ResMut<Assets<ShadeloomMaterial>>,
    mut lit: ResMut<Assets<ShadeloomLitMaterial>>,
    mut roles: Local<Roles>,
    mut warned: Local<bool>,
) {
    let Some((_, light, exposure)) = cameras.iter().min_by_key(|(c, _, _)| c.order) else {
        return;
    };
    let scale = light.intensity * exposure.copied().unwrap_or_default().exposure();
    let key = (
        light.diffuse_map.id(),
        light.specular_map.id(),
        scale.to_bits(),
    );
    if roles.made_from != Some(key) {
        let (Some(diffuse), Some(specular)) = (
            images.get(&light.diffuse_map),
            images.get(&light.specular_map),
        ) else {
            return;
        };
        let (Some((dsize, dlevels)), Some((ssize, slevels))) =
            (cube_levels(diffuse), cube_levels(specular))
        else {
            if !*warned {
                warn!(
                    "shadeloom: the EnvironmentMapLight's images have no RGBA16F / RGBA32F CPU \
                     data; the materials' environment roles stay unset"
                );
                *warned = true;
            }
            return;
        };
        let irradiance = cube_image(dsize, &dlevels[..1], scale * std::f32::consts::PI);
        let specular_ggx = cube_image(ssize, &slevels, scale);
        let environment = cube_image(ssize, &slevels[..1], scale);
        let bake_source = match bake_source(ssize, &slevels[0], scale) {
            Ok(cube) => Some(cube),
            Err(e) => {
                error!("shadeloom: {e}; @specular and the 2D @environment stay unset");
                None
            }
        };
        *roles = Roles {
            made_from: Some(key),
            irradiance: images.add(irradiance),
            specular_ggx: images.add(specular_ggx),
            environment: images.add(environment),
            dfg: images.add(dfg_image()),
            bake_source,
            ..default()
        };
    }
    roles.poll_bake(&mut images);
    // Only the materials with a role left unset are touched (`get_mut` re-prepares them).
    let unset: Vec<(Target, Vec<(String, Role)>)> = materials
        .iter()
        .map(|(id, m)| (Target::Standalone(id), unset_roles(m)))
        .chain(
            lit.iter()
                .map(|(id, m)| (Target::Lit(id), unset_roles(&m.extension))),
        )
        .filter(|(_, missing)| !missing.is_empty())
        .collect();
    let baked = |(_, role): &(String, Role)| matches!(role, Role::Specular | Role::Equirect);
    if unset.iter().any(|(_, missing)| missing.iter().any(baked)) {
        roles.start_bake();
    }
    for (target, missing) in unset {
        // A material waiting for the bake only is left alone until it is done.
        if missing.iter().all(|(_, role)| roles.get(*role).is_none()) {
            continue;
        }
        match target {
            Target::Standalone(id) => {
                if let Some(mut material) = materials.get_mut(id) {
                    set_roles(&mut material, missing, &roles, &mut images);
                }
            }
            Target::Lit(id) => {
                if let Some(mut material) = lit.get_mut(id) {
                    set_roles(&mut material.extension, missing, &roles, &mut images);
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn our_axes_are_an_involution() {
        for face in 0..6 {
            for y in 0..4 {
                for x in 0..4 {
                    let (f, sx, sy) = to_our_axes(face, x, y, 4);
                    assert_eq!(to_our_axes(f, sx, sy, 4), (face, x, y));
                }
            }
        }
    }
}
