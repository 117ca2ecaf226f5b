//! The `bevy-lit` host: a shadeloom material as a `MaterialExtension` of Bevy 0.20's
//! `StandardMaterial` (`ExtendedMaterial<StandardMaterial, _>`). Its outputs are *slots* of
//! Bevy's own PBR input, so Bevy lights the result: its directional, point and spot lights
//! with shadows, fog, `EnvironmentMapLight`, SSAO and tone mapping.
//!
//! The fragment is Bevy's own (`bevy_pbr::render::pbr`'s `fragment`, step for step) with the
//! material's outputs written in between:
//!
//! | output | type | feeds |
//! |---|---|---|
//! | `uv` | vec2 | `VertexOutput.uv` before `pbr_input_from_standard_material`: every StandardMaterial texture reads the shifted UV (parallax) |
//! | `normal` | vec3 | `PbrInput.N` (world space, normalized); `world_normal` (shadow bias) stays the mesh's |
//! | `base_color` | vec3 / vec4 | `PbrInput.material.base_color` (a vec3 keeps the StandardMaterial's alpha) |
//! | `occlusion` | f32 / vec3 | multiplies `PbrInput.diffuse_occlusion` and `specular_occlusion` (after the occlusion texture and SSAO; a vec3, ao-modulate's `visibility`, gives the specular term its mean) |
//! | `emissive` | vec3 | `PbrInput.material.emissive` (rgb; its alpha stays) |
//! | `metallic` | f32 | `PbrInput.material.metallic` |
//! | `roughness` | f32 | `PbrInput.material.perceptual_roughness` |
//!
//! Any other output (a `color` of a material that brings its own lighting) is an error naming
//! the node that feeds it: such a material is for the `bevy` host's standalone-lit
//! `Material`. The reflection's `slots` lists what each output feeds.
//!
//! The body is core's function shape, as for the `bevy` host, and reads the same `Surface`
//! values from Bevy's `VertexOutput` and view ([`super::bevy::SURFACE_FEEDS`]). The material's
//! own bindings take the material bind group's numbers from 100 up, where a
//! `MaterialExtension`'s bindings go (the StandardMaterial's own sit below), in a fixed layout
//! ([`extension_layout`]): `ExtendedMaterial` lays its bind group out once per Rust type, so
//! one extension type can serve every graph only if every graph fits one layout.
//!
//! Only the forward pass is written: Bevy's prepass (depth, normals for SSAO) and deferred
//! passes run the StandardMaterial's own shaders, so SSAO and deferred lighting see the
//! mesh's normal, not the `normal` slot. Two files: the `.wesl`, and a `.rs` with this graph's
//! own `MaterialExtension` (`#[derive(AsBindGroup)]` at the [`extension_layout`] bindings, its
//! material block with the defaults, and the `ExtendedMaterial` alias) for an app without the
//! plugin; with it, `shadeloom_bevy::ShadeloomExtension` is one Rust type for every graph,
//! laid out by [`extension_layout`]. The WESL is checked by composing it with the real bevy_pbr 0.20.1
//! (tests/hosts/bevy_lit.rs); that crate's `tests/lit.rs` draws it in a headless Bevy app
//! against Bevy's own normal mapping, occlusion texture and shadows.

use super::Host;
use super::bevy::rust::{RustKind, write_rust_for};
use super::bevy::{
    BevyBinding, BevyBindingKind, FORWARD_IO, MATERIAL_BIND_GROUP, call_arguments, layout,
    surface_feeds, write_bindings, write_light_helpers, write_mesh_needs, write_surface_fill,
    write_view_imports,
};
use super::slot::{Slot, check_slot, slot_names};
use crate::back::{ShaderContents, ShaderFile, Target};
use crate::compiled::CompiledMaterial;
use crate::emit::{HostInterface, Shape};
use crate::error::{CompileError, GraphError, NodeAt};
use crate::reflect::{Conventions, TargetNames, TargetSlot};
use crate::signature::TextureDimension;
use crate::types::ValueType;
use std::fmt::Write as _;

#[derive(Debug, Clone, Copy, Default)]
pub struct BevyLit;

/// Where a `MaterialExtension`'s bindings start in the material bind group: the material
/// block (`var<uniform>`, any size) sits here.
pub const EXTENSION_BINDING_BASE: u32 = 100;

/// The extension's 2D texture slots: the material's texture `k` (in the reflection's order) at
/// binding `101 + 2k`, its filtering sampler at `102 + 2k`. Enough for a normal map, a height
/// map, an occlusion map and one more; slots a material leaves empty get Bevy's fallback
/// image, so every graph binds the same layout.
pub const EXTENSION_TEXTURE_SLOTS: u32 = 4;

/// Binding of the extension's texture slot `slot`; its sampler is the next one.
pub fn extension_texture_binding(slot: u32) -> u32 {
    EXTENSION_BINDING_BASE + 1 + 2 * slot
}

/// The material's bindings in the extension's fixed layout (see [`EXTENSION_TEXTURE_SLOTS`]):
/// the material block at 100, texture `k` and its sampler at `101 + 2k`, `102 + 2k`. A cube
/// texture, or more 2D textures than there are slots, is an error naming the texture's node
/// (its entry in the RON `textures`).
pub fn extension_layout(material: &CompiledMaterial) -> Result<Vec<BevyBinding>, CompileError> {
    let standalone = layout(&material.reflection);
    let node_of = |texture: &str| {
        material
            .reflection
            .bindings
            .iter()
            .find(|b| b.name == texture)
            .and_then(|b| b.nodes.first())
            .and_then(|id| material.source_map.node(id).cloned())
            .unwrap_or_else(|| NodeAt::unlocated(&material.name))
    };
    // The standalone layout's texture binding -> the extension's.
    let mut moved = Vec::new();
    let mut out = Vec::with_capacity(standalone.len());
    for b in &standalone {
        match b.kind {
            BevyBindingKind::Uniform { .. } => out.push(BevyBinding {
                binding: EXTENSION_BINDING_BASE,
                ..b.clone()
            }),
            // The extension keeps Bevy's vertex shader (no vertex function): never laid out.
            BevyBindingKind::VertexLights { .. } => {}
            BevyBindingKind::Texture { dimension, .. } => {
                let slot = moved.len() as u32;
                let message = if dimension != TextureDimension::D2 {
                    Some(format!(
                        "texture `{}` is a cube map; the Bevy extension's texture slots are 2D",
                        b.wgsl_name
                    ))
                } else if slot >= EXTENSION_TEXTURE_SLOTS {
                    Some(format!(
                        "texture `{}` is the material's texture {}; the Bevy extension has \
                         {EXTENSION_TEXTURE_SLOTS} texture slots",
                        b.wgsl_name,
                        slot + 1
                    ))
                } else {
                    None
                };
                if let Some(message) = message {
                    return Err(GraphError::BadNode {
                        node: node_of(&b.wgsl_name),
                        message,
                    }
                    .into());
                }
                let binding = extension_texture_binding(slot);
                moved.push((b.binding, binding));
                out.push(BevyBinding {
                    binding,
                    kind: BevyBindingKind::Texture {
                        dimension,
                        sampler_binding: binding + 1,
                    },
                    ..b.clone()
                });
            }
            BevyBindingKind::Sampler { .. } => {}
        }
    }
    for b in &standalone {
        if let BevyBindingKind::Sampler { texture_binding } = b.kind {
            let Some(&(_, texture)) = moved.iter().find(|(from, _)| *from == texture_binding)
            else {
                continue;
            };
            out.push(BevyBinding {
                binding: texture + 1,
                kind: BevyBindingKind::Sampler {
                    texture_binding: texture,
                },
                ..b.clone()
            });
        }
    }
    out.sort_by_key(|b| b.binding);
    Ok(out)
}

/// Bevy's PBR modules the fragment calls.
const PBR_FRAGMENT: &str = "bevy_pbr::render::pbr_fragment";
const PBR_FUNCTIONS: &str = "bevy_pbr::render::pbr_functions";

const SLOTS: &[Slot] = &[
    Slot {
        output: "uv",
        types: &[ValueType::Vec2],
        feeds: "VertexOutput.uv (every StandardMaterial texture)",
    },
    Slot {
        output: "normal",
        types: &[ValueType::Vec3],
        feeds: "PbrInput.N",
    },
    Slot {
        output: "base_color",
        types: &[ValueType::Vec3, ValueType::Vec4],
        feeds: "PbrInput.material.base_color",
    },
    Slot {
        output: "occlusion",
        types: &[ValueType::F32, ValueType::Vec3],
        feeds: "PbrInput.diffuse_occlusion, PbrInput.specular_occlusion",
    },
    Slot {
        output: "emissive",
        types: &[ValueType::Vec3],
        feeds: "PbrInput.material.emissive",
    },
    Slot {
        output: "metallic",
        types: &[ValueType::F32],
        feeds: "PbrInput.material.metallic",
    },
    Slot {
        output: "roughness",
        types: &[ValueType::F32],
        feeds: "PbrInput.material.perceptual_roughness",
    },
];

fn check_output(output: &str, ty: ValueType) -> Result<(), String> {
    if check_slot(SLOTS, output, ty, "Bevy's")? {
        return Ok(());
    }
    Err(format!(
        "Bevy's PbrInput has no slot for it (slots: {}); a material that brings its own \
         lighting is for the `bevy` host",
        slot_names(SLOTS)
    ))
}

impl Host for BevyLit {
    fn name(&self) -> &'static str {
        "bevy-lit"
    }
    fn summary(&self) -> &'static str {
        "a WESL MaterialExtension of Bevy 0.20's StandardMaterial: the outputs (normal, uv, \
         occlusion, base_color, emissive, ...) feed Bevy's PbrInput and Bevy lights it"
    }
    fn shape(&self) -> Shape {
        Shape::Functions
    }
    fn interface(&self) -> HostInterface {
        HostInterface {
            check_output,
            // Bevy's `VertexOutput` only (no occlusion), and the vertex-stage nodes in the
            // functions: the extension keeps Bevy's mesh vertex shader.
            feeds_surface: |field| {
                field == super::bevy::LIGHTS_FIELD
                    || super::bevy::SURFACE_FEEDS.iter().any(|s| s.field == field)
            },
            vertex_surface: None,
            ..super::bevy::Bevy.interface()
        }
    }
    fn output_slots(&self) -> Vec<(&'static str, &'static str)> {
        SLOTS.iter().map(|s| (s.output, s.feeds)).collect()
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
            // For an app without the shadeloom-bevy plugin: this graph's own extension type
            // (the plugin's `ShadeloomExtension` is one type for every graph instead).
            ShaderFile {
                stage: None,
                extension: "rs",
                contents: ShaderContents::Text(write_rust_for(
                    material,
                    &extension_layout(material)?,
                    RustKind::Extension,
                )?),
            },
        ])
    }
    /// Bevy's group and binding of each of the material's own bindings (from 100 up).
    fn target_names(&self, material: &CompiledMaterial) -> Result<Vec<TargetNames>, CompileError> {
        let standalone = layout(&material.reflection);
        let bindings = extension_layout(material)?
            .into_iter()
            .map(|b| TargetSlot {
                group: crate::reflect::MATERIAL_GROUP,
                // The reflection's own number for the binding (the shader's name is the same).
                binding: standalone
                    .iter()
                    .find(|s| s.wgsl_name == b.wgsl_name)
                    .map_or(b.binding, |s| s.binding),
                name: Some(b.wgsl_name.clone()),
                set: Some(MATERIAL_BIND_GROUP),
                slot: Some(b.binding),
                note: Some(format!(
                    "the extension's binding {} (field {})",
                    b.binding, b.field
                )),
                ..TargetSlot::default()
            })
            .collect();
        Ok(vec![TargetNames {
            target: Target::Wgsl.name().into(),
            bindings,
            attributes: Vec::new(),
            fragment_output: Some("fragment: FragmentOutput (Bevy's lit colour)".into()),
        }])
    }
    fn conventions(&self) -> Vec<Conventions> {
        super::bevy::Bevy.conventions()
    }
}

/// The WESL fragment shader: Bevy's PBR fragment with the slots written in.
fn write_wesl(material: &CompiledMaterial) -> Result<String, CompileError> {
    let feeds = surface_feeds(material)?;
    let r = &material.reflection;
    let mut w = String::with_capacity(material.wgsl.len() + 2048);
    let _ = writeln!(
        w,
        "// Generated by shadeloom (`--host bevy-lit`): material `{}` as a MaterialExtension \
         of Bevy 0.20's StandardMaterial.\n// Its outputs feed Bevy's PbrInput ({}); Bevy \
         lights the result.",
        material.name,
        r.slots
            .iter()
            .map(|s| format!("{} -> {}", s.output, s.feeds))
            .collect::<Vec<_>>()
            .join("; ")
    );
    write_mesh_needs(&mut w, &feeds);
    w.push('\n');
    let _ = writeln!(w, "import {FORWARD_IO}::{{VertexOutput, FragmentOutput}};");
    let _ = writeln!(
        w,
        "import {PBR_FRAGMENT}::pbr_input_from_standard_material;"
    );
    let _ = writeln!(
        w,
        "import {PBR_FUNCTIONS}::{{alpha_discard, apply_pbr_lighting, main_pass_post_lighting_processing}};"
    );
    let _ = writeln!(
        w,
        "import bevy_pbr::render::pbr_types::STANDARD_MATERIAL_FLAGS_UNLIT_BIT;"
    );
    write_view_imports(&mut w, r, &feeds);
    w.push('\n');
    w.push_str(&material.wgsl);
    w.push('\n');
    write_bindings(&mut w, &extension_layout(material)?);
    write_light_helpers(&mut w, r);
    let surface_local = "surface";
    w.push_str(
        "\n@fragment\nfn fragment(mesh: VertexOutput, @builtin(front_facing) is_front: bool) \
         -> FragmentOutput {\n",
    );
    write_surface_fill(&mut w, r, &feeds, surface_local);
    let args = call_arguments(r, surface_local);
    let call = |output: &str| {
        r.functions
            .iter()
            .find(|f| f.output == output)
            .map(|f| (format!("{}({args})", f.name), f.ty))
    };
    w.push_str("    var standard = mesh;\n");
    if let Some((uv, _)) = call("uv") {
        let _ = writeln!(w, "    standard.uv = {uv};");
    }
    w.push_str("    var pbr_input = pbr_input_from_standard_material(standard, is_front);\n");
    if let Some((n, _)) = call("normal") {
        let _ = writeln!(w, "    pbr_input.N = normalize({n});");
    }
    if let Some((c, ty)) = call("base_color") {
        let value = match ty {
            ValueType::Vec3 => format!("vec4<f32>({c}, pbr_input.material.base_color.a)"),
            _ => c,
        };
        let _ = writeln!(w, "    pbr_input.material.base_color = {value};");
    }
    if let Some((o, ty)) = call("occlusion") {
        // Bevy's diffuse occlusion is a colour, its specular occlusion one number: a vec3
        // (ao-modulate's `visibility`, coloured by its multi-bounce fit) gives the latter its
        // mean.
        let specular = match ty {
            ValueType::Vec3 => "dot(occlusion, vec3<f32>(1.0 / 3.0))",
            _ => "occlusion",
        };
        let _ = writeln!(
            w,
            "    let occlusion = {o};\n    pbr_input.diffuse_occlusion *= occlusion;\n    \
             pbr_input.specular_occlusion *= {specular};"
        );
    }
    if let Some((e, _)) = call("emissive") {
        let _ = writeln!(
            w,
            "    pbr_input.material.emissive = vec4<f32>({e}, pbr_input.material.emissive.a);"
        );
    }
    if let Some((m, _)) = call("metallic") {
        let _ = writeln!(w, "    pbr_input.material.metallic = {m};");
    }
    if let Some((g, _)) = call("roughness") {
        let _ = writeln!(w, "    pbr_input.material.perceptual_roughness = {g};");
    }
    // As bevy_pbr's own `fragment` goes on (render/pbr.wesl, forward path).
    w.push_str(
        "    pbr_input.material.base_color = alpha_discard(\n        \
         pbr_input.material.flags,\n        pbr_input.material.alpha_cutoff,\n        \
         pbr_input.material.base_color,\n    );\n    \
         var out: FragmentOutput;\n    \
         if (pbr_input.material.flags & STANDARD_MATERIAL_FLAGS_UNLIT_BIT) == 0u {\n        \
         out.color = apply_pbr_lighting(pbr_input);\n    } else {\n        \
         out.color = pbr_input.material.base_color;\n    }\n    \
         out.color = main_pass_post_lighting_processing(pbr_input, out.color);\n    \
         return out;\n}\n",
    );
    Ok(w)
}
