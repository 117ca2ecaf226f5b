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

/// cmgen's `--ibl-irradiance` cube (`i_{face}`) read along our world direction `d`, as `E`:
/// its texels hold `E / pi` (measured on the installed 1.9.25: a sky of radiance 1, stored as
/// 1.0039 in RGBE, bakes to 1.004 on every face; a sky of `2 + x` to `2 + (2/3) n.x`, +X of
/// ours on its +Z face as in [`cmgen_lookup`]), in [`cmgen_lookup`]'s axes.
pub fn cmgen_irradiance_lookup(cube: &CubeImage, d: Vec3) -> [f32; 3] {
    cmgen_lookup(cube, d).map(|v| v * std::f32::consts::PI)
}

/// The nine coefficients of cmgen's `--sh=3 --sh-irradiance` output (`--sh-output=FILE.txt`
/// or its stdout): one `(r, g, b); // Llm, irradiance` line each, in the order L00, L1-1, L10,
/// L11, L2-2 .. L22.
pub fn parse_cmgen_sh(text: &str) -> Result<[[f64; 3]; 9], String> {
    let mut out = Vec::new();
    for (i, line) in text
        .lines()
        .enumerate()
        .filter(|(_, l)| !l.trim().is_empty())
    {
        let inner = line
            .split_once('(')
            .and_then(|(_, r)| r.split_once(')'))
            .map(|(inner, _)| inner)
            .ok_or_else(|| format!("line {}: expected `(r, g, b)`", i + 1))?;
        let v: Vec<f64> = inner
            .split(',')
            .map(|t| t.trim().parse::<f64>())
            .collect::<Result<_, _>>()
            .map_err(|e| format!("line {}: {e}", i + 1))?;
        out.push(<[f64; 3]>::try_from(v).map_err(|_| format!("line {}: three numbers", i + 1))?);
    }
    let n = out.len();
    <[[f64; 3]; 9]>::try_from(out).map_err(|_| format!("{n} coefficients, expected 9 (--sh=3)"))
}

/// The irradiance `E` (not `E / pi`) of cmgen's `--sh=3 --sh-irradiance` coefficients at our
/// world direction `d`. cmgen 1.9 (`CubemapSH::computeSH(cm, 3, true)`) projects the radiance
/// of its (mirrored) cube onto the orthonormal real SH with the Condon-Shortley phase
/// (`CubemapSH::TSH`: `Y1-1 = -sqrt(3) y / (2 sqrt(pi))`, ...) and multiplies band `l` by the
/// clamped cosine's `A_l = pi, 2 pi / 3, pi / 4`: the coefficients of `E`, evaluated with the
/// same basis at cmgen's direction `s = (-d.z, d.y, d.x)` ([`cmgen_lookup`]'s axes). Measured
/// on the installed 1.9.25: a sky of radiance 1 prints `L00 = 11.18 = pi sqrt(4 pi) x 1.0039`
/// (the RGBE file's 1.0039), not `E / pi`'s 3.54 (later Filament scales by `1 / pi` there).
pub fn cmgen_sh_irradiance(coeffs: &[[f64; 3]; 9], d: DVec3) -> [f64; 3] {
    let s = DVec3::new(-d.z, d.y, d.x);
    let k = 1.0 / (2.0 * std::f64::consts::PI.sqrt());
    let (r3, r5, r15) = (3f64.sqrt(), 5f64.sqrt(), 15f64.sqrt());
    let basis = [
        k,
        -r3 * s.y * k,
        r3 * s.z * k,
        -r3 * s.x * k,
        r15 * s.y * s.x * k,
        -r15 * s.y * s.z * k,
        r5 * (3.0 * s.z * s.z - 1.0) * k / 2.0,
        -r15 * s.z * s.x * k,
        r15 * (s.x * s.x - s.y * s.y) * k / 2.0,
    ];
    let mut e = [0.0f64; 3];
    for (c, b) in coeffs.iter().zip(basis) {
        for (e, c) in e.iter_mut().zip(c) {
            *e += c * b;
        }
    }
    e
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
    fn cmgen_sh_reads_as_the_irradiance_of_known_skies() {
        // What cmgen 1.9.25 printed (`-q --sh=3 --sh-irradiance --sh-window=no`) for two
        // 256x128 RGBE skies in our equirect convention: radiance 1 (stored as 1.0039), and
        // (2 + x, 2 + y, 2 + z) per channel, whose irradiance is pi (2 + (2/3) n.axis).
        const CONSTANT: &str = "\
(11.180038452148438, 11.180038452148438, 11.180038452148438); // L00, irradiance
(-0.000000022830323, -0.000000022830323, -0.000000022830323); // L1-1, irradiance
( 0.000000000000000,  0.000000000000000,  0.000000000000000); // L10, irradiance
(-0.000000249488068, -0.000000249488068, -0.000000249488068); // L11, irradiance
( 0.000000000000000,  0.000000000000000,  0.000000000000000); // L2-2, irradiance
(-0.000000099549361, -0.000000099549361, -0.000000099549361); // L2-1, irradiance
( 0.000005079003586,  0.000005079003586,  0.000005079003586); // L20, irradiance
(-0.000000000930266, -0.000000000930266, -0.000000000930266); // L21, irradiance
(-0.000003216898676, -0.000003216898676, -0.000003216898676); // L22, irradiance
";
        const LINEAR: &str = "\
(22.308412551879883, 22.400882720947266, 22.262590408325195); // L00, irradiance
( 0.009860623627901, -4.254786491394043, -0.000303889653878); // L1-1, irradiance
( 4.286489009857178,  0.001807892462239, -0.064216777682304); // L10, irradiance
( 0.064481124281883,  0.000228418968618,  4.304526805877686); // L11, irradiance
( 0.000225374125876, -0.000819199020043,  0.014129452407360); // L2-2, irradiance
( 0.014093647710979,  0.000213312450796, -0.000166235928191); // L2-1, irradiance
(-0.002565310103819,  0.005610645283014,  0.001536693889648); // L20, irradiance
( 0.000038102887629, -0.000056193395721, -0.008493609726429); // L21, irradiance
( 0.004364281427115,  0.009745229966938,  0.002772966166958); // L22, irradiance
";
        let pi = std::f64::consts::PI;
        let constant = parse_cmgen_sh(CONSTANT).unwrap();
        let linear = parse_cmgen_sh(LINEAR).unwrap();
        for d in fibonacci_directions(50) {
            // E / pi, or a pi too many, would be off by 68% / 214%.
            let e = cmgen_sh_irradiance(&constant, d);
            assert!((e[0] / (pi * 1.0039) - 1.0).abs() < 2e-3, "{d}: {e:?}");
            // Each channel's gradient along its own world axis (a swapped or mirrored axis
            // reads 2 - (2/3) n.axis or another axis: off by up to 50%).
            let e = cmgen_sh_irradiance(&linear, d);
            for (c, axis) in [d.x, d.y, d.z].into_iter().enumerate() {
                let want = pi * (2.0 + 2.0 / 3.0 * axis);
                assert!((e[c] / want - 1.0).abs() < 0.02, "{d} channel {c}: {e:?}");
            }
        }
        assert!(parse_cmgen_sh("(1, 2, 3); // L00").is_err());
    }

    #[test]
    fn fibonacci_directions_are_unit_and_balanced() {
        let d = fibonacci_directions(500);
        assert!(d.iter().all(|v| (v.length() - 1.0).abs() < 1e-9));
        let mean: DVec3 = d.iter().copied().sum::<DVec3>() / 500.0;
        assert!(mean.length() < 0.01);
    }
}
