//! A material for a Bevy 0.20 app: the `bevy` host's WESL fragment shader, placed where Bevy's
//! asset server finds it (`assets/shaders/<name>.wesl`), and the Rust source of its
//! `AsBindGroup` material (`src/<name>.rs`), with the bind group read back from the reflection.
//!
//! `cargo run --example host_bevy -- [MATERIAL.ron] [OUT_DIR]`
//! (defaults: examples/materials/brick_wall.ron, out/bevy). In the app: `mod brick_wall;`,
//! `app.add_plugins(MaterialPlugin::<brick_wall::BrickWallMaterial>::default())`, then
//! `MeshMaterial3d(materials.add(BrickWallMaterial { normal_map: assets.load(..), .. }))` on a
//! mesh with the attributes the shader's header lists.

use shadeloom_core::back::{self, Target};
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
        .unwrap_or(root.join("out/bevy"));

    let graph = shadeloom_core::material::load_file(&material, &shadeloom::registry())?;
    let host = Hosts::with_std().get("bevy").ok_or("no bevy host")?;
    let compiled =
        shadeloom_core::compile_for(&graph, &shadeloom_core::SceneInfo::default(), host)?;
    // The Rust file's SHADER_PATH, under Bevy's `assets/`.
    let shader = PathBuf::from(shadeloom_core::host::bevy::shader_path(&compiled));
    let name = shader.file_stem().unwrap_or_default().to_string_lossy();
    for file in back::write(&compiled, Target::Wgsl)? {
        let path = match file.extension {
            "wesl" => out.join("assets").join(&shader),
            _ => out.join("src").join(format!("{name}.{}", file.extension)),
        };
        std::fs::create_dir_all(path.parent().unwrap())?;
        std::fs::write(&path, file.contents.as_bytes())?;
        println!("wrote {}", path.display());
    }
    // Bevy's bind group 3 as the reflection gives it: what the Rust struct declares.
    for t in &compiled.reflection.targets {
        for slot in &t.bindings {
            println!(
                "  @group({}) @binding({}) {}: {}",
                slot.set.unwrap_or_default(),
                slot.slot.unwrap_or_default(),
                slot.name.as_deref().unwrap_or("?"),
                slot.note.as_deref().unwrap_or("")
            );
        }
        for (location, what) in &t.attributes {
            println!("  needs @location({location}) {what}");
        }
    }
    Ok(())
}
