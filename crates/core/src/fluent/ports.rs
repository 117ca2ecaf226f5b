//! Ports declared once: [`node_ports!`](crate::node_ports) turns one declaration into a node
//! kind's [`Signature`] (what the linker, the RON loader and the emitter read) and its typed
//! handle (what Rust code composes with), so the two cannot drift apart. Core's techniques and
//! third-party nodes use it the same way.

use super::{Feed, MaterialBuilder, Origin, WgslType, Wire};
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
    /// The signature the declaration describes (a `Node::signature` returns it).
    fn declared_signature(&self) -> Signature;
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
    /// The uniform type, given the declared default (an array's length is the default's).
    fn param_type(default: &ParamValue) -> ParamType;
}

/// `array<vec4<f32>, N>` parameter, `N` from the length of the declared default.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Vec4Array {}

impl ParamKind for f32 {
    fn param_type(_: &ParamValue) -> ParamType {
        ParamType::Value(ValueType::F32)
    }
}
impl ParamKind for [f32; 2] {
    fn param_type(_: &ParamValue) -> ParamType {
        ParamType::Value(ValueType::Vec2)
    }
}
impl ParamKind for [f32; 3] {
    fn param_type(_: &ParamValue) -> ParamType {
        ParamType::Value(ValueType::Vec3)
    }
}
impl ParamKind for [f32; 4] {
    fn param_type(_: &ParamValue) -> ParamType {
        ParamType::Value(ValueType::Vec4)
    }
}
impl ParamKind for [[f32; 3]; 3] {
    fn param_type(_: &ParamValue) -> ParamType {
        ParamType::Value(ValueType::Mat3)
    }
}
impl ParamKind for Vec4Array {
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

/// Declares a node kind's ports once: generates [`TypedNode`] for the type (its
/// [`Signature`], in declaration order) and a typed handle struct with a method per input and
/// parameter and a public field per output. The kind's `Node::signature` returns
/// `TypedNode::declared_signature(self)`.
///
/// ```
/// use shadeloom_core::fluent::{MaterialBuilder, TypedNode, Vec3};
/// use shadeloom_core::{Builtin, Node, NodeBuilder, Signature};
///
/// /// Brightens a color towards white by `amount`.
/// #[derive(Debug, Clone, Copy)]
/// pub struct Brighten {
///     pub with_mask: bool,
/// }
///
/// shadeloom_core::node_ports! {
///     /// The typed handle of [`Brighten`].
///     pub struct BrightenNode for Brighten as |node| {
///         inputs {
///             /// The color to brighten.
///             color: Vec3;
///             /// Where to brighten (only with `with_mask`).
///             mask: f32 = 1.0, when node.with_mask;
///         }
///         outputs {
///             color: Vec3;
///         }
///         params {
///             amount: f32 = 0.25;
///         }
///     }
/// }
///
/// impl Node for Brighten {
///     fn kind(&self) -> &str { "brighten" }
///     fn signature(&self) -> Signature { self.declared_signature() }
///     fn emit(&self, b: &mut NodeBuilder<'_>) {
///         let (c, a) = (b.input("color"), b.param("amount"));
///         b.output("color", c.mix(&shadeloom_core::Expr::vec3(1.0, 1.0, 1.0), &a));
///     }
/// }
///
/// let m = MaterialBuilder::new("bright");
/// let lit = m.node(Brighten { with_mask: false }).color(m.uniform([0.2, 0.3, 0.4])).amount(0.5);
/// m.color(lit.color);
/// let graph = m.finish().unwrap();
/// shadeloom_core::compile(&graph, &Default::default()).unwrap();
/// ```
///
/// Grammar, each part optional but in this order: `inputs { name: Type [= default] [, when
/// condition] [, ty value_type]; ... }` (Type: `f32`, `Vec2`, `Vec3`, `Vec4`, `Mat3`,
/// `Texture2d`, `TextureCube`, or a port type of the node's crate that some wires
/// [`Feed`]; no default = required; default: a [`Builtin`], a [`Value`], an `f32` or an
/// [`InputDefault`], see [`IntoDefault`]; `ty` sets a [`ValueType`] that depends on the
/// options, e.g. a cube or 2D map); `outputs { name: Type [, when condition]; ... }` (Type
/// may be [`UnitVec3`](super::UnitVec3)); `params { name: Kind = default [, domain expr] [,
/// when condition]; ... }` (Kind: see [`ParamKind`]); then `resources: expr;` and `builtins:
/// expr;` (`Vec`s, as in [`Signature`]). Conditions, defaults and types may read the node
/// through the name given after `as |...|`. A port whose condition is false is not in the
/// signature; its handle method remains and the linker reports its use with the node's id.
/// Handle methods `named`, `with` and `slot` are reserved.
///
/// Ports per light: after `inputs`, `per_light_inputs(i < count) { name: Type [= default]
/// [, key value]; ... }`, and after `outputs`, `per_light_outputs(i < count) { name: Type
/// [, when condition]; ... }`. For each light index `i` (a `u8`, which defaults may read, e.g.
/// `Builtin::LightDir(i)`) below `count` (at most [`MAX_LIGHTS`](crate::signature::MAX_LIGHTS))
/// each entry in turn adds port `name{i}` ([`per_light_names!`](crate::per_light_names)):
/// `light0, light_color0, light1, light_color1, ..`. The handle connects an input with
/// `.name(i, source)` (an index past `count` names a port the linker reports) and holds an
/// output in the field `name[i]`, one wire per index up to `MAX_LIGHTS`.
///
/// ```
/// use shadeloom_core::fluent::{MaterialBuilder, TypedNode, Vec3};
/// use shadeloom_core::{Builtin, Node, NodeBuilder, Signature};
///
/// /// Sums the first `lights` light colors.
/// #[derive(Debug, Clone, Copy)]
/// pub struct LightSum {
///     pub lights: u8,
/// }
///
/// shadeloom_core::node_ports! {
///     pub struct LightSumNode for LightSum as |node| {
///         per_light_inputs(i < node.lights) {
///             light_color: Vec3 = Builtin::LightColor(i);
///         }
///         outputs {
///             sum: Vec3;
///         }
///     }
/// }
///
/// impl Node for LightSum {
///     fn kind(&self) -> &str { "light-sum" }
///     fn signature(&self) -> Signature { self.declared_signature() }
///     fn emit(&self, b: &mut NodeBuilder<'_>) {
///         const COLORS: [&str; 4] = shadeloom_core::per_light_names!(light_color);
///         let mut sum = b.input(COLORS[0]);
///         for name in &COLORS[1..usize::from(self.lights)] {
///             sum = sum + b.input(name);
///         }
///         b.output("sum", sum);
///     }
/// }
///
/// let names: Vec<_> = LightSum { lights: 2 }.declared_signature().inputs.iter().map(|i| i.name).collect();
/// assert_eq!(names, ["light_color0", "light_color1"]);
/// let m = MaterialBuilder::new("sum");
/// let sum = m.node(LightSum { lights: 2 }).light_color(1, m.uniform([0.5, 0.5, 0.5]));
/// m.color(sum.sum);
/// shadeloom_core::compile(&m.finish().unwrap(), &Default::default()).unwrap();
/// ```
#[macro_export]
macro_rules! node_ports {
    (
        $(#[$meta:meta])*
        $vis:vis struct $handle:ident for $node:ty as |$this:ident| {
            $(inputs {
                $( $(#[$imeta:meta])* $iname:ident : $ity:ty $(= $idefault:expr)? $(, $ikey:ident $ival:expr)* ; )*
            })?
            $(per_light_inputs($liindex:ident < $licount:expr) {
                $( $(#[$limeta:meta])* $liname:ident : $lity:ty $(= $lidefault:expr)? $(, $likey:ident $lival:expr)* ; )*
            })?
            $(outputs {
                $( $(#[$ometa:meta])* $oname:ident : $oty:ty $(, $okey:ident $oval:expr)* ; )*
            })?
            $(per_light_outputs($loindex:ident < $locount:expr) {
                $( $(#[$lometa:meta])* $loname:ident : $loty:ty $(, $lokey:ident $loval:expr)* ; )*
            })?
            $(params {
                $( $(#[$pmeta:meta])* $pname:ident : $pty:ty = $pdefault:expr $(, $pkey:ident $pval:expr)* ; )*
            })?
            $(resources: $resources:expr;)?
            $(builtins: $builtins:expr;)?
        }
    ) => {
        $(#[$meta])*
        #[derive(Debug, Clone)]
        $vis struct $handle<'m> {
            slot: $crate::fluent::NodeSlot<'m, $node>,
            $($(
                $(#[$ometa])*
                pub $oname: $crate::fluent::Wire<'m, <$oty as $crate::fluent::PortType>::Value>,
            )*)?
            $($(
                $(#[$lometa])*
                #[doc = ::core::concat!(
                    "Outputs `", ::core::stringify!($loname), "0`.. by light index."
                )]
                pub $loname: [
                    $crate::fluent::Wire<'m, <$loty as $crate::fluent::PortType>::Value>;
                    $crate::signature::MAX_LIGHTS as usize
                ],
            )*)?
        }

        impl $crate::fluent::TypedNode for $node {
            type Handle<'m> = $handle<'m>;
            #[allow(unused_mut, unused_variables, clippy::vec_init_then_push)]
            fn declared_signature(&self) -> $crate::Signature {
                let $this = self;
                let mut inputs = ::std::vec::Vec::new();
                $($(
                    $crate::__fluent_push!(inputs, $crate::InputSpec {
                        name: ::core::stringify!($iname),
                        ty: <$ity as $crate::fluent::PortType>::TYPE,
                        default: $crate::__fluent_default!($($idefault)?),
                    }, true $(, $ikey $ival)*);
                )*)?
                $($crate::__fluent_per_light!(inputs, $liindex < $licount, $([$crate::InputSpec {
                    name: $crate::per_light_names!($liname)[usize::from($liindex)],
                    ty: <$lity as $crate::fluent::PortType>::TYPE,
                    default: $crate::__fluent_default!($($lidefault)?),
                }] $($likey $lival),*;)*);)?
                let mut outputs = ::std::vec::Vec::new();
                $($(
                    $crate::__fluent_push!(outputs, $crate::OutputSpec {
                        name: ::core::stringify!($oname),
                        ty: <$oty as $crate::fluent::PortType>::TYPE,
                        unit: <$oty as $crate::fluent::PortType>::UNIT,
                    }, true $(, $okey $oval)*);
                )*)?
                $($crate::__fluent_per_light!(outputs, $loindex < $locount, $([$crate::OutputSpec {
                    name: $crate::per_light_names!($loname)[usize::from($loindex)],
                    ty: <$loty as $crate::fluent::PortType>::TYPE,
                    unit: <$loty as $crate::fluent::PortType>::UNIT,
                }] $($lokey $loval),*;)*);)?
                let mut params = ::std::vec::Vec::new();
                $($(
                    let default = $crate::ParamValue::from($pdefault);
                    $crate::__fluent_push!(params, $crate::ParamSpec {
                        name: ::core::stringify!($pname),
                        ty: <$pty as $crate::fluent::ParamKind>::param_type(&default),
                        default,
                        domain: $crate::ParamDomain::Any,
                    }, true $(, $pkey $pval)*);
                )*)?
                $crate::Signature {
                    inputs,
                    outputs,
                    params,
                    resources: $crate::__fluent_or_empty!($($resources)?),
                    builtins: $crate::__fluent_or_empty!($($builtins)?),
                }
            }
            fn handle(slot: $crate::fluent::NodeSlot<'_, Self>) -> $handle<'_> {
                $handle {
                    $($( $oname: slot.output(::core::stringify!($oname)), )*)?
                    $($(
                        $loname: {
                            let names = $crate::per_light_names!($loname);
                            ::core::array::from_fn(|index| slot.output(names[index]))
                        },
                    )*)?
                    slot,
                }
            }
        }

        #[allow(dead_code)]
        impl<'m> $handle<'m> {
            $($(
                $(#[$imeta])*
                #[doc = ::core::concat!("Connects input `", ::core::stringify!($iname), "`.")]
                pub fn $iname(
                    self,
                    source: impl $crate::fluent::Feed<'m, $ity>,
                ) -> Self {
                    self.slot.connect(::core::stringify!($iname), source);
                    self
                }
            )*)?
            $($(
                $(#[$limeta])*
                #[doc = ::core::concat!(
                    "Connects input `", ::core::stringify!($liname), "<index>` (`",
                    ::core::stringify!($liname), "0`..)."
                )]
                pub fn $liname(
                    self,
                    index: u8,
                    source: impl $crate::fluent::Feed<'m, $lity>,
                ) -> Self {
                    // An index past the node's lights names no port: the linker reports it.
                    let port = ::std::format!("{}{index}", ::core::stringify!($liname));
                    self.slot.connect(&port, source);
                    self
                }
            )*)?
            $($(
                $(#[$pmeta])*
                #[doc = ::core::concat!("Sets parameter `", ::core::stringify!($pname), "`.")]
                pub fn $pname(self, value: impl $crate::fluent::ParamArg<$pty>) -> Self {
                    self.slot.set_param(
                        ::core::stringify!($pname),
                        $crate::fluent::ParamArg::param_value(value),
                    );
                    self
                }
            )*)?
            /// Gives the node an id (errors and the reflection name it).
            pub fn named(self, id: &str) -> Self {
                self.slot.rename(id);
                self
            }
            /// Changes the node's options (`|n| n.with_lod(...)`); connections and parameters stay.
            pub fn with(mut self, f: impl FnOnce($node) -> $node) -> Self {
                self.slot.replace(f);
                self
            }
            /// The node in the builder's graph.
            pub fn slot(&self) -> &$crate::fluent::NodeSlot<'m, $node> {
                &self.slot
            }
        }
    };
}

#[doc(hidden)]
#[macro_export]
macro_rules! __fluent_default {
    () => {
        $crate::InputDefault::Required
    };
    ($e:expr) => {
        $crate::fluent::IntoDefault::into_default($e)
    };
}

#[doc(hidden)]
#[macro_export]
macro_rules! __fluent_or_empty {
    () => {
        ::std::vec::Vec::new()
    };
    ($e:expr) => {
        $e
    };
}

/// Pushes `spec` onto `list` unless `include` or a `when` key says otherwise, after the keys.
#[doc(hidden)]
#[macro_export]
macro_rules! __fluent_push {
    ($list:ident, $spec:expr, $include:expr $(, $key:ident $val:expr)*) => {{
        let mut spec = $spec;
        let mut include = $include;
        $( $crate::__fluent_key!(spec, include, $key $val); )*
        if include {
            $list.push(spec);
        }
    }};
}

/// For each light `index < count`, pushes each spec (which may read `index`) as
/// [`__fluent_push!`] does.
#[doc(hidden)]
#[macro_export]
macro_rules! __fluent_per_light {
    ($list:ident, $index:ident < $count:expr, $([$spec:expr] $($key:ident $val:expr),*;)*) => {
        for $index in 0..u8::min($count, $crate::signature::MAX_LIGHTS) {
            $( $crate::__fluent_push!($list, $spec, true $(, $key $val)*); )*
        }
    };
}

#[doc(hidden)]
#[macro_export]
macro_rules! __fluent_key {
    ($spec:ident, $include:ident, when $e:expr) => {
        $include = $include && $e;
    };
    ($spec:ident, $include:ident, domain $e:expr) => {
        $spec.domain = $e;
    };
    ($spec:ident, $include:ident, ty $e:expr) => {
        $spec.ty = $e;
    };
}

/// The port names `name0`, `name1`, .. of a per-light port `name`, one per light the frame
/// block holds (`[&str; MAX_LIGHTS]`): the one home of those names, for
/// [`node_ports!`](crate::node_ports)'s `per_light_*` sections and the nodes that read the
/// ports back (`b.input(LIGHTS[i])`).
///
/// ```
/// const LIGHTS: [&str; 4] = shadeloom_core::per_light_names!(light_color);
/// assert_eq!(LIGHTS, ["light_color0", "light_color1", "light_color2", "light_color3"]);
/// ```
#[macro_export]
macro_rules! per_light_names {
    ($name:ident) => {{
        // Sized by MAX_LIGHTS: a change of it fails to compile here until the list follows.
        const NAMES: [&str; $crate::signature::MAX_LIGHTS as usize] = [
            ::core::concat!(::core::stringify!($name), "0"),
            ::core::concat!(::core::stringify!($name), "1"),
            ::core::concat!(::core::stringify!($name), "2"),
            ::core::concat!(::core::stringify!($name), "3"),
        ];
        NAMES
    }};
}
