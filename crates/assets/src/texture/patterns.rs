//! The generated `@` patterns (deterministic, tileable; see the list in [`super`]).

use super::{Texels, TextureData};

/// The generated `@` patterns (see the module docs).
pub const PATTERNS: [&str; 8] = [
    "@checker",
    "@white",
    "@black",
    "@flat_normal",
    "@bricks_albedo",
    "@bricks_normal",
    "@bricks_height",
    "@uv",
];

fn hash(mut x: u32) -> u32 {
    x ^= x >> 16;
    x = x.wrapping_mul(0x7feb_352d);
    x ^= x >> 15;
    x = x.wrapping_mul(0x846c_a68b);
    x ^= x >> 16;
    x
}

const BRICK_SIZE: u32 = 256;
const BRICK_W: u32 = 128;
const BRICK_H: u32 = 32;
const MORTAR: f32 = 4.0;
const BEVEL: f32 = 6.0;

/// Brick id and height at texel (x, y) of the brick pattern.
fn brick_at(x: u32, y: u32) -> (u32, f32) {
    let row = y / BRICK_H;
    let shift = if row % 2 == 1 { BRICK_W / 2 } else { 0 };
    let xs = (x + shift) % BRICK_SIZE;
    let col = xs / BRICK_W;
    // Distance to the brick's edge, measured from texel centres; mortar straddles the seams.
    let lx = (xs % BRICK_W) as f32 + 0.5;
    let ly = (y % BRICK_H) as f32 + 0.5;
    let edge = lx.min(BRICK_W as f32 - lx).min(ly).min(BRICK_H as f32 - ly);
    let h = ((edge - MORTAR * 0.5) / BEVEL).clamp(0.0, 1.0);
    (row * 2 + col, h)
}

/// A generated pattern by its `@` name (see the module docs); `None` for unknown names. The
/// result carries a full mip chain; `srgb` sets how the 8-bit data is interpreted.
pub fn pattern(name: &str, srgb: bool) -> Option<TextureData> {
    let n = BRICK_SIZE;
    let generate = |f: &dyn Fn(u32, u32) -> [u8; 4], size: u32| {
        let mut v = Vec::with_capacity((size * size * 4) as usize);
        for y in 0..size {
            for x in 0..size {
                v.extend(f(x, y));
            }
        }
        TextureData {
            width: size,
            height: size,
            layers: 1,
            mip_levels: 1,
            srgb,
            texels: Texels::Unorm8(v),
        }
        .with_mips()
    };
    let data = match name {
        "@checker" => generate(
            &|x, y| {
                let light = ((x / 32) + (y / 32)) % 2 == 0;
                let c = if light { 204 } else { 51 };
                [c, c, c, 255]
            },
            n,
        ),
        "@white" => generate(&|_, _| [255, 255, 255, 255], 4),
        "@black" => generate(&|_, _| [0, 0, 0, 255], 4),
        "@flat_normal" => generate(&|_, _| [128, 128, 255, 255], 4),
        "@uv" => generate(
            &|x, y| {
                let c = |i: u32| ((i as f32 + 0.5) / n as f32 * 255.0).round() as u8;
                [c(x), c(y), 0, 255]
            },
            n,
        ),
        "@bricks_height" => generate(
            &|x, y| {
                let h = (brick_at(x, y).1 * 255.0).round() as u8;
                [h, h, h, 255]
            },
            n,
        ),
        "@bricks_normal" => generate(
            &|x, y| {
                let h = |x: i64, y: i64| {
                    brick_at(x.rem_euclid(n as i64) as u32, y.rem_euclid(n as i64) as u32).1
                };
                let (xi, yi) = (x as i64, y as i64);
                let strength = 4.0;
                let dhdx = (h(xi + 1, yi) - h(xi - 1, yi)) * 0.5;
                let dhdy = (h(xi, yi + 1) - h(xi, yi - 1)) * 0.5;
                // Rows grow downwards while tangent-space +Y is up, hence +dhdy.
                let v = [-strength * dhdx, strength * dhdy, 1.0f32];
                let len = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
                let enc = |c: f32| ((c / len * 0.5 + 0.5) * 255.0).round() as u8;
                [enc(v[0]), enc(v[1]), enc(v[2]), 255]
            },
            n,
        ),
        "@bricks_albedo" => generate(
            &|x, y| {
                let (id, h) = brick_at(x, y);
                let r = hash(id.wrapping_add(17));
                let tint = (r & 0xff) as f32 / 255.0 * 0.25 - 0.125;
                let speck = (hash(x * 977 + y * 131) & 0x1f) as f32 / 31.0 * 0.06;
                let brick = [0.62 + tint, 0.25 + tint * 0.5, 0.17 + tint * 0.3];
                let mortar = [0.55, 0.54, 0.5];
                let t = (h * 3.0).clamp(0.0, 1.0);
                let c = |i: usize| {
                    // Colours are chosen in sRGB-encoded units, as a painter would.
                    let enc = mortar[i] + (brick[i] - mortar[i]) * t + speck - 0.03;
                    (enc.clamp(0.0, 1.0) * 255.0).round() as u8
                };
                [c(0), c(1), c(2), 255]
            },
            n,
        ),
        _ => return None,
    };
    Some(data)
}
