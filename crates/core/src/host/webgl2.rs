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
//! The GLSL is core's own GLSL ES writer over naga's IR ([`crate::back::glsl_es`]) with this
//! host's interface: naga 30's GLSL writer names every interface item itself
//! (`_group_<G>_binding_<B>_<stage>`, `<Struct>_block_<id><Stage>`, `_vs2fs_location<N>`) and
//! WebGL binds blocks, samplers and varyings by name, the same in both stages, so the names are
//! chosen before the text is written and no text is edited afterwards.

use super::Host;
use crate::back::{ShaderFile, ShaderStage, Target, glsl_es};
use crate::compiled::CompiledMaterial;
use crate::emit::Shape;
use crate::error::CompileError;
use crate::reflect::{
    BindingKind, Conventions, FRAME_GROUP, FRAME_VAR, MATERIAL_GROUP, MATERIAL_VAR, TargetNames,
    TargetSlot,
};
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
    let target = Target::GlslEs300;
    let mut names = TargetNames {
        target: target.name().into(),
        ..TargetNames::default()
    };
    for b in &material.reflection.bindings {
        names.bindings.push(TargetSlot {
            group: b.group,
            binding: b.binding,
            name: binding_name(b),
            ..TargetSlot::default()
        });
    }
    let mut files = Vec::new();
    for stage in [ShaderStage::Vertex, ShaderStage::Fragment] {
        let options = options(material, stage, "main");
        let text = glsl_es::write(&material.module, &material.info, &options)
            .map_err(|e| crate::back::backend_error(target, e))?
            .text();
        files.push(ShaderFile::glsl_stage(stage, text));
    }
    names.attributes = material
        .reflection
        .vertex_attributes
        .iter()
        .map(|a| (a.location, attribute_name(a.attribute)))
        .collect();
    names.fragment_output = Some(FRAGMENT_OUTPUT.into());
    Ok((files, names))
}

/// The GLSL name of a binding: the blocks', or the texture's combined sampler (GLSL has no
/// separate samplers: the texture's combined sampler carries its state).
fn binding_name(b: &crate::reflect::Binding) -> Option<String> {
    match (b.group, &b.kind) {
        (FRAME_GROUP, _) => Some(FRAME_BLOCK.to_string()),
        (MATERIAL_GROUP, BindingKind::UniformBuffer { .. }) => Some(MATERIAL_BLOCK.to_string()),
        (_, BindingKind::Texture { .. }) => Some(b.name.clone()),
        _ => None,
    }
}

/// This host's name for a vertex attribute.
fn attribute_name(a: crate::signature::Attribute) -> String {
    format!("a_{}", a.ident())
}

/// The interface of one stage: the reflection's names, its entry point written as `function`.
/// The three host starts from it.
pub(super) fn options(
    material: &CompiledMaterial,
    stage: ShaderStage,
    function: &str,
) -> glsl_es::Options {
    let r = &material.reflection;
    let mut uniforms = BTreeMap::new();
    let mut textures = BTreeMap::new();
    for b in &r.bindings {
        match (b.group, &b.kind) {
            (FRAME_GROUP, _) => {
                let block = glsl_es::Uniform::Block {
                    block: FRAME_BLOCK.into(),
                    instance: FRAME_VAR.into(),
                };
                uniforms.insert((b.group, b.binding), block);
            }
            (_, BindingKind::UniformBuffer { .. }) => {
                let block = glsl_es::Uniform::Block {
                    block: MATERIAL_BLOCK.into(),
                    instance: MATERIAL_VAR.into(),
                };
                uniforms.insert((b.group, b.binding), block);
            }
            (_, BindingKind::Texture { .. }) => {
                textures.insert((b.group, b.binding), b.name.clone());
            }
            (_, BindingKind::Sampler { .. }) => {}
        }
    }
    let varyings: BTreeMap<u32, glsl_es::Io> = r
        .varyings
        .iter()
        .map(|v| (v.location, glsl_es::Io::new(format!("v_{}", v.name))))
        .collect();
    let (entry_point, naga_stage, inputs, outputs) = match stage {
        ShaderStage::Vertex => (
            &r.vertex_entry,
            naga::ShaderStage::Vertex,
            r.vertex_attributes
                .iter()
                .map(|a| (a.location, glsl_es::Io::new(attribute_name(a.attribute))))
                .collect(),
            varyings,
        ),
        ShaderStage::Fragment => (
            &r.fragment_entry,
            naga::ShaderStage::Fragment,
            varyings,
            [(0, glsl_es::Io::new(FRAGMENT_OUTPUT))].into(),
        ),
    };
    glsl_es::Options {
        version: glsl_es::Version::Es300,
        header: true,
        entry: Some(glsl_es::Entry {
            stage: naga_stage,
            entry_point: entry_point.clone(),
            function: function.into(),
            inputs,
            outputs,
        }),
        uniforms,
        textures,
        reserved: Vec::new(),
    }
}
