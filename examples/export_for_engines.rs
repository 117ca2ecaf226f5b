//! Export a RON material for other engines, once per host interface: `standalone` (WGSL, GLSL
//! ES 3.00, GLSL 4.50, HLSL SM 5.1 / 6.0, MSL, SPIR-V with shadeloom's own bindings),
//! `function` (one function per output, for engines that write their own main) and `webgl2`
//! (GLSL ES 3.00 with the reflection's names), each with its reflection JSON.
//!
//! `cargo run --example export_for_engines -- [MATERIAL.ron] [OUT_DIR]`
//! (defaults: examples/materials/brick_wall.ron, out/export).

use shadeloom_core::back;
use shadeloom_core::host::Hosts;
use std::path::PathBuf;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = std::env::args().skip(1);
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let material = args
        .next()
        .map(PathBuf::from)
        .unwrap_or(root.join("examples/materials/brick_wall.ron"));
    let out = args
        .next()
        .map(PathBuf::from)
        .unwrap_or(root.join("out/export"));

    let registry = shadeloom::registry();
    let graph = shadeloom_core::material::load_file(&material, &registry)?;
    let stem = material
        .file_stem()
        .unwrap_or_default()
        .to_string_lossy()
        .to_string();
    for host in Hosts::with_std().iter() {
        let compiled = match shadeloom_core::compile_for(
            &graph,
            &shadeloom_core::SceneInfo::default(),
            host.clone(),
        ) {
            Ok(compiled) => compiled,
            // A host that cannot feed what the graph reads (bevy-lit: a per-vertex occlusion).
            Err(e) => {
                eprintln!("{}: skipped: {e}", host.name());
                continue;
            }
        };
        let dir = out.join(host.name());
        std::fs::create_dir_all(&dir)?;
        for &target in host.targets() {
            for file in back::write(&compiled, target)? {
                let path = dir.join(format!("{stem}.{}.{}", target.name(), file.extension));
                std::fs::write(&path, file.contents.as_bytes())?;
                println!("wrote {}", path.display());
            }
        }
        let reflect = dir.join(format!("{stem}.reflection.json"));
        std::fs::write(&reflect, compiled.reflection.to_json())?;
        println!("wrote {}", reflect.display());
        // What a WebGL 2 host binds by name, straight from the reflection.
        if let Some(gl) = compiled
            .reflection
            .targets
            .iter()
            .find(|t| t.target == "glsl-es300")
        {
            for slot in &gl.bindings {
                if let Some(name) = slot.name.as_ref().or(slot.fragment_name.as_ref()) {
                    println!(
                        "  {}: group {} binding {} -> {name}",
                        host.name(),
                        slot.group,
                        slot.binding
                    );
                }
            }
        }
    }
    Ok(())
}
