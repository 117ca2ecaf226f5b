//! shadeloom materials in Bevy 0.20: a `.ron` material file is a Bevy asset, in two ways.
//!
//! **Engine-lit** ([`ShadeloomExtension`], core's `bevy-lit` host): the material's outputs
//! (normal, uv, occlusion, base colour, emissive, metallic, roughness) feed Bevy's own
//! `PbrInput` and Bevy lights it, as a `MaterialExtension` of its `StandardMaterial`:
//!
//! ```ignore
//! commands.spawn((
//!     Mesh3d(meshes.add(Plane3d::default().mesh().build().with_generated_tangents().unwrap())),
//!     ShadeloomLit {
//!         base: StandardMaterial { base_color: Color::WHITE, ..default() },
//!         extension: assets.load("materials/brick_wall_lit.ron"),
//!     },
//! ));
//! ```
//!
//! The plugin adds `MeshMaterial3d<ShadeloomLitMaterial>` (`ExtendedMaterial<StandardMaterial,
//! ShadeloomExtension>`) once the file has loaded. An app that wants the material itself takes
//! the loaded extension from `Assets<ShadeloomExtension>` and adds `ExtendedMaterial { base,
//! extension }` to `Assets<ShadeloomLitMaterial>`.
//!
//! **Standalone-lit** ([`ShadeloomMaterial`], core's `bevy` host), for materials that bring
//! their own lighting model (Phong, the lecture's hemisphere, mirrors):
//!
//! ```ignore
//! App::new()
//!     .add_plugins((DefaultPlugins, shadeloom_bevy::ShadeloomPlugin))
//!     .add_systems(Startup, |mut commands: Commands, assets: Res<AssetServer>, mut meshes: ResMut<Assets<Mesh>>| {
//!         commands.spawn((
//!             Mesh3d(meshes.add(Sphere::new(1.0).mesh().uv(64, 32).with_generated_tangents().unwrap())),
//!             MeshMaterial3d::<ShadeloomMaterial>(assets.load("materials/brick_wall.ron")),
//!         ));
//!     });
//! ```
//!
//! [`ShadeloomLoader`] compiles the RON file with core's `bevy` host
//! (`shadeloom_core::host::bevy`): the WESL fragment shader becomes a labelled `Shader`
//! sub-asset, the reflection lays out the material bind group, the parameters' defaults fill
//! the material block, each 2D file texture is loaded with the sampler state the reflection
//! asks for (and given its mip chain once loaded where the sampling needs one, `src/mips.rs`),
//! and each generated `@` pattern is made (with mips where the reflection's
//! sampling needs them); the environment roles (`@irradiance`, `@specular`, `@specular_ggx`,
//! `@dfg`, `@environment` as a cube or a 2D equirect) come from the scene's
//! `EnvironmentMapLight` (`@specular` and the equirect baked off the frame, [`bake`]), for the
//! engine-lit extension too (its 2D `@environment` and `@dfg`), whose `@mesh.*` roles come from
//! the StandardMaterial it extends (src/mesh_roles.rs); the standalone material's `@mesh.*`
//! are the app's to set. A file loaded with [`ShadeloomSettings`]`{ occlusion_attribute: true }`
//! reads the per-vertex occlusion from the mesh's [`ATTRIBUTE_OCCLUSION`] in a vertex stage of
//! its own (`src/vertex.rs`). Editing the `.ron` file reloads it when Bevy's `file_watcher`
//! feature is on (this crate enables it), and the material is rebuilt with its new shader.
//!
//! One material type serves every graph although each has its own shader and bind group
//! layout: [`ShadeloomMaterial`]'s `AsBindGroup` impl is written by hand from the reflection
//! (the derive fixes a layout per Rust type), its bind-group data carries the shader and the
//! layout, and `Material::specialize` puts both into the pipeline.

pub mod bake;
mod bind_group;
mod compiled;
mod environment;
mod extension;
mod half;
mod hdri;
mod loader;
mod mesh_roles;
mod mips;
mod patterns;
mod vertex;
mod vertex_lights;

pub use compiled::{CompiledAsset, ShadeloomCompiled, ShadeloomLoader};

pub use extension::{
    ShadeloomExtension, ShadeloomExtensionKey, ShadeloomExtensionLoader, ShadeloomLit,
    ShadeloomLitMaterial,
};
pub use loader::{LoadError, sampler_descriptor};
pub use mips::MipFileTextures;
pub use vertex::{ATTRIBUTE_OCCLUSION, ShadeloomSettings};

use bevy::mesh::MeshVertexBufferLayoutRef;
use bevy::pbr::{Material, MaterialPipeline, MaterialPipelineKey, MaterialPlugin};
use bevy::prelude::*;
use bevy::render::render_resource::{
    BindGroupLayoutDescriptor, RenderPipelineDescriptor, SpecializedMeshPipelineError,
};
use bevy::shader::Shader;
use shadeloom_core::host;
use shadeloom_core::host::bevy::{BevyBinding, MATERIAL_BIND_GROUP};

/// Registers both materials (`MaterialPlugin`s for [`ShadeloomMaterial`] and
/// [`ShadeloomLitMaterial`]), their `.ron` loaders (the asset type picks which one runs) and
/// the system that gives [`ShadeloomLit`] meshes their material.
pub struct ShadeloomPlugin;

impl Plugin for ShadeloomPlugin {
    fn build(&self, app: &mut App) {
        app.add_plugins((
            MaterialPlugin::<ShadeloomMaterial>::default(),
            MaterialPlugin::<ShadeloomLitMaterial>::default(),
        ))
        .init_asset::<ShadeloomExtension>()
        .init_resource::<MipFileTextures>()
        .init_asset_loader::<ShadeloomLoader>()
        .init_asset_loader::<ShadeloomExtensionLoader>()
        .add_systems(
            Update,
            (
                extension::attach_lit_materials,
                environment::fill_environment_roles,
                mesh_roles::fill_mesh_roles,
                mips::mip_file_textures,
                vertex_lights::fill_vertex_lights,
            ),
        );
    }
}

/// A `.ron` material compiled with core's `bevy` host, drawn as a Bevy `Material` with its own
/// lighting. It dereferences to its [`ShadeloomCompiled`] (`material.set(..)`,
/// `material.set_texture(..)`, `material.sampler(..)`, `material.reflection`).
#[derive(Asset, TypePath, Clone, Debug, Deref, DerefMut)]
pub struct ShadeloomMaterial {
    pub compiled: ShadeloomCompiled,
}

impl From<ShadeloomCompiled> for ShadeloomMaterial {
    fn from(compiled: ShadeloomCompiled) -> Self {
        Self { compiled }
    }
}

impl CompiledAsset for ShadeloomMaterial {
    const HOST: &'static str = "bevy";
    /// The reflection's own numbering at group 3 (`shadeloom_core::host::bevy::layout`).
    fn layout(compiled: &shadeloom_core::CompiledMaterial) -> Result<Vec<BevyBinding>, LoadError> {
        Ok(host::bevy::layout(&compiled.reflection))
    }
}

impl ShadeloomMaterial {
    fn layout_descriptor(&self) -> BindGroupLayoutDescriptor {
        BindGroupLayoutDescriptor::new(
            "shadeloom_material",
            &bind_group::layout_entries(&self.layout),
        )
    }
}

/// What a pipeline for one material depends on: its shader, its bind group layout and, where
/// the shader has a vertex stage of its own, the shader locations of the mesh attributes it
/// reads (empty: Bevy's mesh vertex shader).
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub struct ShadeloomKey {
    pub shader: Handle<Shader>,
    pub layout: BindGroupLayoutDescriptorKey,
    pub vertex_inputs: Vec<u32>,
}

/// The layout's entries (the descriptor's `Hash` / `Eq`, without its label).
#[derive(Clone, Debug, PartialEq, Eq, Hash)]
pub struct BindGroupLayoutDescriptorKey(
    pub Vec<bevy::render::render_resource::BindGroupLayoutEntry>,
);

impl Material for ShadeloomMaterial {
    /// Core's body samples with implicit derivatives and knows nothing of Bevy's prepasses and
    /// shadow passes: this material draws in the main pass only.
    fn enable_prepass() -> bool {
        false
    }
    fn enable_shadows() -> bool {
        false
    }
    fn specialize(
        _pipeline: &MaterialPipeline,
        descriptor: &mut RenderPipelineDescriptor,
        layout: &MeshVertexBufferLayoutRef,
        key: MaterialPipelineKey<Self>,
    ) -> Result<(), SpecializedMeshPipelineError> {
        vertex::specialize_vertex(descriptor, layout, &key.bind_group_data)?;
        if let Some(fragment) = descriptor.fragment.as_mut() {
            fragment.shader = key.bind_group_data.shader.clone();
        }
        let group = MATERIAL_BIND_GROUP as usize;
        if descriptor.layout.len() > group {
            descriptor.layout[group] =
                BindGroupLayoutDescriptor::new("shadeloom_material", &key.bind_group_data.layout.0);
        }
        Ok(())
    }
}
