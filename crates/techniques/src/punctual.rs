//! Punctual lights' distance falloff, KHR_lights_punctual's (the project's light convention),
//! shared by the lighting nodes that read it (`pbr`, and `phong` / `blinn-phong` with
//! `physical: true`) so both fall off alike:
//! ```text
//! to = p.xyz - P p.w      (frame block position: w 0 directional, 1 point)
//! falloff = 1                                           (directional)
//!         = window(d2) / max(d2, MIN_DISTANCE2)         (point: inverse square)
//! window  = saturate(1 - (d2 / range^2)^2)^2, 1 when range <= 0 (no range)
//! cone    = saturate(dot(-L, spot.xyz) + spot.w + 1)^2   (the frame's spot record: 1 for none)
//! ```
//! The range is the frame record's (`@light_range`, filled by the host from its light) where
//! it is set, else the node's own `ranges` entry.
//! three.js's `PointLight` with `decay` 2 falls off the same way (`getDistanceAttenuation`,
//! `distance` as the range; its floor is `max(d^2, 0.01)`).

use shadeloom_core::{Expr, NodeBuilder, select};

/// Floor of the squared distance to a point light (1 cm at metre units).
pub const MIN_DISTANCE2: f32 = 1e-4;

/// `(to, d2)`: the unnormalized vector from `position` to light `i` (its frame record
/// `light`, a `vec4`) and its squared length.
pub(crate) fn to_light(
    b: &mut NodeBuilder<'_>,
    i: u8,
    light: &Expr,
    position: &Expr,
) -> (Expr, Expr) {
    let to = b.let_(&format!("to{i}"), light.xyz() - position * light.w());
    let d2 = b.let_(&format!("d2_{i}"), to.dot(&to));
    (to, d2)
}

/// Light `i`'s falloff at squared distance `d2` (see the module docs); `range` the light's
/// range (0 or less: none).
pub(crate) fn falloff(
    b: &mut NodeBuilder<'_>,
    i: u8,
    light: &Expr,
    d2: &Expr,
    range: &Expr,
) -> Expr {
    let zero = Expr::f32(0.0);
    let one = Expr::f32(1.0);
    let q = b.let_(
        &format!("q{i}"),
        d2 / (range * range).max(&Expr::f32(1e-30)),
    );
    let window = b.let_(&format!("window{i}"), (1.0 - &q * &q).saturate());
    let window = select(&one, &(&window * &window), &range.gt(&zero));
    b.let_(
        &format!("falloff{i}"),
        select(
            &one,
            &(window / d2.max(&Expr::f32(MIN_DISTANCE2))),
            &light.w().gt(&zero),
        ),
    )
}

/// A spot light's angular attenuation for unit `l` (towards the light) from its frame record
/// `spot` (`frame::LightField::Spot`; zero: no cone, 1).
pub(crate) fn cone(b: &mut NodeBuilder<'_>, i: u8, spot: &Expr, l: &Expr) -> Expr {
    let t = b.let_(
        &format!("cone{i}"),
        ((-l).dot(&spot.xyz()) + spot.w() + 1.0).saturate(),
    );
    &t * &t
}

/// The range light `i` falls off with: the frame record's where set (> 0), else `own`.
pub(crate) fn range(b: &mut NodeBuilder<'_>, i: u8, frame: &Expr, own: &Expr) -> Expr {
    b.let_(
        &format!("range{i}"),
        select(own, frame, &frame.gt(&Expr::f32(0.0))),
    )
}

/// The CPU side of [`cone`].
pub fn reference_cone(spot: glam::Vec4, l: glam::Vec3) -> f32 {
    let t = ((-l).dot(spot.truncate()) + spot.w + 1.0).clamp(0.0, 1.0);
    t * t
}

/// The builtins a node reading light `i`'s falloff needs.
pub(crate) fn builtins(lights: u8) -> Vec<shadeloom_core::Builtin> {
    use shadeloom_core::Builtin;
    (0..lights)
        .flat_map(|i| {
            [
                Builtin::LightPosition(i),
                Builtin::LightRange(i),
                Builtin::LightSpot(i),
            ]
        })
        .collect()
}

/// The CPU side: the same f32 falloff for a light record `position` (w 0 or 1) seen from `p`.
pub fn reference_falloff(position: glam::Vec4, p: glam::Vec3, range: f32) -> f32 {
    if position.w <= 0.0 {
        return 1.0;
    }
    let to = position.truncate() - p * position.w;
    let d2 = to.dot(to);
    let window = if range > 0.0 {
        let q = d2 / (range * range).max(1e-30);
        let w = (1.0 - q * q).clamp(0.0, 1.0);
        w * w
    } else {
        1.0
    };
    window / d2.max(MIN_DISTANCE2)
}
