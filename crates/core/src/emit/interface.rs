//! The module's interface to its host, decided from the linked graph before any code is
//! written: builtins per stage, vertex attributes, varyings, the material uniform block's
//! fields, texture bindings and the reflection's binding list. Names come from [`Names`].

use crate::builder::names::Names;
use crate::error::{GraphError, NodeAt};
use crate::link::{Feed, Linked};
use crate::reflect::{
    Binding, BindingKind, FRAME_GROUP, FRAME_SIZE, FRAME_STRUCT, FRAME_VAR, MATERIAL_GROUP,
    MATERIAL_STRUCT, MATERIAL_VAR, VertexAttribute,
};
use crate::signature::{Attribute, Builtin, MAX_LIGHTS, ParamDomain, Stage, TextureDimension};
use crate::types::{ParamType, ParamValue, ValueType};
use std::collections::{BTreeMap, BTreeSet};

/// The texture and sampler binding names of one resource.
#[derive(Debug, Clone)]
pub(crate) struct TextureNames {
    /// Shared with every expression that names the binding.
    pub texture: std::rc::Rc<str>,
    pub sampler: std::rc::Rc<str>,
    pub dimension: TextureDimension,
}

#[derive(Debug)]
pub(crate) struct Interface {
    /// Builtins read per stage: [vertex, fragment].
    pub builtins: [BTreeSet<Builtin>; 2],
    pub attributes: BTreeSet<Attribute>,
    pub attribute_varyings: BTreeSet<Attribute>,
    pub world_position_varying: bool,
    /// Vertex-stage outputs (node, port) the fragment stage reads.
    pub node_varyings: BTreeSet<(usize, usize)>,
    /// The material block's fields in declaration order; naga lays them out
    /// ([`crate::compile`]'s reflection).
    pub uniform_fields: Vec<PlannedField>,
    /// (node index, parameter index) -> index in `uniform_fields`, for every parameter that is
    /// a field (scene constants are literals instead).
    pub field_of: BTreeMap<(usize, usize), usize>,
    /// Who reads the material block, when it exists (binding 0 of the material group).
    pub material_block: Option<MaterialBlock>,
    /// Per node, its resources' binding names in signature order.
    pub textures: Vec<Vec<TextureNames>>,
    /// The frame block and every texture and sampler; the material block's binding joins them
    /// once naga has sized it. Texture and sampler bindings name no reader yet: see
    /// `texture_owners`.
    pub bindings: Vec<Binding>,
    /// The node owning each texture and sampler binding, in their order: the reflection lists
    /// the readers ([`texture_users`]).
    pub texture_owners: Vec<usize>,
    pub vertex_attributes: Vec<VertexAttribute>,
}

pub(crate) fn stage_slot(s: Stage) -> usize {
    if s == Stage::Vertex { 0 } else { 1 }
}

/// Builtins whose fragment-stage value needs the interpolated world position.
fn needs_world_position(b: Builtin) -> bool {
    matches!(
        b,
        Builtin::POSITION | Builtin::ViewDir | Builtin::LightDir(_)
    )
}

pub(crate) fn plan(linked: &Linked, names: &mut Names) -> Result<Interface, GraphError> {
    let nodes = &linked.nodes;
    let (builtins, builtin_users) = builtins_by_stage(linked)?;
    let (attributes, attribute_varyings, world_position_varying) =
        attributes_of(linked, &builtins, &builtin_users)?;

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

    let mut bindings = vec![Binding {
        group: FRAME_GROUP,
        binding: 0,
        kind: BindingKind::UniformBuffer { size: FRAME_SIZE },
        wgsl_type: FRAME_STRUCT.into(),
        name: FRAME_VAR.into(),
        nodes: vec![],
        stages: vec![Stage::Vertex, Stage::Fragment],
    }];
    let (uniform_fields, field_of, material_block) = uniform_fields(linked);
    let mut next_binding = u32::from(material_block.is_some());

    let mut textures = Vec::with_capacity(nodes.len());
    let mut texture_owners = Vec::new();
    let mut count = 0usize;
    let mut hint = String::new();
    for (k, n) in nodes.iter().enumerate() {
        let mut mine = Vec::new();
        for spec in &n.signature.resources {
            hint.clear();
            hint.push('t');
            crate::types::push_decimal(&mut hint, count);
            let texture = names.fresh("", &hint);
            hint.clear();
            hint.push_str(&texture);
            hint.push_str("_sampler");
            let sampler = names.fresh("", &hint);
            count += 1;
            let ty = match spec.texture.dimension {
                TextureDimension::D2 => ValueType::Texture2d,
                TextureDimension::Cube => ValueType::TextureCube,
            };
            texture_owners.extend([k, k]);
            bindings.push(Binding {
                group: MATERIAL_GROUP,
                binding: next_binding,
                kind: BindingKind::Texture {
                    texture: spec.texture.clone(),
                    sampler_binding: next_binding + 1,
                },
                wgsl_type: ty.wgsl().into(),
                name: texture.to_string(),
                nodes: Vec::new(),
                stages: vec![Stage::Fragment],
            });
            bindings.push(Binding {
                group: MATERIAL_GROUP,
                binding: next_binding + 1,
                kind: BindingKind::Sampler {
                    texture_binding: next_binding,
                },
                wgsl_type: "sampler".into(),
                name: sampler.clone(),
                nodes: Vec::new(),
                stages: vec![Stage::Fragment],
            });
            next_binding += 2;
            mine.push(TextureNames {
                texture: texture.into(),
                sampler: sampler.into(),
                dimension: spec.texture.dimension,
            });
        }
        textures.push(mine);
    }

    let vertex_attributes = attributes
        .iter()
        .enumerate()
        .map(|(location, a)| VertexAttribute {
            attribute: *a,
            location: location as u32,
            ty: a.ty(),
        })
        .collect();
    Ok(Interface {
        builtins,
        attributes,
        attribute_varyings,
        world_position_varying,
        node_varyings,
        uniform_fields,
        field_of,
        material_block,
        textures,
        bindings,
        texture_owners,
        vertex_attributes,
    })
}

type BuiltinSets = ([BTreeSet<Builtin>; 2], BTreeMap<Builtin, usize>);

/// Which builtins each stage reads, and the first node reading each (for errors).
fn builtins_by_stage(linked: &Linked) -> Result<BuiltinSets, GraphError> {
    let mut builtins: [BTreeSet<Builtin>; 2] = [BTreeSet::new(), BTreeSet::new()];
    let mut users: BTreeMap<Builtin, usize> = BTreeMap::new();
    for (k, n) in linked.nodes.iter().enumerate() {
        let slot = stage_slot(n.stage);
        let fed = n.feeds.iter().filter_map(|f| match f {
            Feed::Builtin(b, _) => Some(*b),
            _ => None,
        });
        for b in fed.chain(n.signature.builtins.iter().copied()) {
            builtins[slot].insert(b);
            users.entry(b).or_insert(k);
        }
    }
    for (_, feed, _) in &linked.outputs {
        if let Feed::Builtin(b, _) = feed {
            builtins[1].insert(*b);
        }
    }
    for b in builtins.iter().flatten() {
        if let Builtin::LightDir(i)
        | Builtin::LightColor(i)
        | Builtin::LightPosition(i)
        | Builtin::LightRange(i)
        | Builtin::LightSpot(i) = b
            && *i >= MAX_LIGHTS
        {
            return Err(GraphError::BadNode {
                node: users
                    .get(b)
                    .map(|k| linked.ids[*k].clone())
                    .unwrap_or_else(|| NodeAt::unlocated("(output)")),
                message: format!("light index {i} is out of range (at most {MAX_LIGHTS} lights)"),
            });
        }
    }
    Ok((builtins, users))
}

type Attributes = (BTreeSet<Attribute>, BTreeSet<Attribute>, bool);

/// Attributes read in either stage need a vertex input; fragment builtins that read an
/// attribute need it as a varying.
fn attributes_of(
    linked: &Linked,
    builtins: &[BTreeSet<Builtin>; 2],
    users: &BTreeMap<Builtin, usize>,
) -> Result<Attributes, GraphError> {
    let mut attributes: BTreeSet<Attribute> = BTreeSet::from([Attribute::Position]);
    let mut varyings = BTreeSet::new();
    let mut world_position = false;
    for (slot, set) in builtins.iter().enumerate() {
        for b in set {
            if let Some(a) = b.attribute() {
                attributes.insert(a);
                if slot == 1 {
                    varyings.insert(a);
                }
            }
            world_position |= slot == 1 && needs_world_position(*b);
        }
    }
    for a in &attributes {
        if !linked.scene.has(*a) {
            let user = builtins
                .iter()
                .flatten()
                .find(|b| b.attribute() == Some(*a))
                .and_then(|b| users.get(b))
                .map(|k| linked.ids[*k].clone())
                .unwrap_or_else(|| NodeAt::unlocated("(material output)"));
            return Err(GraphError::MissingAttribute {
                node: user,
                attribute: a.ident().into(),
            });
        }
    }
    Ok((attributes, varyings, world_position))
}

/// One field of the material block as the emitter declares it: what it is and where its value
/// comes from; its offset and size are naga's, read when the reflection is built.
#[derive(Debug, Clone)]
pub(crate) struct PlannedField {
    /// The node (topological index) and its parameter (index in its signature): the
    /// reflection names the field from them (`node_id.param`) and reads its default there.
    pub node: usize,
    pub param: usize,
    pub wgsl_name: String,
    pub ty: ParamType,
    pub domain: ParamDomain,
    pub scene: Option<crate::SceneFeed>,
}

/// The material block's readers: node ids and stages.
#[derive(Debug, Clone)]
pub(crate) struct MaterialBlock {
    pub nodes: Vec<String>,
    pub stages: Vec<Stage>,
}

impl MaterialBlock {
    /// Its binding, of `size` bytes.
    pub fn binding(&self, size: u64) -> Binding {
        Binding {
            group: MATERIAL_GROUP,
            binding: 0,
            kind: BindingKind::UniformBuffer { size },
            wgsl_type: MATERIAL_STRUCT.into(),
            name: MATERIAL_VAR.into(),
            nodes: self.nodes.clone(),
            stages: self.stages.clone(),
        }
    }
}

/// The literal a parameter is written as: a scene constant of a value type. Every other
/// parameter is a field of the material block.
pub(crate) fn literal(
    ty: ParamType,
    value: &ParamValue,
    constant: bool,
) -> Option<crate::types::Value> {
    match ty {
        ParamType::Value(t) if constant => crate::types::Value::from_floats(t, &value.0),
        _ => None,
    }
}

type UniformPlan = (
    Vec<PlannedField>,
    BTreeMap<(usize, usize), usize>,
    Option<MaterialBlock>,
);

/// The fields of live parameters, which parameter each is, and the block's readers when there
/// is a block.
fn uniform_fields(linked: &Linked) -> UniformPlan {
    // Fields live in the struct's own namespace.
    let mut field_names = Names::new();
    let mut fields = Vec::new();
    let mut field_of = BTreeMap::new();
    let mut stages: BTreeSet<Stage> = BTreeSet::new();
    let mut users: Vec<String> = Vec::new();
    let mut prefix = String::new();
    for (k, n) in linked.nodes.iter().enumerate() {
        let params = n.signature.params.iter().zip(&n.params).zip(&n.constant);
        for (p, ((spec, value), constant)) in params.enumerate() {
            // Scene constants are literals in the code, not fields.
            if literal(spec.ty, value, *constant).is_some() {
                continue;
            }
            let id = &linked.ids[k].id;
            field_of.insert((k, p), fields.len());
            prefix.clear();
            prefix.push('n');
            crate::types::push_decimal(&mut prefix, k);
            fields.push(PlannedField {
                node: k,
                param: p,
                wgsl_name: field_names.fresh(&prefix, spec.name),
                ty: spec.ty,
                domain: spec.domain,
                scene: spec.scene,
            });
            stages.insert(n.stage);
            if users.last() != Some(id) {
                users.push(id.clone());
            }
        }
    }
    let block = (!fields.is_empty()).then(|| MaterialBlock {
        nodes: users,
        stages: stages.into_iter().collect(),
    });
    (fields, field_of, block)
}

/// Ids of the nodes reading the texture owned by node `owner` (the owner itself first).
pub(crate) fn texture_users(linked: &Linked, owner: usize) -> Vec<String> {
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

/// The module-scope declarations: the frame block, the material block, texture bindings and the
/// varyings struct.
pub(crate) fn write_declarations(
    i: &Interface,
    out: &mut String,
    ranges: &mut Vec<(std::ops::Range<usize>, usize)>,
) {
    use std::fmt::Write;
    out.push_str(crate::frame::frame_wgsl());
    if !i.uniform_fields.is_empty() {
        let _ = writeln!(out, "\nstruct {MATERIAL_STRUCT} {{");
        for f in &i.uniform_fields {
            let _ = writeln!(out, "    {}: {},", f.wgsl_name, f.ty.wgsl());
        }
        out.push_str("}\n\n");
        let _ = writeln!(
            out,
            "@group({MATERIAL_GROUP}) @binding(0) var<uniform> {MATERIAL_VAR}: {MATERIAL_STRUCT};"
        );
    }
    if i.textures.iter().any(|t| !t.is_empty()) {
        out.push('\n');
    }
    let texture_bindings = i
        .bindings
        .iter()
        .filter(|b| matches!(b.kind, BindingKind::Texture { .. }));
    let owners = i
        .textures
        .iter()
        .enumerate()
        .flat_map(|(k, list)| list.iter().map(move |t| (k, t)));
    for (b, (k, t)) in texture_bindings.zip(owners) {
        let start = out.len();
        let _ = writeln!(
            out,
            "@group({MATERIAL_GROUP}) @binding({}) var {}: {};",
            b.binding, t.texture, b.wgsl_type
        );
        let _ = writeln!(
            out,
            "@group({MATERIAL_GROUP}) @binding({}) var {}: sampler;",
            b.binding + 1,
            t.sampler
        );
        ranges.push((start..out.len(), k));
    }
}
