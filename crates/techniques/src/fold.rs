//! What a technique folds to when the scene says part of it cannot contribute: the same kind
//! and outputs, fewer inputs, no parameters and no textures, and a small body of its own.
//! The techniques' [`Node::specialize_in`] implementations build these (each module decides
//! what its fold computes); core prunes whatever fed the dropped inputs.

use shadeloom_core::builder::{InPort, OutPort};
use shadeloom_core::fluent;
use shadeloom_core::{Builtin, Node, NodeBuilder, Options, Signature, Stage};
use std::sync::Arc;

type Body = Arc<dyn Fn(&mut NodeBuilder<'_>) + Send + Sync>;

/// A folded node (module docs).
#[derive(Clone)]
pub struct Folded {
    kind: String,
    options: Options,
    signature: Signature,
    stage: Stage,
    body: Body,
}

impl std::fmt::Debug for Folded {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Folded")
            .field("kind", &self.kind)
            .field("options", &self.options)
            .field("signature", &self.signature)
            .finish_non_exhaustive()
    }
}

impl Folded {
    /// `node` keeping only the inputs `keep` and the builtins `builtins`, every output, no
    /// parameter and no resource; `body` writes every output.
    pub fn of(
        node: &dyn Node,
        keep: &[&str],
        builtins: &[Builtin],
        body: impl Fn(&mut NodeBuilder<'_>) + Send + Sync + 'static,
    ) -> Self {
        let mut signature = node.signature();
        signature.inputs.retain(|i| keep.contains(&i.name));
        signature.params.clear();
        signature.resources.clear();
        signature.builtins.retain(|b| builtins.contains(b));
        Folded {
            kind: node.kind().to_string(),
            options: node.options(),
            signature,
            stage: node.stage(),
            body: Arc::new(body),
        }
    }
}

impl Node for Folded {
    fn kind(&self) -> &str {
        &self.kind
    }
    fn options(&self) -> Options {
        self.options.clone()
    }
    fn signature(&self) -> Signature {
        self.signature.clone()
    }
    fn stage(&self) -> Stage {
        self.stage
    }
    fn emit(&self, b: &mut NodeBuilder<'_>) {
        (self.body)(b)
    }
}

/// `node` (an environment lighting term with a `color` output and a `normal` input, as the
/// node's declaration names them) as black when the scene has no environment.
pub(crate) fn black_without_environment(
    node: &dyn Node,
    (normal, color): (InPort<fluent::Vec3>, OutPort<fluent::Vec3>),
    cx: &shadeloom_core::SpecializeContext<'_>,
) -> Option<shadeloom_core::Specialized> {
    if cx.scene.environment != shadeloom_core::scene::Environment::Absent {
        return None;
    }
    let black = Folded::of(node, &[normal.name()], &[], move |b| {
        b.output(color, shadeloom_core::Expr::vec3(0.0, 0.0, 0.0));
    });
    shadeloom_core::Specialized::fold(
        black,
        "the scene has no environment: its irradiance is black and its coefficients go",
    )
}
