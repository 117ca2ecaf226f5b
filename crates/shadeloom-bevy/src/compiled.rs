//! What both materials are made of: a `.ron` file compiled by one of core's Bevy hosts
//! ([`ShadeloomCompiled`]), and the one `.ron` loader ([`ShadeloomLoader`]) that makes it,
//! for either asset type ([`CompiledAsset`]: the standalone-lit [`crate::ShadeloomMaterial`]
//! with core's `bevy` host, the engine-lit [`crate::ShadeloomExtension`] with `bevy-lit`).

use crate::loader::{LoadError, load_ron, sampler_descriptor};
use bevy::asset::io::Reader;
use bevy::asset::{AssetLoader, LoadContext};
use bevy::prelude::*;
use bevy::shader::Shader;
use shadeloom_core::host::bevy::BevyBinding;
use std::marker::PhantomData;
use std::sync::Arc;

/// A compiled shadeloom material as Bevy assets: its shader, its bindings, its parameters'
/// bytes and its textures. [`crate::ShadeloomMaterial`] and [`crate::ShadeloomExtension`]
/// each hold one (and dereference to it, so `material.set(..)` works on both).
#[derive(Clone, Debug)]
pub struct ShadeloomCompiled {
    /// The material's name (the RON `name`).
    pub name: String,
    /// The fragment shader the host wrote (a labelled sub-asset, `#shader`).
    pub shader: Handle<Shader>,
    /// The material's bindings, from the reflection: group 3 from binding 0 for the
    /// standalone material, from 100 up for the extension.
    pub layout: Arc<Vec<BevyBinding>>,
    /// The material block's bytes in WGSL layout (the reflection's `uniforms`); write one
    /// parameter with [`ShadeloomCompiled::set`].
    pub uniforms: Vec<u8>,
    /// The lights the standalone material's own vertex stage reads (core's
    /// `BevyBindingKind::VertexLights`: four frame-record lights), filled each frame by the
    /// plugin from Bevy's lights (src/vertex_lights.rs); empty when the vertex stage reads none.
    pub vertex_lights: Vec<u8>,
    /// Per texture binding (by the shader's name, `t0`, `t1`, ...) its image. File textures are
    /// loaded and generated `@` patterns made by the loader; the plugin fills the environment
    /// roles (`@irradiance`, `@specular`, `@specular_ggx`, `@dfg`, `@environment`) of both
    /// materials from the scene's `EnvironmentMapLight`, and an engine-lit material's
    /// `@mesh.*` from its StandardMaterial; the rest (a `ShadeloomMaterial`'s `@mesh.*`, cube
    /// files) are the app's to set with [`ShadeloomCompiled::set_texture`], and the material
    /// is not drawn until they are.
    pub textures: Vec<(String, Option<Handle<Image>>)>,
    /// The reflection, for `set` and the app (the extension's `slots` say which output feeds
    /// which `PbrInput` field).
    pub reflection: Arc<shadeloom_core::reflect::Reflection>,
}

impl ShadeloomCompiled {
    /// Writes parameter `name` (`node.param`, as the RON file names it) into the material
    /// block, as the reflection lays it out.
    pub fn set(&mut self, name: &str, value: &[f32]) -> Result<(), String> {
        self.reflection
            .write_uniform(&mut self.uniforms, name, value)
    }

    /// The sampler state texture binding `name` (`t0`, ...) needs: give it to the image set
    /// with [`ShadeloomCompiled::set_texture`] (`image.sampler =
    /// ImageSampler::Descriptor(material.sampler("t0"))`), as the loader does for file textures.
    pub fn sampler(&self, name: &str) -> bevy::image::ImageSamplerDescriptor {
        sampler_descriptor(&self.reflection, name)
    }

    /// The texture bindings without an image yet: each one's name (`t0`, ...) and texture
    /// (its source, `@environment`, `@mesh.normal`, ..., and dimension).
    pub fn unset_textures(
        &self,
    ) -> impl Iterator<Item = (&str, &shadeloom_core::TextureDesc)> + '_ {
        self.reflection
            .textures()
            .filter(|(b, _, _)| {
                self.textures
                    .iter()
                    .any(|(n, h)| n == &b.name && h.is_none())
            })
            .map(|(b, texture, _)| (b.name.as_str(), texture))
    }

    /// Sets the image of texture binding `name` (`t0`, ...).
    pub fn set_texture(&mut self, name: &str, image: Handle<Image>) -> Result<(), String> {
        let slot = self
            .textures
            .iter_mut()
            .find(|(n, _)| n == name)
            .ok_or_else(|| format!("the material has no texture `{name}`"))?;
        slot.1 = Some(image);
        Ok(())
    }
}

/// An asset [`ShadeloomLoader`] makes from a `.ron` file: which of core's hosts compiles it
/// and how its bindings are laid out.
pub trait CompiledAsset: Asset + From<ShadeloomCompiled> {
    /// Core's host (`shadeloom compile --host NAME`).
    const HOST: &'static str;
    /// The material's bindings.
    fn layout(compiled: &shadeloom_core::CompiledMaterial) -> Result<Vec<BevyBinding>, LoadError>;
}

/// Loads `.ron` shadeloom materials as `A`: [`crate::ShadeloomMaterial`] (the default; the
/// standalone-lit material) or [`crate::ShadeloomExtension`] (the engine-lit extension,
/// [`crate::ShadeloomExtensionLoader`]). The asset type asked for picks the loader.
#[derive(TypePath)]
pub struct ShadeloomLoader<A: CompiledAsset = crate::ShadeloomMaterial>(PhantomData<fn() -> A>);

impl<A: CompiledAsset> Default for ShadeloomLoader<A> {
    fn default() -> Self {
        Self(PhantomData)
    }
}

impl<A: CompiledAsset> AssetLoader for ShadeloomLoader<A> {
    type Asset = A;
    type Settings = crate::ShadeloomSettings;
    type Error = LoadError;

    async fn load(
        &self,
        reader: &mut dyn Reader,
        settings: &crate::ShadeloomSettings,
        load_context: &mut LoadContext<'_>,
    ) -> Result<A, LoadError> {
        let loaded = load_ron(reader, load_context, A::HOST, settings).await?;
        let layout = A::layout(&loaded.compiled)?;
        let reflection = loaded.compiled.reflection;
        Ok(A::from(ShadeloomCompiled {
            name: loaded.compiled.name,
            shader: loaded.shader,
            layout: Arc::new(layout),
            uniforms: reflection.default_uniform_bytes(),
            vertex_lights: Vec::new(),
            textures: loaded.textures,
            reflection: Arc::new(reflection),
        }))
    }

    fn extensions(&self) -> &[&str] {
        &["ron"]
    }
}
