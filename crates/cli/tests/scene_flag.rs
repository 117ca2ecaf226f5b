//! `--scene` and `--explain` through the binary: the folds are printed naming the node, the
//! budget's choice is explained, and a bad scene file is a located error (exit 1).

use std::path::{Path, PathBuf};
use std::process::Command;

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn out_dir(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("shadeloom-scene-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temp dir");
    dir
}

fn compile(scene: &Path, extra: &[&str], dir: &Path) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_shadeloom"))
        .arg("compile")
        .arg(root().join("examples/materials/brick_wall.ron"))
        .arg("--scene")
        .arg(scene)
        .args(extra)
        .arg("-o")
        .arg(dir.join("wall.wgsl"))
        .output()
        .expect("run shadeloom")
}

#[test]
fn scene_folds_are_printed_and_choices_explained() {
    let dir = out_dir("ok");
    let out = compile(&root().join("examples/scenes/flat_wall.ron"), &[], &dir);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{stderr}");
    assert!(stderr.contains("folded: node `pom`"), "{stderr}");
    let flat = std::fs::read_to_string(dir.join("wall.wgsl")).expect("wgsl");
    assert!(!flat.contains("loop"), "{flat}");

    let out = compile(
        &root().join("examples/scenes/budgeted.ron"),
        &["--explain"],
        &dir,
    );
    let (stdout, stderr) = (
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr),
    );
    assert!(out.status.success(), "{stderr}");
    assert!(
        stdout.contains("sweep `parallax-offset`") && stdout.contains("->"),
        "{stdout}"
    );
    assert!(
        stdout.contains("over budget") && stdout.contains("meets"),
        "{stdout}"
    );
    assert!(stderr.contains("selected: node `pom`"), "{stderr}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_bad_scene_file_is_a_located_error() {
    let dir = out_dir("bad");
    let bad = dir.join("bad.ron");
    std::fs::write(
        &bad,
        "Scene(\n    attributes: [\"normal\", \"tangnet\"],\n)\n",
    )
    .expect("write");
    let out = compile(&bad, &[], &dir);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{stderr}");
    assert!(stderr.contains("bad.ron:2:"), "{stderr}");
    assert!(stderr.contains("did you mean `tangent`"), "{stderr}");
    assert!(!dir.join("wall.wgsl").exists());
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn render_takes_the_scene_too() {
    let dir = out_dir("render");
    let out = Command::new(env!("CARGO_BIN_EXE_shadeloom"))
        .arg("render")
        .arg(root().join("examples/materials/gltf_ibl.ron"))
        .args(["--mesh", "sphere", "--size", "16x16", "--scene"])
        .arg(root().join("examples/scenes/mobile_no_env.ron"))
        .arg("-o")
        .arg(dir.join("phone.png"))
        .output()
        .expect("run shadeloom");
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{stderr}");
    for node in ["mesh_normal", "diffuse", "specular", "mesh_occlusion"] {
        assert!(
            stderr.contains(&format!("node `{node}`")),
            "{node}: {stderr}"
        );
    }
    assert!(dir.join("phone.png").exists());
    let _ = std::fs::remove_dir_all(&dir);
}
