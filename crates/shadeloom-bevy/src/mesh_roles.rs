//! The engine-lit extension's `@mesh.*` roles (`@mesh.base_color`, `@mesh.normal`,
//! `@mesh.occlusion`, `@mesh.metallic_roughness`, `@mesh.emissive`: a glTF asset's own
//! material where the wgpu back end draws one, `shadeloom_assets::mesh::gltf_material`) from
//! the `StandardMaterial` the extension extends: its `base_color_texture`,
//! `normal_map_texture`, `occlusion_texture`, `metallic_roughness_texture` and
//! `emissive_texture` (Bevy's glTF loader fills those from the same glTF slots, with the same
//! channel conventions: occlusion in R, roughness in G, metallic in B). A slot the
//! StandardMaterial leaves empty reads glTF's default, as the wgpu back end's does: a 1 x 1
//! image of `MESH_TEXTURES`' texel (flat normal, white elsewhere). The image keeps its own
//! sampler and colour space (the asset's, whatever the binding says, as in the wgpu back end).
//!
//! The standalone `ShadeloomMaterial` has no StandardMaterial to read: its `@mesh.*` stay the
//! app's to set.

use crate::ShadeloomLitMaterial;
use crate::compiled::ShadeloomCompiled;
use bevy::asset::RenderAssetUsages;
use bevy::prelude::*;
use bevy::render::render_resource::{Extent3d, TextureDimension, TextureFormat};
use shadeloom_assets::mesh::gltf_material::MESH_TEXTURES;
use std::collections::HashMap;

/// The StandardMaterial's texture for `@mesh.<slot>`; `None` for a role glTF has no slot for.
fn standard_texture(base: &StandardMaterial, role: &str) -> Option<Option<Handle<Image>>> {
    Some(
        match role {
            "@mesh.base_color" => &base.base_color_texture,
            "@mesh.normal" => &base.normal_map_texture,
            "@mesh.occlusion" => &base.occlusion_texture,
            "@mesh.metallic_roughness" => &base.metallic_roughness_texture,
            "@mesh.emissive" => &base.emissive_texture,
            _ => return None,
        }
        .clone(),
    )
}

/// glTF's default for `role` as a 1 x 1 image (sRGB where the role is colour).
fn default_image(role: &str) -> Option<Image> {
    let (_, srgb, texel) = MESH_TEXTURES.iter().find(|(r, _, _)| *r == role)?;
    let bytes = texel.map(|v| (v * 255.0).round() as u8).to_vec();
    Some(Image::new(
        Extent3d {
            width: 1,
            height: 1,
            depth_or_array_layers: 1,
        },
        TextureDimension::D2,
        bytes,
        if *srgb {
            TextureFormat::Rgba8UnormSrgb
        } else {
            TextureFormat::Rgba8Unorm
        },
        RenderAssetUsages::RENDER_WORLD,
    ))
}

/// The unset `@mesh.*` bindings of `compiled` and their roles.
fn unset_mesh_roles(compiled: &ShadeloomCompiled) -> Vec<(String, String)> {
    compiled
        .unset_textures()
        .filter(|(_, t)| t.source.starts_with("@mesh."))
        .map(|(name, t)| (name.to_string(), t.source.clone()))
        .collect()
}

/// Fills every unset `@mesh.*` texture of every [`ShadeloomLitMaterial`]'s extension from its
/// StandardMaterial (module docs); a role glTF has no slot for is logged once and stays unset
/// (the material is then not drawn).
pub(crate) fn fill_mesh_roles(
    mut images: ResMut<Assets<Image>>,
    mut materials: ResMut<Assets<ShadeloomLitMaterial>>,
    mut defaults: Local<HashMap<String, Handle<Image>>>,
    mut warned: Local<Vec<String>>,
) {
    let mut unset = Vec::new();
    for (id, m) in materials.iter() {
        let mut known = Vec::new();
        for (binding, role) in unset_mesh_roles(&m.extension) {
            if standard_texture(&m.base, &role).is_some() {
                known.push((binding, role));
            } else if !warned.contains(&role) {
                warn!(
                    "shadeloom: `{role}` (texture `{binding}` of `{}`) is no glTF material \
                     slot; the material is not drawn until it is set",
                    m.extension.name
                );
                warned.push(role);
            }
        }
        if !known.is_empty() {
            unset.push((id, known));
        }
    }
    for (id, missing) in unset {
        let Some(mut material) = materials.get_mut(id) else {
            continue;
        };
        for (binding, role) in missing {
            let image = match standard_texture(&material.base, &role).flatten() {
                Some(handle) => handle,
                None => defaults
                    .entry(role.clone())
                    .or_insert_with(|| {
                        images.add(default_image(&role).expect("MESH_TEXTURES has every slot"))
                    })
                    .clone(),
            };
            material
                .extension
                .set_texture(&binding, image)
                .expect("the binding is the material's");
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_gltf_slot_has_a_standard_texture_and_a_default() {
        let base = StandardMaterial::default();
        for (role, _, _) in MESH_TEXTURES {
            assert_eq!(standard_texture(&base, role), Some(None), "{role}");
            let image = default_image(role).unwrap();
            assert_eq!(image.data.as_ref().unwrap().len(), 4);
        }
        assert_eq!(standard_texture(&base, "@mesh.sheen"), None);
        let normal = default_image("@mesh.normal").unwrap();
        assert_eq!(normal.data.unwrap(), vec![128, 128, 255, 255]);
        assert_eq!(normal.texture_descriptor.format, TextureFormat::Rgba8Unorm);
    }
}
