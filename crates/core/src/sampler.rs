//! How a texture binding is sampled: the one rule every host and back end follows (the wgpu
//! renderer builds its `wgpu::Sampler` from it, the reflection's `sampling` reports it to
//! other engines). Materials sample with trilinear filtering; the binding's address mode
//! applies to 2D textures, while cube maps always clamp (the hardware filters across faces
//! anyway, and a wrapping mode there would only differ at seams that cube lookups never reach).

use crate::signature::{AddressMode, TextureDesc, TextureDimension};
use serde::Serialize;

/// Minification, magnification and mip filtering.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum FilterMode {
    Nearest,
    Linear,
}

impl FilterMode {
    /// The reflection's spelling (`linear`), as in WebGPU.
    pub fn name(self) -> &'static str {
        match self {
            FilterMode::Nearest => "nearest",
            FilterMode::Linear => "linear",
        }
    }
}

/// What a lookup outside [0, 1] reads, in WebGPU's terms.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum WrapMode {
    Repeat,
    ClampToEdge,
    MirrorRepeat,
}

impl WrapMode {
    /// The reflection's spelling (`clamp_to_edge`), as in WebGPU.
    pub fn name(self) -> &'static str {
        match self {
            WrapMode::Repeat => "repeat",
            WrapMode::ClampToEdge => "clamp_to_edge",
            WrapMode::MirrorRepeat => "mirror_repeat",
        }
    }
}

/// The sampler state of one texture binding (all three axes wrap alike).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize)]
pub struct SamplerState {
    pub mag_filter: FilterMode,
    pub min_filter: FilterMode,
    pub mipmap_filter: FilterMode,
    pub wrap: WrapMode,
}

impl SamplerState {
    /// The state a material's texture binding is sampled with.
    pub fn for_texture(desc: &TextureDesc) -> SamplerState {
        let wrap = match (desc.dimension, desc.address) {
            (TextureDimension::Cube, _) | (_, AddressMode::Clamp) => WrapMode::ClampToEdge,
            (_, AddressMode::Repeat) => WrapMode::Repeat,
            (_, AddressMode::Mirror) => WrapMode::MirrorRepeat,
        };
        SamplerState {
            mag_filter: FilterMode::Linear,
            min_filter: FilterMode::Linear,
            mipmap_filter: FilterMode::Linear,
            wrap,
        }
    }

    /// One word for the filtering when all three filters agree (`linear`: trilinear), else
    /// `mixed`.
    pub fn filter_name(self) -> &'static str {
        if self.mag_filter == self.min_filter && self.min_filter == self.mipmap_filter {
            self.mag_filter.name()
        } else {
            "mixed"
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ColorSpace;

    fn desc(dimension: TextureDimension, address: AddressMode) -> TextureDesc {
        TextureDesc {
            dimension,
            color_space: ColorSpace::Linear,
            source: "map.png".into(),
            address,
        }
    }

    #[test]
    fn cube_maps_clamp_whatever_the_binding_says() {
        for address in [AddressMode::Repeat, AddressMode::Clamp, AddressMode::Mirror] {
            let state = SamplerState::for_texture(&desc(TextureDimension::Cube, address));
            assert_eq!(state.wrap, WrapMode::ClampToEdge);
        }
    }

    #[test]
    fn two_d_textures_keep_their_address_mode_and_filter_trilinearly() {
        let wraps = [
            (AddressMode::Repeat, WrapMode::Repeat),
            (AddressMode::Clamp, WrapMode::ClampToEdge),
            (AddressMode::Mirror, WrapMode::MirrorRepeat),
        ];
        for (address, wrap) in wraps {
            let state = SamplerState::for_texture(&desc(TextureDimension::D2, address));
            assert_eq!(state.wrap, wrap);
            assert_eq!(state.filter_name(), "linear");
        }
    }
}
