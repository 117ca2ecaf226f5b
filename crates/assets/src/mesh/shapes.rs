//! The built-in meshes (plane, UV sphere, cube, torus, with analytic normals, UVs and tangents)
//! and the generated benchmark meshes.

use super::MeshData;
use crate::error::MeshError;
use glam::{Vec3, Vec4};
use std::f32::consts::{PI, TAU};

impl MeshData {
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

    /// The displaced sphere `r = 1 + 0.08 sin(9 theta) sin(7 phi)` (theta polar from +Y, phi
    /// azimuth) on a `rings x segments` grid, as the bakers' benchmark wants it: rings at
    /// theta = pi (i + 1/2) / rings (no vertex on the axis, so no degenerate triangle), each
    /// pole closed by a fan. Triangles: `2 * (rings - 1) * segments + 2 * segments` =
    /// `2 * rings * segments`. Closed and consistently wound (outward), UVs = (phi / 2 pi,
    /// theta / pi), normals area-weighted, no tangents.
    pub fn closed_displaced_sphere(rings: usize, segments: usize) -> Self {
        let rings = rings.max(1);
        let segments = segments.max(3);
        let radius = |theta: f32, phi: f32| 1.0 + 0.08 * (9.0 * theta).sin() * (7.0 * phi).sin();
        let point = |theta: f32, phi: f32| {
            let r = radius(theta, phi);
            [
                r * theta.sin() * phi.cos(),
                r * theta.cos(),
                -r * theta.sin() * phi.sin(),
            ]
        };
        let mut mesh = MeshData {
            name: "closed-displaced-sphere".into(),
            ..Default::default()
        };
        let mut uvs = Vec::new();
        for i in 0..rings {
            let theta = PI * (i as f32 + 0.5) / rings as f32;
            for j in 0..segments {
                let phi = TAU * j as f32 / segments as f32;
                mesh.positions.push(point(theta, phi));
                uvs.push([j as f32 / segments as f32, theta / PI]);
            }
        }
        let north = mesh.positions.len() as u32;
        mesh.positions.push(Vec3::Y.to_array());
        uvs.push([0.5, 0.0]);
        let south = north + 1;
        mesh.positions.push((-Vec3::Y).to_array());
        uvs.push([0.5, 1.0]);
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
        mesh.uv0 = Some(uvs);
        mesh.generate_normals();
        mesh
    }

    /// The ~100k-triangle mesh of the bakers' benchmark: [`Self::closed_displaced_sphere`] on a
    /// 224 x 224 grid (100,352 triangles).
    pub fn baking_benchmark_sphere() -> Self {
        Self::closed_displaced_sphere(224, 224)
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
