//! Box-filtered mip chains (2x2 average, clamped at odd edges; sRGB data averaged in linear
//! light, level 0 copied verbatim so 8-bit data is not re-quantized).

use super::{Texels, TextureData, full_mip_count, linear_to_srgb8, mip_extent};

impl TextureData {
    /// Replaces the mip chain by a full box-filtered chain generated from level 0.
    pub fn with_mips(self) -> Self {
        let levels = full_mip_count(self.width, self.height);
        if self.layers == 1 && self.is_float() {
            return self.float_2d_with_mips(levels);
        }
        let mut out_u8 = Vec::new();
        let mut out_f32 = Vec::new();
        for layer in 0..self.layers {
            let mut current: Vec<[f32; 4]> = (0..self.height)
                .flat_map(|y| (0..self.width).map(move |x| (x, y)))
                .map(|(x, y)| self.texel_linear(layer, 0, x, y))
                .collect();
            for level in 0..levels {
                let (w, h) = (
                    mip_extent(self.width, level),
                    mip_extent(self.height, level),
                );
                if level > 0 {
                    let (pw, ph) = (
                        mip_extent(self.width, level - 1),
                        mip_extent(self.height, level - 1),
                    );
                    current = downsample(&current, pw, ph, w, h);
                }
                if level == 0 {
                    // Level 0 is copied verbatim so that 8-bit data is not re-quantized.
                    let r = self.level_range(layer, 0);
                    match &self.texels {
                        Texels::Unorm8(v) => out_u8.extend_from_slice(&v[r]),
                        Texels::Float(v) => out_f32.extend_from_slice(&v[r]),
                    }
                    continue;
                }
                match &self.texels {
                    Texels::Unorm8(_) => {
                        for px in &current {
                            for (i, c) in px.iter().enumerate() {
                                out_u8.push(if self.srgb && i < 3 {
                                    linear_to_srgb8(*c)
                                } else {
                                    (c.clamp(0.0, 1.0) * 255.0).round() as u8
                                });
                            }
                        }
                    }
                    Texels::Float(_) => out_f32.extend(current.iter().flatten()),
                }
            }
        }
        let texels = match self.texels {
            Texels::Unorm8(_) => Texels::Unorm8(out_u8),
            Texels::Float(_) => Texels::Float(out_f32),
        };
        TextureData {
            mip_levels: levels,
            texels,
            ..self
        }
    }

    /// [`Self::with_mips`] of a float 2D texture, in place: level 0 stays where it is (the
    /// vector grows once to the chain's size) and each level is filtered from the one before
    /// it, so an 8192 x 4096 environment costs its chain and a quarter level, not three
    /// full-size copies. Same values as the general path.
    fn float_2d_with_mips(self, levels: u32) -> Self {
        let Texels::Float(mut v) = self.texels else {
            unreachable!("called for float texels only")
        };
        let base = self.width as usize * self.height as usize * 4;
        v.truncate(base);
        v.reserve_exact(Self::expected_len(self.width, self.height, 1, levels) - base);
        let mut start = 0;
        for level in 1..levels {
            let (pw, ph) = (
                mip_extent(self.width, level - 1),
                mip_extent(self.height, level - 1),
            );
            let (w, h) = (
                mip_extent(self.width, level),
                mip_extent(self.height, level),
            );
            let len = pw as usize * ph as usize * 4;
            let next = downsample_flat(&v[start..start + len], pw, ph, w, h);
            start += len;
            v.extend_from_slice(&next);
        }
        TextureData {
            mip_levels: levels,
            texels: Texels::Float(v),
            ..self
        }
    }
}

/// [`downsample`] of RGBA texels stored flat (the same sums in the same order).
fn downsample_flat(src: &[f32], sw: u32, sh: u32, dw: u32, dh: u32) -> Vec<f32> {
    let mut out = Vec::with_capacity((dw * dh * 4) as usize);
    for y in 0..dh {
        for x in 0..dw {
            let mut acc = [0.0f32; 4];
            let xs = [(2 * x).min(sw - 1), (2 * x + 1).min(sw - 1)];
            let ys = [(2 * y).min(sh - 1), (2 * y + 1).min(sh - 1)];
            for yy in ys {
                for xx in xs {
                    let i = (yy * sw + xx) as usize * 4;
                    for k in 0..4 {
                        acc[k] += src[i + k] * 0.25;
                    }
                }
            }
            out.extend(acc);
        }
    }
    out
}

fn downsample(src: &[[f32; 4]], sw: u32, sh: u32, dw: u32, dh: u32) -> Vec<[f32; 4]> {
    downsample_flat(bytemuck::cast_slice(src), sw, sh, dw, dh)
        .chunks_exact(4)
        .map(|c| [c[0], c[1], c[2], c[3]])
        .collect()
}
