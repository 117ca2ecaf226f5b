//! The `webgl2` host in a real browser: headless Chromium (ANGLE on SwiftShader) renders each
//! example material without textures through `webgl2/harness.js`, which binds everything from
//! the reflection JSON alone, and the picture must match the wgpu (lavapipe) render of the same
//! scene: the GPU-vs-CPU harness's screen-filling quad, whose normals, occlusion and positions
//! vary across the screen (so a flipped picture differs) and whose triangles are
//! counter-clockwise on screen (so a reversed winding is culled and leaves the magenta clear
//! colour). Tolerance: every channel within 3/255 (8-bit quantization plus two software
//! rasterizers' float differences); the test prints the largest difference it saw.

use super::{compile_with, example_materials, run_ok, scratch, stem, tool};
use glam::{Vec2, Vec3, Vec4};
use shadeloom_core::back::{self, Target};
use shadeloom_wgpu::frame::Light;
use shadeloom_wgpu::harness::{Affine, Harness, HarnessScene};
use shadeloom_wgpu::{GpuMaterial, TextureResources, test_renderer};

const SIZE: u32 = 48;
const TOLERANCE: f32 = 3.0 / 255.0;

fn scene() -> HarnessScene {
    let mut scene = HarnessScene::new(SIZE, SIZE);
    scene.normal = Affine {
        origin: Vec3::Z,
        dx: Vec3::X * 0.9,
        dy: Vec3::Y * 1.3,
    };
    scene.occlusion = Affine {
        origin: 0.6,
        dx: 0.3,
        dy: -0.35,
    };
    scene.color = Affine {
        origin: Vec4::new(0.5, 0.5, 0.5, 1.0),
        dx: Vec4::new(0.4, 0.0, 0.0, 0.0),
        dy: Vec4::new(0.0, 0.4, 0.0, 0.0),
    };
    scene.uv0 = Affine {
        origin: Vec2::splat(0.5),
        dx: Vec2::new(0.5, 0.0),
        dy: Vec2::new(0.0, -0.5),
    };
    scene.lights = vec![Light::directional(Vec3::new(0.4, 0.6, 1.0), Vec3::ONE)];
    scene
}

fn arrays<const N: usize>(v: &Option<Vec<[f32; N]>>) -> serde_json::Value {
    let rows: Vec<Vec<f32>> = v.iter().flatten().map(|a| a.to_vec()).collect();
    serde_json::json!(rows)
}

/// The page: the case as JSON, then the harness.
fn page(case: &serde_json::Value) -> String {
    let harness = include_str!("webgl2/harness.js");
    // `</` cannot end the script early: JSON escapes it.
    let json = case.to_string().replace("</", "<\\/");
    format!(
        "<!doctype html><html><body><pre id=\"out\">NOT RUN</pre>\
         <script>const CASE = {json};</script><script>{harness}</script></body></html>"
    )
}

fn chromium(page: &std::path::Path) -> String {
    let mut cmd = tool("chromium", "chromium").expect("checked before");
    cmd.args([
        "--headless=new",
        "--no-sandbox",
        "--use-angle=swiftshader",
        "--enable-unsafe-swiftshader",
        "--disable-gpu-sandbox",
        "--no-first-run",
        "--dump-dom",
    ])
    .arg(format!("file://{}", page.display()));
    let dom = run_ok(cmd, "chromium --dump-dom");
    let start = dom.find("<pre id=\"out\">").expect("the page's output") + 14;
    let end = dom[start..].find("</pre>").expect("the output's end") + start;
    dom[start..end].to_string()
}

#[test]
fn webgl2_host_renders_like_wgpu_in_headless_chromium() {
    if tool("chromium", "chromium").is_none() {
        return;
    }
    let Some(renderer) = test_renderer() else {
        return;
    };
    let dir = scratch("webgl2");
    let scene = scene();
    let frame = scene.frame().unwrap();
    let lights: Vec<serde_json::Value> = frame
        .lights
        .iter()
        .map(|l| serde_json::json!({ "position": l.position.to_array(), "color": l.color.to_array() }))
        .collect();
    let mesh = scene.mesh();
    let mesh_json = serde_json::json!({
        "Position": mesh.positions,
        "Normal": arrays(&mesh.normals),
        "Tangent": arrays(&mesh.tangents),
        "Uv0": arrays(&mesh.uv0),
        "Uv1": arrays(&mesh.uv1),
        "Color": arrays(&mesh.colors),
        "Occlusion": mesh.occlusion.clone().unwrap_or_default().iter().map(|x| [*x]).collect::<Vec<_>>(),
        "indices": mesh.indices,
    });
    let harness = Harness::new(&renderer, scene.clone()).unwrap();
    let mut rendered = 0;
    for path in example_materials() {
        let name = stem(&path);
        let m = compile_with(&path, "webgl2");
        if m.reflection.textures().next().is_some() {
            continue; // textures: not in this harness yet (see the report)
        }
        let files = back::write(&m, Target::GlslEs300).unwrap();
        let case = serde_json::json!({
            "reflection": serde_json::from_str::<serde_json::Value>(&m.reflection.to_json()).unwrap(),
            "vert": files[0].contents.text().unwrap(),
            "frag": files[1].contents.text().unwrap(),
            "width": SIZE,
            "height": SIZE,
            "mesh": mesh_json,
            "frame": {
                "view_proj": frame.view_proj.to_cols_array(),
                "view": frame.view.to_cols_array(),
                "model": frame.model.to_cols_array(),
                "normal_matrix": frame.normal_matrix.to_cols_array(),
                "camera_position": frame.camera_position.to_array(),
                "lights": lights,
            },
        });
        let html = dir.join(format!("{name}.html"));
        std::fs::write(&html, page(&case)).unwrap();
        let out = chromium(&html);
        assert!(
            !out.starts_with("ERROR") && out.len() == (SIZE * SIZE * 8) as usize,
            "{name}: {out}"
        );
        let browser: Vec<u8> = (0..out.len() / 2)
            .map(|i| u8::from_str_radix(&out[2 * i..2 * i + 2], 16).unwrap())
            .collect();

        let material =
            GpuMaterial::from_compiled(&renderer, &m, &mut TextureResources::new(".")).unwrap();
        let image = harness.render(&material).unwrap();
        let mut worst = (0.0f32, 0, 0);
        for (x, y, px) in image.enumerate_pixels() {
            for c in 0..4 {
                let want = px.0[c].clamp(0.0, 1.0);
                let got = f32::from(browser[((y * SIZE + x) * 4) as usize + c]) / 255.0;
                let d = (want - got).abs();
                if d > worst.0 {
                    worst = (d, x, y);
                }
            }
        }
        println!(
            "{name}: largest channel difference {:.4} ({:.2}/255) at {:?}",
            worst.0,
            worst.0 * 255.0,
            (worst.1, worst.2)
        );
        assert!(
            worst.0 <= TOLERANCE,
            "{name}: WebGL 2 differs from wgpu by {} at pixel {:?} (tolerance {TOLERANCE}); page: {}",
            worst.0,
            (worst.1, worst.2),
            html.display()
        );
        rendered += 1;
    }
    assert!(rendered >= 4, "only {rendered} materials rendered");
    std::fs::remove_dir_all(&dir).ok();
}
