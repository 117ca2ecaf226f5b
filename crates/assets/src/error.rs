//! Typed errors of asset reading and writing. Every failure on user input (files, meshes,
//! texel data) is one of these; nothing in the crate panics on bad input.

use std::path::PathBuf;

/// Why a texture file could not be read, written or built.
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
    #[error(
        "texture `{source_name}` is a {found} texture but the binding wants a {wanted} texture"
    )]
    Dimension {
        source_name: String,
        found: &'static str,
        wanted: &'static str,
    },
    #[error("{0}")]
    Other(String),
    /// Texel data that makes no texture, with the file it came from when there is one.
    #[error("{}{error}", .path.as_ref().map(|p| format!("`{}`: ", p.display())).unwrap_or_default())]
    Data {
        path: Option<PathBuf>,
        #[source]
        error: TextureDataError,
    },
    /// A Radiance HDR / OpenEXR file the float decoder rejected (the message names the file).
    #[error(transparent)]
    Float(#[from] crate::env::EnvError),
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

/// What is inconsistent in a mesh's arrays (see [`crate::mesh::MeshData::validate`]).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum MeshProblem {
    #[error("the mesh has no triangles")]
    NoTriangles,
    #[error("{got} {what} for {expected} positions")]
    AttributeCount {
        what: &'static str,
        got: usize,
        expected: usize,
    },
    #[error("{0} indices is not a whole number of triangles")]
    IndexCount(usize),
    #[error("index {index} of triangle {triangle} out of range ({vertices} vertices)")]
    IndexOutOfRange {
        triangle: usize,
        index: u32,
        vertices: usize,
    },
    #[error("non-finite position (vertex {0})")]
    NonFinite(usize),
    #[error("too many indices ({0}; a GPU index buffer holds u32 indices)")]
    TooManyIndices(usize),
}

/// Why a mesh could not be loaded or used.
#[derive(Debug, thiserror::Error)]
pub enum MeshError {
    #[error("cannot load mesh `{path}`: {message}")]
    Load { path: PathBuf, message: String },
    /// A mesh file without a single triangle.
    #[error("cannot load mesh `{path}`: no geometry")]
    Empty { path: PathBuf },
    #[error("mesh `{mesh}`: {problem}")]
    Invalid { mesh: String, problem: MeshProblem },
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
    /// `line`: 1-based line of an OBJ file (`path:line:` as compilers print it), 0 when the
    /// limit is about the whole file.
    #[error("{}: {error}", if *.line > 0 { format!("{}:{}", .path.display(), .line) } else { format!("`{}`", .path.display()) })]
    Limit {
        path: PathBuf,
        line: usize,
        error: Box<shadeloom_core::LimitError>,
    },
}
