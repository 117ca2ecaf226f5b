//! Cross-compilation of a validated material through naga's back ends, one [`Target`] each.
//! Binding numbers for targets without bind groups come from the material's reflection
//! ([`flat_binding`]): frame block 0, material block 1 (when present), then textures in order.

use crate::compiled::CompiledMaterial;
use crate::error::CompileError;
use crate::reflect::{BindingKind, Conventions, Reflection, TargetNames, TargetSlot};
use serde::Serialize;

pub mod glsl_es;
pub(crate) mod reach;
pub(crate) mod walk;

pub use crate::target::{ShaderContents, ShaderFile, ShaderStage, Target};

/// The binding number a target without bind groups uses for a (group, binding) pair: the
/// position of the binding in the reflection, samplers included.
pub fn flat_binding(reflection: &Reflection, group: u32, binding: u32) -> Option<u32> {
    reflection
        .bindings
        .iter()
        .position(|b| b.group == group && b.binding == binding)
        .map(|i| i as u32)
}

/// The MSL argument a binding is passed as: `[[buffer(n)]]`, `[[texture(n)]]` or
/// `[[sampler(n)]]`, numbered per kind in the reflection's binding order (the frame block is
/// `buffer(0)`, the material block `buffer(1)` where the fragment reads both; textures and
/// samplers from 0). A Metal host's vertex descriptor puts its vertex buffers at
/// [`MSL_FIRST_VERTEX_BUFFER`] and above, clear of these.
pub fn msl_argument(reflection: &Reflection, group: u32, binding: u32) -> Option<MslArgument> {
    let (mut buffers, mut textures, mut samplers) = (0u8, 0u8, 0u8);
    for b in &reflection.bindings {
        let counter = match b.kind {
            BindingKind::UniformBuffer { .. } => &mut buffers,
            BindingKind::Texture { .. } => &mut textures,
            BindingKind::Sampler { .. } => &mut samplers,
        };
        let index = *counter;
        *counter += 1;
        if b.group == group && b.binding == binding {
            return Some(match b.kind {
                BindingKind::UniformBuffer { .. } => MslArgument::Buffer(index),
                BindingKind::Texture { .. } => MslArgument::Texture(index),
                BindingKind::Sampler { .. } => MslArgument::Sampler(index),
            });
        }
    }
    None
}

/// The first `[[buffer(n)]]` index free for vertex buffers: uniform blocks use the ones below
/// (the standalone interface has at most two).
pub const MSL_FIRST_VERTEX_BUFFER: u8 = 8;

/// An MSL argument table entry (see [`msl_argument`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MslArgument {
    Buffer(u8),
    Texture(u8),
    Sampler(u8),
}

impl std::fmt::Display for MslArgument {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            MslArgument::Buffer(n) => write!(f, "buffer({n})"),
            MslArgument::Texture(n) => write!(f, "texture({n})"),
            MslArgument::Sampler(n) => write!(f, "sampler({n})"),
        }
    }
}

/// naga's resource map for the standalone entry points: every binding at its
/// [`msl_argument`], the same in both stages.
fn msl_resource_map(material: &CompiledMaterial) -> naga::back::msl::EntryPointResourceMap {
    use naga::back::msl::{BindSamplerTarget, BindTarget, EntryPointResources};
    let r = &material.reflection;
    let mut resources = EntryPointResources::default();
    for b in &r.bindings {
        let Some(argument) = msl_argument(r, b.group, b.binding) else {
            continue;
        };
        let target = match argument {
            MslArgument::Buffer(n) => BindTarget {
                buffer: Some(n),
                ..BindTarget::default()
            },
            MslArgument::Texture(n) => BindTarget {
                texture: Some(n),
                ..BindTarget::default()
            },
            MslArgument::Sampler(n) => BindTarget {
                sampler: Some(BindSamplerTarget::Resource(n)),
                ..BindTarget::default()
            },
        };
        let binding = naga::ResourceBinding {
            group: b.group,
            binding: b.binding,
        };
        resources.resources.insert(binding, target);
    }
    [&r.vertex_entry, &r.fragment_entry]
        .into_iter()
        .map(|entry| (entry.clone(), resources.clone()))
        .collect()
}

pub(crate) fn backend_error(target: Target, e: impl std::fmt::Display) -> CompileError {
    CompileError::Backend {
        target: target.name().to_string(),
        message: e.to_string(),
    }
}

/// Textures (each with its sampler) one fragment stage may bind on every target: the minimum
/// that WebGPU (`maxSampledTexturesPerShaderStage`, `maxSamplersPerShaderStage`), GLSL ES 3.00
/// and 4.50 (`gl_MaxTextureImageUnits`), Direct3D (16 sampler slots) and Metal guarantee.
pub const MAX_TEXTURES_PER_STAGE: usize = 16;

/// Refuses a material a target is not guaranteed to run, instead of writing source its
/// compiler rejects (GLSL 4.50 at 41 textures: flat bindings past gl_MaxCombinedTextureImageUnits).
fn check_limits(material: &CompiledMaterial, target: Target) -> Result<(), CompileError> {
    let textures = material.reflection.textures().count();
    if textures > MAX_TEXTURES_PER_STAGE {
        return Err(backend_error(
            target,
            format!(
                "the material binds {textures} textures in its fragment stage; {} guarantees \
                 {MAX_TEXTURES_PER_STAGE} (combine maps into channels or atlases)",
                target.name()
            ),
        ));
    }
    Ok(())
}

/// Writes the material for `target`, as the host it was compiled for lays it out.
pub fn write(material: &CompiledMaterial, target: Target) -> Result<Vec<ShaderFile>, CompileError> {
    check_limits(material, target)?;
    material.host.write(material, target)
}

/// The standalone host's files: both entry points through naga's back end for `target` with
/// its default naming.
pub fn write_entry_points(
    material: &CompiledMaterial,
    target: Target,
) -> Result<Vec<ShaderFile>, CompileError> {
    let module = &material.module;
    let info = &material.info;
    let stages = [
        (
            ShaderStage::Vertex,
            naga::ShaderStage::Vertex,
            material.reflection.vertex_entry.as_str(),
        ),
        (
            ShaderStage::Fragment,
            naga::ShaderStage::Fragment,
            material.reflection.fragment_entry.as_str(),
        ),
    ];
    match target {
        Target::Wgsl => {
            // The emitted source itself, which is what naga validated; round-tripping through
            // naga's writer would only lose the comments a reader needs.
            Ok(vec![ShaderFile {
                stage: None,
                extension: "wgsl",
                contents: ShaderContents::Text(material.wgsl.clone()),
            }])
        }
        Target::GlslEs300 | Target::Glsl450 => {
            use naga::back::glsl;
            let mut binding_map = glsl::BindingMap::default();
            if target == Target::Glsl450 {
                for b in &material.reflection.bindings {
                    if let Some(flat) = flat_binding(&material.reflection, b.group, b.binding) {
                        binding_map.insert(
                            naga::ResourceBinding {
                                group: b.group,
                                binding: b.binding,
                            },
                            flat as u8,
                        );
                    }
                }
            }
            let options = glsl::Options {
                binding_map,
                ..glsl_options(target)
            };
            let mut files = Vec::new();
            for (stage, naga_stage, entry) in stages {
                let (out, _) = write_glsl_stage(module, info, &options, naga_stage, entry)
                    .map_err(|e| backend_error(target, e))?;
                files.push(ShaderFile::glsl_stage(stage, out));
            }
            Ok(files)
        }
        Target::HlslSm51 | Target::HlslSm60 => {
            use naga::back::hlsl;
            let options = hlsl_options(target);
            let pipeline = hlsl::PipelineOptions::default();
            let mut out = String::new();
            hlsl::Writer::new(&mut out, &options, &pipeline)
                .write(module, info, None)
                .map_err(|e| backend_error(target, e))?;
            Ok(vec![ShaderFile {
                stage: None,
                extension: "hlsl",
                contents: ShaderContents::Text(out),
            }])
        }
        Target::Msl => {
            use naga::back::msl;
            // Every binding mapped, and a missing one an error rather than naga's
            // `[[user(fake0)]]` placeholder.
            let options = msl::Options {
                per_entry_point_map: msl_resource_map(material),
                fake_missing_bindings: false,
                ..msl_options()
            };
            let (out, _) =
                msl::write_string(module, info, &options, &msl::PipelineOptions::default())
                    .map_err(|e| backend_error(target, e))?;
            Ok(vec![ShaderFile {
                stage: None,
                extension: "metal",
                contents: ShaderContents::Text(out),
            }])
        }
        Target::SpirV => {
            use naga::back::spv;
            // No DEBUG flag: its OpSource names WGSL, which older SPIRV-Tools reject.
            let options = spv::Options {
                lang_version: (1, 0),
                flags: spv::WriterFlags::ADJUST_COORDINATE_SPACE
                    | spv::WriterFlags::LABEL_VARYINGS
                    | spv::WriterFlags::CLAMP_FRAG_DEPTH,
                ..Default::default()
            };
            let words = spv::write_vec(module, info, &options, None)
                .map_err(|e| backend_error(target, e))?;
            Ok(vec![ShaderFile {
                stage: None,
                extension: "spv",
                contents: ShaderContents::SpirV(words),
            }])
        }
    }
}

/// naga's GLSL options for `target` (GLSL ES 3.00 or 4.50), no binding map: the one home of
/// the version and flags every host starts from.
pub(crate) fn glsl_options(target: Target) -> naga::back::glsl::Options {
    naga::back::glsl::Options {
        version: if target == Target::Glsl450 {
            naga::back::glsl::Version::Desktop(450)
        } else {
            naga::back::glsl::Version::Embedded {
                version: 300,
                is_webgl: false,
            }
        },
        ..Default::default()
    }
}

/// One stage of `module` as GLSL under `options`: the text and the names naga chose. The one
/// place naga's GLSL writer is driven (the standalone host's files and names; the webgl2,
/// three and function hosts write through [`glsl_es`], whose names are theirs).
pub(crate) fn write_glsl_stage(
    module: &naga::Module,
    info: &naga::valid::ModuleInfo,
    options: &naga::back::glsl::Options,
    stage: naga::ShaderStage,
    entry: &str,
) -> Result<(String, naga::back::glsl::ReflectionInfo), naga::back::glsl::Error> {
    use naga::back::glsl;
    let pipeline = glsl::PipelineOptions {
        shader_stage: stage,
        entry_point: entry.to_string(),
        multiview: None,
    };
    let mut out = String::new();
    let reflection = glsl::Writer::new(
        &mut out,
        module,
        info,
        options,
        &pipeline,
        naga::proc::BoundsCheckPolicies::default(),
    )?
    .write()?;
    Ok((out, reflection))
}

/// naga's HLSL options for `target` (SM 5.1 or 6.0).
pub(crate) fn hlsl_options(target: Target) -> naga::back::hlsl::Options {
    naga::back::hlsl::Options {
        shader_model: if target == Target::HlslSm51 {
            naga::back::hlsl::ShaderModel::V5_1
        } else {
            naga::back::hlsl::ShaderModel::V6_0
        },
        ..Default::default()
    }
}

/// naga's MSL options: Metal 2.1.
pub(crate) fn msl_options() -> naga::back::msl::Options {
    naga::back::msl::Options {
        lang_version: (2, 1),
        ..Default::default()
    }
}

/// The standalone host's names and slots of every binding for every target: GLSL's from naga's
/// `ReflectionInfo` (its writers run once per stage), the others by the binding rules of the
/// options [`write_entry_points`] passes (naga's defaults: HLSL `register(<b|t|s><binding>,
/// space<group>)` with samplers through naga's sampler heap; SPIR-V set/binding = group/binding).
pub fn target_names(material: &CompiledMaterial) -> Result<Vec<TargetNames>, CompileError> {
    let r = &material.reflection;
    let bodiless = bodiless(&material.module);
    let mut all = Vec::new();
    for target in Target::ALL {
        let mut names = TargetNames {
            target: target.name().into(),
            ..TargetNames::default()
        };
        let glsl = match target {
            Target::GlslEs300 | Target::Glsl450 => Some(glsl_names(material, &bodiless, target)?),
            _ => None,
        };
        for b in &r.bindings {
            let mut slot = TargetSlot {
                group: b.group,
                binding: b.binding,
                ..TargetSlot::default()
            };
            let is_sampler = matches!(b.kind, BindingKind::Sampler { .. });
            match target {
                Target::Wgsl => {
                    slot.name = Some(b.name.clone());
                    slot.set = Some(b.group);
                    slot.slot = Some(b.binding);
                }
                Target::SpirV => {
                    slot.set = Some(b.group);
                    slot.slot = Some(b.binding);
                }
                Target::GlslEs300 | Target::Glsl450 => {
                    let per_stage = glsl.as_ref().and_then(|g| g.get(&(b.group, b.binding)));
                    if let Some((vertex, fragment)) = per_stage {
                        slot.vertex_name = vertex.clone();
                        slot.fragment_name = fragment.clone();
                    }
                    if target == Target::Glsl450 && !is_sampler {
                        slot.slot = flat_binding(r, b.group, b.binding);
                    }
                    if is_sampler {
                        slot.note = Some(
                            "GLSL has no separate samplers: set this state on the texture's combined sampler"
                                .into(),
                        );
                    }
                }
                Target::HlslSm51 | Target::HlslSm60 => {
                    slot.set = Some(b.group);
                    match b.kind {
                        BindingKind::UniformBuffer { .. } => {
                            slot.register = Some(format!("b{}", b.binding));
                        }
                        BindingKind::Texture { .. } => {
                            slot.register = Some(format!("t{}", b.binding));
                        }
                        BindingKind::Sampler { .. } => {
                            slot.note = Some(format!(
                                "naga's sampler heap: nagaSamplerHeap (s0, space0) indexed by nagaGroup{g}SamplerIndexArray[{binding}] (StructuredBuffer<uint> at t{g}, space255)",
                                g = b.group,
                                binding = b.binding
                            ));
                        }
                    }
                }
                Target::Msl => {
                    slot.register = msl_argument(r, b.group, b.binding).map(|a| a.to_string());
                }
            }
            names.bindings.push(slot);
        }
        names.attributes = r
            .vertex_attributes
            .iter()
            .map(|a| {
                let name = match target {
                    Target::GlslEs300 | Target::Glsl450 => format!("_p2vs_location{}", a.location),
                    _ => crate::emit::vertex_argument(a.attribute).to_string(),
                };
                (a.location, name)
            })
            .collect();
        all.push(names);
    }
    Ok(all)
}

/// Per (group, binding): the GLSL names naga gave it in the vertex and the fragment stage.
type GlslStageNames = std::collections::BTreeMap<(u32, u32), (Option<String>, Option<String>)>;

/// The module as naga's GLSL writer needs it to name the bindings: the same types, constants,
/// globals and function signatures, every body (with its expressions and locals) empty. The
/// writer names uniform blocks and textures while it writes the globals, from the types' names
/// and what each entry point uses and samples, which the validation info (`material.info`, kept
/// as it is) records; no body is read for it. Writing the real bodies, twice per GLSL version,
/// only to learn these names was 6% of a 100,000-node compile.
fn bodiless(module: &naga::Module) -> naga::Module {
    let signature_only = |f: &naga::Function| naga::Function {
        name: f.name.clone(),
        arguments: f.arguments.clone(),
        result: f.result.clone(),
        ..naga::Function::default()
    };
    let mut functions = naga::Arena::new();
    for (_, f) in module.functions.iter() {
        functions.append(signature_only(f), naga::Span::UNDEFINED);
    }
    naga::Module {
        types: module.types.clone(),
        special_types: module.special_types.clone(),
        constants: module.constants.clone(),
        overrides: module.overrides.clone(),
        global_variables: module.global_variables.clone(),
        global_expressions: module.global_expressions.clone(),
        functions,
        entry_points: module
            .entry_points
            .iter()
            .map(|ep| naga::EntryPoint {
                name: ep.name.clone(),
                stage: ep.stage,
                early_depth_test: ep.early_depth_test,
                workgroup_size: ep.workgroup_size,
                workgroup_size_overrides: ep.workgroup_size_overrides,
                function: signature_only(&ep.function),
                mesh_info: ep.mesh_info.clone(),
                task_payload: ep.task_payload,
                incoming_ray_payload: ep.incoming_ray_payload,
            })
            .collect(),
        ..naga::Module::default()
    }
}

fn glsl_names(
    material: &CompiledMaterial,
    bodiless: &naga::Module,
    target: Target,
) -> Result<GlslStageNames, CompileError> {
    let r = &material.reflection;
    let mut names = GlslStageNames::new();
    for (fragment, stage, entry) in [
        (false, naga::ShaderStage::Vertex, &r.vertex_entry),
        (true, naga::ShaderStage::Fragment, &r.fragment_entry),
    ] {
        let (_, info) = write_glsl_stage(
            bodiless,
            &material.info,
            &glsl_options(target),
            stage,
            entry,
        )
        .map_err(|e| backend_error(target, e))?;
        let found = info.uniforms.iter().map(|(h, n)| (*h, n.clone())).chain(
            info.texture_mapping
                .iter()
                .map(|(n, m)| (m.texture, n.clone())),
        );
        for (handle, name) in found {
            if let Some(rb) = material.module.global_variables[handle].binding {
                let entry = names.entry((rb.group, rb.binding)).or_default();
                if fragment {
                    entry.1 = Some(name);
                } else {
                    entry.0 = Some(name);
                }
            }
        }
    }
    Ok(names)
}

/// The standalone host's conventions per target (naga's coordinate flags as
/// [`write_entry_points`] sets them).
pub fn conventions() -> Vec<Conventions> {
    let webgpu = |target: Target| Conventions {
        target: target.name().into(),
        clip_space: "as WebGPU: NDC y up, x right; view_proj as wgpu builds it (framebuffer origin top-left)",
        depth: "NDC z in [0, 1]",
        front_face: "counter-clockwise on screen; back faces culled",
    };
    Target::ALL
        .into_iter()
        .map(|target| match target {
            Target::GlslEs300 | Target::Glsl450 => Conventions {
                target: target.name().into(),
                clip_space: "y negated and z remapped to [-w, w] in the vertex stage (naga's ADJUST_COORDINATE_SPACE, for wgpu's GL back end, which renders flipped and flips on present): drawn by a plain GL host with the WebGPU view_proj the picture is upside down; use the webgl2 host",
                depth: "NDC z in [-1, 1] (remapped from [0, 1])",
                front_face: "clockwise in a plain GL framebuffer (the flip reverses it)",
            },
            Target::SpirV => Conventions {
                target: target.name().into(),
                clip_space: "y negated in the vertex stage (naga's ADJUST_COORDINATE_SPACE) for Vulkan's y-down clip space: with the WebGPU view_proj and a positive-height viewport the picture is upright",
                depth: "NDC z in [0, 1]",
                front_face: "counter-clockwise on screen",
            },
            _ => webgpu(target),
        })
        .collect()
}

/// Size of a module as SPIR-V: what the example materials' cost is tracked by.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub struct SpirvSize {
    pub words: usize,
    pub instructions: usize,
}

/// The material's SPIR-V size without debug info (the writer flags of [`Target::SpirV`]).
pub fn spirv_size(material: &CompiledMaterial) -> Result<SpirvSize, CompileError> {
    spirv_size_of(&material.module, &material.info)
}

/// [`spirv_size`] of any validated module (hand-written WGSL in benchmarks).
pub fn spirv_size_of(
    module: &naga::Module,
    info: &naga::valid::ModuleInfo,
) -> Result<SpirvSize, CompileError> {
    let options = naga::back::spv::Options {
        flags: naga::back::spv::WriterFlags::empty(),
        ..Default::default()
    };
    let words = naga::back::spv::write_vec(module, info, &options, None)
        .map_err(|e| backend_error(Target::SpirV, e))?;
    // After the 5-word header each instruction's first word holds its word count in the high
    // half.
    let (mut at, mut instructions) = (5, 0);
    while at < words.len() {
        instructions += 1;
        at += ((words[at] >> 16) as usize).max(1);
    }
    Ok(SpirvSize {
        words: words.len(),
        instructions,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Registry, SceneInfo, material::load_str};

    /// The bodiless module names every binding as the whole module does, in both GLSL versions
    /// and both stages (uniform blocks are numbered by use within a stage, which only the
    /// validation info knows).
    #[test]
    fn bodiless_module_gives_the_writers_names() {
        let text = r#"Material(
            name: "names",
            uniforms: { "tint": (type: "vec3", default: [1.0, 0.5, 0.25]) },
            nodes: {
                "lit": (kind: "math", options: { "op": "multiply", "type": "vec3" },
                        inputs: { "a": "tint", "b": "@normal" }),
            },
            outputs: { "color": "lit" },
        )"#;
        let graph = load_str(text, "names.ron", &Registry::with_std()).unwrap();
        let material = crate::compile(&graph, &SceneInfo::default()).unwrap();
        let stripped = bodiless(&material.module);
        assert!(stripped.functions.iter().all(|(_, f)| f.body.is_empty()));
        for target in [Target::GlslEs300, Target::Glsl450] {
            let whole = glsl_names(&material, &material.module, target).unwrap();
            let learned = glsl_names(&material, &stripped, target).unwrap();
            assert_eq!(whole, learned, "{}", target.name());
            // The fragment stage reads no frame field here: its first block is the material's.
            let material_block = learned.get(&(1, 0)).and_then(|(_, f)| f.as_deref());
            assert_eq!(
                material_block,
                Some("Material_block_0Fragment"),
                "{learned:?}"
            );
        }
    }
}
