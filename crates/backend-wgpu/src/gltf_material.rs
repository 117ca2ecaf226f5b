//! A glTF asset's own material on the GPU: the assets crate reads it
//! (`shadeloom_assets::mesh::gltf_material`: `@mesh.*` textures with their samplers, factors and
//! texture parameters, `doubleSided`); [`GltfMaterialUpload`] uploads the textures under their
//! roles, with the asset's samplers, and writes the values into a material's uniforms.

use crate::error::RenderError;
use crate::material::{GpuMaterial, TextureResources};
use crate::renderer::Renderer;
use shadeloom_assets::TextureData;
use shadeloom_assets::mesh::gltf_material::{GltfMaterial, GltfSampler, MESH_TEXTURES};
use shadeloom_core::{FilterMode, WrapMode};

/// What the back end does with a [`GltfMaterial`] (a trait because the type is the assets
/// crate's).
pub trait GltfMaterialUpload {
    /// Makes every `@mesh.*` role resolve: the asset's textures with their samplers, 1x1
    /// defaults for the slots it leaves empty.
    fn register(
        &self,
        renderer: &Renderer,
        resources: &mut TextureResources,
    ) -> Result<(), RenderError>;

    /// Writes [`GltfMaterial::values`] into the fields `material` has; a vec4 factor feeds a
    /// vec3 field with its first three components.
    fn apply(&self, material: &mut GpuMaterial) -> Result<(), RenderError>;
}

impl GltfMaterialUpload for GltfMaterial {
    fn register(
        &self,
        renderer: &Renderer,
        resources: &mut TextureResources,
    ) -> Result<(), RenderError> {
        for ((role, srgb, default), texture) in MESH_TEXTURES.iter().zip(&self.textures) {
            match texture {
                Some(t) => {
                    let gpu = renderer.upload_texture(&t.data, role)?;
                    resources.insert_with_sampler(*role, gpu, sampler_descriptor(&t.sampler));
                }
                None => {
                    let gpu = renderer
                        .upload_texture(&TextureData::solid(1, 1, 1, *default, *srgb), role)?;
                    resources.insert(*role, gpu);
                }
            }
        }
        Ok(())
    }

    fn apply(&self, material: &mut GpuMaterial) -> Result<(), RenderError> {
        for (name, value) in self.values() {
            let Some(field) = material.reflection().uniform(&name) else {
                continue;
            };
            let n = field.ty.float_count().min(value.len());
            material.set_param(&name, &value[..n])?;
        }
        Ok(())
    }
}

/// The GPU sampler of a glTF sampler (`w` clamps: glTF textures are 2D).
pub fn sampler_descriptor(sampler: &GltfSampler) -> wgpu::SamplerDescriptor<'static> {
    let wrap = |w: WrapMode| match w {
        WrapMode::ClampToEdge => wgpu::AddressMode::ClampToEdge,
        WrapMode::MirrorRepeat => wgpu::AddressMode::MirrorRepeat,
        WrapMode::Repeat => wgpu::AddressMode::Repeat,
    };
    let filter = |f: FilterMode| match f {
        FilterMode::Nearest => wgpu::FilterMode::Nearest,
        FilterMode::Linear => wgpu::FilterMode::Linear,
    };
    wgpu::SamplerDescriptor {
        label: Some("glTF sampler"),
        address_mode_u: wrap(sampler.wrap_u),
        address_mode_v: wrap(sampler.wrap_v),
        address_mode_w: wgpu::AddressMode::ClampToEdge,
        mag_filter: filter(sampler.mag_filter),
        min_filter: filter(sampler.min_filter),
        mipmap_filter: match sampler.mipmap_filter {
            FilterMode::Nearest => wgpu::MipmapFilterMode::Nearest,
            FilterMode::Linear => wgpu::MipmapFilterMode::Linear,
        },
        ..Default::default()
    }
}
