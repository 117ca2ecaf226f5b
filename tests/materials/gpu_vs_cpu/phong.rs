//! phong / blinn-phong: both models, plain and normalized, against the CPU reference, the hard
//! cases and a wrong reference.

use super::*;
use shadeloom_techniques::phong::{self, Lighting, Model};
use shadeloom_techniques::texture_sample::TextureSample;

/// The `phong` / `blinn-phong` node with two lights.
fn lighting(model: Model, normalized: bool) -> Lighting {
    match model {
        Model::Phong => Lighting::phong(),
        Model::BlinnPhong => Lighting::blinn_phong(),
    }
    .lights(2)
    .expect("2 lights")
    .normalized(normalized)
}

#[test]
fn phong_and_blinn_phong_match_reference() {
    let Some(r) = test_renderer() else { return };
    let mut res = TextureResources::new(".");
    // Base color in rgb, gloss in a.
    let albedo = Image::from_fn(32, 32, |uv| {
        Vec4::new(
            0.7 + 0.2 * (TAU * uv.x).sin(),
            0.5 + 0.2 * (TAU * uv.y).cos(),
            0.3 + 0.1 * (TAU * (uv.x + uv.y)).sin(),
            0.6 + 0.4 * (TAU * 2.0 * uv.x).sin() * (TAU * uv.y).sin(),
        )
    });
    upload_image(&r, &mut res, "@gvc_albedo_gloss", &albedo);
    let scene = tilted_scene(48);
    let h = Harness::new(&r, scene).unwrap();
    let specular_color = Vec3::new(0.6, 0.55, 0.5);
    let ambient = Vec3::new(0.05, 0.06, 0.07);
    let exponent = 40.0;
    for model in [Model::Phong, Model::BlinnPhong] {
        for normalized in [false, true] {
            let node = lighting(model, normalized);
            let mut g = Graph::new("lighting");
            let t = texture_node(&mut g, "albedo", "@gvc_albedo_gloss", TextureDimension::D2);
            let s = g.add("sample", TextureSample::new());
            let l = g.add("light", node);
            g.connect(t, s, "texture")
                .connect(s.out("rgb"), l, "base_color")
                .connect(s.out("a"), l, "gloss")
                .set_param(l, "specular_color", specular_color.to_array())
                .set_param(l, "exponent", exponent)
                .set_param(l, "ambient", ambient.to_array());
            g.output("color", l.out("color"));
            let m = gpu_material(&r, &g, &mut res);
            let name = format!(
                "{} normalized={normalized} 2 lights, maps",
                shadeloom_core::Node::kind(&node)
            );
            // Normalized lobes reach (n+2)/2 = 21 times the specular color: HDR.
            let bound = if normalized { HDR } else { LDR };
            case(&name, &h, &m, bound, |p| {
                let tex = albedo.sample(p.uv0);
                let lights = [0, 1].map(|i| phong::reference::Light {
                    dir: p.light_dirs[i],
                    color: p.light_colors[i],
                });
                let surface = phong::reference::Surface {
                    base_color: tex.xyz(),
                    gloss: tex.w,
                    specular_color,
                    exponent,
                    ambient,
                };
                let s = phong::reference::shade(
                    model, normalized, p.normal, p.view_dir, &lights, &surface,
                );
                Some(s.color.extend(1.0))
            });
        }
    }
}

/// Zero / huge / denormal normals and views (uniforms), views in the surface plane and just
/// below it, a light below the surface and one exactly in the plane N.L = 0 (directional
/// lights: constant directions, so no pixel sits on the lecture lobe's N.L = 0 discontinuity by
/// rounding alone).
#[test]
fn phong_hard_vectors_render_finite_and_match_the_reference() {
    let Some(r) = test_renderer() else { return };
    let mut res = TextureResources::new(".");

    let mut hard_lights = tilted_scene(16);
    hard_lights.lights = vec![
        Light::directional(-Vec3::Z, Vec3::ONE),
        Light::directional(Vec3::new(1.0, 0.2, 0.0), Vec3::ONE),
    ];
    let hg = Harness::new(&r, hard_lights).unwrap();
    for model in [Model::Phong, Model::BlinnPhong] {
        for normalized in [false, true] {
            let node = lighting(model, normalized);
            let mut g = Graph::new("lighting-hard");
            let n = uniform(&mut g, "n", ValueType::Vec3, vec![0.0, 0.0, 1.0]);
            let v = uniform(&mut g, "v", ValueType::Vec3, vec![0.0, 0.0, 1.0]);
            let l = g.add("light", node);
            g.connect(n, l, "normal")
                .connect(v, l, "view")
                .set_param(l, "exponent", 0.0f32);
            g.output("color", l.out("color"));
            let mut m = gpu_material(&r, &g, &mut res);
            for (label, nv, vv) in [
                ("N=0", Vec3::ZERO, Vec3::Z),
                ("V=0", Vec3::Z, Vec3::ZERO),
                ("N=V=0", Vec3::ZERO, Vec3::ZERO),
                ("V in the plane", Vec3::Z, Vec3::new(1.0, 0.0, 0.0)),
                ("V below the plane", Vec3::Z, Vec3::new(1.0, 0.0, -1e-3)),
                ("N=1e-30, V=1e30", Vec3::splat(1e-30), Vec3::splat(1e30)),
            ] {
                m.set_param("n.value", &nv.to_array()).unwrap();
                m.set_param("v.value", &vv.to_array()).unwrap();
                let name = format!(
                    "{} normalized={normalized} {label}",
                    shadeloom_core::Node::kind(&node)
                );
                finite(&name, &hg, &m);
                let surface = phong::reference::Surface {
                    exponent: 0.0,
                    ..Default::default()
                };
                case(&name, &hg, &m, HDR, |p| {
                    let lights = [0, 1].map(|i| phong::reference::Light {
                        dir: p.light_dirs[i],
                        color: p.light_colors[i],
                    });
                    let s = phong::reference::shade(model, normalized, nv, vv, &lights, &surface);
                    Some(s.color.extend(1.0))
                });
            }
        }
    }
}

/// Builtin vectors with the camera in the surface plane: V is perpendicular to the geometric
/// normal everywhere (N.V of the swept normals on both sides of 0).
#[test]
fn phong_with_the_camera_in_the_surface_plane_renders_finite_and_matches() {
    let Some(r) = test_renderer() else { return };
    let mut res = TextureResources::new(".");

    let mut grazing = tilted_scene(16);
    grazing.camera_position = grazing.position.origin + grazing.position.dx * 3.0;
    let n0 = grazing.normal.origin;
    grazing.lights = vec![
        Light::directional(-n0, Vec3::ONE),
        Light::directional(n0 + grazing.position.dx.normalize() * 0.5, Vec3::ONE),
    ];
    let hgz = Harness::new(&r, grazing).unwrap();
    for model in [Model::Phong, Model::BlinnPhong] {
        let mut g = Graph::new("lighting-grazing");
        let l = g.add("light", lighting(model, false));
        g.output("color", l.out("color"));
        let m = gpu_material(&r, &g, &mut res);
        let name = format!("{model:?} camera in the surface plane");
        finite(&name, &hgz, &m);
        case(&name, &hgz, &m, HDR, |p| {
            let lights = [0, 1].map(|i| phong::reference::Light {
                dir: p.light_dirs[i],
                color: p.light_colors[i],
            });
            let s = phong::reference::shade(
                model,
                false,
                p.normal,
                p.view_dir,
                &lights,
                &Default::default(),
            );
            Some(s.color.extend(1.0))
        });
    }
}

/// A one-step-of-the-bound bias on a phong image exceeds the LDR bound.
#[test]
fn phong_wrong_reference_exceeds_the_bound() {
    let Some(r) = test_renderer() else { return };
    let mut res = TextureResources::new(".");
    let h = Harness::new(&r, tilted_scene(32)).unwrap();

    let mut g = Graph::new("phong");
    let l = g.add("light", Lighting::phong().lights(2).unwrap());
    g.output("color", l.out("color"));
    let m = gpu_material(&r, &g, &mut res);
    let wrong = measure(&h, &m, LDR, |p| {
        let lights = [0, 1].map(|i| phong::reference::Light {
            dir: p.light_dirs[i],
            color: p.light_colors[i],
        });
        let s = phong::reference::shade(
            Model::Phong,
            false,
            p.normal,
            p.view_dir,
            &lights,
            &Default::default(),
        );
        Some((s.color + Vec3::splat(2.5 / 255.0)).extend(1.0))
    });
    rejected("phong + 2.5/255 bias", &wrong, LDR);
}
