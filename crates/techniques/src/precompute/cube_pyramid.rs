//! The cube source both specular bakers sample ([`super::ggx`]'s GGX chain and
//! [`super::prefilter`]'s Phong chain): a box-filtered mip pyramid whose faces carry a
//! one-texel border copied from their neighbours (so a bilinear tap never branches on a seam),
//! the per-level sample set every texel of a level shares (lobes are rotation-invariant around
//! the texel's direction, so only the frame rotates per texel), and the direct sum over a
//! coarse level that replaces sampling for the widest lobes.
//!
//! # Filtered importance sampling
//! A sample of pdf `p` drawn `N` times stands for `omega_s = 1 / (N p)` of the sphere; it reads
//! the pyramid trilinearly at `lod = 0.5 log2(omega_s / omega_p) + bias` with `omega_p =
//! 4 pi / (6 base^2)`, the mean texel of the base level (Krivanek & Colbert 2008). Computed once
//! per level ([`LobeSample::new`]); per texel only the rotation and the two bilinear taps
//! remain.
//!
//! # Direct sum
//! Where the level the lobe's peak sample reads has no more texels than the samples read
//! (4 per bilinear tap), every texel of that level is weighted by the lobe times its solid
//! angle instead ([`direct_level`], [`direct_sum`]): exact quadrature of the box-filtered
//! source, no sampling noise, same cost or less.

use glam::{Vec3, Vec3A};

use super::sampling::orthonormal_basis;

use shadeloom_assets::env::{
    CubeFace, CubeImage, Rgb, cube_dir_to_face_uv, cube_texel_solid_angle, face_point,
};

/// One cube level with a one-texel border taken from the neighbouring faces.
pub(super) struct BorderedLevel {
    pub(super) size: usize,
    /// The six faces one after the other, each `(size + 2)^2` texels, row-major, texel (x, y)
    /// of the face at (x + 1, y + 1). 16-byte texels: a tap's lerps are SIMD.
    texels: Vec<Vec3A>,
}

impl BorderedLevel {
    pub(super) fn new(cube: &CubeImage) -> Self {
        let n = cube.size();
        let stride = n + 2;
        let texels = CubeFace::ALL
            .iter()
            .flat_map(|&face| {
                let mut out = vec![Vec3A::ZERO; stride * stride];
                for j in 0..stride {
                    for i in 0..stride {
                        let (x, y) = (i as i64 - 1, j as i64 - 1);
                        out[j * stride + i] = Vec3A::from_array(
                            if (0..n as i64).contains(&x) && (0..n as i64).contains(&y) {
                                cube.texel(face, x as usize, y as usize)
                            } else {
                                // The extended texel's centre, re-projected onto its face.
                                let nf = n as f32;
                                let a = 2.0 * (x as f32 + 0.5) / nf - 1.0;
                                let b = 2.0 * (y as f32 + 0.5) / nf - 1.0;
                                let d = face_point(face, a, b);
                                let (f2, s2, t2) = cube_dir_to_face_uv(d);
                                let i2 = ((s2 * nf) as usize).min(n - 1);
                                let j2 = ((t2 * nf) as usize).min(n - 1);
                                cube.texel(f2, i2, j2)
                            },
                        );
                    }
                }
                out
            })
            .collect();
        BorderedLevel { size: n, texels }
    }

    /// Bilinear lookup along `d` (need not be unit).
    #[inline]
    pub(super) fn sample(&self, d: Vec3) -> Vec3 {
        let (face, s, t) = cube_dir_to_face_uv(d);
        self.bilinear(face, s, t).into()
    }

    /// Texel (x, y) of `face` (the interior is 0..size).
    fn texel(&self, face: CubeFace, x: usize, y: usize) -> Vec3A {
        let stride = self.size + 2;
        self.texels[(face.index() * stride + y + 1) * stride + x + 1]
    }

    /// Bilinear lookup at face coordinates `(s, t)` in [0, 1] (one face lookup serves every
    /// level a sample reads).
    #[inline(always)]
    fn bilinear(&self, face: CubeFace, s: f32, t: f32) -> Vec3A {
        let n = self.size as f32;
        let stride = self.size + 2;
        let (px, py) = (s * n + 0.5, t * n + 0.5);
        // px, py >= 0.5 (s, t in [0, 1]): truncation is the floor, without the libm call
        // `floor` is on targets without SSE4.1 (once per tap).
        let (x0, y0) = ((px as usize) as f32, (py as usize) as f32);
        let (fx, fy) = (px - x0, py - y0);
        let (x0, y0) = ((x0 as usize).min(self.size), (y0 as usize).min(self.size));
        let i = (face.index() * stride + y0) * stride + x0;
        let (row0, row1) = (
            &self.texels[i..i + 2],
            &self.texels[i + stride..i + stride + 2],
        );
        let top = row0[0].lerp(row0[1], fx);
        let bottom = row1[0].lerp(row1[1], fx);
        top.lerp(bottom, fy)
    }
}

/// 2x2 box average of a cube level (the pyramid's next level).
fn downsample(cube: &CubeImage) -> Option<CubeImage> {
    let n = cube.size();
    if n < 2 {
        return None;
    }
    let h = n / 2;
    Some(CubeImage::from_texel_fn(h, |face, x, y| {
        let mut acc = [0.0f32; 3];
        for (dx, dy) in [(0, 0), (1, 0), (0, 1), (1, 1)] {
            let t = cube.texel(face, 2 * x + dx, 2 * y + dy);
            for (a, t) in acc.iter_mut().zip(t) {
                *a += 0.25 * t;
            }
        }
        acc
    }))
}

/// The source pyramid, bordered, read trilinearly.
pub(super) struct Pyramid {
    pub(super) levels: Vec<BorderedLevel>,
}

impl Pyramid {
    pub(super) fn new(base: &CubeImage) -> Self {
        let mut cubes = vec![base.clone()];
        while let Some(next) = cubes.last().and_then(downsample) {
            cubes.push(next);
        }
        Pyramid {
            levels: cubes.iter().map(BorderedLevel::new).collect(),
        }
    }
}

/// One sample of a level's lobe, shared by all its texels.
pub(super) struct LobeSample {
    pub(super) l: Vec3,
    pub(super) weight: f32,
    pub(super) l0: usize,
    pub(super) l1: usize,
    pub(super) frac: f32,
}

impl LobeSample {
    /// A sample towards `l` (the lobe's frame, +Z its axis) of weight `weight` standing for the
    /// solid angle `omega_s`, read from a pyramid of `max_level + 1` levels over a base of
    /// `base_size` texels a side (module docs).
    pub(super) fn new(
        l: Vec3,
        weight: f32,
        omega_s: f64,
        base_size: usize,
        max_level: usize,
        bias: f32,
    ) -> Self {
        let lod = (0.5 * (omega_s / base_texel_solid_angle(base_size)).log2()) as f32 + bias;
        let lod = lod.clamp(0.0, max_level as f32);
        let l0 = lod as usize;
        LobeSample {
            l,
            weight,
            l0,
            l1: (l0 + 1).min(max_level),
            frac: lod - l0 as f32,
        }
    }
}

/// The mean texel solid angle of a cube of `base_size` texels a side, `4 pi / (6 base^2)`.
pub(super) fn base_texel_solid_angle(base_size: usize) -> f64 {
    4.0 * std::f64::consts::PI / (6.0 * (base_size * base_size) as f64)
}

/// The pyramid level a lobe whose peak pdf is `peak_pdf` is summed over instead of sampled
/// with `samples` samples, if any: the level its filtered importance samples read at the
/// lobe's peak (the finest they read, without the LOD bias), when its `6 m^2` texels are no
/// more than the `4 samples` texel reads of the sampled filter.
pub(super) fn direct_level(
    peak_pdf: f64,
    samples: u32,
    base_size: usize,
    max_level: usize,
) -> Option<usize> {
    let omega_s = 1.0 / (f64::from(samples) * peak_pdf.max(1e-300));
    let lod = (0.5 * (omega_s / base_texel_solid_angle(base_size)).log2()) as f32;
    let level = lod.clamp(0.0, max_level as f32).floor() as usize;
    let m = (base_size >> level.min(63)).max(1);
    (6 * m * m <= 4 * samples as usize).then_some(level)
}

pub(super) fn filter_texel(pyramid: &Pyramid, n: Vec3, lobe: &[LobeSample]) -> Rgb {
    let (t, b) = orthonormal_basis(n);
    let mut acc = Vec3A::ZERO;
    for s in lobe {
        let d = t * s.l.x + b * s.l.y + n * s.l.z;
        let (face, u, v) = cube_dir_to_face_uv(d);
        let c0 = pyramid.levels[s.l0].bilinear(face, u, v);
        let c = if s.frac > 0.0 && s.l1 != s.l0 {
            c0.lerp(pyramid.levels[s.l1].bilinear(face, u, v), s.frac)
        } else {
            c0
        };
        acc += c * s.weight;
    }
    acc.to_array()
}

/// A source texel: its centre direction (unit), radiance and solid angle.
pub(super) struct SourceTexel {
    pub(super) dir: Vec3,
    pub(super) radiance: Vec3,
    pub(super) omega: f32,
}

/// Every texel of a bordered level (its interior).
pub(super) fn source_texels(level: &BorderedLevel) -> Vec<SourceTexel> {
    let n = level.size;
    let mut out = Vec::with_capacity(6 * n * n);
    for face in CubeFace::ALL {
        for y in 0..n {
            for x in 0..n {
                let a = 2.0 * (x as f32 + 0.5) / n as f32 - 1.0;
                let b = 2.0 * (y as f32 + 0.5) / n as f32 - 1.0;
                out.push(SourceTexel {
                    dir: face_point(face, a, b).normalize(),
                    radiance: level.texel(face, x, y).into(),
                    omega: cube_texel_solid_angle(n, x, y) as f32,
                });
            }
        }
    }
    out
}

/// `sum L w dw / sum w dw` over `source`, `w = lobe(r . l, l)` for the texels with `r . l > 0`
/// (a lobe normalised by its own quadrature: a constant source stays constant).
#[inline]
pub(super) fn direct_sum(source: &[SourceTexel], r: Vec3, lobe: impl Fn(f32, Vec3) -> f32) -> Rgb {
    let (mut acc, mut total) = (Vec3::ZERO, 0.0f32);
    for t in source {
        let cos = r.dot(t.dir);
        if cos <= 0.0 {
            continue;
        }
        let w = lobe(cos, t.dir) * t.omega;
        acc += t.radiance * w;
        total += w;
    }
    (acc / total.max(1e-30)).to_array()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bordered_bilinear_matches_the_seamless_cpu_sampler() {
        let cube = CubeImage::from_fn(8, |d| [d.x + 1.0, d.y * d.y, (d.z * 3.0).sin() + 1.0]);
        let bordered = BorderedLevel::new(&cube);
        let mut worst = 0.0f32;
        for i in 0..500 {
            let t = i as f32 * 0.37;
            let d =
                Vec3::new(t.sin() * (t * 0.7).cos(), (t * 1.3).cos(), t.cos() * 0.8).normalize();
            let a = Vec3::from_array(cube.sample_bilinear(d));
            let b = bordered.sample(d);
            worst = worst.max((a - b).abs().max_element());
        }
        assert!(worst < 1e-5, "{worst}");
    }
}
