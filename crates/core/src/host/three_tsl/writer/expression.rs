//! TSL's spelling of naga's IR for the shared walk ([`crate::back::walk`]): each expression
//! as a TSL method chain or call, and the statements whose form is TSL's own.

use super::{Error, Held, Writer, contains_continue};
use crate::back::walk::{Bake, Line, Scope, Spelling, Spelt, Untranslated};
use crate::host::three_tsl::names::{js_name, math_name};
use naga::back::COMPONENTS;
use naga::{
    BinaryOperator as Bo, Block, Constant, DerivativeAxis, DerivativeControl, Expression, Function,
    GlobalVariable, Handle, Literal, MathFunction as Mf, Module, RelationalFunction, Scalar,
    ScalarKind, Span, Type, TypeInner, UnaryOperator, VectorSize,
};
use std::fmt::Write as _;

/// A module-scope error inside a function: its `what`, which the walk gives the function and
/// span.
impl From<Error> for Untranslated<Error> {
    fn from(e: Error) -> Self {
        Untranslated::What(e.what)
    }
}

impl<'a> Spelling<'a> for Writer<'a> {
    type Error = Error;
    const INDENT: &'static str = "  ";

    fn module(&self) -> &'a Module {
        self.module
    }

    fn unsupported(&self, function: &str, what: String, span: Option<Span>) -> Error {
        Error {
            function: function.to_string(),
            what,
            span: span.and_then(|s| s.to_range()),
        }
    }

    /// A value nothing reads is not declared.
    fn holds(&self, scope: &Scope<'a>, h: Handle<Expression>) -> bool {
        scope.ctx.info[h].ref_count > 0
    }

    /// A JS `const`: a node's `.toConst()` (a shader constant declared here), or its
    /// `varying()` where the reflection names the value as per vertex; objects as they are.
    fn bind(
        &mut self,
        scope: &Scope<'a>,
        h: Handle<Expression>,
        bake: Bake<'a>,
        value: &str,
        out: &mut String,
    ) -> Result<String, Error> {
        let n = js_name(&bake.hint(), &mut self.taken);
        let held = self.held(self.inner_of(scope, h));
        let per_vertex = matches!(bake, Bake::Named(name) if self.options.varyings.contains(name));
        let pad = Self::INDENT.repeat(scope.level);
        match held {
            Held::Node if per_vertex => {
                let varying = self.tsl("varying");
                let _ = writeln!(out, "{pad}const {n} = {varying}({value});");
            }
            Held::Node => {
                let _ = writeln!(out, "{pad}const {n} = {value}.toConst();");
            }
            _ => {
                let _ = writeln!(out, "{pad}const {n} = {value};");
            }
        }
        Ok(n)
    }

    fn line(&mut self, line: Line<'_>) -> String {
        match line {
            Line::If(c) => format!("{}({c}, () => {{", self.tsl("If")),
            Line::Else => "}).Else(() => {".into(),
            Line::EndIf => "});".into(),
            Line::Break => format!("{}();", self.tsl("Break")),
            Line::Continue => format!("{}();", self.tsl("Continue")),
            Line::Kill => format!("{}();", self.tsl("Discard")),
            Line::Store { pointer, value } => format!("{pointer}.assign({value});"),
        }
    }

    fn function_name(&self, function: Handle<Function>) -> String {
        self.function_names[&function].clone()
    }

    /// `Loop(() => { body; continuing; If(break_if, Break) })`: TSL's `Loop` is `while (true)`,
    /// so a `continue` would skip the continuing block, and is refused where there is one.
    fn write_loop(
        &mut self,
        scope: &mut Scope<'a>,
        body: &'a Block,
        continuing: &'a Block,
        break_if: Option<Handle<Expression>>,
        span: Span,
        out: &mut String,
    ) -> Result<(), Error> {
        if !continuing.is_empty() && contains_continue(body) {
            let what = "a `continue` in a loop with a continuing block".into();
            return Err(self.unsupported(&scope.name, what, Some(span)));
        }
        let pad = Self::INDENT.repeat(scope.level);
        let loop_ = self.tsl("Loop");
        let _ = writeln!(out, "{pad}{loop_}(() => {{");
        self.block(scope, body, out)?;
        self.block(scope, continuing, out)?;
        if let Some(b) = break_if {
            let c = self.expression(scope, b)?;
            let (if_, brk) = (self.tsl("If"), self.tsl("Break"));
            let _ = writeln!(out, "{pad}  {if_}({c}, () => {{ {brk}(); }});");
        }
        let _ = writeln!(out, "{pad}}});");
        Ok(())
    }

    /// Only a function's last statement returns (written by [`Writer`]'s function).
    fn write_return(
        &mut self,
        scope: &mut Scope<'a>,
        _value: Option<Handle<Expression>>,
        span: Span,
        _out: &mut String,
    ) -> Result<(), Error> {
        let what = "a return inside control flow".into();
        Err(self.unsupported(&scope.name, what, Some(span)))
    }

    fn literal(&mut self, l: Literal) -> Spelt<Error> {
        Ok(self.literal_node(l)?)
    }

    fn constant(&mut self, c: Handle<Constant>) -> Spelt<Error> {
        Ok(self.global_expression(self.module.constants[c].init, "a constant")?)
    }

    fn zero(&mut self, ty: Handle<Type>) -> Spelt<Error> {
        Ok(self.zero_value(ty, "a value")?)
    }

    fn compose(&mut self, ty: Handle<Type>, parts: &[String]) -> Spelt<Error> {
        Ok(self.composite(ty, parts)?)
    }

    fn global(&mut self, g: Handle<GlobalVariable>) -> Spelt<Error> {
        match self.global_names.get(&g) {
            Some(n) => Ok(n.clone()),
            None => Err("a bound global".into()),
        }
    }

    fn access(
        &mut self,
        scope: &Scope<'a>,
        base: Handle<Expression>,
        b: &str,
        i: &str,
    ) -> Spelt<Error> {
        match self.held_base(scope, base) {
            Held::Node | Held::Pointer => Ok(format!("{b}.element({i})")),
            other => Err(format!("a dynamic index into {other:?}").into()),
        }
    }

    fn access_index(
        &mut self,
        scope: &Scope<'a>,
        base: Handle<Expression>,
        b: &str,
        index: u32,
    ) -> Spelt<Error> {
        let inner = self.inner_of(scope, base);
        let pointee = match *inner {
            TypeInner::Pointer { base, .. } => &self.module.types[base].inner,
            ref other => other,
        };
        Ok(match *pointee {
            TypeInner::Vector { .. } | TypeInner::ValuePointer { size: Some(_), .. } => {
                let c = COMPONENTS
                    .get(index as usize)
                    .ok_or_else(|| format!("component {index}"))?;
                format!("{b}.{c}")
            }
            TypeInner::Matrix { .. } => format!("{b}.element({}({index}))", self.tsl("int")),
            TypeInner::Struct { ref members, .. } => {
                let m = members
                    .get(index as usize)
                    .and_then(|m| m.name.as_deref())
                    .ok_or_else(|| format!("struct member {index}"))?;
                if matches!(inner, TypeInner::Pointer { .. }) {
                    return Err("a member of a struct variable".into());
                }
                format!("{b}.{m}")
            }
            TypeInner::Array { base: element, .. } => match self.module.types[element].inner {
                TypeInner::Struct { .. } => format!("{b}[{index}]"),
                _ => format!("{b}.element({}({index}))", self.tsl("int")),
            },
            ref other => return Err(format!("an index into {other:?}").into()),
        })
    }

    fn splat(&mut self, size: VectorSize, scalar: Scalar, v: &str) -> Spelt<Error> {
        Ok(format!("{}({v})", self.vector_ctor(size, scalar.kind)))
    }

    fn image(&mut self, scope: &mut Scope<'a>, e: &'a Expression) -> Spelt<Error> {
        match *e {
            Expression::ImageSample {
                image,
                coordinate,
                array_index,
                offset,
                level,
                depth_ref,
                gather,
                ..
            } => {
                if array_index.is_some()
                    || offset.is_some()
                    || depth_ref.is_some()
                    || gather.is_some()
                {
                    return Err(
                        "a texture sample with an array index, offset, depth reference or gather"
                            .into(),
                    );
                }
                let t = self.operand(scope, image)?;
                let c = self.operand(scope, coordinate)?;
                let sample = format!("{t}.sample({c})");
                Ok(match level {
                    naga::SampleLevel::Auto => sample,
                    naga::SampleLevel::Zero => format!("{sample}.level({}(0))", self.tsl("float")),
                    naga::SampleLevel::Exact(l) => {
                        format!("{sample}.level({})", self.operand(scope, l)?)
                    }
                    naga::SampleLevel::Bias(b) => {
                        format!("{sample}.bias({})", self.operand(scope, b)?)
                    }
                    naga::SampleLevel::Gradient { x, y } => {
                        let (x, y) = (self.operand(scope, x)?, self.operand(scope, y)?);
                        format!("{sample}.grad({x}, {y})")
                    }
                })
            }
            Expression::ImageQuery {
                image,
                query: naga::ImageQuery::Size { level },
            } => {
                let t = self.operand(scope, image)?;
                let l = match level {
                    Some(l) => self.operand(scope, l)?,
                    None => format!("{}(0)", self.tsl("int")),
                };
                Ok(format!("{}({t}, {l})", self.tsl("textureSize")))
            }
            ref other => Err(Untranslated::expression(other)),
        }
    }

    fn unary(
        &mut self,
        _: &Scope<'a>,
        op: UnaryOperator,
        _: Handle<Expression>,
        v: &str,
    ) -> Spelt<Error> {
        Ok(match op {
            UnaryOperator::Negate => format!("{v}.negate()"),
            UnaryOperator::LogicalNot => format!("{v}.not()"),
            UnaryOperator::BitwiseNot => format!("{v}.bitNot()"),
        })
    }

    fn binary(
        &mut self,
        scope: &Scope<'a>,
        op: Bo,
        left: Handle<Expression>,
        l: &str,
        r: &str,
    ) -> Spelt<Error> {
        let inner = self.inner_of(scope, left);
        let float = matches!(inner.scalar_kind(), Some(ScalarKind::Float));
        let boolean = inner.scalar_kind() == Some(ScalarKind::Bool);
        let method = match op {
            Bo::Add => "add",
            Bo::Subtract => "sub",
            Bo::Multiply => "mul",
            Bo::Divide => "div",
            // WGSL's % truncates (x - y * trunc(x / y)); GLSL's mod floors: say it.
            Bo::Modulo if float => {
                let trunc = self.tsl("trunc");
                return Ok(format!("{l}.sub({r}.mul({trunc}({l}.div({r}))))"));
            }
            Bo::Modulo => "mod",
            Bo::Equal => "equal",
            Bo::NotEqual => "notEqual",
            Bo::Less => "lessThan",
            Bo::LessEqual => "lessThanEqual",
            Bo::Greater => "greaterThan",
            Bo::GreaterEqual => "greaterThanEqual",
            Bo::And | Bo::LogicalAnd if boolean => "and",
            Bo::InclusiveOr | Bo::LogicalOr if boolean => "or",
            Bo::ExclusiveOr if boolean => "xor",
            Bo::And => "bitAnd",
            Bo::InclusiveOr => "bitOr",
            Bo::ExclusiveOr => "bitXor",
            Bo::ShiftLeft => "shiftLeft",
            Bo::ShiftRight => "shiftRight",
            Bo::LogicalAnd | Bo::LogicalOr => {
                return Err(format!("{op:?} on non-booleans").into());
            }
        };
        let comparison = matches!(
            op,
            Bo::Equal | Bo::NotEqual | Bo::Less | Bo::LessEqual | Bo::Greater | Bo::GreaterEqual
        );
        if comparison && !matches!(inner, TypeInner::Scalar(_)) {
            return Err("a component-wise comparison".into());
        }
        Ok(format!("{l}.{method}({r})"))
    }

    fn select(
        &mut self,
        scope: &Scope<'a>,
        condition: Handle<Expression>,
        _: Handle<Expression>,
        [c, a, r]: [&str; 3],
    ) -> Spelt<Error> {
        if !matches!(self.inner_of(scope, condition), TypeInner::Scalar(_)) {
            return Err("a component-wise select".into());
        }
        Ok(format!("{}({c}, {a}, {r})", self.tsl("select")))
    }

    fn derivative(&mut self, axis: DerivativeAxis, _: DerivativeControl, v: &str) -> Spelt<Error> {
        let f = match axis {
            DerivativeAxis::X => self.tsl("dFdx"),
            DerivativeAxis::Y => self.tsl("dFdy"),
            DerivativeAxis::Width => self.tsl("fwidth"),
        };
        Ok(format!("{f}({v})"))
    }

    fn relational(&mut self, fun: RelationalFunction, v: &str) -> Spelt<Error> {
        let f = match fun {
            RelationalFunction::All => self.tsl("all"),
            RelationalFunction::Any => self.tsl("any"),
            other => return Err(format!("the relational {other:?}").into()),
        };
        Ok(format!("{f}({v})"))
    }

    fn math(
        &mut self,
        _: &Scope<'a>,
        fun: Mf,
        _: Handle<Expression>,
        args: &[String],
    ) -> Spelt<Error> {
        if fun == Mf::Fma {
            return Ok(format!("{}.mul({}).add({})", args[0], args[1], args[2]));
        }
        let Some(f) = math_name(fun) else {
            return Err(format!("the math function {fun:?}").into());
        };
        Ok(format!("{}({})", self.tsl(f), args.join(", ")))
    }

    /// Conversions only: TSL has no bit casts.
    fn cast(
        &mut self,
        scope: &Scope<'a>,
        expr: Handle<Expression>,
        kind: ScalarKind,
        convert: Option<u8>,
        v: &str,
    ) -> Spelt<Error> {
        if convert.is_none() {
            return Err("the expression As".into());
        }
        Ok(match *self.inner_of(scope, expr) {
            TypeInner::Vector { size, .. } => format!("{}({v})", self.vector_ctor(size, kind)),
            _ => format!("{}({v})", self.scalar_ctor(kind)),
        })
    }
}

impl<'a> Writer<'a> {
    /// How the value (or what the pointer points at) of `base` is held.
    fn held_base(&self, scope: &Scope<'a>, base: Handle<Expression>) -> Held {
        match *self.inner_of(scope, base) {
            TypeInner::Pointer { base, .. } => match self.held(&self.module.types[base].inner) {
                Held::Node => Held::Pointer,
                other => other,
            },
            TypeInner::ValuePointer { .. } => Held::Pointer,
            ref other => self.held(other),
        }
    }
}
