//! Equirect and cube radiance images: texel access, directions and solid angles, bilinear
//! lookups, area-filtered resampling between the two and box downsampling.

use super::direction::{
    CubeFace, cube_dir_to_face_uv, cube_face_uv_to_dir, cube_texel_solid_angle, dir_to_equirect_uv,
    equirect_texel_solid_angle, equirect_uv_to_dir, face_point,
};
use super::{EnvError, Rgb, check_dims};
use glam::Vec3;
use rayon::prelude::*;
use std::f64::consts::PI;

/// A latitude-longitude environment, row-major, row 0 at the top (+Y).
#[derive(Clone, Debug, PartialEq)]
pub struct EquirectImage {
    pub(super) width: usize,
    pub(super) height: usize,
    pub(super) texels: Vec<Rgb>,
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
    /// Where a cube texel would cover more than 4 x 4 source texels, the source is first
    /// halved ([`Self::downsample2`], solid-angle weighted: its integral is kept) until it
    /// covers at most that: the same area filter in at most 4 x 4 lookups (a 32-texel cube of a
    /// 1024 x 512 source took 8 x 8, most of an irradiance bake's time).
    pub fn to_cube(&self, size: usize) -> CubeImage {
        let size = size.max(1);
        let ratio = |img: &Self| (img.width * img.height) as f64 / (6 * size * size) as f64;
        let mut halved: Option<Self> = None;
        while let Some(next) = {
            let current = halved.as_ref().unwrap_or(self);
            if ratio(current) > 16.0 {
                current.downsample2()
            } else {
                None
            }
        } {
            halved = Some(next);
        }
        let source = halved.as_ref().unwrap_or(self);
        let k = supersample_factor(ratio(source));
        CubeImage::from_texel_fn(size, |face, x, y| {
            area_filtered(face, size, x, y, k, |d| source.sample_bilinear(d))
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
            // (1 + a^2 + b^2)^(-3/2), without `powf` (a library call per tap, 13% of the
            // Phong bake's time): the same f64 to an ulp.
            let l2 = p.length_squared() as f64;
            let w = 1.0 / (l2 * l2.sqrt());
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
    pub(super) size: usize,
    pub(super) faces: [Vec<Rgb>; 6],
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
