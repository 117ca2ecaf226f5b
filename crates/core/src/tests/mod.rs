//! Core's tests, with only core's generic nodes and nodes defined here (as a third-party crate
//! would define them).

mod errors;
mod linker;
mod ron_format;

use crate::fluent::TypedNode;
use crate::*;
use std::sync::Arc;

pub(crate) fn std_node(kind: &str, options: &[(&str, &str)]) -> Arc<dyn Node> {
    let registry = Registry::with_std();
    let mut o = Options::new();
    for (k, v) in options {
        o = o.with(k, *v);
    }
    registry.create(kind, &o).unwrap_or_else(|e| panic!("{e}"))
}

pub(crate) fn compile_ok(g: &Graph) -> CompiledMaterial {
    compile(g, &SceneInfo::default()).unwrap_or_else(|e| panic!("{e}"))
}

/// A node as a third-party crate writes one: a vertex-stage "wave" displacement signal. Its
/// ports are declared once ([`node_ports!`]), which gives both its signature and its typed
/// handle (`m.node(Wave { vertex: true }).p(m.position()).frequency(5.0).out`).
#[derive(Debug, Clone)]
pub(crate) struct Wave {
    pub vertex: bool,
}

crate::node_ports! {
    /// [`Wave`]'s typed handle.
    pub(crate) struct WaveNode for Wave as |_wave| {
        inputs {
            p: fluent::Vec3 = Builtin::POSITION;
        }
        outputs {
            out: f32;
        }
        params {
            frequency: f32 = 3.0;
        }
    }
}

impl Node for Wave {
    fn kind(&self) -> &str {
        "test-wave"
    }
    fn options(&self) -> Options {
        Options::new().with("vertex", self.vertex)
    }
    fn signature(&self) -> Signature {
        fluent::TypedNode::declared_signature(self)
    }
    fn stage(&self) -> Stage {
        if self.vertex {
            Stage::Vertex
        } else {
            Stage::Fragment
        }
    }
    fn emit(&self, b: &mut NodeBuilder<'_>) {
        let p = b.input(Self::INPUTS.p);
        let f = b.param(Self::PARAMS.frequency);
        let wave = b.call(&WAVE, &[p, f]);
        b.output(Self::OUTPUTS.out, wave);
    }
}

/// A module-scope helper, as a third-party node may declare one.
pub(crate) const WAVE: Helper = Helper::new(
    "sl_test_wave",
    "fn sl_test_wave(p: vec3<f32>, f: f32) -> f32 {\n    return 0.5 + 0.5 * sin(f * p.x) * sin(f * p.z);\n}\n",
);

pub(crate) fn registry_with_wave() -> Registry {
    let mut r = Registry::with_std();
    r.register("test-wave", "A test wave pattern.", |o| {
        o.expect_only(&["vertex"])?;
        Ok(Arc::new(Wave {
            vertex: o.flag("vertex", false)?,
        }) as Arc<dyn Node>)
    });
    r
}

/// The expressions of `stage`'s entry point (its own body, not the helpers it calls) that
/// `pred` accepts, read from the validated naga module: structural asserts that a renamed
/// local or a reformatted line cannot pass or fail by accident.
pub(crate) fn entry_expressions(
    m: &CompiledMaterial,
    stage: naga::ShaderStage,
    pred: impl Fn(&dyn Fn(naga::Handle<naga::Expression>) -> naga::TypeInner, &naga::Expression) -> bool,
) -> usize {
    m.module
        .entry_points
        .iter()
        .enumerate()
        .filter(|(_, e)| e.stage == stage)
        .map(|(k, e)| {
            let info = m.info.get_entry_point(k);
            let ty =
                |h: naga::Handle<naga::Expression>| info[h].ty.inner_with(&m.module.types).clone();
            e.function
                .expressions
                .iter()
                .filter(|(_, x)| pred(&ty, x))
                .count()
        })
        .sum()
}

/// The location-bound arguments (struct members included) of `stage`'s entry point.
pub(crate) fn entry_locations(m: &CompiledMaterial, stage: naga::ShaderStage) -> usize {
    let is_location = |b: &Option<naga::Binding>| matches!(b, Some(naga::Binding::Location { .. }));
    m.module
        .entry_points
        .iter()
        .filter(|e| e.stage == stage)
        .flat_map(|e| &e.function.arguments)
        .map(|a| match &m.module.types[a.ty].inner {
            naga::TypeInner::Struct { members, .. } => {
                members.iter().filter(|s| is_location(&s.binding)).count()
            }
            _ => usize::from(is_location(&a.binding)),
        })
        .sum()
}
