//! env-lookup: cube, equirect and sphere maps by normal and by reflection against the CPU
//! reference, the cube face table, and the hard cases.

use super::*;
use shadeloom_techniques::env_lookup::{Direction, EnvLookup, EnvSource, Mapping};
use shadeloom_techniques::precompute::CubeFace;

fn env_graph(node: EnvLookup, map: &str, dim: TextureDimension, scale: Vec3) -> Graph {
    let mut g = Graph::new("env");
    let t = texture_node(&mut g, "map", map, dim);
    let e = g.add("env", node);
    g.connect(t, e, "map")
        .set_param(e, "scale", scale.to_array());
    g.output("color", e.out("color"));
    g
}

/// Reflection vectors over all six faces: normals sweeping +-55 degrees, a close camera.
pub(super) fn reflect_scene(size: u32) -> HarnessScene {
    let mut s = HarnessScene::new(size, size);
    s.normal = Affine {
        origin: Vec3::new(0.0, 0.0, 1.0),
        dx: Vec3::new(1.4, 0.0, 0.0),
        dy: Vec3::new(0.0, 1.4, 0.3),
    };
    s.camera_position = Vec3::new(0.2, 0.1, 1.2);
    s
}

#[test]
fn env_lookup_matches_reference_for_cube_equirect_and_sphere() {
    let Some(r) = test_renderer() else { return };
    let mut res = TextureResources::new(".");
    const CUBE: usize = 32;
    let cube = CubeImage::from_fn(CUBE, env_radiance);
    upload_cube(&r, &mut res, "@gvc_cube", &cube);
    let eq = EquirectImage::from_fn(64, 32, env_radiance);
    upload_equirect(&r, &mut res, "@gvc_equirect", &eq);
    let sphere = Image::from_fn(64, 64, |uv| {
        rgb(env_radiance(envl::sphere_uv_to_dir(uv))).extend(1.0)
    });
    upload_image(&r, &mut res, "@gvc_sphere", &sphere);

    let reflect = Harness::new(&r, reflect_scene(48)).unwrap();
    let rot = Mat3::from_axis_angle(Vec3::new(1.0, 0.4, -0.3).normalize(), 2.2);
    let normals = Harness::new(&r, wide_normals(48, rot, 0.15)).unwrap();
    let scale = Vec3::new(1.0, 0.8, 1.2);
    let lookups = [
        ("cube reflect", EnvLookup::mirror_cube(), &reflect),
        (
            "cube reflect levo",
            EnvLookup::mirror_cube().with_levo(true),
            &reflect,
        ),
        ("cube normal", EnvLookup::irradiance_cube(), &normals),
        (
            "equirect reflect",
            EnvLookup::new(Mapping::Equirect, Direction::Reflect),
            &reflect,
        ),
        (
            "equirect normal",
            EnvLookup::new(Mapping::Equirect, Direction::Normal),
            &normals,
        ),
        (
            "sphere reflect",
            EnvLookup::new(Mapping::Sphere, Direction::Reflect),
            &reflect,
        ),
        (
            "sphere normal",
            EnvLookup::new(Mapping::Sphere, Direction::Normal),
            &normals,
        ),
    ];
    for (name, node, h) in lookups {
        let (resource, dimension) = match node.mapping {
            Mapping::Cube => ("@gvc_cube", TextureDimension::Cube),
            Mapping::Equirect => ("@gvc_equirect", TextureDimension::D2),
            Mapping::Sphere => ("@gvc_sphere", TextureDimension::D2),
        };
        let m = gpu_material(&r, &env_graph(node, resource, dimension, scale), &mut res);
        case(&format!("env-lookup {name}"), h, &m, HDR, |p| {
            let d = node.lookup_direction(p.normal, p.view_dir, p.view_rotation);
            let reference = |source| {
                node.reference(source, p.normal, p.view_dir, p.view_rotation, scale)
                    .unwrap()
            };
            let c = match node.mapping {
                // Seamless cross-face filtering differs from the CPU's extended-plane taps.
                Mapping::Cube if cube_edge_texels(d, CUBE) < 1.5 => return None,
                Mapping::Cube => reference(EnvSource::Cube(&cube)),
                Mapping::Equirect => {
                    // The GPU clamps v to the first / last row centres; the CPU continues
                    // over the pole.
                    let v = envl::equirect_uv(d).y * eq.height() as f32;
                    if v < 1.0 || v > eq.height() as f32 - 1.0 {
                        return None;
                    }
                    reference(EnvSource::Equirect(&eq))
                }
                // Near R = (0, 0, -1) the map is singular (the whole rim is one direction).
                Mapping::Sphere if d.z < -0.9 => return None,
                Mapping::Sphere => sphere.sample(node.texture_uv(d).unwrap()).xyz() * scale,
            };
            Some(c.extend(1.0))
        });
    }
}

/// The SPEC's face table through the real `env-lookup` node: texel (i, j) of face f holds
/// (s, t, (f + 1) / 8) at its centre, so bilinear filtering returns the sampled (s, t) exactly.
#[test]
fn env_lookup_cube_face_selection_follows_the_spec_table() {
    let Some(r) = test_renderer() else { return };
    let mut res = TextureResources::new(".");
    let n = 16usize;
    let cube = CubeImage::from_texel_fn(n, |face, i, j| {
        [
            (i as f32 + 0.5) / n as f32,
            (j as f32 + 0.5) / n as f32,
            (face.index() + 1) as f32 / 8.0,
        ]
    });
    upload_cube(&r, &mut res, "@gvc_faces", &cube);
    let mut g = Graph::new("faces");
    let t = texture_node(&mut g, "map", "@gvc_faces", TextureDimension::Cube);
    let d = uniform(&mut g, "dir", ValueType::Vec3, vec![1.0, 0.0, 0.0]);
    let e = g.add("env", EnvLookup::irradiance_cube());
    g.connect(t, e, "map").connect(d, e, "normal");
    g.output("color", e.out("color"));
    let mut m = gpu_material(&r, &g, &mut res);
    let h = Harness::new(&r, HarnessScene::new(4, 4)).unwrap();
    let dirs = [
        (Vec3::new(-0.78, 0.3, -0.5), CubeFace::NegX),
        (Vec3::new(0.9, 0.2, -0.3), CubeFace::PosX),
        (Vec3::new(0.3, 0.8, -0.45), CubeFace::PosY),
        (Vec3::new(-0.2, -0.7, 0.6), CubeFace::NegY),
        (Vec3::new(0.35, -0.25, 0.8), CubeFace::PosZ),
        (Vec3::new(-0.5, 0.4, -0.9), CubeFace::NegZ),
    ];
    for (dir, want_face) in dirs {
        m.set_param("dir.value", &dir.to_array()).unwrap();
        let px = finite(&format!("cube face {dir}"), &h, &m)[5];
        let (face, s, t) = envl::cube_face_st(dir);
        assert_eq!(face, want_face, "CPU face of {dir}");
        let gpu_face = (px.z * 8.0).round() as usize - 1;
        println!(
            "gpu_vs_cpu | cube face {dir:<28} | GPU {} s={:.4} t={:.4} | table {} s={s:.4} t={t:.4}",
            CubeFace::ALL[gpu_face].name(),
            px.x,
            px.y,
            face.name()
        );
        assert_eq!(gpu_face, face.index(), "GPU face of {dir}");
        assert!(
            (px.x - s).abs() < 2e-3 && (px.y - t).abs() < 2e-3,
            "{dir}: GPU ({}, {}) vs table ({s}, {t})",
            px.x,
            px.y
        );
    }
    // The SPEC's worked example.
    let (face, s, t) = envl::cube_face_st(Vec3::new(-0.78, 0.3, -0.5));
    assert_eq!(face, CubeFace::NegX);
    assert!(
        (s - 0.18).abs() < 0.005 && (t - 0.31).abs() < 0.005,
        "{s} {t}"
    );
}

/// Zero / huge / denormal normals and views for every mapping and direction: finite, and the
/// reference where the CPU sampler is defined like the GPU's.
#[test]
fn env_lookup_hard_vectors_render_finite_and_match_the_reference() {
    let Some(r) = test_renderer() else { return };
    let mut res = TextureResources::new(".");
    let h = Harness::new(&r, tilted_scene(16)).unwrap();
    let cube = CubeImage::from_fn(8, env_radiance);
    upload_cube(&r, &mut res, "@gvc_hard_cube", &cube);
    let eq = EquirectImage::from_fn(32, 16, env_radiance);
    upload_equirect(&r, &mut res, "@gvc_hard_eq", &eq);
    let sphere_img = Image::from_fn(16, 16, |uv| {
        rgb(env_radiance(envl::sphere_uv_to_dir(uv))).extend(1.0)
    });
    upload_image(&r, &mut res, "@gvc_hard_sphere", &sphere_img);
    for (mapping, src, dim) in [
        (Mapping::Cube, "@gvc_hard_cube", TextureDimension::Cube),
        (Mapping::Equirect, "@gvc_hard_eq", TextureDimension::D2),
        (Mapping::Sphere, "@gvc_hard_sphere", TextureDimension::D2),
    ] {
        for direction in [Direction::Normal, Direction::Reflect] {
            let node = EnvLookup::new(mapping, direction);
            let mut g = Graph::new("env-hard");
            let t = texture_node(&mut g, "map", src, dim);
            let n = uniform(&mut g, "n", ValueType::Vec3, vec![0.0, 0.0, 1.0]);
            let e = g.add("env", node);
            g.connect(t, e, "map").connect(n, e, "normal");
            if direction == Direction::Reflect {
                let v = uniform(&mut g, "v", ValueType::Vec3, vec![0.0, 0.0, 1.0]);
                g.connect(v, e, "view");
            }
            g.output("color", e.out("color"));
            let mut m = gpu_material(&r, &g, &mut res);
            let name = format!("env-lookup {mapping:?} {direction:?}");
            let has_view = direction == Direction::Reflect;
            hard_vector_cases(&h, &name, &mut m, has_view, |n, v| {
                let d = node.lookup_direction(n, v, Mat3::IDENTITY);
                let src = match mapping {
                    Mapping::Cube => {
                        // (1e-30, 1e-30, 1e-30) looks at a cube corner: seamless filtering.
                        if cube_edge_texels(d, cube.size()) < 1.5 {
                            return None;
                        }
                        EnvSource::Cube(&cube)
                    }
                    Mapping::Equirect => {
                        // Poles: the GPU clamps v to the row centres, the CPU does not.
                        if d.y.abs() > 0.99 {
                            return None;
                        }
                        EnvSource::Equirect(&eq)
                    }
                    Mapping::Sphere => {
                        // The singular direction maps to the rim point (1, 0.5) on both.
                        let uv = node.texture_uv(d).unwrap();
                        return Some(sphere_img.sample(uv).xyz());
                    }
                };
                Some(
                    node.reference(src, n, v, Mat3::IDENTITY, Vec3::ONE)
                        .unwrap(),
                )
            });
        }
    }
}
