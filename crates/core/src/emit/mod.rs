//! WGSL emission of a [`Linked`] graph: one module with a vertex and a fragment entry point,
//! only the bindings, attributes and varyings live nodes need, helpers once each, and a
//! [`SourceMap`] from byte ranges to the node that wrote them.
//!
//! - [`crate::builder`] (the layer below): every identifier, the typed expressions, the
//!   [`NodeBuilder`] nodes write with, liveness and the text of statements;
//! - [`interface`]: bindings, attributes, varyings and the uniform block, decided first;
//! - [`shared`]: the [`Shape`] and what every body builder reads;
//! - [`prologue`]: where each builtin's value comes from (attributes, varyings, the frame);
//! - [`entry`]: the bodies (the prologue, the nodes, the stores) in either shape.

mod entry;
mod prologue;
mod shared;
pub(crate) use prologue::vertex_argument;
mod function;
mod host_interface;
mod interface;
mod source_map;

/// The builder nodes write with lives a layer below ([`crate::builder`]); re-exported here
/// because emission is where its statements become a module.
pub use crate::builder::{Expr, Helper, NodeBuilder, Snippet, Texture, Ty, Var, select};
pub use host_interface::{GENERATED_HEADER, HostInterface};
pub use shared::Shape;
pub use source_map::SourceMap;

use crate::builder::expr::ValueId;
use crate::builder::names::Names;
use crate::builder::render::{self, Body};
use crate::error::GraphError;
use crate::link::Linked;
use crate::reflect::{
    Binding, BindingKind, FRAGMENT_ENTRY, MATERIAL_STRUCT, MATERIAL_VAR, OutputFunction,
    SurfaceField, VERTEX_ENTRY, Varying, VertexAttribute,
};
use crate::signature::Stage;
use crate::types::ValueType;
use entry::VaryingSource;
use function::{Function, Parameter, render_bodies, write_function};
pub(crate) use interface::{MaterialBlock, PlannedField, texture_users};
use shared::Shared;
use std::collections::{BTreeMap, BTreeSet};
use std::fmt::Write;

/// Emitted WGSL, its source map and the interface the emitter decided.
#[derive(Debug, Clone)]
pub struct Emitted {
    pub wgsl: String,
    pub source_map: SourceMap,
    pub(crate) interface: InterfaceRecord,
}

/// What the emitter decided about the module's interface. The reflection is built from it
/// once, after naga has validated the module ([`crate::compile`]): naga's layout gives the
/// material block's offsets, its analysis the stages, the host the target names.
#[derive(Debug, Clone, Default)]
pub(crate) struct InterfaceRecord {
    /// Entry-point names (empty in the function shape).
    pub vertex_entry: String,
    pub fragment_entry: String,
    /// The frame block, textures and samplers (the function shape: textures and samplers).
    pub bindings: Vec<Binding>,
    /// The owner of each texture and sampler binding, in their order (the reflection lists
    /// their readers).
    pub texture_owners: Vec<usize>,
    pub material_block: Option<MaterialBlock>,
    pub uniform_fields: Vec<PlannedField>,
    pub vertex_attributes: Vec<VertexAttribute>,
    pub varyings: Vec<Varying>,
    pub surface: Vec<SurfaceField>,
    pub functions: Vec<OutputFunction>,
    pub parameters: Vec<String>,
    /// Function shape with a host vertex stage: the function computing the varyings.
    pub vertex_function: Option<String>,
}

/// Emits the module in the standalone shape ([`Shape::EntryPoints`]).
pub fn emit(linked: &Linked) -> Result<Emitted, GraphError> {
    emit_shaped(linked, Shape::EntryPoints)
}

/// Emits the module in `shape`, with the default header and every surface field fed.
pub fn emit_shaped(linked: &Linked, shape: Shape) -> Result<Emitted, GraphError> {
    emit_for(linked, &HostInterface::new(shape))
}

/// Emits the module as `host` chose: the body is the same graph code either way; the shape
/// decides what feeds it (varyings and bindings, or a surface record and parameters).
pub fn emit_for(linked: &Linked, host: &HostInterface) -> Result<Emitted, GraphError> {
    // The module's expression nodes live until it is written, and go together.
    let _nodes = crate::builder::expr::Scope::open();
    let shape = host.shape;
    // The entry-point shape draws the material: its fragment writes `color`.
    if shape == Shape::EntryPoints
        && let Some(e) = crate::link::missing_color_output(
            linked.outputs.iter().map(|(name, _, _)| name.as_str()),
            linked.outputs_location.clone(),
        )
    {
        return Err(e);
    }
    for (output, feed, ty) in &linked.outputs {
        if let Err(message) = (host.check_output)(output, *ty) {
            let node = match feed {
                crate::link::Feed::Node { node, .. } => linked.ids[*node].clone(),
                _ => crate::error::NodeAt::unlocated(&linked.name),
            };
            return Err(GraphError::BadNode {
                node,
                message: format!("material output `{output}`: {message}"),
            });
        }
    }
    // About four names per node (outputs, and the lets of the larger nodes: 132 for
    // gltf_pbr's 33): a small material allocates a small table.
    let mut names = Names::with_capacity(linked.nodes.len() * 4);
    let prefixes = shared::Prefixes::new(linked.nodes.len());
    // Output ports first: `n<topological index>_<port>`, the names a reader of the WGSL sees.
    let outputs = shared::PerNode::build(linked.nodes.len(), |k, values| {
        let sig = &linked.nodes[k].signature;
        let prefix = prefixes.get(k);
        values.extend(sig.outputs.iter().map(|o| {
            let resource = o.ty.is_resource() && sig.resources.iter().any(|r| r.name == o.name);
            (!resource).then(|| names.value(prefix, o.name))
        }));
    });
    let interface = interface::plan(linked, &mut names)?;
    let shared = Shared {
        linked,
        interface: &interface,
        params: entry::param_exprs(linked, &interface),
        outputs,
        prefixes,
        shape,
        host_vertex: shape == Shape::Functions
            && host
                .vertex_surface
                .is_some_and(|fills| vertex_nodes_fit(linked, fills)),
    };
    if shape == Shape::Functions {
        return emit_functions(&shared, names, host);
    }
    let varyings = varyings(linked, &interface, &shared.outputs, &names);
    let vertex =
        names.scoped(|names| entry::stage_body(&shared, names, Stage::Vertex, &varyings))?;
    let fragment =
        names.scoped(|names| entry::stage_body(&shared, names, Stage::Fragment, &varyings))?;

    // Bodies first (they decide which helpers are called), then the module in reading order.
    let mut map = SourceMap::new(linked.ids.clone());
    let (bodies, helpers) = render_bodies(linked, &mut names, &[&vertex, &fragment])?;
    let counters = function::cost_declarations(&[&vertex, &fragment]);

    let mut w = String::with_capacity(4096 + linked.nodes.len() * 96);
    // No user text (material name, node ids) is written, not even in comments.
    write_header(&mut w, host);
    let mut ranges = Vec::new();
    interface::write_declarations(&interface, &mut w, &mut ranges);
    w.push_str("\nstruct Varyings {\n    @builtin(position) clip_position: vec4<f32>,\n");
    for (v, _) in &varyings {
        let _ = writeln!(
            w,
            "    @location({}) {}: {},",
            v.location,
            v.name,
            v.ty.wgsl()
        );
    }
    w.push_str("}\n");
    if !counters.is_empty() {
        w.push('\n');
        w.push_str(&counters);
    }
    if !helpers.is_empty() {
        w.push('\n');
    }
    render::write_helpers(&helpers, &mut w, &mut ranges);

    // Vertex inputs are entry-point arguments: an input struct costs SPIR-V a composite and
    // its extracts.
    let arguments: Vec<Parameter> = interface
        .vertex_attributes
        .iter()
        .map(|a| Parameter {
            attribute: {
                let mut at = String::from("@location(");
                crate::types::push_decimal(&mut at, a.location as usize);
                at.push_str(") ");
                at
            },
            name: prologue::vertex_argument(a.attribute).to_string(),
            ty: a.ty.wgsl().to_string(),
        })
        .collect();
    let [vertex_body, fragment_body]: [_; 2] = bodies.try_into().expect("two bodies");
    w.push('\n');
    write_function(
        &mut w,
        &mut ranges,
        &Function {
            attribute: "@vertex\n",
            name: VERTEX_ENTRY,
            parameters: &arguments,
            returns: "Varyings",
            part_returns: "Varyings",
            output_var: Some(("out", "Varyings")),
        },
        vertex_body,
        &mut names,
    );
    w.push('\n');
    let fragment_input = [Parameter {
        attribute: String::new(),
        name: "fragment".into(),
        ty: "Varyings".into(),
    }];
    write_function(
        &mut w,
        &mut ranges,
        &Function {
            attribute: "@fragment\n",
            name: FRAGMENT_ENTRY,
            parameters: &fragment_input,
            returns: "@location(0) vec4<f32>",
            part_returns: "vec4<f32>",
            output_var: None,
        },
        fragment_body,
        &mut names,
    );
    for (r, k) in ranges {
        map.push(r, k);
    }

    let record = InterfaceRecord {
        vertex_entry: VERTEX_ENTRY.into(),
        fragment_entry: FRAGMENT_ENTRY.into(),
        bindings: interface.bindings,
        texture_owners: interface.texture_owners,
        material_block: interface.material_block,
        uniform_fields: interface.uniform_fields,
        vertex_attributes: interface.vertex_attributes,
        varyings: varyings.into_iter().map(|(v, _)| v).collect(),
        ..InterfaceRecord::default()
    };
    Ok(Emitted {
        wgsl: w,
        source_map: map,
        interface: record,
    })
}

/// The function shape: the surface record and material structs, the helpers, and one function
/// per material output taking the surface, the material block's values and each texture with
/// its sampler as parameters. No binding, no entry point.
fn emit_functions(
    shared: &Shared,
    mut names: Names,
    host: &HostInterface,
) -> Result<Emitted, GraphError> {
    let linked = shared.linked;
    let interface = shared.interface;
    let surface_var = names.fresh("", shared::SURFACE_VAR);
    let function_names: Vec<String> = linked
        .outputs
        .iter()
        .enumerate()
        .map(|(k, (name, _, _))| {
            if name == crate::graph::COLOR_OUTPUT {
                names.fresh("", "shadeloom_color")
            } else {
                names.fresh("", &format!("shadeloom_output{k}"))
            }
        })
        .collect();
    // The vertex-stage outputs the functions read, by their value names: computed at the
    // caller's rate, or per vertex by a host with a vertex stage of its own.
    let node_varyings: Vec<(Varying, VaryingSource)> =
        varyings(linked, interface, &shared.outputs, &names)
            .into_iter()
            .filter(|(_, source)| matches!(source, VaryingSource::Node(_)))
            .enumerate()
            .map(|(location, (v, source))| {
                let v = Varying {
                    location: location as u32,
                    ..v
                };
                (v, source)
            })
            .collect();
    let vertex_stage = shared.host_vertex && !node_varyings.is_empty();
    let vertex_name = vertex_stage.then(|| names.fresh("", "shadeloom_vertex"));
    let mut bodies = Vec::new();
    for k in 0..linked.outputs.len() {
        bodies.push(names.scoped(|names| entry::function_body(shared, names, k))?);
    }
    if vertex_stage {
        bodies.push(
            names.scoped(|names| entry::vertex_function_body(shared, names, &node_varyings))?,
        );
    }
    let refs: Vec<&Body> = bodies.iter().collect();
    let (mut rendered, helpers) = render_bodies(linked, &mut names, &refs)?;
    let vertex_rendered = if vertex_stage { rendered.pop() } else { None };
    let counters = function::cost_declarations(&refs);

    let all_builtins = interface.builtins.iter().flatten().copied().collect();
    let mut readers = surface_readers(linked, None);
    let mut surface: Vec<SurfaceField> = prologue::surface_fields(&all_builtins)
        .into_iter()
        .map(|(name, wgsl_type)| SurfaceField {
            name: name.into(),
            wgsl_type: wgsl_type.into(),
            nodes: readers.remove(name).unwrap_or_default(),
        })
        .collect();
    if vertex_stage {
        // The host's interpolated varyings, read where a fragment-stage node (or an output)
        // takes a vertex-stage node's output.
        for (v, source) in &node_varyings {
            let VaryingSource::Node(id) = source else {
                continue;
            };
            let writer = (0..linked.nodes.len())
                .find(|k| shared.outputs[*k].contains(&Some(*id)))
                .map(|k| linked.ids[k].id.clone());
            surface.push(SurfaceField {
                name: v.name.clone(),
                wgsl_type: v.ty.wgsl().into(),
                nodes: writer.into_iter().collect(),
            });
        }
    }
    let host_fills = |f: &SurfaceField| {
        (host.feeds_surface)(&f.name)
            || (vertex_stage && node_varyings.iter().any(|(v, _)| v.name == f.name))
    };
    if let Some(field) = surface.iter().find(|f| !host_fills(f)) {
        let node = field
            .nodes
            .first()
            .and_then(|id| linked.ids.iter().find(|n| &n.id == id))
            .cloned()
            .unwrap_or_else(|| crate::error::NodeAt::unlocated(&linked.name));
        // The host's surface has no such value (Bevy's `VertexOutput` has no occlusion).
        return Err(GraphError::MissingAttribute {
            node,
            attribute: field.name.clone(),
        });
    }
    let mut w = String::with_capacity(4096 + linked.nodes.len() * 96);
    write_header(&mut w, host);
    let mut ranges = Vec::new();
    if surface.iter().any(|f| f.name == "lights") {
        w.push_str(crate::frame::light_wgsl());
        w.push('\n');
    }
    if !surface.is_empty() {
        w.push_str("struct Surface {\n");
        for f in &surface {
            let _ = writeln!(w, "    {}: {},", f.name, f.wgsl_type);
        }
        w.push_str("}\n\n");
    }
    if !interface.uniform_fields.is_empty() {
        let _ = writeln!(w, "struct {MATERIAL_STRUCT} {{");
        for f in &interface.uniform_fields {
            let _ = writeln!(w, "    {}: {},", f.wgsl_name, f.ty.wgsl());
        }
        w.push_str("}\n\n");
    }
    w.push_str(&counters);
    render::write_helpers(&helpers, &mut w, &mut ranges);
    if !helpers.is_empty() || !counters.is_empty() {
        w.push('\n');
    }
    let mut parameters: Vec<(String, String)> = Vec::new();
    if !surface.is_empty() {
        parameters.push((surface_var.clone(), "Surface".into()));
    }
    if !interface.uniform_fields.is_empty() {
        parameters.push((MATERIAL_VAR.into(), MATERIAL_STRUCT.into()));
    }
    for b in &interface.bindings {
        if matches!(
            b.kind,
            BindingKind::Texture { .. } | BindingKind::Sampler { .. }
        ) {
            parameters.push((b.name.clone(), b.wgsl_type.clone()));
        }
    }
    let signature: Vec<Parameter> = parameters
        .iter()
        .map(|(name, ty)| Parameter {
            attribute: String::new(),
            name: name.clone(),
            ty: ty.clone(),
        })
        .collect();
    // One function per output, then the vertex function a host vertex stage calls.
    let mut functions = Vec::new();
    let mut written = Vec::new();
    for ((output, _, ty), name) in linked.outputs.iter().zip(&function_names) {
        functions.push(OutputFunction {
            output: output.clone(),
            name: name.clone(),
            ty: *ty,
        });
        written.push((name.as_str(), ty.wgsl(), None));
    }
    if let Some(name) = &vertex_name {
        w.push_str("struct Varyings {\n");
        for (v, _) in &node_varyings {
            let _ = writeln!(w, "    {}: {},", v.name, v.ty.wgsl());
        }
        w.push_str("}\n\n");
        written.push((name.as_str(), "Varyings", Some(("out", "Varyings"))));
    }
    let count = written.len();
    let bodies = rendered.into_iter().chain(vertex_rendered);
    for (k, ((name, returns, output_var), body)) in written.into_iter().zip(bodies).enumerate() {
        write_function(
            &mut w,
            &mut ranges,
            &Function {
                attribute: "",
                name,
                parameters: &signature,
                returns,
                part_returns: returns,
                output_var,
            },
            body,
            &mut names,
        );
        if k + 1 < count {
            w.push('\n');
        }
    }
    let mut map = SourceMap::new(linked.ids.clone());
    for (r, k) in ranges {
        map.push(r, k);
    }
    let record = InterfaceRecord {
        varyings: node_varyings.into_iter().map(|(v, _)| v).collect(),
        vertex_function: vertex_name,
        bindings: interface
            .bindings
            .iter()
            .filter(|b| !matches!(b.kind, BindingKind::UniformBuffer { .. }))
            .cloned()
            .collect(),
        texture_owners: interface.texture_owners.clone(),
        // The material values are a parameter here, not a binding.
        material_block: None,
        uniform_fields: interface.uniform_fields.clone(),
        surface,
        functions,
        parameters: parameters.into_iter().map(|(name, _)| name).collect(),
        ..InterfaceRecord::default()
    };
    Ok(Emitted {
        wgsl: w,
        source_map: map,
        interface: record,
    })
}

/// The host's header line and a blank line, when it wants one.
fn write_header(w: &mut String, host: &HostInterface) {
    if let Some(header) = host.header {
        w.push_str(header);
        w.push_str("\n\n");
    }
}

/// Whether every surface field the vertex-stage nodes read is one the host's vertex stage
/// fills. Where one is not (Bevy's lights: its light bindings are the fragment stage's), the
/// vertex-stage nodes stay in the output functions, per fragment, as without a host vertex
/// stage: the shader still draws, and the reflection's missing `vertex_function` says so.
fn vertex_nodes_fit(linked: &Linked, fills: fn(&str) -> bool) -> bool {
    surface_readers(linked, Some(Stage::Vertex))
        .keys()
        .all(|field| fills(field))
}

/// For each surface field, the ids of the nodes (of `stage` only, when given) whose builtins
/// read it, in graph order (a host that cannot fill a field names them). One pass over the
/// nodes; most read no builtin.
fn surface_readers(linked: &Linked, stage: Option<Stage>) -> BTreeMap<&'static str, Vec<String>> {
    let mut readers: BTreeMap<&'static str, Vec<String>> = BTreeMap::new();
    for (k, n) in linked.nodes.iter().enumerate() {
        if stage.is_some_and(|s| s != n.stage) {
            continue;
        }
        let fed = n.feeds.iter().filter_map(|f| match f {
            crate::link::Feed::Builtin(b, _) => Some(*b),
            _ => None,
        });
        let builtins: BTreeSet<_> = fed.chain(n.signature.builtins.iter().copied()).collect();
        if builtins.is_empty() {
            continue;
        }
        for (field, _) in prologue::surface_fields(&builtins) {
            readers
                .entry(field)
                .or_default()
                .push(linked.ids[k].id.clone());
        }
    }
    readers
}

/// The varyings in location order: world position, attributes, then vertex-node outputs.
fn varyings(
    linked: &Linked,
    i: &interface::Interface,
    outputs: &shared::PerNode<Option<ValueId>>,
    names: &Names,
) -> Vec<(Varying, VaryingSource)> {
    let mut list: Vec<(String, ValueType, VaryingSource)> = Vec::new();
    if i.world_position_varying {
        list.push((
            "world_position".into(),
            ValueType::Vec3,
            VaryingSource::WorldPosition,
        ));
    }
    for a in &i.attribute_varyings {
        list.push((
            prologue::varying_name(*a).into(),
            a.ty(),
            VaryingSource::Attribute(*a),
        ));
    }
    for (node, port) in &i.node_varyings {
        if let Some(id) = outputs[*node][*port] {
            let ty = linked.nodes[*node].signature.outputs[*port].ty;
            list.push((names.get(id).to_string(), ty, VaryingSource::Node(id)));
        }
    }
    list.into_iter()
        .enumerate()
        .map(|(location, (name, ty, source))| {
            (
                Varying {
                    name,
                    location: location as u32,
                    ty,
                },
                source,
            )
        })
        .collect()
}
