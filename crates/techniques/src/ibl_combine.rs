//! **ibl-combine** and the **ibl-cube** subgraph: the lecture's image-based lighting.
//!
//! # Formula (the lecture's `ej8-3.frag`)
//!
//! ```text
//! color = mix(base, diffuse * base, diffuse_percent)
//! color = mix(color, specular + color, specular_percent)     (= color + specular_percent * specular)
//! ```
//!
//! `diffuse` is the diffuse irradiance looked up with the normal, `specular` the (prefiltered)
//! environment looked up with the reflection vector. For `diffuse * base` to be the Lambertian
//! outgoing radiance, `diffuse` must be `E / pi`: the `@irradiance` map stores the irradiance
//! `E = integral L max(0, n.w) dw` (see [`crate::precompute::irradiance`]), so the subgraph looks
//! it up with `scale = 1/pi`. The combination is the lecture's artistic blend, not an energy-
//! conserving BRDF: with both percents 1 the specular is added on top of the full diffuse.
//!
//! # Ports of `ibl-combine`
//! * inputs: `base` (vec3, required), `diffuse` (vec3, required), `specular` (vec3, default 0).
//! * params: `diffuse_percent` (f32, default 1), `specular_percent` (f32, default 0.5), both
//!   clamped into \[0, 1\] on upload ([`PERCENT_DOMAIN`]; NaN becomes 0).
//! * outputs: `color` (vec3).
//!
//! Cost: no fetch, ~10 ALU.
//!
//! # The `ibl-cube` subgraph ([`ibl_subgraph`], registered under [`SUBGRAPH`])
//! `@irradiance` (cube) -> `env-lookup` (normal, scale 1/pi) -> `diffuse`;
//! `@specular` (cube, prefiltered mips) -> `env-lookup` (reflect, explicit lod 2.2: perceptual
//! roughness 0.44 of a 6-level chain, the Phong exponent 50 of the lecture) -> `specular`;
//! both -> `ibl-combine`. Exposed inputs `base`, `normal` (both lookups), `view`; outputs
//! `color`, `diffuse`, `specular`. Inner parameters keep their defaults and are set at run
//! time through the reflection (`<instance>/combine.diffuse_percent`, ...).

use shadeloom_core::fluent::{self, TypedNode};

use glam::Vec3;
use shadeloom_core::std_nodes::Texture;
use shadeloom_core::{
    ColorSpace, Node, NodeBuilder, ParamDomain, Registry, Subgraph, TextureDimension, Value,
};

use crate::env_lookup::EnvLookup;

/// Registry name of the node.
pub const KIND: &str = "ibl-combine";
/// Registry name of the subgraph.
pub const SUBGRAPH: &str = "ibl-cube";
/// Mip of `@specular` the subgraph reads: roughness (2 / (50 + 2))^(1/4) = 0.443 of the
/// 6-level chain (mip = roughness * 5), i.e. the Phong exponent 50 of the lecture.
pub const SUBGRAPH_SPECULAR_LOD: f32 = 2.2;

/// The ibl-combine node.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Hash)]
pub struct IblCombine;

/// The percents are mix weights, clamped into \[0, 1\] on upload: beyond them the blend
/// extrapolates into negative radiance (`diffuse_percent` 2 with `diffuse` 0.2 gives
/// -0.6 `base`; a negative `specular_percent` subtracts the reflection).
pub const PERCENT_DOMAIN: ParamDomain = ParamDomain::Range { min: 0.0, max: 1.0 };

/// CPU reference of `ibl-combine` (the WGSL `mix` is `x (1 - a) + y a`), percents brought
/// into [`PERCENT_DOMAIN`] as the upload does.
pub fn ibl_combine(
    base: Vec3,
    diffuse: Vec3,
    specular: Vec3,
    diffuse_percent: f32,
    specular_percent: f32,
) -> Vec3 {
    let percent = |p: f32| PERCENT_DOMAIN.apply(&[p])[0];
    let (diffuse_percent, specular_percent) = (percent(diffuse_percent), percent(specular_percent));
    let mix = |x: Vec3, y: Vec3, a: f32| x * (1.0 - a) + y * a;
    let c = mix(base, diffuse * base, diffuse_percent);
    mix(c, specular + c, specular_percent)
}

shadeloom_core::node_ports! {
    /// [`IblCombine`]'s typed handle.
    pub struct IblCombineNode for IblCombine as |_ibl| {
        kind: KIND;
        description: "The lecture's IBL combination: c = mix(base, diffuse*base, diffuse_percent); color = mix(c, specular + c, specular_percent).";
        options {}
        inputs {
            base: fluent::Vec3;
            diffuse: fluent::Vec3;
            specular: fluent::Vec3 = Value::Vec3([0.0; 3]);
        }
        outputs {
            color: fluent::Vec3;
        }
        params {
            diffuse_percent: f32 = 1.0, domain PERCENT_DOMAIN;
            specular_percent: f32 = 0.5, domain PERCENT_DOMAIN;
        }
    }
}

impl Node for IblCombine {
    shadeloom_core::declared_node!(signature);

    fn emit(&self, b: &mut NodeBuilder<'_>) {
        let base = b.input(Self::INPUTS.base);
        let base = b.bind("base", base);
        let (diffuse, diffuse_percent) = (
            b.input(Self::INPUTS.diffuse),
            b.param(Self::PARAMS.diffuse_percent),
        );
        let c = b.let_(
            "diffuse_mix",
            base.mix(&(diffuse * &base), &diffuse_percent),
        );
        let (specular, specular_percent) = (
            b.input(Self::INPUTS.specular),
            b.param(Self::PARAMS.specular_percent),
        );
        b.output(
            Self::OUTPUTS.color,
            c.mix(&(specular + &c), &specular_percent),
        );
    }
}

/// The `ibl-cube` subgraph (module docs).
pub fn ibl_subgraph() -> Subgraph {
    let mut sub = Subgraph::new(SUBGRAPH);
    let g = &mut sub.graph;
    let irradiance_map = g.add(
        "irradiance_map",
        Texture::new("@irradiance", TextureDimension::Cube, ColorSpace::Linear),
    );
    let specular_map = g.add(
        "specular_map",
        Texture::new("@specular", TextureDimension::Cube, ColorSpace::Linear),
    );
    let diffuse = g.add("diffuse", EnvLookup::irradiance_cube());
    g.set_param(diffuse, "scale", [std::f32::consts::FRAC_1_PI; 3]);
    let specular = g.add("specular", EnvLookup::specular_cube());
    g.set_param(specular, "lod", SUBGRAPH_SPECULAR_LOD);
    let combine = g.add("combine", IblCombine);
    g.connect(irradiance_map, diffuse, "map")
        .connect(specular_map, specular, "map")
        .connect(diffuse.out("color"), combine, "diffuse")
        .connect(specular.out("color"), combine, "specular");
    sub.expose_input("base", combine, "base")
        .expose_input("normal", diffuse, "normal")
        .expose_input("normal", specular, "normal")
        .expose_input("view", specular, "view")
        .expose_output("color", combine.out("color"))
        .expose_output("diffuse", diffuse.out("color"))
        .expose_output("specular", specular.out("color"));
    sub
}

pub fn register(r: &mut Registry) {
    r.register_declared::<IblCombine>();
    r.register_subgraph(ibl_subgraph());
}

#[cfg(test)]
mod tests {
    use super::*;
    use shadeloom_core::Options;
    use shadeloom_core::declare::DeclaredNode;
    use shadeloom_core::probe::validate_node;
    use shadeloom_core::{Builtin, Graph, SceneInfo, compile};
    use std::sync::Arc;

    #[test]
    fn combine_matches_the_lecture_formula() {
        let base = Vec3::new(0.8, 0.5, 0.2);
        let diffuse = Vec3::new(0.3, 0.4, 0.5);
        let specular = Vec3::new(1.5, 1.0, 0.5);
        // Percent 0 / 0: the base color; 1 / 0: diffuse * base; 1 / 1: + specular.
        assert_eq!(ibl_combine(base, diffuse, specular, 0.0, 0.0), base);
        assert!((ibl_combine(base, diffuse, specular, 1.0, 0.0) - diffuse * base).length() < 1e-6);
        let full = ibl_combine(base, diffuse, specular, 1.0, 1.0);
        assert!((full - (diffuse * base + specular)).length() < 1e-6);
        // The second mix is c + sp * specular.
        let half = ibl_combine(base, diffuse, specular, 0.25, 0.5);
        let c = base + (diffuse * base - base) * 0.25;
        assert!((half - (c + 0.5 * specular)).length() < 1e-6);
    }

    #[test]
    fn percents_are_clamped_into_0_1_on_upload_so_the_blend_stays_non_negative() {
        let (base, dark, bright) = (Vec3::splat(0.5), Vec3::splat(0.2), Vec3::ONE);
        // Unclamped, 2 would give base * (1 - 2 + 2 * 0.2) = -0.3.
        assert_eq!(ibl_combine(base, dark, Vec3::ZERO, 2.0, 0.0), dark * base);
        // Unclamped, -1 would subtract the reflection.
        assert_eq!(ibl_combine(base, dark, bright, 1.0, -1.0), dark * base);
        assert_eq!(ibl_combine(base, dark, bright, f32::NAN, f32::NAN), base);
        // The upload does the same, so the GPU reads what the reference computes with.
        let m = crate::test_support::check_example("ibl.ron");
        for param in ["diffuse_percent", "specular_percent"] {
            let up = |v: f32| crate::test_support::uploaded_f32(&m, param, v);
            assert_eq!(
                [up(2.0), up(-3.0), up(f32::NAN), up(0.35)],
                [1.0, 0.0, 0.0, 0.35]
            );
        }
    }

    #[test]
    fn combine_validates_and_rejects_options() {
        validate_node(Arc::new(IblCombine)).unwrap_or_else(|e| panic!("{e}"));
        assert!(IblCombine::from_options(&Options::new().with("percent", 1.0)).is_err());
    }

    #[test]
    fn subgraph_expands_and_compiles_in_code() {
        let mut g = Graph::new("ibl in code");
        let inst = g
            .instance(
                "ibl",
                &ibl_subgraph(),
                &[
                    ("base", Value::Vec3([0.9, 0.6, 0.3]).into()),
                    ("normal", Builtin::NORMAL.into()),
                ],
            )
            .unwrap();
        g.output("color", inst.out("color").unwrap());
        let m = compile(&g, &SceneInfo::default()).unwrap_or_else(|e| panic!("{e}"));
        // Irradiance at the normal (implicit LOD), specular at the prefiltered level.
        let s = shadeloom_core::inspect::fragment(&m);
        assert_eq!((s.implicit_samples, s.level_samples), (1, 1), "{s:?}");
        let lod = m
            .reflection
            .uniform("ibl/specular.lod")
            .expect("lod uniform");
        assert_eq!(lod.default.0, vec![SUBGRAPH_SPECULAR_LOD]);
        assert!(
            m.reflection
                .uniform("ibl/combine.diffuse_percent")
                .is_some()
        );
    }

    #[test]
    fn ibl_example_compiles_for_every_target() {
        let m = crate::test_support::check_example("ibl.ron");
        assert_eq!(shadeloom_core::inspect::fragment(&m).level_samples, 1);
        crate::test_support::check_example("ibl_subgraph.ron");
    }
}
