//! GGX (Trowbridge-Reitz) split-sum precomputation for the `pbr` node: the prefiltered
//! specular cube chain ("LD") and the DFG lookup table, after Karis 2013 and Filament's
//! `CubemapIBL` (`libs/ibl/src/CubemapIBL.cpp`).
//!
//! # Prefiltered radiance
//! Mip `k` stores, for each texel direction `R` (and `N = V = R`, the split-sum assumption),
//! ```text
//! LD(R) = integral L(l) D(h) max(N.l, 0) dl / integral D(h) max(N.l, 0) dl
//! ```
//! with `D` the GGX distribution of `alpha = r^2` at that mip's perceptual roughness `r`.
//! [`RoughnessMapping`] gives `r` per mip:
//! * `Linear` (default; Bevy's and the `pbr` node's `lod = r * (levels - 1)`):
//!   `r = k / (levels - 1)`;
//! * `Filament` (cmgen's): `k / (levels - 1) = r (2 - r)`, i.e. `r = 1 - sqrt(1 - k / (levels - 1))`
//!   (Filament's runtime `lod = max_lod * r (2 - r)`).
//!
//! # Sampling (why it is fast)
//! The environment is resampled once to a cube of the base size and box-filtered into a mip
//! pyramid whose faces carry a one-texel border copied from their neighbours (so a bilinear
//! tap never branches on a seam). Per level, `samples` half vectors `h` are drawn from
//! `D(h) (N.h)` on a Hammersley set; those with `N.l > 0` are kept with weight `N.l` (the
//! estimator is `sum N.l L(l) / sum N.l`, Filament's) and each reads the pyramid trilinearly at
//! the level whose texel matches the sample's solid angle: with `pdf(l) = D / 4`,
//! `omega_s = 1 / (n pdf)`, `omega_p = 4 pi / (6 size^2)`,
//! `lod = 0.5 log2(omega_s / omega_p) + bias` (Krivanek & Colbert's filtered importance
//! sampling; Filament's `bias` is 1, `log4 K` with K = 4; the default here is 0, which
//! measured 2-3x less error against the brute force). This is computed once per level;
//! per texel only a rotation into its frame and the trilinear tap remain (f32, all texels in
//! parallel). Mip 0 (`r = 0`) is the resampled environment itself.
//!
//! The widest lobes (roughness near 1) are summed instead of sampled: where the pyramid level
//! the samples would read at the lobe's peak has no more texels than the samples read (4 per
//! bilinear tap), every texel of that level is weighted by `D(h) N.l` times its solid angle
//! (exact quadrature of the box-filtered source: no sampling error, which at roughness 1 was
//! the worst texel's: max 32.7% at 128 samples). Same cost or less; see [`direct_level`].
//!
//! # DFG
//! [`dfg_texel`]: `(A, B)` with `integral f cos = F0 A + B` for the node's BRDF (Schlick
//! Fresnel, height-correlated Smith), importance sampled from GGX:
//! `A = avg((1 - Fc) g)`, `B = avg(Fc g)`, `g = 4 Vis N.l V.h / N.h`, `Fc = (1 - V.h)^5`.
//! [`dfg_lut`] stores it with texel `(i, j)` at `N.V = i / (size - 1)` (floored at the node's
//! 1e-4), `r = j / (size - 1)`: the node maps `(N.V, r)` onto texel centres.

use glam::{DVec3, Vec2, Vec3, Vec4};
use rayon::prelude::*;

use super::cube_pyramid::{
    LobeSample, Pyramid, SourceTexel, direct_level, direct_sum, filter_texel, source_texels,
};
use super::prefilter::PrefilterError;
use super::sampling::hammersley;
use crate::texture::reference::Image;
use shadeloom_assets::env::{CubeImage, EquirectImage, Rgb};

/// Which perceptual roughness each mip holds (module docs).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum RoughnessMapping {
    /// `r = k / (levels - 1)`.
    #[default]
    Linear,
    /// cmgen's: `k / (levels - 1) = r (2 - r)`.
    Filament,
}

impl RoughnessMapping {
    /// Perceptual roughness of mip `mip` of `levels`.
    pub fn roughness(self, mip: usize, levels: usize) -> f32 {
        if levels <= 1 {
            return 0.0;
        }
        let t = (mip as f32 / (levels - 1) as f32).clamp(0.0, 1.0);
        match self {
            RoughnessMapping::Linear => t,
            RoughnessMapping::Filament => {
                if t == 0.0 {
                    0.0
                } else {
                    (1.0 - (1.0 - t).max(0.0).sqrt()).clamp(0.0, 1.0)
                }
            }
        }
    }
    /// The (fractional) mip a shader reads for perceptual roughness `r`.
    pub fn lod(self, r: f32, levels: usize) -> f32 {
        let r = r.clamp(0.0, 1.0);
        let max = levels.saturating_sub(1) as f32;
        match self {
            RoughnessMapping::Linear => r * max,
            RoughnessMapping::Filament => r * (2.0 - r) * max,
        }
    }
}

/// What to bake.
#[derive(Debug, Clone)]
pub struct GgxOptions {
    /// Face size of mip 0; mip k is `max(base_size >> k, 1)`.
    pub base_size: usize,
    pub levels: usize,
    /// Half vectors drawn per texel (those below the horizon are dropped, as cmgen does).
    pub samples: u32,
    pub mapping: RoughnessMapping,
    /// Added to each sample's source mip (Filament: 1; 0 here, measured 2-3x less error:
    /// `ggx_error`'s test).
    pub lod_bias: f32,
}

impl Default for GgxOptions {
    fn default() -> Self {
        GgxOptions {
            base_size: 128,
            levels: 6,
            samples: 512,
            mapping: RoughnessMapping::Linear,
            lod_bias: 0.0,
        }
    }
}

#[derive(Debug, Clone)]
pub struct GgxLevel {
    pub mip: usize,
    pub size: usize,
    pub roughness: f32,
    /// Samples kept per texel (0 for the mirror level; for a level summed directly, the
    /// source texels summed).
    pub samples: u32,
    /// Summed over a pyramid level instead of sampled (module docs).
    pub summed: bool,
    pub cube: CubeImage,
}

#[derive(Debug, Clone)]
pub struct GgxCube {
    pub levels: Vec<GgxLevel>,
}

/// Half vector around +Z drawn from `D(h) (N.h)` for `alpha`, from (u1, u2) in [0, 1)^2.
pub fn sample_ggx(u1: f64, u2: f64, alpha: f64) -> DVec3 {
    let phi = std::f64::consts::TAU * u1;
    let cos2 = (1.0 - u2) / (1.0 + (alpha + 1.0) * ((alpha - 1.0) * u2));
    let cos = cos2.max(0.0).sqrt();
    let sin = (1.0 - cos2).max(0.0).sqrt();
    DVec3::new(sin * phi.cos(), sin * phi.sin(), cos)
}

/// GGX `D` in f64 for `a2 = alpha^2`.
pub fn distribution_f64(noh: f64, a2: f64) -> f64 {
    let f = noh * noh * (a2 - 1.0) + 1.0;
    a2 / (std::f64::consts::PI * f * f)
}

/// Floor of N.V (grazing and back-facing views): the `pbr` node's shader and the DFG table it
/// reads clamp alike.
pub const MIN_NOV: f32 = 1e-4;

fn visibility_f64(nol: f64, nov: f64, a2: f64) -> f64 {
    let gv = (nov * nov * (1.0 - a2) + a2).sqrt();
    let gl = (nol * nol * (1.0 - a2) + a2).sqrt();
    0.5 / (nol * gv + nov * gl).max(1e-300)
}

/// The split-sum `(A, B)` at `N.V = nov`, perceptual roughness `r` (module docs).
pub fn dfg_texel(nov: f32, r: f32, samples: u32) -> Vec2 {
    let nov = f64::from(nov.clamp(MIN_NOV, 1.0));
    let alpha = f64::from(r.clamp(0.0, 1.0)).powi(2);
    let a2 = alpha * alpha;
    let v = DVec3::new((1.0 - nov * nov).max(0.0).sqrt(), 0.0, nov);
    let (mut a, mut b) = (0.0f64, 0.0f64);
    for i in 0..samples {
        let (u1, u2) = hammersley(i, samples);
        let h = sample_ggx(f64::from(u2), f64::from(u1), alpha);
        let voh = v.dot(h);
        let l = 2.0 * voh * h - v;
        if l.z <= 0.0 || voh <= 0.0 {
            continue;
        }
        let g = 4.0 * visibility_f64(l.z, nov, a2) * l.z * voh / h.z.max(1e-300);
        let fc = (1.0 - voh).powi(5);
        a += (1.0 - fc) * g;
        b += fc * g;
    }
    let n = f64::from(samples.max(1));
    Vec2::new((a / n) as f32, (b / n) as f32)
}

/// The DFG table (module docs): R = A, G = B, B = 0, A = 1, `size x size`.
pub fn dfg_lut(size: usize, samples: u32) -> Image {
    let size = size.max(2);
    let texels: Vec<Vec4> = (0..size * size)
        .into_par_iter()
        .map(|i| {
            let (x, y) = (i % size, i / size);
            let d = (size - 1) as f32;
            let ab = dfg_texel(x as f32 / d, y as f32 / d, samples);
            Vec4::new(ab.x, ab.y, 0.0, 1.0)
        })
        .collect();
    Image {
        width: size,
        height: size,
        texels,
    }
}

fn lobe(
    alpha: f32,
    samples: u32,
    base_size: usize,
    max_level: usize,
    bias: f32,
) -> Vec<LobeSample> {
    let alpha = f64::from(alpha);
    let a2 = alpha * alpha;
    let mut out = Vec::with_capacity(samples as usize);
    for i in 0..samples {
        let (u1, u2) = hammersley(i, samples);
        let h = sample_ggx(f64::from(u2), f64::from(u1), alpha);
        let nol = 2.0 * h.z * h.z - 1.0;
        if nol <= 0.0 {
            continue;
        }
        let l = DVec3::new(2.0 * h.z * h.x, 2.0 * h.z * h.y, nol);
        let pdf = distribution_f64(h.z, a2) / 4.0;
        let omega_s = 1.0 / (f64::from(samples) * pdf.max(1e-300));
        out.push(LobeSample::new(
            l.as_vec3(),
            nol as f32,
            omega_s,
            base_size,
            max_level,
            bias,
        ));
    }
    let total: f32 = out.iter().map(|s| s.weight).sum();
    for s in &mut out {
        s.weight /= total.max(1e-30);
    }
    out
}

fn check(opts: &GgxOptions) -> Result<(), PrefilterError> {
    PrefilterError::check(opts.levels, opts.base_size, opts.samples)
}

/// Bakes the GGX chain of an equirect environment (module docs).
pub fn prefilter_ggx(env: &EquirectImage, opts: &GgxOptions) -> Result<GgxCube, PrefilterError> {
    check(opts)?;
    prefilter_ggx_cube(&env.to_cube(opts.base_size), opts)
}

/// Bakes the GGX chain of a cube environment whose face size is the base size.
pub fn prefilter_ggx_cube(base: &CubeImage, opts: &GgxOptions) -> Result<GgxCube, PrefilterError> {
    check(opts)?;
    let pyramid = Pyramid::new(base);
    let max_level = pyramid.levels.len() - 1;
    let mut levels = Vec::with_capacity(opts.levels);
    for mip in 0..opts.levels {
        let size = (opts.base_size >> mip.min(63)).max(1);
        let roughness = opts.mapping.roughness(mip, opts.levels);
        if roughness <= 0.0 {
            let cube = if size == base.size() {
                base.clone()
            } else {
                CubeImage::from_fn(size, |d| pyramid_mirror(&pyramid, d, base.size(), size))
            };
            levels.push(GgxLevel {
                mip,
                size,
                roughness,
                samples: 0,
                summed: false,
                cube,
            });
            continue;
        }
        let alpha = roughness * roughness;
        let peak_pdf = distribution_f64(1.0, f64::from(alpha * alpha)) / 4.0;
        if let Some(p) = direct_level(peak_pdf, opts.samples, base.size(), max_level) {
            let source = source_texels(&pyramid.levels[p]);
            let a2 = alpha * alpha;
            let cube = CubeImage::from_fn(size, |d| direct_texel(&source, d.normalize(), a2));
            levels.push(GgxLevel {
                mip,
                size,
                roughness,
                samples: source.len() as u32,
                summed: true,
                cube,
            });
            continue;
        }
        let samples = lobe(alpha, opts.samples, base.size(), max_level, opts.lod_bias);
        let cube = CubeImage::from_fn(size, |d| filter_texel(&pyramid, d, &samples));
        levels.push(GgxLevel {
            mip,
            size,
            roughness,
            samples: samples.len() as u32,
            summed: false,
            cube,
        });
    }
    Ok(GgxCube { levels })
}

/// `sum L D(h) N.l dw / sum D(h) N.l dw` over `source` for `N = V = r` (the module's LD).
fn direct_texel(source: &[SourceTexel], r: Vec3, a2: f32) -> Rgb {
    direct_sum(source, r, |nol, l| {
        let noh = (r + l).normalize().dot(r);
        let f = noh * noh * (a2 - 1.0) + 1.0;
        a2 / (std::f32::consts::PI * f * f) * nol
    })
}

/// A mirror level smaller than the base: the pyramid level of that size.
fn pyramid_mirror(pyramid: &Pyramid, d: Vec3, base: usize, size: usize) -> Rgb {
    let level = (base / size.max(1)).max(1).ilog2() as usize;
    pyramid.levels[level.min(pyramid.levels.len() - 1)]
        .sample(d)
        .to_array()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn mappings_hit_their_ends_and_invert() {
        for m in [RoughnessMapping::Linear, RoughnessMapping::Filament] {
            assert_eq!(m.roughness(0, 5), 0.0);
            assert!((m.roughness(4, 5) - 1.0).abs() < 1e-6);
            for k in 0..5 {
                let r = m.roughness(k, 5);
                assert!((m.lod(r, 5) - k as f32).abs() < 1e-4, "{m:?} {k}");
            }
        }
        // cmgen's level 1 of 4: r (2 - r) = 1/3.
        let r = RoughnessMapping::Filament.roughness(1, 4);
        assert!((r * (2.0 - r) - 1.0 / 3.0).abs() < 1e-6);
    }

    #[test]
    fn constant_environment_stays_constant() {
        let base = CubeImage::from_fn(16, |_| [2.0, 1.0, 0.5]);
        let opts = GgxOptions {
            base_size: 16,
            levels: 5,
            samples: 64,
            ..GgxOptions::default()
        };
        let pre = prefilter_ggx_cube(&base, &opts).unwrap();
        assert_eq!(
            pre.levels.iter().map(|l| l.size).collect::<Vec<_>>(),
            [16, 8, 4, 2, 1]
        );
        for level in &pre.levels {
            crate::precompute::bundled::assert_constant(&level.cube, [2.0, 1.0, 0.5]);
        }
        assert!(prefilter_ggx_cube(&base, &GgxOptions { samples: 0, ..opts }).is_err());
    }

    #[test]
    fn dfg_is_a_mirror_at_roughness_0_and_loses_energy_when_rough() {
        let m = dfg_texel(0.5, 0.0, 256);
        let fc = 0.5f32.powi(5);
        assert!(
            (m.x - (1.0 - fc)).abs() < 1e-4 && (m.y - fc).abs() < 1e-4,
            "{m}"
        );
        let rough = dfg_texel(0.5, 1.0, 4096);
        assert!(rough.x + rough.y < 0.9 && rough.x > 0.3, "{rough}");
        let lut = dfg_lut(8, 64);
        assert_eq!((lut.width, lut.height), (8, 8));
        assert!(
            lut.texels
                .iter()
                .all(|t| t.is_finite() && t.x >= 0.0 && t.y >= 0.0)
        );
    }
}
