//! naga IR to TSL (three.js's shading language, `three/tsl` r187), modelled on naga's own back
//! ends: one [`Options`], one [`Writer`] per module, typed [`Error`]s.
//!
//! Each naga function becomes a plain JavaScript function that builds TSL nodes onto the stack
//! of the `Fn` it is called in (so every call is inlined, as TSL inlines a `Fn` without a
//! layout):
//!
//! - expressions are TSL method chains (`a.add(b)`, `normalize(v)`, `v.xyz`); an `Emit`ted
//!   expression is bound to a JS `const` holding `.toConst()` (a shader constant declared at
//!   that statement) under naga's own rule ([`naga::Expression::bake_ref_count`]: named, used
//!   more than once, or a load / sample / derivative), so every value is evaluated where naga
//!   evaluates it, never later when a variable it read has changed (the walk over the IR is
//!   core's, shared with the GLSL ES writer: [`crate::back::walk`]; this writer spells TSL);
//! - a `LocalVariable` is a `.toVar()` declared at the function's start, `Store` is
//!   `.assign()`, `If` is `If(c, () => {..}).Else(() => {..})`, `Loop` is `Loop(() => {..})`
//!   (`while (true)`) with `Break()` / `Continue()`, `Kill` is `Discard()`;
//! - `Call` calls the JS function; image sampling is `t.sample(uv)` with `.level()`, `.bias()`,
//!   `.grad()`, on the `texture()` / `cubeTexture()` node passed for the image argument;
//! - structs (the surface record, the material block, lights) are JS objects whose members are
//!   TSL nodes, arrays of structs JS arrays; `AccessIndex` on them is a JS member access.
//!
//! What has no TSL form here (a `return` inside control flow, switches, atomics, bit casts,
//! non-square matrices, storage) is an [`Error`] naming the function and the IR, which the host
//! maps to the node through the source map.

use super::names::{TSL_NAMES, js_f32, js_name};
use crate::back::walk::{Scope, Spelling};
use naga::back::FunctionType;
use naga::valid::ModuleInfo;
use naga::{
    Expression, Function, Handle, Literal, Module, ScalarKind, Statement, TypeInner, VectorSize,
};
use std::collections::{BTreeMap, BTreeSet, HashSet};
use std::fmt::Write as _;
use std::ops::Range;

/// What a translation cannot express in TSL.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("function `{function}`: {what} has no TSL translation")]
pub struct Error {
    /// The naga function (its WGSL name).
    pub function: String,
    /// The IR construct.
    pub what: String,
    /// Where it is in the WGSL the module was parsed from, when naga kept a span.
    pub span: Option<Range<usize>>,
}

/// How the module is written.
#[derive(Debug, Clone, Default)]
pub struct Options {
    /// For each function that the caller exports, the key it is exported under (the material
    /// output's name); the writer returns `{ key: function, ... }`.
    pub exports: BTreeMap<String, String>,
    /// Named values (naga's named expressions) computed per vertex: each is written as
    /// `varying(value)`, so TSL evaluates it in the vertex stage and interpolates it to the
    /// fragment (a vertex-stage reader gets the per-vertex value itself).
    pub varyings: BTreeSet<String>,
}

/// The TSL text of one module: the body of `function program(TSL)`, and which TSL names it
/// destructures.
pub struct Written {
    pub text: String,
}

/// How a value is held in JavaScript.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Held {
    /// A TSL node (scalar, vector, matrix, or an array of those: a `uniformArray`).
    Node,
    /// A JS object of members (a struct).
    Object,
    /// A JS array of JS objects (an array of structs).
    Objects,
    /// A TSL variable node or a part of one, for `.assign()`.
    Pointer,
    /// A `texture()` / `cubeTexture()` node.
    Image,
    /// Nothing: the sampler state is the texture's own.
    Sampler,
}

/// Writes a whole module.
pub struct Writer<'a> {
    module: &'a Module,
    info: &'a ModuleInfo,
    options: &'a Options,
    /// TSL names used, destructured at the top.
    used: BTreeSet<&'static str>,
    /// JS names of the module's functions and private globals.
    function_names: BTreeMap<Handle<Function>, String>,
    global_names: BTreeMap<Handle<naga::GlobalVariable>, String>,
    /// The JS names visible in the function being written.
    taken: HashSet<String>,
}

fn size_of(size: VectorSize) -> usize {
    size as usize
}

impl<'a> Writer<'a> {
    pub fn new(module: &'a Module, info: &'a ModuleInfo, options: &'a Options) -> Self {
        Writer {
            module,
            info,
            options,
            used: BTreeSet::new(),
            function_names: BTreeMap::new(),
            global_names: BTreeMap::new(),
            taken: HashSet::new(),
        }
    }

    fn tsl(&mut self, name: &'static str) -> &'static str {
        debug_assert!(TSL_NAMES.contains(&name), "{name} is listed");
        self.used.insert(name);
        name
    }

    /// The body of `function program(TSL)`: the destructured names, the private globals, one
    /// JS function per naga function, and the exports.
    pub fn write(mut self) -> Result<Written, Error> {
        let mut taken: HashSet<String> = HashSet::new();
        for (h, f) in self.module.functions.iter() {
            let name = js_name(f.name.as_deref().unwrap_or("function"), &mut taken);
            self.function_names.insert(h, name);
        }
        let mut globals = String::new();
        let mut global_inits = String::new();
        for (h, g) in self.module.global_variables.iter() {
            match g.space {
                naga::AddressSpace::Private => {
                    let name = js_name(g.name.as_deref().unwrap_or("global"), &mut taken);
                    let init = match g.init {
                        Some(e) => self.global_expression(e, "a private global")?,
                        None => self.zero_value(g.ty, "a private global")?,
                    };
                    let _ = writeln!(globals, "  let {name};");
                    let _ = writeln!(global_inits, "    {name} = {init}.toVar();");
                    self.global_names.insert(h, name);
                }
                // The function shape binds nothing at module scope.
                other => {
                    return Err(Error {
                        function: String::new(),
                        what: format!(
                            "a module-scope variable in the {other:?} address space ({})",
                            g.name.as_deref().unwrap_or("unnamed")
                        ),
                        span: None,
                    });
                }
            }
        }
        let mut functions = String::new();
        for (h, f) in self.module.functions.iter() {
            functions.push_str(&self.function(h, f)?);
        }
        let mut exports = String::new();
        for (h, f) in self.module.functions.iter() {
            let Some(key) = f.name.as_ref().and_then(|n| self.options.exports.get(n)) else {
                continue;
            };
            let name = &self.function_names[&h];
            let _ = writeln!(
                exports,
                "    {}: (...args) => {{\n{global_inits}      return {name}(...args);\n    }},",
                serde_json::to_string(key).unwrap_or_default()
            );
        }
        let mut text = String::new();
        if !self.used.is_empty() {
            let names: Vec<&str> = self.used.iter().copied().collect();
            let _ = writeln!(text, "  const {{ {} }} = TSL;", names.join(", "));
        }
        text.push_str(&globals);
        text.push_str(&functions);
        let _ = write!(text, "  return {{\n{exports}  }};\n");
        Ok(Written { text })
    }

    pub(super) fn global_expression(
        &mut self,
        h: Handle<Expression>,
        what: &str,
    ) -> Result<String, Error> {
        let unsupported = |e: &Expression| Error {
            function: String::new(),
            what: format!("{what}'s initializer {e:?}"),
            span: None,
        };
        let e = &self.module.global_expressions[h];
        Ok(match *e {
            Expression::Literal(l) => self.literal_node(l).map_err(|_| unsupported(e))?,
            Expression::Constant(c) => {
                self.global_expression(self.module.constants[c].init, what)?
            }
            Expression::ZeroValue(ty) => self.zero_value(ty, what)?,
            Expression::Splat { size, value } => {
                let v = self.global_expression(value, what)?;
                let ty = self.vector_ctor(size, ScalarKind::Float);
                format!("{ty}({v})")
            }
            Expression::Compose { ty, ref components } => {
                let parts = components
                    .iter()
                    .map(|c| self.global_expression(*c, what))
                    .collect::<Result<Vec<_>, _>>()?;
                self.composite(ty, &parts)?
            }
            _ => return Err(unsupported(e)),
        })
    }

    pub(super) fn literal_node(&mut self, l: Literal) -> Result<String, String> {
        Ok(match l {
            Literal::F32(x) => format!("{}({})", self.tsl("float"), js_f32(x)),
            Literal::I32(x) => format!("{}({x})", self.tsl("int")),
            Literal::U32(x) => format!("{}({x})", self.tsl("uint")),
            Literal::Bool(x) => format!("{}({x})", self.tsl("bool")),
            other => return Err(format!("the literal {other:?}")),
        })
    }

    pub(super) fn vector_ctor(&mut self, size: VectorSize, kind: ScalarKind) -> &'static str {
        let name = match (kind, size) {
            (ScalarKind::Sint, VectorSize::Bi) => "ivec2",
            (ScalarKind::Sint, VectorSize::Tri) => "ivec3",
            (ScalarKind::Sint, VectorSize::Quad) => "ivec4",
            (ScalarKind::Uint, VectorSize::Bi) => "uvec2",
            (ScalarKind::Uint, VectorSize::Tri) => "uvec3",
            (ScalarKind::Uint, VectorSize::Quad) => "uvec4",
            (ScalarKind::Bool, VectorSize::Bi) => "bvec2",
            (ScalarKind::Bool, VectorSize::Tri) => "bvec3",
            (ScalarKind::Bool, VectorSize::Quad) => "bvec4",
            (_, VectorSize::Bi) => "vec2",
            (_, VectorSize::Tri) => "vec3",
            (_, VectorSize::Quad) => "vec4",
        };
        self.tsl(name)
    }

    pub(super) fn scalar_ctor(&mut self, kind: ScalarKind) -> &'static str {
        self.tsl(match kind {
            ScalarKind::Sint => "int",
            ScalarKind::Uint => "uint",
            ScalarKind::Bool => "bool",
            _ => "float",
        })
    }

    pub(super) fn matrix_ctor(
        &mut self,
        columns: VectorSize,
        rows: VectorSize,
    ) -> Option<&'static str> {
        match (columns, rows) {
            (VectorSize::Bi, VectorSize::Bi) => Some(self.tsl("mat2")),
            (VectorSize::Tri, VectorSize::Tri) => Some(self.tsl("mat3")),
            (VectorSize::Quad, VectorSize::Quad) => Some(self.tsl("mat4")),
            _ => None,
        }
    }

    /// The zero value of `ty`.
    pub(super) fn zero_value(
        &mut self,
        ty: Handle<naga::Type>,
        what: &str,
    ) -> Result<String, Error> {
        let inner = &self.module.types[ty].inner;
        let zero_of = |k: ScalarKind| if k == ScalarKind::Bool { "false" } else { "0" };
        Ok(match *inner {
            TypeInner::Scalar(s) => format!("{}({})", self.scalar_ctor(s.kind), zero_of(s.kind)),
            TypeInner::Vector { size, scalar } => {
                format!(
                    "{}({})",
                    self.vector_ctor(size, scalar.kind),
                    zero_of(scalar.kind)
                )
            }
            TypeInner::Matrix { columns, rows, .. } => {
                let Some(ctor) = self.matrix_ctor(columns, rows) else {
                    return Err(Error {
                        function: String::new(),
                        what: format!("{what}: a non-square matrix"),
                        span: None,
                    });
                };
                let n = size_of(columns) * size_of(rows);
                format!("{ctor}({})", vec!["0"; n].join(", "))
            }
            ref other => {
                return Err(Error {
                    function: String::new(),
                    what: format!("{what}: the zero value of {other:?}"),
                    span: None,
                });
            }
        })
    }

    /// A value of type `ty` from `parts`.
    pub(super) fn composite(
        &mut self,
        ty: Handle<naga::Type>,
        parts: &[String],
    ) -> Result<String, Error> {
        let t = &self.module.types[ty];
        Ok(match t.inner {
            TypeInner::Vector { size, scalar } => {
                format!(
                    "{}({})",
                    self.vector_ctor(size, scalar.kind),
                    parts.join(", ")
                )
            }
            TypeInner::Matrix { columns, rows, .. } => {
                let Some(ctor) = self.matrix_ctor(columns, rows) else {
                    return Err(Error {
                        function: String::new(),
                        what: "a non-square matrix".into(),
                        span: None,
                    });
                };
                format!("{ctor}({})", parts.join(", "))
            }
            TypeInner::Struct { ref members, .. } => {
                let fields: Vec<String> = members
                    .iter()
                    .zip(parts)
                    .map(|(m, p)| format!("{}: {p}", m.name.as_deref().unwrap_or("_")))
                    .collect();
                format!("{{ {} }}", fields.join(", "))
            }
            TypeInner::Array { base, .. }
                if matches!(self.module.types[base].inner, TypeInner::Struct { .. }) =>
            {
                format!("[{}]", parts.join(", "))
            }
            ref other => {
                return Err(Error {
                    function: String::new(),
                    what: format!("a composite of type {other:?}"),
                    span: None,
                });
            }
        })
    }

    fn held(&self, inner: &TypeInner) -> Held {
        match *inner {
            TypeInner::Pointer { .. } | TypeInner::ValuePointer { .. } => Held::Pointer,
            TypeInner::Struct { .. } => Held::Object,
            TypeInner::Array { base, .. } => match self.module.types[base].inner {
                TypeInner::Struct { .. } => Held::Objects,
                _ => Held::Node,
            },
            TypeInner::Image { .. } => Held::Image,
            TypeInner::Sampler { .. } => Held::Sampler,
            _ => Held::Node,
        }
    }

    fn function(&mut self, handle: Handle<Function>, f: &'a Function) -> Result<String, Error> {
        let info = &self.info[handle];
        let name = self.function_names[&handle].clone();
        let wgsl_name = f.name.clone().unwrap_or_default();
        let mut scope = Scope::new(FunctionType::Function(handle), f, info, wgsl_name, 2);
        // Names visible in the function: the program's own and the arguments'.
        self.taken = HashSet::new();
        self.taken.extend(self.function_names.values().cloned());
        self.taken.extend(self.global_names.values().cloned());
        for (i, a) in f.arguments.iter().enumerate() {
            let n = js_name(
                a.name.as_deref().unwrap_or(&format!("arg{i}")),
                &mut self.taken,
            );
            scope.arguments.push(n);
        }
        let mut out = format!("  function {name}({}) {{\n", scope.arguments.join(", "));
        for (h, local) in f.local_variables.iter() {
            let n = js_name(local.name.as_deref().unwrap_or("local"), &mut self.taken);
            let init = match local.init {
                Some(e) => self.expression(&mut scope, e)?,
                None => self
                    .zero_value(local.ty, "a local variable")
                    .map_err(|e| self.unsupported(&scope.name, e.what, None))?,
            };
            let _ = writeln!(out, "    const {n} = {init}.toVar();");
            scope.locals.insert(h, n);
        }
        let body = &f.body;
        let last = body.len().saturating_sub(1);
        for (i, (s, span)) in body.span_iter().enumerate() {
            if let Statement::Return { value } = *s {
                if i != last {
                    let what = "a return before the function's end".into();
                    return Err(self.unsupported(&scope.name, what, Some(*span)));
                }
                match value {
                    Some(v) => {
                        let v = self.expression(&mut scope, v)?;
                        let _ = writeln!(out, "    return {v};");
                    }
                    None => out.push_str("    return;\n"),
                }
                continue;
            }
            scope.level = 2;
            self.statement(&mut scope, s, *span, &mut out)?;
        }
        out.push_str("  }\n");
        Ok(out)
    }
}

pub(super) fn contains_continue(block: &naga::Block) -> bool {
    block.iter().any(|s| match s {
        Statement::Continue => true,
        Statement::Block(b) => contains_continue(b),
        Statement::If { accept, reject, .. } => {
            contains_continue(accept) || contains_continue(reject)
        }
        Statement::Switch { cases, .. } => cases.iter().any(|c| contains_continue(&c.body)),
        // A nested loop's `continue` is its own.
        _ => false,
    })
}

mod expression;

#[cfg(test)]
mod tests;
