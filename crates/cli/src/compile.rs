//! `shadeloom compile`: a RON material to shader source for one target, plus its reflection.

use crate::diagnostic;
use clap::Args;
use shadeloom_core::back::{self, ShaderFile, Target};
use shadeloom_core::{Attribute, CompiledMaterial, SceneInfo};
use std::path::{Path, PathBuf};

#[derive(Debug, Args)]
pub struct CompileArgs {
    /// The RON material file.
    pub material: PathBuf,
    /// wgsl, glsl-es300, glsl450, hlsl (SM 5.1), hlsl-sm6, msl or spirv.
    #[arg(long, default_value = "wgsl", value_parser = parse_target)]
    pub target: Target,
    /// Output file. Targets with one file per stage write `<stem>.vert` and `<stem>.frag`.
    #[arg(short, long)]
    pub output: PathBuf,
    /// Also write the binding reflection as JSON.
    #[arg(long)]
    pub reflect: Option<PathBuf>,
    /// Mesh attributes the scene provides (comma separated: normal,tangent,uv0,uv1,color,occlusion);
    /// nodes specialize to them (e.g. no tangent -> cotangent frame). Default: all.
    #[arg(long, value_delimiter = ',')]
    pub attributes: Option<Vec<String>>,
}

pub fn parse_target(s: &str) -> Result<Target, String> {
    Target::from_name(s).ok_or_else(|| {
        let names: Vec<&str> = Target::ALL.iter().map(|t| t.name()).collect();
        format!("unknown target `{s}`; targets: {}", names.join(", "))
    })
}

pub fn parse_attributes(names: &[String]) -> Result<SceneInfo, String> {
    let mut attributes = Vec::new();
    for n in names {
        let a = Attribute::ALL
            .into_iter()
            .find(|a| a.ident() == n.trim())
            .ok_or_else(|| format!("unknown attribute `{n}`"))?;
        attributes.push(a);
    }
    Ok(SceneInfo { attributes })
}

/// A material file that failed to read, load or compile: the file, where in it (when the error
/// names a place) and the message.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{}", self.headline())]
pub struct MaterialFailure {
    pub file: String,
    /// 1-based line and column.
    pub location: Option<(usize, usize)>,
    pub message: String,
    /// The file's text, for the source snippet.
    text: String,
}

impl MaterialFailure {
    /// One line: `file:line:col: message` (or `file: message` when unlocated).
    pub fn headline(&self) -> String {
        match self.location {
            Some((line, column)) => format!("{}:{line}:{column}: {}", self.file, self.message),
            None => format!("{}: {}", self.file, self.message),
        }
    }

    /// The headline with the offending line of the file quoted (codespan).
    pub fn diagnostic(&self) -> String {
        match self.location {
            Some((line, column)) => {
                diagnostic::render(&self.file, &self.text, line, column, &self.message)
            }
            None => self.headline(),
        }
    }
}

/// Reads, loads and compiles a material file.
pub fn try_load_and_compile(
    path: &Path,
    scene: &SceneInfo,
) -> Result<CompiledMaterial, MaterialFailure> {
    let registry = shadeloom_techniques::registry();
    let file = path.display().to_string();
    let failure = |text: &str, location, message| MaterialFailure {
        file: file.clone(),
        location,
        message,
        text: text.to_string(),
    };
    let text = std::fs::read_to_string(path).map_err(|e| failure("", None, e.to_string()))?;
    let graph = shadeloom_core::material::load_str(&text, &file, &registry).map_err(|e| {
        failure(
            &text,
            Some((e.location.line, e.location.column)),
            e.kind.to_string(),
        )
    })?;
    shadeloom_core::compile(&graph, scene).map_err(|e| {
        let location = e
            .node()
            .and_then(|n| n.location.as_ref())
            .map(|l| (l.line, l.column));
        failure(&text, location, e.to_string())
    })
}

/// Loads and compiles a material file, printing diagnostics with source snippets on failure.
pub fn load_and_compile(path: &Path, scene: &SceneInfo) -> Result<CompiledMaterial, String> {
    try_load_and_compile(path, scene).map_err(|e| e.diagnostic())
}

/// Output paths for a target's files.
pub fn output_paths(output: &Path, files: &[ShaderFile]) -> Vec<PathBuf> {
    if files.len() == 1 {
        return vec![output.to_path_buf()];
    }
    files
        .iter()
        .map(|f| output.with_extension(f.extension))
        .collect()
}

pub fn run(args: CompileArgs) -> Result<(), Box<dyn std::error::Error>> {
    let scene = match &args.attributes {
        Some(names) => parse_attributes(names)?,
        None => SceneInfo::default(),
    };
    let material = load_and_compile(&args.material, &scene)?;
    let files = back::write(&material, args.target)?;
    for (file, path) in files.iter().zip(output_paths(&args.output, &files)) {
        if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
            std::fs::create_dir_all(dir)?;
        }
        std::fs::write(&path, file.contents.as_bytes())?;
        println!("wrote {}", path.display());
    }
    if let Some(reflect) = &args.reflect {
        std::fs::write(reflect, material.reflection.to_json())?;
        println!("wrote {}", reflect.display());
    }
    Ok(())
}
