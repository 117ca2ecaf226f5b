//! `shadeloom report -o DIR` as a user runs it: one chart per sweep in `DIR/charts/<id>.png`
//! (the ids from the `report.json` it wrote beside them), each a PNG of the chart size that is
//! not blank, linked from `report.md`. Needs a wgpu adapter (lavapipe); without one the test
//! is skipped, but with `CI=true` it fails.

use std::process::Command;

const WIDTH: u32 = 1200;
const HEIGHT: u32 = 540;

/// Runs `shadeloom report --frames 1 -o DIR [MATERIAL]`, which must succeed: false when there
/// is no wgpu adapter (a failure with `CI=true`).
fn report(dir: &std::path::Path, material: Option<&std::path::Path>) -> bool {
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_shadeloom"));
    cmd.args(["report", "--frames", "1", "-o"]).arg(dir);
    if let Some(material) = material {
        cmd.arg(material);
    }
    let out = cmd.output().expect("run shadeloom");
    let stderr = String::from_utf8_lossy(&out.stderr);
    if !out.status.success() && stderr.contains("no GPU adapter found") {
        assert!(
            std::env::var("CI").as_deref() != Ok("true"),
            "CI=true but there is no wgpu adapter: {stderr}"
        );
        eprintln!("skipping: no wgpu adapter");
        return false;
    }
    assert!(out.status.success(), "{stderr}");
    true
}

#[test]
fn the_report_writes_a_chart_per_sweep_and_links_it() {
    let dir = tempfile::tempdir().expect("temp dir");
    if !report(dir.path(), None) {
        return;
    }
    let json: serde_json::Value = serde_json::from_slice(
        &std::fs::read(dir.path().join("report.json")).expect("report.json"),
    )
    .expect("json");
    let md = std::fs::read_to_string(dir.path().join("report.md")).expect("report.md");
    let sections = json["sections"].as_array().expect("sections");
    // The sweeps issue 10 asks for are all charted.
    let ids: Vec<&str> = sections
        .iter()
        .map(|s| s["id"].as_str().expect("id"))
        .collect();
    for id in [
        "parallax-offset",
        "perturb-normal",
        "env-lookup",
        "env-memory",
        "diffuse-ibl",
        "ao-storage",
    ] {
        assert!(ids.contains(&id), "{id} missing from {ids:?}");
    }
    for id in ids {
        let path = dir.path().join("charts").join(format!("{id}.png"));
        let chart = image::open(&path)
            .unwrap_or_else(|e| panic!("{}: {e}", path.display()))
            .to_rgb8();
        assert_eq!(chart.dimensions(), (WIDTH, HEIGHT), "{id}");
        // The front is drawn in its colour (red), and the chart is not empty.
        let red = chart.pixels().filter(|p| p.0 == [200, 40, 40]).count();
        let white = chart.pixels().filter(|p| p.0 == [255, 255, 255]).count();
        assert!(red > 100, "{id}: {red} front pixels");
        assert!(
            white < (WIDTH * HEIGHT) as usize * 98 / 100,
            "{id}: nearly blank"
        );
        assert!(
            md.contains(&format!("](charts/{id}.png)")),
            "report.md does not link {id}"
        );
    }
}

/// `shadeloom report MATERIAL.ron`: a chart per measured node of the user's material, each
/// candidate compiled into the whole material, linked from `report.md`; a material with no
/// measured node is refused by name.
#[test]
fn the_report_of_a_users_material_charts_each_measured_node() {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let dir = tempfile::tempdir().expect("temp dir");
    let material = root.join("examples/materials/hemisphere.ron");
    if !report(dir.path(), Some(&material)) {
        return;
    }
    let md = std::fs::read_to_string(dir.path().join("report.md")).expect("report.md");
    // hemisphere.ron's one measured node is its hemisphere-ambient node, `sky`.
    let sections: Vec<&str> = md.split("\n## ").skip(1).collect();
    assert_eq!(sections.len(), 1, "one measured node: {md}");
    let rows = sections[0]
        .lines()
        .filter(|l| l.starts_with("| ") && !l.starts_with("| variant"))
        .count();
    assert!(rows >= 2, "at least two candidates charted: {md}");
    let charts: Vec<_> = std::fs::read_dir(dir.path().join("charts"))
        .expect("charts")
        .map(|e| e.expect("entry").path())
        .collect();
    assert_eq!(charts.len(), 1, "{charts:?}");
    let name = charts[0].file_name().unwrap().to_string_lossy().to_string();
    assert_eq!(name, "hemisphere-sky.png");
    assert!(
        md.contains(&format!("](charts/{name})")),
        "report.md does not link {name}"
    );
    let chart = image::open(&charts[0]).expect("chart").to_rgb8();
    let red = chart.pixels().filter(|p| p.0 == [200, 40, 40]).count();
    assert!(red > 100, "{name}: {red} front pixels");

    // Control: no node of a bare colour material is measured.
    let bare = dir.path().join("bare.ron");
    std::fs::write(
        &bare,
        "Material(name: \"bare\", uniforms: { \"albedo\": (type: \"vec3\", default: [0.8, 0.2, 0.2]) }, \
         nodes: {}, outputs: { \"color\": \"albedo\" })",
    )
    .unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_shadeloom"))
        .args(["report", "--frames", "1", "-o"])
        .arg(dir.path().join("bare"))
        .arg(&bare)
        .output()
        .expect("run shadeloom");
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        !out.status.success(),
        "a material with no measured node was charted"
    );
    assert!(
        stderr.contains("no node of this material has measured variants"),
        "{stderr}"
    );
}
