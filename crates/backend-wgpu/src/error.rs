//! Typed errors of the back end. Every failure on user input (files, meshes, materials,
//! parameters) is one of these (the file-level ones from `shadeloom_assets`, wrapped); nothing
//! in the crate panics on bad input.

use shadeloom_assets::{MeshError, TextureError};
use shadeloom_core::Attribute;
use std::path::PathBuf;

/// Why a material binding's texture could not be provided: its file or generated pattern
/// (`shadeloom_assets`), or a role the renderer resolves. Wrapped by [`RenderError::Texture`],
/// which names the material binding that asked for it.
#[derive(Debug, thiserror::Error)]
pub enum TextureSourceError {
    #[error(transparent)]
    Asset(#[from] TextureError),
    #[error("unknown texture role `{role}`; known roles: {known}")]
    UnknownRole { role: String, known: String },
    #[error("`{role}` needs the scene environment, but the renderer was given none")]
    NoEnvironment { role: String },
    /// A map baked only for materials that read it (`EnvironmentOptions::for_materials`).
    #[error("`{role}` was not baked for this environment (EnvironmentOptions::{option} is off)")]
    NotBaked { role: String, option: &'static str },
}

/// Which bound a GPU-vs-CPU comparison ([`crate::harness::Comparison::check`]) failed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ComparisonError {
    #[error("no pixel was compared")]
    NothingCompared,
    #[error("{non_finite} non-finite pixels (of {compared} compared)")]
    NonFinite { non_finite: usize, compared: usize },
    #[error(
        "max abs error {max_abs:.6} (limit {max:.6}), mean {mean_abs:.6} (limit {mean:.6}); worst {worst}"
    )]
    Bounds {
        max_abs: f32,
        max: f32,
        mean_abs: f32,
        mean: f32,
        /// Pixel and values (GPU, CPU) of the largest difference, in words.
        worst: String,
    },
}

/// Every error the back end reports.
#[derive(Debug, thiserror::Error)]
pub enum RenderError {
    #[error(
        "no GPU adapter found (on Linux without a GPU install Mesa's lavapipe: `apt-get install mesa-vulkan-drivers libvulkan1`)"
    )]
    NoAdapter,
    #[error("cannot open a device on `{adapter}`: {message}")]
    Device { adapter: String, message: String },
    #[error(
        "{}texture {}(binding `{binding}`, source `{source_name}`): {error}",
        location.as_ref().map(|l| format!("{l}: ")).unwrap_or_default(),
        node.as_ref().map(|n| format!("node `{n}` ")).unwrap_or_default()
    )]
    Texture {
        /// The material's texture node (its id as written in the RON file), when known.
        node: Option<String>,
        /// Where that node is written in its RON file, when known.
        location: Option<shadeloom_core::Location>,
        binding: String,
        source_name: String,
        #[source]
        error: Box<TextureSourceError>,
    },
    #[error(transparent)]
    Mesh(#[from] MeshError),
    #[error(
        "material `{material}` reads the vertex attribute {attribute:?}, which mesh `{mesh}` does not have (it has {available})"
    )]
    MissingAttribute {
        material: String,
        mesh: String,
        attribute: Attribute,
        available: String,
    },
    #[error("material `{material}`: {message}")]
    Material { material: String, message: String },
    #[error("parameter `{name}`: {message}")]
    Param { name: String, message: String },
    #[error("the scene has {0} lights; the frame block holds at most 4")]
    TooManyLights(usize),
    #[error("camera: {0}")]
    Camera(String),
    #[error("target size {width}x{height} is outside 1..={max}")]
    TargetSize { width: u32, height: u32, max: u32 },
    #[error("GPU error while {context}: {message}")]
    Gpu { context: String, message: String },
    #[error("cannot write `{path}`: {message}")]
    Write { path: PathBuf, message: String },
}

impl RenderError {
    pub(crate) fn gpu(context: impl Into<String>, message: impl ToString) -> Self {
        RenderError::Gpu {
            context: context.into(),
            message: message.to_string(),
        }
    }
}
