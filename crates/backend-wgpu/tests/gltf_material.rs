//! glTF assets with their own material, after Khronos' test models, built here: a quad with a
//! normal map whose right half has mirrored UVs (NormalTangentMirrorTest), with and without
//! tangents in the file and with a normal `scale`; a double-sided plane seen from behind
//! (the back of NormalTangentTest). The material draws the mapped world normal into a float
//! target, so the pixels are the normals.

use glam::Vec3;
use shadeloom_assets::MeshData;
use shadeloom_assets::mesh::gltf_material::{
    GltfMaterial, double_sided, load_mesh_with_material, uv_transform_rows,
};
use shadeloom_core::SceneInfo;
use shadeloom_wgpu::gltf_material::sampler_descriptor;
use shadeloom_wgpu::*;
use std::path::{Path, PathBuf};

use crate::support;

/// Shows the world normal of `mesh_normal` (a perturb-normal of `@mesh.normal`).
const NORMAL_MATERIAL: &str = r#"Material(
    name: "normal",
    textures: { "n": (source: "@mesh.normal", color_space: "linear") },
    nodes: { "mesh_normal": (kind: "perturb-normal", inputs: { "map": "n" }) },
    outputs: { "color": ("mesh_normal", "normal") },
)"#;

struct Vertex {
    position: [f32; 3],
    uv: [f32; 2],
    tangent: [f32; 4],
}

fn scratch(name: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR"))
        .join(format!("gltf-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// A .gltf of one primitive facing +z (normal (0, 0, 1)) with a `quad.bin` buffer and, when
/// given, `texture.png` as its one texture.
fn write_gltf(
    dir: &Path,
    vertices: &[Vertex],
    indices: &[u32],
    with_tangents: bool,
    material: &str,
) -> PathBuf {
    let mut bin: Vec<u8> = Vec::new();
    let n = vertices.len();
    for v in vertices {
        bin.extend(v.position.iter().flat_map(|f| f.to_le_bytes()));
    }
    for _ in vertices {
        bin.extend([0.0f32, 0.0, 1.0].iter().flat_map(|f| f.to_le_bytes()));
    }
    for v in vertices {
        bin.extend(v.uv.iter().flat_map(|f| f.to_le_bytes()));
    }
    let tangent_offset = bin.len();
    if with_tangents {
        for v in vertices {
            bin.extend(v.tangent.iter().flat_map(|f| f.to_le_bytes()));
        }
    }
    let index_offset = bin.len();
    bin.extend(indices.iter().flat_map(|i| i.to_le_bytes()));
    std::fs::write(dir.join("quad.bin"), &bin).unwrap();
    let (mut min, mut max) = ([f32::MAX; 3], [f32::MIN; 3]);
    for v in vertices {
        for c in 0..3 {
            min[c] = min[c].min(v.position[c]);
            max[c] = max[c].max(v.position[c]);
        }
    }
    let view = |offset: usize, len: usize| {
        format!(r#"{{"buffer":0,"byteOffset":{offset},"byteLength":{len}}}"#)
    };
    let mut views = vec![
        view(0, n * 12),
        view(n * 12, n * 12),
        view(n * 24, n * 8),
        view(index_offset, indices.len() * 4),
    ];
    let accessor = |view: usize, ty: &str, count: usize, component: u32| {
        format!(
            r#"{{"bufferView":{view},"componentType":{component},"count":{count},"type":"{ty}"}}"#
        )
    };
    let mut accessors = vec![
        format!(
            r#"{{"bufferView":0,"componentType":5126,"count":{n},"type":"VEC3","min":{min:?},"max":{max:?}}}"#
        ),
        accessor(1, "VEC3", n, 5126),
        accessor(2, "VEC2", n, 5126),
        accessor(3, "SCALAR", indices.len(), 5125),
    ];
    let mut attributes = r#""POSITION":0,"NORMAL":1,"TEXCOORD_0":2"#.to_string();
    if with_tangents {
        views.push(view(tangent_offset, n * 16));
        accessors.push(accessor(4, "VEC4", n, 5126));
        attributes.push_str(r#","TANGENT":4"#);
    }
    let json = format!(
        r#"{{
  "asset": {{"version": "2.0"}},
  "scene": 0,
  "scenes": [{{"nodes": [0]}}],
  "nodes": [{{"mesh": 0}}],
  "meshes": [{{"primitives": [{{"attributes": {{{attributes}}}, "indices": 3, "material": 0}}]}}],
  "materials": [{material}],
  "textures": [{{"source": 0, "sampler": 0}}],
  "samplers": [{{"wrapS": 33071, "wrapT": 33648, "magFilter": 9728}}],
  "images": [{{"uri": "texture.png"}}],
  "buffers": [{{"uri": "quad.bin", "byteLength": {}}}],
  "bufferViews": [{}],
  "accessors": [{}]
}}"#,
        bin.len(),
        views.join(","),
        accessors.join(",")
    );
    let path = dir.join("quad.gltf");
    std::fs::write(&path, json).unwrap();
    path
}

/// `graph` compiled for `mesh`'s attributes with the asset's own textures, samplers and
/// factors bound (and `env`, where the material reads an environment).
fn gltf_bound_material(
    renderer: &Renderer,
    graph: &shadeloom_core::Graph,
    mesh: &MeshData,
    gltf: &GltfMaterial,
    env: Option<&Environment>,
) -> GpuMaterial {
    let scene = SceneInfo {
        attributes: mesh.attributes(),
    };
    let compiled = shadeloom_core::compile(graph, &scene).unwrap();
    let mut resources = TextureResources::new(".");
    if let Some(env) = env {
        resources.set_environment(env.clone());
    }
    gltf.register(renderer, &mut resources).unwrap();
    let mut material = GpuMaterial::from_compiled(renderer, &compiled, &mut resources).unwrap();
    gltf.apply(&mut material).unwrap();
    material
}

/// Renders the material on the asset and returns the float pixels.
fn render_normals(renderer: &Renderer, asset: &Path, eye: Vec3) -> image::Rgba32FImage {
    let (mesh, gltf) = load_mesh_with_material(asset.to_str().unwrap()).unwrap();
    let registry = shadeloom_techniques::registry();
    let graph =
        shadeloom_core::material::load_str(NORMAL_MATERIAL, "normal.ron", &registry).unwrap();
    let material = gltf_bound_material(renderer, &graph, &mesh, &gltf, None);
    let gpu_mesh = renderer.upload_mesh(&mesh).unwrap();
    let target = renderer
        .create_target(64, 64, TargetFormat::Rgba32Float)
        .unwrap();
    let scene = Scene {
        camera: Camera::look_at(eye, Vec3::ZERO),
        ..Scene::default()
    };
    let frame = FrameUniform::new(&scene, 1.0).unwrap();
    renderer
        .render(&material, &gpu_mesh, &frame, &target, [9.0, 9.0, 9.0, 1.0])
        .unwrap();
    renderer.read_target(&target).unwrap().to_linear_f32()
}

fn pixel(image: &image::Rgba32FImage, x: u32, y: u32) -> Vec3 {
    let p = image.get_pixel(x, y).0;
    Vec3::new(p[0], p[1], p[2])
}

fn assert_near(found: Vec3, wanted: Vec3, what: &str) {
    assert!(
        (found - wanted).length() < 0.02,
        "{what}: normal {found}, wanted {wanted}"
    );
}

/// Left half u = 0..1 along +x; right half mirrored (u = 1..0 along +x), as in Khronos'
/// NormalTangentMirrorTest; v runs down the image (+y up in the world). The correct tangents:
/// (1, 0, 0, +1) left, (-1, 0, 0, -1) right (bitangent N x T w = +y on both).
fn mirrored_quad() -> (Vec<Vertex>, Vec<u32>) {
    let mut vertices = Vec::new();
    let mut indices = Vec::new();
    for (x0, x1, u0, u1, tangent) in [
        (-1.0, 0.0, 0.0, 1.0, [1.0, 0.0, 0.0, 1.0]),
        (0.0, 1.0, 1.0, 0.0, [-1.0, 0.0, 0.0, -1.0]),
    ] {
        let base = vertices.len() as u32;
        for (x, y, u, v) in [
            (x0, -1.0, u0, 1.0),
            (x1, -1.0, u1, 1.0),
            (x1, 1.0, u1, 0.0),
            (x0, 1.0, u0, 0.0),
        ] {
            vertices.push(Vertex {
                position: [x, y, 0.0],
                uv: [u, v],
                tangent,
            });
        }
        indices.extend([0, 1, 2, 0, 2, 3].map(|i| base + i));
    }
    (vertices, indices)
}

#[test]
fn normal_map_on_mirrored_uvs_tilts_the_same_way_on_both_halves() {
    let Some(renderer) = test_renderer() else {
        return;
    };
    // A normal map tilted towards the texture's up (green): tangent-space (0, 0.6, 0.8).
    let texel = [128u8, 204, 230, 255];
    let tangent_space = Vec3::new(0.0, 0.6, 0.8);
    let (vertices, indices) = mirrored_quad();
    for (with_tangents, scale) in [(true, 1.0f32), (false, 1.0), (true, 0.5)] {
        let dir = scratch(&format!("mirror-{with_tangents}-{scale}"));
        image::RgbaImage::from_pixel(4, 4, image::Rgba(texel))
            .save(dir.join("texture.png"))
            .unwrap();
        let material = format!(
            r#"{{"normalTexture": {{"index": 0, "scale": {scale}}}, "doubleSided": false}}"#
        );
        let asset = write_gltf(&dir, &vertices, &indices, with_tangents, &material);
        let image = render_normals(&renderer, &asset, Vec3::new(0.0, 0.0, 3.0));
        // Decoded as the texture holds it (8-bit), then scaled in xy as glTF's `scale` says.
        let decoded = Vec3::new(
            f32::from(texel[0]) / 255.0 * 2.0 - 1.0,
            f32::from(texel[1]) / 255.0 * 2.0 - 1.0,
            f32::from(texel[2]) / 255.0 * 2.0 - 1.0,
        );
        assert!((decoded.normalize() - tangent_space).length() < 0.02);
        let wanted = (decoded * Vec3::new(scale, scale, 1.0)).normalize();
        let what = format!("tangents in file: {with_tangents}, scale {scale}");
        // World = tangent space here on both halves (T = +-x, B = +y, N = +z).
        assert_near(pixel(&image, 20, 32), wanted, &format!("{what}, left half"));
        assert_near(
            pixel(&image, 44, 32),
            wanted,
            &format!("{what}, mirrored half"),
        );
        let _ = std::fs::remove_dir_all(&dir);
    }
}

#[test]
fn double_sided_plane_is_drawn_from_behind_with_the_normal_towards_the_viewer() {
    let Some(renderer) = test_renderer() else {
        return;
    };
    let (vertices, indices) = mirrored_quad();
    for double in [true, false] {
        let dir = scratch(&format!("double-{double}"));
        // A flat normal map: the mapped normal is the surface's.
        image::RgbaImage::from_pixel(1, 1, image::Rgba([128, 128, 255, 255]))
            .save(dir.join("texture.png"))
            .unwrap();
        let material = format!(r#"{{"normalTexture": {{"index": 0}}, "doubleSided": {double}}}"#);
        let asset = write_gltf(&dir, &vertices, &indices, true, &material);
        let front = render_normals(&renderer, &asset, Vec3::new(0.0, 0.0, 3.0));
        assert_near(
            pixel(&front, 32, 32),
            Vec3::Z,
            &format!("double {double}, front"),
        );
        let back = render_normals(&renderer, &asset, Vec3::new(0.0, 0.0, -3.0));
        if double {
            for (x, y) in [(20, 32), (44, 32), (32, 20)] {
                assert_near(pixel(&back, x, y), -Vec3::Z, "double-sided, from behind");
            }
        } else {
            assert_eq!(
                pixel(&back, 32, 32),
                Vec3::splat(9.0),
                "single-sided: culled from behind"
            );
        }
        let _ = std::fs::remove_dir_all(&dir);
    }
}

#[test]
fn gltf_sampler_factors_and_texture_transform_reach_the_material() {
    let dir = scratch("sampler");
    image::RgbaImage::from_pixel(2, 2, image::Rgba([10, 20, 30, 255]))
        .save(dir.join("texture.png"))
        .unwrap();
    let (vertices, indices) = mirrored_quad();
    let material = r#"{"normalTexture": {"index": 0, "scale": 0.25, "texCoord": 0,
            "extensions": {"KHR_texture_transform": {"offset": [0.25, 0.5], "texCoord": 1}}},
        "occlusionTexture": {"index": 0, "strength": 0.5},
        "pbrMetallicRoughness": {"baseColorFactor": [0.5, 0.25, 1.0, 1.0],
            "baseColorTexture": {"index": 0, "extensions": {"KHR_texture_transform":
                {"offset": [0.5, 0.25], "rotation": 1.5707964, "scale": [2.0, 3.0], "texCoord": 1}}}},
        "emissiveFactor": [1.0, 0.5, 0.0]}"#;
    let asset = write_gltf(&dir, &vertices, &indices, true, material);
    let m = GltfMaterial::load(&asset).unwrap();
    assert!(!m.double_sided);
    assert_eq!((m.normal_scale, m.occlusion_strength), (0.25, 0.5));
    assert_eq!(m.base_color_factor, [0.5, 0.25, 1.0, 1.0]);
    let base = m.textures[0].as_ref().expect("base colour texture");
    assert!(base.data.srgb && !m.textures[1].as_ref().unwrap().data.srgb);
    assert!(m.textures[3].is_none() && m.textures[4].is_none());
    assert_eq!(
        base.texcoord, 1,
        "KHR_texture_transform's texCoord overrides"
    );
    // wrapS CLAMP_TO_EDGE, wrapT MIRRORED_REPEAT, magFilter NEAREST, no minFilter.
    let sampler = sampler_descriptor(&base.sampler);
    assert_eq!(sampler.address_mode_u, wgpu::AddressMode::ClampToEdge);
    assert_eq!(sampler.address_mode_v, wgpu::AddressMode::MirrorRepeat);
    assert_eq!(sampler.mag_filter, wgpu::FilterMode::Nearest);
    assert_eq!(sampler.min_filter, wgpu::FilterMode::Linear);
    // The extension's reference: translation * rotation * scale, GLSL column-major.
    let (s, c) = 1.5707964f32.sin_cos();
    let reference = glam::Mat3::from_cols(
        glam::Vec3::new(1.0, 0.0, 0.0),
        glam::Vec3::new(0.0, 1.0, 0.0),
        glam::Vec3::new(0.5, 0.25, 1.0),
    ) * glam::Mat3::from_cols(
        glam::Vec3::new(c, s, 0.0),
        glam::Vec3::new(-s, c, 0.0),
        glam::Vec3::Z,
    ) * glam::Mat3::from_diagonal(glam::Vec3::new(2.0, 3.0, 1.0));
    for uv in [[0.0, 0.0], [1.0, 0.0], [0.3, 0.7]] {
        let want = reference * glam::Vec3::new(uv[0], uv[1], 1.0);
        let rows = base.uv_rows;
        let got = [0, 1].map(|r| rows[r][0] * uv[0] + rows[r][1] * uv[1] + rows[r][2]);
        assert!((got[0] - want.x).abs() < 1e-5 && (got[1] - want.y).abs() < 1e-5);
    }
    assert_eq!(
        uv_transform_rows([0.0; 2], 0.0, [1.0; 2]),
        [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0]]
    );
    // The normal texture's transform comes from the raw extension JSON; occlusion has none.
    let normal = m.textures[1].as_ref().unwrap();
    assert_eq!(normal.uv_rows, [[1.0, 0.0, 0.25], [0.0, 1.0, 0.5]]);
    assert_eq!(normal.texcoord, 1);
    let occlusion = m.textures[2].as_ref().unwrap();
    assert_eq!(
        occlusion.uv_rows,
        uv_transform_rows([0.0; 2], 0.0, [1.0; 2])
    );
    assert_eq!(occlusion.texcoord, 0);
    let values = m.values();
    let get = |name: &str| {
        values
            .iter()
            .find(|(n, _)| n == name)
            .map(|(_, v)| v.clone())
    };
    assert_eq!(get("mesh_normal.strength"), Some(vec![0.25]));
    assert_eq!(get("mesh_occlusion.strength"), Some(vec![0.5]));
    assert_eq!(get("mesh_base_color_texcoord.value"), Some(vec![1.0]));
    assert_eq!(get("mesh_emissive_factor.value"), Some(vec![1.0, 0.5, 0.0]));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn double_sided_adds_a_reversed_flipped_copy() {
    let mut mesh = MeshData::plane(2.0);
    mesh.generate_tangents();
    let both = double_sided(&mesh);
    let n = mesh.positions.len();
    assert_eq!(both.positions.len(), 2 * n);
    assert_eq!(both.indices.len(), 2 * mesh.indices.len());
    let (normals, tangents) = (
        both.normals.as_ref().unwrap(),
        both.tangents.as_ref().unwrap(),
    );
    for i in 0..n {
        assert_eq!(normals[n + i], normals[i].map(|c| -c));
        assert_eq!(tangents[n + i], tangents[i].map(|c| -c));
    }
    // Same triangles, other winding: the geometric normal of each copy is the negated one.
    let face = |m: &MeshData, t: usize| {
        let p = |k: usize| Vec3::from(m.positions[m.indices[3 * t + k] as usize]);
        (p(1) - p(0)).cross(p(2) - p(0)).normalize()
    };
    let count = mesh.indices.len() / 3;
    for t in 0..count {
        assert_near(face(&both, count + t), -face(&both, t), "winding");
    }
    both.validate().unwrap();
}

#[test]
fn the_assets_sampler_is_used_not_the_bindings() {
    let Some(renderer) = test_renderer() else {
        return;
    };
    // Two texels across u: flat, then tilted up. The asset's sampler filters NEAREST (the
    // binding's default is linear): u = 0.61 reads the tilted texel exactly, u = 0.33 the
    // flat one; linear filtering would blend them by about 30 %.
    let dir = scratch("nearest");
    let mut map = image::RgbaImage::new(2, 1);
    map.put_pixel(0, 0, image::Rgba([128, 128, 255, 255]));
    map.put_pixel(1, 0, image::Rgba([128, 204, 230, 255]));
    map.save(dir.join("texture.png")).unwrap();
    let (vertices, indices) = mirrored_quad();
    let asset = write_gltf(
        &dir,
        &vertices,
        &indices,
        true,
        r#"{"normalTexture": {"index": 0}}"#,
    );
    let image = render_normals(&renderer, &asset, Vec3::new(0.0, 0.0, 3.0));
    let tilted = Vec3::new(
        128.0 / 255.0 * 2.0 - 1.0,
        204.0 / 255.0 * 2.0 - 1.0,
        230.0 / 255.0 * 2.0 - 1.0,
    )
    .normalize();
    let flat = Vec3::new(128.0 / 255.0 * 2.0 - 1.0, 128.0 / 255.0 * 2.0 - 1.0, 1.0).normalize();
    assert_near(pixel(&image, 20, 32), tilted, "u = 0.61, nearest");
    assert_near(pixel(&image, 12, 32), flat, "u = 0.33, nearest");
    let _ = std::fs::remove_dir_all(&dir);
}

/// `examples/materials/gltf_ibl.ron` on an asset whose base colour is red | green (nearest),
/// with and without a KHR_texture_transform that shifts u by half: the left of the quad turns
/// from red to green.
#[test]
fn starter_material_reads_the_assets_base_colour_through_its_texture_transform() {
    let Some(renderer) = test_renderer() else {
        return;
    };
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    // Small bakes: the test reads the base colour, not the lighting's accuracy.
    let env = support::small_courtyard(&renderer);
    let registry = shadeloom_techniques::registry();
    let graph = shadeloom_core::material::load_file(
        &root.join("examples/materials/gltf_ibl.ron"),
        &registry,
    )
    .unwrap();
    let (vertices, indices) = mirrored_quad();
    let mut colours = Vec::new();
    for transform in [
        "",
        r#", "extensions": {"KHR_texture_transform": {"offset": [0.5, 0.0]}}"#,
    ] {
        let dir = scratch(&format!("starter-{}", transform.len()));
        let mut map = image::RgbaImage::new(2, 1);
        map.put_pixel(0, 0, image::Rgba([230, 20, 20, 255]));
        map.put_pixel(1, 0, image::Rgba([20, 230, 20, 255]));
        map.save(dir.join("texture.png")).unwrap();
        let material = format!(
            r#"{{"pbrMetallicRoughness": {{"baseColorTexture": {{"index": 0{transform}}}}}}}"#
        );
        let asset = write_gltf(&dir, &vertices, &indices, true, &material);
        let (mesh, gltf) = load_mesh_with_material(asset.to_str().unwrap()).unwrap();
        let material = gltf_bound_material(&renderer, &graph, &mesh, &gltf, Some(&env));
        let target = renderer
            .create_target(64, 64, TargetFormat::Rgba32Float)
            .unwrap();
        let frame = FrameUniform::new(
            &Scene {
                camera: Camera::look_at(Vec3::new(0.0, 0.0, 3.0), Vec3::ZERO),
                ..Scene::default()
            },
            1.0,
        )
        .unwrap();
        renderer
            .render(
                &material,
                &renderer.upload_mesh(&mesh).unwrap(),
                &frame,
                &target,
                [0.0; 4],
            )
            .unwrap();
        colours.push(pixel(
            &renderer.read_target(&target).unwrap().to_linear_f32(),
            12,
            32,
        ));
        let _ = std::fs::remove_dir_all(&dir);
    }
    let (plain, shifted) = (colours[0], colours[1]);
    assert!(
        plain.x > 3.0 * plain.y,
        "u = 0.33 reads the red texel: {plain}"
    );
    assert!(
        shifted.y > 3.0 * shifted.x,
        "u + 0.5 reads the green texel: {shifted}"
    );
}
