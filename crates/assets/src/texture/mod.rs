//! CPU texture data: [`TextureData`] and its texel storage, with the work split by what it
//! does: [`load`] (PNG / JPEG / Radiance HDR / OpenEXR / six cube faces), [`container`]
//! (reading DDS / KTX2), [`encode`] (writing DDS / KTX2), [`mips`] (box-filtered chains),
//! [`cube`] (cube faces, equirect -> cube resampling) and [`patterns`] (the generated `@`
//! sources). Nothing here touches the GPU: the wgpu back end uploads what these build.
//!
//! # Supported files
//!
//! | file | read as |
//! |---|---|
//! | `.png`, `.jpg`, `.jpeg` (8-bit) | RGBA8, sRGB or linear as the binding's `color_space` says |
//! | 16-bit `.png` | RGBA8 when `srgb`; float when `linear` (keeps height-map precision) |
//! | `.hdr`, `.exr` | RGBA float (always linear; `color_space` is ignored) |
//! | `.dds` | uncompressed RGBA8 / BGRA8 / RGBA16F / RGBA32F (DXGI or legacy D3D header), 2D or cube, with mips |
//! | `.ktx2` | `R8G8B8A8_UNORM` / `_SRGB`, `R16G16B16A16_SFLOAT`, `R32G32B32A32_SFLOAT`, 2D or cube, with mips, no supercompression |
//!
//! Block-compressed (BC / ETC / ASTC) and supercompressed files are rejected with
//! [`TextureError::Unsupported`]. For a cube binding the source may also be an equirect image
//! (width = 2 x height, resampled to faces of `width / 4`) or six face files named by a
//! `{face}` placeholder, e.g. `sky_{face}.png` with `{face}` in `px nx py ny pz nz`.
//!
//! # Conventions
//!
//! * Layout: RGBA, rows top first, layer-major (`layer 0: mip 0, 1, ..; layer 1: ..`) as in DDS.
//! * Cube faces in the order +X, -X, +Y, -Y, +Z, -Z with the SPEC sc/tc/ma table (Vulkan /
//!   WebGPU); `t = 0` is the top row of each face.
//! * Equirect: `u = 0.5 + atan2(d.z, d.x) / 2 pi`, `v = 0.5 - asin(d.y) / pi` ([`crate::env`]'s
//!   convention; `v = 0` is the top row and looks at +Y, the image centre looks at +X).
//! * Mips are box filtered (2x2 average, clamped at odd edges), sRGB data averaged in linear
//!   light.
//!
//! # Generated patterns (`@` sources, deterministic, tileable, 256 x 256 with mips)
//!
//! * `@checker`: 8 x 8 squares of sRGB 204 and 51 (linear ~0.60 and ~0.033), top-left light.
//! * `@white`: all 255 (a 4 x 4 texture).
//! * `@black`: RGB 0, alpha 255 (4 x 4).
//! * `@flat_normal`: (128, 128, 255), the tangent-space normal (0, 0, 1) up to 8-bit rounding.
//! * `@bricks_height`: 8 rows of 2 bricks (128 x 32 px, half-brick offset on odd rows), 4 px
//!   mortar at height 0, brick faces at 1 with a 6 px linear bevel; in R, G and B.
//! * `@bricks_normal`: the tangent-space normal of `@bricks_height` (central differences,
//!   strength 4, green up: +Y of tangent space is the image's up, i.e. towards smaller rows).
//! * `@bricks_albedo`: red-brown bricks with a per-brick hashed tint, grey mortar, sRGB.
//! * `@uv`: R = u, G = v at texel centres (a 256 x 256 8-bit gradient), B = 0.

pub mod container;
pub mod cube;
pub mod encode;
mod file_error;
pub mod load;
pub mod mips;
pub mod patterns;
pub mod source;
#[cfg(test)]
mod tests;

pub use container::{load_dds, load_dds_with, load_ktx2, load_ktx2_with};
pub use encode::{save_dds, save_ktx2, save_ktx2_half};
pub use load::{
    dimension_name, load_2d, load_2d_with, load_cube, load_cube_with, load_file, load_file_with,
    resolve_source,
};
pub use patterns::{PATTERNS, pattern};
pub use source::{file_texture, pattern_texture};

use crate::error::TextureDataError;
use shadeloom_core::TextureDimension;

/// Texel storage: four channels per texel.
#[derive(Debug, Clone, PartialEq)]
pub enum Texels {
    Unorm8(Vec<u8>),
    Float(Vec<f32>),
}

impl Texels {
    fn len(&self) -> usize {
        match self {
            Texels::Unorm8(v) => v.len(),
            Texels::Float(v) => v.len(),
        }
    }
}

/// A 2D texture or a cube map with its mip chain, on the CPU.
#[derive(Debug, Clone, PartialEq)]
pub struct TextureData {
    pub width: u32,
    pub height: u32,
    /// 1 for a 2D texture, 6 for a cube map.
    pub layers: u32,
    pub mip_levels: u32,
    /// For [`Texels::Unorm8`]: whether the bytes are sRGB-encoded (sampled as linear).
    pub srgb: bool,
    pub texels: Texels,
}

/// Size of mip `level` of an extent `base`.
pub fn mip_extent(base: u32, level: u32) -> u32 {
    (base >> level.min(31)).max(1)
}

/// Number of levels of a full chain down to 1 x 1.
pub fn full_mip_count(width: u32, height: u32) -> u32 {
    32 - width.max(height).max(1).leading_zeros()
}

/// Cube face names in layer order, as used by the `{face}` placeholder.
pub const FACE_SUFFIXES: [&str; 6] = ["px", "nx", "py", "ny", "pz", "nz"];

impl TextureData {
    fn expected_len(width: u32, height: u32, layers: u32, mips: u32) -> usize {
        let per_layer: usize = (0..mips)
            .map(|l| mip_extent(width, l) as usize * mip_extent(height, l) as usize)
            .sum();
        per_layer * layers as usize * 4
    }

    /// Checks sizes and that float texels are finite.
    pub fn new(
        width: u32,
        height: u32,
        layers: u32,
        mip_levels: u32,
        srgb: bool,
        texels: Texels,
    ) -> Result<Self, TextureDataError> {
        if width == 0 || height == 0 {
            return Err(TextureDataError::Empty { width, height });
        }
        if layers != 1 && layers != 6 {
            return Err(TextureDataError::Layers(layers));
        }
        if layers == 6 && width != height {
            return Err(TextureDataError::NonSquareCube { width, height });
        }
        let max = full_mip_count(width, height);
        if mip_levels == 0 || mip_levels > max {
            return Err(TextureDataError::MipLevels {
                levels: mip_levels,
                width,
                height,
                max,
            });
        }
        let expected = Self::expected_len(width, height, layers, mip_levels);
        if texels.len() != expected {
            return Err(TextureDataError::TexelCount {
                got: texels.len(),
                width,
                height,
                layers,
                mips: mip_levels,
                expected,
            });
        }
        Ok(TextureData {
            width,
            height,
            layers,
            mip_levels,
            srgb: srgb && matches!(texels, Texels::Unorm8(_)),
            texels,
        })
    }

    pub fn from_rgba8(
        width: u32,
        height: u32,
        rgba: Vec<u8>,
        srgb: bool,
    ) -> Result<Self, TextureDataError> {
        Self::new(width, height, 1, 1, srgb, Texels::Unorm8(rgba))
    }

    pub fn from_rgba32f(width: u32, height: u32, rgba: Vec<f32>) -> Result<Self, TextureDataError> {
        Self::new(width, height, 1, 1, false, Texels::Float(rgba))
    }

    /// A single-level texture whose every texel is `rgba` (8-bit when `srgb`, else float).
    pub fn solid(width: u32, height: u32, layers: u32, rgba: [f32; 4], srgb: bool) -> Self {
        let n = (width * height * layers) as usize;
        let texels = if srgb {
            let px = [
                linear_to_srgb8(rgba[0]),
                linear_to_srgb8(rgba[1]),
                linear_to_srgb8(rgba[2]),
                (rgba[3].clamp(0.0, 1.0) * 255.0).round() as u8,
            ];
            Texels::Unorm8(px.iter().copied().cycle().take(n * 4).collect())
        } else {
            Texels::Float(rgba.iter().copied().cycle().take(n * 4).collect())
        };
        TextureData {
            width,
            height,
            layers,
            mip_levels: 1,
            srgb,
            texels,
        }
    }

    /// Level 0 of layer 0 alone.
    pub fn base_level(&self) -> TextureData {
        let r = self.level_range(0, 0);
        let texels = match &self.texels {
            Texels::Unorm8(v) => Texels::Unorm8(v[r].to_vec()),
            Texels::Float(v) => Texels::Float(v[r].to_vec()),
        };
        TextureData {
            layers: 1,
            mip_levels: 1,
            texels,
            ..self.clone()
        }
    }

    pub fn dimension(&self) -> TextureDimension {
        if self.layers == 6 {
            TextureDimension::Cube
        } else {
            TextureDimension::D2
        }
    }

    pub fn is_float(&self) -> bool {
        matches!(self.texels, Texels::Float(_))
    }

    /// Range of channel values of (`layer`, `level`) in [`TextureData::texels`].
    pub fn level_range(&self, layer: u32, level: u32) -> std::ops::Range<usize> {
        let level_len =
            |l: u32| mip_extent(self.width, l) as usize * mip_extent(self.height, l) as usize * 4;
        let per_layer: usize = (0..self.mip_levels).map(level_len).sum();
        let start = layer as usize * per_layer + (0..level).map(level_len).sum::<usize>();
        start..start + level_len(level)
    }

    /// Texel value in linear light (sRGB bytes decoded, other bytes / 255).
    pub fn texel_linear(&self, layer: u32, level: u32, x: u32, y: u32) -> [f32; 4] {
        let w = mip_extent(self.width, level);
        let base = self.level_range(layer, level).start + ((y * w + x) * 4) as usize;
        match &self.texels {
            Texels::Float(v) => [v[base], v[base + 1], v[base + 2], v[base + 3]],
            Texels::Unorm8(v) => {
                let c = |i: usize| {
                    if self.srgb && i < 3 {
                        srgb8_to_linear(v[base + i])
                    } else {
                        f32::from(v[base + i]) / 255.0
                    }
                };
                [c(0), c(1), c(2), c(3)]
            }
        }
    }

    /// Float copy in linear light (for 8-bit data, sRGB decoded).
    pub fn to_float(&self) -> TextureData {
        if self.is_float() {
            return self.clone();
        }
        let mut out = Vec::with_capacity(self.texels.len());
        for layer in 0..self.layers {
            for level in 0..self.mip_levels {
                let (w, h) = (
                    mip_extent(self.width, level),
                    mip_extent(self.height, level),
                );
                for y in 0..h {
                    for x in 0..w {
                        out.extend(self.texel_linear(layer, level, x, y));
                    }
                }
            }
        }
        TextureData {
            srgb: false,
            texels: Texels::Float(out),
            ..self.clone()
        }
    }
}

/// sRGB transfer function, byte to linear.
pub fn srgb8_to_linear(b: u8) -> f32 {
    let c = f32::from(b) / 255.0;
    if c <= 0.04045 {
        c / 12.92
    } else {
        ((c + 0.055) / 1.055).powf(2.4)
    }
}

/// sRGB transfer function, linear to the nearest byte (input clamped to [0, 1]; NaN -> 0).
pub fn linear_to_srgb8(c: f32) -> u8 {
    let c = if c.is_nan() { 0.0 } else { c.clamp(0.0, 1.0) };
    let s = if c <= 0.003_130_8 {
        c * 12.92
    } else {
        1.055 * c.powf(1.0 / 2.4) - 0.055
    };
    (s * 255.0).round() as u8
}
