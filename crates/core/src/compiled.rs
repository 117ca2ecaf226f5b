//! A compiled material and the host interface it was compiled for: the two refer to each
//! other, so they live together, below everything that writes or completes them.

use crate::emit::{HostInterface, Shape, SourceMap};
use crate::error::CompileError;
use crate::reflect::{Conventions, Reflection, TargetNames};
use crate::target::{ShaderFile, Target};
use std::sync::Arc;

/// A validated material: WGSL, the naga module (for the other back ends) and its reflection.
#[derive(Debug, Clone)]
pub struct CompiledMaterial {
    pub name: String,
    pub wgsl: String,
    pub source_map: SourceMap,
    pub reflection: Reflection,
    pub module: naga::Module,
    pub info: naga::valid::ModuleInfo,
    /// The host interface it was compiled for ([`crate::host`]); it writes the targets.
    pub host: Arc<dyn Host>,
    /// What specialization to the scene did, node by node (folds, fallbacks, constants,
    /// variant choices); empty for a scene that declares nothing.
    pub diagnostics: Vec<crate::scene::Diagnostic>,
}

/// A host interface.
pub trait Host: Send + Sync + std::fmt::Debug {
    /// The name `--host` takes.
    fn name(&self) -> &'static str;
    /// One line for `--help` and the docs.
    fn summary(&self) -> &'static str;
    /// How core wraps the body.
    fn shape(&self) -> Shape;
    /// What core emits for this host: its shape, header and the surface values it feeds
    /// (by default: the shape, core's header, every value).
    fn interface(&self) -> HostInterface {
        HostInterface::new(self.shape())
    }
    /// Which engine input each material output feeds (`("normal", "PbrInput.N")`), for hosts
    /// whose outputs are slots of the engine's own lit material; the reflection's `slots`.
    fn output_slots(&self) -> Vec<(&'static str, &'static str)> {
        Vec::new()
    }
    /// The targets it writes, the first being the default.
    fn targets(&self) -> &'static [Target];
    /// The files of `material` (compiled for this host) for `target`.
    fn write(
        &self,
        material: &CompiledMaterial,
        target: Target,
    ) -> Result<Vec<ShaderFile>, CompileError>;
    /// For each target it writes, the name or slot of every binding (the reflection's
    /// `targets`).
    fn target_names(&self, material: &CompiledMaterial) -> Result<Vec<TargetNames>, CompileError>;
    /// Clip space, depth and winding of each target's output.
    fn conventions(&self) -> Vec<Conventions>;
}
