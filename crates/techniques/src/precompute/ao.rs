//! Ambient-occlusion baking by ray casting against an [`OcclusionBvh`].
//!
//! The stored value is the **cosine-weighted accessibility** of the hemisphere around the
//! normal: `A(p, n) = (1 / pi) * integral over the hemisphere of V(p, w) (n . w) dw`, with
//! `V = 1` when the ray from `p` towards `w` hits nothing within `max_distance`. 1 = fully open,
//! 0 = fully occluded; it is what the AO-modulate node multiplies the ambient term by.
//! Analytic checks: an open plane gives 1; a point on one face at the inner corner of a dihedral
//! of opening angle `alpha` (<= pi) gives `(1 - cos alpha) / 2`.
//!
//! Estimator: `samples` cosine-distributed directions per point (pdf = cos / pi, so the
//! estimate is the fraction of rays that escape), taken from a Hammersley set with a per-point
//! random Cranley-Patterson rotation: unbiased, deterministic for a given seed, and less noisy
//! than independent samples. Rays start `ray_offset` above the surface along the normal.

use std::time::Instant;

use glam::{Vec2, Vec3, Vec3A};
use obvhs::triangle::Triangle;
use rayon::prelude::*;

use super::irradiance::progress_bar;
use super::occlusion::{OcclusionBvh, OcclusionError, RaysFrom};
use super::sampling::{SplitMix64, cosine_hemisphere, hammersley, orthonormal_basis};
use shadeloom_assets::{MeshData, MeshError};

#[derive(Debug, thiserror::Error)]
pub enum AoError {
    #[error(transparent)]
    Mesh(#[from] MeshError),
    #[error(transparent)]
    Occlusion(#[from] OcclusionError),
    #[error("AO needs per-vertex normals (call MeshData::generate_normals)")]
    MissingNormals,
    #[error("lightmap UVs: {got} entries for {expected} vertices")]
    LightmapUvCount { got: usize, expected: usize },
    #[error("lightmap size {width}x{height} is not usable (1..={MAX_LIGHTMAP} per side)")]
    LightmapSize { width: usize, height: usize },
    #[error("AO needs at least one sample per point")]
    NoSamples,
    #[error("AO max_distance {0} must be above 0 (infinite: unlimited), and not NaN")]
    MaxDistance(f32),
}

fn check_options(opts: &AoOptions) -> Result<(), AoError> {
    if opts.samples == 0 {
        return Err(AoError::NoSamples);
    }
    if opts.max_distance.is_nan() || opts.max_distance <= 0.0 {
        return Err(AoError::MaxDistance(opts.max_distance));
    }
    Ok(())
}

/// Largest lightmap side [`AoBaker::bake_texels`] accepts (its rasteriser keeps 32 bytes per
/// texel).
pub const MAX_LIGHTMAP: usize = 8192;

/// Baking parameters.
#[derive(Clone, Debug)]
pub struct AoOptions {
    /// Rays per point.
    pub samples: u32,
    /// Occluders farther than this do not count (infinite: pure accessibility).
    pub max_distance: f32,
    /// Ray start offset along the normal, absolute; `None` = 1e-4 x the mesh's bounding-box
    /// diagonal (clears f32 self-intersection without skipping real contact geometry).
    pub ray_offset: Option<f32>,
    pub seed: u64,
    pub progress: bool,
}

impl Default for AoOptions {
    fn default() -> Self {
        Self {
            samples: 256,
            max_distance: f32::INFINITY,
            ray_offset: None,
            seed: 0x0A0A_0A0A,
            progress: false,
        }
    }
}

/// Per-vertex result.
#[derive(Clone, Debug)]
pub struct AoVertices {
    pub values: Vec<f32>,
    pub rays: u64,
    pub seconds: f64,
}

impl AoVertices {
    pub fn rays_per_second(&self) -> f64 {
        self.rays as f64 / self.seconds.max(1e-12)
    }
}

/// Per-texel result. Texel (x, y) covers lightmap UV `((x + 0.5) / width, (y + 0.5) / height)`
/// (row 0 at v = 0). Texels no triangle covers hold 1.0 and `covered == false`; where triangles
/// overlap in UV space, the first one (lowest triangle index) wins.
#[derive(Clone, Debug)]
pub struct AoTexels {
    pub width: usize,
    pub height: usize,
    pub values: Vec<f32>,
    pub covered: Vec<bool>,
    pub rays: u64,
    pub seconds: f64,
}

/// The mesh's triangles in an occlusion BVH, ready to cast rays. The mesh is moved into a
/// unit box first (centre at the origin, largest extent 1), so that ray offsets, intersection
/// tolerances and the f32 arithmetic behave the same at every scale (a box of size 1e-20 or
/// 1e19 bakes as a box of size 1); queries are mapped into that box.
pub struct AoBaker {
    bvh: OcclusionBvh,
    /// Diagonal of the unit-box mesh's bounds (1 to sqrt 3).
    diagonal: f32,
    center: Vec3,
    scale: f32,
}

impl AoBaker {
    /// Builds the BVH over the triangles of a valid mesh that can occlude: zero-area triangles
    /// and exact duplicates are left out (they change no answer and, thousands on one spot,
    /// made the hierarchy degenerate).
    pub fn new(mesh: &MeshData) -> Result<Self, AoError> {
        mesh.validate()?;
        let (lo, hi) = mesh.bounds();
        let center = (lo + hi) * 0.5;
        // The largest extent, not the diagonal: squaring 1e19 overflows f32.
        let extent = (hi - lo).max_element();
        let scale = if extent > 0.0 && extent.is_finite() {
            1.0 / extent
        } else {
            1.0
        };
        let unit = |p: Vec3| (p - center) * scale;
        let diagonal = ((hi - lo) * scale).length();
        let mut seen = std::collections::HashSet::new();
        let tris: Vec<Triangle> = (0..mesh.triangle_count())
            .filter_map(|t| {
                let [a, b, c] = mesh.triangle(t).map(|i| unit(mesh.position(i)));
                let area2 = (b - a).cross(c - a).length_squared();
                if area2.is_nan() || area2 <= 1e-24 {
                    return None;
                }
                let mut key = [a, b, c].map(|v| v.to_array().map(f32::to_bits));
                key.sort_unstable();
                seen.insert(key).then(|| Triangle {
                    v0: Vec3A::from(a),
                    v1: Vec3A::from(b),
                    v2: Vec3A::from(c),
                })
            })
            .collect();
        Ok(Self {
            bvh: OcclusionBvh::new(&tris)?,
            diagonal,
            center,
            scale,
        })
    }

    /// Ray start offset in the unit box.
    fn offset(&self, opts: &AoOptions) -> f32 {
        opts.ray_offset
            .map_or(1e-4 * self.diagonal, |o| o * self.scale)
    }

    fn unit(&self, p: Vec3) -> Vec3 {
        (p - self.center) * self.scale
    }

    /// True when the ray from `origin` along unit `dir` hits no triangle within `max_distance`.
    pub fn unoccluded(&self, origin: Vec3, dir: Vec3, max_distance: f32) -> bool {
        self.bvh
            .unoccluded(self.unit(origin), dir, 0.0, max_distance * self.scale)
    }

    /// Accessibility at point `p` with normal `n`; `stream` selects the sample rotation (use a
    /// different value per point).
    pub fn accessibility_at(&self, p: Vec3, n: Vec3, opts: &AoOptions, stream: u64) -> f32 {
        self.accessibility_with(&mut self.bvh.rays_from(self.unit(p)), p, n, opts, stream)
    }

    /// [`Self::accessibility_at`] reusing `rays`' buffers (one per worker thread).
    fn accessibility_with(
        &self,
        rays: &mut RaysFrom,
        p: Vec3,
        n: Vec3,
        opts: &AoOptions,
        stream: u64,
    ) -> f32 {
        let samples = opts.samples.max(1);
        let Some(n) = n.try_normalize() else {
            return 1.0;
        };
        let (t, b) = orthonormal_basis(n);
        rays.set_origin(self.unit(p) + n * self.offset(opts));
        let max_distance = opts.max_distance * self.scale;
        let mut rng = SplitMix64::new(opts.seed ^ stream.wrapping_mul(0x9E37_79B9_7F4A_7C15));
        let (o1, o2) = (rng.next_f32(), rng.next_f32());
        let mut open = 0u32;
        for i in 0..samples {
            let (u1, u2) = hammersley(i, samples);
            let local = cosine_hemisphere((u1 + o1).fract(), (u2 + o2).fract());
            // Unit within rounding: (t, b, n) is orthonormal and `local` unit.
            let dir = t * local.x + b * local.y + n * local.z;
            if rays.unoccluded(dir, max_distance) {
                open += 1;
            }
        }
        open as f32 / samples as f32
    }

    /// Accessibility at every vertex of `mesh` (its positions and normals), in parallel.
    pub fn bake_vertices(&self, mesh: &MeshData, opts: &AoOptions) -> Result<AoVertices, AoError> {
        mesh.validate()?;
        check_options(opts)?;
        let normals = mesh.vertex_normals().ok_or(AoError::MissingNormals)?;
        let start = Instant::now();
        let n = mesh.positions.len();
        let bar = progress_bar(opts.progress, n as u64, "AO per vertex");
        let values: Vec<f32> = (0..n)
            .into_par_iter()
            .with_min_len(64)
            .map_init(
                || self.bvh.rays_from(Vec3::ZERO),
                |rays, i| {
                    let v = self.accessibility_with(
                        rays,
                        mesh.position(i),
                        Vec3::from(normals[i]),
                        opts,
                        i as u64,
                    );
                    if i % 64 == 0 {
                        bar.inc(64);
                    }
                    v
                },
            )
            .collect();
        bar.finish_and_clear();
        Ok(AoVertices {
            values,
            rays: n as u64 * opts.samples as u64,
            seconds: start.elapsed().as_secs_f64(),
        })
    }

    /// Accessibility at the texel centres of a `width x height` lightmap laid out by the second
    /// UV set `lightmap_uvs` (one per vertex); positions and normals are interpolated
    /// barycentrically inside each triangle.
    pub fn bake_texels(
        &self,
        mesh: &MeshData,
        lightmap_uvs: &[Vec2],
        width: usize,
        height: usize,
        opts: &AoOptions,
    ) -> Result<AoTexels, AoError> {
        mesh.validate()?;
        check_options(opts)?;
        let normals = mesh.vertex_normals().ok_or(AoError::MissingNormals)?;
        if lightmap_uvs.len() != mesh.positions.len() {
            return Err(AoError::LightmapUvCount {
                got: lightmap_uvs.len(),
                expected: mesh.positions.len(),
            });
        }
        if width == 0 || height == 0 || width > MAX_LIGHTMAP || height > MAX_LIGHTMAP {
            return Err(AoError::LightmapSize { width, height });
        }
        let start = Instant::now();
        // Rasterise triangles in lightmap space: for each texel, the first triangle covering its
        // centre and the barycentrics there.
        let mut owner: Vec<Option<(usize, Vec3)>> = vec![None; width * height];
        let scale = Vec2::new(width as f32, height as f32);
        for t in 0..mesh.triangle_count() {
            let [a, b, c] = mesh.triangle(t);
            let (pa, pb, pc) = (
                lightmap_uvs[a] * scale,
                lightmap_uvs[b] * scale,
                lightmap_uvs[c] * scale,
            );
            if !(pa.is_finite() && pb.is_finite() && pc.is_finite()) {
                continue;
            }
            let area = (pb - pa).perp_dot(pc - pa);
            if area.abs() < 1e-12 {
                continue;
            }
            let lo = pa.min(pb).min(pc);
            let hi = pa.max(pb).max(pc);
            let x0 = (lo.x - 0.5).floor().max(0.0) as usize;
            let y0 = (lo.y - 0.5).floor().max(0.0) as usize;
            let x1 = ((hi.x - 0.5).ceil().max(0.0) as usize).min(width - 1);
            let y1 = ((hi.y - 0.5).ceil().max(0.0) as usize).min(height - 1);
            for y in y0..=y1 {
                for x in x0..=x1 {
                    let slot = &mut owner[y * width + x];
                    if slot.is_some() {
                        continue;
                    }
                    let p = Vec2::new(x as f32 + 0.5, y as f32 + 0.5);
                    let wa = (pb - p).perp_dot(pc - p) / area;
                    let wb = (pc - p).perp_dot(pa - p) / area;
                    let wc = 1.0 - wa - wb;
                    let eps = -1e-5;
                    if wa >= eps && wb >= eps && wc >= eps {
                        *slot = Some((t, Vec3::new(wa, wb, wc)));
                    }
                }
            }
        }
        let covered_count = owner.iter().filter(|o| o.is_some()).count();
        let bar = progress_bar(opts.progress, covered_count as u64, "AO per texel");
        let values: Vec<f32> = owner
            .par_iter()
            .enumerate()
            .with_min_len(64)
            .map_init(
                || self.bvh.rays_from(Vec3::ZERO),
                |rays, (i, o)| match *o {
                    None => 1.0,
                    Some((t, w)) => {
                        let [a, b, c] = mesh.triangle(t);
                        let p = mesh.position(a) * w.x
                            + mesh.position(b) * w.y
                            + mesh.position(c) * w.z;
                        let n = |i: usize| Vec3::from(normals[i]);
                        let n = n(a) * w.x + n(b) * w.y + n(c) * w.z;
                        bar.inc(1);
                        self.accessibility_with(rays, p, n, opts, i as u64)
                    }
                },
            )
            .collect();
        bar.finish_and_clear();
        Ok(AoTexels {
            width,
            height,
            covered: owner.iter().map(Option::is_some).collect(),
            values,
            rays: covered_count as u64 * opts.samples as u64,
            seconds: start.elapsed().as_secs_f64(),
        })
    }
}

/// Convenience: per-vertex AO of a mesh (normals computed if missing).
pub fn bake_vertex_ao(mesh: &MeshData, opts: &AoOptions) -> Result<AoVertices, AoError> {
    if mesh.vertex_normals().is_some() {
        AoBaker::new(mesh)?.bake_vertices(mesh, opts)
    } else {
        mesh.validate()?;
        let mut m = mesh.clone();
        m.generate_normals();
        AoBaker::new(&m)?.bake_vertices(&m, opts)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A square of side 2 * half in the plane y = 0, split into a k x k grid, normals +Y.
    fn plane(half: f32, k: usize) -> MeshData {
        let mut m = MeshData::default();
        let (mut normals, mut uvs) = (Vec::new(), Vec::new());
        for j in 0..=k {
            for i in 0..=k {
                let x = -half + 2.0 * half * i as f32 / k as f32;
                let z = -half + 2.0 * half * j as f32 / k as f32;
                m.positions.push([x, 0.0, z]);
                normals.push([0.0, 1.0, 0.0]);
                uvs.push([i as f32 / k as f32, j as f32 / k as f32]);
            }
        }
        m.normals = Some(normals);
        m.uv0 = Some(uvs);
        for j in 0..k {
            for i in 0..k {
                let a = (j * (k + 1) + i) as u32;
                let (b, c, d) = (a + 1, a + (k + 1) as u32, a + (k + 2) as u32);
                m.indices.extend([a, c, b, b, c, d]);
            }
        }
        m
    }

    /// Floor (y = 0, z in [0, len]) and a wall hinged on the x axis at opening angle `alpha`
    /// from the floor, both spanning x in [-len, len].
    fn dihedral(alpha: f32, len: f32) -> MeshData {
        let w = Vec3::new(0.0, alpha.sin(), alpha.cos());
        // Floor and wall do not share vertices, so each keeps its own crisp normal.
        let mut m = MeshData {
            positions: [
                Vec3::new(-len, 0.0, 0.0),
                Vec3::new(len, 0.0, 0.0),
                Vec3::new(len, 0.0, len),
                Vec3::new(-len, 0.0, len),
                Vec3::new(-len, 0.0, 0.0),
                Vec3::new(len, 0.0, 0.0),
                Vec3::new(len, 0.0, 0.0) + w * len,
                Vec3::new(-len, 0.0, 0.0) + w * len,
            ]
            .map(|v| v.to_array())
            .to_vec(),
            indices: vec![0, 2, 1, 0, 3, 2, 4, 5, 6, 4, 6, 7],
            ..MeshData::default()
        };
        m.generate_normals();
        m
    }

    /// 4 binomial standard deviations of an N-sample escape fraction: a bound the stratified
    /// estimator stays well inside (it only lowers the variance).
    fn tolerance(p: f64, n: u32) -> f64 {
        4.0 * (p * (1.0 - p) / n as f64).sqrt().max(1.0 / n as f64)
    }

    #[test]
    fn ao_does_not_depend_on_the_scale_and_ignores_duplicate_and_degenerate_triangles() {
        let base = dihedral(std::f32::consts::FRAC_PI_2, 10.0);
        let opts = AoOptions {
            samples: 256,
            ..AoOptions::default()
        };
        let at = Vec3::new(0.0, 0.0, 1.0);
        let reference = AoBaker::new(&base)
            .expect("baker")
            .accessibility_at(at, Vec3::Y, &opts, 7);
        assert!(reference > 0.5 && reference < 1.0, "{reference}");
        for scale in [1e-20f32, 1e-6, 1e10, 1e19] {
            let mut scaled = base.clone();
            scaled
                .positions
                .iter_mut()
                .for_each(|p| *p = p.map(|c| c * scale));
            let got = AoBaker::new(&scaled).expect("baker").accessibility_at(
                at * scale,
                Vec3::Y,
                &opts,
                7,
            );
            assert!(
                (got - reference).abs() < 0.02,
                "scale {scale}: {got} vs {reference}"
            );
        }
        // The same triangles 20,000 times over, plus zero-area ones: the same answer.
        let mut crowded = base.clone();
        let original = crowded.indices.clone();
        for _ in 0..20_000 {
            crowded.indices.extend_from_slice(&original);
        }
        crowded.indices.extend([0, 0, 0, 1, 1, 2]);
        let got = AoBaker::new(&crowded)
            .expect("baker")
            .accessibility_at(at, Vec3::Y, &opts, 7);
        assert_eq!(got, reference);
        let nan = AoOptions {
            max_distance: f32::NAN,
            ..opts
        };
        assert!(matches!(
            bake_vertex_ao(&base, &nan),
            Err(AoError::MaxDistance(_))
        ));
    }

    #[test]
    fn open_plane_is_fully_accessible() {
        let mesh = plane(1.0, 8);
        let baker = AoBaker::new(&mesh).expect("bvh");
        let opts = AoOptions {
            samples: 512,
            ..Default::default()
        };
        let ao = baker.bake_vertices(&mesh, &opts).expect("bake");
        assert!(ao.values.iter().all(|&v| v == 1.0), "{:?}", ao.values);
        assert_eq!(ao.rays, 81 * 512);
        // Facing into the plane from just above it: fully blocked in the middle.
        let down = baker.accessibility_at(Vec3::new(0.1, 0.5, 0.2), -Vec3::Y, &opts, 1);
        assert!(down < 0.25, "{down}");
    }

    #[test]
    fn dihedral_corner_matches_one_minus_cos_over_two() {
        let samples = 16384;
        for deg in [30.0f32, 60.0, 90.0, 120.0, 150.0] {
            let alpha = deg.to_radians();
            let mesh = dihedral(alpha, 10.0);
            let baker = AoBaker::new(&mesh).expect("bvh");
            let opts = AoOptions {
                samples,
                ray_offset: Some(1e-5),
                ..Default::default()
            };
            // On the floor, 1e-3 from the crease: the finite 10-unit faces miss ~1e-4 of it.
            let got = baker.accessibility_at(Vec3::new(0.0, 0.0, 1e-3), Vec3::Y, &opts, 3) as f64;
            let expected = (1.0 - (alpha as f64).cos()) / 2.0;
            let tol = tolerance(expected, samples);
            assert!(
                (got - expected).abs() < tol,
                "alpha {deg}: {got} vs {expected} (tol {tol})"
            );
            // The wrong formula (sin(alpha / 2), the bisector normal) would be far off.
            if deg < 150.0 {
                assert!((got - (alpha as f64 / 2.0).sin()).abs() > 5.0 * tol);
            }
        }
    }

    #[test]
    fn per_texel_bake_near_a_wall_gives_one_half() {
        // Floor with a tall right-angle wall at z = 0: every floor point near the wall (relative
        // to the wall size) sees exactly the half of its cosine-weighted hemisphere away from it.
        let mesh = dihedral(std::f32::consts::FRAC_PI_2, 50.0);
        let baker = AoBaker::new(&mesh).expect("bvh");
        // Lightmap: the floor region x in [-1, 1], z in [0, 1] maps to the whole map (the
        // floor's other parts and the wall fall outside it).
        // The wall (vertices 4..8) maps to v in [-50, 0], outside the map.
        let uv2: Vec<Vec2> = mesh
            .positions
            .iter()
            .enumerate()
            .map(|(i, &[x, y, z])| {
                let v = if i >= 4 { -y } else { z };
                Vec2::new((x + 1.0) / 2.0, v)
            })
            .collect();
        assert!(
            mesh.normals.as_ref().unwrap()[..4]
                .iter()
                .all(|&n| n == [0.0, 1.0, 0.0])
        );
        let opts = AoOptions {
            samples: 2048,
            ray_offset: Some(1e-4),
            ..Default::default()
        };
        let res = baker.bake_texels(&mesh, &uv2, 8, 8, &opts).expect("bake");
        let covered = res.covered.iter().filter(|&&c| c).count();
        assert_eq!(covered, 64, "the floor triangles cover the whole map");
        let tol = tolerance(0.5, 2048) + 0.01; // + escape past the 50-unit wall from z <= 1
        for (i, v) in res.values.iter().enumerate() {
            assert!((*v as f64 - 0.5).abs() < tol, "texel {i}: {v}");
        }
        assert_eq!(res.rays, 64 * 2048);
        assert!(baker.bake_texels(&mesh, &uv2[..2], 8, 8, &opts).is_err());
        assert!(baker.bake_texels(&mesh, &uv2, 0, 8, &opts).is_err());
    }

    #[test]
    fn closed_sphere_interior_is_dark_and_bunny_bakes() {
        let sphere = MeshData::closed_displaced_sphere(24, 24);
        let baker = AoBaker::new(&sphere).expect("bvh");
        let opts = AoOptions {
            samples: 64,
            ..Default::default()
        };
        assert_eq!(baker.accessibility_at(Vec3::ZERO, Vec3::Y, &opts, 0), 0.0);
        let bunny = MeshData::load_obj(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../assets/meshes/bunny.obj"
        ))
        .expect("bunny");
        let ao = bake_vertex_ao(&bunny, &opts).expect("bake");
        assert_eq!(ao.values.len(), bunny.positions.len());
        let mean = ao.values.iter().sum::<f32>() / ao.values.len() as f32;
        // A mostly convex scan: most of it open, some crevices (ears, legs).
        assert!(mean > 0.6 && mean < 0.98, "{mean}");
        assert!(ao.values.iter().any(|&v| v < 0.5));
        assert!(ao.values.iter().all(|&v| (0.0..=1.0).contains(&v)));
        let empty = MeshData::default();
        let none = AoBaker::new(&empty).expect("empty ok");
        assert!(none.unoccluded(Vec3::ZERO, Vec3::X, f32::INFINITY));
        assert!(matches!(
            AoBaker::new(&bunny).expect("bvh").bake_vertices(
                &MeshData {
                    normals: None,
                    ..bunny.clone()
                },
                &opts
            ),
            Err(AoError::MissingNormals)
        ));
    }
}
