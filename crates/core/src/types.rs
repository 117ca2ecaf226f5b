//! Value types that flow along graph edges, parameter (uniform) types, and the implicit
//! conversion rules between them.
//!
//! Conversion rules, the only ones the type checker applies on its own:
//! - identical types connect;
//! - an `f32` splats to `vec2/3/4<f32>` (`vec3<f32>(x)`);
//! - nothing narrows implicitly: `vec4 -> vec3` needs an explicit `swizzle` node, so a dropped
//!   alpha or a dropped `w` is always visible in the graph;
//! - resources (`texture_2d`, `texture_cube`, `sampler`) connect only to the same resource type.

use serde::{Deserialize, Serialize};
use std::fmt;

/// The type of a port.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
pub enum ValueType {
    F32,
    Vec2,
    Vec3,
    Vec4,
    Mat3,
    Bool,
    /// A 2D float texture together with the sampler bound next to it.
    Texture2d,
    /// A cube float texture together with the sampler bound next to it.
    TextureCube,
    /// A bare sampler.
    Sampler,
}

impl ValueType {
    /// Every type, in a stable order (used by property tests and docs).
    pub const ALL: [ValueType; 9] = [
        ValueType::F32,
        ValueType::Vec2,
        ValueType::Vec3,
        ValueType::Vec4,
        ValueType::Mat3,
        ValueType::Bool,
        ValueType::Texture2d,
        ValueType::TextureCube,
        ValueType::Sampler,
    ];

    /// The WGSL spelling of the type.
    pub fn wgsl(self) -> &'static str {
        match self {
            ValueType::F32 => "f32",
            ValueType::Vec2 => "vec2<f32>",
            ValueType::Vec3 => "vec3<f32>",
            ValueType::Vec4 => "vec4<f32>",
            ValueType::Mat3 => "mat3x3<f32>",
            ValueType::Bool => "bool",
            ValueType::Texture2d => "texture_2d<f32>",
            ValueType::TextureCube => "texture_cube<f32>",
            ValueType::Sampler => "sampler",
        }
    }

    /// Resources are module-scope bindings, never `let` values.
    pub fn is_resource(self) -> bool {
        matches!(
            self,
            ValueType::Texture2d | ValueType::TextureCube | ValueType::Sampler
        )
    }

    /// Number of `f32` components of a numeric vector or scalar type.
    pub fn components(self) -> Option<usize> {
        match self {
            ValueType::F32 => Some(1),
            ValueType::Vec2 => Some(2),
            ValueType::Vec3 => Some(3),
            ValueType::Vec4 => Some(4),
            _ => None,
        }
    }

    /// The float vector (or scalar) type with `n` components.
    pub fn float_vector(n: usize) -> Option<ValueType> {
        match n {
            1 => Some(ValueType::F32),
            2 => Some(ValueType::Vec2),
            3 => Some(ValueType::Vec3),
            4 => Some(ValueType::Vec4),
            _ => None,
        }
    }

    /// Whether a value of this type may cross from the vertex to the fragment stage.
    pub fn is_interpolatable(self) -> bool {
        self.components().is_some()
    }

    /// Parse the name used in RON files (`"f32"`, `"vec3"`, ...).
    pub fn from_name(name: &str) -> Option<ValueType> {
        Some(match name {
            "f32" => ValueType::F32,
            "vec2" | "vec2<f32>" => ValueType::Vec2,
            "vec3" | "vec3<f32>" => ValueType::Vec3,
            "vec4" | "vec4<f32>" => ValueType::Vec4,
            "mat3" | "mat3x3" | "mat3x3<f32>" => ValueType::Mat3,
            "bool" => ValueType::Bool,
            "texture_2d" => ValueType::Texture2d,
            "texture_cube" => ValueType::TextureCube,
            "sampler" => ValueType::Sampler,
            _ => return None,
        })
    }

    /// The short name used in RON files.
    pub fn name(self) -> &'static str {
        match self {
            ValueType::F32 => "f32",
            ValueType::Vec2 => "vec2",
            ValueType::Vec3 => "vec3",
            ValueType::Vec4 => "vec4",
            ValueType::Mat3 => "mat3",
            ValueType::Bool => "bool",
            ValueType::Texture2d => "texture_2d",
            ValueType::TextureCube => "texture_cube",
            ValueType::Sampler => "sampler",
        }
    }
}

impl fmt::Display for ValueType {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.wgsl())
    }
}

/// How a value of type `from` reaches an input of type `to`, if it can.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Conversion {
    Identity,
    /// `f32` broadcast into every component of a vector.
    Splat,
}

/// The conversion rule of this module (see the module docs).
pub fn conversion(from: ValueType, to: ValueType) -> Option<Conversion> {
    if from == to {
        return Some(Conversion::Identity);
    }
    match (from, to) {
        (ValueType::F32, ValueType::Vec2 | ValueType::Vec3 | ValueType::Vec4) => {
            Some(Conversion::Splat)
        }
        _ => None,
    }
}

/// A constant value for an input default or an inline constant in a graph.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub enum Value {
    F32(f32),
    Vec2([f32; 2]),
    Vec3([f32; 3]),
    Vec4([f32; 4]),
    /// Column-major 3x3 matrix.
    Mat3([[f32; 3]; 3]),
    Bool(bool),
}

impl Value {
    pub fn ty(&self) -> ValueType {
        match self {
            Value::F32(_) => ValueType::F32,
            Value::Vec2(_) => ValueType::Vec2,
            Value::Vec3(_) => ValueType::Vec3,
            Value::Vec4(_) => ValueType::Vec4,
            Value::Mat3(_) => ValueType::Mat3,
            Value::Bool(_) => ValueType::Bool,
        }
    }

    /// Zero of a numeric type (`false` for bool); `None` for resources.
    pub fn zero(ty: ValueType) -> Option<Value> {
        Some(match ty {
            ValueType::F32 => Value::F32(0.0),
            ValueType::Vec2 => Value::Vec2([0.0; 2]),
            ValueType::Vec3 => Value::Vec3([0.0; 3]),
            ValueType::Vec4 => Value::Vec4([0.0; 4]),
            ValueType::Mat3 => Value::Mat3([[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]),
            ValueType::Bool => Value::Bool(false),
            _ => return None,
        })
    }

    /// Builds a value of type `ty` from flat floats (as written in RON), if the count fits.
    pub fn from_floats(ty: ValueType, v: &[f32]) -> Option<Value> {
        Some(match (ty, v.len()) {
            (ValueType::F32, 1) => Value::F32(v[0]),
            (ValueType::Vec2, 2) => Value::Vec2([v[0], v[1]]),
            (ValueType::Vec3, 3) => Value::Vec3([v[0], v[1], v[2]]),
            (ValueType::Vec4, 4) => Value::Vec4([v[0], v[1], v[2], v[3]]),
            (ValueType::Mat3, 9) => {
                Value::Mat3([[v[0], v[1], v[2]], [v[3], v[4], v[5]], [v[6], v[7], v[8]]])
            }
            _ => return None,
        })
    }

    /// The components as flat floats (column-major for matrices, 0/1 for bool).
    pub fn to_floats(&self) -> Vec<f32> {
        match self {
            Value::F32(x) => vec![*x],
            Value::Vec2(v) => v.to_vec(),
            Value::Vec3(v) => v.to_vec(),
            Value::Vec4(v) => v.to_vec(),
            Value::Mat3(m) => m.iter().flatten().copied().collect(),
            Value::Bool(b) => vec![f32::from(u8::from(*b))],
        }
    }

    /// A WGSL expression for the constant. Non-finite floats cannot be written in WGSL, so
    /// they are rejected earlier, when the value enters the graph.
    pub fn wgsl(&self) -> String {
        let mut out = String::new();
        self.write_wgsl(&mut out);
        out
    }

    /// [`Value::wgsl`], appended to `out` (emission writes every constant of a graph: no
    /// string of its own per component).
    pub fn write_wgsl(&self, out: &mut String) {
        let components: &[f32] = match self {
            Value::Bool(b) => {
                out.push_str(if *b { "true" } else { "false" });
                return;
            }
            Value::F32(x) => return write_float_literal(out, *x),
            Value::Vec2(v) => v,
            Value::Vec3(v) => v,
            Value::Vec4(v) => v,
            Value::Mat3(m) => m.as_flattened(),
        };
        out.push_str(self.ty().wgsl());
        out.push('(');
        for (i, x) in components.iter().enumerate() {
            if i > 0 {
                out.push_str(", ");
            }
            write_float_literal(out, *x);
        }
        out.push(')');
    }

    pub fn is_finite(&self) -> bool {
        self.to_floats().iter().all(|x| x.is_finite())
    }
}

/// A WGSL float literal that round-trips `x` exactly (Rust's shortest representation).
pub fn float_literal(x: f32) -> String {
    let mut out = String::new();
    write_float_literal(&mut out, x);
    out
}

/// Appends `k` in decimal, without the formatting machinery.
pub(crate) fn push_decimal(out: &mut String, mut k: usize) {
    let mut digits = [0u8; 20];
    let mut n = 0;
    loop {
        digits[n] = b'0' + (k % 10) as u8;
        n += 1;
        k /= 10;
        if k == 0 {
            break;
        }
    }
    for d in digits[..n].iter().rev() {
        out.push(char::from(*d));
    }
}

/// [`float_literal`], appended to `out`.
pub fn write_float_literal(out: &mut String, x: f32) {
    use std::fmt::Write;
    // Whole numbers (most literals: 0, 1, 2, light counts) as `{:?}` writes them, without the
    // shortest-digits search: below 2^24 an f32 is exact, and `{:?}` writes `-0.0`, `3.0`.
    if x.fract() == 0.0 && x.abs() < 16_777_216.0 {
        if x.is_sign_negative() {
            out.push('-');
        }
        push_decimal(out, x.abs() as usize);
        out.push_str(".0");
        return;
    }
    let start = out.len();
    let _ = write!(out, "{x:?}");
    // `{:?}` writes `1.0`, `1e-20`, `inf`, `NaN`: only a bare integer lacks a float marker
    // (never produced for f32 today; kept so that a change in Rust's formatting stays WGSL).
    if !out[start..]
        .bytes()
        .any(|b| matches!(b, b'.' | b'e' | b'i' | b'N'))
    {
        out.push_str(".0");
    }
}

/// The type of a material parameter, which lives in the material's uniform block.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum ParamType {
    /// A numeric port type (not a resource, not bool: WGSL uniforms cannot hold bool).
    Value(ValueType),
    /// `array<vec4<f32>, N>`: the 16-byte stride that uniform arrays require.
    Vec4Array(u32),
}

impl ParamType {
    pub fn wgsl(self) -> String {
        match self {
            ParamType::Value(v) => v.wgsl().to_string(),
            ParamType::Vec4Array(n) => format!("array<vec4<f32>, {n}>"),
        }
    }

    /// Number of floats a value of this type is written with.
    pub fn float_count(self) -> usize {
        match self {
            ParamType::Value(ValueType::Mat3) => 9,
            ParamType::Value(v) => v.components().unwrap_or(1),
            ParamType::Vec4Array(n) => 4 * n as usize,
        }
    }

    /// The port type a parameter reads as when used as a node input, if it is one.
    pub fn value_type(self) -> Option<ValueType> {
        match self {
            ParamType::Value(v) => Some(v),
            ParamType::Vec4Array(_) => None,
        }
    }
}

impl fmt::Display for ParamType {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.wgsl())
    }
}

/// The value of a parameter: flat floats in WGSL component order (column-major matrices,
/// array elements one after another).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ParamValue(pub Vec<f32>);

impl ParamValue {
    pub fn scalar(x: f32) -> Self {
        ParamValue(vec![x])
    }
}

impl From<f32> for ParamValue {
    fn from(x: f32) -> Self {
        ParamValue(vec![x])
    }
}

impl<const N: usize> From<[f32; N]> for ParamValue {
    fn from(v: [f32; N]) -> Self {
        ParamValue(v.to_vec())
    }
}

impl From<Vec<f32>> for ParamValue {
    fn from(v: Vec<f32>) -> Self {
        ParamValue(v)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn splat_only_widens_scalars() {
        assert_eq!(
            conversion(ValueType::F32, ValueType::Vec3),
            Some(Conversion::Splat)
        );
        assert_eq!(conversion(ValueType::Vec4, ValueType::Vec3), None);
        assert_eq!(conversion(ValueType::Vec2, ValueType::Vec3), None);
        assert_eq!(
            conversion(ValueType::Texture2d, ValueType::TextureCube),
            None
        );
        assert_eq!(conversion(ValueType::F32, ValueType::Mat3), None);
    }

    #[test]
    fn float_literals_round_trip() {
        for x in [0.0f32, 1.0, -2.5, 0.1, 1e-20, 3.4e38, 0.429043] {
            let s = float_literal(x);
            assert!(s.contains('.') || s.contains('e'), "{s}");
            assert_eq!(s.parse::<f32>().unwrap(), x);
        }
    }

    #[test]
    fn names_round_trip() {
        for t in ValueType::ALL {
            assert_eq!(ValueType::from_name(t.name()), Some(t));
        }
    }

    /// The whole-number shortcut writes what `{:?}` writes, at the edges too.
    #[test]
    fn float_literals_match_the_debug_form() {
        let debug = |x: f32| {
            let d = format!("{x:?}");
            if d.contains(['.', 'e', 'i', 'N']) {
                d
            } else {
                d + ".0"
            }
        };
        let edges = [
            0.0,
            -0.0,
            1.0,
            -1.0,
            0.5,
            3.0,
            1e-20,
            1e7,
            16_777_215.0,
            16_777_216.0,
            -16_777_215.0,
            1e16,
            3e38,
            f32::INFINITY,
            f32::NAN,
            0.1,
            123456.5,
        ];
        for x in edges
            .into_iter()
            .chain((-3000..3000).map(|k| k as f32 * 7.0))
        {
            let mut out = String::new();
            write_float_literal(&mut out, x);
            assert_eq!(out, debug(x), "{x}");
        }
    }
}
