//! `phong` / `blinn-phong` with `physical: true`: the BRDF in physical light units, as
//! three.js's `MeshPhongMaterial` (r187 `lights_phong_pars_fragment`, `bsdfs`) and glTF's
//! KHR_lights_punctual read a light: its colour is the irradiance `E` it gives a surface
//! facing it (lux), point lights fall off with the inverse square and `ranges`
//! ([`crate::punctual`]).
//! ```text
//! E_i      = light_color_i * falloff_i * max(N.L_i, 0)
//! blinn-phong: s_i = F_Schlick(specular_color, V.H_i) * (n/2 + 1) / (4 pi) * (N.H_i)^n
//!              F_Schlick(f0, x) = f0 + (1 - f0) (1 - x)^5          (three's BRDF_BlinnPhong)
//! phong:       s_i = specular_color * (n + 2) / (2 pi) * max(R_i.V, 0)^n   (normalized Phong)
//! diffuse  = base / pi * sum_i(E_i)                                 (three's BRDF_Lambert)
//! specular = gloss * sum_i(E_i * s_i)
//! color    = ambient * base / pi + diffuse + specular   (ambient: an irradiance, AmbientLight's)
//! ```
//! `falloff_i`: [`crate::punctual`]'s, the range from the frame record (three's `distance`)
//! where set, else `ranges`, times a spot light's cone. With `N.H`, `V.H` saturated as three does. The lecture form (`physical: false`) reads the
//! light colour as `pi` times this (diffuse `base * L * N.L`) and stays the default, so the
//! lecture's pictures do not change.

use super::{Lighting, Model};
use crate::punctual;
use shadeloom_core::fluent::TypedNode;
use shadeloom_core::{Builtin, Expr, NodeBuilder};
use std::f32::consts::FRAC_1_PI;

const COMPONENTS: [&str; 4] = ["x", "y", "z", "w"];

/// The node's outputs in physical units, after [`Lighting`]'s shared prologue (unit `n`, `v`,
/// the bound `base` and exponent `e`).
pub(super) fn emit(
    node: &Lighting,
    b: &mut NodeBuilder<'_>,
    n: &Expr,
    v: &Expr,
    base: &Expr,
    e: &Expr,
) {
    let zero = Expr::f32(0.0);
    let position = b.input(Lighting::INPUTS.position);
    let ranges = b.param(Lighting::PARAMS.ranges);
    let specular_color = b.param(Lighting::PARAMS.specular_color);
    let specular_color = b.bind("specular_color", specular_color);
    let norm = match node.model {
        Model::BlinnPhong => (e * 0.5 + 1.0) * (0.25 * FRAC_1_PI),
        Model::Phong => (e + 2.0) * (0.5 * FRAC_1_PI),
    };
    let norm = b.let_("norm", norm);
    let (mut irradiance, mut specular): (Option<Expr>, Option<Expr>) = (None, None);
    for i in 0..node.light_count() {
        let k = usize::from(i);
        let light = b.input(Lighting::INPUTS.light[k]);
        let l = b.safe_normalize(&format!("l{i}"), light);
        let ndl = b.let_(&format!("ndl{i}"), n.dot(&l).max(&zero));
        let record = b.builtin(Builtin::LightPosition(i));
        let (_, d2) = punctual::to_light(b, i, &record, &position);
        let frame_range = b.builtin(Builtin::LightRange(i));
        let range = punctual::range(b, i, &frame_range, &ranges.swizzle(COMPONENTS[k]));
        let distance = punctual::falloff(b, i, &record, &d2, &range);
        let spot = b.builtin(Builtin::LightSpot(i));
        let falloff = distance * punctual::cone(b, i, &spot, &l);
        let color = b.input(Lighting::INPUTS.light_color[k]);
        let e_i = b.let_(&format!("irradiance{i}"), color * (falloff * &ndl));
        let lobe = match node.model {
            Model::BlinnPhong => {
                let h = b.safe_normalize(&format!("h{i}"), &l + v);
                let noh = n.dot(&h).saturate();
                let fc = b.let_(&format!("fc{i}"), 1.0 - v.dot(&h).saturate());
                let fc2 = &fc * &fc;
                let fresnel = &specular_color
                    + (Expr::vec3(1.0, 1.0, 1.0) - &specular_color) * (&fc2 * &fc2 * &fc);
                fresnel * (&norm * noh.pow(e))
            }
            Model::Phong => {
                let c = (-&l).reflect(n).dot(v).max(&zero);
                &specular_color * (&norm * c.pow(e))
            }
        };
        let s_term = b.let_(&format!("s{i}"), &e_i * lobe);
        irradiance = Some(irradiance.map_or(e_i.clone(), |d| d + &e_i));
        specular = Some(specular.map_or(s_term.clone(), |s| s + &s_term));
    }
    let black = || Expr::vec3(0.0, 0.0, 0.0);
    let d = b.output(
        Lighting::OUTPUTS.diffuse,
        base * irradiance.unwrap_or_else(black) * FRAC_1_PI,
    );
    let gloss = b.input(Lighting::INPUTS.gloss);
    let s = b.output(
        Lighting::OUTPUTS.specular,
        gloss * specular.unwrap_or_else(black),
    );
    let ambient = b.param(Lighting::PARAMS.ambient);
    b.output(Lighting::OUTPUTS.color, ambient * base * FRAC_1_PI + d + s);
}

/// CPU reference: the same f32 function as the WGSL.
pub mod reference {
    use super::Model;
    use crate::phong::EXPONENT_DOMAIN;
    use crate::phong::reference::{Shading, Surface, safe_normalize};
    use glam::{Vec3, Vec4};
    use std::f32::consts::FRAC_1_PI;

    /// A light as the frame record holds it: `position.w` 0 directional (towards the light),
    /// 1 a point; colour times intensity; range (0: none).
    #[derive(Debug, Clone, Copy, PartialEq)]
    pub struct PunctualLight {
        pub position: Vec4,
        pub color: Vec3,
        pub range: f32,
        /// The frame record's spot cone (zero: none).
        pub spot: Vec4,
    }

    /// The node's outputs at world position `p` (see the module docs).
    pub fn shade(
        model: Model,
        normal: Vec3,
        view: Vec3,
        p: Vec3,
        lights: &[PunctualLight],
        s: &Surface,
    ) -> Shading {
        let n = safe_normalize(normal);
        let v = safe_normalize(view);
        let e: f32 = EXPONENT_DOMAIN.apply(&[s.exponent])[0];
        let (mut irradiance, mut specular) = (Vec3::ZERO, Vec3::ZERO);
        for light in lights {
            let l = safe_normalize(light.position.truncate() - p * light.position.w);
            let falloff = crate::punctual::reference_falloff(light.position, p, light.range)
                * crate::punctual::reference_cone(light.spot, l);
            let e_i = light.color * falloff * n.dot(l).max(0.0);
            let lobe = match model {
                Model::BlinnPhong => {
                    let h = safe_normalize(l + v);
                    let fc = 1.0 - v.dot(h).clamp(0.0, 1.0);
                    let fresnel = s.specular_color + (Vec3::ONE - s.specular_color) * fc.powi(5);
                    fresnel
                        * ((e * 0.5 + 1.0) * 0.25 * FRAC_1_PI * n.dot(h).clamp(0.0, 1.0).powf(e))
                }
                Model::Phong => {
                    let c = (2.0 * n.dot(l) * n - l).dot(v).max(0.0);
                    s.specular_color * ((e + 2.0) * 0.5 * FRAC_1_PI * c.powf(e))
                }
            };
            irradiance += e_i;
            specular += e_i * lobe;
        }
        let diffuse = s.base_color * irradiance * FRAC_1_PI;
        let specular = s.gloss * specular;
        Shading {
            color: s.ambient * s.base_color * FRAC_1_PI + diffuse + specular,
            diffuse,
            specular,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::reference::{PunctualLight, shade};
    use super::*;
    use crate::phong::reference::Surface;
    use glam::{Vec3, Vec4};

    /// Lambert in lux: a white surface facing a 1 lux light is 1/pi bright; a point light at
    /// distance 2 with no range gives a quarter of that, and nothing at or past its range.
    #[test]
    fn physical_units_are_threes() {
        let s = Surface {
            specular_color: Vec3::ZERO,
            ambient: Vec3::ZERO,
            ..Surface::default()
        };
        let shade_with = |light| {
            shade(
                Model::BlinnPhong,
                Vec3::Z,
                Vec3::Z,
                Vec3::ZERO,
                &[light],
                &s,
            )
        };
        let sun = PunctualLight {
            position: Vec4::new(0.0, 0.0, 1.0, 0.0),
            color: Vec3::ONE,
            range: 0.0,
            spot: Vec4::ZERO,
        };
        assert!(
            (shade_with(sun).color - Vec3::splat(FRAC_1_PI))
                .abs()
                .max_element()
                < 1e-6
        );
        let point = PunctualLight {
            position: Vec4::new(0.0, 0.0, 2.0, 1.0),
            color: Vec3::ONE,
            range: 0.0,
            spot: Vec4::ZERO,
        };
        assert!(
            (shade_with(point).color - Vec3::splat(0.25 * FRAC_1_PI))
                .abs()
                .max_element()
                < 1e-6
        );
        let cut = PunctualLight {
            range: 2.0,
            ..point
        };
        assert_eq!(shade_with(cut).color, Vec3::ZERO);
        // Ambient is an irradiance too.
        let lit = Surface {
            ambient: Vec3::ONE,
            ..s
        };
        let dark = PunctualLight {
            color: Vec3::ZERO,
            ..sun
        };
        let c = shade(Model::Phong, Vec3::Z, Vec3::Z, Vec3::ZERO, &[dark], &lit).color;
        assert!((c - Vec3::splat(FRAC_1_PI)).abs().max_element() < 1e-6);
    }

    /// three's Blinn-Phong at normal incidence: F = specular_color, so the lobe's peak is
    /// specular_color (n/2 + 1) / (4 pi) times E.
    #[test]
    fn blinn_phong_peak_is_threes() {
        let s = Surface {
            base_color: Vec3::ZERO,
            specular_color: Vec3::splat(0.5),
            exponent: 30.0,
            ambient: Vec3::ZERO,
            gloss: 1.0,
        };
        let sun = PunctualLight {
            position: Vec4::new(0.0, 0.0, 1.0, 0.0),
            color: Vec3::ONE,
            range: 0.0,
            spot: Vec4::ZERO,
        };
        let c = shade(Model::BlinnPhong, Vec3::Z, Vec3::Z, Vec3::ZERO, &[sun], &s).specular;
        let want = 0.5 * 16.0 * 0.25 * FRAC_1_PI;
        assert!((c - Vec3::splat(want)).abs().max_element() < 1e-5, "{c}");
    }
}
