//! The plug-in interface: what a node kind declares (its [`Signature`]) and how it writes WGSL.
//!
//! A node is a value implementing [`Node`]. Compile-time choices (a variant, an encoding) are
//! fields of that value, set from [`Options`] by the kind's factory in the
//! [`Registry`](crate::Registry); run-time knobs are [`ParamSpec`]s that become fields of the
//! material's uniform block. Core knows no particular node: techniques, and third-party crates,
//! implement this trait the same way.

use crate::emit::builder::NodeBuilder;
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
}
