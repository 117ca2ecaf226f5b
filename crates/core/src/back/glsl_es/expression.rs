//! GLSL's spelling of naga's IR for the shared walk ([`crate::back::walk`]): expressions as
//! naga's GLSL writer spells them, and the statements whose form is GLSL's own.

use super::names::math_name;
use super::types::{literal, scalar_name, vector_prefix};
use super::writer::{INDENT, Writer};
use super::{Error, Version};
use crate::back::walk::{Bake, Line, Scope, Spelling, Spelt, Untranslated};
use naga::back::{COMPONENTS, FunctionType};
use naga::proc::{NameKey, TypeResolution};
use naga::{
    BinaryOperator as Bo, Block, Constant, DerivativeAxis, DerivativeControl, Expression, Function,
    GlobalVariable, Handle, ImageDimension, MathFunction as Mf, Module, RelationalFunction, Scalar,
    ScalarKind, Span, Type, TypeInner, UnaryOperator, VectorSize,
};
use std::fmt::Write as _;

/// A module-scope error inside a function: its `what`, which the walk gives the function and
/// span; an interface error as it is.
impl From<Error> for Untranslated<Error> {
    fn from(e: Error) -> Self {
        match e {
            Error::Unsupported { what, .. } => Untranslated::What(what),
            other => Untranslated::Error(other),
        }
    }
}

impl<'a> Spelling<'a> for Writer<'a> {
    type Error = Error;
    const INDENT: &'static str = INDENT;

    fn module(&self) -> &'a Module {
        self.module
    }

    fn unsupported(&self, function: &str, what: String, span: Option<Span>) -> Error {
        Error::Unsupported {
            function: function.to_string(),
            what,
            span: span.and_then(|s| s.to_range()),
        }
    }

    /// GLSL has no pointer variables: an access chain is written where it is used.
    fn holds(&self, scope: &Scope<'a>, h: Handle<Expression>) -> bool {
        self.inner_of(scope, h).pointer_space().is_none()
    }

    fn bind(
        &mut self,
        scope: &Scope<'a>,
        h: Handle<Expression>,
        bake: Bake<'a>,
        value: &str,
        out: &mut String,
    ) -> Result<String, Error> {
        let name = match bake {
            Bake::Named(name) => self.namer.call(name),
            Bake::Temporary(_) => bake.hint(),
        };
        let decl = self.resolved_declaration(&scope.ctx.info[h].ty, &name)?;
        let pad = INDENT.repeat(scope.level);
        let _ = writeln!(out, "{pad}{decl} = {value};");
        Ok(name)
    }

    fn line(&mut self, line: Line<'_>) -> String {
        match line {
            Line::If(c) => format!("if ({c}) {{"),
            Line::Else => "} else {".into(),
            Line::EndIf => "}".into(),
            Line::Break => "break;".into(),
            Line::Continue => "continue;".into(),
            Line::Kill => "discard;".into(),
            Line::Store { pointer, value } => format!("{pointer} = {value};"),
        }
    }

    fn function_name(&self, function: Handle<Function>) -> String {
        self.names[&NameKey::Function(function)].clone()
    }

    /// GLSL has no separate samplers: the image argument is the combined one.
    fn passes(&self, argument: &TypeInner) -> bool {
        !matches!(argument, TypeInner::Sampler { .. })
    }

    fn write_loop(
        &mut self,
        scope: &mut Scope<'a>,
        body: &'a Block,
        continuing: &'a Block,
        break_if: Option<Handle<Expression>>,
        _span: Span,
        out: &mut String,
    ) -> Result<(), Error> {
        self.loop_statement(scope, body, continuing, break_if, out)
    }

    fn write_return(
        &mut self,
        scope: &mut Scope<'a>,
        value: Option<Handle<Expression>>,
        _span: Span,
        out: &mut String,
    ) -> Result<(), Error> {
        self.return_statement(scope, value, out)
    }

    fn literal(&mut self, l: naga::Literal) -> Spelt<Error> {
        Ok(literal(l)?)
    }

    fn constant(&mut self, c: Handle<Constant>) -> Spelt<Error> {
        Ok(match self.module.constants[c].name {
            Some(_) => self.names[&NameKey::Constant(c)].clone(),
            None => self.const_expression(self.module.constants[c].init)?,
        })
    }

    fn zero(&mut self, ty: Handle<Type>) -> Spelt<Error> {
        Ok(self.zero_value(ty)?)
    }

    fn compose(&mut self, ty: Handle<Type>, parts: &[String]) -> Spelt<Error> {
        Ok(format!("{}({})", self.compose_type(ty)?, parts.join(", ")))
    }

    fn global(&mut self, g: Handle<GlobalVariable>) -> Spelt<Error> {
        match self.global_names.get(&g) {
            Some(name) => Ok(name.clone()),
            None => {
                let var = &self.module.global_variables[g];
                Err(Untranslated::Error(Error::Interface(format!(
                    "does not name the binding `{}`",
                    var.name.as_deref().unwrap_or("unnamed")
                ))))
            }
        }
    }

    fn access(&mut self, _: &Scope<'a>, _: Handle<Expression>, b: &str, i: &str) -> Spelt<Error> {
        Ok(format!("{b}[{i}]"))
    }

    fn access_index(
        &mut self,
        scope: &Scope<'a>,
        base: Handle<Expression>,
        b: &str,
        index: u32,
    ) -> Spelt<Error> {
        let mut inner = self.inner_of(scope, base);
        if let TypeInner::Pointer { base, .. } = *inner {
            inner = &self.module.types[base].inner;
        }
        Ok(match *inner {
            TypeInner::Vector { .. } => {
                let c = COMPONENTS
                    .get(index as usize)
                    .ok_or_else(|| format!("the vector component {index}"))?;
                format!("{b}.{c}")
            }
            TypeInner::Struct { .. } => {
                let ty = match scope.ctx.info[base].ty {
                    TypeResolution::Handle(t) => match self.module.types[t].inner {
                        TypeInner::Pointer { base, .. } => base,
                        _ => t,
                    },
                    TypeResolution::Value(TypeInner::Pointer { base, .. }) => base,
                    TypeResolution::Value(_) => {
                        return Err("a member of an unnamed struct".into());
                    }
                };
                format!("{b}.{}", self.names[&NameKey::StructMember(ty, index)])
            }
            _ => format!("{b}[{index}]"),
        })
    }

    fn splat(&mut self, size: VectorSize, scalar: Scalar, v: &str) -> Spelt<Error> {
        Ok(format!("{}vec{}({v})", vector_prefix(scalar)?, size as u8))
    }

    fn image(&mut self, scope: &mut Scope<'a>, e: &'a Expression) -> Spelt<Error> {
        match *e {
            Expression::ImageSample {
                image,
                sampler,
                gather,
                coordinate,
                array_index,
                offset,
                level,
                depth_ref,
                ..
            } => {
                if gather.is_some() {
                    return Err("a texture gather".into());
                }
                if let (Expression::GlobalVariable(t), Expression::GlobalVariable(s)) = (
                    &scope.function.expressions[image],
                    &scope.function.expressions[sampler],
                ) && *self.pairs.entry(*t).or_insert(*s) != *s
                {
                    return Err("a texture sampled with two samplers".into());
                }
                let t = self.operand(scope, image)?;
                let TypeInner::Image { dim, arrayed, .. } = *self.inner_of(scope, image) else {
                    return Err("a sample of a non-image".into());
                };
                let size = match dim {
                    ImageDimension::D2 => 2,
                    _ => 3,
                } + usize::from(arrayed)
                    + usize::from(depth_ref.is_some());
                let mut c = vec![self.operand(scope, coordinate)?];
                if let Some(a) = array_index {
                    let a = self.operand(scope, a)?;
                    c.push(format!("float({a})"));
                }
                if let Some(d) = depth_ref {
                    if !matches!(level, naga::SampleLevel::Auto) {
                        return Err("a depth comparison with an explicit level".into());
                    }
                    c.push(self.operand(scope, d)?);
                }
                let coord = format!("vec{size}({})", c.join(", "));
                let offset = match offset {
                    Some(o) => Some(self.const_expression(o)?),
                    None => None,
                };
                let suffix = if offset.is_some() { "Offset" } else { "" };
                let mut args = vec![t, coord];
                let f = match level {
                    naga::SampleLevel::Auto => "texture",
                    naga::SampleLevel::Bias(_) => "texture",
                    naga::SampleLevel::Zero | naga::SampleLevel::Exact(_) => "textureLod",
                    naga::SampleLevel::Gradient { .. } => "textureGrad",
                };
                match level {
                    naga::SampleLevel::Auto | naga::SampleLevel::Bias(_) => {}
                    naga::SampleLevel::Zero => args.push("0.0".into()),
                    naga::SampleLevel::Exact(l) => args.push(self.operand(scope, l)?),
                    naga::SampleLevel::Gradient { x, y } => {
                        args.push(self.operand(scope, x)?);
                        args.push(self.operand(scope, y)?);
                    }
                }
                args.extend(offset);
                if let naga::SampleLevel::Bias(b) = level {
                    args.push(self.operand(scope, b)?);
                }
                Ok(format!("{f}{suffix}({})", args.join(", ")))
            }
            Expression::ImageQuery { image, query } => {
                let t = self.operand(scope, image)?;
                let TypeInner::Image { dim, .. } = *self.inner_of(scope, image) else {
                    return Err("a query of a non-image".into());
                };
                let naga::ImageQuery::Size { level } = query else {
                    return Err(format!("the image query {query:?}").into());
                };
                let l = match level {
                    Some(l) => {
                        let text = self.operand(scope, l)?;
                        match self.inner_of(scope, l).scalar_kind() {
                            Some(ScalarKind::Sint) => text,
                            _ => format!("int({text})"),
                        }
                    }
                    None => "0".into(),
                };
                Ok(match dim {
                    ImageDimension::D3 => format!("uvec3(textureSize({t}, {l}).xyz)"),
                    _ => format!("uvec2(textureSize({t}, {l}).xy)"),
                })
            }
            Expression::ImageLoad {
                image,
                coordinate,
                array_index: None,
                sample: None,
                level: Some(level),
            } => {
                let t = self.operand(scope, image)?;
                let c = self.operand(scope, coordinate)?;
                let l = self.operand(scope, level)?;
                let size = match *self.inner_of(scope, coordinate) {
                    TypeInner::Vector { size, .. } => size as u8,
                    _ => 1,
                };
                let ivec = if size == 1 {
                    "int".into()
                } else {
                    format!("ivec{size}")
                };
                Ok(format!("texelFetch({t}, {ivec}({c}), int({l}))"))
            }
            ref other => Err(Untranslated::expression(other)),
        }
    }

    fn unary(
        &mut self,
        scope: &Scope<'a>,
        op: UnaryOperator,
        expr: Handle<Expression>,
        v: &str,
    ) -> Spelt<Error> {
        let vector = matches!(self.inner_of(scope, expr), TypeInner::Vector { .. });
        Ok(match op {
            UnaryOperator::Negate => format!("-({v})"),
            UnaryOperator::LogicalNot if vector => format!("not({v})"),
            UnaryOperator::LogicalNot => format!("!({v})"),
            UnaryOperator::BitwiseNot => format!("~({v})"),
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
        let vector = matches!(inner, TypeInner::Vector { .. });
        let kind = inner.scalar_kind();
        let compare = match op {
            Bo::Equal => Some("equal"),
            Bo::NotEqual => Some("notEqual"),
            Bo::Less => Some("lessThan"),
            Bo::LessEqual => Some("lessThanEqual"),
            Bo::Greater => Some("greaterThan"),
            Bo::GreaterEqual => Some("greaterThanEqual"),
            _ => None,
        };
        if let (Some(f), true) = (compare, vector) {
            return Ok(format!("{f}({l}, {r})"));
        }
        let bool_op = kind == Some(ScalarKind::Bool);
        let symbol = match op {
            Bo::Add => "+",
            Bo::Subtract => "-",
            Bo::Multiply => "*",
            Bo::Divide => "/",
            // WGSL's % truncates; GLSL's mod floors and its % is integer only.
            Bo::Modulo if kind == Some(ScalarKind::Float) => {
                return Ok(format!("({l} - {r} * trunc({l} / {r}))"));
            }
            Bo::Modulo => "%",
            Bo::Equal => "==",
            Bo::NotEqual => "!=",
            Bo::Less => "<",
            Bo::LessEqual => "<=",
            Bo::Greater => ">",
            Bo::GreaterEqual => ">=",
            _ if bool_op && vector => return Err(format!("{op:?} on boolean vectors").into()),
            Bo::And | Bo::LogicalAnd if bool_op => "&&",
            Bo::InclusiveOr | Bo::LogicalOr if bool_op => "||",
            Bo::ExclusiveOr if bool_op => "!=",
            Bo::And => "&",
            Bo::InclusiveOr => "|",
            Bo::ExclusiveOr => "^",
            Bo::ShiftLeft => "<<",
            Bo::ShiftRight => ">>",
            Bo::LogicalAnd | Bo::LogicalOr => {
                return Err(format!("{op:?} on non-booleans").into());
            }
        };
        Ok(format!("({l} {symbol} {r})"))
    }

    fn select(
        &mut self,
        scope: &Scope<'a>,
        condition: Handle<Expression>,
        accept: Handle<Expression>,
        [c, a, r]: [&str; 3],
    ) -> Spelt<Error> {
        match *self.inner_of(scope, condition) {
            TypeInner::Scalar(_) => Ok(format!("({c} ? {a} : {r})")),
            _ if self.inner_of(scope, accept).scalar_kind() == Some(ScalarKind::Float) => {
                Ok(format!("mix({r}, {a}, {c})"))
            }
            _ => Err("a component-wise select of non-floats".into()),
        }
    }

    fn derivative(
        &mut self,
        axis: DerivativeAxis,
        ctrl: DerivativeControl,
        v: &str,
    ) -> Spelt<Error> {
        let f = match axis {
            DerivativeAxis::X => "dFdx",
            DerivativeAxis::Y => "dFdy",
            DerivativeAxis::Width => "fwidth",
        };
        let control = match (self.options.version, ctrl) {
            (Version::Es300, _) | (Version::Core450, DerivativeControl::None) => "",
            (Version::Core450, DerivativeControl::Coarse) => "Coarse",
            (Version::Core450, DerivativeControl::Fine) => "Fine",
        };
        Ok(format!("{f}{control}({v})"))
    }

    fn relational(&mut self, fun: RelationalFunction, v: &str) -> Spelt<Error> {
        let f = match fun {
            RelationalFunction::All => "all",
            RelationalFunction::Any => "any",
            RelationalFunction::IsNan => "isnan",
            RelationalFunction::IsInf => "isinf",
        };
        Ok(format!("{f}({v})"))
    }

    fn math(
        &mut self,
        scope: &Scope<'a>,
        fun: Mf,
        arg: Handle<Expression>,
        args: &[String],
    ) -> Spelt<Error> {
        let es = self.options.version == Version::Es300;
        let integer = !matches!(
            self.inner_of(scope, arg).scalar_kind(),
            Some(ScalarKind::Float)
        );
        Ok(match fun {
            Mf::Saturate => match *self.inner_of(scope, arg) {
                TypeInner::Vector { size, .. } => {
                    let n = size as u8;
                    format!("clamp({}, vec{n}(0.0), vec{n}(1.0))", args[0])
                }
                _ => format!("clamp({}, 0.0, 1.0)", args[0]),
            },
            Mf::Fma if es => format!("({} * {} + {})", args[0], args[1], args[2]),
            Mf::Fma => format!("fma({})", args.join(", ")),
            Mf::Ldexp if !es => format!("ldexp({})", args.join(", ")),
            Mf::Dot if integer => return Err("an integer dot product".into()),
            _ => {
                let name = math_name(fun).ok_or_else(|| format!("the math function {fun:?}"))?;
                format!("{name}({})", args.join(", "))
            }
        })
    }

    fn cast(
        &mut self,
        scope: &Scope<'a>,
        expr: Handle<Expression>,
        kind: ScalarKind,
        convert: Option<u8>,
        v: &str,
    ) -> Spelt<Error> {
        let inner = self.inner_of(scope, expr);
        let Some(from) = inner.scalar() else {
            return Err("a cast of a non-scalar, non-vector".into());
        };
        let ctor = |k: ScalarKind| -> Result<String, String> {
            let s = Scalar { kind: k, width: 4 };
            match *inner {
                TypeInner::Vector { size, .. } => Ok(format!(
                    "{}vec{}",
                    vector_prefix(s).map_err(|_| format!("a cast to {k:?}"))?,
                    size as u8
                )),
                _ => scalar_name(s)
                    .map(String::from)
                    .map_err(|_| format!("a cast to {k:?}")),
            }
        };
        Ok(match convert {
            Some(_) => format!("{}({v})", ctor(kind)?),
            None => match (from.kind, kind) {
                (a, b) if a == b => v.to_string(),
                (ScalarKind::Float, ScalarKind::Sint) => format!("floatBitsToInt({v})"),
                (ScalarKind::Float, ScalarKind::Uint) => format!("floatBitsToUint({v})"),
                (ScalarKind::Sint, ScalarKind::Float) => format!("intBitsToFloat({v})"),
                (ScalarKind::Uint, ScalarKind::Float) => format!("uintBitsToFloat({v})"),
                (ScalarKind::Sint | ScalarKind::Uint, ScalarKind::Sint | ScalarKind::Uint) => {
                    format!("{}({v})", ctor(kind)?)
                }
                (a, b) => return Err(format!("a bit cast from {a:?} to {b:?}").into()),
            },
        })
    }
}

impl<'a> Writer<'a> {
    /// The scope of function `ty`: its arguments and locals named as [`Writer`] named them.
    pub(super) fn scope(
        &self,
        ty: FunctionType,
        f: &'a Function,
        info: &'a naga::valid::FunctionInfo,
    ) -> Scope<'a> {
        let name = match ty {
            FunctionType::EntryPoint(i) => self.module.entry_points[i as usize].name.clone(),
            FunctionType::Function(_) => f.name.clone().unwrap_or_default(),
        };
        let mut scope = Scope::new(ty, f, info, name, 1);
        scope.arguments = (0..f.arguments.len() as u32)
            .map(|i| self.names[&scope.ctx.argument_key(i)].clone())
            .collect();
        for (h, _) in f.local_variables.iter() {
            let name = self.names[&scope.ctx.name_key(h)].clone();
            scope.locals.insert(h, name);
        }
        scope
    }
}
