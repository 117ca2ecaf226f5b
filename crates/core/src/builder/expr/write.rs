//! Writing an [`Expr`] as WGSL text: precedence-driven parentheses, WGSL's grammar rules for
//! comparisons and `&` / `|`, and the parts of fields and swizzles written without a string of
//! their own.

use super::arena::Arena;
use super::{Expr, Kind, arena};
use crate::builder::snippet::Piece;
use crate::types::write_float_literal;

/// Writes expressions as WGSL text, given the names of statement-bound values.
pub(crate) struct Writer<'a> {
    pub names: &'a crate::builder::names::Names,
}

impl Writer<'_> {
    pub fn write(&self, e: &Expr, out: &mut String) {
        arena::read(|arena| self.write_prec(arena, e, 0, out));
    }

    /// Writes `e`, in parentheses when its operator binds looser than `min` (or is an operand
    /// of `&`/`|` or of a comparison, which WGSL forbids without them).
    fn write_prec(&self, arena: &Arena, e: &Expr, min: u8, out: &mut String) {
        use std::fmt::Write;
        match arena.kind(e) {
            Kind::Value(id) => out.push_str(self.names.get(*id)),
            Kind::Ident(s) => out.push_str(s),
            Kind::Member(m) => {
                out.push_str(m.record);
                out.push('.');
                out.push_str(m.field.as_str());
            }
            Kind::Element(e) => {
                let _ = write!(out, "{}[{}].{}", e.array, e.index, e.member);
            }
            Kind::Float(x) => {
                if min > 0 && x.is_sign_negative() && !x.is_nan() {
                    out.push('(');
                    write_float_literal(out, *x);
                    out.push(')');
                } else {
                    write_float_literal(out, *x);
                }
            }
            Kind::Int(i) if *i < 0 && min > 0 => {
                let _ = write!(out, "({i})");
            }
            Kind::Int(i) => {
                let _ = write!(out, "{i}");
            }
            Kind::Bool(b) => {
                let _ = write!(out, "{b}");
            }
            Kind::Const(v) => v.write_wgsl(out),
            Kind::Binary(op, x, y) => {
                let p = op.precedence();
                // WGSL's grammar: comparisons do not chain, and `&` / `|` take unary operands
                // (`a < b | c` is rejected by parsers that follow it, Tint and wesl; naga takes
                // it): parenthesize every binary operand of those.
                let tight = match p {
                    2 => 6,
                    3 => 4,
                    _ => p,
                };
                let paren = p < min;
                if paren {
                    out.push('(');
                }
                self.write_prec(arena, x, tight, out);
                out.push(' ');
                out.push_str(op.symbol());
                out.push(' ');
                // Left-associative: a right operand of equal precedence needs parentheses.
                self.write_prec(arena, y, tight.max(p + 1), out);
                if paren {
                    out.push(')');
                }
            }
            Kind::Neg(x) => {
                out.push('-');
                self.write_prec(arena, x, 6, out);
            }
            Kind::Not(x) => {
                out.push('!');
                self.write_prec(arena, x, 6, out);
            }
            Kind::Call(name, args) => self.write_call(arena, name, arena.args(*args), out),
            Kind::Helper(h, args) => self.write_call(arena, h.name, arena.args(*args), out),
            Kind::Construct(ty, args) => {
                ty.write_wgsl(out);
                self.write_arguments(arena, arena.args(*args), out);
            }
            Kind::Swizzle(x, c) => {
                self.write_prec(arena, x, 7, out);
                out.push('.');
                out.push_str(c.as_str());
            }
            Kind::Index(x, i) => {
                self.write_prec(arena, x, 7, out);
                let _ = write!(out, "[{i}]");
            }
            Kind::Snippet(s, args) => {
                // One expression of unknown precedence: parenthesized inside others.
                if min > 0 {
                    out.push('(');
                }
                for p in s.pieces() {
                    match p {
                        Piece::Text(t) => out.push_str(t),
                        // Arguments are atomic or parenthesized.
                        Piece::Arg(i) => self.write_prec(arena, &arena.args(*args)[*i], 7, out),
                    }
                }
                if min > 0 {
                    out.push(')');
                }
            }
            Kind::Invalid(_) => out.push_str("sl_invalid"),
        }
    }

    fn write_call(&self, arena: &Arena, name: &str, args: &[Expr], out: &mut String) {
        out.push_str(name);
        self.write_arguments(arena, args, out);
    }

    fn write_arguments(&self, arena: &Arena, args: &[Expr], out: &mut String) {
        out.push('(');
        for (i, a) in args.iter().enumerate() {
            if i > 0 {
                out.push_str(", ");
            }
            self.write_prec(arena, a, 0, out);
        }
        out.push(')');
    }
}
