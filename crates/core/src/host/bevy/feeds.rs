//! What Bevy's mesh vertex shader hands the `bevy` hosts' fragment: the `Surface` fields its
//! `VertexOutput` and view fill, and the mesh attribute and shader def each needs.

/// How the fragment fills each `Surface` field from Bevy's values, and what the mesh must
/// carry for it: the `VertexOutput` field is there only under the shader def that Bevy's
/// mesh pipeline sets when the mesh has that attribute.
pub struct SurfaceFeed {
    /// The body's `Surface` field (the reflection's `surface`).
    pub field: &'static str,
    /// WGSL over `mesh` (the `VertexOutput`) and the imported `view`.
    pub value: &'static str,
    /// `(VertexOutput location, shader def, Bevy mesh attribute)`, for interpolated fields
    /// that not every mesh has.
    pub needs: Option<(u32, &'static str, &'static str)>,
}

pub const SURFACE_FEEDS: &[SurfaceFeed] = &[
    SurfaceFeed {
        field: "world_position",
        value: "mesh.world_position.xyz",
        needs: None,
    },
    SurfaceFeed {
        field: "world_normal",
        value: "mesh.world_normal",
        needs: None,
    },
    SurfaceFeed {
        field: "world_tangent",
        value: "mesh.world_tangent",
        needs: Some((4, "VERTEX_TANGENTS", "Mesh::ATTRIBUTE_TANGENT")),
    },
    SurfaceFeed {
        field: "uv",
        value: "mesh.uv",
        needs: Some((2, "VERTEX_UVS_A", "Mesh::ATTRIBUTE_UV_0")),
    },
    SurfaceFeed {
        field: "second_uv",
        value: "mesh.uv_b",
        needs: Some((3, "VERTEX_UVS_B", "Mesh::ATTRIBUTE_UV_1")),
    },
    SurfaceFeed {
        field: "color",
        value: "mesh.color",
        needs: Some((5, "VERTEX_COLORS", "Mesh::ATTRIBUTE_COLOR")),
    },
    SurfaceFeed {
        field: "camera_position",
        value: "vec4<f32>(view.world_position, 1.0)",
        needs: None,
    },
    SurfaceFeed {
        field: "view",
        value: "view.view_from_world",
        needs: None,
    },
];
