//! [`ShadeloomMaterial`]'s bind group, laid out from the reflection at run time: the derive
//! fixes one layout per Rust type, and every shadeloom graph has its own.
//!
//! Bevy asks `build_bind_group` first; this answers `CreateBindGroupDirectly`, and Bevy then
//! calls `as_bind_group`, which builds the group against this material's own layout (the one
//! `Material::specialize` puts into the pipeline, cached by descriptor in the pipeline cache).

use crate::{BindGroupLayoutDescriptorKey, ShadeloomKey, ShadeloomMaterial};
use bevy::asset::Handle;
use bevy::ecs::system::SystemParamItem;
use bevy::ecs::system::lifetimeless::SRes;
use bevy::image::Image;
use bevy::render::material_bind_groups::FallbackBuffer;
use bevy::render::render_asset::RenderAssets;
use bevy::render::render_resource::BindGroupBuilder;
use bevy::render::render_resource::{
    AsBindGroup, AsBindGroupError, BindGroupEntry, BindGroupLayout, BindGroupLayoutDescriptor,
    BindGroupLayoutEntry, BindingResources, BindingType, BufferBindingType, BufferInitDescriptor,
    BufferSize, BufferUsages, OwnedBindingResource, PipelineCache, PreparedBindGroup,
    SamplerBindingType, ShaderStages, TextureSampleType, TextureViewDimension,
};
use bevy::render::renderer::RenderDevice;
use bevy::render::storage::GpuShaderBuffer;
use bevy::render::texture::GpuImage;
use shadeloom_core::TextureDimension;
use shadeloom_core::host::bevy::{BevyBinding, BevyBindingKind};

/// The layout entries of `layout`: every binding visible to both stages (a material with a
/// vertex stage of its own passes them all to its vertex function, core's function shape).
pub(crate) fn layout_entries(layout: &[BevyBinding]) -> Vec<BindGroupLayoutEntry> {
    layout
        .iter()
        .map(|b| BindGroupLayoutEntry {
            binding: b.binding,
            visibility: ShaderStages::VERTEX_FRAGMENT,
            ty: match &b.kind {
                BevyBindingKind::Uniform { size } => BindingType::Buffer {
                    ty: BufferBindingType::Uniform,
                    has_dynamic_offset: false,
                    min_binding_size: BufferSize::new(*size),
                },
                BevyBindingKind::Texture { dimension, .. } => BindingType::Texture {
                    sample_type: TextureSampleType::Float { filterable: true },
                    view_dimension: view_dimension(*dimension),
                    multisampled: false,
                },
                BevyBindingKind::Sampler { .. } => {
                    BindingType::Sampler(SamplerBindingType::Filtering)
                }
                BevyBindingKind::VertexLights { size } => BindingType::Buffer {
                    ty: BufferBindingType::Uniform,
                    has_dynamic_offset: false,
                    min_binding_size: BufferSize::new(*size),
                },
            },
            count: None,
        })
        .collect()
}

pub(crate) fn view_dimension(d: TextureDimension) -> TextureViewDimension {
    match d {
        TextureDimension::D2 => TextureViewDimension::D2,
        TextureDimension::Cube => TextureViewDimension::Cube,
    }
}

impl AsBindGroup for ShadeloomMaterial {
    type Data = ShadeloomKey;
    type Param = SRes<RenderAssets<GpuImage>>;

    fn label() -> &'static str {
        "shadeloom_material"
    }

    fn bind_group_data(&self) -> ShadeloomKey {
        ShadeloomKey {
            shader: self.shader.clone(),
            layout: BindGroupLayoutDescriptorKey(layout_entries(&self.layout)),
            vertex_inputs: shadeloom_core::host::bevy::vertex::vertex_inputs(&self.reflection)
                .iter()
                .map(|i| i.location)
                .collect(),
        }
    }

    fn build_bind_group(
        &self,
        _layout: &BindGroupLayout,
        _render_device: &RenderDevice,
        _images: &mut SystemParamItem<'_, '_, Self::Param>,
        _force_no_bindless: bool,
        _output: &mut BindGroupBuilder,
    ) -> Result<(), AsBindGroupError> {
        Err(AsBindGroupError::CreateBindGroupDirectly)
    }

    fn as_bind_group(
        &self,
        _type_layout: &BindGroupLayoutDescriptor,
        render_device: &RenderDevice,
        pipeline_cache: &PipelineCache,
        _fallback_buffer: &FallbackBuffer,
        _shader_buffers: &RenderAssets<GpuShaderBuffer>,
        images: &mut SystemParamItem<'_, '_, Self::Param>,
    ) -> Result<PreparedBindGroup, AsBindGroupError> {
        let layout = pipeline_cache.get_bind_group_layout(&self.layout_descriptor());
        let owned = binding_resources(
            &self.layout,
            &self.uniforms,
            &self.vertex_lights,
            &self.textures,
            images,
            render_device,
        )?;
        let entries: Vec<BindGroupEntry> = owned
            .iter()
            .map(|(binding, resource)| BindGroupEntry {
                binding: *binding,
                resource: match resource {
                    OwnedBindingResource::Buffer(buffer) => buffer.as_entire_binding(),
                    OwnedBindingResource::TextureView(_, view) => {
                        bevy::render::render_resource::BindingResource::TextureView(view)
                    }
                    OwnedBindingResource::Sampler(_, sampler) => {
                        bevy::render::render_resource::BindingResource::Sampler(sampler)
                    }
                    // Only the three kinds above are built.
                    _ => unreachable!("shadeloom bind groups hold buffers, views and samplers"),
                },
            })
            .collect();
        let bind_group = render_device.create_bind_group(Self::label(), &layout, &entries);
        Ok(PreparedBindGroup {
            bindings: BindingResources(owned),
            bind_group,
        })
    }

    /// The type-level layout is empty: every material's own replaces it in `specialize`.
    fn bind_group_layout_entries(
        _render_device: &RenderDevice,
        _force_no_bindless: bool,
    ) -> Vec<BindGroupLayoutEntry> {
        Vec::new()
    }
}

/// The resource of each binding of `layout` (the standalone material's or the extension's):
/// the material block's bytes in a new uniform buffer, the vertex stage's lights likewise,
/// each texture's view and its image's sampler. A texture not yet set, or not yet on the GPU,
/// asks Bevy to retry next frame.
pub(crate) fn binding_resources(
    layout: &[BevyBinding],
    uniforms: &[u8],
    vertex_lights: &[u8],
    textures: &[(String, Option<Handle<Image>>)],
    images: &RenderAssets<GpuImage>,
    render_device: &RenderDevice,
) -> Result<Vec<(u32, OwnedBindingResource)>, AsBindGroupError> {
    let image = |name: &str| {
        textures
            .iter()
            .find(|(n, _)| n == name)
            .and_then(|(_, handle)| handle.as_ref())
            .and_then(|handle| images.get(handle))
            .ok_or(AsBindGroupError::RetryNextUpdate)
    };
    let mut owned = Vec::with_capacity(layout.len());
    for b in layout {
        let resource = match &b.kind {
            BevyBindingKind::Uniform { .. } => OwnedBindingResource::Buffer(
                render_device.create_buffer_with_data(&BufferInitDescriptor {
                    label: Some("shadeloom_material_block"),
                    contents: uniforms,
                    usage: BufferUsages::UNIFORM | BufferUsages::COPY_DST,
                }),
            ),
            BevyBindingKind::VertexLights { size } => {
                let mut bytes = vertex_lights.to_vec();
                bytes.resize(*size as usize, 0);
                OwnedBindingResource::Buffer(render_device.create_buffer_with_data(
                    &BufferInitDescriptor {
                        label: Some("shadeloom_vertex_lights"),
                        contents: &bytes,
                        usage: BufferUsages::UNIFORM,
                    },
                ))
            }
            BevyBindingKind::Texture { dimension, .. } => OwnedBindingResource::TextureView(
                view_dimension(*dimension),
                image(&b.wgsl_name)?.texture_view.clone(),
            ),
            BevyBindingKind::Sampler { texture_binding } => {
                let texture = layout
                    .iter()
                    .find(|t| t.binding == *texture_binding)
                    .ok_or(AsBindGroupError::RetryNextUpdate)?;
                OwnedBindingResource::Sampler(
                    SamplerBindingType::Filtering,
                    image(&texture.wgsl_name)?.sampler.clone(),
                )
            }
        };
        owned.push((b.binding, resource));
    }
    Ok(owned)
}
