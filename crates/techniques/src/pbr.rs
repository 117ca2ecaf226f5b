//! `pbr`: glTF 2.0's metallic-roughness material (the specification's appendix B BRDF):
//! Cook-Torrance with the GGX / Trowbridge-Reitz distribution, Smith height-correlated
//! visibility and Schlick's Fresnel, lit by up to four punctual lights and by split-sum
//! image-based lighting.
//!
//! # Formula
//! With unit N, V (inputs normalized by the cheap guard of [`phong`](crate::phong), zero
//! vectors contribute nothing), `base = saturate(base_color)`, `m = saturate(metallic)`,
//! perceptual roughness `r = saturate(roughness)`:
//! ```text
//! c_diff = base (1 - m)                     F0 = mix(0.04, base, m)
//! a = max(r, 0.045)^2 (punctual lights only: r = 0 is a delta the lights cannot hit)
//! NoV = max(N.V, 1e-4)
//! per light i, to_i = p_i.xyz - P p_i.w (frame block position: w 0 directional, 1 point),
//!   L = normalize(to_i), H = normalize(L + V), d2 = to_i . to_i
//!   D   = a^2 / (pi ((N.H)^2 (a^2 - 1) + 1)^2)
//!   Vis = 0.5 / (N.L sqrt(NoV^2 (1 - a^2) + a^2) + NoV sqrt((N.L)^2 (1 - a^2) + a^2))
//!   F   = F0 + (1 - F0) (1 - V.H)^5
//!   f   = (1 - F) c_diff / pi + F D Vis
//!   falloff = 1 (directional), window(d2) / max(d2, 1e-4) (point; KHR_lights_punctual's
//!             inverse square, window = saturate(1 - (d/range)^4)^2, 1 when range <= 0;
//!             range the frame record's where set, else `ranges`), times a spot light's
//!             cone saturate(dot(-L, spot.xyz) + spot.w + 1)^2 (KHR's; see crate::punctual)
//!   direct += f * light_color_i * falloff * max(N.L, 0)
//! indirect = occlusion * (c_diff E / pi + prefiltered(R, r * max_lod) (F0 A + B))
//! color = direct + indirect + emissive
//! ```
//! `R = reflect(-V, N)`; `E` the irradiance (option `diffuse`: `cube` looks up the
//! `irradiance_map` (which stores E, as [`crate::precompute::irradiance`] bakes it) along N,
//! `sh9` evaluates Ramamoorthi-Hanrahan's nine coefficients as `sh-eval` does (y-up), `none`);
//! `prefiltered` the `specular_map` cube (option `specular`: `cube` | `none`) at explicit LOD
//! `r * max_lod`: the chain's mip k holds the GGX-prefiltered radiance at perceptual roughness
//! `k / max_lod` (`bake-ibl --lobe ggx`, see [`crate::precompute::ggx`]; Bevy's mapping);
//! `(A, B)` the split-sum DFG terms (option `dfg`: `analytic`, Karis 2014's fit for mobile, or
//! `lut`, the `dfg_map` texture baked by [`crate::precompute::ggx::dfg_lut`], read at
//! `(NoV, r)` mapped onto its texel centres so that bilinear filtering never wraps), floored
//! at 0 (the fit's B dips to -0.002 near r = 1, its A to -0.04 at N.V = 0, r = 0).
//!
//! Ports: inputs `normal` (@normal), `view` (@view_dir), `position` (@position, with lights),
//! `base_color` (vec3, white), `metallic` (f32, 1), `roughness` (f32, 1; glTF's factors'
//! defaults), `occlusion` (f32, 1: scales the indirect term only), `emissive` (vec3, 0),
//! `light_color0`.. (@light_colorN), `specular_map` (cube), `irradiance_map` (cube),
//! `dfg_map` (2D, R = A, G = B); params `ranges` (vec4, range per light, 0: none),
//! `max_lod` (f32, 5: the specular chain's last mip), `coefficients` (sh9: 9 vec4s).
//! Outputs `color`, `direct`, `indirect` (vec3). Options `lights` 0-4 (1), `diffuse`
//! none|cube|sh9 (cube), `specular` none|cube (cube), `dfg` analytic|lut (analytic).
//!
//! Cost: ~20 ALU for the surface, ~45 ALU per light (two `sqrt`, one `inverseSqrt`, one
//! normalize), the IBL one level lookup (+ one LUT lookup) + one irradiance lookup or ~30 ALU
//! of SH9; a spot's cone ~5 ALU.
//!
//! Hard cases (tested): roughness 0 (clamped for lights, a mirror lookup for IBL) and 1,
//! N.V -> 0 and < 0 (clamped), metallic 0 / 1, a 1e5 sun (finite, bounded by its
//! irradiance times the BRDF's peak), zero vectors, a point light at the surface (d2 floor).

use crate::punctual;
use shadeloom_core::fluent::{self, TypedNode};
use shadeloom_core::scene::Environment;
use shadeloom_core::{
    Builtin, DiagnosticKind, Expr, Node, NodeBuilder, Registry, SpecializeContext, Specialized, Ty,
    Value,
};
use std::f32::consts::FRAC_1_PI;

pub mod reference;
#[cfg(test)]
mod tests;

/// Registry name of the node.
pub const KIND: &str = "pbr";
/// The smallest perceptual roughness the punctual lights see (Filament's, fp16-safe).
pub const MIN_ROUGHNESS: f32 = 0.045;
/// Floor of N.V (grazing and back-facing views), shared with the DFG table's bake.
pub use crate::precompute::ggx::MIN_NOV;
/// Floor of the squared distance to a point light (1 cm at metre units).
pub use crate::punctual::MIN_DISTANCE2;

shadeloom_core::option_enum! {
    /// Where the diffuse image-based term comes from.
    pub enum DiffuseIbl {
        None = "none",
        /// The `irradiance_map` cube (stores E).
        Cube = "cube",
        /// Nine SH coefficients of the radiance (`coefficients`, y-up as `bake-sh` writes them).
        Sh9 = "sh9",
    }
}

shadeloom_core::option_enum! {
    /// How the split-sum DFG terms are computed.
    pub enum Dfg {
        /// Karis 2014's analytic fit.
        Analytic = "analytic",
        /// The `dfg_map` texture.
        Lut = "lut",
    }
}

/// `specular` as RON names it: no specular IBL, or the `specular_map` cube.
const SPECULAR_NAMES: &[(bool, &str)] = &[(false, "none"), (true, "cube")];

/// Invalid arguments to the constructors.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum PbrError {
    #[error("light count must be 0..=4, got {0}")]
    LightCount(u8),
}

/// The `pbr` node (module docs).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct Pbr {
    lights: u8,
    pub diffuse: DiffuseIbl,
    pub specular: bool,
    pub dfg: Dfg,
}

impl Default for Pbr {
    fn default() -> Self {
        Pbr {
            lights: 1,
            diffuse: DiffuseIbl::Cube,
            specular: true,
            dfg: Dfg::Analytic,
        }
    }
}

const COMPONENTS: [&str; 4] = ["x", "y", "z", "w"];

impl Pbr {
    /// One light, irradiance cube, specular cube, analytic DFG.
    pub fn new() -> Self {
        Self::default()
    }
    /// Lights only (no image-based term).
    pub fn lights_only(lights: u8) -> Result<Self, PbrError> {
        Pbr {
            diffuse: DiffuseIbl::None,
            specular: false,
            ..Self::default()
        }
        .lights(lights)
    }
    /// Sums `lights` (0..=4) lights.
    pub fn lights(mut self, lights: u8) -> Result<Self, PbrError> {
        if lights > 4 {
            return Err(PbrError::LightCount(lights));
        }
        self.lights = lights;
        Ok(self)
    }
    pub fn light_count(&self) -> u8 {
        self.lights
    }
    pub fn with_diffuse(self, diffuse: DiffuseIbl) -> Self {
        Pbr { diffuse, ..self }
    }
    pub fn with_specular(self, specular: bool) -> Self {
        Pbr { specular, ..self }
    }
    pub fn with_dfg(self, dfg: Dfg) -> Self {
        Pbr { dfg, ..self }
    }
    fn uses_lut(&self) -> bool {
        self.specular && self.dfg == Dfg::Lut
    }
}

shadeloom_core::node_ports! {
    /// [`Pbr`]'s typed handle: `.light_color(i, color)` for light `i`.
    pub struct PbrNode for Pbr as |pbr| {
        kind: KIND;
        description: "glTF 2.0 metallic-roughness (GGX, Smith height-correlated visibility, Schlick Fresnel) for point lights with KHR_lights_punctual's inverse square and `ranges`, plus split-sum IBL.";
        options {
            lights: u8 = 1, range 0..=4;
            /// irradiance_map storing E, or SH9 `coefficients`.
            diffuse: DiffuseIbl = DiffuseIbl::Cube;
            /// `specular_map` at lod roughness * `max_lod`.
            specular: bool = true, names SPECULAR_NAMES;
            /// The split-sum DFG terms: Karis' fit, or `dfg_map`.
            dfg: Dfg = Dfg::Analytic;
        }
        inputs {
            normal: fluent::Vec3 = Builtin::NORMAL;
            view: fluent::Vec3 = Builtin::ViewDir;
            position: fluent::Vec3 = Builtin::POSITION, when pbr.lights > 0;
            base_color: fluent::Vec3 = Value::Vec3([1.0, 1.0, 1.0]);
            metallic: f32 = Value::F32(1.0);
            roughness: f32 = Value::F32(1.0);
            /// Occludes the indirect terms only.
            occlusion: f32 = Value::F32(1.0);
            emissive: fluent::Vec3 = Value::Vec3([0.0, 0.0, 0.0]);
            specular_map: fluent::TextureCube, when pbr.specular;
            irradiance_map: fluent::TextureCube, when pbr.diffuse == DiffuseIbl::Cube;
            dfg_map: fluent::Texture2d, when pbr.uses_lut();
        }
        per_light_inputs(i < pbr.lights) {
            light_color: fluent::Vec3 = Builtin::LightColor(i);
        }
        outputs {
            color: fluent::Vec3;
            direct: fluent::Vec3;
            indirect: fluent::Vec3;
        }
        params {
            ranges: [f32; 4] = [0.0; 4], when pbr.lights > 0;
            max_lod: f32 = 5.0, when pbr.specular;
            coefficients: fluent::Vec4Array = {
                let mut default = vec![glam::Vec3::ZERO; 9];
                default[0] = glam::Vec3::splat(2.0 / std::f32::consts::PI.sqrt());
                crate::sh_eval::coefficients_param(&default)
            }, when pbr.diffuse == DiffuseIbl::Sh9;
        }
        builtins: crate::punctual::builtins(pbr.lights);
    }
}

/// The surface terms every light and the IBL share.
struct SurfaceExprs {
    n: Expr,
    v: Expr,
    nov: Expr,
    roughness: Expr,
    c_diff: Expr,
    f0: Expr,
}

impl Pbr {
    fn surface(&self, b: &mut NodeBuilder<'_>) -> SurfaceExprs {
        let normal = b.input(Self::INPUTS.normal);
        let n = b.safe_normalize("n", normal);
        let view = b.input(Self::INPUTS.view);
        let v = b.safe_normalize("v", view);
        let base = b.input(Self::INPUTS.base_color);
        let base = b.let_("base", base.saturate());
        let metallic = b.input(Self::INPUTS.metallic);
        let metallic = b.let_("metallic", metallic.saturate());
        let roughness = b.input(Self::INPUTS.roughness);
        let roughness = b.let_("roughness", roughness.saturate());
        let nov = b.let_("nov", n.dot(&v).max(&Expr::f32(MIN_NOV)));
        let c_diff = b.let_("c_diff", &base * (1.0 - &metallic));
        let f0 = b.let_("f0", Expr::vec3(0.04, 0.04, 0.04).mix(&base, &metallic));
        SurfaceExprs {
            n,
            v,
            nov,
            roughness,
            c_diff,
            f0,
        }
    }

    /// The sum over the lights of f * light * falloff * N.L.
    fn direct(&self, b: &mut NodeBuilder<'_>, s: &SurfaceExprs) -> Expr {
        if self.lights == 0 {
            return Expr::vec3(0.0, 0.0, 0.0);
        }
        let zero = Expr::f32(0.0);
        let r = b.let_("r_lights", s.roughness.max(&Expr::f32(MIN_ROUGHNESS)));
        let alpha = b.let_("alpha", &r * &r);
        let a2 = b.let_("a2", &alpha * &alpha);
        let one_minus_a2 = b.let_("one_minus_a2", 1.0 - &a2);
        let vis_v = b.let_("vis_v", (&s.nov * &s.nov * &one_minus_a2 + &a2).sqrt());
        let position = b.input(Self::INPUTS.position);
        let ranges = b.param(Self::PARAMS.ranges);
        let mut sum: Option<Expr> = None;
        for i in 0..self.lights {
            let k = usize::from(i);
            let light = b.builtin(Builtin::LightPosition(i));
            let (to, d2) = punctual::to_light(b, i, &light, &position);
            let l = b.let_(
                &format!("l{i}"),
                &to * d2.max(&Expr::f32(1e-30)).inverse_sqrt(),
            );
            // KHR_lights_punctual: inverse square with a smooth window at the range, times
            // a spot light's cone.
            let frame_range = b.builtin(Builtin::LightRange(i));
            let range = punctual::range(b, i, &frame_range, &ranges.swizzle(COMPONENTS[k]));
            let distance = punctual::falloff(b, i, &light, &d2, &range);
            let spot = b.builtin(Builtin::LightSpot(i));
            let cone = punctual::cone(b, i, &spot, &l);
            let falloff = b.let_(&format!("attenuation{i}"), distance * cone);
            let h = b.safe_normalize(&format!("h{i}"), &l + &s.v);
            let nol = b.let_(&format!("nol{i}"), s.n.dot(&l).max(&zero));
            let noh = b.let_(&format!("noh{i}"), s.n.dot(&h).saturate());
            let voh = s.v.dot(&h).saturate();
            let f = b.let_(&format!("dd{i}"), &noh * &noh * (&a2 - 1.0) + 1.0);
            let d = &a2 / (std::f32::consts::PI * &f * &f);
            let vis_l = (&nol * &nol * &one_minus_a2 + &a2).sqrt();
            let vis = 0.5 / (&nol * &vis_v + &s.nov * vis_l).max(&Expr::f32(1e-30));
            let spec = b.let_(&format!("spec{i}"), d * vis);
            let fc = b.let_(&format!("fc{i}"), 1.0 - voh);
            let fc2 = &fc * &fc;
            let fc5 = b.let_(&format!("fc5_{i}"), &fc2 * &fc2 * &fc);
            let fresnel = b.let_(
                &format!("fresnel{i}"),
                &s.f0 + (Expr::vec3(1.0, 1.0, 1.0) - &s.f0) * &fc5,
            );
            let lobe =
                (Expr::vec3(1.0, 1.0, 1.0) - &fresnel) * &s.c_diff * FRAC_1_PI + &fresnel * &spec;
            let color = b.input(Self::INPUTS.light_color[k]);
            let term = lobe * color * (&falloff * &nol);
            sum = Some(match sum {
                Some(acc) => acc + term,
                None => term,
            });
        }
        sum.unwrap_or_else(|| Expr::vec3(0.0, 0.0, 0.0))
    }

    /// occlusion * (diffuse + specular image-based terms).
    fn indirect(&self, b: &mut NodeBuilder<'_>, s: &SurfaceExprs) -> Option<Expr> {
        let diffuse = match self.diffuse {
            DiffuseIbl::None => None,
            DiffuseIbl::Cube => {
                let map = b.texture(Self::INPUTS.irradiance_map);
                let e = b.let_("irradiance", map.sample(&s.n).rgb());
                Some(&s.c_diff * e * FRAC_1_PI)
            }
            DiffuseIbl::Sh9 => {
                let sh = crate::sh_eval::sh_inputs(
                    b,
                    (Self::INPUTS.normal, Self::PARAMS.coefficients),
                    crate::sh_eval::ShAxes::YUp,
                    9,
                );
                let e = crate::sh_eval::sh_snippet(
                    b,
                    crate::sh_eval::IRRADIANCE_ORDER2,
                    &sh.coefficients,
                    &sh.xyz,
                );
                let e = b.let_("irradiance", e.max(&Expr::vec3(0.0, 0.0, 0.0)));
                Some(&s.c_diff * e * FRAC_1_PI)
            }
        };
        let specular = self.specular.then(|| {
            let map = b.texture(Self::INPUTS.specular_map);
            let r = b.let_("reflected", (-&s.v).reflect(&s.n));
            let max_lod = b.param(Self::PARAMS.max_lod);
            let lod = b.let_("lod", &s.roughness * max_lod);
            let pre = b.let_("prefiltered", map.sample_level(&r, &lod).rgb());
            let ab = match self.dfg {
                Dfg::Analytic => {
                    // Karis 2014, "Physically Based Shading on Mobile".
                    let rr = b.let_(
                        "dfg_r",
                        &s.roughness * Expr::vec4(-1.0, -0.0275, -0.572, 0.022)
                            + Expr::vec4(1.0, 0.0425, 1.04, -0.04),
                    );
                    let rx = rr.x();
                    let a004 = (&rx * &rx).min(&(-9.28 * &s.nov).exp2()) * &rx + rr.y();
                    let a004 = b.let_("dfg_a004", a004);
                    Expr::vec2(-1.04, 1.04) * a004 + rr.swizzle("zw")
                }
                Dfg::Lut => {
                    let lut = b.texture(Self::INPUTS.dfg_map);
                    let size = b.let_("dfg_size", lut.dimensions(0).x().to_f32());
                    let x = Expr::construct(Ty::Vec2, &[s.nov.clone(), s.roughness.clone()]);
                    let uv = (x * (&size - 1.0) + 0.5) / &size;
                    lut.sample_level(&uv, &Expr::f32(0.0)).xy()
                }
            };
            // The fit's B dips below 0 near r = 1 (and its A near N.V = 0, r = 0).
            let ab = b.let_("dfg", ab.max(&Expr::vec2(0.0, 0.0)));
            pre * (&s.f0 * ab.x() + ab.y())
        });
        let sum = match (diffuse, specular) {
            (None, None) => return None,
            (Some(d), None) => d,
            (None, Some(s)) => s,
            (Some(d), Some(s)) => d + s,
        };
        let occlusion = b.input(Self::INPUTS.occlusion);
        Some(sum * occlusion.saturate())
    }
}

impl Node for Pbr {
    shadeloom_core::declared_node!(signature);

    fn emit(&self, b: &mut NodeBuilder<'_>) {
        let s = self.surface(b);
        let direct = self.direct(b, &s);
        let direct = b.output(Self::OUTPUTS.direct, direct);
        let indirect = self
            .indirect(b, &s)
            .unwrap_or_else(|| Expr::vec3(0.0, 0.0, 0.0));
        let indirect = b.output(Self::OUTPUTS.indirect, indirect);
        let emissive = b.input(Self::INPUTS.emissive);
        b.output(Self::OUTPUTS.color, direct + indirect + emissive);
    }
    /// Lights the scene does not have leave the sum; without an environment the image-based
    /// terms (and their maps) go.
    fn specialize_in(&self, cx: &SpecializeContext<'_>) -> Option<Specialized> {
        let mut next = *self;
        let mut reasons = Vec::new();
        if let Some(count) = cx.scene.light_count() {
            let lights = u8::try_from(count).unwrap_or(u8::MAX).min(4);
            if lights < self.lights {
                next.lights = lights;
                reasons.push(format!(
                    "the scene has {count} light(s): the sum over {} lights keeps {lights}",
                    self.lights
                ));
            }
        }
        if cx.scene.environment == Environment::Absent
            && (self.specular || self.diffuse != DiffuseIbl::None)
        {
            next.specular = false;
            next.diffuse = DiffuseIbl::None;
            reasons.push("the scene has no environment: the image-based terms go".to_string());
        }
        (next != *self).then(|| Specialized {
            node: Box::new(next),
            kind: DiagnosticKind::Fold,
            reason: reasons.join("; "),
        })
    }
}

pub fn register(r: &mut Registry) {
    r.register_declared::<Pbr>();
}
