//! Typed shader expressions: what a node's [`emit`](crate::Node::emit) builds and core writes
//! out. An [`Expr`] is an immutable tree that knows its [`Ty`], whether it is known to be unit
//! length, and (for literals) its value, so core folds constants and drops identities without
//! looking at text. Operators follow WGSL: `vecN op f32` for `+ - * /`, `mat3 * vec3`; anything
//! else between different types is a misuse that core reports with the node's id.

pub(crate) use super::names::ValueId;
use super::snippet::{Helper, Snippet};
pub use super::ty::Ty;

mod arena;
mod fold;
mod ops;
mod parts;
mod write;

use crate::types::{Value, ValueType};
pub(crate) use arena::{Args, Node, Scope};
use fold::{Folded, fold_binary, is_constant_in, splatted_scalar_in};
pub(crate) use parts::{Components, Element, FieldName, Member};
use std::marker::PhantomData;
use std::rc::Rc;
pub(crate) use write::Writer;

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum BinOp {
    Add,
    Sub,
    Mul,
    Div,
    Lt,
    Le,
    Gt,
    Ge,
    Eq,
    Ne,
    /// Non-short-circuit `&`: naga lowers `&&` into branches.
    And,
    /// Non-short-circuit `|`.
    Or,
}

impl BinOp {
    fn symbol(self) -> &'static str {
        match self {
            BinOp::Add => "+",
            BinOp::Sub => "-",
            BinOp::Mul => "*",
            BinOp::Div => "/",
            BinOp::Lt => "<",
            BinOp::Le => "<=",
            BinOp::Gt => ">",
            BinOp::Ge => ">=",
            BinOp::Eq => "==",
            BinOp::Ne => "!=",
            BinOp::And => "&",
            BinOp::Or => "|",
        }
    }
    /// WGSL precedence, higher binds tighter.
    fn precedence(self) -> u8 {
        match self {
            BinOp::Mul | BinOp::Div => 5,
            BinOp::Add | BinOp::Sub => 4,
            BinOp::Lt | BinOp::Le | BinOp::Gt | BinOp::Ge | BinOp::Eq | BinOp::Ne => 3,
            BinOp::And | BinOp::Or => 2,
        }
    }
    fn is_comparison(self) -> bool {
        self.precedence() == 3
    }
}

#[derive(Debug, Clone)]
pub(crate) enum Kind {
    /// A statement-bound value.
    Value(ValueId),
    /// A name core wrote itself (uniform fields, varyings, module bindings).
    Ident(Rc<str>),
    /// A field of a record core declares (`frame.view_proj`, `fragment.uv0`): written from its
    /// parts, so reading one allocates no name.
    Member(Member),
    /// A member of an element of an array core declares (`frame.lights[1].color`).
    Element(Element),
    Float(f32),
    Int(i32),
    Bool(bool),
    Const(Value),
    Binary(BinOp, Expr, Expr),
    Neg(Expr),
    Not(Expr),
    /// A WGSL builtin function.
    Call(&'static str, Args),
    /// A module-scope helper function (written once per module when a live statement calls it).
    Helper(&'static Helper, Args),
    Construct(Ty, Args),
    Swizzle(Expr, Components),
    Index(Expr, u32),
    /// Checked raw WGSL ([`Snippet`]) with its arguments.
    Snippet(Rc<Snippet>, Args),
    /// A misuse, reported with the node's id when the node's code is collected.
    Invalid(Rc<str>),
}

/// What `kind`'s tree holds ([`Node::INVALID`], [`Node::READS_COUNTER`],
/// [`Node::CALLS_HELPER`]): its own mark and its operands'.
fn holds(kind: &Kind, args: &[Expr]) -> u8 {
    let of = |e: &Expr| e.holds;
    let operands = args.iter().fold(0, |h, a| h | of(a));
    match kind {
        Kind::Invalid(_) => Node::INVALID,
        Kind::Binary(_, a, b) => of(a) | of(b),
        Kind::Neg(a) | Kind::Not(a) | Kind::Swizzle(a, _) | Kind::Index(a, _) => of(a),
        Kind::Helper(..) => Node::CALLS_HELPER | operands,
        _ => operands,
    }
}

/// A typed WGSL expression: a handle to a node in the emission's arena, carrying what is asked
/// of it most (its type, whether it is unit length, what its tree holds). Cheap to clone; not
/// `Send`, as the arena is the thread's.
#[derive(Clone)]
pub struct Expr {
    index: u32,
    ty: Ty,
    epoch: u16,
    /// Unit length or zero, never NaN (core's builtins, safe normalizations, declared outputs).
    unit: bool,
    /// What the tree holds somewhere ([`Node::INVALID`], [`Node::READS_COUNTER`],
    /// [`Node::CALLS_HELPER`]), known when it is built so that checking a statement does not
    /// walk its expression.
    holds: u8,
    not_send: PhantomData<*const ()>,
}

impl std::fmt::Debug for Expr {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        arena::read(|a| {
            let mut d = f.debug_struct("Expr");
            match a.kind(self) {
                Kind::Call(name, args) => d.field("call", name).field("args", &a.args(*args)),
                Kind::Helper(h, args) => d.field("helper", &h.name).field("args", &a.args(*args)),
                Kind::Construct(t, args) => d.field("construct", t).field("args", &a.args(*args)),
                Kind::Snippet(_, args) => d.field("snippet", &a.args(*args)),
                kind => d.field("kind", kind),
            };
            d.field("ty", &self.ty).field("unit", &self.unit).finish()
        })
    }
}

impl Expr {
    fn with_marks(kind: Kind, ty: Ty, holds: u8) -> Expr {
        let (index, epoch) = arena::push(kind);
        Expr {
            index,
            ty,
            epoch,
            unit: false,
            holds,
            not_send: PhantomData,
        }
    }
    pub(crate) fn new(kind: Kind, ty: Ty) -> Expr {
        let marks = holds(&kind, &[]);
        Expr::with_marks(kind, ty, marks)
    }
    /// A node with arguments (a call, a helper call, a constructor, a snippet): `make` builds
    /// its kind from the stored arguments.
    pub(crate) fn with_args(args: &[Expr], ty: Ty, make: impl FnOnce(Args) -> Kind) -> Expr {
        let stored = arena::push_args(args.iter().cloned());
        let kind = make(stored);
        let marks = holds(&kind, args);
        Expr::with_marks(kind, ty, marks)
    }
    /// Runs `f` on this expression's node.
    pub(crate) fn with_kind<R>(&self, f: impl FnOnce(&Kind) -> R) -> R {
        arena::read(|a| f(a.kind(self)))
    }
    /// Whether the tree holds what `mark` names ([`Node::INVALID`], [`Node::READS_COUNTER`],
    /// [`Node::CALLS_HELPER`]).
    pub(crate) fn holds(&self, mark: u8) -> bool {
        self.holds & mark != 0
    }
    /// A name marked as reading a cost counter.
    pub(crate) fn counter(name: &'static str) -> Expr {
        Expr::with_marks(Kind::Ident(name.into()), Ty::U32, Node::READS_COUNTER)
    }
    /// The same node, known (or no longer known) to be unit length: a mark on the handle.
    pub(crate) fn with_unit(mut self, unit: bool) -> Expr {
        self.unit = unit;
        self
    }
    pub(crate) fn invalid(message: impl Into<String>, ty: Ty) -> Expr {
        Expr::new(Kind::Invalid(message.into().into()), ty)
    }
    pub(crate) fn ident(name: &str, ty: Ty) -> Expr {
        Expr::new(Kind::Ident(name.into()), ty)
    }
    /// [`Expr::ident`] of a name already shared (a binding's).
    pub(crate) fn shared_ident(name: Rc<str>, ty: Ty) -> Expr {
        Expr::new(Kind::Ident(name), ty)
    }
    /// `record.field` of a record core declares.
    pub(crate) fn member(record: &'static str, field: &'static str, ty: Ty) -> Expr {
        let field = FieldName::Static(field);
        Expr::new(Kind::Member(Member { record, field }), ty)
    }
    /// `record.field` where the field's name was handed out for this module.
    pub(crate) fn shared_member(record: &'static str, field: Rc<str>, ty: Ty) -> Expr {
        let field = FieldName::Shared(field);
        Expr::new(Kind::Member(Member { record, field }), ty)
    }
    /// `array[index].member`: one field of an array of structs.
    pub(crate) fn element(array: &'static str, index: u8, member: &'static str, ty: Ty) -> Expr {
        Expr::new(
            Kind::Element(Element {
                array,
                index,
                member,
            }),
            ty,
        )
    }
    pub(crate) fn value(id: ValueId, ty: Ty) -> Expr {
        Expr::new(Kind::Value(id), ty)
    }

    /// An `f32` literal.
    pub fn f32(x: f32) -> Expr {
        Expr::new(Kind::Float(x), Ty::F32)
    }
    /// An `i32` literal (loop counters, layer counts).
    pub fn i32(x: i32) -> Expr {
        Expr::new(Kind::Int(x), Ty::I32)
    }
    pub fn bool(b: bool) -> Expr {
        Expr::new(Kind::Bool(b), Ty::Bool)
    }
    /// A constant of a graph type.
    pub fn constant(v: Value) -> Expr {
        match v {
            Value::F32(x) => Expr::f32(x),
            Value::Bool(b) => Expr::bool(b),
            other => {
                let ty = Ty::from(other.ty());
                Expr::new(Kind::Const(other), ty)
            }
        }
    }
    pub fn vec2(x: f32, y: f32) -> Expr {
        Expr::constant(Value::Vec2([x, y]))
    }
    pub fn vec3(x: f32, y: f32, z: f32) -> Expr {
        Expr::constant(Value::Vec3([x, y, z]))
    }
    pub fn vec4(x: f32, y: f32, z: f32, w: f32) -> Expr {
        Expr::constant(Value::Vec4([x, y, z, w]))
    }
    /// `ty(args..)`: a vector from scalars and vectors, or a scalar conversion (`f32(i)`).
    pub fn construct(ty: Ty, args: &[Expr]) -> Expr {
        if let Some(bad) = args.iter().find(|a| a.is_invalid()) {
            return bad.clone();
        }
        let want = ty.components().unwrap_or(0);
        let have: Option<usize> = args.iter().map(|a| a.ty().components()).sum();
        let ok = match (ty, args.len()) {
            (Ty::F32 | Ty::I32 | Ty::U32, 1) => args[0].ty().is_numeric_scalar(),
            (_, 1) if ty.is_float_vector() => args[0].ty() == Ty::F32 || args[0].ty() == ty,
            _ if ty.is_float_vector() => have == Some(want),
            (Ty::Mat3, 3) => args.iter().all(|a| a.ty() == Ty::Vec3),
            _ => false,
        };
        if !ok {
            let tys: Vec<String> = args.iter().map(|a| a.ty().wgsl()).collect();
            return Expr::invalid(format!("cannot build {ty} from ({})", tys.join(", ")), ty);
        }
        // A conversion to the type the value already has is the value.
        if args.len() == 1 && args[0].ty() == ty {
            return args[0].clone();
        }
        // Constant vectors fold; a splat stays one, so arithmetic can keep the scalar.
        if args.len() > 1 && ty.is_float_vector() && args.iter().all(|a| a.literal().is_some()) {
            let f: Vec<f32> = args.iter().map(|a| a.literal().unwrap_or(0.0)).collect();
            if let Some(v) = ty.value_type().and_then(|t| Value::from_floats(t, &f)) {
                return Expr::constant(v);
            }
        }
        Expr::with_args(args, ty, |args| Kind::Construct(ty, args))
    }

    pub fn ty(&self) -> Ty {
        self.ty
    }
    /// The node's promise that this value is unit length (or zero, never NaN) where core
    /// cannot see it (a guarded `normalize`, a helper's result): consumers then skip their
    /// normalization, and an output declared unit accepts it.
    pub fn assume_unit(self) -> Expr {
        self.with_unit(true)
    }
    /// Whether core knows this to be unit length (or zero, never NaN).
    pub fn is_unit(&self) -> bool {
        self.unit
    }
    /// The value of an `f32` literal.
    pub fn literal(&self) -> Option<f32> {
        self.with_kind(|k| match *k {
            Kind::Float(x) => Some(x),
            _ => None,
        })
    }
    /// Whether every component is the constant `x` (a literal, a constant vector or a splat).
    pub fn is_constant(&self, x: f32) -> bool {
        arena::read(|a| is_constant_in(a, self, x))
    }
    /// A constant vector of length 1 or 0 (what [`Expr::is_unit`] promises).
    pub(crate) fn is_unit_constant(&self) -> bool {
        self.with_kind(|k| match k {
            Kind::Const(v) if v.ty() != ValueType::Mat3 => {
                let l2: f32 = v.to_floats().iter().map(|x| x * x).sum();
                l2 == 0.0 || (l2 - 1.0).abs() < 1e-6
            }
            _ => false,
        })
    }
    pub(crate) fn is_invalid(&self) -> bool {
        // Only an invalid tree can be invalid at its root.
        self.holds(Node::INVALID) && self.with_kind(|k| matches!(k, Kind::Invalid(_)))
    }
    /// The `f32` behind a splat (`vec3<f32>(x)`), which WGSL arithmetic takes as is.
    fn splatted_scalar(&self) -> Option<Expr> {
        arena::read(|a| splatted_scalar_in(a, self))
    }
    /// Whether writing the expression twice costs nothing: local names and literals (a field of
    /// a struct or a uniform is a load per use).
    pub(crate) fn is_trivial(&self) -> bool {
        self.with_kind(|k| match k {
            Kind::Ident(name) => !name.contains(['.', '[']),
            // A field is a load per use.
            Kind::Member(_) | Kind::Element(_) => false,
            kind => matches!(
                kind,
                Kind::Value(_) | Kind::Float(_) | Kind::Int(_) | Kind::Bool(_) | Kind::Const(_)
            ),
        })
    }

    fn binary(op: BinOp, a: &Expr, b: &Expr) -> Expr {
        if a.is_invalid() {
            return a.clone();
        }
        if b.is_invalid() {
            return b.clone();
        }
        let (ta, tb) = (a.ty(), b.ty());
        let ty = match op {
            BinOp::And | BinOp::Or => (ta == Ty::Bool && tb == Ty::Bool).then_some(Ty::Bool),
            _ if op.is_comparison() => (ta == tb && ta.is_numeric_scalar()).then_some(Ty::Bool),
            _ if ta == tb
                && !matches!(ta, Ty::Bool | Ty::Vec4Array(_) | Ty::Mat4)
                && !ta.is_resource() =>
            {
                Some(ta)
            }
            _ if ta.is_float_vector() && tb == Ty::F32 => Some(ta),
            _ if ta == Ty::F32 && tb.is_float_vector() => Some(tb),
            BinOp::Mul if ta == Ty::Mat3 && tb == Ty::Vec3 => Some(Ty::Vec3),
            BinOp::Mul if ta == Ty::Mat4 && tb == Ty::Vec4 => Some(Ty::Vec4),
            _ => None,
        };
        let Some(ty) = ty else {
            return Expr::invalid(
                format!("cannot apply `{}` to {ta} and {tb}", op.symbol()),
                ta,
            );
        };
        // Constant folding, identities and splats, with both operands read at once.
        match arena::read(|arena| fold_binary(arena, op, a, b, ty)) {
            Folded::Literal(v) => Expr::f32(v),
            Folded::Operand(e) => e,
            Folded::Binary(x, y) => Expr::new(Kind::Binary(op, x, y), ty),
        }
    }

    /// A builtin function call whose result type is `ty`.
    pub(crate) fn call(name: &'static str, args: &[Expr], ty: Ty) -> Expr {
        if let Some(bad) = args.iter().find(|a| a.is_invalid()) {
            return bad.clone();
        }
        Expr::with_args(args, ty, |args| Kind::Call(name, args))
    }

    fn same_type_call(&self, name: &'static str, others: &[&Expr]) -> Expr {
        let mut args = vec![self.clone()];
        for o in others {
            if o.ty() != self.ty() && !(o.ty() == Ty::F32 && self.ty().is_float_vector()) {
                return Expr::invalid(
                    format!("`{name}` of {} and {}", self.ty(), o.ty()),
                    self.ty(),
                );
            }
            // WGSL's min/max/clamp/pow want equal types: splat a scalar argument.
            args.push(if o.ty() == self.ty() {
                (*o).clone()
            } else {
                Expr::construct(self.ty(), &[(*o).clone()])
            });
        }
        Expr::call(name, &args, self.ty())
    }

    fn float_only(&self, name: &'static str) -> Option<Expr> {
        (!(self.ty() == Ty::F32 || self.ty().is_float_vector()))
            .then(|| Expr::invalid(format!("`{name}` of {}", self.ty()), self.ty()))
    }

    fn unary_call(&self, name: &'static str) -> Expr {
        self.float_only(name)
            .unwrap_or_else(|| Expr::call(name, std::slice::from_ref(self), self.ty()))
    }

    pub fn abs(&self) -> Expr {
        self.unary_call("abs")
    }
    pub fn sqrt(&self) -> Expr {
        self.unary_call("sqrt")
    }
    pub fn inverse_sqrt(&self) -> Expr {
        self.unary_call("inverseSqrt")
    }
    pub fn floor(&self) -> Expr {
        self.unary_call("floor")
    }
    pub fn fract(&self) -> Expr {
        self.unary_call("fract")
    }
    pub fn exp2(&self) -> Expr {
        self.unary_call("exp2")
    }
    pub fn sin(&self) -> Expr {
        self.unary_call("sin")
    }
    pub fn asin(&self) -> Expr {
        self.unary_call("asin")
    }
    pub fn saturate(&self) -> Expr {
        self.unary_call("saturate")
    }
    /// `normalize(v)`: NaN for a zero vector; see the builder's safe normalizations.
    pub fn normalize(&self) -> Expr {
        let n = self.unary_call("normalize");
        if self.ty().is_float_vector() {
            n
        } else {
            Expr::invalid(format!("`normalize` of {}", self.ty()), self.ty())
        }
    }
    /// Screen-space derivative along x (fragment stage).
    pub fn dpdx(&self) -> Expr {
        self.unary_call("dpdx")
    }
    pub fn dpdy(&self) -> Expr {
        self.unary_call("dpdy")
    }
    pub fn min(&self, other: &Expr) -> Expr {
        self.same_type_call("min", &[other])
    }
    pub fn max(&self, other: &Expr) -> Expr {
        self.same_type_call("max", &[other])
    }
    pub fn pow(&self, other: &Expr) -> Expr {
        self.same_type_call("pow", &[other])
    }
    pub fn clamp(&self, lo: &Expr, hi: &Expr) -> Expr {
        self.same_type_call("clamp", &[lo, hi])
    }
    pub fn atan2(&self, x: &Expr) -> Expr {
        self.same_type_call("atan2", &[x])
    }
    /// `mix(self, other, t)`; `t` may be an `f32` for vectors.
    pub fn mix(&self, other: &Expr, t: &Expr) -> Expr {
        let t = t.splatted_scalar().unwrap_or_else(|| t.clone());
        if other.ty() != self.ty() || (t.ty() != self.ty() && t.ty() != Ty::F32) {
            return Expr::invalid(
                format!("`mix` of {}, {} and {}", self.ty(), other.ty(), t.ty()),
                self.ty(),
            );
        }
        if t.is_constant(0.0) {
            return self.clone();
        }
        if t.is_constant(1.0) {
            return other.clone();
        }
        Expr::call("mix", &[self.clone(), other.clone(), t], self.ty())
    }
    pub fn dot(&self, other: &Expr) -> Expr {
        if self.ty() != other.ty() || !self.ty().is_float_vector() {
            return Expr::invalid(
                format!("`dot` of {} and {}", self.ty(), other.ty()),
                Ty::F32,
            );
        }
        Expr::call("dot", &[self.clone(), other.clone()], Ty::F32)
    }
    pub fn length(&self) -> Expr {
        if !self.ty().is_float_vector() {
            return Expr::invalid(format!("`length` of {}", self.ty()), Ty::F32);
        }
        Expr::call("length", std::slice::from_ref(self), Ty::F32)
    }
    pub fn cross(&self, other: &Expr) -> Expr {
        if self.ty() != Ty::Vec3 || other.ty() != Ty::Vec3 {
            return Expr::invalid(
                format!("`cross` of {} and {}", self.ty(), other.ty()),
                Ty::Vec3,
            );
        }
        Expr::call("cross", &[self.clone(), other.clone()], Ty::Vec3)
    }
    /// `reflect(self, n)`: the incident vector mirrored about the normal.
    pub fn reflect(&self, n: &Expr) -> Expr {
        if self.ty() != n.ty() || !self.ty().is_float_vector() {
            return Expr::invalid(
                format!("`reflect` of {} and {}", self.ty(), n.ty()),
                self.ty(),
            );
        }
        Expr::call("reflect", &[self.clone(), n.clone()], self.ty())
    }
    pub fn transpose(&self) -> Expr {
        if self.ty() != Ty::Mat3 {
            return Expr::invalid(format!("`transpose` of {}", self.ty()), Ty::Mat3);
        }
        Expr::call("transpose", std::slice::from_ref(self), Ty::Mat3)
    }
    /// `f32(self)` from an integer.
    pub fn to_f32(&self) -> Expr {
        Expr::construct(Ty::F32, std::slice::from_ref(self))
    }
    /// `i32(self)` from a float (truncation).
    pub fn to_i32(&self) -> Expr {
        Expr::construct(Ty::I32, std::slice::from_ref(self))
    }

    /// Components by name, `xyzw` or `rgba` (1 to 4 of them).
    pub fn swizzle(&self, components: &str) -> Expr {
        let n = self.ty().components().unwrap_or(0);
        let valid = |c: char| {
            "xyzw"
                .find(c)
                .or_else(|| "rgba".find(c))
                .is_some_and(|i| i < n)
        };
        let base = match self.ty() {
            Ty::Vec2U => Some(Ty::U32),
            _ => Some(Ty::F32),
        };
        let ty = match (self.ty(), components.len()) {
            (Ty::Vec2U, 1) => base,
            (Ty::Vec2U, _) => None,
            (_, k) => Ty::float_vector(k),
        };
        // The identity swizzle is the value (naga would write a shuffle for it).
        let identity = components.len() == n
            && ("xyzw".starts_with(components) || "rgba".starts_with(components));
        if identity {
            return self.clone();
        }
        match ty {
            Some(ty)
                if n > 1
                    && components.chars().all(valid)
                    && let Some(letters) = Components::new(components) =>
            {
                if let Some(v) = self.with_kind(|k| match k {
                    Kind::Const(v) => Some(v.clone()),
                    _ => None,
                }) {
                    let f = v.to_floats();
                    let picked: Vec<f32> = components
                        .chars()
                        .map(|c| f["xyzw".find(c).or_else(|| "rgba".find(c)).unwrap_or(0)])
                        .collect();
                    if let Some(v) = ty.value_type().and_then(|t| Value::from_floats(t, &picked)) {
                        return Expr::constant(v);
                    }
                }
                Expr::new(Kind::Swizzle(self.clone(), letters), ty)
            }
            _ => Expr::invalid(format!("`.{components}` of {}", self.ty()), Ty::F32),
        }
    }
    pub fn x(&self) -> Expr {
        self.swizzle("x")
    }
    pub fn y(&self) -> Expr {
        self.swizzle("y")
    }
    pub fn z(&self) -> Expr {
        self.swizzle("z")
    }
    pub fn w(&self) -> Expr {
        self.swizzle("w")
    }
    pub fn xy(&self) -> Expr {
        self.swizzle("xy")
    }
    pub fn xyz(&self) -> Expr {
        self.swizzle("xyz")
    }
    pub fn rgb(&self) -> Expr {
        self.swizzle("rgb")
    }
    /// Element `i` of a uniform array.
    pub fn index(&self, i: u32) -> Expr {
        match self.ty() {
            Ty::Vec4Array(n) if i < n => Expr::new(Kind::Index(self.clone(), i), Ty::Vec4),
            t => Expr::invalid(format!("`[{i}]` of {t}"), Ty::Vec4),
        }
    }

    pub fn lt(&self, o: &Expr) -> Expr {
        Expr::binary(BinOp::Lt, self, o)
    }
    pub fn le(&self, o: &Expr) -> Expr {
        Expr::binary(BinOp::Le, self, o)
    }
    pub fn gt(&self, o: &Expr) -> Expr {
        Expr::binary(BinOp::Gt, self, o)
    }
    pub fn ge(&self, o: &Expr) -> Expr {
        Expr::binary(BinOp::Ge, self, o)
    }
    pub fn eq(&self, o: &Expr) -> Expr {
        Expr::binary(BinOp::Eq, self, o)
    }
    pub fn ne(&self, o: &Expr) -> Expr {
        Expr::binary(BinOp::Ne, self, o)
    }
    /// `!self` for a bool.
    pub fn not(&self) -> Expr {
        if self.ty() != Ty::Bool {
            return Expr::invalid(format!("`!` of {}", self.ty()), Ty::Bool);
        }
        Expr::new(Kind::Not(self.clone()), Ty::Bool)
    }
}

/// `select(if_false, if_true, condition)` as WGSL orders it; a constant condition folds.
pub fn select(if_false: &Expr, if_true: &Expr, condition: &Expr) -> Expr {
    if condition.ty() != Ty::Bool || if_false.ty() != if_true.ty() {
        return Expr::invalid(
            format!(
                "`select` of {}, {} on {}",
                if_false.ty(),
                if_true.ty(),
                condition.ty()
            ),
            if_true.ty(),
        );
    }
    let unit = if_false.is_unit() && if_true.is_unit();
    match condition.with_kind(|k| match *k {
        Kind::Bool(b) => Some(b),
        _ => None,
    }) {
        Some(true) => if_true.clone(),
        Some(false) => if_false.clone(),
        None => Expr::call(
            "select",
            &[if_false.clone(), if_true.clone(), condition.clone()],
            if_true.ty(),
        )
        .with_unit(unit),
    }
}

/// Calls `f` on the kind of every sub-expression of `e` (pre-order). `f` must not build
/// expressions (the arena is borrowed for reading).
pub(crate) fn visit(e: &Expr, f: &mut dyn FnMut(&Kind)) {
    arena::read(|a| visit_in(a, e, f));
}

fn visit_in(a: &arena::Arena, e: &Expr, f: &mut dyn FnMut(&Kind)) {
    let kind = a.kind(e);
    f(kind);
    match kind {
        Kind::Binary(_, x, y) => {
            visit_in(a, x, f);
            visit_in(a, y, f);
        }
        Kind::Neg(x) | Kind::Not(x) | Kind::Swizzle(x, _) | Kind::Index(x, _) => visit_in(a, x, f),
        Kind::Call(_, args)
        | Kind::Helper(_, args)
        | Kind::Construct(_, args)
        | Kind::Snippet(_, args) => a.args(*args).iter().for_each(|x| visit_in(a, x, f)),
        _ => {}
    }
}
