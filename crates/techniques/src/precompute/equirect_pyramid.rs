//! The Phong chain's source for lobes too sharp for its cube pyramid (`super::prefilter`'s
//! module docs): a solid-angle-weighted mip pyramid of the equirect source itself, read
//! trilinearly at each lobe sample's latitude-corrected level (full resolution, but two
//! inverse trigonometric calls and eight taps per sample).

use glam::Vec3;

use super::sampling::{hammersley, orthonormal_basis};
use shadeloom_assets::env::{EquirectImage, Rgb};

/// A solid-angle-weighted mip pyramid of an equirect image, read trilinearly.
pub(super) struct EquirectPyramid<'a> {
    /// Level 0, the source itself (borrowed: for an 8192 x 4096 source a copy was 400 MB at
    /// the bake's peak).
    base: &'a EquirectImage,
    /// Levels 1 ..
    coarser: Vec<EquirectImage>,
    /// `log2` of the base texel solid angle at the equator, `(2 pi / W)(pi / H)`.
    log2_equator_texel: f32,
    /// Smallest `cos(latitude)` used for the texel size (the pole row's centre).
    min_cos_lat: f32,
}

impl<'a> EquirectPyramid<'a> {
    pub(super) fn new(env: &'a EquirectImage) -> Self {
        let (w, h) = (env.width() as f32, env.height() as f32);
        let mut coarser: Vec<EquirectImage> = Vec::new();
        while let Some(next) = coarser.last().unwrap_or(env).downsample2() {
            coarser.push(next);
        }
        Self {
            base: env,
            coarser,
            log2_equator_texel: (std::f32::consts::TAU / w * (std::f32::consts::PI / h)).log2(),
            min_cos_lat: (std::f32::consts::PI / (2.0 * h)).sin(),
        }
    }

    fn level(&self, i: usize) -> &EquirectImage {
        if i == 0 {
            self.base
        } else {
            &self.coarser[i - 1]
        }
    }

    fn sample_uv(&self, u: f32, v: f32, lod: f32) -> Rgb {
        let count = self.coarser.len() + 1;
        let lod = lod.clamp(0.0, (count - 1) as f32);
        let l0 = lod.floor() as usize;
        let f = lod - l0 as f32;
        let a = self.level(l0).sample_bilinear_uv(u, v);
        if f <= 0.0 || l0 + 1 >= count {
            return a;
        }
        let b = self.level(l0 + 1).sample_bilinear_uv(u, v);
        [0, 1, 2].map(|c| a[c] + f * (b[c] - a[c]))
    }
}

/// One lobe sample around +Z, shared by every texel of a level (the Hammersley set is the same
/// for all of them; only the frame rotates).
pub(super) struct EquirectSample {
    local: Vec3,
    /// `0.5 * log2(omega_s)` with `omega_s = 1 / (N pdf)`, the sample's share of the lobe.
    half_log2_omega: f32,
}

pub(super) fn lobe_samples(exponent: f32, samples: u32) -> Vec<EquirectSample> {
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
pub(super) fn filtered_lobe(pyramid: &EquirectPyramid, r: Vec3, lobe: &[EquirectSample]) -> Rgb {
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
