//! The module: names, types and the interface the host chose. Functions are in [`statement`],
//! GLSL's spelling of statements and expressions for the shared walk in [`super::expression`].

use super::names::{KEYWORDS, is_free_identifier};
use super::{Entry, Error, Io, Options, Uniform, Version, Written};
use crate::back::reach::reachable_functions;
use naga::back::FunctionType;
use naga::proc::{CaseInsensitiveKeywordSet, KeywordSet, NameKey, Namer};
use naga::valid::ModuleInfo;
use naga::{
    AddressSpace, Binding, BuiltIn, EntryPoint, FastHashMap, Function, GlobalVariable, Handle,
    Module, ShaderStage, Type, TypeInner,
};
use std::collections::{BTreeMap, HashMap, HashSet};
use std::fmt::Write as _;

mod statement;

pub(super) struct Writer<'a> {
    pub(super) module: &'a Module,
    info: &'a ModuleInfo,
    pub(super) options: &'a Options,
    pub(super) namer: Namer,
    pub(super) names: FastHashMap<NameKey, String>,
    /// The entry point written, with its index.
    entry: Option<(u16, &'a EntryPoint, &'a Entry)>,
    /// What the code calls each global it reads.
    pub(super) global_names: HashMap<Handle<GlobalVariable>, String>,
    /// The sampler each texture global is sampled with (GLSL combines the two).
    pub(super) pairs: BTreeMap<Handle<GlobalVariable>, Handle<GlobalVariable>>,
}

pub(super) fn module_error(what: impl Into<String>) -> Error {
    Error::Unsupported {
        function: String::new(),
        what: what.into(),
        span: None,
    }
}

pub(super) const INDENT: &str = naga::back::INDENT;

impl<'a> Writer<'a> {
    pub(super) fn new(
        module: &'a Module,
        info: &'a ModuleInfo,
        options: &'a Options,
    ) -> Result<Self, Error> {
        let entry = match &options.entry {
            Some(e) => {
                let (index, ep) = module
                    .entry_points
                    .iter()
                    .enumerate()
                    .find(|(_, ep)| ep.name == e.entry_point && ep.stage == e.stage)
                    .ok_or_else(|| {
                        Error::Interface(format!(
                            "names the {:?} entry point `{}`, which the module lacks",
                            e.stage, e.entry_point
                        ))
                    })?;
                Some((index as u16, ep, e))
            }
            None => None,
        };
        let mut writer = Writer {
            module,
            info,
            options,
            namer: Namer::default(),
            names: FastHashMap::default(),
            entry,
            global_names: HashMap::new(),
            pairs: BTreeMap::new(),
        };
        writer.name_items()?;
        Ok(writer)
    }

    /// Every name the host chose, each checked; then the module's items named by naga's
    /// [`Namer`] in naga's own order, after the host's names and the reserved ones, so that
    /// none of those is ever handed out again.
    fn name_items(&mut self) -> Result<(), Error> {
        let o = self.options;
        let mut chosen: Vec<&str> = Vec::new();
        chosen.extend(o.uniforms.values().flat_map(|u| match u {
            Uniform::Block { block, instance } => vec![block.as_str(), instance.as_str()],
            other => vec![other.name()],
        }));
        chosen.extend(o.textures.values().map(String::as_str));
        if let Some(e) = &o.entry {
            chosen.push(&e.function);
            chosen.extend(
                e.inputs
                    .values()
                    .chain(e.outputs.values())
                    .map(|i| i.name.as_str()),
            );
        }
        let mut seen = HashSet::new();
        for name in &chosen {
            if !is_free_identifier(name) && *name != "main" {
                return Err(Error::Interface(format!(
                    "name `{name}` is not a free GLSL identifier"
                )));
            }
            if !seen.insert(*name) {
                return Err(Error::Interface(format!("name `{name}` is given twice")));
            }
        }
        // An empty module only sets the keywords and the reserved prefix.
        self.namer.reset(
            &Module::default(),
            &KEYWORDS,
            KeywordSet::empty(),
            CaseInsensitiveKeywordSet::empty(),
            &["gl_"],
            &mut self.names,
        );
        for name in chosen
            .iter()
            .copied()
            .chain(o.reserved.iter().map(String::as_str))
        {
            self.namer.call(name);
        }
        let module = self.module;
        for (h, ty) in module.types.iter() {
            let name = self.namer.call_or(&ty.name, "type");
            self.names.insert(NameKey::Type(h), name);
            if let TypeInner::Struct { ref members, .. } = ty.inner {
                // Members have their own namespace.
                let mut members_namer = Namer::default();
                members_namer.reset(
                    &Module::default(),
                    &KEYWORDS,
                    KeywordSet::empty(),
                    CaseInsensitiveKeywordSet::empty(),
                    &["gl_"],
                    &mut FastHashMap::default(),
                );
                for (i, m) in members.iter().enumerate() {
                    let name = members_namer.call_or(&m.name, "member");
                    self.names.insert(NameKey::StructMember(h, i as u32), name);
                }
            }
        }
        for (i, ep) in module.entry_points.iter().enumerate() {
            let i = i as u16;
            let name = self.namer.call(&ep.name);
            self.names.insert(NameKey::EntryPoint(i), name);
            for (a, arg) in ep.function.arguments.iter().enumerate() {
                let name = self.namer.call_or(&arg.name, "param");
                self.names
                    .insert(NameKey::EntryPointArgument(i, a as u32), name);
            }
            for (h, l) in ep.function.local_variables.iter() {
                let name = self.namer.call_or(&l.name, "local");
                self.names.insert(NameKey::EntryPointLocal(i, h), name);
            }
        }
        for (f, function) in module.functions.iter() {
            let name = self.namer.call_or(&function.name, "function");
            self.names.insert(NameKey::Function(f), name);
            for (a, arg) in function.arguments.iter().enumerate() {
                let name = self.namer.call_or(&arg.name, "param");
                self.names
                    .insert(NameKey::FunctionArgument(f, a as u32), name);
            }
            for (h, l) in function.local_variables.iter() {
                let name = self.namer.call_or(&l.name, "local");
                self.names.insert(NameKey::FunctionLocal(f, h), name);
            }
        }
        for (h, g) in module.global_variables.iter() {
            let name = match (g.space, g.binding) {
                (AddressSpace::Uniform, Some(b)) => o
                    .uniforms
                    .get(&(b.group, b.binding))
                    .map(|u| u.name().to_string()),
                (AddressSpace::Handle, Some(b)) => match module.types[g.ty].inner {
                    TypeInner::Image { .. } => o.textures.get(&(b.group, b.binding)).cloned(),
                    _ => Some(String::new()),
                },
                _ => None,
            };
            let name = match name {
                Some(n) => n,
                None if g.binding.is_none() => self.namer.call_or(&g.name, "global"),
                // A binding the host did not name: an error only where the code reads it.
                None => continue,
            };
            self.global_names.insert(h, name);
        }
        for (h, c) in module.constants.iter() {
            let name = self.namer.call_or(&c.name, "const");
            self.names.insert(NameKey::Constant(h), name);
        }
        Ok(())
    }

    pub(super) fn write(mut self) -> Result<Written, Error> {
        let mut written = Written::default();
        let es = self.options.version == Version::Es300;
        let out = &mut written.declarations;
        if self.options.header {
            match self.options.version {
                Version::Es300 => out.push_str(
                    "#version 300 es\n\nprecision highp float;\nprecision highp int;\n\n",
                ),
                Version::Core450 => out.push_str("#version 450 core\n"),
            }
        }
        for (h, ty) in self.module.types.iter() {
            if let TypeInner::Struct { ref members, .. } = ty.inner {
                let name = self.names[&NameKey::Type(h)].clone();
                let _ = writeln!(out, "struct {name} {{");
                for (i, m) in members.iter().enumerate() {
                    let member = &self.names[&NameKey::StructMember(h, i as u32)];
                    let decl = self.declaration(m.ty, member)?;
                    let _ = writeln!(out, "{INDENT}{decl};");
                }
                out.push_str("};\n");
                if let Some(wgsl) = &ty.name {
                    written.types.insert(wgsl.clone(), name);
                }
            }
        }
        let mut constants = String::new();
        for (h, c) in self.module.constants.iter() {
            if c.name.is_some() {
                let name = self.names[&NameKey::Constant(h)].clone();
                let decl = self.declaration(c.ty, &name)?;
                let value = self.const_expression(c.init)?;
                let _ = writeln!(constants, "const {decl} = {value};");
            }
        }
        if !constants.is_empty() {
            constants.push('\n');
        }
        written.declarations.push_str(&constants);
        written.interface = self.interface(es)?;
        let ep_info = self
            .entry
            .map(|(i, _, _)| self.info.get_entry_point(i as usize));
        for (h, g) in self.module.global_variables.iter() {
            if let (Some(b), false) = (g.binding, ep_info.is_some_and(|info| info[h].is_empty())) {
                written.reads.insert((b.group, b.binding));
            }
        }
        let mut functions = String::new();
        let reachable = self.reachable_functions();
        for (h, f) in self.module.functions.iter() {
            if reachable.as_ref().is_some_and(|r| !r.contains(&h)) {
                continue;
            }
            let text = self.function(FunctionType::Function(h), f, &self.info[h])?;
            functions.push_str(&text);
            functions.push('\n');
        }
        if let Some((i, ep, _)) = self.entry {
            let info = self.info.get_entry_point(i as usize);
            let kind = FunctionType::EntryPoint(i);
            functions.push_str(&self.function(kind, &ep.function, info)?);
            functions.push('\n');
        } else if functions.ends_with("\n\n") {
            functions.pop();
        }
        written.functions = functions;
        Ok(written)
    }

    /// The functions the entry point calls, directly or not (`None`: all, without an entry).
    fn reachable_functions(&self) -> Option<HashSet<Handle<Function>>> {
        let (_, ep, _) = self.entry?;
        Some(reachable_functions(self.module, [&ep.function]))
    }

    /// Uniforms, samplers and private globals the code reads, then the stage's inputs and
    /// outputs.
    fn interface(&self, es: bool) -> Result<String, Error> {
        let mut out = String::new();
        let ep_info = self
            .entry
            .map(|(i, _, _)| self.info.get_entry_point(i as usize));
        for (h, g) in self.module.global_variables.iter() {
            if ep_info.is_some_and(|info| info[h].is_empty()) {
                continue;
            }
            let what = || {
                let b = g
                    .binding
                    .map(|b| format!(" at group {} binding {}", b.group, b.binding));
                format!(
                    "`{}`{}",
                    g.name.as_deref().unwrap_or("unnamed"),
                    b.unwrap_or_default()
                )
            };
            let Some(name) = self.global_names.get(&h) else {
                return Err(Error::Interface(format!(
                    "does not name the binding {}",
                    what()
                )));
            };
            let ty = &self.module.types[g.ty];
            match (g.space, &ty.inner) {
                (AddressSpace::Uniform, _) => {
                    let b = g.binding.map(|b| (b.group, b.binding));
                    let struct_name = &self.names[&NameKey::Type(g.ty)];
                    match b.and_then(|b| self.options.uniforms.get(&b)) {
                        Some(Uniform::Block { block, instance }) => {
                            let _ = writeln!(
                                out,
                                "layout(std140) uniform {block} {{ {struct_name} {instance}; }};\n"
                            );
                        }
                        Some(Uniform::Plain(name)) => {
                            let _ = writeln!(out, "uniform {struct_name} {name};\n");
                        }
                        Some(Uniform::Host(_)) | None => {}
                    }
                }
                (AddressSpace::Handle, TypeInner::Image { .. }) => {
                    let image = self.image_type(g.ty, es)?;
                    let _ = writeln!(out, "uniform {image} {name};\n");
                }
                (AddressSpace::Handle, TypeInner::Sampler { .. }) => {}
                (AddressSpace::Private, _) => {
                    let decl = self.declaration(g.ty, name)?;
                    let init = match g.init {
                        Some(e) => self.const_expression(e)?,
                        None => self.zero_value(g.ty)?,
                    };
                    let _ = writeln!(out, "{decl} = {init};\n");
                }
                (space, _) => {
                    return Err(module_error(format!(
                        "the global {} in the {space:?} address space",
                        what()
                    )));
                }
            }
        }
        if let Some((_, ep, entry)) = self.entry {
            for arg in &ep.function.arguments {
                self.varyings(arg.binding.as_ref(), arg.ty, false, entry, &mut out)?;
            }
            if let Some(r) = &ep.function.result {
                self.varyings(r.binding.as_ref(), r.ty, true, entry, &mut out)?;
            }
        }
        out.push('\n');
        Ok(out)
    }

    /// The host's name for the stage input or output at `location`.
    pub(super) fn io(&self, location: u32, output: bool) -> Result<&'a Io, Error> {
        let Some((_, ep, entry)) = self.entry else {
            return Err(Error::Interface("has no entry point".into()));
        };
        let map = if output {
            &entry.outputs
        } else {
            &entry.inputs
        };
        map.get(&location).ok_or_else(|| {
            Error::Interface(format!(
                "does not name the {:?} {} at location {location}",
                ep.stage,
                if output { "output" } else { "input" }
            ))
        })
    }

    fn varyings(
        &self,
        binding: Option<&Binding>,
        ty: Handle<Type>,
        output: bool,
        entry: &Entry,
        out: &mut String,
    ) -> Result<(), Error> {
        let (location, interpolation, sampling) = match binding {
            None => {
                if let TypeInner::Struct { ref members, .. } = self.module.types[ty].inner {
                    for m in members {
                        self.varyings(m.binding.as_ref(), m.ty, output, entry, out)?;
                    }
                }
                return Ok(());
            }
            Some(Binding::BuiltIn(_)) => return Ok(()),
            Some(&Binding::Location {
                location,
                interpolation,
                sampling,
                ..
            }) => (location, interpolation, sampling),
        };
        let io = self.io(location, output)?;
        if io.by_host {
            return Ok(());
        }
        // Vertex inputs and fragment outputs are matched by location, varyings by name.
        let located = matches!(
            (entry.stage, output),
            (ShaderStage::Vertex, false) | (ShaderStage::Fragment, true)
        );
        let mut qualifiers = String::new();
        if located || self.options.version == Version::Core450 {
            let _ = write!(qualifiers, "layout(location = {location}) ");
        }
        if !located {
            qualifiers.push_str(match interpolation {
                Some(naga::Interpolation::Flat) => "flat ",
                Some(naga::Interpolation::Linear) if self.options.version == Version::Es300 => {
                    return Err(module_error(format!(
                        "the linear (noperspective) varying at location {location} (GLSL ES has none)"
                    )));
                }
                Some(naga::Interpolation::Linear) => "noperspective ",
                Some(naga::Interpolation::Perspective) | None => "smooth ",
                Some(other) => {
                    return Err(module_error(format!("the interpolation {other:?}")));
                }
            });
            match sampling {
                Some(naga::Sampling::Centroid) => qualifiers.push_str("centroid "),
                Some(naga::Sampling::Center) | None => {}
                Some(other) => {
                    return Err(module_error(format!("the varying sampling {other:?}")));
                }
            }
        }
        let direction = if output { "out" } else { "in" };
        let decl = self.declaration(ty, &io.name)?;
        let _ = writeln!(out, "{qualifiers}{direction} {decl};");
        Ok(())
    }

    /// The GLSL an entry point's argument (or one of its members) is read from.
    fn input(&self, binding: Option<&Binding>, ty: Handle<Type>) -> Result<String, Error> {
        match binding {
            Some(Binding::Location { location, .. }) => Ok(self.io(*location, false)?.name.clone()),
            Some(Binding::BuiltIn(b)) => Ok(match (self.entry_stage(), b) {
                (ShaderStage::Fragment, BuiltIn::Position { .. }) => "gl_FragCoord".into(),
                (ShaderStage::Fragment, BuiltIn::FrontFacing) => "gl_FrontFacing".into(),
                (ShaderStage::Vertex, BuiltIn::VertexIndex) => "uint(gl_VertexID)".into(),
                (ShaderStage::Vertex, BuiltIn::InstanceIndex) => "uint(gl_InstanceID)".into(),
                (stage, other) => {
                    return Err(module_error(format!(
                        "the {stage:?} input built-in {other:?}"
                    )));
                }
            }),
            None => {
                let TypeInner::Struct { ref members, .. } = self.module.types[ty].inner else {
                    return Err(module_error("an entry point argument without a binding"));
                };
                let parts = members
                    .iter()
                    .map(|m| self.input(m.binding.as_ref(), m.ty))
                    .collect::<Result<Vec<_>, _>>()?;
                Ok(format!(
                    "{}({})",
                    self.names[&NameKey::Type(ty)],
                    parts.join(", ")
                ))
            }
        }
    }

    /// The GLSL an entry point's result (or one of its members) is written to.
    fn output(&self, binding: Option<&Binding>) -> Result<String, Error> {
        match binding {
            Some(Binding::Location { location, .. }) => Ok(self.io(*location, true)?.name.clone()),
            Some(Binding::BuiltIn(b)) => Ok(match (self.entry_stage(), b) {
                (ShaderStage::Vertex, BuiltIn::Position { .. }) => "gl_Position".into(),
                (ShaderStage::Vertex, BuiltIn::PointSize) => "gl_PointSize".into(),
                (ShaderStage::Fragment, BuiltIn::FragDepth) => "gl_FragDepth".into(),
                (stage, other) => {
                    return Err(module_error(format!(
                        "the {stage:?} output built-in {other:?}"
                    )));
                }
            }),
            None => Err(module_error("an entry point result without a binding")),
        }
    }

    fn entry_stage(&self) -> ShaderStage {
        self.entry
            .map_or(ShaderStage::Fragment, |(_, ep, _)| ep.stage)
    }
}
