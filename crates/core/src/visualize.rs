//! The `visualize` node: any value as a colour a person can read, what a probe of a node's
//! port ([`crate::probe::probe_port`]) puts on screen. One [`View`] per kind of value:
//!
//! - [`View::Direction`] (a `vec3` normal or direction): `0.5 + 0.5 n`, the usual normal-map
//!   colours (+X red, +Y green, +Z blue);
//! - [`View::Color`] (`vec3` / `vec4`): the value as is, alpha 1;
//! - [`View::Uv`] (`vec2`): red = `fract(u)`, green = `fract(v)`, blue = a 0.25 checker of 8 x 8
//!   cells per unit square, so tiling and direction show;
//! - [`View::Scalar`] (`f32`): through a viridis-like colour map over the parameter `range`
//!   (`[low, high]`, default `[0, 1]`; values outside are clamped), dark violet at `low`, yellow
//!   at `high`.
//!
//! Each has its CPU twin ([`View::reference`]), which tests compare the GPU image with and tools
//! draw legends from ([`colormap`]). Cost: a few ALU ops; no texture, no loop.

use crate::builder::{Expr, NodeBuilder, Ty};
use crate::declare::port_docs_of;
use crate::node::Node;
use crate::registry::Registry;
use crate::signature::{InputSpec, OptionError, OutputSpec, ParamSpec, Signature};
use crate::types::{ParamType, ValueType};

crate::option_enum! {
    /// How a value is shown (module docs).
    pub enum View {
        /// 0.5 + 0.5 n.
        Direction = "direction",
        /// As is.
        Color = "color",
        /// fract(uv) in red/green with a checker in blue.
        Uv = "uv",
        /// A viridis-like map over parameter `range`.
        Scalar = "scalar",
    }
}

/// The colour map's stops, evenly spaced over `[0, 1]` (viridis at 0, 1/4, 1/2, 3/4, 1).
pub const COLORMAP: [[f32; 3]; 5] = [
    [0.267, 0.005, 0.329],
    [0.229, 0.322, 0.546],
    [0.128, 0.567, 0.551],
    [0.369, 0.789, 0.383],
    [0.993, 0.906, 0.144],
];

/// Checker cells per unit of UV.
pub const CHECKER_CELLS: f32 = 8.0;

/// The colour map at `t` (clamped to `[0, 1]`), piecewise linear between [`COLORMAP`]'s stops.
pub fn colormap(t: f32) -> [f32; 3] {
    // The shader's steps: mix towards each next stop by how far past the previous one `t` is.
    let s = t.clamp(0.0, 1.0) * 4.0;
    let mut c = COLORMAP[0];
    for (k, next) in COLORMAP.iter().enumerate().skip(1) {
        let f = (s - (k - 1) as f32).clamp(0.0, 1.0);
        for (ch, &b) in c.iter_mut().zip(next) {
            *ch += (b - *ch) * f;
        }
    }
    c
}

impl View {
    /// What a picture's linear colour says about the value (the inverse of
    /// [`View::reference`], as far as one 8-bit pixel tells): for people reading a probe.
    pub fn read_back(self, linear: [f32; 3], range: [f32; 2]) -> String {
        let [r, g, b] = linear;
        match self {
            View::Direction => format!(
                "({:.3}, {:.3}, {:.3})",
                2.0 * r - 1.0,
                2.0 * g - 1.0,
                2.0 * b - 1.0
            ),
            View::Color => format!("({r:.3}, {g:.3}, {b:.3})"),
            View::Uv => format!("fract(uv) = ({r:.3}, {g:.3})"),
            View::Scalar => {
                // The nearest point of the colour map.
                let distance = |t: f32| {
                    let c = colormap(t);
                    (c[0] - r).powi(2) + (c[1] - g).powi(2) + (c[2] - b).powi(2)
                };
                let t = (0..=1024)
                    .map(|k| k as f32 / 1024.0)
                    .min_by(|a, b| distance(*a).total_cmp(&distance(*b)))
                    .unwrap_or(0.0);
                format!("{:.3}", range[0] + t * (range[1] - range[0]))
            }
        }
    }

    /// The views a value of type `ty` can be shown with, the default first; empty for types
    /// that have no picture (matrices, textures, booleans).
    pub fn for_type(ty: ValueType) -> &'static [View] {
        match ty {
            ValueType::F32 => &[View::Scalar],
            ValueType::Vec2 => &[View::Uv],
            ValueType::Vec3 => &[View::Color, View::Direction],
            ValueType::Vec4 => &[View::Color],
            _ => &[],
        }
    }

    /// The colour shown for `value` (its components; `range` for scalars), as the shader
    /// computes it.
    pub fn reference(self, value: &[f32], range: [f32; 2]) -> [f32; 4] {
        let at = |i: usize| value.get(i).copied().unwrap_or(0.0);
        match self {
            View::Direction => [0.5 + 0.5 * at(0), 0.5 + 0.5 * at(1), 0.5 + 0.5 * at(2), 1.0],
            View::Color => [at(0), at(1), at(2), 1.0],
            View::Uv => {
                let (u, v) = (at(0), at(1));
                let cells = (u * CHECKER_CELLS).floor() + (v * CHECKER_CELLS).floor();
                let checker = 0.25 * (cells - 2.0 * (cells * 0.5).floor());
                [u - u.floor(), v - v.floor(), checker, 1.0]
            }
            View::Scalar => {
                let [r, g, b] = colormap((at(0) - range[0]) / (range[1] - range[0]));
                [r, g, b, 1.0]
            }
        }
    }
}

/// The `visualize` node: input `value` (its type follows the view), parameter `range` for
/// scalars, output `color` (vec4).
#[derive(Debug, Clone)]
pub struct Visualize {
    pub view: View,
    /// The type of `value` (vec3 or vec4 for [`View::Color`]).
    pub ty: ValueType,
}

impl Visualize {
    /// `view` of a value of type `ty`, if that view can show it.
    pub fn new(view: View, ty: ValueType) -> Result<Self, OptionError> {
        if !View::for_type(ty).contains(&view) {
            return Err(OptionError::invalid(format!(
                "a {} value cannot be shown as `{}`",
                ty.name(),
                view.name()
            )));
        }
        Ok(Visualize { view, ty })
    }

    /// The view's constraint on the type.
    fn check(&self) -> Result<(), OptionError> {
        Visualize::new(self.view, self.ty).map(|_| ())
    }
}

/// The value types a view may show.
const VISUALIZED_TYPES: &[ValueType] = &[
    ValueType::F32,
    ValueType::Vec2,
    ValueType::Vec3,
    ValueType::Vec4,
];

crate::node_kind! {
    Visualize {
        kind: "visualize";
        description: "Shows a value as a colour: what `--probe` puts on screen.";
        check: Visualize::check;
        ports: port_docs_of(&Visualize { view: View::Scalar, ty: ValueType::F32 }.signature());
        options {
            view: View = View::Color;
            ty: ValueType = ValueType::Vec3, key "type", allowed VISUALIZED_TYPES;
        }
    }
}

/// The ports of `visualize`: `value` (its type follows the view), `range`, `color`.
mod port {
    use crate::builder::{Dynamic, InPort, OutPort, ParamPort};
    pub const VALUE: InPort<Dynamic> = InPort::new("value");
    pub const RANGE: ParamPort<[f32; 2]> = ParamPort::new("range");
    pub const COLOR: OutPort<Dynamic> = OutPort::new("color");
}

impl Node for Visualize {
    crate::declared_node!();
    fn signature(&self) -> Signature {
        let mut params = Vec::new();
        if self.view == View::Scalar {
            params.push(ParamSpec::new(
                port::RANGE.name(),
                ParamType::Value(ValueType::Vec2),
                vec![0.0, 1.0],
            ));
        }
        Signature {
            inputs: vec![InputSpec::required(port::VALUE.name(), self.ty)],
            outputs: vec![OutputSpec::new(port::COLOR.name(), ValueType::Vec4)],
            params,
            ..Default::default()
        }
    }
    fn emit(&self, b: &mut NodeBuilder<'_>) {
        let v = b.input(port::VALUE);
        let one = Expr::f32(1.0);
        let color = match self.view {
            View::Direction => {
                let c = 0.5 + 0.5 * &v;
                Expr::construct(Ty::Vec4, &[c, one])
            }
            View::Color if self.ty == ValueType::Vec4 => Expr::construct(Ty::Vec4, &[v.xyz(), one]),
            View::Color => Expr::construct(Ty::Vec4, &[v, one]),
            View::Uv => {
                let cells = (&v * CHECKER_CELLS).floor();
                let sum = b.let_("cells", cells.x() + cells.y());
                let checker = 0.25 * (&sum - 2.0 * (&sum * 0.5).floor());
                Expr::construct(Ty::Vec4, &[v.fract(), checker, one])
            }
            View::Scalar => {
                let range = b.param(port::RANGE);
                let t = ((&v - range.x()) / (range.y() - range.x())).saturate();
                let s = b.let_("s", 4.0 * &t);
                let stop = |k: usize| {
                    let [r, g, bl] = COLORMAP[k];
                    Expr::vec3(r, g, bl)
                };
                let mut c = stop(0);
                for k in 0..4 {
                    c = c.mix(&stop(k + 1), &(&s - k as f32).saturate());
                }
                let c = b.let_("mapped", c);
                Expr::construct(Ty::Vec4, &[c, one])
            }
        };
        b.output(port::COLOR, color);
    }
}

pub fn register(r: &mut Registry) {
    r.register_declared::<Visualize>();
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_colormap_passes_through_its_stops_and_clamps() {
        for (k, stop) in COLORMAP.iter().enumerate() {
            let c = colormap(k as f32 / 4.0);
            for ch in 0..3 {
                assert!((c[ch] - stop[ch]).abs() < 1e-6, "stop {k}: {c:?}");
            }
        }
        assert_eq!(colormap(-3.0), COLORMAP[0]);
        let top = colormap(7.0);
        assert!(
            (0..3).all(|c| (top[c] - COLORMAP[4][c]).abs() < 1e-6),
            "{top:?}"
        );
        let mid = colormap(0.125);
        assert!((mid[1] - 0.5 * (COLORMAP[0][1] + COLORMAP[1][1])).abs() < 1e-6);
    }

    #[test]
    fn views_follow_the_value_type() {
        assert!(Visualize::new(View::Uv, ValueType::Vec3).is_err());
        assert!(Visualize::new(View::Direction, ValueType::Vec3).is_ok());
        assert!(View::for_type(ValueType::Mat3).is_empty());
        // Reading a scalar's colour back recovers the value.
        let [r, g, b, _] = View::Scalar.reference(&[3.0], [2.0, 6.0]);
        assert_eq!(View::Scalar.read_back([r, g, b], [2.0, 6.0]), "3.000");
        // Cells (10, -4): an even sum, no checker; cells (1, 0): odd, the 0.25 checker.
        assert_eq!(
            View::Uv.reference(&[1.25, -0.5], [0.0, 1.0]),
            [0.25, 0.5, 0.0, 1.0]
        );
        assert_eq!(
            View::Uv.reference(&[0.25, 0.125], [0.0, 1.0]),
            [0.25, 0.125, 0.25, 1.0]
        );
    }
}
