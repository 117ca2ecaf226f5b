//! Hostile meshes: OBJ lines and counts, degenerate piles of triangles, glTF node cycles,
//! shared meshes, and buffer URIs that leave the model's directory.

use crate::hostile::{PLAIN, scratch, shadeloom, write};
use std::os::unix::fs::symlink;

#[test]
fn obj_limits_are_located_by_line() {
    let dir = scratch("obj");
    let face: String = (1..=2_000_000).map(|i| format!(" {}", 1 + i % 3)).collect();
    write(
        &dir,
        "long.obj",
        format!("v 0 0 0\nv 1 0 0\nv 0 1 0\nf{face}\n"),
    );
    shadeloom(&dir, &["bake-ao", "long.obj", "-o", "o.json"], true).fails_with(&[
        "long.obj:4:",
        "max_line_bytes",
        "--max-line-bytes",
    ]);
    write(
        &dir,
        "tris.obj",
        "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf 1 2 3\nf 1 2 3\n",
    );
    shadeloom(
        &dir,
        &[
            "bake-ao",
            "tris.obj",
            "-o",
            "o.json",
            "--max-triangles",
            "2",
        ],
        true,
    )
    .fails_with(&["tris.obj:6:", "max_triangles"]);
}

#[test]
fn obj_mistakes_are_located_by_line() {
    let dir = scratch("obj-syntax");
    write(&dir, "m.ron", PLAIN);
    let cases = [
        (
            "range.obj",
            "v 0 0 0\nv 1 0 0\nv 0 1 0\n# a comment\nf 1 2 9\n",
            "range.obj:5: refers to vertex 9, but the file defines 3",
        ),
        (
            "number.obj",
            "v 0 0 0\nv 1 zero 0\n",
            "number.obj:2: `v` needs 3 numbers",
        ),
        (
            "zero.obj",
            "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n",
            "zero.obj:4: face corner `0` uses index 0",
        ),
        // tobj would return 3 normals for 6 positions: the mistake is the second face.
        (
            "mixed.obj",
            "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nvn 0 0 1\nf 1//1 2//1 3//1\nf 2 4 3\n",
            "mixed.obj:7: this face has no normals but the face on line 6",
        ),
    ];
    for (name, text, expected) in cases {
        write(&dir, name, text);
        shadeloom(&dir, &["bake-ao", name, "-o", "o.json"], true).fails_with(&[expected]);
        shadeloom(
            &dir,
            &[
                "render", "m.ron", "--mesh", name, "--size", "16x16", "-o", "o.png",
            ],
            true,
        )
        .fails_with(&[expected]);
    }
    assert!(!dir.join("o.json").exists() && !dir.join("o.png").exists());
}

#[test]
fn forty_thousand_identical_triangles_bake() {
    let dir = scratch("pile");
    let mut obj = String::new();
    for _ in 0..40_000 {
        obj.push_str("v 0 0 0\nv 1 0 0\nv 0 1 0\n");
    }
    for t in 0..40_000 {
        obj.push_str(&format!("f {} {} {}\n", 3 * t + 1, 3 * t + 2, 3 * t + 3));
    }
    write(&dir, "pile.obj", obj);
    shadeloom(
        &dir,
        &["bake-ao", "pile.obj", "-o", "o.json", "--samples", "16"],
        true,
    )
    .succeeds();
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("o.json")).expect("json"))
            .expect("parse");
    // One flat triangle, however often repeated, occludes nothing above it.
    let ao = json["ao"].as_array().expect("ao");
    assert_eq!(ao.len(), 120_000);
    assert!(ao.iter().all(|v| v.as_f64() == Some(1.0)));
}

/// One triangle in a data URI, and the given node list (JSON) using mesh 0.
fn gltf_with_nodes(nodes: &str, scene_nodes: &str, buffer_uri: &str) -> String {
    format!(
        r#"{{"asset":{{"version":"2.0"}},"scene":0,"scenes":[{{"nodes":{scene_nodes}}}],
        "nodes":{nodes},
        "meshes":[{{"primitives":[{{"attributes":{{"POSITION":0}}}}]}}],
        "buffers":[{{"byteLength":36,"uri":"{buffer_uri}"}}],
        "bufferViews":[{{"buffer":0,"byteLength":36}}],
        "accessors":[{{"bufferView":0,"componentType":5126,"count":3,"type":"VEC3","min":[0,0,0],"max":[1,1,0]}}]}}"#
    )
}

const TRIANGLE: &str =
    "data:application/octet-stream;base64,AAAAAAAAAAAAAAAAAACAPwAAAAAAAAAAAAAAAAAAgD8AAAAA";

#[test]
fn gltf_node_cycles_and_shared_children_are_errors() {
    let dir = scratch("gltf-cycle");
    write(
        &dir,
        "cycle.gltf",
        gltf_with_nodes(
            r#"[{"mesh":0,"children":[1]},{"mesh":0,"children":[0]}]"#,
            "[0]",
            TRIANGLE,
        ),
    );
    shadeloom(&dir, &["bake-ao", "cycle.gltf", "-o", "o.json"], true)
        .fails_with(&["cycle.gltf", "is reached twice"]);
    // Every node a child of the one before, twice over: 2^30 paths if walked naively.
    let nodes: Vec<String> = (0..30)
        .map(|i| {
            if i < 29 {
                format!(r#"{{"mesh":0,"children":[{},{}]}}"#, i + 1, i + 1)
            } else {
                r#"{"mesh":0}"#.to_string()
            }
        })
        .collect();
    write(
        &dir,
        "dag.gltf",
        gltf_with_nodes(&format!("[{}]", nodes.join(",")), "[0]", TRIANGLE),
    );
    shadeloom(&dir, &["bake-ao", "dag.gltf", "-o", "o.json"], true)
        .fails_with(&["dag.gltf", "is reached twice"]);
}

#[test]
fn fuzz_finding_position_accessor_out_of_range_is_an_error() {
    // fuzz/run.sh mesh_readers, minimized: gltf-json's validator indexed the accessors with
    // POSITION unchecked and panicked.
    let dir = scratch("gltf-fuzz-1");
    let text = gltf_with_nodes(r#"[{"mesh":0}]"#, "[0]", TRIANGLE)
        .replace(r#""POSITION":0"#, r#""POSITION":5"#);
    write(&dir, "bad.gltf", text);
    let run = shadeloom(&dir, &["bake-ao", "bad.gltf", "-o", "o.json"], true);
    run.fails_with(&["bad.gltf", "names accessor 5, but there are 1"]);
    assert!(!run.stderr.contains("panicked"), "{}", run.stderr);
}

#[test]
fn a_mesh_shared_by_many_nodes_counts_against_the_limits() {
    let dir = scratch("gltf-shared");
    let nodes: Vec<String> = (0..1000).map(|_| r#"{"mesh":0}"#.to_string()).collect();
    let scene: Vec<String> = (0..1000).map(|i| i.to_string()).collect();
    write(
        &dir,
        "shared.gltf",
        gltf_with_nodes(
            &format!("[{}]", nodes.join(",")),
            &format!("[{}]", scene.join(",")),
            TRIANGLE,
        ),
    );
    shadeloom(
        &dir,
        &["bake-ao", "shared.gltf", "-o", "o.json", "--samples", "4"],
        true,
    )
    .succeeds();
    shadeloom(
        &dir,
        &[
            "bake-ao",
            "shared.gltf",
            "-o",
            "o.json",
            "--max-triangles",
            "500",
        ],
        true,
    )
    .fails_with(&["shared.gltf", "max_triangles", "(meshes instanced)"]);
}

#[test]
fn gltf_buffer_uris_stay_inside_the_asset_root() {
    let dir = scratch("gltf-roots");
    let model = dir.join("model");
    std::fs::create_dir_all(&model).expect("dir");
    let secret = write(&dir, "secret.bin", [0u8; 36]);
    symlink(&secret, model.join("link.bin")).expect("symlink");
    symlink("/dev/zero", model.join("zero.bin")).expect("symlink");
    for (name, uri) in [
        ("up", "../secret.bin".to_string()),
        ("abs", secret.display().to_string()),
        ("link", "link.bin".to_string()),
        ("escaped", "%2e%2e/secret.bin".to_string()),
    ] {
        let file = format!("{name}.gltf");
        write(
            &model,
            &file,
            gltf_with_nodes(r#"[{"mesh":0}]"#, "[0]", &uri),
        );
        shadeloom(&model, &["bake-ao", &file, "-o", "o.json"], true)
            .fails_with(&["outside the asset roots", "--asset-root"]);
    }
    write(
        &model,
        "zero.gltf",
        gltf_with_nodes(r#"[{"mesh":0}]"#, "[0]", "zero.bin"),
    );
    shadeloom(&model, &["bake-ao", "zero.gltf", "-o", "o.json"], true)
        .fails_with(&["resolves to `/dev/zero`, outside the asset roots"]);
    // Even where any path is allowed, a device is not read.
    shadeloom(
        &model,
        &["bake-ao", "zero.gltf", "-o", "o.json", "--allow-any-path"],
        true,
    )
    .fails_with(&["is a character device"]);
    write(
        &model,
        "bad.gltf",
        gltf_with_nodes(r#"[{"mesh":0}]"#, "[0]", "%ff.bin"),
    );
    shadeloom(&model, &["bake-ao", "bad.gltf", "-o", "o.json"], true)
        .fails_with(&["percent-escapes"]);
    // A root given on the command line admits it.
    shadeloom(
        &model,
        &["bake-ao", "up.gltf", "-o", "o.json", "--asset-root", ".."],
        true,
    )
    .succeeds();
}
