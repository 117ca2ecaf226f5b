//! The direction conventions of equirect and cube images (the module docs of [`super`] give
//! them) and the exact solid angles of their texels.

use glam::{Vec2, Vec3};
use std::f64::consts::PI;

/// Equirect (u, v) in \[0,1\]^2 -> unit direction (module docs for the convention).
pub fn equirect_uv_to_dir(u: f32, v: f32) -> Vec3 {
    let phi = (u - 0.5) * std::f32::consts::TAU;
    let lat = (0.5 - v) * std::f32::consts::PI;
    let (sl, cl) = lat.sin_cos();
    let (sp, cp) = phi.sin_cos();
    Vec3::new(cl * cp, sl, cl * sp)
}

/// Unit direction -> equirect (u, v); `u` in [0, 1], `v` in [0, 1]. At the poles
/// `atan2(0, 0) = 0` gives `u = 0.5`; any `u` is correct there.
pub fn dir_to_equirect_uv(d: Vec3) -> Vec2 {
    let d = d.normalize_or(Vec3::X);
    let u = 0.5 + d.z.atan2(d.x) / std::f32::consts::TAU;
    let v = 0.5 - d.y.clamp(-1.0, 1.0).asin() / std::f32::consts::PI;
    Vec2::new(u, v)
}

/// f64 version of [`equirect_uv_to_dir`], for sums that must be exact to 1e-9.
pub fn equirect_uv_to_dir_f64(u: f64, v: f64) -> glam::DVec3 {
    let phi = (u - 0.5) * 2.0 * PI;
    let lat = (0.5 - v) * PI;
    glam::DVec3::new(lat.cos() * phi.cos(), lat.sin(), lat.cos() * phi.sin())
}

/// One face of a cube map, in the storage order +X, -X, +Y, -Y, +Z, -Z.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum CubeFace {
    PosX = 0,
    NegX = 1,
    PosY = 2,
    NegY = 3,
    PosZ = 4,
    NegZ = 5,
}

impl CubeFace {
    pub const ALL: [CubeFace; 6] = [
        CubeFace::PosX,
        CubeFace::NegX,
        CubeFace::PosY,
        CubeFace::NegY,
        CubeFace::PosZ,
        CubeFace::NegZ,
    ];

    pub fn index(self) -> usize {
        self as usize
    }

    /// Short file-name suffix: `px nx py ny pz nz`.
    pub fn suffix(self) -> &'static str {
        ["px", "nx", "py", "ny", "pz", "nz"][self as usize]
    }

    /// Display name: `+X` ... `-Z`.
    pub fn name(self) -> &'static str {
        ["+X", "-X", "+Y", "-Y", "+Z", "-Z"][self as usize]
    }
}

/// Direction -> (face, s, t) with s, t in [0, 1] (SPEC table; ties X > Y > Z).
/// The zero vector maps to the centre of +X.
pub fn cube_dir_to_face_uv(d: Vec3) -> (CubeFace, f32, f32) {
    let (ax, ay, az) = (d.x.abs(), d.y.abs(), d.z.abs());
    let (face, sc, tc, ma) = if ax >= ay && ax >= az {
        if d.x >= 0.0 {
            (CubeFace::PosX, -d.z, -d.y, ax)
        } else {
            (CubeFace::NegX, d.z, -d.y, ax)
        }
    } else if ay >= az {
        if d.y >= 0.0 {
            (CubeFace::PosY, d.x, d.z, ay)
        } else {
            (CubeFace::NegY, d.x, -d.z, ay)
        }
    } else if d.z >= 0.0 {
        (CubeFace::PosZ, d.x, -d.y, az)
    } else {
        (CubeFace::NegZ, -d.x, -d.y, az)
    };
    if ma > 0.0 && ma.is_finite() {
        (face, 0.5 * (sc / ma + 1.0), 0.5 * (tc / ma + 1.0))
    } else {
        (CubeFace::PosX, 0.5, 0.5)
    }
}

/// The point of the face plane at distance 1 for face coordinates (a, b) = (2s-1, 2t-1).
/// Not normalised; (a, b) may lie outside [-1, 1] (the extended face plane).
pub fn face_point(face: CubeFace, a: f32, b: f32) -> Vec3 {
    match face {
        CubeFace::PosX => Vec3::new(1.0, -b, -a),
        CubeFace::NegX => Vec3::new(-1.0, -b, a),
        CubeFace::PosY => Vec3::new(a, 1.0, b),
        CubeFace::NegY => Vec3::new(a, -1.0, -b),
        CubeFace::PosZ => Vec3::new(a, -b, 1.0),
        CubeFace::NegZ => Vec3::new(-a, -b, -1.0),
    }
}

/// (face, s, t) -> unit direction; exact inverse of [`cube_dir_to_face_uv`] on \[0,1\]^2.
pub fn cube_face_uv_to_dir(face: CubeFace, s: f32, t: f32) -> Vec3 {
    face_point(face, 2.0 * s - 1.0, 2.0 * t - 1.0).normalize()
}

/// Exact solid angle of row `y` texels of a `width x height` equirect image:
/// `dphi * (sin(lat_top) - sin(lat_bottom))`.
pub fn equirect_texel_solid_angle(width: usize, height: usize, y: usize) -> f64 {
    let lat_top = PI * (0.5 - y as f64 / height as f64);
    let lat_bottom = PI * (0.5 - (y + 1) as f64 / height as f64);
    2.0 * PI / width as f64 * (lat_top.sin() - lat_bottom.sin())
}

/// Integral of (1 + a^2 + b^2)^(-3/2) over [0, a] x [0, b]: the solid angle seen through that
/// rectangle of the unit-distance face plane.
fn cube_area_element(a: f64, b: f64) -> f64 {
    (a * b).atan2((a * a + b * b + 1.0).sqrt())
}

/// Exact solid angle of texel (x, y) of an `size x size` cube face (same for every face).
pub fn cube_texel_solid_angle(size: usize, x: usize, y: usize) -> f64 {
    let n = size as f64;
    let a0 = 2.0 * x as f64 / n - 1.0;
    let a1 = 2.0 * (x + 1) as f64 / n - 1.0;
    let b0 = 2.0 * y as f64 / n - 1.0;
    let b1 = 2.0 * (y + 1) as f64 / n - 1.0;
    cube_area_element(a1, b1) - cube_area_element(a0, b1) - cube_area_element(a1, b0)
        + cube_area_element(a0, b0)
}

/// Orthonormal basis (t, b) completing the unit vector `n` (Duff et al. 2017, branchless, no
/// singularity except the sign switch at n.z = 0 which is continuous enough for sampling).
pub fn orthonormal_basis(n: Vec3) -> (Vec3, Vec3) {
    let sign = 1.0f32.copysign(n.z);
    let a = -1.0 / (sign + n.z);
    let b = n.x * n.y * a;
    (
        Vec3::new(1.0 + sign * n.x * n.x * a, sign * b, -sign * n.x),
        Vec3::new(b, sign + n.y * n.y * a, -n.y),
    )
}
