//! Scene files, folds, constants, fallbacks, targets and the permutation cache (no GPU).

use super::*;
use shadeloom_core::cache::{self, PermutationCache};
use shadeloom_core::inspect;
use shadeloom_core::scene::{Environment, LightKind, SceneError, TextureState};
use shadeloom_core::{Attribute, DiagnosticKind, Options, SceneInfo};

#[test]
fn scene_files_read_with_located_errors() {
    let s = scene(
        r#"Scene(
            attributes: ["normal", "uv0"],
            textures: { "ao_map": Missing, "albedo": Constant([0.5, 0.5, 0.5, 1.0]) },
            constants: { "pom.scale": Value([0.0]), "tint": Material },
            lights: [Directional, Point],
            environment: Present((sh_band_powers: [1.0, 0.2, 0.05], dominant_sun: true)),
            target: Web,
            budgets: [(sweep: "parallax-offset", measure: "mean err 60°", max: 0.001)],
        )"#,
    );
    assert_eq!(s.mesh.attributes, vec![Attribute::Normal, Attribute::Uv0]);
    assert_eq!(s.texture("ao_map"), &TextureState::Missing);
    assert_eq!(s.texture("unnamed"), &TextureState::Bound);
    assert_eq!(
        s.lights,
        Some(vec![LightKind::Directional, LightKind::Point])
    );
    assert!(matches!(&s.environment, Environment::Present(e) if e.dominant_sun == Some(true)));
    // Nothing said, nothing folded: the default is the mesh with every attribute.
    assert_eq!(scene("Scene()"), Scene::default());
    assert_eq!(Scene::default().mesh, SceneInfo::default());

    let error = |text: &str| -> SceneError {
        scene::load_str(text, "bad.ron", &Limits::default()).expect_err(text)
    };
    let e = error("Scene(\n    attributes: [\"normal\", \"tangnet\"],\n)");
    let at = e.location().expect("located");
    assert_eq!((at.file.as_str(), at.line), ("bad.ron", 2), "{e}");
    assert!(e.to_string().contains("did you mean `tangent`"), "{e}");
    let e = error("Scene(\n  lights: [Directional],\n  enviroment: Absent,\n)");
    assert_eq!(e.location().map(|l| l.line), Some(3), "{e}");
    assert!(e.to_string().contains("enviroment"), "{e}");
    let e = error("Scene(textures: { \"a\": Constant([1.0, 0.5, 0.25]) })");
    assert!(e.to_string().contains("four finite numbers"), "{e}");
    assert_eq!(e.location().map(|l| l.line), Some(1), "{e}");
    let deep = format!("Scene(budgets: {}{})", "[".repeat(200), "]".repeat(200));
    assert!(matches!(error(&deep), SceneError::Limit { .. }));
    // The key is the canonical text's: equal scenes, equal keys; any change, another key.
    assert_eq!(
        scene("Scene(target: Desktop)").key(),
        Scene::default().key()
    );
    assert_ne!(scene("Scene(target: Mobile)").key(), Scene::default().key());
    assert_ne!(scene("Scene(lights: [])").key(), Scene::default().key());
}

#[test]
fn every_example_scene_parses_and_compiles_its_material() {
    // Each example scene with the material its comment names.
    let pairs = [
        ("budgeted.ron", "brick_wall.ron"),
        ("flat_wall.ron", "brick_wall.ron"),
        ("mobile_no_env.ron", "gltf_ibl.ron"),
    ];
    let files: Vec<String> = example_scenes()
        .iter()
        .map(|p| p.file_name().unwrap().to_string_lossy().into_owned())
        .collect();
    let named: Vec<String> = pairs.iter().map(|(s, _)| s.to_string()).collect();
    assert_eq!(files, named, "every example scene is exercised here");
    let registry = shadeloom_techniques::registry();
    let table = shadeloom_techniques::sweeps::table::checked_in().expect("table");
    for (s, m) in pairs {
        let sc = scene_file(s);
        let selection = shadeloom_core::link::select_variants(&material(m), &registry, &table, &sc)
            .unwrap_or_else(|e| panic!("{s}: {e}"));
        let compiled = compile(&selection.graph, &sc);
        assert!(
            !compiled.diagnostics.is_empty() || !selection.choices.is_empty(),
            "{s} changes {m}"
        );
        every_target(&compiled);
    }
}

#[test]
fn ao_modulate_folds_to_identity_when_nothing_occludes() {
    let g = material("ao_off.ron");
    let full = compile(&g, &Scene::default());
    let folded = compile(
        &g,
        &scene(r#"Scene(constants: { "ao.strength": Material })"#),
    );
    assert!(uniform_names(&full).contains(&"ao.strength".to_string()));
    assert!(!uniform_names(&folded).contains(&"ao.strength".to_string()));
    assert!(uniform_names(&folded).contains(&"albedo.value".to_string()));
    assert!(full.reflection.uses_attribute(Attribute::Occlusion));
    assert!(!folded.reflection.uses_attribute(Attribute::Occlusion));
    let (before, after) = (inspect::fragment(&full), inspect::fragment(&folded));
    assert!(
        after.math("Mix") < before.math("Mix"),
        "{before:?} {after:?}"
    );
    assert!(after.math("Saturate") < before.math("Saturate"));
    assert_eq!(notes(&folded, "ao", DiagnosticKind::Fold).len(), 1);
    every_target(&folded);

    // No occlusion attribute: identity too (it used to keep `ao = 1` and the strength).
    let no_ao = compile(
        &material("ao_ambient.ron"),
        &Scene::from(SceneInfo {
            attributes: vec![Attribute::Normal],
        }),
    );
    assert!(!uniform_names(&no_ao).contains(&"ao.strength".to_string()));
    assert!(
        notes(&no_ao, "ao", DiagnosticKind::Fold)[0]
            .message
            .contains("occlusion attribute")
    );

    // The texture source: a missing map or a white constant folds, binding and uv1 gone; a
    // grey constant does not, and the scene is told the map stays bound.
    let g = material("ao_texture.ron");
    let full = compile(&g, &Scene::default());
    assert_eq!(texture_bindings(&full), 1);
    assert!(full.reflection.uses_attribute(Attribute::Uv1));
    for text in [
        r#"Scene(textures: { "ao_map": Missing })"#,
        r#"Scene(textures: { "ao_map": Constant([1.0, 0.2, 0.2, 0.2]) })"#,
    ] {
        let folded = compile(&g, &scene(text));
        assert_eq!(texture_bindings(&folded), 0, "{text}");
        assert_eq!(inspect::fragment(&folded).samples(), 0, "{text}");
        assert!(!folded.reflection.uses_attribute(Attribute::Uv1), "{text}");
        every_target(&folded);
    }
    let grey = compile(
        &g,
        &scene(r#"Scene(textures: { "ao_map": Constant([0.5, 0.5, 0.5, 1.0]) })"#),
    );
    assert_eq!(texture_bindings(&grey), 1);
    let unused = notes(&grey, "ao_map", DiagnosticKind::Unused);
    assert!(unused[0].message.contains("stays bound"), "{unused:?}");
}

#[test]
fn parallax_with_zero_relief_disappears() {
    let g = material("brick_wall.ron");
    let full = compile(&g, &Scene::default());
    let flat = compile(&g, &scene_file("flat_wall.ron"));
    let (before, after) = (inspect::fragment(&full), inspect::fragment(&flat));
    assert!(
        before.loops >= 1 && after.loops == 0,
        "{before:?} {after:?}"
    );
    assert!(after.grad_samples < before.grad_samples);
    assert_eq!(texture_bindings(&full), 3);
    assert_eq!(texture_bindings(&flat), 2, "the height map is unbound");
    for u in ["pom.scale", "pom.bias"] {
        assert!(uniform_names(&full).contains(&u.to_string()));
        assert!(!uniform_names(&flat).contains(&u.to_string()));
    }
    assert_eq!(notes(&flat, "pom", DiagnosticKind::Fold).len(), 1);
    every_target(&flat);

    // A zero scale with the material's bias is a flat plane below the polygon: it still
    // shifts the UV (along the view, in closed form), but reads no height map and marches no
    // layers.
    let shifted = compile(
        &g,
        &scene(r#"Scene(constants: { "pom.scale": Value([0.0]), "pom.bias": Material })"#),
    );
    let after = inspect::fragment(&shifted);
    assert_eq!(after.loops, 0, "{after:?}");
    assert!(after.grad_samples < before.grad_samples, "{after:?}");
    assert_eq!(texture_bindings(&shifted), 2, "the height map is unbound");
    let fold = notes(&shifted, "pom", DiagnosticKind::Fold);
    assert_eq!(fold.len(), 1, "{fold:?}");
    assert!(fold[0].message.contains("flat relief at depth"), "{fold:?}");
    assert!(
        !uniform_names(&shifted)
            .iter()
            .any(|u| u.starts_with("pom."))
    );
    every_target(&shifted);
}

#[test]
fn a_missing_environment_removes_its_lookups_and_bindings() {
    let absent = scene("Scene(environment: Absent)");
    for name in [
        "mirror_cube.ron",
        "mirror_equirect.ron",
        "ibl.ron",
        "gltf_ibl.ron",
    ] {
        let g = material(name);
        let full = compile(&g, &Scene::default());
        let dark = compile(&g, &absent);
        assert!(texture_bindings(&dark) < texture_bindings(&full), "{name}");
        assert!(
            inspect::fragment(&dark).samples() < inspect::fragment(&full).samples(),
            "{name}"
        );
        assert!(
            dark.diagnostics
                .iter()
                .any(|d| d.kind == DiagnosticKind::Fold),
            "{name}"
        );
        every_target(&dark);
    }
    let g = material("sh_uffizi.ron");
    let full = compile(&g, &Scene::default());
    let dark = compile(&g, &absent);
    let coefficients = |m: &CompiledMaterial| {
        m.reflection
            .uniforms
            .iter()
            .filter(|u| u.param == "coefficients")
            .count()
    };
    assert_eq!((coefficients(&full), coefficients(&dark)), (1, 0));
    assert!(dark.reflection.uniform_size < full.reflection.uniform_size);
    every_target(&dark);
    // Unknown or present environments keep everything.
    let present = compile(&g, &scene("Scene(environment: Present(()))"));
    assert_eq!(present.wgsl, full.wgsl);
}

#[test]
fn lights_the_scene_lacks_leave_the_sum() {
    let registry = shadeloom_techniques::registry();
    let mut g = Graph::new("three lights");
    let lit = g.add_arc(
        "lit",
        registry
            .create("phong", &Options::new().with("lights", 3u32))
            .expect("phong"),
    );
    g.connect([0.8f32, 0.6, 0.4], lit, "base_color");
    g.output("color", lit.out("color"));
    let pows = |text: &str| inspect::fragment(&compile(&g, &scene(text))).math("Pow");
    assert_eq!(pows("Scene()"), 3);
    assert_eq!(pows("Scene(lights: [Directional, Point, Point, Point])"), 3);
    assert_eq!(pows("Scene(lights: [Directional])"), 1);
    assert_eq!(pows("Scene(lights: [])"), 0);
    let one = compile(&g, &scene("Scene(lights: [Directional])"));
    assert!(
        notes(&one, "lit", DiagnosticKind::Fold)[0]
            .message
            .contains("1 light")
    );
    every_target(&one);
    every_target(&compile(&g, &scene("Scene(lights: [])")));
}

#[test]
fn constants_leave_the_uniform_block_and_fallbacks_are_named() {
    let g = material("ao_ambient.ron");
    let full = compile(&g, &Scene::default());
    let fixed = compile(&g, &scene(r#"Scene(constants: { "albedo": Material })"#));
    assert!(uniform_names(&full).contains(&"albedo.value".to_string()));
    assert!(!uniform_names(&fixed).contains(&"albedo.value".to_string()));
    assert!(fixed.reflection.uniform_size < full.reflection.uniform_size);
    assert_eq!(notes(&fixed, "albedo", DiagnosticKind::Constant).len(), 1);
    every_target(&fixed);
    // A value of the wrong size is the linker's typed error, naming the node.
    let e = compile_in(
        &g,
        &scene(r#"Scene(constants: { "albedo": Value([1.0, 0.0]) })"#),
        host::standalone(),
    )
    .expect_err("two floats for a vec3");
    assert!(e.to_string().contains("albedo"), "{e}");
    // Names the material lacks are reported, not ignored.
    let odd = compile(
        &g,
        &scene(r#"Scene(constants: { "albdeo": Material }, textures: { "map": Missing })"#),
    );
    let unused: Vec<_> = odd
        .diagnostics
        .iter()
        .filter(|d| d.kind == DiagnosticKind::Unused)
        .collect();
    assert_eq!(unused.len(), 2, "{unused:?}");

    // No tangents: perturb-normal's cotangent frame, said with the node's id and location.
    let g = material("gltf_ibl.ron");
    let full = compile(&g, &Scene::default());
    let no_tangent = compile(
        &g,
        &Scene::from(SceneInfo {
            attributes: vec![Attribute::Normal, Attribute::Uv0],
        }),
    );
    assert!(full.reflection.uses_attribute(Attribute::Tangent));
    assert!(!no_tangent.reflection.uses_attribute(Attribute::Tangent));
    let fallback = notes(&no_tangent, "mesh_normal", DiagnosticKind::Fallback);
    assert!(fallback[0].message.contains("cotangent"), "{fallback:?}");
    assert!(fallback[0].node.as_ref().unwrap().location.is_some());
    assert!(inspect::fragment(&no_tangent).derivatives > inspect::fragment(&full).derivatives);
    every_target(&no_tangent);
}

/// `ao_ambient.ron` with every node id renamed (ids are keys and references in the file).
fn renamed_ao_ambient() -> Graph {
    let path = root().join("examples/materials/ao_ambient.ron");
    let mut text = std::fs::read_to_string(&path).expect("read");
    // (`ambient` and `direct` are also port names, so they keep their ids.)
    for id in ["sky", "n_dot_l", "lambert", "irradiance", "albedo"] {
        text = text.replace(&format!("\"{id}\""), &format!("\"renamed_{id}\""));
    }
    shadeloom_core::material::load_str(&text, "renamed.ron", &shadeloom_techniques::registry())
        .expect("renamed material")
}

#[test]
fn permutation_cache_shares_entries_across_node_ids_not_scenes() {
    let original = material("ao_ambient.ron");
    let renamed = renamed_ao_ambient();
    assert!(renamed.find("renamed_lambert").is_some() && renamed.find("lambert").is_none());
    assert_eq!(
        cache::graph_key(&original),
        cache::graph_key(&renamed),
        "{}\n---\n{}",
        cache::normalized_graph(&original),
        cache::normalized_graph(&renamed)
    );
    let mut cache = PermutationCache::new();
    let a = cache
        .get_or_compile(&original, &Scene::default(), host::standalone())
        .expect("compile");
    let b = cache
        .get_or_compile(&renamed, &Scene::default(), host::standalone())
        .expect("compile");
    assert_eq!((cache.len(), cache.hits()), (1, 1));
    // The shared entry is the shader both compile to on their own, handed to each with its
    // own ids: the reflection, diagnostics and source map are what compiling it alone gives.
    let alone = compile(&renamed, &Scene::default());
    assert_eq!(alone.wgsl, a.wgsl);
    assert_eq!(b.wgsl, a.wgsl);
    assert_eq!(b.name, alone.name);
    assert_eq!(b.reflection, alone.reflection);
    assert_ne!(
        b.reflection, a.reflection,
        "the ids differ, so must the reflections"
    );
    assert_eq!(b.diagnostics, alone.diagnostics);
    assert!(
        b.source_map.entries().eq(alone.source_map.entries()),
        "source maps name the renamed nodes"
    );
    assert!(
        b.reflection
            .uniforms
            .iter()
            .any(|u| u.name.starts_with("renamed_sky.")),
        "{:?}",
        b.reflection.uniforms
    );
    // The same ids read from another file: a hit, with that file's positions in what the
    // scene's folds say (ao_ambient without per-vertex occlusion folds its AO node).
    let no_occlusion = scene(r#"Scene(attributes: ["normal", "uv0"])"#);
    let text = std::fs::read_to_string(root().join("examples/materials/ao_ambient.ron")).unwrap();
    let elsewhere = shadeloom_core::material::load_str(
        &text,
        "elsewhere.ron",
        &shadeloom_techniques::registry(),
    )
    .expect("load");
    let mut files = PermutationCache::new();
    let first = files
        .get_or_compile(&original, &no_occlusion, host::standalone())
        .expect("compile");
    let moved = files
        .get_or_compile(&elsewhere, &no_occlusion, host::standalone())
        .expect("compile");
    assert_eq!((files.len(), files.hits()), (1, 1));
    assert!(!moved.diagnostics.is_empty(), "the AO fold is noted");
    assert_eq!(
        moved.diagnostics,
        compile(&elsewhere, &no_occlusion).diagnostics
    );
    assert_ne!(
        moved.diagnostics, first.diagnostics,
        "the positions name another file"
    );
    // Asking again with the first graph gives the entry itself.
    let again = cache
        .get_or_compile(&original, &Scene::default(), host::standalone())
        .expect("compile");
    assert!(std::sync::Arc::ptr_eq(&a, &again));
    assert_eq!((cache.len(), cache.hits()), (1, 2));
    // Another scene, another entry; so is another host and another parameter value.
    let fixed = scene(r#"Scene(constants: { "ao.strength": Value([0.0]) })"#);
    let c = cache
        .get_or_compile(&original, &fixed, host::standalone())
        .expect("compile");
    assert_ne!(c.wgsl, a.wgsl);
    let hosts = shadeloom_core::Hosts::with_std();
    cache
        .get_or_compile(&original, &Scene::default(), hosts.get("function").unwrap())
        .expect("function host");
    assert_eq!((cache.len(), cache.hits()), (3, 2));
    let mut brighter = original.clone();
    let albedo = brighter.find("albedo").unwrap();
    brighter.set_param(albedo, "value", [0.9f32, 0.9, 0.9]);
    assert_ne!(cache::graph_key(&brighter), cache::graph_key(&original));
    // Dead nodes do not change the key.
    let mut with_dead = original.clone();
    with_dead.add(
        "unused",
        shadeloom_core::std_nodes::Uniform::new(shadeloom_core::ValueType::F32, vec![1.0]),
    );
    assert_eq!(cache::graph_key(&with_dead), cache::graph_key(&original));
}

#[test]
fn unreadable_scene_files_are_typed_errors() {
    let dir = std::env::temp_dir().join(format!("shadeloom-scene-read-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("dir");
    let missing = scene::load_file(&dir.join("none.ron"), &Limits::default());
    assert!(matches!(missing, Err(SceneError::Read(_))), "{missing:?}");
    let binary = dir.join("binary.ron");
    std::fs::write(&binary, [0x53, 0xff, 0xfe]).expect("write");
    let e = scene::load_file(&binary, &Limits::default());
    assert!(matches!(e, Err(SceneError::NotUtf8 { .. })), "{e:?}");
    let big = dir.join("big.ron");
    std::fs::write(&big, "Scene()").expect("write");
    let tiny = Limits {
        max_material_bytes: 3,
        ..Limits::default()
    };
    let e = scene::load_file(&big, &tiny);
    assert!(matches!(e, Err(SceneError::Limit { .. })), "{e:?}");
    let _ = std::fs::remove_dir_all(&dir);
}
