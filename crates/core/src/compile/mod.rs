//! The whole pipeline: link -> emit -> naga parse -> naga validate -> reflection.
//!
//! - `reflection.rs`: the reflection, built once from the emitter's interface record and the
//!   validated module;
//! - `describe.rs`: what the module itself says (binding stages, texture sampling).

mod describe;
mod reflection;

pub use crate::compiled::CompiledMaterial;
use crate::compiled::Host;
use crate::emit::{Emitted, SourceMap, emit};
use crate::error::{CompileError, NagaError, NagaSource};
use crate::graph::Graph;
use crate::link::{Linked, link};
use crate::scene::Scene;
use crate::signature::SceneInfo;
use std::sync::Arc;

/// Links, emits and validates `graph` for `scene`, for the standalone host.
pub fn compile(graph: &Graph, scene: &SceneInfo) -> Result<CompiledMaterial, CompileError> {
    let linked = link(graph, scene)?;
    let emitted = emit(&linked)?;
    validate(&linked, emitted)
}

/// Links `graph` specialized to the whole `scene` (folds, fallbacks and constants come back
/// as [`CompiledMaterial::diagnostics`]), emits it in `host`'s shape and validates it.
pub fn compile_in(
    graph: &Graph,
    scene: &Scene,
    host: Arc<dyn Host>,
) -> Result<CompiledMaterial, CompileError> {
    let linked = crate::link::link_in(graph, scene)?;
    let emitted = crate::emit::emit_for(&linked, &host.interface())?;
    validate_for(&linked, emitted, host)
}

/// Links, emits (in `host`'s shape) and validates `graph` for `scene`.
pub fn compile_for(
    graph: &Graph,
    scene: &SceneInfo,
    host: Arc<dyn Host>,
) -> Result<CompiledMaterial, CompileError> {
    let linked = crate::link::link(graph, scene)?;
    let emitted = crate::emit::emit_for(&linked, &host.interface())?;
    validate_for(&linked, emitted, host)
}

/// [`validate_for`] the standalone host.
pub fn validate(linked: &Linked, emitted: Emitted) -> Result<CompiledMaterial, CompileError> {
    validate_for(linked, emitted, crate::host::standalone())
}

/// Parses and validates emitted WGSL with naga, then builds the reflection once (`reflection.rs`).
pub fn validate_for(
    linked: &Linked,
    emitted: Emitted,
    host: Arc<dyn Host>,
) -> Result<CompiledMaterial, CompileError> {
    let Emitted {
        wgsl,
        source_map,
        interface,
    } = emitted;
    let module = parse(&wgsl, &source_map)?;
    let info = validate_module(&module, &wgsl, &source_map)?;
    let reflection = reflection::build(interface, linked, &module, &info, host.as_ref())?;
    let mut material = CompiledMaterial {
        name: linked.name.clone(),
        wgsl,
        source_map,
        reflection,
        module,
        info,
        host,
        diagnostics: linked.diagnostics.clone(),
    };
    // The one part a host computes from the whole compiled material: each target's names.
    material.reflection.targets = material.host.target_names(&material)?;
    Ok(material)
}

/// naga's WGSL front end, errors attributed to nodes.
pub fn parse(wgsl: &str, map: &SourceMap) -> Result<naga::Module, NagaError> {
    naga::front::wgsl::parse_str(wgsl).map_err(|e| {
        let span = e.labels().find_map(|(span, _)| span.to_range());
        NagaError {
            stage: "WGSL parsing",
            node: span.as_ref().and_then(|r| map.node_at(r.start)).cloned(),
            message: e.emit_to_string(wgsl),
            span,
            source: NagaSource::Parse(e),
        }
    })
}

/// naga's validator with the capabilities every target of shadeloom supports.
pub fn validate_module(
    module: &naga::Module,
    wgsl: &str,
    map: &SourceMap,
) -> Result<naga::valid::ModuleInfo, NagaError> {
    naga::valid::Validator::new(
        naga::valid::ValidationFlags::all(),
        naga::valid::Capabilities::default(),
    )
    .validate(module)
    .map_err(|e| {
        // The first span that falls in a node's code names the node.
        let span = e
            .spans()
            .filter_map(|(span, _)| span.to_range())
            .find(|r| map.node_at(r.start).is_some())
            .or_else(|| e.spans().find_map(|(span, _)| span.to_range()));
        NagaError {
            stage: "WGSL validation",
            node: span.as_ref().and_then(|r| map.node_at(r.start)).cloned(),
            message: e.emit_to_string(wgsl),
            span,
            source: NagaSource::Validation(e),
        }
    })
}
