//! naga-style snapshots: every material compiled for every [`Target`] into
//! `tests/out/<target name>/<material>.<ext>`, and its reflection into
//! `tests/out/reflection/<material>.json`.
//!
//! The inputs are the example materials, read where they live (`examples/materials/*.ron`)
//! rather than copied to `tests/in/`: the examples are what the README, the CLI and the showcase
//! use, and a copy would let the pinned output drift from them unnoticed. `tests/in/*.ron` holds
//! the inputs that exist only for the snapshots (a `// scene:` line picks the mesh attributes,
//! see [`super::scene_for`]).
//!
//! Each file holds exactly the bytes `shadeloom compile --target <name> --reflect` writes,
//! except SPIR-V, which is stored as `spirv-dis --no-header` text (`.spvasm`) so that a review
//! can read it; the header is left out because it names the generator's version. GLSL comes as
//! one file per stage, `<material>.vert` / `.frag`, which glslangValidator reads as they are.

use super::snapshot_tree::{self, Tree};
use super::{example_materials, scene_for, tool};
use shadeloom_core::back::{self, ShaderContents, Target};
use shadeloom_core::compile;
use shadeloom_core::material::load_str;
use std::path::{Path, PathBuf};

const REFLECTION_DIR: &str = "reflection";

/// Example materials and the snapshot-only ones from `tests/in/`, by name.
fn inputs() -> Vec<(String, PathBuf)> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/in");
    let mut files = example_materials();
    let mut own: Vec<PathBuf> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "ron"))
        .collect();
    own.sort();
    files.extend(own);
    let named: Vec<(String, PathBuf)> = files
        .into_iter()
        .map(|p| (p.file_stem().unwrap().to_string_lossy().into_owned(), p))
        .collect();
    for (i, (name, path)) in named.iter().enumerate() {
        if let Some((_, other)) = named[..i].iter().find(|(n, _)| n == name) {
            panic!(
                "{} and {} would write the same snapshots",
                other.display(),
                path.display()
            );
        }
    }
    named
}

/// SPIR-V words as `spirv-dis` text.
fn disassemble(words: &[u32], scratch: &Path) -> String {
    let bin = scratch.with_extension("spv");
    std::fs::write(&bin, ShaderContents::SpirV(words.to_vec()).as_bytes()).unwrap();
    let out = tool("spirv-dis")
        .expect("checked before")
        .args(["--no-header", "--no-color"])
        .arg(&bin)
        .output()
        .expect("run spirv-dis");
    assert!(
        out.status.success(),
        "spirv-dis {}: {}",
        bin.display(),
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout).expect("spirv-dis prints text")
}

#[test]
fn snapshots_of_every_material_for_every_target() {
    // Without spirv-dis (outside CI: `tool` fails under CI=true) the SPIR-V folder is left
    // unchecked, not reported as missing.
    let with_spirv = tool("spirv-dis").is_some();
    let scratch = std::env::temp_dir().join(format!("shadeloom-snapshots-{}", std::process::id()));
    std::fs::create_dir_all(&scratch).unwrap();
    let registry = shadeloom_techniques::registry();
    let mut tree = Tree::new();
    let mut dirs: Vec<&str> = vec![REFLECTION_DIR];
    let targets: Vec<Target> = Target::ALL
        .into_iter()
        .filter(|t| with_spirv || *t != Target::SpirV)
        .collect();
    dirs.extend(targets.iter().map(|t| t.name()));
    let inputs = inputs();
    for (name, path) in &inputs {
        let text = std::fs::read_to_string(path).unwrap();
        let file = path
            .strip_prefix(env!("CARGO_MANIFEST_DIR"))
            .unwrap_or(path);
        let graph = load_str(&text, &file.display().to_string(), &registry)
            .unwrap_or_else(|e| panic!("{e}"));
        let material = compile(&graph, &scene_for(&text))
            .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        tree.insert(
            Path::new(REFLECTION_DIR).join(format!("{name}.json")),
            material.reflection.to_json().into_bytes(),
        );
        for &target in &targets {
            let files = back::write(&material, target)
                .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
            for file in files {
                let (ext, bytes) = match &file.contents {
                    ShaderContents::Text(_) => (file.extension, file.contents.as_bytes()),
                    ShaderContents::SpirV(words) => (
                        "spvasm",
                        disassemble(words, &scratch.join(name)).into_bytes(),
                    ),
                };
                let rel = Path::new(target.name()).join(format!("{name}.{ext}"));
                assert!(
                    tree.insert(rel.clone(), bytes).is_none(),
                    "{} written twice",
                    rel.display()
                );
            }
        }
    }
    // Every target wrote something for every material (GLSL two files each).
    for target in &targets {
        let n = tree.keys().filter(|p| p.starts_with(target.name())).count();
        assert!(n >= inputs.len(), "{}: only {n} files", target.name());
    }
    println!("{} snapshot files in {dirs:?}", tree.len());
    snapshot_tree::check(&dirs, &tree);
}
