//! The `.ron` asset loader: compiles the material with core's `bevy` host.

use crate::ShadeloomMaterial;
use bevy::asset::io::Reader;
use bevy::asset::{AssetLoader, LoadContext};
use bevy::image::{
    ImageAddressMode, ImageFilterMode, ImageLoaderSettings, ImageSampler, ImageSamplerDescriptor,
};
use bevy::prelude::*;
use bevy::shader::Shader;
use shadeloom_core::back::Target;
use shadeloom_core::host::bevy as host;
use shadeloom_core::reflect::BindingKind;
use shadeloom_core::{ColorSpace, TextureDimension};
use std::sync::Arc;

/// Loads `.ron` shadeloom materials as [`ShadeloomMaterial`]s.
#[derive(Default, TypePath)]
pub struct ShadeloomLoader;

#[derive(Debug, thiserror::Error)]
pub enum LoadError {
    #[error("reading {path}: {message}")]
    Read { path: String, message: String },
    /// The RON file does not load (its position is in the message).
    #[error("{0}")]
    Material(String),
    /// The graph does not compile for Bevy (the node is named in the message).
    #[error(transparent)]
    Compile(Box<shadeloom_core::CompileError>),
}

impl From<shadeloom_core::CompileError> for LoadError {
    fn from(e: shadeloom_core::CompileError) -> Self {
        LoadError::Compile(Box::new(e))
    }
}

impl AssetLoader for ShadeloomLoader {
    type Asset = ShadeloomMaterial;
    type Settings = ();
    type Error = LoadError;

    async fn load(
        &self,
        reader: &mut dyn Reader,
        _settings: &(),
        load_context: &mut LoadContext<'_>,
    ) -> Result<ShadeloomMaterial, LoadError> {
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
        let bevy_host = shadeloom_core::Hosts::with_std()
            .get("bevy")
            .expect("core registers the bevy host");
        let compiled = shadeloom_core::compile_for(&graph, &host::mesh_attributes(), bevy_host)?;
        let wesl = shadeloom_core::back::write(&compiled, Target::Wgsl)?
            .into_iter()
            .find(|f| f.extension == "wesl")
            .and_then(|f| f.contents.text().map(str::to_string))
            .expect("the bevy host writes a .wesl file");
        let shader_path = format!("{path}.wesl");
        let shader = load_context.add_labeled_asset("shader", Shader::from_wesl(wesl, shader_path));

        let reflection = compiled.reflection;
        let mut textures = Vec::new();
        for b in &reflection.bindings {
            let BindingKind::Texture { texture, .. } = &b.kind else {
                continue;
            };
            // Roles (`@environment`) and generated patterns are the app's to set.
            let image = (!texture.source.starts_with('@')
                && texture.dimension == TextureDimension::D2)
                .then(|| {
                    let sampler = sampler_descriptor(&reflection, &b.name);
                    let srgb = texture.color_space == ColorSpace::Srgb;
                    let file = load_context
                        .path()
                        .resolve_embed_str(&texture.source)
                        .unwrap_or_else(|_| texture.source.clone().into());
                    load_context
                        .load_builder()
                        .with_settings(move |s: &mut ImageLoaderSettings| {
                            s.is_srgb = srgb;
                            s.sampler = ImageSampler::Descriptor(sampler.clone());
                        })
                        .load(file)
                });
            textures.push((b.name.clone(), image));
        }
        Ok(ShadeloomMaterial {
            name: compiled.name,
            shader,
            layout: Arc::new(host::layout(&reflection)),
            uniforms: reflection.default_uniform_bytes(),
            textures,
            reflection: Arc::new(reflection),
        })
    }

    fn extensions(&self) -> &[&str] {
        &["ron"]
    }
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
