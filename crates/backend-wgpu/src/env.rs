//! The scene environment behind the `@environment`, `@irradiance` and `@specular` roles, baked
//! from an equirect HDR image (read by `shadeloom_assets::env`) with the techniques crate's
//! precomputation (its conventions: see `shadeloom_techniques::precompute`), then uploaded.

use crate::error::RenderError;
use crate::renderer::{GpuTexture, Renderer};
use shadeloom_assets::env::{CubeImage, EquirectImage, SanitizeReport};
use shadeloom_assets::{Texels, TextureData, TextureError};
use shadeloom_techniques::precompute::irradiance::irradiance_cube_brute_force;
use shadeloom_techniques::precompute::prefilter::{PrefilterOptions, prefilter_specular};
use std::path::Path;

/// Sizes of the baked maps.
#[derive(Debug, Clone)]
pub struct EnvironmentOptions {
    /// Face size of the `@environment` cube (mips are box filtered).
    pub cube_size: usize,
    /// Face size of the `@irradiance` cube (brute-force cosine convolution).
    pub irradiance_size: usize,
    /// The source is box-downsampled to at most this width before the irradiance convolution
    /// (integrals are preserved; the cost is 6 size^2 x source texels).
    pub irradiance_source_width: usize,
    /// The `@specular` chain: mip k has perceptual roughness k / (levels - 1), see
    /// `shadeloom_techniques::precompute::prefilter`.
    pub specular: PrefilterOptions,
    /// Make the `@environment` 2D texture (the source at full size with its mips, by far the
    /// largest map: 715 MB for 8192 x 4096). `render` turns it off for a material that does
    /// not read it; a material that does then fails with
    /// [`TextureSourceError::NotBaked`](crate::error::TextureSourceError::NotBaked).
    pub equirect: bool,
}

impl Default for EnvironmentOptions {
    fn default() -> Self {
        EnvironmentOptions {
            cube_size: 256,
            irradiance_size: 16,
            irradiance_source_width: 128,
            specular: PrefilterOptions {
                base_size: 64,
                levels: 6,
                samples: 64,
                error_probes: 0,
                progress: false,
            },
            equirect: true,
        }
    }
}

/// The baked maps on the CPU (float, linear).
#[derive(Debug, Clone)]
pub struct EnvironmentMaps {
    /// 2D equirect with a box-filtered mip chain (`None` when [`EnvironmentOptions::equirect`]
    /// is off).
    pub equirect: Option<TextureData>,
    pub cube: TextureData,
    pub irradiance: TextureData,
    /// Mip k prefiltered for roughness `specular_roughness[k]`; sample with an explicit LOD.
    pub specular: TextureData,
    pub specular_roughness: Vec<f32>,
    /// What loading changed in the source texels (NaN/Inf to black, negatives to 0): callers
    /// warn when it is not clean, as the bakes do.
    pub sanitized: SanitizeReport,
}

fn rgb_to_rgba(texels: &[[f32; 3]], out: &mut Vec<f32>) {
    for t in texels {
        out.extend([t[0], t[1], t[2], 1.0]);
    }
}

/// A techniques-crate cube as a float cube texture (base level only).
pub fn cube_texture(cube: &CubeImage) -> TextureData {
    let n = cube.size() as u32;
    let mut out = Vec::with_capacity(cube.size() * cube.size() * 24);
    for face in cube.faces() {
        rgb_to_rgba(face, &mut out);
    }
    TextureData {
        width: n,
        height: n,
        layers: 6,
        mip_levels: 1,
        srgb: false,
        texels: Texels::Float(out),
    }
}

/// A techniques-crate equirect as a float 2D texture (base level only).
pub fn equirect_texture(env: &EquirectImage) -> TextureData {
    let mut out = Vec::with_capacity(env.width() * env.height() * 4);
    rgb_to_rgba(env.texels(), &mut out);
    TextureData {
        width: env.width() as u32,
        height: env.height() as u32,
        layers: 1,
        mip_levels: 1,
        srgb: false,
        texels: Texels::Float(out),
    }
}

impl EnvironmentMaps {
    pub fn from_equirect(
        env: &EquirectImage,
        opts: &EnvironmentOptions,
    ) -> Result<Self, TextureError> {
        let cube = cube_texture(&env.to_cube(opts.cube_size.max(1))).with_mips();
        // Halved straight from `env`: no full-size copy of the source.
        let mut small: Option<EquirectImage> = None;
        loop {
            let current = small.as_ref().unwrap_or(env);
            if current.width() <= opts.irradiance_source_width.max(2) {
                break;
            }
            match current.downsample2() {
                Some(next) => small = Some(next),
                None => break,
            }
        }
        let irradiance = cube_texture(&irradiance_cube_brute_force(
            small.as_ref().unwrap_or(env),
            opts.irradiance_size.max(1),
            false,
        ));
        drop(small);
        let pre = prefilter_specular(env, &opts.specular)
            .map_err(|e| TextureError::Other(e.to_string()))?;
        let size = pre
            .levels
            .first()
            .map(|l| l.size as u32)
            .ok_or_else(|| TextureError::Other("prefilter produced no levels".into()))?;
        let mut out = Vec::new();
        for face in 0..6 {
            for level in &pre.levels {
                rgb_to_rgba(&level.cube.faces()[face], &mut out);
            }
        }
        let specular = TextureData::new(
            size,
            size,
            6,
            pre.levels.len() as u32,
            false,
            Texels::Float(out),
        )?;
        Ok(EnvironmentMaps {
            equirect: opts.equirect.then(|| equirect_texture(env).with_mips()),
            cube,
            irradiance,
            specular,
            specular_roughness: pre.levels.iter().map(|l| l.roughness).collect(),
            sanitized: SanitizeReport::default(),
        })
    }

    /// Loads an equirect `.hdr` / `.exr` (non-finite texels become black, see
    /// `shadeloom_assets::env`) and bakes it.
    pub fn load(path: &Path, opts: &EnvironmentOptions) -> Result<Self, TextureError> {
        let loaded =
            shadeloom_assets::env::load_equirect(path).map_err(|e| TextureError::Decode {
                path: path.to_path_buf(),
                message: e.to_string(),
            })?;
        let mut maps = Self::from_equirect(&loaded.image, opts)?;
        maps.sanitized = loaded.report;
        Ok(maps)
    }
}

/// The environment on the GPU.
#[derive(Debug, Clone)]
pub struct Environment {
    /// `None` when the maps were baked without it ([`EnvironmentOptions::equirect`]).
    pub equirect: Option<GpuTexture>,
    pub cube: GpuTexture,
    pub irradiance: GpuTexture,
    pub specular: GpuTexture,
    pub specular_roughness: Vec<f32>,
    /// Carried from [`EnvironmentMaps::sanitized`].
    pub sanitized: SanitizeReport,
}

impl Environment {
    pub fn upload(renderer: &Renderer, maps: &EnvironmentMaps) -> Result<Self, RenderError> {
        Ok(Environment {
            equirect: maps
                .equirect
                .as_ref()
                .map(|e| renderer.upload_texture(e, "@environment (equirect)"))
                .transpose()?,
            cube: renderer.upload_texture(&maps.cube, "@environment (cube)")?,
            irradiance: renderer.upload_texture(&maps.irradiance, "@irradiance")?,
            specular: renderer.upload_texture(&maps.specular, "@specular")?,
            specular_roughness: maps.specular_roughness.clone(),
            sanitized: maps.sanitized,
        })
    }

    /// Loads, bakes and uploads an equirect HDR file.
    pub fn load(
        renderer: &Renderer,
        path: &Path,
        opts: &EnvironmentOptions,
    ) -> Result<Self, RenderError> {
        let maps = EnvironmentMaps::load(path, opts).map_err(|error| RenderError::Texture {
            node: None,
            location: None,
            binding: "environment".into(),
            source_name: path.display().to_string(),
            error: Box::new(error.into()),
        })?;
        Self::upload(renderer, &maps)
    }
}
