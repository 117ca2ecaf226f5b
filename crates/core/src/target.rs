//! The output languages and the files written for them, shared by [`crate::back`] and the
//! hosts ([`crate::host`]).

use serde::Serialize;

#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize)]
pub enum Target {
    Wgsl,
    /// GLSL ES 3.00: no `layout(binding)`; bind by name through the reflection.
    GlslEs300,
    /// GLSL 4.50 core with explicit bindings ([`flat_binding`]).
    Glsl450,
    HlslSm51,
    HlslSm60,
    /// Metal Shading Language 2.1.
    Msl,
    /// SPIR-V 1.0 for Vulkan.
    SpirV,
}

impl Target {
    pub const ALL: [Target; 7] = [
        Target::Wgsl,
        Target::GlslEs300,
        Target::Glsl450,
        Target::HlslSm51,
        Target::HlslSm60,
        Target::Msl,
        Target::SpirV,
    ];
    /// Every target written as source text: all but SPIR-V (which is last in [`Self::ALL`]).
    pub const SOURCE: &'static [Target] = Self::ALL.split_last().unwrap().1;

    /// The name the CLI uses.
    pub fn name(self) -> &'static str {
        match self {
            Target::Wgsl => "wgsl",
            Target::GlslEs300 => "glsl-es300",
            Target::Glsl450 => "glsl450",
            Target::HlslSm51 => "hlsl",
            Target::HlslSm60 => "hlsl-sm6",
            Target::Msl => "msl",
            Target::SpirV => "spirv",
        }
    }

    pub fn from_name(name: &str) -> Option<Target> {
        Target::ALL.into_iter().find(|t| t.name() == name)
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub enum ShaderStage {
    Vertex,
    Fragment,
}

/// One output file of a target.
#[derive(Debug, Clone, PartialEq)]
pub struct ShaderFile {
    /// `None` when the file holds both entry points.
    pub stage: Option<ShaderStage>,
    /// File name suffix, e.g. `vert.glsl`, `hlsl`, `spv`.
    pub extension: &'static str,
    pub contents: ShaderContents,
}

impl ShaderFile {
    /// One GLSL stage's text, named by the stage (`vert` / `frag`) as glslang expects.
    pub fn glsl_stage(stage: ShaderStage, text: String) -> Self {
        ShaderFile {
            stage: Some(stage),
            extension: match stage {
                ShaderStage::Vertex => "vert",
                ShaderStage::Fragment => "frag",
            },
            contents: ShaderContents::Text(text),
        }
    }
}

#[derive(Debug, Clone, PartialEq)]
pub enum ShaderContents {
    Text(String),
    SpirV(Vec<u32>),
}

impl ShaderContents {
    pub fn as_bytes(&self) -> Vec<u8> {
        match self {
            ShaderContents::Text(s) => s.clone().into_bytes(),
            ShaderContents::SpirV(words) => words.iter().flat_map(|w| w.to_le_bytes()).collect(),
        }
    }
    pub fn text(&self) -> Option<&str> {
        match self {
            ShaderContents::Text(s) => Some(s),
            ShaderContents::SpirV(_) => None,
        }
    }
}
