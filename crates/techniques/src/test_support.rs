//! What the technique modules' tests share.

/// Loads `examples/materials/<file>` with the full registry, compiles it for the default scene
/// and writes every back-end target; panics with the error (test helper).
pub(crate) fn check_example(file: &str) -> shadeloom_core::CompiledMaterial {
    check_example_in(file, &shadeloom_core::SceneInfo::default())
}

/// [`check_example`] compiled for `scene`.
pub(crate) fn check_example_in(
    file: &str,
    scene: &shadeloom_core::SceneInfo,
) -> shadeloom_core::CompiledMaterial {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../examples/materials")
        .join(file);
    let graph = shadeloom_core::material::load_file(&path, &crate::registry())
        .unwrap_or_else(|e| panic!("{e}"));
    let material = shadeloom_core::compile(&graph, scene).unwrap_or_else(|e| panic!("{file}: {e}"));
    for target in shadeloom_core::Target::ALL {
        let files = shadeloom_core::back::write(&material, target)
            .unwrap_or_else(|e| panic!("{file} {}: {e}", target.name()));
        assert!(!files.is_empty(), "{file} {}", target.name());
    }
    material
}

/// What the uniform block holds for `f32` parameter `param` (of the one node that has it)
/// after `value` is written through the reflection, which brings it into the domain.
pub(crate) fn uploaded_f32(
    material: &shadeloom_core::CompiledMaterial,
    param: &str,
    value: f32,
) -> f32 {
    let field = material
        .reflection
        .uniforms
        .iter()
        .find(|u| u.param == param)
        .unwrap_or_else(|| panic!("no uniform for parameter `{param}`"));
    let mut bytes = material.reflection.default_uniform_bytes();
    material
        .reflection
        .write_uniform(&mut bytes, &field.name, &[value])
        .unwrap_or_else(|e| panic!("{e}"));
    let at = field.offset as usize;
    f32::from_le_bytes(bytes[at..at + 4].try_into().expect("4 bytes"))
}
