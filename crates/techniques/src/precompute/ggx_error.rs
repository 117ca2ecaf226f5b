//! The brute-force GGX reference of a prefiltered chain and its error measure, shared by the
//! tests and the side-by-side comparison with Filament's cmgen
//! (`crates/cli/scripts/ggx_vs_cmgen.sh`).
//!
//! Reference: for direction `R` (= N = V), in f64 over every texel of the full-resolution
//! equirect source (radiance constant per texel, its exact solid angle `dw`),
//! `LD(R) = sum L D(h) max(N.l, 0) dw / sum D(h) max(N.l, 0) dw`, `h = normalize(l + R)`,
//! `D` GGX at `alpha = r^2` (the definition the bake estimates; [`super::ggx`]).
//! Error: relative error of luminance at deterministic probe directions (a spherical
//! Fibonacci set), each bake read with the seamless bilinear lookup of its cube.

use glam::{DVec3, Vec3};
use rayon::prelude::*;

use super::ggx::distribution_f64;
use super::lights::luminance;
use shadeloom_assets::env::{CubeImage, EquirectImage};

/// The source as texel directions, radiance and solid angles.
pub struct GgxReference {
    texels: Vec<(DVec3, [f64; 3], f64)>,
}

impl GgxReference {
    pub fn from_equirect(env: &EquirectImage) -> Self {
        let (w, h) = (env.width(), env.height());
        let texels = (0..w * h)
            .map(|i| {
                let (x, y) = (i % w, i / w);
                let d = env.texel_dir(x, y).as_dvec3().normalize();
                let c = env.texel(x, y).map(f64::from);
                (d, c, env.texel_solid_angle(y))
            })
            .collect();
        GgxReference { texels }
    }

    /// `LD(r)` at perceptual roughness `roughness` (> 0).
    pub fn ld(&self, r: DVec3, roughness: f64) -> [f64; 3] {
        let alpha = roughness * roughness;
        let a2 = (alpha * alpha).max(1e-12);
        let (mut acc, mut wsum) = ([0.0f64; 3], 0.0f64);
        for (l, c, dw) in &self.texels {
            let nol = r.dot(*l);
            if nol <= 0.0 {
                continue;
            }
            let h = (*l + r).normalize();
            let w = distribution_f64(r.dot(h), a2) * nol * dw;
            for (a, c) in acc.iter_mut().zip(c) {
                *a += w * c;
            }
            wsum += w;
        }
        acc.map(|a| a / wsum.max(1e-300))
    }
}

/// `n` directions spread evenly over the sphere (a Fibonacci lattice).
pub fn fibonacci_directions(n: usize) -> Vec<DVec3> {
    super::sampling::fibonacci_sphere(n)
}

/// Mean and max relative luminance error over the probes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ChainError {
    pub probes: usize,
    pub mean_rel: f64,
    pub max_rel: f64,
}

/// The references at `probes` for `roughness`, computed once and shared by every bake.
pub fn reference_values(
    reference: &GgxReference,
    probes: &[DVec3],
    roughness: f64,
) -> Vec<[f64; 3]> {
    probes
        .par_iter()
        .map(|&d| reference.ld(d, roughness))
        .collect()
}

/// The error of `lookup` (a bake read along our world direction) against `truth`.
pub fn chain_error(
    probes: &[DVec3],
    truth: &[[f64; 3]],
    lookup: impl Fn(Vec3) -> [f32; 3] + Sync,
) -> ChainError {
    let errs: Vec<f64> = probes
        .par_iter()
        .zip(truth)
        .map(|(&d, t)| {
            let got = lookup(d.as_vec3()).map(f64::from);
            let want = luminance(*t);
            (luminance(got) - want).abs() / want.max(1e-30)
        })
        .collect();
    ChainError {
        probes: probes.len(),
        mean_rel: errs.iter().sum::<f64>() / errs.len().max(1) as f64,
        max_rel: errs.iter().copied().fold(0.0, f64::max),
    }
}

/// A cmgen cube read along our world direction `d`. cmgen maps the equirect with
/// `u = 0.5 + atan2(x, z) / (2 pi)` and then mirrors x (its default); its face layout is ours,
/// so its texel at face direction `s` holds our direction `(s.z, s.y, -s.x)`: read it at
/// `s = (-d.z, d.y, d.x)`.
pub fn cmgen_lookup(cube: &CubeImage, d: Vec3) -> [f32; 3] {
    cube.sample_bilinear(Vec3::new(-d.z, d.y, d.x))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::precompute::bundled::hdri;
    use crate::precompute::ggx::{GgxOptions, prefilter_ggx};

    #[test]
    fn ggx_chain_matches_the_brute_force_reference() {
        // courtyard 256x128, base 64, 5 levels, 256 samples. Measured (mean / max): bias 0
        // 3.33/21.8%, 2.16/11.5%, 2.63/21.7% for mips 1-3; Filament's bias 1 blurs the source
        // too much here: 10.2/54.8%, 6.6/36.4%, 6.8/44.5%. Mip 4 (r = 1) is summed over the
        // 8 px pyramid level: 3.19/28.8% (sampled, it was 4.81/35.4%, biased 9.6/64.9%).
        let env = hdri("courtyard");
        let reference = GgxReference::from_equirect(&env);
        let probes = fibonacci_directions(96);
        let bake = |lod_bias: f32| {
            let opts = GgxOptions {
                base_size: 64,
                levels: 5,
                samples: 256,
                lod_bias,
                ..GgxOptions::default()
            };
            prefilter_ggx(&env, &opts).unwrap()
        };
        let (ours, biased) = (bake(0.0), bake(1.0));
        for (level, other) in ours.levels[1..].iter().zip(&biased.levels[1..]) {
            let truth = reference_values(&reference, &probes, f64::from(level.roughness));
            let e = chain_error(&probes, &truth, |d| level.cube.sample_bilinear(d));
            let b = chain_error(&probes, &truth, |d| other.cube.sample_bilinear(d));
            println!(
                "courtyard_256x128 GGX mip {} r={:.2}: mean {:.2}% max {:.2}% (bias 1: {:.2}% / {:.2}%)",
                level.mip,
                level.roughness,
                100.0 * e.mean_rel,
                100.0 * e.max_rel,
                100.0 * b.mean_rel,
                100.0 * b.max_rel
            );
            assert!(
                e.mean_rel < 0.05 && e.max_rel < 0.4,
                "mip {}: {e:?}",
                level.mip
            );
            // Levels summed directly (the widest lobes) do not sample, so the bias is moot.
            if level.summed {
                assert_eq!(e, b, "mip {}", level.mip);
            } else {
                assert!(b.mean_rel > e.mean_rel, "mip {}: {b:?} vs {e:?}", level.mip);
            }
        }
    }

    #[test]
    fn fibonacci_directions_are_unit_and_balanced() {
        let d = fibonacci_directions(500);
        assert!(d.iter().all(|v| (v.length() - 1.0).abs() < 1e-9));
        let mean: DVec3 = d.iter().copied().sum::<DVec3>() / 500.0;
        assert!(mean.length() < 0.01);
    }
}
