//! Types and expressions, spelt as naga's GLSL writer spells them.

use super::Error;
use super::Version;
use super::names::math_name;
use super::writer::{FunctionCx, Kind, Writer, module_error};
use naga::proc::{NameKey, TypeResolution};
use naga::{
    ArraySize, BinaryOperator as Bo, Expression, Handle, ImageClass, ImageDimension, Literal,
    MathFunction as Mf, Scalar, ScalarKind, Type, TypeInner, UnaryOperator,
};

fn scalar_name(s: Scalar) -> Result<&'static str, Error> {
    Ok(match (s.kind, s.width) {
        (ScalarKind::Float, 4) => "float",
        (ScalarKind::Sint, 4) => "int",
        (ScalarKind::Uint, 4) => "uint",
        (ScalarKind::Bool, _) => "bool",
        _ => return Err(module_error(format!("the scalar type {s:?}"))),
    })
}

fn vector_prefix(s: Scalar) -> Result<&'static str, Error> {
    Ok(match (s.kind, s.width) {
        (ScalarKind::Float, 4) => "",
        (ScalarKind::Sint, 4) => "i",
        (ScalarKind::Uint, 4) => "u",
        (ScalarKind::Bool, _) => "b",
        _ => return Err(module_error(format!("the vector type of {s:?}"))),
    })
}

fn value_type(inner: &TypeInner) -> Result<String, Error> {
    Ok(match *inner {
        TypeInner::Scalar(s) => scalar_name(s)?.into(),
        TypeInner::Vector { size, scalar } => {
            format!("{}vec{}", vector_prefix(scalar)?, size as u8)
        }
        TypeInner::Matrix {
            columns,
            rows,
            scalar,
        } if scalar == Scalar::F32 => format!("mat{}x{}", columns as u8, rows as u8),
        ref other => return Err(module_error(format!("the type {other:?}"))),
    })
}

impl<'a> Writer<'a> {
    /// The GLSL name of `ty` (arrays: of the element; their size follows the name).
    pub(super) fn type_name(&self, ty: Handle<Type>) -> Result<String, Error> {
        match self.module.types[ty].inner {
            TypeInner::Struct { .. } => Ok(self.names[&NameKey::Type(ty)].clone()),
            TypeInner::Array { base, .. } => self.type_name(base),
            ref other => value_type(other),
        }
    }

    /// `T name` or `T name[N]`.
    pub(super) fn declaration(&self, ty: Handle<Type>, name: &str) -> Result<String, Error> {
        let mut sizes = String::new();
        let mut t = ty;
        while let TypeInner::Array { base, size, .. } = self.module.types[t].inner {
            sizes.push_str(&self.array_size(size)?);
            t = base;
        }
        Ok(format!("{} {name}{sizes}", self.type_name(t)?))
    }

    pub(super) fn resolved_declaration(
        &self,
        ty: &TypeResolution,
        name: &str,
    ) -> Result<String, Error> {
        match *ty {
            TypeResolution::Handle(h) => self.declaration(h, name),
            TypeResolution::Value(ref inner) => Ok(format!("{} {name}", value_type(inner)?)),
        }
    }

    fn array_size(&self, size: ArraySize) -> Result<String, Error> {
        match size {
            ArraySize::Constant(n) => Ok(format!("[{n}]")),
            other => Err(module_error(format!("an array of size {other:?}"))),
        }
    }

    /// `highp sampler2D` (ES) or `sampler2D`, by the image's dimension and class.
    pub(super) fn image_type(&self, ty: Handle<Type>, es: bool) -> Result<String, Error> {
        let TypeInner::Image {
            dim,
            arrayed,
            class,
        } = self.module.types[ty].inner
        else {
            return Err(module_error("an image of a non-image type"));
        };
        let (prefix, shadow) = match class {
            ImageClass::Sampled { kind, multi: false } => (
                match kind {
                    ScalarKind::Sint => "i",
                    ScalarKind::Uint => "u",
                    _ => "",
                },
                "",
            ),
            ImageClass::Depth { multi: false } => ("", "Shadow"),
            other => return Err(module_error(format!("the image class {other:?}"))),
        };
        let dim = match dim {
            ImageDimension::D2 => "2D",
            ImageDimension::D3 => "3D",
            ImageDimension::Cube => "Cube",
            ImageDimension::D1 => return Err(module_error("a 1D texture")),
        };
        let array = if arrayed { "Array" } else { "" };
        let precision = if es { "highp " } else { "" };
        Ok(format!("{precision}{prefix}sampler{dim}{array}{shadow}"))
    }

    /// naga's zero value of `ty`: `0.0`, `vec3(0.0)`, `T(...)` member by member.
    pub(super) fn zero_value(&self, ty: Handle<Type>) -> Result<String, Error> {
        Ok(match self.module.types[ty].inner {
            TypeInner::Scalar(s) => zero_scalar(s.kind).into(),
            TypeInner::Vector { scalar, .. } | TypeInner::Matrix { scalar, .. } => {
                format!("{}({})", self.type_name(ty)?, zero_scalar(scalar.kind))
            }
            TypeInner::Array { base, size, .. } => {
                let ArraySize::Constant(n) = size else {
                    return Err(module_error("the zero value of a runtime-sized array"));
                };
                let zero = self.zero_value(base)?;
                let parts = vec![zero; n.get() as usize].join(", ");
                format!(
                    "{}{}({parts})",
                    self.type_name(base)?,
                    self.array_size(size)?
                )
            }
            TypeInner::Struct { ref members, .. } => {
                let parts = members
                    .iter()
                    .map(|m| self.zero_value(m.ty))
                    .collect::<Result<Vec<_>, _>>()?;
                format!("{}({})", self.names[&NameKey::Type(ty)], parts.join(", "))
            }
            ref other => return Err(module_error(format!("the zero value of {other:?}"))),
        })
    }

    fn compose_type(&self, ty: Handle<Type>) -> Result<String, Error> {
        Ok(match self.module.types[ty].inner {
            TypeInner::Array { base, size, .. } => {
                format!("{}{}", self.type_name(base)?, self.array_size(size)?)
            }
            _ => self.type_name(ty)?,
        })
    }

    /// A module-scope expression (a constant's or a global's initializer).
    pub(super) fn const_expression(&self, h: Handle<Expression>) -> Result<String, Error> {
        let e = &self.module.global_expressions[h];
        Ok(match *e {
            Expression::Literal(l) => literal(l).map_err(module_error)?,
            Expression::Constant(c) => match self.module.constants[c].name {
                Some(_) => self.names[&NameKey::Constant(c)].clone(),
                None => self.const_expression(self.module.constants[c].init)?,
            },
            Expression::ZeroValue(ty) => self.zero_value(ty)?,
            Expression::Compose { ty, ref components } => {
                let parts = components
                    .iter()
                    .map(|c| self.const_expression(*c))
                    .collect::<Result<Vec<_>, _>>()?;
                format!("{}({})", self.compose_type(ty)?, parts.join(", "))
            }
            Expression::Splat { size, value } => {
                let v = self.const_expression(value)?;
                let scalar = match self.module.global_expressions[value] {
                    Expression::Literal(l) => l.scalar(),
                    _ => Scalar::F32,
                };
                format!("{}vec{}({v})", vector_prefix(scalar)?, size as u8)
            }
            ref other => {
                return Err(module_error(format!(
                    "the module-scope expression {}",
                    kind_name(other)
                )));
            }
        })
    }

    pub(super) fn inner_of(&self, cx: &FunctionCx<'a>, h: Handle<Expression>) -> &'a TypeInner {
        let module: &'a naga::Module = self.module;
        cx.info[h].ty.inner_with(&module.types)
    }

    /// The GLSL of expression `h`: its variable where it was bound, else written out.
    pub(super) fn expression(
        &mut self,
        cx: &mut FunctionCx<'a>,
        h: Handle<Expression>,
    ) -> Result<String, Error> {
        if let Some(name) = cx.baked.get(&h) {
            return Ok(name.clone());
        }
        let span = cx.function.expressions.get_span(h);
        self.write_expression(cx, h)
            .map_err(|what| cx.error(what, Some(span)))?
    }

    /// `Err(what)` for IR without a translation; `Ok(Err(_))` for an error already made.
    fn write_expression(
        &mut self,
        cx: &mut FunctionCx<'a>,
        h: Handle<Expression>,
    ) -> Result<Result<String, Error>, String> {
        let e = &cx.function.expressions[h];
        let es = self.options.version == Version::Es300;
        macro_rules! sub {
            ($h:expr) => {
                match self.expression(cx, $h) {
                    Ok(text) => text,
                    Err(e) => return Ok(Err(e)),
                }
            };
        }
        macro_rules! lift {
            ($r:expr) => {
                match $r {
                    Ok(v) => v,
                    Err(Error::Unsupported { what, .. }) => return Err(what),
                    Err(e) => return Ok(Err(e)),
                }
            };
        }
        let text = match *e {
            Expression::Literal(l) => literal(l)?,
            Expression::Constant(c) => match self.module.constants[c].name {
                Some(_) => self.names[&NameKey::Constant(c)].clone(),
                None => lift!(self.const_expression(self.module.constants[c].init)),
            },
            Expression::ZeroValue(ty) => lift!(self.zero_value(ty)),
            Expression::Compose { ty, ref components } => {
                let mut parts = Vec::new();
                for c in components {
                    parts.push(sub!(*c));
                }
                format!("{}({})", lift!(self.compose_type(ty)), parts.join(", "))
            }
            Expression::Access { base, index } => {
                let (b, i) = (sub!(base), sub!(index));
                format!("{b}[{i}]")
            }
            Expression::AccessIndex { base, index } => {
                let b = sub!(base);
                let mut inner = self.inner_of(cx, base);
                if let TypeInner::Pointer { base, .. } = *inner {
                    inner = &self.module.types[base].inner;
                }
                match *inner {
                    TypeInner::Vector { .. } => {
                        let c = ["x", "y", "z", "w"]
                            .get(index as usize)
                            .ok_or_else(|| format!("the vector component {index}"))?;
                        format!("{b}.{c}")
                    }
                    TypeInner::Struct { .. } => {
                        let ty = match cx.info[base].ty {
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
                }
            }
            Expression::Splat { size, value } => {
                let v = sub!(value);
                let scalar = self.inner_of(cx, value).scalar().unwrap_or(Scalar::F32);
                format!("{}vec{}({v})", lift!(vector_prefix(scalar)), size as u8)
            }
            Expression::Swizzle {
                size,
                vector,
                pattern,
            } => {
                let v = sub!(vector);
                let p: String = pattern[..size as usize]
                    .iter()
                    .map(|c| ['x', 'y', 'z', 'w'][*c as usize])
                    .collect();
                format!("{v}.{p}")
            }
            Expression::FunctionArgument(i) => match cx.kind {
                Kind::Function(f) => self.names[&NameKey::FunctionArgument(f, i)].clone(),
                Kind::EntryPoint(ep) => self.names[&NameKey::EntryPointArgument(ep, i)].clone(),
            },
            Expression::GlobalVariable(g) => match self.global_names.get(&g) {
                Some(name) => name.clone(),
                None => {
                    let var = &self.module.global_variables[g];
                    return Ok(Err(Error::Interface(format!(
                        "does not name the binding `{}`",
                        var.name.as_deref().unwrap_or("unnamed")
                    ))));
                }
            },
            Expression::LocalVariable(l) => {
                let key = match cx.kind {
                    Kind::Function(f) => NameKey::FunctionLocal(f, l),
                    Kind::EntryPoint(ep) => NameKey::EntryPointLocal(ep, l),
                };
                self.names[&key].clone()
            }
            Expression::Load { pointer } => sub!(pointer),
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
                    &cx.function.expressions[image],
                    &cx.function.expressions[sampler],
                ) && *self.pairs.entry(*t).or_insert(*s) != *s
                {
                    return Err("a texture sampled with two samplers".into());
                }
                let t = sub!(image);
                let TypeInner::Image { dim, arrayed, .. } = *self.inner_of(cx, image) else {
                    return Err("a sample of a non-image".into());
                };
                let size = match dim {
                    ImageDimension::D2 => 2,
                    _ => 3,
                } + usize::from(arrayed)
                    + usize::from(depth_ref.is_some());
                let mut c = vec![sub!(coordinate)];
                if let Some(a) = array_index {
                    let a = sub!(a);
                    c.push(format!("float({a})"));
                }
                if let Some(d) = depth_ref {
                    if !matches!(level, naga::SampleLevel::Auto) {
                        return Err("a depth comparison with an explicit level".into());
                    }
                    c.push(sub!(d));
                }
                let coord = format!("vec{size}({})", c.join(", "));
                let offset = match offset {
                    Some(o) => Some(lift!(self.const_expression(o))),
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
                    naga::SampleLevel::Exact(l) => args.push(sub!(l)),
                    naga::SampleLevel::Gradient { x, y } => {
                        args.push(sub!(x));
                        args.push(sub!(y));
                    }
                }
                args.extend(offset);
                if let naga::SampleLevel::Bias(b) = level {
                    args.push(sub!(b));
                }
                format!("{f}{suffix}({})", args.join(", "))
            }
            Expression::ImageQuery { image, query } => {
                let t = sub!(image);
                let TypeInner::Image { dim, .. } = *self.inner_of(cx, image) else {
                    return Err("a query of a non-image".into());
                };
                match query {
                    naga::ImageQuery::Size { level } => {
                        let l = match level {
                            Some(l) => {
                                let text = sub!(l);
                                match self.inner_of(cx, l).scalar_kind() {
                                    Some(ScalarKind::Sint) => text,
                                    _ => format!("int({text})"),
                                }
                            }
                            None => "0".into(),
                        };
                        match dim {
                            ImageDimension::D3 => format!("uvec3(textureSize({t}, {l}).xyz)"),
                            _ => format!("uvec2(textureSize({t}, {l}).xy)"),
                        }
                    }
                    other => return Err(format!("the image query {other:?}")),
                }
            }
            Expression::ImageLoad {
                image,
                coordinate,
                array_index: None,
                sample: None,
                level: Some(level),
            } => {
                let (t, c, l) = (sub!(image), sub!(coordinate), sub!(level));
                let size = match *self.inner_of(cx, coordinate) {
                    TypeInner::Vector { size, .. } => size as u8,
                    _ => 1,
                };
                let ivec = if size == 1 {
                    "int".into()
                } else {
                    format!("ivec{size}")
                };
                format!("texelFetch({t}, {ivec}({c}), int({l}))")
            }
            Expression::Unary { op, expr } => {
                let v = sub!(expr);
                let vector = matches!(self.inner_of(cx, expr), TypeInner::Vector { .. });
                match op {
                    UnaryOperator::Negate => format!("-({v})"),
                    UnaryOperator::LogicalNot if vector => format!("not({v})"),
                    UnaryOperator::LogicalNot => format!("!({v})"),
                    UnaryOperator::BitwiseNot => format!("~({v})"),
                }
            }
            Expression::Binary { op, left, right } => {
                let (l, r) = (sub!(left), sub!(right));
                self.binary(cx, op, left, &l, &r)?
            }
            Expression::Select {
                condition,
                accept,
                reject,
            } => {
                let (c, a, r) = (sub!(condition), sub!(accept), sub!(reject));
                match *self.inner_of(cx, condition) {
                    TypeInner::Scalar(_) => format!("({c} ? {a} : {r})"),
                    _ if self.inner_of(cx, accept).scalar_kind() == Some(ScalarKind::Float) => {
                        format!("mix({r}, {a}, {c})")
                    }
                    _ => return Err("a component-wise select of non-floats".into()),
                }
            }
            Expression::Derivative { axis, ctrl, expr } => {
                let v = sub!(expr);
                let f = match axis {
                    naga::DerivativeAxis::X => "dFdx",
                    naga::DerivativeAxis::Y => "dFdy",
                    naga::DerivativeAxis::Width => "fwidth",
                };
                let control = match (es, ctrl) {
                    (true, _) | (false, naga::DerivativeControl::None) => "",
                    (false, naga::DerivativeControl::Coarse) => "Coarse",
                    (false, naga::DerivativeControl::Fine) => "Fine",
                };
                format!("{f}{control}({v})")
            }
            Expression::Relational { fun, argument } => {
                let v = sub!(argument);
                let f = match fun {
                    naga::RelationalFunction::All => "all",
                    naga::RelationalFunction::Any => "any",
                    naga::RelationalFunction::IsNan => "isnan",
                    naga::RelationalFunction::IsInf => "isinf",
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
                let mut args = vec![sub!(arg)];
                for a in [arg1, arg2, arg3].into_iter().flatten() {
                    args.push(sub!(a));
                }
                let integer = !matches!(
                    self.inner_of(cx, arg).scalar_kind(),
                    Some(ScalarKind::Float)
                );
                match fun {
                    Mf::Saturate => match *self.inner_of(cx, arg) {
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
                        let name =
                            math_name(fun).ok_or_else(|| format!("the math function {fun:?}"))?;
                        format!("{name}({})", args.join(", "))
                    }
                }
            }
            Expression::As {
                expr,
                kind,
                convert,
            } => {
                let v = sub!(expr);
                let inner = self.inner_of(cx, expr);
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
                match convert {
                    Some(_) => format!("{}({v})", ctor(kind)?),
                    None => match (from.kind, kind) {
                        (a, b) if a == b => v,
                        (ScalarKind::Float, ScalarKind::Sint) => format!("floatBitsToInt({v})"),
                        (ScalarKind::Float, ScalarKind::Uint) => format!("floatBitsToUint({v})"),
                        (ScalarKind::Sint, ScalarKind::Float) => format!("intBitsToFloat({v})"),
                        (ScalarKind::Uint, ScalarKind::Float) => format!("uintBitsToFloat({v})"),
                        (
                            ScalarKind::Sint | ScalarKind::Uint,
                            ScalarKind::Sint | ScalarKind::Uint,
                        ) => {
                            format!("{}({v})", ctor(kind)?)
                        }
                        (a, b) => return Err(format!("a bit cast from {a:?} to {b:?}")),
                    },
                }
            }
            Expression::CallResult(_) => return Err("a call result before its call".into()),
            ref other => return Err(format!("the expression {}", kind_name(other))),
        };
        Ok(Ok(text))
    }

    fn binary(
        &self,
        cx: &FunctionCx<'a>,
        op: Bo,
        left: Handle<Expression>,
        l: &str,
        r: &str,
    ) -> Result<String, String> {
        let inner = self.inner_of(cx, left);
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
            _ if bool_op && vector => return Err(format!("{op:?} on boolean vectors")),
            Bo::And | Bo::LogicalAnd if bool_op => "&&",
            Bo::InclusiveOr | Bo::LogicalOr if bool_op => "||",
            Bo::ExclusiveOr if bool_op => "!=",
            Bo::And => "&",
            Bo::InclusiveOr => "|",
            Bo::ExclusiveOr => "^",
            Bo::ShiftLeft => "<<",
            Bo::ShiftRight => ">>",
            Bo::LogicalAnd | Bo::LogicalOr => return Err(format!("{op:?} on non-booleans")),
        };
        Ok(format!("({l} {symbol} {r})"))
    }
}

fn zero_scalar(kind: ScalarKind) -> &'static str {
    match kind {
        ScalarKind::Float => "0.0",
        ScalarKind::Uint => "0u",
        ScalarKind::Bool => "false",
        _ => "0",
    }
}

/// A literal as naga's GLSL writer prints it (`1.0`, `1e-30`, `3u`).
fn literal(l: Literal) -> Result<String, String> {
    Ok(match l {
        Literal::F32(x) if x.is_finite() => format!("{x:?}"),
        Literal::I32(x) => format!("{x}"),
        Literal::U32(x) => format!("{x}u"),
        Literal::Bool(x) => format!("{x}"),
        other => return Err(format!("the literal {other:?}")),
    })
}

/// The variant of an expression, for errors.
pub(super) fn kind_name(e: &Expression) -> String {
    crate::back::ir_variant_name(e)
}
