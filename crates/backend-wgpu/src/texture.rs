//! CPU texture data: loading (PNG / JPEG / Radiance HDR / OpenEXR / DDS / KTX2 / six cube faces),
//! equirect -> cube resampling, box-filtered mip chains, generated test patterns, and writing
//! DDS / KTX2 cube files.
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
//! * Equirect: `u = 0.5 + atan2(d.z, d.x) / 2 pi`, `v = 0.5 - asin(d.y) / pi` (the techniques
//!   crate's convention; `v = 0` is the top row and looks at +Y, the image centre looks at +X).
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

use crate::error::{TextureDataError, TextureError};
use shadeloom_core::input::{self, AssetRoots};
use shadeloom_core::limits::Limit;
use shadeloom_core::{ColorSpace, LimitError, Limits, TextureDimension};
use shadeloom_techniques::precompute::{CubeFace, cube_face_uv_to_dir, dir_to_equirect_uv};
use std::path::{Path, PathBuf};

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

fn io_err(path: &Path) -> impl FnOnce(std::io::Error) -> TextureError + '_ {
    move |source| TextureError::Io {
        path: path.to_path_buf(),
        source,
    }
}

fn data_err(path: &Path, error: TextureDataError) -> TextureError {
    TextureError::Data {
        path: Some(path.to_path_buf()),
        error,
    }
}

fn invalid(path: &Path, message: impl Into<String>) -> TextureError {
    TextureError::Invalid {
        path: path.to_path_buf(),
        message: message.into(),
    }
}

fn extension(path: &Path) -> String {
    path.extension()
        .and_then(|e| e.to_str())
        .unwrap_or("")
        .to_ascii_lowercase()
}

/// Loads a 2D image file (PNG, JPEG, HDR, EXR, or a 2D DDS / KTX2), base level only unless the
/// container holds mips.
pub fn load_2d(path: &Path, color_space: ColorSpace) -> Result<TextureData, TextureError> {
    load_2d_with(path, color_space, &Limits::default())
}

fn over_limit(path: &Path) -> impl FnOnce(LimitError) -> TextureError + '_ {
    move |error| TextureError::Limit {
        path: path.to_path_buf(),
        error: Box::new(error),
    }
}

/// [`load_2d`] under `limits`: a regular file within the size limit, whose header declares
/// dimensions and a decoded size within the limits (checked before decoding).
pub fn load_2d_with(
    path: &Path,
    color_space: ColorSpace,
    limits: &Limits,
) -> Result<TextureData, TextureError> {
    use image::ImageDecoder;
    match extension(path).as_str() {
        "dds" => return load_dds_with(path, color_space, limits),
        "ktx2" => return load_ktx2_with(path, color_space, limits),
        _ => {}
    }
    let file = input::open_bounded(path, Limit::FileBytes, limits.max_file_bytes)?;
    let reader = image::ImageReader::new(std::io::BufReader::new(file))
        .with_guessed_format()
        .map_err(io_err(path))?;
    let decode_err = |e: image::ImageError| match e {
        image::ImageError::Unsupported(u) => TextureError::Unsupported {
            path: path.to_path_buf(),
            message: u.to_string(),
        },
        image::ImageError::IoError(source) => TextureError::Io {
            path: path.to_path_buf(),
            source,
        },
        other => TextureError::Decode {
            path: path.to_path_buf(),
            message: other.to_string(),
        },
    };
    use image::ColorType as C;
    let float_for = |color: C| match color {
        C::Rgb32F | C::Rgba32F => true,
        C::L16 | C::La16 | C::Rgb16 | C::Rgba16 => color_space == ColorSpace::Linear,
        _ => false,
    };
    let mut decoder = reader.into_decoder().map_err(decode_err)?;
    let (w, h) = decoder.dimensions();
    let kept = if float_for(decoder.color_type()) {
        16
    } else {
        4
    };
    limits
        .check_image(&path.display().to_string(), w, h, kept)
        .map_err(over_limit(path))?;
    // The decoder's own buffers: the decoded image plus the conversion's copy.
    let mut decoder_limits = image::Limits::default();
    decoder_limits.max_alloc = Some(limits.max_image_bytes.saturating_mul(2));
    decoder.set_limits(decoder_limits).map_err(decode_err)?;
    let img = image::DynamicImage::from_decoder(decoder).map_err(decode_err)?;
    let float = float_for(img.color());
    let data = if float {
        TextureData::from_rgba32f(w, h, img.into_rgba32f().into_raw())
    } else {
        TextureData::from_rgba8(
            w,
            h,
            img.into_rgba8().into_raw(),
            color_space == ColorSpace::Srgb,
        )
    };
    let data = data.map_err(|e| data_err(path, e))?;
    if let Texels::Float(v) = &data.texels
        && let Some(i) = v.iter().position(|x| !x.is_finite())
    {
        let texel = i / 4;
        return Err(invalid(
            path,
            format!(
                "texel ({}, {}) is not finite ({})",
                texel as u32 % w,
                texel as u32 / w,
                v[i]
            ),
        ));
    }
    Ok(data)
}

/// Loads a cube map: a DDS / KTX2 cube, six `{face}` files, or an equirect image (resampled to
/// faces of `width / 4`).
pub fn load_cube(path: &Path, color_space: ColorSpace) -> Result<TextureData, TextureError> {
    load_cube_with(path, color_space, &Limits::default())
}

/// [`load_cube`] under `limits`.
pub fn load_cube_with(
    path: &Path,
    color_space: ColorSpace,
    limits: &Limits,
) -> Result<TextureData, TextureError> {
    let text = path.to_string_lossy();
    if text.contains("{face}") {
        let mut faces = Vec::with_capacity(6);
        for suffix in FACE_SUFFIXES {
            let face_path = PathBuf::from(text.replace("{face}", suffix));
            let face = load_2d_with(&face_path, color_space, limits)?;
            faces.push(face);
        }
        let faces: [TextureData; 6] = faces
            .try_into()
            .map_err(|_| invalid(path, "expected six faces"))?;
        return TextureData::cube_from_faces(faces).map_err(|e| data_err(path, e));
    }
    let data = match extension(path).as_str() {
        "dds" => load_dds_with(path, color_space, limits)?,
        "ktx2" => load_ktx2_with(path, color_space, limits)?,
        _ => load_2d_with(path, color_space, limits)?,
    };
    if data.layers == 6 {
        return Ok(data);
    }
    if data.width != 2 * data.height {
        return Err(invalid(
            path,
            format!(
                "a cube binding needs a cube file, six `{{face}}` files or a 2:1 equirect image; this is a {}x{} 2D image",
                data.width, data.height
            ),
        ));
    }
    data.equirect_to_cube((data.width / 4).max(1))
        .map_err(|e| data_err(path, e))
}

/// The file a material's texture `source` names, which must lie inside `roots` (for a
/// `{face}` pattern, each of the six faces must).
pub fn resolve_source(roots: &AssetRoots, source: &str) -> Result<PathBuf, TextureError> {
    if !source.contains("{face}") {
        return Ok(roots.resolve(source)?);
    }
    for suffix in FACE_SUFFIXES {
        roots.resolve(&source.replace("{face}", suffix))?;
    }
    Ok(roots.base().join(source))
}

/// Loads a texture file for a binding of `dimension`.
pub fn load_file(
    path: &Path,
    dimension: TextureDimension,
    color_space: ColorSpace,
) -> Result<TextureData, TextureError> {
    load_file_with(path, dimension, color_space, &Limits::default())
}

/// [`load_file`] under `limits`.
pub fn load_file_with(
    path: &Path,
    dimension: TextureDimension,
    color_space: ColorSpace,
    limits: &Limits,
) -> Result<TextureData, TextureError> {
    let data = match dimension {
        TextureDimension::D2 => load_2d_with(path, color_space, limits)?,
        TextureDimension::Cube => load_cube_with(path, color_space, limits)?,
    };
    if data.dimension() != dimension {
        return Err(TextureError::Dimension {
            source_name: path.display().to_string(),
            found: dimension_name(data.dimension()),
            wanted: dimension_name(dimension),
        });
    }
    Ok(data)
}

pub(crate) fn dimension_name(d: TextureDimension) -> &'static str {
    match d {
        TextureDimension::D2 => "2d",
        TextureDimension::Cube => "cube",
    }
}

enum RawFormat {
    Rgba8,
    Bgra8,
    Rgba16F,
    Rgba32F,
}

impl RawFormat {
    fn bytes_per_texel(&self) -> usize {
        match self {
            RawFormat::Rgba8 | RawFormat::Bgra8 => 4,
            RawFormat::Rgba16F => 8,
            RawFormat::Rgba32F => 16,
        }
    }

    fn decode(&self, bytes: &[u8], u8s: &mut Vec<u8>, f32s: &mut Vec<f32>) {
        match self {
            RawFormat::Rgba8 => u8s.extend_from_slice(bytes),
            RawFormat::Bgra8 => {
                for px in bytes.chunks_exact(4) {
                    u8s.extend([px[2], px[1], px[0], px[3]]);
                }
            }
            RawFormat::Rgba16F => f32s.extend(
                bytes
                    .chunks_exact(2)
                    .map(|b| half::f16::from_bits(u16::from_le_bytes([b[0], b[1]])).to_f32()),
            ),
            RawFormat::Rgba32F => f32s.extend(
                bytes
                    .chunks_exact(4)
                    .map(|b| f32::from_le_bytes([b[0], b[1], b[2], b[3]])),
            ),
        }
    }

    fn is_float(&self) -> bool {
        matches!(self, RawFormat::Rgba16F | RawFormat::Rgba32F)
    }
}

/// Reads an uncompressed DDS file (see the module docs for formats).
pub fn load_dds(path: &Path, color_space: ColorSpace) -> Result<TextureData, TextureError> {
    load_dds_with(path, color_space, &Limits::default())
}

/// [`load_dds`] under `limits` (file size, then the header's dimensions before decoding).
pub fn load_dds_with(
    path: &Path,
    color_space: ColorSpace,
    limits: &Limits,
) -> Result<TextureData, TextureError> {
    use ddsfile::{D3DFormat, DxgiFormat};
    let bytes = input::read_bounded(path, Limit::FileBytes, limits.max_file_bytes)?;
    let dds = ddsfile::Dds::read(&bytes[..]).map_err(|e| TextureError::Decode {
        path: path.to_path_buf(),
        message: e.to_string(),
    })?;
    let unsupported = |what: String| TextureError::Unsupported {
        path: path.to_path_buf(),
        message: format!(
            "{what}; supported DDS formats: RGBA8, BGRA8, RGBA16F, RGBA32F (uncompressed)"
        ),
    };
    let format = if let Some(f) = dds.get_dxgi_format() {
        match f {
            DxgiFormat::R8G8B8A8_UNorm | DxgiFormat::R8G8B8A8_UNorm_sRGB => RawFormat::Rgba8,
            DxgiFormat::B8G8R8A8_UNorm | DxgiFormat::B8G8R8A8_UNorm_sRGB => RawFormat::Bgra8,
            DxgiFormat::R16G16B16A16_Float => RawFormat::Rgba16F,
            DxgiFormat::R32G32B32A32_Float => RawFormat::Rgba32F,
            other => return Err(unsupported(format!("DXGI format {other:?}"))),
        }
    } else if let Some(f) = dds.get_d3d_format() {
        match f {
            D3DFormat::A8B8G8R8 => RawFormat::Rgba8,
            D3DFormat::A8R8G8B8 => RawFormat::Bgra8,
            D3DFormat::A16B16G16R16F => RawFormat::Rgba16F,
            D3DFormat::A32B32G32R32F => RawFormat::Rgba32F,
            other => return Err(unsupported(format!("D3D format {other:?}"))),
        }
    } else {
        return Err(unsupported("unrecognized pixel format".into()));
    };
    if dds.get_depth() > 1 {
        return Err(unsupported("volume texture".into()));
    }
    let (w, h) = (dds.get_width(), dds.get_height());
    let layers = dds.get_num_array_layers();
    if layers != 1 && layers != 6 {
        return Err(unsupported(format!(
            "{layers} array layers (only 2D or a single cube)"
        )));
    }
    let kept = if format.is_float() { 16 } else { 4 };
    limits
        .check_image(&path.display().to_string(), w, h, kept * u64::from(layers))
        .map_err(over_limit(path))?;
    let mips = dds.get_num_mipmap_levels().max(1);
    if mips > full_mip_count(w, h) {
        return Err(invalid(path, format!("{mips} mip levels for {w}x{h}")));
    }
    let per_layer: usize = (0..mips)
        .map(|l| mip_extent(w, l) as usize * mip_extent(h, l) as usize)
        .sum::<usize>()
        * format.bytes_per_texel();
    let (mut u8s, mut f32s) = (Vec::new(), Vec::new());
    for layer in 0..layers {
        let start = layer as usize * per_layer;
        let data = dds
            .data
            .get(start..start + per_layer)
            .ok_or_else(|| invalid(path, format!("layer {layer} is truncated")))?;
        format.decode(data, &mut u8s, &mut f32s);
    }
    let texels = if format.is_float() {
        Texels::Float(f32s)
    } else {
        Texels::Unorm8(u8s)
    };
    TextureData::new(w, h, layers, mips, color_space == ColorSpace::Srgb, texels)
        .map_err(|e| data_err(path, e))
}

/// Reads an uncompressed KTX2 file (see the module docs for formats).
pub fn load_ktx2(path: &Path, color_space: ColorSpace) -> Result<TextureData, TextureError> {
    load_ktx2_with(path, color_space, &Limits::default())
}

/// [`load_ktx2`] under `limits` (file size, then the header's dimensions before decoding).
pub fn load_ktx2_with(
    path: &Path,
    color_space: ColorSpace,
    limits: &Limits,
) -> Result<TextureData, TextureError> {
    let bytes = input::read_bounded(path, Limit::FileBytes, limits.max_file_bytes)?;
    let reader = ktx2::Reader::new(&bytes[..]).map_err(|e| TextureError::Decode {
        path: path.to_path_buf(),
        message: e.to_string(),
    })?;
    let header = reader.header();
    let unsupported = |what: String| TextureError::Unsupported {
        path: path.to_path_buf(),
        message: format!(
            "{what}; supported KTX2 formats: R8G8B8A8_UNORM/_SRGB, R16G16B16A16_SFLOAT, R32G32B32A32_SFLOAT without supercompression"
        ),
    };
    if let Some(scheme) = header.supercompression_scheme {
        return Err(unsupported(format!("supercompression {scheme:?}")));
    }
    let format = match header.format {
        Some(ktx2::Format::R8G8B8A8_UNORM) | Some(ktx2::Format::R8G8B8A8_SRGB) => RawFormat::Rgba8,
        Some(ktx2::Format::B8G8R8A8_UNORM) | Some(ktx2::Format::B8G8R8A8_SRGB) => RawFormat::Bgra8,
        Some(ktx2::Format::R16G16B16A16_SFLOAT) => RawFormat::Rgba16F,
        Some(ktx2::Format::R32G32B32A32_SFLOAT) => RawFormat::Rgba32F,
        other => return Err(unsupported(format!("format {other:?}"))),
    };
    if header.pixel_depth > 1 || header.layer_count > 1 {
        return Err(unsupported("3D or array texture".into()));
    }
    let (w, h) = (header.pixel_width, header.pixel_height.max(1));
    let faces = header.face_count;
    if faces != 1 && faces != 6 {
        return Err(invalid(path, format!("face count {faces}")));
    }
    let kept = if format.is_float() { 16 } else { 4 };
    limits
        .check_image(&path.display().to_string(), w, h, kept * u64::from(faces))
        .map_err(over_limit(path))?;
    let mips = header.level_count.max(1);
    if mips > full_mip_count(w, h) {
        return Err(invalid(path, format!("{mips} mip levels for {w}x{h}")));
    }
    // KTX2 stores level-major (level -> face); TextureData is face-major.
    let levels: Vec<&[u8]> = reader.levels().map(|l| l.data).collect();
    let (mut u8s, mut f32s) = (Vec::new(), Vec::new());
    for face in 0..faces as usize {
        for (level, data) in levels.iter().enumerate().take(mips as usize) {
            let face_len = mip_extent(w, level as u32) as usize
                * mip_extent(h, level as u32) as usize
                * format.bytes_per_texel();
            let start = face * face_len;
            let bytes = data
                .get(start..start + face_len)
                .ok_or_else(|| invalid(path, format!("level {level} face {face} is truncated")))?;
            format.decode(bytes, &mut u8s, &mut f32s);
        }
    }
    let texels = if format.is_float() {
        Texels::Float(f32s)
    } else {
        Texels::Unorm8(u8s)
    };
    TextureData::new(w, h, faces, mips, color_space == ColorSpace::Srgb, texels)
        .map_err(|e| data_err(path, e))
}

fn float_bytes(data: &TextureData) -> Vec<u8> {
    match &data.texels {
        Texels::Float(v) => v.iter().flat_map(|x| x.to_le_bytes()).collect(),
        Texels::Unorm8(v) => v.clone(),
    }
}

/// Writes `data` as a DDS file (DXGI header): RGBA32F for float data, RGBA8 (sRGB flagged when
/// `srgb`) otherwise; cube maps flagged as cubes; every mip level.
pub fn save_dds(path: &Path, data: &TextureData) -> Result<(), TextureError> {
    use ddsfile::{AlphaMode, D3D10ResourceDimension, DxgiFormat, NewDxgiParams};
    let format = match (&data.texels, data.srgb) {
        (Texels::Float(_), _) => DxgiFormat::R32G32B32A32_Float,
        (Texels::Unorm8(_), true) => DxgiFormat::R8G8B8A8_UNorm_sRGB,
        (Texels::Unorm8(_), false) => DxgiFormat::R8G8B8A8_UNorm,
    };
    let mut dds = ddsfile::Dds::new_dxgi(NewDxgiParams {
        height: data.height,
        width: data.width,
        depth: None,
        format,
        mipmap_levels: Some(data.mip_levels),
        array_layers: (data.layers == 6).then_some(6),
        caps2: None,
        is_cubemap: data.layers == 6,
        resource_dimension: D3D10ResourceDimension::Texture2D,
        alpha_mode: AlphaMode::Straight,
    })
    .map_err(|e| TextureError::Other(format!("DDS header for `{}`: {e}", path.display())))?;
    let bytes = float_bytes(data);
    if dds.data.len() != bytes.len() {
        return Err(TextureError::Other(format!(
            "DDS layout for `{}`: {} bytes expected, {} given",
            path.display(),
            dds.data.len(),
            bytes.len()
        )));
    }
    dds.data = bytes;
    let mut file = std::fs::File::create(path).map_err(io_err(path))?;
    dds.write(&mut file)
        .map_err(|e| TextureError::Other(format!("writing `{}`: {e}", path.display())))
}

/// The basic data format descriptor block of an RGBA format with `bits` per channel.
fn ktx2_basic_dfd(bits: u32, float: bool, srgb: bool) -> Vec<u8> {
    let mut b = Vec::new();
    let samples = 4u32;
    b.extend_from_slice(&0u32.to_le_bytes());
    b.extend_from_slice(&(2u32 | ((24 + 16 * samples) << 16)).to_le_bytes());
    // RGBSDA colour model, BT.709 primaries, linear or sRGB transfer, straight alpha.
    b.extend_from_slice(&[1, 1, if srgb { 2 } else { 1 }, 0]);
    b.extend_from_slice(&[0, 0, 0, 0]);
    let mut planes = [0u8; 8];
    planes[0] = (bits * 4 / 8) as u8;
    b.extend_from_slice(&planes);
    for (i, channel) in [0u8, 1, 2, 15].into_iter().enumerate() {
        let mut qualifiers = if float { 0xC0 } else { 0 };
        if srgb && channel == 15 {
            qualifiers |= 0x10;
        }
        b.extend_from_slice(&((i as u32 * bits) as u16).to_le_bytes());
        b.push((bits - 1) as u8);
        b.push(channel | qualifiers);
        b.extend_from_slice(&[0, 0, 0, 0]);
        let (lower, upper) = if float {
            ((-1.0f32).to_bits(), 1.0f32.to_bits())
        } else {
            (0, (1u32 << bits) - 1)
        };
        b.extend_from_slice(&lower.to_le_bytes());
        b.extend_from_slice(&upper.to_le_bytes());
    }
    b
}

/// Writes `data` as an uncompressed KTX2 file: `R32G32B32A32_SFLOAT` for float data,
/// `R8G8B8A8_SRGB` / `_UNORM` otherwise; every mip level, smallest stored first as the format
/// asks.
pub fn save_ktx2(path: &Path, data: &TextureData) -> Result<(), TextureError> {
    let float = data.is_float();
    let (vk_format, texel_bytes, type_size): (u32, usize, u32) = match (float, data.srgb) {
        (true, _) => (109, 16, 4),
        (false, true) => (43, 4, 1),
        (false, false) => (37, 4, 1),
    };
    let bytes = float_bytes(data);
    let levels = data.mip_levels as usize;
    let mut dfd = ktx2_basic_dfd(if float { 32 } else { 8 }, float, data.srgb);
    let dfd_total = (dfd.len() + 4) as u32;
    dfd.splice(0..0, dfd_total.to_le_bytes());
    let dfd_offset = 80 + 24 * levels;
    let mut level_blobs: Vec<Vec<u8>> = Vec::with_capacity(levels);
    for level in 0..data.mip_levels {
        let mut blob = Vec::new();
        for layer in 0..data.layers {
            let r = data.level_range(layer, level);
            let (a, b) = (r.start / 4 * texel_bytes, r.end / 4 * texel_bytes);
            blob.extend_from_slice(&bytes[a..b]);
        }
        level_blobs.push(blob);
    }
    // 16-byte alignment is a multiple of every texel size written here.
    let mut offset = (dfd_offset + dfd.len()).next_multiple_of(16);
    let mut placements = vec![0usize; levels];
    for level in (0..levels).rev() {
        placements[level] = offset;
        offset = (offset + level_blobs[level].len()).next_multiple_of(16);
    }
    let mut out = Vec::with_capacity(offset);
    out.extend_from_slice(&[
        0xAB, 0x4B, 0x54, 0x58, 0x20, 0x32, 0x30, 0xBB, 0x0D, 0x0A, 0x1A, 0x0A,
    ]);
    for v in [
        vk_format,
        type_size,
        data.width,
        data.height,
        0,
        0,
        if data.layers == 6 { 6 } else { 1 },
        data.mip_levels,
        0,
    ] {
        out.extend_from_slice(&v.to_le_bytes());
    }
    out.extend_from_slice(&(dfd_offset as u32).to_le_bytes());
    out.extend_from_slice(&(dfd.len() as u32).to_le_bytes());
    out.extend_from_slice(&0u32.to_le_bytes());
    out.extend_from_slice(&0u32.to_le_bytes());
    out.extend_from_slice(&0u64.to_le_bytes());
    out.extend_from_slice(&0u64.to_le_bytes());
    for (blob, at) in level_blobs.iter().zip(&placements) {
        out.extend_from_slice(&(*at as u64).to_le_bytes());
        out.extend_from_slice(&(blob.len() as u64).to_le_bytes());
        out.extend_from_slice(&(blob.len() as u64).to_le_bytes());
    }
    out.extend_from_slice(&dfd);
    for level in (0..levels).rev() {
        out.resize(placements[level], 0);
        out.extend_from_slice(&level_blobs[level]);
    }
    std::fs::write(path, out).map_err(io_err(path))
}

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

#[cfg(test)]
mod tests {
    use super::*;
    use shadeloom_techniques::precompute::env as tech;

    #[test]
    fn srgb_transfer_round_trips_every_byte() {
        for b in 0..=255u8 {
            assert_eq!(linear_to_srgb8(srgb8_to_linear(b)), b);
        }
        assert_eq!(linear_to_srgb8(f32::NAN), 0);
        assert_eq!(linear_to_srgb8(7.0), 255);
    }

    #[test]
    fn mips_are_box_filtered_in_linear_light() {
        // 2x2 black/white sRGB: the 1x1 mip is linear 0.5, i.e. sRGB byte 188, not 128.
        let t = TextureData::from_rgba8(
            2,
            2,
            vec![
                0, 0, 0, 255, 255, 255, 255, 255, 255, 255, 255, 255, 0, 0, 0, 255,
            ],
            true,
        )
        .unwrap()
        .with_mips();
        assert_eq!(t.mip_levels, 2);
        let Texels::Unorm8(v) = &t.texels else {
            panic!()
        };
        assert_eq!(&v[t.level_range(0, 1)], &[188, 188, 188, 255]);
        // Odd sizes: 5x3 -> 2x1 -> 1x1.
        let f = TextureData::from_rgba32f(5, 3, (0..60).map(|i| i as f32).collect())
            .unwrap()
            .with_mips();
        assert_eq!(f.mip_levels, 3);
        assert_eq!(f.level_range(0, 2).len(), 4);
        let Texels::Float(v) = &f.texels else {
            panic!()
        };
        // Texel (0, 0) of mip 1 averages texels (0,0), (1,0), (0,1), (1,1) of red = 4 * index.
        assert_eq!(
            v[f.level_range(0, 1).start],
            (0.0 + 4.0 + 20.0 + 24.0) / 4.0
        );
    }

    #[test]
    fn equirect_to_cube_reproduces_a_smooth_environment() {
        // An equirect holding its own direction: the cube texel must hold the texel direction.
        let (w, h) = (256u32, 128u32);
        let mut v = Vec::new();
        for y in 0..h {
            for x in 0..w {
                let d = tech::equirect_uv_to_dir(
                    (x as f32 + 0.5) / w as f32,
                    (y as f32 + 0.5) / h as f32,
                );
                v.extend([d.x, d.y, d.z, 1.0]);
            }
        }
        let eq = TextureData::from_rgba32f(w, h, v).unwrap();
        let cube = eq.equirect_to_cube(16).unwrap();
        for face in 0..6usize {
            for (i, j) in [(3u32, 4u32), (8, 8), (12, 2)] {
                let d = tech::cube_face_uv_to_dir(
                    tech::CubeFace::ALL[face],
                    (i as f32 + 0.5) / 16.0,
                    (j as f32 + 0.5) / 16.0,
                )
                .normalize();
                let c = cube.texel_linear(face as u32, 0, i, j);
                let got = glam::Vec3::new(c[0], c[1], c[2]);
                assert!(
                    (got - d).length() < 0.02,
                    "face {face} ({i}, {j}): {got} vs {d}"
                );
            }
        }
    }

    #[test]
    fn patterns_are_deterministic_and_documented() {
        for name in PATTERNS {
            let a = pattern(name, true).unwrap();
            assert_eq!(Some(a.clone()), pattern(name, true), "{name}");
            assert_eq!(a.mip_levels, full_mip_count(a.width, a.height));
        }
        assert!(pattern("@nope", true).is_none());
        let n = pattern("@flat_normal", false).unwrap();
        assert_eq!(
            n.texel_linear(0, 0, 0, 0)[..3],
            [128.0 / 255.0, 128.0 / 255.0, 1.0]
        );
        // Bricks: mortar at height 0 on the seam, brick face at 1 in the middle of a brick.
        let h = pattern("@bricks_height", false).unwrap();
        assert_eq!(h.texel_linear(0, 0, 0, 0)[0], 0.0);
        assert_eq!(h.texel_linear(0, 0, 64, 16)[0], 1.0);
        // The normal map tilts towards -x on a left-to-right rising bevel (left edge of a brick).
        let nm = pattern("@bricks_normal", false).unwrap();
        let c = nm.texel_linear(0, 0, 5, 16);
        assert!(c[0] < 0.45 && (c[1] - 0.5).abs() < 0.01, "{c:?}");
        // A bevel rising downwards (top edge of a brick, rows growing) tilts the normal up (+y).
        let c = nm.texel_linear(0, 0, 64, 5);
        assert!(c[1] > 0.55, "{c:?}");
    }

    #[test]
    fn corrupt_and_unsupported_files_are_typed_errors() {
        let dir = std::env::temp_dir().join(format!("shadeloom-tex-unit-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let missing = load_2d(&dir.join("missing.png"), ColorSpace::Srgb).unwrap_err();
        assert!(
            matches!(&missing, TextureError::Input(e) if matches!(**e, input::InputError::Io { .. })),
            "{missing}"
        );
        std::fs::write(dir.join("junk.dds"), b"DDS junk").unwrap();
        assert!(load_2d(&dir.join("junk.dds"), ColorSpace::Srgb).is_err());
        std::fs::write(dir.join("junk.ktx2"), b"\xABKTX 20\xBB\r\n\x1a\n").unwrap();
        assert!(load_2d(&dir.join("junk.ktx2"), ColorSpace::Srgb).is_err());
        // A 2D file where a cube is wanted (not 2:1) is rejected with the reason.
        let img = TextureData::from_rgba8(3, 3, vec![9; 36], false).unwrap();
        save_dds(&dir.join("flat.dds"), &img).unwrap();
        let e = load_file(
            &dir.join("flat.dds"),
            TextureDimension::Cube,
            ColorSpace::Linear,
        )
        .unwrap_err();
        assert!(e.to_string().contains("2:1"), "{e}");
        // A 2:1 PNG becomes a cube; six face files too.
        image::RgbaImage::from_pixel(8, 4, image::Rgba([10, 20, 30, 255]))
            .save(dir.join("eq.png"))
            .unwrap();
        let cube = load_file(
            &dir.join("eq.png"),
            TextureDimension::Cube,
            ColorSpace::Linear,
        )
        .unwrap();
        assert_eq!((cube.layers, cube.width), (6, 2));
        for (i, s) in FACE_SUFFIXES.iter().enumerate() {
            image::RgbaImage::from_pixel(4, 4, image::Rgba([i as u8 * 40, 0, 0, 255]))
                .save(dir.join(format!("sky_{s}.png")))
                .unwrap();
        }
        let cube = load_file(
            &dir.join("sky_{face}.png"),
            TextureDimension::Cube,
            ColorSpace::Linear,
        )
        .unwrap();
        assert_eq!(cube.layers, 6);
        assert_eq!(cube.texel_linear(5, 0, 1, 1)[0], 200.0 / 255.0);
        // HDR and EXR load as float, values intact.
        let hdr = image::Rgb32FImage::from_fn(4, 2, |x, y| {
            image::Rgb([x as f32 * 8.0 + 0.5, y as f32 + 0.25, 20.0])
        });
        image::DynamicImage::ImageRgb32F(hdr.clone())
            .save(dir.join("env.hdr"))
            .unwrap();
        image::DynamicImage::ImageRgb32F(hdr)
            .save(dir.join("env.exr"))
            .unwrap();
        for ext in ["hdr", "exr"] {
            let t = load_2d(&dir.join(format!("env.{ext}")), ColorSpace::Srgb).unwrap();
            assert!(t.is_float() && !t.srgb, "{ext}");
            let c = t.texel_linear(0, 0, 3, 1);
            // Radiance RGBE shares one exponent: steps of 1/8 at this magnitude.
            assert!(
                (c[0] - 24.5).abs() < 0.13
                    && (c[1] - 1.25).abs() < 0.13
                    && (c[2] - 20.0).abs() < 0.13,
                "{ext}: {c:?}"
            );
            assert_eq!(c[3], 1.0);
        }
        std::fs::remove_file(dir.join("sky_nz.png")).unwrap();
        let e = load_file(
            &dir.join("sky_{face}.png"),
            TextureDimension::Cube,
            ColorSpace::Linear,
        )
        .unwrap_err();
        assert!(e.to_string().contains("sky_nz.png"), "{e}");
        std::fs::remove_dir_all(&dir).ok();
    }
}
