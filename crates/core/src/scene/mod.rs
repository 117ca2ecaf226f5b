//! What a material is compiled for: the [`Scene`]. Beyond the mesh attributes
//! ([`SceneInfo`]) it says which textures are bound (or constant, or missing), which
//! parameters are compile-time constants, how many lights of which kinds there are, whether an
//! environment is present and what is known of it, the target class and the error budgets. The
//! linker hands it to every node's [`Node::specialize_in`](crate::Node::specialize_in); nodes
//! fold what cannot contribute and say so in a [`Diagnostic`]. Everything left unknown (the
//! [`Default`]) folds nothing: a scene only ever removes what it declares absent.
//!
//! Written in Rust or read from RON ([`load_str`]); [`Scene::key`] is the stable key the
//! [`PermutationCache`](crate::cache::PermutationCache) files compiled materials under.

mod context;
mod diagnostic;
mod load;

pub use context::{InputState, SpecializeContext};
pub use diagnostic::{Diagnostic, DiagnosticKind};
pub use load::{SceneError, SceneFile, load_file, load_str};

use crate::signature::{Attribute, SceneInfo};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// A scene (module docs). `Scene::default()` knows nothing and folds nothing.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Scene {
    /// The mesh's attributes.
    pub mesh: SceneInfo,
    /// Material textures (by the texture node's id) the scene says something about; those not
    /// named are bound.
    pub textures: BTreeMap<String, TextureState>,
    /// Parameters (`node.param`, or a `uniform` node's id for its value) that are compile-time
    /// constants: they leave the uniform block and fold.
    pub constants: BTreeMap<String, Constant>,
    /// The lights, in frame-block order; `None`: unknown (all four slots kept).
    pub lights: Option<Vec<LightKind>>,
    pub environment: Environment,
    pub target: TargetClass,
    /// Error budgets: the variant selection picks the cheapest measured variant meeting them.
    pub budgets: Vec<Budget>,
}

impl From<SceneInfo> for Scene {
    fn from(mesh: SceneInfo) -> Self {
        Scene {
            mesh,
            ..Scene::default()
        }
    }
}

impl From<&SceneInfo> for Scene {
    fn from(mesh: &SceneInfo) -> Self {
        Scene::from(mesh.clone())
    }
}

/// What is known of a material texture.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub enum TextureState {
    /// A real texture is bound (the default for textures the scene does not name).
    Bound,
    /// No texture: every lookup would read this colour (linear RGBA).
    Constant([f32; 4]),
    /// Nothing is bound and nothing stands in (e.g. no AO map was baked).
    Missing,
}

/// A compile-time constant parameter.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub enum Constant {
    /// The material's own value (its override or the parameter's default).
    Material,
    /// This value instead (as many floats as the parameter has).
    Value(Vec<f32>),
}

/// A light of the frame block.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum LightKind {
    Directional,
    Point,
}

/// The environment (image-based lighting) the material is lit by.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub enum Environment {
    /// Not said: environment nodes are kept.
    #[default]
    Unknown,
    /// None: environment lookups read black and their bindings go.
    Absent,
    Present(EnvironmentInfo),
}

/// What is known of a present environment.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct EnvironmentInfo {
    /// Power of each SH band (0, 1, 2, ...) of its radiance (sum of squared coefficients per
    /// band, luminance), from `bake-sh`.
    pub sh_band_powers: Option<Vec<f32>>,
    /// Whether one small bright light (a sun) dominates it.
    pub dominant_sun: Option<bool>,
}

/// The class of device the material is compiled for; it orders what "cheapest" means.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
pub enum TargetClass {
    /// Cost = SPIR-V instructions, then texture lookups.
    #[default]
    Desktop,
    /// Bandwidth-bound: texture lookups first, then instructions.
    Mobile,
    /// As mobile (WebGPU / WebGL on integrated GPUs).
    Web,
}

/// "The `measure` of sweep `sweep` must be at most `max`" (the measure's unit: UV units,
/// degrees, a relative error ...).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Budget {
    pub sweep: String,
    pub measure: String,
    pub max: f64,
}

impl Scene {
    /// The known number of lights, `None` when unknown.
    pub fn light_count(&self) -> Option<usize> {
        self.lights.as_ref().map(Vec::len)
    }

    /// What is known of the material texture (node id) `id`.
    pub fn texture(&self, id: &str) -> &TextureState {
        self.textures.get(id).unwrap_or(&TextureState::Bound)
    }

    /// The constant declared for parameter `param` of node `id`: `node.param`, or `node`
    /// alone for a node's only parameter (a material `uniforms:` entry).
    pub fn constant(&self, id: &str, param: &str, only_param: bool) -> Option<&Constant> {
        // Asked for every parameter of every live node: most scenes declare no constant.
        if self.constants.is_empty() {
            return None;
        }
        let mut key = String::with_capacity(id.len() + 1 + param.len());
        key.push_str(id);
        key.push('.');
        key.push_str(param);
        self.constants
            .get(&key)
            .or_else(|| only_param.then(|| self.constants.get(id)).flatten())
    }

    /// A stable key of everything the compiler reads from the scene (the RON text of its
    /// canonical form, hashed): equal scenes, equal keys, across runs and machines.
    pub fn key(&self) -> u64 {
        stable_hash(self.canonical_text().as_bytes())
    }

    /// The RON text of the scene's canonical form: what [`Scene::key`] hashes and the
    /// permutation cache compares.
    pub(crate) fn canonical_text(&self) -> String {
        load::to_string(self)
    }

    /// The mesh has `attribute`.
    pub fn has(&self, attribute: Attribute) -> bool {
        self.mesh.has(attribute)
    }
}

/// 64-bit FNV-1a: fixed constants, so keys are equal across runs, builds and machines.
pub(crate) fn stable_hash(bytes: &[u8]) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for b in bytes {
        h ^= u64::from(*b);
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    h
}
