//! A GLSL ES 3.00 writer over naga's IR in which the host chooses the interface: the names of
//! uniform blocks and their instances, of combined samplers, vertex attributes, varyings and
//! fragment outputs, the entry function's name (or no entry point), whether `#version` and
//! precision come first, and which declarations the engine's own prelude makes.
//!
//! naga 30's GLSL writer names every interface item itself (`_group_<G>_binding_<B>_<stage>`,
//! `<Struct>_block_<id><Stage>`, `_vs2fs_location<N>`, always `main`, always `#version`) and has
//! no option for names, so hosts whose contract is the names (WebGL binds blocks, samplers and
//! varyings by name; three.js declares its own prelude) write their GLSL here instead. Inside
//! functions the text is spelt as naga's writer spells it (naga's [`naga::proc::Namer`] for
//! names, naga's baking rule for temporaries `_e<N>`, the same built-ins), for the subset of the
//! IR shadeloom materials produce; anything else is an [`Error::Unsupported`] naming the IR.
//!
//! Also GLSL 4.50 core ([`Version::Core450`]) for the function host, where the two differ only
//! in the `#version` line, precision and derivative control.

use std::collections::BTreeMap;
use std::ops::Range;

mod expression;
mod names;
mod types;
mod writer;

#[cfg(test)]
mod tests;

/// What a translation cannot express, or an interface the host left incomplete.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum Error {
    /// IR the writer does not translate.
    #[error("function `{function}`: {what} has no GLSL ES translation here")]
    Unsupported {
        /// The naga function or entry point (its WGSL name); empty at module scope.
        function: String,
        /// The IR construct (the expression or statement kind and what is special about it).
        what: String,
        /// Where it is in the WGSL the module was parsed from, when naga kept a span.
        span: Option<Range<usize>>,
    },
    /// The host's interface lacks a name the module needs, or gives an unusable one.
    #[error("the GLSL interface {0}")]
    Interface(String),
}

/// The GLSL dialect.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub enum Version {
    /// `#version 300 es` (WebGL 2), `highp` precision.
    #[default]
    Es300,
    /// `#version 450 core`.
    Core450,
}

/// How a bound uniform buffer is declared.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Uniform {
    /// `layout(std140) uniform <block> { <Struct> <instance>; };`
    Block { block: String, instance: String },
    /// `uniform <Struct> <name>;` (a struct uniform set member by member, as three.js does).
    Plain(String),
    /// Declared by the host's prelude under `name`; the writer only reads it.
    Host(String),
}

impl Uniform {
    /// The name the code reads the value by.
    pub fn name(&self) -> &str {
        match self {
            Uniform::Block { instance, .. } => instance,
            Uniform::Plain(name) | Uniform::Host(name) => name,
        }
    }
}

/// One stage input or output at a location.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Io {
    pub name: String,
    /// The host's prelude declares it; the writer only reads or writes it.
    pub by_host: bool,
}

impl Io {
    pub fn new(name: impl Into<String>) -> Self {
        Io {
            name: name.into(),
            by_host: false,
        }
    }
}

/// The entry point to write, and its interface.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Entry {
    pub stage: naga::ShaderStage,
    /// The naga entry point's name.
    pub entry_point: String,
    /// The GLSL function it becomes (`main`, or a name the host's own `main` calls).
    pub function: String,
    /// Inputs by location: vertex attributes, or the fragment stage's varyings.
    pub inputs: BTreeMap<u32, Io>,
    /// Outputs by location: the vertex stage's varyings, or fragment outputs.
    pub outputs: BTreeMap<u32, Io>,
}

/// The host's interface.
#[derive(Debug, Clone, Default)]
pub struct Options {
    pub version: Version,
    /// `#version` and (for ES) the precision statements first; off where the engine
    /// prepends its own.
    pub header: bool,
    /// The entry point; `None` writes the module's functions only.
    pub entry: Option<Entry>,
    /// Uniform buffers by (group, binding).
    pub uniforms: BTreeMap<(u32, u32), Uniform>,
    /// The combined sampler each texture binding becomes (its sampler's state is the
    /// combined sampler's).
    pub textures: BTreeMap<(u32, u32), String>,
    /// Names the writer must never hand out (the engine's prelude, the host's own code).
    pub reserved: Vec<String>,
}

/// The GLSL, in the three parts a host composes around its own declarations.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Written {
    /// `#version`, precision (when asked for), struct types and named constants.
    pub declarations: String,
    /// Uniforms, samplers, stage inputs and outputs, private globals.
    pub interface: String,
    /// The functions and the entry point.
    pub functions: String,
    /// The GLSL name of each struct type written, by the type's WGSL name.
    pub types: BTreeMap<String, String>,
    /// The (group, binding) of every bound global the code reads.
    pub reads: std::collections::BTreeSet<(u32, u32)>,
}

impl Written {
    /// The whole shader.
    pub fn text(&self) -> String {
        format!("{}{}{}", self.declarations, self.interface, self.functions)
    }
}

/// `module` as GLSL with the host's interface.
pub fn write(
    module: &naga::Module,
    info: &naga::valid::ModuleInfo,
    options: &Options,
) -> Result<Written, Error> {
    writer::Writer::new(module, info, options)?.write()
}
