//! Each technique's reference, as a material: the graph with every node that approximates
//! something replaced by the way of computing it this library treats as exact, for the error
//! heatmap ([`shadeloom_core::heatmap::error_graph`], `render --heatmap error`).
//!
//! - `parallax-offset`, any variant: relief mapping with the most steps the node allows (256
//!   linear layers, 16 bisections: a step of 1/256 of the depth, then 2^-16 of that), the
//!   exact intersection of the view ray with the height field as far as the 8-bit height map
//!   tells it. The sweep measures every variant against the CPU ray cast; this march is
//!   within its error 0 on the sweep's tests (`relief 32+8` already is).
//! - `sh-eval` of irradiance in the `y-up` frame (coefficients baked from an environment):
//!   the environment's `@irradiance` cube, the brute-force cosine convolution the renderer
//!   bakes on the CPU from the environment in use, times the node's `scale`. SH coefficients
//!   in the `direct` frame come from a published table, not from the environment: no
//!   reference (noted).
//!
//! Every other node is its own reference.

use crate::env_lookup::EnvLookup;
use crate::parallax_offset::{ParallaxOffset, Variant};
use crate::sh_eval::{ShAxes, ShEval, ShQuantity};
use shadeloom_core::Graph;
use shadeloom_core::declare::DeclaredNode;
use shadeloom_core::signature::{ColorSpace, TextureDimension};
use shadeloom_core::std_nodes::Texture;
use std::sync::Arc;

/// The reference material and what it replaced, one line per node.
#[derive(Debug, Clone)]
pub struct Reference {
    pub graph: Graph,
    pub replaced: Vec<String>,
    /// Nodes that approximate something but have no reference here, and why.
    pub without: Vec<String>,
}

/// The most accurate march `parallax-offset` has, reading the node's height channel.
fn exact_parallax(node: &ParallaxOffset) -> Option<ParallaxOffset> {
    let exact = ParallaxOffset::relief(256, 16).ok()?.channel(node.channel);
    (exact != *node).then_some(exact)
}

/// `graph`'s reference (module docs).
pub fn reference_graph(graph: &Graph) -> Reference {
    let mut out = graph.clone();
    let mut replaced = Vec::new();
    let mut without = Vec::new();
    let ids: Vec<String> = graph.nodes().map(|(_, n)| n.id.clone()).collect();
    for id in ids {
        let Some(r) = out.find(&id) else { continue };
        let node = out.node(r).node.clone();
        let parallax = (node.kind() == crate::parallax_offset::KIND)
            .then(|| ParallaxOffset::from_options(&node.options()).ok())
            .flatten();
        let sh = (node.kind() == crate::sh_eval::KIND)
            .then(|| ShEval::from_options(&node.options()).ok())
            .flatten();
        if let Some(p) = &parallax {
            if let Some(exact) = exact_parallax(p) {
                replaced.push(format!(
                    "{id}: parallax-offset `{}` -> relief 256+16 (the height-field intersection)",
                    p.variant_name()
                ));
                out.replace_node(r, Arc::new(exact));
            }
        } else if let Some(sh) = &sh {
            if sh.quantity != ShQuantity::Irradiance || sh.axes != ShAxes::YUp {
                without.push(format!(
                    "{id}: sh-eval of {} in the `{}` frame has no reference (only irradiance \
                     baked from the environment, `y-up`, is compared with the environment's \
                     brute-force irradiance)",
                    sh.quantity.name(),
                    sh.axes.name()
                ));
                continue;
            }
            let scale = out
                .node(r)
                .params
                .get("scale")
                .and_then(|v| v.0.first().copied())
                .unwrap_or(1.0);
            let normal = out.node(r).inputs.get("normal").cloned();
            let mut tex_id = format!("{id}_irradiance");
            while out.find(&tex_id).is_some() {
                tex_id.push('_');
            }
            let cube = out.add(
                &tex_id,
                Texture::new("@irradiance", TextureDimension::Cube, ColorSpace::Linear),
            );
            out.replace_node(r, Arc::new(EnvLookup::irradiance_cube()));
            out.clear_wiring(r);
            out.connect(cube, r, "map");
            if let Some(n) = normal {
                out.connect(n, r, "normal");
            }
            out.set_param(r, "scale", [scale, scale, scale]);
            replaced.push(format!(
                "{id}: sh-eval order {} -> @irradiance (brute-force irradiance of the environment)",
                sh.order
            ));
        }
    }
    Reference {
        graph: out,
        replaced,
        without,
    }
}

impl ParallaxOffset {
    /// The variant's name as the options spell it.
    pub fn variant_name(&self) -> &'static str {
        match self.variant {
            Variant::OffsetLimiting => "offset-limiting",
            Variant::Kaneko => "kaneko",
            Variant::Iterative { .. } => "iterative",
            Variant::Steep { .. } => "steep",
            Variant::Occlusion { .. } => "occlusion",
            Variant::Relief { .. } => "relief",
        }
    }
}
