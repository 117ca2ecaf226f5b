//! What a node kind declares about itself (its [`Signature`]: ports, parameters, resources,
//! builtins), the compile-time [`Options`] it is made from, and the scene it is compiled for.
//! Data only: the [`Node`](crate::Node) trait that uses it lives in [`crate::node`].

use crate::types::{ParamType, ParamValue, Value, ValueType};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::fmt;

/// Which shader stage evaluates a node. Outputs of vertex-stage nodes that fragment-stage nodes
/// read become interpolated varyings (the lecture's per-vertex tangent-space L and V).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
pub enum Stage {
    Vertex,
    Fragment,
}

/// Values the pipeline provides without a node: mesh attributes (in world space), the camera
/// and the scene's lights. Every builtin is available in both stages; in the fragment stage the
/// attribute builtins are the interpolated varyings (normals renormalized).
///
/// The derived order (attributes in [`Attribute::ALL`] order, then the rest as declared) is
/// the order the emitter lays out builtin reads and varyings in, so it is part of the output.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Builtin {
    /// The world-space value of a mesh attribute (each [`Attribute`] variant says what it
    /// holds); named as the attribute (`@normal`, `@uv0`, ...).
    Attribute(Attribute),
    /// Unit vector from the surface point to the camera, world space, `vec3`. In the fragment
    /// stage it assumes the camera's near plane is in front of the eye (`near > 0`, which the
    /// wgpu back end enforces): no rasterized point is then at the eye.
    ViewDir,
    /// Camera position in world space, `vec3`.
    CameraPosition,
    /// Unit vector from the surface point to light `i`, world space, `vec3`.
    LightDir(u8),
    /// Color times intensity of light `i` (zero when the scene has fewer lights), `vec3`.
    LightColor(u8),
    /// The world-to-view rotation (upper 3x3 of the view matrix), `mat3`.
    ViewRotation,
    /// Light `i`'s `position` record as the frame block stores it, `vec4`: `w == 0`
    /// directional (`xyz` points towards the light), `w == 1` a point light at `xyz` (world
    /// space). For nodes that need the distance to the light (inverse-square falloff).
    LightPosition(u8),
    /// Light `i`'s range (KHR_lights_punctual; 0: none), `f32`.
    LightRange(u8),
    /// Light `i`'s spot cone record as the frame block stores it (`frame::LightField::Spot`;
    /// zero for lights without a cone), `vec4`.
    LightSpot(u8),
}

/// How many lights the frame uniform block holds (its description's, [`crate::frame`]).
pub use crate::frame::MAX_LIGHTS;

impl Builtin {
    pub const POSITION: Builtin = Builtin::Attribute(Attribute::Position);
    pub const NORMAL: Builtin = Builtin::Attribute(Attribute::Normal);
    pub const TANGENT: Builtin = Builtin::Attribute(Attribute::Tangent);
    pub const UV0: Builtin = Builtin::Attribute(Attribute::Uv0);
    pub const UV1: Builtin = Builtin::Attribute(Attribute::Uv1);
    pub const COLOR: Builtin = Builtin::Attribute(Attribute::Color);
    pub const OCCLUSION: Builtin = Builtin::Attribute(Attribute::Occlusion);

    pub fn ty(self) -> ValueType {
        match self {
            Builtin::Attribute(a) => a.ty(),
            Builtin::ViewDir
            | Builtin::CameraPosition
            | Builtin::LightDir(_)
            | Builtin::LightColor(_) => ValueType::Vec3,
            Builtin::ViewRotation => ValueType::Mat3,
            Builtin::LightPosition(_) | Builtin::LightSpot(_) => ValueType::Vec4,
            Builtin::LightRange(_) => ValueType::F32,
        }
    }

    /// The mesh attribute this builtin carries to the fragment stage in a varying of its own,
    /// if any. Not the position: its world-space value travels as the world position, which
    /// the view and light directions share.
    pub fn attribute(self) -> Option<Attribute> {
        match self {
            Builtin::Attribute(Attribute::Position) => None,
            Builtin::Attribute(a) => Some(a),
            _ => None,
        }
    }

    /// The name used in RON files (`@name` sources, `geometry` node option `attribute`).
    pub fn name(self) -> String {
        match self {
            Builtin::Attribute(a) => a.ident().into(),
            Builtin::ViewDir => "view_dir".into(),
            Builtin::CameraPosition => "camera_position".into(),
            Builtin::LightDir(i) => format!("light_dir{i}"),
            Builtin::LightColor(i) => format!("light_color{i}"),
            Builtin::ViewRotation => "view_rotation".into(),
            Builtin::LightPosition(i) => format!("light_position{i}"),
            Builtin::LightRange(i) => format!("light_range{i}"),
            Builtin::LightSpot(i) => format!("light_spot{i}"),
        }
    }

    /// The builtin [`Builtin::name`] names (`uv` also names `uv0`); lights up to
    /// [`MAX_LIGHTS`].
    pub fn from_name(name: &str) -> Option<Builtin> {
        if name == "uv" {
            return Some(Builtin::UV0);
        }
        Builtin::all().find(|b| b.name() == name)
    }

    /// Every builtin, in the order errors list them: the attributes, the camera and view
    /// values, then each light's direction and color.
    pub fn all() -> impl Iterator<Item = Builtin> {
        let fixed = [
            Builtin::ViewDir,
            Builtin::CameraPosition,
            Builtin::ViewRotation,
        ];
        let lights = (0..MAX_LIGHTS).flat_map(|i| [Builtin::LightDir(i), Builtin::LightColor(i)]);
        Attribute::ALL
            .into_iter()
            .map(Builtin::Attribute)
            .chain(fixed)
            .chain(lights)
            .chain((0..MAX_LIGHTS).map(Builtin::LightPosition))
            .chain((0..MAX_LIGHTS).map(Builtin::LightRange))
            .chain((0..MAX_LIGHTS).map(Builtin::LightSpot))
    }
}

impl From<Attribute> for Builtin {
    fn from(a: Attribute) -> Self {
        Builtin::Attribute(a)
    }
}

/// A vertex attribute a mesh may provide. `Position` is always required. Each is also a
/// [`Builtin`] (`Builtin::Attribute`): its world-space value, interpolated in the fragment
/// stage.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
pub enum Attribute {
    /// Vertex: object-space position, `vec3`. Builtin: world-space position, `vec3`.
    Position,
    /// Vertex: object-space normal, `vec3`. Builtin: world-space geometric normal, unit length
    /// (zero only where interpolation across a triangle cancels opposing vertex normals). The
    /// vertex stage normalizes `normal_matrix * normal` without a zero guard: whoever fills
    /// the frame block must pass non-zero vertex normals and a full-rank normal matrix (the
    /// wgpu back end replaces zero normals on upload and falls back to the identity for
    /// singular models).
    Normal,
    /// Vertex: object-space tangent in xyz, handedness (+1 or -1, as glTF `TANGENT.w`) in w,
    /// `vec4`. Builtin: the world-space tangent (unit xyz) with the same handedness, `vec4`.
    Tangent,
    /// First texture coordinate set, `vec2` (the builtin is the same value).
    Uv0,
    /// Second texture coordinate set (e.g. for baked AO), `vec2` (the builtin is the same
    /// value).
    Uv1,
    /// Vertex color, `vec4` (the builtin is the same value).
    Color,
    /// Per-vertex baked ambient occlusion (accessibility), `f32` (the builtin is the same
    /// value).
    Occlusion,
}

impl Attribute {
    /// Canonical order: attribute locations are assigned in this order over the used ones.
    pub const ALL: [Attribute; 7] = [
        Attribute::Position,
        Attribute::Normal,
        Attribute::Tangent,
        Attribute::Uv0,
        Attribute::Uv1,
        Attribute::Color,
        Attribute::Occlusion,
    ];

    pub fn ty(self) -> ValueType {
        match self {
            Attribute::Position | Attribute::Normal => ValueType::Vec3,
            Attribute::Tangent | Attribute::Color => ValueType::Vec4,
            Attribute::Uv0 | Attribute::Uv1 => ValueType::Vec2,
            Attribute::Occlusion => ValueType::F32,
        }
    }

    /// Identifier used for the attribute and its varying in emitted WGSL.
    pub fn ident(self) -> &'static str {
        match self {
            Attribute::Position => "position",
            Attribute::Normal => "normal",
            Attribute::Tangent => "tangent",
            Attribute::Uv0 => "uv0",
            Attribute::Uv1 => "uv1",
            Attribute::Color => "color",
            Attribute::Occlusion => "occlusion",
        }
    }
}

/// The default of an unconnected input.
#[derive(Debug, Clone, PartialEq)]
pub enum InputDefault {
    /// The input must be connected.
    Required,
    /// A constant.
    Value(Value),
    /// A pipeline builtin (e.g. the UV of a texture lookup defaults to `uv0`).
    Builtin(Builtin),
}

#[derive(Debug, Clone, PartialEq)]
pub struct InputSpec {
    pub name: &'static str,
    pub ty: ValueType,
    pub default: InputDefault,
}

impl InputSpec {
    pub fn required(name: &'static str, ty: ValueType) -> Self {
        InputSpec {
            name,
            ty,
            default: InputDefault::Required,
        }
    }
    pub fn value(name: &'static str, value: Value) -> Self {
        InputSpec {
            name,
            ty: value.ty(),
            default: InputDefault::Value(value),
        }
    }
    pub fn builtin(name: &'static str, builtin: Builtin) -> Self {
        InputSpec {
            name,
            ty: builtin.ty(),
            default: InputDefault::Builtin(builtin),
        }
    }
}

#[derive(Debug, Clone, PartialEq)]
pub struct OutputSpec {
    pub name: &'static str,
    pub ty: ValueType,
    /// The node guarantees a unit-length (or zero, never NaN) vector here, so consumers may
    /// skip their own normalization ([`crate::emit::Expr::is_unit`]); the builder checks that
    /// the value written is known to be unit.
    pub unit: bool,
}

impl OutputSpec {
    pub fn new(name: &'static str, ty: ValueType) -> Self {
        OutputSpec {
            name,
            ty,
            unit: false,
        }
    }
    /// A `vec3` output the node always writes unit length (or zero, never NaN).
    pub fn unit_vec3(name: &'static str) -> Self {
        OutputSpec {
            name,
            ty: ValueType::Vec3,
            unit: true,
        }
    }
}

/// A run-time parameter: one field of the material uniform block per live node instance.
#[derive(Debug, Clone, PartialEq)]
pub struct ParamSpec {
    pub name: &'static str,
    pub ty: ParamType,
    pub default: ParamValue,
    pub domain: ParamDomain,
    /// The scene quantity a host may fill this parameter from (its own lights), if any.
    pub scene: Option<SceneFeed>,
}

/// A scene quantity a host fills a parameter from where its scene has it (three.js: the
/// scene's first `HemisphereLight`, plus every `AmbientLight`); where the scene lacks it the
/// parameter keeps the value set. Colours are radiance, as shadeloom's hemisphere lighting
/// reads them (a Lambertian surface's outgoing radiance is `albedo * colour`): a host whose
/// lights are irradiance (three's) divides by pi. One home of what each means, for the
/// reflection and every host.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum SceneFeed {
    /// The sky's radiance, `vec3` (three: (`HemisphereLight.color` * intensity + the ambient
    /// lights' colour * intensity) / pi).
    HemisphereSky,
    /// The ground's radiance, `vec3` (three: (`groundColor` * intensity + ambient) / pi).
    HemisphereGround,
    /// The unit world direction towards the sky, `vec3` (three: the `HemisphereLight`'s world
    /// position, normalized, as three's own lighting reads it).
    HemisphereUp,
}

/// What a parameter's value is brought into before the shader sees it. Core applies it on the
/// CPU whenever a value is written into the uniform block
/// ([`crate::reflect::Reflection::write_uniform`], defaults included), once per change instead
/// of per pixel, so a node's WGSL may rely on it; the reflection lists it for engines that fill
/// the block themselves.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum ParamDomain {
    #[default]
    Any,
    /// A `vec3` direction scaled to unit length; zero or non-finite becomes `fallback`.
    UnitVector { fallback: [f32; 3] },
    /// Every component clamped into `[min, max]`; NaN becomes `min`.
    Range { min: f32, max: f32 },
}

impl ParamDomain {
    /// `value` brought into the domain (a no-op for [`ParamDomain::Any`]).
    pub fn apply(&self, value: &[f32]) -> Vec<f32> {
        match *self {
            ParamDomain::Any => value.to_vec(),
            ParamDomain::UnitVector { fallback } => {
                // f64: no f32 vector is too small or too large to square there.
                let v: Vec<f64> = value.iter().map(|&x| x as f64).collect();
                let len = v.iter().map(|x| x * x).sum::<f64>().sqrt();
                if value.len() != 3 || !len.is_finite() || len == 0.0 {
                    fallback.to_vec()
                } else {
                    v.iter().map(|x| (x / len) as f32).collect()
                }
            }
            ParamDomain::Range { min, max } => value
                .iter()
                .map(|&x| if x.is_nan() { min } else { x.clamp(min, max) })
                .collect(),
        }
    }
}

impl ParamSpec {
    pub fn new(name: &'static str, ty: ParamType, default: impl Into<ParamValue>) -> Self {
        ParamSpec {
            name,
            ty,
            default: default.into(),
            domain: ParamDomain::Any,
            scene: None,
        }
    }
    /// This parameter with values brought into `domain` before upload.
    pub fn with_domain(mut self, domain: ParamDomain) -> Self {
        self.domain = domain;
        self
    }
    /// This parameter filled by hosts from `feed` where their scene has it.
    pub fn with_scene(mut self, feed: SceneFeed) -> Self {
        self.scene = Some(feed);
        self
    }
    pub fn f32(name: &'static str, default: f32) -> Self {
        Self::new(name, ParamType::Value(ValueType::F32), default)
    }
    pub fn vec3(name: &'static str, default: [f32; 3]) -> Self {
        Self::new(name, ParamType::Value(ValueType::Vec3), default)
    }
    pub fn vec4(name: &'static str, default: [f32; 4]) -> Self {
        Self::new(name, ParamType::Value(ValueType::Vec4), default)
    }
}

/// A binding a node owns itself (as opposed to one it reads through an input), e.g. the
/// texture of a `texture` node. Textures always come with a sampler bound next to them.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ResourceSpec {
    pub name: &'static str,
    pub texture: TextureDesc,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum TextureDimension {
    #[serde(rename = "2d")]
    D2,
    Cube,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum ColorSpace {
    /// 8-bit sRGB-encoded color (decoded to linear by the sampler).
    Srgb,
    /// Data (normals, heights, masks) or linear HDR.
    Linear,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum AddressMode {
    Repeat,
    Clamp,
    Mirror,
}

/// What a texture binding holds and where it comes from; the back end loads it.
#[derive(Debug, Clone, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
pub struct TextureDesc {
    pub dimension: TextureDimension,
    pub color_space: ColorSpace,
    /// File path relative to the material file, or a role the renderer fills
    /// (`@environment`, `@irradiance`, `@specular`, or a generated pattern such as `@checker`).
    pub source: String,
    pub address: AddressMode,
}

/// Everything a node declares about itself.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Signature {
    pub inputs: Vec<InputSpec>,
    pub outputs: Vec<OutputSpec>,
    pub params: Vec<ParamSpec>,
    pub resources: Vec<ResourceSpec>,
    /// Builtins the node reads directly in its code (beyond input defaults).
    pub builtins: Vec<Builtin>,
}

impl Signature {
    pub fn input(&self, name: &str) -> Option<&InputSpec> {
        self.inputs.iter().find(|i| i.name == name)
    }
    pub fn output(&self, name: &str) -> Option<&OutputSpec> {
        self.outputs.iter().find(|o| o.name == name)
    }
    pub fn param(&self, name: &str) -> Option<&ParamSpec> {
        self.params.iter().find(|p| p.name == name)
    }
}

/// A compile-time option value as written in RON (or JSON). Read by the shape the parser
/// reports (serde's untagged derive buffered each value and formatted an error per variant it
/// tried), written untagged.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(untagged)]
pub enum OptionValue {
    Bool(bool),
    Number(f64),
    Text(String),
}

impl<'de> Deserialize<'de> for OptionValue {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct ByShape;
        impl serde::de::Visitor<'_> for ByShape {
            type Value = OptionValue;
            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                f.write_str("an option value: true or false, a number or a string")
            }
            fn visit_bool<E>(self, v: bool) -> Result<OptionValue, E> {
                Ok(OptionValue::Bool(v))
            }
            fn visit_f64<E>(self, v: f64) -> Result<OptionValue, E> {
                Ok(OptionValue::Number(v))
            }
            fn visit_i64<E>(self, v: i64) -> Result<OptionValue, E> {
                Ok(OptionValue::Number(v as f64))
            }
            fn visit_u64<E>(self, v: u64) -> Result<OptionValue, E> {
                Ok(OptionValue::Number(v as f64))
            }
            fn visit_str<E>(self, v: &str) -> Result<OptionValue, E> {
                Ok(OptionValue::Text(v.to_string()))
            }
            fn visit_string<E>(self, v: String) -> Result<OptionValue, E> {
                Ok(OptionValue::Text(v))
            }
        }
        d.deserialize_any(ByShape)
    }
}

impl fmt::Display for OptionValue {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            OptionValue::Bool(b) => write!(f, "{b}"),
            OptionValue::Number(n) => write!(f, "{n}"),
            OptionValue::Text(s) => write!(f, "{s:?}"),
        }
    }
}

/// The compile-time options of a node instance, in a stable order.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct Options(pub BTreeMap<String, OptionValue>);

impl Options {
    pub fn new() -> Self {
        Self::default()
    }
    pub fn with(mut self, key: &str, value: impl Into<OptionValue>) -> Self {
        self.0.insert(key.to_string(), value.into());
        self
    }
    pub fn get(&self, key: &str) -> Option<&OptionValue> {
        self.0.get(key)
    }
    /// A text option restricted to `allowed`, or `default` when absent.
    pub fn choice<'a>(
        &self,
        key: &str,
        allowed: &[&'a str],
        default: &'a str,
    ) -> Result<&'a str, OptionError> {
        match self.0.get(key) {
            None => Ok(default),
            Some(OptionValue::Text(s)) => allowed
                .iter()
                .find(|a| **a == s.as_str())
                .copied()
                .ok_or_else(|| OptionError::NotAllowed {
                    key: key.to_string(),
                    found: s.clone(),
                    allowed: allowed.iter().map(|a| a.to_string()).collect(),
                }),
            Some(other) => Err(OptionError::wrong_type(key, "text", other)),
        }
    }
    pub fn number(&self, key: &str, default: f64) -> Result<f64, OptionError> {
        match self.0.get(key) {
            None => Ok(default),
            Some(OptionValue::Number(n)) if n.is_finite() => Ok(*n),
            Some(other) => Err(OptionError::wrong_type(key, "a finite number", other)),
        }
    }
    /// An integer option within `range`.
    pub fn integer(
        &self,
        key: &str,
        default: u32,
        range: std::ops::RangeInclusive<u32>,
    ) -> Result<u32, OptionError> {
        let n = self.number(key, f64::from(default))?;
        if n.fract() != 0.0 || n < f64::from(*range.start()) || n > f64::from(*range.end()) {
            return Err(OptionError::OutOfRange {
                key: key.to_string(),
                min: *range.start(),
                max: *range.end(),
                found: n,
            });
        }
        Ok(n as u32)
    }
    pub fn flag(&self, key: &str, default: bool) -> Result<bool, OptionError> {
        match self.0.get(key) {
            None => Ok(default),
            Some(OptionValue::Bool(b)) => Ok(*b),
            Some(other) => Err(OptionError::wrong_type(key, "true or false", other)),
        }
    }
    pub fn text(&self, key: &str) -> Result<Option<&str>, OptionError> {
        match self.0.get(key) {
            None => Ok(None),
            Some(OptionValue::Text(s)) => Ok(Some(s)),
            Some(other) => Err(OptionError::wrong_type(key, "text", other)),
        }
    }
    /// A text option that must be present; `what` says what it holds.
    pub fn required_text(&self, key: &str, what: &'static str) -> Result<&str, OptionError> {
        self.text(key)?.ok_or_else(|| OptionError::Missing {
            key: key.to_string(),
            what,
        })
    }
    /// Fails on keys not in `known`, so a typo in a RON file is reported, not ignored.
    pub fn expect_only(&self, known: &[&str]) -> Result<(), OptionError> {
        match self.0.keys().find(|key| !known.contains(&key.as_str())) {
            Some(key) => Err(OptionError::Unknown {
                key: key.clone(),
                suggestion: crate::suggest::closest(key, known.iter().copied()).map(str::to_string),
                known: known.iter().map(|k| k.to_string()).collect(),
            }),
            None => Ok(()),
        }
    }
}

/// Why a node kind could not be made from its [`Options`].
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum OptionError {
    #[error(
        "unknown option `{key}`{}; known options: {}",
        did_you_mean(suggestion),
        known_list(known)
    )]
    Unknown {
        key: String,
        suggestion: Option<String>,
        known: Vec<String>,
    },
    #[error("option `{key}` is {found:?}; expected one of {}", quoted(allowed))]
    NotAllowed {
        key: String,
        found: String,
        allowed: Vec<String>,
    },
    #[error("option `{key}` must be {expected}, found {found}")]
    WrongType {
        key: String,
        expected: &'static str,
        found: String,
    },
    #[error("option `{key}` must be an integer in {min}..={max}, found {found}")]
    OutOfRange {
        key: String,
        min: u32,
        max: u32,
        found: f64,
    },
    #[error("option `{key}` ({what}) is required")]
    Missing { key: String, what: &'static str },
    /// Options that are each fine but do not go together, or a value the kind rejects.
    #[error("{message}")]
    Invalid { message: String },
}

impl OptionError {
    fn wrong_type(key: &str, expected: &'static str, found: &OptionValue) -> Self {
        OptionError::WrongType {
            key: key.to_string(),
            expected,
            found: found.to_string(),
        }
    }
    /// A kind's own rejection (its constructor's error, a constraint between options).
    pub fn invalid(message: impl fmt::Display) -> Self {
        OptionError::Invalid {
            message: message.to_string(),
        }
    }
}

fn did_you_mean(s: &Option<String>) -> String {
    s.as_ref()
        .map(|s| format!(" (did you mean `{s}`?)"))
        .unwrap_or_default()
}

fn known_list(known: &[String]) -> String {
    if known.is_empty() {
        "none".to_string()
    } else {
        known.join(", ")
    }
}

fn quoted(allowed: &[String]) -> String {
    allowed
        .iter()
        .map(|a| format!("{a:?}"))
        .collect::<Vec<_>>()
        .join(", ")
}

impl From<bool> for OptionValue {
    fn from(b: bool) -> Self {
        OptionValue::Bool(b)
    }
}
impl From<f64> for OptionValue {
    fn from(n: f64) -> Self {
        OptionValue::Number(n)
    }
}
impl From<u32> for OptionValue {
    fn from(n: u32) -> Self {
        OptionValue::Number(f64::from(n))
    }
}
impl From<&str> for OptionValue {
    fn from(s: &str) -> Self {
        OptionValue::Text(s.to_string())
    }
}
impl From<String> for OptionValue {
    fn from(s: String) -> Self {
        OptionValue::Text(s)
    }
}

/// What the scene a material is compiled for provides; nodes may specialize to it.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct SceneInfo {
    /// Attributes the mesh has. `Position` is implied.
    pub attributes: Vec<Attribute>,
}

impl Default for SceneInfo {
    /// A mesh with every attribute.
    fn default() -> Self {
        SceneInfo {
            attributes: Attribute::ALL.to_vec(),
        }
    }
}

impl SceneInfo {
    pub fn has(&self, attribute: Attribute) -> bool {
        attribute == Attribute::Position || self.attributes.contains(&attribute)
    }
}
