//! Core's tests, with only core's generic nodes and nodes defined here (as a third-party crate
//! would define them).

mod errors;
mod linker;
mod ron_format;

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
            p: fluent::Vec3 = Builtin::Position;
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
        let p = b.input("p");
        let f = b.param("frequency");
        let wave = b.call(&WAVE, &[p, f]);
        b.output("out", wave);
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
