//! The `webgl2` host in a real browser: headless Chromium (ANGLE on SwiftShader) renders each
//! example material through `webgl2/harness.js`, which binds everything from the reflection JSON
//! alone (the texels, made once in `webgl2/textures.rs` for both renders, are data keyed by the
//! reflection's texture names), and the picture must match the wgpu (lavapipe) render of the same
//! scene: the GPU-vs-CPU harness's screen-filling quad, whose normals, occlusion and positions
//! vary across the screen (so a flipped picture differs) and whose triangles are
//! counter-clockwise on screen (so a reversed winding is culled and leaves the magenta clear
//! colour). Tolerance: every channel within 3/255 (8-bit quantization plus two software
//! rasterizers' float differences); the test prints the largest difference it saw. Four textured
//! materials cannot hold that for reasons of the drivers, not the host: [`EXCEPTIONS`] states
//! each one's measured numbers, its bound and why. A negative control (brick_wall with every
//! image handed to the page upside down) must fail the comparison.

mod textures;

use super::{compile_with, example_materials, run_ok, scratch, stem, tool};
use glam::{Vec2, Vec3, Vec4};
use shadeloom_core::back::{self, Target};
use shadeloom_wgpu::frame::Light;
use shadeloom_wgpu::harness::{Affine, Harness, HarnessScene};
use shadeloom_wgpu::{GpuMaterial, test_renderer};
use std::path::PathBuf;

const SIZE: u32 = 48;
const TOLERANCE: f32 = 3.0 / 255.0;

/// How closely one material must match where every channel within [`TOLERANCE`] cannot hold
/// for a reason outside the host (measured on ANGLE/SwiftShader vs lavapipe, 48 x 48).
struct Exception {
    material: &'static str,
    /// Both renders get level 0 only: the implicit level of detail differs between the drivers.
    level_zero_only: bool,
    /// Pixels allowed over [`TOLERANCE`], and the bound on those.
    pixels_over: usize,
    bound: f32,
    reason: &'static str,
}

const EXCEPTIONS: [Exception; 4] = [
    Exception {
        material: "brick_wall",
        level_zero_only: false,
        // measured: 46 pixels over, largest 22.65/255
        pixels_over: 60,
        bound: 32.0 / 255.0,
        reason: "parallax + normal map on the 256 px brick pattern shown at 48 px: at the bevels \
                 the drivers' implicit mip choice differs (level 0 only: 4 pixels over, 71.8/255)",
    },
    Exception {
        material: "gltf_ibl",
        level_zero_only: false,
        // measured: 62 pixels over, largest 14.41/255
        pixels_over: 80,
        bound: 24.0 / 255.0,
        reason: "the brick normal map (stand-in for the glTF asset's) at 48 px turns the lookup \
                 direction sharply at the bevels, where filter differences meet the HDR sun \
                 (level 0 only it is worse: 102 pixels over, 37.9/255)",
    },
    Exception {
        material: "mirror_cube",
        level_zero_only: true,
        // measured: with mips 431 pixels over, 104.3/255; level 0 only 0 over, 0.50/255
        pixels_over: 0,
        bound: TOLERANCE,
        reason: "a mirror's reflection vector changes fast across the quad; the cube map's implicit \
                 level of detail is an implementation's approximation (lavapipe and SwiftShader \
                 differ by levels), so both get level 0 only",
    },
    Exception {
        material: "mirror_equirect",
        level_zero_only: true,
        // measured: with mips 93 pixels over, 49.6/255; level 0 only 1 over, 3.42/255
        pixels_over: 1,
        bound: 4.0 / 255.0,
        reason: "implicit level of detail across the equirect's atan2 seam differs between the \
                 drivers, so both get level 0 only; one seam pixel stays at 3.42/255",
    },
];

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
    let env = textures::environment();
    let mut rendered = 0;
    let mut textured = 0;
    let mut failures = Vec::new();
    // The example materials, then the negative control: brick_wall with every image handed to
    // the page upside down, which must differ by more than the tolerance.
    let mut cases: Vec<(PathBuf, bool)> = example_materials()
        .into_iter()
        .map(|p| (p, false))
        .collect();
    let control = cases
        .iter()
        .find(|(p, _)| stem(p) == "brick_wall")
        .expect("brick_wall")
        .0
        .clone();
    cases.push((control, true));
    for (path, flip_rows) in cases {
        let name = if flip_rows {
            format!("{} (rows flipped)", stem(&path))
        } else {
            stem(&path)
        };
        let m = compile_with(&path, "webgl2");
        let exception = EXCEPTIONS
            .iter()
            .find(|e| e.material == stem(&path))
            .filter(|_| !flip_rows);
        let (mut resources, texture_json) = textures::textures(
            &renderer,
            &m,
            &env,
            path.parent().unwrap(),
            flip_rows,
            exception.is_some_and(|e| e.level_zero_only),
        );
        let files = back::write(&m, Target::GlslEs300).unwrap();
        let case = serde_json::json!({
            "reflection": serde_json::from_str::<serde_json::Value>(&m.reflection.to_json()).unwrap(),
            "vert": files[0].contents.text().unwrap(),
            "frag": files[1].contents.text().unwrap(),
            "width": SIZE,
            "height": SIZE,
            "mesh": mesh_json,
            "textures": texture_json,
            "frame": {
                "view_proj": frame.view_proj.to_cols_array(),
                "view": frame.view.to_cols_array(),
                "model": frame.model.to_cols_array(),
                "normal_matrix": frame.normal_matrix.to_cols_array(),
                "camera_position": frame.camera_position.to_array(),
                "lights": lights,
            },
        });
        let html = dir.join(format!(
            "{}{}.html",
            stem(&path),
            if flip_rows { "_flipped" } else { "" }
        ));
        std::fs::write(&html, page(&case)).unwrap();
        let out = chromium(&html);
        assert!(
            !out.starts_with("ERROR") && out.len() == (SIZE * SIZE * 8) as usize,
            "{name}: {out}"
        );
        let browser: Vec<u8> = (0..out.len() / 2)
            .map(|i| u8::from_str_radix(&out[2 * i..2 * i + 2], 16).unwrap())
            .collect();

        let material = GpuMaterial::from_compiled(&renderer, &m, &mut resources).unwrap();
        let image = harness.render(&material).unwrap();
        let mut worst = (0.0f32, 0, 0);
        let mut over = 0;
        for (x, y, px) in image.enumerate_pixels() {
            let mut pixel_worst = 0.0f32;
            for c in 0..4 {
                let want = px.0[c].clamp(0.0, 1.0);
                let got = f32::from(browser[((y * SIZE + x) * 4) as usize + c]) / 255.0;
                let d = (want - got).abs();
                pixel_worst = pixel_worst.max(d);
                if d > worst.0 {
                    worst = (d, x, y);
                }
            }
            over += usize::from(pixel_worst > TOLERANCE);
        }
        println!(
            "{name}: largest channel difference {:.4} ({:.2}/255) at {:?}; {over} of {} pixels over the tolerance",
            worst.0,
            worst.0 * 255.0,
            (worst.1, worst.2),
            SIZE * SIZE
        );
        if flip_rows {
            assert!(
                worst.0 > TOLERANCE,
                "{name}: upside-down textures still match ({}); the comparison cannot see textures",
                worst.0
            );
            continue;
        }
        let (pixels_over, bound) = exception.map_or((0, TOLERANCE), |e| (e.pixels_over, e.bound));
        if let Some(e) = exception {
            println!(
                "  {name}: checked with {pixels_over} pixels allowed over {:.0}/255 (bound {:.0}/255){}: {}",
                TOLERANCE * 255.0,
                bound * 255.0,
                if e.level_zero_only {
                    ", textures at level 0 only"
                } else {
                    ""
                },
                e.reason
            );
        }
        if worst.0 > bound || over > pixels_over {
            failures.push(format!(
                "{name}: WebGL 2 differs from wgpu by {} at pixel {:?}, {over} pixels over {TOLERANCE} \
                 (allowed: {pixels_over}, bound {bound}); page: {}",
                worst.0,
                (worst.1, worst.2),
                html.display()
            ));
            continue;
        }
        rendered += 1;
        textured += usize::from(m.reflection.textures().next().is_some());
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
    assert!(rendered >= 12, "only {rendered} materials rendered");
    assert!(textured >= 8, "only {textured} textured materials rendered");
    std::fs::remove_dir_all(&dir).ok();
}
