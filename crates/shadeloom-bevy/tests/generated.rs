//! The `bevy` and `bevy-lit` hosts' generated Rust (tests/generated/, kept equal to the hosts'
//! output by the default tests, `tests/hosts/bevy.rs` and `bevy_lit.rs` in the root package)
//! compiles against Bevy 0.20's derives (`Material`; `MaterialExtension`, whose
//! `ExtendedMaterial` must be a `Material`), and encase lays the material block out at the
//! size naga gave the shader's.

use bevy::render::render_resource::ShaderType;

#[path = "generated/brick_wall.rs"]
mod brick_wall;
// The bevy-lit host writes its `ExtendedMaterial` alias on one line, longer than rustfmt's 100
// columns for this name: the file stays the host's output byte for byte.
#[rustfmt::skip]
#[path = "generated/brick_wall_lit.rs"]
mod brick_wall_lit;
#[path = "generated/ibl.rs"]
mod ibl;
#[path = "generated/sh_uffizi.rs"]
mod sh_uffizi;

fn uniform_size(material: &str) -> u64 {
    uniform_size_for(&format!("materials/{material}"), "bevy")
}

fn uniform_size_for(material: &str, host: &str) -> u64 {
    let path = format!(
        "{}/../../examples/{material}.ron",
        env!("CARGO_MANIFEST_DIR")
    );
    let text = std::fs::read_to_string(&path).unwrap();
    let graph = shadeloom_core::material::load_str(&text, &path, &shadeloom_techniques::registry())
        .unwrap();
    let host = shadeloom_core::Hosts::with_std().get(host).unwrap();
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
    // The vertex stage's lights (brick_wall's `to-tangent-space` reads them) are the frame
    // record's lights as core describes them.
    assert_eq!(
        brick_wall::ShadeloomVertexLights::min_size().get(),
        shadeloom_core::frame::LIGHT_SIZE * u64::from(shadeloom_core::frame::MAX_LIGHTS)
    );
    // The defaults are the RON file's.
    assert_eq!(brick_wall::BrickWallUniforms::default().lit_exponent, 24.0);
    let _ = brick_wall::BrickWallMaterial::default();
    let _ = ibl::IblMaterial::default();
    let _ = sh_uffizi::ShUffiziMaterial::default();
}

#[test]
fn generated_extension_is_half_of_an_extended_material() {
    fn is_material<M: bevy::pbr::Material>() {}
    is_material::<brick_wall_lit::BrickWallEngineLitMaterial>();
    assert_eq!(
        brick_wall_lit::BrickWallEngineLitUniforms::min_size().get(),
        uniform_size_for("slots/brick_wall_lit", "bevy-lit")
    );
    let _ = brick_wall_lit::BrickWallEngineLitExtension::default();
}
