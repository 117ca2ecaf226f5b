//! Ambient occlusion stored three ways: none (AO = 1), per vertex, and per texel of a lightmap
//! at several resolutions, against the exact AO of a procedural mesh whose AO is known in
//! closed form.
//!
//! The mesh is a comb: a unit floor (y = 0, x and z in \[0, 1\], a [`FLOOR_CELLS`]² grid) with
//! [`WALLS`] thin walls of height [`WALL_HEIGHT`] standing across it (planes x = const, full
//! length in z). A floor point between walls at distances `a` (left) and `b` (right) sees the
//! sky above both wall tops; seen in cross-section each wall is an infinite strip, whose
//! cosine-weighted view factor from the point is `(1 - d / sqrt(d² + H²)) / 2`, so the
//! accessibility is
//!
//! ```text
//! A(x) = (f(a) + f(b)) / 2,   f(d) = d / sqrt(d² + H²)   (f = 1 where there is no wall)
//! ```
//!
//! (the farther walls are as high as the nearest and hide behind it). Away from the walls'
//! ends the finite walls miss less than 1e-3 of it; the test checks the ray tracer at a high
//! sample count against the formula. Every variant is baked by the real baker
//! ([`AoBaker`], [`BAKE_SAMPLES`] rays per point), then reconstructed as the GPU would:
//! barycentric between vertices, bilinear between texel centres (clamped at the edges).

use super::{BenchTexture, NodeSpec, Sweep, Unit, VariantRow};
use crate::ao_modulate::AoModulate;
use crate::precompute::ao::{AoBaker, AoError, AoOptions};
use glam::Vec2;
use shadeloom_assets::MeshData;
use shadeloom_core::Options;

/// Walls across the floor.
pub const WALLS: usize = 32;
/// Wall height (half the wall spacing).
pub const WALL_HEIGHT: f32 = 0.5 / WALLS as f32;
/// The floor grid of the per-vertex variant: `FLOOR_CELLS + 1` vertices a side.
pub const FLOOR_CELLS: usize = 48;
/// Lightmap sides of the per-texel variants.
pub const TEXEL_SIZES: [usize; 4] = [32, 64, 128, 256];
/// Rays per baked vertex or texel.
pub const BAKE_SAMPLES: u32 = 128;
/// Evaluation points across the walls (a prime, so they fall anywhere between texels).
pub const EVAL_X: usize = 997;
/// Rows of evaluation points, away from the walls' ends.
pub const EVAL_Z: [f32; 4] = [0.35, 0.45, 0.55, 0.65];

/// x of wall `k`: offset off the texel centres and floor vertices, so no bake point sits on
/// a wall.
pub fn wall_x(k: usize) -> f32 {
    (k as f32 + 0.3) / WALLS as f32
}

/// The exact accessibility of the floor at `x` for walls of height `height` (module docs).
pub fn comb_accessibility(x: f32, height: f32) -> f32 {
    let f = |d: Option<f32>| d.map_or(1.0, |d| d / (d * d + height * height).sqrt());
    let left = (0..WALLS).rev().map(wall_x).find(|w| *w <= x);
    let right = (0..WALLS).map(wall_x).find(|w| *w > x);
    (f(left.map(|w| x - w)) + f(right.map(|w| w - x))) / 2.0
}

/// The comb mesh: floor vertices first (row-major in z, then x), then 4 per wall.
pub fn comb_mesh() -> MeshData {
    let mut m = MeshData::default();
    let n = FLOOR_CELLS;
    for j in 0..=n {
        for i in 0..=n {
            m.positions
                .push([i as f32 / n as f32, 0.0, j as f32 / n as f32]);
        }
    }
    for j in 0..n {
        for i in 0..n {
            let a = (j * (n + 1) + i) as u32;
            let (b, c, d) = (a + 1, a + (n + 1) as u32, a + (n + 2) as u32);
            m.indices.extend([a, c, b, b, c, d]);
        }
    }
    for k in 0..WALLS {
        let x = wall_x(k);
        let base = m.positions.len() as u32;
        m.positions.extend([
            [x, 0.0, 0.0],
            [x, 0.0, 1.0],
            [x, WALL_HEIGHT, 1.0],
            [x, WALL_HEIGHT, 0.0],
        ]);
        m.indices
            .extend([base, base + 1, base + 2, base, base + 2, base + 3]);
    }
    m.generate_normals();
    m
}

/// Lightmap UVs: the floor maps onto the whole map (u = x, v = z); the walls fall outside it.
fn lightmap_uvs(mesh: &MeshData) -> Vec<Vec2> {
    let floor = (FLOOR_CELLS + 1) * (FLOOR_CELLS + 1);
    mesh.positions
        .iter()
        .enumerate()
        .map(|(i, p)| {
            if i < floor {
                Vec2::new(p[0], p[2])
            } else {
                Vec2::new(-1.0, -1.0)
            }
        })
        .collect()
}

/// One stored AO representation of the comb's floor.
pub enum Stored {
    None,
    /// Values of the floor vertices (row-major, `FLOOR_CELLS + 1` a side).
    Vertices(Vec<f32>),
    /// A `size x size` lightmap, row 0 at v = 0.
    Texels {
        size: usize,
        values: Vec<f32>,
    },
}

impl Stored {
    /// The AO the shader would see at floor point (x, z).
    pub fn at(&self, x: f32, z: f32) -> f32 {
        match self {
            Stored::None => 1.0,
            Stored::Vertices(v) => {
                let n = FLOOR_CELLS;
                let (gx, gz) = (x * n as f32, z * n as f32);
                let (i, j) = (
                    (gx.floor() as usize).min(n - 1),
                    (gz.floor() as usize).min(n - 1),
                );
                let (s, t) = (gx - i as f32, gz - j as f32);
                let at = |i: usize, j: usize| v[j * (n + 1) + i];
                let (a, b, c, d) = (at(i, j), at(i + 1, j), at(i, j + 1), at(i + 1, j + 1));
                // The cell's triangles are (a, c, b) below the diagonal s + t = 1, (b, c, d) above.
                if s + t <= 1.0 {
                    a * (1.0 - s - t) + b * s + c * t
                } else {
                    d * (s + t - 1.0) + b * (1.0 - t) + c * (1.0 - s)
                }
            }
            Stored::Texels { size, values } => super::bilinear_clamped(values, *size, x, z),
        }
    }

    /// Values stored.
    pub fn count(&self) -> usize {
        match self {
            Stored::None => 0,
            Stored::Vertices(v) => v.len(),
            Stored::Texels { values, .. } => values.len(),
        }
    }
}

/// Every variant, baked: (name, node timed for it, stored AO).
pub fn bake_variants() -> Result<Vec<(String, NodeSpec, Stored)>, AoError> {
    let mesh = comb_mesh();
    let baker = AoBaker::new(&mesh)?;
    let opts = AoOptions {
        samples: BAKE_SAMPLES,
        ..AoOptions::default()
    };
    let floor = (FLOOR_CELLS + 1) * (FLOOR_CELLS + 1);
    let vertices = baker.bake_vertices(&mesh, &opts)?.values[..floor].to_vec();
    let uvs = lightmap_uvs(&mesh);
    // "none": the material without the node, its color the ambient term the timed AO
    // materials are fed (the view direction).
    let none = NodeSpec {
        kind: "geometry".into(),
        options: Options::new().with("attribute", "view_dir"),
        textures: Vec::new(),
    };
    let texture = NodeSpec::of(
        &AoModulate::texture(0),
        &[BenchTexture::new("ao_map", "@checker", "2d")],
    );
    let mut variants = vec![
        ("none".to_string(), none, Stored::None),
        (
            format!("per-vertex ({0}x{0})", FLOOR_CELLS + 1),
            NodeSpec::of(&AoModulate::vertex(), &[]),
            Stored::Vertices(vertices),
        ),
    ];
    for size in TEXEL_SIZES {
        let texels = baker.bake_texels(&mesh, &uvs, size, size, &opts)?;
        variants.push((
            format!("per-texel {size}²"),
            texture.clone(),
            Stored::Texels {
                size,
                values: texels.values,
            },
        ));
    }
    Ok(variants)
}

/// (mean, max) |AO - reference| over the evaluation points.
pub fn errors_against(stored: &Stored, reference: impl Fn(f32) -> f32) -> (f64, f64) {
    let (mut sum, mut max, mut count) = (0.0f64, 0.0f64, 0usize);
    for z in EVAL_Z {
        for i in 0..EVAL_X {
            let x = (i as f32 + 0.5) / EVAL_X as f32;
            let e = f64::from((stored.at(x, z) - reference(x)).abs());
            sum += e;
            max = max.max(e);
            count += 1;
        }
    }
    (sum / count as f64, max)
}

pub fn sweep() -> Result<Sweep, AoError> {
    let variants = bake_variants()?
        .into_iter()
        .map(|(variant, node, stored)| {
            let (mean, max) = errors_against(&stored, |x| comb_accessibility(x, WALL_HEIGHT));
            VariantRow {
                variant,
                node: Some(node),
                errors: vec![Some(mean), Some(max), Some(stored.count() as f64)],
            }
        })
        .collect();
    Ok(Sweep::new(
        "ao-storage",
        "ambient occlusion: none / per vertex / per texel",
        format!(
            "AO of a comb (a unit floor with {WALLS} walls of height 1/{inverse_height} across \
             it) stored per vertex of its {side}x{side}-vertex floor or per texel of a lightmap, baked by the ray \
             tracer at {BAKE_SAMPLES} rays per point and reconstructed as the GPU does \
             (barycentric / bilinear), against the comb's exact AO (f(a) + f(b)) / 2, \
             f(d) = d / sqrt(d² + H²), at {points} floor points. Cost: the ao-modulate node reading \
             the vertex attribute or the AO texture; none: the material without it.",
            side = FLOOR_CELLS + 1,
            inverse_height = (1.0 / WALL_HEIGHT).round(),
            points = EVAL_X * EVAL_Z.len()
        ),
        [
            ("mean abs err", Unit::Absolute),
            ("max abs err", Unit::Absolute),
            ("stored values", Unit::Count),
        ],
        variants,
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The ray tracer at a high sample count agrees with the comb's formula (so the formula is
    /// the AO the baker computes on this mesh), and a wrong formula (walls of twice the
    /// height, or the uncosine-weighted visible fraction) is far outside that agreement.
    #[test]
    fn the_exact_ao_is_what_the_ray_tracer_converges_to() {
        let mesh = comb_mesh();
        let baker = AoBaker::new(&mesh).expect("bvh");
        let opts = AoOptions {
            samples: 8192,
            ..AoOptions::default()
        };
        let (mut worst, mut worst_double, mut worst_uniform) = (0.0f32, 0.0f32, 0.0f32);
        for k in 0..40 {
            let x = (k as f32 + 0.37) / 40.0;
            let traced =
                baker.accessibility_at(glam::Vec3::new(x, 0.0, 0.5), glam::Vec3::Y, &opts, k);
            worst = worst.max((traced - comb_accessibility(x, WALL_HEIGHT)).abs());
            worst_double =
                worst_double.max((traced - comb_accessibility(x, 2.0 * WALL_HEIGHT)).abs());
            // Uniform (not cosine) weighting: a strip hides (pi/2 - atan(d/H)) / pi of it.
            let uniform =
                |d: Option<f32>| d.map_or(0.5, |d| (d / WALL_HEIGHT).atan() / std::f32::consts::PI);
            let left = (0..WALLS).rev().map(wall_x).find(|w| *w <= x);
            let right = (0..WALLS).map(wall_x).find(|w| *w > x);
            let wrong = uniform(left.map(|w| x - w)) + uniform(right.map(|w| w - x));
            worst_uniform = worst_uniform.max((traced - wrong).abs());
        }
        // 8192 stratified rays: well under 1% (4 binomial sigma at p = 0.5 is 0.022).
        assert!(worst < 0.01, "{worst}");
        assert!(worst_double > 0.1, "{worst_double}");
        assert!(worst_uniform > 0.03, "{worst_uniform}");
    }

    #[test]
    fn the_formula_matches_hand_values() {
        // Midway between walls 0 and 1: a = b = 1/64 = H, f = 1/sqrt 2.
        let mid = (wall_x(0) + wall_x(1)) / 2.0;
        assert!((comb_accessibility(mid, WALL_HEIGHT) - 0.5f32.sqrt()).abs() < 1e-5);
        // Left of every wall: open on the left.
        let x = wall_x(0) / 2.0;
        let d = wall_x(0) - x;
        let want = (1.0 + d / (d * d + WALL_HEIGHT * WALL_HEIGHT).sqrt()) / 2.0;
        assert!((comb_accessibility(x, WALL_HEIGHT) - want).abs() < 1e-6);
    }

    /// More stored values, less error: none is worst, each doubling of the lightmap side
    /// lowers the error, and the finest map is within a few thousandths of the exact AO.
    /// Against a wrong reference (walls of twice the height) nothing converges.
    #[test]
    fn finer_storage_is_closer_to_the_exact_ao() {
        let s = sweep().expect("sweep");
        let mean: Vec<f64> = s.variants.iter().map(|v| v.errors[0].unwrap()).collect();
        println!(
            "{:?}",
            s.variants
                .iter()
                .map(|v| (&v.variant, v.errors[0], v.errors[1]))
                .collect::<Vec<_>>()
        );
        let names: Vec<&str> = s.variants.iter().map(|v| v.variant.as_str()).collect();
        assert_eq!(names[0], "none");
        assert!(names[1].starts_with("per-vertex"));
        assert!(mean[1] < mean[0], "{mean:?}");
        for w in mean[2..].windows(2) {
            assert!(w[1] < w[0], "{mean:?}");
        }
        assert!(mean[0] > 0.1, "{mean:?}");
        assert!(mean[5] < 0.01, "{mean:?}");
        let variants = bake_variants().expect("bake");
        let (finest, _) =
            errors_against(&variants[5].2, |x| comb_accessibility(x, 2.0 * WALL_HEIGHT));
        assert!(finest > 0.05, "{finest}");
    }

    #[test]
    fn stored_reconstruction_interpolates_between_samples() {
        // A lightmap ramp in u: bilinear returns the ramp between texel centres and clamps
        // outside them.
        let size = 4;
        let values: Vec<f32> = (0..size * size).map(|i| (i % size) as f32).collect();
        let t = Stored::Texels { size, values };
        assert!((t.at(0.375, 0.5) - 1.0).abs() < 1e-6);
        assert!((t.at(0.5, 0.5) - 1.5).abs() < 1e-6);
        assert_eq!(t.at(0.0, 0.5), 0.0);
        // Vertices holding x: barycentric interpolation reproduces x on both triangles.
        let n = FLOOR_CELLS;
        let v: Vec<f32> = (0..(n + 1) * (n + 1))
            .map(|k| (k % (n + 1)) as f32 / n as f32)
            .collect();
        let v = Stored::Vertices(v);
        for (x, z) in [(0.301, 0.2), (0.7, 0.71), (0.999, 0.999)] {
            assert!((v.at(x, z) - x).abs() < 1e-5, "{x} {z}");
        }
        assert_eq!(Stored::None.at(0.3, 0.3), 1.0);
    }
}
