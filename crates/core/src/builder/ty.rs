//! The types of shader expressions. Every graph type ([`ValueType`]) is one of them, textures
//! and samplers included, so `Ty::from` and [`Ty::value_type`] are exact inverses on graph
//! types; which graph types connect is the rule of [`crate::types::conversion`].

use crate::types::ValueType;
use std::fmt;

/// The type of a shader expression: the graph's value types plus what node code needs inside
/// (loop counters, texture sizes, uniform arrays).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Ty {
    F32,
    Vec2,
    Vec3,
    Vec4,
    Mat3,
    /// Only core's frame block has these (camera and model matrices).
    Mat4,
    Bool,
    I32,
    U32,
    Vec2U,
    /// `array<vec4<f32>, N>` (a uniform array parameter).
    Vec4Array(u32),
    /// `texture_2d<f32>`: a binding, never a `let` value (only sampling calls take it).
    Texture2d,
    /// `texture_cube<f32>`.
    TextureCube,
    /// `sampler`.
    Sampler,
}

impl Ty {
    pub fn wgsl(self) -> String {
        let mut out = String::new();
        self.write_wgsl(&mut out);
        out
    }

    /// [`Ty::wgsl`], appended to `out`.
    pub fn write_wgsl(self, out: &mut String) {
        match self {
            Ty::Vec4Array(n) => {
                use std::fmt::Write;
                let _ = write!(out, "array<vec4<f32>, {n}>");
            }
            other => out.push_str(other.static_wgsl()),
        }
    }

    /// The name of every type but `array<vec4<f32>, N>` (which has its length in it).
    fn static_wgsl(self) -> &'static str {
        match self {
            Ty::I32 => "i32",
            Ty::U32 => "u32",
            Ty::Vec2U => "vec2<u32>",
            Ty::Mat4 => "mat4x4<f32>",
            Ty::Vec4Array(_) => "array",
            other => other.value_type().map(|t| t.wgsl()).unwrap_or("?"),
        }
    }

    /// The graph type this is, if any.
    pub fn value_type(self) -> Option<ValueType> {
        Some(match self {
            Ty::F32 => ValueType::F32,
            Ty::Vec2 => ValueType::Vec2,
            Ty::Vec3 => ValueType::Vec3,
            Ty::Vec4 => ValueType::Vec4,
            Ty::Mat3 => ValueType::Mat3,
            Ty::Bool => ValueType::Bool,
            Ty::Texture2d => ValueType::Texture2d,
            Ty::TextureCube => ValueType::TextureCube,
            Ty::Sampler => ValueType::Sampler,
            Ty::Mat4 | Ty::I32 | Ty::U32 | Ty::Vec2U | Ty::Vec4Array(_) => return None,
        })
    }

    /// Float vector with `n` components (`n = 1`: `f32`).
    pub fn float_vector(n: usize) -> Option<Ty> {
        ValueType::float_vector(n).map(Ty::from)
    }

    /// Components of a float scalar or vector.
    pub fn components(self) -> Option<usize> {
        match self {
            Ty::Vec2U => Some(2),
            _ => self.value_type().and_then(ValueType::components),
        }
    }

    /// Textures and samplers: module-scope bindings that only builtin calls take.
    pub fn is_resource(self) -> bool {
        matches!(self, Ty::Texture2d | Ty::TextureCube | Ty::Sampler)
    }

    pub(crate) fn is_float_vector(self) -> bool {
        matches!(self, Ty::Vec2 | Ty::Vec3 | Ty::Vec4)
    }

    pub(crate) fn is_numeric_scalar(self) -> bool {
        matches!(self, Ty::F32 | Ty::I32 | Ty::U32)
    }
}

impl From<ValueType> for Ty {
    fn from(t: ValueType) -> Ty {
        match t {
            ValueType::F32 => Ty::F32,
            ValueType::Vec2 => Ty::Vec2,
            ValueType::Vec3 => Ty::Vec3,
            ValueType::Vec4 => Ty::Vec4,
            ValueType::Mat3 => Ty::Mat3,
            ValueType::Bool => Ty::Bool,
            ValueType::Texture2d => Ty::Texture2d,
            ValueType::TextureCube => Ty::TextureCube,
            ValueType::Sampler => Ty::Sampler,
        }
    }
}

impl fmt::Display for Ty {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.wgsl())
    }
}
