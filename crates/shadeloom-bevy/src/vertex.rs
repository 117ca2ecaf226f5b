//! The standalone material's own vertex stage: where core's `bevy` host writes one (the graph
//! has vertex-stage nodes, which then run per vertex, or reads the per-vertex occlusion;
//! `shadeloom_core::host::bevy::vertex`), the pipeline runs the shader's `vertex` entry point
//! instead of Bevy's mesh vertex shader, over a vertex buffer laid out for exactly the
//! attributes it reads. The occlusion is a mesh attribute of this crate's,
//! [`ATTRIBUTE_OCCLUSION`]; a material reads it only when loaded with
//! [`ShadeloomSettings::occlusion_attribute`] (a mesh without it is then not drawn: Bevy logs
//! the missing attribute).

use crate::ShadeloomKey;
use bevy::mesh::{MeshVertexAttribute, MeshVertexBufferLayoutRef, VertexAttributeDescriptor};
use bevy::prelude::*;
use bevy::render::render_resource::{
    RenderPipelineDescriptor, SpecializedMeshPipelineError, VertexFormat,
};
use serde::{Deserialize, Serialize};
use shadeloom_core::host::bevy::vertex::{OCCLUSION_LOCATION, VERTEX_ENTRY};

/// Per-vertex ambient occlusion (baked AO, 1 = unoccluded), one `f32` per vertex: what the
/// graph's occlusion attribute reads (`ao-modulate` with the vertex source, core's
/// `Builtin::OCCLUSION`). Insert it with `mesh.insert_attribute(ATTRIBUTE_OCCLUSION, values)`.
pub const ATTRIBUTE_OCCLUSION: MeshVertexAttribute = MeshVertexAttribute::new(
    "Shadeloom_Occlusion",
    0x5348_4c4f_4f43_4c01,
    VertexFormat::Float32,
);

/// How a `.ron` file loads (`asset_server.load_builder().with_settings(|s: &mut ShadeloomSettings|
/// s.occlusion_attribute = true).load(path)`).
#[derive(Debug, Clone, Copy, Default, Serialize, Deserialize)]
pub struct ShadeloomSettings {
    /// The meshes this material draws carry [`ATTRIBUTE_OCCLUSION`]: nodes that read the
    /// per-vertex occlusion keep it (off: they specialize without it, as for a mesh with no
    /// baked AO, or fail naming the node). The engine-lit extension has no place for it: a
    /// graph reading it fails to load there, naming the node.
    pub occlusion_attribute: bool,
}

/// The mesh attribute at shader location `location` of the host's vertex stage (Bevy's
/// locations, and the occlusion's).
fn attribute_at(location: u32) -> Option<VertexAttributeDescriptor> {
    let attribute = match location {
        0 => Mesh::ATTRIBUTE_POSITION,
        1 => Mesh::ATTRIBUTE_NORMAL,
        2 => Mesh::ATTRIBUTE_UV_0,
        3 => Mesh::ATTRIBUTE_UV_1,
        4 => Mesh::ATTRIBUTE_TANGENT,
        5 => Mesh::ATTRIBUTE_COLOR,
        OCCLUSION_LOCATION => ATTRIBUTE_OCCLUSION,
        _ => return None,
    };
    Some(attribute.at_shader_location(location))
}

/// Points the pipeline's vertex stage at the material's own `vertex` entry point and lays the
/// vertex buffer out for the attributes it reads; leaves Bevy's where the shader has none. A
/// mesh without one of them fails to specialize (Bevy logs which attribute is missing).
pub(crate) fn specialize_vertex(
    descriptor: &mut RenderPipelineDescriptor,
    layout: &MeshVertexBufferLayoutRef,
    key: &ShadeloomKey,
) -> Result<(), SpecializedMeshPipelineError> {
    if key.vertex_inputs.is_empty() {
        return Ok(());
    }
    let attributes: Vec<VertexAttributeDescriptor> = key
        .vertex_inputs
        .iter()
        .filter_map(|l| attribute_at(*l))
        .collect();
    descriptor.vertex.buffers = vec![layout.0.get_layout(&attributes)?];
    descriptor.vertex.shader = key.shader.clone();
    descriptor.vertex.entry_point = Some(VERTEX_ENTRY.into());
    Ok(())
}
