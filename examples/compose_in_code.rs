//! Compose a material in Rust: the lecture's bump-mapped, Phong-lit brick wall plus a
//! hemisphere ambient term, written with the typed fluent API (ports and types checked by
//! rustc), then compiled for wgpu and for GLSL, with a parameter changed through the
//! reflection.
//!
//! For graphs whose shape is only known at run time (a node editor), the string-port API of
//! `shadeloom_core::Graph` (`add`, `connect(source, node, "port")`, `set_param`) builds the
//! same graph; the linker checks it when compiling.
//!
//! `cargo run --example compose_in_code`

use shadeloom_core::fluent::MaterialBuilder;
use shadeloom_core::{Attribute, ColorSpace, SceneInfo, back, compile};
use shadeloom_techniques::fluent::{Sample, hemisphere, perturb_normal, phong};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let m = MaterialBuilder::new("brick wall, composed in Rust");
    let albedo = m
        .texture_2d("@bricks_albedo", ColorSpace::Srgb)
        .sample(m.uv0());
    let bump = perturb_normal(m.texture_2d("@bricks_normal", ColorSpace::Linear));
    let sky = hemisphere(bump.normal)
        .sky_color([0.30, 0.36, 0.45])
        .ground_color([0.10, 0.08, 0.06]);
    let lit = phong(bump.normal)
        .base_color(albedo.rgb)
        .exponent(32.0)
        .named("lit");
    // Ambient from the hemisphere, times the albedo, plus the direct Phong term.
    m.color(sky.color * albedo.rgb + lit.color);
    let g = m.finish()?;

    // A mesh without tangents: perturb-normal specializes to the per-pixel cotangent frame.
    for scene in [
        SceneInfo::default(),
        SceneInfo {
            attributes: vec![Attribute::Normal, Attribute::Uv0],
        },
    ] {
        let compiled = compile(&g, &scene)?;
        let attrs: Vec<_> = compiled
            .reflection
            .vertex_attributes
            .iter()
            .map(|a| format!("{:?}", a.attribute))
            .collect();
        println!(
            "{} bytes of WGSL; vertex attributes {attrs:?}; cotangent frame: {}",
            compiled.wgsl.len(),
            compiled.wgsl.contains("dpdx(")
        );
        let mut uniforms = compiled.reflection.default_uniform_bytes();
        compiled
            .reflection
            .write_uniform(&mut uniforms, "lit.exponent", &[64.0])?;
        println!(
            "uniform block: {} bytes; `lit.exponent` at offset {}",
            uniforms.len(),
            compiled
                .reflection
                .uniform("lit.exponent")
                .map_or(0, |u| u.offset)
        );
        let glsl = back::write(&compiled, back::Target::Glsl450)?;
        println!(
            "GLSL 4.50: {} files, fragment {} bytes",
            glsl.len(),
            glsl[1].contents.as_bytes().len()
        );
    }
    Ok(())
}
