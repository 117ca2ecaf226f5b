//! Core's generic nodes, registered by [`Registry::with_std`](crate::Registry::with_std):
//! `geometry` (a builtin as a node), `uniform` (a named material parameter), `texture` (a
//! texture binding with its sampler), `math`, `swizzle`, `combine` and `split`. None of them
//! knows any lighting technique.

use crate::builder::{Dynamic, Expr, NodeBuilder, OutPort, Ty};
use crate::declare::{DeclaredNode, port_docs_of};
use crate::ident::is_safe_suffix;
use crate::node::Node;
use crate::registry::Registry;
use crate::signature::{
    AddressMode, Builtin, ColorSpace, InputSpec, OptionError, Options, OutputSpec, ParamSpec,
    ResourceSpec, Signature, TextureDesc, TextureDimension,
};
use crate::types::{ParamType, ParamValue, Value, ValueType};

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
    r.register_declared::<Geometry>();
    r.register_declared::<Uniform>();
    r.register_declared::<Texture>();
    r.register_declared::<Math>();
    r.register_declared::<Swizzle>();
    r.register_declared::<Combine>();
    r.register_declared::<Split>();
    crate::visualize::register(r);
    crate::heatmap::register(r);
}

/// The typed names of the std nodes' ports (their types follow the options).
mod port {
    use crate::builder::{Dynamic, InPort, OutPort, ParamPort};
    pub const IN: InPort<Dynamic> = InPort::new("in");
    pub const OUT: OutPort<Dynamic> = OutPort::new("out");
    pub const A: InPort<Dynamic> = InPort::new("a");
    pub const B: InPort<Dynamic> = InPort::new("b");
    pub const T: InPort<f32> = InPort::new("t");
    pub const VALUE: OutPort<Dynamic> = OutPort::new("value");
    pub const VALUE_PARAM: ParamPort<Dynamic> = ParamPort::new("value");
    /// `combine`'s inputs and `split`'s outputs, by component.
    pub const COMPONENT_INPUTS: [InPort<f32>; 4] = InPort::each(super::COMPONENTS);
    pub const COMPONENT_OUTPUTS: [OutPort<f32>; 4] = OutPort::each(super::COMPONENTS);
}

/// A builtin as a node.
#[derive(Debug, Clone)]
pub struct Geometry {
    pub attribute: Builtin,
}

crate::node_kind! {
    Geometry {
        kind: "geometry";
        description: "A pipeline builtin as a node: output `out` is input `in`, which the builtin feeds.";
        ports: port_docs_of(&Geometry { attribute: Builtin::NORMAL }.signature());
        options {
            /// position, normal, tangent, uv0, uv1, color, occlusion, view_dir,
            /// camera_position, light_dirN, light_colorN, view_rotation.
            attribute: Builtin, what "a builtin's name";
        }
    }
}

impl Node for Geometry {
    crate::declared_node!();
    fn signature(&self) -> Signature {
        Signature {
            inputs: vec![InputSpec::builtin(port::IN.name(), self.attribute)],
            outputs: vec![OutputSpec::new(port::OUT.name(), self.attribute.ty())],
            ..Default::default()
        }
    }
    fn emit(&self, b: &mut NodeBuilder<'_>) {
        let v = b.input(port::IN);
        b.output(port::OUT, v);
    }
}

/// The value types a `uniform` may hold (a uniform block holds no bool).
const UNIFORM_TYPES: &[ValueType] = &[
    ValueType::F32,
    ValueType::Vec2,
    ValueType::Vec3,
    ValueType::Vec4,
    ValueType::Mat3,
];

/// A named material parameter.
#[derive(Debug, Clone)]
pub struct Uniform {
    pub ty: ValueType,
    pub default: ParamValue,
}

crate::node_kind! {
    Uniform {
        kind: "uniform";
        description: "A named run-time value read from the material uniform block (output `value`, parameter `value`, zero by default).";
        ports: port_docs_of(&Uniform::new(ValueType::F32, 0.0).signature());
        options as UniformOptions {
            ty: ValueType = ValueType::F32, key "type", allowed UNIFORM_TYPES;
        }
    }
}

impl TryFrom<UniformOptions> for Uniform {
    type Error = OptionError;
    fn try_from(o: UniformOptions) -> Result<Self, OptionError> {
        let zero = Value::zero(o.ty).map(|v| v.to_floats()).unwrap_or_default();
        Ok(Uniform::new(o.ty, zero))
    }
}

impl From<&Uniform> for UniformOptions {
    fn from(u: &Uniform) -> Self {
        UniformOptions { ty: u.ty }
    }
}

impl Uniform {
    pub fn new(ty: ValueType, default: impl Into<ParamValue>) -> Self {
        Uniform {
            ty,
            default: default.into(),
        }
    }
}

impl Node for Uniform {
    crate::declared_node!();
    fn signature(&self) -> Signature {
        Signature {
            outputs: vec![OutputSpec::new(port::VALUE.name(), self.ty)],
            params: vec![ParamSpec::new(
                port::VALUE_PARAM.name(),
                ParamType::Value(self.ty),
                self.default.clone(),
            )],
            ..Default::default()
        }
    }
    fn emit(&self, b: &mut NodeBuilder<'_>) {
        let v = b.param(port::VALUE_PARAM);
        b.output(port::VALUE, v);
    }
}

/// A texture binding and its sampler.
#[derive(Debug, Clone)]
pub struct Texture(pub TextureDesc);

crate::node_kind! {
    Texture {
        kind: "texture";
        description: "A texture binding plus its sampler; output `texture` (texture_2d or texture_cube, as `dimension` says).";
        ports: port_docs_of(&Texture::new("", TextureDimension::D2, ColorSpace::Linear).signature());
        options as TextureOptions {
            /// The image file, or a generated image or scene texture by @role.
            source: String, what "a path or @role";
            dimension: TextureDimension = TextureDimension::D2;
            color_space: ColorSpace = ColorSpace::Linear;
            address: AddressMode = AddressMode::Repeat;
        }
    }
}

impl TryFrom<TextureOptions> for Texture {
    type Error = OptionError;
    fn try_from(o: TextureOptions) -> Result<Self, OptionError> {
        Ok(Texture(TextureDesc {
            dimension: o.dimension,
            color_space: o.color_space,
            source: o.source,
            address: o.address,
        }))
    }
}

impl From<&Texture> for TextureOptions {
    fn from(t: &Texture) -> Self {
        let d = &t.0;
        TextureOptions {
            source: d.source.clone(),
            dimension: d.dimension,
            color_space: d.color_space,
            address: d.address,
        }
    }
}

impl Texture {
    pub fn new(source: &str, dimension: TextureDimension, color_space: ColorSpace) -> Self {
        Texture(TextureDesc {
            dimension,
            color_space,
            source: source.to_string(),
            address: AddressMode::Repeat,
        })
    }
}

/// The one port of `texture`: the binding, an output and the resource it names.
const TEXTURE: OutPort<Dynamic> = OutPort::new("texture");

impl Node for Texture {
    crate::declared_node!();
    fn signature(&self) -> Signature {
        let ty = match self.0.dimension {
            TextureDimension::D2 => ValueType::Texture2d,
            TextureDimension::Cube => ValueType::TextureCube,
        };
        Signature {
            outputs: vec![OutputSpec::new(TEXTURE.name(), ty)],
            resources: vec![ResourceSpec {
                name: TEXTURE.name(),
                texture: self.0.clone(),
            }],
            ..Default::default()
        }
    }
    fn emit(&self, _b: &mut NodeBuilder<'_>) {
        // The output is the binding itself; nothing to compute.
    }
}

crate::option_enum! {
    /// Arithmetic operators of the `math` node.
    pub enum MathOp {
        Add = "add",
        Subtract = "subtract",
        Multiply = "multiply",
        Divide = "divide",
        Min = "min",
        Max = "max",
        Pow = "pow",
        Mix = "mix",
        Clamp01 = "clamp01",
        OneMinus = "one_minus",
        Negate = "negate",
        Abs = "abs",
        Normalize = "normalize",
        Length = "length",
        Dot = "dot",
        Cross = "cross",
    }
}

impl MathOp {
    /// Number of operands: `a`, then `b`, then `t`.
    pub fn arity(self) -> usize {
        match self {
            MathOp::Mix => 3,
            MathOp::Clamp01
            | MathOp::OneMinus
            | MathOp::Negate
            | MathOp::Abs
            | MathOp::Normalize
            | MathOp::Length => 1,
            _ => 2,
        }
    }
    /// Whether the result is an `f32` whatever the operands' type.
    pub fn is_scalar(self) -> bool {
        matches!(self, MathOp::Length | MathOp::Dot)
    }
}

/// The operand types of `math`.
const MATH_TYPES: &[ValueType] = &[
    ValueType::F32,
    ValueType::Vec2,
    ValueType::Vec3,
    ValueType::Vec4,
];

#[derive(Debug, Clone)]
pub struct Math {
    pub op: MathOp,
    pub ty: ValueType,
}

crate::node_kind! {
    Math {
        kind: "math";
        description: "Component-wise arithmetic on inputs `a`, `b` (binary ops) and `t` (mix); output `out` (f32 for length and dot). An unconnected `b` is the operation's identity.";
        check: Math::check;
        ports: port_docs_of(&Math { op: MathOp::Mix, ty: ValueType::Vec3 }.signature());
        options {
            op: MathOp = MathOp::Add;
            ty: ValueType = ValueType::Vec3, key "type", allowed MATH_TYPES;
        }
    }
}

impl Math {
    pub fn new(op: &str, ty: ValueType) -> Result<Self, OptionError> {
        let o = Options::new().with("op", op).with("type", ty.name());
        Self::from_options(&o)
    }
    /// The operator's constraints on the type.
    fn check(&self) -> Result<(), OptionError> {
        match self.op {
            MathOp::Cross if self.ty != ValueType::Vec3 => {
                Err(OptionError::invalid("`cross` needs type vec3"))
            }
            MathOp::Normalize if self.ty != ValueType::Vec3 => {
                Err(OptionError::invalid("`normalize` needs type vec3"))
            }
            MathOp::Length | MathOp::Dot if self.ty == ValueType::F32 => Err(OptionError::invalid(
                format!("`{}` needs a vector type", self.op.name()),
            )),
            _ => Ok(()),
        }
    }
}

impl Node for Math {
    crate::declared_node!();
    fn signature(&self) -> Signature {
        let zero = Value::zero(self.ty).unwrap_or(Value::F32(0.0));
        let mut inputs = vec![InputSpec::value(port::A.name(), zero.clone())];
        if self.op.arity() >= 2 {
            // The unconnected `b` is the operation's identity, so a half-connected node passes
            // `a` through (and a constant division never divides by zero).
            let one = Value::from_floats(self.ty, &vec![1.0; self.ty.components().unwrap_or(1)]);
            let identity = match self.op {
                MathOp::Multiply | MathOp::Divide | MathOp::Pow => one.unwrap_or(zero),
                _ => zero,
            };
            inputs.push(InputSpec::value(port::B.name(), identity));
        }
        if self.op.arity() == 3 {
            inputs.push(InputSpec::value(port::T.name(), Value::F32(0.5)));
        }
        let out = if self.op.is_scalar() {
            ValueType::F32
        } else {
            self.ty
        };
        Signature {
            inputs,
            outputs: vec![OutputSpec::new(port::OUT.name(), out)],
            ..Default::default()
        }
    }
    fn emit(&self, b: &mut NodeBuilder<'_>) {
        let x = b.input(port::A);
        // Core's arithmetic keeps a splatted operand scalar and folds the identity defaults.
        let y = if self.op.arity() >= 2 {
            b.input(port::B)
        } else {
            x.clone()
        };
        let out = match self.op {
            MathOp::Add => &x + &y,
            MathOp::Subtract => &x - &y,
            MathOp::Multiply => &x * &y,
            MathOp::Divide => &x / &y,
            MathOp::Min => x.min(&y),
            MathOp::Max => x.max(&y),
            MathOp::Pow => x.pow(&y),
            MathOp::Mix => {
                let t = b.input(port::T);
                x.mix(&y, &t)
            }
            MathOp::Clamp01 => x.clamp(&Expr::f32(0.0), &Expr::f32(1.0)),
            MathOp::OneMinus => 1.0 - &x,
            MathOp::Negate => -&x,
            MathOp::Abs => x.abs(),
            MathOp::Normalize => b.safe_normalize("normalized", x),
            MathOp::Length => x.length(),
            MathOp::Dot => x.dot(&y),
            MathOp::Cross => x.cross(&y),
        };
        b.output(port::OUT, out);
    }
}

/// The vector types `swizzle`, `combine` and `split` take.
const VECTOR_TYPES: &[ValueType] = &[ValueType::Vec2, ValueType::Vec3, ValueType::Vec4];

#[derive(Debug, Clone)]
pub struct Swizzle {
    pub from: ValueType,
    pub components: String,
}

crate::node_kind! {
    Swizzle {
        kind: "swizzle";
        description: "Selects components of input `in` into output `out`: the only way to narrow a vector.";
        check: Swizzle::check;
        ports: port_docs_of(&Swizzle { from: ValueType::Vec4, components: "xyz".into() }.signature());
        options {
            from: ValueType = ValueType::Vec4, allowed VECTOR_TYPES;
            /// e.g. "xyz".
            components: String, what "1-4 of xyzw/rgba";
        }
    }
}

impl Swizzle {
    pub fn new(from: ValueType, components: &str) -> Result<Self, OptionError> {
        Self::from_options(
            &Options::new()
                .with("from", from.name())
                .with("components", components),
        )
    }
    fn check(&self) -> Result<(), OptionError> {
        let components = self.components.as_str();
        let n = self.from.components().unwrap_or(0);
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
                "`{components}` is not a swizzle of {} (use 1-4 of xyzw/rgba)",
                self.from
            )));
        }
        Ok(())
    }
}

impl Node for Swizzle {
    crate::declared_node!();
    fn signature(&self) -> Signature {
        let out = ValueType::float_vector(self.components.len()).unwrap_or(ValueType::F32);
        Signature {
            inputs: vec![InputSpec::required(port::IN.name(), self.from)],
            outputs: vec![OutputSpec::new(port::OUT.name(), out)],
            ..Default::default()
        }
    }
    fn emit(&self, b: &mut NodeBuilder<'_>) {
        let v = b.input(port::IN);
        b.output(port::OUT, v.swizzle(&self.components));
    }
}

const COMPONENTS: [&str; 4] = ["x", "y", "z", "w"];

#[derive(Debug, Clone)]
pub struct Combine {
    pub ty: ValueType,
}

crate::node_kind! {
    Combine {
        kind: "combine";
        description: "Builds a vector from f32 inputs `x`, `y`, `z`, `w` (as many as it has components); output `out`.";
        ports: port_docs_of(&Combine { ty: ValueType::Vec3 }.signature());
        options {
            ty: ValueType = ValueType::Vec3, key "type", allowed VECTOR_TYPES;
        }
    }
}

impl Node for Combine {
    crate::declared_node!();
    fn signature(&self) -> Signature {
        let n = self.ty.components().unwrap_or(3);
        Signature {
            inputs: port::COMPONENT_INPUTS[..n]
                .iter()
                .map(|c| InputSpec::value(c.name(), Value::F32(0.0)))
                .collect(),
            outputs: vec![OutputSpec::new(port::OUT.name(), self.ty)],
            ..Default::default()
        }
    }
    fn emit(&self, b: &mut NodeBuilder<'_>) {
        let n = self.ty.components().unwrap_or(3);
        let args: Vec<Expr> = port::COMPONENT_INPUTS[..n]
            .iter()
            .map(|c| b.input(*c))
            .collect();
        b.output(port::OUT, Expr::construct(Ty::from(self.ty), &args));
    }
}

#[derive(Debug, Clone)]
pub struct Split {
    pub ty: ValueType,
}

crate::node_kind! {
    Split {
        kind: "split";
        description: "Splits a vector, input `in`, into f32 outputs `x`, `y`, `z`, `w` (as many as it has components).";
        ports: port_docs_of(&Split { ty: ValueType::Vec3 }.signature());
        options {
            ty: ValueType = ValueType::Vec3, key "type", allowed VECTOR_TYPES;
        }
    }
}

impl Node for Split {
    crate::declared_node!();
    fn signature(&self) -> Signature {
        let n = self.ty.components().unwrap_or(3);
        Signature {
            inputs: vec![InputSpec::required(port::IN.name(), self.ty)],
            outputs: port::COMPONENT_OUTPUTS[..n]
                .iter()
                .map(|c| OutputSpec::new(c.name(), ValueType::F32))
                .collect(),
            ..Default::default()
        }
    }
    fn emit(&self, b: &mut NodeBuilder<'_>) {
        let n = self.ty.components().unwrap_or(3);
        let input = b.input(port::IN);
        let v = b.bind("in", input);
        for (c, name) in port::COMPONENT_OUTPUTS[..n].iter().zip(COMPONENTS) {
            b.output(*c, v.swizzle(name));
        }
    }
}
