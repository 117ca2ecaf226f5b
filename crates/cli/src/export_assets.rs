//! `shadeloom export-assets MATERIAL.ron -o DIR [--host three|three-tsl] [--env FILE.hdr]`: a
//! material for a web page. Writes into DIR
//! - `<stem>.js`, the material's three.js module (as `compile --host three` writes it: a
//!   `ShaderMaterial` for `WebGLRenderer`; with `--host three-tsl`, as `compile --host
//!   three-tsl` writes it: TSL for both backends of `WebGPURenderer`);
//! - `<stem>.assets.json`, its manifest: per texture uniform, the source the material names,
//!   the file that holds it, its format, dimension and colour space;
//! - `<stem>.assets/`, one file per texture source: PNG for 8-bit 2D textures, KTX2 (RGBA16F
//!   or RGBA8, every mip level) for float and cube textures;
//! - `shadeloom-loader.js`, whose `loadMaterial(THREE, "<stem>.js")` (the `three` module) or
//!   `loadNodeMaterial(THREE, TSL, "<stem>.js")` / `loadSlots(THREE, TSL, "<stem>.js")` (the
//!   `three-tsl` module) fetches them with three's loaders and returns the ready material. The
//!   files are the same for both hosts; the loader turns them into each renderer's convention
//!   (cube faces, mip records), so the manifest names the host it was written for.
//!
//! The texels are the wgpu renderer's: patterns and files through
//! `shadeloom_assets::texture::{pattern_texture, file_texture}`, the environment roles baked
//! from `--env` with the renderer's default [`EnvironmentOptions`]. `@mesh.*` sources are the
//! mesh's own maps (a glTF's, from three's GLTFLoader): the manifest lists them without a file
//! and the loader asks for them.

use crate::compile::try_load_and_compile_for;
use crate::input::{self, Staged};
use shadeloom_assets::TextureData;
use shadeloom_assets::texture::{self, Texels};
use shadeloom_core::back;
use shadeloom_core::{ColorSpace, SceneInfo, TextureDesc, TextureDimension};
use shadeloom_wgpu::env::{EnvironmentMaps, EnvironmentOptions};
use shadeloom_wgpu::material::ENVIRONMENT_ROLES;
use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

/// The loader every exported page imports (see its header).
pub const LOADER: &str = include_str!("export_assets/loader.js");
pub const LOADER_FILE: &str = "shadeloom-loader.js";

/// The module `export-assets` writes, and the loader function that reads it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum ExportHost {
    /// `ShaderMaterial` for `WebGLRenderer`: `loadMaterial(THREE, url)`.
    Three,
    /// TSL for `WebGPURenderer` (WebGPU and WebGL 2 backends): `loadNodeMaterial(THREE, TSL,
    /// url)` or `loadSlots(THREE, TSL, url)`.
    #[value(name = "three-tsl")]
    ThreeTsl,
}

impl ExportHost {
    /// The host's registered name (`--host` of `compile`), also the manifest's `host`.
    pub fn name(self) -> &'static str {
        match self {
            ExportHost::Three => "three",
            ExportHost::ThreeTsl => "three-tsl",
        }
    }
}

#[derive(Debug, clap::Args)]
pub struct ExportAssetsArgs {
    /// The RON material file.
    pub material: PathBuf,
    /// The directory to write the module, its manifest, its textures and the loader into.
    #[arg(short, long)]
    pub output: PathBuf,
    /// The module to write: `three` (ShaderMaterial, WebGLRenderer) or `three-tsl` (TSL,
    /// WebGPURenderer).
    #[arg(long, value_enum, default_value = "three")]
    pub host: ExportHost,
    /// The equirect HDR / EXR environment behind `@environment`, `@irradiance` and
    /// `@specular` (baked as `render --env` bakes it). Needed when the material reads one.
    #[arg(long)]
    pub env: Option<PathBuf>,
    #[command(flatten)]
    pub input: crate::input::InputArgs,
}

/// One texture of the manifest.
#[derive(Debug, Clone, serde::Serialize)]
#[serde(rename_all = "camelCase")]
struct ManifestTexture {
    source: String,
    /// Relative to the module; `None` for a `@mesh.*` source.
    file: Option<String>,
    format: Option<&'static str>,
    dimension: &'static str,
    color_space: &'static str,
    nodes: Vec<String>,
}

#[derive(Debug, serde::Serialize)]
struct Manifest {
    material: String,
    /// The host the module was written for: the loader refuses the other one's function.
    host: &'static str,
    textures: BTreeMap<String, ManifestTexture>,
}

/// A texture file to write and how it is encoded.
struct AssetFile {
    /// Relative to the output directory (and the module).
    relative: String,
    data: TextureData,
    format: &'static str,
}

pub fn run(args: ExportAssetsArgs) -> Result<(), Box<dyn std::error::Error>> {
    let limits = args.input.limits();
    let stem = args
        .material
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .ok_or_else(|| format!("{}: not a file name", args.material.display()))?;
    let host_name = args.host.name();
    let host = shadeloom_core::Hosts::with_std()
        .get(host_name)
        .ok_or_else(|| format!("the {host_name} host is not registered"))?;
    let target = *host
        .targets()
        .first()
        .ok_or_else(|| format!("the {host_name} host has no target"))?;
    let material = try_load_and_compile_for(&args.material, &SceneInfo::default(), &limits, host)?;
    for d in &material.diagnostics {
        eprintln!("note: {d}");
    }
    if let Some(env) = &args.env {
        input::check_image_file(env, &limits, 12)?;
    }
    let module = back::write(&material, target)?;
    let module_text = module
        .first()
        .map(|f| f.contents.as_bytes())
        .ok_or_else(|| format!("the {host_name} host wrote no module"))?;

    let roots = args.input.roots(&args.material);
    let assets_dir = format!("{stem}.assets");
    let mut environment: Option<EnvironmentMaps> = None;
    // The maps only some materials read (the GGX chain, the DFG table) baked for this one.
    let env_options = EnvironmentOptions::default().for_materials([&material.reflection]);
    let mut files: Vec<AssetFile> = Vec::new();
    let mut file_of: BTreeMap<(String, TextureDimension, ColorSpace), usize> = BTreeMap::new();
    let mut names = BTreeSet::new();
    let mut manifest = Manifest {
        material: format!("{stem}.js"),
        host: host_name,
        textures: BTreeMap::new(),
    };
    for (binding, desc, _) in material.reflection.textures() {
        let mut entry = ManifestTexture {
            source: desc.source.clone(),
            file: None,
            format: None,
            dimension: texture::dimension_name(desc.dimension),
            color_space: match desc.color_space {
                ColorSpace::Srgb => "srgb",
                ColorSpace::Linear => "linear",
            },
            nodes: binding.nodes.clone(),
        };
        if !desc.source.starts_with("@mesh.") {
            let key = (desc.source.clone(), desc.dimension, desc.color_space);
            let index = match file_of.get(&key) {
                Some(&i) => i,
                None => {
                    let name = unique(file_name(desc), &mut names);
                    let data = texels(
                        desc,
                        &binding.nodes,
                        &args,
                        &roots,
                        &limits,
                        (&env_options, &mut environment),
                    )?;
                    let format = if desc.dimension == TextureDimension::D2 && !data.is_float() {
                        "png"
                    } else {
                        "ktx2"
                    };
                    files.push(AssetFile {
                        relative: format!("{assets_dir}/{name}.{format}"),
                        data,
                        format,
                    });
                    file_of.insert(key, files.len() - 1);
                    files.len() - 1
                }
            };
            entry.format = Some(files[index].format);
            entry.file = Some(files[index].relative.clone());
        }
        manifest.textures.insert(binding.name.clone(), entry);
    }

    let module_path = args.output.join(format!("{stem}.js"));
    let manifest_path = args.output.join(format!("{stem}.assets.json"));
    let loader_path = args.output.join(LOADER_FILE);
    let texture_paths: Vec<PathBuf> = files
        .iter()
        .map(|f| args.output.join(&f.relative))
        .collect();
    let mut outputs: Vec<&Path> = vec![&module_path, &manifest_path, &loader_path];
    outputs.extend(texture_paths.iter().map(PathBuf::as_path));
    let mut inputs = vec![args.material.as_path()];
    inputs.extend(args.env.as_deref());
    input::check_outputs(&inputs, &outputs)?;

    let manifest_json = serde_json::to_string_pretty(&manifest)? + "\n";
    let mut staged = vec![
        Staged::with_bytes(&module_path, &module_text)?,
        Staged::with_bytes(&manifest_path, manifest_json.as_bytes())?,
        Staged::with_bytes(&loader_path, LOADER.as_bytes())?,
    ];
    for (file, path) in files.iter().zip(&texture_paths) {
        let s = Staged::new(path)?;
        write_texture(s.temp_path(), file)?;
        staged.push(s);
    }
    for s in staged {
        s.commit()?;
    }
    for path in outputs {
        println!("wrote {}", path.display());
    }
    Ok(())
}

/// The file name (without extension) a source is written as: the pattern or role without its
/// `@`, a file's stem, with the dimension for cube bindings and the colour space for linear
/// bindings of 8-bit sources, so that two bindings share a file only when they read the same
/// texels.
fn file_name(desc: &TextureDesc) -> String {
    let base = desc.source.trim_start_matches('@');
    let base = Path::new(base)
        .file_stem()
        .map(|s| s.to_string_lossy().replace("{face}", "faces"))
        .unwrap_or_else(|| base.to_string());
    let safe: String = base
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '-' {
                c
            } else {
                '_'
            }
        })
        .collect();
    let dimension = match desc.dimension {
        TextureDimension::D2 => "",
        TextureDimension::Cube => "_cube",
    };
    // The environment's maps are float, read the same in either colour space.
    let space = match desc.color_space {
        ColorSpace::Linear if !ENVIRONMENT_ROLES.contains(&desc.source.as_str()) => "_linear",
        _ => "",
    };
    format!("{safe}{dimension}{space}")
}

/// `name`, or `name_2`, `name_3`, .. when another source took it (two files with one stem).
fn unique(name: String, taken: &mut BTreeSet<String>) -> String {
    let mut candidate = name.clone();
    let mut n = 1;
    while !taken.insert(candidate.clone()) {
        n += 1;
        candidate = format!("{name}_{n}");
    }
    candidate
}

/// The texels the wgpu renderer would bind for `desc`.
fn texels(
    desc: &TextureDesc,
    nodes: &[String],
    args: &ExportAssetsArgs,
    roots: &shadeloom_core::input::AssetRoots,
    limits: &shadeloom_core::Limits,
    (options, environment): (&EnvironmentOptions, &mut Option<EnvironmentMaps>),
) -> Result<TextureData, Box<dyn std::error::Error>> {
    let who = || {
        format!(
            "texture `{}` of node{} {}",
            desc.source,
            if nodes.len() == 1 { "" } else { "s" },
            nodes.join(", ")
        )
    };
    if ENVIRONMENT_ROLES.contains(&desc.source.as_str()) {
        let env = args.env.as_ref().ok_or_else(|| {
            format!(
                "{}: needs the scene environment; pass --env FILE.hdr",
                who()
            )
        })?;
        if environment.is_none() {
            let maps = EnvironmentMaps::load(env, options)?;
            if !maps.sanitized.is_clean() {
                eprintln!("warning: {}: {}", env.display(), maps.sanitized);
            }
            *environment = Some(maps);
        }
        let maps = environment.as_ref().expect("baked above");
        match maps.role(&desc.source, desc.dimension) {
            Some(Ok(data)) => return Ok(data.clone()),
            Some(Err(option)) => {
                return Err(
                    format!("{}: the environment was baked without its {option}", who()).into(),
                );
            }
            None => {}
        }
    }
    if desc.source.starts_with('@') {
        return match texture::pattern_texture(&desc.source, desc.dimension, desc.color_space) {
            Some(data) => Ok(data?),
            None => Err(format!(
                "{}: unknown role; known: {}, {}, @mesh.*",
                who(),
                ENVIRONMENT_ROLES.join(", "),
                texture::PATTERNS.join(", ")
            )
            .into()),
        };
    }
    texture::file_texture(
        roots,
        &desc.source,
        desc.dimension,
        desc.color_space,
        limits,
    )
    .map_err(|e| format!("{}: {e}", who()).into())
}

/// Writes `file` to `path`: the base level as PNG (three makes the mips of images), or every
/// level as KTX2 (half floats for float data).
fn write_texture(path: &Path, file: &AssetFile) -> Result<(), Box<dyn std::error::Error>> {
    if file.format == "png" {
        let base = file.data.base_level();
        let Texels::Unorm8(bytes) = base.texels else {
            return Err(format!("{}: float texels cannot be a PNG", file.relative).into());
        };
        image::RgbaImage::from_raw(base.width, base.height, bytes)
            .ok_or_else(|| format!("{}: texel count", file.relative))?
            .save_with_format(path, image::ImageFormat::Png)
            .map_err(|e| format!("cannot write {}: {e}", file.relative))?;
        return Ok(());
    }
    texture::save_ktx2_half(path, &file.data)?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn desc(source: &str, dimension: TextureDimension, color_space: ColorSpace) -> TextureDesc {
        TextureDesc {
            source: source.into(),
            dimension,
            color_space,
            address: shadeloom_core::AddressMode::Repeat,
        }
    }

    #[test]
    fn two_files_with_one_stem_get_two_names() {
        let mut taken = BTreeSet::new();
        let names: Vec<String> = ["x", "x", "x"]
            .iter()
            .map(|n| unique(n.to_string(), &mut taken))
            .collect();
        assert_eq!(names, ["x", "x_2", "x_3"]);
    }

    #[test]
    fn sources_that_read_other_texels_get_other_files() {
        let names: Vec<String> = [
            desc("@bricks_albedo", TextureDimension::D2, ColorSpace::Srgb),
            desc("@bricks_albedo", TextureDimension::D2, ColorSpace::Linear),
            desc("@bricks_albedo", TextureDimension::Cube, ColorSpace::Srgb),
            desc("@environment", TextureDimension::Cube, ColorSpace::Linear),
            desc("@environment", TextureDimension::D2, ColorSpace::Linear),
            desc(
                "textures/sky_{face}.png",
                TextureDimension::Cube,
                ColorSpace::Srgb,
            ),
            desc("../a b.png", TextureDimension::D2, ColorSpace::Srgb),
        ]
        .iter()
        .map(file_name)
        .collect();
        assert_eq!(
            names,
            [
                "bricks_albedo",
                "bricks_albedo_linear",
                "bricks_albedo_cube",
                "environment_cube",
                "environment",
                "sky_faces_cube",
                "a_b"
            ]
        );
    }

    #[test]
    fn the_loader_reads_the_manifest_the_command_writes() {
        // The loader's field names are the manifest's (camelCase), and it fetches
        // `<stem>.assets.json` beside the module, as `run` names it.
        let entry = serde_json::to_value(ManifestTexture {
            source: "@uv".into(),
            file: Some("m.assets/uv.png".into()),
            format: Some("png"),
            dimension: "2d",
            color_space: "srgb",
            nodes: vec!["n".into()],
        })
        .unwrap();
        for key in ["file", "format", "colorSpace", "source"] {
            assert!(entry.get(key).is_some(), "{key}");
            assert!(LOADER.contains(&format!("t.{key}")), "loader reads t.{key}");
        }
        assert!(LOADER.contains(".assets.json"));
        let manifest = serde_json::to_value(Manifest {
            material: "m.js".into(),
            host: ExportHost::ThreeTsl.name(),
            textures: BTreeMap::new(),
        })
        .unwrap();
        assert!(manifest.get("host").is_some() && LOADER.contains("manifest.host"));
        // Each host's name as the loader compares it.
        for host in [ExportHost::Three, ExportHost::ThreeTsl] {
            assert!(
                LOADER.contains(&format!("\"{}\"", host.name())),
                "{}",
                host.name()
            );
        }
    }
}
