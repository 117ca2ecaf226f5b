//! The minimal indexed triangle mesh the bakers work on, OBJ loading and the generated
//! benchmark mesh.

use std::path::Path;

use glam::{DVec3, Vec2, Vec3};
use shadeloom_core::Limits;
use shadeloom_core::input;
use shadeloom_core::limits::Limit;

use super::obj_scan::ScanError;

/// Indexed triangles. `normals` and `uvs` are per vertex and either empty or as long as
/// `positions`. UV (0, 0) is the top-left of the texture (glTF / WebGPU).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct TriMesh {
    pub positions: Vec<Vec3>,
    pub normals: Vec<Vec3>,
    pub uvs: Vec<Vec2>,
    pub indices: Vec<u32>,
}

#[derive(Debug, thiserror::Error)]
pub enum MeshError {
    #[error("cannot load {name}: {message}")]
    Load { name: String, message: String },
    #[error("index count {0} is not a multiple of 3")]
    IndexCount(usize),
    #[error("triangle {triangle} refers to vertex {index}, but there are {vertices} vertices")]
    IndexOutOfRange {
        triangle: usize,
        index: u32,
        vertices: usize,
    },
    #[error("{what} has {got} entries, expected 0 or {expected} (one per vertex)")]
    AttributeCount {
        what: &'static str,
        got: usize,
        expected: usize,
    },
    #[error("vertex {0} has a non-finite position")]
    NonFinite(usize),
    #[error("{0} has no triangles")]
    Empty(String),
    #[error(transparent)]
    Input(#[from] shadeloom_core::input::InputError),
    #[error("{name}:{line}: {message}")]
    Syntax {
        name: String,
        /// 1-based line of the OBJ file.
        line: usize,
        message: String,
    },
    #[error("{name}:{line}: {error}")]
    Limit {
        name: String,
        /// 1-based line of the OBJ file where the limit was crossed (0: the whole file).
        line: usize,
        error: shadeloom_core::LimitError,
    },
}

impl TriMesh {
    pub fn triangle_count(&self) -> usize {
        self.indices.len() / 3
    }

    pub fn triangle(&self, t: usize) -> [usize; 3] {
        [
            self.indices[3 * t] as usize,
            self.indices[3 * t + 1] as usize,
            self.indices[3 * t + 2] as usize,
        ]
    }

    /// Checks index ranges, attribute lengths and finiteness; the bakers call this first so they
    /// can index without further checks.
    pub fn validate(&self) -> Result<(), MeshError> {
        let n = self.positions.len();
        if !self.indices.len().is_multiple_of(3) {
            return Err(MeshError::IndexCount(self.indices.len()));
        }
        for (what, len) in [("normals", self.normals.len()), ("uvs", self.uvs.len())] {
            if len != 0 && len != n {
                return Err(MeshError::AttributeCount {
                    what,
                    got: len,
                    expected: n,
                });
            }
        }
        if let Some((i, &index)) = self
            .indices
            .iter()
            .enumerate()
            .find(|&(_, &i)| i as usize >= n)
        {
            return Err(MeshError::IndexOutOfRange {
                triangle: i / 3,
                index,
                vertices: n,
            });
        }
        if let Some(i) = self.positions.iter().position(|p| !p.is_finite()) {
            return Err(MeshError::NonFinite(i));
        }
        Ok(())
    }

    /// Area-weighted vertex normals (the cross product's length is twice the area, so summing
    /// unnormalised face normals weights by area for free). Vertices touched only by degenerate
    /// triangles, or by none, get +Y. Requires a valid mesh.
    ///
    /// The same at every scale: the products are taken in f64, where the cross product of any
    /// two f32 edges is finite and normal (in f32 it overflows for coordinates near 1e19 and
    /// underflows to zero near 1e-20, and those vertices got +Y), and each sum is rescaled by
    /// its largest component before normalising.
    pub fn compute_vertex_normals(&mut self) {
        let mut acc = vec![DVec3::ZERO; self.positions.len()];
        for t in 0..self.triangle_count() {
            let [a, b, c] = self.triangle(t);
            let p = |i: usize| self.positions[i].as_dvec3();
            // Differences of f32 values up to 3.4e38 stay finite in f64 (unlike in f32).
            let n = (p(b) - p(a)).cross(p(c) - p(a));
            if n.is_finite() {
                acc[a] += n;
                acc[b] += n;
                acc[c] += n;
            }
        }
        self.normals = acc
            .into_iter()
            .map(|n| {
                let largest = n.abs().max_element();
                if largest > 0.0 && largest.is_finite() {
                    (n / largest).normalize().as_vec3()
                } else {
                    Vec3::Y
                }
            })
            .collect();
    }

    /// Axis-aligned bounds (min, max); (0, 0) for an empty mesh.
    pub fn bounds(&self) -> (Vec3, Vec3) {
        if self.positions.is_empty() {
            return (Vec3::ZERO, Vec3::ZERO);
        }
        self.positions.iter().fold(
            (Vec3::splat(f32::INFINITY), Vec3::splat(f32::NEG_INFINITY)),
            |(lo, hi), &p| (lo.min(p), hi.max(p)),
        )
    }
}

/// Reads the models of an OBJ file under `limits`: a regular file within the size limit whose
/// lines, vertex and triangle counts (counted on the text, before `tobj` allocates for them)
/// are within the limits and whose mistakes are found with their line first
/// ([`super::obj_scan`]). Materials (`mtllib`) are not read.
pub fn read_obj_models(path: &Path, limits: &Limits) -> Result<Vec<tobj::Model>, MeshError> {
    let name = path.display().to_string();
    let bytes = input::read_bounded(path, Limit::FileBytes, limits.max_file_bytes)?;
    super::obj_scan::scan(&bytes, limits).map_err(|e| match e {
        ScanError::Limit { line, error } => MeshError::Limit {
            name: name.clone(),
            line,
            error,
        },
        ScanError::Syntax { line, message } => MeshError::Syntax {
            name: name.clone(),
            line,
            message,
        },
    })?;
    let mut reader = std::io::Cursor::new(bytes);
    let (models, _materials) = tobj::load_obj_buf(&mut reader, &tobj::GPU_LOAD_OPTIONS, |_| {
        Ok(Default::default())
    })
    .map_err(|e| MeshError::Load {
        name: name.clone(),
        message: e.to_string(),
    })?;
    Ok(models)
}

/// Loads every object of an OBJ file into one mesh (triangulated, one index per vertex).
/// Missing normals are computed (area-weighted); missing UVs stay empty. Materials are ignored.
pub fn load_obj(path: impl AsRef<Path>) -> Result<TriMesh, MeshError> {
    load_obj_with(path, &Limits::default())
}

/// [`load_obj`] under `limits` (see [`read_obj_models`]).
pub fn load_obj_with(path: impl AsRef<Path>, limits: &Limits) -> Result<TriMesh, MeshError> {
    let path = path.as_ref();
    let name = path.display().to_string();
    let models = read_obj_models(path, limits)?;
    let mut mesh = TriMesh::default();
    let mut all_have_normals = true;
    let mut all_have_uvs = true;
    for m in &models {
        let vcount = m.mesh.positions.len() / 3;
        all_have_normals &= m.mesh.normals.len() == 3 * vcount;
        all_have_uvs &= m.mesh.texcoords.len() == 2 * vcount;
    }
    for m in &models {
        let base = mesh.positions.len() as u32;
        let tm = &m.mesh;
        mesh.positions.extend(
            tm.positions
                .chunks_exact(3)
                .map(|p| Vec3::new(p[0], p[1], p[2])),
        );
        if all_have_normals {
            mesh.normals.extend(
                tm.normals
                    .chunks_exact(3)
                    .map(|n| Vec3::new(n[0], n[1], n[2]).normalize_or(Vec3::Y)),
            );
        }
        if all_have_uvs {
            // OBJ's v runs up from the bottom; flip to the top-left origin used here.
            mesh.uvs.extend(
                tm.texcoords
                    .chunks_exact(2)
                    .map(|t| Vec2::new(t[0], 1.0 - t[1])),
            );
        }
        mesh.indices.extend(tm.indices.iter().map(|&i| i + base));
    }
    mesh.validate()?;
    if mesh.indices.is_empty() {
        return Err(MeshError::Empty(name));
    }
    if !all_have_normals {
        mesh.compute_vertex_normals();
    }
    Ok(mesh)
}

/// The displaced sphere `r = 1 + 0.08 sin(9 theta) sin(7 phi)` (theta polar from +Y, phi
/// azimuth) on a `rings x segments` grid: rings at theta = pi (i + 1/2) / rings (no vertex on
/// the axis, so no degenerate triangle), each pole closed by a fan. Triangles:
/// `2 * (rings - 1) * segments + 2 * segments` = `2 * rings * segments`. Closed and
/// consistently wound (outward), UVs = (phi / 2 pi, theta / pi), normals area-weighted.
pub fn displaced_sphere(rings: usize, segments: usize) -> TriMesh {
    let rings = rings.max(1);
    let segments = segments.max(3);
    let radius = |theta: f32, phi: f32| 1.0 + 0.08 * (9.0 * theta).sin() * (7.0 * phi).sin();
    let point = |theta: f32, phi: f32| {
        let r = radius(theta, phi);
        Vec3::new(
            r * theta.sin() * phi.cos(),
            r * theta.cos(),
            -r * theta.sin() * phi.sin(),
        )
    };
    let mut mesh = TriMesh::default();
    for i in 0..rings {
        let theta = std::f32::consts::PI * (i as f32 + 0.5) / rings as f32;
        for j in 0..segments {
            let phi = std::f32::consts::TAU * j as f32 / segments as f32;
            mesh.positions.push(point(theta, phi));
            mesh.uvs.push(Vec2::new(
                j as f32 / segments as f32,
                theta / std::f32::consts::PI,
            ));
        }
    }
    let north = mesh.positions.len() as u32;
    mesh.positions.push(Vec3::Y);
    mesh.uvs.push(Vec2::new(0.5, 0.0));
    let south = north + 1;
    mesh.positions.push(-Vec3::Y);
    mesh.uvs.push(Vec2::new(0.5, 1.0));
    let v = |i: usize, j: usize| (i * segments + j % segments) as u32;
    for i in 0..rings.saturating_sub(1) {
        for j in 0..segments {
            let (a, b, c, d) = (v(i, j), v(i, j + 1), v(i + 1, j), v(i + 1, j + 1));
            mesh.indices.extend([a, c, b, b, c, d]);
        }
    }
    for j in 0..segments {
        mesh.indices.extend([north, v(0, j), v(0, j + 1)]);
        mesh.indices
            .extend([south, v(rings - 1, j + 1), v(rings - 1, j)]);
    }
    mesh.compute_vertex_normals();
    mesh
}

/// The ~100k-triangle benchmark mesh: [`displaced_sphere`] on a 224 x 224 grid (100,352
/// triangles).
pub fn benchmark_sphere() -> TriMesh {
    displaced_sphere(224, 224)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn computed_normals_do_not_depend_on_the_scale() {
        // A floor corner shared with two walls: +Y floor, +X and +Z walls.
        let base = TriMesh {
            positions: vec![Vec3::ZERO, Vec3::X, Vec3::Z, Vec3::Y],
            indices: vec![0, 2, 1, 0, 1, 3, 0, 3, 2],
            ..TriMesh::default()
        };
        let mut reference = base.clone();
        reference.compute_vertex_normals();
        for scale in [1e-20f32, 1e-6, 1e10, 1e19, 1e38] {
            let mut m = base.clone();
            m.positions.iter_mut().for_each(|p| *p *= scale);
            m.compute_vertex_normals();
            for (a, b) in m.normals.iter().zip(&reference.normals) {
                assert!((*a - *b).length() < 1e-6, "scale {scale:e}: {a} vs {b}");
            }
        }
    }

    #[test]
    fn bunny_loads_with_computed_normals() {
        let mesh = load_obj(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../assets/meshes/bunny.obj"
        ))
        .expect("bunny");
        assert_eq!(mesh.positions.len(), 1839);
        assert_eq!(mesh.triangle_count(), 3674);
        assert_eq!(mesh.normals.len(), 1839);
        assert!(mesh.uvs.is_empty());
        assert!(mesh.normals.iter().all(|n| (n.length() - 1.0).abs() < 1e-4));
    }

    #[test]
    fn bad_obj_input_is_an_error() {
        let dir = std::env::temp_dir().join(format!("shadeloom-mesh-{}", std::process::id()));
        std::fs::create_dir_all(&dir).expect("tmp");
        let bad = dir.join("bad.obj");
        std::fs::write(&bad, "v 0 0 0\nv 1 0 0\nf 1 2 9\n").expect("write");
        assert!(load_obj(&bad).is_err());
        let empty = dir.join("empty.obj");
        std::fs::write(&empty, "# nothing\n").expect("write");
        assert!(matches!(load_obj(&empty), Err(MeshError::Empty(_))));
        assert!(load_obj(dir.join("missing.obj")).is_err());
        // Hostile input: endless streams, long lines and counts over the limits, each with
        // the line where the limit was crossed.
        assert!(matches!(
            load_obj("/dev/zero"),
            Err(MeshError::Input(
                shadeloom_core::input::InputError::NotAFile { .. }
            ))
        ));
        let long = dir.join("long.obj");
        let face: String = (1..=20_000).map(|i| format!(" {i}")).collect();
        std::fs::write(&long, format!("v 0 0 0\nv 1 0 0\nv 0 1 0\nf{face}\n")).expect("write");
        assert!(matches!(
            load_obj(&long),
            Err(MeshError::Limit { line: 4, error, .. }) if error.which == Limit::LineBytes
        ));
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
            load_obj_with(&many, &limits),
            Err(MeshError::Limit { line: 6, error, .. }) if error.which == Limit::Triangles
        ));
        std::fs::remove_dir_all(&dir).ok();
    }

    #[test]
    fn benchmark_sphere_has_the_stated_size_and_is_closed_and_outward() {
        let mesh = benchmark_sphere();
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
        let vol: f32 = (0..mesh.triangle_count())
            .map(|t| {
                let [a, b, c] = mesh.triangle(t);
                mesh.positions[a].dot(mesh.positions[b].cross(mesh.positions[c])) / 6.0
            })
            .sum();
        assert!((vol - 4.18879).abs() < 0.1, "{vol}");
        let min_area = (0..mesh.triangle_count())
            .map(|t| {
                let [a, b, c] = mesh.triangle(t);
                (mesh.positions[b] - mesh.positions[a])
                    .cross(mesh.positions[c] - mesh.positions[a])
                    .length()
            })
            .fold(f32::INFINITY, f32::min);
        assert!(min_area > 0.0);
    }

    #[test]
    fn validation_catches_bad_meshes() {
        let mut m = TriMesh {
            positions: vec![Vec3::ZERO, Vec3::X, Vec3::Y],
            indices: vec![0, 1, 2],
            ..Default::default()
        };
        assert!(m.validate().is_ok());
        m.indices = vec![0, 1, 3];
        assert!(matches!(
            m.validate(),
            Err(MeshError::IndexOutOfRange { .. })
        ));
        m.indices = vec![0, 1];
        assert!(matches!(m.validate(), Err(MeshError::IndexCount(2))));
        m.indices = vec![0, 1, 2];
        m.normals = vec![Vec3::Z];
        assert!(matches!(
            m.validate(),
            Err(MeshError::AttributeCount { .. })
        ));
        m.normals.clear();
        m.positions[1] = Vec3::NAN;
        assert!(matches!(m.validate(), Err(MeshError::NonFinite(1))));
    }
}
