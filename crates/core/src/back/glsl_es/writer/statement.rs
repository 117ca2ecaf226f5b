//! Functions: each function's signature, its locals and its body through the shared walk
//! ([`crate::back::walk`]), and the statements whose form is GLSL's own (loops, returns).

use super::super::{Error, Version};
use super::{INDENT, Writer};
use crate::back::walk::{Scope, Spelling};
use naga::back::FunctionType;
use naga::proc::NameKey;
use naga::valid::FunctionInfo;
use naga::{Block, Expression, Function, Handle, TypeInner};
use std::fmt::Write as _;

impl<'a> Writer<'a> {
    pub(super) fn function(
        &mut self,
        kind: FunctionType,
        f: &'a Function,
        info: &'a FunctionInfo,
    ) -> Result<String, Error> {
        let mut cx = self.scope(kind, f, info);
        let mut out = String::new();
        let (result, name) = match kind {
            FunctionType::EntryPoint(_) => {
                let entry = self.options.entry.as_ref().map(|e| e.function.clone());
                ("void".to_string(), entry.unwrap_or_else(|| "main".into()))
            }
            FunctionType::Function(h) => {
                let result = match &f.result {
                    Some(r) if matches!(self.module.types[r.ty].inner, TypeInner::Array { .. }) => {
                        let what = "a function returning an array".into();
                        return Err(self.unsupported(&cx.name, what, None));
                    }
                    Some(r) => self.type_name(r.ty)?,
                    None => "void".into(),
                };
                (result, self.names[&NameKey::Function(h)].clone())
            }
        };
        let mut params = Vec::new();
        if let FunctionType::Function(h) = kind {
            for (i, arg) in f.arguments.iter().enumerate() {
                let arg_name = &self.names[&NameKey::FunctionArgument(h, i as u32)];
                match self.module.types[arg.ty].inner {
                    // GLSL has no separate samplers: the image parameter is the combined one.
                    TypeInner::Sampler { .. } => continue,
                    TypeInner::Image { .. } => {
                        let es = self.options.version == Version::Es300;
                        params.push(format!("{} {arg_name}", self.image_type(arg.ty, es)?));
                    }
                    TypeInner::Pointer { base, .. } => {
                        params.push(format!("inout {}", self.declaration(base, arg_name)?));
                    }
                    _ => params.push(self.declaration(arg.ty, arg_name)?),
                }
            }
        }
        let _ = writeln!(out, "{result} {name}({}) {{", params.join(", "));
        if let FunctionType::EntryPoint(i) = kind {
            for (a, arg) in f.arguments.iter().enumerate() {
                let arg_name = &self.names[&NameKey::EntryPointArgument(i, a as u32)];
                let decl = self.declaration(arg.ty, arg_name)?;
                let value = self.input(arg.binding.as_ref(), arg.ty)?;
                let _ = writeln!(out, "{INDENT}{decl} = {value};");
            }
        }
        for (h, local) in f.local_variables.iter() {
            let decl = self.declaration(local.ty, &cx.locals[&h])?;
            let init = match local.init {
                Some(e) => self.expression(&mut cx, e)?,
                None => self.zero_value(local.ty)?,
            };
            let _ = writeln!(out, "{INDENT}{decl} = {init};");
        }
        for (s, span) in f.body.span_iter() {
            self.statement(&mut cx, s, *span, &mut out)?;
        }
        out.push_str("}\n");
        Ok(out)
    }

    /// A loop as naga writes it: the continuing block runs at the top of every iteration but
    /// the first.
    pub(in crate::back::glsl_es) fn loop_statement(
        &mut self,
        cx: &mut Scope<'a>,
        body: &'a Block,
        continuing: &'a Block,
        break_if: Option<Handle<Expression>>,
        out: &mut String,
    ) -> Result<(), Error> {
        let pad = INDENT.repeat(cx.level);
        if !continuing.is_empty() || break_if.is_some() {
            let gate = self.namer.call("loop_init");
            let _ = writeln!(out, "{pad}bool {gate} = true;");
            let _ = writeln!(out, "{pad}while(true) {{");
            let _ = writeln!(out, "{pad}{INDENT}if (!{gate}) {{");
            cx.level += 1;
            self.block(cx, continuing, out)?;
            cx.level -= 1;
            if let Some(b) = break_if {
                let c = self.expression(cx, b)?;
                let _ = writeln!(out, "{pad}{INDENT}{INDENT}if ({c}) {{");
                let _ = writeln!(out, "{pad}{INDENT}{INDENT}{INDENT}break;");
                let _ = writeln!(out, "{pad}{INDENT}{INDENT}}}");
            }
            let _ = writeln!(out, "{pad}{INDENT}}}");
            let _ = writeln!(out, "{pad}{INDENT}{gate} = false;");
        } else {
            let _ = writeln!(out, "{pad}while(true) {{");
        }
        self.block(cx, body, out)?;
        let _ = writeln!(out, "{pad}}}");
        Ok(())
    }

    /// `return`; in the entry point, the result written to the stage's outputs first.
    pub(in crate::back::glsl_es) fn return_statement(
        &mut self,
        cx: &mut Scope<'a>,
        value: Option<Handle<Expression>>,
        out: &mut String,
    ) -> Result<(), Error> {
        let pad = INDENT.repeat(cx.level);
        match cx.ctx.ty {
            FunctionType::Function(_) => match value {
                Some(v) => {
                    let v = self.expression(cx, v)?;
                    let _ = writeln!(out, "{pad}return {v};");
                }
                None => {
                    let _ = writeln!(out, "{pad}return;");
                }
            },
            FunctionType::EntryPoint(i) => {
                let ep = &self.module.entry_points[i as usize];
                if let (Some(result), Some(v)) = (&ep.function.result, value) {
                    self.entry_return(cx, result, v, &pad, out)?;
                }
                let _ = writeln!(out, "{pad}return;");
            }
        }
        Ok(())
    }

    /// An entry point's result, written to the stage's outputs (naga's `_tmp_return` for a
    /// composed struct, so the value is computed once).
    pub(super) fn entry_return(
        &mut self,
        cx: &mut Scope<'a>,
        result: &naga::FunctionResult,
        value: Handle<Expression>,
        pad: &str,
        out: &mut String,
    ) -> Result<(), Error> {
        match self.module.types[result.ty].inner {
            TypeInner::Struct { ref members, .. } => {
                let v = self.expression(cx, value)?;
                let base = if matches!(cx.function.expressions[value], Expression::Compose { .. }) {
                    let name = "_tmp_return";
                    let _ = writeln!(
                        out,
                        "{pad}{} {name} = {v};",
                        self.names[&NameKey::Type(result.ty)]
                    );
                    name.to_string()
                } else {
                    v
                };
                for (i, m) in members.iter().enumerate() {
                    let target = self.output(m.binding.as_ref())?;
                    let member = &self.names[&NameKey::StructMember(result.ty, i as u32)];
                    let _ = writeln!(out, "{pad}{target} = {base}.{member};");
                }
            }
            _ => {
                let target = self.output(result.binding.as_ref())?;
                let v = self.expression(cx, value)?;
                let _ = writeln!(out, "{pad}{target} = {v};");
            }
        }
        Ok(())
    }
}
