//! The names the TSL writer emits and avoids: JavaScript's reserved words, the TSL functions it
//! destructures, naga math functions by their TSL name, and identifiers and numbers as JS text.

use naga::MathFunction as Mf;
use std::collections::HashSet;

/// JS words that a naga identifier must not become.
pub(super) const JS_RESERVED: &[&str] = &[
    "arguments",
    "await",
    "break",
    "case",
    "catch",
    "class",
    "const",
    "continue",
    "debugger",
    "default",
    "delete",
    "do",
    "else",
    "enum",
    "eval",
    "export",
    "extends",
    "false",
    "finally",
    "for",
    "function",
    "if",
    "implements",
    "import",
    "in",
    "instanceof",
    "interface",
    "let",
    "new",
    "null",
    "package",
    "private",
    "protected",
    "public",
    "return",
    "static",
    "super",
    "switch",
    "this",
    "throw",
    "true",
    "try",
    "typeof",
    "undefined",
    "var",
    "void",
    "while",
    "with",
    "yield",
    "TSL",
    "NaN",
    "Infinity",
];

/// Every TSL name the writer can emit (destructured from `TSL` where used).
pub(super) const TSL_NAMES: &[&str] = &[
    "Break",
    "Continue",
    "Discard",
    "If",
    "Loop",
    "abs",
    "acos",
    "all",
    "any",
    "asin",
    "atan",
    "bool",
    "bvec2",
    "bvec3",
    "bvec4",
    "ceil",
    "clamp",
    "cos",
    "cosh",
    "cross",
    "dFdx",
    "dFdy",
    "degrees",
    "determinant",
    "distance",
    "dot",
    "exp",
    "exp2",
    "faceForward",
    "float",
    "floor",
    "fract",
    "fwidth",
    "int",
    "inverse",
    "inverseSqrt",
    "ivec2",
    "ivec3",
    "ivec4",
    "length",
    "log",
    "log2",
    "mat2",
    "mat3",
    "mat4",
    "max",
    "min",
    "mix",
    "normalize",
    "pow",
    "radians",
    "reflect",
    "refract",
    "round",
    "saturate",
    "select",
    "sign",
    "sin",
    "sinh",
    "smoothstep",
    "sqrt",
    "step",
    "tan",
    "tanh",
    "textureSize",
    "transpose",
    "trunc",
    "uint",
    "uvec2",
    "uvec3",
    "uvec4",
    "varying",
    "vec2",
    "vec3",
    "vec4",
];

pub(super) fn reserved(name: &str) -> bool {
    JS_RESERVED.contains(&name) || TSL_NAMES.contains(&name)
}

/// `name` as a JS identifier not in `taken` and not reserved.
pub(super) fn js_name(name: &str, taken: &mut HashSet<String>) -> String {
    let mut base: String = name
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '_' {
                c
            } else {
                '_'
            }
        })
        .collect();
    if base.is_empty() || base.starts_with(|c: char| c.is_ascii_digit()) {
        base.insert(0, '_');
    }
    if reserved(&base) {
        base.push('_');
    }
    let mut candidate = base.clone();
    let mut k = 1;
    while taken.contains(&candidate) {
        candidate = format!("{base}_{k}");
        k += 1;
    }
    taken.insert(candidate.clone());
    candidate
}

/// An f32 as JS reads it back to the same f32 (shortest round trip).
pub(crate) fn js_f32(x: f32) -> String {
    if x.is_finite() {
        format!("{x:?}")
    } else if x.is_nan() {
        "NaN".into()
    } else if x > 0.0 {
        "Infinity".into()
    } else {
        "-Infinity".into()
    }
}

/// TSL's function for a naga math function with the same arguments in the same order.
pub(super) fn math_name(fun: Mf) -> Option<&'static str> {
    Some(match fun {
        Mf::Abs => "abs",
        Mf::Min => "min",
        Mf::Max => "max",
        Mf::Clamp => "clamp",
        Mf::Saturate => "saturate",
        Mf::Cos => "cos",
        Mf::Cosh => "cosh",
        Mf::Sin => "sin",
        Mf::Sinh => "sinh",
        Mf::Tan => "tan",
        Mf::Tanh => "tanh",
        Mf::Acos => "acos",
        Mf::Asin => "asin",
        Mf::Atan => "atan",
        // TSL's two-argument atan is atan2(y, x), as naga's.
        Mf::Atan2 => "atan",
        Mf::Radians => "radians",
        Mf::Degrees => "degrees",
        Mf::Ceil => "ceil",
        Mf::Floor => "floor",
        Mf::Round => "round",
        Mf::Fract => "fract",
        Mf::Trunc => "trunc",
        Mf::Exp => "exp",
        Mf::Exp2 => "exp2",
        Mf::Log => "log",
        Mf::Log2 => "log2",
        Mf::Pow => "pow",
        Mf::Dot => "dot",
        Mf::Cross => "cross",
        Mf::Distance => "distance",
        Mf::Length => "length",
        Mf::Normalize => "normalize",
        Mf::FaceForward => "faceForward",
        Mf::Reflect => "reflect",
        Mf::Refract => "refract",
        Mf::Sign => "sign",
        Mf::Mix => "mix",
        Mf::Step => "step",
        Mf::SmoothStep => "smoothstep",
        Mf::Sqrt => "sqrt",
        Mf::InverseSqrt => "inverseSqrt",
        Mf::Transpose => "transpose",
        Mf::Determinant => "determinant",
        Mf::Inverse => "inverse",
        _ => return None,
    })
}
