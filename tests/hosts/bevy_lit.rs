//! The `bevy-lit` host: slot materials (examples/slots/) as MaterialExtensions of Bevy 0.20's
//! StandardMaterial, composed with the real bevy_pbr 0.20.1 (as tests/hosts/bevy.rs does) and
//! validated in naga; the reflection's slots; and the errors for outputs Bevy has no slot
//! for, and for drawing a slot material without a `color`.

use super::bevy::{
    bevy_defs, bevy_packages, check_binding, check_generated, compose, compose_tool, rust_bindings,
    texts, validate,
};
use super::{compile_with, stem};
use shadeloom_core::host::bevy as bevy_host;
use shadeloom_core::host::bevy_lit::{EXTENSION_BINDING_BASE, extension_layout};
use shadeloom_core::{CompileError, GraphError};
use std::path::{Path, PathBuf};

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

/// The example slot materials and those the Bevy plugin's render check draws
/// (crates/shadeloom-bevy/tests/lit/, but for `unlit_color.ron`, which must fail there, and
/// `hdr_color.ron`, a standalone material).
fn slot_materials() -> Vec<PathBuf> {
    let mut paths: Vec<PathBuf> = ["examples/slots", "crates/shadeloom-bevy/tests/lit"]
        .iter()
        .flat_map(|dir| std::fs::read_dir(root().join(dir)).unwrap())
        .map(|e| e.unwrap().path())
        // Not slot materials: a `color` output each (the plugin's load error and tone-mapping
        // tests).
        .filter(|p| {
            p.extension().is_some_and(|e| e == "ron")
                && !p.ends_with("unlit_color.ron")
                && !p.ends_with("hdr_color.ron")
        })
        .collect();
    paths.sort();
    paths
}

/// The `.wesl` and the `.rs` (the graph's own `MaterialExtension`), the two files bevy-lit
/// writes.
fn wesl_and_rust(m: &shadeloom_core::CompiledMaterial) -> (String, String) {
    let files = shadeloom_core::back::write(m, shadeloom_core::back::Target::Wgsl).unwrap();
    let exts: Vec<&str> = files.iter().map(|f| f.extension).collect();
    assert_eq!(exts, ["wesl", "rs"], "bevy-lit's files");
    texts(m)
}

/// The slot material's outputs and what each feeds, as the reflection says.
#[test]
fn bevy_lit_reflection_names_each_outputs_slot() {
    let m = compile_with(
        &root().join("examples/slots/brick_wall_lit.ron"),
        "bevy-lit",
    );
    let slots: Vec<(&str, &str)> = m
        .reflection
        .slots
        .iter()
        .map(|s| (s.output.as_str(), s.feeds))
        .collect();
    assert_eq!(
        slots,
        [
            ("normal", "PbrInput.N"),
            ("uv", "VertexOutput.uv (every StandardMaterial texture)")
        ]
    );
    // The material's own bindings sit from 100 up in Bevy's material group, in the
    // extension's fixed layout: the block at 100, texture k and its sampler at 101 + 2k.
    let names = &m.reflection.targets[0];
    for b in &names.bindings {
        assert_eq!(b.set, Some(bevy_host::MATERIAL_BIND_GROUP));
    }
    let mut slots: Vec<(u32, &str)> = names
        .bindings
        .iter()
        .map(|b| (b.slot.unwrap(), b.name.as_deref().unwrap()))
        .collect();
    slots.sort();
    assert_eq!(
        slots,
        [
            (100, "material"),
            (101, "t0"),
            (102, "t0_sampler"),
            (103, "t1"),
            (104, "t1_sampler")
        ]
    );
}

/// A material output Bevy's PbrInput has no slot for is an error naming the node that feeds
/// it, at its RON position; a slot material drawn by a host that needs `color` says so, at
/// the outputs' position.
#[test]
fn outputs_without_a_slot_and_slot_materials_without_color_are_located_errors() {
    let registry = shadeloom::registry();
    let load = |path: &PathBuf| {
        shadeloom_core::material::load_str(
            &std::fs::read_to_string(path).unwrap(),
            &path.display().to_string(),
            &registry,
        )
        .unwrap()
    };
    let hosts = shadeloom_core::Hosts::with_std();
    let scene = shadeloom_core::SceneInfo::default();
    let brick_wall = root().join("examples/materials/brick_wall.ron");
    let e = shadeloom_core::compile_for(&load(&brick_wall), &scene, hosts.get("bevy-lit").unwrap())
        .expect_err("brick_wall's `color` has no slot");
    let CompileError::Graph(GraphError::BadNode { node, message }) = &e else {
        panic!("{e}")
    };
    assert_eq!(node.id, "lit", "{e}");
    assert!(node.location.is_some(), "{e}: the node's RON position");
    assert!(
        message.contains("material output `color`") && message.contains("no slot"),
        "{e}"
    );

    let lit = root().join("examples/slots/brick_wall_lit.ron");
    let e = shadeloom_core::compile_for(&load(&lit), &scene, hosts.get("standalone").unwrap())
        .expect_err("the standalone host draws `color`");
    let CompileError::Graph(GraphError::MissingColorOutput { known, .. }) = &e else {
        panic!("{e}")
    };
    assert_eq!(known, "normal, uv");
    let at = e.location().expect("the outputs' RON position");
    let text = std::fs::read_to_string(&lit).unwrap();
    let line = text.lines().nth(at.line - 1).unwrap();
    assert!(line.trim_start().starts_with("outputs:"), "{at:?}: {line}");
}

/// Every slot material's extension shader composes with bevy_pbr 0.20.1 and validates: the
/// `fragment` entry point, the material's bindings at group 3 from binding 100 with the
/// layout's kinds, next to the StandardMaterial's. Control: on a mesh without UVs the `uv`
/// slot has nothing to write to, and composition or validation fails naming `uv`.
#[test]
fn bevy_lit_shaders_compose_with_bevy_pbr() {
    let Some(packages) = bevy_packages() else {
        return;
    };
    let Some(tool) = compose_tool() else { return };
    let pbr = &packages["bevy_pbr"];
    let mut composed = 0;
    for path in slot_materials() {
        let name = stem(&path);
        let m = compile_with(&path, "bevy-lit");
        let (wesl, rust) = wesl_and_rust(&m);
        let vertex_defs = bevy_host::shader_defs(&m).unwrap();
        let defs = bevy_defs(pbr, &vertex_defs);
        let wgsl = compose(&tool, &packages, &name, &wesl, &defs)
            .unwrap_or_else(|e| panic!("{name}: composing failed:\n{e}\n{wesl}"));
        let module = validate(&wgsl).unwrap_or_else(|e| panic!("{name}: naga:\n{e}"));
        let entry = module
            .entry_points
            .iter()
            .find(|e| e.name == bevy_host::FRAGMENT_ENTRY)
            .unwrap_or_else(|| panic!("{name}: no `fragment` entry point"));
        assert_eq!(entry.stage, naga::ShaderStage::Fragment);
        // Bevy's PBR lighting is in the module: the StandardMaterial's bindings are there.
        let group = bevy_host::MATERIAL_BIND_GROUP;
        let below = module
            .global_variables
            .iter()
            .filter(|(_, g)| {
                g.binding
                    .is_some_and(|b| b.group == group && b.binding < EXTENSION_BINDING_BASE)
            })
            .count();
        assert!(
            below > 0,
            "{name}: no StandardMaterial binding in group {group}"
        );
        let layout = extension_layout(&m).unwrap();
        assert!(!layout.is_empty());
        for b in &layout {
            let want = b.binding;
            let (_, var) = module
                .global_variables
                .iter()
                .find(|(_, g)| {
                    g.binding
                        .is_some_and(|rb| rb.group == group && rb.binding == want)
                })
                .unwrap_or_else(|| panic!("{name}: nothing at group {group} binding {want}"));
            check_binding(&module, var, b, m.reflection.uniform_size)
                .unwrap_or_else(|e| panic!("{name}: {e}"));
        }
        // The generated extension type declares exactly the shader's bindings.
        let mut expected: Vec<u32> = layout.iter().map(|b| b.binding).collect();
        expected.sort();
        assert_eq!(
            rust_bindings(&rust),
            expected,
            "{name}: the Rust struct's bindings"
        );
        assert!(
            rust.contains("impl MaterialExtension for "),
            "{name}: {rust}"
        );
        composed += 1;

        let no_uvs: Vec<&str> = vertex_defs
            .iter()
            .copied()
            .filter(|d| *d != "VERTEX_UVS_A")
            .collect();
        assert_ne!(no_uvs, vertex_defs, "{name} reads the mesh's UV");
        let e = compose(&tool, &packages, &name, &wesl, &bevy_defs(pbr, &no_uvs))
            .and_then(|wgsl| validate(&wgsl).map(|_| ()))
            .expect_err("uv read from a mesh without UVs");
        assert!(e.contains("uv"), "{e}");
    }
    assert!(composed >= 1, "no slot material composed");
}

/// The extension's bind group has one fixed layout for every graph (2D texture slots from
/// binding 101): a cube texture has no slot, and the error names the texture's node, at its
/// RON position.
#[test]
fn a_texture_the_extension_has_no_slot_for_is_an_error_naming_it() {
    let registry = shadeloom::registry();
    let text = r#"Material(
        name: "cube emissive",
        textures: { "sky": (source: "@environment", dimension: "cube", color_space: "linear") },
        nodes: {
            "glow": (kind: "env-lookup", options: { "mapping": "cube", "direction": "normal" },
                     inputs: { "map": "sky" }),
        },
        outputs: { "emissive": ("glow", "color") },
    )"#;
    let graph = shadeloom_core::material::load_str(text, "cube_emissive.ron", &registry).unwrap();
    let hosts = shadeloom_core::Hosts::with_std();
    // Compiling or writing the shader, whichever lays the bindings out first, fails.
    let e = match shadeloom_core::compile_for(
        &graph,
        &bevy_host::mesh_attributes(),
        hosts.get("bevy-lit").unwrap(),
    ) {
        Ok(m) => shadeloom_core::back::write(&m, shadeloom_core::back::Target::Wgsl)
            .expect_err("a cube texture in the extension"),
        Err(e) => e,
    };
    let CompileError::Graph(GraphError::BadNode { node, message }) = &e else {
        panic!("{e}")
    };
    assert_eq!(node.id, "sky", "{e}");
    assert!(node.location.is_some(), "{e}: the node's RON position");
    assert!(message.contains("cube map"), "{e}");
}

/// crates/shadeloom-bevy/tests/generated/brick_wall_lit.rs is the host's Rust for the slot
/// brick wall, which that crate's tests compile against Bevy's derives and `ExtendedMaterial`;
/// it must stay the host's current output. `SHADELOOM_BLESS=1` rewrites it.
#[test]
fn bevy_lit_generated_rust_checked_by_shadeloom_bevy_is_current() {
    let m = compile_with(
        &root().join("examples/slots/brick_wall_lit.ron"),
        "bevy-lit",
    );
    let (_, rust) = wesl_and_rust(&m);
    check_generated(
        &root().join("crates/shadeloom-bevy/tests/generated/brick_wall_lit.rs"),
        &rust,
        "bevy-lit",
    );
}
