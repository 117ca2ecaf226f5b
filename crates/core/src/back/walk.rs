//! One walk over naga's IR for the writers that translate a validated module into another
//! language: core's GLSL ES writer ([`super::glsl_es`]) and the `three-tsl` host's TSL writer.
//!
//! As naga's own back ends share `naga::back` (its `FunctionCtx`, `FunctionType`, `Baked`
//! names and the `bake_ref_count` rule), the walk owns what does not depend on the language:
//! the statement and expression dispatch, naga's rule for which emitted expressions get a name
//! of their own ([`Bake`]), the text of each expression once written ([`Scope`]: written once,
//! then reused), the names of arguments and locals, and the nesting depth. A writer implements
//! [`Spelling`] with its language's spelling of each construct, and names what it cannot
//! translate through [`Untranslated`]; the walk adds the function and the span.

use naga::back::{COMPONENTS, FunctionCtx, FunctionType};
use naga::valid::FunctionInfo;
use naga::{
    BinaryOperator, Block, Constant, DerivativeAxis, DerivativeControl, Expression, Function,
    GlobalVariable, Handle, Literal, LocalVariable, MathFunction, Module, RelationalFunction,
    Scalar, ScalarKind, Span, Statement, Type, TypeInner, UnaryOperator, VectorSize,
};
use std::collections::HashMap;
use std::fmt::Write as _;

/// Why an expression has no text: IR the language does not translate (the walk adds the
/// function and the span), or an error the writer already made (an interface it lacks).
#[derive(Debug)]
pub(crate) enum Untranslated<E> {
    What(String),
    Error(E),
}

impl<E> From<String> for Untranslated<E> {
    fn from(what: String) -> Self {
        Untranslated::What(what)
    }
}

impl<E> Untranslated<E> {
    /// An expression kind the language has no translation for at all.
    pub(crate) fn expression(e: &Expression) -> Self {
        Untranslated::What(format!("the expression {}", ir_variant_name(e)))
    }
}

impl<E> From<&str> for Untranslated<E> {
    fn from(what: &str) -> Self {
        Untranslated::What(what.into())
    }
}

/// An expression's text, or why it has none.
pub(crate) type Spelt<E> = Result<String, Untranslated<E>>;

/// What an emitted expression is named after when naga's rule binds it to a variable.
#[derive(Debug, Clone, Copy)]
pub(crate) enum Bake<'a> {
    /// A named expression (a WGSL `let`): its name.
    Named(&'a str),
    /// A temporary, `_e<N>` after the expression's handle, as naga's back ends name them.
    Temporary(Handle<Expression>),
}

impl Bake<'_> {
    /// The name the writer starts from (its namer may suffix it).
    pub(crate) fn hint(&self) -> String {
        match *self {
            Bake::Named(name) => name.to_string(),
            Bake::Temporary(h) => format!("_e{}", h.index()),
        }
    }
}

/// The state of the function being written.
pub(crate) struct Scope<'a> {
    /// naga's own context: which function, its validation info, expressions and names.
    pub ctx: FunctionCtx<'a>,
    pub function: &'a Function,
    /// The function's WGSL name, for errors.
    pub name: String,
    /// What the code calls each argument and each local.
    pub arguments: Vec<String>,
    pub locals: HashMap<Handle<LocalVariable>, String>,
    /// The text of each expression written or bound so far, by handle index.
    texts: Vec<Option<String>>,
    /// The nesting depth of the statement being written (its indentation).
    pub level: usize,
}

impl<'a> Scope<'a> {
    pub(crate) fn new(
        ty: FunctionType,
        function: &'a Function,
        info: &'a FunctionInfo,
        name: String,
        level: usize,
    ) -> Self {
        Scope {
            ctx: FunctionCtx {
                ty,
                info,
                expressions: &function.expressions,
                named_expressions: &function.named_expressions,
            },
            function,
            name,
            arguments: Vec::new(),
            locals: HashMap::new(),
            texts: vec![None; function.expressions.len()],
            level,
        }
    }

    /// naga's rule for an emitted expression: named, or used at least as often as its
    /// [`Expression::bake_ref_count`] (loads, samples and derivatives once, other values
    /// twice, accesses never), so every value is computed where naga computes it.
    pub(crate) fn bake(&self, h: Handle<Expression>) -> Option<Bake<'a>> {
        let named = self.ctx.named_expressions;
        if let Some(name) = named.get(&h) {
            return Some(Bake::Named(name));
        }
        let e = &self.function.expressions[h];
        (self.ctx.info[h].ref_count >= e.bake_ref_count()).then_some(Bake::Temporary(h))
    }

    /// The type of expression `h`'s value.
    pub(crate) fn inner(&self, module: &'a Module, h: Handle<Expression>) -> &'a TypeInner {
        let info: &'a FunctionInfo = self.ctx.info;
        info[h].ty.inner_with(&module.types)
    }
}

/// The variant of a naga IR item (`Expression`, `Statement`), as the writers over naga's IR
/// name what they cannot translate.
pub(crate) fn ir_variant_name(item: &impl std::fmt::Debug) -> String {
    let debug = format!("{item:?}");
    debug
        .split(|c: char| !c.is_ascii_alphanumeric())
        .next()
        .unwrap_or_default()
        .to_string()
}

/// A statement whose spelling is one line (or the line opening or closing a block).
#[derive(Debug, Clone, Copy)]
pub(crate) enum Line<'t> {
    /// The line opening `if`'s accept block, on the condition's text.
    If(&'t str),
    /// The line between the accept and the reject block.
    Else,
    /// The line closing `if`.
    EndIf,
    Break,
    Continue,
    Kill,
    Store {
        pointer: &'t str,
        value: &'t str,
    },
}

/// One language's spelling of naga's IR. The provided methods are the walk; a writer supplies
/// the rest. Each expression method gets its operands' texts, written by the walk in the
/// order the IR lists them.
pub(crate) trait Spelling<'a> {
    type Error;
    /// One level of indentation.
    const INDENT: &'static str;

    fn module(&self) -> &'a Module;
    /// The error for IR without a translation in `function`.
    fn unsupported(&self, function: &str, what: String, span: Option<Span>) -> Self::Error;

    /// Whether the language holds the value of `h` in a variable where naga's rule bakes it.
    fn holds(&self, scope: &Scope<'a>, h: Handle<Expression>) -> bool;
    /// Declares `value` (the text of `h`) under a new name made from `bake`; returns the name.
    fn bind(
        &mut self,
        scope: &Scope<'a>,
        h: Handle<Expression>,
        bake: Bake<'a>,
        value: &str,
        out: &mut String,
    ) -> Result<String, Self::Error>;
    fn line(&mut self, line: Line<'_>) -> String;
    fn function_name(&self, function: Handle<Function>) -> String;
    /// Whether a call passes an argument of this type (GLSL has no separate samplers).
    fn passes(&self, _argument: &TypeInner) -> bool {
        true
    }
    fn write_loop(
        &mut self,
        scope: &mut Scope<'a>,
        body: &'a Block,
        continuing: &'a Block,
        break_if: Option<Handle<Expression>>,
        span: Span,
        out: &mut String,
    ) -> Result<(), Self::Error>;
    fn write_return(
        &mut self,
        scope: &mut Scope<'a>,
        value: Option<Handle<Expression>>,
        span: Span,
        out: &mut String,
    ) -> Result<(), Self::Error>;

    fn literal(&mut self, literal: Literal) -> Spelt<Self::Error>;
    fn constant(&mut self, constant: Handle<Constant>) -> Spelt<Self::Error>;
    fn zero(&mut self, ty: Handle<Type>) -> Spelt<Self::Error>;
    fn compose(&mut self, ty: Handle<Type>, parts: &[String]) -> Spelt<Self::Error>;
    fn global(&mut self, global: Handle<GlobalVariable>) -> Spelt<Self::Error>;
    /// `base[index]` with a computed index.
    fn access(
        &mut self,
        scope: &Scope<'a>,
        base: Handle<Expression>,
        b: &str,
        i: &str,
    ) -> Spelt<Self::Error>;
    /// A member, component or element of `base` at a constant index.
    fn access_index(
        &mut self,
        scope: &Scope<'a>,
        base: Handle<Expression>,
        b: &str,
        index: u32,
    ) -> Spelt<Self::Error>;
    fn splat(&mut self, size: VectorSize, scalar: Scalar, v: &str) -> Spelt<Self::Error>;
    /// `ImageSample`, `ImageQuery` and `ImageLoad`, whose operands the language writes itself
    /// (which ones, and in which form, differ).
    fn image(&mut self, scope: &mut Scope<'a>, e: &'a Expression) -> Spelt<Self::Error>;
    fn unary(
        &mut self,
        scope: &Scope<'a>,
        op: UnaryOperator,
        expr: Handle<Expression>,
        v: &str,
    ) -> Spelt<Self::Error>;
    fn binary(
        &mut self,
        scope: &Scope<'a>,
        op: BinaryOperator,
        left: Handle<Expression>,
        l: &str,
        r: &str,
    ) -> Spelt<Self::Error>;
    /// `select`, on the texts of the condition, accept and reject values.
    fn select(
        &mut self,
        scope: &Scope<'a>,
        condition: Handle<Expression>,
        accept: Handle<Expression>,
        texts: [&str; 3],
    ) -> Spelt<Self::Error>;
    fn derivative(
        &mut self,
        axis: DerivativeAxis,
        ctrl: DerivativeControl,
        v: &str,
    ) -> Spelt<Self::Error>;
    fn relational(&mut self, fun: RelationalFunction, v: &str) -> Spelt<Self::Error>;
    fn math(
        &mut self,
        scope: &Scope<'a>,
        fun: MathFunction,
        arg: Handle<Expression>,
        args: &[String],
    ) -> Spelt<Self::Error>;
    fn cast(
        &mut self,
        scope: &Scope<'a>,
        expr: Handle<Expression>,
        kind: ScalarKind,
        convert: Option<u8>,
        v: &str,
    ) -> Spelt<Self::Error>;

    /// The type of expression `h`'s value.
    fn inner_of(&self, scope: &Scope<'a>, h: Handle<Expression>) -> &'a TypeInner {
        scope.inner(self.module(), h)
    }

    /// The text of expression `h`: its variable where it was bound, else written out once.
    fn expression(
        &mut self,
        scope: &mut Scope<'a>,
        h: Handle<Expression>,
    ) -> Result<String, Self::Error> {
        if let Some(text) = &scope.texts[h.index()] {
            return Ok(text.clone());
        }
        let text = match self.write_expression(scope, h) {
            Ok(text) => text,
            Err(Untranslated::What(what)) => {
                let span = scope.function.expressions.get_span(h);
                return Err(self.unsupported(&scope.name, what, Some(span)));
            }
            Err(Untranslated::Error(e)) => return Err(e),
        };
        scope.texts[h.index()] = Some(text.clone());
        Ok(text)
    }

    /// An operand's text inside a [`Spelling`] method.
    fn operand(&mut self, scope: &mut Scope<'a>, h: Handle<Expression>) -> Spelt<Self::Error> {
        self.expression(scope, h).map_err(Untranslated::Error)
    }

    /// The dispatch over naga's expressions.
    fn write_expression(
        &mut self,
        scope: &mut Scope<'a>,
        h: Handle<Expression>,
    ) -> Spelt<Self::Error> {
        let function: &'a Function = scope.function;
        let e = &function.expressions[h];
        match *e {
            Expression::Literal(l) => self.literal(l),
            Expression::Constant(c) => self.constant(c),
            Expression::ZeroValue(ty) => self.zero(ty),
            Expression::Compose { ty, ref components } => {
                let mut parts = Vec::with_capacity(components.len());
                for c in components {
                    parts.push(self.operand(scope, *c)?);
                }
                self.compose(ty, &parts)
            }
            Expression::Access { base, index } => {
                let (b, i) = (self.operand(scope, base)?, self.operand(scope, index)?);
                self.access(scope, base, &b, &i)
            }
            Expression::AccessIndex { base, index } => {
                let b = self.operand(scope, base)?;
                self.access_index(scope, base, &b, index)
            }
            Expression::Splat { size, value } => {
                let v = self.operand(scope, value)?;
                let scalar = self.inner_of(scope, value).scalar().unwrap_or(Scalar::F32);
                self.splat(size, scalar, &v)
            }
            Expression::Swizzle {
                size,
                vector,
                pattern,
            } => {
                let v = self.operand(scope, vector)?;
                let p: String = pattern[..size as usize]
                    .iter()
                    .map(|c| COMPONENTS[*c as usize])
                    .collect();
                Ok(format!("{v}.{p}"))
            }
            Expression::FunctionArgument(i) => scope
                .arguments
                .get(i as usize)
                .cloned()
                .ok_or_else(|| format!("the argument {i}").into()),
            Expression::GlobalVariable(g) => self.global(g),
            Expression::LocalVariable(l) => scope
                .locals
                .get(&l)
                .cloned()
                .ok_or_else(|| "an undeclared local".into()),
            Expression::Load { pointer } => self.operand(scope, pointer),
            Expression::ImageSample { .. }
            | Expression::ImageQuery { .. }
            | Expression::ImageLoad { .. } => self.image(scope, e),
            Expression::Unary { op, expr } => {
                let v = self.operand(scope, expr)?;
                self.unary(scope, op, expr, &v)
            }
            Expression::Binary { op, left, right } => {
                let (l, r) = (self.operand(scope, left)?, self.operand(scope, right)?);
                self.binary(scope, op, left, &l, &r)
            }
            Expression::Select {
                condition,
                accept,
                reject,
            } => {
                let c = self.operand(scope, condition)?;
                let (a, r) = (self.operand(scope, accept)?, self.operand(scope, reject)?);
                self.select(scope, condition, accept, [&c, &a, &r])
            }
            Expression::Derivative { axis, ctrl, expr } => {
                let v = self.operand(scope, expr)?;
                self.derivative(axis, ctrl, &v)
            }
            Expression::Relational { fun, argument } => {
                let v = self.operand(scope, argument)?;
                self.relational(fun, &v)
            }
            Expression::Math {
                fun,
                arg,
                arg1,
                arg2,
                arg3,
            } => {
                let mut args = vec![self.operand(scope, arg)?];
                for a in [arg1, arg2, arg3].into_iter().flatten() {
                    args.push(self.operand(scope, a)?);
                }
                self.math(scope, fun, arg, &args)
            }
            Expression::As {
                expr,
                kind,
                convert,
            } => {
                let v = self.operand(scope, expr)?;
                self.cast(scope, expr, kind, convert, &v)
            }
            Expression::CallResult(_) => Err("a call result before its call".into()),
            ref other => Err(Untranslated::expression(other)),
        }
    }

    /// The statements of `block`, one level deeper.
    fn block(
        &mut self,
        scope: &mut Scope<'a>,
        block: &'a Block,
        out: &mut String,
    ) -> Result<(), Self::Error> {
        scope.level += 1;
        for (s, span) in block.span_iter() {
            self.statement(scope, s, *span, out)?;
        }
        scope.level -= 1;
        Ok(())
    }

    /// The dispatch over naga's statements, at `scope.level`.
    fn statement(
        &mut self,
        scope: &mut Scope<'a>,
        s: &'a Statement,
        span: Span,
        out: &mut String,
    ) -> Result<(), Self::Error> {
        let pad = Self::INDENT.repeat(scope.level);
        let line = match *s {
            Statement::Emit(ref range) => {
                for h in range.clone() {
                    let Some(bake) = scope.bake(h) else {
                        continue;
                    };
                    if !self.holds(scope, h) {
                        continue;
                    }
                    let value = self.expression(scope, h)?;
                    let name = self.bind(scope, h, bake, &value, out)?;
                    scope.texts[h.index()] = Some(name);
                }
                return Ok(());
            }
            Statement::Block(ref b) => {
                let _ = writeln!(out, "{pad}{{");
                self.block(scope, b, out)?;
                let _ = writeln!(out, "{pad}}}");
                return Ok(());
            }
            Statement::If {
                condition,
                ref accept,
                ref reject,
            } => {
                let c = self.expression(scope, condition)?;
                let _ = writeln!(out, "{pad}{}", self.line(Line::If(&c)));
                self.block(scope, accept, out)?;
                if !reject.is_empty() {
                    let _ = writeln!(out, "{pad}{}", self.line(Line::Else));
                    self.block(scope, reject, out)?;
                }
                self.line(Line::EndIf)
            }
            Statement::Loop {
                ref body,
                ref continuing,
                break_if,
            } => return self.write_loop(scope, body, continuing, break_if, span, out),
            Statement::Break => self.line(Line::Break),
            Statement::Continue => self.line(Line::Continue),
            Statement::Kill => self.line(Line::Kill),
            Statement::Store { pointer, value } => {
                let p = self.expression(scope, pointer)?;
                let v = self.expression(scope, value)?;
                self.line(Line::Store {
                    pointer: &p,
                    value: &v,
                })
            }
            Statement::Call {
                function,
                ref arguments,
                result,
            } => {
                let mut args = Vec::new();
                for a in arguments {
                    if self.passes(self.inner_of(scope, *a)) {
                        args.push(self.expression(scope, *a)?);
                    }
                }
                let call = format!("{}({})", self.function_name(function), args.join(", "));
                match result {
                    Some(r) => {
                        let name = self.bind(scope, r, Bake::Temporary(r), &call, out)?;
                        scope.texts[r.index()] = Some(name);
                        return Ok(());
                    }
                    None => format!("{call};"),
                }
            }
            Statement::Return { value } => return self.write_return(scope, value, span, out),
            ref other => {
                let what = format!("the statement {}", ir_variant_name(other));
                return Err(self.unsupported(&scope.name, what, Some(span)));
            }
        };
        let _ = writeln!(out, "{pad}{line}");
        Ok(())
    }
}

/// A WGSL module parsed and validated, for the writers' tests.
#[cfg(test)]
pub(crate) fn validated(wgsl: &str) -> (Module, naga::valid::ModuleInfo) {
    let module = naga::front::wgsl::parse_str(wgsl).expect("parses");
    let info = naga::valid::Validator::new(
        naga::valid::ValidationFlags::all(),
        naga::valid::Capabilities::empty(),
    )
    .validate(&module)
    .expect("validates");
    (module, info)
}
