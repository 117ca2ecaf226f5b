//! The `three-tsl` host in three.js 0.187.0 (`tests/hosts/three`, as the `three` host's test)
//! on `WebGPURenderer`, in headless Chromium with both of its backends: WebGL 2
//! (`forceWebGL: true`, ANGLE on SwiftShader) and WebGPU (`--enable-unsafe-webgpu`: Dawn on
//! SwiftShader). `three/tsl_harness.js` builds the scene as a three.js user does, renders into
//! a `RenderTarget` and reads it back with `readRenderTargetPixelsAsync`; a page holds every
//! case of one test, so Chromium starts once per test.
//!
//! - First, three's own `MeshStandardNodeMaterial` on a `SphereGeometry` must give the same
//!   pixels on both backends (nothing of shadeloom involved): what a difference between the
//!   backends would be, measured.
//! - Every example material through `createNodeMaterial` on both backends against the wgpu
//!   (lavapipe) render of the same scene as the `three` host's test (camera, model matrix,
//!   directional + point light, the webgl2 test's texels), within [`TOLERANCE`] or a measured
//!   [`examples::EXCEPTIONS`] entry; controls that must differ: textures uploaded with `flipY`, the
//!   read-back left in the wrong row order.
//! - `hemisphere.ron` in a scene that also holds a `HemisphereLight` and an `AmbientLight`
//!   ([`examples::HEMISPHERE`]): the module fills the node's colours and direction from them, the wgpu
//!   side is given the values three's definitions make (irradiance / pi); within [`TOLERANCE`]
//!   (measured 0.55/255 on both backends); control: the page's light with sky and ground
//!   swapped (measured 94.7/255).
//! - three's own node materials as oracles ([`oracles`]): the normal slot against three's
//!   `normalMap` (with tangents, and with the derivative frame where the geometry has none),
//!   physical Blinn-Phong against `MeshPhongNodeMaterial`.
//!
//! The cases by theme: [`page`] (the page and the Chromium run every test here shares),
//! [`examples`] (every example material against wgpu), [`oracles`] (three's own materials),
//! [`gltf`] (the project's glTF for `GLTFLoader`), [`modules`] (the snapshots).

use crate::hosts::browser::{self, TOLERANCE};
use crate::hosts::scratch;
use page::{all_rendered, between_browsers, render_in_browser, sphere_case, three_dir};

/// The backends of `WebGPURenderer`, by the harness's name.
const BACKENDS: [&str; 2] = ["webgl", "webgpu"];

#[test]
fn three_tsl_backends_draw_threes_own_standard_sphere_alike() {
    if !browser::have_chromium() || three_dir().is_none() {
        return;
    }
    let dir = scratch("three-tsl-plain");
    let none = serde_json::json!({});
    let cases: Vec<serde_json::Value> = [None, None, Some("rows_bottom_first")]
        .iter()
        .zip(["webgl", "webgpu", "webgpu"])
        .map(|(control, backend)| sphere_case(backend, "plain_sphere", None, &none, *control))
        .collect();
    let pixels = all_rendered(render_in_browser(&dir, "plain", &cases));
    let d = between_browsers(&pixels[0], &pixels[1]);
    println!(
        "{}",
        d.report("MeshStandardNodeMaterial sphere, WebGL 2 vs WebGPU backend")
    );
    d.check("plain sphere", None).unwrap();
    let control = between_browsers(&pixels[0], &pixels[2]);
    println!(
        "{}",
        control.report("control: WebGPU read-back rows bottom first")
    );
    assert!(
        control.worst > TOLERANCE,
        "the row-order control still matches: the comparison cannot see a flipped picture"
    );
    std::fs::remove_dir_all(&dir).ok();
}

mod examples;
mod gltf;
mod modules;
mod oracles;
mod page;
