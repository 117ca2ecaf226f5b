//! WGSL emission of a [`Linked`] graph: one module with a vertex and a fragment entry point,
//! only the bindings, attributes and varyings live nodes need, helpers once each, and a
//! [`SourceMap`] from byte ranges to the node that wrote them.

use crate::error::{GraphError, NodeAt};
use crate::ident::sanitize;
use crate::link::{Feed, Linked};
use crate::node::{Attribute, Builtin, EmitContext, MAX_LIGHTS, Stage};
use crate::reflect::{
    Binding, BindingKind, FRAGMENT_ENTRY, FRAME_GROUP, FRAME_SIZE, FRAME_WGSL, MATERIAL_GROUP,
    Reflection, UniformField, VERTEX_ENTRY, Varying, VertexAttribute,
};
use crate::types::{ValueType, convert_expr};
use std::collections::{BTreeMap, BTreeSet};
use std::fmt::Write;
use std::ops::Range;

/// Byte ranges of the emitted WGSL and the node whose code they hold.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct SourceMap {
    ranges: Vec<(Range<usize>, usize)>,
    nodes: Vec<NodeAt>,
}

impl SourceMap {
    /// The node whose code contains byte `offset`.
    pub fn node_at(&self, offset: usize) -> Option<&NodeAt> {
        self.ranges
            .iter()
            .filter(|(r, _)| r.contains(&offset))
            .min_by_key(|(r, _)| r.len())
            .map(|(_, n)| &self.nodes[*n])
    }
    /// Every (range, node id) pair, in output order.
    pub fn entries(&self) -> impl Iterator<Item = (Range<usize>, &str)> {
        self.ranges
            .iter()
            .map(|(r, n)| (r.clone(), self.nodes[*n].id.as_str()))
    }
}

/// Emitted WGSL plus what reflection needs before naga lays out the uniform block.
#[derive(Debug, Clone)]
pub struct Emitted {
    pub wgsl: String,
    pub source_map: SourceMap,
    pub(crate) reflection: Reflection,
    pub(crate) uniform_fields: Vec<UniformField>,
}

const MATERIAL_STRUCT: &str = "Material";

/// Builtins whose fragment-stage value needs the interpolated world position.
fn needs_world_position(b: Builtin) -> bool {
    matches!(
        b,
        Builtin::Position | Builtin::ViewDir | Builtin::LightDir(_)
    )
}

fn builtin_ident(b: Builtin) -> String {
    format!("b_{}", b.name())
}

/// [`crate::node::safe_unit_lets`], indented for an entry point's body.
fn safe_unit_lets(name: &str, raw: &str) -> String {
    crate::node::safe_unit_lets(name, raw)
        .lines()
        .map(|line| format!("    {line}\n"))
        .collect()
}

/// The statements defining builtin `b` in `stage`.
fn builtin_lets(b: Builtin, stage: Stage) -> String {
    let name = builtin_ident(b);
    let attr = |a: Attribute| match stage {
        Stage::Vertex => format!("vertex_{}", a.ident()),
        Stage::Fragment => format!("fragment.{}", a.ident()),
    };
    let plain = |expr: String| format!("    let {name} = {expr};\n");
    match (b, stage) {
        (Builtin::Position, _) => plain("world_position".into()),
        (Builtin::Normal, Stage::Vertex) => plain("world_normal".into()),
        (Builtin::Normal, Stage::Fragment) => safe_unit_lets(&name, "fragment.world_normal"),
        (Builtin::Tangent, Stage::Vertex) => plain("world_tangent".into()),
        (Builtin::Tangent, Stage::Fragment) => {
            // Interpolation can shrink w between mirrored vertices; only its sign matters.
            let xyz = format!("{name}_xyz");
            format!(
                "{}    let {name} = vec4<f32>({xyz}, select(-1.0, 1.0, fragment.world_tangent.w >= 0.0));\n",
                safe_unit_lets(&xyz, "fragment.world_tangent.xyz")
            )
        }
        (Builtin::Uv0, _) => plain(attr(Attribute::Uv0)),
        (Builtin::Uv1, _) => plain(attr(Attribute::Uv1)),
        (Builtin::Color, _) => plain(attr(Attribute::Color)),
        (Builtin::Occlusion, _) => plain(attr(Attribute::Occlusion)),
        // A vertex may sit at the camera; a rasterized fragment is at least the near-plane
        // distance away (back ends keep near > 0), so V is never zero there.
        (Builtin::ViewDir, Stage::Vertex) => {
            safe_unit_lets(&name, "frame.camera_position.xyz - world_position")
        }
        (Builtin::ViewDir, Stage::Fragment) => {
            plain("normalize(frame.camera_position.xyz - world_position)".into())
        }
        (Builtin::CameraPosition, _) => plain("frame.camera_position.xyz".into()),
        // w = 0: directional (xyz points towards the light); w = 1: a point light at xyz.
        // One load of the light's position for both of its uses.
        (Builtin::LightDir(i), _) => format!(
            "    let {name}_light = frame.lights[{i}].position;\n{}",
            safe_unit_lets(
                &name,
                &format!("{name}_light.xyz - world_position * {name}_light.w"),
            )
        ),
        (Builtin::LightColor(i), _) => plain(format!("frame.lights[{i}].color.rgb")),
        (Builtin::ViewRotation, _) => {
            plain("mat3x3<f32>(frame.view[0].xyz, frame.view[1].xyz, frame.view[2].xyz)".into())
        }
    }
}

fn feed_expr(
    linked: &Linked,
    feed: &Feed,
    stage: Stage,
    out_names: &[Vec<String>],
    want: ValueType,
) -> String {
    let (expr, conversion) = feed_source(linked, feed, stage, out_names);
    convert_expr(&expr, conversion, want)
}

/// The expression a feed reads, before its conversion, and that conversion.
fn feed_source(
    linked: &Linked,
    feed: &Feed,
    stage: Stage,
    out_names: &[Vec<String>],
) -> (String, crate::types::Conversion) {
    match feed {
        Feed::Node {
            node,
            port,
            conversion,
        } => {
            let source = &linked.nodes[*node];
            let name = if source.stage == Stage::Vertex && stage == Stage::Fragment {
                format!("fragment.{}", out_names[*node][*port])
            } else {
                out_names[*node][*port].clone()
            };
            (name, *conversion)
        }
        Feed::Value(v, c) => (v.wgsl(), *c),
        Feed::Builtin(b, c) => (builtin_ident(*b), *c),
    }
}

/// Emits the module.
pub fn emit(linked: &Linked) -> Result<Emitted, GraphError> {
    let nodes = &linked.nodes;
    // Local identifier of each output: n<topological index>_<port>. Resource outputs are the
    // module-scope texture binding itself.
    let mut out_names: Vec<Vec<String>> = Vec::with_capacity(nodes.len());
    let mut texture_names: Vec<Vec<(String, String)>> = Vec::with_capacity(nodes.len());
    let mut texture_count = 0usize;
    for (k, n) in nodes.iter().enumerate() {
        let textures: Vec<(String, String)> = n
            .signature
            .resources
            .iter()
            .map(|_| {
                let t = format!("t{texture_count}");
                texture_count += 1;
                (t.clone(), format!("{t}_sampler"))
            })
            .collect();
        let names = n
            .signature
            .outputs
            .iter()
            .map(
                |o| match n.signature.resources.iter().position(|r| r.name == o.name) {
                    Some(ri) if o.ty.is_resource() => textures[ri].0.clone(),
                    _ => format!("n{k}_{}", sanitize(o.name)),
                },
            )
            .collect();
        out_names.push(names);
        texture_names.push(textures);
    }

    // Which builtins each stage reads, which attributes and varyings follow.
    let mut builtins: [BTreeSet<Builtin>; 2] = [BTreeSet::new(), BTreeSet::new()];
    let stage_slot = |s: Stage| if s == Stage::Vertex { 0 } else { 1 };
    let mut builtin_users: BTreeMap<Builtin, usize> = BTreeMap::new();
    for (k, n) in nodes.iter().enumerate() {
        let slot = stage_slot(n.stage);
        for feed in &n.feeds {
            if let Feed::Builtin(b, _) = feed {
                builtins[slot].insert(*b);
                builtin_users.entry(*b).or_insert(k);
            }
        }
        for b in &n.signature.builtins {
            builtins[slot].insert(*b);
            builtin_users.entry(*b).or_insert(k);
        }
    }
    for (_, feed, _) in &linked.outputs {
        if let Feed::Builtin(b, _) = feed {
            builtins[1].insert(*b);
        }
    }
    for set in &builtins {
        for b in set {
            if let Builtin::LightDir(i) | Builtin::LightColor(i) = b
                && *i >= MAX_LIGHTS
            {
                let user = builtin_users.get(b).map(|k| linked.ids[*k].clone());
                return Err(GraphError::BadNode {
                    node: user.unwrap_or(NodeAt {
                        id: "(output)".into(),
                        location: None,
                    }),
                    message: format!(
                        "light index {i} is out of range (at most {MAX_LIGHTS} lights)"
                    ),
                });
            }
        }
    }
    // Fragment builtins that read an attribute need it as a varying; attributes read in either
    // stage need a vertex input.
    let mut attributes: BTreeSet<Attribute> = BTreeSet::from([Attribute::Position]);
    let mut attribute_varyings: BTreeSet<Attribute> = BTreeSet::new();
    let mut world_position_varying = false;
    for (slot, set) in builtins.iter().enumerate() {
        for b in set {
            if let Some(a) = b.attribute() {
                attributes.insert(a);
                if slot == 1 {
                    attribute_varyings.insert(a);
                }
            }
            if slot == 1 && needs_world_position(*b) {
                world_position_varying = true;
            }
        }
    }
    for a in &attributes {
        if !linked.scene.has(*a) {
            let user = builtins
                .iter()
                .flatten()
                .find(|b| b.attribute() == Some(*a))
                .and_then(|b| builtin_users.get(b))
                .map(|k| linked.ids[*k].clone())
                .unwrap_or(NodeAt {
                    id: "(material output)".into(),
                    location: None,
                });
            return Err(GraphError::MissingAttribute {
                node: user,
                attribute: a.ident().into(),
            });
        }
    }

    // Vertex-stage outputs read by the fragment stage become varyings v<k>.
    let mut node_varyings: BTreeSet<(usize, usize)> = BTreeSet::new();
    let mut note_crossing = |feed: &Feed| {
        if let Feed::Node { node, port, .. } = feed
            && nodes[*node].stage == Stage::Vertex
        {
            node_varyings.insert((*node, *port));
        }
    };
    for n in nodes.iter().filter(|n| n.stage == Stage::Fragment) {
        n.feeds.iter().for_each(&mut note_crossing);
    }
    for (_, feed, _) in &linked.outputs {
        note_crossing(feed);
    }

    // Uniform fields of live parameters.
    let mut uniform_fields = Vec::new();
    let mut param_stages: BTreeSet<Stage> = BTreeSet::new();
    let mut param_nodes = Vec::new();
    for (k, n) in nodes.iter().enumerate() {
        for (spec, value) in n.signature.params.iter().zip(&n.params) {
            let id = &linked.ids[k].id;
            uniform_fields.push(UniformField {
                name: format!("{id}.{}", spec.name),
                node: id.clone(),
                param: spec.name.to_string(),
                wgsl_name: format!("n{k}_{}", sanitize(spec.name)),
                ty: spec.ty,
                offset: 0,
                size: 0,
                default: value.clone(),
                domain: spec.domain,
            });
            param_stages.insert(n.stage);
            if param_nodes.last() != Some(id) {
                param_nodes.push(id.clone());
            }
        }
    }

    // Helpers once each, sorted by name; the same name must mean the same code.
    let mut helpers: BTreeMap<&'static str, (std::borrow::Cow<'static, str>, usize)> =
        BTreeMap::new();
    let mut helper_lists = Vec::with_capacity(nodes.len());
    for (k, n) in nodes.iter().enumerate() {
        helper_lists.push((k, n.node.helpers()));
    }
    for (k, list) in &helper_lists {
        for h in list {
            match helpers.get(h.name) {
                Some((src, first)) if *src != h.source => {
                    return Err(GraphError::HelperConflict {
                        name: h.name.to_string(),
                        first: nodes[*first].node.kind().to_string(),
                        second: nodes[*k].node.kind().to_string(),
                    });
                }
                Some(_) => {}
                None => {
                    helpers.insert(h.name, (h.source.clone(), *k));
                }
            }
        }
    }

    let mut w = String::with_capacity(4096 + nodes.len() * 96);
    let mut map = SourceMap {
        ranges: Vec::new(),
        nodes: linked.ids.clone(),
    };
    // No user text (material name, node ids) is written, not even in comments.
    w.push_str("// Generated by shadeloom.\n");
    w.push('\n');
    w.push_str(FRAME_WGSL);
    let mut bindings = vec![Binding {
        group: FRAME_GROUP,
        binding: 0,
        kind: BindingKind::UniformBuffer { size: FRAME_SIZE },
        wgsl_type: "Frame".into(),
        name: "frame".into(),
        nodes: vec![],
        stages: vec![Stage::Vertex, Stage::Fragment],
    }];
    let mut next_binding = 0u32;
    if !uniform_fields.is_empty() {
        let _ = writeln!(w, "\nstruct {MATERIAL_STRUCT} {{");
        for f in &uniform_fields {
            let _ = writeln!(w, "    {}: {},", f.wgsl_name, f.ty.wgsl());
        }
        w.push_str("}\n\n");
        let _ = writeln!(
            w,
            "@group({MATERIAL_GROUP}) @binding(0) var<uniform> material: {MATERIAL_STRUCT};"
        );
        bindings.push(Binding {
            group: MATERIAL_GROUP,
            binding: 0,
            kind: BindingKind::UniformBuffer { size: 0 },
            wgsl_type: MATERIAL_STRUCT.into(),
            name: "material".into(),
            nodes: param_nodes,
            stages: param_stages.into_iter().collect(),
        });
        next_binding = 1;
    }
    if texture_count > 0 {
        w.push('\n');
    }
    for (k, n) in nodes.iter().enumerate() {
        for (spec, (t, s)) in n.signature.resources.iter().zip(&texture_names[k]) {
            let ty = match spec.texture.dimension {
                crate::node::TextureDimension::D2 => ValueType::Texture2d,
                crate::node::TextureDimension::Cube => ValueType::TextureCube,
            };
            let start = w.len();
            let _ = writeln!(
                w,
                "@group({MATERIAL_GROUP}) @binding({next_binding}) var {t}: {};",
                ty.wgsl()
            );
            let _ = writeln!(
                w,
                "@group({MATERIAL_GROUP}) @binding({}) var {s}: sampler;",
                next_binding + 1
            );
            map.ranges.push((start..w.len(), k));
            let users = texture_users(linked, k);
            bindings.push(Binding {
                group: MATERIAL_GROUP,
                binding: next_binding,
                kind: BindingKind::Texture {
                    texture: spec.texture.clone(),
                    sampler_binding: next_binding + 1,
                },
                wgsl_type: ty.wgsl().into(),
                name: t.clone(),
                nodes: users.clone(),
                stages: vec![Stage::Fragment],
            });
            bindings.push(Binding {
                group: MATERIAL_GROUP,
                binding: next_binding + 1,
                kind: BindingKind::Sampler {
                    texture_binding: next_binding,
                },
                wgsl_type: "sampler".into(),
                name: s.clone(),
                nodes: users,
                stages: vec![Stage::Fragment],
            });
            next_binding += 2;
        }
    }

    // Vertex inputs (entry-point arguments: an input struct costs SPIR-V a composite and its
    // extracts) and varyings.
    let mut vertex_attributes = Vec::new();
    let mut vertex_arguments = Vec::new();
    for (location, a) in attributes.iter().enumerate() {
        vertex_arguments.push(format!(
            "@location({location}) vertex_{}: {}",
            a.ident(),
            a.ty().wgsl()
        ));
        vertex_attributes.push(VertexAttribute {
            attribute: *a,
            location: location as u32,
            ty: a.ty(),
        });
    }
    w.push_str("\nstruct Varyings {\n    @builtin(position) clip_position: vec4<f32>,\n");
    let mut varyings = Vec::new();
    let mut push_varying = |w: &mut String, name: String, ty: ValueType| {
        let location = varyings.len() as u32;
        let _ = writeln!(w, "    @location({location}) {name}: {},", ty.wgsl());
        varyings.push(Varying { name, location, ty });
    };
    if world_position_varying {
        push_varying(&mut w, "world_position".into(), ValueType::Vec3);
    }
    for a in &attribute_varyings {
        let name = match a {
            Attribute::Normal => "world_normal".to_string(),
            Attribute::Tangent => "world_tangent".to_string(),
            other => other.ident().to_string(),
        };
        push_varying(&mut w, name, a.ty());
    }
    for (node, port) in &node_varyings {
        let ty = nodes[*node].signature.outputs[*port].ty;
        push_varying(&mut w, out_names[*node][*port].clone(), ty);
    }
    w.push_str("}\n");

    // Helpers.
    if !helpers.is_empty() {
        w.push('\n');
    }
    for (source, first) in helpers.values() {
        let start = w.len();
        w.push_str(source);
        if !source.ends_with('\n') {
            w.push('\n');
        }
        map.ranges.push((start..w.len(), *first));
    }

    // Outputs some live node or a material output reads; the others' lets are dropped.
    let mut used_outputs: BTreeSet<(usize, usize)> = BTreeSet::new();
    let feeds = nodes
        .iter()
        .flat_map(|n| n.feeds.iter())
        .chain(linked.outputs.iter().map(|(_, f, _)| f));
    for feed in feeds {
        if let Feed::Node { node, port, .. } = feed {
            used_outputs.insert((*node, *port));
        }
    }

    // Vertex entry point.
    let _ = write!(
        w,
        "\n@vertex\nfn {VERTEX_ENTRY}({}) -> Varyings {{\n    \
         let world_position4 = frame.model * vec4<f32>(vertex_position, 1.0);\n    \
         let world_position = world_position4.xyz;\n",
        vertex_arguments.join(", ")
    );
    if attributes.contains(&Attribute::Normal)
        && builtins.iter().flatten().any(|b| *b == Builtin::Normal)
    {
        // Unit per vertex, so that every vertex weighs the same in the interpolation (as normal
        // map bakers assume); the fragment stage normalizes again. No zero guard: back ends
        // upload non-zero normals and a full-rank normal matrix (see Builtin::Normal).
        w.push_str(
            "    let world_normal = normalize((frame.normal_matrix * vec4<f32>(vertex_normal, 0.0)).xyz);\n",
        );
    }
    if attributes.contains(&Attribute::Tangent) {
        w.push_str(&safe_unit_lets(
            "world_tangent_xyz",
            "(frame.model * vec4<f32>(vertex_tangent.xyz, 0.0)).xyz",
        ));
        w.push_str("    let world_tangent = vec4<f32>(world_tangent_xyz, vertex_tangent.w);\n");
    }
    for b in &builtins[0] {
        w.push_str(&builtin_lets(*b, Stage::Vertex));
    }
    // The model matrix is affine (w = 1): project the homogeneous point as is.
    w.push_str(
        "    var out: Varyings;\n    out.clip_position = frame.view_proj * world_position4;\n",
    );
    emit_nodes(
        linked,
        Stage::Vertex,
        &out_names,
        &texture_names,
        &used_outputs,
        &mut w,
        &mut map,
    )?;
    for v in &varyings {
        let value = match v.name.as_str() {
            "world_position" | "world_normal" | "world_tangent" => v.name.clone(),
            name if attributes.iter().any(|a| a.ident() == name) => format!("vertex_{name}"),
            name => name.to_string(),
        };
        let _ = writeln!(w, "    out.{} = {value};", v.name);
    }
    w.push_str("    return out;\n}\n");

    // Fragment entry point.
    let _ = write!(
        w,
        "\n@fragment\nfn {FRAGMENT_ENTRY}(fragment: Varyings) -> @location(0) vec4<f32> {{\n"
    );
    if world_position_varying {
        w.push_str("    let world_position = fragment.world_position;\n");
    }
    for b in &builtins[1] {
        w.push_str(&builtin_lets(*b, Stage::Fragment));
    }
    emit_nodes(
        linked,
        Stage::Fragment,
        &out_names,
        &texture_names,
        &used_outputs,
        &mut w,
        &mut map,
    )?;
    let mut color = String::new();
    for (name, feed, ty) in &linked.outputs {
        let expr = feed_expr(linked, feed, Stage::Fragment, &out_names, *ty);
        if name == crate::graph::COLOR_OUTPUT {
            color = match ty {
                ValueType::Vec4 => expr,
                ValueType::Vec3 => format!("vec4<f32>({expr}, 1.0)"),
                _ => format!("vec4<f32>(vec3<f32>({expr}), 1.0)"),
            };
        } else {
            // Extra outputs stay observable (probes, debugging) without changing the color.
            let _ = writeln!(w, "    _ = {expr};");
        }
    }
    let _ = writeln!(w, "    return {color};\n}}");

    let reflection = Reflection {
        vertex_entry: VERTEX_ENTRY.into(),
        fragment_entry: FRAGMENT_ENTRY.into(),
        bindings,
        uniforms: Vec::new(),
        uniform_size: 0,
        vertex_attributes,
        varyings,
    };
    Ok(Emitted {
        wgsl: w,
        source_map: map,
        reflection,
        uniform_fields,
    })
}

/// Ids of the nodes reading the texture owned by node `owner` (the owner itself first).
fn texture_users(linked: &Linked, owner: usize) -> Vec<String> {
    let mut users = vec![linked.ids[owner].id.clone()];
    for (k, n) in linked.nodes.iter().enumerate() {
        if n.feeds
            .iter()
            .any(|f| matches!(f, Feed::Node { node, .. } if *node == owner))
        {
            users.push(linked.ids[k].id.clone());
        }
    }
    users
}

#[allow(clippy::too_many_arguments)]
fn emit_nodes(
    linked: &Linked,
    stage: Stage,
    out_names: &[Vec<String>],
    texture_names: &[Vec<(String, String)>],
    used_outputs: &BTreeSet<(usize, usize)>,
    w: &mut String,
    map: &mut crate::emit::SourceMap,
) -> Result<(), GraphError> {
    for (k, n) in linked.nodes.iter().enumerate() {
        if n.stage != stage {
            continue;
        }
        let sig = &n.signature;
        let mut resources: Vec<(&'static str, String, String)> = sig
            .resources
            .iter()
            .zip(&texture_names[k])
            .map(|(r, (t, s))| (r.name, t.clone(), s.clone()))
            .collect();
        let mut inputs = Vec::with_capacity(sig.inputs.len());
        let mut scalar_inputs = Vec::new();
        for (spec, feed) in sig.inputs.iter().zip(&n.feeds) {
            if spec.ty.is_resource() {
                if let Feed::Node { node, port, .. } = feed {
                    let name = &out_names[*node][*port];
                    let sampler = texture_names[*node]
                        .iter()
                        .find(|(t, _)| t == name)
                        .map(|(_, s)| s.clone())
                        .unwrap_or_default();
                    resources.push((spec.name, name.clone(), sampler));
                    inputs.push((spec.name, name.clone()));
                }
                continue;
            }
            inputs.push((
                spec.name,
                feed_expr(linked, feed, stage, out_names, spec.ty),
            ));
            if let (scalar, crate::types::Conversion::Splat) =
                feed_source(linked, feed, stage, out_names)
            {
                scalar_inputs.push((spec.name, scalar));
            }
        }
        let mut builtins = BTreeMap::new();
        for b in &sig.builtins {
            builtins.insert(*b, builtin_ident(*b));
        }
        let unit_inputs = sig
            .inputs
            .iter()
            .zip(&n.feeds)
            .filter(|(_, feed)| match feed {
                Feed::Builtin(
                    Builtin::Normal | Builtin::ViewDir | Builtin::LightDir(_),
                    crate::types::Conversion::Identity,
                ) => true,
                // The fragment stage's tangent has unit xyz and w exactly +-1.
                Feed::Builtin(Builtin::Tangent, crate::types::Conversion::Identity) => {
                    stage == Stage::Fragment
                }
                Feed::Node {
                    node,
                    port,
                    conversion: crate::types::Conversion::Identity,
                } => linked.nodes[*node].signature.outputs[*port].unit,
                _ => false,
            })
            .map(|(spec, _)| spec.name)
            .collect();
        let ctx = EmitContext {
            stage,
            prefix: format!("n{k}"),
            inputs,
            outputs: sig
                .outputs
                .iter()
                .zip(&out_names[k])
                .map(|(o, name)| (o.name, name.clone()))
                .collect(),
            params: sig
                .params
                .iter()
                .map(|p| (p.name, format!("material.n{k}_{}", sanitize(p.name))))
                .collect(),
            resources,
            builtins,
            unit_inputs,
            scalar_inputs,
            misuse: Default::default(),
        };
        let code = n.node.emit(&ctx);
        if let Some(message) = ctx.misuse.borrow().first() {
            return Err(GraphError::NodeMisuse {
                node: linked.ids[k].clone(),
                message: message.clone(),
            });
        }
        let unused: Vec<&str> = out_names[k]
            .iter()
            .enumerate()
            .filter(|(port, _)| !used_outputs.contains(&(k, *port)))
            .map(|(_, name)| name.as_str())
            .collect();
        let code = drop_unused_lets(&code, &unused);
        let start = w.len();
        // Re-indented under the entry point, keeping the node's own nesting (loop bodies).
        let common = code
            .lines()
            .filter(|l| !l.trim().is_empty())
            .map(|l| l.len() - l.trim_start().len())
            .min()
            .unwrap_or(0);
        for line in code.lines() {
            let line = line.trim_end();
            if !line.trim_start().is_empty() {
                w.push_str("    ");
                w.push_str(&line[common.min(line.len() - line.trim_start().len())..]);
                w.push('\n');
            }
        }
        map.ranges.push((start..w.len(), k));
    }
    Ok(())
}

/// Removes single-line `let <name> = ...;` statements of outputs nobody reads, when no other
/// line of the node's code mentions them, repeatedly (naga keeps unused lets in every back
/// end's output). Anything else in the node's code stays as written.
fn drop_unused_lets(code: &str, unused: &[&str]) -> String {
    if unused.is_empty() {
        return code.to_string();
    }
    let mut lines: Vec<&str> = code.lines().collect();
    loop {
        let removable = lines.iter().position(|line| {
            let t = line.trim();
            let Some(rest) = t.strip_prefix("let ") else {
                return false;
            };
            let Some((name, _)) = rest.split_once(" = ") else {
                return false;
            };
            t.ends_with(';')
                && unused.contains(&name)
                && !lines
                    .iter()
                    .any(|other| !std::ptr::eq(*other, *line) && mentions(other, name))
        });
        match removable {
            Some(i) => {
                lines.remove(i);
            }
            None => break,
        }
    }
    lines.join("\n")
}

/// Whether `line` uses the identifier `name` (as a whole word).
fn mentions(line: &str, name: &str) -> bool {
    let is_ident = |c: char| c.is_ascii_alphanumeric() || c == '_';
    line.match_indices(name).any(|(at, _)| {
        let before = line[..at].chars().next_back();
        let after = line[at + name.len()..].chars().next();
        !before.is_some_and(is_ident) && !after.is_some_and(is_ident)
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn unused_lets_go_but_used_ones_and_their_inputs_stay() {
        let code = "let n6_rgba = textureSample(t, s, uv);\nlet n6_rgb = n6_rgba.rgb;\nlet n6_r = n6_rgba.r;\nlet n6_a = n6_rgba.a;";
        // rgb read by a consumer; rgba read by rgb; r and a read by nobody.
        let out = drop_unused_lets(code, &["n6_r", "n6_a"]);
        assert_eq!(
            out,
            "let n6_rgba = textureSample(t, s, uv);\nlet n6_rgb = n6_rgba.rgb;"
        );
        // rgba unused too, but rgb still reads it: it stays.
        let out = drop_unused_lets(code, &["n6_rgba", "n6_r", "n6_a"]);
        assert!(out.contains("let n6_rgba ="));
        // Nothing read at all: a chain unwinds completely.
        assert_eq!(
            drop_unused_lets(code, &["n6_rgba", "n6_rgb", "n6_r", "n6_a"]),
            ""
        );
        // Multi-line statements are left alone.
        let multi = "let n1_x = a +\n    b;";
        assert_eq!(drop_unused_lets(multi, &["n1_x"]), multi);
    }

    #[test]
    fn mentions_matches_whole_identifiers_only() {
        assert!(mentions("let y = n6_r * 2.0;", "n6_r"));
        assert!(!mentions("let y = n6_rgb;", "n6_r"));
        assert!(!mentions("let y = xn6_r;", "n6_r"));
    }
}
