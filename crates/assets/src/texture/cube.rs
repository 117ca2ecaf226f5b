//! Cube maps from texture data: six face images put together, and an equirect image
//! resampled to faces (the direction conventions are [`crate::env`]'s).

use super::{FACE_SUFFIXES, Texels, TextureData};
use crate::env::{CubeFace, cube_face_uv_to_dir, dir_to_equirect_uv};
use crate::error::TextureDataError;

impl TextureData {
    /// Six square faces of the same size and storage (+X, -X, +Y, -Y, +Z, -Z), base level only.
    pub fn cube_from_faces(faces: [TextureData; 6]) -> Result<Self, TextureDataError> {
        let first = &faces[0];
        let (size, srgb) = (first.width, first.srgb);
        let float = matches!(first.texels, Texels::Float(_));
        let mut u8s = Vec::new();
        let mut f32s = Vec::new();
        for (i, face) in faces.iter().enumerate() {
            if face.layers != 1 || face.width != size || face.height != size {
                return Err(TextureDataError::FaceSize {
                    face: FACE_SUFFIXES[i],
                    width: face.width,
                    height: face.height,
                    layers: face.layers,
                    size,
                });
            }
            let range = face.level_range(0, 0);
            match (&face.texels, float) {
                (Texels::Unorm8(v), false) => u8s.extend_from_slice(&v[range]),
                (Texels::Float(v), true) => f32s.extend_from_slice(&v[range]),
                _ => {
                    return Err(TextureDataError::FaceStorage {
                        face: FACE_SUFFIXES[i],
                    });
                }
            }
        }
        let texels = if float {
            Texels::Float(f32s)
        } else {
            Texels::Unorm8(u8s)
        };
        Self::new(size, size, 6, 1, srgb, texels)
    }

    /// Bilinear lookup of level 0 of a 2D texture at equirect coordinates (u wraps, v clamps),
    /// linear light.
    fn sample_equirect(&self, u: f32, v: f32) -> [f32; 4] {
        let (w, h) = (self.width as i64, self.height as i64);
        let x = u * w as f32 - 0.5;
        let y = (v * h as f32 - 0.5).clamp(0.0, (h - 1) as f32);
        let (x0, y0) = (x.floor(), y.floor());
        let (fx, fy) = (x - x0, y - y0);
        let (x0, y0) = (x0 as i64, y0 as i64);
        let at = |xi: i64, yi: i64| {
            let xi = xi.rem_euclid(w) as u32;
            let yi = yi.clamp(0, h - 1) as u32;
            self.texel_linear(0, 0, xi, yi)
        };
        let (a, b, c, d) = (
            at(x0, y0),
            at(x0 + 1, y0),
            at(x0, y0 + 1),
            at(x0 + 1, y0 + 1),
        );
        let mut out = [0.0; 4];
        for i in 0..4 {
            let top = a[i] + (b[i] - a[i]) * fx;
            let bottom = c[i] + (d[i] - c[i]) * fx;
            out[i] = top + (bottom - top) * fy;
        }
        out
    }

    /// Resamples level 0 of an equirect 2D texture to a float cube of `face_size` (bilinear,
    /// 2 x 2 supersampled per face texel), without mips.
    pub fn equirect_to_cube(&self, face_size: u32) -> Result<TextureData, TextureDataError> {
        if self.layers != 1 {
            return Err(TextureDataError::NotEquirect {
                layers: self.layers,
            });
        }
        let n = face_size.max(1);
        let mut out = Vec::with_capacity((n * n * 6 * 4) as usize);
        for face in 0..6 {
            for j in 0..n {
                for i in 0..n {
                    let mut acc = [0.0f32; 4];
                    for (dx, dy) in [(0.25, 0.25), (0.75, 0.25), (0.25, 0.75), (0.75, 0.75)] {
                        let s = (i as f32 + dx) / n as f32;
                        let t = (j as f32 + dy) / n as f32;
                        // The mappings' one home is the precompute module (SPEC table).
                        let d = cube_face_uv_to_dir(CubeFace::ALL[face], s, t).normalize();
                        let uv = dir_to_equirect_uv(d);
                        let c = self.sample_equirect(uv.x, uv.y);
                        for k in 0..4 {
                            acc[k] += c[k] * 0.25;
                        }
                    }
                    out.extend(acc);
                }
            }
        }
        TextureData::new(n, n, 6, 1, false, Texels::Float(out))
    }
}
