//! **sh-lights**: SH9 irradiance of a residual environment plus the directional lights taken
//! out of it ([`crate::precompute::lights`], baked by `shadeloom bake-sh --extract-lights N`).
//!
//! # Formula
//! `color = scale * (SH9(n) + sum_{i < N} Phi_i max(0, n . s_i))`, SH9 exactly as `sh-eval`'s
//! `order: 2`, `axes: "y-up"` (the c1..c5 form, world `(X, Y, Z)` -> paper `(X, Z, Y)`), and
//! the light directions `s_i` in the world frame (Y up, unit, towards the light).
//!
//! # Ports
//! * options: `lights` (1..=6, the `N` of the bake).
//! * inputs: `normal` (vec3, default the world normal).
//! * params: `coefficients` (`array<vec4<f32>, 9>`, rgb in xyz, the residual's radiance SH,
//!   default: constant radiance 1/pi, E = 1), `lights` (`array<vec4<f32>, 2N>`: light i is
//!   `[2i] = (s.xyz, angular radius)`, `[2i + 1] = (Phi.rgb, 0)`; default all zero: no light),
//!   `scale` (f32, default 1; 1/pi for Lambertian radiance per unit albedo).
//! * outputs: `color` (vec3).
//!
//! # The sun as a scene light
//! A bake's light is also a directional scene light, `position = (s, 0)`: `phong`'s diffuse is
//! `base * color * max(0, n . s)` (no 1/pi), so `color = scale * Phi` (`Phi / pi` next to
//! `scale = 1/pi`) gives the same light. A renderer with shadows can so take the sun over:
//! light the material with `sh-eval` (or `sh-lights` with the remaining lights) on the residual
//! coefficients, which hold no sun, and the sun is not counted twice.
//!
//! # Cost
//! `sh-eval` order 2 plus, per light, 2 uniform reads, a dot (of `(n, 0)` with the whole
//! direction vec4: no swizzle), a max and a multiply-add (unrolled). SPIR-V instructions of the
//! whole module, measured in the tests: sh-eval 223, sh-lights 237 / 246 / 255 / 264 / 274 /
//! 285 for 1..6 lights (6: 1.28 x).

use shadeloom_core::fluent::{self, TypedNode};

use glam::Vec3;
use shadeloom_core::{
    Builtin, Expr, Node, NodeBuilder, OptionError, ParamValue, Registry, SpecializeContext,
    Specialized, Ty,
};

use crate::precompute::lights_fit::LitSh;
use crate::sh_eval::{
    IRRADIANCE_ORDER2, ShAxes, ShEval, ShInputs, coefficients_param, irradiance9, sh_inputs,
    sh_snippet, to_paper,
};

/// Registry name.
pub const KIND: &str = "sh-lights";

/// Most lights one node evaluates.
pub const MAX_LIGHTS: usize = 6;

/// The sh-lights node (see the module docs).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct ShLights {
    /// Number of lights, 1..=[`MAX_LIGHTS`].
    pub lights: usize,
}

/// One light as the node reads it (world frame).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DirectionalLight {
    /// Unit direction towards the light.
    pub direction: Vec3,
    /// Irradiance at normal incidence (rgb).
    pub power: Vec3,
}

impl ShLights {
    pub fn new(lights: usize) -> Result<Self, OptionError> {
        if !(1..=MAX_LIGHTS).contains(&lights) {
            return Err(OptionError::invalid(format!(
                "`lights` must be 1..={MAX_LIGHTS} (got {lights}); with no light use sh-eval"
            )));
        }
        Ok(Self { lights })
    }

    /// CPU reference of `color` (f32, the arithmetic of the WGSL). Lights past
    /// [`Self::lights`] are ignored; missing ones are zero.
    pub fn reference(
        &self,
        coeffs: &[Vec3; 9],
        lights: &[DirectionalLight],
        normal: Vec3,
        scale: f32,
    ) -> Vec3 {
        let mut c = [Vec3::ZERO; 16];
        c[..9].copy_from_slice(coeffs);
        let unit = to_paper(ShAxes::YUp, normal);
        let world = Vec3::new(unit.x, unit.z, unit.y);
        let mut e = irradiance9(&c, unit);
        for l in lights.iter().take(self.lights) {
            e += l.power * world.dot(l.direction).max(0.0);
        }
        e * scale
    }
}

/// The `lights` parameter of an `n`-light node (zero-padded, extra lights dropped).
pub fn lights_param(lights: &[DirectionalLight], n: usize) -> ParamValue {
    let mut v = vec![0.0; 8 * n];
    for (i, l) in lights.iter().take(n).enumerate() {
        v[8 * i..8 * i + 3].copy_from_slice(&l.direction.to_array());
        v[8 * i + 4..8 * i + 7].copy_from_slice(&l.power.to_array());
    }
    ParamValue(v)
}

/// A bake's lights as the node reads them (f32), largest first.
pub fn directional_lights(lit: &LitSh) -> Vec<DirectionalLight> {
    lit.lights
        .iter()
        .map(|l| DirectionalLight {
            direction: l.dir().as_vec3(),
            power: Vec3::from_array(l.power.map(|p| p as f32)),
        })
        .collect()
}

/// The `coefficients` and `lights` parameters of an `n`-light node for a bake, with the
/// angular radius of each light in the direction's `w`.
pub fn params_from_bake(lit: &LitSh, n: usize) -> (ParamValue, ParamValue) {
    let mut lights = lights_param(&directional_lights(lit), n);
    for (i, l) in lit.lights.iter().take(n).enumerate() {
        lights.0[8 * i + 3] = l.angular_radius as f32;
    }
    (coefficients_param(&lit.sh.sh9()), lights)
}

shadeloom_core::node_ports! {
    /// [`ShLights`]'s typed handle.
    pub struct ShLightsNode for ShLights as |sun| {
        kind: KIND;
        description: "SH9 irradiance of a residual environment plus the directional lights extracted from it (`bake-sh --extract-lights N`): scale * (SH9(n) + sum Phi_i max(0, n . s_i)).";
        options {
            lights: usize = 1, range 1..=MAX_LIGHTS as u32;
        }
        inputs {
            normal: fluent::Vec3 = Builtin::NORMAL;
        }
        outputs {
            color: fluent::Vec3;
        }
        params {
            /// 9 vec4s as sh-eval y-up; default sh-eval's: constant radiance 1/pi, whose
            /// irradiance is 1.
            coefficients: fluent::Vec4Array = ShEval::irradiance(2)
                .ok()
                .and_then(|n| {
                    n.signature()
                        .param("coefficients")
                        .map(|p| p.default.clone())
                })
                .unwrap_or_else(|| ParamValue(vec![0.0; 36]));
            /// Two vec4s per light, world frame: (s.xyz, angular radius), then (Phi.rgb, 0).
            lights: fluent::Vec4Array = ParamValue(vec![0.0; 8 * sun.lights]);
            scale: f32 = 1.0;
        }
    }
}

impl Node for ShLights {
    shadeloom_core::declared_node!(signature);

    fn emit(&self, b: &mut NodeBuilder<'_>) {
        let ShInputs {
            unit: u,
            xyz,
            coefficients: c,
            ..
        } = sh_inputs(
            b,
            (Self::INPUTS.normal, Self::PARAMS.coefficients),
            ShAxes::YUp,
            9,
        );
        let mut e = sh_snippet(b, IRRADIANCE_ORDER2, &c, &xyz);
        let lights = b.param(Self::PARAMS.lights);
        // (n, 0) . (s, radius) = n . s without a swizzle per light.
        let n0 = b.let_(
            "n0",
            Expr::construct(Ty::Vec4, &[u.clone(), Expr::f32(0.0)]),
        );
        // Unrolled: a WGSL loop costs more SPIR-V (function variables, loads, stores, the loop
        // blocks) than up to six copies of the body.
        for i in 0..self.lights as u32 {
            let direction = lights.index(2 * i);
            let power = lights.index(2 * i + 1).xyz();
            e = e + power * n0.dot(&direction).max(&Expr::f32(0.0));
        }
        let e = b.let_("value", e);
        let scale = b.param(Self::PARAMS.scale);
        b.output(Self::OUTPUTS.color, e * scale);
    }
    fn specialize_in(&self, cx: &SpecializeContext<'_>) -> Option<Specialized> {
        crate::fold::black_without_environment(self, (Self::INPUTS.normal, Self::OUTPUTS.color), cx)
    }
}

pub fn register(r: &mut Registry) {
    r.register_declared::<ShLights>();
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::precompute::lights::LightOptions;
    use crate::precompute::sampling::fibonacci_sphere;
    use shadeloom_assets::env::EquirectImage;
    use shadeloom_core::Options;
    use shadeloom_core::back::{self, ShaderContents, Target};
    use shadeloom_core::declare::DeclaredNode;
    use shadeloom_core::probe::validate_node;
    use shadeloom_core::{Graph, SceneInfo, compile};
    use std::sync::Arc;

    #[test]
    fn every_light_count_validates_and_options_round_trip() {
        for n in 1..=MAX_LIGHTS {
            let node = ShLights::new(n).unwrap();
            assert_eq!(ShLights::from_options(&node.options()).unwrap(), node);
            validate_node(Arc::new(node)).unwrap_or_else(|e| panic!("{n}: {e}"));
        }
        for bad in [0, MAX_LIGHTS as u32 + 1] {
            assert!(ShLights::from_options(&Options::new().with("lights", bad)).is_err());
        }
        assert!(ShLights::from_options(&Options::new().with("suns", 1u32)).is_err());
    }

    #[test]
    fn reference_equals_the_bake_evaluation() {
        let sun = Vec3::new(0.3, 0.8, -0.5).normalize();
        let env = EquirectImage::from_fn(128, 64, |d| {
            let sky = [0.5 + 0.5 * d.y.max(0.0), 0.6, 0.8];
            if d.dot(sun) > 0.999 {
                sky.map(|c| c + 2000.0)
            } else {
                sky
            }
        });
        // One light: the sun, no fitted lobe.
        let one = LightOptions {
            max_lights: 1,
            ..LightOptions::default()
        };
        let lit = LitSh::bake(&env, &one).unwrap();
        assert_eq!(lit.lights.len(), 1);
        let node = ShLights::new(2).unwrap();
        let lights = directional_lights(&lit);
        let coeffs = lit.sh.sh9();
        for n in fibonacci_sphere(400).into_iter().map(|d| d.as_vec3()) {
            let got = node.reference(&coeffs, &lights, n, 1.0);
            let want = lit.irradiance(n);
            for c in 0..3 {
                assert!(
                    (f64::from(got[c]) - want[c]).abs() < 1e-5 * want[c].abs().max(1.0),
                    "{n}: {got} {want:?}"
                );
            }
        }
        // The parameter layout: direction + radius, power + 0, zero-padded to 2 lights.
        let (c, l) = params_from_bake(&lit, 2);
        assert_eq!(c.0.len(), 36);
        assert_eq!(l.0.len(), 16);
        assert_eq!(l.0[..3], lights[0].direction.to_array());
        assert!(l.0[3] > 0.0 && l.0[7] == 0.0);
        assert_eq!(l.0[4..7], lights[0].power.to_array());
        assert!(l.0[8..].iter().all(|v| *v == 0.0));
    }

    fn spirv_instructions(node: Arc<dyn Node>) -> usize {
        let mut g = Graph::new("cost");
        let n = g.add_arc("n", node);
        g.output("color", n.out("color"));
        let m = compile(&g, &SceneInfo::default()).unwrap();
        let files = back::write(&m, Target::SpirV).unwrap();
        let Some(ShaderContents::SpirV(words)) = files.first().map(|f| &f.contents) else {
            panic!("no SPIR-V");
        };
        // 5 header words; each instruction's first word holds its length in the high 16 bits.
        let mut i = 5;
        let mut count = 0;
        while i < words.len() && words[i] >> 16 != 0 {
            i += (words[i] >> 16) as usize;
            count += 1;
        }
        count
    }

    #[test]
    fn spirv_cost_is_within_1_3_times_sh_eval() {
        let sh = spirv_instructions(Arc::new(ShEval::irradiance(2).unwrap()));
        for n in 1..=MAX_LIGHTS {
            let lit = spirv_instructions(Arc::new(ShLights::new(n).unwrap()));
            let ratio = lit as f64 / sh as f64;
            println!("SPIR-V instructions: sh-eval {sh}, sh-lights({n}) {lit}: {ratio:.3}x");
            assert!(ratio <= 1.3, "{n}: {ratio}");
        }
    }
}
