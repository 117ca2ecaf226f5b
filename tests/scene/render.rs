//! On the GPU (lavapipe in CI): where the folded part had no effect, the specialized material
//! renders what the unspecialized one renders; each control folds a part that did matter and
//! shows the comparison fails.

use super::*;
use glam::{Vec2, Vec3, Vec4};
use shadeloom_assets::texture::TextureData;
use shadeloom_core::std_nodes::{Combine, Split, Texture};
use shadeloom_core::{ColorSpace, Options, TextureDimension, ValueType};
use shadeloom_wgpu::harness::{Affine, Comparison, Harness, HarnessScene, compare_image};
use shadeloom_wgpu::{GpuMaterial, Light, Renderer, TextureResources, test_renderer};

const SIZE: u32 = 48;

fn render(
    h: &Harness,
    r: &Renderer,
    res: &mut TextureResources,
    m: &CompiledMaterial,
) -> image::Rgba32FImage {
    let gpu = GpuMaterial::from_compiled(r, m, res).unwrap_or_else(|e| panic!("{}: {e}", m.name));
    h.render(&gpu).expect("render")
}

/// `a` against `b` pixel by pixel, every pixel compared.
fn same(h: &Harness, a: &image::Rgba32FImage, b: &image::Rgba32FImage) -> Comparison {
    let cmp = compare_image(h.scene(), a, |p| {
        Some(Vec4::from_array(b.get_pixel(p.pixel.0, p.pixel.1).0))
    });
    assert_eq!(cmp.compared, (SIZE * SIZE) as usize, "every pixel compared");
    cmp
}

fn quad() -> HarnessScene {
    let mut s = HarnessScene::new(SIZE, SIZE);
    // Occlusion from -0.3 to 1.3 across the quad (clamped by the node): AO that matters.
    s.occlusion = Affine {
        origin: 0.5,
        dx: 0.8,
        dy: 0.3,
    };
    s
}

#[test]
fn folded_ao_renders_as_the_unspecialized_material() {
    let Some(r) = test_renderer() else { return };
    let h = Harness::new(&r, quad()).expect("harness");
    let mut res = TextureResources::new(".");
    let ao = |strength: f32| {
        let mut g = Graph::new("ao");
        let a = g.add_arc(
            "ao",
            shadeloom_techniques::registry()
                .create("ao-modulate", &Options::new())
                .expect("ao"),
        );
        g.connect([0.6f32, 0.5, 0.4], a, "ambient")
            .connect([0.1f32, 0.05, 0.02], a, "direct")
            .set_param(a, "strength", strength);
        g.output("color", a.out("color"));
        g
    };
    let fold = scene(r#"Scene(constants: { "ao.strength": Material })"#);
    let off = ao(0.0);
    let full = compile(&off, &Scene::default());
    let folded = compile(&off, &fold);
    assert!(!notes(&folded, "ao", shadeloom_core::DiagnosticKind::Fold).is_empty());
    same(
        &h,
        &render(&h, &r, &mut res, &full),
        &render(&h, &r, &mut res, &folded),
    )
    .check(1e-6, 1e-7)
    .expect("strength 0: the identity renders the same");
    // Control: with strength 1 the AO darkens; forcing the identity on it must be caught.
    let on = ao(1.0);
    let wrong = compile(
        &on,
        &scene(r#"Scene(constants: { "ao.strength": Value([0.0]) })"#),
    );
    let cmp = same(
        &h,
        &render(&h, &r, &mut res, &compile(&on, &Scene::default())),
        &render(&h, &r, &mut res, &wrong),
    );
    assert!(
        cmp.check(1e-6, 1e-7).is_err() && cmp.max_abs > 0.3,
        "{cmp:?}"
    );
}

/// `color = (uv.x, uv.y, 0)` of a parallax-offset (occlusion) over an analytic height map.
fn parallax(scale: f32, bias: f32) -> Graph {
    parallax_variant(
        &Options::new()
            .with("variant", "occlusion")
            .with("min_layers", 8u32)
            .with("max_layers", 16u32),
        scale,
        bias,
    )
}

/// [`parallax`] with the node's options `variant`.
fn parallax_variant(variant: &Options, scale: f32, bias: f32) -> Graph {
    let mut g = Graph::new("parallax");
    let t = g.add(
        "height",
        Texture::new("@scene_height", TextureDimension::D2, ColorSpace::Linear),
    );
    let p = g.add_arc(
        "pom",
        shadeloom_techniques::registry()
            .create("parallax-offset", variant)
            .expect("parallax"),
    );
    g.connect(t, p, "map")
        .connect([0.45f32, 0.3, 0.8], p, "view")
        .set_param(p, "scale", scale)
        .set_param(p, "bias", bias);
    let s = g.add(
        "split",
        Split {
            ty: ValueType::Vec2,
        },
    );
    g.connect(p.out("uv"), s, "in");
    let c = g.add(
        "combine",
        Combine {
            ty: ValueType::Vec3,
        },
    );
    g.connect(s.out("x"), c, "x")
        .connect(s.out("y"), c, "y")
        .connect(0.0f32, c, "z");
    g.output("color", c);
    g
}

#[test]
fn folded_parallax_renders_as_the_unspecialized_material() {
    let Some(r) = test_renderer() else { return };
    let h = Harness::new(&r, quad()).expect("harness");
    let mut res = TextureResources::new(".");
    let n = 32usize;
    let texels: Vec<f32> = (0..n * n)
        .flat_map(|i| {
            let (x, y) = ((i % n) as f32 / n as f32, (i / n) as f32 / n as f32);
            let v = 0.5 + 0.25 * (6.0 * x).sin() + 0.25 * (5.0 * y).cos();
            [v, v, v, 1.0]
        })
        .collect();
    let data = TextureData::from_rgba32f(n as u32, n as u32, texels).expect("data");
    res.insert(
        "@scene_height",
        r.upload_texture(&data, "@scene_height").expect("upload"),
    );
    let flat = parallax(0.0, 0.0);
    let fold = scene(r#"Scene(constants: { "pom.scale": Material, "pom.bias": Material })"#);
    let folded = compile(&flat, &fold);
    assert_eq!(texture_bindings(&folded), 0);
    same(
        &h,
        &render(&h, &r, &mut res, &compile(&flat, &Scene::default())),
        &render(&h, &r, &mut res, &folded),
    )
    .check(1e-6, 1e-7)
    .expect("zero relief: the passthrough renders the same");
    // Zero scale with a bias: a flat plane below the polygon; each variant's closed-form shift
    // renders as its search over the height map does.
    let fold = scene(r#"Scene(constants: { "pom.scale": Material, "pom.bias": Material })"#);
    for variant in [
        Options::new().with("variant", "offset-limiting"),
        Options::new().with("variant", "kaneko"),
        // Few steps: the (1 - v.z)^n left of the plane is then far above the tolerance.
        Options::new()
            .with("variant", "iterative")
            .with("steps", 2u32),
        Options::new()
            .with("variant", "steep")
            .with("layers", 12u32),
        Options::new()
            .with("variant", "occlusion")
            .with("min_layers", 8u32)
            .with("max_layers", 16u32),
        Options::new()
            .with("variant", "relief")
            .with("linear_steps", 10u32)
            .with("binary_steps", 4u32),
    ] {
        let g = parallax_variant(&variant, 0.0, 0.03);
        let folded = compile(&g, &fold);
        assert_eq!(texture_bindings(&folded), 0, "{variant:?}");
        let unfolded = render(&h, &r, &mut res, &compile(&g, &Scene::default()));
        let cmp = same(&h, &unfolded, &render(&h, &r, &mut res, &folded));
        cmp.check(2e-6, 1e-6)
            .unwrap_or_else(|e| panic!("{variant:?}: the flat shift differs: {e}"));
        // Control: the shift left out (the passthrough of scale = bias = 0) is visible.
        let none = compile(
            &g,
            &scene(r#"Scene(constants: { "pom.scale": Value([0.0]), "pom.bias": Value([0.0]) })"#),
        );
        let cmp = same(&h, &unfolded, &render(&h, &r, &mut res, &none));
        assert!(cmp.max_abs > 0.01, "{variant:?}: {cmp:?}");
    }
    // Control: a real relief folded away (constants forced to 0) moves the UV visibly.
    let relief = parallax(0.06, 0.03);
    let wrong = compile(
        &relief,
        &scene(r#"Scene(constants: { "pom.scale": Value([0.0]), "pom.bias": Value([0.0]) })"#),
    );
    let cmp = same(
        &h,
        &render(&h, &r, &mut res, &compile(&relief, &Scene::default())),
        &render(&h, &r, &mut res, &wrong),
    );
    assert!(
        cmp.check(1e-6, 1e-7).is_err() && cmp.max_abs > 0.01,
        "{cmp:?}"
    );
    let _ = (Vec2::ZERO, Vec3::ZERO);
}

#[test]
fn lights_folded_out_render_as_the_unspecialized_material() {
    let Some(r) = test_renderer() else { return };
    let mut res = TextureResources::new(".");
    let mut g = Graph::new("two lights");
    let lit = g.add_arc(
        "lit",
        shadeloom_techniques::registry()
            .create("blinn-phong", &Options::new().with("lights", 2u32))
            .expect("blinn-phong"),
    );
    g.connect([0.8f32, 0.6, 0.4], lit, "base_color");
    g.output("color", lit.out("color"));
    let one = scene("Scene(lights: [Directional])");
    // The harness's one light: slot 1 is empty (zero colour), so dropping it changes nothing.
    let h = Harness::new(&r, quad()).expect("harness");
    let folded = compile(&g, &one);
    same(
        &h,
        &render(&h, &r, &mut res, &compile(&g, &Scene::default())),
        &render(&h, &r, &mut res, &folded),
    )
    .check(1e-6, 1e-7)
    .expect("an empty light slot contributes nothing");
    // Control: a second real light, which the folded material ignores.
    let mut two = quad();
    two.lights = vec![
        Light::directional(Vec3::Z, Vec3::ONE),
        Light::directional(Vec3::new(0.6, 0.3, 0.75), Vec3::splat(0.8)),
    ];
    let h = Harness::new(&r, two).expect("harness");
    let cmp = same(
        &h,
        &render(&h, &r, &mut res, &compile(&g, &Scene::default())),
        &render(&h, &r, &mut res, &folded),
    );
    assert!(
        cmp.check(1e-6, 1e-7).is_err() && cmp.max_abs > 0.1,
        "{cmp:?}"
    );

    // Light kinds: a light the scene calls directional or point keeps only that kind's term
    // (no `position * w`), fewer instructions, the same picture for that kind of light.
    let mut kinds = quad();
    kinds.lights = vec![
        Light::directional(Vec3::new(0.3, 0.5, 0.8), Vec3::ONE),
        Light::point(Vec3::new(-0.4, 0.3, 0.9), Vec3::splat(0.7)),
    ];
    let h = Harness::new(&r, kinds).expect("harness");
    let unknown = compile(&g, &Scene::default());
    let right = compile(&g, &scene("Scene(lights: [Directional, Point])"));
    let expressions = |m: &shadeloom_core::CompiledMaterial| -> usize {
        (m.module.entry_points.iter())
            .map(|e| e.function.expressions.len())
            .sum()
    };
    assert!(
        expressions(&right) < expressions(&unknown),
        "{} vs {}",
        expressions(&right),
        expressions(&unknown)
    );
    let reference = render(&h, &r, &mut res, &unknown);
    same(&h, &reference, &render(&h, &r, &mut res, &right))
        .check(1e-6, 1e-7)
        .expect("lights of the declared kinds render as the general form");
    // Control: the kinds swapped, which the shader now believes.
    let wrong = compile(&g, &scene("Scene(lights: [Point, Directional])"));
    let cmp = same(&h, &reference, &render(&h, &r, &mut res, &wrong));
    assert!(cmp.max_abs > 0.05, "{cmp:?}");
}
