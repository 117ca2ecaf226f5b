//! The builder a node writes its code with ([`NodeBuilder`]), modelled on three.js's
//! NodeBuilder and naga's emitter: the node asks for its inputs, parameters, textures and
//! builtins as typed [`Expr`]s, binds values with [`NodeBuilder::let_`], declares mutable
//! state and control flow (`var`, loops, `if`, `break`), and writes each output once. Core
//! hands out every name, owns indentation and layout, counts uses (a value nobody reads is
//! dropped from the structure, not from text), folds constants, checks types, and reports every
//! misuse with the node's id.

pub mod cost;
pub mod expr;
pub(crate) mod names;
pub mod ports;
pub(crate) mod render;
pub mod snippet;
pub(crate) mod split;
mod ty;

pub use cost::CostCounter;
pub use expr::select;

pub use self::expr::{Expr, Ty};
use self::expr::{Kind, ValueId};
use self::names::Names;
pub use self::ports::{
    Dynamic, InPort, InputName, OutPort, OutputName, ParamName, ParamPort, port_name,
};
pub use self::snippet::{Helper, Snippet};
use crate::signature::{Builtin, Stage, TextureDimension};
use std::rc::Rc;

/// One statement of a stage's body.
#[derive(Debug, Clone)]
pub(crate) enum Stmt {
    Let {
        id: ValueId,
        value: Expr,
    },
    Var {
        id: ValueId,
        init: Expr,
    },
    Assign {
        id: ValueId,
        value: Expr,
    },
    Loop(Vec<Stmt>),
    /// `if (cond) { break; }` inside a loop.
    BreakIf(Expr),
    If {
        cond: Expr,
        then: Vec<Stmt>,
        otherwise: Vec<Stmt>,
    },
    /// `for (var i = 0; i < count; i = i + 1) { body }` with `i: i32`.
    For {
        counter: ValueId,
        count: Expr,
        body: Vec<Stmt>,
    },
    /// Kept only when the statement after it is.
    Comment(Rc<str>),
    /// Core's stores into the stage's output (`out.x = v;`, `_ = v;`, `return v;`): always live.
    Effect {
        prefix: Rc<str>,
        value: Expr,
    },
}

/// A mutable local (`var`).
#[derive(Debug, Clone)]
pub struct Var {
    id: ValueId,
    ty: Ty,
}

impl Var {
    /// The current value.
    pub fn get(&self) -> Expr {
        Expr::value(self.id, self.ty)
    }
}

/// A texture and the sampler bound next to it.
#[derive(Debug, Clone)]
pub struct Texture {
    pub(crate) texture: Rc<str>,
    pub(crate) sampler: Rc<str>,
    pub(crate) dimension: TextureDimension,
}

impl Texture {
    /// The type of the texture binding.
    pub fn ty(&self) -> Ty {
        match self.dimension {
            TextureDimension::D2 => Ty::Texture2d,
            TextureDimension::Cube => Ty::TextureCube,
        }
    }
    fn coords_ty(&self) -> Ty {
        match self.dimension {
            TextureDimension::D2 => Ty::Vec2,
            TextureDimension::Cube => Ty::Vec3,
        }
    }
    fn sample_call(&self, name: &'static str, coords: &Expr, extra: &[Expr]) -> Expr {
        if coords.ty() != self.coords_ty() {
            return Expr::invalid(
                format!(
                    "`{name}` of a {:?} texture takes {} coordinates, not {}",
                    self.dimension,
                    self.coords_ty(),
                    coords.ty()
                ),
                Ty::Vec4,
            );
        }
        let bindings = [
            Expr::shared_ident(self.texture.clone(), self.ty()),
            Expr::shared_ident(self.sampler.clone(), Ty::Sampler),
            coords.clone(),
        ];
        match extra {
            [] => Expr::call(name, &bindings, Ty::Vec4),
            _ => Expr::call(name, &[&bindings[..], extra].concat(), Ty::Vec4),
        }
    }
    /// `textureSample`: implicit derivatives, fragment stage, uniform control flow.
    pub fn sample(&self, coords: &Expr) -> Expr {
        self.sample_call("textureSample", coords, &[])
    }
    /// `textureSampleLevel` at an explicit mip level.
    pub fn sample_level(&self, coords: &Expr, level: &Expr) -> Expr {
        if level.ty() != Ty::F32 {
            return Expr::invalid(format!("a mip level is f32, not {}", level.ty()), Ty::Vec4);
        }
        self.sample_call("textureSampleLevel", coords, std::slice::from_ref(level))
    }
    /// `textureSampleGrad` with explicit derivatives (loops, seams).
    pub fn sample_grad(&self, coords: &Expr, ddx: &Expr, ddy: &Expr) -> Expr {
        if ddx.ty() != coords.ty() || ddy.ty() != coords.ty() {
            return Expr::invalid(
                format!(
                    "derivatives {} / {} for {} coordinates",
                    ddx.ty(),
                    ddy.ty(),
                    coords.ty()
                ),
                Ty::Vec4,
            );
        }
        self.sample_call("textureSampleGrad", coords, &[ddx.clone(), ddy.clone()])
    }
    /// `textureDimensions(t, level)`, `vec2<u32>`.
    pub fn dimensions(&self, level: i32) -> Expr {
        Expr::call(
            "textureDimensions",
            &[Expr::ident(&self.texture, self.ty()), Expr::i32(level)],
            Ty::Vec2U,
        )
    }
}

/// What a node reads: its inputs' values (or textures), parameters and builtins.
#[derive(Debug, Clone)]
pub(crate) enum InputValue {
    Value(Expr),
    Texture(Texture),
}

#[derive(Debug)]
pub(crate) struct OutputSlot {
    pub name: &'static str,
    pub id: ValueId,
    pub ty: Ty,
    pub unit: bool,
    pub written: bool,
}

/// The code of one node (or of core's own entry-point prologue) under construction.
pub struct NodeBuilder<'a> {
    pub(crate) names: &'a mut Names,
    /// What every name this builder hands out starts with (`n<k>`; empty for core's own code).
    pub(crate) prefix: &'a str,
    pub(crate) stage: Stage,
    pub(crate) inputs: Vec<(&'static str, InputValue)>,
    pub(crate) outputs: Vec<OutputSlot>,
    pub(crate) params: Vec<(&'static str, Expr)>,
    pub(crate) textures: Vec<(&'static str, Texture)>,
    pub(crate) builtins: Vec<(Builtin, Expr)>,
    /// Innermost block last.
    pub(crate) blocks: Vec<Vec<Stmt>>,
    pub(crate) loop_depth: usize,
    pub(crate) misuse: Vec<String>,
}

impl<'a> NodeBuilder<'a> {
    pub(crate) fn new(names: &'a mut Names, prefix: &'a str, stage: Stage) -> Self {
        NodeBuilder {
            names,
            prefix,
            stage,
            inputs: Vec::new(),
            outputs: Vec::new(),
            params: Vec::new(),
            textures: Vec::new(),
            builtins: Vec::new(),
            blocks: vec![Vec::new()],
            loop_depth: 0,
            misuse: Vec::new(),
        }
    }

    fn misuse(&mut self, message: String) {
        self.misuse.push(message);
    }

    /// The stage the code runs in.
    pub fn stage(&self) -> Stage {
        self.stage
    }

    /// An input's value, converted to the declared type (a splat stays visible as such, so
    /// arithmetic keeps the scalar). Unit when core knows it is (builtins, unit outputs).
    pub fn input(&mut self, name: impl InputName) -> Expr {
        let name = name.input_name();
        match self.inputs.iter().find(|(n, _)| *n == name) {
            Some((_, InputValue::Value(e))) => e.clone(),
            Some((_, InputValue::Texture(_))) => {
                self.misuse(format!(
                    "input `{name}` is a texture: use `texture(\"{name}\")`"
                ));
                Expr::invalid("", Ty::F32)
            }
            None => {
                self.misuse(format!("asked for unknown input `{name}`"));
                Expr::invalid("", Ty::F32)
            }
        }
    }

    /// A parameter, read from the material's uniform block.
    pub fn param(&mut self, name: impl ParamName) -> Expr {
        let name = name.param_name();
        match self.params.iter().find(|(n, _)| *n == name) {
            Some((_, e)) => e.clone(),
            None => {
                self.misuse(format!("asked for unknown parameter `{name}`"));
                Expr::invalid("", Ty::F32)
            }
        }
    }

    /// A texture-typed input or an owned resource, with its sampler.
    pub fn texture(&mut self, name: impl InputName) -> Texture {
        let name = name.input_name();
        let found = self
            .textures
            .iter()
            .find(|(n, _)| *n == name)
            .map(|(_, t)| t.clone())
            .or_else(|| {
                self.inputs.iter().find_map(|(n, v)| match v {
                    InputValue::Texture(t) if *n == name => Some(t.clone()),
                    _ => None,
                })
            });
        found.unwrap_or_else(|| {
            self.misuse(format!("asked for unknown texture `{name}`"));
            Texture {
                texture: "sl_invalid".into(),
                sampler: "sl_invalid".into(),
                dimension: TextureDimension::D2,
            }
        })
    }

    /// A builtin the signature lists in `builtins`.
    pub fn builtin(&mut self, builtin: Builtin) -> Expr {
        match self.builtins.iter().find(|(b, _)| *b == builtin) {
            Some((_, e)) => e.clone(),
            None => {
                self.misuse(format!(
                    "used builtin `{}` without declaring it in its signature",
                    builtin.name()
                ));
                Expr::invalid("", Ty::from(builtin.ty()))
            }
        }
    }

    fn push(&mut self, stmt: Stmt) {
        self.blocks.last_mut().expect("a block is open").push(stmt);
    }

    fn checked(&mut self, e: &Expr) -> bool {
        if !e.holds(self::expr::Node::INVALID) {
            return true;
        }
        let mut bad = None;
        self::expr::visit(e, &mut |kind| {
            if let Kind::Invalid(m) = kind
                && bad.is_none()
            {
                bad = Some(m.clone());
            }
        });
        match bad {
            Some(m) if !m.is_empty() => {
                self.misuse(m.to_string());
                false
            }
            Some(_) => false,
            None => true,
        }
    }

    /// Binds `value` to a fresh name (`hint` makes it readable) and returns that name.
    pub fn let_(&mut self, hint: &str, value: Expr) -> Expr {
        self.checked(&value);
        let id = self.names.value(self.prefix, hint);
        let e = Expr::value(id, value.ty()).with_unit(value.is_unit());
        self.push(Stmt::Let { id, value });
        e
    }

    /// `value` itself when writing it twice costs nothing (a name, a literal), else a `let`.
    pub fn bind(&mut self, hint: &str, value: Expr) -> Expr {
        if value.is_trivial() {
            value
        } else {
            self.let_(hint, value)
        }
    }

    /// A mutable local initialized to `init`.
    pub fn var(&mut self, hint: &str, init: Expr) -> Var {
        self.checked(&init);
        let id = self.names.value(self.prefix, hint);
        let ty = init.ty();
        self.push(Stmt::Var { id, init });
        Var { id, ty }
    }

    /// Records a misuse when `e` holds one, or else when it is not of type `want`; whether it is
    /// usable.
    fn expect(&mut self, e: &Expr, want: Ty, what: &str) -> bool {
        if !self.checked(e) {
            return false;
        }
        if e.ty() != want {
            self.misuse(format!("{what} is {want}, not {}", e.ty()));
            return false;
        }
        true
    }

    pub fn assign(&mut self, var: &Var, value: Expr) {
        if self.expect(&value, var.ty, "the value assigned to a variable") {
            self.push(Stmt::Assign { id: var.id, value });
        }
    }

    fn block(&mut self, body: impl FnOnce(&mut Self)) -> Vec<Stmt> {
        self.blocks.push(Vec::new());
        body(self);
        self.blocks.pop().unwrap_or_default()
    }

    /// `loop { body }`: leave it with [`NodeBuilder::break_if`]. Texture lookups inside need
    /// explicit derivatives or levels (uniform control flow).
    pub fn loop_(&mut self, body: impl FnOnce(&mut Self)) {
        self.loop_depth += 1;
        let stmts = self.block(body);
        self.loop_depth -= 1;
        self.push(Stmt::Loop(stmts));
    }

    /// `for (var i = 0; i < count; i = i + 1)`, the counter (`i32`) handed to `body`.
    pub fn for_range(&mut self, hint: &str, count: u32, body: impl FnOnce(&mut Self, Expr)) {
        let counter = self.names.value(self.prefix, hint);
        let i = Expr::value(counter, Ty::I32);
        self.loop_depth += 1;
        let stmts = self.block(|b| body(b, i));
        self.loop_depth -= 1;
        self.push(Stmt::For {
            counter,
            count: Expr::i32(count.min(i32::MAX as u32) as i32),
            body: stmts,
        });
    }

    /// Leaves the innermost loop when `cond` holds.
    pub fn break_if(&mut self, cond: Expr) {
        if self.loop_depth == 0 {
            self.misuse("`break_if` outside a loop".into());
        }
        self.expect(&cond, Ty::Bool, "a break condition");
        self.push(Stmt::BreakIf(cond));
    }

    /// `if (cond) { then }`.
    pub fn if_(&mut self, cond: Expr, then: impl FnOnce(&mut Self)) {
        self.if_else(cond, then, |_| {});
    }

    /// `if (cond) { then } else { otherwise }`.
    pub fn if_else(
        &mut self,
        cond: Expr,
        then: impl FnOnce(&mut Self),
        otherwise: impl FnOnce(&mut Self),
    ) {
        self.expect(&cond, Ty::Bool, "an if condition");
        let then = self.block(then);
        let otherwise = self.block(otherwise);
        self.push(Stmt::If {
            cond,
            then,
            otherwise,
        });
    }

    /// A comment, written before the next statement if that one is kept.
    pub fn comment(&mut self, text: &str) {
        self.push(Stmt::Comment(text.into()));
    }

    /// Writes output `port` (once) and returns it for the node's further use. A port declared
    /// unit must get a value core knows is unit.
    pub fn output(&mut self, port: impl OutputName, value: Expr) -> Expr {
        let port = port.output_name();
        let Some(slot) = self.outputs.iter().position(|o| o.name == port) else {
            self.misuse(format!("wrote unknown output `{port}`"));
            return Expr::invalid("", value.ty());
        };
        if !self.checked(&value) {
            return Expr::invalid("", value.ty());
        }
        let (id, ty, unit, written) = {
            let o = &self.outputs[slot];
            (o.id, o.ty, o.unit, o.written)
        };
        if written {
            self.misuse(format!("wrote output `{port}` twice"));
        } else if value.ty() != ty {
            self.misuse(format!(
                "output `{port}` is {ty}, the code wrote {}",
                value.ty()
            ));
        } else if unit && !value.is_unit() {
            self.misuse(format!(
                "output `{port}` is declared unit length but its value is not known to be"
            ));
        }
        self.outputs[slot].written = true;
        let e = Expr::value(id, ty).with_unit(unit || value.is_unit());
        self.push(Stmt::Let { id, value });
        e
    }

    /// Calls a module-scope helper function (checked against its header).
    pub fn call(&mut self, helper: &'static Helper, args: &[Expr]) -> Expr {
        match helper.header() {
            Ok((params, ret)) => {
                let tys: Vec<Ty> = args.iter().map(Expr::ty).collect();
                if tys != params {
                    self.misuse(format!(
                        "`{}` takes ({}), called with ({})",
                        helper.name,
                        params
                            .iter()
                            .map(|t| t.wgsl())
                            .collect::<Vec<_>>()
                            .join(", "),
                        tys.iter().map(|t| t.wgsl()).collect::<Vec<_>>().join(", ")
                    ));
                    return Expr::invalid("", ret);
                }
                Expr::with_args(args, ret, |args| Kind::Helper(helper, args))
            }
            Err(e) => {
                self.misuse(format!("helper `{}`: {e}", helper.name));
                Expr::invalid("", Ty::F32)
            }
        }
    }

    /// A [`Snippet`] of type `ty` with its named arguments.
    pub fn snippet(&mut self, template: &str, args: &[(&str, &Expr)], ty: Ty) -> Expr {
        let names: Vec<&str> = args.iter().map(|(n, _)| *n).collect();
        match Snippet::parse(template, &names) {
            Ok(s) => {
                let values: Vec<Expr> = args.iter().map(|(_, e)| (*e).clone()).collect();
                Expr::with_args(&values, ty, |values| Kind::Snippet(Rc::new(s), values))
            }
            Err(e) => {
                self.misuse(e);
                Expr::invalid("", ty)
            }
        }
    }

    /// `v` scaled to unit length, zero staying zero (never NaN): `v * inverseSqrt(max(dot(v, v),
    /// 1e-30))`, four instructions. A huge vector whose dot overflows becomes zero; only below
    /// |v| = 1e-15 is the result shorter than unit. `v` itself when already unit.
    pub fn safe_normalize(&mut self, hint: &str, v: Expr) -> Expr {
        if v.is_unit() {
            return v;
        }
        let v = self.bind(&[hint, "_raw"].concat(), v);
        let n = &v * v.dot(&v).max(&Expr::f32(1e-30)).inverse_sqrt();
        self.let_(hint, n.with_unit(true))
    }

    /// `v` scaled to unit length, or `fallback` when it is zero or not finite: divides by the
    /// largest component first, so huge and denormal vectors normalize too. `v` itself when
    /// already unit (a zero builtin then stays zero: no fallback).
    pub fn robust_normalize(&mut self, hint: &str, v: Expr, fallback: Expr) -> Expr {
        if v.is_unit() {
            return v;
        }
        let v = self.bind(&[hint, "_in"].concat(), v);
        let m = self.let_(
            &[hint, "_m"].concat(),
            v.x().abs().max(&v.y().abs()).max(&v.z().abs()),
        );
        let ok = self.let_(
            &[hint, "_ok"].concat(),
            m.gt(&Expr::f32(0.0)) & m.le(&Expr::f32(f32::MAX)),
        );
        let w = self.let_(
            &[hint, "_w"].concat(),
            &v / self::expr::select(&Expr::f32(1.0), &m, &ok),
        );
        let unit = &w * w.dot(&w).max(&Expr::f32(1.0)).inverse_sqrt();
        let fallback_unit = fallback.is_unit() || fallback.is_unit_constant();
        self.let_(
            hint,
            self::expr::select(&fallback, &unit, &ok).with_unit(fallback_unit),
        )
    }

    pub(crate) fn into_statements(mut self) -> (Vec<Stmt>, Vec<String>) {
        for o in &self.outputs {
            if !o.written {
                self.misuse
                    .push(format!("did not write output `{}`", o.name));
            }
        }
        (self.blocks.pop().unwrap_or_default(), self.misuse)
    }

    pub(crate) fn effect(&mut self, prefix: &str, value: Expr) {
        self.checked(&value);
        self.push(Stmt::Effect {
            prefix: prefix.into(),
            value,
        });
    }
}
