//! The `webgl2` host in a real browser: headless Chromium (ANGLE on SwiftShader) renders every
//! example material, all in one page, through `webgl2/harness.js`, which binds everything from the
//! reflection JSON alone (the texels, made once in `webgl2/textures.rs` for both renders, are data
//! keyed by the reflection's texture names), and the picture must match the wgpu (lavapipe) render
//! of the same scene: the GPU-vs-CPU harness's screen-filling quad, whose normals, occlusion and
//! positions vary across the screen (so a flipped picture differs) and whose triangles are
//! counter-clockwise on screen (so a reversed winding is culled and leaves the magenta clear
//! colour). Tolerance: every channel within 3/255 (8-bit quantization plus two software
//! rasterizers' float differences); the test prints the largest difference it saw. Four textured
//! materials cannot hold that for reasons of the drivers, not the host: [`EXCEPTIONS`] states each
//! one's measured numbers, its bound and why. A negative control (brick_wall with every image
//! handed to the page upside down) must fail the comparison.

pub(crate) mod textures;

use super::browser::{
    Difference, Exception, SIZE, TOLERANCE, Tally, chromium, harness_scene, have_chromium,
    mesh_json, pixels,
};
use super::{compile_with, example_materials, scratch, stem};
use shadeloom_core::back::{self, Target};
use shadeloom_core::frame::LightField;
use shadeloom_wgpu::harness::Harness;
use shadeloom_wgpu::{GpuMaterial, test_renderer};
use std::path::PathBuf;

const EXCEPTIONS: [Exception; 5] = [
    Exception {
        material: "gltf_pbr",
        level_zero_only: false,
        // measured: 27 pixels over, largest 20.4/255
        pixels_over: 40,
        bound: 28.0 / 255.0,
        reason: "as gltf_ibl: the brick normal map (stand-in for the glTF asset's) turns the \
                 lookup direction sharply at the bevels, where the drivers' filtering of the \
                 HDR sun in the specular cube differs, here under GGX highlights as well",
    },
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

/// The page: the cases as JSON, then the harness, which renders them one after another.
fn page(cases: &[serde_json::Value]) -> String {
    let harness = include_str!("webgl2/harness.js");
    // `</` cannot end the script early: JSON escapes it.
    let json = serde_json::Value::from(cases.to_vec())
        .to_string()
        .replace("</", "<\\/");
    format!(
        "<!doctype html><html><body><pre id=\"out\">NOT RUN</pre>\
         <script>const CASES = {json};</script><script>{harness}</script></body></html>"
    )
}

#[test]
fn webgl2_host_renders_like_wgpu_in_headless_chromium() {
    if !have_chromium() {
        return;
    }
    let Some(renderer) = test_renderer() else {
        return;
    };
    let dir = scratch("webgl2");
    let scene = harness_scene();
    let frame = scene.frame().unwrap();
    let lights: Vec<serde_json::Value> = frame
        .lights
        .iter()
        .map(|l| {
            // Each member of the frame record's light, by its name (the harness lays them out
            // from the reflection).
            let member = |f: LightField| match f {
                LightField::Position => l.position,
                LightField::Color => l.color,
                LightField::Spot => l.spot,
            };
            LightField::ALL
                .into_iter()
                .map(|f| {
                    (
                        f.name().to_string(),
                        serde_json::json!(member(f).to_array()),
                    )
                })
                .collect::<serde_json::Map<_, _>>()
                .into()
        })
        .collect();
    let mesh_json = mesh_json(&scene.mesh());
    let harness = Harness::new(&renderer, scene.clone()).unwrap();
    let env = textures::environment();
    let mut tally = Tally::default();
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
    // Every case is compiled and rendered with wgpu first, then the browser renders them all
    // in one page (one Chromium start); each case also gets a page of its own to open when it
    // fails.
    let mut pending = Vec::new();
    let mut page_cases = Vec::new();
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
        std::fs::write(&html, page(std::slice::from_ref(&case))).unwrap();
        page_cases.push(case);

        let material = GpuMaterial::from_compiled(&renderer, &m, &mut resources).unwrap();
        let image = harness.render(&material).unwrap();
        let textured = m.reflection.textures().next().is_some();
        pending.push((name, flip_rows, exception, textured, html, image));
    }
    let all = dir.join("all.html");
    std::fs::write(&all, page(&page_cases)).unwrap();
    let out = chromium(&all, &[]);
    let lines: Vec<&str> = out.lines().collect();
    assert_eq!(lines.len(), pending.len(), "one line per case: {out:.200}");
    for ((name, flip_rows, exception, textured, html, image), line) in
        pending.into_iter().zip(lines)
    {
        let browser = pixels(&name, line);
        let d = Difference::between(|x, y, c| image.get_pixel(x, y).0[c], &browser);
        println!("{}", d.report(&name));
        if flip_rows {
            assert!(
                d.worst > TOLERANCE,
                "{name}: upside-down textures still match ({}); the comparison cannot see textures",
                d.worst
            );
            continue;
        }
        tally.check("WebGL 2", &name, &d, exception, textured, &html);
    }
    tally.finish(12, 8);
    std::fs::remove_dir_all(&dir).ok();
}
