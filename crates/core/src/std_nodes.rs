//! Core's generic nodes, registered by [`Registry::with_std`](crate::Registry::with_std):
//! `geometry` (a builtin as a node), `uniform` (a named material parameter), `texture` (a
//! texture binding with its sampler), `math`, `swizzle`, `combine` and `split`. None of them
//! knows any lighting technique.

use crate::builder::{Expr, NodeBuilder, Ty};
use crate::ident::is_safe_suffix;
use crate::node::Node;
use crate::registry::Registry;
use crate::signature::{
    AddressMode, Builtin, ColorSpace, InputSpec, OptionError, Options, OutputSpec, ParamSpec,
    ResourceSpec, Signature, TextureDesc, TextureDimension,
};
use crate::types::{ParamType, ParamValue, ValueType};
use std::sync::Arc;

impl Registry {
    /// A registry holding core's generic nodes (`geometry`, `uniform`, `texture`, `math`,
    /// `swizzle`, `combine`, `split`).
    pub fn with_std() -> Self {
        let mut r = Self::new();
        register(&mut r);
        r
    }
}

pub fn register(r: &mut Registry) {
    r.register("geometry", "A pipeline builtin (`attribute`: position, normal, tangent, uv0, uv1, color, occlusion, view_dir, camera_position, light_dirN, light_colorN, view_rotation) as output `out` (input `in`, fed by the builtin).", |o| {
        Ok(Arc::new(Geometry::from_options(o)?) as Arc<dyn Node>)
    });
    r.register("uniform", "A named run-time value (`type`: f32, vec2, vec3, vec4, mat3) read from the material uniform block; output `value`, parameter `value`.", |o| {
        Ok(Arc::new(Uniform::from_options(o)?) as Arc<dyn Node>)
    });
    r.register("texture", "A texture binding plus its sampler (`source` path or @role, `dimension` 2d|cube, `color_space` srgb|linear, `address` repeat|clamp|mirror); output `texture`.", |o| {
        Ok(Arc::new(Texture::from_options(o)?) as Arc<dyn Node>)
    });
    r.register(
        "math",
        "Component-wise arithmetic (`op`, `type`); inputs `a`, `b`, `t`; output `out`.",
        |o| Ok(Arc::new(Math::from_options(o)?) as Arc<dyn Node>),
    );
    r.register("swizzle", "Selects components (`from`: vec2|vec3|vec4, `components`: e.g. \"xyz\"); input `in`, output `out`. The only way to narrow a vector.", |o| {
        Ok(Arc::new(Swizzle::from_options(o)?) as Arc<dyn Node>)
    });
    r.register(
        "combine",
        "Builds a vector (`type`: vec2|vec3|vec4) from f32 inputs `x`, `y`, `z`, `w`; output `out`.",
        |o| Ok(Arc::new(Combine::from_options(o)?) as Arc<dyn Node>),
    );
    r.register(
        "split",
        "Splits a vector (`type`: vec2|vec3|vec4), input `in`, into f32 outputs `x`, `y`, `z`, `w`.",
        |o| Ok(Arc::new(Split::from_options(o)?) as Arc<dyn Node>),
    );
    crate::visualize::register(r);
}

fn vector_type(
    o: &Options,
    key: &str,
    default: &str,
    allowed: &[&'static str],
) -> Result<ValueType, OptionError> {
    let name = o.choice(key, allowed, default)?;
    ValueType::from_name(name)
        .ok_or_else(|| OptionError::invalid(format!("`{name}` is not a type")))
}

/// A builtin as a node.
#[derive(Debug, Clone)]
pub struct Geometry(pub Builtin);

impl Geometry {
    fn from_options(o: &Options) -> Result<Self, OptionError> {
        o.expect_only(&["attribute"])?;
        let name = o.required_text("attribute", "a builtin's name")?;
        Builtin::from_name(name)
            .map(Geometry)
            .ok_or_else(|| OptionError::invalid(format!("unknown attribute `{name}`")))
    }
}

impl Node for Geometry {
    fn kind(&self) -> &str {
        "geometry"
    }
    fn options(&self) -> Options {
        Options::new().with("attribute", self.0.name())
    }
    fn signature(&self) -> Signature {
        Signature {
            inputs: vec![InputSpec::builtin("in", self.0)],
            outputs: vec![OutputSpec::new("out", self.0.ty())],
            ..Default::default()
        }
    }
    fn emit(&self, b: &mut NodeBuilder<'_>) {
        let v = b.input("in");
        b.output("out", v);
    }
}

/// A named material parameter.
#[derive(Debug, Clone)]
pub struct Uniform {
    pub ty: ValueType,
    pub default: ParamValue,
}

impl Uniform {
    pub fn new(ty: ValueType, default: impl Into<ParamValue>) -> Self {
        Uniform {
            ty,
            default: default.into(),
        }
    }
    fn from_options(o: &Options) -> Result<Self, OptionError> {
        o.expect_only(&["type"])?;
        let ty = vector_type(o, "type", "f32", &["f32", "vec2", "vec3", "vec4", "mat3"])?;
        let default = ParamValue(
            crate::types::Value::zero(ty)
                .map(|v| v.to_floats())
                .unwrap_or_default(),
        );
        Ok(Uniform { ty, default })
    }
}

impl Node for Uniform {
    fn kind(&self) -> &str {
        "uniform"
    }
    fn options(&self) -> Options {
        Options::new().with("type", self.ty.name())
    }
    fn signature(&self) -> Signature {
        Signature {
            outputs: vec![OutputSpec::new("value", self.ty)],
            params: vec![ParamSpec::new(
                "value",
                ParamType::Value(self.ty),
                self.default.clone(),
            )],
            ..Default::default()
        }
    }
    fn emit(&self, b: &mut NodeBuilder<'_>) {
        let v = b.param("value");
        b.output("value", v);
    }
}

/// A texture binding and its sampler.
#[derive(Debug, Clone)]
pub struct Texture(pub TextureDesc);

impl Texture {
    pub fn new(source: &str, dimension: TextureDimension, color_space: ColorSpace) -> Self {
        Texture(TextureDesc {
            dimension,
            color_space,
            source: source.to_string(),
            address: AddressMode::Repeat,
        })
    }
    fn from_options(o: &Options) -> Result<Self, OptionError> {
        o.expect_only(&["source", "dimension", "color_space", "address"])?;
        let source = o.required_text("source", "a path or @role")?;
        let dimension = match o.choice("dimension", &["2d", "cube"], "2d")? {
            "cube" => TextureDimension::Cube,
            _ => TextureDimension::D2,
        };
        let color_space = match o.choice("color_space", &["srgb", "linear"], "linear")? {
            "srgb" => ColorSpace::Srgb,
            _ => ColorSpace::Linear,
        };
        let address = match o.choice("address", &["repeat", "clamp", "mirror"], "repeat")? {
            "clamp" => AddressMode::Clamp,
            "mirror" => AddressMode::Mirror,
            _ => AddressMode::Repeat,
        };
        Ok(Texture(TextureDesc {
            dimension,
            color_space,
            source: source.to_string(),
            address,
        }))
    }
}

impl Node for Texture {
    fn kind(&self) -> &str {
        "texture"
    }
    fn options(&self) -> Options {
        let d = &self.0;
        Options::new()
            .with("source", d.source.as_str())
            .with(
                "dimension",
                if d.dimension == TextureDimension::Cube {
                    "cube"
                } else {
                    "2d"
                },
            )
            .with(
                "color_space",
                if d.color_space == ColorSpace::Srgb {
                    "srgb"
                } else {
                    "linear"
                },
            )
            .with(
                "address",
                match d.address {
                    AddressMode::Repeat => "repeat",
                    AddressMode::Clamp => "clamp",
                    AddressMode::Mirror => "mirror",
                },
            )
    }
    fn signature(&self) -> Signature {
        let ty = match self.0.dimension {
            TextureDimension::D2 => ValueType::Texture2d,
            TextureDimension::Cube => ValueType::TextureCube,
        };
        Signature {
            outputs: vec![OutputSpec::new("texture", ty)],
            resources: vec![ResourceSpec {
                name: "texture",
                texture: self.0.clone(),
            }],
            ..Default::default()
        }
    }
    fn emit(&self, _b: &mut NodeBuilder<'_>) {
        // The output is the binding itself; nothing to compute.
    }
}

/// Arithmetic operators of the `math` node: (name, arity, result is scalar).
const MATH_OPS: &[(&str, usize, bool)] = &[
    ("add", 2, false),
    ("subtract", 2, false),
    ("multiply", 2, false),
    ("divide", 2, false),
    ("min", 2, false),
    ("max", 2, false),
    ("pow", 2, false),
    ("mix", 3, false),
    ("clamp01", 1, false),
    ("one_minus", 1, false),
    ("negate", 1, false),
    ("abs", 1, false),
    ("normalize", 1, false),
    ("length", 1, true),
    ("dot", 2, true),
    ("cross", 2, false),
];

#[derive(Debug, Clone)]
pub struct Math {
    pub op: &'static str,
    pub ty: ValueType,
}

impl Math {
    pub fn new(op: &str, ty: ValueType) -> Result<Self, OptionError> {
        let o = Options::new().with("op", op).with("type", ty.name());
        Self::from_options(&o)
    }
    fn from_options(o: &Options) -> Result<Self, OptionError> {
        o.expect_only(&["op", "type"])?;
        let names: Vec<&'static str> = MATH_OPS.iter().map(|m| m.0).collect();
        let op = o.choice("op", &names, "add")?;
        let ty = vector_type(o, "type", "vec3", &["f32", "vec2", "vec3", "vec4"])?;
        if op == "cross" && ty != ValueType::Vec3 {
            return Err(OptionError::invalid("`cross` needs type vec3"));
        }
        if op == "normalize" && ty != ValueType::Vec3 {
            return Err(OptionError::invalid("`normalize` needs type vec3"));
        }
        if matches!(op, "length" | "dot") && ty == ValueType::F32 {
            return Err(OptionError::invalid(format!("`{op}` needs a vector type")));
        }
        Ok(Math { op, ty })
    }
    fn entry(&self) -> (&'static str, usize, bool) {
        *MATH_OPS
            .iter()
            .find(|m| m.0 == self.op)
            .unwrap_or(&MATH_OPS[0])
    }
}

impl Node for Math {
    fn kind(&self) -> &str {
        "math"
    }
    fn options(&self) -> Options {
        Options::new()
            .with("op", self.op)
            .with("type", self.ty.name())
    }
    fn signature(&self) -> Signature {
        let (_, arity, scalar) = self.entry();
        let zero = crate::types::Value::zero(self.ty).unwrap_or(crate::types::Value::F32(0.0));
        let mut inputs = vec![InputSpec::value("a", zero.clone())];
        if arity >= 2 {
            // The unconnected `b` is the operation's identity, so a half-connected node passes
            // `a` through (and a constant division never divides by zero).
            let one = crate::types::Value::from_floats(
                self.ty,
                &vec![1.0; self.ty.components().unwrap_or(1)],
            );
            let identity = match self.op {
                "multiply" | "divide" | "pow" => one.unwrap_or(zero),
                _ => zero,
            };
            inputs.push(InputSpec::value("b", identity));
        }
        if arity == 3 {
            inputs.push(InputSpec::value("t", crate::types::Value::F32(0.5)));
        }
        let out = if scalar { ValueType::F32 } else { self.ty };
        Signature {
            inputs,
            outputs: vec![OutputSpec::new("out", out)],
            ..Default::default()
        }
    }
    fn emit(&self, b: &mut NodeBuilder<'_>) {
        let (op, arity, _) = self.entry();
        let x = b.input("a");
        // Core's arithmetic keeps a splatted operand scalar and folds the identity defaults.
        let y = if arity >= 2 { b.input("b") } else { x.clone() };
        let out = match op {
            "add" => &x + &y,
            "subtract" => &x - &y,
            "multiply" => &x * &y,
            "divide" => &x / &y,
            "min" => x.min(&y),
            "max" => x.max(&y),
            "pow" => x.pow(&y),
            "mix" => {
                let t = b.input("t");
                x.mix(&y, &t)
            }
            "clamp01" => x.clamp(&Expr::f32(0.0), &Expr::f32(1.0)),
            "one_minus" => 1.0 - &x,
            "negate" => -&x,
            "abs" => x.abs(),
            "normalize" => b.safe_normalize("normalized", x),
            "length" => x.length(),
            "dot" => x.dot(&y),
            _ => x.cross(&y),
        };
        b.output("out", out);
    }
}

#[derive(Debug, Clone)]
pub struct Swizzle {
    pub from: ValueType,
    pub components: String,
}

impl Swizzle {
    pub fn new(from: ValueType, components: &str) -> Result<Self, OptionError> {
        Self::from_options(
            &Options::new()
                .with("from", from.name())
                .with("components", components),
        )
    }
    fn from_options(o: &Options) -> Result<Self, OptionError> {
        o.expect_only(&["from", "components"])?;
        let from = vector_type(o, "from", "vec4", &["vec2", "vec3", "vec4"])?;
        let components = o.required_text("components", "1-4 of xyzw/rgba")?;
        let n = from.components().unwrap_or(0);
        let valid = |c: char| {
            let i = "xyzw".find(c).or_else(|| "rgba".find(c));
            i.is_some_and(|i| i < n)
        };
        if components.is_empty()
            || components.len() > 4
            || !components.chars().all(valid)
            || !is_safe_suffix(components)
        {
            return Err(OptionError::invalid(format!(
                "`{components}` is not a swizzle of {from} (use 1-4 of xyzw/rgba)"
            )));
        }
        Ok(Swizzle {
            from,
            components: components.to_string(),
        })
    }
}

impl Node for Swizzle {
    fn kind(&self) -> &str {
        "swizzle"
    }
    fn options(&self) -> Options {
        Options::new()
            .with("from", self.from.name())
            .with("components", self.components.as_str())
    }
    fn signature(&self) -> Signature {
        let out = ValueType::float_vector(self.components.len()).unwrap_or(ValueType::F32);
        Signature {
            inputs: vec![InputSpec::required("in", self.from)],
            outputs: vec![OutputSpec::new("out", out)],
            ..Default::default()
        }
    }
    fn emit(&self, b: &mut NodeBuilder<'_>) {
        let v = b.input("in");
        b.output("out", v.swizzle(&self.components));
    }
}

const COMPONENTS: [&str; 4] = ["x", "y", "z", "w"];

#[derive(Debug, Clone)]
pub struct Combine(pub ValueType);

impl Combine {
    fn from_options(o: &Options) -> Result<Self, OptionError> {
        o.expect_only(&["type"])?;
        Ok(Combine(vector_type(
            o,
            "type",
            "vec3",
            &["vec2", "vec3", "vec4"],
        )?))
    }
}

impl Node for Combine {
    fn kind(&self) -> &str {
        "combine"
    }
    fn options(&self) -> Options {
        Options::new().with("type", self.0.name())
    }
    fn signature(&self) -> Signature {
        let n = self.0.components().unwrap_or(3);
        Signature {
            inputs: COMPONENTS[..n]
                .iter()
                .map(|c| InputSpec::value(c, crate::types::Value::F32(0.0)))
                .collect(),
            outputs: vec![OutputSpec::new("out", self.0)],
            ..Default::default()
        }
    }
    fn emit(&self, b: &mut NodeBuilder<'_>) {
        let n = self.0.components().unwrap_or(3);
        let args: Vec<Expr> = COMPONENTS[..n].iter().map(|c| b.input(c)).collect();
        b.output("out", Expr::construct(Ty::from(self.0), &args));
    }
}

#[derive(Debug, Clone)]
pub struct Split(pub ValueType);

impl Split {
    fn from_options(o: &Options) -> Result<Self, OptionError> {
        o.expect_only(&["type"])?;
        Ok(Split(vector_type(
            o,
            "type",
            "vec3",
            &["vec2", "vec3", "vec4"],
        )?))
    }
}

impl Node for Split {
    fn kind(&self) -> &str {
        "split"
    }
    fn options(&self) -> Options {
        Options::new().with("type", self.0.name())
    }
    fn signature(&self) -> Signature {
        let n = self.0.components().unwrap_or(3);
        Signature {
            inputs: vec![InputSpec::required("in", self.0)],
            outputs: COMPONENTS[..n]
                .iter()
                .map(|c| OutputSpec::new(c, ValueType::F32))
                .collect(),
            ..Default::default()
        }
    }
    fn emit(&self, b: &mut NodeBuilder<'_>) {
        let n = self.0.components().unwrap_or(3);
        let input = b.input("in");
        let v = b.bind("in", input);
        for c in &COMPONENTS[..n] {
            b.output(c, v.swizzle(c));
        }
    }
}
