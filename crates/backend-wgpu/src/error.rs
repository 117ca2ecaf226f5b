//! Typed errors of the back end. Every failure on user input (files, meshes, materials,
//! parameters) is one of these; nothing in the crate panics on bad input.

use shadeloom_core::Attribute;
use std::path::PathBuf;

/// Why a texture could not be read or built. Wrapped by [`RenderError::Texture`], which names the
/// material binding that asked for it.
#[derive(Debug, thiserror::Error)]
pub enum TextureError {
    #[error("cannot read `{path}`: {source}")]
    Io {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
    #[error("cannot decode `{path}`: {message}")]
    Decode { path: PathBuf, message: String },
    #[error("`{path}`: unsupported format: {message}")]
    Unsupported { path: PathBuf, message: String },
    #[error("`{path}`: {message}")]
    Invalid { path: PathBuf, message: String },
    #[error("unknown texture role `{role}`; known roles: {known}")]
    UnknownRole { role: String, known: String },
    #[error(
        "texture `{source_name}` is a {found} texture but the binding wants a {wanted} texture"
    )]
    Dimension {
        source_name: String,
        found: &'static str,
        wanted: &'static str,
    },
    #[error("`{role}` needs the scene environment, but the renderer was given none")]
    NoEnvironment { role: String },
    #[error("{0}")]
    Other(String),
    #[error(transparent)]
    Input(Box<shadeloom_core::input::InputError>),
    #[error("`{path}`: {error}")]
    Limit {
        path: PathBuf,
        error: Box<shadeloom_core::LimitError>,
    },
}

impl From<shadeloom_core::input::InputError> for TextureError {
    fn from(e: shadeloom_core::input::InputError) -> Self {
        TextureError::Input(Box::new(e))
    }
}

impl From<shadeloom_core::input::InputError> for MeshError {
    fn from(e: shadeloom_core::input::InputError) -> Self {
        MeshError::Input(Box::new(e))
    }
}

/// Why a mesh could not be loaded or drawn.
#[derive(Debug, thiserror::Error)]
pub enum MeshError {
    #[error("cannot load mesh `{path}`: {message}")]
    Load { path: PathBuf, message: String },
    #[error("mesh `{mesh}`: {message}")]
    Invalid { mesh: String, message: String },
    #[error(
        "unknown built-in mesh `{0}`; built-ins: plane, sphere, cube, torus (or a .obj / .gltf / .glb file)"
    )]
    UnknownBuiltin(String),
    #[error(transparent)]
    Input(Box<shadeloom_core::input::InputError>),
    /// A mistake on a line of an OBJ file (1-based).
    #[error("{}:{line}: {message}", .path.display())]
    Syntax {
        path: PathBuf,
        line: usize,
        message: String,
    },
    /// `line`: 1-based line of an OBJ file, 0 when the limit is about the whole file.
    #[error("`{path}`{}: {error}", if *.line > 0 { format!(":{}", .line) } else { String::new() })]
    Limit {
        path: PathBuf,
        line: usize,
        error: Box<shadeloom_core::LimitError>,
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
    #[error("texture {}(binding `{binding}`, source `{source_name}`): {error}", node.as_ref().map(|n| format!("node `{n}` ")).unwrap_or_default())]
    Texture {
        /// The material's texture node (its id as written in the RON file), when known.
        node: Option<String>,
        binding: String,
        source_name: String,
        #[source]
        error: Box<TextureError>,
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
