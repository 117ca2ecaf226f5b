//! OBJ input (through `tobj`, after one checking pass over the text, [`super::obj_scan`]):
//! every object of a file in one [`MeshData`].

use super::MeshData;
use super::obj_scan::{self, ScanError};
use crate::error::MeshError;
use shadeloom_core::Limits;
use shadeloom_core::input;
use shadeloom_core::limits::Limit;
use std::path::Path;

/// Reads the models of an OBJ file under `limits`: a regular file within the size limit whose
/// lines, vertex and triangle counts (counted on the text, before `tobj` allocates for them)
/// are within the limits and whose mistakes are found with their line first
/// ([`super::obj_scan`]). Materials (`mtllib`) are not read.
pub fn read_obj_models(path: &Path, limits: &Limits) -> Result<Vec<tobj::Model>, MeshError> {
    let bytes = input::read_bounded(path, Limit::FileBytes, limits.max_file_bytes)?;
    obj_scan::scan(&bytes, limits).map_err(|e| match e {
        ScanError::Limit { line, error } => MeshError::Limit {
            path: path.to_path_buf(),
            line,
            error: Box::new(error),
        },
        ScanError::Syntax { line, message } => MeshError::Syntax {
            path: path.to_path_buf(),
            line,
            message,
        },
    })?;
    let mut reader = std::io::Cursor::new(bytes);
    let (models, _materials) = tobj::load_obj_buf(&mut reader, &tobj::GPU_LOAD_OPTIONS, |_| {
        Ok(Default::default())
    })
    .map_err(|e| MeshError::Load {
        path: path.to_path_buf(),
        message: e.to_string(),
    })?;
    Ok(models)
}

/// Every object of an OBJ file in one mesh (triangulated, one index per vertex): positions,
/// and normals, UVs (`v` flipped to the top-left origin) and vertex colours where every object
/// has them; nothing generated. A file without a triangle is [`MeshError::Empty`].
pub fn read_obj(path: &Path, limits: &Limits) -> Result<MeshData, MeshError> {
    let models = read_obj_models(path, limits)?;
    if models.iter().all(|m| m.mesh.indices.is_empty()) {
        return Err(MeshError::Empty {
            path: path.to_path_buf(),
        });
    }
    let all_have = |f: &dyn Fn(&tobj::Mesh) -> bool| models.iter().all(|m| f(&m.mesh));
    let has_normals = all_have(&|m| !m.normals.is_empty());
    let has_uvs = all_have(&|m| !m.texcoords.is_empty());
    let has_colors = all_have(&|m| !m.vertex_color.is_empty());
    let mut out = MeshData::default();
    let (mut normals, mut uvs, mut colors) = (Vec::new(), Vec::new(), Vec::new());
    for model in &models {
        let m = &model.mesh;
        let base = out.positions.len() as u32;
        out.positions
            .extend(m.positions.chunks_exact(3).map(|p| [p[0], p[1], p[2]]));
        if has_normals {
            normals.extend(m.normals.chunks_exact(3).map(|p| [p[0], p[1], p[2]]));
        }
        if has_uvs {
            // OBJ's v points up; flip to the top-left origin used here.
            uvs.extend(m.texcoords.chunks_exact(2).map(|p| [p[0], 1.0 - p[1]]));
        }
        if has_colors {
            colors.extend(
                m.vertex_color
                    .chunks_exact(3)
                    .map(|p| [p[0], p[1], p[2], 1.0]),
            );
        }
        out.indices.extend(m.indices.iter().map(|i| i + base));
    }
    out.normals = has_normals.then_some(normals);
    out.uv0 = has_uvs.then_some(uvs);
    out.colors = has_colors.then_some(colors);
    out.name = path
        .file_name()
        .map(|f| f.to_string_lossy().into_owned())
        .unwrap_or_default();
    Ok(out)
}
