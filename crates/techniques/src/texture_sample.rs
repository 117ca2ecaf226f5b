//! `texture-sample`: a 2D texture lookup.
//!
//! The node only samples. Whether the texels are sRGB or linear is a property of the texture
//! binding (core's `texture` node, option `color_space`): sRGB textures are decoded to linear by
//! the sampler, so the outputs are always linear. Addressing (repeat/clamp/mirror) is the
//! binding's too.

use shadeloom_core::fluent::{self, TypedNode};
use shadeloom_core::{Builtin, Node, NodeBuilder, Registry, Value};

pub fn register(r: &mut Registry) {
    r.register_declared::<TextureSample>();
}

shadeloom_core::option_enum! {
    /// How the mip level is chosen.
    #[derive(Default)]
    pub enum Lod {
        /// `textureSample`: implicit derivatives of `uv` (needs uniform control flow).
        #[default]
        Auto = "auto",
        /// `textureSampleLevel` with the `lod` input (0 = full resolution).
        Explicit = "explicit",
        /// `textureSampleGrad` with `dpdx/dpdy(grad_uv)`: the footprint of another coordinate,
        /// typically the unshifted mesh UV when `uv` comes from parallax (whose jumps between
        /// layers would otherwise select blurry mips along steps).
        Grad = "grad",
    }
}

/// Registry name.
pub const KIND: &str = "texture-sample";

shadeloom_core::option_enum! {
    /// One channel of a texel, for nodes that read a scalar map (AO, height).
    #[derive(Default)]
    pub enum Channel {
        #[default]
        R = "r",
        G = "g",
        B = "b",
        A = "a",
    }
}

impl Channel {
    /// 0..=3 for r, g, b, a.
    pub fn index(self) -> u8 {
        match self {
            Channel::R => 0,
            Channel::G => 1,
            Channel::B => 2,
            Channel::A => 3,
        }
    }
    /// The channel of index 0..=3; other indices read red.
    pub fn from_index(index: u8) -> Channel {
        Channel::ALL
            .get(usize::from(index))
            .copied()
            .unwrap_or_default()
    }
}

/// `texture-sample`: `rgba = texture(t, uv)`.
///
/// Inputs: `texture` (texture_2d, required), `uv` (vec2, default uv0); `lod` (f32, default 0)
/// for `Lod::Explicit`; `grad_uv` (vec2, default uv0) for `Lod::Grad`. Outputs: `rgba` (vec4),
/// `rgb` (vec3), `r`, `a` (f32). Cost: 1 texture fetch; `Grad` adds 2 derivative ops.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub struct TextureSample {
    pub lod: Lod,
}

impl TextureSample {
    pub fn new() -> Self {
        Self::default()
    }
    pub fn explicit_lod() -> Self {
        TextureSample { lod: Lod::Explicit }
    }
    pub fn grad() -> Self {
        TextureSample { lod: Lod::Grad }
    }
}

shadeloom_core::node_ports! {
    /// [`TextureSample`]'s typed handle (`m.node(TextureSample::new()).texture(t).rgb`).
    pub struct TextureSampleNode for TextureSample as |ts| {
        kind: KIND;
        description: "Samples a 2D texture; the outputs are linear (an sRGB binding is decoded by the sampler).";
        options {
            /// auto: implicit derivatives; explicit: input `lod`, a mip level; grad: the
            /// derivatives of input `grad_uv` (use after parallax so the mip level follows the
            /// surface).
            lod: Lod = Lod::Auto;
        }
        inputs {
            texture: fluent::Texture2d;
            /// Default uv0.
            uv: fluent::Vec2 = Builtin::UV0;
            /// The mip level (0 = full resolution).
            lod: f32 = Value::F32(0.0), when ts.lod == Lod::Explicit;
            /// Default uv0.
            grad_uv: fluent::Vec2 = Builtin::UV0, when ts.lod == Lod::Grad;
        }
        outputs {
            rgba: fluent::Vec4;
            rgb: fluent::Vec3;
            r: f32;
            a: f32;
        }
    }
}

impl Node for TextureSample {
    shadeloom_core::declared_node!(signature);

    fn emit(&self, b: &mut NodeBuilder<'_>) {
        let t = b.texture(Self::INPUTS.texture);
        let uv = b.input(Self::INPUTS.uv);
        let texel = match self.lod {
            Lod::Auto => t.sample(&uv),
            Lod::Explicit => {
                let lod = b.input(Self::INPUTS.lod);
                t.sample_level(&uv, &lod)
            }
            Lod::Grad => {
                let g = b.input(Self::INPUTS.grad_uv);
                let g = b.bind("grad_uv", g);
                t.sample_grad(&uv, &g.dpdx(), &g.dpdy())
            }
        };
        let rgba = b.output(Self::OUTPUTS.rgba, texel);
        b.output(Self::OUTPUTS.rgb, rgba.rgb());
        b.output(Self::OUTPUTS.r, rgba.x());
        b.output(Self::OUTPUTS.a, rgba.w());
    }
}

/// CPU reference of the lookup itself: bilinear filtering of a texel grid at one mip level,
/// with repeat addressing and texel centers at (i + 0.5) / size, as WebGPU samples a level.
pub mod reference {
    use glam::{Vec2, Vec4};

    /// A level of a 2D texture, row-major, texels already decoded to linear.
    #[derive(Debug, Clone, PartialEq)]
    pub struct Image {
        pub width: usize,
        pub height: usize,
        pub texels: Vec<Vec4>,
    }

    impl Image {
        /// `f(u, v)` at each texel center.
        pub fn from_fn(width: usize, height: usize, f: impl Fn(Vec2) -> Vec4) -> Image {
            let mut texels = Vec::with_capacity(width * height);
            for y in 0..height {
                for x in 0..width {
                    let uv = Vec2::new(
                        (x as f32 + 0.5) / width as f32,
                        (y as f32 + 0.5) / height as f32,
                    );
                    texels.push(f(uv));
                }
            }
            Image {
                width,
                height,
                texels,
            }
        }

        /// Texel (x, y) with repeat addressing; an empty image reads as zero.
        pub fn texel(&self, x: i64, y: i64) -> Vec4 {
            if self.width == 0 || self.height == 0 {
                return Vec4::ZERO;
            }
            let x = x.rem_euclid(self.width as i64) as usize;
            let y = y.rem_euclid(self.height as i64) as usize;
            self.texels[y * self.width + x]
        }

        /// Bilinear sample with repeat addressing. Non-finite uv reads texel (0, 0).
        pub fn sample(&self, uv: Vec2) -> Vec4 {
            if !uv.is_finite() {
                return self.texel(0, 0);
            }
            let p = uv * Vec2::new(self.width as f32, self.height as f32) - Vec2::splat(0.5);
            let base = p.floor();
            let f = p - base;
            // Far-off coordinates: wrap first so the integer conversion stays exact.
            let x0 = (base.x as f64).rem_euclid(self.width.max(1) as f64) as i64;
            let y0 = (base.y as f64).rem_euclid(self.height.max(1) as f64) as i64;
            let a = self.texel(x0, y0).lerp(self.texel(x0 + 1, y0), f.x);
            let b = self.texel(x0, y0 + 1).lerp(self.texel(x0 + 1, y0 + 1), f.x);
            a.lerp(b, f.y)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::reference::Image;
    use super::*;
    use glam::{Vec2, Vec4};
    use shadeloom_core::Options;
    use shadeloom_core::probe::validate_node;
    use std::sync::Arc;

    #[test]
    fn every_variant_validates_standalone() {
        for lod in [Lod::Auto, Lod::Explicit, Lod::Grad] {
            let m = validate_node(Arc::new(TextureSample { lod }))
                .unwrap_or_else(|e| panic!("{lod:?}: {e}"));
            let s = shadeloom_core::inspect::fragment(&m);
            let kinds = (s.implicit_samples, s.level_samples, s.grad_samples);
            let want = match lod {
                Lod::Auto => (1, 0, 0),
                Lod::Explicit => (0, 1, 0),
                Lod::Grad => (0, 0, 1),
            };
            assert_eq!(kinds, want, "{lod:?}");
        }
    }

    #[test]
    fn options_round_trip_and_typos_fail() {
        let r = crate::registry();
        let o = Options::new().with("lod", "explicit");
        assert_eq!(r.create("texture-sample", &o).unwrap().options(), o);
        assert!(
            r.create("texture-sample", &Options::new().with("lod", "bias"))
                .is_err()
        );
        assert!(
            r.create("texture-sample", &Options::new().with("mip", "auto"))
                .is_err()
        );
    }

    #[test]
    fn bilinear_reference_hits_texels_and_wraps() {
        let img = Image::from_fn(4, 2, |uv| Vec4::new(uv.x, uv.y, 0.0, 1.0));
        // Texel centers return the texel exactly.
        assert_eq!(
            img.sample(Vec2::new(0.125, 0.25)),
            Vec4::new(0.125, 0.25, 0.0, 1.0)
        );
        // Halfway between the last and first column (repeat): the average.
        let s = img.sample(Vec2::new(1.0, 0.25));
        assert!((s.x - 0.5 * (0.875 + 0.125)).abs() < 1e-6, "{s}");
        // One period away is the same sample; huge and non-finite coordinates stay finite.
        let a = img.sample(Vec2::new(0.3, 0.7));
        let b = img.sample(Vec2::new(5.3, -2.3));
        assert!((a - b).abs().max_element() < 1e-4, "{a} {b}");
        assert!(img.sample(Vec2::new(1e9, -1e12)).is_finite());
        assert!(img.sample(Vec2::new(f32::NAN, 0.0)).is_finite());
        let empty = Image {
            width: 0,
            height: 0,
            texels: vec![],
        };
        assert_eq!(empty.sample(Vec2::ZERO), Vec4::ZERO);
    }
}
