//! parallax-offset: every variant against the CPU reference on oblique and grazing views,
//! the hard cases and a wrong reference.

use super::*;
use shadeloom_techniques::parallax_offset::{self, ParallaxOffset};
use shadeloom_techniques::perturb_normal::reference as nref;
use shadeloom_techniques::to_tangent_space::ToTangentSpace;

const PARALLAX_SCALE: f32 = 0.08;
const PARALLAX_BIAS: f32 = 0.04;

fn parallax_variants() -> Vec<ParallaxOffset> {
    vec![
        ParallaxOffset::offset_limiting(),
        ParallaxOffset::kaneko(),
        ParallaxOffset::iterative(4).unwrap(),
        ParallaxOffset::steep(16).unwrap(),
        ParallaxOffset::occlusion(8, 32).unwrap(),
        ParallaxOffset::relief(16, 6).unwrap(),
    ]
}

fn variant_name(v: &ParallaxOffset) -> String {
    format!("{:?}", v.variant)
}

/// `view` from `to-tangent-space` (per vertex, interpolated) or from a uniform `view.value`.
fn parallax_graph(node: ParallaxOffset, map: &str, uniform_view: bool) -> Graph {
    let mut g = Graph::new("parallax");
    let t = texture_node(&mut g, "map", map, TextureDimension::D2);
    let p = g.add("px", node);
    if uniform_view {
        let v = uniform(&mut g, "view", ValueType::Vec3, vec![0.0, 0.0, 1.0]);
        g.connect(v, p, "view");
    } else {
        let tts = g.add("tts", ToTangentSpace::new(1).unwrap());
        g.connect(tts.out("view"), p, "view");
    }
    g.connect(t, p, "map")
        .set_param(p, "scale", PARALLAX_SCALE)
        .set_param(p, "bias", PARALLAX_BIAS);
    output_vec2(&mut g, p.out("uv"));
    g
}

/// Texture coordinates: the offsets reach ~0.04 (head-on) to ~1.6 (grazing, Kaneko), the
/// height texture is 64 texels wide. 2e-4 uv is 1/80 texel, 0.5% of the head-on offset; the
/// GPU and CPU differ by float rounding of the interpolated uv and view and by the GPU's
/// bilinear weight precision (~1e-6 measured on lavapipe). The searches (steep, POM, relief)
/// are discontinuous where a layer test `h >= z` flips: a rounding-level difference there
/// would move the result by a whole layer step. None flips here; a GPU where one does fails
/// this bound on purpose, and the failure names the pixel.
const UV_BOUND: Bound = Bound::Abs {
    max: 2e-4,
    mean: 2e-5,
};

#[test]
fn parallax_offset_matches_reference_for_every_variant() {
    let Some(r) = test_renderer() else { return };
    let mut res = TextureResources::new(".");
    let img = Image::from_fn(64, 64, |uv| Vec4::new(height(uv), 0.0, 0.0, 1.0));
    upload_image(&r, &mut res, "@gvc_height", &img);
    let hfn = |p: Vec2| img.sample(p).x;

    let mut oblique = HarnessScene::new(48, 48);
    oblique.camera_position = Vec3::new(0.9, -0.6, 1.1);
    let mut grazing = HarnessScene::new(48, 48);
    // V.z from ~0.044 (clamped to 0.05) at x = -1 to ~0.07 at x = 1.
    grazing.camera_position = Vec3::new(4.0, 0.5, 0.22);
    for (scene_name, scene) in [("oblique", oblique), ("grazing", grazing)] {
        let h = Harness::new(&r, scene).unwrap();
        for node in parallax_variants() {
            let m = gpu_material(&r, &parallax_graph(node, "@gvc_height", false), &mut res);
            let name = format!("parallax {} {scene_name}", variant_name(&node));
            let reference = |p: &PixelInputs| {
                let view =
                    nref::to_tangent_space(p.camera_position - p.position, p.normal, p.tangent);
                let uv = parallax_offset::reference::parallax_uv(
                    &node,
                    p.uv0,
                    view,
                    PARALLAX_SCALE,
                    PARALLAX_BIAS,
                    &hfn,
                );
                Some(Vec4::new(uv.x, uv.y, 0.0, 1.0))
            };
            case(&name, &h, &m, UV_BOUND, reference);
        }
    }
}

/// V.z = 0, V.z < 0 (silhouette interpolation), a zero view vector; height maps of all 0 and
/// all 1; scale 0. Every variant renders finite and matches the reference.
#[test]
fn parallax_hard_cases_render_finite_and_match_the_reference() {
    let Some(r) = test_renderer() else { return };
    let mut res = TextureResources::new(".");
    let h = Harness::new(&r, tilted_scene(16)).unwrap();

    let hfield = Image::from_fn(32, 32, |uv| Vec4::new(height(uv), 0.0, 0.0, 1.0));
    upload_image(&r, &mut res, "@gvc_hard_height", &hfield);
    upload_image(&r, &mut res, "@gvc_h0", &Image::from_fn(4, 4, |_| Vec4::W));
    upload_image(
        &r,
        &mut res,
        "@gvc_h1",
        &Image::from_fn(4, 4, |_| Vec4::ONE),
    );
    let views = [
        ("V.z=0", Vec3::new(1.0, 0.3, 0.0)),
        ("V.z<0", Vec3::new(0.7, -0.4, -0.3)),
        ("V=-Z", Vec3::new(0.0, 0.0, -1.0)),
        ("V=0", Vec3::ZERO),
        ("V=1e-22 X", Vec3::new(1e-22, 0.0, 0.0)),
    ];
    for node in parallax_variants() {
        for (src, map) in [
            ("@gvc_hard_height", &hfield),
            ("@gvc_h0", &Image::from_fn(4, 4, |_| Vec4::W)),
            ("@gvc_h1", &Image::from_fn(4, 4, |_| Vec4::ONE)),
        ] {
            let mut m = gpu_material(&r, &parallax_graph(node, src, true), &mut res);
            for (label, view) in views {
                m.set_param("view.value", &view.to_array()).unwrap();
                let name = format!("parallax {} {src} {label}", variant_name(&node));
                finite(&name, &h, &m);
                let hfn = |p: Vec2| map.sample(p).x;
                let cmp = measure(&h, &m, UV_BOUND, |p| {
                    let uv = parallax_offset::reference::parallax_uv(
                        &node,
                        p.uv0,
                        view,
                        PARALLAX_SCALE,
                        PARALLAX_BIAS,
                        &hfn,
                    );
                    Some(Vec4::new(uv.x, uv.y, 0.0, 1.0))
                });
                row(&name, &cmp, UV_BOUND, 16 * 16);
            }
            // Scale 0: no offset at all.
            m.set_param("px.scale", &[0.0]).unwrap();
            m.set_param("px.bias", &[0.0]).unwrap();
            m.set_param("view.value", &[0.6, 0.2, 0.1]).unwrap();
            finite(
                &format!("parallax {} {src} scale 0", variant_name(&node)),
                &h,
                &m,
            );
            let cmp = measure(&h, &m, UV_BOUND, |p| Some(p.uv0.extend(0.0).extend(1.0)));
            check_bound(&cmp, UV_BOUND).unwrap_or_else(|e| panic!("scale 0: {e}"));
        }
    }
}

/// Kaneko's division by V.z in place of offset limiting exceeds the UV bound.
#[test]
fn parallax_wrong_reference_exceeds_the_bound() {
    let Some(r) = test_renderer() else { return };
    let mut res = TextureResources::new(".");

    let hf = Image::from_fn(64, 64, |uv| Vec4::new(height(uv), 0.0, 0.0, 1.0));
    upload_image(&r, &mut res, "@gvc_wrong_height", &hf);
    let mut oblique = HarnessScene::new(32, 32);
    oblique.camera_position = Vec3::new(0.9, -0.6, 1.1);
    let hp = Harness::new(&r, oblique).unwrap();
    let m = gpu_material(
        &r,
        &parallax_graph(
            ParallaxOffset::offset_limiting(),
            "@gvc_wrong_height",
            false,
        ),
        &mut res,
    );
    let wrong = measure(&hp, &m, UV_BOUND, |p| {
        let view = nref::to_tangent_space(p.camera_position - p.position, p.normal, p.tangent);
        let uv = parallax_offset::reference::parallax_uv(
            &ParallaxOffset::kaneko(),
            p.uv0,
            view,
            PARALLAX_SCALE,
            PARALLAX_BIAS,
            &|q| hf.sample(q).x,
        );
        Some(Vec4::new(uv.x, uv.y, 0.0, 1.0))
    });
    rejected("parallax offset-limiting vs kaneko", &wrong, UV_BOUND);
}
