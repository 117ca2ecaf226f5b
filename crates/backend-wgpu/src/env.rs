//! The scene environment behind the `@environment`, `@irradiance`, `@specular`,
//! `@specular_ggx` and `@dfg` roles, baked from an equirect HDR image (read by
//! `shadeloom_assets::env`) with the techniques crate's precomputation (its conventions: see
//! `shadeloom_techniques::precompute`), then uploaded.
//!
//! Two specular chains, because their lobes are different functions of roughness:
//! `@specular` is the lecture's Phong-prefiltered chain (`env-lookup`, `ibl-combine`), and
//! `@specular_ggx` the GGX chain the `pbr` node's split sum reads (mip k at perceptual
//! roughness k / (levels - 1), [`RoughnessMapping::Linear`]: with the default 6 levels,
//! `pbr`'s `max_lod` 5). Reading the Phong chain as GGX is wrong by tens of percent (a
//! roughness 0.4 metal: 34% mean error against three.js, 16% with the GGX chain,
//! `tests/hosts/three_pbr.rs`). `@dfg` is the split sum's DFG table
//! ([`dfg_lut`]; environment-independent, but baked with it so that one object holds
//! everything an IBL material reads). The equirect, the GGX chain and the table are baked only
//! when a material reads them ([`EnvironmentOptions::for_materials`]).

use crate::error::RenderError;
use crate::renderer::{GpuTexture, Renderer};
use shadeloom_assets::env::{CubeImage, EquirectImage, SanitizeReport};
use shadeloom_assets::{Texels, TextureData, TextureError};
use shadeloom_core::TextureDimension;
use shadeloom_core::reflect::Reflection;
use shadeloom_techniques::precompute::ggx::{GgxOptions, RoughnessMapping, dfg_lut, prefilter_ggx};
use shadeloom_techniques::precompute::irradiance::irradiance_cube_brute_force;
use shadeloom_techniques::precompute::prefilter::{PrefilterOptions, prefilter_specular};
use std::path::Path;

/// The role of the Phong-prefiltered chain (the lecture's).
pub const SPECULAR: &str = "@specular";
/// The role of the GGX-prefiltered chain (the `pbr` node's).
pub const SPECULAR_GGX: &str = "@specular_ggx";
/// The role of the split-sum DFG table (R = A, G = B).
pub const DFG: &str = "@dfg";

/// The `@specular_ggx` chain baked when a material reads it and the options name none: the
/// Phong chain's sizes (base 64, 6 levels: `pbr`'s `max_lod` 5), 256 half vectors a texel
/// (the GGX lobe is wider than Phong's at equal roughness, so it gets more than Phong's 64).
pub const DEFAULT_GGX: GgxOptions = GgxOptions {
    base_size: 64,
    levels: 6,
    samples: 256,
    mapping: RoughnessMapping::Linear,
    lod_bias: 0.0,
};

/// The `@dfg` table baked when a material reads it and the options name none.
pub const DEFAULT_DFG: DfgOptions = DfgOptions {
    size: 32,
    samples: 512,
};

/// Size of the DFG table (texel (i, j) at N.V = i / (size - 1), r = j / (size - 1)) and its
/// importance samples per texel.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct DfgOptions {
    pub size: usize,
    pub samples: u32,
}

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
    /// The `@specular` chain (Phong lobes): mip k has perceptual roughness k / (levels - 1),
    /// see `shadeloom_techniques::precompute::prefilter`.
    pub specular: PrefilterOptions,
    /// The `@specular_ggx` chain (`None`: not baked; a material reading it then fails with
    /// [`TextureSourceError::NotBaked`](crate::error::TextureSourceError::NotBaked)).
    pub specular_ggx: Option<GgxOptions>,
    /// The `@dfg` table (`None`: not baked).
    pub dfg: Option<DfgOptions>,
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
            specular_ggx: None,
            dfg: None,
        }
    }
}

/// Whether any of the bindings reads `role` (at `dimension`, when given).
fn reads(reflections: &[&Reflection], role: &str, dimension: Option<TextureDimension>) -> bool {
    reflections.iter().any(|r| {
        r.textures().any(|(_, desc, _)| {
            desc.source == role && dimension.is_none_or(|d| desc.dimension == d)
        })
    })
}

impl EnvironmentOptions {
    /// These options with each map only some materials read (the full-size equirect, the GGX
    /// chain, the DFG table) baked exactly when one of `reflections` reads it: the sizes
    /// given here where set, else [`DEFAULT_GGX`] / [`DEFAULT_DFG`].
    pub fn for_materials<'a>(
        mut self,
        reflections: impl IntoIterator<Item = &'a Reflection>,
    ) -> Self {
        let all: Vec<&Reflection> = reflections.into_iter().collect();
        self.equirect = reads(&all, "@environment", Some(TextureDimension::D2));
        self.specular_ggx = reads(&all, SPECULAR_GGX, None)
            .then(|| self.specular_ggx.clone().unwrap_or(DEFAULT_GGX));
        self.dfg = reads(&all, DFG, None).then(|| self.dfg.unwrap_or(DEFAULT_DFG));
        self
    }

    /// Turns on each optional map `reflection` reads and these options leave out (never
    /// off); true when one was turned on, i.e. an environment baked with the old options
    /// lacks it (the viewer's bakes grow with the materials it is shown).
    pub fn widen_for(&mut self, reflection: &Reflection) -> bool {
        let needed = self.clone().for_materials([reflection]);
        let mut widened = false;
        if needed.equirect && !self.equirect {
            self.equirect = true;
            widened = true;
        }
        if self.specular_ggx.is_none() && needed.specular_ggx.is_some() {
            self.specular_ggx = needed.specular_ggx;
            widened = true;
        }
        if self.dfg.is_none() && needed.dfg.is_some() {
            self.dfg = needed.dfg;
            widened = true;
        }
        widened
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
    /// The GGX chain, mip k at perceptual roughness `specular_ggx_roughness[k]` (`None` when
    /// [`EnvironmentOptions::specular_ggx`] is).
    pub specular_ggx: Option<TextureData>,
    pub specular_ggx_roughness: Vec<f32>,
    /// The DFG table as an RG float texture (`None` when [`EnvironmentOptions::dfg`] is).
    pub dfg: Option<TextureData>,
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

/// Cube levels (base first) as one float cube texture with that mip chain.
fn chain_texture<'a>(
    levels: impl Iterator<Item = &'a CubeImage> + Clone,
) -> Result<TextureData, TextureError> {
    let first = levels
        .clone()
        .next()
        .ok_or_else(|| TextureError::Other("prefilter produced no levels".into()))?;
    let size = first.size() as u32;
    let mut out = Vec::new();
    for face in 0..6 {
        for level in levels.clone() {
            rgb_to_rgba(&level.faces()[face], &mut out);
        }
    }
    Ok(TextureData::new(
        size,
        size,
        6,
        levels.count() as u32,
        false,
        Texels::Float(out),
    )?)
}

/// The DFG table as a float 2D texture (R = A, G = B).
pub fn dfg_texture(opts: &DfgOptions) -> TextureData {
    let lut = dfg_lut(opts.size, opts.samples);
    TextureData {
        width: lut.width as u32,
        height: lut.height as u32,
        layers: 1,
        mip_levels: 1,
        srgb: false,
        texels: Texels::Float(lut.texels.iter().flat_map(|t| t.to_array()).collect()),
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
        let specular = chain_texture(pre.levels.iter().map(|l| &l.cube))?;
        let ggx = opts
            .specular_ggx
            .as_ref()
            .map(|o| prefilter_ggx(env, o))
            .transpose()
            .map_err(|e| TextureError::Other(format!("GGX chain: {e}")))?;
        let specular_ggx = ggx
            .as_ref()
            .map(|c| chain_texture(c.levels.iter().map(|l| &l.cube)))
            .transpose()?;
        Ok(EnvironmentMaps {
            equirect: opts.equirect.then(|| equirect_texture(env).with_mips()),
            cube,
            irradiance,
            specular,
            specular_roughness: pre.levels.iter().map(|l| l.roughness).collect(),
            specular_ggx,
            specular_ggx_roughness: ggx
                .map(|c| c.levels.iter().map(|l| l.roughness).collect())
                .unwrap_or_default(),
            dfg: opts.dfg.as_ref().map(dfg_texture),
            sanitized: SanitizeReport::default(),
        })
    }

    /// The baked texture of environment role `role` read as `dimension`: `None` for a source
    /// that is no environment role, `Some(Err(option))` for a map these options did not bake
    /// (`option` names the [`EnvironmentOptions`] field). The one home of the role table, which
    /// the uploaded [`Environment::role`] mirrors.
    pub fn role(
        &self,
        role: &str,
        dimension: TextureDimension,
    ) -> Option<Result<&TextureData, &'static str>> {
        Some(match (role, dimension) {
            ("@environment", TextureDimension::D2) => self.equirect.as_ref().ok_or("equirect"),
            ("@environment", _) => Ok(&self.cube),
            ("@irradiance", _) => Ok(&self.irradiance),
            (SPECULAR, _) => Ok(&self.specular),
            (SPECULAR_GGX, _) => self.specular_ggx.as_ref().ok_or("specular_ggx"),
            (DFG, _) => self.dfg.as_ref().ok_or("dfg"),
            _ => return None,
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
    pub specular_ggx: Option<GpuTexture>,
    pub specular_ggx_roughness: Vec<f32>,
    pub dfg: Option<GpuTexture>,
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
            specular: renderer.upload_texture(&maps.specular, SPECULAR)?,
            specular_roughness: maps.specular_roughness.clone(),
            specular_ggx: maps
                .specular_ggx
                .as_ref()
                .map(|t| renderer.upload_texture(t, SPECULAR_GGX))
                .transpose()?,
            specular_ggx_roughness: maps.specular_ggx_roughness.clone(),
            dfg: maps
                .dfg
                .as_ref()
                .map(|t| renderer.upload_texture(t, DFG))
                .transpose()?,
            sanitized: maps.sanitized,
        })
    }

    /// The uploaded texture of `role` (as [`EnvironmentMaps::role`]).
    pub fn role(
        &self,
        role: &str,
        dimension: TextureDimension,
    ) -> Option<Result<GpuTexture, &'static str>> {
        let baked = |t: &Option<GpuTexture>, option| t.clone().ok_or(option);
        Some(match (role, dimension) {
            ("@environment", TextureDimension::D2) => baked(&self.equirect, "equirect"),
            ("@environment", _) => Ok(self.cube.clone()),
            ("@irradiance", _) => Ok(self.irradiance.clone()),
            (SPECULAR, _) => Ok(self.specular.clone()),
            (SPECULAR_GGX, _) => baked(&self.specular_ggx, "specular_ggx"),
            (DFG, _) => baked(&self.dfg, "dfg"),
            _ => return None,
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
