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
//! # Quadrature
//!
//! Each filtered mip is either summed directly over a box-filtered cube level or importance
//! sampled, whichever its sample budget allows (`samples` samples per texel: the sampled
//! filter's one bilinear tap per sample reads `4 samples` source texels).
//!
//! * **Summed** ([`super::lobe_sum`]): the lobe, taken as 0 below `2^-24` of its peak (the cap
//!   `R . w > 2^(-24/n)`), weighted by solid angle over every texel of the cube level inside
//!   that cap: exact quadrature of the box-filtered source, no sampling noise. The level is the
//!   finest power of two a side whose texels in the cap are no more than `4 samples` (but none
//!   finer than the source's texel, a quarter of its width), provided its mean texel is no
//!   wider than the lobe's half-maximum angle `acos(2^(-1/n))` (else the quadrature itself
//!   would blur the lobe). Tiles of 8 x 8 texels outside the cap are skipped. Courtyard
//!   1024 x 512 at 512 samples: n = 160 over the 64-texel level (about 1200 texels per output
//!   texel in its cap), n = 8.1 and n = 0 over the 16-texel level. Against the sampled filter
//!   these levels had before (n = 160 and 8.1, 512 and 128 samples): 2.3-3.3x lower mean and
//!   4-5.5x lower max error (`docs/ibl_vs_cmgen.md`), in a fraction of the time.
//! * **Sampled**, for a lobe too sharp for its budget (few samples): `samples` directions from
//!   the lobe itself (pdf = D, so the estimator is a plain average), placed on a Hammersley
//!   set, each reading the source through a mip pyramid at the level whose texel matches the
//!   sample's share of the lobe ("filtered importance sampling", Krivanek & Colbert 2008:
//!   `lod = 0.5 log2(omega_s / omega_p)`, here without their +1 bias). The lobe is the same
//!   around every texel's direction, so its samples (direction in the lobe's frame, mip pair)
//!   are computed once per level and only rotated per texel. The source: **the cube pyramid**
//!   ([`super::cube_pyramid`], GGX's, read trilinearly: two bilinear taps, no trigonometry)
//!   when its texel is no larger than the share of the lobe's peak sample
//!   (`omega_p <= 2 pi / (samples (n + 1))`), the smallest power of two a side that resolves
//!   the sharpest sampled lobe (none finer than the source's texel); else **the equirect
//!   pyramid** (solid-angle weighted, level 0 the source itself, `omega_p` the texel at the
//!   sample's latitude): full resolution, but two `atan2`/`asin` and eight taps per sample.
//!
//! The error against the brute-force convolution of the full-resolution source is measured on
//! probe texels and returned.
//!
//! # Cost
//! Summed: per output texel one cone test per 8 x 8 tile of its level (384 on a 64-texel
//! level) and, on 8 f32 lanes without a branch, one dot product, one `pow_unit` and four
//! multiply-adds per texel of the tiles that reach the cap (up to `4 samples` texels, more
//! where a tile straddles the cap's edge). Sampled: `6 size_k^2 x samples` lobe samples per mip
//! (two bilinear taps each on the cube pyramid, eight and two inverse trigonometric calls on
//! the equirect one). Both plus the lights below. Courtyard 1024 x 512 at base 128, 4 levels,
//! 512 and 128 samples: measured in `docs/ibl_vs_cmgen.md`.
//!
//! # Suns
//!
//! A source far smaller than a sample's share of the lobe is where filtered importance
//! sampling errs most: read through a coarse level it is smeared over that level's texel, and
//! where the lobe's edge grazes it (the hemisphere of the roughest mip) half of that smear
//! falls on the wrong side (sunrise at 512 samples: mips 4-5 off by 7.6-12%, up to 127%); a
//! sum over a coarse level smears it alike. So the dominant lights are taken out first
//! ([`super::lights::extract_lights`]; [`prefilter_specular_extracted`] takes an extraction
//! the irradiance bake shares): the pyramid is built from the residual, and the removed texels
//! are integrated exactly against the lobe (down to `2^-100` of its peak) at every output
//! texel, in runs of 16 culled like the tiles (a few hundred texels at most).

use glam::Vec3;
use rayon::prelude::*;

use super::cube_pyramid::{LobeSample, Pyramid, filter_texel, source_texels};
use super::equirect_pyramid::{EquirectPyramid, filtered_lobe, lobe_samples};
use super::irradiance::{RadianceSamples, pow_unit, progress_bar};
use super::lights::{Extraction, LightOptions, extract_lights, luminance};
use super::lobe_sum::TiledTexels;
use super::sampling::{SplitMix64, hammersley};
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
    /// a level summed directly, the source texels in the lobe's cap).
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

/// A summed level drops the lobe below `2^SUM_CUT_LOG2` of its peak (f32's resolution of it).
const SUM_CUT_LOG2: f32 = -24.0;

/// The lights' texels may be 1e5 x the sky: their lobe is cut only below `2^-100` of its peak.
const LIGHT_CUT_LOG2: f32 = -100.0;

/// Source texels a summed level may read per output texel, per sample of the budget: what the
/// sampled filter's one bilinear tap per sample reads.
const READS_PER_SAMPLE: f64 = 4.0;

/// The cosine below which the Phong lobe of exponent `n` is under `2^log2_fraction` of its
/// peak (0 for the flat hemisphere, `n = 0`).
fn lobe_cut(n: f32, log2_fraction: f32) -> f32 {
    if n > 0.0 {
        (log2_fraction / n).exp2()
    } else {
        0.0
    }
}

/// `(sum w L dw, sum w dw)` of the Phong lobe `w = max(0, r . l)^n` over `texels`, cut below
/// `2^log2_cut` of its peak.
fn phong_sums(texels: &TiledTexels, r: Vec3, n: f32, log2_cut: f32) -> ([f64; 3], f64) {
    if n > 0.0 {
        texels.lobe_sums(r, lobe_cut(n, log2_cut), |c| pow_unit(c, n))
    } else {
        texels.lobe_sums(r, 0.0, |_| 1.0)
    }
}

/// The largest cube face the source supports: the power of two at least a quarter of its
/// width (about an equator texel).
fn source_face_limit(source_width: usize) -> usize {
    (source_width / 4)
        .max(1)
        .next_power_of_two()
        .min(MAX_BASE_SIZE)
}

/// Face size of the cube level the Phong lobe of exponent `n` is summed over on a budget of
/// `samples` samples (module docs), if one is fine enough for it: the finest power of two a
/// side (at most `limit`) whose texels in the lobe's cap are no more than
/// `READS_PER_SAMPLE x samples`, provided its mean texel is no wider than the lobe's
/// half-maximum angle.
fn summed_face(n: f32, samples: u32, limit: usize) -> Option<usize> {
    let cap_share = (1.0 - f64::from(lobe_cut(n, SUM_CUT_LOG2))) / 2.0;
    let widest = (READS_PER_SAMPLE * f64::from(samples) / (6.0 * cap_share)).sqrt();
    if widest < 1.0 {
        return None;
    }
    let m = (1usize << (widest as usize).ilog2()).min(limit);
    let texel = (super::cube_pyramid::base_texel_solid_angle(m)).sqrt();
    let half_max = if n > 0.0 {
        0.5f64.powf(1.0 / f64::from(n)).acos()
    } else {
        std::f64::consts::FRAC_PI_2
    };
    (texel <= half_max).then_some(m)
}

/// Source texels in the cap of a level summed over a face of `m` texels (what the manifest
/// reports as its samples).
fn cap_texels(n: f32, m: usize) -> u32 {
    let cap_share = (1.0 - f64::from(lobe_cut(n, SUM_CUT_LOG2))) / 2.0;
    (cap_share * (6 * m * m) as f64).round() as u32
}

impl PrefilterError {
    /// What both chains (this Phong one and `ggx`'s) accept: at least one level, a base size
    /// in `1..=MAX_BASE_SIZE` and at least one sample.
    pub(crate) fn check(levels: usize, base_size: usize, samples: u32) -> Result<(), Self> {
        if levels == 0 || !(1..=MAX_BASE_SIZE).contains(&base_size) || samples == 0 {
            return Err(PrefilterError::BadOptions {
                levels,
                base_size,
                samples,
            });
        }
        Ok(())
    }
}

fn check(opts: &PrefilterOptions) -> Result<(), PrefilterError> {
    PrefilterError::check(opts.levels, opts.base_size, opts.samples)
}

/// Bakes the mip chain from an equirect environment (see the module docs).
pub fn prefilter_specular(
    env: &EquirectImage,
    opts: &PrefilterOptions,
) -> Result<PrefilteredCube, PrefilterError> {
    check(opts)?;
    let extraction = extract_lights(env, &LightOptions::compact());
    prefilter_with(env, opts, Some(&extraction))
}

/// [`prefilter_specular`] with the lights already taken out of `env` by
/// `extract_lights(env, &LightOptions::compact())` (which the irradiance bake of the same
/// environment takes too: `irradiance::irradiance_cube_extracted`).
pub fn prefilter_specular_extracted(
    env: &EquirectImage,
    extraction: &Extraction,
    opts: &PrefilterOptions,
) -> Result<PrefilteredCube, PrefilterError> {
    prefilter_with(env, opts, Some(extraction))
}

/// How a filtered mip is computed (module docs).
#[derive(Clone, Copy, PartialEq)]
enum Quadrature {
    /// Summed over the cube level of this many texels a side.
    Summed(usize),
    Sampled,
}

/// [`prefilter_specular`]; `lights: None` filters the whole environment, lights included
/// (kept to measure what extraction gains).
fn prefilter_with(
    env: &EquirectImage,
    opts: &PrefilterOptions,
    lights: Option<&Extraction>,
) -> Result<PrefilteredCube, PrefilterError> {
    check(opts)?;
    // The sun filtered through the pyramid is where the sampling errs most (a 1/2^lod-texel
    // source smeared over a coarse texel, the lobe edge grazing it): it is integrated exactly
    // instead, texel by texel, and the pyramid holds the rest.
    let (source, removed) = match lights {
        Some(ex) => (&ex.residual, TiledTexels::removed(env, &ex.residual)),
        None => (env, TiledTexels::removed(env, env)),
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
    let limit = source_face_limit(source.width());
    let plans: Vec<Option<Quadrature>> = exponents
        .iter()
        .map(|&n| {
            n.is_finite()
                .then(|| match summed_face(n, opts.samples, limit) {
                    Some(m) => Quadrature::Summed(m),
                    None => Quadrature::Sampled,
                })
        })
        .collect();
    let sampled_sharpest = exponents
        .iter()
        .zip(&plans)
        .filter(|(_, plan)| **plan == Some(Quadrature::Sampled))
        .map(|(&n, _)| n)
        .reduce(f32::max);
    // The pyramid's base: what the sampled lobes need, and the finest summed level.
    let face = plans
        .iter()
        .filter_map(|plan| match plan {
            Some(Quadrature::Summed(m)) => Some(*m),
            _ => None,
        })
        .chain(
            sampled_sharpest
                .map(|n| source_cube_size(source.width(), opts.base_size, opts.samples, n)),
        )
        .max()
        .map(|f| f.next_power_of_two().min(MAX_BASE_SIZE));
    let cube = face.map(|f| Pyramid::new(&source.to_cube(f)));
    let sharp = |n: f32| match face {
        Some(f) => n.is_finite() && !cube_resolves(n, opts.samples, f),
        None => false,
    };
    // The equirect pyramid only where a sampled lobe is too sharp for the cube.
    let equirect = sampled_sharpest
        .is_some_and(sharp)
        .then(|| EquirectPyramid::new(source));
    let total: usize = sizes.iter().skip(1).map(|s| 6 * s * s).sum();
    let bar = progress_bar(opts.progress, total as u64, "specular prefilter");
    let mut tiled_levels: Vec<(usize, TiledTexels)> = Vec::new();
    let mut levels = Vec::with_capacity(opts.levels);
    for (mip, ((&size, &exponent), plan)) in sizes.iter().zip(&exponents).zip(&plans).enumerate() {
        let roughness = if opts.levels > 1 {
            mip as f32 / (opts.levels - 1) as f32
        } else {
            0.0
        };
        let (Some(plan), Some(cube), Some(face)) = (plan, &cube, face) else {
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
        };
        let norm = (f64::from(exponent) + 1.0) / std::f64::consts::TAU;
        let with_lights = |r: Vec3, mut v: Rgb| {
            if !removed.is_empty() {
                let (exact, _) = phong_sums(&removed, r, exponent, LIGHT_CUT_LOG2);
                for c in 0..3 {
                    v[c] += (exact[c] * norm) as f32;
                }
            }
            bar.inc(1);
            v
        };
        let max_level = cube.levels.len() - 1;
        let (out, samples, summed) = match *plan {
            Quadrature::Summed(m) => {
                let level = (face / m).ilog2() as usize;
                if !tiled_levels.iter().any(|(l, _)| *l == level) {
                    let texels = source_texels(&cube.levels[level]);
                    tiled_levels.push((level, TiledTexels::cube_level(&texels, m)));
                }
                let tiled = &tiled_levels
                    .iter()
                    .find(|(l, _)| *l == level)
                    .expect("built")
                    .1;
                let out = CubeImage::from_fn(size, |r| {
                    let (sum, weight) = phong_sums(tiled, r, exponent, SUM_CUT_LOG2);
                    with_lights(r, sum.map(|s| (s / weight.max(1e-300)) as f32))
                });
                (out, cap_texels(exponent, m), true)
            }
            Quadrature::Sampled => match &equirect {
                Some(pyramid) if sharp(exponent) => {
                    let lobe = lobe_samples(exponent, opts.samples);
                    let out = CubeImage::from_fn(size, |r| {
                        with_lights(r, filtered_lobe(pyramid, r, &lobe))
                    });
                    (out, opts.samples, false)
                }
                _ => {
                    let lobe = cube_lobe(exponent, opts.samples, face, max_level);
                    let out =
                        CubeImage::from_fn(size, |r| with_lights(r, filter_texel(cube, r, &lobe)));
                    (out, opts.samples, false)
                }
            },
        };
        let error = reference
            .as_ref()
            .map(|refs| measure_error(&out, refs, exponent, opts.error_probes, mip as u64));
        levels.push(PrefilterLevel {
            mip,
            size,
            roughness,
            exponent,
            samples,
            summed,
            error,
            cube: out,
        });
    }
    bar.finish_and_clear();
    Ok(PrefilteredCube { levels })
}

/// Face size of the cube the lobes are sampled from (module docs): the smallest power of two
/// whose texel resolves the sharpest sampled lobe (exponent `sharpest`, `samples` samples), but
/// no finer than the source's own texel, and at least the chain's base size.
fn source_cube_size(source_width: usize, base_size: usize, samples: u32, sharpest: f32) -> usize {
    let share = std::f64::consts::TAU / (f64::from(samples) * f64::from(sharpest.max(0.0) + 1.0));
    let need = (4.0 * std::f64::consts::PI / (6.0 * share)).sqrt().ceil() as usize;
    need.max(1)
        .next_power_of_two()
        .min(source_face_limit(source_width))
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
