//! Reading and compiling a `.ron` file for one of core's Bevy hosts, and its textures' sampler
//! state: the core of [`crate::ShadeloomLoader`].

use bevy::asset::LoadContext;
use bevy::asset::io::Reader;
use bevy::image::{
    ImageAddressMode, ImageFilterMode, ImageLoaderSettings, ImageSampler, ImageSamplerDescriptor,
};
use bevy::prelude::*;
use bevy::shader::Shader;
use shadeloom_assets::texture::pattern_texture;
use shadeloom_core::back::Target;
use shadeloom_core::host::bevy as host;
use shadeloom_core::reflect::BindingKind;
use shadeloom_core::{ColorSpace, TextureDimension};

/// Why a `.ron` file does not load as a shadeloom material.
#[derive(Debug, thiserror::Error)]
pub enum LoadError {
    #[error("reading {path}: {message}")]
    Read { path: String, message: String },
    /// The RON file does not load (its position is in the message).
    #[error("{0}")]
    Material(String),
    /// The graph does not compile for Bevy: for the engine-lit extension, an output Bevy's
    /// `PbrInput` has no field for, or a texture the extension has no slot for (the node is
    /// named in the message).
    #[error(transparent)]
    Compile(Box<shadeloom_core::CompileError>),
    /// The environment image the file names (`environment: "sky.hdr"`) cannot be read,
    /// decoded or baked; `at` is the RON position of the field.
    #[error("{at}: environment `{path}`: {message}")]
    Environment {
        at: String,
        path: String,
        message: String,
    },
    /// A generated `@` pattern does not fit its binding.
    #[error("texture `{binding}` ({name}): {message}")]
    Texture {
        binding: String,
        name: String,
        message: String,
    },
}

impl From<shadeloom_core::CompileError> for LoadError {
    fn from(e: shadeloom_core::CompileError) -> Self {
        LoadError::Compile(Box::new(e))
    }
}

/// A `.ron` material compiled for one of core's Bevy hosts, with its shader and file textures
/// handed to the asset server.
pub(crate) struct LoadedRon {
    pub compiled: shadeloom_core::CompiledMaterial,
    /// The WESL fragment shader, the labelled sub-asset `#shader`.
    pub shader: Handle<Shader>,
    /// Per texture binding (`t0`, ...) its image: 2D file textures loading, generated `@`
    /// patterns made; roles and cube files `None`.
    pub textures: Vec<(String, Option<Handle<Image>>)>,
}

/// Reads and compiles the `.ron` file with core's host `host_name` (`bevy` or `bevy-lit`, the code
/// `shadeloom compile --host ...` runs); its WESL becomes the sub-asset `#shader`, each 2D
/// file texture is loaded relative to the file with the reflection's colour space and sampler,
/// and each generated `@` pattern becomes the sub-asset `#texture_<binding>`.
pub(crate) async fn load_ron(
    reader: &mut dyn Reader,
    load_context: &mut LoadContext<'_>,
    host_name: &str,
    settings: &crate::ShadeloomSettings,
) -> Result<LoadedRon, LoadError> {
    let path = load_context.path().to_string();
    let mut bytes = Vec::new();
    reader
        .read_to_end(&mut bytes)
        .await
        .map_err(|e| LoadError::Read {
            path: path.clone(),
            message: e.to_string(),
        })?;
    let text = String::from_utf8(bytes).map_err(|e| LoadError::Read {
        path: path.clone(),
        message: e.to_string(),
    })?;
    let registry = shadeloom_techniques::registry();
    let graph = shadeloom_core::material::load_str(&text, &path, &registry)
        .map_err(|e| LoadError::Material(e.to_string()))?;
    let hosts = shadeloom_core::Hosts::with_std();
    let bevy_host = hosts
        .get(host_name)
        .expect("core registers both Bevy hosts");
    // What the meshes carry: the occlusion attribute only where the app says so.
    let mesh = if settings.occlusion_attribute {
        host::mesh_attributes_with_occlusion()
    } else {
        host::mesh_attributes()
    };
    let compiled = shadeloom_core::compile_for(&graph, &mesh, bevy_host)?;
    let wesl = shadeloom_core::back::write(&compiled, Target::Wgsl)?
        .into_iter()
        .find(|f| f.extension == "wesl")
        .and_then(|f| f.contents.text().map(str::to_string))
        .expect("core's Bevy hosts write a .wesl file");
    let shader_path = format!("{path}.wesl");
    let shader = load_context.add_labeled_asset("shader", Shader::from_wesl(wesl, shader_path));

    let reflection = &compiled.reflection;
    let mut textures = Vec::new();
    for b in &reflection.bindings {
        let BindingKind::Texture { texture, .. } = &b.kind else {
            continue;
        };
        let sampler = sampler_descriptor(reflection, &b.name);
        let image = if texture.source.starts_with('@') {
            // Generated patterns are made here; the environment roles later, by the plugin
            // from the scene's `EnvironmentMapLight` (src/environment.rs: the scene, not the
            // file, knows them); `@specular` and the mesh's maps (`@mesh.*`) are the app's.
            match pattern_texture(&texture.source, texture.dimension, texture.color_space) {
                Some(Ok(data)) => {
                    let mips = reflection
                        .sampling
                        .iter()
                        .any(|s| s.texture == b.name && s.needs_mips);
                    let image = crate::patterns::pattern_image(&data, mips, sampler);
                    Some(load_context.add_labeled_asset(format!("texture_{}", b.name), image))
                }
                Some(Err(e)) => {
                    return Err(LoadError::Texture {
                        binding: b.name.clone(),
                        name: texture.source.clone(),
                        message: e.to_string(),
                    });
                }
                None => None,
            }
        } else if texture.dimension == TextureDimension::D2 {
            let srgb = texture.color_space == ColorSpace::Srgb;
            let file = load_context
                .path()
                .resolve_embed_str(&texture.source)
                .unwrap_or_else(|_| texture.source.clone().into());
            Some(
                load_context
                    .load_builder()
                    .with_settings(move |s: &mut ImageLoaderSettings| {
                        s.is_srgb = srgb;
                        s.sampler = ImageSampler::Descriptor(sampler.clone());
                    })
                    .load(file),
            )
        } else {
            None
        };
        textures.push((b.name.clone(), image));
    }
    if let Some(env) = &graph.environment {
        environment_roles(env, &compiled.reflection, &mut textures, load_context).await?;
    }
    Ok(LoadedRon {
        compiled,
        shader,
        textures,
    })
}

/// Reads the HDRI `env` (relative to the `.ron`) and bakes every environment role
/// `reflection`'s unset bindings read from it (src/hdri.rs), as labelled sub-assets
/// `#environment_<binding>` with the bindings' sampler state.
async fn environment_roles(
    env: &shadeloom_core::EnvironmentSource,
    reflection: &shadeloom_core::reflect::Reflection,
    textures: &mut [(String, Option<Handle<Image>>)],
    load_context: &mut LoadContext<'_>,
) -> Result<(), LoadError> {
    let at = env
        .location
        .as_ref()
        .map_or_else(|| load_context.path().to_string(), |l| l.to_string());
    let failed = |message: String| LoadError::Environment {
        at: at.clone(),
        path: env.path.clone(),
        message,
    };
    let path = load_context
        .path()
        .resolve_embed_str(&env.path)
        .map_err(|e| failed(e.to_string()))?;
    let bytes = load_context
        .read_asset_bytes(path.clone())
        .await
        .map_err(|e| failed(e.to_string()))?;
    let image = shadeloom_assets::env::decode_equirect(
        &bytes,
        &path.to_string(),
        shadeloom_assets::env::NonFinitePolicy::ReplaceWithZero,
    )
    .map_err(|e| failed(e.to_string()))?
    .image;
    for b in &reflection.bindings {
        let BindingKind::Texture { texture, .. } = &b.kind else {
            continue;
        };
        let Some(role) = crate::environment::Role::of(&texture.source, texture.dimension) else {
            continue;
        };
        let Some(slot) = textures
            .iter_mut()
            .find(|(n, h)| n == &b.name && h.is_none())
        else {
            continue;
        };
        let mut baked = crate::hdri::bake_role(&image, role).map_err(|e| failed(e.to_string()))?;
        baked.sampler = ImageSampler::Descriptor(sampler_descriptor(reflection, &b.name));
        slot.1 = Some(load_context.add_labeled_asset(format!("environment_{}", b.name), baked));
    }
    Ok(())
}

/// The sampler state the reflection's `sampling` asks of texture binding `texture` (`t0`,
/// ...): its address mode (cube maps clamp), linear filtering at every level.
pub fn sampler_descriptor(
    reflection: &shadeloom_core::reflect::Reflection,
    texture: &str,
) -> ImageSamplerDescriptor {
    let sampling = reflection.sampling.iter().find(|s| s.texture == texture);
    let address = match sampling.map(|s| s.address_mode) {
        Some("repeat") => ImageAddressMode::Repeat,
        Some("mirror_repeat") => ImageAddressMode::MirrorRepeat,
        _ => ImageAddressMode::ClampToEdge,
    };
    ImageSamplerDescriptor {
        address_mode_u: address,
        address_mode_v: address,
        address_mode_w: address,
        mag_filter: ImageFilterMode::Linear,
        min_filter: ImageFilterMode::Linear,
        mipmap_filter: ImageFilterMode::Linear,
        ..default()
    }
}
