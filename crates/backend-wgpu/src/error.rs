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
    #[error(
        "`{role}` as a 2D texture was not baked for this environment (EnvironmentOptions::equirect is off)"
    )]
    NotBaked { role: String },
    #[error("{0}")]
    Other(String),
    /// Texel data that makes no texture, with the file it came from when there is one.
    #[error("{}{error}", .path.as_ref().map(|p| format!("`{}`: ", p.display())).unwrap_or_default())]
    Data {
        path: Option<PathBuf>,
        #[source]
        error: TextureDataError,
    },
    #[error(transparent)]
    Input(Box<shadeloom_core::input::InputError>),
    #[error("`{path}`: {error}")]
    Limit {
        path: PathBuf,
        error: Box<shadeloom_core::LimitError>,
    },
}

/// Why texel data does not make a texture: its size, layers, mip levels, texel count, cube faces.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum TextureDataError {
    #[error("empty texture ({width}x{height})")]
    Empty { width: u32, height: u32 },
    #[error("{0} layers; only 1 (2D) or 6 (cube) are supported")]
    Layers(u32),
    #[error("cube faces must be square, got {width}x{height}")]
    NonSquareCube { width: u32, height: u32 },
    #[error("{levels} mip levels for {width}x{height} (1..={max})")]
    MipLevels {
        levels: u32,
        width: u32,
        height: u32,
        max: u32,
    },
    #[error(
        "{got} channel values for {width}x{height}x{layers} with {mips} mips, expected {expected}"
    )]
    TexelCount {
        got: usize,
        width: u32,
        height: u32,
        layers: u32,
        mips: u32,
        expected: usize,
    },
    #[error(
        "face {face} is {width}x{height} ({layers} layers); all faces must be {size}x{size} 2D images"
    )]
    FaceSize {
        face: &'static str,
        width: u32,
        height: u32,
        layers: u32,
        size: u32,
    },
    #[error("face {face} mixes 8-bit and float data with face px")]
    FaceStorage { face: &'static str },
    #[error("an equirect source must be a 2D image, not {layers} layers")]
    NotEquirect { layers: u32 },
}

impl From<shadeloom_core::input::InputError> for TextureError {
    fn from(e: shadeloom_core::input::InputError) -> Self {
        TextureError::Input(Box::new(e))
    }
}

impl From<TextureDataError> for TextureError {
    fn from(error: TextureDataError) -> Self {
        TextureError::Data { path: None, error }
    }
}

impl From<shadeloom_core::input::InputError> for MeshError {
    fn from(e: shadeloom_core::input::InputError) -> Self {
        MeshError::Input(Box::new(e))
    }
}

/// Why a URI inside an asset (a glTF buffer or image) could not be read.
#[derive(Debug, thiserror::Error)]
pub enum UriError {
    #[error("bad base64: {0}")]
    Base64(#[from] base64::DecodeError),
    #[error("unsupported URI scheme (only data: and relative paths)")]
    Scheme,
    #[error("the percent-escapes do not decode to UTF-8")]
    Escapes,
    #[error(transparent)]
    Input(Box<shadeloom_core::input::InputError>),
}

impl From<shadeloom_core::input::InputError> for UriError {
    fn from(e: shadeloom_core::input::InputError) -> Self {
        UriError::Input(Box::new(e))
    }
}

/// Why an image of a glTF asset could not be decoded.
#[derive(Debug, thiserror::Error)]
pub enum GltfImageError {
    #[error("does not exist")]
    Missing,
    #[error("its buffer view names a missing buffer")]
    MissingBuffer,
    #[error("its buffer view overruns the buffer")]
    BufferOverrun,
    #[error(transparent)]
    Uri(#[from] UriError),
    #[error("unreadable header: {0}")]
    Header(#[source] image::ImageError),
    #[error(
        "{width}x{height} exceeds the image dimension limit of {max} (raise it with --max-image-dimension)"
    )]
    TooLarge { width: u32, height: u32, max: u32 },
    #[error("{0}")]
    Decode(#[source] image::ImageError),
    #[error("cannot guess the image format: {0}")]
    Format(#[source] std::io::Error),
    #[error("unsupported image format {0}")]
    PixelFormat(String),
    #[error(transparent)]
    Data(#[from] TextureDataError),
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
    #[error("cannot load mesh `{path}`: {what} (`{uri}`): {error}")]
    Uri {
        path: PathBuf,
        /// Which buffer, in words.
        what: String,
        uri: String,
        #[source]
        error: UriError,
    },
    #[error("cannot load mesh `{path}`: image {index}: {error}")]
    GltfImage {
        path: PathBuf,
        index: usize,
        #[source]
        error: Box<GltfImageError>,
    },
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
