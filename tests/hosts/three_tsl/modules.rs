//! The `three-tsl` modules as files: the checked-in snapshots, and the located error for an
//! output three's node materials have no slot for.

use crate::hosts::{compile_with, example_materials, stem};
use shadeloom_core::back::{self, Target};
use std::path::Path;

use crate::materials::snapshot_tree;

/// The modules under `tests/out/three-tsl/`: every example material, the slot example and the
/// oracle's slot material, byte for byte (`SHADELOOM_BLESS=1` rewrites them). They are checked
/// by running, not by reading: the tests above render the same bytes in three.js on both
/// backends.
#[test]
fn three_tsl_modules_are_the_checked_in_snapshots() {
    let dir = "three-tsl";
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut inputs = example_materials();
    inputs.push(root.join("examples/slots/brick_wall_lit.ron"));
    inputs.push(root.join("tests/hosts/three/normal_slot.ron"));
    let mut tree = snapshot_tree::Tree::new();
    for path in &inputs {
        let m = compile_with(path, "three-tsl");
        let files = back::write(&m, Target::Wgsl).unwrap();
        assert_eq!(files.len(), 1, "{}: one module", path.display());
        let js = files[0].contents.text().unwrap();
        assert!(
            js.contains("export function createNodeMaterial(THREE, TSL"),
            "{js:.200}"
        );
        assert!(
            js.contains("export function createSlots(THREE, TSL"),
            "{js:.200}"
        );
        tree.insert(
            Path::new(dir).join(format!("{}.js", stem(path))),
            files[0].contents.as_bytes(),
        );
    }
    snapshot_tree::check(&[dir], &tree);
}

/// An output three's node materials have no slot for is an error naming the node that feeds
/// it, at its RON position, raised while emitting.
#[test]
fn three_tsl_outputs_without_a_slot_are_located_errors() {
    use shadeloom_core::error::{CompileError, GraphError};
    let registry = shadeloom::registry();
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/slots/brick_wall_lit.ron");
    let text = std::fs::read_to_string(&path).unwrap().replace(
        "outputs: { \"uv\": (\"pom\", \"uv\")",
        "outputs: { \"parallax\": (\"pom\", \"uv\")",
    );
    let graph = shadeloom_core::material::load_str(&text, "parallax.ron", &registry).unwrap();
    let host = shadeloom_core::Hosts::with_std().get("three-tsl").unwrap();
    let e = shadeloom_core::compile_for(&graph, &shadeloom_core::SceneInfo::default(), host)
        .expect_err("`parallax` has no slot");
    let CompileError::Graph(GraphError::BadNode { node, message }) = &e else {
        panic!("{e}")
    };
    assert_eq!(node.id, "pom", "{e}");
    assert!(node.location.is_some(), "{e}: the node's RON position");
    assert!(
        message.contains("material output `parallax`") && message.contains("no slot"),
        "{e}"
    );
}
