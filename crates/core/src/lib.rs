//! shadeloom-core: the shader-graph IR and compiler. Typed nodes (the [`Node`] trait, plug-ins
//! registered by name in a [`Registry`]) form a [`Graph`], built in Rust or loaded from a RON
//! material file ([`material`]); the linker ([`link`]) orders, prunes and type-checks it for a
//! scene; the emitter ([`emit`]) writes one WGSL module with a source map; naga parses and
//! validates it ([`compile()`]); [`back`] cross-compiles it to GLSL, HLSL, MSL and SPIR-V; the
//! [`Reflection`] says what to bind. Core knows no lighting technique.
//!
//! Compose in Rust with [`fluent`]: typed wires, operators and node handles, so a misspelt
//! port or a `vec2` into a `vec3` input does not compile (the techniques' constructors are in
//! `shadeloom_techniques::fluent`):
//!
//! ```
//! use shadeloom_core::fluent::MaterialBuilder;
//! use shadeloom_core::{SceneInfo, compile};
//! let m = MaterialBuilder::new("tint");
//! let tint = m.uniform([1.0, 0.5, 0.25]).named("tint");
//! m.color(tint * m.normal().dot(m.light_dir(0)).max(0.0));
//! let material = compile(&m.finish()?, &SceneInfo::default())?;
//! assert_eq!(material.reflection.uniform("tint.value").unwrap().offset, 0);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
//!
//! Graphs whose shape is known only at run time (node editors, loaders) use the string-port
//! API the fluent one writes through: [`Graph::add`], [`Graph::connect`] by port name,
//! [`Graph::set_param`]; the linker checks them when compiling.
//!
//! ```
//! use shadeloom_core::{Graph, Registry, SceneInfo, Options, compile};
//! let registry = Registry::with_std();
//! let mut g = Graph::new("tint");
//! let tint = g.add_arc("tint", registry.create("uniform", &Options::new().with("type", "vec3")).unwrap());
//! g.set_param(tint, "value", [1.0, 0.5, 0.25]);
//! g.output("color", tint);
//! let material = compile(&g, &SceneInfo::default()).unwrap();
//! assert!(material.wgsl.contains("@fragment"));
//! assert_eq!(material.reflection.uniform("tint.value").unwrap().offset, 0);
//! ```
#![forbid(unsafe_code)]
// Errors carry node ids and file locations for people; they are built once per failed compile,
// so their size is not worth boxing every variant for.
#![allow(clippy::result_large_err)]

pub mod back;
pub mod builder;
pub mod cache;
pub mod compile;
pub mod compiled;
pub mod declare;
pub mod emit;
pub mod error;
pub mod fluent;
pub mod frame;
pub mod graph;
pub mod heatmap;
pub mod host;
pub mod ident;
pub mod input;
pub mod inspect;
pub mod limits;
pub mod link;
pub mod locate;
pub mod location;
pub mod material;
pub mod node;
pub mod probe;
pub mod reflect;
pub mod registry;
pub mod sampler;
pub mod scene;
pub mod signature;
pub mod stats;
pub mod std_nodes;
pub mod suggest;
pub mod target;
pub mod types;
pub mod visualize;

pub use back::{ShaderFile, Target};
pub use builder::{Expr, Helper, NodeBuilder, Texture, Ty, Var, select};
pub use cache::PermutationCache;
pub use compile::{CompiledMaterial, compile, compile_for, compile_in};
pub use error::{CompileError, GraphError, NagaError, NagaSource, NodeAt};
pub use graph::{EnvironmentSource, Graph, Location, NodeRef, Source, Subgraph, SubgraphInstance};
pub use host::{Host, Hosts};
pub use limits::{Limit, LimitError, Limits};
pub use node::{Node, Specialized};
pub use reflect::Reflection;
pub use registry::Registry;
pub use sampler::{FilterMode, SamplerState, WrapMode};
pub use scene::{Diagnostic, DiagnosticKind, Scene, SpecializeContext};
pub use signature::{
    AddressMode, Attribute, Builtin, ColorSpace, InputDefault, InputSpec, OptionError, OptionValue,
    Options, OutputSpec, ParamDomain, ParamSpec, ResourceSpec, SceneFeed, SceneInfo, Signature,
    Stage, TextureDesc, TextureDimension,
};
pub use types::{ParamType, ParamValue, Value, ValueType};

#[cfg(test)]
mod tests;
