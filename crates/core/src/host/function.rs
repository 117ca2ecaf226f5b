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
//! naga's GLSL writer needs an entry point: the module gets an empty fragment one, items are
//! written whether or not it uses them (`INCLUDE_UNUSED_ITEMS`), and its `main`, always the
//! writer's last item, is cut off (checked, see [`write_glsl`]). No SPIR-V: a SPIR-V module of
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

/// The name of the empty entry point the GLSL writer is given.
const GLSL_WRAPPER: &str = "shadeloom_glsl_wrapper";

/// GLSL of the module's functions: naga writes the module with an empty fragment entry point
/// added and every item included; the entry point is the last item it writes, `void main()`
/// with an empty body, which is cut. Anything else at the end is an error, not a guess.
fn write_glsl(material: &CompiledMaterial, target: Target) -> Result<String, CompileError> {
    use naga::back::glsl;
    let error = |e: &dyn std::fmt::Display| crate::back::backend_error(target, e);
    let mut module = material.module.clone();
    module.entry_points.push(naga::EntryPoint {
        name: GLSL_WRAPPER.into(),
        stage: naga::ShaderStage::Fragment,
        early_depth_test: None,
        workgroup_size: [0; 3],
        workgroup_size_overrides: None,
        function: naga::Function::default(),
        mesh_info: None,
        task_payload: None,
        incoming_ray_payload: None,
    });
    // The module passed every check when it was compiled; this pass only recomputes the
    // analysis for the added entry point. Without flags naga leaves every function available
    // to every stage, so the writer does not skip the ones that sample with implicit
    // derivatives (fragment only) for an entry point that itself restricts nothing.
    let info = naga::valid::Validator::new(
        naga::valid::ValidationFlags::empty(),
        naga::valid::Capabilities::default(),
    )
    .validate(&module)
    .map_err(|e| error(&e.into_inner()))?;
    let mut options = crate::back::glsl_options(target);
    options.writer_flags |= glsl::WriterFlags::INCLUDE_UNUSED_ITEMS;
    let (out, _) = crate::back::write_glsl_stage(
        &module,
        &info,
        &options,
        naga::ShaderStage::Fragment,
        GLSL_WRAPPER,
    )
    .map_err(|e| error(&e))?;
    const MAIN: &str = "void main() {\n}\n\n";
    match out.strip_suffix(MAIN) {
        Some(functions) => Ok(format!("{}\n", functions.trim_end())),
        None => Err(error(&format!(
            "naga's GLSL output does not end with the empty wrapper entry point: {:?}",
            &out[out.len().saturating_sub(60)..]
        ))),
    }
}
