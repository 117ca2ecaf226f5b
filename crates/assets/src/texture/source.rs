//! A material's texture `source` to texels, for every source that is not the scene's
//! environment (`@environment`, `@irradiance`, `@specular`, baked per scene by the caller) or
//! the mesh's (`@mesh.*`): the generated `@` patterns and files. The wgpu back end uploads what
//! this gives; `shadeloom export-assets` writes it to files. Both get the same texels.

use super::{TextureData, load_file_with, pattern, resolve_source};
use crate::error::TextureError;
use shadeloom_core::input::AssetRoots;
use shadeloom_core::{ColorSpace, Limits, TextureDimension};

/// The generated pattern `source` names (`None` when it names none) for a binding of
/// `dimension`: on a cube binding the pattern is on every face, with mips either way.
pub fn pattern_texture(
    source: &str,
    dimension: TextureDimension,
    color_space: ColorSpace,
) -> Option<Result<TextureData, TextureError>> {
    let base = pattern(source, color_space == ColorSpace::Srgb)?;
    Some(match dimension {
        TextureDimension::D2 => Ok(base),
        TextureDimension::Cube => {
            let face = base.base_level();
            TextureData::cube_from_faces(std::array::from_fn(|_| face.clone()))
                .map(TextureData::with_mips)
                .map_err(|error| TextureError::Data { path: None, error })
        }
    })
}

/// The file `source` names inside `roots`, read for a binding of `dimension` under `limits`,
/// with a box-filtered mip chain when the file has none.
pub fn file_texture(
    roots: &AssetRoots,
    source: &str,
    dimension: TextureDimension,
    color_space: ColorSpace,
    limits: &Limits,
) -> Result<TextureData, TextureError> {
    let path = resolve_source(roots, source)?;
    let data = load_file_with(&path, dimension, color_space, limits)?;
    Ok(if data.mip_levels == 1 {
        data.with_mips()
    } else {
        data
    })
}
