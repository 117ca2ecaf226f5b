//! The `standalone` host: shadeloom's own interface, the default. `vs_main` / `fs_main`, the
//! frame block at group 0 binding 0, the material block (binding 0, when a live node has a
//! parameter) and one texture + sampler pair per live texture at group 1; every target
//! through naga's back ends with their default naming ([`crate::back::write_entry_points`]).

use super::Host;
use crate::back::{ShaderFile, Target};
use crate::compiled::CompiledMaterial;
use crate::emit::Shape;
use crate::error::CompileError;
use crate::reflect::{Conventions, TargetNames};

#[derive(Debug, Clone, Copy, Default)]
pub struct Standalone;

impl Host for Standalone {
    fn name(&self) -> &'static str {
        "standalone"
    }
    fn summary(&self) -> &'static str {
        "vs_main/fs_main with the frame block (group 0) and the material's bindings (group 1)"
    }
    fn shape(&self) -> Shape {
        Shape::EntryPoints
    }
    fn targets(&self) -> &'static [Target] {
        &Target::ALL
    }
    fn write(
        &self,
        material: &CompiledMaterial,
        target: Target,
    ) -> Result<Vec<ShaderFile>, CompileError> {
        crate::back::write_entry_points(material, target)
    }
    fn target_names(&self, material: &CompiledMaterial) -> Result<Vec<TargetNames>, CompileError> {
        crate::back::target_names(material)
    }
    fn conventions(&self) -> Vec<Conventions> {
        crate::back::conventions()
    }
}
