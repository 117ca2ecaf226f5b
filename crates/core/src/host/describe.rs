//! The parts of the reflection read from the validated naga module, the same for every host:
//! which stages use each binding, the frame block's layout, and how each texture is sampled.

use crate::reflect::{
    BlockLayout, FRAME_STRUCT, FieldLayout, LevelOfDetail, Reflection, TextureSampling,
};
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

const FRAME_DOCS: &[(&str, &str)] = &[
    (
        "view_proj",
        "projection * view; column-major (see conventions for its clip space)",
    ),
    ("view", "world to view; its upper 3x3 is the view rotation"),
    ("model", "object to world"),
    (
        "normal_matrix",
        "inverse transpose of model (upper 3x3 used)",
    ),
    ("camera_position", "world-space camera position, w = 1"),
    ("lights", "four lights; unused ones hold zero colour"),
    (
        "position",
        "w = 0: direction towards the light (xyz); w = 1: point light at xyz",
    ),
    ("color", "linear radiance (rgb), w unused"),
];

/// The frame block's fields with naga's offsets and sizes.
pub(crate) fn frame_layout(module: &naga::Module) -> Option<BlockLayout> {
    let mut layouter = naga::proc::Layouter::default();
    layouter.update(module.to_ctx()).ok()?;
    let (handle, span) = module.types.iter().find_map(|(h, t)| match &t.inner {
        naga::TypeInner::Struct { span, .. } if t.name.as_deref() == Some(FRAME_STRUCT) => {
            Some((h, *span))
        }
        _ => None,
    })?;
    Some(BlockLayout {
        size: u64::from(span),
        fields: struct_fields(module, &layouter, handle),
    })
}

fn struct_fields(
    module: &naga::Module,
    layouter: &naga::proc::Layouter,
    ty: Handle<naga::Type>,
) -> Vec<FieldLayout> {
    let naga::TypeInner::Struct { members, .. } = &module.types[ty].inner else {
        return Vec::new();
    };
    members
        .iter()
        .map(|m| {
            let name = m.name.clone().unwrap_or_default();
            let (stride, element, ty_name) = match module.types[m.ty].inner {
                naga::TypeInner::Array { base, stride, size } => {
                    let count = match size {
                        naga::ArraySize::Constant(n) => n.get().to_string(),
                        _ => "?".into(),
                    };
                    let base_name = module.types[base].name.clone().unwrap_or_default();
                    (
                        Some(u64::from(stride)),
                        struct_fields(module, layouter, base),
                        format!("array<{base_name}, {count}>"),
                    )
                }
                ref other => (None, Vec::new(), wgsl_type_name(other)),
            };
            FieldLayout {
                doc: FRAME_DOCS
                    .iter()
                    .find(|(n, _)| *n == name)
                    .map_or("", |(_, d)| d),
                name,
                ty: ty_name,
                offset: u64::from(m.offset),
                size: u64::from(layouter[m.ty].size),
                stride,
                element,
            }
        })
        .collect()
}

fn wgsl_type_name(t: &naga::TypeInner) -> String {
    match t {
        naga::TypeInner::Matrix { columns, rows, .. } => {
            format!("mat{}x{}<f32>", *columns as u8, *rows as u8)
        }
        naga::TypeInner::Vector { size, .. } => format!("vec{}<f32>", *size as u8),
        naga::TypeInner::Scalar(_) => "f32".into(),
        _ => "?".into(),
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
