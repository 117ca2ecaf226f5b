//! The texels behind a material's texture bindings, made once on the CPU and handed to both
//! renders: uploaded to wgpu as named textures of a [`TextureResources`] (so the wgpu render
//! cannot fetch anything else), and written into the page as base64 for the WebGL 2 harness.
//! Sources: the generated `@` patterns, the scene environment baked from a bundled HDR
//! (its roles: `@environment` / `@irradiance` / `@specular` / `@specular_ggx` / `@dfg`, small
//! sizes so the page stays a few MB), and
//! stand-ins for a glTF asset's `@mesh.*` maps (patterns of the same kind).

use shadeloom_assets::texture::{self, Texels, TextureData};
use shadeloom_core::{ColorSpace, CompiledMaterial, TextureDesc, TextureDimension};
use shadeloom_techniques::precompute::prefilter::PrefilterOptions;
use shadeloom_wgpu::{EnvironmentMaps, EnvironmentOptions, Renderer, TextureResources};
use std::path::Path;

/// The environment both renders see: a bundled HDR, baked small.
pub fn environment() -> EnvironmentMaps {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/hdri/courtyard_256x128.hdr");
    let opts = EnvironmentOptions {
        cube_size: 32,
        irradiance_size: 8,
        irradiance_source_width: 64,
        specular: PrefilterOptions {
            base_size: 32,
            levels: 6,
            samples: 64,
            error_probes: 0,
            progress: false,
        },
        equirect: true,
        // `gltf_pbr`'s GGX chain and DFG table.
        specular_ggx: Some(shadeloom_techniques::precompute::ggx::GgxOptions {
            base_size: 32,
            levels: 6,
            samples: 64,
            ..Default::default()
        }),
        dfg: Some(shadeloom_wgpu::env::DfgOptions {
            size: 16,
            samples: 128,
        }),
    };
    EnvironmentMaps::load(&path, &opts).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// A glTF asset's maps, stood in for by patterns of the same kind and color space.
fn mesh_stand_in(source: &str) -> Option<&'static str> {
    Some(match source {
        "@mesh.base_color" => "@bricks_albedo",
        "@mesh.normal" => "@bricks_normal",
        // R = u: an occlusion that varies across the screen.
        "@mesh.occlusion" => "@uv",
        // G = roughness and B = metallic (glTF's channels) from the brick heights: both vary
        // across the screen and stay away from roughness 0, whose mirror-sharp highlight is
        // a few pixels wide and differs between GPUs' rounding by more than the bound.
        "@mesh.metallic_roughness" => "@bricks_height",
        "@mesh.emissive" => "@bricks_albedo",
        _ => return None,
    })
}

/// The data TextureResources would resolve `desc` to, made here so the page gets the same.
fn texture_data(desc: &TextureDesc, env: &EnvironmentMaps, base_dir: &Path) -> TextureData {
    let srgb = desc.color_space == ColorSpace::Srgb;
    if let Some(baked) = env.role(&desc.source, desc.dimension) {
        return baked
            .unwrap_or_else(|option| panic!("{}: baked without {option}", desc.source))
            .clone();
    }
    let pattern = mesh_stand_in(&desc.source).unwrap_or(&desc.source);
    let data = if pattern.starts_with('@') {
        texture::pattern(pattern, srgb).unwrap_or_else(|| panic!("no pattern {pattern}"))
    } else {
        texture::load_file(&base_dir.join(pattern), desc.dimension, desc.color_space)
            .unwrap_or_else(|e| panic!("{pattern}: {e}"))
    };
    match (desc.dimension, data.layers) {
        // A pattern on every face, as TextureResources does for a cube binding.
        (TextureDimension::Cube, 1) => {
            let face = data.base_level();
            TextureData::cube_from_faces(std::array::from_fn(|_| face.clone()))
                .unwrap()
                .with_mips()
        }
        _ if data.mip_levels == 1 => data.with_mips(),
        _ => data,
    }
}

/// Every texture of `m`: the wgpu resources holding exactly these texels, and the page's JSON
/// (keyed by the reflection's texture binding name). `flip_rows` hands the page each image
/// upside down: the negative control, which must fail the comparison. `level_zero_only` drops
/// every mip level but the first on both sides (no level-of-detail choice left to the driver).
pub fn textures(
    renderer: &Renderer,
    m: &CompiledMaterial,
    env: &EnvironmentMaps,
    base_dir: &Path,
    flip_rows: bool,
    level_zero_only: bool,
) -> (TextureResources, serde_json::Value) {
    let mut resources = TextureResources::new(base_dir);
    let mut page = serde_json::Map::new();
    // The wgpu upload's float format: with 16-bit floats the page uploads the same f32 texels
    // to RGBA16F and the driver rounds them.
    let float32 =
        renderer.float_texture_format() == shadeloom_wgpu::wgpu::TextureFormat::Rgba32Float;
    for (binding, desc, _) in m.reflection.textures() {
        let data = texture_data(desc, env, base_dir);
        let data = if level_zero_only {
            level_zero(&data)
        } else {
            data
        };
        let gpu = renderer.upload_texture(&data, &desc.source).unwrap();
        resources.insert(desc.source.clone(), gpu);
        page.insert(
            binding.name.clone(),
            texture_json(&data, desc, float32, flip_rows),
        );
    }
    (resources, serde_json::Value::Object(page))
}

/// `data` without its mip chain, every layer kept.
fn level_zero(data: &TextureData) -> TextureData {
    let texels = match &data.texels {
        Texels::Unorm8(v) => Texels::Unorm8(
            (0..data.layers)
                .flat_map(|l| v[data.level_range(l, 0)].to_vec())
                .collect(),
        ),
        Texels::Float(v) => Texels::Float(
            (0..data.layers)
                .flat_map(|l| v[data.level_range(l, 0)].to_vec())
                .collect(),
        ),
    };
    TextureData::new(data.width, data.height, data.layers, 1, data.srgb, texels).unwrap()
}

fn texture_json(
    data: &TextureData,
    desc: &TextureDesc,
    float32: bool,
    flip_rows: bool,
) -> serde_json::Value {
    // Level by level, layer by layer: `images[layer][level]`, rows top first.
    let images: Vec<Vec<String>> = (0..data.layers)
        .map(|layer| {
            (0..data.mip_levels)
                .map(|level| {
                    let range = data.level_range(layer, level);
                    let row = texture::mip_extent(data.width, level) as usize * 4;
                    let bytes: Vec<u8> = match &data.texels {
                        Texels::Unorm8(v) => rows(&v[range], row, flip_rows),
                        Texels::Float(v) => rows(&v[range], row, flip_rows)
                            .into_iter()
                            .flat_map(f32::to_le_bytes)
                            .collect(),
                    };
                    base64::encode(&bytes)
                })
                .collect()
        })
        .collect();
    let format = match (&data.texels, data.srgb) {
        (Texels::Unorm8(_), true) => "srgb8_alpha8",
        (Texels::Unorm8(_), false) => "rgba8",
        (Texels::Float(_), _) if float32 => "rgba32f",
        (Texels::Float(_), _) => "rgba16f",
    };
    serde_json::json!({
        "source": desc.source,
        "dimension": match desc.dimension { TextureDimension::D2 => "2d", TextureDimension::Cube => "cube" },
        "width": data.width,
        "height": data.height,
        "format": format,
        "images": images,
    })
}

fn rows<T: Copy>(texels: &[T], row: usize, flip: bool) -> Vec<T> {
    if flip {
        texels.chunks(row).rev().flatten().copied().collect()
    } else {
        texels.to_vec()
    }
}
