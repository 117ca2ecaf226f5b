//! Scene-driven specialization (issue 10, part 1): scene files and their located errors, every
//! fold shrinking the code and the reflection as expected (counted from naga's module with
//! core's `inspect`, not from text), specialized materials valid for every target, the
//! permutation cache, the error-budget selection over the checked-in variant table, and on the
//! GPU the folded material rendering as the unspecialized one where the folded part had no
//! effect (with controls showing the comparison catches a fold that did matter).

mod budget;
mod folds;
mod render;

use shadeloom_core::reflect::BindingKind;
use shadeloom_core::scene::{self, Scene};
use shadeloom_core::{CompiledMaterial, Graph, Limits, Target, compile_in, host};
use std::path::{Path, PathBuf};

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

fn material(name: &str) -> Graph {
    let path = root().join("examples/materials").join(name);
    shadeloom_core::material::load_file(&path, &shadeloom_techniques::registry())
        .unwrap_or_else(|e| panic!("{name}: {e}"))
}

fn scene(text: &str) -> Scene {
    scene::load_str(text, "test.ron", &Limits::default()).unwrap_or_else(|e| panic!("{e}"))
}

fn scene_file(name: &str) -> Scene {
    scene::load_file(
        &root().join("examples/scenes").join(name),
        &Limits::default(),
    )
    .unwrap_or_else(|e| panic!("{name}: {e}"))
}

fn compile(g: &Graph, s: &Scene) -> CompiledMaterial {
    compile_in(g, s, host::standalone()).unwrap_or_else(|e| panic!("{}: {e}", g.name))
}

/// Writes `m` for every target its host writes (naga's back ends validate on the way).
fn every_target(m: &CompiledMaterial) {
    for t in m.host.targets() {
        shadeloom_core::back::write(m, *t).unwrap_or_else(|e| panic!("{} {t:?}: {e}", m.name));
    }
    assert!(m.host.targets().contains(&Target::SpirV));
}

fn texture_bindings(m: &CompiledMaterial) -> usize {
    m.reflection
        .bindings
        .iter()
        .filter(|b| matches!(b.kind, BindingKind::Texture { .. }))
        .count()
}

fn uniform_names(m: &CompiledMaterial) -> Vec<String> {
    m.reflection
        .uniforms
        .iter()
        .map(|u| u.name.clone())
        .collect()
}

/// The diagnostics of `kind` naming node `id`.
fn notes<'a>(
    m: &'a CompiledMaterial,
    id: &str,
    kind: shadeloom_core::DiagnosticKind,
) -> Vec<&'a shadeloom_core::Diagnostic> {
    m.diagnostics
        .iter()
        .filter(|d| d.kind == kind && d.node.as_ref().is_some_and(|n| n.id == id))
        .collect()
}

fn example_scenes() -> Vec<PathBuf> {
    let mut v: Vec<PathBuf> = std::fs::read_dir(root().join("examples/scenes"))
        .expect("examples/scenes")
        .map(|e| e.expect("entry").path())
        .filter(|p| p.extension().is_some_and(|e| e == "ron"))
        .collect();
    v.sort();
    v
}
