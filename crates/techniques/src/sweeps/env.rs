//! Env-lookup mappings: how exactly each maps direction -> uv -> direction, and how unevenly
//! its texels cover the sphere.

use super::{BenchTexture, NodeSpec, Sweep, SweepError, Unit, VariantRow, angle_deg};
use crate::env_lookup::{
    EnvLookup, equirect_uv, equirect_uv_to_direction, sphere_uv, sphere_uv_to_dir,
};
use crate::precompute::sampling::fibonacci_sphere;
use glam::Vec3;
use shadeloom_assets::env::{
    cube_dir_to_face_uv, cube_face_uv_to_dir, cube_texel_solid_angle, equirect_texel_solid_angle,
};
use shadeloom_core::Options;
use shadeloom_core::declare::DeclaredNode;

/// Directions of the round trip.
pub const DIRECTIONS: usize = 20_000;

/// Max round-trip angle (degrees) of cube, equirect and sphere maps over [`DIRECTIONS`]
/// directions, those within 1° of a mapping's singularity excluded (the equirect poles, the
/// sphere map's -Z).
pub fn round_trip_errors() -> [f64; 3] {
    let far_from = |d: Vec3, s: Vec3| d.dot(s) < 1f32.to_radians().cos();
    let mut e = [0.0f64; 3];
    for d in fibonacci_sphere(DIRECTIONS) {
        let d = d.as_vec3();
        let (face, s, t) = cube_dir_to_face_uv(d);
        e[0] = e[0].max(angle_deg(d, cube_face_uv_to_dir(face, s, t)));
        if far_from(d, Vec3::Y) && far_from(d, -Vec3::Y) {
            e[1] = e[1].max(angle_deg(d, equirect_uv_to_direction(equirect_uv(d))));
        }
        if far_from(d, -Vec3::Z) {
            e[2] = e[2].max(angle_deg(d, sphere_uv_to_dir(sphere_uv(d))));
        }
    }
    e
}

fn spread(v: impl Iterator<Item = f64>) -> f64 {
    let (min, max) = v.fold((f64::MAX, f64::MIN), |(lo, hi), x| (lo.min(x), hi.max(x)));
    max / min
}

pub fn sweep() -> Result<Sweep, SweepError> {
    let round_trip = round_trip_errors();
    let cube_spread =
        spread((0..256).flat_map(|y| (0..256).map(move |x| cube_texel_solid_angle(256, x, y))));
    let equirect_spread = spread((0..256).map(|y| equirect_texel_solid_angle(512, 256, y)));
    let mut variants = Vec::new();
    for (k, (mapping, dimension, spread)) in [
        ("cube", "cube", Some(cube_spread)),
        ("equirect", "2d", Some(equirect_spread)),
        // The sphere map's texels near (0,0,-1) cover unboundedly much of the sphere.
        ("sphere", "2d", None),
    ]
    .into_iter()
    .enumerate()
    {
        let node = EnvLookup::from_options(&Options::new().with("mapping", mapping))?;
        variants.push(VariantRow {
            variant: mapping.into(),
            node: Some(NodeSpec::of(
                &node,
                &[BenchTexture::new("map", "@checker", dimension)],
            )),
            errors: vec![Some(round_trip[k]), spread],
        });
    }
    Ok(Sweep::new(
        crate::env_lookup::KIND,
        "env-lookup",
        format!(
            "Mapping error: max angle of direction -> uv -> direction over {DIRECTIONS} directions \
             (those within 1° of a singularity excluded). Texel spread: max/min texel solid angle \
             of a 256-texel-high map (the resolution a map wastes where it over-samples; none: \
             unbounded)."
        ),
        [
            ("round trip max err", Unit::Degrees),
            ("texel spread", Unit::Ratio),
        ],
        variants,
    ))
}
