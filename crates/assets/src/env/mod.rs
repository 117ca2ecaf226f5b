//! HDR environment input: equirect and cube images, their direction conventions, exact texel
//! solid angles, loading (`.hdr` through `image`, `.exr` through `exr`), resampling and writing.
//!
//! # Direction conventions (shared with the `env-lookup` node)
//!
//! Equirect: `u = 0.5 + atan2(d.z, d.x) / (2 pi)`, `v = 0.5 - asin(d.y) / pi`, so `v = 0` (the
//! first row of the image file) is +Y, `(0.5, 0.5)` is +X, `u = 0.75` is +Z and the seam `u = 0|1`
//! is -X. Texel `(x, y)` of a `W x H` image has its centre at `((x + 0.5) / W, (y + 0.5) / H)`.
//!
//! Cube: faces +X, -X, +Y, -Y, +Z, -Z (index 0..6), `s = (sc / |ma| + 1) / 2`,
//! `t = (tc / |ma| + 1) / 2` with the SPEC table (OpenGL / Vulkan / WebGPU):
//!
//! | face | sc | tc | ma |
//! |---|---|---|---|
//! | +X | -z | -y | x |
//! | -X | +z | -y | x |
//! | +Y | +x | +z | y |
//! | -Y | +x | -z | y |
//! | +Z | +x | -y | z |
//! | -Z | -x | -y | z |
//!
//! Texel `(i, j)` of an `N x N` face has its centre at `s = (i + 0.5) / N`, `t = (j + 0.5) / N`;
//! `t = 0` is the first row of the face image. The major axis is the largest `|component|`; ties go
//! to X, then Y, then Z.
//!
//! # Non-finite and negative texels
//!
//! Radiance is non-negative and finite. With [`NonFinitePolicy::ReplaceWithZero`] (the default)
//! a texel with any NaN or infinite channel becomes black (all three channels 0) and negative
//! finite channels are clamped to 0; both are counted in the [`SanitizeReport`] so callers can
//! warn. [`NonFinitePolicy::Reject`] turns any non-finite texel into [`EnvError::NonFinite`]
//! (negative channels are still clamped and counted).

mod decode;
mod direction;
mod image;
#[cfg(test)]
mod tests;
mod write;

pub use decode::{
    FloatImage, FloatTexel, LoadedEnv, RgbImage, decode_equirect, decode_float_image, decode_rgb,
    is_hdr_or_exr, load_cube_faces, load_equirect, load_equirect_with,
};
pub use direction::*;
pub use image::{CubeImage, EquirectImage};
pub use write::{
    RGBE_MAX, check_cube_faces, check_writable, nearest_rgbe, write_cube_faces, write_rgb_image,
};

/// Largest accepted image side. Headers claiming more are rejected before any allocation so a
/// corrupt header cannot make the loader allocate gigabytes.
pub const MAX_IMAGE_DIM: usize = 16384;

/// Linear RGB radiance of one texel.
pub type Rgb = [f32; 3];

/// Errors from loading, validating and writing environment images.
#[derive(Debug, thiserror::Error)]
pub enum EnvError {
    #[error("cannot read {name}: {source}")]
    Io {
        name: String,
        #[source]
        source: std::io::Error,
    },
    #[error("{name}: not a Radiance .hdr or OpenEXR file (unrecognised signature)")]
    UnknownFormat { name: String },
    #[error("{name}: corrupt or truncated {format} data: {message}")]
    Decode {
        name: String,
        format: &'static str,
        message: String,
    },
    #[error("{name}: image size {width}x{height} is not usable ({reason})")]
    BadDimensions {
        name: String,
        width: usize,
        height: usize,
        reason: &'static str,
    },
    #[error("{name}: {count} texel(s) hold NaN or infinity (policy: reject)")]
    NonFinite { name: String, count: usize },
    #[error("{what}: expected {expected} texels, got {got}")]
    TexelCount {
        what: &'static str,
        expected: usize,
        got: usize,
    },
    #[error("cube face {face} is {width}x{height}, expected {size}x{size} like face +X")]
    CubeFaceMismatch {
        face: &'static str,
        width: usize,
        height: usize,
        size: usize,
    },
    #[error("cannot write {name}: {message}")]
    Encode { name: String, message: String },
    /// A value the output format cannot hold (written as 0 before: a silent wrong answer).
    #[error(
        "cannot write {name}: texel ({x}, {y}) is {}, more than {format} holds (largest {max:e}); scale the environment down",
        magnitude(*.value)
    )]
    Unrepresentable {
        name: String,
        x: usize,
        y: usize,
        value: f32,
        format: &'static str,
        max: f32,
    },
}

/// What to do with NaN / infinite texels at load time (see the module docs).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum NonFinitePolicy {
    #[default]
    ReplaceWithZero,
    Reject,
}

/// Counts of texels that the sanitiser changed.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct SanitizeReport {
    /// Texels with at least one NaN or infinite channel (set to black).
    pub non_finite: usize,
    /// Texels with at least one negative finite channel (clamped to 0).
    pub negative: usize,
}

impl SanitizeReport {
    pub fn is_clean(&self) -> bool {
        self.non_finite == 0 && self.negative == 0
    }

    fn add(&mut self, other: SanitizeReport) {
        self.non_finite += other.non_finite;
        self.negative += other.negative;
    }
}

/// The warning every command prints for an environment that was not clean.
impl std::fmt::Display for SanitizeReport {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "{} texel(s) with NaN/Inf set to black, {} with negative channels clamped to 0",
            self.non_finite, self.negative
        )
    }
}

/// Applies the NaN / negative policy in place and reports what it changed.
pub fn sanitize(texels: &mut [Rgb]) -> SanitizeReport {
    let mut report = SanitizeReport::default();
    for t in texels {
        if t.iter().any(|c| !c.is_finite()) {
            *t = [0.0; 3];
            report.non_finite += 1;
        } else if t.iter().any(|&c| c < 0.0) {
            for c in t.iter_mut() {
                *c = c.max(0.0);
            }
            report.negative += 1;
        }
    }
    report
}

fn check_dims(name: &str, width: usize, height: usize) -> Result<(), EnvError> {
    let reason = if width == 0 || height == 0 {
        "empty"
    } else if width > MAX_IMAGE_DIM || height > MAX_IMAGE_DIM {
        "larger than MAX_IMAGE_DIM"
    } else {
        return Ok(());
    };
    Err(EnvError::BadDimensions {
        name: name.to_string(),
        width,
        height,
        reason,
    })
}

/// A value for an error message: `inf` from an f32 sum means it overflowed.
fn magnitude(value: f32) -> String {
    if value.is_nan() {
        "not a number (NaN)".into()
    } else if value.is_infinite() {
        format!("beyond f32's range (above {:e})", f32::MAX)
    } else {
        format!("{value:e}")
    }
}
