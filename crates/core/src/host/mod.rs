//! Host interfaces: what feeds a material's body. The body (core's emitted graph code) is a
//! function of the surface values the live graph reads (world position, normal, tangent, uvs,
//! colour, occlusion, view direction, camera position, lights), its parameters and its
//! textures; a [`Host`] decides how those arrive (entry points and bindings, or function
//! parameters), what every binding is called and which conventions hold (clip space,
//! winding), and writes the files for each target. Hosts are plug-ins registered by name in
//! [`Hosts`], as node kinds are in [`crate::Registry`]:
//!
//! - `standalone` (the default): `vs_main` / `fs_main`, the frame block at group 0, the
//!   material block and texture/sampler pairs at group 1 ([`crate::reflect`]);
//! - `function`: one function per material output, no entry point and no binding
//!   ([`function`]);
//! - `webgl2`: GLSL ES 3.00 whose every name is the reflection's ([`webgl2`]);
//! - `three`: an ES module exporting `createMaterial(THREE, textures)`, a three.js
//!   `ShaderMaterial` on three's built-in matrices, attributes and lights ([`three`]);
//! - `three-tsl`: an ES module whose body is TSL for three.js's `WebGPURenderer` (both
//!   backends): `createNodeMaterial(THREE, TSL, textures)` and slots for three's lit node
//!   materials ([`three_tsl`]);
//! - `bevy`: a WESL fragment shader for Bevy 0.20's `Material` and its `AsBindGroup` Rust
//!   struct ([`bevy`]);
//! - `bevy-lit`: a WESL `MaterialExtension` of Bevy's `StandardMaterial` whose outputs feed
//!   Bevy's `PbrInput`, so Bevy lights it ([`bevy_lit`]).
//!
//! Compile for one with [`crate::compile_for`]; [`crate::back::write`] then writes what the
//! material's host lays out.

pub mod bevy;
pub mod bevy_lit;
pub mod function;
pub mod slot;
pub mod standalone;
pub mod three;
pub mod three_tsl;
pub mod webgl2;

use crate::back::Target;
pub use crate::compiled::Host;
use crate::error::CompileError;
use std::collections::BTreeMap;
use std::sync::Arc;

/// Host interfaces by name.
#[derive(Debug, Clone)]
pub struct Hosts {
    hosts: BTreeMap<&'static str, Arc<dyn Host>>,
}

impl Hosts {
    /// No host.
    pub fn empty() -> Self {
        Hosts {
            hosts: BTreeMap::new(),
        }
    }

    /// The hosts core ships: `standalone`, `function`, `webgl2`, `three`, `three-tsl`, `bevy`,
    /// `bevy-lit`.
    pub fn with_std() -> Self {
        let mut hosts = Hosts::empty();
        hosts.register(Arc::new(standalone::Standalone));
        hosts.register(Arc::new(function::Function));
        hosts.register(Arc::new(webgl2::WebGl2));
        hosts.register(Arc::new(three::Three));
        hosts.register(Arc::new(three_tsl::ThreeTsl));
        hosts.register(Arc::new(bevy::Bevy));
        hosts.register(Arc::new(bevy_lit::BevyLit));

        hosts
    }

    /// Adds (or replaces) a host under its name.
    pub fn register(&mut self, host: Arc<dyn Host>) {
        self.hosts.insert(host.name(), host);
    }

    pub fn get(&self, name: &str) -> Option<Arc<dyn Host>> {
        self.hosts.get(name).cloned()
    }

    /// Every registered host, by name.
    pub fn iter(&self) -> impl Iterator<Item = &Arc<dyn Host>> {
        self.hosts.values()
    }

    pub fn names(&self) -> impl Iterator<Item = &'static str> + '_ {
        self.hosts.keys().copied()
    }
}

impl Default for Hosts {
    fn default() -> Self {
        Hosts::with_std()
    }
}

/// The default host.
pub fn standalone() -> Arc<dyn Host> {
    Arc::new(standalone::Standalone)
}

/// The error for a target a host does not write.
pub(crate) fn unsupported(host: &dyn Host, target: Target) -> CompileError {
    let targets: Vec<&str> = host.targets().iter().map(|t| t.name()).collect();
    CompileError::Backend {
        target: target.name().to_string(),
        message: format!(
            "the {} host writes {}, not {}",
            host.name(),
            targets.join(", "),
            target.name()
        ),
    }
}
