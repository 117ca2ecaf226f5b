//! Dominant-light extraction for diffuse IBL: the sun (and other small bright sources) taken out
//! of an equirect environment as directional lights, the rest in SH9, both fitted to the
//! brute-force irradiance.
//!
//! Three SH bands cannot represent a small source: a sun of 1e4 x the sky makes the
//! reconstruction ring (26% mean irradiance error on the bundled sunrise, negative behind the
//! sun). Taken out, the sun's irradiance `Phi max(0, n . s)` is exact except within the
//! sun's angular radius of the terminator. Projecting what is left to SH9 then leaves the
//! residual's own truncation: 0.4% (studio) to 4.6% (courtyard, whose bright sky is no sun)
//! mean irradiance error with 4 lights of at most 0.2 sr, still 2.4% (courtyard) with 1 sr.
//! Projection minimizes the absolute L2 error of *radiance*; the goal is the relative error of
//! *irradiance*, so [`LitSh::bake`](super::lights_fit::LitSh::bake) fits instead (`super::lights_fit`, "Fit" below).
//!
//! Measured (`fitted_lights_reach_one_percent_on_every_bundled_hdri`, 400 normals the fit
//! never saw, mean relative error of luminance, projected -> fitted, 6 lights): city 1.72 ->
//! 0.37%, courtyard 2.36 -> 0.98%, forest 2.14 -> 0.96%, interior 1.48 -> 0.95%, night 0.81 ->
//! 0.40%, studio 0.42 -> 0.32%, sunrise 3.15 -> 0.37%, sunset 1.32 -> 0.38%; sMAPE the same to
//! 0.01 point; max 2.3% (city) to 7.0% (courtyard); no negative irradiance on 20 000 normals.
//! 4 lights (`sh-l2-lights-4`, 264 SPIR-V instructions against 285) reach 0.3% (studio) to
//! 1.3% (courtyard).
//!
//! # Extraction ([`extract_lights`])
//! 1. Luminance (Rec. 709) per texel; the **solid-angle weighted median** `m` (an equirect
//!    image over-samples the poles). Texels above `threshold x m` are bright (`m = 0`, e.g. a
//!    mostly black night sky: the mean luminance stands in for `m`).
//! 2. Bright texels grouped into 8-connected regions (the u seam wraps; rows do not connect
//!    across a pole). Regions covering more than `max_solid_angle` stay in the residual: a
//!    large area (an overcast sky, a window) is not a directional light and SH9 holds it well,
//!    while a delta in its place is wrong over a wide band of normals.
//! 3. The `max_lights` regions of largest luminous power are lights. Their texels are filled
//!    from the surroundings (onion peel: each pass sets the hole texels that touch known
//!    texels to the mean of those, until the hole is closed), so the residual keeps the sky
//!    behind the sun.
//! 4. Each light stores what was removed, `L - fill`: its **vector irradiance**
//!    `V = sum (L - fill) w dw` gives the direction `s = V / |V|` (luminance) and the power per
//!    channel `Phi_c = s . sum (L_c - fill_c) w dw`. With `|V|` rather than the scalar sum,
//!    `Phi max(0, n . s)` is the region's exact irradiance for every normal that sees all of it
//!    (there `E(n) = n . V`, linear in n), whatever its shape; only normals within its angular
//!    size of the terminator differ. The equal-area angular radius and solid angle are kept.
//!
//! # Fit ([`LitSh::bake`](super::lights_fit::LitSh::bake), `super::lights_fit`)
//! The brute-force irradiance of the whole image at 2503 Fibonacci normals (not the 400 of
//! [`super::diffuse_error`]) is the target. For fixed light directions the 9 SH coefficients
//! per channel and the light powers are linear unknowns: weighted least squares with weights
//! `1 / E_ref^2` (relative error), then 8 IRLS passes towards the least mean |relative error|.
//! The directions of all lights but the first (the sun, kept where the image has it so a
//! shadow cast from it is right) move by pattern search, the linear part re-solved at each
//! step; 2 rounds (search, IRLS). Free light slots (fewer regions than `max_lights`) get
//! fitted lobes (`texels == 0`, seeded from 162 directions) while the RMS relative error is
//! above 0.1%. Fitted powers may be negative for secondary lobes (a correction, not a lamp);
//! the irradiance stays positive on every bundled HDRI. Measured alternatives: the residual
//! fitted with the extracted lights fixed, 4.5% on courtyard (the lights' powers and
//! directions are what buys the accuracy); the sun's direction fitted too, 0.95% worst but the
//! sun moves up to 9 degrees.
//!
//! # Evaluation ([`LitSh::irradiance`](super::lights_fit::LitSh::irradiance))
//! `E(n) = SH9_residual(n) + sum_i Phi_i max(0, n . s_i)`; radiance 1 everywhere gives pi.
//! A disc correction near the terminator (the exact irradiance of a uniform cap of the
//! light's solid angle) was measured in a prototype of this extraction (4 regions at 50 x the
//! median, no size limit, projected) on the eight bundled HDRIs and does not help on average
//! (courtyard 2.9% -> 1.8%, sunrise 3.0% -> 3.8%, night 1.2% -> 1.4%), so the lights stay
//! deltas: one dot product each on the GPU.
//!
//! A light can instead be given to the renderer as a directional scene light (direction `s`,
//! color `Phi`, Lambert `E = Phi max(0, n . s)`): the residual SH alone then holds the rest and
//! the sun is not counted twice (see `crate::sh_lights`).

use glam::DVec3;
use serde::Serialize;

use shadeloom_assets::env::EquirectImage;

/// Rec. 709 luminance of linear RGB: what brightness is judged on here, and the scalar every
/// irradiance error of [`super::diffuse_error`] is measured on.
pub fn luminance(c: [f64; 3]) -> f64 {
    0.2126 * c[0] + 0.7152 * c[1] + 0.0722 * c[2]
}

/// What [`extract_lights`] looks for.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LightOptions {
    /// At most this many lights (the largest by luminous power).
    pub max_lights: usize,
    /// A texel is bright above `threshold x` the median luminance.
    pub threshold: f64,
    /// Bright regions larger than this (steradians) stay in the residual.
    pub max_solid_angle: f64,
    /// At most this many texels removed in all (regions that would exceed it, largest power
    /// first, stay in the residual): bounds the work of bakes that integrate the removed
    /// texels one by one.
    pub max_texels: usize,
}

impl Default for LightOptions {
    /// The SPEC's 50 x median; 1 sr is a cap of 33 degrees radius (suns are 0.27 degrees in the
    /// sky, a few texels at 256x128 once blurred by the camera; the bright sky patches of
    /// courtyard and forest are lights too). 6 lights: what [`LitSh::bake`](super::lights_fit::LitSh::bake) needs for 1% on
    /// every bundled HDRI, within 1.3 x the SPIR-V of SH9 (measured in `sh_lights`'s tests).
    fn default() -> Self {
        Self {
            max_lights: 6,
            threshold: 50.0,
            max_solid_angle: 1.0,
            max_texels: usize::MAX,
        }
    }
}

impl LightOptions {
    /// For bakes that integrate the removed texels exactly at every output texel (prefiltered
    /// specular, irradiance cubes): suns and small lamps only (at most 4 regions of 0.2 sr),
    /// 1024 texels in all (a sun of 1024x512 HDRIs is ~100; courtyard's bright sky patches,
    /// thousands of texels, stay).
    pub fn compact() -> Self {
        Self {
            max_lights: 4,
            threshold: 50.0,
            max_solid_angle: 0.2,
            max_texels: 1024,
        }
    }
}

/// One extracted light (world frame, Y up).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct ExtractedLight {
    /// Unit direction towards the light.
    pub direction: [f64; 3],
    /// RGB irradiance at normal incidence (`E = power * max(0, n . direction)`).
    pub power: [f64; 3],
    /// Solid angle of the removed region (steradians).
    pub solid_angle: f64,
    /// Radius of the cap of that solid angle (radians).
    pub angular_radius: f64,
    /// Texels removed.
    pub texels: usize,
}

impl ExtractedLight {
    pub fn dir(&self) -> DVec3 {
        DVec3::from_array(self.direction)
    }

    /// This light's irradiance at unit normal `n`.
    pub fn irradiance(&self, n: DVec3) -> [f64; 3] {
        let c = n.dot(self.dir()).max(0.0);
        self.power.map(|p| p * c)
    }
}

/// The result of [`extract_lights`].
#[derive(Clone, Debug)]
pub struct Extraction {
    /// The environment with the lights' texels filled from their surroundings.
    pub residual: EquirectImage,
    /// Largest power first.
    pub lights: Vec<ExtractedLight>,
    /// The solid-angle weighted median luminance.
    pub median_luminance: f64,
    /// The luminance above which texels were bright.
    pub threshold_luminance: f64,
}

/// Finds, removes and measures the dominant lights of `env` (see the module docs).
pub fn extract_lights(env: &EquirectImage, opts: &LightOptions) -> Extraction {
    let (w, h) = (env.width(), env.height());
    let lum: Vec<f64> = env
        .texels()
        .iter()
        .map(|t| luminance(t.map(f64::from)))
        .collect();
    let median = weighted_median(env, &lum);
    let level = if median > 0.0 {
        median
    } else {
        let total: f64 = (0..h)
            .map(|y| env.texel_solid_angle(y) * lum[y * w..(y + 1) * w].iter().sum::<f64>())
            .sum();
        total / (4.0 * std::f64::consts::PI)
    };
    let threshold = opts.threshold * level;
    let bright: Vec<bool> = lum.iter().map(|&l| level > 0.0 && l > threshold).collect();
    let mut regions: Vec<(f64, Vec<usize>)> = connected_regions(&bright, w, h)
        .into_iter()
        .filter(|r| region_solid_angle(env, r) <= opts.max_solid_angle)
        .map(|r| {
            let power: f64 = r
                .iter()
                .map(|&i| lum[i] * env.texel_solid_angle(i / w))
                .sum();
            (power, r)
        })
        .collect();
    // Stable sort: equal powers keep scan order, so the output is deterministic.
    regions.sort_by(|a, b| b.0.total_cmp(&a.0));
    let mut budget = opts.max_texels;
    regions.retain(|(_, r)| {
        let fits = r.len() <= budget;
        if fits {
            budget -= r.len();
        }
        fits
    });
    regions.truncate(opts.max_lights);

    let mut residual = env.clone();
    let mut hole = vec![false; w * h];
    for (_, r) in &regions {
        for &i in r {
            hole[i] = true;
        }
    }
    fill_holes(&mut residual, &mut hole);
    let lights = regions
        .iter()
        .filter_map(|(_, r)| measure_light(env, &residual, r))
        .collect();
    Extraction {
        residual,
        lights,
        median_luminance: median,
        threshold_luminance: threshold,
    }
}

/// The luminance below which half the sphere's solid angle lies.
fn weighted_median(env: &EquirectImage, lum: &[f64]) -> f64 {
    let w = env.width();
    let rows: Vec<f64> = (0..env.height())
        .map(|y| env.texel_solid_angle(y))
        .collect();
    // Solid angle binned by the top 16 bits of each luminance's total-order key (bins in
    // luminance order), then an exact walk in sorted order through the one bin where half the
    // sphere is reached: the same texel as sorting all of them (a tenth of the irradiance
    // bake) up to the rounding of the partial sums.
    const BIN_SHIFT: u32 = 48;
    let bin = |l: f64| {
        let bits = l.to_bits();
        let key = if bits >> 63 == 1 {
            !bits
        } else {
            bits | 1 << 63
        };
        (key >> BIN_SHIFT) as usize
    };
    let mut bins = vec![0.0f64; 1 << (64 - BIN_SHIFT)];
    for (i, &l) in lum.iter().enumerate() {
        bins[bin(l)] += rows[i / w];
    }
    let half = 2.0 * std::f64::consts::PI;
    let mut acc = 0.0;
    for (b, &weight) in bins.iter().enumerate() {
        if acc + weight < half {
            acc += weight;
            continue;
        }
        let mut members: Vec<(f64, usize)> = lum
            .iter()
            .enumerate()
            .filter(|&(_, &l)| bin(l) == b)
            .map(|(i, &l)| (l, i / w))
            .collect();
        members.sort_unstable_by(|a, b| a.0.total_cmp(&b.0));
        for &(l, y) in &members {
            acc += rows[y];
            if acc >= half {
                return l;
            }
        }
        // The walk's sum rounded just below the bin's: half is reached at its last texel.
        if let Some(&(l, _)) = members.last() {
            return l;
        }
    }
    lum.iter().copied().fold(0.0, f64::max)
}

/// 8-connected regions of `mask` (row-major `w x h`), u wrapping; texel indices in scan order
/// of discovery.
fn connected_regions(mask: &[bool], w: usize, h: usize) -> Vec<Vec<usize>> {
    let mut seen = vec![false; mask.len()];
    let mut regions = Vec::new();
    for start in 0..mask.len() {
        if !mask[start] || seen[start] {
            continue;
        }
        seen[start] = true;
        let mut stack = vec![start];
        let mut region = Vec::new();
        while let Some(i) = stack.pop() {
            region.push(i);
            for j in neighbours(i, w, h) {
                if mask[j] && !seen[j] {
                    seen[j] = true;
                    stack.push(j);
                }
            }
        }
        region.sort_unstable();
        regions.push(region);
    }
    regions
}

/// The up to 8 neighbours of texel `i` (u wraps, v stops at the poles).
fn neighbours(i: usize, w: usize, h: usize) -> impl Iterator<Item = usize> {
    let (x, y) = ((i % w) as i64, (i / w) as i64);
    let (w, h) = (w as i64, h as i64);
    (-1..=1i64)
        .flat_map(move |dy| (-1..=1i64).map(move |dx| (dx, dy)))
        .filter(|&(dx, dy)| dx != 0 || dy != 0)
        .filter_map(move |(dx, dy)| {
            let yy = y + dy;
            (0..h)
                .contains(&yy)
                .then(|| (yy * w + (x + dx).rem_euclid(w)) as usize)
        })
        // A 1-texel-wide image would list the texel itself as its own neighbour.
        .filter(move |&j| j != i)
}

fn region_solid_angle(env: &EquirectImage, region: &[usize]) -> f64 {
    region
        .iter()
        .map(|&i| env.texel_solid_angle(i / env.width()))
        .sum()
}

/// Onion-peel fill: every pass gives the hole texels that touch known texels the mean of those
/// (read from the state before the pass, so the result does not depend on the scan order).
fn fill_holes(img: &mut EquirectImage, hole: &mut [bool]) {
    let (w, h) = (img.width(), img.height());
    let mut pending: Vec<usize> = (0..hole.len()).filter(|&i| hole[i]).collect();
    while !pending.is_empty() {
        let updates: Vec<(usize, [f32; 3])> = pending
            .iter()
            .filter_map(|&i| {
                let mut sum = [0.0f64; 3];
                let mut n = 0usize;
                for j in neighbours(i, w, h) {
                    if !hole[j] {
                        let t = img.texels()[j];
                        for c in 0..3 {
                            sum[c] += f64::from(t[c]);
                        }
                        n += 1;
                    }
                }
                (n > 0).then(|| (i, sum.map(|s| (s / n as f64) as f32)))
            })
            .collect();
        if updates.is_empty() {
            // The whole image is one hole (nothing to fill from): leave it black.
            for &i in &pending {
                img.texels_mut()[i] = [0.0; 3];
            }
            break;
        }
        for &(i, v) in &updates {
            img.texels_mut()[i] = v;
            hole[i] = false;
        }
        pending.retain(|&i| hole[i]);
    }
}

/// Direction and power of what the fill removed from `region` (see the module docs, step 4).
fn measure_light(
    env: &EquirectImage,
    residual: &EquirectImage,
    region: &[usize],
) -> Option<ExtractedLight> {
    let w = env.width();
    let mut vec = [DVec3::ZERO; 3];
    let mut solid_angle = 0.0;
    for &i in region {
        let (x, y) = (i % w, i / w);
        let omega = env.texel_solid_angle(y);
        let d = env.texel_dir(x, y).as_dvec3();
        let (a, b) = (env.texel(x, y), residual.texel(x, y));
        for c in 0..3 {
            vec[c] += d * (f64::from(a[c]) - f64::from(b[c])) * omega;
        }
        solid_angle += omega;
    }
    let lum_vec =
        DVec3::from_array([0, 1, 2].map(|k| luminance([vec[0][k], vec[1][k], vec[2][k]])));
    let s = lum_vec.try_normalize()?;
    let cos_r = 1.0 - solid_angle / (2.0 * std::f64::consts::PI);
    Some(ExtractedLight {
        direction: s.to_array(),
        power: vec.map(|v| v.dot(s).max(0.0)),
        solid_angle,
        angular_radius: cos_r.clamp(-1.0, 1.0).acos(),
        texels: region.len(),
    })
}

#[cfg(test)]
#[path = "lights_tests.rs"]
mod tests;
