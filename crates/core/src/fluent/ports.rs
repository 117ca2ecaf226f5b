//! Ports declared once: [`node_ports!`](crate::node_ports) turns one declaration into a node
//! kind's [`Signature`] (what the linker, the RON loader and the emitter read), its typed
//! handle (what Rust code composes with) and the typed port names its own code reads, so none
//! of them can drift apart. Core's techniques and third-party nodes use it the same way.

use super::{Feed, MaterialBuilder, Origin, WgslType, Wire};
use crate::declare::PortDoc;
use crate::graph::NodeRef;
use crate::node::Node;
use crate::signature::{Builtin, InputDefault, Signature};
use crate::types::{ParamType, ParamValue, Value, ValueType};
use std::sync::Arc;

/// A node kind whose ports are declared with [`node_ports!`](crate::node_ports): its
/// signature comes from the declaration, and [`MaterialBuilder::node`] gives its typed handle.
pub trait TypedNode: Node + Clone + 'static {
    /// The typed handle: a method per input and parameter, a field per output.
    type Handle<'m>;
    /// One [`InPort`](crate::builder::InPort) field per input (an array per per-light input).
    type Inputs: Copy;
    /// One [`OutPort`](crate::builder::OutPort) field per output.
    type Outputs: Copy;
    /// One [`ParamPort`](crate::builder::ParamPort) field per parameter.
    type Params: Copy;
    /// The node's inputs by name, for its code: `b.input(Self::INPUTS.normal)`.
    const INPUTS: Self::Inputs;
    /// `b.output(Self::OUTPUTS.color, ..)`.
    const OUTPUTS: Self::Outputs;
    /// `b.param(Self::PARAMS.scale)`.
    const PARAMS: Self::Params;
    /// The signature the declaration describes (a `Node::signature` returns it).
    fn declared_signature(&self) -> Signature;
    /// Every declared port, conditional ones included, for the registry description.
    fn port_docs() -> Vec<PortDoc>;
    /// Wraps a node just added to a builder.
    fn handle(slot: NodeSlot<'_, Self>) -> Self::Handle<'_>;
}

/// A node of a [`MaterialBuilder`]'s graph together with its Rust value (the options), as a
/// typed handle holds it.
#[derive(Debug, Clone)]
pub struct NodeSlot<'m, N> {
    m: &'m MaterialBuilder,
    node: NodeRef,
    value: N,
}

impl<'m, N: TypedNode> NodeSlot<'m, N> {
    pub(super) fn new(m: &'m MaterialBuilder, node: NodeRef, value: N) -> Self {
        NodeSlot { m, node, value }
    }
    pub fn material(&self) -> &'m MaterialBuilder {
        self.m
    }
    pub fn node_ref(&self) -> NodeRef {
        self.node
    }
    /// The node's value (its options).
    pub fn value(&self) -> &N {
        &self.value
    }
    /// Connects `source` to input `port`.
    pub fn connect<T>(&self, port: &str, source: impl Feed<'m, T>) {
        let source = source.feed(self.m);
        self.m.graph.borrow_mut().connect(source, self.node, port);
    }
    /// Overrides the default of parameter `name`.
    pub fn set_param(&self, name: &'static str, value: ParamValue) {
        self.m.graph.borrow_mut().set_param(self.node, name, value);
    }
    /// Gives the node the id `id`.
    pub fn rename(&self, id: &str) {
        self.m.rename(self.node, id);
    }
    /// Output `port` as a wire.
    pub fn output<T: WgslType>(&self, port: &'static str) -> Wire<'m, T> {
        Wire::new(
            self.m,
            Origin::Output {
                node: self.node,
                port,
            },
        )
    }
    /// Replaces the node's value (other options); its connections and parameters stay.
    pub fn replace(&mut self, f: impl FnOnce(N) -> N) {
        self.value = f(self.value.clone());
        self.m.graph.borrow_mut().nodes[self.node.index()].node = Arc::new(self.value.clone());
    }
}

/// What an input's default may be written as in [`node_ports!`](crate::node_ports): a
/// [`Builtin`], a constant [`Value`] or `f32`, or an [`InputDefault`].
pub trait IntoDefault {
    fn into_default(self) -> InputDefault;
}
impl IntoDefault for Builtin {
    fn into_default(self) -> InputDefault {
        InputDefault::Builtin(self)
    }
}
impl IntoDefault for Value {
    fn into_default(self) -> InputDefault {
        InputDefault::Value(self)
    }
}
impl IntoDefault for f32 {
    fn into_default(self) -> InputDefault {
        InputDefault::Value(Value::F32(self))
    }
}
impl IntoDefault for InputDefault {
    fn into_default(self) -> InputDefault {
        self
    }
}

/// A parameter's type in [`node_ports!`](crate::node_ports): `f32`, `[f32; 2..=4]`,
/// `[[f32; 3]; 3]` or [`Vec4Array`].
pub trait ParamKind {
    /// The type's name in descriptions.
    const NAME: &'static str;
    /// The uniform type, given the declared default (an array's length is the default's).
    fn param_type(default: &ParamValue) -> ParamType;
}

/// `array<vec4<f32>, N>` parameter, `N` from the length of the declared default.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Vec4Array {}

impl ParamKind for f32 {
    const NAME: &'static str = "f32";
    fn param_type(_: &ParamValue) -> ParamType {
        ParamType::Value(ValueType::F32)
    }
}
impl ParamKind for [f32; 2] {
    const NAME: &'static str = "vec2";
    fn param_type(_: &ParamValue) -> ParamType {
        ParamType::Value(ValueType::Vec2)
    }
}
impl ParamKind for [f32; 3] {
    const NAME: &'static str = "vec3";
    fn param_type(_: &ParamValue) -> ParamType {
        ParamType::Value(ValueType::Vec3)
    }
}
impl ParamKind for [f32; 4] {
    const NAME: &'static str = "vec4";
    fn param_type(_: &ParamValue) -> ParamType {
        ParamType::Value(ValueType::Vec4)
    }
}
impl ParamKind for [[f32; 3]; 3] {
    const NAME: &'static str = "mat3";
    fn param_type(_: &ParamValue) -> ParamType {
        ParamType::Value(ValueType::Mat3)
    }
}
impl ParamKind for Vec4Array {
    const NAME: &'static str = "array<vec4>";
    fn param_type(default: &ParamValue) -> ParamType {
        ParamType::Vec4Array((default.0.len() / 4) as u32)
    }
}

/// A Rust value a parameter of kind `K` may be set to.
#[diagnostic::on_unimplemented(
    message = "`{Self}` is not a value for a `{K}` parameter",
    label = "expected a `{K}`"
)]
pub trait ParamArg<K> {
    fn param_value(self) -> ParamValue;
}
impl ParamArg<f32> for f32 {
    fn param_value(self) -> ParamValue {
        ParamValue(vec![self])
    }
}
impl<const N: usize> ParamArg<[f32; N]> for [f32; N] {
    fn param_value(self) -> ParamValue {
        ParamValue(self.to_vec())
    }
}
impl ParamArg<[[f32; 3]; 3]> for [[f32; 3]; 3] {
    fn param_value(self) -> ParamValue {
        ParamValue(self.iter().flatten().copied().collect())
    }
}
impl<const N: usize> ParamArg<Vec4Array> for [[f32; 4]; N] {
    fn param_value(self) -> ParamValue {
        ParamValue(self.iter().flatten().copied().collect())
    }
}
impl ParamArg<Vec4Array> for &[[f32; 4]] {
    fn param_value(self) -> ParamValue {
        ParamValue(self.iter().flatten().copied().collect())
    }
}
impl ParamArg<Vec4Array> for Vec<[f32; 4]> {
    fn param_value(self) -> ParamValue {
        ParamValue(self.iter().flatten().copied().collect())
    }
}
