//! The `function` host: one function per material output and nothing else, for hosts that
//! write their own `main` (Unity custom-function nodes, Godot, a hand-written engine).
//!
//! ```text
//! fn shadeloom_color(surface: Surface, material: Material, t0: texture_2d<f32>,
//!                    t0_sampler: sampler) -> vec3<f32>
//! ```
//!
//! `Surface` carries what the live graph reads, in world space: `world_position`,
//! `world_normal` and `world_tangent` (as interpolated: the body normalizes them), `uv0`, `uv1`,
//! `color`, `occlusion`, `camera_position` (xyz), `lights` (as the frame block's) and `view`
//! (the view matrix); `Material` is the material block's struct (the reflection's `uniforms`,
//! same names and layout); each texture comes with its sampler. Parameters absent from the
//! material are left out, the list in order is the reflection's `parameters`. There is no
//! vertex stage: vertex-stage nodes (`to-tangent-space`) run in the function, per fragment,
//! which on a mesh whose normals vary across a triangle differs from the standalone host's
//! per-vertex values interpolated (measured by the Bevy render check,
//! crates/shadeloom-bevy/README.md).
//!
//! Per target: WGSL as emitted; HLSL and MSL from naga's writers over the module, which has no
//! entry point (textures and samplers stay parameters); GLSL has no separate samplers, so each
//! texture parameter becomes one combined `sampler2D` / `samplerCube` parameter (its sampler
//! parameter is dropped) and the caller passes the sampler uniform it declared under any name.
//! The GLSL comes from core's own writer over naga's IR ([`crate::back::glsl_es`]) told there
//! is no entry point (naga's GLSL writer needs one and always writes its `main`), with `main`
//! reserved so no item takes the caller's name. No SPIR-V: a SPIR-V module of
//! loose functions needs the Linkage capability, which Vulkan does not take.

use super::{Host, unsupported};
use crate::back::{ShaderContents, ShaderFile, Target};
use crate::compiled::CompiledMaterial;
use crate::emit::Shape;
use crate::error::CompileError;
use crate::reflect::{Conventions, TargetNames};

#[derive(Debug, Clone, Copy, Default)]
pub struct Function;

/// A function needs a caller in the same language: every source target, no SPIR-V.
const TARGETS: &[Target] = Target::SOURCE;

impl Host for Function {
    fn name(&self) -> &'static str {
        "function"
    }
    fn summary(&self) -> &'static str {
        "one function per material output (surface record, material values, textures as \
         parameters); no entry point, no binding"
    }
    fn shape(&self) -> Shape {
        Shape::Functions
    }
    fn targets(&self) -> &'static [Target] {
        TARGETS
    }
    fn write(
        &self,
        material: &CompiledMaterial,
        target: Target,
    ) -> Result<Vec<ShaderFile>, CompileError> {
        let text = |extension, text| {
            vec![ShaderFile {
                stage: None,
                extension,
                contents: ShaderContents::Text(text),
            }]
        };
        match target {
            Target::Wgsl => Ok(text("wgsl", material.wgsl.clone())),
            Target::GlslEs300 | Target::Glsl450 => Ok(text("glsl", write_glsl(material, target)?)),
            Target::HlslSm51 | Target::HlslSm60 => {
                let mut out = String::new();
                naga::back::hlsl::Writer::new(
                    &mut out,
                    &crate::back::hlsl_options(target),
                    &naga::back::hlsl::PipelineOptions::default(),
                )
                .write(&material.module, &material.info, None)
                .map_err(|e| crate::back::backend_error(target, e))?;
                Ok(text("hlsl", out))
            }
            Target::Msl => {
                let (out, _) = naga::back::msl::write_string(
                    &material.module,
                    &material.info,
                    &crate::back::msl_options(),
                    &naga::back::msl::PipelineOptions::default(),
                )
                .map_err(|e| crate::back::backend_error(target, e))?;
                Ok(text("metal", out))
            }
            Target::SpirV => Err(unsupported(self, target)),
        }
    }
    /// No bindings: textures, samplers and the material values are parameters, named in the
    /// reflection's `parameters` (GLSL drops the sampler parameters, see the module docs).
    fn target_names(&self, _: &CompiledMaterial) -> Result<Vec<TargetNames>, CompileError> {
        Ok(Vec::new())
    }
    fn conventions(&self) -> Vec<Conventions> {
        TARGETS
            .iter()
            .map(|t| Conventions {
                target: t.name().into(),
                clip_space: "none: the caller's main writes the position",
                depth: "none",
                front_face: "none",
            })
            .collect()
    }
}

/// GLSL of the module's functions, with no entry point; `#version` first so a caller can
/// append its own declarations and `main`.
fn write_glsl(material: &CompiledMaterial, target: Target) -> Result<String, CompileError> {
    use crate::back::glsl_es;
    let options = glsl_es::Options {
        version: match target {
            Target::Glsl450 => glsl_es::Version::Core450,
            _ => glsl_es::Version::Es300,
        },
        header: true,
        reserved: vec!["main".into()],
        ..glsl_es::Options::default()
    };
    glsl_es::write(&material.module, &material.info, &options)
        .map(|w| w.text())
        .map_err(|e| crate::back::backend_error(target, e))
}
