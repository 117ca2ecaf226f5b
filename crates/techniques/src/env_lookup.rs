//! **env-lookup**: environment-map lookup along the reflection vector or the normal.
//!
//! # Formula
//!
//! Direction (world space, right-handed, Y up):
//! * `direction: "reflect"` (default): `R = reflect(-V, N) = 2 (N.V) N - V` with `V` the unit
//!   vector from the surface to the camera. The lecture computes `reflect(V_eye, N_eye)` in view
//!   space and brings it to world space with `transpose(mat3(viewMatrix))`; this library's
//!   inputs are already world-space vectors, so that transpose is the identity and is not
//!   emitted. With `space: "view"` the `normal` and `view` inputs are view-space vectors (both
//!   required) and the result is brought to world space with `transpose(view_rotation)`, exactly
//!   the lecture's code.
//! * `direction: "normal"`: `D = N` (irradiance maps are looked up with the normal).
//! * `levo: true` negates `z` of the direction, for maps authored in the left-handed RenderMan
//!   convention (the lecture's `levo` flag).
//!
//! Direction to texel (`mapping`):
//! * `"cube"`: the GPU's cube lookup. Face table of the SPEC (OpenGL / Vulkan / WebGPU): the
//!   face of the major axis, `s = (sc/|ma| + 1)/2`, `t = (tc/|ma| + 1)/2`, `t = 0` the top row.
//!   The CPU reference ([`cube_face_st`]) breaks ties of the major axis X over Y over Z; the GPU
//!   rule for ties is not fixed by Vulkan or WebGPU, but at a tie both faces address the same
//!   edge point (tested) and seamless filtering blends the same texels, so the colors agree.
//! * `"sphere"`: the classic sphere map seen from +Z: `m = 2 sqrt(rx^2 + ry^2 + (rz+1)^2)`,
//!   `s = rx/m + 1/2`, `t = ry/m + 1/2`; images are stored top row first, so the texture
//!   coordinate is `(s, 1 - t)`. Singular at `R = (0, 0, -1)` (m = 0), which the map shows as
//!   its whole rim circle: for `m <= 1e-6` the lookup returns the rim point `(1, 0.5)`.
//! * `"equirect"`: `u = 0.5 + atan2(z, x) / (2 pi)`, `v = 0.5 - asin(y) / pi` (`v = 0` at +Y,
//!   `u = 0.5` at +X, `u = 0.75` at +Z; the seam `u = 0/1` at -X), the convention of
//!   [`shadeloom_assets::env`]. At the poles (`|x|, |z| <= 1e-30`) `u = 0.5`. Across the seam `u`
//!   jumps by 1, so implicit derivatives would pick the smallest mip along a one-pixel line: the
//!   auto-LOD path uses `textureSampleGrad` with the `u` derivative of whichever of `u` and
//!   `fract(u + 0.5)` is continuous at the pixel (Tarini 2012). `v` is clamped to the centres of
//!   the first and last rows of mip 0 so that `repeat` addressing never blends one pole with
//!   the other.
//!
//! `lod: "explicit"` samples with `textureSampleLevel` at the parameter `lod` (prefiltered
//! specular mips: mip k of `@specular` has roughness k / (levels - 1), see
//! [`crate::precompute::prefilter`]); `lod: "auto"` uses hardware derivatives.
//!
//! # Ports
//! * inputs: `map` (`texture_cube` for cube, `texture_2d` otherwise, required), `normal`
//!   (vec3, default the world normal), `view` (vec3, default the world view direction; only with
//!   `reflect`).
//! * params: `scale` (vec3, default 1: multiplies the texel, e.g. 1/pi to turn an `@irradiance`
//!   map, which stores E, into Lambertian radiance per unit albedo), `lod` (f32, explicit only).
//! * outputs: `color` (vec3, the scaled texel rgb), `direction` (vec3, the unit world-space
//!   lookup direction after `levo`).
//!
//! # Scene folds
//! In a scene without an environment (`Environment::Absent`) `color` is black: the map input,
//! its binding and the parameters go; `direction` is still computed for whoever reads it.
//!
//! # Cost
//! One texture fetch (bilinear or trilinear); about 15 ALU for the direction, plus for sphere
//! ~10 (one sqrt, one divide), for equirect ~20 (atan2, asin) and ~10 more for the seam-safe
//! gradients.
//!
//! # Hard cases
//! Zero or non-finite-length normal/view (the normal falls back to +Y, the view to the normal),
//! huge and denormal inputs (rescaled by the largest component before normalizing), the sphere
//! singularity, the equirect poles and seam. NaN inputs are not sanitized on the GPU: WGSL lets
//! implementations assume no NaN. Inputs fed by core's `@normal` / `@view_dir` themselves are
//! already unit (core normalizes them) and are used as they are, without the guard; a zero
//! builtin (a degenerate mesh normal) then gives a finite direction (`-V`, or zero with
//! `direction: "normal"`) instead of the fallback.

use shadeloom_core::fluent::{self, TypedNode};

use glam::{Mat3, Vec2, Vec3};
use shadeloom_core::scene::Environment;
use shadeloom_core::{
    Builtin, Expr, InputDefault, Node, NodeBuilder, Registry, SpecializeContext, Specialized,
    Texture, Ty, ValueType, select,
};

use crate::precompute::{
    CubeFace, CubeImage, EquirectImage, cube_dir_to_face_uv, equirect_uv_to_dir,
};

/// Registry name.
pub const KIND: &str = "env-lookup";

shadeloom_core::option_enum! {
    /// Texture parameterization of the environment.
    pub enum Mapping {
        Cube = "cube",
        Sphere = "sphere",
        Equirect = "equirect",
    }
}

shadeloom_core::option_enum! {
    /// Which vector looks up the map.
    pub enum Direction {
        /// `reflect(-V, N)`: mirror and glossy reflections.
        Reflect = "reflect",
        /// `N`: irradiance maps.
        Normal = "normal",
    }
}

shadeloom_core::option_enum! {
    /// The space of the `normal` and `view` inputs.
    pub enum Space {
        World = "world",
        /// View-space inputs; the direction is brought to world space with the transpose of
        /// the view rotation (the lecture's form).
        View = "view",
    }
}

shadeloom_core::option_enum! {
    /// Mip selection.
    pub enum Lod {
        /// Hardware derivatives (seam-safe gradients for equirect).
        Auto = "auto",
        /// `textureSampleLevel` at the `lod` parameter.
        Explicit = "explicit",
    }
}

/// The env-lookup node (see the module docs).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct EnvLookup {
    pub mapping: Mapping,
    pub direction: Direction,
    pub space: Space,
    pub lod: Lod,
    pub levo: bool,
}

impl EnvLookup {
    /// World-space inputs, automatic LOD, right-handed map.
    pub fn new(mapping: Mapping, direction: Direction) -> Self {
        EnvLookup {
            mapping,
            direction,
            space: Space::World,
            lod: Lod::Auto,
            levo: false,
        }
    }
    /// Mirror reflection from a cube map.
    pub fn mirror_cube() -> Self {
        Self::new(Mapping::Cube, Direction::Reflect)
    }
    /// Irradiance cube looked up with the normal.
    pub fn irradiance_cube() -> Self {
        Self::new(Mapping::Cube, Direction::Normal)
    }
    /// Prefiltered specular cube looked up with R at an explicit mip.
    pub fn specular_cube() -> Self {
        Self::new(Mapping::Cube, Direction::Reflect).with_lod(Lod::Explicit)
    }
    pub fn with_lod(mut self, lod: Lod) -> Self {
        self.lod = lod;
        self
    }
    pub fn with_space(mut self, space: Space) -> Self {
        self.space = space;
        self
    }
    pub fn with_levo(mut self, levo: bool) -> Self {
        self.levo = levo;
        self
    }

    fn map_type(&self) -> ValueType {
        match self.mapping {
            Mapping::Cube => ValueType::TextureCube,
            Mapping::Sphere | Mapping::Equirect => ValueType::Texture2d,
        }
    }

    /// CPU reference of the lookup direction (unit, world space, after `levo`).
    /// `view_rotation` is the world-to-view rotation; it is used only with [`Space::View`].
    pub fn lookup_direction(&self, normal: Vec3, view: Vec3, view_rotation: Mat3) -> Vec3 {
        let d = match self.direction {
            Direction::Reflect => reflect_dir(normal, view),
            Direction::Normal => safe_unit(normal, Vec3::Y),
        };
        let d = match self.space {
            Space::World => d,
            Space::View => safe_unit(view_rotation.transpose() * d, Vec3::Y),
        };
        if self.levo {
            d * Vec3::new(1.0, 1.0, -1.0)
        } else {
            d
        }
    }

    /// CPU reference of the 2D texture coordinate the shader samples at for direction `d`
    /// (`None` for cube maps, which the GPU addresses by direction). Ignores the pole clamp of
    /// `v`, which depends on the texture height.
    pub fn texture_uv(&self, d: Vec3) -> Option<Vec2> {
        match self.mapping {
            Mapping::Cube => None,
            Mapping::Sphere => Some(sphere_uv(d)),
            Mapping::Equirect => Some(equirect_uv(d)),
        }
    }

    /// CPU reference of the whole node at mip 0 with bilinear filtering (the precompute
    /// samplers), for per-pixel comparisons with the GPU away from cube edges.
    pub fn reference(
        &self,
        env: EnvSource<'_>,
        normal: Vec3,
        view: Vec3,
        view_rotation: Mat3,
        scale: Vec3,
    ) -> Result<Vec3, EnvLookupError> {
        let d = self.lookup_direction(normal, view, view_rotation);
        let rgb = match (self.mapping, env) {
            (Mapping::Cube, EnvSource::Cube(c)) => c.sample_bilinear(d),
            (Mapping::Equirect, EnvSource::Equirect(e)) => e.sample_bilinear(d),
            (mapping, _) => return Err(EnvLookupError::WrongSource { mapping }),
        };
        Ok(Vec3::from(rgb) * scale)
    }
}

/// An environment image for [`EnvLookup::reference`].
#[derive(Debug, Clone, Copy)]
pub enum EnvSource<'a> {
    Cube(&'a CubeImage),
    Equirect(&'a EquirectImage),
}

#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum EnvLookupError {
    #[error(
        "a {mapping:?} lookup cannot read this image (cube needs a cube, equirect an equirect; sphere maps have no CPU image type)"
    )]
    WrongSource { mapping: Mapping },
}

/// Unit vector along `v`, or `fallback` when `v` is zero or not finite. Dividing by the largest
/// component first keeps `dot(v, v)` from overflowing (|v| > 1e19) or flushing to zero
/// (|v| < 1e-19). The CPU twin of core's `NodeBuilder::robust_normalize`.
pub fn safe_unit(v: Vec3, fallback: Vec3) -> Vec3 {
    let m = v.abs().max_element();
    if v.is_finite() && m > 0.0 {
        let w = v / m;
        w / w.length()
    } else {
        fallback
    }
}

/// `reflect(-V, N) = 2 (N.V) N - V` of the normalized inputs; a degenerate normal falls back to
/// +Y and a degenerate view vector to the normal (giving `R = N`).
pub fn reflect_dir(normal: Vec3, view: Vec3) -> Vec3 {
    let n = safe_unit(normal, Vec3::Y);
    let v = safe_unit(view, n);
    // A reflection of unit vectors is unit: no third normalization.
    2.0 * n.dot(v) * n - v
}

/// Cube face and face coordinates (s, t) in [0, 1] of direction `d`: the SPEC table, ties X over
/// Y over Z (the precompute convention; this is [`crate::precompute::cube_dir_to_face_uv`]).
pub fn cube_face_st(d: Vec3) -> (CubeFace, f32, f32) {
    cube_dir_to_face_uv(d)
}

/// Sphere-map texture coordinate (top row first) of unit direction `d`; the rim point
/// `(1, 0.5)` at the singular direction (0, 0, -1).
pub fn sphere_uv(d: Vec3) -> Vec2 {
    let m = 2.0 * (d.x * d.x + d.y * d.y + (d.z + 1.0) * (d.z + 1.0)).sqrt();
    let p = if m > 1.0e-6 {
        Vec2::new(d.x, d.y) / m
    } else {
        Vec2::new(0.5, 0.0)
    };
    Vec2::new(0.5 + p.x, 0.5 - p.y)
}

/// Inverse of [`sphere_uv`] inside the unit disc of the map: the mirror-ball normal
/// `n = (2u - 1, 1 - 2v, sqrt(1 - ...))` reflects the view ray (0, 0, -1) into
/// `R = (2 nz nx, 2 nz ny, 2 nz^2 - 1)`. Points outside the disc are projected onto its rim.
pub fn sphere_uv_to_dir(uv: Vec2) -> Vec3 {
    let mut p = Vec2::new(2.0 * uv.x - 1.0, 1.0 - 2.0 * uv.y);
    let r2 = p.length_squared();
    if r2 > 1.0 {
        p /= r2.sqrt();
    }
    let nz = (1.0 - p.length_squared()).max(0.0).sqrt();
    Vec3::new(2.0 * nz * p.x, 2.0 * nz * p.y, 2.0 * nz * nz - 1.0)
}

/// Equirect texture coordinate of unit direction `d`, as the shader computes it (`u = 0.5` at
/// the poles). Equals [`crate::precompute::dir_to_equirect_uv`] for unit vectors off the poles.
pub fn equirect_uv(d: Vec3) -> Vec2 {
    // atan2(0, 0) is undefined on GPUs: x is pushed 1e-30 away from zero (a no-op off the
    // poles), so at the poles u = 0.5, the meridian of +X.
    let x = d.x + if d.x < 0.0 { -1.0e-30 } else { 1.0e-30 };
    let u = 0.5 + d.z.atan2(x) * std::f32::consts::FRAC_1_PI * 0.5;
    let v = 0.5 - d.y.clamp(-1.0, 1.0).asin() * std::f32::consts::FRAC_1_PI;
    Vec2::new(u, v)
}

/// Inverse of [`equirect_uv`] (the precompute function).
pub fn equirect_uv_to_direction(uv: Vec2) -> Vec3 {
    equirect_uv_to_dir(uv.x, uv.y)
}

// The map-coordinate code is written inline per node rather than as helper functions: a
// material rarely has more than one lookup of a kind, and a call costs SPIR-V a function, its
// parameters and the call (mirror_equirect: 27 of 280 instructions).

/// The sphere-map coordinates of unit direction `d` (the WGSL twin of [`sphere_uv`]).
fn sphere_uv_expr(b: &mut NodeBuilder<'_>, d: &Expr) -> Expr {
    let m = b.let_(
        "uv_m",
        2.0 * (d.x() * d.x() + d.y() * d.y() + (d.z() + 1.0) * (d.z() + 1.0)).sqrt(),
    );
    b.comment(
        "m = 0 only at (0, 0, -1), which the map shows as its whole rim: any rim point is right.",
    );
    let p = b.let_(
        "uv_p",
        select(
            &Expr::vec2(0.5, 0.0),
            &(d.xy() / m.max(&Expr::f32(1.0e-6))),
            &m.gt(&Expr::f32(1.0e-6)),
        ),
    );
    b.comment("Images are stored top row first; the classic t grows upwards.");
    b.let_("uv", Expr::construct(Ty::Vec2, &[0.5 + p.x(), 0.5 - p.y()]))
}

/// The lat-long coordinates of unit direction `d` (the WGSL twin of [`equirect_uv`]), v kept
/// half a texel of `map` away from the poles.
fn equirect_uv_expr(b: &mut NodeBuilder<'_>, d: &Expr, map: &Texture) -> Expr {
    b.comment(
        "atan2(0, 0) is not defined in WGSL: x pushed 1e-30 away from zero (a no-op off the\n\
         poles) gives u = 0.5, the meridian of +X, at the poles.",
    );
    let x = b.let_(
        "uv_x",
        d.x()
            + select(
                &Expr::f32(1.0e-30),
                &Expr::f32(-1.0e-30),
                &d.x().lt(&Expr::f32(0.0)),
            ),
    );
    b.comment(
        "With repeat addressing the top row would blend with the bottom one (the other pole).",
    );
    let h = b.let_("uv_h", 0.5 / map.dimensions(0).y().to_f32());
    let u = 0.5 + d.z().atan2(&x) * 0.15915494;
    let v = 0.5 - d.y().clamp(&Expr::f32(-1.0), &Expr::f32(1.0)).asin() * 0.31830987;
    b.let_(
        "uv",
        Expr::construct(Ty::Vec2, &[u, v.clamp(&h, &(1.0 - &h))]),
    )
}

/// A lat-long sample at `uv` with seam-aware derivatives.
fn equirect_sample(b: &mut NodeBuilder<'_>, map: &Texture, uv: &Expr) -> Expr {
    b.comment(
        "u jumps by 1 across the seam; fract(u + 0.5) is continuous there (and jumps on the\n\
         opposite meridian), so the smaller of the two derivatives is the true one everywhere.",
    );
    let u2 = b.let_("texel_u2", (uv.x() + 0.5).fract());
    let dx = b.let_("texel_dx", uv.dpdx());
    let dy = b.let_("texel_dy", uv.dpdy());
    let dx2 = b.let_("texel_dx2", u2.dpdx());
    let dy2 = b.let_("texel_dy2", u2.dpdy());
    b.comment(
        "A step in u spans cos(latitude) of the angle it spans at the equator: scaled so, the\n\
         LOD follows the footprint on the sphere, not the 1 / cos(latitude) stretch near the poles.",
    );
    let c = b.let_("texel_c", (std::f32::consts::PI * uv.y()).sin());
    let pick = |d: &Expr, d2: &Expr| {
        Expr::construct(
            Ty::Vec2,
            &[select(&d.x(), d2, &d2.abs().lt(&d.x().abs())) * &c, d.y()],
        )
    };
    let gx = b.let_("texel_gx", pick(&dx, &dx2));
    let gy = b.let_("texel_gy", pick(&dy, &dy2));
    b.let_("texel", map.sample_grad(uv, &gx, &gy))
}

shadeloom_core::node_ports! {
    /// [`EnvLookup`]'s typed handle (`m.node(EnvLookup::mirror_cube()).map(cube).color`).
    pub struct EnvLookupNode for EnvLookup as |env| {
        kind: KIND;
        description: "Environment-map lookup along the reflection vector or the normal.";
        options {
            /// The map's parameterization (`map` is a texture_cube for cube, else a texture_2d).
            mapping: Mapping = Mapping::Cube;
            /// reflect: R = reflect(-V, N); normal: N (irradiance maps).
            direction: Direction = Direction::Reflect;
            /// view: `normal` and `view` are view-space and R is brought to world with
            /// transpose(view_rotation).
            space: Space = Space::World;
            /// explicit: textureSampleLevel at param `lod`; auto: hardware derivatives.
            lod: Lod = Lod::Auto;
            /// Negate z, for left-handed RenderMan maps.
            levo: bool = false;
        }
        inputs {
            /// A cube map (`mapping` cube) or a 2D map (sphere, equirect).
            map: EnvMap, ty env.map_type();
            /// Default the world normal (required in view space).
            normal: fluent::Vec3 = if env.space == Space::World {
                InputDefault::Builtin(Builtin::NORMAL)
            } else {
                InputDefault::Required
            };
            /// Default the world view direction (required in view space).
            view: fluent::Vec3 = if env.space == Space::World {
                InputDefault::Builtin(Builtin::ViewDir)
            } else {
                InputDefault::Required
            }, when env.direction == Direction::Reflect;
        }
        outputs {
            /// The scaled texel rgb.
            color: fluent::Vec3;
            /// The unit world-space lookup direction after `levo`.
            direction: fluent::Vec3;
        }
        params {
            /// Multiplies the texel (1/pi turns an @irradiance map into radiance per albedo).
            scale: [f32; 3] = [1.0, 1.0, 1.0];
            /// The mip level.
            lod: f32 = 0.0, when env.lod == Lod::Explicit;
        }
        builtins: if env.space == Space::World {
            vec![]
        } else {
            vec![Builtin::ViewRotation]
        };
    }
}

/// The port type of `env-lookup`'s `map`: a cube or a 2D texture, as `mapping` says (the
/// linker checks which).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum EnvMap {}

impl fluent::PortType for EnvMap {
    type Value = fluent::TextureCube;
    const TYPE: ValueType = ValueType::TextureCube;
}
impl<'m> fluent::Feed<'m, EnvMap> for fluent::Wire<'m, fluent::TextureCube> {
    fn feed(self, m: &'m fluent::MaterialBuilder) -> shadeloom_core::Source {
        fluent::Feed::<fluent::TextureCube>::feed(self, m)
    }
}
impl<'m> fluent::Feed<'m, EnvMap> for fluent::Wire<'m, fluent::Texture2d> {
    fn feed(self, m: &'m fluent::MaterialBuilder) -> shadeloom_core::Source {
        fluent::Feed::<fluent::Texture2d>::feed(self, m)
    }
}

impl EnvLookup {
    /// The unit world-space lookup direction (after `levo`), the `direction` output.
    fn direction_expr(&self, b: &mut NodeBuilder<'_>) -> Expr {
        let y = Expr::vec3(0.0, 1.0, 0.0);
        let normal = b.input(Self::INPUTS.normal);
        let mut d = match self.direction {
            Direction::Reflect => {
                let n = b.robust_normalize("n", normal, y.clone());
                let view = b.input(Self::INPUTS.view);
                let v = b.robust_normalize("v", view, n.clone());
                // reflect(-V, N) = 2 (N.V) N - V, V pointing from the surface to the camera.
                b.let_("dir", (-&v).reflect(&n))
            }
            Direction::Normal => b.robust_normalize("dir", normal, y.clone()),
        };
        if self.space == Space::View {
            let rotation = b.builtin(Builtin::ViewRotation);
            d = b.robust_normalize("dir_world", rotation.transpose() * d, y);
        }
        if self.levo {
            d = b.let_("dir_levo", d * Expr::vec3(1.0, 1.0, -1.0));
        }
        d
    }
}

impl Node for EnvLookup {
    shadeloom_core::declared_node!(signature);

    fn emit(&self, b: &mut NodeBuilder<'_>) {
        let d = self.direction_expr(b);
        let map = b.texture(Self::INPUTS.map);
        let texel = match (self.mapping, self.lod) {
            (Mapping::Cube, Lod::Auto) => map.sample(&d),
            (Mapping::Cube, Lod::Explicit) => {
                let lod = b.param(Self::PARAMS.lod);
                map.sample_level(&d, &lod)
            }
            (Mapping::Sphere, lod) => {
                let uv = sphere_uv_expr(b, &d);
                match lod {
                    Lod::Auto => map.sample(&uv),
                    Lod::Explicit => {
                        let level = b.param(Self::PARAMS.lod);
                        map.sample_level(&uv, &level)
                    }
                }
            }
            (Mapping::Equirect, lod) => {
                let uv = equirect_uv_expr(b, &d, &map);
                match lod {
                    Lod::Auto => equirect_sample(b, &map, &uv),
                    Lod::Explicit => {
                        let level = b.param(Self::PARAMS.lod);
                        map.sample_level(&uv, &level)
                    }
                }
            }
        };
        let scale = b.param(Self::PARAMS.scale);
        b.output(Self::OUTPUTS.color, texel.rgb() * scale);
        b.output(Self::OUTPUTS.direction, d);
    }

    fn specialize_in(&self, cx: &SpecializeContext<'_>) -> Option<Specialized> {
        if cx.scene.environment != Environment::Absent {
            return None;
        }
        let env = *self;
        let builtins = self.signature().builtins;
        let black = crate::fold::Folded::of(
            self,
            &[Self::INPUTS.normal.name(), Self::INPUTS.view.name()],
            &builtins,
            move |b| {
                let d = env.direction_expr(b);
                b.output(Self::OUTPUTS.color, Expr::vec3(0.0, 0.0, 0.0));
                b.output(Self::OUTPUTS.direction, d);
            },
        );
        Specialized::fold(
            black,
            "the scene has no environment: the lookup reads black and its map is unbound",
        )
    }
}

pub fn register(r: &mut Registry) {
    r.register_declared::<EnvLookup>();
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::precompute::{cube_face_uv_to_dir, dir_to_equirect_uv};
    use shadeloom_core::Options;
    use shadeloom_core::declare::DeclaredNode;
    use shadeloom_core::probe::validate_node;
    use std::sync::Arc;

    fn all_variants() -> Vec<EnvLookup> {
        let mut v = Vec::new();
        for mapping in [Mapping::Cube, Mapping::Sphere, Mapping::Equirect] {
            for direction in [Direction::Reflect, Direction::Normal] {
                for space in [Space::World, Space::View] {
                    for lod in [Lod::Auto, Lod::Explicit] {
                        for levo in [false, true] {
                            v.push(EnvLookup {
                                mapping,
                                direction,
                                space,
                                lod,
                                levo,
                            });
                        }
                    }
                }
            }
        }
        v
    }

    #[test]
    fn every_variant_validates_standalone_and_round_trips_options() {
        for node in all_variants() {
            let back = EnvLookup::from_options(&node.options()).unwrap();
            assert_eq!(back, node);
            validate_node(Arc::new(node)).unwrap_or_else(|e| panic!("{node:?}: {e}"));
        }
    }

    #[test]
    fn typos_in_options_are_errors() {
        assert!(EnvLookup::from_options(&Options::new().with("maping", "cube")).is_err());
        assert!(EnvLookup::from_options(&Options::new().with("mapping", "cubic")).is_err());
        assert!(EnvLookup::from_options(&Options::new().with("levo", "yes")).is_err());
    }

    /// (s, t) of `d` on `face` by the SPEC table (d need not have `face` as its major axis).
    fn spec_st_on(face: CubeFace, d: Vec3) -> (f32, f32) {
        let (sc, tc, ma) = match face {
            CubeFace::PosX => (-d.z, -d.y, d.x),
            CubeFace::NegX => (d.z, -d.y, d.x),
            CubeFace::PosY => (d.x, d.z, d.y),
            CubeFace::NegY => (d.x, -d.z, d.y),
            CubeFace::PosZ => (d.x, -d.y, d.z),
            CubeFace::NegZ => (-d.x, -d.y, d.z),
        };
        ((sc / ma.abs() + 1.0) / 2.0, (tc / ma.abs() + 1.0) / 2.0)
    }

    fn face_axis(face: CubeFace) -> Vec3 {
        match face {
            CubeFace::PosX => Vec3::X,
            CubeFace::NegX => -Vec3::X,
            CubeFace::PosY => Vec3::Y,
            CubeFace::NegY => -Vec3::Y,
            CubeFace::PosZ => Vec3::Z,
            CubeFace::NegZ => -Vec3::Z,
        }
    }

    /// SPEC table, written out independently of the precompute implementation.
    fn spec_face(d: Vec3) -> (CubeFace, f32, f32) {
        let a = d.abs();
        let face = if a.x >= a.y && a.x >= a.z {
            if d.x >= 0.0 {
                CubeFace::PosX
            } else {
                CubeFace::NegX
            }
        } else if a.y >= a.z {
            if d.y >= 0.0 {
                CubeFace::PosY
            } else {
                CubeFace::NegY
            }
        } else if d.z >= 0.0 {
            CubeFace::PosZ
        } else {
            CubeFace::NegZ
        };
        let (s, t) = spec_st_on(face, d);
        (face, s, t)
    }

    #[test]
    fn lecture_example_selects_neg_x() {
        let (face, s, t) = cube_face_st(Vec3::new(-0.78, 0.3, -0.5));
        assert_eq!(face, CubeFace::NegX);
        assert_eq!(format!("{s:.2} {t:.2}"), "0.18 0.31");
        assert!((s - 0.5 * (-0.5 / 0.78 + 1.0)).abs() < 1e-6);
        assert!((t - 0.5 * (-0.3 / 0.78 + 1.0)).abs() < 1e-6);
    }

    #[test]
    fn face_table_matches_spec_on_a_dense_sphere() {
        let mut seen = [0usize; 6];
        let n = 4000;
        for i in 0..n {
            // Fibonacci sphere.
            let y = 1.0 - 2.0 * (i as f32 + 0.5) / n as f32;
            let r = (1.0 - y * y).sqrt();
            let phi = i as f32 * 2.399_963;
            let d = Vec3::new(r * phi.cos(), y, r * phi.sin());
            let got = cube_face_st(d);
            let want = spec_face(d);
            assert_eq!(got.0, want.0, "{d}");
            assert!((got.1 - want.1).abs() < 1e-6 && (got.2 - want.2).abs() < 1e-6);
            assert!((0.0..=1.0).contains(&got.1) && (0.0..=1.0).contains(&got.2));
            seen[got.0.index()] += 1;
            // Face coordinates lead back to the direction.
            let back = cube_face_uv_to_dir(got.0, got.1, got.2);
            assert!(back.dot(d) > 1.0 - 1e-6, "{d} -> {back}");
        }
        assert!(seen.iter().all(|&k| k > n / 10), "{seen:?}");
    }

    #[test]
    fn face_centres_and_axis_orientation() {
        let cases = [
            (Vec3::X, CubeFace::PosX),
            (-Vec3::X, CubeFace::NegX),
            (Vec3::Y, CubeFace::PosY),
            (-Vec3::Y, CubeFace::NegY),
            (Vec3::Z, CubeFace::PosZ),
            (-Vec3::Z, CubeFace::NegZ),
        ];
        for (d, face) in cases {
            assert_eq!(cube_face_st(d), (face, 0.5, 0.5));
        }
        // +X face: s grows towards -Z, t grows towards -Y (t = 0 is the top row).
        let (_, s, t) = cube_face_st(Vec3::new(1.0, 0.5, -0.5));
        assert_eq!((s, t), (0.75, 0.25));
        // +Y face: s towards +X, t towards +Z.
        let (_, s, t) = cube_face_st(Vec3::new(0.5, 1.0, 0.5));
        assert_eq!((s, t), (0.75, 0.75));
    }

    #[test]
    fn ties_follow_x_over_y_over_z_and_address_the_same_edge_point() {
        let ties = [
            (Vec3::new(1.0, 1.0, 0.0), CubeFace::PosX),
            (Vec3::new(-1.0, 1.0, 0.0), CubeFace::NegX),
            (Vec3::new(1.0, 0.0, -1.0), CubeFace::PosX),
            (Vec3::new(0.0, 1.0, 1.0), CubeFace::PosY),
            (Vec3::new(0.0, -1.0, -1.0), CubeFace::NegY),
            (Vec3::new(1.0, 1.0, 1.0), CubeFace::PosX),
            (Vec3::new(-1.0, -1.0, -1.0), CubeFace::NegX),
            (Vec3::new(0.0, -1.0, 1.0), CubeFace::NegY),
        ];
        for (d, face) in ties {
            let (f, s, t) = cube_face_st(d);
            assert_eq!(f, face, "{d}");
            // On an edge or a corner one coordinate sits at 0 or 1.
            assert!(
                [s, t].iter().any(|c| *c == 0.0 || *c == 1.0),
                "{d}: {s} {t}"
            );
            let back = cube_face_uv_to_dir(f, s, t);
            assert!(back.dot(d.normalize()) > 1.0 - 1e-6, "{d} -> {back}");
            // The neighbouring face that the GPU may pick instead maps the same direction to
            // a point of its own edge that leads back to the same direction.
            let mut alternatives = 0;
            for other in CubeFace::ALL {
                let ma = d.dot(face_axis(other));
                if other == f || ma != d.abs().max_element() {
                    continue;
                }
                let (os, ot) = spec_st_on(other, d);
                assert!(
                    [os, ot].iter().any(|c| *c == 0.0 || *c == 1.0),
                    "{d}: {other:?}"
                );
                let other_back = cube_face_uv_to_dir(other, os, ot);
                assert!(other_back.dot(back) > 1.0 - 1e-6, "{d}: {other:?}");
                alternatives += 1;
            }
            assert!(alternatives >= 1, "{d} is not a tie");
        }
    }

    #[test]
    fn degenerate_cube_direction_is_defined() {
        assert_eq!(cube_face_st(Vec3::ZERO), (CubeFace::PosX, 0.5, 0.5));
    }

    /// `n` directions on a golden-angle spiral, in f32 as the shaders compute (the f64
    /// Fibonacci set of the sweeps puts one exactly on the lat-long seam).
    fn spiral_directions(n: usize) -> impl Iterator<Item = Vec3> {
        (0..n).map(move |i| {
            let y = 1.0 - 2.0 * (i as f32 + 0.5) / n as f32;
            let r = (1.0 - y * y).sqrt();
            let phi = i as f32 * 2.399_963;
            Vec3::new(r * phi.cos(), y, r * phi.sin())
        })
    }

    #[test]
    fn sphere_round_trip_away_from_the_singularity() {
        let mut worst = 0.0f32;
        for d in spiral_directions(2000) {
            if d.z < -0.95 {
                continue;
            }
            let uv = sphere_uv(d);
            assert!(
                (uv - Vec2::splat(0.5)).length() <= 0.5 + 1e-6,
                "{d} -> {uv}"
            );
            let back = sphere_uv_to_dir(uv);
            worst = worst.max(back.angle_between(d));
        }
        assert!(worst < 2e-3, "worst angle {worst}");
        // Orientation: +Z at the centre, +X to the right, +Y up (smaller v).
        assert_eq!(sphere_uv(Vec3::Z), Vec2::splat(0.5));
        assert!(sphere_uv(Vec3::X).x > 0.5 && sphere_uv(Vec3::Y).y < 0.5);
    }

    #[test]
    fn sphere_singularity_is_on_the_rim() {
        for d in [
            Vec3::new(0.0, 0.0, -1.0),
            Vec3::new(1e-8, 0.0, -1.0),
            Vec3::new(0.0, -1e-7, -1.0),
        ] {
            let uv = sphere_uv(d);
            assert!(uv.is_finite());
            assert!(
                ((uv - Vec2::splat(0.5)).length() - 0.5).abs() < 1e-3,
                "{uv}"
            );
            assert!(sphere_uv_to_dir(uv).dot(-Vec3::Z) > 0.999);
        }
        // Just off the singularity the rim is approached continuously.
        let d = Vec3::new(0.01, 0.0, -1.0).normalize();
        let uv = sphere_uv(d);
        assert!(
            (uv.x - 1.0).abs() < 1e-3 && (uv.y - 0.5).abs() < 1e-3,
            "{uv}"
        );
    }

    #[test]
    fn equirect_matches_precompute_and_round_trips() {
        let mut worst = 0.0f32;
        for d in spiral_directions(2000) {
            let uv = equirect_uv(d);
            assert!((uv - dir_to_equirect_uv(d)).abs().max_element() < 1e-6);
            if d.y.abs() > 0.999 {
                continue;
            }
            worst = worst.max(equirect_uv_to_direction(uv).angle_between(d));
        }
        assert!(worst < 1e-3, "worst angle {worst}");
        assert_eq!(equirect_uv(Vec3::X), Vec2::new(0.5, 0.5));
        assert!((equirect_uv(Vec3::Z).x - 0.75).abs() < 1e-6);
        assert_eq!(equirect_uv(Vec3::Y).y, 0.0);
    }

    #[test]
    fn equirect_poles_and_seam_are_defined() {
        for d in [Vec3::Y, -Vec3::Y, Vec3::new(-0.0, 1.0, -0.0)] {
            let uv = equirect_uv(d);
            assert_eq!(uv.x, 0.5, "{d}");
            assert!(uv.y == 0.0 || uv.y == 1.0);
        }
        // Next to the poles u stays defined (any u is right there), also where x + 1e-30
        // alone would have made atan2(0, 0).
        for d in [
            Vec3::new(1e-35, 1.0, -1e-35),
            Vec3::new(-1e-33, -1.0, 1e-36),
            Vec3::new(-1e-30, 1.0, 0.0),
        ] {
            let uv = equirect_uv(d);
            assert!(uv.is_finite() && (0.0..=1.0).contains(&uv.x), "{d}: {uv}");
        }
        // Both sides of the seam (-X) land at u near 0 or 1 and the same texel column.
        let a = equirect_uv(Vec3::new(-1.0, 0.0, 1e-4).normalize());
        let b = equirect_uv(Vec3::new(-1.0, 0.0, -1e-4).normalize());
        assert!(a.x > 0.9999 && b.x < 0.0001, "{a} {b}");
    }

    #[test]
    fn reflection_is_world_space_and_view_space_form_agrees() {
        let n = Vec3::new(0.3, 0.9, -0.2).normalize();
        let v = Vec3::new(-0.5, 0.4, 0.7).normalize();
        let r = reflect_dir(n, v);
        assert!((r - (2.0 * n.dot(v) * n - v)).length() < 1e-6);
        // Mirror: angle of incidence equals angle of reflection, in the plane of N and V.
        assert!((r.dot(n) - v.dot(n)).abs() < 1e-6);
        assert!(r.cross(v).dot(n).abs() < 1e-6);
        // The lecture's form: reflect in view space, bring back with the transpose.
        let rot = Mat3::from_rotation_y(0.7) * Mat3::from_rotation_x(-0.4);
        let view_node = EnvLookup::mirror_cube().with_space(Space::View);
        let got = view_node.lookup_direction(rot * n, rot * v, rot);
        assert!((got - r).length() < 1e-5, "{got} vs {r}");
        // levo negates z.
        let levo = EnvLookup::mirror_cube().with_levo(true);
        let lv = levo.lookup_direction(n, v, Mat3::IDENTITY);
        assert_eq!(lv, r * Vec3::new(1.0, 1.0, -1.0));
    }

    #[test]
    fn adversarial_vectors_give_finite_unit_directions() {
        let bad = [
            Vec3::ZERO,
            Vec3::splat(1e-40),
            Vec3::new(1e-30, 0.0, 0.0),
            Vec3::splat(1e30),
            Vec3::new(f32::MAX, f32::MAX, -f32::MAX),
            Vec3::new(f32::INFINITY, 0.0, 0.0),
            Vec3::new(f32::NAN, 1.0, 0.0),
            Vec3::Y,
            -Vec3::Y,
        ];
        for node in all_variants() {
            for n in bad {
                for v in bad {
                    let d = node.lookup_direction(n, v, Mat3::IDENTITY);
                    assert!(
                        d.is_finite() && (d.length() - 1.0).abs() < 1e-5,
                        "{n} {v} -> {d}"
                    );
                    if let Some(uv) = node.texture_uv(d) {
                        assert!(
                            uv.is_finite() && uv.min_element() >= 0.0 && uv.max_element() <= 1.0
                        );
                    }
                }
            }
        }
        // Huge and tiny vectors normalize to the same direction as moderate ones.
        let d = Vec3::new(3.0, -4.0, 12.0);
        for s in [1e-40f32, 1e-20, 1e20, 1e37] {
            assert!(
                (safe_unit(d * s, Vec3::Y) - d / 13.0).length() < 1e-6,
                "{s}"
            );
        }
    }

    #[test]
    fn reference_samples_the_right_image() {
        let cube = CubeImage::from_fn(8, |d| [d.x.max(0.0), d.y.max(0.0), d.z.max(0.0)]);
        let eq = EquirectImage::from_fn(32, 16, |d| [d.x.max(0.0), 0.0, 0.0]);
        let n = Vec3::Y;
        let node = EnvLookup::irradiance_cube();
        let c = node
            .reference(
                EnvSource::Cube(&cube),
                n,
                Vec3::Z,
                Mat3::IDENTITY,
                Vec3::ONE,
            )
            .unwrap();
        assert!(c.y > 0.9 && c.x < 0.2 && c.z < 0.2, "{c}");
        let e = EnvLookup::new(Mapping::Equirect, Direction::Normal)
            .reference(
                EnvSource::Equirect(&eq),
                Vec3::X,
                Vec3::Z,
                Mat3::IDENTITY,
                Vec3::splat(2.0),
            )
            .unwrap();
        assert!(e.x > 1.8, "{e}");
        assert!(
            node.reference(EnvSource::Equirect(&eq), n, n, Mat3::IDENTITY, Vec3::ONE)
                .is_err()
        );
    }

    #[test]
    fn emitted_code_uses_explicit_lod_and_seam_safe_gradients() {
        let m = validate_node(Arc::new(EnvLookup::new(
            Mapping::Equirect,
            Direction::Reflect,
        )))
        .unwrap();
        let s = shadeloom_core::inspect::fragment(&m);
        assert_eq!(
            (s.implicit_samples, s.level_samples, s.grad_samples),
            (0, 0, 1)
        );
        let m = validate_node(Arc::new(EnvLookup::specular_cube())).unwrap();
        let s = shadeloom_core::inspect::fragment(&m);
        assert_eq!(
            (s.implicit_samples, s.level_samples, s.grad_samples),
            (0, 1, 0)
        );
        // levo negates z: with it, the GPU looks up the mirrored direction.
        let levo = EnvLookup::mirror_cube().with_levo(true);
        assert!(levo.options().flag("levo", false).unwrap());
        validate_node(Arc::new(levo)).unwrap();
    }

    #[test]
    fn example_materials_compile_for_every_target() {
        let m = crate::test_support::check_example("mirror_cube.ron");
        let dims: Vec<_> = m
            .reflection
            .textures()
            .map(|(_, t, _)| t.dimension)
            .collect();
        assert_eq!(dims, [shadeloom_core::TextureDimension::Cube]);
        let m = crate::test_support::check_example("mirror_equirect.ron");
        assert_eq!(shadeloom_core::inspect::fragment(&m).grad_samples, 1);
    }
}
