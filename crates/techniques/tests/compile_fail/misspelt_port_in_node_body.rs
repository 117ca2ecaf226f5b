// A misspelt port in a node's own code: the declaration says `color`, the body writes `colour`.
// The typed port view (`Self::OUTPUTS`) has one field per declared port, so rustc rejects it
// where a string would have waited for `compile()`.
use shadeloom_core::fluent::{TypedNode, Vec3};
use shadeloom_core::{Node, NodeBuilder, Signature};

#[derive(Debug, Clone, Copy)]
pub struct Tint;

shadeloom_core::node_ports! {
    pub struct TintNode for Tint as |_tint| {
        inputs {
            base: Vec3;
        }
        outputs {
            color: Vec3;
        }
        params {
            amount: f32 = 0.5;
        }
    }
}

impl Node for Tint {
    fn kind(&self) -> &str {
        "tint"
    }
    fn signature(&self) -> Signature {
        self.declared_signature()
    }
    fn emit(&self, b: &mut NodeBuilder<'_>) {
        let base = b.input(Self::INPUTS.base);
        let amount = b.param(Self::PARAMS.amount);
        b.output(Self::OUTPUTS.colour, base * amount);
    }
}

fn main() {}
