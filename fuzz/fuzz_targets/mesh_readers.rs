//! The mesh readers on arbitrary bytes: OBJ (for the bakers and the renderer) and glTF /
//! GLB with normal and MikkTSpace tangent generation, the first byte choosing the format.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Some((&selector, bytes)) = data.split_first() else {
        return;
    };
    let ext = ["obj", "gltf", "glb"][selector as usize % 3];
    let dir = std::env::temp_dir().join(format!("shadeloom-fuzz-mesh-{}", std::process::id()));
    let _ = std::fs::create_dir_all(&dir);
    let path = dir.join(format!("m.{ext}"));
    if std::fs::write(&path, bytes).is_err() {
        return;
    }
    if ext == "obj" {
        let _ = shadeloom_assets::MeshData::load_obj(&path);
    }
    // Loading generates missing normals and tangents.
    let _ = shadeloom_assets::MeshData::load(&path);
});
