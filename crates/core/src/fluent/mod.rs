//! Typed, fluent composition of materials in Rust, after three.js's TSL: a [`Wire`] is one
//! value flowing along the graph and carries its WGSL type (`Wire<'m, Vec3>`, `Wire<'m, f32>`,
//! `Wire<'m, Texture2d>`), so `std::ops`, methods such as [`Wire::dot`] or [`Wire::xyz`] and
//! every node's typed ports are checked by rustc: a misspelt port is a missing method, a
//! `vec2` into a `vec3` input or a texture where a value belongs is a type error.
//!
//! ```
//! use shadeloom_core::fluent::MaterialBuilder;
//! use shadeloom_core::{SceneInfo, compile};
//! let m = MaterialBuilder::new("tint");
//! let tint = m.uniform([1.0, 0.5, 0.25]).named("tint");
//! let shade = 0.5 + 0.5 * m.normal().dot(m.light_dir(0));
//! m.color(tint * shade);
//! let material = compile(&m.finish()?, &SceneInfo::default())?;
//! assert_eq!(material.reflection.uniform("tint.value").unwrap().offset, 0);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
//!
//! The [`Graph`] stays the one representation: a [`MaterialBuilder`] writes into one (a RON
//! file builds the same graph, [`crate::material::save_str`] writes it back), so a material
//! composed here compiles to the same bytes as its RON twin. Every wire adds the node the RON
//! file would name: `+ - * /`, [`Wire::min`], [`Wire::mix`] ... a `math` node, [`Wire::xyz`]
//! and the other swizzles a `swizzle`, [`MaterialBuilder::vec3`] a `combine`, [`Wire::split`] a
//! `split`, [`MaterialBuilder::uniform`] / [`MaterialBuilder::texture_2d`] a `uniform` /
//! `texture`, [`Wire::as_node`] a `geometry`. Conversions are core's ([`crate::types`]): an
//! `f32` splats into a vector, nothing narrows implicitly.
//!
//! Nodes get ids (`math#3`) unless named ([`Wire::named`], or `.named` on a node handle); ids
//! name nodes in errors and in the reflection (`"tint.value"`) and never reach the shader.
//! Node kinds declare their ports once with [`node_ports!`](crate::node_ports), which makes
//! both their [`Signature`](crate::Signature) and their typed handle
//! (`m.node(PerturbNormal::new()).uv(pom.uv).normal`), for core's, the techniques' and
//! third-party nodes alike.
//!
//! For graphs whose shape is only known at run time (a node editor, a loader) the string-port
//! API of [`Graph`] (`add`, `connect(source, node, "port")`, `set_param`) remains: it is what
//! this module and the RON loader write through, and the linker checks it when compiling.
//!
//! Mistakes the types cannot see are collected and returned by [`MaterialBuilder::finish`]
//! ([`FluentError`]); the ports of a node that exist only for some of its options are checked by
//! the linker like any graph's.

mod node_options;
mod node_ports;
mod ops;
mod port_types;
mod ports;

pub use ops::{Numeric, Operand, Split2, Split3, Split4, Vector};
pub use port_types::{
    Constant, Feed, Mat3, PortType, Texture2d, TextureCube, UnitVec3, Vec2, Vec3, Vec4, WgslType,
};
pub use ports::{IntoDefault, NodeSlot, ParamArg, ParamKind, TypedNode, Vec4Array};

use crate::graph::{Graph, NodeRef, Source, Subgraph};
use crate::node::Node;
use crate::signature::{AddressMode, Builtin, ColorSpace, MAX_LIGHTS, TextureDimension};
use crate::std_nodes::{Geometry, Texture, Uniform};
use crate::types::{ParamValue, Value, ValueType};
use std::cell::{Cell, RefCell};
use std::marker::PhantomData;
use std::sync::Arc;

/// Where a wire comes from: an output of a node of the builder's graph, or a builtin.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Origin {
    Output { node: NodeRef, port: &'static str },
    Builtin(Builtin),
}

/// A typed value of one [`MaterialBuilder`]'s graph: a node's output or a pipeline builtin.
/// Wires are `Copy`; combining them adds nodes to the builder they came from.
pub struct Wire<'m, T> {
    m: &'m MaterialBuilder,
    origin: Origin,
    ty: PhantomData<fn() -> T>,
}

impl<T> Clone for Wire<'_, T> {
    fn clone(&self) -> Self {
        *self
    }
}
impl<T> Copy for Wire<'_, T> {}

impl<T> std::fmt::Debug for Wire<'_, T> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self.origin {
            Origin::Output { node, port } => {
                let id = self.m.graph.borrow().node(node).id.clone();
                write!(f, "Wire({id}.{port})")
            }
            Origin::Builtin(b) => write!(f, "Wire(@{})", b.name()),
        }
    }
}

impl<'m, T: WgslType> Wire<'m, T> {
    fn new(m: &'m MaterialBuilder, origin: Origin) -> Self {
        Wire {
            m,
            origin,
            ty: PhantomData,
        }
    }
    /// The builder this wire belongs to.
    pub fn material(self) -> &'m MaterialBuilder {
        self.m
    }
    /// The graph source this wire stands for (for the string-port API).
    pub fn source(self) -> Source {
        match self.origin {
            Origin::Output { node, port } => Source::Output {
                node,
                port: Some(port.to_string()),
            },
            Origin::Builtin(b) => Source::Builtin(b),
        }
    }
    /// The node this wire is an output of (`None` for a builtin).
    pub fn node(self) -> Option<NodeRef> {
        match self.origin {
            Origin::Output { node, .. } => Some(node),
            Origin::Builtin(_) => None,
        }
    }
    /// Gives the node this wire comes out of the id `id` (errors and the reflection name it).
    /// A builtin has no node: name [`Wire::as_node`] instead.
    pub fn named(self, id: &str) -> Self {
        match self.origin {
            Origin::Output { node, .. } => self.m.rename(node, id),
            Origin::Builtin(b) => self.m.fail(FluentError::NamedBuiltin {
                id: id.to_string(),
                builtin: b.name(),
            }),
        }
        self
    }
    /// This builtin through a `geometry` node (which can be named); other wires as they are.
    pub fn as_node(self) -> Self {
        match self.origin {
            Origin::Builtin(b) => {
                let r = self
                    .m
                    .add_node("geometry", Arc::new(Geometry { attribute: b }));
                Wire::new(
                    self.m,
                    Origin::Output {
                        node: r,
                        port: "out",
                    },
                )
            }
            Origin::Output { .. } => self,
        }
    }
}

impl<'m> Wire<'m, Texture2d> {
    /// The texture's address mode (repeat by default).
    pub fn address(self, address: AddressMode) -> Self {
        self.m.set_address(self, address);
        self
    }
}
impl<'m> Wire<'m, TextureCube> {
    /// The texture's address mode (repeat by default).
    pub fn address(self, address: AddressMode) -> Self {
        self.m.set_address(self, address);
        self
    }
}

/// A mistake in a fluent composition that the Rust types cannot rule out.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum FluentError {
    #[error(
        "a wire of material `{from}` was connected into material `{into}`: wires belong to the MaterialBuilder that made them"
    )]
    ForeignWire { from: String, into: String },
    #[error(
        "`.named(\"{id}\")` on the builtin `@{builtin}`, which is no node: name `.as_node()` instead"
    )]
    NamedBuiltin { id: String, builtin: String },
    #[error("light {index} does not exist: the frame holds {max} lights")]
    NoSuchLight { index: u8, max: u8 },
    #[error("node `{id}` ({kind}): {message}")]
    Node {
        id: String,
        kind: String,
        message: String,
    },
    #[error("subgraph `{subgraph}` instance `{instance}`: {message}")]
    Subgraph {
        subgraph: String,
        instance: String,
        message: String,
    },
}

/// Builds one material [`Graph`] through typed wires (module docs). Share it by reference:
/// wires and node handles borrow it.
#[derive(Debug)]
pub struct MaterialBuilder {
    graph: RefCell<Graph>,
    errors: RefCell<Vec<FluentError>>,
    next_id: Cell<u32>,
}

impl MaterialBuilder {
    pub fn new(name: &str) -> Self {
        MaterialBuilder {
            graph: RefCell::new(Graph::new(name)),
            errors: RefCell::default(),
            next_id: Cell::new(1),
        }
    }

    /// The graph, or the first mistake recorded while composing it.
    pub fn finish(self) -> Result<Graph, FluentError> {
        match self.errors.into_inner().into_iter().next() {
            Some(e) => Err(e),
            None => Ok(self.graph.into_inner()),
        }
    }

    /// Every mistake recorded so far, in order.
    pub fn errors(&self) -> Vec<FluentError> {
        self.errors.borrow().clone()
    }

    /// A copy of the graph as built so far (string-port edits go on the graph [`finish`]
    /// returns).
    ///
    /// [`finish`]: MaterialBuilder::finish
    pub fn snapshot(&self) -> Graph {
        self.graph.borrow().clone()
    }

    /// Adds a node of a kind declared with [`node_ports!`](crate::node_ports) and returns its
    /// typed handle: input and parameter methods, outputs as fields.
    pub fn node<N: TypedNode>(&self, node: N) -> N::Handle<'_> {
        let r = self.add_node(node.kind(), Arc::new(node.clone()));
        N::handle(NodeSlot::new(self, r, node))
    }

    /// Declares the material output `name` (`"color"`: vec4, vec3 or f32).
    pub fn output<T: WgslType>(&self, name: &str, value: Wire<'_, T>) -> &Self {
        let source = self.own(value);
        self.graph.borrow_mut().output(name, source);
        self
    }

    /// Declares the `color` output.
    pub fn color<T: WgslType>(&self, value: Wire<'_, T>) -> &Self {
        self.output(crate::graph::COLOR_OUTPUT, value)
    }

    /// A run-time value of the material uniform block (a `uniform` node), its type from the
    /// constant: `m.uniform([0.8, 0.8, 0.8])` is a `Wire<Vec3>`.
    pub fn uniform<C: Constant>(&self, value: C) -> Wire<'_, C::Ty> {
        let ty = C::Ty::TYPE;
        // As the RON loader makes it: the kind's zero default, the value as an override.
        let zero = Value::zero(ty).map(|v| v.to_floats()).unwrap_or_default();
        let r = self.add_node("uniform", Arc::new(Uniform::new(ty, zero)));
        self.graph
            .borrow_mut()
            .set_param(r, "value", ParamValue(value.floats()));
        Wire::new(
            self,
            Origin::Output {
                node: r,
                port: "value",
            },
        )
    }

    /// A 2D texture binding and its sampler; `source` is a path relative to the material or a
    /// role the renderer fills (`@checker`, `@mesh.base_color` ...).
    pub fn texture_2d(&self, source: &str, color_space: ColorSpace) -> Wire<'_, Texture2d> {
        self.texture(source, TextureDimension::D2, color_space)
    }

    /// A cube texture binding and its sampler (`@environment`, `@irradiance`, `@specular` ...).
    pub fn texture_cube(&self, source: &str, color_space: ColorSpace) -> Wire<'_, TextureCube> {
        self.texture(source, TextureDimension::Cube, color_space)
    }

    fn texture<T: WgslType>(
        &self,
        source: &str,
        dimension: TextureDimension,
        color_space: ColorSpace,
    ) -> Wire<'_, T> {
        let node = Texture::new(source, dimension, color_space);
        let r = self.add_node("texture", Arc::new(node));
        Wire::new(
            self,
            Origin::Output {
                node: r,
                port: "texture",
            },
        )
    }

    fn set_address<T: WgslType>(&self, texture: Wire<'_, T>, address: AddressMode) {
        let Origin::Output { node, .. } = texture.origin else {
            return;
        };
        let mut g = self.graph.borrow_mut();
        let options = g.node(node).node.options();
        let text = |k: &str| match options.get(k) {
            Some(crate::OptionValue::Text(s)) => s.clone(),
            _ => String::new(),
        };
        let dimension = if text("dimension") == "cube" {
            TextureDimension::Cube
        } else {
            TextureDimension::D2
        };
        let color_space = if text("color_space") == "srgb" {
            ColorSpace::Srgb
        } else {
            ColorSpace::Linear
        };
        let mut t = Texture::new(&text("source"), dimension, color_space);
        t.0.address = address;
        g.nodes[node.index()].node = Arc::new(t);
    }

    /// Expands `subgraph` under `id` (inner node `n` becomes `id/n`), feeding its exposed
    /// inputs; read its outputs with [`Instance::output`].
    pub fn instance<'m>(
        &'m self,
        id: &str,
        subgraph: &Subgraph,
        inputs: &[(&str, Source)],
    ) -> Instance<'m> {
        let result = self.graph.borrow_mut().instance(id, subgraph, inputs);
        let outputs = match result {
            Ok(inst) => inst.outputs,
            Err(e) => {
                self.fail(FluentError::Subgraph {
                    subgraph: subgraph.name.clone(),
                    instance: id.to_string(),
                    message: e.to_string(),
                });
                vec![]
            }
        };
        Instance {
            m: self,
            id: id.to_string(),
            subgraph: subgraph.name.clone(),
            outputs,
        }
    }

    // Builtins, as wires (no node: the RON form `"@normal"`).

    /// World-space position.
    pub fn position(&self) -> Wire<'_, Vec3> {
        self.builtin(Builtin::POSITION)
    }
    /// World-space geometric normal, unit length.
    pub fn normal(&self) -> Wire<'_, Vec3> {
        self.builtin(Builtin::NORMAL)
    }
    /// World-space tangent, handedness in w.
    pub fn tangent(&self) -> Wire<'_, Vec4> {
        self.builtin(Builtin::TANGENT)
    }
    /// First texture coordinate set.
    pub fn uv0(&self) -> Wire<'_, Vec2> {
        self.builtin(Builtin::UV0)
    }
    /// Second texture coordinate set.
    pub fn uv1(&self) -> Wire<'_, Vec2> {
        self.builtin(Builtin::UV1)
    }
    /// Vertex color.
    pub fn vertex_color(&self) -> Wire<'_, Vec4> {
        self.builtin(Builtin::COLOR)
    }
    /// Per-vertex baked ambient occlusion.
    pub fn occlusion(&self) -> Wire<'_, f32> {
        self.builtin(Builtin::OCCLUSION)
    }
    /// Unit vector from the surface to the camera.
    pub fn view_dir(&self) -> Wire<'_, Vec3> {
        self.builtin(Builtin::ViewDir)
    }
    /// Camera position in world space.
    pub fn camera_position(&self) -> Wire<'_, Vec3> {
        self.builtin(Builtin::CameraPosition)
    }
    /// The world-to-view rotation.
    pub fn view_rotation(&self) -> Wire<'_, Mat3> {
        self.builtin(Builtin::ViewRotation)
    }
    /// Unit vector from the surface to light `index` (0..4).
    pub fn light_dir(&self, index: u8) -> Wire<'_, Vec3> {
        self.check_light(index);
        self.builtin(Builtin::LightDir(index.min(MAX_LIGHTS - 1)))
    }
    /// Color times intensity of light `index` (0..4).
    pub fn light_color(&self, index: u8) -> Wire<'_, Vec3> {
        self.check_light(index);
        self.builtin(Builtin::LightColor(index.min(MAX_LIGHTS - 1)))
    }

    fn check_light(&self, index: u8) {
        if index >= MAX_LIGHTS {
            self.fail(FluentError::NoSuchLight {
                index,
                max: MAX_LIGHTS,
            });
        }
    }

    fn builtin<T: WgslType>(&self, b: Builtin) -> Wire<'_, T> {
        debug_assert_eq!(b.ty(), T::TYPE);
        Wire::new(self, Origin::Builtin(b))
    }

    // Plumbing shared by the operators and the node handles.

    fn fail(&self, e: FluentError) {
        self.errors.borrow_mut().push(e);
    }

    /// Adds `node` under a fresh id `kind#n`.
    fn add_node(&self, kind: &str, node: Arc<dyn Node>) -> NodeRef {
        let mut g = self.graph.borrow_mut();
        let id = loop {
            let n = self.next_id.get();
            self.next_id.set(n + 1);
            let id = format!("{kind}#{n}");
            if g.find(&id).is_none() {
                break id;
            }
        };
        g.add_arc(&id, node)
    }

    fn rename(&self, node: NodeRef, id: &str) {
        self.graph.borrow_mut().rename(node, id);
    }

    /// The source of `wire`, which must come from this builder.
    fn own<T: WgslType>(&self, wire: Wire<'_, T>) -> Source {
        if !std::ptr::eq(wire.m, self) {
            self.fail(FluentError::ForeignWire {
                from: wire.m.graph.borrow().name.clone(),
                into: self.graph.borrow().name.clone(),
            });
        }
        wire.source()
    }

    /// A `math` node `op` of type `ty` over `inputs` (port, source).
    fn math<T: WgslType>(
        &self,
        op: &str,
        ty: ValueType,
        inputs: [(&str, Option<Source>); 3],
    ) -> Wire<'_, T> {
        let node = match crate::std_nodes::Math::new(op, ty) {
            Ok(n) => n,
            Err(e) => {
                // Unreachable through the typed operators, which only form valid ops.
                self.fail(FluentError::Node {
                    id: format!("math {op}"),
                    kind: "math".into(),
                    message: e.to_string(),
                });
                crate::std_nodes::Math {
                    op: crate::std_nodes::MathOp::Add,
                    ty: ValueType::Vec3,
                }
            }
        };
        let r = self.add_node("math", Arc::new(node));
        let mut g = self.graph.borrow_mut();
        for (port, source) in inputs {
            if let Some(s) = source {
                g.connect(s, r, port);
            }
        }
        drop(g);
        Wire::new(
            self,
            Origin::Output {
                node: r,
                port: "out",
            },
        )
    }

    fn std_node(&self, kind: &str, node: Arc<dyn Node>, inputs: &[(&str, Source)]) -> NodeRef {
        let r = self.add_node(kind, node);
        let mut g = self.graph.borrow_mut();
        for (port, source) in inputs {
            g.connect(source.clone(), r, port);
        }
        r
    }
}

/// An expanded subgraph's exposed outputs.
#[derive(Debug)]
pub struct Instance<'m> {
    m: &'m MaterialBuilder,
    id: String,
    subgraph: String,
    outputs: Vec<(String, Source)>,
}

impl<'m> Instance<'m> {
    /// The exposed output `name` as a wire of type `T`; a missing output or another type is
    /// recorded for [`MaterialBuilder::finish`].
    pub fn output<T: WgslType>(&self, name: &str) -> Wire<'m, T> {
        let found = self.outputs.iter().find(|(n, _)| n == name).map(|(_, s)| s);
        let origin = found.and_then(|s| {
            let g = self.m.graph.borrow();
            match s {
                Source::Output { node, port } => {
                    let sig = g.node(*node).node.signature();
                    let spec = match port {
                        Some(p) => sig.output(p),
                        None => sig.outputs.first(),
                    }?;
                    (spec.ty == T::TYPE).then_some(Origin::Output {
                        node: *node,
                        port: spec.name,
                    })
                }
                Source::Builtin(b) => (b.ty() == T::TYPE).then_some(Origin::Builtin(*b)),
                Source::Value(_) => None,
            }
        });
        match origin {
            Some(origin) => Wire::new(self.m, origin),
            None => {
                let known: Vec<&str> = self.outputs.iter().map(|(n, _)| n.as_str()).collect();
                self.m.fail(FluentError::Subgraph {
                    subgraph: self.subgraph.clone(),
                    instance: self.id.clone(),
                    message: format!(
                        "has no {} output `{name}` (its outputs: {})",
                        T::TYPE.name(),
                        known.join(", ")
                    ),
                });
                Wire::new(self.m, Origin::Builtin(Builtin::POSITION))
            }
        }
    }
}

#[cfg(test)]
mod tests;
