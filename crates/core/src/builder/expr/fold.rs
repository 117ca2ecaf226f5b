//! Constant folding over the arena: what [`Expr::binary`] builds from its operands (literals
//! folded, identities dropped, splats kept scalar), read with the arena borrowed once.

use super::{BinOp, Expr, Kind, Ty, arena};
use crate::types::ValueType;

/// What [`Expr::binary`] builds once its operands are read.
pub(super) enum Folded {
    Literal(f32),
    /// One operand is the result (an identity: `x * 1`, `x + 0`..).
    Operand(Expr),
    Binary(Expr, Expr),
}

/// Constant folding: literal operands, and identities that keep the result type `ty`; a splat
/// next to a vector of its type stays scalar (WGSL takes `vecN op f32`).
pub(super) fn fold_binary(arena: &arena::Arena, op: BinOp, a: &Expr, b: &Expr, ty: Ty) -> Folded {
    let literal = |e: &Expr| match arena.kind(e) {
        Kind::Float(x) => Some(*x),
        _ => None,
    };
    if let (Some(x), Some(y)) = (literal(a), literal(b)) {
        let folded = match op {
            BinOp::Add => Some(x + y),
            BinOp::Sub => Some(x - y),
            BinOp::Mul => Some(x * y),
            BinOp::Div if y != 0.0 => Some(x / y),
            _ => None,
        };
        if let Some(v) = folded.filter(|v| v.is_finite()) {
            return Folded::Literal(v);
        }
    }
    let keeps = |e: &Expr| e.ty() == ty;
    let constant = |e: &Expr, x: f32| is_constant_in(arena, e, x);
    let identity = match op {
        BinOp::Mul if keeps(a) && constant(b, 1.0) => Some(a),
        BinOp::Mul if keeps(b) && constant(a, 1.0) => Some(b),
        BinOp::Div if keeps(a) && constant(b, 1.0) => Some(a),
        BinOp::Add if keeps(a) && constant(b, 0.0) => Some(a),
        BinOp::Add if keeps(b) && constant(a, 0.0) => Some(b),
        BinOp::Sub if keeps(a) && constant(b, 0.0) => Some(a),
        _ => None,
    };
    if let Some(e) = identity {
        return Folded::Operand(e.clone());
    }
    let (ta, tb) = (a.ty(), b.ty());
    if matches!(op, BinOp::Add | BinOp::Sub | BinOp::Mul | BinOp::Div) {
        if tb == ty
            && tb.is_float_vector()
            && let Some(s) = splatted_scalar_in(arena, a)
        {
            return Folded::Binary(s, b.clone());
        }
        if ta == ty
            && ta.is_float_vector()
            && let Some(s) = splatted_scalar_in(arena, b)
        {
            return Folded::Binary(a.clone(), s);
        }
    }
    Folded::Binary(a.clone(), b.clone())
}

/// The `f32` behind a splat (`vec3<f32>(x)`), which WGSL arithmetic takes as is.
pub(super) fn splatted_scalar_in(arena: &arena::Arena, e: &Expr) -> Option<Expr> {
    match arena.kind(e) {
        Kind::Construct(t, args) if t.is_float_vector() && args.len() == 1 => {
            let arg = &arena.args(*args)[0];
            (arg.ty() == Ty::F32).then(|| arg.clone())
        }
        _ => None,
    }
}

/// [`Expr::is_constant`] with the arena borrowed.
pub(super) fn is_constant_in(a: &arena::Arena, e: &Expr, x: f32) -> bool {
    match a.kind(e) {
        Kind::Float(v) => *v == x,
        Kind::Const(v) => v.ty() != ValueType::Mat3 && v.to_floats().iter().all(|c| *c == x),
        Kind::Construct(t, args) if t.is_float_vector() && args.len() == 1 => {
            is_constant_in(a, &a.args(*args)[0], x)
        }
        _ => false,
    }
}
