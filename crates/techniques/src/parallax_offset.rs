//! Parallax mapping: `parallax-offset`, the texture coordinate where the view ray meets a
//! height field, in six variants from the lecture's one-tap offset to relief mapping.
//!
//! # Geometry and conventions
//! - Tangent space as in [`crate::perturb_normal`]: +X = +u, +Y = +v, +Z = the surface normal. `view`
//!   is the tangent-space vector from the surface point to the eye (e.g. `to-tangent-space`'s
//!   `view`); it need not be unit length.
//! - Height `h_t` in \[0,1\] is read from one channel of the height map (1 = highest). The
//!   surface height in tangent units (UV units) is `H(uv) = h_t(uv) * scale - bias`; the
//!   polygon is at height 0, so the relief spans `[-bias, scale - bias]`.
//! - The eye ray through the fragment (uv, 0) reaches height `z` at `uv + z * V.xy / V.z`.
//!   The exact answer is the first (highest) `z` on that ray with `H(uv(z)) >= z`.
//! - Grazing views: with `V.z -> 0` the offset `V.xy / V.z` diverges, and interpolated views
//!   at silhouettes even have `V.z < 0`. Every variant uses the unit view vector with
//!   `V.z` clamped to [`MIN_VIEW_Z`] = 0.05 (87.1 degrees from the normal): beyond that the ray
//!   is treated as 87.1 degrees, so offsets stay finite and bounded
//!   (`|offset| <= max(scale - bias, bias) / 0.05`). A zero view vector means straight on.
//!
//! # Variants
//! - `offset-limiting` (lecture; Welsh 2004): `uv' = uv + H(uv) * V.xy`, no division by V.z:
//!   the offset never exceeds the height. 1 fetch, ~10 ALU.
//! - `kaneko` (Kaneko et al. 2001): `uv' = uv + H(uv) * V.xy / V.z`, exact for a flat map,
//!   grows as tan(theta). 1 fetch, ~12 ALU.
//! - `iterative` (`steps` N, Premecz 2006 in offset-limited form): a point p on the ray, from
//!   (uv, 0), moves along V by the height difference: `p += (H(p.xy) - p.z) * V`. N = 1 is
//!   offset limiting; it converges to the intersection at rate about (1 - V.z). N fetches.
//! - `steep` (`layers` N, McGuire & McGuire 2005): from the top of the relief down in N equal
//!   height steps; the first sample under the surface. Up to N + 1 fetches.
//! - `occlusion` (POM, Tatarchuk 2006): as steep, with the layer count
//!   `round(mix(max_layers, min_layers, V.z))`, and the intersection of the ray with the line
//!   through the last two samples. Up to max + 1 fetches.
//! - `relief` (Policarpo et al. 2005): `linear_steps` of the steep search, then
//!   `binary_steps` of bisection between the last two samples. Up to linear + 1 + binary fetches.
//!
//! `scale` is clamped to `>= 0` on upload ([`SCALE_DOMAIN`]; NaN becomes 0): the searches march
//! from the top of the relief `scale - bias` down to `-bias`, and a negative scale has its
//! "top" below its bottom, where every march stops at the first sample (a fixed offset, no
//! intersection). A relief stored inverted wants its channel inverted, not a negative scale.
//!
//! With `scale` and `bias` both scene constants 0 the height field is the polygon itself and
//! every variant returns `uv` unchanged: the node folds to `uv` (no height map, no view, no
//! parameter). A zero scale with a non-zero bias is a flat plane below the polygon, which
//! still shifts the UV, and is kept.
//!
//! The searches loop with a data-dependent exit, where WGSL forbids implicit-derivative
//! sampling; every variant samples with `textureSampleGrad` and the derivatives of the input
//! uv taken before any loop, so the footprint (mip level) is that of the surface, not of the
//! shifted coordinate's jumps.

use crate::texture_sample::Channel;
use shadeloom_core::fluent::{self, TypedNode};
use shadeloom_core::suggest::closest;
use shadeloom_core::{
    Expr, Node, NodeBuilder, OptionError, ParamDomain, Registry, SpecializeContext, Specialized,
    Texture, Ty, select,
};

/// The smallest tangent-space view z every variant uses (cos of 87.1 degrees).
pub const MIN_VIEW_Z: f32 = 0.05;

/// `scale` on upload: at least 0 (see the module docs), NaN becomes 0.
pub const SCALE_DOMAIN: ParamDomain = ParamDomain::Range {
    min: 0.0,
    max: f32::MAX,
};

pub fn register(r: &mut Registry) {
    r.register_declared::<ParallaxOffset>();
}

/// Registry name.
pub const KIND: &str = "parallax-offset";

shadeloom_core::option_enum! {
    /// [`Variant`] as RON names it (its counts are options of their own).
    pub enum VariantKind {
        /// The lecture's `uv + H * V.xy`.
        OffsetLimiting = "offset-limiting",
        Kaneko = "kaneko",
        Iterative = "iterative",
        Steep = "steep",
        Occlusion = "occlusion",
        Relief = "relief",
    }
}

/// The search a [`ParallaxOffset`] does.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Variant {
    OffsetLimiting,
    Kaneko,
    Iterative {
        steps: u32,
    },
    Steep {
        layers: u32,
    },
    Occlusion {
        min_layers: u32,
        max_layers: u32,
    },
    Relief {
        linear_steps: u32,
        binary_steps: u32,
    },
}

impl Variant {
    pub fn kind(self) -> VariantKind {
        match self {
            Variant::OffsetLimiting => VariantKind::OffsetLimiting,
            Variant::Kaneko => VariantKind::Kaneko,
            Variant::Iterative { .. } => VariantKind::Iterative,
            Variant::Steep { .. } => VariantKind::Steep,
            Variant::Occlusion { .. } => VariantKind::Occlusion,
            Variant::Relief { .. } => VariantKind::Relief,
        }
    }
    pub fn name(self) -> &'static str {
        self.kind().name()
    }
}

/// Invalid counts given to the constructors.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum ParallaxError {
    #[error("{what} must be in {min}..={max}, got {got}")]
    OutOfRange {
        what: &'static str,
        got: u32,
        min: u32,
        max: u32,
    },
    #[error("min_layers ({min}) must not exceed max_layers ({max})")]
    LayerOrder { min: u32, max: u32 },
}

const MAX_STEPS: u32 = 64;
const MAX_LAYERS: u32 = 256;
const MAX_BINARY: u32 = 16;

fn check(what: &'static str, got: u32, max: u32) -> Result<u32, ParallaxError> {
    if (1..=max).contains(&got) {
        Ok(got)
    } else {
        Err(ParallaxError::OutOfRange {
            what,
            got,
            min: 1,
            max,
        })
    }
}

/// `parallax-offset` (see the module docs for the formulas and costs).
///
/// Inputs: `map` (texture_2d, required), `uv` (vec2, default uv0), `view` (vec3, required:
/// tangent-space vector towards the eye). Params: `scale` (f32, 0.04), `bias` (f32, 0.02).
/// Output: `uv` (vec2).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct ParallaxOffset {
    pub variant: Variant,
    /// Height channel: 0 = r, 1 = g, 2 = b, 3 = a.
    pub channel: u8,
}

impl ParallaxOffset {
    fn of(variant: Variant) -> Self {
        ParallaxOffset {
            variant,
            channel: 0,
        }
    }
    /// The lecture's `uv + H * V.xy`.
    pub fn offset_limiting() -> Self {
        Self::of(Variant::OffsetLimiting)
    }
    pub fn kaneko() -> Self {
        Self::of(Variant::Kaneko)
    }
    pub fn iterative(steps: u32) -> Result<Self, ParallaxError> {
        Ok(Self::of(Variant::Iterative {
            steps: check("steps", steps, MAX_STEPS)?,
        }))
    }
    pub fn steep(layers: u32) -> Result<Self, ParallaxError> {
        Ok(Self::of(Variant::Steep {
            layers: check("layers", layers, MAX_LAYERS)?,
        }))
    }
    /// Parallax occlusion mapping with `min_layers` head-on up to `max_layers` at grazing.
    pub fn occlusion(min_layers: u32, max_layers: u32) -> Result<Self, ParallaxError> {
        let min = check("min_layers", min_layers, MAX_LAYERS)?;
        let max = check("max_layers", max_layers, MAX_LAYERS)?;
        if min > max {
            return Err(ParallaxError::LayerOrder { min, max });
        }
        Ok(Self::of(Variant::Occlusion {
            min_layers: min,
            max_layers: max,
        }))
    }
    pub fn relief(linear_steps: u32, binary_steps: u32) -> Result<Self, ParallaxError> {
        Ok(Self::of(Variant::Relief {
            linear_steps: check("linear_steps", linear_steps, MAX_LAYERS)?,
            binary_steps: check("binary_steps", binary_steps, MAX_BINARY)?,
        }))
    }
    /// Reads the height from channel `channel` (0..=3 = r, g, b, a; larger values clamp to a).
    pub fn channel(mut self, channel: u8) -> Self {
        self.channel = channel.min(3);
        self
    }

    /// The mask that picks the height channel out of the sampled texel.
    fn mask(&self) -> Expr {
        let mut m = [0.0; 4];
        m[usize::from(self.channel.min(3))] = 1.0;
        Expr::vec4(m[0], m[1], m[2], m[3])
    }
}

// The variants are written inline into the fragment stage (one instance per material is the
// rule, and a helper call costs SPIR-V a function, its parameters and the call: 24 of the brick
// wall's instructions).

/// What every variant reads: the input uv, its derivatives (taken before any loop: uniform
/// control flow, and the footprint of the surface), the view direction and the height field.
struct Surface {
    uv: Expr,
    ddx: Expr,
    ddy: Expr,
    /// Unit view, z clamped to [`MIN_VIEW_Z`] so grazing and back-facing interpolated views
    /// (z <= 0 at silhouettes) give a finite, bounded offset; zero stays zero (no offset).
    v: Expr,
    map: Texture,
    mask: Expr,
    scale: Expr,
    bias: Expr,
}

impl Surface {
    /// `scale * h_t(at) - bias`, h_t the sampled height channel in [0, 1].
    fn height(&self, at: &Expr) -> Expr {
        &self.scale
            * self
                .map
                .sample_grad(at, &self.ddx, &self.ddy)
                .dot(&self.mask)
            - &self.bias
    }
    /// `uv + slope * z`.
    fn at(&self, slope: &Expr, z: &Expr) -> Expr {
        &self.uv + slope * z
    }
}

/// The layered march of `steep`, `occlusion` and `relief`, each written out for its variant
/// (no `binary` / `interpolate` switches whose dead branches every back end would keep).
#[derive(Clone, Copy, PartialEq, Eq)]
enum March {
    /// `layers` equal steps, the first sample below.
    Steep { layers: u32 },
    /// Layers from the view angle (`min_layers`..`max_layers`), then the linear crossing.
    Occlusion { min_layers: u32, max_layers: u32 },
    /// `layers` linear steps, then `binary` (>= 1) bisections.
    Relief { layers: u32, binary: u32 },
}

impl March {
    fn emit(self, b: &mut NodeBuilder<'_>, s: &Surface) -> Expr {
        let layers = match self {
            March::Steep { layers } | March::Relief { layers, .. } => Expr::i32(layers as i32),
            March::Occlusion {
                min_layers,
                max_layers,
            } => {
                let t = s.v.z().min(&Expr::f32(1.0));
                let n = Expr::f32(max_layers as f32).mix(&Expr::f32(min_layers as f32), &t);
                b.let_("layers", (n + 0.5).floor().to_i32())
            }
        };
        let slope = b.let_("slope", s.v.xy() / s.v.z());
        let top = b.let_("top", &s.scale - &s.bias);
        let dz = b.let_("dz", &s.scale / layers.to_f32());
        let z = b.var("z", top.clone());
        let h = b.var("h", s.height(&s.at(&slope, &top)));
        // Steep needs neither the previous sample nor the previous height.
        let prev = (!matches!(self, March::Steep { .. }))
            .then(|| (b.var("z_prev", z.get()), b.var("h_prev", h.get())));
        let i = b.var("i", Expr::i32(0));
        b.loop_(|b| {
            b.break_if(h.get().ge(&z.get()) | i.get().ge(&layers));
            if let Some((z_prev, h_prev)) = &prev {
                b.assign(z_prev, z.get());
                b.assign(h_prev, h.get());
            }
            b.assign(&i, i.get() + Expr::i32(1));
            b.assign(&z, &top - i.get().to_f32() * &dz);
            b.assign(&h, s.height(&s.at(&slope, &z.get())));
        });
        let Some((z_prev, h_prev)) = prev else {
            return s.at(&slope, &z.get());
        };
        let uv = b.var("marched_uv", s.at(&slope, &z.get()));
        let zero = Expr::i32(0);
        match self {
            March::Occlusion { .. } => b.if_(i.get().ne(&zero), |b| {
                b.comment("Where the ray crosses the line through the last sample above and the first below.");
                let above = b.let_("above", z_prev.get() - h_prev.get());
                let below = b.let_("below", (h.get() - z.get()).max(&Expr::f32(0.0)));
                let sum = &above + &below;
                let f = b.let_(
                    "f",
                    select(&Expr::f32(1.0), &(&above / &sum), &sum.gt(&Expr::f32(1e-20))),
                );
                b.assign(&uv, s.at(&slope, &z_prev.get().mix(&z.get(), &f)));
            }),
            March::Relief { binary, .. } => b.if_(i.get().ne(&zero), |b| {
                let lo = b.var("lo", z_prev.get());
                let hi = b.var("hi", z.get());
                b.for_range("k", binary, |b, _| {
                    let mid = b.let_("mid", 0.5 * (lo.get() + hi.get()));
                    let hm = b.let_("hm", s.height(&s.at(&slope, &mid)));
                    b.if_else(
                        hm.ge(&mid),
                        |b| b.assign(&hi, mid.clone()),
                        |b| b.assign(&lo, mid.clone()),
                    );
                });
                b.assign(&uv, s.at(&slope, &(0.5 * (lo.get() + hi.get()))));
            }),
            March::Steep { .. } => {}
        }
        uv.get()
    }
}

impl ParallaxOffset {
    /// The variant's shifted uv.
    fn shifted_uv(&self, b: &mut NodeBuilder<'_>, s: &Surface) -> Expr {
        match self.variant {
            Variant::OffsetLimiting => {
                let h = b.let_("h", s.height(&s.uv));
                &s.uv + h * s.v.xy()
            }
            Variant::Kaneko => {
                let h = b.let_("h", s.height(&s.uv));
                &s.uv + h * (s.v.xy() / s.v.z())
            }
            Variant::Iterative { steps } => {
                let p = b.var(
                    "p",
                    Expr::construct(Ty::Vec3, &[s.uv.clone(), Expr::f32(0.0)]),
                );
                b.for_range("i", steps, |b, _| {
                    let h = b.let_("h", s.height(&p.get().xy()));
                    b.assign(&p, p.get() + (h - p.get().z()) * &s.v);
                });
                p.get().xy()
            }
            Variant::Steep { layers } => March::Steep { layers }.emit(b, s),
            Variant::Occlusion {
                min_layers,
                max_layers,
            } => March::Occlusion {
                min_layers,
                max_layers,
            }
            .emit(b, s),
            Variant::Relief {
                linear_steps,
                binary_steps,
            } => March::Relief {
                layers: linear_steps,
                binary: binary_steps,
            }
            .emit(b, s),
        }
    }
}

shadeloom_core::node_ports! {
    /// [`ParallaxOffset`]'s typed handle (`m.node(ParallaxOffset::kaneko()).map(h).view(v).uv`).
    pub struct ParallaxOffsetNode for ParallaxOffset as |_parallax| {
        kind: KIND;
        description: "Parallax mapping: shifts `uv` by where the tangent-space `view` ray meets the height field H = h_t * `scale` - `bias` (params) read from `map`.";
        options as ParallaxOptions {
            /// offset-limiting is the lecture's; each search takes its own counts.
            variant: VariantKind = VariantKind::OffsetLimiting;
            /// The height channel.
            channel: Channel = Channel::R;
            /// iterative only (default 8).
            steps: Option<u32>, range 1..=MAX_STEPS;
            /// steep only (default 32).
            layers: Option<u32>, range 1..=MAX_LAYERS;
            /// occlusion only (default 8).
            min_layers: Option<u32>, range 1..=MAX_LAYERS;
            /// occlusion only (default 32).
            max_layers: Option<u32>, range 1..=MAX_LAYERS;
            /// relief only (default 16).
            linear_steps: Option<u32>, range 1..=MAX_LAYERS;
            /// relief only (default 6).
            binary_steps: Option<u32>, range 1..=MAX_BINARY;
        }
        inputs {
            map: fluent::Texture2d;
            uv: fluent::Vec2 = shadeloom_core::Builtin::UV0;
            /// The tangent-space vector towards the eye.
            view: fluent::Vec3;
        }
        outputs {
            uv: fluent::Vec2;
        }
        params {
            scale: f32 = 0.04, domain SCALE_DOMAIN;
            bias: f32 = 0.02;
        }
    }
}

impl TryFrom<ParallaxOptions> for ParallaxOffset {
    type Error = OptionError;
    fn try_from(o: ParallaxOptions) -> Result<Self, OptionError> {
        // Each count belongs to one variant: another variant's count is reported as a key
        // this one does not know, as a typo would be.
        let counts = [
            ("steps", o.steps, VariantKind::Iterative),
            ("layers", o.layers, VariantKind::Steep),
            ("min_layers", o.min_layers, VariantKind::Occlusion),
            ("max_layers", o.max_layers, VariantKind::Occlusion),
            ("linear_steps", o.linear_steps, VariantKind::Relief),
            ("binary_steps", o.binary_steps, VariantKind::Relief),
        ];
        if let Some((key, ..)) = counts
            .iter()
            .find(|(_, count, of)| count.is_some() && *of != o.variant)
        {
            let known: Vec<&str> = ["variant", "channel"]
                .into_iter()
                .chain(counts.iter().filter(|c| c.2 == o.variant).map(|c| c.0))
                .collect();
            return Err(OptionError::Unknown {
                key: key.to_string(),
                suggestion: closest(key, known.iter().copied()).map(str::to_string),
                known: known.iter().map(|k| k.to_string()).collect(),
            });
        }
        let node = match o.variant {
            VariantKind::OffsetLimiting => Ok(Self::offset_limiting()),
            VariantKind::Kaneko => Ok(Self::kaneko()),
            VariantKind::Iterative => Self::iterative(o.steps.unwrap_or(8)),
            VariantKind::Steep => Self::steep(o.layers.unwrap_or(32)),
            VariantKind::Occlusion => {
                Self::occlusion(o.min_layers.unwrap_or(8), o.max_layers.unwrap_or(32))
            }
            VariantKind::Relief => {
                Self::relief(o.linear_steps.unwrap_or(16), o.binary_steps.unwrap_or(6))
            }
        };
        node.map(|n| n.channel(o.channel.index()))
            .map_err(OptionError::invalid)
    }
}

impl From<&ParallaxOffset> for ParallaxOptions {
    fn from(node: &ParallaxOffset) -> Self {
        let mut o = ParallaxOptions {
            variant: node.variant.kind(),
            channel: Channel::from_index(node.channel),
            steps: None,
            layers: None,
            min_layers: None,
            max_layers: None,
            linear_steps: None,
            binary_steps: None,
        };
        match node.variant {
            Variant::OffsetLimiting | Variant::Kaneko => {}
            Variant::Iterative { steps } => o.steps = Some(steps),
            Variant::Steep { layers } => o.layers = Some(layers),
            Variant::Occlusion {
                min_layers,
                max_layers,
            } => (o.min_layers, o.max_layers) = (Some(min_layers), Some(max_layers)),
            Variant::Relief {
                linear_steps,
                binary_steps,
            } => (o.linear_steps, o.binary_steps) = (Some(linear_steps), Some(binary_steps)),
        }
        o
    }
}

impl Node for ParallaxOffset {
    shadeloom_core::declared_node!(signature);

    fn emit(&self, b: &mut NodeBuilder<'_>) {
        let uv = b.input(Self::INPUTS.uv);
        let uv = b.let_("uv_in", uv);
        let ddx = b.let_("ddx", uv.dpdx());
        let ddy = b.let_("ddy", uv.dpdy());
        let v = view_dir(b);
        let surface = Surface {
            uv,
            ddx,
            ddy,
            v,
            map: b.texture(Self::INPUTS.map),
            mask: self.mask(),
            scale: b.param(Self::PARAMS.scale),
            bias: b.param(Self::PARAMS.bias),
        };
        let out = self.shifted_uv(b, &surface);
        b.output(Self::OUTPUTS.uv, out);
    }
    fn specialize_in(&self, cx: &SpecializeContext<'_>) -> Option<Specialized> {
        // The value the shader would see: the upload clamps `scale` into its domain.
        let scale = SCALE_DOMAIN.apply(&[cx.constant_f32(Self::PARAMS.scale.name())?])[0];
        if scale != 0.0 {
            return None;
        }
        let bias = cx.constant_f32(Self::PARAMS.bias.name())?;
        if bias == 0.0 {
            let passthrough = crate::fold::Folded::of(self, &[Self::INPUTS.uv.name()], &[], |b| {
                let uv = b.input(Self::INPUTS.uv);
                b.output(Self::OUTPUTS.uv, uv);
            });
            return Specialized::fold(
                passthrough,
                "`scale` and `bias` are the constant 0 (a flat relief): the UV passes through",
            );
        }
        let variant = self.variant;
        let flat = crate::fold::Folded::of(
            self,
            &[Self::INPUTS.uv.name(), Self::INPUTS.view.name()],
            &[],
            move |b| {
                let uv = b.input(Self::INPUTS.uv);
                let v = view_dir(b);
                b.output(Self::OUTPUTS.uv, &uv + flat_shift(variant, &v, bias));
            },
        );
        Specialized::fold(
            flat,
            "`scale` is the constant 0 (a flat relief at depth `bias`): the UV shifts along the \
             view without reading the height map",
        )
    }
}

/// The unit tangent-space view with z clamped to [`MIN_VIEW_Z`] (see [`Surface::v`]).
fn view_dir(b: &mut NodeBuilder<'_>) -> Expr {
    let view = b.input(<ParallaxOffset as TypedNode>::INPUTS.view);
    let vn = b.safe_normalize("vn", view);
    b.let_(
        "v",
        Expr::construct(Ty::Vec3, &[vn.xy(), vn.z().max(&Expr::f32(MIN_VIEW_Z))]),
    )
}

/// What `variant` adds to the UV over the flat surface z = -`bias` (scale 0), in closed form:
/// one step of offset limiting `-bias v.xy`; the marches stop at their first layer, which is
/// the plane, `-bias v.xy / v.z` (Kaneko's exact answer); the iteration converges
/// geometrically, `z_n + bias = (z_(n-1) + bias)(1 - v.z)`, so after n steps
/// `-bias (1 - (1 - v.z)^n) v.xy / v.z`.
fn flat_shift(variant: Variant, v: &Expr, bias: f32) -> Expr {
    let depth = Expr::f32(-bias);
    match variant {
        Variant::OffsetLimiting => depth * v.xy(),
        Variant::Kaneko
        | Variant::Steep { .. }
        | Variant::Occlusion { .. }
        | Variant::Relief { .. } => depth * (v.xy() / v.z()),
        Variant::Iterative { steps } => {
            let left = (Expr::f32(1.0) - v.z()).pow(&Expr::f32(steps as f32));
            depth * (Expr::f32(1.0) - left) * (v.xy() / v.z())
        }
    }
}

/// CPU references (f32, the same steps as the WGSL) and the f64 ground truth.
pub mod reference {
    use super::{MIN_VIEW_Z, ParallaxOffset, SCALE_DOMAIN, Variant};
    use glam::{DVec2, DVec3, Vec2, Vec3};

    /// The WGSL's view direction: core's safe normalization (zero stays zero: no offset),
    /// z clamped to [`MIN_VIEW_Z`].
    pub fn view_dir(view: Vec3) -> Vec3 {
        let v = view * (1.0 / view.dot(view).max(1e-30).sqrt());
        Vec3::new(v.x, v.y, v.z.max(MIN_VIEW_Z))
    }

    /// POM's layer count for `view`.
    pub fn occlusion_layers(view: Vec3, min_layers: u32, max_layers: u32) -> u32 {
        let v = view_dir(view);
        let t = v.z.min(1.0);
        let n = max_layers as f32 + (min_layers as f32 - max_layers as f32) * t;
        (n + 0.5).floor() as u32
    }

    /// The shifted uv of `node` at `uv` for tangent-space `view`; `height(uv)` is the sampled
    /// height channel h_t in \[0,1\] (the GPU samples it with `textureSampleGrad`); `scale`
    /// brought into [`SCALE_DOMAIN`] as the upload does.
    pub fn parallax_uv(
        node: &ParallaxOffset,
        uv: Vec2,
        view: Vec3,
        scale: f32,
        bias: f32,
        height: &dyn Fn(Vec2) -> f32,
    ) -> Vec2 {
        let scale = SCALE_DOMAIN.apply(&[scale])[0];
        let v = view_dir(view);
        let surface = |p: Vec2| scale * height(p) - bias;
        match node.variant {
            Variant::OffsetLimiting => uv + surface(uv) * v.truncate(),
            Variant::Kaneko => uv + surface(uv) * (v.truncate() / v.z),
            Variant::Iterative { steps } => {
                let mut p = uv.extend(0.0);
                for _ in 0..steps {
                    let h = surface(p.truncate());
                    p += (h - p.z) * v;
                }
                p.truncate()
            }
            Variant::Steep { layers } => march(uv, v, scale, bias, layers, 0, false, &surface),
            Variant::Occlusion {
                min_layers,
                max_layers,
            } => {
                let n = occlusion_layers(view, min_layers, max_layers);
                march(uv, v, scale, bias, n, 0, true, &surface)
            }
            Variant::Relief {
                linear_steps,
                binary_steps,
            } => march(
                uv,
                v,
                scale,
                bias,
                linear_steps,
                binary_steps,
                false,
                &surface,
            ),
        }
    }

    #[allow(clippy::too_many_arguments)]
    fn march(
        uv: Vec2,
        v: Vec3,
        scale: f32,
        bias: f32,
        layers: u32,
        binary: u32,
        interpolate: bool,
        surface: &dyn Fn(Vec2) -> f32,
    ) -> Vec2 {
        let slope = v.truncate() / v.z;
        let top = scale - bias;
        let dz = scale / layers as f32;
        let mut z = top;
        let mut h = surface(uv + slope * z);
        let (mut z_prev, mut h_prev) = (z, h);
        let mut i = 0u32;
        while !(h >= z || i >= layers) {
            z_prev = z;
            h_prev = h;
            i += 1;
            z = top - i as f32 * dz;
            h = surface(uv + slope * z);
        }
        if i == 0 {
            return uv + slope * z;
        }
        if interpolate {
            let above = z_prev - h_prev;
            let below = (h - z).max(0.0);
            let f = if above + below > 1e-20 {
                above / (above + below)
            } else {
                1.0
            };
            return uv + slope * (z_prev + (z - z_prev) * f);
        }
        let (mut lo, mut hi) = (z_prev, z);
        for _ in 0..binary {
            let mid = 0.5 * (lo + hi);
            if surface(uv + slope * mid) >= mid {
                hi = mid;
            } else {
                lo = mid;
            }
        }
        uv + slope * if binary > 0 { 0.5 * (lo + hi) } else { z }
    }

    /// The exact first intersection of the eye ray through (uv, 0) along -`view` with the
    /// surface z = scale * h(uv) - bias (f64; a 4000-step march over the relief's height
    /// range, then 60 bisections). `None` when the view does not look at the surface
    /// (`view.z <= 0`).
    pub fn ground_truth(
        uv: DVec2,
        view: DVec3,
        scale: f64,
        bias: f64,
        height: &dyn Fn(DVec2) -> f64,
    ) -> Option<DVec2> {
        let v = view.try_normalize()?;
        if v.z <= 0.0 {
            return None;
        }
        let slope = v.truncate() / v.z;
        let at = |z: f64| uv + slope * z;
        let below = |z: f64| scale * height(at(z)) - bias >= z;
        let (top, bottom) = (scale - bias, -bias);
        if below(top) || scale <= 0.0 {
            return Some(at(if scale <= 0.0 { bottom } else { top }));
        }
        const STEPS: usize = 4000;
        let mut prev = top;
        for k in 1..=STEPS {
            let z = top + (bottom - top) * k as f64 / STEPS as f64;
            if below(z) {
                let (mut lo, mut hi) = (prev, z);
                for _ in 0..60 {
                    let mid = 0.5 * (lo + hi);
                    if below(mid) {
                        hi = mid;
                    } else {
                        lo = mid;
                    }
                }
                return Some(at(0.5 * (lo + hi)));
            }
            prev = z;
        }
        Some(at(bottom))
    }
}

#[cfg(test)]
mod tests {
    use super::reference::*;
    use super::*;
    use glam::{DVec2, Vec2, Vec3};
    use shadeloom_core::Options;
    use shadeloom_core::probe::validate_node;
    use std::sync::Arc;

    // The height field, rays and variant list are the report's (one home: the sweep).
    use crate::sweeps::parallax::{
        ANGLES, BIAS, SCALE, all_rays, errors, height32 as h32, view_at,
    };

    fn configs() -> Vec<(String, ParallaxOffset)> {
        crate::sweeps::parallax::variants().expect("variants")
    }

    /// Tolerances on the mean and max UV error per angle, from the measured table (about
    /// 1.3x the measurement, so a regression fails and float noise does not).
    fn tolerance(name: &str) -> [(f64, f64); 6] {
        match name {
            "offset-limiting" => [
                (1e-05, 1e-05),
                (0.00081, 0.0025),
                (0.009, 0.025),
                (0.029, 0.081),
                (0.099, 0.32),
                (0.73, 1.5),
            ],
            "kaneko" => [
                (1e-05, 1e-05),
                (0.00033, 0.0011),
                (0.0029, 0.0099),
                (0.013, 0.054),
                (0.096, 0.53),
                (0.73, 1.8),
            ],
            "iterative 4" => [
                (1e-05, 1e-05),
                (1e-05, 2.3e-05),
                (0.0013, 0.0057),
                (0.012, 0.056),
                (0.077, 0.38),
                (0.72, 1.6),
            ],
            "iterative 8" => [
                (1e-05, 1e-05),
                (1e-05, 1e-05),
                (0.00013, 0.0011),
                (0.0043, 0.035),
                (0.06, 0.45),
                (0.72, 1.6),
            ],
            "iterative 16" => [
                (1e-05, 1e-05),
                (1e-05, 1e-05),
                (1e-05, 3.9e-05),
                (0.0008, 0.013),
                (0.046, 0.5),
                (0.72, 1.7),
            ],
            "steep 8" => [
                (1e-05, 1e-05),
                (0.0019, 0.0038),
                (0.0057, 0.012),
                (0.013, 0.025),
                (0.043, 0.44),
                (0.68, 1.9),
            ],
            "steep 32" => [
                (1e-05, 1e-05),
                (0.00047, 0.00094),
                (0.0015, 0.0029),
                (0.0031, 0.0061),
                (0.0092, 0.019),
                (0.61, 1.8),
            ],
            "steep 128" => [
                (1e-05, 1e-05),
                (0.00012, 0.00024),
                (0.00036, 0.0007),
                (0.00076, 0.0016),
                (0.0024, 0.0047),
                (0.6, 1.8),
            ],
            "occlusion 4-16" => [
                (1e-05, 1e-05),
                (1e-05, 1e-05),
                (1.3e-05, 4.9e-05),
                (7.9e-05, 0.00043),
                (0.00099, 0.022),
                (0.6, 1.8),
            ],
            "occlusion 8-32" => [
                (1e-05, 1e-05),
                (1e-05, 1e-05),
                (1e-05, 1e-05),
                (2e-05, 7.8e-05),
                (0.00026, 0.0063),
                (0.6, 1.8),
            ],
            "occlusion 16-64" => [
                (1e-05, 1e-05),
                (1e-05, 1e-05),
                (1e-05, 1e-05),
                (1e-05, 2.3e-05),
                (5.3e-05, 0.00067),
                (0.6, 1.8),
            ],
            "relief 8+4" => [
                (1e-05, 1e-05),
                (6.5e-05, 0.00012),
                (0.00018, 0.00035),
                (0.00036, 0.00076),
                (0.006, 0.39),
                (0.61, 1.8),
            ],
            "relief 16+6" => [
                (1e-05, 1e-05),
                (1e-05, 1.5e-05),
                (2.2e-05, 4.4e-05),
                (5.4e-05, 9.5e-05),
                (0.00099, 0.22),
                (0.6, 1.8),
            ],
            "relief 32+8" => [
                (1e-05, 1e-05),
                (1e-05, 1e-05),
                (1e-05, 1e-05),
                (1e-05, 1.2e-05),
                (1.9e-05, 3.7e-05),
                (0.6, 1.8),
            ],
            // A configuration without measured tolerances fails until it is measured.
            _ => [(0.0, 0.0); 6],
        }
    }

    #[test]
    fn uv_error_against_the_exact_intersection() {
        let all_rays = all_rays();
        assert!(
            all_rays.iter().all(|r| r.len() == 512),
            "every ray looks at the surface"
        );
        let max_offset = |theta: f64| (SCALE as f64) * theta.to_radians().tan();
        println!(
            "parallax UV error vs exact ray/height-field intersection; scale {SCALE}, bias {BIAS}, h = 0.5 + 0.25 sin(4 pi u + 0.3) + 0.25 sin(6 pi v); 512 rays per angle; mean / max in UV units"
        );
        print!("{:<18}", "variant");
        for a in ANGLES {
            print!(" | {:>17}", format!("{a} deg"));
        }
        println!();
        print!("{:<18}", "(scale*tan)");
        for a in ANGLES {
            print!(" | {:>17}", format!("{:.4}", max_offset(a)));
        }
        println!();
        let mut failures = Vec::new();
        for (name, node) in configs() {
            let e = errors(&node, &all_rays);
            print!("{name:<18}");
            for (mean, max) in &e {
                print!(" | {mean:>8.2e} {max:>8.2e}");
            }
            println!();
            for (k, ((mean, max), (tm, tx))) in e.iter().zip(tolerance(&name)).enumerate() {
                if *mean > tm || *max > tx {
                    failures.push(format!(
                        "{name} at {} deg: mean {mean:.5} (tol {tm}), max {max:.5} (tol {tx})",
                        ANGLES[k]
                    ));
                }
            }
        }
        assert!(failures.is_empty(), "{}", failures.join("\n"));
    }

    fn all_configs() -> Vec<ParallaxOffset> {
        configs().into_iter().map(|(_, n)| n).collect()
    }

    #[test]
    fn grazing_and_back_facing_views_stay_finite_and_bounded() {
        let views = [
            Vec3::new(1.0, 0.0, 1e-7),
            Vec3::new(1.0, 0.0, 0.0),
            Vec3::new(0.6, 0.8, -1e-7),
            Vec3::new(0.9, 0.0, -0.3),
            Vec3::new(0.0, 0.0, -1.0),
            Vec3::ZERO,
            Vec3::new(1e-30, 0.0, 1e-30),
            Vec3::new(3e18, 4e18, 1e17),
        ];
        // |offset| <= max(scale - bias, bias) / MIN_VIEW_Z for the marches; less otherwise.
        let bound = (SCALE - BIAS).max(BIAS) / MIN_VIEW_Z + 1e-5;
        for node in all_configs() {
            for v in views {
                for uv in [Vec2::new(0.3, 0.7), Vec2::new(-5.0, 12.5)] {
                    let got = parallax_uv(&node, uv, v, SCALE, BIAS, &h32);
                    assert!(got.is_finite(), "{node:?} {v}: {got}");
                    assert!((got - uv).length() <= bound, "{node:?} {v}: {got}");
                }
            }
        }
    }

    #[test]
    fn scale_zero_leaves_uv_unchanged() {
        for node in all_configs() {
            for theta in ANGLES {
                let v = view_at(theta, 0.7).as_vec3();
                let uv = Vec2::new(0.123, 0.456);
                assert_eq!(
                    parallax_uv(&node, uv, v, 0.0, 0.0, &h32),
                    uv,
                    "{node:?} {theta}"
                );
            }
        }
    }

    /// A negative scale turns the marches into a fixed offset (their first sample is already
    /// under the inverted relief) while the one-tap variants follow the inverted relief: the
    /// variants would disagree about the same material. Clamped to 0, all agree (no relief).
    #[test]
    fn negative_or_nan_scale_is_uploaded_as_zero_and_every_variant_agrees() {
        let uv = Vec2::new(0.3, 0.7);
        let v = view_at(60.0, 0.7).as_vec3();
        for node in all_configs() {
            for bad in [-0.04, f32::NAN] {
                assert_eq!(
                    parallax_uv(&node, uv, v, bad, BIAS, &h32),
                    parallax_uv(&node, uv, v, 0.0, BIAS, &h32),
                    "{node:?} {bad}"
                );
            }
        }
        let m = crate::test_support::check_example("brick_wall.ron");
        let up = |v: f32| crate::test_support::uploaded_f32(&m, "scale", v);
        assert_eq!([up(-0.04), up(f32::NAN), up(0.04)], [0.0, 0.0, 0.04]);
    }

    #[test]
    fn flat_height_maps_all_zero_and_all_one() {
        for flat in [0.0f32, 1.0] {
            let h = |_: Vec2| flat;
            let h64 = |_: DVec2| f64::from(flat);
            for theta in [0.0, 30.0, 60.0, 75.0, 85.0] {
                let v = view_at(theta, 2.0);
                let uv = DVec2::new(0.4, 0.6);
                let truth = ground_truth(uv, v, SCALE as f64, BIAS as f64, &h64).unwrap();
                // The plane's height gives the closed form uv + H V.xy / V.z.
                let plane = f64::from(SCALE * flat - BIAS);
                assert!((truth - (uv + plane * v.truncate() / v.z)).length() < 1e-9);
                for node in all_configs() {
                    let got =
                        parallax_uv(&node, uv.as_vec2(), v.as_vec3(), SCALE, BIAS, &h).as_dvec2();
                    let e = (got - truth).length();
                    let tol = match node.variant {
                        // Offset limiting is exact only head-on: it drops 1/V.z by design.
                        Variant::OffsetLimiting => {
                            let want = uv + plane * v.truncate();
                            assert!((got - want).length() < 1e-6, "{node:?}");
                            continue;
                        }
                        // Converges as (1 - V.z)^N from the offset-limited first step.
                        Variant::Iterative { steps } => {
                            (1.0 - v.z).powi(steps as i32) * (truth - uv).length() + 1e-6
                        }
                        // Relief returns the middle of its last bisection interval.
                        Variant::Relief {
                            linear_steps,
                            binary_steps,
                        } => {
                            let dz = SCALE as f64 / linear_steps as f64;
                            dz / 2f64.powi(binary_steps as i32 + 1) * (v.truncate() / v.z).length()
                                + 1e-6
                        }
                        _ => 1e-5,
                    };
                    assert!(e <= tol, "{node:?} flat {flat} at {theta}: {e} > {tol}");
                }
            }
        }
    }

    #[test]
    fn occlusion_layer_count_follows_the_view_angle() {
        assert_eq!(occlusion_layers(Vec3::Z, 8, 32), 8);
        assert_eq!(occlusion_layers(Vec3::X, 8, 32), 31); // V.z clamped to 0.05
        assert_eq!(occlusion_layers(Vec3::new(0.0, 0.866, 0.5), 8, 32), 20);
        assert_eq!(occlusion_layers(Vec3::new(0.0, 1.0, -3.0), 8, 32), 31);
    }

    #[test]
    fn every_variant_validates_standalone_and_samples_with_gradients() {
        for node in all_configs()
            .into_iter()
            .chain([ParallaxOffset::steep(1).unwrap().channel(3)])
        {
            let m = validate_node(Arc::new(node)).unwrap_or_else(|e| panic!("{node:?}: {e}"));
            let s = shadeloom_core::inspect::fragment(&m);
            assert!(s.grad_samples > 0, "{node:?}");
            assert_eq!(s.implicit_samples + s.level_samples, 0, "{node:?}");
        }
    }

    #[test]
    fn constructors_and_options_reject_bad_counts() {
        assert!(ParallaxOffset::occlusion(32, 8).is_err());
        assert!(ParallaxOffset::occlusion(0, 8).is_err());
        assert!(ParallaxOffset::steep(0).is_err());
        assert!(ParallaxOffset::steep(257).is_err());
        assert!(ParallaxOffset::iterative(65).is_err());
        assert!(ParallaxOffset::relief(16, 17).is_err());
        let r = crate::registry();
        let o = Options::new()
            .with("variant", "occlusion")
            .with("min_layers", 8u32)
            .with("max_layers", 32u32)
            .with("channel", "a");
        let n = r.create("parallax-offset", &o).unwrap();
        assert_eq!(n.options(), o);
        // A count that belongs to another variant is a typo, not silently ignored.
        let bad = Options::new().with("variant", "steep").with("steps", 8u32);
        assert!(r.create("parallax-offset", &bad).is_err());
        let bad = Options::new()
            .with("variant", "occlusion")
            .with("min_layers", 40u32);
        assert!(r.create("parallax-offset", &bad).is_err());
        assert!(
            r.create("parallax-offset", &Options::new().with("variant", "pom"))
                .is_err()
        );
    }
}
