//! How far a diffuse-IBL variant is from the brute-force irradiance, and the variants compared.
//!
//! The reference is [`RadianceSamples::irradiance`] (every texel of the same image, weighted by
//! its exact solid angle and the clamped cosine) at Fibonacci normals; errors are of luminance
//! ([`luminance`]). Reported per variant: the mean and max of `|E - E_ref| / E_ref` over the
//! normals, sMAPE (`mean 2 |E - E_ref| / (|E| + |E_ref|)`, bounded by 2, so dark back-facing
//! normals cannot dominate) and the count of normals where the variant's E is negative.

use glam::Vec3;
use rayon::prelude::*;
use serde::Serialize;

use super::irradiance::{RadianceSamples, irradiance_cube_brute_force};
use super::lights::{LightOptions, luminance};
use super::lights_fit::LitSh;
use super::sampling::fibonacci_sphere;
use super::sh::{ShError, WindowMode, choose_window, project_equirect};
use shadeloom_assets::env::EquirectImage;

/// Error of one variant over a set of normals.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct IrradianceError {
    pub normals: usize,
    pub mean_rel: f64,
    pub smape: f64,
    pub max_rel: f64,
    /// Normals where the variant's irradiance (luminance) is below 0.
    pub negative: usize,
}

/// Brute-force irradiance luminance of `env` at `n` Fibonacci normals.
pub fn reference_irradiance(env: &EquirectImage, n: usize) -> Vec<(Vec3, f64)> {
    let samples = RadianceSamples::from_equirect(env);
    fibonacci_sphere(n)
        .into_par_iter()
        .map(|d| {
            let d = d.as_vec3();
            (d, luminance(samples.irradiance(d)))
        })
        .collect()
}

/// Compares `eval` (RGB irradiance at a unit normal) with the reference.
pub fn irradiance_error(
    reference: &[(Vec3, f64)],
    eval: impl Fn(Vec3) -> [f64; 3],
) -> IrradianceError {
    let mut e = IrradianceError {
        normals: reference.len(),
        mean_rel: 0.0,
        smape: 0.0,
        max_rel: 0.0,
        negative: 0,
    };
    for &(n, truth) in reference {
        let got = luminance(eval(n));
        let d = (got - truth).abs();
        let rel = d / truth.max(f64::MIN_POSITIVE);
        e.mean_rel += rel;
        e.max_rel = e.max_rel.max(rel);
        let denom = got.abs() + truth.abs();
        e.smape += if denom > 0.0 { 2.0 * d / denom } else { 0.0 };
        e.negative += usize::from(got < 0.0);
    }
    let count = reference.len().max(1) as f64;
    e.mean_rel /= count;
    e.smape /= count;
    e
}

/// One measured variant of diffuse IBL on one environment.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct DiffuseVariantRow {
    /// `sh-l1`, `sh-l2`, `sh-l2-hann`, `sh-l2-lights-N` (N = 4, 6), `irradiance-cube-K`.
    pub variant: String,
    /// Floats the shader reads: uniform floats (rgb per coefficient or light) or cube texels
    /// x 3 channels.
    pub stored_floats: usize,
    /// Texture fetches per pixel.
    pub fetches: u32,
    pub error: IrradianceError,
}

/// Light count of the cheaper `sh-l2-lights` row (next to `opts.max_lights`): 4 lights cost
/// 1.18 x the SPIR-V of SH9, 6 lights 1.28 x.
pub const LIGHTS_CHEAP: usize = 4;

/// Cube sizes of the irradiance-map variants.
pub const CUBE_SIZES: [usize; 3] = [8, 16, 32];

/// The diffuse variants on `env` against its brute-force irradiance at `normals` Fibonacci
/// normals: SH L1, SH L2, SH L2 Hann-windowed (width 3), SH L2 + [`LIGHTS_CHEAP`] and
/// `opts.max_lights` lights ([`LitSh::bake`]: extracted and fitted), and brute-force irradiance cubes of [`CUBE_SIZES`] sampled bilinearly
/// (seamless across faces, as the GPU filters).
pub fn diffuse_variant_rows(
    env: &EquirectImage,
    normals: usize,
    opts: &LightOptions,
) -> Result<Vec<DiffuseVariantRow>, ShError> {
    let reference = reference_irradiance(env, normals);
    let sh = project_equirect(env, 2)?;
    let l1 = project_equirect(env, 1)?;
    let hann = sh.windowed(choose_window(&sh, WindowMode::Hann));
    let row = |variant: String, stored_floats: usize, fetches: u32, error| DiffuseVariantRow {
        variant,
        stored_floats,
        fetches,
        error,
    };
    let mut rows = vec![
        row(
            "sh-l1".into(),
            4 * 3,
            0,
            irradiance_error(&reference, |n| l1.irradiance(n)),
        ),
        row(
            "sh-l2".into(),
            9 * 3,
            0,
            irradiance_error(&reference, |n| sh.irradiance(n)),
        ),
        row(
            "sh-l2-hann".into(),
            9 * 3,
            0,
            irradiance_error(&reference, |n| hann.irradiance(n)),
        ),
    ];
    let mut light_counts = vec![LIGHTS_CHEAP, opts.max_lights];
    light_counts.dedup();
    for max_lights in light_counts {
        let lit = LitSh::bake(
            env,
            &LightOptions {
                max_lights,
                ..*opts
            },
        )?;
        rows.push(row(
            format!("sh-l2-lights-{max_lights}"),
            9 * 3 + 6 * lit.lights.len(),
            0,
            irradiance_error(&reference, |n| lit.irradiance(n)),
        ));
    }
    for size in CUBE_SIZES {
        let cube = irradiance_cube_brute_force(env, size, false);
        rows.push(row(
            format!("irradiance-cube-{size}"),
            6 * size * size * 3,
            1,
            irradiance_error(&reference, |n| cube.sample_bilinear(n).map(f64::from)),
        ));
    }
    Ok(rows)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::precompute::bundled::{HDRIS, hdri};
    use std::f64::consts::PI;

    #[test]
    fn error_measures_match_hand_computed_values() {
        let reference = [(Vec3::X, 1.0), (Vec3::Y, 2.0), (Vec3::Z, 4.0)];
        // +10%, exact, -150% (negative).
        let e = irradiance_error(&reference, |n| {
            let v = if n == Vec3::X {
                1.1
            } else if n == Vec3::Y {
                2.0
            } else {
                -2.0
            };
            [v; 3]
        });
        assert_eq!(e.normals, 3);
        assert!(
            (e.mean_rel - (0.1 + 0.0 + 1.5) / 3.0).abs() < 1e-12,
            "{e:?}"
        );
        assert!((e.max_rel - 1.5).abs() < 1e-12);
        let smape = (2.0 * 0.1 / 2.1 + 0.0 + 2.0 * 6.0 / 6.0) / 3.0;
        assert!((e.smape - smape).abs() < 1e-12, "{e:?}");
        assert_eq!(e.negative, 1);
    }

    /// The section-3 comparison on the eight bundled HDRIs (printed with `--nocapture`; the
    /// report's variant table is built from these rows).
    #[test]
    fn variant_rows_on_the_bundled_hdris() {
        let tables: Vec<(&str, Vec<DiffuseVariantRow>)> = HDRIS
            .par_iter()
            .map(|&name| {
                let env = hdri(name);
                let rows = diffuse_variant_rows(&env, 400, &LightOptions::default()).expect("rows");
                (name, rows)
            })
            .collect();
        println!(
            "\ndiffuse variants vs brute force (256x128, 400 normals): mean / sMAPE / max / negatives"
        );
        for (name, rows) in &tables {
            for r in rows {
                println!(
                    "{name:<10} {:<20} {:>6} floats {} fetch | {:>7.2}% {:>7.2}% {:>8.2}% {:>3}",
                    r.variant,
                    r.stored_floats,
                    r.fetches,
                    100.0 * r.error.mean_rel,
                    100.0 * r.error.smape,
                    100.0 * r.error.max_rel,
                    r.error.negative
                );
            }
            let mean = |v: &str| {
                rows.iter()
                    .find(|r| r.variant == v)
                    .map(|r| r.error.mean_rel)
                    .expect("variant")
            };
            // Finer cubes converge on the reference; the lights never cost accuracy; the Hann
            // window never rings negative.
            assert!(
                mean("irradiance-cube-32") < mean("irradiance-cube-8"),
                "{name}"
            );
            assert!(mean("irradiance-cube-32") < 0.01, "{name}");
            assert!(mean("sh-l2-lights-4") <= mean("sh-l2") + 1e-3, "{name}");
            // The goal: 1% mean on every bundled HDRI, never negative.
            assert!(mean("sh-l2-lights-6") <= 0.01, "{name}");
            assert!(mean("sh-l2-lights-6") <= mean("sh-l2-lights-4"), "{name}");
            assert!(mean("sh-l2") < mean("sh-l1"), "{name}");
            assert!(
                rows.iter()
                    .all(|r| r.variant != "sh-l2-hann" || r.error.negative == 0)
            );
        }
    }

    #[test]
    fn variant_rows_are_exact_on_a_constant_sky_and_serialize() {
        let env = EquirectImage::from_fn(64, 32, |_| [1.0; 3]);
        let rows = diffuse_variant_rows(&env, 50, &LightOptions::default()).expect("rows");
        let names: Vec<&str> = rows.iter().map(|r| r.variant.as_str()).collect();
        assert_eq!(
            names,
            [
                "sh-l1",
                "sh-l2",
                "sh-l2-hann",
                "sh-l2-lights-4",
                "sh-l2-lights-6",
                "irradiance-cube-8",
                "irradiance-cube-16",
                "irradiance-cube-32"
            ]
        );
        for r in &rows {
            // 64 x 32 texels against 50 normals: the discretization alone is ~2e-4.
            assert!(r.error.mean_rel < 1e-3 && r.error.negative == 0, "{r:?}");
        }
        // A constant sky: no light is found and SH9 alone fits it (RMS far below 0.1%), so no
        // lobe is added: the lit variants store only the SH.
        assert_eq!((rows[3].stored_floats, rows[4].stored_floats), (27, 27));
        let json = serde_json::to_value(&rows).expect("serialize");
        assert_eq!(json[5]["variant"], "irradiance-cube-8");
        assert_eq!(json[5]["stored_floats"], 8 * 8 * 6 * 3);
        assert!(json[1]["error"]["mean_rel"].is_number());
        let reference = reference_irradiance(&env, 10);
        assert!(reference.iter().all(|(_, e)| (e - PI).abs() < 5e-3 * PI));
    }
}
