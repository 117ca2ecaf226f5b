//! **sh-eval**: spherical-harmonic lighting (Ramamoorthi & Hanrahan 2001).
//!
//! # Formula
//!
//! With the unit normal `(x, y, z)` in the paper's frame and radiance coefficients `L_lm`
//! (RGB), the 9-coefficient irradiance (`order: 2`, the lecture's formula) is
//!
//! ```text
//! E = c1 L22 (x^2 - y^2) + c3 L20 z^2 + c4 L00 - c5 L20
//!   + 2 c1 (L2-2 xy + L21 xz + L2-1 yz) + 2 c2 (L11 x + L1-1 y + L10 z)
//! c1 = 0.429043, c2 = 0.511664, c3 = 0.743125, c4 = 0.886227, c5 = 0.247708
//! ```
//!
//! `order: 1` (4 coefficients) keeps `c4 L00 + 2 c2 (L11 x + L1-1 y + L10 z)`. `order: 3`
//! (16 coefficients) reads order-3 bakes unchanged, but band 3 contributes nothing to
//! irradiance (its cosine-lobe factor A3 is 0), so its irradiance equals order 2's;
//! `quantity: "radiance"` instead reconstructs the radiance `L(w) = sum L_lm Y_lm(w)`, where
//! band 3 matters (a smooth sky seen along R). `clamp: true` applies `max(E, 0)`: three bands
//! ring and go negative behind strong suns (a unit directional light gives `E = -0.040` at
//! 122 degrees and `+0.094` at 90 degrees, where the truth is 0). Windowing the coefficients
//! ([`crate::precompute::sh::Window`]) is the alternative that trades blur for no ringing.
//! The output is `color = scale * E` (Rost's `ScaleFactor`); E of a constant radiance `L` is
//! `pi L`, so divide by pi (scale = 1/pi) for Lambertian radiance per unit albedo.
//!
//! # Conventions (shared with [`crate::precompute::sh`], whose functions are the ground truth)
//! * Real orthonormal basis without the Condon-Shortley phase; coefficient `l*l + l + m`:
//!   `L00, L1-1, L10, L11, L2-2, L2-1, L20, L21, L22`, then `L3-3 .. L33`.
//! * `axes: "y-up"` (default): the world is right-handed Y up and a world normal `(X, Y, Z)`
//!   enters the formula as `(x, y, z) = (X, Z, Y)` (world up = the paper's +z), the mapping of
//!   the precompute projection: use it for coefficients baked by this library.
//! * `axes: "direct"`: the normal's components are used as they are, `(x, y, z) = (X, Y, Z)`.
//!   This is what the lecture (and Rost's shader, with eye-space normals, Y up) does with
//!   published tables such as the Uffizi coefficients: there `L1-1` multiplies the up axis.
//! * Coefficients are a uniform `array<vec4<f32>, N>` (`rgb` in `xyz`, `w` ignored; N = 4, 9
//!   or 16), parameter `coefficients`. See [`coefficients_param`], [`param_from_sh`].
//!
//! # Ports
//! * inputs: `normal` (vec3, default the world normal; for radiance any direction, e.g. the
//!   `direction` output of `env-lookup`).
//! * params: `coefficients` (`array<vec4<f32>, N>`, default: constant radiance 1/pi, E = 1),
//!   `scale` (f32, default 1).
//! * outputs: `color` (vec3).
//!
//! # Cost
//! No texture fetch; order 2: 9 uniform reads and ~40 ALU; order 1: ~15; radiance order 3:
//! ~80.
//!
//! # Hard cases
//! Zero or non-finite normals fall back to world +Y; huge and denormal normals are rescaled
//! before normalizing. Large HDR coefficients (suns near 34000) stay finite in f32.

use shadeloom_core::fluent::{self, TypedNode};

use glam::Vec3;
use shadeloom_core::builder::{InPort, ParamPort};
use shadeloom_core::{
    Builtin, Expr, Helper, Node, NodeBuilder, ParamValue, Registry, SpecializeContext, Specialized,
    Ty,
};

use crate::env_lookup::safe_unit;
use crate::precompute::sh::{C1, C2, C3, C4, C5, ShCoefficients, ShError, sh_count};

/// Registry name.
pub const KIND: &str = "sh-eval";

/// The lecture's Uffizi Gallery coefficients (RGB; order `L00, L1-1, L10, L11, L2-2, L2-1,
/// L20, L21, L22`), meant for [`ShAxes::Direct`].
pub const UFFIZI: [[f32; 3]; 9] = [
    [0.32, 0.31, 0.35],
    [0.37, 0.37, 0.43],
    [0.0, 0.0, 0.0],
    [-0.01, -0.01, -0.01],
    [-0.02, -0.02, -0.03],
    [-0.01, -0.01, -0.01],
    [-0.28, -0.28, -0.32],
    [0.0, 0.0, 0.0],
    [-0.24, -0.24, -0.28],
];

shadeloom_core::option_enum! {
    /// What the coefficients are evaluated as.
    pub enum ShQuantity {
        Irradiance = "irradiance",
        Radiance = "radiance",
    }
}

shadeloom_core::option_enum! {
    /// How the normal's components map to the paper's frame.
    pub enum ShAxes {
        /// World (X, Y, Z) -> paper (X, Z, Y): the precompute convention.
        YUp = "y-up",
        /// The normal's components as they are (the lecture's use of published tables).
        Direct = "direct",
    }
}

/// The sh-eval node (see the module docs).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct ShEval {
    /// Highest band, 1..=3.
    pub order: usize,
    pub quantity: ShQuantity,
    pub axes: ShAxes,
    pub clamp: bool,
}

impl ShEval {
    /// Irradiance of `order` (1..=3), Y-up axes, no clamp.
    pub fn irradiance(order: usize) -> Result<Self, ShError> {
        if !(1..=3).contains(&order) {
            return Err(ShError::UnsupportedOrder(order));
        }
        Ok(ShEval {
            order,
            quantity: ShQuantity::Irradiance,
            axes: ShAxes::YUp,
            clamp: false,
        })
    }
    /// The lecture's form: 9 coefficients, components used directly.
    pub fn lecture() -> Self {
        ShEval {
            order: 2,
            quantity: ShQuantity::Irradiance,
            axes: ShAxes::Direct,
            clamp: false,
        }
    }
    pub fn with_quantity(mut self, quantity: ShQuantity) -> Self {
        self.quantity = quantity;
        self
    }
    pub fn with_axes(mut self, axes: ShAxes) -> Self {
        self.axes = axes;
        self
    }
    pub fn with_clamp(mut self, clamp: bool) -> Self {
        self.clamp = clamp;
        self
    }

    /// Number of coefficients (`(order + 1)^2`).
    pub fn count(&self) -> usize {
        sh_count(self.order)
    }

    /// CPU reference of `color` (f32, the arithmetic of the WGSL). `coeffs` must hold exactly
    /// [`Self::count`] entries.
    pub fn reference(&self, coeffs: &[Vec3], normal: Vec3, scale: f32) -> Result<Vec3, ShError> {
        if coeffs.len() != self.count() {
            return Err(ShError::CoefficientCount {
                order: self.order,
                expected: self.count(),
                got: coeffs.len(),
            });
        }
        let n = to_paper(self.axes, normal);
        let mut c = [Vec3::ZERO; 16];
        c[..coeffs.len()].copy_from_slice(coeffs);
        let e = match (self.quantity, self.order) {
            (ShQuantity::Irradiance, 1) => irradiance4(&c, n),
            (ShQuantity::Irradiance, _) => irradiance9(&c, n),
            (ShQuantity::Radiance, 1) => radiance4(&c, n),
            (ShQuantity::Radiance, 2) => radiance9(&c, n),
            (ShQuantity::Radiance, _) => radiance16(&c, n),
        };
        let e = if self.clamp { e.max(Vec3::ZERO) } else { e };
        Ok(e * scale)
    }
}

/// The unit normal in the paper's frame (degenerate normals fall back to world +Y).
pub fn to_paper(axes: ShAxes, normal: Vec3) -> Vec3 {
    let u = safe_unit(normal, Vec3::Y);
    match axes {
        ShAxes::YUp => Vec3::new(u.x, u.z, u.y),
        ShAxes::Direct => u,
    }
}

/// `c4 L00 + 2 c2 (L11 x + L1-1 y + L10 z)`; `n` in the paper's frame.
pub fn irradiance4(c: &[Vec3; 16], n: Vec3) -> Vec3 {
    C4 * c[0] + 2.0 * C2 * (c[3] * n.x + c[1] * n.y + c[2] * n.z)
}

/// The paper's 9-coefficient irradiance; `n` in the paper's frame.
pub fn irradiance9(c: &[Vec3; 16], n: Vec3) -> Vec3 {
    let (x, y, z) = (n.x, n.y, n.z);
    C1 * c[8] * (x * x - y * y) + C3 * c[6] * (z * z) + C4 * c[0] - C5 * c[6]
        + 2.0 * C1 * (c[4] * (x * y) + c[7] * (x * z) + c[5] * (y * z))
        + 2.0 * C2 * (c[3] * x + c[1] * y + c[2] * z)
}

const K00: f32 = 0.282_094_8;
const K1: f32 = 0.488_602_5;
const K2: f32 = 1.092_548_4;
const K20: f32 = 0.315_391_6;
const K22: f32 = 0.546_274_2;
const K33: f32 = 0.590_043_6;
const K32: f32 = 2.890_611_4;
const K31: f32 = 0.457_045_8;
const K30: f32 = 0.373_176_3;
const K32B: f32 = 1.445_305_7;

/// Radiance of bands 0..=1; `n` in the paper's frame.
pub fn radiance4(c: &[Vec3; 16], n: Vec3) -> Vec3 {
    K00 * c[0] + K1 * (c[1] * n.y + c[2] * n.z + c[3] * n.x)
}

/// Radiance of bands 0..=2.
pub fn radiance9(c: &[Vec3; 16], n: Vec3) -> Vec3 {
    let (x, y, z) = (n.x, n.y, n.z);
    radiance4(c, n)
        + K2 * (c[4] * (x * y) + c[5] * (y * z) + c[7] * (x * z))
        + K20 * c[6] * (3.0 * z * z - 1.0)
        + K22 * c[8] * (x * x - y * y)
}

/// Radiance of bands 0..=3.
pub fn radiance16(c: &[Vec3; 16], n: Vec3) -> Vec3 {
    let (x, y, z) = (n.x, n.y, n.z);
    let z2 = z * z;
    radiance9(c, n)
        + K33 * c[9] * (y * (3.0 * x * x - y * y))
        + K32 * c[10] * (x * y * z)
        + K31 * c[11] * (y * (5.0 * z2 - 1.0))
        + K30 * c[12] * (z * (5.0 * z2 - 3.0))
        + K31 * c[13] * (x * (5.0 * z2 - 1.0))
        + K32B * c[14] * (z * (x * x - y * y))
        + K33 * c[15] * (x * (x * x - 3.0 * y * y))
}

/// RGB coefficients as the `coefficients` parameter value (`w` = 0).
pub fn coefficients_param(coeffs: &[Vec3]) -> ParamValue {
    ParamValue(coeffs.iter().flat_map(|c| [c.x, c.y, c.z, 0.0]).collect())
}

/// A precompute projection as the parameter of an `order` node: truncated, or zero-padded
/// when the projection has fewer bands.
pub fn param_from_sh(sh: &ShCoefficients, order: usize) -> Result<ParamValue, ShError> {
    if !(1..=3).contains(&order) {
        return Err(ShError::UnsupportedOrder(order));
    }
    let c: Vec<Vec3> = (0..sh_count(order))
        .map(|i| {
            sh.coeffs()
                .get(i)
                .map(|c| Vec3::new(c[0] as f32, c[1] as f32, c[2] as f32))
                .unwrap_or(Vec3::ZERO)
        })
        .collect();
    Ok(coefficients_param(&c))
}

/// The irradiance of orders 1 and 2 (order 3 is order 2: band 3 is multiplied by A3 = 0) as
/// one expression reading the coefficient uniform in place (passing the array to a helper
/// would copy it) at the paper-frame unit normal components `{x}`, `{y}`, `{z}`; `{cI}` is
/// coefficient I.
const IRRADIANCE_ORDER1: &str =
    "0.886227 * {c0} + 2.0 * 0.511664 * ({c3} * {x} + {c1} * {y} + {c2} * {z})";
pub(crate) const IRRADIANCE_ORDER2: &str =
    "0.429043 * {c8} * ({x} * {x} - {y} * {y}) + 0.743125 * {c6} * ({z} * {z}) + 0.886227 * {c0}
    - 0.247708 * {c6}
    + 2.0 * 0.429043 * ({c4} * ({x} * {y}) + {c7} * ({x} * {z}) + {c5} * ({y} * {z}))
    + 2.0 * 0.511664 * ({c3} * {x} + {c1} * {y} + {c2} * {z})";

const RADIANCE4: Helper = Helper::new(
    "sl_sh_eval_radiance4",
    "fn sl_sh_eval_radiance4(c0: vec3<f32>, c1: vec3<f32>, c2: vec3<f32>, c3: vec3<f32>, n: vec3<f32>) -> vec3<f32> {
    return 0.2820948 * c0 + 0.4886025 * (c1 * n.y + c2 * n.z + c3 * n.x);
}
",
);

const RADIANCE_BAND2: Helper = Helper::new(
    "sl_sh_eval_radiance_band2",
    "fn sl_sh_eval_radiance_band2(c4: vec3<f32>, c5: vec3<f32>, c6: vec3<f32>, c7: vec3<f32>, c8: vec3<f32>, n: vec3<f32>) -> vec3<f32> {
    let x = n.x;
    let y = n.y;
    let z = n.z;
    return 1.0925484 * (c4 * (x * y) + c5 * (y * z) + c7 * (x * z))
        + 0.3153916 * c6 * (3.0 * z * z - 1.0)
        + 0.5462742 * c8 * (x * x - y * y);
}
",
);

/// Band 3 of the radiance, reading the coefficient uniform in place.
const RADIANCE_BAND3: &str = "0.5900436 * {c9} * ({y} * (3.0 * {x} * {x} - {y} * {y}))
    + 2.8906114 * {c10} * ({x} * {y} * {z})
    + 0.4570458 * {c11} * ({y} * (5.0 * {z} * {z} - 1.0))
    + 0.3731763 * {c12} * ({z} * (5.0 * {z} * {z} - 3.0))
    + 0.4570458 * {c13} * ({x} * (5.0 * {z} * {z} - 1.0))
    + 1.4453057 * {c14} * ({z} * ({x} * {x} - {y} * {y}))
    + 0.5900436 * {c15} * ({x} * ({x} * {x} - 3.0 * {y} * {y}))";

/// What every SH evaluation starts from: the unit normal (+Y when degenerate), its paper-frame
/// components `[x, y, z]` under `axes`, the paper-frame vector, and the first `count`
/// coefficients (rgb) read in place from parameter `coefficients`.
pub(crate) struct ShInputs {
    pub unit: Expr,
    pub paper: Expr,
    pub xyz: [Expr; 3],
    pub coefficients: Vec<Expr>,
}

pub(crate) fn sh_inputs(
    b: &mut NodeBuilder<'_>,
    (normal, coefficients): (InPort<fluent::Vec3>, ParamPort<fluent::Vec4Array>),
    axes: ShAxes,
    count: u32,
) -> ShInputs {
    let normal = b.input(normal);
    let unit = b.robust_normalize("unit", normal, Expr::vec3(0.0, 1.0, 0.0));
    let swizzle = match axes {
        ShAxes::YUp => "xzy",
        ShAxes::Direct => "xyz",
    };
    let paper = b.let_("paper", unit.swizzle(swizzle));
    let xyz = [
        b.let_("x", paper.x()),
        b.let_("y", paper.y()),
        b.let_("z", paper.z()),
    ];
    let c = b.param(coefficients);
    let coefficients = (0..count).map(|i| c.index(i).xyz()).collect();
    ShInputs {
        unit,
        paper,
        xyz,
        coefficients,
    }
}

/// A snippet over the first `count` coefficients and the paper-frame components.
pub(crate) fn sh_snippet(
    b: &mut NodeBuilder<'_>,
    template: &str,
    c: &[Expr],
    xyz: &[Expr; 3],
) -> Expr {
    const NAMES: [&str; 16] = [
        "c0", "c1", "c2", "c3", "c4", "c5", "c6", "c7", "c8", "c9", "c10", "c11", "c12", "c13",
        "c14", "c15",
    ];
    let mut args: Vec<(&str, &Expr)> = NAMES
        .iter()
        .zip(c)
        .filter(|(name, _)| template.contains(&format!("{{{name}}}")))
        .map(|(name, e)| (*name, e))
        .collect();
    args.extend(["x", "y", "z"].into_iter().zip(xyz.iter()));
    b.snippet(template, &args, Ty::Vec3)
}

shadeloom_core::node_ports! {
    /// [`ShEval`]'s typed handle (`m.node(ShEval::lecture()).coefficients(table).color`).
    pub struct ShEvalNode for ShEval as |sh| {
        kind: KIND;
        description: "Spherical-harmonic lighting (Ramamoorthi-Hanrahan c1..c5).";
        options {
            /// 4, 9 or 16 coefficients.
            order: usize = 2, range 1..=3;
            quantity: ShQuantity = ShQuantity::Irradiance;
            /// y-up: world (X,Y,Z) -> paper (X,Z,Y), as baked by precompute; direct: the
            /// lecture's use of published tables.
            axes: ShAxes = ShAxes::YUp;
            /// max(E, 0).
            clamp: bool = false;
        }
        inputs {
            normal: fluent::Vec3 = Builtin::NORMAL;
        }
        outputs {
            color: fluent::Vec3;
        }
        params {
            /// `(order + 1)^2` vec4s (rgb in xyz, w unused; order L00, L1-1, L10, L11, L2-2,
            /// L2-1, L20, L21, L22, ...). Default: constant radiance 1/pi (L00 = sqrt(4 pi)/pi),
            /// whose irradiance is 1.
            coefficients: fluent::Vec4Array = {
                let mut default = vec![Vec3::ZERO; sh.count()];
                default[0] = Vec3::splat(2.0 / std::f32::consts::PI.sqrt());
                coefficients_param(&default)
            };
            scale: f32 = 1.0;
        }
    }
}

impl Node for ShEval {
    shadeloom_core::declared_node!(signature);

    fn emit(&self, b: &mut NodeBuilder<'_>) {
        let ShInputs {
            paper: n,
            xyz,
            coefficients: c,
            ..
        } = sh_inputs(
            b,
            (Self::INPUTS.normal, Self::PARAMS.coefficients),
            self.axes,
            self.count() as u32,
        );
        let value = match (self.quantity, self.order) {
            (ShQuantity::Irradiance, 1) => sh_snippet(b, IRRADIANCE_ORDER1, &c, &xyz),
            (ShQuantity::Irradiance, _) => sh_snippet(b, IRRADIANCE_ORDER2, &c, &xyz),
            (ShQuantity::Radiance, order) => {
                let mut s = b.call(
                    &RADIANCE4,
                    &[
                        c[0].clone(),
                        c[1].clone(),
                        c[2].clone(),
                        c[3].clone(),
                        n.clone(),
                    ],
                );
                if order >= 2 {
                    let mut args = c[4..9].to_vec();
                    args.push(n.clone());
                    s = s + b.call(&RADIANCE_BAND2, &args);
                }
                if order >= 3 {
                    s = s + sh_snippet(b, RADIANCE_BAND3, &c, &xyz);
                }
                s
            }
        };
        let e = b.let_("value", value);
        let clamped = if self.clamp {
            e.max(&Expr::f32(0.0))
        } else {
            e
        };
        let scale = b.param(Self::PARAMS.scale);
        b.output(Self::OUTPUTS.color, clamped * scale);
    }
    fn specialize_in(&self, cx: &SpecializeContext<'_>) -> Option<Specialized> {
        crate::fold::black_without_environment(self, (Self::INPUTS.normal, Self::OUTPUTS.color), cx)
    }
}

pub fn register(r: &mut Registry) {
    r.register_declared::<ShEval>();
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::precompute::sh::{irradiance_from_sh9, project_equirect};
    use glam::DVec3;
    use shadeloom_assets::env::EquirectImage;
    use shadeloom_core::Options;
    use shadeloom_core::declare::DeclaredNode;
    use shadeloom_core::probe::validate_node;
    use std::f64::consts::PI;
    use std::sync::Arc;

    fn variants() -> Vec<ShEval> {
        let mut v = Vec::new();
        for order in 1..=3 {
            for quantity in [ShQuantity::Irradiance, ShQuantity::Radiance] {
                for axes in [ShAxes::YUp, ShAxes::Direct] {
                    for clamp in [false, true] {
                        v.push(ShEval {
                            order,
                            quantity,
                            axes,
                            clamp,
                        });
                    }
                }
            }
        }
        v
    }

    fn fib(n: usize) -> impl Iterator<Item = Vec3> {
        crate::precompute::sampling::fibonacci_sphere(n)
            .into_iter()
            .map(|d| d.as_vec3())
    }

    fn pseudo_random_coeffs(count: usize) -> Vec<Vec3> {
        (0..count)
            .map(|i| {
                let f = |k: usize| ((i * 7 + k * 13) as f32 * 0.731).sin();
                Vec3::new(f(1), f(2), f(3))
            })
            .collect()
    }

    fn to_sh(order: usize, c: &[Vec3]) -> ShCoefficients {
        ShCoefficients::new(
            order,
            c.iter()
                .map(|v| [f64::from(v.x), f64::from(v.y), f64::from(v.z)])
                .collect(),
        )
        .unwrap()
    }

    #[test]
    fn every_variant_validates_and_options_round_trip() {
        for node in variants() {
            assert_eq!(ShEval::from_options(&node.options()).unwrap(), node);
            validate_node(Arc::new(node)).unwrap_or_else(|e| panic!("{node:?}: {e}"));
        }
        assert!(ShEval::from_options(&Options::new().with("order", 4u32)).is_err());
        assert!(ShEval::from_options(&Options::new().with("order", 0u32)).is_err());
        assert!(ShEval::from_options(&Options::new().with("order", 1.5)).is_err());
        assert!(ShEval::from_options(&Options::new().with("axes", "z-up")).is_err());
        assert!(ShEval::from_options(&Options::new().with("clip", true)).is_err());
        assert!(ShEval::irradiance(0).is_err());
    }

    #[test]
    fn paper_constants_equal_the_exact_cosine_convolution() {
        // irradiance9 (c1..c5, f32) against precompute's exact A_l evaluation (f64) and its own
        // c1..c5 function: the same function to f32 rounding.
        let c = pseudo_random_coeffs(9);
        let sh = to_sh(2, &c);
        let node = ShEval::irradiance(2).unwrap();
        let arr: [Vec3; 9] = c.clone().try_into().unwrap();
        for n in fib(500) {
            let got = node.reference(&c, n, 1.0).unwrap();
            let exact = sh.irradiance(n);
            let theirs = irradiance_from_sh9(&arr, n);
            for ch in 0..3 {
                assert!(
                    (f64::from(got[ch]) - exact[ch]).abs() < 2e-5,
                    "{n}: {got} {exact:?}"
                );
                assert!((got[ch] - theirs[ch]).abs() < 2e-6);
            }
        }
    }

    #[test]
    fn orders_one_and_three_and_radiance_match_precompute() {
        for order in 1..=3 {
            let c = pseudo_random_coeffs(sh_count(order));
            let sh = to_sh(order, &c);
            let irr = ShEval::irradiance(order).unwrap();
            let rad = irr.with_quantity(ShQuantity::Radiance);
            for n in fib(300) {
                let e = irr.reference(&c, n, 1.0).unwrap();
                let l = rad.reference(&c, n, 1.0).unwrap();
                let (ee, le) = (sh.irradiance(n), sh.eval_radiance(n));
                for ch in 0..3 {
                    assert!((f64::from(e[ch]) - ee[ch]).abs() < 2e-5, "order {order} E");
                    assert!((f64::from(l[ch]) - le[ch]).abs() < 2e-5, "order {order} L");
                }
            }
        }
        // Band 3 does not reach irradiance: order 3 equals order 2 on the first 9.
        let c16 = pseudo_random_coeffs(16);
        let n = Vec3::new(0.3, -0.5, 0.8);
        let e3 = ShEval::irradiance(3)
            .unwrap()
            .reference(&c16, n, 1.0)
            .unwrap();
        let e2 = ShEval::irradiance(2)
            .unwrap()
            .reference(&c16[..9], n, 1.0)
            .unwrap();
        assert_eq!(e3, e2);
    }

    /// f64 ground truth from first principles: E(n) = integral L(w) max(0, n.w) dw by the
    /// midpoint rule on an equal-area grid (cos theta uniform, phi uniform) of the sphere.
    fn brute_force_irradiance(n: DVec3, radiance: impl Fn(DVec3) -> f64) -> f64 {
        let (rows, cols) = (768, 1536);
        let d_omega = 4.0 * PI / (rows * cols) as f64;
        let mut sum = 0.0;
        for i in 0..rows {
            let y = 1.0 - 2.0 * (i as f64 + 0.5) / rows as f64;
            let r = (1.0 - y * y).sqrt();
            for j in 0..cols {
                let phi = 2.0 * PI * (j as f64 + 0.5) / cols as f64;
                let w = DVec3::new(r * phi.cos(), y, r * phi.sin());
                let c = n.dot(w);
                if c > 0.0 {
                    sum += radiance(w) * c;
                }
            }
        }
        sum * d_omega
    }

    fn project(f: impl Fn(Vec3) -> f32 + Sync) -> Vec<Vec3> {
        let env = EquirectImage::from_fn(512, 256, |d| [f(d); 3]);
        project_equirect(&env, 2).unwrap().sh9().to_vec()
    }

    #[test]
    fn constant_environment_gives_pi() {
        let c = project(|_| 1.0);
        let node = ShEval::irradiance(2).unwrap();
        for n in fib(50) {
            let e = node.reference(&c, n, 1.0).unwrap();
            let truth = brute_force_irradiance(n.as_dvec3(), |_| 1.0);
            assert!((truth - PI).abs() < 1e-4, "{truth}");
            assert!((f64::from(e.x) - PI).abs() < 1e-4 * PI, "{n}: {e}");
        }
    }

    #[test]
    fn single_lobe_error_against_brute_force() {
        // L(w) = max(0, w.d)^4: smooth enough for 3 bands, sharp enough to show truncation.
        let d = Vec3::new(0.3, 0.8, -0.5).normalize();
        let dd = d.as_dvec3();
        let lobe = move |w: DVec3| w.dot(dd).max(0.0).powi(4);
        let c = project(|w| w.dot(d).max(0.0).powi(4));
        let node = ShEval::irradiance(2).unwrap();
        let mut worst = 0.0f64;
        let mut peak = 0.0f64;
        println!("angle  truth    sh9      error");
        for deg in (0..=180).step_by(15) {
            // Normals in the plane of d and +X, at `deg` from d.
            let axis = d.cross(Vec3::X).normalize();
            let n = glam::Quat::from_axis_angle(axis, (deg as f32).to_radians()) * d;
            let truth = brute_force_irradiance(n.as_dvec3(), lobe);
            let e = f64::from(node.reference(&c, n, 1.0).unwrap().x);
            println!("{deg:>5}  {truth:.5}  {e:.5}  {:+.5}", e - truth);
            worst = worst.max((e - truth).abs());
            peak = peak.max(truth);
        }
        // Truth at the lobe axis: integral cos^5 over the hemisphere = 2 pi / 6.
        assert!((peak - PI / 3.0).abs() < 1e-3, "{peak}");
        let rel = worst / peak;
        println!(
            "cos^4 lobe: max |E_sh9 - E| = {worst:.5} = {:.2}% of the peak",
            100.0 * rel
        );
        // Bands >= 4 of this lobe hold ~1% of its irradiance (A_4 = pi/24 is 1/24 of A_0).
        assert!(rel < 0.02, "{rel}");
        assert!(rel > 1e-4, "the truncation error must be visible: {rel}");
    }

    #[test]
    fn directional_sun_rings_and_the_clamp_removes_it() {
        let sun = Vec3::Y;
        let c = ShCoefficients::directional(2, sun, [1.0; 3])
            .unwrap()
            .sh9()
            .to_vec();
        let node = ShEval::irradiance(2).unwrap();
        let clamped = node.with_clamp(true);
        let at = |deg: f32, node: &ShEval| {
            let n = glam::Quat::from_rotation_z(deg.to_radians()) * sun;
            node.reference(&c, n, 1.0).unwrap().x
        };
        // Closed form of the 3-band reconstruction of a unit delta:
        // E(g) = 1/4 + cos(g)/2 + 5/32 (3 cos^2 g - 1).
        let closed = |deg: f32| {
            let x = deg.to_radians().cos();
            0.25 + 0.5 * x + 5.0 / 32.0 * (3.0 * x * x - 1.0)
        };
        let mut min = (f32::INFINITY, 0.0);
        for tenth in 0..=1800 {
            let deg = tenth as f32 / 10.0;
            let e = at(deg, &node);
            assert!((e - closed(deg)).abs() < 1e-5, "{deg}: {e}");
            if e < min.0 {
                min = (e, deg);
            }
            let ec = at(deg, &clamped);
            assert!(ec >= 0.0 && ec == e.max(0.0));
        }
        println!(
            "sun: E(0) = {:.4} (truth 1), E(90) = {:.4} (truth 0), min E = {:.4} at {:.1} deg",
            at(0.0, &node),
            at(90.0, &node),
            min.0,
            min.1
        );
        assert!((at(122.0, &node) + 0.040).abs() < 0.001);
        assert!((min.1 - 122.2).abs() < 0.3, "{min:?}");
        let peak = at(0.0, &node);
        assert!((peak - 1.0625).abs() < 1e-5);
        // +9% of the peak at 90 degrees, where the truth is 0.
        let r90 = at(90.0, &node) / peak;
        assert!((r90 - 0.088).abs() < 0.002, "{r90}");
        assert!((at(90.0, &node) - 0.09375).abs() < 1e-5);
        assert_eq!(at(122.0, &clamped), 0.0);
        assert_eq!(at(0.0, &clamped), peak);
        // Truth: max(0, cos g), a brute-force check of the exact side.
        let truth = |deg: f32| deg.to_radians().cos().max(0.0);
        assert!((at(60.0, &node) - truth(60.0)).abs() < 0.1);
    }

    #[test]
    fn lecture_uffizi_coefficients_light_from_above() {
        let c: Vec<Vec3> = UFFIZI.iter().map(|v| Vec3::from(*v)).collect();
        let node = ShEval::lecture();
        let up = node.reference(&c, Vec3::Y, 1.0).unwrap();
        let down = node.reference(&c, -Vec3::Y, 1.0).unwrap();
        // By hand: c4 .32 + 2 c2 .37 - c1 (-.24) - c5 (-.28) for red at (0, 1, 0).
        let want = C4 * 0.32 + 2.0 * C2 * 0.37 + C1 * 0.24 + C5 * 0.28;
        assert!((up.x - want).abs() < 1e-6, "{up}");
        assert!(up.x > 0.8 && down.x < 0.1, "{up} {down}");
        // Y-up axes would light the same table from +Z instead.
        let yup = node.with_axes(ShAxes::YUp);
        assert!((yup.reference(&c, Vec3::Z, 1.0).unwrap() - up).length() < 1e-6);
    }

    #[test]
    fn adversarial_normals_and_hdr_coefficients_stay_finite() {
        let bad = [
            Vec3::ZERO,
            Vec3::splat(1e-40),
            Vec3::splat(1e30),
            Vec3::new(f32::MAX, 0.0, -f32::MAX),
            Vec3::new(f32::INFINITY, 0.0, 0.0),
            Vec3::new(f32::NAN, 0.0, 0.0),
        ];
        // A sun of 34000 (the bundled HDRIs) projected on 16 coefficients.
        let sun = ShCoefficients::directional(3, Vec3::new(0.2, 0.9, 0.1), [34000.0; 3]).unwrap();
        let c: Vec<Vec3> = sun
            .coeffs()
            .iter()
            .map(|v| Vec3::new(v[0] as f32, v[1] as f32, v[2] as f32))
            .collect();
        for node in variants() {
            let c = &c[..node.count()];
            for n in bad {
                let e = node.reference(c, n, 1.0).unwrap();
                assert!(e.is_finite(), "{node:?} {n}");
                // Degenerate normals act as +Y.
                if !(n.is_finite() && n.abs().max_element() > 0.0) {
                    assert_eq!(e, node.reference(c, Vec3::Y, 1.0).unwrap());
                }
            }
            assert!(node.reference(&c[..1], Vec3::Y, 1.0).is_err());
        }
    }

    #[test]
    fn parameter_layout_is_rgb_in_xyz() {
        let p = coefficients_param(&[Vec3::new(1.0, 2.0, 3.0), Vec3::new(4.0, 5.0, 6.0)]);
        assert_eq!(p.0, vec![1.0, 2.0, 3.0, 0.0, 4.0, 5.0, 6.0, 0.0]);
        let sh = ShCoefficients::directional(1, Vec3::Y, [1.0; 3]).unwrap();
        let p = param_from_sh(&sh, 2).unwrap();
        assert_eq!(p.0.len(), 36);
        assert!(p.0[16..].iter().all(|v| *v == 0.0));
        // Default parameter: E = 1 everywhere.
        let node = ShEval::irradiance(2).unwrap();
        let sig = node.signature();
        let d = &sig.param("coefficients").unwrap().default.0;
        let c: Vec<Vec3> = d.chunks(4).map(|v| Vec3::new(v[0], v[1], v[2])).collect();
        assert!((node.reference(&c, Vec3::X, 1.0).unwrap() - Vec3::ONE).length() < 1e-5);
    }

    #[test]
    fn example_material_compiles_for_every_target() {
        let m = crate::test_support::check_example("sh_uffizi.ron");
        let u = m
            .reflection
            .uniforms
            .iter()
            .find(|u| u.param == "coefficients")
            .unwrap();
        assert_eq!(u.default.0[..3], [0.32, 0.31, 0.35]);
        assert_eq!(u.default.0[32..35], [-0.24, -0.24, -0.28]);
    }
}
