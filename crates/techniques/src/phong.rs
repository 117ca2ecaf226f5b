//! `phong` and `blinn-phong`: diffuse plus a specular lobe with an exponent and a gloss map,
//! for 1-4 lights (the lecture lights the perturbed normal with Phong).
//!
//! # Formula
//! With unit N, V, L_i (inputs normalized here by one cheap guard, `v * inverseSqrt(max(v.v,
//! 1e-30))`, skipped for core's builtins, which are unit already; zero vectors contribute
//! nothing):
//! ```text
//! d_i = max(N.L_i, 0)
//! phong:       c_i = R_i.V,  R_i = reflect(-L_i, N) = 2 (N.L_i) N - L_i
//! blinn-phong: c_i = N.H_i,  H_i = normalize(L_i + V)
//! s_i = k * c_i^n             if N.L_i > 0 and c_i > 0, else 0   (lecture form)
//! s_i = k * (N.L_i) * c_i^n   likewise                            (normalized: true)
//! diffuse  = base * sum_i(light_color_i * d_i)
//! specular = specular_color * gloss * sum_i(light_color_i * s_i)
//! color    = ambient * base + diffuse + specular
//! ```
//! `n = clamp(exponent, 1, 10000)`, applied on upload ([`EXPONENT_DOMAIN`]): below 1 the lobe is no highlight and `pow(0, 0)` is
//! undefined; `pow` only ever sees a positive base. `k = 1` (the lecture's form) or, with
//! `normalized: true`, the energy normalization in these units (diffuse without 1/pi, i.e.
//! radiance = pi * BRDF * light * cos): `k = (n + 2) / 2` for Phong (Lewis 1994),
//! `(n + 2)(n + 4) / (8 (2^(-n/2) + n))` for Blinn-Phong (the exact factor, Giesen 2009; the
//! popular `(n + 8) / 8` overshoots by up to 2.4% at low n), and the lobe is a BRDF, so it takes the cosine of incidence N.L like the
//! diffuse term (the lecture's form does not). Then a white Phong lobe reflects exactly all
//! energy at normal incidence and `base + specular_color <= 1` keeps the directional albedo
//! <= 1 (tested).
//!
//! The specular term is cut where `N.L <= 0` (light behind the surface), which Blinn-Phong
//! would otherwise light when `N.H > 0`. Vectors can be world space (defaults: builtins) or
//! all tangent space (from `to-tangent-space` with the tangent-space normal); they must agree.
//!
//! The ports, their types and defaults are declared once, in [`LightingNode`]'s
//! declaration (`shadeloom nodes` prints them). Cost: ~15 ALU for N and V, then per light ~30 ALU (one `pow`, Blinn-Phong one more
//! normalize); no texture fetch.

use shadeloom_core::declare::{OptionSet, describe};
use shadeloom_core::fluent::{self, TypedNode};
use shadeloom_core::{
    Builtin, Expr, Node, NodeBuilder, OptionError, Options, ParamDomain, Registry, Signature,
    SpecializeContext, Specialized, Value, select,
};
use std::sync::Arc;

/// Registry name of the Phong model.
pub const PHONG: &str = "phong";

pub mod physical;
/// Registry name of the Blinn-Phong model.
pub const BLINN_PHONG: &str = "blinn-phong";

pub fn register(r: &mut Registry) {
    for model in [Model::Phong, Model::BlinnPhong] {
        r.register(
            model.kind(),
            Lighting::describe(model),
            move |o: &Options| {
                Ok(Arc::new(Lighting::from_options(model, o)?) as Arc<dyn shadeloom_core::Node>)
            },
        );
    }
}

/// Which specular lobe.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Model {
    /// `(R.V)^n`.
    Phong,
    /// `(N.H)^n`.
    BlinnPhong,
}

impl Model {
    /// The registry name of the model's node.
    pub fn kind(self) -> &'static str {
        match self {
            Model::Phong => PHONG,
            Model::BlinnPhong => BLINN_PHONG,
        }
    }
    /// What the kind's description says first.
    fn summary(self) -> &'static str {
        match self {
            Model::Phong => {
                "Phong lighting: base * N.L + specular_color * gloss * (R.V)^exponent per light, plus ambient * base."
            }
            Model::BlinnPhong => {
                "Blinn-Phong lighting: base * N.L + specular_color * gloss * (N.H)^exponent per light, plus ambient * base."
            }
        }
    }
}

/// Invalid arguments to the constructors.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum LightingError {
    #[error("light count must be 1..=4, got {0}")]
    LightCount(u8),
}

/// The `phong` / `blinn-phong` node (see the module docs).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct Lighting {
    pub model: Model,
    lights: u8,
    pub normalized: bool,
    /// The BRDF in physical light units, three.js's `MeshPhongMaterial` (see [`physical`]).
    pub physical: bool,
}

/// Largest exponent: beyond it the lobe is narrower than f32 can resolve near c = 1.
pub const MAX_EXPONENT: f32 = 10000.0;

/// The exponent is clamped into [1, MAX_EXPONENT] on upload (below 1 the lobe is no highlight
/// and `pow(0, 0)` is undefined), once per change rather than per pixel.
pub const EXPONENT_DOMAIN: ParamDomain = ParamDomain::Range {
    min: 1.0,
    max: MAX_EXPONENT,
};

impl Lighting {
    /// Phong with one light, the lecture's (unnormalized) lobe.
    pub fn phong() -> Self {
        Lighting {
            model: Model::Phong,
            lights: 1,
            normalized: false,
            physical: false,
        }
    }
    pub fn blinn_phong() -> Self {
        Lighting {
            model: Model::BlinnPhong,
            ..Self::phong()
        }
    }
    /// Sums `lights` (1..=4) lights.
    pub fn lights(mut self, lights: u8) -> Result<Self, LightingError> {
        if !(1..=4).contains(&lights) {
            return Err(LightingError::LightCount(lights));
        }
        self.lights = lights;
        Ok(self)
    }
    pub fn normalized(mut self, normalized: bool) -> Self {
        self.normalized = normalized;
        self
    }
    /// The BRDF in physical light units (see [`physical`]); `normalized` is then unused.
    pub fn physical(mut self, physical: bool) -> Self {
        self.physical = physical;
        self
    }
    pub fn light_count(&self) -> u8 {
        self.lights
    }
    /// The `model` node that options `o` describe.
    pub fn from_options(model: Model, o: &Options) -> Result<Self, OptionError> {
        let options = LightingOptions::read_options(o)?;
        Lighting {
            model,
            lights: 1,
            normalized: options.normalized,
            physical: options.physical,
        }
        .lights(options.lights)
        .map_err(OptionError::invalid)
    }
    /// The registry description of `model`'s kind.
    pub fn describe(model: Model) -> String {
        let typical = Lighting {
            model,
            ..Self::phong()
        };
        describe(
            model.summary(),
            &LightingOptions::option_specs(),
            &Self::port_docs(),
            Some(&typical.signature()),
        )
    }
}

shadeloom_core::node_ports! {
    /// [`Lighting`]'s typed handle: `.light(i, direction)` and `.light_color(i, color)` for
    /// light `i`.
    pub struct LightingNode for Lighting as |lit| {
        options as LightingOptions {
            lights: u8 = 1, range 1..=4;
            /// The energy-normalized lobe: (n+2)/2 for Phong, the exact
            /// (n+2)(n+4)/(8(2^(-n/2)+n)) for Blinn-Phong.
            normalized: bool = false;
            /// The BRDF in physical light units as three.js's MeshPhongMaterial: diffuse
            /// base / pi, three's Blinn-Phong lobe (Schlick Fresnel of specular_color,
            /// (n/2 + 1) / (4 pi) (N.H)^n) or the normalized Phong lobe / pi, point lights
            /// with KHR_lights_punctual's inverse square and `ranges`, ambient an irradiance.
            physical: bool = false;
        }
        inputs {
            normal: fluent::Vec3 = Builtin::NORMAL;
            view: fluent::Vec3 = Builtin::ViewDir;
            position: fluent::Vec3 = Builtin::POSITION, when lit.physical;
            base_color: fluent::Vec3 = Value::Vec3([1.0, 1.0, 1.0]);
            /// Multiplies the specular, e.g. a gloss map's channel.
            gloss: f32 = Value::F32(1.0);
        }
        per_light_inputs(i < lit.lights) {
            light: fluent::Vec3 = Builtin::LightDir(i);
            light_color: fluent::Vec3 = Builtin::LightColor(i);
        }
        outputs {
            color: fluent::Vec3;
            diffuse: fluent::Vec3;
            specular: fluent::Vec3;
        }
        params {
            specular_color: [f32; 3] = [0.5, 0.5, 0.5];
            exponent: f32 = 32.0, domain EXPONENT_DOMAIN;
            ambient: [f32; 3] = [0.03, 0.03, 0.03];
            /// Range per light (KHR_lights_punctual; 0: none), with `physical`.
            ranges: [f32; 4] = [0.0; 4], when lit.physical;
        }
        builtins: if lit.physical {
            crate::punctual::builtins(lit.lights)
        } else {
            Vec::new()
        };
    }
}

impl From<&Lighting> for LightingOptions {
    fn from(node: &Lighting) -> Self {
        LightingOptions {
            lights: node.lights,
            normalized: node.normalized,
            physical: node.physical,
        }
    }
}

impl Node for Lighting {
    fn kind(&self) -> &str {
        self.model.kind()
    }
    fn options(&self) -> Options {
        LightingOptions::from(self).write_options()
    }
    fn signature(&self) -> Signature {
        self.declared_signature()
    }
    fn emit(&self, b: &mut NodeBuilder<'_>) {
        // Written inline and specialized to the model and `normalized` (no helper taking the
        // options as arguments, whose dead branches every back end would keep). Inputs core
        // already made unit are used as they are.
        let normal = b.input(Self::INPUTS.normal);
        let n = b.safe_normalize("n", normal);
        let view = b.input(Self::INPUTS.view);
        let v = b.safe_normalize("v", view);
        let base = b.input(Self::INPUTS.base_color);
        let base = b.bind("base", base);
        let exponent = b.param(Self::PARAMS.exponent);
        let e = b.bind("e", exponent);
        if self.physical {
            return physical::emit(self, b, &n, &v, &base, &e);
        }
        // k: the energy normalization (the lecture's lobe: 1).
        let k = self.normalized.then(|| {
            let k = match self.model {
                Model::Phong => (&e + 2.0) * 0.5,
                Model::BlinnPhong => (&e + 2.0) * (&e + 4.0) / (8.0 * ((-0.5 * &e).exp2() + &e)),
            };
            b.let_("k", k)
        });
        let (mut diffuse, mut specular): (Option<Expr>, Option<Expr>) = (None, None);
        let zero = Expr::f32(0.0);
        for i in 0..usize::from(self.lights) {
            let light = b.input(Self::INPUTS.light[i]);
            let l = b.safe_normalize(&format!("l{i}"), light);
            let ndl = b.let_(&format!("ndl{i}"), n.dot(&l));
            let c = match self.model {
                // R.V with R = reflect(-L, N) = 2 (N.L) N - L.
                Model::Phong => (-&l).reflect(&n).dot(&v),
                Model::BlinnPhong => {
                    let h = b.safe_normalize(&format!("h{i}"), &l + &v);
                    n.dot(&h)
                }
            };
            let c = b.let_(&format!("c{i}"), c);
            // The normalized lobe is a BRDF, so it takes the cosine of incidence; the lecture's not.
            let lobe = c.max(&zero).pow(&e);
            let lobe = match &k {
                Some(k) => k * &ndl * lobe,
                None => lobe,
            };
            let s = b.let_(
                &format!("s{i}"),
                select(&zero, &lobe, &(ndl.gt(&zero) & c.gt(&zero))),
            );
            let color = b.input(Self::INPUTS.light_color[i]);
            let d_term = &color * ndl.max(&zero);
            let s_term = color * s;
            diffuse = Some(diffuse.map_or(d_term.clone(), |d| d + &d_term));
            specular = Some(specular.map_or(s_term.clone(), |s| s + &s_term));
        }
        let (diffuse, specular) = (
            diffuse.unwrap_or_else(|| Expr::vec3(0.0, 0.0, 0.0)),
            specular.unwrap_or_else(|| Expr::vec3(0.0, 0.0, 0.0)),
        );
        let d = b.output(Self::OUTPUTS.diffuse, &base * diffuse);
        let (specular_color, gloss) = (
            b.param(Self::PARAMS.specular_color),
            b.input(Self::INPUTS.gloss),
        );
        let s = b.output(Self::OUTPUTS.specular, specular_color * gloss * specular);
        let ambient = b.param(Self::PARAMS.ambient);
        b.output(Self::OUTPUTS.color, ambient * &base + d + s);
    }
    /// Lights the scene does not have leave the sum (with none, only the ambient term stays).
    fn specialize_in(&self, cx: &SpecializeContext<'_>) -> Option<Specialized> {
        let count = cx.scene.light_count()?;
        let lights = u8::try_from(count).unwrap_or(u8::MAX);
        (lights < self.lights).then(|| Specialized {
            node: Box::new(Lighting { lights, ..*self }),
            kind: shadeloom_core::DiagnosticKind::Fold,
            reason: format!(
                "the scene has {count} light(s): the sum over {} lights keeps {lights}",
                self.lights
            ),
        })
    }
}

/// CPU reference: the same f32 function as the WGSL.
pub mod reference {
    use super::{EXPONENT_DOMAIN, Model};
    use glam::{Vec2, Vec3};

    /// One light: direction towards the light and color times intensity.
    #[derive(Debug, Clone, Copy, PartialEq)]
    pub struct Light {
        pub dir: Vec3,
        pub color: Vec3,
    }

    /// The node's inputs and params other than the vectors.
    #[derive(Debug, Clone, Copy, PartialEq)]
    pub struct Surface {
        pub base_color: Vec3,
        pub gloss: f32,
        pub specular_color: Vec3,
        pub exponent: f32,
        pub ambient: Vec3,
    }

    impl Default for Surface {
        /// The node's defaults.
        fn default() -> Self {
            Surface {
                base_color: Vec3::ONE,
                gloss: 1.0,
                specular_color: Vec3::splat(0.5),
                exponent: 32.0,
                ambient: Vec3::splat(0.03),
            }
        }
    }

    #[derive(Debug, Clone, Copy, PartialEq)]
    pub struct Shading {
        pub color: Vec3,
        pub diffuse: Vec3,
        pub specular: Vec3,
    }

    /// The emitted guard `v * inverseSqrt(max(dot(v, v), 1e-30))`: unit vector, zero for a
    /// zero vector (and for one so huge that its dot overflows), shorter than unit only below
    /// |v| = 1e-15.
    pub fn safe_normalize(v: Vec3) -> Vec3 {
        v * (1.0 / v.dot(v).max(1e-30).sqrt())
    }

    /// The emitted per-light code: (diffuse factor max(N.L, 0), specular factor) for unit n, v, l.
    pub fn lobe(model: Model, normalized: bool, n: Vec3, v: Vec3, l: Vec3, exponent: f32) -> Vec2 {
        let ndl = n.dot(l);
        let e: f32 = EXPONENT_DOMAIN.apply(&[exponent])[0];
        let r = 2.0 * ndl * n - l;
        let c = match model {
            Model::Phong => r.dot(v),
            Model::BlinnPhong => n.dot(safe_normalize(l + v)),
        };
        let k = match (normalized, model) {
            (false, _) => 1.0,
            (true, Model::Phong) => (e + 2.0) * 0.5,
            (true, Model::BlinnPhong) => (e + 2.0) * (e + 4.0) / (8.0 * ((-0.5 * e).exp2() + e)),
        };
        let cos_in = if normalized { ndl } else { 1.0 };
        let s = if ndl > 0.0 && c > 0.0 {
            k * cos_in * c.max(0.0).powf(e)
        } else {
            0.0
        };
        Vec2::new(ndl.max(0.0), s)
    }

    /// The node's outputs.
    pub fn shade(
        model: Model,
        normalized: bool,
        normal: Vec3,
        view: Vec3,
        lights: &[Light],
        s: &Surface,
    ) -> Shading {
        let n = safe_normalize(normal);
        let v = safe_normalize(view);
        let (mut d, mut sp) = (Vec3::ZERO, Vec3::ZERO);
        for light in lights {
            let f = lobe(
                model,
                normalized,
                n,
                v,
                safe_normalize(light.dir),
                s.exponent,
            );
            d += light.color * f.x;
            sp += light.color * f.y;
        }
        let diffuse = s.base_color * d;
        let specular = s.specular_color * s.gloss * sp;
        Shading {
            color: s.ambient * s.base_color + diffuse + specular,
            diffuse,
            specular,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::reference::*;
    use super::*;
    use glam::{Vec3, Vec4};
    use shadeloom_core::probe::validate_node;
    use std::sync::Arc;

    /// Directional albedo (1/pi) * integral over the view hemisphere of out(V) cos(theta_V)
    /// for a unit white light from `l`: midpoint rule, 1200 x 1200 in (theta, phi).
    fn albedo(model: Model, normalized: bool, l: Vec3, s: &Surface) -> f64 {
        let n = Vec3::Z;
        let (nt, np) = (1200, 1200);
        let (dt, dp) = (
            std::f64::consts::FRAC_PI_2 / nt as f64,
            std::f64::consts::TAU / np as f64,
        );
        let light = [Light {
            dir: l,
            color: Vec3::ONE,
        }];
        let surface = Surface {
            ambient: Vec3::ZERO,
            ..*s
        };
        let mut sum = 0.0f64;
        for i in 0..nt {
            let t = (i as f64 + 0.5) * dt;
            let w = t.cos() * t.sin() * dt * dp;
            for j in 0..np {
                let p = (j as f64 + 0.5) * dp;
                let v = Vec3::new(
                    (t.sin() * p.cos()) as f32,
                    (t.sin() * p.sin()) as f32,
                    t.cos() as f32,
                );
                let out = shade(model, normalized, n, v, &light, &surface).color;
                sum += f64::from(out.x) * w;
            }
        }
        sum / std::f64::consts::PI
    }

    fn spec_only(exponent: f32) -> Surface {
        Surface {
            base_color: Vec3::ZERO,
            specular_color: Vec3::ONE,
            exponent,
            ..Surface::default()
        }
    }

    #[test]
    fn phong_lobe_energy_at_normal_incidence() {
        // Unnormalized Phong at normal incidence: integral of cos^(n+1) = 2 pi / (n + 2),
        // so the albedo is 2 / (n + 2); the normalized lobe reflects exactly 1.
        for n in [1.0f32, 8.0, 32.0, 100.0] {
            let raw = albedo(Model::Phong, false, Vec3::Z, &spec_only(n));
            let want = 2.0 / (f64::from(n) + 2.0);
            assert!(
                (raw - want).abs() < 2e-3 * want.max(0.1),
                "n {n}: {raw} vs {want}"
            );
            let norm = albedo(Model::Phong, true, Vec3::Z, &spec_only(n));
            println!(
                "phong n {n}: albedo raw {raw:.5} (2/(n+2) = {want:.5}), normalized {norm:.5}"
            );
            assert!((norm - 1.0).abs() < 3e-3, "n {n}: {norm}");
        }
    }

    #[test]
    fn normalized_lobes_conserve_energy() {
        let surface = |n: f32| Surface {
            base_color: Vec3::splat(0.6),
            specular_color: Vec3::splat(0.4),
            exponent: n,
            ..Surface::default()
        };
        for model in [Model::Phong, Model::BlinnPhong] {
            for n in [1.0f32, 10.0, 50.0] {
                for deg in [0.0f32, 45.0, 80.0] {
                    let t = deg.to_radians();
                    let l = Vec3::new(t.sin(), 0.0, t.cos());
                    // Reflected / incident energy: the output carries the cosine of incidence.
                    let a = albedo(model, true, l, &surface(n)) / f64::from(t.cos());
                    println!("{model:?} normalized n {n} light {deg} deg: albedo {a:.4}");
                    assert!(a <= 1.0 + 3e-3, "{model:?} n {n} at {deg}: {a}");
                    // The diffuse part alone reflects 0.6.
                    assert!(a > 0.6 - 2e-3, "{model:?} n {n} at {deg}: {a}");
                }
            }
        }
    }

    #[test]
    fn light_behind_the_surface_gives_no_light() {
        let n = Vec3::Z;
        let mut lit_blinn_h = 0;
        for i in 0..20 {
            for j in 0..20 {
                let a = i as f32 * 0.31;
                let l = Vec3::new(a.cos(), a.sin(), -0.01 - 0.05 * j as f32).normalize();
                for k in 0..10 {
                    let b = k as f32 * 0.6;
                    let v = Vec3::new(b.cos() * 0.8, b.sin() * 0.8, 0.6);
                    lit_blinn_h += usize::from(n.dot((l + v).normalize()) > 0.0);
                    for model in [Model::Phong, Model::BlinnPhong] {
                        let f = lobe(model, true, n, v, l, 8.0);
                        assert_eq!(f, glam::Vec2::ZERO, "{model:?} l {l} v {v}");
                    }
                }
            }
        }
        // The cases where Blinn-Phong's N.H is positive although N.L is not were exercised.
        assert!(lit_blinn_h > 100, "{lit_blinn_h}");
    }

    #[test]
    fn hard_cases_stay_finite() {
        let vs = [
            Vec3::Z,
            Vec3::new(1.0, 0.0, 1e-7),
            Vec3::new(1.0, 0.0, -1e-7),
            Vec3::new(0.0, 1.0, 0.0),
            Vec3::ZERO,
            Vec3::new(1e-30, 0.0, 0.0),
            Vec3::new(3e19, -1e19, 2e19),
        ];
        let exponents = [-5.0f32, 0.0, 1e-8, 1.0, 64.0, 1e4, 1e30, f32::INFINITY];
        for model in [Model::Phong, Model::BlinnPhong] {
            for normalized in [false, true] {
                for n in vs {
                    for v in vs {
                        for l in vs {
                            for e in exponents {
                                let s = Surface {
                                    exponent: e,
                                    ..Surface::default()
                                };
                                let light = [Light {
                                    dir: l,
                                    color: Vec3::ONE,
                                }];
                                let out = shade(model, normalized, n, v, &light, &s);
                                assert!(
                                    out.color.is_finite() && out.color.min_element() >= 0.0,
                                    "{model:?} n {n} v {v} l {l} e {e}: {out:?}"
                                );
                                let bound = 1.0 + 0.5 * (MAX_EXPONENT + 2.0) + 0.03;
                                assert!(out.color.max_element() <= bound);
                            }
                        }
                    }
                }
            }
        }
        // Exponent 0 is clamped to 1: a lobe, not the constant pow(c, 0) = 1.
        let l = Vec3::new(0.6, 0.0, 0.8);
        let v = Vec3::new(0.0, 0.6, 0.8);
        let f0 = lobe(Model::Phong, false, Vec3::Z, v, l, 0.0);
        let f1 = lobe(Model::Phong, false, Vec3::Z, v, l, 1.0);
        assert_eq!(f0, f1);
        assert!(f1.y < 1.0 && f1.y > 0.0);
    }

    #[test]
    fn grazing_light_fades_out() {
        let v = Vec3::new(-0.7, 0.0, 0.714).normalize();
        let mut prev = f32::INFINITY;
        for z in [0.5f32, 0.1, 1e-2, 1e-4, 1e-7, 0.0] {
            let l = Vec3::new(1.0, 0.0, z).normalize();
            let f = lobe(Model::Phong, false, Vec3::Z, v, l, 16.0);
            assert!(f.x <= z + 1e-6 && f.y.is_finite());
            assert!(f.x <= prev);
            prev = f.x;
        }
        assert_eq!(
            lobe(Model::BlinnPhong, false, Vec3::Z, v, Vec3::X, 16.0).y,
            0.0
        );
    }

    #[test]
    fn lights_add_up_and_gloss_scales_specular() {
        let n = Vec3::new(0.1, 0.2, 1.0);
        let v = Vec3::new(0.3, -0.2, 1.0);
        let l = [
            Light {
                dir: Vec3::new(0.5, 0.1, 1.0),
                color: Vec3::new(1.0, 0.5, 0.2),
            },
            Light {
                dir: Vec3::new(-0.4, 0.6, 0.7),
                color: Vec3::new(0.2, 0.3, 1.0),
            },
        ];
        let s = Surface::default();
        let both = shade(Model::BlinnPhong, false, n, v, &l, &s);
        let a = shade(Model::BlinnPhong, false, n, v, &l[..1], &s);
        let b = shade(Model::BlinnPhong, false, n, v, &l[1..], &s);
        assert!((both.diffuse - (a.diffuse + b.diffuse)).abs().max_element() < 1e-6);
        assert!(
            (both.specular - (a.specular + b.specular))
                .abs()
                .max_element()
                < 1e-6
        );
        let half = shade(
            Model::BlinnPhong,
            false,
            n,
            v,
            &l,
            &Surface { gloss: 0.5, ..s },
        );
        assert!((half.specular * 2.0 - both.specular).abs().max_element() < 1e-6);
        assert_eq!(half.diffuse, both.diffuse);
        assert!(both.specular.max_element() > 0.01);
    }

    #[test]
    fn tangent_space_lighting_matches_world_space() {
        // The lecture's path (L, V moved by rows T, B, N; tangent-space normal) and the world
        // path (normal moved out) light the same when the frame is orthonormal.
        use crate::perturb_normal::reference::{to_tangent_space, vertex_frame};
        let t = Vec3::new(0.0, 0.6, 0.8);
        let nrm = Vec3::X;
        for w in [1.0f32, -1.0] {
            let tangent = Vec4::new(t.x, t.y, t.z, w);
            let n_ts = Vec3::new(0.3, -0.2, 0.93).normalize();
            let n_world = vertex_frame(n_ts, nrm, tangent);
            let l = Vec3::new(0.5, -0.5, 0.5);
            // Near the mirror direction, so the highlight is part of the comparison.
            let v = 2.0 * n_world.dot(l) * n_world - l + Vec3::new(0.05, 0.02, -0.03);
            for model in [Model::Phong, Model::BlinnPhong] {
                let s = Surface::default();
                let world = shade(
                    model,
                    false,
                    n_world,
                    v,
                    &[Light {
                        dir: l,
                        color: Vec3::ONE,
                    }],
                    &s,
                );
                let ts = shade(
                    model,
                    false,
                    n_ts,
                    to_tangent_space(v, nrm, tangent),
                    &[Light {
                        dir: to_tangent_space(l, nrm, tangent),
                        color: Vec3::ONE,
                    }],
                    &s,
                );
                assert!(
                    (world.color - ts.color).abs().max_element() < 1e-5,
                    "{world:?} {ts:?}"
                );
                assert!(world.specular.max_element() > 1e-3);
            }
        }
    }

    #[test]
    fn every_variant_validates_standalone() {
        for model in [Model::Phong, Model::BlinnPhong] {
            for (normalized, physical) in [(false, false), (true, false), (false, true)] {
                for lights in 1..=4 {
                    let node = Lighting {
                        model,
                        lights: 1,
                        normalized,
                        physical,
                    }
                    .lights(lights)
                    .unwrap();
                    validate_node(Arc::new(node)).unwrap_or_else(|e| panic!("{node:?}: {e}"));
                }
            }
        }
        assert_eq!(
            Lighting::phong().lights(0),
            Err(LightingError::LightCount(0))
        );
        assert!(Lighting::phong().lights(5).is_err());
        let r = crate::registry();
        let o = Options::new()
            .with("lights", 2u32)
            .with("normalized", true)
            .with("physical", false);
        assert_eq!(r.create("blinn-phong", &o).unwrap().options(), o);
        let physical = Options::new()
            .with("lights", 1u32)
            .with("normalized", false)
            .with("physical", true);
        assert_eq!(r.create("phong", &physical).unwrap().options(), physical);
        assert!(
            r.create("phong", &Options::new().with("light", 2u32))
                .is_err()
        );
        assert!(
            r.create("phong", &Options::new().with("normalized", "yes"))
                .is_err()
        );
    }
}

#[cfg(test)]
mod brick_wall {
    use shadeloom_core::{Attribute, SceneInfo};

    #[test]
    fn brick_wall_compiles_for_every_target() {
        let m = crate::test_support::check_example_in("brick_wall.ron", &SceneInfo::default());
        // Parallax occlusion's march and the lighting, written inline: one loop, no calls.
        let fragment = shadeloom_core::inspect::fragment(&m);
        assert_eq!(fragment.loops, 1, "{fragment:?}");
        assert!(fragment.calls.is_empty(), "{fragment:?}");
        assert_eq!(fragment.math("Pow"), 1, "{fragment:?}");
        // to-tangent-space's bitangent in the vertex stage, inline too.
        let vertex = shadeloom_core::inspect::vertex(&m);
        assert_eq!(vertex.math("Cross"), 1, "{vertex:?}");
        assert!(vertex.calls.is_empty(), "{vertex:?}");
        // L and V cross as varyings; three textures are bound.
        assert!(
            m.reflection.varyings.len() >= 3,
            "{:?}",
            m.reflection.varyings
        );
        assert_eq!(m.reflection.textures().count(), 3);
        assert!(m.reflection.uniform("pom.scale").is_some());
    }

    #[test]
    fn bump_only_compiles_with_and_without_tangents() {
        let m = crate::test_support::check_example_in(
            "brick_wall_bump_only.ron",
            &SceneInfo::default(),
        );
        // The vertex frame, written inline; no parallax (no loop, one texture lookup per map).
        let fragment = shadeloom_core::inspect::fragment(&m);
        assert!(fragment.calls.is_empty(), "{fragment:?}");
        assert_eq!(fragment.loops, 0, "{fragment:?}");
        assert_eq!(fragment.grad_samples, 0, "{fragment:?}");
        let no_tangents = SceneInfo {
            attributes: vec![Attribute::Normal, Attribute::Uv0],
        };
        let m = crate::test_support::check_example_in("brick_wall_bump_only.ron", &no_tangents);
        assert_eq!(
            shadeloom_core::inspect::fragment(&m).calls,
            ["sl_perturb_normal_cotangent"]
        );
    }
}
