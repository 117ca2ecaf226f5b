//! The names the GLSL ES writer avoids and the built-in functions it calls: GLSL's keywords,
//! reserved words and built-in functions (GLSL ES 3.00 and GLSL 4.50, so a name is safe in
//! both), and naga's math functions by their GLSL name.

use naga::MathFunction as Mf;
use naga::proc::KeywordSet;
use std::sync::LazyLock;

/// GLSL ES 3.00 section 3.6 (keywords, reserved words), the 4.50 keywords, the types, and
/// the built-in functions of section 8 (a user function of that name would hide it).
const WORDS: &str = "
attribute const uniform varying buffer shared coherent volatile restrict readonly writeonly
atomic_uint layout centroid flat smooth noperspective patch sample break continue do for while
switch case default if else subroutine in out inout float double int void bool true false
invariant precise discard return mat2 mat3 mat4 dmat2 dmat3 dmat4 mat2x2 mat2x3 mat2x4 mat3x2
mat3x3 mat3x4 mat4x2 mat4x3 mat4x4 dmat2x2 dmat2x3 dmat2x4 dmat3x2 dmat3x3 dmat3x4 dmat4x2
dmat4x3 dmat4x4 vec2 vec3 vec4 ivec2 ivec3 ivec4 bvec2 bvec3 bvec4 dvec2 dvec3 dvec4 uint uvec2
uvec3 uvec4 lowp mediump highp precision sampler1D sampler2D sampler3D samplerCube
sampler1DShadow sampler2DShadow samplerCubeShadow sampler1DArray sampler2DArray
sampler1DArrayShadow sampler2DArrayShadow isampler1D isampler2D isampler3D isamplerCube
isampler1DArray isampler2DArray usampler1D usampler2D usampler3D usamplerCube usampler1DArray
usampler2DArray sampler2DRect sampler2DRectShadow isampler2DRect usampler2DRect samplerBuffer
isamplerBuffer usamplerBuffer samplerCubeArray samplerCubeArrayShadow isamplerCubeArray
usamplerCubeArray sampler2DMS isampler2DMS usampler2DMS sampler2DMSArray isampler2DMSArray
usampler2DMSArray image1D iimage1D uimage1D image2D iimage2D uimage2D image3D iimage3D uimage3D
image2DRect iimage2DRect uimage2DRect imageCube iimageCube uimageCube imageBuffer iimageBuffer
uimageBuffer image1DArray iimage1DArray uimage1DArray image2DArray iimage2DArray uimage2DArray
imageCubeArray iimageCubeArray uimageCubeArray image2DMS iimage2DMS uimage2DMS image2DMSArray
iimage2DMSArray uimage2DMSArray struct common partition active asm class union enum typedef
template this resource goto inline noinline public static extern external interface long short
half fixed unsigned superp input output hvec2 hvec3 hvec4 fvec2 fvec3 fvec4 sampler3DRect
filter sizeof cast namespace using
radians degrees sin cos tan asin acos atan sinh cosh tanh asinh acosh atanh pow exp log exp2
log2 sqrt inversesqrt abs sign floor trunc round roundEven ceil fract mod modf min max clamp mix
step smoothstep isnan isinf floatBitsToInt floatBitsToUint intBitsToFloat uintBitsToFloat fma
frexp ldexp packUnorm2x16 packSnorm2x16 packUnorm4x8 packSnorm4x8 unpackUnorm2x16
unpackSnorm2x16 unpackUnorm4x8 unpackSnorm4x8 packHalf2x16 unpackHalf2x16 packDouble2x32
unpackDouble2x32 length distance dot cross normalize faceforward reflect refract matrixCompMult
outerProduct transpose determinant inverse lessThan lessThanEqual greaterThan greaterThanEqual
equal notEqual any all not uaddCarry usubBorrow umulExtended imulExtended bitfieldExtract
bitfieldInsert bitfieldReverse bitCount findLSB findMSB textureSize textureQueryLod
textureQueryLevels textureSamples texture textureProj textureLod textureOffset texelFetch
texelFetchOffset textureProjOffset textureLodOffset textureProjLod textureProjLodOffset
textureGrad textureGradOffset textureProjGrad textureProjGradOffset textureGather
textureGatherOffset textureGatherOffsets dFdx dFdy dFdxFine dFdyFine dFdxCoarse dFdyCoarse
fwidth fwidthFine fwidthCoarse interpolateAtCentroid interpolateAtSample interpolateAtOffset
";

/// Every word above, as naga's [`naga::proc::Namer`] takes them: a name equal to one gets a
/// `_` suffix (naga's own GLSL rule, so names stay as naga's writer spells them).
pub(super) static KEYWORDS: LazyLock<KeywordSet> =
    LazyLock::new(|| WORDS.split_whitespace().collect());

/// Whether `name` is a name the writer may declare as the host gave it: an identifier, no
/// keyword or built-in, not in GLSL's reserved `gl_` space, no `__`.
pub(super) fn is_free_identifier(name: &str) -> bool {
    let mut chars = name.chars();
    let first_ok = chars
        .next()
        .is_some_and(|c| c.is_ascii_alphabetic() || c == '_');
    first_ok
        && name.chars().all(|c| c.is_ascii_alphanumeric() || c == '_')
        && !name.starts_with("gl_")
        && !name.contains("__")
        && !KEYWORDS.contains(name)
}

/// naga's math function by its GLSL ES 3.00 built-in (with the same arguments), where one
/// exists in both GLSL ES 3.00 and GLSL 4.50.
pub(super) fn math_name(f: Mf) -> Option<&'static str> {
    Some(match f {
        Mf::Abs => "abs",
        Mf::Min => "min",
        Mf::Max => "max",
        Mf::Clamp => "clamp",
        Mf::Cos => "cos",
        Mf::Cosh => "cosh",
        Mf::Sin => "sin",
        Mf::Sinh => "sinh",
        Mf::Tan => "tan",
        Mf::Tanh => "tanh",
        Mf::Acos => "acos",
        Mf::Asin => "asin",
        Mf::Atan => "atan",
        Mf::Atan2 => "atan",
        Mf::Asinh => "asinh",
        Mf::Acosh => "acosh",
        Mf::Atanh => "atanh",
        Mf::Radians => "radians",
        Mf::Degrees => "degrees",
        Mf::Ceil => "ceil",
        Mf::Floor => "floor",
        Mf::Round => "roundEven",
        Mf::Fract => "fract",
        Mf::Trunc => "trunc",
        Mf::Exp => "exp",
        Mf::Exp2 => "exp2",
        Mf::Log => "log",
        Mf::Log2 => "log2",
        Mf::Pow => "pow",
        Mf::Dot => "dot",
        Mf::Cross => "cross",
        Mf::Outer => "outerProduct",
        Mf::Distance => "distance",
        Mf::Length => "length",
        Mf::Normalize => "normalize",
        Mf::FaceForward => "faceforward",
        Mf::Reflect => "reflect",
        Mf::Refract => "refract",
        Mf::Sign => "sign",
        Mf::Mix => "mix",
        Mf::Step => "step",
        Mf::SmoothStep => "smoothstep",
        Mf::Sqrt => "sqrt",
        Mf::InverseSqrt => "inversesqrt",
        Mf::Inverse => "inverse",
        Mf::Transpose => "transpose",
        Mf::Determinant => "determinant",
        Mf::Pack2x16snorm => "packSnorm2x16",
        Mf::Pack2x16unorm => "packUnorm2x16",
        Mf::Pack2x16float => "packHalf2x16",
        Mf::Unpack2x16snorm => "unpackSnorm2x16",
        Mf::Unpack2x16unorm => "unpackUnorm2x16",
        Mf::Unpack2x16float => "unpackHalf2x16",
        _ => return None,
    })
}
