//! Probes (`--probe NODE[.PORT]`, `shadeloom_core::probe::probe_port`): a material with one
//! inner port's picture as its colour renders what that node's CPU reference gives, seen
//! through the probe's view (`shadeloom_core::visualize::View::reference`). Each material has
//! a consumer downstream of the probed port, which the probe leaves dead and the linker prunes.

use super::*;
use shadeloom_core::probe::{PortRef, probe_port};
use shadeloom_core::std_nodes::Math;
use shadeloom_core::visualize::{CHECKER_CELLS, View};
use shadeloom_techniques::hemisphere_ambient::{HemisphereAmbient, HemisphereForm, sky_weight};
use shadeloom_techniques::parallax_offset::{self, ParallaxOffset};
use shadeloom_techniques::perturb_normal::reference as nref;
use shadeloom_techniques::perturb_normal::{Encoding, Frame, PerturbNormal};
use shadeloom_techniques::sh_eval::{ShEval, UFFIZI, coefficients_param};
use shadeloom_techniques::to_tangent_space::ToTangentSpace;

/// Compiles the probe of `port` in `g` (its default view) and checks what is left of `g`.
fn probe_material(
    r: &Renderer,
    g: &Graph,
    port: &str,
    res: &mut TextureResources,
) -> (GpuMaterial, View, CompiledMaterial) {
    let probed = probe_port(g, &PortRef::parse(port, g), None, [0.0, 1.0]).unwrap();
    println!("{}", probed.legend());
    let compiled = compile(&probed.graph, &SceneInfo::default()).unwrap();
    let m = GpuMaterial::from_compiled(r, &compiled, res).unwrap();
    (m, probed.view, compiled)
}

fn picture(view: View, value: &[f32]) -> Vec4 {
    Vec4::from_array(view.reference(value, [0.0, 1.0]))
}

#[test]
fn a_probe_of_perturb_normal_shows_the_reference_normal() {
    let Some(r) = test_renderer() else { return };
    let mut res = TextureResources::new(".");
    let img = Image::from_fn(64, 64, |uv| {
        (bump_normal(uv) * 0.5 + Vec3::splat(0.5)).extend(1.0)
    });
    upload_image(&r, &mut res, "@probe_normal", &img);
    let mut g = Graph::new("lit bump");
    let t = texture_node(&mut g, "map", "@probe_normal", TextureDimension::D2);
    let pn = g.add(
        "pn",
        PerturbNormal::new()
            .encoding(Encoding::Rgb)
            .frame(Frame::Vertex),
    );
    g.connect(t, pn, "map").set_param(pn, "strength", 0.7);
    let lambert = g.add("lambert", Math::new("dot", ValueType::Vec3).unwrap());
    g.connect(pn.out("normal"), lambert, "a").connect(
        shadeloom_core::Builtin::LightDir(0),
        lambert,
        "b",
    );
    g.output("color", lambert);

    let h = Harness::new(&r, tilted_scene(48)).unwrap();
    let (m, view, compiled) = probe_material(&r, &g, "pn.normal", &mut res);
    assert_eq!(
        view,
        View::Direction,
        "a unit normal is shown as a direction"
    );
    assert!(
        compiled.source_map.entries().all(|(_, id)| id != "lambert"),
        "the consumer was not pruned"
    );
    let normal = |p: &PixelInputs| {
        let n_ts = nref::decode(img.sample(p.uv0).xyz(), Encoding::Rgb, 0.7);
        nref::vertex_frame(n_ts, p.normal, p.tangent)
    };
    case("probe perturb-normal.normal", &h, &m, LDR, |p| {
        Some(picture(view, &normal(p).to_array()))
    });
    // The raw normal (no 0.5 + 0.5 n) is not what the probe shows.
    let raw = measure(&h, &m, LDR, |p| Some(normal(p).extend(1.0)));
    rejected("probe perturb-normal.normal as raw values", &raw, LDR);
}

#[test]
fn a_probe_of_parallax_uv_shows_the_reference_uv() {
    let Some(r) = test_renderer() else { return };
    let mut res = TextureResources::new(".");
    let img = Image::from_fn(64, 64, |uv| Vec4::new(height(uv), 0.0, 0.0, 1.0));
    upload_image(&r, &mut res, "@probe_height", &img);
    let albedo = Image::from_fn(8, 8, |uv| Vec4::new(uv.x, uv.y, 0.5, 1.0));
    upload_image(&r, &mut res, "@probe_albedo", &albedo);
    let (scale, bias) = (0.04, -0.02);
    let node = ParallaxOffset::offset_limiting();
    let mut g = Graph::new("parallax wall");
    let height_map = texture_node(&mut g, "height", "@probe_height", TextureDimension::D2);
    let tts = g.add("tts", ToTangentSpace::new(1).unwrap());
    let px = g.add("px", node);
    g.connect(height_map, px, "map")
        .connect(tts.out("view"), px, "view")
        .set_param(px, "scale", scale)
        .set_param(px, "bias", bias);
    let albedo_map = texture_node(&mut g, "albedo", "@probe_albedo", TextureDimension::D2);
    let sample = g.add(
        "wall",
        shadeloom_techniques::texture_sample::TextureSample::new(),
    );
    g.connect(albedo_map, sample, "texture")
        .connect(px.out("uv"), sample, "uv");
    g.output("color", sample.out("rgba"));

    let mut scene = HarnessScene::new(48, 48);
    scene.camera_position = Vec3::new(0.9, -0.6, 1.1);
    let h = Harness::new(&r, scene).unwrap();
    let (m, view, compiled) = probe_material(&r, &g, "px.uv", &mut res);
    assert_eq!(view, View::Uv);
    let sources: Vec<&str> = compiled
        .reflection
        .textures()
        .map(|(_, desc, _)| desc.source.as_str())
        .collect();
    assert_eq!(
        sources,
        ["@probe_height"],
        "only the height map stays bound"
    );
    let hfn = |p: Vec2| img.sample(p).x;
    let uv = |p: &PixelInputs| {
        let v = nref::to_tangent_space(p.camera_position - p.position, p.normal, p.tangent);
        parallax_offset::reference::parallax_uv(&node, p.uv0, v, scale, bias, &hfn)
    };
    // Where the picture jumps (a checker edge, fract wrapping) a rounding-level difference
    // flips a whole step: those pixels are not compared.
    let near_edge = |x: f32| {
        let f = (x * CHECKER_CELLS).fract().abs();
        !(1e-3..=1.0 - 1e-3).contains(&f)
    };
    let bound = Bound::Abs {
        max: 2e-4,
        mean: 2e-5,
    };
    case("probe parallax-offset.uv", &h, &m, bound, |p| {
        let uv = uv(p);
        (!near_edge(uv.x) && !near_edge(uv.y)).then(|| picture(view, &uv.to_array()))
    });
    // The unshifted uv is not what the probe shows.
    let unshifted = measure(&h, &m, bound, |p| Some(picture(view, &p.uv0.to_array())));
    rejected("probe parallax-offset.uv as the mesh uv", &unshifted, bound);
}

#[test]
fn probes_of_sh_eval_and_a_scalar_show_their_references() {
    let Some(r) = test_renderer() else { return };
    let mut res = TextureResources::new(".");
    let h = Harness::new(&r, wide_normals(48, Mat3::IDENTITY, 0.2)).unwrap();
    let coeffs: Vec<Vec3> = UFFIZI.iter().map(|c| rgb(*c)).collect();
    let sh = ShEval::lecture();
    let mut g = Graph::new("sh albedo");
    let s = g.add("sh", sh);
    g.set_param(s, "coefficients", coefficients_param(&coeffs))
        .set_param(s, "scale", 1.0);
    let albedo = uniform(&mut g, "albedo", ValueType::Vec3, vec![0.8, 0.6, 0.4]);
    let lit = g.add("lit", Math::new("multiply", ValueType::Vec3).unwrap());
    g.connect(s.out("color"), lit, "a")
        .connect(albedo, lit, "b");
    let sky = g.add("sky", HemisphereAmbient::new(HemisphereForm::Cosine));
    g.set_param(sky, "sky_direction", [0.0, 1.0, 0.0]);
    let both = g.add("both", Math::new("add", ValueType::Vec3).unwrap());
    g.connect(lit, both, "a")
        .connect(sky.out("color"), both, "b");
    g.output("color", both);

    let (m, view, compiled) = probe_material(&r, &g, "sh.color", &mut res);
    assert_eq!(view, View::Color);
    assert!(
        compiled.reflection.uniform("albedo.value").is_none(),
        "albedo was not pruned"
    );
    case("probe sh-eval.color", &h, &m, LDR, |p| {
        let c = sh.reference(&coeffs, p.normal, 1.0).ok()?;
        Some(picture(view, &c.to_array()))
    });

    // A scalar through the colour map: the hemisphere's sky weight over [0, 1].
    let (m, view, _) = probe_material(&r, &g, "sky.sky_weight", &mut res);
    assert_eq!(view, View::Scalar);
    case("probe hemisphere-ambient.sky_weight", &h, &m, LDR, |p| {
        let w = sky_weight(HemisphereForm::Cosine, p.normal, Vec3::Y);
        Some(picture(view, &[w]))
    });
}
