//! The `bevy` host's own vertex stage, written when Bevy's mesh vertex shader cannot feed the
//! body: the graph has vertex-stage nodes (the reflection's `vertex_function`: core's
//! function shape computes their outputs per vertex, as the standalone host's vertex stage
//! does, instead of per fragment) or reads the per-vertex occlusion, which Bevy's
//! `VertexOutput` has no field for.
//!
//! The shader then has an `@vertex fn vertex` of its own, written after bevy_pbr 0.20.1's
//! `render/mesh.wesl` (`get_world_from_local`, `mesh_position_local_to_world`,
//! `position_world_to_clip`, `mesh_normal_local_to_world`, `mesh_tangent_local_to_world`),
//! reading the mesh attributes at Bevy's locations plus the occlusion at
//! [`OCCLUSION_LOCATION`], and a `ShadeloomVertexOutput` (Bevy's field names, then the
//! occlusion and the varyings) the fragment takes instead of Bevy's `VertexOutput`. Bevy binds
//! its lights for the fragment stage only, so a vertex function whose surface reads lights gets
//! them from the material bind group instead: a uniform of its own, [`VERTEX_LIGHTS_VAR`] at
//! [`vertex_lights_binding`] (the frame record's four light slots, which the plugin fills each
//! frame from Bevy's lights, `crates/shadeloom-bevy/src/vertex_lights.rs`). Not
//! supported there: skinning, morph targets and compressed vertex attributes (Bevy's own
//! vertex shader's `SKINNED`, `MORPH_TARGETS`, `VERTEX_*_COMPRESSED`).

use super::{LIGHT_COUNT, LIGHTS_FIELD, SURFACE_FEEDS, SurfaceFeed};
use crate::frame::LIGHT_STRUCT;
use crate::reflect::Reflection;
use std::fmt::Write as _;

/// The vertex entry point's name (Bevy's own mesh vertex shader's).
pub const VERTEX_ENTRY: &str = "vertex";
/// The fragment's input when the host writes its vertex stage.
pub const VERTEX_OUTPUT: &str = "ShadeloomVertexOutput";
/// The shader location of the per-vertex occlusion attribute: after Bevy's own (position 0
/// to colour 5, joints 6 and 7). The plugin's `ATTRIBUTE_OCCLUSION` (`Float32`) goes there.
pub const OCCLUSION_LOCATION: u32 = 8;
/// The surface field the occlusion arrives in.
pub const OCCLUSION_FIELD: &str = "occlusion";
/// How the fragment fills the occlusion from the host's own vertex output.
pub const OCCLUSION_FEED: SurfaceFeed = SurfaceFeed {
    field: OCCLUSION_FIELD,
    value: "mesh.occlusion",
    needs: None,
};

/// The vertex stage's lights: the uniform's variable and struct (four `Light`s, the frame
/// record's slots).
pub const VERTEX_LIGHTS_VAR: &str = "shadeloom_vertex_lights";
pub const VERTEX_LIGHTS_STRUCT: &str = "ShadeloomVertexLights";

/// Whether the vertex stage reads lights: the graph has a vertex function and its surface reads
/// lights (the uniform [`VERTEX_LIGHTS_VAR`] is then bound).
pub fn reads_vertex_lights(r: &Reflection) -> bool {
    r.vertex_function.is_some() && r.surface.iter().any(|f| f.name == LIGHTS_FIELD)
}

/// The vertex lights' binding in the material bind group: after the reflection's own.
pub fn vertex_lights_binding(r: &Reflection) -> u32 {
    r.bindings.iter().map(|b| b.binding + 1).max().unwrap_or(1)
}

/// The vertex lights' struct and uniform at `binding` of the material bind group.
pub(super) fn write_vertex_lights(w: &mut String, binding: u32) {
    let _ = writeln!(
        w,
        "struct {VERTEX_LIGHTS_STRUCT} {{\n    lights: array<{LIGHT_STRUCT}, {LIGHT_COUNT}u>,\n}}\n\
         @group(constants::MATERIAL_BIND_GROUP) @binding({binding}) var<uniform> \
         {VERTEX_LIGHTS_VAR}: {VERTEX_LIGHTS_STRUCT};"
    );
}

/// One mesh attribute the vertex stage reads: the surface field it serves, the shader
/// location (Bevy's), the input field, its WGSL type, the output field and the Bevy mesh
/// attribute (`Mesh::ATTRIBUTE_*`, or the plugin's).
pub struct VertexInput {
    pub field: &'static str,
    pub location: u32,
    pub input: &'static str,
    pub ty: &'static str,
    pub output: &'static str,
    pub output_ty: &'static str,
    pub attribute: &'static str,
}

/// Every attribute the vertex stage can read, in location order. The position is always read.
pub const VERTEX_INPUTS: &[VertexInput] = &[
    VertexInput {
        field: "world_position",
        location: 0,
        input: "position",
        ty: "vec3<f32>",
        output: "world_position",
        output_ty: "vec4<f32>",
        attribute: "Mesh::ATTRIBUTE_POSITION",
    },
    VertexInput {
        field: "world_normal",
        location: 1,
        input: "normal",
        ty: "vec3<f32>",
        output: "world_normal",
        output_ty: "vec3<f32>",
        attribute: "Mesh::ATTRIBUTE_NORMAL",
    },
    VertexInput {
        field: "uv",
        location: 2,
        input: "uv",
        ty: "vec2<f32>",
        output: "uv",
        output_ty: "vec2<f32>",
        attribute: "Mesh::ATTRIBUTE_UV_0",
    },
    VertexInput {
        field: "second_uv",
        location: 3,
        input: "uv_b",
        ty: "vec2<f32>",
        output: "uv_b",
        output_ty: "vec2<f32>",
        attribute: "Mesh::ATTRIBUTE_UV_1",
    },
    VertexInput {
        field: "world_tangent",
        location: 4,
        input: "tangent",
        ty: "vec4<f32>",
        output: "world_tangent",
        output_ty: "vec4<f32>",
        attribute: "Mesh::ATTRIBUTE_TANGENT",
    },
    VertexInput {
        field: "color",
        location: 5,
        input: "color",
        ty: "vec4<f32>",
        output: "color",
        output_ty: "vec4<f32>",
        attribute: "Mesh::ATTRIBUTE_COLOR",
    },
    VertexInput {
        field: OCCLUSION_FIELD,
        location: OCCLUSION_LOCATION,
        input: "occlusion",
        ty: "f32",
        output: "occlusion",
        output_ty: "f32",
        attribute: "shadeloom_bevy::ATTRIBUTE_OCCLUSION",
    },
];

/// Whether the shader needs the host's own vertex stage (see the module docs).
pub fn has_vertex_stage(r: &Reflection) -> bool {
    r.vertex_function.is_some() || r.surface.iter().any(|f| f.name == OCCLUSION_FIELD)
}

/// The mesh attributes the host's vertex stage reads (empty without one), in location order:
/// the position and whatever the surface record needs.
pub fn vertex_inputs(r: &Reflection) -> Vec<&'static VertexInput> {
    if !has_vertex_stage(r) {
        return Vec::new();
    }
    VERTEX_INPUTS
        .iter()
        .filter(|i| i.location == 0 || r.surface.iter().any(|f| f.name == i.field))
        .collect()
}

/// The vertex stage's structs and entry point. `args` are the vertex function's arguments
/// (the output functions', over the record `surface`).
pub(super) fn write_vertex_stage(
    w: &mut String,
    r: &Reflection,
    feeds: &[&SurfaceFeed],
    args: &str,
) {
    let inputs = vertex_inputs(r);
    w.push_str("\nstruct ShadeloomVertex {\n    @builtin(instance_index) instance_index: u32,\n");
    for i in &inputs {
        let _ = writeln!(w, "    @location({}) {}: {},", i.location, i.input, i.ty);
    }
    let _ = writeln!(
        w,
        "}}\n\n// Bevy's VertexOutput field names, then the occlusion and the vertex-stage \
         nodes' outputs.\nstruct {VERTEX_OUTPUT} {{\n    @builtin(position) position: vec4<f32>,"
    );
    let mut location = 0;
    for i in &inputs {
        let _ = writeln!(
            w,
            "    @location({location}) {}: {},",
            i.output, i.output_ty
        );
        location += 1;
    }
    for v in &r.varyings {
        if r.vertex_function.is_some() {
            let _ = writeln!(w, "    @location({location}) {}: {},", v.name, v.ty.wgsl());
            location += 1;
        }
    }
    w.push_str("}\n\n");
    // bevy_pbr 0.20.1 render/mesh.wesl's vertex, without skinning, morphs or compression.
    let _ = writeln!(
        w,
        "@vertex\nfn {VERTEX_ENTRY}(vertex: ShadeloomVertex) -> {VERTEX_OUTPUT} {{
    var mesh: {VERTEX_OUTPUT};
    let world_from_local = bevy_pbr::render::mesh_functions::get_world_from_local(vertex.instance_index);
    mesh.world_position = bevy_pbr::render::mesh_functions::mesh_position_local_to_world(world_from_local, vec4<f32>(vertex.position, 1.0));
    mesh.position = bevy_pbr::render::view_transformations::position_world_to_clip(mesh.world_position.xyz);"
    );
    for i in &inputs {
        let value = match i.field {
            "world_position" => continue,
            "world_normal" => "bevy_pbr::render::mesh_functions::mesh_normal_local_to_world(\
                               vertex.normal, vertex.instance_index)"
                .to_string(),
            "world_tangent" => "bevy_pbr::render::mesh_functions::mesh_tangent_local_to_world(\
                                world_from_local, vertex.tangent, vertex.instance_index)"
                .to_string(),
            _ => format!("vertex.{}", i.input),
        };
        let _ = writeln!(w, "    mesh.{} = {value};", i.output);
    }
    if let Some(function) = &r.vertex_function {
        // The surface record per vertex: the same fill as the fragment's, over this
        // vertex's values; the lights from the material's own uniform (Bevy binds its lights
        // for the fragment stage only).
        if !r.surface.is_empty() {
            w.push_str("    var surface: Surface;\n");
        }
        for f in feeds.iter().filter(|f| f.field != LIGHTS_FIELD) {
            let _ = writeln!(w, "    surface.{} = {};", f.field, f.value);
        }
        if reads_vertex_lights(r) {
            let _ = writeln!(
                w,
                "    surface.{LIGHTS_FIELD} = {VERTEX_LIGHTS_VAR}.lights;"
            );
        }
        let _ = writeln!(w, "    let varyings = {function}({args});");
        for v in &r.varyings {
            let _ = writeln!(w, "    mesh.{0} = varyings.{0};", v.name);
        }
    }
    w.push_str("    return mesh;\n}\n");
}

/// The fragment's fill of the varyings and the occlusion from the host's vertex output.
pub(super) fn write_varying_fill(w: &mut String, r: &Reflection, surface_local: &str) {
    if r.vertex_function.is_some() {
        for v in &r.varyings {
            let _ = writeln!(w, "    {surface_local}.{0} = mesh.{0};", v.name);
        }
    }
}

/// Whether `field` is one the host's own vertex stage hands the fragment (a varying).
pub(super) fn is_varying(r: &Reflection, field: &str) -> bool {
    r.vertex_function.is_some() && r.varyings.iter().any(|v| v.name == field)
}

/// Whether Bevy's vertex stage can fill surface field `field` per vertex: what the mesh and
/// view give, the occlusion, and the lights (from [`VERTEX_LIGHTS_VAR`]: Bevy finds a
/// fragment's point and spot lights by its cluster, which a vertex has none of).
pub(super) fn fills_per_vertex(field: &str) -> bool {
    field == LIGHTS_FIELD
        || field == OCCLUSION_FIELD
        || SURFACE_FEEDS.iter().any(|s| s.field == field)
}
