//! The one triangle mesh type, [`MeshData`], for drawing and baking alike: built-in plane, UV
//! sphere, cube and torus (normals, UVs and analytic tangents, [`shapes`]), OBJ ([`obj`]) and
//! glTF ([`gltf`]) loading, normal generation (area weighted, the same at every scale) and
//! MikkTSpace tangent generation ([`tangents`]).
//!
//! Conventions: right-handed, Y up, counter-clockwise front faces. UV (0, 0) is the top-left of
//! a texture image and `v` grows downwards (glTF / WebGPU). Tangents follow glTF: `xyz = dP/du`
//! made orthogonal to the normal, `w = +-1` with the bitangent `B = w * (N x T)` pointing
//! towards *decreasing* `v` (the image's up), which is the green-up (OpenGL-style) normal-map
//! convention.

pub mod gltf;
pub mod gltf_material;
pub mod obj;
mod obj_scan;
pub mod shapes;
pub mod tangents;
#[cfg(test)]
mod tests;

use crate::error::{MeshError, MeshProblem};
use glam::{DVec3, Mat3, Mat4, Vec3};
use shadeloom_core::input::AssetRoots;
use shadeloom_core::{Attribute, Limits};
use std::path::Path;

/// An indexed triangle list with optional attributes (each present one has one value per
/// vertex).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct MeshData {
    pub name: String,
    pub positions: Vec<[f32; 3]>,
    pub normals: Option<Vec<[f32; 3]>>,
    pub tangents: Option<Vec<[f32; 4]>>,
    pub uv0: Option<Vec<[f32; 2]>>,
    pub uv1: Option<Vec<[f32; 2]>>,
    pub colors: Option<Vec<[f32; 4]>>,
    pub occlusion: Option<Vec<f32>>,
    pub indices: Vec<u32>,
}

impl MeshData {
    /// The attributes this mesh provides (Position always first), for
    /// `SceneInfo { attributes }`.
    pub fn attributes(&self) -> Vec<Attribute> {
        Attribute::ALL
            .into_iter()
            .filter(|a| self.has(*a))
            .collect()
    }

    pub fn has(&self, attribute: Attribute) -> bool {
        match attribute {
            Attribute::Position => true,
            Attribute::Normal => self.normals.is_some(),
            Attribute::Tangent => self.tangents.is_some(),
            Attribute::Uv0 => self.uv0.is_some(),
            Attribute::Uv1 => self.uv1.is_some(),
            Attribute::Color => self.colors.is_some(),
            Attribute::Occlusion => self.occlusion.is_some(),
        }
    }

    pub fn vertex_count(&self) -> usize {
        self.positions.len()
    }

    pub fn triangle_count(&self) -> usize {
        self.indices.len() / 3
    }

    /// The vertex indices of triangle `t` (of a validated mesh).
    pub fn triangle(&self, t: usize) -> [usize; 3] {
        [
            self.indices[3 * t] as usize,
            self.indices[3 * t + 1] as usize,
            self.indices[3 * t + 2] as usize,
        ]
    }

    /// Vertex `i`'s position as a vector.
    pub fn position(&self, i: usize) -> Vec3 {
        Vec3::from(self.positions[i])
    }

    /// The normals when there is one per vertex (what the bakers need), else `None`.
    pub fn vertex_normals(&self) -> Option<&[[f32; 3]]> {
        self.normals
            .as_deref()
            .filter(|n| n.len() == self.positions.len())
    }

    /// Axis-aligned bounds (min, max); (0, 0) for an empty mesh.
    pub fn bounds(&self) -> (Vec3, Vec3) {
        if self.positions.is_empty() {
            return (Vec3::ZERO, Vec3::ZERO);
        }
        self.positions.iter().fold(
            (Vec3::splat(f32::INFINITY), Vec3::splat(f32::NEG_INFINITY)),
            |(lo, hi), &p| (lo.min(Vec3::from(p)), hi.max(Vec3::from(p))),
        )
    }

    fn invalid(&self, problem: MeshProblem) -> MeshError {
        MeshError::Invalid {
            mesh: self.name.clone(),
            problem,
        }
    }

    /// Checks attribute lengths, a whole number of triangles, the index range and finite
    /// positions; an empty mesh passes (the bakers accept one). The bakers call this first so
    /// they can index without further checks.
    pub fn validate(&self) -> Result<(), MeshError> {
        let n = self.positions.len();
        let lens = [
            ("normals", self.normals.as_ref().map(Vec::len)),
            ("tangents", self.tangents.as_ref().map(Vec::len)),
            ("uv0", self.uv0.as_ref().map(Vec::len)),
            ("uv1", self.uv1.as_ref().map(Vec::len)),
            ("colors", self.colors.as_ref().map(Vec::len)),
            ("occlusion", self.occlusion.as_ref().map(Vec::len)),
        ];
        for (what, len) in lens {
            if let Some(got) = len
                && got != n
            {
                return Err(self.invalid(MeshProblem::AttributeCount {
                    what,
                    got,
                    expected: n,
                }));
            }
        }
        if !self.indices.len().is_multiple_of(3) {
            return Err(self.invalid(MeshProblem::IndexCount(self.indices.len())));
        }
        if let Some((i, &index)) = self
            .indices
            .iter()
            .enumerate()
            .find(|&(_, &i)| i as usize >= n)
        {
            return Err(self.invalid(MeshProblem::IndexOutOfRange {
                triangle: i / 3,
                index,
                vertices: n,
            }));
        }
        if let Some(i) = self
            .positions
            .iter()
            .position(|p| p.iter().any(|x| !x.is_finite()))
        {
            return Err(self.invalid(MeshProblem::NonFinite(i)));
        }
        Ok(())
    }

    /// [`Self::validate`], and at least one triangle: what drawing needs.
    pub fn validate_drawable(&self) -> Result<(), MeshError> {
        if self.positions.is_empty() || self.indices.is_empty() {
            return Err(self.invalid(MeshProblem::NoTriangles));
        }
        self.validate()
    }

    /// Area-weighted smooth vertex normals (replacing any present). Requires a valid mesh.
    pub fn generate_normals(&mut self) {
        self.normals = Some(self.area_weighted_normals());
    }

    /// The normalized sum of the adjacent triangles' area-weighted normals per vertex (the cross
    /// product's length is twice the area, so summing unnormalised face normals weights by area
    /// for free); +Y where they have no area, or for a vertex no triangle uses.
    ///
    /// The same at every scale: the products are taken in f64, where the cross product of any
    /// two f32 edges is finite and normal (in f32 it overflows for coordinates near 1e19 and
    /// underflows to zero near 1e-20, and those vertices got +Y), and each sum is rescaled by
    /// its largest component before normalising.
    fn area_weighted_normals(&self) -> Vec<[f32; 3]> {
        let mut acc = vec![DVec3::ZERO; self.positions.len()];
        for t in 0..self.triangle_count() {
            let [a, b, c] = self.triangle(t);
            let p = |i: usize| self.position(i).as_dvec3();
            // Differences of f32 values up to 3.4e38 stay finite in f64 (unlike in f32).
            let n = (p(b) - p(a)).cross(p(c) - p(a));
            if n.is_finite() {
                acc[a] += n;
                acc[b] += n;
                acc[c] += n;
            }
        }
        acc.into_iter()
            .map(|n| {
                let largest = n.abs().max_element();
                if largest > 0.0 && largest.is_finite() {
                    (n / largest).normalize().as_vec3().to_array()
                } else {
                    Vec3::Y.to_array()
                }
            })
            .collect()
    }

    /// The normals as uploaded: generated shaders normalize the vertex normal without a zero
    /// guard, so a zero or non-finite normal is replaced by the area-weighted normal of the
    /// vertex's triangles (+Y where those have no area). `None` without normals; borrowed when
    /// nothing needs replacing.
    pub fn upload_normals(&self) -> Option<std::borrow::Cow<'_, [[f32; 3]]>> {
        let normals = self.normals.as_deref()?;
        let usable = |n: &[f32; 3]| {
            let v = Vec3::from(*n);
            v.is_finite() && v.length_squared() > 1e-30
        };
        if normals.iter().all(usable) {
            return Some(std::borrow::Cow::Borrowed(normals));
        }
        let fallback = self.area_weighted_normals();
        Some(std::borrow::Cow::Owned(
            normals
                .iter()
                .zip(fallback)
                .map(|(n, f)| if usable(n) { *n } else { f })
                .collect(),
        ))
    }

    /// MikkTSpace tangents from `uv0` ([`tangents`]). MikkTSpace yields one tangent per triangle
    /// corner; vertices whose corners disagree (UV seams, mirroring) are split, every attribute
    /// copied, so the vertex count may grow. Degenerate corners get a tangent perpendicular to
    /// the normal, never NaN. Needs normals and `uv0`; returns false (and leaves the mesh
    /// unchanged) without them.
    pub fn generate_tangents(&mut self) -> bool {
        if self.normals.is_none() || self.uv0.is_none() {
            return false;
        }
        let Ok(corners) = tangents::generate_corner_tangents(self) else {
            return false;
        };
        *self = tangents::split_vertices(self, &corners);
        true
    }

    /// Applies `transform` to positions, normals (inverse transpose) and tangents.
    pub fn transform(&mut self, transform: Mat4) {
        let normal_m = Mat3::from_mat4(normal_matrix(transform));
        let linear = Mat3::from_mat4(transform);
        for p in &mut self.positions {
            *p = transform.transform_point3(Vec3::from(*p)).to_array();
        }
        if let Some(normals) = &mut self.normals {
            for nrm in normals {
                *nrm = (normal_m * Vec3::from(*nrm))
                    .normalize_or(Vec3::Y)
                    .to_array();
            }
        }
        if let Some(tangents) = &mut self.tangents {
            let flip = if transform.determinant() < 0.0 {
                -1.0
            } else {
                1.0
            };
            for t in tangents {
                let v = (linear * Vec3::new(t[0], t[1], t[2])).normalize_or(Vec3::X);
                *t = [v.x, v.y, v.z, t[3] * flip];
            }
        }
        if transform.determinant() < 0.0 {
            for tri in self.indices.chunks_exact_mut(3) {
                tri.swap(1, 2);
            }
        }
    }

    pub(crate) fn append(&mut self, other: MeshData) {
        let base = self.positions.len() as u32;
        self.positions.extend(other.positions);
        if let Some(t) = other.normals {
            self.normals.get_or_insert_with(Vec::new).extend(t);
        }
        if let Some(t) = other.tangents {
            self.tangents.get_or_insert_with(Vec::new).extend(t);
        }
        if let Some(t) = other.uv0 {
            self.uv0.get_or_insert_with(Vec::new).extend(t);
        }
        self.indices.extend(other.indices.iter().map(|i| i + base));
    }

    /// Loads `.obj` (tobj), `.gltf` / `.glb` (gltf, node transforms of the default scene applied).
    /// Missing normals are generated; missing tangents are generated when normals and `uv0`
    /// exist.
    pub fn load(path: &Path) -> Result<Self, MeshError> {
        let roots = AssetRoots::new(path.parent().unwrap_or(Path::new(".")));
        Self::load_with(path, &Limits::default(), &roots)
    }

    /// [`Self::load`] under `limits`, glTF buffer URIs inside `roots` (the model's directory is
    /// always one).
    pub fn load_with(path: &Path, limits: &Limits, roots: &AssetRoots) -> Result<Self, MeshError> {
        let ext = path
            .extension()
            .and_then(|e| e.to_str())
            .unwrap_or("")
            .to_ascii_lowercase();
        let mut mesh = match ext.as_str() {
            "obj" => obj::read_obj(path, limits)?,
            "gltf" | "glb" => gltf::load_gltf(path, limits, roots)?,
            _ => {
                return Err(MeshError::Load {
                    path: path.to_path_buf(),
                    message: "unknown mesh format (expected .obj, .gltf or .glb)".into(),
                });
            }
        };
        mesh.name = path
            .file_name()
            .map(|f| f.to_string_lossy().into_owned())
            .unwrap_or_default();
        mesh.validate_drawable()?;
        if mesh.normals.is_none() {
            mesh.generate_normals();
        }
        if mesh.tangents.is_none() {
            mesh.generate_tangents();
        }
        Ok(mesh)
    }

    /// A built-in name or a mesh file.
    pub fn from_arg(arg: &str) -> Result<Self, MeshError> {
        let roots = AssetRoots::new(Path::new(arg).parent().unwrap_or(Path::new(".")));
        Self::from_arg_with(arg, &Limits::default(), &roots)
    }

    /// [`Self::from_arg`] with [`Self::load_with`]'s limits and roots.
    pub fn from_arg_with(
        arg: &str,
        limits: &Limits,
        roots: &AssetRoots,
    ) -> Result<Self, MeshError> {
        match Self::builtin(arg) {
            Ok(m) => Ok(m),
            Err(MeshError::UnknownBuiltin(_)) if Path::new(arg).extension().is_some() => {
                Self::load_with(Path::new(arg), limits, roots)
            }
            Err(e) => Err(e),
        }
    }

    /// An OBJ file as the bakers read it ([`obj::read_obj`] under default limits): every object
    /// in one mesh, normals normalized (the bakers offset rays along them) or, where the file has
    /// none, generated; no tangents, so no vertex is split and the vertices stay in the order
    /// `tobj` emits them (first use by a face).
    pub fn load_obj(path: impl AsRef<Path>) -> Result<Self, MeshError> {
        Self::load_obj_with(path, &Limits::default())
    }

    /// [`Self::load_obj`] under `limits`.
    pub fn load_obj_with(path: impl AsRef<Path>, limits: &Limits) -> Result<Self, MeshError> {
        let path = path.as_ref();
        let mut mesh = obj::read_obj(path, limits)?;
        mesh.validate()?;
        match &mut mesh.normals {
            Some(normals) => {
                for n in normals {
                    *n = Vec3::from(*n).normalize_or(Vec3::Y).to_array();
                }
            }
            None => mesh.generate_normals(),
        }
        Ok(mesh)
    }
}

/// The matrix that takes normals to world space: the inverse transpose of `model`'s upper
/// 3x3, scaled so that its largest entry is 1 (only directions matter). Always full rank: a
/// singular or nearly singular model (flattened to a plane or less) gets the identity instead
/// of a matrix that would send some normals to zero.
pub fn normal_matrix(model: Mat4) -> Mat4 {
    // Directions are invariant under a uniform scale of the model: bring its entries to at
    // most 1 first, so the products below neither overflow nor flush to zero.
    let m = Mat3::from_mat4(model);
    let biggest = m
        .to_cols_array()
        .iter()
        .fold(0.0f32, |acc, x| acc.max(x.abs()));
    if !m.is_finite() || biggest == 0.0 {
        return Mat4::IDENTITY;
    }
    let m = m * (1.0 / biggest);
    let (a, b, c) = (m.x_axis, m.y_axis, m.z_axis);
    // Columns of det(M) * M^-T; finite for every finite model.
    let cofactor = Mat3::from_cols(b.cross(c), c.cross(a), a.cross(b));
    let det = m.determinant();
    if det.abs() <= 1e-6 * a.length() * b.length() * c.length() {
        return Mat4::IDENTITY;
    }
    let largest = cofactor
        .to_cols_array()
        .iter()
        .fold(0.0f32, |acc, x| acc.max(x.abs()));
    Mat4::from_mat3(cofactor * (det.signum() / largest))
}
