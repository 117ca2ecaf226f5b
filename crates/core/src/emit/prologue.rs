//! Core's prologue: where each value a body reads without a node comes from. The vertex
//! attributes and varyings, the frame block's fields and lights (or, in the function shape,
//! the surface record's), the world-space position, normal and tangent, and the value of each
//! [`Builtin`] in each stage.

use super::interface::Interface;
use super::shared::{SURFACE_VAR, Shape, Shared};
use crate::builder::NodeBuilder;
use crate::builder::expr::{Expr, Ty, select};
use crate::frame::{FrameField, FrameValue, LightField};
use crate::scene::LightKind;
use crate::signature::{Attribute, Builtin, Stage};
use std::collections::BTreeSet;

pub(super) fn attribute_expr(a: Attribute, stage: Stage, shape: Shape) -> Expr {
    let ty = Ty::from(a.ty());
    match (stage, shape) {
        (_, Shape::Functions) => Expr::member(SURFACE_VAR, surface_name(a), ty),
        (Stage::Vertex, _) => Expr::ident(vertex_argument(a), ty),
        (Stage::Fragment, _) => Expr::member("fragment", varying_name(a), ty),
    }
}

/// The vertex entry point's argument for attribute `a`: `vertex_` and [`Attribute::ident`].
pub(crate) fn vertex_argument(a: Attribute) -> &'static str {
    match a {
        Attribute::Position => "vertex_position",
        Attribute::Normal => "vertex_normal",
        Attribute::Tangent => "vertex_tangent",
        Attribute::Uv0 => "vertex_uv0",
        Attribute::Uv1 => "vertex_uv1",
        Attribute::Color => "vertex_color",
        Attribute::Occlusion => "vertex_occlusion",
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
pub(super) fn frame(shape: Shape, field: FrameField) -> Expr {
    let var = frame_var(shape);
    let ty = match field.value() {
        FrameValue::Mat4 => Ty::Mat4,
        FrameValue::Vec4 => Ty::Vec4,
        // Read through `light`, one slot's field at a time.
        FrameValue::Lights => Ty::Vec4,
    };
    Expr::member(var, field.name(), ty)
}

/// What holds the frame values: the frame block, or in the function shape the surface record.
pub(super) fn frame_var(shape: Shape) -> &'static str {
    match shape {
        Shape::EntryPoints => crate::frame::FRAME_VAR,
        Shape::Functions => SURFACE_VAR,
    }
}

/// Field `field` of light slot `slot` of the frame block (or the surface record).
pub(super) fn light(shape: Shape, slot: u8, field: LightField) -> Expr {
    Expr::element(lights_array(shape), slot, field.name(), Ty::Vec4)
}

/// The lights array of `shape`'s record: [`frame_var`]`.lights`, spelt out so that reading a
/// light formats nothing.
fn lights_array(shape: Shape) -> &'static str {
    match shape {
        Shape::EntryPoints => "frame.lights",
        Shape::Functions => "surface.lights",
    }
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
pub(super) struct VertexWorld {
    pub position4: Expr,
    pub position: Expr,
    pub normal: Option<Expr>,
    pub tangent: Option<Expr>,
}

pub(super) fn vertex_world(b: &mut NodeBuilder, i: &Interface) -> VertexWorld {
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
pub(super) fn builtin_value(
    b: &mut NodeBuilder,
    builtin: Builtin,
    stage: Stage,
    world: &VertexWorld,
    shared: &Shared,
) -> Expr {
    let shape = shared.shape;
    let hint = ["b_", &builtin.name()].concat();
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
            let xyz = b.safe_normalize(&[&hint, "_xyz"].concat(), t.xyz());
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
                    let light = b.let_(&[&hint, "_light"].concat(), light);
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

/// The fragment stage's world position, read from `record` (the varyings or the surface).
pub(super) fn fragment_world(
    pro: &mut NodeBuilder,
    bind: bool,
    record: &'static str,
) -> VertexWorld {
    let p = Expr::member(record, "world_position", Ty::Vec3);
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_lights_array_is_the_records_lights_field() {
        for shape in [Shape::EntryPoints, Shape::Functions] {
            let composed = format!("{}.{}", frame_var(shape), FrameField::Lights.name());
            assert_eq!(lights_array(shape), composed);
        }
    }

    #[test]
    fn vertex_arguments_are_prefixed_attribute_names() {
        for a in Attribute::ALL {
            assert_eq!(vertex_argument(a), format!("vertex_{}", a.ident()));
        }
    }
}
