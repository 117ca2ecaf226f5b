//! [`LitSh`]: the residual SH9 and the lights of [`super::lights::extract_lights`] **fitted**
//! to the brute-force irradiance rather than projected (method and measured numbers:
//! [`super::lights`], "Fit").

use glam::{DVec3, Vec3};
use rayon::prelude::*;

use super::irradiance::RadianceSamples;
use super::lights::{ExtractedLight, LightOptions, extract_lights, luminance};
use super::sampling::fibonacci_sphere;
use super::sh::{ShCoefficients, ShError, cosine_factor, project_equirect, sh_basis_f64};
use shadeloom_assets::env::EquirectImage;

/// Residual SH9 plus extracted lights: the bake of `bake-sh --extract-lights N` and the CPU
/// reference of the `sh-lights` node.
#[derive(Clone, Debug, PartialEq)]
pub struct LitSh {
    /// Radiance coefficients (order 2, or the order asked of [`Self::bake_order`]) of the
    /// residual environment, fitted (see the module docs, "Fit").
    pub sh: ShCoefficients,
    /// The extracted lights (largest first), then the fitted lobes (`texels == 0`).
    pub lights: Vec<ExtractedLight>,
}

impl LitSh {
    /// Extracts up to `opts.max_lights` lights, fits the residual SH9 and the lights to the
    /// brute-force irradiance and fills the remaining light slots with fitted lobes.
    pub fn bake(env: &EquirectImage, opts: &LightOptions) -> Result<Self, ShError> {
        Self::bake_order(env, opts, 2)
    }

    /// [`Self::bake`] with the residual projected at `order` (band 3, which irradiance does
    /// not see, stays the projection's; orders below 2 are projected only).
    pub fn bake_order(
        env: &EquirectImage,
        opts: &LightOptions,
        order: usize,
    ) -> Result<Self, ShError> {
        let ex = extract_lights(env, opts);
        let projected = project_equirect(&ex.residual, order)?;
        if order < 2 {
            return Ok(Self {
                sh: projected,
                lights: ex.lights,
            });
        }
        let fit = FitOptions {
            max_lobes: opts.max_lights,
            ..FitOptions::default()
        };
        let (sh, lights) = fit_lit_sh(env, &projected, &ex.lights, &fit)?;
        Ok(Self { sh, lights })
    }

    /// The residual projected, the lights as extracted: what [`Self::bake`] did before the fit
    /// (kept for comparison).
    pub fn project(env: &EquirectImage, opts: &LightOptions) -> Result<Self, ShError> {
        let ex = extract_lights(env, opts);
        Ok(Self {
            sh: project_equirect(&ex.residual, 2)?,
            lights: ex.lights,
        })
    }

    /// `E(n) = SH9(n) + sum Phi_i max(0, n . s_i)` at world normal `n` (normalized here).
    pub fn irradiance(&self, n: Vec3) -> [f64; 3] {
        let n = n.as_dvec3().normalize_or(DVec3::Y);
        let mut e = self.sh.irradiance_f64(n);
        for l in &self.lights {
            let li = l.irradiance(n);
            for c in 0..3 {
                e[c] += li[c];
            }
        }
        e
    }
}

/// How [`fit_lit_sh`] fits.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FitOptions {
    /// Fibonacci normals the fit is made on.
    pub normals: usize,
    /// Iteratively reweighted passes after the weighted least-squares one, towards the least
    /// mean |relative error| (L1) rather than its square.
    pub irls_passes: usize,
    /// Move the light directions too (pattern search, the linear part solved at every step).
    pub optimize_directions: bool,
    /// Add fitted lobes (lights that are no region of the image) up to this many lights.
    pub max_lobes: usize,
    /// Rounds of (direction search, IRLS passes); from the second on the search runs on the
    /// IRLS weights, i.e. towards the L1 optimum.
    pub rounds: usize,
    /// What of the first (largest) extracted light, the sun a scene light may take over, the
    /// fit keeps.
    pub pin_sun: SunPin,
}

/// See [`FitOptions::pin_sun`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SunPin {
    /// Direction and power both fitted.
    Nothing,
    /// The extracted direction kept (a shadow cast from it is where the image's sun is).
    Direction,
    /// Direction and power kept.
    Whole,
}

impl Default for FitOptions {
    fn default() -> Self {
        Self {
            normals: 2503,
            irls_passes: 8,
            optimize_directions: true,
            max_lobes: 0,
            rounds: 2,
            pin_sun: SunPin::Direction,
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
/// `sh-eval`'s evaluation is unchanged) and each light's power to the brute-force irradiance
/// of `env` at `fit.normals` Fibonacci normals, minimizing the mean squared (then, by IRLS,
/// absolute) **relative** error of luminance. `initial` is the projected residual, the
/// fallback where the fit has nothing to work on (a black environment).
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

/// The data of one fit: rows of the SH columns, the reference and its luminance.
struct Fitter<'a> {
    normals: &'a [DVec3],
    /// The reference less the pinned light.
    target: Vec<[f64; 3]>,
    /// Luminance of the whole reference (what errors are relative to).
    truth: Vec<f64>,
    /// The first direction stays.
    fixed_first: bool,
    sh_rows: Vec<[f64; 9]>,
}

impl Fitter<'_> {
    fn row(&self, j: usize, dirs: &[DVec3]) -> Vec<f64> {
        let mut row = self.sh_rows[j].to_vec();
        row.extend(dirs.iter().map(|d| self.normals[j].dot(*d).max(0.0)));
        row
    }

    fn solve(&self, dirs: &[DVec3], weights: &[f64]) -> Option<Vec<[f64; 3]>> {
        let rows: Vec<Vec<f64>> = (0..self.normals.len()).map(|j| self.row(j, dirs)).collect();
        weighted_least_squares(&rows, &self.target, weights, 9 + dirs.len())
    }

    /// Relative luminance error at normal `j`.
    fn rel(&self, j: usize, dirs: &[DVec3], x: &[[f64; 3]]) -> f64 {
        let row = self.row(j, dirs);
        let got: [f64; 3] = std::array::from_fn(|c| row.iter().zip(x).map(|(a, v)| a * v[c]).sum());
        (luminance(got) - luminance(self.target[j])) / self.truth[j]
    }

    /// `sum w_j rel_j^2` of the best linear part for `dirs` (infinite when singular).
    fn loss(&self, dirs: &[DVec3], weights: &[f64]) -> f64 {
        let Some(x) = self.solve(dirs, weights) else {
            return f64::INFINITY;
        };
        (0..self.normals.len())
            .map(|j| weights[j] * self.truth[j] * self.truth[j] * self.rel(j, dirs, &x).powi(2))
            .sum()
    }

    /// Pattern search on each direction in turn (two tangent axes, both signs), step halved
    /// when nothing improves, from 4 degrees down to 0.02.
    fn optimize_directions(&self, dirs: &mut [DVec3], weights: &[f64]) {
        let mut best = self.loss(dirs, weights);
        let mut step = 4.0f64.to_radians();
        while step > 0.02f64.to_radians() {
            let mut improved = false;
            for i in usize::from(self.fixed_first)..dirs.len() {
                let (t, b) = dirs[i].any_orthonormal_pair();
                for delta in [t, -t, b, -b] {
                    let old = dirs[i];
                    dirs[i] = (old + delta * step.tan()).normalize();
                    let l = self.loss(dirs, weights);
                    if l < best {
                        best = l;
                        improved = true;
                    } else {
                        dirs[i] = old;
                    }
                }
            }
            if !improved {
                step *= 0.5;
            }
        }
    }

    /// The direction, among a coarse Fibonacci set, whose lobe added to `dirs` lowers the loss
    /// most.
    fn best_new_lobe(&self, dirs: &[DVec3], weights: &[f64]) -> Option<DVec3> {
        fibonacci_sphere(162)
            .into_par_iter()
            .map(|c| {
                let mut d = dirs.to_vec();
                d.push(c);
                (self.loss(&d, weights), c)
            })
            .filter(|(l, _)| l.is_finite())
            .min_by(|a, b| a.0.total_cmp(&b.0))
            .map(|(_, c)| c)
    }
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
    let (pinned, free) = match (fit.pin_sun, lights.split_first()) {
        (SunPin::Whole, Some((sun, rest))) => (Some(sun.clone()), rest),
        _ => (None, lights),
    };
    let fitter = Fitter {
        normals,
        target: normals
            .iter()
            .zip(reference)
            .map(|(&n, e)| {
                let p = pinned.as_ref().map_or([0.0; 3], |l| l.irradiance(n));
                std::array::from_fn(|c| e[c] - p[c])
            })
            .collect(),
        sh_rows: normals
            .iter()
            .map(|&n| {
                let b = sh_basis_f64(2, n);
                std::array::from_fn(|k| cosine_factor(k) * b[k])
            })
            .collect(),
        truth,
        fixed_first: fit.pin_sun == SunPin::Direction && !free.is_empty(),
    };
    let truth = &fitter.truth;
    let mut dirs: Vec<DVec3> = free.iter().map(|l| l.dir()).collect();
    let mut fitted = free.to_vec();
    let max_lobes = fit.max_lobes.saturating_sub(usize::from(pinned.is_some()));
    let mut weights: Vec<f64> = truth.iter().map(|t| 1.0 / (t * t)).collect();
    while dirs.len() < max_lobes {
        // Lobes only where the fit is short of the goal: an RMS relative error of 0.1% is
        // already a tenth of it (a constant sky gets none).
        let rms = (fitter.loss(&dirs, &weights) / truth.len() as f64).sqrt();
        if rms < 1e-3 {
            break;
        }
        let Some(d) = fitter.best_new_lobe(&dirs, &weights) else {
            break;
        };
        dirs.push(d);
        fitted.push(ExtractedLight {
            direction: d.to_array(),
            power: [0.0; 3],
            solid_angle: 0.0,
            angular_radius: 0.0,
            texels: 0,
        });
        if fit.optimize_directions {
            fitter.optimize_directions(&mut dirs, &weights);
        }
    }
    let mut solution = None;
    for _ in 0..fit.rounds.max(1) {
        if fit.optimize_directions {
            fitter.optimize_directions(&mut dirs, &weights);
        }
        for pass in 0..=fit.irls_passes {
            let Some(x) = fitter.solve(&dirs, &weights) else {
                break;
            };
            if pass < fit.irls_passes {
                // L1 by IRLS: weight each normal by 1 / (E_ref^2 |rel|), |rel| floored so
                // that normals fitted exactly do not take all the weight.
                for (j, w) in weights.iter_mut().enumerate() {
                    let rel = fitter.rel(j, &dirs, &x).abs();
                    *w = 1.0 / (truth[j] * truth[j] * rel.max(1e-4));
                }
            }
            solution = Some(x);
        }
    }
    let Some(x) = solution else {
        return fallback();
    };
    let mut coeffs = initial.coeffs().to_vec();
    for (k, v) in x.iter().take(9).enumerate() {
        coeffs[k] = *v;
    }
    let sh = ShCoefficients::new(initial.order(), coeffs)?;
    for ((l, v), d) in fitted.iter_mut().zip(&x[9..]).zip(&dirs) {
        l.power = *v;
        l.direction = d.to_array();
    }
    fitted.splice(0..0, pinned);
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
                if d.is_nan() || d <= 1e-13 * scale {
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::precompute::sh::ShCoefficients;

    fn light(direction: DVec3, power: [f64; 3]) -> ExtractedLight {
        ExtractedLight {
            direction: direction.to_array(),
            power,
            solid_angle: 0.0,
            angular_radius: 0.0,
            texels: 0,
        }
    }

    /// An irradiance that is exactly SH9 plus two lobes is recovered: the coefficients, the
    /// powers, and the second light's direction from a start 10 degrees off.
    #[test]
    fn an_exact_sh9_plus_lights_irradiance_is_recovered() {
        let coeffs: Vec<[f64; 3]> = (0..9)
            .map(|k| [1.0, 0.8, 0.6].map(|c| c * if k == 0 { 1.0 } else { 0.05 * k as f64 }))
            .collect();
        let sh = ShCoefficients::new(2, coeffs).expect("sh");
        let sun = light(DVec3::new(0.3, 0.8, 0.2).normalize(), [4.0, 3.5, 3.0]);
        let lamp = light(DVec3::new(-0.6, 0.1, 0.7).normalize(), [0.5, 0.6, 0.7]);
        let normals = fibonacci_sphere(1000);
        let reference: Vec<[f64; 3]> = normals
            .iter()
            .map(|&n| {
                let mut e = sh.irradiance_f64(n);
                for l in [&sun, &lamp] {
                    let li = l.irradiance(n);
                    for c in 0..3 {
                        e[c] += li[c];
                    }
                }
                e
            })
            .collect();
        let off = DVec3::from_array(lamp.direction)
            .lerp(DVec3::Y, 0.2)
            .normalize();
        let start = [light(sun.dir(), [1.0; 3]), light(off, [1.0; 3])];
        let zero = ShCoefficients::zero(2).expect("sh");
        let (got, lights) =
            fit_to_reference(&normals, &reference, &zero, &start, &FitOptions::default())
                .expect("fit");
        for (a, b) in got.coeffs().iter().zip(sh.coeffs()) {
            for c in 0..3 {
                assert!((a[c] - b[c]).abs() < 2e-3, "{a:?} {b:?}");
            }
        }
        assert_eq!(
            lights[0].direction, sun.direction,
            "the sun's direction is kept"
        );
        let moved = lights[1].dir().angle_between(lamp.dir()).to_degrees();
        assert!(moved < 0.1, "{moved}");
        for (l, want) in lights.iter().zip([&sun, &lamp]) {
            for c in 0..3 {
                assert!(
                    (l.power[c] - want.power[c]).abs() < 1e-2 * want.power[c],
                    "{l:?}"
                );
            }
        }
    }

    #[test]
    fn cholesky_solves_a_known_system() {
        // m = [[4, 2], [2, 3]], m x = b for x = (1, -2).
        let l = cholesky(&[4.0, 2.0, 2.0, 3.0], 2).expect("positive definite");
        let x = cholesky_solve(&l, 2, &[[0.0; 3], [-4.0; 3]]);
        assert!(
            (x[0][0] - 1.0).abs() < 1e-12 && (x[1][0] + 2.0).abs() < 1e-12,
            "{x:?}"
        );
        assert!(cholesky(&[1.0, 2.0, 2.0, 1.0], 2).is_none(), "indefinite");
    }
}
