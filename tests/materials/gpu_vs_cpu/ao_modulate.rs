//! ao-modulate: vertex and texture occlusion, with and without multibounce, against the CPU
//! reference.

use super::*;
use shadeloom_techniques::ao_modulate::AoModulate;

#[test]
fn ao_modulate_matches_reference_for_vertex_and_texture_sources() {
    let Some(r) = test_renderer() else { return };
    let mut res = TextureResources::new(".");
    let ao_map = Image::from_fn(32, 32, |uv| {
        Vec4::new(
            0.2,
            0.5 + 0.45 * (TAU * uv.x).sin() * (TAU * uv.y).cos(),
            0.9,
            0.3 + 0.6 * uv.x,
        )
    });
    upload_image(&r, &mut res, "@gvc_ao", &ao_map);
    let mut scene = tilted_scene(48);
    // Occlusion from -0.55 to 1.55: clamped to [0, 1] on both sides.
    scene.occlusion = Affine {
        origin: 0.5,
        dx: 0.75,
        dy: 0.3,
    };
    let h = Harness::new(&r, scene).unwrap();
    let direct = Vec3::new(0.1, 0.05, 0.02);
    let albedo = Vec3::new(0.8, 0.5, 0.25);
    let strength = 0.8;
    let cases = [
        ("vertex", AoModulate::vertex(), None),
        (
            "vertex multibounce",
            AoModulate::vertex().with_multibounce(true),
            None,
        ),
        ("texture g (uv1)", AoModulate::texture(1), Some(1)),
        (
            "texture a multibounce (uv1)",
            AoModulate::texture(3).with_multibounce(true),
            Some(3),
        ),
    ];
    for (name, node, channel) in cases {
        let mut g = Graph::new("ao");
        let ambient = color_rgb(&mut g);
        let a = g.add("ao", node);
        g.connect(ambient, a, "ambient")
            .connect(direct.to_array(), a, "direct")
            .set_param(a, "strength", strength);
        if node.multibounce {
            g.connect(albedo.to_array(), a, "albedo");
        }
        if channel.is_some() {
            let t = texture_node(&mut g, "ao_map", "@gvc_ao", TextureDimension::D2);
            g.connect(t, a, "ao_map");
        }
        g.output("color", a.out("color"));
        let m = gpu_material(&r, &g, &mut res);
        case(&format!("ao-modulate {name}"), &h, &m, LDR, |p| {
            let ao = match channel {
                None => p.occlusion,
                Some(c) => ao_map.sample(p.uv1)[c],
            };
            let (color, _) = node.reference(p.color.xyz(), direct, ao, strength, albedo);
            Some(color.extend(1.0))
        });
    }
}
