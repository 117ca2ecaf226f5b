//! The example materials every cross-crate test binary works through, found once (each test
//! binary includes this file with `#[path]`).

use std::path::{Path, PathBuf};

/// `examples/materials/*.ron`, sorted; never empty.
pub fn example_materials() -> Vec<PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/materials");
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "ron"))
        .collect();
    files.sort();
    assert!(
        !files.is_empty(),
        "no example materials in {}",
        dir.display()
    );
    files
}
