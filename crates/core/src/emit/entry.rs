//! The two entry points' bodies, built with the same [`NodeBuilder`] the nodes use: core's
//! prologue (world-space attributes, the builtins each stage reads), every live node of the
//! stage in topological order, and the stores into the stage's outputs.

use super::interface::{Interface, stage_slot};
use super::prologue::{
    VertexWorld, attribute_expr, builtin_value, fragment_world, frame, surface_fields, vertex_world,
};
use super::shared::{PerNode, SURFACE_VAR, Shape, Shared};
use crate::builder::expr::{Expr, Ty, ValueId};
use crate::builder::names::Names;
use crate::builder::render::Body;
use crate::builder::{InputValue, NodeBuilder, OutputSlot, Texture};
use crate::error::GraphError;
use crate::frame::FrameField;
use crate::link::{Feed, Linked};
use crate::reflect::{MATERIAL_VAR, Varying};
use crate::signature::{Attribute, Builtin, Stage};
use crate::types::{Conversion, ParamType, ValueType};
use std::collections::{BTreeMap, BTreeSet};

/// The expression a feed delivers to a consumer in `stage`, converted to `want`.
fn feed_expr(
    shared: &Shared,
    feed: &Feed,
    stage: Stage,
    builtins: &BTreeMap<Builtin, Expr>,
    names: &Names,
    want: ValueType,
) -> Expr {
    let (e, conversion) = match feed {
        Feed::Node {
            node,
            port,
            conversion,
        } => {
            let source = &shared.linked.nodes[*node];
            let spec = &source.signature.outputs[*port];
            let id = shared.outputs[*node][*port].expect("value outputs have ids");
            let ty = Ty::from(spec.ty);
            let crosses = source.stage == Stage::Vertex && stage == Stage::Fragment;
            let e = if crosses && shared.shape == Shape::EntryPoints {
                // Interpolated: no longer unit.
                Expr::shared_member("fragment", names.get_shared(id), ty)
            } else if crosses && shared.host_vertex {
                // Computed per vertex by the host's vertex stage, interpolated, handed over
                // in the surface record.
                Expr::shared_member(SURFACE_VAR, names.get_shared(id), ty)
            } else {
                Expr::value(id, ty).with_unit(spec.unit)
            };
            (e, *conversion)
        }
        Feed::Value(v, c) => (Expr::constant(v.clone()), *c),
        Feed::Builtin(b, c) => (builtins[b].clone(), *c),
    };
    match conversion {
        Conversion::Identity => e,
        Conversion::Splat => Expr::construct(Ty::from(want), &[e]),
    }
}

/// One stage's body, every live node of the stage included; the node builders' first misuse
/// becomes the error.
pub(crate) fn stage_body(
    shared: &Shared,
    names: &mut Names,
    stage: Stage,
    varyings: &[(Varying, VaryingSource)],
) -> Result<Body, GraphError> {
    let linked = shared.linked;
    let i = shared.interface;
    let mut body = Body::default();
    let mut pro = NodeBuilder::new(names, "", stage);
    let world = match stage {
        Stage::Vertex => {
            let w = vertex_world(&mut pro, i);
            pro.effect(
                "out.clip_position = ",
                frame(shared.shape, FrameField::ViewProj) * w.position4.clone(),
            );
            w
        }
        Stage::Fragment => fragment_world(&mut pro, i.world_position_varying, "fragment"),
    };
    let mut builtins = BTreeMap::new();
    for b in &i.builtins[stage_slot(stage)] {
        builtins.insert(*b, builtin_value(&mut pro, *b, stage, &world, shared));
    }
    let (stmts, misuse) = pro.into_statements();
    debug_assert!(misuse.is_empty(), "core's prologue: {misuse:?}");
    body.blocks.push((None, stmts));

    for (k, n) in linked.nodes.iter().enumerate() {
        if n.stage == stage {
            body.blocks
                .push((Some(k), node_block(shared, names, k, stage, &builtins)?));
        }
    }
    epilogue(shared, names, stage, varyings, &world, &builtins, &mut body);
    Ok(body)
}

/// The function shape's prologue: every builtin in its fragment form, read from the surface
/// record, as a body's first block.
fn surface_prologue(shared: &Shared, names: &mut Names) -> (Body, BTreeMap<Builtin, Expr>) {
    let mut body = Body::default();
    let mut pro = NodeBuilder::new(names, "", Stage::Fragment);
    let all: BTreeSet<Builtin> = shared
        .interface
        .builtins
        .iter()
        .flatten()
        .copied()
        .collect();
    let reads_position = surface_fields(&all)
        .iter()
        .any(|(f, _)| *f == "world_position");
    let world = fragment_world(&mut pro, reads_position, SURFACE_VAR);
    let mut builtins = BTreeMap::new();
    for b in &all {
        builtins.insert(
            *b,
            builtin_value(&mut pro, *b, Stage::Fragment, &world, shared),
        );
    }
    let (stmts, misuse) = pro.into_statements();
    debug_assert!(misuse.is_empty(), "core's prologue: {misuse:?}");
    body.blocks.push((None, stmts));
    (body, builtins)
}

/// The body of the function shape's function for material output `output`: core's prologue
/// over the surface record (every builtin in its fragment form), every live node in
/// topological order (vertex-stage ones too), and the output returned in its own type.
/// Liveness later keeps only what this output reads.
pub(crate) fn function_body(
    shared: &Shared,
    names: &mut Names,
    output: usize,
) -> Result<Body, GraphError> {
    let stage = Stage::Fragment;
    let (mut body, builtins) = surface_prologue(shared, names);
    for (k, n) in shared.linked.nodes.iter().enumerate() {
        // With a host vertex stage the vertex-stage nodes run there (their outputs arrive in
        // the surface record).
        if shared.host_vertex && n.stage == Stage::Vertex {
            continue;
        }
        body.blocks
            .push((Some(k), node_block(shared, names, k, stage, &builtins)?));
    }
    let mut epi = NodeBuilder::new(names, "", stage);
    let (_, feed, ty) = &shared.linked.outputs[output];
    let e = feed_expr(shared, feed, stage, &builtins, epi.names, *ty);
    epi.effect("return ", e);
    let (stmts, misuse) = epi.into_statements();
    debug_assert!(misuse.is_empty(), "core's epilogue: {misuse:?}");
    body.blocks.push((None, stmts));
    Ok(body)
}

/// The function shape's vertex function, for a host with a vertex stage of its own
/// ([`Shared::host_vertex`]): core's prologue over the surface record (filled per vertex by
/// the host), the vertex-stage nodes, and each of `varyings` stored into `out` (the
/// `Varyings` record the host interpolates and hands the output functions back in the surface
/// record).
pub(crate) fn vertex_function_body(
    shared: &Shared,
    names: &mut Names,
    varyings: &[(Varying, VaryingSource)],
) -> Result<Body, GraphError> {
    // The builtins in the surface record's (fragment) form: the host fills the record from
    // its own vertex values, which are already world space.
    let (mut body, builtins) = surface_prologue(shared, names);
    for (k, n) in shared.linked.nodes.iter().enumerate() {
        if n.stage == Stage::Vertex {
            body.blocks.push((
                Some(k),
                node_block(shared, names, k, Stage::Vertex, &builtins)?,
            ));
        }
    }
    let mut epi = NodeBuilder::new(names, "", Stage::Vertex);
    for (v, source) in varyings {
        if let VaryingSource::Node(id) = source {
            epi.effect(
                &["out.", v.name.as_str(), " = "].concat(),
                Expr::value(*id, Ty::from(v.ty)),
            );
        }
    }
    epi.effect("return ", Expr::ident("out", Ty::Vec4));
    let (stmts, misuse) = epi.into_statements();
    debug_assert!(misuse.is_empty(), "core's epilogue: {misuse:?}");
    body.blocks.push((None, stmts));
    Ok(body)
}

/// Node `k`'s statements, written through its own builder in `stage`.
fn node_block(
    shared: &Shared,
    names: &mut Names,
    k: usize,
    stage: Stage,
    builtins: &BTreeMap<Builtin, Expr>,
) -> Result<Vec<crate::builder::Stmt>, GraphError> {
    let linked = shared.linked;
    let i = shared.interface;
    let n = &linked.nodes[k];
    let mut b = NodeBuilder::new(names, shared.prefixes.get(k), stage);
    let sig = &n.signature;
    b.inputs.reserve_exact(sig.inputs.len());
    b.params.reserve_exact(sig.params.len());
    b.builtins.reserve_exact(sig.builtins.len());
    b.outputs.reserve_exact(sig.outputs.len());
    let mut own = i.textures[k].iter();
    for spec in &n.signature.resources {
        if let Some(t) = own.next() {
            b.textures.push((spec.name, texture_handle(t)));
        }
    }
    for (spec, feed) in n.signature.inputs.iter().zip(&n.feeds) {
        let value = if spec.ty.is_resource() {
            let Feed::Node { node, port, .. } = feed else {
                continue;
            };
            let src = &linked.nodes[*node].signature;
            let port_name = src.outputs[*port].name;
            let Some(ri) = src.resources.iter().position(|r| r.name == port_name) else {
                continue;
            };
            InputValue::Texture(texture_handle(&i.textures[*node][ri]))
        } else {
            InputValue::Value(feed_expr(shared, feed, stage, builtins, b.names, spec.ty))
        };
        b.inputs.push((spec.name, value));
    }
    for (spec, e) in n.signature.params.iter().zip(&shared.params[k]) {
        b.params.push((spec.name, e.clone()));
    }
    for builtin in &n.signature.builtins {
        b.builtins.push((*builtin, builtins[builtin].clone()));
    }
    for (spec, id) in n.signature.outputs.iter().zip(&shared.outputs[k]) {
        if let Some(id) = id {
            b.outputs.push(OutputSlot {
                name: spec.name,
                id: *id,
                ty: Ty::from(spec.ty),
                unit: spec.unit,
                written: false,
            });
        }
    }
    n.node.emit(&mut b);
    let (stmts, misuse) = b.into_statements();
    if let Some(message) = misuse.into_iter().next() {
        return Err(GraphError::NodeMisuse {
            node: linked.ids[k].clone(),
            message,
        });
    }
    Ok(stmts)
}

/// The entry points' stores: the varyings (vertex) or the colour (fragment).
fn epilogue(
    shared: &Shared,
    names: &mut Names,
    stage: Stage,
    varyings: &[(Varying, VaryingSource)],
    world: &VertexWorld,
    builtins: &BTreeMap<Builtin, Expr>,
    body: &mut Body,
) {
    let linked = shared.linked;
    let mut epi = NodeBuilder::new(names, "", stage);
    match stage {
        Stage::Vertex => {
            for (v, source) in varyings {
                let value = match source {
                    VaryingSource::WorldPosition => Some(world.position.clone()),
                    VaryingSource::Attribute(Attribute::Normal) => world.normal.clone(),
                    VaryingSource::Attribute(Attribute::Tangent) => world.tangent.clone(),
                    VaryingSource::Attribute(a) => {
                        Some(attribute_expr(*a, Stage::Vertex, Shape::EntryPoints))
                    }
                    VaryingSource::Node(id) => Some(Expr::value(*id, Ty::from(v.ty))),
                };
                if let Some(value) = value {
                    epi.effect(&["out.", v.name.as_str(), " = "].concat(), value);
                }
            }
            epi.effect("return ", Expr::ident("out", Ty::Vec4));
        }
        Stage::Fragment => {
            let mut color = Expr::vec4(0.0, 0.0, 0.0, 1.0);
            for (name, feed, ty) in &linked.outputs {
                let e = feed_expr(shared, feed, stage, builtins, epi.names, *ty);
                if name == crate::graph::COLOR_OUTPUT {
                    color = match ty {
                        ValueType::Vec4 => e,
                        ValueType::Vec3 => Expr::construct(Ty::Vec4, &[e, Expr::f32(1.0)]),
                        _ => Expr::construct(
                            Ty::Vec4,
                            &[Expr::construct(Ty::Vec3, &[e]), Expr::f32(1.0)],
                        ),
                    };
                } else {
                    // Extra outputs stay observable (probes, debugging) without changing the color.
                    epi.effect("_ = ", e);
                }
            }
            epi.effect("return ", color);
        }
    }
    let (stmts, misuse) = epi.into_statements();
    debug_assert!(misuse.is_empty(), "core's epilogue: {misuse:?}");
    body.blocks.push((None, stmts));
}

fn texture_handle(t: &super::interface::TextureNames) -> Texture {
    Texture {
        texture: t.texture.clone(),
        sampler: t.sampler.clone(),
        dimension: t.dimension,
    }
}

/// Where a varying's value comes from in the vertex stage.
#[derive(Debug, Clone, Copy)]
pub(crate) enum VaryingSource {
    WorldPosition,
    Attribute(Attribute),
    Node(ValueId),
}

/// The parameter expressions of every node (`material.<field>`, or the scene constant).
pub(crate) fn param_exprs(linked: &Linked, i: &Interface) -> PerNode<Expr> {
    PerNode::build(linked.nodes.len(), |k, exprs| {
        let n = &linked.nodes[k];
        let params = n.signature.params.iter().zip(&n.params).zip(&n.constant);
        exprs.extend(
            params
                .enumerate()
                .map(move |(p, ((spec, value), constant))| {
                    let ty = match spec.ty {
                        ParamType::Value(t) => Ty::from(t),
                        ParamType::Vec4Array(n) => Ty::Vec4Array(n),
                    };
                    if let Some(v) = super::interface::literal(spec.ty, value, *constant) {
                        return Expr::constant(v);
                    }
                    let field = i
                        .field_of
                        .get(&(k, p))
                        .map(|&f| &i.uniform_fields[f])
                        .expect("the interface plans a field for every non-literal parameter");
                    Expr::shared_member(MATERIAL_VAR, field.wgsl_name.as_str().into(), ty)
                }),
        );
    })
}
