//! The `bevy` host's generated Rust (tests/generated/, kept equal to the host's output by the
//! default tests, `tests/hosts/bevy.rs` in the root package) compiles against Bevy 0.20's
//! derives, and encase lays the material block out at the size naga gave the shader's.

use bevy::render::render_resource::ShaderType;

#[path = "generated/brick_wall.rs"]
mod brick_wall;
#[path = "generated/ibl.rs"]
mod ibl;
#[path = "generated/sh_uffizi.rs"]
mod sh_uffizi;

fn uniform_size(material: &str) -> u64 {
    let path = format!(
        "{}/../../examples/materials/{material}.ron",
        env!("CARGO_MANIFEST_DIR")
    );
    let text = std::fs::read_to_string(&path).unwrap();
    let graph = shadeloom_core::material::load_str(&text, &path, &shadeloom_techniques::registry())
        .unwrap();
    let host = shadeloom_core::Hosts::with_std().get("bevy").unwrap();
    shadeloom_core::compile_for(&graph, &shadeloom_core::SceneInfo::default(), host)
        .unwrap()
        .reflection
        .uniform_size
}

#[test]
fn generated_material_blocks_have_the_shaders_layout() {
    assert_eq!(
        brick_wall::BrickWallUniforms::min_size().get(),
        uniform_size("brick_wall")
    );
    assert_eq!(ibl::IblUniforms::min_size().get(), uniform_size("ibl"));
    assert_eq!(
        sh_uffizi::ShUffiziUniforms::min_size().get(),
        uniform_size("sh_uffizi")
    );
    // The defaults are the RON file's.
    assert_eq!(brick_wall::BrickWallUniforms::default().lit_exponent, 24.0);
    let _ = brick_wall::BrickWallMaterial::default();
    let _ = ibl::IblMaterial::default();
    let _ = sh_uffizi::ShUffiziMaterial::default();
}
