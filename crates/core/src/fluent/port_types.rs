//! The Rust types of wires and ports: the WGSL type markers (`Vec3`, `Texture2d` ...), what
//! may feed an input ([`Feed`]: core's conversion rule, an `f32` splatting into a vector) and
//! the constants a uniform may hold.

use super::{MaterialBuilder, Wire};
use crate::graph::Source;
use crate::types::{Value, ValueType};

/// A WGSL type a [`Wire`] can carry (the type parameter of `Wire<'m, T>`).
pub trait WgslType: 'static {
    const TYPE: ValueType;
}

/// The type of a port in [`node_ports!`](crate::node_ports): a [`WgslType`], or
/// [`UnitVec3`] for a `vec3` output the node writes unit length.
pub trait PortType {
    /// What a wire of this port carries.
    type Value: WgslType;
    const TYPE: ValueType;
    const UNIT: bool = false;
}

macro_rules! markers {
    ($($(#[$m:meta])* $name:ident => $ty:ident;)*) => {$(
        $(#[$m])*
        #[derive(Debug, Clone, Copy, PartialEq, Eq)]
        pub enum $name {}
        impl WgslType for $name {
            const TYPE: ValueType = ValueType::$ty;
        }
        impl PortType for $name {
            type Value = $name;
            const TYPE: ValueType = ValueType::$ty;
        }
    )*};
}

markers! {
    /// `vec2<f32>`.
    Vec2 => Vec2;
    /// `vec3<f32>`.
    Vec3 => Vec3;
    /// `vec4<f32>`.
    Vec4 => Vec4;
    /// `mat3x3<f32>`.
    Mat3 => Mat3;
    /// A 2D texture with its sampler (`texture_2d<f32>`).
    Texture2d => Texture2d;
    /// A cube texture with its sampler (`texture_cube<f32>`).
    TextureCube => TextureCube;
}

impl WgslType for f32 {
    const TYPE: ValueType = ValueType::F32;
}
impl PortType for f32 {
    type Value = f32;
    const TYPE: ValueType = ValueType::F32;
}

/// A `vec3` output port the node guarantees unit length ([`crate::OutputSpec::unit_vec3`]);
/// its wires are plain `Wire<'m, Vec3>`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum UnitVec3 {}
impl PortType for UnitVec3 {
    type Value = Vec3;
    const TYPE: ValueType = ValueType::Vec3;
    const UNIT: bool = true;
}

/// What may feed an input of type `T`: a wire of that type, an `f32` wire into a vector input
/// (splat), or a Rust constant of the type (`0.5`, `[1.0, 0.0, 0.0]`).
#[diagnostic::on_unimplemented(
    message = "`{Self}` cannot feed an input of type `{T}`",
    label = "this is not a `{T}`",
    note = "an f32 splats into a vector; nothing narrows implicitly (take components with .xyz(), .xy(), .x() ...); a texture connects only to a texture input of the same kind"
)]
pub trait Feed<'m, T> {
    /// The graph source, checked to belong to `m`.
    fn feed(self, m: &'m MaterialBuilder) -> Source;
}

impl<'m, T: WgslType> Feed<'m, T> for Wire<'m, T> {
    fn feed(self, m: &'m MaterialBuilder) -> Source {
        m.own(self)
    }
}

macro_rules! splat_and_constants {
    ($($vec:ident [$n:literal] $variant:ident;)*) => {$(
        impl<'m> Feed<'m, $vec> for Wire<'m, f32> {
            fn feed(self, m: &'m MaterialBuilder) -> Source {
                m.own(self)
            }
        }
        impl<'m> Feed<'m, $vec> for f32 {
            fn feed(self, _: &'m MaterialBuilder) -> Source {
                Source::Value(Value::F32(self))
            }
        }
        impl<'m> Feed<'m, $vec> for [f32; $n] {
            fn feed(self, _: &'m MaterialBuilder) -> Source {
                Source::Value(Value::$variant(self))
            }
        }
    )*};
}

splat_and_constants! {
    Vec2 [2] Vec2;
    Vec3 [3] Vec3;
    Vec4 [4] Vec4;
}

impl<'m> Feed<'m, f32> for f32 {
    fn feed(self, _: &'m MaterialBuilder) -> Source {
        Source::Value(Value::F32(self))
    }
}

/// A Rust constant that can be a uniform's value: `f32`, `[f32; 2..=4]`, `[[f32; 3]; 3]`
/// (column-major).
pub trait Constant {
    type Ty: WgslType;
    fn floats(self) -> Vec<f32>;
}
impl Constant for f32 {
    type Ty = f32;
    fn floats(self) -> Vec<f32> {
        vec![self]
    }
}
impl Constant for [f32; 2] {
    type Ty = Vec2;
    fn floats(self) -> Vec<f32> {
        self.to_vec()
    }
}
impl Constant for [f32; 3] {
    type Ty = Vec3;
    fn floats(self) -> Vec<f32> {
        self.to_vec()
    }
}
impl Constant for [f32; 4] {
    type Ty = Vec4;
    fn floats(self) -> Vec<f32> {
        self.to_vec()
    }
}
impl Constant for [[f32; 3]; 3] {
    type Ty = Mat3;
    fn floats(self) -> Vec<f32> {
        self.iter().flatten().copied().collect()
    }
}
