//! Parallax UV error against the exact ray / height-field intersection: the one height field,
//! ray set and variant list that `parallax.rs`'s tests and the report both use.

use super::{BenchTexture, Measure, NodeSpec, Sweep, SweepError, Unit, VariantRow};
use crate::parallax_offset::ParallaxOffset;
use crate::parallax_offset::reference::{ground_truth, parallax_uv};
use glam::{DVec2, DVec3, Vec2, Vec3};

/// Height scale of the sweep (UV units per unit height).
pub const SCALE: f32 = 0.04;
/// Height bias of the sweep.
pub const BIAS: f32 = 0.02;
/// View angles from the normal, degrees.
pub const ANGLES: [f64; 6] = [0.0, 30.0, 60.0, 75.0, 85.0, 89.0];

/// A smooth analytic height field in \[0,1\] (a few bumps per UV period):
/// h = 0.5 + 0.25 sin(4 pi u + 0.3) + 0.25 sin(6 pi v).
pub fn height(p: DVec2) -> f64 {
    use std::f64::consts::TAU;
    0.5 + 0.25 * (TAU * 2.0 * p.x + 0.3).sin() + 0.25 * (TAU * 3.0 * p.y).sin()
}

/// [`height`] in f32, as the GPU would sample it.
pub fn height32(p: Vec2) -> f32 {
    height(p.as_dvec2()) as f32
}

/// The tangent-space view at `theta_deg` from the normal and azimuth `phi` (radians).
pub fn view_at(theta_deg: f64, phi: f64) -> DVec3 {
    let t = theta_deg.to_radians();
    DVec3::new(t.sin() * phi.cos(), t.sin() * phi.sin(), t.cos())
}

/// One eye ray: uv where it enters the surface plane, tangent-space view, exact hit uv.
pub type Ray = (Vec2, Vec3, DVec2);

/// Rays at `theta` degrees: an 8x8 uv grid times 8 azimuths, with their exact hit points.
pub fn rays(theta: f64) -> Vec<Ray> {
    let mut out = Vec::new();
    for i in 0..8 {
        for j in 0..8 {
            let uv = DVec2::new((i as f64 + 0.37) / 8.0, (j as f64 + 0.61) / 8.0);
            for a in 0..8 {
                let phi = (a as f64 + 0.25) * std::f64::consts::TAU / 8.0;
                let v = view_at(theta, phi);
                // theta < 90: every ray looks at the surface.
                if let Some(truth) = ground_truth(uv, v, SCALE as f64, BIAS as f64, &height) {
                    out.push((uv.as_vec2(), v.as_vec3(), truth));
                }
            }
        }
    }
    out
}

/// The rays of every angle of [`ANGLES`].
pub fn all_rays() -> Vec<Vec<Ray>> {
    ANGLES.iter().map(|t| rays(*t)).collect()
}

/// (mean, max) UV error of `node` per ray set (one per angle); a non-finite result counts as
/// an infinite error.
pub fn errors(node: &ParallaxOffset, all_rays: &[Vec<Ray>]) -> Vec<(f64, f64)> {
    all_rays
        .iter()
        .map(|rays| {
            let (mut sum, mut max) = (0.0f64, 0.0f64);
            for (uv, v, truth) in rays {
                let got = parallax_uv(node, *uv, *v, SCALE, BIAS, &height32);
                let e = if got.is_finite() {
                    (got.as_dvec2() - *truth).length()
                } else {
                    f64::INFINITY
                };
                sum += e;
                max = max.max(e);
            }
            (sum / rays.len().max(1) as f64, max)
        })
        .collect()
}

/// Every measured configuration, named as in the tables.
pub fn variants() -> Result<Vec<(String, ParallaxOffset)>, SweepError> {
    let mut c = vec![
        (
            "offset-limiting".to_string(),
            ParallaxOffset::offset_limiting(),
        ),
        ("kaneko".to_string(), ParallaxOffset::kaneko()),
    ];
    for n in [4, 8, 16] {
        c.push((format!("iterative {n}"), ParallaxOffset::iterative(n)?));
    }
    for n in [8, 32, 128] {
        c.push((format!("steep {n}"), ParallaxOffset::steep(n)?));
    }
    for (a, b) in [(4, 16), (8, 32), (16, 64)] {
        c.push((
            format!("occlusion {a}-{b}"),
            ParallaxOffset::occlusion(a, b)?,
        ));
    }
    for (a, b) in [(8, 4), (16, 6), (32, 8)] {
        c.push((format!("relief {a}+{b}"), ParallaxOffset::relief(a, b)?));
    }
    Ok(c)
}

/// Mean UV error at 60 and 75 degrees, max at 75 and 85 degrees, per variant.
pub fn sweep() -> Result<Sweep, SweepError> {
    let all_rays = all_rays();
    let angle = |deg: f64| ANGLES.iter().position(|a| *a == deg).unwrap_or(0);
    let picks = [(60.0, false), (75.0, false), (75.0, true), (85.0, true)];
    let measures: Vec<Measure> = picks
        .iter()
        .map(|&(deg, max)| {
            let what = if max { "max" } else { "mean" };
            Measure::new(format!("{what} err {deg}°"), Unit::Uv)
        })
        .collect();
    let textures = [BenchTexture::new("map", "@bricks_height", "2d")];
    let variants = variants()?
        .into_iter()
        .map(|(name, node)| {
            let e = errors(&node, &all_rays);
            let errors = picks
                .iter()
                .map(|&(deg, max)| {
                    let (mean, worst) = e[angle(deg)];
                    Some(if max { worst } else { mean }).filter(|x| x.is_finite())
                })
                .collect();
            VariantRow {
                variant: name,
                node: Some(NodeSpec::of(&node, &textures)),
                errors,
            }
        })
        .collect();
    Ok(Sweep::new(
        "parallax-offset",
        "parallax-offset",
        format!(
            "UV error against the exact ray / height-field intersection (scale {SCALE}, bias {BIAS}, \
             h = 0.5 + 0.25 sin(4πu + 0.3) + 0.25 sin(6πv), 512 rays per angle)."
        ),
        measures,
        variants,
    )
    .with_primary(1))
}
