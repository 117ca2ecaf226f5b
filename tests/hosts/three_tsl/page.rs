//! The page every `three-tsl` test loads and its one Chromium run: the cases as JSON, an import
//! map for three's builds, `three/tsl_harness.js` over every case, the pixels read back.

use crate::hosts::browser::{self, Difference, SIZE};
use glam::{Mat4, Vec3};
use shadeloom_wgpu::frame::{Camera, Light, Projection};
use std::path::{Path, PathBuf};

/// The directory of the npm install, or `None` (a failure with CI=true) when three is missing.
pub(super) fn three_dir() -> Option<PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/hosts/three");
    if dir
        .join("node_modules/three/build/three.webgpu.js")
        .is_file()
    {
        return Some(dir);
    }
    if std::env::var("CI").is_ok_and(|v| v == "true") {
        panic!(
            "three.js is missing in {}; CI must run `npm ci --prefix {}`",
            dir.display(),
            dir.display()
        );
    }
    eprintln!("skipping: three.js is not installed (npm ci --prefix tests/hosts/three)");
    None
}

pub(super) fn url(path: &Path) -> String {
    format!("file://{}", path.display())
}

/// The page: the cases, an import map for `three/webgpu` (also as `three`, which three's
/// addons import), `three/tsl` and `three/addons/` (as a three.js user's page has), and the harness run over every case. A timer keeps Chromium's virtual clock
/// ticking while the GPU works, so `--dump-dom` waits for the asynchronous read-backs.
fn page(cases: &[serde_json::Value], three: &Path) -> String {
    let build = three.join("node_modules/three/build");
    let json = serde_json::Value::from(cases.to_vec())
        .to_string()
        .replace("</", "<\\/");
    format!(
        "<!doctype html><html><body><pre id=\"out\">NOT RUN</pre>\
         <script type=\"importmap\">{{\"imports\": {{\"three/webgpu\": \"{webgpu}\", \"three\": \"{webgpu}\", \
         \"three/tsl\": \"{}\", \"three/addons/\": \"{}/\"}}}}</script>\
         <script>window.CASES = {json};</script>\
         <script type=\"module\">\
         import * as THREE from \"three/webgpu\";\
         import * as TSL from \"three/tsl\";\
         import {{ report }} from \"{}\";\
         const keepAlive = setInterval(() => {{}}, 1);\
         await report(THREE, TSL, window.CASES);\
         clearInterval(keepAlive);\
         </script></body></html>",
        url(&build.join("three.tsl.js")),
        url(&three.join("node_modules/three/examples/jsm")),
        url(&three.join("tsl_harness.js")),
        webgpu = url(&build.join("three.webgpu.js")),
    )
}

/// Every case's pixels (RGBA8, top row first), or the page's error for it, from one Chromium
/// run of `cases`.
pub(super) fn render_in_browser(
    dir: &Path,
    name: &str,
    cases: &[serde_json::Value],
) -> Vec<Result<Vec<u8>, String>> {
    let three = three_dir().expect("checked before");
    let html = dir.join(format!("{name}.html"));
    std::fs::write(&html, page(cases, &three)).unwrap();
    let out = browser::chromium(
        &html,
        &[
            "--enable-unsafe-webgpu",
            "--allow-file-access-from-files",
            "--virtual-time-budget=100000000",
        ],
    );
    // --dump-dom escapes the text of <pre>.
    let out = out
        .replace("&lt;", "<")
        .replace("&gt;", ">")
        .replace("&amp;", "&");
    let results: Vec<String> = serde_json::from_str(&out).unwrap_or_else(|e| {
        panic!(
            "{name}: the page reported {out:.300} ({e}); page: {}",
            html.display()
        )
    });
    assert_eq!(results.len(), cases.len(), "{name}: one result per case");
    results
        .into_iter()
        .enumerate()
        .map(|(i, r)| {
            if r.starts_with("ERROR") {
                Err(format!("{name} case {i}: {r}; page: {}", html.display()))
            } else {
                Ok(browser::pixels(&format!("{name} case {i}"), &r))
            }
        })
        .collect()
}

/// Every result, or a panic listing the errors.
pub(super) fn all_rendered(results: Vec<Result<Vec<u8>, String>>) -> Vec<Vec<u8>> {
    let errors: Vec<&String> = results.iter().filter_map(|r| r.as_ref().err()).collect();
    assert!(
        errors.is_empty(),
        "{}",
        errors
            .iter()
            .map(|e| e.as_str())
            .collect::<Vec<_>>()
            .join("\n")
    );
    results.into_iter().filter_map(Result::ok).collect()
}

pub(super) fn camera_json(c: &Camera) -> serde_json::Value {
    let Projection::Perspective { fovy, near, far } = c.projection else {
        unreachable!("a perspective camera")
    };
    serde_json::json!({
        "eye": c.eye.to_array(), "target": c.target.to_array(), "up": c.up.to_array(),
        "fovy_degrees": fovy.to_degrees(), "near": near, "far": far,
    })
}

/// A browser picture against another, as [`Difference::between`] takes it.
pub(super) fn between_browsers(a: &[u8], b: &[u8]) -> Difference {
    Difference::between(
        |x, y, c| f32::from(a[((y * SIZE + x) * 4) as usize + c]) / 255.0,
        b,
    )
}

/// The sphere cases' scene: three's SphereGeometry seen from the `three` test's camera.
pub(super) fn sphere_case(
    backend: &str,
    scene: &str,
    module: Option<&Path>,
    textures: &serde_json::Value,
    control: Option<&str>,
) -> serde_json::Value {
    let s = crate::hosts::three::scene(vec![Light::directional(
        Vec3::new(0.4, 0.6, 1.0),
        Vec3::new(1.0, 0.9, 0.8),
    )]);
    serde_json::json!({
        "size": SIZE,
        "backend": backend,
        "scene": scene,
        "module": module.map(url),
        "model": Mat4::IDENTITY.to_cols_array(),
        "camera": camera_json(&s.camera),
        "lights": crate::hosts::three::lights_json(&s.lights),
        "textures": textures,
        "control": control,
    })
}
