//! The parts of the reflection read from the validated naga module, the same for every host:
//! which stages use each binding and how each texture is sampled.

use crate::reflect::{LevelOfDetail, Reflection, TextureSampling};
use crate::sampler::SamplerState;
use crate::signature::Stage;
use naga::{Expression, Handle, SampleLevel};

/// Each binding's stages: the entry points whose analysis shows a use of its global (a stage
/// that only declares the block does not count; naga's writers leave such globals out).
pub(crate) fn binding_stages(
    r: &mut Reflection,
    module: &naga::Module,
    info: &naga::valid::ModuleInfo,
) {
    if module.entry_points.is_empty() {
        return;
    }
    for b in &mut r.bindings {
        let global = module.global_variables.iter().find(|(_, g)| {
            g.binding
                .is_some_and(|rb| rb.group == b.group && rb.binding == b.binding)
        });
        let Some((handle, _)) = global else { continue };
        b.stages = module
            .entry_points
            .iter()
            .enumerate()
            .filter(|(i, _)| !info.get_entry_point(*i)[handle].is_empty())
            .filter_map(|(_, ep)| match ep.stage {
                naga::ShaderStage::Vertex => Some(Stage::Vertex),
                naga::ShaderStage::Fragment => Some(Stage::Fragment),
                _ => None,
            })
            .collect();
    }
}

/// How each texture binding is sampled, from the lookups in every function of the module.
pub(crate) fn sampling(r: &Reflection, module: &naga::Module) -> Vec<TextureSampling> {
    let mut out: Vec<TextureSampling> = r
        .textures()
        .filter_map(|(b, desc, sampler_binding)| {
            let sampler = r
                .bindings
                .iter()
                .find(|s| s.group == b.group && s.binding == sampler_binding)?;
            let state = SamplerState::for_texture(desc);
            Some(TextureSampling {
                texture: b.name.clone(),
                sampler: sampler.name.clone(),
                filter: state.filter_name(),
                address_mode: state.wrap.name(),
                color_space: desc.color_space,
                lookups: Vec::new(),
                levels: Vec::new(),
                needs_mips: false,
            })
        })
        .collect();
    let functions = module
        .functions
        .iter()
        .map(|(_, f)| f)
        .chain(module.entry_points.iter().map(|e| &e.function));
    for f in functions {
        for (_, e) in f.expressions.iter() {
            let Expression::ImageSample { image, level, .. } = e else {
                continue;
            };
            let Some(name) = resource_name(module, f, *image) else {
                continue;
            };
            let Some(t) = out.iter_mut().find(|t| t.texture == name) else {
                continue;
            };
            let (kind, mips) = match level {
                SampleLevel::Auto | SampleLevel::Bias(_) => ("implicit", true),
                SampleLevel::Gradient { .. } => ("gradient", true),
                SampleLevel::Zero => ("level", false),
                SampleLevel::Exact(level) => {
                    let lod = level_of_detail(r, module, f, *level);
                    let mips = lod.value != Some(0.0);
                    if !t.levels.contains(&lod) {
                        t.levels.push(lod);
                    }
                    ("level", mips)
                }
            };
            if !t.lookups.contains(&kind) {
                t.lookups.push(kind);
            }
            t.needs_mips |= mips;
        }
    }
    for t in &mut out {
        t.lookups.sort_unstable();
    }
    out
}

/// The name of the texture a sample reads: a global (entry-point shape) or a parameter of the
/// function (function shape).
fn resource_name(
    module: &naga::Module,
    f: &naga::Function,
    e: Handle<Expression>,
) -> Option<String> {
    match f.expressions[e] {
        Expression::GlobalVariable(g) => module.global_variables[g].name.clone(),
        Expression::FunctionArgument(k) => f.arguments.get(k as usize)?.name.clone(),
        _ => None,
    }
}

/// A level expression: a literal, or a field of the material block (a uniform with a default).
fn level_of_detail(
    r: &Reflection,
    module: &naga::Module,
    f: &naga::Function,
    e: Handle<Expression>,
) -> LevelOfDetail {
    let unknown = LevelOfDetail {
        uniform: None,
        value: None,
    };
    let mut e = e;
    if let Expression::Load { pointer } = f.expressions[e] {
        e = pointer;
    }
    match f.expressions[e] {
        Expression::Literal(naga::Literal::F32(v)) => LevelOfDetail {
            uniform: None,
            value: Some(v),
        },
        Expression::AccessIndex { base, index } => {
            let from_material = match f.expressions[base] {
                Expression::GlobalVariable(g) => {
                    module.global_variables[g].name.as_deref() == Some(crate::reflect::MATERIAL_VAR)
                }
                Expression::FunctionArgument(k) => {
                    f.arguments.get(k as usize).and_then(|a| a.name.as_deref())
                        == Some(crate::reflect::MATERIAL_VAR)
                }
                _ => false,
            };
            match r.uniforms.get(index as usize) {
                Some(field) if from_material => LevelOfDetail {
                    uniform: Some(field.name.clone()),
                    value: field.default.0.first().copied(),
                },
                _ => unknown,
            }
        }
        _ => unknown,
    }
}
