//! The engine-lit material: [`ShadeloomExtension`], a `MaterialExtension` of Bevy's
//! `StandardMaterial` compiled from a `.ron` file with core's `bevy-lit` host. Its fragment is
//! Bevy's own PBR fragment with the material's outputs (normal, uv, occlusion, base colour,
//! ...) written into `PbrInput`, so Bevy lights it: every light kind with shadows, fog, the
//! environment map, SSAO. Bevy's prepass and shadow passes run the StandardMaterial's own
//! shaders over the same bind group.
//!
//! One Rust type serves every graph. `ExtendedMaterial` lays out its bind group once per type
//! (from `AsBindGroup::bind_group_layout_entries`, which has no material to ask), so the
//! extension's part of it is fixed: the material block at binding 100, four 2D texture and
//! sampler slots from 101 (`shadeloom_core::host::bevy_lit::extension_layout` puts each
//! graph's bindings there; empty slots get Bevy's fallback image). The pipeline key must be
//! `Copy` (`CombinedBindGroupData` is `repr(packed)`), so it carries the shader's `AssetId`,
//! and `specialize` finds the handle in [`shader_handles`].

use crate::LoadError;
use crate::bind_group::binding_resources;
use crate::compiled::{CompiledAsset, ShadeloomCompiled, ShadeloomLoader};
use bevy::ecs::system::SystemParamItem;
use bevy::ecs::system::lifetimeless::SRes;
use bevy::mesh::MeshVertexBufferLayoutRef;
use bevy::pbr::{
    ExtendedMaterial, MaterialExtension, MaterialExtensionKey, MaterialExtensionPipeline,
};
use bevy::prelude::*;
use bevy::render::render_asset::RenderAssets;
use bevy::render::render_resource::{
    AsBindGroup, AsBindGroupError, BindGroupBuilder, BindGroupLayout, BindGroupLayoutEntry,
    BindingType, BufferBindingType, BufferInitDescriptor, BufferUsages, OwnedBindingResource,
    RenderPipelineDescriptor, SamplerBindingType, ShaderStages, SpecializedMeshPipelineError,
    TextureSampleType, TextureViewDimension, UnpreparedBindingResource,
};
use bevy::render::renderer::RenderDevice;
use bevy::render::texture::{FallbackImage, GpuImage};
use bevy::shader::Shader;
use shadeloom_core::host::bevy::BevyBinding;
use shadeloom_core::host::bevy_lit::{
    EXTENSION_BINDING_BASE, EXTENSION_TEXTURE_SLOTS, extension_layout, extension_texture_binding,
};
use std::collections::HashMap;
use std::sync::{Mutex, OnceLock};

/// Bevy's StandardMaterial with a shadeloom extension: what a mesh draws with
/// (`MeshMaterial3d<ShadeloomLitMaterial>`).
pub type ShadeloomLitMaterial = ExtendedMaterial<StandardMaterial, ShadeloomExtension>;

/// A `.ron` shadeloom material compiled for Bevy's PBR lighting (core's `bevy-lit` host): the
/// `extension` of an [`ExtendedMaterial`] over a `StandardMaterial`. It dereferences to its
/// [`ShadeloomCompiled`] (`set`, `set_texture`, `sampler`; the reflection's `slots` say which
/// output feeds which `PbrInput` field).
#[derive(Asset, TypePath, Clone, Debug, Deref, DerefMut)]
pub struct ShadeloomExtension {
    pub compiled: ShadeloomCompiled,
}

impl From<ShadeloomCompiled> for ShadeloomExtension {
    fn from(compiled: ShadeloomCompiled) -> Self {
        Self { compiled }
    }
}

impl CompiledAsset for ShadeloomExtension {
    const HOST: &'static str = "bevy-lit";
    /// The extension's fixed slots from binding 100 up; a cube texture or a fifth texture is an
    /// error naming the node.
    fn layout(compiled: &shadeloom_core::CompiledMaterial) -> Result<Vec<BevyBinding>, LoadError> {
        Ok(extension_layout(compiled)?)
    }
}

/// Loads `.ron` shadeloom materials as [`ShadeloomExtension`]s
/// (`assets.load::<ShadeloomExtension>`; the same files load as standalone-lit
/// [`crate::ShadeloomMaterial`]s with that type).
pub type ShadeloomExtensionLoader = ShadeloomLoader<ShadeloomExtension>;

/// The extension's pipeline key: its shader (see the module docs for why an id).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct ShadeloomExtensionKey {
    pub shader: AssetId<Shader>,
}

/// Every extension shader's handle by id, for `specialize`. One entry per loaded file, kept
/// while the app runs.
fn shader_handles() -> &'static Mutex<HashMap<AssetId<Shader>, Handle<Shader>>> {
    static HANDLES: OnceLock<Mutex<HashMap<AssetId<Shader>, Handle<Shader>>>> = OnceLock::new();
    HANDLES.get_or_init(Default::default)
}

/// The extension's fixed layout: the material block and every texture slot, fragment-visible.
fn extension_layout_entries() -> Vec<BindGroupLayoutEntry> {
    let mut entries = vec![BindGroupLayoutEntry {
        binding: EXTENSION_BINDING_BASE,
        visibility: ShaderStages::FRAGMENT,
        // Each graph's block has its own size.
        ty: BindingType::Buffer {
            ty: BufferBindingType::Uniform,
            has_dynamic_offset: false,
            min_binding_size: None,
        },
        count: None,
    }];
    for slot in 0..EXTENSION_TEXTURE_SLOTS {
        let texture = extension_texture_binding(slot);
        entries.push(BindGroupLayoutEntry {
            binding: texture,
            visibility: ShaderStages::FRAGMENT,
            ty: BindingType::Texture {
                sample_type: TextureSampleType::Float { filterable: true },
                view_dimension: TextureViewDimension::D2,
                multisampled: false,
            },
            count: None,
        });
        entries.push(BindGroupLayoutEntry {
            binding: texture + 1,
            visibility: ShaderStages::FRAGMENT,
            ty: BindingType::Sampler(SamplerBindingType::Filtering),
            count: None,
        });
    }
    entries
}

/// A material without parameters still binds a block: WGSL's smallest uniform struct.
const EMPTY_BLOCK: [u8; 16] = [0; 16];

impl AsBindGroup for ShadeloomExtension {
    type Data = ShadeloomExtensionKey;
    type Param = (SRes<RenderAssets<GpuImage>>, SRes<FallbackImage>);

    fn label() -> &'static str {
        "shadeloom_extension"
    }

    fn bind_group_data(&self) -> ShadeloomExtensionKey {
        shader_handles()
            .lock()
            .unwrap_or_else(|poisoned| poisoned.into_inner())
            .entry(self.shader.id())
            .or_insert_with(|| self.shader.clone());
        ShadeloomExtensionKey {
            shader: self.shader.id(),
        }
    }

    fn build_bind_group(
        &self,
        _layout: &BindGroupLayout,
        render_device: &RenderDevice,
        (images, fallback): &mut SystemParamItem<'_, '_, Self::Param>,
        _force_no_bindless: bool,
        output: &mut BindGroupBuilder,
    ) -> Result<(), AsBindGroupError> {
        let owned = binding_resources(
            &self.layout,
            &self.uniforms,
            &[],
            &self.textures,
            images,
            render_device,
        )?;
        let bound = |binding: u32| owned.iter().any(|(b, _)| *b == binding);
        let mut resources: Vec<(u32, UnpreparedBindingResource)> = Vec::new();
        if !bound(EXTENSION_BINDING_BASE) {
            resources.push((
                EXTENSION_BINDING_BASE,
                UnpreparedBindingResource::Buffer(render_device.create_buffer_with_data(
                    &BufferInitDescriptor {
                        label: Some("shadeloom_empty_block"),
                        contents: &EMPTY_BLOCK,
                        usage: BufferUsages::UNIFORM,
                    },
                )),
            ));
        }
        for slot in 0..EXTENSION_TEXTURE_SLOTS {
            let texture = extension_texture_binding(slot);
            if !bound(texture) {
                resources.push((
                    texture,
                    UnpreparedBindingResource::TextureView(
                        TextureViewDimension::D2,
                        fallback.d2.texture_view.clone(),
                    ),
                ));
                resources.push((
                    texture + 1,
                    UnpreparedBindingResource::Sampler(
                        SamplerBindingType::Filtering,
                        fallback.d2.sampler.clone(),
                    ),
                ));
            }
        }
        for (binding, resource) in owned {
            let unprepared = match resource {
                OwnedBindingResource::Buffer(buffer) => UnpreparedBindingResource::Buffer(buffer),
                OwnedBindingResource::TextureView(dimension, view) => {
                    UnpreparedBindingResource::TextureView(dimension, view)
                }
                OwnedBindingResource::Sampler(kind, sampler) => {
                    UnpreparedBindingResource::Sampler(kind, sampler)
                }
                // `binding_resources` builds only the three kinds above.
                _ => unreachable!("shadeloom bind groups hold buffers, views and samplers"),
            };
            resources.push((binding, unprepared));
        }
        output.binding_resources.0.extend(resources);
        Ok(())
    }

    fn bind_group_layout_entries(
        _render_device: &RenderDevice,
        _force_no_bindless: bool,
    ) -> Vec<BindGroupLayoutEntry> {
        extension_layout_entries()
    }
}

impl MaterialExtension for ShadeloomExtension {
    /// The forward pass draws with the material's own fragment shader. Bevy builds its
    /// prepass, deferred and shadow pipelines with the label `prepass_pipeline`
    /// (bevy_pbr 0.20.1 `prepass/mod.rs`); those keep the StandardMaterial's shaders.
    fn specialize(
        _pipeline: &MaterialExtensionPipeline,
        descriptor: &mut RenderPipelineDescriptor,
        _layout: &MeshVertexBufferLayoutRef,
        key: MaterialExtensionKey<Self>,
    ) -> Result<(), SpecializedMeshPipelineError> {
        if descriptor.label.as_deref() == Some("prepass_pipeline") {
            return Ok(());
        }
        let handle = shader_handles()
            .lock()
            .unwrap_or_else(|poisoned| poisoned.into_inner())
            .get(&key.bind_group_data.shader)
            .cloned();
        if let (Some(fragment), Some(handle)) = (descriptor.fragment.as_mut(), handle) {
            fragment.shader = handle;
        }
        Ok(())
    }
}

/// A mesh drawn with a shadeloom extension over `base`: once the `.ron` has loaded, the plugin
/// adds `MeshMaterial3d<ShadeloomLitMaterial>` built from the two, and rebuilds it when the
/// file is edited (hot reload).
#[derive(Component, Clone, Debug)]
pub struct ShadeloomLit {
    pub base: StandardMaterial,
    pub extension: Handle<ShadeloomExtension>,
}

/// Gives each [`ShadeloomLit`] entity its material once the extension is loaded, and the
/// edited extension after a reload.
pub(crate) fn attach_lit_materials(
    mut commands: Commands,
    mut events: MessageReader<AssetEvent<ShadeloomExtension>>,
    extensions: Res<Assets<ShadeloomExtension>>,
    mut materials: ResMut<Assets<ShadeloomLitMaterial>>,
    pending: Query<(Entity, &ShadeloomLit), Without<MeshMaterial3d<ShadeloomLitMaterial>>>,
    drawn: Query<(&ShadeloomLit, &MeshMaterial3d<ShadeloomLitMaterial>)>,
) {
    for (entity, lit) in &pending {
        if let Some(extension) = extensions.get(&lit.extension) {
            let material = materials.add(ExtendedMaterial {
                base: lit.base.clone(),
                extension: extension.clone(),
            });
            commands.entity(entity).insert(MeshMaterial3d(material));
        }
    }
    for event in events.read() {
        let AssetEvent::Modified { id } = event else {
            continue;
        };
        let Some(extension) = extensions.get(*id) else {
            continue;
        };
        for (lit, material) in &drawn {
            if lit.extension.id() == *id
                && let Some(mut material) = materials.get_mut(&material.0)
            {
                material.extension = extension.clone();
            }
        }
    }
}
