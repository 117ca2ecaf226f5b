//! Reading texture files for a binding: 2D images (PNG / JPEG through `image`, Radiance HDR /
//! OpenEXR through [`crate::env`]'s one float decoder, DDS / KTX2 through [`super::container`]),
//! cube maps (a cube container, six `{face}` files or a 2:1 equirect image) and the sources a
//! material names, each under the input limits.

use super::container::{load_dds_with, load_ktx2_with};
use super::file_error::{data_err, extension, invalid, io_err, over_limit};
use super::{FACE_SUFFIXES, Texels, TextureData};
use crate::env;
use crate::error::TextureError;
use shadeloom_core::input::{self, AssetRoots};
use shadeloom_core::limits::Limit;
use shadeloom_core::{ColorSpace, Limits, TextureDimension};
use std::io::BufRead;
use std::path::{Path, PathBuf};

/// Loads a 2D image file (PNG, JPEG, HDR, EXR, or a 2D DDS / KTX2), base level only unless the
/// container holds mips.
pub fn load_2d(path: &Path, color_space: ColorSpace) -> Result<TextureData, TextureError> {
    load_2d_with(path, color_space, &Limits::default())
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
    let mut file = std::io::BufReader::new(file);
    let signature = file.fill_buf().map_err(io_err(path))?;
    if env::is_hdr_or_exr(signature) {
        return load_float_2d(path, file, limits);
    }
    let reader = image::ImageReader::new(file)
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
    finite(path, data.map_err(|e| data_err(path, e))?)
}

/// A Radiance HDR or OpenEXR file through [`env::decode_float_image`], the decoder the bakers
/// use, as RGBA float (alpha from the file where OpenEXR has it, else 1): the header's size is
/// checked against `limits` before texels are allocated.
fn load_float_2d(
    path: &Path,
    mut file: impl std::io::Read,
    limits: &Limits,
) -> Result<TextureData, TextureError> {
    let name = path.display().to_string();
    let mut bytes = Vec::new();
    file.read_to_end(&mut bytes).map_err(io_err(path))?;
    let image = env::decode_float_image::<[f32; 4], TextureError>(&bytes, &name, |w, h| {
        let side = |n: usize| u32::try_from(n).unwrap_or(u32::MAX);
        limits
            .check_image(&name, side(w), side(h), 16)
            .map_err(over_limit(path))
    })?;
    drop(bytes);
    let flat = bytemuck::allocation::try_cast_vec::<[f32; 4], f32>(image.texels)
        .unwrap_or_else(|(_, texels)| texels.into_iter().flatten().collect());
    // Sizes passed the limits above, so they fit in u32.
    let data = TextureData::from_rgba32f(image.width as u32, image.height as u32, flat);
    finite(path, data.map_err(|e| data_err(path, e))?)
}

/// `data`, unless a float texel is NaN or infinite (a texture must be finite to be sampled).
fn finite(path: &Path, data: TextureData) -> Result<TextureData, TextureError> {
    if let Texels::Float(v) = &data.texels
        && let Some(i) = v.iter().position(|x| !x.is_finite())
    {
        let texel = i / 4;
        return Err(invalid(
            path,
            format!(
                "texel ({}, {}) is not finite ({})",
                texel as u32 % data.width,
                texel as u32 / data.width,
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

/// A dimension as messages name it (`2d`, `cube`).
pub fn dimension_name(d: TextureDimension) -> &'static str {
    match d {
        TextureDimension::D2 => "2d",
        TextureDimension::Cube => "cube",
    }
}
