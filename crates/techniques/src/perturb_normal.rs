//! `perturb-normal`: normal (bump) mapping in the fragment stage; its vertex-stage partner is
//! [`to-tangent-space`](crate::to_tangent_space).
//!
//! # Conventions
//! - Tangent space: +X = tangent T (direction of increasing u), +Y = bitangent B, +Z = the
//!   surface normal N. With glTF's top-left UV origin B points towards *decreasing* v, the
//!   image's up, so green-up maps read as drawn. World space is right-handed, Y-up.
//! - The vertex frame is glTF's: `B = w * (N x T)` with `w = ±1` from `TANGENT.w` (negative
//!   for mirrored UVs). The matrix with rows T, B, N takes world vectors into tangent space;
//!   its transpose (columns T, B, N) brings a tangent-space normal out. As in MikkTSpace the
//!   interpolated T and N are used as they come (no per-pixel Gram-Schmidt), so a map baked
//!   against MikkTSpace tangents reproduces the baker's normals.
//! - Normal-map texels `c` in \[0,1\]^3 decode to `n = 2c - 1`, then normalize. The default
//!   encoding is OpenGL-style (green = B = the image's up); `directx` maps flip green (`n.y = -n.y`);
//!   `two-channel` maps (BC5 / RG) reconstruct `z = sqrt(max(0, 1 - x^2 - y^2))`.
//! - A texel that decodes to (almost) the zero vector (|n| < 0.01: mid-gray, 0.5 exactly or
//!   128/255 in 8 bit) carries no direction; it decodes to the unperturbed normal (0,0,1)
//!   instead of normalizing to NaN. Any valid texel has |n| close to 1, so the threshold never
//!   touches real data. The flat 8-bit texel (128,128,255) is *not* exactly (0,0,1): it tilts by
//!   0.32 degrees, the 8-bit quantization limit.
//! - Without a tangent attribute the frame is rebuilt per pixel from screen-space derivatives of
//!   position and UV (Schüler 2013, "Normal mapping without precomputed tangents"); it handles
//!   mirrored UVs by construction. [`PerturbNormal`] switches to it on its own when the scene
//!   has no tangents.
//!
//! The lecture's way is to move L and V into tangent space per vertex ([`ToTangentSpace`](crate::to_tangent_space::ToTangentSpace)) and
//! light with the decoded tangent-space normal (`space: "tangent"`); the alternative brings the
//! normal out to world space per fragment (`space: "world"`, the default).

use shadeloom_core::fluent::{self, TypedNode};
use shadeloom_core::{
    Attribute, Builtin, Expr, Helper, Node, NodeBuilder, Registry, SpecializeContext, Specialized,
    Ty, select,
};

pub fn register(r: &mut Registry) {
    r.register_declared::<PerturbNormal>();
}

/// Registry name.
pub const KIND: &str = "perturb-normal";

shadeloom_core::option_enum! {
    /// How a normal-map texel encodes the tangent-space normal.
    pub enum Encoding {
        /// `n = 2c - 1` on three channels, green = +v (OpenGL / glTF / Blender).
        Rgb = "rgb",
        /// Only x and y stored (BC5, RG8); `z = sqrt(max(0, 1 - x^2 - y^2))`.
        TwoChannel = "two-channel",
        /// Three channels with green = -v (DirectX, Unreal, 3ds Max).
        DirectX = "directx",
        /// Two channels with green = -v.
        TwoChannelDirectX = "two-channel-directx",
    }
}

impl Encoding {
    fn two_channel(self) -> bool {
        matches!(self, Encoding::TwoChannel | Encoding::TwoChannelDirectX)
    }
    fn flip_green(self) -> bool {
        matches!(self, Encoding::DirectX | Encoding::TwoChannelDirectX)
    }
}

shadeloom_core::option_enum! {
    /// Where the tangent frame comes from.
    pub enum Frame {
        /// The interpolated tangent attribute (xyz, handedness in w).
        Vertex = "vertex",
        /// Per pixel from `dpdx`/`dpdy` of world position and UV (Schüler 2013).
        Cotangent = "cotangent",
    }
}

shadeloom_core::option_enum! {
    /// The space of the `normal` output.
    pub enum Space {
        /// Brought out to world space per fragment.
        World = "world",
        /// Left in tangent space; light with vectors from [`ToTangentSpace`](crate::to_tangent_space::ToTangentSpace).
        Tangent = "tangent",
    }
}

/// `perturb-normal`: the normal of a normal map.
///
/// `n_ts = decode(texture(map, uv))` (see the module docs), tilt scaled by `strength`:
/// `n_ts = normalize(n.x * strength, n.y * strength, n.z)`. Then
/// - `space: world, frame: vertex`: `normal = normalize(T n_ts.x + B n_ts.y + N n_ts.z)`,
///   `B = sign(w) (N x T)`;
/// - `space: world, frame: cotangent`: the same with Schüler's T, B:
///   `T = (dp2 x N) duv1.x + (N x dp1) duv2.x`, `B = (dp2 x N) duv1.y + (N x dp1) duv2.y`,
///   both divided by `sqrt(max(|T|^2, |B|^2))` (dp1, dp2 = dpdx, dpdy of position; duv1,
///   duv2 of `frame_uv`);
/// - `space: tangent`: `normal = n_ts`.
///
/// A degenerate frame (zero tangent, UV constant across the pixel) or a result of zero length
/// returns the geometric normal N; nothing here produces NaN from finite inputs.
///
/// Inputs: `map` (texture_2d, required), `uv` (vec2, default uv0); world/vertex: `normal`
/// (default @normal), `tangent` (vec4, default @tangent); world/cotangent: `normal`,
/// `position` (default @position), `frame_uv` (vec2, default uv0: the UV whose derivatives
/// define the frame, the mesh UV even when `uv` is parallax-shifted).
/// Param: `strength` (f32, 1). Outputs: `normal` (vec3, unit), `tangent_normal` (vec3, unit,
/// the decoded tangent-space normal).
///
/// Cost: 1 texture fetch (implicit derivatives); ~15 ALU to decode and normalize, +~12 for the
/// vertex frame, +~45 and 4 derivative ops for the cotangent frame.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct PerturbNormal {
    pub encoding: Encoding,
    pub frame: Frame,
    pub space: Space,
}

impl Default for PerturbNormal {
    fn default() -> Self {
        PerturbNormal {
            encoding: Encoding::Rgb,
            frame: Frame::Vertex,
            space: Space::World,
        }
    }
}

impl PerturbNormal {
    /// RGB map, vertex tangent frame, world-space output.
    pub fn new() -> Self {
        Self::default()
    }
    /// Tangent-space output (the lecture's per-vertex L and V path).
    pub fn tangent_space() -> Self {
        Self::default().space(Space::Tangent)
    }
    pub fn encoding(mut self, encoding: Encoding) -> Self {
        self.encoding = encoding;
        self
    }
    pub fn frame(mut self, frame: Frame) -> Self {
        self.frame = frame;
        self
    }
    pub fn space(mut self, space: Space) -> Self {
        self.space = space;
        self
    }
}

/// The decode of texel rgb `c` (in [0, 1]) to a unit tangent-space normal, written inline
/// and specialized to the encoding (no helper taking it as bool arguments).
fn decode_wgsl(b: &mut NodeBuilder<'_>, encoding: Encoding, texel: Expr, strength: Expr) -> Expr {
    let c = b.let_("c", texel * 2.0 - Expr::vec3(1.0, 1.0, 1.0));
    let d = match (encoding.flip_green(), encoding.two_channel()) {
        (false, false) => c,
        (flip, two) => {
            let y = if flip { -c.y() } else { c.y() };
            let z = if two {
                Expr::f32(0.0).max(&(1.0 - c.xy().dot(&c.xy()))).sqrt()
            } else {
                c.z()
            };
            Expr::construct(Ty::Vec3, &[c.x(), y, z])
        }
    };
    let d = b.let_("d", d);
    b.comment(
        "Mid-gray (0.5, or 128/255 in 8 bit) decodes to ~zero: no direction, keep the surface normal.\n\
         (normalize() only matters where select keeps it; a sampled texel is never folded as a constant.)",
    );
    let s = b.bind("s", strength);
    let m = b.let_(
        "m",
        &d * Expr::construct(Ty::Vec3, &[s.clone(), s, Expr::f32(1.0)]),
    );
    let m2 = b.let_("m2", m.dot(&m));
    let ok = d.dot(&d).ge(&Expr::f32(1e-4)) & m2.gt(&Expr::f32(1e-12));
    // Unit: normalize() runs only where the guard keeps it.
    select(&Expr::vec3(0.0, 0.0, 1.0), &m.normalize(), &ok).assume_unit()
}

/// Tangent-space `ts` brought to world space with the vertex frame T, B = sign(w) N x T, N
/// (inline: one use per node, and a call costs SPIR-V a function).
fn vertex_frame_wgsl(b: &mut NodeBuilder<'_>, ts: &Expr, normal: Expr, tangent: Expr) -> Expr {
    let n = b.safe_normalize("frame_n", normal);
    // Only the sign of w matters; interpolation between mirrored vertices shrinks it (core's
    // fragment-stage tangent already has w = +-1).
    let sign = if tangent.is_unit() {
        tangent.w()
    } else {
        select(
            &Expr::f32(-1.0),
            &Expr::f32(1.0),
            &tangent.w().ge(&Expr::f32(0.0)),
        )
    };
    let t = b.bind("frame_t", tangent);
    let bt = b.let_("frame_b", sign * n.cross(&t.xyz()));
    let p = b.let_("frame_p", t.xyz() * ts.x() + bt * ts.y() + &n * ts.z());
    let p2 = b.let_("frame_p2", p.dot(&p));
    select(&n, &p.normalize(), &p2.gt(&Expr::f32(1e-12))).assume_unit()
}

const COTANGENT: Helper = Helper::new(
    "sl_perturb_normal_cotangent",
    "fn sl_perturb_normal_cotangent(n: vec3<f32>, normal: vec3<f32>, dp1: vec3<f32>, dp2: vec3<f32>, duv1: vec2<f32>, duv2: vec2<f32>) -> vec3<f32> {
    // T and B are linear in dp and in duv and only their directions and ratio matter: scale
    // both to unit size first, so tiny derivatives (distant surfaces) stay within f32 range.
    let sp = max(dot(dp1, dp1), dot(dp2, dp2));
    let su = max(dot(duv1, duv1), dot(duv2, duv2));
    let kp = select(0.0, inverseSqrt(max(sp, 1e-37)), sp > 1e-37);
    let ku = select(0.0, inverseSqrt(max(su, 1e-37)), su > 1e-37);
    let dp2perp = cross(dp2 * kp, normal);
    let dp1perp = cross(normal, dp1 * kp);
    // Schüler's T and B carry the sign of the screen-space area N.(dp1 x dp2), negative on
    // front faces since dpdy points down the screen. Undo it: T along +dP/du, and B along
    // -dP/dv, image up for UVs with a top-left origin (green-up maps, as the vertex frame).
    let sd = select(-1.0, 1.0, dot(normal, cross(dp1, dp2)) >= 0.0);
    let t = (dp2perp * (duv1.x * ku) + dp1perp * (duv2.x * ku)) * sd;
    let b = (dp2perp * (duv1.y * ku) + dp1perp * (duv2.y * ku)) * -sd;
    let m = max(dot(t, t), dot(b, b));
    // UV constant across the pixel (zero-UV-area triangle): no frame, keep the normal.
    let s = select(0.0, inverseSqrt(max(m, 1e-20)), m > 1e-20);
    let p = t * (s * n.x) + b * (s * n.y) + normal * n.z;
    let p2 = dot(p, p);
    return select(normal, p * inverseSqrt(max(p2, 1e-30)), p2 > 1e-12);
}
",
);

shadeloom_core::node_ports! {
    /// [`PerturbNormal`]'s typed handle (`m.node(PerturbNormal::new()).map(t).normal`).
    pub struct PerturbNormalNode for PerturbNormal as |pn| {
        kind: KIND;
        description: "Normal mapping: decodes a normal map sampled at `uv` and outputs `normal` in world space through the vertex tangent frame or a per-pixel cotangent frame, or the decoded tangent-space normal.";
        options {
            encoding: Encoding = Encoding::Rgb;
            /// vertex falls back to cotangent without tangents.
            frame: Frame = Frame::Vertex;
            /// world: through the frame; tangent: the decoded tangent-space normal.
            space: Space = Space::World;
        }
        inputs {
            map: fluent::Texture2d;
            uv: fluent::Vec2 = Builtin::UV0;
            normal: fluent::Vec3 = Builtin::NORMAL, when pn.space == Space::World;
            tangent: fluent::Vec4 = Builtin::TANGENT,
                when pn.space == Space::World && pn.frame == Frame::Vertex;
            position: fluent::Vec3 = Builtin::POSITION,
                when pn.space == Space::World && pn.frame == Frame::Cotangent;
            /// The UV whose derivatives define the cotangent frame (the mesh UV even when `uv`
            /// is parallax-shifted).
            frame_uv: fluent::Vec2 = Builtin::UV0,
                when pn.space == Space::World && pn.frame == Frame::Cotangent;
        }
        outputs {
            normal: fluent::UnitVec3;
            /// The decoded tangent-space normal.
            tangent_normal: fluent::UnitVec3;
        }
        params {
            /// Scales the xy tilt.
            strength: f32 = 1.0;
        }
    }
}

impl Node for PerturbNormal {
    shadeloom_core::declared_node!(signature);

    fn emit(&self, b: &mut NodeBuilder<'_>) {
        let (map, uv) = (b.texture(Self::INPUTS.map), b.input(Self::INPUTS.uv));
        let strength = b.param(Self::PARAMS.strength);
        let ts = decode_wgsl(b, self.encoding, map.sample(&uv).rgb(), strength);
        let ts = b.output(Self::OUTPUTS.tangent_normal, ts);
        let normal = match (self.space, self.frame) {
            (Space::Tangent, _) => ts,
            (Space::World, Frame::Vertex) => {
                let (n, t) = (b.input(Self::INPUTS.normal), b.input(Self::INPUTS.tangent));
                vertex_frame_wgsl(b, &ts, n, t)
            }
            (Space::World, Frame::Cotangent) => {
                let (p, fuv, n) = (
                    b.input(Self::INPUTS.position),
                    b.input(Self::INPUTS.frame_uv),
                    b.input(Self::INPUTS.normal),
                );
                let p = b.bind("p", p);
                let fuv = b.bind("frame_uv", fuv);
                let args = [ts, n, p.dpdx(), p.dpdy(), fuv.dpdx(), fuv.dpdy()];
                // Unit: the helper returns a normalized vector or the (unit) geometric normal.
                b.call(&COTANGENT, &args).assume_unit()
            }
        };
        b.output(Self::OUTPUTS.normal, normal);
    }
    fn specialize_in(&self, cx: &SpecializeContext<'_>) -> Option<Specialized> {
        if self.space != Space::World
            || self.frame != Frame::Vertex
            || cx.mesh().has(Attribute::Tangent)
        {
            return None;
        }
        Specialized::fallback(
            self.frame(Frame::Cotangent),
            "the mesh has no tangent attribute: cotangent frame from screen-space derivatives",
        )
    }
}

/// CPU references: the same f32 functions as the WGSL helpers, for tests and GPU-vs-CPU images.
pub mod reference {
    use super::Encoding;
    use glam::{Vec2, Vec3, Vec4, Vec4Swizzles};

    fn select(f: Vec3, t: Vec3, cond: bool) -> Vec3 {
        if cond { t } else { f }
    }

    /// The emitted decode: texel rgb in \[0,1\] -> unit tangent-space normal.
    pub fn decode(texel: Vec3, encoding: Encoding, strength: f32) -> Vec3 {
        let mut n = texel * 2.0 - Vec3::ONE;
        if encoding.flip_green() {
            n.y = -n.y;
        }
        if encoding.two_channel() {
            n.z = (1.0 - n.truncate().dot(n.truncate())).max(0.0).sqrt();
        }
        let valid = n.dot(n) >= 1e-4;
        let m = Vec3::new(n.x * strength, n.y * strength, n.z);
        let m2 = m.dot(m);
        select(
            Vec3::Z,
            m * (1.0 / m2.max(1e-30).sqrt()),
            valid && m2 > 1e-12,
        )
    }

    /// The 8-bit texel a baker writes for unit normal `n` (round to nearest), as read back.
    pub fn encode_unorm8(n: Vec3) -> Vec3 {
        ((n * 0.5 + Vec3::splat(0.5)) * 255.0)
            .round()
            .clamp(Vec3::ZERO, Vec3::splat(255.0))
            / 255.0
    }

    /// The vertex-frame WGSL: tangent-space `n` to world with T, B = sign(w) N x T, N.
    pub fn vertex_frame(n: Vec3, normal: Vec3, tangent: Vec4) -> Vec3 {
        let w = if tangent.w >= 0.0 { 1.0 } else { -1.0 };
        let t = tangent.xyz();
        let b = w * normal.cross(t);
        let p = t * n.x + b * n.y + normal * n.z;
        let p2 = p.dot(p);
        select(normal, p * (1.0 / p2.max(1e-30).sqrt()), p2 > 1e-12)
    }

    /// `sl_perturb_normal_cotangent` (Schüler 2013); `dp1, dp2` and `duv1, duv2` are the
    /// screen-space x and y derivatives of world position and of UV.
    pub fn cotangent_frame(
        n: Vec3,
        normal: Vec3,
        dp1: Vec3,
        dp2: Vec3,
        duv1: Vec2,
        duv2: Vec2,
    ) -> Vec3 {
        let sp = dp1.dot(dp1).max(dp2.dot(dp2));
        let su = duv1.dot(duv1).max(duv2.dot(duv2));
        let kp = if sp > 1e-37 { 1.0 / sp.sqrt() } else { 0.0 };
        let ku = if su > 1e-37 { 1.0 / su.sqrt() } else { 0.0 };
        let dp2perp = (dp2 * kp).cross(normal);
        let dp1perp = normal.cross(dp1 * kp);
        let sd = if normal.dot(dp1.cross(dp2)) >= 0.0 {
            1.0
        } else {
            -1.0
        };
        let t = (dp2perp * (duv1.x * ku) + dp1perp * (duv2.x * ku)) * sd;
        let b = (dp2perp * (duv1.y * ku) + dp1perp * (duv2.y * ku)) * -sd;
        let m = t.dot(t).max(b.dot(b));
        let s = if m > 1e-20 { 1.0 / m.sqrt() } else { 0.0 };
        let p = t * (s * n.x) + b * (s * n.y) + normal * n.z;
        let p2 = p.dot(p);
        select(normal, p * (1.0 / p2.max(1e-30).sqrt()), p2 > 1e-12)
    }

    /// The to-tangent-space WGSL: world vector -> tangent space (rows T, B, N), unnormalized.
    pub fn to_tangent_space(v: Vec3, normal: Vec3, tangent: Vec4) -> Vec3 {
        let w = if tangent.w >= 0.0 { 1.0 } else { -1.0 };
        let b = w * normal.cross(tangent.xyz());
        Vec3::new(tangent.xyz().dot(v), b.dot(v), normal.dot(v))
    }
}

#[cfg(test)]
mod tests {
    use super::reference::*;
    use super::*;
    use glam::{Vec2, Vec3, Vec4};
    use shadeloom_core::Options;
    use shadeloom_core::SceneInfo;
    use shadeloom_core::probe::validate_node;
    use std::sync::Arc;

    // The height field and its frame measure are the report's (one home: the sweep).
    use crate::sweeps::angle_deg;
    use crate::sweeps::normal::{FrameCase, height_normal, orientation, samples};

    fn height_field_error(quantize: bool, cotangent: bool, mirrored: bool) -> f64 {
        crate::sweeps::normal::height_field_error(FrameCase {
            encoding: Encoding::Rgb,
            quantize,
            cotangent,
            mirrored,
        })
        .expect("finite normals")
    }

    #[test]
    fn height_field_normals_match_the_analytic_normal() {
        // 8-bit: each decoded component is off by at most 1/255, so the angle is at most
        // asin(sqrt(3)/255) = 0.389 degrees.
        let bound_8bit = (3.0f64.sqrt() / 255.0).asin().to_degrees();
        for cotangent in [false, true] {
            for mirrored in [false, true] {
                let exact = height_field_error(false, cotangent, mirrored);
                let q = height_field_error(true, cotangent, mirrored);
                println!(
                    "perturb-normal cotangent={cotangent} mirrored={mirrored}: max error f32 {exact:.2e} deg, 8-bit {q:.3} deg"
                );
                assert!(exact < 1e-4, "{exact}");
                assert!(q <= bound_8bit, "{q} > {bound_8bit}");
                assert!(q > 0.05, "quantization must show: {q}");
            }
        }
    }

    #[test]
    fn mirrored_uvs_give_the_unmirrored_normal_of_the_mirrored_content() {
        let r = orientation();
        let (x_axis, n) = (r * Vec3::X, r * Vec3::Z);
        for (x, y) in samples() {
            // Mirrored mesh: u = -x, tangent -X, w = -1, sampling the map of h(u, v).
            let m = vertex_frame(
                decode(height_normal(-x, y) * 0.5 + 0.5, Encoding::Rgb, 1.0),
                n,
                (-x_axis).extend(-1.0),
            );
            // Unmirrored mesh with a map baked from the mirrored content h(-u, v).
            let c = height_normal(-x, y);
            let mirrored_content = Vec3::new(-c.x, c.y, c.z);
            let u = vertex_frame(
                decode(mirrored_content * 0.5 + 0.5, Encoding::Rgb, 1.0),
                n,
                x_axis.extend(1.0),
            );
            assert!(angle_deg(m, u) < 1e-3, "{m} vs {u}");
        }
    }

    #[test]
    fn mid_gray_and_the_8bit_flat_texel() {
        for c in [
            Vec3::splat(0.5),
            Vec3::splat(128.0 / 255.0),
            Vec3::splat(127.0 / 255.0),
        ] {
            for e in Encoding::ALL {
                let n = decode(c, e, 1.0);
                if e.two_channel() {
                    // z is reconstructed: the 2-channel mid-gray is the flat normal, nearly.
                    assert!(angle_deg(n, Vec3::Z) < 0.5, "{e:?} {n}");
                } else {
                    assert_eq!(n, Vec3::Z, "{e:?} {c}");
                }
            }
        }
        // 128/255 is not 0.5: the flat 8-bit texel tilts by the quantization step.
        let flat = decode(Vec3::new(128.0, 128.0, 255.0) / 255.0, Encoding::Rgb, 1.0);
        let tilt = angle_deg(flat, Vec3::Z);
        assert!(tilt > 0.3 && tilt < 0.33, "{tilt}");
        // The fallback in world space is the geometric normal.
        let nw = Vec3::new(0.0, 1.0, 0.0);
        let t = Vec4::new(1.0, 0.0, 0.0, 1.0);
        assert_eq!(
            vertex_frame(decode(Vec3::splat(0.5), Encoding::Rgb, 1.0), nw, t),
            nw
        );
    }

    #[test]
    fn two_channel_outside_the_unit_disc_and_directx_flip() {
        let n = decode(Vec3::new(1.0, 1.0, 0.0), Encoding::TwoChannel, 1.0);
        assert!(n.is_finite());
        assert!(
            (n - Vec3::new(0.5f32.sqrt(), 0.5f32.sqrt(), 0.0)).length() < 1e-6,
            "{n}"
        );
        let c = Vec3::new(0.3, 0.8, 0.9);
        let gl = decode(c, Encoding::Rgb, 1.0);
        let dx = decode(c, Encoding::DirectX, 1.0);
        assert!(gl.y > 0.0);
        assert_eq!(dx, Vec3::new(gl.x, -gl.y, gl.z));
        let gl2 = decode(c, Encoding::TwoChannel, 1.0);
        let dx2 = decode(c, Encoding::TwoChannelDirectX, 1.0);
        assert_eq!(dx2, Vec3::new(gl2.x, -gl2.y, gl2.z));
        // A DirectX map of the height field gives the same normal as its OpenGL map.
        for (u, v) in samples() {
            let n = height_normal(u, v);
            let dx_texel = Vec3::new(n.x, -n.y, n.z) * 0.5 + 0.5;
            assert!(angle_deg(decode(dx_texel, Encoding::DirectX, 1.0), n) < 1e-3);
            let rg = Vec3::new(n.x, n.y, 0.123) * 0.5 + 0.5;
            assert!(angle_deg(decode(rg, Encoding::TwoChannel, 1.0), n) < 0.02);
        }
    }

    #[test]
    fn strength_scales_the_tilt() {
        let c = height_normal(0.1, 0.3) * 0.5 + 0.5;
        assert!(angle_deg(decode(c, Encoding::Rgb, 0.0), Vec3::Z) < 1e-3);
        let full = angle_deg(decode(c, Encoding::Rgb, 1.0), Vec3::Z);
        let half = angle_deg(decode(c, Encoding::Rgb, 0.5), Vec3::Z);
        assert!(half > 0.3 * full && half < 0.7 * full, "{half} {full}");
        // A horizontal texel at strength 0 is a zero vector: falls back, no NaN.
        assert_eq!(
            decode(Vec3::new(1.0, 0.5, 0.5), Encoding::Rgb, 0.0),
            Vec3::Z
        );
    }

    #[test]
    fn degenerate_frames_keep_the_geometric_normal() {
        let n = Vec3::new(0.0, 0.0, 1.0);
        let tilted = Vec3::new(0.6, 0.0, 0.8);
        // Zero tangent (zero-UV-area triangle from tangent generation).
        let r = vertex_frame(tilted, n, Vec4::ZERO);
        assert!(r.is_finite() && angle_deg(r, n) < 1e-4, "{r}");
        // Constant UV across the pixel.
        let r = cotangent_frame(tilted, n, Vec3::X, Vec3::Y, Vec2::ZERO, Vec2::ZERO);
        assert!(r.is_finite() && angle_deg(r, n) < 1e-4, "{r}");
        // A normal pointing into the surface in tangent space with a zero frame: zero -> N.
        let r = vertex_frame(Vec3::new(0.0, 0.0, -1.0), Vec3::ZERO, Vec4::ZERO);
        assert!(r.is_finite());
        // Tiny derivatives (a far-away surface) still give a unit result.
        for scale in [1e-9, 1e-15] {
            let d = |v: Vec3| v * scale;
            let r = cotangent_frame(
                tilted,
                n,
                d(Vec3::X),
                d(Vec3::Y),
                Vec2::X * scale,
                Vec2::Y * scale,
            );
            assert!(
                r.is_finite() && (r.length() - 1.0).abs() < 1e-5 && angle_deg(r, tilted) < 1e-3,
                "{r}"
            );
        }
    }

    #[test]
    fn every_variant_validates_standalone() {
        for e in Encoding::ALL {
            for f in [Frame::Vertex, Frame::Cotangent] {
                for s in [Space::World, Space::Tangent] {
                    let node = PerturbNormal::new().encoding(e).frame(f).space(s);
                    validate_node(Arc::new(node)).unwrap_or_else(|err| panic!("{node:?}: {err}"));
                }
            }
        }
    }

    #[test]
    fn without_tangents_the_vertex_frame_becomes_cotangent() {
        let scene = SceneInfo {
            attributes: vec![Attribute::Normal, Attribute::Uv0],
        };
        let graph = shadeloom_core::probe::probe_graph(Arc::new(PerturbNormal::new()));
        let m = shadeloom_core::compile(&graph, &scene).unwrap_or_else(|e| panic!("{e}"));
        let calls =
            |m: &shadeloom_core::CompiledMaterial| shadeloom_core::inspect::fragment(m).calls;
        assert_eq!(calls(&m), ["sl_perturb_normal_cotangent"]);
        assert!(!m.reflection.uses_attribute(Attribute::Tangent));
        let m = validate_node(Arc::new(PerturbNormal::new())).unwrap();
        assert!(calls(&m).is_empty());
        assert!(m.reflection.uses_attribute(Attribute::Tangent));
    }

    #[test]
    fn options_round_trip_and_typos_fail() {
        let r = crate::registry();
        let o = Options::new()
            .with("encoding", "directx")
            .with("frame", "cotangent")
            .with("space", "world");
        let n = r.create("perturb-normal", &o).unwrap();
        assert_eq!(n.options(), o);
        assert!(
            r.create("perturb-normal", &Options::new().with("encodng", "rgb"))
                .is_err()
        );
        assert!(
            r.create("perturb-normal", &Options::new().with("encoding", "bgr"))
                .is_err()
        );
    }
}
