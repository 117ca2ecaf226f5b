//! shadeloom: a shader-graph library with pluggable lighting techniques.
//!
//! This facade re-exports the four crates: [`core`] (graph IR, linker, WGSL emission, naga
//! validation, RON materials, cross-compilation), [`assets`] (images, environment maps and
//! meshes read and written without a GPU), [`techniques`] (the lighting nodes and
//! precomputation) and [`wgpu`] (headless rendering through wgpu). See ARCHITECTURE.md.

pub use shadeloom_assets as assets;
pub use shadeloom_core as core;
pub use shadeloom_techniques as techniques;
pub use shadeloom_wgpu as wgpu;

/// Core's generic nodes and every technique, as RON files see them.
pub fn registry() -> shadeloom_core::Registry {
    shadeloom_techniques::registry()
}
