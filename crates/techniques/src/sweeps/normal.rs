//! Perturb-normal: the world normal of each frame (vertex tangents, cotangent frame) and
//! texel encoding against the analytic normal of a height field, the one test surface that
//! `normal.rs`'s tests and the report share.

use super::{BenchTexture, NodeSpec, Sweep, SweepError, Unit, VariantRow, angle_deg};
use crate::perturb_normal::reference::{cotangent_frame, decode, encode_unorm8, vertex_frame};
use crate::perturb_normal::{Encoding, PerturbNormal};
use glam::{Mat3, Quat, Vec2, Vec3};
use shadeloom_core::Options;
use shadeloom_core::declare::DeclaredNode;

/// The test height field, in UV units: h = A sin(k u) sin(k v).
pub const A: f32 = 0.04;
pub const K: f32 = std::f32::consts::TAU * 3.0;

/// Tangent-space normal of z = h(u, v): normalize(-dh/du, -dh/dv, 1).
pub fn height_normal(u: f32, v: f32) -> Vec3 {
    let dhdu = A * K * (K * u).cos() * (K * v).sin();
    let dhdv = A * K * (K * u).sin() * (K * v).cos();
    Vec3::new(-dhdu, -dhdv, 1.0).normalize()
}

/// A 41 x 41 grid over one UV period (offset off the texel-aligned zeros).
pub fn samples() -> impl Iterator<Item = (f32, f32)> {
    (0..41).flat_map(|i| (0..41).map(move |j| (i as f32 / 40.0, j as f32 / 40.0 + 0.003)))
}

/// An arbitrary orientation of the surface, so the measure does not live in the XY plane.
pub fn orientation() -> Mat3 {
    Mat3::from_quat(Quat::from_axis_angle(
        Vec3::new(0.3, -0.8, 0.5).normalize(),
        1.1,
    ))
}

/// How the texels of a height-field measure are stored.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FrameCase {
    pub encoding: Encoding,
    /// 8-bit texels (rounded) instead of exact ones.
    pub quantize: bool,
    /// The cotangent frame (screen derivatives) instead of vertex tangents.
    pub cotangent: bool,
    /// The mesh mirrors u (tangent w = -1).
    pub mirrored: bool,
}

/// Max angle (degrees) of the perturbed world normal from the analytic normal of the height
/// field over [`samples`]; `None` if a result is not finite.
pub fn height_field_error(case: FrameCase) -> Option<f64> {
    let r = orientation();
    let (x_axis, y_axis, n) = (r * Vec3::X, r * Vec3::Y, r * Vec3::Z);
    let mut worst = 0.0f64;
    for (x, y) in samples() {
        // World surface coordinates (x, y); mirrored meshes map u = -x.
        let (u, sign) = if case.mirrored { (-x, -1.0) } else { (x, 1.0) };
        let n_tex = height_normal(u, y);
        let stored = match case.encoding {
            Encoding::DirectX | Encoding::TwoChannelDirectX => {
                Vec3::new(n_tex.x, -n_tex.y, n_tex.z)
            }
            _ => n_tex,
        };
        let texel = if case.quantize {
            encode_unorm8(stored)
        } else {
            stored * 0.5 + Vec3::splat(0.5)
        };
        let n_ts = decode(texel, case.encoding, 1.0);
        let got = if case.cotangent {
            // A screen whose pixel steps move (0.7, 0.2) and (-0.3, 0.9) surface units * 1e-3.
            let (ex, ey) = (Vec2::new(0.7, 0.2) * 1e-3, Vec2::new(-0.3, 0.9) * 1e-3);
            let dp1 = x_axis * ex.x + y_axis * ex.y;
            let dp2 = x_axis * ey.x + y_axis * ey.y;
            // v runs against y: B = -dP/dv is +y, the image's up (top-left UV origin).
            let duv1 = Vec2::new(sign * ex.x, -ex.y);
            let duv2 = Vec2::new(sign * ey.x, -ey.y);
            cotangent_frame(n_ts, n, dp1, dp2, duv1, duv2)
        } else {
            // dP/du: the world direction of increasing u.
            vertex_frame(n_ts, n, (x_axis * sign).extend(sign))
        };
        // Analytic world normal of the world height field h_w(x, y) = h(u(x), y).
        let dhw_dx = sign * -n_tex.x / n_tex.z;
        let dhw_dy = -n_tex.y / n_tex.z;
        let want = (-dhw_dx * x_axis - dhw_dy * y_axis + n).normalize();
        if !got.is_finite() {
            return None;
        }
        worst = worst.max(angle_deg(got, want));
    }
    Some(worst)
}

/// Max angle (degrees) between a unit normal and its 8-bit encode -> decode, over 4096
/// normals within 87° of +Z.
pub fn quantization_error(encoding: Encoding) -> f64 {
    let mut max = 0.0f64;
    for k in 0..4096 {
        let z = 0.05 + 0.95 * (k as f32 + 0.5) / 4096.0;
        let phi = k as f32 * 2.399963;
        let r = (1.0 - z * z).sqrt();
        let n = Vec3::new(r * phi.cos(), r * phi.sin(), z);
        let stored = match encoding {
            Encoding::DirectX | Encoding::TwoChannelDirectX => Vec3::new(n.x, -n.y, n.z),
            _ => n,
        };
        let decoded = decode(encode_unorm8(stored), encoding, 1.0);
        max = max.max(angle_deg(decoded, n));
    }
    max
}

pub fn sweep() -> Result<Sweep, SweepError> {
    let textures = [BenchTexture::new("map", "@bricks_normal", "2d")];
    let mut variants = Vec::new();
    for encoding in Encoding::ALL {
        for (frame, cotangent) in [("vertex", false), ("cotangent", true)] {
            let node = PerturbNormal::from_options(
                &Options::new()
                    .with("encoding", encoding.name())
                    .with("frame", frame),
            )?;
            let case = |quantize, mirrored| FrameCase {
                encoding,
                quantize,
                cotangent,
                mirrored,
            };
            variants.push(VariantRow {
                variant: format!("{} / {frame}", encoding.name()),
                node: Some(NodeSpec::of(&node, &textures)),
                errors: vec![
                    height_field_error(case(true, false)),
                    height_field_error(case(true, true)),
                    height_field_error(case(false, false)),
                    Some(quantization_error(encoding)),
                ],
            });
        }
    }
    Ok(Sweep::new(
        "perturb-normal",
        "perturb-normal",
        format!(
            "Angle of the perturbed world normal from the analytic normal of the height field \
             h = {A} sin(6πu) sin(6πv) on a tilted plane (41x41 samples; the cotangent frame from \
             screen derivatives), with 8-bit or exact texels and a mirrored mesh; and the 8-bit \
             encode/decode round trip of 4096 normals within 87° of +Z."
        ),
        [
            ("max err 8-bit", Unit::Degrees),
            ("max err 8-bit, mirrored", Unit::Degrees),
            ("max err exact texels", Unit::Degrees),
            ("8-bit round trip max", Unit::Degrees),
        ],
        variants,
    ))
}
