//! Expressions: each naga expression as a TSL method chain or call.

use super::{Error, FunctionCx, Held, Writer, expression_name, size_of};
use crate::host::three_tsl::names::math_name;
use naga::proc::TypeResolution;
use naga::{
    BinaryOperator as Bo, Expression, Handle, MathFunction as Mf, Module, ScalarKind, TypeInner,
    UnaryOperator,
};

impl<'a> Writer<'a> {
    /// The JS text of expression `h` (written once, then reused).
    pub(super) fn expression(
        &mut self,
        cx: &mut FunctionCx<'a>,
        h: Handle<Expression>,
    ) -> Result<String, Error> {
        if let Some(text) = &cx.exprs[h.index()] {
            return Ok(text.clone());
        }
        let text = self.write_expression(cx, h)?;
        cx.exprs[h.index()] = Some(text.clone());
        Ok(text)
    }

    pub(super) fn inner_of(&self, cx: &FunctionCx<'a>, h: Handle<Expression>) -> &'a TypeInner {
        let module: &'a Module = self.module;
        let res: &'a TypeResolution = &cx.info[h].ty;
        res.inner_with(&module.types)
    }

    fn write_expression(
        &mut self,
        cx: &mut FunctionCx<'a>,
        h: Handle<Expression>,
    ) -> Result<String, Error> {
        let span = cx.function.expressions.get_span(h);
        let unsupported = |cx: &FunctionCx<'a>, what: String| cx.error(what, Some(span));
        let e = &cx.function.expressions[h];
        Ok(match *e {
            Expression::Literal(l) => self.literal(l).map_err(|w| unsupported(cx, w))?,
            Expression::Constant(c) => self
                .global_expression(self.module.constants[c].init, "a constant")
                .map_err(|e| unsupported(cx, e.what))?,
            Expression::ZeroValue(ty) => self
                .zero(ty, "a value")
                .map_err(|e| unsupported(cx, e.what))?,
            Expression::Compose { ty, ref components } => {
                let parts = components
                    .iter()
                    .map(|c| self.expression(cx, *c))
                    .collect::<Result<Vec<_>, _>>()?;
                self.compose(ty, &parts, &cx.name)
                    .map_err(|e| unsupported(cx, e.what))?
            }
            Expression::Access { base, index } => {
                let b = self.expression(cx, base)?;
                let i = self.expression(cx, index)?;
                match self.held_base(cx, base) {
                    Held::Node | Held::Pointer => format!("{b}.element({i})"),
                    other => {
                        return Err(unsupported(cx, format!("a dynamic index into {other:?}")));
                    }
                }
            }
            Expression::AccessIndex { base, index } => {
                let b = self.expression(cx, base)?;
                self.access_index(cx, base, &b, index)
                    .map_err(|w| unsupported(cx, w))?
            }
            Expression::Splat { size, value } => {
                let v = self.expression(cx, value)?;
                let kind = match self.inner_of(cx, value) {
                    TypeInner::Scalar(s) => s.kind,
                    _ => ScalarKind::Float,
                };
                format!("{}({v})", self.vector_ctor(size, kind))
            }
            Expression::Swizzle {
                size,
                vector,
                pattern,
            } => {
                let v = self.expression(cx, vector)?;
                let p: String = pattern[..size_of(size)]
                    .iter()
                    .map(|c| ['x', 'y', 'z', 'w'][*c as usize])
                    .collect();
                format!("{v}.{p}")
            }
            Expression::FunctionArgument(_) => {
                return Err(unsupported(cx, "an unnamed argument".into()));
            }
            Expression::GlobalVariable(g) => match self.global_names.get(&g) {
                Some(n) => n.clone(),
                None => return Err(unsupported(cx, "a bound global".into())),
            },
            Expression::LocalVariable(l) => cx.locals[&l].clone(),
            Expression::Load { pointer } => self.expression(cx, pointer)?,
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
                    return Err(unsupported(
                        cx,
                        "a texture sample with an array index, offset, depth reference or gather"
                            .into(),
                    ));
                }
                let t = self.expression(cx, image)?;
                let c = self.expression(cx, coordinate)?;
                let sample = format!("{t}.sample({c})");
                match level {
                    naga::SampleLevel::Auto => sample,
                    naga::SampleLevel::Zero => format!("{sample}.level({}(0))", self.tsl("float")),
                    naga::SampleLevel::Exact(l) => {
                        format!("{sample}.level({})", self.expression(cx, l)?)
                    }
                    naga::SampleLevel::Bias(b) => {
                        format!("{sample}.bias({})", self.expression(cx, b)?)
                    }
                    naga::SampleLevel::Gradient { x, y } => {
                        let (x, y) = (self.expression(cx, x)?, self.expression(cx, y)?);
                        format!("{sample}.grad({x}, {y})")
                    }
                }
            }
            Expression::ImageQuery {
                image,
                query: naga::ImageQuery::Size { level },
            } => {
                let t = self.expression(cx, image)?;
                let l = match level {
                    Some(l) => self.expression(cx, l)?,
                    None => format!("{}(0)", self.tsl("int")),
                };
                format!("{}({t}, {l})", self.tsl("textureSize"))
            }
            Expression::Unary { op, expr } => {
                let v = self.expression(cx, expr)?;
                match op {
                    UnaryOperator::Negate => format!("{v}.negate()"),
                    UnaryOperator::LogicalNot => format!("{v}.not()"),
                    UnaryOperator::BitwiseNot => format!("{v}.bitNot()"),
                }
            }
            Expression::Binary { op, left, right } => {
                let l = self.expression(cx, left)?;
                let r = self.expression(cx, right)?;
                let float = matches!(
                    self.inner_of(cx, left).scalar_kind(),
                    Some(ScalarKind::Float)
                );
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
                    Bo::And | Bo::LogicalAnd if self.is_bool(cx, left) => "and",
                    Bo::InclusiveOr | Bo::LogicalOr if self.is_bool(cx, left) => "or",
                    Bo::ExclusiveOr if self.is_bool(cx, left) => "xor",
                    Bo::And => "bitAnd",
                    Bo::InclusiveOr => "bitOr",
                    Bo::ExclusiveOr => "bitXor",
                    Bo::ShiftLeft => "shiftLeft",
                    Bo::ShiftRight => "shiftRight",
                    Bo::LogicalAnd | Bo::LogicalOr => {
                        return Err(unsupported(cx, format!("{op:?} on non-booleans")));
                    }
                };
                if matches!(
                    op,
                    Bo::Equal
                        | Bo::NotEqual
                        | Bo::Less
                        | Bo::LessEqual
                        | Bo::Greater
                        | Bo::GreaterEqual
                ) && !matches!(self.inner_of(cx, left), TypeInner::Scalar(_))
                {
                    return Err(unsupported(cx, "a component-wise comparison".into()));
                }
                format!("{l}.{method}({r})")
            }
            Expression::Select {
                condition,
                accept,
                reject,
            } => {
                if !matches!(self.inner_of(cx, condition), TypeInner::Scalar(_)) {
                    return Err(unsupported(cx, "a component-wise select".into()));
                }
                let c = self.expression(cx, condition)?;
                let a = self.expression(cx, accept)?;
                let r = self.expression(cx, reject)?;
                format!("{}({c}, {a}, {r})", self.tsl("select"))
            }
            Expression::Derivative { axis, expr, .. } => {
                let v = self.expression(cx, expr)?;
                let f = match axis {
                    naga::DerivativeAxis::X => self.tsl("dFdx"),
                    naga::DerivativeAxis::Y => self.tsl("dFdy"),
                    naga::DerivativeAxis::Width => self.tsl("fwidth"),
                };
                format!("{f}({v})")
            }
            Expression::Relational { fun, argument } => {
                let v = self.expression(cx, argument)?;
                let f = match fun {
                    naga::RelationalFunction::All => self.tsl("all"),
                    naga::RelationalFunction::Any => self.tsl("any"),
                    other => return Err(unsupported(cx, format!("the relational {other:?}"))),
                };
                format!("{f}({v})")
            }
            Expression::Math {
                fun,
                arg,
                arg1,
                arg2,
                arg3,
            } => {
                let mut args = vec![self.expression(cx, arg)?];
                for a in [arg1, arg2, arg3].into_iter().flatten() {
                    args.push(self.expression(cx, a)?);
                }
                if fun == Mf::Fma {
                    return Ok(format!("{}.mul({}).add({})", args[0], args[1], args[2]));
                }
                let Some(f) = math_name(fun) else {
                    return Err(unsupported(cx, format!("the math function {fun:?}")));
                };
                format!("{}({})", self.tsl(f), args.join(", "))
            }
            Expression::As {
                expr,
                kind,
                convert: Some(_),
            } => {
                let v = self.expression(cx, expr)?;
                match *self.inner_of(cx, expr) {
                    TypeInner::Vector { size, .. } => {
                        format!("{}({v})", self.vector_ctor(size, kind))
                    }
                    _ => format!("{}({v})", self.scalar_ctor(kind)),
                }
            }
            Expression::CallResult(_) => {
                return Err(unsupported(cx, "a call result before its call".into()));
            }
            ref other => {
                return Err(unsupported(
                    cx,
                    format!("the expression {}", expression_name(other)),
                ));
            }
        })
    }

    fn is_bool(&self, cx: &FunctionCx<'a>, h: Handle<Expression>) -> bool {
        self.inner_of(cx, h).scalar_kind() == Some(ScalarKind::Bool)
    }

    /// How the value (or what the pointer points at) of `base` is held.
    fn held_base(&self, cx: &FunctionCx<'a>, base: Handle<Expression>) -> Held {
        let inner = self.inner_of(cx, base);
        match *inner {
            TypeInner::Pointer { base, .. } => match self.held(&self.module.types[base].inner) {
                Held::Node => Held::Pointer,
                other => other,
            },
            TypeInner::ValuePointer { .. } => Held::Pointer,
            ref other => self.held(other),
        }
    }

    fn access_index(
        &mut self,
        cx: &FunctionCx<'a>,
        base: Handle<Expression>,
        b: &str,
        index: u32,
    ) -> Result<String, String> {
        let inner = self.inner_of(cx, base);
        let pointee = match *inner {
            TypeInner::Pointer { base, .. } => &self.module.types[base].inner,
            ref other => other,
        };
        Ok(match *pointee {
            TypeInner::Vector { .. } | TypeInner::ValuePointer { size: Some(_), .. } => {
                let c = ["x", "y", "z", "w"]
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
            ref other => return Err(format!("an index into {other:?}")),
        })
    }
}
