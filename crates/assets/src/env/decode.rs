//! The one Radiance HDR / OpenEXR decoder (detected from the file signature), with the
//! sanitiser and the equirect and cube-face loaders on top of it.

use super::direction::CubeFace;
use super::image::{CubeImage, EquirectImage};
use super::{EnvError, NonFinitePolicy, Rgb, SanitizeReport, check_dims, sanitize};
use std::io::Cursor;
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::Path;

/// A decoded, sanitised environment and what the sanitiser changed.
#[derive(Clone, Debug)]
pub struct LoadedEnv {
    pub image: EquirectImage,
    pub report: SanitizeReport,
}

/// A decoded RGB float image of any size (before equirect / cube interpretation).
#[derive(Clone, Debug)]
pub struct RgbImage {
    pub width: usize,
    pub height: usize,
    pub texels: Vec<Rgb>,
    pub report: SanitizeReport,
}

const HDR_SIGNATURES: [&[u8]; 2] = [b"#?RADIANCE", b"#?RGBE"];
const EXR_MAGIC: [u8; 4] = [0x76, 0x2f, 0x31, 0x01];

/// Loads an equirect `.hdr` or `.exr` (detected from the file signature, not the extension),
/// replacing non-finite texels with black.
pub fn load_equirect(path: impl AsRef<Path>) -> Result<LoadedEnv, EnvError> {
    load_equirect_with(path, NonFinitePolicy::ReplaceWithZero)
}

/// [`load_equirect`] with an explicit NaN / Inf policy.
pub fn load_equirect_with(
    path: impl AsRef<Path>,
    policy: NonFinitePolicy,
) -> Result<LoadedEnv, EnvError> {
    let path = path.as_ref();
    let name = path.display().to_string();
    let bytes = std::fs::read(path).map_err(|source| EnvError::Io {
        name: name.clone(),
        source,
    })?;
    decode_equirect(&bytes, &name, policy)
}

/// Decodes an equirect image from memory; `name` labels errors. Requires width = 2 * height.
pub fn decode_equirect(
    bytes: &[u8],
    name: &str,
    policy: NonFinitePolicy,
) -> Result<LoadedEnv, EnvError> {
    let img = decode_rgb(bytes, name, policy)?;
    if img.width != 2 * img.height {
        return Err(EnvError::BadDimensions {
            name: name.to_string(),
            width: img.width,
            height: img.height,
            reason: "an equirect panorama must be twice as wide as high",
        });
    }
    Ok(LoadedEnv {
        image: EquirectImage {
            width: img.width,
            height: img.height,
            texels: img.texels,
        },
        report: img.report,
    })
}

/// Loads six square faces (+X, -X, +Y, -Y, +Z, -Z order, each `.hdr` or `.exr`) into a cube.
pub fn load_cube_faces<P: AsRef<Path>>(
    paths: &[P; 6],
    policy: NonFinitePolicy,
) -> Result<(CubeImage, SanitizeReport), EnvError> {
    let mut faces: Vec<Vec<Rgb>> = Vec::with_capacity(6);
    let mut report = SanitizeReport::default();
    let mut size = 0;
    for (i, p) in paths.iter().enumerate() {
        let p = p.as_ref();
        let name = p.display().to_string();
        let bytes = std::fs::read(p).map_err(|source| EnvError::Io {
            name: name.clone(),
            source,
        })?;
        let img = decode_rgb(&bytes, &name, policy)?;
        if i == 0 {
            size = img.width;
        }
        if img.width != img.height || img.width != size {
            return Err(EnvError::CubeFaceMismatch {
                face: CubeFace::ALL[i].name(),
                width: img.width,
                height: img.height,
                size,
            });
        }
        report.add(img.report);
        faces.push(img.texels);
    }
    let faces: [Vec<Rgb>; 6] =
        faces
            .try_into()
            .map_err(|v: Vec<Vec<Rgb>>| EnvError::TexelCount {
                what: "cube faces",
                expected: 6,
                got: v.len(),
            })?;
    Ok((CubeImage::new(size, faces)?, report))
}

/// Decodes a `.hdr` or `.exr` image of any size from memory and sanitises it.
pub fn decode_rgb(bytes: &[u8], name: &str, policy: NonFinitePolicy) -> Result<RgbImage, EnvError> {
    let FloatImage {
        width,
        height,
        mut texels,
    } = decode_float_image::<Rgb, EnvError>(bytes, name, |w, h| check_dims(name, w, h))?;
    let report = sanitize(&mut texels);
    if policy == NonFinitePolicy::Reject && report.non_finite > 0 {
        return Err(EnvError::NonFinite {
            name: name.to_string(),
            count: report.non_finite,
        });
    }
    Ok(RgbImage {
        width,
        height,
        texels,
        report,
    })
}

/// A texel layout the float decoder writes: RGB (what the bakers read) or RGBA (what a texture
/// binding uploads; alpha from the file where OpenEXR has it, else 1).
pub trait FloatTexel: bytemuck::Pod {
    fn from_rgba(rgba: [f32; 4]) -> Self;
    /// The texels of an RGB file (Radiance HDR) in this layout.
    fn from_rgb_texels(rgb: Vec<Rgb>) -> Vec<Self>;
}

impl FloatTexel for [f32; 3] {
    fn from_rgba([r, g, b, _]: [f32; 4]) -> Self {
        [r, g, b]
    }
    fn from_rgb_texels(rgb: Vec<Rgb>) -> Vec<Self> {
        rgb
    }
}

impl FloatTexel for [f32; 4] {
    fn from_rgba(rgba: [f32; 4]) -> Self {
        rgba
    }
    fn from_rgb_texels(rgb: Vec<Rgb>) -> Vec<Self> {
        rgb.into_iter().map(|[r, g, b]| [r, g, b, 1.0]).collect()
    }
}

/// A decoded float image as stored in the file: not sanitised, row-major, row 0 at the top.
#[derive(Clone, Debug, PartialEq)]
pub struct FloatImage<T> {
    pub width: usize,
    pub height: usize,
    pub texels: Vec<T>,
}

/// Whether `bytes` start like a Radiance HDR or an OpenEXR file (what [`decode_float_image`]
/// reads).
pub fn is_hdr_or_exr(bytes: &[u8]) -> bool {
    HDR_SIGNATURES.iter().any(|s| bytes.starts_with(s)) || bytes.starts_with(&EXR_MAGIC)
}

/// The one Radiance HDR / OpenEXR decoder, for the bakers and the texture loader alike (the
/// format is detected from the signature). `check_size` sees each header's width and height
/// before any texel storage is allocated (the bakers' [`super::MAX_IMAGE_DIM`], the texture
/// loader's input limits); its error is returned as is.
pub fn decode_float_image<T: FloatTexel, E: From<EnvError>>(
    bytes: &[u8],
    name: &str,
    check_size: impl FnMut(usize, usize) -> Result<(), E>,
) -> Result<FloatImage<T>, E> {
    if HDR_SIGNATURES.iter().any(|s| bytes.starts_with(s)) {
        guarded(name, "Radiance HDR", || decode_hdr(bytes, name, check_size))
    } else if bytes.starts_with(&EXR_MAGIC) {
        guarded(name, "OpenEXR", || decode_exr(bytes, name, check_size))
    } else {
        Err(EnvError::UnknownFormat {
            name: name.to_string(),
        }
        .into())
    }
}

/// Third-party decoders are fed untrusted bytes; if one of them panics on input it did not
/// anticipate, report that as a decode error instead of taking the caller down.
fn guarded<T, E: From<EnvError>>(
    name: &str,
    format: &'static str,
    f: impl FnOnce() -> Result<T, E>,
) -> Result<T, E> {
    match catch_unwind(AssertUnwindSafe(f)) {
        Ok(r) => r,
        Err(_) => Err(EnvError::Decode {
            name: name.to_string(),
            format,
            message: "the decoder rejected the data (internal panic caught)".to_string(),
        }
        .into()),
    }
}

fn decode_hdr<T: FloatTexel, E: From<EnvError>>(
    bytes: &[u8],
    name: &str,
    mut check_size: impl FnMut(usize, usize) -> Result<(), E>,
) -> Result<FloatImage<T>, E> {
    use image::ImageDecoder;
    let err = |e: image::ImageError| EnvError::Decode {
        name: name.to_string(),
        format: "Radiance HDR",
        message: e.to_string(),
    };
    let decoder = image::codecs::hdr::HdrDecoder::new(Cursor::new(bytes)).map_err(err)?;
    let (w, h) = decoder.dimensions();
    let (w, h) = (w as usize, h as usize);
    check_size(w, h)?;
    // Even fully run-length encoded, a scanline costs a 4-byte header plus 2 bytes per run of at
    // most 127 texels in each of the 4 RGBE channels. Far fewer bytes than that means the file
    // is truncated or the header lies: fail before allocating w * h texels.
    let min_bytes = h as u64 * (4 + 8 * (w as u64).div_ceil(127));
    if (bytes.len() as u64) < min_bytes {
        return Err(EnvError::Decode {
            name: name.to_string(),
            format: "Radiance HDR",
            message: format!("{} bytes cannot hold {w}x{h} texels", bytes.len()),
        }
        .into());
    }
    // Decoded scanline by scanline straight into the texels (native-endian RGB f32, the
    // decoder's colour type): one full-size copy, not an image buffer plus a copy of it.
    if decoder.color_type() != image::ColorType::Rgb32F {
        return Err(EnvError::Decode {
            name: name.to_string(),
            format: "Radiance HDR",
            message: format!("unexpected decoded colour type {:?}", decoder.color_type()),
        }
        .into());
    }
    let mut rgb: Vec<Rgb> = vec![[0.0; 3]; w * h];
    decoder
        .read_image(bytemuck::cast_slice_mut(&mut rgb))
        .map_err(err)?;
    Ok(FloatImage {
        width: w,
        height: h,
        texels: T::from_rgb_texels(rgb),
    })
}

fn decode_exr<T: FloatTexel, E: From<EnvError>>(
    bytes: &[u8],
    name: &str,
    mut check_size: impl FnMut(usize, usize) -> Result<(), E>,
) -> Result<FloatImage<T>, E> {
    use exr::prelude::*;
    let err = |e: exr::error::Error| EnvError::Decode {
        name: name.to_string(),
        format: "OpenEXR",
        message: e.to_string(),
    };
    // Check the header's data window before the decoder allocates pixel storage for it.
    let meta = exr::meta::MetaData::read_from_buffered(Cursor::new(bytes), false).map_err(err)?;
    for header in &meta.headers {
        let size = header.layer_size;
        check_size(size.width(), size.height())?;
    }
    let image = read()
        .no_deep_data()
        .largest_resolution_level()
        .rgba_channels(
            |resolution, _channels| {
                (
                    resolution.width(),
                    vec![T::zeroed(); resolution.width() * resolution.height()],
                )
            },
            // A missing alpha channel reads as 1 (the reader's default).
            |pixels: &mut (usize, Vec<T>), pos, (r, g, b, a): (f32, f32, f32, f32)| {
                let w = pixels.0;
                pixels.1[pos.y() * w + pos.x()] = T::from_rgba([r, g, b, a]);
            },
        )
        .first_valid_layer()
        .all_attributes()
        .from_buffered(Cursor::new(bytes))
        .map_err(err)?;
    let size = image.layer_data.size;
    Ok(FloatImage {
        width: size.width(),
        height: size.height(),
        texels: image.layer_data.channel_data.pixels.1,
    })
}
