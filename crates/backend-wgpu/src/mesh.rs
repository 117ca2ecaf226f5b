//! Triangle meshes on the CPU: built-in plane, UV sphere, cube and torus (normals, UVs and
//! analytic tangents), OBJ and glTF loading, normal generation (area weighted) and MikkTSpace
//! tangent generation (through the techniques crate).
//!
//! Conventions: right-handed, Y up, counter-clockwise front faces. UV (0, 0) is the top-left of
//! a texture image and `v` grows downwards (glTF / WebGPU). Tangents follow glTF: `xyz = dP/du`
//! made orthogonal to the normal, `w = +-1` with the bitangent `B = w * (N x T)` pointing
//! towards *decreasing* `v` (the image's up), which is the green-up (OpenGL-style) normal-map
//! convention.

use crate::error::MeshError;
use glam::{Mat3, Mat4, Vec2, Vec3, Vec4};
use shadeloom_core::input::AssetRoots;
use shadeloom_core::limits::Limit;
use shadeloom_core::{Attribute, Limits};
use std::f32::consts::{PI, TAU};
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

    /// Checks attribute lengths, index range, a whole number of triangles and finite values.
    pub fn validate(&self) -> Result<(), MeshError> {
        let bad = |message: String| MeshError::Invalid {
            mesh: self.name.clone(),
            message,
        };
        let n = self.positions.len();
        if n == 0 || self.indices.is_empty() {
            return Err(bad("the mesh has no triangles".into()));
        }
        let lens = [
            ("normals", self.normals.as_ref().map(Vec::len)),
            ("tangents", self.tangents.as_ref().map(Vec::len)),
            ("uv0", self.uv0.as_ref().map(Vec::len)),
            ("uv1", self.uv1.as_ref().map(Vec::len)),
            ("colors", self.colors.as_ref().map(Vec::len)),
            ("occlusion", self.occlusion.as_ref().map(Vec::len)),
        ];
        for (what, len) in lens {
            if let Some(len) = len
                && len != n
            {
                return Err(bad(format!("{len} {what} for {n} positions")));
            }
        }
        if !self.indices.len().is_multiple_of(3) {
            return Err(bad(format!(
                "{} indices is not a whole number of triangles",
                self.indices.len()
            )));
        }
        if let Some(i) = self.indices.iter().find(|&&i| i as usize >= n) {
            return Err(bad(format!("index {i} out of range ({n} vertices)")));
        }
        if self.positions.iter().flatten().any(|x| !x.is_finite()) {
            return Err(bad("non-finite position".into()));
        }
        Ok(())
    }

    /// Area-weighted smooth vertex normals (replacing any present).
    pub fn generate_normals(&mut self) {
        self.normals = Some(self.area_weighted_normals());
    }

    /// The normalized sum of the adjacent triangles' area-weighted normals per vertex (+Y where
    /// they have no area).
    fn area_weighted_normals(&self) -> Vec<[f32; 3]> {
        let mut acc = vec![Vec3::ZERO; self.positions.len()];
        for tri in self.indices.chunks_exact(3) {
            let [a, b, c] = [0, 1, 2].map(|k| Vec3::from(self.positions[tri[k] as usize]));
            let n = (b - a).cross(c - a);
            for &i in tri {
                acc[i as usize] += n;
            }
        }
        acc.into_iter()
            .map(|n| n.try_normalize().unwrap_or(Vec3::Y).to_array())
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

    /// MikkTSpace tangents from `uv0` (through `shadeloom_techniques::precompute::tangents`).
    /// MikkTSpace yields one tangent per triangle corner; vertices whose corners disagree (UV
    /// seams, mirroring) are split, every attribute copied, so the vertex count may grow. The
    /// UVs are handed over with `v` flipped so that the bitangent follows the image's up (the
    /// glTF / green-up convention of this module); degenerate corners get a tangent
    /// perpendicular to the normal, never NaN. Needs normals and `uv0`; returns false (and
    /// leaves the mesh unchanged) without them.
    pub fn generate_tangents(&mut self) -> bool {
        use shadeloom_techniques::precompute::{mesh::TriMesh, tangents};
        let (Some(normals), Some(uvs)) = (&self.normals, &self.uv0) else {
            return false;
        };
        let tri = TriMesh {
            positions: self.positions.iter().map(|p| Vec3::from(*p)).collect(),
            normals: normals.iter().map(|n| Vec3::from(*n)).collect(),
            uvs: uvs.iter().map(|uv| Vec2::new(uv[0], 1.0 - uv[1])).collect(),
            indices: self.indices.clone(),
        };
        let Ok(corners) = tangents::generate_corner_tangents(&tri) else {
            return false;
        };
        let mut remap: std::collections::HashMap<(u32, [u32; 4]), u32> =
            std::collections::HashMap::new();
        let mut sources: Vec<u32> = Vec::with_capacity(self.positions.len());
        let mut new_tangents: Vec<[f32; 4]> = Vec::with_capacity(self.positions.len());
        let mut new_indices = Vec::with_capacity(self.indices.len());
        for (corner, &old) in self.indices.iter().enumerate() {
            let t = corners[corner].to_array();
            let next = sources.len() as u32;
            let index = *remap.entry((old, t.map(f32::to_bits))).or_insert(next);
            if index == next {
                sources.push(old);
                new_tangents.push(t);
            }
            new_indices.push(index);
        }
        fn pick<T: Copy>(v: &Option<Vec<T>>, sources: &[u32]) -> Option<Vec<T>> {
            v.as_ref()
                .map(|v| sources.iter().map(|&i| v[i as usize]).collect())
        }
        self.positions = sources
            .iter()
            .map(|&i| self.positions[i as usize])
            .collect();
        self.normals = pick(&self.normals, &sources);
        self.uv0 = pick(&self.uv0, &sources);
        self.uv1 = pick(&self.uv1, &sources);
        self.colors = pick(&self.colors, &sources);
        self.occlusion = pick(&self.occlusion, &sources);
        self.tangents = Some(new_tangents);
        self.indices = new_indices;
        true
    }

    /// Applies `transform` to positions, normals (inverse transpose) and tangents.
    pub fn transform(&mut self, transform: Mat4) {
        let normal_m = Mat3::from_mat4(crate::frame::normal_matrix(transform));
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

    /// A built-in mesh by name: `plane`, `sphere`, `cube`, `torus`.
    pub fn builtin(name: &str) -> Result<Self, MeshError> {
        match name {
            "plane" => Ok(Self::plane(2.0)),
            "sphere" => Ok(Self::uv_sphere(1.0, 64, 32)),
            "cube" => Ok(Self::cube(1.0)),
            "torus" => Ok(Self::torus(0.7, 0.3, 64, 32)),
            other => Err(MeshError::UnknownBuiltin(other.to_string())),
        }
    }

    /// `size` x `size` square in the XY plane facing +Z, UV (0, 0) at the top-left (-x, +y).
    pub fn plane(size: f32) -> Self {
        let h = size * 0.5;
        let mut m = quad_face(Vec3::ZERO, Vec3::Z, Vec3::X * h, Vec3::Y * h);
        m.name = "plane".into();
        m
    }

    /// Axis-aligned cube of edge `size`; each face has its own UV square (0..1).
    pub fn cube(size: f32) -> Self {
        let h = size * 0.5;
        // (normal, right = dP/du, up = -dP/dv), chosen so that normal x right = up (w = +1).
        let faces = [
            (Vec3::X, -Vec3::Z, Vec3::Y),
            (-Vec3::X, Vec3::Z, Vec3::Y),
            (Vec3::Y, Vec3::X, -Vec3::Z),
            (-Vec3::Y, Vec3::X, Vec3::Z),
            (Vec3::Z, Vec3::X, Vec3::Y),
            (-Vec3::Z, -Vec3::X, Vec3::Y),
        ];
        let mut m = MeshData {
            name: "cube".into(),
            ..Default::default()
        };
        for (n, r, u) in faces {
            m.append(quad_face(n * h, n, r * h, u * h));
        }
        m
    }

    /// UV sphere of `radius` with `segments` around Y and `rings` from pole to pole. `u` runs
    /// around +Y starting at +Z towards +X, `v` from the north (+Y) pole down.
    pub fn uv_sphere(radius: f32, segments: u32, rings: u32) -> Self {
        let (segments, rings) = (segments.max(3), rings.max(2));
        let mut m = parametric(segments, rings, |u, v| {
            let (phi, theta) = (u * TAU, v * PI);
            let n = Vec3::new(
                theta.sin() * phi.sin(),
                theta.cos(),
                theta.sin() * phi.cos(),
            );
            // dP/du without the sin(theta) factor, so the poles keep a direction.
            let dpdu = Vec3::new(phi.cos(), 0.0, -phi.sin());
            let dpdv = Vec3::new(
                theta.cos() * phi.sin(),
                -theta.sin(),
                theta.cos() * phi.cos(),
            );
            (n * radius, n, dpdu, dpdv)
        });
        m.name = "sphere".into();
        m
    }

    /// Torus around +Y with ring radius `major` and tube radius `minor`.
    pub fn torus(major: f32, minor: f32, segments: u32, sides: u32) -> Self {
        let (segments, sides) = (segments.max(3), sides.max(3));
        let mut m = parametric(segments, sides, |u, v| {
            let a = u * TAU;
            // The tube angle runs so that v grows downwards on the outside, like the sphere.
            let b = -v * TAU;
            let ring = Vec3::new(a.sin(), 0.0, a.cos());
            let n = ring * b.cos() + Vec3::Y * b.sin();
            let p = ring * major + n * minor;
            let dpdu = Vec3::new(a.cos(), 0.0, -a.sin());
            let dpdv = -(ring * -b.sin() + Vec3::Y * b.cos());
            (p, n, dpdu, dpdv)
        });
        m.name = "torus".into();
        m
    }

    /// The displaced UV sphere of SPEC section 4 (r = 1 + 0.08 sin(9 theta) sin(7 phi)) on a
    /// `grid` x `grid` parameter grid; 224 gives 99,904 triangles (100,352 less the collapsed
    /// ones at the poles). Normals and tangents are generated from the geometry.
    pub fn displaced_sphere(grid: u32) -> Self {
        let grid = grid.max(3);
        let mut m = parametric(grid, grid, |u, v| {
            let (phi, theta) = (u * TAU, v * PI);
            let dir = Vec3::new(
                theta.sin() * phi.sin(),
                theta.cos(),
                theta.sin() * phi.cos(),
            );
            let r = 1.0 + 0.08 * (9.0 * theta).sin() * (7.0 * phi).sin();
            (dir * r, dir, Vec3::X, Vec3::Y)
        });
        m.generate_normals();
        m.generate_tangents();
        m.name = "displaced-sphere".into();
        m
    }

    fn append(&mut self, other: MeshData) {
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
            "obj" => load_obj(path, limits)?,
            "gltf" | "glb" => load_gltf(path, limits, roots)?,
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
        mesh.validate()?;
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
}

/// One quad: centre `c`, `right` = half-extent along +u, `up` = half-extent towards the image's
/// up (-v).
fn quad_face(c: Vec3, n: Vec3, right: Vec3, up: Vec3) -> MeshData {
    let corners = [(-1.0, 1.0), (1.0, 1.0), (1.0, -1.0), (-1.0, -1.0)];
    let positions = corners
        .iter()
        .map(|&(a, b)| (c + right * a + up * b).to_array())
        .collect();
    let uv0 = corners
        .iter()
        .map(|&(a, b)| [(a + 1.0) * 0.5, (1.0 - b) * 0.5])
        .collect();
    let t = right.normalize();
    let w = if n.cross(t).dot(up) < 0.0 { -1.0 } else { 1.0 };
    MeshData {
        name: String::new(),
        positions,
        normals: Some(vec![n.to_array(); 4]),
        tangents: Some(vec![[t.x, t.y, t.z, w]; 4]),
        uv0: Some(uv0),
        // (top-left, top-right, bottom-right, bottom-left) counter-clockwise seen from +n.
        indices: vec![0, 3, 2, 0, 2, 1],
        ..Default::default()
    }
}

/// A (nu + 1) x (nv + 1) grid over u, v in [0, 1]; `f` gives position, normal, dP/du, dP/dv.
fn parametric(nu: u32, nv: u32, f: impl Fn(f32, f32) -> (Vec3, Vec3, Vec3, Vec3)) -> MeshData {
    let mut m = MeshData::default();
    let (mut normals, mut tangents, mut uvs) = (Vec::new(), Vec::new(), Vec::new());
    for j in 0..=nv {
        for i in 0..=nu {
            let (u, v) = (i as f32 / nu as f32, j as f32 / nv as f32);
            let (p, n, dpdu, dpdv) = f(u, v);
            let n = n.normalize_or(Vec3::Y);
            let t = (dpdu - n * n.dot(dpdu))
                .try_normalize()
                .unwrap_or_else(|| n.any_orthonormal_vector());
            let w = if n.cross(t).dot(-dpdv) < 0.0 {
                -1.0
            } else {
                1.0
            };
            m.positions.push(p.to_array());
            normals.push(n.to_array());
            tangents.push(Vec4::new(t.x, t.y, t.z, w).to_array());
            uvs.push([u, v]);
        }
    }
    let row = nu + 1;
    for j in 0..nv {
        for i in 0..nu {
            let (a, b, c, d) = (
                j * row + i,
                j * row + i + 1,
                (j + 1) * row + i,
                (j + 1) * row + i + 1,
            );
            // v grows downwards and u to the right as seen from outside: a b / c d.
            m.indices.extend([a, c, d, a, d, b]);
        }
    }
    // Drop triangles that collapse at poles (zero area) so tangent accumulation and rasterizing
    // see only real triangles.
    let pos = m.positions.clone();
    m.indices = m
        .indices
        .chunks_exact(3)
        .filter(|t| {
            let [a, b, c] = [0, 1, 2].map(|k| Vec3::from(pos[t[k] as usize]));
            (b - a).cross(c - a).length_squared() > 1e-14
        })
        .flatten()
        .copied()
        .collect();
    m.normals = Some(normals);
    m.tangents = Some(tangents);
    m.uv0 = Some(uvs);
    m
}

fn load_obj(path: &Path, limits: &Limits) -> Result<MeshData, MeshError> {
    use shadeloom_techniques::precompute::mesh::{MeshError as ObjError, read_obj_models};
    let err = |message: String| MeshError::Load {
        path: path.to_path_buf(),
        message,
    };
    let models = read_obj_models(path, limits).map_err(|e| match e {
        ObjError::Input(e) => MeshError::from(e),
        ObjError::Limit { line, error, .. } => MeshError::Limit {
            path: path.to_path_buf(),
            line,
            error: Box::new(error),
        },
        ObjError::Syntax { line, message, .. } => MeshError::Syntax {
            path: path.to_path_buf(),
            line,
            message,
        },
        other => err(other.to_string()),
    })?;
    if models.is_empty() {
        return Err(err("no geometry".into()));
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
    Ok(out)
}

fn load_gltf(path: &Path, limits: &Limits, roots: &AssetRoots) -> Result<MeshData, MeshError> {
    let err = |message: String| MeshError::Load {
        path: path.to_path_buf(),
        message,
    };
    let (doc, buffers) = crate::gltf_input::import(path, limits, roots)?;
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
    for (node, world) in crate::gltf_input::scene_nodes(path, &scene, doc.nodes().len())? {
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
}
