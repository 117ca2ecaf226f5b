//! The techniques' typed constructors for [`shadeloom_core::fluent`]. Each technique's ports
//! are declared once in its module ([`shadeloom_core::node_ports!`]), which gives its handle
//! (`PerturbNormalNode`: a method per input and parameter, a field per output); the functions
//! here are one-line starting points with the lecture's defaults and the options as methods:
//!
//! ```
//! use shadeloom_core::fluent::MaterialBuilder;
//! use shadeloom_core::ColorSpace;
//! use shadeloom_techniques::fluent::*;
//! let m = MaterialBuilder::new("bricks");
//! let albedo = m.texture_2d("@bricks_albedo", ColorSpace::Srgb).sample(m.uv0());
//! let bump = perturb_normal(m.texture_2d("@bricks_normal", ColorSpace::Linear));
//! let sky = hemisphere(bump.normal).sky_color([0.30, 0.36, 0.45]);
//! let lit = phong(bump.normal).base_color(albedo.rgb).exponent(32.0).named("lit");
//! m.color(sky.color * albedo.rgb + lit.color);
//! let graph = m.finish()?;
//! shadeloom_core::compile(&graph, &shadeloom_core::SceneInfo::default())?;
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
//!
//! A port that only some options have (`view` of a reflecting [`EnvLookup`], `light1` of a
//! two-light [`Lighting`]) keeps its method; using it on a node without the port is reported by
//! the linker with the node's id.

pub use crate::ao_modulate::AoModulateNode;
pub use crate::env_lookup::{EnvLookupNode, EnvMap};
pub use crate::hemisphere_ambient::HemisphereAmbientNode;
pub use crate::ibl_combine::IblCombineNode;
pub use crate::parallax_offset::ParallaxOffsetNode;
pub use crate::pbr::PbrNode;
pub use crate::perturb_normal::PerturbNormalNode;
pub use crate::phong::LightingNode;
pub use crate::sh_eval::ShEvalNode;
pub use crate::sh_lights::ShLightsNode;
pub use crate::texture_sample::TextureSampleNode;
pub use crate::to_tangent_space::ToTangentSpaceNode;

use crate::ao_modulate::AoModulate;
use crate::env_lookup::{Direction, EnvLookup, Lod, Mapping};
use crate::hemisphere_ambient::HemisphereAmbient;
use crate::ibl_combine::{IblCombine, ibl_subgraph};
use crate::parallax_offset::ParallaxOffset;
use crate::pbr::Pbr;
use crate::perturb_normal::PerturbNormal;
use crate::phong::Lighting;
use crate::sh_eval::ShEval;
use crate::texture_sample::TextureSample;
use crate::to_tangent_space::{NormalError, ToTangentSpace};
use shadeloom_core::fluent::{
    Feed, MaterialBuilder, ParamArg, Texture2d, TextureCube, Vec2, Vec3, Vec4Array, Wire,
};

/// `texture.sample(uv)`: a `texture-sample` node (outputs `rgba`, `rgb`, `r`, `a`).
pub trait Sample<'m> {
    fn sample(self, uv: impl Feed<'m, Vec2>) -> TextureSampleNode<'m>;
}

impl<'m> Sample<'m> for Wire<'m, Texture2d> {
    fn sample(self, uv: impl Feed<'m, Vec2>) -> TextureSampleNode<'m> {
        texture_sample(self).uv(uv)
    }
}

/// A `texture-sample` of `texture` at the default `uv0` (automatic LOD).
pub fn texture_sample(texture: Wire<'_, Texture2d>) -> TextureSampleNode<'_> {
    texture
        .material()
        .node(TextureSample::new())
        .texture(texture)
}

/// Normal mapping with `map` (RGB, vertex frame, world-space output); `.uv(..)` to read it
/// elsewhere, `.with(|n| n.space(Space::Tangent))` for the tangent-space output.
pub fn perturb_normal(map: Wire<'_, Texture2d>) -> PerturbNormalNode<'_> {
    map.material().node(PerturbNormal::new()).map(map)
}

/// Moves the view direction and `lights` light directions into tangent space per vertex.
pub fn to_tangent_space(
    m: &MaterialBuilder,
    lights: u8,
) -> Result<ToTangentSpaceNode<'_>, NormalError> {
    Ok(m.node(ToTangentSpace::new(lights)?))
}

/// Parallax mapping `variant` over height map `map`, seen along tangent-space `view`.
pub fn parallax<'m>(
    variant: ParallaxOffset,
    map: Wire<'m, Texture2d>,
    view: Wire<'m, Vec3>,
) -> ParallaxOffsetNode<'m> {
    map.material().node(variant).map(map).view(view)
}

/// Phong with one light and the lecture's lobe, around `normal`.
pub fn phong(normal: Wire<'_, Vec3>) -> LightingNode<'_> {
    normal.material().node(Lighting::phong()).normal(normal)
}

/// Blinn-Phong with one light, around `normal`.
pub fn blinn_phong(normal: Wire<'_, Vec3>) -> LightingNode<'_> {
    normal
        .material()
        .node(Lighting::blinn_phong())
        .normal(normal)
}

/// glTF's metallic-roughness `pbr` around `normal`: one light, irradiance and specular cubes
/// (`.specular_map(..)`, `.irradiance_map(..)`), the analytic DFG; `.with(..)` for other options.
pub fn pbr(normal: Wire<'_, Vec3>) -> PbrNode<'_> {
    normal.material().node(Pbr::new()).normal(normal)
}

/// Hemisphere ambient (the exact cosine form) around `normal`; `.sky_color(..)`,
/// `.ground_color(..)`, `.sky_direction(..)`.
pub fn hemisphere(normal: Wire<'_, Vec3>) -> HemisphereAmbientNode<'_> {
    normal
        .material()
        .node(HemisphereAmbient::cosine())
        .normal(normal)
}

/// A cube-map lookup along the world normal (irradiance); `.reflect()` for the mirror
/// direction, `.lod(..)` after `.explicit_lod()`.
pub fn env_lookup(map: Wire<'_, TextureCube>) -> EnvLookupNode<'_> {
    map.material()
        .node(EnvLookup::new(Mapping::Cube, Direction::Normal))
        .map(map)
}

/// A 2D environment lookup (`Mapping::Sphere` or `Mapping::Equirect`) along the reflection.
pub fn env_lookup_2d(map: Wire<'_, Texture2d>, mapping: Mapping) -> EnvLookupNode<'_> {
    map.material()
        .node(EnvLookup::new(mapping, Direction::Reflect))
        .map(map)
}

impl EnvLookupNode<'_> {
    /// Looks up along the reflection of the view direction.
    pub fn reflect(self) -> Self {
        self.with(|e| EnvLookup {
            direction: Direction::Reflect,
            ..e
        })
    }
    /// Looks up along the normal.
    pub fn along_normal(self) -> Self {
        self.with(|e| EnvLookup {
            direction: Direction::Normal,
            ..e
        })
    }
    /// Samples the mip level of parameter `lod` instead of the automatic one.
    pub fn explicit_lod(self) -> Self {
        self.with(|e| e.with_lod(Lod::Explicit))
    }
    /// Maps authored in the left-handed RenderMan convention (z negated).
    pub fn levo(self) -> Self {
        self.with(|e| e.with_levo(true))
    }
}

/// The lecture's 9-coefficient irradiance (normal components used directly).
pub fn sh_eval(m: &MaterialBuilder, coefficients: impl ParamArg<Vec4Array>) -> ShEvalNode<'_> {
    m.node(ShEval::lecture()).coefficients(coefficients)
}

/// Ambient occlusion `occlusion` (per vertex or read from a map) on the ambient term.
pub fn ao_modulate<'m>(occlusion: Wire<'m, f32>, ambient: Wire<'m, Vec3>) -> AoModulateNode<'m> {
    ambient
        .material()
        .node(AoModulate::vertex())
        .occlusion(occlusion)
        .ambient(ambient)
}

/// The lecture's IBL combination of `base` with `diffuse` (and `.specular(..)`).
pub fn ibl_combine<'m>(base: Wire<'m, Vec3>, diffuse: Wire<'m, Vec3>) -> IblCombineNode<'m> {
    base.material().node(IblCombine).base(base).diffuse(diffuse)
}

/// The outputs of an `ibl-cube` subgraph.
#[derive(Debug, Clone, Copy)]
pub struct IblCube<'m> {
    pub color: Wire<'m, Vec3>,
    pub diffuse: Wire<'m, Vec3>,
    pub specular: Wire<'m, Vec3>,
}

/// The `ibl-cube` subgraph under `id` (its parameters are `"{id}/combine.diffuse_percent"` ...
/// in the reflection), lighting `base`.
pub fn ibl_cube<'m>(id: &str, base: Wire<'m, Vec3>) -> IblCube<'m> {
    let m = base.material();
    let instance = m.instance(id, &ibl_subgraph(), &[("base", base.source())]);
    IblCube {
        color: instance.output("color"),
        diffuse: instance.output("diffuse"),
        specular: instance.output("specular"),
    }
}
