//! The fluent API against the RON files: every example material has a twin composed in Rust
//! (`twins.rs`) that compiles to byte-identical WGSL and an equal reflection, for a mesh with
//! every attribute and for one with only normals and uv0; saved to RON and loaded back it
//! compiles to the same bytes again. The compile-fail tests (`compile_fail/`) show the
//! mistakes rustc catches.

use shadeloom_core::material::{load_file, load_str, save_str};
use shadeloom_core::{Attribute, CompiledMaterial, Graph, SceneInfo, compile};
use std::path::Path;

mod twins;

fn examples_dir() -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/materials")
}

fn scenes() -> [SceneInfo; 2] {
    [
        SceneInfo::default(),
        SceneInfo {
            attributes: vec![Attribute::Normal, Attribute::Uv0],
        },
    ]
}

/// Asserts equal text, naming the first line that differs.
fn same_text(what: &str, ron: &str, rust: &str) {
    if ron != rust {
        let line = ron.lines().zip(rust.lines()).position(|(a, b)| a != b);
        let shown = |t: &str| {
            line.and_then(|i| t.lines().nth(i))
                .unwrap_or("(length)")
                .to_string()
        };
        panic!(
            "{what} differs at line {}: RON `{}`, Rust `{}`",
            line.map_or(0, |i| i + 1),
            shown(ron),
            shown(rust)
        );
    }
}

fn same(what: &str, ron: &CompiledMaterial, rust: &CompiledMaterial) {
    same_text(&format!("{what}: WGSL"), &ron.wgsl, &rust.wgsl);
    let json = |m: &CompiledMaterial| m.reflection.to_json();
    same_text(&format!("{what}: reflection"), &json(ron), &json(rust));
}

fn twin(name: &str) -> Graph {
    let (_, make) = twins::TWINS
        .iter()
        .find(|(n, _)| *n == name)
        .unwrap_or_else(|| panic!("`{name}.ron` has no fluent twin in tests/fluent/twins.rs"));
    make().unwrap_or_else(|e| panic!("{name}: {e}"))
}

#[test]
fn every_example_material_has_a_fluent_twin() {
    let mut stems: Vec<String> = std::fs::read_dir(examples_dir())
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "ron"))
        .map(|p| p.file_stem().unwrap().to_string_lossy().into_owned())
        .collect();
    stems.sort();
    let twins: Vec<&str> = twins::TWINS.iter().map(|(n, _)| *n).collect();
    assert_eq!(stems, twins);
}

#[test]
fn fluent_twins_compile_to_the_bytes_of_their_ron_files() {
    let registry = shadeloom_techniques::registry();
    for (name, _) in twins::TWINS {
        let path = examples_dir().join(format!("{name}.ron"));
        let ron = load_file(&path, &registry).unwrap_or_else(|e| panic!("{e}"));
        let fluent = twin(name);
        for scene in scenes() {
            let what = format!("{name} for {:?}", scene.attributes);
            match compile(&ron, &scene) {
                Ok(from_ron) => {
                    let from_rust = compile(&fluent, &scene)
                        .unwrap_or_else(|e| panic!("{what}: the twin fails: {e}"));
                    same(&what, &from_ron, &from_rust);
                }
                // A material this mesh cannot carry (brick_wall needs tangents) fails both ways.
                Err(_) => assert!(compile(&fluent, &scene).is_err(), "{what}"),
            }
        }
    }
}

#[test]
fn fluent_twins_round_trip_through_ron() {
    let registry = shadeloom_techniques::registry();
    for (name, _) in twins::TWINS {
        let fluent = twin(name);
        let text = save_str(&fluent);
        let loaded = load_str(&text, &format!("{name} (saved)"), &registry)
            .unwrap_or_else(|e| panic!("{name}: {e}\n{text}"));
        assert_eq!(save_str(&loaded), text, "{name}: save is not stable");
        let scene = SceneInfo::default();
        same(
            name,
            &compile(&fluent, &scene).unwrap(),
            &compile(&loaded, &scene).unwrap(),
        );
    }
}
