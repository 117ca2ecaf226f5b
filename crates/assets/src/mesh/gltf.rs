//! glTF input that may be hostile: the file and every buffer it names are read through
//! [`shadeloom_core::input`] (regular files only, bounded sizes, URIs inside the asset roots;
//! `gltf::import` would read `/dev/zero` or `../../etc/passwd` as asked, and panics on a
//! percent-escape that is not UTF-8), and the node hierarchy is walked once per node (a node
//! that is its own descendant, or has two parents, is an error instead of an endless or
//! exponential walk).

use super::MeshData;
use crate::error::{MeshError, UriError};
use glam::Mat4;
use shadeloom_core::Limits;
use shadeloom_core::input::{self, AssetRoots};
use shadeloom_core::limits::Limit;
use std::path::Path;

fn load_err(path: &Path, message: impl Into<String>) -> MeshError {
    MeshError::Load {
        path: path.to_path_buf(),
        message: message.into(),
    }
}

/// The document and its buffers. `roots` bounds the buffer URIs (relative ones resolve
/// against the glTF file's directory, which is always a root).
pub fn import(
    path: &Path,
    limits: &Limits,
    roots: &AssetRoots,
) -> Result<(gltf::Document, Vec<gltf::buffer::Data>), MeshError> {
    let bytes = input::read_bounded(path, Limit::FileBytes, limits.max_file_bytes)?;
    let gltf::Gltf { document, mut blob } = parse(path, &bytes)?;
    let dir = path
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    let roots = roots.rebased(dir);
    let mut buffers = Vec::new();
    for buffer in document.buffers() {
        let name = || {
            buffer
                .name()
                .map_or(format!("buffer {}", buffer.index()), |n| {
                    format!("buffer {} (`{n}`)", buffer.index())
                })
        };
        let mut data = match buffer.source() {
            gltf::buffer::Source::Bin => blob
                .take()
                .ok_or_else(|| load_err(path, format!("{}: the GLB has no BIN chunk", name())))?,
            gltf::buffer::Source::Uri(uri) => {
                read_uri(uri, limits, &roots).map_err(|error| MeshError::Uri {
                    path: path.to_path_buf(),
                    what: name(),
                    uri: uri.to_string(),
                    error,
                })?
            }
        };
        if data.len() < buffer.length() {
            return Err(load_err(
                path,
                format!(
                    "{}: {} bytes, but the file declares {}",
                    name(),
                    data.len(),
                    buffer.length()
                ),
            ));
        }
        // As `gltf::import` does: readers may assume 4-byte aligned ends.
        while data.len() % 4 != 0 {
            data.push(0);
        }
        buffers.push(gltf::buffer::Data(data));
    }
    Ok((document, buffers))
}

/// Parses and validates a glTF / GLB. `gltf-json`'s validator indexes the accessor list with
/// a primitive's POSITION index unchecked (found by `fuzz/run.sh mesh_readers`); that index is
/// checked first, and any other panic of the validator on input it did not anticipate is
/// reported as an error instead of taking the caller down.
fn parse(path: &Path, bytes: &[u8]) -> Result<gltf::Gltf, MeshError> {
    // `gltf::binary` subtracts the 12-byte header from the declared length unchecked (an
    // overflow panic where overflow checks are on; found by fuzzing too).
    if bytes.starts_with(b"glTF") {
        let declared = bytes
            .get(8..12)
            .map(|b| u32::from_le_bytes([b[0], b[1], b[2], b[3]]));
        if !declared.is_some_and(|n| (12..=bytes.len() as u64).contains(&u64::from(n))) {
            return Err(load_err(
                path,
                format!(
                    "GLB header declares {} bytes, the file has {}",
                    declared.unwrap_or(0),
                    bytes.len()
                ),
            ));
        }
    }
    let unvalidated = gltf::Gltf::from_slice_without_validation(bytes)
        .map_err(|e| load_err(path, e.to_string()))?;
    let root = unvalidated.document.as_json();
    for (m, mesh) in root.meshes.iter().enumerate() {
        for (p, prim) in mesh.primitives.iter().enumerate() {
            let attributes = prim.attributes.iter().map(|(s, i)| (Some(s), i));
            for (semantic, index) in attributes.chain(prim.indices.iter().map(|i| (None, i))) {
                let what =
                    semantic.map_or("the indices".to_string(), |s| format!("attribute {s:?}"));
                let Some(accessor) = root.accessors.get(index.value()) else {
                    return Err(load_err(
                        path,
                        format!(
                            "mesh {m} primitive {p}: {what} names accessor {}, but there are {}",
                            index.value(),
                            root.accessors.len()
                        ),
                    ));
                };
                if !accessor_fits(semantic, accessor) {
                    return Err(load_err(
                        path,
                        format!(
                            "mesh {m} primitive {p}: {what} uses accessor {} of type {}, which the glTF spec does not allow there",
                            index.value(),
                            accessor_type(accessor)
                        ),
                    ));
                }
            }
        }
    }
    std::panic::catch_unwind(|| gltf::Gltf::from_slice(bytes))
        .map_err(|_| {
            load_err(
                path,
                "the glTF validator rejected the file (internal panic caught)",
            )
        })?
        .map_err(|e| load_err(path, e.to_string()))
}

/// Whether an accessor's type is one the spec allows for `semantic` (`None`: indices). The
/// readers assume it (a `VEC2` POSITION tripped an assertion in `gltf`; found by fuzzing).
fn accessor_fits(
    semantic: Option<&gltf::json::validation::Checked<gltf::json::mesh::Semantic>>,
    accessor: &gltf::json::Accessor,
) -> bool {
    use gltf::json::accessor::{ComponentType as C, GenericComponentType, Type as T};
    use gltf::json::mesh::Semantic as S;
    use gltf::json::validation::Checked::Valid;
    let (Valid(ty), Valid(GenericComponentType(component))) =
        (&accessor.type_, &accessor.component_type)
    else {
        return false;
    };
    let float_or_unorm = matches!(component, C::F32 | C::U8 | C::U16);
    match semantic {
        None => *ty == T::Scalar && matches!(component, C::U8 | C::U16 | C::U32),
        Some(Valid(S::Positions | S::Normals)) => *ty == T::Vec3 && *component == C::F32,
        Some(Valid(S::Tangents)) => *ty == T::Vec4 && *component == C::F32,
        Some(Valid(S::TexCoords(_))) => *ty == T::Vec2 && float_or_unorm,
        Some(Valid(S::Colors(_))) => matches!(ty, T::Vec3 | T::Vec4) && float_or_unorm,
        // Joints, weights and extras are not read here.
        _ => true,
    }
}

/// `Vec2 of F32`, as the messages show an accessor's type.
fn accessor_type(accessor: &gltf::json::Accessor) -> String {
    use gltf::json::validation::Checked::Valid;
    match (&accessor.type_, &accessor.component_type) {
        (Valid(ty), Valid(c)) => format!("{ty:?} of {:?}", c.0),
        _ => "(invalid)".into(),
    }
}

/// The bytes a buffer URI names: a base64 `data:` URI, or a file inside `roots`.
pub fn read_uri(uri: &str, limits: &Limits, roots: &AssetRoots) -> Result<Vec<u8>, UriError> {
    if let Some(rest) = uri.strip_prefix("data:") {
        let encoded = rest.split_once(";base64,").map_or(rest, |(_, b)| b);
        return Ok(base64::decode(encoded)?);
    }
    let relative = if let Some(rest) = uri.strip_prefix("file://").or(uri.strip_prefix("file:")) {
        rest.to_string()
    } else if uri.contains(':') {
        return Err(UriError::Scheme);
    } else {
        urlencoding::decode(uri)
            .map_err(|_| UriError::Escapes)?
            .into_owned()
    };
    let file = roots.resolve(&relative)?;
    Ok(input::read_bounded(
        &file,
        Limit::FileBytes,
        limits.max_file_bytes,
    )?)
}

/// Every node of `scene` with its world transform, each node once. A node reached twice (a
/// cycle, or a node with two parents, both forbidden by the glTF spec) is an error.
pub fn scene_nodes<'a>(
    path: &Path,
    scene: &gltf::Scene<'a>,
    node_count: usize,
) -> Result<Vec<(gltf::Node<'a>, Mat4)>, MeshError> {
    let mut seen = vec![false; node_count];
    let mut out = Vec::new();
    let mut stack: Vec<(gltf::Node, Mat4)> = scene.nodes().map(|n| (n, Mat4::IDENTITY)).collect();
    while let Some((node, parent)) = stack.pop() {
        let visited = seen
            .get_mut(node.index())
            .ok_or_else(|| load_err(path, format!("node {} does not exist", node.index())))?;
        if *visited {
            return Err(load_err(
                path,
                format!(
                    "node {} is reached twice: the node hierarchy has a cycle or a node with two parents",
                    node.index()
                ),
            ));
        }
        *visited = true;
        let world = parent * Mat4::from_cols_array_2d(&node.transform().matrix());
        stack.extend(node.children().map(|c| (c, world)));
        out.push((node, world));
    }
    Ok(out)
}

/// The triangle primitives of the default scene of a `.gltf` / `.glb` file in one mesh, node
/// transforms applied; an attribute is kept only when every primitive has it. Nothing is
/// generated here ([`MeshData::load_with`] does that).
pub fn load_gltf(path: &Path, limits: &Limits, roots: &AssetRoots) -> Result<MeshData, MeshError> {
    let err = |message: String| MeshError::Load {
        path: path.to_path_buf(),
        message,
    };
    let (doc, buffers) = import(path, limits, roots)?;
    let scene = doc
        .default_scene()
        .or_else(|| doc.scenes().next())
        .ok_or_else(|| err("no scene".into()))?;
    let mut parts = Vec::new();
    // Instancing a shared mesh costs its size every time: count before reading.
    let (mut vertices, mut triangles) = (0u64, 0u64);
    let over = |which: Limit, what: &str, found: u64| {
        limits
            .check(which, what, found)
            .map_err(|error| MeshError::Limit {
                path: path.to_path_buf(),
                line: 0,
                error: Box::new(error),
            })
    };
    for (node, world) in scene_nodes(path, &scene, doc.nodes().len())? {
        if let Some(mesh) = node.mesh() {
            for prim in mesh.primitives() {
                if prim.mode() != gltf::mesh::Mode::Triangles {
                    continue;
                }
                let Some(position_accessor) = prim.get(&gltf::Semantic::Positions) else {
                    continue;
                };
                let count = position_accessor.count() as u64;
                vertices += count;
                triangles += prim.indices().map_or(count, |a| a.count() as u64) / 3;
                over(
                    Limit::Vertices,
                    "the number of vertices (meshes instanced)",
                    vertices,
                )?;
                over(
                    Limit::Triangles,
                    "the number of triangles (meshes instanced)",
                    triangles,
                )?;
                let reader = prim.reader(|b| buffers.get(b.index()).map(|d| &d.0[..]));
                let Some(positions) = reader.read_positions() else {
                    return Err(err(format!(
                        "mesh {} primitive {}: POSITION accessor {} lies outside its buffer",
                        mesh.index(),
                        prim.index(),
                        position_accessor.index()
                    )));
                };
                let positions: Vec<[f32; 3]> = positions.collect();
                let n = positions.len() as u32;
                let mut part = MeshData {
                    positions,
                    normals: reader.read_normals().map(|r| r.collect()),
                    tangents: reader.read_tangents().map(|r| r.collect()),
                    uv0: reader.read_tex_coords(0).map(|r| r.into_f32().collect()),
                    uv1: reader.read_tex_coords(1).map(|r| r.into_f32().collect()),
                    colors: reader.read_colors(0).map(|r| r.into_rgba_f32().collect()),
                    occlusion: None,
                    indices: reader
                        .read_indices()
                        .map(|r| r.into_u32().collect())
                        .unwrap_or_else(|| (0..n).collect()),
                    name: String::new(),
                };
                part.transform(world);
                parts.push(part);
            }
        }
    }
    if parts.is_empty() {
        return Err(err("no triangle primitives in the default scene".into()));
    }
    // Keep an attribute only when every primitive has it, so that vertex counts stay aligned.
    let mut out = MeshData::default();
    let all = |f: &dyn Fn(&MeshData) -> bool| parts.iter().all(f);
    let (hn, ht, hu0, hu1, hc) = (
        all(&|p| p.normals.is_some()),
        all(&|p| p.tangents.is_some()),
        all(&|p| p.uv0.is_some()),
        all(&|p| p.uv1.is_some()),
        all(&|p| p.colors.is_some()),
    );
    for part in parts {
        let base = out.positions.len() as u32;
        out.positions.extend(part.positions);
        if hn {
            out.normals
                .get_or_insert_with(Vec::new)
                .extend(part.normals.unwrap_or_default());
        }
        if ht {
            out.tangents
                .get_or_insert_with(Vec::new)
                .extend(part.tangents.unwrap_or_default());
        }
        if hu0 {
            out.uv0
                .get_or_insert_with(Vec::new)
                .extend(part.uv0.unwrap_or_default());
        }
        if hu1 {
            out.uv1
                .get_or_insert_with(Vec::new)
                .extend(part.uv1.unwrap_or_default());
        }
        if hc {
            out.colors
                .get_or_insert_with(Vec::new)
                .extend(part.colors.unwrap_or_default());
        }
        out.indices.extend(part.indices.iter().map(|i| i + base));
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fuzz_finding_a_vec2_position_accessor_is_an_error() {
        // fuzz/run.sh mesh_readers, minimized: POSITION read through a VEC2 accessor.
        let gltf = br#"{"asset":{"version":"2.0"},"scene":0,"scenes":[{"nodes":[0]}],"nodes":[{"mesh":0}],
            "meshes":[{"primitives":[{"attributes":{"POSITION":0}}]}],
            "buffers":[{"byteLength":36,"uri":"data:application/octet-stream;base64,AAAAAAAAAAAAAAAAAACAPwAAAAAAAAAAAAAAAAAAgD9AAAAA"}],
            "bufferViews":[{"buffer":0,"byteLength":36}],
            "accessors":[{"bufferView":0,"componentType":5126,"count":3,"type":"VEC2","min":[0,0],"max":[1,1]}]}"#;
        let Err(e) = parse(Path::new("x.gltf"), gltf) else {
            panic!("a VEC2 POSITION parsed");
        };
        assert!(e.to_string().contains("of type Vec2 of F32"), "{e}");
    }

    #[test]
    fn fuzz_finding_glb_header_shorter_than_itself_is_an_error() {
        // fuzz/run.sh mesh_readers, minimized: a GLB header declaring 1 byte.
        let mut glb = b"glTF".to_vec();
        glb.extend(2u32.to_le_bytes());
        glb.extend(1u32.to_le_bytes());
        glb.extend(b"{}");
        let Err(e) = parse(Path::new("x.glb"), &glb) else {
            panic!("a 1-byte GLB parsed");
        };
        assert!(e.to_string().contains("GLB header declares 1 bytes"), "{e}");
    }
}
