//! shadeloom-assets: reading and writing what materials draw with, without a GPU.
//!
//! * [`texture`]: [`TextureData`] (2D or cube, with mips, 8-bit or float) and its files:
//!   PNG / JPEG / Radiance HDR / OpenEXR / DDS / KTX2 / six cube faces read, DDS / KTX2
//!   written; box-filtered mips, equirect -> cube resampling and the generated `@` patterns.
//! * [`env`](mod@env): environment images for the bakers (equirect and cube radiance, RGB
//!   float), their direction conventions and texel solid angles, and the one Radiance HDR /
//!   OpenEXR decoder ([`env::decode_float_image`]) that texture loading uses too.
//! * [`mesh`]: [`MeshData`], the one triangle mesh type, drawn by the back end and baked by the
//!   techniques crate: built-in shapes, OBJ and glTF loading, normals and MikkTSpace tangents.
//! * [`error`]: the typed errors; nothing here panics on bad input.
//!
//! Every file is read through [`shadeloom_core::input`] (regular files, bounded sizes, paths
//! inside the asset roots) and checked against [`shadeloom_core::Limits`] before decoding.

pub mod env;
pub mod error;
pub mod mesh;
pub mod texture;

pub use error::{GltfImageError, MeshError, MeshProblem, TextureDataError, TextureError, UriError};
pub use mesh::MeshData;
pub use texture::{Texels, TextureData};
