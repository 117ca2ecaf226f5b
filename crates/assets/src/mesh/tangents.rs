//! MikkTSpace tangents of a [`MeshData`] (through `bevy_mikktspace`, a safe port of Mikkelsen's
//! reference code).
//!
//! Output is glTF `TANGENT`: `(x, y, z, w)` with a unit `xyz` orthogonal to the normal and
//! `w = +1` or `-1`; the bitangent is `B = w * (N x T)` (SPEC section 3). `w = -1` marks mirrored
//! UVs.
//!
//! MikkTSpace gives one tangent per triangle corner; where two triangles sharing a vertex need
//! different tangents (UV seams, mirroring), the vertex must be split: [`split_vertices`] does
//! that. MikkTSpace's `v` runs up while the mesh's runs down (glTF): the UVs are handed over
//! with `v` flipped, so the bitangent follows the image's up (the green-up convention). Degenerate input never yields NaN: a corner MikkTSpace cannot resolve (a zero-area or
//! zero-UV-area triangle with no usable neighbour) gets a tangent built from the normal alone
//! (any unit vector orthogonal to it, `w = +1`), and every tangent is re-orthonormalised
//! against the vertex normal.

use bevy_mikktspace::{Geometry, TangentSpace, generate_tangents};
use glam::{Vec3, Vec4};

use super::MeshData;
use crate::env::orthonormal_basis;
use crate::error::MeshError;

#[derive(Debug, thiserror::Error)]
pub enum TangentError {
    #[error(transparent)]
    Mesh(#[from] MeshError),
    #[error("tangent generation needs per-vertex UVs")]
    MissingUvs,
}

struct MikkInput<'a> {
    mesh: &'a MeshData,
    normals: &'a [[f32; 3]],
    uvs: &'a [[f32; 2]],
    out: Vec<Option<TangentSpace>>,
}

impl MikkInput<'_> {
    fn vertex(&self, face: usize, vert: usize) -> usize {
        self.mesh.indices[3 * face + vert] as usize
    }
}

impl Geometry for MikkInput<'_> {
    fn num_faces(&self) -> usize {
        self.mesh.triangle_count()
    }

    fn num_vertices_of_face(&self, _face: usize) -> usize {
        3
    }

    fn position(&self, face: usize, vert: usize) -> [f32; 3] {
        self.mesh.positions[self.vertex(face, vert)]
    }

    fn normal(&self, face: usize, vert: usize) -> [f32; 3] {
        self.normals[self.vertex(face, vert)]
    }

    fn tex_coord(&self, face: usize, vert: usize) -> [f32; 2] {
        let [u, v] = self.uvs[self.vertex(face, vert)];
        [u, 1.0 - v]
    }

    fn set_tangent(&mut self, tangent_space: Option<TangentSpace>, face: usize, vert: usize) {
        self.out[3 * face + vert] = tangent_space;
    }
}

/// Per-corner tangents (`indices.len()` entries, corner `3 t + k` of triangle `t`) from `uv0`.
/// Uses the mesh's normals, or area-weighted ones if it has none.
pub fn generate_corner_tangents(mesh: &MeshData) -> Result<Vec<Vec4>, TangentError> {
    mesh.validate()?;
    let uvs = mesh.uv0.as_deref().unwrap_or_default();
    if uvs.len() != mesh.positions.len() || mesh.positions.is_empty() {
        return Err(TangentError::MissingUvs);
    }
    let computed;
    let normals: &[[f32; 3]] = match mesh.normals.as_deref() {
        Some(n) if n.len() == mesh.positions.len() => n,
        _ => {
            computed = mesh.area_weighted_normals();
            &computed
        }
    };
    let mut input = MikkInput {
        mesh,
        normals,
        uvs,
        out: vec![None; mesh.indices.len()],
    };
    // The error type has no variants in bevy_mikktspace 1.0; map it anyway for future versions.
    if generate_tangents(&mut input).is_err() {
        input.out.iter_mut().for_each(|t| *t = None);
    }
    Ok(input
        .out
        .iter()
        .enumerate()
        .map(|(corner, ts)| {
            let n = Vec3::from(normals[mesh.indices[corner] as usize]);
            finish_tangent(ts.map(|t| t.tangent_encoded()), n)
        })
        .collect())
}

/// Makes a finite unit tangent orthogonal to `n` (Gram-Schmidt), falling back to an arbitrary
/// orthogonal direction when the input is missing, non-finite or parallel to `n`.
fn finish_tangent(t: Option<[f32; 4]>, n: Vec3) -> Vec4 {
    let n = if n.is_finite() {
        n.normalize_or(Vec3::Z)
    } else {
        Vec3::Z
    };
    if let Some([x, y, z, w]) = t {
        let t = Vec3::new(x, y, z);
        let ortho = t - n * n.dot(t);
        if ortho.is_finite() && ortho.length_squared() > 1e-12 {
            let sign = if w < 0.0 { -1.0 } else { 1.0 };
            return ortho.normalize().extend(sign);
        }
    }
    orthonormal_basis(n).0.extend(1.0)
}

/// Splits vertices whose corners received different tangents, so every vertex has exactly one
/// tangent: the new mesh has every attribute copied and `tangents` set (one per new vertex, in
/// the order of first use by a corner).
pub fn split_vertices(mesh: &MeshData, corner_tangents: &[Vec4]) -> MeshData {
    use std::collections::HashMap;
    let mut map: HashMap<(u32, [u32; 4]), u32> = HashMap::new();
    let mut sources: Vec<u32> = Vec::with_capacity(mesh.positions.len());
    let mut tangents: Vec<[f32; 4]> = Vec::with_capacity(mesh.positions.len());
    let mut indices = Vec::with_capacity(mesh.indices.len());
    for (corner, &old) in mesh.indices.iter().enumerate() {
        let t = corner_tangents
            .get(corner)
            .copied()
            .unwrap_or(Vec4::X)
            .to_array();
        let next = sources.len() as u32;
        let index = *map.entry((old, t.map(f32::to_bits))).or_insert(next);
        if index == next {
            sources.push(old);
            tangents.push(t);
        }
        indices.push(index);
    }
    fn pick<T: Copy>(v: &Option<Vec<T>>, sources: &[u32]) -> Option<Vec<T>> {
        v.as_ref()
            .map(|v| sources.iter().map(|&i| v[i as usize]).collect())
    }
    MeshData {
        name: mesh.name.clone(),
        positions: sources
            .iter()
            .map(|&i| mesh.positions[i as usize])
            .collect(),
        normals: pick(&mesh.normals, &sources),
        tangents: Some(tangents),
        uv0: pick(&mesh.uv0, &sources),
        uv1: pick(&mesh.uv1, &sources),
        colors: pick(&mesh.colors, &sources),
        occlusion: pick(&mesh.occlusion, &sources),
        indices,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::Vec2;

    /// A mesh from MikkTSpace-convention UVs (`v` up, as the expectations below are written):
    /// stored with `v` flipped, as meshes hold them.
    fn tri(positions: &[Vec3], normals: &[Vec3], uvs: &[Vec2], indices: &[u32]) -> MeshData {
        MeshData {
            positions: positions.iter().map(|p| p.to_array()).collect(),
            normals: (!normals.is_empty()).then(|| normals.iter().map(|n| n.to_array()).collect()),
            uv0: (!uvs.is_empty()).then(|| uvs.iter().map(|uv| [uv.x, 1.0 - uv.y]).collect()),
            indices: indices.to_vec(),
            ..MeshData::default()
        }
    }

    fn normal(mesh: &MeshData, vertex: u32) -> Vec3 {
        Vec3::from(mesh.normals.as_ref().expect("normals")[vertex as usize])
    }

    fn quad(uvs: [Vec2; 4]) -> MeshData {
        tri(
            &[
                Vec3::new(0.0, 0.0, 0.0),
                Vec3::new(1.0, 0.0, 0.0),
                Vec3::new(1.0, 1.0, 0.0),
                Vec3::new(0.0, 1.0, 0.0),
            ],
            &[Vec3::Z; 4],
            &uvs,
            &[0, 1, 2, 0, 2, 3],
        )
    }

    fn assert_unit_orthogonal(ts: &[Vec4], mesh: &MeshData) {
        for (corner, t) in ts.iter().enumerate() {
            let n = normal(mesh, mesh.indices[corner]);
            assert!(t.is_finite(), "corner {corner}: {t}");
            assert!(
                (t.truncate().length() - 1.0).abs() < 1e-5,
                "corner {corner}: {t}"
            );
            assert!(t.truncate().dot(n).abs() < 1e-5, "corner {corner}: {t}");
            assert!(t.w == 1.0 || t.w == -1.0);
        }
    }

    #[test]
    fn plain_uvs_give_plus_x_tangent_and_positive_handedness() {
        // UV = (x, y): T = dP/du = +X, B = dP/dv = +Y = N x T, so w = +1.
        let up = quad([
            Vec2::new(0.0, 0.0),
            Vec2::new(1.0, 0.0),
            Vec2::new(1.0, 1.0),
            Vec2::new(0.0, 1.0),
        ]);
        let ts = generate_corner_tangents(&up).expect("tangents");
        assert_unit_orthogonal(&ts, &up);
        for t in &ts {
            assert!((t.truncate() - Vec3::X).length() < 1e-5, "{t}");
            assert_eq!(t.w, 1.0);
        }
    }

    #[test]
    fn mirrored_uvs_flip_handedness() {
        // u runs along -X: the UV layout is mirrored relative to the geometry.
        let mirrored = quad([
            Vec2::new(1.0, 0.0),
            Vec2::new(0.0, 0.0),
            Vec2::new(0.0, 1.0),
            Vec2::new(1.0, 1.0),
        ]);
        let ts = generate_corner_tangents(&mirrored).expect("tangents");
        assert_unit_orthogonal(&ts, &mirrored);
        for t in &ts {
            assert!((t.truncate() + Vec3::X).length() < 1e-5, "{t}");
            assert_eq!(t.w, -1.0, "{t}");
        }
        // B = w (N x T) must still point along +v (+Y here).
        let t = ts[0];
        let b = t.w * Vec3::Z.cross(t.truncate());
        assert!((b - Vec3::Y).length() < 1e-5);
    }

    #[test]
    fn zero_uv_area_and_zero_area_triangles_give_finite_unit_tangents() {
        // All UVs equal: no UV gradient anywhere.
        let collapsed = quad([Vec2::splat(0.5); 4]);
        let ts = generate_corner_tangents(&collapsed).expect("tangents");
        assert_unit_orthogonal(&ts, &collapsed);

        // UVs on a line: zero UV area but a defined u direction.
        let line = quad([
            Vec2::new(0.0, 0.5),
            Vec2::new(1.0, 0.5),
            Vec2::new(1.0, 0.5),
            Vec2::new(0.0, 0.5),
        ]);
        let ts = generate_corner_tangents(&line).expect("tangents");
        assert_unit_orthogonal(&ts, &line);

        // A zero-area (collinear) triangle alone, and next to a good one.
        let sliver_positions = [Vec3::ZERO, Vec3::X, Vec3::new(2.0, 0.0, 0.0)];
        let sliver_uvs = [Vec2::ZERO, Vec2::new(0.5, 0.0), Vec2::new(1.0, 0.3)];
        let sliver = tri(&sliver_positions, &[Vec3::Z; 3], &sliver_uvs, &[0, 1, 2]);
        let ts = generate_corner_tangents(&sliver).expect("tangents");
        assert_unit_orthogonal(&ts, &sliver);
        let sliver = tri(
            &[sliver_positions.as_slice(), &[Vec3::new(0.0, 1.0, 0.0)]].concat(),
            &[Vec3::Z; 4],
            &[sliver_uvs.as_slice(), &[Vec2::new(0.0, 1.0)]].concat(),
            &[0, 1, 2, 0, 1, 3],
        );
        let ts = generate_corner_tangents(&sliver).expect("tangents");
        assert_unit_orthogonal(&ts, &sliver);
        // The good triangle keeps the exact answer.
        for t in &ts[3..] {
            assert!((t.truncate() - Vec3::X).length() < 1e-5, "{t}");
        }

        // Fully degenerate: all positions equal, normals missing (computed -> fallback +Y).
        let point = tri(
            &[Vec3::ONE; 3],
            &[],
            &[Vec2::ZERO, Vec2::X, Vec2::Y],
            &[0, 1, 2],
        );
        let ts = generate_corner_tangents(&point).expect("tangents");
        assert!(
            ts.iter()
                .all(|t| t.is_finite() && (t.truncate().length() - 1.0).abs() < 1e-5)
        );
    }

    #[test]
    fn seams_split_vertices_and_errors_are_typed() {
        // A strip whose middle vertices are shared by a normal and a mirrored half.
        let mesh = tri(
            &[
                Vec3::new(0.0, 0.0, 0.0),
                Vec3::new(1.0, 0.0, 0.0),
                Vec3::new(2.0, 0.0, 0.0),
                Vec3::new(0.0, 1.0, 0.0),
                Vec3::new(1.0, 1.0, 0.0),
                Vec3::new(2.0, 1.0, 0.0),
            ],
            &[Vec3::Z; 6],
            // u goes 0 -> 1 -> 0: the right half is mirrored.
            &[
                Vec2::new(0.0, 0.0),
                Vec2::new(1.0, 0.0),
                Vec2::new(0.0, 0.0),
                Vec2::new(0.0, 1.0),
                Vec2::new(1.0, 1.0),
                Vec2::new(0.0, 1.0),
            ],
            &[0, 1, 4, 0, 4, 3, 1, 2, 5, 1, 5, 4],
        );
        let ts = generate_corner_tangents(&mesh).expect("tangents");
        assert_unit_orthogonal(&ts, &mesh);
        assert!(ts[..6].iter().all(|t| t.w == 1.0));
        assert!(ts[6..].iter().all(|t| t.w == -1.0));
        let split = split_vertices(&mesh, &ts);
        assert_eq!(
            split.positions.len(),
            8,
            "the two seam vertices are duplicated"
        );
        assert_eq!(split.tangents.as_ref().map(Vec::len), Some(8));
        assert_eq!(split.indices.len(), mesh.indices.len());

        let no_uv = MeshData {
            uv0: None,
            ..mesh.clone()
        };
        assert!(matches!(
            generate_corner_tangents(&no_uv),
            Err(TangentError::MissingUvs)
        ));
        let bad = MeshData {
            indices: vec![0, 1, 7],
            ..mesh
        };
        assert!(matches!(
            generate_corner_tangents(&bad),
            Err(TangentError::Mesh(_))
        ));
    }
}
