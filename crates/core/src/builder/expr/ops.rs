//! The operator traits on [`Expr`]: `+ - * /`, the non-short-circuit `& |` and negation, for
//! owned and borrowed operands alike. What each means for each type is [`Expr::binary`]'s.

use super::{BinOp, Expr, Kind, Ty};

macro_rules! binary_ops {
    ($($trait:ident $method:ident $op:ident),*) => {$(
        impl std::ops::$trait<&Expr> for &Expr {
            type Output = Expr;
            fn $method(self, rhs: &Expr) -> Expr { Expr::binary(BinOp::$op, self, rhs) }
        }
        impl std::ops::$trait<Expr> for Expr {
            type Output = Expr;
            fn $method(self, rhs: Expr) -> Expr { Expr::binary(BinOp::$op, &self, &rhs) }
        }
        impl std::ops::$trait<&Expr> for Expr {
            type Output = Expr;
            fn $method(self, rhs: &Expr) -> Expr { Expr::binary(BinOp::$op, &self, rhs) }
        }
        impl std::ops::$trait<Expr> for &Expr {
            type Output = Expr;
            fn $method(self, rhs: Expr) -> Expr { Expr::binary(BinOp::$op, self, &rhs) }
        }
        impl std::ops::$trait<f32> for &Expr {
            type Output = Expr;
            fn $method(self, rhs: f32) -> Expr { Expr::binary(BinOp::$op, self, &Expr::f32(rhs)) }
        }
        impl std::ops::$trait<f32> for Expr {
            type Output = Expr;
            fn $method(self, rhs: f32) -> Expr { Expr::binary(BinOp::$op, &self, &Expr::f32(rhs)) }
        }
        impl std::ops::$trait<&Expr> for f32 {
            type Output = Expr;
            fn $method(self, rhs: &Expr) -> Expr { Expr::binary(BinOp::$op, &Expr::f32(self), rhs) }
        }
        impl std::ops::$trait<Expr> for f32 {
            type Output = Expr;
            fn $method(self, rhs: Expr) -> Expr { Expr::binary(BinOp::$op, &Expr::f32(self), &rhs) }
        }
    )*};
}
binary_ops!(Add add Add, Sub sub Sub, Mul mul Mul, Div div Div, BitAnd bitand And, BitOr bitor Or);

impl std::ops::Neg for &Expr {
    type Output = Expr;
    fn neg(self) -> Expr {
        if let Some(x) = self.literal() {
            return Expr::f32(-x);
        }
        if self.ty() == Ty::Bool || matches!(self.ty(), Ty::Vec4Array(_)) || self.ty().is_resource()
        {
            return Expr::invalid(format!("`-` of {}", self.ty()), self.ty());
        }
        Expr::new(Kind::Neg(self.clone()), self.ty())
    }
}
impl std::ops::Neg for Expr {
    type Output = Expr;
    fn neg(self) -> Expr {
        -&self
    }
}
