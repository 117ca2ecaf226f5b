//! Direct sums of a rotationally symmetric lobe over a set of texels, culled by tiles: the
//! Phong chain's quadrature of a box-filtered cube level, and its exact sum over the texels
//! light extraction took out.
//!
//! # What is summed
//! For a direction `r`, [`TiledTexels::lobe_sums`] gives `sum w L dw` and `sum w dw` over the
//! texels (direction `l`, radiance `L`, solid angle `dw`), `w = lobe(r . l)` where
//! `r . l > cut` and 0 elsewhere: a lobe that vanishes outside the cap of cosine `cut` around
//! `r` (the Phong lobe `max(0, r . l)^n` below a fraction `2^-k` of its peak has
//! `cut = 2^(-k / n)`).
//!
//! # Culling
//! The texels are grouped into tiles of nearby directions (8 x 8 texels of a cube face, or
//! runs of a light's texels), each with the cone that bounds its texel centres (axis, radius
//! `rho`). A tile whose axis is farther from `r` than the cap's angle plus `rho` holds no
//! texel inside the cap and is skipped: the sum is the same as over every texel, at the cost
//! of one dot product per tile plus the texels of the tiles that reach the cap.
//!
//! # Layout
//! Blocks of 8 texels, struct-of-arrays inside a block (direction, `L dw` per channel, `dw`),
//! tiles padded with texels of zero solid angle to whole blocks: the inner loop has no branch
//! and runs on 8 f32 lanes (the lobe must be branch-free for that; `irradiance::pow_unit` is).
//! `L dw` is stored divided by a power of two where the whole sum could overflow f32 (a
//! finite sky of 3e38), and multiplied back in f64, as `RadianceSamples` does.

use glam::Vec3;

use super::cube_pyramid::SourceTexel;
use shadeloom_assets::env::EquirectImage;

const LANES: usize = 8;

/// Side of a cube face tile, in texels.
const TILE: usize = 8;

/// A light's texels (in scan order) per tile.
const LIGHT_RUN: usize = 16;

/// Allowance for f32 rounding in the cull test (a texel there has a weight near the cut,
/// so either answer is right).
const CULL_MARGIN: f32 = 1e-4;

/// The power of two that texel sums of radiance up to `peak` are divided by: 1, unless the
/// whole sphere's power (`4 pi peak`) would overflow f32 partial sums, in which case it
/// brings that power to at most 1 (exact: a power of two).
pub(super) fn scale_for(peak: f32) -> f64 {
    let power = f64::from(peak) * 4.0 * std::f64::consts::PI;
    if power.is_finite() && power > 2f64.powi(64) {
        2f64.powi(power.log2().ceil() as i32)
    } else {
        1.0
    }
}

/// Eight texels, struct-of-arrays.
#[derive(Clone, Copy, Default)]
struct Block {
    x: [f32; LANES],
    y: [f32; LANES],
    z: [f32; LANES],
    /// Radiance x solid angle / scale, per channel.
    r: [f32; LANES],
    g: [f32; LANES],
    b: [f32; LANES],
    omega: [f32; LANES],
}

/// A tile's blocks and the cone bounding its texel centres.
struct Tile {
    axis: Vec3,
    cos_radius: f32,
    sin_radius: f32,
    blocks: std::ops::Range<usize>,
}

/// Texels grouped into culling tiles (module docs).
pub(super) struct TiledTexels {
    tiles: Vec<Tile>,
    blocks: Vec<Block>,
    scale: f64,
}

impl TiledTexels {
    /// Tiles of the given groups of texels (each group should be compact on the sphere: its
    /// cone is what culls it).
    fn new(groups: Vec<Vec<&SourceTexel>>) -> Self {
        let peak = groups
            .iter()
            .flatten()
            .map(|t| t.radiance.abs().max_element())
            .fold(0.0f32, f32::max);
        let scale = scale_for(peak);
        let mut blocks = Vec::new();
        let mut tiles = Vec::with_capacity(groups.len());
        for group in groups.iter().filter(|g| !g.is_empty()) {
            let sum: Vec3 = group.iter().map(|t| t.dir).sum();
            let axis = sum.try_normalize().unwrap_or(group[0].dir);
            let cos_radius = group
                .iter()
                .map(|t| axis.dot(t.dir))
                .fold(1.0f32, f32::min)
                .clamp(-1.0, 1.0);
            let start = blocks.len();
            for chunk in group.chunks(LANES) {
                let mut block = Block::default();
                for (k, t) in chunk.iter().enumerate() {
                    let weighted = if scale == 1.0 {
                        t.radiance * t.omega
                    } else {
                        (t.radiance.as_dvec3() * (f64::from(t.omega) / scale)).as_vec3()
                    };
                    (block.x[k], block.y[k], block.z[k]) = (t.dir.x, t.dir.y, t.dir.z);
                    (block.r[k], block.g[k], block.b[k]) = (weighted.x, weighted.y, weighted.z);
                    block.omega[k] = t.omega;
                }
                blocks.push(block);
            }
            tiles.push(Tile {
                axis,
                cos_radius,
                sin_radius: (1.0 - cos_radius * cos_radius).max(0.0).sqrt(),
                blocks: start..blocks.len(),
            });
        }
        TiledTexels {
            tiles,
            blocks,
            scale,
        }
    }

    /// The texels of a cube level of `size` texels a side, as [`super::cube_pyramid::source_texels`]
    /// lists them (face after face, row-major), in tiles of 8 x 8.
    pub(super) fn cube_level(texels: &[SourceTexel], size: usize) -> Self {
        let t = TILE.min(size).max(1);
        let per_side = size.div_ceil(t);
        let mut groups = Vec::with_capacity(6 * per_side * per_side);
        for face in 0..6 {
            for ty in 0..per_side {
                for tx in 0..per_side {
                    let rows = ty * t..((ty + 1) * t).min(size);
                    let group = rows
                        .flat_map(|y| {
                            (tx * t..((tx + 1) * t).min(size))
                                .map(move |x| &texels[(face * size + y) * size + x])
                        })
                        .collect();
                    groups.push(group);
                }
            }
        }
        Self::new(groups)
    }

    /// What light extraction took out of `env`: the texels where `residual` (same size)
    /// differs, with radiance `env - residual`, in runs of their scan order.
    pub(super) fn removed(env: &EquirectImage, residual: &EquirectImage) -> Self {
        let mut texels = Vec::new();
        if (env.width(), env.height()) == (residual.width(), residual.height()) {
            for y in 0..env.height() {
                let omega = env.texel_solid_angle(y) as f32;
                for x in 0..env.width() {
                    let (a, b) = (env.texel(x, y), residual.texel(x, y));
                    if a != b {
                        texels.push(SourceTexel {
                            dir: env.texel_dir(x, y),
                            radiance: Vec3::from_array(a) - Vec3::from_array(b),
                            omega,
                        });
                    }
                }
            }
        }
        Self::new(
            texels
                .chunks(LIGHT_RUN)
                .map(|run| run.iter().collect())
                .collect(),
        )
    }

    pub(super) fn is_empty(&self) -> bool {
        self.tiles.is_empty()
    }

    /// `(sum w L dw, sum w dw)` with `w = lobe(r . l)` where `r . l > cut`, 0 elsewhere
    /// (module docs). `r` is unit; `cut` in [-1, 1].
    #[inline]
    pub(super) fn lobe_sums(
        &self,
        r: Vec3,
        cut: f32,
        lobe: impl Fn(f32) -> f32,
    ) -> ([f64; 3], f64) {
        let cos_cap = cut.clamp(-1.0, 1.0);
        let sin_cap = (1.0 - cos_cap * cos_cap).max(0.0).sqrt();
        let mut acc = [[0.0f32; LANES]; 4];
        for tile in &self.tiles {
            // The tile reaches the cap when the angle from r to its axis is below the cap's
            // plus the tile's radius; always, once those two add up to pi or more.
            if tile.cos_radius > -cos_cap {
                let reach = cos_cap * tile.cos_radius - sin_cap * tile.sin_radius;
                if r.dot(tile.axis) < reach - CULL_MARGIN {
                    continue;
                }
            }
            for block in &self.blocks[tile.blocks.clone()] {
                // Lane-wise passes with the lobe taken everywhere and masked after: straight
                // code the vectoriser turns into SIMD (a branch per lane kept it scalar).
                let mut w = [0.0f32; LANES];
                for (k, w) in w.iter_mut().enumerate() {
                    let c = r.x * block.x[k] + r.y * block.y[k] + r.z * block.z[k];
                    let v = lobe(c);
                    *w = if c > cut { v } else { 0.0 };
                }
                for k in 0..LANES {
                    acc[0][k] += w[k] * block.r[k];
                    acc[1][k] += w[k] * block.g[k];
                    acc[2][k] += w[k] * block.b[k];
                    acc[3][k] += w[k] * block.omega[k];
                }
            }
        }
        let sum = |lanes: &[f32; LANES]| lanes.iter().map(|&v| f64::from(v)).sum::<f64>();
        ([0, 1, 2].map(|c| sum(&acc[c]) * self.scale), sum(&acc[3]))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::precompute::cube_pyramid::{Pyramid, source_texels};
    use shadeloom_assets::env::CubeImage;

    /// The plain sum over every texel, to check the culled one against.
    fn every_texel(texels: &[SourceTexel], r: Vec3, cut: f32, n: f32) -> ([f64; 3], f64) {
        let (mut acc, mut total) = ([0.0f64; 3], 0.0f64);
        for t in texels {
            let c = r.dot(t.dir);
            if c > cut {
                let w = f64::from(c).powf(f64::from(n)) * f64::from(t.omega);
                for (a, l) in acc.iter_mut().zip(t.radiance.to_array()) {
                    *a += w * f64::from(l);
                }
                total += w;
            }
        }
        (acc, total)
    }

    #[test]
    fn culled_sums_equal_the_sums_over_every_texel() {
        let cube = CubeImage::from_fn(32, |d| [d.x + 1.5, (3.0 * d.y).sin() + 1.2, d.z * d.z]);
        let pyramid = Pyramid::new(&cube);
        for level in &pyramid.levels[..4] {
            let texels = source_texels(level);
            let tiled = TiledTexels::cube_level(&texels, level.size);
            for (n, cut) in [(160.0f32, 0.9f32), (8.0, 0.2), (0.0, 0.0), (2000.0, 0.99)] {
                for i in 0..40 {
                    let t = i as f32 * 0.61;
                    let r =
                        Vec3::new(t.sin() * (1.7 * t).cos(), t.cos(), (0.3 * t).sin()).normalize();
                    let lobe = |c: f32| if n > 0.0 { c.powf(n) } else { 1.0 };
                    let (got, got_total) = tiled.lobe_sums(r, cut, lobe);
                    let (want, want_total) = every_texel(&texels, r, cut, n);
                    let close = |a: f64, b: f64| (a - b).abs() <= 1e-5 * b.abs().max(1e-30);
                    assert!(
                        close(got_total, want_total) && (0..3).all(|c| close(got[c], want[c])),
                        "size {} n {n} r {r}: {got:?} {got_total} vs {want:?} {want_total}",
                        level.size
                    );
                }
            }
        }
    }

    #[test]
    fn removed_texels_are_the_difference_and_overflow_free() {
        let env = EquirectImage::from_fn(64, 32, |d| [1.0 + d.y; 3]);
        let mut lit = env.clone();
        lit.texels_mut()[5 * 64 + 7] = [3e38; 3];
        let removed = TiledTexels::removed(&lit, &env);
        let dir = env.texel_dir(7, 5);
        let (sum, total) = removed.lobe_sums(dir, 0.0, |_| 1.0);
        let want = (3e38 - f64::from(1.0 + dir.y)) * env.texel_solid_angle(5);
        assert!((sum[0] / want - 1.0).abs() < 1e-6, "{sum:?} vs {want}");
        assert!((total / env.texel_solid_angle(5) - 1.0).abs() < 1e-6);
        assert!(TiledTexels::removed(&env, &env).is_empty());
    }
}
