use super::reference::*;
use super::*;
use glam::{Vec2, Vec3};
use shadeloom_core::Options;
use shadeloom_core::probe::validate_node;
use std::sync::Arc;

/// Directional albedo of the lights' BRDF, integral over the light hemisphere of f cos:
/// half the samples from GGX's `D (N.h)`, half cosine-weighted, balance heuristic.
fn albedo(s: &Surface) -> Vec3 {
    let n = 1u32 << 15;
    let r = f64::from(s.roughness.max(MIN_ROUGHNESS));
    let alpha = r * r;
    let a2 = (alpha * alpha) as f32;
    let v = s.v;
    let (t, b) = (Vec3::X, Vec3::Y);
    let pdf = |l: Vec3| {
        let h = (l + v).normalize();
        let noh = h.z.max(0.0);
        let voh = v.dot(h).max(1e-6);
        0.5 * distribution(noh, a2) * noh / (4.0 * voh)
            + 0.5 * l.z.max(0.0) * std::f32::consts::FRAC_1_PI
    };
    let mut sum = glam::DVec3::ZERO;
    for i in 0..n {
        let u1 = (f64::from(i) + 0.5) / f64::from(n);
        let u2 = f64::from(i.reverse_bits()) / 4_294_967_296.0;
        for l in [
            {
                let h = crate::precompute::ggx::sample_ggx(u2, u1, alpha).as_vec3();
                let h = t * h.x + b * h.y + Vec3::Z * h.z;
                2.0 * v.dot(h) * h - v
            },
            {
                let (rr, phi) = (u1.sqrt() as f32, (std::f64::consts::TAU * u2) as f32);
                Vec3::new(
                    rr * phi.cos(),
                    rr * phi.sin(),
                    (1.0 - u1).max(0.0).sqrt() as f32,
                )
            },
        ] {
            if l.z <= 0.0 {
                continue;
            }
            let p = pdf(l);
            if p > 0.0 {
                sum += (brdf_cos(s, l) / p).as_dvec3();
            }
        }
    }
    (sum / (2.0 * f64::from(n))).as_vec3()
}

fn view_at(deg: f32) -> Vec3 {
    let t = deg.to_radians();
    Vec3::new(t.sin(), 0.0, t.cos())
}

#[test]
fn energy_is_bounded_for_white_materials() {
    let fresnel = |deg: f32| 0.04 + 0.96 * (1.0 - deg.to_radians().cos()).powi(5);
    for metallic in [0.0f32, 0.5, 1.0] {
        for roughness in [0.0f32, 0.2, 0.5, 1.0] {
            for deg in [0.0f32, 45.0, 80.0, 89.9] {
                let m = Material {
                    metallic,
                    roughness,
                    ..Material::default()
                };
                let s = surface(Vec3::Z, view_at(deg), &m);
                let a = albedo(&s);
                println!("metallic {metallic} roughness {roughness} view {deg}: albedo {a}");
                // Single-scattering GGX loses energy, never gains it (within the estimator's
                // noise): metals stay <= 1. glTF's mix weights the diffuse lobe by 1 - F(V.H),
                // not 1 - F(N.V), so a dielectric gains up to F(N.V) - F0 at grazing views
                // (1.35 at 80 degrees, roughness 0).
                let bound = 1.01 + (1.0 - metallic) * (fresnel(deg) - 0.04);
                assert!(
                    a.max_element() <= bound,
                    "{metallic} {roughness} {deg}: {a}"
                );
                assert!(a.min_element() >= 0.0);
            }
        }
    }
    // A white rough dielectric seen head-on reflects most of the light (Lambert ~0.96).
    let s = surface(
        Vec3::Z,
        Vec3::Z,
        &Material {
            metallic: 0.0,
            roughness: 1.0,
            ..Material::default()
        },
    );
    assert!(albedo(&s).x > 0.9);
}

#[test]
fn ggx_distribution_is_normalized() {
    // integral of D(h) (n.h) dw_h = 1 for every alpha.
    for r in [0.1f32, 0.3, 0.6, 1.0] {
        let a2 = r.powi(4);
        let nt = 20000;
        let dt = std::f64::consts::FRAC_PI_2 / nt as f64;
        let mut sum = 0.0f64;
        for i in 0..nt {
            let t = (i as f64 + 0.5) * dt;
            let d = distribution(t.cos() as f32, a2) as f64;
            sum += d * t.cos() * t.sin() * dt * std::f64::consts::TAU;
        }
        assert!((sum - 1.0).abs() < 2e-3, "r {r}: {sum}");
    }
}

#[test]
fn metallic_and_dielectric_limits() {
    let base = Vec3::new(0.8, 0.4, 0.2);
    let metal = surface(
        Vec3::Z,
        Vec3::Z,
        &Material {
            base_color: base,
            metallic: 1.0,
            roughness: 0.5,
            ..Material::default()
        },
    );
    assert_eq!(metal.c_diff, Vec3::ZERO);
    assert!((metal.f0 - base).abs().max_element() < 1e-6);
    let dielectric = surface(
        Vec3::Z,
        Vec3::Z,
        &Material {
            base_color: base,
            metallic: 0.0,
            roughness: 0.5,
            ..Material::default()
        },
    );
    assert_eq!(dielectric.f0, Vec3::splat(0.04));
    assert_eq!(dielectric.c_diff, base);
    // Reciprocity: f(l, v) = f(v, l), so brdf_cos / N.L is symmetric.
    let (l, v) = (view_at(30.0), Vec3::new(-0.3, 0.4, 0.866).normalize());
    for m in [metal, dielectric] {
        let a = brdf_cos(&Surface { v, nov: v.z, ..m }, l) / l.z;
        let b = brdf_cos(
            &Surface {
                v: l,
                nov: l.z,
                ..m
            },
            v,
        ) / v.z;
        assert!(
            (a - b).abs().max_element() < 1e-4 * b.max_element(),
            "{a} {b}"
        );
    }
}

#[test]
fn point_lights_fall_off_with_the_inverse_square_and_the_range_window() {
    let p = Vec3::ZERO;
    let near = Light::point(Vec3::new(0.0, 0.0, 1.0), Vec3::ONE, 0.0);
    let far = Light::point(Vec3::new(0.0, 0.0, 2.0), Vec3::ONE, 0.0);
    let (l, a) = light_at(&near, p);
    assert_eq!(l, Vec3::Z);
    assert!((a - 1.0).abs() < 1e-6);
    assert!((light_at(&far, p).1 - 0.25).abs() < 1e-6);
    // KHR_lights_punctual's window: 1 - (d/range)^4, squared; zero at and past the range.
    let ranged = Light::point(Vec3::new(0.0, 0.0, 2.0), Vec3::ONE, 4.0);
    let w = (1.0f32 - (0.5f32).powi(4)).powi(2);
    assert!((light_at(&ranged, p).1 - 0.25 * w).abs() < 1e-6);
    let past = Light::point(Vec3::new(0.0, 0.0, 5.0), Vec3::ONE, 4.0);
    assert_eq!(light_at(&past, p).1, 0.0);
    // A light at the surface stays finite (the d^2 floor); directional lights do not fall off.
    let on = Light::point(p, Vec3::ONE, 0.0);
    assert!(light_at(&on, p).1.is_finite());
    let sun = Light::directional(Vec3::new(0.0, 0.0, 100.0), Vec3::ONE);
    assert_eq!(light_at(&sun, p), (Vec3::Z, 1.0));
}

#[test]
fn hard_cases_stay_finite_and_bounded() {
    let vs = [
        Vec3::Z,
        Vec3::new(1.0, 0.0, 1e-7),
        Vec3::new(1.0, 0.0, -1e-7),
        Vec3::new(0.0, -1.0, 0.0),
        Vec3::ZERO,
        Vec3::new(3e19, -1e19, 2e19),
    ];
    let sun = 1e5f32;
    for n in vs {
        for v in vs {
            for l in vs {
                for roughness in [0.0f32, 1e-6, 0.5, 1.0, -1.0, 2.0, f32::NAN] {
                    for metallic in [0.0f32, 1.0, f32::NAN] {
                        let m = Material {
                            base_color: Vec3::new(1.0, 0.5, 0.0),
                            metallic,
                            roughness,
                            occlusion: 0.5,
                            emissive: Vec3::ZERO,
                        };
                        let lights = [
                            Light::directional(l, Vec3::splat(sun)),
                            Light::point(Vec3::new(0.1, 0.2, 0.3), Vec3::ONE, 1.0),
                        ];
                        let ibl = Ibl {
                            irradiance: Some(Vec3::splat(3.0)),
                            prefiltered: Some(Vec3::splat(sun)),
                            dfg: None,
                        };
                        let out = shade(n, v, Vec3::ZERO, &lights, &m, &ibl);
                        assert!(
                            out.color.is_finite() && out.color.min_element() >= 0.0,
                            "n {n} v {v} l {l} r {roughness} m {metallic}: {out:?}"
                        );
                        // The sun's radiance is at most E * max(f cos) <= E max(D) max(Vis):
                        // D <= 1 / (pi a^2), Vis <= 0.5 / (N.V sqrt(a^2)), N.V >= 1e-4.
                        let a2 = MIN_ROUGHNESS.powi(4);
                        let peak = 1.0 / (std::f32::consts::PI * a2) * 0.5 / (MIN_NOV * a2.sqrt());
                        assert!(out.direct.max_element() <= sun * peak * 1.01 + 1e4);
                        // The IBL is at most the prefiltered radiance (the fit's A + B <= 1.05)
                        // plus the diffuse term.
                        assert!(out.indirect.max_element() <= 0.5 * (sun * 1.05 + 3.0));
                    }
                }
            }
        }
    }
}

#[test]
fn grazing_views_do_not_blow_up_the_specular() {
    let m = Material {
        metallic: 1.0,
        roughness: 0.0,
        ..Material::default()
    };
    let l = view_at(60.0);
    let mut last = 0.0f32;
    for z in [0.5f32, 0.1, 1e-2, 1e-4, 1e-7, 0.0, -0.1] {
        let v = Vec3::new(-1.0, 0.0, z).normalize();
        let s = surface(Vec3::Z, v, &m);
        let c = brdf_cos(&s, l);
        assert!(c.is_finite() && c.max_element() < 1e3, "{z}: {c}");
        last = c.x;
    }
    assert!(last.is_finite());
}

/// Brute-force split-sum DFG (A, B) at (N.V, r) with the node's visibility.
fn dfg_brute(nov: f32, r: f32) -> Vec2 {
    crate::precompute::ggx::dfg_texel(nov, r, 4096)
}

#[test]
fn dfg_fit_and_lut_against_the_integral() {
    let lut = crate::precompute::ggx::dfg_lut(64, 512);
    let mut worst_fit = 0.0f32;
    let mut worst_lut = 0.0f32;
    for i in 0..10 {
        for j in 0..10 {
            let (nov, r) = (0.05 + 0.1 * i as f32, 0.05 + 0.1 * j as f32);
            let truth = dfg_brute(nov, r);
            let fit = dfg_analytic(nov, r);
            let uv = dfg_lut_uv(nov, r, 64);
            let got = lut.sample(uv);
            let e_fit = (fit - truth).abs().max_element();
            let e_lut = (Vec2::new(got.x, got.y) - truth).abs().max_element();
            worst_fit = worst_fit.max(e_fit);
            worst_lut = worst_lut.max(e_lut);
        }
    }
    println!("DFG max abs error: analytic fit {worst_fit:.4}, 64x64 LUT {worst_lut:.4}");
    // Measured: 0.3419 (the fit, made for UE4's separable Schlick-Smith, at grazing rough
    // views) and 0.0355 (bilinear between texels at N.V = 0.05, where A bends fastest).
    assert!(worst_lut < 0.04, "{worst_lut}");
    assert!(worst_fit < 0.35, "{worst_fit}");
    assert!(worst_lut < worst_fit);
    // A mirror reflects everything: A + B = 1 at r = 0.
    let m = dfg_brute(0.7, 0.0);
    assert!((m.x + m.y - 1.0).abs() < 1e-3, "{m}");
}

#[test]
fn every_variant_validates_standalone() {
    for lights in 0..=4 {
        for diffuse in [DiffuseIbl::None, DiffuseIbl::Cube, DiffuseIbl::Sh9] {
            for specular in [false, true] {
                for dfg in [Dfg::Analytic, Dfg::Lut] {
                    let node = Pbr::new()
                        .lights(lights)
                        .unwrap()
                        .with_diffuse(diffuse)
                        .with_specular(specular)
                        .with_dfg(dfg);
                    validate_node(Arc::new(node)).unwrap_or_else(|e| panic!("{node:?}: {e}"));
                    let r = crate::registry();
                    assert_eq!(
                        r.create(KIND, &node.options()).unwrap().options(),
                        node.options()
                    );
                }
            }
        }
    }
    assert_eq!(Pbr::new().lights(5), Err(PbrError::LightCount(5)));
    let r = crate::registry();
    for bad in [
        Options::new().with("lights", 5u32),
        Options::new().with("diffuse", "sh3"),
        Options::new().with("dfg", "fit"),
        Options::new().with("light", 1u32),
    ] {
        assert!(r.create(KIND, &bad).is_err(), "{bad:?}");
    }
}

#[test]
fn lod_follows_perceptual_roughness() {
    let m = Material {
        roughness: 0.4,
        ..Material::default()
    };
    let s = surface(Vec3::Z, Vec3::Z, &m);
    assert!((lod(&s, 5.0) - 2.0).abs() < 1e-6);
    assert_eq!(reflected(&s), Vec3::Z);
}
