//! CPU reference of the `pbr` node: the same f32 arithmetic as the emitted WGSL (module docs
//! of [`super`]). The image-based inputs (prefiltered radiance, irradiance, LUT texel) are
//! given by the caller, who samples its maps as the GPU does.

use super::{MIN_NOV, MIN_ROUGHNESS};
use glam::{Vec2, Vec3, Vec4};
use std::f32::consts::{FRAC_1_PI, PI};

/// The material inputs (glTF's defaults: white, metallic 1, roughness 1, unoccluded, no
/// emission).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Material {
    pub base_color: Vec3,
    pub metallic: f32,
    pub roughness: f32,
    pub occlusion: f32,
    pub emissive: Vec3,
}

impl Default for Material {
    fn default() -> Self {
        Material {
            base_color: Vec3::ONE,
            metallic: 1.0,
            roughness: 1.0,
            occlusion: 1.0,
            emissive: Vec3::ZERO,
        }
    }
}

/// One frame-block light: `position.w` 0 directional (xyz towards the light), 1 a point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Light {
    pub position: Vec4,
    pub color: Vec3,
    /// KHR_lights_punctual range (<= 0: none).
    pub range: f32,
    /// The frame record's spot cone (`shadeloom_core::frame::spot_cone`; zero: none).
    pub spot: Vec4,
}

impl Light {
    pub fn directional(towards: Vec3, color: Vec3) -> Self {
        Light {
            position: towards.extend(0.0),
            color,
            range: 0.0,
            spot: Vec4::ZERO,
        }
    }
    pub fn point(position: Vec3, color: Vec3, range: f32) -> Self {
        Light {
            position: position.extend(1.0),
            color,
            range,
            spot: Vec4::ZERO,
        }
    }
}

/// What the image-based lookups read at this pixel (all optional: `None` leaves the term out).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Ibl {
    /// The irradiance E along N (cube texel or SH9 value before the max(0)).
    pub irradiance: Option<Vec3>,
    /// The prefiltered radiance along R at lod `roughness * max_lod`.
    pub prefiltered: Option<Vec3>,
    /// The LUT's (A, B); `None` with a prefiltered value: the analytic fit.
    pub dfg: Option<Vec2>,
}

/// The node's outputs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Shading {
    pub color: Vec3,
    pub direct: Vec3,
    pub indirect: Vec3,
}

/// The surface values the lights and the IBL share.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Surface {
    pub n: Vec3,
    pub v: Vec3,
    pub nov: f32,
    pub roughness: f32,
    pub c_diff: Vec3,
    pub f0: Vec3,
}

fn saturate(x: f32) -> f32 {
    x.clamp(0.0, 1.0)
}

/// As the node: `saturate` maps NaN to 0 on the GPU (WGSL clamp of NaN is implementation
/// defined; lavapipe gives 0); here too.
fn sat(x: f32) -> f32 {
    if x.is_nan() { 0.0 } else { saturate(x) }
}

pub fn surface(normal: Vec3, view: Vec3, m: &Material) -> Surface {
    let n = crate::phong::reference::safe_normalize(normal);
    let v = crate::phong::reference::safe_normalize(view);
    let base = Vec3::new(
        sat(m.base_color.x),
        sat(m.base_color.y),
        sat(m.base_color.z),
    );
    let metallic = sat(m.metallic);
    Surface {
        n,
        v,
        nov: n.dot(v).max(MIN_NOV),
        roughness: sat(m.roughness),
        c_diff: base * (1.0 - metallic),
        f0: Vec3::splat(0.04).lerp(base, metallic),
    }
}

/// GGX / Trowbridge-Reitz `D(N.H)` for `a2 = alpha^2`.
pub fn distribution(noh: f32, a2: f32) -> f32 {
    let f = noh * noh * (a2 - 1.0) + 1.0;
    a2 / (PI * f * f)
}

/// Smith height-correlated visibility `G / (4 N.L N.V)`.
pub fn visibility(nol: f32, nov: f32, a2: f32) -> f32 {
    let gv = (nov * nov * (1.0 - a2) + a2).sqrt();
    let gl = (nol * nol * (1.0 - a2) + a2).sqrt();
    0.5 / (nol * gv + nov * gl).max(1e-30)
}

/// Schlick's Fresnel.
pub fn fresnel(f0: Vec3, voh: f32) -> Vec3 {
    let fc = 1.0 - voh;
    let fc2 = fc * fc;
    f0 + (Vec3::ONE - f0) * (fc2 * fc2 * fc)
}

/// The BRDF times N.L for unit `l` (zero below the horizon).
pub fn brdf_cos(s: &Surface, l: Vec3) -> Vec3 {
    let r = s.roughness.max(MIN_ROUGHNESS);
    let a2 = (r * r) * (r * r);
    let h = crate::phong::reference::safe_normalize(l + s.v);
    let nol = s.n.dot(l).max(0.0);
    let noh = sat(s.n.dot(h));
    let voh = sat(s.v.dot(h));
    let spec = distribution(noh, a2) * visibility(nol, s.nov, a2);
    let f = fresnel(s.f0, voh);
    ((Vec3::ONE - f) * s.c_diff * FRAC_1_PI + f * spec) * nol
}

/// Direction towards `light` from `p` and its falloff (1 for directional lights).
pub fn light_at(light: &Light, p: Vec3) -> (Vec3, f32) {
    let to = light.position.truncate() - p * light.position.w;
    let d2 = to.dot(to);
    let l = to * (1.0 / d2.max(1e-30).sqrt());
    let falloff = crate::punctual::reference_falloff(light.position, p, light.range)
        * crate::punctual::reference_cone(light.spot, l);
    (l, falloff)
}

/// The sum over the lights.
pub fn direct(s: &Surface, p: Vec3, lights: &[Light]) -> Vec3 {
    lights
        .iter()
        .map(|light| {
            let (l, falloff) = light_at(light, p);
            brdf_cos(s, l) * light.color * falloff
        })
        .sum()
}

/// Karis 2014's analytic split-sum terms (A, B) at perceptual roughness `r`.
pub fn dfg_analytic(nov: f32, r: f32) -> Vec2 {
    let c0 = Vec4::new(-1.0, -0.0275, -0.572, 0.022);
    let c1 = Vec4::new(1.0, 0.0425, 1.04, -0.04);
    let rr = r * c0 + c1;
    let a004 = (rr.x * rr.x).min((-9.28 * nov).exp2()) * rr.x + rr.y;
    Vec2::new(-1.04, 1.04) * a004 + Vec2::new(rr.z, rr.w)
}

/// Where the node reads a `size`-texel LUT for (N.V, r): texel centres at the ends.
pub fn dfg_lut_uv(nov: f32, r: f32, size: u32) -> Vec2 {
    let n = size as f32;
    (Vec2::new(nov, r) * (n - 1.0) + 0.5) / n
}

/// The reflection vector the specular lookup uses.
pub fn reflected(s: &Surface) -> Vec3 {
    let i = -s.v;
    i - 2.0 * s.n.dot(i) * s.n
}

/// The explicit LOD of the specular lookup.
pub fn lod(s: &Surface, max_lod: f32) -> f32 {
    s.roughness * max_lod
}

/// occlusion * (diffuse + specular) image-based terms.
pub fn indirect(s: &Surface, m: &Material, ibl: &Ibl) -> Vec3 {
    let diffuse = ibl
        .irradiance
        .map(|e| s.c_diff * e.max(Vec3::ZERO) * FRAC_1_PI);
    let specular = ibl.prefiltered.map(|pre| {
        let ab = ibl
            .dfg
            .unwrap_or_else(|| dfg_analytic(s.nov, s.roughness))
            .max(Vec2::ZERO);
        pre * (s.f0 * ab.x + ab.y)
    });
    let sum = diffuse.unwrap_or(Vec3::ZERO) + specular.unwrap_or(Vec3::ZERO);
    sum * sat(m.occlusion)
}

/// The node's outputs at world position `p`.
pub fn shade(
    normal: Vec3,
    view: Vec3,
    p: Vec3,
    lights: &[Light],
    m: &Material,
    ibl: &Ibl,
) -> Shading {
    let s = surface(normal, view, m);
    let direct = direct(&s, p, lights);
    let indirect = indirect(&s, m, ibl);
    Shading {
        color: direct + indirect + m.emissive,
        direct,
        indirect,
    }
}
