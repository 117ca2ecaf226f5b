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
//!   evaluates it, never later when a variable it read has changed;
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

use naga::proc::TypeResolution;
use naga::valid::{FunctionInfo, ModuleInfo};
use naga::{
    BinaryOperator as Bo, Expression, Function, Handle, Literal, MathFunction as Mf, Module,
    ScalarKind, Statement, TypeInner, UnaryOperator, VectorSize,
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
}

/// The TSL text of one module: the body of `function program(TSL)`, and which TSL names it
/// destructures.
pub struct Written {
    pub text: String,
}

/// JS words that a naga identifier must not become.
const JS_RESERVED: &[&str] = &[
    "arguments",
    "await",
    "break",
    "case",
    "catch",
    "class",
    "const",
    "continue",
    "debugger",
    "default",
    "delete",
    "do",
    "else",
    "enum",
    "eval",
    "export",
    "extends",
    "false",
    "finally",
    "for",
    "function",
    "if",
    "implements",
    "import",
    "in",
    "instanceof",
    "interface",
    "let",
    "new",
    "null",
    "package",
    "private",
    "protected",
    "public",
    "return",
    "static",
    "super",
    "switch",
    "this",
    "throw",
    "true",
    "try",
    "typeof",
    "undefined",
    "var",
    "void",
    "while",
    "with",
    "yield",
    "TSL",
    "NaN",
    "Infinity",
];

/// Every TSL name the writer can emit (destructured from `TSL` where used).
const TSL_NAMES: &[&str] = &[
    "Break",
    "Continue",
    "Discard",
    "If",
    "Loop",
    "abs",
    "acos",
    "all",
    "any",
    "asin",
    "atan",
    "bool",
    "bvec2",
    "bvec3",
    "bvec4",
    "ceil",
    "clamp",
    "cos",
    "cosh",
    "cross",
    "dFdx",
    "dFdy",
    "degrees",
    "determinant",
    "distance",
    "dot",
    "exp",
    "exp2",
    "faceForward",
    "float",
    "floor",
    "fract",
    "fwidth",
    "int",
    "inverse",
    "inverseSqrt",
    "ivec2",
    "ivec3",
    "ivec4",
    "length",
    "log",
    "log2",
    "mat2",
    "mat3",
    "mat4",
    "max",
    "min",
    "mix",
    "normalize",
    "pow",
    "radians",
    "reflect",
    "refract",
    "round",
    "saturate",
    "select",
    "sign",
    "sin",
    "sinh",
    "smoothstep",
    "sqrt",
    "step",
    "tan",
    "tanh",
    "textureSize",
    "transpose",
    "trunc",
    "uint",
    "uvec2",
    "uvec3",
    "uvec4",
    "vec2",
    "vec3",
    "vec4",
];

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
}

/// The per-function state.
struct FunctionCx<'a> {
    function: &'a Function,
    info: &'a FunctionInfo,
    name: String,
    /// The JS text of each expression already written or bound.
    exprs: Vec<Option<String>>,
    locals: BTreeMap<Handle<naga::LocalVariable>, String>,
    taken: HashSet<String>,
    indent: usize,
}

fn reserved(name: &str) -> bool {
    JS_RESERVED.contains(&name) || TSL_NAMES.contains(&name)
}

/// `name` as a JS identifier not in `taken` and not reserved.
fn js_name(name: &str, taken: &mut HashSet<String>) -> String {
    let mut base: String = name
        .chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '_' {
                c
            } else {
                '_'
            }
        })
        .collect();
    if base.is_empty() || base.starts_with(|c: char| c.is_ascii_digit()) {
        base.insert(0, '_');
    }
    if reserved(&base) {
        base.push('_');
    }
    let mut candidate = base.clone();
    let mut k = 1;
    while taken.contains(&candidate) {
        candidate = format!("{base}_{k}");
        k += 1;
    }
    taken.insert(candidate.clone());
    candidate
}

/// An f32 as JS reads it back to the same f32 (shortest round trip).
pub(crate) fn js_f32(x: f32) -> String {
    if x.is_finite() {
        format!("{x:?}")
    } else if x.is_nan() {
        "NaN".into()
    } else if x > 0.0 {
        "Infinity".into()
    } else {
        "-Infinity".into()
    }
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
                        None => self.zero(g.ty, "a private global")?,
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

    fn global_expression(&mut self, h: Handle<Expression>, what: &str) -> Result<String, Error> {
        let unsupported = |e: &Expression| Error {
            function: String::new(),
            what: format!("{what}'s initializer {e:?}"),
            span: None,
        };
        let e = &self.module.global_expressions[h];
        Ok(match *e {
            Expression::Literal(l) => self.literal(l).map_err(|_| unsupported(e))?,
            Expression::Constant(c) => {
                self.global_expression(self.module.constants[c].init, what)?
            }
            Expression::ZeroValue(ty) => self.zero(ty, what)?,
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
                self.compose(ty, &parts, "")?
            }
            _ => return Err(unsupported(e)),
        })
    }

    fn literal(&mut self, l: Literal) -> Result<String, String> {
        Ok(match l {
            Literal::F32(x) => format!("{}({})", self.tsl("float"), js_f32(x)),
            Literal::I32(x) => format!("{}({x})", self.tsl("int")),
            Literal::U32(x) => format!("{}({x})", self.tsl("uint")),
            Literal::Bool(x) => format!("{}({x})", self.tsl("bool")),
            other => return Err(format!("the literal {other:?}")),
        })
    }

    fn vector_ctor(&mut self, size: VectorSize, kind: ScalarKind) -> &'static str {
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

    fn scalar_ctor(&mut self, kind: ScalarKind) -> &'static str {
        self.tsl(match kind {
            ScalarKind::Sint => "int",
            ScalarKind::Uint => "uint",
            ScalarKind::Bool => "bool",
            _ => "float",
        })
    }

    fn matrix_ctor(&mut self, columns: VectorSize, rows: VectorSize) -> Option<&'static str> {
        match (columns, rows) {
            (VectorSize::Bi, VectorSize::Bi) => Some(self.tsl("mat2")),
            (VectorSize::Tri, VectorSize::Tri) => Some(self.tsl("mat3")),
            (VectorSize::Quad, VectorSize::Quad) => Some(self.tsl("mat4")),
            _ => None,
        }
    }

    /// The zero value of `ty`.
    fn zero(&mut self, ty: Handle<naga::Type>, what: &str) -> Result<String, Error> {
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
    fn compose(
        &mut self,
        ty: Handle<naga::Type>,
        parts: &[String],
        function: &str,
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
                        function: function.into(),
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
                    function: function.into(),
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
        let mut cx = FunctionCx {
            function: f,
            info,
            name: f.name.clone().unwrap_or_default(),
            exprs: vec![None; f.expressions.len()],
            locals: BTreeMap::new(),
            taken: HashSet::new(),
            indent: 2,
        };
        // Names visible in the function: the program's own and the arguments'.
        cx.taken.extend(self.function_names.values().cloned());
        cx.taken.extend(self.global_names.values().cloned());
        let mut args = Vec::new();
        for (i, a) in f.arguments.iter().enumerate() {
            let n = js_name(
                a.name.as_deref().unwrap_or(&format!("arg{i}")),
                &mut cx.taken,
            );
            args.push(n);
        }
        let mut out = format!("  function {name}({}) {{\n", args.join(", "));
        for (h, e) in f.expressions.iter() {
            if let Expression::FunctionArgument(i) = *e {
                cx.exprs[h.index()] = Some(args[i as usize].clone());
            }
        }
        for (h, local) in f.local_variables.iter() {
            let n = js_name(local.name.as_deref().unwrap_or("local"), &mut cx.taken);
            let init = match local.init {
                Some(e) => self.expression(&mut cx, e)?,
                None => self
                    .zero(local.ty, "a local variable")
                    .map_err(|e| cx.error(e.what, None))?,
            };
            let _ = writeln!(out, "    const {n} = {init}.toVar();");
            cx.locals.insert(h, n);
        }
        let body = &f.body;
        let last = body.len().saturating_sub(1);
        for (i, (s, span)) in body.span_iter().enumerate() {
            if let Statement::Return { value } = *s {
                if i != last {
                    return Err(cx.error("a return before the function's end".into(), Some(*span)));
                }
                match value {
                    Some(v) => {
                        let v = self.expression(&mut cx, v)?;
                        let _ = writeln!(out, "    return {v};");
                    }
                    None => out.push_str("    return;\n"),
                }
                continue;
            }
            cx.indent = 2;
            self.statement(&mut cx, s, *span, &mut out, false)?;
        }
        out.push_str("  }\n");
        Ok(out)
    }

    fn block(
        &mut self,
        cx: &mut FunctionCx<'a>,
        block: &'a naga::Block,
        out: &mut String,
        in_loop: bool,
    ) -> Result<(), Error> {
        cx.indent += 1;
        for (s, span) in block.span_iter() {
            self.statement(cx, s, *span, out, in_loop)?;
        }
        cx.indent -= 1;
        Ok(())
    }

    fn statement(
        &mut self,
        cx: &mut FunctionCx<'a>,
        s: &'a Statement,
        span: naga::Span,
        out: &mut String,
        in_loop: bool,
    ) -> Result<(), Error> {
        let pad = "  ".repeat(cx.indent);
        match *s {
            Statement::Emit(ref range) => {
                for h in range.clone() {
                    let e = &cx.function.expressions[h];
                    let named = cx.function.named_expressions.get(&h);
                    let refs = cx.info[h].ref_count;
                    let bake = refs > 0 && (named.is_some() || refs >= e.bake_ref_count());
                    let value = self.expression(cx, h)?;
                    if !bake {
                        continue;
                    }
                    let hint = named.cloned().unwrap_or_else(|| format!("_e{}", h.index()));
                    let n = js_name(&hint, &mut cx.taken);
                    let held = self.held(cx.info[h].ty.inner_with(&self.module.types));
                    match held {
                        Held::Node => {
                            let _ = writeln!(out, "{pad}const {n} = {value}.toConst();");
                        }
                        _ => {
                            let _ = writeln!(out, "{pad}const {n} = {value};");
                        }
                    }
                    cx.exprs[h.index()] = Some(n);
                }
            }
            Statement::Block(ref b) => {
                let _ = writeln!(out, "{pad}{{");
                self.block(cx, b, out, in_loop)?;
                let _ = writeln!(out, "{pad}}}");
            }
            Statement::If {
                condition,
                ref accept,
                ref reject,
            } => {
                let c = self.expression(cx, condition)?;
                let if_ = self.tsl("If");
                let _ = writeln!(out, "{pad}{if_}({c}, () => {{");
                self.block(cx, accept, out, in_loop)?;
                if reject.is_empty() {
                    let _ = writeln!(out, "{pad}}});");
                } else {
                    let _ = writeln!(out, "{pad}}}).Else(() => {{");
                    self.block(cx, reject, out, in_loop)?;
                    let _ = writeln!(out, "{pad}}});");
                }
            }
            Statement::Loop {
                ref body,
                ref continuing,
                break_if,
            } => {
                if !continuing.is_empty() && contains_continue(body) {
                    return Err(cx.error(
                        "a `continue` in a loop with a continuing block".into(),
                        Some(span),
                    ));
                }
                let loop_ = self.tsl("Loop");
                let _ = writeln!(out, "{pad}{loop_}(() => {{");
                self.block(cx, body, out, true)?;
                self.block(cx, continuing, out, true)?;
                if let Some(b) = break_if {
                    let c = self.expression(cx, b)?;
                    let (if_, brk) = (self.tsl("If"), self.tsl("Break"));
                    let _ = writeln!(out, "{pad}  {if_}({c}, () => {{ {brk}(); }});");
                }
                let _ = writeln!(out, "{pad}}});");
            }
            Statement::Break if in_loop => {
                let _ = writeln!(out, "{pad}{}();", self.tsl("Break"));
            }
            Statement::Continue if in_loop => {
                let _ = writeln!(out, "{pad}{}();", self.tsl("Continue"));
            }
            Statement::Kill => {
                let _ = writeln!(out, "{pad}{}();", self.tsl("Discard"));
            }
            Statement::Store { pointer, value } => {
                let p = self.expression(cx, pointer)?;
                let v = self.expression(cx, value)?;
                let _ = writeln!(out, "{pad}{p}.assign({v});");
            }
            Statement::Call {
                function,
                ref arguments,
                result,
            } => {
                let args = arguments
                    .iter()
                    .map(|a| self.expression(cx, *a))
                    .collect::<Result<Vec<_>, _>>()?;
                let f = self.function_names[&function].clone();
                let call = format!("{f}({})", args.join(", "));
                match result {
                    Some(r) => {
                        let n = js_name(&format!("_e{}", r.index()), &mut cx.taken);
                        let held = self.held(cx.info[r].ty.inner_with(&self.module.types));
                        if held == Held::Node {
                            let _ = writeln!(out, "{pad}const {n} = {call}.toConst();");
                        } else {
                            let _ = writeln!(out, "{pad}const {n} = {call};");
                        }
                        cx.exprs[r.index()] = Some(n);
                    }
                    None => {
                        let _ = writeln!(out, "{pad}{call};");
                    }
                }
            }
            Statement::Return { .. } => {
                return Err(cx.error("a return inside control flow".into(), Some(span)));
            }
            ref other => {
                return Err(cx.error(
                    format!("the statement {}", statement_name(other)),
                    Some(span),
                ));
            }
        }
        Ok(())
    }

    /// The JS text of expression `h` (written once, then reused).
    fn expression(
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

    fn inner_of(&self, cx: &FunctionCx<'a>, h: Handle<Expression>) -> &'a TypeInner {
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

impl FunctionCx<'_> {
    fn error(&self, what: String, span: Option<naga::Span>) -> Error {
        Error {
            function: self.name.clone(),
            what,
            span: span.and_then(|s| s.to_range()),
        }
    }
}

fn contains_continue(block: &naga::Block) -> bool {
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

/// TSL's function for a naga math function with the same arguments in the same order.
fn math_name(fun: Mf) -> Option<&'static str> {
    Some(match fun {
        Mf::Abs => "abs",
        Mf::Min => "min",
        Mf::Max => "max",
        Mf::Clamp => "clamp",
        Mf::Saturate => "saturate",
        Mf::Cos => "cos",
        Mf::Cosh => "cosh",
        Mf::Sin => "sin",
        Mf::Sinh => "sinh",
        Mf::Tan => "tan",
        Mf::Tanh => "tanh",
        Mf::Acos => "acos",
        Mf::Asin => "asin",
        Mf::Atan => "atan",
        // TSL's two-argument atan is atan2(y, x), as naga's.
        Mf::Atan2 => "atan",
        Mf::Radians => "radians",
        Mf::Degrees => "degrees",
        Mf::Ceil => "ceil",
        Mf::Floor => "floor",
        Mf::Round => "round",
        Mf::Fract => "fract",
        Mf::Trunc => "trunc",
        Mf::Exp => "exp",
        Mf::Exp2 => "exp2",
        Mf::Log => "log",
        Mf::Log2 => "log2",
        Mf::Pow => "pow",
        Mf::Dot => "dot",
        Mf::Cross => "cross",
        Mf::Distance => "distance",
        Mf::Length => "length",
        Mf::Normalize => "normalize",
        Mf::FaceForward => "faceForward",
        Mf::Reflect => "reflect",
        Mf::Refract => "refract",
        Mf::Sign => "sign",
        Mf::Mix => "mix",
        Mf::Step => "step",
        Mf::SmoothStep => "smoothstep",
        Mf::Sqrt => "sqrt",
        Mf::InverseSqrt => "inverseSqrt",
        Mf::Transpose => "transpose",
        Mf::Determinant => "determinant",
        Mf::Inverse => "inverse",
        _ => return None,
    })
}

fn statement_name(s: &Statement) -> String {
    let debug = format!("{s:?}");
    debug
        .split(|c: char| !c.is_ascii_alphanumeric())
        .next()
        .unwrap_or_default()
        .to_string()
}

fn expression_name(e: &Expression) -> String {
    let debug = format!("{e:?}");
    debug
        .split(|c: char| !c.is_ascii_alphanumeric())
        .next()
        .unwrap_or_default()
        .to_string()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn write_wgsl(wgsl: &str) -> Result<String, Error> {
        let module = naga::front::wgsl::parse_str(wgsl).expect("parses");
        let info = naga::valid::Validator::new(
            naga::valid::ValidationFlags::all(),
            naga::valid::Capabilities::empty(),
        )
        .validate(&module)
        .expect("validates");
        let options = Options {
            exports: [("f".to_string(), "color".to_string())].into(),
        };
        Writer::new(&module, &info, &options)
            .write()
            .map(|w| w.text)
    }

    #[test]
    fn locals_loops_and_loads_keep_nagas_evaluation_order() {
        let text = write_wgsl(LOOP).unwrap();
        // A load is a constant where naga evaluates it, so `before` is the value before the store.
        assert!(text.contains("const a = float(0).toVar();"), "{text}");
        assert!(text.contains("Loop(() => {"), "{text}");
        assert!(text.contains("Break();"), "{text}");
        assert!(text.contains("const before = a.toConst();"), "{text}");
        assert!(text.contains("\"color\": (...args)"), "{text}");
        // Deterministic: the same module gives the same text.
        assert_eq!(text, write_wgsl(LOOP).unwrap());
    }

    const LOOP: &str = "fn f(x: f32) -> f32 {
            var a = x;
            var i = 0;
            loop {
                if i >= 4 { break; }
                let before = a;
                a = a * 2.0;
                i = i + 1;
                a = a + before;
            }
            return a;
        }";

    #[test]
    fn a_return_inside_control_flow_is_a_typed_error_with_its_span() {
        let wgsl = "fn f(x: f32) -> f32 {\n    if x > 0.0 {\n        return 1.0;\n    }\n    return 0.0;\n}\n";
        let e = write_wgsl(wgsl).unwrap_err();
        assert_eq!(e.function, "f");
        assert!(e.what.contains("return inside control flow"), "{e}");
        let span = e.span.clone().expect("a span");
        assert!(wgsl[span].contains("return 1.0"), "{e}");
    }

    #[test]
    fn identifiers_never_shadow_tsl_or_javascript() {
        let text = write_wgsl(
            "fn f(x: f32) -> f32 {
                let float = x + 1.0;
                let new = float * float;
                return new;
            }",
        )
        .unwrap();
        assert!(text.contains("const float_ = "), "{text}");
        assert!(text.contains("const new_ = "), "{text}");
    }
}
