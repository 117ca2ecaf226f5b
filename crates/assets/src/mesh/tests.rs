//! Unit tests of the mesh type, its shapes, loaders and generated attributes.

use super::*;
use crate::error::MeshProblem;
use shadeloom_core::limits::Limit;

fn assert_frames_sane(m: &MeshData) {
    m.validate().unwrap();
    let (n, t) = (m.normals.as_ref().unwrap(), m.tangents.as_ref().unwrap());
    for (n, t) in n.iter().zip(t) {
        let (n, tv) = (Vec3::from(*n), Vec3::new(t[0], t[1], t[2]));
        assert!((n.length() - 1.0).abs() < 1e-4 && (tv.length() - 1.0).abs() < 1e-4);
        assert!(n.dot(tv).abs() < 1e-4, "{}: N.T = {}", m.name, n.dot(tv));
        assert!(t[3] == 1.0 || t[3] == -1.0);
    }
}

/// Shaders normalize vertex normals unguarded: zero and non-finite ones are replaced on
/// upload, usable ones kept as they are.
#[test]
fn upload_replaces_zero_and_non_finite_normals() {
    let plane = MeshData::plane(1.0);
    assert!(matches!(
        plane.upload_normals(),
        Some(std::borrow::Cow::Borrowed(_))
    ));
    let mut bad = plane.clone();
    let normals = bad.normals.as_mut().unwrap();
    normals[0] = [0.0; 3];
    normals[1] = [f32::NAN, 0.0, 1.0];
    normals[2] = [0.0, 0.5, 0.0];
    let up = bad.upload_normals().unwrap();
    let face = Vec3::from(plane.normals.as_ref().unwrap()[0]);
    for i in [0, 1] {
        assert!(
            (Vec3::from(up[i]) - face).length() < 1e-5,
            "{i}: {:?}",
            up[i]
        );
    }
    assert_eq!(up[2], [0.0, 0.5, 0.0], "usable normals are kept");
    assert!(
        MeshData {
            normals: None,
            ..plane
        }
        .upload_normals()
        .is_none()
    );
}

#[test]
fn built_ins_have_unit_orthogonal_frames_and_outward_ccw_faces() {
    for name in ["plane", "sphere", "cube", "torus"] {
        let m = MeshData::builtin(name).unwrap();
        assert_eq!(
            m.attributes(),
            vec![
                Attribute::Position,
                Attribute::Normal,
                Attribute::Tangent,
                Attribute::Uv0
            ]
        );
        assert_frames_sane(&m);
        // Counter-clockwise seen from the side the normal points to.
        for tri in m.indices.chunks_exact(3) {
            let p = [0, 1, 2].map(|k| Vec3::from(m.positions[tri[k] as usize]));
            let face_n = (p[1] - p[0]).cross(p[2] - p[0]);
            let vn = Vec3::from(m.normals.as_ref().unwrap()[tri[0] as usize]);
            assert!(face_n.dot(vn) > 0.0, "{name}: clockwise triangle {tri:?}");
        }
    }
    assert!(matches!(
        MeshData::builtin("teapot"),
        Err(MeshError::UnknownBuiltin(_))
    ));
}

#[test]
fn generated_tangents_match_the_analytic_ones() {
    for name in ["plane", "sphere", "cube", "torus"] {
        let m = MeshData::builtin(name).unwrap();
        let mut g = m.clone();
        assert!(g.generate_tangents());
        g.validate().unwrap();
        // Each generated vertex is a copy of an analytic one: match by position, uv, normal.
        let key = |i: usize, m: &MeshData| {
            let (p, uv, n) = (
                m.positions[i],
                m.uv0.as_ref().unwrap()[i],
                m.normals.as_ref().unwrap()[i],
            );
            [p[0], p[1], p[2], uv[0], uv[1], n[0], n[1], n[2]].map(f32::to_bits)
        };
        let analytic: std::collections::HashMap<_, _> = (0..m.vertex_count())
            .map(|i| (key(i, &m), m.tangents.as_ref().unwrap()[i]))
            .collect();
        let mut worst = 0.0f32;
        for (i, tb) in g.tangents.as_ref().unwrap().iter().enumerate() {
            let (p, uv) = (g.positions[i], g.uv0.as_ref().unwrap()[i]);
            // The poles are singular: dP/du vanishes there.
            if name == "sphere" && (uv[1] == 0.0 || uv[1] == 1.0) {
                continue;
            }
            let ta = analytic[&key(i, &g)];
            let d = Vec3::new(ta[0], ta[1], ta[2]).dot(Vec3::new(tb[0], tb[1], tb[2]));
            worst = worst.max(1.0 - d);
            assert_eq!(ta[3], tb[3], "{name}: handedness at {p:?}");
        }
        assert!(worst < 0.02, "{name}: generated tangents off by {worst}");
    }
    // Mirrored UVs flip the handedness.
    let mut m = MeshData::plane(2.0);
    for uv in m.uv0.as_mut().unwrap() {
        uv[0] = 1.0 - uv[0];
    }
    m.generate_tangents();
    assert!(
        m.tangents
            .unwrap()
            .iter()
            .all(|t| t[3] == -1.0 && (t[0] + 1.0).abs() < 1e-6)
    );
    // Zero UV area: no NaN, a perpendicular fallback.
    let mut m = MeshData::plane(2.0);
    for uv in m.uv0.as_mut().unwrap() {
        *uv = [0.5, 0.5];
    }
    m.generate_tangents();
    for t in m.tangents.unwrap() {
        assert!(t.iter().all(|c| c.is_finite()));
        assert!(t[2].abs() < 1e-6, "perpendicular to +Z: {t:?}");
    }
    // A UV seam splits vertices and keeps every other attribute aligned.
    let mut m = MeshData::uv_sphere(1.0, 8, 4);
    m.colors = Some(vec![[1.0, 0.5, 0.25, 1.0]; m.vertex_count()]);
    m.generate_tangents();
    m.validate().unwrap();
    assert_eq!(m.colors.as_ref().unwrap().len(), m.vertex_count());
}

#[test]
fn obj_and_gltf_load_with_generated_attributes() {
    let dir = std::env::temp_dir().join(format!("shadeloom-mesh-unit-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    // Positions only (like the bunny): normals are generated, no UVs, so no tangents.
    std::fs::write(
        dir.join("tri.obj"),
        "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nf 1 2 3\nf 2 4 3\n",
    )
    .unwrap();
    let m = MeshData::load(&dir.join("tri.obj")).unwrap();
    assert_eq!(m.attributes(), vec![Attribute::Position, Attribute::Normal]);
    assert_eq!(m.normals.as_ref().unwrap()[0], [0.0, 0.0, 1.0]);
    // With UVs (OBJ v up -> flipped): tangents generated, +X, w = +1.
    std::fs::write(
        dir.join("quad.obj"),
        "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 0 1\nvn 0 0 1\nf 1/1/1 2/2/1 3/3/1\n",
    )
    .unwrap();
    let m = MeshData::load(&dir.join("quad.obj")).unwrap();
    assert!(m.has(Attribute::Tangent));
    let t = m.tangents.as_ref().unwrap()[0];
    assert!((t[0] - 1.0).abs() < 1e-6 && t[3] == 1.0, "{t:?}");
    // glTF: one triangle in a data-URI buffer, under a node translated by +2 in x.
    let mut bytes = Vec::new();
    for v in [0.0f32, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0] {
        bytes.extend(v.to_le_bytes());
    }
    let b64 = base64::encode(&bytes);
    let gltf = format!(
        r#"{{"asset":{{"version":"2.0"}},"scene":0,"scenes":[{{"nodes":[0]}}],
        "nodes":[{{"mesh":0,"translation":[2,0,0]}}],
        "meshes":[{{"primitives":[{{"attributes":{{"POSITION":0}}}}]}}],
        "buffers":[{{"byteLength":36,"uri":"data:application/octet-stream;base64,{b64}"}}],
        "bufferViews":[{{"buffer":0,"byteLength":36}}],
        "accessors":[{{"bufferView":0,"componentType":5126,"count":3,"type":"VEC3","min":[0,0,0],"max":[1,1,0]}}]}}"#
    );
    std::fs::write(dir.join("tri.gltf"), gltf).unwrap();
    let m = MeshData::load(&dir.join("tri.gltf")).unwrap();
    assert_eq!(m.positions[1], [3.0, 0.0, 0.0]);
    assert_eq!(m.indices, vec![0, 1, 2]);
    assert!(m.has(Attribute::Normal) && !m.has(Attribute::Uv0));
    // Broken files are load errors naming the file.
    std::fs::write(dir.join("bad.gltf"), "{ not json").unwrap();
    let e = MeshData::load(&dir.join("bad.gltf")).unwrap_err();
    assert!(e.to_string().contains("bad.gltf"), "{e}");
    std::fs::write(dir.join("bad.obj"), "f 1 2 3\n").unwrap();
    assert!(MeshData::load(&dir.join("bad.obj")).is_err());
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn validation_catches_inconsistent_meshes() {
    let mut m = MeshData::plane(1.0);
    m.indices.push(99);
    assert!(m.validate().is_err());
    let mut m = MeshData::plane(1.0);
    m.uv0.as_mut().unwrap().pop();
    assert!(m.validate().unwrap_err().to_string().contains("uv0"));
    let mut m = MeshData::plane(1.0);
    m.positions[0][0] = f32::NAN;
    assert!(m.validate().is_err());
}

#[test]
fn benchmark_sphere_has_about_100k_triangles() {
    let m = MeshData::displaced_sphere(224);
    assert_eq!(m.triangle_count(), 99_904);
    assert_frames_sane(&m);
}

#[test]
fn computed_normals_do_not_depend_on_the_scale() {
    // A floor corner shared with two walls: +Y floor, +X and +Z walls.
    let base = MeshData {
        positions: vec![[0.0; 3], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0], [0.0, 1.0, 0.0]],
        indices: vec![0, 2, 1, 0, 1, 3, 0, 3, 2],
        ..MeshData::default()
    };
    let mut reference = base.clone();
    reference.generate_normals();
    for scale in [1e-20f32, 1e-6, 1e10, 1e19, 1e38] {
        let mut m = base.clone();
        m.positions
            .iter_mut()
            .for_each(|p| *p = p.map(|c| c * scale));
        m.generate_normals();
        for (a, b) in m
            .normals
            .unwrap()
            .iter()
            .zip(reference.normals.as_ref().unwrap())
        {
            let (a, b) = (Vec3::from(*a), Vec3::from(*b));
            assert!((a - b).length() < 1e-6, "scale {scale:e}: {a} vs {b}");
        }
    }
}

#[test]
fn bunny_loads_for_the_bakers_with_computed_normals() {
    let mesh = MeshData::load_obj(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../assets/meshes/bunny.obj"
    ))
    .expect("bunny");
    assert_eq!(mesh.positions.len(), 1839);
    assert_eq!(mesh.triangle_count(), 3674);
    let normals = mesh.vertex_normals().expect("normals");
    assert!(mesh.uv0.is_none() && mesh.tangents.is_none());
    assert!(
        normals
            .iter()
            .all(|n| (Vec3::from(*n).length() - 1.0).abs() < 1e-4)
    );
}

#[test]
fn bad_obj_input_is_an_error() {
    let dir = std::env::temp_dir().join(format!("shadeloom-mesh-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("tmp");
    let bad = dir.join("bad.obj");
    std::fs::write(&bad, "v 0 0 0\nv 1 0 0\nf 1 2 9\n").expect("write");
    assert!(MeshData::load_obj(&bad).is_err());
    let empty = dir.join("empty.obj");
    std::fs::write(&empty, "# nothing\n").expect("write");
    assert!(matches!(
        MeshData::load_obj(&empty),
        Err(MeshError::Empty { .. })
    ));
    assert!(MeshData::load_obj(dir.join("missing.obj")).is_err());
    // Hostile input: endless streams, long lines and counts over the limits, each with
    // the line where the limit was crossed.
    assert!(matches!(
        MeshData::load_obj("/dev/zero"),
        Err(MeshError::Input(e)) if matches!(*e, shadeloom_core::input::InputError::NotAFile { .. })
    ));
    let long = dir.join("long.obj");
    let face: String = (1..=20_000).map(|i| format!(" {i}")).collect();
    std::fs::write(&long, format!("v 0 0 0\nv 1 0 0\nv 0 1 0\nf{face}\n")).expect("write");
    let e = MeshData::load_obj(&long).unwrap_err();
    assert!(
        matches!(&e, MeshError::Limit { line: 4, error, .. } if error.which == Limit::LineBytes),
        "{e}"
    );
    assert!(e.to_string().contains("long.obj:4: "), "{e}");
    let limits = Limits {
        max_triangles: 2,
        ..Limits::default()
    };
    let many = dir.join("many.obj");
    std::fs::write(
        &many,
        "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf 1 2 3\nf 1 2 3\n",
    )
    .expect("write");
    assert!(matches!(
        MeshData::load_obj_with(&many, &limits),
        Err(MeshError::Limit { line: 6, error, .. }) if error.which == Limit::Triangles
    ));
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn baking_benchmark_sphere_has_the_stated_size_and_is_closed_and_outward() {
    let mesh = MeshData::baking_benchmark_sphere();
    assert_eq!(mesh.triangle_count(), 100_352);
    mesh.validate().expect("valid");
    // Closed: every undirected edge is used exactly twice, once per direction.
    let mut edges = std::collections::HashMap::new();
    for t in 0..mesh.triangle_count() {
        let [a, b, c] = mesh.triangle(t);
        for (p, q) in [(a, b), (b, c), (c, a)] {
            *edges.entry((p, q)).or_insert(0) += 1;
        }
    }
    assert!(
        edges
            .iter()
            .all(|(&(p, q), &n)| n == 1 && edges.get(&(q, p)) == Some(&1))
    );
    // Outward: the divergence theorem gives a positive volume near 4/3 pi.
    let p = |i: usize| mesh.position(i);
    let vol: f32 = (0..mesh.triangle_count())
        .map(|t| {
            let [a, b, c] = mesh.triangle(t);
            p(a).dot(p(b).cross(p(c))) / 6.0
        })
        .sum();
    assert!((vol - 4.18879).abs() < 0.1, "{vol}");
    let min_area = (0..mesh.triangle_count())
        .map(|t| {
            let [a, b, c] = mesh.triangle(t);
            (p(b) - p(a)).cross(p(c) - p(a)).length()
        })
        .fold(f32::INFINITY, f32::min);
    assert!(min_area > 0.0);
}

#[test]
fn validation_names_each_problem() {
    let mut m = MeshData {
        positions: vec![[0.0; 3], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]],
        indices: vec![0, 1, 2],
        ..Default::default()
    };
    assert!(m.validate().is_ok());
    let problem = |m: &MeshData| match m.validate() {
        Err(MeshError::Invalid { problem, .. }) => Some(problem),
        _ => None,
    };
    m.indices = vec![0, 1, 3];
    assert!(matches!(
        problem(&m),
        Some(MeshProblem::IndexOutOfRange { index: 3, .. })
    ));
    m.indices = vec![0, 1];
    assert_eq!(problem(&m), Some(MeshProblem::IndexCount(2)));
    m.indices = vec![0, 1, 2];
    m.normals = Some(vec![[0.0, 0.0, 1.0]]);
    assert!(matches!(
        problem(&m),
        Some(MeshProblem::AttributeCount {
            what: "normals",
            ..
        })
    ));
    m.normals = None;
    m.positions[1][1] = f32::NAN;
    assert_eq!(problem(&m), Some(MeshProblem::NonFinite(1)));
    // Empty meshes are valid for the bakers, not for drawing.
    assert!(MeshData::default().validate().is_ok());
    assert!(matches!(
        MeshData::default().validate_drawable(),
        Err(MeshError::Invalid {
            problem: MeshProblem::NoTriangles,
            ..
        })
    ));
}
