//! Reading uncompressed DDS and KTX2 containers (2D or cube, with mips; see the formats table of
//! [`super`]).

use super::file_error::{data_err, invalid, over_limit};
use super::{Texels, TextureData, full_mip_count, mip_extent};
use crate::error::TextureError;
use shadeloom_core::input;
use shadeloom_core::limits::Limit;
use shadeloom_core::{ColorSpace, Limits};
use std::path::Path;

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
