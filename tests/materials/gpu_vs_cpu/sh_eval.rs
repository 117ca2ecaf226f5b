//! sh-eval: orders, axes and clamp against the CPU reference, the hard cases (zero / huge
//! normals, an HDR sun's ringing).

use super::*;
use shadeloom_techniques::precompute::sh::ShCoefficients;
use shadeloom_techniques::sh_eval::{ShAxes, ShEval, UFFIZI, coefficients_param};

fn sh_graph(node: ShEval, coeffs: &[Vec3], scale: f32) -> Graph {
    let mut g = Graph::new("sh");
    let s = g.add("sh", node);
    g.set_param(s, "coefficients", coefficients_param(coeffs))
        .set_param(s, "scale", scale);
    g.output("color", s.out("color"));
    g
}

#[test]
fn sh_eval_matches_reference_for_orders_axes_and_clamp() {
    let Some(r) = test_renderer() else { return };
    let mut res = TextureResources::new(".");
    let uffizi: Vec<Vec3> = UFFIZI.iter().map(|c| rgb(*c)).collect();
    // A sun of the bundled HDRIs' strength (~34000) from world +X; normals reach 134 degrees
    // from it, past the ringing minimum at 122 degrees.
    let sun_dir = Vec3::new(1.0, 0.15, 0.1).normalize();
    let sun = ShCoefficients::directional(2, sun_dir, [34000.0, 30000.0, 26000.0])
        .unwrap()
        .sh9()
        .to_vec();
    let rot = Mat3::from_axis_angle(Vec3::Y, -std::f32::consts::FRAC_PI_2);
    let h_up = Harness::new(&r, wide_normals(48, Mat3::IDENTITY, 0.2)).unwrap();
    // +Z -> -X: normals around -X, away from the sun.
    let h_back = Harness::new(&r, wide_normals(48, rot, 0.2)).unwrap();
    // With scale 1/pi the sun's E peaks near 34000; the f32 sums of terms that large cancel to
    // ~1e-6 of them (measured ~4e-5 relative), so errors are relative above 1e-3 of the peak.
    let sun_bound = Bound::Rel {
        floor: 34.0,
        max: 2.0 / 255.0,
        mean: 0.5 / 255.0,
    };
    let cases: Vec<(&str, ShEval, Vec<Vec3>, f32, Bound)> = vec![
        (
            "order 1 y-up (uffizi bands 0-1)",
            ShEval::irradiance(1).unwrap(),
            uffizi[..4].to_vec(),
            1.0,
            LDR,
        ),
        (
            "order 1 direct",
            ShEval::irradiance(1).unwrap().with_axes(ShAxes::Direct),
            uffizi[..4].to_vec(),
            FRAC_1_PI,
            LDR,
        ),
        (
            "order 2 lecture (uffizi, direct)",
            ShEval::lecture(),
            uffizi.clone(),
            1.0,
            LDR,
        ),
        (
            "order 2 y-up clamp",
            ShEval::irradiance(2).unwrap().with_clamp(true),
            uffizi.clone(),
            1.0,
            LDR,
        ),
        (
            "order 2 y-up HDR sun, no clamp",
            ShEval::irradiance(2).unwrap(),
            sun.clone(),
            FRAC_1_PI,
            sun_bound,
        ),
        (
            "order 2 y-up HDR sun, clamp",
            ShEval::irradiance(2).unwrap().with_clamp(true),
            sun.clone(),
            FRAC_1_PI,
            sun_bound,
        ),
    ];
    for (name, node, coeffs, scale, bound) in cases {
        let m = gpu_material(&r, &sh_graph(node, &coeffs, scale), &mut res);
        for (side, h) in [("front", &h_up), ("back", &h_back)] {
            case(&format!("sh-eval {name} {side}"), h, &m, bound, |p| {
                Some(
                    node.reference(&coeffs, p.normal, scale)
                        .unwrap()
                        .extend(1.0),
                )
            });
        }
    }
}

/// Zero / huge / denormal normals: finite, and the reference.
#[test]
fn sh_eval_hard_normals_render_finite_and_match_the_reference() {
    let Some(r) = test_renderer() else { return };
    let mut res = TextureResources::new(".");
    let h = Harness::new(&r, tilted_scene(16)).unwrap();
    let sh_default = {
        let mut c = vec![Vec3::ZERO; 9];
        c[0] = Vec3::splat(2.0 / std::f32::consts::PI.sqrt());
        c
    };
    let mut g = Graph::new("sh-hard");
    let n = uniform(&mut g, "n", ValueType::Vec3, vec![0.0, 0.0, 1.0]);
    let e = g.add("sh", ShEval::lecture());
    g.connect(n, e, "normal")
        .set_param(e, "coefficients", coefficients_param(&sh_default));
    g.output("color", e.out("color"));
    let mut m = gpu_material(&r, &g, &mut res);
    hard_vector_cases(&h, "sh-eval", &mut m, false, |n, _| {
        Some(ShEval::lecture().reference(&sh_default, n, 1.0).unwrap())
    });
}

/// An HDR sun without clamp rings negative behind the sun and stays finite; clamp removes it.
#[test]
fn sh_eval_hdr_sun_rings_without_clamp_and_not_with_it() {
    let Some(r) = test_renderer() else { return };
    let mut res = TextureResources::new(".");

    let sun = ShCoefficients::directional(2, Vec3::X, [34000.0; 3])
        .unwrap()
        .sh9();
    let h_wide = Harness::new(&r, wide_normals(32, Mat3::IDENTITY, 0.05)).unwrap();
    for clamp in [false, true] {
        let m = gpu_material(
            &r,
            &sh_graph(ShEval::irradiance(2).unwrap().with_clamp(clamp), &sun, 1.0),
            &mut res,
        );
        let px = finite(&format!("sh-eval HDR sun clamp={clamp}"), &h_wide, &m);
        let min = px
            .iter()
            .map(|p| p.x.min(p.y).min(p.z))
            .fold(f32::MAX, f32::min);
        let max = px
            .iter()
            .map(|p| p.x.max(p.y).max(p.z))
            .fold(f32::MIN, f32::max);
        println!(
            "gpu_vs_cpu | hard: sh-eval HDR sun clamp={clamp:<5}                    | min {min:.1} max {max:.1}"
        );
        if clamp {
            assert!(min >= 0.0, "{min}");
        } else {
            assert!(min < -0.01 * max, "ringing must show: min {min}, max {max}");
        }
    }
}
