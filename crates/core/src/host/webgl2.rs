//! The `webgl2` host: GLSL ES 3.00 (`#version 300 es`, WebGL 2) in which every name a host binds
//! is the reflection's, the same in both stages:
//!
//! | what | GLSL name |
//! |---|---|
//! | frame block (group 0) | uniform block `FrameBlock` (std140, layout in the reflection's `frame`) |
//! | material block | uniform block `MaterialBlock` (std140, the reflection's `uniforms`) |
//! | texture + its sampler | combined sampler named as the texture binding (`t0`, `t1`, ...) |
//! | vertex attribute | `a_<attribute>` (`a_position`, `a_normal`, ...), also at its `layout(location)` |
//! | varying | `v_<varying>` |
//! | fragment output | `frag_color` (location 0, linear colour) |
//!
//! Conventions (the reflection's `conventions`): `gl_Position = view_proj * model * position`
//! with no adjustment, so `view_proj` is an OpenGL projection (clip z in [-w, w], as three.js's
//! and gl-matrix's `perspective` make; a WebGPU-style z in [0, w] also renders, with half the
//! depth range), y up in NDC with GL's bottom-left framebuffer origin, and front faces
//! counter-clockwise (GL's default `frontFace`). The standalone host's GLSL instead goes
//! through naga's `ADJUST_COORDINATE_SPACE` (y flipped and z remapped for wgpu's GL back end,
//! which renders upside down and flips on present): in a plain GL host that picture is upside
//! down with the winding reversed, which is what this host exists to avoid.
//!
//! Why this host renames text when the others choose their names before emission
//! ([`crate::emit::HostInterface`]): naga 30's GLSL writer ignores the module's names for
//! every interface item. A bound global is always `_group_<G>_binding_<B>_<stage>`
//! (`back/glsl/writer.rs`, `get_global_name`), a uniform block `<Struct>_block_<id><Stage>`,
//! a varying `_vs2fs_location<N>` (`VaryingName`), and the writer has no option to change
//! them. WebGL binds blocks, samplers and varyings by name, the same in both stages, so the
//! names have to change after the writer. Removing this pass needs core to write the GLSL
//! interface itself (the declarations and `main`) around naga's functions, or a naga with
//! such an option.
//!
//! Names naga chooses are taken from its `ReflectionInfo` (uniform blocks, combined samplers);
//! its inter-stage names follow its documented scheme (`_p2vs_location<N>`,
//! `_vs2fs_location<N>`, `_fs2p_location<N>`), and a rename that finds one of them missing is
//! an error, as is any naga name left over.

use super::Host;
use super::rename::rename_identifiers;
use crate::back::{ShaderFile, ShaderStage, Target};
use crate::compiled::CompiledMaterial;
use crate::emit::Shape;
use crate::error::CompileError;
use crate::reflect::{Conventions, FRAME_GROUP, MATERIAL_GROUP, TargetNames, TargetSlot};
use std::collections::BTreeMap;

#[derive(Debug, Clone, Copy, Default)]
pub struct WebGl2;

pub const FRAME_BLOCK: &str = "FrameBlock";
pub const MATERIAL_BLOCK: &str = "MaterialBlock";
pub const FRAGMENT_OUTPUT: &str = "frag_color";

impl Host for WebGl2 {
    fn name(&self) -> &'static str {
        "webgl2"
    }
    fn summary(&self) -> &'static str {
        "GLSL ES 3.00 for WebGL 2: one name per binding for both stages, the reflection's; \
         OpenGL clip space, upright"
    }
    fn shape(&self) -> Shape {
        Shape::EntryPoints
    }
    fn targets(&self) -> &'static [Target] {
        &[Target::GlslEs300]
    }
    fn write(
        &self,
        material: &CompiledMaterial,
        target: Target,
    ) -> Result<Vec<ShaderFile>, CompileError> {
        if target != Target::GlslEs300 {
            return Err(super::unsupported(self, target));
        }
        Ok(write_stages(material)?.0)
    }
    fn target_names(&self, material: &CompiledMaterial) -> Result<Vec<TargetNames>, CompileError> {
        Ok(vec![write_stages(material)?.1])
    }
    fn conventions(&self) -> Vec<Conventions> {
        vec![Conventions {
            target: Target::GlslEs300.name().into(),
            clip_space: "gl_Position = view_proj * world position, unadjusted: an OpenGL \
                         view_proj (NDC y up, GL's bottom-left framebuffer origin) gives an \
                         upright picture",
            depth: "NDC z in [-1, 1]: an OpenGL projection (three.js, gl-matrix); a WebGPU one \
                    ([0, 1]) also draws, with half the depth range",
            front_face: "counter-clockwise (GL's default gl.frontFace(gl.CCW)); cull back faces",
        }]
    }
}

/// Both stages' GLSL with the host's names, and those names.
fn write_stages(
    material: &CompiledMaterial,
) -> Result<(Vec<ShaderFile>, TargetNames), CompileError> {
    use naga::back::glsl;
    let target = Target::GlslEs300;
    let error = |e: &dyn std::fmt::Display| crate::back::backend_error(target, e);
    let r = &material.reflection;
    let options = glsl::Options {
        version: glsl::Version::Embedded {
            version: 300,
            is_webgl: true,
        },
        writer_flags: glsl::WriterFlags::empty(),
        ..crate::back::glsl_options(target)
    };
    let mut names = TargetNames {
        target: target.name().into(),
        ..TargetNames::default()
    };
    for b in &r.bindings {
        let name = match (b.group, &b.kind) {
            (FRAME_GROUP, _) => Some(FRAME_BLOCK.to_string()),
            (MATERIAL_GROUP, crate::reflect::BindingKind::UniformBuffer { .. }) => {
                Some(MATERIAL_BLOCK.to_string())
            }
            (_, crate::reflect::BindingKind::Texture { .. }) => Some(b.name.clone()),
            // GLSL has no separate samplers: the texture's combined sampler carries its state.
            _ => None,
        };
        names.bindings.push(TargetSlot {
            group: b.group,
            binding: b.binding,
            name,
            ..TargetSlot::default()
        });
    }
    let mut files = Vec::new();
    for (stage, naga_stage, entry) in [
        (
            ShaderStage::Vertex,
            naga::ShaderStage::Vertex,
            &r.vertex_entry,
        ),
        (
            ShaderStage::Fragment,
            naga::ShaderStage::Fragment,
            &r.fragment_entry,
        ),
    ] {
        let (out, info) = crate::back::write_glsl_stage(
            &material.module,
            &material.info,
            &options,
            naga_stage,
            entry,
        )
        .map_err(|e| error(&e))?;
        let mut map: BTreeMap<String, String> = BTreeMap::new();
        let short = match stage {
            ShaderStage::Vertex => "vs",
            ShaderStage::Fragment => "fs",
        };
        for (handle, block) in &info.uniforms {
            let binding = material.module.global_variables[*handle]
                .binding
                .ok_or_else(|| error(&"a uniform block without a binding"))?;
            let (ours, member) = match binding.group {
                FRAME_GROUP => (FRAME_BLOCK, crate::reflect::FRAME_VAR),
                _ => (MATERIAL_BLOCK, crate::reflect::MATERIAL_VAR),
            };
            map.insert(block.clone(), ours.into());
            // The block's one member, a global in GLSL: blocks of one name must declare the
            // same members in both stages, and naga names it per stage.
            map.insert(
                format!(
                    "_group_{}_binding_{}_{short}",
                    binding.group, binding.binding
                ),
                member.into(),
            );
        }
        for (combined, mapping) in &info.texture_mapping {
            let texture = &material.module.global_variables[mapping.texture];
            let ours = texture
                .name
                .clone()
                .ok_or_else(|| error(&"an unnamed texture"))?;
            map.insert(combined.clone(), ours);
        }
        let (inputs, outputs) = match stage {
            ShaderStage::Vertex => ("p2vs", "vs2fs"),
            ShaderStage::Fragment => ("vs2fs", "fs2p"),
        };
        if stage == ShaderStage::Vertex {
            for a in &r.vertex_attributes {
                map.insert(
                    format!("_{inputs}_location{}", a.location),
                    format!("a_{}", a.attribute.ident()),
                );
            }
        }
        for v in &r.varyings {
            let naga_name = format!(
                "_{}_location{}",
                if stage == ShaderStage::Vertex {
                    outputs
                } else {
                    inputs
                },
                v.location
            );
            map.insert(naga_name, format!("v_{}", v.name));
        }
        if stage == ShaderStage::Fragment {
            map.insert(format!("_{outputs}_location0"), FRAGMENT_OUTPUT.into());
        }
        let renamed = rename_identifiers(&out, &map);
        // Every name looked for was there, and none of naga's interface names is left.
        let missing: Vec<&String> = map.keys().filter(|k| !out.contains(k.as_str())).collect();
        let left = [
            "_p2vs_location",
            "_vs2fs_location",
            "_fs2p_location",
            "_block_",
            "_binding_",
        ]
        .into_iter()
        .find(|p| renamed.contains(p));
        if !missing.is_empty() || left.is_some() {
            return Err(error(&format!(
                "naga's GLSL names changed: expected {missing:?}, left over {left:?}"
            )));
        }
        files.push(ShaderFile::glsl_stage(stage, renamed));
    }
    names.attributes = r
        .vertex_attributes
        .iter()
        .map(|a| (a.location, format!("a_{}", a.attribute.ident())))
        .collect();
    names.fragment_output = Some(FRAGMENT_OUTPUT.into());
    Ok((files, names))
}
