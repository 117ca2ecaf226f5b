//! Arithmetic on wires: `std::ops` and methods, each adding the `math`, `swizzle`, `combine`
//! or `split` node a RON file would write. Operand types follow core's conversion rule
//! ([`crate::types::conversion`]): the same type, or an `f32` splatted into the other side's
//! vector; nothing narrows.

use super::{MaterialBuilder, Origin, Vec2, Vec3, Vec4, WgslType, Wire};
use crate::graph::Source;
use crate::std_nodes::{Combine, Split, Swizzle};
use crate::types::{Value, ValueType};
use std::ops::{Add, Div, Mul, Neg, Sub};
use std::sync::Arc;

/// The arithmetic types: `f32`, `Vec2`, `Vec3`, `Vec4`.
pub trait Numeric: WgslType {}
impl Numeric for f32 {}
impl Numeric for Vec2 {}
impl Numeric for Vec3 {}
impl Numeric for Vec4 {}

/// The vector types (`Vec2`, `Vec3`, `Vec4`).
pub trait Vector: Numeric {}
impl Vector for Vec2 {}
impl Vector for Vec3 {}
impl Vector for Vec4 {}

/// The right-hand side of an operation whose left side is a `L`: a wire or a constant of the
/// same type, or an `f32` (wire or constant) on either side of a vector. `Out` is the result.
#[diagnostic::on_unimplemented(
    message = "cannot combine a `{L}` with `{Self}`",
    label = "not a `{L}` (nor an f32, which would splat)",
    note = "operands must have the same type, or one is an f32 splatted into the other's vector; narrow explicitly with .xyz(), .xy(), .x() ..."
)]
pub trait Operand<'m, L> {
    type Out: Numeric;
    fn source(self, m: &'m MaterialBuilder) -> Source;
}

impl<'m, T: Numeric> Operand<'m, T> for Wire<'m, T> {
    type Out = T;
    fn source(self, m: &'m MaterialBuilder) -> Source {
        m.own(self)
    }
}
impl<'m, T: Numeric> Operand<'m, T> for f32 {
    type Out = T;
    fn source(self, _: &'m MaterialBuilder) -> Source {
        Source::Value(Value::F32(self))
    }
}

macro_rules! vector_operands {
    ($($vec:ident [$n:literal];)*) => {$(
        impl<'m> Operand<'m, $vec> for Wire<'m, f32> {
            type Out = $vec;
            fn source(self, m: &'m MaterialBuilder) -> Source {
                m.own(self)
            }
        }
        impl<'m> Operand<'m, f32> for Wire<'m, $vec> {
            type Out = $vec;
            fn source(self, m: &'m MaterialBuilder) -> Source {
                m.own(self)
            }
        }
        impl<'m> Operand<'m, $vec> for [f32; $n] {
            type Out = $vec;
            fn source(self, _: &'m MaterialBuilder) -> Source {
                Source::Value(Value::$vec(self))
            }
        }
        impl<'m> Operand<'m, f32> for [f32; $n] {
            type Out = $vec;
            fn source(self, _: &'m MaterialBuilder) -> Source {
                Source::Value(Value::$vec(self))
            }
        }
    )*};
}

vector_operands! {
    Vec2 [2];
    Vec3 [3];
    Vec4 [4];
}

macro_rules! binary_ops {
    ($($trait:ident $method:ident $op:literal;)*) => {$(
        impl<'m, L: Numeric, R: Operand<'m, L>> $trait<R> for Wire<'m, L> {
            type Output = Wire<'m, R::Out>;
            fn $method(self, rhs: R) -> Self::Output {
                let (a, b) = (self.m.own(self), rhs.source(self.m));
                self.m.math($op, R::Out::TYPE, [("a", Some(a)), ("b", Some(b)), ("t", None)])
            }
        }
        impl<'m, T: Numeric> $trait<Wire<'m, T>> for f32 {
            type Output = Wire<'m, T>;
            fn $method(self, rhs: Wire<'m, T>) -> Self::Output {
                let (a, b) = (Source::Value(Value::F32(self)), rhs.m.own(rhs));
                rhs.m.math($op, T::TYPE, [("a", Some(a)), ("b", Some(b)), ("t", None)])
            }
        }
        vector_constant_lhs!($trait $method $op: Vec2 [2], Vec3 [3], Vec4 [4]);
    )*};
}

macro_rules! vector_constant_lhs {
    ($trait:ident $method:ident $op:literal: $($vec:ident [$n:literal]),*) => {$(
        impl<'m> $trait<Wire<'m, $vec>> for [f32; $n] {
            type Output = Wire<'m, $vec>;
            fn $method(self, rhs: Wire<'m, $vec>) -> Self::Output {
                let (a, b) = (Source::Value(Value::$vec(self)), rhs.m.own(rhs));
                rhs.m.math($op, ValueType::$vec, [("a", Some(a)), ("b", Some(b)), ("t", None)])
            }
        }
    )*};
}

binary_ops! {
    Add add "add";
    Sub sub "subtract";
    Mul mul "multiply";
    Div div "divide";
}

impl<'m, T: Numeric> Neg for Wire<'m, T> {
    type Output = Wire<'m, T>;
    fn neg(self) -> Self::Output {
        self.unary("negate")
    }
}

impl<'m, T: Numeric> Wire<'m, T> {
    fn unary<U: WgslType>(self, op: &str) -> Wire<'m, U> {
        let a = self.m.own(self);
        self.m
            .math(op, T::TYPE, [("a", Some(a)), ("b", None), ("t", None)])
    }
    fn binary<R: Operand<'m, T>>(self, op: &str, rhs: R) -> Wire<'m, R::Out> {
        let (a, b) = (self.m.own(self), rhs.source(self.m));
        self.m.math(
            op,
            R::Out::TYPE,
            [("a", Some(a)), ("b", Some(b)), ("t", None)],
        )
    }
    /// Component-wise minimum.
    pub fn min<R: Operand<'m, T>>(self, rhs: R) -> Wire<'m, R::Out> {
        self.binary("min", rhs)
    }
    /// Component-wise maximum.
    pub fn max<R: Operand<'m, T>>(self, rhs: R) -> Wire<'m, R::Out> {
        self.binary("max", rhs)
    }
    /// Component-wise power.
    pub fn pow<R: Operand<'m, T>>(self, rhs: R) -> Wire<'m, R::Out> {
        self.binary("pow", rhs)
    }
    /// `mix(self, other, t)`: `self` at `t = 0`, `other` at `t = 1`.
    pub fn mix(self, other: impl super::Feed<'m, T>, t: impl super::Feed<'m, f32>) -> Self {
        let (a, b, t) = (self.m.own(self), other.feed(self.m), t.feed(self.m));
        self.m.math(
            "mix",
            T::TYPE,
            [("a", Some(a)), ("b", Some(b)), ("t", Some(t))],
        )
    }
    /// Clamped into `[0, 1]` (one `clamp01` math node).
    pub fn saturate(self) -> Self {
        self.unary("clamp01")
    }
    /// Clamped into `[lo, hi]`: `max(lo)` then `min(hi)` (core's `math` has no general
    /// clamp; `saturate` is the one-node `[0, 1]` form).
    pub fn clamp<R, S>(self, lo: R, hi: S) -> Self
    where
        R: Operand<'m, T, Out = T>,
        S: Operand<'m, T, Out = T>,
    {
        self.max(lo).min(hi)
    }
    /// `1 - self`.
    pub fn one_minus(self) -> Self {
        self.unary("one_minus")
    }
    /// Component-wise absolute value.
    pub fn abs(self) -> Self {
        self.unary("abs")
    }
}

impl<'m, T: Vector> Wire<'m, T> {
    /// The dot product (an `f32` splats).
    pub fn dot(self, rhs: impl super::Feed<'m, T>) -> Wire<'m, f32> {
        let (a, b) = (self.m.own(self), rhs.feed(self.m));
        self.m.math(
            "dot",
            T::TYPE,
            [("a", Some(a)), ("b", Some(b)), ("t", None)],
        )
    }
    /// The vector's length.
    pub fn length(self) -> Wire<'m, f32> {
        self.unary("length")
    }
    fn swizzle<U: WgslType>(self, components: &str) -> Wire<'m, U> {
        let source = self.m.own(self);
        let node = Swizzle::new(T::TYPE, components).unwrap_or_else(|e| {
            self.m.fail(super::FluentError::Node {
                id: format!("swizzle {components}"),
                kind: "swizzle".into(),
                message: e.to_string(),
            });
            Swizzle {
                from: T::TYPE,
                components: "x".into(),
            }
        });
        let r = self
            .m
            .std_node("swizzle", Arc::new(node), &[("in", source)]);
        Wire::new(
            self.m,
            Origin::Output {
                node: r,
                port: "out",
            },
        )
    }
    /// Component x (a `swizzle` node).
    pub fn x(self) -> Wire<'m, f32> {
        self.swizzle("x")
    }
    /// Component y.
    pub fn y(self) -> Wire<'m, f32> {
        self.swizzle("y")
    }
    /// Components xy.
    pub fn xy(self) -> Wire<'m, Vec2> {
        self.swizzle("xy")
    }
    /// Components yx.
    pub fn yx(self) -> Wire<'m, Vec2> {
        self.swizzle("yx")
    }
}

impl<'m> Wire<'m, Vec3> {
    /// Unit length (a `normalize` math node: zero stays zero, never NaN).
    pub fn normalize(self) -> Self {
        self.unary("normalize")
    }
    /// The cross product.
    pub fn cross(self, rhs: impl super::Feed<'m, Vec3>) -> Self {
        let (a, b) = (self.m.own(self), rhs.feed(self.m));
        self.m.math(
            "cross",
            ValueType::Vec3,
            [("a", Some(a)), ("b", Some(b)), ("t", None)],
        )
    }
    /// Component z.
    pub fn z(self) -> Wire<'m, f32> {
        self.swizzle("z")
    }
    /// Components zyx.
    pub fn zyx(self) -> Self {
        self.swizzle("zyx")
    }
    /// The components as three `f32` wires (one `split` node).
    pub fn split(self) -> Split3<'m> {
        let r = self.split_node();
        Split3 {
            x: output(self.m, r, "x"),
            y: output(self.m, r, "y"),
            z: output(self.m, r, "z"),
        }
    }
}

impl<'m> Wire<'m, Vec4> {
    /// Component z.
    pub fn z(self) -> Wire<'m, f32> {
        self.swizzle("z")
    }
    /// Component w.
    pub fn w(self) -> Wire<'m, f32> {
        self.swizzle("w")
    }
    /// Components xyz (drops w explicitly).
    pub fn xyz(self) -> Wire<'m, Vec3> {
        self.swizzle("xyz")
    }
    /// Components rgb (= xyz), for colors.
    pub fn rgb(self) -> Wire<'m, Vec3> {
        self.swizzle("rgb")
    }
    /// Component a (= w), for colors.
    pub fn a(self) -> Wire<'m, f32> {
        self.swizzle("a")
    }
    /// The components as four `f32` wires (one `split` node).
    pub fn split(self) -> Split4<'m> {
        let r = self.split_node();
        Split4 {
            x: output(self.m, r, "x"),
            y: output(self.m, r, "y"),
            z: output(self.m, r, "z"),
            w: output(self.m, r, "w"),
        }
    }
}

impl<'m> Wire<'m, Vec2> {
    /// The components as two `f32` wires (one `split` node).
    pub fn split(self) -> Split2<'m> {
        let r = self.split_node();
        Split2 {
            x: output(self.m, r, "x"),
            y: output(self.m, r, "y"),
        }
    }
}

impl<'m, T: Vector> Wire<'m, T> {
    fn split_node(self) -> crate::graph::NodeRef {
        let source = self.m.own(self);
        self.m
            .std_node("split", Arc::new(Split { ty: T::TYPE }), &[("in", source)])
    }
}

fn output<'m, T: WgslType>(
    m: &'m MaterialBuilder,
    node: crate::graph::NodeRef,
    port: &'static str,
) -> Wire<'m, T> {
    Wire::new(m, Origin::Output { node, port })
}

macro_rules! split_structs {
    ($($(#[$m:meta])* $name:ident { $($c:ident),* })*) => {$(
        $(#[$m])*
        #[derive(Debug, Clone, Copy)]
        pub struct $name<'m> {
            $(pub $c: Wire<'m, f32>,)*
        }
        impl $name<'_> {
            /// Names the `split` node.
            pub fn named(self, id: &str) -> Self {
                self.x.named(id);
                self
            }
        }
    )*};
}

split_structs! {
    /// The outputs of a `vec2` `split` node.
    Split2 { x, y }
    /// The outputs of a `vec3` `split` node.
    Split3 { x, y, z }
    /// The outputs of a `vec4` `split` node.
    Split4 { x, y, z, w }
}

impl MaterialBuilder {
    fn combine<T: WgslType>(&self, parts: &[(&str, Source)]) -> Wire<'_, T> {
        let r = self.std_node("combine", Arc::new(Combine { ty: T::TYPE }), parts);
        Wire::new(
            self,
            Origin::Output {
                node: r,
                port: "out",
            },
        )
    }
    /// A `vec2` from two `f32`s (a `combine` node).
    pub fn vec2<'m>(
        &'m self,
        x: impl super::Feed<'m, f32>,
        y: impl super::Feed<'m, f32>,
    ) -> Wire<'m, Vec2> {
        self.combine(&[("x", x.feed(self)), ("y", y.feed(self))])
    }
    /// A `vec3` from three `f32`s (a `combine` node).
    pub fn vec3<'m>(
        &'m self,
        x: impl super::Feed<'m, f32>,
        y: impl super::Feed<'m, f32>,
        z: impl super::Feed<'m, f32>,
    ) -> Wire<'m, Vec3> {
        self.combine(&[
            ("x", x.feed(self)),
            ("y", y.feed(self)),
            ("z", z.feed(self)),
        ])
    }
    /// A `vec4` from four `f32`s (a `combine` node).
    pub fn vec4<'m>(
        &'m self,
        x: impl super::Feed<'m, f32>,
        y: impl super::Feed<'m, f32>,
        z: impl super::Feed<'m, f32>,
        w: impl super::Feed<'m, f32>,
    ) -> Wire<'m, Vec4> {
        self.combine(&[
            ("x", x.feed(self)),
            ("y", y.feed(self)),
            ("z", z.feed(self)),
            ("w", w.feed(self)),
        ])
    }
}
