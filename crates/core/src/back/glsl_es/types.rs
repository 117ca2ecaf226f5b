//! Types, zero values, literals and module-scope expressions, spelt as naga's GLSL writer
//! spells them.

use super::Error;
use super::writer::{Writer, module_error};
use crate::back::walk::ir_variant_name;
use naga::proc::{NameKey, TypeResolution};
use naga::{
    ArraySize, Expression, Handle, ImageClass, ImageDimension, Literal, Scalar, ScalarKind, Type,
    TypeInner,
};

pub(super) fn scalar_name(s: Scalar) -> Result<&'static str, Error> {
    Ok(match (s.kind, s.width) {
        (ScalarKind::Float, 4) => "float",
        (ScalarKind::Sint, 4) => "int",
        (ScalarKind::Uint, 4) => "uint",
        (ScalarKind::Bool, _) => "bool",
        _ => return Err(module_error(format!("the scalar type {s:?}"))),
    })
}

pub(super) fn vector_prefix(s: Scalar) -> Result<&'static str, Error> {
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

    pub(super) fn compose_type(&self, ty: Handle<Type>) -> Result<String, Error> {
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
                    ir_variant_name(other)
                )));
            }
        })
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
pub(super) fn literal(l: Literal) -> Result<String, String> {
    Ok(match l {
        Literal::F32(x) if x.is_finite() => format!("{x:?}"),
        Literal::I32(x) => format!("{x}"),
        Literal::U32(x) => format!("{x}u"),
        Literal::Bool(x) => format!("{x}"),
        other => return Err(format!("the literal {other:?}")),
    })
}
