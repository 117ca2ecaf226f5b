//! texture-sample: float, sRGB and unorm 8-bit maps, explicit lod and gradients against the
//! bilinear CPU reference.

use super::*;
use shadeloom_techniques::texture_sample::TextureSample;

#[test]
fn texture_sample_matches_the_bilinear_reference() {
    let Some(r) = test_renderer() else { return };
    let mut res = TextureResources::new(".");
    // Smooth float texture and a hashed (every texel independent) sRGB 8-bit one.
    let smooth = Image::from_fn(32, 16, |uv| {
        Vec4::new(
            0.5 + 0.5 * (TAU * uv.x).sin(),
            0.5 + 0.5 * (TAU * 2.0 * uv.y).cos(),
            uv.x * uv.y,
            0.25 + 0.5 * uv.y,
        )
    });
    upload_image(&r, &mut res, "@gvc_smooth", &smooth);
    let bytes: Vec<u8> = (0..32 * 32 * 4).map(|i| (hash(i) * 256.0) as u8).collect();
    let noisy = upload_unorm8(
        &r,
        &mut res,
        "@gvc_noise_srgb",
        (32, 32),
        bytes.clone(),
        true,
    );
    // lavapipe snaps filtered Rgba8Unorm results to the 1/255 grid: up to 1.27/255 off the
    // exact bilinear value, inside the 2/255 bound.
    let noisy_unorm = upload_unorm8(&r, &mut res, "@gvc_noise_unorm", (32, 32), bytes, false);
    // Two levels with unrelated content, so an explicit lod 1 proves which level is read.
    let level0: Vec<f32> = (0..16 * 16 * 4).map(|i| hash(1000 + i)).collect();
    let level1: Vec<f32> = (0..8 * 8 * 4).map(|i| hash(5000 + i)).collect();
    let lv1 = Image {
        width: 8,
        height: 8,
        texels: level1.chunks(4).map(|c| Vec4::from_slice(c)).collect(),
    };
    let data = TextureData::new(
        16,
        16,
        1,
        2,
        false,
        Texels::Float([level0, level1].concat()),
    )
    .unwrap();
    res.insert(
        "@gvc_two_levels",
        r.upload_texture(&data, "two levels").unwrap(),
    );

    let mut scene = HarnessScene::new(48, 48);
    // uv over [-0.35, 1.45] x [-0.2, 1.3] with some shear: repeat addressing on both sides.
    scene.uv0 = Affine {
        origin: Vec2::new(0.55, 0.55),
        dx: Vec2::new(0.9, 0.1),
        dy: Vec2::new(0.05, -0.75),
    };
    let h = Harness::new(&r, scene).unwrap();
    let build = |node: TextureSample, src: &str, lod: Option<f32>| {
        let mut g = Graph::new("texture-sample");
        let t = texture_node(&mut g, "tex", src, TextureDimension::D2);
        let s = g.add("ts", node);
        g.connect(t, s, "texture");
        if let Some(l) = lod {
            g.connect(l, s, "lod");
        }
        g.output("color", s.out("rgba"));
        g
    };
    let m = gpu_material(
        &r,
        &build(TextureSample::new(), "@gvc_smooth", None),
        &mut res,
    );
    case("texture-sample float auto-lod", &h, &m, LDR, |p| {
        Some(smooth.sample(p.uv0))
    });
    let m = gpu_material(
        &r,
        &build(TextureSample::new(), "@gvc_noise_srgb", None),
        &mut res,
    );
    case("texture-sample srgb8 (hashed texels)", &h, &m, LDR, |p| {
        Some(noisy.sample(p.uv0))
    });
    let m = gpu_material(
        &r,
        &build(TextureSample::new(), "@gvc_noise_unorm", None),
        &mut res,
    );
    case("texture-sample unorm8 (hashed texels)", &h, &m, LDR, |p| {
        Some(noisy_unorm.sample(p.uv0))
    });
    let m = gpu_material(
        &r,
        &build(TextureSample::explicit_lod(), "@gvc_two_levels", Some(1.0)),
        &mut res,
    );
    case("texture-sample explicit lod 1", &h, &m, LDR, |p| {
        Some(lv1.sample(p.uv0))
    });
    let m = gpu_material(
        &r,
        &build(TextureSample::grad(), "@gvc_smooth", None),
        &mut res,
    );
    case("texture-sample grad", &h, &m, LDR, |p| {
        Some(smooth.sample(p.uv0))
    });
}
