//! The linker's side of scene specialization: the context a node is offered (its constant
//! parameters, what feeds its inputs) and the diagnostics about the scene itself (constants
//! that left the uniform block, scene entries the material cannot use).

use super::LiveNode;
use crate::error::NodeAt;
use crate::graph::{Graph, Source};
use crate::scene::{
    Constant, Diagnostic, DiagnosticKind, InputState, Scene, SpecializeContext, TextureState,
};
use crate::signature::Signature;
use crate::types::{ParamType, ParamValue, ValueType};

/// A parameter of this type can become a WGSL literal (arrays and matrices stay uniforms).
pub(super) fn foldable(ty: ParamType) -> bool {
    matches!(
        ty,
        ParamType::Value(ValueType::F32 | ValueType::Vec2 | ValueType::Vec3 | ValueType::Vec4)
    )
}

/// What node `index` (unspecialized signature `base`) is offered.
pub(super) fn context<'a>(
    graph: &Graph,
    scene: &'a Scene,
    index: usize,
    base: &Signature,
) -> SpecializeContext<'a> {
    let gn = &graph.nodes[index];
    let constants = base
        .params
        .iter()
        .filter(|spec| foldable(spec.ty))
        .filter_map(|spec| {
            let value = match scene.constant(&gn.id, spec.name, base.params.len() == 1)? {
                Constant::Value(v) => ParamValue(v.clone()),
                Constant::Material => gn.params.get(spec.name).unwrap_or(&spec.default).clone(),
            };
            (value.0.len() == spec.ty.float_count()).then_some((spec.name, value))
        })
        .collect();
    let inputs = base
        .inputs
        .iter()
        .map(|spec| {
            let state = match gn.inputs.get(spec.name) {
                None => InputState::Unconnected,
                Some(Source::Value(v)) => InputState::Value(v.clone()),
                Some(Source::Builtin(b)) => InputState::Builtin(*b),
                Some(Source::Output { node, .. }) => match graph.nodes.get(node.index()) {
                    Some(source) if spec.ty.is_resource() => {
                        InputState::of_texture(scene.texture(&source.id))
                    }
                    _ => InputState::Node,
                },
            };
            (spec.name, state)
        })
        .collect();
    SpecializeContext::new(scene, constants, inputs)
}

/// Diagnostics about the scene's own entries once the live graph is known.
pub(super) fn notes(
    graph: &Graph,
    scene: &Scene,
    live: &[LiveNode],
    ids: &[NodeAt],
    topo_index: &[usize],
) -> Vec<Diagnostic> {
    let mut out = Vec::new();
    let live_at = |id: &str| {
        graph
            .find(id)
            .and_then(|r| topo_index.get(r.index()).copied())
            .filter(|t| *t != usize::MAX)
    };
    for (k, n) in live.iter().enumerate() {
        for ((spec, value), constant) in n.signature.params.iter().zip(&n.params).zip(&n.constant) {
            if *constant {
                out.push(Diagnostic::new(
                    Some(ids[k].clone()),
                    DiagnosticKind::Constant,
                    format!(
                        "parameter `{}` is the constant {:?}: it left the uniform block",
                        spec.name, value.0
                    ),
                ));
            } else if scene
                .constant(&ids[k].id, spec.name, n.signature.params.len() == 1)
                .is_some()
            {
                out.push(Diagnostic::new(
                    Some(ids[k].clone()),
                    DiagnosticKind::Unused,
                    format!(
                        "parameter `{}` ({}) cannot be a literal: it stays in the uniform block",
                        spec.name,
                        spec.ty.wgsl()
                    ),
                ));
            }
        }
    }
    for name in scene.constants.keys() {
        let id = name.split_once('.').map_or(name.as_str(), |(id, _)| id);
        if graph.find(id).is_none() {
            out.push(Diagnostic::new(
                None,
                DiagnosticKind::Unused,
                format!("constant `{name}`: the material has no node `{id}`"),
            ));
        }
    }
    for (id, state) in &scene.textures {
        if *state == TextureState::Bound {
            continue;
        }
        let what = match state {
            TextureState::Constant(_) => "constant",
            _ => "missing",
        };
        if graph.find(id).is_none() {
            out.push(Diagnostic::new(
                None,
                DiagnosticKind::Unused,
                format!("texture `{id}` is declared {what} but the material has no node `{id}`"),
            ));
        } else if let Some(t) = live_at(id) {
            let readers: Vec<String> = live
                .iter()
                .enumerate()
                .filter(|(_, n)| {
                    n.feeds
                        .iter()
                        .any(|f| matches!(f, super::Feed::Node { node, .. } if *node == t))
                })
                .map(|(k, _)| format!("`{}`", ids[k].id))
                .collect();
            out.push(Diagnostic::new(
                Some(ids[t].clone()),
                DiagnosticKind::Unused,
                format!(
                    "texture declared {what}, but {} read it without folding it: it stays bound",
                    readers.join(", ")
                ),
            ));
        }
    }
    out
}
