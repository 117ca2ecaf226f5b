//! HDR environment input: equirect and cube images, their direction conventions, exact texel
//! solid angles, loading (`.hdr` through `image`, `.exr` through `exr`), resampling and writing.
//!
//! # Direction conventions (shared with the `env-lookup` node)
//!
//! Equirect: `u = 0.5 + atan2(d.z, d.x) / (2 pi)`, `v = 0.5 - asin(d.y) / pi`, so `v = 0` (the
//! first row of the image file) is +Y, `(0.5, 0.5)` is +X, `u = 0.75` is +Z and the seam `u = 0|1`
//! is -X. Texel `(x, y)` of a `W x H` image has its centre at `((x + 0.5) / W, (y + 0.5) / H)`.
//!
//! Cube: faces +X, -X, +Y, -Y, +Z, -Z (index 0..6), `s = (sc / |ma| + 1) / 2`,
//! `t = (tc / |ma| + 1) / 2` with the SPEC table (OpenGL / Vulkan / WebGPU):
//!
//! | face | sc | tc | ma |
//! |---|---|---|---|
//! | +X | -z | -y | x |
//! | -X | +z | -y | x |
//! | +Y | +x | +z | y |
//! | -Y | +x | -z | y |
//! | +Z | +x | -y | z |
//! | -Z | -x | -y | z |
//!
//! Texel `(i, j)` of an `N x N` face has its centre at `s = (i + 0.5) / N`, `t = (j + 0.5) / N`;
//! `t = 0` is the first row of the face image. The major axis is the largest `|component|`; ties go
//! to X, then Y, then Z.
//!
//! # Non-finite and negative texels
//!
//! Radiance is non-negative and finite. With [`NonFinitePolicy::ReplaceWithZero`] (the default)
//! a texel with any NaN or infinite channel becomes black (all three channels 0) and negative
//! finite channels are clamped to 0; both are counted in the [`SanitizeReport`] so callers can
//! warn. [`NonFinitePolicy::Reject`] turns any non-finite texel into [`EnvError::NonFinite`]
//! (negative channels are still clamped and counted).

use std::f64::consts::PI;
use std::io::Cursor;
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::Path;

use glam::{Vec2, Vec3};
use rayon::prelude::*;

/// Largest accepted image side. Headers claiming more are rejected before any allocation so a
/// corrupt header cannot make the loader allocate gigabytes.
pub const MAX_IMAGE_DIM: usize = 16384;

/// Linear RGB radiance of one texel.
pub type Rgb = [f32; 3];

/// Errors from loading, validating and writing environment images.
#[derive(Debug, thiserror::Error)]
pub enum EnvError {
    #[error("cannot read {name}: {source}")]
    Io {
        name: String,
        #[source]
        source: std::io::Error,
    },
    #[error("{name}: not a Radiance .hdr or OpenEXR file (unrecognised signature)")]
    UnknownFormat { name: String },
    #[error("{name}: corrupt or truncated {format} data: {message}")]
    Decode {
        name: String,
        format: &'static str,
        message: String,
    },
    #[error("{name}: image size {width}x{height} is not usable ({reason})")]
    BadDimensions {
        name: String,
        width: usize,
        height: usize,
        reason: &'static str,
    },
    #[error("{name}: {count} texel(s) hold NaN or infinity (policy: reject)")]
    NonFinite { name: String, count: usize },
    #[error("{what}: expected {expected} texels, got {got}")]
    TexelCount {
        what: &'static str,
        expected: usize,
        got: usize,
    },
    #[error("cube face {face} is {width}x{height}, expected {size}x{size} like face +X")]
    CubeFaceMismatch {
        face: &'static str,
        width: usize,
        height: usize,
        size: usize,
    },
    #[error("cannot write {name}: {message}")]
    Encode { name: String, message: String },
    /// A value the output format cannot hold (written as 0 before: a silent wrong answer).
    #[error(
        "cannot write {name}: texel ({x}, {y}) is {}, more than {format} holds (largest {max:e}); scale the environment down",
        magnitude(*.value)
    )]
    Unrepresentable {
        name: String,
        x: usize,
        y: usize,
        value: f32,
        format: &'static str,
        max: f32,
    },
}

/// What to do with NaN / infinite texels at load time (see the module docs).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum NonFinitePolicy {
    #[default]
    ReplaceWithZero,
    Reject,
}

/// Counts of texels that the sanitiser changed.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct SanitizeReport {
    /// Texels with at least one NaN or infinite channel (set to black).
    pub non_finite: usize,
    /// Texels with at least one negative finite channel (clamped to 0).
    pub negative: usize,
}

impl SanitizeReport {
    pub fn is_clean(&self) -> bool {
        self.non_finite == 0 && self.negative == 0
    }

    fn add(&mut self, other: SanitizeReport) {
        self.non_finite += other.non_finite;
        self.negative += other.negative;
    }
}

/// The warning every command prints for an environment that was not clean.
impl std::fmt::Display for SanitizeReport {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "{} texel(s) with NaN/Inf set to black, {} with negative channels clamped to 0",
            self.non_finite, self.negative
        )
    }
}

/// Applies the NaN / negative policy in place and reports what it changed.
pub fn sanitize(texels: &mut [Rgb]) -> SanitizeReport {
    let mut report = SanitizeReport::default();
    for t in texels {
        if t.iter().any(|c| !c.is_finite()) {
            *t = [0.0; 3];
            report.non_finite += 1;
        } else if t.iter().any(|&c| c < 0.0) {
            for c in t.iter_mut() {
                *c = c.max(0.0);
            }
            report.negative += 1;
        }
    }
    report
}

// ---------------------------------------------------------------------------------------------
// Direction conventions
// ---------------------------------------------------------------------------------------------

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

/// f64 version of [`equirect_uv_to_dir`], for tests that need sums exact to 1e-9.
#[cfg(test)]
pub(crate) fn equirect_uv_to_dir_f64(u: f64, v: f64) -> glam::DVec3 {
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
pub(crate) fn face_point(face: CubeFace, a: f32, b: f32) -> Vec3 {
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

// ---------------------------------------------------------------------------------------------
// Images
// ---------------------------------------------------------------------------------------------

/// A latitude-longitude environment, row-major, row 0 at the top (+Y).
#[derive(Clone, Debug, PartialEq)]
pub struct EquirectImage {
    width: usize,
    height: usize,
    texels: Vec<Rgb>,
}

impl EquirectImage {
    /// Wraps texels (row-major, `width * height`). Any size >= 1x1 is accepted here; the file
    /// loaders additionally require the 2:1 aspect of an equirect panorama.
    pub fn new(width: usize, height: usize, texels: Vec<Rgb>) -> Result<Self, EnvError> {
        check_dims("equirect", width, height)?;
        if texels.len() != width * height {
            return Err(EnvError::TexelCount {
                what: "equirect image",
                expected: width * height,
                got: texels.len(),
            });
        }
        Ok(Self {
            width,
            height,
            texels,
        })
    }

    /// Evaluates `f` at every texel centre (sizes below 1 are raised to 1).
    pub fn from_fn(width: usize, height: usize, f: impl Fn(Vec3) -> Rgb + Sync) -> Self {
        let (width, height) = (width.max(1), height.max(1));
        let texels = (0..width * height)
            .into_par_iter()
            .map(|i| f(texel_dir_equirect(width, height, i % width, i / width)))
            .collect();
        Self {
            width,
            height,
            texels,
        }
    }

    pub fn width(&self) -> usize {
        self.width
    }

    pub fn height(&self) -> usize {
        self.height
    }

    pub fn texels(&self) -> &[Rgb] {
        &self.texels
    }

    pub fn texels_mut(&mut self) -> &mut [Rgb] {
        &mut self.texels
    }

    pub fn texel(&self, x: usize, y: usize) -> Rgb {
        self.texels[y * self.width + x]
    }

    /// Direction through the centre of texel (x, y).
    pub fn texel_dir(&self, x: usize, y: usize) -> Vec3 {
        texel_dir_equirect(self.width, self.height, x, y)
    }

    /// Exact solid angle of the texels of row `y`.
    pub fn texel_solid_angle(&self, y: usize) -> f64 {
        equirect_texel_solid_angle(self.width, self.height, y)
    }

    /// Bilinear lookup. Wraps around the u seam; above the top row / below the bottom row it
    /// continues over the pole (row 0 seen from the opposite longitude), so the filter is
    /// continuous everywhere on the sphere.
    pub fn sample_bilinear(&self, d: Vec3) -> Rgb {
        let uv = dir_to_equirect_uv(d);
        self.sample_bilinear_uv(uv.x, uv.y)
    }

    /// [`Self::sample_bilinear`] at equirect coordinates (u, v) (same wrapping rules).
    pub fn sample_bilinear_uv(&self, u: f32, v: f32) -> Rgb {
        bilinear(
            u * self.width as f32 - 0.5,
            v * self.height as f32 - 0.5,
            |x, y| self.fetch_wrapped(x, y),
        )
    }

    fn fetch_wrapped(&self, x: i64, y: i64) -> Rgb {
        let (w, h) = (self.width as i64, self.height as i64);
        let (mut x, mut y) = (x, y);
        if y < 0 {
            y = -1 - y;
            x += w / 2;
        } else if y >= h {
            y = 2 * h - 1 - y;
            x += w / 2;
        }
        let y = y.clamp(0, h - 1);
        let x = x.rem_euclid(w);
        self.texels[(y * w + x) as usize]
    }

    /// Solid-angle-weighted 2x2 average (the next level of a mip pyramid). Needs even sizes.
    pub fn downsample2(&self) -> Option<Self> {
        if self.width < 2
            || self.height < 2
            || !self.width.is_multiple_of(2)
            || !self.height.is_multiple_of(2)
        {
            return None;
        }
        let (w2, h2) = (self.width / 2, self.height / 2);
        let mut texels = vec![[0.0f32; 3]; w2 * h2];
        texels.par_chunks_mut(w2).enumerate().for_each(|(y, row)| {
            let wa = self.texel_solid_angle(2 * y);
            let wb = self.texel_solid_angle(2 * y + 1);
            let norm = 1.0 / (2.0 * (wa + wb));
            for (x, out) in row.iter_mut().enumerate() {
                let a0 = self.texel(2 * x, 2 * y);
                let a1 = self.texel(2 * x + 1, 2 * y);
                let b0 = self.texel(2 * x, 2 * y + 1);
                let b1 = self.texel(2 * x + 1, 2 * y + 1);
                for c in 0..3 {
                    let s = wa * (a0[c] as f64 + a1[c] as f64) + wb * (b0[c] as f64 + b1[c] as f64);
                    out[c] = (s * norm) as f32;
                }
            }
        });
        Some(Self {
            width: w2,
            height: h2,
            texels,
        })
    }

    /// Resamples to a cube of `size x size` faces. Each output texel averages a k x k grid of
    /// bilinear lookups weighted by their solid angle, with k chosen from the ratio of source to
    /// destination texel density, so downsizing filters (area average) instead of aliasing.
    pub fn to_cube(&self, size: usize) -> CubeImage {
        let size = size.max(1);
        let ratio = (self.width * self.height) as f64 / (6 * size * size) as f64;
        let k = supersample_factor(ratio);
        CubeImage::from_texel_fn(size, |face, x, y| {
            area_filtered(face, size, x, y, k, |d| self.sample_bilinear(d))
        })
    }
}

fn texel_dir_equirect(width: usize, height: usize, x: usize, y: usize) -> Vec3 {
    equirect_uv_to_dir(
        (x as f32 + 0.5) / width as f32,
        (y as f32 + 0.5) / height as f32,
    )
}

fn supersample_factor(ratio: f64) -> usize {
    (ratio.sqrt().ceil() as usize).clamp(1, 8)
}

/// Average of `f` over a k x k grid inside cube texel (x, y), weighted by the solid-angle density.
fn area_filtered(
    face: CubeFace,
    size: usize,
    x: usize,
    y: usize,
    k: usize,
    f: impl Fn(Vec3) -> Rgb,
) -> Rgb {
    let n = size as f32;
    let mut acc = [0.0f64; 3];
    let mut wsum = 0.0f64;
    for j in 0..k {
        for i in 0..k {
            let s = (x as f32 + (i as f32 + 0.5) / k as f32) / n;
            let t = (y as f32 + (j as f32 + 0.5) / k as f32) / n;
            let p = face_point(face, 2.0 * s - 1.0, 2.0 * t - 1.0);
            let w = (p.length_squared() as f64).powf(-1.5);
            let v = f(p.normalize());
            for c in 0..3 {
                acc[c] += w * v[c] as f64;
            }
            wsum += w;
        }
    }
    acc.map(|a| (a / wsum) as f32)
}

/// A cube map: six square faces, order +X, -X, +Y, -Y, +Z, -Z, each row-major with row 0 at t = 0.
#[derive(Clone, Debug, PartialEq)]
pub struct CubeImage {
    size: usize,
    faces: [Vec<Rgb>; 6],
}

impl CubeImage {
    pub fn new(size: usize, faces: [Vec<Rgb>; 6]) -> Result<Self, EnvError> {
        check_dims("cube face", size, size)?;
        for f in &faces {
            if f.len() != size * size {
                return Err(EnvError::TexelCount {
                    what: "cube face",
                    expected: size * size,
                    got: f.len(),
                });
            }
        }
        Ok(Self { size, faces })
    }

    /// Evaluates `f` at every texel centre direction (parallel).
    pub fn from_fn(size: usize, f: impl Fn(Vec3) -> Rgb + Sync) -> Self {
        Self::from_texel_fn(size, |face, x, y| f(texel_dir_cube(face, size, x, y)))
    }

    /// Evaluates `f(face, x, y)` for every texel (parallel over all texels of all faces).
    pub fn from_texel_fn(size: usize, f: impl Fn(CubeFace, usize, usize) -> Rgb + Sync) -> Self {
        let size = size.max(1);
        let faces = CubeFace::ALL.map(|face| {
            (0..size * size)
                .into_par_iter()
                .map(|i| f(face, i % size, i / size))
                .collect::<Vec<_>>()
        });
        Self { size, faces }
    }

    pub fn size(&self) -> usize {
        self.size
    }

    pub fn face(&self, face: CubeFace) -> &[Rgb] {
        &self.faces[face.index()]
    }

    pub fn faces(&self) -> &[Vec<Rgb>; 6] {
        &self.faces
    }

    pub fn texel(&self, face: CubeFace, x: usize, y: usize) -> Rgb {
        self.faces[face.index()][y * self.size + x]
    }

    /// Direction through the centre of texel (x, y) of `face`.
    pub fn texel_dir(&self, face: CubeFace, x: usize, y: usize) -> Vec3 {
        texel_dir_cube(face, self.size, x, y)
    }

    /// Exact solid angle of texel (x, y) (the same on every face).
    pub fn texel_solid_angle(&self, x: usize, y: usize) -> f64 {
        cube_texel_solid_angle(self.size, x, y)
    }

    /// Bilinear lookup that filters across face edges: taps that fall outside the face are
    /// taken on the extended face plane and re-projected onto the neighbouring face (what
    /// seamless cube filtering does on Vulkan / WebGPU, up to the corner texels).
    pub fn sample_bilinear(&self, d: Vec3) -> Rgb {
        let (face, s, t) = cube_dir_to_face_uv(d);
        let n = self.size as f32;
        bilinear(s * n - 0.5, t * n - 0.5, |i, j| {
            self.fetch_extended(face, i, j)
        })
    }

    fn fetch_extended(&self, face: CubeFace, i: i64, j: i64) -> Rgb {
        let n = self.size as i64;
        if (0..n).contains(&i) && (0..n).contains(&j) {
            return self.faces[face.index()][(j * n + i) as usize];
        }
        let nf = self.size as f32;
        let a = 2.0 * (i as f32 + 0.5) / nf - 1.0;
        let b = 2.0 * (j as f32 + 0.5) / nf - 1.0;
        let (f2, s2, t2) = cube_dir_to_face_uv(face_point(face, a, b));
        let i2 = ((s2 * nf).floor() as i64).clamp(0, n - 1);
        let j2 = ((t2 * nf).floor() as i64).clamp(0, n - 1);
        self.faces[f2.index()][(j2 * n + i2) as usize]
    }

    /// Resamples to a `width x height` equirect image with area filtering (see
    /// [`EquirectImage::to_cube`]).
    pub fn to_equirect(&self, width: usize, height: usize) -> EquirectImage {
        let (width, height) = (width.max(1), height.max(1));
        let ratio = (6 * self.size * self.size) as f64 / (width * height) as f64;
        let k = supersample_factor(ratio);
        let texels = (0..width * height)
            .into_par_iter()
            .map(|idx| {
                let (x, y) = (idx % width, idx / width);
                let mut acc = [0.0f64; 3];
                let mut wsum = 0.0;
                for j in 0..k {
                    for i in 0..k {
                        let u = (x as f64 + (i as f64 + 0.5) / k as f64) / width as f64;
                        let v = (y as f64 + (j as f64 + 0.5) / k as f64) / height as f64;
                        // Solid-angle density of an equirect sample is cos(latitude).
                        let w = (PI * (0.5 - v)).cos().max(0.0);
                        let d = equirect_uv_to_dir(u as f32, v as f32);
                        let c = self.sample_bilinear(d);
                        for ch in 0..3 {
                            acc[ch] += w * c[ch] as f64;
                        }
                        wsum += w;
                    }
                }
                if wsum > 0.0 {
                    acc.map(|a| (a / wsum) as f32)
                } else {
                    self.sample_bilinear(equirect_uv_to_dir(
                        (x as f32 + 0.5) / width as f32,
                        (y as f32 + 0.5) / height as f32,
                    ))
                }
            })
            .collect();
        EquirectImage {
            width,
            height,
            texels,
        }
    }
}

fn texel_dir_cube(face: CubeFace, size: usize, x: usize, y: usize) -> Vec3 {
    cube_face_uv_to_dir(
        face,
        (x as f32 + 0.5) / size as f32,
        (y as f32 + 0.5) / size as f32,
    )
}

fn check_dims(name: &str, width: usize, height: usize) -> Result<(), EnvError> {
    let reason = if width == 0 || height == 0 {
        "empty"
    } else if width > MAX_IMAGE_DIM || height > MAX_IMAGE_DIM {
        "larger than MAX_IMAGE_DIM"
    } else {
        return Ok(());
    };
    Err(EnvError::BadDimensions {
        name: name.to_string(),
        width,
        height,
        reason,
    })
}

// ---------------------------------------------------------------------------------------------
// Loading
// ---------------------------------------------------------------------------------------------

/// A decoded, sanitised environment and what the sanitiser changed.
#[derive(Clone, Debug)]
pub struct LoadedEnv {
    pub image: EquirectImage,
    pub report: SanitizeReport,
}

/// A decoded RGB float image of any size (before equirect / cube interpretation).
#[derive(Clone, Debug)]
pub struct RgbImage {
    pub width: usize,
    pub height: usize,
    pub texels: Vec<Rgb>,
    pub report: SanitizeReport,
}

const HDR_SIGNATURES: [&[u8]; 2] = [b"#?RADIANCE", b"#?RGBE"];
const EXR_MAGIC: [u8; 4] = [0x76, 0x2f, 0x31, 0x01];

/// Loads an equirect `.hdr` or `.exr` (detected from the file signature, not the extension),
/// replacing non-finite texels with black.
pub fn load_equirect(path: impl AsRef<Path>) -> Result<LoadedEnv, EnvError> {
    load_equirect_with(path, NonFinitePolicy::ReplaceWithZero)
}

/// [`load_equirect`] with an explicit NaN / Inf policy.
pub fn load_equirect_with(
    path: impl AsRef<Path>,
    policy: NonFinitePolicy,
) -> Result<LoadedEnv, EnvError> {
    let path = path.as_ref();
    let name = path.display().to_string();
    let bytes = std::fs::read(path).map_err(|source| EnvError::Io {
        name: name.clone(),
        source,
    })?;
    decode_equirect(&bytes, &name, policy)
}

/// Decodes an equirect image from memory; `name` labels errors. Requires width = 2 * height.
pub fn decode_equirect(
    bytes: &[u8],
    name: &str,
    policy: NonFinitePolicy,
) -> Result<LoadedEnv, EnvError> {
    let img = decode_rgb(bytes, name, policy)?;
    if img.width != 2 * img.height {
        return Err(EnvError::BadDimensions {
            name: name.to_string(),
            width: img.width,
            height: img.height,
            reason: "an equirect panorama must be twice as wide as high",
        });
    }
    Ok(LoadedEnv {
        image: EquirectImage {
            width: img.width,
            height: img.height,
            texels: img.texels,
        },
        report: img.report,
    })
}

/// Loads six square faces (+X, -X, +Y, -Y, +Z, -Z order, each `.hdr` or `.exr`) into a cube.
pub fn load_cube_faces<P: AsRef<Path>>(
    paths: &[P; 6],
    policy: NonFinitePolicy,
) -> Result<(CubeImage, SanitizeReport), EnvError> {
    let mut faces: Vec<Vec<Rgb>> = Vec::with_capacity(6);
    let mut report = SanitizeReport::default();
    let mut size = 0;
    for (i, p) in paths.iter().enumerate() {
        let p = p.as_ref();
        let name = p.display().to_string();
        let bytes = std::fs::read(p).map_err(|source| EnvError::Io {
            name: name.clone(),
            source,
        })?;
        let img = decode_rgb(&bytes, &name, policy)?;
        if i == 0 {
            size = img.width;
        }
        if img.width != img.height || img.width != size {
            return Err(EnvError::CubeFaceMismatch {
                face: CubeFace::ALL[i].name(),
                width: img.width,
                height: img.height,
                size,
            });
        }
        report.add(img.report);
        faces.push(img.texels);
    }
    let faces: [Vec<Rgb>; 6] =
        faces
            .try_into()
            .map_err(|v: Vec<Vec<Rgb>>| EnvError::TexelCount {
                what: "cube faces",
                expected: 6,
                got: v.len(),
            })?;
    Ok((CubeImage::new(size, faces)?, report))
}

/// Decodes a `.hdr` or `.exr` image of any size from memory and sanitises it.
pub fn decode_rgb(bytes: &[u8], name: &str, policy: NonFinitePolicy) -> Result<RgbImage, EnvError> {
    let (width, height, mut texels) = if HDR_SIGNATURES.iter().any(|s| bytes.starts_with(s)) {
        guarded(name, "Radiance HDR", || decode_hdr(bytes, name))?
    } else if bytes.starts_with(&EXR_MAGIC) {
        guarded(name, "OpenEXR", || decode_exr(bytes, name))?
    } else {
        return Err(EnvError::UnknownFormat {
            name: name.to_string(),
        });
    };
    let report = sanitize(&mut texels);
    if policy == NonFinitePolicy::Reject && report.non_finite > 0 {
        return Err(EnvError::NonFinite {
            name: name.to_string(),
            count: report.non_finite,
        });
    }
    Ok(RgbImage {
        width,
        height,
        texels,
        report,
    })
}

type Decoded = (usize, usize, Vec<Rgb>);

/// Third-party decoders are fed untrusted bytes; if one of them panics on input it did not
/// anticipate, report that as a decode error instead of taking the caller down.
fn guarded(
    name: &str,
    format: &'static str,
    f: impl FnOnce() -> Result<Decoded, EnvError>,
) -> Result<Decoded, EnvError> {
    match catch_unwind(AssertUnwindSafe(f)) {
        Ok(r) => r,
        Err(_) => Err(EnvError::Decode {
            name: name.to_string(),
            format,
            message: "the decoder rejected the data (internal panic caught)".to_string(),
        }),
    }
}

fn decode_hdr(bytes: &[u8], name: &str) -> Result<Decoded, EnvError> {
    use image::ImageDecoder;
    let err = |e: image::ImageError| EnvError::Decode {
        name: name.to_string(),
        format: "Radiance HDR",
        message: e.to_string(),
    };
    let decoder = image::codecs::hdr::HdrDecoder::new(Cursor::new(bytes)).map_err(err)?;
    let (w, h) = decoder.dimensions();
    let (w, h) = (w as usize, h as usize);
    check_dims(name, w, h)?;
    // Even fully run-length encoded, a scanline costs a 4-byte header plus 2 bytes per run of at
    // most 127 texels in each of the 4 RGBE channels. Far fewer bytes than that means the file
    // is truncated or the header lies: fail before allocating w * h texels.
    let min_bytes = h as u64 * (4 + 8 * (w as u64).div_ceil(127));
    if (bytes.len() as u64) < min_bytes {
        return Err(EnvError::Decode {
            name: name.to_string(),
            format: "Radiance HDR",
            message: format!("{} bytes cannot hold {w}x{h} texels", bytes.len()),
        });
    }
    // Decoded scanline by scanline straight into the texels (native-endian RGB f32, the
    // decoder's colour type): one full-size copy, not an image buffer plus a copy of it.
    if decoder.color_type() != image::ColorType::Rgb32F {
        return Err(EnvError::Decode {
            name: name.to_string(),
            format: "Radiance HDR",
            message: format!("unexpected decoded colour type {:?}", decoder.color_type()),
        });
    }
    let mut texels: Vec<Rgb> = vec![[0.0; 3]; w * h];
    decoder
        .read_image(bytemuck::cast_slice_mut(&mut texels))
        .map_err(err)?;
    Ok((w, h, texels))
}

fn decode_exr(bytes: &[u8], name: &str) -> Result<Decoded, EnvError> {
    use exr::prelude::*;
    let err = |e: exr::error::Error| EnvError::Decode {
        name: name.to_string(),
        format: "OpenEXR",
        message: e.to_string(),
    };
    // Check the header's data window before the decoder allocates pixel storage for it.
    let meta = exr::meta::MetaData::read_from_buffered(Cursor::new(bytes), false).map_err(err)?;
    for header in &meta.headers {
        let size = header.layer_size;
        check_dims(name, size.width(), size.height())?;
    }
    let image = read()
        .no_deep_data()
        .largest_resolution_level()
        .rgba_channels(
            |resolution, _channels| {
                (
                    resolution.width(),
                    vec![[0.0f32; 3]; resolution.width() * resolution.height()],
                )
            },
            |pixels: &mut (usize, Vec<Rgb>), pos, (r, g, b, _a): (f32, f32, f32, f32)| {
                let w = pixels.0;
                pixels.1[pos.y() * w + pos.x()] = [r, g, b];
            },
        )
        .first_valid_layer()
        .all_attributes()
        .from_buffered(Cursor::new(bytes))
        .map_err(err)?;
    let size = image.layer_data.size;
    let (w, h) = (size.width(), size.height());
    let texels = image.layer_data.channel_data.pixels.1;
    Ok((w, h, texels))
}

// ---------------------------------------------------------------------------------------------
// Writing
// ---------------------------------------------------------------------------------------------

/// A value for an error message: `inf` from an f32 sum means it overflowed.
fn magnitude(value: f32) -> String {
    if value.is_nan() {
        "not a number (NaN)".into()
    } else if value.is_infinite() {
        format!("beyond f32's range (above {:e})", f32::MAX)
    } else {
        format!("{value:e}")
    }
}

/// The largest value a Radiance `.hdr` texel holds: RGBE's exponent byte stores `e + 128` for
/// a largest channel in `[2^(e-1), 2^e)`, so anything from 2^127 on has no encoding.
pub const RGBE_MAX: f32 = 1.701_411_8e38;

/// The first texel of `texels` (row-major, `width` wide) that `format` cannot hold: a non-finite
/// channel, or (`.hdr`) one at or above [`RGBE_MAX`] once rounded to RGBE.
fn unrepresentable(texels: &[Rgb], width: usize, hdr: bool) -> Option<(usize, usize, f32)> {
    let bad = |t: &Rgb| -> Option<f32> {
        if let Some(c) = t.iter().copied().find(|c| !c.is_finite()) {
            return Some(c);
        }
        let rounded = nearest_rgbe(t.map(|c| c.max(0.0)));
        (hdr && rounded.iter().any(|c| *c >= RGBE_MAX))
            .then(|| t.iter().copied().fold(0.0, f32::max))
    };
    let width = width.max(1);
    texels
        .iter()
        .enumerate()
        .find_map(|(i, t)| bad(t).map(|v| (i % width, i / width, v)))
}

/// Whether [`write_rgb_image`] can store `texels` (`width` wide) in `path`'s format: no
/// non-finite value, and for `.hdr` none at or above [`RGBE_MAX`].
pub fn check_writable(path: &Path, width: usize, texels: &[Rgb]) -> Result<(), EnvError> {
    let hdr = path
        .extension()
        .and_then(|e| e.to_str())
        .is_some_and(|e| e.eq_ignore_ascii_case("hdr"));
    match unrepresentable(texels, width, hdr) {
        None => Ok(()),
        Some((x, y, value)) => Err(EnvError::Unrepresentable {
            name: path.display().to_string(),
            x,
            y,
            value,
            format: if hdr { "Radiance RGBE (.hdr)" } else { "f32" },
            max: if hdr { RGBE_MAX } else { f32::MAX },
        }),
    }
}

/// Writes an RGB float image as `.hdr` (Radiance RGBE) or `.exr` (ZIP, f32), chosen by the
/// file extension. Negative channels are written as 0; a non-finite value, or one at or above
/// [`RGBE_MAX`] for `.hdr`, is [`EnvError::Unrepresentable`] and nothing is written.
pub fn write_rgb_image(
    path: impl AsRef<Path>,
    width: usize,
    height: usize,
    texels: &[Rgb],
) -> Result<(), EnvError> {
    let path = path.as_ref();
    let name = path.display().to_string();
    if texels.len() != width * height {
        return Err(EnvError::TexelCount {
            what: "image to write",
            expected: width * height,
            got: texels.len(),
        });
    }
    check_writable(path, width, texels)?;
    let clean = |c: f32| c.max(0.0);
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .map(|e| e.to_ascii_lowercase());
    match ext.as_deref() {
        Some("hdr") => {
            let file = std::fs::File::create(path).map_err(|source| EnvError::Io {
                name: name.clone(),
                source,
            })?;
            let pixels: Vec<image::Rgb<f32>> = texels
                .iter()
                .map(|t| image::Rgb(nearest_rgbe([clean(t[0]), clean(t[1]), clean(t[2])])))
                .collect();
            image::codecs::hdr::HdrEncoder::new(std::io::BufWriter::new(file))
                .encode(&pixels, width, height)
                .map_err(|e| EnvError::Encode {
                    name,
                    message: e.to_string(),
                })
        }
        Some("exr") => exr::prelude::write_rgb_file(path, width, height, |x, y| {
            let t = texels[y * width + x];
            (clean(t[0]), clean(t[1]), clean(t[2]))
        })
        .map_err(|e| EnvError::Encode {
            name,
            message: e.to_string(),
        }),
        _ => Err(EnvError::Encode {
            name,
            message: "unknown extension (use .hdr or .exr)".to_string(),
        }),
    }
}

/// The RGBE-representable color nearest to `c` (finite, non-negative): the shared exponent of
/// the largest channel, every mantissa rounded to the nearest of its 256 steps. `image`'s
/// encoder truncates the mantissas (0.5 step low on average, -0.46% on a courtyard irradiance
/// cube); it stores these values exactly (`v / 2^e * 256` is an integer), so rounding here
/// makes the written file round to nearest. Colors whose largest channel is below f32's
/// smallest normal (2^-126) become 0.
pub fn nearest_rgbe(c: Rgb) -> Rgb {
    let max = f64::from(c[0].max(c[1]).max(c[2]));
    if max.is_nan() || max < f64::from(f32::MIN_POSITIVE) {
        return [0.0; 3];
    }
    // The encoder's exponent: max in [2^(e-1), 2^e), mantissas v * 2^(8-e) in [0, 256).
    let mut e = max.log2().floor() as i32 + 1;
    if (max * 2f64.powi(8 - e)).round() >= 256.0 {
        // Rounding the largest mantissa up to 256 carries into the exponent.
        e += 1;
    }
    let step = 2f64.powi(e - 8);
    c.map(|v| ((f64::from(v) / step).round() * step) as f32)
}

/// [`check_writable`] for every face [`write_cube_faces`] would write, so that a bake can
/// refuse before it writes anything.
pub fn check_cube_faces(
    cube: &CubeImage,
    dir: impl AsRef<Path>,
    stem: &str,
    ext: &str,
) -> Result<(), EnvError> {
    for face in CubeFace::ALL {
        let path = dir.as_ref().join(format!("{stem}_{}.{ext}", face.suffix()));
        check_writable(&path, cube.size(), cube.face(face))?;
    }
    Ok(())
}

/// Writes the six faces of `cube` as `{stem}_{px,nx,py,ny,pz,nz}.{ext}` in `dir`; returns the
/// file names in face order.
pub fn write_cube_faces(
    cube: &CubeImage,
    dir: impl AsRef<Path>,
    stem: &str,
    ext: &str,
) -> Result<Vec<String>, EnvError> {
    let mut names = Vec::with_capacity(6);
    for face in CubeFace::ALL {
        let file = format!("{stem}_{}.{ext}", face.suffix());
        write_rgb_image(
            dir.as_ref().join(&file),
            cube.size(),
            cube.size(),
            cube.face(face),
        )?;
        names.push(file);
    }
    Ok(names)
}

/// Bilinear filtering at texel coordinates (x, y) (texel centres at integers): the four
/// neighbours come from `fetch`, which owns the wrapping rule of the image it reads.
fn bilinear(x: f32, y: f32, fetch: impl Fn(i64, i64) -> Rgb) -> Rgb {
    let (x0, y0) = (x.floor(), y.floor());
    let (fx, fy) = (x - x0, y - y0);
    let (x0, y0) = (x0 as i64, y0 as i64);
    let mut out = [0.0f32; 3];
    for (dx, dy, w) in [
        (0, 0, (1.0 - fx) * (1.0 - fy)),
        (1, 0, fx * (1.0 - fy)),
        (0, 1, (1.0 - fx) * fy),
        (1, 1, fx * fy),
    ] {
        let t = fetch(x0 + dx, y0 + dy);
        for c in 0..3 {
            out[c] += w * t[c];
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    pub(crate) fn asset(name: &str) -> std::path::PathBuf {
        std::path::PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/../../assets/hdri"))
            .join(name)
    }

    #[test]
    fn equirect_convention_matches_spec_axes() {
        let close = |a: Vec3, b: Vec3| (a - b).length() < 1e-6;
        assert!(close(equirect_uv_to_dir(0.5, 0.5), Vec3::X));
        assert!(close(equirect_uv_to_dir(0.75, 0.5), Vec3::Z));
        assert!(close(equirect_uv_to_dir(0.25, 0.5), -Vec3::Z));
        assert!(close(equirect_uv_to_dir(0.0, 0.5), -Vec3::X));
        assert!(close(equirect_uv_to_dir(0.3, 0.0), Vec3::Y));
        assert!(close(equirect_uv_to_dir(0.3, 1.0), -Vec3::Y));
        for (u, v) in [(0.1, 0.2), (0.6, 0.7), (0.9, 0.45), (0.5, 0.01)] {
            let uv = dir_to_equirect_uv(equirect_uv_to_dir(u, v));
            assert!(
                (uv.x - u).abs() < 1e-5 && (uv.y - v).abs() < 1e-5,
                "{u} {v} -> {uv}"
            );
        }
        // Poles: atan2(0, 0) must not produce NaN.
        let uv = dir_to_equirect_uv(Vec3::Y);
        assert!(uv.is_finite() && uv.y.abs() < 1e-6);
    }

    #[test]
    fn cube_convention_matches_spec_example_and_round_trips() {
        let (face, s, t) = cube_dir_to_face_uv(Vec3::new(-0.78, 0.3, -0.5));
        assert_eq!(face, CubeFace::NegX);
        assert!(
            (s - 0.1795).abs() < 1e-3 && (t - 0.3077).abs() < 1e-3,
            "{s} {t}"
        );
        for face in CubeFace::ALL {
            for (s, t) in [(0.5, 0.5), (0.1, 0.9), (0.97, 0.03), (0.3, 0.6)] {
                let d = cube_face_uv_to_dir(face, s, t);
                let (f2, s2, t2) = cube_dir_to_face_uv(d);
                assert_eq!(f2, face);
                assert!((s2 - s).abs() < 1e-5 && (t2 - t).abs() < 1e-5);
            }
        }
        // Face centres look along their axes.
        let axes = [Vec3::X, -Vec3::X, Vec3::Y, -Vec3::Y, Vec3::Z, -Vec3::Z];
        for (face, axis) in CubeFace::ALL.iter().zip(axes) {
            assert!((cube_face_uv_to_dir(*face, 0.5, 0.5) - axis).length() < 1e-6);
        }
        // Ties go to X, then Y.
        assert_eq!(
            cube_dir_to_face_uv(Vec3::new(1.0, 1.0, 1.0)).0,
            CubeFace::PosX
        );
        assert_eq!(
            cube_dir_to_face_uv(Vec3::new(0.0, -1.0, 1.0)).0,
            CubeFace::NegY
        );
        assert_eq!(cube_dir_to_face_uv(Vec3::ZERO).0, CubeFace::PosX);
    }

    #[test]
    fn solid_angles_sum_to_four_pi() {
        let four_pi = 4.0 * PI;
        for (w, h) in [(1024, 512), (256, 128), (7, 3), (2, 1)] {
            let sum: f64 = (0..h)
                .map(|y| w as f64 * equirect_texel_solid_angle(w, h, y))
                .sum();
            assert!(((sum - four_pi) / four_pi).abs() < 1e-9, "{w}x{h}: {sum}");
        }
        for n in [1, 2, 3, 16, 128] {
            let mut sum = 0.0;
            for y in 0..n {
                for x in 0..n {
                    sum += 6.0 * cube_texel_solid_angle(n, x, y);
                }
            }
            assert!(((sum - four_pi) / four_pi).abs() < 1e-9, "cube {n}: {sum}");
        }
        // The exact texel solid angle tends to the (1 + u^2 + v^2)^(-3/2) density for small texels.
        let n = 512;
        let (x, y) = (400, 77);
        let a = 2.0 * (x as f64 + 0.5) / n as f64 - 1.0;
        let b = 2.0 * (y as f64 + 0.5) / n as f64 - 1.0;
        let approx = (2.0 / n as f64).powi(2) * (1.0 + a * a + b * b).powf(-1.5);
        let exact = cube_texel_solid_angle(n, x, y);
        assert!(((exact - approx) / exact).abs() < 1e-4);
    }

    #[test]
    fn cube_bilinear_is_continuous_across_face_edges() {
        // A smooth function of direction, sampled into a small cube: lookups just either side
        // of every edge must agree (a per-face clamp would show a step of about one texel).
        let f = |d: Vec3| [d.x * 0.5 + 0.5, d.y * 0.5 + 0.5, d.z * 0.5 + 0.5];
        let cube = CubeImage::from_fn(8, f);
        let eps = 1e-4;
        let mut worst = 0.0f32;
        for face in CubeFace::ALL {
            for k in 0..32 {
                let along = (k as f32 + 0.5) / 32.0;
                for (s, t) in [(0.0, along), (1.0, along), (along, 0.0), (along, 1.0)] {
                    let p = face_point(face, 2.0 * s - 1.0, 2.0 * t - 1.0);
                    let inward = face_point(face, 0.0, 0.0);
                    let d_in = (p - eps * (p - inward)).normalize();
                    let d_out = (p + eps * (p - inward)).normalize();
                    let a = cube.sample_bilinear(d_in);
                    let b = cube.sample_bilinear(d_out);
                    for c in 0..3 {
                        worst = worst.max((a[c] - b[c]).abs());
                    }
                }
            }
        }
        // One texel of this function is about 0.125 / 2; allow a small fraction of that
        // (corner taps are approximated by the nearest neighbour on the other face).
        assert!(worst < 0.02, "edge discontinuity {worst}");
    }

    #[test]
    fn equirect_to_cube_to_equirect_preserves_a_smooth_field_and_the_integral() {
        let f = |d: Vec3| [1.0 + d.x, 1.0 + 0.5 * d.y * d.y, 2.0 + d.z * d.x];
        let eq = EquirectImage::from_fn(128, 64, f);
        let cube = eq.to_cube(24);
        let back = cube.to_equirect(128, 64);
        let mut worst = 0.0f32;
        for (a, b) in eq.texels().iter().zip(back.texels()) {
            for c in 0..3 {
                worst = worst.max((a[c] - b[c]).abs());
            }
        }
        assert!(worst < 0.03, "round trip error {worst}");
        // The integral over the sphere (what the SH DC term sees) must survive the resampling.
        let int_eq: f64 = (0..64)
            .map(|y| {
                (0..128).map(|x| eq.texel(x, y)[0] as f64).sum::<f64>() * eq.texel_solid_angle(y)
            })
            .sum();
        let mut int_cube = 0.0;
        for face in CubeFace::ALL {
            for y in 0..24 {
                for x in 0..24 {
                    int_cube += cube.texel(face, x, y)[0] as f64 * cube.texel_solid_angle(x, y);
                }
            }
        }
        assert!(
            ((int_cube - int_eq) / int_eq).abs() < 1e-3,
            "{int_cube} vs {int_eq}"
        );
    }

    #[test]
    fn hdr_output_rounds_mantissas_to_nearest() {
        // Values spread over mantissas and exponents (a deterministic hash, 3 decades).
        let value = |i: usize| {
            let h = (i as u32).wrapping_mul(0x9E37_79B9) ^ 0x85EB_CA6B;
            let h = h.wrapping_mul(0x2C1B_3C6D) >> 8;
            10f32.powf(h as f32 / (1u32 << 24) as f32 * 3.0 - 1.0)
        };
        let (w, h) = (64, 32);
        let texels: Vec<Rgb> = (0..w * h)
            .map(|i| [value(3 * i), value(3 * i + 1), value(3 * i + 2)])
            .collect();
        let dir = std::env::temp_dir().join(format!("shadeloom-rgbe-{}", std::process::id()));
        std::fs::create_dir_all(&dir).expect("tmp");
        let path = dir.join("round.hdr");
        write_rgb_image(&path, w, h, &texels).expect("write");
        let back = load_equirect(&path).expect("read").image;
        std::fs::remove_dir_all(&dir).ok();
        // Error in units of the written texel's mantissa step 2^(e - 8) (a carry into the
        // exponent doubles it).
        let (mut sum, mut worst, mut count) = (0.0f64, 0.0f64, 0usize);
        for (t, b) in texels.iter().zip(back.texels()) {
            let max = b[0].max(b[1]).max(b[2]);
            let step = 2f64.powi(max.log2().floor() as i32 + 1 - 8);
            for c in 0..3 {
                let d = (f64::from(b[c]) - f64::from(t[c])) / step;
                sum += d;
                worst = worst.max(d.abs());
                count += 1;
            }
            assert_eq!(nearest_rgbe(*b), *b, "decoded values are representable");
        }
        let mean = sum / count as f64;
        println!("RGBE round trip: mean {mean:+.4} steps, max |err| {worst:.4} steps");
        // Truncation gives a mean of -0.5 step and errors up to 1 step.
        assert!(mean.abs() < 0.02, "{mean}");
        assert!(worst <= 0.5 + 1e-6, "{worst}");
        // The carry: just below a power of two rounds up to it.
        assert_eq!(nearest_rgbe([255.9 / 256.0, 0.0, 0.0]), [1.0, 0.0, 0.0]);
        assert_eq!(nearest_rgbe([1e-40, 0.0, 0.0]), [0.0; 3]);
        assert_eq!(nearest_rgbe([0.75, 0.5, 0.0]), [0.75, 0.5, 0.0]);
    }

    #[test]
    fn downsample_preserves_the_integral() {
        let eq = EquirectImage::from_fn(64, 32, |d| [d.y.max(0.0) * 3.0, 1.0, d.x.abs()]);
        let half = eq.downsample2().expect("even size");
        let integral = |img: &EquirectImage| -> f64 {
            (0..img.height())
                .map(|y| {
                    (0..img.width())
                        .map(|x| img.texel(x, y)[0] as f64)
                        .sum::<f64>()
                        * img.texel_solid_angle(y)
                })
                .sum()
        };
        let (a, b) = (integral(&eq), integral(&half));
        assert!(((a - b) / a).abs() < 1e-6, "{a} vs {b}");
        assert!(
            EquirectImage::from_fn(3, 2, |_| [0.0; 3])
                .downsample2()
                .is_none()
        );
    }

    #[test]
    fn loads_bundled_hdr_and_exr() {
        let hdr = load_equirect(asset("studio_256x128.hdr")).expect("hdr loads");
        assert_eq!((hdr.image.width(), hdr.image.height()), (256, 128));
        assert!(hdr.report.is_clean());
        let exr = load_equirect(asset("studio.exr")).expect("exr loads");
        assert_eq!((exr.image.width(), exr.image.height()), (1024, 512));
        let full = load_equirect(asset("studio.hdr")).expect("full hdr loads");
        // Same picture in two encodings: RGBE keeps ~0.4% relative precision, half ~0.05%.
        let mean = |img: &EquirectImage| {
            img.texels().iter().map(|t| t[1] as f64).sum::<f64>() / img.texels().len() as f64
        };
        let (a, b) = (mean(&exr.image), mean(&full.image));
        assert!(((a - b) / a).abs() < 5e-3, "{a} vs {b}");
    }

    #[test]
    fn corrupt_and_truncated_files_are_errors_not_panics() {
        let bytes = std::fs::read(asset("courtyard_256x128.hdr")).expect("asset");
        for len in [0, 5, 11, 40, 80, bytes.len() / 3, bytes.len() - 1] {
            let r = decode_equirect(&bytes[..len], "trunc.hdr", NonFinitePolicy::default());
            assert!(r.is_err(), "truncated to {len} bytes must fail");
        }
        let exr = std::fs::read(asset("studio.exr")).expect("asset");
        for len in [4, 16, 200, 1000, exr.len() / 2, exr.len() - 10] {
            let r = decode_equirect(&exr[..len], "trunc.exr", NonFinitePolicy::default());
            assert!(r.is_err(), "truncated exr to {len} bytes must fail");
        }
        // Flipped bytes in the header and the pixel data: any outcome but a panic is fine, and
        // a successful decode must still be sanitised (finite, non-negative).
        let mut rng = crate::precompute::sampling::SplitMix64::new(7);
        for _ in 0..24 {
            let mut b = exr.clone();
            for _ in 0..8 {
                let i = (rng.next_u64() % b.len() as u64) as usize;
                b[i] ^= (rng.next_u64() & 0xff) as u8 | 1;
            }
            if let Ok(env) = decode_equirect(&b, "flipped.exr", NonFinitePolicy::default()) {
                assert!(
                    env.image
                        .texels()
                        .iter()
                        .flatten()
                        .all(|c| c.is_finite() && *c >= 0.0)
                );
            }
        }
        let garbage = decode_equirect(b"P6 not an hdr", "x.ppm", NonFinitePolicy::default());
        assert!(matches!(garbage, Err(EnvError::UnknownFormat { .. })));
        let missing = load_equirect(asset("does_not_exist.hdr"));
        assert!(matches!(missing, Err(EnvError::Io { .. })));
    }

    #[test]
    fn nan_and_inf_texels_are_counted_and_policy_applies() {
        let dir = std::env::temp_dir().join(format!("shadeloom-env-nan-{}", std::process::id()));
        std::fs::create_dir_all(&dir).expect("tmp dir");
        let path = dir.join("nan.exr");
        // RGBE cannot store NaN, so write an EXR with a few bad texels.
        let (w, h) = (16usize, 8usize);
        exr::prelude::write_rgb_file(&path, w, h, |x, y| match (x, y) {
            (1, 1) => (f32::NAN, 1.0, 1.0),
            (2, 3) => (1.0, f32::INFINITY, 1.0),
            (5, 5) => (1.0, 1.0, f32::NEG_INFINITY),
            (6, 6) => (-2.0, 1.0, 1.0),
            _ => (1.0, 1.0, 1.0),
        })
        .expect("write exr");
        let env = load_equirect(&path).expect("loads with replacement");
        assert_eq!(env.report.non_finite, 3);
        assert_eq!(env.report.negative, 1);
        assert_eq!(env.image.texel(1, 1), [0.0; 3]);
        assert_eq!(env.image.texel(6, 6), [0.0, 1.0, 1.0]);
        let rejected = load_equirect_with(&path, NonFinitePolicy::Reject);
        assert!(matches!(
            rejected,
            Err(EnvError::NonFinite { count: 3, .. })
        ));
        std::fs::remove_dir_all(&dir).ok();
    }

    #[test]
    fn cube_faces_load_and_write_round_trip() {
        let dir = std::env::temp_dir().join(format!("shadeloom-env-cube-{}", std::process::id()));
        std::fs::create_dir_all(&dir).expect("tmp dir");
        let cube = CubeImage::from_fn(8, |d| [d.x.max(0.0) + 0.1, d.y.max(0.0) + 0.1, 0.5]);
        let names = write_cube_faces(&cube, &dir, "env", "exr").expect("write");
        let paths: [std::path::PathBuf; 6] = std::array::from_fn(|i| dir.join(&names[i]));
        let (back, report) = load_cube_faces(&paths, NonFinitePolicy::Reject).expect("load");
        assert!(report.is_clean());
        assert_eq!(back.size(), 8);
        for face in CubeFace::ALL {
            for (a, b) in cube.face(face).iter().zip(back.face(face)) {
                for c in 0..3 {
                    assert!((a[c] - b[c]).abs() < 1e-6);
                }
            }
        }
        // A non-square face is a typed error.
        write_rgb_image(dir.join("bad.exr"), 8, 4, &vec![[1.0; 3]; 32]).expect("write");
        let mut bad = paths.clone();
        bad[3] = dir.join("bad.exr");
        assert!(matches!(
            load_cube_faces(&bad, NonFinitePolicy::default()),
            Err(EnvError::CubeFaceMismatch { face: "-Y", .. })
        ));
        // .hdr writing works too (RGBE: ~1% precision).
        write_rgb_image(dir.join("a.hdr"), 8, 8, cube.face(CubeFace::PosX)).expect("hdr");
        std::fs::remove_dir_all(&dir).ok();
    }
}
