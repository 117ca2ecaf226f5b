//! Heatmaps (`render --heatmap`, `shadeloom_core::heatmap`): the per-pixel cost counters equal
//! the counts the code makes (known in closed form here), and the error heatmap of a variant
//! against itself is zero while against a worse variant it is not. Rendered raw
//! (`Picture::Raw`) into the harness's float target, so the numbers are exact.

use super::*;
use shadeloom_core::builder::CostCounter;
use shadeloom_core::heatmap::{Picture, cost_graph, error_graph, with_nodes};
use shadeloom_techniques::parallax_offset::ParallaxOffset;
use shadeloom_techniques::reference::reference_graph;
use shadeloom_techniques::texture_sample::TextureSample;
use shadeloom_techniques::to_tangent_space::ToTangentSpace;
use std::sync::Arc;

const SIZE: u32 = 48;

/// Albedo read at the parallax-shifted uv: `color = albedo(px.uv)`.
fn parallax_material(node: ParallaxOffset, height: &str) -> Graph {
    let mut g = Graph::new("heatmap parallax");
    let map = texture_node(&mut g, "height", height, TextureDimension::D2);
    let albedo = texture_node(&mut g, "albedo", "@hm_albedo", TextureDimension::D2);
    let tts = g.add("tts", ToTangentSpace::new(1).unwrap());
    let p = g.add("px", node);
    g.connect(map, p, "map")
        .connect(tts.out("view"), p, "view")
        .set_param(p, "scale", 0.08)
        .set_param(p, "bias", 0.0);
    let s = g.add("base", TextureSample::new());
    g.connect(albedo, s, "texture")
        .connect(p.out("uv"), s, "uv");
    g.output("color", s.out("rgb"));
    g
}

/// The raw heatmap of `g` per pixel (every pixel is covered by the harness's quad).
fn values(r: &Renderer, h: &Harness, g: &Graph, res: &mut TextureResources) -> Vec<f32> {
    let m = gpu_material(r, g, res);
    let image = h.render(&m).expect("render");
    image.pixels().map(|p| p.0[0]).collect()
}

fn uploads(r: &Renderer, res: &mut TextureResources) {
    let zero = Image::from_fn(16, 16, |_| Vec4::new(0.0, 0.0, 0.0, 1.0));
    upload_image(r, res, "@hm_zero", &zero);
    let bumpy = Image::from_fn(64, 64, |uv| Vec4::new(height(uv), 0.0, 0.0, 1.0));
    upload_image(r, res, "@hm_height", &bumpy);
    // Stripes, so a shifted uv shows as another colour.
    let stripes = Image::from_fn(64, 64, |uv| {
        let s = 0.5 + 0.5 * (TAU * 6.0 * (uv.x + uv.y)).sin();
        Vec4::new(s, 1.0 - s, 0.5, 1.0)
    });
    upload_image(r, res, "@hm_albedo", &stripes);
}

#[test]
fn cost_heatmaps_count_every_lookup_and_loop_trip_exactly() {
    let Some(r) = test_renderer() else { return };
    let mut res = TextureResources::new(".");
    uploads(&r, &mut res);
    let h = Harness::new(&r, tilted_scene(SIZE)).unwrap();
    let n = (SIZE * SIZE) as usize;
    let mut count = |g: &Graph, counter| {
        let heat = cost_graph(g, counter, Picture::Raw).expect("a heatmap");
        values(&r, &h, &heat, &mut res)
    };
    let all = |v: &[f32], want: f32, what: &str| {
        assert_eq!(v.len(), n, "{what}: every pixel compared");
        let wrong = v.iter().filter(|x| **x != want).count();
        println!("heatmap | {what:<55} | want {want} | {wrong} of {n} pixels differ");
        assert_eq!(wrong, 0, "{what}: {:?}", &v[..8]);
    };
    // No loop: one lookup (the height) for offset limiting, one for the albedo.
    let plain = parallax_material(ParallaxOffset::offset_limiting(), "@hm_height");
    all(
        &count(&plain, CostCounter::Samples),
        2.0,
        "offset-limiting: lookups",
    );
    all(
        &count(&plain, CostCounter::LoopTrips),
        0.0,
        "offset-limiting: loop trips",
    );
    // A fixed count: 7 iterations of one lookup each.
    let iterative = parallax_material(ParallaxOffset::iterative(7).unwrap(), "@hm_height");
    all(
        &count(&iterative, CostCounter::LoopTrips),
        7.0,
        "iterative 7: loop trips",
    );
    all(
        &count(&iterative, CostCounter::Samples),
        8.0,
        "iterative 7: lookups",
    );
    // A steep march over a height of 0 descends every layer: 12 steps, then the test that
    // ends it (13 trips); one lookup before the loop, one per step, and the albedo.
    let steep = parallax_material(ParallaxOffset::steep(12).unwrap(), "@hm_zero");
    all(
        &count(&steep, CostCounter::LoopTrips),
        13.0,
        "steep 12 on height 0: loop trips",
    );
    all(
        &count(&steep, CostCounter::Samples),
        14.0,
        "steep 12 on height 0: lookups",
    );
    // Control: over a real height field the march stops early somewhere.
    let early = count(
        &parallax_material(ParallaxOffset::steep(12).unwrap(), "@hm_height"),
        CostCounter::LoopTrips,
    );
    assert!(
        early.iter().any(|t| *t < 13.0) && early.iter().all(|t| (1.0..=13.0).contains(t)),
        "a data-dependent march's trips vary within 1..=13"
    );
}

#[test]
fn error_heatmaps_are_zero_against_themselves_and_not_against_a_worse_variant() {
    let Some(r) = test_renderer() else { return };
    let mut res = TextureResources::new(".");
    uploads(&r, &mut res);
    let h = Harness::new(&r, tilted_scene(SIZE)).unwrap();
    let n = (SIZE * SIZE) as usize;
    let mut max_error = |g: &Graph, reference: &Graph, what: &str| {
        let heat = error_graph(g, reference, Picture::Raw).expect("a heatmap");
        let v = values(&r, &h, &heat, &mut res);
        assert_eq!(v.len(), n, "{what}: every pixel compared");
        let max = v.iter().copied().fold(0.0f32, f32::max);
        let mean = v.iter().map(|e| f64::from(*e)).sum::<f64>() / n as f64;
        let over = v.iter().filter(|e| **e > 0.05).count();
        println!(
            "heatmap | {what:<55} | max {max:.4} mean {mean:.5} | {over} of {n} pixels over 0.05"
        );
        (max, mean, over)
    };
    let good = parallax_material(ParallaxOffset::relief(32, 8).unwrap(), "@hm_height");
    let (max, _, _) = max_error(&good, &good, "relief 32+8 against itself");
    assert_eq!(max, 0.0);
    // Against the technique's reference (relief 256+16): within the sweep's error.
    let reference = reference_graph(&good);
    assert_eq!(reference.replaced.len(), 1, "{:?}", reference.replaced);
    // Where a stripe's edge moves by a fraction of a texel, a pixel or two change colour.
    let (max, mean, over) = max_error(&good, &reference.graph, "relief 32+8 against the reference");
    assert!(
        mean < 0.002 && over <= n / 200,
        "relief 32+8 is close to the height-field intersection: max {max}, mean {mean}, {over} pixels"
    );
    // Control: the lecture's offset limiting is far from it on this oblique view.
    let worse = with_nodes(
        &good,
        &[(
            "px".to_string(),
            Arc::new(ParallaxOffset::offset_limiting()) as _,
        )],
    );
    let (max, mean, over) = max_error(
        &worse,
        &reference_graph(&worse).graph,
        "offset-limiting against the reference",
    );
    assert!(
        max > 0.2 && over > n / 20,
        "offset limiting must show its error: max {max}, mean {mean}, {over} pixels"
    );
}

#[test]
fn sh_irradiance_error_is_measured_against_the_environments_brute_force_irradiance() {
    use shadeloom_techniques::precompute::irradiance::irradiance_cube_brute_force;
    use shadeloom_techniques::precompute::sh::project_equirect;
    use shadeloom_techniques::sh_eval::{ShEval, coefficients_param};
    let Some(r) = test_renderer() else { return };
    let mut res = TextureResources::new(".");
    let env = EquirectImage::from_fn(64, 32, env_radiance);
    upload_cube(
        &r,
        &mut res,
        "@irradiance",
        &irradiance_cube_brute_force(&env, 16, false),
    );
    let h = Harness::new(&r, wide_normals(SIZE, Mat3::IDENTITY, 0.3)).unwrap();
    let n = (SIZE * SIZE) as usize;
    let mut mean_error = |order: usize| {
        let sh = project_equirect(&env, order).expect("projection");
        let coeffs: Vec<Vec3> = sh
            .coeffs()
            .iter()
            .map(|c| Vec3::new(c[0] as f32, c[1] as f32, c[2] as f32))
            .collect();
        let mut g = Graph::new("sh from the environment");
        let s = g.add("sh", ShEval::irradiance(order).unwrap());
        g.set_param(s, "coefficients", coefficients_param(&coeffs));
        g.output("color", s.out("color"));
        let reference = reference_graph(&g);
        assert_eq!(reference.replaced.len(), 1, "{:?}", reference.replaced);
        let heat = error_graph(&g, &reference.graph, Picture::Raw).expect("a heatmap");
        let v = values(&r, &h, &heat, &mut res);
        assert_eq!(v.len(), n, "every pixel compared");
        assert!(v.iter().all(|e| e.is_finite()));
        let mean = v.iter().map(|e| f64::from(*e)).sum::<f64>() / n as f64;
        let max = v.iter().copied().fold(0.0f32, f32::max);
        println!(
            "heatmap | SH order {order} against brute-force irradiance | mean {mean:.4} | max {max:.4}"
        );
        (mean, max)
    };
    let (l2_mean, l2_max) = mean_error(2);
    let (l1_mean, _) = mean_error(1);
    // SH9 is close to the convolution but not equal to it (the lobe's higher bands are cut);
    // the control: L1 (4 coefficients) is further away.
    assert!(
        l2_max > 0.0 && l2_mean < 0.1,
        "SH9: mean {l2_mean}, max {l2_max}"
    );
    assert!(
        l1_mean > 1.5 * l2_mean,
        "L1 {l1_mean} must be worse than L2 {l2_mean}"
    );
}
