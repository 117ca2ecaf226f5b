//! Diffuse irradiance: the brute-force cosine convolution (the reference) and small irradiance
//! cube maps, either brute force or evaluated from SH.
//!
//! `E(n) = integral over the sphere of L(w) max(0, n . w) dw`, so a constant radiance 1 gives
//! `E = pi`. (Divide by pi for the Lambertian outgoing radiance per unit albedo.)

use glam::{DVec3, Vec3};
use indicatif::{ProgressBar, ProgressStyle};

use super::lights::{Extraction, LightOptions, extract_lights};
use super::lobe_sum::scale_for;
use super::sh::ShCoefficients;
use rayon::prelude::*;
use shadeloom_assets::env::{
    CubeFace, CubeImage, EquirectImage, cube_dir_to_face_uv, cube_face_uv_to_dir,
};

/// The environment as a flat list of texel directions and radiance x solid angle, laid out
/// struct-of-arrays in f32 so the convolution loop vectorises.
#[derive(Clone, Debug)]
pub struct RadianceSamples {
    x: Vec<f32>,
    y: Vec<f32>,
    z: Vec<f32>,
    r: Vec<f32>,
    g: Vec<f32>,
    b: Vec<f32>,
    /// The stored radiance x solid angle is divided by this power of two: 1, unless the
    /// environment's whole power would overflow the f32 partial sums (a finite sky of 3e38
    /// sums to 9.4e38), in which case it brings that power to at most 1 (exact: a power of
    /// two) and [`Self::weighted_sum`] multiplies it back in f64.
    scale: f64,
}

/// The largest channel magnitude of `texels`.
fn peak(texels: &[[f32; 3]]) -> f32 {
    texels
        .iter()
        .flatten()
        .fold(0.0f32, |m, &v| if v.abs() > m { v.abs() } else { m })
}

impl RadianceSamples {
    /// One sample per texel at its centre, weighted by its exact solid angle.
    pub fn from_equirect(env: &EquirectImage) -> Self {
        let mut s = Self::with_capacity(env.width() * env.height(), peak(env.texels()));
        for y in 0..env.height() {
            let omega = env.texel_solid_angle(y) as f32;
            for x in 0..env.width() {
                s.push(env.texel_dir(x, y), env.texel(x, y), omega);
            }
        }
        s
    }

    pub fn from_cube(env: &CubeImage) -> Self {
        let n = env.size();
        let faces = env.faces();
        let top = faces.iter().map(|f| peak(f)).fold(0.0, f32::max);
        let mut s = Self::with_capacity(6 * n * n, top);
        for face in CubeFace::ALL {
            for y in 0..n {
                for x in 0..n {
                    let omega = env.texel_solid_angle(x, y) as f32;
                    s.push(env.texel_dir(face, x, y), env.texel(face, x, y), omega);
                }
            }
        }
        s
    }

    /// The texels where `env` and `residual` (same size) differ, weighted by
    /// `(env - residual) x solid angle`: what light extraction took out, to be
    /// integrated exactly next to a filtered residual.
    pub fn from_difference(env: &EquirectImage, residual: &EquirectImage) -> Self {
        // A difference of two values up to `top` is at most 2 top.
        let top = peak(env.texels()).max(peak(residual.texels())) * 2.0;
        let mut s = Self::with_capacity(0, top);
        if (env.width(), env.height()) != (residual.width(), residual.height()) {
            return s;
        }
        for y in 0..env.height() {
            let omega = env.texel_solid_angle(y) as f32;
            for x in 0..env.width() {
                let (a, b) = (env.texel(x, y), residual.texel(x, y));
                if a != b {
                    s.push(env.texel_dir(x, y), [0, 1, 2].map(|c| a[c] - b[c]), omega);
                }
            }
        }
        s
    }

    fn with_capacity(n: usize, peak: f32) -> Self {
        Self {
            scale: scale_for(peak),
            x: Vec::with_capacity(n),
            y: Vec::with_capacity(n),
            z: Vec::with_capacity(n),
            r: Vec::with_capacity(n),
            g: Vec::with_capacity(n),
            b: Vec::with_capacity(n),
        }
    }

    fn push(&mut self, d: Vec3, c: [f32; 3], omega: f32) {
        self.x.push(d.x);
        self.y.push(d.y);
        self.z.push(d.z);
        let c = if self.scale == 1.0 {
            c.map(|v| v * omega)
        } else {
            let k = f64::from(omega) / self.scale;
            c.map(|v| (f64::from(v) * k) as f32)
        };
        self.r.push(c[0]);
        self.g.push(c[1]);
        self.b.push(c[2]);
    }

    pub fn len(&self) -> usize {
        self.x.len()
    }

    pub fn is_empty(&self) -> bool {
        self.x.is_empty()
    }

    /// Sum of `f(n . w) * L(w) * omega(w)` over all texels: 8 independent f32 lanes per channel
    /// (so the loop vectorises; a single f32 accumulator would serialise on the add), lanes
    /// and blocks of 512 texels summed in f64 (keeps ~1e-7 relative accuracy over millions of
    /// texels).
    fn weighted_sum(&self, n: Vec3, f: impl Fn(f32) -> f32) -> [f64; 3] {
        const LANES: usize = 8;
        const BLOCK: usize = 512;
        let mut total = [0.0f64; 3];
        let len = self.len();
        let mut start = 0;
        while start < len {
            let end = (start + BLOCK).min(len);
            let xs = &self.x[start..end];
            let ys = &self.y[start..end];
            let zs = &self.z[start..end];
            let rs = &self.r[start..end];
            let gs = &self.g[start..end];
            let bs = &self.b[start..end];
            let mut acc = [[0.0f32; LANES]; 3];
            let lanes = xs
                .chunks_exact(LANES)
                .zip(ys.chunks_exact(LANES))
                .zip(zs.chunks_exact(LANES))
                .zip(rs.chunks_exact(LANES))
                .zip(gs.chunks_exact(LANES))
                .zip(bs.chunks_exact(LANES));
            for (((((x, y), z), r), g), b) in lanes {
                for k in 0..LANES {
                    let w = f(n.x * x[k] + n.y * y[k] + n.z * z[k]);
                    acc[0][k] += w * r[k];
                    acc[1][k] += w * g[k];
                    acc[2][k] += w * b[k];
                }
            }
            let tail = xs.len() - xs.len() % LANES;
            for i in tail..xs.len() {
                let w = f(n.x * xs[i] + n.y * ys[i] + n.z * zs[i]);
                acc[0][0] += w * rs[i];
                acc[1][0] += w * gs[i];
                acc[2][0] += w * bs[i];
            }
            for (t, a) in total.iter_mut().zip(&acc) {
                *t += a.iter().map(|&v| v as f64).sum::<f64>();
            }
            start = end;
        }
        total.map(|t| t * self.scale)
    }

    /// The vector irradiance `V = sum w L(w) omega(w)` per channel: `E(n) - E(-n) = n . V`
    /// (as `max(0, c) - max(0, -c) = c`).
    fn vector_irradiance(&self) -> [DVec3; 3] {
        let mut v = [DVec3::ZERO; 3];
        for i in 0..self.len() {
            let d = DVec3::new(self.x[i].into(), self.y[i].into(), self.z[i].into());
            v[0] += d * f64::from(self.r[i]);
            v[1] += d * f64::from(self.g[i]);
            v[2] += d * f64::from(self.b[i]);
        }
        v.map(|c| c * self.scale)
    }

    /// Brute-force irradiance at unit normal `n` (the reference every SH result is judged by).
    pub fn irradiance(&self, n: Vec3) -> [f64; 3] {
        self.weighted_sum(n.normalize_or(Vec3::Y), |c| c.max(0.0))
    }

    /// Brute-force Phong-lobe prefilter at reflection direction `r`:
    /// `integral L(w) (e + 1) / (2 pi) max(0, r . w)^e dw` (the lobe integrates to 1).
    /// Directions where `(r . w)^e < 2^-100` (8e-31 of the peak) count as 0, and `(r . w)^e`
    /// is [`pow_unit`] (a few f32 ulp; `powf` was a library call per texel, and a slow one
    /// where it underflowed: 2/3 of the lights' cost in the Phong bake).
    pub fn phong_lobe(&self, r: Vec3, exponent: f32) -> [f64; 3] {
        let norm = (exponent as f64 + 1.0) / (2.0 * std::f64::consts::PI);
        let r = r.normalize_or(Vec3::Y);
        let s = if exponent > 0.0 {
            let cut = (-100.0 / exponent).exp2();
            self.weighted_sum(r, |c| if c > cut { pow_unit(c, exponent) } else { 0.0 })
        } else {
            self.weighted_sum(r, |c| if c > 0.0 { 1.0 } else { 0.0 })
        };
        s.map(|v| v * norm)
    }
}

/// `c^e` for `c` in [2^-126, 1] and `e >= 0` with `c^e >= 2^-126`, as `exp2(e log2 c)` by series
/// (log2: `2 atanh(s) / ln 2`, `s = (m - 1) / (m + 1)` over the mantissa `m` in
/// [sqrt(1/2), sqrt(2)), to `s^9`, |s| <= 0.172, truncation 3e-10; exp2 of the fraction in
/// [-1/2, 1/2] by Taylor to degree 7, truncation 5e-9): within a few f32 ulp of `powf` plus
/// `e` times the rounding of `log2 c` (4e-6 relative at `c^e = 2^-100`). No branch, no library
/// call and no float-to-int conversion (Rust's saturating `as` compiles to compares and
/// conditional moves, which kept the loops calling it scalar), so those loops vectorise.
/// Inputs outside the range are clamped.
#[inline(always)]
pub(crate) fn pow_unit(c: f32, e: f32) -> f32 {
    let bits = c.clamp(f32::MIN_POSITIVE, 1.0).to_bits();
    let m = f32::from_bits((bits & 0x007f_ffff) | 0x3f80_0000);
    let high = m > std::f32::consts::SQRT_2;
    let m = if high { 0.5 * m } else { m };
    let k = ((bits >> 23) as i32 - 127) as f32 + if high { 1.0 } else { 0.0 };
    let s = (m - 1.0) / (m + 1.0);
    // Both series in Estrin's form (pairs, then powers): half the dependent steps of
    // Horner's, which kept the summed Phong levels waiting on latency.
    let s2 = s * s;
    let s4 = s2 * s2;
    let series =
        (1.0 + s2 * (1.0 / 3.0)) + s4 * ((1.0 / 5.0 + s2 * (1.0 / 7.0)) + s4 * (1.0 / 9.0));
    let log2 = k + 2.0 * std::f32::consts::LOG2_E * s * series;
    let x = (e * log2).clamp(-126.0, 0.0);
    // Adding 1.5 x 2^23 rounds x to the nearest integer (the sum's ulp is 1 there), whose
    // two's complement is then the difference of the sum's bits and 1.5 x 2^23's.
    const ROUND: f32 = 12_582_912.0;
    let shifted = x + ROUND;
    let i = shifted.to_bits().wrapping_sub(ROUND.to_bits());
    let t = (x - (shifted - ROUND)) * std::f32::consts::LN_2;
    let (t2, t4) = (t * t, t * t * t * t);
    let p = (1.0 + t)
        + t2 * (0.5 + t * (1.0 / 6.0))
        + t4 * ((1.0 / 24.0 + t * (1.0 / 120.0)) + t2 * (1.0 / 720.0 + t * (1.0 / 5040.0)));
    p * f32::from_bits(i.wrapping_add(127) << 23)
}

/// The residual [`irradiance_cube`] convolves is never halved below this width (2.8 degree
/// texels): the error is set by the residual's texel, not the cube's (at 64 wide, 5.6 degrees,
/// courtyard's 16-texel cube measured 1.3% max, over the test's 1%, which it meets at 128).
const MIN_RESIDUAL_WIDTH: usize = 128;

/// Irradiance cube of `size x size` faces by brute-force convolution of every texel of `env`
/// (cost: 6 size^2 x texels of env). Parallel; shows a progress bar when `progress` is set.
pub fn irradiance_cube_brute_force(env: &EquirectImage, size: usize, progress: bool) -> CubeImage {
    let samples = RadianceSamples::from_equirect(env);
    let size = size.max(1);
    let bar = progress_bar(
        progress,
        (6 * size * size) as u64,
        "irradiance (brute force)",
    );
    let cube = CubeImage::from_fn(size, |n| {
        let e = samples.irradiance(n);
        bar.inc(1);
        e.map(|v| v as f32)
    });
    bar.finish_and_clear();
    cube
}

/// Irradiance cube for bakes, with ~64x fewer multiply-adds than
/// [`irradiance_cube_brute_force`] on a 1024x512 source at 32 texels: the dominant lights are
/// taken out at full resolution and integrated exactly (a few hundred texels), and the
/// residual is halved (solid-angle weighted, so its integral is kept) while it is wider than
/// 4 x size and [`MIN_RESIDUAL_WIDTH`] (its texels then about a cube texel's angle, 2.8
/// degrees at 32). Irradiance is a cosine convolution, its band `l` falls off like `l^-5/2`:
/// a residual texel's error is second order in its size against a kernel 180 degrees wide, a
/// small fraction of a percent (measured in the tests against the brute force of the full
/// image: courtyard 0.04% mean, 0.27% max at 16 and 32 texels). Cost:
/// `3 size^2 x (4 size)^2 / 2` multiply-adds, 25 M at 32 (it was 8 x size wide and every
/// texel convolved, 200 M): only the +X, +Y and +Z faces are convolved, each texel of the
/// others being the antipode of one of those, where `E(-n) = E(n) - n . V` with `V` the
/// residual's vector irradiance.
pub fn irradiance_cube(env: &EquirectImage, size: usize, progress: bool) -> CubeImage {
    let extraction = extract_lights(env, &LightOptions::compact());
    irradiance_cube_extracted(env, &extraction, size, progress)
}

/// [`irradiance_cube`] with the lights already taken out of `env` by
/// `extract_lights(env, &LightOptions::compact())` (which the Phong chain of the same
/// environment takes too: `prefilter::prefilter_specular_extracted`).
pub fn irradiance_cube_extracted(
    env: &EquirectImage,
    extraction: &Extraction,
    size: usize,
    progress: bool,
) -> CubeImage {
    let size = size.max(1);
    let lights = RadianceSamples::from_difference(env, &extraction.residual);
    // Halved from the borrowed residual: no full-size copy.
    let mut halved: Option<EquirectImage> = None;
    loop {
        let current = halved.as_ref().unwrap_or(&extraction.residual);
        if current.width() <= (4 * size).max(MIN_RESIDUAL_WIDTH) {
            break;
        }
        match current.downsample2() {
            Some(half) => halved = Some(half),
            None => break,
        }
    }
    let samples = RadianceSamples::from_equirect(halved.as_ref().unwrap_or(&extraction.residual));
    drop(halved);
    let bar = progress_bar(progress, (6 * size * size) as u64, "irradiance");
    // The residual's convolution at the texels of the +X, +Y and +Z faces only: each texel
    // of the other three is the antipode of one of those (texel centres are symmetric), and
    // E(-n) = E(n) - n . V. Half the multiply-adds, the same sums to f32 rounding.
    let texel_dir = |face, x: usize, y: usize| {
        let (s, t) = (
            (x as f32 + 0.5) / size as f32,
            (y as f32 + 0.5) / size as f32,
        );
        cube_face_uv_to_dir(face, s, t)
    };
    let positive = [CubeFace::PosX, CubeFace::PosY, CubeFace::PosZ];
    let face_texels = size * size;
    let convolved: Vec<[f64; 3]> = (0..3 * face_texels)
        .into_par_iter()
        .map(|i| {
            let j = i % face_texels;
            let e = samples.irradiance(texel_dir(positive[i / face_texels], j % size, j / size));
            bar.inc(2);
            e
        })
        .collect();
    let flux = samples.vector_irradiance();
    let cube = CubeImage::from_texel_fn(size, |face, x, y| {
        let n = texel_dir(face, x, y);
        let residual = match positive.iter().position(|&f| f == face) {
            Some(k) => convolved[k * face_texels + y * size + x],
            None => {
                let (twin, s, t) = cube_dir_to_face_uv(-n);
                let k = positive.iter().position(|&f| f == twin).unwrap_or(0);
                let (tx, ty) = (
                    ((s * size as f32) as usize).min(size - 1),
                    ((t * size as f32) as usize).min(size - 1),
                );
                let m = texel_dir(twin, tx, ty).as_dvec3();
                let e = convolved[k * face_texels + ty * size + tx];
                [0, 1, 2].map(|c| e[c] - m.dot(flux[c]))
            }
        };
        let lit = lights.irradiance(n);
        [0, 1, 2].map(|c| (residual[c] + lit[c]) as f32)
    });
    bar.finish_and_clear();
    cube
}

/// Irradiance cube evaluated from SH coefficients (exact band factors; any order).
pub fn irradiance_cube_from_sh(coeffs: &ShCoefficients, size: usize) -> CubeImage {
    CubeImage::from_fn(size, |n| coeffs.irradiance(n).map(|v| v as f32))
}

pub(crate) fn progress_bar(show: bool, len: u64, what: &str) -> ProgressBar {
    if !show {
        return ProgressBar::hidden();
    }
    let bar = ProgressBar::new(len);
    if let Ok(style) = ProgressStyle::with_template("{msg:>28} [{bar:30}] {pos}/{len} ({eta} left)")
    {
        bar.set_style(style.progress_chars("=> "));
    }
    bar.set_message(what.to_string());
    bar
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::precompute::sh::project_equirect;
    use std::f64::consts::PI;

    #[test]
    fn a_finite_sky_too_bright_for_f32_sums_keeps_its_irradiance() {
        // 8 x 4 texels of 3e38: each radiance x solid angle (up to 3e38 x 0.6) overflows f32,
        // and the irradiance, about pi x 3e38, is beyond f32 but not f64. It must be the
        // irradiance of the same sky of 1, times 3e38.
        let huge = RadianceSamples::from_equirect(&EquirectImage::from_fn(8, 4, |_| [3e38; 3]));
        let one = RadianceSamples::from_equirect(&EquirectImage::from_fn(8, 4, |_| [1.0; 3]));
        for n in [Vec3::Y, Vec3::X, -Vec3::Z] {
            let (e, unit) = (huge.irradiance(n), one.irradiance(n));
            for c in 0..3 {
                let rel = e[c] / (unit[c] * 3e38) - 1.0;
                assert!(rel.abs() < 1e-6, "{n}: {:e} vs {:e} x 3e38", e[c], unit[c]);
            }
            assert!((e[0] / (PI * 3e38) - 1.0).abs() < 0.1, "{e:?}");
        }
    }

    #[test]
    fn constant_and_linear_environments_have_closed_form_irradiance() {
        let env = EquirectImage::from_fn(128, 64, |_| [1.0, 2.0, 0.5]);
        let s = RadianceSamples::from_equirect(&env);
        let e = s.irradiance(Vec3::new(0.2, 0.9, -0.1));
        assert!((e[0] - PI).abs() < 2e-3 && (e[1] - 2.0 * PI).abs() < 4e-3);
        // L = 1 + d.y: E(n) = pi + (2 pi / 3) n.y.
        let env = EquirectImage::from_fn(256, 128, |d| [1.0 + d.y; 3]);
        let s = RadianceSamples::from_equirect(&env);
        for n in [Vec3::Y, -Vec3::Y, Vec3::X, Vec3::new(0.5, 0.5, 0.7)] {
            let n = n.normalize();
            let expected = PI + 2.0 * PI / 3.0 * n.y as f64;
            assert!((s.irradiance(n)[0] - expected).abs() < 2e-3, "{n}");
        }
        // The Phong lobe integrates to 1: a constant environment is unchanged for any exponent.
        let env = EquirectImage::from_fn(256, 128, |_| [1.0; 3]);
        let s = RadianceSamples::from_equirect(&env);
        for e in [0.0, 1.0, 10.0, 100.0] {
            let v = s.phong_lobe(Vec3::new(0.3, 0.4, 0.866), e)[0];
            assert!((v - 1.0).abs() < 5e-3, "exponent {e}: {v}");
        }
    }

    #[test]
    fn bake_irradiance_stays_close_to_the_full_resolution_brute_force() {
        // Full-resolution (1024x512) sources with a sun (city, ~34000) and without (courtyard).
        for (name, mean_limit, max_limit) in [("city", 0.002, 0.01), ("courtyard", 0.002, 0.01)] {
            let env = shadeloom_assets::env::load_equirect(format!(
                "{}/../../assets/hdri/{name}.hdr",
                env!("CARGO_MANIFEST_DIR")
            ))
            .expect("asset")
            .image;
            let check = |what: &str, errs: &[f64]| {
                let mean = errs.iter().sum::<f64>() / errs.len() as f64;
                let max = errs.iter().copied().fold(0.0, f64::max);
                println!(
                    "{name}.hdr {what}, fast vs brute force: mean {:.3}% max {:.3}%",
                    100.0 * mean,
                    100.0 * max
                );
                assert!(
                    mean <= mean_limit && max <= max_limit,
                    "{name} {what}: {mean} {max}"
                );
            };
            let bf = irradiance_cube_brute_force(&env, 16, false);
            let fast = irradiance_cube(&env, 16, false);
            let errs: Vec<f64> = CubeFace::ALL
                .iter()
                .flat_map(|&face| bf.face(face).iter().zip(fast.face(face)))
                .map(|(a, b)| (b[1] - a[1]).abs() as f64 / a[1] as f64)
                .collect();
            check("16-texel irradiance", &errs);
            // At 32 texels (the residual 128 wide, a quarter of what it was at 8 x size),
            // every 7th texel against the brute force, same limits.
            let samples = RadianceSamples::from_equirect(&env);
            let fast = irradiance_cube(&env, 32, false);
            let errs: Vec<f64> = (0..6 * 32 * 32)
                .step_by(7)
                .map(|i| {
                    let (face, x, y) = (CubeFace::ALL[i / 1024], i % 32, (i % 1024) / 32);
                    let truth = samples.irradiance(fast.texel_dir(face, x, y))[1];
                    (f64::from(fast.texel(face, x, y)[1]) - truth).abs() / truth
                })
                .collect();
            check("32-texel irradiance (every 7th texel)", &errs);
        }
    }

    #[test]
    fn irradiance_cube_from_sh_matches_brute_force_for_a_smooth_sky() {
        // Radiance in span of bands 0..2 (exact for SH9) plus a constant.
        let env = EquirectImage::from_fn(128, 64, |d| [2.0 + d.y + 0.5 * d.x * d.z; 3]);
        let bf = irradiance_cube_brute_force(&env, 6, false);
        let sh = irradiance_cube_from_sh(&project_equirect(&env, 2).expect("order"), 6);
        for face in CubeFace::ALL {
            for (a, b) in bf.face(face).iter().zip(sh.face(face)) {
                assert!((a[0] - b[0]).abs() < 1e-3 * a[0], "{face:?} {a:?} {b:?}");
            }
        }
    }

    #[test]
    fn pow_unit_matches_powf_over_the_range_phong_lobe_uses() {
        // Every exponent the Phong chains use and a few more, cosines from the cut to 1.
        let mut worst = 0.0f64;
        for e in [
            0.25f32, 1.0, 2.9, 8.125, 13.4, 76.125, 160.0, 510.0, 1248.0, 5000.0,
        ] {
            // (The cut underflows f32 below e = 0.8: there the cosines start at 1e-30.)
            let lo = (-100.0 / e).exp2().max(1e-30);
            for i in 0..=2000 {
                let c = lo + (1.0 - lo) * i as f32 / 2000.0;
                let want = f64::from(c).powf(f64::from(e));
                let got = f64::from(pow_unit(c, e));
                worst = worst.max((got - want).abs() / want);
            }
        }
        assert!(worst < 2e-5, "{worst}");
        assert_eq!(pow_unit(1.0, 160.0), 1.0);
    }
}
