//! Writing RGB float images as Radiance HDR (RGBE rounded to nearest) or OpenEXR, refusing
//! values the format cannot hold.

use super::direction::CubeFace;
use super::image::CubeImage;
use super::{EnvError, Rgb};
use std::path::Path;

/// The largest value a Radiance `.hdr` texel holds: RGBE's exponent byte stores `e + 128` for
/// a largest channel in `[2^(e-1), 2^e)`, so anything from 2^127 on has no encoding.
pub const RGBE_MAX: f32 = 1.701_411_8e38;

/// The first texel of `texels` (row-major, `width` wide) that `format` cannot hold: a non-finite
/// channel, or (`.hdr`) one at or above [`RGBE_MAX`] once rounded to RGBE.
fn unrepresentable(texels: &[Rgb], width: usize, hdr: bool) -> Option<(usize, usize, f32)> {
    let bad = |t: &Rgb| -> Option<f32> {
        if let Some(c) = t.iter().copied().find(|c| !c.is_finite()) {
            return Some(c);
        }
        let rounded = nearest_rgbe(t.map(|c| c.max(0.0)));
        (hdr && rounded.iter().any(|c| *c >= RGBE_MAX))
            .then(|| t.iter().copied().fold(0.0, f32::max))
    };
    let width = width.max(1);
    texels
        .iter()
        .enumerate()
        .find_map(|(i, t)| bad(t).map(|v| (i % width, i / width, v)))
}

/// Whether [`write_rgb_image`] can store `texels` (`width` wide) in `path`'s format: no
/// non-finite value, and for `.hdr` none at or above [`RGBE_MAX`].
pub fn check_writable(path: &Path, width: usize, texels: &[Rgb]) -> Result<(), EnvError> {
    let hdr = path
        .extension()
        .and_then(|e| e.to_str())
        .is_some_and(|e| e.eq_ignore_ascii_case("hdr"));
    match unrepresentable(texels, width, hdr) {
        None => Ok(()),
        Some((x, y, value)) => Err(EnvError::Unrepresentable {
            name: path.display().to_string(),
            x,
            y,
            value,
            format: if hdr { "Radiance RGBE (.hdr)" } else { "f32" },
            max: if hdr { RGBE_MAX } else { f32::MAX },
        }),
    }
}

/// Writes an RGB float image as `.hdr` (Radiance RGBE) or `.exr` (ZIP, f32), chosen by the
/// file extension. Negative channels are written as 0; a non-finite value, or one at or above
/// [`RGBE_MAX`] for `.hdr`, is [`EnvError::Unrepresentable`] and nothing is written.
pub fn write_rgb_image(
    path: impl AsRef<Path>,
    width: usize,
    height: usize,
    texels: &[Rgb],
) -> Result<(), EnvError> {
    let path = path.as_ref();
    let name = path.display().to_string();
    if texels.len() != width * height {
        return Err(EnvError::TexelCount {
            what: "image to write",
            expected: width * height,
            got: texels.len(),
        });
    }
    check_writable(path, width, texels)?;
    let clean = |c: f32| c.max(0.0);
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .map(|e| e.to_ascii_lowercase());
    match ext.as_deref() {
        Some("hdr") => {
            let file = std::fs::File::create(path).map_err(|source| EnvError::Io {
                name: name.clone(),
                source,
            })?;
            let pixels: Vec<image::Rgb<f32>> = texels
                .iter()
                .map(|t| image::Rgb(nearest_rgbe([clean(t[0]), clean(t[1]), clean(t[2])])))
                .collect();
            image::codecs::hdr::HdrEncoder::new(std::io::BufWriter::new(file))
                .encode(&pixels, width, height)
                .map_err(|e| EnvError::Encode {
                    name,
                    message: e.to_string(),
                })
        }
        Some("exr") => exr::prelude::write_rgb_file(path, width, height, |x, y| {
            let t = texels[y * width + x];
            (clean(t[0]), clean(t[1]), clean(t[2]))
        })
        .map_err(|e| EnvError::Encode {
            name,
            message: e.to_string(),
        }),
        _ => Err(EnvError::Encode {
            name,
            message: "unknown extension (use .hdr or .exr)".to_string(),
        }),
    }
}

/// The RGBE-representable color nearest to `c` (finite, non-negative): the shared exponent of
/// the largest channel, every mantissa rounded to the nearest of its 256 steps. `image`'s
/// encoder truncates the mantissas (0.5 step low on average, -0.46% on a courtyard irradiance
/// cube); it stores these values exactly (`v / 2^e * 256` is an integer), so rounding here
/// makes the written file round to nearest. Colors whose largest channel is below f32's
/// smallest normal (2^-126) become 0.
pub fn nearest_rgbe(c: Rgb) -> Rgb {
    let max = f64::from(c[0].max(c[1]).max(c[2]));
    if max.is_nan() || max < f64::from(f32::MIN_POSITIVE) {
        return [0.0; 3];
    }
    // The encoder's exponent: max in [2^(e-1), 2^e), mantissas v * 2^(8-e) in [0, 256).
    let mut e = max.log2().floor() as i32 + 1;
    if (max * 2f64.powi(8 - e)).round() >= 256.0 {
        // Rounding the largest mantissa up to 256 carries into the exponent.
        e += 1;
    }
    let step = 2f64.powi(e - 8);
    c.map(|v| ((f64::from(v) / step).round() * step) as f32)
}

/// [`check_writable`] for every face [`write_cube_faces`] would write, so that a bake can
/// refuse before it writes anything.
pub fn check_cube_faces(
    cube: &CubeImage,
    dir: impl AsRef<Path>,
    stem: &str,
    ext: &str,
) -> Result<(), EnvError> {
    for face in CubeFace::ALL {
        let path = dir.as_ref().join(format!("{stem}_{}.{ext}", face.suffix()));
        check_writable(&path, cube.size(), cube.face(face))?;
    }
    Ok(())
}

/// Writes the six faces of `cube` as `{stem}_{px,nx,py,ny,pz,nz}.{ext}` in `dir`; returns the
/// file names in face order.
pub fn write_cube_faces(
    cube: &CubeImage,
    dir: impl AsRef<Path>,
    stem: &str,
    ext: &str,
) -> Result<Vec<String>, EnvError> {
    let mut names = Vec::with_capacity(6);
    for face in CubeFace::ALL {
        let file = format!("{stem}_{}.{ext}", face.suffix());
        write_rgb_image(
            dir.as_ref().join(&file),
            cube.size(),
            cube.size(),
            cube.face(face),
        )?;
        names.push(file);
    }
    Ok(names)
}
