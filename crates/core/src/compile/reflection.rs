//! The reflection, built once after validation: the emitter's [`InterfaceRecord`] (what it
//! declared, and which node and parameter each field holds) completed with what only the
//! validated module knows (the material block's layout, the stages that use each binding, how
//! each texture is sampled) and what the host says (its name, conventions, output).
//! The frame block's layout is its description's ([`crate::frame`]), not read back.

use super::describe;
use crate::compiled::Host;
use crate::emit::{InterfaceRecord, Shape};
use crate::error::{CompileError, NagaError, NagaSource};
use crate::link::Linked;
use crate::reflect::{
    BlockLayout, MATERIAL_STRUCT, OutputInfo, OutputSlot, Reflection, UniformField,
};

/// The reflection of the validated `module` emitted with `interface`, for `host`. Each target's
/// names (which need the whole compiled material) are the host's, added by the caller.
pub(crate) fn build(
    interface: InterfaceRecord,
    linked: &Linked,
    module: &naga::Module,
    info: &naga::valid::ModuleInfo,
    host: &dyn Host,
) -> Result<Reflection, CompileError> {
    let InterfaceRecord {
        vertex_entry,
        fragment_entry,
        mut bindings,
        texture_owners,
        material_block,
        uniform_fields,
        vertex_attributes,
        varyings,
        surface,
        functions,
        parameters,
        vertex_function,
    } = interface;
    let (uniforms, uniform_size) = if uniform_fields.is_empty() {
        (Vec::new(), 0)
    } else {
        material_layout(module, uniform_fields, linked)?
    };
    let textures = bindings.iter_mut().filter(|b| {
        matches!(
            b.kind,
            crate::reflect::BindingKind::Texture { .. }
                | crate::reflect::BindingKind::Sampler { .. }
        )
    });
    for (b, owner) in textures.zip(texture_owners) {
        b.nodes = crate::emit::texture_users(linked, owner);
    }
    if let Some(block) = material_block {
        // Binding 0 of the material group: after the frame block, before the textures.
        let at = bindings
            .iter()
            .position(|b| b.group > 0)
            .unwrap_or(bindings.len());
        bindings.insert(at, block.binding(uniform_size));
    }
    let shape = host.shape();
    let mut r = Reflection {
        vertex_entry,
        fragment_entry,
        bindings,
        uniforms,
        uniform_size,
        vertex_attributes,
        varyings,
        surface,
        functions,
        parameters,
        vertex_function,
        host: host.name().into(),
        // Declared by every entry-point module, never by the function shape.
        frame: (shape == Shape::EntryPoints).then(BlockLayout::frame),
        conventions: host.conventions(),
        ..Reflection::default()
    };
    let slots = host.output_slots();
    r.slots = r
        .functions
        .iter()
        .filter_map(|f| {
            let (_, feeds) = slots.iter().find(|(o, _)| *o == f.output)?;
            Some(OutputSlot {
                output: f.output.clone(),
                feeds,
            })
        })
        .collect();
    describe::binding_stages(&mut r, module, info);
    r.sampling = describe::sampling(&r, module);
    r.output = OutputInfo {
        color_space: "linear",
        location: 0,
        ty: match shape {
            Shape::EntryPoints => "vec4<f32>".into(),
            Shape::Functions => r
                .functions
                .first()
                .map(|f| f.ty.wgsl().to_string())
                .unwrap_or_default(),
        },
    };
    Ok(r)
}

/// The material block's fields at naga's offsets (WGSL host-shareable rules), matched to the
/// struct's members by name, and the block's size.
fn material_layout(
    module: &naga::Module,
    planned: Vec<crate::emit::PlannedField>,
    linked: &Linked,
) -> Result<(Vec<UniformField>, u64), CompileError> {
    let error = |stage: &'static str, message: String, source: NagaSource| NagaError {
        stage,
        node: None,
        message,
        span: None,
        source,
    };
    let layout = module
        .types
        .iter()
        .find_map(|(_, ty)| match (&ty.name, &ty.inner) {
            (Some(name), naga::TypeInner::Struct { members, span }) if name == MATERIAL_STRUCT => {
                Some((members, *span))
            }
            _ => None,
        });
    let missing = |what: String| {
        let message = format!("{what} is missing from the parsed module");
        error(
            "reflection",
            message.clone(),
            NagaSource::Reflection(message),
        )
    };
    let (members, span) = layout.ok_or_else(|| missing(format!("the {MATERIAL_STRUCT} struct")))?;
    let mut layouter = naga::proc::Layouter::default();
    layouter
        .update(module.to_ctx())
        .map_err(|e| error("layout", e.to_string(), NagaSource::Layout(e)))?;
    // By name, once: a material with thousands of parameters (generated graphs) would make a
    // search per field quadratic.
    let by_name: rustc_hash::FxHashMap<&str, &naga::StructMember> = members
        .iter()
        .filter_map(|m| Some((m.name.as_deref()?, m)))
        .collect();
    let mut fields = Vec::with_capacity(planned.len());
    for f in planned {
        let member = by_name
            .get(f.wgsl_name.as_str())
            .ok_or_else(|| missing(format!("field `{}` of {MATERIAL_STRUCT}", f.wgsl_name)))?;
        // Named here rather than by the emitter: the strings are the reflection's alone.
        let node = &linked.ids[f.node].id;
        let live = &linked.nodes[f.node];
        let param = live.signature.params[f.param].name;
        fields.push(UniformField {
            name: format!("{node}.{param}"),
            node: node.clone(),
            param: param.to_string(),
            wgsl_name: f.wgsl_name,
            ty: f.ty,
            offset: u64::from(member.offset),
            size: u64::from(layouter[member.ty].size),
            default: live.params[f.param].clone(),
            domain: f.domain,
            scene: f.scene,
        });
    }
    Ok((fields, u64::from(span)))
}
