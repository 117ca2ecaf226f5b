//! The `bevy` host: a fragment shader for Bevy 0.20's `Material` and the Rust that binds it.
//!
//! Bevy draws a mesh with its own vertex shader and hands the fragment stage its
//! `bevy_pbr::render::forward_io::VertexOutput`; the view and lights are bind group 0
//! (`bevy_pbr::render::mesh_view_bindings`), a material's resources bind group 3
//! (`constants::MATERIAL_BIND_GROUP`), laid out by the material's `AsBindGroup`. Bevy 0.20
//! composes its shaders as WESL with the `wesl` crate. This host takes core's body in the
//! function shape ([`super::function`]) and writes two files:
//!
//! - `<stem>.wesl`: imports `VertexOutput` and the view bindings, declares the material's
//!   bindings at group 3 and an `@fragment fn fragment(mesh: VertexOutput)` that fills the
//!   body's `Surface` record from Bevy's values ([`SURFACE_FEEDS`]) and returns the colour;
//! - `<stem>.rs`: the matching `#[derive(Asset, TypePath, AsBindGroup, Clone)]` struct
//!   (`#[uniform(0)]` for the material block as a `ShaderType` struct with the defaults,
//!   `#[texture(N)]` / `#[sampler(N + 1)]` per texture) and its `impl Material`.
//!
//! The group-3 layout is the reflection's own numbering ([`layout`]): the material block at
//! binding 0 when the material has parameters, then each texture and its sampler at the
//! binding numbers the reflection gives them. The reflection's `targets` carries, for every
//! binding, Bevy's group and binding, the shader name and the Rust field.
//!
//! Lights: the body's four light slots hold, per fragment, the brightest of the lights Bevy
//! gives it: its directional lights and its cluster's point and spot lights, in Bevy's units
//! (lux, lumens, the camera's exposure) made the frame record's ([`lights`]). Vertex-stage
//! nodes run per vertex and the per-vertex `occlusion` comes from a mesh attribute of the
//! plugin's, in a vertex shader of the host's own ([`vertex`]) where the graph has either;
//! otherwise Bevy's mesh vertex shader feeds the fragment. The shader writes the scene-linear colour and, where Bevy tone-maps in the main
//! pass (a camera without `Hdr`: `TONEMAP_IN_SHADER`), applies the camera's tone mapping and
//! dither as bevy_pbr's own fragment does; an `Hdr` camera tone-maps in its own pass.

use super::Host;
use crate::back::{ShaderContents, ShaderFile, Target};
use crate::compiled::CompiledMaterial;
use crate::emit::{HostInterface, Shape};
use crate::error::{CompileError, GraphError, NodeAt};
use crate::frame::FrameField;
use crate::reflect::{
    BindingKind, Conventions, MATERIAL_GROUP, MATERIAL_STRUCT, MATERIAL_VAR, Reflection,
    TargetNames, TargetSlot,
};
use crate::signature::TextureDimension;
use crate::types::ValueType;
use std::fmt::Write as _;

mod feeds;
mod lights;
pub(crate) mod rust;
pub mod vertex;
pub use feeds::{SURFACE_FEEDS, SurfaceFeed};
pub use lights::CLUSTERED_FORWARD;
pub(crate) use lights::write_light_helpers;
use rust::{material_names, rust_ident, texture_dimension_arg, unique, write_rust};

#[derive(Debug, Clone, Copy, Default)]
pub struct Bevy;

/// Bevy's material bind group (`bevy_pbr::MATERIAL_BIND_GROUP_INDEX`; the shader names it
/// `constants::MATERIAL_BIND_GROUP`, which Bevy's shader cache defines).
pub const MATERIAL_BIND_GROUP: u32 = 3;
/// The fragment entry point's name.
pub const FRAGMENT_ENTRY: &str = "fragment";
/// The module Bevy's `VertexOutput` comes from, and the one with the view and the lights.
pub const FORWARD_IO: &str = "bevy_pbr::render::forward_io";
pub const VIEW_BINDINGS: &str = "bevy_pbr::render::mesh_view_bindings";
/// Bevy's tone mapping functions (bevy_core_pipeline 0.20.1 `tonemapping.wesl`).
pub const TONEMAPPING: &str = "bevy_core_pipeline::tonemapping";
/// The first binding numbers ([`layout`]): the material block.
const UNIFORM_BINDING: u32 = 0;

/// The mesh attributes a Bevy material can read: all but the per-vertex occlusion, which
/// Bevy's meshes do not carry. Compiled for these, a node that can do without the occlusion
/// specializes (a diagnostic names it); the others fail naming the node.
pub fn mesh_attributes() -> crate::SceneInfo {
    crate::SceneInfo {
        attributes: crate::Attribute::ALL
            .into_iter()
            .filter(|a| *a != crate::Attribute::Occlusion)
            .collect(),
    }
}

/// [`mesh_attributes`] and the per-vertex occlusion: for meshes that carry the plugin's
/// occlusion attribute (at [`vertex::OCCLUSION_LOCATION`]), read in the host's own vertex
/// stage. Only the standalone `bevy` host reads it; `bevy-lit` fails naming the node.
pub fn mesh_attributes_with_occlusion() -> crate::SceneInfo {
    crate::SceneInfo {
        attributes: crate::Attribute::ALL.into_iter().collect(),
    }
}

/// The surface field the lights arrive in (filled by a loop, see [`write_wesl`]).
pub(crate) const LIGHTS_FIELD: &str = FrameField::Lights.name();
/// How many lights the body reads (the frame record's).
const LIGHT_COUNT: u8 = crate::frame::MAX_LIGHTS;

/// The feeds `r`'s surface record needs, in its field order; a field Bevy cannot feed is an
/// error naming the node that reads it.
pub fn surface_feeds(
    material: &CompiledMaterial,
) -> Result<Vec<&'static SurfaceFeed>, CompileError> {
    let mut feeds = Vec::new();
    for f in &material.reflection.surface {
        if f.name == LIGHTS_FIELD || vertex::is_varying(&material.reflection, &f.name) {
            continue;
        }
        if f.name == vertex::OCCLUSION_FIELD {
            feeds.push(&vertex::OCCLUSION_FEED);
            continue;
        }
        match SURFACE_FEEDS.iter().find(|s| s.field == f.name) {
            Some(feed) => feeds.push(feed),
            None => {
                return Err(GraphError::MissingAttribute {
                    node: reader_of(material, &f.name),
                    // Bevy's `VertexOutput` has no such field.
                    attribute: f.name.clone(),
                }
                .into());
            }
        }
    }
    Ok(feeds)
}

/// The shader defs (Bevy's mesh pipeline sets them from the mesh's attributes) the fragment's
/// `VertexOutput` reads need.
pub fn shader_defs(material: &CompiledMaterial) -> Result<Vec<&'static str>, CompileError> {
    Ok(surface_feeds(material)?
        .iter()
        .filter_map(|f| f.needs.map(|(_, def, _)| def))
        .collect())
}

/// The first node that reads surface field `field` (the linker's record, in the reflection);
/// the material itself when only an output does.
fn reader_of(material: &CompiledMaterial, field: &str) -> NodeAt {
    material
        .reflection
        .surface
        .iter()
        .find(|f| f.name == field)
        .and_then(|f| f.nodes.first())
        .and_then(|id| material.source_map.node(id).cloned())
        .unwrap_or_else(|| NodeAt::unlocated(&material.name))
}

/// One binding of the material's bind group (group 3).
#[derive(Debug, Clone, PartialEq)]
pub struct BevyBinding {
    pub binding: u32,
    /// The shader's variable.
    pub wgsl_name: String,
    /// The generated Rust struct's field.
    pub field: String,
    pub kind: BevyBindingKind,
}

#[derive(Debug, Clone, PartialEq)]
pub enum BevyBindingKind {
    /// The material block (`var<uniform> material: Material`), `size` bytes.
    Uniform { size: u64 },
    /// A float texture; its sampler is the next binding.
    Texture {
        dimension: TextureDimension,
        sampler_binding: u32,
    },
    /// A filtering sampler for the texture at `texture_binding`.
    Sampler { texture_binding: u32 },
    /// The lights the host's vertex stage reads (`var<uniform> shadeloom_vertex_lights`,
    /// [`vertex::VERTEX_LIGHTS_STRUCT`]: four frame-record `Light`s, `size` bytes), which the
    /// app fills: Bevy binds its own lights for the fragment stage only.
    VertexLights { size: u64 },
}

/// The material bind group's layout: the material block at binding 0 when there are
/// parameters, each texture and its sampler at the reflection's binding numbers.
pub fn layout(r: &Reflection) -> Vec<BevyBinding> {
    let mut out = Vec::new();
    if r.uniform_size > 0 {
        out.push(BevyBinding {
            binding: UNIFORM_BINDING,
            wgsl_name: MATERIAL_VAR.into(),
            field: "uniforms".into(),
            kind: BevyBindingKind::Uniform {
                size: r.uniform_size,
            },
        });
    }
    let mut fields = Vec::new();
    for b in &r.bindings {
        match &b.kind {
            BindingKind::Texture {
                texture,
                sampler_binding,
            } => {
                let base = b.nodes.first().map_or(b.name.as_str(), String::as_str);
                let field = unique(&mut fields, &rust_ident(base));
                out.push(BevyBinding {
                    binding: b.binding,
                    wgsl_name: b.name.clone(),
                    field,
                    kind: BevyBindingKind::Texture {
                        dimension: texture.dimension,
                        sampler_binding: *sampler_binding,
                    },
                });
            }
            BindingKind::Sampler { texture_binding } => out.push(BevyBinding {
                binding: b.binding,
                wgsl_name: b.name.clone(),
                field: String::new(),
                kind: BevyBindingKind::Sampler {
                    texture_binding: *texture_binding,
                },
            }),
            BindingKind::UniformBuffer { .. } => {}
        }
    }
    if vertex::reads_vertex_lights(r) {
        out.push(BevyBinding {
            binding: vertex::vertex_lights_binding(r),
            wgsl_name: vertex::VERTEX_LIGHTS_VAR.into(),
            field: "vertex_lights".into(),
            kind: BevyBindingKind::VertexLights {
                size: crate::frame::LIGHT_SIZE * u64::from(LIGHT_COUNT),
            },
        });
    }
    // A sampler is declared on its texture's field (`#[sampler(N)]` under `#[texture(M)]`).
    let texture_fields: Vec<(u32, String)> = out
        .iter()
        .filter(|b| matches!(b.kind, BevyBindingKind::Texture { .. }))
        .map(|b| (b.binding, b.field.clone()))
        .collect();
    for b in &mut out {
        if let BevyBindingKind::Sampler { texture_binding } = b.kind
            && let Some((_, f)) = texture_fields.iter().find(|(t, _)| *t == texture_binding)
        {
            b.field = f.clone();
        }
    }
    out
}

impl Host for Bevy {
    fn name(&self) -> &'static str {
        "bevy"
    }
    fn summary(&self) -> &'static str {
        "a WESL fragment shader for Bevy 0.20's Material (its VertexOutput, view and \
         directional lights; material bind group 3) and the matching AsBindGroup Rust struct"
    }
    fn shape(&self) -> Shape {
        Shape::Functions
    }
    /// The function shape without core's header (the WESL file has its own), feeding only
    /// what Bevy's `VertexOutput` and view bindings carry ([`SURFACE_FEEDS`] and the lights)
    /// and the occlusion; vertex-stage nodes run in the host's vertex stage ([`vertex`]).
    fn interface(&self) -> HostInterface {
        HostInterface {
            header: None,
            feeds_surface: |field| {
                field == LIGHTS_FIELD
                    || field == vertex::OCCLUSION_FIELD
                    || SURFACE_FEEDS.iter().any(|s| s.field == field)
            },
            vertex_surface: Some(vertex::fills_per_vertex),
            ..HostInterface::new(Shape::Functions)
        }
    }
    fn targets(&self) -> &'static [Target] {
        &[Target::Wgsl]
    }
    fn write(
        &self,
        material: &CompiledMaterial,
        target: Target,
    ) -> Result<Vec<ShaderFile>, CompileError> {
        if target != Target::Wgsl {
            return Err(super::unsupported(self, target));
        }
        Ok(vec![
            ShaderFile {
                stage: None,
                extension: "wesl",
                contents: ShaderContents::Text(write_wesl(material)?),
            },
            ShaderFile {
                stage: None,
                extension: "rs",
                contents: ShaderContents::Text(write_rust(material)?),
            },
        ])
    }
    /// Bevy's group and binding of each binding (`set` and `slot`), the shader's name and the
    /// Rust field; the attributes are the `VertexOutput` fields the fragment reads (by
    /// location) with the mesh attribute and shader def each needs. Fails, naming the node,
    /// when the graph reads what Bevy cannot feed.
    fn target_names(&self, material: &CompiledMaterial) -> Result<Vec<TargetNames>, CompileError> {
        let feeds = surface_feeds(material)?;
        let r = &material.reflection;
        let names = material_names(&material.name);
        let bindings = layout(r)
            .into_iter()
            .map(|b| {
                let (group, binding, note) = match &b.kind {
                    BevyBindingKind::Uniform { size } => (
                        MATERIAL_GROUP,
                        UNIFORM_BINDING,
                        format!(
                            "#[uniform({})] {}: {} ({size} bytes, ShaderType)",
                            b.binding, b.field, names.uniforms
                        ),
                    ),
                    BevyBindingKind::Texture { dimension, .. } => (
                        MATERIAL_GROUP,
                        b.binding,
                        format!(
                            "#[texture({}{})] {}: Handle<Image>",
                            b.binding,
                            texture_dimension_arg(*dimension),
                            b.field
                        ),
                    ),
                    BevyBindingKind::Sampler { .. } => (
                        MATERIAL_GROUP,
                        b.binding,
                        format!("#[sampler({})] on {}", b.binding, b.field),
                    ),
                    BevyBindingKind::VertexLights { size } => (
                        MATERIAL_GROUP,
                        b.binding,
                        format!(
                            "#[uniform({})] {}: {} ({size} bytes, ShaderType): the lights the \
                             vertex stage reads, the app's to fill",
                            b.binding,
                            b.field,
                            vertex::VERTEX_LIGHTS_STRUCT
                        ),
                    ),
                };
                TargetSlot {
                    group,
                    binding,
                    name: Some(b.wgsl_name.clone()),
                    set: Some(MATERIAL_BIND_GROUP),
                    slot: Some(b.binding),
                    note: Some(note),
                    ..TargetSlot::default()
                }
            })
            .collect();
        let own_vertex = vertex::vertex_inputs(r);
        let attributes = if own_vertex.is_empty() {
            feeds
                .iter()
                .filter_map(|f| {
                    f.needs.map(|(location, def, attribute)| {
                        (
                            location,
                            format!("VertexOutput.{} ({attribute}, shader def {def})", f.field),
                        )
                    })
                })
                .collect()
        } else {
            // The host's own vertex stage reads them (`ShadeloomVertex`).
            own_vertex
                .iter()
                .map(|i| {
                    (
                        i.location,
                        format!("ShadeloomVertex.{} ({})", i.input, i.attribute),
                    )
                })
                .collect()
        };
        Ok(vec![TargetNames {
            target: Target::Wgsl.name().into(),
            bindings,
            attributes,
            fragment_output: Some(format!("{FRAGMENT_ENTRY}: @location(0) vec4<f32>")),
        }])
    }
    fn conventions(&self) -> Vec<Conventions> {
        vec![Conventions {
            target: Target::Wgsl.name().into(),
            clip_space: "Bevy's mesh vertex shader writes the clip position (its View's \
                         clip_from_world); the fragment reads VertexOutput",
            depth: "Bevy's reverse Z: 1 at the near plane, 0 at infinity",
            front_face: "counter-clockwise, back faces culled (Bevy's Material default)",
        }]
    }
}

/// The WESL fragment shader.
fn write_wesl(material: &CompiledMaterial) -> Result<String, CompileError> {
    let feeds = surface_feeds(material)?;
    let r = &material.reflection;
    // The colour output's function (the fragment writes the colour); else the first output's.
    let function = r
        .functions
        .iter()
        .find(|f| f.output == crate::graph::COLOR_OUTPUT)
        .or(r.functions.first())
        .ok_or_else(|| CompileError::Backend {
            target: Target::Wgsl.name().into(),
            message: "the material has no output function".into(),
        })?;
    let mut w = String::with_capacity(material.wgsl.len() + 2048);
    let _ = writeln!(
        w,
        "// Generated by shadeloom (`--host bevy`): the fragment shader of material `{}` for \
         Bevy 0.20's Material.",
        material.name
    );
    let own_vertex = vertex::has_vertex_stage(r);
    if own_vertex {
        let needs: Vec<&str> = vertex::vertex_inputs(r)
            .iter()
            .map(|i| i.attribute)
            .collect();
        let _ = writeln!(
            w,
            "// Its own vertex stage (vertex-stage nodes per vertex, the occlusion attribute) reads {}.",
            needs.join(", ")
        );
    } else {
        write_mesh_needs(&mut w, &feeds);
    }
    w.push_str(
        "// Bevy composes it (WESL); it writes scene-linear colour, tone-mapped as Bevy's own \
         materials are\n// where the camera tone-maps in the main pass (TONEMAP_IN_SHADER).\n\n",
    );
    if !own_vertex {
        let _ = writeln!(w, "import {FORWARD_IO}::VertexOutput;");
    }
    // As bevy_pbr's pbr_functions.wesl imports them.
    let _ = writeln!(
        w,
        "@if(TONEMAP_IN_SHADER) import {TONEMAPPING}::{{tone_mapping, screen_space_dither}};"
    );
    write_view_imports(&mut w, r, &feeds);
    w.push('\n');
    // The body: core's function-shape WGSL, emitted without a header of its own.
    w.push_str(&material.wgsl);
    w.push('\n');
    write_bindings(&mut w, &layout(r));
    write_light_helpers(&mut w, r);
    let surface_local = "surface";
    let input = if own_vertex {
        vertex::write_vertex_stage(&mut w, r, &feeds, &call_arguments(r, surface_local));
        vertex::VERTEX_OUTPUT
    } else {
        "VertexOutput"
    };
    let _ = writeln!(
        w,
        "\n@fragment\nfn {FRAGMENT_ENTRY}(mesh: {input}) -> @location(0) vec4<f32> {{"
    );
    write_surface_fill(&mut w, r, &feeds, surface_local);
    let args = call_arguments(r, surface_local);
    let call = format!("{}({args})", function.name);
    let color = match function.ty {
        ValueType::Vec4 => call,
        ValueType::Vec3 => format!("vec4<f32>({call}, 1.0)"),
        _ => format!("vec4<f32>(vec3<f32>({call}), 1.0)"),
    };
    let _ = writeln!(w, "    var color = {color};");
    // Bevy tone-maps a camera without `Hdr` in the material's own fragment (bevy_pbr 0.20.1
    // pbr_functions.wesl `main_pass_post_lighting_processing`), an `Hdr` camera in a pass of
    // its own: without this the material would skip the camera's tone mapping and dither.
    let _ = writeln!(
        w,
        "    @if(TONEMAP_IN_SHADER) {{
        color = tone_mapping(color, {VIEW_BINDINGS}::view.color_grading);
        @if(DEBAND_DITHER) {{
            // bevy_render's powsafe, both ways, as Bevy's own dither does.
            var rgb = pow(abs(color.rgb), vec3<f32>(1.0 / 2.2)) * sign(color.rgb);
            rgb += screen_space_dither(mesh.position.xy);
            color = vec4<f32>(pow(abs(rgb), vec3<f32>(2.2)) * sign(rgb), color.a);
        }}
    }}
    return color;
}}"
    );
    Ok(w)
}

/// The `// The mesh must have ...` line: the attributes (and shader defs) the surface needs.
pub(crate) fn write_mesh_needs(w: &mut String, feeds: &[&SurfaceFeed]) {
    let defs: Vec<String> = feeds
        .iter()
        .filter_map(|f| f.needs.map(|(_, def, attr)| format!("{attr} ({def})")))
        .collect();
    if !defs.is_empty() {
        let _ = writeln!(w, "// The mesh must have {}.", defs.join(", "));
    }
}

/// The import of Bevy's view (and its lights) when the surface reads them.
pub(crate) fn write_view_imports(w: &mut String, r: &Reflection, feeds: &[&SurfaceFeed]) {
    let reads_lights = r.surface.iter().any(|f| f.name == LIGHTS_FIELD);
    let reads_view = reads_lights || feeds.iter().any(|f| f.value.contains("view."));
    match (reads_view, reads_lights) {
        (true, true) => {
            let _ = writeln!(
                w,
                "import {VIEW_BINDINGS}::{{view, lights, clustered_lights}};
                 import {CLUSTERED_FORWARD};"
            );
        }
        (true, false) => {
            let _ = writeln!(w, "import {VIEW_BINDINGS}::view;");
        }
        _ => {}
    }
}

/// The material's bind group declarations (the material block, each texture and sampler) at
/// `layout`'s numbers: [`layout`] for a `Material`, `bevy_lit::extension_layout` (from 100
/// up) for a `MaterialExtension`, whose base material owns the low numbers.
pub(crate) fn write_bindings(w: &mut String, layout: &[BevyBinding]) {
    for b in layout {
        let ty = match &b.kind {
            BevyBindingKind::Uniform { .. } => {
                let _ = writeln!(
                    w,
                    "@group(constants::MATERIAL_BIND_GROUP) @binding({}) var<uniform> {}: {MATERIAL_STRUCT};",
                    b.binding, b.wgsl_name
                );
                continue;
            }
            BevyBindingKind::Texture { dimension, .. } => match dimension {
                TextureDimension::D2 => ValueType::Texture2d.wgsl(),
                TextureDimension::Cube => ValueType::TextureCube.wgsl(),
            },
            BevyBindingKind::Sampler { .. } => ValueType::Sampler.wgsl(),
            BevyBindingKind::VertexLights { .. } => {
                vertex::write_vertex_lights(w, b.binding);
                continue;
            }
        };
        let _ = writeln!(
            w,
            "@group(constants::MATERIAL_BIND_GROUP) @binding({}) var {}: {ty};",
            b.binding, b.wgsl_name
        );
    }
}

/// Declares the body's `Surface` record as `surface_local` and fills it from Bevy's
/// `VertexOutput` (named `mesh`), view and lights ([`lights`]).
pub(crate) fn write_surface_fill(
    w: &mut String,
    r: &Reflection,
    feeds: &[&SurfaceFeed],
    surface_local: &str,
) {
    let reads_lights = r.surface.iter().any(|f| f.name == LIGHTS_FIELD);
    if !r.surface.is_empty() {
        let _ = writeln!(w, "    var {surface_local}: Surface;");
    }
    for f in feeds {
        let _ = writeln!(w, "    {surface_local}.{} = {};", f.field, f.value);
    }
    vertex::write_varying_fill(w, r, surface_local);
    if reads_lights {
        lights::write_light_fill(w, surface_local);
    }
}

/// The arguments of a call to one of the body's functions: the surface record, then the
/// reflection's parameters (the material block and each texture with its sampler).
pub(crate) fn call_arguments(r: &Reflection, surface_local: &str) -> String {
    let args: Vec<&str> = r
        .parameters
        .iter()
        .enumerate()
        .map(|(k, p)| {
            if k == 0 && !r.surface.is_empty() {
                surface_local
            } else {
                p.as_str()
            }
        })
        .collect();
    args.join(", ")
}

/// Where the generated Rust expects the shader under Bevy's `assets/` (its `SHADER_PATH`):
/// `shaders/<material name in snake case>.wesl`.
pub fn shader_path(material: &CompiledMaterial) -> String {
    material_names(&material.name).shader_path
}
