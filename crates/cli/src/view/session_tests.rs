//! How the viewer opens a glTF asset (`shadeloom view model.glb`): the bundled `gltf_pbr.ron`
//! with the asset's own factors, and an error naming the file when it does not load.

use super::Session;
use crate::view::{GLTF_PBR, ViewArgs, ViewError};
use std::path::{Path, PathBuf};

fn args(material: &str, meshes: &[&str], envs: &[PathBuf]) -> ViewArgs {
    ViewArgs {
        material: PathBuf::from(material),
        meshes: meshes.iter().map(|m| m.to_string()).collect(),
        envs: envs.to_vec(),
        size: (64, 64),
        screenshot_dir: None,
    }
}

#[test]
fn a_gltf_asset_opens_with_the_bundled_pbr_material() {
    let root = crate::bundled::root();
    let o = args("model.glb", &["sphere"], &[]).opening().unwrap();
    assert_eq!(o.material, root.join("examples/materials/gltf_pbr.ron"));
    assert_eq!(std::fs::read_to_string(&o.material).unwrap(), GLTF_PBR);
    assert_eq!(o.meshes, ["model.glb", "sphere"]);
    assert_eq!(o.envs, [root.join("assets/hdri/courtyard.hdr")]);
    assert_eq!(o.asset.as_deref(), Some(Path::new("model.glb")));
    // Any case of the extension; an --env given is kept; the asset named twice is shown once.
    let env = PathBuf::from("sky.hdr");
    let o = args(
        "dir/Model.GLTF",
        &["dir/Model.GLTF", "cube"],
        std::slice::from_ref(&env),
    )
    .opening()
    .unwrap();
    assert_eq!(o.meshes, ["dir/Model.GLTF", "cube"]);
    assert_eq!(o.envs, [env]);
    // A material file opens as it is.
    let o = args("examples/materials/ibl.ron", &["sphere"], &[])
        .opening()
        .unwrap();
    assert_eq!(o.material, Path::new("examples/materials/ibl.ron"));
    assert!(o.envs.is_empty() && o.asset.is_none());
}

/// A one-triangle glTF whose material has factors unlike glTF's defaults (and a buffer file).
fn write_asset(dir: &Path) -> PathBuf {
    let mut bytes = Vec::new();
    let floats: [f32; 24] = [
        0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0, // positions
        0.0, 0.0, 1.0, 0.0, 0.0, 1.0, 0.0, 0.0, 1.0, // normals
        0.0, 1.0, 1.0, 1.0, 0.0, 0.0, // uvs
    ];
    for v in floats {
        bytes.extend(v.to_le_bytes());
    }
    std::fs::write(dir.join("tri.bin"), bytes).unwrap();
    let gltf = r#"{"asset":{"version":"2.0"},"scene":0,"scenes":[{"nodes":[0]}],
        "nodes":[{"mesh":0}],
        "materials":[{"pbrMetallicRoughness":{"baseColorFactor":[0.2,0.4,0.6,1.0],
            "metallicFactor":0.25,"roughnessFactor":0.6},"emissiveFactor":[0.1,0.0,0.0]}],
        "meshes":[{"primitives":[{"attributes":{"POSITION":0,"NORMAL":1,"TEXCOORD_0":2},
            "material":0}]}],
        "buffers":[{"byteLength":96,"uri":"tri.bin"}],
        "bufferViews":[{"buffer":0,"byteLength":36},{"buffer":0,"byteOffset":36,"byteLength":36},
            {"buffer":0,"byteOffset":72,"byteLength":24}],
        "accessors":[
            {"bufferView":0,"componentType":5126,"count":3,"type":"VEC3","min":[0,0,0],"max":[1,1,0]},
            {"bufferView":1,"componentType":5126,"count":3,"type":"VEC3"},
            {"bufferView":2,"componentType":5126,"count":3,"type":"VEC2"}]}"#;
    let path = dir.join("tri.gltf");
    std::fs::write(&path, gltf).unwrap();
    path
}

/// The current material's uniform `name` as floats.
fn uniform(session: &Session, name: &str) -> Vec<f32> {
    let material = &session.current.as_ref().expect("a material").material;
    let field = material
        .reflection()
        .uniform(name)
        .unwrap_or_else(|| panic!("no uniform {name}"));
    let bytes = &material.uniform_bytes()[field.offset as usize..][..field.size as usize];
    bytes
        .chunks(4)
        .map(|b| f32::from_le_bytes([b[0], b[1], b[2], b[3]]))
        .collect()
}

#[test]
fn the_viewer_draws_a_gltf_with_its_own_factors() {
    let Some(renderer) = shadeloom_wgpu::test_renderer() else {
        return;
    };
    let dir = std::env::temp_dir().join(format!("shadeloom-view-gltf-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let asset = write_asset(&dir);
    // The small courtyard keeps the bake short.
    let env = crate::bundled::root().join("assets/hdri/courtyard_256x128.hdr");
    let o = args(&asset.display().to_string(), &["sphere"], &[env])
        .opening()
        .unwrap();
    let mut session = Session::new(renderer, &o.material, &o.meshes, &o.envs).unwrap();
    let reload = session.reload();
    assert_eq!(reload.error, None);
    assert_eq!(uniform(&session, "mesh_metallic_factor.value"), [0.25]);
    assert_eq!(uniform(&session, "mesh_roughness_factor.value"), [0.6]);
    assert_eq!(
        uniform(&session, "mesh_base_color_factor.value")[..3],
        [0.2, 0.4, 0.6]
    );
    assert_eq!(
        uniform(&session, "mesh_emissive_factor.value")[..3],
        [0.1, 0.0, 0.0]
    );
    // Control: the next mesh (the sphere, no glTF) reads glTF's default material.
    assert!(session.next_mesh());
    assert_eq!(session.reload().error, None);
    assert_eq!(uniform(&session, "mesh_metallic_factor.value"), [1.0]);
    assert_eq!(uniform(&session, "mesh_roughness_factor.value"), [1.0]);

    // An asset that does not load: the error names it.
    let missing = dir.join("missing.glb");
    let o = args(&missing.display().to_string(), &["sphere"], &[])
        .opening()
        .unwrap();
    let renderer = shadeloom_wgpu::test_renderer().expect("a renderer, as above");
    let error = match Session::new(renderer, &o.material, &o.meshes, &o.envs) {
        Ok(_) => panic!("a missing asset opened"),
        Err(e) => o.explain(e),
    };
    assert!(matches!(error, ViewError::Asset { .. }), "{error:?}");
    let text = error.to_string();
    assert!(
        text.contains("missing.glb") && text.starts_with("cannot show the glTF asset"),
        "{text}"
    );
    std::fs::remove_dir_all(&dir).ok();
}
