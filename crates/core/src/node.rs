//! The plug-in interface: what a node kind declares (its [`Signature`]) and how it writes WGSL.
//!
//! A node is a value implementing [`Node`]. Compile-time choices (a variant, an encoding) are
//! fields of that value, set from [`Options`] by the kind's factory in the
//! [`Registry`](crate::Registry); run-time knobs are [`ParamSpec`]s that become fields of the
//! material's uniform block. Core knows no particular node: techniques, and third-party crates,
//! implement this trait the same way.

use crate::builder::NodeBuilder;
use crate::scene::{DiagnosticKind, SpecializeContext};
use crate::signature::{Options, SceneInfo, Signature, Stage};
use std::fmt;

/// A node kind's implementation.
pub trait Node: fmt::Debug + Send + Sync {
    /// The registry name (`"perturb-normal"`).
    fn kind(&self) -> &str;

    /// The options this instance was made from; saving a material writes them back.
    fn options(&self) -> Options {
        Options::new()
    }

    fn signature(&self) -> Signature;

    /// Where the node evaluates.
    fn stage(&self) -> Stage {
        Stage::Fragment
    }

    /// Writes the node's code: reads inputs, parameters, textures and builtins from the
    /// builder as typed expressions and writes every value output once
    /// ([`NodeBuilder::output`]). Core names, lays out, folds and prunes it; misuse (an unknown
    /// port, a type error, an output not written) is reported with the node's id. Work on
    /// parameters alone belongs in their [`ParamDomain`](crate::signature::ParamDomain) (done once on upload), not here.
    fn emit(&self, b: &mut NodeBuilder<'_>);

    /// A variant of this node suited to `scene` (e.g. without a tangent attribute), or `None`
    /// to keep it. Called before linking.
    fn specialize(&self, _scene: &SceneInfo) -> Option<Box<dyn Node>> {
        None
    }

    /// A variant of this node for the whole scene (lights, environment, textures, constant
    /// parameters; [`SpecializeContext`]) with the reason, which becomes a diagnostic naming
    /// the node. The specialized node may drop inputs and parameters (what feeds them dies
    /// unless something else reads it) but keeps the outputs others read. The default
    /// specializes to the mesh alone ([`Node::specialize`]).
    fn specialize_in(&self, cx: &SpecializeContext<'_>) -> Option<Specialized> {
        self.specialize(cx.mesh()).map(|node| Specialized {
            node,
            kind: DiagnosticKind::Fallback,
            reason: "specialized to the mesh's attributes".into(),
        })
    }
}

/// A node's specialization with the reason given for it.
#[derive(Debug)]
pub struct Specialized {
    pub node: Box<dyn Node>,
    /// [`DiagnosticKind::Fold`] (something was removed) or [`DiagnosticKind::Fallback`] (a
    /// variant that works without something the scene lacks).
    pub kind: DiagnosticKind,
    pub reason: String,
}

impl Specialized {
    pub fn fold(node: impl Node + 'static, reason: impl Into<String>) -> Option<Self> {
        Some(Specialized {
            node: Box::new(node),
            kind: DiagnosticKind::Fold,
            reason: reason.into(),
        })
    }
    pub fn fallback(node: impl Node + 'static, reason: impl Into<String>) -> Option<Self> {
        Some(Specialized {
            node: Box::new(node),
            kind: DiagnosticKind::Fallback,
            reason: reason.into(),
        })
    }
}
