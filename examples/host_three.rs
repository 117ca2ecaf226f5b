//! Compile a RON material for three.js with the `three` host: one ES module exporting
//! `createMaterial(THREE, textures)` (a ready `THREE.ShaderMaterial` on three's own camera,
//! object and light uniforms), `textures` (what to load for each sampler uniform) and
//! `parameters` (the material's `node.param` names and their uniform fields). Prints what a
//! three.js page hands it.
//!
//! `cargo run --release --example host_three -- [MATERIAL.ron] [OUT.js]`
//! (defaults: examples/materials/brick_wall.ron, out/three/brick_wall.js).

use shadeloom_core::back::{self, Target};
use shadeloom_core::host::Hosts;
use std::path::PathBuf;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().collect();
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let material = args.get(1).map_or_else(
        || root.join("examples/materials/brick_wall.ron"),
        PathBuf::from,
    );
    let stem = material.file_stem().unwrap_or_default().to_string_lossy();
    let out = args
        .get(2)
        .map_or_else(|| root.join(format!("out/three/{stem}.js")), PathBuf::from);

    let registry = shadeloom::registry();
    let graph = shadeloom_core::material::load_file(&material, &registry)?;
    let three = Hosts::with_std().get("three").ok_or("no `three` host")?;
    let compiled =
        shadeloom_core::compile_for(&graph, &shadeloom_core::SceneInfo::default(), three)?;
    let files = back::write(&compiled, Target::GlslEs300)?;
    if let Some(dir) = out.parent() {
        std::fs::create_dir_all(dir)?;
    }
    for file in &files {
        std::fs::write(&out, file.contents.as_bytes())?;
        println!("wrote {}", out.display());
    }
    let module = out.file_name().unwrap_or_default().to_string_lossy();
    println!("\nimport * as THREE from \"three\";");
    println!("import {{ createMaterial }} from \"./{module}\";");
    let textures: Vec<String> = compiled
        .reflection
        .textures()
        .map(|(binding, desc, _)| {
            format!(
                "  {}: /* {} {:?} */ texture,",
                binding.name, desc.source, desc.dimension
            )
        })
        .collect();
    println!("mesh.material = createMaterial(THREE, {{");
    for t in textures {
        println!("{t}");
    }
    println!("}});");
    for u in &compiled.reflection.uniforms {
        println!(
            "// parameter {}: mesh.material.uniforms.material.value.{}",
            u.name, u.wgsl_name
        );
    }
    Ok(())
}
