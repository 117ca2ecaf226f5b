//! Cube vs equirect vs sphere map at equal memory: each mapping stores an analytic environment
//! (a sky gradient and a small sun) in the same number of texels, is read back bilinearly as
//! the GPU filters (cube seams filtered across faces), and is compared with the analytic
//! radiance in many directions, over several sun directions.
//!
//! Equal memory: a cube of side `s` holds `6 s²` texels; the equirect of the same count is
//! `2h x h` with `h = round(sqrt 3 s)`, the sphere map `r x r` with `r = round(sqrt 6 s)`
//! (within 3% of the cube's count; the sphere map's corners outside its disc are stored and
//! wasted, as on the GPU).

use super::{BenchTexture, CaseRow, NodeSpec, Sweep, SweepError, Unit, VariantRow};
use crate::env_lookup::{EnvLookup, sphere_uv, sphere_uv_to_dir};
use crate::precompute::sampling::fibonacci_sphere;
use glam::{Vec2, Vec3};
use rayon::prelude::*;
use shadeloom_assets::env::{CubeImage, EquirectImage};
use shadeloom_core::Options;
use shadeloom_core::declare::DeclaredNode;

/// Cube sides of the memory levels (the other mappings get the same texel count).
pub const CUBE_SIDES: [usize; 3] = [16, 32, 64];
/// Directions the maps are compared in.
pub const DIRECTIONS: usize = 50_000;
/// Sun directions (the cases).
pub const SUNS: usize = 8;
/// Sun lobe sharpness: radiance `SUN * exp(KAPPA (d.s - 1))`, about 2.9° to 1/e^0.5.
pub const KAPPA: f32 = 400.0;
pub const SUN: f32 = 50.0;

/// The analytic environment: a sky brighter towards +Y with a little azimuthal variation,
/// and a sun lobe around `sun`.
pub fn radiance(d: Vec3, sun: Vec3) -> f32 {
    0.5 + 0.4 * d.y + 0.1 * d.x * d.z + SUN * (KAPPA * (d.dot(sun) - 1.0)).exp()
}

/// The sun directions of the cases.
pub fn suns() -> Vec<Vec3> {
    fibonacci_sphere(SUNS)
        .into_iter()
        .map(|d| d.as_vec3())
        .collect()
}

/// A mapping's stored environment.
pub enum Map {
    Cube(CubeImage),
    Equirect(EquirectImage),
    /// A sphere map: `size x size` values, row 0 at v = 0.
    Sphere {
        size: usize,
        values: Vec<f32>,
    },
}

impl Map {
    /// `mapping` (cube, equirect, sphere) at memory level `cube_side`, storing `env`.
    pub fn bake(mapping: &str, cube_side: usize, env: impl Fn(Vec3) -> f32 + Sync) -> Self {
        match mapping {
            "cube" => Map::Cube(CubeImage::from_fn(cube_side, |d| [env(d); 3])),
            "equirect" => {
                let h = (3f64.sqrt() * cube_side as f64).round() as usize;
                Map::Equirect(EquirectImage::from_fn(2 * h, h, |d| [env(d); 3]))
            }
            _ => {
                let size = (6f64.sqrt() * cube_side as f64).round() as usize;
                let values = (0..size * size)
                    .into_par_iter()
                    .map(|i| {
                        let uv = Vec2::new(
                            ((i % size) as f32 + 0.5) / size as f32,
                            ((i / size) as f32 + 0.5) / size as f32,
                        );
                        env(sphere_uv_to_dir(uv))
                    })
                    .collect();
                Map::Sphere { size, values }
            }
        }
    }

    pub fn texels(&self) -> usize {
        match self {
            Map::Cube(c) => 6 * c.size() * c.size(),
            Map::Equirect(e) => e.width() * e.height(),
            Map::Sphere { size, .. } => size * size,
        }
    }

    /// The bilinear lookup in direction `d`.
    pub fn sample(&self, d: Vec3) -> f32 {
        match self {
            Map::Cube(c) => c.sample_bilinear(d)[0],
            Map::Equirect(e) => e.sample_bilinear(d)[0],
            Map::Sphere { size, values } => {
                let uv = sphere_uv(d);
                super::bilinear_clamped(values, *size, uv.x, uv.y)
            }
        }
    }
}

/// (mean |L_map - L| / mean L, max |L_map - L| / SUN) of `map` against `reference`.
pub fn map_error(
    map: &Map,
    directions: &[Vec3],
    reference: impl Fn(Vec3) -> f32 + Sync,
) -> (f64, f64) {
    let (abs_sum, ref_sum, max) = directions
        .par_iter()
        .map(|&d| {
            let want = f64::from(reference(d));
            let e = (f64::from(map.sample(d)) - want).abs();
            (e, want, e)
        })
        .reduce(
            || (0.0, 0.0, 0.0),
            |a, b| (a.0 + b.0, a.1 + b.1, a.2.max(b.2)),
        );
    (abs_sum / ref_sum, max / f64::from(SUN))
}

pub const MAPPINGS: [&str; 3] = ["cube", "equirect", "sphere"];

pub fn sweep() -> Result<Sweep, SweepError> {
    let directions: Vec<Vec3> = fibonacci_sphere(DIRECTIONS)
        .into_iter()
        .map(|d| d.as_vec3())
        .collect();
    let suns = suns();
    let mut variants = Vec::new();
    let mut cases = Vec::new();
    for side in CUBE_SIDES {
        for mapping in MAPPINGS {
            let per_sun: Vec<(f64, f64)> = suns
                .iter()
                .map(|&sun| {
                    let map = Map::bake(mapping, side, |d| radiance(d, sun));
                    map_error(&map, &directions, |d| radiance(d, sun))
                })
                .collect();
            let texels = Map::bake(mapping, side, |_| 0.0).texels();
            let name = format!("{mapping} {}k texels", (texels as f64 / 1000.0).round());
            let count = per_sun.len() as f64;
            let dimension = if mapping == "cube" { "cube" } else { "2d" };
            let node = EnvLookup::from_options(&Options::new().with("mapping", mapping))?;
            variants.push(VariantRow {
                variant: name.clone(),
                node: Some(NodeSpec::of(
                    &node,
                    &[BenchTexture::new("map", "@checker", dimension)],
                )),
                errors: vec![
                    Some(per_sun.iter().map(|e| e.0).sum::<f64>() / count),
                    Some(per_sun.iter().map(|e| e.1).fold(0.0, f64::max)),
                    Some(texels as f64),
                ],
            });
            for (k, (sun, e)) in suns.iter().zip(&per_sun).enumerate() {
                cases.push(CaseRow {
                    case: format!(
                        "sun {} ({:.0}° elevation)",
                        k + 1,
                        sun.y.clamp(-1.0, 1.0).asin().to_degrees()
                    ),
                    variant: name.clone(),
                    errors: vec![Some(e.0), Some(e.1)],
                });
            }
        }
    }
    Ok(Sweep::new(
        "env-memory",
        "environment mappings at equal memory",
        format!(
            "An analytic environment (sky 0.5 + 0.4 y + 0.1 xz and a sun {SUN} exp({KAPPA} \
             (d.s - 1)), about 3° wide) stored in a cube, an equirect and a sphere map of the \
             same texel count (cube sides {CUBE_SIDES:?}), read back bilinearly and compared \
             with the analytic radiance in {DIRECTIONS} directions, averaged over {SUNS} sun \
             directions: mean |L - L_ref| / mean L_ref, and max |L - L_ref| relative to the \
             sun's peak. The per-sun table gives both."
        ),
        [
            ("mean abs err / mean L", Unit::Relative),
            ("max err / sun peak", Unit::Relative),
            ("texels", Unit::Count),
        ],
        variants,
    )
    .with_cases(cases))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn equal_memory_means_equal_texel_counts() {
        for side in CUBE_SIDES {
            let cube = Map::bake("cube", side, |_| 0.0).texels() as f64;
            for mapping in ["equirect", "sphere"] {
                let other = Map::bake(mapping, side, |_| 0.0).texels() as f64;
                assert!((other / cube - 1.0).abs() < 0.03, "{mapping} {side}");
            }
        }
    }

    /// At equal memory the sphere map is the worst (its sampling density falls to nothing
    /// towards -Z, whose whole neighbourhood it squeezes into the rim), the cube and the
    /// equirect are close (both sample the sphere within a small factor of uniformly away from
    /// the equirect's poles), and every mapping converges: each 4x in memory cuts its mean
    /// error by over 2x. Against a wrong reference (the sun 2° off) the finest map does not
    /// converge.
    #[test]
    fn the_known_ranking_at_equal_memory() {
        let s = sweep().expect("sweep");
        let err = |mapping: &str, level: usize, measure: usize| {
            s.variants
                .iter()
                .filter(|v| v.variant.starts_with(mapping))
                .nth(level)
                .and_then(|v| v.errors[measure])
                .expect(mapping)
        };
        for level in 0..CUBE_SIDES.len() {
            let (cube, equirect, sphere) = (
                err("cube", level, 0),
                err("equirect", level, 0),
                err("sphere", level, 0),
            );
            assert!(
                sphere > 1.5 * cube.max(equirect),
                "{level}: {cube} {equirect} {sphere}"
            );
            assert!(err("sphere", level, 1) > err("cube", level, 1).max(err("equirect", level, 1)));
            assert!(
                (cube / equirect - 1.0).abs() < 0.25,
                "{level}: {cube} {equirect}"
            );
            if level > 0 {
                for mapping in MAPPINGS {
                    let (coarse, fine) = (err(mapping, level - 1, 0), err(mapping, level, 0));
                    assert!(fine * 2.0 < coarse, "{mapping} {level}: {coarse} -> {fine}");
                }
            }
        }
        let sun = suns()[3];
        let wrong_sun = (sun + 0.035 * sun.any_orthonormal_vector()).normalize();
        let directions: Vec<Vec3> = fibonacci_sphere(DIRECTIONS)
            .into_iter()
            .map(|d| d.as_vec3())
            .collect();
        let finest = Map::bake("cube", CUBE_SIDES[2], |d| radiance(d, sun));
        let (right, _) = map_error(&finest, &directions, |d| radiance(d, sun));
        let (wrong, _) = map_error(&finest, &directions, |d| radiance(d, wrong_sun));
        assert!(wrong > 5.0 * right, "{right} {wrong}");
    }
}
