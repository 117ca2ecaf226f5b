//! Functions and statements: each function's signature, its locals, and its body.

use super::super::{Error, Version};
use super::{FunctionCx, INDENT, Kind, Writer};
use naga::proc::NameKey;
use naga::valid::FunctionInfo;
use naga::{Expression, Function, Handle, Statement, TypeInner};
use std::collections::{HashMap, HashSet};
use std::fmt::Write as _;

impl<'a> Writer<'a> {
    pub(super) fn function(
        &mut self,
        kind: Kind,
        f: &'a Function,
        info: &'a FunctionInfo,
    ) -> Result<String, Error> {
        let mut cx = FunctionCx {
            kind,
            function: f,
            info,
            name: f.name.clone().unwrap_or_default(),
            baked: HashMap::new(),
            need_bake: HashSet::new(),
        };
        if let Kind::EntryPoint(i) = kind {
            cx.name = self.module.entry_points[i as usize].name.clone();
        }
        for (h, e) in f.expressions.iter() {
            if info[h].ref_count >= e.bake_ref_count() {
                cx.need_bake.insert(h);
            }
        }
        let mut out = String::new();
        let (result, name) = match kind {
            Kind::EntryPoint(_) => {
                let entry = self.options.entry.as_ref().map(|e| e.function.clone());
                ("void".to_string(), entry.unwrap_or_else(|| "main".into()))
            }
            Kind::Function(h) => {
                let result = match &f.result {
                    Some(r) if matches!(self.module.types[r.ty].inner, TypeInner::Array { .. }) => {
                        return Err(cx.error("a function returning an array", None));
                    }
                    Some(r) => self.type_name(r.ty)?,
                    None => "void".into(),
                };
                (result, self.names[&NameKey::Function(h)].clone())
            }
        };
        let mut params = Vec::new();
        if let Kind::Function(h) = kind {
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
        if let Kind::EntryPoint(i) = kind {
            for (a, arg) in f.arguments.iter().enumerate() {
                let arg_name = &self.names[&NameKey::EntryPointArgument(i, a as u32)];
                let decl = self.declaration(arg.ty, arg_name)?;
                let value = self.input(arg.binding.as_ref(), arg.ty)?;
                let _ = writeln!(out, "{INDENT}{decl} = {value};");
            }
        }
        for (h, local) in f.local_variables.iter() {
            let key = match kind {
                Kind::Function(f) => NameKey::FunctionLocal(f, h),
                Kind::EntryPoint(i) => NameKey::EntryPointLocal(i, h),
            };
            let decl = self.declaration(local.ty, &self.names[&key])?;
            let init = match local.init {
                Some(e) => self.expression(&mut cx, e)?,
                None => self.zero_value(local.ty)?,
            };
            let _ = writeln!(out, "{INDENT}{decl} = {init};");
        }
        for (s, span) in f.body.span_iter() {
            self.statement(&mut cx, s, *span, 1, &mut out)?;
        }
        out.push_str("}\n");
        Ok(out)
    }

    pub(super) fn block(
        &mut self,
        cx: &mut FunctionCx<'a>,
        block: &'a naga::Block,
        level: usize,
        out: &mut String,
    ) -> Result<(), Error> {
        for (s, span) in block.span_iter() {
            self.statement(cx, s, *span, level, out)?;
        }
        Ok(())
    }

    pub(super) fn statement(
        &mut self,
        cx: &mut FunctionCx<'a>,
        s: &'a Statement,
        span: naga::Span,
        level: usize,
        out: &mut String,
    ) -> Result<(), Error> {
        let pad = INDENT.repeat(level);
        match *s {
            Statement::Emit(ref range) => {
                for h in range.clone() {
                    let ty = &cx.info[h].ty;
                    if ty.inner_with(&self.module.types).pointer_space().is_some() {
                        continue;
                    }
                    let name = if let Some(name) = cx.function.named_expressions.get(&h) {
                        self.namer.call(name)
                    } else if cx.need_bake.contains(&h) {
                        format!("_e{}", h.index())
                    } else {
                        continue;
                    };
                    let decl = self.resolved_declaration(ty, &name)?;
                    let value = self.expression(cx, h)?;
                    let _ = writeln!(out, "{pad}{decl} = {value};");
                    cx.baked.insert(h, name);
                }
            }
            Statement::Block(ref b) => {
                let _ = writeln!(out, "{pad}{{");
                self.block(cx, b, level + 1, out)?;
                let _ = writeln!(out, "{pad}}}");
            }
            Statement::If {
                condition,
                ref accept,
                ref reject,
            } => {
                let c = self.expression(cx, condition)?;
                let _ = writeln!(out, "{pad}if ({c}) {{");
                self.block(cx, accept, level + 1, out)?;
                if !reject.is_empty() {
                    let _ = writeln!(out, "{pad}}} else {{");
                    self.block(cx, reject, level + 1, out)?;
                }
                let _ = writeln!(out, "{pad}}}");
            }
            Statement::Loop {
                ref body,
                ref continuing,
                break_if,
            } => {
                // As naga writes it: the continuing block runs at the top of every iteration
                // but the first.
                if !continuing.is_empty() || break_if.is_some() {
                    let gate = self.namer.call("loop_init");
                    let _ = writeln!(out, "{pad}bool {gate} = true;");
                    let _ = writeln!(out, "{pad}while(true) {{");
                    let _ = writeln!(out, "{pad}{INDENT}if (!{gate}) {{");
                    self.block(cx, continuing, level + 2, out)?;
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
                self.block(cx, body, level + 1, out)?;
                let _ = writeln!(out, "{pad}}}");
            }
            Statement::Break => {
                let _ = writeln!(out, "{pad}break;");
            }
            Statement::Continue => {
                let _ = writeln!(out, "{pad}continue;");
            }
            Statement::Kill => {
                let _ = writeln!(out, "{pad}discard;");
            }
            Statement::Store { pointer, value } => {
                let p = self.expression(cx, pointer)?;
                let v = self.expression(cx, value)?;
                let _ = writeln!(out, "{pad}{p} = {v};");
            }
            Statement::Call {
                function,
                ref arguments,
                result,
            } => {
                let mut args = Vec::new();
                for a in arguments {
                    let inner = cx.info[*a].ty.inner_with(&self.module.types);
                    if !matches!(inner, TypeInner::Sampler { .. }) {
                        args.push(self.expression(cx, *a)?);
                    }
                }
                let call = format!(
                    "{}({})",
                    self.names[&NameKey::Function(function)],
                    args.join(", ")
                );
                match result {
                    Some(r) => {
                        let name = format!("_e{}", r.index());
                        let decl = self.resolved_declaration(&cx.info[r].ty, &name)?;
                        let _ = writeln!(out, "{pad}{decl} = {call};");
                        cx.baked.insert(r, name);
                    }
                    None => {
                        let _ = writeln!(out, "{pad}{call};");
                    }
                }
            }
            Statement::Return { value } => match cx.kind {
                Kind::Function(_) => match value {
                    Some(v) => {
                        let v = self.expression(cx, v)?;
                        let _ = writeln!(out, "{pad}return {v};");
                    }
                    None => {
                        let _ = writeln!(out, "{pad}return;");
                    }
                },
                Kind::EntryPoint(i) => {
                    let ep = &self.module.entry_points[i as usize];
                    if let (Some(result), Some(v)) = (&ep.function.result, value) {
                        self.entry_return(cx, result, v, &pad, out)?;
                    }
                    let _ = writeln!(out, "{pad}return;");
                }
            },
            ref other => {
                let debug = format!("{other:?}");
                let kind = debug
                    .split(|c: char| !c.is_ascii_alphanumeric())
                    .next()
                    .unwrap_or_default();
                return Err(cx.error(format!("the statement {kind}"), Some(span)));
            }
        }
        Ok(())
    }

    /// An entry point's result, written to the stage's outputs (naga's `_tmp_return` for a
    /// composed struct, so the value is computed once).
    pub(super) fn entry_return(
        &mut self,
        cx: &mut FunctionCx<'a>,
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
