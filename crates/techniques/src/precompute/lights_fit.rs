//! The residual SH9 and the light powers of a [`LitSh`] **fitted** to the brute-force
//! irradiance rather than projected (see [`super::lights`], "Fit").

use glam::DVec3;
use rayon::prelude::*;

use super::env::EquirectImage;
use super::irradiance::RadianceSamples;
use super::lights::{ExtractedLight, luminance};
use super::sampling::fibonacci_sphere;
use super::sh::{ShCoefficients, ShError, sh_basis_f64};

/// Cosine-lobe convolution factors of bands 0..2 (`E = sum A_l L_lm Y_lm`).
const A: [f64; 9] = [
    std::f64::consts::PI,
    2.0 * std::f64::consts::PI / 3.0,
    2.0 * std::f64::consts::PI / 3.0,
    2.0 * std::f64::consts::PI / 3.0,
    std::f64::consts::PI / 4.0,
    std::f64::consts::PI / 4.0,
    std::f64::consts::PI / 4.0,
    std::f64::consts::PI / 4.0,
    std::f64::consts::PI / 4.0,
];

/// How [`fit_lit_sh`] fits.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FitOptions {
    /// Fibonacci normals the fit is made on.
    pub normals: usize,
    /// Re-fit the light powers (directions stay as extracted).
    pub refit_powers: bool,
    /// Iteratively reweighted passes after the weighted least-squares one, towards the least
    /// mean |relative error| (L1) rather than its square.
    pub irls_passes: usize,
}

impl Default for FitOptions {
    fn default() -> Self {
        Self {
            normals: 2503,
            refit_powers: true,
            irls_passes: 8,
        }
    }
}

/// Brute-force RGB irradiance of `env` at `normals`.
pub fn brute_force_irradiance(env: &EquirectImage, normals: &[DVec3]) -> Vec<[f64; 3]> {
    let samples = RadianceSamples::from_equirect(env);
    normals
        .par_iter()
        .map(|n| samples.irradiance(n.as_vec3()))
        .collect()
}

/// Fits the 9 irradiance coefficients per channel (stored as radiance coefficients, so
/// `sh-eval`'s evaluation is unchanged), and with `refit_powers` each light's power, to the
/// brute-force irradiance of `env` at `fit.normals` Fibonacci normals, minimizing the mean
/// squared (then, by IRLS, absolute) **relative** error of luminance. `initial` is the projected
/// residual, the fallback where the fit has nothing to work on (a black environment).
pub fn fit_lit_sh(
    env: &EquirectImage,
    initial: &ShCoefficients,
    lights: &[ExtractedLight],
    fit: &FitOptions,
) -> Result<(ShCoefficients, Vec<ExtractedLight>), ShError> {
    let normals = fibonacci_sphere(fit.normals.max(16));
    let reference = brute_force_irradiance(env, &normals);
    fit_to_reference(&normals, &reference, initial, lights, fit)
}

/// [`fit_lit_sh`] on given normals and reference irradiance.
pub fn fit_to_reference(
    normals: &[DVec3],
    reference: &[[f64; 3]],
    initial: &ShCoefficients,
    lights: &[ExtractedLight],
    fit: &FitOptions,
) -> Result<(ShCoefficients, Vec<ExtractedLight>), ShError> {
    let fallback = || Ok((initial.clone(), lights.to_vec()));
    let truth: Vec<f64> = reference.iter().map(|&e| luminance(e)).collect();
    if truth.iter().any(|&t| !(t > 0.0 && t.is_finite())) {
        return fallback();
    }
    let free_lights = if fit.refit_powers { lights.len() } else { 0 };
    let unknowns = 9 + free_lights;
    let rows: Vec<Vec<f64>> = normals
        .iter()
        .map(|&n| {
            let b = sh_basis_f64(2, n);
            let mut row: Vec<f64> = (0..9).map(|k| A[k] * b[k]).collect();
            row.extend(lights.iter().take(free_lights).map(|l| n.dot(l.dir()).max(0.0)));
            row
        })
        .collect();
    // What the fitted columns must reproduce: the reference less the fixed lights.
    let target: Vec<[f64; 3]> = normals
        .iter()
        .zip(reference)
        .map(|(&n, e)| {
            let mut t = *e;
            if free_lights == 0 {
                for l in lights {
                    let li = l.irradiance(n);
                    for c in 0..3 {
                        t[c] -= li[c];
                    }
                }
            }
            t
        })
        .collect();
    let mut weights: Vec<f64> = truth.iter().map(|t| 1.0 / (t * t)).collect();
    let mut solution = None;
    for pass in 0..=fit.irls_passes {
        let Some(x) = weighted_least_squares(&rows, &target, &weights, unknowns) else {
            break;
        };
        if pass < fit.irls_passes {
            // L1 by IRLS: weight each normal by 1 / (E_ref^2 |rel|), |rel| floored so that
            // normals fitted exactly do not take all the weight.
            for (j, row) in rows.iter().enumerate() {
                let got: [f64; 3] =
                    std::array::from_fn(|c| row.iter().zip(&x).map(|(a, v)| a * v[c]).sum());
                let rel = ((luminance(got) - luminance(target[j])) / truth[j]).abs();
                weights[j] = 1.0 / (truth[j] * truth[j] * rel.max(1e-4));
            }
        }
        solution = Some(x);
    }
    let Some(x) = solution else {
        return fallback();
    };
    let mut coeffs = initial.coeffs().to_vec();
    for (k, v) in x.iter().take(9).enumerate() {
        coeffs[k] = *v;
    }
    let sh = ShCoefficients::new(initial.order(), coeffs)?;
    let mut fitted = lights.to_vec();
    for (l, v) in fitted.iter_mut().zip(&x[9..]) {
        l.power = *v;
    }
    Ok((sh, fitted))
}

/// `argmin sum_j w_j |rows_j . x - target_j|^2` per channel, by the normal equations in f64
/// (Cholesky); `None` when they are singular.
fn weighted_least_squares(
    rows: &[Vec<f64>],
    target: &[[f64; 3]],
    weights: &[f64],
    unknowns: usize,
) -> Option<Vec<[f64; 3]>> {
    let mut ata = vec![0.0; unknowns * unknowns];
    let mut atb = vec![[0.0; 3]; unknowns];
    for ((row, t), &w) in rows.iter().zip(target).zip(weights) {
        for i in 0..unknowns {
            let wi = w * row[i];
            for k in 0..unknowns {
                ata[i * unknowns + k] += wi * row[k];
            }
            for c in 0..3 {
                atb[i][c] += wi * t[c];
            }
        }
    }
    let l = cholesky(&ata, unknowns)?;
    Some(cholesky_solve(&l, unknowns, &atb))
}

/// Lower-triangular `L` with `L L^T = m` (row-major `n x n`), or `None` if `m` is not
/// positive definite to working precision.
fn cholesky(m: &[f64], n: usize) -> Option<Vec<f64>> {
    let mut l = vec![0.0; n * n];
    let scale = (0..n).map(|i| m[i * n + i]).fold(0.0, f64::max);
    for i in 0..n {
        for k in 0..=i {
            let s: f64 = (0..k).map(|j| l[i * n + j] * l[k * n + j]).sum();
            if i == k {
                let d = m[i * n + i] - s;
                if !(d > 1e-13 * scale) {
                    return None;
                }
                l[i * n + i] = d.sqrt();
            } else {
                l[i * n + k] = (m[i * n + k] - s) / l[k * n + k];
            }
        }
    }
    Some(l)
}

fn cholesky_solve(l: &[f64], n: usize, b: &[[f64; 3]]) -> Vec<[f64; 3]> {
    let mut y = vec![[0.0; 3]; n];
    for i in 0..n {
        for c in 0..3 {
            let s: f64 = (0..i).map(|j| l[i * n + j] * y[j][c]).sum();
            y[i][c] = (b[i][c] - s) / l[i * n + i];
        }
    }
    let mut x = vec![[0.0; 3]; n];
    for i in (0..n).rev() {
        for c in 0..3 {
            let s: f64 = (i + 1..n).map(|j| l[j * n + i] * x[j][c]).sum();
            x[i][c] = (y[i][c] - s) / l[i * n + i];
        }
    }
    x
}
