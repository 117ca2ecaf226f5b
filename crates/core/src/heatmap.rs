//! Per-pixel heatmaps of a material, as materials: the material with its colour replaced by a
//! scalar per pixel, compiled like any material (so every host and target has them).
//!
//! - [`cost_graph`]: a cost counter ([`CostCounter`]: texture lookups, loop trips) read after
//!   the material's colour was computed, through the `cost-count` node. Core's renderer of
//!   statements writes the increments for every node ([`crate::builder::cost`]), so no
//!   technique knows about it.
//! - [`error_graph`]: the largest per-channel difference between the material's colour and a
//!   reference material's, both computed in the same shader by the `color-error` node. The
//!   reference is the same graph with some nodes replaced (a technique's exact reference, the
//!   most accurate measured variant): the nodes that differ and everything downstream of them
//!   are copied in beside the originals (ids suffixed [`REFERENCE_SUFFIX`]); what is upstream
//!   is shared, so both colours see the same inputs.
//!
//! Either is shown as [`Picture::Raw`] (the value itself in every channel, for a float target
//! and exact numbers) or [`Picture::Scalar`] (the probe's colour map over a range).

use crate::builder::{CostCounter, NodeBuilder};
use crate::declare::port_docs_of;
use crate::graph::{COLOR_OUTPUT, Graph, NodeRef, Source};
use crate::node::Node;
use crate::registry::Registry;
use crate::signature::{InputSpec, OptionError, OutputSpec, Signature};
use crate::types::ValueType;
use crate::visualize::{View, Visualize};
use std::collections::{BTreeMap, BTreeSet};
use std::sync::Arc;

/// What the copied reference nodes' ids end with.
pub const REFERENCE_SUFFIX: &str = "@reference";

/// The value types the heatmap nodes take as the material's colour.
const COLOR_TYPES: &[ValueType] = &[
    ValueType::F32,
    ValueType::Vec2,
    ValueType::Vec3,
    ValueType::Vec4,
];

fn check_color_type(ty: ValueType) -> Result<(), OptionError> {
    if COLOR_TYPES.contains(&ty) {
        Ok(())
    } else {
        Err(OptionError::invalid(format!(
            "a colour is f32 or a vector, not {}",
            ty.name()
        )))
    }
}

/// The `cost-count` node: input `after` (the colour whose code it counts, kept live and
/// computed before the count is read), output `count` (f32), option `counter`.
#[derive(Debug, Clone)]
pub struct CostCount {
    pub counter: CostCounter,
    /// The type of `after`.
    pub ty: ValueType,
}

impl CostCount {
    fn check(&self) -> Result<(), OptionError> {
        check_color_type(self.ty)
    }
}

crate::node_kind! {
    CostCount {
        kind: "cost-count";
        description: "A per-pixel cost counter read after its input was computed: what `--heatmap` shows.";
        check: CostCount::check;
        ports: port_docs_of(&CostCount { counter: CostCounter::Samples, ty: ValueType::Vec4 }.signature());
        options {
            counter: CostCounter = CostCounter::Samples;
            ty: ValueType = ValueType::Vec4, key "type", allowed COLOR_TYPES;
        }
    }
}

mod port {
    use crate::builder::{Dynamic, InPort, OutPort};
    pub const AFTER: InPort<Dynamic> = InPort::new("after");
    pub const COUNT: OutPort<f32> = OutPort::new("count");
    pub const VALUE: InPort<Dynamic> = InPort::new("value");
    pub const REFERENCE: InPort<Dynamic> = InPort::new("reference");
    pub const ERROR: OutPort<f32> = OutPort::new("error");
}

impl Node for CostCount {
    crate::declared_node!();
    fn signature(&self) -> Signature {
        Signature {
            inputs: vec![InputSpec::required(port::AFTER.name(), self.ty)],
            outputs: vec![OutputSpec::new(port::COUNT.name(), ValueType::F32)],
            ..Default::default()
        }
    }
    fn emit(&self, b: &mut NodeBuilder<'_>) {
        let after = b.input(port::AFTER);
        // The colour's code comes first (an input is computed before the node reading it),
        // and stays, though only its cost is shown.
        b.keep(after);
        let counted = b.cost_counter(self.counter);
        let count = b.let_("count", counted.to_f32());
        b.output(port::COUNT, count);
    }
}

/// The `color-error` node: inputs `value` and `reference` (same type), output `error`, the
/// largest absolute difference over the colour channels (alpha ignored).
#[derive(Debug, Clone)]
pub struct ColorError {
    pub ty: ValueType,
}

impl ColorError {
    fn check(&self) -> Result<(), OptionError> {
        check_color_type(self.ty)
    }
}

crate::node_kind! {
    ColorError {
        kind: "color-error";
        description: "The largest per-channel difference of two colours: what `--heatmap error` shows.";
        check: ColorError::check;
        ports: port_docs_of(&ColorError { ty: ValueType::Vec4 }.signature());
        options {
            ty: ValueType = ValueType::Vec4, key "type", allowed COLOR_TYPES;
        }
    }
}

impl Node for ColorError {
    crate::declared_node!();
    fn signature(&self) -> Signature {
        Signature {
            inputs: vec![
                InputSpec::required(port::VALUE.name(), self.ty),
                InputSpec::required(port::REFERENCE.name(), self.ty),
            ],
            outputs: vec![OutputSpec::new(port::ERROR.name(), ValueType::F32)],
            ..Default::default()
        }
    }
    fn emit(&self, b: &mut NodeBuilder<'_>) {
        let v = b.input(port::VALUE);
        let r = b.input(port::REFERENCE);
        let d = b.let_("difference", (&v - &r).abs());
        let error = match self.ty {
            ValueType::F32 => d,
            ValueType::Vec2 => d.x().max(&d.y()),
            _ => d.x().max(&d.y()).max(&d.z()),
        };
        b.output(port::ERROR, error);
    }
}

pub fn register(r: &mut Registry) {
    r.register_declared::<CostCount>();
    r.register_declared::<ColorError>();
}

/// How a heatmap's scalar is shown.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Picture {
    /// The value in red, green and blue (alpha 1): for a float target, numbers exact.
    Raw,
    /// The probe's colour map ([`View::Scalar`]) over `[low, high]`.
    Scalar { range: [f32; 2] },
}

/// Why a heatmap cannot be made.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum HeatmapError {
    #[error("material `{material}` has no `color` output to make a heatmap of")]
    NoColor { material: String },
    #[error("material `{material}`: the `color` output is {ty}, which has no heatmap")]
    ColorType { material: String, ty: ValueType },
    #[error("material `{material}`: the reference's colour is {reference}, the material's {value}")]
    ReferenceType {
        material: String,
        value: ValueType,
        reference: ValueType,
    },
    #[error("material `{material}`: the reference's colour comes from `{node}`, which it lacks")]
    UnknownReferenceNode { material: String, node: String },
}

/// The type of what `source` gives in `graph`, when it names something there.
fn source_type(graph: &Graph, source: &Source) -> Option<ValueType> {
    match source {
        Source::Value(v) => Some(v.ty()),
        Source::Builtin(b) => Some(b.ty()),
        Source::Output { node, port } => {
            let signature = graph.nodes.get(node.index())?.node.signature();
            let spec = match port {
                None => signature.outputs.first(),
                Some(p) => signature.outputs.iter().find(|o| o.name == p),
            };
            spec.map(|s| s.ty)
        }
    }
}

/// The colour output's source and type.
fn color_of(graph: &Graph) -> Result<(Source, ValueType), HeatmapError> {
    let source = graph
        .outputs
        .get(COLOR_OUTPUT)
        .cloned()
        .ok_or_else(|| HeatmapError::NoColor {
            material: graph.name.clone(),
        })?;
    // An unknown node or port is left for the linker to report with its position.
    let ty = source_type(graph, &source).unwrap_or(ValueType::Vec4);
    check_color_type(ty).map_err(|_| HeatmapError::ColorType {
        material: graph.name.clone(),
        ty,
    })?;
    Ok((source, ty))
}

/// A fresh id in `graph` starting with `base`.
fn fresh_id(graph: &Graph, base: &str) -> String {
    let mut id = base.to_string();
    while graph.find(&id).is_some() {
        id.push('_');
    }
    id
}

/// `graph` with only `color`, fed `value` as `picture` shows it.
fn shown(mut graph: Graph, value: Source, picture: Picture) -> Graph {
    graph.outputs.clear();
    match picture {
        Picture::Raw => {
            graph.output(COLOR_OUTPUT, value);
        }
        Picture::Scalar { range } => {
            let view = Visualize::new(View::Scalar, ValueType::F32).expect("scalars have a view");
            let id = fresh_id(&graph, "heatmap_view");
            let v = graph.add(&id, view);
            graph.connect(value, v, "value");
            graph.set_param(v, "range", range);
            graph.output(COLOR_OUTPUT, v);
        }
    }
    graph
}

/// `graph` showing, per pixel, `counter`'s count over the code its colour runs.
pub fn cost_graph(
    graph: &Graph,
    counter: CostCounter,
    picture: Picture,
) -> Result<Graph, HeatmapError> {
    let (color, ty) = color_of(graph)?;
    let mut out = graph.clone();
    out.name = format!("{} (heatmap: {})", graph.name, counter.describe());
    let id = fresh_id(&out, "heatmap_cost");
    let count = out.add(&id, CostCount { counter, ty });
    out.connect(color, count, "after");
    Ok(shown(out, count.out("count"), picture))
}

/// The ids of `reference`'s nodes that differ from `graph`'s (another node, other inputs or
/// parameters, or absent from `graph`) or read, transitively, one that does.
fn differing(graph: &Graph, reference: &Graph) -> BTreeSet<String> {
    let id_of = |g: &Graph, s: &Source| match s {
        Source::Output { node, port } => g
            .nodes
            .get(node.index())
            .map(|n| format!("{}.{}", n.id, port.as_deref().unwrap_or(""))),
        other => Some(format!("{other:?}")),
    };
    let inputs_of = |g: &Graph, n: &crate::graph::GraphNode| -> BTreeMap<String, Option<String>> {
        n.inputs
            .iter()
            .map(|(k, s)| (k.clone(), id_of(g, s)))
            .collect()
    };
    let mut set: BTreeSet<String> = reference
        .nodes
        .iter()
        .filter(|r| match graph.find(&r.id).map(|k| graph.node(k)) {
            None => true,
            Some(g) => {
                !Arc::ptr_eq(&g.node, &r.node)
                    || g.params != r.params
                    || inputs_of(graph, g) != inputs_of(reference, r)
            }
        })
        .map(|r| r.id.clone())
        .collect();
    loop {
        let before = set.len();
        for n in &reference.nodes {
            let reads_changed = n.inputs.values().any(|s| match s {
                Source::Output { node, .. } => reference
                    .nodes
                    .get(node.index())
                    .is_some_and(|m| set.contains(&m.id)),
                _ => false,
            });
            if reads_changed {
                set.insert(n.id.clone());
            }
        }
        if set.len() == before {
            return set;
        }
    }
}

/// `graph` showing, per pixel, the largest channel difference between its colour and
/// `reference`'s (module docs: what is copied, what is shared). A reference equal to `graph`
/// copies nothing and shows zero everywhere.
pub fn error_graph(
    graph: &Graph,
    reference: &Graph,
    picture: Picture,
) -> Result<Graph, HeatmapError> {
    let (color, ty) = color_of(graph)?;
    let (reference_color, reference_ty) = color_of(reference)?;
    if ty != reference_ty {
        return Err(HeatmapError::ReferenceType {
            material: graph.name.clone(),
            value: ty,
            reference: reference_ty,
        });
    }
    let copied = differing(graph, reference);
    let mut out = graph.clone();
    out.name = format!("{} (heatmap: error against its reference)", graph.name);
    let mut copies: BTreeMap<String, NodeRef> = BTreeMap::new();
    for n in reference.nodes.iter().filter(|n| copied.contains(&n.id)) {
        let id = fresh_id(&out, &format!("{}{REFERENCE_SUFFIX}", n.id));
        let r = out.add_arc(&id, n.node.clone());
        for (name, value) in &n.params {
            out.set_param(r, name, value.clone());
        }
        if let Some(l) = &n.location {
            out.set_location(r, l.clone());
        }
        copies.insert(n.id.clone(), r);
    }
    // A reference source in the merged graph: a copy, or the original it shares.
    let map = |s: &Source| -> Result<Source, HeatmapError> {
        let Source::Output { node, port } = s else {
            return Ok(s.clone());
        };
        let id = &reference
            .nodes
            .get(node.index())
            .ok_or_else(|| HeatmapError::UnknownReferenceNode {
                material: graph.name.clone(),
                node: format!("#{}", node.index()),
            })?
            .id;
        let target = copies
            .get(id)
            .copied()
            .or_else(|| graph.find(id))
            .ok_or_else(|| HeatmapError::UnknownReferenceNode {
                material: graph.name.clone(),
                node: id.clone(),
            })?;
        Ok(Source::Output {
            node: target,
            port: port.clone(),
        })
    };
    for n in reference.nodes.iter().filter(|n| copied.contains(&n.id)) {
        for (input, source) in &n.inputs {
            let mapped = map(source)?;
            out.connect(mapped, copies[&n.id], input);
        }
    }
    let reference_color = map(&reference_color)?;
    let id = fresh_id(&out, "heatmap_error");
    let e = out.add(&id, ColorError { ty });
    out.connect(color, e, "value");
    out.connect(reference_color, e, "reference");
    Ok(shown(out, e.out("error"), picture))
}

/// `graph` with the nodes `replace` names swapped for the given nodes, inputs and parameters
/// kept: the reference [`error_graph`] compares with when a variant differs only in options.
pub fn with_nodes(graph: &Graph, replace: &[(String, Arc<dyn Node>)]) -> Graph {
    let mut out = graph.clone();
    for (id, node) in replace {
        if let Some(r) = out.find(id) {
            out.replace_node(r, node.clone());
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::builder::Expr;
    use crate::signature::{Builtin, ColorSpace, TextureDimension};
    use crate::{SceneInfo, compile};

    /// Samples its texture once at uv0, then `trips` more times in a loop.
    #[derive(Debug)]
    struct Marcher {
        trips: u32,
    }

    impl Node for Marcher {
        fn kind(&self) -> &str {
            "test-marcher"
        }
        fn signature(&self) -> Signature {
            Signature {
                inputs: vec![
                    InputSpec::required("texture", ValueType::Texture2d),
                    InputSpec::builtin("uv", Builtin::UV0),
                ],
                outputs: vec![OutputSpec::new("rgba", ValueType::Vec4)],
                ..Default::default()
            }
        }
        fn emit(&self, b: &mut NodeBuilder<'_>) {
            let (t, uv) = (b.texture("texture"), b.input("uv"));
            let sum = b.var("sum", t.sample(&uv));
            b.for_range("i", self.trips, |b, _| {
                b.assign(&sum, sum.get() + t.sample_level(&uv, &Expr::f32(0.0)));
            });
            b.output("rgba", sum.get());
        }
    }

    fn marching(source: &str, trips: u32) -> Graph {
        let mut g = Graph::new("marching");
        let t = g.add(
            "tex",
            crate::std_nodes::Texture::new(source, TextureDimension::D2, ColorSpace::Linear),
        );
        let m = g.add("march", Marcher { trips });
        g.connect(t, m, "texture");
        g.output(COLOR_OUTPUT, m.out("rgba"));
        g
    }

    #[test]
    fn counting_is_written_only_when_a_counter_is_read() {
        let plain = compile(&marching("@white", 3), &SceneInfo::default()).expect("compiles");
        assert!(!plain.wgsl.contains("CostSamples"), "{}", plain.wgsl);
        for counter in CostCounter::ALL {
            let g = cost_graph(&marching("@white", 3), counter, Picture::Raw).expect("a heatmap");
            let m = compile(&g, &SceneInfo::default()).expect("the heatmap compiles");
            assert!(
                m.wgsl.contains("var<private> CostSamples: u32;"),
                "{}",
                m.wgsl
            );
            // One lookup before the loop, one per trip inside it, one trip counted per entry.
            assert_eq!(
                m.wgsl.matches("CostSamples = CostSamples + 1u;").count(),
                2,
                "{}",
                m.wgsl
            );
            assert_eq!(
                m.wgsl.matches("CostTrips = CostTrips + 1u;").count(),
                1,
                "{}",
                m.wgsl
            );
        }
    }

    #[test]
    fn an_error_graph_against_itself_copies_nothing() {
        let g = marching("@white", 2);
        let e = error_graph(&g, &g, Picture::Raw).expect("a heatmap");
        assert!(!e.nodes().any(|(_, n)| n.id.ends_with(REFERENCE_SUFFIX)));
        compile(&e, &SceneInfo::default()).expect("compiles");
    }

    #[test]
    fn an_error_graph_copies_what_differs_and_what_reads_it_and_shares_the_rest() {
        let g = marching("@white", 2);
        let other = with_nodes(&g, &[("march".to_string(), Arc::new(Marcher { trips: 5 }))]);
        let e = error_graph(&g, &other, Picture::Scalar { range: [0.0, 1.0] }).expect("a heatmap");
        let ids: Vec<&str> = e.nodes().map(|(_, n)| n.id.as_str()).collect();
        assert!(ids.contains(&"march@reference"), "{ids:?}");
        assert!(
            !ids.contains(&"tex@reference"),
            "the texture is shared: {ids:?}"
        );
        let m = compile(&e, &SceneInfo::default()).expect("compiles");
        // One binding for the shared texture.
        assert_eq!(m.reflection.textures().count(), 1);
    }
}
