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
//! plain average), placed on a Hammersley set, and reads the source through a solid-angle
//! weighted mip pyramid at the level whose texel matches the sample's share of the lobe
//! ("filtered importance sampling", Krivanek & Colbert 2008: `lod = 0.5 log2(omega_s / omega_p)`,
//! here without their +1 bias). This trades a little extra blur for far less noise. The error against the brute-force
//! convolution of the full-resolution source is measured on probe texels and returned.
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
    /// Lobe samples per texel (0 for the mirror level, which is resampled, not integrated).
    pub samples: u32,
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
struct LobeSample {
    local: Vec3,
    /// `0.5 * log2(omega_s)` with `omega_s = 1 / (N pdf)`, the sample's share of the lobe.
    half_log2_omega: f32,
}

fn lobe_samples(exponent: f32, samples: u32) -> Vec<LobeSample> {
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
            LobeSample {
                local: Vec3::new(sin_t * cp, sin_t * sp, cos_t),
                half_log2_omega: 0.5 * omega_s.log2(),
            }
        })
        .collect()
}

/// Importance-sampled Phong-lobe integral at direction `r`.
fn filtered_lobe(pyramid: &EquirectPyramid, r: Vec3, lobe: &[LobeSample]) -> Rgb {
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
    let (pyramid, lights) = if take_out_lights {
        let ex = extract_lights(env, &LightOptions::compact());
        let lights = RadianceSamples::from_difference(env, &ex.residual);
        (EquirectPyramid::new(ex.residual), lights)
    } else {
        (
            EquirectPyramid::new(env.clone()),
            RadianceSamples::from_difference(env, env),
        )
    };
    let reference = (opts.error_probes > 0).then(|| RadianceSamples::from_equirect(env));
    let sizes: Vec<usize> = (0..opts.levels)
        .map(|k| (opts.base_size >> k.min(63)).max(1))
        .collect();
    let total: usize = sizes.iter().skip(1).map(|s| 6 * s * s).sum();
    let bar = progress_bar(opts.progress, total as u64, "specular prefilter");
    let mut levels = Vec::with_capacity(opts.levels);
    for (mip, &size) in sizes.iter().enumerate() {
        let roughness = if opts.levels > 1 {
            mip as f32 / (opts.levels - 1) as f32
        } else {
            0.0
        };
        let exponent = roughness_to_phong_exponent(roughness);
        if mip == 0 || exponent.is_infinite() {
            levels.push(PrefilterLevel {
                mip,
                size,
                roughness,
                exponent: f32::INFINITY,
                samples: 0,
                error: None,
                cube: env.to_cube(size),
            });
            continue;
        }
        let lobe = lobe_samples(exponent, opts.samples);
        let cube = CubeImage::from_fn(size, |r| {
            let mut v = filtered_lobe(&pyramid, r, &lobe);
            if !lights.is_empty() {
                let exact = lights.phong_lobe(r, exponent);
                for c in 0..3 {
                    v[c] += exact[c] as f32;
                }
            }
            bar.inc(1);
            v
        });
        let error = reference
            .as_ref()
            .map(|refs| measure_error(&cube, refs, exponent, opts.error_probes, mip as u64));
        levels.push(PrefilterLevel {
            mip,
            size,
            roughness,
            exponent,
            samples: opts.samples,
            error,
            cube,
        });
    }
    bar.finish_and_clear();
    Ok(PrefilteredCube { levels })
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
mod tests {
    use super::*;
    use crate::precompute::bundled::hdri;

    #[test]
    fn roughness_mapping_round_trips_and_hits_the_documented_values() {
        assert!(roughness_to_phong_exponent(0.0).is_infinite());
        assert_eq!(roughness_to_phong_exponent(1.0), 0.0);
        assert!((roughness_to_phong_exponent(0.4) - 76.125).abs() < 0.01);
        for r in [0.05f32, 0.2, 0.5, 0.9, 1.0] {
            let back = phong_exponent_to_roughness(roughness_to_phong_exponent(r));
            assert!((back - r).abs() < 1e-4, "{r} -> {back}");
        }
        // Exponents from the lecture: 50 and 100.
        assert!((phong_exponent_to_roughness(50.0) - 0.44285).abs() < 1e-3);
        assert!((phong_exponent_to_roughness(100.0) - 0.37420).abs() < 1e-3);
        assert_eq!(phong_exponent_to_roughness(-1.0), 1.0);
        assert_eq!(phong_exponent_to_roughness(f32::INFINITY), 0.0);
    }

    #[test]
    fn constant_environment_stays_constant_at_every_level() {
        let env = EquirectImage::from_fn(64, 32, |_| [2.0, 1.0, 0.5]);
        let opts = PrefilterOptions {
            base_size: 16,
            levels: 4,
            samples: 32,
            error_probes: 0,
            progress: false,
        };
        let pre = prefilter_specular(&env, &opts).expect("bake");
        assert_eq!(pre.levels.len(), 4);
        assert_eq!(
            pre.levels.iter().map(|l| l.size).collect::<Vec<_>>(),
            vec![16, 8, 4, 2]
        );
        for level in &pre.levels {
            crate::precompute::bundled::assert_constant(&level.cube, [2.0, 1.0, 0.5]);
        }
        assert!(prefilter_specular(&env, &PrefilterOptions { samples: 0, ..opts }).is_err());
    }

    #[test]
    fn suns_are_integrated_exactly_in_the_rough_mips() {
        // The case: sunrise (sun ~8300 x the median), 128-texel mip 0, 6 levels, 512
        // samples; every texel of mips 3-5 against the brute-force lobe of the same image.
        let env = hdri("sunrise");
        let opts = PrefilterOptions {
            base_size: 128,
            levels: 6,
            samples: 512,
            error_probes: 0,
            progress: false,
        };
        let reference = RadianceSamples::from_equirect(&env);
        let errors = |pre: &PrefilteredCube, mip: usize| {
            let level = &pre.levels[mip];
            let size = level.cube.size();
            let errs: Vec<f64> = CubeFace::ALL
                .par_iter()
                .flat_map_iter(|&face| {
                    let reference = &reference;
                    (0..size * size).map(move |i| {
                        let (x, y) = (i % size, i / size);
                        let r = level.cube.texel_dir(face, x, y);
                        let truth = luminance(reference.phong_lobe(r, level.exponent));
                        let got = luminance(level.cube.texel(face, x, y).map(f64::from));
                        (got - truth).abs() / truth.max(1e-30)
                    })
                })
                .collect();
            let mean = errs.iter().sum::<f64>() / errs.len() as f64;
            (mean, errs.iter().copied().fold(0.0, f64::max))
        };
        let plain = prefilter_with(&env, &opts, false).expect("bake");
        let lit = prefilter_specular(&env, &opts).expect("bake");
        // (mean, max) limits with the sun integrated exactly: measured, rounded up.
        let limits = [(3, 0.0075, 0.05), (4, 0.0075, 0.06), (5, 0.005, 0.05)];
        for (mip, mean, max) in limits {
            let (pm, px) = errors(&plain, mip);
            let (lm, lx) = errors(&lit, mip);
            println!(
                "sunrise mip {mip} (n = {:.1}): filtered IS mean {:.2}% max {:.2}%; sun exact mean {:.2}% max {:.2}%",
                lit.levels[mip].exponent,
                100.0 * pm,
                100.0 * px,
                100.0 * lm,
                100.0 * lx
            );
            assert!(lm <= mean && lx <= max, "mip {mip}: {lm} {lx}");
            // The plain sampling is what the issue measured; it fails these limits.
            assert!(pm > mean || px > max, "mip {mip}: {pm} {px}");
        }
    }

    #[test]
    fn importance_sampled_levels_match_brute_force_on_real_hdris() {
        // name, then (mean, max) limits for mips 1..=4 (n = 510, 30, 4.3, 0): the measured
        // values printed below rounded up to the next 0.5 / 1 percentage point. Mip 1's lobe
        // is only ~2 source texels wide at 256x128, so its reference is itself coarse.
        let cases: [(&str, [(f64, f64); 4]); 2] = [
            (
                "courtyard",
                [(0.015, 0.11), (0.02, 0.12), (0.03, 0.20), (0.01, 0.02)],
            ),
            (
                "city",
                [(0.005, 0.02), (0.01, 0.06), (0.025, 0.17), (0.055, 0.20)],
            ),
        ];
        for (name, limits) in cases {
            let env = hdri(name);
            let opts = PrefilterOptions {
                base_size: 32,
                levels: 5,
                samples: 512,
                error_probes: 24,
                progress: false,
            };
            let pre = prefilter_specular(&env, &opts).expect("bake");
            assert!(pre.levels[0].error.is_none() && pre.levels[0].samples == 0);
            for (level, (mean, max)) in pre.levels[1..].iter().zip(limits) {
                let e = level.error.expect("probes requested");
                println!(
                    "{name}_256x128 mip {} r={:.2} n={:.1}: mean {:.2}% max {:.2}% ({} samples, {} probes)",
                    level.mip,
                    level.roughness,
                    level.exponent,
                    100.0 * e.mean_rel,
                    100.0 * e.max_rel,
                    level.samples,
                    e.probes
                );
                assert_eq!((e.probes, level.samples), (24, 512));
                assert!(
                    e.mean_rel <= mean && e.max_rel <= max,
                    "{name} mip {}: {e:?}",
                    level.mip
                );
            }
        }
    }
}
