//! Writing texture data as uncompressed DDS and KTX2 files (every mip level, cubes flagged).

use super::file_error::io_err;
use super::{Texels, TextureData};
use crate::error::TextureError;
use std::path::Path;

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
    write_ktx2(path, data, false)
}

/// [`save_ktx2`] with float data as `R16G16B16A16_SFLOAT` (half the size; what WebGL2 can
/// filter everywhere, and what engines' environment maps use). 8-bit data is written as by
/// [`save_ktx2`].
pub fn save_ktx2_half(path: &Path, data: &TextureData) -> Result<(), TextureError> {
    write_ktx2(path, data, true)
}

fn half_bytes(data: &TextureData) -> Vec<u8> {
    match &data.texels {
        Texels::Float(v) => v
            .iter()
            .flat_map(|x| half::f16::from_f32(*x).to_le_bytes())
            .collect(),
        Texels::Unorm8(v) => v.clone(),
    }
}

fn write_ktx2(path: &Path, data: &TextureData, half: bool) -> Result<(), TextureError> {
    let float = data.is_float();
    let half = half && float;
    let (vk_format, texel_bytes, type_size): (u32, usize, u32) = match (float, half, data.srgb) {
        (true, true, _) => (97, 8, 2),
        (true, false, _) => (109, 16, 4),
        (false, _, true) => (43, 4, 1),
        (false, _, false) => (37, 4, 1),
    };
    let bytes = if half {
        half_bytes(data)
    } else {
        float_bytes(data)
    };
    let levels = data.mip_levels as usize;
    let bits = match (float, half) {
        (true, true) => 16,
        (true, false) => 32,
        (false, _) => 8,
    };
    let mut dfd = ktx2_basic_dfd(bits, float, data.srgb);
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
