//! The project's own glTF asset for the glTF normal-map oracle: a torus with MikkTSpace
//! tangents (as glTF asks of an exporter, `MeshData::generate_tangents`) and one
//! metallic-roughness material whose `normalTexture` is the brick normal map, written as glTF
//! 2.0 JSON with its buffer and image embedded as data URIs, so the page hands it to three's
//! `GLTFLoader.parseAsync` as a user's asset, textures and tangents from the file.

use glam::Mat4;
use shadeloom_assets::MeshData;
use shadeloom_assets::texture::{Texels, pattern_texture};
use shadeloom_core::{ColorSpace, TextureDimension};

/// The material's factors, which the slot side copies from GLTFLoader's material.
pub const BASE_COLOR: [f32; 4] = [0.69, 0.56, 0.44, 1.0];
pub const METALLIC: f32 = 0.1;
pub const ROUGHNESS: f32 = 0.45;

/// glTF's accessor component types and buffer-view targets.
const FLOAT: u32 = 5126;
const UNSIGNED_INT: u32 = 5125;
const ARRAY_BUFFER: u32 = 34962;
const ELEMENT_ARRAY_BUFFER: u32 = 34963;

/// The tilted torus, its tangents generated as a glTF exporter does.
pub fn torus() -> MeshData {
    let mut mesh = MeshData::torus(0.55, 0.25, 48, 24);
    mesh.transform(Mat4::from_rotation_x(0.9));
    assert!(mesh.generate_tangents(), "the torus has normals and uvs");
    mesh
}

/// The brick normal map (`@bricks_normal`, the normal slot's source) as PNG bytes.
fn normal_png() -> Vec<u8> {
    let data = pattern_texture("@bricks_normal", TextureDimension::D2, ColorSpace::Linear)
        .expect("a pattern")
        .expect("its texels")
        .base_level();
    let Texels::Unorm8(bytes) = data.texels else {
        panic!("the brick normal map is 8-bit");
    };
    let image = image::RgbaImage::from_raw(data.width, data.height, bytes).unwrap();
    let mut png = Vec::new();
    image
        .write_to(&mut std::io::Cursor::new(&mut png), image::ImageFormat::Png)
        .unwrap();
    png
}

/// `mesh` as a glTF 2.0 asset (JSON) with one material, the brick normal map as its
/// `normalTexture` (repeat wrapping).
pub fn asset(mesh: &MeshData) -> serde_json::Value {
    let normals = mesh.normals.as_ref().expect("normals");
    let tangents = mesh.tangents.as_ref().expect("tangents");
    let uvs = mesh.uv0.as_ref().expect("uvs");
    let mut buffer: Vec<u8> = Vec::new();
    let mut views = Vec::new();
    let mut accessors = Vec::new();
    let mut push = |floats: Vec<f32>, kind: &str, count: usize, extra: serde_json::Value| {
        let offset = buffer.len();
        buffer.extend(floats.iter().flat_map(|f| f.to_le_bytes()));
        views.push(serde_json::json!({
            "buffer": 0, "byteOffset": offset, "byteLength": buffer.len() - offset,
            "target": ARRAY_BUFFER,
        }));
        let mut accessor = serde_json::json!({
            "bufferView": views.len() - 1, "componentType": FLOAT, "count": count, "type": kind,
        });
        if let (Some(a), Some(e)) = (accessor.as_object_mut(), extra.as_object()) {
            a.extend(e.clone());
        }
        accessors.push(accessor);
        accessors.len() - 1
    };
    let (min, max) = mesh.bounds();
    let count = mesh.vertex_count();
    let position = push(
        mesh.positions.iter().flatten().copied().collect(),
        "VEC3",
        count,
        serde_json::json!({ "min": min.to_array(), "max": max.to_array() }),
    );
    let normal = push(
        normals.iter().flatten().copied().collect(),
        "VEC3",
        count,
        serde_json::json!({}),
    );
    let tangent = push(
        tangents.iter().flatten().copied().collect(),
        "VEC4",
        count,
        serde_json::json!({}),
    );
    let uv = push(
        uvs.iter().flatten().copied().collect(),
        "VEC2",
        count,
        serde_json::json!({}),
    );
    let offset = buffer.len();
    buffer.extend(mesh.indices.iter().flat_map(|i| i.to_le_bytes()));
    views.push(serde_json::json!({
        "buffer": 0, "byteOffset": offset, "byteLength": buffer.len() - offset,
        "target": ELEMENT_ARRAY_BUFFER,
    }));
    accessors.push(serde_json::json!({
        "bufferView": views.len() - 1, "componentType": UNSIGNED_INT,
        "count": mesh.indices.len(), "type": "SCALAR",
    }));
    let indices = accessors.len() - 1;
    serde_json::json!({
        "asset": { "version": "2.0", "generator": "shadeloom tests/hosts/three_tsl/gltf.rs" },
        "scene": 0,
        "scenes": [{ "nodes": [0] }],
        "nodes": [{ "mesh": 0 }],
        "meshes": [{ "primitives": [{
            "attributes": {
                "POSITION": position, "NORMAL": normal, "TANGENT": tangent, "TEXCOORD_0": uv,
            },
            "indices": indices,
            "material": 0,
        }] }],
        "materials": [{
            "pbrMetallicRoughness": {
                "baseColorFactor": BASE_COLOR, "metallicFactor": METALLIC,
                "roughnessFactor": ROUGHNESS,
            },
            "normalTexture": { "index": 0 },
        }],
        "textures": [{ "source": 0, "sampler": 0 }],
        "samplers": [{ "wrapS": 10497, "wrapT": 10497, "magFilter": 9729, "minFilter": 9987 }],
        "images": [{
            "uri": format!("data:image/png;base64,{}", base64::encode(normal_png())),
        }],
        "buffers": [{
            "byteLength": buffer.len(),
            "uri": format!("data:application/octet-stream;base64,{}", base64::encode(&buffer)),
        }],
        "bufferViews": views,
        "accessors": accessors,
    })
}
