//! Spherical-harmonic projection of environments (orders 1..=3), irradiance evaluation and
//! windowing (de-ringing).
//!
//! # Convention (read this if you write a consumer, e.g. the GPU `sh-eval` node)
//!
//! * Basis: the **real orthonormal** spherical harmonics **without the Condon-Shortley phase**,
//!   with the constants of Ramamoorthi & Hanrahan 2001, defined in the paper's z-up frame:
//!   `Y00 = 0.282095`, `Y1-1 = 0.488603 y`, `Y10 = 0.488603 z`, `Y11 = 0.488603 x`,
//!   `Y2-2 = 1.092548 xy`, `Y2-1 = 1.092548 yz`, `Y20 = 0.315392 (3z^2 - 1)`,
//!   `Y21 = 1.092548 xz`, `Y22 = 0.546274 (x^2 - y^2)`; band 3 likewise (see [`sh_basis`]).
//! * Frame: the library's world is right-handed **Y up**. A world direction `(X, Y, Z)` enters
//!   the paper's formulas as **`(x, y, z)_paper = (X, Z, Y)`**: world up (+Y) is the paper's +z,
//!   world +X is the paper's +x, world +Z is the paper's +y. (This swap is a reflection; that is
//!   harmless because projection and evaluation use the same map.) Written in world
//!   coordinates: `Y1-1 ~ Z`, `Y10 ~ Y`, `Y11 ~ X`, `Y2-2 ~ XZ`, `Y2-1 ~ ZY`, `Y20 ~ 3Y^2 - 1`,
//!   `Y21 ~ XY`, `Y22 ~ X^2 - Z^2`. With this map the paper's azimuth `atan2(y, x)` equals the
//!   equirect longitude `atan2(Z, X)` of [`super::env`], and its polar angle is measured from
//!   world +Y.
//! * Order and layout: "order" is the highest band `l` (order 2 = 9 coefficients). Coefficient
//!   `l*l + l + m`: `L00, L1-1, L10, L11, L2-2, L2-1, L20, L21, L22`, then `L3-3 .. L33`.
//! * Coefficients are of **radiance**: `L(w) ~ sum L_lm Y_lm(w)`, `L_lm = integral L Y_lm dw`,
//!   RGB. Irradiance is `E(n) = sum_l A_l sum_m L_lm Y_lm(n)` with `A0 = pi`, `A1 = 2 pi / 3`,
//!   `A2 = pi / 4`, `A3 = 0`; [`irradiance_from_sh9`] is the paper's c1..c5 form of the same.
//! * Windowing multiplies band `l` of the radiance coefficients by `w_l` (see [`Window`]).

use std::f64::consts::PI;

use glam::{DVec3, Vec3};
use rayon::prelude::*;

use super::sampling::{fibonacci_sphere, orthonormal_basis};
use shadeloom_assets::env::{CubeFace, CubeImage, EquirectImage, Rgb, cube_texel_solid_angle};

/// The convention in one line, as written into `bake-sh` output.
pub const SH_CONVENTION: &str = "real orthonormal SH without Condon-Shortley phase \
(Ramamoorthi-Hanrahan 2001 constants), radiance coefficients, order l*l+l+m \
(L00, L1-1, L10, L11, L2-2, L2-1, L20, L21, L22, ...); world is right-handed Y-up and a world \
direction (X,Y,Z) is the paper's z-up (x,y,z) = (X,Z,Y), so world +Y = paper +z; equirect input: \
u = 0.5 + atan2(Z,X)/(2 pi), v = 0.5 - asin(Y)/pi, v = 0 is the top row (+Y), u = 0.5 is +X, \
u = 0.75 is +Z";

/// Highest supported band.
pub const MAX_SH_ORDER: usize = 3;

/// Paper constants for [`irradiance_from_sh9`].
pub const C1: f32 = 0.429043;
pub const C2: f32 = 0.511664;
pub const C3: f32 = 0.743125;
pub const C4: f32 = 0.886227;
pub const C5: f32 = 0.247708;

/// Errors of the SH routines (all about invalid arguments).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ShError {
    #[error("SH order {0} is not supported (orders 0..={MAX_SH_ORDER})")]
    UnsupportedOrder(usize),
    #[error("order {order} needs {expected} coefficients, got {got}")]
    CoefficientCount {
        order: usize,
        expected: usize,
        got: usize,
    },
    #[error("window width must be a positive finite number, got {0}")]
    BadWindowWidth(f64),
}

/// Number of coefficients of an order (`(order + 1)^2`).
pub const fn sh_count(order: usize) -> usize {
    (order + 1) * (order + 1)
}

const K00: f64 = 0.282_094_791_773_878_14; // sqrt(1 / (4 pi))
const K1: f64 = 0.488_602_511_902_919_9; // sqrt(3 / (4 pi))
const K2: f64 = 1.092_548_430_592_079_2; // sqrt(15 / (4 pi))
const K20: f64 = 0.315_391_565_252_520_05; // sqrt(5 / (16 pi))
const K22: f64 = 0.546_274_215_296_039_6; // sqrt(15 / (16 pi))
const K33: f64 = 0.590_043_589_926_643_5; // sqrt(35 / (32 pi))
const K32: f64 = 2.890_611_442_640_554; // sqrt(105 / (4 pi))
const K31: f64 = 0.457_045_799_464_465_8; // sqrt(21 / (32 pi))
const K30: f64 = 0.373_176_332_590_115_4; // sqrt(7 / (16 pi))
const K32B: f64 = 1.445_305_721_320_277; // sqrt(105 / (16 pi))

/// Basis in the paper's frame (x, y, z); entries past `sh_count(order)` are 0.
fn basis_paper(order: usize, x: f64, y: f64, z: f64) -> [f64; 16] {
    let mut b = [0.0; 16];
    b[0] = K00;
    if order >= 1 {
        b[1] = K1 * y;
        b[2] = K1 * z;
        b[3] = K1 * x;
    }
    if order >= 2 {
        b[4] = K2 * x * y;
        b[5] = K2 * y * z;
        b[6] = K20 * (3.0 * z * z - 1.0);
        b[7] = K2 * x * z;
        b[8] = K22 * (x * x - y * y);
    }
    if order >= 3 {
        let z2 = z * z;
        b[9] = K33 * y * (3.0 * x * x - y * y);
        b[10] = K32 * x * y * z;
        b[11] = K31 * y * (5.0 * z2 - 1.0);
        b[12] = K30 * z * (5.0 * z2 - 3.0);
        b[13] = K31 * x * (5.0 * z2 - 1.0);
        b[14] = K32B * z * (x * x - y * y);
        b[15] = K33 * x * (x * x - 3.0 * y * y);
    }
    b
}

/// World direction -> paper frame `(x, y, z) = (X, Z, Y)`, normalised in f64.
fn to_paper(d: DVec3) -> (f64, f64, f64) {
    let d = d.normalize_or(DVec3::Y);
    (d.x, d.z, d.y)
}

/// The SH basis of `order` (0..=3, clamped) at world direction `dir`, in the layout of the
/// module docs; entries past `sh_count(order)` are 0.
pub fn sh_basis(order: usize, dir: Vec3) -> [f64; 16] {
    sh_basis_f64(order, dir.as_dvec3())
}

/// f64 form of [`sh_basis`].
pub fn sh_basis_f64(order: usize, dir: DVec3) -> [f64; 16] {
    let (x, y, z) = to_paper(dir);
    basis_paper(order.min(MAX_SH_ORDER), x, y, z)
}

/// Band `l` of coefficient index `i`.
fn band_of(i: usize) -> usize {
    (i as f64).sqrt() as usize
}

/// Per-band cosine-lobe convolution factors A_l (A_3 = 0: odd bands above 1 vanish).
const A_HAT: [f64; 4] = [PI, 2.0 * PI / 3.0, PI / 4.0, 0.0];

/// The cosine-lobe factor of coefficient `i` (its band's A_l): radiance coefficient times this
/// is the irradiance coefficient.
pub(crate) fn cosine_factor(i: usize) -> f64 {
    A_HAT[band_of(i)]
}

/// RGB radiance coefficients of one order.
#[derive(Clone, Debug, PartialEq)]
pub struct ShCoefficients {
    order: usize,
    coeffs: Vec<[f64; 3]>,
}

impl ShCoefficients {
    pub fn new(order: usize, coeffs: Vec<[f64; 3]>) -> Result<Self, ShError> {
        check_order(order)?;
        if coeffs.len() != sh_count(order) {
            return Err(ShError::CoefficientCount {
                order,
                expected: sh_count(order),
                got: coeffs.len(),
            });
        }
        Ok(Self { order, coeffs })
    }

    pub fn zero(order: usize) -> Result<Self, ShError> {
        check_order(order)?;
        Ok(Self {
            order,
            coeffs: vec![[0.0; 3]; sh_count(order)],
        })
    }

    /// Coefficients of a unit-irradiance directional light from world direction `dir`
    /// (radiance = delta(w - dir), so L_lm = Y_lm(dir)).
    pub fn directional(order: usize, dir: Vec3, rgb: [f64; 3]) -> Result<Self, ShError> {
        check_order(order)?;
        let b = sh_basis(order, dir);
        Ok(Self {
            order,
            coeffs: (0..sh_count(order))
                .map(|i| rgb.map(|c| c * b[i]))
                .collect(),
        })
    }

    pub fn order(&self) -> usize {
        self.order
    }

    pub fn coeffs(&self) -> &[[f64; 3]] {
        &self.coeffs
    }

    /// The first 9 coefficients as f32 (zero-padded below order 2), for [`irradiance_from_sh9`]
    /// and the `sh-eval` node. Band 3 is dropped: it does not contribute to irradiance.
    pub fn sh9(&self) -> [Vec3; 9] {
        std::array::from_fn(|i| {
            self.coeffs
                .get(i)
                .map(|c| Vec3::new(c[0] as f32, c[1] as f32, c[2] as f32))
                .unwrap_or(Vec3::ZERO)
        })
    }

    /// Reconstructed radiance at world direction `dir`.
    pub fn eval_radiance(&self, dir: Vec3) -> [f64; 3] {
        let b = sh_basis(self.order, dir);
        let mut out = [0.0; 3];
        for (i, c) in self.coeffs.iter().enumerate() {
            for ch in 0..3 {
                out[ch] += c[ch] * b[i];
            }
        }
        out
    }

    /// Irradiance at world normal `n` (exact A_l factors, f64; any order).
    pub fn irradiance(&self, n: Vec3) -> [f64; 3] {
        self.irradiance_f64(n.as_dvec3())
    }

    pub fn irradiance_f64(&self, n: DVec3) -> [f64; 3] {
        let b = sh_basis_f64(self.order, n);
        let mut out = [0.0; 3];
        for (i, c) in self.coeffs.iter().enumerate() {
            let w = cosine_factor(i) * b[i];
            for ch in 0..3 {
                out[ch] += c[ch] * w;
            }
        }
        out
    }

    /// Band-wise windowed copy.
    pub fn windowed(&self, window: Window) -> Self {
        let coeffs = self
            .coeffs
            .iter()
            .enumerate()
            .map(|(i, c)| {
                let w = window.factor(band_of(i));
                c.map(|v| v * w)
            })
            .collect();
        Self {
            order: self.order,
            coeffs,
        }
    }

    /// Minimum over the sphere (and over the channels) of the irradiance, with the normal where
    /// it occurs (see `IrradianceQuadric::min` for how it is found).
    pub fn min_irradiance(&self) -> (f64, Vec3) {
        let (v, n) = IrradianceQuadric::new(self).min(&fibonacci_sphere(MIN_SEARCH_DIRS), 1.0, 1.0);
        (v, n.as_vec3())
    }
}

/// Starting directions of the minimum search.
const MIN_SEARCH_DIRS: usize = 4096;

/// Irradiance of bands 0..2 as `e0 + w1 (b . n) + w2 (n^T Q n)` per channel, world frame, for
/// unit n (band 2 is a traceless quadratic form on the sphere; band 3 has A_3 = 0). Evaluating
/// this is ~20 flops, which is what makes the window search cheap.
struct IrradianceQuadric {
    e0: [f64; 3],
    b: [DVec3; 3],
    q: [[[f64; 3]; 3]; 3],
}

impl IrradianceQuadric {
    fn new(c: &ShCoefficients) -> Self {
        let band = |l: usize, n: DVec3| -> [f64; 3] {
            let basis = sh_basis_f64(c.order, n);
            let mut out = [0.0; 3];
            let end = sh_count(l).min(c.coeffs.len());
            for (coeff, b) in c.coeffs[l * l..end].iter().zip(&basis[l * l..end]) {
                for (o, v) in out.iter_mut().zip(coeff) {
                    *o += v * A_HAT[l] * b;
                }
            }
            out
        };
        let axes = [DVec3::X, DVec3::Y, DVec3::Z];
        let e0 = band(0, DVec3::Y);
        let b1 = axes.map(|a| band(1, a));
        let b = [0, 1, 2].map(|ch| DVec3::new(b1[0][ch], b1[1][ch], b1[2][ch]));
        let mut q = [[[0.0; 3]; 3]; 3];
        let diag = axes.map(|a| band(2, a));
        for ch in 0..3 {
            for i in 0..3 {
                q[ch][i][i] = diag[i][ch];
            }
        }
        for i in 0..3 {
            for j in i + 1..3 {
                let e = band(2, (axes[i] + axes[j]) * std::f64::consts::FRAC_1_SQRT_2);
                for ch in 0..3 {
                    let v = e[ch] - 0.5 * (q[ch][i][i] + q[ch][j][j]);
                    q[ch][i][j] = v;
                    q[ch][j][i] = v;
                }
            }
        }
        Self { e0, b, q }
    }

    fn eval(&self, w1: f64, w2: f64, n: DVec3) -> f64 {
        let v = [n.x, n.y, n.z];
        let mut best = f64::INFINITY;
        for ch in 0..3 {
            let mut quad = 0.0;
            for i in 0..3 {
                for j in 0..3 {
                    quad += v[i] * self.q[ch][i][j] * v[j];
                }
            }
            best = best.min(self.e0[ch] + w1 * self.b[ch].dot(n) + w2 * quad);
        }
        best
    }

    /// Minimum over unit n: the best of `dirs` (a dense Fibonacci set), then the six best
    /// refined by a shrinking pattern search on the sphere. The function is a quadratic
    /// polynomial, smooth at the scale of the starting grid, so this converges to the true
    /// minimum (to ~1e-12 of the DC term in the tests).
    fn min(&self, dirs: &[DVec3], w1: f64, w2: f64) -> (f64, DVec3) {
        let f = |n: DVec3| self.eval(w1, w2, n);
        let mut starts: Vec<(f64, DVec3)> = dirs.iter().map(|&n| (f(n), n)).collect();
        let k = starts.len().min(6);
        if k == 0 {
            return (f(DVec3::Y), DVec3::Y);
        }
        starts.select_nth_unstable_by(k - 1, |a, b| a.0.total_cmp(&b.0));
        let mut best = (f64::INFINITY, DVec3::Y);
        for &(v0, n0) in &starts[..k] {
            let (mut v, mut n) = (v0, n0);
            let mut h = 0.05;
            while h > 1e-9 {
                let (t, b) = orthonormal_basis(n.as_vec3());
                let (t, b) = (t.as_dvec3(), b.as_dvec3());
                let mut moved = false;
                for d in [t, -t, b, -b] {
                    let cand = (n + h * d).normalize();
                    let cv = f(cand);
                    if cv < v {
                        v = cv;
                        n = cand;
                        moved = true;
                    }
                }
                if !moved {
                    h *= 0.5;
                }
            }
            if v < best.0 {
                best = (v, n);
            }
        }
        best
    }
}

fn check_order(order: usize) -> Result<(), ShError> {
    if order > MAX_SH_ORDER {
        Err(ShError::UnsupportedOrder(order))
    } else {
        Ok(())
    }
}

/// Irradiance at world normal `normal` from 9 radiance coefficients, with the paper's formula
/// (c1..c5) after mapping the normal into the paper's frame `(x, y, z) = (n.x, n.z, n.y)`:
///
/// `E = c1 L22 (x^2 - y^2) + c3 L20 z^2 + c4 L00 - c5 L20
///    + 2 c1 (L2-2 xy + L21 xz + L2-1 yz) + 2 c2 (L11 x + L1-1 y + L10 z)`.
///
/// f32 throughout, the same arithmetic a shader does.
pub fn irradiance_from_sh9(coeffs: &[Vec3; 9], normal: Vec3) -> Vec3 {
    let n = normal.normalize_or(Vec3::Y);
    let (x, y, z) = (n.x, n.z, n.y);
    let l = coeffs;
    C1 * l[8] * (x * x - y * y) + C3 * l[6] * (z * z) + C4 * l[0] - C5 * l[6]
        + 2.0 * C1 * (l[4] * (x * y) + l[7] * (x * z) + l[5] * (y * z))
        + 2.0 * C2 * (l[3] * x + l[1] * y + l[2] * z)
}

// ---------------------------------------------------------------------------------------------
// Projection
// ---------------------------------------------------------------------------------------------

/// Projects an equirect environment: `L_lm = sum over texels of L_texel * integral of Y_lm over
/// the texel`, i.e. the exact projection of the image read as piecewise constant per texel
/// (each texel weighted by its exact solid angle, and the basis integrated over it rather than
/// sampled at its centre). Accumulated in f64, rows in parallel.
///
/// The basis factorises as `Y_lm = K_lm(latitude) * T_m(longitude)` with `T_m` = 1, cos(m phi)
/// or sin(|m| phi) (that is why the paper frame's azimuth is the equirect longitude), so the
/// texel integral is `[integral of K_lm cos(lat) over the row] * [integral of T_m over the
/// column]`: closed form per column, 6-point Gauss-Legendre per row (exact to rounding for
/// these low-degree trigonometric polynomials). Each row first sums `L * column integral` over
/// its texels (2 order + 1 sums per channel) and then applies the row factors once.
pub fn project_equirect(env: &EquirectImage, order: usize) -> Result<ShCoefficients, ShError> {
    check_order(order)?;
    let coeffs = match order {
        0 => project_equirect_impl::<1>(env, 0),
        1 => project_equirect_impl::<3>(env, 1),
        2 => project_equirect_impl::<5>(env, 2),
        _ => project_equirect_impl::<7>(env, 3),
    };
    ShCoefficients::new(order, coeffs)
}

/// Index into the per-column table of `T_m`.
const fn trig_index(m: i64) -> usize {
    if m == 0 {
        0
    } else if m > 0 {
        (2 * m - 1) as usize
    } else {
        (-2 * m) as usize
    }
}

fn project_equirect_impl<const M: usize>(env: &EquirectImage, order: usize) -> Vec<[f64; 3]> {
    let (w, h) = (env.width(), env.height());
    let table: Vec<[f64; M]> = (0..w)
        .map(|x| {
            let phi0 = (x as f64 / w as f64 - 0.5) * 2.0 * PI;
            let phi1 = ((x + 1) as f64 / w as f64 - 0.5) * 2.0 * PI;
            let mut t = [0.0; M];
            t[0] = phi1 - phi0;
            for m in 1..=order {
                let mf = m as f64;
                t[trig_index(m as i64)] = ((mf * phi1).sin() - (mf * phi0).sin()) / mf;
                t[trig_index(-(m as i64))] = ((mf * phi0).cos() - (mf * phi1).cos()) / mf;
            }
            t
        })
        .collect();
    let n = sh_count(order);
    let texels = env.texels();
    let sum = (0..h)
        .into_par_iter()
        .with_min_len(8)
        .fold(
            || [[0.0f64; 3]; 16],
            |mut acc, y| {
                let row = &texels[y * w..(y + 1) * w];
                let sums = row_sums::<M>(row, &table);
                let k = row_factors(order, y, h);
                for l in 0..=order as i64 {
                    for m in -l..=l {
                        let i = (l * l + l + m) as usize;
                        let s = sums[trig_index(m)];
                        for ch in 0..3 {
                            acc[i][ch] += k[i] * s[ch];
                        }
                    }
                }
                acc
            },
        )
        .reduce(|| [[0.0f64; 3]; 16], add16);
    sum[..n].to_vec()
}

fn add16(mut a: [[f64; 3]; 16], b: [[f64; 3]; 16]) -> [[f64; 3]; 16] {
    for (x, y) in a.iter_mut().zip(b) {
        for ch in 0..3 {
            x[ch] += y[ch];
        }
    }
    a
}

#[inline]
fn row_sums<const M: usize>(row: &[Rgb], table: &[[f64; M]]) -> [[f64; 3]; M] {
    let mut acc = [[0.0f64; 3]; M];
    for (t, tab) in row.iter().zip(table) {
        let (r, g, b) = (t[0] as f64, t[1] as f64, t[2] as f64);
        for m in 0..M {
            acc[m][0] += r * tab[m];
            acc[m][1] += g * tab[m];
            acc[m][2] += b * tab[m];
        }
    }
    acc
}

/// 6-point Gauss-Legendre nodes and weights on [-1, 1].
const GAUSS6: [(f64, f64); 6] = [
    (-0.932_469_514_203_152, 0.171_324_492_379_170_3),
    (-0.661_209_386_466_264_5, 0.360_761_573_048_138_6),
    (-0.238_619_186_083_197, 0.467_913_934_572_691),
    (0.238_619_186_083_197, 0.467_913_934_572_691),
    (0.661_209_386_466_264_5, 0.360_761_573_048_138_6),
    (0.932_469_514_203_152, 0.171_324_492_379_170_3),
];

/// `integral of K_lm(lat) cos(lat) dlat` over row `y` of `h`, where `K_lm` is the basis at the
/// longitude where `T_m = 1` (0 for m >= 0, pi / (2 |m|) for m < 0).
fn row_factors(order: usize, y: usize, h: usize) -> [f64; 16] {
    let lat_top = PI * (0.5 - y as f64 / h as f64);
    let lat_bottom = PI * (0.5 - (y + 1) as f64 / h as f64);
    let (mid, half) = (0.5 * (lat_top + lat_bottom), 0.5 * (lat_top - lat_bottom));
    let mut out = [0.0f64; 16];
    for (node, weight) in GAUSS6 {
        let lat = mid + half * node;
        let (sl, cl) = lat.sin_cos();
        let w = weight * half * cl;
        // Paper frame: x = cos(lat) cos(phi), y = cos(lat) sin(phi), z = sin(lat).
        let at = |phi: f64| basis_paper(order, cl * phi.cos(), cl * phi.sin(), sl);
        let mut k = at(0.0);
        for m in 1..=order as i64 {
            let b = at(PI / (2.0 * m as f64));
            for l in m..=order as i64 {
                let i = (l * l + l - m) as usize;
                k[i] = b[i];
            }
        }
        for i in 0..16 {
            out[i] += w * k[i];
        }
    }
    out
}

/// Projects a cube-map environment with exact texel solid angles (f64, parallel over rows).
pub fn project_cube(env: &CubeImage, order: usize) -> Result<ShCoefficients, ShError> {
    check_order(order)?;
    let size = env.size();
    let n = sh_count(order);
    // Solid angles are the same on every face: compute them once.
    let omega: Vec<f64> = (0..size * size)
        .map(|i| cube_texel_solid_angle(size, i % size, i / size))
        .collect();
    let rows: Vec<(CubeFace, usize)> = CubeFace::ALL
        .iter()
        .flat_map(|&f| (0..size).map(move |y| (f, y)))
        .collect();
    let sum = rows
        .par_iter()
        .fold(
            || [[0.0f64; 3]; 16],
            |mut acc, &(face, y)| {
                let texels = &env.face(face)[y * size..(y + 1) * size];
                let b = 2.0 * (y as f64 + 0.5) / size as f64 - 1.0;
                for (x, t) in texels.iter().enumerate() {
                    let a = 2.0 * (x as f64 + 0.5) / size as f64 - 1.0;
                    let basis = sh_basis_f64(order, face_point_f64(face, a, b));
                    let w = omega[y * size + x];
                    for (acc_i, &b_i) in acc.iter_mut().zip(&basis).take(n) {
                        let f = b_i * w;
                        for (a_c, &t_c) in acc_i.iter_mut().zip(t) {
                            *a_c += f * t_c as f64;
                        }
                    }
                }
                acc
            },
        )
        .reduce(|| [[0.0f64; 3]; 16], add16);
    ShCoefficients::new(order, sum[..n].to_vec())
}

/// f64 twin of the cube face plane point in `env` (kept here to stay exact in f64).
fn face_point_f64(face: CubeFace, a: f64, b: f64) -> DVec3 {
    match face {
        CubeFace::PosX => DVec3::new(1.0, -b, -a),
        CubeFace::NegX => DVec3::new(-1.0, -b, a),
        CubeFace::PosY => DVec3::new(a, 1.0, b),
        CubeFace::NegY => DVec3::new(a, -1.0, -b),
        CubeFace::PosZ => DVec3::new(a, -b, 1.0),
        CubeFace::NegZ => DVec3::new(-a, -b, -1.0),
    }
}

// ---------------------------------------------------------------------------------------------
// Windowing
// ---------------------------------------------------------------------------------------------

/// A band-limiting window (Sloan, "Stupid Spherical Harmonics (SH) Tricks", 2008).
/// `width` is in bands: `w_l = 0` for `l >= width`, and `w_l -> 1` as `width -> infinity`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Window {
    None,
    /// `w_l = (1 + cos(pi l / width)) / 2`.
    Hann {
        width: f64,
    },
    /// `w_l = sinc(l / width) = sin(pi l / width) / (pi l / width)`.
    Lanczos {
        width: f64,
    },
}

/// Which window a caller asks for (the `--window` flag).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum WindowMode {
    None,
    /// Hann at Sloan's width, the number of bands (`order + 1`), see [`sloan_width`].
    Hann,
    /// Lanczos at the same width.
    Lanczos,
    /// The mildest window that makes *this* environment's irradiance non-negative everywhere
    /// ([`auto_window`]); no window at all if it already is.
    Auto,
}

impl std::str::FromStr for WindowMode {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s.to_ascii_lowercase().as_str() {
            "none" => Ok(Self::None),
            "hann" | "hanning" => Ok(Self::Hann),
            "lanczos" => Ok(Self::Lanczos),
            "auto" => Ok(Self::Auto),
            _ => Err(format!(
                "unknown window '{s}' (expected none, hann, lanczos or auto)"
            )),
        }
    }
}

impl Window {
    pub fn hann(width: f64) -> Result<Self, ShError> {
        check_width(width).map(|width| Self::Hann { width })
    }

    pub fn lanczos(width: f64) -> Result<Self, ShError> {
        check_width(width).map(|width| Self::Lanczos { width })
    }

    /// Factor of band `l`.
    pub fn factor(&self, l: usize) -> f64 {
        let (width, hann) = match *self {
            Window::None => return 1.0,
            Window::Hann { width } => (width, true),
            Window::Lanczos { width } => (width, false),
        };
        if l == 0 {
            return 1.0;
        }
        let x = l as f64 / width;
        if x >= 1.0 {
            0.0
        } else if hann {
            0.5 * (1.0 + (PI * x).cos())
        } else {
            (PI * x).sin() / (PI * x)
        }
    }

    /// The window's width in bands (infinite for `None`).
    pub fn width(&self) -> f64 {
        match *self {
            Window::None => f64::INFINITY,
            Window::Hann { width } | Window::Lanczos { width } => width,
        }
    }

    /// Short human-readable name, e.g. `hann(width=3.41)`.
    pub fn describe(&self) -> String {
        match *self {
            Window::None => "none".to_string(),
            Window::Hann { width } => format!("hann(width={width:.4})"),
            Window::Lanczos { width } => format!("lanczos(width={width:.4})"),
        }
    }

    /// Member of the Hann or Lanczos family at `t = 1 / width` in [0, 1]; `t = 0` is no window.
    fn family(hann: bool, t: f64) -> Self {
        if t <= 0.0 {
            Window::None
        } else if hann {
            Window::Hann { width: 1.0 / t }
        } else {
            Window::Lanczos { width: 1.0 / t }
        }
    }
}

fn check_width(width: f64) -> Result<f64, ShError> {
    if width.is_finite() && width > 0.0 {
        Ok(width)
    } else {
        Err(ShError::BadWindowWidth(width))
    }
}

/// Sloan's suggested window width: the number of bands, `order + 1`. It damps the top band
/// (for order 2, Hann gives w = 1, 0.75, 0.25; Lanczos 1, 0.83, 0.41) but does not by itself
/// guarantee non-negative irradiance: for a lone directional light the minimum moves from
/// -0.040 (no window) to -0.047 (Hann) / -0.034 (Lanczos), to the back side.
pub fn sloan_width(order: usize) -> f64 {
    (order + 1) as f64
}

/// Minimum over cos(theta) in [-1, 1] of the windowed irradiance of a unit directional light:
/// `1/4 + (w1/2) c + (5 w2 / 32)(3 c^2 - 1)` (bands 0..2; band 3 has A_3 = 0).
fn delta_response_min(w: Window) -> f64 {
    let (w1, w2) = (w.factor(1), w.factor(2));
    let f = |c: f64| 0.25 + 0.5 * w1 * c + 5.0 * w2 / 32.0 * (3.0 * c * c - 1.0);
    let mut m = f(-1.0).min(f(1.0));
    let a = 15.0 * w2 / 32.0;
    if a > 0.0 {
        let c = -0.5 * w1 / (2.0 * a);
        if (-1.0..=1.0).contains(&c) {
            m = m.min(f(c));
        }
    }
    m
}

/// Smallest `t` in [lo, hi] for which `ok(t)` holds, by bisection (every w_l decreases as t
/// grows, which makes `ok` monotone in practice). Returns `hi` if only `hi` works.
fn mildest(lo: f64, hi: f64, ok: impl Fn(f64) -> bool) -> f64 {
    if ok(lo) {
        return lo;
    }
    let (mut lo, mut hi) = (lo, hi);
    for _ in 0..40 {
        let mid = 0.5 * (lo + hi);
        if ok(mid) {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    hi
}

/// The mildest window of the Hann (`hann = true`) or Lanczos family that keeps the irradiance of
/// *every* non-negative environment non-negative: the worst case is a lone directional light,
/// and irradiance is linear in the radiance. Strong: both families end at w = (1, 0.5, 0)
/// (Hann width 2, Lanczos width 1.657), i.e. band 2 dropped and band 1 halved.
pub fn delta_safe_window(hann: bool) -> Window {
    let t = mildest(0.0, 1.0, |t| {
        delta_response_min(Window::family(hann, t)) >= 0.0
    });
    Window::family(hann, t)
}

/// Resolves a [`WindowMode`] for these coefficients.
pub fn choose_window(coeffs: &ShCoefficients, mode: WindowMode) -> Window {
    let width = sloan_width(coeffs.order());
    match mode {
        WindowMode::None => Window::None,
        WindowMode::Hann => Window::Hann { width },
        WindowMode::Lanczos => Window::Lanczos { width },
        WindowMode::Auto => auto_window(coeffs),
    }
}

/// Squared L2 norm over the sphere of the change a window makes to the irradiance (Parseval:
/// `sum (A_l (1 - w_l) L_lm)^2`, channels summed).
fn irradiance_change(coeffs: &ShCoefficients, w: Window) -> f64 {
    coeffs
        .coeffs()
        .iter()
        .enumerate()
        .map(|(i, c)| {
            let l = band_of(i);
            let k = A_HAT[l] * (1.0 - w.factor(l));
            c.iter().map(|v| (k * v).powi(2)).sum::<f64>()
        })
        .sum()
}

/// The mildest window that makes this environment's irradiance non-negative everywhere, or
/// `Window::None` if it already is. For each family (Hann, Lanczos) the smallest `1 / width`
/// giving a non-negative minimum is found by bisection, bracketed by [`delta_safe_window`];
/// the family whose result changes the irradiance least (L2 over the sphere) wins.
/// "Everywhere" is checked by [`ShCoefficients::min_irradiance`]'s search. Coefficients whose
/// DC term is negative (negative radiance) cannot be fixed by any window; they get the
/// strongest one (DC only).
pub fn auto_window(coeffs: &ShCoefficients) -> Window {
    let quad = IrradianceQuadric::new(coeffs);
    let dirs = fibonacci_sphere(MIN_SEARCH_DIRS);
    let ok = |w: Window| quad.min(&dirs, w.factor(1), w.factor(2)).0 >= 0.0;
    if ok(Window::None) {
        return Window::None;
    }
    let mut best: Option<(f64, Window)> = None;
    for hann in [true, false] {
        let safe = 1.0 / delta_safe_window(hann).width();
        let ok_t = |t: f64| ok(Window::family(hann, t));
        let t = if ok_t(safe) {
            mildest(0.0, safe, ok_t)
        } else {
            mildest(safe, 1.0, ok_t)
        };
        let w = Window::family(hann, t);
        let cost = irradiance_change(coeffs, w);
        if best.is_none_or(|(c, _)| cost < c) {
            best = Some((cost, w));
        }
    }
    best.map_or(Window::None, |(_, w)| w)
}

#[cfg(test)]
mod tests {
    use super::super::irradiance::RadianceSamples;
    use super::*;
    use shadeloom_assets::env::{EquirectImage, load_equirect};

    fn asset(name: &str) -> std::path::PathBuf {
        std::path::PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/../../assets/hdri"))
            .join(name)
    }

    fn rel(a: f64, b: f64) -> f64 {
        (a - b).abs() / b.abs().max(1e-300)
    }

    #[test]
    fn constant_environment_gives_two_sqrt_pi() {
        let expected = 2.0 * PI.sqrt();
        for (w, h) in [(256, 128), (1024, 512), (6, 3)] {
            let env = EquirectImage::from_fn(w, h, |_| [1.0; 3]);
            for order in 0..=3 {
                let sh = project_equirect(&env, order).expect("order");
                assert!(
                    rel(sh.coeffs()[0][0], expected) < 1e-6,
                    "{w}x{h} order {order}"
                );
                // Higher coefficients of a constant vanish (by symmetry of the texel grid).
                for c in &sh.coeffs()[1..] {
                    assert!(c[0].abs() < 1e-9, "{c:?}");
                }
            }
        }
        let cube = CubeImage::from_fn(16, |_| [1.0; 3]);
        let sh = project_cube(&cube, 3).expect("order");
        assert!(rel(sh.coeffs()[0][1], expected) < 1e-6);
        assert!(sh.coeffs()[1..].iter().all(|c| c[1].abs() < 1e-9));
        // Irradiance of a constant radiance 1 is pi everywhere.
        for n in [Vec3::Y, Vec3::X, Vec3::new(0.3, -0.8, 0.5)] {
            assert!(rel(sh.irradiance(n)[0], PI) < 1e-6);
            let e9 = irradiance_from_sh9(&sh.sh9(), n);
            assert!(rel(e9.x as f64, PI) < 1e-5, "{e9}");
        }
    }

    /// Calls `f(x, y, basis, solid_angle)` for every texel of a `w` x `h` equirect grid, with
    /// the 16 real SH basis values (bands 0-3) at the texel's centre direction and its exact
    /// solid angle: the quadrature the tests integrate against.
    fn for_each_texel_basis(w: usize, h: usize, mut f: impl FnMut(usize, usize, &[f64], f64)) {
        for y in 0..h {
            let omega = shadeloom_assets::env::equirect_texel_solid_angle(w, h, y);
            for x in 0..w {
                let u = (x as f64 + 0.5) / w as f64;
                let v = (y as f64 + 0.5) / h as f64;
                let b = sh_basis_f64(3, shadeloom_assets::env::equirect_uv_to_dir_f64(u, v));
                f(x, y, &b, omega);
            }
        }
    }

    #[test]
    #[allow(clippy::needless_range_loop)] // parallel arrays read clearer indexed
    fn basis_is_orthonormal_under_the_exact_quadrature() {
        // Integrate Y_i Y_j with the texel solid angles of a fine equirect grid.
        let mut gram = [[0.0f64; 16]; 16];
        for_each_texel_basis(512, 256, |_, _, b, omega| {
            for i in 0..16 {
                for j in 0..16 {
                    gram[i][j] += b[i] * b[j] * omega;
                }
            }
        });
        for (i, row) in gram.iter().enumerate() {
            for (j, &g) in row.iter().enumerate() {
                let expected = if i == j { 1.0 } else { 0.0 };
                assert!((g - expected).abs() < 2e-4, "<Y{i}, Y{j}> = {g}");
            }
        }
    }

    #[test]
    fn basis_follows_the_documented_world_mapping() {
        // Y10 ~ world Y (up), Y11 ~ world X, Y1-1 ~ world Z, no Condon-Shortley sign.
        let b = sh_basis(2, Vec3::Y);
        assert!((b[2] - K1).abs() < 1e-12 && b[1].abs() < 1e-12 && b[3].abs() < 1e-12);
        assert!((b[6] - 2.0 * K20).abs() < 1e-12);
        let b = sh_basis(2, Vec3::X);
        assert!((b[3] - K1).abs() < 1e-12 && (b[8] - K22).abs() < 1e-12);
        let b = sh_basis(2, Vec3::Z);
        assert!((b[1] - K1).abs() < 1e-12 && (b[8] + K22).abs() < 1e-12);
        let d = Vec3::new(1.0, 1.0, 1.0).normalize();
        let b = sh_basis(3, d);
        let third = 1.0 / 3.0;
        // Y2-2 ~ XZ, Y2-1 ~ ZY, Y21 ~ XY: all equal along (1,1,1).
        assert!((b[4] - K2 * third).abs() < 1e-7 && (b[5] - b[4]).abs() < 1e-7);
        assert!((b[7] - b[4]).abs() < 1e-7);
        assert!((b[10] - K32 * third.powf(1.5)).abs() < 1e-7);
    }

    #[test]
    #[allow(clippy::needless_range_loop)] // parallel arrays read clearer indexed
    fn projection_reproduces_a_band_limited_field() {
        // Radiance that is exactly a combination of basis functions: projection must return the
        // weights (up to the midpoint-rule error of the texel grid).
        let weights: [f64; 16] =
            std::array::from_fn(|i| 0.1 * (i as f64 + 1.0) * if i % 3 == 0 { -1.0 } else { 1.0 });
        let field = |d: Vec3| {
            let b = sh_basis(3, d);
            let v: f64 = (0..16).map(|i| weights[i] * b[i]).sum::<f64>() + 5.0;
            [v as f32, (2.0 * v) as f32, 1.0]
        };
        let env = EquirectImage::from_fn(512, 256, field);
        let sh = project_equirect(&env, 3).expect("order");
        let cube = CubeImage::from_fn(96, field);
        let shc = project_cube(&cube, 3).expect("order");
        for i in 1..16 {
            assert!(
                (sh.coeffs()[i][0] - weights[i]).abs() < 2e-3,
                "equirect {i}: {:?}",
                sh.coeffs()[i]
            );
            assert!((sh.coeffs()[i][1] - 2.0 * weights[i]).abs() < 4e-3);
            assert!(
                (shc.coeffs()[i][0] - weights[i]).abs() < 2e-3,
                "cube {i}: {:?}",
                shc.coeffs()[i]
            );
        }
        // The factorised projection equals the integral of Y over each texel, here checked
        // against a 24 x 24 midpoint subdivision of every texel.
        let small = EquirectImage::from_fn(40, 20, field);
        let fast = project_equirect(&small, 3).expect("order");
        let sub = 48usize;
        let (sw, sh_) = (40 * sub, 20 * sub);
        let mut slow = [[0.0f64; 3]; 16];
        for_each_texel_basis(sw, sh_, |x, y, b, omega| {
            let t = small.texel(x / sub, y / sub);
            for i in 0..16 {
                for ch in 0..3 {
                    slow[i][ch] += b[i] * t[ch] as f64 * omega;
                }
            }
        });
        for i in 0..16 {
            for ch in 0..3 {
                let (a, b) = (fast.coeffs()[i][ch], slow[i][ch]);
                assert!((a - b).abs() < 1e-4, "{i} {ch}: {a} vs {b}");
            }
        }
    }

    #[test]
    fn sh9_formula_matches_exact_band_factors() {
        let env = load_equirect(asset("courtyard_256x128.hdr"))
            .expect("asset")
            .image;
        let sh = project_equirect(&env, 2).expect("order");
        let sh9 = sh.sh9();
        for n in fibonacci_sphere(64) {
            let a = sh.irradiance_f64(n);
            let b = irradiance_from_sh9(&sh9, n.as_vec3());
            for ch in 0..3 {
                assert!(rel(b[ch] as f64, a[ch]) < 2e-5, "{n:?}: {a:?} vs {b}");
            }
        }
    }

    #[test]
    fn analytic_environments_match_brute_force_irradiance() {
        // (a) A single smooth lobe L = max(0, d.y)^1 (sky-like): the 9-term irradiance is within
        // a couple of percent; (b) a constant is exact; (c) a small sun disc.
        let lobe = EquirectImage::from_fn(256, 128, |d| {
            let v = d.y.max(0.0);
            [v, 0.5 * v, 1.0]
        });
        let sh = project_equirect(&lobe, 2).expect("order");
        let bf = RadianceSamples::from_equirect(&lobe);
        let mut worst = 0.0f64;
        for n in fibonacci_sphere(200) {
            let e = sh.irradiance_f64(n);
            let r = bf.irradiance(n.as_vec3());
            // Channel 2 is constant 1: SH gives pi exactly; the brute force's midpoint rule
            // over the kinked max(0, cos) kernel is off by ~1e-4 at 256x128.
            assert!(rel(e[2], r[2]) < 5e-4, "{} vs {}", e[2], r[2]);
            // Relative to the peak (the lobe's irradiance is ~0 facing down).
            worst = worst.max((e[0] - r[0]).abs() / (2.0 * PI / 3.0));
        }
        // Known: truncating max(0, cos) radiance at band 2 leaves ~1.3% of the peak (measured
        // here 1.28%); 1.5% would still catch a wrong constant or axis.
        assert!(worst < 0.015, "lobe irradiance error {worst}");

        // Sun disc of radius 1.5 deg at elevation 40 deg, radiance chosen for irradiance 1.
        let sun_dir = Vec3::new(0.766 * 0.6, 0.643, 0.766 * 0.8).normalize();
        let radius = 1.5f32.to_radians();
        let disc_sr = 2.0 * std::f32::consts::PI * (1.0 - radius.cos());
        let sun = EquirectImage::from_fn(2048, 1024, |d| {
            if d.dot(sun_dir) > radius.cos() {
                [1.0 / disc_sr; 3]
            } else {
                [0.0; 3]
            }
        });
        let sh = project_equirect(&sun, 2).expect("order");
        let bf = RadianceSamples::from_equirect(&sun);
        let analytic = ShCoefficients::directional(2, sun_dir, [1.0; 3]).expect("order");
        for n in fibonacci_sphere(48) {
            let e = sh.irradiance_f64(n)[0];
            let a = analytic.irradiance_f64(n)[0];
            // Image projection vs analytic delta (texel discretisation of the disc): 2%.
            assert!((e - a).abs() < 0.02, "{n:?}: {e} vs {a}");
            // Brute force of the image vs max(0, cos): the disc's finite size and pixels.
            let r = bf.irradiance(n.as_vec3())[0];
            let c = n.as_vec3().dot(sun_dir).max(0.0) as f64;
            assert!((r - c).abs() < 0.02, "{n:?}: {r} vs {c}");
        }
    }

    #[test]
    fn sun_ringing_is_reproduced_and_windows_remove_it() {
        let sun = Vec3::new(0.2, 0.9, -0.3).normalize();
        let sh = ShCoefficients::directional(2, sun, [1.0; 3]).expect("order");
        // E(theta) at 122 degrees from the sun.
        let (t, _) = orthonormal_basis(sun);
        let at = |deg: f32| {
            let th = deg.to_radians();
            (sun * th.cos() + t * th.sin()).normalize()
        };
        let e122 = sh.irradiance(at(122.0))[0];
        assert!((e122 - (-0.0396)).abs() < 1e-3, "E(122) = {e122}");
        let e90 = sh.irradiance(at(90.0))[0];
        assert!((e90 - 0.09375).abs() < 1e-4, "E(90) = {e90}");
        let (min, where_) = sh.min_irradiance();
        let angle = where_.dot(sun).clamp(-1.0, 1.0).acos().to_degrees();
        // f(c) = 1/4 + c/2 + (5/32)(3c^2 - 1) is smallest at c = -8/15: -0.03958 at 122.23 deg.
        assert!(
            (min - (-0.039583)).abs() < 1e-5 && (angle - 122.23).abs() < 0.05,
            "{min} at {angle}"
        );

        // Check windows on a denser, different set of normals than the search used.
        let dense = fibonacci_sphere(20000);
        let min_of = |w: Window| {
            let win = sh.windowed(w);
            dense
                .iter()
                .map(|&n| win.irradiance_f64(n)[0])
                .fold(f64::INFINITY, f64::min)
        };
        // Sloan-width windows damp but do not remove the negative lobe (documented values).
        let hann = min_of(choose_window(&sh, WindowMode::Hann));
        let lanczos = min_of(choose_window(&sh, WindowMode::Lanczos));
        assert!((hann - (-0.046875)).abs() < 1e-4, "{hann}");
        assert!((lanczos - (-0.0342)).abs() < 1e-3, "{lanczos}");
        // The delta-safe windows and auto are non-negative, and auto is not stronger than
        // needed: its minimum touches zero.
        for hann in [true, false] {
            let w = delta_safe_window(hann);
            assert!(min_of(w) >= -1e-9, "{w:?}: {}", min_of(w));
        }
        assert!((delta_safe_window(true).width() - 2.0).abs() < 1e-6);
        let auto = auto_window(&sh);
        let m = min_of(auto);
        assert!((-1e-9..1e-4).contains(&m), "{auto:?}: min {m}");
        assert_eq!(choose_window(&sh, WindowMode::Auto), auto);

        // A sun over a bright uniform sky needs a milder window, and a brighter sky none.
        let mut sky = sh.clone();
        sky.coeffs[0] = sky.coeffs[0].map(|c| c + 0.005 * 2.0 * PI.sqrt());
        let aw = auto_window(&sky);
        assert!(aw != Window::None, "{aw:?}");
        assert!(
            irradiance_change(&sky, aw) < irradiance_change(&sky, auto),
            "{aw:?} vs {auto:?}"
        );
        assert!(min_of_sh(&sky.windowed(aw), &dense) >= -1e-9);
        sky.coeffs[0] = sky.coeffs[0].map(|c| c + 0.2 * 2.0 * PI.sqrt());
        assert_eq!(auto_window(&sky), Window::None);
    }

    fn min_of_sh(sh: &ShCoefficients, dirs: &[DVec3]) -> f64 {
        dirs.iter()
            .map(|&n| {
                let e = sh.irradiance_f64(n);
                e[0].min(e[1]).min(e[2])
            })
            .fold(f64::INFINITY, f64::min)
    }

    #[test]
    fn invalid_arguments_are_errors() {
        let env = EquirectImage::from_fn(8, 4, |_| [1.0; 3]);
        assert_eq!(
            project_equirect(&env, 4).unwrap_err(),
            ShError::UnsupportedOrder(4)
        );
        assert!(ShCoefficients::new(2, vec![[0.0; 3]; 4]).is_err());
        assert!(Window::hann(0.0).is_err() && Window::lanczos(f64::NAN).is_err());
        assert_eq!("AUTO".parse::<WindowMode>(), Ok(WindowMode::Auto));
        assert!("gauss".parse::<WindowMode>().is_err());
    }

    /// Luminance weights (Rec. 709) for the relative-error metric.
    fn luminance(c: [f64; 3]) -> f64 {
        0.2126 * c[0] + 0.7152 * c[1] + 0.0722 * c[2]
    }

    struct Row {
        name: &'static str,
        peak: f32,
        /// (mean, max) per-normal relative error, and sum|dE| / sum E.
        none: (f64, f64, f64),
        hann: (f64, f64, f64),
        auto: (f64, f64, f64),
        auto_window: Window,
        min_none: f64,
    }

    fn errors(sh: &ShCoefficients, reference: &[(DVec3, f64)]) -> (f64, f64, f64) {
        let mut sum = 0.0;
        let mut max = 0.0f64;
        let (mut abs_sum, mut ref_sum) = (0.0, 0.0);
        for &(n, r) in reference {
            let d = (luminance(sh.irradiance_f64(n)) - r).abs();
            sum += d / r;
            max = max.max(d / r);
            abs_sum += d;
            ref_sum += r;
        }
        (sum / reference.len() as f64, max, abs_sum / ref_sum)
    }

    /// The accuracy table: 9-coefficient irradiance vs brute-force irradiance of the same
    /// image, over 400 Fibonacci normals, relative error of luminance per normal (mean, max)
    /// and the total absolute error over the total irradiance. Run with `--nocapture`.
    #[test]
    fn accuracy_on_the_eight_bundled_hdris() {
        let normals = fibonacci_sphere(400);
        let rows: Vec<Row> = crate::precompute::bundled::HDRIS
            .par_iter()
            .map(|&name| {
                let env = load_equirect(asset(&format!("{name}_256x128.hdr")))
                    .expect("bundled HDRI")
                    .image;
                let peak = env.texels().iter().flatten().fold(0.0f32, |a, &b| a.max(b));
                let bf = RadianceSamples::from_equirect(&env);
                let reference: Vec<(DVec3, f64)> = normals
                    .iter()
                    .map(|&n| (n, luminance(bf.irradiance(n.as_vec3()))))
                    .collect();
                let sh = project_equirect(&env, 2).expect("order");
                let hann = sh.windowed(choose_window(&sh, WindowMode::Hann));
                let aw = auto_window(&sh);
                let e_up = luminance(sh.irradiance(Vec3::Y));
                Row {
                    name,
                    peak,
                    none: errors(&sh, &reference),
                    hann: errors(&hann, &reference),
                    auto: errors(&sh.windowed(aw), &reference),
                    auto_window: aw,
                    min_none: sh.min_irradiance().0 / e_up,
                }
            })
            .collect();
        println!(
            "\nSH9 irradiance vs brute force (256x128, 400 normals, luminance; per-normal relative \
             error mean / max, and sum|dE|/sum E)\n\
             {:<10} {:>6} | {:>7} {:>7} {:>6} | {:>7} {:>7} {:>6} | {:>17} {:>7} {:>7} {:>6} | {:>8}",
            "hdri",
            "peak",
            "none",
            "max",
            "tot",
            "hann3",
            "max",
            "tot",
            "auto",
            "mean",
            "max",
            "tot",
            "minE/Eup"
        );
        let pct = |v: f64| format!("{:.2}%", 100.0 * v);
        for r in &rows {
            println!(
                "{:<10} {:>6.0} | {:>7} {:>7} {:>6} | {:>7} {:>7} {:>6} | {:>17} {:>7} {:>7} {:>6} | {:>8.4}",
                r.name,
                r.peak,
                pct(r.none.0),
                pct(r.none.1),
                pct(r.none.2),
                pct(r.hann.0),
                pct(r.hann.1),
                pct(r.hann.2),
                r.auto_window.describe(),
                pct(r.auto.0),
                pct(r.auto.1),
                pct(r.auto.2),
                r.min_none
            );
        }
        // Measured values (see the printed table) rounded up to the next 0.5 percentage point
        // (mean) or 0.5 / 1 point (max). Swapping two axes of the SH frame, dropping a band
        // factor or a wrong solid angle moves them by far more.
        let limits: [(&str, f64, f64, f64, f64); 8] = [
            // name, none mean, none max, hann mean, hann max
            ("city", 0.07, 0.29, 0.28, 0.99),
            ("courtyard", 0.05, 0.325, 0.25, 2.02),
            ("forest", 0.055, 0.42, 0.295, 2.13),
            ("interior", 0.05, 0.42, 0.26, 1.96),
            ("night", 0.06, 1.26, 0.315, 7.94),
            ("studio", 0.09, 0.67, 0.315, 1.73),
            ("sunrise", 0.27, 2.12, 0.81, 6.35),
            ("sunset", 0.02, 0.145, 0.175, 0.915),
        ];
        for (r, l) in rows.iter().zip(limits) {
            assert_eq!(r.name, l.0);
            assert!(
                r.none.0 <= l.1 && r.none.1 <= l.2,
                "{}: none {:?}",
                r.name,
                r.none
            );
            assert!(
                r.hann.0 <= l.3 && r.hann.1 <= l.4,
                "{}: hann {:?}",
                r.name,
                r.hann
            );
            // Auto only windows what rings negative, and then makes it non-negative.
            if r.min_none >= 0.0 {
                assert_eq!(r.auto_window, Window::None, "{}", r.name);
            } else {
                assert!(r.auto_window != Window::None, "{}", r.name);
            }
        }
    }
}
