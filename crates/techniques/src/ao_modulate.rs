//! **ao-modulate**: baked ambient occlusion applied to the ambient / indirect term only.
//!
//! # Formula
//!
//! ```text
//! ao' = mix(1, ao, strength)                    (strength 0 = AO off, 1 = full)
//! f   = ao'                                     (multibounce: false)
//! f   = min(1, max(ao', ((ao' a + b) ao' + c) ao'))   (multibounce: true, per channel)
//!       a = 2.0404 albedo - 0.3324, b = -4.7951 albedo + 0.6417, c = 2.7552 albedo + 0.6903
//! color = ambient * f + direct
//! ```
//!
//! `ao` is the accessibility baked by [`crate::precompute::ao`]: the **cosine-weighted**
//! fraction of the hemisphere around the normal that is unoccluded (1 = open). The multi-bounce
//! fit is Jimenez et al. 2016 ("Practical real-time strategies for accurate indirect
//! occlusion"): light bouncing between occluders of albedo `albedo` brightens the occlusion.
//! The fit's value at `ao = 1` is `0.9996 + 0.0005 albedo`, slightly above 1 for bright
//! albedo, so the result is clamped to 1, which also makes `ao = 1` exactly the identity.
//! Occlusion is view-independent and valid for rigid meshes; it must not darken direct light
//! (that is the shadow's job), hence the separate `direct` input.
//!
//! # Sources (`source`)
//! * `"vertex"` (default): input `occlusion` (f32, default the `occlusion` vertex attribute).
//!   When the scene's mesh has no occlusion attribute, the node folds to the identity (no AO
//!   baked: unoccluded) instead of failing to link.
//! * `"texture"`: input `ao_map` (texture_2d, required) read at input `uv` (default `uv1`, the
//!   lightmap set; `uv0` when the mesh has no second set), channel `channel` (r|g|b|a, default
//!   r: glTF `occlusionTexture` and ORM maps keep AO in red).
//!
//! # Ports
//! * inputs: `ambient` (vec3, required), `direct` (vec3, default 0), `occlusion` or
//!   `ao_map` + `uv`, `albedo` (vec3, required with multibounce).
//! * params: `strength` (f32, default 1).
//! * outputs: `color` (vec3), `visibility` (vec3, the factor `f` applied to `ambient`).
//!
//! # Cost
//! Vertex: ~5 ALU; texture: one fetch; multibounce: ~12 ALU more.
//!
//! # Scene folds
//! The node becomes the identity (`color = ambient + direct`, `visibility = 1`: no parameter,
//! no texture, no attribute) when nothing can occlude: `strength` a scene constant 0, the
//! vertex source unconnected on a mesh without occlusion (or fed the constant 1), or the AO map
//! missing or a constant whose channel is 1.
//!
//! # Hard cases
//! `ao` outside [0, 1] (interpolation overshoot, bad bakes) is clamped to [0, 1] first; zero and
//! negative `strength` leaves the ambient untouched (clamped to [0, 1]).

use shadeloom_core::fluent::{self, TypedNode};

use glam::Vec3;
use shadeloom_core::{
    Attribute, Builtin, DiagnosticKind, Expr, Helper, InputDefault, Node, NodeBuilder, OptionError,
    ParamDomain, Registry, SpecializeContext, Specialized, Ty, Value, scene::InputState,
};

use crate::texture_sample::Channel;

/// Registry name.
pub const KIND: &str = "ao-modulate";

/// Where the occlusion comes from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum AoSource {
    /// The `occlusion` vertex attribute (or whatever feeds input `occlusion`).
    Vertex,
    /// A channel (0..=3 = r, g, b, a) of input texture `ao_map`.
    Texture { channel: u8 },
}

/// The ao-modulate node (see the module docs).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct AoModulate {
    pub source: AoSource,
    pub multibounce: bool,
    /// Set by specialization: the default of `uv` is `uv0` (mesh without a second UV set).
    uv0_fallback: bool,
}

shadeloom_core::option_enum! {
    /// [`AoSource`] as RON names it (the channel is an option of its own).
    pub enum AoSourceKind {
        Vertex = "vertex",
        Texture = "texture",
    }
}

impl AoModulate {
    pub fn vertex() -> Self {
        AoModulate {
            source: AoSource::Vertex,
            multibounce: false,
            uv0_fallback: false,
        }
    }
    /// AO from channel `channel` (0..=3) of a texture; other values read red.
    pub fn texture(channel: u8) -> Self {
        AoModulate {
            source: AoSource::Texture {
                channel: if channel < 4 { channel } else { 0 },
            },
            ..Self::vertex()
        }
    }
    pub fn with_multibounce(mut self, multibounce: bool) -> Self {
        self.multibounce = multibounce;
        self
    }

    /// CPU reference: (`color`, `visibility`).
    pub fn reference(
        &self,
        ambient: Vec3,
        direct: Vec3,
        ao: f32,
        strength: f32,
        albedo: Vec3,
    ) -> (Vec3, Vec3) {
        let f = visibility(ao, strength, self.multibounce.then_some(albedo));
        (ambient * f + direct, f)
    }
}

/// The strength is clamped into [0, 1] on upload (NaN: 0), not per pixel.
pub const STRENGTH_DOMAIN: ParamDomain = ParamDomain::Range { min: 0.0, max: 1.0 };

/// The factor applied to the ambient term (module docs) for `strength` as set (the upload's
/// [`STRENGTH_DOMAIN`] applied); `albedo` enables multi-bounce.
#[allow(clippy::manual_clamp)] // clamp() would pass NaN through; see below
pub fn visibility(ao: f32, strength: f32, albedo: Option<Vec3>) -> Vec3 {
    // max/min rather than clamp: NaN data (never from the baker) maps to a bound, as the
    // shader's saturate() does on lavapipe and most GPUs (SPIR-V leaves it undefined).
    let ao = ao.max(0.0).min(1.0);
    let s = STRENGTH_DOMAIN.apply(&[strength])[0];
    let v = 1.0 + (ao - 1.0) * s;
    match albedo {
        None => Vec3::splat(v),
        Some(albedo) => multibounce(v, albedo),
    }
}

/// Jimenez et al. 2016 multi-bounce occlusion, clamped to `[ao, 1]`.
pub fn multibounce(ao: f32, albedo: Vec3) -> Vec3 {
    let a = 2.0404 * albedo - 0.3324;
    let b = -4.7951 * albedo + 0.6417;
    let c = 2.7552 * albedo + 0.6903;
    let x = Vec3::splat(ao);
    x.max(((x * a + b) * x + c) * x).min(Vec3::ONE)
}

const MULTIBOUNCE_HELPER: Helper = Helper::new(
    "sl_ao_modulate_multibounce",
    "fn sl_ao_modulate_multibounce(ao: f32, albedo: vec3<f32>) -> vec3<f32> {
    // Jimenez et al. 2016; the fit slightly exceeds 1 at ao = 1 for bright albedo.
    let a = 2.0404 * albedo - 0.3324;
    let b = -4.7951 * albedo + 0.6417;
    let c = 2.7552 * albedo + 0.6903;
    let x = vec3<f32>(ao);
    return min(max(x, ((x * a + b) * x + c) * x), vec3<f32>(1.0));
}
",
);

shadeloom_core::node_ports! {
    /// [`AoModulate`]'s typed handle (`m.node(AoModulate::vertex()).ambient(a).color`).
    pub struct AoModulateNode for AoModulate as |ao| {
        kind: KIND;
        description: "Baked ambient occlusion on the ambient term only: color = `ambient` * f + `direct` (inputs), f = mix(1, ao, strength), optionally Jimenez 2016 multi-bounce with `albedo`.";
        options as AoModulateOptions {
            /// vertex: input `occlusion`, default the occlusion attribute; texture: input
            /// `ao_map` read at `uv` (default uv1).
            source: AoSourceKind = AoSourceKind::Vertex;
            /// The AO map's channel (texture only; default r).
            channel: Option<Channel>;
            /// Jimenez 2016 multi-bounce with input `albedo`.
            multibounce: bool = false;
        }
        inputs {
            ambient: fluent::Vec3;
            direct: fluent::Vec3 = Value::Vec3([0.0; 3]);
            occlusion: f32 = InputDefault::Builtin(Builtin::OCCLUSION),
                when ao.source == AoSource::Vertex;
            ao_map: fluent::Texture2d, when matches!(ao.source, AoSource::Texture { .. });
            uv: fluent::Vec2 = if ao.uv0_fallback { Builtin::UV0 } else { Builtin::UV1 },
                when matches!(ao.source, AoSource::Texture { .. });
            albedo: fluent::Vec3, when ao.multibounce;
        }
        outputs {
            color: fluent::Vec3;
            visibility: fluent::Vec3;
        }
        params {
            strength: f32 = 1.0, domain STRENGTH_DOMAIN;
        }
    }
}

impl TryFrom<AoModulateOptions> for AoModulate {
    type Error = OptionError;
    fn try_from(o: AoModulateOptions) -> Result<Self, OptionError> {
        let node = match (o.source, o.channel) {
            (AoSourceKind::Vertex, Some(_)) => {
                return Err(OptionError::invalid(
                    "option `channel` applies only to `source: \"texture\"`",
                ));
            }
            (AoSourceKind::Vertex, None) => Self::vertex(),
            (AoSourceKind::Texture, channel) => Self::texture(channel.unwrap_or_default().index()),
        };
        Ok(node.with_multibounce(o.multibounce))
    }
}

impl From<&AoModulate> for AoModulateOptions {
    fn from(node: &AoModulate) -> Self {
        let (source, channel) = match node.source {
            AoSource::Vertex => (AoSourceKind::Vertex, None),
            AoSource::Texture { channel } => {
                (AoSourceKind::Texture, Some(Channel::from_index(channel)))
            }
        };
        AoModulateOptions {
            source,
            channel,
            multibounce: node.multibounce,
        }
    }
}

impl Node for AoModulate {
    shadeloom_core::declared_node!(signature);

    fn emit(&self, b: &mut NodeBuilder<'_>) {
        let raw = match self.source {
            AoSource::Vertex => b.input(Self::INPUTS.occlusion),
            AoSource::Texture { channel } => {
                let (t, uv) = (b.texture(Self::INPUTS.ao_map), b.input(Self::INPUTS.uv));
                t.sample(&uv).swizzle(Channel::from_index(channel).name())
            }
        };
        // Written inline (a helper costs a call); the strength arrives in [0, 1]
        // (STRENGTH_DOMAIN).
        let ao = b.let_("ao", raw);
        let strength = b.param(Self::PARAMS.strength);
        let v = b.let_("v", Expr::f32(1.0).mix(&ao.saturate(), &strength));
        // Without multibounce the scalar visibility multiplies the ambient directly (the vec3
        // output is a splat of it).
        let factor = if self.multibounce {
            let albedo = b.input(Self::INPUTS.albedo);
            let f = b.call(&MULTIBOUNCE_HELPER, &[v, albedo]);
            b.output(Self::OUTPUTS.visibility, f)
        } else {
            b.output(
                "visibility",
                Expr::construct(Ty::Vec3, std::slice::from_ref(&v)),
            );
            v
        };
        let (ambient, direct) = (b.input(Self::INPUTS.ambient), b.input(Self::INPUTS.direct));
        b.output(Self::OUTPUTS.color, ambient * factor + direct);
    }
    fn specialize_in(&self, cx: &SpecializeContext<'_>) -> Option<Specialized> {
        if let Some(why) = self.unoccluded_because(cx) {
            let identity = crate::fold::Folded::of(
                self,
                &[Self::INPUTS.ambient.name(), Self::INPUTS.direct.name()],
                &[],
                |b| {
                    b.output(Self::OUTPUTS.visibility, Expr::vec3(1.0, 1.0, 1.0));
                    let (ambient, direct) =
                        (b.input(Self::INPUTS.ambient), b.input(Self::INPUTS.direct));
                    b.output(Self::OUTPUTS.color, ambient + direct);
                },
            );
            return Specialized::fold(identity, format!("identity (ambient + direct): {why}"));
        }
        let AoSource::Texture { .. } = self.source else {
            return None;
        };
        (!cx.mesh().has(Attribute::Uv1)).then(|| Specialized {
            node: Box::new(AoModulate {
                uv0_fallback: true,
                ..*self
            }),
            kind: DiagnosticKind::Fallback,
            reason: "the mesh has no uv1: the AO map is read with uv0".into(),
        })
    }
}

impl AoModulate {
    /// Why nothing can occlude in this scene (the node is then the identity), if so.
    fn unoccluded_because(&self, cx: &SpecializeContext<'_>) -> Option<String> {
        if cx
            .constant_f32(Self::PARAMS.strength.name())
            .is_some_and(|s| s <= 0.0)
        {
            return Some("`strength` is the constant 0".into());
        }
        match (
            self.source,
            cx.input(Self::INPUTS.occlusion.name()),
            cx.input(Self::INPUTS.ao_map.name()),
        ) {
            (AoSource::Vertex, InputState::Unconnected, _)
                if !cx.mesh().has(Attribute::Occlusion) =>
            {
                Some("the mesh has no occlusion attribute (no AO baked)".into())
            }
            (AoSource::Vertex, InputState::Value(Value::F32(x)), _) if *x >= 1.0 => {
                Some(format!("`occlusion` is the constant {x}"))
            }
            (AoSource::Texture { .. }, _, InputState::MissingTexture) => {
                Some("no AO map is bound".into())
            }
            (AoSource::Texture { channel }, _, InputState::ConstantTexture(c))
                if c[usize::from(channel.min(3))] >= 1.0 =>
            {
                Some(format!(
                    "the AO map is a constant whose {} is {}",
                    Channel::from_index(channel).name(),
                    c[usize::from(channel.min(3))]
                ))
            }
            _ => None,
        }
    }
}

pub fn register(r: &mut Registry) {
    r.register_declared::<AoModulate>();
}

#[cfg(test)]
mod tests {
    use super::*;
    use shadeloom_core::Options;
    use shadeloom_core::declare::DeclaredNode;
    use shadeloom_core::probe::validate_node;
    use shadeloom_core::{Graph, SceneInfo, compile};
    use std::sync::Arc;

    fn variants() -> Vec<AoModulate> {
        let mut v = Vec::new();
        for source in [
            AoSource::Vertex,
            AoSource::Texture { channel: 0 },
            AoSource::Texture { channel: 3 },
        ] {
            for multibounce in [false, true] {
                v.push(AoModulate {
                    source,
                    multibounce,
                    uv0_fallback: false,
                });
            }
        }
        v
    }

    #[test]
    fn every_variant_validates_and_options_round_trip() {
        for node in variants() {
            assert_eq!(AoModulate::from_options(&node.options()).unwrap(), node);
            validate_node(Arc::new(node)).unwrap_or_else(|e| panic!("{node:?}: {e}"));
        }
        assert!(AoModulate::from_options(&Options::new().with("source", "ssao")).is_err());
        assert!(AoModulate::from_options(&Options::new().with("channel", "r")).is_err());
        assert!(
            AoModulate::from_options(
                &Options::new()
                    .with("source", "texture")
                    .with("channel", "x")
            )
            .is_err()
        );
        assert!(AoModulate::from_options(&Options::new().with("multi_bounce", true)).is_err());
    }

    #[test]
    fn identity_at_one_and_direct_only_at_zero() {
        let ambient = Vec3::new(0.3, 0.5, 0.7);
        let direct = Vec3::new(1.0, 0.8, 0.1);
        for multibounce in [false, true] {
            let node = AoModulate::vertex().with_multibounce(multibounce);
            for albedo in [Vec3::ZERO, Vec3::splat(0.5), Vec3::ONE] {
                let (c, f) = node.reference(ambient, direct, 1.0, 1.0, albedo);
                assert_eq!(f, Vec3::ONE);
                assert_eq!(c, ambient + direct);
                let (c, f) = node.reference(ambient, direct, 0.0, 1.0, albedo);
                assert_eq!(f, Vec3::ZERO);
                assert_eq!(c, direct);
                // Strength 0 turns AO off whatever the bake says.
                let (c, _) = node.reference(ambient, direct, 0.2, 0.0, albedo);
                assert_eq!(c, ambient + direct);
            }
        }
        let (c, _) = AoModulate::vertex().reference(ambient, direct, 0.25, 1.0, Vec3::ZERO);
        assert!((c - (0.25 * ambient + direct)).length() < 1e-6);
    }

    #[test]
    fn multibounce_lies_between_ao_and_one() {
        let mut unclamped_max = 0.0f32;
        for i in 0..=100 {
            let ao = i as f32 / 100.0;
            for j in 0..=20 {
                let albedo = Vec3::splat(j as f32 / 20.0);
                let f = multibounce(ao, albedo);
                assert!(
                    f.cmpge(Vec3::splat(ao)).all() && f.cmple(Vec3::ONE).all(),
                    "{ao} {albedo}"
                );
                // Brighter surroundings bounce more light back.
                if j > 0 {
                    let darker = multibounce(ao, Vec3::splat((j - 1) as f32 / 20.0));
                    assert!(f.x >= darker.x - 1e-6, "{ao} {albedo}");
                }
                let a = 2.0404 * albedo.x - 0.3324;
                let b = -4.7951 * albedo.x + 0.6417;
                let c = 2.7552 * albedo.x + 0.6903;
                unclamped_max = unclamped_max.max(((ao * a + b) * ao + c) * ao);
            }
        }
        // The fit itself overshoots 1 by ~1e-4 at ao = 1, albedo = 1: why the clamp exists.
        assert!(
            unclamped_max > 1.0 && unclamped_max < 1.001,
            "{unclamped_max}"
        );
        // Black surroundings: no extra light (the fit stays within 0.02 of ao).
        for i in 0..=100 {
            let ao = i as f32 / 100.0;
            assert!((multibounce(ao, Vec3::ZERO).x - ao).abs() < 0.02);
        }
        // By hand, albedo 0.8: a = 1.29992, b = -3.19438, c = 2.89446, so ao 0.5 -> 0.81113.
        let f = multibounce(0.5, Vec3::splat(0.8)).x;
        assert!((f - 0.81113).abs() < 1e-4, "{f}");
    }

    #[test]
    fn adversarial_occlusion_values_stay_in_range() {
        for ao in [
            -1.0,
            -0.0,
            1.5,
            1e30,
            -1e30,
            f32::INFINITY,
            f32::NEG_INFINITY,
            f32::NAN,
        ] {
            for strength in [-1.0, 0.0, 0.5, 2.0, f32::NAN] {
                for albedo in [None, Some(Vec3::ONE), Some(Vec3::splat(2.0))] {
                    let f = visibility(ao, strength, albedo);
                    assert!(
                        f.is_finite() && f.cmpge(Vec3::ZERO).all() && f.cmple(Vec3::ONE).all(),
                        "{ao} {strength} {albedo:?}: {f}"
                    );
                }
            }
        }
    }

    #[test]
    fn missing_attributes_specialize_instead_of_failing() {
        let scene = SceneInfo {
            attributes: vec![Attribute::Normal, Attribute::Uv0],
        };
        for node in variants() {
            let mut g = Graph::new("ao");
            let n = g.add("ao", node);
            g.connect(Value::Vec3([0.5; 3]), n, "ambient");
            if node.multibounce {
                g.connect(Value::Vec3([0.5; 3]), n, "albedo");
            }
            if let AoSource::Texture { .. } = node.source {
                let t = g.add(
                    "map",
                    shadeloom_core::std_nodes::Texture::new(
                        "@white",
                        shadeloom_core::TextureDimension::D2,
                        shadeloom_core::ColorSpace::Linear,
                    ),
                );
                g.connect(t, n, "ao_map");
            }
            g.output("color", n.out("color"));
            let m = compile(&g, &scene).unwrap_or_else(|e| panic!("{node:?}: {e}"));
            assert!(
                !m.reflection.uses_attribute(Attribute::Occlusion)
                    && !m.reflection.uses_attribute(Attribute::Uv1),
                "{node:?}"
            );
            let full = compile(&g, &SceneInfo::default()).unwrap();
            let attr = match node.source {
                AoSource::Vertex => Attribute::Occlusion,
                AoSource::Texture { .. } => Attribute::Uv1,
            };
            assert!(full.reflection.uses_attribute(attr), "{node:?}");
        }
    }

    #[test]
    fn example_materials_compile_for_every_target() {
        let on = crate::test_support::check_example("ao_ambient.ron");
        let off = crate::test_support::check_example("ao_off.ron");
        let strength = |m: &shadeloom_core::CompiledMaterial| {
            m.reflection
                .uniforms
                .iter()
                .find(|u| u.param == "strength")
                .map(|u| u.default.0.clone())
        };
        assert_eq!(strength(&on), Some(vec![1.0]));
        assert_eq!(strength(&off), Some(vec![0.0]));
        crate::test_support::check_example("ao_texture.ron");
    }
}
