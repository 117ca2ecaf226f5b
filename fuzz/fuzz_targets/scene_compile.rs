//! Scene files on arbitrary text, then every example material specialized to whatever loads:
//! never a panic, a hang or an unbounded allocation; a scene that loads either compiles each
//! material for every target or fails with an error (folds, fallbacks and constant
//! parameters on scenes no test wrote).
#![no_main]

use libfuzzer_sys::fuzz_target;
use shadeloom_core::back::{self, Target};
use std::sync::OnceLock;

/// The example materials, read once (the fuzzer runs from the repository).
fn materials() -> &'static [shadeloom_core::Graph] {
    static GRAPHS: OnceLock<Vec<shadeloom_core::Graph>> = OnceLock::new();
    GRAPHS.get_or_init(|| {
        let registry = shadeloom_techniques::registry();
        let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../examples/materials");
        let mut paths: Vec<_> = std::fs::read_dir(dir)
            .expect("examples/materials")
            .filter_map(|e| e.ok().map(|e| e.path()))
            .filter(|p| p.extension().is_some_and(|x| x == "ron"))
            .collect();
        paths.sort();
        paths
            .iter()
            .map(|p| shadeloom_core::material::load_file(p, &registry).expect("example loads"))
            .collect()
    })
}

fuzz_target!(|data: &[u8]| {
    let Some((&pick, text)) = data.split_first() else {
        return;
    };
    let Ok(text) = std::str::from_utf8(text) else {
        return;
    };
    let limits = shadeloom_core::Limits::default();
    let Ok(scene) = shadeloom_core::scene::load_str(text, "fuzz.scene.ron", &limits) else {
        return;
    };
    let graphs = materials();
    let graph = &graphs[pick as usize % graphs.len()];
    let host = shadeloom_core::host::standalone();
    if let Ok(material) = shadeloom_core::compile_in(graph, &scene, host) {
        for target in Target::ALL {
            let _ = back::write(&material, target);
        }
    }
});
