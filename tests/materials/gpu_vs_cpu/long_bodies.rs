//! Long bodies are written as functions of a few hundred statements (core's `builder::split`)
//! so that naga's per-function costs stay linear in the graph. These tests check that the cut
//! changes nothing a material computes: a chain of adds long enough to be split renders the
//! sum the CPU computes, in both shapes the module can take, and a reference that leaves out
//! one part's worth of adds is rejected.

use super::*;
use shadeloom_core::std_nodes::{Geometry, Math};
use shadeloom_core::{Builtin, Hosts, compile_for};

/// Adds in the chain: over core's split threshold several times, so the body has parts.
const LENGTH: usize = 3000;
const STEP: [f32; 3] = [1e-3, -2e-3, 5e-4];

fn chain(length: usize) -> Graph {
    let mut g = Graph::new("long chain");
    let mut prev = g.add(
        "c0",
        Geometry {
            attribute: Builtin::NORMAL,
        },
    );
    for i in 1..length {
        let add = g.add(&format!("c{i}"), Math::new("add", ValueType::Vec3).unwrap());
        g.connect(prev, add, "a")
            .connect(Value::Vec3(STEP), add, "b");
        prev = add;
    }
    g.output("color", prev);
    g
}

/// The chain's value for normal `n`, added in the shader's order in f32.
fn reference(n: Vec3, adds: usize) -> Vec4 {
    let step = Vec3::from_array(STEP);
    (0..adds).fold(n, |v, _| v + step).extend(1.0)
}

#[test]
fn a_split_body_compiles_in_parts_for_every_shape() {
    let g = chain(LENGTH);
    let standalone = compile(&g, &SceneInfo::default()).unwrap();
    let parts = standalone.module.functions.len();
    assert!(
        parts >= LENGTH / 300,
        "{parts} functions for a {LENGTH}-node body: it was not split"
    );
    assert!(
        standalone
            .wgsl
            .contains("fn fs_main_part0(fragment: Varyings)")
    );
    // The function host: each part takes the output function's parameters.
    let function = compile_for(
        &g,
        &SceneInfo::default(),
        Hosts::with_std().get("function").unwrap(),
    )
    .unwrap();
    assert!(function.wgsl.contains("fn shadeloom_color_part0("));
    // A short chain stays one function (every example material is short).
    let short = compile(&chain(50), &SceneInfo::default()).unwrap();
    assert!(short.module.functions.is_empty(), "{}", short.wgsl);
}

#[test]
fn a_split_body_renders_what_the_whole_chain_computes() {
    let Some(r) = test_renderer() else { return };
    let mut res = TextureResources::new(".");
    let h = Harness::new(&r, tilted_scene(32)).unwrap();
    let compiled = compile(&chain(LENGTH), &SceneInfo::default()).unwrap();
    let m = GpuMaterial::from_compiled(&r, &compiled, &mut res).unwrap();
    case("long chain (split body)", &h, &m, LDR, |p| {
        Some(reference(p.normal, LENGTH - 1))
    });
    // 256 adds fewer (a few parts): 0.26 off in x, far outside the bound.
    let missing_part = measure(&h, &m, LDR, |p| Some(reference(p.normal, LENGTH - 1 - 256)));
    rejected("long chain missing a part", &missing_part, LDR);
}
