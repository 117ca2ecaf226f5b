//! hemisphere-ambient: both forms against the CPU reference, the hard cases and a wrong
//! reference.

use super::*;
use shadeloom_techniques::hemisphere_ambient::{HemisphereAmbient, HemisphereForm, sky_weight};

#[test]
fn hemisphere_ambient_matches_reference_in_both_forms() {
    let Some(r) = test_renderer() else { return };
    let mut res = TextureResources::new(".");
    let sky = Vec3::new(0.6, 0.7, 0.9);
    let ground = Vec3::new(0.2, 0.17, 0.13);
    let sky_dir = Vec3::new(0.2, 1.0, 0.3);
    // Normals from straight up the sky direction to straight down (rotation: +Z -> sky).
    let rot = Mat3::from_quat(glam::Quat::from_rotation_arc(Vec3::Z, sky_dir.normalize()));
    for (scene_name, z0) in [("upper", 0.3), ("lower", -0.3)] {
        let h = Harness::new(&r, wide_normals(48, rot, z0)).unwrap();
        for form in [HemisphereForm::Cosine, HemisphereForm::LegacySin] {
            let node = HemisphereAmbient::new(form);
            let mut g = Graph::new("hemisphere");
            let n = g.add("hemi", node);
            g.set_param(n, "sky_color", sky.to_array())
                .set_param(n, "ground_color", ground.to_array())
                .set_param(n, "sky_direction", sky_dir.to_array());
            g.output("color", n.out("color"));
            let m = gpu_material(&r, &g, &mut res);
            case(
                &format!("hemisphere-ambient {form:?} {scene_name}"),
                &h,
                &m,
                LDR,
                |p| Some(node.reference(p.normal, sky_dir, sky, ground).extend(1.0)),
            );
        }
    }
}

/// Zero / huge / denormal normals: finite, and the reference (a = 1/2 for the zero normal).
#[test]
fn hemisphere_ambient_hard_normals_render_finite_and_match_the_reference() {
    let Some(r) = test_renderer() else { return };
    let mut res = TextureResources::new(".");
    let h = Harness::new(&r, tilted_scene(16)).unwrap();
    let (sky, ground) = (Vec3::new(0.6, 0.7, 0.9), Vec3::new(0.2, 0.17, 0.13));
    for form in [HemisphereForm::Cosine, HemisphereForm::LegacySin] {
        let mut g = Graph::new("hemi-hard");
        let n = uniform(&mut g, "n", ValueType::Vec3, vec![0.0, 0.0, 1.0]);
        let e = g.add("hemi", HemisphereAmbient::new(form));
        g.connect(n, e, "normal");
        g.output("color", e.out("color"));
        let mut m = gpu_material(&r, &g, &mut res);
        hard_vector_cases(
            &h,
            &format!("hemisphere {form:?}"),
            &mut m,
            false,
            |n, _| {
                if n == Vec3::ZERO {
                    // The zero normal: a = 1/2 in both forms.
                    assert_eq!(sky_weight(form, n, Vec3::Y), 0.5);
                }
                Some(HemisphereAmbient::new(form).reference(n, Vec3::Y, sky, ground))
            },
        );
    }
}

/// The legacy sky weight in place of the cosine one exceeds the LDR bound.
#[test]
fn hemisphere_ambient_wrong_reference_exceeds_the_bound() {
    let Some(r) = test_renderer() else { return };
    let mut res = TextureResources::new(".");

    let hs = Harness::new(&r, wide_normals(32, Mat3::IDENTITY, 0.3)).unwrap();
    let mut g = Graph::new("hemi");
    let n = g.add("hemi", HemisphereAmbient::cosine());
    g.output("color", n.out("color"));
    let m = gpu_material(&r, &g, &mut res);
    let (sky, ground) = (Vec3::new(0.6, 0.7, 0.9), Vec3::new(0.2, 0.17, 0.13));
    let wrong = measure(&hs, &m, LDR, |p| {
        Some(
            HemisphereAmbient::legacy_sin()
                .reference(p.normal, Vec3::Y, sky, ground)
                .extend(1.0),
        )
    });
    rejected("hemisphere cosine vs legacy reference", &wrong, LDR);
}
