//! Prefiltered specular cube mip chains for glossy image-based lighting.
//!
//! Mip `k` of `L` levels stores, at each texel direction `R`, the environment convolved with the
//! normalised Phong lobe `D(w) = (n + 1) / (2 pi) max(0, R . w)^n` (it integrates to 1, so a
//! constant environment stays constant). Mip 0 is the mirror (`n = infinity`): the environment
//! resampled with area filtering.
//!
//! # Roughness <-> exponent
//!
//! Mip `k` has perceptual roughness `r = k / (L - 1)`; with `alpha = r^2` the exponent is
//! `n = 2 / alpha^2 - 2` (Walter et al. 2007's Beckmann <-> Phong correspondence), inverse
//! `r = (2 / (n + 2))^(1/4)`. A shader picks `mip = r * (L - 1)` for its roughness, or
//! `mip = phong_exponent_to_roughness(n) * (L - 1)` for a Phong exponent. Examples: r = 0.2 ->
//! n = 1248, r = 0.4 -> 76, r = 0.6 -> 13.4, r = 0.8 -> 2.9, r = 1 -> 0 (uniform hemisphere).
//!
//! # Sampling
//!
//! Each texel takes `samples` directions from the lobe itself (pdf = D, so the estimator is a
//! plain average), placed on a Hammersley set, and reads the source through a mip pyramid at
//! the level whose texel matches the sample's share of the lobe ("filtered importance
//! sampling", Krivanek & Colbert 2008: `lod = 0.5 log2(omega_s / omega_p)`, here without their
//! +1 bias). This trades a little extra blur for far less noise. The lobe is the same around
//! every texel's direction, so its samples (direction in the lobe's frame, weight, mip pair)
//! are computed once per level and only rotated per texel. The source, per level:
//! * **the cube pyramid** ([`super::cube_pyramid`], GGX's): the source resampled once to a cube
//!   (the smallest power of two a side whose texel resolves the sharpest lobe, but none finer
//!   than the source's texel, a quarter of its width: 256 for a 1024 x 512 source at n = 160
//!   and 512 samples), box-filtered into a bordered pyramid and read trilinearly (two bilinear
//!   taps, a few divisions, no trigonometry) when that cube's texel is no larger than the share
//!   of the lobe's peak sample (`omega_p <= 2 pi / (samples (n + 1))`): a coarser texel would
//!   blur the lobe. (Reading only the level nearest each sample's lod cut the bake's CPU time
//!   by a quarter on courtyard, but sunrise's n = 13.4 level then failed the sun test's 5% max
//!   error: 5.31%.)
//! * **the equirect pyramid** (solid-angle weighted, level 0 the source itself, `omega_p` the
//!   texel at the sample's latitude) for a lobe sharper than that (n = 510 at 512 samples on a
//!   256 x 128 source): full resolution, but two `atan2`/`asin` and eight taps per sample;
//! * **a direct sum** for the widest lobes (n = 0 and near it): where the cube level the peak
//!   sample reads has no more texels than the `4 samples` taps of the sampled filter, every
//!   texel of that level is weighted by `max(0, R . w)^n` times its solid angle (exact
//!   quadrature of the box-filtered source, no sampling noise; same cost or less).
//!
//! The error against the brute-force convolution of the full-resolution source is measured on
//! probe texels and returned.
//!
//! # Cost
//! `6 size_k^2 x samples` lobe samples per sampled mip (one bilinear tap each on the cube
//! pyramid, eight and two inverse trigonometric calls on the equirect one), plus the lights
//! below per texel. Courtyard 1024 x 512 at
//! base 128, 4 levels, 512 samples: measured in `docs/ibl_vs_cmgen.md`.
//!
//! # Suns
//!
//! A source far smaller than a sample's share of the lobe is where filtered importance
//! sampling errs most: read through a coarse level it is smeared over that level's texel, and
//! where the lobe's edge grazes it (the hemisphere of the roughest mip) half of that smear
//! falls on the wrong side (sunrise at 512 samples: mips 4-5 off by 7.6-12%, up to 127%). So
//! the dominant lights are taken out first ([`super::lights::extract_lights`]): the pyramid is
//! built from the residual, and the removed texels are integrated exactly against the lobe at
//! every output texel (a few hundred texels at most; the bake time barely changes).

use glam::Vec3;
use rayon::prelude::*;

use super::cube_pyramid::{
    LobeSample, Pyramid, direct_level, direct_sum, filter_texel, source_texels,
};
use super::irradiance::{RadianceSamples, progress_bar};
use super::lights::{LightOptions, extract_lights, luminance};
use super::sampling::{SplitMix64, hammersley, orthonormal_basis};
use shadeloom_assets::env::{CubeFace, CubeImage, EquirectImage, Rgb};

/// Exponent of the normalised Phong lobe for perceptual roughness `r` in [0, 1]
/// (infinite at r = 0: the mirror).
pub fn roughness_to_phong_exponent(roughness: f32) -> f32 {
    let r = roughness.clamp(0.0, 1.0);
    let a2 = r.powi(4);
    if a2 <= 0.0 {
        f32::INFINITY
    } else {
        (2.0 / a2 - 2.0).max(0.0)
    }
}

/// Inverse of [`roughness_to_phong_exponent`]; exponents <= 0 give 1, infinity gives 0.
pub fn phong_exponent_to_roughness(exponent: f32) -> f32 {
    if exponent.is_nan() || exponent <= 0.0 {
        1.0
    } else if exponent.is_infinite() {
        0.0
    } else {
        (2.0 / (exponent + 2.0)).powf(0.25)
    }
}

/// Largest accepted mip-0 face size.
pub const MAX_BASE_SIZE: usize = 4096;

#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PrefilterError {
    #[error(
        "prefilter needs at least one level, base size in 1..={MAX_BASE_SIZE} and samples >= 1 (got {levels} levels, base {base_size}, {samples} samples)"
    )]
    BadOptions {
        levels: usize,
        base_size: usize,
        samples: u32,
    },
}

/// What to bake.
#[derive(Clone, Debug)]
pub struct PrefilterOptions {
    /// Face size of mip 0; mip k is `max(base_size >> k, 1)`.
    pub base_size: usize,
    /// Number of mips (roughness 0 .. 1).
    pub levels: usize,
    /// Lobe samples per texel (mips >= 1).
    pub samples: u32,
    /// Texels per mip whose value is checked against the brute-force convolution (0 = skip).
    pub error_probes: usize,
    pub progress: bool,
}

impl Default for PrefilterOptions {
    fn default() -> Self {
        Self {
            base_size: 128,
            levels: 6,
            samples: 512,
            error_probes: 24,
            progress: false,
        }
    }
}

/// Measured error of one mip against the brute-force Phong convolution (relative error of
/// luminance at probe texel centres).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LevelError {
    pub probes: usize,
    pub mean_rel: f64,
    pub max_rel: f64,
}

#[derive(Clone, Debug)]
pub struct PrefilterLevel {
    pub mip: usize,
    pub size: usize,
    pub roughness: f32,
    /// Infinite for the mirror level.
    pub exponent: f32,
    /// Lobe samples per texel (0 for the mirror level, which is resampled, not integrated; for
    /// a level summed directly, the source texels summed).
    pub samples: u32,
    /// Summed over a cube pyramid level instead of sampled (module docs).
    pub summed: bool,
    pub error: Option<LevelError>,
    pub cube: CubeImage,
}

#[derive(Clone, Debug)]
pub struct PrefilteredCube {
    pub levels: Vec<PrefilterLevel>,
}

/// A solid-angle-weighted mip pyramid of an equirect image, read trilinearly.
struct EquirectPyramid {
    levels: Vec<EquirectImage>,
    /// `log2` of the base texel solid angle at the equator, `(2 pi / W)(pi / H)`.
    log2_equator_texel: f32,
    /// Smallest `cos(latitude)` used for the texel size (the pole row's centre).
    min_cos_lat: f32,
}

impl EquirectPyramid {
    /// The pyramid over `env`, which becomes its level 0 (taken, not copied: for an 8192 x 4096
    /// source that copy was 400 MB at the bake's peak).
    fn new(env: EquirectImage) -> Self {
        let (w, h) = (env.width() as f32, env.height() as f32);
        let mut levels = vec![env];
        while let Some(next) = levels.last().and_then(|l| l.downsample2()) {
            levels.push(next);
        }
        Self {
            levels,
            log2_equator_texel: (std::f32::consts::TAU / w * (std::f32::consts::PI / h)).log2(),
            min_cos_lat: (std::f32::consts::PI / (2.0 * h)).sin(),
        }
    }

    fn sample_uv(&self, u: f32, v: f32, lod: f32) -> Rgb {
        let max = (self.levels.len() - 1) as f32;
        let lod = lod.clamp(0.0, max);
        let l0 = lod.floor() as usize;
        let f = lod - l0 as f32;
        let a = self.levels[l0].sample_bilinear_uv(u, v);
        if f <= 0.0 || l0 + 1 >= self.levels.len() {
            return a;
        }
        let b = self.levels[l0 + 1].sample_bilinear_uv(u, v);
        [0, 1, 2].map(|c| a[c] + f * (b[c] - a[c]))
    }
}

/// One lobe sample around +Z, shared by every texel of a level (the Hammersley set is the same
/// for all of them; only the frame rotates).
struct EquirectSample {
    local: Vec3,
    /// `0.5 * log2(omega_s)` with `omega_s = 1 / (N pdf)`, the sample's share of the lobe.
    half_log2_omega: f32,
}

fn lobe_samples(exponent: f32, samples: u32) -> Vec<EquirectSample> {
    let inv_e1 = 1.0 / (exponent + 1.0);
    let norm = (exponent + 1.0) / std::f32::consts::TAU;
    (0..samples)
        .map(|i| {
            let (u1, u2) = hammersley(i, samples);
            let cos_t = u1.powf(inv_e1);
            let sin_t = (1.0 - cos_t * cos_t).max(0.0).sqrt();
            let (sp, cp) = (std::f32::consts::TAU * u2).sin_cos();
            let pdf = norm * cos_t.powf(exponent);
            let omega_s = 1.0 / (samples as f32 * pdf.max(1e-30));
            EquirectSample {
                local: Vec3::new(sin_t * cp, sin_t * sp, cos_t),
                half_log2_omega: 0.5 * omega_s.log2(),
            }
        })
        .collect()
}

/// Importance-sampled Phong-lobe integral at direction `r`.
fn filtered_lobe(pyramid: &EquirectPyramid, r: Vec3, lobe: &[EquirectSample]) -> Rgb {
    let (t, b) = orthonormal_basis(r);
    let mut acc = [0.0f64; 3];
    for s in lobe {
        let w = t * s.local.x + b * s.local.y + r * s.local.z;
        let y = w.y.clamp(-1.0, 1.0);
        let u = 0.5 + w.z.atan2(w.x) * (0.5 * std::f32::consts::FRAC_1_PI);
        let v = 0.5 - y.asin() * std::f32::consts::FRAC_1_PI;
        let cos_lat = (1.0 - y * y).max(0.0).sqrt().max(pyramid.min_cos_lat);
        // Level whose texel covers the sample's share of the lobe. Krivanek & Colbert add +1
        // for smoothness; measured on courtyard at 512 samples that doubles the error (mean
        // 2.9% -> 6.9% at n = 4.3), so no bias.
        let lod = s.half_log2_omega - 0.5 * (pyramid.log2_equator_texel + cos_lat.log2());
        let c = pyramid.sample_uv(u, v, lod);
        for ch in 0..3 {
            acc[ch] += c[ch] as f64;
        }
    }
    acc.map(|v| (v / lobe.len().max(1) as f64) as f32)
}

/// Bakes the mip chain from an equirect environment (see the module docs).
pub fn prefilter_specular(
    env: &EquirectImage,
    opts: &PrefilterOptions,
) -> Result<PrefilteredCube, PrefilterError> {
    prefilter_with(env, opts, true)
}

/// [`prefilter_specular`]; `take_out_lights: false` is the plain filtered importance sampling
/// of the whole environment (kept to measure what extraction gains).
fn prefilter_with(
    env: &EquirectImage,
    opts: &PrefilterOptions,
    take_out_lights: bool,
) -> Result<PrefilteredCube, PrefilterError> {
    if opts.levels == 0 || !(1..=MAX_BASE_SIZE).contains(&opts.base_size) || opts.samples == 0 {
        return Err(PrefilterError::BadOptions {
            levels: opts.levels,
            base_size: opts.base_size,
            samples: opts.samples,
        });
    }
    // The sun filtered through the pyramid is where the sampling errs most (a 1/2^lod-texel
    // source smeared over a coarse texel, the lobe edge grazing it): it is integrated exactly
    // instead, texel by texel, and the pyramid holds the rest.
    let (source, lights) = if take_out_lights {
        let ex = extract_lights(env, &LightOptions::compact());
        let lights = RadianceSamples::from_difference(env, &ex.residual);
        (ex.residual, lights)
    } else {
        (env.clone(), RadianceSamples::from_difference(env, env))
    };
    let reference = (opts.error_probes > 0).then(|| RadianceSamples::from_equirect(env));
    let sizes: Vec<usize> = (0..opts.levels)
        .map(|k| (opts.base_size >> k.min(63)).max(1))
        .collect();
    let exponents: Vec<f32> = (0..opts.levels)
        .map(|mip| match mip {
            0 => f32::INFINITY,
            _ => roughness_to_phong_exponent(mip as f32 / (opts.levels - 1) as f32),
        })
        .collect();
    let sharpest = exponents
        .iter()
        .copied()
        .filter(|n| n.is_finite())
        .fold(0.0, f32::max);
    let face = source_cube_size(source.width(), opts.base_size, opts.samples, sharpest);
    let cube = Pyramid::new(&source.to_cube(face));
    let max_level = cube.levels.len() - 1;
    let sharp = |n: f32| n.is_finite() && !cube_resolves(n, opts.samples, face);
    // The equirect pyramid only where a lobe is too sharp for the cube (it takes the source).
    let equirect = exponents
        .iter()
        .any(|&n| sharp(n))
        .then(|| EquirectPyramid::new(source));
    let total: usize = sizes.iter().skip(1).map(|s| 6 * s * s).sum();
    let bar = progress_bar(opts.progress, total as u64, "specular prefilter");
    let mut levels = Vec::with_capacity(opts.levels);
    for (mip, (&size, &exponent)) in sizes.iter().zip(&exponents).enumerate() {
        let roughness = if opts.levels > 1 {
            mip as f32 / (opts.levels - 1) as f32
        } else {
            0.0
        };
        if exponent.is_infinite() {
            levels.push(PrefilterLevel {
                mip,
                size,
                roughness,
                exponent: f32::INFINITY,
                samples: 0,
                summed: false,
                error: None,
                cube: env.to_cube(size),
            });
            continue;
        }
        let with_lights = |r: Vec3, mut v: Rgb| {
            if !lights.is_empty() {
                let exact = lights.phong_lobe(r, exponent);
                for c in 0..3 {
                    v[c] += exact[c] as f32;
                }
            }
            bar.inc(1);
            v
        };
        let peak_pdf = f64::from(exponent + 1.0) / std::f64::consts::TAU;
        let direct = direct_level(peak_pdf, opts.samples, face, max_level);
        let (cube, samples, summed) = match (&equirect, direct) {
            (_, Some(p)) => {
                let texels = source_texels(&cube.levels[p]);
                let lobe = |cos: f32, _| {
                    if exponent > 0.0 {
                        cos.powf(exponent)
                    } else {
                        1.0
                    }
                };
                let out = CubeImage::from_fn(size, |r| {
                    let r = r.normalize();
                    with_lights(r, direct_sum(&texels, r, lobe))
                });
                (out, texels.len() as u32, true)
            }
            (Some(pyramid), None) if sharp(exponent) => {
                let lobe = lobe_samples(exponent, opts.samples);
                let out =
                    CubeImage::from_fn(size, |r| with_lights(r, filtered_lobe(pyramid, r, &lobe)));
                (out, opts.samples, false)
            }
            _ => {
                let lobe = cube_lobe(exponent, opts.samples, face, max_level);
                let out =
                    CubeImage::from_fn(size, |r| with_lights(r, filter_texel(&cube, r, &lobe)));
                (out, opts.samples, false)
            }
        };
        let error = reference
            .as_ref()
            .map(|refs| measure_error(&cube, refs, exponent, opts.error_probes, mip as u64));
        levels.push(PrefilterLevel {
            mip,
            size,
            roughness,
            exponent,
            samples,
            summed,
            error,
            cube,
        });
    }
    bar.finish_and_clear();
    Ok(PrefilteredCube { levels })
}

/// Face size of the cube the lobes are sampled from (module docs): the smallest power of two
/// whose texel resolves the sharpest lobe (exponent `sharpest`, `samples` samples), but no
/// finer than the source's own texel (the power of two at least a quarter of its width, about
/// an equator texel), and at least the chain's base size.
fn source_cube_size(source_width: usize, base_size: usize, samples: u32, sharpest: f32) -> usize {
    let share = std::f64::consts::TAU / (f64::from(samples) * f64::from(sharpest.max(0.0) + 1.0));
    let need = (4.0 * std::f64::consts::PI / (6.0 * share)).sqrt().ceil() as usize;
    let source = (source_width / 4).max(1).next_power_of_two();
    need.max(1)
        .next_power_of_two()
        .min(source)
        .min(MAX_BASE_SIZE)
        .max(base_size)
}

/// Whether a cube of `face` texels a side resolves the Phong lobe of exponent `n` sampled
/// `samples` times: its mean texel is no larger than the peak sample's share of the lobe.
fn cube_resolves(n: f32, samples: u32, face: usize) -> bool {
    let peak_share = std::f64::consts::TAU / (f64::from(samples) * f64::from(n + 1.0));
    super::cube_pyramid::base_texel_solid_angle(face) <= peak_share
}

/// The level's lobe samples for the cube pyramid (pdf = D, weight 1 / samples).
fn cube_lobe(exponent: f32, samples: u32, face: usize, max_level: usize) -> Vec<LobeSample> {
    let e = f64::from(exponent);
    let norm = (e + 1.0) / std::f64::consts::TAU;
    (0..samples)
        .map(|i| {
            let (u1, u2) = hammersley(i, samples);
            let cos_t = f64::from(u1).powf(1.0 / (e + 1.0));
            let sin_t = (1.0 - cos_t * cos_t).max(0.0).sqrt();
            let (sp, cp) = (std::f64::consts::TAU * f64::from(u2)).sin_cos();
            let pdf = norm * cos_t.powf(e);
            let omega_s = 1.0 / (f64::from(samples) * pdf.max(1e-300));
            let local = Vec3::new((sin_t * cp) as f32, (sin_t * sp) as f32, cos_t as f32);
            LobeSample::new(local, 1.0 / samples as f32, omega_s, face, max_level, 0.0)
        })
        .collect()
}

/// Compares `probes` deterministic texels of `cube` with the brute-force convolution.
fn measure_error(
    cube: &CubeImage,
    reference: &RadianceSamples,
    exponent: f32,
    probes: usize,
    seed: u64,
) -> LevelError {
    let size = cube.size();
    let mut rng = SplitMix64::new(0x5EED ^ seed);
    let picks: Vec<(CubeFace, usize, usize)> = (0..probes)
        .map(|i| {
            let face = CubeFace::ALL[i % 6];
            let x = (rng.next_u64() % size as u64) as usize;
            let y = (rng.next_u64() % size as u64) as usize;
            (face, x, y)
        })
        .collect();
    let errs: Vec<f64> = picks
        .par_iter()
        .map(|&(face, x, y)| {
            let r = cube.texel_dir(face, x, y);
            let truth = luminance(reference.phong_lobe(r, exponent));
            let got = cube.texel(face, x, y).map(|c| c as f64);
            (luminance(got) - truth).abs() / truth.max(1e-30)
        })
        .collect();
    LevelError {
        probes,
        mean_rel: errs.iter().sum::<f64>() / probes.max(1) as f64,
        max_rel: errs.iter().cloned().fold(0.0, f64::max),
    }
}

#[cfg(test)]
#[path = "prefilter_tests.rs"]
mod tests;
