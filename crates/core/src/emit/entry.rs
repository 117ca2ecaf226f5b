//! The two entry points' bodies, built with the same [`NodeBuilder`] the nodes use: core's
//! prologue (world-space attributes, the builtins each stage reads), every live node of the
//! stage in topological order, and the stores into the stage's outputs.

use super::interface::{Interface, stage_slot};
use crate::builder::expr::{Expr, Ty, ValueId, select};
use crate::builder::names::Names;
use crate::builder::render::Body;
use crate::builder::{InputValue, NodeBuilder, OutputSlot, Texture};
use crate::error::GraphError;
use crate::frame::{FrameField, FrameValue, LightField};
use crate::link::{Feed, Linked};
use crate::reflect::{MATERIAL_VAR, Varying};
use crate::scene::LightKind;
use crate::signature::{Attribute, Builtin, Stage};
use crate::types::{Conversion, ParamType, ValueType};
use std::collections::{BTreeMap, BTreeSet};

/// How the body is wrapped, which a host's interface decides: entry points fed by vertex
/// attributes, varyings and the frame block, or plain functions of a surface record.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Shape {
    /// `vs_main` / `fs_main`: the frame block at group 0, the material block and the
    /// texture/sampler pairs at group 1 (see [`crate::reflect`]).
    EntryPoints,
    /// One function per material output, `fn(surface: Surface, material: Material, textures..)`,
    /// with no entry point and no binding: the caller's own `main` fills the surface record.
    /// Vertex-stage nodes run inside the function (at the caller's rate); the reflection's
    /// `varyings` name their outputs the rest of the body reads (`n<k>_<port>`, the values the
    /// functions bind), so a host with its own vertex stage can compute them there (three-tsl:
    /// TSL `varying()`).
    Functions,
}

/// The variable the function shape's surface record is passed in.
pub(crate) const SURFACE_VAR: &str = "surface";

/// Names of everything a node's code may read from other nodes.
pub(crate) struct Shared<'a> {
    pub linked: &'a Linked,
    pub interface: &'a Interface,
    /// Per node, the value id of each output port (`None` for resource outputs).
    pub outputs: Vec<Vec<Option<ValueId>>>,
    /// Per node, the parameter expressions.
    pub params: Vec<Vec<Expr>>,
    pub shape: Shape,
    /// Function shape: the host runs the vertex-stage nodes in a vertex stage of its own
    /// ([`vertex_function_body`]), and the output functions read their outputs from the
    /// surface record (fields named as the varyings) instead of computing them.
    pub host_vertex: bool,
}

fn attribute_expr(a: Attribute, stage: Stage, shape: Shape) -> Expr {
    let ty = Ty::from(a.ty());
    match (stage, shape) {
        (_, Shape::Functions) => Expr::ident(&format!("{SURFACE_VAR}.{}", surface_name(a)), ty),
        (Stage::Vertex, _) => Expr::ident(&format!("vertex_{}", a.ident()), ty),
        (Stage::Fragment, _) => Expr::ident(&format!("fragment.{}", varying_name(a)), ty),
    }
}

/// The varying carrying attribute `a` to the fragment stage.
pub(crate) fn varying_name(a: Attribute) -> &'static str {
    match a {
        Attribute::Normal => "world_normal",
        Attribute::Tangent => "world_tangent",
        other => other.ident(),
    }
}

/// The surface record's field for attribute `a`. No name ends in a digit: naga's namer
/// appends `_` to such names in every language it writes, and a caller fills the fields by
/// the reflection's names.
fn surface_name(a: Attribute) -> &'static str {
    match a {
        Attribute::Uv0 => "uv",
        Attribute::Uv1 => "second_uv",
        other => varying_name(other),
    }
}

/// A frame-block field; in the function shape the surface record carries it under the same
/// name (see [`surface_fields`]).
fn frame(shape: Shape, field: FrameField) -> Expr {
    let var = frame_var(shape);
    let ty = match field.value() {
        FrameValue::Mat4 => Ty::Mat4,
        FrameValue::Vec4 => Ty::Vec4,
        // Read through `light`, one slot's field at a time.
        FrameValue::Lights => Ty::Vec4,
    };
    Expr::ident(&format!("{var}.{}", field.name()), ty)
}

/// What holds the frame values: the frame block, or in the function shape the surface record.
fn frame_var(shape: Shape) -> &'static str {
    match shape {
        Shape::EntryPoints => crate::frame::FRAME_VAR,
        Shape::Functions => SURFACE_VAR,
    }
}

/// Field `field` of light slot `slot` of the frame block (or the surface record).
fn light(shape: Shape, slot: u8, field: LightField) -> Expr {
    let var = frame_var(shape);
    Expr::ident(
        &format!(
            "{var}.{}[{slot}].{}",
            FrameField::Lights.name(),
            field.name()
        ),
        Ty::Vec4,
    )
}

/// The surface record's field holding the lights, and its type (the frame block's).
pub(crate) const LIGHTS_FIELD: &str = FrameField::Lights.name();
static LIGHTS_TYPE: std::sync::LazyLock<String> =
    std::sync::LazyLock::new(crate::frame::lights_wgsl_type);

/// The surface record of the function shape: the fields the prologue reads for `builtins`, in
/// a fixed order, with their WGSL types. One home with [`builtin_value`]'s reads: the world
/// position (position, view and light directions), the interpolated attributes as the
/// standalone fragment stage receives them (normal and tangent not yet normalized), and the
/// frame values (camera position, lights, view matrix).
pub(crate) fn surface_fields(builtins: &BTreeSet<Builtin>) -> Vec<(&'static str, &'static str)> {
    let any = |f: &dyn Fn(Builtin) -> bool| builtins.iter().any(|b| f(*b));
    let mut fields = Vec::new();
    if any(&|b| {
        matches!(
            b,
            Builtin::POSITION | Builtin::ViewDir | Builtin::LightDir(_)
        )
    }) {
        fields.push(("world_position", "vec3<f32>"));
    }
    for a in Attribute::ALL {
        if a != Attribute::Position && any(&|b| b.attribute() == Some(a)) {
            fields.push((surface_name(a), a.ty().wgsl()));
        }
    }
    if any(&|b| matches!(b, Builtin::ViewDir | Builtin::CameraPosition)) {
        fields.push((FrameField::CameraPosition.name(), "vec4<f32>"));
    }
    if any(&|b| {
        matches!(
            b,
            Builtin::LightDir(_)
                | Builtin::LightColor(_)
                | Builtin::LightPosition(_)
                | Builtin::LightRange(_)
                | Builtin::LightSpot(_)
        )
    }) {
        fields.push((LIGHTS_FIELD, LIGHTS_TYPE.as_str()));
    }
    if any(&|b| b == Builtin::ViewRotation) {
        fields.push((FrameField::View.name(), "mat4x4<f32>"));
    }
    fields
}

/// The vertex prologue: world position, normal and tangent as the attributes need them.
struct VertexWorld {
    position4: Expr,
    position: Expr,
    normal: Option<Expr>,
    tangent: Option<Expr>,
}

fn vertex_world(b: &mut NodeBuilder, i: &Interface) -> VertexWorld {
    let shape = Shape::EntryPoints;
    let position4 = b.let_(
        "world_position4",
        frame(shape, FrameField::Model)
            * Expr::construct(
                Ty::Vec4,
                &[
                    attribute_expr(Attribute::Position, Stage::Vertex, shape),
                    Expr::f32(1.0),
                ],
            ),
    );
    let position = b.let_("world_position", position4.xyz());
    let reads_normal = i.builtins.iter().flatten().any(|x| *x == Builtin::NORMAL);
    let normal = (i.attributes.contains(&Attribute::Normal) && reads_normal).then(|| {
        // Unit per vertex, so every vertex weighs the same in the interpolation (as normal-map
        // bakers assume); the fragment stage normalizes again. No zero guard: back ends upload
        // non-zero normals and a full-rank normal matrix (see Attribute::Normal).
        let n = frame(shape, FrameField::NormalMatrix)
            * Expr::construct(
                Ty::Vec4,
                &[
                    attribute_expr(Attribute::Normal, Stage::Vertex, shape),
                    Expr::f32(0.0),
                ],
            );
        b.let_("world_normal", n.xyz().normalize())
    });
    let tangent = i.attributes.contains(&Attribute::Tangent).then(|| {
        let t = attribute_expr(Attribute::Tangent, Stage::Vertex, shape);
        let xyz =
            frame(shape, FrameField::Model) * Expr::construct(Ty::Vec4, &[t.xyz(), Expr::f32(0.0)]);
        let xyz = b.safe_normalize("world_tangent_xyz", xyz.xyz());
        b.let_("world_tangent", Expr::construct(Ty::Vec4, &[xyz, t.w()]))
    });
    VertexWorld {
        position4,
        position,
        normal,
        tangent,
    }
}

/// The value of builtin `builtin` in `stage`, bound as `b_<name>` (the function shape reads
/// everything in its fragment form).
fn builtin_value(
    b: &mut NodeBuilder,
    builtin: Builtin,
    stage: Stage,
    world: &VertexWorld,
    shared: &Shared,
) -> Expr {
    let shape = shared.shape;
    let hint = format!("b_{}", builtin.name());
    let frame = |field: FrameField| frame(shape, field);
    let attribute_expr = |a: Attribute, stage: Stage| attribute_expr(a, stage, shape);
    let position = world.position.clone();
    match (builtin, stage) {
        (Builtin::Attribute(Attribute::Position), _) => b.let_(&hint, position),
        (Builtin::Attribute(Attribute::Normal), Stage::Vertex) => {
            let n = world
                .normal
                .clone()
                .unwrap_or_else(|| Expr::vec3(0.0, 0.0, 0.0));
            b.let_(&hint, n)
        }
        (Builtin::Attribute(Attribute::Normal), Stage::Fragment) => {
            b.safe_normalize(&hint, attribute_expr(Attribute::Normal, stage))
        }
        (Builtin::Attribute(Attribute::Tangent), Stage::Vertex) => {
            let t = world
                .tangent
                .clone()
                .unwrap_or_else(|| Expr::vec4(0.0, 0.0, 0.0, 1.0));
            b.let_(&hint, t)
        }
        (Builtin::Attribute(Attribute::Tangent), Stage::Fragment) => {
            // Interpolation can shrink w between mirrored vertices; only its sign matters.
            let t = attribute_expr(Attribute::Tangent, stage);
            let xyz = b.safe_normalize(&format!("{hint}_xyz"), t.xyz());
            let w = select(
                &Expr::f32(-1.0),
                &Expr::f32(1.0),
                &t.w().ge(&Expr::f32(0.0)),
            );
            // "Unit" for a tangent: unit (or zero) xyz and w exactly +-1.
            b.let_(&hint, Expr::construct(Ty::Vec4, &[xyz, w]).with_unit(true))
        }
        // The other attributes are the same value in world space and need no frame.
        (
            Builtin::Attribute(
                a @ (Attribute::Uv0 | Attribute::Uv1 | Attribute::Color | Attribute::Occlusion),
            ),
            _,
        ) => b.let_(&hint, attribute_expr(a, stage)),
        // A vertex may sit at the camera; a rasterized fragment is at least the near-plane
        // distance away (back ends keep near > 0), so V is never zero there.
        (Builtin::ViewDir, Stage::Vertex) => {
            let v = frame(FrameField::CameraPosition).xyz() - position;
            b.safe_normalize(&hint, v)
        }
        (Builtin::ViewDir, Stage::Fragment) => {
            let v = (frame(FrameField::CameraPosition).xyz() - position).normalize();
            b.let_(&hint, v.with_unit(true))
        }
        (Builtin::CameraPosition, _) => b.let_(&hint, frame(FrameField::CameraPosition).xyz()),
        // w = 0: directional (xyz points towards the light); w = 1: a point light at xyz.
        // A scene that says which kind the light is keeps only that one's term.
        (Builtin::LightDir(i), _) => {
            let light = light(shape, i, LightField::Position);
            let kind = shared
                .linked
                .light_kinds
                .as_ref()
                .and_then(|k| k.get(usize::from(i)));
            match kind {
                Some(LightKind::Directional) => b.safe_normalize(&hint, light.xyz()),
                Some(LightKind::Point) => b.safe_normalize(&hint, light.xyz() - position),
                None => {
                    // One load of the light's position for both of its uses.
                    let light = b.let_(&format!("{hint}_light"), light);
                    b.safe_normalize(&hint, light.xyz() - position * light.w())
                }
            }
        }
        (Builtin::LightColor(i), _) => b.let_(&hint, light(shape, i, LightField::Color).rgb()),
        (Builtin::LightPosition(i), _) => b.let_(&hint, light(shape, i, LightField::Position)),
        (Builtin::LightRange(i), _) => b.let_(&hint, light(shape, i, LightField::Color).w()),
        (Builtin::LightSpot(i), _) => b.let_(&hint, light(shape, i, LightField::Spot)),
        (Builtin::ViewRotation, _) => {
            let view = FrameField::View.name();
            let col = |c: usize| {
                Expr::ident(&format!("{}.{view}[{c}]", frame_var(shape)), Ty::Vec4).xyz()
            };
            b.let_(&hint, Expr::construct(Ty::Mat3, &[col(0), col(1), col(2)]))
        }
    }
}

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
                Expr::ident(&format!("fragment.{}", names.get(id)), ty)
            } else if crosses && shared.host_vertex {
                // Computed per vertex by the host's vertex stage, interpolated, handed over
                // in the surface record.
                Expr::ident(&format!("{SURFACE_VAR}.{}", names.get(id)), ty)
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
    let mut pro = NodeBuilder::new(names, String::new(), stage);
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

/// The fragment stage's world position, read from `record` (the varyings or the surface).
fn fragment_world(pro: &mut NodeBuilder, bind: bool, record: &str) -> VertexWorld {
    let p = Expr::ident(&format!("{record}.world_position"), Ty::Vec3);
    let position = if bind {
        pro.let_("world_position", p)
    } else {
        p
    };
    VertexWorld {
        position4: Expr::vec4(0.0, 0.0, 0.0, 1.0),
        position,
        normal: None,
        tangent: None,
    }
}

/// The function shape's prologue: every builtin in its fragment form, read from the surface
/// record, as a body's first block.
fn surface_prologue(shared: &Shared, names: &mut Names) -> (Body, BTreeMap<Builtin, Expr>) {
    let mut body = Body::default();
    let mut pro = NodeBuilder::new(names, String::new(), Stage::Fragment);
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
    let mut epi = NodeBuilder::new(names, String::new(), stage);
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
    let mut epi = NodeBuilder::new(names, String::new(), Stage::Vertex);
    for (v, source) in varyings {
        if let VaryingSource::Node(id) = source {
            epi.effect(
                &format!("out.{} = ", v.name),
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
    let mut b = NodeBuilder::new(names, format!("n{k}"), stage);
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
    let mut epi = NodeBuilder::new(names, String::new(), stage);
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
                    epi.effect(&format!("out.{} = ", v.name), value);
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
        texture: t.texture.as_str().into(),
        sampler: t.sampler.as_str().into(),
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
pub(crate) fn param_exprs(linked: &Linked, i: &Interface) -> Vec<Vec<Expr>> {
    linked
        .nodes
        .iter()
        .enumerate()
        .map(|(k, n)| {
            let params = n.signature.params.iter().zip(&n.params).zip(&n.constant);
            params
                .enumerate()
                .map(|(p, ((spec, value), constant))| {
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
                    Expr::ident(&format!("{MATERIAL_VAR}.{}", field.wgsl_name), ty)
                })
                .collect()
        })
        .collect()
}
